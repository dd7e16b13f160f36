"""Limit cycles by autonomous harmonic balance, continued in a static parameter from a Hopf
point, with their Floquet stability and the folds of cycles.

An autonomous system M·x'' + f(x, x'; p) = f_static(p) has periodic solutions whose frequency
ω is an unknown. With the HB residual R(q, ω; p) of solvers/harmonic_balance.py (the harmonic
excitation dropped) the cycle solves

    R(q, ω; p) = 0,    Q_s1,a = 0   (phase condition: no sin ωt term in DOF a),

n(2H+1) + 1 equations for the coefficients q, ω (and p on a branch). Any time shift of a cycle
is a cycle; the phase condition picks one (Krack & Gross, *Harmonic Balance for Nonlinear
Vibration Problems*, 2019, §5.1; Seydel, *Practical Bifurcation and Stability Analysis*,
2010, §7.1). ∂R/∂p is a central finite difference of the residual in p (step
``parameter_step``·max(|p|, hi − lo)); ∂R/∂q and ∂R/∂ω are exact.

From a Hopf point (solvers.hopf) the first cycle is solved with its first-harmonic amplitude
fixed (the eigenvector-scaled guess x* + 2r·Re(φ e^{iωt}), r from the normal form), so the
start works whatever the sign of ℓ₁; the branch is then traced by pseudo-arclength in
(q, ω, p) (solvers.arclength) away from zero amplitude.

Floquet stability (solvers.stability): an autonomous cycle always has the multiplier +1 (its
own tangent ẋ(t), a time shift); it is excluded explicitly (the multiplier closest to 1) and its
distance to 1 is kept as a check of the stability computation. The cycle is stable when every
other |ρ| < 1. A fold of cycles (dp/ds = 0, a second multiplier at +1) bounds the hysteresis
interval of a subcritical Hopf point: between the fold and the Hopf point a stable static
state and a stable cycle coexist.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import xarray as xr

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.solvers.arclength import Arclength, ArclengthOptions
from thrustdyn.solvers.fourier import FourierBasis, default_n_samples, orbit_min_gap, series_extrema
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, feasible_step
from thrustdyn.solvers.hopf import (
    HopfPoint, check_parameter_range, hopf_points_dataset, hopf_points_from_dataset,
)
from thrustdyn.solvers.stability import floquet_multipliers_batch, stability_method_for, state_size
from thrustdyn.solvers.system import MechanicalSystem
from thrustdyn.units import rad_s_to_hz

STABILITY_TOL = 1e-6
"""Margin below 1 of the nontrivial |ρ| for a stable cycle (the trivial multiplier of a
converged Hill/monodromy computation is within ~1e-8 of 1)."""

TRIVIAL_MULTIPLIER_TOL = 1e-3
"""A branch whose multiplier closest to +1 misses it by more than this is reported in the
branch's message: the Floquet computation is not converged there."""


@dataclass(frozen=True)
class LimitCycleFold:
    """A fold of limit cycles (turning point in p).

    Attributes
    ----------
    value : float
        Parameter value [parameter units].
    frequency_Hz : float
        Cycle frequency [Hz].
    amplitude_m : numpy.ndarray
        Zero-to-peak amplitude per DOF [m].
    index : int
        Its index in the branch arrays (inserted as a point).
    """

    value: float
    frequency_Hz: float
    amplitude_m: np.ndarray
    index: int


