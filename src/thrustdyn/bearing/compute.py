"""compute_curves: a bearing's F(x), C(x) over its float, in parallel, cached on disk.

Each side's films are nodes of a geometric lattice common to every clearance
(positions.film_lattice: h_k = h_ref·q^k covering [e·cl, (1 − e)·cl], spaced in ln h as the
log-log tables need), the same films serving the direct side at x and the reverse side at
cl − x; when both sides use the same pad set one per-side computation serves both (half the
cost), and the tables of one side at several clearances share their nodes (a side's W(h) does
not depend on the float). The films are solved in chains of neighbours, each pad solve
warm-started from the previous film's solution (side_curve.solve_side_run), one chain per fixed
block of the lattice (lattice_chains: the same bits from any number of workers and whichever
clearances are asked together), independent and run in worker processes, those of several
bearings in one pool (compute_curves_many). The curves are given at the positions x_i of
position_grid (symmetric, refined towards both ends). Each side's raw point table is cached under a hash of every input
(cache.py), so asking again for the same operating point costs a file read. The splines of a
side table's interpolants (scipy's, bearing/interpolation.py) are built where the table is
first made from its points and cached with the table's columns under a hash of those columns
(:func:`side_table_with_splines`): read back, they are evaluated with NumPy, and a cached
command imports no scipy.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from thrustdyn.bearing.cache import CacheEntry, ResultCache, bearing_code_fingerprint, cache_key
from thrustdyn.bearing.curves import TILT_MODES, BearingCurves
from thrustdyn.bearing.parallel import parallel_map
from thrustdyn.processes import resolve_workers
from thrustdyn.bearing.positions import check_edge_fraction, film_lattice, position_grid
from thrustdyn.bearing.side_curve import (
    FLOODED_COLUMNS, fed_film_between, run_tasks, side_table_from_points, solve_side_run,
    starved_side_branch,
    supplied_rows,
)
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.units import m3_s_to_l_min, m_to_um

POINT_COLUMNS = ("load_pad_N", "damping_frozen_pad_N_s_m", "damping_free_pad_N_s_m",
                 "h_min_m", "p_max_Pa", "T_max_K", "Re_max")
DEFAULT_EDGE_FRACTION = 0.03


def _side_key(bearing, geometry, films, with_free: bool) -> str:
    return cache_key("side-points", {
        "geometry": geometry, "lubricant": bearing.lubricant, "speed_rad_s": bearing.speed_rad_s,
        "inlet_temperature_K": bearing.inlet_temperature_K, "options": bearing.pad_options,
        "films_m": np.asarray(films, dtype=float), "with_free": with_free,
        "oil_supply": bearing.oil_supply,
    })


def _points_entry(films, points, columns=POINT_COLUMNS) -> CacheEntry:
    """The cache entry of a side's point table: one variable per column along ``film`` [m]."""
    variables = {name: (("film",), np.array(points[:, i])) for i, name in enumerate(columns)}
    variables["film"] = (("film",), np.asarray(films, dtype=float))
    return CacheEntry(variables, {}, {"film": {"units": "m"}})


SPLINE_COLUMNS = {"load_curve": "load_N", "film_curve": "film_m",
                  "damping_curve": "damping_N_s_m"}
"""Interpolant of a SideTable -> the column it interpolates against ``position_m``."""


def _splines_key(table) -> str:
    return cache_key("side-table-splines", {
        "position_m": table.position_m, "kinks": list(table.kinks),
        **{column: getattr(table, column) for column in SPLINE_COLUMNS.values()}})


def _splines_entry(table, splines: dict) -> CacheEntry:
    """The cache entry of a table's splines: its columns along ``node``, and per interpolant
    ``<name>_breaks`` (every piece's breakpoints in turn), ``<name>_coef`` (4, intervals:
    scipy's coefficients, highest power first), ``<name>_piece_nodes`` (breakpoints per piece)
    and the attribute ``<name>_kinds`` (how each piece was built)."""
    variables = {"position_m": (("node",), np.asarray(table.position_m, dtype=float))}
    variables.update({column: (("node",), np.asarray(getattr(table, column), dtype=float))
                      for column in SPLINE_COLUMNS.values()})
    attrs = {}
    for name, pieces in splines.items():
        variables[f"{name}_breaks"] = ((f"{name}_break",), np.concatenate([p.x for p in pieces]))
        variables[f"{name}_coef"] = (("power", f"{name}_interval"),
                                     np.concatenate([p.c for p in pieces], axis=1))
        variables[f"{name}_piece_nodes"] = ((f"{name}_piece",),
                                            np.array([p.x.size for p in pieces], dtype=np.int64))
        attrs[f"{name}_kinds"] = [p.kind for p in pieces]
    return CacheEntry(variables, attrs, {"position_m": {"units": "m"}})


