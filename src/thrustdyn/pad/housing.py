"""Flooded housing: the bath the pads draw from, at the steady energy balance of the housing.

In a flooded housing (the bearing in a bath held by a throttled drain) every pad's leading
edge is full whatever the supply; the supply sets the temperature of the bath. Steady energy
balance of one side's housing chamber, well mixed: the side's fresh oil Q_s [m³/s] enters at
the supply temperature T_s and the same flow leaves through the drain at the bath temperature
T_b; the N pads draw their oil from the bath at T_b and return it hotter, their whole
dissipation N·P(T_b) [W] (the heat the oil carries and the heat the walls conduct both end in
the housing); the housing loses H [W] to its surroundings (``OilSupply.housing_heat_loss_W``,
0 by default: an insulated housing):

    ρ c_p Q_s (T_b − T_s) = N·P(T_b) − H,                ρ c_p at T_s.

The pad's dissipation falls as the bath warms (lower viscosity), so
g(T_b) = ρ c_p Q_s (T_b − T_s) − N·P(T_b) + H increases with T_b: one root, bracketed by
[T_s, T_s + (N·P(T_s) − H)/(ρ c_p Q_s)], found by Brent's method to
``BATH_TEMPERATURE_TOLERANCE_K``, each pad solve warm-started from the previous one (the
bracket's two ends, solved to set the bracket, are not solved again). As
Q_s → ∞, T_b → T_s: the flooded pad at the supply temperature. The hot-oil carry-over κ
(``PadSolverOptions.carry_over``) still mixes part of the previous pad's trailing-edge oil
into each leading edge: T_LE = T_b + κ (T_trailing − T_b).

Assumption (stated): each side of a double-sided bearing has its own chamber, fed its share of
the bearing's supply (``flow_split_direct``), so that each side's film depends on its own
pivot film only.
"""

from __future__ import annotations

import dataclasses
from typing import Callable

from thrustdyn.errors import FilmClosureError, InputError

BATH_TEMPERATURE_TOLERANCE_K = 1e-6
"""Absolute tolerance on the bath temperature [K]."""


def bath_energy_excess_W(bath_temperature_K: float, supply_temperature_K: float,
                         rho_cp_J_m3K: float, side_flow_m3_s: float, side_power_W: float,
                         heat_loss_W: float) -> float:
    """g(T_b) = ρ c_p Q_s (T_b − T_s) − N·P + H [W], zero at the housing's steady state.

    Parameters
    ----------
    bath_temperature_K, supply_temperature_K : float
        T_b and T_s [K].
    rho_cp_J_m3K : float
        ρ c_p of the oil [J/(m³·K)].
    side_flow_m3_s : float
        Q_s, fresh oil of the side [m³/s].
    side_power_W : float
        N·P(T_b), dissipation of the side's pads [W].
    heat_loss_W : float
        H, heat the housing loses to its surroundings [W].

    Returns
    -------
    float
        g [W] (> 0: the drain takes more heat than the pads give).
    """
    return (rho_cp_J_m3K * side_flow_m3_s * (bath_temperature_K - supply_temperature_K)
            - side_power_W + heat_loss_W)


def solve_in_flooded_housing(solve: Callable, supply, n_pads: int, lubricant,
                             supply_temperature_K: float, initial_guess=None):
    """The flooded pad at the bath temperature of its housing (module docstring).

    Parameters
    ----------
    solve : callable
        ``solve(inlet_temperature_K, initial_guess) -> PadSolution``: the flooded pad drawing
        oil at that temperature.
    supply : OilSupply
        The side's supply (``lubrication="flooded-housing"``).
    n_pads : int
        Pads of the side.
    lubricant : Lubricant
        The oil (ρ c_p at the supply temperature).
    supply_temperature_K : float
        T_s [K].
    initial_guess : PadSolution, optional
        Warm start of the first solve.

    Returns
    -------
    PadSolution
        The flooded pad at T_b (``inlet_temperature_K`` the bath's, ``supply_temperature_K``
        T_s); its film is today's flooded one (``supply_flow_m3_s`` None: no supply limits it).

    Raises
    ------
    InputError
        A supply of zero (the bath would heat without bound), or a heat loss larger than the
        pads' dissipation at the supply temperature (the bath would be colder than its supply).
    FilmClosureError
        Naming ``supply_flow_m3_s``: the bath would heat beyond the oil's property laws (a
        film far too thin for the supply).
    """
    from scipy.optimize import brentq

    q_side = supply.flow_per_pad_m3_s(n_pads) * n_pads
    if not q_side > 0.0:
        raise InputError("supply_flow_m3_s", supply.flow_m3_s,
                         "a flooded housing needs fresh oil (> 0): without it the bath heats "
                         "without bound")
    t_s = float(supply_temperature_K)
    rho_cp = float(lubricant.density_kg_m3(t_s) * lubricant.specific_heat(t_s))
    state = {"guess": initial_guess}
    solved = {}

    def excess(t_b):
        sol = solved.get(t_b)  # Brent's method asks again for the bracket's ends
        if sol is None:
            sol = solve(t_b, state["guess"])
            solved[t_b] = sol
        state["guess"] = sol
        return bath_energy_excess_W(t_b, t_s, rho_cp, q_side, n_pads * sol.power_loss_W,
                                    supply.housing_heat_loss_W)

    g_s = excess(t_s)
    if g_s > 0.0:
        raise InputError("housing_heat_loss_W", supply.housing_heat_loss_W,
                         f"exceeds the pads' dissipation at the supply temperature "
                         f"({n_pads * solved[t_s].power_loss_W:.4g} W): the bath would be colder "
                         "than the oil fed to it")
    if g_s == 0.0:
        t_b = t_s
    else:
        t_hi = t_s - g_s / (rho_cp * q_side)  # g(t_hi) >= 0: P(t_hi) <= P(t_s)
        try:
            excess(t_hi)
        except InputError as error:  # the film's heat would boil the bath off the oil's laws
            raise FilmClosureError(
                "supply_flow_m3_s", supply.flow_m3_s, None,
                f"the flooded housing's supply is too small for this pad: its balance brackets "
                f"the bath temperature only up to {t_hi:.4g} K, beyond the oil's property laws "
                f"({error})") from None
        t_b = brentq(excess, t_s, t_hi, xtol=BATH_TEMPERATURE_TOLERANCE_K, rtol=1e-15)
    sol = solved.get(t_b)
    if sol is None:
        sol = solve(t_b, state["guess"])
    return dataclasses.replace(sol, supply_temperature_K=t_s)
