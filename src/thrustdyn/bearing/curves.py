"""BearingCurves: per-side tables and the bearing's force law F(x), C(x) (AxialForceLaw).

Per side (N_pads pads): load W_side(s) and squeeze damping C_side(s) tabulated against the side's
collar position s (the pivot film, or film − pivot deflection when the pivots are compliant).
With x from the direct side:

    F(x) = W_dir(x) − W_rev(cl − x),   dF/dx = W_dir'(x) + W_rev'(cl − x) < 0   (eq. 3-4)
    C(x) = C_dir(x) + C_rev(cl − x) > 0,  dC/dx = C_dir'(x) − C_rev'(cl − x)    (eq. 5-7)

tilt_mode states which damping the tables hold: "free" (massless pads re-equilibrating during the
squeeze, the quasi-static ω → 0 limit of the condensed pad impedance) or "frozen" (tilts held,
ω → ∞). Interpolation is log-log per side (interpolation.py); positions outside the tables or
outside (0, cl) raise InputError. A supplied side starving inside its table has a kink at the
onset of starvation (the film where the flooded demand equals the supply: W(h) flooded below,
the starved branch above, with different slopes); it is a table node
(``SideTable.onset_position_m``) and each column is interpolated in two pieces joined there.

A directed supply's side carries a film only up to the end of its starved branch, where the
free pad's film equilibrium ends at a fold (README "Oil supply"): beyond its last position such
a side (``SideTable.dry_beyond``) gives zero load and zero squeeze damping, so F(x), C(x) and
k(x) cover the whole float. Where neither side carries a film the collar floats in a dead band
(``BearingCurves.dead_band_m``) with F = 0; at a side's last node F(x) jumps by that side's
load there (no smoothing; continuous where that load has gone to zero). Loads between the
jump's two values have no static position. This holds in both tilt modes: with free massless
pads the squeeze damping of a starved side may turn negative before its film ends; the table
goes on (a signed interpolant for that column, ``interpolation.SignedLogCurve``), the negative
damping being a result (``BearingCurves.negative_damping_um``), not the table's end.
"""

from __future__ import annotations

import dataclasses
import functools
import json
from typing import TYPE_CHECKING

import numpy as np

from thrustdyn.bearing.interpolation import LogLogCurve, table_curve
from thrustdyn.errors import InputError
from thrustdyn.units import m_to_um

if TYPE_CHECKING:  # imported where used: a cached command starts without xarray
    import xarray as xr

TILT_MODES = ("free", "frozen")

# name -> (units, description) of the per-side table columns
SIDE_COLUMNS = {
    "position_m": ("m", "collar position seen by the side (film at pivot − pivot deflection)"),
    "film_m": ("m", "film thickness at the pivot"),
    "load_N": ("N", "load of the side (all its pads)"),
    "damping_N_s_m": ("N s m-1", "squeeze damping of the side (all its pads), tilt_mode"),
    "damping_frozen_N_s_m": ("N s m-1", "squeeze damping at frozen tilt"),
    "damping_free_N_s_m": ("N s m-1", "squeeze damping with free (massless) pads"),
    "h_min_m": ("m", "smallest film on a pad"),
    "p_max_Pa": ("Pa", "largest pressure on a pad"),
    "T_max_K": ("K", "largest film temperature on a pad"),
}
OPTIONAL_SIDE_COLUMNS = {
    "Re_max": ("1", "largest local Reynolds number rho Omega r h / mu on a pad"),
}
"""Columns a table may lack (tables built by hand, files written before the column)."""