@dataclass(frozen=True)
class LimitCycleBranch:
    """A branch of limit cycles along a parameter p (points in arclength order).

    Attributes
    ----------
    parameter : str
        Name of p with its unit suffix.
    value : numpy.ndarray
        p of each point [parameter units].
    omega_rad_s : numpy.ndarray
        Cycle frequency ω [rad/s].
    coefficients_m : numpy.ndarray
        (n_points, 2H+1, n) Fourier coefficients [m] (rows 1, cos ωt, sin ωt, cos 2ωt, …).
    amplitude_m : numpy.ndarray
        (n_points, n) zero-to-peak (max − min)/2 [m].
    mean_m : numpy.ndarray
        (n_points, n) mean position [m].
    multipliers : numpy.ndarray
        (n_points, 2n − 1) complex Floquet multipliers without the trivial one (NaN when
        stability was not computed).
    trivial_multiplier_error : numpy.ndarray
        |ρ_trivial − 1| of each point [-] (a check of the stability computation).
    stable : numpy.ndarray
        Every nontrivial |ρ| < 1 − STABILITY_TOL (False at the folds).
    is_fold : numpy.ndarray
        True at the inserted folds of cycles.
    folds : tuple of LimitCycleFold
        In branch order.
    hopf : HopfPoint or None
        The Hopf point the branch started from.
    harmonics, n_samples : int
        H and the AFT samples N.
    phase_dof : int
        DOF a of the phase condition Q_s1,a = 0.
    iterations : numpy.ndarray
        Newton iterations per point.
    success : bool
        False when the branch stopped before a bound of p.
    message : str
        Why the continuation stopped.
    stability_method : str
        'hill', 'magnus', 'condensed' or 'none'.
    """

    parameter: str
    value: np.ndarray
    omega_rad_s: np.ndarray
    coefficients_m: np.ndarray
    amplitude_m: np.ndarray
    mean_m: np.ndarray
    multipliers: np.ndarray
    trivial_multiplier_error: np.ndarray
    stable: np.ndarray
    is_fold: np.ndarray
    folds: tuple[LimitCycleFold, ...]
    hopf: HopfPoint | None
    harmonics: int
    n_samples: int
    phase_dof: int
    iterations: np.ndarray
    success: bool
    message: str
    stability_method: str

    @property
    def n_points(self) -> int:
        return int(self.value.size)

    @property
    def frequency_Hz(self) -> np.ndarray:
        """ω/2π [Hz]."""
        return rad_s_to_hz(self.omega_rad_s)

    @property
    def period_s(self) -> np.ndarray:
        """2π/ω [s]."""
        return 2.0 * np.pi / self.omega_rad_s

    def harmonic_amplitudes_m(self, dof: int) -> np.ndarray:
        """Spectrum of one DOF: |Q_k| = √(Q_ck² + Q_sk²) for k = 1 … H.

        Parameters
        ----------
        dof : int
            The DOF (e.g. the axial probe).

        Returns
        -------
        numpy.ndarray
            (n_points, H) amplitudes [m] at the frequencies k·frequency_Hz.
        """
        C = self.coefficients_m[:, :, dof]
        return np.hypot(C[:, 1::2], C[:, 2::2])

    @property
    def hysteresis_intervals(self) -> tuple[tuple[float, float], ...]:
        """(lo, hi) [parameter units] between the Hopf point and each fold of cycles of a
        subcritical branch: a stable cycle and the stable static state coexist there."""
        if self.hopf is None or self.hopf.criticality != "subcritical":
            return ()
        return tuple((min(f.value, self.hopf.value), max(f.value, self.hopf.value))
                     for f in self.folds)

    def as_records(self, dof: int) -> list[dict]:
        """One {"value", "frequency_Hz", "amplitude_m", "stable"} record per point."""
        return [{"value": float(v), "frequency_Hz": float(f), "amplitude_m": float(a),
                 "stable": bool(s)}
                for v, f, a, s in zip(self.value, self.frequency_Hz, self.amplitude_m[:, dof],
                                      self.stable)]

    def to_dataset(self) -> xr.Dataset:
        """The branch as an xarray.Dataset (dims ``point``, ``coefficient``, ``dof``, …)."""
        K, n = self.coefficients_m.shape[1:]
        orders = FourierBasis(self.harmonics, self.n_samples).orders
        ds = xr.Dataset(
            {
                "value": ("point", self.value),
                "omega": ("point", self.omega_rad_s, {"units": "rad/s"}),
                "coefficients": (("point", "coefficient", "dof"), self.coefficients_m,
                                 {"units": "m"}),
                "amplitude": (("point", "dof"), self.amplitude_m,
                              {"units": "m", "long_name": "zero-to-peak amplitude"}),
                "mean_position": (("point", "dof"), self.mean_m, {"units": "m"}),
                "multiplier_real": (("point", "multiplier"), self.multipliers.real,
                                    {"units": "1"}),
                "multiplier_imag": (("point", "multiplier"), self.multipliers.imag,
                                    {"units": "1"}),
                "trivial_multiplier_error": ("point", self.trivial_multiplier_error,
                                             {"units": "1"}),
                "stable": ("point", self.stable),
                "is_fold": ("point", self.is_fold),
                "iterations": ("point", self.iterations),
            },
            coords={"point": np.arange(self.n_points), "coefficient": np.arange(K),
                    "order": ("coefficient", orders), "dof": np.arange(n)},
            attrs={"parameter": self.parameter, "harmonics": self.harmonics,
                   "n_samples": self.n_samples, "phase_dof": self.phase_dof,
                   "success": int(self.success), "message": self.message,
                   "stability_method": self.stability_method},
        )
        if self.hopf is not None:
            ds = ds.merge(hopf_points_dataset((self.hopf,), n))
            ds.attrs["hopf_parameter"] = self.hopf.parameter
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "LimitCycleBranch":
        """The branch written by :meth:`to_dataset` (folds rebuilt from ``is_fold``)."""
        found = hopf_points_from_dataset(ds)
        hopf = found[0] if found else None
        value = np.asarray(ds["value"], float)
        omega = np.asarray(ds["omega"], float)
        amp = np.asarray(ds["amplitude"], float)
        is_fold = np.asarray(ds["is_fold"], bool)
        folds = tuple(LimitCycleFold(float(value[j]), float(rad_s_to_hz(omega[j])), amp[j].copy(),
                                    int(j))
                      for j in np.flatnonzero(is_fold))
        return cls(
            parameter=str(ds.attrs["parameter"]), value=value, omega_rad_s=omega,
            coefficients_m=np.asarray(ds["coefficients"], float), amplitude_m=amp,
            mean_m=np.asarray(ds["mean_position"], float),
            multipliers=np.asarray(ds["multiplier_real"], float)
            + 1j * np.asarray(ds["multiplier_imag"], float),
            trivial_multiplier_error=np.asarray(ds["trivial_multiplier_error"], float),
            stable=np.asarray(ds["stable"], bool), is_fold=is_fold, folds=folds, hopf=hopf,
            harmonics=int(ds.attrs["harmonics"]), n_samples=int(ds.attrs["n_samples"]),
            phase_dof=int(ds.attrs["phase_dof"]), iterations=np.asarray(ds["iterations"], int),
            success=bool(ds.attrs["success"]), message=str(ds.attrs["message"]),
            stability_method=str(ds.attrs["stability_method"]),
        )


