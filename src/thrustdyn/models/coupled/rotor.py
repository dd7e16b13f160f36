"""Coupled lateral–axial rotor: the FE rotor with axial bar DOFs, collars on 3-DOF film laws.

Node DOFs, in this order (five per node): u, v (lateral displacements [m]), θx, θy (section
rotations [rad], the lateral model's convention: θy = ∂u/∂z, θx = −∂v/∂z) and w (axial
displacement [m], +z). The rotor is one list of elements of the one assembly
(models/assembly.py): the lateral rotor's own (``Rotor.assembly_elements``: Timoshenko
elements, disks, journal supports, tilt springs, gyroscopics) with its axial DOFs, two-node
bar elements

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
housing); the equilibrium is solvers.static.solve_static with its load homotopy. Journal
bearings are today's linear supports; gravity is not modelled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from thrustdyn.bearing.collar_law import CollarLaw
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.models.assembly import (
    AssembledSystem, Assembly, CollarFilm, Loader, point_mass, spring,
)
from thrustdyn.models.axial.chain import GROUND, LoaderLink, SpringLink
from thrustdyn.models.lateral.rotor import AXIAL_DOF_NAMES, Rotor, node_dof_name
from thrustdyn.solvers.static import solve_static
from thrustdyn.units import rpm_to_rad_s

DOF_NAMES = AXIAL_DOF_NAMES
DOFS_PER_NODE = len(DOF_NAMES)
STATIC_MAX_ITERATIONS = 60
"""Newton iterations per load step of the coupled rotor's static equilibrium."""
AXIAL_SHAFT = ("bar", "rigid")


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
    thrust_N : dict
        Constant forces [N] (+x), by housing name or rotor node index.
    static_tolerance_N : float
        Relative tolerance of the static equilibrium, as the axial chain's
        (:class:`thrustdyn.models.axial.chain.AxialChain`).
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
    def _physical_dofs(self) -> tuple[str, ...]:
        """The assembly's physical DOFs: 5 per rotor node, then every housing mass."""
        rotor = tuple(node_dof_name(i, d) for i in range(self.rotor.n_nodes) for d in DOF_NAMES)
        return rotor + tuple(m.name for m in self.masses)

    def _coordinates(self, housings) -> list[tuple[str, ...]]:
        """The free coordinates: the rotor's (one per DOF, or the lateral four of every node
        and one rigid w tying them), then these housings."""
        n = self.rotor.n_nodes
        if self.axial_shaft == "bar":
            rotor = [(node_dof_name(i, d),) for i in range(n) for d in DOF_NAMES]
        else:
            rotor = [(node_dof_name(i, d),) for i in range(n) for d in DOF_NAMES[:4]]
            rotor.append(tuple(node_dof_name(i, "w") for i in range(n)))
        return rotor + [(h,) for h in housings]

    def _elements(self, *, loaders_as_forces: bool = False) -> tuple:
        """The rotor's elements (Rotor.assembly_elements with the axial DOFs), the housings'
        masses, springs and loaders, and the collars' 3-DOF films."""
        elements = list(self.rotor.assembly_elements(axial=True))
        elements += [point_mass(m.name, m.mass_kg, m.name) for m in self.masses]
        for link in self.links:
            if isinstance(link, SpringLink):
                elements.append(spring(link.a, link.b, link.stiffness_N_m, link.damping_N_s_m,
                                       link.name))
            else:
                elements.append(Loader(link.node, link.reference, link.load_N,
                                       0.0 if loaders_as_forces else link.stiffness_N_m,
                                       link.name))
        for c in self.collars:
            x_ref = c.law.zero_force_position() if c.x_ref_m is None else float(c.x_ref_m)
            elements.append(CollarFilm(node_dof_name(c.node, "w"),
                                       node_dof_name(c.node, "theta_x"),
                                       node_dof_name(c.node, "theta_y"), c.pads, c.law, x_ref,
                                       c.orientation, c.name))
        return tuple(elements)

    @cached_property
    def _assembly(self) -> Assembly:
        """The elements on the DOFs (rigid-loader housings held: at the origin by default, at
        their equilibrium in ``_held``)."""
        return Assembly(self._physical_dofs, self._elements(),
                        self._coordinates(self.housing_names), speed_rad_s=self.speed_rad_s)

    @cached_property
    def _held(self):
        """The held state of the dynamics: rigid-loader housings at their equilibrium."""
        assembly = self._assembly
        h = np.zeros(len(assembly.dof_names))
        for name, position in self.equilibrium[1].items():
            h[assembly.index[name]] = position
        return assembly.held_state(h)

    @property
    def n_rotor_dof(self) -> int:
        """Number of rotor coordinates (5 per node, or 4 per node + 1 for a rigid shaft)."""
        n = self.rotor.n_nodes
        return DOFS_PER_NODE * n if self.axial_shaft == "bar" else 4 * n + 1

    @property
    def n_dof(self) -> int:
        return self.n_rotor_dof + len(self.housing_names)

    def node_dof(self, node: int, dof: str) -> int:
        """Index of one rotor node DOF ('u', 'v', 'theta_x', 'theta_y', 'w') in the state."""
        T = self._assembly.T
        cols = np.flatnonzero(T[self._assembly.index[node_dof_name(node, dof)]])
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
        n = DOFS_PER_NODE * self.rotor.n_nodes
        return tuple(A[:n, :n] for A in self._assembly.physical_matrices)

    @property
    def _linear(self):
        """(M, K, C, G) on the DOFs (rotor, housings, springs and loader springs)."""
        return self._assembly.matrices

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
        """Ω [rad/s]."""
        return rpm_to_rad_s(self.speed_rpm)

    # -- collars ---------------------------------------------------------------------------
    @cached_property
    def collar_maps(self):
        """Per collar (B_j, offset_j) at the static equilibrium (rigid loaders held there):
        q_j = offset_j + B_j z."""
        return self._assembly.collar_maps(self._held)

    @property
    def laws(self) -> tuple:
        return tuple(c.law for c in self.collars)

    # -- static equilibrium ------------------------------------------------------------------
    @cached_property
    def equilibrium(self):
        """(z_eq on the DOFs, rigid-loader housing positions {name: m}).

        solvers.static.solve_static with the load homotopy on every DOF, every housing free
        and every loader a constant force load_N; then the rigid-loader housings are held.
        """
        return _static_equilibrium(self)

    @property
    def equilibrium_state(self) -> np.ndarray:
        return self.equilibrium[0]

    @property
    def reference_position(self) -> np.ndarray:
        return self.equilibrium_state

    def _thrust_vector(self, assembly: Assembly) -> np.ndarray:
        """The thrusts on an assembly's coordinates [N] (on a rotor node's w or a housing)."""
        p = np.zeros(len(assembly.dof_names))
        for key, value in self.thrust_N.items():
            p[assembly.index[node_dof_name(key, "w") if isinstance(key, int) else key]] += value
        return assembly.T.T @ p

    @cached_property
    def static_force(self) -> np.ndarray:
        """Thrusts and loader loads on the DOFs [N] (rigid loaders' loads are reactions),
        with each stiff loader's preload k·Δu_eq so that it delivers load_N at the
        equilibrium."""
        assembly = self._assembly
        f = self._thrust_vector(assembly) + assembly.load_vector()
        u = assembly.T @ self.equilibrium[0] + self._held.positions
        for link in self.links:
            if isinstance(link, LoaderLink) and 0 < link.stiffness_N_m < math.inf:
                p = np.zeros(len(assembly.dof_names))
                d = u[assembly.index[link.node]] - u[assembly.index[link.reference]]
                p[assembly.index[link.node]] += link.stiffness_N_m * d
                p[assembly.index[link.reference]] -= link.stiffness_N_m * d
                f += assembly.T.T @ p
        return f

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
        return self._assembly.nonlinear_dofs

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
        f, dfdz, dfdv = self._assembly.internal_force(x.reshape(self.n_dof, -1),
                                                      v.reshape(self.n_dof, -1), self._held)
        if single:
            return f[:, 0], dfdz[:, :, 0], dfdv[:, :, 0]
        return f, dfdz, dfdv

    def gaps(self, x):
        """Margins of every pad of every collar to its side table [m]."""
        x = np.asarray(x, dtype=float)
        g = self._assembly.gaps(x.reshape(self.n_dof, -1), self._held)
        return g[:, 0] if x.ndim == 1 else g

    def films(self, x):
        """Pivot films of every pad of every collar [m]."""
        x = np.asarray(x, dtype=float)
        g = self._assembly.film_thicknesses(x.reshape(self.n_dof, -1), self._held)
        return g[:, 0] if x.ndim == 1 else g

    def linear_matrices(self, x=None, speed_rpm: float | None = None):
        """(M, K, C) linearised at x (default the equilibrium); C includes Ω·G."""
        x0 = self.equilibrium_state if x is None else np.asarray(x, dtype=float)
        _, k, c = self.internal_force(x0, np.zeros_like(x0))
        if speed_rpm is not None:
            c = c + rpm_to_rad_s(speed_rpm - self.speed_rpm) * self.gyroscopic_matrix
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
    force = unbalance_kg_m * rpm_to_rad_s(speed) ** 2
    f_sin, f_cos = np.zeros(system.n_dof), np.zeros(system.n_dof)
    f_cos[system.node_dof(node, "u")] = force
    f_sin[system.node_dof(node, "v")] = force
    return f_sin, f_cos


