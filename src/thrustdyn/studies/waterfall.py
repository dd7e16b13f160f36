"""Sensitivity maps (waterfalls): the frequency response over one operating parameter.

For each value p of a parameter, the harmonic-balance frequency response of ``make_system(p)``
is traced by pseudo-arclength continuation (all branches, through the folds, with Floquet
stability: thrustdyn.solvers.continuation.frequency_response). Each value's response is one
point of a resumable sweep (studies/sweep.py), so an interrupted map computes only the values
it lacks. The responses are then put on a common frequency grid (paper Figs. 13, 18, 20):

- the largest and the smallest stable amplitude at each frequency (equal where the response is
  unique, different inside a bi-stable interval: the high and the low stable solution),
- the unstable (middle) branch where it exists,
- the crest (peak frequency and amplitude), the folds, the bi-stable intervals and the
  linearised natural frequency of every value,
- optionally, every solution at one excitation frequency vs the parameter (paper Fig. 14).

Each branch is cut into pieces that are monotonic in frequency and of one stability (a fold
ends one piece and starts the next); each piece is interpolated linearly onto the grid inside
its own frequency span only, never extrapolated.
"""

from __future__ import annotations

import functools
import tempfile
import types
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from thrustdyn.errors import InputError, ThrustdynError
from thrustdyn.solvers.system import MechanicalSystem
from thrustdyn.studies.sweep import point_key, run_sweep

DEFAULT_N_FREQUENCIES = 201
NAN_NOTE = ("NaN where no branch of that kind covers the frequency (outside the traced range, "
            "or no such solution there); never extrapolated")


# --------------------------------------------------------------------------------------------
# branch pieces
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BranchPiece:
    """A run of the continuation branch, monotonic in ω and of one stability."""

    omega_rad_s: np.ndarray
    """Increasing frequencies [rad/s] (the run is reversed if traced downward)."""
    amplitude_m: np.ndarray
    """Zero-to-peak amplitude of the response DOF at those frequencies [m]."""
    stable: bool
    start: int
    """Index of the first branch point of the run (in arclength order)."""
    stop: int
    """Index of its last branch point (inclusive)."""
    upward: bool
    """True when traced with ω increasing (its arclength end is then its highest ω)."""

    @property
    def end_omega_rad_s(self) -> float:
        """ω of its last point in arclength order (shared with the next piece)."""
        return float(self.omega_rad_s[-1] if self.upward else self.omega_rad_s[0])


def branch_pieces(omega, amplitude, stable, is_fold) -> list[BranchPiece]:
    """Cut a branch into pieces monotonic in ω and of one stability.

    A step between consecutive points is stable when both ends are stable or one is a fold
    next to a stable point (the convention of solvers.continuation.bistable_intervals);
    consecutive steps with the same stability and the same direction in ω form a piece.
    Neighbouring pieces share their end point (a fold, or a change of stability).
    """
    omega = np.asarray(omega, dtype=float)
    amplitude = np.asarray(amplitude, dtype=float)
    stable = np.asarray(stable, dtype=bool)
    is_fold = np.asarray(is_fold, dtype=bool)
    if omega.size < 2:
        return []
    ok = stable | is_fold
    step_stable = (ok[:-1] & ok[1:] & ~(is_fold[:-1] & is_fold[1:]) & (stable[:-1] | stable[1:]))
    direction = np.sign(np.diff(omega))
    for i in range(direction.size):  # a step of zero length continues the previous direction
        if direction[i] == 0:
            direction[i] = direction[i - 1] if i > 0 else 1.0
    pieces = []
    start = 0
    for i in range(1, direction.size + 1):
        if i == direction.size or step_stable[i] != step_stable[start] or \
                direction[i] != direction[start]:
            idx = np.arange(start, i + 1)
            if direction[start] < 0:
                idx = idx[::-1]
            pieces.append(BranchPiece(omega[idx], amplitude[idx], bool(step_stable[start]),
                                      start, i, bool(direction[start] > 0)))
            start = i
    return pieces


