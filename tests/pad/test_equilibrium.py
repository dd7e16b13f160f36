"""Tilting-pad equilibrium: scaling law, moments, load-driven inverse, linearised coefficients,
bad input and non-convergence."""

import numpy as np
import pytest

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError
from thrustdyn.lubricant import Lubricant
from thrustdyn.pad import (
    condensed_pad_impedance,
    PadSolverOptions, pad_dynamic_coefficients, pad_grid, solve_pad_film,
    solve_pad_load,
)
from thrustdyn.case import build_lubricant, build_pad_geometry

GEO = build_pad_geometry("decamillo-1")
VG32 = build_lubricant("ISO VG32")
ISO = Lubricant(name="isoviscous", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=0.0155)
OMEGA, T_IN = 1466.1, 328.15
ISOTHERMAL = PadSolverOptions(thermal=False)
RUN = dict(speed_rad_s=OMEGA, inlet_temperature_K=T_IN)


def test_isoviscous_free_tilt_load_scales_as_inverse_square():
    sols = [solve_pad_film(GEO, ISO, film_m=h, options=ISOTHERMAL, **RUN) for h in (30e-6, 60e-6, 120e-6, 240e-6)]
    wh2 = np.array([s.load_N * s.film_pivot_m**2 for s in sols])
    np.testing.assert_allclose(wh2 / wh2[0], 1.0, rtol=1e-6, atol=0)
    # tilts scale with the film: the solution is self-similar
    np.testing.assert_allclose([s.pitch_rad / s.film_pivot_m for s in sols], sols[0].pitch_rad / 30e-6, rtol=1e-6)


def test_free_tilt_stiffness_is_two_w_over_h():
    # quasi-static reduction of the linearised 3x3 K (an independent route) gives 2W/h_p exactly
    sol = solve_pad_film(GEO, ISO, film_m=60e-6, options=ISOTHERMAL, **RUN)
    k, c = pad_dynamic_coefficients(GEO, ISO, sol, ISOTHERMAL)
    k_axial = condensed_pad_impedance(k, c, 0.0, None)[0, 0].real
    assert k_axial == pytest.approx(2.0 * sol.load_N / sol.film_pivot_m, rel=1e-6)


def _moments_from_fields(sol, options):
    """(W, M_pitch, M_roll) integrated afresh from the returned pressure field (not the
    solver's own bookkeeping), arms r·sin(θp − θ) and r·cos(θp − θ) − r_p from the geometry."""
    grid = pad_grid(GEO, options)
    r, th = np.meshgrid(sol.r_m, sol.theta_rad, indexing="ij")
    arm_pitch = r * np.sin(GEO.pivot_theta_rad - th)
    arm_roll = r * np.cos(GEO.pivot_theta_rad - th) - GEO.pivot_radius_m
    p = sol.pressure_Pa
    return grid.integrate(p), grid.integrate(p * arm_pitch), grid.integrate(p * arm_roll)


@pytest.mark.parametrize("thermal", [False, True])
def test_pivot_moments_vanish_at_equilibrium(thermal):
    opts = PadSolverOptions(thermal=thermal)
    for sol in (
        solve_pad_film(GEO, VG32, film_m=50e-6, options=opts, **RUN),
        solve_pad_load(GEO, VG32, load_N=10e3 / 6, options=opts, **RUN),
    ):
        w, m_pitch, m_roll = _moments_from_fields(sol, opts)
        assert w == pytest.approx(sol.load_N, rel=1e-12)
        assert max(abs(m_pitch), abs(m_roll)) < 1e-8 * w * GEO.pad_size_m
        assert sol.moment_residual_Nm < 1e-8 * sol.load_N * GEO.pad_size_m
        assert sol.pitch_rad > 0.0 and sol.h_min_m < sol.film_pivot_m < sol.h_max_m
        assert sol.pressure_Pa.min() >= 0.0
        # the film of the tilted pad is the plane through the pivot film
        r, th = np.meshgrid(sol.r_m, sol.theta_rad, indexing="ij")
        plane = (sol.film_pivot_m + sol.pitch_rad * r * np.sin(GEO.pivot_theta_rad - th)
                 + sol.roll_rad * (r * np.cos(GEO.pivot_theta_rad - th) - GEO.pivot_radius_m))
        np.testing.assert_allclose(sol.film_m, plane, rtol=1e-12)
        if not thermal:  # Newton with the exact Jacobian: a handful of steps, not a search
            assert sol.iterations <= 8


