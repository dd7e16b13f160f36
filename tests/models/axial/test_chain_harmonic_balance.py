"""The chain through the project's n-DOF solvers: HB vs exact linear response, HB vs time
integration (shooting on the periodic orbit) on NLvib's two-mass cubic-spring chain."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from support.power_law_bearing import LinearLaw
from thrustdyn.models.axial.chain import AxialChain, FilmLink, Mass, SpringLink
from thrustdyn.solvers.linear import receptance
from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, solve_hb
from thrustdyn.solvers.stability import floquet_multipliers_hill, is_stable


def linear_two_dof():
    """ground —(film k1, c1)— housing —(spring k2, c2)— shaft, excitation on the shaft."""
    law = LinearLaw(k=3e8, c=4e4, clearance_m=1e-3, x0=0.5e-3)
    return AxialChain(
        masses=(Mass("housing", 40.0), Mass("shaft", 213.0)),
        links=(FilmLink("film", "ground", "housing", law, x_ref_m=0.5e-3),
               SpringLink("link", "shaft", "housing", 5e8, 2e4)),
        thrust_N={"shaft": 2e3},
        excitation_N={"shaft": 700.0},
    )


def nlvib_two_mass():
    """NLvib's 2-DOF cubic chain (Krack & Gross 2019, example 'twoDOFoscillator_cubicSpring')."""
    return AxialChain(
        masses=(Mass("m1", 1.0), Mass("m2", 0.05)),
        links=(SpringLink("s1", "m1", "ground", 1.0, 0.002, cubic_stiffness_N_m3=1.0),
               SpringLink("s2", "m1", "m2", 0.0453, 0.013, cubic_stiffness_N_m3=0.0042)),
        excitation_N={"m1": 0.11},
    )


def test_hb_with_one_harmonic_equals_the_exact_linear_response():
    chain = linear_two_dof()
    m, k, c = chain.linear_matrices()
    x_eq = chain.equilibrium_state
    n = chain.n_dof
    for f_hz in (40.0, 250.0, 900.0):
        w = 2 * np.pi * f_hz
        # start from rest at the equilibrium: Newton must find the response itself
        q0 = np.concatenate([x_eq, np.zeros(2 * n)])
        sol = solve_hb(chain, w, harmonics=1, q0=q0, tol=1e-12)
        z = receptance(m, k, c, w)[0] @ chain.excitation  # f_e·sin ωt = Re(−i f_e e^{iωt})
        np.testing.assert_allclose(sol.coefficients_m[0], x_eq, rtol=1e-12)
        np.testing.assert_allclose(sol.coefficients_m[1], z.imag, rtol=1e-9, atol=1e-9 * abs(z).max())
        np.testing.assert_allclose(sol.coefficients_m[2], z.real, rtol=1e-9, atol=1e-9 * abs(z).max())


def shoot_periodic_orbit(system, omega, y0, rtol=1e-11, iterations=12):
    """Periodic orbit by shooting: Newton on y(T) − y(0) = 0 with the variational equations.

    An independent time-domain method (scipy DOP853): no Fourier series involved.
    """
    n = system.n_dof
    minv = np.linalg.inv(system.mass_matrix)
    period = 2 * np.pi / omega

    def rhs(t, z):
        x, v = z[:n, None], z[n:2 * n, None]
        f, kx, cv = system.internal_force(x, v)
        a = minv @ (system.static_force + system.excitation * np.sin(omega * t) - f[:, 0])
        phi = z[2 * n:].reshape(2 * n, 2 * n)
        jac = np.block([[np.zeros((n, n)), np.eye(n)],
                        [-minv @ kx[:, :, 0], -minv @ cv[:, :, 0]]])
        return np.concatenate([z[n:2 * n], a, (jac @ phi).ravel()])

    y = np.array(y0, dtype=float)
    for _ in range(iterations):
        z0 = np.concatenate([y, np.eye(2 * n).ravel()])
        sol = solve_ivp(rhs, (0.0, period), z0, method="DOP853", rtol=rtol, atol=1e-13)
        yT, phi = sol.y[:2 * n, -1], sol.y[2 * n:, -1].reshape(2 * n, 2 * n)
        r = yT - y
        if np.max(np.abs(r)) < 1e-11:
            break
        y = y - np.linalg.solve(phi - np.eye(2 * n), r)
    t = np.linspace(0.0, period, 4001)
    sol = solve_ivp(lambda s, z: rhs(s, np.concatenate([z, np.eye(2 * n).ravel()]))[:2 * n],
                    (0.0, period), y, method="DOP853", rtol=rtol, atol=1e-13, t_eval=t)
    x = sol.y[:n]
    return (x.max(axis=1) - x.min(axis=1)) / 2, np.linalg.eigvals(phi)


