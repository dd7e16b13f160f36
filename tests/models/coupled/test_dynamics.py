"""Linear analyses and the reduced nonlinear coupled system (issue 10, items 3, 4 and 6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.coupled_rig import (
    RIG_COLLAR_FACE_RADII_M, rig_collar_laws, rig_collar_nodes, rig_coupled, rig_lateral_rotor,
)
from thrustdyn.models.coupled import (
    AxialProbe, CollarSpec, coupled_campbell, coupled_modes, coupled_rotor, excitation_vector,
    receptance,
)
from thrustdyn.solvers.linear import state_matrix as _state_matrix
from thrustdyn.models.coupled.reduced import nonlinear_response, reduce


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("coupled-dyn-cache")


@pytest.fixture(scope="module")
def clearance_case(cache_dir):
    """Bearing #2 alone at 600 µm on collar 2 (Table 4 clearance case), journals damped."""
    laws = rig_collar_laws(600.0, cache_dir=cache_dir, n_positions=21, bearings=("decamillo-2",))
    rotor = rig_lateral_rotor(journal_damping_Ns_m=2000.0)
    node = rig_collar_nodes(rotor)[1]
    law = laws["decamillo-2"][2]
    return rotor, node, law


def _system(clearance_case, thrust_N=0.0, law=None):
    rotor, node, base = clearance_case
    return coupled_rotor(rotor, {"b2": CollarSpec(node, RIG_COLLAR_FACE_RADII_M)},
                         {"b2": law or base}, speed_rpm=14000.0,
                         thrust_N={node: thrust_N} if thrust_N else None)


PROBE = AxialProbe(0, 0.12, 0.0)


def test_modes_classified_with_probe_participation(cache_dir):
    laws = rig_collar_laws(260.0, cache_dir=cache_dir, n_positions=21)
    system = rig_coupled(laws)
    m = coupled_modes(system, probe=AxialProbe(1, 0.12, 0.5), max_frequency_Hz=1500.0)
    kinds = m.kind
    assert all(k.split()[0] in ("axial", "bending", "mixed") for k in kinds)
    assert any(k.startswith("axial") for k in kinds)
    # the stiff films' overdamped axial roots are real: apart from the modes, with their kind
    assert "axial" in m.non_oscillating_kind
    assert np.all(m.non_oscillating_decay_rate_1_s > 0)
    assert np.all(m.damped_frequency_Hz > 0)
    assert m.natural_frequency_Hz == pytest.approx(np.abs(m.eigenvalues) / (2 * math.pi),
                                                   rel=1e-12)
    assert m.damped_frequency_Hz == pytest.approx(m.eigenvalues.imag / (2 * math.pi), rel=1e-12)
    for rec in m.as_records():
        assert 0.0 <= rec["axial_probe_participation"] <= 1.0
        if rec["kind"].startswith("bending"):
            # a bending mode tilting the collar shows on the axial probe without axial motion
            assert rec["axial_energy_fraction"] < 1e-12
    bending = [r for r in m.as_records() if r["kind"].startswith("bending")]
    assert max(r["axial_probe_participation"] for r in bending) > 0.05
    # participation by definition: the probe row on each shape over the largest quantity
    from thrustdyn.models.coupled.linear import _response_rows, probe_row

    P = probe_row(system, m.probe)
    R = _response_rows(system)
    i = 0
    p = abs(P @ m.shapes[:, i])
    assert m.axial_probe_participation[i] == pytest.approx(
        p / max(p, np.max(np.abs(R @ m.shapes[:, i]))))
    ds = m.to_dataset()
    assert ds["natural_frequency"].attrs["units"] == "Hz"
    assert ds["damped_frequency"].attrs["units"] == "Hz"
    assert ds["non_oscillating_decay_rate"].attrs["units"] == "1/s"


