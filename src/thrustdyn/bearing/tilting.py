"""Collar tilting stiffness about a collar diameter (paper §3.1, last paragraph; Table 5 form).

The collar face tilts by γ about the diameter at angle ψ (ψ = 0: the global x axis). A point of
the face at polar angle φ and radius r, at distance y = r·sin(φ − ψ) from that diameter, moves by
γ·y along the shaft axis. On the direct side this opens the film by Δh = γ·y; the film pushes the
collar away from the pads (+z), so the moment about the diameter is M = Σ_pads ∫ y·p dA and the
stiffness is K_dir = −dM/dγ. On the reverse side the film changes by −γ·y and pushes along −z:
M_rev = −Σ ∫ y·p dA; substituting γ → −γ gives the same expression as the direct side, so
K_rev = −d/dγ Σ ∫ y·p(Δh = γy) dA too, at the reverse film: both sides add stiffness.

Pad k sits at φ_k = 2πk/N_pads + θ (θ from its leading edge, in the direction of rotation). Each
pad re-equilibrates its own tilt (free) at every perturbation; dM/dγ is the centred difference
at ±γ; with an even number of pads the opposite pad k + N/2 under ±γ is pad k under ∓γ
(its arm reversed), so only half the pads are solved. The first-order net axial force Σ_k dW_k/dγ is reported too: it vanishes for N ≥ 2
because Σ_k sin(φ_k + c) = 0.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from thrustdyn.errors import InputError


@dataclasses.dataclass(frozen=True)
class TiltingStiffness:
    """Linearised collar tilting stiffness about a collar diameter at a collar position.

    Attributes
    ----------
    direct_Nm_rad, reverse_Nm_rad, total_Nm_rad : float
        K = −dM/dγ of each side and their sum [N·m/rad].
    x_m : float
        Collar position [m].
    direct_film_m, reverse_film_m : float
        Pivot films of the two sides [m].
    axis_angle_rad : float
        Angle ψ of the tilt axis [rad].
    tilt_step_rad : float
        Step γ of the centred difference [rad] (0: the first-order limit,
        :func:`first_order_collar_tilting_stiffness`).
    direct_force_per_tilt_N_rad, reverse_force_per_tilt_N_rad : float
        First-order net axial force Σ_k dW_k/dγ of each side [N/rad] (0 for N >= 2).
    """

    direct_Nm_rad: float
    reverse_Nm_rad: float
    total_Nm_rad: float
    x_m: float
    direct_film_m: float
    reverse_film_m: float
    axis_angle_rad: float
    tilt_step_rad: float
    direct_force_per_tilt_N_rad: float
    reverse_force_per_tilt_N_rad: float


def default_tilt_step(geometry, film_m: float) -> float:
    """Tilt step γ that changes the film at the outer radius by 1 % of the pivot film.

    Parameters
    ----------
    geometry : PadGeometry
        The pads.
    film_m : float
        Pivot film [m].

    Returns
    -------
    float
        γ = 0.01·h/R_o [rad].
    """
    return 0.01 * film_m / geometry.outer_radius_m


def _pad_tilt_task(task) -> tuple[float, float]:
    """(moment about the diameter [N·m], load [N]) of one pad under one collar tilt."""
    from thrustdyn.pad import generalised_forces, pad_grid, solve_pad_film

    geometry, lubricant, film, speed, temperature, options, phi_k, axis, gamma, supply = task
    grid = pad_grid(geometry, options)
    arm = grid.r2d * np.sin(phi_k + grid.theta2d - axis)
    sol = solve_pad_film(geometry, lubricant, film_m=film, speed_rad_s=speed,
                         inlet_temperature_K=temperature, options=options,
                         film_offset_m=gamma * arm, supply=supply)
    return float(generalised_forces(grid, sol.pressure_Pa, shapes=[arm])[0]), float(sol.load_N)


def side_tilting_stiffness(bearing, geometry, film_m: float, *, axis_angle_rad: float = 0.0,
                           tilt_step_rad: float | None = None, workers: int | None = 1,
                           progress: bool = False, cache_dir=None,
                           use_cache: bool = True) -> tuple[float, float]:
    """Tilting stiffness of one side's pad set at its pivot film (cached).

    K_side = −dM/dγ, M = Σ_pads ∫ y·p dA with y = r·sin(φ_k + θ − ψ) the distance from the tilt
    axis, each pad re-equilibrating its tilt at Δh = ±γ·y (centred difference).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        Lubricant, operating point and pad options.
    geometry : PadGeometry
        The side's pads.
    film_m : float
        Pivot film [m].
    axis_angle_rad : float
        Angle ψ of the tilt axis [rad].
    tilt_step_rad : float, optional
        γ [rad]; default :func:`default_tilt_step`.
    workers : int, optional
        Processes (None: all cores, 1: serial).
    progress : bool
        A progress bar.
    cache_dir : path, optional
        Folder of the on-disk cache.
    use_cache : bool
        Read and write the cache.

    Returns
    -------
    k_side, dw_dgamma : float
        [N·m/rad] and [N/rad].

    Raises
    ------
    InputError
        For a step <= 0 or one closing more than half the film.
    """
    from thrustdyn.bearing.cache import CacheEntry, ResultCache, cache_key

    gamma = default_tilt_step(geometry, film_m) if tilt_step_rad is None else tilt_step_rad
    if not (np.isfinite(gamma) and gamma > 0):
        raise InputError("tilt_step_rad", tilt_step_rad, "must be > 0")
    if gamma * geometry.outer_radius_m >= 0.5 * film_m:
        raise InputError("tilt_step_rad", gamma, "the tilt would close more than half the film")
    cache = ResultCache(cache_dir) if use_cache else None
    key = cache_key("side-tilt", {
        "geometry": geometry, "lubricant": bearing.lubricant, "speed_rad_s": bearing.speed_rad_s,
        "inlet_temperature_K": bearing.inlet_temperature_K, "options": bearing.pad_options,
        "film_m": float(film_m), "axis_angle_rad": float(axis_angle_rad), "tilt_step_rad": gamma,
        "oil_supply": bearing.oil_supply,
    })
    hit = cache.get(key) if cache is not None else None
    if hit is not None:
        return float(hit["stiffness_Nm_rad"]), float(hit["force_per_tilt_N_rad"])
    k, f = _side_tilt_solves(bearing, geometry, film_m, axis_angle_rad, gamma, workers, progress)
    if cache is not None:
        cache.put(key, CacheEntry(
            {"stiffness_Nm_rad": ((), np.asarray(k, dtype=float)),
             "force_per_tilt_N_rad": ((), np.asarray(f, dtype=float))}, {},
            {"stiffness_Nm_rad": {"units": "N m rad-1"},
             "force_per_tilt_N_rad": {"units": "N rad-1"}}))
    return k, f


def pad_set_tilting_stiffness(geometry, side_stiffness_N_m: float,
                              axis_angle_rad: float = 0.0) -> float:
    """First-order tilting stiffness of a side's free-tilt pad set from its axial stiffness.

    A collar tilt γ about the diameter at ψ moves the collar face by γ·y, a plane; each free
    pad (rigid pivot) absorbs the plane's slope by its own tilt, so its film changes at the
    pivot by γ·y_k, y_k = r_p·sin(2πk/N + θ_p − ψ), and its load, acting at the pivot, by
    −k_pad·γ·y_k. With M = Σ_k W_k·y_k:

        K_side = −dM/dγ = k_pad·Σ_k y_k²,  k_pad = k_side/N

    (= k_side·r_p²/2 for N ≥ 3), the limit γ → 0 of :func:`side_tilting_stiffness`.

    Parameters
    ----------
    geometry : PadGeometry
        The side's pads.
    side_stiffness_N_m : float
        The side's axial film stiffness −dW_side/ds at its film [N/m] (free tilt).
    axis_angle_rad : float
        Angle ψ of the tilt axis [rad].

    Returns
    -------
    float
        K_side [N·m/rad].
    """
    arms = _pivot_arms(geometry, axis_angle_rad)
    return float(side_stiffness_N_m) / geometry.n_pads * float(np.sum(arms ** 2))


def _pivot_arms(geometry, axis_angle_rad: float) -> np.ndarray:
    """Distances y_k = r_p·sin(2πk/N + θ_p − ψ) of the pivots from the tilt axis [m]."""
    n = geometry.n_pads
    return geometry.pivot_radius_m * np.sin(2.0 * math.pi * np.arange(n) / n
                                            + geometry.pivot_theta_rad - axis_angle_rad)


def first_order_collar_tilting_stiffness(bearing, curves, x_m: float, *,
                                         axis_angle_rad: float = 0.0) -> TiltingStiffness:
    """Collar tilting stiffness of both sides at x_m from the bearing curves, no pad solve.

    A free-tilt pad (massless, moment equilibrium about its pivot) absorbs the collar plane's
    slope into its own pitch and roll, so under a tilt γ pad k carries the aligned pad's load at
    the pivot film shifted by γ·y_k, at its pivot, exactly (``bearing.collar_law``'s module
    docstring). The moment about the diameter is then M(γ) = Σ_k y_k·W_pad(s + γ·y_k), and its
    derivative at γ = 0 is, per side (:func:`pad_set_tilting_stiffness`),

        K_side = (k_side/N)·Σ_k y_k²,  k_side = −dW_side/ds,

    k_side the slope of the side's tabulated load curve at its position (in series with the
    pivot springs where they are compliant: a table's position is the collar's). This is the
    γ → 0 limit of :func:`collar_tilting_stiffness`, whose centred difference at its default
    step (1 % of the film at the outer radius) carries a truncation error of order
    (γ·y)²·W‴/(6·W′), about 1e-4 of K on the rig's pads. The first-order net axial force per
    tilt is Σ_k dW_k/dγ = −(k_side/N)·Σ_k y_k (zero for N >= 2 evenly spaced pads).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing (its pad geometries and clearance).
    curves : BearingCurves
        Its curves (free-tilt side tables).
    x_m : float
        Collar position in (0, cl) [m].
    axis_angle_rad : float
        Angle ψ of the tilt axis [rad].

    Returns
    -------
    TiltingStiffness
        With ``tilt_step_rad`` = 0 (the limit, no step) and the tables' pivot films.

    Raises
    ------
    InputError
        For x outside the float.
    """
    x = float(x_m)
    cl = bearing.clearance_m
    if not (np.isfinite(x) and 0 < x < cl):
        raise InputError("x_m", x_m, f"outside the float (0, cl = {cl!r} m)")
    sides = []
    for table, geometry, s in ((curves.direct, bearing.direct, x),
                               (curves.reverse, bearing.reverse_geometry, cl - x)):
        k_side = -float(table.values("load_curve", s)[1])
        n = geometry.n_pads
        # Σ_k y_k = 0 exactly for N >= 2 evenly spaced pads (its float sum is round-off)
        dw = 0.0 if n >= 2 else -k_side * float(_pivot_arms(geometry, axis_angle_rad)[0])
        sides.append((pad_set_tilting_stiffness(geometry, k_side, axis_angle_rad), dw,
                      float(table.film_curve(s)[0])))
    (k_dir, f_dir, h_dir), (k_rev, f_rev, h_rev) = sides
    return TiltingStiffness(
        direct_Nm_rad=k_dir, reverse_Nm_rad=k_rev, total_Nm_rad=k_dir + k_rev, x_m=x,
        direct_film_m=h_dir, reverse_film_m=h_rev, axis_angle_rad=float(axis_angle_rad),
        tilt_step_rad=0.0, direct_force_per_tilt_N_rad=f_dir,
        reverse_force_per_tilt_N_rad=f_rev)


def _side_tilt_solves(bearing, geometry, film_m, axis_angle_rad, gamma, workers, progress):
    from thrustdyn.bearing.parallel import parallel_map

    n = geometry.n_pads
    # pad k + N/2 (N even) sits opposite pad k: its arm is −y, so under ±γ it is pad k under
    # ∓γ with its moment reversed: it adds the same M(+γ) − M(−γ) as pad k and the opposite
    # W(+γ) − W(−γ). The first half of the pads, counted twice, gives the moment's sum (to
    # round-off); the loads' first-order sum is then exactly zero.
    even = n % 2 == 0
    solved, weight = (n // 2, 2.0) if even else (n, 1.0)
    tasks = [
        (geometry, bearing.lubricant, film_m, bearing.speed_rad_s, bearing.inlet_temperature_K,
         bearing.pad_options, 2.0 * math.pi * k / n, axis_angle_rad, sign * gamma,
         bearing.oil_supply)
        for k in range(solved) for sign in (1.0, -1.0)
    ]
    out = np.array(parallel_map(_pad_tilt_task, tasks, workers=workers, progress=progress,
                                description="collar tilt"))
    moments = out[:, 0].reshape(solved, 2)
    loads = out[:, 1].reshape(solved, 2)
    dM = weight * np.sum(moments[:, 0] - moments[:, 1]) / (2.0 * gamma)
    dW = 0.0 if even else np.sum(loads[:, 0] - loads[:, 1]) / (2.0 * gamma)
    return float(-dM), float(dW)


def collar_tilting_stiffness(bearing, x_m: float, *, axis_angle_rad: float = 0.0,
                             tilt_step_rad: float | None = None, workers: int | None = 1,
                             progress: bool = False, curves=None, cache_dir=None,
                             use_cache: bool = True) -> TiltingStiffness:
    """Collar tilting stiffness of both sides at collar position x_m (paper §3.1, Table 5).

    Direct film x, reverse film cl − x; both sides add stiffness. With compliant pivots
    (bearing.pivot) the films at x_m are read from the curves' tables and each side's film result
    is scaled by k_series/k_film = 1 − k_s/k_p (k_s = −dW_side/ds of the table, k_p = N·pivot
    stiffness): a free-tilt pad's force acts at its pivot, so the pivot spring is in series with
    the film for the tilt as for the thrust.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing.
    x_m : float
        Collar position in (0, cl) [m].
    axis_angle_rad : float
        Angle ψ of the tilt axis [rad].
    tilt_step_rad : float, optional
        γ [rad]; default 1 % of the thinner film at the outer radius.
    workers : int, optional
        Processes (None: all cores, 1: serial).
    progress : bool
        A progress bar.
    curves : BearingCurves, optional
        The bearing's curves (needed with compliant pivots).
    cache_dir : path, optional
        Folder of the on-disk cache.
    use_cache : bool
        Read and write the cache.

    Returns
    -------
    TiltingStiffness

    Raises
    ------
    InputError
        For x outside the float, or compliant pivots without curves.
    """
    x = float(x_m)
    cl = bearing.clearance_m
    if not (np.isfinite(x) and 0 < x < cl):
        raise InputError("x_m", x_m, f"outside the float (0, cl = {cl!r} m)")
    kw = dict(axis_angle_rad=axis_angle_rad, workers=workers, progress=progress,
              cache_dir=cache_dir, use_cache=use_cache)
    if bearing.pivot is not None:
        return _with_pivot(bearing, x, curves, tilt_step_rad=tilt_step_rad, **kw)
    if tilt_step_rad is None:
        tilt_step_rad = _bearing_tilt_step(bearing, (x, cl - x))
    k_dir, f_dir = side_tilting_stiffness(bearing.side_bearing("direct"), bearing.direct, x,
                                          tilt_step_rad=tilt_step_rad, **kw)
    if bearing.identical_sides and math.isclose(x, cl - x, rel_tol=1e-12):
        k_rev, f_rev = k_dir, f_dir
    else:
        k_rev, f_rev = side_tilting_stiffness(bearing.side_bearing("reverse"),
                                              bearing.reverse_geometry, cl - x,
                                              tilt_step_rad=tilt_step_rad, **kw)
    return TiltingStiffness(
        direct_Nm_rad=k_dir, reverse_Nm_rad=k_rev, total_Nm_rad=k_dir + k_rev, x_m=x,
        direct_film_m=x, reverse_film_m=cl - x, axis_angle_rad=float(axis_angle_rad),
        tilt_step_rad=float(tilt_step_rad), direct_force_per_tilt_N_rad=f_dir,
        reverse_force_per_tilt_N_rad=f_rev,
    )


def _bearing_tilt_step(bearing, films) -> float:
    """Default γ: 1 % of the thinner film at the outer radius."""
    outer = max(bearing.direct.outer_radius_m, bearing.reverse_geometry.outer_radius_m)
    return 0.01 * min(films) / outer


def _with_pivot(bearing, x, curves, *, axis_angle_rad, tilt_step_rad, workers, progress,
                cache_dir, use_cache) -> TiltingStiffness:
    if curves is None:
        raise InputError("curves", None, "a bearing with pivot compliance needs its BearingCurves "
                         "(compute_curves) to find the films at x_m")
    cl = bearing.clearance_m
    rigid = bearing.with_changes(pivot=None)
    films, factors = [], []
    for table, s in ((curves.direct, x), (curves.reverse, cl - x)):
        w_side, dw_ds = (float(v) for v in table.load_curve(s))
        k_p = table.n_pads * float(np.asarray(bearing.pivot.stiffness_N_m(w_side / table.n_pads)))
        films.append(float(table.film_curve(s)[0]))
        factors.append(1.0 - (-dw_ds) / k_p)
    step = _bearing_tilt_step(bearing, films) if tilt_step_rad is None else tilt_step_rad
    kw = dict(axis_angle_rad=axis_angle_rad, tilt_step_rad=step, workers=workers,
              progress=progress, cache_dir=cache_dir, use_cache=use_cache)
    k_dir, f_dir = side_tilting_stiffness(rigid.side_bearing("direct"), rigid.direct, films[0], **kw)
    k_rev, f_rev = side_tilting_stiffness(rigid.side_bearing("reverse"), rigid.reverse_geometry,
                                          films[1], **kw)
    return TiltingStiffness(
        direct_Nm_rad=k_dir * factors[0], reverse_Nm_rad=k_rev * factors[1],
        total_Nm_rad=k_dir * factors[0] + k_rev * factors[1], x_m=x,
        direct_film_m=films[0], reverse_film_m=films[1], axis_angle_rad=float(axis_angle_rad),
        tilt_step_rad=float(step), direct_force_per_tilt_N_rad=f_dir * factors[0],
        reverse_force_per_tilt_N_rad=f_rev * factors[1])
