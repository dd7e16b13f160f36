"""The regularised ramp: C¹, within w/8 of max(u, 0), exact outside ±w/2."""

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.solvers.regularisation import regularised_ramp


def test_ramp_matches_value_and_slope_and_bound():
    w = 0.2
    u = np.linspace(-0.5, 0.5, 2001)
    r, d = regularised_ramp(u, w)
    assert np.max(r - np.maximum(u, 0)) == pytest.approx(w / 8, rel=1e-6)
    assert np.all(r >= np.maximum(u, 0))
    outside = np.abs(u) >= w / 2
    np.testing.assert_array_equal(r[outside], np.maximum(u, 0)[outside])
    np.testing.assert_allclose(np.gradient(r, u)[1:-1], d[1:-1], atol=2e-3)
    assert np.max(np.abs(np.diff(d))) < 2 * (u[1] - u[0]) / w  # the slope has no jump


@pytest.mark.parametrize("w", [0.0, -1.0, np.inf, np.nan])
def test_width_must_be_positive(w):
    with pytest.raises(InputError) as err:
        regularised_ramp(np.zeros(3), w)
    assert err.value.field == "width"
