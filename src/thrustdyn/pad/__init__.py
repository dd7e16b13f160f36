"""Sector-pad film model: grid, Reynolds (sparse FV, cavitation by complementarity), energy
equation (THD), tilting-pad equilibrium and linearised coefficients.

Status (for the bearing layer): everything in the contract works and is tested. Isothermal
(options.thermal=False) and THD (default: adiabatic, film-averaged energy equation, TVD
second-order upwind, coupled to Reynolds by an Anderson-accelerated fixed point until
max|ΔT| < 1e-6 K), free tilt (Newton on pitch/roll, exact Jacobian at frozen viscosity) or
frozen tilt, film-driven `solve_pad_film` and load-driven `solve_pad_load` (h_p, pitch, roll
by Newton), film_offset_m (collar tilt plane, build it on `pad_grid(geometry, options)`),
squeeze_velocity_m_s (scalar or field), frozen temperature_field_K. Default grid 21×31:
~9 ms isothermal, ~50–150 ms THD per equilibrium. `PadSolution.squeeze_coefficient_N_s_m`
= −∂W/∂(∂h/∂t) > 0 (uniform squeeze, frozen tilt and temperature). `pad_dynamic_coefficients`
gives K = −∂Q/∂q and C = −∂Q/∂q̇ (3×3) for Q = (W, M_pitch, M_roll), q = (h_p, pitch, roll);
(both, the Newton Jacobian and the squeeze coefficient come from the one linearisation of
Reynolds in `perturbation.py`: `FilmLinearisation`, `generalised_forces`, `film_shapes`;
`finite_difference_pad_coefficients` is the independent check by frozen solves);
`condensed_pad_impedance(K, C, ω, J_pad, k_p)` condenses the pad's own motion out of them
(pad/condensation.py, the one pad-tilt condensation: its axial entry is the frequency-dependent
axial stiffness/damping, at ω = 0 the free-tilt stiffness −dW/dh_p). Turbulent option
(Ng–Pan, options.turbulent, laminar below Re 1000, fully turbulent above 2000) available,
off by default; the Newton Jacobian and K include the film dependence of its coefficients
through Re. A load needing h_min < options.min_film_m (2 µm), or a pivot film below it, raises
FilmClosureError; an inlet temperature where the oil falls below 2 cSt (the Walther law's
limit) raises InputError. Oil supply: `supply=OilSupply(flow_m3_s, per="pad"|"side")` on
solve_pad_film / solve_pad_load; below the flooded demand the inlet is starved and the film
mass-conserving (JFO, pad/cavitation.py; options.cavitation="mass_conserving" selects that
film also when flooded); PadSolution.flow_demand_m3_s, inlet_fill_fraction, wetted_arc_rad,
film_fraction report it.
"""

from thrustdyn.lazy import lazy_exports

# eager: the function design_checks has its module's name, which a lazy import would rebind
from thrustdyn.pad.design_checks import DesignLimits, design_checks, operating_checks

# name -> submodule defining it, imported on first use (PEP 562): importing the package
# stays light, so the command line starts fast (tests/cli/test_startup.py).
_EXPORTS = {
    "condensed_pad_impedance": "condensation",
    "finite_difference_pad_coefficients": "dynamics",
    "pad_dynamic_coefficients": "dynamics",
    "FillLag": "dynamics",
    "InletStripLag": "dynamics",
    "pad_fill_lag": "dynamics",
    "PadGeometry": "geometry",
    "PadGrid": "grid",
    "pad_grid": "grid",
    "PadSolverOptions": "options",
    "FilmLinearisation": "perturbation",
    "film_shapes": "perturbation",
    "generalised_forces": "perturbation",
    "PadSolution": "solution",
    "solve_pad_film": "solver",
    "solve_pad_load": "solver",
    "DEFAULT_INLET_LAYER": "supply",
    "INLET_LAYERS": "supply",
    "LUBRICATIONS": "supply",
    "OilSupply": "supply",
}


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())


__all__ = [
    "DEFAULT_INLET_LAYER", "DesignLimits", "FillLag", "FilmLinearisation", "INLET_LAYERS", "InletStripLag", "LUBRICATIONS", "OilSupply", "PadGeometry", "PadGrid",
    "PadSolution", "PadSolverOptions", "condensed_pad_impedance", "design_checks", "film_shapes",
    "finite_difference_pad_coefficients",
    "operating_checks",
    "generalised_forces", "pad_dynamic_coefficients", "pad_fill_lag", "pad_grid",
    "solve_pad_film", "solve_pad_load",
]