def pieces_on_grid(pieces: Sequence[BranchPiece], omega_grid) -> tuple[np.ndarray, ...]:
    """(max stable, min stable, max unstable) amplitude at each grid frequency [m]; NaN where
    no piece of that kind covers the frequency."""
    omega_grid = np.asarray(omega_grid, dtype=float)
    n = omega_grid.size
    stable_vals = [np.full(n, np.nan)]
    unstable_vals = [np.full(n, np.nan)]
    for p in pieces:
        inside = (omega_grid >= p.omega_rad_s[0]) & (omega_grid <= p.omega_rad_s[-1])
        if not inside.any():
            continue
        row = np.full(n, np.nan)
        row[inside] = np.interp(omega_grid[inside], p.omega_rad_s, p.amplitude_m)
        (stable_vals if p.stable else unstable_vals).append(row)
    return (_reduce(np.fmax, stable_vals), _reduce(np.fmin, stable_vals),
            _reduce(np.fmax, unstable_vals))


def _reduce(op, rows):
    out = rows[0]
    for row in rows[1:]:
        out = op(out, row)  # fmax/fmin ignore NaN (no all-NaN warning)
    return out


def solutions_at(pieces: Sequence[BranchPiece], omega: float) -> list[tuple[float, bool]]:
    """Every solution (amplitude [m], stable) of the branch at one frequency, by amplitude.

    Linear interpolation inside each piece covering ω; a point shared by two pieces (ω exactly
    at a fold or a stability change) is counted once, as the later piece.
    """
    found = []
    for k, p in enumerate(pieces):
        if not p.omega_rad_s[0] <= omega <= p.omega_rad_s[-1]:
            continue
        if k + 1 < len(pieces) and omega == p.end_omega_rad_s:
            continue  # the same point starts piece k + 1
        found.append((float(np.interp(omega, p.omega_rad_s, p.amplitude_m)), p.stable))
    return sorted(found)


# --------------------------------------------------------------------------------------------
# one value of the parameter
# --------------------------------------------------------------------------------------------
def natural_frequencies_Hz(system: MechanicalSystem) -> np.ndarray:
    """Undamped natural frequencies of the system linearised at its static equilibrium.

    Parameters
    ----------
    system : MechanicalSystem

    Returns
    -------
    ndarray, shape (n_dof,)
        √eig(K_s, M)/(2π) [Hz], sorted (solvers.linear.linear_modes_at).

    Raises
    ------
    InputError
        If the linearised stiffness is not positive definite.
    """
    from thrustdyn.solvers.linear import linear_modes_at

    frequencies = linear_modes_at(system).undamped_frequency_Hz
    if not frequencies[0] > 0:
        raise InputError("make_system(value)", float(frequencies[0]),
                         "the linearised stiffness is not positive definite at the equilibrium "
                         "(a zero undamped natural frequency)")
    return frequencies


def map_point(value: float, *, make_system: Callable[[float], MechanicalSystem],
              parameter_name: str, omega_range: tuple[float, float], harmonics: int,
              response_dof: int, continuation: dict[str, Any]) -> xr.Dataset:
    """The frequency response of make_system(value) as a Dataset (one point of the sweep):
    FrequencyResponse.to_dataset() plus the natural frequencies ('natural_frequency', Hz)."""
    from thrustdyn.solvers.continuation import frequency_response

    try:
        system = make_system(value)
        fn = natural_frequencies_Hz(system)
        response = frequency_response(system, omega_range, harmonics=harmonics,
                                      response_dof=response_dof, **continuation)
    except ThrustdynError as error:
        error.add_note(f"in the sensitivity map at {parameter_name} = {value!r}")
        raise
    ds = response.to_dataset()
    ds["natural_frequency"] = ("mode", fn, {"units": "Hz",
                                            "long_name": "undamped linearised natural frequency"})
    return ds.assign_attrs(parameter=parameter_name, parameter_value=float(value),
                           response_dof=int(response_dof))


