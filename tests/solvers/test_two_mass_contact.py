"""A 2-DOF chain with a unilateral contact spring on mass 1 (regularised over 0.02, gap 0.1,
stiffness 10, forcing 0.05 on mass 1; tests/support/piecewise_linear.TwoMassUnilateral).

Below the first resonance (Ω from 1.0 down to 0.85 rad/s) HB with Floquet multipliers finds the
period-1 branch losing stability at a Neimark–Sacker point near Ω = 0.908 rad/s (a complex pair
leaving the unit circle, second frequency ≈ 0.014 Hz), regaining it near 0.898 rad/s, then the
fold and the period doublings of the hardening resonance peak. Time integration through the
contact, inside the Neimark–Sacker window, shows a line unrelated to the forcing (a torus), and
on the stable branch outside it the HB orbit.
"""

import numpy as np
import pytest

from thrustdyn.solvers.bifurcations import locate_bifurcations, unstable_count
from thrustdyn.solvers.event_integration import integrate_with_events
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.periodic_branch import periodic_branch
from thrustdyn.solvers.steady_state import classify_poincare_set, spectral_lines

from support.piecewise_linear import TwoMassUnilateral

H = 10


@pytest.fixture(scope="module")
def branch():
    s = TwoMassUnilateral(P=0.05, contact_width=0.02)
    br, problem = periodic_branch(s, (1.0, 0.85), harmonics=H, amplitude_scale_m=0.3,
                                  ds_max=0.1, max_points=800)
    return s, br, problem, locate_bifurcations(br, problem, tol=1e-6)


def start(br, i):
    b = FourierBasis(H, 16 * H)
    W, C = br.excitation_frequency_rad_s[i], br.coefficients[i]
    E0 = b.matrix(np.array([0.0]))
    return W, (E0 @ C)[0], W * (E0 @ (b.D @ C))[0]


def settle(s, W, x0, v0, periods, keep, per_period=16):
    T = 2 * np.pi / W
    t = np.arange((periods - keep) * per_period, periods * per_period) * T / per_period
    r = integrate_with_events(s, (0.0, periods * T), x0, v0, s.band_edges, W, t_eval_s=t,
                              rtol=1e-8, atol=1e-11)
    return r, np.c_[r.x_m.T, r.v_m_s.T][::per_period]


def test_first_loss_of_stability_is_a_neimark_sacker_point(branch):
    s, br, problem, bifs = branch
    first = bifs[0]
    assert first.kind == "neimark-sacker" and first.smooth
    assert 0.90 < first.excitation_frequency_rad_s < 0.915
    assert abs(abs(first.multiplier) - 1) < 1e-3 and 0.2 < np.angle(first.multiplier) < 1.2
    f_b = first.excitation_frequency_rad_s / (2 * np.pi)
    assert first.second_frequency_Hz == pytest.approx(
        np.angle(first.multiplier) / (2 * np.pi) * f_b, rel=1e-9)
    kinds = {b.kind for b in bifs}
    assert {"fold", "period-doubling", "neimark-sacker"} <= kinds
    assert all(b.smooth for b in bifs)  # the regularised contact: no grazing jumps


def test_stable_hb_orbit_is_what_time_integration_settles_on(branch):
    s, br, problem, bifs = branch
    i = 2  # Ω ≈ 0.97 rad/s, before the Neimark–Sacker point
    assert br.stable[i]
    W, x0, v0 = start(br, i)
    r, section = settle(s, W, x0 + [1e-3, 0.0], v0, 200, 20)
    state = classify_poincare_set(section, 4, tol=1e-4)
    assert (state.kind, state.period) == ("periodic", 1), np.ptp(section, axis=0)
    np.testing.assert_allclose(section[-1], np.r_[x0, v0], atol=2e-4)


def test_inside_the_neimark_sacker_window_time_integration_leaves_the_orbit_for_a_torus(branch):
    s, br, problem, bifs = branch
    ns = bifs[0]
    W_all = br.excitation_frequency_rad_s
    inside = [i for i in range(ns.segment + 1, len(W_all))
              if unstable_count(br.multipliers[i]) == 2 and abs(br.multipliers[i][0].imag) > 0.1]
    assert inside
    i = inside[len(inside) // 2]
    W, x0, v0 = start(br, i)
    r, section = settle(s, W, x0 + [1e-3, 0.0], v0, 200, 120)
    assert classify_poincare_set(section, 4, tol=1e-5).kind != "periodic"
    lines = spectral_lines(r.t_s, r.x_m[0], W, max_period=4)
    harmonic = [L for L in lines if L.kind == "harmonic" and L.order == (1, 1)][0]
    other = [L for L in lines if L.kind == "other" and L.amplitude > 0.1 * harmonic.amplitude]
    assert other  # a line unrelated to the forcing
    # its distance to the forcing line is a second frequency of the size the multipliers give
    offsets = [abs(L.frequency_Hz - harmonic.frequency_Hz) for L in other]
    f2_range = sorted(b.second_frequency_Hz for b in bifs if b.kind == "neimark-sacker")
    assert min(offsets) < 1.5 * f2_range[-1] and min(offsets) > 0.3 * f2_range[0]
