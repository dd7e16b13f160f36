"""Static state of every pad of a double-sided bearing at a net thrust, and its film coefficients.

The collar carries the static thrust L = load_N (> 0: carried by the direct side, as in
``bearing.equilibrium``). With the films at the pivots h_d (direct) and h_r (reverse), the pad
loads W_d(h_d), W_r(h_r) (free-tilt THD equilibria of the pad layer) and per-pad pivot
deflections δ(W) (``bearing.pivot``; the pad retreats from the collar), the two conditions

    (h_d − δ_d(W_d)) + (h_r − δ_r(W_r)) = cl,        N_d·W_d − N_r·W_r = L

fix (h_d, h_r); they are solved by Newton with the frozen-temperature free-tilt stiffness
k0 = −dW/dh of each pad (``bearing.condensation.free_tilt_limit``) as the first derivative
and the secant slope of each side's THD load afterwards (the residuals, not the derivative,
decide convergence). Started from the bearing's curves (``initial=BearingCurves``), the films
of ``equilibrium_position`` and the tables' THD slopes take the place of the first guess and
of k0: the tables' log-log interpolation is usually within the tolerances already, so the
first pad solves converge (one Newton iteration). A pad's free-tilt equilibrium at a given film
need not be unique (a starved pad near the film its supply saturates also has a nearly flat
equilibrium, unstable in tilt); a converged state whose pads are not stable in tilt
(:func:`tilt_stable`) is re-solved once with those sides' pad solves started cold, which
finds the ordinary branch.

At the solved state each side's pads get the 3×3 restoring coefficients of the pad layer
(``pad_dynamic_coefficients``: δQ = −K·δq − C·δq̇, Q = (W, M_pitch, M_roll),
q = (h_p, pitch, roll), viscosity frozen at the settled THD temperature field). Optionally
(``thermal_perturbation=True``) K is replaced by the quasi-static THD stiffness: centred
differences of frozen-tilt solves whose temperature field re-settles at each perturbed film
(C stays at frozen temperature); it bounds the frozen-temperature assumption.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from thrustdyn.bearing.condensation import free_tilt_limit
from thrustdyn.bearing.pivot import RigidPivot, make_pivot
from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.pad import PadGeometry, PadSolution, pad_dynamic_coefficients, pad_grid, solve_pad_film

SIDES = ("direct", "reverse")


@dataclasses.dataclass(frozen=True, eq=False)
class SideState:
    """One side of the bearing at the static state: every pad alike (SI units).

    K, C: restoring film coefficients of one pad, rows (W [N], M_pitch, M_roll [N·m]),
    columns (h_p [m], pitch, roll [rad]); pivot_stiffness_N_m: tangent stiffness of one pad's
    pivot at its load (inf: rigid).

    Attributes
    ----------
    side : str
        'direct' or 'reverse'.
    geometry : PadGeometry
        The side's pads.
    film_m : float
        Film at the pivot [m].
    pad_load_N : float
        Load of one pad [N].
    pivot_deflection_m : float
        Pivot deflection at that load [m].
    pivot_stiffness_N_m : float
        Tangent pivot stiffness [N/m] (inf: rigid).
    K : numpy.ndarray
        Restoring film stiffness of one pad (3×3) [N/m, N/rad, N·m/m, N·m/rad].
    C : numpy.ndarray
        Restoring film damping of one pad (3×3) [N·s/m, N·s/rad, N·m·s/m, N·m·s/rad].
    solution : PadSolution
        The pad film solution.
    load_slope_N_m : float
        −dW/dh of one pad used by the last Newton step [N/m].
    """

    side: str
    geometry: PadGeometry
    film_m: float
    pad_load_N: float
    pivot_deflection_m: float
    pivot_stiffness_N_m: float
    K: np.ndarray
    C: np.ndarray
    solution: PadSolution
    load_slope_N_m: float
    """−dW/dh of one pad used by the last Newton step (THD secant, else frozen free tilt)."""

    @property
    def n_pads(self) -> int:
        return self.geometry.n_pads

    @property
    def sign(self) -> float:
        """dh/dx of this side's films: +1 direct (film x), −1 reverse (film cl − x)."""
        return 1.0 if self.side == "direct" else -1.0