def _splines_from_entry(entry) -> dict:
    """Inverse of :func:`_splines_entry` (the pieces' splines per interpolant)."""
    from thrustdyn.bearing.splines import PiecewiseCubic

    splines = {}
    for name in SPLINE_COLUMNS:
        breaks, coef = entry[f"{name}_breaks"], entry[f"{name}_coef"]
        pieces, at_break, at_interval = [], 0, 0
        for n, kind in zip(entry[f"{name}_piece_nodes"], entry.attrs[f"{name}_kinds"]):
            n = int(n)
            pieces.append(PiecewiseCubic(breaks[at_break:at_break + n],
                                         coef[:, at_interval:at_interval + n - 1], str(kind)))
            at_break, at_interval = at_break + n, at_interval + n - 1
        splines[name] = tuple(pieces)
    return splines


def side_table_with_splines(table, cache=None):
    """The table carrying the splines of its interpolants (``SideTable.splines``): read from
    the cache (verified: checksum, key of the table's columns, and each spline interpolating
    those nodes), else built by scipy here and cached.

    Parameters
    ----------
    table : SideTable
    cache : ResultCache, optional
        None: the splines are not stored (built by scipy when first evaluated).

    Returns
    -------
    SideTable
        ``table`` itself when ``cache`` is None.
    """
    if cache is None:
        return table
    key = _splines_key(table)
    variables = [f"{n}_{part}" for n in SPLINE_COLUMNS for part in ("breaks", "coef",
                                                                     "piece_nodes")]
    hit = cache.get(key, variables)
    if hit is not None:
        try:
            stored = dataclasses.replace(table, splines=_splines_from_entry(hit))
            stored.spline_pieces()  # each interpolant checks its splines against its nodes
            return stored
        except (InputError, KeyError, ValueError, TypeError):
            pass  # a layout this code did not write: rebuilt and stored again below
    splines = table.spline_pieces()
    cache.put(key, _splines_entry(table, splines))
    return dataclasses.replace(table, splines=splines)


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
        Per side, (n_films, 7): the columns of ``POINT_COLUMNS`` (:func:`solve_side_point`,
        solved along warm-started runs of neighbouring films, :func:`solve_side_run`); rows of
        NaN where the pad solver could not carry the film.
    """
    return _side_points([(bearing, [(g, f, bearing) for g, f in sides])], workers=workers,
                        progress=progress, cache_dir=cache_dir, use_cache=use_cache,
                        with_free=with_free)[0]


def _directed(bearing) -> bool:
    """True when the bearing has a directed supply (its pads may starve); a flooded housing's
    pads are always full (their films solved at the bath temperature)."""
    return bearing.oil_supply is not None and bearing.oil_supply.directed


def _flooded(bearing):
    """The bearing without its oil supply (flooded pads)."""
    return bearing.with_changes(oil_supply=None, reverse_oil_supply=None)


def _side_points(requests, *, workers, progress, cache_dir, use_cache, with_free, ratio=None):
    """compute_side_points of several bearings at once: one pool over every run of every
    side not in the cache (the same side asked twice is solved once). Each side is
    (geometry, films, side bearing): the side bearing carries that side's oil supply
    (``DoubleSidedBearing.side_bearing``).

    A supplied side reuses the flooded run of the same pads, films and operating point (cached
    with each film's flooded demand, ``side_curve.FLOODED_COLUMNS``): a supplied run solves
    every film flooded first, so its rows follow from the flooded ones
    (``side_curve.supplied_rows``) unless a fed film has a cavity inside; only then is the
    side's own supplied run solved. ``ratio``: every side's films are nodes of that film
    lattice (``positions.film_lattice``), solved along :func:`lattice_chains` (None: any
    films)."""
    cache = ResultCache(cache_dir) if use_cache else None
    results = [[None] * len(sides) for _, sides in requests]
    pending: dict[str, tuple] = {}  # side key -> (bearing, geometry, films, [(r, i), ...])
    derived: dict[str, tuple] = {}  # supplied side key -> (flooded key, bearing, geometry,
    #                                 films, [(r, i), ...])
    flooded_rows: dict[str, np.ndarray] = {}  # flooded key -> (n, 9) rows

    for r, (_, sides) in enumerate(requests):
        for i, (geometry, films, bearing) in enumerate(sides):
            key = _side_key(bearing, geometry, films, with_free)
            if key in pending:
                pending[key][3].append((r, i))
                continue
            if key in derived:
                derived[key][4].append((r, i))
                continue
            hit = None
            if cache is not None:
                hit = cache.get(key, POINT_COLUMNS)
                if hit is None and not with_free:  # a free-tilt entry holds the frozen column
                    hit = cache.get(_side_key(bearing, geometry, films, True), POINT_COLUMNS)
            if hit is not None:
                results[r][i] = np.column_stack([hit[name] for name in POINT_COLUMNS])
                continue
            films = np.asarray(films, dtype=float)
            if _directed(bearing):
                flooded = _flooded(bearing)
                f_key = _side_key(flooded, geometry, films, with_free)
                derived[key] = (f_key, bearing, geometry, films, [(r, i)])
                if f_key in flooded_rows or f_key in pending:
                    continue
                f_hit = cache.get(f_key, POINT_COLUMNS) if cache is not None else None
                if f_hit is not None and all(c in f_hit for c in FLOODED_COLUMNS):
                    flooded_rows[f_key] = np.column_stack(
                        [f_hit[name] for name in POINT_COLUMNS + FLOODED_COLUMNS])
                else:
                    pending[f_key] = (flooded, geometry, films, [])
                continue
            pending[key] = (bearing, geometry, films, [(r, i)])
    points = _solve_pending(pending, workers, progress, cache, with_free, ratio)
    for key, (_, _, _, owners) in pending.items():
        flooded_rows[key] = points[key]
        for r, i in owners:
            results[r][i] = points[key][:, :len(POINT_COLUMNS)]
    # supplied sides: from their flooded runs, or their own run where a fed film has a cavity
    own = {}
    for key, (f_key, bearing, geometry, films, owners) in derived.items():
        available = bearing.oil_supply.available_per_pad_m3_s(geometry.n_pads,
                                                              bearing.pad_options.carry_over)
        # the flooded run's demand column is the film-fraction inlet's: a uniform-thickness
        # layer (each row its own inlet) needs the supplied run
        rows = (None if bearing.oil_supply.inlet_layer == "uniform-thickness"
                else supplied_rows(flooded_rows[f_key], available))
        if rows is None:
            own[key] = (bearing, geometry, films, owners)
            continue
        for r, i in owners:
            results[r][i] = rows
    for key, rows in _solve_pending(own, workers, progress, cache, with_free, ratio).items():
        for r, i in own[key][3]:
            results[r][i] = rows[:, :len(POINT_COLUMNS)]
    return results


RUN_FILMS = 11
"""Most films in one warm-started run of a side (:func:`side_runs`)."""


def side_runs(n_films: int) -> int:
    """Number of warm-started runs a side's films are cut into: an even number (the two halves
    of the float, from mid-float outwards, cut further) of at most :data:`RUN_FILMS` films
    each, 2 · ceil(n_films / (2 · RUN_FILMS)).

    It depends on the films only, never on the number of workers: a film's solve starts from
    the same neighbour however many workers share the runs, so the curves have the same bits
    from 1 or N workers (the converged solutions depend on the warm start within the solver's
    tolerances). 41 positions are 4 runs (2 on each side of mid-float), enough for 2 workers
    on one side; a cold start costs several warm ones, so runs are not cut finer.

    Parameters
    ----------
    n_films : int
        Films of the side.

    Returns
    -------
    int
    """
    return 2 * max(1, math.ceil(n_films / (2 * RUN_FILMS)))


CHAIN_FILMS = 8
"""Lattice nodes per warm-started chain of a side's films (:func:`lattice_chains`)."""


