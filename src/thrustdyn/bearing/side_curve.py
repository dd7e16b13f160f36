"""One side's curve: the pad solutions at a set of pivot films, summed over the side's pads.

Per film h (free-tilt pad equilibrium, the pad layer's solve_pad_film):

- load W_side = N_pads·W_pad;
- squeeze damping at frozen tilt, c_frozen = −N_pads·∂W/∂(dh/dt) (the pad's exact linearisation
  ``squeeze_coefficient_N_s_m``, frozen tilt and temperature);
- squeeze damping with free massless pads, c_free = N_pads·c0 from the pad's 3x3 dynamic
  coefficients condensed onto the axial DOF (condensation.free_tilt_limit).

Pivot compliance (series): the side's collar position is s = h − δ(W_pad); the film's damping,
at its own thickness h, reaches the collar through the pivot spring: C·(dh/ds)² with
dh/ds = k_p/(k_p + k_film) (low-frequency limit of the series impedance).
"""

from __future__ import annotations

import math

import numpy as np

from thrustdyn.bearing.condensation import free_tilt_limit
from thrustdyn.bearing.curves import SideTable
from thrustdyn.errors import ConvergenceError, FilmClosureError


def solve_side_point(task) -> np.ndarray:
    """Pad outputs at one pivot film (picklable task of :func:`parallel_map`).

    Parameters
    ----------
    task : tuple
        (geometry, lubricant, film_m, speed_rad_s, inlet_temperature_K, options, with_free,
        supply), see :func:`side_tasks`. With a supply (OilSupply) only a film the supply keeps
        flooded is solved here (flooded demand <= the oil reaching the pad); a starved film gives
        a NaN row, its side branch being traced load-driven by :func:`starved_branch`.

    Returns
    -------
    numpy.ndarray
        [W_pad [N], c_frozen_pad [N·s/m], c_free_pad [N·s/m], h_min [m], p_max [Pa], T_max [K],
        Re_max [-]] (Re_max: the largest local Reynolds number ρΩrh/μ on the pad);
        c_frozen = −∂W/∂(dh/dt) at frozen tilt, c_free the free-tilt limit c0 of the pad's 3×3
        coefficients (c_frozen when ``with_free`` is False). A film the pad cannot carry
        (FilmClosureError) or where its solver does not converge (ConvergenceError) gives a row of
        NaN, which :func:`side_table_from_points` drops (the table is narrowed, never extrapolated
        over, and the film reported); any other error propagates.
    """
    geometry, lubricant, film, speed, temperature, options, with_free, supply = task
    return solve_side_run((geometry, lubricant, (film,), speed, temperature, options, with_free,
                           supply))[0, :7]


def point_row(geometry, lubricant, sol, options, with_free: bool) -> np.ndarray:
    """The row of :func:`solve_side_point` of one solved pad.

    Parameters
    ----------
    geometry : PadGeometry
        The pad.
    lubricant : Lubricant
        Its oil.
    sol : PadSolution
        The free-tilt equilibrium.
    options : PadSolverOptions
        Those of the solve.
    with_free : bool
        Also the free-tilt damping.

    Returns
    -------
    numpy.ndarray
        [W_pad, c_frozen_pad, c_free_pad, h_min, p_max, T_max, Re_max] (units as
        :func:`solve_side_point`).
    """
    from thrustdyn.pad import pad_dynamic_coefficients

    c_frozen = float(sol.squeeze_coefficient_N_s_m)  # = −∂W/∂(dh/dt) > 0
    if with_free:
        K, C = pad_dynamic_coefficients(geometry, lubricant, sol, options)
        c_free = free_tilt_limit(K, C)[1]
    else:
        c_free = c_frozen
    return np.array([sol.load_N, c_frozen, c_free, sol.h_min_m, sol.p_max_Pa, sol.T_max_K,
                     sol.Re_max])


