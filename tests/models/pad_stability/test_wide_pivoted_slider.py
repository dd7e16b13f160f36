"""The film coefficients of a wide pivoted pad against the exact one-dimensional slider.

What this checks: the 2×2 (film, pitch) blocks of the stiffness K = −∂Q/∂q and squeeze
damping C = −∂Q/∂q̇ that ``pad_dynamic_coefficients`` gives the pad stability model
(Q = (W, M_pitch) about the pivot, q = (h_p, pitch)), on a pad so wide radially and so flat
(R = 100 m) that it approaches the infinitely wide plane slider, pivoted at its centre of
pressure 0.5687·L (guide §5: film ratio k = 2, i.e. a free-tilt equilibrium). The reference
is the exact 1-D isoviscous Reynolds equation, integrated once in closed form and then by
quadrature (below): no part of the pad solver is used for it.

What it does not check: a published result with pad inertia (still open). A candidate is
A. Wilkinson, M. Pradas, M. Wilkinson, "Dynamics of pivoted slider bearings",
arXiv:2312.02330 (2023); none of its equations or numbers is reproduced in this file. The
pad inertia enters the model only through J·α̈ (the closed-form 3-DOF test in
test_pad_stability.py checks that assembly).
"""

import math

import numpy as np
import pytest

from thrustdyn.lubricant import Lubricant
from thrustdyn.pad import PadGeometry, PadSolverOptions, pad_dynamic_coefficients, solve_pad_film

MU = 0.02  # Pa·s
ISO = Lubricant(name="isoviscous", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=MU)
R_MID, LENGTH, OMEGA = 100.0, 0.05, 10.0  # mean radius [m], arc length L [m], Ω [rad/s]
H_OUT, K_RATIO, X_PIVOT = 50e-6, 2.0, 0.5687  # trailing film [m], h_in/h_out, pivot x_p/L


def _one_d_forces(h_p, pitch, hdot_p=0.0, pitch_rate=0.0, speed=OMEGA * R_MID, n=20001):
    """(W, M_pitch) per unit width of the exact 1-D slider [N/m, N] (isoviscous, no cavitation).

    Film h(x) = h_p + α(x_p − x) on 0 ≤ x ≤ L (x from the leading edge, the runner moving
    with +x at U), squeeze ∂h/∂t = ḣ_p + α̇(x_p − x). Reynolds d/dx(h³p′/12μ) = (U/2)h′ + ∂h/∂t
    integrated once: h³p′/(12μ) = (U/2)h + G(x) − q, G = ∫₀ˣ ∂h/∂t, and p(0) = p(L) = 0 fixes
    q = ∫((U/2)h + G)/h³ / ∫ 1/h³. W = ∫p dx, M_pitch = ∫p (x_p − x) dx (the arm ∂h/∂α)."""
    x = np.linspace(0.0, LENGTH, n)
    xp = X_PIVOT * LENGTH
    h = h_p + pitch * (xp - x)
    hdot = hdot_p + pitch_rate * (xp - x)

    def cumulative(f):
        return np.concatenate(([0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x))))

    g = cumulative(hdot)
    q = np.trapezoid((0.5 * speed * h + g) / h**3, x) / np.trapezoid(1.0 / h**3, x)
    p = cumulative(12.0 * MU * (0.5 * speed * h + g - q) / h**3)
    return np.array([np.trapezoid(p, x), np.trapezoid(p * (xp - x), x)])


def _one_d_coefficients():
    """K and C (2×2, per unit width) of the 1-D slider at k = 2: K by centred differences of
    the exact steady forces, C from the squeeze forces (linear in the velocities)."""
    pitch = (K_RATIO - 1.0) * H_OUT / LENGTH
    h_p = H_OUT + pitch * (LENGTH - X_PIVOT * LENGTH)
    q0 = np.array([h_p, pitch])
    steps = 1e-4 * np.array([h_p, pitch])
    K = np.empty((2, 2))
    C = np.empty((2, 2))
    for j in range(2):
        dq = np.zeros(2)
        dq[j] = steps[j]
        K[:, j] = -(_one_d_forces(*(q0 + dq)) - _one_d_forces(*(q0 - dq))) / (2 * steps[j])
        v = np.zeros(2)
        v[j] = 1.0
        C[:, j] = -_one_d_forces(*q0, *v, speed=0.0)
    return q0, K, C


