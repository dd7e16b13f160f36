"""The modal engine's standard-form path for a positive diagonal mass matrix
(``modal_decomposition(..., generalised="unless diagonal mass")``): the same roots and shapes as
the generalised pencil on a well-conditioned pair, the pencil itself otherwise, and on the
pad-stability model the roots of an exact block reduction (pads couple only through the collar)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability import PadSet, assemble
from thrustdyn.solvers.linear import (
    modal_decomposition, standard_form_applies, state_matrix)

AUTO = "unless diagonal mass"
SEED = 20261224


def _random_pair(rng, n=12):
    """A well-conditioned damped system: diagonal M in [1, 3] kg, K = SPD + a small skew part
    (distinct, separated roots), light proportional-plus-random damping."""
    m = np.diag(rng.uniform(1.0, 3.0, n))
    a = rng.standard_normal((n, n))
    k = 1e4 * (a @ a.T + n * np.eye(n)) + 1e3 * (a - a.T)
    b = rng.standard_normal((n, n))
    c = 1e-3 * k + 2.0 * (b @ b.T) / n
    return m, k, c


def _mac(a, b):
    return np.abs(np.sum(np.conj(a) * b, axis=0)) ** 2 / (
        np.sum(np.abs(a) ** 2, axis=0) * np.sum(np.abs(b) ** 2, axis=0))


def test_conditioning_test():
    k, c = np.diag([2.6e9, 4e4, 3e4]), np.diag([4e4, 9.0, 7.0])
    assert standard_form_applies(np.diag([213.0, 1.3e-3, 6.8e-4]), k, c)  # the rig's scales
    assert not standard_form_applies(np.array([[2.0, 0.1], [0.1, 1.0]]), np.eye(2), np.eye(2))
    assert not standard_form_applies(np.diag([1.0, 0.0, 1.0]), k, c)
    assert not standard_form_applies(np.diag([1.0, np.inf, 1.0]), k, c)
    assert not standard_form_applies(np.diag([1.0, 1.0, 1.0]), np.diag([1.0, 0.0, 1.0]),
                                     np.diag([1.0, 0.0, 1.0]))  # a DOF of no own scale
    # pads of vanishing inertia on a heavy collar: rate scales 1e2 vs 2e8
    assert not standard_form_applies(np.diag([2e5, 1.3e-12, 6.8e-13]), k, c)


def test_random_well_conditioned_pair_same_roots_and_shapes_as_the_pencil():
    rng = np.random.default_rng(SEED)
    for _ in range(5):
        m, k, c = _random_pair(rng)
        assert standard_form_applies(m, k, c)
        std = modal_decomposition(m, k, c, generalised=AUTO)
        gen = modal_decomposition(m, k, c, generalised=True)
        assert std.n_modes == gen.n_modes > 0
        np.testing.assert_allclose(std.eigenvalues, gen.eigenvalues, rtol=1e-10)
        np.testing.assert_allclose(std.decay_rate_1_s, gen.decay_rate_1_s, rtol=1e-10)
        assert np.all(_mac(std.shapes, gen.shapes) > 1 - 1e-10)
        # the standard form is the state matrix of the LU path, by one division per entry
        a = state_matrix(m, k, c)
        np.testing.assert_allclose(np.sort_complex(scipy.linalg.eigvals(a)),
                                   np.sort_complex(std.all_eigenvalues), rtol=1e-12)


@pytest.mark.parametrize("case", ["non-diagonal", "spread"])
def test_where_the_test_fails_the_pencil_bit_for_bit(case):
    rng = np.random.default_rng(SEED + 1)
    m, k, c = _random_pair(rng, 6)
    if case == "non-diagonal":
        m = m + 0.05 * np.ones_like(m)
    else:
        m[0, 0] *= 1e9  # rate scales 3e4 apart
    auto = modal_decomposition(m, k, c, generalised=AUTO)
    gen = modal_decomposition(m, k, c, generalised=True)
    assert np.array_equal(auto.all_eigenvalues, gen.all_eigenvalues)
    assert np.array_equal(auto.all_shapes, gen.all_shapes)


def test_unknown_choice_is_an_input_error():
    with pytest.raises(InputError):
        modal_decomposition(np.eye(1), np.eye(1), np.eye(1), generalised="sometimes")


def _pads():
    """Two sides of unlike pads (6 and 8) with cross-coupled film coefficients and inertias
    five decades below the collar's mass (the rig's scales)."""
    k1 = np.array([[2.0e8, 3.0e6, -1.0e6], [2.5e6, 4.0e4, 6.0e2], [-8.0e5, -5.0e2, 3.0e4]])
    c1 = np.array([[4.0e4, 5.0e2, -1.0e2], [4.0e2, 9.0, 0.5], [-1.0e2, 0.4, 7.0]])
    return [PadSet(side="direct", n_pads=6, sign=1.0, K=k1, C=c1, pitch_inertia_kg_m2=1.29e-3,
                   roll_inertia_kg_m2=6.8e-4),
            PadSet(side="reverse", n_pads=8, sign=-1.0, K=0.6 * k1, C=0.8 * c1,
                   pitch_inertia_kg_m2=1.1e-3, roll_inertia_kg_m2=7.5e-4)]


def _block_roots(system):
    """The roots of the exact block reduction: per pad set the pad alone with the collar held
    (the patterns n >= 1), and the collar with the in-phase pattern of every set (n = 0), on
    orthonormal pattern coordinates, each from its own small state matrix."""
    def roots(m, k, c):
        return scipy.linalg.eigvals(state_matrix(m, k, c))

    out = []
    n = system.mass.shape[0]
    columns = [np.eye(n)[:, 0]]
    for ps in system.pad_sets:
        mp = np.diag([ps.pitch_inertia_kg_m2, ps.roll_inertia_kg_m2])
        out.append(roots(mp, ps.K[1:, 1:], ps.C[1:, 1:]))
        for coordinate in ("pitch", "roll"):
            idx = [i for i, d in enumerate(system.dofs)
                   if d.side == ps.side and d.coordinate == coordinate]
            v = np.zeros(n)
            v[idx] = 1.0 / np.sqrt(len(idx))
            columns.append(v)
    v = np.array(columns).T
    out.append(roots(*(v.T @ x @ v for x in (system.mass, system.stiffness, system.damping))))
    return np.concatenate(out)


def test_pad_model_roots_match_the_block_reduction():
    system = assemble(_pads(), 213.0)
    assert standard_form_applies(system.mass, system.stiffness, system.damping)
    std = modal_decomposition(system.mass, system.stiffness, system.damping, generalised=AUTO)
    gen = modal_decomposition(system.mass, system.stiffness, system.damping, generalised=True)
    lam = std.all_eigenvalues
    for r in _block_roots(system):
        assert np.min(np.abs(lam - r)) <= 1e-11 * abs(r), r
        # the unbalanced pencil agrees to its own (poorer) accuracy
        assert np.min(np.abs(gen.all_eigenvalues - r)) <= 1e-6 * abs(r), r
    # every root of the full system is one of the blocks' roots
    ref = _block_roots(system)
    assert all(np.min(np.abs(ref - x)) <= 1e-11 * abs(x) for x in lam)
    # the shapes of the non-degenerate roots agree with the pencil's by MAC
    cl = np.array([np.sum(np.abs(std.eigenvalues - x) <= 1e-6 * abs(x)) for x in std.eigenvalues])
    single = cl == 1
    j = [int(np.argmin(np.abs(gen.eigenvalues - x))) for x in std.eigenvalues[single]]
    assert np.all(_mac(std.shapes[:, single], gen.shapes[:, j]) > 1 - 1e-10)
