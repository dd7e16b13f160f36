"""A one-mass model floating at zero load inside its bearings' dead bands (issue 20, item 3):
the stated state (collars at their band centres), the exact free-mass orbit against time
integration of the model's own force law, and the frequency below which the orbit reaches a
face (closed form)."""

import numpy as np
import pytest

from thrustdyn.bearing import BearingCurves, SideTable
from thrustdyn.errors import InputError
from thrustdyn.models.axial.floating import (
    axial_frequency_response,
    floating_response,
    free_band_frequency_rad_s,
)
from thrustdyn.models.axial.one_mass import InstalledBearing, OneMassAxialModel
from thrustdyn.solvers.time_integration import SineExcitation, integrate

CL = 260e-6
MASS = 213.0
A0 = 700.0


def _table(end_m):
    s = np.geomspace(8e-6, end_m, 12)
    w, c = 1e5 * (50e-6 / s) ** 2, 1e5 * (50e-6 / s) ** 3
    return SideTable(position_m=s, film_m=s, load_N=w, damping_N_s_m=c, damping_frozen_N_s_m=c,
                     damping_free_N_s_m=c, h_min_m=0.8 * s, p_max_Pa=1e6 + 0 * s,
                     T_max_K=330.0 + 0 * s, n_pads=6, dry_beyond=True)


def _law(direct_end, reverse_end):
    return BearingCurves(clearance_m=CL, direct=_table(direct_end), reverse=_table(reverse_end),
                         position_m=np.linspace(8e-6, CL - 8e-6, 9))


def _model(load_N=0.0):
    # bands 60-170 µm (half 55 µm) and 80-190 µm (half 55 µm): centres 115 and 135 µm
    laws = (_law(60e-6, 90e-6), _law(80e-6, 70e-6))
    return OneMassAxialModel(MASS, tuple(InstalledBearing(l, f"bearing-{k + 1}")
                                         for k, l in enumerate(laws)),
                             static_load_N=load_N, excitation_N=A0)


def test_the_zero_load_state_is_stated_at_the_band_centres():
    model = _model()
    assert model.floats
    assert model.equilibrium_position_m == 0.0
    np.testing.assert_array_equal(model.housing_offsets_m, [0.0, 0.0])
    x = np.ravel(model.collar_positions(np.array(0.0)))
    assert x == pytest.approx([115e-6, 135e-6], rel=1e-12)
    lin = model.linearised()
    assert lin.stiffness_N_m == 0.0 and lin.damping_N_s_m == 0.0


def test_a_loaded_model_does_not_float():
    assert not _model(load_N=1e3).floats
    assert not OneMassAxialModel(MASS, (InstalledBearing(_law(150e-6, 150e-6)),),
                                 load_mode="shaft").floats  # films overlap: no band


def test_free_band_frequency_is_where_the_orbit_just_reaches_a_face():
    model = _model()
    w_free = free_band_frequency_rad_s(model)
    assert w_free == pytest.approx(np.sqrt(A0 / (MASS * 55e-6)), rel=1e-9)
    r = floating_response(model, (0.5 * w_free, 4 * w_free))
    assert not r.success and "strikes a face" in r.message
    assert r.omega_rad_s[0] == pytest.approx(w_free, rel=1e-8)
    # at ω_free the orbit's extreme touches the nearer faces: bearing-1's direct face at 60 µm
    assert r.min_film_m[0] == pytest.approx(60e-6, rel=1e-6)
    with pytest.raises(InputError, match="strikes a face every cycle"):
        floating_response(model, (0.2 * w_free, 0.9 * w_free))


def test_the_floating_orbit_is_a_periodic_solution_of_the_model():
    """Second method: integrating the model's own force law (dead bands, jumps at the edges)
    from the orbit's state at t = 0 keeps the collar on that orbit and off both faces."""
    model = _model()
    w = 2.0 * free_band_frequency_rad_s(model)
    r = axial_frequency_response(model, (w, 1.5 * w), harmonics=3)
    X = float(r.amplitude_m[0, 0])
    assert X == pytest.approx(A0 / (MASS * w**2), rel=1e-12)
    assert r.coefficients_m[0, 2, 0] == pytest.approx(-X)  # u = −X sin ωt
    period = 2 * np.pi / w
    t = np.linspace(0.0, 5 * period, 401)
    res = integrate(model, (0.0, t[-1]), SineExcitation(w), x0=np.array([0.0]),
                    v0=np.array([-X * w]), t_eval=t, method="LSODA", rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(res.x_m[0], -X * np.sin(w * t), atol=1e-4 * X)
    assert np.ptp(res.x_m[0]) == pytest.approx(2 * X, rel=1e-3)
