"""Anderson acceleration of fixed-point iterations (used by the THD coupling and the
deferred-correction energy solve)."""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dposv


class Anderson:
    """Anderson acceleration of a fixed point x = g(x), from the residuals f = g(x) − x.

    The next iterate is x + f − (ΔX + ΔF)·γ with γ = argmin ‖f − ΔF·γ‖ over the last ``depth``
    differences ΔX, ΔF of iterates and residuals (Walker & Ni, SIAM J. Numer. Anal. 49 (2011)
    1715-1735, "type II" form).

    The differences are kept as rows of two arrays, ΔF and ΔX + ΔF (a ring: one new row per
    step over the oldest), with their Gram matrix ΔFᵀΔF updated by one row per step, and γ
    solves the normal equations (ΔFᵀΔF)·γ = ΔFᵀf with the columns scaled to unit norm:
    k ≤ depth unknowns, O(N·k) work. Where that k × k system is ill-conditioned
    (its Cholesky pivots' squared ratio, a reciprocal condition estimate, below
    NORMAL_EQUATIONS_MIN_RCOND, or no Cholesky factor) γ is the least-squares solution
    of numpy.linalg.lstsq (SVD) instead, the same minimiser.

    Parameters
    ----------
    depth : int
        Number of past differences kept (m).
    """

    NORMAL_EQUATIONS_MIN_RCOND = 1e-8
    """Smallest reciprocal condition number (of the scaled normal matrix, ≈ the square of the
    scaled ΔF's) at which γ comes from the normal equations."""

    def __init__(self, depth: int):
        self.depth = depth
        self.reset()

    def reset(self):
        """Forget the history (after a safeguarded step, for instance)."""
        self._x = self._f = None
        self._df = self._sum = self._gram = None
        self._k = 0  # differences held
        self._slot = 0  # where the next one goes (a ring over ``depth`` rows)

    def step(self, x: np.ndarray, f: np.ndarray) -> np.ndarray:
        """The accelerated next iterate.

        Parameters
        ----------
        x : numpy.ndarray
            Current iterate.
        f : numpy.ndarray
            Its residual g(x) − x, of the shape of ``x``.

        Returns
        -------
        numpy.ndarray
            The next iterate, of the shape of ``x`` (the plain x + f on the first call).
        """
        xr = np.array(x, dtype=float).ravel()
        fr = np.array(f, dtype=float).ravel()
        if self._x is None:
            self._x, self._f = xr, fr
            return (xr + fr).reshape(np.shape(x))
        if self._df is None:
            # rows: ΔF and ΔX + ΔF of each kept step (the update needs only these), and
            # ΔFᵀΔF, updated by one row per step
            self._df = np.empty((self.depth, xr.size))
            self._sum = np.empty((self.depth, xr.size))
            self._gram = np.empty((self.depth, self.depth))
        j = self._slot
        df_j = np.subtract(fr, self._f, out=self._df[j])
        np.subtract(xr, self._x, out=self._sum[j])
        self._sum[j] += df_j
        self._k = k = min(self._k + 1, self.depth)
        self._slot = (j + 1) % self.depth
        self._x, self._f = xr, fr
        df = self._df[:k]  # (k, N): differences as rows, in ring order
        row = df @ df_j
        self._gram[j, :k] = row
        self._gram[:k, j] = row
        gamma = self._coefficients(df, self._gram[:k, :k], fr)
        return (xr + fr - gamma @ self._sum[:k]).reshape(np.shape(x))

    def _coefficients(self, df: np.ndarray, gram: np.ndarray, f: np.ndarray) -> np.ndarray:
        """γ = argmin ‖f − ΔF·γ‖ for the differences ΔF given as the rows ``df`` (k, N), with
        ``gram`` = ΔFᵀΔF."""
        squares = np.diagonal(gram)
        if squares.min() > 0.0:
            norms = np.sqrt(squares)
            chol, gamma, info = dposv(gram / np.outer(norms, norms), (df @ f) / norms)
            if info == 0:
                pivots = np.diagonal(chol)  # positive: square roots of positive pivots
                if pivots.min() ** 2 >= self.NORMAL_EQUATIONS_MIN_RCOND * pivots.max() ** 2:
                    return gamma / norms
        return np.linalg.lstsq(df.T, f, rcond=None)[0]
