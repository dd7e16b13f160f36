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
g(T_b) = ρ c_p Q_s (T_b − T_s) − N·P(T_b) + H increases with T_b, with g' >= ρ c_p Q_s: one
root. From a start T₀ (T_s; or, for a pad warm-started from a solution in the same housing, that
solution's bath temperature: the neighbouring film's root along a curve), the step with the
slope ρ c_p Q_s alone, T₁ = T₀ − g(T₀)/(ρ c_p Q_s), goes past the root (g' >= that slope), so
T₀ and T₁ bracket it (from T_s, T₁ = T_s + (N·P(T_s) − H)/(ρ c_p Q_s)); secant steps inside
the bracket (a bisection where one leaves it) then converge superlinearly, until a step is at
most ``BATH_TEMPERATURE_TOLERANCE_K`` (the root within it), each pad solve warm-started from
the film's earlier solves (their temperature fields and tilts interpolated linearly in T_b).
Along a curve's run of films (:class:`BathHistory`) the start is the root interpolated in the
film from the two nearest films already solved and the first step is Newton's with the nearest
film's slope g' (no longer past the root for sure: the bracket then forms on the secant steps,
with the slope step as the fallback); a run of films thus takes about 3 pad solves per film
instead of about 4.75, to the same tolerance. As
Q_s → ∞, T_b → T_s: the flooded pad at the supply temperature. The hot-oil carry-over κ
(``PadSolverOptions.carry_over``) still mixes part of the previous pad's trailing-edge oil
into each leading edge: T_LE = T_b + κ (T_trailing − T_b).

Assumption (stated): each side of a double-sided bearing has its own chamber, fed its share of
the bearing's supply (``flow_split_direct``), so that each side's film depends on its own
pivot film only.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError

BATH_TEMPERATURE_TOLERANCE_K = 1e-6
"""Absolute tolerance on the bath temperature [K]."""

MAX_BATH_ITERATIONS = 50
"""Secant (or bisection) steps of the bath temperature before a ConvergenceError."""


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


def _field_warm_start(solved: dict, bath_temperature_K: float, guess):
    """The warm start of the pad solve at a bath temperature T_b from the solves already made
    for this film (``solved``: T_b -> PadSolution) or, before the first, from ``guess``.

    The film's temperature field and tilts move smoothly with the bath: from two solves of
    the film, their linear interpolation (or extrapolation) in T_b, the two nearest; from one,
    its field shifted by the change of T_b (the rise above the bath kept); a guess from
    another film likewise shifted to T_b. A warm start only: the solve converges to its own
    tolerances from it.
    """
    t_b = float(bath_temperature_K)
    near = sorted(solved.items(), key=lambda item: abs(item[0] - t_b))[:2]
    if len(near) == 2:
        (t_a, a), (t_c, c) = near
        w = (t_b - t_a) / (t_c - t_a)
        if not (getattr(a, "thermal", False) and getattr(c, "thermal", False)):
            return a
        return dataclasses.replace(
            a, temperature_K=a.temperature_K + w * (c.temperature_K - a.temperature_K),
            pitch_rad=a.pitch_rad + w * (c.pitch_rad - a.pitch_rad),
            roll_rad=a.roll_rad + w * (c.roll_rad - a.roll_rad))
    base = near[0][1] if near else guess
    if base is None or not getattr(base, "thermal", False):
        return base
    return dataclasses.replace(
        base, temperature_K=base.temperature_K + (t_b - float(base.inlet_temperature_K)))


class BathHistory:
    """The bath roots of the films already solved in one housing, along a curve's run.

    A film's bath temperature T_b(h) and the balance's slope g'(T_b) vary smoothly with the
    film: the next film's first bath temperature is interpolated (extrapolated) linearly in
    log h between the two solved films nearest it, and its first step is Newton's with the
    slope of the nearest film (a secant of its last two solves). Both only start the secant:
    the bracket and the tolerance decide the root (:func:`solve_in_flooded_housing`).
    """

    MAX_EXTRAPOLATION = 2.0
    """Furthest a film may lie outside the two films it is predicted from, in units of their
    log spacing (beyond it: the nearest film's root)."""

    def __init__(self):
        self._films: list[float] = []
        self._roots: list[float] = []
        self._slopes: list[float | None] = []

    def _nearest(self, film_m: float) -> list[int]:
        x = math.log(film_m)
        return sorted(range(len(self._films)),
                      key=lambda i: abs(math.log(self._films[i]) - x))[:2]

    def predicted_root_K(self, film_m: float | None, default_K: float) -> float:
        """First bath temperature of a film [K] (``default_K`` before any root).

        Parameters
        ----------
        film_m : float or None
            The film [m] (None: ``default_K``).
        default_K : float
            Returned without a solved film [K].

        Returns
        -------
        float
        """
        if film_m is None or not self._films:
            return default_K
        near = self._nearest(film_m)
        if len(near) == 1:
            return self._roots[near[0]]
        i, j = near
        xi, xj, x = math.log(self._films[i]), math.log(self._films[j]), math.log(film_m)
        if xi == xj or abs(x - xi) > self.MAX_EXTRAPOLATION * abs(xj - xi):
            return self._roots[i]
        return self._roots[i] + (x - xi) / (xj - xi) * (self._roots[j] - self._roots[i])

    def balance_slope_W_K(self, film_m: float | None) -> float | None:
        """g'(T_b) of the nearest solved film [W/K] (None: none known).

        Parameters
        ----------
        film_m : float or None
            The film [m].

        Returns
        -------
        float or None
        """
        if film_m is None or not self._films:
            return None
        return self._slopes[self._nearest(film_m)[0]]

    def add(self, film_m: float | None, root_K: float, slope_W_K: float | None) -> None:
        """Record a film's root [K] and its balance's slope [W/K] (None: unknown).

        Parameters
        ----------
        film_m : float or None
            The film [m] (None: not recorded).
        root_K : float
            Its bath temperature [K].
        slope_W_K : float or None
            g' there [W/K].
        """
        if film_m is None:
            return
        self._films.append(float(film_m))
        self._roots.append(float(root_K))
        self._slopes.append(None if slope_W_K is None or not slope_W_K > 0.0 else float(slope_W_K))


def solve_in_flooded_housing(solve: Callable, supply, n_pads: int, lubricant,
                             supply_temperature_K: float, initial_guess=None,
                             history: BathHistory | None = None, film_m: float | None = None):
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
    history : BathHistory, optional
        The roots of the films solved before this one in the same housing (a curve's run,
        :class:`BathHistory`): the first bath temperature and the first step come from it, and
        this film's root is added to it. The root is the same to the tolerance.
    film_m : float, optional
        The pivot film of this solve [m] (with ``history``: where its roots are interpolated).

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
    q_side = supply.flow_per_pad_m3_s(n_pads) * n_pads
    if not q_side > 0.0:
        raise InputError("supply_flow_m3_s", supply.flow_m3_s,
                         "a flooded housing needs fresh oil (> 0): without it the bath heats "
                         "without bound")
    t_s = float(supply_temperature_K)
    rho_cp = float(lubricant.density_kg_m3(t_s) * lubricant.specific_heat(t_s))
    slope = rho_cp * q_side  # g' >= slope: P falls as the bath warms
    state = {"guess": initial_guess}
    solved = {}

    def excess(t_b):
        sol = solved.get(t_b)
        if sol is None:
            try:
                sol = solve(t_b, _field_warm_start(solved, t_b, state["guess"]))
            except InputError as error:
                if t_b <= t_s:
                    raise
                # the film's heat would boil the bath off the oil's laws
                raise FilmClosureError(
                    "supply_flow_m3_s", supply.flow_m3_s, None,
                    f"the flooded housing's supply is too small for this pad: its balance "
                    f"asks a bath at {t_b:.4g} K, beyond the oil's property laws ({error})"
                ) from None
            solved[t_b] = sol
        state["guess"] = sol
        return bath_energy_excess_W(t_b, t_s, rho_cp, q_side, n_pads * sol.power_loss_W,
                                    supply.housing_heat_loss_W)

    def at_supply():
        g_s = excess(t_s)
        if g_s > 0.0:
            raise InputError("housing_heat_loss_W", supply.housing_heat_loss_W,
                             f"exceeds the pads' dissipation at the supply temperature "
                             f"({n_pads * solved[t_s].power_loss_W:.4g} W): the bath would be "
                             "colder than the oil fed to it")
        return g_s

    below, above = -math.inf, math.inf  # the bracket: nearest solved g < 0 and g > 0

    def step(t_b):
        nonlocal below, above
        g = at_supply() if t_b == t_s else excess(t_b)
        if g < 0.0:
            below = max(below, t_b)
        elif g > 0.0:
            above = min(above, t_b)
        return g

    same_housing = (initial_guess is not None
                    and getattr(initial_guess, "supply_temperature_K", None) == t_s
                    and initial_guess.inlet_temperature_K > t_s)
    t0 = float(initial_guess.inlet_temperature_K) if same_housing else t_s
    first_slope = slope
    if history is not None:
        t0 = max(history.predicted_root_K(film_m, t0), t_s)
        first_slope = max(history.balance_slope_W_K(film_m) or slope, slope)
    g0 = step(t0)
    t1, g1 = t0, g0
    if g0 != 0.0:
        # slope alone: past the root (g' >= slope); a neighbour's g': a Newton step
        t1 = max(t0 - g0 / first_slope, t_s)
        g1 = step(t1)
        for _ in range(MAX_BATH_ITERATIONS):
            if g1 == 0.0:
                break
            t2 = t1 - g1 * (t1 - t0) / (g1 - g0) if g1 != g0 else math.nan
            if not below < t2 < above:  # outside the bracket (or none yet)
                t2 = (0.5 * (below + above) if math.isfinite(below + above)
                      else max(t1 - g1 / slope, t_s))
            if abs(t2 - t1) <= BATH_TEMPERATURE_TOLERANCE_K:
                break
            t0, g0, t1, g1 = t1, g1, t2, step(t2)
        else:
            raise ConvergenceError("flooded housing's bath temperature", abs(g1) / slope,
                                   BATH_TEMPERATURE_TOLERANCE_K, MAX_BATH_ITERATIONS)
    sol = solved[t1]
    if history is not None:
        history.add(film_m, t1, (g1 - g0) / (t1 - t0) if t1 != t0 else None)
    return dataclasses.replace(sol, supply_temperature_K=t_s)
