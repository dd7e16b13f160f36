"""The nonlinear collar + pads model: its film tables against direct pad solves at states
between the nodes, its Jacobians against finite differences of its own forces, its
linearisation against the linear pad-stability model, the dead band, the pivot dissipation."""

import numpy as np
import pytest

from thrustdyn.case import build_bearing
from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability import pad_stability
from thrustdyn.models.pad_stability.collar_pads import PivotDissipation, collar_pads_system
from thrustdyn.models.pad_stability.film_table import _node_solve
from thrustdyn.pad import PadSolverOptions
from thrustdyn.solvers.linear import linear_modes_at
from thrustdyn.solvers.static import solve_static
from thrustdyn.units import kn_to_n


@pytest.fixture(scope="module")
def starved_case():
    """Bearing #2, 600 µm, 1500 l/min (both sides starved), 2 kN: the linear instability."""
    bearing = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
                            inlet_temperature_C=55, lubricant="ISO VG32",
                            pad_options=PadSolverOptions(n_r=21, n_theta=31), flow_l_min=1500,
                            flow_split_direct=0.5, inlet_layer="film-fraction")
    linear = pad_stability(bearing, rotor_mass_kg=213.0, load_N=kn_to_n(2.0))
    system = collar_pads_system(bearing, linear.operating_point, rotor_mass_kg=213.0,
                                pad_sets=linear.system.pad_sets)
    return bearing, linear, system


@pytest.fixture(scope="module")
def strip_case():
    """The same point with the uniform-thickness inlet layer (its starved strips lag)."""
    bearing = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
                            inlet_temperature_C=55, lubricant="ISO VG32",
                            pad_options=PadSolverOptions(n_r=21, n_theta=31), flow_l_min=1500,
                            flow_split_direct=0.5, inlet_layer="uniform-thickness")
    linear = pad_stability(bearing, rotor_mass_kg=213.0, load_N=kn_to_n(2.0))
    system = collar_pads_system(bearing, linear.operating_point, rotor_mass_kg=213.0,
                                pad_sets=linear.system.pad_sets)
    return bearing, linear, system


def test_tables_against_direct_solves_between_the_nodes(starved_case):
    """At 12 states off the nodes (inside the tables), Q₀ against solve_pad_film: W within
    1 % of the static pad load, the moments within 0.5 % of W₀·r_p; C against the solver's
    squeeze linearisation within 5 % of the static pad's largest entry (C changes in steps where the
    cavitation set moves across a grid cell: its h-slopes are centred differences)."""
    bearing, linear, system = starved_case
    rng = np.random.default_rng(7)
    for state, side in zip(linear.operating_point.sides, system.sides):
        t = side.table
        h0, a0, b0 = t.reference
        w0 = state.pad_load_N
        moment_scale = w0 * state.geometry.pivot_radius_m
        for _ in range(6):
            h = rng.uniform(*t.film_range_m)
            a = a0 + t.tilt_slope_rad_m[0] * (h - h0) + rng.uniform(-0.9, 0.9) * t.pitch_nodes_rad[-1]
            b = b0 + t.tilt_slope_rad_m[1] * (h - h0) + rng.uniform(-0.9, 0.9) * t.roll_nodes_rad[-1]
            found = _node_solve(state, bearing, h, a, b, state.solution)
            Q, dQ, dQv = t.evaluate(np.array([[h], [a], [b]]), np.zeros((3, 1)))
            if found is None:
                np.testing.assert_allclose(Q[:, 0], 0.0, atol=1e-2 * w0)
                continue
            direct, _, C, _ = found
            assert abs(Q[0, 0] - direct[0]) <= 1e-2 * w0
            assert np.all(np.abs(Q[1:, 0] - direct[1:]) <= 5e-3 * moment_scale)
            assert np.max(np.abs(-dQv[:, :, 0] - C)) <= 5e-2 * np.max(np.abs(state.C))


