"""Free response of a clearance oscillator: a mass between two linear walls with a gap ±g.

Exact period T = (2π/ω_w)·[1 + (2/π)·g/(A − g)] (physics guide §8): half a wall period in each
contact, the gap crossed at the speed ω_w·(A − g). Checked by the HB backbone (convergence in H)
and by time integration with the band edges as events.
"""

import numpy as np
import pytest

from thrustdyn.solvers.backbone import backbone
from thrustdyn.solvers.event_integration import integrate_with_events

from support.piecewise_linear import MassBetweenWalls

AMPLITUDES = np.array([0.6, 0.8, 1.0, 1.5, 2.5, 5.0])  # gap 0.5


def relative_period_errors(H):
    s = MassBetweenWalls()
    T = s.exact_period(AMPLITUDES)
    b = backbone(s, AMPLITUDES, harmonics=H, n_samples=16 * H, omega_guess=2 * np.pi / T[0])
    return np.abs(2 * np.pi / b.omega_rad_s - T) / T


def test_backbone_converges_in_H_to_the_exact_period():
    e5, e20, e40 = (relative_period_errors(H) for H in (5, 20, 40))
    assert e5[0] > e20[0] > e40[0]  # the long free flight at A = 0.6 is the hardest
    assert np.all(e40 < 1e-4)
    assert e40[0] < e5[0] / 100
    # the frequency rises from 0 towards the wall frequency as the amplitude grows
    T = MassBetweenWalls().exact_period(AMPLITUDES)
    assert np.all(np.diff(T) < 0) and T[-1] > 2 * np.pi


def test_event_integration_gives_the_exact_period_and_contact_time():
    s = MassBetweenWalls()
    A = 1.0  # released at rest on the upper wall's turning point x = A
    r = integrate_with_events(s, (0.0, 30.0), [A], [0.0], s.band_edges)
    entries = [c.start_s for c in r.contact_intervals if c.edge == 0 and c.start_s > 0]
    period = np.diff(entries)
    assert period == pytest.approx(s.exact_period(A), rel=1e-8)
    full = [c.duration_s for c in r.contact_intervals
            if c.edge == 1 and c.end_s < 30.0 and c.start_s > 0]
    assert full and np.allclose(full, np.pi, rtol=1e-8)  # half a wall period π√(m/k)
    assert np.max(r.x_m) == pytest.approx(A, rel=1e-9)