def _wide_pad_coefficients(width_over_length, n_r, n_theta=61):
    """K, C (2×2 of (W, M_pitch) × (h_p, pitch)) per unit width of a sector pad at R = 100 m
    with the 1-D film: frozen tilt at k = 2 about a pivot at 0.5687 L."""
    width = width_over_length * LENGTH
    beta = LENGTH / R_MID
    geo = PadGeometry(n_pads=1, inner_radius_m=R_MID - width / 2,
                      outer_radius_m=R_MID + width / 2, pad_angle_deg=math.degrees(beta),
                      pivot_offset=X_PIVOT)
    options = PadSolverOptions(n_r=n_r, n_theta=n_theta, thermal=False)
    # h = h_p + pitch·r·sin(θ_p − θ): h = H_OUT at the trailing edge θ = β
    pitch = (K_RATIO - 1.0) * H_OUT / (R_MID * (math.sin(X_PIVOT * beta)
                                               + math.sin((1.0 - X_PIVOT) * beta)))
    h_p = H_OUT + pitch * R_MID * math.sin((1.0 - X_PIVOT) * beta)
    sol = solve_pad_film(geo, ISO, film_m=h_p, speed_rad_s=OMEGA, inlet_temperature_K=300.0,
                         tilt=(pitch, 0.0), options=options)
    K, C = pad_dynamic_coefficients(geo, ISO, sol, options)
    return K[:2, :2] / width, C[:2, :2] / width, sol


def test_wide_pivoted_pad_coefficients_approach_the_exact_one_dimensional_slider():
    q0, K1, C1 = _one_d_coefficients()
    # the 1-D reference: the pivot at 0.5687 L is the centre of pressure at k = 2 (guide §5)
    w, m = _one_d_forces(*q0)
    assert abs(m) < 1e-3 * w * LENGTH
    assert w * H_OUT**2 / (MU * OMEGA * R_MID * LENGTH**2) == pytest.approx(0.15888, rel=1e-3)
    # side leakage costs ∝ L/B: extrapolate B/L = 10, 20 linearly in L/B to B/L = ∞
    (Ka, Ca, sa), (Kb, Cb, sb) = (_wide_pad_coefficients(10.0, 41),
                                  _wide_pad_coefficients(20.0, 81))
    K_inf, C_inf = 2.0 * Kb - Ka, 2.0 * Cb - Ca
    for got, ref in ((K_inf, K1), (C_inf, C1)):
        # diagonal within 1.5 % (the extrapolation leaves < 0.7 %); every entry within 0.02
        # in units of sqrt(|ref_ii ref_jj|) (the 1-D C_hα is ~1e-4 of that scale: ~0)
        np.testing.assert_allclose(np.diag(got), np.diag(ref), rtol=0.015)
        scale = np.sqrt(np.outer(np.abs(np.diag(ref)), np.abs(np.diag(ref))))
        np.testing.assert_allclose(got / scale, ref / scale, rtol=0.0, atol=0.02)
    # each width is already below the 1-D values (leakage), and the wider one is closer
    for a, b, ref in ((Ka[0, 0], Kb[0, 0], K1[0, 0]), (Ca[0, 0], Cb[0, 0], C1[0, 0])):
        assert a < b < ref
    # a pivoted pad at its 1-D equilibrium: the pitch moment nearly vanishes on the wide pad
    assert abs(sb.pitch_moment_Nm) < 0.02 * sb.load_N * LENGTH
