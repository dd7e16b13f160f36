"""Timoshenko FE beam: element matrices, closed-form beams and their convergence, Friswell 5.9.1."""

import numpy as np
import pytest
import scipy.linalg

from thrustdyn.models.lateral import (
    BearingSupport, Disk, Material, Rotor, ShaftElement, modal_analysis, shear_coefficient,
    uniform_shaft_elements,
)
from thrustdyn.models.lateral.beam import (
    planar_rotary_mass, planar_stiffness, planar_translational_mass,
)

STEEL = Material(young_Pa=211e9, shear_Pa=81.2e9, density_kg_m3=7810.0)


# --- element matrices against their definition by the shape functions ----------------------
def _timoshenko_shapes(xi, L, phi):
    """Nelson's interdependent shape functions: displacement Nw and rotation Ns (rows: DOFs)."""
    d = 1 + phi
    Nw = np.array([
        1 - 3 * xi**2 + 2 * xi**3 + phi * (1 - xi),
        L * (xi - 2 * xi**2 + xi**3 + phi * (xi - xi**2) / 2),
        3 * xi**2 - 2 * xi**3 + phi * xi,
        L * (-xi**2 + xi**3 + phi * (-xi + xi**2) / 2),
    ]) / d
    Ns = np.array([
        6 * (-xi + xi**2) / L,
        1 - 4 * xi + 3 * xi**2 + phi * (1 - xi),
        6 * (xi - xi**2) / L,
        -2 * xi + 3 * xi**2 + phi * xi,
    ]) / d
    return Nw, Ns


