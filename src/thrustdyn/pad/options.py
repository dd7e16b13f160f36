"""Options of the pad film solver."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from thrustdyn.lubricant.oil import _Validated


class PadSolverOptions(_Validated):
    """Grid, physics switches and tolerances of the pad solver.

    ``min_film_m`` is the smallest film the user accepts anywhere on the pad (an engineering
    limit — surface finish, pad flatness — not a model constant): a load that needs a thinner
    film raises FilmClosureError.

    Parameters
    ----------
    n_r, n_theta : int
        Nodes in r and θ, edges included (default 21 × 31).
    thermal : bool
        Adiabatic energy equation (THD); False: isothermal at the inlet temperature.
    turbulent : bool
        Ng–Pan turbulent film coefficients (:mod:`thrustdyn.pad.turbulence`).
    turbulence_onset_reynolds, turbulence_full_reynolds : float
        Laminar below, fully turbulent above these local Reynolds numbers [-].
    carry_over : float
        Hot-oil carry-over κ: T_LE = T_in + κ(T_trailing − T_in) [-].
    wall_heat_transfer_W_m2K : float
        α of the film-to-walls heat flux α(T − T_wall) [W/(m²·K)]; 0 adiabatic.
    wall_temperature_C : float, optional
        T_wall [°C]; None: the oil inlet temperature.
    min_film_m : float
        Smallest admissible film [m].
    moment_tolerance, load_tolerance : float
        |M|/(W·L) and |W − W*|/W* at convergence [-].
    temperature_tolerance_K : float
        max|ΔT| between THD sweeps [K].
    max_temperature_step_K : float
        Largest temperature change per THD sweep [K] (a safeguard only); in a film-driven
        sweep, whose mean change is the film's heat balance, the largest change beyond that
        mean.
    max_iterations, max_coupling_iterations, max_active_set_iterations : int
        Newton iterations, THD sweeps, Reynolds active-set iterations.
    """

    n_r: int = Field(21, ge=5, le=401, description="Nodes in r, edges included")
    n_theta: int = Field(31, ge=5, le=401, description="Nodes in θ, edges included")
    thermal: bool = Field(True, description="Energy equation (THD, adiabatic); False: isothermal")
    turbulent: bool = Field(False, description="Ng–Pan turbulent film coefficients")
    turbulence_onset_reynolds: float = Field(1000.0, gt=0.0, description="Laminar below this Re")
    turbulence_full_reynolds: float = Field(2000.0, gt=0.0, description="Fully turbulent above")
    carry_over: float = Field(
        0.0, ge=0.0, lt=1.0,
        description="Hot-oil carry-over: T_LE = T_in + k·(T_trailing − T_in)",
    )
    wall_heat_transfer_W_m2K: float = Field(
        0.0, ge=0.0, description="α of the film-to-walls heat flux α(T − T_wall), pad and collar "
        "together; 0 = adiabatic (default)",
    )
    wall_temperature_C: float | None = Field(None, description="T_wall; None: oil inlet temperature")
    cavitation: Literal["swift_stieber", "mass_conserving"] = Field(
        "swift_stieber", description="Film rupture: 'swift_stieber' (p >= 0 complementarity, "
        "flooded inlet) or 'mass_conserving' (JFO p–θ complementarity, pad/cavitation.py); a "
        "finite oil supply (solve_pad_film/solve_pad_load supply=) always uses the latter",
    )
    min_film_m: float = Field(2e-6, gt=0.0, description="Smallest admissible film [m]")
    moment_tolerance: float = Field(1e-10, gt=0.0, lt=1e-3, description="|M|/(W·L) at equilibrium")
    load_tolerance: float = Field(1e-10, gt=0.0, lt=1e-3, description="|W − W*|/W* (load-driven)")
    temperature_tolerance_K: float = Field(1e-6, gt=0.0, lt=1.0, description="max |ΔT| between sweeps")
    max_temperature_step_K: float = Field(
        50.0, gt=0.0, description="Largest temperature change per THD sweep (safeguard only: "
        "the converged field does not depend on it); film-driven: beyond the sweep's mean change",
    )
    max_iterations: int = Field(100, ge=1, le=10000, description="Newton iterations")
    max_coupling_iterations: int = Field(200, ge=1, le=10000, description="THD energy sweeps")
    max_active_set_iterations: int = Field(200, ge=1, le=10000)
