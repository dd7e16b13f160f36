"""Timoshenko beam element of a rotating shaft: mass, stiffness and gyroscopic matrices.

Degrees of freedom per node, in this order: ``u`` (x displacement), ``v`` (y displacement),
``θx`` (rotation about x), ``θy`` (rotation about y); z is the shaft axis, the rotor spins at
+Ω about +z. In the Euler–Bernoulli limit θy = ∂u/∂z and θx = −∂v/∂z.

The planar element (displacement w, rotation s ≈ ∂w/∂z) is the interdependent-interpolation
Timoshenko element of Nelson (1980) / Friswell et al., *Dynamics of Rotating Machines* (2010),
§5.4, with the shear parameter Φ = 12 E I / (κ G A L²). The yz plane uses the same matrices in
the variables (v, −θx); the gyroscopic matrix follows from the polar inertia per length ρ·J:
the moments on a cross-section are (ρJΩ θ̇y, −ρJΩ θ̇x) about (x, y).
"""

from __future__ import annotations

import numpy as np

# Order of the 4 node DOFs and index of each
DOF_NAMES = ("u", "v", "theta_x", "theta_y")
DOFS_PER_NODE = 4

# Element DOF indices of each plane within the 8 element DOFs [u1 v1 θx1 θy1 u2 v2 θx2 θy2]
_XZ = np.array([0, 3, 4, 7])  # (u1, θy1, u2, θy2): planar (w, s) directly
_YZ = np.array([1, 2, 5, 6])  # (v1, θx1, v2, θx2): planar (w, s) = (v, −θx)
_FLIP = np.array([1.0, -1.0, 1.0, -1.0])  # T = diag(1, −1, 1, −1) maps (v, θx) -> (v, −θx)


def shear_coefficient(poisson_ratio: float, inner_to_outer: float = 0.0) -> float:
    """Shear coefficient κ of a hollow circular section (Cowper, J. Appl. Mech. 33 (1966) 335-340).

    κ = 6(1+ν)(1+m²)² / [(7+6ν)(1+m²)² + (20+12ν)m²], m = d_i/d_o; for a solid section
    κ = 6(1+ν)/(7+6ν) (≈ 0.886 for ν = 0.3).

    Parameters
    ----------
    poisson_ratio : float
        ν [-].
    inner_to_outer : float
        m = d_i/d_o [-].

    Returns
    -------
    float
        κ [-].
    """
    nu = poisson_ratio
    m2 = inner_to_outer**2
    return 6.0 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)


def section_properties(outer_diameter_m: float, inner_diameter_m: float = 0.0):
    """Area, diametral and polar second moments of an annulus.

    A = π(d_o² − d_i²)/4, I = π(d_o⁴ − d_i⁴)/64, J = 2I.

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float
        d_o, d_i [m].

    Returns
    -------
    area, inertia, polar : float
        A [m²], I [m⁴], J [m⁴].
    """
    do, di = outer_diameter_m, inner_diameter_m
    area = np.pi * (do**2 - di**2) / 4.0
    inertia = np.pi * (do**4 - di**4) / 64.0
    return area, inertia, 2.0 * inertia


def planar_stiffness(EI: float, length: float, phi: float) -> np.ndarray:
    """Planar Timoshenko stiffness matrix for (w1, s1, w2, s2) (Przemieniecki; Friswell et al. 2010,
    §5.4).

    Parameters
    ----------
    EI : float
        Bending stiffness E·I [N·m²].
    length : float
        Element length L [m].
    phi : float
        Shear parameter Φ = 12EI/(κGAL²) [-].

    Returns
    -------
    numpy.ndarray
        4×4 [N/m, N/rad, N·m/rad].
    """
    L = length
    k = EI / (L**3 * (1 + phi))
    return k * np.array(
        [
            [12, 6 * L, -12, 6 * L],
            [6 * L, (4 + phi) * L**2, -6 * L, (2 - phi) * L**2],
            [-12, -6 * L, 12, -6 * L],
            [6 * L, (2 - phi) * L**2, -6 * L, (4 + phi) * L**2],
        ]
    )


def planar_translational_mass(rho_A: float, length: float, phi: float) -> np.ndarray:
    """Consistent translational mass ∫ρA N_wᵀN_w dz with Timoshenko shape functions.

    Parameters
    ----------
    rho_A : float
        Mass per length ρA [kg/m].
    length : float
        L [m].
    phi : float
        Shear parameter Φ [-].

    Returns
    -------
    numpy.ndarray
        4×4 [kg, kg·m, kg·m²].
    """
    L, p = length, phi
    m1 = 312 + 588 * p + 280 * p**2
    m2 = (44 + 77 * p + 35 * p**2) * L
    m3 = 108 + 252 * p + 140 * p**2
    m4 = -(26 + 63 * p + 35 * p**2) * L
    m5 = (8 + 14 * p + 7 * p**2) * L**2
    m6 = -(6 + 14 * p + 7 * p**2) * L**2
    return (rho_A * L / (840 * (1 + p) ** 2)) * np.array(
        [[m1, m2, m3, m4], [m2, m5, -m4, m6], [m3, -m4, m1, -m2], [m4, m6, -m2, m5]]
    )


