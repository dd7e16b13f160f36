"""The radial distribution of a directed supply's oil at a starved leading edge (issue 20,
item 2): the uniform-thickness inlet layer (``OilSupply.inlet_layer``, pad/cavitation.py).

Checked against closed forms (flat films, the flat gap the supply fills), against the
film-fraction inlet where the two coincide (a leading-edge gap uniform in r with the meniscus
inside the pad), against finite differences of the solves (the exact linearisation), and on
the rig's bearing #2 at 270 l/min, whose starved branch with the mid-radius pivot ends at a
fold with the film-fraction inlet and runs to zero load with the uniform layer.
"""

import numpy as np
import pytest

from thrustdyn.case import build_bearing, build_lubricant, build_pad_geometry
from thrustdyn.errors import InputError
from thrustdyn.pad import (
    OilSupply, PadSolverOptions, pad_dynamic_coefficients, pad_grid, solve_pad_film,
    solve_pad_load,
)
from thrustdyn.pad.cavitation import (
    layer_demand_m3_s, saturated_film_m, solve_mass_conserving,
)
from thrustdyn.pad.reynolds import conductances, couette_rhs, flow_factors
from thrustdyn.pad.turbulence import LAMINAR_FLOW_COEFFICIENT
from thrustdyn.units import l_min_to_m3_s, rpm_to_rad_s

OIL = build_lubricant("ISO VG32")
OMEGA = rpm_to_rad_s(14000.0)
ISOTHERMAL = PadSolverOptions(thermal=False)
RUN = dict(speed_rad_s=OMEGA, inlet_temperature_K=328.15)
UNIFORM = OilSupply(flow_m3_s=l_min_to_m3_s(135.0), per="side", inlet_layer="uniform-thickness")
GEO2 = build_pad_geometry("decamillo-2")


def _film_system(grid, h):
    mu = np.full(grid.shape, float(OIL.dynamic_viscosity_Pa_s(328.15)))
    g_r, g_t = flow_factors(grid, h, mu, LAMINAR_FLOW_COEFFICIENT, LAMINAR_FLOW_COEFFICIENT)
    return conductances(grid, g_r, g_t), couette_rhs(grid, h, OMEGA)


def _h_sat(geometry, supply=UNIFORM):
    """The closed form 2 Q_avail/(Ω r_m B) of the flat gap the supply fills."""
    q = supply.available_per_pad_m3_s(geometry.n_pads, 0.0)
    return 2.0 * q / (OMEGA * geometry.mean_radius_m * geometry.radial_width_m)


@pytest.mark.parametrize("ratio", [0.8, 1.0, 1.25])
def test_flat_films_take_the_closed_form_layer(ratio):
    """A flat film h carries no pressure: thinner than the layer every row is full and draws
    its Couette flow Q·h/h_sat (the rest rejected); thicker, every row draws all of the layer,
    void σ = 1 − h_sat/h (closed form)."""
    grid = pad_grid(GEO2, ISOTHERMAL)
    q = UNIFORM.available_per_pad_m3_s(GEO2.n_pads, 0.0)
    h_sat = _h_sat(GEO2)
    assert saturated_film_m(grid, q, OMEGA) == pytest.approx(h_sat, rel=1e-12)
    h = np.full(grid.shape, ratio * h_sat)
    cond, b = _film_system(grid, h)
    sol = solve_mass_conserving(grid, cond, b, h, OMEGA, 0.0, q, inlet_layer="uniform-thickness")
    assert np.max(np.abs(sol.pressure_Pa)) == 0.0
    assert sol.inlet_layer_m == pytest.approx(h_sat, rel=1e-12)
    sigma = max(0.0, 1.0 - 1.0 / ratio)
    np.testing.assert_allclose(sol.inlet_voids, sigma, atol=1e-12)
    assert sol.leading_edge_inflow_m3_s == pytest.approx(q * min(ratio, 1.0), rel=1e-12)


