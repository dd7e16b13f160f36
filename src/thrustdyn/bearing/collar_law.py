"""Collar film law with three DOFs: axial position and the two collar tilts (both sides).

Coordinates (the bearing's own frame, as in force_law.py): x [m] the collar position from the
direct pads (direct film x, reverse film cl − x); a = (a_x, a_y) [rad] the collar tilt about the
bearing's x and y axes (right-handed rotations, the lateral rotor's θx, θy). A point of the
collar face at (X, Y) = r·(cos φ, sin φ) moves towards the reverse pads (opening the direct film)
by

    Δ(X, Y) = (x − x_0) + a_x·Y − a_y·X,

so a tilt γ about the diameter at angle ψ is a = γ·(cos ψ, sin ψ) (bearing.tilting's convention:
Δ = γ·r·sin(φ − ψ)). Pad k of a side (N pads, pad k from φ_k = 2πk/N + φ_0 in the direction of
rotation, pivot at angle ψ_k = φ_k + θ_p, radius r_p) sees the collar plane as a film offset:
direct pads +Δ, reverse pads −Δ. That plane is exactly a combination of the pad's own film
shapes (guide §2: 1, r·sin(θ_p − θ), r·cos(θ_p − θ) − r_p):

    Δ = [x + r_p(a_x sin ψ_k − a_y cos ψ_k)] + pitch-shape·(−a_x cos ψ_k − a_y sin ψ_k)
        + roll-shape·(a_x sin ψ_k − a_y cos ψ_k),

so a pad free to tilt on its pivot (massless, moment equilibrium about the pivot) absorbs the
collar tilt into its own pitch and roll, and its film, pressure and THD temperature are those of
the aligned pad at the pivot film

    s_k = x + e_k·a   (direct),   s'_k = cl − x − e'_k·a   (reverse),   e_k = (Y_k, −X_k),

(X_k, Y_k) = r_p(cos ψ_k, sin ψ_k) the pivot. This holds nonlinearly (not only to first order),
with compliant pivots too (the pivot spring carries the pad load W at its own point). The
generalised film forces on the collar, conjugate to q = (x, a_x, a_y) (virtual work of the
pressure on the face), are then sums of point loads at the pivots:

    Q = Σ_dir ê_k·[w(s_k) − c(s_k)·ṡ_k] − Σ_rev ê'_k·[w'(s'_k) − c'(s'_k)·ṡ'_k],
    ê_k = (1, Y_k, −X_k),  ṡ_k = ê_k·q̇,  ṡ'_k = −ê'_k·q̇,

with w = W_side/N and c = C_side/N the per-pad load and squeeze damping of the side tables
(BearingCurves, the quasi-static THD convention of the axial curves, free tilt). Q_0 = F is the
axial force (+x), (Q_1, Q_2) = (M_x, M_y) the moments about the bearing axes. The law is
therefore tabulated in z and tilt exactly as the axial curves are (log-log cubic per side);
its accuracy against direct pad solves with the tilt as film_offset_m is tested.

Consequences the tests check: the tilt stiffness is K_θθ = −Σ w'(s_k)·Y_k² + ... =
collar_tilting_stiffness (bearing.tilting, finite differences of full pad solves); the
first-order cross terms −∂F/∂a = Σ_k w'(s_k)·e_k vanish whenever all pads of a side carry the
same load (N-fold symmetry: Σ_k e_k = 0 for N ≥ 2), i.e. for an aligned collar at any axial
load and with unequal sides. A static misalignment a_0 makes the pad loads unequal; the first
order cross term is then ≈ (N r_p²/2)·(w''_dir(x) − w''_rev(cl − x))·a_0 (plus the reverse
side's own pad count): non-zero when misaligned AND the two sides' curvatures differ (axial
load, unequal sides); for identical sides at the centred collar the two sides' changes cancel
(even in the tilt). The axial force is quadratic in the tilt,
F(a) − F(0) = ½·Σ_k w''(s_k)(e_k·a)² − (reverse), non-zero as soon as the two sides'
curvatures differ (load, unequal sides).

Static misalignment: the pad carrier (housing) of the bearing is tilted by γ_0 about the
diameter at angle ψ_0 relative to the plane normal to the shaft: the relative tilt between collar
face and pads is a + a_0, a_0 = γ_0(cos ψ_0, sin ψ_0), stationary (a rotating collar swash
would be a 1X excitation instead; not modelled).

Frequency-dependent linear coefficients with pad inertia: :func:`collar_coefficients` (per pad
3×3 film coefficients at frozen temperature, pivot spring and pad tilt inertia condensed, then
mapped to the collar with the same plane map E_k); their ω → 0 limit is the point law above
(at frozen temperature).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.pad.condensation import condensed_pad_impedance  # the one pad condensation

if TYPE_CHECKING:  # imported where used: a cached command starts without xarray
    import xarray as xr


@runtime_checkable
class CollarLaw(Protocol):
    """What a model takes as the film law of a collar with three DOFs (x, a_x, a_y).

    The coupled rotor (models.coupled) and every other model that puts a collar on a
    double-sided bearing use a law only through these members; :class:`CollarFilmLaw` is the
    implementation (free-tilt pads, tabulated side curves). The protocol lives here, in the
    bearing layer, because its users are models (which may import bearing); the solvers never
    see a law, only the :class:`thrustdyn.solvers.system.MechanicalSystem` a model builds.

    Frame: the bearing's own (module docstring): q = (x [m] from the direct pads, a_x, a_y
    [rad] the tilts about the bearing's x and y axes); the direct film is x, the reverse
    cl − x at zero tilt.

    Attributes
    ----------
    clearance_m : float
        Total clearance cl [m] (sum of both films at zero tilt).

    Methods
    -------
    generalised_forces(q, qdot=None)
        Q = (F [N], M_x [N·m], M_y [N·m]) and the Jacobians dQ/dq, dQ/dq̇.
    forces(q, qdot=None)
        Q alone (the same values, no Jacobians).
    linear_coefficients(x_m, tilt_rad=(0, 0))
        (K, C) = (−dQ/dq, −dQ/dq̇) at a static pose.
    margins(q)
        Distances [m] that must stay > 0 for the law to be defined (the models' gaps).
    films(q)
        Physical film thicknesses [m] (reported as "min film").
    zero_force_position()
        x [m] where F = 0 at zero dynamic tilt.
    """

    @property
    def clearance_m(self) -> float:
        """Total clearance cl [m]."""
        ...

    def generalised_forces(self, q, qdot=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Film forces on the collar and their Jacobians.

        Parameters
        ----------
        q : numpy.ndarray
            Poses (x [m], a_x [rad], a_y [rad]), shape (3,) or (3, S) (S samples).
        qdot : numpy.ndarray, optional
            Rates [m/s, rad/s, rad/s] of the shape of q (default zero).

        Returns
        -------
        Q : numpy.ndarray
            (F [N], M_x [N·m], M_y [N·m]), shape (3,) or (3, S).
        dQ_dq : numpy.ndarray
            (3, 3) or (3, 3, S) [N/m, N/rad; N·m/m, N·m/rad].
        dQ_dqdot : numpy.ndarray
            (3, 3) or (3, 3, S) [N·s/m, N·s/rad; N·m·s/m, N·m·s/rad].
        """
        ...

    def forces(self, q, qdot=None) -> np.ndarray:
        """Q = (F [N], M_x [N·m], M_y [N·m]) alone, shape (3,) or (3, S): the first output of
        :meth:`generalised_forces`, the same values, without its Jacobians (what a time
        integration's right-hand side needs)."""
        ...

    def linear_coefficients(self, x_m: float, tilt_rad=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
        """(K, C), each 3×3, at the static pose (x_m [m], tilt_rad [rad]): K = −∂Q/∂q,
        C = −∂Q/∂q̇ (units as the Jacobians of :meth:`generalised_forces`)."""
        ...

    def margins(self, q) -> np.ndarray:
        """Distances [m], shape (m, S), that must stay > 0 at poses q (3, S)."""
        ...

    def films(self, q) -> np.ndarray:
        """Film thicknesses [m], shape (k, S), at poses q (3, S)."""
        ...

    def zero_force_position(self) -> float:
        """Collar position x [m] where the axial force F vanishes at zero dynamic tilt."""
        ...


def pivot_points(geometry, pad_angle_offset_rad: float = 0.0) -> np.ndarray:
    """Pivot coordinates (X_k, Y_k) [m] of a side's pads, shape (N, 2).

    ψ_k = 2πk/N + φ_0 + θ_p (pad k's leading edge at 2πk/N + φ_0, as in bearing.tilting);
    (X_k, Y_k) = r_p·(cos ψ_k, sin ψ_k).

    Parameters
    ----------
    geometry : PadGeometry
        The side's pads: ``n_pads`` N, ``pivot_radius_m`` r_p [m], ``pivot_theta_rad`` θ_p
        [rad].
    pad_angle_offset_rad : float, optional
        Angle φ_0 of pad 0's leading edge [rad].

    Returns
    -------
    numpy.ndarray
        Pivot coordinates, shape (N, 2) [m].
    """
    n = geometry.n_pads
    psi = 2.0 * math.pi * np.arange(n) / n + pad_angle_offset_rad + geometry.pivot_theta_rad
    return geometry.pivot_radius_m * np.column_stack([np.cos(psi), np.sin(psi)])


def misalignment_vector(misalignment_rad: float, axis_angle_rad: float = 0.0) -> np.ndarray:
    """a_0 = γ_0·(cos ψ_0, sin ψ_0) [rad]: tilt γ_0 about the diameter at angle ψ_0.

    Parameters
    ----------
    misalignment_rad : float
        Static misalignment γ_0 of the pad carrier [rad].
    axis_angle_rad : float, optional
        Angle ψ_0 of the tilt's diameter [rad].

    Returns
    -------
    numpy.ndarray
        a_0 = (a_x, a_y), shape (2,) [rad].

    Raises
    ------
    InputError
        If either angle is not finite.
    """
    for name, value in (("misalignment_rad", misalignment_rad),
                        ("misalignment_axis_angle_rad", axis_angle_rad)):
        if not np.isfinite(value):
            raise InputError(name, value, "must be finite")
    return float(misalignment_rad) * np.array([math.cos(axis_angle_rad), math.sin(axis_angle_rad)])


@dataclasses.dataclass(frozen=True, eq=False)
class CollarFilmLaw:
    """Nonlinear 3-DOF film law of one double-sided bearing (module docstring).

    Parameters
    ----------
    curves : BearingCurves
        The bearing's per-side tables (tilt_mode "free": the point law is exact for free pads).
    direct_pivots_m, reverse_pivots_m : ndarray (N, 2)
        Pivot coordinates (X_k, Y_k) [m] of each side (:func:`pivot_points`).
    misalignment_rad : ndarray (2,)
        Static relative tilt a_0 [rad] of the pads against the collar (:func:`misalignment_vector`).
    coupling : bool
        False removes every cross term: F from (x, ẋ) at the static tilt a_0 only (today's
        axial law), the moments from (a, ȧ) at x = decoupled_position_m only.
    tilt_damping : bool
        False drops the squeeze damping of the tilts (today's lateral model has a tilting
        stiffness only); for equivalence tests.
    decoupled_position_m : float or None
        Collar position at which the decoupled moments are evaluated (coupling=False).
    """

    curves: object
    direct_pivots_m: np.ndarray
    reverse_pivots_m: np.ndarray
    misalignment_rad: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(2))
    coupling: bool = True
    tilt_damping: bool = True
    decoupled_position_m: float | None = None

    def __post_init__(self):
        if getattr(self.curves, "tilt_mode", "free") != "free":
            raise InputError("curves.tilt_mode", self.curves.tilt_mode,
                             "the collar law needs free-tilt curves (pads absorbing the tilt)")
        for name in ("direct_pivots_m", "reverse_pivots_m"):
            p = np.asarray(getattr(self, name), dtype=float)
            if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 1:
                raise InputError(name, p.shape, "must be an (N, 2) array of pivot points")
            object.__setattr__(self, name, p)
        a0 = np.asarray(self.misalignment_rad, dtype=float).reshape(2)
        object.__setattr__(self, "misalignment_rad", a0)
        if not self.coupling and self.decoupled_position_m is None:
            raise InputError("decoupled_position_m", None, "needed when coupling is off")

    # -- geometry -------------------------------------------------------------------------
    @property
    def clearance_m(self) -> float:
        return float(self.curves.clearance_m)

    @property
    def n_pads(self) -> tuple[int, int]:
        return self.direct_pivots_m.shape[0], self.reverse_pivots_m.shape[0]

    @staticmethod
    def _arms(pivots: np.ndarray) -> np.ndarray:
        """ê_k = (1, Y_k, −X_k), shape (N, 3)."""
        return np.column_stack([np.ones(len(pivots)), pivots[:, 1], -pivots[:, 0]])

    @functools.cached_property
    def direct_arms(self) -> np.ndarray:
        """ê_k of the direct pads, (N_dir, 3) (built once: every force evaluation uses them)."""
        return self._arms(self.direct_pivots_m)

    @functools.cached_property
    def reverse_arms(self) -> np.ndarray:
        """ê_k of the reverse pads, (N_rev, 3)."""
        return self._arms(self.reverse_pivots_m)

    @functools.cached_property
    def _side_banks(self):
        """Per side, its load and damping interpolants in one LogLogBank (one search and one
        polynomial pass for both, exactly what ``SideTable.values`` gives), or None where a
        side's curves are not both log-log (a dry end, a damping that changes sign) or the
        curves have no such tables."""
        from thrustdyn.bearing.interpolation import LogLogBank, LogLogCurve

        banks = []
        for table in (self.curves.direct, self.curves.reverse):
            curves = [getattr(table, "load_curve", None), getattr(table, "damping_curve", None)]
            if getattr(table, "dry_beyond", True) or not all(
                    isinstance(c, LogLogCurve) for c in curves):
                return None
            banks.append(LogLogBank(curves))
        return tuple(banks)

    @functools.cached_property
    def _bank_bounds(self):
        """Per side with a bank, (lo, hi) [m]: positions s with lo <= min(s) and max(s) <= hi
        are inside both of its curves' tables, to the curves' slack (exactly the test of
        ``LogLogBank.inside`` on the side's positions, each row the same), or None."""
        banks = self._side_banks
        if banks is None:
            return None
        out = []
        for bank in banks:
            slack = 1e-12 * bank.s_max
            out.append((float(np.max(bank.s_min - slack)), float(np.min(bank.s_max + slack))))
        return tuple(out)

    def _side_values(self, s_dir: np.ndarray, s_rev: np.ndarray, extremes=None) -> tuple:
        """((w, dw/ds, c, dc/ds) direct, (...) reverse) of whole sides at the pads' positions
        (each (N, S)), through the sides' banks where the positions are inside their tables,
        else ``SideTable.values`` (which refuses a position outside). ``extremes``: the
        positions' (min, max) per side, if known (_coupled has them)."""
        banks = self._side_banks
        bounds = self._bank_bounds
        out = []
        for k, (table, s) in enumerate(((self.curves.direct, s_dir),
                                        (self.curves.reverse, s_rev))):
            if banks is not None:
                lo, hi = bounds[k]
                s_lo, s_hi = (s.min(), s.max()) if extremes is None else extremes[k]
                if lo <= s_lo and s_hi <= hi:
                    y, dy = banks[k](np.broadcast_to(s.reshape(1, -1), (2, s.size)))
                    out.append((y[0].reshape(s.shape), dy[0].reshape(s.shape),
                                y[1].reshape(s.shape), dy[1].reshape(s.shape)))
                    continue
            w, dw = table.values("load_curve", s)  # zero load and damping beyond a dry end
            c, dc = table.values("damping_curve", s)
            out.append((w, dw, c, dc))
        return tuple(out)

    def _relative(self, q: np.ndarray) -> np.ndarray:
        r = np.array(q, dtype=float, copy=True)
        r[1:] += self.misalignment_rad[:, None]
        return r

    def pad_positions(self, q) -> tuple[np.ndarray, np.ndarray]:
        """(s_dir (N_dir, S), s_rev (N_rev, S)) [m]: each pad's position at poses q (3, S)."""
        q = self._relative(np.asarray(q, dtype=float).reshape(3, -1))
        ed, er = self.direct_arms, self.reverse_arms
        s_dir = ed[:, :1] * q[0] + ed[:, 1:] @ q[1:]
        s_rev = self.clearance_m - (er[:, :1] * q[0] + er[:, 1:] @ q[1:])
        return s_dir, s_rev

    def margins(self, q) -> np.ndarray:
        """Distances of every pad's position to the ends of its side table [m], (2(N_d+N_r), S).

        All must stay > 0 (the tables are never extrapolated; their ends are where the films
        are thinnest that the pad solver carried). A side dry beyond its table's end (a directed
        supply's, ``SideTable.dry_beyond``) has no far limit there: its pads then see the
        collar's gap with no film, and that margin is the gap to the other side's table
        start (the pads' films of both sides add up to the float)."""
        s_dir, s_rev = self.pad_positions(q)
        d, r = self.curves.direct, self.curves.reverse
        return np.concatenate([s_dir - d.position_m[0], _far_margin(d, s_dir),
                               s_rev - r.position_m[0], _far_margin(r, s_rev)], axis=0)

    def films(self, q) -> np.ndarray:
        """Pivot films of every pad, direct then reverse [m], (N_d + N_r, S); a pad of a side
        dry beyond its table sees the gap s itself (no film, no load on its pivot)."""
        s_dir, s_rev = self.pad_positions(q)
        return np.concatenate([_pad_films(self.curves.direct, s_dir),
                               _pad_films(self.curves.reverse, s_rev)], axis=0)

    # -- forces ---------------------------------------------------------------------------
    def _side(self, table, arms, values, sign, qd, jacobians: bool = True):
        """Σ sign·ê_k·[w − c·ṡ] and its Jacobians (None, None without ``jacobians``) for one
        side (sign +1 direct, −1 reverse), from the whole side's (W, dW/ds, C, dC/ds) at its
        pads' positions (_side_values)."""
        n = table.n_pads
        w, dw, c, dc = values
        w, dw, c, dc = w / n, dw / n, c / n, dc / n
        rate = sign * (arms @ qd)  # ṡ_k (N, S)
        load = w - c * rate  # pad load (N, S)
        Q = sign * np.einsum("ki,ks->is", arms, load)
        if not jacobians:
            return Q, None, None
        dload_ds = dw - dc * rate
        ee = arms[:, :, None] * arms[:, None, :]  # (N, 3, 3)
        # ∂s/∂q = sign·ê, ∂ṡ/∂q̇ = sign·ê: both Jacobians carry sign² = 1
        dQdq = np.einsum("kij,ks->ijs", ee, dload_ds)
        dQdv = -np.einsum("kij,ks->ijs", ee, c)
        return Q, dQdq, dQdv

    def generalised_forces(self, q, qdot=None):
        """Film forces on the collar Q = (F [N], M_x, M_y [N·m]) and their Jacobians.

        Parameters
        ----------
        q : array (3, S) or (3,)
            Poses (x [m], a_x [rad], a_y [rad]) in the bearing frame, S samples.
        qdot : array like q, optional
            Rates [m/s, rad/s] (default zero).

        Returns
        -------
        Q : (3, S); dQ/dq : (3, 3, S); dQ/dq̇ : (3, 3, S). The restoring stiffness and
        damping are K = −dQ/dq, C = −dQ/dq̇.
        """
        q2, qd, single = _pose_samples(q, qdot)
        if self.coupling:
            Q, J, D = self._coupled(q2, qd)
        else:
            Q, J, D = self._decoupled(q2, qd)
        if single:
            return Q[:, 0], J[:, :, 0], D[:, :, 0]
        return Q, J, D

    def forces(self, q, qdot=None) -> np.ndarray:
        """Film forces on the collar Q = (F [N], M_x, M_y [N·m]) alone: the first output of
        :meth:`generalised_forces` (the same values) without computing its Jacobians.

        Parameters
        ----------
        q : array (3, S) or (3,)
            Poses (x [m], a_x [rad], a_y [rad]) in the bearing frame, S samples.
        qdot : array like q, optional
            Rates [m/s, rad/s] (default zero).

        Returns
        -------
        numpy.ndarray
            Q, (3, S) or (3,).
        """
        if not (self.coupling and self.tilt_damping):
            return self.generalised_forces(q, qdot)[0]
        q2, qd, single = _pose_samples(q, qdot)
        Q = self._coupled(q2, qd, jacobians=False)[0]
        return Q[:, 0] if single else Q

    def _coupled(self, q2, qd, jacobians: bool = True):
        s_dir, s_rev = self.pad_positions(q2)
        extremes = self._check_positions(s_dir, s_rev)
        v_dir, v_rev = self._side_values(s_dir, s_rev, extremes)

        def evaluate(rates):
            Qd, Jd, Dd = self._side(self.curves.direct, self.direct_arms, v_dir, 1.0, rates,
                                    jacobians)
            Qr, Jr, Dr = self._side(self.curves.reverse, self.reverse_arms, v_rev, -1.0, rates,
                                    jacobians)
            if not jacobians:
                return Qd + Qr, None, None
            return Qd + Qr, Jd + Jr, Dd + Dr

        if self.tilt_damping:
            return evaluate(qd)
        # no tilt squeeze: the axial row sees the axial rate only, the moments no rate at all
        axial_rate = np.zeros_like(qd)
        axial_rate[0] = qd[0]
        Q, J, D = evaluate(axial_rate)
        Qs, Js, _ = evaluate(np.zeros_like(qd))
        Q[1:], J[1:] = Qs[1:], Js[1:]
        D[1:, :] = 0.0
        D[:, 1:] = 0.0
        return Q, J, D

    def _decoupled(self, q2, qd):
        n = q2.shape[1]
        axial = np.zeros_like(q2)
        axial[0] = q2[0]
        v_axial = np.zeros_like(qd)
        v_axial[0] = qd[0]
        tilt = q2.copy()
        tilt[0] = self.decoupled_position_m
        v_tilt = qd.copy()
        v_tilt[0] = 0.0
        Qa, Ja, Da = self._coupled(axial, v_axial)
        Qt, Jt, Dt = self._coupled(tilt, v_tilt)
        Q = np.concatenate([Qa[:1], Qt[1:]], axis=0)
        J = np.zeros((3, 3, n))
        D = np.zeros((3, 3, n))
        J[0, 0], D[0, 0] = Ja[0, 0], Da[0, 0]
        J[1:, 1:], D[1:, 1:] = Jt[1:, 1:], Dt[1:, 1:]
        return Q, J, D

    def _check_positions(self, s_dir, s_rev):
        """Refuse pad positions outside their side tables (InputError); each side's
        positions' (min, max) [m]."""
        d, r = self.curves.direct, self.curves.reverse
        slack = 1e-12 * self.clearance_m
        d_end, r_end = _table_end(d), _table_end(r)
        d_lo, d_hi, r_lo, r_hi = s_dir.min(), s_dir.max(), s_rev.min(), s_rev.max()
        if (d_lo < d.position_m[0] - slack or d_hi > d_end + slack
                or r_lo < r.position_m[0] - slack or r_hi > r_end + slack):
            lo = min(d_lo - d.position_m[0], r_lo - r.position_m[0])
            hi = min(d_end - d_hi, r_end - r_hi)
            raise InputError("collar pose", f"pad position margin {min(lo, hi):.3e} m",
                             "a pad of the collar law is outside its side table (the film would "
                             "be thinner than the curves were computed for)")
        return (d_lo, d_hi), (r_lo, r_hi)

    def linear_coefficients(self, x_m: float, tilt_rad=(0.0, 0.0)):
        """(K, C) 3×3 [N/m, N/rad, N·m/m, N·m/rad; and per s] at a static pose (quasi-static
        THD, free massless pads): K = −∂Q/∂q, C = −∂Q/∂q̇."""
        q = np.array([float(x_m), float(tilt_rad[0]), float(tilt_rad[1])])
        _, J, D = self.generalised_forces(q)
        return -J, -D

    def with_options(self, **changes) -> "CollarFilmLaw":
        """A copy with coupling, tilt_damping, decoupled_position_m or misalignment changed."""
        return dataclasses.replace(self, **changes)

    def zero_force_position(self) -> float:
        """x [m] where F = 0 at zero dynamic tilt (the aligned or misaligned static pose)."""
        lo, hi = self.position_range()
        from scipy.optimize import brentq

        f = lambda x: float(self.generalised_forces(np.array([x, 0.0, 0.0]))[0][0])  # noqa: E731
        return brentq(f, lo, hi, xtol=1e-14 * self.clearance_m, rtol=1e-15, maxiter=300)

    def position_range(self) -> tuple[float, float]:
        """Interval of x [m] where every pad stays inside its table at zero dynamic tilt.

        Raises FilmClosureError naming the misalignment when it is empty (the films cannot
        carry the misalignment within the tables)."""
        a = self.misalignment_rad
        ed, er = self.direct_arms[:, 1:] @ a, self.reverse_arms[:, 1:] @ a
        d, r = self.curves.direct.position_m, self.curves.reverse.position_m
        d_end, r_end = _table_end(self.curves.direct), _table_end(self.curves.reverse)
        cl = self.clearance_m
        lo = max(d[0] - ed.min(), cl - r_end - er.min())
        hi = min(d_end - ed.max(), cl - r[0] - er.max())
        eps = 1e-9 * cl
        if not hi - lo > 2 * eps:
            gamma = float(np.hypot(*a))
            raise FilmClosureError(
                "misalignment_rad", gamma, None,
                "the pads cannot carry this collar misalignment within the bearing's films "
                "(no collar position keeps every pad inside its curve)")
        return lo + eps, hi - eps


def _table_end(table) -> float:
    """The largest position a side's pads may take [m]: its table's last, or +inf when the
    side is dry beyond it (no film there, zero load and damping)."""
    return math.inf if table.dry_beyond else float(table.position_m[-1])


def _far_margin(table, s) -> np.ndarray:
    """Distance of positions s to a side's far table end [m] (+inf beyond a dry end)."""
    return np.full_like(s, np.inf) if table.dry_beyond else table.position_m[-1] - s


def _pad_films(table, s) -> np.ndarray:
    """Pivot films of a side's pads at positions s [m]: the table's film, or the gap s itself
    beyond a dry end."""
    if not table.dry_beyond:
        return table.film_curve(s)[0]
    wet = s <= table.position_m[-1] * (1.0 + 1e-12)
    films = np.array(s, dtype=float, copy=True)
    if np.any(wet):
        films[wet] = table.film_curve(s[wet])[0]
    return films


def collar_law(bearing, curves, *, misalignment_rad: float = 0.0,
               misalignment_axis_angle_rad: float = 0.0,
               pad_angle_offsets_rad: tuple[float, float] = (0.0, 0.0)) -> CollarFilmLaw:
    """The 3-DOF collar law of a bearing from its free-tilt BearingCurves.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        Gives the pad geometries (pivot radius and angle, number of pads) of both sides.
    curves : BearingCurves
        compute_curves(bearing, tilt_mode="free").
    misalignment_rad, misalignment_axis_angle_rad : float
        Static tilt γ_0 [rad] of the pads against the collar, about the diameter at ψ_0 [rad].
    pad_angle_offsets_rad : (float, float)
        Angle φ_0 [rad] of pad 0's leading edge on the direct and reverse sides.

    Raises
    ------
    FilmClosureError
        When the films cannot carry the misalignment (named ``misalignment_rad``).
    """
    law = CollarFilmLaw(
        curves=curves,
        direct_pivots_m=pivot_points(bearing.direct, pad_angle_offsets_rad[0]),
        reverse_pivots_m=pivot_points(bearing.reverse_geometry, pad_angle_offsets_rad[1]),
        misalignment_rad=misalignment_vector(misalignment_rad, misalignment_axis_angle_rad),
    )
    law.position_range()  # FilmClosureError if the misalignment cannot be carried
    return law


# ----------------------------------------------------------------------------- frequency domain
def pad_plane_map(pivot_xy: np.ndarray, pivot_radius_m: float) -> np.ndarray:
    """E_k (3×3): pad film coordinates (h_p, pitch, roll) of the collar plane per collar q.

    Rows from the plane decomposition of the module docstring, ψ the pivot angle:
    h_p: (1, r_p sin ψ, −r_p cos ψ); pitch: (0, −cos ψ, −sin ψ); roll: (0, sin ψ, −cos ψ).

    Parameters
    ----------
    pivot_xy : numpy.ndarray
        Pivot coordinates (X, Y) = r_p·(cos ψ, sin ψ) [m], shape (2,).
    pivot_radius_m : float
        Pivot radius r_p [m].

    Returns
    -------
    numpy.ndarray
        E, shape (3, 3): rows (h_p [m], pitch [rad], roll [rad]), columns q = (x [m],
        a_x [rad], a_y [rad]).
    """
    X, Y = float(pivot_xy[0]), float(pivot_xy[1])
    c, s = X / pivot_radius_m, Y / pivot_radius_m
    return np.array([[1.0, Y, -X], [0.0, -c, -s], [0.0, s, -c]])


@dataclasses.dataclass(frozen=True)
class CollarCoefficients:
    """Linear 3×3 collar coefficients vs frequency (frozen temperature, pad inertia).

    stiffness_N_m[i, j, f] = Re Z_c, damping_N_s_m[i, j, f] = Im Z_c / ω (at ω = 0 the
    free-tilt limit, by a finite difference in ω); rows/columns (x, a_x, a_y), so the units
    are N/m, N/rad, N·m/m, N·m/rad (and per s for the damping).

    Attributes
    ----------
    frequency_rad_s : numpy.ndarray
        Vibration frequencies ω, shape (F,) [rad/s].
    stiffness_N_m : numpy.ndarray
        Re Z_c, shape (3, 3, F) [N/m, N/rad, N·m/m, N·m/rad].
    damping_N_s_m : numpy.ndarray
        Im Z_c / ω, shape (3, 3, F) [N·s/m, N·s/rad, N·m·s/m, N·m·s/rad].
    x_m : float
        Collar position x from the direct pads at the pose [m].
    tilt_rad : tuple of float
        Collar tilt (a_x, a_y) at the pose [rad].
    """

    frequency_rad_s: np.ndarray
    stiffness_N_m: np.ndarray
    damping_N_s_m: np.ndarray
    x_m: float
    tilt_rad: tuple[float, float]

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        dof = ["x", "tilt_x", "tilt_y"]
        dims = ("row", "column", "frequency")
        return xr.Dataset(
            {"stiffness": (dims, self.stiffness_N_m,
                           {"units": "SI (N/m, N/rad, N m/m, N m/rad)"}),
             "damping": (dims, self.damping_N_s_m,
                         {"units": "SI (N s/m, N s/rad, N m s/m, N m s/rad)"})},
            coords={"row": dof, "column": dof,
                    "frequency": ("frequency", self.frequency_rad_s, {"units": "rad/s"})},
            attrs={"x_m": self.x_m, "tilt_x_rad": self.tilt_rad[0],
                   "tilt_y_rad": self.tilt_rad[1]})

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "CollarCoefficients":
        """The coefficients a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        Parameters
        ----------
        ds : xarray.Dataset
            CollarCoefficients.to_dataset() form.

        Returns
        -------
        CollarCoefficients
        """
        a = ds.attrs
        return cls(frequency_rad_s=np.asarray(ds["frequency"].values, dtype=float),
                   stiffness_N_m=np.asarray(ds["stiffness"].values, dtype=float),
                   damping_N_s_m=np.asarray(ds["damping"].values, dtype=float),
                   x_m=float(a["x_m"]), tilt_rad=(float(a["tilt_x_rad"]), float(a["tilt_y_rad"])))


def collar_coefficients(bearing, law: CollarFilmLaw, x_m: float, frequency_rad_s,
                        tilt_rad=(0.0, 0.0)) -> CollarCoefficients:
    """Frequency-dependent 3×3 collar stiffness and damping at a pose, with pad inertia.

    Each pad is solved at its own pivot film (the law's pad positions at the pose, misalignment
    included; pads with equal films share one solve), its 3×3 film coefficients taken at frozen
    temperature (pad.pad_dynamic_coefficients, the bearing layer's reduced-coefficient
    convention), condensed with its pivot spring and tilt inertia J_pad
    (:func:`condensed_pad_impedance`) and mapped to the collar: Z_c = Σ_k E_kᵀ·Z_eff,k·E_k with
    E_k = ±pad_plane_map (+ direct, − reverse; the sign cancels in the product).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing (pads, lubricant, speed, inlet temperature, pivot model, solver options).
    law : CollarFilmLaw
        The bearing's collar film law (side curves, pivot points, misalignment).
    x_m : float
        Collar position x from the direct pads [m].
    frequency_rad_s : float or array_like
        Vibration frequencies ω >= 0 [rad/s].
    tilt_rad : tuple of float, optional
        Collar tilt (a_x, a_y) [rad].

    Returns
    -------
    CollarCoefficients
        Stiffness and damping per frequency at the pose.

    Raises
    ------
    InputError
        If a frequency is negative or not finite.
    """
    from thrustdyn.bearing.reduced import _inertia
    from thrustdyn.pad import pad_dynamic_coefficients, solve_pad_film

    omega = np.atleast_1d(np.asarray(frequency_rad_s, dtype=float))
    if np.any(omega < 0) or not np.all(np.isfinite(omega)):
        raise InputError("frequency_rad_s", frequency_rad_s, "must be finite and >= 0")
    q = np.array([float(x_m), float(tilt_rad[0]), float(tilt_rad[1])])
    s_dir, s_rev = law.pad_positions(q)
    law._check_positions(s_dir, s_rev)
    Z = np.zeros((omega.size, 3, 3), dtype=complex)
    Zd = np.zeros((omega.size, 3, 3), dtype=complex)  # at ω + dω for the ω = 0 damping
    cache: dict = {}
    sides = ((bearing.direct, law.curves.direct, law.direct_pivots_m, s_dir[:, 0]),
             (bearing.reverse_geometry, law.curves.reverse, law.reverse_pivots_m, s_rev[:, 0]))
    for geometry, table, pivots, positions in sides:
        J = _inertia(geometry, omega)
        for xy, s in zip(pivots, positions):
            film = float(table.film_curve(s)[0])
            key = (id(geometry), round(film, 15))
            if key not in cache:
                sol = solve_pad_film(geometry, bearing.lubricant, film_m=film,
                                     speed_rad_s=bearing.speed_rad_s,
                                     inlet_temperature_K=bearing.inlet_temperature_K,
                                     options=bearing.pad_options)
                K, C = (np.asarray(m, dtype=float) for m in pad_dynamic_coefficients(
                    geometry, bearing.lubricant, sol, bearing.pad_options))
                k_p = math.inf
                if bearing.pivot is not None:
                    k_p = float(np.asarray(bearing.pivot.stiffness_N_m(sol.load_N)))
                cache[key] = (K, C, k_p)
            K, C, k_p = cache[key]
            E = pad_plane_map(xy, geometry.pivot_radius_m)
            for i, w in enumerate(omega):
                Z[i] += E.T @ condensed_pad_impedance(K, C, w, J, k_p) @ E
                if w == 0:
                    dw = 1e-6 * max(1.0, bearing.speed_rad_s)
                    Zd[i] += E.T @ condensed_pad_impedance(K, C, dw, J, k_p) @ E
    damping = np.empty((omega.size, 3, 3))
    for i, w in enumerate(omega):
        if w > 0:
            damping[i] = Z[i].imag / w
        else:
            damping[i] = Zd[i].imag / (1e-6 * max(1.0, bearing.speed_rad_s))
    return CollarCoefficients(frequency_rad_s=omega, stiffness_N_m=np.moveaxis(Z.real, 0, -1),
                              damping_N_s_m=np.moveaxis(damping, 0, -1), x_m=float(x_m),
                              tilt_rad=(float(tilt_rad[0]), float(tilt_rad[1])))


def _pose_samples(q, qdot):
    """Poses and rates as (3, S) samples, and whether one pose (3,) was given: (q2, qd,
    single); rates default to zero."""
    q = np.asarray(q, dtype=float)
    q2 = q.reshape(3, -1)
    qd = np.zeros_like(q2) if qdot is None else np.asarray(qdot, dtype=float).reshape(3, -1)
    return q2, qd, q.ndim == 1