def hb_start_state(sol):
    basis = FourierBasis(sol.harmonics, sol.n_samples)
    e0 = basis.matrix(np.array([0.0]))
    x0 = (e0 @ sol.coefficients_m)[0]
    v0 = sol.omega_rad_s * (e0 @ (basis.D @ sol.coefficients_m))[0]
    return np.concatenate([x0, v0])


def test_nlvib_two_mass_chain_hb_matches_time_integration_at_a_stable_point():
    chain = nlvib_two_mass()
    omega = 0.9  # below the bent first peak: one stable solution
    sol = solve_hb(chain, omega, harmonics=7, n_samples=2**7)
    hb = HarmonicBalance(chain, FourierBasis(7, 2**7))
    rho = floquet_multipliers_hill(hb, sol.q, omega)
    assert is_stable(rho)
    amp_td, rho_td = shoot_periodic_orbit(chain, omega, hb_start_state(sol))
    np.testing.assert_allclose(sol.amplitude_m, amp_td, rtol=1e-2)
    assert np.max(np.abs(rho_td)) < 1.0


def test_nlvib_two_mass_chain_frequency_response_matches_time_integration():
    """Stable HB points (H = 7) agree with the shooting orbits within 1 % (measured: ~3e-7);
    an HB-unstable point is a periodic orbit with a multiplier outside the unit circle."""
    from thrustdyn.solvers.continuation import frequency_response

    chain = nlvib_two_mass()
    frf = frequency_response(chain, (0.8, 1.4), harmonics=7, n_samples=2**7)
    assert frf.success
    stable = np.flatnonzero(frf.stable)
    picks = stable[np.linspace(0, stable.size - 1, 8).astype(int)]
    basis = FourierBasis(7, 2**7)
    for i in picks:
        omega = float(frf.omega_rad_s[i])
        e0 = basis.matrix(np.array([0.0]))
        c = frf.coefficients_m[i]
        y0 = np.concatenate([(e0 @ c)[0], omega * (e0 @ (basis.D @ c))[0]])
        amp_td, rho_td = shoot_periodic_orbit(chain, omega, y0)
        np.testing.assert_allclose(frf.amplitude_m[i], amp_td, rtol=1e-2)
        assert np.max(np.abs(rho_td)) < 1.0 + 1e-6
    assert frf.bistable_intervals  # the bent first peak has two folds
    unstable = np.flatnonzero(~frf.stable & ~frf.is_fold)
    i = unstable[unstable.size // 2]
    omega, c = float(frf.omega_rad_s[i]), frf.coefficients_m[i]
    e0 = basis.matrix(np.array([0.0]))
    y0 = np.concatenate([(e0 @ c)[0], omega * (e0 @ (basis.D @ c))[0]])
    amp_td, rho_td = shoot_periodic_orbit(chain, omega, y0)
    np.testing.assert_allclose(frf.amplitude_m[i], amp_td, rtol=1e-2)
    assert np.max(np.abs(rho_td)) > 1.0


def test_nlvib_two_mass_chain_coexisting_stable_orbits_by_the_project_integrator():
    """In the bi-stable interval the HB gives two stable orbits, upper and lower; the project's
    n-DOF time integration (solvers.time_integration.integrate) started on each stays on it for
    20 periods, both masses' amplitudes within 1 % of the HB ones (measured: ~4e-6)."""
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.time_integration import SineExcitation, integrate

    chain = nlvib_two_mass()
    frf = frequency_response(chain, (0.8, 1.4), harmonics=7, n_samples=2**7)
    (lo, hi), = frf.bistable_intervals
    inside = np.flatnonzero(frf.stable & (frf.omega_rad_s > lo) & (frf.omega_rad_s < hi))
    a1 = frf.amplitude_m[inside, 0]
    upper = inside[a1 > a1.mean()]
    lower = inside[a1 < a1.mean()]
    assert upper.size and lower.size
    mid = 0.5 * (lo + hi)
    picks = [upper[np.argmin(abs(frf.omega_rad_s[upper] - mid))],
             lower[np.argmin(abs(frf.omega_rad_s[lower] - mid))]]
    assert frf.amplitude_m[picks[0], 0] > 1.3 * frf.amplitude_m[picks[1], 0]  # two distinct orbits
    basis = FourierBasis(7, 2**7)
    e0 = basis.matrix(np.array([0.0]))
    for i in picks:
        omega, c = float(frf.omega_rad_s[i]), frf.coefficients_m[i]
        period = 2 * np.pi / omega
        res = integrate(chain, (0.0, 20 * period), SineExcitation(omega), x0=(e0 @ c)[0],
                        v0=omega * (e0 @ (basis.D @ c))[0], rtol=1e-10, max_step=period / 50,
                        t_eval=np.linspace(19 * period, 20 * period, 801))
        amp = (res.x_m.max(axis=1) - res.x_m.min(axis=1)) / 2
        np.testing.assert_allclose(amp, frf.amplitude_m[i], rtol=1e-2)


def _rig(loader_k, damping=1e6):
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.case import ChainSpec, build_chain

    cl = 260e-6
    laws = {"bearing-1": InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, damping),
            "bearing-2": InverseSquareBearing.from_centred_stiffness(cl, 1.4e9, damping)}
    spec = ChainSpec(preset="decamillo-rig", loader_stiffness_N_m=loader_k,
                     support_stiffness_N_m=3e8, support_damping_N_s_m=2e5)
    return build_chain(spec, laws, shaft_mass_kg=213.0, static_load_N=3e3, excitation_N=700.0)