def planar_rotary_mass(rho_I: float, length: float, phi: float) -> np.ndarray:
    """Rotary inertia ∫ρI N_sᵀN_s dz with Timoshenko rotation shape functions.

    Parameters
    ----------
    rho_I : float
        Rotary inertia per length ρI [kg·m].
    length : float
        L [m].
    phi : float
        Shear parameter Φ [-].

    Returns
    -------
    numpy.ndarray
        4×4 [kg, kg·m, kg·m²].
    """
    L, p = length, phi
    m7 = 36.0
    m8 = (3 - 15 * p) * L
    m9 = (4 + 5 * p + 10 * p**2) * L**2
    m10 = (-1 - 5 * p + 5 * p**2) * L**2
    return (rho_I / (30 * L * (1 + p) ** 2)) * np.array(
        [[m7, m8, -m7, m8], [m8, m9, -m8, m10], [-m7, -m8, m7, -m8], [m8, m10, -m8, m9]]
    )


def _both_planes(planar: np.ndarray) -> np.ndarray:
    """8×8 element matrix with the planar matrix in the xz plane and T·planar·T in the yz one."""
    out = np.zeros((8, 8))
    out[np.ix_(_XZ, _XZ)] = planar
    out[np.ix_(_YZ, _YZ)] = _FLIP[:, None] * planar * _FLIP[None, :]
    return out


def element_matrices(
    length_m: float,
    mass_outer_m: float,
    mass_inner_m: float,
    stiff_outer_m: float,
    stiff_inner_m: float,
    young_Pa: float,
    shear_Pa: float,
    density_kg_m3: float,
    poisson_ratio: float,
    shear_deformation: bool = True,
    rotary_inertia: bool = True,
):
    """Mass M, stiffness K and gyroscopic G (per unit Ω) matrices of one shaft element.

    The stiffness diameters give E·I and the shear parameter Φ; the mass diameters give ρA, ρI
    and ρJ (paper Fig. 7: separate mass and stiffness diameters). Element equation of motion
    M q̈ + Ω G q̇ + K q = f, G skew-symmetric; DOFs [u1 v1 θx1 θy1 u2 v2 θx2 θy2].

    Parameters
    ----------
    length_m : float
        L [m].
    mass_outer_m, mass_inner_m : float
        Mass diameters [m].
    stiff_outer_m, stiff_inner_m : float
        Stiffness diameters [m].
    young_Pa, shear_Pa : float
        E and G [Pa].
    density_kg_m3 : float
        ρ [kg/m³].
    poisson_ratio : float
        ν [-] (for κ).
    shear_deformation : bool
        Timoshenko shear (else Euler–Bernoulli, Φ = 0).
    rotary_inertia : bool
        Include the rotary inertia ρI.

    Returns
    -------
    M, K, G : numpy.ndarray
        8×8 each [kg...], [N/m...], [kg·m²...].
    """
    A_k, I_k, _ = section_properties(stiff_outer_m, stiff_inner_m)
    A_m, I_m, J_m = section_properties(mass_outer_m, mass_inner_m)
    if shear_deformation:
        kappa = shear_coefficient(poisson_ratio, stiff_inner_m / stiff_outer_m)
        phi = 12.0 * young_Pa * I_k / (kappa * shear_Pa * A_k * length_m**2)
    else:
        phi = 0.0
    K = _both_planes(planar_stiffness(young_Pa * I_k, length_m, phi))
    mass = planar_translational_mass(density_kg_m3 * A_m, length_m, phi)
    rot = planar_rotary_mass(density_kg_m3 * I_m, length_m, phi) if rotary_inertia else 0 * mass
    M = _both_planes(mass + rot)
    # Gyroscopic: R = ∫ρJ NsᵀNs dz; G[xz, yz] = R·T, G[yz, xz] = −T·R (skew-symmetric).
    R = planar_rotary_mass(density_kg_m3 * J_m, length_m, phi)
    G = np.zeros((8, 8))
    G[np.ix_(_XZ, _YZ)] = R * _FLIP[None, :]
    G[np.ix_(_YZ, _XZ)] = -_FLIP[:, None] * R
    return M, K, G
