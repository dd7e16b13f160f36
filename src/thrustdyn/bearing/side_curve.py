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


def solve_side_point(task) -> np.ndarray:
    """[W_pad, c_frozen_pad, c_free_pad, h_min, p_max, T_max] at one pivot film (picklable).

    A film the pad cannot carry (FilmClosureError) or where its solver does not converge
    (ConvergenceError) gives a row of NaN: side_table_from_points drops it and narrows the table
    (never extrapolated over, and reported); any other error propagates.
    """
    from thrustdyn.pad import pad_dynamic_coefficients, solve_pad_film

    geometry, lubricant, film, speed, temperature, options, with_free = task
    try:
        sol = solve_pad_film(geometry, lubricant, film_m=film, speed_rad_s=speed,
                             inlet_temperature_K=temperature, options=options)
    except (FilmClosureError, ConvergenceError):
        return np.full(6, np.nan)
    c_frozen = float(sol.squeeze_coefficient_N_s_m)  # = −∂W/∂(dh/dt) > 0
    if with_free:
        K, C = pad_dynamic_coefficients(geometry, lubricant, sol, options)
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
             bearing.inlet_temperature_K, bearing.pad_options, with_free) for h in films_m]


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
