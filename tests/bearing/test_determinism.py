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


def test_a_side_table_has_the_same_bits_alone_or_with_other_clearances():
    # a side's films are lattice nodes solved along fixed blocks: the table of 600 µm does not
    # depend on whether 260 µm was asked with it, and where the two tables overlap they hold
    # the same films with the same values (solved once)
    from thrustdyn.bearing.compute import compute_curves_many

    options = PadSolverOptions(n_r=7, n_theta=9, thermal=False)
    bearings = [build_bearing("decamillo-1", clearance_um=cl, speed_rpm=14000.0,
                              inlet_temperature_C=55.0, pad_options=options)
                for cl in (260.0, 600.0)]
    both = compute_curves_many(bearings, n_positions=21, workers=1, use_cache=False)
    alone = compute_curves(bearings[1], n_positions=21, workers=2, use_cache=False)
    np.testing.assert_array_equal(alone.direct.film_m, both[1].direct.film_m)
    np.testing.assert_array_equal(alone.direct.load_N, both[1].direct.load_N)
    np.testing.assert_array_equal(alone.direct.damping_N_s_m, both[1].direct.damping_N_s_m)
    small, large = both[0].direct, both[1].direct
    common, i, j = np.intersect1d(small.film_m, large.film_m, return_indices=True)
    assert common.size >= 5
    np.testing.assert_array_equal(small.load_N[i], large.load_N[j])
