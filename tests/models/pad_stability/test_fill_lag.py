"""The collar mode with the starved pads' fill lagged (models/pad_stability/fill_lag.py), for
both inlet layers of a directed supply (the film-fraction inlet's void, the uniform-thickness
inlet's starved strip): the characteristic root with the quasi-static fill is the assembled
system's eigenvalue, a zero lag gives it exactly, the lagged root is an eigenvalue of the
time-domain system with the fill states (a second method), and at bearing #2, 600 µm,
1500 l/min, 2 kN the lag does not change the sign of the damping of the unstable collar mode
(quasi-static ζ = −0.122 at 185.5 Hz film-fraction, −0.157 at 176.0 Hz uniform-thickness)."""

import numpy as np
import pytest

from thrustdyn.case import build_bearing
from thrustdyn.models.pad_stability import pad_stability
from thrustdyn.models.pad_stability.fill_lag import collar_mode_with_fill_lag
from thrustdyn.pad.dynamics import FillLag, InletStripLag

LAYERS = ("film-fraction", "uniform-thickness")


@pytest.fixture(scope="module", params=LAYERS)
def case(request):
    bearing = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
                            inlet_temperature_C=55, flow_l_min=1500, inlet_layer=request.param)
    return bearing, pad_stability(bearing, rotor_mass_kg=213.0, load_N=2000.0)


def test_quasi_static_root_is_the_assembled_eigenvalue(case):
    bearing, result = case
    collar = min((m for m in result.modes if m.kind == "collar axial"), key=lambda m: m.damping_ratio)
    none = collar_mode_with_fill_lag(result, bearing, time_constant_scale=0.0)
    assert none.eigenvalue_quasi_static == pytest.approx(collar.eigenvalue, rel=1e-8)
    assert none.eigenvalue_lagged == none.eigenvalue_quasi_static


# quasi-static (ζ, Hz) and lagged (ζ, Hz) of the collar mode, and the lag's kind, per layer
EXPECTED = {"film-fraction": ((-0.1217, 185.5), (-0.2965, 211.6), FillLag),
            "uniform-thickness": ((-0.1566, 176.0), (-0.2396, 179.6), InletStripLag)}


def test_the_lag_keeps_the_collar_mode_unstable_at_bearing_2(case):
    bearing, result = case
    lagged = collar_mode_with_fill_lag(result, bearing)
    (z_qs, f_qs), (z_lag, f_lag), _ = EXPECTED[bearing.oil_supply.inlet_layer]
    assert set(lagged.time_constants_s) == {"direct", "reverse"}  # both sides starved
    assert all(1e-4 < tau < 4e-4 for tau in lagged.time_constants_s.values())
    assert lagged.damping_ratio_quasi_static == pytest.approx(z_qs, abs=5e-4)
    assert lagged.damped_frequency_quasi_static_Hz == pytest.approx(f_qs, abs=0.1)
    # the lagged root itself is checked by a second method below (the time-domain system)
    assert not lagged.damping_changes_sign
    assert lagged.damping_ratio_lagged < lagged.damping_ratio_quasi_static
    assert lagged.damping_ratio_lagged == pytest.approx(z_lag, abs=1e-3)
    assert lagged.damped_frequency_lagged_Hz == pytest.approx(f_lag, abs=0.1)


def _fill_states(lag, scale):
    """(F (3, n), a_K (n, 3), a_C (n, 3), T (n, n)) of either lag: the film-fraction inlet's
    one void (n = 1, T = τ) or the uniform layer's strip (n nodes)."""
    if isinstance(lag, FillLag):
        return (lag.force_per_void[:, None], lag.void_stiffness[None], lag.void_damping[None],
                np.array([[scale * lag.time_constant_s]]))
    return lag.force_per_void, lag.void_stiffness, lag.void_damping, scale * lag.time_constants_s


