"""Pad pivot compliance in series with the oil film of each pad.

A pad rests on its pivot; the pivot (and its seat) compresses by δ(W) under the pad load W, so
the pad retreats from the collar. With the collar at a distance s from the undeformed pad
position, the film at the pivot is h = s + δ(W(h)): the side's load curve W(h) seen through
the pivot is the rigid-pad curve shifted by the pivot deflection at the same load,
s(W) = h(W) − δ(W/N_pads), and the stiffnesses add in series, 1/k = 1/k_film + 1/k_pivot.

Models (per pad, SI):

- RigidPivot: δ = 0 (the paper's assumption, and the default of every parameter set).
- LinearPivot: δ = W/k_p.
- HertzPivot: sphere of radius R on a flat seat (Johnson, Contact Mechanics, §4.2):
  W = (4/3)·E*·√R·δ^(3/2), so δ = (9W²/(16·R·E*²))^(1/3), k = dW/dδ = (6·W·R·E*²)^(1/3),
  with 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from thrustdyn.errors import ConvergenceError, InputError, input_error_from_validation
from thrustdyn.units import gpa_to_pa, mm_to_m


@runtime_checkable
class PivotModel(Protocol):
    """Compliance of one pad's pivot: deflection and tangent stiffness versus pad load.

    A structural protocol (``isinstance`` checks the two methods); implementations define
    their own constructor.

    Parameters
    ----------
    pad_load_N : array_like
        Argument of both methods: pad loads W >= 0 [N].

    Returns
    -------
    array_like
        ``deflection_m``: pivot deflection δ(W) [m]; ``stiffness_N_m``: tangent stiffness
        dW/dδ [N/m].
    """

    def deflection_m(self, pad_load_N):
        """Pivot deflection δ(W) [m] at pad loads W [N] (array_like, >= 0)."""
        ...

    def stiffness_N_m(self, pad_load_N):
        """Tangent stiffness dW/dδ [N/m] at pad loads W [N] (array_like, >= 0)."""
        ...


def _loads(pad_load_N) -> np.ndarray:
    load = np.asarray(pad_load_N, dtype=float)
    if np.any(load < 0) or not np.all(np.isfinite(load)):
        raise InputError("pad_load_N", pad_load_N, "pad loads must be finite and >= 0")
    return load


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class RigidPivot(_Strict):
    """Rigid pivot: δ = 0, infinite stiffness (the paper's assumption).

    Parameters
    ----------
    kind : str
        "rigid".
    """

    kind: str = Field("rigid", pattern="^rigid$")

    def deflection_m(self, pad_load_N):
        """δ = 0.

        Parameters
        ----------
        pad_load_N : array_like
            Pad loads W [N], >= 0.

        Returns
        -------
        numpy.ndarray
            Zeros [m].
        """
        return np.zeros_like(_loads(pad_load_N))

    def stiffness_N_m(self, pad_load_N):
        """k = ∞.

        Parameters
        ----------
        pad_load_N : array_like
            Pad loads W [N], >= 0.

        Returns
        -------
        numpy.ndarray
            inf [N/m].
        """
        return np.full_like(_loads(pad_load_N), np.inf)


class LinearPivot(_Strict):
    """Linear pivot: δ = W/k_p, constant stiffness k_p per pad.

    Parameters
    ----------
    kind : str
        "linear".
    pad_stiffness_N_m : float
        k_p [N/m], > 0.
    """

    kind: str = Field("linear", pattern="^linear$")
    pad_stiffness_N_m: float = Field(gt=0, description="Per-pad pivot stiffness k_p [N/m]")

    def deflection_m(self, pad_load_N):
        """δ = W/k_p.

        Parameters
        ----------
        pad_load_N : array_like
            Pad loads W [N], >= 0.

        Returns
        -------
        numpy.ndarray
            δ [m].
        """
        return _loads(pad_load_N) / self.pad_stiffness_N_m

    def stiffness_N_m(self, pad_load_N):
        """k = k_p.

        Parameters
        ----------
        pad_load_N : array_like
            Pad loads W [N], >= 0.

        Returns
        -------
        numpy.ndarray
            k [N/m].
        """
        return np.full_like(_loads(pad_load_N), self.pad_stiffness_N_m)


class HertzPivot(_Strict):
    """Spherical pivot of radius R on a flat seat: Hertz point contact (Johnson, Contact Mechanics,
    §4.2), W = (4/3)·E*·√R·δ^(3/2).

    Parameters
    ----------
    kind : str
        "hertz".
    radius_mm : float
        Sphere radius R [mm].
    pivot_modulus_GPa, seat_modulus_GPa : float
        Young's moduli E1, E2 [GPa].
    pivot_poisson, seat_poisson : float
        Poisson ratios ν1, ν2 [-].
    """

    kind: str = Field("hertz", pattern="^hertz$")
    radius_mm: float = Field(gt=0, description="Pivot sphere radius R [mm]")
    pivot_modulus_GPa: float = Field(210.0, gt=0, description="Young's modulus of the pivot [GPa]")
    pivot_poisson: float = Field(0.3, ge=0, lt=0.5)
    seat_modulus_GPa: float = Field(210.0, gt=0, description="Young's modulus of the seat [GPa]")
    seat_poisson: float = Field(0.3, ge=0, lt=0.5)

    @property
    def contact_modulus_Pa(self) -> float:
        """E* = 1/[(1 − ν1²)/E1 + (1 − ν2²)/E2] [Pa]."""
        e1, e2 = gpa_to_pa(self.pivot_modulus_GPa), gpa_to_pa(self.seat_modulus_GPa)
        return 1.0 / ((1 - self.pivot_poisson**2) / e1 + (1 - self.seat_poisson**2) / e2)

    def deflection_m(self, pad_load_N):
        """δ = (9W²/(16·R·E*²))^(1/3).

        Parameters
        ----------
        pad_load_N : array_like
            Pad loads W [N], >= 0.

        Returns
        -------
        numpy.ndarray
            δ [m].
        """
        w = _loads(pad_load_N)
        r = mm_to_m(self.radius_mm)
        return np.cbrt(9.0 * w**2 / (16.0 * r * self.contact_modulus_Pa**2))

    def stiffness_N_m(self, pad_load_N):
        """k = dW/dδ = (6·W·R·E*²)^(1/3) (zero at zero load).

        Parameters
        ----------
        pad_load_N : array_like
            Pad loads W [N], >= 0.

        Returns
        -------
        numpy.ndarray
            k [N/m].
        """
        w = _loads(pad_load_N)
        r = mm_to_m(self.radius_mm)
        return np.cbrt(6.0 * w * r * self.contact_modulus_Pa**2)


def make_pivot(spec: dict | None) -> PivotModel:
    """Pivot model from a plain dict, as in a case file.

    Parameters
    ----------
    spec : dict or pivot model or None
        ``{"kind": "rigid" | "linear" | "hertz", ...}`` with the fields of that model; a model is
        returned as it is; None gives a rigid pivot.

    Returns
    -------
    RigidPivot, LinearPivot or HertzPivot

    Raises
    ------
    InputError
        For an unknown kind or a bad field (named ``pivot.<field>``).
    """
    if spec is None:
        return RigidPivot()
    if isinstance(spec, (RigidPivot, LinearPivot, HertzPivot)):
        return spec
    kind = spec.get("kind", "rigid") if isinstance(spec, dict) else spec
    classes = {"rigid": RigidPivot, "linear": LinearPivot, "hertz": HertzPivot}
    if kind not in classes:
        raise InputError("pivot.kind", kind, f"must be one of {sorted(classes)}")
    try:
        return classes[kind].model_validate(spec)
    except ValidationError as error:
        raise input_error_from_validation(error, "pivot") from None


def series_stiffness(*stiffnesses):
    """Stiffness of springs in series, 1/k = Σ 1/k_i (an infinite one is rigid, a zero one makes
    the series zero).

    Parameters
    ----------
    *stiffnesses : array_like
        k_i [N/m], broadcast together.

    Returns
    -------
    numpy.ndarray
        k [N/m].
    """
    k = np.array(np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in stiffnesses]))
    with np.errstate(divide="ignore"):
        compliance = np.sum(np.where(np.isinf(k), 0.0, 1.0 / k), axis=0)
    with np.errstate(divide="ignore"):
        return np.where(compliance == 0.0, np.inf, 1.0 / compliance)


def pivot_shifted_gap(film_m, side_load_N, n_pads: int, pivot: PivotModel):
    """Collar-to-undeformed-pad distance s = h − δ(W/N_pads).

    Parameters
    ----------
    film_m : array_like
        Pivot film h [m].
    side_load_N : array_like
        Load of the side W [N].
    n_pads : int
        Pads of the side (>= 1).
    pivot : PivotModel
        The pivot compliance.

    Returns
    -------
    numpy.ndarray
        s [m].
    """
    if n_pads < 1:
        raise InputError("n_pads", n_pads, "must be >= 1")
    return np.asarray(film_m, dtype=float) - pivot.deflection_m(np.asarray(side_load_N) / n_pads)


class PivotedSide:
    """One bearing side seen through its pivots: W(s), C(s) from the rigid-pad W(h), C(h).

    The film h at a gap s solves h − δ(W(h)/N) = s (Newton, monotone: dh/ds = k_p/(k_p + k_f)
    ∈ (0, 1]). W(s) = W(h(s)), dW/ds = k_f·k_p/(k_f + k_p) (series). The squeeze damping through
    the series pivot is the low-frequency limit of Z = k_p·(k_f + iωC)/(k_p + k_f + iωC):
    C_eff = C·(dh/ds)² (first order in ω).

    Parameters
    ----------
    side_force : callable
        h -> (W [N], dW/dh [N/m]) of the whole side.
    side_damping : callable
        h -> (C [N·s/m], dC/dh [N·s/m²]) of the whole side.
    n_pads : int
        Pads of the side.
    pivot : PivotModel
        Compliance of one pad's pivot.
    tolerance_m : float
        Newton tolerance on h [m].
    max_iterations : int
        Newton iterations allowed.
    film_range_m : (float, float), optional
        (h_min, h_max) [m] where side_force is defined (a table); None: any h > 0.
    """

    def __init__(self, side_force, side_damping, n_pads: int, pivot: PivotModel,
                 tolerance_m: float = 1e-13, max_iterations: int = 60,
                 film_range_m: tuple[float, float] | None = None):
        self.side_force = side_force
        self.side_damping = side_damping
        self.n_pads = int(n_pads)
        self.pivot = pivot
        self.tolerance_m = tolerance_m
        self.max_iterations = max_iterations
        self.film_range_m = film_range_m
        """(h_min, h_max) [m] where side_force is defined (a table), or None (any h > 0)."""

    def gap_range_m(self) -> tuple[float, float]:
        """The gaps whose film lies in film_range_m (s(h) is increasing).

        Returns
        -------
        s_min, s_max : float
            [m].

        Raises
        ------
        InputError
            If the side has no film range.
        """
        if self.film_range_m is None:
            raise InputError("film_range_m", None, "the side has no film range to map")
        h = np.asarray(self.film_range_m, dtype=float)
        w, _ = self.side_force(h)
        s = pivot_shifted_gap(h, w, self.n_pads, self.pivot)
        return float(s[0]), float(s[1])

    def film_m(self, gap_m) -> tuple[np.ndarray, np.ndarray]:
        """Film at given gaps and its slope.

        Parameters
        ----------
        gap_m : array_like
            Gaps s [m].

        Returns
        -------
        h, dh_ds : numpy.ndarray
            h [m] and dh/ds [-].

        Raises
        ------
        InputError
            If the film of a gap lies outside the side's table.
        ConvergenceError
            If Newton does not converge.
        """
        s = np.asarray(gap_m, dtype=float)
        h = s.copy()
        if isinstance(self.pivot, RigidPivot):
            return h, np.ones_like(h)
        lo, hi = self.film_range_m if self.film_range_m is not None else (0.0, np.inf)
        h = np.clip(h, lo, hi)  # h ≥ s; iterates kept where the side's law is defined
        for iteration in range(self.max_iterations):
            w, dw = self.side_force(h)
            r = h - self.pivot.deflection_m(w / self.n_pads) - s
            kp = self.pivot.stiffness_N_m(w / self.n_pads) * self.n_pads
            with np.errstate(divide="ignore"):
                dr = 1.0 + np.where(np.isinf(kp), 0.0, -dw / kp)  # dW/dh < 0 for a film
            step = r / dr
            h_new = h - step
            h = np.clip(np.where(h_new > 0, h_new, 0.5 * h), lo, hi)  # never close the film
            if np.max(np.abs(step)) < self.tolerance_m:
                break
        else:
            stuck = (h <= lo) | (h >= hi)
            if np.any(stuck & (np.abs(step) >= self.tolerance_m)):
                raise InputError("gap_m", s, "its film lies outside the side's table "
                                 f"[{lo:.6g}, {hi:.6g}] m (see gap_range_m)")
            raise ConvergenceError("pivoted side film", float(np.max(np.abs(step))),
                                   self.tolerance_m, self.max_iterations)
        w, dw = self.side_force(h)
        kp = self.pivot.stiffness_N_m(w / self.n_pads) * self.n_pads
        kf = -dw
        with np.errstate(divide="ignore", invalid="ignore"):
            dh_ds = np.where(np.isinf(kp), 1.0, kp / (kp + kf))
        return h, dh_ds

    def force(self, gap_m):
        """Load of the side seen through the pivots.

        Parameters
        ----------
        gap_m : array_like
            Gaps s [m].

        Returns
        -------
        w, dw_ds : numpy.ndarray
            W(s) [N] and dW/ds [N/m].
        """
        h, dh_ds = self.film_m(gap_m)
        w, dw = self.side_force(h)
        return w, dw * dh_ds

    KINK_SIDE_OFFSET = 1e-9
    """Relative offset of the film h_k(1 ± ε) at which :meth:`gap_kinks` reads the side's
    one-sided slopes dW/dh at a kink (the slopes of its pieces there, to O(ε))."""

    def film_kinks_m(self) -> tuple[float, ...]:
        """The films where the side's curves are joined (their ``kinks``: a starved side's
        onset of starvation), inside the side's film range [m], increasing."""
        out = {float(h) for curve in (self.side_force, self.side_damping)
               for h in getattr(curve, "kinks", ())}
        if self.film_range_m is not None:
            lo, hi = self.film_range_m
            out = {h for h in out if lo < h < hi}
        return tuple(sorted(out))

    def gap_kinks(self) -> tuple[tuple[float, float], ...]:
        """Where the side's kinks lie in its gap, and the jump of its damping there.

        A kink of W(h) at h_k (W continuous, dW/dh jumping) is at the gap
        s_k = h_k − δ(W(h_k)/N) (:func:`pivot_shifted_gap`); W(s) stays continuous there, its
        slope dW/ds = k_f·k_p/(k_f + k_p) jumps with k_f = −dW/dh. The squeeze damping
        C_eff = C(h)·(dh/ds)², dh/ds = k_p/(k_p + k_f), jumps too unless the pivot is rigid:

            ΔC_eff = C(h_k)·[(dh/ds)²(h_k⁺) − (dh/ds)²(h_k⁻)]

        (crossing s upwards; the one-sided k_f read at h_k(1 ± KINK_SIDE_OFFSET)).

        Returns
        -------
        tuple of (float, float)
            (s_k [m], ΔC_eff [N·s/m]) by increasing s_k; ΔC_eff = 0 for a rigid pivot.
        """
        out = []
        for h in self.film_kinks_m():
            w, _ = self.side_force(np.array([h]))
            s_k = float(pivot_shifted_gap(np.array([h]), w, self.n_pads, self.pivot)[0])
            if isinstance(self.pivot, RigidPivot):
                out.append((s_k, 0.0))
                continue
            c, _ = self.side_damping(np.array([h]))
            kp = float(np.asarray(self.pivot.stiffness_N_m(w / self.n_pads))[0]) * self.n_pads
            sides = h * (1.0 + self.KINK_SIDE_OFFSET * np.array([-1.0, 1.0]))
            kf = -self.side_force(sides)[1]
            dh_ds = kp / (kp + kf)
            out.append((s_k, float(c[0] * (dh_ds[1] ** 2 - dh_ds[0] ** 2))))
        return tuple(sorted(out))

    def _damping_value(self, gap_m):
        h, dh_ds = self.film_m(gap_m)
        c, dc = self.side_damping(h)
        return c * dh_ds**2, dc * dh_ds**3

    def damping(self, gap_m):
        """Effective squeeze damping C_eff(s) = C(h)·(dh/ds)² and its slope.

        With a rigid pivot both are exact; otherwise dC_eff/ds also needs d²W/dh², which the side
        curve does not give, so it is a central difference in s (relative error ~1e-8; it only enters
        the Jacobian of the damping force, not the force).

        Parameters
        ----------
        gap_m : array_like
            Gaps s [m].

        Returns
        -------
        c, dc_ds : numpy.ndarray
            [N·s/m] and [N·s/m²].
        """
        c, dc_rigid_part = self._damping_value(gap_m)
        if isinstance(self.pivot, RigidPivot):
            return c, dc_rigid_part
        s = np.asarray(gap_m, dtype=float)
        ds = 1e-6 * np.maximum(np.abs(s), 1e-9)
        c_plus, _ = self._damping_value(s + ds)
        c_minus, _ = self._damping_value(s - ds)
        return c, (c_plus - c_minus) / (2 * ds)


