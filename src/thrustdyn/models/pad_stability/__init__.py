"""Linear stability of the pads, the films and the collar of a double-sided thrust bearing.

``pad_stability(bearing, rotor_mass_kg=..., load_N=...)`` solves the static state of both
sides' pads (operating_point.py), assembles the collar with every pad as a linear system on
the films' 3×3 perturbation coefficients (linear.py), and returns its modes, classified
(collar axial, pad pitch / roll / axial, coupled; side; circumferential wave number), with the least
damped one and the stability verdict; ``shaft_pad_stability`` does the same for several
bearings on one rigid rotor. ``stability_map`` evaluates the least damped mode over
two parameters (maps.py); ``free_response`` integrates the nonlinear pads and collar with the
film re-solved from Reynolds at every step (nonlinear.py), the check of the linear growth
rates. Assumptions: analysis.py.
"""

from thrustdyn.models.pad_stability.analysis import (
    STEEL_DENSITY_KG_M3, PadStabilityResult, ShaftPadStabilityResult, pad_mass_from_thickness,
    pad_sets, pad_stability, shaft_pad_stability,
)
from thrustdyn.models.pad_stability.linear import (
    KINDS, PAD_KINDS, CollarTilt, Dof, LinearSystem, Mode, PadSet, assemble, collar_impedance,
    NonOscillatingRoot, collar_impedance_matrix, eigenvalues, least_damped, modes,
    modes_and_roots,
)
from thrustdyn.models.pad_stability.operating_point import (
    OperatingPoint, SideState, face_operating_point, solve_operating_point, thermal_stiffness,
)

__all__ = [
    "CollarTilt", "Dof", "KINDS", "LinearSystem", "Mode", "OperatingPoint", "PAD_KINDS", "PadSet",
    "PadStabilityResult", "STEEL_DENSITY_KG_M3", "ShaftPadStabilityResult", "SideState",
    "assemble", "collar_impedance", "collar_impedance_matrix", "eigenvalues", "least_damped", "modes",
    "modes_and_roots", "NonOscillatingRoot",
    "face_operating_point", "pad_mass_from_thickness", "pad_sets", "pad_stability", "shaft_pad_stability",
    "solve_operating_point", "thermal_stiffness",
]

from thrustdyn.models.pad_stability.maps import StabilityMap, stability_map  # noqa: E402
from thrustdyn.models.pad_stability.nonlinear import (  # noqa: E402
    FreeResponse, fit_damped_oscillation, free_response, mode_initial_state,
)

from thrustdyn.models.pad_stability.fill_lag import FillLagMode, collar_mode_with_fill_lag  # noqa: E402

__all__ += ["FillLagMode", "collar_mode_with_fill_lag"]
__all__ += ["FreeResponse", "StabilityMap", "fit_damped_oscillation", "free_response",
            "mode_initial_state", "stability_map"]
