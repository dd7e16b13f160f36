"""Bearing curves from shared side tables (bearing/node_tables.py) against the points' own pad
solves (a second method): at a node they are the solved values, between the nodes within the
stated accuracy; a point outside the grid, or a directed supply, is solved."""

import numpy as np
import pytest

from thrustdyn.bearing import compute_curves
from thrustdyn.bearing import node_tables as nt
from thrustdyn.bearing.compute import DEFAULT_EDGE_FRACTION, compute_side_points
from thrustdyn.bearing.positions import position_grid
from thrustdyn.case import build_bearing
from thrustdyn.errors import InputError
from thrustdyn.pad.options import PadSolverOptions
from thrustdyn.units import celsius_to_kelvin

THD = PadSolverOptions(n_r=11, n_theta=15)  # THD pads, a coarse grid (the tests' cost)


def bearing(clearance_um, inlet_C, name="decamillo-1", options=THD):
    return build_bearing(name, clearance_um=clearance_um, speed_rpm=14000.0,
                         inlet_temperature_C=inlet_C, lubricant="ISO VG32", pad_options=options)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return str(tmp_path_factory.mktemp("node-tables-cache"))


@pytest.fixture(scope="module")
def nodes(cache):
    corners = [bearing(cl, t) for cl in (234.0, 286.0) for t in (50.0, 60.0)]
    grids = nt.node_grids(corners, n_films=33, n_temperatures=5)
    return grids, nt.solve_node_tables(corners, grids, workers=1, cache_dir=cache)


def test_grid_spans_the_points_floats_and_temperatures(nodes):
    grids, _ = nodes
    (grid,) = grids.values()  # identical sides, one pad set
    assert grid.films_m[0] == pytest.approx(DEFAULT_EDGE_FRACTION * 234e-6, rel=1e-12)
    assert grid.films_m[-1] == pytest.approx((1 - DEFAULT_EDGE_FRACTION) * 286e-6, rel=1e-12)
    np.testing.assert_allclose(np.diff(np.log(grid.films_m)),
                               np.log(grid.films_m[1] / grid.films_m[0]), rtol=1e-9)
    np.testing.assert_allclose(grid.temperatures_K,
                               celsius_to_kelvin(np.array([50.0, 52.5, 55.0, 57.5, 60.0])))


def test_at_the_nodes_the_interpolation_returns_the_solved_points(nodes):
    grids, points = nodes
    ((key, grid),) = grids.items()
    lo, hi = nt.solved_span(points[key])
    films = grid.films_m[lo:hi]
    got = nt.interpolate_node_points(grid, points[key], films, grid.temperatures_K[1])
    np.testing.assert_allclose(got, points[key][1, lo:hi], rtol=1e-12)


@pytest.mark.parametrize("clearance_um, inlet_C", [(251.0, 53.3), (279.0, 58.9)])
def test_between_the_nodes_within_the_stated_accuracy(nodes, cache, clearance_um, inlet_C):
    """Pad load and squeeze damping (frozen and free tilt) and the peak temperature within
    STATED_RTOL of the point's own pad solves at its own films; the films the pad solver
    carries agree but for at most the thinnest one."""
    grids, points = nodes
    b = bearing(clearance_um, inlet_C)
    films = position_grid(b.clearance_m, 21, DEFAULT_EDGE_FRACTION * b.clearance_m)
    solved = compute_side_points(b, [(b.direct, films)], workers=1, cache_dir=cache)[0]
    key = nt.pad_set_key(b, b.direct)
    got = nt.interpolate_node_points(grids[key], points[key], films, b.inlet_temperature_K)
    both = np.all(np.isfinite(got), axis=1) & np.all(np.isfinite(solved), axis=1)
    assert np.count_nonzero(np.all(np.isfinite(solved), axis=1) & ~both) <= 1
    assert both.sum() >= 19
    for column in (0, 1, 2, 5):  # load, frozen and free damping, T_max
        np.testing.assert_allclose(got[both, column], solved[both, column], rtol=nt.STATED_RTOL)


def test_curves_follow_the_solved_curves(nodes, cache):
    grids, _ = nodes
    b = bearing(262.0, 56.1)
    got = nt.curves_from_node_tables(b, grids, 21, cache_dir=cache)
    solved = compute_curves(b, 21, workers=1, cache_dir=cache)
    assert got.inputs["node_tables"] is True
    x = np.linspace(0.2, 0.8, 13) * b.clearance_m
    f_got, k_got = got.force(x)
    f_solved, k_solved = solved.force(x)
    scale = float(np.max(np.abs(f_solved)))
    np.testing.assert_allclose(f_got, f_solved, atol=nt.STATED_RTOL * scale)
    np.testing.assert_allclose(k_got, k_solved, rtol=1e-3)
    np.testing.assert_allclose(got.damping(x)[0], solved.damping(x)[0], rtol=nt.STATED_RTOL)


def test_outside_the_grid_or_directed_the_point_is_solved(nodes, cache):
    grids, _ = nodes
    hot = bearing(262.0, 61.0)  # above the grid's temperatures
    assert nt.curves_from_node_tables(hot, grids, 9, cache_dir=cache).inputs["node_tables"] \
        is False
    key = next(iter(grids))
    with pytest.raises(InputError, match="outside the node grid"):
        nt.interpolate_node_points(grids[key], nodes[1][key], [1e-4], hot.inlet_temperature_K)


def test_node_grids_refuse_too_few_nodes():
    with pytest.raises(InputError, match="n_temperatures"):
        nt.node_grids([bearing(260.0, 55.0)], n_temperatures=1)
    with pytest.raises(InputError, match="n_films"):
        nt.node_grids([bearing(260.0, 55.0)], n_films=4)