def test_overdamped_one_dof_roots_are_non_oscillating_and_exact(clearance_case):
    """The real roots λ = ω_n(−ζ ± √(ζ² − 1)) of a 1-DOF overdamped oscillator are not modes:
    they are the non-oscillating decay rates −λ, exactly, with their kind."""
    from thrustdyn.models.coupled.linear import modes_from_matrices

    system = _system(clearance_case)
    n = system.n_dof
    M = np.eye(n)
    K = np.diag(np.arange(1.0, n + 1) * 1e6)
    C = np.diag(np.full(n, 10.0))
    j = system.node_dof(rig_collar_nodes(clearance_case[0])[1], "w")
    K[j, j], C[j, j] = 4e6, 3.0 * 2 * math.sqrt(4e6)  # ζ = 3
    m = modes_from_matrices(system, M, K, C, 0.0)
    assert m.damping_ratio.max() < 1.0
    wn = math.sqrt(4e6)
    expected = sorted([wn * (3.0 - math.sqrt(8.0)), wn * (3.0 + math.sqrt(8.0))])
    assert m.non_oscillating_decay_rate_1_s == pytest.approx(expected, rel=1e-9)
    assert m.non_oscillating_kind == ("axial", "axial")


def test_coupled_selections_are_the_same_under_1e_12_perturbations(clearance_case):
    """The axial mode (largest axial energy share) and the least damped mode of the coupled
    rotor are the same roots whatever round-off the matrices carry."""
    from thrustdyn.models.coupled.linear import modes_from_matrices
    from thrustdyn.solvers.linear import select_mode

    system = _system(clearance_case)
    M, K, C = system.linear_matrices()
    rng = np.random.default_rng(20261223)

    def picks(m):
        j = select_mode(m.axial_energy_fraction, m.natural_frequency_Hz, largest=True)
        return m.eigenvalues[j], m.eigenvalues[m.least_damped]

    ref = picks(modes_from_matrices(system, M, K, C, 14000.0, max_frequency_Hz=1000.0))
    for _ in range(4):
        Mp, Kp, Cp = (a * (1 + 1e-12 * rng.standard_normal(a.shape)) for a in (M, K, C))
        got = picks(modes_from_matrices(system, Mp, Kp, Cp, 14000.0, max_frequency_Hz=1000.0))
        for a, b in zip(got, ref):
            assert a == pytest.approx(b, rel=1e-6)


def test_campbell_and_receptances(clearance_case):
    system = _system(clearance_case)
    c = coupled_campbell(system, n_speeds=7, probe=PROBE, max_frequency_Hz=400.0)
    ds = c.to_dataset()
    assert ds.sizes["speed"] == 7 and ds["speed"].attrs["units"] == "rpm"
    fast = coupled_campbell(system, n_speeds=7, probe=PROBE, max_frequency_Hz=400.0,
                            reduction_cutoff_Hz=2000.0)
    for a, b in zip(c.modes, fast.modes):
        assert a.kind == b.kind
        assert np.allclose(a.frequency_Hz, b.frequency_Hz, rtol=1e-4)
        assert np.allclose(a.axial_probe_participation, b.axial_probe_participation, atol=1e-3)
    # static limit of the axial receptance: the axial compliance of the linearised system
    node = system.collars[0].node
    r = receptance(system, [0.0, 100.0], "axial force", node, PROBE)
    M, K, C = system.linear_matrices()
    b = np.zeros(system.n_dof)
    b[system.node_dof(node, "w")] = 1.0
    static = np.linalg.solve(K, b)
    assert r.collar_axial[0, 0] == pytest.approx(static[system.node_dof(node, "w")], rel=1e-9)
    lat = receptance(system, [50.0, 110.0], "lateral force", 5, PROBE)
    assert np.all(np.abs(lat.probe) > 0)  # lateral force -> collar tilt -> probe
    assert np.all(np.abs(lat.collar_axial) < 1e-6 * np.abs(lat.probe))  # aligned: no axial w
    unb = receptance(system, [100.0, 200.0], "unbalance", 5, PROBE)
    assert np.all(np.isfinite(unb.probe))
    assert unb.to_dataset()["probe_magnitude"].attrs["units"] == "m/(kg m)"


def test_reduction_converges_as_modes_are_added(clearance_case):
    full = _system(clearance_case)
    lam_full = np.linalg.eigvals(_state_matrix(*full.linear_matrices()))
    band = lambda lam: np.sort(lam[(lam.imag > 0) & (lam.imag < 2 * math.pi * 400)])  # noqa
    ref = band(lam_full)
    errors = []
    for n in (2, 6, 12, 24):
        red = reduce(full, n_modes=n)
        lam = band(np.linalg.eigvals(_state_matrix(*red.linear_matrices())))
        if lam.size < ref.size:
            errors.append(np.inf)
            continue
        errors.append(max(np.min(np.abs(lam - r)) / abs(r) for r in ref))
    assert all(b < a for a, b in zip(errors, errors[1:]))
    assert errors[-1] < 1e-4


