"""The first-order tilting stiffness of a free-tilt pad set from its axial stiffness, against the
pad solves of a tilted collar (bearing.collar_tilting_stiffness, a second method)."""

import math

import pytest

from thrustdyn.bearing import collar_tilting_stiffness, compute_curves
from thrustdyn.bearing.tilting import pad_set_tilting_stiffness
from thrustdyn.case import build_bearing
from thrustdyn.pad.options import PadSolverOptions

FAST = PadSolverOptions(n_r=9, n_theta=11, thermal=False)


def test_pad_set_tilting_stiffness_is_the_limit_of_the_tilted_pad_solves():
    bearing = build_bearing("decamillo-1", clearance_um=260.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, lubricant="ISO VG32", pad_options=FAST)
    curves = compute_curves(bearing)
    x = 0.4 * bearing.clearance_m  # unequal films: the two sides differ
    solved = collar_tilting_stiffness(bearing, x)
    k_dir = -float(curves.direct.values("load_curve", x)[1])
    k_rev = -float(curves.reverse.values("load_curve", bearing.clearance_m - x)[1])
    assert pad_set_tilting_stiffness(bearing.direct, k_dir) == pytest.approx(
        solved.direct_Nm_rad, rel=0.01)
    assert pad_set_tilting_stiffness(bearing.reverse_geometry, k_rev) == pytest.approx(
        solved.reverse_Nm_rad, rel=0.01)


def test_pad_set_tilting_stiffness_closed_form():
    geometry = build_bearing("decamillo-1", clearance_um=260.0, speed_rpm=14000.0,
                             inlet_temperature_C=55.0).direct
    assert geometry.n_pads >= 3
    # evenly spaced pads: Σ sin²(2πk/N + c) = N/2 whatever the axis
    for axis in (0.0, 0.3, 1.0):
        assert pad_set_tilting_stiffness(geometry, 1e9, axis) == pytest.approx(
            1e9 * geometry.pivot_radius_m ** 2 / 2, rel=1e-12)
    assert math.isfinite(pad_set_tilting_stiffness(geometry, 0.0))
