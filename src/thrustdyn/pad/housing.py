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
Along a curve's run of films (:class:`BathHistory`, with the pad solver's ``solve_with_bath``)
the bath is instead one more unknown of each pad's THD fixed point (:class:`HousingBalance`):
from the first sweep of a film-driven solve (whose balanced sweeps move the field's level with
the bath's step), or, load-driven, once the field's change between sweeps falls to
``HousingBalance.coupling_start_K`` (the film's move from its neighbour done), the field and
the bath are mixed by one Anderson step, the bath's residual the Newton step −g(T_b)/s with the nearest film's slope s
(for the run's first film, from T_s, s = ρ c_p Q_s + N·P·β with the oil's viscosity falloff
β = −d ln μ/dT at the field's mean: the dissipation of a field that follows the bath). It stops
when the field has converged and |g(T_b)| <= ρ c_p Q_s · ``BATH_TEMPERATURE_TOLERANCE_K``:
as g' >= ρ c_p Q_s, the root then lies within the tolerance of T_b (mean value theorem). One
pad solve per film (the secant took about 3.4 on the rig's flow map, each a converged THD
solve), starting from the quadratic in log h through the run's three nearest roots and from
the two nearest films' fields (rise and tilt over the film) extrapolated linearly in log h.
Where that does not converge, the secant above decides. As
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

import numpy as np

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


class HousingBalance:
    """The housing's balance g(T_b) as one more equation of a pad's THD fixed point: the bath
    temperature an unknown beside the film's temperature field (``pad/solver.py``, the
    ``bath`` of its coupled iteration; module docstring).

    Its residual in the fixed point is the Newton step −g(T_b)/s with an estimate s of g'
    (the run's nearest film's, at least ρ c_p Q_s): the Anderson step that mixes it with the
    field's sweep corrects the estimate as it goes. Converged when |g(T_b)| <= ρ c_p Q_s ·
    BATH_TEMPERATURE_TOLERANCE_K: since g' >= ρ c_p Q_s everywhere, the root then lies within
    the tolerance of T_b (mean value theorem), with the pad converged at that T_b.

    Parameters
    ----------
    supply_temperature_K : float
        T_s [K] (the bath is never colder: ``floor_K``).
    rho_cp_J_m3K : float
        ρ c_p at T_s [J/(m³·K)].
    side_flow_m3_s : float
        Q_s [m³/s].
    n_pads : int
        Pads of the side.
    heat_loss_W : float
        H [W].
    slope_W_K : float or None
        The estimate s of g' [W/K] (raised to ρ c_p Q_s); None: from the pad's field when the
        bath joins the fixed point (:meth:`couple`), with ``lubricant``.
    lubricant : Lubricant, optional
        The oil (for ``slope_W_K`` None).
    """

    coupling_start_K = 1.0
    """Largest change of the field between sweeps at which the bath joins the fixed point [K]
    (before it, the first sweeps after a film's move: a power far from the converged one) in
    a load-driven solve; a film-driven one couples the bath from its first sweep (its
    balanced sweeps carry the field's level with the bath's step)."""

    def __init__(self, supply_temperature_K: float, rho_cp_J_m3K: float, side_flow_m3_s: float,
                 n_pads: int, heat_loss_W: float, slope_W_K: float | None, lubricant=None):
        self.floor_K = float(supply_temperature_K)
        self._rho_cp, self._q, self._n = float(rho_cp_J_m3K), float(side_flow_m3_s), int(n_pads)
        self._loss = float(heat_loss_W)
        self._lubricant = lubricant
        self.least_slope_W_K = self._rho_cp * self._q
        self.slope_W_K = (self.least_slope_W_K if slope_W_K is None
                          else max(float(slope_W_K), self.least_slope_W_K))
        self._estimate = slope_W_K is None and lubricant is not None

    def couple(self, power_per_pad_W: float, temperature_K) -> None:
        """The bath joins the fixed point with the pad at ``power_per_pad_W`` [W] and this
        temperature field [K]: without a slope given, s = ρ c_p Q_s + N·P·β
        (:func:`viscosity_falloff_per_K`: a dissipation following the viscosity of a field
        that moves with the bath).

        Parameters
        ----------
        power_per_pad_W : float
            P [W].
        temperature_K : array_like
            The pad's temperature field [K].
        """
        if self._estimate:
            self.slope_W_K = self.least_slope_W_K + self._n * power_per_pad_W * (
                viscosity_falloff_per_K(self._lubricant, temperature_K))
            self._estimate = False

    def excess_W(self, bath_temperature_K: float, power_per_pad_W: float) -> float:
        """g(T_b) [W] for a pad dissipating ``power_per_pad_W`` [W] (:func:`bath_energy_excess_W`).

        Parameters
        ----------
        bath_temperature_K : float
            T_b [K].
        power_per_pad_W : float
            P(T_b) [W].

        Returns
        -------
        float
        """
        return bath_energy_excess_W(bath_temperature_K, self.floor_K, self._rho_cp, self._q,
                                    self._n * power_per_pad_W, self._loss)

    def bath_step_K(self, bath_temperature_K: float, power_per_pad_W: float) -> float:
        """−g(T_b)/s [K]: the bath's residual in the fixed point.

        Parameters
        ----------
        bath_temperature_K : float
            T_b [K].
        power_per_pad_W : float
            P(T_b) [W].

        Returns
        -------
        float
        """
        return -self.excess_W(bath_temperature_K, power_per_pad_W) / self.slope_W_K

    def converged(self, bath_temperature_K: float, power_per_pad_W: float) -> bool:
        """Whether the root lies within BATH_TEMPERATURE_TOLERANCE_K of T_b.

        Parameters
        ----------
        bath_temperature_K : float
            T_b [K].
        power_per_pad_W : float
            P(T_b) [W].

        Returns
        -------
        bool
        """
        g = self.excess_W(bath_temperature_K, power_per_pad_W)
        return abs(g) <= self.least_slope_W_K * BATH_TEMPERATURE_TOLERANCE_K


def viscosity_falloff_per_K(lubricant, temperature_K) -> float:
    """β = −d ln μ/dT [1/K] of the oil at the mean of a film's temperatures: the estimate
    dP/dT_b ≈ −β P of a film's dissipation P ∝ μ when its whole field follows the bath (an
    upper bound in practice: the film's rise above the bath shrinks as the bath warms).

    Parameters
    ----------
    lubricant : Lubricant
        The oil.
    temperature_K : array_like
        The film's temperature field [K].

    Returns
    -------
    float
        β [1/K] (>= 0), by a central difference of ±0.5 K.
    """
    t = float(np.mean(temperature_K))
    mu = np.asarray(lubricant.dynamic_viscosity_Pa_s(np.array([t - 0.5, t + 0.5])), dtype=float)
    return max(float(np.log(mu[0] / mu[1])), 0.0)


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

    A film's bath temperature T_b(h), the balance's slope g'(T_b) and the pad's fields vary
    smoothly with the film. The next film's first bath temperature is the quadratic through
    the roots of the three solved films nearest it in log h (linear from two), its first step
    Newton's with the slope of the nearest film (a secant of its last two solves), and its
    first pad solve starts from the fields of the two nearest films extrapolated linearly in
    log h (:meth:`warm_start`). All three only start the secant: the bracket and the tolerance
    decide the root (:func:`solve_in_flooded_housing`).
    """

    MAX_EXTRAPOLATION = 2.0
    """Furthest a film may lie outside the films it is predicted from, in units of their
    log spacing (beyond it: the nearest film's root and fields)."""

    def __init__(self):
        self._films: list[float] = []
        self._roots: list[float] = []
        self._slopes: list[float | None] = []
        self._solutions: list = []

    @property
    def has_roots(self) -> bool:
        """Whether a film's root is recorded."""
        return bool(self._films)

    def _nearest(self, film_m: float, n: int = 2) -> list[int]:
        x = math.log(film_m)
        return sorted(range(len(self._films)),
                      key=lambda i: abs(math.log(self._films[i]) - x))[:n]

    def _weights(self, film_m: float, near: list[int]) -> list[float] | None:
        """Lagrange weights in log h of the films ``near`` at ``film_m`` (None: the film lies
        too far outside them, or two coincide)."""
        xs = [math.log(self._films[i]) for i in near]
        x = math.log(film_m)
        span = max(xs) - min(xs)
        if not span > 0.0 or len(set(xs)) < len(xs):
            return None
        if min(x - min(xs), max(xs) - x) < -self.MAX_EXTRAPOLATION * span / (len(xs) - 1):
            return None
        weights = []
        for a, xa in enumerate(xs):
            w = 1.0
            for b, xb in enumerate(xs):
                if b != a:
                    w *= (x - xb) / (xa - xb)
            weights.append(w)
        return weights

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
        for n in (3, 2):
            near = self._nearest(film_m, n)
            if len(near) == n:
                weights = self._weights(film_m, near)
                if weights is not None:
                    return sum(w * self._roots[i] for w, i in zip(weights, near))
        return self._roots[self._nearest(film_m, 1)[0]]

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
        return self._slopes[self._nearest(film_m, 1)[0]]

    def warm_start(self, film_m: float | None, bath_temperature_K: float, guess):
        """The first pad solve's start at a film and bath temperature: the root solutions of
        the two solved films nearest it, their temperature rise above the bath and their tilts
        over the pivot film extrapolated linearly in log h (the cavitation set the nearest
        one's); with fewer films (or a film too far outside them), ``guess`` shifted to the
        bath. A warm start only: the solve converges to its own tolerances from it.

        Parameters
        ----------
        film_m : float or None
            The film [m].
        bath_temperature_K : float
            T_b of the solve [K].
        guess : PadSolution or None
            The fallback start.

        Returns
        -------
        PadSolution or None
        """
        if film_m is None or len(self._films) < 2:
            return _field_warm_start({}, bath_temperature_K, guess)
        near = self._nearest(film_m, 2)
        weights = self._weights(film_m, near)
        a, c = (self._solutions[i] for i in near)
        if (weights is None or not (getattr(a, "thermal", False) and getattr(c, "thermal", False))
                or a.temperature_K.shape != c.temperature_K.shape):
            return _field_warm_start({}, bath_temperature_K, guess)
        (wa, wc), h = weights, float(film_m)
        rise = (wa * (a.temperature_K - a.inlet_temperature_K)
                + wc * (c.temperature_K - c.inlet_temperature_K))
        return dataclasses.replace(
            a, temperature_K=float(bath_temperature_K) + rise, film_pivot_m=h,
            pitch_rad=h * (wa * a.pitch_rad / a.film_pivot_m + wc * c.pitch_rad / c.film_pivot_m),
            roll_rad=h * (wa * a.roll_rad / a.film_pivot_m + wc * c.roll_rad / c.film_pivot_m))

    def add(self, film_m: float | None, root_K: float, slope_W_K: float | None,
            solution=None) -> None:
        """Record a film's root [K], its balance's slope [W/K] (None: unknown) and its pad
        solution there.

        Parameters
        ----------
        film_m : float or None
            The film [m] (None: not recorded).
        root_K : float
            Its bath temperature [K].
        slope_W_K : float or None
            g' there [W/K].
        solution : PadSolution, optional
            The pad at the root (the fields of :meth:`warm_start`).
        """
        if film_m is None:
            return
        self._films.append(float(film_m))
        self._roots.append(float(root_K))
        self._slopes.append(None if slope_W_K is None or not slope_W_K > 0.0 else float(slope_W_K))
        self._solutions.append(solution)


def solve_in_flooded_housing(solve: Callable, supply, n_pads: int, lubricant,
                             supply_temperature_K: float, initial_guess=None,
                             history: BathHistory | None = None, film_m: float | None = None,
                             solve_with_bath: Callable | None = None):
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
    solve_with_bath : callable, optional
        ``solve_with_bath(inlet_temperature_K, initial_guess, balance) -> PadSolution``: the
        pad with the bath one more unknown of its THD fixed point (:class:`HousingBalance`),
        from that first bath temperature. With ``history`` holding a root, a film is first
        solved so (one pad solve in place of the secant's two or three, its first bath and
        slope from the history); the secant below takes over where that does not converge
        (the first film of a run, a cold start, finds the slope the next films use).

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
            start = (history.warm_start(film_m, t_b, state["guess"])
                     if history is not None and not solved
                     else _field_warm_start(solved, t_b, state["guess"]))
            try:
                sol = solve(t_b, start)
            except InputError as error:
                if t_b <= t_s:
                    raise
                beyond.append((t_b, error))  # a bath beyond the oil's laws
                return None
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

    below, above = -math.inf, math.inf  # the bracket: nearest solved g < 0 and g > 0 (or
    beyond = []  # a bath beyond the oil's laws, where no pad is solved: (T_b, error))

    def step(t_b):
        """g(T_b), or None beyond the oil's laws (then the bracket's upper end)."""
        nonlocal below, above
        g = at_supply() if t_b == t_s else excess(t_b)
        if g is None or g > 0.0:
            above = min(above, t_b)
        elif g < 0.0:
            below = max(below, t_b)
        return g

    def boiled_off():
        """The root at or beyond the oil's laws: the film's heat would boil the bath off."""
        t_b, error = min(beyond, key=lambda item: item[0])
        return FilmClosureError(
            "supply_flow_m3_s", supply.flow_m3_s, None,
            f"the flooded housing's supply is too small for this pad: its balance asks a "
            f"bath above {below:.4g} K, and at {t_b:.4g} K the oil is beyond its property laws "
            f"({error})")

    if solve_with_bath is not None and history is not None:
        if history.has_roots:  # from the run's films: their root and slope
            t_start = max(history.predicted_root_K(film_m, t_s), t_s)
            s_est = history.balance_slope_W_K(film_m) or slope
            start = history.warm_start(film_m, t_start, initial_guess)
        else:  # a run's first film: from T_s, the slope from its field (HousingBalance.couple)
            t_start, s_est, start = t_s, None, initial_guess
        balance = HousingBalance(t_s, rho_cp, q_side, n_pads, supply.housing_heat_loss_W, s_est,
                                 lubricant)
        try:
            sol = solve_with_bath(t_start, start, balance)
        except (ConvergenceError, FilmClosureError, InputError):
            sol = None  # the secant below decides (and raises what it finds)
        if (sol is not None and sol.inlet_temperature_K > t_s
                and balance.converged(sol.inlet_temperature_K, sol.power_loss_W)):
            history.add(film_m, sol.inlet_temperature_K, balance.slope_W_K, sol)
            return dataclasses.replace(sol, supply_temperature_K=t_s)

    same_housing = (initial_guess is not None
                    and getattr(initial_guess, "supply_temperature_K", None) == t_s
                    and initial_guess.inlet_temperature_K > t_s)
    t0 = float(initial_guess.inlet_temperature_K) if same_housing else t_s
    first_slope = slope
    if history is not None:
        t0 = max(history.predicted_root_K(film_m, t0), t_s)
        first_slope = max(history.balance_slope_W_K(film_m) or slope, slope)
    g0 = step(t0)
    if g0 is None:  # a start beyond the oil's laws: from the supply temperature
        t0, g0 = t_s, step(t_s)
    t1, g1 = t0, g0
    if g0 != 0.0:
        # slope alone: past the root (g' >= slope); a neighbour's g': a Newton step
        t1 = max(t0 - g0 / first_slope, t_s)
        g1 = step(t1)
        for _ in range(MAX_BATH_ITERATIONS):
            if g1 is None:  # beyond the oil's laws: back into the bracket (below is solved)
                if above - below <= BATH_TEMPERATURE_TOLERANCE_K:
                    raise boiled_off()
                t1, g1 = 0.5 * (below + above), None
                g1 = step(t1)  # (t0, g0) stays the last solved bath
                continue
            if g1 == 0.0:
                break
            t2 = t1 - g1 * (t1 - t0) / (g1 - g0) if g1 != g0 else math.nan
            if not below < t2 < above:  # outside the bracket (or none yet)
                if beyond and above - below <= BATH_TEMPERATURE_TOLERANCE_K and t2 >= above:
                    raise boiled_off()  # the root beyond the bath the oil's laws refuse
                t2 = (0.5 * (below + above) if math.isfinite(below + above)
                      else max(t1 - g1 / slope, t_s))
            if abs(t2 - t1) <= BATH_TEMPERATURE_TOLERANCE_K:
                if beyond and g1 < 0.0 and t1 - g1 / slope >= above:
                    # the root lies within −g/(ρ c_p Q_s) above T_b (g' >= ρ c_p Q_s): past
                    # the bath the oil's laws refuse, it is not certified
                    raise boiled_off()
                break
            t0, g0, t1, g1 = t1, g1, t2, step(t2)
        else:
            if g1 is None:
                raise boiled_off()
            raise ConvergenceError("flooded housing's bath temperature", abs(g1) / slope,
                                   BATH_TEMPERATURE_TOLERANCE_K, MAX_BATH_ITERATIONS)
    sol = solved[t1]
    if history is not None:
        history.add(film_m, t1, (g1 - g0) / (t1 - t0) if t1 != t0 else None, sol)
    return dataclasses.replace(sol, supply_temperature_K=t_s)