# --------------------------------------------------------------------------------------------
# the map
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SensitivityMap:
    """Frequency responses over one parameter, on a common frequency grid (paper Figs. 13-20).

    Amplitudes are zero-to-peak of the response DOF [m]; frequencies in Hz.
    """

    parameter: str
    parameter_units: str
    values: np.ndarray
    """(n_values,) the parameter values, in parameter_units."""
    frequency_Hz: np.ndarray
    """(n_freq,) the grid."""
    amplitude_max_stable_m: np.ndarray
    """(n_values, n_freq) largest stable amplitude (the high solution where bi-stable)."""
    amplitude_min_stable_m: np.ndarray
    """(n_values, n_freq) smallest stable amplitude (the low solution where bi-stable)."""
    amplitude_unstable_m: np.ndarray
    """(n_values, n_freq) unstable-branch amplitude where it exists."""
    peak_frequency_Hz: np.ndarray
    """(n_values,) crest: frequency of the largest amplitude on the branch (refined)."""
    peak_amplitude_m: np.ndarray
    peak_interior: np.ndarray
    """(n_values,) False when the largest amplitude lies at an end of the swept range (no
    resonance crest inside it: heavily damped, or the natural frequency outside the range)."""
    natural_frequency_Hz: np.ndarray
    """(n_values,) lowest undamped linearised natural frequency."""
    fold_frequency_Hz: tuple[np.ndarray, ...]
    """Per value, the fold frequencies in branch order."""
    fold_kind: tuple[tuple[str, ...], ...]
    """Per value, 'jump-down' / 'jump-up' of each fold."""
    bistable_intervals_Hz: tuple[tuple[tuple[float, float], ...], ...]
    """Per value, the (low, high) frequency intervals with two stable solutions."""
    complete: np.ndarray
    """(n_values,) True when the continuation covered the whole frequency range."""
    at_frequency_Hz: float | None
    at_frequency_solutions: tuple[tuple[tuple[float, bool], ...], ...]
    """Per value, every (amplitude [m], stable) at at_frequency_Hz, sorted by amplitude."""
    responses: tuple[xr.Dataset, ...]
    """Each value's full frequency response (FrequencyResponse.to_dataset() form)."""
    response_dof: int
    harmonics: int
    computed: int
    reused: int
    store: Path | None

    @property
    def n_values(self) -> int:
        return self.values.size

    def _at(self, pick) -> np.ndarray:
        out = np.full(self.n_values, np.nan)
        for i, sols in enumerate(self.at_frequency_solutions):
            chosen = pick(sols)
            if chosen is not None:
                out[i] = chosen
        return out

    @property
    def at_frequency_low_stable_m(self) -> np.ndarray:
        """Smallest stable amplitude at at_frequency_Hz per value (NaN: none)."""
        return self._at(lambda s: min((a for a, st in s if st), default=None))

    @property
    def at_frequency_high_stable_m(self) -> np.ndarray:
        """Largest stable amplitude at at_frequency_Hz (equals the low one when unique)."""
        return self._at(lambda s: max((a for a, st in s if st), default=None))

    @property
    def at_frequency_unstable_m(self) -> np.ndarray:
        """Unstable amplitude at at_frequency_Hz (the largest if several; NaN: none)."""
        return self._at(lambda s: max((a for a, st in s if not st), default=None))

    def summary(self) -> list[dict[str, Any]]:
        """Per value: natural and peak frequency, peak amplitude, folds, bi-stable intervals."""
        rows = []
        for i, v in enumerate(self.values):
            row = {self.parameter: float(v),
                   "natural_frequency_Hz": float(self.natural_frequency_Hz[i]),
                   "peak_frequency_Hz": float(self.peak_frequency_Hz[i]),
                   "peak_amplitude_um": float(self.peak_amplitude_m[i] * 1e6),
                   "peak_interior": bool(self.peak_interior[i]),
                   "folds": [{"frequency_Hz": float(f), "kind": k} for f, k in
                             zip(self.fold_frequency_Hz[i], self.fold_kind[i])],
                   "bistable_intervals_Hz": [list(b) for b in self.bistable_intervals_Hz[i]],
                   "complete": bool(self.complete[i])}
            if self.at_frequency_Hz is not None:
                row["at_frequency"] = {
                    "frequency_Hz": self.at_frequency_Hz,
                    "amplitudes_um": [a * 1e6 for a, _ in self.at_frequency_solutions[i]],
                    "stable": [bool(s) for _, s in self.at_frequency_solutions[i]]}
            rows.append(row)
        return rows

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "SensitivityMap":
        """The map back from its to_dataset() form (e.g. a saved map); the per-value responses
        are not in it (responses = (), they stay in the sweep store)."""
        def rows(name, keep):
            if name not in ds:
                return [[] for _ in range(ds.sizes["parameter"])]
            return [[x for x in row if keep(x)] for row in ds[name].values]

        at = ds.attrs.get("at_frequency_Hz")
        sols = ()
        if at is not None:
            sols = tuple(tuple((float(a), bool(st)) for a, st in zip(amp, stab) if np.isfinite(a))
                         for amp, stab in zip(ds["at_frequency_amplitude"].values,
                                              ds["at_frequency_stable"].values))
        return cls(
            parameter=str(ds.attrs["parameter"]), parameter_units=str(ds.attrs["parameter_units"]),
            values=ds["parameter"].values.astype(float),
            frequency_Hz=ds["frequency"].values.astype(float),
            amplitude_max_stable_m=ds["amplitude_max_stable"].values,
            amplitude_min_stable_m=ds["amplitude_min_stable"].values,
            amplitude_unstable_m=ds["amplitude_unstable"].values,
            peak_frequency_Hz=ds["peak_frequency"].values,
            peak_amplitude_m=ds["peak_amplitude"].values,
            peak_interior=ds["peak_interior"].values.astype(bool),
            natural_frequency_Hz=ds["natural_frequency"].values,
            fold_frequency_Hz=tuple(np.array(r, dtype=float) for r in
                                    rows("fold_frequency", np.isfinite)),
            fold_kind=tuple(tuple(str(k) for k in r) for r in rows("fold_kind", bool)),
            bistable_intervals_Hz=tuple(
                tuple((float(a), float(b)) for a, b in zip(lo, hi))
                for lo, hi in zip(rows("bistable_low", np.isfinite),
                                  rows("bistable_high", np.isfinite))),
            complete=ds["complete"].values.astype(bool),
            at_frequency_Hz=None if at is None else float(at), at_frequency_solutions=sols,
            responses=(), response_dof=int(ds.attrs["response_dof"]),
            harmonics=int(ds.attrs["harmonics"]), computed=0, reused=int(ds.sizes["parameter"]),
            store=None,
        )

    def to_dataset(self) -> xr.Dataset:
        nv = self.n_values
        # padded to at least one column: a NetCDF3 2-D variable of zero size does not read back
        n_fold = max([len(f) for f in self.fold_frequency_Hz] + [1])
        n_int = max([len(b) for b in self.bistable_intervals_Hz] + [1])
        folds = np.full((nv, n_fold), np.nan)
        kinds = np.full((nv, n_fold), "", dtype=object)
        lo, hi = np.full((nv, n_int), np.nan), np.full((nv, n_int), np.nan)
        for i in range(nv):
            folds[i, :len(self.fold_frequency_Hz[i])] = self.fold_frequency_Hz[i]
            kinds[i, :len(self.fold_kind[i])] = self.fold_kind[i]
            for j, (a, b) in enumerate(self.bistable_intervals_Hz[i]):
                lo[i, j], hi[i, j] = a, b
        amp = {"units": "m", "note": NAN_NOTE}
        pv = ("parameter", "frequency")
        data = {
            "amplitude_max_stable": (pv, self.amplitude_max_stable_m, {
                **amp, "long_name": "largest stable zero-to-peak amplitude (high solution)"}),
            "amplitude_min_stable": (pv, self.amplitude_min_stable_m, {
                **amp, "long_name": "smallest stable zero-to-peak amplitude (low solution)"}),
            "amplitude_unstable": (pv, self.amplitude_unstable_m, {
                **amp, "long_name": "unstable-branch zero-to-peak amplitude"}),
            "peak_frequency": ("parameter", self.peak_frequency_Hz,
                               {"units": "Hz", "long_name": "crest: frequency of the peak"}),
            "peak_amplitude": ("parameter", self.peak_amplitude_m,
                               {"units": "m", "long_name": "crest: peak zero-to-peak amplitude"}),
            "peak_interior": ("parameter", self.peak_interior),
            "natural_frequency": ("parameter", self.natural_frequency_Hz, {
                "units": "Hz", "long_name": "lowest undamped linearised natural frequency"}),
            "fold_frequency": (("parameter", "fold"), folds,
                               {"units": "Hz", "note": "NaN pads values with fewer folds"}),
            "fold_kind": (("parameter", "fold"), kinds.astype(str)),
            "bistable_low": (("parameter", "interval"), lo,
                             {"units": "Hz", "note": "NaN pads values with fewer intervals"}),
            "bistable_high": (("parameter", "interval"), hi,
                              {"units": "Hz", "note": "NaN pads values with fewer intervals"}),
            "complete": ("parameter", self.complete),
        }
        attrs = {"parameter": self.parameter, "parameter_units": self.parameter_units,
                 "response_dof": self.response_dof, "harmonics": self.harmonics,
                 "amplitude": "zero-to-peak"}
        if self.at_frequency_Hz is not None:
            n_sol = max([len(s) for s in self.at_frequency_solutions] + [1])
            sol_amp = np.full((nv, n_sol), np.nan)
            sol_st = np.zeros((nv, n_sol), dtype=bool)
            for i, sols in enumerate(self.at_frequency_solutions):
                for j, (a, s) in enumerate(sols):
                    sol_amp[i, j], sol_st[i, j] = a, s
            note = f"at the excitation frequency {self.at_frequency_Hz:g} Hz; NaN: no such solution"
            data.update({
                "at_frequency_amplitude": (("parameter", "solution"), sol_amp, {
                    "units": "m", "note": "every solution, by amplitude; NaN pads"}),
                "at_frequency_stable": (("parameter", "solution"), sol_st),
                "at_frequency_low_stable": ("parameter", self.at_frequency_low_stable_m,
                                            {"units": "m", "note": note}),
                "at_frequency_high_stable": ("parameter", self.at_frequency_high_stable_m,
                                             {"units": "m", "note": note}),
                "at_frequency_unstable": ("parameter", self.at_frequency_unstable_m,
                                          {"units": "m", "note": note}),
            })
            attrs["at_frequency_Hz"] = float(self.at_frequency_Hz)
        return xr.Dataset(
            data,
            coords={"parameter": ("parameter", self.values,
                                  {"units": self.parameter_units, "long_name": self.parameter}),
                    "frequency": ("frequency", self.frequency_Hz, {"units": "Hz"})},
            attrs=attrs,
        )


