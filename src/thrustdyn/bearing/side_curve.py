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

import numpy as np

from thrustdyn.bearing.condensation import free_tilt_limit
from thrustdyn.bearing.curves import SideTable
from thrustdyn.errors import ConvergenceError, FilmClosureError


def generalised_forces(grid, pressure_Pa) -> np.ndarray:
    """Q = (W, Q_pitch, Q_roll) = ∫ p·∂h/∂q dA for q = (h_p, pitch, roll) [N, N·m, N·m]."""
    return np.array([grid.integrate(pressure_Pa), grid.integrate(pressure_Pa * grid.pitch_arm_m),
                     grid.integrate(pressure_Pa * grid.roll_arm_m)])


def finite_difference_pad_coefficients(geometry, lubricant, solution, *, speed_rad_s,
                                       inlet_temperature_K, options, relative_step=1e-5):
    """Restoring (K, C) 3x3 of one pad at a solution, by centred differences of frozen solves.

    q = (h_p, pitch, roll); Q = ∫ p ∂h/∂q dA is the generalised film force on the pad (work
    conjugate to q); K = −∂Q/∂q at frozen tilt and frozen temperature field, C = −∂Q/∂q̇ from
    squeeze fields ∂h/∂t = q̇_j·∂h/∂q_j. Steps: relative_step of the film (and of the film
    change across the pad for the tilts); Q is linear in the squeeze on a fixed cavitation set.
    """
    from thrustdyn.pad import pad_grid, solve_pad_film

    grid = pad_grid(geometry, options)
    h0 = solution.film_pivot_m
    q0 = np.array([h0, solution.pitch_rad, solution.roll_rad])
    steps = relative_step * h0 * np.array([1.0, 1.0 / geometry.outer_radius_m,
                                           1.0 / geometry.outer_radius_m])
    shapes = (np.ones(grid.shape), grid.pitch_arm_m, grid.roll_arm_m)
    frozen = dict(speed_rad_s=speed_rad_s, inlet_temperature_K=inlet_temperature_K,
                  options=options, temperature_field_K=solution.temperature_K,
                  film_offset_m=solution.film_offset_m)

    def Q(q, squeeze=0.0):
        sol = solve_pad_film(geometry, lubricant, film_m=q[0], tilt=(q[1], q[2]),
                             squeeze_velocity_m_s=squeeze, **frozen)
        return generalised_forces(grid, sol.pressure_Pa)

    K = np.empty((3, 3))
    C = np.empty((3, 3))
    rate = relative_step * h0 * speed_rad_s  # a squeeze velocity small against Ω·h
    for j in range(3):
        dq = np.zeros(3)
        dq[j] = steps[j]
        K[:, j] = -(Q(q0 + dq) - Q(q0 - dq)) / (2 * steps[j])
        field = rate * shapes[j] / (steps[j] / steps[0])
        C[:, j] = -(Q(q0, field) - Q(q0, -field)) / (2 * rate / (steps[j] / steps[0]))
    return K, C


def restoring_pad_coefficients(geometry, lubricant, solution, *, speed_rad_s,
                               inlet_temperature_K, options):
    """(K, C) 3x3 restoring coefficients of one pad: δQ = −K δq − C δq̇, q = (h, pitch, roll).

    From the pad layer's exact sensitivities (pad_dynamic_coefficients, frozen temperature);
    finite_difference_pad_coefficients is the second method the tests compare with.
    """
    from thrustdyn.pad import pad_dynamic_coefficients

    K, C = pad_dynamic_coefficients(geometry, lubricant, solution, options)
    return np.asarray(K, dtype=float), np.asarray(C, dtype=float)


def solve_side_point(task) -> np.ndarray:
    """[W_pad, c_frozen_pad, c_free_pad, h_min, p_max, T_max] at one pivot film (picklable).

    A film the pad cannot carry (FilmClosureError) or where its solver does not converge
    (ConvergenceError) gives a row of NaN: side_table_from_points drops it and narrows the table
    (never extrapolated over, and reported); any other error propagates.
    """
    from thrustdyn.pad import solve_pad_film

    geometry, lubricant, film, speed, temperature, options, with_free, supply = task
    try:
        sol = solve_pad_film(geometry, lubricant, film_m=film, speed_rad_s=speed,
                             inlet_temperature_K=temperature, options=options, supply=supply)
    except (FilmClosureError, ConvergenceError):
        return np.full(6, np.nan)
    c_frozen = float(sol.squeeze_coefficient_N_s_m)  # = −∂W/∂(dh/dt) > 0
    if with_free:
        K, C = restoring_pad_coefficients(geometry, lubricant, sol, speed_rad_s=speed,
                                          inlet_temperature_K=temperature, options=options)
        c_free = free_tilt_limit(K, C)[1]
    else:
        c_free = c_frozen
    return np.array([sol.load_N, c_frozen, c_free, sol.h_min_m, sol.p_max_Pa, sol.T_max_K])


def solved_run(films: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The longest run of consecutive solved films (rows without NaN) around the middle film."""
    ok = np.all(np.isfinite(points), axis=1)
    mid = films.size // 2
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
    return [(geometry, bearing.lubricant, float(h), bearing.speed_rad_s,
             bearing.inlet_temperature_K, bearing.pad_options, with_free, bearing.oil_supply)
            for h in films_m]


def side_table_from_points(geometry, films_m, points: np.ndarray, pivot=None,
                           tilt_mode: str = "free") -> SideTable:
    """SideTable from the stacked outputs of solve_side_point at ascending films."""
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
        k_film = -w_pad / films * np.gradient(np.log(w_pad), np.log(films), edge_order=2)
        k_pivot = np.asarray(pivot.stiffness_N_m(w_pad), dtype=float)
        with np.errstate(invalid="ignore"):
            damping_factor = np.where(np.isinf(k_pivot), 1.0, k_pivot / (k_pivot + k_film)) ** 2
    keep = position > 0
    if np.count_nonzero(keep) < 4:
        raise FilmClosureError("pivot deflection", float(np.max(films - position)),
                               detail="the pivots deflect more than the films over the table")
    table = SideTable(
        position_m=position[keep], film_m=films[keep], load_N=n * w_pad[keep],
        damping_N_s_m=n * points[keep, 1] * damping_factor[keep],
        damping_frozen_N_s_m=n * points[keep, 1] * damping_factor[keep],
        damping_free_N_s_m=n * points[keep, 2] * damping_factor[keep], h_min_m=points[keep, 3],
        p_max_Pa=points[keep, 4], T_max_K=points[keep, 5], n_pads=n,
    )
    return table.with_damping(tilt_mode)
