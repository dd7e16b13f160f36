"""Labels of the coupled rotor's degenerate modes (the x/y pairs of the isotropic rotor at zero
speed) do not depend on the basis the eigensolver picks inside a cluster; a purely axial mode
has no whirl ratio (NaN)."""

from __future__ import annotations

import numpy as np
import pytest

from support.eigen_groups import equal_eigenvalue_groups
from support.coupled_rig import (
    RIG_COLLAR_FACE_RADII_M, rig_collar_laws, rig_collar_nodes, rig_lateral_rotor,
)
from thrustdyn.models.coupled import AxialProbe, CollarSpec, coupled_rotor
from thrustdyn.models.coupled.linear import mode_labeller, modes_from_matrices
from thrustdyn.solvers.linear import modal_decomposition

PROBE = AxialProbe(0, 0.12, 0.3)


@pytest.fixture(scope="module")
def at_rest(tmp_path_factory):
    """Bearing #2 on collar 2 of the rig rotor at zero speed (no gyroscopic split)."""
    laws = rig_collar_laws(600.0, cache_dir=tmp_path_factory.mktemp("degenerate-cache"),
                           n_positions=21, bearings=("decamillo-2",))
    rotor = rig_lateral_rotor(journal_damping_Ns_m=2000.0)
    node = rig_collar_nodes(rotor)[1]
    system = coupled_rotor(rotor, {"b2": CollarSpec(node, RIG_COLLAR_FACE_RADII_M)},
                           {"b2": laws["decamillo-2"][2]}, speed_rpm=0.0)
    return system, system.linear_matrices()


def _pairs(lam, rtol=1e-8):
    """Groups of two or more equal eigenvalues."""
    return [g for g in equal_eigenvalue_groups(lam, rtol) if len(g) > 1]


def _assert_same(got, ref, tol=1e-9):
    assert got["kind"] == ref["kind"]
    for key in ("axial_energy_fraction", "whirl_ratio", "axial_probe_participation"):
        np.testing.assert_allclose(got[key], ref[key], rtol=0, atol=tol, equal_nan=True,
                                   err_msg=key)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_labels_do_not_depend_on_the_basis_inside_a_pair(at_rest, seed):
    system, (M, K, C) = at_rest
    dec = modal_decomposition(M, K, C)
    groups = _pairs(dec.eigenvalues)
    assert len(groups) >= 3  # the x/y bending pairs
    label = mode_labeller(system, M, PROBE)
    ref = label(dec.eigenvalues, dec.shapes)
    rng = np.random.default_rng(seed)
    lam, u = dec.eigenvalues.copy(), dec.shapes.copy()
    for g in groups:
        q, _ = np.linalg.qr(rng.standard_normal((len(g), len(g)))
                            + 1j * rng.standard_normal((len(g), len(g))))
        scale = rng.uniform(0.5, 2.0, len(g)) * np.exp(2j * np.pi * rng.uniform(size=len(g)))
        u[:, g] = u[:, g] @ q * scale
        lam[g] = lam[g[::-1]]
    _assert_same(label(lam, u), ref)
    for g in groups:  # a planar pair: no whirl sense at rest
        assert np.all(np.abs(ref["whirl_ratio"][g]) < 1e-9)


def test_axial_mode_has_no_whirl_ratio(at_rest):
    system, (M, K, C) = at_rest
    m = modes_from_matrices(system, M, K, C, 0.0, probe=PROBE)
    axial = [j for j, k in enumerate(m.kind) if k == "axial"]
    assert axial
    for j in axial:
        assert np.isnan(m.whirl_ratio[j])
        assert m.axial_energy_fraction[j] == pytest.approx(1.0, abs=1e-12)
    lateral = [j for j, k in enumerate(m.kind) if k.startswith("bending")]
    assert lateral and not np.any(np.isnan(m.whirl_ratio[lateral]))
    assert np.all(m.axial_energy_fraction[lateral] < 1e-12)  # round-off of 0
    assert "note" in m.to_dataset()["whirl_ratio"].attrs


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_labels_under_1e_12_perturbations(at_rest, seed):
    system, (M, K, C) = at_rest
    ref = modes_from_matrices(system, M, K, C, 0.0, probe=PROBE)
    rng = np.random.default_rng(seed)
    Mp, Kp, Cp = (a * (1 + 1e-12 * rng.standard_normal(a.shape)) for a in (M, K, C))
    got = modes_from_matrices(system, Mp, Kp, Cp, 0.0, probe=PROBE)
    _assert_same({k: getattr(got, k) for k in ("kind", "axial_energy_fraction", "whirl_ratio",
                                               "axial_probe_participation")},
                 {k: getattr(ref, k) for k in ("kind", "axial_energy_fraction", "whirl_ratio",
                                               "axial_probe_participation")})
    assert got.least_damped == ref.least_damped