def lattice_chains(pending, ratio: float, with_free: bool):
    """The warm-started runs that solve every pending side's lattice films, each film once.

    The lattice (``positions.film_lattice``) is cut into fixed blocks of :data:`CHAIN_FILMS`
    nodes, k in [B·j, B·j + B − 1]. The films of one side at any clearance (same pads,
    lubricant, operating point, options and supply: a side's W(h) does not depend on the float)
    are solved along one chain per block, cold at the block's thickest node and warm-started
    down to the thinnest node any pending table of that side needs. A film's solution thus
    depends on its block alone, never on which clearances are asked together: the same bits
    for a table computed alone or with others, from 1 or N workers. A film off the lattice (a
    float's edge film, e·cl or (1 − e)·cl) is a branch of the chain through its inner lattice
    neighbour (the next node towards mid-float): warm-started from that node's solution and
    not carried on (``solve_side_run``'s ``branches``), so the chain's films keep their bits
    and the edge film costs one warm solve.

    Parameters
    ----------
    pending : dict
        Side key -> (bearing, geometry, films, owners), the films lattice nodes of ``ratio``
        and the float's two edge films.
    ratio : float
        Lattice ratio q.
    with_free : bool
        Also the free-tilt damping.

    Returns
    -------
    tasks : list of tuple
        :func:`side_curve.solve_side_run` tasks.
    placement : list of (side group, list)
        Per task its side group and the node of each of its rows, in the task's order (a
        lattice index, then ``("edge", film)`` for each branch).
    members : dict
        Side key -> (side group, the node of each of its films).
    """
    from thrustdyn.bearing.positions import FILM_LATTICE_REFERENCE_M, lattice_films

    log_q = math.log(ratio)
    groups: dict[str, dict] = {}  # side group -> its bearing and pads, {block: lowest node},
    #                               {edge film: its inner lattice neighbour}
    members = {}
    for key, (bearing, geometry, films, _) in pending.items():
        group = _side_key(bearing, geometry, np.zeros(0), with_free)
        entry = groups.setdefault(group, {"side": (bearing, geometry), "low": {}, "edge": {}})
        exact = np.log(films / FILM_LATTICE_REFERENCE_M) / log_q
        index = np.rint(exact).astype(int)
        on = np.abs(exact - index) < 1e-6
        ids = []
        for pos, (k, node) in enumerate(zip(index, on)):
            if node:
                ids.append(int(k))
                continue
            # an edge film of the float (e·cl or (1 − e)·cl): off the lattice, warm-started
            # from its inner neighbour, the next node towards mid-float
            k = int(np.ceil(exact[pos])) if pos == 0 else int(np.floor(exact[pos]))
            entry["edge"][float(films[pos])] = k
            ids.append(("edge", float(films[pos])))
            index[pos] = k
        members[key] = (group, ids)
        blocks = entry["low"]
        for k in index:
            j = int(k) // CHAIN_FILMS
            blocks[j] = min(blocks.get(j, int(k)), int(k))
    tasks, placement = [], []
    for group, entry in groups.items():
        bearing, geometry = entry["side"]
        side = (bearing.speed_rad_s, bearing.inlet_temperature_K, bearing.pad_options,
                with_free, bearing.oil_supply)
        edges: dict[int, list] = {}  # block -> [(its chain's position of the neighbour, film)]
        for film, k in sorted(entry["edge"].items()):
            j = k // CHAIN_FILMS
            edges.setdefault(j, []).append((CHAIN_FILMS * j + CHAIN_FILMS - 1 - k, film))
        for j, low in sorted(entry["low"].items()):
            index = np.arange(CHAIN_FILMS * j + CHAIN_FILMS - 1, low - 1, -1)
            branches = tuple(edges.get(j, ()))
            tasks.append((geometry, bearing.lubricant,
                          tuple(float(h) for h in lattice_films(index, ratio)), *side, branches))
            placement.append((group, [int(k) for k in index]
                              + [("edge", film) for _, film in branches]))
    return tasks, placement, members


