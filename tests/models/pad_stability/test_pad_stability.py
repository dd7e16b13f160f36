"""Linear stability of the pads and the collar (models/pad_stability): limits, closed forms,
energy balance, the nonlinear film check, bad input."""

import dataclasses
import math

import numpy as np
import pytest

from thrustdyn.bearing import free_tilt_limit, frozen_tilt_limit
from thrustdyn.bearing.pivot import LinearPivot
from thrustdyn.case import build_bearing
from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability import (
    KINDS, PadSet, assemble, fit_damped_oscillation, free_response, least_damped,
    mode_initial_state,
    modes, pad_mass_from_thickness, pad_stability, stability_map,
)
from thrustdyn.pad import PadSolverOptions
from thrustdyn.solvers.linear import select_mode

COARSE = PadSolverOptions(n_r=11, n_theta=15)


def make_bearing(name="decamillo-2", clearance_um=600.0, speed_rpm=14000.0, inlet_temperature_C=55.0,
                 options=COARSE, **kw):
    """The one place the tests build a DoubleSidedBearing from named parameter sets."""
    return build_bearing(name, clearance_um=clearance_um, speed_rpm=speed_rpm,
                         inlet_temperature_C=inlet_temperature_C, pad_options=options, **kw)


@pytest.fixture(scope="module")
def loaded():
    """Bearing #2 at 600 µm, 2 kN: the sides differ (the reverse side lightly loaded)."""
    bearing = make_bearing()
    return bearing, pad_stability(bearing, rotor_mass_kg=213.0, load_N=2000.0)


def _collar_mode(result):
    return max(result.modes, key=lambda m: m.energy_fractions["collar axial"])


def _one_dof_roots(m, c, k):
    """Roots of m λ² + c λ + k = 0 (closed form)."""
    disc = complex(c * c - 4 * m * k)
    return (-c + np.sqrt(disc)) / (2 * m), (-c - np.sqrt(disc)) / (2 * m)


def _sum_sides(result, fn):
    return sum(np.array(fn(s)) * s.n_pads for s in result.operating_point.sides)


def test_result_contract(loaded):
    bearing, r = loaded
    d = r.to_dict()
    assert set(d) >= {"modes", "least_damped", "stable"}
    assert {"natural_frequency_Hz", "damped_frequency_Hz", "damping_ratio", "kind"} <= set(
        d["modes"][0])
    for m in r.modes:  # the one convention: f_n = |λ|/2π, f_d = Im λ/2π, f_d = f_n·√(1 − ζ²)
        assert m.natural_frequency_Hz == pytest.approx(abs(m.eigenvalue) / (2 * math.pi),
                                                       rel=1e-12)
        assert m.damped_frequency_Hz == pytest.approx(m.eigenvalue.imag / (2 * math.pi),
                                                      rel=1e-12)
        assert m.damped_frequency_Hz == pytest.approx(
            m.natural_frequency_Hz * math.sqrt(1 - m.damping_ratio**2), rel=1e-9)
    assert d["non_oscillating"] == [x.to_dict() for x in r.non_oscillating]
    assert d["stable"] is True and r.stable
    assert r.least_damped.damping_ratio == min(m.damping_ratio for m in r.modes)
    # every DOF gives one oscillating mode here (no real root at this state)
    n_dof = 1 + 2 * (bearing.direct.n_pads + bearing.reverse_geometry.n_pads)
    assert len(r.modes) == n_dof and r.non_oscillating == ()
    ds = r.to_dataset()
    for name in ("natural_frequency", "damped_frequency", "damping_ratio", "growth_rate", "x",
                 "load", "direct_film", "non_oscillating_decay_rate"):
        assert "units" in ds[name].attrs
    # the static state carries the load
    op = r.operating_point
    net = op.direct.n_pads * op.direct.pad_load_N - op.reverse.n_pads * op.reverse.pad_load_N
    assert net == pytest.approx(2000.0, rel=1e-6)
    assert op.direct.film_m + op.reverse.film_m == pytest.approx(bearing.clearance_m, rel=1e-12)


