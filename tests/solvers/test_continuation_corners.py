"""Continuation through the kinks of a piecewise residual (ArclengthOptions.corner_ds).

A hard unilateral contact sampled by the AFT makes the HB residual piecewise smooth: the branch
has a corner wherever a sample crosses the band edge, and one that turns the branch back in ω
stalled the continuation ("continuation step below ds_min") without a fold.
"""

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.solvers.arclength import Arclength, ArclengthOptions
from thrustdyn.solvers.continuation import frequency_response
from thrustdyn.solvers.event_integration import integrate_with_events
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.steady_state import classify_poincare_set

from support.piecewise_linear import TwoMassUnilateral


def tent(y):
    """w = 1 − 3|x|: a corner at (0, 1) that turns the curve back in w by 143°."""
    x, w = y
    return np.array([w - 1.0 + 3.0 * abs(x)]), np.array([[3.0 * np.sign(x), 1.0]])


@pytest.mark.parametrize("corner_ds, reaches_far_side", [(None, False), (1e-3, True)])
def test_a_corner_that_turns_back_is_crossed_only_with_corner_crossing(corner_ds, reaches_far_side):
    engine = Arclength(tent, np.ones(2), ArclengthOptions(ds=0.05, ds_max=0.05,
                                                           corner_ds=corner_ds))
    br = engine.run(np.array([-1 / 3, 0.0]), np.array([1.0, 3.0]), bounds={1: (-0.01, 1.5)})
    x_end = br.y[-1][0]
    if reaches_far_side:
        assert br.success and x_end == pytest.approx(1 / 3 + 0.01 / 3, abs=1e-9)
        assert len(br.corners) == 1
        k = br.corners[0]
        assert br.y[k - 1][0] < 0 < br.y[k][0]  # the corner lies between the two points
        for y in br.y:  # every point on the tent
            assert tent(y)[0][0] == pytest.approx(0.0, abs=1e-9)
    else:
        assert not br.success and "ds_min" in br.message and abs(x_end) < 1e-3


def test_locate_gives_up_quickly_on_a_jump_of_the_monitor_and_finds_a_zero_through_a_corner():
    """At the tent's corner the tangent's w-component jumps from +3/√10 to −3/√10: no zero to
    refine, recognised in a few evaluations (the Illinois iteration alone ran to its 40)."""
    engine = Arclength(tent, np.ones(2), ArclengthOptions(ds=0.05, ds_max=0.05, corner_ds=1e-3))
    br = engine.run(np.array([-1 / 3, 0.0]), np.array([1.0, 3.0]), bounds={1: (-0.01, 1.5)})
    k = br.corners[0]
    calls = []

    def w_slope(y, t):
        calls.append(y)
        return t[-1]

    assert engine.locate(br.y[k - 1], br.t[k - 1], br.y[k], br.t[k], w_slope) is None
    assert len(calls) < 20


@pytest.fixture(scope="module")
def hard_contact():
    s = TwoMassUnilateral(P=0.05)  # the hard kink: no regularisation
    return s, frequency_response(s, (0.6, 1.2), harmonics=10, ds_max=0.1, max_points=4000)


def test_hard_contact_branch_reaches_the_range_end_with_its_folds(hard_contact):
    s, r = hard_contact
    assert r.success and "ds_min" not in r.message
    assert r.omega_rad_s[-1] == pytest.approx(1.2)
    kinds = {f.kind for f in r.folds}
    assert kinds == {"jump-up", "jump-down"}
    # the resonance bends to the contact's hardening side: folds above the free mode 0.765 rad/s
    assert all(0.88 < f.omega_rad_s < 0.94 for f in r.folds)
    # folds alternate along the branch
    seq = [f.kind for f in sorted(r.folds, key=lambda f: f.index)]
    assert all(a != b for a, b in zip(seq, seq[1:]))