def _solve_pending(pending, workers, progress, cache, with_free, ratio=None):
    """The rows of every pending side ({key: (bearing, geometry, films, owners)}), solved in
    one pool and cached: {key: (n_films, 9) rows of side_curve.solve_side_run}. ``ratio``: the
    films are nodes of that film lattice, solved along :func:`lattice_chains`; None: any
    films, cut into runs by :func:`side_runs`."""
    if not pending:
        return {}
    n_rows = len(POINT_COLUMNS) + len(FLOODED_COLUMNS)
    if ratio is not None:
        tasks, placement, members = lattice_chains(pending, ratio, with_free)
    else:
        # runs of neighbouring films, each warm-started along the run (solve_side_run), cut
        # by side_runs: the same runs whatever the number of workers, so the same bits
        tasks, placement = [], []
        for key, (bearing, geometry, films, _) in pending.items():
            side_tasks_k, order = run_tasks(bearing, geometry, films, with_free,
                                            side_runs(films.size))
            tasks += side_tasks_k
            placement += [(key, idx) for idx in order]
    n_workers = resolve_workers(workers, sum(len(t[2]) for t in tasks))
    # the costliest runs first (thinnest films: most energy sweeps), for the pool's balance
    first = sorted(range(len(tasks)), key=lambda k: min(tasks[k][2]))
    runs = parallel_map(solve_side_run, [tasks[k] for k in first], workers=n_workers,
                        progress=progress, description="bearing curve")
    if ratio is not None:
        solved = {}  # (side group, lattice index or edge film) -> row
        for k, rows in zip(first, runs):
            group, ids = placement[k]
            solved.update({(group, i): row for i, row in zip(ids, rows) if i is not None})
        points = {key: np.array([solved[(group, i)] for i in ids]).reshape(-1, n_rows)
                  for key, (group, ids) in members.items()}
    else:
        points = {key: np.full((p[2].size, n_rows), np.nan) for key, p in pending.items()}
        for k, rows in zip(first, runs):
            key, idx = placement[k]
            points[key][idx] = rows
    if cache is not None:
        for key, (bearing, _, films, _) in pending.items():
            columns = POINT_COLUMNS + (FLOODED_COLUMNS if bearing.oil_supply is None else ())
            cache.put(key, _points_entry(films, points[key][:, :len(columns)], columns))
    return points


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
        e in [MIN_EDGE_FRACTION, 0.5) (:func:`thrustdyn.bearing.positions.check_edge_fraction`):
        the smallest film of the table is e·cl.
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
    return compute_curves_many([bearing], n_positions, workers, cache_dir, progress, tilt_mode,
                               edge_fraction=edge_fraction, use_cache=use_cache)[0]


