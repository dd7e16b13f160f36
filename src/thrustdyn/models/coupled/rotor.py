"""Coupled lateral–axial rotor: the FE rotor with axial bar DOFs, collars on 3-DOF film laws.

Node DOFs, in this order (five per node): u, v (lateral displacements [m]), θx, θy (section
rotations [rad], the lateral model's convention: θy = ∂u/∂z, θx = −∂v/∂z) and w (axial
displacement [m], +z). The lateral blocks are today's Timoshenko elements, disks, journal
supports and gyroscopics (models/lateral); the axial DOFs are two-node bar elements

    M_e = ρA L/6·[[2, 1], [1, 2]],   K_e = E A/L·[[1, −1], [−1, 1]]

(consistent mass from the mass diameters, EA from the stiffness diameters), and each disk adds
its mass on w. ``axial_shaft="rigid"`` ties every node's w to one axial DOF (the paper's lumped
shaft: the rotor mass, exactly).

Housings (the axial chain's masses, models/axial/chain.py: Mass, SpringLink, LoaderLink) are
extra axial DOFs. Collar j (bearing law L_j, a CollarFilmLaw in its own frame) at rotor node
n_j with its pads on node p_j (a housing or ground) sees, with orientation s_j = ±1 (+1 when
the direct pads push the collar towards +z, as FilmLink.orientation):

    x_j = x_ref,j + s_j·(w_nj − w_pj),   a_j = s_j·(θx_nj, θy_nj)

(the housings do not tilt). In the bearing frame z_loc = s·z, so a face point's displacement
w + θx·Y − θy·X becomes s·(...): a = s·θ. The film's generalised forces Q_j = (F, M_x, M_y)
act on the DOFs as B_jᵀ·Q_j (virtual work), B_j = ∂q_j/∂z. Equation of motion

    M z'' + (C + Ω G) z' + K z − Σ_j B_jᵀ Q_j(x_ref,j + B_j z, B_j z') = f_static + f_exc sin ωt.

Static load: loaders deliver their load_N at the equilibrium (found with loaders as constant
forces); a rigid loader's housing is then held at its equilibrium position and is not a DOF
(the axial chain's rule, so the one-mass "loader" mode is a rigid loader on bearing #1's
housing). Journal bearings are today's linear supports; gravity is not modelled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from thrustdyn.bearing.collar_law import CollarLaw
from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError, ThrustdynError
from thrustdyn.models.axial.chain import GROUND, LoaderLink, Mass, SpringLink
from thrustdyn.models.lateral.beam import section_properties
from thrustdyn.models.lateral.rotor import Rotor

DOFS_PER_NODE = 5
DOF_NAMES = ("u", "v", "theta_x", "theta_y", "w")
AXIAL_SHAFT = ("bar", "rigid")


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


@dataclass(frozen=True)
class CollarAttachment:
    """A thrust collar at a rotor node on its 3-DOF film law.

    law: a CollarLaw (bearing/collar_law.py, e.g. CollarFilmLaw); orientation s = ±1; x_ref_m: collar position at
    z = 0 (default: the law's zero-force position); pads: the housing node ("ground" or a
    mass name); face_radii_m: inner and outer radius of the collar face [m] (probe checks).

    Attributes
    ----------
    name : str
        Bearing name.
    node : int
        Rotor node of the collar.
    law : CollarLaw
        The collar's film law (the protocol of bearing/collar_law.py).
    orientation : int
        s = ±1.
    x_ref_m : float or None
        Collar position at z = 0 [m].
    pads : str
        Housing node of the pads.
    face_radii_m : tuple of float or None
        Inner and outer radius of the collar face [m].
    """

    name: str
    node: int
    law: CollarLaw
    orientation: int = 1
    x_ref_m: float | None = None
    pads: str = GROUND
    face_radii_m: tuple[float, float] | None = None


@dataclass(frozen=True)
class CoupledRotor:
    """The coupled rotor (module docstring): a MechanicalSystem on its DOFs.

    Parameters
    ----------
    rotor : Rotor
        Lateral FE rotor with journals and disks (no tilt springs at collar nodes: the collar
        laws carry the tilting stiffness).
    collars : tuple of CollarAttachment
    masses, links : the axial chain's housings (Mass) and SpringLink / LoaderLink elements.
    speed_rpm : float
        Spin speed Ω of the gyroscopic term (the collar laws were computed at their own speed).
    axial_shaft : "bar" or "rigid"
    excitation_N : ndarray or None
        f_exc on the DOFs (see excitation_vector).
    excitation_cos_N : ndarray or None
        f_cos of the cosine excitation f_cos·cos(ωt) on the DOFs (unbalance_vectors).
    """

    rotor: Rotor
    collars: tuple
    masses: tuple = ()
    links: tuple = ()
    speed_rpm: float = 0.0
    axial_shaft: str = "bar"
    thrust_N: dict = field(default_factory=dict)
    excitation_N: np.ndarray | None = None
    excitation_cos_N: np.ndarray | None = None
    static_tolerance_N: float = 1e-8

    def __post_init__(self):
        object.__setattr__(self, "collars", tuple(self.collars))
        object.__setattr__(self, "masses", tuple(self.masses))
        object.__setattr__(self, "links", tuple(self.links))
        if self.axial_shaft not in AXIAL_SHAFT:
            raise InputError("axial_shaft", self.axial_shaft, f"must be one of {AXIAL_SHAFT}")
        if not (np.isfinite(self.speed_rpm) and self.speed_rpm >= 0):
            raise InputError("speed_rpm", self.speed_rpm, "must be finite and >= 0")
        if not self.collars:
            raise InputError("collars", (), "at least one collar is needed")
        names = {m.name for m in self.masses}
        nodes = [c.node for c in self.collars]
        for c in self.collars:
            if not 0 <= c.node < self.rotor.n_nodes:
                raise InputError(f"collars[{c.name}].node", c.node,
                                 f"outside the rotor (nodes 0..{self.rotor.n_nodes - 1})")
            if c.orientation not in (1, -1):
                raise InputError(f"collars[{c.name}].orientation", c.orientation, "must be ±1")
            if c.pads != GROUND and c.pads not in names:
                raise InputError(f"collars[{c.name}].pads", c.pads, "not a housing mass")
        if len(set(nodes)) != len(nodes):
            raise InputError("collars.node", nodes, "one collar per node")
        for t in self.rotor.tilt_springs:
            if t.node in nodes:
                raise InputError("rotor.tilt_springs", t.node, "a collar node already gets its "
                                 "tilting stiffness from the collar law")
        for link in self.links:
            if not isinstance(link, (SpringLink, LoaderLink)):
                raise InputError("links", type(link).__name__, "SpringLink or LoaderLink only")
            for end in ((link.a, link.b) if isinstance(link, SpringLink)
                        else (link.node, link.reference)):
                if end != GROUND and end not in names:
                    raise InputError(f"links[{link.name}]", end, "not a housing mass or ground")
        for key in self.thrust_N:
            if key not in names and not (isinstance(key, int) and 0 <= key < self.rotor.n_nodes):
                raise InputError("thrust_N", key, "a housing name or a rotor node index")

    # -- structure ------------------------------------------------------------------------
    @cached_property
    def _frozen(self) -> tuple[str, ...]:
        return tuple(l.node for l in self.links
                     if isinstance(l, LoaderLink) and math.isinf(l.stiffness_N_m))

    @cached_property
    def housing_names(self) -> tuple[str, ...]:
        """Housing DOFs (masses not held by a rigid loader), after the rotor DOFs."""
        return tuple(m.name for m in self.masses if m.name not in self._frozen)

    @cached_property
    def _transform(self) -> np.ndarray:
        """T: physical rotor DOFs (5 per node) from the rotor's independent DOFs."""
        n = self.rotor.n_nodes
        if self.axial_shaft == "bar":
            return np.eye(DOFS_PER_NODE * n)
        T = np.zeros((DOFS_PER_NODE * n, 4 * n + 1))
        for i in range(n):
            for k in range(4):
                T[5 * i + k, 4 * i + k] = 1.0
            T[5 * i + 4, 4 * n] = 1.0
        return T

    @property
    def n_rotor_dof(self) -> int:
        return self._transform.shape[1]

    @property
    def n_dof(self) -> int:
        return self.n_rotor_dof + len(self.housing_names)

    def node_dof(self, node: int, dof: str) -> int:
        """Index of one rotor node DOF ('u', 'v', 'theta_x', 'theta_y', 'w') in the state."""
        row = DOFS_PER_NODE * int(node) + DOF_NAMES.index(dof)
        cols = np.flatnonzero(self._transform[row])
        return int(cols[0])

    def housing_dof(self, name: str) -> int:
        return self.n_rotor_dof + self.housing_names.index(name)

    @cached_property
    def axial_dofs(self) -> np.ndarray:
        """Indices of the axial DOFs (rotor w and housings)."""
        w = sorted({self.node_dof(i, "w") for i in range(self.rotor.n_nodes)})
        return np.array(w + [self.housing_dof(h) for h in self.housing_names], dtype=int)

    @cached_property
    def lateral_dofs(self) -> np.ndarray:
        return np.setdiff1d(np.arange(self.n_dof), self.axial_dofs)

    # -- linear matrices ------------------------------------------------------------------
    @cached_property
    def _physical_matrices(self):
        """(M, K, C, G) on the 5-DOF-per-node rotor (lateral blocks + bars)."""
        r = self.rotor
        n = r.n_nodes
        N = DOFS_PER_NODE * n
        lat = np.array([5 * i + k for i in range(n) for k in range(4)])
        M, K, C, G = (np.zeros((N, N)) for _ in range(4))
        M[np.ix_(lat, lat)] = r.mass_matrix
        K[np.ix_(lat, lat)] = r.stiffness_matrix
        C[np.ix_(lat, lat)] = r.damping_matrix
        G[np.ix_(lat, lat)] = r.gyroscopic_matrix
        mat = r.material
        for i, e in enumerate(r.elements):
            a_m = section_properties(e.outer_diameter_m, e.inner_diameter_m)[0]
            a_k = section_properties(e.stiff_outer, e.stiff_inner)[0]
            me, ke = bar_element_matrices(e.length_m, a_m, a_k, mat.young_Pa, mat.density_kg_m3)
            idx = np.array([5 * i + 4, 5 * (i + 1) + 4])
            M[np.ix_(idx, idx)] += me
            K[np.ix_(idx, idx)] += ke
        for d in r.disks:
            M[5 * d.node + 4, 5 * d.node + 4] += d.mass_kg
        return M, K, C, G

    @cached_property
    def _linear(self):
        """(M, K, C, G) on the DOFs (rotor through T, housings, springs and loader springs)."""
        T = self._transform
        nr, n = self.n_rotor_dof, self.n_dof
        out = []
        for A in self._physical_matrices:
            B = np.zeros((n, n))
            B[:nr, :nr] = T.T @ A @ T
            out.append(B)
        M, K, C, G = out
        masses = {m.name: m.mass_kg for m in self.masses}
        for h in self.housing_names:
            j = self.housing_dof(h)
            M[j, j] = masses[h]
        for link in self.links:
            if isinstance(link, SpringLink):
                ends, pairs = (link.a, link.b), ((K, link.stiffness_N_m), (C, link.damping_N_s_m))
            elif math.isfinite(link.stiffness_N_m):
                ends, pairs = (link.node, link.reference), ((K, link.stiffness_N_m),)
            else:
                continue
            idx = [self.housing_dof(e) if e in self.housing_names else None for e in ends]
            for mat, value in pairs:
                for i, si in zip(idx, (1, -1)):
                    for j, sj in zip(idx, (1, -1)):
                        if i is not None and j is not None:
                            mat[i, j] += si * sj * value
        return M, K, C, G

    @property
    def mass_matrix(self) -> np.ndarray:
        return self._linear[0]

    @property
    def stiffness_matrix(self) -> np.ndarray:
        """Structure only (shaft, journals, springs), without the films [N/m ...]."""
        return self._linear[1]

    @property
    def damping_matrix(self) -> np.ndarray:
        return self._linear[2]

    @property
    def gyroscopic_matrix(self) -> np.ndarray:
        """G per unit spin speed (the term is Ω·G·z')."""
        return self._linear[3]

    @property
    def speed_rad_s(self) -> float:
        return self.speed_rpm * 2.0 * math.pi / 60.0

    # -- collars ---------------------------------------------------------------------------
    def _collar_map(self, j: int, frozen_positions: dict) -> tuple[np.ndarray, np.ndarray]:
        """(B_j (3, n_dof), offset (3,)): q_j = offset + B_j z."""
        c = self.collars[j]
        s = float(c.orientation)
        B = np.zeros((3, self.n_dof))
        B[0, self.node_dof(c.node, "w")] += s
        B[1, self.node_dof(c.node, "theta_x")] += s
        B[2, self.node_dof(c.node, "theta_y")] += s
        x_ref = c.law.zero_force_position() if c.x_ref_m is None else float(c.x_ref_m)
        offset = np.array([x_ref, 0.0, 0.0])
        if c.pads in self.housing_names:
            B[0, self.housing_dof(c.pads)] -= s
        elif c.pads != GROUND:
            offset[0] -= s * frozen_positions[c.pads]
        return B, offset

    def _collar_maps(self, frozen_positions: dict):
        return [self._collar_map(j, frozen_positions) for j in range(len(self.collars))]

    @cached_property
    def collar_maps(self):
        """Per collar (B_j, offset_j) at the static equilibrium (rigid loaders held there)."""
        return self._collar_maps(self.equilibrium[1])

    def _film_forces(self, maps, laws, z, zd):
        n, S = z.shape
        f = np.zeros((n, S))
        dfdz = np.zeros((n, n, S))
        dfdv = np.zeros((n, n, S))
        for (B, off), law in zip(maps, laws):
            q = off[:, None] + B @ z
            qd = B @ zd
            Q, J, D = law.generalised_forces(q, qd)
            idx = np.flatnonzero(np.any(B != 0, axis=0))
            Bs = B[:, idx]
            f[idx] -= Bs.T @ Q
            dfdz[np.ix_(idx, idx)] -= np.einsum("ai,abs,bj->ijs", Bs, J, Bs)
            dfdv[np.ix_(idx, idx)] -= np.einsum("ai,abs,bj->ijs", Bs, D, Bs)
        return f, dfdz, dfdv

    @property
    def laws(self) -> tuple:
        return tuple(c.law for c in self.collars)

    # -- static equilibrium ------------------------------------------------------------------
    @cached_property
    def equilibrium(self):
        """(z_eq on the DOFs, rigid-loader housing positions {name: m}) by Newton + homotopy."""
        return _static_equilibrium(self)

    @property
    def equilibrium_state(self) -> np.ndarray:
        return self.equilibrium[0]

    @property
    def reference_position(self) -> np.ndarray:
        return self.equilibrium_state

    @cached_property
    def static_force(self) -> np.ndarray:
        """Thrusts and loader loads on the DOFs [N] (rigid loaders' loads are reactions)."""
        f = np.zeros(self.n_dof)
        for key, value in self.thrust_N.items():
            f[self.node_dof(key, "w") if isinstance(key, int) else self.housing_dof(key)] += value
        z_eq, _ = self.equilibrium
        for link in self.links:
            if isinstance(link, LoaderLink) and math.isfinite(link.stiffness_N_m):
                for end, sign in ((link.node, 1.0), (link.reference, -1.0)):
                    if end in self.housing_names:
                        f[self.housing_dof(end)] += sign * link.load_N
                # preload of a stiff loader: it delivers load_N at the equilibrium
                if link.stiffness_N_m > 0:
                    d = self._link_extension(link, z_eq)
                    for end, sign in ((link.node, 1.0), (link.reference, -1.0)):
                        if end in self.housing_names:
                            f[self.housing_dof(end)] += sign * link.stiffness_N_m * d
        return f

    def _link_extension(self, link, z):
        def pos(name):
            return z[self.housing_dof(name)] if name in self.housing_names else 0.0
        return pos(link.node) - pos(link.reference)

    @property
    def excitation(self) -> np.ndarray:
        if self.excitation_N is None:
            return np.zeros(self.n_dof)
        e = np.asarray(self.excitation_N, dtype=float)
        if e.shape != (self.n_dof,):
            raise InputError("excitation_N", e.shape, f"must have shape ({self.n_dof},)")
        return e

    @property
    def excitation_cos(self) -> np.ndarray:
        """f_cos on the DOFs [N] (zeros without one)."""
        if self.excitation_cos_N is None:
            return np.zeros(self.n_dof)
        e = np.asarray(self.excitation_cos_N, dtype=float)
        if e.shape != (self.n_dof,):
            raise InputError("excitation_cos_N", e.shape, f"must have shape ({self.n_dof},)")
        return e

    @cached_property
    def nonlinear_dofs(self) -> np.ndarray:
        """DOFs the collar films act on and depend on: each collar's w, θx, θy and the housing
        its pads sit on."""
        cols = set()
        for B, _ in self.collar_maps:
            cols.update(np.flatnonzero(np.any(B != 0, axis=0)).tolist())
        return np.array(sorted(cols), dtype=int)

    @cached_property
    def force_scale_N(self) -> float:
        loads = [abs(v) for v in self.thrust_N.values()]
        loads += [abs(l.load_N) for l in self.links if isinstance(l, LoaderLink)]
        loads.append(float(np.max(np.abs(self.excitation))) if self.n_dof else 0.0)
        loads.append(float(np.max(np.abs(self.excitation_cos))) if self.n_dof else 0.0)
        return max(loads + [1.0])

    # -- MechanicalSystem -------------------------------------------------------------------
    def internal_force(self, x, v):
        """f = K z + (C + ΩG) z' − Σ B_jᵀ Q_j and its Jacobians (protocol shapes)."""
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        single = x.ndim == 1
        z, zd = x.reshape(self.n_dof, -1), v.reshape(self.n_dof, -1)
        _, K, C, G = self._linear
        Cs = C + self.speed_rad_s * G
        f, dfdz, dfdv = self._film_forces(self.collar_maps, self.laws, z, zd)
        f += K @ z + Cs @ zd
        dfdz += K[:, :, None]
        dfdv += Cs[:, :, None]
        if single:
            return f[:, 0], dfdz[:, :, 0], dfdv[:, :, 0]
        return f, dfdz, dfdv

    def gaps(self, x):
        """Margins of every pad of every collar to its side table [m]."""
        x = np.asarray(x, dtype=float)
        single = x.ndim == 1
        z = x.reshape(self.n_dof, -1)
        g = np.concatenate([law.margins(off[:, None] + B @ z)
                            for (B, off), law in zip(self.collar_maps, self.laws)], axis=0)
        return g[:, 0] if single else g

    def films(self, x):
        """Pivot films of every pad of every collar [m]."""
        x = np.asarray(x, dtype=float)
        single = x.ndim == 1
        z = x.reshape(self.n_dof, -1)
        g = np.concatenate([law.films(off[:, None] + B @ z)
                            for (B, off), law in zip(self.collar_maps, self.laws)], axis=0)
        return g[:, 0] if single else g

    def linear_matrices(self, x=None, speed_rpm: float | None = None):
        """(M, K, C) linearised at x (default the equilibrium); C includes Ω·G."""
        x0 = self.equilibrium_state if x is None else np.asarray(x, dtype=float)
        _, k, c = self.internal_force(x0, np.zeros_like(x0))
        if speed_rpm is not None:
            c = c + (speed_rpm - self.speed_rpm) * 2 * math.pi / 60 * self.gyroscopic_matrix
        return self.mass_matrix, k, c

    def collar_pose(self, j: int, x) -> np.ndarray:
        """(x_j, a_x, a_y) of collar j in its bearing frame at states x (n_dof, N) or (n_dof,)."""
        B, off = self.collar_maps[j]
        x = np.asarray(x)
        return (off if x.ndim == 1 else off[:, None]) + B @ x

    def with_changes(self, **changes) -> "CoupledRotor":
        from dataclasses import replace

        return replace(self, **changes)


