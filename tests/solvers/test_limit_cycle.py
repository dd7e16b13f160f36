"""Limit cycles by autonomous harmonic balance: van der Pol against its asymptotic series and
time integration, the Hopf normal form's branches (direction, √ amplitude law, fold of cycles,
hysteresis), Floquet multipliers without the trivial one, and the results' round trip."""

import numpy as np
import pytest

from support.self_excited import Lienard, van_der_pol
from thrustdyn.errors import InputError
from thrustdyn.solvers.hopf import hopf_points
from thrustdyn.solvers.limit_cycle import LimitCycleBranch, limit_cycle_branch
from thrustdyn.solvers.time_integration import integrate


def _circle(harmonics, amplitude=2.0):
    C = np.zeros((2 * harmonics + 1, 1))
    C[1, 0] = amplitude
    return C


def _van_der_pol_at(mu, harmonics, **kw):
    """The cycle at μ, continued from the circle of radius 2 at μ = 1 (or solved at μ < 1)."""
    mu0 = min(mu, 1.0)
    br = limit_cycle_branch(van_der_pol, (mu0, max(mu, mu0 + 0.1)), (mu0, 1.0, _circle(harmonics)),
                            harmonics=harmonics, max_points=1 if mu == mu0 else 200, **kw)
    assert br.value[-1] == mu
    return br


def _integrated_cycle(system, x0, period_s, settle=30, measure=4, samples=2000):
    """Period (mean of the upward zero crossings) and zero-to-peak amplitude of x₀ after
    ``settle`` periods, by the project's DOP853 integration."""
    t_end = (settle + measure) * period_s
    t = np.linspace(settle * period_s, t_end, samples * measure)
    r = integrate(system, (0.0, t_end), x0=np.array([x0]), v0=np.zeros(1), t_eval=t,
                  method="DOP853", rtol=1e-8, atol=1e-10)
    x = r.x_m[0]
    i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    crossings = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    return float(np.mean(np.diff(crossings))), 0.5 * float(x.max() - x.min())


@pytest.mark.parametrize("mu", [0.1, 0.2, 0.3])
def test_van_der_pol_small_mu_against_the_asymptotic_series(mu):
    """ω = 1 − μ²/16 + 17μ⁴/3072 + 35μ⁶/884736 + O(μ⁸) and A = 2 + μ²/96 + O(μ⁴)
    (K. R. Andersen & J. F. Geer, SIAM J. Appl. Math. 42, 1982, the Poincaré–Lindstedt
    series); the truncations bound the errors: the μ⁸ coefficient of ω is −1.3·10⁻⁴, the μ⁴
    one of A is −1.9·10⁻³."""
    br = _van_der_pol_at(mu, 15)
    omega = 1 - mu**2 / 16 + 17 * mu**4 / 3072 + 35 * mu**6 / 884736
    assert br.period_s[0] == pytest.approx(2 * np.pi / omega, rel=2e-4 * mu**8)
    assert abs(br.amplitude_m[0, 0] - (2 + mu**2 / 96)) <= 3e-3 * mu**4
    assert br.stable[0]


def test_van_der_pol_mu_1_and_its_floquet_multiplier():
    """μ = 1: T = 6.6632868593 and A = 2.0086198609 (the classical values, e.g. Hairer,
    Nørsett & Wanner, Solving ODEs I), and the nontrivial multiplier of a planar cycle is
    exp ∮ div F dt = exp ∫₀ᵀ μ(1 − x²) dt (Liouville), the trivial one +1."""
    br = _van_der_pol_at(1.0, 25)
    assert br.period_s[0] == pytest.approx(6.6632868593231, rel=1e-10)
    assert br.amplitude_m[0, 0] == pytest.approx(2.0086198609, rel=1e-7)
    tau = np.linspace(0, 2 * np.pi, 4096, endpoint=False)
    k = np.arange(1, 26)
    C = br.coefficients_m[0, :, 0]
    x = C[0] + np.cos(np.outer(tau, k)) @ C[1::2] + np.sin(np.outer(tau, k)) @ C[2::2]
    liouville = np.exp(np.mean(1.0 - x**2) * br.period_s[0])
    assert br.multipliers.shape == (1, 1)
    assert abs(br.multipliers[0, 0]) == pytest.approx(liouville, rel=1e-8)
    assert br.trivial_multiplier_error[0] < 1e-9


