"""The condensed monodromy (solvers/stability.py, method "condensed"): for a system that
declares its nonlinear DOFs, the Floquet multipliers against the Magnus monodromy on a fine grid
and Hill's method, on a linear chain with one cubic spring and on the reduced coupled rotor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, solve_hb
from thrustdyn.solvers.stability import (
    STABILITY_ACCURACY, CondensedMonodromy, floquet_multipliers_batch, floquet_multipliers_condensed,
    floquet_multipliers_magnus, stability_method_for,
)


class CubicEndChain:
    """n unit masses in a line, springs k between neighbours and to ground at mass 0, dampers c;
    a cubic spring γ·x³ from the last mass to ground, the force on mass 0. Only the last DOF is
    nonlinear (declared)."""

    def __init__(self, n, k=1.0, c=0.02, gamma=0.5, force=0.05):
        self.n_dof = n
        self.mass_matrix = np.eye(n)
        self.static_force = np.zeros(n)
        self.excitation = np.zeros(n)
        self.excitation[0] = force
        K = np.zeros((n, n))
        K[0, 0] += k
        for i in range(n - 1):
            K[np.ix_([i, i + 1], [i, i + 1])] += k * np.array([[1, -1], [-1, 1]])
        K[n - 1, n - 1] += k
        self.K, self.C, self.gamma = K, c * K, gamma
        self.nonlinear_dofs = np.array([n - 1])

    def internal_force(self, x, v):
        f = self.K @ x + self.C @ v
        f[-1] += self.gamma * x[-1] ** 3
        S = x.shape[1]
        kx = np.repeat(self.K[:, :, None], S, axis=2)
        kx[-1, -1] += 3 * self.gamma * x[-1] ** 2
        return f, kx, np.repeat(self.C[:, :, None], S, axis=2)

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


def _match(a, b):
    b = list(b)
    worst = 0.0
    for x in a:
        j = int(np.argmin([abs(x - y) for y in b]))
        worst = max(worst, abs(x - b.pop(j)))
    return worst


@pytest.mark.parametrize("n", [2, 6])
def test_chain_against_magnus_and_hill(n):
    sys_ = CubicEndChain(n)
    w = 0.5
    sol = solve_hb(sys_, w, harmonics=9)  # H = 9: Hill's truncated spectrum converged to 1e-8
    hb = HarmonicBalance(sys_, FourierBasis(9, sol.n_samples))
    y = np.r_[sol.q, w][None]
    ref = floquet_multipliers_magnus(hb, y, n_steps=600)[0]
    rho = floquet_multipliers_condensed(hb, y)[0]
    assert _match(rho, ref) < 1e-8
    hill = floquet_multipliers_batch(hb, y, "hill")[0]
    assert _match(rho, hill) < 1e-8
    # the automatic choice (the cheaper monodromy by the cost model) meets its stated accuracy
    assert stability_method_for(hb, "auto", y) in ("condensed", "magnus")
    assert _match(floquet_multipliers_batch(hb, y, "auto")[0], hill) <= STABILITY_ACCURACY


def test_automatic_choice_follows_the_measured_cost_on_the_public_chain():
    """The cost model (fitted to measured CPU) takes the Magnus monodromy on a 2-DOF public
    AxialChain (about 4x cheaper there) and the condensed one at 40 DOF (about 3x cheaper),
    both within the stated accuracy of Hill's method."""
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.models.axial.chain import AxialChain
    from thrustdyn.models.axial.chain_elements import GROUND, FilmLink, Mass, SpringLink

    cl = 260e-6
    law = InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, 6e4)
    for n, expected in ((2, "magnus"), (40, "condensed")):
        masses = [Mass(f"s{i}", 213.0 / (n - 1)) for i in range(n - 1)] + [Mass("housing", 50.0)]
        links = [SpringLink(f"k{i}", f"s{i}", f"s{i + 1}", 5e9, 1e3) for i in range(n - 2)]
        links += [SpringLink("support", "housing", GROUND, 1e9, 1e4),
                  FilmLink("film", "housing", "s0", law, cl / 2)]
        chain = AxialChain(masses, links, thrust_N={"s0": 2e3}, excitation_N={"s0": 700.0})
        w = 2 * math.pi * 120.0
        sol = solve_hb(chain, w, harmonics=5)
        hb = HarmonicBalance(chain, FourierBasis(5, sol.n_samples))
        y = np.r_[sol.q, w][None]
        assert stability_method_for(hb, "auto", y) == expected
        if n == 2:  # Hill's 44 x 44 problem: the reference (at 40 DOF a second per point)
            hill = floquet_multipliers_batch(hb, y, "hill")[0]
            assert _match(floquet_multipliers_batch(hb, y, "auto")[0], hill) <= STABILITY_ACCURACY


