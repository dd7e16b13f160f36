"""How stability is lost: a period doubling of a piecewise-linear oscillator, located by HB with
Floquet multipliers, and its period-2 branch, against the exact piecewise solution and against
time integration through the contact.

System (tests/support/piecewise_linear.py): x'' + 0.05 x' + x + 20 (x − 0.1)₊ = 1.5 sin Ωt. The
period-1 branch loses stability by period doubling at Ω ≈ 2.328 rad/s (orbit well inside the
contact, amplitude ≈ 0.47) and the period-2 branch born there is stable at Ω ≈ 2.7 and 2.9.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from thrustdyn.errors import InputError
from thrustdyn.solvers.bifurcations import (
    crossing_kind, doubling_direction, floquet_vector_at_start, locate_bifurcations,
    period_doubled_branch,
)
from thrustdyn.solvers.event_integration import integrate_with_events
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.periodic_branch import periodic_branch
from thrustdyn.solvers.steady_state import classify_poincare_set

from support.piecewise_linear import UnilateralSpring1DOF

H = 16


@pytest.fixture(scope="module")
def doubling():
    s = UnilateralSpring1DOF(k_contact=20.0, gap=0.1, P=1.5, c=0.05)
    br, problem = periodic_branch(s, (3.0, 2.0), harmonics=H, amplitude_scale_m=0.5)
    bifs = locate_bifurcations(br, problem, tol=1e-7)
    return s, br, problem, bifs


def exact_period_map_multiplier(s, W, guess):
    """The most negative eigenvalue of the exact period-1 map's Jacobian (central differences)."""
    z = s.periodic_orbit(W, 1, guess)
    h = 1e-6
    J = np.empty((2, 2))
    for j in range(2):
        d = np.zeros(2)
        d[j] = h
        J[:, j] = (np.array(s.flow(*(z + d), 0.0, 2 * np.pi / W, W))
                   - np.array(s.flow(*(z - d), 0.0, 2 * np.pi / W, W))) / (2 * h)
    return np.min(np.linalg.eigvals(J).real), z


def start_state(C, W, k):
    Hc = (C.shape[0] - 1) // 2
    b = FourierBasis(Hc, 4 * Hc + 2)
    E0 = b.matrix(np.array([0.0]))
    return float((E0 @ C)[0, 0]), float(W / k * (E0 @ (b.D @ C))[0, 0])


def test_period_doubling_located_where_the_exact_multiplier_is_minus_one(doubling):
    s, br, problem, bifs = doubling
    assert [b.kind for b in bifs] == ["period-doubling"]
    pd = bifs[0]
    assert abs(pd.multiplier + 1) < 1e-4 and pd.bracket <= 1e-7 and pd.smooth
    assert pd.amplitude_m[0] > 4 * s.g  # a doubling deep in the contact, not a grazing
    # the exact period map: its multiplier passes −1 at the same Ω
    guess = start_state(pd.coefficients, pd.excitation_frequency_rad_s, 1)
    W_exact = brentq(lambda W: exact_period_map_multiplier(s, W, guess)[0] + 1.0,
                     pd.excitation_frequency_rad_s - 0.01, pd.excitation_frequency_rad_s + 0.01,
                     xtol=1e-7)
    assert pd.excitation_frequency_rad_s == pytest.approx(W_exact, abs=3e-4)  # 2.5e-4 at H = 16
    # stable below (Ω decreasing from 3 to 2 along the branch: unstable first), unstable above
    W = br.excitation_frequency_rad_s
    assert np.all(br.stable[W < pd.excitation_frequency_rad_s - 1e-3])
    assert not np.any(br.stable[(W > pd.excitation_frequency_rad_s + 1e-3) & (W < 2.9)])


