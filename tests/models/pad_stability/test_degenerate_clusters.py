"""Labels of degenerate pad modes (identical pads, both sides alike as at zero load) do not
depend on the basis the eigensolver picks inside a cluster of equal eigenvalues."""

import dataclasses

import numpy as np
import pytest

from support.eigen_groups import equal_eigenvalue_groups
from thrustdyn.models.pad_stability import PadSet, assemble, least_damped, modes
from thrustdyn.models.pad_stability.linear import _classify
from thrustdyn.solvers.linear import modal_decomposition

N_PADS = 6


@pytest.fixture(scope="module")
def system():
    """Six identical pads per side, the two sides mirror images (a bearing at zero load): every
    pad pattern n ≥ 1 is a mode of one pad with the collar held, 2·(N − 1) times repeated."""
    K = np.array([[2.0e8, 3.0e6, -1.0e6], [2.5e6, 4.0e4, 6.0e2], [-8.0e5, -5.0e2, 3.0e4]])
    C = np.array([[4.0e4, 5.0e2, -1.0e2], [4.0e2, 9.0, 0.5], [-1.0e2, 0.4, 7.0]])
    pads = [PadSet(side=side, n_pads=N_PADS, sign=sign, K=K, C=C, pitch_inertia_kg_m2=1.2e-3,
                   roll_inertia_kg_m2=0.9e-3) for side, sign in (("direct", 1.0),
                                                                   ("reverse", -1.0))]
    return assemble(pads, 213.0)


def _decomposition(system):
    return modal_decomposition(system.mass, system.stiffness, system.damping, generalised=True)


def _rotated(lam, u, rng):
    """The same eigenpairs with each cluster's shapes mixed by a random unitary, rescaled by
    random complex factors and permuted."""
    lam, u = lam.copy(), u.copy()
    for g in equal_eigenvalue_groups(lam):
        if len(g) < 2:
            continue
        q, _ = np.linalg.qr(rng.standard_normal((len(g), len(g)))
                            + 1j * rng.standard_normal((len(g), len(g))))
        scale = rng.uniform(0.5, 2.0, len(g)) * np.exp(2j * np.pi * rng.uniform(size=len(g)))
        perm = rng.permutation(len(g))
        u[:, g] = (u[:, g] @ q * scale)[:, perm]
        lam[g] = lam[np.array(g)[perm]]
    return lam, u


def _labels(mode_list):
    return [(m.kind, m.side, m.wave_number, m.pattern, m.energy_fractions) for m in mode_list]


def _assert_same(got, ref, tol=1e-9):
    assert len(got) == len(ref)
    for a, b in zip(got, ref):
        assert a[:4] == b[:4]
        assert a[4].keys() == b[4].keys()
        for key in a[4]:
            assert a[4][key] == pytest.approx(b[4][key], abs=tol), key


def test_the_system_has_degenerate_clusters(system):
    lam = _decomposition(system).eigenvalues
    sizes = sorted(len(g) for g in equal_eigenvalue_groups(lam))
    assert sizes[-1] == 2 * N_PADS - 1


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_labels_do_not_depend_on_the_basis_inside_a_cluster(system, seed):
    dec = _decomposition(system)
    ref = _labels(_classify(system, dec.eigenvalues, dec.shapes))
    lam, u = _rotated(dec.eigenvalues, dec.shapes, np.random.default_rng(seed))
    _assert_same(_labels(_classify(system, lam, u)), ref)


def test_cluster_shares_are_the_averages_over_the_cluster(system):
    """Each member of the cluster reports the cluster's average: half its energy on each
    side, 1/(2N − 1) in phase (the one in-phase direction of the 2N − 1), the rest spread over
    the wave numbers 1..N/2 (4, 4 and 2 of 11 for N = 6): the dominant one is the lowest of
    the tied 1 and 2."""
    found = modes(system)
    lam = np.array([m.eigenvalue for m in found])
    big = max(equal_eigenvalue_groups(lam), key=len)
    for j in big:
        f = found[j].energy_fractions
        assert f["direct side"] == pytest.approx(0.5, abs=1e-9)
        assert f["reverse side"] == pytest.approx(0.5, abs=1e-9)
        assert f["in-phase pads"] == pytest.approx(1 / (2 * N_PADS - 1), abs=1e-9)
        assert found[j].side == "both" and found[j].wave_number == 1
    assert big == list(range(big[0], big[0] + len(big)))  # the members are adjacent


@pytest.mark.parametrize("seed", [11, 12, 13, 14])
def test_labels_and_least_damped_index_under_1e_12_perturbations(system, seed):
    rng = np.random.default_rng(seed)
    ref = modes(system)
    perturbed = dataclasses.replace(system, **{
        name: getattr(system, name) * (1.0 + 1e-12 * rng.standard_normal(system.mass.shape))
        for name in ("mass", "damping", "stiffness")})
    got = modes(perturbed)
    # the pencil's own accuracy (QZ does not balance it): a 1e-12 change moves the shares of
    # the modes next to the clusters by up to ~5e-6; inside a cluster the basis alone moves
    # nothing (test above); before the cluster averaging these shares moved by up to 1.
    _assert_same(_labels(got), _labels(ref), tol=1e-5)
    assert got.index(least_damped(got)) == ref.index(least_damped(ref))