def test_linear_system_is_exact():
    """With the cubic spring off, Φ = exp(A₀T) exactly whatever the steps."""
    sys_ = CubicEndChain(4, gamma=0.0)
    w = 0.7
    sol = solve_hb(sys_, w, harmonics=3)
    hb = HarmonicBalance(sys_, FourierBasis(3, sol.n_samples))
    y = np.r_[sol.q, w][None]
    rho = floquet_multipliers_condensed(hb, y, n_steps=16)[0]
    A = np.zeros((8, 8))
    A[:4, 4:] = np.eye(4)
    A[4:, :4], A[4:, 4:] = -sys_.K, -sys_.C
    exact = np.exp(np.linalg.eigvals(A) * 2 * math.pi / w)
    assert _match(rho, exact) < 1e-12


def test_reduced_coupled_rotor_against_fine_magnus(tmp_path_factory):
    from support.coupled_rig import (
        RIG_COLLAR_FACE_RADII_M, rig_collar_laws, rig_collar_nodes, rig_lateral_rotor,
    )
    from thrustdyn.models.coupled import CollarSpec, coupled_rotor, excitation_vector
    from thrustdyn.models.coupled.reduced import reduce

    laws = rig_collar_laws(600.0, cache_dir=tmp_path_factory.mktemp("cs"), n_positions=21,
                           bearings=("decamillo-2",))
    rotor = rig_lateral_rotor(journal_damping_Ns_m=2000.0)
    node = rig_collar_nodes(rotor)[1]
    full = coupled_rotor(rotor, {"b2": CollarSpec(node, RIG_COLLAR_FACE_RADII_M)},
                         {"b2": laws["decamillo-2"][2]}, speed_rpm=14000.0,
                         thrust_N={node: -5000.0})
    e = (excitation_vector(full, "axial", node, 700.0)
         + excitation_vector(full, "lateral_x", 8, 2000.0))
    red = reduce(full, n_modes=8, excitation_N=e)
    assert red.nonlinear_dofs.tolist() == [0, 1, 2]  # the collar's w, θx, θy
    w = 2 * math.pi * 95.0
    sol = solve_hb(red, w, harmonics=5)
    hb = HarmonicBalance(red, FourierBasis(5, sol.n_samples))
    y = np.r_[sol.q, w][None]
    ref = floquet_multipliers_magnus(hb, y, n_steps=400)[0]
    cm = CondensedMonodromy(hb)
    assert _match(floquet_multipliers_condensed(hb, y, condensed=cm)[0], ref) < 1e-8


def test_axial_chain_declares_its_film_dofs_and_condensed_equals_hill():
    """The public AxialChain declares its nonlinear DOFs (the film's collar and pads, not a
    mass on a linear spring), so the condensed method runs on it (it raised InputError before
    the chain declared them): its multipliers equal Hill's (H = 9) to 1e-8."""
    from support.power_law_bearing import PowerLawBearing
    from thrustdyn.models.axial.chain import AxialChain, FilmLink, Mass, SpringLink
    from thrustdyn.solvers.system import declared_capabilities

    cl = 260e-6
    chain = AxialChain(
        masses=(Mass("shaft", 213.0), Mass("coupling", 50.0)),
        links=(FilmLink("bearing", pads="ground", collar="shaft", law=PowerLawBearing(cl),
                        x_ref_m=cl / 2),
               SpringLink("spline", "coupling", "shaft", 2e8, 4e3)),
        thrust_N={"shaft": 3e3}, excitation_N={"shaft": 1.5e4})  # ~25 µm: nonlinear film
    shaft = chain.dof_names.index("shaft")
    assert chain.nonlinear_dofs.tolist() == [shaft]
    assert "nonlinear_dofs" in declared_capabilities(chain)
    w = 2 * math.pi * 200.0
    q0 = np.concatenate([chain.equilibrium_state, np.zeros(2 * 9 * chain.n_dof)])
    sol = solve_hb(chain, w, harmonics=9, q0=q0)
    hb = HarmonicBalance(chain, FourierBasis(9, sol.n_samples))
    y = np.r_[sol.q, w][None]
    rho = floquet_multipliers_batch(hb, y, "condensed")[0]
    hill = floquet_multipliers_batch(hb, y, "hill")[0]
    assert _match(floquet_multipliers_batch(hb, y, "auto")[0], hill) <= STABILITY_ACCURACY
    assert np.max(np.abs(rho)) < 1.0  # a damped, stable orbit: not a trivially equal pair
    assert _match(rho, hill) < 1e-8


