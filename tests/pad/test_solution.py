"""A pad solution read back from its NetCDF file (PadSolution.to_dataset -> save -> load ->
from_dataset): the stage files of the pad maps are results the plots can redraw."""

import numpy as np

from support.round_trip import assert_same_result, round_trip
from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.pad import PadSolverOptions, pad_grid, solve_pad_film
from thrustdyn.pad.supply import OilSupply

RUN = dict(speed_rad_s=1466.1, inlet_temperature_K=328.15)


def test_pad_solution_round_trip(tmp_path):
    geometry, oil = build_pad_geometry("decamillo-1"), build_lubricant("ISO VG32")
    options = PadSolverOptions(thermal=False)
    grid = pad_grid(geometry, options)
    offset = 2e-6 * (grid.r2d - grid.r2d.mean()) / np.ptp(grid.r2d)  # a collar tilt plane
    sol = solve_pad_film(geometry, oil, film_m=80e-6, options=options, film_offset_m=offset,
                         **RUN)
    assert sol.supply_flow_m3_s is None and np.any(sol.film_offset_m)
    assert_same_result(sol, round_trip(sol, tmp_path, "flooded.nc"))
    fed = solve_pad_film(geometry, oil, film_m=80e-6, options=options,
                         supply=OilSupply(flow_m3_s=1e-3, per="pad"), **RUN)
    assert fed.supply_flow_m3_s is not None
    assert_same_result(fed, round_trip(fed, tmp_path, "fed.nc"))
