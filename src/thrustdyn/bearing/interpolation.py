"""Interpolants that keep the film-closing growth of the per-side curves.

A side's load and damping grow without bound as its film closes (W ~ h⁻², C ~ h⁻³ for an
isoviscous free-tilt pad), so they are interpolated as log y vs log s, where the curves are
nearly straight: a power law is reproduced exactly, and dy/ds = (y/s)·d(log y)/d(log s) by the
chain rule. The spline is a C² cubic (not-a-knot), whose derivative is accurate to O(Δ³)
(PCHIP's is only O(Δ)-accurate: the stiffness k = −dF/dx matters as much as F); it is checked
monotone on a dense sample and replaced by the monotone PCHIP if it is not (never an
overshoot). Positions outside the table are refused. The splines are scipy.interpolate's
(``CubicSpline``, ``PchipInterpolator``), kept as breakpoints and coefficients
(``bearing/splines.py``): the bearing cache stores them with the tables, and an interpolant
given them (``pieces``) evaluates them with NumPy, without importing scipy.

A curve with a kink (a slope discontinuity at a table node, e.g. a supplied side's W(h) at the
onset of starvation, where the flooded demand equals the supply) is interpolated in pieces
joined at that node: each piece its own spline (the same rule), the value continuous there and
the slopes on either side independent, so no spline runs across the kink.
"""

from __future__ import annotations

import numpy as np

from thrustdyn.bearing.splines import PiecewiseCubic, from_scipy
from thrustdyn.errors import InputError


def _first_disorder(s: np.ndarray) -> str:
    """Where a table's positions first fail to be > 0 and strictly ascending, in words (an
    error message names that place, not the whole table)."""
    bad = np.flatnonzero(~(s[1:] > s[:-1]))
    if not s[0] > 0 or not bad.size:
        return f"{s.size} positions from {s[0]:.6g}"
    i = int(bad[0]) + 1
    return f"{s.size} positions, position {i} = {s[i]:.6g} after {s[i - 1]:.6g}"


class LogLogCurve:
    """Interpolant of y(s) > 0 tabulated at ascending s > 0, as log y vs log s.

    C² cubic spline (not-a-knot) in log-log form, replaced by PCHIP if it is not monotone on a
    dense sample; dy/ds = (y/s)·d(log y)/d(log s).

    Parameters
    ----------
    s : numpy.ndarray
        Ascending positions > 0 (1-D, at least 2).
    y : numpy.ndarray
        Values > 0, of the shape of ``s``.
    name : str
        Name of the position in error messages.
    kinks : sequence of float
        Nodes of ``s`` where the curve's slope jumps: the table is interpolated in pieces
        joined there (value continuous, one-sided slopes; at the kink itself the slope is
        that of the piece on its right, as at any break). Empty: one piece.
    pieces : sequence of PiecewiseCubic, optional
        The pieces' splines as scipy built them for this table (:attr:`pieces` of an earlier
        interpolant, read back from the bearing cache): evaluated as they are, so no scipy is
        needed. None: built here by scipy (:func:`_piece`).

    Attributes
    ----------
    pieces : tuple of PiecewiseCubic
        The splines of the pieces in log-log form, in ascending position.

    Raises
    ------
    InputError
        For mismatched, non-ascending or non-positive tables, or given pieces that do not
        interpolate the table's nodes.
    """

    def __init__(self, s: np.ndarray, y: np.ndarray, name: str = "position_m", kinks=(),
                 pieces=None):
        s = np.asarray(s, dtype=float)
        y = np.asarray(y, dtype=float)
        if s.ndim != 1 or s.shape != y.shape or s.size < 2:
            raise InputError(name, s.shape, "need matching 1-D tables of at least 2 points")
        if np.any(s <= 0) or np.any(np.diff(s) <= 0):
            raise InputError(name, _first_disorder(s), "table positions must be > 0 and strictly "
                             "ascending")
        if np.any(y <= 0) or not np.all(np.isfinite(y)):
            raise InputError("table values", y, "must be finite and > 0 for a log-log table")
        self.name = name
        self.s_min = float(s[0])
        self.s_max = float(s[-1])
        log_s, log_y = np.log(s), np.log(y)
        cuts = [0]
        for kink in sorted(float(k) for k in kinks):
            hit = np.flatnonzero(s == kink)
            if hit.size != 1:
                raise InputError("kinks", kink, "a kink must be a node of the table")
            if 0 < hit[0] < s.size - 1:  # an end node joins nothing
                cuts.append(int(hit[0]))
        cuts.append(s.size - 1)
        pieces = _pieces(log_s, log_y, cuts, pieces)
        self.pieces = pieces
        self.kind = "+".join(p.kind for p in pieces)
        self.kinks = tuple(float(s[c]) for c in cuts[1:-1])
        # the piecewise cubic in log-log form, evaluated directly (value and slope in one pass)
        self._breaks, self._inner, self._coef = _joined(pieces, log_s[-1])

    def __call__(self, s) -> tuple[np.ndarray, np.ndarray]:
        """Value and slope at positions inside the table.

        Parameters
        ----------
        s : float or array_like
            Positions [unit of the table's s].

        Returns
        -------
        y, dy_ds : numpy.ndarray

        Raises
        ------
        InputError
            For a position outside [s_min, s_max].
        """
        s, log_s = _inside(self, s)
        i = np.searchsorted(self._inner, log_s, side="right")
        u, du = _cubic(self._breaks, self._coef, i, log_s)
        y = np.exp(u)
        return y, y / s * du


