"""Coupled lateral–axial rotor (issue 10): FE rotor with axial bar DOFs, thrust collars on their
3-DOF film laws (bearing/collar_law.py), the axial chain's housings, loader and supports on the
collar axial DOFs; linear analyses (classified modes, Campbell, receptances, axial probe) and a
reduced nonlinear MechanicalSystem for the solvers.

>>> from thrustdyn.models.coupled import from_chain, coupled_modes, AxialProbe  # doctest: +SKIP
"""

from thrustdyn.models.coupled.build import CollarSpec, coupled_rotor, from_chain  # noqa: F401
from thrustdyn.models.coupled.linear import (  # noqa: F401
    AxialProbe, CoupledCampbell, CoupledModes, Receptance, coupled_campbell, coupled_modes,
    probe_row, receptance,
)
from thrustdyn.models.coupled.rotor import (  # noqa: F401
    DOF_NAMES, DOFS_PER_NODE, CollarAttachment, CoupledRotor, excitation_vector,
    unbalance_vectors,
)