def test_jacobians_are_the_derivatives_of_the_forces(starved_case):
    """∂f/∂x and ∂f/∂v against centred differences of f at a state off the static one, with
    velocities (and with the pivot friction on)."""
    bearing, linear, base = starved_case
    tables = tuple(s.table for s in base.sides)
    for dissipation in (PivotDissipation(), PivotDissipation(tilt_damping_N_m_s_rad=0.7,
                                                             friction_arm_m=1e-4,
                                                             friction_rate_rad_s=0.05)):
        system = collar_pads_system(bearing, linear.operating_point, rotor_mass_kg=213.0,
                                    pad_sets=linear.system.pad_sets, tables=tables,
                                    dissipation=dissipation)
        n = system.n_dof
        rng = np.random.default_rng(3)
        scale = np.where(np.arange(n) == 0, 2e-6, 2e-5)
        x = system.reference_position + rng.normal(size=n) * scale
        v = rng.normal(size=n) * scale * 600.0
        _, kx, cv = system.internal_force(x[:, None], v[:, None])
        for j in range(n):
            e = np.zeros(n)
            e[j] = 1e-4 * scale[j]
            fp = system.internal_force((x + e)[:, None], v[:, None])[0][:, 0]
            fm = system.internal_force((x - e)[:, None], v[:, None])[0][:, 0]
            gp = system.internal_force(x[:, None], (v + 600 * e)[:, None])[0][:, 0]
            gm = system.internal_force(x[:, None], (v - 600 * e)[:, None])[0][:, 0]
            np.testing.assert_allclose((fp - fm) / (2 * e[j]), kx[:, j, 0],
                                       atol=1e-5 * np.max(np.abs(kx[:, j, 0])))
            np.testing.assert_allclose((gp - gm) / (1200 * e[j]), cv[:, j, 0],
                                       atol=1e-5 * np.max(np.abs(cv[:, j, 0])) + 1e-12)


def test_static_state_and_modes_reproduce_the_linear_model(starved_case):
    """The model's static state is the linear model's operating point, and its Jacobian's
    least damped mode (modal engine) is the linear model's unstable collar mode:
    185.49 Hz, ζ = −0.1217 (tables: within 0.3 % and 1 %)."""
    _, linear, system = starved_case
    x = solve_static(system, system.reference_position).x
    assert x[0] == pytest.approx(linear.operating_point.x_m, abs=1e-9)
    modes = linear_modes_at(system, x)
    under = ~modes.overdamped
    i = np.argmin(np.where(under, modes.damping_ratio, np.inf))
    ld = linear.least_damped
    assert modes.damped_frequency_Hz[i] == pytest.approx(ld.damped_frequency_Hz, rel=3e-3)
    assert modes.damping_ratio[i] == pytest.approx(ld.damping_ratio, rel=1e-2)
    assert ld.damping_ratio < 0


def test_collar_tilts_reproduce_the_linear_model_with_tilts(starved_case):
    """With the collar's two tilts as DOFs (inertia 2.5 kg·m², restraint 10⁶ N·m/rad) the
    model's Jacobian modes match the linear model's with the same tilts: every mode of the
    linear model below 400 Hz within 2 % in frequency and 0.02 in ζ (the heavily damped pad
    modes go through the tilt splines' derivatives, 0.4 % off the solver's K), the collar's
    axial mode within 0.3 %."""
    from thrustdyn.models.pad_stability import CollarTilt

    bearing, linear, system = starved_case
    tilt = CollarTilt(inertia_kg_m2=2.5, stiffness_N_m_rad=1e6)
    tilted = pad_stability(bearing, rotor_mass_kg=213.0, load_N=kn_to_n(2.0), collar_tilt=tilt)
    model = collar_pads_system(bearing, tilted.operating_point, rotor_mass_kg=213.0,
                               pad_sets=tilted.system.pad_sets, collar_tilt=tilt,
                               tables=tuple(s.table for s in system.sides))
    assert model.n_dof == system.n_dof + 2
    x = solve_static(model, model.reference_position).x
    modes = linear_modes_at(model, x)
    f = modes.damped_frequency_Hz[~modes.overdamped]
    z = modes.damping_ratio[~modes.overdamped]
    for m in tilted.modes:
        if m.damped_frequency_Hz > 400:
            continue
        k = np.argmin(np.abs(f - m.damped_frequency_Hz) + 100 * np.abs(z - m.damping_ratio))
        assert f[k] == pytest.approx(m.damped_frequency_Hz, rel=2e-2)
        assert z[k] == pytest.approx(m.damping_ratio, abs=2e-2)
        if m.kind == "collar axial":
            assert f[k] == pytest.approx(m.damped_frequency_Hz, rel=3e-3)


