"""compute_curves: a bearing's F(x), C(x) over its float, in parallel, cached on disk.

The direct films are the positions x_i (position_grid: symmetric, refined towards both ends), the
reverse films cl − x_i are the same set reversed; when both sides use the same pad set one
per-side computation serves both (half the cost). The pad solutions at each film are independent:
they run in worker processes. Each side's raw point table is cached under a hash of every input
(cache.py), so asking again for the same operating point costs a file read.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from thrustdyn.bearing.cache import ResultCache, bearing_code_fingerprint, cache_key
from thrustdyn.bearing.curves import TILT_MODES, BearingCurves
from thrustdyn.bearing.parallel import parallel_map
from thrustdyn.bearing.positions import position_grid
from thrustdyn.bearing.side_curve import side_table_from_points, side_tasks, solve_side_point
from thrustdyn.errors import InputError

POINT_COLUMNS = ("load_pad_N", "damping_frozen_pad_N_s_m", "damping_free_pad_N_s_m",
                 "h_min_m", "p_max_Pa", "T_max_K", "Re_max")
DEFAULT_EDGE_FRACTION = 0.03


def _side_key(bearing, geometry, films, with_free: bool) -> str:
    return cache_key("side-points", {
        "geometry": geometry, "lubricant": bearing.lubricant, "speed_rad_s": bearing.speed_rad_s,
        "inlet_temperature_K": bearing.inlet_temperature_K, "options": bearing.pad_options,
        "films_m": np.asarray(films, dtype=float), "with_free": with_free,
    })


def _points_dataset(films, points) -> xr.Dataset:
    return xr.Dataset({name: ("film", points[:, i]) for i, name in enumerate(POINT_COLUMNS)},
                      coords={"film": ("film", films, {"units": "m"})})


def compute_side_points(bearing, sides, *, workers=None, progress=False, cache_dir=None,
                        use_cache=True, with_free=True) -> list[np.ndarray]:
    """Raw pad outputs of each side at its films, from the cache or solved in parallel.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        Lubricant, operating point and pad options.
    sides : list of (PadGeometry, numpy.ndarray)
        Pad set and ascending pivot films [m] of each side to compute.
    workers : int, optional
        Processes (None: all cores, 1: serial).
    progress : bool
        A progress bar on stderr.
    cache_dir : path, optional
        Folder of the on-disk cache (None: $THRUSTDYN_CACHE_DIR or ~/.cache/thrustdyn).
    use_cache : bool
        Read and write the cache.
    with_free : bool
        Also compute the free-tilt damping (the pad's 3×3 coefficients).

    Returns
    -------
    list of numpy.ndarray
        Per side, (n_films, 7): the columns of ``POINT_COLUMNS`` (:func:`solve_side_point`);
        rows of NaN where the pad solver could not carry the film.
    """
    cache = ResultCache(cache_dir) if use_cache else None
    results: list = [None] * len(sides)
    keys = [_side_key(bearing, g, f, with_free) for g, f in sides]
    tasks, owners = [], []
    for i, ((geometry, films), key) in enumerate(zip(sides, keys)):
        hit = None
        if cache is not None:
            hit = cache.get(key, POINT_COLUMNS)
            if hit is None and not with_free:  # a free-tilt entry holds the frozen column too
                hit = cache.get(_side_key(bearing, geometry, films, True), POINT_COLUMNS)
        if hit is not None:
            results[i] = np.column_stack([hit[name].values for name in POINT_COLUMNS])
            continue
        tasks += side_tasks(bearing, geometry, films, with_free)
        owners += [i] * len(films)
    if tasks:
        rows = parallel_map(solve_side_point, tasks, workers=workers, progress=progress,
                            description="bearing curve")
        owners = np.asarray(owners)
        rows = np.asarray(rows)
        for i, ((geometry, films), key) in enumerate(zip(sides, keys)):
            if results[i] is None:
                results[i] = rows[owners == i]
                if cache is not None:
                    cache.put(key, _points_dataset(np.asarray(films), results[i]))
    return results


def compute_curves(
    bearing,
    n_positions: int = 41,
    workers: int | None = None,
    cache_dir=None,
    progress: bool = False,
    tilt_mode: str = "free",
    *,
    edge_fraction: float = DEFAULT_EDGE_FRACTION,
    use_cache: bool = True,
) -> BearingCurves:
    """F(x), C(x) of a bearing on n_positions collar positions over [e·cl, (1 − e)·cl].

    Per side and film, the free-tilt pad equilibrium (THD by default), its load and squeeze
    damping summed over the pads; F(x) = W_dir(x) − W_rev(cl − x), C(x) = C_dir(x) + C_rev(cl − x)
    (paper eq. 2-7).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing and its operating point.
    n_positions : int
        Collar positions (>= 5), refined towards both ends (:func:`position_grid`).
    workers : int, optional
        Processes (None: all cores, 1: serial).
    cache_dir : path, optional
        Folder of the on-disk cache (None: $THRUSTDYN_CACHE_DIR or ~/.cache/thrustdyn).
    progress : bool
        A progress bar on stderr.
    tilt_mode : {"free", "frozen"}
        Damping the curves carry (both are stored): massless pads following the squeeze, or tilts
        held.
    edge_fraction : float
        e in (0, 0.5): the smallest film of the table is e·cl.
    use_cache : bool
        False computes without reading or writing the cache.

    Returns
    -------
    BearingCurves
        Narrowed to the positions where both sides' pads were solved.

    Raises
    ------
    InputError
        Bad tilt_mode, edge_fraction or n_positions.
    FilmClosureError
        If the pad solver fails at mid-float or leaves fewer than 4 films.
    """
    if tilt_mode not in TILT_MODES:
        raise InputError("tilt_mode", tilt_mode, f"must be one of {TILT_MODES}")
    if not 0 < edge_fraction < 0.5:
        raise InputError("edge_fraction", edge_fraction, "must lie in (0, 0.5)")
    cl = bearing.clearance_m
    x = position_grid(cl, n_positions, edge_fraction * cl)
    films = x  # direct films x_i; reverse films cl − x_i are the same set (symmetric grid)
    if bearing.identical_sides:
        sides = [(bearing.direct, films)]
    else:
        sides = [(bearing.direct, films), (bearing.reverse_geometry, films)]
    points = compute_side_points(bearing, sides, workers=workers, progress=progress,
                                 cache_dir=cache_dir, use_cache=use_cache,
                                 with_free=(tilt_mode == "free"))
    direct = side_table_from_points(bearing.direct, films, points[0], bearing.pivot, tilt_mode)
    reverse = direct if bearing.identical_sides else side_table_from_points(
        bearing.reverse_geometry, films, points[1], bearing.pivot, tilt_mode)
    unsolved = sorted({float(h) for (_, films_i), pts in zip(sides, points)
                       for h, row in zip(films_i, pts) if not np.all(np.isfinite(row))})
    inputs = {**bearing.describe(), "n_positions": int(n_positions),
              "edge_fraction": float(edge_fraction), "tilt_mode": tilt_mode,
              "code": bearing_code_fingerprint(), "unsolved_films_m": unsolved}
    curves = BearingCurves(clearance_m=cl, direct=direct, reverse=reverse, position_m=x,
                           tilt_mode=tilt_mode, inputs=inputs)
    inside = (x >= curves.x_min_m) & (x <= curves.x_max_m)
    return BearingCurves(clearance_m=cl, direct=direct, reverse=reverse, position_m=x[inside],
                         tilt_mode=tilt_mode, inputs=inputs)
