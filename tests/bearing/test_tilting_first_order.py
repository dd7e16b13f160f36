"""The collar tilting stiffness from the bearing curves (first-order limit, no pad solve)
against the tilted-pad solves' centred differences at two steps, extrapolated to a zero step
(Richardson: a second method whose own error is O(γ⁴))."""

import pytest

from thrustdyn.bearing import (
    collar_tilting_stiffness,
    compute_curves,
    first_order_collar_tilting_stiffness,
)
from thrustdyn.case import build_bearing
from thrustdyn.errors import InputError
from thrustdyn.pad.options import PadSolverOptions

THD = PadSolverOptions(n_r=9, n_theta=11, thermal=True)


def _richardson(bearing, x, axis):
    """Centred difference at the default step γ and at γ/2, extrapolated: (4·K(γ/2) − K(γ))/3
    per side, and the default step's own result."""
    at_step = collar_tilting_stiffness(bearing, x, axis_angle_rad=axis, use_cache=False)
    half = collar_tilting_stiffness(bearing, x, axis_angle_rad=axis, use_cache=False,
                                    tilt_step_rad=0.5 * at_step.tilt_step_rad)
    sides = [(4.0 * getattr(half, f) - getattr(at_step, f)) / 3.0
             for f in ("direct_Nm_rad", "reverse_Nm_rad")]
    return sides, at_step


@pytest.mark.parametrize("fraction, axis", [(0.5, 0.0), (0.4, 0.3)])
def test_first_order_tilting_stiffness_is_the_zero_step_limit(fraction, axis):
    bearing = build_bearing("decamillo-1", clearance_um=260.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, lubricant="ISO VG32", pad_options=THD)
    curves = compute_curves(bearing, 41, workers=1, use_cache=False)
    x = fraction * bearing.clearance_m
    (k_dir, k_rev), at_step = _richardson(bearing, x, axis)
    first = first_order_collar_tilting_stiffness(bearing, curves, x, axis_angle_rad=axis)
    # the default step's truncation error (≈ 1e-4 of K) is what the limit removes
    assert abs(at_step.total_Nm_rad / (k_dir + k_rev) - 1.0) > 3e-5
    assert first.direct_Nm_rad == pytest.approx(k_dir, rel=1e-5)
    assert first.reverse_Nm_rad == pytest.approx(k_rev, rel=1e-5)
    assert first.total_Nm_rad == first.direct_Nm_rad + first.reverse_Nm_rad
    assert first.tilt_step_rad == 0.0 and first.x_m == x
    assert first.direct_force_per_tilt_N_rad == 0.0 == first.reverse_force_per_tilt_N_rad
    assert first.direct_film_m == pytest.approx(x, rel=1e-12)  # rigid pivots: film = position
    assert first.reverse_film_m == pytest.approx(bearing.clearance_m - x, rel=1e-12)


def test_first_order_tilting_stiffness_refuses_a_position_outside_the_float():
    bearing = build_bearing("decamillo-1", clearance_um=260.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, lubricant="ISO VG32",
                            pad_options=PadSolverOptions(n_r=9, n_theta=11, thermal=False))
    curves = compute_curves(bearing, 11, workers=1, use_cache=False)
    with pytest.raises(InputError, match="x_m"):
        first_order_collar_tilting_stiffness(bearing, curves, bearing.clearance_m)
