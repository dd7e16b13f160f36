"""The Magnus monodromy split at an orbit's kink crossings (a law declaring ``force_kinks``):
on the unilateral spring (a piecewise-linear law, so its variational equation is piecewise
constant along any orbit) against the exact monodromy of that equation (a product of
matrix exponentials between crossings located here by Brent on the HB series), against the
exact monodromy of the exact periodic orbit (tests/support/piecewise_linear.py) and against
Hill's multipliers; the automatic stability choice taking it on the kinked law."""

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

from support.piecewise_linear import UnilateralSpring1DOF
from thrustdyn.errors import InputError
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, solve_hb
from thrustdyn.solvers.saltation import crossing_phases_batch, jump_crossings
from thrustdyn.solvers.stability import (
    STABILITY_ACCURACY, _auto_choice, default_magnus_steps, floquet_multipliers_batch,
    floquet_multipliers_magnus, matched_distance, step_doubling_error,
)
from thrustdyn.solvers.system import ForceKink, force_kinks

H = 16
OMEGAS = (0.9, 1.0, 1.1)  # orbits in contact: two crossings of x = g per period


class UndeclaredKink(UnilateralSpring1DOF):
    """The same law without its kink declared."""

    force_kinks = None


def _point(s, w):
    sol = solve_hb(s, w, harmonics=H, n_samples=16 * H)
    return sol, np.append(sol.coefficients_m.ravel(), w)


def _piece_matrix(s, contact):
    k = s.k + (s.kc if contact else 0.0)
    return np.array([[0.0, 1.0], [-k / s.m, -s.c / s.m]])


def _exact_monodromy_of_the_hb_orbit(s, sol, w):
    """Φ(T) of y'' + c y' + k(t) y = 0 with k(t) piecewise constant along the HB orbit: the
    product of exp(A_piece·Δt) between the orbit's crossings of x = g (Brent on the series)."""
    T = 2 * np.pi / w
    t = np.linspace(0.0, T, 4097)
    g = sol.evaluate(t)[0] - s.g
    roots = [brentq(lambda u: sol.evaluate(np.array([u]))[0][0] - s.g, t[i], t[i + 1],
                    xtol=1e-15, rtol=1e-15) for i in np.flatnonzero(np.sign(g[:-1]) != np.sign(g[1:]))]
    edges = [0.0, *roots, T]
    Phi = np.eye(2)
    for a, b in zip(edges[:-1], edges[1:]):
        contact = sol.evaluate(np.array([0.5 * (a + b)]))[0][0] > s.g
        Phi = expm(_piece_matrix(s, contact) * (b - a)) @ Phi
    return np.linalg.eigvals(Phi), len(roots)


def _exact_monodromy_of_the_exact_orbit(s, sol, w):
    T = 2 * np.pi / w
    x0 = sol.evaluate(np.array([0.0]))[0][0]
    b = FourierBasis(H, 16 * H)
    v0 = w * float(b.matrix(np.array([0.0]))[0] @ (b.D @ sol.coefficients_m[:, 0]))
    z0 = s.periodic_orbit(w, 1, [x0, v0])
    _, _, path = s.flow(z0[0], z0[1], 0.0, T, w, return_path=True)
    Phi = np.eye(2)
    for ta, tb, contact, _ in path:
        Phi = expm(_piece_matrix(s, contact) * (tb - ta)) @ Phi
    return np.linalg.eigvals(Phi)


@pytest.mark.parametrize("w", OMEGAS)
def test_split_steps_give_the_exact_monodromy_of_the_orbit_and_unsplit_ones_do_not(w):
    s = UnilateralSpring1DOF()
    sol, y = _point(s, w)
    rho_exact, n_cross = _exact_monodromy_of_the_hb_orbit(s, sol, w)
    assert n_cross == 2
    rho = floquet_multipliers_magnus(HarmonicBalance(s, FourierBasis(H, 16 * H)), y[None])[0]
    assert matched_distance(rho, rho_exact) < 1e-11
    plain = floquet_multipliers_magnus(HarmonicBalance(UndeclaredKink(), FourierBasis(H, 16 * H)),
                                       y[None])[0]
    assert matched_distance(plain, rho_exact) > 1e-4  # a kink inside a step: second order


