"""Frequency response by harmonic balance with pseudo-arclength continuation in ω.

Traces the periodic response of a MechanicalSystem over [ω_min, ω_max] through folds (all three
branches of a bent peak), locates the folds exactly (zero of the ω-component of the tangent), the
amplitude peak (zero of its derivative along the branch), the Floquet stability of every point
(Hill's method), the bi-stable intervals (ω ranges where two stable solutions coexist) and the
share of the highest harmonic per point (the convergence with H).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.solvers.arclength import Arclength, ArclengthOptions
from thrustdyn.solvers.branches import bistable_intervals  # noqa: F401  (re-exported)
from thrustdyn.solvers.fourier import (
    FourierBasis, default_n_samples, extremal_states, orbit_min_gap, series_extrema,
)
from thrustdyn.solvers.harmonic_balance import (
    HarmonicBalance, ScaledResidual, feasible_step, linear_guess, newton_hb)
from thrustdyn.solvers.static import static_equilibrium
from thrustdyn.solvers.saltation import crossing_points
from thrustdyn.solvers.stability import floquet_spectra_batch, stability_method_for
from thrustdyn.solvers.system import MechanicalSystem, film_thicknesses, has_films
from thrustdyn.units import hz_to_rad_s, rad_s_to_hz

if TYPE_CHECKING:  # imported in to_dataset: a task that makes no Dataset never loads xarray
    import xarray as xr


@dataclass(frozen=True)
class FoldPoint:
    """A limit point of the frequency response (dω/ds = 0).

    Attributes
    ----------
    omega_rad_s : float
        Excitation frequency of the fold [rad/s].
    amplitude_m : numpy.ndarray
        Zero-to-peak amplitude per DOF [m].
    coefficients_m : numpy.ndarray
        Fourier coefficients (2H+1, n) [m].
    kind : str
        'jump-down' (ω turns back: a sweep up jumps down here) or 'jump-up'.
    index : int
        Index of the fold in the branch arrays (it is inserted as a point).
    """

    omega_rad_s: float
    amplitude_m: np.ndarray
    """Zero-to-peak amplitude per DOF [m]."""
    coefficients_m: np.ndarray
    kind: str
    """'jump-down' (ω turns back: a sweep up jumps down here) or 'jump-up'."""
    index: int
    """Index of the fold in the branch arrays (it is inserted as a point)."""


@dataclass(frozen=True)
class PeakPoint:
    """The largest response amplitude along the branch.

    Attributes
    ----------
    omega_rad_s : float
        Its excitation frequency [rad/s].
    amplitude_m : float
        Zero-to-peak amplitude of the response DOF [m].
    dof : int
        The response DOF.
    """
    omega_rad_s: float
    amplitude_m: float
    dof: int


@dataclass(frozen=True)
class FrequencyResponse:
    """HB frequency response along the continuation branch (point order = arclength order).

    Every point returned is converged and keeps every film open.

    Attributes
    ----------
    omega_rad_s : numpy.ndarray
        Excitation frequency of each point [rad/s].
    coefficients_m : numpy.ndarray
        (n_points, 2H+1, n) Fourier coefficients [m].
    amplitude_m : numpy.ndarray
        (n_points, n) zero-to-peak (max − min)/2 [m].
    peak_to_peak_m : numpy.ndarray
        (n_points, n) max − min [m].
    mean_m : numpy.ndarray
        (n_points, n) mean position (the zeroth harmonic) [m].
    min_gap_m : numpy.ndarray
        Smallest gap over the orbit at each point [m].
    min_film_m : numpy.ndarray
        Smallest physical film over the orbit at each point [m].
    multipliers : numpy.ndarray
        (n_points, 2n) Floquet multipliers (NaN where stability was not computed).
    stable : numpy.ndarray
        Asymptotic stability of each point (every |ρ| < 1).
    is_fold : numpy.ndarray
        True at the inserted fold points.
    folds : tuple of FoldPoint
        The limit points, in branch order.
    peak : PeakPoint or None
        The largest amplitude of the response DOF.
    bistable_intervals : tuple of (float, float)
        Frequency intervals [rad/s] with two stable solutions.
    harmonics : int
        Harmonic order H.
    n_samples : int
        Time samples of the AFT.
    iterations : numpy.ndarray
        Newton iterations per point.
    success : bool
        False when the branch could not be completed over the frequency range.
    message : str
        Why the continuation stopped.
    stability_method : str
        'hill', 'magnus' or 'condensed' (solvers.stability.stability_method_for), with
        '+saltation' ('magnus') or '+magnus-saltation' where some orbits cross a jump of the
        force law (those points: the Magnus monodromy with saltation matrices).
    log_multiplier_moduli : numpy.ndarray or None
        (n_points, 2n) ln|ρ| of the multipliers [-], finite where |ρ| overflows (None
        without stability).
    log_monodromy_determinant : numpy.ndarray or None
        (n_points,) ln det Φ(T) exact for the monodromy's steps [-] (Liouville's formula on
        them: Σ tr Ω_k of the Magnus steps, det 1 for a saltation matrix); NaN for a method
        without steps (Hill, condensed); None without stability.
    """

    omega_rad_s: np.ndarray
    coefficients_m: np.ndarray
    """(n_points, 2H+1, n) Fourier coefficients [m]."""
    amplitude_m: np.ndarray
    """(n_points, n) zero-to-peak (max − min)/2 [m]."""
    peak_to_peak_m: np.ndarray
    mean_m: np.ndarray
    min_gap_m: np.ndarray
    """Smallest gap (the margin the solver keeps > 0) per point [m], over the AFT samples and
    the refined extrema of each DOF."""
    min_film_m: np.ndarray
    """Smallest film per point [m] (``system.films`` if it has one, else the gaps), over the
    same instants as min_gap_m."""
    multipliers: np.ndarray
    """(n_points, 2n) Floquet multipliers (complex)."""
    stable: np.ndarray
    is_fold: np.ndarray
    folds: tuple[FoldPoint, ...]
    peak: PeakPoint | None
    bistable_intervals: tuple[tuple[float, float], ...]
    """(ω_lo, ω_hi) [rad/s] where two stable solutions coexist."""
    harmonics: int
    n_samples: int
    iterations: np.ndarray
    success: bool
    message: str
    stability_method: str = "hill"
    """Floquet method of the multipliers: "hill", "magnus" or "none" (stability=False)."""
    log_multiplier_moduli: np.ndarray | None = None
    """(n_points, 2n) ln|ρ| [-], finite where |ρ| overflows (None: not computed)."""
    log_monodromy_determinant: np.ndarray | None = None
    """(n_points,) ln det Φ(T) exact for the monodromy's steps [-] (NaN: a method without
    steps; None: not computed)."""

    @property
    def highest_harmonic_ratio(self) -> np.ndarray:
        """Per point, ‖Q_H‖/‖Q_1…H‖ (all DOFs): the share of the highest harmonic kept, an
        a-posteriori indicator of the convergence with H (1 at H = 1 by definition)."""
        return harmonic_ratio(self.coefficients_m)

    @property
    def frequency_Hz(self) -> np.ndarray:
        return rad_s_to_hz(self.omega_rad_s)

    @property
    def n_points(self) -> int:
        return self.omega_rad_s.size

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        K, n = self.coefficients_m.shape[1:]
        orders = FourierBasis(self.harmonics, self.n_samples).orders
        mag = np.abs(self.multipliers)
        ds = xr.Dataset(
            {
                "omega": ("point", self.omega_rad_s, {"units": "rad/s"}),
                "frequency": ("point", self.frequency_Hz, {"units": "Hz"}),
                "coefficients": (("point", "coefficient", "dof"), self.coefficients_m, {"units": "m"}),
                "amplitude": (("point", "dof"), self.amplitude_m,
                              {"units": "m", "long_name": "zero-to-peak amplitude"}),
                "peak_to_peak": (("point", "dof"), self.peak_to_peak_m, {"units": "m"}),
                "mean_position": (("point", "dof"), self.mean_m, {"units": "m"}),
                "min_film": ("point", self.min_film_m, {"units": "m"}),
                "min_gap": ("point", self.min_gap_m, {"units": "m",
                                                      "long_name": "margin kept by the solver"}),
                "multiplier_real": (("point", "multiplier"), self.multipliers.real, {"units": "1"}),
                "multiplier_imag": (("point", "multiplier"), self.multipliers.imag, {"units": "1"}),
                "max_multiplier": ("point", mag.max(axis=1) if mag.size else mag, {"units": "1"}),
                "stable": ("point", self.stable),
                "is_fold": ("point", self.is_fold),
                "fold_frequency": ("fold", rad_s_to_hz(np.array([f.omega_rad_s for f in self.folds])),
                                   {"units": "Hz"}),
                "fold_amplitude": (("fold", "dof"),
                                   np.array([f.amplitude_m for f in self.folds]).reshape(-1, n),
                                   {"units": "m"}),
                "fold_kind": ("fold", np.array([f.kind for f in self.folds], dtype=str)),
                "bistable_low": ("interval", rad_s_to_hz(np.array([b[0] for b in self.bistable_intervals])), {"units": "Hz"}),
                "bistable_high": ("interval", rad_s_to_hz(np.array([b[1] for b in self.bistable_intervals])), {"units": "Hz"}),
                "highest_harmonic_ratio": ("point", self.highest_harmonic_ratio, {"units": "1"}),
                "newton_iterations": ("point", np.asarray(self.iterations, dtype=int),
                                      {"units": "1"}),
            },
            coords={"point": np.arange(self.n_points), "coefficient": np.arange(K),
                    "order": ("coefficient", orders), "dof": np.arange(n)},
            attrs={"harmonics": self.harmonics, "n_samples": self.n_samples,
                   "success": self.success, "message": self.message,
                   "stability_method": self.stability_method},
        )
        if self.log_multiplier_moduli is not None:
            ds["log_multiplier_modulus"] = (("point", "multiplier"), self.log_multiplier_moduli,
                                            {"units": "1", "long_name": "ln|multiplier|"})
        if self.log_monodromy_determinant is not None:
            ds["log_monodromy_determinant"] = ("point", self.log_monodromy_determinant, {
                "units": "1", "long_name": "ln det of the monodromy, exact for its steps "
                "(NaN: a method without steps)"})
        if self.peak is not None:
            ds.attrs.update(peak_frequency_Hz=rad_s_to_hz(self.peak.omega_rad_s),
                            peak_amplitude_m=self.peak.amplitude_m,
                            peak_omega_rad_s=self.peak.omega_rad_s, peak_dof=self.peak.dof)
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "FrequencyResponse":
        """The response a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        The folds are the points flagged ``is_fold`` (each FoldPoint is its point's
        frequency, amplitude and coefficients, as the continuation inserts it), the
        bi-stable intervals come back from Hz. A Dataset written before ``newton_iterations``,
        ``log_multiplier_modulus`` and ``log_monodromy_determinant`` (those two None) or
        ``peak_omega_rad_s`` / ``peak_dof`` were stored gives zero iterations and the peak
        from ``peak_frequency_Hz`` on DOF 0. Extra variables (a sweep point's natural
        frequencies) are ignored.

        Parameters
        ----------
        ds : xarray.Dataset
            FrequencyResponse.to_dataset() form.

        Returns
        -------
        FrequencyResponse
        """
        omega = np.asarray(ds["omega"].values, dtype=float)
        C = np.asarray(ds["coefficients"].values, dtype=float)
        amplitude = np.asarray(ds["amplitude"].values, dtype=float)
        is_fold = np.asarray(ds["is_fold"].values, dtype=bool)
        kinds = [str(k) for k in np.asarray(ds["fold_kind"].values).ravel()]
        folds = tuple(FoldPoint(omega_rad_s=float(omega[j]), amplitude_m=amplitude[j].copy(),
                                coefficients_m=C[j].copy(), kind=kind, index=int(j))
                      for j, kind in zip(np.flatnonzero(is_fold), kinds))
        attrs = ds.attrs
        peak = None
        if "peak_amplitude_m" in attrs:
            w_peak = (float(attrs["peak_omega_rad_s"]) if "peak_omega_rad_s" in attrs
                      else hz_to_rad_s(float(attrs["peak_frequency_Hz"])))
            peak = PeakPoint(omega_rad_s=w_peak, amplitude_m=float(attrs["peak_amplitude_m"]),
                             dof=int(attrs.get("peak_dof", 0)))
        intervals = tuple((hz_to_rad_s(float(lo)), hz_to_rad_s(float(hi))) for lo, hi in
                          zip(ds["bistable_low"].values, ds["bistable_high"].values))
        iterations = (np.asarray(ds["newton_iterations"].values, dtype=int)
                      if "newton_iterations" in ds else np.zeros(omega.size, dtype=int))
        return cls(
            omega_rad_s=omega, coefficients_m=C, amplitude_m=amplitude,
            peak_to_peak_m=np.asarray(ds["peak_to_peak"].values, dtype=float),
            mean_m=np.asarray(ds["mean_position"].values, dtype=float),
            min_gap_m=np.asarray(ds["min_gap"].values, dtype=float),
            min_film_m=np.asarray(ds["min_film"].values, dtype=float),
            multipliers=(np.asarray(ds["multiplier_real"].values, dtype=float)
                         + 1j * np.asarray(ds["multiplier_imag"].values, dtype=float)),
            stable=np.asarray(ds["stable"].values, dtype=bool), is_fold=is_fold, folds=folds,
            peak=peak, bistable_intervals=intervals, harmonics=int(attrs["harmonics"]),
            n_samples=int(attrs["n_samples"]), iterations=iterations,
            success=bool(attrs["success"]), message=str(attrs["message"]),
            stability_method=str(attrs.get("stability_method", "hill")),
            log_multiplier_moduli=(np.asarray(ds["log_multiplier_modulus"].values, dtype=float)
                                   if "log_multiplier_modulus" in ds else None),
            log_monodromy_determinant=(
                np.asarray(ds["log_monodromy_determinant"].values, dtype=float)
                if "log_monodromy_determinant" in ds else None))


def harmonic_ratio(coefficients: np.ndarray) -> np.ndarray:
    """The highest harmonic's share ‖Q_H‖/‖Q_1…H‖ of each point (a truncation check of H).

    Parameters
    ----------
    coefficients : numpy.ndarray
        Fourier coefficients (n_points, 2H+1, n) [m].

    Returns
    -------
    numpy.ndarray
        (n_points,) ratio [-].
    """
    C = np.asarray(coefficients, float)
    dyn = np.sqrt(np.sum(C[:, 1:, :] ** 2, axis=(1, 2)))
    top = np.sqrt(np.sum(C[:, -2:, :] ** 2, axis=(1, 2)))
    return np.divide(top, dyn, out=np.zeros_like(dyn), where=dyn > 0)


def corner_fold_clusters(tangents, jumps, located=()):
    """Group the sign changes of dω/ds that jump at kinks into the folds they make together.

    An AFT sample crossing a kink of the law (a contact edge, a dead band's edge) makes the
    sampled HB residual piecewise smooth: dω/ds jumps at every corner of the branch by about
    the weight of one sample, so where the smooth part of dω/ds is smaller than those jumps it
    changes sign at corner after corner (a zigzag of ω(s) of the jumps' size). The exact
    Galerkin residual (integrals, not samples) of a continuous law is C¹ and has no such
    corners: those sign changes are one fold of the branch (an odd number of them) or none
    (an even number). Consecutive jump sign changes i < j are the same fold when no point
    between them has |dω/ds| above the larger of their two jumps (the sawtooth alone can
    reverse the sign there); a sign change located as a smooth zero (``located``) is a fold
    of its own and separates clusters.

    Parameters
    ----------
    tangents : sequence of numpy.ndarray
        Unit tangents of the branch's points, ω-component last.
    jumps : sequence of int
        Indices i of the jump sign changes (between points i and i + 1), increasing.
    located : sequence of int
        Indices of the sign changes located as zeros of dω/ds.

    Returns
    -------
    list of (int, int)
        (first, last) jump indices of each cluster: the cluster spans points first … last + 1.
    """
    w_slope = np.array([t[-1] for t in tangents])
    clusters = []
    for i in jumps:
        if clusters:
            first, last = clusters[-1]
            limit = max(abs(w_slope[last + 1] - w_slope[last]), abs(w_slope[i + 1] - w_slope[i]))
            between = w_slope[last + 1:i + 1]
            if (not any(last < k < i for k in located)
                    and np.all(np.abs(between) <= limit)):
                clusters[-1] = (first, i)
                continue
        clusters.append((i, i))
    return clusters


def _check_range(omega_range):
    try:
        lo, hi = (float(v) for v in omega_range)
    except (TypeError, ValueError):
        raise InputError("omega_range", omega_range, "must be two numbers (ω_min, ω_max)") from None
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo <= 0:
        raise InputError("omega_range", omega_range, "must be finite and positive")
    if hi <= lo:
        raise InputError("omega_range", omega_range, "zero-length or reversed frequency range")
    return lo, hi


def frequency_response(
    system: MechanicalSystem,
    omega_range: tuple[float, float],
    harmonics: int = 7,
    n_samples: int | None = None,
    q0: np.ndarray | None = None,
    stability: bool = True,
    response_dof: int = 0,
    tol: float = 1e-10,
    ds: float = 0.05,
    ds_max: float = 0.3,
    max_points: int = 2000,
    max_angle_deg: float = 12.0,
    amplitude_scale: float | None = None,
    stability_method: str = "auto",
    corner_ds: float | None = 1e-4,
) -> FrequencyResponse:
    """Frequency response over omega_range by harmonic balance and pseudo-arclength continuation.

    The orbit x(t) = Q₀ + Σ_k (Q_{2k−1} cos kωt + Q_{2k} sin kωt) solves the Galerkin
    projection of M·x'' + f(x, x') = f_static + f_exc·sin ωt, the nonlinear force by the
    alternating frequency-time method (Cameron & Griffin, J. Appl. Mech. 56, 1989); the
    branch is swept upward from ω_min, folds are located (dω/ds = 0) and inserted, and the
    stability of each point comes from the Floquet multipliers (solvers.stability).

    Parameters
    ----------
    system : MechanicalSystem
        The system.
    omega_range : tuple of float
        (ω_min, ω_max) [rad/s].
    harmonics : int
        Harmonic order H.
    n_samples : int, optional
        Time samples of the AFT (default from H).
    q0 : numpy.ndarray, optional
        Start coefficients (2H+1, n) [m] at ω_min (default: the linear response about the
        static equilibrium).
    stability : bool
        Compute the Floquet multipliers.
    response_dof : int
        DOF of the peak and the amplitude scale.
    tol : float
        Newton tolerance (relative residual).
    ds, ds_max : float
        Initial and largest arclength step (scaled units).
    max_points : int
        Largest number of points.
    max_angle_deg : float
        Largest tangent turn per step [deg].
    amplitude_scale : float, optional
        Scale of the coefficients [m] (default: the larger of the start amplitude and 5 % of
        the smallest film); ω is scaled by ω_max − ω_min.
    stability_method : str
        'auto' (the cheapest method that meets the stated accuracy:
        solvers.stability.stability_method_for), 'hill', 'magnus' or 'condensed'.
    corner_ds : float or None
        Steps (scaled) below which a rejected step tries to cross a corner of the branch
        (ArclengthOptions.corner_ds; None: never). A piecewise law (a contact, a dead band)
        makes the sampled HB residual piecewise smooth: the branch has a corner wherever an
        AFT sample crosses a band edge, and dω/ds jumps there. Sign changes of dω/ds by such
        jumps (no zero to refine) that the jumps alone can make are merged
        (:func:`corner_fold_clusters`): an odd number of them is one fold, at the cluster's
        extreme ω, located to within the cluster's ω-span (said in ``message``); an even number
        is none (a zigzag of the sampled branch). A fold located as a smooth zero of dω/ds is
        never merged.

    Returns
    -------
    FrequencyResponse
        Its ``success``/``message`` report a branch that could not be completed (e.g. every
        step would close a film); points returned are always converged.

    Raises
    ------
    InputError
        For a bad frequency range or options.
    FilmClosureError
        When the start point already closes a film.
    ConvergenceError
        When Newton does not converge at the start point ω_min.
    """
    lo, hi = _check_range(omega_range)
    if int(harmonics) != harmonics or harmonics < 1:
        raise InputError("harmonics", harmonics, "must be an integer >= 1")
    if not 0 <= response_dof < system.n_dof:
        raise InputError("response_dof", response_dof, f"must be in [0, {system.n_dof})")
    if corner_ds is not None and not corner_ds > 0:
        raise InputError("corner_ds", corner_ds, "must be > 0 (or None: no corner crossing)")
    basis = FourierBasis(int(harmonics), n_samples or default_n_samples(int(harmonics)))
    hb = HarmonicBalance(system, basis)
    n, K = system.n_dof, basis.size
    method = stability_method_for(hb, stability_method)
    if q0 is None:
        q0 = linear_guess(system, basis, lo, static_equilibrium(system))
    q_start, _, _ = newton_hb(hb, q0, lo, tol=tol)

    X0, _ = hb.samples(q_start, lo)
    g0 = hb.min_gap(X0)
    g_start = orbit_min_gap(hb, q_start, X0)
    if g_start <= 0:
        raise FilmClosureError("min gap at omega_min [m]", g_start, 0.0,
                               "the periodic solution at the start of the range closes a film")
    dyn = np.linalg.norm(q_start[n:])
    if amplitude_scale is None:
        amplitude_scale = max(dyn, 0.05 * g0 if np.isfinite(g0) else 0.0, 1e-300)
    fscale = hb.force_scale(q_start, lo)
    scale = np.append(np.full(n * K, amplitude_scale), hi - lo)

    fun = ScaledResidual(hb, amplitude_scale, hi - lo, fscale)

    def positions_at(y):  # the positions of the last residual, reused by the checks
        last = fun.last_y
        if last is y or (last is not None and (last == y).all()):
            return fun.last_positions
        return hb.positions(y[:-1])

    def step_limit(y, dy):
        return feasible_step(hb, y[:-1], dy[:-1], y[-1], dy[-1], X0=positions_at(y))

    def admissible(y):  # no film closes, at the samples or between them
        return orbit_min_gap(hb, y[:-1], positions_at(y), screen=True) > 0

    opts = ArclengthOptions(ds=ds, ds_max=ds_max, max_points=max_points, tol=tol,
                            max_angle_deg=max_angle_deg, corner_ds=corner_ds)
    has_gaps = hb.gaps(X0).size > 0
    engine = Arclength(fun, scale, opts, step_limit if has_gaps else None,
                       admissible if has_gaps else None, prescaled=True)
    t0 = np.zeros(n * K + 1)
    t0[-1] = 1.0
    y0 = np.append(q_start, lo)
    branch = engine.run(y0, t0, bounds={n * K: (lo, hi)})

    # folds and peak, located between consecutive points and inserted into the branch
    ys, ts = list(branch.y), list(branch.t)
    its = list(branch.iterations)
    flags = [False] * len(ys)

    def fold_monitor(y, t):
        return t[-1]

    inserted = []
    notes = [branch.message] if branch.message else []
    corners = set(branch.corners)
    jumps = []  # sign changes of dω/ds by a jump (at a kink): no zero to refine
    for i in range(len(ys) - 1):
        if ts[i][-1] * ts[i + 1][-1] < 0:
            kind = "jump-down" if ts[i][-1] > 0 else "jump-up"
            if i + 1 in corners:  # the branch turns back at a kink: the fold is that corner
                jumps.append(i)
                continue
            found = engine.locate(ys[i], ts[i], ys[i + 1], ts[i + 1], fold_monitor, tol=1e-10)
            if found is not None:
                inserted.append((i, found, kind))
            elif corner_ds is not None:
                jumps.append(i)
            else:
                notes.append(f"a fold between {ys[i][-1]:.6g} and {ys[i + 1][-1]:.6g} rad/s "
                             "could not be refined")
    located = [i for i, _, _ in inserted]
    for c_lo, c_hi in corner_fold_clusters(ts, jumps, located):
        w = [float(ys[k][-1]) for k in range(c_lo, c_hi + 2)]
        n_changes = sum(c_lo <= i <= c_hi for i in jumps)
        if ts[c_lo][-1] * ts[c_hi + 1][-1] > 0:  # an even number of turns: a zigzag
            notes.append(f"{n_changes} sign changes of dω/ds at kinks of the sampled branch "
                         f"within [{min(w):.6g}, {max(w):.6g}] rad/s cancel: no fold")
            continue
        kind = "jump-down" if ts[c_lo][-1] > 0 else "jump-up"
        # the turning point of the sampled branch: its extreme ω over the cluster
        k = c_lo + int(np.argmax(w) if kind == "jump-down" else np.argmin(w))
        flags[k] = kind
        merged = f" ({n_changes} sign changes of dω/ds merged)" if n_changes > 1 else ""
        notes.append(f"a fold at a kink of the sampled branch{merged} at {w[k - c_lo]:.6g} "
                     f"rad/s: located to within [{min(w):.6g}, {max(w):.6g}] rad/s")
    for off, (i, (y, t), kind) in enumerate(inserted):
        j = i + 1 + off
        ys.insert(j, y)
        ts.insert(j, t)
        its.insert(j, 0)
        flags.insert(j, kind)

    Yarr = np.array(ys)
    omega = Yarr[:, -1]
    C = Yarr[:, :-1].reshape(-1, K, n)
    xmax, xmin, tmax, tmin = series_extrema(basis, C, return_tau=True)
    amplitude = (xmax - xmin) / 2
    # peak of the response DOF: the largest amplitude, refined as the zero of d(amp)/ds
    peak = None
    if len(ys) > 2:
        ip = int(np.argmax(amplitude[:, response_dof]))
        cand = [ip - 1, ip] if ip > 0 else [ip]
        cand = [c for c in cand if c + 1 < len(ys)]

        def damp_from(t, t_max, t_min):
            # envelope theorem: d/ds x(τ*) = E(τ*)·dQ/ds at the extremal instants τ*
            tq = t[:-1].reshape(K, n) * amplitude_scale
            Eg = basis.matrix(np.array([t_max[response_dof], t_min[response_dof]]))
            return 0.5 * (Eg[0] - Eg[1]) @ tq[:, response_dof]

        def damp(y, t):
            _, _, t_max, t_min = series_extrema(basis, y[:-1].reshape(K, n), return_tau=True)
            return damp_from(t, t_max, t_min)

        def damp_at(i):  # at branch point i: the phases of the branch's series_extrema above
            return damp_from(ts[i], tmax[i], tmin[i])  # (the same numbers as damp's own)

        best = (float(amplitude[ip, response_dof]), float(omega[ip]))
        for c in cand:
            found = engine.locate(ys[c], ts[c], ys[c + 1], ts[c + 1], damp, tol=1e-10,
                                  ends=(damp_at(c), damp_at(c + 1)))
            if found is not None:
                yp = found[0]
                mx, mn = series_extrema(basis, yp[:-1].reshape(K, n))
                a = float((mx - mn)[response_dof] / 2)
                if a > best[0]:
                    best = (a, float(yp[-1]))
        peak = PeakPoint(omega_rad_s=best[1], amplitude_m=best[0], dof=response_dof)

    # gaps and films at the AFT samples and at the refined extrema of every DOF (the states
    # x(τ*) there): exact for a 1-DOF model, whose gaps are affine in x
    p = len(ys)
    N = basis.n_samples + 2 * n
    X_all = np.concatenate([np.matmul(basis.E, C).transpose(2, 0, 1),
                            extremal_states(basis, C, (tmax, tmin)).reshape(n, p, 2 * n)],
                           axis=2).reshape(n, p * N)
    g_all = np.asarray(system.gaps(X_all))
    mins = g_all.reshape(-1, p, N).min(axis=(0, 2)) if g_all.size else np.full(p, np.inf)
    if has_films(system):
        films = film_thicknesses(system, X_all).reshape(-1, p, N).min(axis=(0, 2))
    else:
        films = mins
    if stability:
        Y = np.array(ys)
        crossed = crossing_points(hb, Y)  # once: the method's check, the saltation steps, the note
        method = stability_method_for(hb, stability_method, Y, crossed)
        spectra = floquet_spectra_batch(hb, Y, stability_method, crossings=crossed)
        mult = spectra.multipliers
        n_cross = int(np.sum(crossed))
        if n_cross:
            method = f"{method}+saltation" if method == "magnus" else \
                f"{method}+magnus-saltation"
            notes.append(f"{n_cross} of {len(ys)} orbits cross a jump of the force law: "
                         "their multipliers by the Magnus monodromy with the saltation "
                         "matrices of the crossings")
        stable = np.max(np.abs(mult), axis=1) < 1.0 - 1e-9
    else:
        mult = np.full((len(ys), 2 * n), np.nan + 0j)
        stable = np.zeros(len(ys), dtype=bool)
        spectra = None
    is_fold = np.array([bool(f) for f in flags])
    stable = stable & ~is_fold
    folds = tuple(
        FoldPoint(omega_rad_s=float(omega[j]), amplitude_m=amplitude[j].copy(),
                  coefficients_m=C[j].copy(), kind=flags[j], index=j)
        for j in range(len(ys)) if flags[j]
    )
    intervals = bistable_intervals(omega, stable, is_fold) if stability else ()
    return FrequencyResponse(
        omega_rad_s=omega, coefficients_m=C, amplitude_m=amplitude, peak_to_peak_m=xmax - xmin,
        mean_m=C[:, 0, :].copy(), min_gap_m=mins, min_film_m=films, multipliers=mult, stable=stable, is_fold=is_fold,
        folds=folds, peak=peak, bistable_intervals=intervals, harmonics=basis.harmonics,
        n_samples=basis.n_samples, iterations=np.array(its), success=branch.success,
        message="; ".join(notes), stability_method=method if stability else "none",
        log_multiplier_moduli=None if spectra is None else spectra.log_modulus,
        log_monodromy_determinant=None if spectra is None else spectra.log_abs_determinant,
    )