def describe_inputs(obj: Any) -> Any:
    """A deterministic, JSON-able image of make_system and what it closes over (store key).

    Module-level functions by their qualified name; functools.partial by its function and
    arguments, described exactly (pydantic models, dataclasses, arrays by hash).
    """
    from thrustdyn.bearing.cache import canonical

    if isinstance(obj, functools.partial):
        return {"partial": describe_inputs(obj.func),
                "args": [describe_inputs(a) for a in obj.args],
                "keywords": {k: describe_inputs(v) for k, v in sorted(obj.keywords.items())}}
    if isinstance(obj, (types.FunctionType, types.BuiltinFunctionType, type)):
        return f"{obj.__module__}.{obj.__qualname__}"
    try:
        return canonical(obj)
    except TypeError as error:
        raise InputError("key_inputs", None, f"give a description of make_system's inputs for "
                         f"the store key ({error})") from None


def _check_values(values) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InputError("values", values, "must be numbers") from None
    if arr.size == 0:
        raise InputError("values", list(values), "a sensitivity map needs at least one value")
    if not np.all(np.isfinite(arr)):
        raise InputError("values", arr.tolist(), "must be finite")
    if np.unique(arr).size != arr.size:
        raise InputError("values", arr.tolist(), "values must be distinct")
    return arr


