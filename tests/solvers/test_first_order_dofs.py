"""Systems with first-order DOFs (solvers.system ``first_order_dofs``): a Liénard oscillator
with a lagged state in its feedback, against closed forms (its characteristic polynomial, its
Hopf point, ℓ₁ of the one-way coupled lag, the lag's harmonics as a linear filter, Liouville's
formula for the Floquet multipliers) and against a second method (the normal form's amplitudes
against harmonic balance, harmonic balance against time integration)."""

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.solvers.hopf import hopf_points
from thrustdyn.solvers.limit_cycle import limit_cycle_branch
from thrustdyn.solvers.linear import linear_modes_at, modal_decomposition
from thrustdyn.solvers.static import solve_static
from thrustdyn.solvers.system import FirstOrderForm, first_order_dofs
from thrustdyn.solvers.time_integration import integrate


class LaggedLienard:
    """m·x'' − (p + σx²)·x' + k·x + g·z = 0,  τ·z' + z − x = 0.

    z is a first-order DOF (no inertia, rate coefficient τ): the lagged x fed back with the
    gain g. Characteristic polynomial (m·λ² − p·λ + k)(τλ + 1) + g = 0.
    """

    def __init__(self, p, sigma=-1.0, g=0.0, tau=0.5, m=1.0, k=1.0):
        self.p, self.sigma, self.g, self.tau, self.k = float(p), sigma, g, tau, k
        self.n_dof = 2
        self.mass_matrix = np.diag([float(m), 0.0])
        self.static_force = np.zeros(2)
        self.excitation = np.zeros(2)
        self.first_order_dofs = np.array([1])
        self.first_order_rate_coefficients = np.array([float(tau)])

    def internal_force(self, x, v):
        x1, z = x
        v1, vz = v
        c = self.p + self.sigma * x1**2
        f = np.array([self.k * x1 - c * v1 + self.g * z, self.tau * vz + z - x1])
        S = x.shape[1]
        kx = np.zeros((2, 2, S))
        kx[0, 0] = self.k - 2 * self.sigma * x1 * v1
        kx[0, 1] = self.g
        kx[1, 0] = -1.0
        kx[1, 1] = 1.0
        cv = np.zeros((2, 2, S))
        cv[0, 0] = -c
        cv[1, 1] = self.tau
        return f, kx, cv

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


def _hopf_closed_form(g, tau, m=1.0, k=1.0):
    """(p_c, ω_c): λ = iω on (mλ² − pλ + k)(τλ + 1) + g = 0 gives p = τ(k − mω²) and
    (k − mω²)(1 + τ²ω²) = −g, a quadratic in ω²."""
    a, b, c = m * tau**2, -(k * tau**2 - m), -(k + g)
    u = (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)
    return tau * (k - m * u), np.sqrt(u)


def test_declared_first_order_dofs_and_the_contract_checks():
    s = LaggedLienard(0.1)
    assert first_order_dofs(s).tolist() == [1]
    form = FirstOrderForm(s)
    assert form.n_state == 3
    bad = LaggedLienard(0.1)
    bad.mass_matrix = np.eye(2)
    with pytest.raises(InputError, match="mass_matrix"):
        FirstOrderForm(bad)
    bad = LaggedLienard(0.1)
    bad.first_order_rate_coefficients = np.array([-1.0])
    with pytest.raises(InputError, match="first_order_rate_coefficients"):
        FirstOrderForm(bad)
    with pytest.raises(InputError, match="first_order"):
        modal_decomposition(s.mass_matrix, np.eye(2), np.diag([1.0, 0.5]), basis=np.eye(2),
                            first_order=[1])


