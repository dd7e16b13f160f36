"""Time integration through a clearance: edges as events, contact intervals, against the exact
piecewise-linear flow."""

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.solvers.event_integration import event_flow, integrate_with_events

from support.piecewise_linear import UnilateralSpring1DOF


@pytest.fixture(scope="module")
def orbit():
    s = UnilateralSpring1DOF()
    z0 = s.periodic_orbit(1.0, 1, [0.0, 0.7])
    return s, z0


def test_contact_intervals_match_the_exact_crossings(orbit):
    s, z0 = orbit
    T = 2 * np.pi
    _, _, path = s.flow(z0[0], z0[1], 0.0, 3 * T, 1.0, return_path=True)
    exact = [(ta, tb) for (ta, tb, contact, _) in path if contact]
    r = integrate_with_events(s, (0.0, 3 * T), z0[:1], z0[1:], s.band_edges, omega_rad_s=1.0,
                              t_eval_s=np.linspace(0.0, 3 * T, 301))
    got = [(c.start_s, c.end_s) for c in r.contact_intervals]
    assert len(got) == len(exact) >= 3
    np.testing.assert_allclose(got, exact, atol=1e-8)
    assert np.all(r.event_directions[::2] == r.event_directions[0])
    x, v = r.final_state
    np.testing.assert_allclose([x[0], v[0]], z0, atol=1e-8)  # the orbit is 2π-periodic
    assert r.t_s[-1] == pytest.approx(3 * T) and r.x_m.shape == (1, 301)
    assert np.max(r.x_m) > s.g


def test_event_flow_is_the_exact_flow(orbit):
    s, z0 = orbit
    step = event_flow(s, s.band_edges, 1.0)
    y = step(0.3, np.array([0.1, 0.2]), 7.0)
    np.testing.assert_allclose(y, s.flow(0.1, 0.2, 0.3, 7.0, 1.0), atol=1e-8)


def test_bad_span_is_an_input_error(orbit):
    s, z0 = orbit
    with pytest.raises(InputError):
        integrate_with_events(s, (1.0, 1.0), z0[:1], z0[1:], s.band_edges)