def test_pad_patterns_with_waves_are_the_single_pad_modes(loaded):
    """Only the in-phase pattern moves the collar: every other pad mode is a mode of one pad
    with the collar held (its eigenvalue repeated N − 1 times per side)."""
    _, r = loaded
    for ps in r.system.pad_sets:
        single = modes(assemble([dataclasses.replace(ps, n_pads=1)], None))
        for m in single:
            matches = [x for x in r.modes if abs(x.eigenvalue - m.eigenvalue) < 1e-7 * abs(m.eigenvalue)]
            assert len(matches) == ps.n_pads - 1
            assert all(x.side == ps.side and x.pattern != "in phase" for x in matches)


def test_tiny_pad_inertia_recovers_free_tilt_coefficients(loaded):
    """J → 0 with a slow collar (ω·C_tt/K_tt ≪ 1): the collar mode is that of one mass on the
    free-tilt coefficients k0, c0 of bearing.condensation (today's free-tilt damping)."""
    _, r = loaded
    mass = 2.0e5  # kg: ω ≈ 30 rad/s, far below the pads' tilt relaxation K_tt/C_tt ≈ 3e3 rad/s
    j = 1e-9 * r.system.pad_sets[0].pitch_inertia_kg_m2
    sets = [dataclasses.replace(ps, pitch_inertia_kg_m2=j, roll_inertia_kg_m2=j)
            for ps in r.system.pad_sets]
    k0, c0 = _sum_sides(r, lambda s: free_tilt_limit(s.K, s.C))
    expected = _one_dof_roots(mass, c0, k0)[0]
    lam = _collar_mode_of(assemble(sets, mass), expected)
    assert lam.real == pytest.approx(expected.real, rel=2e-3)
    assert lam.imag == pytest.approx(expected.imag, rel=2e-3)
    # ... and it is not the frozen-tilt one (the test can tell them apart)
    kf, cf = _sum_sides(r, lambda s: (s.K[0, 0], s.C[0, 0]))
    frozen = _one_dof_roots(mass, cf, kf)[0]
    assert abs(lam - frozen) > 20 * abs(lam - expected)


def _collar_mode_of(system, expected=None):
    """The mode with the largest collar-axial energy share; shares tied at round-off (light
    pads make several modes all collar) go to the root nearest the expected one (or the
    smallest |λ|): thrustdyn.solvers.linear.select_mode."""
    ms = modes(system)
    near = [abs(m.eigenvalue - expected) if expected is not None else abs(m.eigenvalue)
            for m in ms]
    return ms[select_mode([m.energy_fractions["collar axial"] for m in ms], near,
                          largest=True)].eigenvalue


def _perturbed_system(system, rng, rel=1e-12):
    """The system with M, C, K times (1 + rel·N(0, 1)) entry by entry."""
    return dataclasses.replace(system, **{
        name: getattr(system, name) * (1.0 + rel * rng.standard_normal(system.mass.shape))
        for name in ("mass", "damping", "stiffness")})


def test_mode_selections_are_the_same_under_1e_12_perturbations(loaded):
    """The selections of this file and of the package (the collar mode by its energy share,
    the least damped mode) give the same root whatever round-off the matrices carry."""
    _, r = loaded
    mass = 2.0e5
    j = 1e-9 * r.system.pad_sets[0].pitch_inertia_kg_m2
    light = assemble([dataclasses.replace(ps, pitch_inertia_kg_m2=j, roll_inertia_kg_m2=j)
                      for ps in r.system.pad_sets], mass)
    k0, c0 = _sum_sides(r, lambda s: free_tilt_limit(s.K, s.C))
    expected = _one_dof_roots(mass, c0, k0)[0]
    collar = _collar_mode_of(light, expected)
    ld = least_damped(modes(r.system))
    rng = np.random.default_rng(20261223)
    for _ in range(6):
        assert _collar_mode_of(_perturbed_system(light, rng), expected) == pytest.approx(
            collar, rel=1e-6)
        other = least_damped(modes(_perturbed_system(r.system, rng)))
        assert (other.kind, other.side, other.wave_number) == (ld.kind, ld.side, ld.wave_number)
        assert other.natural_frequency_Hz == pytest.approx(ld.natural_frequency_Hz, rel=1e-8)
        assert other.damping_ratio == pytest.approx(ld.damping_ratio, rel=1e-8)


