"""tools/compare_run.py on small synthetic run folders: its ``--roundoff`` rules for mode shapes
(equal up to a complex factor, by the MAC) and for quantities that are zero in exact
arithmetic (round-off of a related scale)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

TOOL = Path(__file__).resolve().parents[2] / "tools" / "compare_run.py"


@pytest.fixture(scope="module")
def compare_run():
    spec = importlib.util.spec_from_file_location("compare_run", TOOL)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _run(folder: Path, datasets: dict[str, xr.Dataset]) -> Path:
    for rel, ds in datasets.items():
        path = folder / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        ds.to_netcdf(path)
    return folder


def _modes(shape: np.ndarray, undamped: np.ndarray | None = None) -> xr.Dataset:
    """A chain-like modes file: complex shapes (dof, mode), real undamped shapes."""
    data = {"shape_real": (("dof", "mode"), shape.real, {"units": "1"}),
            "shape_imag": (("dof", "mode"), shape.imag, {"units": "1"}),
            "natural_frequency": ("mode", np.array([120.0, 480.0]), {"units": "Hz"})}
    if undamped is not None:
        data["undamped_shape"] = (("dof", "undamped_mode"), undamped, {"units": "1"})
    return xr.Dataset(data)


SHAPE = np.array([[1.0 + 0.0j, 0.3 - 0.2j], [0.5 + 0.1j, -1.0 + 0.0j], [0.2 - 0.05j, 0.7 + 0.4j]])


def _compare(compare_run, tmp_path, ref: dict, run: dict, *flags) -> int:
    a = _run(tmp_path / "ref", ref)
    b = _run(tmp_path / "run", run)
    return compare_run.main([str(a), str(b), *flags])


def test_a_mode_shape_times_a_complex_factor_passes(compare_run, tmp_path, capsys):
    factors = np.array([np.exp(0.7j) * 2.5, -0.4j])  # one per mode
    undamped = np.array([[1.0, 0.2], [0.6, -1.0], [0.1, 0.5]])
    ref = {"chain/modes.nc": _modes(SHAPE, undamped)}
    run = {"chain/modes.nc": _modes(SHAPE * factors, -3.0 * undamped)}
    assert _compare(compare_run, tmp_path, ref, run, "--roundoff") == 0
    # the strict comparison sees the different normalisation
    assert compare_run.main([str(tmp_path / "ref"), str(tmp_path / "run")]) == 1
    assert "shape_real" in capsys.readouterr().out


def test_a_different_mode_shape_fails(compare_run, tmp_path, capsys):
    other = SHAPE.copy()
    other[2, 1] += 0.05  # one component of the second mode moved by 5 %
    ref = {"chain/modes.nc": _modes(SHAPE)}
    run = {"chain/modes.nc": _modes(other * np.exp(0.3j))}
    assert _compare(compare_run, tmp_path, ref, run, "--roundoff") == 1
    out = capsys.readouterr().out
    assert "mode shapes along mode" in out and "(mode 1)" in out


def test_the_parts_of_a_lateral_shape_are_one_vector(compare_run):
    """u, v, θx, θy along one mode dimension: a factor on one part alone is a different shape."""
    z = np.arange(3.0)
    parts = {p: (np.outer(z + 1.0, [1.0, 2.0]) * (1 + k)) + 0.0j
             for k, p in enumerate(("shape_u", "shape_v", "shape_theta_x", "shape_theta_y"))}

    def dataset(scale_v):
        data = {}
        for p, values in parts.items():
            values = values * (scale_v if p == "shape_v" else 1.0)
            data[f"{p}_real"] = (("z", "mode"), values.real)
            data[f"{p}_imag"] = (("z", "mode"), values.imag)
        return xr.Dataset(data)

    ref = dataset(1.0)
    sets = compare_run.mode_shape_sets(ref)
    assert list(sets) == ["mode"] and len(sets["mode"]) == 8
    same = compare_run.modal_assurance(compare_run.mode_shapes(dataset(1.0), sets["mode"], "mode"),
                                       compare_run.mode_shapes(ref, sets["mode"], "mode"))
    np.testing.assert_allclose(same, 1.0, rtol=0, atol=1e-15)
    skewed = compare_run.modal_assurance(compare_run.mode_shapes(dataset(-1.0), sets["mode"], "mode"),
                                         compare_run.mode_shapes(ref, sets["mode"], "mode"))
    assert np.all(skewed < 0.9)


def _lateral(growth_1_s: np.ndarray, damping: np.ndarray) -> xr.Dataset:
    return xr.Dataset({"frequency": ("mode", np.array([150.0, 400.0]), {"units": "Hz"}),
                       "growth_rate": ("mode", growth_1_s, {"units": "1/s"}),
                       "damping_ratio": ("mode", damping, {"units": "1"})})


def test_a_zero_quantity_with_roundoff_passes(compare_run, tmp_path):
    """An undamped rotor: growth rates and damping ratios are round-off of ω and of 1."""
    ref = {"lateral/modes.nc": _lateral(np.array([3e-10, -1e-10]), np.array([3e-13, 0.0]))}
    run = {"lateral/modes.nc": _lateral(np.array([-2e-10, 4e-11]), np.array([-1e-13, 2e-13]))}
    assert _compare(compare_run, tmp_path, ref, run, "--roundoff") == 0
    # relative to their own (round-off) size they differ entirely
    assert compare_run.main([str(tmp_path / "ref"), str(tmp_path / "run")]) == 1


def test_a_real_difference_of_a_zero_quantity_fails(compare_run, tmp_path, capsys):
    ref = {"lateral/modes.nc": _lateral(np.array([3e-10, -1e-10]), np.array([3e-13, 0.0]))}
    run = {"lateral/modes.nc": _lateral(np.array([3e-10, -2.5]), np.array([3e-13, 0.0]))}
    assert _compare(compare_run, tmp_path, ref, run, "--roundoff") == 1
    assert "growth_rate (zero quantity, scale 2.51e+03)" in capsys.readouterr().out


def test_a_nonzero_quantity_stays_relative(compare_run, tmp_path, capsys):
    """A damped rotor's damping ratios are not round-off of 1: compared relatively (1e-10)."""
    ref = {"lateral/modes.nc": _lateral(np.array([-20.0, -5.0]), np.array([0.02, 2e-3]))}
    run = {"lateral/modes.nc": _lateral(np.array([-20.0, -5.0]), np.array([0.02, 2e-3 + 1e-11]))}
    assert _compare(compare_run, tmp_path, ref, run, "--roundoff") == 1
    assert "damping_ratio: relative difference" in capsys.readouterr().out


