"""Nonlinear coupled responses (issue 10, item 4): the unbalance as a cosine-plus-sine
excitation against the linear unbalance receptance, and the convergence of the reduced
nonlinear response as modes are added."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.coupled_rig import (
    RIG_COLLAR_FACE_RADII_M, rig_collar_laws, rig_collar_nodes, rig_lateral_rotor,
)
from thrustdyn.models.coupled import (
    AxialProbe, CollarSpec, coupled_rotor, excitation_vector, receptance, unbalance_vectors,
)
from thrustdyn.models.coupled.linear import probe_row
from thrustdyn.models.coupled.reduced import reduce
from thrustdyn.solvers import solve_hb

PROBE = AxialProbe(0, 0.12, 0.0)


@pytest.fixture(scope="module")
def system(tmp_path_factory):
    """Bearing #2 alone at 600 µm on collar 2, 5 kN thrust (loaded collar), journals damped."""
    laws = rig_collar_laws(600.0, cache_dir=tmp_path_factory.mktemp("nl"), n_positions=21,
                           bearings=("decamillo-2",))
    rotor = rig_lateral_rotor(journal_damping_Ns_m=2000.0)
    node = rig_collar_nodes(rotor)[1]
    return coupled_rotor(rotor, {"b2": CollarSpec(node, RIG_COLLAR_FACE_RADII_M)},
                         {"b2": laws["decamillo-2"][2]}, speed_rpm=14000.0,
                         thrust_N={node: -5000.0})


def test_unbalance_is_a_forward_rotating_force(system):
    """A small unbalance at ω = Ω: the probe's first harmonic by HB on the full coupled rotor
    (H = 1) equals U·|H_unbalance(Ω)| of the linear receptance (1e-8), on the reduced system
    with modes to 20 kHz (H = 3) within 1e-5; a circular forward whirl gives the probe no 2ω
    above 1e-6 of 1ω."""
    U = 1e-5  # kg·m
    f_sin, f_cos = unbalance_vectors(system, 8, U)
    assert np.count_nonzero(f_sin) == np.count_nonzero(f_cos) == 1
    omega = system.speed_rad_s
    assert f_cos[system.node_dof(8, "u")] == pytest.approx(U * omega**2)
    lin = receptance(system, [omega / (2 * math.pi)], "unbalance", 8, PROBE)
    full = system.with_changes(excitation_N=f_sin, excitation_cos_N=f_cos)
    p_full = solve_hb(full, omega, harmonics=1).coefficients_m @ probe_row(system, PROBE)
    assert math.hypot(p_full[1], p_full[2]) == pytest.approx(U * abs(lin.probe[0]), rel=1e-8)
    red = reduce(system, cutoff_Hz=20000.0, excitation_N=f_sin, excitation_cos_N=f_cos)
    hb = solve_hb(red, omega, harmonics=3)
    p = hb.coefficients_m @ red.probe_row(PROBE)  # (2H+1,)
    first = math.hypot(p[1], p[2])
    assert first == pytest.approx(U * abs(lin.probe[0]), rel=1e-5)
    assert math.hypot(p[3], p[4]) < 1e-6 * first
    with pytest.raises(Exception, match="unbalance_kg_m"):
        unbalance_vectors(system, 8, -1.0)


def test_reduced_nonlinear_response_converges_with_the_modes(system):
    """HB (H = 3) under the axial force and a lateral force at 95 Hz: the probe's 1ω and 2ω
    and the collar's axial 2ω converge as fixed-interface modes are added, towards the
    response with every mode below 8 kHz (cut-offs 300 Hz to 2.4 kHz)."""
    node = system.collars[0].node
    e = excitation_vector(system, "axial", node, 700.0) + excitation_vector(system, "lateral_x",
                                                                           8, 1000.0)
    omega = 2 * math.pi * 95.0

    def harmonics(red):
        hb = solve_hb(red, omega, harmonics=3)
        p = hb.coefficients_m @ red.probe_row(PROBE)
        w = hb.coefficients_m @ red.dof(node, "w")
        return np.array([math.hypot(p[1], p[2]), math.hypot(p[3], p[4]),
                         math.hypot(w[3], w[4])])

    ref = harmonics(reduce(system, cutoff_Hz=8000.0, excitation_N=e))
    errors = [np.max(np.abs(harmonics(reduce(system, cutoff_Hz=f, excitation_N=e)) - ref) / ref)
              for f in (300.0, 600.0, 1200.0, 2400.0)]
    # the error falls in steps (modes enter in groups: lateral pairs, axial bar modes)
    assert max(errors[2:]) < 1e-3 < 10 * 1e-3 < min(errors[:2]), errors


def test_probe_spectrum_read_back_from_netcdf(tmp_path):
    from support.round_trip import assert_same_result, round_trip
    from thrustdyn.models.coupled.reduced import ProbeSpectrum

    for f_exc in (None, 95.0):
        s = ProbeSpectrum(frequency_Hz=np.linspace(0.0, 500.0, 6),
                          amplitude_m=np.array([0.0, 1e-6, 3e-6, 2e-7, 0.0, 1e-8]),
                          excitation_frequency_Hz=f_exc)
        assert_same_result(s, round_trip(s, tmp_path, f"{f_exc}.nc"))


