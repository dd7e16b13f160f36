"""Bearing layer infrastructure that needs no pad solve: position grid, pad-impedance
condensation, log-log interpolants, force-law assembly, equilibria, cache keys, parallel map."""

import os

import numpy as np
import pytest

from thrustdyn.case import build_bearing
from thrustdyn.bearing import (
    BearingCurves,
    SideTable,
    equilibrium_position,
    free_tilt_limit,
    frozen_tilt_limit,
    position_grid,
    reduced_coefficients_from_pad,
    reduced_impedance,
    zero_load_equilibrium,
)
from thrustdyn.bearing.cache import ResultCache, cache_key
from thrustdyn.bearing.force_law import AxialForceLaw
from thrustdyn.bearing.parallel import parallel_map
from thrustdyn.errors import FilmClosureError, InputError


# -- position grid ----------------------------------------------------------------------------
def test_position_grid_symmetric_refined_at_both_ends():
    cl = 260e-6
    x = position_grid(cl, 41, 0.03 * cl)
    assert x.size == 41 and np.all(np.diff(x) > 0)
    np.testing.assert_allclose(x[::-1], cl - x, rtol=0, atol=1e-15 * cl)  # mirror: one side serves both
    assert x[0] == pytest.approx(0.03 * cl, rel=1e-14) and x[20] == cl / 2
    dx = np.diff(x)
    assert dx[0] < 0.1 * dx[19] and dx[-1] < 0.1 * dx[20]


@pytest.mark.parametrize("kwargs", [dict(clearance_m=0.0), dict(clearance_m=-1e-4),
                                    dict(n_positions=3), dict(edge_m=0.6e-4)])
def test_position_grid_bad_input(kwargs):
    args = dict(clearance_m=1e-4, n_positions=11, edge_m=1e-6) | kwargs
    with pytest.raises(InputError):
        position_grid(**args)