@dataclasses.dataclass(frozen=True, eq=False)
class SideTable:
    """One side's tabulated curve, ascending in position; every column a 1-D array.

    Attributes
    ----------
    position_m : numpy.ndarray
        Collar position seen by the side, s = h − δ_pivot [m].
    film_m : numpy.ndarray
        Film at the pivot h [m].
    load_N : numpy.ndarray
        Load of the side (all its pads) [N].
    damping_N_s_m : numpy.ndarray
        Squeeze damping of the side in the table's tilt mode [N·s/m].
    damping_frozen_N_s_m, damping_free_N_s_m : numpy.ndarray
        Squeeze damping at frozen tilt and with free massless pads [N·s/m].
    h_min_m : numpy.ndarray
        Smallest film on a pad [m].
    p_max_Pa : numpy.ndarray
        Largest pressure on a pad [Pa].
    T_max_K : numpy.ndarray
        Largest film temperature on a pad [K].
    n_pads : int
        Pads of the side.
    Re_max : numpy.ndarray or None
        Largest local Reynolds number Re = ρΩrh/μ on a pad [-] (None: not tabulated).
    onset_position_m : float or None
        Position of the node at the onset of starvation [m] (one of ``position_m``), where the
        curves have a kink: each column is interpolated in two pieces joined there. None: no
        kink (flooded over the table).
    dry_beyond : bool
        True when the side carries no film beyond its last position (a directed supply's
        starved branch ends there): zero load and damping there. False: positions beyond the
        table are refused (never extrapolated).
    splines : dict or None
        Interpolant name ("load_curve", "film_curve", "damping_curve") -> the splines of its
        pieces as scipy built them for these columns (:meth:`spline_pieces`, stored in the
        bearing cache): the interpolants are then evaluated without scipy. None (or a name
        missing): built by scipy from the columns.
    """

    position_m: np.ndarray
    film_m: np.ndarray
    load_N: np.ndarray
    damping_N_s_m: np.ndarray
    damping_frozen_N_s_m: np.ndarray
    damping_free_N_s_m: np.ndarray
    h_min_m: np.ndarray
    p_max_Pa: np.ndarray
    T_max_K: np.ndarray
    n_pads: int
    Re_max: np.ndarray | None = None
    onset_position_m: float | None = None
    dry_beyond: bool = False
    splines: dict | None = None

    def values(self, curve: str, s) -> tuple[np.ndarray, np.ndarray]:
        """Value and slope of one interpolant, zero beyond a dry end.

        Parameters
        ----------
        curve : {"load_curve", "damping_curve"}
            The interpolant.
        s : float or array_like
            Positions of the side [m].

        Returns
        -------
        y, dy_ds : numpy.ndarray
        """
        law = getattr(self, curve)
        if not self.dry_beyond:
            return law(s)
        s = np.asarray(s, dtype=float)
        wet_end = self._wet_end
        if not s.size or s.max() <= wet_end:  # every position wet (one reduction)
            return law(s)
        flat = np.atleast_1d(s)
        if flat.min() > wet_end:  # every position dry
            return np.zeros(s.shape), np.zeros(s.shape)
        wet = flat <= wet_end
        y, dy = np.zeros_like(flat), np.zeros_like(flat)
        if np.any(wet):
            y[wet], dy[wet] = law(flat[wet])
        return y.reshape(s.shape), dy.reshape(s.shape)

    @functools.cached_property
    def _wet_end(self) -> float:
        """The last wet position [m], with the interpolant's own slack (interpolation._inside)."""
        end = float(self.position_m[-1])
        return end + 1e-12 * end

    @property
    def kinks(self) -> tuple:
        """Positions where the interpolants are joined (the onset of starvation, if any) [m]."""
        return () if self.onset_position_m is None else (self.onset_position_m,)

    @functools.cached_property
    def load_curve(self):
        """Interpolant s -> (W_side [N], dW/ds [N/m]): log-log, or signed where the table ends
        at a node of zero load (a starved side whose load vanishes at its saturation film,
        ``interpolation.table_curve``)."""
        return table_curve(self.position_m, self.load_N, kinks=self.kinks,
                           pieces=self._stored("load_curve"))

    @functools.cached_property
    def film_curve(self) -> LogLogCurve:
        """Log-log interpolant s -> (h [m], dh/ds [-]): film at the pivot vs the side's position."""
        return LogLogCurve(self.position_m, self.film_m, kinks=self.kinks,
                           pieces=self._stored("film_curve"))

    @functools.cached_property
    def damping_curve(self):
        """Interpolant s -> (C_side [N·s/m], dC/ds [N·s/m²]): log-log where the damping is
        positive over the table, else signed (``interpolation.table_curve``: the free massless
        pad's damping may turn negative on a starved branch)."""
        return table_curve(self.position_m, self.damping_N_s_m, kinks=self.kinks,
                           pieces=self._stored("damping_curve"))

    INTERPOLANTS = ("load_curve", "film_curve", "damping_curve")
    """The interpolants of a table (each a property), whose splines :meth:`spline_pieces`
    gives and ``splines`` carries."""

    def _stored(self, name: str):
        return None if self.splines is None else self.splines.get(name)

    def spline_pieces(self) -> dict:
        """The splines of every interpolant (built by scipy unless given in ``splines``).

        Returns
        -------
        dict
            Name in :data:`INTERPOLANTS` -> tuple of :class:`~thrustdyn.bearing.splines.PiecewiseCubic`,
            one per piece in ascending position (the ``splines`` of an equal table).
        """
        return {name: getattr(self, name).pieces for name in self.INTERPOLANTS}

    @property
    def negative_damping_positions_m(self) -> np.ndarray:
        """Table positions where the side's squeeze damping (its tilt mode's) is < 0 [m]."""
        return self.position_m[self.damping_N_s_m < 0]

    def with_damping(self, tilt_mode: str) -> "SideTable":
        """The table carrying the damping of a tilt mode.

        Parameters
        ----------
        tilt_mode : {"free", "frozen"}
            Which damping column becomes ``damping_N_s_m``.

        Returns
        -------
        SideTable
        """
        column = self.damping_free_N_s_m if tilt_mode == "free" else self.damping_frozen_N_s_m
        splines = self.splines
        if splines is not None and not np.array_equal(column, self.damping_N_s_m):  # stale
            splines = {k: v for k, v in splines.items() if k != "damping_curve"}
        return dataclasses.replace(self, damping_N_s_m=column, splines=splines)

    def to_dataset(self, prefix: str) -> xr.Dataset:
        """The table as a Dataset with units, variables named ``{prefix}_{column}``.

        Parameters
        ----------
        prefix : str
            "direct" or "reverse".

        Returns
        -------
        xarray.Dataset
            Dimension ``{prefix}_point``; attribute ``{prefix}_n_pads``.
        """
        import xarray as xr

        dim = f"{prefix}_point"
        data = {
            f"{prefix}_{name}": xr.Variable(dim, getattr(self, name),
                                            {"units": units, "long_name": text})
            for name, (units, text) in {**SIDE_COLUMNS, **OPTIONAL_SIDE_COLUMNS}.items()
            if getattr(self, name) is not None
        }
        ds = xr.Dataset(data)
        ds.attrs[f"{prefix}_n_pads"] = int(self.n_pads)
        if self.onset_position_m is not None:
            ds.attrs[f"{prefix}_onset_position_m"] = float(self.onset_position_m)
        if self.dry_beyond:
            ds.attrs[f"{prefix}_dry_beyond"] = 1
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset, prefix: str) -> "SideTable":
        """Inverse of :meth:`to_dataset`.

        Parameters
        ----------
        ds : xarray.Dataset
            A dataset holding the columns.
        prefix : str
            "direct" or "reverse".

        Returns
        -------
        SideTable
        """
        columns = {name: np.asarray(ds[f"{prefix}_{name}"].values, dtype=float)
                   for name in SIDE_COLUMNS}
        columns.update({name: np.asarray(ds[f"{prefix}_{name}"].values, dtype=float)
                        for name in OPTIONAL_SIDE_COLUMNS if f"{prefix}_{name}" in ds})
        onset = ds.attrs.get(f"{prefix}_onset_position_m")
        return cls(**columns, n_pads=int(ds.attrs[f"{prefix}_n_pads"]),
                   onset_position_m=None if onset is None else float(onset),
                   dry_beyond=bool(ds.attrs.get(f"{prefix}_dry_beyond", 0)))


