"""Harmonic balance with alternating frequency–time (AFT) for a MechanicalSystem.

Periodic response of M·x'' + f(x, x') = f_s + f_e·sin(ωt) as a real Fourier series of order H
in τ = ωt:

    x(τ) = Q_0 + Σ_k (Q_ck cos kτ + Q_sk sin kτ),   q = [Q_0, Q_c1, Q_s1, …, Q_cH, Q_sH] (each n)

The nonlinear force is sampled at N equispaced instants (x = E·Q, v = ω·E·D·Q) and projected
back with the discrete Fourier projector P = E⁺ (exact for the trigonometric polynomials of order
< N/2). Residual (Galerkin, in Fourier-coefficient units, N):

    R(q, ω) = ω²·(D²⊗M)·q + P·f(E q, ω E D q) − f_s·e_0 − f_e·e_s1

with the exact Jacobians dR/dq and dR/dω through the same transform (Cameron & Griffin 1989;
Krack & Gross, *Harmonic Balance for Nonlinear Vibration Problems*, 2019, ch. 2–3). For these
sizes explicit DFT matrices beat FFT calls. The layout of q is harmonic-major: q[k·n + a] is
coefficient k of DOF a.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError
from thrustdyn.solvers.fourier import (  # noqa: F401  (re-exported: the HB's Fourier helpers)
    FourierBasis, default_n_samples, extremal_states, orbit_min_gap, series_extrema,
)
from thrustdyn.solvers.static import static_equilibrium  # noqa: F401  (re-exported)
from thrustdyn.solvers.system import (
    MechanicalSystem, excitation_cos, excitation_sin, force_scale_N,
)

if TYPE_CHECKING:  # imported in to_dataset: a task that makes no Dataset never loads xarray
    import xarray as xr


FORCE_BLOCK_SAMPLES = 2048
"""Samples per call of the force law in a batch (HarmonicBalance._forces): the batched
stability methods sample it at every Gauss node of every point (the one-mass branch of
bench_hb: 85 points × 180 nodes), and a law's temporaries of that size fall out of the
cache and, from 128 kB, are mapped and unmapped by the allocator at each operation (glibc's
mmap threshold); the one-mass model's law at 15 300 samples costs 2.3 ms in one call, 0.45
ms in blocks of 2048 (CPU, load 5). A performance setting only: the law is vectorised over
samples, so the values do not depend on it."""


@dataclass(frozen=True)
class HarmonicBalance:
    """The HB residual of a system with a given basis; everything reused is precomputed.

    Parameters
    ----------
    system : MechanicalSystem
    basis : FourierBasis
    velocity_dependent : bool
        False evaluates f(x, 0) (the conservative part, for backbones).
    forced : bool
        False drops the harmonic excitation (free oscillations).
    """

    system: MechanicalSystem
    basis: FourierBasis
    velocity_dependent: bool = True
    """False evaluates f(x, 0) (the conservative part, for backbones)."""
    forced: bool = True
    """False drops the harmonic excitation (free oscillations)."""

    def __post_init__(self):
        n, K = self.system.n_dof, self.basis.size
        M = np.asarray(self.system.mass_matrix, dtype=float).reshape(n, n)
        object.__setattr__(self, "_M", M)
        object.__setattr__(self, "_D2M", np.kron(self.basis.D @ self.basis.D, M))
        object.__setattr__(self, "_DM", np.kron(self.basis.D, M))
        object.__setattr__(self, "_IM", np.kron(np.eye(K), M))
        fe = np.zeros(n * K)
        fe[:n] = np.asarray(self.system.static_force, dtype=float).reshape(n)
        if self.basis.harmonics >= 1 and self.forced:
            fe[2 * n:3 * n] = excitation_sin(self.system)
            fe[n:2 * n] = excitation_cos(self.system)
        object.__setattr__(self, "_fext", fe)
        object.__setattr__(self, "_EED", np.vstack([self.basis.E, self.basis.ED]))

    @property
    def n_dof(self) -> int:
        return self.system.n_dof

    @cached_property
    def _PP(self) -> np.ndarray:
        """[P P]: the projector over the stacked samples [x; dx/dτ]."""
        return np.hstack([self.basis.P, self.basis.P])

    @cached_property
    def _L2(self) -> np.ndarray:
        """L[j, (l, k)] = [P P]_lj·[E; ED]_jk, so that [P P]·diag(g)·[E; ED] = g·L (2N, K²)."""
        K = self.basis.size
        return (self._PP.T[:, :, None] * self._EED[:, None, :]).reshape(-1, K * K)

    @cached_property
    def _Dn(self) -> np.ndarray:
        """d/dτ on the harmonic-major coefficients of n DOFs: D ⊗ I_n."""
        return np.kron(self.basis.D, np.eye(self.n_dof))

    def projected(self, G: np.ndarray, basis_rows: np.ndarray, weights: np.ndarray) -> np.ndarray:
        """Σ_j W_lj·G_baj·B_jk in the harmonic-major layout, for one or many points.

        G: sampled coefficient matrices, shape (..., n, n, S); weights W (K, S); basis B (S, K).
        Returns (..., K·n, K·n) with entry [(l, b), (k, a)]. One BLAS product of
        (…·n²·K, S) by (S, K): no einsum path search, no per-pair Python loop.
        """
        n, K = self.n_dof, self.basis.size
        lead = G.shape[:-3]
        S = G.shape[-1]
        T = (weights * G.reshape(-1, 1, S)).reshape(-1, S) @ basis_rows  # (…·n²·K, K)
        T = T.reshape(lead + (n, n, K, K))
        nl = len(lead)
        order = tuple(range(nl)) + (nl + 2, nl, nl + 3, nl + 1)
        return T.transpose(order).reshape(lead + (K * n, K * n))

    @cached_property
    def block_mass_inverse(self) -> np.ndarray:
        """(I ⊗ M)⁻¹ = I ⊗ M⁻¹."""
        return np.kron(np.eye(self.basis.size), np.linalg.inv(self._M))

    @property
    def size(self) -> int:
        return self.system.n_dof * self.basis.size

    @property
    def external(self) -> np.ndarray:
        return self._fext

    def positions(self, q: np.ndarray) -> np.ndarray:
        """x(τ_j) only: shape (n, N)."""
        return self.basis.E.dot(q.reshape(self.basis.size, self.n_dof)).T

    def samples(self, q: np.ndarray, omega: float) -> tuple[np.ndarray, np.ndarray]:
        """x(τ_j), v(τ_j): shape (n, N)."""
        Q = q.reshape(self.basis.size, self.n_dof)
        return (self.basis.E @ Q).T, omega * (self.basis.ED @ Q).T

    def _forces(self, X, V):
        """f(x, v), ∂f/∂x, ∂f/∂v of the system at the samples (n, M): (n, M), (n, n, M) twice;
        v taken as 0 where ``velocity_dependent`` is False. Batches above
        FORCE_BLOCK_SAMPLES are evaluated in blocks of that many samples (the law is
        vectorised over samples, so the values are the same)."""
        if X.shape[-1] > FORCE_BLOCK_SAMPLES:
            return self._blocked_forces(X, V)
        if not self.velocity_dependent:
            V = np.zeros_like(V)
        f, kx, cv = self.system.internal_force(X, V)
        if not self.velocity_dependent:
            cv = np.zeros_like(cv)
        return f, kx, cv

    def _blocked_forces(self, X, V):
        """:meth:`_forces` of a large batch, FORCE_BLOCK_SAMPLES samples at a time."""
        M = X.shape[-1]
        out = None
        for i in range(0, M, FORCE_BLOCK_SAMPLES):
            part = self._forces(X[:, i:i + FORCE_BLOCK_SAMPLES], V[:, i:i + FORCE_BLOCK_SAMPLES])
            if out is None:
                out = tuple(np.empty(a.shape[:-1] + (M,), dtype=np.result_type(a))
                            for a in part)
            for o, a in zip(out, part):
                o[..., i:i + FORCE_BLOCK_SAMPLES] = a
        return out

    def residual(self, q: np.ndarray, omega: float, with_jacobian: bool = True):
        """R, dR/dq, dR/dω, and the samples x (n, N) (Jacobians None if not asked)."""
        b, n = self.basis, self.n_dof
        if n == 1:  # fewer, larger array operations (the common one-mass case)
            N = b.n_samples
            XV = self._EED @ q  # x and dx/dτ at the samples in one product
            X, Vd = XV[None, :N], XV[None, N:]
            if self.velocity_dependent:
                f, kx, cv = self.system.internal_force(X, omega * Vd)
            else:
                f, kx, cv = self._forces(X, omega * Vd)
            D2Mq = self._D2M @ q
            P = b.P
            R = omega**2 * D2Mq + P @ f[0] - self._fext
            if not with_jacobian:
                return R, None, None, X
            c = cv[0, 0]
            # P·diag(∂f/∂x)·E + P·diag(ω·∂f/∂v)·ED as one product with [P P]·diag(g)·[E; ED]
            g = np.empty(2 * N)
            g[:N] = kx[0, 0]
            np.multiply(c, omega, out=g[N:])
            Jq = (g @ self._L2).reshape(b.size, b.size)
            Jq += omega**2 * self._D2M
            Jw = 2.0 * omega * D2Mq + P @ (c * Vd[0])
            return R, Jq, Jw, X
        Q = q.reshape(b.size, n)
        X = (b.E @ Q).T
        Vd = (b.ED @ Q).T
        f, kx, cv = self._forces(X, omega * Vd)
        D2Mq = self._D2M @ q
        R = omega**2 * D2Mq + (b.P @ f.T).ravel() - self._fext
        if not with_jacobian:
            return R, None, None, X
        # Jq[(l,b),(k,a)] = Σ_j P_lj·(∂f_b/∂x_a)_j·E_jk + ω·(∂f_b/∂v_a)_j·(ED)_jk + ω²(D²⊗M),
        # both sums at once: [P P]·diag([kx; ω·cv])·[E; ED]
        K = b.size
        G = np.concatenate([kx, omega * cv], axis=2).reshape(n * n, 2 * b.n_samples)
        Jq = (G @ self._L2).reshape(n, n, K, K).transpose(2, 0, 3, 1).reshape(K * n, K * n)
        Jw = 2.0 * omega * D2Mq + (b.P @ (cv * Vd[None]).sum(axis=1).T).ravel()
        Jq += omega**2 * self._D2M
        return R, Jq, Jw, X

    def linear_matrices(self, q: np.ndarray, omega: float):
        """Hill's quadratic pencil λ²·M2 + λ·M1 + M0 of the linearised HB at (q, ω).

        M0 = dR/dq, M1 = 2ω·(D⊗M) + P·C(t)·E, M2 = I⊗M (Krack & Gross 2019, §4.3).
        """
        b, n = self.basis, self.n_dof
        Q = q.reshape(b.size, n)
        X = (b.E @ Q).T
        f, kx, cv = self._forces(X, omega * (b.ED @ Q).T)
        if n == 1:
            c = cv[0, 0][:, None]
            PC = b.P @ (c * b.E)
            M0 = b.P @ (kx[0, 0][:, None] * b.E + omega * c * b.ED) + omega**2 * self._D2M
            M1 = 2.0 * omega * self._DM + PC
        else:
            PC = self.projected(cv, b.E, b.P)
            M0 = self.projected(kx, b.E, b.P)
            M0 += omega * (PC @ self._Dn) + omega**2 * self._D2M
            M1 = 2.0 * omega * self._DM + PC
        return M0, M1, self._IM

    def min_gap(self, X: np.ndarray) -> float:
        g = np.asarray(self.system.gaps(X))
        return float(g.min()) if g.size else np.inf

    def gaps(self, X: np.ndarray) -> np.ndarray:
        return np.asarray(self.system.gaps(X))

    def force_scale(self, q: np.ndarray, omega: float) -> float:
        """Force level for relative residual tolerances [N].

        max(|f_ext|, |ω²·D²M·q|, ``system.force_scale_N`` if the system defines one, else 1 N).
        """
        s = max(np.linalg.norm(self._fext), np.linalg.norm(omega**2 * (self._D2M @ q)),
                force_scale_N(self.system))
        return s if s > 0 else 1.0


class ScaledResidual:
    """The HB residual in a continuation's scaled unknowns, with its Jacobian: ``(F, J)``.

    With y = (q, ω), the unknowns z = (q/a, ω/w) and the force level s,

        F = R(q, ω)/s,   J = [∂R/∂q·a/s, ∂R/∂ω·w/s]   (m, m + 1),

    R of :meth:`HarmonicBalance.residual` (the same sums in another grouping: equal to
    round-off). The scales are folded into the transform matrices once, and ∂R/∂q comes from
    one product of [∂f/∂x; ω·∂f/∂v; ω²] (the sampled Jacobians and the inertia term) with the
    stacked [[P P]·diag(·)·[E; ED]; D²⊗M] (:attr:`HarmonicBalance._L2`): a continuation
    evaluates it at every corrector iterate, so each array operation saved counts.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (``velocity_dependent`` and ``forced`` as it has them).
    amplitude_scale : float
        a, the scale of every coefficient [m].
    omega_scale : float
        w, the scale of ω [rad/s].
    force_scale : float
        s, the force level of the dimensionless residual [N].

    Attributes
    ----------
    last_y, last_positions : numpy.ndarray or None
        The point of the last call and its sampled positions x(τ_j) (n, N) [m], for checks
        at the same point (film gaps) without a second transform.
    """

    def __init__(self, hb: HarmonicBalance, amplitude_scale: float, omega_scale: float,
                 force_scale: float):
        self.hb = hb
        b, n = hb.basis, hb.n_dof
        self._n, self._N, self._K = n, b.n_samples, b.size
        m = n * b.size
        self._m = m
        cq = float(amplitude_scale) / float(force_scale)
        self._cw = float(omega_scale)
        inv = 1.0 / float(force_scale)
        self._EED = hb._EED
        self._E, self._ED = b.E, b.ED
        self._P = b.P * inv
        self._D2M = hb._D2M * inv
        self._fext = hb._fext * inv
        if n == 1:
            # [L2; D2M]·cq laid out as the (K, K + 1) rows of J (a zero ω column, written
            # after the product): g @ L is J itself, no copy into it
            K = b.size
            L = np.zeros((2 * self._N + 1, K, K + 1))
            L[:, :, :K] = np.vstack([hb._L2 * cq, hb._D2M.reshape(1, -1) * cq]).reshape(-1, K, K)
            self._L = L.reshape(2 * self._N + 1, K * (K + 1))
            self._g = np.empty(2 * self._N + 1)
            # F and ∂R/∂ω (before its scale w) as one product: the rows
            # [f(τ_j), ω²·q, 1] and [∂f/∂v·dx/dτ(τ_j), 2ω·q, 0] times [Pᵀ; D²⊗M; −f_ext]
            # (D²⊗M is diagonal for one DOF, so its rows act on q directly)
            N = self._N
            self._PT = np.vstack([self._P.T, self._D2M, -self._fext[None, :]])  # (N+K+1, K)
            fv = np.zeros((2, N + K + 1))
            fv[0, -1] = 1.0
            self._fv = fv
            # the rows' parts, as views made once (a slice costs as much as the small
            # operation that fills it)
            self._fills = (fv[0, :N], fv[0, N:N + K], fv[1, :N], fv[1, N:N + K],
                           self._g[:N], self._g[N:2 * N])
        else:
            self._L = hb._L2 * cq
            self._D2Mq_scaled = hb._D2M * cq
        self.last_y = None
        self.last_positions = None

    def __call__(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(F, J) at y = (q, ω): shapes (m,) and (m, m + 1), dimensionless."""
        hb, N = self.hb, self._N
        q, omega = y[:-1], float(y[-1])
        if self._n == 1:
            XV = self._EED.dot(q)  # .dot: the product of @ without its dispatch cost
            X = XV[None, :N]
            Vd = XV[N:]
            if hb.velocity_dependent:
                f, kx, cv = hb.system.internal_force(X, omega * Vd[None])
            else:
                f, kx, cv = hb._forces(X, omega * Vd[None])
            c = cv[0, 0]
            K = self._K
            f_row, q2_row, cv_row, q1_row, kx_row, c_row = self._fills
            f_row[:] = f[0]
            np.multiply(q, omega * omega, q2_row)
            np.multiply(c, Vd, cv_row)
            np.multiply(q, 2.0 * omega, q1_row)
            PF = self._fv.dot(self._PT)  # [R; ∂R/∂ω] (dimensionless, before the scale w)
            F = PF[0]
            g = self._g
            kx_row[:] = kx[0, 0]
            np.multiply(c, omega, c_row)
            g[2 * N] = omega * omega
            J = g.dot(self._L).reshape(K, K + 1)
            np.multiply(PF[1], self._cw, J[:, -1])
        else:
            J = np.empty((self._m, self._m + 1))
            n, K = self._n, self._K
            Q = q.reshape(K, n)
            X = (self._E @ Q).T
            Vd = (self._ED @ Q).T
            f, kx, cv = hb._forces(X, omega * Vd)
            D2Mq = self._D2M @ q
            F = (self._P @ f.T).ravel() - self._fext + (omega * omega) * D2Mq
            G = np.concatenate([kx, omega * cv], axis=2).reshape(n * n, 2 * N)
            J[:, :-1] = ((G @ self._L).reshape(n, n, K, K).transpose(2, 0, 3, 1)
                         .reshape(K * n, K * n) + (omega * omega) * self._D2Mq_scaled)
            J[:, -1] = self._cw * ((2.0 * omega) * D2Mq
                                   + (self._P @ (cv * Vd[None]).sum(axis=1).T).ravel())
        self.last_y, self.last_positions = y, X
        return F, J


