"""The elements of the one assembly: linear elements (constant matrices), loads and the
nonlinear elements (cubic springs, Hertz pivots, oil films on 1-DOF and 3-DOF laws).

Each element names the physical DOFs it acts on (package docstring); ``GROUND`` is the fixed
one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

GROUND = "ground"
"""The fixed physical DOF (always held at rest)."""


def law_domain(law) -> tuple[float, float]:
    """Open interval of collar positions where a 1-DOF film law may be evaluated.

    A tabulated law exposes x_min_m/x_max_m (never extrapolated); an analytic one is defined on
    (0, cl), of which we keep (1e-6·cl, (1 − 1e-6)·cl).

    Parameters
    ----------
    law : AxialForceLaw

    Returns
    -------
    (float, float)
        (lo, hi) [m].
    """
    cl = float(law.clearance_m)
    lo = float(getattr(law, "x_min_m", 1e-6 * cl))
    hi = float(getattr(law, "x_max_m", (1 - 1e-6) * cl))
    return lo, hi


# -- linear elements ----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class LinearElement:
    """Constant element matrices on named physical DOFs.

    Attributes
    ----------
    dofs : tuple of str
        The element's DOFs (any may be ``GROUND``: its rows and columns then act on the
        held ground).
    mass, stiffness, damping, gyroscopic : numpy.ndarray or None
        (k, k) matrices [kg, N/m, N·s/m, kg·m² per rad/s of spin] (None: zero); the
        gyroscopic term is Ω·G·u'.
    name : str
        Label.
    """

    dofs: tuple[str, ...]
    mass: np.ndarray | None = None
    stiffness: np.ndarray | None = None
    damping: np.ndarray | None = None
    gyroscopic: np.ndarray | None = None
    name: str = ""


def _two_node(value: float) -> np.ndarray:
    return value * np.array([[1.0, -1.0], [-1.0, 1.0]])


def point_mass(dof: str, mass_kg: float, name: str = "") -> LinearElement:
    """A lumped mass (or inertia) m on one DOF: M_e = [[m]] [kg or kg·m²].

    Parameters
    ----------
    dof : str
        The DOF.
    mass_kg : float
        m [kg] (an inertia [kg·m²] on a rotation).
    name : str
        Label.

    Returns
    -------
    LinearElement
    """
    return LinearElement((dof,), mass=np.array([[float(mass_kg)]]), name=name)


def spring(a: str, b: str, stiffness_N_m: float, damping_N_s_m: float = 0.0,
           name: str = "") -> LinearElement:
    """Spring k and dashpot c between DOFs a and b: K_e = k·[[1, −1], [−1, 1]], C_e alike.

    Parameters
    ----------
    a, b : str
        The two DOFs (either may be ``GROUND``).
    stiffness_N_m : float
        k [N/m] (a rotational spring [N·m/rad] between rotations).
    damping_N_s_m : float
        c [N·s/m].
    name : str
        Label.

    Returns
    -------
    LinearElement
    """
    return LinearElement((a, b), stiffness=_two_node(float(stiffness_N_m)),
                         damping=_two_node(float(damping_N_s_m)), name=name)


def bar_element_matrices(length_m: float, mass_area_m2: float, stiffness_area_m2: float,
                         young_Pa: float, density_kg_m3: float) -> tuple[np.ndarray, np.ndarray]:
    """Consistent mass ρA L/6·[[2,1],[1,2]] [kg] and stiffness EA/L·[[1,−1],[−1,1]] [N/m].

    Parameters
    ----------
    length_m : float
        Element length L [m].
    mass_area_m2 : float
        Cross-section area of the mass A [m²].
    stiffness_area_m2 : float
        Cross-section area of the stiffness A [m²].
    young_Pa : float
        Young's modulus E [Pa].
    density_kg_m3 : float
        Density ρ [kg/m³].

    Returns
    -------
    tuple of numpy.ndarray
        (M_e [kg], K_e [N/m]), each (2, 2).
    """
    m = density_kg_m3 * mass_area_m2 * length_m / 6.0
    k = young_Pa * stiffness_area_m2 / length_m
    return m * np.array([[2.0, 1.0], [1.0, 2.0]]), k * np.array([[1.0, -1.0], [-1.0, 1.0]])


def axial_bar(a: str, b: str, length_m: float, mass_area_m2: float, stiffness_area_m2: float,
              young_Pa: float, density_kg_m3: float, name: str = "") -> LinearElement:
    """A two-node axial bar element (:func:`bar_element_matrices`) between DOFs a and b.

    Parameters
    ----------
    a, b : str
        Axial DOFs of its two nodes.
    length_m, mass_area_m2, stiffness_area_m2, young_Pa, density_kg_m3 : float
        As :func:`bar_element_matrices`.
    name : str
        Label.

    Returns
    -------
    LinearElement
    """
    me, ke = bar_element_matrices(length_m, mass_area_m2, stiffness_area_m2, young_Pa,
                                  density_kg_m3)
    return LinearElement((a, b), mass=me, stiffness=ke, name=name)


def timoshenko_beam(dofs: Sequence[str], mass: np.ndarray, stiffness: np.ndarray,
                    gyroscopic: np.ndarray, name: str = "") -> LinearElement:
    """A rotating Timoshenko shaft element on its 8 DOFs [u1 v1 θx1 θy1 u2 v2 θx2 θy2].

    The matrices are those of models/lateral/beam.py (``element_matrices``: Nelson 1980,
    Friswell et al. 2010 §5.4).

    Parameters
    ----------
    dofs : sequence of str
        The 8 DOFs, in the beam's order.
    mass, stiffness, gyroscopic : numpy.ndarray
        (8, 8) element matrices [kg..., N/m..., kg·m²...].
    name : str
        Label.

    Returns
    -------
    LinearElement
    """
    return LinearElement(tuple(dofs), mass=mass, stiffness=stiffness, gyroscopic=gyroscopic,
                         name=name)


def rigid_disk(dofs: Sequence[str], mass_kg: float, diametral_inertia_kg_m2: float,
               polar_inertia_kg_m2: float, name: str = "") -> LinearElement:
    """A rigid disk on (u, v, θx, θy[, w]): M_e = diag(m, m, I_d, I_d[, m]), gyroscopic
    G[θx, θy] = I_p = −G[θy, θx] (I_d θx'' + I_p Ω θy' = M_x; I_d θy'' − I_p Ω θx' = M_y).

    Parameters
    ----------
    dofs : sequence of str
        (u, v, θx, θy) and, for an axial DOF, w.
    mass_kg, diametral_inertia_kg_m2, polar_inertia_kg_m2 : float
        m [kg], I_d, I_p [kg·m²].
    name : str
        Label.

    Returns
    -------
    LinearElement
    """
    k = len(dofs)
    m, idm, ip = float(mass_kg), float(diametral_inertia_kg_m2), float(polar_inertia_kg_m2)
    mass = np.diag([m, m, idm, idm, m][:k])
    gyro = np.zeros((k, k))
    gyro[2, 3], gyro[3, 2] = ip, -ip
    return LinearElement(tuple(dofs), mass=mass, gyroscopic=gyro, name=name)


def journal_support(dofs: Sequence[str], stiffness_N_m: np.ndarray, damping_N_s_m: np.ndarray,
                    name: str = "") -> LinearElement:
    """A linear support to ground on (u, v): F = −K·(u, v) − C·(u', v') (cross terms allowed).

    Parameters
    ----------
    dofs : sequence of str
        (u, v) of the node.
    stiffness_N_m, damping_N_s_m : numpy.ndarray
        (2, 2) [[k_xx, k_xy], [k_yx, k_yy]] [N/m] and the damping alike [N·s/m].
    name : str
        Label.

    Returns
    -------
    LinearElement
    """
    return LinearElement(tuple(dofs), stiffness=np.asarray(stiffness_N_m, dtype=float),
                         damping=np.asarray(damping_N_s_m, dtype=float), name=name)


def tilt_spring(dofs: Sequence[str], stiffness_N_m_rad: float, name: str = "") -> LinearElement:
    """Isotropic tilting spring to ground on (θx, θy): K_e = k·I [N·m/rad].

    Parameters
    ----------
    dofs : sequence of str
        (θx, θy) of the node.
    stiffness_N_m_rad : float
        k [N·m/rad].
    name : str
        Label.

    Returns
    -------
    LinearElement
    """
    return LinearElement(tuple(dofs), stiffness=float(stiffness_N_m_rad) * np.eye(2), name=name)


# -- loads and nonlinear elements -----------------------------------------------------------------
@dataclass(frozen=True)
class Loader:
    """A force load_N pushing DOF ``node`` (+), reacting on ``reference``, with stiffness k.

    Its stiffness is the spring :meth:`spring` (k = 0 a constant force; k = inf a rigid
    loader: the model then holds the node); its load is in :meth:`Assembly.load_vector`.

    Attributes
    ----------
    node, reference : str
        The DOF pushed and the DOF taking the reaction.
    load_N : float
        Force [N].
    stiffness_N_m : float
        k [N/m].
    name : str
        Label.
    """

    node: str
    reference: str
    load_N: float
    stiffness_N_m: float = 0.0
    name: str = ""

    def spring(self) -> LinearElement | None:
        """The loader's stiffness as a spring (None for k = 0 or a rigid loader)."""
        if self.stiffness_N_m == 0 or not math.isfinite(self.stiffness_N_m):
            return None
        return LinearElement((self.node, self.reference),
                             stiffness=_two_node(float(self.stiffness_N_m)), name=self.name)


