"""The end of a directed side's starved branch is located in load, not left where the load
sequence stops (issue 20: the face stiffness and the jump at a dead band's edge must not depend
on the table's resolution). Bearing #2, 135 l/min per side (270 l/min split equally),
isothermal, coarse pad grid."""

import numpy as np
import pytest

import thrustdyn.bearing.side_curve as side_curve
from thrustdyn.case import build_bearing
from thrustdyn.pad import PadSolverOptions, solve_pad_load
from thrustdyn.pad.solver import STARVED_END_RTOL
from thrustdyn.errors import ConvergenceError, FilmClosureError, SupplyTooSmallError

OPTIONS = PadSolverOptions(thermal=False, n_r=9, n_theta=13)


@pytest.fixture(scope="module")
def bearing():
    return build_bearing("decamillo-2", clearance_um=260.0, speed_rpm=14000.0,
                         inlet_temperature_C=55.0, pad_options=OPTIONS, flow_l_min=270.0,
                         lubrication="directed", inlet_layer="film-fraction")  # the fold's layer


def _end(bearing, ratio, monkeypatch):
    monkeypatch.setattr(side_curve, "STARVED_LOAD_RATIO", ratio)
    films, rows, at_fold = side_curve.starved_branch(bearing, bearing.direct, 50e-6, False)
    assert at_fold and films.size >= 3
    assert np.all(np.diff(films) > 0) and np.all(np.diff(rows[:, 0]) < 0)  # W(h) monotone
    return float(films[-1]), float(rows[-1, 0])


def test_the_branch_end_does_not_depend_on_the_load_step(bearing, monkeypatch):
    ends = [_end(bearing, r, monkeypatch) for r in (0.85, 0.7, 0.9)]
    films, loads = np.array(ends).T
    # one step of 10-30 % in load would leave the end anywhere within that step
    assert loads.max() / loads.min() - 1.0 <= 3 * STARVED_END_RTOL
    assert np.ptp(films) <= 2e-3 * films.mean()
    # and no lighter load has a starved equilibrium next to the end
    geometry = bearing.direct
    run = dict(speed_rad_s=bearing.speed_rad_s, inlet_temperature_K=bearing.inlet_temperature_K,
               options=bearing.pad_options, supply=bearing.oil_supply)
    start = solve_pad_load(geometry, bearing.lubricant, load_N=loads.min() * 1.05, **run)
    try:
        past = solve_pad_load(geometry, bearing.lubricant, load_N=loads.min() * 0.95,
                              initial_guess=start, **run)
    except (FilmClosureError, ConvergenceError):
        return
    assert past.film_pivot_m <= start.film_pivot_m  # a solve off the branch, not along it


def test_the_pad_command_names_the_same_end_for_any_lighter_load(bearing):
    geometry = bearing.direct
    run = dict(speed_rad_s=bearing.speed_rad_s, inlet_temperature_K=bearing.inlet_temperature_K,
               options=bearing.pad_options, supply=bearing.oil_supply)
    lightest = []
    for w in (50.0, 200.0):  # per pad, both below the branch's end
        with pytest.raises(SupplyTooSmallError) as info:
            solve_pad_load(geometry, bearing.lubricant, load_N=w, **run)
        lightest.append(info.value.facts["lightest_load_N"])
    assert lightest[0] == pytest.approx(lightest[1], rel=3 * STARVED_END_RTOL)