def _static_equilibrium(system: CoupledRotor):
    """solvers.static.solve_static on every DOF (rigid-loader housings included, loaders as
    constant forces) with the load homotopy; then the rigid-loader housings are held."""
    every = [m.name for m in system.masses]
    assembly = Assembly(system._physical_dofs, system._elements(loaders_as_forces=True),
                        system._coordinates(every), speed_rad_s=system.speed_rad_s)
    loads = system._thrust_vector(assembly) + assembly.load_vector()
    scale = max(float(np.max(np.abs(loads))), 1.0)
    statics = AssembledSystem(assembly, loads, force_scale_N=max(scale, 1e3))
    n = statics.n_dof
    if not np.all(statics.gaps(np.zeros(n)) > 0):
        raise InputError("collars.x_ref_m", None, "a pad is outside its table at z = 0")
    try:
        z = solve_static(statics, np.zeros(n), tol=system.static_tolerance_N,
                         max_iter=STATIC_MAX_ITERATIONS, load_homotopy=True,
                         closing_gap_m=math.inf).x
    except FilmClosureError as error:
        raise FilmClosureError("static load", scale, None,
                               detail="the collar films cannot carry the static loads: "
                               f"{error}") from None
    n_rotor = system.n_rotor_dof
    frozen = {name: float(z[n_rotor + every.index(name)]) for name in system._frozen}
    keep = list(range(n_rotor)) + [n_rotor + every.index(h) for h in system.housing_names]
    return z[keep], frozen
