"""The paper's axial model (section 3.2, eq. 8; guide §4): one lumped shaft mass on bearings.

Shaft coordinate u [m], positive in the direction of the static load. Bearing i (an
AxialForceLaw: F(x), C(x), direct film x, reverse film cl − x) sees the collar position

    x_i = x_i,ref + s_i·(u − h_i),

s_i = ±1 its orientation (+1 when its direct pads push the shaft towards +u), x_i,ref the collar
position at u = 0 with the housing at rest (default: its zero-load position), h_i its housing
displacement. The bearings act in parallel; equation of motion

    m·u'' − Σ_i s_i·[F_i(x_i) − C_i(x_i)·x_i'] = F_shaft + A0·sin(ωt),   x_i' = s_i·(u' − h_i').

Static load F_stat, two modes (guide §4; the paper's eq. 8 is ambiguous):

- "loader" (the rig): a hydraulic loader displaces bearing #1's housing by h_1, found so that
  bearing #1 transmits F_stat into the shaft, which rests against the other bearings; the
  housing is then held (rigid loader) and the shaft vibrates against all bearings, all loaded.
- "shaft" (machines in service): the thrust F_stat acts on the shaft itself, F_shaft = F_stat.

Default orientations: loader mode, bearing #1 +1 and the others −1 (the load passes from
bearing #1 through the shaft into the others' direct pads); shaft mode, all −1.

The model is a preset of the axial chain (:func:`one_mass_chain_preset`, its
``as_chain``): its forces are those of the chain's elements in the one assembly
(models/assembly.py: the shaft mass and the bearing films, the housings held where the load
puts them). What it adds is the one-DOF statics: the shaft position by Brent's method and the
loader's housing offset by inverting bearing #1's law (tabulated inverses, LawInverse, for a
load that varies in time).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import brentq

from thrustdyn.bearing.force_law import AxialForceLaw
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.models.assembly import Assembly, AxialFilm, law_domain, point_mass

if TYPE_CHECKING:  # imported in to_dataset: a task that makes no Dataset never loads xarray
    import xarray as xr

LOAD_MODES = ("loader", "shaft")


def position_for_force(law: AxialForceLaw, force_N: float, name: str = "bearing") -> float:
    """Collar position x with F(x) = force_N on a decreasing law (Brent's method).

    Parameters
    ----------
    law : AxialForceLaw
    force_N : float
        F [N].
    name : str
        Bearing name for the error.

    Returns
    -------
    float
        x [m] inside law_domain(law).

    Raises
    ------
    FilmClosureError
        If force_N is beyond what the films carry within the law's positions.
    """
    lo, hi = law_domain(law)
    f_lo, f_hi = float(law.force(lo)[0]), float(law.force(hi)[0])
    if force_N > f_lo or force_N < f_hi:
        limit = f_lo if force_N > f_lo else f_hi
        raise FilmClosureError(f"{name} load [N]", float(force_N), limit,
                               "beyond what the films carry within the law's positions")
    if force_N == f_lo:
        return lo
    if force_N == f_hi:
        return hi
    return brentq(lambda x: float(law.force(x)[0]) - force_N, lo, hi,
                  xtol=1e-14 * law.clearance_m, rtol=1e-15, maxiter=300)


def floating_position(law: AxialForceLaw) -> float | None:
    """The collar datum of a law whose zero-force positions are a dead band: its centre.

    Inside a dead band (``law.dead_band_m``, F = C = 0 over low < x < high) a zero load has
    no single static position: the collar floats anywhere in the band. The one-mass model
    states one: the band's centre, equally far from both faces (the start of a transient, the
    mean position of a forced response that stays inside the band). It is an assumption, not
    a result of the statics.

    Parameters
    ----------
    law : AxialForceLaw

    Returns
    -------
    float or None
        (low + high)/2 [m], or None when the law has no dead band (its zero-force position is
        a point: :func:`position_for_force`).
    """
    band = getattr(law, "dead_band_m", None)
    return None if band is None else 0.5 * (float(band[0]) + float(band[1]))


class LawInverse:
    """x(F) of a decreasing law F(x): a cubic Hermite table in F, checked against the law.

    Knots at collar positions x_k (F_k = F(x_k), slopes dx/dF = 1/F'(x_k)); the table is
    refined (doubling the knots) until, at every interval's midpoint x_m, the table's
    x(F(x_m)) is within ``tolerance`` of x_m. One evaluation is a search and a cubic, in
    place of a Newton iteration on the law.

    Parameters
    ----------
    law : AxialForceLaw
        A decreasing law on ``domain``.
    domain : (float, float)
        Collar positions (lo, hi) [m] (law_domain).
    name : str
        Bearing name for the error.
    tolerance_m : float, optional
        Largest position error at the check points [m] (default 1e-10·clearance).
    """

    def __init__(self, law: AxialForceLaw, domain, name: str = "bearing",
                 tolerance_m: float | None = None):
        self.law, self.name = law, name
        lo, hi = (float(v) for v in domain)
        tol = 1e-10 * float(law.clearance_m) if tolerance_m is None else float(tolerance_m)
        n = 257
        while True:
            # knots denser towards both ends, where F'' grows like the films close
            x = lo + (hi - lo) * 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, n)))
            F, dF = (np.asarray(a, dtype=float) for a in law.force(x))
            self._set(x, F, dF)
            xm = 0.5 * (x[1:] + x[:-1])
            err = float(np.max(np.abs(self(np.asarray(law.force(xm)[0], dtype=float))[0] - xm)))
            if err <= tol or n > 2**16:
                break
            n = 2 * n - 1
        self.max_error_m = err

    def _set(self, x, F, dF):
        # ascending in F: reverse the (decreasing) law
        self._F = F[::-1].copy()
        xs, slope = x[::-1], 1.0 / dF[::-1]
        dFk = np.diff(self._F)
        m0, m1 = slope[:-1] * dFk, slope[1:] * dFk  # slopes in t = (F − F_k)/ΔF_k
        self._dFk = dFk
        self._c = np.array([2 * xs[:-1] - 2 * xs[1:] + m0 + m1,
                            -3 * xs[:-1] + 3 * xs[1:] - 2 * m0 - m1, m0, xs[:-1]])
        self.F_min_N, self.F_max_N = float(self._F[0]), float(self._F[-1])
        self._F_list, self._dFk_list = self._F.tolist(), dFk.tolist()
        self._F_inner = self._F[1:-1].copy()
        # per interval: the cubic's coefficients, its first load and 1/ΔF (one gather)
        self._rows = np.column_stack([self._c.T, self._F[:-1], 1.0 / dFk])
        self._c_list = self._c.T.tolist()

    def __call__(self, F):
        """(x [m], dx/dF [m/N]) at load(s) F [N] within the table."""
        if isinstance(F, float) and self.F_min_N <= F <= self.F_max_N:  # one load: no arrays
            k = min(max(bisect.bisect_right(self._F_list, F) - 1, 0), len(self._F_list) - 2)
            d = self._dFk_list[k]
            t = (F - self._F_list[k]) / d
            c3, c2, c1, c0 = self._c_list[k]
            return ((c3 * t + c2) * t + c1) * t + c0, ((3.0 * c3 * t + 2.0 * c2) * t + c1) / d
        F = np.asarray(F, dtype=float)
        if F.size:
            low, high = float(F.min()), float(F.max())
            if low < self.F_min_N or high > self.F_max_N:
                bad = low if low < self.F_min_N else high
                limit = self.F_min_N if bad < self.F_min_N else self.F_max_N
                raise FilmClosureError(f"{self.name} load [N]", bad, limit,
                                       "beyond what the films carry within the law's positions")
        # interval k: the inner knots at or below F (0 .. n − 2, no clipping needed)
        k = np.searchsorted(self._F_inner, F, side="right")
        c3, c2, c1, c0, F_k, inv_dF = self._rows[k].T
        t = (F - F_k) * inv_dF
        x = ((c3 * t + c2) * t + c1) * t + c0
        return x, ((3.0 * c3 * t + 2.0 * c2) * t + c1) * inv_dF


@dataclass(frozen=True)
class InstalledBearing:
    """A bearing acting on the shaft: its law, orientation and position datum.

    Parameters
    ----------
    law : AxialForceLaw
    name : str
    orientation : int, optional
        s_i = ±1; None: the default of the load mode (module docstring).
    reference_position_m : float, optional
        Collar position at u = 0 with the housing at rest [m]; None: the zero-load position.
    """

    law: AxialForceLaw
    name: str = "bearing"
    orientation: int | None = None
    """s_i = ±1; None: the default of the load mode (module docstring)."""
    reference_position_m: float | None = None
    """Collar position at u = 0 with the housing at rest [m]; None: the zero-load position."""


@dataclass(frozen=True)
class LinearisedAxial:
    """Linearised shaft mode at the static equilibrium: ω_n = √(k/m), ζ = c/(2√(k·m)).

    The same values as solvers.linear.linear_modes for one DOF, on both sides of ζ = 1.

    Attributes
    ----------
    stiffness_N_m : float
        k = ∂f/∂u [N/m].
    damping_N_s_m : float
        c = ∂f/∂u' [N·s/m].
    natural_frequency_Hz : float
        √(k/m)/(2π) [Hz].
    damping_ratio : float
        ζ = c/(2√(km)) [-].
    """

    stiffness_N_m: float
    damping_N_s_m: float
    natural_frequency_Hz: float
    damping_ratio: float


@dataclass(frozen=True)
class OneMassAxialModel:
    """Lumped shaft mass on any number of bearings in parallel: a MechanicalSystem (1 DOF).

    Parameters
    ----------
    mass_kg : float
        Shaft mass m [kg].
    bearings : sequence of InstalledBearing or AxialForceLaw
        The bearings (bearing #1 first: it is on the loader in loader mode).
    static_load_N : float
        F_stat [N] (module docstring for the two load modes).
    load_mode : str
        "loader" or "shaft".
    excitation_N : float
        A0 [N] of A0·sin(ωt) on the shaft.

    Attributes
    ----------
    n_dof : int
        Degrees of freedom: 1, the shaft position u [m].
    """

    mass_kg: float
    bearings: tuple[InstalledBearing, ...]
    static_load_N: float = 0.0
    load_mode: str = "loader"
    excitation_N: float = 0.0
    n_dof: int = field(default=1, init=False)

    def __post_init__(self):
        if not (np.isfinite(self.mass_kg) and self.mass_kg > 0):
            raise InputError("mass_kg", self.mass_kg, "must be finite and > 0")
        if self.load_mode not in LOAD_MODES:
            raise InputError("load_mode", self.load_mode, f"must be one of {LOAD_MODES}")
        bearings = tuple(b if isinstance(b, InstalledBearing) else InstalledBearing(b)
                         for b in self.bearings)
        if not bearings:
            raise InputError("bearings", self.bearings, "at least one bearing is needed")
        if self.load_mode == "loader" and len(bearings) < 2 and self.static_load_N != 0:
            raise InputError("load_mode", self.load_mode,
                             "a loader on bearing #1 needs a second bearing to react the load")
        for name in ("static_load_N", "excitation_N"):
            if not np.isfinite(getattr(self, name)):
                raise InputError(name, getattr(self, name), "must be finite")
        object.__setattr__(self, "bearings", bearings)
        s, xr_ = [], []
        for i, b in enumerate(bearings):
            o = b.orientation
            if o is None:
                o = 1 if (self.load_mode == "loader" and i == 0 and len(bearings) > 1) else -1
            if o not in (1, -1):
                raise InputError(f"bearings[{i}].orientation", o, "must be +1 or -1")
            s.append(o)
            x0 = b.reference_position_m
            if x0 is None:
                x0 = floating_position(b.law)
            xr_.append(position_for_force(b.law, 0.0, b.name) if x0 is None else float(x0))
        object.__setattr__(self, "_s", np.array(s, dtype=float))
        object.__setattr__(self, "_xref", np.array(xr_))
        object.__setattr__(self, "_dom", np.array([law_domain(b.law) for b in bearings]))
        u, h = self._static_state(self.static_load_N)
        object.__setattr__(self, "_u_eq", u)
        object.__setattr__(self, "_h", h)

    # -- MechanicalSystem ---------------------------------------------------------------------
    @property
    def mass_matrix(self) -> np.ndarray:
        return np.array([[self.mass_kg]])

    @property
    def static_force(self) -> np.ndarray:
        return np.array([self.static_load_N if self.load_mode == "shaft" else 0.0])

    @property
    def excitation(self) -> np.ndarray:
        return np.array([self.excitation_N])

    @cached_property
    def force_scale_N(self) -> float:
        """Force level for solver tolerances [N]: the load, the excitation, or the bearings'
        force a quarter of the way into their position range, whichever is largest."""
        lev = [abs(float(np.ravel(b.law.force(lo + 0.25 * (hi - lo))[0])[0]))
               for b, (lo, hi) in zip(self.bearings, self._dom)]
        return max(abs(self.static_load_N), abs(self.excitation_N), *lev, 1.0)

    @property
    def reference_position(self) -> np.ndarray:
        return np.array([self._u_eq])

    def collar_positions(self, u, h=None) -> np.ndarray:
        """x_i for shaft positions u: shape ``(n_bearings, *u.shape)``."""
        h = self._h if h is None else h
        u = np.asarray(u, dtype=float)
        return self._xref.reshape((-1,) + (1,) * u.ndim) + self._s.reshape(
            (-1,) + (1,) * u.ndim) * (u[None] - np.reshape(h, (-1,) + (1,) * u.ndim))

    @cached_property
    def _assembly(self) -> Assembly:
        """The model in the one assembly (models/assembly.py), the elements of its chain
        preset (:meth:`as_chain`): the shaft mass and each bearing's film between the shaft
        and that bearing's housing, a held DOF at h_i (the loader's offset, else at rest)."""
        housings = [f"housing {i}" for i in range(len(self.bearings))]
        elements = [point_mass("shaft", self.mass_kg)]
        elements += [AxialFilm(h, "shaft", b.law, float(self._xref[i]), int(self._s[i]), b.name)
                     for i, (h, b) in enumerate(zip(housings, self.bearings))]
        return Assembly(["shaft"] + housings, elements, coordinates=[("shaft",)])

    def _held(self, h, h_rate):
        """The assembly's held state with the housings at h, moving at h_rate ((n_b,), or
        (n_b, N) one per sample)."""
        n_p = len(self._assembly.dof_names)
        positions = np.zeros((n_p,) + np.shape(h)[1:])
        positions[1:-1] = h
        rates = np.zeros((n_p,) + np.shape(h)[1:])
        rates[1:-1] = np.reshape(h_rate, np.shape(h_rate) + (1,) * (np.ndim(h) - np.ndim(h_rate)))
        return self._assembly.held_state(positions, rates)

    @cached_property
    def _held_rest(self):
        """The held state with the housings at rest at h (no film rates: the same forces as
        zero rates, one addition fewer per call)."""
        n_p = len(self._assembly.dof_names)
        positions = np.zeros(n_p)
        positions[1:-1] = self._h
        return self._assembly.held_state(positions)

    def _forces(self, x, v, h, h_rate):
        """f, ∂f/∂u, ∂f/∂u' at shaft states x, v (1, ...) with the housings at h, moving at
        h_rate ((n_b,), or (n_b, N) one per sample)."""
        return self._forces_held(x, v, self._held(h, h_rate))

    def _forces_held(self, x, v, held):
        """f, ∂f/∂u, ∂f/∂u' (protocol shapes, of the shape of x[0]) at a held state."""
        if isinstance(x, np.ndarray) and x.ndim == 2 and x.shape == np.shape(v):  # (1, N)
            return self._assembly.internal_force(x, v, held)
        u, ud = x[0], v[0]
        shape = np.shape(u)
        f, dfdx, dfdv = self._assembly.internal_force(np.reshape(u, (1, -1)),
                                                      np.reshape(ud, (1, -1)), held)
        return (f.reshape((1,) + shape), dfdx.reshape((1, 1) + shape),
                dfdv.reshape((1, 1) + shape))

    def internal_force(self, x, v):
        """f = −Σ s_i·[F_i(x_i) − C_i(x_i)·x_i'] and its Jacobians (protocol shapes)."""
        if (type(x) is np.ndarray and type(v) is np.ndarray and x.ndim == 2
                and x.shape == v.shape and x.dtype == v.dtype == np.float64):
            return self._assembly.internal_force(x, v, self._held_rest)  # (1, N): the AFT's
        return self._forces_held(np.asarray(x, float), np.asarray(v, float), self._held_rest)

    @cached_property
    def force_jumps(self) -> tuple | None:
        """The jumps of f at the shaft positions where a bearing's law jumps
        (bearing.force_law.law_jumps: a starved side's dry end), as solvers.system.ForceJump,
        None when no law jumps inside its domain.

        Bearing i's collar x_i = x_i,ref + s_i·(u − h_i) reaches its law's jump x_j at
        u_j = h_i + (x_j − x_i,ref)/s_i; f_i = −s_i·F_i(x_i) + C_i(x_i)·u', so crossing u_j
        upwards f jumps by −ΔF (either orientation) and ∂f/∂u' by s_i·ΔC, with ΔF, ΔC the law's
        jumps F(x_j⁺) − F(x_j⁻), C(x_j⁺) − C(x_j⁻). At the model's own static load (housing
        offsets h).

        Returns
        -------
        tuple of ForceJump or None
        """
        from thrustdyn.bearing.force_law import law_jumps
        from thrustdyn.solvers.system import ForceJump

        out = []
        for i, b in enumerate(self.bearings):
            lo, hi = self._dom[i]
            for jump in law_jumps(b.law):
                if not lo < jump.position_m < hi:
                    continue
                u = self._h[i] + (jump.position_m - self._xref[i]) / self._s[i]
                out.append(ForceJump(0, float(u), np.array([-jump.force_N]),
                                     np.array([[self._s[i] * jump.damping_N_s_m]])))
        return tuple(sorted(out, key=lambda j: j.position_m)) or None

    @cached_property
    def force_kinks(self) -> tuple | None:
        """The shaft positions where a bearing's law has a kink (bearing.force_law.law_kinks:
        a starved side's onset of starvation, F and C continuous, their slopes jumping), as
        solvers.system.ForceKink, None when no law declares one inside its domain.

        Bearing i's collar x_i = x_i,ref + s_i·(u − h_i) reaches the kink x_k at
        u_k = h_i + (x_k − x_i,ref)/s_i (as :attr:`force_jumps`), at the model's own static
        load (housing offsets h).

        Returns
        -------
        tuple of ForceKink or None
        """
        from thrustdyn.bearing.force_law import law_kinks
        from thrustdyn.solvers.system import ForceKink

        out = []
        for i, b in enumerate(self.bearings):
            lo, hi = self._dom[i]
            for x in law_kinks(b.law):
                if lo < x < hi:
                    out.append(ForceKink(0, float(self._h[i] + (x - self._xref[i]) / self._s[i])))
        return tuple(sorted(out, key=lambda k: k.position_m)) or None

    def gaps(self, x) -> np.ndarray:
        """Margins to the edge of each law's positions [m]: 2 per bearing (films if analytic).

        At the model's own static load (housing offsets ``housing_offsets_m``); under a load
        law, :meth:`at_load` gives them with the loader's housing at the current load.
        Affine in u: [s_i·u + (x_i,ref − s_i·h_i − lo_i); −s_i·u + (hi_i − x_i,ref + s_i·h_i)].

        Parameters
        ----------
        x : numpy.ndarray
            Shaft positions u [m], shape (1, N).

        Returns
        -------
        numpy.ndarray
            (2·n_b, N) margins [m]: the lower ones of every bearing, then the upper ones.
        """
        x = np.asarray(x, float)
        if x.ndim == 2:  # (1, N): the affine map, two operations
            slope, offset = self._gap_map
            return slope * x + offset
        X = self.collar_positions(x[0])
        lo, hi = self._dom[:, 0:1], self._dom[:, 1:2]
        return np.concatenate([X - lo, hi - X], axis=0)

    @cached_property
    def _gap_map(self):
        return np.concatenate([self._s, -self._s])[:, None], self._gap_offset(self._h[:, None])

    def _gap_offset(self, h):
        """The constant part of the gaps for housing offsets h (n_b, N) [m]: (2·n_b, N)."""
        a = self._xref[:, None] - self._s[:, None] * h
        return np.concatenate([a - self._dom[:, 0:1], self._dom[:, 1:2] - a])

    @cached_property
    def _clearances(self) -> np.ndarray:
        return np.array([float(b.law.clearance_m) for b in self.bearings])[:, None]

    def _films_at(self, u, h):
        """Direct and reverse films (2·n_b, N) [m] at shaft positions u (N,), housings h
        (n_b, 1) or (n_b, N)."""
        X = self._xref[:, None] + self._s[:, None] * (u[None] - h)
        return np.concatenate([X, self._clearances - X], axis=0)

    def films(self, x) -> np.ndarray:
        """Direct and reverse films x_i, cl_i − x_i of every bearing [m], (2·n_b, N).

        At the model's own static load; :meth:`at_load` gives them under a load law.

        Parameters
        ----------
        x : numpy.ndarray
            Shaft positions u [m], shape (1, N).

        Returns
        -------
        numpy.ndarray
            (2·n_b, N) films [m]: the direct films, then the reverse films.
        """
        u = np.asarray(x, float).reshape(-1)
        return self._films_at(u, self._h[:, None])

    # -- static state -----------------------------------------------------------------------
    def _u_interval(self, idx, h) -> tuple[float, float]:
        lo, hi = -np.inf, np.inf
        for i in idx:
            a = (self._dom[i] - self._xref[i]) / self._s[i] + h[i]
            lo, hi = max(lo, a.min()), min(hi, a.max())
        return lo, hi

    def _static_state(self, load_N: float):
        """(u_eq, housing offsets h) carrying load_N (module docstring)."""
        nb = len(self.bearings)
        h = np.zeros(nb)
        if self.load_mode == "shaft" or nb < 2:
            idx, target = range(nb), (load_N if self.load_mode == "shaft" else 0.0)
        else:
            idx, target = range(1, nb), load_N

        def g(u):  # −Σ s_i F_i(x_i(u)) − target (increasing in u)
            X = self.collar_positions(np.array([u]), h)
            return sum(-self._s[i] * float(np.ravel(self.bearings[i].law.force(X[i])[0])[0]) for i in idx) - target

        if load_N == 0.0 and self._in_a_band_at_rest():
            return 0.0, h  # the stated zero-load state: housings at rest, collars at their datums
        lo, hi = self._u_interval(idx, h)
        eps = 1e-12 * (hi - lo)
        g_lo, g_hi = g(lo + eps), g(hi - eps)
        if g_lo > 0 or g_hi < 0:
            raise FilmClosureError("static load [N]", float(load_N), None,
                                   "the bearings cannot carry it within their films")
        u = brentq(g, lo + eps, hi - eps, xtol=1e-15 * (hi - lo), rtol=1e-15, maxiter=300)
        if self.load_mode == "loader" and nb >= 2:
            b0 = self.bearings[0]
            x1 = position_for_force(b0.law, self._s[0] * load_N, b0.name)
            h[0] = u - self._s[0] * (x1 - self._xref[0])
        return u, h

    def _in_a_band_at_rest(self) -> bool:
        """Whether some bearing's collar datum lies inside its dead band: at zero load the
        static state is then stated, not solved (u = 0, every housing at rest, every collar at
        its datum: a dead band's centre, else the law's zero-force position), since a band
        leaves the shaft (and the loader's housing) free to move through it."""
        for b, x in zip(self.bearings, self._xref):
            band = getattr(b.law, "dead_band_m", None)
            if band is not None and band[0] < x < band[1]:
                return True
        return False

    @property
    def floats(self) -> bool:
        """True at zero static load when every bearing's collar datum lies strictly inside its
        law's dead band (no film force there): the zero-load static state is then a set, and
        the model's is the stated floating state u = 0, h = 0 (:func:`floating_position`)."""
        if self.static_load_N != 0.0:
            return False
        for b, x in zip(self.bearings, self._xref):
            band = getattr(b.law, "dead_band_m", None)
            if band is None or not band[0] < x < band[1]:
                return False
        return True

    @property
    def equilibrium_position_m(self) -> float:
        """Static shaft position u_eq [m]."""
        return float(self._u_eq)

    @property
    def housing_offsets_m(self) -> np.ndarray:
        """h_i [m] (the loader offset of bearing #1 in loader mode, zeros otherwise)."""
        return self._h.copy()

    def linearised(self) -> LinearisedAxial:
        """Stiffness, damping, natural frequency [Hz] and damping ratio at the equilibrium
        (solvers.linear.linear_modes_at, one DOF).

        Returns
        -------
        LinearisedAxial
        """
        from thrustdyn.solvers.linear import linear_modes_at

        modes = linear_modes_at(self, np.array([self._u_eq]))
        return LinearisedAxial(float(modes.stiffness_N_m[0, 0]), float(modes.damping_N_s_m[0, 0]),
                               float(modes.natural_frequency_Hz[0]),
                               float(modes.damping_ratio[0]))

    def with_static_load(self, load_N: float) -> "OneMassAxialModel":
        """The same model at another static load (datums kept)."""
        return OneMassAxialModel(self.mass_kg, self._fixed_bearings(), float(load_N),
                                 self.load_mode, self.excitation_N)

    def with_excitation(self, excitation_N: float) -> "OneMassAxialModel":
        return OneMassAxialModel(self.mass_kg, self._fixed_bearings(), self.static_load_N,
                                 self.load_mode, float(excitation_N))

    def _fixed_bearings(self):
        return tuple(InstalledBearing(b.law, b.name, int(self._s[i]), float(self._xref[i]))
                     for i, b in enumerate(self.bearings))

    def as_chain(self, housing_mass_kg: float = 1.0, static_tolerance_N: float = 1e-9):
        """The model as a preset of the axial chain: :func:`one_mass_chain_preset` with the
        model's bearings, orientations and reference positions, so the chain has the model's
        static equilibrium, films and forces (to the tolerance of its static solver).

        Parameters
        ----------
        housing_mass_kg : float
            Mass of bearing #1's housing [kg] (held by the rigid loader: not a DOF).
        static_tolerance_N : float
            The chain's relative static tolerance (AxialChain.static_tolerance_N).

        Returns
        -------
        AxialChain
        """
        return one_mass_chain_preset(self.mass_kg, self._fixed_bearings(), self.static_load_N,
                                     self.load_mode, self.excitation_N,
                                     housing_mass_kg=housing_mass_kg,
                                     static_tolerance_N=static_tolerance_N)

    # -- time-varying static load (LoadControlled protocol of solvers/system.py) ----------------
    def _newton_position(self, i, target_N, x_start):
        """x with F_i(x) = target by Newton from x_start (3–4 iterations when warm)."""
        law = self.bearings[i].law
        lo, hi = self._dom[i]
        x = x_start
        tol = 1e-12 * law.clearance_m
        for _ in range(30):
            F, dF = law.force(x)
            F, dF = np.asarray(F).item(), np.asarray(dF).item()
            dx = (target_N - F) / dF
            x_new = min(max(x + dx, 0.5 * (x + lo)), 0.5 * (x + hi))  # stay inside the domain
            if abs(x_new - x) <= tol:
                return x_new, dF
            x = x_new
        return position_for_force(law, target_N, self.bearings[i].name), float(
            np.ravel(law.force(position_for_force(law, target_N))[1])[0])

    @cached_property
    def _inverse_laws(self):
        """Per bearing, the inverse x_i(F) of its law (LawInverse, a verified Hermite table)."""
        return tuple(LawInverse(b.law, tuple(self._dom[i]), b.name)
                     for i, b in enumerate(self.bearings))

    def _loader_state(self, load_N: float):
        """(h_1, dh_1/dF) at load F (a float, or an array of loads) for the loader mode.

        x_1 = F_1⁻¹(s_1·F) and, with one reacting bearing, x_2 = F_2⁻¹(−s_2·F), from the
        tabulated inverses of the laws (LawInverse: no iteration per call); u = (x_2 −
        x_2,ref)/s_2 + h_2; h_1 = u − s_1·(x_1 − x_1,ref), dh_1/dF = du/dF − s_1·dx_1/dF.
        Several reacting bearings: :meth:`_loader_state_newton`.
        """
        if len(self.bearings) != 2:
            if np.ndim(load_N):
                return tuple(np.array(a) for a in zip(*(self._loader_state_newton(float(L))
                                                          for L in load_N)))
            return self._loader_state_newton(load_N)
        s = self._s
        inv1, inv2 = self._inverse_laws
        x1, dx1 = inv1(s[0] * load_N)
        x2, dx2 = inv2(-s[1] * load_N)
        u = (x2 - self._xref[1]) / s[1] + self._h[1]
        du = -dx2  # d/dF of (x_2(−s_2 F) − x_2,ref)/s_2 = −dx_2/dF_2
        h1 = u - s[0] * (x1 - self._xref[0])
        return h1, du - dx1  # s_1·d x_1(s_1 F)/dF = s_1²·dx_1/dF_1

    def _loader_state_newton(self, load_N: float):
        """(h_1, dh_1/dF) at load F for the loader mode, warm-started from the last call.

        x_1 solves F_1(x_1) = s_1·F; the shaft position u solves −Σ_{i≥2} s_i F_i(x_i(u)) = F
        (one reacting bearing: x_2 = F_2⁻¹(−s_2 F) directly; several: Newton on u);
        h_1 = u − s_1·(x_1 − x_1,ref); dh_1/dF = du/dF − s_1·dx_1/dF.
        """
        warm = self.__dict__.setdefault("_warm", {})
        s = self._s
        x1, dF1 = self._newton_position(0, s[0] * load_N, warm.get("x1", self._xref[0]))
        if len(self.bearings) == 2:
            x2, dF2 = self._newton_position(1, -s[1] * load_N, warm.get("x2", self._xref[1]))
            u = (x2 - self._xref[1]) / s[1] + self._h[1]
            du = 1.0 / -dF2
            warm["x2"] = x2
        else:
            u = warm.get("u", self._u_eq)
            for _ in range(30):
                X = self.collar_positions(np.array([u]))
                g, k = -load_N, 0.0
                for i in range(1, len(self.bearings)):
                    F, dF = self.bearings[i].law.force(X[i])
                    g += -s[i] * float(np.ravel(F)[0])
                    k += -float(np.ravel(dF)[0])
                step = -g / k
                u += step
                if abs(step) <= 1e-13 * self.bearings[0].law.clearance_m:
                    break
            du = 1.0 / k
            warm["u"] = u
        warm["x1"] = x1
        h1 = u - s[0] * (x1 - self._xref[0])
        return h1, du - s[0] * (s[0] / dF1)

    def static_force_at_load(self, load_N) -> np.ndarray:
        """f_static at load_N [N]: (1,) for a float, (1, N) for an array of loads."""
        load = np.asarray(load_N, dtype=float)
        return (load if self.load_mode == "shaft" else np.zeros_like(load))[None]

    def housings_at_load(self, load_N, load_rate_N_s=0.0):
        """Housing offsets and their velocities at static load(s) load_N.

        Loader mode (two bearings or more): bearing #1's housing h_1(F) carries F into the
        shaft (:meth:`_loader_state`), moving at dh_1/dF·F'; the others are at rest. Shaft
        mode: the housings are at rest (zeros).

        Parameters
        ----------
        load_N : float or numpy.ndarray
            Static load F [N], or (N,) loads (one per sample).
        load_rate_N_s : float or numpy.ndarray
            dF/dt [N/s], of the shape of load_N.

        Returns
        -------
        h, h_rate : numpy.ndarray
            (n_b, N) offsets [m] and velocities [m/s] (N = 1 for a float load).
        """
        load = np.atleast_1d(np.asarray(load_N, dtype=float))
        h = np.repeat(self._h[:, None], load.size, axis=1)
        rate = np.zeros_like(h)
        if self.load_mode == "loader" and len(self.bearings) >= 2:
            if load.size == 1:
                h1, dh = self._loader_state(float(load[0]))
            else:
                h1, dh = self._loader_state(load)
            h[0] = h1
            rate[0] = dh * np.asarray(load_rate_N_s, dtype=float)
        return h, rate

    def at_load(self, load_N, load_rate_N_s=0.0) -> "OneMassAtLoad":
        """The model held at static load(s) load_N (LoadControlledSystem.at_load).

        The housing offsets are computed once here, for every sample of a time grid; the
        view's internal force, gaps and films are then those at that load.

        Parameters
        ----------
        load_N : float or numpy.ndarray
            Static load [N], or (N,) loads (one per sample of the states it is given).
        load_rate_N_s : float or numpy.ndarray
            dLoad/dt [N/s], of the shape of load_N.

        Returns
        -------
        OneMassAtLoad
        """
        h, rate = self.housings_at_load(load_N, load_rate_N_s)
        return OneMassAtLoad(self, load_N, h, rate)

    def internal_force_at_load(self, x, v, load_N, load_rate_N_s=0.0):
        """Internal force with the static load load_N applied (loader: housing offset h_1(F));
        load_N and load_rate_N_s are floats or (N,) arrays, one per sample."""
        if self.load_mode == "shaft" or len(self.bearings) < 2:
            return self.internal_force(x, v)
        x, v = np.asarray(x, float), np.asarray(v, float)
        if np.ndim(load_N):  # one load per sample: housing offsets and rates (n_b, N)
            h, rate = self.housings_at_load(load_N, load_rate_N_s)
            return self._forces(x, v, h, rate)
        h = self._h.copy()
        rate = np.zeros(len(self.bearings))
        h[0], dh = self._loader_state(float(load_N))
        rate[0] = dh * load_rate_N_s
        return self._forces(x, v, h, rate)

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        lin = self.linearised()
        return xr.Dataset(
            {"housing_offset": ("bearing", self._h, {"units": "m"}),
             "orientation": ("bearing", self._s),
             "reference_position": ("bearing", self._xref, {"units": "m"}),
             "collar_position": ("bearing", self.collar_positions(np.array(self._u_eq)),
                                 {"units": "m"})},
            coords={"bearing": [b.name for b in self.bearings]},
            attrs={"mass_kg": self.mass_kg, "static_load_N": self.static_load_N,
                   "load_mode": self.load_mode, "excitation_N": self.excitation_N,
                   "equilibrium_position_m": self._u_eq,
                   "natural_frequency_Hz": lin.natural_frequency_Hz,
                   "damping_ratio": lin.damping_ratio, "stiffness_N_m": lin.stiffness_N_m},
        )