# -- condensation of the 3x3 pad impedance ----------------------------------------------------
def _pad_matrices(seed=3):
    """Restoring K, C of a plausible pad: SPD-dominated with couplings (scaled h, tilt units)."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(3, 3))
    K = A @ A.T + 3 * np.eye(3) + 0.3 * rng.normal(size=(3, 3))  # not symmetric (film coupling)
    B = rng.normal(size=(3, 3))
    C = B @ B.T + np.eye(3)
    return K, C


def test_condensation_equals_inverse_of_full_compliance():
    """Z_red = 1/(Z⁻¹)_hh: the Schur complement from the full 3x3 solve (second method)."""
    K, C = _pad_matrices()
    J = 0.7
    for w in (0.0, 0.3, 2.0, 17.0):
        Z = K + 1j * w * C - w**2 * np.diag([0.0, J, J])
        expected = 1.0 / np.linalg.inv(Z)[0, 0]
        assert reduced_impedance(K, C, J, w) == pytest.approx(expected, rel=1e-12)


def test_reduced_coefficients_tend_to_free_and_frozen_limits():
    K, C = _pad_matrices()
    J = 0.05
    k0, c0 = free_tilt_limit(K, C)
    kinf, cinf = frozen_tilt_limit(K, C, J)
    k_lo, c_lo = reduced_coefficients_from_pad(K, C, J, 1e-5)
    k_hi, c_hi = reduced_coefficients_from_pad(K, C, J, 1e6)
    assert k_lo == pytest.approx(k0, rel=1e-8) and c_lo == pytest.approx(c0, rel=1e-8)
    assert k_hi == pytest.approx(kinf, rel=1e-5) and c_hi == pytest.approx(cinf, rel=1e-5)
    # c0 against a numerical derivative of Im Z_red (independent of the closed form)
    w = 1e-4
    c_num = np.imag(reduced_impedance(K, C, J, w)) / w
    assert c_num == pytest.approx(c0, rel=1e-6)
    # the limits differ: the test distinguishes them
    assert abs(c0 - cinf) > 1e-3 * abs(cinf)


# -- force law from synthetic power-law sides -------------------------------------------------
def _power_side(films, w0=1e3, c0=1e5, h0=1e-4, n_pads=8):
    ones = np.ones_like(films)
    w = w0 * (h0 / films) ** 2
    c = c0 * (h0 / films) ** 3
    return SideTable(position_m=films, film_m=films, load_N=w, damping_N_s_m=c,
                     damping_frozen_N_s_m=c, damping_free_N_s_m=c, h_min_m=0.5 * films,
                     p_max_Pa=1e6 * ones, T_max_K=330 * ones, n_pads=n_pads)


def _synthetic_curves(cl=260e-6, n=41):
    x = position_grid(cl, n, 0.03 * cl)
    side = _power_side(x)
    return BearingCurves(clearance_m=cl, direct=side, reverse=side, position_m=x)


def test_power_law_sides_give_exact_force_law():
    """log-log PCHIP reproduces a power law exactly, between nodes too, with its derivative."""
    curves = _synthetic_curves()
    assert isinstance(curves, AxialForceLaw)
    cl = curves.clearance_m
    x = np.linspace(curves.x_min_m, curves.x_max_m, 997)
    f, df = curves.force(x)
    w = lambda h: 1e3 * (1e-4 / h) ** 2  # noqa: E731
    np.testing.assert_allclose(f, w(x) - w(cl - x), rtol=1e-9, atol=1e-9 * w(x).max())
    dw = lambda h: -2 * w(h) / h  # noqa: E731
    np.testing.assert_allclose(df, dw(x) + dw(cl - x), rtol=1e-9)
    c, dc = curves.damping(x)
    cc = lambda h: 1e5 * (1e-4 / h) ** 3  # noqa: E731
    np.testing.assert_allclose(c, cc(x) + cc(cl - x), rtol=1e-9)
    np.testing.assert_allclose(dc, -3 * cc(x) / x + 3 * cc(cl - x) / (cl - x), rtol=1e-8)


def test_positions_outside_table_or_float_refused():
    curves = _synthetic_curves()
    for bad in (0.0, -1e-6, curves.clearance_m, 2e-3, 0.5 * curves.x_min_m, np.nan):
        with pytest.raises(InputError):
            curves.force(np.array([1e-4, bad]))
    with pytest.raises(InputError):
        curves.damping(curves.x_max_m * 1.001)


def test_equilibria_and_capacity_on_synthetic_curves():
    curves = _synthetic_curves()
    cl = curves.clearance_m
    eq = zero_load_equilibrium(curves)
    assert eq.x_m == pytest.approx(cl / 2, rel=1e-10)
    assert eq.stiffness_N_m == pytest.approx(2 * 2 * 1e3 * (1e-4 / (cl / 2)) ** 2 / (cl / 2),
                                             rel=1e-9)
    # F(x) = L solved exactly for a power law: check by substitution
    eq = equilibrium_position(curves, 5e3)
    assert float(curves.force(eq.x_m)[0]) == pytest.approx(5e3, rel=1e-9)
    assert eq.x_m < cl / 2 and eq.direct_load_N - eq.reverse_load_N == pytest.approx(5e3)
    assert float(curves.force(equilibrium_position(curves, -5e3).x_m)[0]) == pytest.approx(-5e3)
    f_cap = float(curves.force(curves.x_min_m)[0])
    with pytest.raises(FilmClosureError):
        equilibrium_position(curves, 1.01 * f_cap)
    with pytest.raises(FilmClosureError):
        equilibrium_position(curves, -1.01 * f_cap)


def test_dataset_round_trip(tmp_path):
    """Units on every variable; after NetCDF the curves, their derivatives, tilt mode and the
    inputs they carry are the same."""
    import dataclasses

    from thrustdyn.netcdf import load_dataset, save_dataset

    inputs = {"clearance_m": 260e-6, "speed_rad_s": 1466.08, "inlet_temperature_K": 328.15,
              "direct": {"name": "synthetic", "n_pads": 8}, "pad_options": {"thermal": False},
              "unsolved_films_m": [7.8e-6]}
    curves = dataclasses.replace(_synthetic_curves(), tilt_mode="frozen", inputs=inputs)
    ds = curves.to_dataset()
    assert ds["force_N"].attrs["units"] == "N" and ds["position"].attrs["units"] == "m"
    assert all("units" in ds[name].attrs for name in ds.variables)
    back = BearingCurves.from_dataset(load_dataset(save_dataset(ds, tmp_path / "c.nc")))
    assert back.inputs == inputs and back.tilt_mode == "frozen"
    assert back.clearance_m == curves.clearance_m
    assert load_dataset(tmp_path / "c.nc").attrs["speed_rad_s"] == inputs["speed_rad_s"]
    x = np.linspace(back.x_min_m, back.x_max_m, 50)
    for method in ("force", "damping"):
        for a, b in zip(getattr(back, method)(x), getattr(curves, method)(x)):
            np.testing.assert_allclose(a, b, rtol=1e-12)
    with pytest.raises(InputError):  # the refusal survives the round trip
        back.force(0.5 * back.x_min_m)


# -- cache and parallel map -------------------------------------------------------------------
def test_cache_key_changes_with_every_input_and_entries_round_trip(tmp_path):
    import xarray as xr

    base = {"speed_rad_s": 1466.0, "films_m": np.array([1e-5, 2e-5]), "name": "a"}
    k0 = cache_key("side", base)
    assert cache_key("side", dict(base)) == k0
    assert cache_key("side", base | {"speed_rad_s": 1466.0000001}) != k0
    assert cache_key("side", base | {"films_m": np.array([1e-5, 2.0000001e-5])}) != k0
    assert cache_key("other", base) != k0
    cache = ResultCache(tmp_path / "cache")
    assert cache.get(k0) is None
    cache.put(k0, xr.Dataset({"a": ("i", np.arange(3.0))}))
    assert list(cache.get(k0)["a"]) == [0.0, 1.0, 2.0]
    assert [p.name for p in (tmp_path / "cache").iterdir()] == [f"{k0}.npz"]  # no temp left


def test_cache_reads_a_file_once_while_unchanged_and_again_when_replaced_or_corrupted(
        tmp_path, monkeypatch):
    import xarray as xr

    import thrustdyn.bearing.cache as cache_module

    reads = []
    real = cache_module.read_entry
    monkeypatch.setattr(cache_module, "read_entry",
                        lambda path, key: reads.append(key) or real(path, key))
    cache = ResultCache(tmp_path / "cache")
    key = cache_key("memo", {"n": 1})
    cache.put(key, xr.Dataset({"a": ("i", np.arange(3.0))}))
    first = cache.get(key)
    first["a"][:] = -1.0  # a caller changing its copy changes no later read
    assert list(cache.get(key)["a"]) == [0.0, 1.0, 2.0]
    assert reads == [key]  # the second read came from memory
    cache.put(key, xr.Dataset({"a": ("i", np.arange(4.0))}))  # replaced: read and verified again
    assert list(cache.get(key)["a"]) == [0.0, 1.0, 2.0, 3.0]
    assert reads == [key, key]
    path = cache.path(key)
    path.write_bytes(path.read_bytes()[:-200])  # corrupted in place: set aside, not served
    with pytest.warns(Warning, match="set aside"):
        assert cache.get(key) is None
    assert not path.exists()

def _square_or_fail(v):
    if v < 0:
        raise InputError("v", v, "negative")
    return v * v


def test_parallel_map_order_and_errors_keep_their_type():
    assert parallel_map(_square_or_fail, range(7), workers=2) == [v * v for v in range(7)]
    assert parallel_map(_square_or_fail, range(3), workers=1) == [0, 1, 4]
    with pytest.raises(InputError) as info:
        parallel_map(_square_or_fail, [1, -2, 3], workers=2)
    assert info.value.field == "v" and info.value.value == -2
    with pytest.raises(InputError):
        parallel_map(_square_or_fail, [1], workers=0)


def _worker_pid(_task):
    import os

    return os.getpid()


def test_parallel_map_runs_in_worker_processes_with_a_progress_bar(capsys):
    import os

    pids = parallel_map(_worker_pid, range(6), workers=2, progress=True, description="demo-bar")
    assert os.getpid() not in pids and len(set(pids)) <= 2  # processes, at most `workers`
    err = capsys.readouterr().err
    # stderr is not a terminal here: the plain-text form, its start and end lines
    assert "demo-bar: started, 6 steps" in err and "demo-bar: 6 of 6 steps" in err
    assert parallel_map(_worker_pid, range(3), workers=1) == [os.getpid()] * 3
    parallel_map(_worker_pid, range(3), workers=2, progress=False, description="quiet-bar")
    assert "quiet-bar" not in capsys.readouterr().err


def _die_once(task):
    """The worker of task 3 exits abruptly (as a killed process) the first time only."""
    value, marker = task
    if value == 3:
        try:
            os.close(os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            return value * value
        os._exit(70)
    return value * value


def test_parallel_map_survives_a_dead_worker(tmp_path):
    """The one pool path: a pool broken by a dead worker is replaced and the lost tasks
    resubmitted, so every result comes back, in order."""
    marker = str(tmp_path / "died")
    assert parallel_map(_die_once, [(v, marker) for v in range(6)], workers=2) == \
        [v * v for v in range(6)]
    assert os.path.exists(marker)


def _perturbed(model):
    """One copy of a pydantic model per field, that field changed (None fields given a value)."""
    copies = {}
    for name, value in model.model_dump().items():
        if isinstance(value, bool):
            new = not value
        elif isinstance(value, int):
            new = value + 1
        elif isinstance(value, float):
            new = value * (1 + 1e-9) if value else 1e-9
        elif isinstance(value, str):
            new = value + "x"
        elif value is None:
            new = 0.03
        else:
            raise AssertionError(f"untested field type {name}: {value!r}")
        copies[name] = model.model_copy(update={name: new})
    return copies


def test_side_cache_key_changes_with_every_input_of_a_side():
    """Every field of the geometry, the oil and the solver options, the speed, the inlet
    temperature, the films and the damping asked for enter the key of a side's points."""
    from thrustdyn.bearing.compute import _side_key

    bearing = build_bearing("decamillo-2", clearance_um=260, speed_rpm=14000,
                            inlet_temperature_C=55)
    g, films = bearing.direct, position_grid(bearing.clearance_m, 11, 7.8e-6)
    k0 = _side_key(bearing, g, films, True)
    assert _side_key(bearing.with_changes(), g, films.copy(), True) == k0
    keys = {k0}
    variants = [_side_key(bearing, g, films, False), _side_key(bearing, g, films * (1 + 1e-12), True),
                _side_key(bearing.with_changes(speed_rad_s=bearing.speed_rad_s * (1 + 1e-12)),
                          g, films, True),
                _side_key(bearing.with_changes(inlet_temperature_K=328.16), g, films, True)]
    labels = {"name", "source"}  # bearing.cache.LABEL_FIELDS: change no result
    geometries, oils = _perturbed(g), _perturbed(bearing.lubricant)
    variants += [_side_key(bearing, geometries[f], films, True) for f in geometries
                 if f not in labels]
    variants += [_side_key(bearing.with_changes(lubricant=oils[f]), g, films, True) for f in oils
                 if f not in labels]
    variants += [_side_key(bearing.model_copy(update={"pad_options": options}), g, films, True)
                 for options in _perturbed(bearing.pad_options).values()]
    keys.update(variants)
    assert len(keys) == len(variants) + 1
    # relabelling a parameter set (its name or source text) keeps the key
    for f in labels:
        assert _side_key(bearing, geometries[f], films, True) == k0
        assert _side_key(bearing.with_changes(lubricant=oils[f]), g, films, True) == k0