def test_equilibrium_on_a_cavitating_film_keeps_complementarity():
    # free tilt over a wavy collar (5 half waves): part of the film cavitates at equilibrium
    from thrustdyn.pad.reynolds import conductances, face_fluxes, net_outflow

    grid = pad_grid(GEO, ISOTHERMAL)
    wave = 25e-6 * np.sin(5 * np.pi * grid.theta2d / GEO.pad_angle_rad)
    sol = solve_pad_film(GEO, VG32, film_m=60e-6, film_offset_m=wave, options=ISOTHERMAL, **RUN)
    assert sol.cavitated.sum() > 10
    w, m_pitch, m_roll = _moments_from_fields(sol, ISOTHERMAL)
    assert max(abs(m_pitch), abs(m_roll)) < 1e-8 * w * GEO.pad_size_m
    p = sol.pressure_Pa
    g = sol.film_m**3 / (12 * sol.viscosity_Pa_s)
    q_r, q_t = face_fluxes(grid, conductances(grid, g, g), p, sol.film_m, sol.speed_rad_s)
    lam = net_outflow(q_r, q_t)[grid.interior]
    pi = p[grid.interior]
    scale = np.abs(q_t).max()
    assert pi.min() >= 0.0 and lam.min() >= -1e-10 * scale
    assert np.max(np.abs(pi * lam)) <= 1e-10 * scale * pi.max()


def test_load_driven_inverts_film_driven():
    film = solve_pad_film(GEO, VG32, film_m=45e-6, **RUN)
    load = solve_pad_load(GEO, VG32, load_N=film.load_N, **RUN)
    assert load.film_pivot_m == pytest.approx(45e-6, rel=1e-6)
    assert load.pitch_rad == pytest.approx(film.pitch_rad, rel=1e-5)


def test_collar_tilt_plane_offset_breaks_roll_symmetry():
    grid = pad_grid(GEO, ISOTHERMAL)
    plane = 1e-4 * (grid.r2d * np.cos(grid.theta2d) - GEO.mean_radius_m)  # 0.1 mrad collar tilt
    flat = solve_pad_film(GEO, ISO, film_m=50e-6, options=ISOTHERMAL, **RUN)
    tilted = solve_pad_film(GEO, ISO, film_m=50e-6, options=ISOTHERMAL, film_offset_m=plane, **RUN)
    assert tilted.moment_residual_Nm < 1e-8 * tilted.load_N * GEO.pad_size_m
    assert abs(tilted.load_N / flat.load_N - 1.0) > 1e-3
    np.testing.assert_allclose(tilted.film_offset_m, plane)


def test_linearised_coefficients_match_finite_differences():
    sol = solve_pad_film(GEO, VG32, film_m=50e-6, options=ISOTHERMAL, **RUN)
    k, c = pad_dynamic_coefficients(GEO, VG32, sol, ISOTHERMAL)
    q0 = np.array([50e-6, sol.pitch_rad, sol.roll_rad])
    steps = np.array([5e-9, 1e-8, 1e-8])

    def forces(q, qdot=(0.0, 0.0, 0.0)):
        grid = pad_grid(GEO, ISOTHERMAL)
        squeeze = qdot[0] + qdot[1] * grid.pitch_arm_m + qdot[2] * grid.roll_arm_m
        s = solve_pad_film(GEO, VG32, film_m=q[0], tilt=(q[1], q[2]), squeeze_velocity_m_s=squeeze,
                           options=ISOTHERMAL, **RUN)
        return np.array([s.load_N, s.pitch_moment_Nm, s.roll_moment_Nm])

    for j in range(3):
        dq = np.zeros(3)
        dq[j] = steps[j]
        fd = -(forces(q0 + dq) - forces(q0 - dq)) / (2 * steps[j])
        np.testing.assert_allclose(k[:, j], fd, rtol=1e-5, atol=1e-6 * np.abs(k).max())
        v = np.zeros(3)
        v[j] = 1e-4 if j == 0 else 1e-3
        fd_c = -(forces(q0, v) - forces(q0, -v)) / (2 * v[j])
        np.testing.assert_allclose(c[:, j], fd_c, rtol=1e-6, atol=1e-9 * np.abs(c).max())
    assert c[0, 0] == pytest.approx(sol.squeeze_coefficient_N_s_m, rel=1e-12)
    assert sol.squeeze_coefficient_N_s_m > 0.0
    # squeeze damping is symmetric (the squeeze operator is self-adjoint)
    np.testing.assert_allclose(c, c.T, rtol=1e-8, atol=1e-12 * np.abs(c).max())


