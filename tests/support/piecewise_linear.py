"""Piecewise-linear reference systems and their exact periodic orbits (not collected by pytest).

UnilateralSpring1DOF: m x'' + c x' + k x + k_c·(x − g)₊ = P sin Ωt, a contact spring k_c that only
pushes once x passes the gap g. On each piece the motion is linear with a sine forcing; with the
augmented state Y = [x, v, sin Ωt, cos Ωt, 1] it is Y' = B_piece·Y, whose flow expm(B·t) is
exact. The orbit is glued at the crossings of x = g (root solves), and a period-k orbit is a
fixed point of the composed flow over k·2π/Ω (another root solve): the exact piecewise solution.
"""

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq, fsolve

from thrustdyn.solvers.regularisation import regularised_ramp
from thrustdyn.solvers.system import ForceKink


class UnilateralSpring1DOF:
    """m x'' + c x' + k x + k_c (x − g)₊ = P sin Ωt (a MechanicalSystem; no films)."""

    n_dof = 1

    def __init__(self, m=1.0, c=0.1, k=1.0, k_contact=4.0, gap=0.5, P=0.2):
        self.m, self.c, self.k, self.kc, self.g, self.P = m, c, k, k_contact, gap, P
        self.mass_matrix = np.array([[m]])
        self.static_force = np.zeros(1)
        self.excitation = np.array([P])

    @property
    def force_kinks(self):
        """The contact's start x = g: f continuous, its stiffness k → k + k_c (solvers.system)."""
        return (ForceKink(0, self.g),)

    def internal_force(self, x, v):
        pen = x - self.g
        on = pen > 0
        f = self.k * x + self.kc * np.where(on, pen, 0.0) + self.c * v
        kx = (self.k + self.kc * on)[None]
        return f, kx, np.full((1, 1, x.shape[1]), self.c)

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))

    def band_edges(self, x):
        """Switching function x − g (one per contact), shape (1, N)."""
        return np.atleast_2d(x - self.g)

    # ---- exact piecewise flow --------------------------------------------------------------
    def _B(self, contact, Omega):
        k = self.k + (self.kc if contact else 0.0)
        B = np.zeros((5, 5))
        B[0, 1] = 1.0
        B[1, 0] = -k / self.m
        B[1, 1] = -self.c / self.m
        B[1, 2] = self.P / self.m
        B[1, 4] = (self.kc * self.g / self.m) if contact else 0.0
        B[2, 3] = Omega
        B[3, 2] = -Omega
        return B

    def flow(self, x0, v0, t0, duration, Omega, n_scan=64, return_path=False):
        """Exact state after `duration` from (x0, v0) at time t0; optionally the path pieces."""
        Y = np.array([x0, v0, np.sin(Omega * t0), np.cos(Omega * t0), 1.0])
        t, t_end = 0.0, duration
        T_exc = 2 * np.pi / Omega
        dt_scan = T_exc / n_scan
        path = []
        while t < t_end - 1e-15:
            contact = (Y[0] > self.g) or (Y[0] == self.g and Y[1] > 0)
            B = self._B(contact, Omega)
            E = expm(B * dt_scan)
            # march by scan steps until x − g changes sign, then brentq inside the step
            s, Ys = 0.0, Y
            while True:
                h = min(dt_scan, t_end - t - s)
                Yn = Ys @ np.eye(5) if h <= 0 else (E if h == dt_scan else expm(B * h)) @ Ys
                if (Yn[0] - self.g) * (1 if contact else -1) < 0 and h > 0:
                    Ya = Ys
                    tc = brentq(lambda u: (expm(B * u) @ Ya)[0] - self.g, 0.0, h, xtol=1e-15,
                                rtol=1e-15)
                    Yc = expm(B * tc) @ Ya
                    Yc[0] = self.g
                    path.append((t, t + s + tc, contact, Y.copy()))
                    t += s + tc
                    Y = Yc
                    break
                s += h
                Ys = Yn
                if t + s >= t_end - 1e-15:
                    path.append((t, t_end, contact, Y.copy()))
                    t = t_end
                    Y = Ys
                    break
        return (Y[0], Y[1], path) if return_path else (Y[0], Y[1])

    def periodic_orbit(self, Omega, periods, guess):
        """(x0, v0) at t = 0 of the exact orbit of period periods·2π/Ω, from guess."""
        T = periods * 2 * np.pi / Omega

        def res(z):
            x, v = self.flow(z[0], z[1], 0.0, T, Omega)
            return [x - z[0], v - z[1]]

        z, info, ier, msg = fsolve(res, guess, xtol=1e-13, full_output=True)
        assert ier == 1, msg
        return z

    def evaluate(self, z0, Omega, periods, t):
        """Exact x(t) on the orbit starting at z0 (t within one orbit period, increasing)."""
        T = periods * 2 * np.pi / Omega
        _, _, path = self.flow(z0[0], z0[1], 0.0, T, Omega, return_path=True)
        out = np.empty_like(t)
        for i, ti in enumerate(t):
            for (ta, tb, contact, Ya) in path:
                if ta <= ti <= tb:
                    out[i] = (expm(self._B(contact, Omega) * (ti - ta)) @ Ya)[0]
                    break
        return out