def test_a_longer_public_chain_condensed_and_magnus_equal_an_integrated_monodromy():
    """A 5-DOF public AxialChain (a shaft of 4 masses on 5e9 N/m springs, its first mass on an
    inverse-square film to a housing on a support): the condensed method and the Magnus
    monodromy (the automatic choice at this size) give the multipliers of the variational equation
    integrated by DOP853 (floquet_multipliers_monodromy, an independent method) to 1e-8."""
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.models.axial.chain import AxialChain
    from thrustdyn.models.axial.chain_elements import GROUND, FilmLink, Mass, SpringLink
    from thrustdyn.solvers.stability import floquet_multipliers_monodromy

    cl = 260e-6
    law = InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, 6e4)
    masses = [Mass(f"s{i}", 213.0 / 4) for i in range(4)] + [Mass("housing", 50.0)]
    links = [SpringLink(f"k{i}", f"s{i}", f"s{i + 1}", 5e9, 1e3) for i in range(3)]
    links += [SpringLink("support", "housing", GROUND, 1e9, 1e4),
              FilmLink("film", "housing", "s0", law, cl / 2)]
    chain = AxialChain(masses, links, thrust_N={"s0": 2e3}, excitation_N={"s0": 700.0})
    assert 0 < chain.nonlinear_dofs.size < chain.n_dof
    w = 2 * math.pi * 120.0
    sol = solve_hb(chain, w, harmonics=5)
    hb = HarmonicBalance(chain, FourierBasis(5, sol.n_samples))
    y = np.r_[sol.q, w][None]
    reference = floquet_multipliers_monodromy(hb, sol.q, w)
    assert 0.5 < np.max(np.abs(reference)) < 1.0  # stable, not trivially damped
    for method in ("condensed", "magnus"):
        assert _match(floquet_multipliers_batch(hb, y, method)[0], reference) < 1e-8


def test_step_product_equals_the_convolution():
    """CondensedMonodromy multiplies its step maps one by one where that is cheaper (small n)
    and by the discrete convolution otherwise: the same step maps, so the same Φ to round-off
    (here n = 40, c = 1, H = 1: the convolution; forced both ways on the same stage data)."""
    sys_ = CubicEndChain(40)
    w = 0.5
    sol = solve_hb(sys_, w, harmonics=1)
    hb = HarmonicBalance(sys_, FourierBasis(1, sol.n_samples))
    y = np.r_[sol.q, w][None]
    cm = CondensedMonodromy(hb)
    conv = cm.monodromy(y)[0]
    assert 2 * 2 * sys_.n_dof > 16 * 5  # 2N > m·r: _one takes the convolution
    original = CondensedMonodromy._one
    try:
        CondensedMonodromy._one = lambda self, D, h, m: original(self, D, h, m, by_steps=True)
        steps = cm.monodromy(y)[0]
    finally:
        CondensedMonodromy._one = original
    assert np.max(np.abs(steps - conv)) < 1e-12 * np.max(np.abs(conv))
    # and the real monodromy has the multipliers of the one in the eigenbasis
    assert _match(np.linalg.eigvals(cm.real_monodromy(y)[0]), np.linalg.eigvals(conv)) < 1e-10


def test_batched_pair_basis_product_has_the_multipliers_of_each_point():
    """The condensed multipliers of a batch of points at different ω (their steps of
    different lengths multiplied together, in the real pair basis, without the change of
    basis back) against each point's own V·Φ·V⁻¹ and against the variational equation
    integrated in time (floquet_multipliers_monodromy: a second method)."""
    from thrustdyn.solvers.stability import floquet_multipliers_monodromy, monodromy_eigenvalues

    sys_ = CubicEndChain(4)
    hb = None
    points = []
    for w in (0.45, 0.6, 0.8):
        sol = solve_hb(sys_, w, harmonics=3)
        hb = hb or HarmonicBalance(sys_, FourierBasis(3, sol.n_samples))
        points.append(np.r_[sol.q, w])
    Y = np.array(points)
    cm = CondensedMonodromy(hb)
    m = 4 * 7  # 2·2n ≤ m·s·c: the steps multiplied one by one
    assert cm._pairs is not None and 2 * 2 * sys_.n_dof <= m * cm.nodes.size
    batched = floquet_multipliers_condensed(hb, Y, m, cm)
    for y, rho in zip(Y, batched):
        own = monodromy_eigenvalues(cm.real_monodromy(y[None], m))[0]
        assert _match(rho, own) < 1e-12
        assert _match(rho, floquet_multipliers_monodromy(hb, y[:-1], y[-1])) < 1e-7