def compute_curves_many(
    bearings,
    n_positions: int = 41,
    workers: int | None = None,
    cache_dir=None,
    progress: bool = False,
    tilt_mode: str = "free",
    *,
    edge_fraction: float = DEFAULT_EDGE_FRACTION,
    use_cache: bool = True,
) -> list[BearingCurves]:
    """:func:`compute_curves` of several bearings, every pad solution in one pool.

    The runs of all the bearings' sides share the workers (no per-curve pool, no per-curve
    tail where a worker waits for the other); a side shared by several bearings (same pads
    and operating point) is solved once.

    Parameters
    ----------
    bearings : sequence of DoubleSidedBearing
        The bearings and their operating points.
    n_positions, workers, cache_dir, progress, tilt_mode, edge_fraction, use_cache
        As :func:`compute_curves`.

    Returns
    -------
    list of BearingCurves
        In the order of ``bearings``.
    """
    if tilt_mode not in TILT_MODES:
        raise InputError("tilt_mode", tilt_mode, f"must be one of {TILT_MODES}")
    check_edge_fraction(edge_fraction)
    requests = []
    ratio = None
    for bearing in bearings:
        check_supply_fills_a_film(bearing)
        # each side's films: nodes of a lattice common to every clearance, covering the
        # direct films x and the reverse films cl − x of the float; each side with its own
        # supply (a stated split of the bearing's flow)
        lattice, _, ratio = film_lattice(bearing.clearance_m, n_positions, edge_fraction)
        edge = position_grid(bearing.clearance_m, n_positions, edge_fraction * bearing.clearance_m)
        # the float's first and last positions are films of the tables, so the force law's
        # domain is the positions' (off the lattice, each warm-started from its inner node)
        films = np.concatenate([[edge[0]], lattice[(lattice > edge[0] * (1 + 1e-9))
                                                   & (lattice < edge[-1] * (1 - 1e-9))],
                                [edge[-1]]])
        if bearing.identical_sides:
            requests.append((bearing, [(bearing.direct, films, bearing)]))
        else:
            requests.append((bearing, [(bearing.direct, films, bearing.side_bearing("direct")),
                                       (bearing.reverse_geometry, films,
                                        bearing.side_bearing("reverse"))]))
    all_points = _side_points(requests, workers=workers, progress=progress,
                              cache_dir=cache_dir, use_cache=use_cache,
                              with_free=(tilt_mode == "free"), ratio=ratio)
    all_points = _with_starved_branches(requests, all_points, tilt_mode == "free", workers,
                                        progress, cache_dir, use_cache)
    cache = ResultCache(cache_dir) if use_cache else None
    return [_curves_from_points(bearing, sides, points, n_positions, edge_fraction, tilt_mode,
                                cache)
            for (bearing, sides), points in zip(requests, all_points)]


