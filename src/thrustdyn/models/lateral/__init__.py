"""Lateral rotor model: Timoshenko FE beam with gyroscopics, disks, supports, tilting springs;
modal analysis, Campbell diagram (paper §3.6). The collar tilting study of the paper's Table 4
(§5.5) is thrustdyn.studies.table4_tilting; the rig rotor is built by thrustdyn.case."""

from thrustdyn.models.lateral.beam import element_matrices, shear_coefficient
from thrustdyn.models.lateral.calibration import StiffnessCalibration, calibrate_support_stiffness
from thrustdyn.models.lateral.modal import (
    CampbellResult, ModalResult, campbell_diagram, modal_analysis, whirl_ratio,
)
from thrustdyn.models.lateral.rotor import (
    BearingSupport, Disk, Material, Rotor, ShaftElement, TiltSpring, mesh_nodes,
    uniform_shaft_elements,
)

__all__ = [
    "BearingSupport", "CampbellResult", "Disk", "Material", "ModalResult", "Rotor",
    "ShaftElement", "StiffnessCalibration", "TiltSpring", "calibrate_support_stiffness",
    "campbell_diagram", "element_matrices", "mesh_nodes", "modal_analysis", "shear_coefficient",
    "uniform_shaft_elements", "whirl_ratio",
]
