"""Self-excited test systems (issue 22): Liénard oscillators with a Hopf point, in the
MechanicalSystem form M·x'' + f(x, x') = f_static."""

import numpy as np


class Lienard:
    """m·x'' − (p + σx² − κx⁴)·x' + k·x = 0.

    The static state x = 0 has Re λ = p/(2m): a Hopf point at p = 0 of frequency √(k/m).
    First-order averaging (x ≈ A cos ωt) gives the cycles p + σA²/4 − κA⁴/8 = 0, so
    ℓ₁ = σ/(2mω₀) for the position-normalised eigenvector (solvers/hopf.py), a fold of cycles
    at p = −σ²/(8κ), A² = σ/κ when σ, κ > 0; van der Pol is p = μ, σ = −μ, κ = 0.
    """

    def __init__(self, p, sigma=1.0, kappa=0.0, m=1.0, k=1.0):
        self.p, self.sigma, self.kappa, self.k = float(p), float(sigma), float(kappa), float(k)
        self.n_dof = 1
        self.mass_matrix = np.array([[float(m)]])
        self.static_force = np.zeros(1)
        self.excitation = np.zeros(1)

    def internal_force(self, x, v):
        g = self.p + self.sigma * x**2 - self.kappa * x**4
        f = self.k * x - g * v
        dfdx = self.k - (2 * self.sigma * x - 4 * self.kappa * x**3) * v
        return f, dfdx[None], -g[None]

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


def van_der_pol(mu):
    """x'' − μ(1 − x²)x' + x = 0."""
    return Lienard(mu, -mu, 0.0)


class TwoMassSelfExcited:
    """Two masses, a destabilising damper on the first, quadratic and cubic springs, a static
    load (so the static state moves with p and the quadratic terms enter ℓ₁); ε > 0 makes the
Hopf point subcritical, ζ > 0 restabilises the large cycles (a fold of cycles):

        m₁x₁'' + (c₀ − p − εx₁² + ζx₁⁴)x₁' + k₁x₁ + k_c(x₁ − x₂) + βx₁² + γx₁³ = F
        m₂x₂'' + c₂x₂' + k₂x₂ + k_c(x₂ − x₁) + δ(x₂ − x₁)³ = 0
    """

    def __init__(self, p, m1=1.0, m2=2.0, c0=0.05, c2=0.3, k1=1.0, k2=3.0, kc=0.5,
                 beta=0.4, gamma=0.3, eps=0.2, delta=0.5, load=0.2, zeta=0.0):
        self.p = float(p)
        self.c0, self.c2, self.k1, self.k2, self.kc = c0, c2, k1, k2, kc
        self.beta, self.gamma, self.eps, self.delta, self.zeta = beta, gamma, eps, delta, zeta
        self.n_dof = 2
        self.mass_matrix = np.diag([m1, m2]).astype(float)
        self.static_force = np.array([load, 0.0])
        self.excitation = np.zeros(2)

    def internal_force(self, x, v):
        x1, x2 = x
        v1, v2 = v
        d = x2 - x1
        c1 = self.c0 - self.p - self.eps * x1**2 + self.zeta * x1**4
        f1 = c1 * v1 + self.k1 * x1 - self.kc * d + self.beta * x1**2 + self.gamma * x1**3
        f2 = self.c2 * v2 + self.k2 * x2 + self.kc * d + self.delta * d**3
        N = x.shape[1]
        kx = np.zeros((2, 2, N))
        kx[0, 0] = ((-2 * self.eps * x1 + 4 * self.zeta * x1**3) * v1 + self.k1 + self.kc
                    + 2 * self.beta * x1 + 3 * self.gamma * x1**2)
        kx[0, 1] = -self.kc
        kx[1, 0] = -self.kc - 3 * self.delta * d**2
        kx[1, 1] = self.k2 + self.kc + 3 * self.delta * d**2
        cv = np.zeros((2, 2, N))
        cv[0, 0] = c1
        cv[1, 1] = self.c2
        return np.array([f1, f2]), kx, cv

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


class RealPairTurningComplex:
    """Two decoupled DOFs: x₀'' + 0.2x₀' + x₀ = 0 (Re λ = −0.1) and x₁'' − (3 − p)x₁' + x₁ = 0,
    overdamped and unstable (two positive real roots) for p < 1, an unstable complex pair for
    p > 1: max Re λ over the complex pairs jumps from −0.1 to +1 at p = 1 without crossing 0."""

    def __init__(self, p):
        self.p = float(p)
        self.n_dof = 2
        self.mass_matrix = np.eye(2)
        self.static_force = np.zeros(2)
        self.excitation = np.zeros(2)

    def internal_force(self, x, v):
        N = x.shape[1]
        c = np.array([0.2, -(3.0 - self.p)])
        f = x + c[:, None] * v
        kx = np.zeros((2, 2, N))
        kx[0, 0] = kx[1, 1] = 1.0
        cv = np.zeros((2, 2, N))
        cv[0, 0], cv[1, 1] = c
        return f, kx, cv

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))