@pytest.mark.slow
def test_lower_branch_fold_is_where_time_integration_jumps(hard_contact):
    s, r = hard_contact
    fold = min((f for f in r.folds if f.kind == "jump-up"), key=lambda f: f.amplitude_m[0])
    j = fold.index
    lower = [k for k in range(j + 1, min(j + 40, r.n_points))
             if r.stable[k] and r.amplitude_m[k, 0] < fold.amplitude_m[0]
             and r.omega_rad_s[k] < fold.omega_rad_s + 0.01]
    assert lower, "the branch below the fold is the stable lower branch"
    k = lower[0]
    b = FourierBasis(r.harmonics, r.n_samples)
    E0 = b.matrix(np.array([0.0]))
    C = r.coefficients_m[k]
    x0, v0 = (E0 @ C)[0], r.omega_rad_s[k] * (E0 @ (b.D @ C))[0]
    amplitude = {}
    for dW in (0.002, -0.002):
        W = fold.omega_rad_s + dW
        T = 2 * np.pi / W
        t = np.arange(150 * 16 - 16 * 16, 150 * 16) * T / 16
        ti = integrate_with_events(s, (0.0, 150 * T), x0, v0, s.band_edges, W, t_eval_s=t,
                                   rtol=1e-8, atol=1e-11)
        state = classify_poincare_set(np.c_[ti.x_m.T, ti.v_m_s.T][::16], 4, tol=1e-4)
        assert state.kind == "periodic"
        amplitude[dW] = np.ptp(ti.x_m[0]) / 2
    # above the fold the lower orbit persists (HB's amplitude there), below it the motion jumps
    W_low, a_low = r.omega_rad_s[lower], r.amplitude_m[lower, 0]
    assert np.all(np.diff(W_low) > 0)
    assert amplitude[0.002] == pytest.approx(np.interp(fold.omega_rad_s + 0.002, W_low, a_low),
                                             rel=0.03)
    assert amplitude[-0.002] > 1.8 * amplitude[0.002]


def test_corner_step_must_be_positive():
    with pytest.raises(InputError, match="corner_ds"):
        frequency_response(TwoMassUnilateral(), (0.6, 1.2), corner_ds=0.0)


def shallow_tent(y):
    """w = 0.14·|x|: a corner at the origin that turns the curve by 15.9° (above the 12° limit,
    below twice it)."""
    x, w = y
    return np.array([w - 0.14 * abs(x)]), np.array([[-0.14 * np.sign(x), 1.0]])


def circle(y):
    x, w = y
    return np.array([x * x + w * w - 1.0]), np.array([[2 * x, 2 * w]])


def test_a_shallow_corner_is_accepted_once_its_turn_does_not_shrink_with_the_step():
    """Every step across the corner turns by its 15.9° whatever its length: without the
    corner rule the step was halved down to 4·ds_min (~17 rejections), with it the second
    rejection of the same turn accepts the point (arclength.CORNER_TURN_RATIO)."""
    runs = {}
    for corner_ds in (None, 1e-4):
        engine = Arclength(shallow_tent, np.ones(2),
                           ArclengthOptions(ds=0.05, ds_max=0.05, corner_ds=corner_ds))
        runs[corner_ds] = engine.run(np.array([-0.5, 0.07]), np.array([1.0, -0.14]),
                                     bounds={0: (-0.6, 0.5)})
    for br in runs.values():
        assert br.success and br.y[-1][0] == pytest.approx(0.5)
        for y in br.y:
            assert shallow_tent(y)[0][0] == pytest.approx(0.0, abs=1e-9)
    assert runs[None].rejected_turns > 10
    assert runs[1e-4].rejected_turns <= 2


def test_the_corner_rule_leaves_a_smooth_curve_unchanged():
    """On a circle the turn halves with the step: the same points with and without it."""
    ys = []
    for corner_ds in (None, 1e-4):
        engine = Arclength(circle, np.ones(2), ArclengthOptions(ds=0.5, ds_max=0.5,
                                                                corner_ds=corner_ds))
        br = engine.run(np.array([1.0, 0.0]), np.array([0.0, 1.0]), bounds={1: (-0.5, 0.9)})
        assert br.success and br.rejected_turns > 0
        ys.append(np.array(br.y))
    np.testing.assert_array_equal(ys[0], ys[1])