class PivotedForceLaw:
    """AxialForceLaw of a double-sided bearing whose two sides sit on compliant pivots.

    F(x) = W_dir(x) − W_rev(cl − x), C(x) = C_dir(x) + C_rev(cl − x) (force_law.py convention),
    each side a PivotedSide, so x and cl − x are collar-to-undeformed-pad gaps.

    Parameters
    ----------
    direct, reverse : PivotedSide
        The two sides.
    clearance_m : float
        Total float cl [m], > 0.
    """

    def __init__(self, direct: PivotedSide, reverse: PivotedSide, clearance_m: float):
        if not clearance_m > 0:
            raise InputError("clearance_m", clearance_m, "must be > 0")
        self.direct = direct
        self.reverse = reverse
        self.clearance_m = float(clearance_m)

    def force(self, x_m):
        """F(x) and dF/dx.

        Parameters
        ----------
        x_m : array_like
            Collar positions [m].

        Returns
        -------
        f, df_dx : numpy.ndarray
            [N] and [N/m].
        """
        x = np.asarray(x_m, dtype=float)
        wd, dwd = self.direct.force(x)
        wr, dwr = self.reverse.force(self.clearance_m - x)
        return wd - wr, dwd + dwr

    def damping(self, x_m):
        """C(x) and dC/dx.

        Parameters
        ----------
        x_m : array_like
            Collar positions [m].

        Returns
        -------
        c, dc_dx : numpy.ndarray
            [N·s/m] and [N·s/m²].
        """
        x = np.asarray(x_m, dtype=float)
        cd, dcd = self.direct.damping(x)
        cr, dcr = self.reverse.damping(self.clearance_m - x)
        return cd + cr, dcd - dcr

    def _side_kinks(self):
        """(x, ΔC) of both sides' kinks in the collar position, crossing x upwards: the
        direct side's at x = s_k (its gap grows with x), the reverse side's at x = cl − s_k
        (its gap shrinks, so its damping jumps by −ΔC_eff), inside (x_min_m, x_max_m) when
        the law has a range."""
        lo, hi = getattr(self, "x_min_m", -np.inf), getattr(self, "x_max_m", np.inf)
        out = [(s_k, dc) for s_k, dc in self.direct.gap_kinks()]
        out += [(self.clearance_m - s_k, -dc) for s_k, dc in self.reverse.gap_kinks()]
        return sorted((x, dc) for x, dc in out if lo < x < hi)

    def force_kinks(self) -> tuple[float, ...]:
        """The collar positions where F is continuous but its slope jumps: each side's kinks
        (its curves' joins, a starved side's onset of starvation) seen through its pivots
        (PivotedSide.gap_kinks); () when the sides' curves have none.

        Returns
        -------
        tuple of float
            Positions x [m], increasing.
        """
        return tuple(x for x, _ in self._side_kinks())

    def force_jumps(self) -> tuple:
        """The jumps of C at the sides' kinks through compliant pivots: C_eff = C·(dh/ds)²
        follows the jump of the film stiffness there (PivotedSide.gap_kinks), while F stays
        continuous (a jump of zero force: only the damping term of the force jumps). None
        for rigid pivots. A dry side's end is no jump of this law: its sides are the side
        curves alone, defined inside their tables (``film_range_m``).

        Returns
        -------
        tuple of thrustdyn.bearing.force_law.LawJump
            By increasing position.
        """
        from thrustdyn.bearing.force_law import LawJump

        return tuple(LawJump(float(x), 0.0, float(dc)) for x, dc in self._side_kinks()
                     if dc != 0.0)