def test_dead_band_side_without_film_carries_nothing(starved_case):
    """Past the gap where the starved direct pad unloads (the pad solver: W = 0 there), the
    table gives zero force and damping too."""
    bearing, linear, system = starved_case
    state = linear.operating_point.direct
    t = system.sides[0].table
    h = t.film_range_m[1] * 0.999
    a = t.reference[1] + t.tilt_slope_rad_m[0] * (h - t.reference[0])
    b = t.reference[2] + t.tilt_slope_rad_m[1] * (h - t.reference[0])
    found = _node_solve(state, bearing, h, a, b, state.solution)
    direct = np.zeros(3) if found is None else found[0]
    assert direct[0] <= 1e-6 * state.pad_load_N
    Q, _, dQv = t.evaluate(np.array([[h], [a], [b]]), np.zeros((3, 1)))
    assert abs(Q[0, 0]) <= 1e-3 * state.pad_load_N


@pytest.mark.parametrize("field", ["tilt_damping_N_m_s_rad", "friction_arm_m",
                                   "pivot_damping_N_s_m", "friction_rate_rad_s"])
def test_negative_dissipation_is_an_input_error(field):
    with pytest.raises(InputError, match=field):
        PivotDissipation(**{field: -1.0})


def _lagged(bearing, linear, system, scale, dissipation=None):
    return collar_pads_system(bearing, linear.operating_point, rotor_mass_kg=213.0,
                              pad_sets=linear.system.pad_sets,
                              tables=tuple(s.table for s in system.sides),
                              meniscus_lag_scale=scale, dissipation=dissipation)


def _collar_mode(system):
    """λ of the collar axial mode (the least damped one at this point, with and without the
    lag) and the static state."""
    x = solve_static(system).x
    m = linear_modes_at(system, x)
    under = np.flatnonzero(~m.overdamped & (m.damped_frequency_Hz > 0))
    i = under[np.argmin(m.damping_ratio[under])]
    w = 2 * np.pi * m.natural_frequency_Hz[i]
    return complex(-m.damping_ratio[i] * w, 2 * np.pi * m.damped_frequency_Hz[i]), x


def test_the_meniscus_lag_off_is_the_quasi_static_model_and_its_small_tau_limit(starved_case):
    """Lag off: no fill DOFs, no first-order DOFs declared. With the lag, one fill state per
    starved pad (both sides here), no inertia, rate coefficient k_ζ·τ; the static state is the
    lag-free one (the fill sits at its quasi-static value) and, as τ → 0, the collar mode
    tends to the lag-free one with a shift linear in τ (halving τ halves it)."""
    bearing, linear, system = starved_case
    assert not hasattr(system, "first_order_dofs")
    lam0, x0 = _collar_mode(system)
    shifts = []
    for scale in (1e-3, 2e-3):
        lagged = _lagged(bearing, linear, system, scale)
        n_fill = sum(s.n_pads for s in system.sides)
        assert lagged.n_dof == system.n_dof + n_fill
        assert lagged.first_order_dofs.tolist() == list(range(system.n_dof, lagged.n_dof))
        assert np.all(np.diag(lagged.mass_matrix)[system.n_dof:] == 0.0)
        lam, x = _collar_mode(lagged)
        np.testing.assert_allclose(x[:system.n_dof], x0, rtol=0, atol=1e-12 * np.abs(x0).max())
        np.testing.assert_allclose(x[system.n_dof:], 0.0, atol=1e-12)
        shifts.append(lam - lam0)
    assert abs(shifts[0]) < 1e-3 * abs(lam0)
    assert shifts[1] / shifts[0] == pytest.approx(2.0, rel=2e-2)
    with pytest.raises(InputError, match="meniscus_lag_scale"):
        _lagged(bearing, linear, system, 0.0)


def test_the_lagged_collar_mode_against_the_linear_models_characteristic_root(starved_case):
    """τ = the meniscus's transport time: the nonlinear model's collar mode (its Jacobian's
    first-order state matrix, tables) against the root of the linear model's characteristic
    equation with the lagged impedance (fill_lag.py, Newton in λ on the condensed pads): the
    same physics by two methods, within the tables' accuracy (0.12 % in frequency without the
    lag): 0.5 % in frequency, 1 % in the damping ratio."""
    from thrustdyn.models.pad_stability import collar_mode_with_fill_lag

    bearing, linear, system = starved_case
    lam, _ = _collar_mode(_lagged(bearing, linear, system, 1.0))
    root = collar_mode_with_fill_lag(linear, bearing, 1.0)
    assert lam.imag == pytest.approx(root.eigenvalue_lagged.imag, rel=5e-3)
    assert -lam.real / abs(lam) == pytest.approx(root.damping_ratio_lagged, rel=1e-2)
    # the lag moves it: destabilising here (ζ −0.12 → −0.30, 185 → 212 Hz)
    assert lam.real > 2.0 * _collar_mode(system)[0].real