@dataclasses.dataclass(frozen=True, eq=False)
class OperatingPoint:
    """The collar position x_m [m] carrying load_N [N] and the state of both sides' pads.

    Attributes
    ----------
    x_m : float
        Collar position from the direct side [m].
    load_N : float
        Net static thrust [N].
    clearance_m : float
        Total axial float cl [m].
    direct, reverse : SideState or None
        The two sides; None for a side that carries no film (a directed supply's side dry
        beyond the end of its starved branch: :func:`face_operating_point`).
    thermal_perturbation : bool
        K is the quasi-static THD stiffness (else frozen temperature).
    newton_iterations : int
        Iterations of the equilibrium solve.
    """

    x_m: float
    load_N: float
    clearance_m: float
    direct: SideState | None
    reverse: SideState | None
    thermal_perturbation: bool
    newton_iterations: int

    @property
    def sides(self) -> tuple[SideState, ...]:
        """The sides that carry a film (both, or the loaded one beside a dry side)."""
        return tuple(s for s in (self.direct, self.reverse) if s is not None)

    @property
    def dry_side(self) -> str | None:
        """The side without a film ("direct" or "reverse"), or None."""
        return next((side for side, s in zip(SIDES, (self.direct, self.reverse)) if s is None),
                    None)


def check_pad_geometry(geometry: PadGeometry, side: str) -> None:
    """InputError if the pivot lies outside the pad (0 < θ_p/β < 1, 0 < radial fraction < 1).

    Parameters
    ----------
    geometry : PadGeometry
        The pads (pivot_offset θ_p/β [-], pivot_radial_fraction [-]).
    side : str
        Side name used in the error's field.

    Raises
    ------
    InputError
        Unless both fractions are finite and in (0, 1).
    """
    for name in ("pivot_offset", "pivot_radial_fraction"):
        value = getattr(geometry, name)
        if not (math.isfinite(value) and 0.0 < value < 1.0):
            raise InputError(f"{side}.{name}", value, "the pivot must lie inside the pad (0 < value < 1)")


def effective_pivot(bearing, pivot):
    """The pivot model used: the argument, else the bearing's, else rigid.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing (its ``pivot``).
    pivot : PivotModel, dict or None
        Override: a pivot model, or a table for :func:`thrustdyn.bearing.pivot.make_pivot`.

    Returns
    -------
    PivotModel
        With ``deflection_m`` [m] and ``stiffness_N_m`` [N/m] of the pad load [N].

    Raises
    ------
    InputError
        For an object without a ``stiffness_N_m`` method.
    """
    chosen = pivot if pivot is not None else bearing.pivot
    if chosen is None:
        return RigidPivot()
    if isinstance(chosen, dict):
        return make_pivot(chosen)
    if not callable(getattr(chosen, "stiffness_N_m", None)):
        raise InputError("pivot", type(chosen).__name__,
                         "a pivot model needs deflection_m and stiffness_N_m methods")
    return chosen


def _solve_side(bearing, geometry, film_m, guess):
    return solve_pad_film(geometry, bearing.lubricant, film_m=film_m,
                          speed_rad_s=bearing.speed_rad_s,
                          inlet_temperature_K=bearing.inlet_temperature_K,
                          options=bearing.pad_options, initial_guess=guess,
                          supply=bearing.oil_supply)