def excitation_vector(system: CoupledRotor, kind: str, node: int, amplitude_N: float):
    """f_exc on the DOFs: 'axial' (w), 'lateral_x' (u) or 'lateral_y' (v) at a node [N].

    Parameters
    ----------
    system : CoupledRotor
        The coupled rotor.
    kind : str
        'axial', 'lateral_x' or 'lateral_y'.
    node : int
        Rotor node.
    amplitude_N : float
        Force amplitude [N], finite.

    Returns
    -------
    numpy.ndarray
        f_exc, shape (n_dof,) [N].
    """
    dof = {"axial": "w", "lateral_x": "u", "lateral_y": "v"}.get(kind)
    if dof is None:
        raise InputError("kind", kind, "must be 'axial', 'lateral_x' or 'lateral_y'")
    if not np.isfinite(amplitude_N):
        raise InputError("amplitude_N", amplitude_N, "must be finite")
    e = np.zeros(system.n_dof)
    e[system.node_dof(node, dof)] = amplitude_N
    return e


def unbalance_vectors(system: CoupledRotor, node: int, unbalance_kg_m: float,
                      speed_rpm: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(f_exc, f_cos) of an unbalance m·e at a node spinning forward at Ω [N].

    The centrifugal force m·e·Ω²·(cos Ωt, sin Ωt) on (u, v): f_cos on u, f_exc (the sine
    vector) on v, both of amplitude m·e·Ω², Ω = speed_rpm (default the system's speed) in
    rad/s. With the excitation frequency ω = Ω it is the unbalance response at that speed; a
    sweep in ω with these vectors is a forward-rotating force of that fixed amplitude.

    Parameters
    ----------
    system : CoupledRotor
        The rotor.
    node : int
        Node of the unbalance.
    unbalance_kg_m : float
        Unbalance m·e [kg·m], >= 0.
    speed_rpm : float, optional
        Spin speed [rpm] (None: the system's).

    Returns
    -------
    tuple of numpy.ndarray
        (f_exc, f_cos) on the system's DOFs [N].
    """
    if not (np.isfinite(unbalance_kg_m) and unbalance_kg_m >= 0):
        raise InputError("unbalance_kg_m", unbalance_kg_m, "must be finite and >= 0")
    speed = system.speed_rpm if speed_rpm is None else float(speed_rpm)
    if not (np.isfinite(speed) and speed >= 0):
        raise InputError("speed_rpm", speed_rpm, "must be finite and >= 0")
    if not 0 <= int(node) < system.rotor.n_nodes:
        raise InputError("node", node, f"outside the rotor (0..{system.rotor.n_nodes - 1})")
    force = unbalance_kg_m * (speed * 2.0 * math.pi / 60.0) ** 2
    f_sin, f_cos = np.zeros(system.n_dof), np.zeros(system.n_dof)
    f_cos[system.node_dof(node, "u")] = force
    f_sin[system.node_dof(node, "v")] = force
    return f_sin, f_cos


def _static_equilibrium(system: CoupledRotor, max_iterations: int = 60):
    """Newton on every DOF (rigid-loader housings included, as constant-force DOFs) with a load
    homotopy λ: 0 → 1; then the rigid-loader housings are held."""
    # An auxiliary system where every housing is a DOF and every loader a constant force
    free = CoupledRotor(
        rotor=system.rotor, collars=system.collars, masses=system.masses,
        links=tuple(LoaderLink(l.name, l.node, l.load_N, 0.0, l.reference)
                    if isinstance(l, LoaderLink) else l for l in system.links),
        speed_rpm=system.speed_rpm, axial_shaft=system.axial_shaft, thrust_N=system.thrust_N)
    n = free.n_dof
    _, K, _, _ = free._linear
    maps = free._collar_maps({})
    laws = free.laws
    loads = np.zeros(n)
    for key, value in free.thrust_N.items():
        loads[free.node_dof(key, "w") if isinstance(key, int) else free.housing_dof(key)] += value
    for link in free.links:
        if isinstance(link, LoaderLink):
            for end, sign in ((link.node, 1.0), (link.reference, -1.0)):
                if end in free.housing_names:
                    loads[free.housing_dof(end)] += sign * link.load_N
    scale = max(float(np.max(np.abs(loads))), 1.0)
    tol = system.static_tolerance_N * max(scale, 1e3)

    def residual(z):
        f, J, _ = free._film_forces(maps, laws, z[:, None], np.zeros((n, 1)))
        return f[:, 0] + K @ z, J[:, :, 0] + K

    def feasible(z):
        try:
            for (B, off), law in zip(maps, laws):
                if np.any(law.margins((off + B @ z)[:, None]) <= 0):
                    return False
        except ThrustdynError:
            return False
        return True

    def newton(z, lam):
        r, J = residual(z)
        r = r - lam * loads
        norm = np.max(np.abs(r))
        for it in range(max_iterations):
            if norm <= tol:
                return z, norm
            step = np.linalg.solve(J, -r)
            t = 1.0
            while t > 1e-10:
                trial = z + t * step
                if feasible(trial):
                    r_t, J_t = residual(trial)
                    r_t = r_t - lam * loads
                    n_t = np.max(np.abs(r_t))
                    if n_t < norm or n_t <= tol:
                        break
                t *= 0.5
            else:
                return None, norm
            z, r, J, norm = trial, r_t, J_t, n_t
        return (z if norm <= tol else None), norm

    z = np.zeros(n)
    if not feasible(z):
        raise InputError("collars.x_ref_m", None, "a pad is outside its table at z = 0")
    lam, dlam, norm = 0.0, 1.0, 0.0
    while lam < 1.0:
        target = min(1.0, lam + dlam)
        z_new, norm = newton(z, target)
        if z_new is None:
            dlam *= 0.25
            if dlam < 1e-7:
                raise FilmClosureError("static load", float(scale), float(lam * scale),
                                       detail="the collar films cannot carry the static loads")
            continue
        z, lam = z_new, target
        dlam = min(1.0, 2.0 * dlam)
    frozen = {name: float(z[free.housing_dof(name)]) for name in system._frozen}
    keep = [i for i in range(free.n_rotor_dof)] + [free.housing_dof(h) for h in
                                                   system.housing_names]
    z_eq = z[keep]
    if not np.all(np.isfinite(z_eq)):
        raise ConvergenceError("coupled static equilibrium", norm, tol, max_iterations)
    return z_eq, frozen
