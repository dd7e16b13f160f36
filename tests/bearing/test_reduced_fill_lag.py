"""The reduced (frequency-dependent) axial coefficients with a starved side's fill lagged, for
both inlet layers of a directed supply: the lag of the layer (the film-fraction inlet's void,
the uniform-thickness inlet's strip), the quasi-static limits (a zero lag, ω = 0) giving
today's coefficients bit for bit, and the damping at ω = 0 the limit of the lagged damping."""

import math

import numpy as np
import pytest

from thrustdyn.bearing.condensation import reduced_coefficients_from_pad
from thrustdyn.bearing.reduced import reduced_coefficients, side_pad_coefficients
from thrustdyn.case import build_bearing
from thrustdyn.pad import PadSolverOptions
from thrustdyn.pad.dynamics import FillLag, InletStripLag

KIND = {"film-fraction": FillLag, "uniform-thickness": InletStripLag}
X_M = 294e-6  # near bearing #2's static position at 2 kN in the 600 µm float


@pytest.fixture(scope="module", params=sorted(KIND))
def bearing(request):
    return build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000, inlet_temperature_C=55,
                         pad_options=PadSolverOptions(thermal=False, n_r=11, n_theta=15),
                         flow_l_min=1500, inlet_layer=request.param)


def test_each_side_lags_as_its_inlet_layer_and_a_zero_lag_is_todays(bearing):
    omega = 2.0 * math.pi * np.array([0.0, 50.0, 185.0, 1000.0])
    layer = bearing.oil_supply.inlet_layer
    for side, geometry, film in (("direct", bearing.direct, X_M),
                                 ("reverse", bearing.reverse_geometry, bearing.clearance_m - X_M)):
        K, C, lag = side_pad_coefficients(bearing.side_bearing(side), geometry, film, True)
        assert isinstance(lag, KIND[layer])
        today = reduced_coefficients_from_pad(K, C, geometry.pad_inertia_kg_m2, omega)
        none = reduced_coefficients_from_pad(K, C, geometry.pad_inertia_kg_m2, omega, lag.scaled(0.0))
        np.testing.assert_array_equal(none[0], today[0])
        np.testing.assert_array_equal(none[1], today[1])


def test_the_bearings_lagged_stiffness_at_zero_frequency_is_todays(bearing):
    omega = 2.0 * math.pi * np.array([0.0, 185.0])
    k0, c0 = reduced_coefficients(bearing, X_M, omega)
    k, c = reduced_coefficients(bearing, X_M, omega, fill_lag=True)
    assert k[0] == k0[0]
    assert k[1] != k0[1] and c[1] != c0[1]
    _, c_small = reduced_coefficients(bearing, X_M, 1e-3, fill_lag=True)
    assert c_small == pytest.approx(c[0], rel=1e-6) and c[0] != c0[0]