def _curves_from_points(bearing, sides, points, n_positions, edge_fraction, tilt_mode,
                        cache=None):
    """BearingCurves of one bearing from its sides' (films, point table, onset film or None)
    (with a supply, each side's flooded films extended by its starved branch,
    :func:`_with_starved_branches`), its tables carrying their splines (stored in the cache,
    :func:`side_table_with_splines`)."""
    cl = bearing.clearance_m
    x = position_grid(cl, n_positions, edge_fraction * cl)
    side_films, points, onsets, folds = zip(*points)
    # a directed side whose film ends inside the grid at its starved branch's fold is dry beyond
    dry = [bool(fold) and _directed(side) and films_i[-1] < grid[-1]
           for (_, grid, side), films_i, fold in zip(sides, side_films, folds)]
    try:
        direct = side_table_from_points(bearing.direct, side_films[0], points[0], bearing.pivot,
                                        tilt_mode, onset_film_m=onsets[0], dry_beyond=dry[0])
        reverse = direct if bearing.identical_sides else side_table_from_points(
            bearing.reverse_geometry, side_films[1], points[1], bearing.pivot, tilt_mode,
            onset_film_m=onsets[1], dry_beyond=dry[1])
        direct = side_table_with_splines(direct, cache)
        reverse = direct if bearing.identical_sides else side_table_with_splines(reverse, cache)
    except FilmClosureError as error:  # cold oil: the pads fail for its viscosity, not a film
        cold = bearing.lubricant.too_viscous(
            bearing.inlet_temperature_K,
            f"the pad solver found no film equilibrium of {bearing.direct.name} there "
            f"({str(error).split('; ', 1)[-1]})")
        if cold is None:
            raise
        raise cold from None
    unsolved = sorted({float(h) for films_i, pts in zip(side_films, points)
                       for h, row in zip(films_i, pts) if not np.all(np.isfinite(row))})
    tables = [direct, reverse]
    # a supplied side's table ends where its starved branch ends (films past it: no equilibrium)
    starved_beyond = sorted({float(h) for (_, films_i, _), table in zip(sides, tables)
                             for h in films_i if h > table.film_m[-1]}) if _directed(bearing) else []
    inputs = {**bearing.describe(), "n_positions": int(n_positions),
              "edge_fraction": float(edge_fraction), "tilt_mode": tilt_mode,
              "code": bearing_code_fingerprint(), "unsolved_films_m": unsolved}
    if _directed(bearing):
        inputs["starved_films_m"] = starved_beyond  # grid films beyond each side's starved branch
        inputs["side_film_limit_m"] = [float(t.film_m[-1]) for t in tables]
        # per side (direct, reverse): the film at the onset of starvation, None if not starved
        inputs["onset_films_m"] = [None if h is None else float(h) for h in
                                   (tuple(onsets) * 2 if bearing.identical_sides else onsets)]
    curves = BearingCurves(clearance_m=cl, direct=direct, reverse=reverse, position_m=x,
                           tilt_mode=tilt_mode, inputs=inputs)
    inside = (x >= curves.x_min_m) & (x <= curves.x_max_m)
    position = x[inside]
    if _directed(bearing):
        if not curves.x_max_m > curves.x_min_m:  # the films end before meeting, not at folds
            _raise_no_common_film(bearing, direct, reverse)
        inputs["dead_band_m"] = curves.dead_band_m and list(curves.dead_band_m)
        # the films' ends (the jumps of F) and the force law's ends are positions of the curves
        ends = [curves.x_min_m, curves.x_max_m] + [
            t.position_m[-1] if k == 0 else cl - t.position_m[-1]
            for k, t in enumerate(tables) if t.dry_beyond]
        position = np.unique(np.concatenate([position, [e for e in ends
                                                         if curves.x_min_m <= e <= curves.x_max_m]]))
    return BearingCurves(clearance_m=cl, direct=direct, reverse=reverse, position_m=position,
                         tilt_mode=tilt_mode, inputs=inputs)


ONSET_MERGE_FRACTION = 0.05
"""A flooded grid film closer to the onset of starvation than this fraction of the grid step
below it is replaced by the onset node (two nearly coincident nodes would make the flooded
piece's end slope a difference of solver noise)."""