def test_switch_direction_is_the_critical_floquet_vector(doubling):
    s, br, problem, bifs = doubling
    pd = bifs[0]
    hb2, y_star, p, sigma = doubling_direction(pd, s, H)
    assert sigma < 1e-4
    x0, v0 = start_state(p.reshape(-1, 1), y_star[-1], 1)  # p in the base Ω/2
    v = floquet_vector_at_start(problem.hb, pd.coefficients.ravel(), pd.base_frequency_rad_s, -1.0)
    a = np.array([x0, v0 / pd.base_frequency_rad_s])
    b = np.array([v[0], v[1] / pd.base_frequency_rad_s])
    assert abs(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b)) > 0.999


@pytest.fixture(scope="module")
def period_two(doubling):
    s, br, problem, bifs = doubling
    return period_doubled_branch(s, bifs[0], H, (2.0, 2.95), 0.5)


@pytest.mark.parametrize("W_target", [2.7, 2.9])
def test_period_two_branch_against_exact_piecewise_orbit_and_time_integration(
        doubling, period_two, W_target):
    s = doubling[0]
    br2 = period_two
    assert br2.subharmonic == 2
    i = int(np.argmin(np.abs(br2.excitation_frequency_rad_s - W_target)))
    W, C = br2.excitation_frequency_rad_s[i], br2.coefficients[i]
    assert abs(W - W_target) < 0.05 and br2.stable[i]
    b2 = FourierBasis(2 * H, 16 * 2 * H)
    assert np.linalg.norm(C[1:3]) > 0.05  # a real line at Ω/2
    x0, v0 = start_state(C, W, 2)
    z = s.periodic_orbit(W, 2, [x0, v0])
    t = np.linspace(0.0, 4 * np.pi / W, 301)
    np.testing.assert_allclose((b2.matrix(W / 2 * t) @ C)[:, 0], s.evaluate(z, W, 2, t),
                               atol=1e-4)
    # long time integration from near the orbit settles on period 2, on the same orbit
    T = 2 * np.pi / W
    r = integrate_with_events(s, (0.0, 200 * T), [x0 + 1e-3], [v0], s.band_edges, W,
                              t_eval_s=np.arange(150, 200) * T)
    section = np.c_[r.x_m[0], r.v_m_s[0]]
    state = classify_poincare_set(section, 6, tol=1e-5)
    assert (state.kind, state.period) == ("periodic", 2)
    assert np.min(np.linalg.norm(section[-2:] - z, axis=1)) < 1e-4


def test_crossing_kinds():
    assert crossing_kind(1.0 + 0j) == "fold"
    assert crossing_kind(-1.0 + 1e-6j) == "period-doubling"
    assert crossing_kind(np.exp(0.7j)) == "neimark-sacker"


def test_bad_location_tolerance_is_an_input_error(doubling):
    s, br, problem, _ = doubling
    with pytest.raises(InputError):
        locate_bifurcations(br, problem, tol=0.0)


class ShearedWithUnstableMode:
    """The piecewise-linear oscillator (z₀) beside a linear mode with negative damping
    (z₁'' − 24 z₁' + 200 z₁ = 0, multipliers ≈ 1e14 per period at the doubling), written in
    the sheared coordinates x = T·z, T = [[1, 0], [0.7, 1]]: T⁻ᵀT⁻¹·x'' + T⁻ᵀ·f_z(T⁻¹x, T⁻¹x')
    = T⁻ᵀ·(P, 0). The contact stays on x₀ = z₀ (its kink declared there). The Floquet vector of
    −1 is then T·e₀ times the 1-DOF oscillator's, in both position and velocity."""

    n_dof = 2
    T = np.array([[1.0, 0.0], [0.7, 1.0]])

    def __init__(self, inner):
        self.inner = inner
        self.Ti = np.linalg.inv(self.T)
        self.mass_matrix = self.Ti.T @ self.Ti
        self.static_force = np.zeros(2)
        self.excitation = self.Ti.T @ np.array([inner.P, 0.0])

    @property
    def force_kinks(self):
        return self.inner.force_kinks

    def internal_force(self, x, v):
        z, zv = self.Ti @ x, self.Ti @ v
        f0, k0, c0 = self.inner.internal_force(z[:1], zv[:1])
        N = x.shape[1]
        f = np.vstack([f0, 200.0 * z[1] - 24.0 * zv[1]])
        K, C = np.zeros((2, 2, N)), np.zeros((2, 2, N))
        K[0, 0], K[1, 1], C[0, 0], C[1, 1] = k0[0, 0], 200.0, c0[0, 0], -24.0
        K = np.einsum("ji,jkn,kl->iln", self.Ti, K, self.Ti)
        C = np.einsum("ji,jkn,kl->iln", self.Ti, C, self.Ti)
        return self.Ti.T @ f, K, C

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