def test_tilting_stiffness_cached_by_every_input(tmp_path, monkeypatch):
    """A second ask costs no pad solve; another film, axis, step or oil temperature does."""
    from thrustdyn.bearing import tilting

    calls = []

    def fake(bearing, geometry, film_m, axis, gamma, workers, progress):
        calls.append((film_m, axis, gamma, bearing.inlet_temperature_K))
        return 1e6 * film_m, 0.0

    monkeypatch.setattr(tilting, "_side_tilt_solves", fake)
    bearing = build_bearing("decamillo-2", clearance_um=260, speed_rpm=14000,
                            inlet_temperature_C=55)
    kw = dict(cache_dir=tmp_path)
    first = tilting.side_tilting_stiffness(bearing, bearing.direct, 100e-6, **kw)
    assert tilting.side_tilting_stiffness(bearing, bearing.direct, 100e-6, **kw) == first
    assert len(calls) == 1
    tilting.side_tilting_stiffness(bearing, bearing.direct, 101e-6, **kw)
    tilting.side_tilting_stiffness(bearing, bearing.direct, 100e-6, axis_angle_rad=0.3, **kw)
    tilting.side_tilting_stiffness(bearing, bearing.direct, 100e-6, tilt_step_rad=1e-6, **kw)
    tilting.side_tilting_stiffness(bearing.with_changes(inlet_temperature_K=330.0),
                                   bearing.direct, 100e-6, **kw)
    assert len(calls) == 5


