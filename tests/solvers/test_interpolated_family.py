"""A family of systems interpolated between nodes in p: exact at the nodes and for a family
linear in p (also extrapolated beyond the end nodes), continuous through a family that jumps, and the limit cycles continued on it
against the closed form of the blended system (van der Pol's rescaled amplitude)."""

import numpy as np
import pytest

from support.self_excited import Lienard
from thrustdyn.errors import InputError
from thrustdyn.solvers.hopf import hopf_points
from thrustdyn.solvers.interpolated_family import InterpolatedFamily, InterpolatedSystem
from thrustdyn.solvers.limit_cycle import limit_cycle_branch


def _jumping(p):
    """x'' − (μ(p) − x²)x' + x = 0 with μ jumping from p − 0.02 to p + 0.02 at p = 0.01."""
    return Lienard(p - 0.02 if p < 0.01 else p + 0.02, -1.0)


def test_blend_is_exact_at_the_nodes_and_for_a_family_linear_in_p():
    family = InterpolatedFamily(lambda p: Lienard(p, -1.0, 0.3), [-0.5, -0.1, 0.3, 0.5])
    x = np.linspace(-1.0, 1.0, 7)[None]
    v = np.linspace(0.5, -0.5, 7)[None]
    for p in (-0.5, -0.3, -0.1, 0.05, 0.3, 0.41, 0.5):
        exact = Lienard(p, -1.0, 0.3).internal_force(x, v)
        for got, want in zip(family(p).internal_force(x, v), exact):
            np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-14)
    assert family(-0.1) is family.node_system(1)
    assert family.built_nodes.tolist() == [-0.5, -0.1, 0.3, 0.5]
    assert family(0.55).internal_force(x, v)[0] == pytest.approx(
        Lienard(0.55, -1.0, 0.3).internal_force(x, v)[0], rel=1e-13)


def test_blend_of_two_systems_is_their_weighted_force_and_refuses_bad_weights():
    a, b = Lienard(0.1, -1.0), Lienard(0.1, -1.0, k=4.0)
    x, v = np.array([[0.3]]), np.array([[0.2]])
    f = InterpolatedSystem(a, b, 0.25).internal_force(x, v)[0]
    assert f[0, 0] == pytest.approx(0.75 * a.internal_force(x, v)[0][0, 0]
                                    + 0.25 * b.internal_force(x, v)[0][0, 0], rel=1e-14)
    assert InterpolatedSystem(a, b, 0.25).gaps(x).shape == (0, 1)
    with pytest.raises(InputError, match="finite"):
        InterpolatedSystem(a, b, float("nan"))
    with pytest.raises(InputError, match="increasing"):
        InterpolatedFamily(lambda p: a, [0.0, 0.0])


def test_cycles_continued_through_a_jump_on_the_interpolated_family():
    """The scan closes on the jump (a Hopf point to the growth tolerance given); on the family
    with a node there the cycles follow μ_b(p), the blend of the nodes' μ, and each has van
    der Pol's amplitude rescaled, A = √μ_b·(2 + μ_b²/96) (x = √μ·y: y'' − μ(1 − y²)y' + y = 0;
    the series' next term is below 3·10⁻³·μ⁴)."""
    (h,) = hopf_points(_jumping, (-0.5, 0.5), n_steps=5, growth_tol_1_s=0.05).points
    assert h.value == pytest.approx(0.01, abs=1e-6)
    nodes = np.unique(np.r_[-0.5, h.value + 0.05 * np.arange(0, 10), 0.5])
    family = InterpolatedFamily(_jumping, nodes)
    br = limit_cycle_branch(family, (-0.5, 0.5), h, harmonics=9, max_points=80)
    assert br.success and br.value[-1] == pytest.approx(0.5)
    mu_nodes = np.array([_jumping(p).p for p in nodes])
    mu = np.interp(br.value, nodes, mu_nodes)
    on = mu > 1e-3
    assert on.sum() >= 5
    np.testing.assert_allclose(br.amplitude_m[on, 0], np.sqrt(mu[on]) * (2 + mu[on]**2 / 96),
                               rtol=2e-3 * mu[on].max()**3 + 1e-7)
    assert np.all(br.stable[on])