def _with_starved_branches(requests, all_points, with_free, workers, progress, cache_dir,
                           use_cache):
    """Every side's (films, points, onset film or None): a flooded side's as solved; a supplied
    side starving inside the float its flooded films from the thinnest up, the onset of
    starvation as a node and the starved branch from it (side_curve.starved_side_branch,
    cached), the branches not in the cache solved together in one pool (parallel_map)."""
    cache = ResultCache(cache_dir) if use_cache else None
    out, pending = [], {}  # pending: branch key -> (task, [(r, i, flooded indices), ...])
    no_film = {}  # (r, i) of uniform-layer sides without a fed film on their grid
    for r, ((bearing, sides), points) in enumerate(zip(requests, all_points)):
        out.append([])
        for i, ((geometry, films, side), pts) in enumerate(zip(sides, points)):
            films = np.asarray(films, dtype=float)
            out[r].append((films, pts, None, False))
            if not _directed(side):
                continue
            ok = np.all(np.isfinite(pts), axis=1)
            fed_lo = None
            if not ok.any() and side.oil_supply.inlet_layer == "uniform-thickness" and films.size > 1:
                # the uniform layer starves the hungriest row at thinner films than the
                # film-fraction inlet: the onset may lie between the thinnest film (a film too
                # thin for the pad) and the next, where the grid has no fed film
                fed_lo = fed_film_between(side, geometry, float(films[0]), float(films[1]))
                if fed_lo is None:  # starved from the thinnest film on: the branch from there
                    fed_lo = float(films[0])
            if not ok.any() and fed_lo is None:
                raise InputError("flow_l_min", _bearing_flow_l_min(bearing), (
                    f"the supply is too small for a film on the {_side_name(bearing, i)}: "
                    f"{_side_flow_l_min(side, geometry):.4g} l/min to that side starves its pads "
                    f"at every film of the float, even the thinnest ({m_to_um(films[0]):.4g} µm)"))
            if fed_lo is None:
                first = int(np.argmax(ok))
                last = first
                while last + 1 < films.size and ok[last + 1]:
                    last += 1
                if last == films.size - 1:  # flooded over the whole float
                    continue
                film_lo, film_hi, kept = float(films[last]), float(films[last + 1]), np.arange(first, last + 1)
            else:
                film_lo, film_hi, kept = fed_lo, max(fed_lo, float(films[1])), np.arange(0)
                no_film[(r, i)] = (bearing, i, side, geometry, films)
            from thrustdyn.pad.supply import STARVED_END_RTOL  # no scipy (a cached command)

            key = cache_key("side-starved-onset-branch", {
                "geometry": geometry, "lubricant": side.lubricant, "speed_rad_s": side.speed_rad_s,
                "inlet_temperature_K": side.inlet_temperature_K, "options": side.pad_options,
                "film_lo_m": film_lo, "film_hi_m": film_hi,
                "with_free": with_free, "oil_supply": side.oil_supply,
                "end_rtol": STARVED_END_RTOL,  # the branch's end located to this load
            })
            owner = (r, i, kept)
            if key in pending:
                pending[key][1].append(owner)
                continue
            hit = cache.get(key, POINT_COLUMNS + ("onset",)) if cache is not None else None
            if hit is not None:
                branch = (hit["film"], np.column_stack(
                    [hit[name] for name in POINT_COLUMNS]).reshape(-1, len(POINT_COLUMNS)),
                    bool(hit["onset"].any()) if hit["film"].size else False,
                    bool(hit.attrs.get("ends_at_fold", 0)))
                _join_branch(out, owner, branch)
                continue
            pending[key] = ((side, geometry, film_lo, film_hi, with_free), [owner])
    if pending:
        tasks = [task for task, _ in pending.values()]
        branches = parallel_map(starved_side_branch, tasks,
                                workers=resolve_workers(workers, len(tasks)), progress=progress,
                                description="starved branch")
        for (key, (_, owners)), branch in zip(pending.items(), branches):
            if cache is not None:
                b_films, b_rows, has_onset, at_fold = branch
                ds = _points_entry(b_films, b_rows)
                ds.variables["onset"] = (("film",), ((np.arange(b_films.size) == 0)
                                                     & has_onset).astype(np.int8))
                ds.attrs["ends_at_fold"] = int(at_fold)
                cache.put(key, ds)
            for owner in owners:
                _join_branch(out, owner, branch)
    for (r, i), (bearing, index, side, geometry, films) in no_film.items():
        if out[r][i][0].size == 0:  # neither a fed film nor a starved branch on the float
            raise InputError("flow_l_min", _bearing_flow_l_min(bearing), (
                f"the supply is too small for a film on the {_side_name(bearing, index)}: "
                f"{_side_flow_l_min(side, geometry):.4g} l/min to that side starves its pads "
                f"at every film of the float, even the thinnest ({m_to_um(films[0]):.4g} µm)"))
    return out


ONSET_MERGE_FRACTION = 0.05
"""A flooded grid film closer to the onset of starvation than this fraction of the grid step
below it is replaced by the onset node (two nearly coincident nodes would make the flooded
piece's end slope a difference of solver noise)."""


