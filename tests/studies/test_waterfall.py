"""Sensitivity maps (studies/waterfall.py) on systems with known answers: a Duffing oscillator
and the analytic inverse-square bearing law on the paper's 213 kg shaft."""

import functools

import numpy as np
import pytest
from scipy.optimize import brentq

from support.hb_systems import Duffing
from support.analytic_bearing import InverseSquareBearing
from thrustdyn.errors import InputError
from thrustdyn.netcdf import load_dataset, save_dataset
from thrustdyn.models.axial.one_mass import OneMassAxialModel
from thrustdyn.solvers.continuation import frequency_response
from thrustdyn.studies.waterfall import SensitivityMap, branch_pieces, sensitivity_map

FORCING = [0.04, 0.12, 0.18]  # P of x'' + 0.05x' + x + 0.1x³ = P sin Ωt: no fold, two folded
RANGE = (0.5, 1.6)  # rad/s
H = 3
CALLS = []


def duffing(P):
    CALLS.append(P)
    return Duffing(P=P)


@pytest.fixture(scope="module")
def duffing_map():
    return sensitivity_map(duffing, "forcing", FORCING, "N", RANGE, harmonics=H,
                           at_frequency_Hz=np.linspace(*RANGE, 201)[128] / (2 * np.pi))


def test_crest_equals_each_frequency_response_peak(duffing_map):
    m = duffing_map
    df = m.frequency_Hz[1] - m.frequency_Hz[0]
    for i, P in enumerate(FORCING):
        fr = frequency_response(Duffing(P=P), RANGE, harmonics=H)
        assert m.peak_frequency_Hz[i] == pytest.approx(fr.peak.omega_rad_s / (2 * np.pi), rel=1e-9)
        assert m.peak_amplitude_m[i] == pytest.approx(fr.peak.amplitude_m, rel=1e-9)
        # the map's own crest (grid maximum) sits within one grid step of the refined peak and
        # never exceeds it (linear interpolation of a concave crest stays below it)
        j = int(np.nanargmax(m.amplitude_max_stable_m[i]))
        assert abs(m.frequency_Hz[j] - m.peak_frequency_Hz[i]) <= df
        assert m.amplitude_max_stable_m[i, j] <= m.peak_amplitude_m[i] * (1 + 1e-12)
        assert m.amplitude_max_stable_m[i, j] > 0.97 * m.peak_amplitude_m[i]
        # independent physics: a lightly damped peak lies on the Duffing backbone
        # ω² = ω0² + ¾(γ/m)a² (single-harmonic; c = 0.05 and H = 3 shift it by < 1 %)
        a = m.peak_amplitude_m[i]
        assert 2 * np.pi * m.peak_frequency_Hz[i] == pytest.approx(np.sqrt(1 + 0.75 * 0.1 * a**2),
                                                                   rel=1e-2)
    # linearised natural frequency √(k/m)/2π with k = 1, m = 1, whatever the forcing
    np.testing.assert_allclose(m.natural_frequency_Hz, 1 / (2 * np.pi), rtol=1e-12)
    assert m.peak_interior.all() and m.complete.all()


def test_bistable_interval_in_the_map_equals_the_folds(duffing_map):
    m = duffing_map
    w = 2 * np.pi * m.frequency_Hz
    n_folded = 0
    for i in range(m.n_values):
        hi, lo, un = (m.amplitude_max_stable_m[i], m.amplitude_min_stable_m[i],
                      m.amplitude_unstable_m[i])
        assert np.all(np.isfinite(hi)) and np.all(np.isfinite(lo))  # a stable branch everywhere
        folds = np.sort(2 * np.pi * m.fold_frequency_Hz[i])
        if folds.size == 0:
            assert m.bistable_intervals_Hz[i] == ()
            np.testing.assert_array_equal(hi, lo)
            assert not np.isfinite(un).any()
            continue
        n_folded += 1
        assert folds.size == 2
        (b_lo, b_hi), = m.bistable_intervals_Hz[i]
        np.testing.assert_allclose(2 * np.pi * np.array([b_lo, b_hi]), folds, rtol=1e-12)
        inside = (w > folds[0]) & (w < folds[1])
        outside = (w < folds[0]) | (w > folds[1])
        assert inside.sum() >= 3
        # two distinct stable solutions exactly inside the folds, one outside
        assert np.all(hi[inside] > lo[inside] * (1 + 1e-6))
        np.testing.assert_array_equal(hi[outside], lo[outside])
        # the unstable (middle) branch lies between them, and only there
        assert np.all((un[inside] > lo[inside]) & (un[inside] < hi[inside]))
        assert not np.isfinite(un[outside]).any()
    assert n_folded == 2