@dataclass(frozen=True)
class CubicSpring:
    """The cubic part k3·d³ (d = u_a − u_b) of a Duffing spring [N], pulling a towards b.

    Attributes
    ----------
    a, b : str
        The two DOFs.
    cubic_stiffness_N_m3 : float
        k3 [N/m³].
    """

    a: str
    b: str
    cubic_stiffness_N_m3: float

    def law(self, d):
        """Force g(d) = k3·d³ [N] and stiffness dg/dd = 3·k3·d² [N/m] at extensions d [m]."""
        k3 = float(self.cubic_stiffness_N_m3)
        return k3 * d**3, 3.0 * k3 * d**2


@dataclass(frozen=True)
class HertzPivot:
    """A spherical pivot of radius R pressed on a flat seat: Hertz point contact between DOFs
    a (the pad) and b (the seat), W = (4/3)·E*·√R·δ^(3/2) for a compression δ > 0, no force
    once the contact opens (Johnson, *Contact Mechanics*, 1985, §4.2).

    The compression is δ = δ0 + (u_a − u_b): moving a towards +u presses it on b; the contact
    pushes a back with W and b forward. Its tangent stiffness dW/dδ = (6·W·R·E*²)^(1/3) is
    the linear pivot of the pad-stability model (bearing/pivot.py, ``HertzPivot``).

    Attributes
    ----------
    a, b : str
        The pad's and the seat's DOFs.
    radius_m : float
        R [m].
    contact_modulus_Pa : float
        E* = 1/[(1 − ν1²)/E1 + (1 − ν2²)/E2] [Pa].
    preload_deflection_m : float
        δ0, the compression at u_a = u_b [m].
    """

    a: str
    b: str
    radius_m: float
    contact_modulus_Pa: float
    preload_deflection_m: float = 0.0

    def law(self, d):
        """Contact force W(δ0 + d) [N] and dW/dd [N/m] at extensions d = u_a − u_b [m]."""
        delta = np.maximum(self.preload_deflection_m + d, 0.0)
        c = 4.0 / 3.0 * self.contact_modulus_Pa * math.sqrt(self.radius_m)
        root = np.sqrt(delta)
        return c * delta * root, 1.5 * c * root