class AutonomousHarmonicBalance:
    """The residual of the limit cycles of a parametrised system (module docstring).

    Parameters
    ----------
    system_at : callable
        p -> MechanicalSystem.
    basis : FourierBasis
        Harmonic order H and AFT samples.
    phase_dof : int
        DOF a of the phase condition Q_s1,a = 0.
    parameter_step : float
        Relative step of the central difference ∂R/∂p: h = parameter_step·max(|p|,
        parameter_scale).
    parameter_scale : float
        Size of p's range [parameter units] (a p near 0 still gets a step of its scale).
    """

    def __init__(self, system_at: Callable[[float], MechanicalSystem], basis: FourierBasis,
                 phase_dof: int, parameter_step: float = 1e-6, parameter_scale: float = 1.0):
        self.system_at = system_at
        self.basis = basis
        self.phase_dof = int(phase_dof)
        self.parameter_step = float(parameter_step)
        self.parameter_scale = float(parameter_scale)
        self._systems: dict[float, MechanicalSystem] = {}
        self._hbs: dict[float, HarmonicBalance] = {}

    def system(self, p: float) -> MechanicalSystem:
        """The system at p (the last few cached: a Newton step asks for p and p ± h)."""
        p = float(p)
        found = self._systems.get(p)
        if found is None:
            if len(self._systems) > 24:
                self._systems.clear()
            found = self._systems[p] = self.system_at(p)
        return found

    def hb(self, p: float) -> HarmonicBalance:
        """The unforced HarmonicBalance of the system at p (cached likewise)."""
        p = float(p)
        found = self._hbs.get(p)
        if found is None:
            if len(self._hbs) > 8:
                self._hbs.clear()
            found = self._hbs[p] = HarmonicBalance(self.system(p), self.basis, forced=False)
        return found

    def residual(self, q: np.ndarray, omega: float, p: float, with_parameter: bool = True):
        """R (m,), ∂R/∂q (m, m), ∂R/∂ω (m,), ∂R/∂p (m,) or None, and the samples x (n, N).

        ∂R/∂p = [ω²·(D² ⊗ ΔM)·q + P·Δf(x, v) − e₀ ⊗ Δf_static]/(2h), Δ the difference of the
        systems at p ± h on the same samples (x, v).
        """
        hb = self.hb(p)
        R, Jq, Jw, X = hb.residual(q, omega)
        if not with_parameter:
            return R, Jq, Jw, None, X
        h = self.parameter_step * max(abs(p), self.parameter_scale)
        b, n = self.basis, hb.n_dof
        Q = q.reshape(b.size, n)
        V = omega * (b.ED @ Q).T
        up, down = self.system(p + h), self.system(p - h)
        dM = (np.asarray(up.mass_matrix, float) - np.asarray(down.mass_matrix, float)).reshape(n, n)
        df = np.asarray(up.internal_force(X, V)[0]) - np.asarray(down.internal_force(X, V)[0])
        dfs = (np.asarray(up.static_force, float) - np.asarray(down.static_force, float)).ravel()
        D2 = b.D @ b.D
        dR = omega**2 * (D2 @ Q @ dM.T) + b.P @ df.T
        dR[0] -= dfs
        return R, Jq, Jw, dR.ravel() / (2.0 * h), X


