"""Backbones by harmonic balance vs exact results (elliptic integral, period integral)."""

import numpy as np
import pytest
from scipy.special import ellipk

from support.hb_systems import Duffing
from thrustdyn.case import build_bearing
from support.analytic_bearing import InverseSquareBearing
from thrustdyn.errors import InputError
from thrustdyn.models.axial.one_mass import OneMassAxialModel
from thrustdyn.solvers.backbone import backbone, exact_period

GAMMA = 0.1


def duffing_exact(A):
    """ω(A) = π√(1+γA²)/(2K(m)), m = γA²/(2(1+γA²)) (scipy's ellipk takes the parameter m)."""
    m = GAMMA * A**2 / (2 * (1 + GAMMA * A**2))
    return np.pi * np.sqrt(1 + GAMMA * A**2) / (2 * ellipk(m))


def test_exact_formula_reference_values():
    assert duffing_exact(1.0) == pytest.approx(1.036717, abs=1e-6)
    assert duffing_exact(3.0) == pytest.approx(1.289811, abs=1e-6)


def test_duffing_backbone_h7_matches_elliptic_integral():
    A = np.array([0.5, 1.0, 2.0, 3.0])
    b = backbone(Duffing(c=0.0, P=0.0), A, harmonics=7)
    np.testing.assert_allclose(b.omega_rad_s, duffing_exact(A), atol=1e-5)
    np.testing.assert_allclose(b.x_max_m, A, atol=1e-12)   # symmetric: turning points ±A
    np.testing.assert_allclose(b.x_min_m, -A, atol=1e-12)
    assert np.all(np.abs(b.unfolding) < 1e-10)


def test_backbone_ignores_damping_and_forcing():
    A = np.array([1.0, 3.0])
    b = backbone(Duffing(c=0.3, P=5.0), A, harmonics=7)
    np.testing.assert_allclose(b.omega_rad_s, duffing_exact(A), atol=1e-5)


def test_period_integral_is_exact_on_known_cases():
    T, xmin = exact_period(lambda x: 4.0 * x, 1.0, 0.3, 0.0)  # linear: 2π/√k
    # limited by the root tolerance on the turning point x_min (brentq), not by the quadrature
    assert T == pytest.approx(np.pi, rel=1e-10) and xmin == pytest.approx(-0.3, rel=1e-10)
    T, _ = exact_period(lambda x: x + GAMMA * x**3, 1.0, 3.0, 0.0)
    assert 2 * np.pi / T == pytest.approx(duffing_exact(3.0), rel=1e-10)


@pytest.fixture(scope="module")
def bearing_model():
    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 7.3e3)
    return OneMassAxialModel(213.0, (law, law), static_load_N=3000.0, excitation_N=700.0)


def _exact_omega(model, x_max):
    def g(x):
        x = np.asarray(x, float)
        f = model.internal_force(x.reshape(1, -1), np.zeros((1, x.size)))[0]
        return f.reshape(x.shape) - model.static_force[0]
    T, x_min = exact_period(g, model.mass_kg, x_max, model.equilibrium_position_m)
    return 2 * np.pi / T, x_min


@pytest.mark.parametrize("harmonics, amplitudes", [(7, [5e-6, 2e-5, 4e-5]), (15, [6e-5])])
def test_bearing_law_backbone_matches_period_integral(bearing_model, harmonics, amplitudes):
    """Asymmetric, singular at both films (loaded 3 kN, margin ≈ 1.2e-5 m left at 6e-5)."""
    b = backbone(bearing_model, amplitudes, harmonics=harmonics)
    for i in range(len(amplitudes)):
        w, x_min = _exact_omega(bearing_model, b.x_max_m[i])
        assert b.omega_rad_s[i] == pytest.approx(w, rel=1e-5)
        assert b.x_min_m[i] == pytest.approx(x_min, abs=1e-9 * 260e-6 * 1e3)
    # stiffening: the frequency rises with amplitude
    assert np.all(np.diff(b.omega_rad_s) > 0)