def solve_side_run(task) -> np.ndarray:
    """Pad outputs along a run of neighbouring pivot films, each solve warm-started from the
    previous film's solution (picklable task of :func:`parallel_map`).

    The warm start carries the tilts, the temperature field and the cavitation set
    (``solve_pad_film(initial_guess=...)``); the converged solutions do not depend on it
    beyond the solver's tolerances. The films are solved from the one nearest the middle of
    the run's float outwards (towards thinner or thicker films), so each start is the
    neighbour already solved. With a supply, each film's flooded solution (the warm start of
    the next film) decides as in :func:`solve_side_point`: a NaN row where its demand exceeds
    the oil reaching the pad, the mass-conserving film where it has a cavity.

    Parameters
    ----------
    task : tuple
        (geometry, lubricant, films_m, speed_rad_s, inlet_temperature_K, options, with_free,
        supply[, branches]), films_m a tuple of neighbouring films [m] in the order to solve
        them (:func:`run_tasks`), supply an OilSupply or None (flooded). A flooded-housing
        supply solves every film flooded at its bath temperature (``pad/housing.py``), each
        film's bath solve started from the roots of the films before it
        (:class:`thrustdyn.pad.housing.BathHistory`).
        ``branches``: optional pairs (k, film) of films off the run, each warm-started from
        the solution the run carries on after its k-th film (that film's, or the last one
        solved before it) and not carried on (a float's edge film beside its lattice
        neighbour, ``bearing.compute.lattice_chains``).

    Returns
    -------
    numpy.ndarray
        (len(films_m) + len(branches), 9), in the order of ``films_m`` then of ``branches``:
        the 7 columns of
        :func:`solve_side_point` (a row of NaN where the pad cannot carry the film or its
        solver does not converge, or the supply starves it; the next film then starts from the
        last solved one), then the flooded solution's leading-edge demand
        ``flow_demand_m3_s`` [m³/s] and 1.0 if it has a cavity inside the film, else 0.0
        (``FLOODED_COLUMNS``; NaN where the flooded solve failed). From a flooded run and
        these two columns the rows of any supply follow without a solve wherever the film is
        starved or fed without a cavity (:func:`supplied_rows`).
    """
    from thrustdyn.pad import solve_pad_film
    from thrustdyn.pad.housing import BathHistory

    geometry, lubricant, films, speed, temperature, options, with_free, supply = task[:8]
    branches = task[8] if len(task) > 8 else ()
    run = dict(speed_rad_s=speed, inlet_temperature_K=temperature, options=options)
    # a flooded housing: every film full, at its bath temperature (no starved rows)
    bath = None if supply is None or supply.directed else supply
    supply = None if bath is not None else supply

    history = None if bath is None else BathHistory()  # the run's bath roots

    def solve(film, guess, row):
        """Fill ``row`` for one film from ``guess``; returns the flooded solution (the next
        film's warm start), or ``guess`` where the pad solver fails."""
        try:
            sol = solve_pad_film(geometry, lubricant, film_m=film, initial_guess=guess,
                                 supply=bath, bath_history=history, **run)
            guess = sol
            demand = (sol.flow_demand_m3_s if supply is None
                      else supply_demand_m3_s(geometry, sol, options, supply))
            row[7:] = demand, float(sol.cavitated.any())
            if supply is not None:
                if demand > supply.available_per_pad_m3_s(geometry.n_pads, options.carry_over):
                    return guess  # starved: the load-driven branch (starved_branch)
                if sol.cavitated.any():  # a cavity inside the film: the mass-conserving film
                    sol = solve_pad_film(geometry, lubricant, film_m=film, supply=supply,
                                         initial_guess=sol, **run)
                # else: supply >= demand without a cavity: the flooded solution is the supplied one
        except (FilmClosureError, ConvergenceError):
            return guess
        row[:7] = point_row(geometry, lubricant, sol, options, with_free)
        return guess

    rows = np.full((len(films) + len(branches), 9), np.nan)
    carried = []  # the warm start the run carries on after each film
    guess = None
    for k, film in enumerate(films):
        guess = solve(film, guess, rows[k])
        carried.append(guess)
    for b, (k, film) in enumerate(branches):
        solve(film, carried[k], rows[len(films) + b])
    return rows


def supply_demand_m3_s(geometry, sol, options, supply) -> float:
    """The oil a directed supply must bring to a pad for its flooded film ``sol`` to be fed.

    For the film-fraction inlet, the flooded film's leading-edge inflow (its demand); for the
    uniform-thickness inlet the supply whose layer floods every row
    (``FilmLinearisation.layer_demand_m3_s``): one row may starve while the pad as a whole
    draws less than arrives.

    Parameters
    ----------
    geometry : PadGeometry
        The pad.
    sol : PadSolution
        A flooded solution.
    options : PadSolverOptions
        Those of the solve.
    supply : OilSupply
        The directed supply.

    Returns
    -------
    float
        [m³/s] per pad.
    """
    if supply.inlet_layer != "uniform-thickness":
        return float(sol.flow_demand_m3_s)
    from thrustdyn.pad.perturbation import FilmLinearisation

    return FilmLinearisation.at_solution(geometry, sol, options).layer_demand_m3_s()