def feasible_step(hb: HarmonicBalance, q: np.ndarray, dq: np.ndarray, omega: float,
                  omega_step: float = 0.0, fraction: float = 0.1, max_halvings: int = 40,
                  X0: np.ndarray | None = None):
    """Largest step fraction keeping every film open (fraction-to-the-boundary rule).

    A Newton step is shortened, never accepted if it would close (or nearly close) a film, as
    in interior-point methods: α ∈ (0, 1], halving, such that every sampled gap stays ≥
    fraction × its old value. The positions are linear in q, x(q + α·dq) = x(q) + α·E·dq, and
    do not depend on ω (omega_step is accepted for the callers' symmetry).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.
    q, dq : numpy.ndarray
        Coefficients and Newton step [m].
    omega : float
        Frequency [rad/s].
    omega_step : float
        Step of ω [rad/s] (unused).
    fraction : float
        Smallest admissible ratio new gap / old gap.
    max_halvings : int
        Halvings tried.
    X0 : numpy.ndarray, optional
        The positions at q, (n, N) [m], if the caller has them.

    Returns
    -------
    float
        α, or 0.0 if none is found.
    """
    X0 = hb.positions(q) if X0 is None else X0
    g0 = hb.gaps(X0)
    if g0.size == 0:
        return 1.0
    floor = np.maximum(g0, 0.0)  # from an infeasible start: just reopen
    floor *= fraction
    dX = hb.positions(dq)
    if max_halvings > 0 and (hb.gaps(X0 + dX) > floor).all():  # the full step, most often
        return 1.0
    alpha = 0.5
    for _ in range(max_halvings - 1):
        if (hb.gaps(X0 + alpha * dX) > floor).all():
            return alpha
        alpha *= 0.5
    return 0.0


