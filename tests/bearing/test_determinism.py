"""The bearing curves have the same bits whatever the number of workers: each film's solve
starts from the same neighbour (fixed runs, bearing.compute.side_runs)."""

import numpy as np
import pytest

from thrustdyn.bearing import compute_curves
from thrustdyn.bearing.compute import RUN_FILMS, side_runs
from thrustdyn.case import build_bearing
from thrustdyn.pad import PadSolverOptions


@pytest.mark.parametrize("thermal", [False, True])
def test_one_and_two_workers_give_the_same_bits(thermal):
    options = PadSolverOptions(n_r=7, n_theta=9, thermal=thermal)
    bearing = build_bearing("decamillo-1", clearance_um=260.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, pad_options=options)
    one, two = (compute_curves(bearing, n_positions=41, workers=w, use_cache=False)
                for w in (1, 2))
    for side in ("direct", "reverse"):
        a, b = getattr(one, side), getattr(two, side)
        np.testing.assert_array_equal(a.load_N, b.load_N)
        np.testing.assert_array_equal(a.damping_N_s_m, b.damping_N_s_m)


def test_runs_depend_on_the_films_only():
    assert [side_runs(n) for n in (5, 2 * RUN_FILMS, 2 * RUN_FILMS + 1, 41, 401)] == \
        [2, 2, 4, 4, 38]
