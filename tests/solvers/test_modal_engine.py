"""The one modal engine (solvers/linear.py): its convention, its non-oscillating roots, and mode
selections that no round-off tie decides (issue 19, items 2 and 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.solvers.linear import (
    cluster_averaged, eigenvalue_clusters, least_damped_index, linear_modes,
    modal_decomposition, select_mode, state_matrix, state_pencil,
)

SEED = 20261223
N_PERTURBATIONS = 8


def _perturbed(matrices, rng, rel=1e-12):
    """Each matrix times (1 + rel·N(0, 1)) entry by entry (zeros stay zero)."""
    return [a * (1.0 + rel * rng.standard_normal(a.shape)) for a in matrices]


def _equal_zeta_two_dof():
    """Two DOFs with Rayleigh damping C = αM + βK, α = β·ω1·ω2: both modes have the same
    ζ = β(ω1 + ω2)/2 (a tie at round-off) at different frequencies."""
    m, k = 2.0, 8e5
    M = np.diag([m, m])
    K = np.array([[2 * k, -k], [-k, 2 * k]])
    w1, w2 = math.sqrt(k / m), math.sqrt(3 * k / m)
    beta = 2e-5
    C = beta * w1 * w2 * M + beta * K
    return M, K, C, (w1, w2), beta * (w1 + w2) / 2


def test_the_convention_natural_damped_and_zeta():
    M, K, C, (w1, w2), zeta = _equal_zeta_two_dof()
    dec = modal_decomposition(M, K, C)
    assert dec.n_modes == 2 and dec.decay_rate_1_s.size == 0
    np.testing.assert_allclose(dec.natural_frequency_Hz, np.array([w1, w2]) / (2 * np.pi),
                               rtol=1e-10)
    np.testing.assert_allclose(dec.damping_ratio, zeta, rtol=1e-9)
    np.testing.assert_allclose(dec.damped_frequency_Hz,
                               dec.natural_frequency_Hz * np.sqrt(1 - zeta**2), rtol=1e-12)
    # the pencil form gives the same modes
    gen = modal_decomposition(M, K, C, generalised=True)
    np.testing.assert_allclose(gen.eigenvalues, dec.eigenvalues, rtol=1e-10)
    a, b = state_pencil(M, K, C)
    np.testing.assert_allclose(np.linalg.solve(b, a), state_matrix(M, K, C), atol=1e-9)


def test_real_roots_are_non_oscillating_decay_rates_never_modes():
    """m x'' + c x' + k x = 0 with ζ = 3: λ = ω_n(−3 ± √8), two decay rates and no mode; the
    chain's LinearModes keeps its overdamped-pair convention on top of the same roots."""
    m, k = 213.0, 2.6e9
    wn = math.sqrt(k / m)
    c = 2 * 3.0 * math.sqrt(k * m)
    dec = modal_decomposition([[m]], [[k]], [[c]])
    assert dec.n_modes == 0
    np.testing.assert_allclose(dec.decay_rate_1_s, wn * np.array([3 - math.sqrt(8), 3 + math.sqrt(8)]),
                               rtol=1e-9)
    assert dec.stable
    chain = linear_modes([[m]], [[k]], [[c]])
    assert chain.overdamped.tolist() == [True]
    assert chain.damping_ratio[0] == pytest.approx(3.0, rel=1e-9)
    np.testing.assert_allclose(chain.non_oscillating_decay_rate_1_s, dec.decay_rate_1_s,
                               rtol=1e-12)
    # a divergence is a negative decay rate, and unstable
    assert not modal_decomposition([[m]], [[-k]], [[c]]).stable


def test_a_repeated_real_root_stays_real():
    """Two identical overdamped DOFs: the double roots are split by round-off up to
    √ε·|λ| off the real axis; they are still non-oscillating."""
    m, k = 1.0, 1e6
    c = 2 * 5.0 * math.sqrt(k * m)
    M, K, C = np.eye(2) * m, np.eye(2) * k, np.eye(2) * c
    rng = np.random.default_rng(SEED)
    for _ in range(N_PERTURBATIONS):
        dec = modal_decomposition(*_perturbed([M, K, C], rng, rel=1e-12))
        assert dec.n_modes == 0 and dec.decay_rate_1_s.size == 4


def test_labelling_callback_is_called_on_modes_and_roots():
    m, k = 1.0, 1e4
    M = np.diag([m, m])
    K = np.diag([k, k])
    C = np.diag([0.1, 2 * 3.0 * math.sqrt(k)])  # DOF 0 oscillates, DOF 1 is overdamped
    dec = modal_decomposition(M, K, C, label=lambda lam, u: {"dof": np.argmax(np.abs(u), axis=0)})
    assert dec.labels["dof"].tolist() == [0]
    assert dec.decay_labels["dof"].tolist() == [1, 1]


