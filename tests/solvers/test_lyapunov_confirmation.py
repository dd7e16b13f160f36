"""A kind read from λ₁ (chaos, a torus) is reported only when it clears its threshold by two
standard errors and a second estimate on the motion's continuation confirms it
(solvers.steady_state, "A kind established beyond round-off"): the rules on given estimates,
and on Ueda's chaotic attractor of the Duffing-type oscillator x'' + 0.05 x' + x³ = 7.5 cos t,
from starts moved by round-off levels: chaotic or not settled, never another kind, λ₁ near
its literature value."""

import numpy as np
import pytest
from support.ueda import UEDA_PERIOD, ueda_on_attractor, ueda_step

from thrustdyn.errors import ConvergenceError
from thrustdyn.solvers.steady_state import (
    LYAPUNOV_CONFIDENCE_Z, LyapunovEstimate, classify_section,
    lyapunov_estimate, lyapunov_halves_converged, section_lyapunov,
)

SPREAD = np.random.default_rng(7).uniform(1.0, 2.0, size=(64, 2))  # not periodic, not a curve


def _est(lam, n=40, interval=1.0, converged=True, se=float("nan")):
    return LyapunovEstimate(lam, 0.95 * lam, 1.05 * lam, 0.1 * abs(lam), converged, n, interval,
                            n, se)


def test_a_chaotic_exponent_within_two_standard_errors_of_its_threshold_is_not_settled():
    """Halves that agree (0.95, 1.05) over 40 intervals, whose resolution is 1/20 = 0.05 per
    interval: with SE = 0.4 (log-stretches scattering by 0.4·√40 ≈ 2.5 e-folds an interval)
    λ₁ − 2·SE = 0.2 clears it, chaotic; with SE = 0.48, λ₁ − 2·SE = 0.04 does not: not
    settled, whatever the confirming estimate says."""
    assert LYAPUNOV_CONFIDENCE_Z == 2.0
    ok = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0, se=0.4), 1.0,
                          lyapunov_check=lambda: _est(1.0, se=0.4))
    assert ok.kind == "chaotic" and ok.lyapunov_standard_error == 0.4
    wide = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0, se=0.48), 1.0,
                            lyapunov_check=lambda: _est(1.0, se=0.1))
    assert wide.kind == "not settled" and "standard errors" in wide.reason
    # a torus needs |λ₁| + 2·SE within the resolution (0.05 per interval here)
    circle = np.c_[np.sin(np.arange(300.0)), 2 + np.cos(np.arange(300.0))]
    assert classify_section(circle, 8, 1e-6, lambda: _est(0.0, se=0.01), 1.0).kind == \
        "quasi-periodic"
    assert classify_section(circle, 8, 1e-6, lambda: _est(0.0, se=0.03), 1.0).kind == \
        "not settled"


def test_a_chaotic_estimate_confirmed_by_the_next_window_is_chaotic():
    state = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0), 1.0,
                             lyapunov_check=lambda: _est(0.8))
    assert state.kind == "chaotic" and state.reason == ""
    assert state.lyapunov_exponent == 1.0 and state.lyapunov_check == 0.8


def test_a_chaotic_estimate_the_next_window_contradicts_is_not_settled():
    # the second draw converges (λ₁ < 0): the kind hinged on which window, not on the motion
    state = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0), 1.0,
                             lyapunov_check=lambda: _est(-0.5))
    assert state.kind == "not settled"
    assert "next window" in state.reason and "not established" in state.reason
    assert state.lyapunov_exponent == 1.0 and state.lyapunov_check == -0.5
    # both chaotic, but λ₁ apart by more than the halves test admits (|1 − 0.3| > 0.5·0.65)
    assert not lyapunov_halves_converged(1.0, 0.3, 0.65, 40.0)
    assert classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0), 1.0,
                            lyapunov_check=lambda: _est(0.3)).kind == "not settled"

    def fails():
        raise ConvergenceError("integrator", 1.0, 1e-8, 3)

    failed = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0), 1.0, lyapunov_check=fails)
    assert failed.kind == "not settled" and "failed" in failed.reason


def test_the_confirmation_runs_only_where_the_first_estimate_gives_a_kind():
    calls = []

    def check():
        calls.append(1)
        return _est(1.0)

    # halves disagree: not settled from the first estimate, nothing to confirm
    first = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0, converged=False), 1.0,
                             lyapunov_check=check)
    assert first.kind == "not settled" and "halves" in first.reason
    # λ₁ < 0 beyond the resolution: still converging
    assert "converge" in classify_section(SPREAD, 4, 1e-6, lambda: _est(-1.0), 1.0,
                                          lyapunov_check=check).reason
    # periodic: no λ₁ at all
    fixed = np.ones((16, 2))
    assert classify_section(fixed, 4, 1e-6, lambda: _est(1.0), 1.0,
                            lyapunov_check=check).kind == "periodic"
    assert calls == []
    # without a check the first estimate's kind stands (the previous behaviour)
    assert classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0), 1.0).kind == "chaotic"