def sensitivity_map(
    make_system: Callable[[float], MechanicalSystem],
    parameter_name: str,
    values: Sequence[float],
    parameter_units: str,
    omega_range: tuple[float, float],
    harmonics: int = 7,
    store: str | Path | None = None,
    workers: int | None = 1,
    frequency_grid_Hz: Sequence[float] | None = None,
    at_frequency_Hz: float | None = None,
    *,
    response_dof: int = 0,
    n_frequencies: int = DEFAULT_N_FREQUENCIES,
    continuation: dict[str, Any] | None = None,
    key_inputs: Any = None,
    before_compute: Callable[[list[float]], None] | None = None,
    executor=None,
    progress: bool = False,
) -> SensitivityMap:
    """Frequency response of make_system(v) for every v of values, on a common grid.

    make_system: picklable callable value -> MechanicalSystem (module-level function or
    functools.partial) when workers > 1; omega_range (ω_min, ω_max) [rad/s] of the
    continuation; store: folder of the per-value results (resumable; None: a temporary one);
    frequency_grid_Hz: the map's grid (default n_frequencies points over omega_range);
    at_frequency_Hz: an excitation frequency at which every solution is extracted (Fig. 14);
    continuation: extra keywords of frequency_response (ds, ds_max, max_points, ...);
    key_inputs: what identifies make_system in the store key (default: describe_inputs of it,
    i.e. its name and arguments, not its code: use a new store after editing the function);
    before_compute: called with the values the store lacks, before they are computed (e.g. to
    fill a cache shared by those values once, in parallel).
    """
    from thrustdyn.solvers.continuation import _check_range

    if not isinstance(parameter_name, str) or not parameter_name:
        raise InputError("parameter_name", parameter_name, "must be a non-empty string")
    vals = _check_values(values)
    lo, hi = _check_range(omega_range)
    if int(harmonics) != harmonics or harmonics < 1:
        raise InputError("harmonics", harmonics, "must be an integer >= 1")
    if frequency_grid_Hz is None:
        if int(n_frequencies) < 2:
            raise InputError("n_frequencies", n_frequencies, "must be >= 2")
        grid = np.linspace(lo, hi, int(n_frequencies)) / (2 * np.pi)
    else:
        grid = np.asarray(frequency_grid_Hz, dtype=float).ravel()
        if grid.size < 1 or not np.all(np.isfinite(grid)) or np.any(np.diff(grid) <= 0):
            raise InputError("frequency_grid_Hz", grid.tolist(),
                             "must be finite and strictly increasing")
    if at_frequency_Hz is not None:
        at_frequency_Hz = float(at_frequency_Hz)
        if not lo <= 2 * np.pi * at_frequency_Hz <= hi:
            raise InputError("at_frequency_Hz", at_frequency_Hz,
                             f"outside the swept range [{lo / (2 * np.pi):g}, "
                             f"{hi / (2 * np.pi):g}] Hz")
    continuation = dict(continuation or {})
    fn = functools.partial(map_point, make_system=make_system, parameter_name=parameter_name,
                           omega_range=(lo, hi), harmonics=int(harmonics),
                           response_dof=int(response_dof), continuation=continuation)
    fixed = {"study": "sensitivity_map", "parameter": parameter_name,
             "omega_range": [repr(lo), repr(hi)], "harmonics": int(harmonics),
             "response_dof": int(response_dof), "continuation": continuation,
             "system": describe_inputs(make_system) if key_inputs is None else key_inputs}
    points = [{"value": float(v)} for v in vals]
    if before_compute is not None:
        missing = [float(v) for v in vals if store is None or
                   not stored_point_path(store, v, fixed).exists()]
        if missing:
            before_compute(missing)
    if store is None:
        with tempfile.TemporaryDirectory(prefix="thrustdyn-map-") as tmp:
            sweep = run_sweep(fn, points, tmp, fixed=fixed, workers=workers, executor=executor,
                              progress=progress, description=f"map over {parameter_name}")
        store_path = None
    else:
        sweep = run_sweep(fn, points, store, fixed=fixed, workers=workers, executor=executor,
                          progress=progress, description=f"map over {parameter_name}")
        store_path = sweep.store
    return assemble_map(sweep.datasets, parameter_name, vals, parameter_units, grid,
                        at_frequency_Hz, response_dof, int(harmonics), sweep.computed,
                        sweep.reused, store_path)