@pytest.mark.parametrize("w", OMEGAS)
def test_split_magnus_against_the_exact_orbit_and_hill(w):
    """The multipliers differ from the exact orbit's by the HB orbit's truncation alone (the
    exact monodromy of the HB orbit is as far), and are nearer to them than Hill's, which
    converge slowly on a kink (the Jacobian's series decays like 1/k)."""
    s = UnilateralSpring1DOF()
    sol, y = _point(s, w)
    hb = HarmonicBalance(s, FourierBasis(H, 16 * H))
    rho = floquet_multipliers_magnus(hb, y[None])[0]
    rho_orbit = _exact_monodromy_of_the_exact_orbit(s, sol, w)
    rho_hb_exact, _ = _exact_monodromy_of_the_hb_orbit(s, sol, w)
    error = matched_distance(rho, rho_orbit)
    assert error < 5e-4
    assert abs(error - matched_distance(rho_hb_exact, rho_orbit)) < 1e-11
    rho_hill = floquet_multipliers_batch(HarmonicBalance(UndeclaredKink(), FourierBasis(H, 16 * H)),
                                         y[None], "hill")[0]
    assert matched_distance(rho_hill, rho_orbit) < 2e-2
    assert error < matched_distance(rho_hill, rho_orbit)


def test_the_automatic_choice_takes_magnus_on_a_declared_kink_and_hill_without():
    s = UnilateralSpring1DOF()
    Y = np.array([_point(s, w)[1] for w in OMEGAS])
    hb = HarmonicBalance(s, FourierBasis(H, 16 * H))
    assert _auto_choice(hb, Y) == ("magnus", default_magnus_steps(H))
    assert step_doubling_error(hb, "magnus", Y) <= STABILITY_ACCURACY
    plain = HarmonicBalance(UndeclaredKink(), FourierBasis(H, 16 * H))
    assert step_doubling_error(plain, "magnus", Y) > STABILITY_ACCURACY
    assert _auto_choice(plain, Y)[0] == "hill"


def test_a_batch_with_and_without_crossings_matches_each_point_alone():
    """Points with fewer crossings are padded with zero-length steps: the batch's multipliers
    are each point's own."""
    s = UnilateralSpring1DOF()
    Y = np.array([_point(s, w)[1] for w in (1.0, 0.5)])  # in contact, then out of it
    hb = HarmonicBalance(s, FourierBasis(H, 16 * H))
    assert [p.size for p in crossing_phases_batch(hb.basis, Y[:, :-1].reshape(2, -1, 1),
                                                  force_kinks(s))] == [2, 0]
    together = floquet_multipliers_magnus(hb, Y)
    for i in range(2):
        alone = floquet_multipliers_magnus(hb, Y[i:i + 1])[0]
        assert matched_distance(together[i], alone) < 1e-13


def test_batch_crossing_phases_agree_with_the_saltation_location():
    s = UnilateralSpring1DOF()
    b = FourierBasis(H, 16 * H)
    Y = np.array([_point(s, w)[1] for w in OMEGAS])
    Q = Y[:, :-1].reshape(len(Y), b.size, 1)
    batch = crossing_phases_batch(b, Q, force_kinks(s))
    for i, y in enumerate(Y):
        one = [c.tau_rad for c in jump_crossings(b, Q[i], y[-1], force_kinks(s))]
        np.testing.assert_allclose(batch[i], one, atol=1e-12)


def test_a_kink_on_a_missing_dof_is_refused():
    class Bad(UnilateralSpring1DOF):
        force_kinks = (ForceKink(3, 0.5),)

    with pytest.raises(InputError):
        force_kinks(Bad())


@pytest.mark.parametrize("kink", [
    ForceKink.on_surface([0.0], 0.5),  # a zero normal
    ForceKink.on_surface([1.0, -1.0], 0.5),  # wrong size
    ForceKink(0, 0.5, np.array([1.0])),  # both a DOF and a normal
    ForceKink.on_surface([1.0], np.inf),  # not finite
])
def test_a_kink_surface_that_is_not_one_is_refused(kink):
    class Bad(UnilateralSpring1DOF):
        force_kinks = (kink,)

    with pytest.raises(InputError):
        force_kinks(Bad())


def test_a_kink_on_a_unit_normal_locates_the_one_dof_crossings_exactly():
    """crossing_phases_batch on ForceKink.on_surface(e_0, g) is that on ForceKink(0, g)."""
    s = UnilateralSpring1DOF()
    b = FourierBasis(H, 16 * H)
    Y = np.array([_point(s, w)[1] for w in OMEGAS])
    Q = Y[:, :-1].reshape(len(Y), b.size, 1)
    one = crossing_phases_batch(b, Q, (ForceKink(0, s.g),))
    surface = crossing_phases_batch(b, Q, (ForceKink.on_surface([1.0], s.g),))
    assert all(a.size == 2 and np.array_equal(a, c) for a, c in zip(one, surface))
