"""Small reference systems shared by the harmonic-balance tests (not collected by pytest)."""

import numpy as np


class Duffing:
    """x'' + c·x' + k·x + γ·x³ = P·sin(Ωt) (mass m): a MechanicalSystem without films."""

    n_dof = 1

    def __init__(self, c=0.05, k=1.0, gamma=0.1, P=0.18, m=1.0):
        self.c, self.k, self.gamma = c, k, gamma
        self.mass_matrix = np.array([[m]])
        self.static_force = np.zeros(1)
        self.excitation = np.array([P])

    def internal_force(self, x, v):
        # x·x written as a product: numpy's power on a whole sample array costs ~6x the
        # multiplications (a Duffing per-point benchmark's stability samples)
        xx = x * x
        f = self.k * x + self.gamma * (xx * x) + self.c * v
        return f, (self.k + 3 * self.gamma * xx)[None], np.full((1, 1, x.shape[1]), self.c)

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


class LinearWithStop(Duffing):
    """A linear oscillator whose |x| must stay below `stop` (a seal): gaps = stop ∓ x."""

    def __init__(self, stop=1.0, **kw):
        super().__init__(gamma=0.0, **kw)
        self.stop = stop

    def gaps(self, x):
        return np.concatenate([self.stop - x, self.stop + x], axis=0)


class QuadraticOscillators:
    """Uncoupled x_i'' + c_i·x_i' + k_i·x_i + α_i·x_i² = 0 (unit masses), n = len(k) DOFs.

    Along a prescribed orbit x_i = A_i cos(ωt) the variational equation of DOF i is the damped
    Mathieu equation y'' + c_i y' + (k_i + 2α_i A_i cos ωt) y = 0: with k_i near (ω/2)² it lies
    in the first instability tongue, two real negative multipliers per DOF.
    """

    def __init__(self, k, alpha, c):
        self.k, self.alpha, self.c = (np.asarray(a, float) for a in (k, alpha, c))
        self.n_dof = n = self.k.size
        self.mass_matrix = np.eye(n)
        self.static_force = np.zeros(n)
        self.excitation = np.zeros(n)

    def internal_force(self, x, v):
        k, a, c = self.k[:, None], self.alpha[:, None], self.c[:, None]
        f = k * x + a * x**2 + c * v
        eye = np.eye(self.n_dof)[:, :, None]
        kx = eye * (k + 2 * a * x)[:, None, :]
        cv = eye * np.broadcast_to(c, x.shape)[:, None, :]
        return f, kx, cv

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


class TwoMassDuffing:
    """NLvib's two-mass cubic chain: masses 1, 0.05; springs 1, 0.0453; dampers 0.002, 0.013;
    cubic springs 1, 0.0042 (ground–m1 and m1–m2); force on mass 1. A 2-DOF MechanicalSystem."""

    n_dof = 2

    def __init__(self, force=0.11):
        self.mass_matrix = np.diag([1.0, 0.05])
        self.static_force = np.zeros(2)
        self.excitation = np.array([force, 0.0])
        self.k = (1.0, 0.0453)
        self.c = (0.002, 0.013)
        self.g = (1.0, 0.0042)

    def internal_force(self, x, v):
        d1, d2 = x[0], x[1] - x[0]
        w1, w2 = v[0], v[1] - v[0]
        s1 = self.k[0] * d1 + self.g[0] * d1**3 + self.c[0] * w1
        s2 = self.k[1] * d2 + self.g[1] * d2**3 + self.c[1] * w2
        f = np.stack([s1 - s2, s2])
        k1 = self.k[0] + 3 * self.g[0] * d1**2
        k2 = self.k[1] + 3 * self.g[1] * d2**2
        kx = np.array([[k1 + k2, -k2], [-k2, k2]])
        c1, c2 = self.c
        cv = np.broadcast_to(np.array([[c1 + c2, -c2], [-c2, c2]])[:, :, None], (2, 2, x.shape[1]))
        return f, kx, np.array(cv)

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


def branch_solutions_at(r, w, system, tol=1e-10):
    """HB solutions at exactly ω = w on every branch of the response r crossing it, in branch
    order: (amplitude of DOF 0, stable, coefficients), each re-converged from the chord."""
    from thrustdyn.solvers.harmonic_balance import solve_hb

    out = []
    for i in range(r.n_points - 1):
        w0, w1 = r.omega_rad_s[i], r.omega_rad_s[i + 1]
        if (w0 - w) * (w1 - w) <= 0 and w0 != w1:
            s = (w - w0) / (w1 - w0)
            C = (1 - s) * r.coefficients_m[i] + s * r.coefficients_m[i + 1]
            sol = solve_hb(system, w, harmonics=r.harmonics, n_samples=r.n_samples,
                           q0=C.ravel(), tol=tol)
            out.append((sol.amplitude_m[0], bool(r.stable[i] and r.stable[i + 1]),
                        sol.coefficients_m))
    return out