def test_every_solution_at_a_fixed_excitation_frequency(duffing_map):
    m = duffing_map
    w = 2 * np.pi * m.at_frequency_Hz
    for i, sols in enumerate(m.at_frequency_solutions):
        inside = any(lo < m.at_frequency_Hz < hi for lo, hi in m.bistable_intervals_Hz[i])
        if inside:
            assert [s for _, s in sols] == [True, False, True]  # low stable < unstable < high
            assert m.at_frequency_low_stable_m[i] < m.at_frequency_unstable_m[i] < \
                m.at_frequency_high_stable_m[i]
        else:
            assert len(sols) == 1 and sols[0][1]
            assert m.at_frequency_low_stable_m[i] == m.at_frequency_high_stable_m[i]
            assert np.isnan(m.at_frequency_unstable_m[i])
    assert sum(len(s) == 3 for s in m.at_frequency_solutions) == 1  # only P = 0.18 at 1.204 rad/s
    # the high and low solutions are those of the grid map at that frequency (same branches)
    j = np.argmin(abs(2 * np.pi * m.frequency_Hz - w))
    assert abs(2 * np.pi * m.frequency_Hz[j] - w) < 1e-12
    np.testing.assert_allclose(m.at_frequency_high_stable_m, m.amplitude_max_stable_m[:, j])
    np.testing.assert_allclose(m.at_frequency_low_stable_m, m.amplitude_min_stable_m[:, j])


def test_branch_pieces_split_at_folds_and_stability():
    # up 0..2 (stable), fold at 3, back down to 5 (unstable), fold at 5, up again (stable)
    omega = np.array([1.0, 2.0, 3.0, 4.0, 3.5, 3.0, 2.5, 3.5, 5.0])
    stable = np.array([1, 1, 1, 0, 0, 0, 0, 1, 1], bool)
    is_fold = np.array([0, 0, 0, 1, 0, 0, 1, 0, 0], bool)
    amp = np.arange(9.0)
    pieces = branch_pieces(omega, amp, stable, is_fold)
    assert [(p.start, p.stop, p.stable, p.upward) for p in pieces] == [
        (0, 3, True, True), (3, 6, False, False), (6, 8, True, True)]
    for p in pieces:
        assert np.all(np.diff(p.omega_rad_s) > 0)


def test_map_dataset_carries_units_and_round_trips(duffing_map, tmp_path):
    ds = duffing_map.to_dataset()
    assert ds["parameter"].attrs["units"] == "N" and ds["frequency"].attrs["units"] == "Hz"
    for name in ("amplitude_max_stable", "amplitude_min_stable", "amplitude_unstable",
                 "peak_amplitude", "at_frequency_low_stable"):
        assert ds[name].attrs["units"] == "m"
    assert "NaN" in ds["amplitude_unstable"].attrs["note"]
    back = load_dataset(save_dataset(ds, tmp_path / "map.nc"))
    np.testing.assert_array_equal(back["amplitude_min_stable"].values,
                                  ds["amplitude_min_stable"].values)
    assert list(back["fold_kind"].values[2]) == ["jump-down", "jump-up"]
    again = SensitivityMap.from_dataset(back)
    assert again.summary() == duffing_map.summary()
    np.testing.assert_array_equal(again.at_frequency_high_stable_m,
                                  duffing_map.at_frequency_high_stable_m)