def _lagged_state_matrix(result, bearing, scale):
    """First-order state matrix of the collar and one representative pad per side, with each
    starved pad's fill y (the inlet void, or the strip's voids) as states, assembled in the
    time domain:

        M z'' + C_z z' + K_z z − Wᵀ F y = 0,     T y' + y = a_K·q + a_C·q',   q = P z,

    the film force per pad being Kq + Cq' + F(y_qs − y). A second method beside the
    condensed characteristic equation that fill_lag.py solves."""
    from thrustdyn.pad.dynamics import pad_fill_lag

    system = result.system
    states = {s.side: s for s in result.operating_point.sides}
    sets = list(system.pad_sets)
    n_mech = 1 + 2 * len(sets)                      # X, then (pitch, roll) per side
    M, K, C = (np.zeros((n_mech, n_mech)) for _ in range(3))
    M[0, 0] = result.rotor_mass_kg
    fills = []                                      # (Wᵀ F, a_K P, a_C P, T) per starved side
    for k, ps in enumerate(sets):
        P = np.zeros((3, n_mech))
        P[0, 0], P[1, 1 + 2 * k], P[2, 2 + 2 * k] = ps.sign, 1.0, 1.0
        W = np.diag([ps.n_pads, 1.0, 1.0]) @ P      # the collar feels n pads, a pad itself
        K += W.T @ np.asarray(ps.K) @ P
        C += W.T @ np.asarray(ps.C) @ P
        for d, inertia in ((1, ps.pitch_inertia_kg_m2), (2, ps.roll_inertia_kg_m2)):
            M[d + 2 * k, d + 2 * k] = inertia
            C[d + 2 * k, d + 2 * k] += ps.tilt_damping_N_m_s_rad
        state = states[ps.side]
        lag = pad_fill_lag(state.geometry, bearing.lubricant, state.solution,
                           bearing.pad_options)
        if lag is not None:
            F, aK, aC, T = _fill_states(lag, scale)
            force, aKz, aCz = W.T @ F, aK @ P, aC @ P
            K += force @ aKz
            C += force @ aCz
            fills.append((force, aKz, aCz, T))
    n = 2 * n_mech + sum(T.shape[0] for *_, T in fills)
    A = np.zeros((n, n))
    Minv = np.linalg.inv(M)
    A[:n_mech, n_mech:2 * n_mech] = np.eye(n_mech)
    A[n_mech:2 * n_mech, :n_mech] = -Minv @ K
    A[n_mech:2 * n_mech, n_mech:2 * n_mech] = -Minv @ C
    r = 2 * n_mech
    for force, aK, aC, T in fills:
        s = slice(r, r + T.shape[0])
        Tinv = np.linalg.inv(T)
        A[n_mech:2 * n_mech, s] = Minv @ force
        A[s, :n_mech], A[s, n_mech:2 * n_mech], A[s, s] = Tinv @ aK, Tinv @ aC, -Tinv
        r = s.stop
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
    τ) against the eigenvalues of the state matrix assembled with the fill as states."""
    bearing, result = case
    lagged = collar_mode_with_fill_lag(result, bearing)
    assert isinstance(pad_fill_lag_of(result, bearing), EXPECTED[bearing.oil_supply.inlet_layer][2])
    followed = _followed_eigenvalue(result, bearing, lagged.eigenvalue_quasi_static,
                                    np.linspace(1e-3, 1.0, 200))
    assert followed == pytest.approx(lagged.eigenvalue_lagged, rel=1e-6)
    # and the small-τ system tends to the quasi-static root
    small = _followed_eigenvalue(result, bearing, lagged.eigenvalue_quasi_static, [1e-6])
    assert small == pytest.approx(lagged.eigenvalue_quasi_static, rel=1e-4)


def pad_fill_lag_of(result, bearing):
    """The direct side's lag of a result."""
    from thrustdyn.pad.dynamics import pad_fill_lag

    state = result.operating_point.sides[0]
    return pad_fill_lag(state.geometry, bearing.lubricant, state.solution, bearing.pad_options)