@dataclass(frozen=True)
class AxialFilm:
    """The films of a double-sided bearing on a 1-DOF law between its pads and its collar.

    Collar position in the law's coordinate x = x_ref + s·(u_collar − u_pads); the film
    pushes the collar with s·F(x) − C(x)·(u_collar' − u_pads') and the pads with the opposite.

    Attributes
    ----------
    pads, collar : str
        Axial DOFs of the pads and of the collar.
    law : AxialForceLaw
        F(x), C(x) [N, N·s/m] (bearing/force_law.py).
    x_ref_m : float
        x at u = 0 [m].
    orientation : int
        s = ±1 (+1: the direct pads face +u).
    name : str
        Label.
    """

    pads: str
    collar: str
    law: object
    x_ref_m: float
    orientation: int = 1
    name: str = ""


@dataclass(frozen=True)
class CollarFilm:
    """A collar on its 3-DOF film law: q = (x, a_x, a_y) = (x_ref + s·(w − w_pads), s·θx, s·θy).

    The generalised film forces Q(q, q') (F [N], M_x, M_y [N·m], bearing/collar_law.py) act on
    the DOFs as Bᵀ·Q (virtual work), B = ∂q/∂u.

    Attributes
    ----------
    axial, theta_x, theta_y : str
        The collar's axial DOF and its two tilts.
    pads : str
        Axial DOF of the pads (a housing or ``GROUND``; housings do not tilt).
    law : CollarFilmLaw
        ``generalised_forces``, ``margins``, ``films`` of q (bearing/collar_law.py).
    x_ref_m : float
        x at u = 0 [m].
    orientation : int
        s = ±1.
    name : str
        Label.
    """

    axial: str
    theta_x: str
    theta_y: str
    pads: str
    law: object
    x_ref_m: float
    orientation: int = 1
    name: str = ""