def one_mass_chain_preset(mass_kg: float, bearings, static_load_N: float = 0.0,
                          load_mode: str = "loader", excitation_N: float = 0.0, *,
                          housing_mass_kg: float = 1.0, static_tolerance_N: float = 1e-9):
    """The paper's one-mass model as a preset of the axial chain (models/axial/chain.py).

    One shaft mass ``"shaft"`` and the bearing films; in loader mode with two bearings or
    more, bearing #1's pads on a housing ``"housing-<name>"`` held by a rigid loader
    ``"loader"`` delivering F_stat, the others on ground; in shaft mode (or with one bearing)
    every bearing on ground, and in shaft mode the thrust F_stat on the shaft. Orientations
    and reference positions as :class:`OneMassAxialModel` (module docstring).

    Parameters
    ----------
    mass_kg : float
        Shaft mass m [kg].
    bearings : sequence of InstalledBearing or AxialForceLaw
        The bearings (bearing #1 first).
    static_load_N : float
        F_stat [N].
    load_mode : {"loader", "shaft"}
        Where the static load acts.
    excitation_N : float
        A0 [N] of A0·sin(ωt) on the shaft.
    housing_mass_kg : float
        Mass of bearing #1's housing [kg] (held by the rigid loader: not a DOF).
    static_tolerance_N : float
        AxialChain.static_tolerance_N.

    Returns
    -------
    AxialChain
        Film links named after the bearings (numbered ``-1``, ``-2``, ... when two share a
        name).
    """
    from thrustdyn.models.axial.chain import GROUND, AxialChain, FilmLink, LoaderLink, Mass

    if load_mode not in LOAD_MODES:
        raise InputError("load_mode", load_mode, f"must be one of {LOAD_MODES}")
    bearings = [b if isinstance(b, InstalledBearing) else InstalledBearing(b) for b in bearings]
    loader = load_mode == "loader" and len(bearings) >= 2
    names = [b.name for b in bearings]
    if len(set(names)) < len(names):  # link names must be unique
        names = [f"{name}-{i + 1}" for i, name in enumerate(names)]
    masses = [Mass("shaft", mass_kg)]
    links = []
    for i, (name, b) in enumerate(zip(names, bearings)):
        s = b.orientation
        if s is None:
            s = 1 if (loader and i == 0) else -1
        x_ref = (position_for_force(b.law, 0.0, b.name) if b.reference_position_m is None
                 else float(b.reference_position_m))
        pads = f"housing-{name}" if (loader and i == 0) else GROUND
        if pads != GROUND:
            masses.append(Mass(pads, housing_mass_kg))
        links.append(FilmLink(name, pads, "shaft", b.law, x_ref, int(s)))
        if pads != GROUND:
            links.append(LoaderLink("loader", pads, static_load_N, math.inf))
    thrust = {"shaft": static_load_N} if load_mode == "shaft" and static_load_N else {}
    excitation = {"shaft": excitation_N} if excitation_N else {}
    return AxialChain(tuple(masses), tuple(links), thrust, excitation, static_tolerance_N)


