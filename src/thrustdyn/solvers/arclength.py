"""Pseudo-arclength continuation of a curve F(y) = 0, F: R^{m+1} → R^m (Keller 1977).

A small engine shared by the frequency response (y = (q, ω)), the fold curves (y = (q, ω, p))
and anything else that traces a one-dimensional solution set. Unknowns are scaled (z = y/s);
the tangent t solves [J; t_prev]·t = [0; 1] (the null vector of the augmented Jacobian, oriented
along the previous one); the corrector is Newton on [F(z); t·(z − z_pred)] = 0 with steps
shortened by a caller-supplied feasibility rule (films stay open); the step adapts to the Newton
iterations and to the angle between successive tangents. Sign changes of scalar monitors
between two points are located by Illinois regula falsi on the arclength.

The per-point path uses ``ndarray.dot`` for its vector products: the same BLAS call as ``@``
without matmul's dispatch (0.3 µs instead of 0.7 µs for a 16-vector; a point has dozens).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy.linalg import lapack

from thrustdyn.units import deg_to_rad


def solve(A: np.ndarray, b: np.ndarray, overwrite_a: bool = False) -> np.ndarray:
    """A⁻¹b by LAPACK dgesv (LU with partial pivoting) without numpy's per-call overhead.

    Parameters
    ----------
    A : numpy.ndarray
        Square matrix (k, k); a Fortran-ordered one is passed to LAPACK without a copy.
    b : numpy.ndarray
        Right-hand side (k,) or (k, r).
    overwrite_a : bool
        Let dgesv overwrite a Fortran-ordered A with its LU factors (no copy of A at all).

    Returns
    -------
    numpy.ndarray
        The solution x of A·x = b, shape of b.

    Raises
    ------
    numpy.linalg.LinAlgError
        If A is singular.
    """
    _, _, x, info = lapack.dgesv(A, b, overwrite_a=int(overwrite_a))
    if info != 0:
        raise np.linalg.LinAlgError(f"singular matrix (dgesv info {info})")
    return x


CORNER_TURN_RATIO = 0.8
"""Arclength.run with corner crossing on: a step whose tangent turns past max_angle_deg again
after the step from the same point was shortened, by more than this fraction of the turn the
longer step made, turns at a corner of the curve (a kink of the residual inside both steps),
not by its curvature: on a smooth curve the turn is proportional to the step (a halved step
keeps ~0.5 of it), at a corner it is the corner's angle whatever the step. Such a step is
accepted (its point is converged on the curve) up to CORNER_TURN_LIMIT·max_angle_deg; shortening
it further only repeats the rejection until the step no longer reaches the corner."""

CORNER_TURN_LIMIT = 2.0
"""Largest corner turn accepted that way, in units of max_angle_deg (a larger one is left to
the corner crossing, ArclengthOptions.corner_ds)."""

JUMP_SLOPE_RATIO = 1e3
"""Arclength.locate: a bracket whose secant slope (on the monitor's values at its ends) is this
many times the whole step's holds a jump of the monitor, not a zero (with JUMP_END_FRACTION)."""

JUMP_END_FRACTION = 0.1
"""Arclength.locate: a jump is recognised only while the monitor at both ends of the bracket
keeps more than this fraction of the smaller of its values at the step's two points (a zero
brings one end towards 0)."""


def hermite_point(z_a: np.ndarray, t_a: np.ndarray, z_b: np.ndarray, t_b: np.ndarray,
                  sigma: float) -> np.ndarray:
    """The cubic Hermite curve through z_a (σ = 0) and z_b (σ = 1) with the tangents h·t_a and
    h·t_b there (h = |z_b − z_a|, the chord as the segment's arclength), at σ.

    Parameters
    ----------
    z_a, t_a, z_b, t_b : numpy.ndarray
        Two points of a curve and their unit tangents (scaled unknowns).
    sigma : float
        The curve parameter: in [0, 1] interpolates, beyond 1 extrapolates.

    Returns
    -------
    numpy.ndarray
        p(σ); z_a + σ·(z_b − z_a) when the two points coincide.
    """
    d = z_b - z_a
    h = math.sqrt(d.dot(d))
    s2 = sigma * sigma
    s3 = s2 * sigma
    return ((2.0 * s3 - 3.0 * s2 + 1.0) * z_a + ((s3 - 2.0 * s2 + sigma) * h) * t_a
            + (3.0 * s2 - 2.0 * s3) * z_b + ((s3 - s2) * h) * t_b)


def hermite_start(z_prev: np.ndarray, t_prev: np.ndarray, z: np.ndarray, t: np.ndarray,
                  ds: float, z_before: np.ndarray | None = None) -> np.ndarray:
    """First Newton iterate of a step: the Hermite extrapolation of the last points
    (:func:`hermite_point`), projected onto the step's hyperplane t·(y − z_pred) = 0 through
    the tangent predictor z_pred = z + ds·t.

    The cubic through z_prev and z is evaluated at σ = 1 + ds/h (h = |z − z_prev|) and moved
    along t onto the hyperplane; with d = z − z_prev, a₀ = 2σ³ − 3σ² + 1 and
    b₁ = (σ³ − 2σ² + σ)·h that is

        p = z − a₀·d + b₁·t_prev + (ds + a₀·t·d − b₁·t·t_prev)·t

    (|t| = 1). Its distance from the curve is O(h³) against O(h²) for z_pred itself
    (Allgower & Georg 2003, §6.1: higher-order predictors), so a smooth branch's corrector
    needs one Newton step where the tangent predictor needs two; the hyperplane, hence the
    converged point, is the tangent predictor's.

    With the point before z_prev as well (``z_before``), the quartic that also passes
    through it: on the chord parameter x (z_before at −(h + h₂), h₂ = |z_prev − z_before|,
    z_prev at −h, z at 0, the tangents the derivatives at −h and 0), the Hermite basis
    polynomials at x = ds give

        p = z − (L_a + V_b)·d − L_a·d₂ + D_b·t_prev + β·t,   d₂ = z_prev − z_before,

    L_a = (x + h)²x²/(h₂²(h + h₂)²) (z_before's), V_b = ψ/ψ_b·(1 − ψ'_b/ψ_b·(x + h)) and
    D_b = ψ/ψ_b·(x + h) (z_prev's value and tangent), ψ = (x + h + h₂)x², ψ_b = h₂h²,
    ψ'_b = h² − 2h₂h, and β the hyperplane's (the weights of z's own value and tangent drop
    out: the values' weights sum to one, the component along t is the hyperplane's). Of the
    points that needed a second Newton step from the cubic, about a third (bench_hb's Duffing
    branch) to a half (its one-mass branch) need one from the quartic.

    Parameters
    ----------
    z_prev, t_prev : numpy.ndarray
        The point before the last and its unit tangent (scaled).
    z, t : numpy.ndarray
        The last point and its unit tangent (scaled).
    ds : float
        The step (scaled).
    z_before : numpy.ndarray, optional
        The point before z_prev (scaled), on the same smooth piece of the curve.

    Returns
    -------
    numpy.ndarray
        The start on the hyperplane (z_pred itself when the two points coincide).
    """
    d = z - z_prev
    h = math.sqrt(d.dot(d))
    if not h > 0.0:
        return z + ds * t
    if z_before is not None:
        d2 = z_prev - z_before
        h2 = math.sqrt(d2.dot(d2))
        if h2 > 0.0:
            x = ds
            xh = x + h
            la = (xh * x / (h2 * (h + h2))) ** 2
            psi = (xh + h2) * x * x / (h2 * h * h)
            db = psi * xh
            alpha = la + psi - (h * h - 2.0 * h2 * h) / (h2 * h * h) * db
            p = z - alpha * d
            p -= la * d2
            p += db * t_prev
            p += (ds + alpha * float(t.dot(d)) + la * float(t.dot(d2))
                  - db * float(t.dot(t_prev))) * t
            return p
    s = 1.0 + ds / h
    s2 = s * s
    a0 = (2.0 * s - 3.0) * s2 + 1.0
    b1 = ((s - 2.0) * s + 1.0) * s * h
    p = z - a0 * d
    p += b1 * t_prev
    p += (ds + a0 * float(t.dot(d)) - b1 * float(t.dot(t_prev))) * t
    return p


@dataclass
class ArclengthOptions:
    """Step control of the pseudo-arclength continuation (Allgower & Georg, *Introduction to
    Numerical Continuation Methods*, 2003, ch. 2), in the scaled unknowns.

    Attributes
    ----------
    ds, ds_min, ds_max : float
        Initial, smallest and largest arclength step (scaled units, dimensionless).
    max_points : int
        Largest number of accepted points.
    tol : float
        Newton tolerance on the dimensionless residual.
    max_iter : int
        Newton iterations per corrector.
    max_angle_deg : float
        Largest angle between consecutive tangents [deg]; a larger turn halves the step
        (with corner_ds set, a turn that does not shrink with the step is a corner's and is
        accepted up to CORNER_TURN_LIMIT times this: CORNER_TURN_RATIO).
    grow, shrink : float
        Step factors after an easy step / a rejected step.
    corner_ds : float or None
        Corner crossing of a piecewise-smooth curve (None: off). A residual with kinks (a
        contact or a dead band sampled by the AFT: the Jacobian jumps when a sample crosses a
        band edge) has a curve made of smooth pieces meeting at corners. When a step below
        corner_ds is rejected, the engine takes the tangent of the piece beyond the corner
        (the null vector of the Jacobian one step ahead) in either orientation and keeps the
        first that converges off the incoming piece; a corner that turns the curve back in the
        continuation direction (a fold at a kink) is then crossed instead of stalling at ds_min.
    """
    ds: float = 0.05
    ds_min: float = 1e-7
    ds_max: float = 0.3
    max_points: int = 2000
    tol: float = 1e-10
    """Newton tolerance on |F| (F is already dimensionless)."""
    max_iter: int = 8
    max_angle_deg: float = 12.0
    grow: float = 1.5
    shrink: float = 0.5
    corner_ds: float | None = None


@dataclass
class Branch:
    """The points accepted along one continuation run.

    Attributes
    ----------
    y : list of numpy.ndarray
        Accepted points, unscaled (the unknowns in their own units, e.g. [m] and [rad/s]).
    t : list of numpy.ndarray
        Unit tangents in the scaled space, one per point.
    iterations : list of int
        Newton iterations of each point.
    corners : list of int
        Points reached by crossing a corner (ArclengthOptions.corner_ds).
    rejected_turns : int
        Steps rejected on the tangent-angle limit.
    success : bool
        False when the run stopped before a bound (step below ds_min, no admissible step).
    message : str
        Why the run stopped.
    """

    y: list = field(default_factory=list)
    t: list = field(default_factory=list)
    iterations: list = field(default_factory=list)
    success: bool = True
    message: str = ""
    corners: list = field(default_factory=list)
    """Indices i of the points reached by a corner crossing (the corner lies between points
    i − 1 and i, within the step there)."""
    rejected_turns: int = 0
    """Steps rejected because the tangent turned more than max_angle_deg."""


class Arclength:
    """Pseudo-arclength continuation engine (predictor along the tangent, Newton corrector on
    [F; t·(z − z_pred)] = 0; Allgower & Georg 2003, ch. 2).

    Parameters
    ----------
    fun : callable
        ``fun(y) -> (F, J)``: dimensionless residual F, shape (m,), and its Jacobian J,
        shape (m, m+1), with respect to the m+1 unknowns y (e.g. HB coefficients and ω).
    scale : numpy.ndarray
        Scale of each unknown (m+1,) in its unit; the continuation works on z = y/scale.
    options : ArclengthOptions, optional
        Step control (default ``ArclengthOptions()``).
    step_limit : callable, optional
        ``(y, dy) -> α ∈ [0, 1]``: largest admissible fraction of a step (keeps films open).
    admissible : callable, optional
        ``y -> bool``, checked on every converged point (e.g. every film open).
    prescaled : bool
        True when fun returns J already multiplied by the column scales.
    """

    def __init__(self, fun: Callable, scale: np.ndarray, options: ArclengthOptions | None = None,
                 step_limit: Callable | None = None, admissible: Callable | None = None,
                 prescaled: bool = False):
        self.fun = fun
        self.prescaled = prescaled  # fun returns J already multiplied by the column scales
        self.scale = np.asarray(scale, dtype=float)
        self.opt = options or ArclengthOptions()
        self.step_limit = step_limit  # (y, dy) -> alpha in [0, 1]
        self.admissible = admissible  # y -> bool (e.g. every film open); checked on convergence
        self.n_fun = 0
        self._A = None  # the bordered matrix's buffer (_bordered)

    def _bordered(self, J: np.ndarray, row: np.ndarray) -> np.ndarray:
        """[J; row] in the engine's Fortran-ordered buffer: LAPACK's own layout, so that
        :func:`solve` factorises it in place (overwrite_a) instead of copying a C-ordered
        matrix first (the same numbers; 2 µs of a 16 × 16 system's 11 µs). The buffer is
        overwritten by each solve and refilled by each call."""
        A = self._A
        shape = (J.shape[0] + 1, J.shape[1])
        if A is None or A.shape != shape:
            A = self._A = np.empty(shape, order="F")
        A[:-1] = J
        A[-1] = row
        return A

    def _eval(self, z):
        self.n_fun += 1
        F, J = self.fun(z * self.scale)
        return (F, J) if self.prescaled else (F, J * self.scale[None, :])

    def tangent(self, z, t_prev, J=None):
        if J is None:
            _, J = self._eval(z)
        A = self._bordered(J, t_prev)
        rhs = np.zeros(A.shape[0])
        rhs[-1] = 1.0
        t = solve(A, rhs, overwrite_a=True)
        t /= math.sqrt(t.dot(t))
        return t if t.dot(t_prev) >= 0 else -t

    def correct(self, z_pred, t, constraint=None, start=None):
        """Newton from z_pred on [F; c·(z − z0)] with c = t (arclength) or a given hyperplane.

        constraint: (c, z0) replaces the arclength equation by c·(z − z0) = 0.
        start: the first iterate instead of z_pred (the hyperplane is unchanged, so is the
        point it converges to).
        Returns (ok, z, iterations, J at the solution).
        """
        c, z0 = (t, z_pred) if constraint is None else constraint
        z = z_pred.copy() if start is None else start
        step = None  # the last Newton step (with its sign reversed), for the small-step test
        tol = self.opt.tol
        c0 = float(c.dot(z0))  # the constraint c·(z − z0) as c·z − c·z0
        rhs = None
        scale = self.scale
        neg_scale = None if self.step_limit is None else -scale
        for it in range(self.opt.max_iter + 1):
            y = z * scale  # the unscaled point: the residual's, and the checks' at it
            self.n_fun += 1
            F, J = self.fun(y)
            if not self.prescaled:
                J = J * scale[None, :]
            g = float(c.dot(z)) - c0
            r = max(math.sqrt(F.dot(F)), abs(g))
            if not math.isfinite(r):
                return False, z, it, None
            if r <= tol or (r <= 1e3 * tol and step is not None
                            and math.sqrt(step.dot(step)) <= 1e-13 * max(1.0, math.sqrt(z.dot(z)))):
                if self.admissible is not None and not self.admissible(y):
                    return False, z, it, None
                return True, z, it, J
            if it == self.opt.max_iter:
                break
            if rhs is None:
                rhs = np.empty(J.shape[0] + 1)
            A = self._bordered(J, c)
            rhs[:-1] = F
            rhs[-1] = g
            try:
                step = solve(A, rhs, overwrite_a=True)
            except np.linalg.LinAlgError:
                return False, z, it, None
            if self.step_limit is not None:
                alpha = self.step_limit(y, step * neg_scale)  # the step −step, unscaled
                if alpha <= 0.0:
                    return False, z, it, None
                z = z - step if alpha == 1.0 else z - alpha * step
            else:
                z = z - step
        return False, z, self.opt.max_iter, None

    def run(self, y0: np.ndarray, t0: np.ndarray, bounds: dict[int, tuple[float, float]],
            on_point: Callable | None = None) -> Branch:
        """Trace from y0 (a solution) along t0 (scaled direction) until a bound is crossed.

        bounds: {component: (lo, hi)} in unscaled units; the last point is placed exactly on the
        bound that was crossed. on_point(y, t) may return a string to stop with failure.
        """
        o = self.opt
        z = np.asarray(y0, float) / self.scale
        t = self.tangent(z, np.asarray(t0, float) / np.linalg.norm(t0))
        br = Branch([z * self.scale], [t], [0])
        ds = o.ds
        ds_accepted = ds
        cos_max = np.cos(deg_to_rad(o.max_angle_deg))
        cos_corner = np.cos(deg_to_rad(CORNER_TURN_LIMIT * o.max_angle_deg))
        turn_rejected = None  # (ds, turn [rad]) of the last step rejected on its turn from z
        prev = None  # (z, t) of the point before z, reached by a regular step (hermite_start)
        before = None  # the point before prev, reached by a regular step as well
        while len(br.y) < o.max_points:
            z_pred = z + ds * t
            ok, z_new, it, J = False, None, 0, None
            if prev is not None:
                start = hermite_start(prev[0], prev[1], z, t, ds, before)
                ok, z_new, it, J = self.correct(z_pred, t, start=start)
            if not ok:
                ok, z_new, it, J = self.correct(z_pred, t)
            t_new = None
            if ok:
                t_new = self.tangent(z_new, t, J)
                cos_turn = float(t_new.dot(t))
                if cos_turn < cos_max and ds > o.ds_min * 4:
                    turn = float(np.arccos(np.clip(cos_turn, -1.0, 1.0)))
                    if not (o.corner_ds is not None and turn_rejected is not None
                            and ds < turn_rejected[0] and cos_turn >= cos_corner
                            and turn > CORNER_TURN_RATIO * turn_rejected[1]):
                        ok = False
                        turn_rejected = (ds, turn)
                        br.rejected_turns += 1
            crossed_corner = None
            if not ok and o.corner_ds is not None and ds <= o.corner_ds:
                crossed_corner = self.cross_corner(z, t, ds)
                if crossed_corner is not None:
                    ok, z_new, it, t_new = True, *crossed_corner
                    crossed_corner = True
                    br.corners.append(len(br.y))
                    ds = ds_accepted  # the corner, not the curve, forced the small steps
            if not ok:
                ds *= o.shrink
                if ds < o.ds_min:
                    br.success = False
                    y = z * self.scale
                    br.message = "continuation step below ds_min at y[bounded] = " + ", ".join(
                        f"{y[k]:.6g}" for k in bounds)
                    return br
                continue
            y_new = z_new * self.scale
            crossed = [(k, lo if y_new[k] < lo else hi) for k, (lo, hi) in bounds.items()
                       if y_new[k] < lo or y_new[k] > hi]
            if crossed:
                k, b = crossed[0]
                c = np.zeros_like(z)
                c[k] = 1.0
                zb = z.copy()
                zb[k] = b / self.scale[k]
                w = (zb[k] - z[k]) / (z_new[k] - z[k])
                ok_b, z_b, it_b, J_b = self.correct(z + w * (z_new - z), t, constraint=(c, zb))
                if ok_b:
                    tb = self.tangent(z_b, t, J_b)
                    br.y.append(z_b * self.scale)
                    br.t.append(tb)
                    br.iterations.append(it_b)
                    return br
                ds *= o.shrink
                if ds < o.ds_min:
                    br.success = False
                    br.message = "could not place the last point on the bound"
                    return br
                continue
            br.y.append(y_new)
            br.t.append(t_new)
            br.iterations.append(it)
            if on_point is not None:
                msg = on_point(y_new, t_new)
                if msg:
                    br.success = False
                    br.message = msg
                    return br
            if crossed_corner is True:
                prev = before = None
            else:
                before = None if prev is None else prev[0]
                prev = (z, t)
            z, t = z_new, t_new
            ds_accepted = ds
            turn_rejected = None
            if it <= 3:
                ds = min(ds * o.grow, o.ds_max)
            elif it >= 6:
                ds = max(ds * 0.7, o.ds_min)
        br.success = False
        br.message = f"max_points = {o.max_points} reached before the bound"
        return br

    def cross_corner(self, z, t, ds):
        """The first point past a corner of the curve at z (ArclengthOptions.corner_ds).

        The tangent d of the piece beyond the corner is the null vector of the Jacobian at
        z + ds·t (one step ahead, past the kink). Both orientations ±d are tried: the
        corrector from z + ds·d on the hyperplane normal to d; a point is kept when its own
        tangent leaves the incoming direction t (|t_new·t| below cos of the largest turn) and
        it lies ahead along d.

        Parameters
        ----------
        z, t : numpy.ndarray
            Last point and its unit tangent (scaled).
        ds : float
            Step (scaled).

        Returns
        -------
        tuple or None
            (z_new, iterations, t_new), t_new oriented along the orientation kept; None when no
            orientation gives such a point.
        """
        _, J_ahead = self._eval(z + ds * t)
        try:
            d = self.tangent(z, t, J_ahead)
        except np.linalg.LinAlgError:
            return None
        cos_max = np.cos(deg_to_rad(self.opt.max_angle_deg))
        for sign in (1.0, -1.0):
            ok, z_new, it, J = self.correct(z + ds * sign * d, sign * d)
            if not ok or (z_new - z) @ (sign * d) <= 0:
                continue
            try:
                t_new = self.tangent(z_new, sign * d, J)
            except np.linalg.LinAlgError:
                continue
            if abs(t_new @ t) < cos_max:
                return z_new, it, t_new
        return None

    def point_at(self, y_a, t_a, s, toward=None):
        """The curve point at pseudo-arclength s from y_a along t_a, and its tangent.

        toward: (y_b, t_b), a later point of the curve and its tangent, with s between 0 and
        t_a·(z_b − z_a): Newton starts from the cubic Hermite interpolation of the two
        (:func:`hermite_point`) on the hyperplane, and from z_a + s·t_a if that fails (the
        same point either way).
        """
        z_a = np.asarray(y_a, float) / self.scale
        z_pred = z_a + s * t_a
        ok = False
        if toward is not None:
            z_b = np.asarray(toward[0], float) / self.scale
            span = float(t_a @ (z_b - z_a))
            if span != 0.0:
                p = hermite_point(z_a, t_a, z_b, toward[1], s / span)
                p += (t_a @ (z_pred - p)) * t_a
                ok, z, _, J = self.correct(z_pred, t_a, start=p)
        if not ok:
            ok, z, _, J = self.correct(z_pred, t_a)
        if not ok:
            return None, None
        return z * self.scale, self.tangent(z, t_a, J)

    def locate(self, y_a, t_a, y_b, t_b, monitor: Callable, tol: float = 1e-12, max_iter: int = 40,
               ends: tuple[float, float] | None = None):
        """Zero of monitor(y, t) between two consecutive points with opposite signs.

        ends: monitor(y_a, t_a) and monitor(y_b, t_b) when the caller has them already (the
        same numbers; not evaluated again).

        Illinois regula falsi on s ∈ (0, s_b), s_b = t_a·(z_b − z_a). Returns (y, t), or None
        when no sign change brackets a zero, the monitor jumps across the bracket instead of
        passing through zero, or the iteration does not converge (callers report that; an
        unconverged estimate is never returned as a located point).

        A monitor that changes sign by a jump (a tangent component at a corner of a
        piecewise-smooth curve: an AFT sample crossing a kink of the law) has no zero to
        converge to; the bracket then shrinks onto the jump while the monitor's values at its
        ends do not. It is recognised once the secant slope of the bracket, on the monitor's
        true values, exceeds JUMP_SLOPE_RATIO times that of the whole step while both ends
        keep more than JUMP_END_FRACTION of the smaller end value of the step: a monitor with
        a bounded derivative would need that derivative near its zero to be so many times its
        mean over the step, and values near the zero (at its noise floor) never count.
        """
        z_a, z_b = np.asarray(y_a) / self.scale, np.asarray(y_b) / self.scale
        s_lo, s_hi = 0.0, float(t_a @ (z_b - z_a))
        h_lo, h_hi = (monitor(y_a, t_a), monitor(y_b, t_b)) if ends is None else ends
        if h_lo * h_hi > 0:
            return None
        true_lo, true_hi = h_lo, h_hi  # the ends' own values (Illinois down-weights h_lo)
        slope_step = abs(h_hi - h_lo) / abs(s_hi) if s_hi != 0 else np.inf
        floor = JUMP_END_FRACTION * min(abs(h_lo), abs(h_hi))
        for _ in range(max_iter):
            width = abs(s_hi - s_lo)
            if (width > 0 and min(abs(true_lo), abs(true_hi)) > floor
                    and abs(true_hi - true_lo) > JUMP_SLOPE_RATIO * slope_step * width):
                return None  # a jump of the monitor, not a zero
            s = s_hi - h_hi * (s_hi - s_lo) / (h_hi - h_lo) if h_hi != h_lo else 0.5 * (s_lo + s_hi)
            if not (min(s_lo, s_hi) < s < max(s_lo, s_hi)):
                s = 0.5 * (s_lo + s_hi)
            y, t = self.point_at(y_a, t_a, s, toward=(y_b, t_b))
            if y is None:
                return None
            h = monitor(y, t)
            if abs(h) <= tol or abs(s_hi - s_lo) <= 1e-15 * max(1.0, abs(s_hi)):
                return y, t
            if h * h_hi < 0:
                s_lo, h_lo, true_lo = s_hi, h_hi, true_hi
            else:
                h_lo *= 0.5  # Illinois: the retained end is down-weighted
            s_hi, h_hi, true_hi = s, h, h
        return None