def _joined(pieces, last: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pieces' splines as one piecewise cubic: (breaks, inner breaks, coefficients).

    Every piece's breakpoints but its last, then the table's last log position ``last``; a
    search of the inner ones (side "right") gives the interval, so a position at a join takes
    the piece on its right, and each interval the coefficients (4, n_intervals), highest power
    first, of its piece: the intervals, local variables and Horner sums of the pieces' own
    evaluation (``PiecewiseCubic``), value and slope in one pass.
    """
    if len(pieces) > 1:
        breaks = np.concatenate([np.asarray(p.x, dtype=float)[:-1] for p in pieces] + [[last]])
    else:
        breaks = np.asarray(pieces[0].x, dtype=float)
    coef = np.concatenate([np.asarray(p.c, dtype=float) for p in pieces], axis=1)
    return breaks, breaks[1:-1].copy(), coef


def _cubic(breaks: np.ndarray, coef: np.ndarray, i: np.ndarray,
           log_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A joined piecewise cubic (:func:`_joined`) and its slope at log_s, interval i of each.

    u = ((c3·t + c2)·t + c1)·t + c0 and du/dlog s = (3c3·t + 2c2)·t + c1 with t = log s minus
    the interval's breakpoint (Horner sums, value and slope in one pass); the coefficients are
    gathered with ``np.take`` (as ``coef[:, i]``, in half the time).
    """
    t = log_s - np.take(breaks, i)
    c3, c2, c1, c0 = np.take(coef, i, axis=1)
    return ((c3 * t + c2) * t + c1) * t + c0, (3.0 * c3 * t + 2.0 * c2) * t + c1


class SignedLogCurve:
    """Interpolant of a signed y(s) tabulated at ascending s > 0, as asinh(y/y_ref) vs log s.

    For a curve that changes sign (the squeeze damping of a side with free massless pads,
    which turns negative on a starved branch: a result, not an error) log y is not defined.
    u = asinh(y/y_ref) is log-like where |y| >> y_ref (u ≈ sign(y)·log(2|y|/y_ref), so the
    film-closing growth is interpolated as in :class:`LogLogCurve`) and linear through zero;
    y_ref = ``SIGNED_REFERENCE_FRACTION``·max|y| of the table (a stated choice of the
    interpolation, not of the physics: any y_ref reproduces the nodes). Same pieces and splines
    as :class:`LogLogCurve` (C² not-a-knot, PCHIP if not monotone, joined at kinks);
    dy/ds = y_ref·cosh(u)·(du/d log s)/s. Positions outside the table are refused.

    Parameters
    ----------
    s : numpy.ndarray
        Ascending positions > 0 (1-D, at least 2).
    y : numpy.ndarray
        Finite values of either sign, of the shape of ``s``.
    name : str
        Name of the position in error messages.
    kinks : sequence of float
        Nodes where the slope jumps (as :class:`LogLogCurve`).
    pieces : sequence of PiecewiseCubic, optional
        The pieces' splines of u(log s) as scipy built them for this table (as
        :class:`LogLogCurve`). None: built here by scipy.

    Attributes
    ----------
    pieces : tuple of PiecewiseCubic
        The splines of the pieces, u vs log s, in ascending position.
    """

    SIGNED_REFERENCE_FRACTION = 1e-3

    def __init__(self, s: np.ndarray, y: np.ndarray, name: str = "position_m", kinks=(),
                 pieces=None):
        s = np.asarray(s, dtype=float)
        y = np.asarray(y, dtype=float)
        if s.ndim != 1 or s.shape != y.shape or s.size < 2:
            raise InputError(name, s.shape, "need matching 1-D tables of at least 2 points")
        if np.any(s <= 0) or np.any(np.diff(s) <= 0):
            raise InputError(name, _first_disorder(s), "table positions must be > 0 and strictly "
                             "ascending")
        if not np.all(np.isfinite(y)) or not np.any(y != 0):
            raise InputError("table values", y, "must be finite and not all zero")
        self.name = name
        self.s_min = float(s[0])
        self.s_max = float(s[-1])
        self.y_ref = self.SIGNED_REFERENCE_FRACTION * float(np.max(np.abs(y)))
        log_s, u = np.log(s), np.arcsinh(y / self.y_ref)
        cuts = [0]
        for kink in sorted(float(k) for k in kinks):
            hit = np.flatnonzero(s == kink)
            if hit.size != 1:
                raise InputError("kinks", kink, "a kink must be a node of the table")
            if 0 < hit[0] < s.size - 1:
                cuts.append(int(hit[0]))
        cuts.append(s.size - 1)
        self.pieces = _pieces(log_s, u, cuts, pieces)
        self._breaks, self._inner, self._coef = _joined(self.pieces, log_s[-1])
        self.kinks = tuple(float(s[c]) for c in cuts[1:-1])
        self.kind = "signed:" + "+".join(p.kind for p in self.pieces)

    def __call__(self, s) -> tuple[np.ndarray, np.ndarray]:
        """Value and slope at positions inside the table.

        Parameters
        ----------
        s : float or array_like
            Positions [unit of the table's s].

        Returns
        -------
        y, dy_ds : numpy.ndarray

        Raises
        ------
        InputError
            For a position outside [s_min, s_max].
        """
        s, log_s = _inside(self, s)
        # the pieces joined (_joined: right of a kink, that piece), value and slope in one pass
        i = np.searchsorted(self._inner, log_s, side="right")
        u, du = _cubic(self._breaks, self._coef, i, log_s)
        y = self.y_ref * np.sinh(u)
        return y, self.y_ref * np.cosh(u) * du / s


def table_curve(s, y, name: str = "position_m", kinks=(), pieces=None):
    """The interpolant of a table: :class:`LogLogCurve` if every value is > 0 (the usual
    film curve), else :class:`SignedLogCurve`.

    Parameters
    ----------
    s, y : numpy.ndarray
        The table (ascending s > 0).
    name : str
        Name of the position in error messages.
    kinks : sequence of float
        Nodes where the slope jumps.
    pieces : sequence of PiecewiseCubic, optional
        Stored splines of this table (the ``pieces`` of the interpolant of the same class).

    Returns
    -------
    LogLogCurve or SignedLogCurve
    """
    if np.all(np.asarray(y, dtype=float) > 0):
        return LogLogCurve(s, y, name=name, kinks=kinks, pieces=pieces)
    return SignedLogCurve(s, y, name=name, kinks=kinks, pieces=pieces)


def _pieces(log_s: np.ndarray, v: np.ndarray, cuts: list, given) -> tuple:
    """The splines of the pieces between consecutive cuts (node indices): built by
    :func:`_piece`, or the given ones, checked to be splines of exactly these nodes (their
    breakpoints the pieces' log positions and their constant terms the values there, as
    scipy's are)."""
    spans = [(a, b + 1) for a, b in zip(cuts[:-1], cuts[1:])]
    if given is None:
        return tuple(_piece(log_s[a:b], v[a:b]) for a, b in spans)
    given = tuple(given)
    if len(given) != len(spans) or not all(
            isinstance(p, PiecewiseCubic) and p.x.shape == (b - a,) and p.c.shape == (4, b - a - 1)
            and np.array_equal(p.x, log_s[a:b]) and np.array_equal(p.c[3], v[a:b - 1])
            for p, (a, b) in zip(given, spans)):
        raise InputError("pieces", f"{len(given)} pieces for {len(spans)}",
                         "the given splines do not interpolate this table's nodes")
    return given


def _piece(log_s: np.ndarray, log_y: np.ndarray) -> PiecewiseCubic:
    """The spline of one smooth piece, built by scipy.interpolate: C² not-a-knot
    ``CubicSpline`` (>= 4 nodes) unless not monotone, else ``PchipInterpolator`` (linear for
    2 nodes); kept as its breakpoints and coefficients (``bearing/splines.py``)."""
    from scipy.interpolate import CubicSpline, PchipInterpolator  # only where tables are built

    spline = CubicSpline(log_s, log_y) if log_s.size >= 4 else PchipInterpolator(log_s, log_y)
    if not _monotone_like(spline, log_s, log_y):
        spline = PchipInterpolator(log_s, log_y)
    return from_scipy(spline)


def _monotone_like(spline, log_s: np.ndarray, log_y: np.ndarray) -> bool:
    """True if the spline's slope keeps the sign of the data's on a dense sample (or data flat)."""
    steps = np.sign(np.diff(log_y))
    if not (np.all(steps > 0) or np.all(steps < 0)):
        return True  # not monotone data: nothing to preserve
    dense = np.linspace(log_s[0], log_s[-1], 20 * log_s.size)
    return bool(np.all(np.sign(spline(dense, 1)) == steps[0]))


class LogLogBank:
    """Several LogLogCurve evaluated together: one search, one polynomial pass for all.

    Curve k at positions s[k] gives exactly what ``curves[k](s[k])`` gives (the same cubic in
    log-log form), in a handful of array operations whatever the number of curves: the
    breakpoints of curve k are shifted by k·SHIFT in one sorted key array, so a single
    searchsorted finds every curve's interval.

    Parameters
    ----------
    curves : sequence of LogLogCurve
        The curves, in the order of the rows of the positions.
    """

    SHIFT = 1e3  # larger than any range of log s: the shifted breakpoints never interleave

    def __init__(self, curves):
        curves = list(curves)
        if not curves:
            raise InputError("curves", curves, "at least one curve")
        keys, breaks, coef = [], [], []
        for k, c in enumerate(curves):
            if np.ptp(c._breaks) >= self.SHIFT:
                raise InputError(c.name, (c.s_min, c.s_max), "log-range too wide for a bank")
            keys.append(c._inner + k * self.SHIFT)
            breaks.append(c._breaks[:-1])
            coef.append(c._coef)
        self._keys = np.concatenate(keys)
        # the global search counts the inner breaks of the curves before k; curve k's
        # intervals start after theirs, one more per curve: offset k
        self._offset = np.arange(len(curves), dtype=np.intp)[:, None]
        self._breaks = np.concatenate(breaks)
        self._coef = np.concatenate(coef, axis=1)
        self._shift = (np.arange(len(curves)) * self.SHIFT)[:, None]
        self.s_min = np.array([c.s_min for c in curves])[:, None]
        self.s_max = np.array([c.s_max for c in curves])[:, None]
        self.curves = tuple(curves)

    def inside(self, s) -> bool:
        """True if every s[k] lies in curve k's table (to the curves' own slack)."""
        slack = 1e-12 * self.s_max
        return bool(np.all(s >= self.s_min - slack) and np.all(s <= self.s_max + slack))

    def __call__(self, s) -> tuple[np.ndarray, np.ndarray]:
        """Values and slopes, each of the shape of s, (n_curves, N).

        Parameters
        ----------
        s : numpy.ndarray
            Positions, row k for curve k, inside the tables (see :meth:`inside`).

        Returns
        -------
        y, dy_ds : numpy.ndarray
        """
        s = np.minimum(np.maximum(s, self.s_min), self.s_max)
        log_s = np.log(s)
        i = np.searchsorted(self._keys, log_s + self._shift, side="right") + self._offset
        u, du = _cubic(self._breaks, self._coef, i, log_s)
        y = np.exp(u)
        return y, y / s * du


def _inside(curve, s) -> tuple[np.ndarray, np.ndarray]:
    """Positions inside a table's [s_min, s_max] (round-off beyond an end taken as the end),
    and their logarithm.

    Parameters
    ----------
    curve : LogLogCurve or SignedLogCurve
        The table (its ``s_min``, ``s_max`` and ``name``).
    s : array_like
        Positions [unit of the table's s].

    Returns
    -------
    s, log_s : numpy.ndarray
        The positions, clamped to the table, and their logarithm.

    Raises
    ------
    InputError
        For a position outside [s_min, s_max].
    """
    s = np.asarray(s, dtype=float)
    slack = 1e-12 * curve.s_max
    if s.size and not (s.min() >= curve.s_min - slack and s.max() <= curve.s_max + slack):
        worst = float(s.min() if s.min() < curve.s_min - slack else s.max())
        where = "" if s.size == 1 else f" (the farthest of {s.size} positions)"
        raise InputError(curve.name, worst, f"outside the table [{curve.s_min!r}, "
                         f"{curve.s_max!r}]{where}")
    s = np.minimum(np.maximum(s, curve.s_min), curve.s_max)  # ufuncs: cheaper than np.clip
    return s, np.log(s)
