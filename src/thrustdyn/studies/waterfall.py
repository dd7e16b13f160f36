"""Sensitivity maps (waterfalls): the frequency response over one operating parameter.

For each value p of a parameter, the harmonic-balance frequency response of ``make_system(p)``
is traced by pseudo-arclength continuation (all branches, through the folds, with Floquet
stability: thrustdyn.solvers.continuation.frequency_response). Each value's response is one
point of a resumable sweep (studies/sweep.py, on the point engine), so an interrupted map computes only the values
it lacks. The responses are then put on a common frequency grid (paper Figs. 13, 18, 20):

- the largest and the smallest stable amplitude at each frequency (equal where the response is
  unique, different inside a bi-stable interval: the high and the low stable solution),
- the unstable (middle) branch where it exists,
- the crest (peak frequency and amplitude), the folds, the bi-stable intervals and the
  linearised natural frequency of every value,
- optionally, every solution at one excitation frequency vs the parameter (paper Fig. 14).

This module is the driver (map_point, sensitivity_map); the result class and its assembly are
in studies/waterfall_results.py, the branch pieces (monotonic in frequency, of one
stability, interpolated inside their own span only) in solvers/branches.py.
"""

from __future__ import annotations

import dataclasses
import functools
import tempfile
import types
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from thrustdyn.errors import InputError, ThrustdynError
from thrustdyn.limits import FREQUENCIES
from thrustdyn.solvers.branches import (  # noqa: F401  (re-exported)
    BranchPiece, branch_pieces, pieces_on_grid, solutions_at,
)
from thrustdyn.solvers.system import MechanicalSystem
from thrustdyn.studies.sweep import point_key, run_sweep
from thrustdyn.units import hz_to_rad_s, rad_s_to_hz
from thrustdyn.studies.waterfall_results import NAN_NOTE, SensitivityMap, assemble_map  # noqa: F401

