"""Harmonic balance on the Duffing oscillator x'' + 0.05x' + x + 0.1x³ = 0.18·cos(Ωt).

Our excitation is 0.18·sin(Ωt): a time shift of the cosine forcing, which leaves every
amplitude and fold unchanged. With H = 1 the HB is the classical single-harmonic solution, whose
amplitude response is closed-form (issue 4):
    Ω² = 1 − c²/2 + ¾γa² ± √(P²/a² + c⁴/4 − c² − ¾c²γa²).
"""

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from support.hb_systems import Duffing, branch_solutions_at
from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.solvers.continuation import frequency_response
from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, solve_hb

C, GAMMA, P = 0.05, 0.1, 0.18


def closed_form_omega(a, sign):
    disc = P**2 / a**2 + C**4 / 4 - C**2 - 0.75 * C**2 * GAMMA * a**2
    return np.sqrt(1 - C**2 / 2 + 0.75 * GAMMA * a**2 + sign * np.sqrt(disc))


def closed_form_peak():
    disc = lambda a: P**2 / a**2 + C**4 / 4 - C**2 - 0.75 * C**2 * GAMMA * a**2
    a = brentq(disc, 1.0, 10.0, xtol=1e-15)
    return a, closed_form_omega(a, +1) if disc(a) >= 0 else np.sqrt(1 - C**2 / 2 + 0.75 * GAMMA * a**2)


@pytest.fixture(scope="module")
def frf_h1():
    return frequency_response(Duffing(), (0.5, 1.6), harmonics=1)


def test_closed_form_reference_values():
    """The closed form itself reproduces the issue's numbers (guards the reference)."""
    a, w = closed_form_peak()
    assert a == pytest.approx(2.841625, abs=1e-6)
    assert w == pytest.approx(1.266634, abs=1e-6)


def test_h1_peak_and_folds_match_closed_form(frf_h1):
    a_pk, w_pk = closed_form_peak()
    r = frf_h1
    assert r.success
    assert r.peak.amplitude_m == pytest.approx(a_pk, abs=1e-6)
    assert r.peak.omega_rad_s == pytest.approx(w_pk, abs=1e-6)
    kinds = [f.kind for f in r.folds]
    assert kinds == ["jump-down", "jump-up"]
    # both folds lie on the upper root Ω₊(a) (the right flank folds back twice):
    # jump-up fold = its local minimum, jump-down fold = its local maximum just below the peak
    up = minimize_scalar(lambda a: closed_form_omega(a, +1), bounds=(0.5, 2.5),
                         method="bounded", options={"xatol": 1e-12})
    down = minimize_scalar(lambda a: -closed_form_omega(a, +1), bounds=(1.5, a_pk - 1e-12),
                           method="bounded", options={"xatol": 1e-12})
    assert up.fun == pytest.approx(1.115586, abs=1e-6)
    f_down, f_up = r.folds
    assert f_up.omega_rad_s == pytest.approx(up.fun, abs=1e-6)
    assert f_up.amplitude_m[0] == pytest.approx(up.x, abs=1e-4)  # flat in a at a fold
    assert f_down.omega_rad_s == pytest.approx(-down.fun, abs=1e-6)


def test_h1_every_point_on_the_closed_form_curve(frf_h1):
    """Each continuation point satisfies P² = a²[(1 + ¾γa² − Ω²)² + c²Ω²] (relative 1e-9)."""
    r = frf_h1
    a, w = r.amplitude_m[:, 0], r.omega_rad_s
    lhs = a**2 * ((1 + 0.75 * GAMMA * a**2 - w**2) ** 2 + C**2 * w**2)
    np.testing.assert_allclose(lhs, P**2, rtol=1e-9)


def _amplitudes_at(r, w):
    """HB amplitudes at exactly ω = w on every branch of r crossing it (in branch order)."""
    return np.array([a for a, _, _ in branch_solutions_at(r, w, Duffing(), tol=1e-12)])


@pytest.fixture(scope="module")
def frf_by_order():
    return {H: frequency_response(Duffing(), (0.5, 1.6), harmonics=H, stability=False)
            for H in (3, 5, 7, 15)}


def test_h_convergence_of_the_whole_curve(frf_by_order):
    """H = 3 → 5 → 7 against H = 15: on every branch at several ω, at the peak and at both folds
    the error shrinks with H, and H = 7 is converged to 1e-6 relative."""
    res = frf_by_order
    ref = res[15]
    omegas = (0.7, 1.0, 1.12, 1.2, 1.26, 1.5)
    a_ref = {w: _amplitudes_at(ref, w) for w in omegas}
    assert a_ref[1.2].size == 3  # all three branches compared where they coexist
    err = {}
    for H in (3, 5, 7):
        r = res[H]
        e = [np.max(np.abs(_amplitudes_at(r, w) - a_ref[w]) / a_ref[w]) for w in omegas]
        e.append(abs(r.peak.amplitude_m - ref.peak.amplitude_m) / ref.peak.amplitude_m)
        e += [abs(f.omega_rad_s - g.omega_rad_s) / g.omega_rad_s for f, g in zip(r.folds, ref.folds)]
        err[H] = max(e)
    assert err[7] < err[5] < err[3]
    assert err[7] < 1e-6
    # the cubic term makes H = 1 differ visibly from the converged curve (the test can fail)
    assert abs(res[7].peak.amplitude_m - closed_form_peak()[0]) > 1e-3


