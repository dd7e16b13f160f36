"""The one assembly (models/assembly.py) against hand-computed matrices, textbook elements and
finite differences, and the models built on it against each other and closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.analytic_bearing import InverseSquareBearing
from thrustdyn.models.assembly import (
    GROUND, AssembledSystem, Assembly, AxialFilm, CollarFilm, CubicSpring, Loader, axial_bar,
    point_mass, spring,
)


def _fd_jacobians(system, x, v, h=1e-9):
    """Central differences of f in x and in v (columns), at one state."""
    n = x.size
    jx, jv = np.zeros((n, n)), np.zeros((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        f = system.internal_force
        jx[:, j] = (f(x + e, v)[0] - f(x - e, v)[0]) / (2 * h)
        jv[:, j] = (f(x, v + e)[0] - f(x, v - e)[0]) / (2 * h)
    return jx, jv


def test_two_mass_bar_chain_matches_the_hand_assembled_matrices():
    """ground —bar— a —bar— b: M = ρAL/6·[[4, 1], [1, 2]], K = EA/L·[[2, −1], [−1, 1]]
    (the ground rows dropped), plus a point mass on b and a spring-dashpot b–ground."""
    L, A, E, rho = 0.5, 2e-3, 200e9, 7800.0
    m, k = rho * A * L / 6.0, E * A / L
    asm = Assembly(["a", "b"], [axial_bar(GROUND, "a", L, A, A, E, rho),
                                axial_bar("a", "b", L, A, A, E, rho),
                                point_mass("b", 3.0), spring("b", GROUND, 1e6, 40.0)])
    M, K, C, G = asm.matrices
    np.testing.assert_allclose(M, [[4 * m, m], [m, 2 * m + 3.0]], rtol=1e-15)
    np.testing.assert_allclose(K, [[2 * k, -k], [-k, k + 1e6]], rtol=1e-15)
    np.testing.assert_allclose(C, [[0.0, 0.0], [0.0, 40.0]], atol=0.0)
    assert not G.any()
    # the bar's total mass is ρ·A·(2L), ground row included in the physical matrix
    assert asm.physical_matrices[0].sum() == pytest.approx(rho * A * 2 * L + 3.0, rel=1e-14)


def test_tied_coordinates_and_held_dofs():
    """A coordinate moving two DOFs adds their masses; a held DOF enters as a force K_p·h."""
    asm = Assembly(["a", "b", "c"], [point_mass("a", 2.0), point_mass("b", 5.0),
                                     point_mass("c", 7.0), spring("a", "c", 100.0)],
                   coordinates=[("a", "b")])
    assert asm.n_dof == 1 and asm.matrices[0][0, 0] == 7.0
    h = np.zeros(4)
    h[asm.index["c"]] = 0.01
    held = asm.held_state(h)
    f, dfdz, _ = asm.internal_force(np.array([[0.0, 0.02]]), np.zeros((1, 2)), held)
    np.testing.assert_allclose(f[0], [100.0 * (0.0 - 0.01), 100.0 * (0.02 - 0.01)], rtol=1e-14)
    assert dfdz[0, 0, 0] == 100.0


def test_timoshenko_cantilever_tip_deflection_is_the_textbook_one():
    """One Timoshenko element clamped at node 0, tip force P: δ = PL³/(3EI) + PL/(κGA)
    (exact for the interdependent-interpolation element), in both planes; the Euler–Bernoulli
    element gives PL³/(3EI)."""
    from thrustdyn.models.lateral import Rotor, ShaftElement
    from thrustdyn.models.lateral.beam import shear_coefficient

    L, d, P = 0.3, 0.08, 1e3
    e = ShaftElement.build(length_m=L, outer_diameter_m=d)
    for shear in (True, False):
        rotor = Rotor.build(elements=(e,), shear_deformation=shear)
        mat = rotor.material
        I, A = math.pi * d**4 / 64, math.pi * d**2 / 4
        kappa = shear_coefficient(mat.poisson_ratio)
        expected = P * L**3 / (3 * mat.young_Pa * I) + (P * L / (kappa * mat.shear_Pa * A)
                                                       if shear else 0.0)
        K = rotor.stiffness_matrix[4:, 4:]  # node 1: u, v, θx, θy
        for dof in (0, 1):
            f = np.zeros(4)
            f[dof] = P
            assert np.linalg.solve(K, f)[dof] == pytest.approx(expected, rel=1e-12)


def _one_mass_models():
    from thrustdyn.models.axial.one_mass import OneMassAxialModel

    cl = 260e-6
    laws = (InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, 6e4),
            InverseSquareBearing.from_centred_stiffness(cl, 1.4e9, 6e4))
    return [OneMassAxialModel(213.0, laws, static_load_N=load, load_mode=mode, excitation_N=700.0)
            for mode, load in (("loader", 2e3), ("loader", 2e4), ("shaft", 5e3), ("shaft", 0.0))]


@pytest.mark.parametrize("model", _one_mass_models(), ids=lambda m: f"{m.load_mode}")
def test_one_mass_preset_of_the_chain_has_the_one_mass_results(model):
    """OneMassAxialModel.as_chain(): the same equilibrium (the one-mass model finds it by
    Brent's method, the chain by solvers.static to its tolerance), linearisation, forces and
    gaps."""
    chain = model.as_chain()
    assert chain.n_dof == 1
    cl = 260e-6
    assert chain.equilibrium_state[0] == pytest.approx(model.equilibrium_position_m, abs=1e-10 * cl)
    if model.load_mode == "loader":
        housing = chain.equilibrium.displacement_m[1]
        assert housing == pytest.approx(model.housing_offsets_m[0], abs=1e-10 * cl)
    _, k_chain, c_chain = chain.linear_matrices()
    lin = model.linearised()
    assert k_chain[0, 0] == pytest.approx(lin.stiffness_N_m, rel=1e-9)
    assert c_chain[0, 0] == pytest.approx(lin.damping_N_s_m, rel=1e-9)
    rng = np.random.default_rng(3)
    x = model.reference_position[:, None] + 2e-6 * rng.normal(size=(1, 9))
    v = 1e-3 * rng.normal(size=(1, 9))
    f_model = model.internal_force(x, v)
    x_chain = x - model.reference_position[0] + chain.equilibrium_state[0]
    f_chain = chain.internal_force(x_chain, v)
    for a, b in zip(f_model, f_chain):
        scale = np.max(np.abs(a))
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(chain.gaps(x_chain), model.gaps(x), rtol=0, atol=1e-10 * cl)
    assert np.allclose(chain.static_force + 0 * chain.excitation, model.static_force)
    assert np.allclose(chain.excitation, model.excitation)


def test_film_and_cubic_spring_jacobians_are_exact():
    """1-DOF films (one on a moving housing, orientation −1) and a cubic spring: the assembly's
    Jacobians against central differences."""
    cl = 260e-6
    law = InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, 6e4)
    asm = Assembly(["shaft", "housing"], [
        point_mass("shaft", 200.0), point_mass("housing", 30.0),
        AxialFilm("housing", "shaft", law, 0.5 * cl, 1),
        AxialFilm(GROUND, "shaft", law, 0.4 * cl, -1),
        spring("housing", GROUND, 5e8, 1e3), CubicSpring("housing", GROUND, 1e18)])
    system = AssembledSystem(asm, np.zeros(2))
    x, v = np.array([3e-6, -2e-6]), np.array([1e-3, -4e-3])
    _, kx, kv = system.internal_force(x, v)
    jx, jv = _fd_jacobians(system, x, v, h=1e-10)
    np.testing.assert_allclose(kx, jx, rtol=1e-6, atol=1e-6 * np.max(np.abs(kx)))
    np.testing.assert_allclose(kv, jv, rtol=1e-6, atol=1e-6 * np.max(np.abs(kv)))
    # the gaps are the films' margins: x − lo, then hi − x (the chain's convention)
    g = system.gaps(x)
    xs = np.array([0.5 * cl + (x[0] - x[1]), 0.4 * cl - x[0]])
    assert g.shape == (4,) and g[0] == pytest.approx(xs[0] - 1e-6 * cl, rel=1e-12)


class _LinearCollarLaw:
    """A 3-DOF collar law Q = −K_q·(q − q0) − C_q·q' (N, N·m): what the assembly needs of a
    CollarFilmLaw, with a closed-form equilibrium."""

    def __init__(self, k_axial, k_tilt, c_axial, x0):
        self.K = np.diag([k_axial, k_tilt, k_tilt])
        self.C = np.diag([c_axial, 0.0, 0.0])
        self.x0 = x0

    def zero_force_position(self):
        return self.x0

    def generalised_forces(self, q, qd):
        d = q - np.array([self.x0, 0.0, 0.0])[:, None]
        S = q.shape[1]
        Q = -self.K @ d - self.C @ qd
        return (Q, np.repeat(-self.K[:, :, None], S, axis=2),
                np.repeat(-self.C[:, :, None], S, axis=2))

    def margins(self, q):
        return np.vstack([q[:1], 1e-3 - q[:1]])

    def films(self, q):
        return q[:1]


def test_collar_film_forces_act_through_B_transpose():
    """CollarFilm with orientation −1 on a housing: q = (x_ref − (w − w_h), −θx, −θy) and the
    DOFs get −Bᵀ·Q: hand-computed values and exact Jacobians."""
    law = _LinearCollarLaw(2e8, 3e5, 1e4, 1e-4)
    asm = Assembly(["w", "tx", "ty", "h"], [
        point_mass("w", 10.0), point_mass("tx", 1.0), point_mass("ty", 1.0), point_mass("h", 5.0),
        CollarFilm("w", "tx", "ty", "h", law, 1e-4, -1)])
    system = AssembledSystem(asm, np.zeros(4))
    x = np.array([2e-6, 1e-4, -3e-4, 5e-7])
    v = np.array([1e-3, 0.0, 0.0, -2e-3])
    f = system.internal_force(x, v)[0]
    q = np.array([1e-4 - (x[0] - x[3]), -x[1], -x[2]])
    Q = -law.K @ (q - [1e-4, 0, 0]) - law.C @ np.array([-(v[0] - v[3]), 0.0, 0.0])
    B = np.array([[-1.0, 0, 0, 1.0], [0, -1.0, 0, 0], [0, 0, -1.0, 0]])
    np.testing.assert_allclose(f, -B.T @ Q, rtol=1e-13)
    jx, jv = _fd_jacobians(system, x, v, h=1e-9)
    _, kx, kv = system.internal_force(x, v)
    np.testing.assert_allclose(kx, jx, rtol=1e-6, atol=1e-3)
    np.testing.assert_allclose(kv, jv, rtol=1e-6, atol=1e-6)


def _coupled(axial_shaft, **kw):
    from thrustdyn.models.coupled import CollarAttachment, CoupledRotor
    from thrustdyn.models.lateral import BearingSupport, Disk, Rotor, ShaftElement

    e = ShaftElement.build(length_m=0.1, outer_diameter_m=0.1)
    supports = tuple(BearingSupport.build(node=n, kxx_N_m=2e8, kyy_N_m=2e8, cxx_Ns_m=2e3,
                                          cyy_Ns_m=2e3) for n in (1, 7))
    rotor = Rotor.build(elements=(e,) * 8, bearings=supports,
                        disks=(Disk.build(node=4, mass_kg=30.0, polar_inertia_kg_m2=0.3,
                                          diametral_inertia_kg_m2=0.16),))
    collars = (CollarAttachment("b1", 0, _LinearCollarLaw(2e8, 3e5, 1e4, 1e-4), 1),
               CollarAttachment("b2", 8, _LinearCollarLaw(3e8, 4e5, 1e4, 1e-4), -1))
    return CoupledRotor(rotor=rotor, collars=collars, axial_shaft=axial_shaft,
                        speed_rpm=6000.0, **kw)


def test_coupled_rotor_without_axial_dofs_has_the_lateral_rotor_modes():
    """The coupled rotor's structure restricted to its lateral DOFs is the lateral rotor:
    the same eigenvalues of M z'' + (C + ΩG) z' + K z = 0."""
    from thrustdyn.units import rpm_to_rad_s

    system = _coupled("bar")
    lat = system.lateral_dofs
    rotor = system.rotor
    omega = rpm_to_rad_s(system.speed_rpm)

    def eig(M, K, C):
        n = M.shape[0]
        A = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
        lam = np.linalg.eigvals(A)
        return lam[np.lexsort((lam.imag, lam.real))]

    sub = np.ix_(lat, lat)
    lam_c = eig(system.mass_matrix[sub], system.stiffness_matrix[sub],
                system.damping_matrix[sub] + omega * system.gyroscopic_matrix[sub])
    lam_l = eig(rotor.mass_matrix, rotor.stiffness_matrix,
                rotor.damping_matrix + omega * rotor.gyroscopic_matrix)
    np.testing.assert_allclose(lam_c, lam_l, rtol=1e-9)
    # and the lateral and axial blocks do not couple in the structure
    ax = system.axial_dofs
    assert not system.stiffness_matrix[np.ix_(lat, ax)].any()


def test_coupled_static_equilibrium_is_the_closed_form_one():
    """Rigid axial shaft, thrust T on collar b1's node: the two linear collars in parallel
    carry it, w = s·T/(k1 + k2) (orientations +1 and −1, both x = x_ref + s·w); with a housing
    on a rigid loader, the housing is held where the loader puts it."""
    from thrustdyn.models.axial.chain import LoaderLink, Mass

    T = 4e3
    system = _coupled("rigid", thrust_N={0: T})
    z, frozen = system.equilibrium
    # f = T on w: film forces on w are −s_j·Q_j, Q_j = −k_j·s_j·w  ->  (k1 + k2)·w = T
    w = z[system.node_dof(0, "w")]
    assert w == pytest.approx(T / 5e8, rel=1e-10)
    assert frozen == {}
    f = system.internal_force(z, np.zeros_like(z))[0]
    np.testing.assert_allclose(f, system.static_force, atol=1e-8 * T)

    from dataclasses import replace

    loaded = _coupled("rigid", masses=(Mass("housing", 20.0),),
                      links=(LoaderLink("loader", "housing", T, math.inf),))
    loaded = replace(loaded, collars=(replace(loaded.collars[0], pads="housing"),
                                      loaded.collars[1]))
    z, frozen = loaded.equilibrium
    # linear collars are springs k_j on their relative axial motion: the housing h carries
    # k1·(h − w) = T, the shaft k1·(w − h) + k2·w = 0, so w = T/k2 and h = w + T/k1
    w = z[loaded.node_dof(0, "w")]
    assert w == pytest.approx(T / 3e8, rel=1e-9)
    assert frozen["housing"] == pytest.approx(w + T / 2e8, rel=1e-9)
    f = loaded.internal_force(z, np.zeros_like(z))[0]
    np.testing.assert_allclose(f, loaded.static_force, atol=1e-8 * T)


def test_loader_loads_and_springs():
    """A Loader's load is in load_vector (its reaction on a held DOF dropped); its finite
    stiffness is a spring."""
    asm = Assembly(["a", "b"], [point_mass("a", 1.0), point_mass("b", 1.0),
                                Loader("a", "b", 50.0, 1e4, "l1"), Loader("b", GROUND, -20.0)])
    np.testing.assert_allclose(asm.load_vector(), [50.0, -70.0])
    np.testing.assert_allclose(asm.matrices[1], [[1e4, -1e4], [-1e4, 1e4]])


def test_hertz_pivot_tangent_is_the_pad_stability_pivot_stiffness():
    """HertzPivot: W = (4/3)E*√R δ^(3/2); its exact tangent at the deflection carrying W is
    bearing/pivot.py's (6·W·R·E*²)^(1/3), and an open contact carries nothing."""
    from thrustdyn.bearing.pivot import HertzPivot as PivotSpec
    from thrustdyn.models.assembly import HertzPivot

    spec = PivotSpec(radius_mm=40.0)
    W = 3.5e3
    delta = float(spec.deflection_m(W))
    element = HertzPivot("pad", GROUND, 40e-3, spec.contact_modulus_Pa, preload_deflection_m=delta)
    asm = Assembly(["pad"], [point_mass("pad", 0.4), element])
    f, k, _ = asm.internal_force(np.array([[0.0, -2 * delta]]), np.zeros((1, 2)))
    assert f[0, 0] == pytest.approx(W, rel=1e-12)
    assert k[0, 0, 0] == pytest.approx(float(spec.stiffness_N_m(W)), rel=1e-12)
    assert f[0, 1] == 0.0 and k[0, 0, 1] == 0.0
    system = AssembledSystem(asm, np.zeros(1))
    jx, _ = _fd_jacobians(system, np.array([0.1 * delta]), np.zeros(1), h=1e-4 * delta)
    assert system.internal_force(np.array([0.1 * delta]), np.zeros(1))[1][0, 0] == pytest.approx(
        jx[0, 0], rel=1e-7)


def test_films_evaluate_a_law_by_its_fused_call_to_the_same_numbers():
    """A law with ``force_and_damping`` (the analytic one) gives the numbers of its separate
    ``force`` and ``damping`` calls, bit for bit; through its ``face_values`` (every face of
    the films summed at once) the assembly's films give the forces and Jacobians of the law
    seen through those two calls only, to round-off (a few ulps of the largest value)."""

    class TwoCalls:
        """The analytic law without its fused evaluation."""

        def __init__(self, law):
            self._law = law
            self.clearance_m = law.clearance_m

        def force(self, x):
            return self._law.force(x)

        def damping(self, x):
            return self._law.damping(x)

    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 3e3)
    rng = np.random.default_rng(5)
    x = law.clearance_m * rng.uniform(0.2, 0.8, size=(3, 7))
    fused = law.force_and_damping(x)
    (F, dF), (C, dC) = law.force(x), law.damping(x)
    for a, b in zip(fused, (F, dF, C, dC)):
        np.testing.assert_array_equal(a, b)

    def assembled(film_law):
        elements = [point_mass("shaft", 213.0),
                    AxialFilm("housing 0", "shaft", film_law, 0.4 * law.clearance_m, 1),
                    AxialFilm("housing 1", "shaft", film_law, 0.55 * law.clearance_m, -1)]
        return Assembly(["shaft", "housing 0", "housing 1"], elements,
                        coordinates=[("shaft",)])

    z = 20e-6 * rng.normal(size=(1, 11))
    zd = 1e-3 * rng.normal(size=(1, 11))
    faces, two_calls = assembled(law), assembled(TwoCalls(law))
    assert faces._faces_on_one is not None and two_calls._faces_on_one is None
    for a, b in zip(faces.internal_force(z, zd), two_calls.internal_force(z, zd)):
        assert a.shape == b.shape
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-14 * np.max(np.abs(b)))


