"""Static equilibria of the collar on a bearing's force law.

The bearing carries a net static load L [N] (positive when the direct side carries it, i.e. an
external thrust pushing the collar towards the direct pads) at the position where F(x) = L.
F is strictly decreasing, so the root is unique and bracketed by the table; a load beyond
F(x_min) (or below F(x_max)) needs a film thinner than the table's smallest one: FilmClosureError.
With a directed supply a side's film ends at its starved branch's fold and F jumps there by
that side's load (``bearing/curves.py``): a load inside the jump has no static position, and
a zero load inside a dead band has a set of them (the band), not a point: both are InputError
naming the band or the jump (the static state there is not one position).

The root is found by Newton's method on F(x) − L with the interpolant's own slope dF/dx,
safeguarded by the bracket (a step leaving it, or a slope of the wrong sign, bisects instead),
so it converges wherever F is monotone, jumps included (it closes on the jump).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError
from thrustdyn.units import m_to_um


@dataclasses.dataclass(frozen=True)
class EquilibriumPoint:
    """Collar position carrying a static load, with the linearised coefficients there.

    Attributes
    ----------
    x_m : float
        Collar position from the direct side [m].
    load_N : float
        Net static load F(x) [N] (> 0 carried by the direct side).
    stiffness_N_m : float
        k = −dF/dx [N/m].
    damping_N_s_m : float
        C(x) [N·s/m].
    direct_load_N, reverse_load_N : float
        Loads of the two sides [N].
    direct_film_m, reverse_film_m : float
        Pivot films of the two sides [m].
    clearance_m : float
        Total float cl [m].
    """

    x_m: float
    load_N: float
    stiffness_N_m: float
    damping_N_s_m: float
    direct_load_N: float
    reverse_load_N: float
    direct_film_m: float
    reverse_film_m: float
    clearance_m: float

    @property
    def x_um(self) -> float:
        """Collar position [µm]."""
        return m_to_um(self.x_m)


def equilibrium_position(curves, load_N: float, *, xtol_m: float | None = None) -> EquilibriumPoint:
    """Position where the net film force equals the static load, F(x) = load_N (safeguarded
    Newton, module docstring).

    Parameters
    ----------
    curves : BearingCurves
        The bearing's force law.
    load_N : float
        Net static load [N]; > 0 is carried by the direct side.
    xtol_m : float, optional
        Tolerance on x [m]; default 1e-12·cl.

    Returns
    -------
    EquilibriumPoint

    Raises
    ------
    InputError
        For a non-finite load.
    FilmClosureError
        If the load exceeds what the table's thinnest film of either side carries.
    """
    load = float(load_N)
    if not np.isfinite(load):
        raise InputError("load_N", load_N, "must be finite")
    lo, hi = curves.x_min_m, curves.x_max_m
    f_lo = float(curves.force(lo)[0])
    f_hi = float(curves.force(hi)[0])
    if load > f_lo:
        raise FilmClosureError("load_N", load, limit=f_lo, detail=(
            f"the direct side carries at most {f_lo:.6g} N down to the table's smallest position "
            f"x = {lo:.6g} m"))
    if load < f_hi:
        raise FilmClosureError("load_N", load, limit=f_hi, detail=(
            f"the reverse side carries at most {-f_hi:.6g} N up to the table's largest position "
            f"x = {hi:.6g} m"))
    band = getattr(curves, "dead_band_m", None)
    if band is not None and load == 0.0:
        raise InputError("load_N", load, (
            f"the collar floats in a dead band {m_to_um(band[0]):.4g} µm < x < "
            f"{m_to_um(band[1]):.4g} µm where neither side carries a film (F = 0): the static "
            "state is that band, not a position"))
    tol = xtol_m if xtol_m is not None else 1e-12 * curves.clearance_m
    if load == f_lo:
        x = lo
    elif load == f_hi:
        x = hi
    else:
        x = _decreasing_root(curves.force, load, lo, hi, xtol=tol, rtol=1e-14, max_iter=200)
    f, dF = curves.force(x)
    if abs(float(f) - load) > 1e-6 * max(abs(load), abs(f_lo), abs(f_hi)):  # inside a jump
        raise InputError("load_N", load, (
            f"the force law jumps at x = {m_to_um(x):.4g} µm (a starved side's film ends at its "
            f"fold, F from {float(curves.force(x)[0]):.4g} N) and no position carries this load"))
    c, _ = curves.damping(x)
    w_d, w_r = curves.side_load(x)
    return EquilibriumPoint(
        x_m=float(x), load_N=load, stiffness_N_m=float(-dF), damping_N_s_m=float(c),
        direct_load_N=float(w_d), reverse_load_N=float(w_r),
        direct_film_m=_film(curves, "direct", x), reverse_film_m=_film(curves, "reverse",
                                                                         curves.clearance_m - x),
        clearance_m=float(curves.clearance_m),
    )


def _decreasing_root(force, load: float, lo: float, hi: float, *, xtol: float, rtol: float,
                     max_iter: int) -> float:
    """x in (lo, hi) where force(x)[0] = load, force decreasing with force(lo) > load >
    force(hi): Newton steps with the slope force(x)[1], a bisection wherever a step would
    leave the bracket or the slope is not negative; stops when a step or the bracket is below
    xtol + rtol·|x| (or the residual is zero)."""
    a, b = lo, hi  # force(a) > load > force(b) throughout
    x = 0.5 * (a + b)
    for _ in range(max_iter):
        f, df = force(x)
        g, dg = float(f) - load, float(df)
        if g == 0.0:
            return x
        if g > 0.0:
            a = x
        else:
            b = x
        tol = xtol + rtol * abs(x)
        step = -g / dg if dg < 0.0 else np.inf
        x_new = x + step
        if not a < x_new < b:
            x_new = 0.5 * (a + b)
        if abs(x_new - x) <= tol or b - a <= tol:
            return x_new
        x = x_new
    raise ConvergenceError("equilibrium position (safeguarded Newton)", b - a, tol, max_iter,
                           detail=f"bracket [{a!r}, {b!r}] m, force residual {abs(g):.3e} N")


def zero_load_equilibrium(curves) -> EquilibriumPoint:
    """Position where both sides balance, F(x) = 0.

    Parameters
    ----------
    curves : BearingCurves

    Returns
    -------
    EquilibriumPoint
    """
    return equilibrium_position(curves, 0.0)


def _film(curves, side: str, position_m: float) -> float:
    """Film at the pivot of a side at its position (they differ by the pivot deflection)."""
    table = getattr(curves, side, None)
    if table is None or (getattr(table, "dry_beyond", False) and position_m > table.position_m[-1]):
        return float(position_m)  # no film there: the pivot carries nothing, the film is the gap
    return float(table.film_curve(position_m)[0])
