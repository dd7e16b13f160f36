"""Sensitivity maps of a case: one operating parameter swept; each value's system built by
thrustdyn.case.case_axial_system (bearing curves from the bearing layer, cached on disk; the paper's
one-mass axial model, or the axial chain when the case has one).

The paper's four studies (reference paper, section 5 and Table 4, "Operating conditions for
the considered case studies from [6]", DeCamillo's test rig) are the presets of WATERFALL_SWEEPS:

=========== ======= ====================== ================ ============ ========================
study       section installed bearings     clearance        swept        nominal point
=========== ======= ====================== ================ ============ ========================
load        5.1     #1 + #2 (loader on #1) 260 µm           0-10 kN      14000 rpm, 55 °C
clearance   5.2     #2                     600 µm (nominal) 260-600 µm   14000 rpm, 55 °C, 0 kN
temperature 5.3     #2                     600 µm           40-75 °C     14000 rpm, 0 kN
speed       5.4     #1                     600 µm           6000-15000   55 °C, 0 kN
=========== ======= ====================== ================ ============ ========================

Bearings #1 and #2 are the first and the second bearing of the case, in file order (in the
built-in ``decamillo-rig`` case: 6-pad ``decamillo-1`` and 8-pad ``decamillo-2``). Table 4 gives
40-75 °C for the temperature study, its section 5.3 45-75 °C: the preset takes Table 4's range.
Table 4 lists 9000 rpm as the nominal speed of the speed study; it is the swept parameter there,
so the nominal value does not enter the map.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from thrustdyn.case import Case
from thrustdyn.errors import InputError
from thrustdyn.parameter_sets.table4 import FLOW_SWEEP, TABLE4, Table4Study
from thrustdyn.studies.waterfall import SensitivityMap, sensitivity_map
from thrustdyn.units import hz_to_rad_s

CASE_PARAMETERS = {
    "static_load_kN": "kN",
    "clearance_um": "µm",
    "inlet_temperature_C": "°C",
    "speed_rpm": "rpm",
    "flow_l_min": "l/min",
}


WATERFALL_SWEEPS: dict[str, Table4Study] = {**TABLE4, "flow": FLOW_SWEEP}
"""The preset sweeps of a case map (the waterfall's ``--study``): the four Table 4 studies
(thrustdyn.parameter_sets.table4) and the oil flow rate sweep at the nominal point of the
first (``FLOW_SWEEP``)."""


def get_sweep(name: str) -> Table4Study:
    """A preset sweep of WATERFALL_SWEEPS by name (a Table 4 study or ``"flow"``).

    Parameters
    ----------
    name : str
        A key of WATERFALL_SWEEPS.

    Returns
    -------
    Table4Study

    Raises
    ------
    InputError
        For an unknown name.
    """
    try:
        return WATERFALL_SWEEPS[name]
    except KeyError:
        raise InputError("study", name, f"must be one of {sorted(WATERFALL_SWEEPS)}") from None


def sweep_case(case: Case, study: Table4Study | str) -> Case:
    """The case at a sweep's nominal point: its bearings installed, its nominal clearance,
    speed, inlet temperature and static load (a Table 4 study's, or the flow sweep's).

    Parameters
    ----------
    case : Case
        The case.
    study : Table4Study or str
        The study (or its name).

    Returns
    -------
    Case
        Only the study's bearings (numbers 1-based into case.bearings), at the study's
        clearance [µm], speed [rpm], inlet temperature [°C] and static load [kN].

    Raises
    ------
    InputError
        If the study names a bearing the case does not have.
    """
    study = get_sweep(study) if isinstance(study, str) else study
    n = len(case.bearings)
    for number in study.bearings:
        if not 1 <= number <= n:
            raise InputError("study.bearings", list(study.bearings),
                             f"the case '{case.name}' has {n} bearing(s)")
    return case.with_fields({
        "bearings": [case.bearings[k - 1] for k in study.bearings],
        "bearings.clearance_um": study.clearance_um,
        "operating.speed_rpm": study.speed_rpm,
        "operating.inlet_temperature_C": study.inlet_temperature_C,
        "operating.static_load_kN": study.static_load_kN,
    }, f"{case.name} ({study.name} study)")


def case_at(case: Case, parameter: str, value: float) -> Case:
    """The case with one operating parameter replaced (clearance, flow: of every bearing).

    Parameters
    ----------
    case : Case
        The case.
    parameter : str
        One of CASE_PARAMETERS.
    value : float
        The new value, in the parameter's unit (kN, µm, °C, rpm, l/min).

    Returns
    -------
    Case
    """
    check_parameter(parameter)
    table = "bearings" if parameter in ("clearance_um", "flow_l_min") else "operating"
    return case.with_fields({f"{table}.{parameter}": float(value)},
                            f"{case.name} at {parameter} = {value:g}")


def check_parameter(parameter: str) -> str:
    """The parameter name, checked against CASE_PARAMETERS.

    Parameters
    ----------
    parameter : str
        'static_load_kN', 'clearance_um', 'inlet_temperature_C' or 'speed_rpm'.

    Returns
    -------
    str
        parameter.

    Raises
    ------
    InputError
        For another name.
    """
    if parameter not in CASE_PARAMETERS:
        raise InputError("parameter", parameter, f"must be one of {list(CASE_PARAMETERS)}")
    return parameter


FLOATING_NOTE = (
    "at zero load the collar floats in the dead bands (no film on either face): the response is "
    "the free-mass orbit A0/(m·ω²) about the stated mean (each collar at its band's centre), "
    "neutrally stable (Floquet multipliers 1, 1: drawn as not stable, blank in the map of "
    "stable amplitudes); a drift carries it to a face (`thrustdyn transient` integrates that), "
    "and `thrustdyn modes` gives the modes with the collar on each face")
"""The warning of a value whose one-mass model floats in its dead bands."""


def case_value_system(value: float, *, case: Case, parameter: str, n_positions: int,
                      cache_dir: str | None):
    """make_system of a case map (module level, so it pickles into worker processes): the
    case's axial system (thrustdyn.case.case_axial_system) with the parameter set to value.

    Parameters
    ----------
    value : float
        The parameter's value, in its unit.
    case : Case
        The case.
    parameter : str
        One of CASE_PARAMETERS.
    n_positions : int
        Collar positions of the bearing curves.
    cache_dir : str or None
        Bearing cache folder (None: the default).

    Returns
    -------
    MechanicalSystem
    """
    from thrustdyn.case import case_axial_system

    return case_axial_system(case_at(case, parameter, value), n_positions=n_positions,
                             cache_dir=cache_dir, workers=1, floating=True).system


def _warm_curves(values, *, case, parameter, n_positions, cache_dir, workers, progress=False):
    """Compute (and cache on disk) the bearing curves of the values about to be computed, with
    the pad solutions in parallel; curves shared by several values are read back."""
    from thrustdyn.case import cases_bearing_laws, film_pivots, parse_chain_spec

    cases = [case_at(case, parameter, value) for value in values]
    # the pivots case_axial_system gives the curves (those of a [chain] table)
    pivots = [None if c.chain is None else
              film_pivots(parse_chain_spec(c.chain), [b.name for b in c.bearings])
              for c in cases]
    # every value's curves in one worker pool: the workers stay busy across the curves
    cases_bearing_laws(cases, n_positions=n_positions, cache_dir=cache_dir, workers=workers,
                       progress=progress, pivots=pivots)


def case_sensitivity_map(
    case: Case,
    parameter: str,
    values: Sequence[float],
    *,
    frequency_range_Hz: tuple[float, float] | None = None,
    harmonics: int | None = None,
    at_frequency_Hz: float | None = None,
    frequency_grid_Hz: Sequence[float] | None = None,
    store: str | Path | None = None,
    workers: int | None = 1,
    n_positions: int = 41,
    cache_dir: str | Path | None = None,
    continuation: dict[str, Any] | None = None,
    executor=None,
    dask: str | None = None,
    progress: bool = False,
    log=None,
) -> SensitivityMap:
    """Sensitivity map of a case over one of CASE_PARAMETERS (values in its unit).

    frequency_range_Hz and harmonics default to the case's excitation section. The system of
    each value is thrustdyn.case.case_axial_system (one-mass model, or the chain when the
    case has one); its bearing curves (n_positions) come from bearing.compute_curves, cached
    under cache_dir (None: the default cache), so a repeated study pays only file reads; the
    per-value responses are kept in store. executor: e.g. a Dask client's executor, in place of
    local worker processes (studies/sweep.run_sweep); dask: a cluster opened for the map
    ('local:N' or a scheduler address, :func:`thrustdyn.processes.open_pool`), which computes
    both the bearing curves and the values (one pool).

    Parameters
    ----------
    case : Case
        The case.
    parameter : str
        One of CASE_PARAMETERS.
    values : sequence of float
        The values, in the parameter's unit (kN, µm, °C, rpm, l/min).
    frequency_range_Hz : tuple of float, optional
        Excitation frequency range [Hz].
    harmonics : int, optional
        Harmonic order H.
    at_frequency_Hz : float, optional
        Extraction frequency [Hz].
    frequency_grid_Hz : sequence of float, optional
        The map's grid [Hz].
    store : str or Path, optional
        Folder of the per-value results.
    workers : int or None, optional
        Processes (1: serial).
    n_positions : int, optional
        Collar positions of the bearing curves.
    cache_dir : str or Path, optional
        Bearing cache folder.
    continuation : dict, optional
        Extra keywords of ``frequency_response``.
    executor : concurrent.futures.Executor, optional
        Used instead of local processes.
    dask : str, optional
        'local:N' or a scheduler address: the pool of the curves and the values (workers
        ignored).
    progress : bool, optional
        Progress bars on stderr.
    log : callable, optional
        Receives the line saying how many stored values were reused.

    Returns
    -------
    SensitivityMap

    Raises
    ------
    InputError
        For an unknown parameter or a case that is not a Case, or a bad ``dask``.
    """
    from thrustdyn.bearing.cache import bearing_code_fingerprint, canonical

    check_parameter(parameter)
    if not isinstance(case, Case):
        raise InputError("case", type(case).__name__, "must be a thrustdyn.case.Case")
    exc = case.excitation
    f_lo, f_hi = frequency_range_Hz or (exc.frequency_min_Hz, exc.frequency_max_Hz)
    harmonics = exc.harmonics if harmonics is None else harmonics
    cache = None if cache_dir is None else str(cache_dir)
    common = dict(case=case, parameter=parameter, n_positions=int(n_positions), cache_dir=cache)
    make_system = functools.partial(case_value_system, **common)
    key_inputs = {"case": canonical(case), "parameter": parameter,
                  "n_positions": int(n_positions), "bearing_code": bearing_code_fingerprint()}
    if dask is not None:  # one cluster for the curves (parallel_map) and the values
        from thrustdyn.bearing.parallel import parallel_scope
        from thrustdyn.processes import open_pool
        from thrustdyn.studies.execution import warm_imports

        with open_pool(dask=dask, warm=warm_imports) as pool, parallel_scope(pool):
            warm = functools.partial(_warm_curves, workers=max(2, pool.n_workers),
                                     progress=progress, **common)
            return sensitivity_map(
                make_system, parameter, values, CASE_PARAMETERS[parameter],
                (hz_to_rad_s(float(f_lo)), hz_to_rad_s(float(f_hi))), harmonics=harmonics,
                store=store, frequency_grid_Hz=frequency_grid_Hz,
                at_frequency_Hz=at_frequency_Hz, continuation=continuation,
                key_inputs=key_inputs, before_compute=warm, pool=pool, progress=progress,
                log=log)
    warm = functools.partial(_warm_curves, workers=workers, progress=progress, **common)
    return sensitivity_map(
        make_system, parameter, values, CASE_PARAMETERS[parameter],
        (hz_to_rad_s(float(f_lo)), hz_to_rad_s(float(f_hi))), harmonics=harmonics, store=store,
        workers=workers, frequency_grid_Hz=frequency_grid_Hz, at_frequency_Hz=at_frequency_Hz,
        continuation=continuation, key_inputs=key_inputs, before_compute=warm,
        executor=executor, progress=progress, log=log)


def sweep_sensitivity_map(case: Case, study: Table4Study | str,
                          values: Sequence[float] | None = None, **kwargs) -> SensitivityMap:
    """A preset sweep (WATERFALL_SWEEPS) on a case; values default to its range.

    Parameters
    ----------
    case : Case
        The case (:func:`sweep_case` installs the study's bearings and nominal point).
    study : Table4Study or str
        The study (or its name).
    values : sequence of float, optional
        The values, in the study parameter's unit (None: the study's).
    **kwargs
        Passed to :func:`case_sensitivity_map`.

    Returns
    -------
    SensitivityMap
    """
    study = get_sweep(study) if isinstance(study, str) else study
    return case_sensitivity_map(sweep_case(case, study), study.parameter,
                                study.values if values is None else values, **kwargs)


def map_design_checks(case: Case, smap: SensitivityMap, n_positions: int = 41,
                      cache_dir: str | Path | None = None) -> list[str]:
    """Design checks of the solutions behind a case map: at every value, the case's bearings
    at the static equilibrium (thrustdyn.case.system_design_checks) and the smallest film of
    the value's frequency response against the minimum film.

    Parameters
    ----------
    case : Case
        The case the map was swept on (:func:`sweep_case` of a study).
    smap : SensitivityMap
        The map (its parameter, values and per-value responses).
    n_positions : int
        Collar positions of the bearing curves (as the map's; read from the disk cache).
    cache_dir : str or Path, optional
        Bearing cache folder.

    Returns
    -------
    list of str
        One sentence per finding, naming the value; empty when none.
    """
    from thrustdyn.case import case_axial_system, system_design_checks
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.pad import DesignLimits
    from thrustdyn.solvers.static import static_equilibrium
    from thrustdyn.units import m_to_um

    limit_um = DesignLimits().min_film_um
    found: list[str] = []
    for i, value in enumerate(smap.values):
        where = f"{smap.parameter} = {float(value):g} {smap.parameter_units}"
        try:
            cs = case_axial_system(case_at(case, smap.parameter, float(value)),
                                   n_positions=n_positions, workers=1, floating=True,
                                   cache_dir=None if cache_dir is None else str(cache_dir))
            x_eq = static_equilibrium(cs.system)
        except ThrustdynError:  # the map's own solve of this value reported it
            continue
        found += [f"{where}: {line}" for line in system_design_checks(cs.system, cs.laws, x_eq)]
        if getattr(cs.system, "floats", False):
            found.append(f"{where}: {FLOATING_NOTE}")
        if i < len(smap.responses) and "min_film" in smap.responses[i]:
            film = np.asarray(smap.responses[i]["min_film"].values, dtype=float)
            film = film[np.isfinite(film)]
            if film.size and m_to_um(float(film.min())) < limit_um:
                found.append(f"{where}: frequency response: smallest film h = "
                             f"{m_to_um(float(film.min())):.2f} µm is below the minimum film "
                             f"{limit_um:g} µm")
    return found