def test_the_lag_destabilises_the_reverse_pads_tilt_modes_as_their_own_root_says(starved_case):
    """With the lag the model has a pad-tilt pair near 193 Hz with ζ < 0 (the collar still):
    against the root of one reverse pad's tilt equation with the collar held,
    det(J·λ² + Z_tt(λ)) = 0, Z the pad's lagged impedance (pad.dynamics.FillLag on the
    linear model's K, C): within 1 % in frequency, both negative in damping; without the lag
    the same equation gives the model's stable 167.6 Hz direct-pad pair."""
    from thrustdyn.pad.dynamics import pad_fill_lag

    bearing, linear, system = starved_case
    states = {s.side: s for s in linear.operating_point.sides}

    def pad_root(side, lagged, guess_Hz):
        ps = next(p for p in linear.system.pad_sets if p.side == side)
        st = states[side]
        lag = pad_fill_lag(st.geometry, bearing.lubricant, st.solution, bearing.pad_options)
        J = np.diag([ps.pitch_inertia_kg_m2, ps.roll_inertia_kg_m2])

        def g(lam):
            w = np.array([-1j * lam])
            Z = ps.K + 1j * w[0] * ps.C + (lag.impedance(w)[0] if lagged else 0.0)
            return np.linalg.det(J * lam**2 + Z[1:, 1:])

        lam = complex(0.0, 2 * np.pi * guess_Hz)
        for _ in range(60):
            h = 1e-7 * abs(lam)
            step = g(lam) / ((g(lam + h) - g(lam - h)) / (2 * h))
            lam -= step
            if abs(step) < 1e-12 * abs(lam):
                return lam
        raise AssertionError("no root")

    def pairs(model):
        m = linear_modes_at(model, solve_static(model).x)
        u = np.flatnonzero(~m.overdamped)
        return m.damped_frequency_Hz[u], m.damping_ratio[u]

    f, z = pairs(_lagged(bearing, linear, system, 1.0))
    lam = pad_root("reverse", True, 193.0)
    i = np.argmin(np.abs(f - lam.imag / (2 * np.pi)))
    assert f[i] == pytest.approx(lam.imag / (2 * np.pi), rel=1e-2)
    assert z[i] < 0 and -lam.real / abs(lam) < 0
    f0, z0 = pairs(system)
    lam0 = pad_root("direct", False, 167.0)
    i = np.argmin(np.abs(f0 - lam0.imag / (2 * np.pi)))
    assert f0[i] == pytest.approx(lam0.imag / (2 * np.pi), rel=1e-3)
    assert z0[i] == pytest.approx(-lam0.real / abs(lam0), rel=1e-2)


def test_jacobians_with_the_fill_states_are_the_derivatives_of_the_forces(starved_case):
    """As without the lag, at a state off the static one with velocities, fills off their
    quasi-static values and the pivot friction on."""
    bearing, linear, base = starved_case
    system = _lagged(bearing, linear, base, 1.0, PivotDissipation(
        tilt_damping_N_m_s_rad=0.7, friction_arm_m=1e-4, friction_rate_rad_s=0.05))
    n = system.n_dof
    rng = np.random.default_rng(5)
    scale = np.where(np.arange(n) == 0, 2e-6, 2e-5)
    scale[system.first_order_dofs] = 2e-6
    x = system.reference_position + rng.normal(size=n) * scale
    v = rng.normal(size=n) * scale * 600.0
    _, kx, cv = system.internal_force(x[:, None], v[:, None])
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1e-4 * scale[j]
        fp = system.internal_force((x + e)[:, None], v[:, None])[0][:, 0]
        fm = system.internal_force((x - e)[:, None], v[:, None])[0][:, 0]
        gp = system.internal_force(x[:, None], (v + 600 * e)[:, None])[0][:, 0]
        gm = system.internal_force(x[:, None], (v - 600 * e)[:, None])[0][:, 0]
        np.testing.assert_allclose((fp - fm) / (2 * e[j]), kx[:, j, 0],
                                   atol=1e-5 * np.max(np.abs(kx[:, j, 0])))
        np.testing.assert_allclose((gp - gm) / (1200 * e[j]), cv[:, j, 0],
                                   atol=1e-5 * np.max(np.abs(cv[:, j, 0])) + 1e-12)
    # the contract of first-order DOFs: C constant diagonal on them, no inertial row on their rates
    first = system.first_order_dofs
    inertial = np.setdiff1d(np.arange(n), first)
    np.testing.assert_array_equal(cv[first][:, first, 0],
                                  np.diag(system.first_order_rate_coefficients))
    assert not np.any(cv[inertial][:, first, 0])


