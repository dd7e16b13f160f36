"""The onset of starvation as a node of a supplied side's table: the demand equals the supply
there, and the curves' stiffness on both sides of the kink equals the fixed-supply derivative of
direct pad solves (and the pad-stability model's static impedance). Before the onset was a node,
one C² spline ran across the kink and the centred stiffness came out 36 % too high."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from thrustdyn.bearing import compute_curves
from thrustdyn.bearing.interpolation import LogLogCurve
from thrustdyn.case import build_bearing
from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability import collar_impedance, pad_stability
from thrustdyn.pad import solve_pad_film

POINT = dict(clearance_um=260.0, speed_rpm=14000.0, inlet_temperature_C=55.0)
FLOODED_ACCURACY = 1e-3
"""Stiffness of the 41-position curves vs centred differences of pad solves on the flooded
piece (measured below 1e-5)."""
STARVED_ACCURACY = {1: 0.03, 3: 0.01}
"""The same on the starved branch, between its nodes k and k + 1 after the onset: the branch
bends most just after the onset (measured 1.9 % and 0.01 %)."""


@pytest.fixture(scope="module")
def fed(tmp_path_factory):
    # the film-fraction inlet, whose onset is where the flooded film's inflow equals the supply
    bearing = build_bearing("decamillo-2", flow_l_min=800.0, inlet_layer="film-fraction", **POINT)
    curves = compute_curves(bearing, n_positions=41, workers=1,
                            cache_dir=tmp_path_factory.mktemp("cache"))
    return bearing, curves


def _solve(bearing, film_m, guess=None):
    sb = bearing.side_bearing("direct")
    return solve_pad_film(bearing.direct, sb.lubricant, film_m=film_m, speed_rad_s=sb.speed_rad_s,
                          inlet_temperature_K=sb.inlet_temperature_K, options=sb.pad_options,
                          supply=sb.oil_supply, initial_guess=guess)


def _side_stiffness_fd(bearing, film_m, rel=1e-4):
    """−N·dW/dh of a side by centred free-tilt THD pad solves at its fixed supply."""
    s0 = _solve(bearing, film_m)
    dh = rel * film_m
    w = [_solve(bearing, film_m + s * dh, s0).load_N for s in (1, -1)]
    return -bearing.direct.n_pads * (w[0] - w[1]) / (2 * dh)


def test_the_onset_node_is_where_the_flooded_demand_equals_the_supply(fed):
    bearing, curves = fed
    h_on = curves.inputs["onset_films_m"][0]
    assert h_on in curves.direct.film_m  # a node of the table, inside it
    assert curves.direct.film_m[0] < h_on < curves.direct.film_m[-1]
    assert curves.direct.onset_position_m == h_on  # rigid pivots: position = film
    sb = bearing.side_bearing("direct")
    flooded = solve_pad_film(bearing.direct, sb.lubricant, film_m=h_on, speed_rad_s=sb.speed_rad_s,
                             inlet_temperature_K=sb.inlet_temperature_K, options=sb.pad_options)
    q_avail = sb.oil_supply.available_per_pad_m3_s(bearing.direct.n_pads,
                                                   sb.pad_options.carry_over)
    assert flooded.flow_demand_m3_s == pytest.approx(q_avail, rel=1e-6)


def test_centred_stiffness_is_the_fixed_supply_derivative(fed):
    bearing, curves = fed
    x = 0.5 * curves.clearance_m  # both sides flooded, 3 µm below the onset
    assert x < curves.inputs["onset_films_m"][0]
    k_fd = 2 * _side_stiffness_fd(bearing, x)
    assert float(curves.stiffness(x)) == pytest.approx(k_fd, rel=FLOODED_ACCURACY)


@pytest.mark.parametrize("node", sorted(STARVED_ACCURACY))
def test_stiffness_on_the_starved_branch_is_the_fixed_supply_derivative(fed, node):
    bearing, curves = fed
    films = curves.direct.film_m
    branch = films[films >= curves.inputs["onset_films_m"][0]]
    assert branch.size >= node + 2
    x = 0.5 * (branch[node] + branch[node + 1])  # the direct side between two starved nodes
    assert _solve(bearing, x).inlet_fill_fraction < 1.0
    k_fd = _side_stiffness_fd(bearing, x) + _side_stiffness_fd(bearing, curves.clearance_m - x)
    assert float(curves.stiffness(x)) == pytest.approx(k_fd, rel=STARVED_ACCURACY[node])


def test_centred_stiffness_is_the_pad_stability_static_impedance(fed):
    bearing, curves = fed
    result = pad_stability(bearing, rotor_mass_kg=213.0, load_N=0.0)
    z0 = collar_impedance(result.system, 0.0).real
    # frozen film temperature in Z vs the re-settled THD of the curves: measured 1.5 %
    assert z0 == pytest.approx(float(curves.stiffness(0.5 * curves.clearance_m)), rel=0.02)


def test_a_kinked_power_law_is_reproduced_in_two_pieces():
    """y = s⁻² below s = 1, y = s⁻⁶ above: each piece is a line in log-log form, reproduced
    exactly, with the one-sided slopes (closed form); across the kink one spline is not."""
    s = np.linspace(0.5, 1.6, 12)
    s = np.unique(np.concatenate([s, [1.0]]))
    y = np.where(s <= 1.0, s ** -2.0, s ** -6.0)
    curve = LogLogCurve(s, y, kinks=(1.0,))
    probe = np.array([0.63, 0.97, 1.04, 1.5])
    value, slope = curve(probe)
    exact_slope = np.where(probe <= 1.0, -2.0 * probe ** -3.0, -6.0 * probe ** -7.0)
    np.testing.assert_allclose(value, np.where(probe <= 1.0, probe ** -2.0, probe ** -6.0),
                               rtol=1e-12)
    np.testing.assert_allclose(slope, exact_slope, rtol=1e-10)
    one_piece = LogLogCurve(s, y)(probe)[1]
    assert abs(one_piece[1] / exact_slope[1] - 1.0) > 0.05


def test_without_kinks_the_interpolant_is_the_one_spline():
    s = np.geomspace(1e-5, 2e-4, 9)
    y = 3.0 * s ** -2.1 * (1 + 0.1 * np.sin(s * 1e4))
    spline = CubicSpline(np.log(s), np.log(y))
    probe = np.geomspace(1.1e-5, 1.9e-4, 7)
    curve = LogLogCurve(s, y)
    # the same cubic as scipy's not-a-knot spline (built independently: to round-off)
    scale = np.abs(spline.c).max(axis=1, keepdims=True)
    assert np.all(np.abs(curve._coef - spline.c) <= 1e-12 * scale)
    np.testing.assert_array_equal(curve._breaks, spline.x)
    np.testing.assert_allclose(curve(probe)[0], np.exp(spline(np.log(probe))), rtol=1e-13)
    with pytest.raises(InputError):
        LogLogCurve(s, y, kinks=(1.234e-5,))  # not a node
