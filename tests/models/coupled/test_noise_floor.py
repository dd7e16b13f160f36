"""Noise floors of the coupled rotor's outputs: zero by symmetry is stored as 0 (phase NaN), a
real small coupling keeps its value (solvers/noise_floor.py)."""

from __future__ import annotations

import numpy as np
import pytest

from support.coupled_rig import (
    RIG_COLLAR_FACE_RADII_M, rig_collar_laws, rig_collar_nodes, rig_lateral_rotor,
)
from thrustdyn.models.coupled import AxialProbe, CollarSpec, coupled_modes, coupled_rotor, receptance
from thrustdyn.solvers.noise_floor import ENERGY_SHARE, LINEAR_RESPONSE

PROBE = AxialProbe(0, 0.12, 0.0)
FREQUENCIES_HZ = [50.0, 150.0]


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("coupled-floor-cache")


def _loaded(cache_dir, misalignment_rad):
    """Bearing #2 at 600 µm on collar 2 under 5 kN of thrust (the two sides' curvatures
    differ, so a misalignment couples axial motion and tilt)."""
    rotor = rig_lateral_rotor(journal_damping_Ns_m=2000.0)
    node = rig_collar_nodes(rotor)[1]
    laws = rig_collar_laws(600.0, cache_dir=cache_dir, n_positions=21, bearings=("decamillo-2",),
                           misalignment_rad=misalignment_rad)
    return coupled_rotor(rotor, {"b2": CollarSpec(node, RIG_COLLAR_FACE_RADII_M)},
                         {"b2": laws["decamillo-2"][2]}, speed_rpm=14000.0,
                         thrust_N={node: -5000.0}), node


def _direct(system, node, f_Hz):
    """Second method: the dynamic stiffness solved here, (tilt x, tilt y) of the collar per
    unit axial force, and the largest |w| of the rotor (the related scale's lower bound)."""
    M, K, C = system.linear_matrices()
    out = []
    for f in f_Hz:
        w = 2 * np.pi * f
        b = np.zeros(system.n_dof)
        b[system.node_dof(node, "w")] = 1.0
        z = np.linalg.solve(K - w**2 * M + 1j * w * C, b)
        out.append((z[system.node_dof(node, "theta_x")], z[system.node_dof(node, "theta_y")],
                    np.max(np.abs(z[[system.node_dof(i, "w")
                                     for i in range(system.rotor.n_nodes)]]))))
    return np.array(out)


def test_aligned_collar_tilt_under_axial_force_is_zero_with_nan_phase(cache_dir):
    system, node = _loaded(cache_dir, 0.0)
    raw = _direct(system, node, FREQUENCIES_HZ)
    r_o = RIG_COLLAR_FACE_RADII_M[1]
    # the solve itself leaves round-off there (zero in exact arithmetic, by the pads' symmetry)
    assert np.all(np.abs(raw[:, :2]) * r_o <= LINEAR_RESPONSE.relative * raw[:, 2:].real)
    r = receptance(system, FREQUENCIES_HZ, "axial force", node, PROBE)
    assert np.all(r.collar_tilt_x == 0) and np.all(r.collar_tilt_y == 0)
    assert np.all(np.abs(r.collar_axial) > 0)
    ds = r.to_dataset()
    assert np.all(np.isnan(ds["collar_tilt_x_phase"].values))
    assert np.all(ds["collar_tilt_y_magnitude"].values == 0.0)
    assert ds["collar_tilt_x_magnitude"].attrs["noise_floor_relative"] == LINEAR_RESPONSE.relative
    assert np.all(np.isfinite(ds["collar_axial_phase"].values))
    m = coupled_modes(system, probe=PROBE, max_frequency_Hz=400.0)
    bending = [j for j, k in enumerate(m.kind) if k.startswith("bending")]
    assert bending and np.all(m.axial_energy_fraction[bending] == 0.0)


def test_small_real_coupling_above_the_floor_keeps_its_value(cache_dir, tmp_path):
    """1 µrad of misalignment: the tilt under an axial force is small but physical, far above
    the floor: kept, equal to the direct solve, and read back with its phase."""
    from thrustdyn.models.coupled.linear import Receptance

    system, node = _loaded(cache_dir, 1e-6)
    raw = _direct(system, node, FREQUENCIES_HZ)
    r = receptance(system, FREQUENCIES_HZ, "axial force", node, PROBE)
    r_o = RIG_COLLAR_FACE_RADII_M[1]
    ratio = np.abs(r.collar_tilt_x[:, 0]) * r_o / raw[:, 2].real
    assert np.all(ratio > 1e3 * LINEAR_RESPONSE.relative) and np.all(ratio < 1e-2)
    assert r.collar_tilt_x[:, 0] == pytest.approx(raw[:, 0], rel=1e-9)
    ds = r.to_dataset()
    assert np.all(np.isfinite(ds["collar_tilt_x_phase"].values))
    back = Receptance.from_dataset(ds)
    assert back.collar_tilt_x == pytest.approx(r.collar_tilt_x, rel=1e-12)
    m = coupled_modes(system, probe=PROBE, max_frequency_Hz=400.0)
    bending = [j for j, k in enumerate(m.kind) if k.startswith("bending")]
    assert np.all(m.axial_energy_fraction[bending] > 10 * ENERGY_SHARE.relative)


def test_floored_receptance_reads_back_as_zero(tmp_path):
    from support.round_trip import round_trip
    from thrustdyn.models.coupled.linear import Receptance

    z = np.array([[1e-9 + 2e-9j, 0.0], [3e-9j, 0.0]])
    r = Receptance(frequency_Hz=np.array([10.0, 20.0]), probe=z[:, 0], collar_axial=z,
                   collar_tilt_x=z, collar_tilt_y=z, input="axial force", node=3)
    back = round_trip(r, tmp_path)
    assert np.all(back.collar_axial[:, 1] == 0) and back.probe == pytest.approx(z[:, 0])