@dataclasses.dataclass(frozen=True, eq=False)
class BearingCurves:
    """Force law of a double-sided bearing from its two per-side tables (an AxialForceLaw).

    F(x) = W_dir(x) − W_rev(cl − x), C(x) = C_dir(x) + C_rev(cl − x), x from the direct side.

    Attributes
    ----------
    clearance_m : float
        Total axial float cl [m].
    direct, reverse : SideTable
        The side tables (positions x and cl − x).
    position_m : numpy.ndarray
        Collar positions at which the curves were computed [m] (for plots and tables).
    tilt_mode : {"free", "frozen"}
        Damping the tables carry.
    inputs : dict
        JSON-able description of every input (bearing, options, tilt_mode, code).
    """

    clearance_m: float
    direct: SideTable
    reverse: SideTable
    position_m: np.ndarray
    tilt_mode: str = "free"
    inputs: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        if not np.isfinite(self.clearance_m) or self.clearance_m <= 0:
            raise InputError("clearance_m", self.clearance_m, "the axial clearance must be > 0")
        if self.tilt_mode not in TILT_MODES:
            raise InputError("tilt_mode", self.tilt_mode, f"must be one of {TILT_MODES}")

    # -- domain -------------------------------------------------------------------------------
    @functools.cached_property
    def _table_range(self) -> tuple[float, float]:
        return float(self.x_min_m), float(self.x_max_m)

    @property
    def x_min_m(self) -> float:
        """Smallest collar position of the force law [m]: the direct table's first, and the
        reverse table's last unless the reverse side is dry beyond it."""
        lo = self.direct.position_m[0]
        if self.reverse.dry_beyond:
            return float(lo)
        return max(lo, self.clearance_m - self.reverse.position_m[-1])

    @property
    def x_max_m(self) -> float:
        """Largest collar position of the force law [m] (as :attr:`x_min_m`, mirrored)."""
        hi = self.clearance_m - self.reverse.position_m[0]
        if self.direct.dry_beyond:
            return float(hi)
        return min(self.direct.position_m[-1], hi)

    @property
    def dead_band_m(self) -> tuple[float, float] | None:
        """The collar positions where neither side carries a film, (low, high) [m]: beyond the
        direct side's dry end and the reverse side's; None if the films overlap (or a side is
        never dry). F = 0 and C = 0 inside."""
        if not (self.direct.dry_beyond and self.reverse.dry_beyond):
            return None
        lo = float(self.direct.position_m[-1])
        hi = float(self.clearance_m - self.reverse.position_m[-1])
        return (lo, hi) if lo < hi else None

    @property
    def dead_band_um(self) -> list[float] | None:
        """:attr:`dead_band_m` in µm, [low, high], or None."""
        band = self.dead_band_m
        return None if band is None else [m_to_um(band[0]), m_to_um(band[1])]

    @property
    def negative_damping_um(self) -> list[list[float]] | None:
        """Per side with negative squeeze damping (the tables' tilt mode) at some table node,
        the [low, high] collar positions [µm] spanning those nodes (direct side first), or
        None: a result to report with a warning (the massless free pads feed energy into the
        axial motion there), not an error."""
        spans = []
        for x in (self.direct.negative_damping_positions_m,
                  self.clearance_m - self.reverse.negative_damping_positions_m):
            if x.size:
                spans.append([m_to_um(float(x.min())), m_to_um(float(x.max()))])
        return spans or None

    def _checked(self, x_m) -> np.ndarray:
        x = np.asarray(x_m, dtype=float)
        lo, hi = self._table_range
        slack = 1e-12 * self.clearance_m
        if x.size and x.min() >= lo - slack and x.max() <= hi + slack:  # the usual case
            return np.minimum(np.maximum(x, lo), hi)
        # otherwise some position is bad: name the first one
        if not np.all(np.isfinite(x)):
            raise InputError("x_m", x_m, "collar positions must be finite")
        cl = self.clearance_m
        if np.any(x <= 0) or np.any(x >= cl):
            bad = x[(x <= 0) | (x >= cl)].ravel()[0]
            raise InputError("x_m", float(bad), f"outside the float (0, cl = {cl!r} m)")
        if np.any(x < lo - slack) or np.any(x > hi + slack):
            bad = x[(x < lo - slack) | (x > hi + slack)].ravel()[0]
            raise InputError("x_m", float(bad), f"outside the table [{lo!r}, {hi!r}] m "
                             "(recompute the curves with a smaller edge film)")
        return x  # empty: nothing to check

    # -- force law ------------------------------------------------------------------------------
    @property
    def film_curves(self) -> tuple[LogLogCurve, LogLogCurve, LogLogCurve, LogLogCurve]:
        """(W_dir, W_rev, C_dir, C_rev) interpolants: F = W_dir(x) − W_rev(cl − x),
        C = C_dir(x) + C_rev(cl − x), for callers that evaluate many laws together
        (interpolation.LogLogBank).

        Raises
        ------
        AttributeError
            When a side is dry beyond its table, or its damping changes sign (the interpolants
            alone, or a log-log bank, do not give the law there: evaluate :meth:`force` and
            :meth:`damping`).
        """
        if self.direct.dry_beyond or self.reverse.dry_beyond:
            raise AttributeError("film_curves: a side is dry beyond its table (use force/damping)")
        if not all(isinstance(getattr(t, c), LogLogCurve) for t in (self.direct, self.reverse)
                   for c in ("load_curve", "damping_curve")):
            raise AttributeError("film_curves: a side's load or damping is not > 0 over its "
                                 "table (use force/damping)")
        return (self.direct.load_curve, self.reverse.load_curve, self.direct.damping_curve,
                self.reverse.damping_curve)

    def side_laws(self) -> tuple[tuple, tuple, int]:
        """Each side's load and damping as functions of its own film, and the pads per side
        (what a pivot in series with every pad needs: bearing/pivot.py).

        Returns
        -------
        tuple
            ((W_dir, C_dir), (W_rev, C_rev), n_pads): W(h) -> (side load [N], dW/dh [N/m]),
            C(h) -> (side damping [N·s/m], dC/dh [N·s/m²]) of the side's film h [m]; n_pads
            of the direct side.
        """
        return ((self.direct.load_curve, self.direct.damping_curve),
                (self.reverse.load_curve, self.reverse.damping_curve), int(self.direct.n_pads))

    def side_load(self, x_m) -> tuple[np.ndarray, np.ndarray]:
        """Loads of the two sides, each of a whole side.

        Parameters
        ----------
        x_m : float or array_like
            Collar positions in [x_min_m, x_max_m] [m].

        Returns
        -------
        w_dir, w_rev : numpy.ndarray
            W_dir(x) and W_rev(cl − x) [N].

        Raises
        ------
        InputError
            For positions outside the table or the float.
        """
        x = self._checked(x_m)
        return (self.direct.values("load_curve", x)[0],
                self.reverse.values("load_curve", self.clearance_m - x)[0])

    def side_damping(self, x_m) -> tuple[np.ndarray, np.ndarray]:
        """Squeeze damping of the two sides.

        Parameters
        ----------
        x_m : float or array_like
            Collar positions [m].

        Returns
        -------
        c_dir, c_rev : numpy.ndarray
            C_dir(x) and C_rev(cl − x) [N·s/m].
        """
        x = self._checked(x_m)
        return (self.direct.values("damping_curve", x)[0],
                self.reverse.values("damping_curve", self.clearance_m - x)[0])

    def force(self, x_m) -> tuple[np.ndarray, np.ndarray]:
        """Net film force on the collar, F(x) = W_dir(x) − W_rev(cl − x) (positive towards +x).

        Parameters
        ----------
        x_m : float or array_like
            Collar positions [m].

        Returns
        -------
        f, df_dx : numpy.ndarray
            F [N] and dF/dx [N/m] (< 0).

        Raises
        ------
        InputError
            For positions outside the table or the float.
        """
        x = self._checked(x_m)
        return self._net("load_curve", x, self.clearance_m - x, -1.0)

    def stiffness(self, x_m) -> np.ndarray:
        """Axial stiffness k(x) = −dF/dx.

        Parameters
        ----------
        x_m : float or array_like
            Collar positions [m].

        Returns
        -------
        numpy.ndarray
            k [N/m].
        """
        return -self.force(x_m)[1]

    def damping(self, x_m) -> tuple[np.ndarray, np.ndarray]:
        """Squeeze damping C(x) = C_dir(x) + C_rev(cl − x) (damping force −C(x)·x').

        Parameters
        ----------
        x_m : float or array_like
            Collar positions [m].

        Returns
        -------
        c, dc_dx : numpy.ndarray
            C [N·s/m] and dC/dx [N·s/m²].
        """
        x = self._checked(x_m)
        return self._net("damping_curve", x, self.clearance_m - x, 1.0)

    def force_and_damping(self, x_m) -> tuple[np.ndarray, ...]:
        """F, dF/dx, C, dC/dx in one evaluation (bearing/force_law.py): the numbers of
        :meth:`force` and :meth:`damping`, the positions checked and the reverse films formed
        once.

        Parameters
        ----------
        x_m : float or array_like
            Collar positions [m].

        Returns
        -------
        f, df_dx, c, dc_dx : numpy.ndarray
            F [N], dF/dx [N/m], C [N·s/m], dC/dx [N·s/m²].

        Raises
        ------
        InputError
            For positions outside the table or the float.
        """
        x = self._checked(x_m)
        h = self.clearance_m - x
        return (*self._net("load_curve", x, h, -1.0), *self._net("damping_curve", x, h, 1.0))

    def _net(self, curve: str, x: np.ndarray, h: np.ndarray, sign: float) -> tuple:
        """One curve of both sides, the direct at x and the reverse at h = cl − x: the value
        V_dir(x) + sign·V_rev(h) and its x-derivative V_dir'(x) − sign·V_rev'(h) (sign −1 for
        the net force, +1 for the damping; a product by ±1 is exact)."""
        v_d, dv_d = self.direct.values(curve, x)
        v_r, dv_r = self.reverse.values(curve, h)
        return v_d + sign * v_r, dv_d - sign * dv_r

    def force_jumps(self) -> tuple:
        """The jumps of F and C at each dry side's last node (module docstring), increasing.

        Crossing the direct side's end x_d = s_end upwards its load W_dir and damping C_dir
        drop to zero: F jumps by −W_dir(s_end), C by −C_dir(s_end); crossing the reverse side's
        end x_r = cl − s_end upwards its load and damping set in: F jumps by −W_rev(s_end), C
        by +C_rev(s_end).

        Returns
        -------
        tuple of thrustdyn.bearing.force_law.LawJump
            One per side that is dry beyond its table (none for a flooded law).
        """
        from thrustdyn.bearing.force_law import LawJump

        out = []
        for table, sign in ((self.direct, 1.0), (self.reverse, -1.0)):
            if not table.dry_beyond:
                continue
            s_end = table.position_m[-1:]
            w, c = (float(table.values(curve, s_end)[0][0])
                    for curve in ("load_curve", "damping_curve"))
            x = float(s_end[0]) if sign > 0 else float(self.clearance_m - s_end[0])
            out.append(LawJump(x, -w, -sign * c))
        return tuple(sorted(out, key=lambda j: j.position_m))

    def force_kinks(self) -> tuple[float, ...]:
        """The collar positions where F and C are continuous but their slopes jump: each side's
        onset of starvation (``SideTable.onset_position_m``, where its interpolants are joined:
        the flooded piece below, the starved branch above), at x = s_on for the direct side and
        x = cl − s_on for the reverse one, inside the law's positions.

        The interpolants are C² cubics (or C¹ PCHIP) in log-log form on each piece, so the
        table's other nodes are no kinks: dF/dx is continuous there. A dry side's last node is
        a jump (:meth:`force_jumps`), not a kink.

        Returns
        -------
        tuple of float
            Positions x [m], increasing (none for a flooded law).
        """
        lo, hi = self._table_range
        out = []
        for table, mirrored in ((self.direct, False), (self.reverse, True)):
            if table.onset_position_m is None:
                continue
            x = self.clearance_m - table.onset_position_m if mirrored else table.onset_position_m
            if lo < x < hi:
                out.append(float(x))
        return tuple(sorted(out))

    # -- data ------------------------------------------------------------------------------------
    def to_dataset(self) -> xr.Dataset:
        """Curves at the computed positions plus both side tables, with units and the inputs.

        Returns
        -------
        xarray.Dataset
        """
        import xarray as xr

        x = np.clip(self.position_m, self.x_min_m, self.x_max_m)
        f, df = self.force(x)
        c, dc = self.damping(x)
        w_d, w_r = self.side_load(x)
        c_d, c_r = self.side_damping(x)
        pos = ("position", x, {"units": "m", "long_name": "collar position from the direct side"})
        ds = xr.Dataset(
            {
                "force_N": ("position", f, {"units": "N", "long_name": "net film force F(x), +x"}),
                "stiffness_N_m": ("position", -df, {"units": "N m-1", "long_name": "k = -dF/dx"}),
                "damping_N_s_m": ("position", c, {"units": "N s m-1", "long_name": "C(x)"}),
                "damping_slope_N_s_m2": ("position", dc, {"units": "N s m-2", "long_name": "dC/dx"}),
                "direct_side_load_N": ("position", w_d, {"units": "N", "long_name": "W_dir(x)"}),
                "reverse_side_load_N": ("position", w_r, {"units": "N",
                                                          "long_name": "W_rev(cl - x)"}),
                "direct_side_damping_N_s_m": ("position", c_d, {"units": "N s m-1"}),
                "reverse_side_damping_N_s_m": ("position", c_r, {"units": "N s m-1"}),
            },
            coords={"position": pos},
        )
        ds = xr.merge([ds, self.direct.to_dataset("direct"), self.reverse.to_dataset("reverse")],
                      combine_attrs="no_conflicts")
        ds.attrs.update({
            "title": "thrustdyn double-sided thrust bearing curves",
            "clearance_m": float(self.clearance_m),
            "tilt_mode": self.tilt_mode,
            "direct_n_pads": int(self.direct.n_pads),
            "reverse_n_pads": int(self.reverse.n_pads),
            "inputs": json.dumps(self.inputs, default=str),
        })
        if self.dead_band_m is not None:  # absent: no dead band
            ds.attrs["dead_band_um"] = np.asarray(self.dead_band_um, dtype=float)
        for key in ("speed_rad_s", "inlet_temperature_K", "n_positions", "edge_fraction"):
            if isinstance(self.inputs.get(key), (int, float)):
                ds.attrs[key] = self.inputs[key]
        for side in ("direct", "reverse"):
            geometry = self.inputs.get(side) or self.inputs.get("direct") or {}
            if isinstance(geometry, dict) and "name" in geometry:
                ds.attrs[f"{side}_pad_set"] = str(geometry["name"])
        lubricant = self.inputs.get("lubricant")
        if isinstance(lubricant, dict) and "name" in lubricant:
            ds.attrs["lubricant"] = str(lubricant["name"])
        options = self.inputs.get("pad_options")
        if isinstance(options, dict) and "thermal" in options:
            ds.attrs["thermal"] = int(bool(options["thermal"]))
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "BearingCurves":
        """Inverse of :meth:`to_dataset` (e.g. after ``load_dataset``).

        Parameters
        ----------
        ds : xarray.Dataset

        Returns
        -------
        BearingCurves
        """
        inputs = ds.attrs.get("inputs", "{}")
        return cls(
            clearance_m=float(ds.attrs["clearance_m"]),
            direct=SideTable.from_dataset(ds, "direct"),
            reverse=SideTable.from_dataset(ds, "reverse"),
            position_m=np.asarray(ds["position"].values, dtype=float),
            tilt_mode=str(ds.attrs["tilt_mode"]),
            inputs=json.loads(inputs) if isinstance(inputs, str) else dict(inputs),
        )