FLOODED_COLUMNS = ("flow_demand_pad_m3_s", "cavitated")
"""The two extra columns of :func:`solve_side_run` (flooded demand [m³/s], cavity flag)."""


def supplied_rows(flooded_rows: np.ndarray, available_m3_s: float) -> np.ndarray | None:
    """The rows a supplied run gives, from the flooded run of the same films (no solve).

    :func:`solve_side_run` with a supply solves every film flooded first (the same solutions
    and warm starts as the flooded run) and then keeps the flooded row where the demand is met
    without a cavity, a NaN row where the demand exceeds the oil reaching the pad (starved),
    and re-solves the mass-conserving film only where a met demand has a cavity inside.

    Parameters
    ----------
    flooded_rows : numpy.ndarray
        (n, 9) rows of a flooded :func:`solve_side_run`.
    available_m3_s : float
        Oil reaching one pad's leading edge, Q_supply/(1 − κ) [m³/s].

    Returns
    -------
    numpy.ndarray or None
        (n, 7) rows, or None if some fed film has a cavity (that side needs its supplied run).
    """
    demand, cavity = flooded_rows[:, 7], flooded_rows[:, 8]
    fed = demand <= available_m3_s  # False where the flooded solve failed (NaN)
    if np.any(fed & (cavity > 0)):
        return None
    return np.where(fed[:, None], flooded_rows[:, :7], np.nan)


def run_tasks(bearing, geometry, films_m, with_free: bool, n_runs: int) -> list:
    """Tasks of :func:`solve_side_run`: the films cut into n_runs runs of neighbours.

    Each run is ordered from its film nearest the middle of the table outwards, so that the
    warm starts go from the easier (thicker, lightly loaded) film to the harder one.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        Lubricant, operating point, pad options and oil supply.
    geometry : PadGeometry
        The side's pads.
    films_m : array_like
        Ascending pivot films [m].
    with_free : bool
        Also compute the free-tilt damping.
    n_runs : int
        Number of runs (>= 1; at most one per film).

    Returns
    -------
    tasks : list of tuple
    order : list of numpy.ndarray
        Per task, the indices into films_m of its films, in the task's order.
    """
    films = np.asarray(films_m, dtype=float)
    n_runs = max(1, min(int(n_runs), films.size))
    mid = 0.5 * (films[0] + films[-1])
    tasks, order = [], []
    for idx in np.array_split(np.arange(films.size), n_runs):
        if idx.size == 0:
            continue
        if abs(films[idx[-1]] - mid) < abs(films[idx[0]] - mid):
            idx = idx[::-1]  # start next to the middle
        order.append(idx)
        tasks.append((geometry, bearing.lubricant, tuple(float(h) for h in films[idx]),
                      bearing.speed_rad_s, bearing.inlet_temperature_K, bearing.pad_options,
                      with_free, bearing.oil_supply))
    return tasks, order


ONSET_FLOW_RTOL = 1e-9
"""Relative tolerance on the onset film of :func:`starvation_onset` (the flooded demand is
nearly proportional to the film, so the demand matches the supply to about the same)."""


FED_FILM_BISECTIONS = 12
"""Geometric bisections of :func:`fed_film_between` (a bracket of 2¹² in ln h)."""