def thermal_stiffness(bearing, geometry, solution: PadSolution, relative_step: float = 1e-4) -> np.ndarray:
    """Quasi-static THD restoring stiffness K_T = −∂Q/∂q [3×3] of one pad.

    Centred differences of frozen-tilt solves of the pad layer at q ± Δq_j, each with its own
    settled THD temperature field (the film's thermal response taken as instantaneous, the
    opposite bound to the frozen-temperature K). Steps: relative_step·h_p for the film and
    relative_step·h_p/R_o for the tilts:

        K_T[:, j] = −(Q(q + Δq_j) − Q(q − Δq_j)) / (2Δq_j),   Q = ∫ p·(1, arm_pitch, arm_roll) dA.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing (lubricant, speed, inlet temperature, pad options).
    geometry : PadGeometry
        The pad.
    solution : PadSolution
        The pad's static solution q = (h_p [m], pitch, roll [rad]).
    relative_step : float, optional
        Relative finite-difference step [-].

    Returns
    -------
    numpy.ndarray
        K_T (3×3): rows (W [N], M_pitch, M_roll [N·m]), columns (h_p [m], pitch, roll [rad]).
    """
    grid = pad_grid(geometry, bearing.pad_options)
    arms = (np.ones(grid.shape), grid.pitch_arm_m, grid.roll_arm_m)
    q0 = np.array([solution.film_pivot_m, solution.pitch_rad, solution.roll_rad])
    steps = relative_step * solution.film_pivot_m * np.array(
        [1.0, 1.0 / geometry.outer_radius_m, 1.0 / geometry.outer_radius_m])

    def forces(q):
        sol = solve_pad_film(geometry, bearing.lubricant, film_m=q[0], tilt=(q[1], q[2]),
                             speed_rad_s=bearing.speed_rad_s,
                             inlet_temperature_K=bearing.inlet_temperature_K,
                             options=bearing.pad_options, initial_guess=solution,
                             supply=bearing.oil_supply)
        return np.array([grid.integrate(sol.pressure_Pa * arm) for arm in arms])

    K = np.empty((3, 3))
    for j in range(3):
        dq = np.zeros(3)
        dq[j] = steps[j]
        K[:, j] = -(forces(q0 + dq) - forces(q0 - dq)) / (2.0 * steps[j])
    return K


def tilt_stable(K) -> bool:
    """Whether a pad's free-tilt equilibrium is statically stable in tilt, the film held.

    With the pivot film held, the tilts q_t = (pitch, roll) obey J·q̈_t + K_tt·q_t = 0 to
    first order (damping aside), K_tt the tilt block of the pad's restoring stiffness; the
    equilibrium diverges (a real positive root) unless every eigenvalue of K_tt has a positive
    real part. A free-tilt pad equilibrium failing this is not the state the pads sit in: any
    tilt disturbance carries them away from it.

    Parameters
    ----------
    K : numpy.ndarray
        Restoring stiffness of one pad (3×3), rows (W, M_pitch, M_roll), columns
        (h_p [m], pitch, roll [rad]).

    Returns
    -------
    bool
        True if every eigenvalue of K[1:, 1:] [N·m/rad] has a positive real part.
    """
    return bool(np.all(np.linalg.eigvals(np.asarray(K, float)[1:, 1:]).real > 0.0))


def _newton_step(films, residual, slope, kp, n) -> np.ndarray:
    """Step of (h_d, h_r) for the residuals (gap [m], net thrust [N]) with pad slopes
    k = −dW/dh and pivot stiffnesses k_p: d(h − δ)/dh = 1 + k/k_p, d(N_d W_d − N_r W_r)/dh.
    Capped at half of each film."""
    with np.errstate(divide="ignore"):
        compliance = np.where(np.isinf(kp), 0.0, slope / kp)
    jac = np.array([[1.0 + compliance[0], 1.0 + compliance[1]],
                    [-n[0] * slope[0], n[1] * slope[1]]])
    step = np.linalg.solve(jac, -residual)
    limit = float(np.max(np.abs(step) / (0.5 * films)))
    return step / limit if limit > 1.0 else step


def _start_from_curves(curves, bearing, load: float, n) -> tuple[np.ndarray, np.ndarray]:
    """Films (h_d, h_r) [m] and per-pad THD load slopes −dW/dh [N/m] of both sides at the
    net thrust ``load`` from the bearing's tabulated curves (``equilibrium_position``; the
    slope −(dW/ds)/(dh/ds)/N_pads of each side's log-log table)."""
    from thrustdyn.bearing import equilibrium_position

    cl = bearing.clearance_m
    if not (callable(getattr(curves, "force", None)) and hasattr(curves, "direct")):
        raise InputError("initial", type(curves).__name__,
                         "must be an OperatingPoint or the bearing's BearingCurves")
    if abs(curves.clearance_m - cl) > 1e-9 * cl:
        raise InputError("initial", curves.clearance_m,
                         f"curves of another clearance (the bearing's is {cl!r} m)")
    eq = equilibrium_position(curves, load)
    films = np.array([eq.direct_film_m, eq.reverse_film_m])
    slopes = []
    for table, position, pads in ((curves.direct, eq.x_m, n[0]),
                                  (curves.reverse, cl - eq.x_m, n[1])):
        _, dw_ds = table.load_curve(position)
        _, dh_ds = table.film_curve(position)
        slopes.append(-float(dw_ds) / float(dh_ds) / pads)
    return films, np.array(slopes)