def test_critical_floquet_vector_below_a_much_larger_multiplier(doubling):
    """At the doubling of the sheared system the −1 multiplier sits ~14 orders below the
    largest: its vector from the steps (product_eigenvector) is the exact one; the formed
    monodromy's eigenvector is 1e-2 off (and its −1 has become a complex pair)."""
    from thrustdyn.solvers.adaptive_harmonics import subharmonic_balance
    from thrustdyn.solvers.periodic_branch import floquet_multipliers
    from thrustdyn.solvers.stability import monodromy_matrix

    s, br, problem, bifs = doubling
    pd = bifs[0]
    w = pd.base_frequency_rad_s
    v1 = floquet_vector_at_start(problem.hb, pd.coefficients.ravel(), w, -1.0)
    system = ShearedWithUnstableMode(s)
    hb = subharmonic_balance(system, H, 1, 16)
    Qz = np.hstack([pd.coefficients.reshape(-1, 1), np.zeros((2 * H + 1, 1))])
    q = (Qz @ system.T.T).ravel()
    assert np.max(np.abs(hb.residual(q, w)[0])) < 1e-10  # the same orbit
    mu = floquet_multipliers(hb, q, w)
    assert np.max(np.abs(mu)) > 1e13 and np.min(np.abs(mu + 1.0)) < 1e-4
    exact = np.concatenate([system.T[:, 0] * v1[0], system.T[:, 0] * v1[1]])
    exact /= np.linalg.norm(np.concatenate([exact[:2], exact[2:] / w]))
    v = floquet_vector_at_start(hb, q, w, -1.0)
    assert v == pytest.approx(exact * np.sign(exact[np.argmax(np.abs(exact))]), abs=1e-8)
    lam, V = np.linalg.eig(monodromy_matrix(hb, q, w))
    formed = V[:, int(np.argmin(np.abs(lam + 1.0)))].real
    formed /= np.linalg.norm(np.concatenate([formed[:2], formed[2:] / w]))
    assert 1.0 - abs(formed @ exact) / np.linalg.norm(formed) / np.linalg.norm(exact) > 1e-5


def test_event_steady_state_classifies_the_period_two_orbit(doubling, period_two):
    """The generic event-located steady state (solvers.event_steady_state) from near the
    period-2 HB orbit at Ω = 2.7: periodic of period 2, its line at Ω/2 and its amplitude
    those of the HB orbit; the piecewise oscillator's kink is its event."""
    from thrustdyn.solvers.event_steady_state import event_steady_state

    s = doubling[0]
    i = int(np.argmin(np.abs(period_two.excitation_frequency_rad_s - 2.7)))
    W, C = period_two.excitation_frequency_rad_s[i], period_two.coefficients[i]
    x0, v0 = start_state(C, W, 2)
    st = event_steady_state(s, W, [x0 + 1e-3], [v0], transient_periods=150,
                            section_periods=16, periodic_tol=1e-5, rtol=1e-10, atol_m=1e-13)
    assert (st.state.kind, st.state.period) == ("periodic", 2)
    half = [L for L in st.state.lines if L.kind == "sub-harmonic" and L.order == (1, 2)]
    assert half and half[0].amplitude == pytest.approx(np.linalg.norm(C[1:3, 0]), rel=1e-3)
    b2 = FourierBasis(2 * H, 16 * 2 * H)
    x = (b2.E @ C)[:, 0]
    assert st.amplitude_m == pytest.approx(np.ptp(x) / 2, rel=1e-3)
    assert st.crossings_per_period == pytest.approx(1.0)  # one contact per period, 2 crossings