def test_huge_pad_inertia_recovers_frozen_tilt_coefficients(loaded):
    """J → ∞: the pads cannot follow, the collar sees K_hh, C_hh (bearing.frozen_tilt_limit)."""
    _, r = loaded
    j = 1e6 * r.system.pad_sets[0].pitch_inertia_kg_m2
    sets = [dataclasses.replace(ps, pitch_inertia_kg_m2=j, roll_inertia_kg_m2=j)
            for ps in r.system.pad_sets]
    lam = _collar_mode_of(assemble(sets, 213.0))
    k, c = _sum_sides(r, lambda s: frozen_tilt_limit(s.K, s.C, j))
    expected = _one_dof_roots(213.0, c, k)[0]
    assert lam.real == pytest.approx(expected.real, rel=1e-4)
    assert lam.imag == pytest.approx(expected.imag, rel=1e-4)


def _cardano_cubic(a, b, c, d):
    """The three real roots of a x³ + b x² + c x + d (trigonometric form, Δ > 0)."""
    p = (3 * a * c - b * b) / (3 * a * a)
    q = (2 * b**3 - 9 * a * b * c + 27 * a * a * d) / (27 * a**3)
    r = 2 * math.sqrt(-p / 3)
    phi = math.acos(3 * q / (p * r))
    return sorted(r * math.cos((phi - 2 * math.pi * k) / 3) - b / (3 * a) for k in range(3))


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_single_pad_on_a_linear_film_matches_the_closed_form_3dof(sign):
    """Collar + one pad (pitch, roll) on a symmetric linear film with Rayleigh damping
    C = a·M + b·K: ω² from the characteristic cubic det(K − ω²M) = 0 (Cardano), then
    λ = −ζω ± iω√(1 − ζ²) with ζ = a/(2ω) + bω/2 (exact for proportional damping)."""
    m, jp, jr = 50.0, 2e-3, 3e-3
    K = np.array([[2.0e8, 4.0e5, -1.0e5], [4.0e5, 5.0e3, 2.0e2], [-1.0e5, 2.0e2, 4.0e3]])
    a, b = 30.0, 2.0e-5
    M = np.diag([m, jp, jr])
    # sign = −1 (reverse side): the film opens with −ξ; the damping must follow the same T
    T = np.diag([sign, 1.0, 1.0])
    Kf, Cf = T @ K @ T, T @ (a * M + b * K) @ T
    pad = PadSet(side="direct", n_pads=1, sign=sign, K=Kf, C=Cf, pitch_inertia_kg_m2=jp,
                 roll_inertia_kg_m2=jr)
    lam = np.array(sorted((x.eigenvalue for x in modes(assemble([pad], m))), key=abs))
    # det(K − s M), s = ω²: coefficients of −m jp jr s³ + ... expanded by hand
    k11, k12, k13, k22, k23, k33 = K[0, 0], K[0, 1], K[0, 2], K[1, 1], K[1, 2], K[2, 2]
    c3 = -m * jp * jr
    c2 = m * jp * k33 + m * jr * k22 + jp * jr * k11
    c1 = -(m * (k22 * k33 - k23**2) + jp * (k11 * k33 - k13**2) + jr * (k11 * k22 - k12**2))
    c0 = np.linalg.det(K)
    omegas = np.sqrt(_cardano_cubic(c3, c2, c1, c0))
    zetas = a / (2 * omegas) + b * omegas / 2
    expected = -zetas * omegas + 1j * omegas * np.sqrt(1 - zetas**2)
    np.testing.assert_allclose(lam, sorted(expected, key=abs), rtol=1e-9)