@pytest.mark.parametrize("phi", [0.0, 0.3, 2.0])
def test_element_matrices_equal_shape_function_integrals(phi):
    """M_t = ∫ρA NwᵀNw, M_r = ∫ρI NsᵀNs, K = ∫EI Ns'ᵀNs' + κGA (Nw' − Ns)ᵀ(Nw' − Ns) (Gauss)."""
    L, rhoA, rhoI, EI = 0.37, 2.0, 0.01, 5.0e4
    kGA = 12 * EI / (phi * L**2) if phi > 0 else None
    x, w = np.polynomial.legendre.leggauss(8)
    xi, w = (x + 1) / 2, w / 2
    Nw, Ns = _timoshenko_shapes(xi, L, phi)
    h = 1e-6
    dNw = (_timoshenko_shapes(xi + h, L, phi)[0] - _timoshenko_shapes(xi - h, L, phi)[0]) / (2 * h * L)
    dNs = (_timoshenko_shapes(xi + h, L, phi)[1] - _timoshenko_shapes(xi - h, L, phi)[1]) / (2 * h * L)
    Mt = rhoA * L * (Nw * w) @ Nw.T
    Mr = rhoI * L * (Ns * w) @ Ns.T
    K = EI * L * (dNs * w) @ dNs.T
    if kGA is not None:
        gam = dNw - Ns
        K += kGA * L * (gam * w) @ gam.T
    np.testing.assert_allclose(planar_translational_mass(rhoA, L, phi), Mt, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(planar_rotary_mass(rhoI, L, phi), Mr, rtol=1e-6, atol=1e-10)
    np.testing.assert_allclose(planar_stiffness(EI, L, phi), K, rtol=1e-6, atol=1e-3)


def test_shear_coefficient_cowper():
    """Cowper: solid 6(1+ν)/(7+6ν); thin-walled tube (m → 1) → 2(1+ν)/(4+3ν)."""
    assert shear_coefficient(0.3) == pytest.approx(6 * 1.3 / 8.8, rel=1e-12)
    assert shear_coefficient(0.3, 0.999999) == pytest.approx(2 * 1.3 / 4.9, rel=1e-5)


def test_global_matrices_symmetry_and_mass():
    rotor = Rotor.build(elements=uniform_shaft_elements(1.0, 0.05, 5), material=STEEL)
    M, K, G = rotor.mass_matrix, rotor.stiffness_matrix, rotor.gyroscopic_matrix
    np.testing.assert_allclose(M, M.T, atol=1e-14)
    np.testing.assert_allclose(K, K.T, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(G, -G.T, atol=1e-14)
    # a rigid translation in x gets the whole mass: uᵀ M u = ρ A L
    u = np.zeros(rotor.n_dof)
    u[0::4] = 1.0
    assert u @ M @ u == pytest.approx(STEEL.density_kg_m3 * np.pi / 4 * 0.05**2, rel=1e-12)
    assert np.abs(K @ u).max() < 1e-6 * np.abs(K).max()  # rigid motion: no elastic force


# --- closed-form beams -------------------------------------------------------------------
def _plane_frequencies(rotor, keep):
    """Ω = 0 natural frequencies [rad/s] of the xz plane, DOFs `keep` (others constrained)."""
    idx = np.array([i for i in range(rotor.n_dof) if i % 4 in (0, 3) and i in keep])
    K = rotor.stiffness_matrix[np.ix_(idx, idx)]
    M = rotor.mass_matrix[np.ix_(idx, idx)]
    lam = scipy.linalg.eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(lam, 0, None))


def _beam(n, L, d, eb):
    return Rotor.build(elements=uniform_shaft_elements(L, d, n), material=STEEL,
                       shear_deformation=not eb, rotary_inertia=not eb)


def _pinned_pinned(n_el, L, d, eb):
    rotor = _beam(n_el, L, d, eb=eb)
    pinned_u = {0, 4 * n_el}
    return _plane_frequencies(rotor, [i for i in range(rotor.n_dof) if i not in pinned_u])


def test_pinned_pinned_euler_bernoulli_closed_form_and_rate():
    """Slender simply supported beam, EB limit: ω_n = (nπ/L)²√(EI/ρA); cubic Hermite elements
    with consistent mass: frequency error ∝ h⁴ (Rayleigh–Ritz, energy error ∝ h²)."""
    L, d = 2.0, 0.02
    E, rho = STEEL.young_Pa, STEEL.density_kg_m3
    A, I = np.pi * d**2 / 4, np.pi * d**4 / 64
    exact = (np.arange(1, 4) * np.pi / L) ** 2 * np.sqrt(E * I / (rho * A))
    errors = np.array([_pinned_pinned(n, L, d, eb=True)[:3] / exact - 1 for n in (4, 8, 16)])
    assert np.all(errors > 0)  # Rayleigh-Ritz: upper bounds
    assert errors[-1].max() < 1e-4
    for m in range(3):
        order = np.log2(errors[1, m] / errors[2, m])
        assert 3.5 < order < 4.5, (m, order)


def test_pinned_pinned_timoshenko_closed_form_and_rate():
    """Stocky (L/d = 10) simply supported Timoshenko beam, modes sin(nπz/L): ω² is the lower root
    of (ρ²I/κG)ω⁴ − (ρA + (ρI + EIρ/κG)k²)ω² + EIk⁴ = 0, k = nπ/L. The interdependent
    interpolation element has a constant shear strain per element, so its shear energy error is
    O(h²) and the frequency error ∝ h² once shear matters (the EB limit above gives h⁴)."""
    L, d = 1.0, 0.1
    E, G, rho, nu = STEEL.young_Pa, STEEL.shear_Pa, STEEL.density_kg_m3, STEEL.poisson_ratio
    A, I = np.pi * d**2 / 4, np.pi * d**4 / 64
    kG = shear_coefficient(nu) * G
    exact = []
    for n in (1, 2, 3):
        k = n * np.pi / L
        a, b, c = rho**2 * I / kG, -(rho * A + (rho * I + E * I * rho / kG) * k**2), E * I * k**4
        exact.append(np.sqrt((-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)))
    exact = np.array(exact)
    # shear + rotary inertia lower the first mode below Euler-Bernoulli by > 1 %: a real test
    assert exact[0] < 0.99 * (np.pi / L) ** 2 * np.sqrt(E * I / (rho * A))
    errors = np.array([_pinned_pinned(n, L, d, eb=False)[:3] / exact - 1 for n in (16, 32, 64)])
    assert np.all(errors > 0)
    assert errors[-1].max() < 2e-4
    for m in range(3):
        order = np.log2(errors[1, m] / errors[2, m])
        assert 1.8 < order < 2.2, (m, order)


def test_free_free_euler_bernoulli_closed_form_and_rate():
    """Free-free slender beam (EB limit: no shear, no rotary inertia): ω = (βL)²√(EI/ρAL⁴),
    βL = 4.73004, 7.85320, 10.99561; error ∝ h⁴ for cubic Hermite elements."""
    L, d = 2.0, 0.02
    E, rho = STEEL.young_Pa, STEEL.density_kg_m3
    A, I = np.pi * d**2 / 4, np.pi * d**4 / 64
    exact = np.array([4.730040745, 7.853204624, 10.99560784]) ** 2 * np.sqrt(E * I / (rho * A * L**4))
    errors = []
    for n_el in (4, 8, 16):
        rotor = _beam(n_el, L, d, eb=True)
        f = _plane_frequencies(rotor, range(rotor.n_dof))
        assert f[1] < 1e-5 * f[2]  # two rigid-body modes
        errors.append(np.abs(f[2:5] / exact - 1))
    errors = np.array(errors)
    assert errors[-1].max() < 3e-4
    for m in range(3):
        order = np.log2(errors[1, m] / errors[2, m])
        assert 3.5 < order < 4.5, (m, order)


# --- Friswell, Hagedorn, Lees & Penny (2010), Example 5.9.1 --------------------------------
def friswell_rotor():
    disks = (Disk.from_geometry(2, 0.28, 0.05, 0.07, 7810.0),
             Disk.from_geometry(4, 0.35, 0.05, 0.07, 7810.0))
    bearings = (BearingSupport.isotropic(0, 1e6), BearingSupport.isotropic(6, 1e6))
    return Rotor.build(elements=uniform_shaft_elements(1.5, 0.05, 6), material=STEEL,
                       disks=disks, bearings=bearings)


# The book lists 650.41 rad/s among the first six at both speeds: a speed-independent single
# root, the torsional mode of the two disks (checked below); the lateral ones are these.
FRISWELL_LATERAL = {
    0.0: [86.66, 86.66, 274.31, 274.31, 716.78, 716.78],
    4000.0: [85.39, 87.80, 251.78, 294.71, 600.18],
}


@pytest.mark.parametrize("speed_rpm", [0.0, 4000.0])
def test_friswell_example_5_9_1(speed_rpm):
    target = np.array(FRISWELL_LATERAL[speed_rpm])
    modes = modal_analysis(friswell_rotor(), speed_rpm, target.size)
    np.testing.assert_allclose(modes.frequency_Hz * 2 * np.pi, target, rtol=5e-3)
    if speed_rpm > 0:
        assert modes.whirl == ("backward", "forward", "backward", "forward", "backward")


def test_friswell_650_is_the_torsional_mode():
    """Torsional FE of the same shaft (GJ, ρJ, six elements) with the disk polar inertias."""
    n, L, d = 6, 1.5 / 6, 0.05
    J = np.pi * d**4 / 32
    K, M = np.zeros((n + 1, n + 1)), np.zeros((n + 1, n + 1))
    for i in range(n):
        s = slice(i, i + 2)
        K[s, s] += STEEL.shear_Pa * J / L * np.array([[1, -1], [-1, 1]])
        M[s, s] += STEEL.density_kg_m3 * J * L / 6 * np.array([[2, 1], [1, 2]])
    rotor = friswell_rotor()
    for disk in rotor.disks:
        M[disk.node, disk.node] += disk.polar_inertia_kg_m2
    w = np.sqrt(np.clip(scipy.linalg.eigh(K, M, eigvals_only=True), 0, None))
    assert w[1] == pytest.approx(650.41, rel=5e-3)


def test_separate_mass_and_stiffness_diameters():
    """Fig. 7 form: stiffness from d_k, inertia from d_m: ω1 = (π/L)²√(E I(d_k) / ρA(d_m))."""
    L, d_m, d_k, n = 2.0, 0.03, 0.02, 16
    el = ShaftElement.build(length_m=L / n, outer_diameter_m=d_m, stiffness_outer_diameter_m=d_k)
    rotor = Rotor.build(elements=(el,) * n, material=STEEL, shear_deformation=False,
                        rotary_inertia=False)
    keep = [i for i in range(rotor.n_dof) if i not in {0, 4 * n}]
    f1 = _plane_frequencies(rotor, keep)[0]
    exact = (np.pi / L) ** 2 * np.sqrt(STEEL.young_Pa * np.pi * d_k**4 / 64
                                       / (STEEL.density_kg_m3 * np.pi * d_m**2 / 4))
    assert f1 == pytest.approx(exact, rel=1e-5)
    assert rotor.mass_kg == pytest.approx(STEEL.density_kg_m3 * np.pi * d_m**2 / 4 * L)