def test_h_convergence_is_reported_per_point(frf_by_order):
    """The share of the highest harmonic, reported per point (result and Dataset), decays with
    H and bounds the actual amplitude error against the converged curve."""
    res = frf_by_order
    top = {H: res[H].highest_harmonic_ratio.max() for H in (3, 5, 7)}
    assert top[7] < 0.1 * top[5] < 0.01 * top[3]  # geometric decay (≈ 60× per two orders)
    assert top[7] < 1e-5
    for H in (3, 5, 7):
        peak_err = abs(res[H].peak.amplitude_m - res[15].peak.amplitude_m) / res[15].peak.amplitude_m
        assert peak_err < top[H]
    ds = res[7].to_dataset()
    np.testing.assert_array_equal(ds["highest_harmonic_ratio"].values, res[7].highest_harmonic_ratio)


def test_aft_projection_is_the_fft():
    """The explicit DFT projector P of the AFT gives the real Fourier coefficients of numpy's
    FFT of the samples (for any signal, aliasing included)."""
    basis = FourierBasis(7, 60)
    rng = np.random.default_rng(4)
    f = rng.normal(size=basis.n_samples)
    c = np.fft.rfft(f) / basis.n_samples
    expected = np.empty(basis.size)
    expected[0] = c[0].real
    expected[1::2] = 2 * c[1:8].real
    expected[2::2] = -2 * c[1:8].imag
    np.testing.assert_allclose(basis.P @ f, expected, atol=1e-14)
    # and E·P is the identity on the series of order H
    np.testing.assert_allclose(basis.P @ basis.E, np.eye(basis.size), atol=1e-13)


def test_residual_jacobians_against_finite_differences():
    hb = HarmonicBalance(Duffing(), FourierBasis(5, 48))
    rng = np.random.default_rng(1)
    q = rng.normal(size=hb.size) * 0.5
    w = 1.1
    R, Jq, Jw, _ = hb.residual(q, w)
    h = 1e-6
    Jfd = np.column_stack([(hb.residual(q + h * e, w)[0] - hb.residual(q - h * e, w)[0]) / (2 * h)
                           for e in np.eye(hb.size)])
    np.testing.assert_allclose(Jq, Jfd, atol=1e-8)
    np.testing.assert_allclose(Jw, (hb.residual(q, w + h)[0] - hb.residual(q, w - h)[0]) / (2 * h),
                               atol=1e-8)


def test_linear_oscillator_is_exact_at_h1():
    """γ = 0: the HB gives the exact steady amplitude P/√((k − Ω²)² + (cΩ)²)."""
    sol = solve_hb(Duffing(gamma=0.0), 0.9, harmonics=3)
    assert sol.amplitude_m[0] == pytest.approx(P / np.hypot(1 - 0.81, 0.05 * 0.9), rel=1e-12)


def test_non_converged_newton_raises():
    with pytest.raises(ConvergenceError) as err:
        solve_hb(Duffing(), 1.2, harmonics=7, max_iter=1, q0=np.zeros(15) + 0.3)
    assert err.value.residual > 0


def test_bad_inputs():
    with pytest.raises(InputError):
        solve_hb(Duffing(), -1.0)
    with pytest.raises(InputError):
        FourierBasis(7, 20)  # fewer than 2(2H+1) samples


def test_two_dof_jacobians_against_finite_differences():
    """The n-DOF (einsum) path of the residual and of Hill's pencil."""
    from support.hb_systems import TwoMassDuffing

    hb = HarmonicBalance(TwoMassDuffing(), FourierBasis(3, 28))
    rng = np.random.default_rng(2)
    q = rng.normal(size=hb.size) * 0.3
    w = 0.9
    R, Jq, Jw, _ = hb.residual(q, w)
    h = 1e-6
    Jfd = np.column_stack([(hb.residual(q + h * e, w)[0] - hb.residual(q - h * e, w)[0]) / (2 * h)
                           for e in np.eye(hb.size)])
    np.testing.assert_allclose(Jq, Jfd, atol=1e-8)
    np.testing.assert_allclose(Jw, (hb.residual(q, w + h)[0] - hb.residual(q, w - h)[0]) / (2 * h),
                               atol=1e-8)
    M0, M1, M2 = hb.linear_matrices(q, w)
    np.testing.assert_allclose(M0, Jq, atol=1e-12)
