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

from thrustdyn.lazy import lazy_exports

# name -> submodule defining it, imported on first use (PEP 562): importing the package
# stays light, so the command line starts fast (tests/cli/test_startup.py).
_EXPORTS = {
    "CaseSystem": "axial",
    "build_chain": "axial",
    "case_axial_system": "axial",
    "collar_design_checks": "axial",
    "expand_preset": "axial",
    "film_pivots": "axial",
    "one_mass_chain": "axial",
    "system_design_checks": "axial",
    "BEARING_KINDS": "bearing_kinds",
    "TILTING_PAD": "bearing_kinds",
    "BearingKind": "bearing_kinds",
    "BearingLawRequest": "bearing_kinds",
    "LawOptions": "bearing_kinds",
    "bearing_kind": "bearing_kinds",
    "register_bearing_kind": "bearing_kinds",
    "build_bearing": "builders",
    "build_lubricant": "builders",
    "build_pad_geometry": "builders",
    "case_bearing_laws": "builders",
    "case_bearings": "builders",
    "cases_bearing_laws": "builders",
    "pad_solver_options": "builders",
    "tilting_pad_bearing": "builders",
    "tilting_pad_laws": "builders",
    "RigNodes": "rotor",
    "build_rig_rotor": "rotor",
    "case_journal_stiffness_N_m": "rotor",
    "case_rig_rotor": "rotor",
    "collar_width_m": "rotor",
    "rig_nodes_for": "rotor",
    "BUILTIN_CASES": "schema",
    "SHAFT": "schema",
    "BearingEntry": "schema",
    "BearingSpec": "schema",
    "Case": "schema",
    "ChainLinkSpec": "schema",
    "ChainMassSpec": "schema",
    "ChainSpec": "schema",
    "ExcitationSpec": "schema",
    "FilmLinkSpec": "schema",
    "LoaderLinkSpec": "schema",
    "OperatingSpec": "schema",
    "RigChainParameters": "schema",
    "RotorSpec": "schema",
    "SpringLinkSpec": "schema",
    "case_with_flow": "schema",
    "load_case": "schema",
    "parse_case": "schema",
    "parse_chain_spec": "schema",
    "rig_chain_parameters": "schema",
}


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())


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