def test_hb_against_time_integration_on_the_coupled_system(clearance_case):
    """Reduced coupled system under the paper's axial force (700 N) and a lateral force at a
    5 kN thrust (loaded collar: the quadratic tilt term is active): HB (H = 5) vs DOP853 started
    on the HB orbit, after 12 periods, within 1 % on the probe and the collar."""
    from thrustdyn.solvers import integrate, solve_hb
    from thrustdyn.solvers.time_integration import SineExcitation

    full = _system(clearance_case, thrust_N=-5000.0)
    node = full.collars[0].node
    e = excitation_vector(full, "axial", node, 700.0) + excitation_vector(full, "lateral_x", 8,
                                                                         2000.0)
    red = reduce(full, cutoff_Hz=600.0, excitation_N=e)
    omega = 2 * math.pi * 95.0
    hb = solve_hb(red, omega, harmonics=5)
    Q = hb.coefficients_m
    H = hb.harmonics
    v0 = sum(k * omega * Q[2 * k] for k in range(1, H + 1))
    x0 = Q[0] + sum(Q[2 * k - 1] for k in range(1, H + 1))
    period = 2 * math.pi / omega
    n_per = 12
    t_eval = np.linspace((n_per - 1) * period, n_per * period, 400)
    tr = integrate(red, (0.0, n_per * period), excitation=SineExcitation(omega), x0=x0, v0=v0,
                   t_eval=t_eval, rtol=1e-9)
    P = red.probe_row(PROBE)
    p_ti = P @ tr.x_m
    tt = np.linspace(0, period, 400, endpoint=False)
    x_hb = hb.evaluate(tt)  # (n, len t)
    p_hb = P @ x_hb
    amp = lambda s: 0.5 * (s.max() - s.min())  # noqa: E731
    assert amp(p_ti) == pytest.approx(amp(p_hb), rel=0.01)
    w = red.dof(node, "w")
    assert amp(w @ tr.x_m) == pytest.approx(amp(w @ x_hb), rel=0.01)


def test_quadratic_tilt_term_puts_lateral_motion_into_the_probe_at_twice_its_frequency(
        clearance_case):
    """Loaded collar (5 kN thrust), lateral force only: the probe shows 2ω (and the collar
    axial motion too); with the cross terms off the collar axial motion has no 2ω."""
    full = _system(clearance_case, thrust_N=-5000.0)
    e = excitation_vector(full, "lateral_x", 8, 3000.0)
    red = reduce(full, cutoff_Hz=800.0, excitation_N=e)
    r = nonlinear_response(red, (100.0, 125.0), PROBE, harmonics=3, ds_max=0.2)
    assert r.response.success
    i = int(np.argmax(r.collar_tilt_harmonics_rad[:, 0, 1]))
    axial = r.collar_axial_harmonics_m[i, 0]
    assert axial[2] > 10 * axial[1]  # the axial response of a lateral force: 2ω dominates
    assert r.probe_harmonics_m[i, 2] > 0
    law = full.collars[0].law
    x_eq = full.collar_pose(0, full.equilibrium_state)[0]
    off = _system(clearance_case, thrust_N=-5000.0,
                  law=law.with_options(coupling=False, decoupled_position_m=float(x_eq)))
    red_off = reduce(off, cutoff_Hz=800.0, excitation_N=e)
    r_off = nonlinear_response(red_off, (100.0, 125.0), PROBE, harmonics=3, ds_max=0.2)
    assert np.max(r_off.collar_axial_harmonics_m[:, 0, 1:]) < 1e-3 * axial[2]
    ds = r.to_dataset()
    assert ds["probe_harmonic"].attrs["units"] == "m"


def test_receptance_read_back_from_netcdf(tmp_path):
    """Receptance.to_dataset stores magnitude and phase: read back to round-off."""
    from support.round_trip import assert_same_result, round_trip
    from thrustdyn.models.coupled.linear import Receptance

    rng = np.random.default_rng(5)

    def z(*shape):
        return (rng.normal(size=shape) + 1j * rng.normal(size=shape)) * 1e-8

    r = Receptance(frequency_Hz=np.array([0.0, 50.0, 120.0]), probe=z(3), collar_axial=z(3, 2),
                   collar_tilt_x=z(3, 2), collar_tilt_y=z(3, 2), input="unbalance", node=5)
    assert_same_result(r, round_trip(r, tmp_path), rtol=1e-14)
