"""The optional cosine excitation f_cos·cos(ωt) of the MechanicalSystem contract (a rotating
force such as an unbalance: f_exc and f_cos on two DOFs 90° apart), in harmonic balance and
time integration; systems without it are unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.hb_systems import Duffing, TwoMassDuffing
from thrustdyn.solvers import integrate, solve_hb
from thrustdyn.solvers.system import excitation_cos
from thrustdyn.solvers.time_integration import SineExcitation


class CosineDuffing(Duffing):
    """The Duffing oscillator driven by P·cos(Ωt) instead of P·sin(Ωt)."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.excitation_cos = self.excitation
        self.excitation = np.zeros(1)


def test_default_is_zero():
    assert np.array_equal(excitation_cos(Duffing()), np.zeros(1))


def test_cosine_drive_is_the_sine_response_a_quarter_period_earlier():
    """x_cos(t) = x_sin(t + T/4): harmonic k's (cos, sin) pair rotated by k·π/2."""
    w, H = 1.2, 5
    s = solve_hb(Duffing(), w, harmonics=H)
    c = solve_hb(CosineDuffing(), w, harmonics=H, q0=None)
    assert c.amplitude_m[0] == pytest.approx(s.amplitude_m[0], rel=1e-9)
    t = np.linspace(0.0, 2 * math.pi / w, 50, endpoint=False)
    T = 2 * math.pi / w
    assert np.allclose(c.evaluate(t), s.evaluate(t + T / 4), atol=1e-9)


def test_linear_rotating_force_matches_the_complex_receptance():
    """Two-mass chain with the cubic springs off, force F·(cos Ωt) on mass 1 and F·sin(Ωt) on
    mass 2: HB (H = 1) = Re(z e^{iΩt}), (K − Ω²M + iΩC) z = F·(1, −i)."""
    sys_ = TwoMassDuffing()
    sys_.g = (0.0, 0.0)
    F = 0.01
    sys_.excitation = np.array([0.0, F])
    sys_.excitation_cos = np.array([F, 0.0])
    w = 0.9
    hb = solve_hb(sys_, w, harmonics=1)
    M = sys_.mass_matrix
    K = np.array([[1.0453, -0.0453], [-0.0453, 0.0453]])
    C = np.array([[0.015, -0.013], [-0.013, 0.013]])
    z = np.linalg.solve(K - w**2 * M + 1j * w * C, F * np.array([1.0, -1j]))
    assert hb.coefficients_m[1] == pytest.approx(z.real, rel=1e-9, abs=1e-14)
    assert hb.coefficients_m[2] == pytest.approx(-z.imag, rel=1e-9, abs=1e-14)


def test_time_integration_drives_the_cosine_term():
    """DOP853 started on the HB orbit of the cosine-driven Duffing stays on it (1e-5)."""
    sys_ = CosineDuffing()
    w = 1.2
    hb = solve_hb(sys_, w, harmonics=9)
    Q = hb.coefficients_m
    x0 = Q[0] + sum(Q[2 * k - 1] for k in range(1, 10))
    v0 = sum(k * w * Q[2 * k] for k in range(1, 10))
    T = 2 * math.pi / w
    t_eval = np.linspace(4 * T, 5 * T, 40)
    tr = integrate(sys_, (0.0, 5 * T), excitation=SineExcitation(w), x0=x0, v0=v0,
                   t_eval=t_eval, rtol=1e-11, atol=1e-13)
    assert np.allclose(tr.x_m[0], hb.evaluate(t_eval)[0], atol=1e-5 * hb.amplitude_m[0])
    with pytest.raises(Exception, match="cosine"):
        integrate(sys_, (0.0, T), excitation=lambda t: math.sin(w * t), x0=x0, v0=v0)
