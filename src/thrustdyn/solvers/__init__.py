"""Solvers on a MechanicalSystem: static equilibrium, linear modes, harmonic balance (AFT) with
pseudo-arclength continuation, Floquet stability (Hill, Magnus monodromy, DOP853 monodromy), fold
and two-parameter fold continuation, backbones, and time integration (scipy solve_ivp).

Import from the submodules, e.g. ``from thrustdyn.solvers.continuation import
frequency_response``; the names below are the main entry points.
"""

from thrustdyn.solvers.backbone import Backbone, backbone, exact_period  # noqa: F401
from thrustdyn.solvers.continuation import FoldPoint, FrequencyResponse, frequency_response  # noqa: F401
from thrustdyn.solvers.fold_continuation import FoldCurve, fold_curve  # noqa: F401
from thrustdyn.solvers.fourier import FourierBasis  # noqa: F401
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, HBSolution, solve_hb  # noqa: F401
from thrustdyn.solvers.linear import (  # noqa: F401
    LinearModes, ModalDecomposition, least_damped_index, linear_modes, linear_modes_at,
    modal_decomposition, modes_of_state_matrix, receptance, select_mode,
)
from thrustdyn.solvers.static import StaticEquilibrium, solve_static, static_equilibrium  # noqa: F401
from thrustdyn.solvers.stability import (  # noqa: F401
    STABILITY_ACCURACY, floquet_multipliers_hill, floquet_multipliers_magnus,
    floquet_multipliers_monodromy, is_stable, matched_distance, stability_cost_s,
    stability_method_for, step_doubling_error,
)
from thrustdyn.solvers.system import MechanicalSystem  # noqa: F401
from thrustdyn.solvers.time_integration import (  # noqa: F401
    LinearSweep, SineExcitation, TimeResponse, TrapezoidLoad, integrate, stepped_sine,
)
