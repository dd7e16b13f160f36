"""Hopf points: location, frequency and the first Lyapunov coefficient against closed forms
and against the amplitudes of harmonic balance, and the errors of issue 22."""

import numpy as np
import pytest

from support.self_excited import Lienard, RealPairTurningComplex, TwoMassSelfExcited
from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.solvers.hopf import HopfScan, hopf_points
from thrustdyn.solvers.limit_cycle import limit_cycle_branch


@pytest.mark.parametrize("sigma, m, k, kind", [(0.7, 1.0, 1.0, "subcritical"),
                                               (-0.5, 2.0, 3.0, "supercritical")])
def test_normal_form_point_and_lyapunov_coefficient(sigma, m, k, kind):
    """m x'' − (p − p_c + σx²)x' + kx = 0: p_c, ω₀ = √(k/m), dRe λ/dp = 1/(2m) and
    ℓ₁ = σ/(2mω₀) (first-order averaging, tests/support/self_excited.py)."""
    p_c = 0.3
    scan = hopf_points(lambda p: Lienard(p - p_c, sigma, 0.0, m, k), (-1.0, 1.0),
                       parameter="p", n_steps=7)
    (h,) = scan.points
    w0 = np.sqrt(k / m)
    assert abs(h.value - p_c) <= max(h.tolerance, 1e-12)
    assert h.tolerance <= 2e-9
    assert h.frequency_Hz == pytest.approx(w0 / (2 * np.pi), rel=1e-9)
    assert h.crossing_rate == pytest.approx(1 / (2 * m), rel=1e-6)
    assert h.first_lyapunov_coefficient == pytest.approx(sigma / (2 * m * w0), rel=1e-8)
    assert h.criticality == kind
    assert abs(h.shape[0]) == pytest.approx(1.0)


def test_lyapunov_coefficient_predicts_the_harmonic_balance_amplitudes():
    """Two masses, quadratic and cubic springs, a static load: the B-terms of Kuznetsov's
    formula matter. Near the Hopf point the HB cycles' first harmonic A of the phase DOF obeys
    A² = 4|φ_a|²·(−dReλ/dp)(p − p_c)/(ω₀ℓ₁) + O(A⁴); ℓ₁ inferred from the smallest cycles
    must equal the formula's."""
    scan = hopf_points(TwoMassSelfExcited, (0.0, 1.0), parameter="p", n_steps=8)
    (h,) = scan.points
    assert h.criticality == "subcritical"
    br = limit_cycle_branch(TwoMassSelfExcited, (0.0, 1.0), h, harmonics=7,
                            start_amplitude_m=1e-2, amplitude_scale_m=0.1, ds=0.02,
                            max_points=6, stability=False)
    C = br.coefficients_m
    A = np.hypot(C[:, 1, br.phase_dof], C[:, 2, br.phase_dof])
    a = abs(h.shape[br.phase_dof])
    inferred = -h.crossing_rate * (br.value - h.value) * 4 * a**2 / (h.omega_rad_s * A**2)
    # (p − p_c)/A² = c₀ + c₁A²: extrapolate the two smallest cycles to A → 0
    c0 = (inferred[0] * A[1] ** 2 - inferred[1] * A[0] ** 2) / (A[1] ** 2 - A[0] ** 2)
    assert c0 == pytest.approx(h.first_lyapunov_coefficient, rel=1e-4)
    # the small cycle's frequency tends to the linear eigenvalue's
    assert br.frequency_Hz[0] == pytest.approx(h.frequency_Hz, rel=1e-4)
    # and the normal form's amplitude estimate holds for it
    np.testing.assert_allclose(h.amplitude_estimate_m(br.value[0]), br.amplitude_m[0], rtol=1e-3)


def test_scan_follows_the_static_state_and_round_trips():
    scan = hopf_points(TwoMassSelfExcited, (0.0, 1.0), parameter="load_N", start=0.5, n_steps=4)
    assert scan.values[0] == 0.0 and scan.values[-1] == 1.0 and 0.5 in scan.values
    assert np.all(np.diff(np.sign(scan.critical_growth_rate_1_s)) >= 0)
    back = HopfScan.from_dataset(scan.to_dataset())
    assert back.parameter == "load_N"
    np.testing.assert_array_equal(back.states_m, scan.states_m)
    assert back.points[0].value == scan.points[0].value
    assert back.points[0].criticality == scan.points[0].criticality
    np.testing.assert_array_equal(back.points[0].shape, scan.points[0].shape)


def test_no_crossing_no_point():
    scan = hopf_points(lambda p: Lienard(-0.1 - p, 1.0), (0.0, 1.0), n_steps=3)
    assert scan.points == ()
    assert np.all(scan.critical_growth_rate_1_s < 0)


def test_a_range_that_does_not_bracket_the_start_is_an_input_error():
    with pytest.raises(InputError, match="load_kN range.*start value load_kN = 12"):
        hopf_points(lambda p: Lienard(p), (0.0, 10.0), parameter="load_kN", start=12.0)
    with pytest.raises(InputError, match="flow_l_min range"):
        hopf_points(lambda p: Lienard(p), (5.0, 1.0), parameter="flow_l_min")


