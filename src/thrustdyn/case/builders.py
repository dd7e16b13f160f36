"""Objects of the physics layers from names and case files: lubricant, pad geometry, pad solver
options, double-sided bearings and their force laws (BearingCurves).

Named lubricants and bearing sides are parameter sets (``thrustdyn.parameter_sets``); this
module is the one place that turns them into ``Lubricant`` and ``PadGeometry`` objects, so the
bearing layer's cache keys are the same whoever builds a bearing.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

from thrustdyn.bearing import DoubleSidedBearing, compute_curves_many
from thrustdyn.case.bearing_kinds import (
    TILTING_PAD, BearingLawRequest, LawOptions, bearing_kind,
)
from thrustdyn.errors import InputError
from thrustdyn.lubricant import Lubricant
from thrustdyn.pad import DEFAULT_INLET_LAYER, INLET_LAYERS, LUBRICATIONS, OilSupply, PadGeometry, PadSolverOptions
from thrustdyn.parameter_sets import bearing_parameters, lubricant_parameters
from thrustdyn.units import celsius_to_kelvin, l_min_to_m3_s, rpm_to_rad_s, um_to_m


def build_lubricant(name: str) -> Lubricant:
    """A named lubricant of ``thrustdyn.parameter_sets.lubricants``.

    Parameters
    ----------
    name : str
        'ISO VG32', 'VG32', 'iso vg 46' ... (ISO VG32, VG46, VG68).

    Returns
    -------
    Lubricant

    Raises
    ------
    InputError
        If the name is unknown (field ``lubricant``).

    >>> oil = build_lubricant("ISO VG32")
    >>> round(float(oil.kinematic_viscosity_m2_s(328.15)) * 1e6, 1)
    18.0
    """
    return Lubricant(**lubricant_parameters(name))


def build_pad_geometry(name: str) -> PadGeometry:
    """The pads of a named bearing side of ``thrustdyn.parameter_sets.bearings``.

    Parameters
    ----------
    name : str
        'decamillo-1' (6 pads) or 'decamillo-2' (8 pads).

    Returns
    -------
    PadGeometry
        Named after the parameter set, with its source.

    Raises
    ------
    InputError
        If the name is unknown (field ``bearing``).
    """
    key = str(name).strip().lower()
    return PadGeometry.from_diameters_mm(name=key, **bearing_parameters(key))


def build_bearing(
    bearing: str,
    *,
    clearance_um: float,
    speed_rpm: float,
    inlet_temperature_C: float,
    lubricant: str | Lubricant = "ISO VG32",
    reverse: str | None = None,
    pad_options: PadSolverOptions | None = None,
    pivot: Any = None,
    flow_l_min: float | None = None,
    flow_split_direct: float = 0.5,
    lubrication: str = "directed",
    inlet_layer: str = DEFAULT_INLET_LAYER,
) -> DoubleSidedBearing:
    """A double-sided bearing from named parameter sets and user units.

    Parameters
    ----------
    bearing : str
        Pad set of the direct side (and of the reverse side unless ``reverse``).
    clearance_um : float
        Total axial float cl [µm], > 0.
    speed_rpm : float
        Shaft speed [rpm], > 0.
    inlet_temperature_C : float
        Oil inlet temperature [°C].
    lubricant : str or Lubricant
        A named lubricant or a Lubricant.
    reverse : str, optional
        Pad set of the reverse side if different.
    pad_options : PadSolverOptions, optional
        Pad solver options (default options if None).
    pivot : optional
        Per-pad pivot compliance (``thrustdyn.bearing.pivot``); None: rigid pivots.
    flow_l_min : float, optional
        Oil supply of the whole bearing [l/min], >= 0 and finite, split between the two sides
        by ``flow_split_direct`` (each side's flow shared equally over its pads,
        :class:`thrustdyn.pad.OilSupply` per side), at the inlet temperature; None: flooded
        pads.
    flow_split_direct : float
        Share of ``flow_l_min`` fed to the direct side, in (0, 1) (the reverse side gets
        the rest); 0.5: the equal split.
    lubrication : {"directed", "flooded-housing"}
        How the supply reaches the pads (:class:`thrustdyn.pad.OilSupply`); used only with
        ``flow_l_min``.
    inlet_layer : {"film-fraction", "uniform-thickness"}
        Radial distribution of a directed supply's oil at a starved leading edge
        (:class:`thrustdyn.pad.OilSupply`; default ``thrustdyn.pad.DEFAULT_INLET_LAYER``,
        "uniform-thickness"); used only with ``flow_l_min``.

    Returns
    -------
    DoubleSidedBearing
        In SI: clearance_m = clearance_um·1e-6, speed_rad_s = 2π·n/60,
        inlet_temperature_K = inlet_temperature_C + 273.15.

    Raises
    ------
    InputError
        Unknown names, or a clearance or speed that is not finite and > 0.
    """
    for name, value in (("clearance_um", clearance_um), ("speed_rpm", speed_rpm)):
        if not math.isfinite(value) or value <= 0:
            raise InputError(name, value, "must be > 0")
    oil = lubricant if isinstance(lubricant, Lubricant) else build_lubricant(lubricant)
    supply = reverse_supply = None
    if lubrication not in LUBRICATIONS:
        raise InputError("lubrication", lubrication, f"unknown arrangement; one of {LUBRICATIONS}")
    if inlet_layer not in INLET_LAYERS:
        raise InputError("inlet_layer", inlet_layer, f"unknown inlet layer; one of {INLET_LAYERS}")
    if not (isinstance(flow_split_direct, (int, float)) and 0.0 < flow_split_direct < 1.0):
        raise InputError("flow_split_direct", flow_split_direct,
                         "the share of the flow fed to the direct side must lie in (0, 1)")
    if flow_l_min is not None:
        if not (isinstance(flow_l_min, (int, float)) and math.isfinite(flow_l_min) and flow_l_min >= 0):
            raise InputError("flow_l_min", flow_l_min, "the oil supply must be finite and >= 0 l/min")
        split = float(flow_split_direct)
        supply = OilSupply(flow_m3_s=l_min_to_m3_s(split * float(flow_l_min)), per="side",
                           lubrication=lubrication, inlet_layer=inlet_layer)
        if split != 0.5:  # a stated split: the reverse side's own supply
            reverse_supply = OilSupply(flow_m3_s=l_min_to_m3_s((1.0 - split) * float(flow_l_min)),
                                       per="side", lubrication=lubrication,
                                       inlet_layer=inlet_layer)
    return DoubleSidedBearing(
        direct=build_pad_geometry(bearing),
        reverse=None if reverse is None else build_pad_geometry(reverse),
        clearance_m=um_to_m(clearance_um),
        lubricant=oil,
        speed_rad_s=rpm_to_rad_s(speed_rpm),
        inlet_temperature_K=celsius_to_kelvin(inlet_temperature_C),
        pad_options=pad_options,
        pivot=pivot,
        oil_supply=supply,
        reverse_oil_supply=reverse_supply,
    )


def pad_solver_options(case, isothermal: bool | None = None) -> PadSolverOptions:
    """The pad solver options of a case's [pad_solver] table.

    Parameters
    ----------
    case : Case
        A case (``thrustdyn.case.Case``).
    isothermal : bool, optional
        Overrides the table's ``thermal`` switch (True: ``thermal = false``).

    Returns
    -------
    PadSolverOptions

    Raises
    ------
    InputError
        Naming ``pad_solver.<field>`` and the value.
    """
    from thrustdyn.case.fields import _same_kind

    table = dict(case.pad_solver)
    if isothermal is not None:
        table["thermal"] = not isothermal
    for key, value in table.items():  # strict as the case tables: true is no number, 1 no switch
        field = PadSolverOptions.model_fields.get(key)
        if field is not None and not _same_kind(field.default, value):
            raise InputError(f"pad_solver.{key}", value, "wrong type: the option holds "
                             f"{type(field.default).__name__} values ({field.default!r})")
    try:
        return PadSolverOptions(**table)
    except InputError as error:  # field 'PadSolverOptions.n_r' -> 'pad_solver.n_r'
        field = error.field.replace("PadSolverOptions.", "pad_solver.", 1)
        raise InputError(field, error.value, error.reason) from None
    except TypeError as error:
        raise InputError("pad_solver", table, str(error)) from None


def tilting_pad_bearing(case, entry, options: PadSolverOptions,
                        pivot: dict | None = None) -> DoubleSidedBearing:
    """The DoubleSidedBearing of a tilting-pad [[bearings]] entry at the case's operating point.

    Parameters
    ----------
    case : Case
        The case (operating point, lubricant).
    entry : BearingSpec
        The entry (kind ``"tilting-pad"``).
    options : PadSolverOptions
        The pad solver options (:func:`pad_solver_options`).
    pivot : dict, optional
        Pad pivot table (``bearing.pivot.make_pivot``; None or rigid: rigid pivots).

    Returns
    -------
    DoubleSidedBearing
    """
    from thrustdyn.bearing.pivot import RigidPivot, make_pivot

    model = make_pivot(pivot)
    op = case.operating
    return build_bearing(
        entry.parameter_set, clearance_um=entry.clearance_um, speed_rpm=op.speed_rpm,
        inlet_temperature_C=op.inlet_temperature_C, lubricant=case.lubricant,
        reverse=entry.reverse_parameter_set, pad_options=options,
        pivot=None if isinstance(model, RigidPivot) else model, flow_l_min=entry.flow_l_min,
        flow_split_direct=entry.flow_split_direct, lubrication=entry.lubrication,
        inlet_layer=entry.inlet_layer)


def case_bearings(case, *, isothermal: bool | None = None,
                  pivots: Mapping[str, dict | None] | None = None) -> dict[str, DoubleSidedBearing]:
    """The DoubleSidedBearing of each [[bearings]] entry at the case's operating point.

    Parameters
    ----------
    case : Case
        The case (tilting-pad bearings only).
    isothermal : bool, optional
        Overrides [pad_solver] thermal (see :func:`pad_solver_options`).
    pivots : Mapping[str, dict or None], optional
        Bearing name -> pad pivot table (``bearing.pivot.make_pivot``; None or rigid: rigid
        pivots), e.g. from the case's [chain] table (:func:`thrustdyn.case.film_pivots`).

    Returns
    -------
    dict[str, DoubleSidedBearing]
        By bearing name, in the case's order.

    Raises
    ------
    InputError
        A bearing of another kind (field ``bearings.<i>.kind``): it has no pads.
    """
    options = pad_solver_options(case, isothermal)
    bearings = {}
    for i, b in enumerate(case.bearings):
        if b.kind != TILTING_PAD:
            raise InputError(f"bearings.{i}.kind", b.kind,
                             f"bearing {b.name!r} has no tilting pads (not a {TILTING_PAD} "
                             "bearing)")
        bearings[b.name] = tilting_pad_bearing(case, b, options, (pivots or {}).get(b.name))
    return bearings


def tilting_pad_laws(requests, options) -> list:
    """The force-law builder of the tilting-pad bearing kind: the BearingCurves of each
    request, every pad solution in one worker pool (``bearing.compute_curves_many``).

    Parameters
    ----------
    requests : sequence of BearingLawRequest
        Tilting-pad entries of cases (``thrustdyn.case.bearing_kinds``).
    options : LawOptions
        Curve options (n_positions, isothermal, workers, cache_dir, progress).

    Returns
    -------
    list of BearingCurves
        One per request, in order.
    """
    bearings = [tilting_pad_bearing(r.case, r.entry, pad_solver_options(r.case, options.isothermal),
                                    r.pivot) for r in requests]
    curves = list(compute_curves_many(bearings, n_positions=options.n_positions,
                                      workers=options.workers, cache_dir=options.cache_dir,
                                      progress=options.progress))
    return curves


def case_bearing_laws(case, *, n_positions: int = 41, isothermal: bool | None = None,
                      workers: int | None = None, cache_dir=None, progress: bool = False,
                      pivots: Mapping[str, dict | None] | None = None) -> dict:
    """The force law of every [[bearings]] entry at the case's operating point, built by the
    builder of its kind (``thrustdyn.case.bearing_kinds.BEARING_KINDS``; BearingCurves for
    tilting pads).

    Parameters
    ----------
    case : Case
        The case.
    n_positions : int
        Collar positions per curve (``bearing.compute_curves``).
    isothermal : bool, optional
        Overrides [pad_solver] thermal.
    workers : int, optional
        Worker processes of compute_curves.
    cache_dir : str or Path, optional
        Cache folder of the bearing layer (None: the default one).
    progress : bool
        Show a progress bar.
    pivots : Mapping[str, dict or None], optional
        Bearing name -> pad pivot table (see :func:`case_bearings`).

    Returns
    -------
    dict[str, AxialForceLaw]
        Bearing name -> its force law, in the case's order.
    """
    return cases_bearing_laws([case], n_positions=n_positions, isothermal=isothermal,
                              workers=workers, cache_dir=cache_dir, progress=progress,
                              pivots=[pivots])[0]


def cases_bearing_laws(cases, *, n_positions: int = 41, isothermal: bool | None = None,
                       workers: int | None = None, cache_dir=None, progress: bool = False,
                       pivots=None) -> list[dict]:
    """:func:`case_bearing_laws` of several cases, each bearing kind's laws built in one call
    of its builder (for tilting pads, every pad solution in one worker pool:
    ``bearing.compute_curves_many`` keeps the workers busy across the curves).

    Parameters
    ----------
    cases : sequence of Case
        The cases.
    n_positions, isothermal, workers, cache_dir, progress
        As :func:`case_bearing_laws`.
    pivots : sequence of (Mapping[str, dict or None] or None), optional
        Per case, its pivot tables (see :func:`case_bearings`).

    Returns
    -------
    list of dict[str, AxialForceLaw]
        Per case, bearing name -> its force law, in the case's order.
    """
    cases = list(cases)
    pivots = [None] * len(cases) if pivots is None else list(pivots)
    options = LawOptions(n_positions=n_positions, isothermal=isothermal, workers=workers,
                         cache_dir=cache_dir, progress=progress)
    by_kind: dict[str, list[tuple[int, str, BearingLawRequest]]] = {}
    for k, (case, table) in enumerate(zip(cases, pivots)):
        for entry in case.bearings:
            request = BearingLawRequest(case, entry, (table or {}).get(entry.name))
            by_kind.setdefault(entry.kind, []).append((k, entry.name, request))
    laws: list[dict] = [{} for _ in cases]
    for kind, asked in by_kind.items():
        built = bearing_kind(kind).laws([request for _, _, request in asked], options)
        for (k, name, _), law in zip(asked, built, strict=True):
            laws[k][name] = law
    return [{b.name: laws[k][b.name] for b in case.bearings} for k, case in enumerate(cases)]