def test_probe_spectrum_floor_is_its_1x_line_times_the_relative_floor(tmp_path):
    """The floor of the lines the HB orbit does not hold: relative × the 1x line, stored in
    the amplitude's attributes and read back."""
    from support.round_trip import round_trip
    from thrustdyn.models.coupled.reduced import ProbeSpectrum
    from thrustdyn.solvers.noise_floor import spectrum_floor

    s = ProbeSpectrum(frequency_Hz=np.linspace(0.0, 500.0, 6),
                      amplitude_m=np.array([0.0, 1e-6, 3e-6, 2e-7, 0.0, 1e-8]),
                      excitation_frequency_Hz=200.0).with_floor(spectrum_floor(1e-6, 2.5e-4))
    assert s.noise_floor_m == pytest.approx(2.5e-4 * 3e-6, rel=1e-14)
    ds = s.to_dataset()
    assert ds["amplitude"].attrs["noise_floor"] == s.noise_floor_m
    back = round_trip(s, tmp_path)
    assert back.noise_floor == s.noise_floor and back.noise_floor_m == s.noise_floor_m


def test_nonlinear_jacobians_are_the_block_of_the_dense_ones(system):
    """The reduced system's (c, c) Jacobian block, assembled without the dense (n, n, N)
    Jacobians, equals the block of internal_force's, and the rows and columns outside c of
    the dense ones are the constant K_r, C_r + ΩG_r (what declaring c states)."""
    from thrustdyn.solvers.system import nonlinear_dofs, nonlinear_jacobians

    red = reduce(system, n_modes=12)
    c = nonlinear_dofs(red)
    rng = np.random.default_rng(3)
    y0 = red.reference_position
    x = y0[:, None] + 1e-6 * rng.standard_normal((red.n_dof, 7))
    v = 1e-3 * rng.standard_normal((red.n_dof, 7))
    _, kx, cv = red.internal_force(x, v)
    kc, cc = nonlinear_jacobians(red, x, v)
    scale = np.abs(kx[np.ix_(c, c)]).max()
    assert np.abs(kc - kx[np.ix_(c, c)]).max() <= 1e-12 * scale
    assert np.abs(cc - cv[np.ix_(c, c)]).max() <= 1e-12 * np.abs(cv[np.ix_(c, c)]).max()
    rest = np.setdiff1d(np.arange(red.n_dof), c)
    _, K, C, G = red._matrices
    assert np.array_equal(kx[np.ix_(rest, rest)], np.repeat(K[np.ix_(rest, rest)][:, :, None], 7, 2))
    # a film's stiffness really is in the block (it is not the structure's alone)
    assert np.abs(kc - K[np.ix_(c, c)][:, :, None]).max() > 1e-3 * scale


def test_condensed_multipliers_unchanged_by_the_sparse_block(system):
    """The condensed monodromy's multipliers with the reduced system's own (c, c) block equal
    those with the block sliced from the dense Jacobians (the contract's default: the same
    system without the member), and Magnus's (a second method) to the stated accuracy."""
    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance
    from thrustdyn.solvers.stability import (
        STABILITY_ACCURACY, floquet_multipliers_condensed, floquet_multipliers_magnus,
        matched_distance)

    class WithoutBlock:
        def __init__(self, inner):
            self._inner = inner

        def __getattr__(self, name):
            if name == "nonlinear_jacobians":
                raise AttributeError(name)
            return getattr(self._inner, name)

    node = system.collars[0].node
    e = excitation_vector(system, "axial", node, 700.0)
    red = reduce(system, n_modes=4, excitation_N=e)
    w = 2 * math.pi * 95.0
    sol = solve_hb(red, w, harmonics=5)
    y = np.r_[sol.q, w][None]
    own = floquet_multipliers_condensed(HarmonicBalance(red, FourierBasis(5, sol.n_samples)),
                                        y, 88)[0]
    hb_dense = HarmonicBalance(WithoutBlock(red), FourierBasis(5, sol.n_samples))
    sliced = floquet_multipliers_condensed(hb_dense, y, 88)[0]
    assert matched_distance(own, sliced) <= 1e-12
    magnus = floquet_multipliers_magnus(hb_dense, y, 176)[0]
    assert matched_distance(own, magnus) <= STABILITY_ACCURACY


def test_internal_force_values_are_internal_forces_first_output(system):
    """The forces alone (what a time integration's right-hand side reads) equal, bit for bit,
    the first output of internal_force, on the reduced and through the contract's accessor;
    a system without the member falls back to internal_force."""
    from thrustdyn.solvers.system import internal_force_values

    red = reduce(system, n_modes=12)
    rng = np.random.default_rng(5)
    x = red.reference_position[:, None] + 1e-6 * rng.standard_normal((red.n_dof, 9))
    v = 1e-3 * rng.standard_normal((red.n_dof, 9))
    f, _, _ = red.internal_force(x, v)
    assert np.array_equal(red.internal_force_values(x, v), f)
    assert np.array_equal(internal_force_values(red, x, v), f)
    assert np.array_equal(red.internal_force_values(x[:, 0], v[:, 0]),
                          red.internal_force(x[:, 0], v[:, 0])[0])

    class Plain:  # the contract's required members only
        def __init__(self, inner):
            self.internal_force = inner.internal_force

    assert np.array_equal(internal_force_values(Plain(red), x, v), f)