def _newton(fun, y, fixed: np.ndarray, tol: float, max_iter: int, step_limit=None):
    """Newton on fun(y) -> (F, J) over the unknowns not fixed (bool mask); (y, it, |F|)."""
    free = ~fixed
    rel = np.inf
    for it in range(max_iter + 1):
        F, J = fun(y)
        rel = float(np.linalg.norm(F))
        if rel <= tol:
            return y, it, rel
        if it == max_iter or not np.isfinite(rel):
            break
        try:
            dy_free = -np.linalg.solve(J[:, free], F)
        except np.linalg.LinAlgError:
            break
        dy = np.zeros_like(y)
        dy[free] = dy_free
        alpha = 1.0 if step_limit is None else step_limit(y, dy)
        if alpha <= 0.0:
            break
        y = y + alpha * dy
    raise ConvergenceError("limit-cycle harmonic balance Newton", rel, tol, max_iter)


def limit_cycle_branch(system_at: Callable[[float], MechanicalSystem], parameter_range,
                       start: HopfPoint | tuple, *, parameter: str | None = None,
                       harmonics: int = 7, n_samples: int | None = None,
                       phase_dof: int | None = None, start_amplitude_m: float | None = None,
                       amplitude_scale_m: float | None = None, direction: float = 1.0,
                       stability: bool = True, stability_method: str = "auto",
                       tol: float = 1e-10, ds: float = 0.05, ds_max: float = 0.3,
                       max_points: int = 200, max_angle_deg: float = 12.0,
                       parameter_step: float = 1e-6) -> LimitCycleBranch:
    """Limit cycles along p by autonomous HB and pseudo-arclength (module docstring).

    Parameters
    ----------
    system_at : callable
        p -> MechanicalSystem.
    parameter_range : tuple of float
        (lo, hi) [parameter units]; the start's p must lie in it.
    start : HopfPoint or tuple
        A Hopf point (solvers.hopf.hopf_points), or a cycle guess (p, ω [rad/s],
        coefficients (2H+1, n) [m]) solved at fixed p first.
    parameter : str, optional
        Name of p (default the Hopf point's, else "p").
    harmonics : int
        H ≥ 1.
    n_samples : int, optional
        AFT samples (default default_n_samples(H)).
    phase_dof : int, optional
        DOF of the phase condition (default the largest entry of the Hopf shape, or of the
        guess's first harmonic).
    start_amplitude_m : float, optional
        First-harmonic amplitude of DOF phase_dof of the first cycle from a Hopf point
        (default 10⁻² of amplitude_scale_m).
    amplitude_scale_m : float, optional
        Scale of the coefficients in the continuation [m] (default the smallest gap at the
        Hopf state or, without gaps, the guess's amplitude or 1 m).
    direction : float
        For a guess start: +1 traces towards hi, −1 towards lo. From a Hopf point the branch
        leaves zero amplitude.
    stability : bool
        Compute the Floquet multipliers.
    stability_method : str
        As solvers.stability.stability_method_for.
    tol : float
        Newton tolerance on the dimensionless residual.
    ds, ds_max, max_points, max_angle_deg : float, float, int, float
        Step control (solvers.arclength.ArclengthOptions), in units scaled by
        amplitude_scale_m, ω₀ and hi − lo.
    parameter_step : float
        Relative step of ∂R/∂p (times max(|p|, hi − lo)).

    Returns
    -------
    LimitCycleBranch
        Its ``success``/``message`` report a branch that stopped before a bound (or came back
        to zero amplitude, a second Hopf point).

    Raises
    ------
    InputError
        For a range that does not bracket the start, or bad options.
    ConvergenceError
        When the first cycle cannot be solved.
    """
    if isinstance(start, HopfPoint):
        name = parameter or start.parameter
        p0 = start.value
    else:
        try:
            p0, w0, C0 = start
        except (TypeError, ValueError):
            raise InputError("start", type(start).__name__,
                             "must be a HopfPoint or (p, omega_rad_s, coefficients)") from None
        name = parameter or "p"
    lo, hi, p0 = check_parameter_range(name, parameter_range, p0)
    if int(harmonics) != harmonics or harmonics < 1:
        raise InputError("harmonics", harmonics, "must be an integer >= 1")
    basis = FourierBasis(int(harmonics), n_samples or default_n_samples(int(harmonics)))
    system0 = system_at(p0)
    n, K = system0.n_dof, basis.size
    m = n * K

    if isinstance(start, HopfPoint):
        phi = start.shape
        a = int(np.argmax(np.abs(phi))) if phase_dof is None else int(phase_dof)
        if not 0 <= a < n or abs(phi[a]) == 0:
            raise InputError("phase_dof", phase_dof, "must be a DOF the critical mode moves")
        if amplitude_scale_m is None:
            g = np.asarray(system0.gaps(start.state_m.reshape(n, 1)), float).ravel()
            amplitude_scale_m = float(g.min()) if g.size else 1.0
        a0 = 1e-2 * amplitude_scale_m if start_amplitude_m is None else float(start_amplitude_m)
        phi = phi * (abs(phi[a]) / phi[a])  # rotated so that Q_s1,a = 0
        r = a0 / (2.0 * abs(phi[a]))
        Q = np.zeros((K, n))
        Q[0] = start.state_m
        Q[1], Q[2] = 2 * r * phi.real, -2 * r * phi.imag
        w_start = start.omega_rad_s
        dp = 0.0
        if start.criticality != "degenerate" and start.crossing_rate != 0:
            dp = -w_start * start.first_lyapunov_coefficient * r**2 / start.crossing_rate
        y_guess = np.concatenate([Q.ravel(), [w_start, np.clip(p0 + dp, lo, hi)]])
    else:
        C0 = np.asarray(C0, float)
        if C0.shape != (K, n):
            raise InputError("start coefficients", C0.shape, f"must be (2H+1, n) = {(K, n)}")
        first = np.hypot(C0[1], C0[2])
        a = int(np.argmax(first)) if phase_dof is None else int(phase_dof)
        if not 0 <= a < n:
            raise InputError("phase_dof", phase_dof, f"must be in [0, {n})")
        if amplitude_scale_m is None:
            amplitude_scale_m = float(first.max()) or 1.0
        # time shift so that Q_s1,a = 0: rotate harmonic k by k·θ
        theta = np.arctan2(C0[2, a], C0[1, a])
        Q = C0.copy()
        for k in range(1, basis.harmonics + 1):
            c, s = C0[2 * k - 1], C0[2 * k]
            Q[2 * k - 1] = c * np.cos(k * theta) + s * np.sin(k * theta)
            Q[2 * k] = -c * np.sin(k * theta) + s * np.cos(k * theta)
        w_start = float(w0)
        y_guess = np.concatenate([Q.ravel(), [w_start, p0]])

    ahb = AutonomousHarmonicBalance(system_at, basis, a, parameter_step, hi - lo)
    i_phase, i_amp, i_w, i_p = 2 * n + a, n + a, m, m + 1
    fscale = max(ahb.hb(p0).force_scale(y_guess[:m], w_start),
                 float(np.linalg.norm(np.asarray(system0.mass_matrix, float)) * w_start**2
                       * amplitude_scale_m))
    last = {}

    def fun(y):
        R, Jq, Jw, Jp, X = ahb.residual(y[:m], y[i_w], y[i_p])
        last["y"], last["X"] = y, X
        F = np.empty(m + 1)
        F[:m] = R / fscale
        F[m] = y[i_phase] / amplitude_scale_m
        J = np.zeros((m + 1, m + 2))
        J[:m, :m] = Jq / fscale
        J[:m, i_w] = Jw / fscale
        J[:m, i_p] = Jp / fscale
        J[m, i_phase] = 1.0 / amplitude_scale_m
        return F, J

    has_gaps = np.asarray(system0.gaps(y_guess[:n].reshape(n, 1))).size > 0

    def step_limit(y, dy):
        X = last["X"] if "y" in last and np.array_equal(last["y"], y) else None
        return feasible_step(ahb.hb(y[i_p]), y[:m], dy[:m], y[i_w], X0=X)

    def admissible(y):
        return orbit_min_gap(ahb.hb(y[i_p]), y[:m], screen=True) > 0

    if isinstance(start, HopfPoint):
        def fun_start(y):  # with the amplitude condition Q_c1,a = a0
            F, J = fun(y)
            row = np.zeros(m + 2)
            row[i_amp] = 1.0 / amplitude_scale_m
            return (np.append(F, (y[i_amp] - a0) / amplitude_scale_m), np.vstack([J, row]))
        y0, _, _ = _newton(fun_start, y_guess, np.zeros(m + 2, bool), tol, 40,
                           step_limit if has_gaps else None)
        t0 = np.zeros(m + 2)
        t0[i_amp] = 1.0
    else:
        fixed = np.zeros(m + 2, bool)
        fixed[i_p] = True
        y0, _, _ = _newton(fun, y_guess, fixed, tol, 40, step_limit if has_gaps else None)
        t0 = np.zeros(m + 2)
        t0[i_p] = 1.0 if direction >= 0 else -1.0

    scale = np.concatenate([np.full(m, amplitude_scale_m), [y0[i_w], hi - lo]])
    opts = ArclengthOptions(ds=ds, ds_max=ds_max, max_points=max_points, tol=tol,
                            max_angle_deg=max_angle_deg)
    engine = Arclength(fun, scale, opts, step_limit if has_gaps else None,
                       admissible if has_gaps else None)
    a_floor = 0.5 * abs(y0[i_amp]) if isinstance(start, HopfPoint) else 0.0

    def on_point(y, t):
        if np.hypot(y[i_amp], y[i_phase]) < a_floor:
            return f"the branch returned to zero amplitude at {name} = {y[i_p]:.6g}"
        if y[i_w] <= 0:
            return "the cycle frequency reached zero"
        return None

    branch = engine.run(y0, t0, bounds={i_p: (lo, hi)}, on_point=on_point)

    ys, ts, its = list(branch.y), list(branch.t), list(branch.iterations)
    notes = [branch.message] if branch.message else []
    flags = [False] * len(ys)
    inserted = []
    for i in range(len(ys) - 1):
        if ts[i][i_p] * ts[i + 1][i_p] < 0:
            found = engine.locate(ys[i], ts[i], ys[i + 1], ts[i + 1], lambda y, t: t[i_p],
                                  tol=1e-10)
            if found is None:
                notes.append(f"a fold of cycles between {name} = {ys[i][i_p]:.6g} and "
                             f"{ys[i + 1][i_p]:.6g} could not be refined")
            else:
                inserted.append((i, found))
    for off, (i, (y, t)) in enumerate(inserted):
        j = i + 1 + off
        ys.insert(j, y)
        ts.insert(j, t)
        its.insert(j, 0)
        flags.insert(j, True)

    Y = np.array(ys)
    C = Y[:, :m].reshape(-1, K, n)
    xmax, xmin = series_extrema(basis, C)
    is_fold = np.array(flags, bool)
    method = "none"
    if stability:
        method = stability_method_for(ahb.hb(p0), stability_method)
        rho = np.array([floquet_multipliers_batch(ahb.hb(y[i_p]), y[None, : m + 1], method)[0]
                        for y in Y])
        trivial = np.argmin(np.abs(rho - 1.0), axis=1)
        err = np.abs(rho[np.arange(len(Y)), trivial] - 1.0)
        keep = np.ones_like(rho, bool)
        keep[np.arange(len(Y)), trivial] = False
        mult = rho[keep].reshape(len(Y), rho.shape[1] - 1)
        stable = (np.max(np.abs(mult), axis=1, initial=0.0) < 1.0 - STABILITY_TOL) & ~is_fold
        doubtful = np.flatnonzero(err > TRIVIAL_MULTIPLIER_TOL)
        if doubtful.size:
            notes.append(f"{doubtful.size} point(s) with no Floquet multiplier within "
                         f"{TRIVIAL_MULTIPLIER_TOL:g} of +1 (largest miss {err.max():.3g}, first "
                         f"at {name} = {Y[doubtful[0], i_p]:.6g}): their stability rests on a "
                         "truncated spectrum (raise H or use another stability_method)")
    else:
        mult = np.full((len(Y), state_size(ahb.hb(p0)) - 1), np.nan + 0j)
        err = np.full(len(Y), np.nan)
        stable = np.zeros(len(Y), bool)
    omega = Y[:, i_w]
    amp = (xmax - xmin) / 2
    folds = tuple(LimitCycleFold(float(Y[j, i_p]), float(rad_s_to_hz(omega[j])), amp[j].copy(),
                                    int(j))
                  for j in np.flatnonzero(is_fold))
    return LimitCycleBranch(
        parameter=name, value=Y[:, i_p].copy(), omega_rad_s=omega.copy(), coefficients_m=C,
        amplitude_m=amp, mean_m=C[:, 0, :].copy(), multipliers=mult,
        trivial_multiplier_error=err, stable=stable, is_fold=is_fold, folds=folds,
        hopf=start if isinstance(start, HopfPoint) else None, harmonics=basis.harmonics,
        n_samples=basis.n_samples, phase_dof=a, iterations=np.array(its, int),
        success=branch.success, message="; ".join(notes), stability_method=method,
    )