def test_free_decay_dissipates_what_the_damping_matrix_predicts(loaded):
    """One reverse pad (collar held), nonlinear film: the loss of the pad's mechanical energy
    E = ½q̇ᵀMq̇ + ½qᵀK_s q over a free decay equals ∫(q̇ᵀC q̇ + q̇ᵀK_a q)dt of the linear
    C and the skew part K_a of K, evaluated along the simulated (Reynolds) trajectory."""
    bearing, r = loaded
    ps = next(p for p in r.system.pad_sets if p.side == "reverse")
    one = assemble([dataclasses.replace(ps, n_pads=1)], None)
    mode = least_damped(modes(one))
    tilt = 1e-3 * r.operating_point.reverse.film_m / bearing.reverse_geometry.outer_radius_m
    u0, v0 = mode_initial_state(mode, tilt)
    period = 2 * np.pi / abs(mode.eigenvalue.imag)
    resp = free_response(r.operating_point, one, u0, v0, 3 * period, bearing=bearing,
                         n_samples=3000)
    q = resp.u
    qd = np.gradient(q, resp.t_s, axis=1, edge_order=2)
    M, K, C = one.mass, one.stiffness, one.damping
    Ks, Ka = 0.5 * (K + K.T), 0.5 * (K - K.T)
    energy = 0.5 * np.einsum("it,ij,jt->t", qd, M, qd) + 0.5 * np.einsum("it,ij,jt->t", q, Ks, q)
    power = np.einsum("it,ij,jt->t", qd, C, qd) + np.einsum("it,ij,jt->t", qd, Ka, q)
    predicted = np.trapezoid(power, resp.t_s)
    lost = energy[0] - energy[-1]
    assert lost > 0.9 * energy[0]  # it does decay
    assert lost == pytest.approx(predicted, rel=1e-2)


def test_frozen_temperature_assumption_bounded_by_the_thermal_perturbation():
    """The quasi-static THD stiffness (temperature re-settled) in place of the frozen one moves
    the least damped mode by little at the Table 4 nominal point: the bound stated in the
    module (frequency within 5 %, damping ratio within 0.03)."""
    bearing = make_bearing()
    frozen = pad_stability(bearing, rotor_mass_kg=213.0, load_N=2000.0)
    thermal = pad_stability(bearing, rotor_mass_kg=213.0, load_N=2000.0, thermal_perturbation=True)
    a, b = frozen.least_damped, thermal.least_damped
    assert b.frequency_Hz == pytest.approx(a.frequency_Hz, rel=0.05)
    assert abs(b.damping_ratio - a.damping_ratio) < 0.03
    # the two stiffnesses differ (the option does something)
    assert not np.allclose(frozen.operating_point.direct.K, thermal.operating_point.direct.K,
                           rtol=1e-3)


def test_stiff_linear_pivot_recovers_the_rigid_pivot(loaded):
    bearing, rigid = loaded
    stiff = pad_stability(bearing, rotor_mass_kg=213.0, load_N=2000.0,
                          pivot=LinearPivot(pad_stiffness_N_m=1e12), pad_thickness_m=0.04)
    kept = sorted((m.eigenvalue for m in stiff.modes if m.kind != "pad axial"), key=abs)
    np.testing.assert_allclose(kept, sorted((m.eigenvalue for m in rigid.modes), key=abs),
                               rtol=1e-3)  # k_film/k_pivot ~ 1e-5; degenerate clusters ~1e-4
    soft = pad_stability(bearing, rotor_mass_kg=213.0, load_N=2000.0,
                         pivot=LinearPivot(pad_stiffness_N_m=2e8), pad_thickness_m=0.04)
    assert any(m.kind == "pad axial" for m in soft.modes)
    assert _collar_mode(soft).frequency_Hz < _collar_mode(rigid).frequency_Hz  # series spring