@dataclass(frozen=True)
class HBSolution:
    """A periodic solution found by harmonic balance at a fixed excitation frequency.

    Attributes
    ----------
    omega_rad_s : float
        Excitation frequency ω [rad/s].
    coefficients_m : ndarray, shape (2H+1, n)
        Fourier coefficients [m] (rows constant, cos ωt, sin ωt, cos 2ωt, …).
    harmonics, n_samples : int
        H and the AFT samples N.
    residual : float
        ‖R‖/force scale at the solution.
    iterations : int
        Newton iterations.
    amplitude_m, mean_m : ndarray, shape (n,)
        Zero-to-peak (max − min)/2 and mean of each DOF [m].
    min_gap_m : float
        Smallest gap over the orbit [m].
    """

    omega_rad_s: float
    coefficients_m: np.ndarray
    """Q, shape (2H+1, n): rows constant, cos ωt, sin ωt, cos 2ωt, …"""
    harmonics: int
    n_samples: int
    residual: float
    iterations: int
    amplitude_m: np.ndarray = field(repr=False)
    """Zero-to-peak (max − min)/2 of each DOF over a period, shape (n,)."""
    mean_m: np.ndarray = field(repr=False)
    min_gap_m: float = np.inf
    """Smallest gap over the orbit (AFT samples and the refined extrema) [m]."""

    @property
    def q(self) -> np.ndarray:
        return self.coefficients_m.ravel()

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """x(t), shape (n, len t)."""
        b = FourierBasis(self.harmonics, self.n_samples)
        return (b.matrix(self.omega_rad_s * np.atleast_1d(t)) @ self.coefficients_m).T

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        b = FourierBasis(self.harmonics, self.n_samples)
        ds = xr.Dataset(
            {
                "coefficients": (("coefficient", "dof"), self.coefficients_m, {"units": "m"}),
                "amplitude": ("dof", self.amplitude_m, {"units": "m", "long_name": "zero-to-peak"}),
                "mean": ("dof", self.mean_m, {"units": "m"}),
            },
            coords={"coefficient": np.arange(b.size), "order": ("coefficient", b.orders)},
            attrs={"omega_rad_s": self.omega_rad_s, "harmonics": self.harmonics,
                   "residual": self.residual, "iterations": self.iterations,
                   "n_samples": self.n_samples, "min_gap_m": self.min_gap_m},
        )
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "HBSolution":
        """The solution a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        Parameters
        ----------
        ds : xarray.Dataset
            HBSolution.to_dataset() form.

        Returns
        -------
        HBSolution
        """
        a = ds.attrs
        return cls(omega_rad_s=float(a["omega_rad_s"]),
                   coefficients_m=np.asarray(ds["coefficients"].values, dtype=float),
                   harmonics=int(a["harmonics"]), n_samples=int(a["n_samples"]),
                   residual=float(a["residual"]), iterations=int(a["iterations"]),
                   amplitude_m=np.asarray(ds["amplitude"].values, dtype=float),
                   mean_m=np.asarray(ds["mean"].values, dtype=float),
                   min_gap_m=float(a["min_gap_m"]))


