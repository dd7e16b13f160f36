"""A planted sub-harmonic: x'' + c·x' + k·x + α·x² + γ·x³ = P·sin Ωt forced near twice its
natural frequency.

Linearised about its period-1 orbit x ≈ X cos Ωt the perturbation obeys a damped Mathieu
equation y'' + c·y' + (k̄ + 2αX cos Ωt + ...)·y = 0, k̄ = k + 3γX²/2, whose first instability
tongue about Ω = 2ω₀ (one-term harmonic balance in Ω/2) is bounded by (k̄ − Ω²/4)² = (αX)² −
c²Ω²/4, X = P/|k − Ω² + icΩ|: a period doubling there, a line at Ω/2 ≈ ω₀; below the threshold
αX < cΩ/2 none. The cubic term (γ > 10α²/(9k)) makes the period-2 branch grow stably.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from support.hb_systems import QuadraticOscillators
from thrustdyn.studies.ssv.subharmonic import excitation_windows, periodic_response_kind

K, C, ALPHA, GAMMA = 1.0, 0.02, 1.0, 5.0


class QuadraticCubic(QuadraticOscillators):
    """One quadratic oscillator with a cubic spring γx³ and a force P·sin Ωt."""

    def __init__(self, P):
        super().__init__([K], [ALPHA], [C])
        self.excitation = np.array([float(P)])

    def internal_force(self, x, v):
        f, kx, cv = super().internal_force(x, v)
        return f + GAMMA * x**3, kx + (3 * GAMMA * x**2)[:, None, :], cv


def forced(P):
    return QuadraticCubic(P)


def tongue_edge(P):
    """The lower edge of the first Mathieu tongue (one-term balance), Ω [rad/s]."""
    def g(W):
        X = P / abs(K - W**2 + 1j * C * W)
        return (K + 1.5 * GAMMA * X**2 - W**2 / 4) ** 2 - (ALPHA * X) ** 2 + (C * W) ** 2 / 4
    return brentq(g, 1.8, 2.0)


def test_planted_period_doubling_names_a_line_at_half_the_forcing():
    P = 0.12  # αX ≈ αP/3 = 0.04, twice the threshold cΩ/2 = 0.02
    mech = excitation_windows(forced(P), (1.6, 2.4), harmonics=5)
    assert mech.present and mech.name == "sub-harmonic response"
    assert mech.details["kind"] == "period-doubling"
    W_pd = 2 * math.pi * mech.details["forcing_Hz"]
    assert W_pd == pytest.approx(tongue_edge(P), rel=5e-3)
    assert mech.frequency_Hz == pytest.approx(W_pd / (4 * math.pi), rel=1e-12)
    assert mech.frequency_Hz == pytest.approx(math.sqrt(K) / (2 * math.pi), rel=3e-2)
    assert mech.amplitude_um is not None and mech.amplitude_um > 0


def test_below_the_threshold_the_response_stays_period_one():
    mech = excitation_windows(forced(0.03), (1.6, 2.4), harmonics=5)
    assert not mech.present and "period-1" in mech.reason


def test_single_frequency_verdict_inside_and_outside_the_tongue():
    P = 0.12
    edge = tongue_edge(P)
    kind, f2 = periodic_response_kind(forced(P), 2.0, 5)
    assert kind == "period-doubling" and f2 == pytest.approx(1.0 / (2 * math.pi))
    assert periodic_response_kind(forced(P), edge - 0.05, 5)[0] == "stable"


def test_the_diagnosis_names_the_planted_sub_harmonic_line():
    from thrustdyn.studies.ssv.diagnosis import rank_mechanisms
    from thrustdyn.studies.ssv.mechanism import MECHANISMS, absent

    mech = excitation_windows(forced(0.12), (1.6, 2.4), harmonics=5)
    planted = [mech if n == mech.name else absent(n, "not planted") for n in MECHANISMS]
    line = tongue_edge(0.12) / (4 * math.pi)  # half the forcing at the tongue's edge
    ranked, missing = rank_mechanisms(planted, line)
    assert [r.mechanism.name for r in ranked] == ["sub-harmonic response"]
    assert ranked[0].distance_Hz == pytest.approx(0.0, abs=5e-3 * line)