def test_select_mode_ties_go_to_the_tie_breaker():
    key = [0.2, 0.1 + 1e-15, 0.1, 0.3]
    assert select_mode(key, [4.0, 1.0, 2.0, 0.0]) == 1  # 0.1 and 0.1 + 1e-15 tie: smaller wins
    assert select_mode(key, [4.0, 3.0, 2.0, 0.0]) == 2
    assert select_mode([1.0, 1.0 - 1e-14, 0.5], [5.0, 1.0, 0.0], largest=True) == 1
    assert select_mode([1.0, 0.9, 0.5], [5.0, 1.0, 0.0], largest=True) == 0  # not a tie
    with pytest.raises(InputError):
        select_mode([], [])
    with pytest.raises(InputError):
        select_mode([1.0, 2.0], [1.0])


def test_least_damped_is_the_same_mode_under_1e_12_perturbations():
    """Equal ζ at round-off: the lower mode (it decays slowest), whatever the perturbation."""
    M, K, C, _, _ = _equal_zeta_two_dof()
    rng = np.random.default_rng(SEED)
    for _ in range(N_PERTURBATIONS):
        Mp, Kp, Cp = _perturbed([M, K, C], rng)
        dec = modal_decomposition(Mp, Kp, Cp)
        assert dec.least_damped == int(np.argmin(dec.natural_frequency_Hz))
        chain = linear_modes(Mp, Kp, Cp)
        assert chain.least_damped == int(np.argmin(chain.natural_frequency_Hz))
        assert least_damped_index(chain.damping_ratio, chain.natural_frequency_Hz) == \
            chain.least_damped


def test_the_shaft_mode_of_the_chain_study_is_the_same_under_1e_12_perturbations():
    from thrustdyn.studies.chain_stiffness import shaft_mode_index

    # two equal masses on equal springs: the shaft (DOF 0) shares are 1/2 in both modes
    M, K, C, _, _ = _equal_zeta_two_dof()
    rng = np.random.default_rng(SEED)
    picks = set()
    for _ in range(N_PERTURBATIONS):
        Mp, Kp, Cp = _perturbed([M, K, C], rng)
        modes = linear_modes(Mp, Kp, Cp)
        j = shaft_mode_index(modes, Mp)
        picks.add(round(float(modes.natural_frequency_Hz[j]), 6))
    assert len(picks) == 1 and picks.pop() == pytest.approx(
        math.sqrt(8e5 / 2.0) / (2 * np.pi), rel=1e-6)


def test_the_least_damped_point_of_a_map_is_the_same_under_1e_12_perturbations():
    from thrustdyn.models.pad_stability.maps import StabilityMap

    z = np.array([[0.2, 0.1], [0.1, 0.3]])
    f = np.array([[100.0, 150.0], [120.0, 90.0]])
    rng = np.random.default_rng(SEED)
    common = dict(first="load_N", first_values=np.array([0.0, 1.0]), second="clearance_m",
                  second_values=np.array([1.0, 2.0]), growth_rate_1_s=-z * f,
                  kind=np.zeros((2, 2), int), solved=np.ones((2, 2), bool), inputs={})
    for _ in range(N_PERTURBATIONS):
        zp = z * (1 + 1e-12 * rng.standard_normal(z.shape))
        m = StabilityMap(frequency_Hz=f, damping_ratio=zp, **common)
        assert m.least_damped_point() == (1, 0)  # ζ = 0.1 twice: the lower frequency


def test_overdamped_pairs_are_the_same_under_1e_12_perturbations():
    """Two identical overdamped DOFs (ζ = 5, repeated real roots): the chain's pairing of its
    real roots gives the two textbook overdamped modes whatever the round-off."""
    m, k, zeta = 1.0, 1e6, 5.0
    M, K, C = np.eye(2) * m, np.eye(2) * k, np.eye(2) * 2 * zeta * math.sqrt(k * m)
    rng = np.random.default_rng(SEED)
    for _ in range(N_PERTURBATIONS):
        modes = linear_modes(*_perturbed([M, K, C], rng))
        assert modes.overdamped.tolist() == [True, True]
        np.testing.assert_allclose(modes.natural_frequency_Hz,
                                   math.sqrt(k / m) / (2 * np.pi), rtol=1e-9)
        np.testing.assert_allclose(modes.damping_ratio, zeta, rtol=1e-9)