def _rolled_wedge(grid, roll_um):
    """A converging wedge whose leading-edge gap grows outwards by roll_um over the width."""
    r = grid.r2d
    r_m = 0.5 * (grid.r_m[0] + grid.r_m[-1])
    return (50e-6 + 20e-6 * (1.0 - grid.theta2d / grid.theta_rad[-1])
            + roll_um * 1e-6 * (r - r_m) / (grid.r_m[-1] - grid.r_m[0]))


def test_each_row_takes_at_most_the_layer_and_a_starved_row_all_of_it():
    grid = pad_grid(GEO2, ISOTHERMAL)
    h = _rolled_wedge(grid, 30.0)
    cond, b = _film_system(grid, h)
    flooded = solve_mass_conserving(grid, cond, b, h, OMEGA, 0.0, None)
    q_layer = layer_demand_m3_s(grid, cond, flooded.pressure_Pa, h, OMEGA)
    w = 0.5 * OMEGA * grid.dr_m * grid.r_m  # Ω r_i Δr/2
    # above the layer demand the flooded film is the solution (every row fed)
    fed = solve_mass_conserving(grid, cond, b, h, OMEGA, 0.0, 1.001 * q_layer,
                                inlet_layer="uniform-thickness")
    assert not fed.starved_rows.any()
    np.testing.assert_allclose(fed.pressure_Pa, flooded.pressure_Pa, rtol=1e-9,
                               atol=1e-12 * flooded.pressure_Pa.max())
    # the pad as a whole draws less than that: the layer demand is set by its hungriest row
    assert flooded.leading_edge_inflow_m3_s < q_layer
    q = 0.85 * q_layer
    sol = solve_mass_conserving(grid, cond, b, h, OMEGA, 0.0, q, inlet_layer="uniform-thickness")
    h_in = sol.inlet_layer_m
    row_flux = sol.oil_flux_theta_m3_s[1:-1, 0]
    rows = sol.starved_rows[1:-1]
    assert rows.any() and not rows.all()  # some rows starve, others are fed (a rolled pad)
    np.testing.assert_allclose(row_flux[rows], w[1:-1][rows] * h_in, rtol=1e-10)
    assert np.all(row_flux[~rows] <= w[1:-1][~rows] * h_in * (1 + 1e-10))
    assert np.all(sol.inlet_voids >= 0.0)
    assert np.all(sol.inlet_voids[1:-1][~rows] == 0.0)
    # the wide outer rows starve first (their gap is the widest)
    assert rows[-1] and not rows[0]


def test_uniform_layer_equals_the_film_fraction_inlet_on_a_radially_uniform_gap():
    """A pure pitch wedge, its inlet starved so far that the meniscus lies inside the pad: every
    row's void is 1 − h_in/h_LE, the same at every radius, which is the film-fraction inlet."""
    grid = pad_grid(GEO2, ISOTHERMAL)
    h = _rolled_wedge(grid, 0.0)
    cond, b = _film_system(grid, h)
    q = 0.5 * solve_mass_conserving(grid, cond, b, h, OMEGA, 0.0, None).leading_edge_inflow_m3_s
    uniform = solve_mass_conserving(grid, cond, b, h, OMEGA, 0.0, q, inlet_layer="uniform-thickness")
    fraction = solve_mass_conserving(grid, cond, b, h, OMEGA, 0.0, q)
    assert uniform.contact[1:-1, 1].all()  # the first nodes are in the starved zone
    np.testing.assert_allclose(uniform.pressure_Pa, fraction.pressure_Pa, rtol=1e-9,
                               atol=1e-12 * fraction.pressure_Pa.max())
    np.testing.assert_allclose(uniform.inlet_voids, fraction.inlet_void, rtol=1e-9)