def solve_operating_point(bearing, *, load_N: float = 0.0, pivot=None,
                          thermal_perturbation: bool = False, initial=None,
                          max_iterations: int = 60) -> OperatingPoint:
    """Films, pad loads and film coefficients of both sides at the net thrust load_N [N].

    Parameters
    ----------
    bearing : DoubleSidedBearing
    load_N : float
        Net static thrust [N]; > 0 is carried by the direct side.
    pivot : pivot model or dict, optional
        Overrides ``bearing.pivot`` (RigidPivot, LinearPivot, HertzPivot of ``bearing.pivot``).
    thermal_perturbation : bool
        K from quasi-static THD differences (:func:`thermal_stiffness`) instead of frozen
        temperature.
    initial : OperatingPoint, BearingCurves or (BearingCurves, OperatingPoint), optional
        Warm start; the converged result does not depend on it (within the Newton
        tolerances: gap 1e-10·cl, net thrust 1e-7 of the larger side load).
        An OperatingPoint of a neighbouring point (same bearing layout and grid): its films,
        pad solutions and load slopes give the first Newton step (a first-order predictor). The bearing's
        BearingCurves (``bearing.compute_curves``, same clearance, best with the same pivot):
        ``equilibrium_position(curves, load_N)`` gives both sides' films and the tables'
        THD slopes the first Newton derivative, so one or two steps remain. A pair (curves,
        neighbouring point): the films and slopes of the curves, the first pad solves
        warm-started from the neighbour's pad solutions (cold otherwise).
    max_iterations : int
        Newton iterations (pad solves of both sides) before a ConvergenceError; >= 1.

    Returns
    -------
    OperatingPoint

    Raises
    ------
    InputError, FilmClosureError (the load needs a film the pads cannot carry),
    ConvergenceError.
    """
    load = float(load_N)
    if not math.isfinite(load):
        raise InputError("load_N", load_N, "must be finite")
    if max_iterations < 1:
        raise InputError("max_iterations", max_iterations, "must be >= 1")
    model = effective_pivot(bearing, pivot)
    geometries = (bearing.direct, bearing.reverse_geometry)
    for side, geometry in zip(SIDES, geometries):
        check_pad_geometry(geometry, side)
    cl = bearing.clearance_m
    n = np.array([g.n_pads for g in geometries], dtype=float)
    films = np.array([0.5 * cl, 0.5 * cl])
    sols = [None, None]
    previous = None
    start_slopes = None  # THD slopes of the curves, used until a secant exists
    identical = bearing.identical_sides
    symmetric = identical and load == 0.0  # h_d = h_r = cl/2 exactly: one solve
    neighbour = None
    if isinstance(initial, tuple):  # (curves, neighbouring point)
        initial, neighbour = initial
    if isinstance(initial, OperatingPoint):
        old = initial.sides
        sols = [s.solution for s in old]
        films = np.array([s.film_m for s in old])
        w = np.array([s.pad_load_N for s in old])
        delta = np.array([float(np.asarray(model.deflection_m(x))) for x in w])
        kp = np.array([float(np.asarray(model.stiffness_N_m(x))) for x in w])
        r = np.array([np.sum(films - delta) - cl, n[0] * w[0] - n[1] * w[1] - load])
        films = films + _newton_step(films, r, np.array([s.load_slope_N_m for s in old]), kp, n)
    elif initial is not None:
        curve_films, start_slopes = _start_from_curves(initial, bearing, load, n)
        if not (symmetric and isinstance(model, RigidPivot)):
            films = curve_films
        if isinstance(neighbour, OperatingPoint):  # its pads: the first solves' warm starts
            sols = [s.solution for s in neighbour.sides]
    coefficients = None
    k0 = start_slopes
    cold = (False, False)  # sides solved without warm start (after a tilt-unstable state)
    iteration = 0
    while True:
        iteration += 1
        if identical and load == 0.0 and films[0] == films[1]:
            sol = _solve_side(bearing.side_bearing("direct"), geometries[0], films[0],
                              None if cold[0] else sols[0])
            sols = [sol, sol]
        else:
            sols = [_solve_side(bearing.side_bearing(side), g, h, None if c else s)
                    for side, g, h, s, c in zip(SIDES, geometries, films, sols, cold)]
        w = np.array([s.load_N for s in sols])
        delta = np.array([float(np.asarray(model.deflection_m(x))) for x in w])
        kp = np.array([float(np.asarray(model.stiffness_N_m(x))) for x in w])
        r = np.array([np.sum(films - delta) - cl, n[0] * w[0] - n[1] * w[1] - load])
        scale = max(n[0] * w[0], n[1] * w[1], 1.0)
        converged = abs(r[0]) <= 1e-10 * cl and abs(r[1]) <= 1e-7 * scale
        if converged or (previous is None and start_slopes is None):
            coefficients = [pad_dynamic_coefficients(g, bearing.lubricant, s, bearing.pad_options)
                            for g, s in zip(geometries, sols)]
        if previous is not None:  # secant slope of the THD curves once two iterates exist
            dh, dw = films - previous[0], w - previous[1]
            with np.errstate(divide="ignore", invalid="ignore"):
                secant = -dw / dh
            base = start_slopes if start_slopes is not None else k0
            k0 = np.where((np.abs(dh) > 1e-9 * films) & (secant > 0), secant, base)
        elif start_slopes is not None:
            k0 = start_slopes
        else:
            k0 = np.array([free_tilt_limit(K, C)[0] for K, C in coefficients])
        previous = (films.copy(), w.copy())
        if converged:
            unstable = tuple(not tilt_stable(K) for K, _ in coefficients)
            if any(unstable) and not any(cold):
                # a warm-started pad solve can jump to another free-tilt equilibrium of the
                # same film (a nearly flat pad, unstable in tilt); re-solve those sides cold
                cold, previous = unstable, None
                continue
            break
        if iteration >= max_iterations:
            raise ConvergenceError("pad stability operating point", float(abs(r[1]) / scale),
                                   1e-7, max_iterations, "net thrust residual / side load")
        films = films + _newton_step(films, r, k0, kp, n)
    states = []
    for side, geometry, h, sol, (K, C), d, k, slope in zip(SIDES, geometries, films, sols,
                                                          coefficients, delta, kp, k0):
        if thermal_perturbation:
            K = thermal_stiffness(bearing.side_bearing(side), geometry, sol)
        states.append(SideState(side=side, geometry=geometry, film_m=float(h),
                                pad_load_N=float(sol.load_N), pivot_deflection_m=float(d),
                                pivot_stiffness_N_m=float(k), K=np.asarray(K, float),
                                C=np.asarray(C, float), solution=sol,
                                load_slope_N_m=float(slope)))
    x = states[0].film_m - states[0].pivot_deflection_m
    return OperatingPoint(x_m=float(x), load_N=load, clearance_m=cl, direct=states[0],
                          reverse=states[1], thermal_perturbation=bool(thermal_perturbation),
                          newton_iterations=iteration)


