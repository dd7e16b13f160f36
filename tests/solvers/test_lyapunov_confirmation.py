"""A kind read from λ₁ (chaos, a torus) is reported only when a second estimate from a start
perturbed far above round-off confirms it (solvers.steady_state, "A kind established beyond
round-off"): the confirmation's rules on given estimates, and on Ueda's chaotic attractor of the
Duffing-type oscillator x'' + 0.05 x' + x³ = 7.5 cos t a start moved by 1e-12 (well below any
physical meaning, above round-off) keeps the kind, chaotic, and λ₁ near its literature value."""

import numpy as np
import pytest
from support.ueda import UEDA_PERIOD, ueda_on_attractor, ueda_step

from thrustdyn.errors import ConvergenceError
from thrustdyn.solvers.steady_state import (
    LYAPUNOV_START_PERTURBATION, LyapunovEstimate, classify_section, lyapunov_halves_converged,
    section_lyapunov,
)

SPREAD = np.random.default_rng(7).uniform(1.0, 2.0, size=(64, 2))  # not periodic, not a curve


def _est(lam, n=40, interval=1.0, converged=True):
    return LyapunovEstimate(lam, 0.95 * lam, 1.05 * lam, 0.1 * abs(lam), converged, n, interval,
                            n)


def test_a_chaotic_estimate_confirmed_by_the_perturbed_start_is_chaotic():
    state = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0), 1.0,
                             lyapunov_check=lambda: _est(0.8))
    assert state.kind == "chaotic" and state.reason == ""
    assert state.lyapunov_exponent == 1.0 and state.lyapunov_check == 0.8


def test_a_chaotic_estimate_the_perturbed_start_contradicts_is_not_settled():
    # the second draw converges (λ₁ < 0): the kind hinged on which start, not on the motion
    state = classify_section(SPREAD, 4, 1e-6, lambda: _est(1.0), 1.0,
                             lyapunov_check=lambda: _est(-0.5))
    assert state.kind == "not settled"
    assert "perturbed" in state.reason and "not established" in state.reason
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


def test_section_lyapunov_perturbs_the_last_coordinate_only():
    seen = []

    def step(t, y, d):
        seen.append(np.array(y))
        return y

    y0, scale = np.array([2.0, 3.0]), np.array([4.0, 5.0])
    first, check = section_lyapunov(step, y0, 1.0, 2, 1e-8, 0.0, scale)
    first()
    assert np.array_equal(seen[0], y0)
    seen.clear()
    check()
    assert seen[0][0] == y0[0]
    assert seen[0][1] - y0[1] == pytest.approx(LYAPUNOV_START_PERTURBATION * 5.0, rel=1e-9)


@pytest.mark.parametrize("relative", [0.0, 1e-12])
def test_ueda_attractor_stays_chaotic_under_a_start_moved_by_round_off_levels(relative):
    """Ueda's attractor (a Duffing-type oscillator in its documented chaotic regime, λ₁ ≈ 0.1
    per unit time in the literature; λ₁ + λ₂ = −0.05 exactly, the trace): the stage's
    extended window from 20 periods up to 40, confirmed from the perturbed start, is chaotic
    for the start and for the start moved by 1e-12, λ₁ of both estimates near 0.1."""
    y, section = ueda_on_attractor(40, 64)
    start = np.asarray(y) * (1.0 + relative)
    first, check = section_lyapunov(ueda_step, start, UEDA_PERIOD, 20, 1e-6, 0.0,
                                    np.ones(2), 40)
    state = classify_section(section, 4, 1e-6, first, UEDA_PERIOD, lyapunov_check=check)
    assert state.kind == "chaotic", state.reason
    assert 0.05 < state.lyapunov_exponent < 0.2
    assert 0.05 < state.lyapunov_check < 0.2