def newton_hb(hb: HarmonicBalance, q0: np.ndarray, omega: float, tol: float = 1e-10,
              max_iter: int = 50) -> tuple[np.ndarray, int, float]:
    """Newton on the HB residual at fixed ω with film-keeping step control (feasible_step).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.
    q0 : numpy.ndarray
        Start coefficients [m].
    omega : float
        Frequency [rad/s].
    tol : float
        Relative residual tolerance (|R| ≤ tol·scale).
    max_iter : int
        Iterations.

    Returns
    -------
    q : numpy.ndarray
        Converged coefficients [m].
    iterations : int
        Newton iterations used.
    residual : float
        |R|/scale at q.

    Raises
    ------
    ConvergenceError
        If the tolerance is not reached.
    FilmClosureError
        If the start closes a film or no step keeping the films open exists.
    """
    q = np.array(q0, dtype=float)
    X0, _ = hb.samples(q, omega)
    if hb.min_gap(X0) <= 0:
        raise FilmClosureError("initial guess min film", hb.min_gap(X0), 0.0,
                               "harmonic balance start closes a film")
    rel = np.inf
    for it in range(1, max_iter + 1):
        R, Jq, _, _ = hb.residual(q, omega)
        scale = hb.force_scale(q, omega)
        rel = np.linalg.norm(R) / scale
        if rel <= tol:
            return q, it - 1, rel
        try:
            dq = -np.linalg.solve(Jq, R)
        except np.linalg.LinAlgError:
            raise ConvergenceError("harmonic balance Newton", rel, tol, it, "singular Jacobian")
        alpha = feasible_step(hb, q, dq, omega)
        if alpha == 0.0:
            raise FilmClosureError("harmonic balance step", float(np.linalg.norm(dq)), None,
                                   "every shortened Newton step closes a film")
        q = q + alpha * dq
    R, _, _, _ = hb.residual(q, omega, with_jacobian=False)
    rel = np.linalg.norm(R) / hb.force_scale(q, omega)
    if rel <= tol:
        return q, max_iter, rel
    raise ConvergenceError("harmonic balance Newton", rel, tol, max_iter, f"omega = {omega:g} rad/s")