def fed_film_between(bearing, geometry, film_lo_m: float, film_hi_m: float) -> float | None:
    """A film in (film_lo_m, film_hi_m) whose flooded pad the supply feeds, or None.

    For a side whose table has no fed film (the thinnest film too thin for the pad, the next
    already starved): a geometric bisection, a film whose flooded solve fails being too thin
    and one the supply does not feed too thick (``FED_FILM_BISECTIONS`` flooded solves at
    most). The film found and ``film_hi_m`` then bracket the onset of starvation
    (:func:`starvation_onset`).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        With the side's ``oil_supply`` (a side bearing).
    geometry : PadGeometry
        The side's pads.
    film_lo_m, film_hi_m : float
        Two neighbouring films of the table [m].

    Returns
    -------
    float or None
        The fed film [m].
    """
    from thrustdyn.pad import solve_pad_film

    o = bearing.pad_options
    q = bearing.oil_supply.available_per_pad_m3_s(geometry.n_pads, o.carry_over)
    lo, hi = film_lo_m, film_hi_m
    for _ in range(FED_FILM_BISECTIONS):
        mid = math.sqrt(lo * hi)
        try:
            sol = solve_pad_film(geometry, bearing.lubricant, film_m=mid,
                                 speed_rad_s=bearing.speed_rad_s,
                                 inlet_temperature_K=bearing.inlet_temperature_K, options=o)
        except (FilmClosureError, ConvergenceError):
            lo = mid
            continue
        if supply_demand_m3_s(geometry, sol, o, bearing.oil_supply) <= q:
            return mid
        hi = mid
    return None


def starvation_onset(bearing, geometry, film_lo_m: float, film_hi_m: float,
                     with_free: bool) -> tuple[float, np.ndarray]:
    """The onset of starvation of a supplied side: the film h* where the flooded demand equals
    the oil reaching each pad, Q_demand(h*) = Q_supply/(1 − κ) (pad/supply.py).

    The flooded free pad's leading-edge inflow grows with its film (Q ≈ Ω r B h_LE/2), so below
    h* the supply keeps the pad flooded and above it the inlet starves: W(h) has a kink there
    (the flooded branch's slope on one side, the starved branch's on the other). h* is the root
    of Q_demand(h) − Q_avail on [film_lo_m, film_hi_m] (Brent's method on flooded solves, each
    warm-started from the previous one), to ``ONSET_FLOW_RTOL`` in h.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        With the side's ``oil_supply`` (a side bearing).
    geometry : PadGeometry
        The side's pads.
    film_lo_m, film_hi_m : float
        A flooded film and a starved film [m] bracketing the onset (the thickest flooded and the
        thinnest starved film of the table).
    with_free : bool
        Also the free-tilt damping of the row.

    Returns
    -------
    film_m : float
        h* [m].
    row : numpy.ndarray
        The row of :func:`solve_side_point` at h* (the flooded solution, which is the supplied
        one there).

    Raises
    ------
    FilmClosureError, ConvergenceError
        If a flooded solve fails, or the films do not bracket the onset.
    """
    from scipy.optimize import brentq

    from thrustdyn.pad import solve_pad_film

    o = bearing.pad_options
    q_avail = bearing.oil_supply.available_per_pad_m3_s(geometry.n_pads, o.carry_over)
    run = dict(speed_rad_s=bearing.speed_rad_s, inlet_temperature_K=bearing.inlet_temperature_K,
               options=o)
    state = {"guess": None}

    def excess(film):
        sol = solve_pad_film(geometry, bearing.lubricant, film_m=film,
                             initial_guess=state["guess"], **run)
        state["guess"], state[film] = sol, sol
        return supply_demand_m3_s(geometry, sol, o, bearing.oil_supply) / q_avail - 1.0

    lo, hi = excess(film_lo_m), excess(film_hi_m)
    if not lo <= 0.0 < hi:
        raise FilmClosureError("flow_demand_m3_s", q_avail * (1.0 + hi), detail=(
            f"the films {film_lo_m!r} and {film_hi_m!r} m do not bracket the onset of "
            "starvation"))
    if lo == 0.0:
        film = film_lo_m
    else:
        film = brentq(excess, film_lo_m, film_hi_m, xtol=ONSET_FLOW_RTOL * film_lo_m,
                      rtol=4 * np.finfo(float).eps)
    sol = state.get(film)
    if sol is None:
        sol = solve_pad_film(geometry, bearing.lubricant, film_m=film,
                             initial_guess=state["guess"], **run)
    if sol.cavitated.any():  # as solve_side_run: a cavity inside, the mass-conserving film
        sol = solve_pad_film(geometry, bearing.lubricant, film_m=film,
                             supply=bearing.oil_supply, initial_guess=sol, **run)
    return float(film), point_row(geometry, bearing.lubricant, sol, o, with_free)


