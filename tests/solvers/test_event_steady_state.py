"""solvers.event_steady_state on a motion whose transient outlasts the first window: the forced
linear oscillator m x'' + c x' + k x = P sin Ωt (the unilateral spring's contact out of reach),
from rest, reaches its closed-form steady state after one more transient and window
(solvers.steady_state, "A motion still settling"), for the start and for the start moved by
1e-12; without that second window it is not settled."""

import numpy as np
import pytest
from support.piecewise_linear import UnilateralSpring1DOF

from thrustdyn.solvers.event_steady_state import event_steady_state

KW = dict(transient_periods=15, section_periods=16, lyapunov_periods=10,
          lyapunov_max_periods=20, periodic_tol=1e-4)


def test_a_slow_transient_is_not_settled_in_the_first_window():
    """Free part decaying at c/(2m) = 0.05 per unit time, 0.39 e-folds per period at Ω = 0.8:
    e^-5.9 of the response after 15 periods, above the 1e-4 tolerance."""
    s = UnilateralSpring1DOF(c=0.1, gap=100.0, P=0.2)
    st = event_steady_state(s, 0.8, [0.0], [0.0], settle=False, **KW)
    assert st.state.kind == "not settled" and "converge" in st.state.reason
    assert st.state.lyapunov_exponent == pytest.approx(-0.05, rel=0.2)


@pytest.mark.parametrize("relative", [0.0, 1e-12])
def test_the_second_window_reaches_the_closed_form_steady_state(relative):
    s = UnilateralSpring1DOF(c=0.1, gap=100.0, P=0.2)
    W = 0.8
    exact = 0.2 / abs(1.0 - W ** 2 + 1j * 0.1 * W)
    st = event_steady_state(s, W, [1e-3 * (1.0 + relative)], [0.0], **KW)
    assert (st.state.kind, st.state.period, st.state.reason) == ("periodic", 1, "")
    assert st.amplitude_m == pytest.approx(exact, rel=2e-3)
