"""Harmonic balance for piecewise laws: adaptive H, sub-harmonic base, against exact orbits."""

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.solvers.adaptive_harmonics import (
    resample_coefficients, solve_hb_adaptive, subharmonic_balance, tail_energy_ratio,
)
from thrustdyn.solvers.harmonic_balance import make_solution, newton_hb

from support.piecewise_linear import UnilateralSpring1DOF


@pytest.fixture(scope="module")
def contact_orbit():
    """Ω = 1 rad/s on the unilateral spring (stiffness ratio 5, gap 0.5): an orbit in contact."""
    s = UnilateralSpring1DOF()
    sol = solve_hb_adaptive(s, 1.0, tail_tol=1e-10)
    x0 = sol.evaluate(np.array([0.0]))[0, 0]
    v0 = float(np.gradient(sol.evaluate(np.array([-1e-6, 0.0, 1e-6]))[0], 1e-6)[1])
    z0 = s.periodic_orbit(1.0, 1, [x0, v0])
    t = np.linspace(0.0, 2 * np.pi, 201)
    return s, sol, t, s.evaluate(z0, 1.0, 1, t)


def test_error_against_exact_piecewise_orbit_falls_with_H(contact_orbit):
    s, sol, t, x_exact = contact_orbit
    assert np.max(x_exact) > s.g  # the orbit does enter the contact
    errors = {}
    for H in (3, 8, 20, 45):
        hb = subharmonic_balance(s, H)
        q, it, rel = newton_hb(hb, resample_coefficients(sol.solution.q, 1, H), 1.0)
        errors[H] = np.max(np.abs(make_solution(hb, q, 1.0, rel, it).evaluate(t)[0] - x_exact))
    assert errors[3] > errors[8] > errors[20] > errors[45]
    # C² orbit (x''' jumps at the contact): harmonics fall as j⁻⁴, the error as about H⁻³
    assert errors[45] < errors[3] / 300
    assert errors[45] < 3e-5


def test_adaptive_order_meets_its_tail_tolerance(contact_orbit):
    s, sol, t, x_exact = contact_orbit
    assert sol.tail_energy_ratio <= 1e-10
    assert sol.harmonics_tried[0] == 5 and len(sol.harmonics_tried) > 2
    assert sol.solution.n_samples == 16 * sol.solution.harmonics
    assert np.max(np.abs(sol.evaluate(t)[0] - x_exact)) < 1e-4
    loose = solve_hb_adaptive(s, 1.0, tail_tol=1e-4)
    assert loose.solution.harmonics < sol.solution.harmonics
    assert tail_energy_ratio(loose.solution.q.reshape(-1, 1)) <= 1e-4


def test_aft_jacobian_is_exact_on_each_piece(contact_orbit):
    s, sol, _, _ = contact_orbit
    hb = subharmonic_balance(s, 9)
    q = resample_coefficients(sol.solution.q, 1, 9)
    R, J, Jw, _ = hb.residual(q, 1.0)
    h = 1e-7
    for i in (0, 1, 4, 11):
        dq = np.zeros_like(q)
        dq[i] = h
        fd = (hb.residual(q + dq, 1.0, False)[0] - hb.residual(q - dq, 1.0, False)[0]) / (2 * h)
        np.testing.assert_allclose(fd, J[:, i], atol=1e-6)


def test_subharmonic_base_puts_the_excitation_on_harmonic_k():
    s = UnilateralSpring1DOF(k_contact=0.0)  # linear: the period-2 series is the period-1 one
    sol1 = solve_hb_adaptive(s, 1.3, harmonics_min=3, harmonics_max=3)
    sol2 = solve_hb_adaptive(s, 1.3, subharmonic=2, harmonics_min=6, harmonics_max=6)
    C1, C2 = sol1.solution.q.reshape(-1, 1), sol2.solution.q.reshape(-1, 1)
    np.testing.assert_allclose(C2[3:5], C1[1:3], rtol=1e-10)
    np.testing.assert_allclose(C2[1:3], 0.0, atol=1e-12)
    assert sol2.period_s == pytest.approx(2 * 2 * np.pi / 1.3)


@pytest.mark.parametrize("kw, field", [
    ({"subharmonic": 0}, "subharmonic"),
    ({"subharmonic": 1.5}, "subharmonic"),
    ({"harmonics_min": 0}, "harmonics_min"),
    ({"harmonics_max": 0}, "harmonics_max"),
    ({"tail_tol": 0.0}, "tail_tol"),
    ({"samples_per_harmonic": 3}, "samples_per_harmonic"),
])
def test_bad_inputs_are_input_errors(kw, field):
    with pytest.raises(InputError) as err:
        solve_hb_adaptive(UnilateralSpring1DOF(), 1.0, **kw)
    assert err.value.field == field