def test_pad_mass_from_thickness():
    g = make_bearing().direct
    assert pad_mass_from_thickness(g, 0.02) == pytest.approx(7850 * g.pad_area_m2 * 0.02)


def test_stability_map_matches_single_points():
    bearing = make_bearing()
    loads = [0.0, 3000.0]
    m = stability_map(bearing, ("clearance_m", [400e-6, 600e-6]), ("load_N", loads),
                      rotor_mass_kg=213.0, workers=1)
    one = pad_stability(bearing.with_changes(clearance_m=400e-6), rotor_mass_kg=213.0,
                        load_N=3000.0)
    assert m.damping_ratio[0, 1] == pytest.approx(one.least_damped.damping_ratio, rel=1e-6)
    assert m.frequency_Hz[0, 1] == pytest.approx(one.least_damped.frequency_Hz, rel=1e-6)
    ds = m.to_dataset()
    assert ds["clearance_m"].attrs["units"] == "m" and ds["frequency"].attrs["units"] == "Hz"
    assert m.solved.all() and m.stable.all()


@pytest.mark.parametrize("kwargs, field", [
    ({"pad_inertia_kg_m2": 0.0}, "pad_inertia_kg_m2"),
    ({"pad_inertia_kg_m2": -1e-3}, "pad_inertia_kg_m2"),
    ({"pad_mass_kg": 0.0}, "pad_mass_kg"),
    ({"pad_thickness_m": -0.01}, "pad_thickness_m"),
    ({"rotor_mass_kg": 0.0}, "rotor_mass_kg"),
    ({"pivot": LinearPivot(pad_stiffness_N_m=1e9)}, "pad_mass_kg"),
    ({"tilt_damping_N_m_s_rad": -1.0}, "tilt_damping_N_m_s_rad"),
])
def test_bad_input_names_the_field(kwargs, field):
    bearing = make_bearing()
    settings = {"rotor_mass_kg": 213.0, **kwargs}
    with pytest.raises(InputError) as info:
        pad_stability(bearing, **settings)
    assert info.value.field == field


def test_pivot_outside_the_pad_is_bad_input():
    bearing = make_bearing()
    outside = bearing.direct.model_copy(update={"pivot_offset": 1.2})
    with pytest.raises(InputError) as info:
        pad_stability(bearing.with_changes(direct=outside), rotor_mass_kg=213.0)
    assert "pivot_offset" in info.value.field


@pytest.mark.slow
def test_nonlinear_growth_rates_agree_with_the_linear_eigenvalues():
    """Film re-solved from Reynolds at every step (isothermal at the settled field), started
    along a linear mode at 0.1 % of the film: the fitted decay rate and frequency agree with
    the eigenvalue within 5 % — one pad with the collar held, and the collar with all pads."""
    bearing = make_bearing("decamillo-1", options=PadSolverOptions())
    r = pad_stability(bearing, rotor_mass_kg=213.0, load_N=2000.0)
    op = r.operating_point
    ps = next(p for p in r.system.pad_sets if p.side == "reverse")
    one = assemble([dataclasses.replace(ps, n_pads=1)], None)
    mode = least_damped(modes(one))
    u0, v0 = mode_initial_state(mode, 1e-3 * op.reverse.film_m / bearing.direct.outer_radius_m)
    resp = free_response(op, one, u0, v0, 4 * 2 * np.pi / abs(mode.eigenvalue), bearing=bearing)
    i = int(np.argmax(np.abs(u0)))
    sigma, omega = fit_damped_oscillation(resp.t_s, resp.u[i])
    assert sigma == pytest.approx(mode.eigenvalue.real, rel=0.05)
    assert omega == pytest.approx(mode.eigenvalue.imag, rel=0.05)
    collar = _collar_mode(r)
    u0, v0 = mode_initial_state(collar, 1e-3 * op.reverse.film_m, coordinate=0)
    resp = free_response(op, r.system, u0, v0, 4 * 2 * np.pi / abs(collar.eigenvalue),
                         bearing=bearing)
    sigma, omega = fit_damped_oscillation(resp.t_s, resp.u[0])
    assert sigma == pytest.approx(collar.eigenvalue.real, rel=0.05)
    assert omega == pytest.approx(collar.eigenvalue.imag, rel=0.05)


