"""Two-parameter continuation of folds: the boundary of the bi-stable region in (ω, p).

A fold of the frequency response is a solution of R(q, ω; p) = 0 where J_q = ∂R/∂q is singular.
The minimally extended system (Govaerts, *Numerical Methods for Bifurcations of Dynamical
Equilibria*, SIAM 2000, §4.2) adds one scalar equation g(q, ω; p) = 0, g from the bordered system

    [J_q  b] [v]   [0]
    [cᵀ   0] [g] = [1],      g = 0  ⇔  J_q singular,

with dg/dz = −wᵀ·(∂J_q/∂z)·v (w from the transposed system), the directional derivatives of
J_q·v taken by central differences of the exact AFT Jacobian. The curve (q, ω, p) of folds is
traced by pseudo-arclength; in the (ω, p) plane the two fold branches meet in a cusp where the
p-component of the tangent changes sign, located exactly: the bi-stable region closes there.
The parameter is any scalar of a system factory make_system(p) (static load, forcing amplitude,
clearance, …).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.solvers.arclength import Arclength, ArclengthOptions
from thrustdyn.solvers.fourier import FourierBasis, default_n_samples, orbit_min_gap, series_extrema
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, feasible_step
from thrustdyn.solvers.system import MechanicalSystem
from thrustdyn.units import rad_s_to_hz

if TYPE_CHECKING:  # imported in to_dataset: a task that makes no Dataset never loads xarray
    import xarray as xr


@dataclass(frozen=True)
class CuspPoint:
    """Where two fold branches meet (the bi-stable region closes).

    Attributes
    ----------
    parameter : float
        The continuation parameter at the cusp (in ``FoldCurve.parameter_units``).
    omega_rad_s : float
        Its excitation frequency [rad/s].
    amplitude_m : numpy.ndarray
        Zero-to-peak amplitude per DOF [m].
    """
    parameter: float
    omega_rad_s: float
    amplitude_m: np.ndarray


@dataclass(frozen=True)
class FoldCurve:
    """Folds vs a parameter, in arclength order (through the cusp if one is met).

    Attributes
    ----------
    parameter : numpy.ndarray
        The parameter at each point (``parameter_units``).
    omega_rad_s : numpy.ndarray
        Fold frequency at each point [rad/s].
    amplitude_m : numpy.ndarray
        (n_points, n) zero-to-peak [m].
    coefficients_m : numpy.ndarray
        (n_points, 2H+1, n) Fourier coefficients [m].
    cusp : CuspPoint or None
        The cusp met on the way, if any.
    harmonics : int
        Harmonic order H.
    success : bool
        False when the curve stopped before the bounds.
    message : str
        Why it stopped.
    parameter_name, parameter_units : str
        Name and unit of the parameter (labels of ``to_dataset``).
    hits : tuple
        The folds located exactly at the requested parameter values.
    """

    parameter: np.ndarray
    omega_rad_s: np.ndarray
    amplitude_m: np.ndarray
    """(n_points, n) zero-to-peak [m]."""
    coefficients_m: np.ndarray
    cusp: CuspPoint | None
    harmonics: int
    success: bool
    message: str
    parameter_name: str = "p"
    parameter_units: str = "1"
    hits: tuple = ()
    """Folds located exactly at the requested parameter_values: (p, ω, amplitude, index of the
    preceding curve point), in arclength order."""

    def folds_at(self, p: float) -> list[float]:
        """ω of the exactly located folds at parameter p (requested in parameter_values)."""
        return [h[1] for h in self.hits if h[0] == p]

    def branches(self):
        """The two fold branches (before and after the cusp) as index arrays."""
        if self.cusp is None:
            return (np.arange(self.parameter.size),)
        k = int(np.argmin(np.abs(self.parameter - self.cusp.parameter)
                          + np.abs(self.omega_rad_s - self.cusp.omega_rad_s)))
        return np.arange(0, k + 1), np.arange(k, self.parameter.size)

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        n = self.amplitude_m.shape[1]
        ds = xr.Dataset(
            {"parameter": ("point", self.parameter, {"units": self.parameter_units,
                                                     "long_name": self.parameter_name}),
             "omega": ("point", self.omega_rad_s, {"units": "rad/s"}),
             "frequency": ("point", rad_s_to_hz(self.omega_rad_s), {"units": "Hz"}),
             "amplitude": (("point", "dof"), self.amplitude_m, {"units": "m"}),
             "coefficients": (("point", "coefficient", "dof"), self.coefficients_m,
                              {"units": "m"}),
             "hit_parameter": ("hit", np.array([h[0] for h in self.hits], dtype=float),
                               {"units": self.parameter_units}),
             "hit_omega": ("hit", np.array([h[1] for h in self.hits], dtype=float),
                           {"units": "rad/s"}),
             "hit_amplitude": (("hit", "dof"),
                               np.array([h[2] for h in self.hits], dtype=float).reshape(-1, n),
                               {"units": "m"}),
             "hit_index": ("hit", np.array([h[3] for h in self.hits], dtype=int), {"units": "1"})},
            coords={"point": np.arange(self.parameter.size), "dof": np.arange(n)},
            attrs={"harmonics": self.harmonics, "success": self.success, "message": self.message,
                   "parameter_name": self.parameter_name},
        )
        if self.cusp is not None:
            ds.attrs.update(cusp_parameter=self.cusp.parameter,
                            cusp_frequency_Hz=rad_s_to_hz(self.cusp.omega_rad_s),
                            cusp_omega_rad_s=self.cusp.omega_rad_s)
            ds["cusp_amplitude"] = ("dof", np.asarray(self.cusp.amplitude_m, float),
                                    {"units": "m"})
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "FoldCurve":
        """The fold curve a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        Parameters
        ----------
        ds : xarray.Dataset
            FoldCurve.to_dataset() form.

        Returns
        -------
        FoldCurve
        """
        a = ds.attrs
        cusp = None
        if "cusp_parameter" in a:
            cusp = CuspPoint(float(a["cusp_parameter"]), float(a["cusp_omega_rad_s"]),
                             np.asarray(ds["cusp_amplitude"].values, dtype=float))
        hits = tuple((float(p), float(w), np.asarray(amp, dtype=float), int(i)) for p, w, amp, i
                     in zip(ds["hit_parameter"].values, ds["hit_omega"].values,
                            ds["hit_amplitude"].values, ds["hit_index"].values))
        return cls(parameter=np.asarray(ds["parameter"].values, dtype=float),
                   omega_rad_s=np.asarray(ds["omega"].values, dtype=float),
                   amplitude_m=np.asarray(ds["amplitude"].values, dtype=float),
                   coefficients_m=np.asarray(ds["coefficients"].values, dtype=float),
                   cusp=cusp, harmonics=int(a["harmonics"]), success=bool(a["success"]),
                   message=str(a["message"]),
                   parameter_name=str(a.get("parameter_name", ds["parameter"].attrs["long_name"])),
                   parameter_units=str(ds["parameter"].attrs["units"]), hits=hits)


class _FoldSystem:
    """F(q, ω, p) = [R/fs; g] and its Jacobian, with the HB objects cached per p."""

    def __init__(self, make_system, basis, fs, steps):
        self.make_system = make_system
        self.basis = basis
        self.fs = fs
        self.steps = steps  # FD steps (q, ω, p)
        self._cache: dict[float, HarmonicBalance] = {}
        self.b = self.c = None

    def hb(self, p) -> HarmonicBalance:
        p = float(p)
        if p not in self._cache:
            if len(self._cache) > 8:
                self._cache.pop(next(iter(self._cache)))
            self._cache[p] = HarmonicBalance(self.make_system(p), self.basis)
        return self._cache[p]

    def bordered(self, Jq):
        m = Jq.shape[0]
        B = np.zeros((m + 1, m + 1))
        B[:m, :m] = Jq
        B[:m, m] = self.b
        B[m, :m] = self.c
        e = np.zeros(m + 1)
        e[-1] = 1.0
        vg = np.linalg.solve(B, e)
        wg = np.linalg.solve(B.T, e)
        return vg[:m], wg[:m], vg[m]

    def __call__(self, y):
        q, w, p = y[:-2], y[-2], y[-1]
        m = q.size
        hb = self.hb(p)
        R, Jq, Jw, _ = hb.residual(q, w)
        v, wl, g = self.bordered(Jq)
        J = np.zeros((m + 1, m + 2))
        J[:m, :m] = Jq
        J[:m, m] = Jw
        hp = self.steps[-1]
        Rp1 = self.hb(p + hp).residual(q, w)
        Rm1 = self.hb(p - hp).residual(q, w)
        J[:m, m + 1] = (Rp1[0] - Rm1[0]) / (2 * hp)
        # dg/dz = −wᵀ (∂J_q/∂z) v by central differences of J_q·v
        for i in range(m + 2):
            h = self.steps[i]
            if i < m:
                dq = np.zeros(m)
                dq[i] = h
                Jp = hb.residual(q + dq, w)[1]
                Jm = hb.residual(q - dq, w)[1]
            elif i == m:
                Jp = hb.residual(q, w + h)[1]
                Jm = hb.residual(q, w - h)[1]
            else:
                Jp, Jm = Rp1[1], Rm1[1]
            J[m, i] = -wl @ ((Jp - Jm) @ v) / (2 * h)
        F = np.append(R / self.fs, g)
        J[:m] /= self.fs
        return F, J

    def update_border(self, y):
        q, w, p = y[:-2], y[-2], y[-1]
        _, Jq, _, _ = self.hb(p).residual(q, w)
        v, wl, _ = self.bordered(Jq)
        self.c = v / np.linalg.norm(v)
        self.b = wl / np.linalg.norm(wl)


def fold_curve(make_system: Callable[[float], MechanicalSystem], parameter: float,
               omega_rad_s: float, coefficients: np.ndarray, parameter_range: tuple[float, float],
               omega_range: tuple[float, float] | None = None, direction: int = -1,
               harmonics: int = 7, n_samples: int | None = None, ds: float = 0.02,
               ds_max: float = 0.1, max_points: int = 400, tol: float = 1e-9,
               amplitude_scale: float | None = None, parameter_name: str = "p",
               parameter_units: str = "1", parameter_values=()) -> FoldCurve:
    """Continue a fold of the frequency response as a parameter changes (two-parameter fold
    continuation).

    The unknowns (Q, ω, p) satisfy the HB equations R(Q, ω; p) = 0 and g(Q, ω; p) = 0, g the
    bordered-system test function of a singular ∂R/∂Q (minimally extended system, Govaerts,
    *Numerical Methods for Bifurcations of Dynamical Equilibria*, SIAM 2000, §4.2; see the
    module docstring); the pseudo-arclength engine traces the curve. A cusp met on the way is
    located and the continuation goes on along the other fold branch.

    Parameters
    ----------
    make_system : callable
        p -> MechanicalSystem at parameter p.
    parameter : float
        The parameter of the start fold.
    omega_rad_s : float
        The start fold's frequency [rad/s].
    coefficients : numpy.ndarray
        The start fold's Fourier coefficients (2H+1, n) [m].
    parameter_range : tuple of float
        Bounds of the parameter; the run stops there.
    omega_range : tuple of float, optional
        Bounds of ω [rad/s].
    direction : int
        Initial sense of the parameter (−1: decreasing).
    harmonics : int
        Harmonic order H.
    n_samples : int, optional
        Time samples of the AFT.
    ds, ds_max : float
        Initial and largest arclength step (scaled units).
    max_points : int
        Largest number of points.
    tol : float
        Newton tolerance.
    amplitude_scale : float, optional
        Scale of the coefficients [m].
    parameter_name, parameter_units : str
        Labels of the parameter.
    parameter_values : sequence of float
        Parameters at which the folds are located exactly (FoldCurve.hits / folds_at).

    Returns
    -------
    FoldCurve
        With ``success``/``message``.
    """
    p_lo, p_hi = (float(v) for v in parameter_range)
    if not p_hi > p_lo:
        raise InputError("parameter_range", parameter_range, "zero-length or reversed range")
    if not p_lo <= parameter <= p_hi:
        raise InputError("parameter", parameter, f"outside parameter_range {parameter_range}")
    if direction not in (-1, 1):
        raise InputError("direction", direction, "must be +1 or -1")
    basis = FourierBasis(harmonics, n_samples or default_n_samples(harmonics))
    C0 = np.asarray(coefficients, float)
    n = C0.shape[-1] if C0.ndim == 2 else 1
    q0 = C0.ravel()
    m = q0.size
    if m != basis.size * n:
        raise InputError("coefficients", C0.shape, f"expected (2H+1, n) = ({basis.size}, {n})")
    if omega_range is None:
        omega_range = (omega_rad_s * 0.2, omega_rad_s * 5.0)
    w_lo, w_hi = omega_range
    hb0 = HarmonicBalance(make_system(parameter), basis)
    fs = hb0.force_scale(q0, omega_rad_s)
    if amplitude_scale is None:
        amplitude_scale = max(np.linalg.norm(q0[n:]), 1e-300)
    scale = np.concatenate([np.full(m, amplitude_scale), [omega_rad_s, p_hi - p_lo]])
    steps = 1e-6 * scale
    fsys = _FoldSystem(make_system, basis, fs, steps)
    _, Jq, _, _ = hb0.residual(q0, omega_rad_s)
    U, _, Vt = np.linalg.svd(Jq)
    fsys.b, fsys.c = U[:, -1], Vt[-1]

    def step_limit(y, dy):
        return feasible_step(fsys.hb(y[-1]), y[:-2], dy[:-2], y[-2], dy[-2])

    def on_point(y, t):
        fsys.update_border(y)
        return None

    engine = Arclength(fsys, scale, ArclengthOptions(ds=ds, ds_max=ds_max, max_points=max_points,
                                                     tol=tol, max_angle_deg=10.0), step_limit,
                       lambda y: orbit_min_gap(fsys.hb(y[-1]), y[:-2], screen=True) > 0)
    y0 = np.concatenate([q0, [omega_rad_s, parameter]])
    t0 = np.zeros(m + 2)
    t0[-1] = direction
    # refine the starting fold on the extended system at fixed p
    c_fix = np.zeros(m + 2)
    c_fix[-1] = 1.0
    ok, z, _, _ = engine.correct(y0 / scale, t0, constraint=(c_fix, y0 / scale))
    if not ok:
        raise InputError("coefficients", "fold", "the given point is not a fold of make_system(p)")
    y0 = z * scale
    fsys.update_border(y0)
    br = engine.run(y0, t0, bounds={m: (w_lo, w_hi), m + 1: (p_lo, p_hi)}, on_point=on_point)
    Y = np.array(br.y)
    ts = br.t
    cusp = None
    for i in range(len(ts) - 1):
        if ts[i][-1] * ts[i + 1][-1] < 0:
            fsys.update_border(Y[i])
            found = engine.locate(Y[i], ts[i], Y[i + 1], ts[i + 1], lambda y, t: t[-1])
            if found is not None:
                yc = found[0]
                mx, mn = series_extrema(basis, yc[:-2].reshape(basis.size, n))
                cusp = CuspPoint(float(yc[-1]), float(yc[-2]), (mx - mn) / 2)
            break
    hits = []
    for pv in parameter_values:
        pv = float(pv)
        for i in range(len(ts) - 1):
            if (Y[i, -1] - pv) * (Y[i + 1, -1] - pv) <= 0 and Y[i, -1] != Y[i + 1, -1]:
                fsys.update_border(Y[i])
                found = engine.locate(Y[i], ts[i], Y[i + 1], ts[i + 1],
                                      lambda y, t: (y[-1] - pv) / scale[-1], tol=1e-13)
                if found is not None:
                    yh = found[0]
                    mx, mn = series_extrema(basis, yh[:-2].reshape(basis.size, n))
                    hits.append((pv, float(yh[-2]), (mx - mn) / 2, i))
    hits.sort(key=lambda h: h[3])
    Cs = Y[:, :-2].reshape(-1, basis.size, n)
    mx, mn = series_extrema(basis, Cs)
    return FoldCurve(parameter=Y[:, -1], omega_rad_s=Y[:, -2], amplitude_m=(mx - mn) / 2,
                     coefficients_m=Cs, cusp=cusp, harmonics=harmonics, success=br.success,
                     message=br.message, parameter_name=parameter_name,
                     parameter_units=parameter_units, hits=tuple(hits))


def bistable_boundary(make_system: Callable[[float], MechanicalSystem], parameter: float,
                      response, parameter_range: tuple[float, float],
                      omega_range: tuple[float, float] | None = None,
                      parameter_name: str = "p", parameter_units: str = "1",
                      **options) -> tuple[FoldCurve, ...]:
    """The boundary of the bi-stable region in the (ω, parameter) plane: the fold curves
    continued from the last fold of a frequency response, both ways in the parameter.

    Parameters
    ----------
    make_system : callable
        Parameter value -> MechanicalSystem (e.g. ``system.with_static_load``).
    parameter : float
        The value at which ``response`` was computed (in parameter_units).
    response : FrequencyResponse
        Its last fold (highest along the branch) starts the fold curves.
    parameter_range : (float, float)
        Bounds of the parameter; the curve towards a bound at or beyond ``parameter`` on one
        side is not traced (e.g. no load below zero from a zero load).
    omega_range : (float, float), optional
        Bounds of ω [rad/s].
    parameter_name, parameter_units : str
        Labels of the parameter.
    **options
        Further keywords of ``fold_curve`` (ds, ds_max, max_points, tol, …).

    Returns
    -------
    tuple of FoldCurve
        The curve towards higher parameter values, then (if any) towards lower ones; empty
        when the response has no fold. A cusp met on a curve (FoldCurve.cusp) closes the
        bi-stable region.

    Raises
    ------
    InputError
        If parameter lies outside parameter_range.
    """
    p_lo, p_hi = (float(v) for v in parameter_range)
    if not p_lo <= parameter < p_hi:
        raise InputError("parameter", parameter,
                         f"must lie in [{p_lo:g}, {p_hi:g}) to trace the folds upwards")
    if not response.folds:
        return ()
    fold = response.folds[-1]
    curves = []
    for direction in (1, -1):
        if direction == -1 and parameter <= p_lo:
            continue
        curves.append(fold_curve(make_system, parameter, fold.omega_rad_s, fold.coefficients_m,
                                 (p_lo, p_hi), omega_range=omega_range, direction=direction,
                                 harmonics=response.harmonics, n_samples=response.n_samples,
                                 parameter_name=parameter_name, parameter_units=parameter_units,
                                 **options))
    return tuple(curves)