def test_van_der_pol_relaxation_period_against_dorodnitsyn():
    """μ = 10 (H = 60): T = (3 − 2 ln 2)μ + 3α μ^(−1/3) − (2/3) ln μ/μ − 1.3246/μ + O(μ^(−4/3)),
    α = 2.338107 the first zero of Ai(−z) (A. A. Dorodnitsyn, Prikl. Mat. Mekh. 11, 1947; J.
    Grasman, Asymptotic Methods for Relaxation Oscillations, 1987, §2). The first omitted term
    is ≈ μ^(−4/3) ≈ 0.05 at μ = 10, 0.25 % of T; the HB truncation adds ≈ 0.1 %: 0.5 %."""
    mu = 10.0
    br = _van_der_pol_at(mu, 60)
    dorodnitsyn = ((3 - 2 * np.log(2)) * mu + 3 * 2.338107 * mu ** (-1 / 3)
                   - 2 / 3 * np.log(mu) / mu - 1.3246 / mu)
    assert br.period_s[-1] == pytest.approx(dorodnitsyn, rel=5e-3)
    assert np.all(np.diff(br.period_s) > 0)  # the period grows with μ all along


def test_van_der_pol_against_time_integration():
    br = _van_der_pol_at(2.0, 25)
    period, amplitude = _integrated_cycle(van_der_pol(2.0), 0.5, 7.63)
    assert br.period_s[-1] == pytest.approx(period, rel=1e-2)
    assert br.amplitude_m[-1, 0] == pytest.approx(amplitude, rel=1e-2)


@pytest.mark.slow
def test_van_der_pol_relaxation_against_time_integration():
    br = _van_der_pol_at(10.0, 80)
    period, amplitude = _integrated_cycle(van_der_pol(10.0), 2.0, 19.08, settle=8, measure=2,
                                          samples=20000)
    assert br.period_s[-1] == pytest.approx(period, rel=1e-2)
    assert br.amplitude_m[-1, 0] == pytest.approx(amplitude, rel=1e-2)


def test_supercritical_branch_direction_and_square_root_law():
    """x'' − (p + σx²)x' + x = 0, σ = −1: the stable cycles exist for p > 0 with
    A = 2√(−p/σ) (1 + O(p))."""
    system_at = lambda p: Lienard(p, -1.0)  # noqa: E731
    (h,) = hopf_points(system_at, (-0.5, 0.5), n_steps=5).points
    assert h.criticality == "supercritical"
    br = limit_cycle_branch(system_at, (-0.5, 0.5), h, harmonics=9)
    assert br.success and br.value[-1] == 0.5
    assert np.all(br.value > h.value) and np.all(br.stable)
    small = (br.value > 1e-5) & (br.value < 2e-3)
    assert small.sum() >= 2
    ratio = br.amplitude_m[small, 0] / (2 * np.sqrt(br.value[small]))
    np.testing.assert_allclose(ratio, 1.0, atol=2 * br.value[small].max())
    np.testing.assert_allclose(br.frequency_Hz[small], h.frequency_Hz, rtol=1e-3)
    assert br.folds == () and br.hysteresis_intervals == ()


def test_subcritical_branch_fold_and_hysteresis():
    """σ = 0.2, κ = 0.1: unstable cycles for p < 0 from the Hopf point, A = 2√(−p/σ) near it,
    a fold of cycles at p = −σ²/(8κ) = −0.05 with A² = σ/κ (averaging, O(σ) accurate), then
    stable large cycles: hysteresis on (−0.05, 0). The trivial multiplier is excluded."""
    system_at = lambda p: Lienard(p, 0.2, 0.1)  # noqa: E731
    (h,) = hopf_points(system_at, (-0.5, 0.5), n_steps=5).points
    assert h.criticality == "subcritical"
    br = limit_cycle_branch(system_at, (-0.5, 0.5), h, harmonics=9)
    assert br.success
    (fold,) = br.folds
    assert fold.value == pytest.approx(-0.05, rel=2e-3)
    assert fold.amplitude_m[0] == pytest.approx(np.sqrt(2.0), rel=2e-3)
    before, after = np.arange(br.n_points) < fold.index, np.arange(br.n_points) > fold.index
    assert np.all(br.value[before] < 0) and not np.any(br.stable[before])
    assert np.all(br.stable[after])
    near = before & (br.value > -2e-3)
    np.testing.assert_allclose(br.amplitude_m[near, 0], 2 * np.sqrt(-br.value[near] / 0.2),
                               rtol=0.05)
    (lo, hi), = br.hysteresis_intervals
    assert lo == fold.value and hi == h.value
    assert br.multipliers.shape == (br.n_points, 1)
    assert np.all(br.trivial_multiplier_error < 1e-6)