def test_stability_map_figure():
    from thrustdyn.models.pad_stability.maps import StabilityMap
    from thrustdyn.plots.pad_stability import plot_stability_map

    f = np.array([[100.0, 120.0, 150.0], [90.0, 110.0, 140.0]])
    z = np.array([[0.2, 0.05, -0.02], [0.3, 0.1, 0.01]])
    m = StabilityMap(first="clearance_m", first_values=np.array([4e-4, 6e-4]),
                     second="load_N", second_values=np.array([0.0, 5e3, 1e4]),
                     frequency_Hz=f, damping_ratio=z, growth_rate_1_s=-z * f,
                     kind=np.array([[0, 4, 4], [0, 0, 2]]), solved=np.ones((2, 3), bool), inputs={})
    fig = plot_stability_map(m, title="test")
    assert len(fig.axes) == 4  # two panels, two colour bars
    assert m.stable.tolist() == [[True, True, False], [True, True, True]]


def test_newton_started_from_the_bearing_curves_gives_the_same_modes():
    """initial=BearingCurves (equilibrium_position + the tables' THD slopes) is a warm start
    only: the modes agree with the cold Newton within 1e-6 relative, in fewer iterations."""
    from thrustdyn.bearing import compute_curves

    bearing = make_bearing()
    curves = compute_curves(bearing, n_positions=21, workers=1, use_cache=False)
    for load in (4000.0, -2500.0):
        cold = pad_stability(bearing, rotor_mass_kg=213.0, load_N=load)
        warm = pad_stability(bearing, rotor_mass_kg=213.0, load_N=load, initial=curves)
        assert warm.operating_point.newton_iterations < cold.operating_point.newton_iterations
        assert warm.operating_point.newton_iterations <= 2
        a = np.array(sorted((m.eigenvalue for m in cold.modes), key=lambda z: (abs(z), z.real)))
        b = np.array(sorted((m.eigenvalue for m in warm.modes), key=lambda z: (abs(z), z.real)))
        np.testing.assert_allclose(b, a, rtol=1e-6)
    with pytest.raises(InputError) as info:
        pad_stability(bearing.with_changes(clearance_m=500e-6), rotor_mass_kg=213.0,
                      load_N=1000.0, initial=curves)
    assert info.value.field == "initial"


def test_curves_with_a_neighbours_pads_give_the_same_modes_in_fewer_energy_sweeps(monkeypatch):
    """initial=(curves, neighbouring point): the films and slopes of the curves, the first pad
    solves warm-started from the neighbour's pads; a warm start only (the modes of the
    curves' start within 1e-6 relative, no more Newton iterations), with fewer THD sweeps."""
    import thrustdyn.pad.solver as solver
    from thrustdyn.bearing import compute_curves

    bearing = make_bearing()
    curves = compute_curves(bearing, n_positions=21, workers=1, use_cache=False)
    neighbour = pad_stability(bearing, rotor_mass_kg=213.0, load_N=3000.0, initial=curves)
    sweeps = []
    real = solver._energy
    monkeypatch.setattr(solver, "_energy", lambda *a, **k: sweeps.append(1) or real(*a, **k))
    runs = {}
    for start in ("curves", "pair"):
        sweeps.clear()
        initial = curves if start == "curves" else (curves, neighbour.operating_point)
        runs[start] = (pad_stability(bearing, rotor_mass_kg=213.0, load_N=4000.0,
                                     initial=initial), len(sweeps))
    (alone, alone_sweeps), (pair, pair_sweeps) = runs["curves"], runs["pair"]
    assert pair.operating_point.newton_iterations <= alone.operating_point.newton_iterations
    a = np.array(sorted((m.eigenvalue for m in alone.modes), key=lambda z: (abs(z), z.real)))
    b = np.array(sorted((m.eigenvalue for m in pair.modes), key=lambda z: (abs(z), z.real)))
    np.testing.assert_allclose(b, a, rtol=1e-6)
    assert pair_sweeps < alone_sweeps


