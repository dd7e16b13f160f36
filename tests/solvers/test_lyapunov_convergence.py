"""The finite-time λ₁ says whether it converged (its two halves agree), and the classifier calls
a non-periodic set with an unconverged λ₁ "not settled": a chaotic attractor (halves agree,
chaotic), a trajectory leaving a saddle and settling onto a focus (halves of opposite sign, not
settled, where the whole-window λ₁ > 0 alone would say chaos), and a torus (λ₁ = 0, halves
agree, quasi-periodic)."""

import numpy as np
import pytest
from support.ueda import UEDA_PERIOD, flow_step, ueda_on_attractor, ueda_step

from thrustdyn.errors import InputError

from thrustdyn.solvers.steady_state import (
    LYAPUNOV_HALVES_EFOLDS, LYAPUNOV_HALVES_REL, LYAPUNOV_TOL, LyapunovEstimate,
    classify_poincare_set, classify_section, lyapunov_estimate, lyapunov_halves_converged,
)


def test_halves_test_constants_from_the_math():
    # opposite signs never pass on the relative term: |a − b| = |a| + |b| ≥ |λ| > REL·|λ|
    assert LYAPUNOV_HALVES_REL < 1.0
    assert not lyapunov_halves_converged(3.0, -1.0, 1.0, half_duration=1e3)
    assert lyapunov_halves_converged(0.9, 1.1, 1.0, half_duration=1.0)
    # λ ≈ 0: halves within LYAPUNOV_HALVES_EFOLDS e-folds over a half pass
    assert lyapunov_halves_converged(0.4 / 10.0, -0.4 / 10.0, 0.0, half_duration=10.0)
    assert not lyapunov_halves_converged((LYAPUNOV_HALVES_EFOLDS + 0.1) / 10.0, 0.0,
                                         (LYAPUNOV_HALVES_EFOLDS + 0.1) / 20.0, 10.0)
    assert not lyapunov_halves_converged(float("nan"), 0.0, 0.0, 10.0)


def test_ueda_chaotic_attractor_converged_halves_is_chaotic():
    step, T = ueda_step, UEDA_PERIOD
    y, section = ueda_on_attractor(40, 120)
    est = lyapunov_estimate(step, y, T, 120, scale=np.ones(2))
    assert est.converged and est.n_intervals == 120
    assert est.first_half > 0 and est.second_half > 0
    assert est.spread == pytest.approx(abs(est.first_half - est.second_half))
    assert est.exponent == pytest.approx(0.5 * (est.first_half + est.second_half), rel=1e-12)
    state = classify_section(section, 8, 1e-6, lambda: est, T)
    assert state.kind == "chaotic" and state.lyapunov_converged
    assert state.lyapunov_halves == (est.first_half, est.second_half)


def test_trajectory_leaving_a_saddle_onto_a_focus_is_not_settled():
    """x'' + 0.2 x' − x + x³ = 0 from (1e-6, 0): about 15 time units near the saddle at 0
    (separation growing at λ_u = −0.1 + √1.01 ≈ 0.905), then a spiral into the well at x = 1
    (decaying at −0.1). Over 30 unit intervals the whole-window λ₁ is positive (which alone
    would be chaos), its halves of opposite sign: not converged, "not settled"."""
    step = flow_step(lambda t, y: [y[1], -0.2 * y[1] + y[0] - y[0] ** 3])
    y0 = np.array([1e-6, 0.0])
    est = lyapunov_estimate(step, y0, 1.0, 30, scale=np.ones(2))
    assert est.exponent > 0.05
    assert est.first_half > 0.5 and est.second_half < 0.1
    assert not est.converged
    pts, y = [], y0
    for _ in range(30):
        y = step(0.0, y, 1.0)
        pts.append(y)
    pts = np.array(pts) + 2.0
    # the whole-window exponent alone classifies the set as chaotic
    assert classify_poincare_set(pts, 4, est.exponent, tol=1e-6).kind == "chaotic"
    state = classify_section(pts, 4, 1e-6, lambda: est, 1.0)
    assert state.kind == "not settled" and not state.lyapunov_converged
    assert state.lyapunov_exponent == est.exponent
    assert state.lyapunov_halves == (est.first_half, est.second_half)


