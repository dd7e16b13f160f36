"""The runout's Fourier lines against the closed forms of N identical, equally spaced pads on
a power-law film w(s) = w0·(s0/s)^p: no axial line except at multiples of N·Ω, the N-th
order's leading term N·w⁽ᴺ⁾(x)·e^N/(N!·2^(N−1)), a 1X moment (N/2)·|w'(x)|·r_p·e."""

import math

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.studies.collar_runout import runout_lines

N, R_P, W0, S0, P = 6, 0.1, 2.0e3, 50e-6, 3.0


class PowerLawPads:
    """Direct pads only, per pad w(s) = W0·(S0/s)^P at the pivot film s = x + Y·a_x − X·a_y,
    no squeeze (an independent, explicit pad sum)."""

    n_pads = (N, N)

    def __init__(self):
        psi = 2 * np.pi * np.arange(N) / N + 0.3
        self.X, self.Y = R_P * np.cos(psi), R_P * np.sin(psi)

    def generalised_forces(self, q, qdot=None):
        s = q[0][None] + self.Y[:, None] * q[1][None] - self.X[:, None] * q[2][None]
        w = W0 * (S0 / s) ** P
        Q = np.vstack([w.sum(0), (w * self.Y[:, None]).sum(0), -(w * self.X[:, None]).sum(0)])
        return Q, None, None


def derivative(n, x):
    """n-th derivative of W0·(S0/x)^P."""
    c = math.prod(-(P + i) for i in range(n))
    return W0 * S0 ** P * c * x ** (-P - n)


X_EQ, OMEGA = 50e-6, 1466.0


def test_no_axial_1x_and_the_1x_moment_of_the_closed_form():
    e = 0.01e-6  # small: the first order holds to ~1e-7
    lines = runout_lines(PowerLawPads(), X_EQ, e, R_P, OMEGA)
    assert lines.axial_force_at(1) == 0.0  # cancelled by the pad sum, to round-off
    assert lines.moment_at(1) == pytest.approx(N / 2 * abs(derivative(1, X_EQ)) * R_P * e,
                                               rel=1e-6)
    assert lines.axial_force_at(0) == pytest.approx(N * W0, rel=1e-6)
    assert lines.shaft_frequency_Hz == pytest.approx(OMEGA / (2 * np.pi), rel=1e-14)


def test_the_pad_passing_line_is_the_n_th_order_term():
    e = 2e-6  # e/x = 0.04: the next order (N + 2) is ~1e-2 of the leading one
    lines = runout_lines(PowerLawPads(), X_EQ, e, R_P, OMEGA)
    lead = N * abs(derivative(N, X_EQ)) * e ** N / (math.factorial(N) * 2 ** (N - 1))
    assert lines.axial_force_at(N) == pytest.approx(lead, rel=0.03)
    others = [lines.axial_force_at(m) for m in range(1, 2 * N + 2) if m % N]
    assert max(others) == 0.0  # cancelled by the pad sum, to round-off


@pytest.mark.parametrize("kw, field", [({"runout_m": -1e-6}, "runout_um"),
                                       ({"pivot_radius_m": 0.0}, "pivot_radius_m"),
                                       ({"shaft_speed_rad_s": 0.0}, "speed_rpm"),
                                       ({"n_samples_per_pad": 2}, "n_samples_per_pad")])
def test_bad_input(kw, field):
    args = dict(law=PowerLawPads(), x_m=X_EQ, runout_m=1e-6, pivot_radius_m=R_P,
                shaft_speed_rad_s=OMEGA)
    args.update(kw)
    with pytest.raises(InputError) as err:
        runout_lines(**args)
    assert err.value.field == field