def test_two_copies_of_a_bearing_on_twice_the_mass_have_its_collar_modes(loaded):
    """Only the in-phase pad patterns couple to the collar, through the condensed impedance
    Z(λ): 2m·λ² + 2Z(λ) = 0 has the roots of m·λ² + Z(λ) = 0. So two copies of a bearing under
    a rotor of mass 2m have the collar modes of one bearing under m; and each copy's pad
    patterns with waves are those of the single bearing (repeated twice as often)."""
    from thrustdyn.models.pad_stability import shaft_pad_stability

    bearing, one = loaded
    two = shaft_pad_stability({"a": bearing, "b": bearing}, rotor_mass_kg=2 * 213.0,
                              load_N=2000.0)
    assert len(two.modes) == 1 + 2 * (len(one.modes) - 1)
    lam = np.array([m.eigenvalue for m in two.modes])
    for m in one.modes:
        assert np.min(np.abs(lam - m.eigenvalue)) < 1e-7 * abs(m.eigenvalue)
    assert {d.side for d in two.system.dofs if d.body == "pad"} == {
        "a direct", "a reverse", "b direct", "b reverse"}
    assert two.stable == one.stable and set(two.to_dict()["operating_points"]) == {"a", "b"}
    # one bearing: exactly pad_stability
    single = shaft_pad_stability({"a": bearing}, rotor_mass_kg=213.0, load_N=2000.0)
    np.testing.assert_allclose([m.eigenvalue for m in single.modes],
                               [m.eigenvalue for m in one.modes], rtol=1e-12)
    assert [m.side for m in single.modes] == [m.side for m in one.modes]


def test_kind_is_coupled_when_no_group_holds_two_thirds_of_the_energy():
    """A collar on one pad whose pitch has the collar's natural frequency: the modes split
    the kinetic energy nearly in half (the 'coupled' rule); detuned, each mode is one body's."""
    m, j = 100.0, 1e-3
    k_h, k_a = 1e8, 1e8 * j / m  # equal uncoupled frequencies
    coupling = 0.05 * np.sqrt(k_h * k_a)
    K = np.array([[k_h, coupling, 0.0], [coupling, k_a, 0.0], [0.0, 0.0, 10 * k_a]])
    pad = PadSet(side="direct", n_pads=1, sign=1.0, K=K, C=1e-5 * K, pitch_inertia_kg_m2=j,
                 roll_inertia_kg_m2=j)
    tuned = [x for x in modes(assemble([pad], m)) if x.frequency_Hz > 0]
    pair = [x for x in tuned if x.energy_fractions["pad roll"] < 0.5]
    assert len(pair) == 2 and all(x.kind == "coupled" for x in pair)
    assert all(0.3 < x.energy_fractions["collar axial"] < 0.7 for x in pair)
    detuned = dataclasses.replace(pad, K=np.diag([k_h, 4 * k_a, 10 * k_a]) + np.array(
        [[0, coupling, 0], [coupling, 0, 0], [0, 0, 0]]))
    kinds = sorted(x.kind for x in modes(assemble([detuned], m)))
    assert kinds == ["collar axial", "pad pitch", "pad roll"]


