"""The fill of a starved pad fed a uniform-thickness inlet layer as lagged states
(pad/dynamics.py InletStripLag): the strip's transport times against their closed form (a node
the oil crosses by Couette alone lags by 2Δθ/Ω, the crossing at U/2), the lagged impedance
against a second method (the node system assembled densely with the storage −h ∂s/∂t on the
strip, solved at each frequency), and the quasi-static limits (T = 0 or ω = 0) giving today's
coefficients exactly."""

import math

import numpy as np
import pytest

from thrustdyn.bearing.condensation import reduced_coefficients_from_pad
from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.pad import (OilSupply, PadSolverOptions, generalised_forces, pad_dynamic_coefficients,
                           pad_grid, solve_pad_load)
from thrustdyn.pad.condensation import condensed_pad_impedance
from thrustdyn.pad.dynamics import InletStripLag, pad_fill_lag
from thrustdyn.pad.perturbation import FilmLinearisation, film_shapes
from thrustdyn.errors import InputError
from thrustdyn.units import l_min_to_m3_s

GEO, OIL = build_pad_geometry("decamillo-2"), build_lubricant("ISO VG32")
OPTIONS = PadSolverOptions(thermal=False, n_r=11, n_theta=15)
RUN = dict(speed_rad_s=1466.1, inlet_temperature_K=328.15, options=OPTIONS)
SUPPLY = OilSupply(flow_m3_s=l_min_to_m3_s(750.0), per="side", inlet_layer="uniform-thickness")


@pytest.fixture(scope="module")
def starved():
    sol = solve_pad_load(GEO, OIL, load_N=250.0, supply=SUPPLY, **RUN)  # 2 kN on the side
    assert sol.inlet_layer_m is not None and sol.inlet_fill_fraction < 1.0
    lag = pad_fill_lag(GEO, OIL, sol, OPTIONS)
    assert isinstance(lag, InletStripLag) and lag.strip.sum() >= 3
    return sol, lag


def test_a_node_crossed_by_couette_alone_lags_by_its_crossing_time_at_half_speed(starved):
    sol, lag = starved
    grid = pad_grid(GEO, OPTIONS)
    rey = FilmLinearisation.at_solution(GEO, sol, OPTIONS).reynolds_solution
    full = rey.free
    # strip nodes with no full-film neighbour downstream or across the radius: only the
    # Couette flux of the layer enters and leaves them
    nbr = np.zeros_like(full)
    nbr[:, :-1] |= full[:, 1:]
    nbr[1:, :] |= full[:-1, :]
    nbr[:-1, :] |= full[1:, :]
    transport = (lag.strip & ~nbr)[lag.strip]
    assert transport.any() and not transport.all()
    crossing = 2.0 * grid.dtheta_rad / sol.speed_rad_s  # Δθ·r/(Ωr/2)
    T = lag.time_constants_s
    np.testing.assert_allclose(np.diag(T)[transport], crossing, rtol=1e-12)
    # the nodes next to the full film lag longer (its Poiseuille backflow fills them): the
    # meniscus; every lag is stable (Re of T's eigenvalues > 0)
    assert np.all(np.diag(T)[~transport] > crossing)
    assert np.all(np.linalg.eigvals(T).real > 0.0)
    assert lag.time_constant_s < 2.0 * (grid.theta_rad[-1] - sol.wetted_arc_rad) / sol.speed_rad_s * 10


def _dense_lagged_impedance(sol, omega):
    """Second method: the node system A (recovered densely from its factorisation) with the
    storage −iω·h_k·A_k added on every strip node's void, solved for the right-hand sides of
    the quasi-static perturbations (A·x_qs), its forces minus the quasi-static ones."""
    lin = FilmLinearisation.at_solution(GEO, sol, OPTIONS)
    rey = lin.reynolds_solution
    n = rey.film_m.size
    A = np.linalg.inv(rey.lu.raw.solve(np.eye(n + 1)))
    strip = rey.inlet_strip().ravel()
    storage = np.zeros(n + 1)
    storage[:n][strip] = (rey.film_m * rey.cell_area_m2).ravel()[strip]
    shapes = film_shapes(lin.grid)
    dp = lin.pressure_sensitivities(shapes, shapes)
    ds = lin.void_sensitivities(shapes, shapes)
    x_qs = np.vstack([(dp + ds).reshape(6, n).T, np.zeros((1, 6))])  # columns: q then q̇
    r = A @ x_qs
    r_w = r[:, :3] + 1j * omega * r[:, 3:]
    x_w = np.linalg.solve(A - np.diag(1j * omega * storage), r_w)
    x_q = x_qs[:, :3] + 1j * omega * x_qs[:, 3:]
    free = rey.free.ravel()
    d = np.where(free[:, None], x_w[:n] - x_q[:n], 0.0)
    fields = d.T.reshape(3, *rey.film_m.shape)
    return -(generalised_forces(lin.grid, fields.real) + 1j * generalised_forces(lin.grid, fields.imag))


@pytest.mark.parametrize("frequency_Hz", [20.0, 185.0, 2000.0])
def test_lagged_impedance_against_the_dense_system_with_the_strips_storage(starved, frequency_Hz):
    sol, lag = starved
    omega = 2.0 * math.pi * frequency_Hz
    dense = _dense_lagged_impedance(sol, omega)
    z = lag.impedance(omega)
    np.testing.assert_allclose(z, dense, rtol=1e-7, atol=1e-7 * np.max(np.abs(dense)))
    assert np.max(np.abs(z)) > 0.0


def test_quasi_static_limits_give_todays_coefficients_exactly(starved):
    sol, lag = starved
    K, C = pad_dynamic_coefficients(GEO, OIL, sol, OPTIONS)
    omega = 2.0 * math.pi * np.array([0.0, 50.0, 185.0, 1000.0])
    today = condensed_pad_impedance(K, C, omega, GEO.pad_inertia_kg_m2)
    np.testing.assert_array_equal(condensed_pad_impedance(K, C, omega, GEO.pad_inertia_kg_m2,
                                                          fill_lag=lag.scaled(0.0)), today)
    k0, c0 = reduced_coefficients_from_pad(K, C, GEO.pad_inertia_kg_m2, omega)
    k_lag, c_lag = reduced_coefficients_from_pad(K, C, GEO.pad_inertia_kg_m2, omega, lag)
    assert k_lag[0] == k0[0]  # ω = 0: the quasi-static stiffness, bit for bit
    assert np.all(k_lag[1:] != k0[1:])  # the lag acts at ω > 0
    # the damping at ω = 0 is the limit of the lagged damping (C + F·T·a_K condensed)
    k_small, c_small = reduced_coefficients_from_pad(K, C, GEO.pad_inertia_kg_m2, [0.0, 1e-3], lag)
    assert c_small[1] == pytest.approx(c_small[0], rel=1e-6) and c_small[0] != c0[0]


def test_a_fed_layer_has_no_strip_and_a_given_time_constant_is_refused(starved):
    sol, _ = starved
    with pytest.raises(InputError, match="time_constant_s"):
        pad_fill_lag(GEO, OIL, sol, OPTIONS, time_constant_s=1e-4)
    rich = OilSupply(flow_m3_s=l_min_to_m3_s(2e4), per="side", inlet_layer="uniform-thickness")
    fed = solve_pad_load(GEO, OIL, load_N=250.0, supply=rich, **RUN)
    assert pad_fill_lag(GEO, OIL, fed, OPTIONS) is None
