"""Reynolds solver: exact plane slider limit, convergence order, cavitation complementarity."""

import math

import numpy as np
import pytest

from thrustdyn.lubricant import Lubricant
from thrustdyn.pad import PadGeometry, PadSolverOptions, pad_grid, solve_pad_film
from thrustdyn.pad.reynolds import conductances, couette_rhs, face_fluxes, net_outflow
from thrustdyn.case import build_lubricant, build_pad_geometry

MU = 0.02
ISO = Lubricant(name="isoviscous", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=MU)
ISOTHERMAL = dict(thermal=False)


def _wide_slider(width_over_length, n_r, n_theta, k=2.0):
    """A pad of arc length L = 50 mm at R = 100 m (no curvature), width B, film ratio k at the
    mid radius, frozen tilt."""
    r_mid, length = 100.0, 0.05
    width = width_over_length * length
    beta = length / r_mid
    geo = PadGeometry(
        n_pads=1, inner_radius_m=r_mid - width / 2, outer_radius_m=r_mid + width / 2,
        pad_angle_deg=math.degrees(beta), pivot_offset=0.5,
    )
    h2 = 50e-6
    pitch = (k - 1.0) * h2 / (2.0 * r_mid * math.sin(beta / 2))
    hp = h2 + pitch * r_mid * math.sin(beta / 2)
    omega = 10.0
    sol = solve_pad_film(
        geo, ISO, film_m=hp, speed_rad_s=omega, inlet_temperature_K=300.0, tilt=(pitch, 0.0),
        options=PadSolverOptions(n_r=n_r, n_theta=n_theta, **ISOTHERMAL),
    )
    return sol, dict(mu=MU, U=omega * r_mid, L=length, B=width, h2=h2, r=r_mid, omega=omega)


def test_wide_pad_mid_section_matches_infinite_slider():
    # guide §5: W h2²/(μ U L² B) = 0.15888, centre of pressure 0.5687 L from the inlet at k = 2
    sol, c = _wide_slider(10.0, n_r=41, n_theta=81)
    i = sol.r_m.size // 2
    p, th, r = sol.pressure_Pa[i], sol.theta_rad, sol.r_m[i]
    w_per_width = np.trapezoid(p, th) * r
    x_cp = np.trapezoid(p * th, th) * r / np.trapezoid(p, th)
    assert w_per_width * c["h2"] ** 2 / (c["mu"] * c["omega"] * r * c["L"] ** 2) == pytest.approx(0.15888, rel=0.01)
    assert x_cp / c["L"] == pytest.approx(0.5687, rel=0.01)


def test_wide_pad_total_load_extrapolates_to_infinite_slider():
    # side leakage costs a load ∝ L/B: extrapolating B/L = 10, 20 linearly in L/B to B/L = ∞
    loads = []
    for ratio, n_r in ((10.0, 41), (20.0, 81)):
        sol, c = _wide_slider(ratio, n_r=n_r, n_theta=61)
        loads.append(sol.load_N * c["h2"] ** 2 / (c["mu"] * c["U"] * c["L"] ** 2 * c["B"]))
        cp = (sol.center_of_pressure_theta_rad * c["r"]) / c["L"]
        assert cp == pytest.approx(0.5687, rel=0.01)
    w_inf = 2.0 * loads[1] - loads[0]
    assert loads[0] < loads[1] < 0.15888
    assert w_inf == pytest.approx(0.15888, rel=0.01)


def test_observed_order_of_the_load_is_two():
    geo, oil = build_pad_geometry("decamillo-1"), build_lubricant("ISO VG32")
    loads = []
    for m in (1, 2, 4):
        opts = PadSolverOptions(n_r=10 * m + 1, n_theta=12 * m + 1, **ISOTHERMAL)
        loads.append(solve_pad_film(geo, oil, film_m=60e-6, speed_rad_s=1466.1,
                                    inlet_temperature_K=328.15, tilt=(4e-4, 0.0), options=opts).load_N)
    order = math.log2((loads[1] - loads[0]) / (loads[2] - loads[1]))
    assert order == pytest.approx(2.0, abs=0.15)


@pytest.fixture(scope="module")
def cavitating():
    """A wavy collar (3 half waves) on a tilted pad: diverging zones cavitate."""
    geo, oil = build_pad_geometry("decamillo-1"), build_lubricant("ISO VG32")
    opts = PadSolverOptions(**ISOTHERMAL)
    grid = pad_grid(geo, opts)
    wave = 10e-6 * np.sin(3 * np.pi * grid.theta2d / geo.pad_angle_rad)
    sol = solve_pad_film(geo, oil, film_m=40e-6, speed_rad_s=1466.1, inlet_temperature_K=328.15,
                         tilt=(2e-4, 0.0), film_offset_m=wave, options=opts)
    return sol, grid