def test_map_threshold_is_the_interpolated_zero_crossing_and_the_verdict_says_so():
    from thrustdyn.models.pad_stability.maps import StabilityMap

    z = np.array([[0.2, 0.1, -0.1], [0.3, 0.2, 0.1]])
    f = np.array([[100.0, 120.0, 160.0], [90.0, 110.0, 140.0]])
    common = dict(first="clearance_m", first_values=np.array([4e-4, 6e-4]), second="load_N",
                  second_values=np.array([0.0, 5e3, 1e4]), growth_rate_1_s=-z * 2 * np.pi * f,
                  kind=np.zeros((2, 3), int), solved=np.ones((2, 3), bool), inputs={})
    m = StabilityMap(frequency_Hz=f, damping_ratio=z, **common)
    crossings = m.thresholds()  # along the load at 400 µm, along the clearance at 10 kN
    assert len(crossings) == 2
    c, d = crossings
    assert c["parameter"] == "load_N" and c["value"] == pytest.approx(7500.0)
    assert c["fixed"] == "clearance_m" and c["at"] == pytest.approx(4e-4)
    assert c["frequency_Hz"] == pytest.approx(140.0)
    assert d["parameter"] == "clearance_m" and d["value"] == pytest.approx(5e-4)
    assert d["at"] == pytest.approx(1e4) and d["frequency_Hz"] == pytest.approx(150.0)
    text = m.verdict()
    assert text.startswith("unstable at 1 of 6 points") and "static load 7.5 kN" in text
    assert "clearance 400 µm" in text
    stable = StabilityMap(frequency_Hz=f, damping_ratio=np.abs(z),
                          **{**common, "growth_rate_1_s": -np.abs(z)})
    assert stable.thresholds() == []
    assert stable.verdict().startswith("stable over the whole map (6 points); least ζ = 0.1 ")


def test_a_growing_real_root_stands_in_for_the_least_damped_mode_of_a_map():
    """Real roots are not modes, but a growing one (a divergence) is what a map must show."""
    from types import SimpleNamespace

    from thrustdyn.models.pad_stability.linear import NonOscillatingRoot
    from thrustdyn.models.pad_stability.maps import least_damped_values

    mode = SimpleNamespace(frequency_Hz=120.0, damping_ratio=0.2, growth_rate_1_s=-150.0,
                           kind="collar axial")
    decaying = NonOscillatingRoot(decay_rate_1_s=30.0, kind="pad pitch", side="direct",
                                  energy_fractions={})
    growing = NonOscillatingRoot(decay_rate_1_s=-4.0, kind="collar axial", side="both",
                                 energy_fractions={})
    calm = SimpleNamespace(least_damped=mode, non_oscillating=(decaying,))
    assert least_damped_values(calm) == (120.0, 0.2, -150.0, KINDS.index("collar axial"))
    diverging = SimpleNamespace(least_damped=mode, non_oscillating=(decaying, growing))
    assert least_damped_values(diverging) == (0.0, -1.0, 4.0, KINDS.index("collar axial"))


@pytest.mark.parametrize("waves, in_phase, pattern", [
    (0, 0.9, "in phase"), (1, 0.1, "travelling, 1 wave"), (3, 0.0, "travelling, 3 waves"),
    (0, 0.2, "mixed (no single wave pattern)"),  # no dominant pattern: not "0 waves"
])
def test_mode_pattern_in_words(waves, in_phase, pattern):
    from thrustdyn.models.pad_stability.linear import Mode

    mode = Mode(complex(-60.0, 622.0), 100.0, 99.0, 0.1, -60.0, "pad pitch", "direct", waves,
                {"in-phase pads": in_phase}, np.zeros(2))
    assert mode.pattern == pattern


def test_operating_point_newton_budget_is_checked_and_enforced():
    """No iteration allowed is bad input; one Newton iteration from a cold start cannot meet
    the net-thrust tolerance at 2 kN, and says so with its residual."""
    from thrustdyn.errors import ConvergenceError
    from thrustdyn.models.pad_stability.operating_point import solve_operating_point
    bearing = make_bearing()
    with pytest.raises(InputError) as info:
        solve_operating_point(bearing, load_N=2000.0, max_iterations=0)
    assert info.value.field == "max_iterations"
    with pytest.raises(ConvergenceError) as failed:
        solve_operating_point(bearing, load_N=2000.0, max_iterations=1)
    assert failed.value.residual > 1e-7