class OneMassAtLoad:
    """A OneMassAxialModel held at static load(s): its housings where the load puts them.

    What the time integrators evaluate on a grid of times: the loader's housing offsets
    depend on the load only, so they are computed once per grid (``OneMassAxialModel.at_load``)
    and every Newton iteration's force, and every gap and film check, uses them. With a
    float load it is a MechanicalSystem (one DOF) at that load, rate included.

    Parameters
    ----------
    model : OneMassAxialModel
        The model.
    load_N : float or numpy.ndarray
        The static load(s) [N].
    housing_m : numpy.ndarray
        (n_b, N) housing offsets h_i [m] (N = 1: every sample).
    housing_rate_m_s : numpy.ndarray
        (n_b, N) housing velocities [m/s].
    """

    n_dof = 1

    def __init__(self, model: OneMassAxialModel, load_N, housing_m, housing_rate_m_s):
        self.model, self.load_N = model, load_N
        self.housing_m, self.housing_rate_m_s = housing_m, housing_rate_m_s
        self.mass_matrix, self.excitation = model.mass_matrix, model.excitation
        # f_static at the load(s): (1,) for a float load, (1, N) for one load per sample
        self.static_force = np.asarray(model.static_force_at_load(load_N), dtype=float)
        self.force_scale_N = max(model.force_scale_N, float(np.max(np.abs(load_N))))
        self.reference_position = model.reference_position
        self._rate = housing_rate_m_s if np.ndim(load_N) else housing_rate_m_s[:, 0]
        self._offset = model._gap_offset(housing_m)
        self._held_state = model._held(housing_m, self._rate)
        self._slope = model._gap_map[0]

    def samples(self, columns) -> "OneMassAtLoad":
        """The view at a subset of its samples (no new housing solve).

        Parameters
        ----------
        columns : slice or numpy.ndarray
            The samples kept (an array of loads held; a float load keeps its one housing).

        Returns
        -------
        OneMassAtLoad
        """
        if not np.ndim(self.load_N):
            return self
        view = object.__new__(OneMassAtLoad)
        view.__dict__.update(self.__dict__)
        view.load_N = np.asarray(self.load_N)[columns]
        view.housing_m, view._rate = self.housing_m[:, columns], self._rate[:, columns]
        view.housing_rate_m_s = view._rate
        view._offset = self._offset[:, columns]
        view._held_state = self.model._held(view.housing_m, view._rate)
        view.static_force = self.static_force[:, columns]
        return view

    def internal_force(self, x, v):
        """f, ∂f/∂u, ∂f/∂u' at the held load (OneMassAxialModel.internal_force).

        Parameters
        ----------
        x, v : numpy.ndarray
            (1, N) shaft positions [m] and velocities [m/s].

        Returns
        -------
        tuple of numpy.ndarray
            f (1, N) [N], df/dx (1, 1, N) [N/m], df/dv (1, 1, N) [N·s/m].
        """
        return self.model._forces_held(np.asarray(x, float), np.asarray(v, float),
                                       self._held_state)

    def gaps(self, x) -> np.ndarray:
        """Margins to the edge of each law's positions [m], (2·n_b, N), at the held load.

        Parameters
        ----------
        x : numpy.ndarray
            (1, N) shaft positions [m].

        Returns
        -------
        numpy.ndarray
            (2·n_b, N) margins [m] (OneMassAxialModel.gaps).
        """
        u = np.asarray(x, float).reshape(1, -1)
        return self._slope * u + self._offset

    def films(self, x) -> np.ndarray:
        """Direct and reverse films of every bearing [m], (2·n_b, N), at the held load.

        Parameters
        ----------
        x : numpy.ndarray
            (1, N) shaft positions [m].

        Returns
        -------
        numpy.ndarray
            (2·n_b, N) films [m] (OneMassAxialModel.films).
        """
        return self.model._films_at(np.asarray(x, float).reshape(-1), self.housing_m)