def _compliant(bearing, system, stiffness_N_m):
    """The model on linear pivots of stiffness k_p (pads 40 mm thick), the rigid model's
    tables (the films, hence the tables, do not depend on the pivot: the same pad load gives
    the same film, the collar moves by the deflection)."""
    from thrustdyn.bearing.pivot import LinearPivot

    linear = pad_stability(bearing, rotor_mass_kg=213.0, load_N=kn_to_n(2.0),
                           pivot=LinearPivot(pad_stiffness_N_m=stiffness_N_m),
                           pad_thickness_m=0.04)
    model = collar_pads_system(bearing, linear.operating_point, rotor_mass_kg=213.0,
                               pad_sets=linear.system.pad_sets,
                               tables=tuple(s.table for s in system.sides))
    return linear, model


def _collar_stiffness(model, x):
    """The collar's static axial stiffness with every pad DOF free: the Schur complement of
    the Jacobian ∂f/∂x onto the collar's axial DOF."""
    _, K, _ = model.internal_force(x.reshape(-1, 1), np.zeros((model.n_dof, 1)))
    K = K[:, :, 0]
    return K[0, 0] - K[0, 1:] @ np.linalg.solve(K[1:, 1:], K[1:, 0])


def test_compliant_pivots_are_springs_in_series_with_the_films(starved_case):
    """Closed forms on linear pivots (k_p = 3·10⁸ N/m): (1) each pivot spring sits under its
    pad's film, tilts free, so the collar's static axial stiffness is
    Σ_sides N·k_f·k_p/(k_f + k_p), k_f each pad's film stiffness condensed on its pivot film
    at that state (from the table's own derivatives); (2) the pivots deflect by W/k_p, so the
    two films share the float plus both deflections, h_d + h_r = cl + W_d/k_p + W_r/k_p."""
    bearing, linear, system = starved_case
    k_p = 3e8
    _, model = _compliant(bearing, system, k_p)
    assert model.n_dof == system.n_dof + sum(s.n_pads for s in system.sides)
    x = solve_static(model, model.reference_position).x
    coords = model.film_coordinates(x.reshape(-1, 1), np.zeros((model.n_dof, 1)))
    expected, loads, films = 0.0, [], []
    for ps, _, _, q, _ in coords:
        Q, dQ, _ = ps.table.evaluate(q[:, 0, :], np.zeros((3, 1)))
        k = -dQ[:, :, 0]
        k_f = k[0, 0] - k[0, 1:] @ np.linalg.solve(k[1:, 1:], k[1:, 0])
        expected += ps.n_pads * k_f * k_p / (k_f + k_p)
        loads.append(Q[0, 0])
        films.append(q[0, 0, 0])
        np.testing.assert_allclose(q[0], q[0, 0, 0], rtol=1e-12)  # identical pads
    assert _collar_stiffness(model, x) == pytest.approx(expected, rel=1e-6)
    rigid = _collar_stiffness(system, solve_static(system, system.reference_position).x)
    assert expected < 0.97 * rigid  # the compliance matters at this k_p
    assert sum(films) == pytest.approx(system.clearance_m + sum(loads) / k_p, rel=1e-9)


