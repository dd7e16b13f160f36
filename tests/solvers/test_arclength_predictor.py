"""The continuation's Hermite start and scaled HB residual against independent references:
a circle's exact points, the HB residual of HarmonicBalance with the scales applied by hand."""

import math

import numpy as np
import pytest

from support.hb_systems import Duffing, TwoMassDuffing
from thrustdyn.solvers.arclength import hermite_point, hermite_start
from thrustdyn.solvers.continuation import frequency_response
from thrustdyn.solvers.fourier import FourierBasis, default_n_samples
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, ScaledResidual


def _circle(angle):
    return np.array([math.cos(angle), math.sin(angle)]), np.array([-math.sin(angle),
                                                                    math.cos(angle)])


@pytest.mark.parametrize("ds", [0.2, 0.1, 0.05])
def test_hermite_start_on_the_hyperplane_and_closer_than_the_tangent_predictor(ds):
    # unit circle, points at -ds and 0: the step ds from (1, 0) along (0, 1)
    z_prev, t_prev = _circle(-ds)
    z, t = _circle(0.0)
    z_pred = z + ds * t
    p = hermite_start(z_prev, t_prev, z, t, ds)
    assert abs(t @ (p - z_pred)) < 1e-15  # on the step's hyperplane
    # the circle's point on that hyperplane (y = ds): x = sqrt(1 − ds²)
    exact = np.array([math.sqrt(1.0 - ds * ds), ds])
    tangent_error = np.linalg.norm(z_pred - exact)  # ds²/2
    hermite_error = np.linalg.norm(p - exact)
    assert tangent_error == pytest.approx(ds * ds / 2, rel=0.1)
    assert hermite_error < 0.1 * ds * tangent_error  # one order higher in ds


def _cubic_curve(s):
    """A plane curve that is not a circle, (s, 0.8s² − 0.5s³), and its (unnormalised) tangent."""
    return np.array([s, 0.8 * s * s - 0.5 * s ** 3]), np.array([1.0, 1.6 * s - 1.5 * s * s])


def test_quartic_start_from_a_third_point_is_an_order_closer_than_the_cubic():
    # points at s = -2h, -h, 0 of a curve of varying curvature, the step ds = h from s = 0:
    # the exact point is the curve's on the step's hyperplane (a root in s, brentq)
    from scipy.optimize import brentq

    errors = []
    for h in (0.1, 0.05):
        z_before, _ = _cubic_curve(-2 * h)
        z_prev, t_prev = _cubic_curve(-h)
        z, t = _cubic_curve(0.0)
        t_prev, t = t_prev / np.linalg.norm(t_prev), t / np.linalg.norm(t)
        z_pred = z + h * t
        s_star = brentq(lambda s: t @ (_cubic_curve(s)[0] - z_pred), 0.0, 3 * h)
        exact = _cubic_curve(s_star)[0]
        quartic = hermite_start(z_prev, t_prev, z, t, h, z_before)
        assert abs(t @ (quartic - z_pred)) < 1e-15  # on the step's hyperplane
        cubic_error = np.linalg.norm(hermite_start(z_prev, t_prev, z, t, h) - exact)
        errors.append(np.linalg.norm(quartic - exact))
        assert errors[-1] < 0.2 * cubic_error
    assert errors[1] < errors[0] / 2 ** 4.5  # at least fifth order in h (the cubic's fourth)


def test_hermite_point_interpolates_its_ends_and_a_line():
    za, ta = np.array([0.0, 1.0]), np.array([1.0, 0.0])
    zb, tb = np.array([0.0, -1.0]), np.array([-1.0, 0.0])
    np.testing.assert_array_equal(hermite_point(za, ta, zb, tb, 0.0), za)
    np.testing.assert_allclose(hermite_point(za, ta, zb, tb, 1.0), zb, atol=1e-15)
    d = np.array([3.0, 4.0]) / 5.0
    for s in (0.3, 1.7, 2.5):  # on a line the cubic is the line itself, also beyond its ends
        np.testing.assert_allclose(hermite_point(np.zeros(2), d, 2.0 * d, d, s), 2.0 * s * d,
                                   atol=1e-14)


@pytest.mark.parametrize("system", [Duffing(), TwoMassDuffing()], ids=["1 DOF", "2 DOF"])
@pytest.mark.parametrize("velocity_dependent", [True, False])
def test_scaled_residual_is_the_residual_with_its_scales(system, velocity_dependent):
    H = 5
    hb = HarmonicBalance(system, FourierBasis(H, default_n_samples(H)),
                         velocity_dependent=velocity_dependent)
    rng = np.random.default_rng(3)
    q = 0.3 * rng.standard_normal(hb.size)
    omega = 1.3
    a, w, s = 0.7, 1.1, 2.5
    F, J = ScaledResidual(hb, a, w, s)(np.append(q, omega))
    R, Jq, Jw, _ = hb.residual(q, omega)
    np.testing.assert_allclose(F, R / s, rtol=1e-12, atol=1e-14 * np.abs(R).max())
    np.testing.assert_allclose(J[:, :-1], Jq * a / s, rtol=1e-12, atol=1e-14 * np.abs(Jq).max())
    np.testing.assert_allclose(J[:, -1], Jw * w / s, rtol=1e-12, atol=1e-14 * np.abs(Jw).max())


def test_smooth_branch_needs_one_newton_step_at_most_points():
    # the Duffing branch (H = 7): the tangent predictor alone needs two Newton steps at
    # most points; from the Hermite start one is enough at most of them, and every point
    # stays converged (its HB residual, evaluated afresh)
    r = frequency_response(Duffing(), (0.5, 1.6), harmonics=7, ds_max=0.2)
    assert r.n_points > 150
    assert np.mean(r.iterations[1:] <= 1) > 0.7
    hb = HarmonicBalance(Duffing(), FourierBasis(7, r.n_samples))
    scale = hb.force_scale(r.coefficients_m[0].ravel(), r.omega_rad_s[0])
    worst = max(np.linalg.norm(hb.residual(c.ravel(), w, with_jacobian=False)[0]) / scale
                for c, w in zip(r.coefficients_m, r.omega_rad_s))
    assert worst <= 1e-9
