"""Ueda's chaotic attractor, x'' + 0.05 x' + x³ = 7.5 cos t, strobed at the forcing period
t = 2πj: the reference chaotic flow of the steady-state classifier's tests (λ₁ ≈ 0.1 per unit
time in the literature)."""

from functools import lru_cache

import numpy as np
from scipy.integrate import solve_ivp

UEDA_PERIOD = 2 * np.pi
"""Forcing period [time units]."""


def flow_step(rhs):
    """step(t, y, d): y at t + d of y' = rhs(t, y) (DOP853, rtol 1e-10, atol 1e-12)."""
    def step(t, y, d):
        return solve_ivp(rhs, (t, t + d), y, method="DOP853", rtol=1e-10, atol=1e-12).y[:, -1]
    return step


def ueda_rhs(t, y):
    """Right-hand side of Ueda's oscillator as a first-order system (x, x')."""
    return [y[1], -0.05 * y[1] - y[0] ** 3 + 7.5 * np.cos(t)]


ueda_step = flow_step(ueda_rhs)
"""One flow step of Ueda's oscillator."""


@lru_cache(maxsize=None)
def ueda_on_attractor(settle_periods: int = 40, section_periods: int = 0):
    """(y, section): the state after ``settle_periods`` forcing periods from (3, 4) and then
    ``section_periods`` more, and the strobed points of those (section_periods, 2); integrated
    once per process (the arrays are read-only)."""
    y = np.array([3.0, 4.0])
    for _ in range(settle_periods):
        y = ueda_step(0.0, y, UEDA_PERIOD)
    section = []
    for _ in range(section_periods):
        y = ueda_step(0.0, y, UEDA_PERIOD)
        section.append(y)
    section = np.array(section).reshape(section_periods, 2)
    for a in (y, section):
        a.setflags(write=False)
    return y, section
