"""Anderson acceleration of fixed-point iterations (used by the THD coupling and the
deferred-correction energy solve)."""

from __future__ import annotations

import numpy as np


class Anderson:
    """Anderson acceleration of a fixed point x = g(x), from the residuals f = g(x) − x.

    The next iterate is x + f − (ΔX + ΔF)·γ with γ = argmin ‖f − ΔF·γ‖ over the last ``depth``
    differences ΔX, ΔF of iterates and residuals (Walker & Ni, SIAM J. Numer. Anal. 49 (2011)
    1715-1735, "type II" form).

    Parameters
    ----------
    depth : int
        Number of past differences kept (m).
    """

    def __init__(self, depth: int):
        self.depth, self.x, self.f = depth, [], []

    def reset(self):
        """Forget the history (after a safeguarded step, for instance)."""
        self.x, self.f = [], []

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
        self.x.append(x.ravel().copy())
        self.f.append(f.ravel().copy())
        if len(self.x) > self.depth + 1:
            self.x.pop(0)
            self.f.pop(0)
        if len(self.x) == 1:
            return x + f
        df = np.diff(np.array(self.f), axis=0).T
        dx = np.diff(np.array(self.x), axis=0).T
        gamma = np.linalg.lstsq(df, f.ravel(), rcond=None)[0]
        return (x.ravel() + f.ravel() - (dx + df) @ gamma).reshape(x.shape)
