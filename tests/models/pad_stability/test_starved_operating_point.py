"""A starved bearing's pad-stability state: the pads on a tilt-stable equilibrium, and the
collar's static stiffness of the linear model against finite differences of the pad solves at
the same fixed supply, and against the bearing curves' equilibrium."""

import pytest

from thrustdyn.bearing import compute_curves, equilibrium_position
from thrustdyn.case import build_bearing
from thrustdyn.models.pad_stability import collar_impedance, pad_stability
from thrustdyn.models.pad_stability.operating_point import tilt_stable
from thrustdyn.pad import solve_pad_film

LOAD_N = 2000.0


@pytest.fixture(scope="module")
def starved():
    bearing = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
                            inlet_temperature_C=55, flow_l_min=1500)
    return bearing, pad_stability(bearing, rotor_mass_kg=213.0, load_N=LOAD_N)


def _side_stiffness_fd(bearing, state, rel=1e-4):
    """−N·dW/dh of one side by centred free-tilt THD pad solves at the side's fixed supply."""
    sb = bearing.side_bearing(state.side)
    dh = rel * state.film_m
    w = [solve_pad_film(state.geometry, sb.lubricant, film_m=state.film_m + s * dh,
                        speed_rad_s=sb.speed_rad_s, inlet_temperature_K=sb.inlet_temperature_K,
                        options=sb.pad_options, initial_guess=state.solution,
                        supply=sb.oil_supply).load_N for s in (1, -1)]
    return -state.n_pads * (w[0] - w[1]) / (2 * dh)


def test_starved_pads_sit_on_a_tilt_stable_equilibrium(starved):
    # a warm-started solve at 305 µm had jumped to a nearly flat pad (pitch 0.46 mrad, 110 N,
    # M_pitch stiffness −1.8e3 N·m/rad), whose tilt diverged at +1.1e3 1/s
    _, result = starved
    op = result.operating_point
    for side in op.sides:
        assert tilt_stable(side.K), side.side
        assert side.solution.inlet_fill_fraction < 1.0  # both sides starved at this supply
    assert op.direct.pad_load_N * op.direct.n_pads - op.reverse.pad_load_N * op.reverse.n_pads \
        == pytest.approx(LOAD_N, rel=1e-6)
    assert all(m.frequency_Hz > 0.0 or m.growth_rate_1_s < 0.0 for m in result.modes)


def test_static_collar_stiffness_is_the_fixed_supply_derivative(starved):
    bearing, result = starved
    op = result.operating_point
    k_fd = sum(_side_stiffness_fd(bearing, s) for s in op.sides)
    z0 = collar_impedance(result.system, 0.0).real
    assert k_fd > 0.0
    # frozen temperature (Z) vs re-settled THD (the differences): measured 1e-3
    assert z0 == pytest.approx(k_fd, rel=1e-2)


def test_the_curves_reach_the_state_the_pads_sit_in(starved):
    # the free-tilt side tables no longer end where the massless free pad's squeeze damping
    # changes sign (~288 µm here): they run to the starved branch's fold, so the curves carry
    # this supply and place the collar where the pad-stability solve does
    bearing, result = starved
    curves = compute_curves(bearing, n_positions=15, workers=1)
    assert curves.negative_damping_um is not None  # the sign change: reported, not the end
    x = equilibrium_position(curves, LOAD_N).x_m
    assert x == pytest.approx(result.operating_point.x_m, abs=1e-6)