def test_a_sign_change_that_is_not_a_crossing_is_a_convergence_error():
    """max Re λ of the complex pairs jumps from −0.1 to +1 at p = 1 (a real pair turning
    complex): bracketed, not locatable, reported with its residual, never as absent."""
    with pytest.raises(ConvergenceError) as err:
        hopf_points(RealPairTurningComplex, (0.0, 2.0), n_steps=5)
    assert err.value.residual >= 0.09
    assert "Hopf point in p" in str(err.value)


class _JumpAtCrossing:
    """Liénard's Re λ = q/2 with q = p − 0.5 ∓ 0.004: max Re λ jumps from −0.002 to +0.002 at
    p = 0.5 (a model continuous only to a resolution, as film tables rebuilt per value)."""

    def __new__(cls, p):
        return Lienard(p - 0.5 + (0.004 if p > 0.5 else -0.004), sigma=-1.0)


def test_a_jump_through_zero_is_located_within_a_stated_growth_tolerance():
    """With the default growth tolerance the jump is a ConvergenceError; with a tolerance
    above the jump's size it is located at p = 0.5 to the requested tolerance in p, its
    residual |Re λ| stated (≤ the jump's half size)."""
    with pytest.raises(ConvergenceError) as err:
        hopf_points(_JumpAtCrossing, (0.0, 1.0), n_steps=3, tol=1e-6)
    assert err.value.residual == pytest.approx(0.002, rel=1e-6)
    (h,) = hopf_points(_JumpAtCrossing, (0.0, 1.0), n_steps=3, tol=1e-6,
                       growth_tol_1_s=0.003).points
    assert abs(h.value - 0.5) <= 1e-6 and h.tolerance <= 1e-6
    assert h.residual_1_s == pytest.approx(0.002, abs=1e-6)


def test_van_der_pol_hopf_point_is_degenerate():
    """At μ = 0 van der Pol is linear: ℓ₁ = 0, never labelled by the sign of round-off."""
    from support.self_excited import van_der_pol

    (h,) = hopf_points(van_der_pol, (-0.5, 0.5), n_steps=5).points
    assert abs(h.value) <= 1e-9
    assert h.criticality == "degenerate"
    assert np.all(np.isnan(h.amplitude_estimate_m(0.1)))


def test_a_scan_ends_where_the_static_state_cannot_be_followed():
    """A system that cannot be built beyond p = 0.75 (its films close there): the scan ends at
    the last value it followed, says so, and still locates the Hopf point inside; the values
    beyond are not in the scan (never reported as stable or as without a Hopf point)."""
    from thrustdyn.errors import FilmClosureError

    def system_at(p):
        if p > 0.75:
            raise FilmClosureError("film", p, "closes")
        return Lienard(p - 0.3, -0.5, 0.0, 1.0, 1.0)

    scan = hopf_points(system_at, (0.0, 1.0), parameter="mu", start=0.5, n_steps=10)
    (h,) = scan.points
    assert h.value == pytest.approx(0.3, abs=1e-8)
    (end,) = scan.ends
    # the last step halved four times: the end is located to 0.1/16, and the scan (its
    # monitored values) reaches it: no unscanned gap between the last grid value and the end
    assert 0.75 - 0.1 / 16 <= end.last_value <= 0.75
    assert scan.scanned_range == (0.0, end.last_value)
    assert end.failed_value == pytest.approx(0.8)
    assert "closes" in end.text
    back = type(scan).from_dataset(scan.to_dataset())
    assert back.ends == scan.ends


def test_no_static_state_at_the_start_is_raised():
    from thrustdyn.errors import FilmClosureError

    def system_at(p):
        raise FilmClosureError("film", p, "closes")

    with pytest.raises(FilmClosureError):
        hopf_points(system_at, (0.0, 1.0), start=0.5)


def test_a_failing_scan_step_is_halved(monkeypatch):
    """A static Newton that fails when started from a state solved farther than 0.06 away in
    p (a small basin; the static state x* = p under a static force p on a unit spring): the
    scan halves its 0.1 steps and covers the whole range, finding the Hopf point; without the
    halvings it would end at the start."""
    import thrustdyn.solvers.hopf as hopf

    real = hopf.solve_static

    def system_at(p):
        system = Lienard(p - 0.3, -0.5, 0.0, 1.0, 1.0)
        system.static_force = np.array([float(p)])
        return system

    def small_basin(system, x0=None):
        if x0 is not None and abs(system.static_force[0] - float(np.ravel(x0)[0])) > 0.06:
            raise ConvergenceError("static equilibrium", 1.0, 1e-12, 0, "outside the basin")
        return real(system, x0)

    monkeypatch.setattr(hopf, "solve_static", small_basin)
    scan = hopf_points(system_at, (0.0, 1.0), parameter="mu", start=0.5, n_steps=10)
    assert scan.ends == () and scan.scanned_range == (0.0, 1.0)
    np.testing.assert_allclose(scan.states_m[:, 0], scan.values, atol=1e-9)
    # Re λ ∝ (p − 0.3) + σ·x*² with x* = p, σ = −0.5: zero at p = 1 − √0.4
    (h,) = scan.points
    assert h.value == pytest.approx(1 - np.sqrt(0.4), abs=1e-8)
