"""Bearing curves of many operating points from side tables shared across them.

A side's pad solution at a pivot film depends on the pads, the oil, the speed, the pad solver's
options and the inlet temperature, never on the bearing's axial float: the float only says
which films the two sides see at a collar position (h_dir = x, h_rev = cl − x). Studies that
sample the floats and the inlet temperature (the built-in Monte Carlo ``rig-tolerances``)
therefore need one family of side tables per pad set, not one per point: this module solves
each pad set once on a *node grid* of films and inlet temperatures spanning the points, and
builds each point's curves from its own films and temperature by interpolating the node
tables, then exactly as :func:`thrustdyn.bearing.compute_curves` does from solved points.

Interpolation (of every column of ``compute.POINT_COLUMNS``: load, frozen and free damping,
minimum film, peak pressure, peak temperature, Reynolds number): in the film, a not-a-knot
cubic spline of log(value) against log(film) on log-spaced films (a film force grows like
1/h², so its logarithm is nearly linear in log h); in the inlet temperature, the Lagrange
polynomial of log(value) through equally spaced nodes (the oil's viscosity is nearly
exponential in temperature, Walther's law). The accuracy is stated in
:data:`STATED_RTOL` and checked by the tests against solved points away from the nodes.

Only flooded pad sets are interpolated (a directed supply's starved branch ends at a fold
whose film depends on the supply: no smooth table across points); a pad set whose node tables
have a pad-solver failure, or a point outside its node grid, falls back to its own solves
(:func:`thrustdyn.bearing.compute_curves`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from thrustdyn.errors import InputError

STATED_RTOL = 2e-4
"""Stated accuracy of the interpolated side points (relative, every column), on the default
node grid (:data:`DEFAULT_FILMS` log-spaced films, temperature nodes at most 2.5 K apart),
THD pads 21 × 31: the tests check it against solved points between the nodes."""

DEFAULT_FILMS = 33
"""Log-spaced films of a node table by default."""


@dataclasses.dataclass(frozen=True)
class NodeGrid:
    """The films and inlet temperatures a pad set's side tables are solved at.

    Attributes
    ----------
    films_m : numpy.ndarray
        Ascending pivot films, log-spaced [m].
    temperatures_K : numpy.ndarray
        Ascending inlet temperatures, equally spaced (one: no interpolation in temperature) [K].
    """

    films_m: np.ndarray
    temperatures_K: np.ndarray

    def covers(self, films_m, temperature_K: float) -> bool:
        """Whether films and a temperature lie inside the grid (no extrapolation).

        Parameters
        ----------
        films_m : array_like
            Films [m].
        temperature_K : float
            Inlet temperature [K].

        Returns
        -------
        bool
        """
        films = np.asarray(films_m, dtype=float)
        t = self.temperatures_K
        inside_t = (t.size == 1 and temperature_K == t[0]) or (
            t.size > 1 and t[0] <= temperature_K <= t[-1])
        slack = 1e-12 * self.films_m[-1]  # a position grid's ends, to round-off
        return bool(inside_t and films.min() >= self.films_m[0] - slack
                    and films.max() <= self.films_m[-1] + slack)


def pad_set_key(bearing, geometry) -> str:
    """Key of what a side's pad solutions depend on besides the film and inlet temperature.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The side's bearing (``DoubleSidedBearing.side_bearing``).
    geometry : PadGeometry
        The side's pads.

    Returns
    -------
    str
    """
    from thrustdyn.bearing.cache import cache_key

    return cache_key("node-table-pad-set", {
        "geometry": geometry, "lubricant": bearing.lubricant,
        "speed_rad_s": bearing.speed_rad_s, "options": bearing.pad_options,
        "oil_supply": bearing.oil_supply})


def _sides(bearing):
    """(geometry, side bearing) of each distinct side of a bearing."""
    if bearing.identical_sides:
        return [(bearing.direct, bearing)]
    return [(bearing.direct, bearing.side_bearing("direct")),
            (bearing.reverse_geometry, bearing.side_bearing("reverse"))]


def _interpolable(bearing) -> bool:
    return bearing.oil_supply is None or not bearing.oil_supply.directed


def node_grids(bearings, *, n_films: int = DEFAULT_FILMS, n_temperatures: int = 5,
               edge_fraction: float | None = None) -> dict:
    """The node grid of every flooded pad set of some bearings: films from the thinnest
    film of the tightest float to the thickest of the widest, temperatures over the bearings'
    inlet temperatures.

    Parameters
    ----------
    bearings : iterable of DoubleSidedBearing
        The operating points (e.g. every point of a study).
    n_films : int
        Log-spaced films (>= 8).
    n_temperatures : int
        Equally spaced inlet temperatures (>= 2; one node where every bearing has the same).
    edge_fraction : float, optional
        e of :func:`thrustdyn.bearing.compute_curves` (default its default).

    Returns
    -------
    dict
        :func:`pad_set_key` -> :class:`NodeGrid`.

    Raises
    ------
    InputError
        Too few films or temperatures.
    """
    from thrustdyn.bearing.compute import DEFAULT_EDGE_FRACTION

    if int(n_films) != n_films or n_films < 8:
        raise InputError("n_films", n_films, "need an integer >= 8")
    if int(n_temperatures) != n_temperatures or n_temperatures < 2:
        raise InputError("n_temperatures", n_temperatures, "need an integer >= 2")
    e = DEFAULT_EDGE_FRACTION if edge_fraction is None else edge_fraction
    spans: dict[str, list] = {}
    for bearing in bearings:
        if not _interpolable(bearing):
            continue
        cl = bearing.clearance_m
        for geometry, side in _sides(bearing):
            span = spans.setdefault(pad_set_key(side, geometry), [np.inf, -np.inf, set()])
            span[0] = min(span[0], e * cl)
            span[1] = max(span[1], (1.0 - e) * cl)
            span[2].add(float(side.inlet_temperature_K))
    grids = {}
    for key, (lo, hi, temps) in spans.items():
        temps = sorted(temps)
        t = np.array(temps[:1]) if len(temps) == 1 else np.linspace(temps[0], temps[-1],
                                                                      int(n_temperatures))
        grids[key] = NodeGrid(np.geomspace(lo, hi, int(n_films)), t)
    return grids


def _node_requests(bearings, grids) -> tuple[list, list]:
    """The side-point requests of every node (``compute._side_points``) and their
    (pad set key, temperature index)."""
    requests, where, seen = [], [], set()
    for bearing in bearings:
        if not _interpolable(bearing):
            continue
        for geometry, side in _sides(bearing):
            key = pad_set_key(side, geometry)
            if key in seen or key not in grids:
                continue
            seen.add(key)
            grid = grids[key]
            for j, temperature in enumerate(grid.temperatures_K):
                at = side.with_changes(inlet_temperature_K=float(temperature))
                requests.append((at, [(geometry, grid.films_m, at)]))
                where.append((key, j))
    return requests, where


def solve_node_tables(bearings, grids, *, workers=None, cache_dir=None, progress=False,
                      with_free: bool = True) -> dict:
    """Solve (or read from the cache) the node tables of the pad sets of some bearings, every
    node's warm-started runs of films in one pool.

    Parameters
    ----------
    bearings : iterable of DoubleSidedBearing
        Bearings naming the pad sets (one per pad set is enough).
    grids : dict
        :func:`node_grids`.
    workers : int, optional
        Processes (None: all cores, 1: serial); inside
        :func:`thrustdyn.bearing.parallel.parallel_scope` the scope's pool.
    cache_dir : path, optional
        Folder of the on-disk cache.
    progress : bool
        A progress bar.
    with_free : bool
        Also the free-tilt damping.

    Returns
    -------
    dict
        Pad set key -> (n_temperatures, n_films, len(POINT_COLUMNS)) points.
    """
    from thrustdyn.bearing.compute import _side_points

    requests, where = _node_requests(list(bearings), grids)
    if not requests:
        return {}
    points = _side_points(requests, workers=workers, progress=progress, cache_dir=cache_dir,
                          use_cache=True, with_free=with_free)
    out: dict[str, list] = {}
    for (key, j), sides in zip(where, points):
        out.setdefault(key, [None] * grids[key].temperatures_K.size)[j] = sides[0]
    return {key: np.stack(rows) for key, rows in out.items()}


def interpolate_node_points(grid: NodeGrid, points: np.ndarray, films_m,
                            temperature_K: float) -> np.ndarray:
    """A side's points at its films and inlet temperature from its node tables.

    log(value) by a not-a-knot cubic spline in log(film) at each temperature node over the
    films solved at every node, then by the Lagrange polynomial through the temperature nodes
    (a column with a value <= 0 is interpolated as it is, not by its logarithm).

    Parameters
    ----------
    grid : NodeGrid
        The nodes.
    points : numpy.ndarray
        (n_temperatures, n_films, n_columns) node points (rows of NaN where the pad solver
        failed).
    films_m : array_like
        Films inside the grid [m].
    temperature_K : float
        Inlet temperature inside the grid [K].

    Returns
    -------
    numpy.ndarray
        (len(films_m), n_columns): rows of NaN at films outside the node films solved at
        every temperature (:func:`solved_span`), as the pad solver leaves a film it could not
        carry.

    Raises
    ------
    InputError
        Films or temperature outside the grid, or fewer than 4 node films solved.
    """
    from scipy.interpolate import CubicSpline

    if not grid.covers(films_m, temperature_K):
        raise InputError("films_m", temperature_K, "outside the node grid (no extrapolation)")
    films = np.asarray(films_m, dtype=float)
    span = solved_span(points)
    if span is None:
        raise InputError("points", "non-finite", "the node tables have fewer than 4 films "
                         "solved at every temperature")
    lo, hi = span
    nodes, points = grid.films_m[lo:hi], points[:, lo:hi]
    positive = np.all(points > 0.0, axis=(0, 1))
    values = np.where(positive, np.log(np.where(points > 0.0, points, 1.0)), points)
    slack = 1e-12 * grid.films_m[-1]
    inside = (films >= nodes[0] - slack) & (films <= nodes[-1] + slack)
    at_films = CubicSpline(np.log(nodes), values, axis=1)(np.log(films[inside]))  # (n_T, n, c)
    t = grid.temperatures_K
    weights = np.ones(t.size)
    for j in range(t.size):  # Lagrange basis at the temperature
        for m in range(t.size):
            if m != j:
                weights[j] *= (temperature_K - t[m]) / (t[j] - t[m])
    rows = np.full((films.size, points.shape[2]), np.nan)
    rows[inside] = np.tensordot(weights, at_films, axes=(0, 0))
    rows[inside] = np.where(positive, np.exp(rows[inside]), rows[inside])
    return rows


def solved_span(points: np.ndarray) -> tuple[int, int] | None:
    """The node films [lo, hi) solved at every temperature node: the longest run of
    consecutive films whose rows are finite at every node (a closing film's pad solves fail
    at the thin end).

    Parameters
    ----------
    points : numpy.ndarray
        (n_temperatures, n_films, n_columns) node points.

    Returns
    -------
    (int, int) or None
        None when the run has fewer than 4 films.
    """
    ok = np.all(np.isfinite(points), axis=(0, 2))
    best, start = (0, 0), None
    for i, good in enumerate(np.append(ok, False)):
        if good and start is None:
            start = i
        elif not good and start is not None:
            if i - start > best[1] - best[0]:
                best = (start, i)
            start = None
    return best if best[1] - best[0] >= 4 else None


def curves_from_node_tables(bearing, grids, n_positions: int = 41, *, cache_dir=None,
                            tilt_mode: str = "free", edge_fraction: float | None = None,
                            node_points: dict | None = None):
    """The bearing's curves (as :func:`thrustdyn.bearing.compute_curves`) from its pad sets'
    node tables interpolated to its films and inlet temperature.

    Falls back to ``compute_curves`` (the bearing's own solves) for a directed supply, a pad
    set without a grid, a point outside its grid, or node tables with a pad-solver failure.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing at its operating point.
    grids : dict
        :func:`node_grids` (of points including this one).
    n_positions : int
        Collar positions (>= 5).
    cache_dir : path, optional
        Folder of the on-disk cache (the node tables are read from it, solved if missing).
    tilt_mode : {"free", "frozen"}
        As compute_curves.
    edge_fraction : float, optional
        As compute_curves (default its default).
    node_points : dict, optional
        Node points already at hand (:func:`solve_node_tables`), else read or solved here.

    Returns
    -------
    BearingCurves
        ``inputs["node_tables"]``: True where interpolated, False where solved.
    """
    from thrustdyn.bearing.compute import (
        DEFAULT_EDGE_FRACTION, _curves_from_points, compute_curves,
    )
    from thrustdyn.bearing.cache import ResultCache
    from thrustdyn.bearing.curves import TILT_MODES
    from thrustdyn.bearing.positions import position_grid

    if tilt_mode not in TILT_MODES:
        raise InputError("tilt_mode", tilt_mode, f"must be one of {TILT_MODES}")
    e = DEFAULT_EDGE_FRACTION if edge_fraction is None else edge_fraction
    cl = bearing.clearance_m
    films = position_grid(cl, n_positions, e * cl)

    def solved():
        curves = compute_curves(bearing, n_positions, workers=1, cache_dir=cache_dir,
                                tilt_mode=tilt_mode, edge_fraction=e)
        return dataclasses.replace(curves, inputs={**curves.inputs, "node_tables": False})

    if not _interpolable(bearing):
        return solved()
    sides = _sides(bearing)
    keys = [pad_set_key(side, geometry) for geometry, side in sides]
    if any(k not in grids or not grids[k].covers(films, side.inlet_temperature_K)
           for k, (_, side) in zip(keys, sides)):
        return solved()
    if node_points is None or any(k not in node_points for k in keys):
        node_points = solve_node_tables([bearing], {k: grids[k] for k in keys}, workers=1,
                                        cache_dir=cache_dir, with_free=(tilt_mode == "free"))
    if any(solved_span(node_points[k]) is None for k in keys):
        return solved()
    points = [(films, interpolate_node_points(grids[k], node_points[k], films,
                                              side.inlet_temperature_K), None, False)
              for k, (_, side) in zip(keys, sides)]
    requests = [(geometry, films, side) for geometry, side in sides]
    cache = ResultCache(cache_dir)
    curves = _curves_from_points(bearing, requests, points, n_positions, e, tilt_mode, cache)
    return dataclasses.replace(curves, inputs={**curves.inputs, "node_tables": True})