def _side_state_on_branch(bearing, side, geometry, table, thrust_N, model,
                          thermal_perturbation):
    """One side's pads carrying max(thrust, W_e), W_e its table's last load, on the table's
    own starved branch: the pad solved at the film of the table's onset node (the last
    flooded one; the first node without an onset), then load-driven at each later node's
    load, each warm-started from the one before (the path the table's branch was built on,
    so its end is reached as it was), and at the thrust itself when it lies inside the
    branch; its pivot and its 3×3 film coefficients (frozen temperature, or quasi-static
    THD)."""
    from thrustdyn.pad import solve_pad_film, solve_pad_load

    one = bearing.side_bearing(side)
    run = dict(speed_rad_s=one.speed_rad_s, inlet_temperature_K=one.inlet_temperature_K,
               options=one.pad_options, supply=one.oil_supply)
    n = geometry.n_pads
    p = table.position_m
    first = 0 if table.onset_position_m is None else int(np.argmin(np.abs(p - table.onset_position_m)))
    sol = solve_pad_film(geometry, bearing.lubricant, film_m=float(table.film_m[first]), **run)
    for load in table.load_N[first + 1:]:
        target = max(float(load), thrust_N)
        sol = solve_pad_load(geometry, bearing.lubricant, load_N=target / n, initial_guess=sol,
                             **run)
        if target > load:
            break
    K, C = pad_dynamic_coefficients(geometry, bearing.lubricant, sol, bearing.pad_options)
    if thermal_perturbation:
        K = thermal_stiffness(one, geometry, sol)
    w = float(sol.load_N)
    return sol, np.asarray(K, float), np.asarray(C, float), w, \
        float(np.asarray(model.deflection_m(w))), float(np.asarray(model.stiffness_N_m(w)))