def test_torus_with_zero_exponent_still_quasi_periodic():
    # a rigid rotation by 2π√2 per interval: separation conserved, λ₁ = 0 in both halves
    c, s = np.cos(2 * np.pi * np.sqrt(2)), np.sin(2 * np.pi * np.sqrt(2))

    def step(t, y, d):
        return np.array([c * y[0] - s * y[1], s * y[0] + c * y[1]])

    est = lyapunov_estimate(step, np.array([1.0, 0.0]), 1.0, 40, scale=np.ones(2))
    assert est.converged
    assert abs(est.first_half) < 1e-6 and abs(est.second_half) < 1e-6
    j = np.arange(300)
    phase = np.sqrt(2) * 2 * np.pi * j
    circle = np.c_[np.sin(phase), 2 + np.cos(phase)]
    state = classify_section(circle, 8, 1e-6, lambda: est, 1.0)
    assert state.kind == "quasi-periodic" and state.lyapunov_converged


def test_slow_transient_mislabelled_by_a_short_window_settles_when_extended():
    """The saddle-to-focus trajectory of x'' + 0.2 x' − x + x³ = 0 from (1e-6, 0): a fixed
    10-interval window from the start lies wholly near the saddle, its halves agree (≈ 0.9, the
    saddle's λ_u = −0.1 + √1.01) and the set is called chaotic. Extended with a lead-in equal to
    its window, the estimate is taken on the focus x = 1 and converges to the decay rate of its
    linearisation x'' + 0.2 x' + 2 x = 0: Re λ = −0.1 (closed form)."""
    step = flow_step(lambda t, y: [y[1], -0.2 * y[1] + y[0] - y[0] ** 3])
    y0 = np.array([1e-6, 0.0])
    short = lyapunov_estimate(step, y0, 1.0, 10, scale=np.ones(2))
    assert short.converged and short.exponent > 0.8 and short.lead_in_intervals == 0
    pts, y = [], y0
    for _ in range(30):
        y = step(0.0, y, 1.0)
        pts.append(y)
    pts = np.array(pts) + 2.0
    assert classify_section(pts, 4, 1e-6, lambda: short, 1.0).kind == "chaotic"
    long = lyapunov_estimate(step, y0, 1.0, 10, scale=np.ones(2), max_intervals=160)
    assert long.converged
    assert long.lead_in_intervals == long.n_intervals >= 20
    assert long.exponent == pytest.approx(-0.1, abs=0.03)
    state = classify_section(pts, 4, 1e-6, lambda: long, 1.0)
    assert state.kind == "not settled" and state.lyapunov_converged
    assert (state.lyapunov_intervals, state.lyapunov_lead_in_intervals) == \
        (long.n_intervals, long.lead_in_intervals)


def test_extended_window_on_ueda_attractor_agrees_with_a_long_fixed_window():
    step, T = ueda_step, UEDA_PERIOD
    y, _ = ueda_on_attractor(40)
    est = lyapunov_estimate(step, y, T, 20, scale=np.ones(2), max_intervals=160)
    assert est.converged and est.first_half > 0 and est.second_half > 0
    assert est.n_intervals in (20, 40, 80, 160) and est.lead_in_intervals == est.n_intervals
    reference = lyapunov_estimate(step, y, T, 160, scale=np.ones(2))  # a second, fixed window
    assert est.exponent == pytest.approx(reference.exponent, rel=0.5)
    assert 0.05 < est.exponent < 0.2  # ≈ 0.1 per unit time in the literature