def linear_guess(system: MechanicalSystem, basis: FourierBasis, omega: float,
                 x_eq: np.ndarray) -> np.ndarray:
    """First-harmonic response of the system linearised at x_eq: (K − ω²M + iωC)·z = f_c − i·f_e.

    Parameters
    ----------
    system : MechanicalSystem
    basis : FourierBasis
    omega : float
        ω [rad/s].
    x_eq : ndarray, shape (n,)
        Static equilibrium [m].

    Returns
    -------
    ndarray, shape (n·(2H+1),)
        Harmonic-major coefficients [m]: x_eq, then Re z (cos), −Im z (sin), zeros above.
    """
    n = system.n_dof
    f, kx, cv = system.internal_force(x_eq.reshape(n, 1), np.zeros((n, 1)))
    K, C = kx[:, :, 0], cv[:, :, 0]
    M = np.asarray(system.mass_matrix, dtype=float).reshape(n, n)
    Z = K - omega**2 * M + 1j * omega * C
    f_e, f_c = np.asarray(system.excitation, float).reshape(n), excitation_cos(system)
    q = np.zeros((basis.size, n))
    q[0] = x_eq
    if not np.any(f_c):
        # f_e sin ωt = Re(−i f_e e^{iωt}); z = Z⁻¹f_e, x = Im(z) cos ωt + Re(z) sin ωt
        z = np.linalg.solve(Z, f_e)
        cos, sin = z.imag, z.real
    else:
        # f_e sin ωt + f_c cos ωt = Re((f_c − i f_e) e^{iωt}); x = Re z cos ωt − Im z sin ωt
        z = np.linalg.solve(Z, f_c - 1j * f_e)
        cos, sin = z.real, -z.imag
    if basis.harmonics >= 1:
        q[1] = cos
        q[2] = sin
    return q.ravel()


