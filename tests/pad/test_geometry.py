"""Pad geometry validation and the paper's Table 3 parameter sets."""

import math

import pytest

from thrustdyn.errors import InputError
from thrustdyn.pad import PadGeometry, PadSolverOptions, pad_grid
from thrustdyn.case import build_pad_geometry


def test_table3_parameter_sets():
    b1, b2 = build_pad_geometry("decamillo-1"), build_pad_geometry("decamillo-2")
    assert (b1.n_pads, b2.n_pads) == (6, 8)
    assert b1.outer_radius_m == pytest.approx(0.1335) and b1.inner_radius_m == pytest.approx(0.067)
    assert b1.radial_width_m == pytest.approx(0.0665)  # Table 3 pad width 66.5 mm
    assert (b1.pad_angle_deg, b2.pad_angle_deg) == (50.88, 38.18)
    assert b1.pivot_theta_rad == pytest.approx(0.6 * math.radians(50.88))
    assert (b1.pad_inertia_kg_m2, b2.pad_inertia_kg_m2) == (1.291e-3, 6.763e-4)
    assert b1.pivot_radius_m == pytest.approx(0.5 * (0.1335 + 0.067))


def test_unknown_bearing():
    with pytest.raises(InputError, match="bearing"):
        build_pad_geometry("nope")


BASE = dict(n_pads=6, inner_radius_m=0.067, outer_radius_m=0.1335, pad_angle_deg=50.88)


@pytest.mark.parametrize(
    "change, field",
    [
        (dict(n_pads=8, pad_angle_deg=50.0), "do not fit"),
        (dict(inner_radius_m=0.2), "inner_radius_m"),
        (dict(inner_radius_m=0.1335), "inner_radius_m"),
        (dict(pivot_offset=0.0), "pivot_offset"),
        (dict(pivot_offset=1.0), "pivot_offset"),
        (dict(outer_radius_m=-1.0), "outer_radius_m"),
        (dict(pad_angle_deg=0.0), "pad_angle_deg"),
        (dict(pad_angle_deg=60.0), "do not fit"),  # 6 × 60° = 360°: no room for the grooves
        (dict(pivot_offset=1.2), "pivot_offset"),
        (dict(pivot_offset=-0.1), "pivot_offset"),
        (dict(pivot_radial_fraction=0.0), "pivot_radial_fraction"),
        (dict(pivot_radial_fraction=1.0), "pivot_radial_fraction"),
        (dict(n_pads=0), "n_pads"),
    ],
)
def test_impossible_geometry_is_rejected(change, field):
    with pytest.raises(InputError, match=field):
        PadGeometry(**{**BASE, **change})


def test_extra_field_and_options_rejected():
    with pytest.raises(InputError, match="colour"):
        PadGeometry(**BASE, colour="red")
    with pytest.raises(InputError, match="n_r"):
        PadSolverOptions(n_r=2)


def test_grid_nodes_on_edges_and_area():
    g = build_pad_geometry("decamillo-1")
    grid = pad_grid(g, PadSolverOptions(n_r=11, n_theta=13))
    assert grid.r_m[0] == g.inner_radius_m and grid.r_m[-1] == g.outer_radius_m
    assert grid.theta_rad[0] == 0.0 and grid.theta_rad[-1] == pytest.approx(g.pad_angle_rad)
    # trapezoidal area of a sector is exact (integrand r is linear in r)
    assert grid.integrate(1.0) == pytest.approx(g.pad_area_m2, rel=1e-12)