def test_linearised_coefficients_of_the_uniform_layer_match_finite_differences():
    options = ISOTHERMAL
    base = solve_pad_film(GEO2, OIL, film_m=55e-6, options=options, **RUN)
    tilt = (base.pitch_rad, base.roll_rad + 1e-4)  # rolled: some rows starve, others not
    sol = solve_pad_film(GEO2, OIL, film_m=55e-6, options=options, tilt=tilt, supply=UNIFORM,
                         **RUN)
    assert 0.0 < sol.inlet_fill_fraction < 1.0
    k, c = pad_dynamic_coefficients(GEO2, OIL, sol, options)
    common = dict(options=options, supply=UNIFORM, **RUN)
    dh = 1e-7 * 55e-6  # small: a larger step moves a meniscus across a node (a kink)
    w = [solve_pad_film(GEO2, OIL, film_m=55e-6 + s * dh, tilt=tilt, **common).load_N
         for s in (1, -1)]
    assert k[0, 0] == pytest.approx(-(w[0] - w[1]) / (2 * dh), rel=1e-3)
    db = 1e-7 * tilt[1]
    m = [solve_pad_film(GEO2, OIL, film_m=55e-6, tilt=(tilt[0], tilt[1] + s * db), **common).load_N
         for s in (1, -1)]
    assert k[0, 2] == pytest.approx(-(m[0] - m[1]) / (2 * db), rel=1e-3)
    v = 1e-8
    ws = [solve_pad_film(GEO2, OIL, film_m=55e-6, tilt=tilt, squeeze_velocity_m_s=s * v,
                         **common).load_N for s in (1, -1)]
    assert c[0, 0] == pytest.approx(-(ws[0] - ws[1]) / (2 * v), rel=1e-3)


def test_bearing_2_at_270_l_min_solves_at_1_2_and_5_kN():
    """The case that refuses with the film-fraction inlet (its branch folds near 6.6 kN per
    side, THD): with the uniform layer the branch followed down from 40 kN carries every load,
    its film rising monotonically towards h_sat."""
    bearing = build_bearing("decamillo-2", clearance_um=600.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, flow_l_min=270.0,
                            inlet_layer="uniform-thickness")
    supply = bearing.side_supply("direct")
    sol, films = None, []
    for load_kN in (40.0, 5.0, 2.0, 1.0):
        sol = solve_pad_load(GEO2, OIL, load_N=1e3 * load_kN / GEO2.n_pads, initial_guess=sol,
                             supply=supply, **RUN)
        assert sol.load_N * GEO2.n_pads == pytest.approx(1e3 * load_kN, rel=1e-9)
        assert sol.inlet_fill_fraction < 1.0
        films.append(sol.film_pivot_m)
    assert np.all(np.diff(films) > 0.0)
    assert films[-1] < _h_sat(GEO2, supply)
    assert sol.inlet_layer_m == pytest.approx(_h_sat(GEO2, supply), rel=1e-12)


def test_mid_radius_branch_runs_to_zero_load_at_the_saturation_film():
    loads = np.geomspace(40.0, 0.05, 16)
    sol, films, rolls = None, [], []
    for w in loads:
        sol = solve_pad_load(GEO2, OIL, load_N=1e3 * w / GEO2.n_pads, initial_guess=sol,
                             supply=UNIFORM, options=ISOTHERMAL, **RUN)
        films.append(sol.film_pivot_m)
        rolls.append(abs(sol.roll_rad))
    films = np.array(films)
    assert np.all(np.diff(films) > 0.0)  # W(h) monotone along the whole branch
    # the pad flattens: its roll falls with the load (the film-fraction inlet holds it at
    # 0.2-0.3 mrad up to its fold)
    assert rolls[-1] / rolls[0] < 3.0 * loads[-1] / loads[0] and rolls[-1] < 1e-6
    h_sat = _h_sat(GEO2)
    assert np.all(films < h_sat)
    # W → 0 linearly in h_sat − h: the two lightest points extrapolate to h_sat
    h0 = films[-1] + (films[-1] - films[-2]) * loads[-1] / (loads[-2] - loads[-1])
    assert h0 == pytest.approx(h_sat, rel=1e-5)


def test_unknown_inlet_layer_is_an_input_error():
    with pytest.raises(InputError) as info:
        build_bearing("decamillo-2", clearance_um=600.0, speed_rpm=14000.0,
                      inlet_temperature_C=55.0, flow_l_min=270.0, inlet_layer="groove")
    assert "groove" in str(info.value)