class MassBetweenWalls:
    """m x'' + c x' + k (x − g)₊ + k (x + g)₋ = P sin Ωt: a mass in a clearance ±g between two
    linear walls of stiffness k (a MechanicalSystem; no films)."""

    n_dof = 1

    def __init__(self, m=1.0, k=1.0, gap=0.5, c=0.0, P=0.0):
        self.m, self.k, self.g, self.c = m, k, gap, c
        self.mass_matrix = np.array([[m]])
        self.static_force = np.zeros(1)
        self.excitation = np.array([P])

    def internal_force(self, x, v):
        upper, lower = x > self.g, x < -self.g
        f = self.k * (np.where(upper, x - self.g, 0.0) + np.where(lower, x + self.g, 0.0))
        kx = (self.k * (upper | lower))[None].astype(float)
        return f + self.c * v, kx, np.full((1, 1, x.shape[1]), self.c)

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))

    def band_edges(self, x):
        """x − g (upper wall) and −g − x (lower wall), shape (2, N)."""
        return np.concatenate([x - self.g, -self.g - x], axis=0)

    def exact_period(self, amplitude):
        """T = (2π/ω_w)·[1 + (2/π)·g/(A − g)], ω_w = √(k/m) (physics guide §8)."""
        w = np.sqrt(self.k / self.m)
        return 2 * np.pi / w * (1 + 2 / np.pi * self.g / (amplitude - self.g))


class TwoMassUnilateral:
    """Two masses on a chain, a contact spring that only pushes on mass 1 past a gap:

    m1 x1'' + c1 x1' + c2 (x1' − x2') + k1 x1 + k2 (x1 − x2) + k_c (x1 − g)₊ = P sin Ωt,
    m2 x2'' + c2 (x2' − x1') + k2 (x2 − x1) = 0   (a MechanicalSystem; no films).
    """

    n_dof = 2

    def __init__(self, m=(1.0, 0.5), k=(1.0, 1.0), c=(0.02, 0.02), k_contact=10.0, gap=0.1,
                 P=0.1, contact_width=None):
        self.m, self.k, self.c, self.kc, self.g = m, k, c, k_contact, gap
        self.width = contact_width  # None: the hard kink; else the regularised ramp
        self.mass_matrix = np.diag(m).astype(float)
        self.static_force = np.zeros(2)
        self.excitation = np.array([P, 0.0])
        k1, k2 = k
        c1, c2 = c
        self.K = np.array([[k1 + k2, -k2], [-k2, k2]])
        self.C = np.array([[c1 + c2, -c2], [-c2, c2]])

    def internal_force(self, x, v):
        pen = x[0] - self.g
        if self.width is None:
            ramp, slope = np.where(pen > 0, pen, 0.0), (pen > 0).astype(float)
        else:
            ramp, slope = regularised_ramp(pen, self.width)
        f = self.K @ x + self.C @ v
        f[0] += self.kc * ramp
        N = x.shape[1]
        kx = np.repeat(self.K[:, :, None], N, axis=2)
        kx[0, 0] += self.kc * slope
        return f, kx, np.repeat(self.C[:, :, None], N, axis=2)

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))

    def band_edges(self, x):
        """x1 − g, shape (1, N)."""
        return np.atleast_2d(x[0] - self.g)
