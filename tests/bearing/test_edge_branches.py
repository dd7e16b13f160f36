"""A run's branch films (a float's edge film beside its lattice neighbour): each warm-started
from the solution the run carries after its k-th film, never carried on."""

import numpy as np

from thrustdyn.bearing.side_curve import solve_side_run
from thrustdyn.case import build_bearing
from thrustdyn.pad import PadSolverOptions


def _task(bearing, films, branches=None):
    side = (bearing.direct, bearing.lubricant, tuple(films), bearing.speed_rad_s,
            bearing.inlet_temperature_K, bearing.pad_options, True, None)
    return side if branches is None else (*side, tuple(branches))


def test_a_branch_film_starts_from_its_neighbour_and_leaves_the_run_alone():
    options = PadSolverOptions(n_r=7, n_theta=9, thermal=True)
    bearing = build_bearing("decamillo-1", clearance_um=260.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, pad_options=options)
    films, edge = (60e-6, 50e-6, 42e-6), 47e-6
    with_branch = solve_side_run(_task(bearing, films, [(1, edge)]))
    run = solve_side_run(_task(bearing, films))
    # the run's rows are those of the run without the branch (the branch is not carried on)
    np.testing.assert_array_equal(with_branch[:3], run)
    # the branch is the film solved right after the neighbour it starts from
    np.testing.assert_array_equal(with_branch[3], solve_side_run(_task(bearing, films[:2]
                                                                       + (edge,)))[2])
    # and it is the film's equilibrium: a cold solve agrees within the solver's tolerances
    cold = solve_side_run(_task(bearing, (edge,)))[0]
    np.testing.assert_allclose(with_branch[3, :7], cold[:7], rtol=1e-7)