def test_extended_window_on_a_period_three_orbit_gives_its_multiplier():
    """The logistic map x ↦ 3.83 x (1 − x) on its stable period-3 orbit: λ₁ per iterate is
    ln|f'(x₁) f'(x₂) f'(x₃)| / 3 on the orbit's points (closed form)."""
    r = 3.83
    x = 0.3
    for _ in range(1000):
        x = r * x * (1 - x)
    orbit = [x, r * x * (1 - x)]
    orbit.append(r * orbit[1] * (1 - orbit[1]))
    exact = np.log(abs(np.prod([r - 2 * r * p for p in orbit]))) / 3
    assert exact < 0

    def step(t, y, d):
        return r * y * (1 - y)

    est = lyapunov_estimate(step, np.array([x]), 1.0, 12, separation=1e-9, scale=np.ones(1),
                            max_intervals=96)
    assert est.converged
    assert est.exponent == pytest.approx(exact, rel=1e-3)


def test_torus_converges_in_the_first_round_of_an_extended_window():
    c, s = np.cos(2 * np.pi * np.sqrt(2)), np.sin(2 * np.pi * np.sqrt(2))
    calls = []

    def step(t, y, d):
        calls.append(t)
        return np.array([c * y[0] - s * y[1], s * y[0] + c * y[1]])

    est = lyapunov_estimate(step, np.array([1.0, 0.0]), 1.0, 10, scale=np.ones(2),
                            max_intervals=80)
    assert est.converged and (est.n_intervals, est.lead_in_intervals) == (10, 10)
    assert abs(est.exponent) < 1e-6
    assert len(calls) == 2 * 20  # two trajectories over lead-in and window


def test_extended_window_stops_at_its_cap_unconverged_without_restarting():
    """A separation stretched by exp(c·(t+1)²) over each unit interval (the origin of
    y ↦ exp(c·(t+1)²)·y): the halves of any window [N, 2N) differ by more than half their mean
    (the mean of j² over [1.5N, 2N) is about twice that over [N, 1.5N)), so it never converges;
    the rounds' windows 10, 20, 40 end at the cap of 50, each continuing the last."""
    calls = []

    def step(t, y, d):
        calls.append(t)
        return y * np.exp(0.01 * (t + 1.0) ** 2)

    est = lyapunov_estimate(step, np.zeros(1), 1.0, 10, scale=np.ones(1), max_intervals=50)
    assert not est.converged
    assert (est.n_intervals, est.lead_in_intervals) == (40, 40)
    assert len(calls) == 2 * 80
    assert calls[::2] == [float(j) for j in range(80)]  # one run, never restarted
    j = np.arange(40, 80) + 1.0
    assert est.exponent == pytest.approx(0.01 * np.mean(j ** 2), rel=1e-9)


def test_extended_window_arguments_are_checked():
    step = flow_step(lambda t, y: [y[1], -y[0]])
    with pytest.raises(InputError):
        lyapunov_estimate(step, np.array([1.0, 0.0]), 1.0, 20, max_intervals=10)
    with pytest.raises(InputError):
        lyapunov_estimate(step, np.array([1.0, 0.0]), 1.0, 0)


def test_a_converged_exponent_below_its_window_resolution_is_not_chaos():
    """λ₁·T = 0.02 is above LYAPUNOV_TOL, but halves of 10 unit intervals resolve λ₁ only to
    LYAPUNOV_HALVES_EFOLDS/10 = 0.1: within that of 0 a spread set is not settled. Over halves
    of 200 intervals (resolution 0.005) the same exponent is chaos."""
    rng = np.random.default_rng(3)
    spread = rng.uniform(1.0, 2.0, size=(64, 2))
    assert LYAPUNOV_TOL < 0.02
    for n, kind in ((20, "not settled"), (400, "chaotic")):
        est = LyapunovEstimate(0.02, 0.018, 0.022, 0.004, True, n, 1.0)
        assert lyapunov_halves_converged(0.018, 0.022, 0.02, n // 2)
        state = classify_section(spread, 4, 1e-6, lambda: est, 1.0)
        assert state.kind == kind and state.lyapunov_converged