@pytest.mark.parametrize("collar_on_coordinate", [True, False])
@pytest.mark.parametrize("n_films", [2, 3])
def test_one_coordinate_films_take_the_general_assembly_numbers(collar_on_coordinate, n_films):
    """A one-coordinate assembly of films alone (the one-mass model) takes a shorter path
    (``_one_coordinate_film_force``); it gives the general path's forces and Jacobians to
    round-off (its sums over the films are grouped otherwise: a few ulps of the largest
    value), with the housings held moving (film rates), with the coordinate on the pads'
    side (d = −1) and with two or three films, and its Jacobians are those of central
    differences."""
    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 3e3)
    cl = law.clearance_m
    a, b = ("housing 0", "shaft") if collar_on_coordinate else ("shaft", "housing 0")

    def assembled(general):
        elements = [point_mass("shaft", 213.0), AxialFilm(a, b, law, 0.4 * cl, 1),
                    AxialFilm("housing 1", "shaft", law, 0.55 * cl, -1)]
        if n_films == 3:
            elements.append(AxialFilm(GROUND, "shaft", law, 0.5 * cl, -1, "third"))
        asm = Assembly(["shaft", "housing 0", "housing 1"], elements, coordinates=[("shaft",)])
        if general:
            asm.__dict__["_films_on_one"] = None  # the general path of internal_force
        return asm

    fast, general = assembled(False), assembled(True)
    assert fast._films_on_one is not None
    rng = np.random.default_rng(7)
    z = 15e-6 * rng.normal(size=(1, 13))
    zd = 1e-3 * rng.normal(size=(1, 13))
    positions = np.zeros(4)
    positions[1:3] = [3e-6, -2e-6]
    held = fast.held_state(positions, np.array([0.0, 2e-4, -1e-4, 0.0]))
    held_at_rest = fast.held_state(positions)  # the faces' path (collar on the coordinate)
    assert (fast._faces_on_one is not None) == collar_on_coordinate
    e = 1e-10
    for h in (None, held_at_rest, held):
        for x, y in zip(fast.internal_force(z, zd, h), general.internal_force(z, zd, h)):
            assert x.shape == y.shape
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-14 * np.max(np.abs(y)))
        f, dfdz, dfdv = fast.internal_force(z, zd, h)
        np.testing.assert_allclose(dfdz[0, 0], (fast.internal_force(z + e, zd, h)[0][0]
                                                - fast.internal_force(z - e, zd, h)[0][0])
                                   / (2 * e), rtol=1e-6)
        np.testing.assert_allclose(dfdv[0, 0], (fast.internal_force(z, zd + e, h)[0][0]
                                                - fast.internal_force(z, zd - e, h)[0][0])
                                   / (2 * e), rtol=1e-6)
