"""The starved free pad's load-driven branch towards light loads (issue 20, item 2).

Findings these tests pin (bearing #2, 135 l/min per side, isothermal, 14000 rpm):
- with the pivot at mid-radius (the rig's assumption) the starved branch ends at a fold at a
  finite load, where the inlet layer just fills the leading-edge gap (fill fraction -> 1): the
  pad keeps a radial tilt (roll ~0.3 mrad) to hold its centre of pressure on the pivot;
- with the pivot at 58 % of the radial width, where the near-flat starved film's centre of
  pressure sits, pitch and roll vanish together and the branch runs to zero load, its pivot
  film rising monotonically to the flat gap the supply fills, h_sat = 2 Q_avail/(Ω r_m B).
"""

import numpy as np
import pytest

from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.errors import FilmClosureError
from thrustdyn.pad import OilSupply, PadSolverOptions, pad_grid, solve_pad_load
from thrustdyn.pad.cavitation import saturated_film_m, solve_mass_conserving
from thrustdyn.pad.reynolds import conductances, couette_rhs, flow_factors
from thrustdyn.pad.turbulence import LAMINAR_FLOW_COEFFICIENT
from thrustdyn.units import l_min_to_m3_s, rpm_to_rad_s

OIL = build_lubricant("ISO VG32")
ISOTHERMAL = PadSolverOptions(thermal=False)
RUN = dict(speed_rad_s=rpm_to_rad_s(14000.0), inlet_temperature_K=328.15, options=ISOTHERMAL)
SUPPLY = OilSupply(inlet_layer="film-fraction", flow_m3_s=l_min_to_m3_s(135.0), per="side")  # 270 l/min, split equally


def _branch(geometry, loads_kN):
    sol, out = None, []
    for w in loads_kN:
        sol = solve_pad_load(geometry, OIL, load_N=1e3 * w / geometry.n_pads, initial_guess=sol,
                             supply=SUPPLY, **RUN)
        out.append(sol)
    return out


def test_saturation_film_is_the_flat_gap_of_a_sector_pad():
    """Σ_i c_i Ω r_i Δr/2 = Ω (R_o² − R_i²)/4 = Ω r_m B/2 exactly (trapezoid rule on r)."""
    geometry = build_pad_geometry("decamillo-2")
    q = SUPPLY.available_per_pad_m3_s(geometry.n_pads, 0.0)
    h_sat = saturated_film_m(pad_grid(geometry, ISOTHERMAL), q, RUN["speed_rad_s"])
    closed = 2.0 * q / (RUN["speed_rad_s"] * geometry.mean_radius_m * geometry.radial_width_m)
    assert h_sat == pytest.approx(closed, rel=1e-12)
    assert h_sat == pytest.approx(57.55e-6, rel=1e-3)


def test_off_centre_pivot_branch_runs_to_zero_load_at_the_saturation_film():
    geometry = build_pad_geometry("decamillo-2").model_copy(update={"pivot_radial_fraction": 0.58})
    q = SUPPLY.available_per_pad_m3_s(geometry.n_pads, 0.0)
    h_sat = 2.0 * q / (RUN["speed_rad_s"] * geometry.mean_radius_m * geometry.radial_width_m)
    loads = [40.0, 20.0, 10.0, 5.0, 2.0, 1.0]
    films = np.array([s.film_pivot_m for s in _branch(geometry, loads)])
    assert np.all(np.diff(films) > 0)  # W(h) monotone: lighter load, thicker film
    assert np.all(films < h_sat)
    # W → 0 linearly in h_sat − h: extrapolating the two lightest points lands on h_sat
    h0 = films[-1] + (films[-1] - films[-2]) * loads[-1] / (loads[-2] - loads[-1])
    assert h0 == pytest.approx(h_sat, rel=2e-3)


def test_mid_radius_pivot_branch_ends_at_a_fold_with_a_filled_inlet():
    geometry = build_pad_geometry("decamillo-2")
    sols = _branch(geometry, [40.0, 30.0])
    fills = [s.inlet_fill_fraction for s in sols]
    assert fills[0] < fills[1] < 1.0 and fills[1] > 0.99  # the inlet nearly filled
    assert sols[1].roll_rad > 2.0 * sols[1].pitch_rad  # the pad held rolled
    with pytest.raises(FilmClosureError) as info:
        solve_pad_load(geometry, OIL, load_N=27e3 / geometry.n_pads, initial_guess=sols[1],
                       supply=SUPPLY, **RUN)
    assert info.value.what == "supply_flow_m3_s"


def test_held_starved_inlet_equals_the_complementarity_and_signs_an_overfilled_one():
    geometry = build_pad_geometry("decamillo-2")
    grid = pad_grid(geometry, ISOTHERMAL)
    omega = RUN["speed_rad_s"]
    h = 50e-6 + 20e-6 * (1.0 - grid.theta2d / grid.theta_rad[-1])  # converging wedge
    mu = np.full(grid.shape, float(OIL.dynamic_viscosity_Pa_s(328.15)))
    g_r, g_t = flow_factors(grid, h, mu, LAMINAR_FLOW_COEFFICIENT, LAMINAR_FLOW_COEFFICIENT)
    cond, b = conductances(grid, g_r, g_t), couette_rhs(grid, h, omega)
    demand = solve_mass_conserving(grid, cond, b, h, omega, 0.0, None).leading_edge_inflow_m3_s
    for q, starved in ((0.6 * demand, True), (1.2 * demand, False)):
        free = solve_mass_conserving(grid, cond, b, h, omega, 0.0, q)
        held = solve_mass_conserving(grid, cond, b, h, omega, 0.0, q, inlet_starved=True)
        assert held.leading_edge_inflow_m3_s == pytest.approx(q, rel=1e-9)
        if starved:
            assert free.inlet_void > 0.0
            assert held.inlet_void == pytest.approx(free.inlet_void, rel=1e-9)
            np.testing.assert_allclose(held.pressure_Pa, free.pressure_Pa, rtol=1e-8,
                                       atol=1e-9 * free.pressure_Pa.max())
        else:
            assert free.inlet_void == 0.0 and held.inlet_void < 0.0