def test_complementarity_holds_at_the_discrete_level(cavitating):
    sol, grid = cavitating
    assert sol.cavitated.sum() > 10  # the case does cavitate
    p = sol.pressure_Pa
    cond = conductances(grid, sol.film_m**3 / (12 * sol.viscosity_Pa_s), sol.film_m**3 / (12 * sol.viscosity_Pa_s))
    # multiplier = net outflow of each interior control volume, from the face fluxes (flux form,
    # computed independently of the matrix the solver factorised)
    q_r, q_t = face_fluxes(grid, cond, p, sol.film_m, sol.speed_rad_s)
    lam = net_outflow(q_r, q_t)[grid.interior]
    pi = p[grid.interior]
    scale = np.abs(q_t).max()
    assert pi.min() >= 0.0
    assert lam.min() >= -1e-10 * scale
    assert np.max(np.abs(pi * lam)) <= 1e-10 * scale * pi.max()
    # mass is conserved on the full-film nodes
    assert np.max(np.abs(lam[pi > 0])) <= 1e-10 * scale
    # and the cavitated set is exactly where p = 0
    assert np.array_equal(sol.cavitated[grid.interior], pi == 0.0)


def test_clipping_is_not_complementarity(cavitating):
    # the complementarity solution differs from solving without cavitation then clipping
    sol, grid = cavitating
    import scipy.sparse.linalg as spla
    from thrustdyn.pad.reynolds import assemble

    g = sol.film_m**3 / (12 * sol.viscosity_Pa_s)
    cond = conductances(grid, g, g)
    b = couette_rhs(grid, sol.film_m, sol.speed_rad_s)
    p_lin = spla.spsolve(assemble(grid, cond, grid.interior), np.where(grid.interior, b, 0).ravel())
    clipped = np.maximum(p_lin.reshape(grid.shape), 0.0)
    assert grid.integrate(clipped) != pytest.approx(sol.load_N, rel=1e-3)


def test_viscosity_varying_over_the_pad_matches_the_exact_one_dimensional_slider():
    # Flux form with μ inside the derivatives: on a very wide pad (B/L = 10, R = 100 m) whose
    # frozen temperature rises 40 K from leading to trailing edge (Walther VG32: μ falls ~3x),
    # the mid-section must match the 1-D solution by quadrature: q = (U/2)∫μ/h² / ∫μ/h³,
    # p' = 12μ(Uh/2 − q)/h³. Its centre of pressure moves far from the isoviscous 0.5687 L.
    oil = build_lubricant("ISO VG32")
    r_mid, length, h2, k, omega = 100.0, 0.05, 50e-6, 2.0, 10.0
    beta, width = length / r_mid, 10.0 * length
    geo = PadGeometry(n_pads=1, inner_radius_m=r_mid - width / 2, outer_radius_m=r_mid + width / 2,
                      pad_angle_deg=math.degrees(beta), pivot_offset=0.5)
    pitch = (k - 1.0) * h2 / (2.0 * r_mid * math.sin(beta / 2))
    hp = h2 + pitch * r_mid * math.sin(beta / 2)
    opts = PadSolverOptions(n_r=21, n_theta=61)
    grid = pad_grid(geo, opts)
    temperature = 300.0 + 40.0 * grid.theta2d / beta
    sol = solve_pad_film(geo, oil, film_m=hp, speed_rad_s=omega, inlet_temperature_K=300.0,
                         tilt=(pitch, 0.0), temperature_field_K=temperature, options=opts)
    i = sol.r_m.size // 2
    w_num = np.trapezoid(sol.pressure_Pa[i], sol.theta_rad) * r_mid
    cp_num = (np.trapezoid(sol.pressure_Pa[i] * sol.theta_rad, sol.theta_rad)
              / np.trapezoid(sol.pressure_Pa[i], sol.theta_rad) * r_mid / length)

    x = np.linspace(0.0, length, 20001)
    u = omega * r_mid
    h = np.interp(x, sol.theta_rad * r_mid, sol.film_m[i])
    mu = oil.dynamic_viscosity_Pa_s(300.0 + 40.0 * x / length)
    q = 0.5 * u * np.trapezoid(mu / h**2, x) / np.trapezoid(mu / h**3, x)
    dp = 12.0 * mu * (0.5 * u * h - q) / h**3
    p = np.concatenate([[0.0], np.cumsum(0.5 * (dp[1:] + dp[:-1]) * np.diff(x))])
    w_exact = np.trapezoid(p, x)
    cp_exact = np.trapezoid(p * x, x) / w_exact / length
    assert abs(cp_exact - 0.5687) > 0.03  # the viscosity variation matters
    assert w_num == pytest.approx(w_exact, rel=2e-3)
    assert cp_num == pytest.approx(cp_exact, rel=2e-3)