def _join_branch(out, owner, branch):
    """Side (r, i) of ``out``: its flooded films (indices) then the starved branch."""
    r, i, flooded = owner
    films, points, _, _ = out[r][i]
    b_films, b_rows, has_onset, at_fold = branch
    if flooded.size == 0:  # no fed film of the grid (fed_film_between found the bracket)
        out[r][i] = (b_films, b_rows, float(b_films[0]) if has_onset else None, at_fold)
        return
    last = flooded[-1]
    if has_onset and flooded.size > 1 and (
            b_films[0] - films[last] < ONSET_MERGE_FRACTION * (films[last] - films[last - 1])):
        flooded = flooded[:-1]
    out[r][i] = (np.concatenate([films[flooded], b_films]),
                 np.concatenate([points[flooded], b_rows]),
                 float(b_films[0]) if has_onset else None, at_fold)


def _side_name(bearing, index: int) -> str:
    """'direct side of decamillo-2' (index 0), 'reverse side of ...' (1); 'direct and reverse
    side of ... (each)' when one table serves both."""
    if bearing.identical_sides:
        return f"direct and reverse side of {bearing.direct.name} (each)"
    side, geometry = (("direct", bearing.direct), ("reverse", bearing.reverse_geometry))[index]
    return f"{side} side of {geometry.name}"


def _side_flow_l_min(side_bearing, geometry) -> float:
    """The fresh oil of one side [l/min]."""
    return m3_s_to_l_min(side_bearing.oil_supply.flow_per_pad_m3_s(geometry.n_pads) * geometry.n_pads)


def check_supply_fills_a_film(bearing) -> None:
    """Refuse, before any pad solve, a directed supply too small for a film on a side.

    A starved pad's film is thinnest downstream of its pressure peak, where the film is the
    flat gap the supply fills, h_sat = Q_avail/Σ_i c_i (Ω r_i Δr/2) = 2Q_avail/(Ω r_m B)
    (``pad.cavitation.saturated_film_m``): if h_sat is below ``min_film_m`` no film of that side
    is admissible.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        With its supply (nothing to check when flooded or in a flooded housing).

    Raises
    ------
    InputError
        Naming the side and its flow [l/min] and h_sat [µm].
    """
    for index, name in enumerate(("direct", "reverse")):
        side = bearing.side_bearing(name)
        if not _directed(side):
            continue
        geometry = bearing.direct if index == 0 else bearing.reverse_geometry
        options = bearing.pad_options
        q = side.oil_supply.available_per_pad_m3_s(geometry.n_pads, options.carry_over)
        # the closed form, which saturated_film_m's trapezoid sum equals to round-off (no pad
        # grid: its sparse algebra would load scipy in a cached command)
        h_sat = 2.0 * q / (bearing.speed_rad_s * geometry.mean_radius_m * geometry.radial_width_m)
        if h_sat < options.min_film_m:
            raise InputError("flow_l_min", _bearing_flow_l_min(bearing), (
                f"the supply is too small for a film on the {name} side of {geometry.name}: "
                f"{_side_flow_l_min(side, geometry):.4g} l/min to that side fills a flat gap of "
                f"{m_to_um(h_sat):.4g} µm, below the smallest admissible film "
                f"{m_to_um(options.min_film_m):.4g} µm"))


def _bearing_flow_l_min(bearing) -> float:
    """The bearing's supply [l/min]: the sum of its two sides' supplies."""
    total = 0.0
    for side, geometry in (("direct", bearing.direct), ("reverse", bearing.reverse_geometry)):
        supply = bearing.side_supply(side)
        total += m3_s_to_l_min(supply.flow_per_pad_m3_s(geometry.n_pads) * geometry.n_pads)
    return total


def _raise_no_common_film(bearing, direct, reverse):
    cl = bearing.clearance_m
    h_dir, h_rev = direct.film_m[-1], reverse.film_m[-1]
    raise FilmClosureError(
        "flow_l_min", _bearing_flow_l_min(bearing), None,
        f"at this supply the direct side's table ends at {m_to_um(h_dir):.4g} µm and the "
        f"reverse side's at {m_to_um(h_rev):.4g} µm, where a solve gave a non-positive "
        "frozen-tilt squeeze damping (not a film; the films may go on beyond): the float "
        f"cl = {m_to_um(cl):.4g} µm has no tabulated "
        f"position for {m_to_um(h_dir):.4g} µm < x < {m_to_um(cl - h_rev):.4g} µm")
