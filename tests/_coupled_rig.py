"""The one place the coupled-model tests build the rig's bearings and rotor.

Today through ``DoubleSidedBearing.from_names`` and ``parameter_sets.rig_rotor.rig_rotor``; when
the case package replaces them only this file changes.
"""

from __future__ import annotations

from thrustdyn.pad import PadSolverOptions

ISOTHERMAL = PadSolverOptions(thermal=False)


def rig_bearing(name: str = "decamillo-2", clearance_um: float = 260.0, speed_rpm: float = 14000.0,
                inlet_temperature_C: float = 55.0, pad_options=None, reverse=None, pivot=None):
    """A DeCamillo rig bearing (#1 'decamillo-1', #2 'decamillo-2') at an operating point."""
    from thrustdyn.bearing import DoubleSidedBearing

    return DoubleSidedBearing.from_names(name, clearance_um=clearance_um, speed_rpm=speed_rpm,
                                         inlet_temperature_C=inlet_temperature_C,
                                         pad_options=pad_options, reverse=reverse, pivot=pivot)


def rig_lateral_rotor(tilting_stiffness_Nm_rad=(0.0, 0.0), journal_damping_Ns_m: float = 0.0):
    """The rig's lateral FE rotor (journals calibrated on Table 6), with collar tilt springs."""
    from thrustdyn.parameter_sets.rig_rotor import rig_rotor

    return rig_rotor(None, tuple(tilting_stiffness_Nm_rad), journal_damping_Ns_m)


def rig_collar_nodes(rotor) -> tuple[int, int]:
    """Collar node indices (bearing #1, bearing #2) of a rotor from rig_lateral_rotor."""
    from thrustdyn.parameter_sets.rig_rotor import rig_nodes_for

    return rig_nodes_for(rotor.node_positions_m).collars
