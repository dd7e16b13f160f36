"""The collar mode with the starved pads' inlet fill lagged (models/pad_stability/fill_lag.py):
the characteristic root with the quasi-static fill is the assembled system's eigenvalue, τ = 0
gives it exactly, and at bearing #2, 600 µm, 1500 l/min, 2 kN the lag does not change the sign
of the damping of the unstable collar mode (ζ = −0.12 at 185 Hz quasi-static)."""

import numpy as np
import pytest

from thrustdyn.case import build_bearing
from thrustdyn.models.pad_stability import pad_stability
from thrustdyn.models.pad_stability.fill_lag import collar_mode_with_fill_lag


@pytest.fixture(scope="module")
def case():
    bearing = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
                            inlet_temperature_C=55, flow_l_min=1500,
                            inlet_layer="film-fraction")
    return bearing, pad_stability(bearing, rotor_mass_kg=213.0, load_N=2000.0)


def test_quasi_static_root_is_the_assembled_eigenvalue(case):
    bearing, result = case
    collar = min((m for m in result.modes if m.kind == "collar axial"), key=lambda m: m.damping_ratio)
    none = collar_mode_with_fill_lag(result, bearing, time_constant_scale=0.0)
    assert none.eigenvalue_quasi_static == pytest.approx(collar.eigenvalue, rel=1e-8)
    assert none.eigenvalue_lagged == none.eigenvalue_quasi_static


def test_the_lag_keeps_the_collar_mode_unstable_at_bearing_2(case):
    bearing, result = case
    lagged = collar_mode_with_fill_lag(result, bearing)
    assert set(lagged.time_constants_s) == {"direct", "reverse"}  # both sides starved
    assert all(2e-4 < tau < 4e-4 for tau in lagged.time_constants_s.values())
    assert lagged.damping_ratio_quasi_static == pytest.approx(-0.1217, abs=5e-4)
    assert lagged.damped_frequency_quasi_static_Hz == pytest.approx(185.5, abs=0.1)
    # the lagged root itself is checked by a second method below (the time-domain system)
    assert not lagged.damping_changes_sign
    assert lagged.damping_ratio_lagged < lagged.damping_ratio_quasi_static



def _lagged_state_matrix(result, bearing, scale):
    """First-order state matrix of the collar and one representative pad per side, with each
    starved pad's inlet void σ a state, assembled in the time domain:

        M z'' + C_z z' + K_z z − Wᵀm σ = 0,     τ σ' + σ = a_K·q + a_C·q',   q = T z,

    the film force per pad being Kq + Cq' + m(σ_qs − σ). A second method beside the
    condensed characteristic equation that fill_lag.py solves."""
    from thrustdyn.pad.dynamics import pad_fill_lag

    system = result.system
    states = {s.side: s for s in result.operating_point.sides}
    sets = list(system.pad_sets)
    n_mech = 1 + 2 * len(sets)                      # X, then (pitch, roll) per side
    M, K, C = (np.zeros((n_mech, n_mech)) for _ in range(3))
    M[0, 0] = result.rotor_mass_kg
    voids = []                                      # (Wᵀm, a_K T, a_C T, τ) per starved side
    for k, ps in enumerate(sets):
        T = np.zeros((3, n_mech))
        T[0, 0], T[1, 1 + 2 * k], T[2, 2 + 2 * k] = ps.sign, 1.0, 1.0
        W = np.diag([ps.n_pads, 1.0, 1.0]) @ T      # the collar feels n pads, a pad itself
        K += W.T @ np.asarray(ps.K) @ T
        C += W.T @ np.asarray(ps.C) @ T
        for d, inertia in ((1, ps.pitch_inertia_kg_m2), (2, ps.roll_inertia_kg_m2)):
            M[d + 2 * k, d + 2 * k] = inertia
            C[d + 2 * k, d + 2 * k] += ps.tilt_damping_N_m_s_rad
        state = states[ps.side]
        lag = pad_fill_lag(state.geometry, bearing.lubricant, state.solution,
                           bearing.pad_options)
        if lag is not None:
            force = W.T @ lag.force_per_void
            aK, aC = lag.void_stiffness @ T, lag.void_damping @ T
            K += np.outer(force, aK)
            C += np.outer(force, aC)
            voids.append((force, aK, aC, scale * lag.time_constant_s))
    n = 2 * n_mech + len(voids)
    A = np.zeros((n, n))
    Minv = np.linalg.inv(M)
    A[:n_mech, n_mech:2 * n_mech] = np.eye(n_mech)
    A[n_mech:2 * n_mech, :n_mech] = -Minv @ K
    A[n_mech:2 * n_mech, n_mech:2 * n_mech] = -Minv @ C
    for j, (force, aK, aC, tau) in enumerate(voids):
        r = 2 * n_mech + j
        A[n_mech:2 * n_mech, r] = Minv @ force
        A[r, :n_mech], A[r, n_mech:2 * n_mech], A[r, r] = aK / tau, aC / tau, -1.0 / tau
    return A


def _followed_eigenvalue(result, bearing, start, scales):
    """The state matrix's eigenvalue followed from ``start`` through the τ scales, nearest
    neighbour at each step (steps small against the roots' spacing)."""
    lam = start
    for scale in scales:
        eig = np.linalg.eigvals(_lagged_state_matrix(result, bearing, scale))
        lam = eig[np.argmin(np.abs(eig - lam))]
    return lam


def test_the_lagged_root_is_an_eigenvalue_of_the_time_domain_system(case):
    """The characteristic root of the condensed pads with the lagged fill (Newton, followed in
    τ) against the eigenvalues of the state matrix assembled with the void as a state."""
    bearing, result = case
    lagged = collar_mode_with_fill_lag(result, bearing)
    followed = _followed_eigenvalue(result, bearing, lagged.eigenvalue_quasi_static,
                                    np.linspace(1e-3, 1.0, 200))
    assert followed == pytest.approx(lagged.eigenvalue_lagged, rel=1e-6)
    # and the small-τ system tends to the quasi-static root
    small = _followed_eigenvalue(result, bearing, lagged.eigenvalue_quasi_static, [1e-6])
    assert small == pytest.approx(lagged.eigenvalue_quasi_static, rel=1e-4)