def test_subcritical_hysteresis_against_time_integration():
    """Inside the hysteresis interval (p = −0.02) a start outside the unstable cycle grows to
    the stable large one, of the HB amplitude and period within 1 %."""
    system_at = lambda p: Lienard(p, 0.2, 0.1)  # noqa: E731
    (h,) = hopf_points(system_at, (-0.5, 0.5), n_steps=5).points
    br = limit_cycle_branch(system_at, (-0.5, 0.5), h, harmonics=9)
    stable = np.flatnonzero(br.stable)
    j = stable[np.argmin(np.abs(br.value[stable] + 0.02))]
    big = limit_cycle_branch(system_at, (-0.5, 0.5), (-0.02, br.omega_rad_s[j],
                                                      br.coefficients_m[j]),
                             harmonics=9, max_points=1)
    assert big.stable[0]
    period, amplitude = _integrated_cycle(system_at(-0.02), 2.0, big.period_s[0], settle=100)
    assert big.period_s[0] == pytest.approx(period, rel=1e-2)
    assert big.amplitude_m[0, 0] == pytest.approx(amplitude, rel=1e-2)
    _, decayed = _integrated_cycle(system_at(-0.02), 0.3, big.period_s[0], settle=100)
    assert decayed < 0.05  # inside the unstable cycle the static state attracts


def test_branch_round_trips_through_a_dataset():
    system_at = lambda p: Lienard(p, 0.2, 0.1)  # noqa: E731
    (h,) = hopf_points(system_at, (-0.5, 0.5), n_steps=5).points
    br = limit_cycle_branch(system_at, (-0.5, 0.5), h, harmonics=5, parameter="load_N")
    back = LimitCycleBranch.from_dataset(br.to_dataset())
    assert back.parameter == "load_N" and back.hopf.value == h.value
    assert back.hopf.criticality == "subcritical"
    np.testing.assert_array_equal(back.coefficients_m, br.coefficients_m)
    np.testing.assert_array_equal(back.multipliers, br.multipliers)
    assert back.folds[0].value == br.folds[0].value and back.folds[0].index == br.folds[0].index
    assert back.as_records(0) == br.as_records(0)
    assert br.harmonic_amplitudes_m(0).shape == (br.n_points, 5)


def test_bad_starts_are_input_errors():
    C = _circle(5)
    with pytest.raises(InputError, match="mu range.*start value mu = 3"):
        limit_cycle_branch(van_der_pol, (0.5, 2.0), (3.0, 1.0, C), harmonics=5, parameter="mu")
    with pytest.raises(InputError, match="start coefficients"):
        limit_cycle_branch(van_der_pol, (0.5, 2.0), (1.0, 1.0, _circle(4)), harmonics=5)
    with pytest.raises(InputError, match="start"):
        limit_cycle_branch(van_der_pol, (0.5, 2.0), 1.0, harmonics=5)


class _LienardBetweenWalls(Lienard):
    """The supercritical Liénard oscillator with gaps 1.5 ∓ x that must stay open."""

    def gaps(self, x):
        return np.vstack([1.5 - x[0], 1.5 + x[0]])


def test_a_branch_never_returns_a_cycle_that_closes_a_gap():
    """A = 2√p reaches the walls at p = 0.5625: the branch stops before, every orbit open."""
    system_at = lambda p: _LienardBetweenWalls(p, -1.0)  # noqa: E731
    (h,) = hopf_points(system_at, (-0.5, 1.0), n_steps=6, length_scale_m=1.0).points
    br = limit_cycle_branch(system_at, (-0.5, 1.0), h, harmonics=7, amplitude_scale_m=1.0)
    assert not br.success and br.message
    assert np.all(br.amplitude_m[:, 0] < 1.5)
    assert br.value.max() > 0.4 and br.amplitude_m[:, 0].max() > 1.3


def test_a_parameter_in_small_units_gives_the_same_branch():
    """p in micro-units (a clearance in metres, say): the steps follow the range, not 1."""
    system_at = lambda p: Lienard(p * 1e6, 0.2, 0.1)  # noqa: E731
    (h,) = hopf_points(system_at, (-5e-7, 5e-7), n_steps=5).points
    assert abs(h.value) <= 1e-15
    assert h.crossing_rate == pytest.approx(0.5e6, rel=1e-6)
    br = limit_cycle_branch(system_at, (-5e-7, 5e-7), h, harmonics=9)
    (fold,) = br.folds
    assert fold.value == pytest.approx(-0.05e-6, rel=2e-3)