def test_turbulent_equilibrium_converges_at_the_paper_point():
    # bearing #1, side load 10 kN, 14000 rpm, 55 °C with the Ng–Pan film: Re reaches several
    # thousand, so k(Re(h)) moves with the film; Newton must include that to converge quickly
    turb = ISOTHERMAL.model_copy(update={"turbulent": True})
    lam = solve_pad_load(GEO, VG32, load_N=10e3 / 6, options=ISOTHERMAL, **RUN)
    sol = solve_pad_load(GEO, VG32, load_N=10e3 / 6, options=turb, **RUN)
    assert sol.load_N == pytest.approx(10e3 / 6, rel=1e-9)
    assert sol.Re_max > 2000 and sol.iterations <= 10
    assert sol.moment_residual_Nm < 1e-8 * sol.load_N * GEO.pad_size_m
    assert sol.film_pivot_m > 1.2 * lam.film_pivot_m  # the turbulent film is stiffer
    film = solve_pad_film(GEO, VG32, film_m=sol.film_pivot_m, options=turb, **RUN)
    assert film.load_N == pytest.approx(sol.load_N, rel=1e-8) and film.iterations <= 8
    thd = solve_pad_load(GEO, VG32, load_N=10e3 / 6, options=PadSolverOptions(turbulent=True), **RUN)
    assert thd.T_max_K > T_IN and thd.moment_residual_Nm < 1e-8 * thd.load_N * GEO.pad_size_m


def test_turbulent_linearised_stiffness_matches_finite_differences():
    # a film in the laminar-turbulent blend and beyond (Re 1e3 .. 5e3 over the pad)
    turb = ISOTHERMAL.model_copy(update={"turbulent": True})
    sol = solve_pad_film(GEO, VG32, film_m=200e-6, options=turb, **RUN)
    assert sol.reynolds.min() < 2000 < sol.Re_max
    k, _ = pad_dynamic_coefficients(GEO, VG32, sol, turb)
    q0 = np.array([200e-6, sol.pitch_rad, sol.roll_rad])
    for j, step in enumerate((2e-8, 4e-8, 4e-8)):
        dq = np.zeros(3)
        dq[j] = step
        f = [solve_pad_film(GEO, VG32, film_m=q[0], tilt=(q[1], q[2]), options=turb, **RUN)
             for q in (q0 + dq, q0 - dq)]
        fd = -np.array([[s.load_N, s.pitch_moment_Nm, s.roll_moment_Nm] for s in f]).T @ [1, -1] / (2 * step)
        np.testing.assert_allclose(k[:, j], fd, rtol=1e-4, atol=1e-5 * np.abs(k).max())


def test_pad_inertia_makes_the_coefficients_frequency_dependent():
    sol = solve_pad_film(GEO, VG32, film_m=50e-6, options=ISOTHERMAL, **RUN)
    k, c = pad_dynamic_coefficients(GEO, VG32, sol, ISOTHERMAL)
    z = condensed_pad_impedance(k, c, np.array([0.0, 2 * np.pi * 100, 2 * np.pi * 1000]),
                                GEO.pad_inertia_kg_m2)[:, 0, 0]
    assert z.shape == (3,) and np.all(z.real > 0)
    assert abs(z[2] - z[0]) > 1e-3 * abs(z[0])
    # far above the pitch/roll resonance the pad stays put: Z -> K_hh − C_hα·C_αh/J + iωC_hh
    big = 2 * np.pi * 1e7
    j = GEO.pad_inertia_kg_m2
    zf = condensed_pad_impedance(k, c, big, j)[0, 0]
    assert zf.real == pytest.approx(k[0, 0] - (c[0, 1] * c[1, 0] + c[0, 2] * c[2, 0]) / j, rel=1e-3)
    assert zf.imag / big == pytest.approx(c[0, 0], rel=1e-3)
    # and with no inertia, in the quasi-static limit, the free-tilt stiffness −dW/dh_p is recovered
    film = [solve_pad_film(GEO, VG32, film_m=h, options=ISOTHERMAL, **RUN).load_N for h in (50e-6 - 1e-9, 50e-6 + 1e-9)]
    assert z[0].real == pytest.approx(-(film[1] - film[0]) / 2e-9, rel=1e-5)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(film_m=0.0), "film_m"),
        (dict(film_m=-1e-6), "film_m"),
        (dict(film_m=float("nan")), "film_m"),
        (dict(film_m=5e-5, speed_rad_s=0.0), "speed_rad_s"),
        (dict(film_m=5e-5, inlet_temperature_K=-3.0), "inlet_temperature_K"),
        (dict(film_m=5e-5, film_offset_m=np.zeros((3, 3))), "film_offset_m"),
        (dict(film_m=5e-5, tilt=(1.0,)), "tilt"),
        (dict(film_m=5e-5, temperature_field_K=-np.ones((21, 31))), "temperature_field_K"),
    ],
)
def test_bad_input_names_field(kwargs, field):
    args = {**RUN, **kwargs}
    with pytest.raises(InputError, match=field):
        solve_pad_film(GEO, VG32, **args)