def test_stiff_pivots_tend_to_the_rigid_model(starved_case):
    """k_p → ∞: the least damped mode of the Jacobian (modal engine) tends to the rigid-pivot
    model's (185.5 Hz, ζ = −0.12), the difference falling as 1/k_p (×10 stiffer, ÷10; 1e-4 of
    the frequency at 10¹¹ N/m)."""
    from thrustdyn.studies.self_excited import least_damped_of

    bearing, _, system = starved_case
    f0, z0 = least_damped_of(system)
    gaps = []
    for k_p in (1e10, 1e11):
        _, model = _compliant(bearing, system, k_p)
        f, z = least_damped_of(model)
        gaps.append((abs(f - f0) / f0, abs(z - z0)))
    assert gaps[1][0] <= 3e-4 and gaps[1][1] <= 3e-4
    assert gaps[0][0] / gaps[1][0] == pytest.approx(10.0, rel=0.1)


def test_the_strips_lagged_collar_mode_against_the_linear_models_characteristic_root(strip_case):
    """Uniform-thickness inlet: one fill state per strip node and pad (pad.dynamics.
    InletStripLag), the static state the lag-free one; the nonlinear model's lagged collar
    mode against the linear model's characteristic root with the strip's lagged impedance,
    within the tables' accuracy as for the film-fraction inlet (0.5 % in frequency, 1 % in ζ)."""
    from thrustdyn.models.pad_stability import collar_mode_with_fill_lag
    from thrustdyn.pad.dynamics import InletStripLag

    bearing, linear, system = strip_case
    lagged = _lagged(bearing, linear, system, 1.0)
    lags = [s.fill_lag for s in lagged.sides]
    assert all(isinstance(lag, InletStripLag) for lag in lags)
    n_fill = sum(s.n_pads * s.fill_lag.n_states for s in lagged.sides)
    assert lagged.n_dof == system.n_dof + n_fill
    lam, x = _collar_mode(lagged)
    x0 = solve_static(system).x
    np.testing.assert_allclose(x[:system.n_dof], x0, rtol=0, atol=1e-12 * np.abs(x0).max())
    np.testing.assert_allclose(x[system.n_dof:], 0.0, atol=1e-12)
    root = collar_mode_with_fill_lag(linear, bearing, 1.0)
    assert lam.imag == pytest.approx(root.eigenvalue_lagged.imag, rel=5e-3)
    assert -lam.real / abs(lam) == pytest.approx(root.damping_ratio_lagged, rel=1e-2)
    assert lam.real > _collar_mode(system)[0].real  # destabilising here too


def test_jacobians_with_the_strips_fill_states_are_the_derivatives_of_the_forces(strip_case):
    """The strip's coupled fill equations k_ζ·(D ζ̇ + R(ζ − ζ_qs)): the Jacobians against
    centred differences at a state off the static one, on one pad's DOFs and fills and the
    collar; the first-order contract (C constant diagonal on the fills)."""
    bearing, linear, base = strip_case
    system = _lagged(bearing, linear, base, 1.0)
    n = system.n_dof
    rng = np.random.default_rng(11)
    scale = np.where(np.arange(n) == 0, 2e-6, 2e-5)
    scale[system.first_order_dofs] = 2e-6
    x = system.reference_position + rng.normal(size=n) * scale
    v = rng.normal(size=n) * scale * 600.0
    _, kx, cv = system.internal_force(x[:, None], v[:, None])
    names = system.dof_names
    probe = [0] + [j for j, name in enumerate(names) if name.startswith("reverse[0].")]
    assert sum(".fill[" in names[j] for j in probe) >= 2
    for j in probe:
        e = np.zeros(n)
        e[j] = 1e-4 * scale[j]
        fp = system.internal_force((x + e)[:, None], v[:, None])[0][:, 0]
        fm = system.internal_force((x - e)[:, None], v[:, None])[0][:, 0]
        gp = system.internal_force(x[:, None], (v + 600 * e)[:, None])[0][:, 0]
        gm = system.internal_force(x[:, None], (v - 600 * e)[:, None])[0][:, 0]
        np.testing.assert_allclose((fp - fm) / (2 * e[j]), kx[:, j, 0],
                                   atol=1e-5 * np.max(np.abs(kx[:, j, 0])))
        np.testing.assert_allclose((gp - gm) / (1200 * e[j]), cv[:, j, 0],
                                   atol=1e-5 * np.max(np.abs(cv[:, j, 0])) + 1e-12)
    first = system.first_order_dofs
    inertial = np.setdiff1d(np.arange(n), first)
    np.testing.assert_array_equal(cv[first][:, first, 0],
                                  np.diag(system.first_order_rate_coefficients))
    assert not np.any(cv[inertial][:, first, 0])