def face_operating_point(bearing, side: str, curves, *, load_N: float = 0.0, pivot=None,
                         thermal_perturbation: bool = False) -> OperatingPoint:
    """The collar on one face of a dead band: ``side`` carries the thrust, the other side dry.

    A directed supply's side carries a film only up to the end of its starved branch (its
    table's last node, ``SideTable.dry_beyond``); beyond it the side has no film, no load and
    no squeeze damping (``bearing.curves``). With a dead band (``curves.dead_band_m``) a
    thrust L ≥ 0 towards ``side`` (L = load_N for the direct side, −load_N for the reverse)
    is carried by that side alone, N·W(h) = L, the other side dry. Below the side's load at
    its last node W_e (where the film ends and F(x) jumps from W_e to 0), no film of that side
    carries L: the collar rests at the band edge, the side's film its last node's h_e (the
    face's state; a zero-load static state inside the band is a set whose two ends are these
    faces, ``models.axial.dead_band``). Each is a load-driven free-tilt pad solve at the pad
    load max(L, W_e)/N (the film a starved pad runs at; a film-driven solve at h_e finds no
    starved equilibrium, the free pad flattening as it starves), followed along the table's
    own branch so that its end W_e is the table's (:func:`_side_state_on_branch`).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        A bearing with a directed supply.
    side : {"direct", "reverse"}
        The face that carries.
    curves : BearingCurves
        The bearing's curves (same clearance): the table of ``side`` (its last node, its
        interpolated film at L) and the dead band.
    load_N : float
        Net static thrust [N] (> 0 towards the direct face); its sign must not push the
        collar off ``side`` (0 is either face).
    pivot, thermal_perturbation
        As :func:`solve_operating_point`.

    Returns
    -------
    OperatingPoint
        With the dry side None and ``x_m`` the collar position at that state.

    Raises
    ------
    InputError
        Unknown side, curves of another clearance or without a dead band, a thrust pushing
        the collar off that face.
    ConvergenceError, FilmClosureError
        From the pad solve.
    """
    if side not in SIDES:
        raise InputError("side", side, f"must be one of {list(SIDES)}")
    cl = bearing.clearance_m
    if abs(curves.clearance_m - cl) > 1e-9 * cl:
        raise InputError("curves", curves.clearance_m,
                         f"curves of another clearance (the bearing's is {cl!r} m)")
    if curves.dead_band_m is None:
        raise InputError("curves", "no dead band", "a face operating point needs a dry side "
                         "(use solve_operating_point)")
    load = float(load_N)
    thrust = load if side == "direct" else -load
    if not (math.isfinite(load) and thrust >= 0.0):
        raise InputError("load_N", load_N, f"must push the collar onto the {side} face")
    model = effective_pivot(bearing, pivot)
    geometry = bearing.direct if side == "direct" else bearing.reverse_geometry
    check_pad_geometry(geometry, side)
    table = curves.direct if side == "direct" else curves.reverse
    sol, K, C, w, d, kp = _side_state_on_branch(bearing, side, geometry, table, thrust, model,
                                                thermal_perturbation)
    h = float(sol.film_pivot_m)
    slope = float(free_tilt_limit(K, C)[0])
    state = SideState(side=side, geometry=geometry, film_m=float(h), pad_load_N=float(w),
                      pivot_deflection_m=d, pivot_stiffness_N_m=kp, K=K, C=C, solution=sol,
                      load_slope_N_m=float(slope))
    position = state.film_m - d
    return OperatingPoint(x_m=float(position if side == "direct" else cl - position),
                          load_N=load, clearance_m=cl,
                          direct=state if side == "direct" else None,
                          reverse=state if side == "reverse" else None,
                          thermal_perturbation=bool(thermal_perturbation),
                          newton_iterations=1)
