"""Real Fourier series of periodic orbits: the basis, the extrema of a series, and the
smallest gap along an orbit (the harmonic-balance helpers of solvers/harmonic_balance.py).

A DOF's periodic motion of order H in τ = ωt is

    x(τ) = Q_0 + Σ_k (Q_ck cos kτ + Q_sk sin kτ),   k = 1 … H,

sampled at N equispaced instants τ_j = 2πj/N; the discrete projector P = E⁺ recovers the
coefficients exactly for trigonometric polynomials of order < N/2 (Krack & Gross, *Harmonic
Balance for Nonlinear Vibration Problems*, 2019, §2.4).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from thrustdyn.errors import InputError


def default_n_samples(harmonics: int) -> int:
    """Time samples N for AFT: max(16, 4(2H+1)) (aliasing-free for cubic terms, margin for
    stiff laws).

    Parameters
    ----------
    harmonics : int
        Harmonic order H.

    Returns
    -------
    int
        N.
    """
    return max(16, 4 * (2 * harmonics + 1))


@dataclass(frozen=True)
class FourierBasis:
    """Real Fourier basis of order H sampled at N instants τ_j = 2πj/N.

    Parameters
    ----------
    harmonics : int
        Order H ≥ 0 (2H + 1 coefficients per DOF: 1, cos τ, sin τ, cos 2τ, …).
    n_samples : int
        N ≥ 2(2H + 1) time samples per period.
    """

    harmonics: int
    n_samples: int

    def __post_init__(self):
        if int(self.harmonics) != self.harmonics or self.harmonics < 0:
            raise InputError("harmonics", self.harmonics, "must be an integer >= 0")
        if self.n_samples < 2 * (2 * self.harmonics + 1):
            raise InputError(
                "n_samples", self.n_samples, f"must be >= 2(2H+1) = {2 * (2 * self.harmonics + 1)}"
            )

    @property
    def size(self) -> int:
        """Number of real coefficients per DOF, 2H+1."""
        return 2 * self.harmonics + 1

    @cached_property
    def orders(self) -> np.ndarray:
        """Harmonic order k of each coefficient (0, 1, 1, 2, 2, …)."""
        return np.concatenate([[0], np.repeat(np.arange(1, self.harmonics + 1), 2)])

    @cached_property
    def tau(self) -> np.ndarray:
        return 2.0 * np.pi * np.arange(self.n_samples) / self.n_samples

    def matrix(self, tau: np.ndarray) -> np.ndarray:
        """E(τ): (len τ, 2H+1), columns 1, cos τ, sin τ, cos 2τ, …."""
        tau = np.asarray(tau, dtype=float)
        k = np.arange(1, self.harmonics + 1)
        out = np.empty((tau.size, self.size))
        out[:, 0] = 1.0
        out[:, 1::2] = np.cos(np.outer(tau, k))
        out[:, 2::2] = np.sin(np.outer(tau, k))
        return out

    @cached_property
    def E(self) -> np.ndarray:
        return self.matrix(self.tau)

    @cached_property
    def D(self) -> np.ndarray:
        """d/dτ on coefficients: (cos kτ)' = −k sin kτ, (sin kτ)' = k cos kτ."""
        d = np.zeros((self.size, self.size))
        for k in range(1, self.harmonics + 1):
            c, s = 2 * k - 1, 2 * k
            d[c, s] = k
            d[s, c] = -k
        return d

    @cached_property
    def ED(self) -> np.ndarray:
        return self.E @ self.D

    @cached_property
    def P(self) -> np.ndarray:
        """Discrete projector E⁺ = diag(1/N, 2/N, …)·Eᵀ (E has orthogonal columns)."""
        w = np.full(self.size, 2.0 / self.n_samples)
        w[0] = 1.0 / self.n_samples
        return w[:, None] * self.E.T


def series_extrema(basis: FourierBasis, coefficients: np.ndarray, n_grid: int | None = None,
                   return_tau: bool = False):
    """Max and min over a period of each DOF of a Fourier series, refined by Newton on x'(τ)=0.

    A grid search alone is O(Δτ²) off; four Newton steps from the best grid point make the
    extrema accurate to round-off.

    Parameters
    ----------
    basis : FourierBasis
    coefficients : ndarray, shape (2H+1, n) or (n_points, 2H+1, n)
        Fourier coefficients [m] (rows 1, cos τ, sin τ, …).
    n_grid : int, optional
        Grid points of the search (default max(64, 16H)).
    return_tau : bool
        Also return the phases τ [rad] of the maxima and minima.

    Returns
    -------
    xmax, xmin : ndarray, shape (..., n)
        Largest and smallest values [m]; with return_tau, then tmax, tmin [rad].
    """
    C = np.asarray(coefficients, dtype=float)
    single = C.ndim == 2
    if single:
        C = C[None]
    H = basis.harmonics
    if H == 0:
        out = C[:, 0, :]
        return (out[0], out[0]) if single else (out, out)
    n_grid = n_grid or max(64, 16 * H)
    tau, Eg = _search_grid(basis, n_grid)
    Xg = Eg @ C  # (p, grid, n)
    k = np.arange(1.0, H + 1)[None, :, None]
    k2 = k * k
    p = C.shape[0]
    a, bsin = C[:, 1::2, :], C[:, 2::2, :]  # (p, H, n)
    imax, imin = np.argmax(Xg, axis=1), np.argmin(Xg, axis=1)
    # the maxima and the minima refined together: rows 0..p-1 the maxima, p..2p-1 the minima
    a2, b2 = np.concatenate([a, a]), np.concatenate([bsin, bsin])
    t = tau[np.concatenate([imax, imin])]  # (2p, n)
    half = np.pi / n_grid
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(4):  # quadratic convergence from within half a grid step
            kt = k * t[:, None, :]
            ct, st = np.cos(kt), np.sin(kt)
            d1 = np.sum(k * (-a2 * st + b2 * ct), axis=1)
            d2 = np.sum(k2 * (-a2 * ct - b2 * st), axis=1)
            step = np.where(np.abs(d2) > 0, d1 / d2, 0.0)
            t = t - np.minimum(np.maximum(step, -half), half)
    kt = k * t[:, None, :]
    x = np.concatenate([C[:, 0, :], C[:, 0, :]]) + np.sum(a2 * np.cos(kt) + b2 * np.sin(kt),
                                                          axis=1)
    xmax, xmin, tmax, tmin = x[:p], x[p:], t[:p], t[p:]
    gmax, gmin = Xg.max(axis=1), Xg.min(axis=1)
    tmax = np.where(xmax >= gmax, tmax, tau[imax])
    tmin = np.where(xmin <= gmin, tmin, tau[imin])
    xmax, xmin = np.maximum(xmax, gmax), np.minimum(xmin, gmin)
    if return_tau:
        if single:
            return xmax[0], xmin[0], tmax[0], tmin[0]
        return xmax, xmin, tmax, tmin
    return (xmax[0], xmin[0]) if single else (xmax, xmin)


@functools.lru_cache(maxsize=32)
def _search_grid(basis: FourierBasis, n_grid: int) -> tuple[np.ndarray, np.ndarray]:
    """The phases τ_j = 2πj/n_grid of series_extrema's grid search and the basis there
    (kept per basis and grid: bases are frozen)."""
    tau = 2 * np.pi * np.arange(n_grid) / n_grid
    return tau, basis.matrix(tau)


def extremal_states(basis: FourierBasis, coefficients: np.ndarray, taus=None) -> np.ndarray:
    """The states x(τ*) at the refined maximum and minimum of every DOF's series.

    Parameters
    ----------
    basis : FourierBasis
    coefficients : ndarray, shape (2H+1, n) or (p, 2H+1, n)
        Fourier coefficients [m].
    taus : tuple of ndarray, optional
        (tmax, tmin) [rad] of series_extrema if known.

    Returns
    -------
    ndarray, shape (n, p·2n)
        For each point, the 2n states [m], in the layout of the solvers' samples.
    """
    C = np.asarray(coefficients, dtype=float)
    C = C[None] if C.ndim == 2 else C
    p, K, n = C.shape
    if taus is None:
        *_, tmax, tmin = series_extrema(basis, C, return_tau=True)
    else:
        tmax, tmin = (np.asarray(t, float).reshape(p, n) for t in taus)
    E = basis.matrix(np.concatenate([tmax, tmin], axis=1).ravel()).reshape(p, 2 * n, K)
    return np.matmul(E, C).transpose(2, 0, 1).reshape(n, p * 2 * n)


def orbit_min_gap(hb, q: np.ndarray, X: np.ndarray | None = None,
                  screen: bool = False) -> float:
    """Smallest gap over the AFT samples X (positions at q) and the refined extremal states.

    A film may close between two samples; for gaps affine in one DOF the extrema make the
    check exact. Used to accept a solution, never a point whose orbit crosses a gap.

    Parameters
    ----------
    hb : HarmonicBalance
        The residual (its basis, positions and the system's gaps).
    q : ndarray, shape (n·(2H+1),)
        Harmonic-major coefficients [m].
    X : ndarray, shape (n, N), optional
        Positions at q if the caller has them.
    screen : bool
        Skip the extrema when the sampled gaps exceed their largest second difference d2
        (the dip of a smooth gap below its samples is ≈ d2/8 at these oversampled rates);
        then the sampled minimum is returned, a cheap accept test for continuation steps.

    Returns
    -------
    float
        Smallest gap [m] (inf for a system without gaps).
    """
    X = hb.positions(q) if X is None else X
    G = hb.gaps(X)
    if G.size == 0:
        return np.inf
    g = float(G.min())
    if g <= 0 or not math.isfinite(g):
        return g
    if screen:
        # periodic second difference G[j-1] − 2G[j] + G[j+1] (slices of the wrapped samples;
        # not a product with the N x N circulant, which reaches 118 MB at N = 3840)
        Gw = np.concatenate([G[:, -1:], G, G[:, :1]], axis=1)
        if g > np.abs(Gw[:, :-2] - 2.0 * G + Gw[:, 2:]).max():
            return g
    return min(g, hb.min_gap(extremal_states(hb.basis, q.reshape(hb.basis.size, hb.n_dof))))