FAIL_AT = []


def flaky_duffing(P):
    CALLS.append(P)
    if P in FAIL_AT:
        raise RuntimeError("interrupted")
    return Duffing(P=P)


def test_interrupted_map_resumes_and_computes_only_the_rest(tmp_path):
    values = [0.02, 0.05, 0.08, 0.11]
    kw = dict(harmonics=1, store=tmp_path)
    CALLS.clear()
    FAIL_AT[:] = [0.08]
    with pytest.raises(RuntimeError):
        sensitivity_map(flaky_duffing, "forcing", values, "N", RANGE, **kw)
    assert CALLS == [0.02, 0.05, 0.08]
    FAIL_AT.clear()
    CALLS.clear()
    m = sensitivity_map(flaky_duffing, "forcing", values, "N", RANGE, **kw)
    assert CALLS == [0.08, 0.11]  # the two finished values are read back, not recomputed
    assert (m.computed, m.reused) == (2, 2)
    CALLS.clear()
    again = sensitivity_map(flaky_duffing, "forcing", values, "N", RANGE, **kw)
    assert CALLS == [] and (again.computed, again.reused) == (0, 4)
    np.testing.assert_array_equal(again.amplitude_max_stable_m, m.amplitude_max_stable_m)
    # another input (the frequency range) is another study: nothing stale is reused
    other = sensitivity_map(flaky_duffing, "forcing", values[:1], "N", (0.6, 1.6), **kw)
    assert other.computed == 1


def test_parallel_map_equals_serial(tmp_path):
    serial = sensitivity_map(duffing, "forcing", [0.05, 0.1], "N", RANGE, harmonics=1)
    par = sensitivity_map(duffing, "forcing", [0.05, 0.1], "N", RANGE, harmonics=1, workers=2,
                          store=tmp_path)
    np.testing.assert_allclose(par.amplitude_max_stable_m, serial.amplitude_max_stable_m,
                               rtol=1e-12)


# -- the rig-like analytic law: static load through the loader ----------------------------------
CL = 260e-6
LAW = InverseSquareBearing.from_centred_stiffness(CL, 5e7, 7.3e3)
MASS = 213.0


def loaded_rig(load_kN, law=LAW):
    return OneMassAxialModel(MASS, (law, law), static_load_N=load_kN * 1e3, excitation_N=700.0)


def _loaded_stiffness(load_N):
    """Both bearings carry the load (loader on #1, shaft against #2): each sits where
    W(x) − W(cl − x) = load_N, W(h) = W0(h0/h)², and k = 2·(2a/x³ + 2a/(cl − x)³), a = W0·h0²."""
    a = LAW.reference_load_N * LAW.reference_film_m**2
    x = brentq(lambda x: a / x**2 - a / (CL - x)**2 - load_N, 1e-9 * CL, CL / 2 + 1e-30,
               xtol=1e-18)
    return 2 * (2 * a / x**3 + 2 * a / (CL - x)**3)


def test_static_load_stiffens_a_hardening_law_and_the_crest_follows():
    loads = [0.0, 2.0, 4.0, 6.0]
    m = sensitivity_map(functools.partial(loaded_rig), "static_load_kN", loads, "kN",
                        (2 * np.pi * 60, 2 * np.pi * 270), harmonics=5)
    expected = [np.sqrt(_loaded_stiffness(F * 1e3) / MASS) / (2 * np.pi) for F in loads]
    np.testing.assert_allclose(m.natural_frequency_Hz, expected, rtol=1e-8)
    assert np.all(np.diff(m.natural_frequency_Hz) > 0)
    assert np.all(np.diff(m.peak_frequency_Hz) > 0) and m.peak_interior.all()
    # the crest follows the linear resonance; at zero load the hardening bends it to the
    # right, and the bend shrinks as the load stiffens the films (amplitude/film falls) while
    # the squeeze damping (∝ 1/h³) grows and pulls the peak below √(k/m) (paper section 5.1)
    lean = m.peak_frequency_Hz / m.natural_frequency_Hz
    assert lean[0] > 1.05 and np.all(np.abs(lean - 1) < 0.15)
    assert np.all(np.diff(lean) < 0)
    # a stiffer, more damped film answers the same force with a smaller peak
    assert np.all(np.diff(m.peak_amplitude_m) < 0)