@pytest.mark.parametrize("p, g, tau", [(0.1, 0.0, 0.5), (-0.2, 0.6, 0.3), (0.05, 2.0, 1.5)])
def test_modes_are_the_roots_of_the_characteristic_polynomial(p, g, tau):
    s = LaggedLienard(p, g=g, tau=tau)
    m = linear_modes_at(s, np.zeros(2))
    roots = np.roots(np.polymul([1.0, -p, 1.0], [tau, 1.0]) + np.array([0, 0, 0, g]))
    assert m.eigenvalues.size == 3
    np.testing.assert_allclose(np.sort_complex(m.eigenvalues), np.sort_complex(roots),
                               rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("g, tau", [(0.5, 0.3), (1.2, 0.8)])
def test_hopf_point_of_the_lagged_feedback_against_its_closed_form(g, tau):
    p_c, w_c = _hopf_closed_form(g, tau)
    scan = hopf_points(lambda p: LaggedLienard(p, g=g, tau=tau), (p_c - 0.5, p_c + 0.5),
                       parameter="p", n_steps=5)
    (h,) = scan.points
    assert abs(h.value - p_c) <= h.tolerance + 1e-11  # the closed form's own round-off
    assert h.omega_rad_s == pytest.approx(w_c, rel=1e-9)


@pytest.mark.parametrize("sigma, tau", [(-0.5, 0.4), (0.7, 1.3)])
def test_lyapunov_coefficient_of_a_one_way_lag(sigma, tau):
    """g = 0: x is the Liénard oscillator (ℓ₁ = σ/(2mω₀) for a unit x eigenvector) and z its
    lagged copy, z = x/(1 + iω₀τ); ℓ₁ scales with |φ_x|² of the eigenvector normalised over
    (x, z): ℓ₁ = σ/(2ω₀)/(1 + 1/(1 + ω₀²τ²)) (m = k = 1, ω₀ = 1)."""
    scan = hopf_points(lambda p: LaggedLienard(p, sigma=sigma, tau=tau), (-1.0, 1.0),
                       parameter="p", n_steps=7)
    (h,) = scan.points
    assert abs(h.value) <= max(h.tolerance, 1e-12)
    expected = sigma / 2.0 / (1.0 + 1.0 / (1.0 + tau**2))
    assert h.first_lyapunov_coefficient == pytest.approx(expected, rel=1e-7)
    assert h.criticality == ("supercritical" if sigma < 0 else "subcritical")


def test_lyapunov_coefficient_with_feedback_predicts_the_harmonic_balance_amplitudes():
    """g ≠ 0 (no closed form): ℓ₁ by Kuznetsov's formula on the first-order state against
    the one the smallest HB cycles imply, A² = 4|φ_x|²·(−dReλ/dp)(p − p_c)/(ω₀ℓ₁) + O(A⁴)."""
    def at(p):
        return LaggedLienard(p, sigma=-0.8, g=0.7, tau=0.6)

    p_c, _ = _hopf_closed_form(0.7, 0.6)
    scan = hopf_points(at, (p_c - 0.4, p_c + 0.4), parameter="p", n_steps=6)
    (h,) = scan.points
    br = limit_cycle_branch(at, (p_c - 0.4, p_c + 0.4), h, harmonics=7, phase_dof=0,
                            start_amplitude_m=1e-2, amplitude_scale_m=0.1, ds=0.02,
                            max_points=6, stability=False)
    C = br.coefficients_m
    A = np.hypot(C[:, 1, 0], C[:, 2, 0])
    a = abs(h.shape[0])
    inferred = -h.crossing_rate * (br.value - h.value) * 4 * a**2 / (h.omega_rad_s * A**2)
    c0 = (inferred[0] * A[1] ** 2 - inferred[1] * A[0] ** 2) / (A[1] ** 2 - A[0] ** 2)
    assert c0 == pytest.approx(h.first_lyapunov_coefficient, rel=1e-4)
    assert br.frequency_Hz[0] == pytest.approx(h.frequency_Hz, rel=1e-4)


def _cycle(p, g, tau, sigma=-1.0, H=15):
    def at(q):
        return LaggedLienard(q, sigma=sigma, g=g, tau=tau)

    p_c, _ = _hopf_closed_form(g, tau) if g else (0.0, 1.0)
    scan = hopf_points(at, (p_c - 0.1, p + 0.1), parameter="p", n_steps=4)
    (h,) = scan.points
    br = limit_cycle_branch(at, (p_c - 0.1, p), h, harmonics=H, phase_dof=0,
                            start_amplitude_m=1e-2, amplitude_scale_m=1.0, ds=0.05, ds_max=0.2,
                            max_points=400)
    assert br.value[-1] == pytest.approx(p, abs=1e-9)
    return at, br


def test_the_lag_state_of_a_cycle_is_the_linear_filter_of_x_and_liouville_holds():
    """g = 0, p = 0.3: z's harmonics are x's through 1/(1 + ikωτ) (the lag's exact transfer
    function); the product of the two nontrivial Floquet multipliers of the 3-D state is
    exp ∮ div F dt = exp ∫₀ᵀ ((p + σx²)/m − 1/τ) dt (Liouville), the trivial one +1."""
    tau = 0.4
    _, br = _cycle(0.3, 0.0, tau)
    j = br.n_points - 1
    C = br.coefficients_m[j]
    H = br.harmonics
    k = np.arange(1, H + 1)
    w = br.omega_rad_s[j]
    zx = (C[1::2, 0] - 1j * C[2::2, 0]) / (1 + 1j * k * w * tau)
    np.testing.assert_allclose(C[1::2, 1] - 1j * C[2::2, 1], zx, atol=1e-9)
    assert C[0, 1] == pytest.approx(C[0, 0], abs=1e-12)
    tt = np.linspace(0, 2 * np.pi, 4096, endpoint=False)
    x = C[0, 0] + np.cos(np.outer(tt, k)) @ C[1::2, 0] + np.sin(np.outer(tt, k)) @ C[2::2, 0]
    T = br.period_s[j]
    liouville = np.exp((np.mean(0.3 - x**2) - 1 / tau) * T)
    assert br.multipliers.shape[1] == 2
    assert abs(np.prod(br.multipliers[j])) == pytest.approx(liouville, rel=1e-6)
    assert br.trivial_multiplier_error[j] < 1e-7
    assert br.stable[j]


def test_harmonic_balance_against_time_integration_with_feedback():
    """g = 0.6, τ = 0.3, p = p_c + 0.2: the integration started 20 % off the HB cycle settles
    on it (stable by Floquet): amplitude and period within 1 % (here far better)."""
    g, tau = 0.6, 0.3
    p_c, _ = _hopf_closed_form(g, tau)
    at, br = _cycle(p_c + 0.2, g, tau)
    j = br.n_points - 1
    assert br.stable[j]
    T = br.period_s[j]
    s = at(br.value[j])
    C = br.coefficients_m[j]
    x0 = 1.2 * (C[0] + C[1::2].sum(axis=0))
    t = np.linspace(30 * T, 40 * T, 2001)
    r = integrate(s, (0.0, 40 * T), x0=x0, v0=np.zeros(2), t_eval=t, method="DOP853",
                  rtol=1e-10, atol=1e-12)
    x = r.x_m[0]
    i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    crossings = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    assert np.mean(np.diff(crossings)) == pytest.approx(T, rel=1e-4)
    assert 0.5 * (x.max() - x.min()) == pytest.approx(br.amplitude_m[j, 0], rel=1e-3)
    # the first-order DOF's velocity is its equation's, not a state
    np.testing.assert_allclose(r.v_m_s[1], (r.x_m[0] - r.x_m[1]) / tau, rtol=1e-9, atol=1e-12)


def test_static_state_and_load_law_refusal():
    s = LaggedLienard(0.1, g=0.5)
    assert np.allclose(solve_static(s).x, 0.0)
    with pytest.raises(InputError, match="load_law"):
        integrate(s, (0.0, 1.0), load_law=lambda t: 1.0)