def solve_hb(system: MechanicalSystem, omega_rad_s: float, harmonics: int = 7,
             n_samples: int | None = None, q0: np.ndarray | None = None,
             tol: float = 1e-10, max_iter: int = 50) -> HBSolution:
    """Periodic response at one excitation frequency by AFT harmonic balance.

    Parameters
    ----------
    system : MechanicalSystem
    omega_rad_s : float
        ω [rad/s], > 0.
    harmonics : int
        H.
    n_samples : int, optional
        AFT samples N (default default_n_samples(H)).
    q0 : ndarray, optional
        Initial coefficients (harmonic-major, n·(2H+1)) [m]; default the linearised response
        at the static equilibrium.
    tol : float
        Relative residual tolerance.
    max_iter : int
        Newton iterations.

    Returns
    -------
    HBSolution

    Raises
    ------
    ConvergenceError, FilmClosureError
        Rather than returning an unconverged or film-closing point.
    """
    if not np.isfinite(omega_rad_s) or omega_rad_s <= 0:
        raise InputError("omega_rad_s", omega_rad_s, "must be a finite positive frequency")
    basis = FourierBasis(harmonics, n_samples or default_n_samples(harmonics))
    hb = HarmonicBalance(system, basis)
    if q0 is None:
        x_eq = static_equilibrium(system)
        q0 = linear_guess(system, basis, omega_rad_s, x_eq)
    q, it, rel = newton_hb(hb, q0, omega_rad_s, tol=tol, max_iter=max_iter)
    return make_solution(hb, q, omega_rad_s, rel, it)


def make_solution(hb: HarmonicBalance, q, omega, residual, iterations) -> HBSolution:
    """The HBSolution of converged coefficients (orbit extrema refined, orbit gap checked).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.
    q : numpy.ndarray
        Converged coefficients [m].
    omega : float
        Frequency [rad/s].
    residual : float
        Relative residual at q.
    iterations : int
        Newton iterations used.

    Returns
    -------
    HBSolution

    Raises
    ------
    FilmClosureError
        If the orbit closes a film between its samples.
    """
    C = q.reshape(hb.basis.size, hb.n_dof)
    xmax, xmin = series_extrema(hb.basis, C)
    g = orbit_min_gap(hb, q)
    if g <= 0:
        raise FilmClosureError("harmonic balance solution min gap [m]", g, 0.0,
                               f"the periodic solution at omega = {omega:g} rad/s closes a film "
                               "between its samples")
    return HBSolution(
        omega_rad_s=float(omega), coefficients_m=C.copy(), harmonics=hb.basis.harmonics,
        n_samples=hb.basis.n_samples, residual=float(residual), iterations=int(iterations),
        amplitude_m=(xmax - xmin) / 2, mean_m=C[0].copy(), min_gap_m=g,
    )
