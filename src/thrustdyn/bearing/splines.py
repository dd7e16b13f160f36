"""Piecewise cubics of the bearing tables: built by scipy, stored, evaluated with NumPy.

The bearing tables are interpolated (``bearing/interpolation.py``) by scipy.interpolate's C²
``CubicSpline`` with not-a-knot ends (de Boor, *A Practical Guide to Splines*, 1978, ch. IV)
or its shape-preserving ``PchipInterpolator`` (Fritsch & Carlson, SIAM J. Numer. Anal. 17,
1980). Both are piecewise cubics; :func:`from_scipy` keeps scipy's breakpoints and
coefficients as a :class:`PiecewiseCubic`, which the bearing cache stores with the tables
(``bearing/compute.py``) and which is evaluated here with NumPy alone, so that reading cached
curves needs no scipy (a cached command starts in a fraction of a second, issue 25). On
interval i, t = x − x_i:

    p(x) = ((c0·t + c1)·t + c2)·t + c3,   p'(x) = (3c0·t + 2c1)·t + c2   (Horner),

c0..c3 = ``c[:, i]``, highest power first: the layout and the local variable of scipy's
``PPoly``, whose evaluation this reproduces to round-off (``tests/bearing/test_splines.py``).
"""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass(frozen=True)
class PiecewiseCubic:
    """A piecewise cubic on ascending breakpoints, evaluated with its first derivative.

    Attributes
    ----------
    x : numpy.ndarray
        Breakpoints, ascending (n,).
    c : numpy.ndarray
        Coefficients (4, n − 1), highest power first: on interval i,
        p(x) = c[0, i]·t³ + c[1, i]·t² + c[2, i]·t + c[3, i], t = x − x[i].
    kind : str
        Which interpolant built the coefficients: "not-a-knot" (scipy ``CubicSpline``) or
        "pchip" (scipy ``PchipInterpolator``).
    """

    x: np.ndarray
    c: np.ndarray
    kind: str

    def __call__(self, x, nu: int = 0) -> np.ndarray:
        """Value (``nu = 0``) or first derivative (``nu = 1``) at x (the end pieces extend
        beyond the breakpoints).

        Parameters
        ----------
        x : float or array_like
        nu : {0, 1}

        Returns
        -------
        numpy.ndarray
        """
        x = np.asarray(x, dtype=float)
        i = np.clip(np.searchsorted(self.x, x, side="right") - 1, 0, self.x.size - 2)
        t = x - self.x[i]
        c3, c2, c1, c0 = self.c[:, i]
        if nu == 0:
            return ((c3 * t + c2) * t + c1) * t + c0
        if nu == 1:
            return (3.0 * c3 * t + 2.0 * c2) * t + c1
        raise ValueError(f"nu = {nu}: only the value (0) and the first derivative (1)")


SCIPY_KINDS = {"CubicSpline": "not-a-knot", "PchipInterpolator": "pchip"}
"""scipy.interpolate class name -> :attr:`PiecewiseCubic.kind`."""


def from_scipy(spline) -> PiecewiseCubic:
    """The breakpoints and coefficients of a scipy cubic interpolant, as they are.

    Parameters
    ----------
    spline : scipy.interpolate.CubicSpline or scipy.interpolate.PchipInterpolator
        A 1-D interpolant of 1-D values (a ``PPoly`` of order 4).

    Returns
    -------
    PiecewiseCubic
        ``x = spline.x``, ``c = spline.c`` (copies), kind from :data:`SCIPY_KINDS`.

    Raises
    ------
    ValueError
        For another class, or coefficients not of shape (4, n − 1).
    """
    kind = SCIPY_KINDS.get(type(spline).__name__)
    c = np.array(spline.c, dtype=float)
    x = np.array(spline.x, dtype=float)
    if kind is None or c.shape != (4, x.size - 1):
        raise ValueError(f"not a 1-D scipy cubic interpolant: {type(spline).__name__}, "
                         f"coefficients {c.shape} on {x.size} breakpoints")
    return PiecewiseCubic(x, c, kind)