STARVED_LOAD_RATIO = 0.85
"""Load ratio of successive points of the starved branch (load-driven sweep)."""
STARVED_FIRST_STEPS = (0.25, 0.5)
"""The first load steps of the starved branch, as fractions of the full step 1 − r: the branch
bends most right after the onset of starvation, where its interpolant starts."""
# The end of a starved branch is located to pad.solver.STARVED_END_RTOL in load: between the
# last load with a starved equilibrium and the first without one, a geometric bisection in
# load; the last solved load is the branch's end node. Without it the end would be wherever
# the load sequence happened to stop (up to one step, 1 − STARVED_LOAD_RATIO = 15 % of the
# load, short of it), and the band edge, the jump and the face stiffness there would depend
# on the step (tests/bearing/test_starved_end.py).
STARVED_END_MERGE = 0.05
"""A located end within this fraction of a load step of the last step's node replaces it."""
STARVED_MIN_LOAD_FRACTION = 1e-3
"""The starved branch ends at this fraction of the load at the onset of starvation (a safeguard:
it ends sooner at its fold)."""


def starved_branch(bearing, geometry, film_m: float,
                   with_free: bool) -> tuple[np.ndarray, np.ndarray, bool]:
    """A side's starved branch W(h), traced load-driven beyond the thickest flooded film.

    Past the film where the flooded pad's demand exceeds the oil reaching it, the film-driven
    free pad has no equilibrium near the flooded one at larger films (continuation in the flow
    stops at a fold): the starved pad flattens, its meniscus moving towards the point where the
    wetted part's centre of pressure can still sit on the pivot, and its film rises towards
    the flat film the supply just fills, h_sat = 2Q_avail/(Ω r_m B) (exact for a sector pad,
    ``pad.cavitation.saturated_film_m``). The load-driven solve (warm-started along the
    branch) traces W(h) there: loads W_k = W_{k−1}·r_k, r_k = ``STARVED_LOAD_RATIO`` (the first
    steps shorter, ``STARVED_FIRST_STEPS``), from the load W_0 at ``film_m`` down to
    ``STARVED_MIN_LOAD_FRACTION``·W_0, until a load has no starved equilibrium
    (FilmClosureError, ConvergenceError) or the film stops growing; the end is then located in
    load to ``STARVED_END_RTOL`` by bisection between the last load solved and the first not
    (its last solved load is the end node, so the end does not depend on the load step). The
    squeeze damping of the free massless pad may change sign along the branch: that is a
    result (reported with a warning), not the branch's end.

    Where the branch ends (physics, README "Oil supply"): with the pivot at mid-radius the
    starved pad cannot flatten completely. The centre of pressure of a near-flat starved film
    lies outward of mid-radius (the Couette speed and the arc grow with r), so the pad keeps a
    radial tilt (roll ≈ 0.2-0.3 mrad on the rig's bearing #2) while its pitch vanishes; the
    leading-edge gap then varies along the radius and the oil layer, of one fill fraction
    over the edge, fills it (σ → 0) at a finite load: the branch ends there at a fold (its
    load-driven solve finds no equilibrium at lighter loads; continued in the tilt, the family
    turns back to heavier loads with a filled inlet). The end is not a smooth fold in W (the
    film still grows with falling load up to it), but the slope steepens close to it: bearing
    #1, 135 l/min per side, THD, per pad: dW/dh ≈ −6.5e8 N/m over the last 15 % of the load,
    −7.1e8 over the last 1.3 %, −1.14e9 over the last 0.25 % (bisected to 1e-4; whether this
    boundary layer is physical or the coupled solve's as σ → 0 is not settled; film-driven
    solves, a second method, show it too: bearing #2, 135 l/min per side, isothermal 9 × 13,
    local slopes 4.0e9 and 4.3e9 N/m per side at 2 % and 0.5 % of the end film below it,
    against end chords of 3.41-3.53e9 for load steps of 10-30 %; within 0.1 % of the end film
    a filled-inlet equilibrium carries nearly the end's load, so the branch ends where it
    meets a filled-inlet family). The tables
    locate the end to ``STARVED_END_RTOL`` in load, so the band edge and the jump do not depend
    on the load step; the face stiffness (the table's slope at the end node, a chord over the
    last step) still does, within about 4 % over steps of 10-20 %, and lies below the local
    slope of the last per mille. Bearing #2, 135 l/min per side,
    14000 rpm, 55 °C: the fold at about 6.5-7 kN per side (THD; 28 kN isothermal), at
    0.98 h_sat. With the pivot where the near-flat film's centre of pressure sits (58 % of the
    radial width there) pitch and roll vanish together and the branch runs to zero load at
    h_sat (tests/pad/test_starved_branch.py). The side's film ends at the fold: beyond it the
    pad carries no film (``SideTable.dry_beyond``) and the side's load jumps to zero.

    All of the above is the film-fraction inlet's (``OilSupply.inlet_layer``). With the
    uniform-thickness layer a row whose gap is wider than the layer starves on its own, the
    centre of pressure stays on the mid-radius pivot with a small roll, and the branch runs
    to zero load at h_sat (W falling linearly there): the loop reaches
    ``STARVED_MIN_LOAD_FRACTION`` of the onset's load, its last node, within about that
    fraction of h_sat − h_onset of h_sat; the jump in F at the film's end is that fraction of
    the onset's load (tests/bearing/test_inlet_layer_table.py). No node closer to h_sat: the
    tables interpolate ln W against ln s, which cannot follow W → 0 linearly, and a node at
    W ≈ 0 would make the end slope (a face's stiffness) a fraction of the true one.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        With its ``oil_supply``.
    geometry : PadGeometry
        The side's pads.
    film_m : float
        The thickest flooded pivot film [m] (start of the branch).
    with_free : bool
        Also the free-tilt damping.

    Returns
    -------
    films, rows : numpy.ndarray
        Ascending pivot films [m] (> film_m) and their rows (:func:`solve_side_point`); empty
        if no starved point exists.
    ends_at_fold : bool
        True when the branch ends because the film equilibrium does (no starved equilibrium
        at the next load, a film turning back, or the load nearly gone): the side carries no
        film beyond. False only if a solve returns a non-positive frozen-tilt squeeze damping
        (not a film: the table is not extended past it).
    """
    from thrustdyn.pad import solve_pad_film, solve_pad_load
    from thrustdyn.pad.supply import STARVED_END_RTOL

    o = bearing.pad_options
    # a converged point does not depend on the cap; a load past the branch's end fails sooner
    capped = o.model_copy(update={"max_coupling_iterations": min(o.max_coupling_iterations, 60)})
    run = dict(speed_rad_s=bearing.speed_rad_s, inlet_temperature_K=bearing.inlet_temperature_K,
               options=capped, supply=bearing.oil_supply)
    films, rows = [], []
    try:
        sol = solve_pad_film(geometry, bearing.lubricant, film_m=film_m, **run)
    except (FilmClosureError, ConvergenceError):
        return np.empty(0), np.empty((0, 7)), False
    w0, w, h = sol.load_N, sol.load_N, sol.film_pivot_m
    at_fold = True
    w_solved, bisect_to, end = w, None, None  # bisect_to: the first load without an equilibrium
    while True:
        if bisect_to is None:
            short = len(films) < len(STARVED_FIRST_STEPS)
            w = w_solved * (1.0 - STARVED_FIRST_STEPS[len(films)] * (1.0 - STARVED_LOAD_RATIO)
                            if short else STARVED_LOAD_RATIO)
            if w < STARVED_MIN_LOAD_FRACTION * w0:
                break
        else:
            if w_solved / bisect_to <= 1.0 + STARVED_END_RTOL:
                break
            w = float(np.sqrt(w_solved * bisect_to))
        try:
            trial = solve_pad_load(geometry, bearing.lubricant, load_N=w, initial_guess=sol,
                                   **run)
            ok = trial.film_pivot_m > h * (1.0 + 1e-9)
        except (FilmClosureError, ConvergenceError):
            ok = False
        if not ok:
            if not films:
                break
            bisect_to = w  # locate the end between the last solved load and this one
            continue
        row = point_row(geometry, bearing.lubricant, trial, o, with_free)
        if not row[1] > 0.0:  # a squeeze film has positive frozen-tilt damping: a bad solve
            if bisect_to is None:
                at_fold = False
                break
            bisect_to = w
            continue
        # the free massless pad's damping may turn negative here: a result, the branch goes on
        sol, w_solved = trial, w
        if bisect_to is None:
            h = sol.film_pivot_m
            films.append(h)
            rows.append(row)
        else:
            end = (sol.film_pivot_m, row)  # only the located end becomes a node
    if end is not None:
        # an end closer to the last step's node than a fraction of a step replaces that node
        # (two nearly coincident nodes would make the end slope a difference of solver noise)
        w_last = float(rows[-1][0])
        if w_last / float(end[1][0]) - 1.0 < STARVED_END_MERGE * (1.0 / STARVED_LOAD_RATIO - 1.0):
            films.pop()
            rows.pop()
        films.append(end[0])
        rows.append(end[1])
    return np.asarray(films), np.asarray(rows).reshape(-1, 7), at_fold