DEFAULT_N_FREQUENCIES = 201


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
        √eig(K_s, M)/(2π) [Hz], sorted (solvers.linear.linear_modes_at); 0 for a one-mass
        model floating at zero load in its dead bands (no film stiffness: a free mass).

    Raises
    ------
    InputError
        If the linearised stiffness is not positive definite (a floating model aside).
    """
    from thrustdyn.solvers.linear import linear_modes_at

    frequencies = linear_modes_at(system).undamped_frequency_Hz
    if not frequencies[0] > 0 and not getattr(system, "floats", False):
        raise InputError("make_system(value)", float(frequencies[0]),
                         "the linearised stiffness is not positive definite at the equilibrium "
                         "(a zero undamped natural frequency)")
    return frequencies


def map_point(value: float, *, make_system: Callable[[float], MechanicalSystem],
              parameter_name: str, omega_range: tuple[float, float], harmonics: int,
              response_dof: int, continuation: dict[str, Any]) -> xr.Dataset:
    """The frequency response of make_system(value) as a Dataset (one point of the sweep):
    FrequencyResponse.to_dataset() plus the natural frequencies ('natural_frequency', Hz).

    Parameters
    ----------
    value : float
        The parameter's value (in its unit).
    make_system : callable
        value -> MechanicalSystem.
    parameter_name : str
        Name of the parameter (attributes and error notes).
    omega_range : tuple of float
        Continuation range (ω_min, ω_max) [rad/s].
    harmonics : int
        Harmonic order H.
    response_dof : int
        DOF of the response amplitude.
    continuation : dict
        Extra keywords of ``frequency_response``.

    Returns
    -------
    xarray.Dataset
        With attributes parameter, parameter_value, response_dof; a ThrustdynError gets a
        note naming the value.
    """
    from thrustdyn.models.axial.floating import axial_frequency_response

    try:
        system = make_system(value)
        fn = natural_frequencies_Hz(system)
        # a one-mass model floating in its dead bands at zero load: the exact free-mass orbit
        response = axial_frequency_response(system, omega_range, harmonics,
                                            response_dof=response_dof, **continuation)
    except ThrustdynError as error:
        error.add_note(f"in the sensitivity map at {parameter_name} = {value!r}")
        raise
    ds = response.to_dataset()
    ds["natural_frequency"] = ("mode", fn, {"units": "Hz",
                                            "long_name": "undamped linearised natural frequency"})
    ds = _with_period2_branches(ds, system, response, int(response_dof))
    return ds.assign_attrs(parameter=parameter_name, parameter_value=float(value),
                           response_dof=int(response_dof))


def _with_period2_branches(ds: xr.Dataset, system, response, response_dof: int) -> xr.Dataset:
    """Add the period-2 branches born at the response's period doublings (located by
    solvers.bifurcations.response_bifurcations, followed with their stability by
    period_doubled_branches) to a map point's Dataset: on the dimension ``period2_point``,
    ``period2_branch`` (index into the attribute ``period2_labels``), ``period2_frequency``
    (excitation [Hz]), ``period2_amplitude`` (0-pk at ``response_dof`` [m]) and
    ``period2_stable``; ``period2_notes`` says why a branch was not followed. Nothing is
    added where the stored multipliers bracket no period doubling."""
    import json

    from thrustdyn.solvers.bifurcations import (
        bracketed_crossings, period_doubled_branches, response_bifurcations,
    )

    mult = np.asarray(response.multipliers)
    if mult.size == 0 or np.all(np.isnan(mult)) or not any(
            kind == "period-doubling" for _, kind in bracketed_crossings(mult)):
        return ds
    try:
        bifs = response_bifurcations(system, response)
        branches, notes = period_doubled_branches(system, response, bifs, response_dof)
    except ThrustdynError as error:
        branches, notes = [], [str(error).splitlines()[0]]
    index = np.concatenate([np.full(len(b.stable), i, int) for i, (_, b) in enumerate(branches)]
                           or [np.zeros(0, int)])
    cat = (lambda get: np.concatenate([get(b) for _, b in branches])) if branches else (
        lambda get: np.zeros(0))
    dim = "period2_point"
    return ds.assign({
        "period2_branch": (dim, index),
        "period2_frequency": (dim, rad_s_to_hz(cat(lambda b: b.excitation_frequency_rad_s)),
                              {"units": "Hz", "long_name": "excitation frequency"}),
        "period2_amplitude": (dim, cat(lambda b: b.amplitude_m[:, response_dof]),
                              {"units": "m", "long_name": "0-pk amplitude of the period-2 orbit"}),
        "period2_stable": (dim, cat(lambda b: np.asarray(b.stable, float)).astype(np.int8)),
    }).assign_attrs(period2_labels=json.dumps([label for label, _ in branches]),
                    period2_notes=json.dumps(notes))


def describe_inputs(obj: Any) -> Any:
    """A deterministic, JSON-able image of make_system and what it closes over (store key).

    Module-level functions by their qualified name; functools.partial by its function and
    arguments, described exactly (pydantic models, dataclasses, arrays by hash).

    Parameters
    ----------
    obj : Any
        make_system, or one of its arguments.

    Returns
    -------
    Any
        A JSON-able description (:func:`thrustdyn.bearing.cache.canonical` for values).

    Raises
    ------
    InputError
        (field ``key_inputs``) for an object that cannot be described.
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
    pool=None,
    progress: bool = False,
    log: Callable[[str], None] | None = None,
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

    Parameters
    ----------
    make_system : callable
        value -> MechanicalSystem.
    parameter_name : str
        Name of the parameter (non-empty).
    values : sequence of float
        The parameter values, in parameter_units.
    parameter_units : str
        Unit of the values.
    omega_range : tuple of float
        Continuation range (ω_min, ω_max) [rad/s].
    harmonics : int, optional
        Harmonic order H (>= 1).
    store : str or Path, optional
        Folder of the per-value results.
    workers : int or None, optional
        Processes (1: serial).
    frequency_grid_Hz : sequence of float, optional
        The map's grid [Hz], strictly increasing.
    at_frequency_Hz : float, optional
        Extraction frequency [Hz], inside omega_range.
    response_dof : int, optional
        DOF of the amplitudes.
    n_frequencies : int, optional
        Points of the default grid (>= 2).
    continuation : dict, optional
        Extra keywords of ``frequency_response``.
    key_inputs : Any, optional
        Identifies make_system in the store key.
    before_compute : callable, optional
        Called with the missing values [parameter_units].
    executor : concurrent.futures.Executor, optional
        Used instead of local processes.
    pool : thrustdyn.processes.WorkerPool, optional
        An open pool (local processes or a Dask cluster, :func:`thrustdyn.processes.open_pool`)
        used instead of workers (not closed).
    progress : bool, optional
        Progress bar on stderr.
    log : callable, optional
        Receives the line saying how many stored values were reused (run_sweep's ``log``).

    Returns
    -------
    SensitivityMap
        Amplitudes zero-to-peak [m], frequencies [Hz].

    Raises
    ------
    InputError
        For a bad parameter name, values, harmonics, grid or extraction frequency.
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
        FREQUENCIES.check("n_frequencies", n_frequencies)
        grid = rad_s_to_hz(np.linspace(lo, hi, int(n_frequencies)))
    else:
        grid = np.asarray(frequency_grid_Hz, dtype=float).ravel()
        if grid.size < 1 or not np.all(np.isfinite(grid)) or np.any(np.diff(grid) <= 0):
            raise InputError("frequency_grid_Hz", grid.tolist(),
                             "must be finite and strictly increasing")
    if at_frequency_Hz is not None:
        at_frequency_Hz = float(at_frequency_Hz)
        if not lo <= hz_to_rad_s(at_frequency_Hz) <= hi:
            raise InputError("at_frequency_Hz", at_frequency_Hz,
                             f"outside the swept range [{rad_s_to_hz(lo):g}, "
                             f"{rad_s_to_hz(hi):g}] Hz")
    continuation = dict(continuation or {})
    fn = functools.partial(map_point, make_system=make_system, parameter_name=parameter_name,
                           omega_range=(lo, hi), harmonics=int(harmonics),
                           response_dof=int(response_dof), continuation=continuation)
    fixed = {"study": "sensitivity_map", "parameter": parameter_name,
             "omega_range": [repr(lo), repr(hi)], "harmonics": int(harmonics),
             "response_dof": int(response_dof), "continuation": continuation,
             "period2_branches": 1,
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
                              pool=pool, progress=progress,
                              description=f"map over {parameter_name}", log=log)
        store_path = None
    else:
        sweep = run_sweep(fn, points, store, fixed=fixed, workers=workers, executor=executor,
                          pool=pool, progress=progress, description=f"map over {parameter_name}",
                          log=log)
        store_path = sweep.store
    smap = assemble_map(sweep.datasets, parameter_name, vals, parameter_units, grid,
                        at_frequency_Hz, response_dof, int(harmonics), sweep.computed,
                        sweep.reused, store_path)
    return dataclasses.replace(smap, runner=sweep.runner)


def stored_point_path(store, value, fixed) -> Path:
    """Where run_sweep (the point engine's NETCDF_RECORDS) keeps the point of one value (to tell what a resume will reuse).

    Parameters
    ----------
    store : str or Path
        The store folder.
    value : float
        The parameter value (in its unit).
    fixed : dict
        The map's fixed inputs (as in :func:`sensitivity_map`).

    Returns
    -------
    Path
        ``store / f"{point_key({'value': value}, fixed)}.nc"``.
    """
    return Path(store) / f"{point_key({'value': float(value)}, fixed)}.nc"