def test_bad_input_is_an_input_error():
    with pytest.raises(InputError, match="values"):
        sensitivity_map(duffing, "forcing", [], "N", RANGE)
    with pytest.raises(InputError, match="values"):
        sensitivity_map(duffing, "forcing", [0.1, 0.1], "N", RANGE)
    with pytest.raises(InputError, match="at_frequency_Hz"):
        sensitivity_map(duffing, "forcing", [0.1], "N", RANGE, at_frequency_Hz=10.0)
    with pytest.raises(InputError, match="omega_range"):
        sensitivity_map(duffing, "forcing", [0.1], "N", (1.6, 0.5))
    with pytest.raises(InputError, match="frequency_grid_Hz"):
        sensitivity_map(duffing, "forcing", [0.1], "N", RANGE, frequency_grid_Hz=[0.2, 0.1])


def test_figures_show_both_stable_solutions_and_the_unstable_branch(duffing_map):
    import matplotlib.pyplot as plt

    from thrustdyn.plots.waterfall import (
        plot_amplitude_at_frequency,
        plot_top_view,
        plot_waterfall_3d,
    )

    fig = plot_waterfall_3d(duffing_map)
    ax = fig.axes[0]
    dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--"
              and np.isfinite(np.asarray(ln.get_data_3d()[2], float)).any()]
    assert len(dashed) == 2  # the two folded responses have a middle branch
    top = plot_top_view(duffing_map)
    vlines = [ln for ln in top.axes[0].lines if ln.get_label().startswith("excitation")]
    assert len(vlines) == 1
    at = plot_amplitude_at_frequency(duffing_map)
    high, low, unstable = at.axes[0].lines[:3]
    np.testing.assert_allclose(high.get_ydata(), duffing_map.at_frequency_high_stable_m * 1e6)
    np.testing.assert_allclose(low.get_ydata(), duffing_map.at_frequency_low_stable_m * 1e6)
    for f in (fig, top, at):
        plt.close(f)


def test_legends_list_only_what_is_drawn(duffing_map):
    """A single-valued response (high = low, no unstable branch) is one 'stable' line, and a
    natural frequency outside the band drawn is a note, not a legend entry."""
    from types import SimpleNamespace

    import matplotlib.pyplot as plt

    from thrustdyn.plots.waterfall import plot_amplitude_at_frequency, plot_top_view

    low = np.asarray(duffing_map.at_frequency_low_stable_m)
    names = ("parameter", "parameter_units", "values", "frequency_Hz", "amplitude_max_stable_m",
             "peak_frequency_Hz", "peak_interior", "bistable_intervals_Hz", "at_frequency_Hz",
             "period_doublings")
    single = SimpleNamespace(
        **{n: getattr(duffing_map, n) for n in names},
        at_frequency_low_stable_m=low, at_frequency_high_stable_m=low,
        at_frequency_unstable_m=np.full_like(low, np.nan),
        natural_frequency_Hz=np.full(low.shape, 10.0 * duffing_map.frequency_Hz[-1]))
    single.bistable_intervals_Hz = tuple(() for _ in low)
    at = plot_amplitude_at_frequency(single)
    labels = [t.get_text() for t in at.axes[0].get_legend().get_texts()]
    assert labels == ["stable"]
    top = plot_top_view(single)
    labels = [t.get_text() for t in top.axes[0].get_legend().get_texts()]
    assert "linearised natural frequency" not in labels
    assert any("above this band" in t.get_text() for t in top.axes[0].texts)
    for f in (at, top):
        plt.close(f)