def starved_side_branch(task) -> tuple[np.ndarray, np.ndarray, bool, bool]:
    """A supplied side's onset of starvation and starved branch (picklable task of
    :func:`parallel_map`).

    Parameters
    ----------
    task : tuple
        (side bearing, geometry, film_lo_m, film_hi_m, with_free): the thickest flooded and the
        thinnest starved film of the side's grid [m] (:func:`starvation_onset`).

    Returns
    -------
    films : numpy.ndarray
        Ascending films [m]: the onset h* first, then the branch (:func:`starved_branch` from
        h*); without an onset (its flooded solves failed) the branch from film_lo_m.
    rows : numpy.ndarray
        Their rows (:func:`solve_side_point`).
    has_onset : bool
        True if films[0] is the onset.
    ends_at_fold : bool
        The branch's end is the end of the side's film (:func:`starved_branch`).
    """
    bearing, geometry, film_lo, film_hi, with_free = task
    try:
        onset, onset_row = starvation_onset(bearing, geometry, film_lo, film_hi, with_free)
    except (FilmClosureError, ConvergenceError):
        films, rows, at_fold = starved_branch(bearing, geometry, film_lo, with_free)
        return films, rows, False, at_fold
    films, rows, at_fold = starved_branch(bearing, geometry, onset, with_free)
    return (np.concatenate([[onset], films]), np.concatenate([onset_row[None, :], rows]), True,
            at_fold)