def test_bad_input_message_names_the_value():
    with pytest.raises(InputError) as info:
        solve_pad_film(GEO, VG32, film_m=-1e-6, **RUN)
    assert str(info.value).startswith("film_m = -1e-06:") and "\n" not in str(info.value)


def test_film_below_the_admissible_minimum_is_a_closure_naming_the_film():
    # a pivot film below min_film_m is refused before any solve (not a THD runaway)
    with pytest.raises(FilmClosureError, match=r"film_m = 1e-06"):
        solve_pad_film(GEO, VG32, film_m=1e-6, **RUN)
    # a user who lowers the limit gets a THD runaway named by the film that causes it
    with pytest.raises(InputError, match=r"film_m = 1e-06: the THD film temperature runs away"):
        solve_pad_film(GEO, VG32, film_m=1e-6, options=PadSolverOptions(min_film_m=1e-9), **RUN)


def test_inlet_oil_beyond_the_viscosity_law_is_rejected():
    # Walther's simple form holds down to 2 cSt: ISO VG32 reaches it near 165 °C
    with pytest.raises(InputError, match=r"inlet_temperature_K = 673.15: .* below the 2 cSt"):
        solve_pad_film(GEO, VG32, film_m=50e-6, speed_rad_s=OMEGA, inlet_temperature_K=673.15)
    ok = solve_pad_film(GEO, VG32, film_m=50e-6, speed_rad_s=OMEGA, inlet_temperature_K=423.15,
                        options=ISOTHERMAL)
    assert np.isfinite(ok.load_N) and ok.load_N > 0.0


def test_bad_load_and_viscosity():
    with pytest.raises(InputError, match="load_N"):
        solve_pad_load(GEO, VG32, load_N=-5.0, **RUN)
    with pytest.raises(InputError, match="viscosity"):
        Lubricant(name="x", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=-1.0)


def test_load_above_capacity_raises_film_closure():
    opts = PadSolverOptions(thermal=False, min_film_m=20e-6)
    cap = solve_pad_film(GEO, VG32, film_m=40e-6, options=opts, **RUN)  # h_min ≈ 28 µm: carries
    assert cap.h_min_m > 20e-6
    with pytest.raises(FilmClosureError, match="min_film_m"):
        solve_pad_load(GEO, VG32, load_N=4.0 * cap.load_N, options=opts, **RUN)
    with pytest.raises(FilmClosureError):
        solve_pad_film(GEO, VG32, film_m=15e-6, options=opts, **RUN)
    with pytest.raises(FilmClosureError):  # frozen tilt that touches the collar
        solve_pad_film(GEO, VG32, film_m=10e-6, tilt=(1e-3, 0.0), options=opts, **RUN)


def test_non_convergence_raises_with_residual():
    opts = PadSolverOptions(thermal=False, max_iterations=2)
    with pytest.raises(ConvergenceError) as info:
        solve_pad_film(GEO, VG32, film_m=50e-6, options=opts, **RUN)
    assert info.value.residual > info.value.tolerance and np.isfinite(info.value.residual)
    # a centrally pivoted isoviscous pad has no converging-wedge equilibrium
    central = GEO.model_copy(update={"pivot_offset": 0.4})
    with pytest.raises(ConvergenceError):
        solve_pad_film(central, ISO, film_m=50e-6, options=PadSolverOptions(thermal=False, max_iterations=30), **RUN)


def test_warm_start_gives_the_same_solution():
    cold = solve_pad_film(GEO, VG32, film_m=70e-6, **RUN)
    near = solve_pad_film(GEO, VG32, film_m=80e-6, **RUN)
    warm = solve_pad_film(GEO, VG32, film_m=70e-6, initial_guess=near, **RUN)
    assert warm.load_N == pytest.approx(cold.load_N, rel=1e-7)
    by_load = solve_pad_load(GEO, VG32, load_N=cold.load_N, initial_guess=near, **RUN)
    assert by_load.film_pivot_m == pytest.approx(70e-6, rel=1e-6)
    with pytest.raises(InputError, match="initial_guess"):
        solve_pad_film(GEO, VG32, film_m=70e-6, initial_guess=near,
                       options=PadSolverOptions(n_r=11, n_theta=11), **RUN)
