"""Piecewise cubic interpolants built with NumPy alone: the C² not-a-knot spline and PCHIP.

The bearing tables are interpolated by these two (``bearing/interpolation.py``). They are built
here rather than by scipy.interpolate so that reading cached curves needs no scipy (a cached
command starts in a fraction of a second, issue 25); the construction is the textbook one and
agrees with scipy's ``CubicSpline`` (not-a-knot) and ``PchipInterpolator`` to round-off
(``tests/bearing/test_splines.py`` checks it against them).

On each interval [x_i, x_{i+1}] of length h_i, with slope of the chord δ_i = (y_{i+1} − y_i)/h_i
and end slopes m_i, m_{i+1}, the cubic Hermite piece is

    p(x) = c0 + c1·t + c2·t² + c3·t³,  t = x − x_i,
    c0 = y_i,  c1 = m_i,  c2 = (3δ_i − 2m_i − m_{i+1})/h_i,  c3 = (m_i + m_{i+1} − 2δ_i)/h_i².

The two interpolants differ only in their slopes m_i:

- not-a-knot spline (de Boor, *A Practical Guide to Splines*, 1978, ch. IV): second derivative
  continuous at every inner node, h_i·m_{i−1} + 2(h_{i−1} + h_i)·m_i + h_{i−1}·m_{i+1} =
  3(h_i·δ_{i−1} + h_{i−1}·δ_i), and the third derivative continuous at the second and the
  last-but-one nodes (the end conditions); a tridiagonal system, solved with partial pivoting;
- PCHIP (Fritsch & Carlson, SIAM J. Numer. Anal. 17, 1980; the weighted harmonic mean of
  Fritsch & Butland, SIAM J. Sci. Stat. Comput. 5, 1984): m_i = 0 where the chords change sign
  or one is flat, else (w1 + w2)/(w1/δ_{i−1} + w2/δ_i) with w1 = 2h_i + h_{i−1},
  w2 = h_i + 2h_{i−1}; at the ends the three-point one-sided slope, set to 0 if its sign is not
  the first chord's and limited to 3δ if the chords change sign. Monotone data give a monotone
  interpolant. Two nodes give the straight line.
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
        How the slopes were chosen: "not-a-knot", "pchip" or "hermite" (given).
    """

    x: np.ndarray
    c: np.ndarray
    kind: str = "hermite"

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


def hermite_cubic(x: np.ndarray, y: np.ndarray, slopes: np.ndarray,
                  kind: str = "hermite") -> PiecewiseCubic:
    """The piecewise cubic through (x_i, y_i) with slopes m_i at the nodes (module equation).

    Parameters
    ----------
    x, y, slopes : numpy.ndarray
        Ascending nodes, values and slopes there (n,).
    kind : str
        The label of how the slopes were chosen (:attr:`PiecewiseCubic.kind`).

    Returns
    -------
    PiecewiseCubic
    """
    h = np.diff(x)
    delta = np.diff(y) / h
    m0, m1 = slopes[:-1], slopes[1:]
    c = np.vstack([(m0 + m1 - 2.0 * delta) / h ** 2, (3.0 * delta - 2.0 * m0 - m1) / h, m0,
                   y[:-1]])
    return PiecewiseCubic(np.array(x, dtype=float), c, kind)


def not_a_knot_spline(x, y) -> PiecewiseCubic:
    """The C² cubic spline with not-a-knot ends through at least 4 nodes (module docstring).

    Parameters
    ----------
    x : array_like
        Strictly ascending nodes (n >= 4).
    y : array_like
        Values (n,).

    Returns
    -------
    PiecewiseCubic
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = x.size
    if n < 4:
        raise ValueError("a not-a-knot spline here needs at least 4 nodes")
    h = np.diff(x)
    delta = np.diff(y) / h
    a = np.zeros((n, n))
    b = np.empty(n)
    rows = np.arange(1, n - 1)
    a[rows, rows - 1] = h[1:]
    a[rows, rows] = 2.0 * (h[:-1] + h[1:])
    a[rows, rows + 1] = h[:-1]
    b[1:-1] = 3.0 * (h[1:] * delta[:-1] + h[:-1] * delta[1:])
    # third derivative continuous at x_1 and at x_{n-2}
    a[0, 0], a[0, 1] = h[1], h[0] + h[1]
    b[0] = ((h[0] + 2.0 * (h[0] + h[1])) * h[1] * delta[0] + h[0] ** 2 * delta[1]) / (h[0] + h[1])
    a[-1, -2], a[-1, -1] = h[-1] + h[-2], h[-2]
    b[-1] = (h[-1] ** 2 * delta[-2] + (2.0 * (h[-2] + h[-1]) + h[-1]) * h[-2] * delta[-1]) / (
        h[-2] + h[-1])
    return hermite_cubic(x, y, np.linalg.solve(a, b), "not-a-knot")


def pchip_spline(x, y) -> PiecewiseCubic:
    """The shape-preserving piecewise cubic (PCHIP) through at least 2 nodes (module docstring).

    Parameters
    ----------
    x : array_like
        Strictly ascending nodes (n >= 2).
    y : array_like
        Values (n,).

    Returns
    -------
    PiecewiseCubic
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    h = np.diff(x)
    delta = np.diff(y) / h
    if x.size == 2:
        return hermite_cubic(x, y, np.array([delta[0], delta[0]]), "pchip")
    m = np.zeros_like(y)
    w1, w2 = 2.0 * h[1:] + h[:-1], h[1:] + 2.0 * h[:-1]
    same = (np.sign(delta[:-1]) * np.sign(delta[1:])) > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        mean = (w1 + w2) / (w1 / delta[:-1] + w2 / delta[1:])
    m[1:-1] = np.where(same, mean, 0.0)
    m[0] = _end_slope(h[0], h[1], delta[0], delta[1])
    m[-1] = _end_slope(h[-1], h[-2], delta[-1], delta[-2])
    return hermite_cubic(x, y, m, "pchip")


def _end_slope(h0: float, h1: float, d0: float, d1: float) -> float:
    """PCHIP's end slope: three-point one-sided, shape-preserving (module docstring)."""
    d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
    if np.sign(d) != np.sign(d0):
        return 0.0
    if np.sign(d0) != np.sign(d1) and abs(d) > abs(3.0 * d0):
        return 3.0 * d0
    return float(d)
