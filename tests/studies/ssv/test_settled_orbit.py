"""The motion from a perturbed unstable static state by time integration (the SSV map's limit
cycle where no Hopf point lies along the scanned load): van der Pol's cycle against its
closed form, and a wall inside the cycle stops it as leaving the model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.self_excited import Lienard
from thrustdyn.errors import InputError
from thrustdyn.studies.ssv.self_excited import settled_orbit


class WalledLienard(Lienard):
    """The Liénard oscillator with walls at ±wall: a gap that closes inside the cycle."""

    def __init__(self, p, wall, **kw):
        super().__init__(p, **kw)
        self.wall = float(wall)

    def gaps(self, x):
        return self.wall - np.abs(np.asarray(x, float))


def test_van_der_pol_settles_on_its_cycle():
    """x'' − (p − x²)x' + x = 0 is van der Pol in x/(2√p) with μ = p: a stable cycle of
    amplitude 2√p (1 + O(μ²)) at 1/2π Hz (1 + O(μ²)), reached from a small displacement."""
    p = 0.04
    orbit = settled_orbit(Lienard(p, sigma=-1.0), np.zeros(1), 0, 1 / (2 * math.pi),
                          perturbation_m=0.05, max_periods=400)
    assert orbit.kind == "cycle"
    assert orbit.amplitude_m == pytest.approx(2 * math.sqrt(p), rel=5e-3)
    assert orbit.frequency_Hz == pytest.approx(1 / (2 * math.pi), rel=5e-3)


def test_a_wall_inside_the_cycle_stops_the_motion_as_leaving_the_model():
    orbit = settled_orbit(WalledLienard(0.04, 0.3, sigma=-1.0), np.zeros(1), 0,
                          1 / (2 * math.pi), perturbation_m=0.05, max_periods=400)
    assert orbit.kind == "leaves the model" and "closes" in orbit.stop
    assert 0.05 <= orbit.amplitude_m < 0.3


def test_a_stable_state_never_settles_on_a_cycle():
    orbit = settled_orbit(Lienard(-0.04, sigma=-1.0), np.zeros(1), 0, 1 / (2 * math.pi),
                          perturbation_m=0.05, max_periods=60)
    assert orbit.kind == "unsettled" and orbit.amplitude_m < 0.05


def test_a_bad_frequency_names_it():
    with pytest.raises(InputError, match="frequency_Hz"):
        settled_orbit(Lienard(0.04), np.zeros(1), 0, 0.0)