def test_pad_moments_are_measured_against_load_times_radius(compare_run):
    ds = xr.Dataset({"moment_residual_Nm": ((), 2e-9, {"units": "N m"}),
                     "load_N": ((), 1500.0, {"units": "N"}),
                     "r": ("r", np.linspace(0.05, 0.125, 4), {"units": "m"})})
    assert compare_run.zero_quantity_scale("moment_residual_Nm", ds) == pytest.approx(187.5)
    assert compare_run.zero_quantity_scale("load_N", ds) is None


def test_a_zero_quantity_in_the_units_of_its_neighbours(compare_run):
    """A lateral force's axial response of an aligned collar, beside the probe's (same units)."""
    ds = xr.Dataset({"probe_magnitude": ("f", np.array([1e-8, 3e-8]), {"units": "m/N"}),
                     "collar_axial_magnitude": ("f", np.array([1e-24, 4e-25]), {"units": "m/N"}),
                     "stable": ("f", np.array([0, 0], dtype=np.int8), {"units": "1"})})
    assert compare_run.zero_quantity_scale("collar_axial_magnitude", ds) == pytest.approx(3e-8)
    assert compare_run.zero_quantity_scale("probe_magnitude", ds) is None
    assert compare_run.zero_quantity_scale("stable", ds) is None  # integers are exact


def test_the_reference_run_agrees_with_itself(compare_run, capsys):
    reference = TOOL.parent / "reference-run"
    assert compare_run.main([str(reference), str(reference), "--roundoff"]) == 0
    assert "0 differences" in capsys.readouterr().out


def _receptance(tilt, phase, floor: bool) -> xr.Dataset:
    """A receptance file: the probe's magnitude and the collar tilt's, with its phase."""
    attrs = ({"noise_floor_kind": "linear response", "noise_floor_relative": 1e-12,
              "noise_floor_rule": "why"} if floor else {})
    return xr.Dataset({
        "probe_magnitude": ("f", np.array([4e-10, 3e-10]), {"units": "m/N", **attrs}),
        "collar_tilt_magnitude": ("f", np.asarray(tilt, float), {"units": "rad/N", **attrs}),
        "collar_tilt_phase": ("f", np.asarray(phase, float), {"units": "rad"})})


def test_a_floored_entry_matches_noise_of_the_reference(compare_run, tmp_path):
    """Zero by symmetry: the reference's round-off (1e-25) is at or below the floor, the run
    stores 0 and a NaN phase under it."""
    ref = {"coupled/receptance.nc": _receptance([1.3e-25, 2e-26], [1.2, -2.9], floor=False)}
    run = {"coupled/receptance.nc": _receptance([0.0, 0.0], [np.nan, np.nan], floor=True)}
    assert _compare(compare_run, tmp_path, ref, run, "--roundoff") == 0
    assert compare_run.main([str(tmp_path / "ref"), str(tmp_path / "run")]) == 1


def test_a_floored_entry_that_was_a_value_fails(compare_run, tmp_path, capsys):
    """A physical tilt (1e-12 rad/N, far above 1e-12 of the probe's 4e-10) stored as 0 fails."""
    ref = {"coupled/receptance.nc": _receptance([1e-12, 2e-26], [1.2, -2.9], floor=False)}
    run = {"coupled/receptance.nc": _receptance([0.0, 0.0], [np.nan, np.nan], floor=True)}
    assert _compare(compare_run, tmp_path, ref, run, "--roundoff") == 1
    assert "collar_tilt_magnitude" in capsys.readouterr().out