def solved_run(films: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The longest run of consecutive solved films around the middle film (the first at or
    above the middle of the films' range, mid-float for a table of the float's films).

    Parameters
    ----------
    films : numpy.ndarray
        Ascending films [m].
    points : numpy.ndarray
        Rows of :func:`solve_side_point`, NaN where unsolved.

    Returns
    -------
    films, points : numpy.ndarray
        The run.

    Raises
    ------
    FilmClosureError
        If the middle film is unsolved, or fewer than 4 films are solved in a row.
    """
    ok = np.all(np.isfinite(points), axis=1)
    # the film at mid-float (a geometric film lattice crowds the thin end: not films.size // 2)
    mid = min(int(np.searchsorted(films, 0.5 * (films[0] + films[-1]))), films.size - 1)
    if not ok[mid]:
        raise FilmClosureError("film_m", float(films[mid]), detail=(
            "the pad solver failed at the middle of the float (film closure or no convergence)"))
    lo = mid
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    hi = mid
    while hi < films.size - 1 and ok[hi + 1]:
        hi += 1
    if hi - lo + 1 < 4:
        raise FilmClosureError("film_m", float(films[mid]), detail="fewer than 4 solved films")
    return films[lo:hi + 1], points[lo:hi + 1]


def side_tasks(bearing, geometry, films_m, with_free: bool) -> list:
    """Tasks of :func:`solve_side_point` for one side at the given films.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        Lubricant, operating point and pad options.
    geometry : PadGeometry
        The side's pads.
    films_m : array_like
        Pivot films [m].
    with_free : bool
        Also compute the free-tilt damping.

    Returns
    -------
    list of tuple
    """
    return [(geometry, bearing.lubricant, float(h), bearing.speed_rad_s,
             bearing.inlet_temperature_K, bearing.pad_options, with_free, bearing.oil_supply)
            for h in films_m]


def _log_slope(films: np.ndarray, w: np.ndarray, kink_film_m) -> np.ndarray:
    """d(log W)/d(log h) by second-order differences, one-sided at a kink (each piece alone)."""
    at = np.flatnonzero(films == kink_film_m) if kink_film_m is not None else np.empty(0, int)
    if at.size != 1 or not 1 < at[0] < films.size - 2:  # no kink, or a piece too short
        return np.gradient(np.log(w), np.log(films), edge_order=2)
    k = int(at[0])
    lo = np.gradient(np.log(w[:k + 1]), np.log(films[:k + 1]), edge_order=2)
    hi = np.gradient(np.log(w[k:]), np.log(films[k:]), edge_order=2)
    return np.concatenate([lo, hi[1:]])  # at the kink: the starved side's (as the interpolant)


def side_table_from_points(geometry, films_m, points: np.ndarray, pivot=None,
                           tilt_mode: str = "free", onset_film_m: float | None = None,
                           dry_beyond: bool = False) -> SideTable:
    """SideTable from the stacked outputs of :func:`solve_side_point` at ascending films.

    Loads and dampings are summed over the side's N pads. With a compliant pivot the side's
    position is s = h − δ(W_pad) and the damping is seen as C·(dh/ds)², dh/ds = k_p/(k_p + k_f),
    k_f = −dW/dh from the table's log-log slope.

    Parameters
    ----------
    geometry : PadGeometry
        The side's pads.
    films_m : array_like
        Ascending pivot films [m].
    points : numpy.ndarray
        (n_films, 7) rows of :func:`solve_side_point` (6 columns: no Re_max).
    pivot : PivotModel, optional
        Pivot compliance (None: rigid).
    tilt_mode : {"free", "frozen"}
        Damping the table carries.
    onset_film_m : float, optional
        The film of ``films_m`` at the onset of starvation (:func:`starvation_onset`): the
        table's kink, where its interpolants are joined (``SideTable.onset_position_m``) and the
        film stiffness of the pivot correction is differenced one-sidedly. None: no kink.
    dry_beyond : bool
        The side carries no film beyond the table's last film (``SideTable.dry_beyond``).

    Returns
    -------
    SideTable

    Raises
    ------
    FilmClosureError
        If too few films are solved, or the pivots deflect more than the films.
    """
    films = np.asarray(films_m, dtype=float)
    points = np.asarray(points, dtype=float)
    n = geometry.n_pads
    films, points = solved_run(films, points)
    w_pad = points[:, 0]
    position = films.copy()
    damping_factor = np.ones_like(films)
    if pivot is not None:
        position = films - np.asarray(pivot.deflection_m(w_pad), dtype=float)
        # Film and pivot in series carry the same load: dh/ds = k_p/(k_p + k_f), and the squeeze
        # force seen at the collar is, to first order in ω, C·(dh/ds)² (low-frequency limit of
        # the series impedance k_p·(k_f + iωC)/(k_p + k_f + iωC)).
        # k_f = −dW/dh from the log-log slope: nearly constant along a film curve (exactly −2
        # for an isoviscous free-tilt pad), so the finite difference is accurate on the table
        k_film = -w_pad / films * _log_slope(films, w_pad, onset_film_m)
        k_pivot = np.asarray(pivot.stiffness_N_m(w_pad), dtype=float)
        with np.errstate(invalid="ignore"):
            damping_factor = np.where(np.isinf(k_pivot), 1.0, k_pivot / (k_pivot + k_film)) ** 2
    keep = position > 0
    if np.count_nonzero(keep) < 4:
        raise FilmClosureError("pivot deflection", float(np.max(films - position)),
                               detail="the pivots deflect more than the films over the table")
    onset_position = None
    if onset_film_m is not None:
        at = np.flatnonzero(films[keep] == onset_film_m)
        if at.size == 1 and 0 < at[0] < np.count_nonzero(keep) - 1:  # an inner node: a kink
            onset_position = float(position[keep][at[0]])
    table = SideTable(
        position_m=position[keep], film_m=films[keep], load_N=n * w_pad[keep],
        damping_N_s_m=n * points[keep, 1] * damping_factor[keep],
        damping_frozen_N_s_m=n * points[keep, 1] * damping_factor[keep],
        damping_free_N_s_m=n * points[keep, 2] * damping_factor[keep], h_min_m=points[keep, 3],
        p_max_Pa=points[keep, 4], T_max_K=points[keep, 5], n_pads=n,
        Re_max=points[keep, 6] if points.shape[1] > 6 else None,
        onset_position_m=onset_position, dry_beyond=bool(dry_beyond),
    )
    return table.with_damping(tilt_mode)