def test_eigenvalue_clusters_link_equal_roots_only():
    lam = np.array([1 + 10j, 1 + 10j + 1e-12, 2 + 20j, 1 + 10j + 2e-12, 2 + 20j * (1 + 1e-7)])
    assert eigenvalue_clusters(lam).tolist() == [0, 0, 1, 0, 2]


def _three_equal_oscillators():
    """Three identical masses on identical springs and dampers, coupled by nothing: one
    eigenvalue, three times repeated, with any basis of R³ for its shapes."""
    n = 3
    masses = np.array([2.0, 2.0, 2.0])
    return np.diag(masses), np.eye(n) * 8e5, np.eye(n) * 40.0, masses


def test_cluster_averages_do_not_depend_on_the_basis_and_are_the_projector_trace():
    """Each mode of a threefold root reports a third of the cluster's energy on each mass
    (tr(Π·A)/3), whatever basis the shapes come in."""
    M, K, C, masses = _three_equal_oscillators()
    dec = modal_decomposition(M, K, C)
    assert dec.n_modes == 3 and eigenvalue_clusters(dec.eigenvalues).tolist() == [0, 0, 0]
    energy = lambda q: {"e": masses[:, None] * np.abs(q) ** 2}  # noqa: E731
    rng = np.random.default_rng(SEED)
    for _ in range(3):
        mix = rng.standard_normal((3, 3)) + 1j * rng.standard_normal((3, 3))
        got = cluster_averaged(dec.eigenvalues, dec.shapes @ mix, energy, masses)["e"]
        np.testing.assert_allclose(got / got.sum(axis=0), np.full((3, 3), 1 / 3), atol=1e-12)
    # a mode alone keeps its own quadratic forms, on its shape as given
    single = cluster_averaged(dec.eigenvalues[:1], dec.shapes[:, :1], energy, masses)["e"]
    np.testing.assert_array_equal(single, masses[:, None] * np.abs(dec.shapes[:, :1]) ** 2)


def test_cluster_averages_keep_each_mode_in_its_place_among_interleaved_clusters():
    """Modes alone keep their own quadratic forms (exactly) at their own index, the members
    of a cluster that is not contiguous in the order given report its mean; with every mode
    alone the quadratic forms see the shapes in C order (as a concatenation of the columns
    gives them), whatever the layout they come in (a form's sums follow the layout)."""
    rng = np.random.default_rng(SEED)
    lam = np.array([-1 + 10j, -2 + 20j, -1 + 10j, -3 + 30j])  # clusters 0, 1, 0, 2
    assert eigenvalue_clusters(lam).tolist() == [0, 1, 0, 2]
    u = np.asfortranarray(rng.standard_normal((5, 4)) + 1j * rng.standard_normal((5, 4)))
    w = np.ones(5)
    seen = []

    def forms(q):
        seen.append(q.flags["C_CONTIGUOUS"])
        return {"e": np.abs(q) ** 2, "s": np.sum(np.abs(q) ** 2, axis=0)}

    got = cluster_averaged(lam, u, forms, w)
    for j in (1, 3):  # alone: its own values
        np.testing.assert_array_equal(got["e"][:, j], np.abs(u[:, j]) ** 2)
    np.testing.assert_array_equal(got["e"][:, 0], got["e"][:, 2])
    np.testing.assert_allclose(got["s"][[0, 2]], 1.0, rtol=1e-12)  # W-orthonormal basis
    # every mode alone (no cluster), in any order: values at their own modes, C order
    order = [3, 1, 0]
    seen.clear()
    alone = cluster_averaged(lam[order], u[:, order], forms, w)
    np.testing.assert_array_equal(alone["e"], np.abs(u[:, order]) ** 2)
    assert seen == [True]


def test_members_of_a_cluster_are_adjacent_and_the_first_is_selected():
    """A threefold root between two other modes: its members are adjacent in the engine's
    order and the least damped one is the first of them under any 1e-12 perturbation."""
    masses = np.array([2.0, 2.0, 2.0, 1.0, 4.0])
    M = np.diag(masses)
    K = np.diag([8e5, 8e5, 8e5, 2e5, 9e6])
    C = np.diag([1.0, 1.0, 1.0, 40.0, 400.0])  # the threefold root the least damped
    ref = modal_decomposition(M, K, C)
    groups = eigenvalue_clusters(ref.eigenvalues)
    assert groups.tolist() == sorted(groups.tolist())
    first = int(np.flatnonzero(groups == groups[ref.least_damped])[0])
    assert np.sum(groups == groups[first]) == 3
    rng = np.random.default_rng(SEED)
    for _ in range(N_PERTURBATIONS):
        got = modal_decomposition(*_perturbed([M, K, C], rng))
        assert got.least_damped == first
