"""Closed-form bearing laws with exact derivatives.

Side law of an isoviscous free-tilt pad set (guide §5: W ∝ 1/h² exactly), optionally offset by a
so that the side carries at most W(0) = A/a² (a finite capacity, for the film-closure tests):
    W(h) = A/(h + a)²,  C(h) = B/(h + a)³.
Bearing law (force_law.py convention): F(x) = W(x) − W(cl − x), C(x) = C(x) + C(cl − x).
"""

from __future__ import annotations

import numpy as np


class PowerSide:
    def __init__(self, A, B, a=0.0):
        self.A, self.B, self.a = float(A), float(B), float(a)

    def force(self, h):
        h = np.asarray(h, dtype=float) + self.a
        return self.A / h**2, -2.0 * self.A / h**3

    def damping(self, h):
        h = np.asarray(h, dtype=float) + self.a
        return self.B / h**3, -3.0 * self.B / h**4


class PowerLawBearing:
    """AxialForceLaw from two PowerSide laws (direct, reverse)."""

    def __init__(self, clearance_m=260e-6, A=6.6e-4, B=0.5e-6, a=0.0, reverse_scale=1.0):
        self.clearance_m = float(clearance_m)
        self.direct = PowerSide(A, B, a)
        self.reverse = PowerSide(A * reverse_scale, B * reverse_scale, a)

    def force(self, x):
        x = np.asarray(x, dtype=float)
        wd, dwd = self.direct.force(x)
        wr, dwr = self.reverse.force(self.clearance_m - x)
        return wd - wr, dwd + dwr

    def damping(self, x):
        x = np.asarray(x, dtype=float)
        cd, dcd = self.direct.damping(x)
        cr, dcr = self.reverse.damping(self.clearance_m - x)
        return cd + cr, dcd - dcr


class LinearLaw:
    """A linear 'film': F = −k·(x − x0), C = c (for linear-chain checks), float cl."""

    def __init__(self, k, c=0.0, clearance_m=1.0, x0=0.5):
        self.k, self.c, self.clearance_m, self.x0 = float(k), float(c), float(clearance_m), x0

    def force(self, x):
        x = np.asarray(x, dtype=float)
        return -self.k * (x - self.x0), np.full_like(x, -self.k)

    def damping(self, x):
        x = np.asarray(x, dtype=float)
        return np.full_like(x, self.c), np.zeros_like(x)
