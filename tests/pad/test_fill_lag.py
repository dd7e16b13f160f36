"""The inlet fill of a starved pad fed the film-fraction inlet as a lagged state (pad/dynamics.py
FillLag; the uniform-thickness inlet's strip: test_inlet_strip_lag.py): its quasi-static
void sensitivities and force per unit void against finite differences of frozen-tilt solves,
its time constant's closed form, and the quasi-static limits (τ = 0 or ω = 0) giving today's
coefficients exactly."""

import math

import numpy as np
import pytest

from thrustdyn.bearing.condensation import reduced_coefficients_from_pad
from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.pad import (OilSupply, PadSolverOptions, generalised_forces, pad_dynamic_coefficients,
                           pad_grid, solve_pad_film, solve_pad_load)
from thrustdyn.pad.condensation import condensed_pad_impedance
from thrustdyn.pad.dynamics import fill_lag_time_constant_s, pad_fill_lag
from thrustdyn.units import l_min_to_m3_s

GEO, OIL = build_pad_geometry("decamillo-2"), build_lubricant("ISO VG32")
OPTIONS = PadSolverOptions(thermal=False, n_r=11, n_theta=15)
RUN = dict(speed_rad_s=1466.1, inlet_temperature_K=328.15, options=OPTIONS)
SUPPLY = OilSupply(flow_m3_s=l_min_to_m3_s(135.0), per="side",
                   inlet_layer="film-fraction")  # 270 l/min, split equally


@pytest.fixture(scope="module")
def starved():
    sol = solve_pad_load(GEO, OIL, load_N=5000.0, supply=SUPPLY, **RUN)  # 40 kN on the side
    assert 0.5 < sol.inlet_fill_fraction < 0.99  # starved
    return sol, pad_fill_lag(GEO, OIL, sol, OPTIONS)


def _frozen(sol, film_m, supply=SUPPLY):
    return solve_pad_film(GEO, OIL, film_m=film_m, tilt=(sol.pitch_rad, sol.roll_rad),
                          supply=supply, initial_guess=sol, **RUN)


def test_time_constant_is_the_groove_to_meniscus_arc_at_half_speed(starved):
    sol, lag = starved
    arc = 2.0 * math.pi / GEO.n_pads - sol.wetted_arc_rad
    assert lag.time_constant_s == fill_lag_time_constant_s(GEO, sol)
    assert lag.time_constant_s == pytest.approx(arc * GEO.mean_radius_m / (0.5 * sol.speed_rad_s * GEO.mean_radius_m), rel=1e-12)
    assert 0.0 < lag.time_constant_s < 1e-3


def test_void_sensitivity_and_force_per_void_against_frozen_tilt_solves(starved):
    sol, lag = starved
    dh = 1e-5 * sol.film_pivot_m
    up, down = _frozen(sol, sol.film_pivot_m + dh), _frozen(sol, sol.film_pivot_m - dh)
    dsigma_dh = -(up.inlet_fill_fraction - down.inlet_fill_fraction) / (2.0 * dh)
    assert lag.void_stiffness[0] == pytest.approx(dsigma_dh, rel=1e-3)
    # m: the forces per unit void when the oil reaching the leading edge changes (film fixed)
    grid = pad_grid(GEO, OPTIONS)
    more = _frozen(sol, sol.film_pivot_m, SUPPLY.model_copy(update={"flow_m3_s": SUPPLY.flow_m3_s * (1 + 1e-5)}))
    less = _frozen(sol, sol.film_pivot_m, SUPPLY.model_copy(update={"flow_m3_s": SUPPLY.flow_m3_s * (1 - 1e-5)}))
    dq = generalised_forces(grid, more.pressure_Pa) - generalised_forces(grid, less.pressure_Pa)
    dsigma = -(more.inlet_fill_fraction - less.inlet_fill_fraction)
    np.testing.assert_allclose(lag.force_per_void, dq / dsigma, rtol=1e-3,
                               atol=1e-3 * np.max(np.abs(lag.force_per_void)))


def test_quasi_static_limits_give_todays_coefficients_exactly(starved):
    sol, lag = starved
    K, C = pad_dynamic_coefficients(GEO, OIL, sol, OPTIONS)
    omega = 2.0 * math.pi * np.array([0.0, 50.0, 185.0, 1000.0])
    no_lag = lag.scaled(0.0)
    today = condensed_pad_impedance(K, C, omega, GEO.pad_inertia_kg_m2)
    np.testing.assert_array_equal(condensed_pad_impedance(K, C, omega, GEO.pad_inertia_kg_m2,
                                                          fill_lag=no_lag), today)
    k0, c0 = reduced_coefficients_from_pad(K, C, GEO.pad_inertia_kg_m2, omega)
    k_lag, c_lag = reduced_coefficients_from_pad(K, C, GEO.pad_inertia_kg_m2, omega, lag)
    assert k_lag[0] == k0[0]  # ω = 0: the quasi-static stiffness, bit for bit
    assert np.all(k_lag[1:] != k0[1:])  # the lag acts at ω > 0
    # the damping at ω = 0 is the limit of the lagged damping (C + τ·m ⊗ a_K condensed)
    k_small, c_small = reduced_coefficients_from_pad(K, C, GEO.pad_inertia_kg_m2, [0.0, 1e-3], lag)
    assert c_small[1] == pytest.approx(c_small[0], rel=1e-6) and c_small[0] != c0[0]
