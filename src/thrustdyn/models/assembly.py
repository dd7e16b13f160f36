"""One assembly: named degrees of freedom, elements, and the forces and matrices they make.

Every structural model (the axial chain, the coupled and the lateral rotor) is a list of
elements on named physical DOFs, assembled here. Physical DOFs are mapped onto the free
coordinates z of the system by an incidence T (one column per coordinate: a coordinate may
move several physical DOFs together, a rigid axial shaft); a physical DOF in no coordinate is
held (the ground, always the last physical DOF, at rest; a node held by a rigid loader at its
given position). The physical positions are then

    u = T·z + h,        u' = T·z' + h',

h, h' the held DOFs' positions and velocities (zero on the free rows). The equation of motion
of the free coordinates (solvers/system.py) is

    M z'' + (C + Ω G) z' + K z + Tᵀ(K_p h + C_p h') + f_nl(u, u') = f_static + f_exc sin ωt,

with M = Tᵀ M_p T (and K, C, G alike) from the constant element matrices and f_nl the
state-dependent elements (oil films on 1-DOF and 3-DOF laws, cubic springs, Hertz pivots),
each with its exact Jacobian, evaluated for N samples at once (and, for a load varying in
time, one held state per sample). :class:`Assembly` does this; :class:`AssembledSystem` adds
the loads and is a MechanicalSystem for the solvers (static states: solvers.static).

Elements
--------
Linear (constant matrices, :class:`LinearElement`): :func:`point_mass`, :func:`spring`
(spring and dashpot, also a loader's stiffness), :func:`axial_bar`, :func:`timoshenko_beam`,
:func:`rigid_disk`, :func:`journal_support`, :func:`tilt_spring`.
Nonlinear: :class:`CubicSpring`, :class:`HertzPivot` (a pivot's point contact),
:class:`AxialFilm` (a double-sided bearing on a 1-DOF law F(x), C(x): bearing/force_law.py),
:class:`CollarFilm` (a collar on a 3-DOF law Q(q, q'): bearing/collar_law.py).
Loads: :class:`Loader` (a force on a DOF reacting on another, with its stiffness as a spring).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple, Sequence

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


def collar_film_forces(maps, laws, z, zd, out=None, rates=None):
    """Σ_j of −B_jᵀQ_j(q_j, q_j') and its Jacobians, q_j = offset_j + B_j z (CollarFilm).

    Parameters
    ----------
    maps : sequence of (numpy.ndarray, numpy.ndarray)
        Per collar (B_j (3, n), offset_j (3,)).
    laws : sequence of CollarFilmLaw
        The collars' laws.
    z, zd : numpy.ndarray
        (n, N) coordinates [m, rad] and their rates.
    out : tuple of numpy.ndarray, optional
        (f (n, N), ∂f/∂z, ∂f/∂z' (n, n, N)) to add to (default zeros).
    rates : sequence of numpy.ndarray, optional
        q_j' at z' = 0 (held DOFs moving).

    Returns
    -------
    tuple of numpy.ndarray
        (f [N], ∂f/∂z, ∂f/∂z').
    """
    n, S = z.shape
    if out is None:
        out = (np.zeros((n, S)), np.zeros((n, n, S)), np.zeros((n, n, S)))
    f, dfdz, dfdv = out
    for j, ((B, off), law) in enumerate(zip(maps, laws)):
        q = _columns(off) + B @ z
        qd = B @ zd
        if rates is not None:
            qd = qd + _columns(rates[j])
        Q, J, D = law.generalised_forces(q, qd)
        idx = np.flatnonzero(np.any(B != 0, axis=0))
        Bs = B[:, idx]
        f[idx] -= Bs.T @ Q
        dfdz[np.ix_(idx, idx)] -= np.einsum("ai,abs,bj->ijs", Bs, J, Bs)
        dfdv[np.ix_(idx, idx)] -= np.einsum("ai,abs,bj->ijs", Bs, D, Bs)
    return f, dfdz, dfdv


class HeldState(NamedTuple):
    """What the held DOFs contribute to the free coordinates' forces.

    Attributes
    ----------
    force : numpy.ndarray
        Tᵀ(K_p h + C_p h') on the free coordinates [N], (n,).
    film_offsets : numpy.ndarray
        a_j = x_ref,j + s_j·(h_collar − h_pads) of the 1-DOF films [m], (n_films,).
    film_rates : numpy.ndarray or None
        h'_collar − h'_pads of the 1-DOF films [m/s] (None: at rest).
    positions : numpy.ndarray
        h, every physical DOF [m] (zero on the free rows).
    collar_offsets : tuple of numpy.ndarray
        q at z = 0 of each collar, (3,) each.
    collar_rates : tuple of numpy.ndarray or None
        q' at z' = 0 of each collar (None: at rest).
    """

    force: np.ndarray
    film_offsets: np.ndarray
    film_rates: np.ndarray | None
    positions: np.ndarray
    collar_offsets: tuple
    collar_rates: tuple | None


def _columns(a: np.ndarray) -> np.ndarray:
    """A held contribution as columns: (k,) -> (k, 1); (k, N), one per sample, as it is."""
    return a[:, None] if a.ndim == 1 else a


def _scatter(index: dict, elements, attr: str, n: int) -> np.ndarray:
    out = np.zeros((n, n))
    for e in elements:
        mat = getattr(e, attr)
        if mat is None:
            continue
        idx = np.array([index[d] for d in e.dofs])
        out[np.ix_(idx, idx)] += mat
    return out


class Assembly:
    """Elements on named physical DOFs, assembled on free coordinates (module docstring).

    Parameters
    ----------
    dofs : sequence of str
        The physical DOFs (``GROUND`` is appended as the last one).
    elements : sequence
        LinearElement, Loader, CubicSpring, HertzPivot, AxialFilm and CollarFilm elements.
    coordinates : sequence of sequence of str, optional
        The free coordinates, each the physical DOFs it moves together (default: one per
        physical DOF other than ground). Physical DOFs in none are held.
    speed_rad_s : float
        Spin speed Ω of the gyroscopic terms [rad/s].
    held_positions : numpy.ndarray, optional
        Positions of every physical DOF [m] (ground last), of which the held ones are read:
        the default held state ``held`` (default: every held DOF at rest at 0).

    Attributes
    ----------
    dof_names : tuple of str
        The physical DOFs, ground last.
    index : dict
        Physical DOF name -> row.
    T : numpy.ndarray
        (n_p, n) incidence of the free coordinates.
    held : HeldState
        The default held state of the calls.
    """

    def __init__(self, dofs: Sequence[str], elements, coordinates=None, speed_rad_s: float = 0.0,
                 held_positions=None):
        names = tuple(dofs) + (GROUND,)
        if len(set(names)) != len(names):
            raise ValueError("the DOF names of an assembly must be unique (ground is implicit)")
        self.dof_names = names
        self.index = {name: i for i, name in enumerate(names)}
        if coordinates is None:
            coordinates = [(d,) for d in dofs]
        T = np.zeros((len(names), len(coordinates)))
        for j, group in enumerate(coordinates):
            for d in group:
                T[self.index[d], j] = 1.0
        self.T = T
        self.held_rows = np.flatnonzero(~np.any(T != 0, axis=1))
        self.speed_rad_s = float(speed_rad_s)
        elements = tuple(elements)
        self.elements = elements
        linear = [e for e in elements if isinstance(e, LinearElement)]
        linear += [s for s in (e.spring() for e in elements if isinstance(e, Loader)) if s]
        self._linear_elements = tuple(linear)
        self.loaders = tuple(e for e in elements if isinstance(e, Loader))
        self.films = tuple(e for e in elements if isinstance(e, AxialFilm))
        self.collars = tuple(e for e in elements if isinstance(e, CollarFilm))
        self.cubic = tuple(e for e in elements if isinstance(e, (CubicSpring, HertzPivot)))
        self._build_films()
        self.held = self.held_state(np.zeros(len(names)) if held_positions is None
                                    else held_positions)

    @property
    def n_dof(self) -> int:
        """Number of free coordinates n."""
        return self.T.shape[1]

    # -- linear part ---------------------------------------------------------------------------
    @cached_property
    def physical_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M_p, K_p, C_p, G_p) on the physical DOFs (ground last)."""
        n = len(self.dof_names)
        return tuple(_scatter(self.index, self._linear_elements, attr, n)
                     for attr in ("mass", "stiffness", "damping", "gyroscopic"))

    @cached_property
    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M, K, C, G) = Tᵀ(M_p, K_p, C_p, G_p)T on the free coordinates."""
        T = self.T
        return tuple(T.T @ A @ T for A in self.physical_matrices)

    @cached_property
    def _has_linear(self) -> bool:
        """Whether any constant stiffness, damping or gyroscopic term acts on the free
        coordinates or couples them to the held DOFs."""
        return bool(any(A.any() for A in self.matrices[1:]) or any(
            A.any() for A in self._held_coupling))

    @cached_property
    def _held_coupling(self):
        """(Tᵀ K_p[:, held], Tᵀ C_p[:, held])."""
        _, K, C, _ = self.physical_matrices
        h = self.held_rows
        return self.T.T @ K[:, h], self.T.T @ C[:, h]

    def load_vector(self, scale: dict | None = None) -> np.ndarray:
        """Tᵀ·p: the loaders' loads on the free coordinates [N] (reactions on held DOFs
        dropped).

        Parameters
        ----------
        scale : dict, optional
            Loader name -> factor on its load (default 1).

        Returns
        -------
        numpy.ndarray
            (n,) [N].
        """
        p = np.zeros(len(self.dof_names))
        for e in self.loaders:
            load = e.load_N * (1.0 if scale is None else scale.get(e.name, 1.0))
            p[self.index[e.node]] += load
            p[self.index[e.reference]] -= load
        return self.T.T @ p

    # -- held DOFs ---------------------------------------------------------------------------------
    def held_state(self, positions, rates=None) -> HeldState:
        """The held DOFs' contribution at positions h (and velocities h').

        Parameters
        ----------
        positions : numpy.ndarray
            h on every physical DOF [m], (n_p,) or (n_p, N) for one held state per sample
            (only the held rows are read).
        rates : numpy.ndarray, optional
            h' [m/s] (default at rest), of the shape of positions.

        Returns
        -------
        HeldState
        """
        positions = np.asarray(positions, dtype=float)
        samples = positions.shape[1:]  # () or (N,): one held state per sample
        h = np.zeros((len(self.dof_names),) + samples)
        rows = self.held_rows
        h[rows] = positions[rows]
        k_h, c_h = self._held_coupling
        force = k_h @ h[rows]
        film_rates = collar_rates = None
        if rates is not None:
            hd = np.zeros_like(h)
            hd[rows] = np.broadcast_to(np.asarray(rates, dtype=float), h.shape)[rows]
            force = force + c_h @ hd[rows]
            film_rates = self._film_held @ hd
            collar_rates = tuple(Bp @ hd for Bp in self._collar_held)
        shape = (-1,) + (1,) * len(samples)
        offsets = self._film_ref.reshape(shape) + self._s.reshape(shape) * (self._film_held @ h)
        collar_offsets = tuple(off.reshape(shape) + Bp @ h
                               for off, Bp in zip(self._collar_ref, self._collar_held))
        return HeldState(force, offsets, film_rates, h, collar_offsets, collar_rates)

    def _build_films(self):
        n_phys = len(self.dof_names)
        held = np.zeros(n_phys)
        held[self.held_rows] = 1.0
        # 1-DOF films: incidence rows (+1 collar, −1 pads), free part d = D_p T, held part
        nf = len(self.films)
        D = np.zeros((nf, n_phys))
        for j, film in enumerate(self.films):
            D[j, self.index[film.collar]] += 1.0
            D[j, self.index[film.pads]] -= 1.0
        d = D @ self.T
        s = np.array([float(f.orientation) for f in self.films])
        self.d, self._s, self.sd = d, s, s[:, None] * d
        self._film_held = D * held[None, :]
        self._film_ref = np.array([float(f.x_ref_m) for f in self.films])
        self._laws = tuple((f.law, float(f.orientation)) for f in self.films)
        n = self.n_dof
        self._ddt = (d[:, :, None] * d[:, None, :]).reshape(nf, n * n).T  # columns d_j·d_jᵀ
        # 3-DOF collars: q = q_ref + B_p u
        maps, held_maps, refs = [], [], []
        for c in self.collars:
            s_c = float(c.orientation)
            Bp = np.zeros((3, n_phys))
            Bp[0, self.index[c.axial]] += s_c
            Bp[0, self.index[c.pads]] -= s_c
            Bp[1, self.index[c.theta_x]] += s_c
            Bp[2, self.index[c.theta_y]] += s_c
            B = Bp @ self.T
            idx = np.flatnonzero(np.any(B != 0, axis=0))
            maps.append((B, idx, B[:, idx]))
            held_maps.append(Bp * held[None, :])
            refs.append(np.array([float(c.x_ref_m), 0.0, 0.0]))
        self._collar_maps = tuple(maps)
        self._collar_held = tuple(held_maps)
        self._collar_ref = tuple(refs)
        self._cubic = tuple(((self.T[self.index[c.a]] - self.T[self.index[c.b]]),
                             self.index[c.a], self.index[c.b], c.law)
                            for c in self.cubic)

    def collar_maps(self, held: HeldState | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per collar (B_j (3, n), offset_j (3,)): q_j = offset_j + B_j z."""
        held = self.held if held is None else held
        return [(B, off) for (B, _, _), off in zip(self._collar_maps, held.collar_offsets)]

    # -- state-dependent part ----------------------------------------------------------------------
    def internal_force(self, z, zd, held: HeldState | None = None, *, linear: bool = True):
        """f, ∂f/∂z, ∂f/∂z' on the free coordinates for N samples.

        Parameters
        ----------
        z, zd : numpy.ndarray
            (n, N) positions [m] and velocities [m/s].
        held : HeldState, optional
            The held DOFs (default: at their positions given at construction, at rest).
        linear : bool
            Include the linear part K z + (C + ΩG) z' + Tᵀ(K_p h + C_p h').

        Returns
        -------
        f : numpy.ndarray
            (n, N) [N].
        dfdz, dfdv : numpy.ndarray
            (n, n, N) [N/m], [N·s/m].
        """
        held = self.held if held is None else held
        n, n_samples = z.shape
        _, K, C, G = self.matrices
        Cs = C + self.speed_rad_s * G if self.speed_rad_s else C
        if linear and self._has_linear:
            f = K @ z + Cs @ zd + _columns(held.force)
        else:
            K = Cs = np.zeros((n, n))
            f = np.zeros((n, n_samples))
        if self._laws:
            d = self.d
            xf = self.sd @ z + _columns(held.film_offsets)
            w = d @ zd
            if held.film_rates is not None:
                w = w + _columns(held.film_rates)
            F, dF, C_f, dC = self._film_laws(xf)
            s = self._s[:, None]
            g = -s * F + C_f * w
            kc = np.empty((len(self._laws), 2 * n_samples))  # [∂g/∂u_collar | C] per film
            kc[:, :n_samples] = -dF + s * dC * w
            kc[:, n_samples:] = C_f
            f += d.T @ g
            jac = self._ddt @ kc  # (n², 2N): Σ_j d_j·d_jᵀ·[∂g_j/∂u_collar | C_j]
            if self._has_linear:
                jac[:, :n_samples] += K.reshape(-1, 1)
                jac[:, n_samples:] += Cs.reshape(-1, 1)
            dfdz = jac[:, :n_samples].reshape(n, n, n_samples)
            dfdv = jac[:, n_samples:].reshape(n, n, n_samples)
        else:
            dfdz = np.empty((n, n, n_samples))
            dfdz[:] = K[:, :, None]
            dfdv = np.empty((n, n, n_samples))
            dfdv[:] = Cs[:, :, None]
        if self.collars:
            maps = [(B, off) for (B, _, _), off in zip(self._collar_maps, held.collar_offsets)]
            collar_film_forces(maps, [c.law for c in self.collars], z, zd, (f, dfdz, dfdv),
                               held.collar_rates)
        h = held.positions
        for t, ra, rb, law in self._cubic:  # two-DOF nonlinear springs g(u_a − u_b)
            gc, k_e = law(t @ z + (h[ra] - h[rb]))
            idx = np.flatnonzero(t)
            ts = t[idx]
            f[idx] += ts[:, None] * gc[None, :]
            dfdz[np.ix_(idx, idx)] += (ts[:, None] * ts[None, :])[:, :, None] * k_e[None, None, :]
        return f, dfdz, dfdv

    @cached_property
    def _film_bank(self):
        """Every 1-DOF film's side interpolants in one LogLogBank (rows W_dir, W_rev, C_dir,
        C_rev per film), or None unless every law is a tabulated BearingCurves."""
        if not self.films or not all(hasattr(f.law, "film_curves") for f in self.films):
            return None
        from thrustdyn.bearing.interpolation import LogLogBank

        cl = np.array([float(f.law.clearance_m) for f in self.films])[:, None]
        return LogLogBank([c for f in self.films for c in f.law.film_curves]), cl

    def _film_laws(self, xf):
        """F, dF/dx, C, dC/dx of every 1-DOF film at positions xf (n_films, N).

        Tabulated laws are evaluated together (the LogLogBank gives exactly what each law's
        ``force`` and ``damping`` give, F = W_dir(x) − W_rev(cl − x), C = C_dir + C_rev);
        a position outside a table takes the per-law path, which raises.
        """
        if self._film_bank is not None:
            bank, cl = self._film_bank
            lo, hi = self._domains[:, 0:1], self._domains[:, 1:2]
            slack = 1e-12 * cl
            if (xf >= lo - slack).all() and (xf <= hi + slack).all():
                X = np.minimum(np.maximum(xf, lo), hi)
                S = np.empty((4 * len(self.films), X.shape[1]))
                S[0::4], S[1::4], S[2::4], S[3::4] = X, cl - X, X, cl - X
                y, dy = bank(S)
                return (y[0::4] - y[1::4], dy[0::4] + dy[1::4], y[2::4] + y[3::4],
                        dy[2::4] - dy[3::4])
        out = np.empty((4,) + xf.shape)
        for j, (law, _) in enumerate(self._laws):
            out[0, j], out[1, j] = law.force(xf[j])
            out[2, j], out[3, j] = law.damping(xf[j])
        return out[0], out[1], out[2], out[3]

    @cached_property
    def nonlinear_dofs(self) -> np.ndarray:
        """The free coordinates the films and cubic springs act on and depend on."""
        cols = set(np.flatnonzero(np.any(self.d != 0, axis=0)).tolist())
        for _, idx, _ in self._collar_maps:
            cols.update(idx.tolist())
        for t, _, _, _ in self._cubic:
            cols.update(np.flatnonzero(t).tolist())
        return np.array(sorted(cols), dtype=int)

    # -- films and gaps ----------------------------------------------------------------------------
    def film_positions(self, z, held: HeldState | None = None) -> np.ndarray:
        """x_j of the 1-DOF films [m], (n_films, N)."""
        held = self.held if held is None else held
        return self.sd @ z + held.film_offsets[:, None]

    @cached_property
    def _domains(self) -> np.ndarray:
        return np.array([law_domain(f.law) for f in self.films]).reshape(-1, 2)

    def gap_map(self, held: HeldState | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The 1-DOF films' margins x_j − lo_j, hi_j − x_j as one affine map G·z + g0."""
        a = (self.held if held is None else held).film_offsets
        lo, hi = self._domains[:, 0], self._domains[:, 1]
        return np.vstack([self.sd, -self.sd]), np.concatenate([a - lo, hi - a])[:, None]

    def gaps(self, z, held: HeldState | None = None) -> np.ndarray:
        """Margins to the ends of every film law's positions [m], (m, N): the 1-DOF films'
        lower then upper margins, then each collar's ``margins``."""
        held = self.held if held is None else held
        parts = []
        if self.films:
            G, g0 = self.gap_map(held)
            parts.append(G @ z + g0)
        for (B, off), c in zip(self.collar_maps(held), self.collars):
            parts.append(c.law.margins(off[:, None] + B @ z))
        return np.concatenate(parts, axis=0) if parts else np.zeros((0, z.shape[1]))

    def film_thicknesses(self, z, held: HeldState | None = None) -> np.ndarray:
        """Films [m], (k, N): the 1-DOF films' direct x_j then reverse cl_j − x_j, then each
        collar's ``films`` (pivot films of its pads)."""
        held = self.held if held is None else held
        parts = []
        if self.films:
            xf = self.film_positions(z, held)
            cl = np.array([float(f.law.clearance_m) for f in self.films])[:, None]
            parts += [xf, cl - xf]
        for (B, off), c in zip(self.collar_maps(held), self.collars):
            parts.append(c.law.films(off[:, None] + B @ z))
        return np.concatenate(parts, axis=0) if parts else np.zeros((0, z.shape[1]))


class AssembledSystem:
    """An assembly with its loads: a MechanicalSystem (solvers/system.py).

    Parameters
    ----------
    assembly : Assembly
        The elements on their coordinates.
    static_force, excitation : numpy.ndarray
        f_static, f_exc on the free coordinates [N].
    excitation_cos : numpy.ndarray, optional
        f_cos [N].
    reference_position : numpy.ndarray, optional
        Start of the static Newton [m].
    force_scale_N : float, optional
        Force level of the relative tolerances [N].
    """

    def __init__(self, assembly: Assembly, static_force, excitation=None, excitation_cos=None,
                 reference_position=None, force_scale_N: float | None = None):
        self.assembly = assembly
        n = assembly.n_dof
        self.n_dof = n
        self.mass_matrix = assembly.matrices[0]
        self.static_force = np.asarray(static_force, dtype=float).reshape(n)
        self.excitation = np.zeros(n) if excitation is None else np.asarray(excitation, float)
        if excitation_cos is not None:
            self.excitation_cos = np.asarray(excitation_cos, dtype=float)
        self.reference_position = (np.zeros(n) if reference_position is None
                                   else np.asarray(reference_position, dtype=float))
        self.force_scale_N = (max(float(np.max(np.abs(self.static_force), initial=0.0)), 1.0)
                              if force_scale_N is None else float(force_scale_N))
        self.nonlinear_dofs = assembly.nonlinear_dofs

    def internal_force(self, x, v):
        """f, ∂f/∂x, ∂f/∂v (protocol shapes; (n,) inputs give single-sample outputs)."""
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        single = x.ndim == 1
        out = self.assembly.internal_force(x.reshape(self.n_dof, -1), v.reshape(self.n_dof, -1))
        if single:
            return out[0][:, 0], out[1][:, :, 0], out[2][:, :, 0]
        return out

    def gaps(self, x):
        """Margins of every film law [m] (Assembly.gaps)."""
        x = np.asarray(x, dtype=float)
        g = self.assembly.gaps(x.reshape(self.n_dof, -1))
        return g[:, 0] if x.ndim == 1 else g

    def films(self, x):
        """Films [m] (Assembly.film_thicknesses)."""
        x = np.asarray(x, dtype=float)
        g = self.assembly.film_thicknesses(x.reshape(self.n_dof, -1))
        return g[:, 0] if x.ndim == 1 else g
