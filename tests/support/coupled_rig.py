"""The one place the coupled-model tests build the rig's bearings and rotor.

Through the case package's builders (``thrustdyn.case.build_bearing``, ``build_rig_rotor``).
"""

from __future__ import annotations

from thrustdyn.pad import PadSolverOptions

ISOTHERMAL = PadSolverOptions(thermal=False)


def rig_bearing(name: str = "decamillo-2", clearance_um: float = 260.0, speed_rpm: float = 14000.0,
                inlet_temperature_C: float = 55.0, pad_options=None, reverse=None, pivot=None):
    """A DeCamillo rig bearing (#1 'decamillo-1', #2 'decamillo-2') at an operating point."""
    from thrustdyn.case import build_bearing

    return build_bearing(name, clearance_um=clearance_um, speed_rpm=speed_rpm,
                         inlet_temperature_C=inlet_temperature_C,
                         pad_options=pad_options, reverse=reverse, pivot=pivot)


def rig_lateral_rotor(tilting_stiffness_Nm_rad=(0.0, 0.0), journal_damping_Ns_m: float = 0.0):
    """The rig's lateral FE rotor (journals calibrated on Table 6), with collar tilt springs."""
    from thrustdyn.case import build_rig_rotor

    return build_rig_rotor(None, tuple(tilting_stiffness_Nm_rad), journal_damping_Ns_m)


def rig_collar_nodes(rotor) -> tuple[int, int]:
    """Collar node indices (bearing #1, bearing #2) of a rotor from rig_lateral_rotor."""
    from thrustdyn.case import rig_nodes_for

    return rig_nodes_for(rotor.node_positions_m).collars


RIG_COLLAR_FACE_RADII_M = (0.061, 0.146)  # shaft 122 mm, collar 292 mm (paper Table 2)


def rig_collar_laws(clearance_um: float = 260.0, *, cache_dir=None, pad_options=None,
                    misalignment_rad: float = 0.0, n_positions: int = 41,
                    speed_rpm: float = 14000.0, bearings=("decamillo-1", "decamillo-2")):
    """{name: (bearing, curves, collar law)} of the rig's thrust bearings at an operating point."""
    from thrustdyn.bearing import compute_curves
    from thrustdyn.bearing.collar_law import collar_law

    out = {}
    for name in bearings:
        bearing = rig_bearing(name, clearance_um, speed_rpm=speed_rpm, pad_options=pad_options)
        curves = compute_curves(bearing, n_positions=n_positions, workers=2, cache_dir=cache_dir)
        out[name] = (bearing, curves, collar_law(bearing, curves,
                                                 misalignment_rad=misalignment_rad))
    return out


def rig_coupled(laws: dict, *, speed_rpm: float = 14000.0, axial_shaft: str = "bar",
                journal_damping_Ns_m: float = 0.0, chain=None):
    """The rig's coupled rotor: bearing #1 at collar 1, #2 at collar 2 (one-mass orientation
    defaults), or on an AxialChain whose film links are named like the laws."""
    from thrustdyn.models.coupled import CollarSpec, coupled_rotor, from_chain

    rotor = rig_lateral_rotor(journal_damping_Ns_m=journal_damping_Ns_m)
    nodes = rig_collar_nodes(rotor)
    names = list(laws)
    specs = {n: CollarSpec(nodes[i], RIG_COLLAR_FACE_RADII_M) for i, n in enumerate(names)}
    collar_laws = {n: laws[n][2] for n in names}
    if chain is not None:
        return from_chain(rotor, chain, collar_laws, specs, speed_rpm=speed_rpm,
                          axial_shaft=axial_shaft)
    return coupled_rotor(rotor, specs, collar_laws, speed_rpm=speed_rpm, axial_shaft=axial_shaft)