def test_loglog_bank_equals_each_curve():
    """Several side curves in one vectorised pass give what each curve gives on its own."""
    from thrustdyn.bearing.interpolation import LogLogBank, LogLogCurve

    curves = _synthetic_curves()
    bumpy = LogLogCurve(np.geomspace(2e-6, 3e-4, 9), 1e3 + np.arange(9.0) ** 2)  # not a power law
    bank_curves = list(curves.film_curves) + [bumpy]
    bank = LogLogBank(bank_curves)
    rng = np.random.default_rng(5)
    s = np.array([rng.uniform(c.s_min, c.s_max, 40) for c in bank_curves])
    s[:, 0] = [c.s_min for c in bank_curves]  # the table ends too
    s[:, 1] = [c.s_max for c in bank_curves]
    y, dy = bank(s)
    for k, c in enumerate(bank_curves):
        y_k, dy_k = c(s[k])
        np.testing.assert_allclose(y[k], y_k, rtol=1e-14)
        np.testing.assert_allclose(dy[k], dy_k, rtol=1e-13)
    assert bank.inside(s) and not bank.inside(s * 1.5)


def test_film_lattice_covers_the_float_and_is_common_to_every_clearance():
    from thrustdyn.bearing.positions import film_lattice, film_lattice_ratio

    e = 0.03
    q = film_lattice_ratio(41, e)
    assert q == pytest.approx(((1 - e) / e) ** (1 / 21), rel=1e-15)
    tables = {}
    for cl in (260e-6, 345e-6, 600e-6):
        films, index, ratio = film_lattice(cl, 41, e)
        assert ratio == q
        np.testing.assert_allclose(films[1:] / films[:-1], q, rtol=1e-12)
        assert films[0] <= e * cl < films[1]
        assert films[-2] < (1 - e) * cl <= films[-1]
        assert np.all(np.diff(index) == 1)
        tables[cl] = dict(zip(index.tolist(), films.tolist()))
    shared = set(tables[260e-6]) & set(tables[600e-6])
    assert len(shared) >= 10
    assert all(tables[260e-6][k] == tables[600e-6][k] for k in shared)  # the same floats


def test_film_lattice_bad_input():
    from thrustdyn.bearing.positions import film_lattice, film_lattice_ratio

    with pytest.raises(InputError):
        film_lattice_ratio(4, 0.03)
    with pytest.raises(InputError):
        film_lattice_ratio(41, 0.5)
    with pytest.raises(InputError):
        film_lattice(-1.0, 41, 0.03)
    with pytest.raises(InputError, match="n_positions"):  # q would round to 1 (fuzz: 2**63)
        film_lattice(600e-6, 2**63, 0.03)