def stored_point_path(store, value, fixed) -> Path:
    """Where run_sweep keeps the point of one value (to tell what a resume will reuse)."""
    return Path(store) / f"{point_key({'value': float(value)}, fixed)}.nc"


def assemble_map(datasets, parameter_name, values, parameter_units, grid_Hz, at_frequency_Hz,
                 response_dof, harmonics, computed=0, reused=0, store=None) -> SensitivityMap:
    """Put each value's response Dataset (map_point form) on the common grid."""
    grid_w = 2 * np.pi * np.asarray(grid_Hz, dtype=float)
    nv, nf = len(datasets), grid_w.size
    amax, amin, auns = (np.full((nv, nf), np.nan) for _ in range(3))
    peak_f, peak_a, nat = np.full(nv, np.nan), np.full(nv, np.nan), np.full(nv, np.nan)
    folds, kinds, intervals, sols = [], [], [], []
    complete = np.zeros(nv, dtype=bool)
    interior = np.zeros(nv, dtype=bool)
    for i, ds in enumerate(datasets):
        omega = ds["omega"].values
        amp = ds["amplitude"].values[:, response_dof]
        pieces = branch_pieces(omega, amp, ds["stable"].values, ds["is_fold"].values)
        amax[i], amin[i], auns[i] = pieces_on_grid(pieces, grid_w)
        if "peak_frequency_Hz" in ds.attrs:
            peak_f[i] = float(ds.attrs["peak_frequency_Hz"])
            peak_a[i] = float(ds.attrs["peak_amplitude_m"])
        else:  # too short a branch for a refined peak: the largest traced amplitude
            j = int(np.argmax(amp))
            peak_f[i], peak_a[i] = omega[j] / (2 * np.pi), amp[j]
        w_lo, w_hi = omega.min(), omega.max()
        tol = 1e-9 * (w_hi - w_lo)
        interior[i] = w_lo + tol < 2 * np.pi * peak_f[i] < w_hi - tol
        nat[i] = float(ds["natural_frequency"].values[0])
        folds.append(np.asarray(ds["fold_frequency"].values, dtype=float))
        kinds.append(tuple(str(k) for k in ds["fold_kind"].values))
        intervals.append(tuple((float(a), float(b)) for a, b in
                               zip(ds["bistable_low"].values, ds["bistable_high"].values)))
        complete[i] = bool(ds.attrs.get("success", True))
        if at_frequency_Hz is not None:
            sols.append(tuple(solutions_at(pieces, 2 * np.pi * at_frequency_Hz)))
        else:
            sols.append(())
    return SensitivityMap(
        parameter=parameter_name, parameter_units=parameter_units,
        values=np.asarray(values, dtype=float), frequency_Hz=np.asarray(grid_Hz, dtype=float),
        amplitude_max_stable_m=amax, amplitude_min_stable_m=amin, amplitude_unstable_m=auns,
        peak_frequency_Hz=peak_f, peak_amplitude_m=peak_a, peak_interior=interior,
        natural_frequency_Hz=nat,
        fold_frequency_Hz=tuple(folds), fold_kind=tuple(kinds),
        bistable_intervals_Hz=tuple(intervals), complete=complete,
        at_frequency_Hz=at_frequency_Hz, at_frequency_solutions=tuple(sols),
        responses=tuple(datasets), response_dof=int(response_dof), harmonics=int(harmonics),
        computed=int(computed), reused=int(reused), store=store,
    )