def test_the_second_estimate_continues_where_the_first_pair_ended():
    """Unit steps y ↦ y + 1 from t0 = 0: the first pair (window 2 after a lead-in of 2) ends at
    t = 4, y = y0 + 4; the check's pair starts there, at that time."""
    seen = []

    def step(t, y, d):
        seen.append((t, float(y[0])))
        return y + 1.0

    first, check = section_lyapunov(step, np.array([0.0]), 1.0, 2, 1e-8, 0.0, np.ones(1), 2)
    est = first()
    assert est.end_time == 4.0 and est.end_state.tolist() == [4.0]
    assert first() is est  # run once
    n = len(seen)
    check()
    assert seen[n] == (4.0, 4.0)


def test_the_two_windows_must_agree_within_their_standard_errors():
    # halves test passes (|1.0 − 0.7| ≤ 0.5·0.85), but 0.3 > 2·√(0.1² + 0.1²) = 0.28
    assert lyapunov_halves_converged(1.0, 0.7, 0.85, 40.0)
    state = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0, se=0.1), 1.0,
                             lyapunov_check=lambda: _est(0.7, se=0.1))
    assert state.kind == "not settled" and "next window" in state.reason
    assert classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0, se=0.1), 1.0,
                            lyapunov_check=lambda: _est(0.8, se=0.1)).kind == "chaotic"


def test_ueda_attractor_is_chaotic_or_not_settled_under_round_off_level_moves():
    """Ueda's attractor (a Duffing-type oscillator in its documented chaotic regime, λ₁ ≈ 0.1
    per unit time in the literature; λ₁ + λ₂ = −0.05 exactly, the trace), with the stage's
    extended window from 20 periods up to 40 and the confirmation on the motion's
    continuation, from its start and the start moved by ±1e-12, ±2e-12 and 3e-12 (well below
    any physical meaning, above round-off): no start gives a kind other than chaotic or not
    settled (never periodic or a torus), every λ₁ is near 0.1, and some start is chaotic.

    Not every start is chaotic: over 20-40 periods the estimates scatter (0.06-0.17 over 21
    starts moved by up to ±1e-11 on the host this was written on, 4 of them not settled: their
    halves or the two windows disagree), so which starts are chaotic follows the last bits of
    the trajectory, another host's round-off included; "not settled" is the rule's answer
    there, never another kind. Six starts all not settled would take that 1-in-5 chance six
    times over (about 1e-4)."""
    y, section = ueda_on_attractor(40, 64)
    kinds = []
    for relative in (0.0, 1e-12, -1e-12, 2e-12, -2e-12, 3e-12):
        start = np.asarray(y) * (1.0 + relative)
        first, check = section_lyapunov(ueda_step, start, UEDA_PERIOD, 20, 1e-6, 0.0,
                                        np.ones(2), 40)
        state = classify_section(section, 4, 1e-6, first, UEDA_PERIOD, lyapunov_check=check)
        assert state.kind in ("chaotic", "not settled"), (relative, state.kind)
        assert 0.03 < state.lyapunov_exponent < 0.3, (relative, state.lyapunov_exponent)
        if state.kind == "chaotic":
            assert 0.03 < state.lyapunov_check < 0.3
        else:
            assert state.reason  # every "not settled" says why
        kinds.append(state.kind)
    assert "chaotic" in kinds, kinds


def test_the_standard_error_is_that_of_the_window_s_log_stretches():
    """y ↦ exp(0.01·(t+1)²)·y over unit intervals: the window's log-stretches are 0.01·j² for
    j = 41…80 (after the lead-in of 40), λ₁ their mean and SE their sample deviation / √40."""
    def step(t, y, d):
        return y * np.exp(0.01 * (t + 1.0) ** 2)

    e = lyapunov_estimate(step, np.zeros(1), 1.0, 10, scale=np.ones(1), max_intervals=50)
    j = np.arange(40, 80) + 1.0
    assert e.standard_error == pytest.approx(np.std(0.01 * j ** 2, ddof=1) / np.sqrt(40),
                                             rel=1e-9)


def test_the_second_window_starts_where_the_pair_stopped():
    """settle_start: the state and time where the first estimate's reference trajectory ended
    and the whole periods it ran past the first window; without an estimate, the window's end."""
    from thrustdyn.solvers.steady_state import settle_start

    def step(t, y, d):
        return y + 1.0

    first, _ = section_lyapunov(step, np.array([0.0]), 0.5, 2, 1e-8, 3.0, np.ones(1), 4)
    t1, y1, done = settle_start(first, 3.0, np.array([0.0]), 0.5)
    assert (t1, y1.tolist(), done) == (first().end_time, first().end_state.tolist(), 4)

    def fails():
        raise ConvergenceError("integrator", 1.0, 1e-8, 3)

    t1, y1, done = settle_start(fails, 3.0, np.array([7.0]), 0.5)
    assert (t1, y1.tolist(), done) == (3.0, [7.0], 0)
