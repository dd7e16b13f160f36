"""Speed-ups of the stability map that must not change it: the secant predictor along a row
(``maps.extrapolated_operating_point``) and the single-threaded BLAS of the banded pad solves
(``pad.banded.one_blas_thread``)."""

import os
import subprocess
import sys

import numpy as np
import pytest

from thrustdyn.case import build_bearing
from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability import pad_stability, stability_map
from thrustdyn.models.pad_stability.maps import extrapolated_operating_point
from thrustdyn.pad import PadSolverOptions

COARSE = PadSolverOptions(n_r=11, n_theta=15)


def _bearing(clearance_um=500.0):
    return build_bearing("decamillo-2", clearance_um=clearance_um, speed_rpm=14000.0,
                         inlet_temperature_C=55.0, pad_options=COARSE)


@pytest.fixture(scope="module")
def three_points():
    """Cold (no warm start) solutions at 1.5, 3 and 4.5 kN."""
    bearing = _bearing()
    return bearing, [pad_stability(bearing, rotor_mass_kg=213.0, load_N=load)
                     for load in (1500.0, 3000.0, 4500.0)]


def test_extrapolated_operating_point_is_the_secant_and_predicts_the_next_point(three_points):
    _, (r0, r1, r2) = three_points
    p0, p1, p2 = (r.operating_point for r in (r0, r1, r2))
    guess = extrapolated_operating_point(p0, p1, 1.0)
    assert guess.load_N == pytest.approx(4500.0)
    for a, b, g, true in zip(p0.sides, p1.sides, guess.sides, p2.sides):
        assert g.film_m == pytest.approx(2 * b.film_m - a.film_m, rel=1e-14)
        assert g.pad_load_N == pytest.approx(2 * b.pad_load_N - a.pad_load_N, rel=1e-14)
        assert g.solution.pitch_rad == pytest.approx(
            2 * b.solution.pitch_rad - a.solution.pitch_rad, rel=1e-12)
        np.testing.assert_allclose(g.solution.temperature_K,
                                   2 * b.solution.temperature_K - a.solution.temperature_K,
                                   rtol=1e-14)
        # a predictor: much closer to the solved next point than the last point is
        assert abs(g.film_m - true.film_m) < 0.2 * abs(b.film_m - true.film_m)
        assert (np.max(np.abs(g.solution.temperature_K - true.solution.temperature_K))
                < 0.5 * np.max(np.abs(b.solution.temperature_K - true.solution.temperature_K)))


def test_map_row_with_the_predictor_equals_cold_single_points(three_points):
    bearing, cold = three_points
    loads = [0.0, 1500.0, 3000.0, 4500.0]  # the last two points start from the secant
    m = stability_map(bearing, ("clearance_m", [bearing.clearance_m]), ("load_N", loads),
                      rotor_mass_kg=213.0, workers=1)
    assert m.solved.all()
    for j, result in zip((1, 2, 3), cold):
        ld = result.least_damped
        assert m.damping_ratio[0, j] == pytest.approx(ld.damping_ratio, rel=1e-6)
        assert m.frequency_Hz[0, j] == pytest.approx(ld.frequency_Hz, rel=1e-6)
        assert m.growth_rate_1_s[0, j] == pytest.approx(ld.growth_rate_1_s, rel=1e-6)


def test_map_row_from_the_bearing_curves_equals_cold_points_with_fewer_pad_solves(
        three_points, tmp_path, monkeypatch):
    # the row starts from the bearing's curves (stability_map row_curves)
    import thrustdyn.models.pad_stability.operating_point as operating_point

    bearing, cold = three_points
    loads = [0.0, 1500.0, 3000.0, 4500.0]
    solves = []
    real = operating_point._solve_side
    monkeypatch.setattr(operating_point, "_solve_side",
                        lambda *a: solves.append(1) or real(*a))
    from thrustdyn.bearing import compute_curves

    curves = compute_curves(bearing, n_positions=21, workers=1, cache_dir=tmp_path / "cache")
    maps = {}
    for start in (None, 21):
        solves.clear()
        maps[start] = stability_map(
            bearing, ("clearance_m", [bearing.clearance_m]), ("load_N", loads),
            rotor_mass_kg=213.0, workers=1, row_curves=None if start is None else [curves])
        maps[start, "solves"] = len(solves)
    m = maps[21]
    assert m.solved.all()
    for j, result in zip((1, 2, 3), cold):  # the same state, within the Newton tolerances
        ld = result.least_damped
        assert m.damping_ratio[0, j] == pytest.approx(ld.damping_ratio, rel=1e-6)
        assert m.frequency_Hz[0, j] == pytest.approx(ld.frequency_Hz, rel=1e-6)
    # the row's own solves (13 against 19 when written, on a 9-position sine grid; a third
    # with 41-position curves; a coarse film lattice, q = 2 at 9 positions, starts farther)
    assert maps[21, "solves"] < maps[None, "solves"]
    with pytest.raises(InputError, match="row_curves"):  # a row of speeds is no one bearing
        stability_map(bearing, ("clearance_m", [bearing.clearance_m]),
                      ("speed_rad_s", [1400.0, 1500.0]), rotor_mass_kg=213.0, workers=1,
                      row_curves=[curves])


_PROBE = """
from threadpoolctl import threadpool_info
from thrustdyn.pad.banded import one_blas_thread  # sets the threads at import
print(sorted({lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"}))
"""


def test_banded_solves_run_on_one_blas_thread():
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                         text=True, check=True).stdout.strip()
    if out == "[]":
        pytest.skip("no BLAS library that threadpoolctl controls")
    assert out == "[1]"


def test_a_map_of_two_bearings_taking_one_bearings_states_equals_solving_both():
    # each bearing carries the whole thrust (A6): bearing #2's static states from its own map
    # are its states in the map of both; taken as they are, the map is the one solving both
    from thrustdyn.models.pad_stability import shaft_pad_stability

    two = {"b1": build_bearing("decamillo-1", clearance_um=500.0, speed_rpm=14000.0,
                               inlet_temperature_C=55.0, pad_options=COARSE),
           "b2": _bearing()}
    grid = (("clearance_m", [500e-6]), ("load_N", [0.0, 3000.0]))
    alone = stability_map({"b2": two["b2"]}, *grid, rotor_mass_kg=213.0, workers=1,
                          keep_operating_points=True)
    assert alone.operating_points[0][1]["b2"].load_N == 3000.0
    solved = stability_map(two, *grid, rotor_mass_kg=213.0, workers=1)
    taken = stability_map(two, *grid, rotor_mass_kg=213.0, workers=1,
                          static_states=alone.operating_points)
    np.testing.assert_array_equal(taken.damping_ratio, solved.damping_ratio)
    np.testing.assert_array_equal(taken.frequency_Hz, solved.frequency_Hz)
    assert solved.operating_points is None
    with pytest.raises(InputError):  # a state of another load is refused
        shaft_pad_stability(two, rotor_mass_kg=213.0, load_N=1000.0,
                            static_states=alone.operating_points[0][1])
    with pytest.raises(InputError):  # one bearing: no states to take
        stability_map(two["b2"], *grid, rotor_mass_kg=213.0, workers=1,
                      static_states=alone.operating_points)
