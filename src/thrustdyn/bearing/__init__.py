"""Double-sided thrust bearing: per-side curves, F(x), C(x), reduced coefficients, collar
tilting stiffness, equilibria, on-disk cache.

>>> from thrustdyn.bearing import compute_curves, zero_load_equilibrium
>>> from thrustdyn.case import build_bearing    # named parameter sets -> DoubleSidedBearing
>>> bearing = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
...                         inlet_temperature_C=55)                      # doctest: +SKIP
>>> curves = compute_curves(bearing, n_positions=41)                    # doctest: +SKIP
>>> zero_load_equilibrium(curves).stiffness_N_m                         # doctest: +SKIP

Conventions (force_law.py): x from the direct side, direct film x, reverse cl − x;
F(x) = W_dir(x) − W_rev(cl − x) > 0 pushes the collar towards +x (the reverse side); the
damping force is −C(x)·x'. The curves are tabulated on [x_min_m, x_max_m] (edge_fraction·cl
from each end, narrowed where the pad solver cannot carry a film) and refuse other positions.
Damping: tilt_mode "free" (massless pads follow the squeeze: ω → 0 limit of the condensed pad
impedance, the default) or "frozen" (tilts held: ω → ∞); reduced_coefficients gives k(x, ω),
c(x, ω) in between with the pads' inertia J_pad. Pivot compliance (bearing.pivot, series):
side position s = h − δ(W_pad); the film's damping (at h) is seen as C·(dh/ds)².
equilibrium_position(curves, load_N): load_N > 0 is carried by the direct side.

Imports go downward only (lubricant, pad); pivot.py (Hertz / linear / rigid pivots) is a leaf
the pivot hook receives. The pad layer's linearisation (thrustdyn.pad.perturbation) gives the
pad coefficients the side curves, the reduced coefficients and the collar tilt build on.
"""

from thrustdyn.lazy import lazy_exports

# name -> submodule defining it, imported on first use (PEP 562): importing the package
# stays light, so the command line starts fast (tests/cli/test_startup.py).
_EXPORTS = {
    "ResultCache": "cache",
    "cache_key": "cache",
    "default_cache_dir": "cache",
    "CollarFilmLaw": "collar_law",
    "CollarLaw": "collar_law",
    "bearing_films_checks": "checks",
    "curves_design_checks": "checks",
    "side_solutions_checks": "checks",
    "compute_curves": "compute",
    "compute_curves_many": "compute",
    "free_tilt_limit": "condensation",
    "frozen_tilt_limit": "condensation",
    "reduced_coefficients_from_pad": "condensation",
    "reduced_impedance": "condensation",
    "BearingCurves": "curves",
    "SideTable": "curves",
    "DoubleSidedBearing": "definition",
    "EquilibriumPoint": "equilibrium",
    "equilibrium_position": "equilibrium",
    "zero_load_equilibrium": "equilibrium",
    "AxialForceLaw": "force_law",
    "position_grid": "positions",
    "reduced_coefficients": "reduced",
    "TiltingStiffness": "tilting",
    "collar_tilting_stiffness": "tilting",
    "first_order_collar_tilting_stiffness": "tilting",
}


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())


__all__ = [
    "AxialForceLaw",
    "BearingCurves",
    "CollarFilmLaw",
    "CollarLaw",
    "DoubleSidedBearing",
    "EquilibriumPoint",
    "ResultCache",
    "SideTable",
    "TiltingStiffness",
    "cache_key",
    "collar_tilting_stiffness",
    "first_order_collar_tilting_stiffness",
    "compute_curves",
    "bearing_films_checks",
    "compute_curves_many",
    "curves_design_checks",
    "side_solutions_checks",
    "default_cache_dir",
    "equilibrium_position",
    "free_tilt_limit",
    "frozen_tilt_limit",
    "position_grid",
    "reduced_coefficients",
    "reduced_coefficients_from_pad",
    "reduced_impedance",
    "zero_load_equilibrium",
]