def test_load_controlled_chain_matches_the_chain_rebuilt_at_that_load():
    import math

    rigid = _rig(math.inf)
    assert rigid.frozen_nodes == ("housing-1",)
    x = rigid.equilibrium_state[:, None] + 5e-6 * np.arange(1, 4)[None, :]
    v = np.full_like(x, 0.01)
    for a, b in zip(rigid.internal_force_at_load(x, v, 3e3), rigid.internal_force(x, v)):
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-9 * np.abs(b).max())
    other = rigid.with_static_load(1.5e3)  # a node of the load table: exact
    for a, b in zip(rigid.internal_force_at_load(x, v, 1.5e3), other.internal_force(x, v)):
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * np.abs(b).max())
    np.testing.assert_allclose(rigid.static_force_at_load(1.5e3), other.static_force, atol=1e-9)


def test_transient_load_step_settles_on_the_new_equilibrium():
    """Time integration (solvers.time_integration) of a load ramp on the 3-DOF chain with a
    constant-force loader ends at rest on the chain's equilibrium at the new load."""
    from thrustdyn.solvers.time_integration import TrapezoidLoad, integrate

    chain = _rig(0.0, damping=1e5)  # film damping kept moderate: explicit RK, stiff otherwise
    law = TrapezoidLoad(level_N=3e3, base_N=3e3, t_start_s=0.0, ramp_up_s=0.01, hold_s=0.5,
                        ramp_down_s=0.0)
    res = integrate(chain, (0.0, 0.1), load_law=law, rtol=1e-8, max_step=2e-4)
    target = chain.with_static_load(6e3).equilibrium_state
    np.testing.assert_allclose(res.x_m[:, -1], target, rtol=1e-5, atol=1e-9)


def test_two_parameter_folds_of_the_nlvib_chain_pass_through_one_parameter_folds():
    """Fold continuation in the forcing amplitude (solvers.fold_continuation) on the 2-DOF chain:
    the fold curve meets the folds of a separate frequency response at another amplitude, and
    ends in a cusp below which a frequency response has no folds."""
    from thrustdyn.models.axial.chain import AxialChain
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.fold_continuation import fold_curve

    base = nlvib_two_mass()

    def make(p):
        return AxialChain(base.masses, base.links, excitation_N={"m1": p})

    frf = frequency_response(base, (0.8, 1.4), harmonics=5, n_samples=64)
    fold = frf.folds[0]
    p_check = 0.10
    check = frequency_response(make(p_check), (0.8, 1.4), harmonics=5, n_samples=64)
    curve = fold_curve(make, 0.11, fold.omega_rad_s, fold.coefficients_m, (0.05, 0.11),
                       omega_range=(0.9, 1.4), harmonics=5, n_samples=64,
                       parameter_values=(p_check,))
    assert curve.success, curve.message
    found = sorted(curve.folds_at(p_check))
    expected = sorted(f.omega_rad_s for f in check.folds)
    assert len(found) == len(expected) == 2
    np.testing.assert_allclose(found, expected, rtol=1e-6)
    assert curve.cusp is not None and 0.05 < curve.cusp.parameter < p_check
    below = frequency_response(make(0.95 * curve.cusp.parameter), (0.8, 1.4), harmonics=5,
                               n_samples=64)
    assert not below.folds