@pytest.mark.parametrize("harmonics, amplitudes", [(21, [2e-6, 7e-5]), (25, [5e-6, 3e-5, 7.2e-5])])
def test_bearing_law_backbone_large_jump_is_subdivided(bearing_model, harmonics, amplitudes):
    """A coarse grid up to ≈ 85 % of the 84 µm film margin: a single Newton from the previous
    point does not converge there; the step is subdivided and only the requested points kept."""
    b = backbone(bearing_model, amplitudes, harmonics=harmonics)
    np.testing.assert_array_equal(b.amplitude_m, amplitudes)
    assert b.omega_rad_s.shape == (len(amplitudes),) and b.coefficients_m.shape[0] == len(amplitudes)
    for i in range(len(amplitudes)):
        w, x_min = _exact_omega(bearing_model, b.x_max_m[i])
        assert b.omega_rad_s[i] == pytest.approx(w, rel=1e-5)
        assert b.x_min_m[i] == pytest.approx(x_min, abs=1e-9 * 260e-6 * 1e3)
        assert (b.x_max_m[i] - b.x_min_m[i]) / 2 == pytest.approx(amplitudes[i], rel=1e-9)
    assert np.all(np.abs(b.unfolding) < 1e-6)
    assert np.all(np.diff(b.omega_rad_s) > 0)


def test_bad_amplitudes(bearing_model):
    from thrustdyn.errors import ConvergenceError, FilmClosureError

    with pytest.raises(InputError):
        backbone(Duffing(), [0.0, 1.0])
    with pytest.raises(InputError, match="increasing"):  # not a backbone with ω < 0
        backbone(Duffing(), [2.0, 1.0])
    with pytest.raises(ConvergenceError):  # a Newton that does not converge is an error
        backbone(Duffing(c=0.0, P=0.0), [3.0], max_iter=2)
    # an oscillation wider than the float (260 µm) closes a film: an error, never a point
    with pytest.raises((FilmClosureError, ConvergenceError)):
        backbone(bearing_model, [5e-5, 1.4e-4])


def test_tabulated_bearing_curves_backbone_matches_period_integral(tmp_path):
    """The rig's two bearings as computed by the bearing layer (coarse isothermal pads,
    13 tabulated positions, log-log interpolation), loaded 5 kN through the loader."""
    from thrustdyn.bearing import compute_curves
    from thrustdyn.pad.options import PadSolverOptions

    opt = PadSolverOptions(thermal=False, n_r=9, n_theta=11)
    laws = tuple(
        compute_curves(build_bearing(name, clearance_um=600, speed_rpm=14000,
                                     inlet_temperature_C=55, pad_options=opt),
                       n_positions=13, workers=1, cache_dir=tmp_path)
        for name in ("decamillo-1", "decamillo-2"))
    model = OneMassAxialModel(213.0, laws, static_load_N=5000.0, excitation_N=700.0)
    A = np.array([1e-5, 5e-5, 1.5e-4])
    b = backbone(model, A, harmonics=15)
    for i in range(A.size):
        w, x_min = _exact_omega(model, b.x_max_m[i])
        assert b.omega_rad_s[i] == pytest.approx(w, rel=1e-6)
        assert b.x_min_m[i] == pytest.approx(x_min, abs=1e-10)
    assert b.omega_rad_s[-1] > 1.2 * b.omega_rad_s[0]  # clearly nonlinear at 150 µm


def test_a_turning_point_beyond_the_laws_domain_is_a_convergence_error():
    """A linear spring g = k·x whose law refuses x < -0.5 m: from x_max = 1 m the other turning
    point (-1 m) lies beyond the domain, which exact_period says (ConvergenceError), not a
    scipy bracketing error; inside the domain it gives the linear period 2π√(m/k)."""
    from thrustdyn.errors import ConvergenceError

    k, m = 4.0, 1.0

    def g(x):
        x = np.asarray(x, float)
        if np.any(x < -0.5):
            raise ValueError("outside the law's domain")
        return k * x

    T, x_min = exact_period(g, m, 0.4, 0.0)
    assert T == pytest.approx(2.0 * np.pi * np.sqrt(m / k), rel=1e-9)
    assert x_min == pytest.approx(-0.4, rel=1e-9)
    with pytest.raises(ConvergenceError):
        exact_period(g, m, 1.0, 0.0)
