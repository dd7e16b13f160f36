"""Case files and the objects built from them or from parameter sets.

- schema.py: the pydantic schema of a case file (incl. the [chain] table) and its loading
  (:func:`load_case`, :func:`parse_case`, built-in cases in ``builtin/``)
- fields.py: dotted case field names (``bearings.bearing-2.clearance_um``) and setting them,
  the one override of a case (:meth:`Case.with_fields`)
- bearing_kinds.py: the bearing kinds a case can install ([[bearings]] ``kind``): each an entry
  model and a force-law builder, in the registry :data:`BEARING_KINDS`
- builders.py: lubricant, pad geometry, pad solver options, double-sided bearings and their
  force laws from names / a case
- axial.py: the axial system of a case (one-mass model or chain) and the chain of a [chain]
  table
- rotor.py: the rig's lateral FE rotor from its parameter set

>>> from thrustdyn.case import build_bearing
>>> bearing = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
...                         inlet_temperature_C=55)
>>> round(bearing.inlet_temperature_K, 2), bearing.direct.n_pads
(328.15, 8)
"""

from thrustdyn.case.axial import (
    CaseSystem, build_chain, case_axial_system, collar_design_checks, expand_preset, film_pivots,
    one_mass_chain, system_design_checks,
)
from thrustdyn.case.bearing_kinds import (
    BEARING_KINDS, TILTING_PAD, BearingKind, BearingLawRequest, LawOptions, bearing_kind,
    register_bearing_kind,
)
from thrustdyn.case.builders import (
    build_bearing, build_lubricant, build_pad_geometry, case_bearing_laws, case_bearings,
    cases_bearing_laws, pad_solver_options, tilting_pad_bearing, tilting_pad_laws,
)
from thrustdyn.case.rotor import (
    RigNodes, build_rig_rotor, case_journal_stiffness_N_m, case_rig_rotor, collar_width_m,
    rig_nodes_for,
)
from thrustdyn.case.schema import (
    BUILTIN_CASES, SHAFT, BearingEntry, BearingSpec, Case, ChainLinkSpec,
    ChainMassSpec, ChainSpec, ExcitationSpec, FilmLinkSpec, LoaderLinkSpec, OperatingSpec,
    RigChainParameters, RotorSpec, SpringLinkSpec, case_with_flow, load_case, parse_case,
    parse_chain_spec, rig_chain_parameters,
)

__all__ = [
    "BEARING_KINDS", "BUILTIN_CASES", "BearingEntry", "BearingKind", "BearingLawRequest",
    "BearingSpec", "LawOptions", "TILTING_PAD", "bearing_kind", "register_bearing_kind",
    "tilting_pad_bearing", "tilting_pad_laws", "Case", "CaseSystem", "ChainLinkSpec",
    "ChainMassSpec", "ChainSpec", "ExcitationSpec", "FilmLinkSpec", "LoaderLinkSpec",
    "OperatingSpec", "RigChainParameters", "RigNodes", "RotorSpec", "SHAFT", "SpringLinkSpec", "build_bearing",
    "build_chain", "build_lubricant", "build_pad_geometry", "build_rig_rotor",
    "case_axial_system", "case_bearing_laws", "case_bearings", "case_journal_stiffness_N_m",
    "case_rig_rotor", "case_with_flow", "cases_bearing_laws", "collar_design_checks",
    "collar_width_m",
    "expand_preset", "film_pivots", "load_case", "one_mass_chain", "pad_solver_options",
    "parse_case", "parse_chain_spec", "rig_chain_parameters", "rig_nodes_for", "system_design_checks",
]
