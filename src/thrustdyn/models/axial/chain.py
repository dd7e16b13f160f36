"""Axial chain: masses (shaft, housings) joined by oil films, springs, dampers and loaders.

The elements (Mass, FilmLink, SpringLink, LoaderLink) and their validation are in
chain_elements.py; the time-varying static load (the LoadControlled extension of
solvers/system.py) in chain_load.py.

Equation of motion (solvers/system.py): M·u'' + f(u, u') = f_static + f_exc·sin(ωt), where f
holds the films, springs, dampers and the loader stiffnesses; f_static holds the thrusts on the
nodes and the loader preloads P = load_N + k·(u_node − u_ref)_eq, so that each loader delivers
exactly load_N at the equilibrium (found with the loaders as constant forces, which needs every
node to reach ground through films or springs: a loader never holds a node statically).

The chain is a list of elements of the one assembly (models/assembly.py: point masses, springs,
loaders, 1-DOF films) on the masses, with the others (ground, nodes held by a rigid loader) held
at given positions and velocities: the dynamics (the DOFs), the static equilibrium (every
mass, loaders as constant forces, solved by solvers.static.solve_static) and the
load-controlled dynamics use it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.models.axial.chain_elements import (  # noqa: F401  (re-exported)
    GROUND, FilmLink, Link, LoaderLink, Mass, SpringLink, validate_chain,
)
from thrustdyn.models.axial.chain_load import (
    LoadControlledChain, film_force_jumps, film_force_kinks,
)
from thrustdyn.models.assembly import (
    Assembly, AxialFilm, CubicSpring, Loader, law_domain, point_mass, spring,
)
from thrustdyn.solvers.static import solve_static

STATIC_MAX_ITERATIONS = 60
"""Newton iterations per load step of the chain's static equilibrium."""


@dataclass(frozen=True)
class ChainEquilibrium:
    """Static equilibrium of the chain (loaders as constant forces).

    Attributes
    ----------
    node_names : tuple of str
        The masses, in order.
    displacement_m : ndarray, shape (n_masses,)
        u of every mass [m].
    film_names : tuple of str
        The FilmLinks, in order.
    film_position_m, film_force_N, film_stiffness_N_m : ndarray, shape (n_films,)
        x [m], F(x) [N] and −dF/dx [N/m] in each bearing law's own coordinate (from its
        direct pads), whatever the link's orientation.
    min_gap_m : float
        Smallest film x or cl − x [m] (inf without films).
    iterations : int
        Newton iterations of the static solver (all load steps).
    residual_N : float
        ‖f(u) − loads‖₂ at the solution [N].
    """

    node_names: tuple[str, ...]
    displacement_m: np.ndarray
    film_names: tuple[str, ...]
    film_position_m: np.ndarray
    film_force_N: np.ndarray
    film_stiffness_N_m: np.ndarray
    min_gap_m: float
    iterations: int
    residual_N: float

    def to_dataset(self):
        """The equilibrium as an xarray.Dataset (dims ``node``, ``film``)."""
        import xarray as xr

        return xr.Dataset(
            {
                "displacement": ("node", self.displacement_m, {"units": "m"}),
                "film_position": ("film", self.film_position_m, {"units": "m"}),
                "film_force": ("film", self.film_force_N, {"units": "N"}),
                "film_stiffness": ("film", self.film_stiffness_N_m, {"units": "N/m"}),
            },
            coords={"node": list(self.node_names), "film": list(self.film_names)},
            attrs={"min_gap_m": self.min_gap_m, "iterations": self.iterations,
                   "residual_N": self.residual_N},
        )

    @classmethod
    def from_dataset(cls, ds) -> "ChainEquilibrium":
        """The equilibrium a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        Parameters
        ----------
        ds : xarray.Dataset
            ChainEquilibrium.to_dataset() form.

        Returns
        -------
        ChainEquilibrium
        """
        a = ds.attrs
        return cls(node_names=tuple(str(v) for v in ds["node"].values),
                   displacement_m=np.asarray(ds["displacement"].values, dtype=float),
                   film_names=tuple(str(v) for v in ds["film"].values),
                   film_position_m=np.asarray(ds["film_position"].values, dtype=float),
                   film_force_N=np.asarray(ds["film_force"].values, dtype=float),
                   film_stiffness_N_m=np.asarray(ds["film_stiffness"].values, dtype=float),
                   min_gap_m=float(a["min_gap_m"]), iterations=int(a["iterations"]),
                   residual_N=float(a["residual_N"]))


def _loaded_face_start(statics, film_links):
    """Where the static load pushes the collar from u = 0 inside the films' dead bands
    (models/axial/dead_band.py), else None."""
    from thrustdyn.models.axial.dead_band import loaded_face_start

    return loaded_face_start(statics, film_links, np.zeros(statics.n_dof), statics.static_force)


class _ChainStatics:
    """The chain's static problem as a MechanicalSystem for solvers.static: every mass a DOF,
    ground at rest, loaders as constant forces load_N (their stiffness left out)."""

    def __init__(self, chain: "AxialChain"):
        n = len(chain.node_names)
        self.n_dof = n
        self._assembly = chain._assembly_on(chain.node_names, loader_stiffness=False,
                                            held_positions=np.zeros(n + 1))
        self.static_force = chain._node_vector(chain.thrust_N)[:n] + self._assembly.load_vector()
        self.excitation = np.zeros(n)
        self.mass_matrix = self._assembly.matrices[0]
        self.force_scale_N = max(float(np.max(np.abs(self.static_force))), 1.0)
        self._gap_map = self._assembly.gap_map()

    def internal_force(self, x, v):
        return self._assembly.internal_force(np.asarray(x, float).reshape(self.n_dof, -1),
                                             np.asarray(v, float).reshape(self.n_dof, -1))

    def gaps(self, x):
        G, g0 = self._gap_map
        return G @ np.asarray(x, float).reshape(self.n_dof, -1) + g0

    def film_positions(self, u):
        return self._assembly.film_positions(u)


@dataclass(frozen=True)
class AxialChain(LoadControlledChain):
    """An axial chain of masses and links; a MechanicalSystem (solvers/system.py).

    Parameters
    ----------
    masses : sequence of Mass
        The moving nodes.
    links : sequence of FilmLink, SpringLink or LoaderLink
        The elements joining them (chain_elements.py).
    thrust_N : dict
        Constant forces [N] (+x) on masses, by name.
    excitation_N : dict
        Amplitudes [N] of f_exc·sin(ωt) on masses, by name.
    static_tolerance_N : float
        Relative tolerance of the static equilibrium: ‖f(u) − loads‖₂ ≤ tol·max(‖loads‖₂, 1 N).

    Notes
    -----
    The DOFs are the masses not held by a rigid loader, in the order given.
    """

    masses: tuple[Mass, ...]
    links: tuple[Link, ...]
    thrust_N: dict = field(default_factory=dict)
    excitation_N: dict = field(default_factory=dict)
    static_tolerance_N: float = 1e-9

    def __post_init__(self):
        object.__setattr__(self, "masses", tuple(self.masses))
        object.__setattr__(self, "links", tuple(self.links))
        object.__setattr__(self, "thrust_N", dict(self.thrust_N))
        object.__setattr__(self, "excitation_N", dict(self.excitation_N))
        validate_chain(self.masses, self.links, self.thrust_N, self.excitation_N)


    # -- structure -----------------------------------------------------------------------
    @cached_property
    def node_names(self) -> tuple[str, ...]:
        """The masses' names, in order."""
        return tuple(m.name for m in self.masses)

    @cached_property
    def _index(self) -> dict[str, int]:
        index = {n: i for i, n in enumerate(self.node_names)}
        index[GROUND] = len(self.node_names)  # ground is the last row of the extended vector
        return index

    @cached_property
    def film_links(self) -> tuple[FilmLink, ...]:
        """The FilmLinks, in order."""
        return tuple(link for link in self.links if isinstance(link, FilmLink))

    @cached_property
    def frozen_nodes(self) -> tuple[str, ...]:
        """Masses held by a rigid loader (not DOFs of the dynamics)."""
        return tuple(
            link.node for link in self.links
            if isinstance(link, LoaderLink) and link.stiffness_N_m == math.inf
        )

    @cached_property
    def dof_names(self) -> tuple[str, ...]:
        """The DOFs: the masses not held by a rigid loader."""
        return tuple(n for n in self.node_names if n not in self.frozen_nodes)

    @cached_property
    def _dof_rows(self) -> np.ndarray:
        return np.array([self._index[n] for n in self.dof_names], dtype=int)

    @property
    def n_dof(self) -> int:
        """Number of DOFs n."""
        return len(self.dof_names)

    @cached_property
    def mass_matrix(self) -> np.ndarray:
        """M on the DOFs [kg], diagonal, shape (n, n)."""
        masses = {m.name: float(m.mass_kg) for m in self.masses}
        return np.diag([masses[n] for n in self.dof_names])

    def _node_vector(self, forces: dict) -> np.ndarray:
        vec = np.zeros(len(self.node_names) + 1)
        for key, value in forces.items():
            vec[self._index[key]] += value
        return vec

    def _elements(self, *, loader_stiffness: bool) -> tuple:
        """The chain as assembly elements (models/assembly.py): masses, springs (their
        cubic parts), loaders (their stiffness only with ``loader_stiffness``), films."""
        elements = [point_mass(m.name, m.mass_kg, m.name) for m in self.masses]
        for link in self.links:
            if isinstance(link, SpringLink):
                elements.append(spring(link.a, link.b, link.stiffness_N_m, link.damping_N_s_m,
                                       link.name))
                if link.cubic_stiffness_N_m3 > 0:
                    elements.append(CubicSpring(link.a, link.b, link.cubic_stiffness_N_m3))
            elif isinstance(link, LoaderLink):
                elements.append(Loader(link.node, link.reference, link.load_N,
                                       link.stiffness_N_m if loader_stiffness else 0.0,
                                       link.name))
            else:
                elements.append(AxialFilm(link.pads, link.collar, link.law, link.x_ref_m,
                                          link.orientation, link.name))
        return tuple(elements)

    def _assembly_on(self, free_nodes, *, loader_stiffness: bool, held_positions) -> Assembly:
        """The chain's assembly with these masses free, the others (and ground) held at
        held_positions (the extended node vector: masses, then ground)."""
        return Assembly(self.node_names, self._elements(loader_stiffness=loader_stiffness),
                        coordinates=[(n,) for n in free_nodes], held_positions=held_positions)


    # -- static equilibrium ----------------------------------------------------------------
    @cached_property
    def equilibrium(self) -> ChainEquilibrium:
        """Static equilibrium with every loader a constant force load_N.

        solvers.static.solve_static on every mass (loaders as constant forces) from u = 0,
        with the load applied by homotopy.

        Raises
        ------
        InputError
            A film is closed at u = 0 (x_ref outside the law's positions).
        FilmClosureError
            The loads exceed what the films carry before closing.
        """
        statics = _ChainStatics(self)
        n = statics.n_dof
        g0 = statics.gaps(np.zeros(n))[:, 0]
        if not np.all(g0 > 0):
            raise InputError("chain.links.x_ref_m", float(np.min(g0)), "a film is closed at u = 0")
        cl = np.array([link.law.clearance_m for link in self.film_links])
        closing = 1e-3 * float(cl.max()) if cl.size else 0.0
        try:
            sol = solve_static(statics, np.zeros(n), tol=self.static_tolerance_N,
                               max_iter=STATIC_MAX_ITERATIONS, load_homotopy=True,
                               closing_gap_m=closing)
        except ConvergenceError:
            # u = 0 inside the films' dead bands (no stiffness there): the load pushes the
            # collar onto a face; Newton from that face's band edge
            start = _loaded_face_start(statics, self.film_links)
            if start is None:
                raise
            sol = solve_static(statics, start, tol=self.static_tolerance_N,
                               max_iter=STATIC_MAX_ITERATIONS, load_homotopy=False,
                               closing_gap_m=closing)
        u = sol.x
        x = statics.film_positions(u[:, None])[:, 0]
        forces = np.array([link.law.force(np.array(xi))[0] for link, xi in zip(self.film_links, x)])
        stiff = np.array([-link.law.force(np.array(xi))[1] for link, xi in zip(self.film_links, x)])
        return ChainEquilibrium(
            node_names=self.node_names,
            displacement_m=u,
            film_names=tuple(link.name for link in self.film_links),
            film_position_m=x,
            film_force_N=forces.reshape(-1),
            film_stiffness_N_m=stiff.reshape(-1),
            min_gap_m=(float(min(np.min(x), np.min(cl - x))) if self.film_links else math.inf),
            iterations=sol.iterations,
            residual_N=float(sol.residual_N),
        )

    @cached_property
    def _frozen_ext(self) -> np.ndarray:
        """Extended node displacements of the equilibrium (ground last, at 0)."""
        u = np.zeros(len(self.node_names) + 1)
        u[:-1] = self.equilibrium.displacement_m
        return u

    @cached_property
    def _assembly(self) -> Assembly:
        """The assembly on the DOFs, held nodes at their equilibrium, loader stiffnesses in."""
        return self._assembly_on(self.dof_names, loader_stiffness=True,
                                 held_positions=self._frozen_ext)

    @cached_property
    def static_force(self) -> np.ndarray:
        """f_static on the DOFs [N]: thrusts plus loader preloads P = load + k·Δu_eq."""
        vec = self._node_vector(self.thrust_N)
        u = self._frozen_ext
        for link in self.links:
            if isinstance(link, LoaderLink) and math.isfinite(link.stiffness_N_m):
                a, b = self._index[link.node], self._index[link.reference]
                preload = link.load_N + link.stiffness_N_m * (u[a] - u[b])
                vec[a] += preload
                vec[b] -= preload
        # forces on frozen nodes and on ground are reactions: they do not enter the dynamics
        return vec[self._dof_rows]

    @cached_property
    def excitation(self) -> np.ndarray:
        """f_exc on the DOFs [N]."""
        return self._node_vector(self.excitation_N)[self._dof_rows]

    @cached_property
    def equilibrium_state(self) -> np.ndarray:
        """DOF displacements at the static equilibrium [m], shape (n_dof,)."""
        return self.equilibrium.displacement_m[self._dof_rows]

    @property
    def reference_position(self) -> np.ndarray:
        """Start of the solvers' static Newton (solvers.static): the equilibrium [m]."""
        return self.equilibrium_state

    @cached_property
    def nonlinear_dofs(self) -> np.ndarray:
        """DOFs the films and cubic springs act on and depend on (solvers/system.py): the
        collar and pads of every film link and both ends of every cubic spring; outside them
        the internal force is K·x + C·v (springs, dampers, loaders)."""
        return self._assembly.nonlinear_dofs

    @cached_property
    def force_scale_N(self) -> float:
        """Force level of the chain [N] (relative tolerances of the solvers)."""
        loads = [abs(v) for v in self.thrust_N.values()] + [abs(v) for v in self.excitation_N.values()]
        loads += [abs(link.load_N) for link in self.links if isinstance(link, LoaderLink)]
        return max(loads + [1.0])

    def _extend(self, x: np.ndarray) -> np.ndarray:
        u = np.repeat(self._frozen_ext[:, None], x.shape[1], axis=1)
        u[self._dof_rows] = x
        return u

    @cached_property
    def _gap_map(self):
        return self._assembly.gap_map()

    def internal_force(self, x, v):
        """f(x, v), ∂f/∂x, ∂f/∂v on the DOFs (the assembly of the module docstring).

        Parameters
        ----------
        x, v : array_like, shape (n_dof, N) or (n_dof,)
            Positions [m] and velocities [m/s] of the DOFs.

        Returns
        -------
        f : ndarray, shape (n_dof, N) [N]
        dfdx : ndarray, shape (n_dof, n_dof, N) [N/m]
        dfdv : ndarray, shape (n_dof, n_dof, N) [N·s/m]
            (the sample axis dropped for one-dimensional x).
        """
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        single = x.ndim == 1
        n = self.n_dof
        f, dfdx, dfdv = self._assembly.internal_force(x.reshape(n, -1), v.reshape(n, -1))
        if single:
            return f[:, 0], dfdx[:, :, 0], dfdv[:, :, 0]
        return f, dfdx, dfdv

    @cached_property
    def _film_jumps(self):
        return film_force_jumps(self._assembly, self._assembly.held)

    @property
    def force_jumps(self) -> tuple | None:
        """The jumps of f where a film's law jumps (a starved side's dry end), the held nodes at
        their equilibrium (film_force_jumps); None when no law jumps inside its domain.

        Returns
        -------
        tuple of ForceJump or None
        """
        return self._film_jumps[0] or None

    @cached_property
    def force_kinks(self) -> tuple | None:
        """The kinks of f where a film's law has one (a starved side's onset of starvation),
        the held nodes at their equilibrium (film_force_kinks); None when none.

        Returns
        -------
        tuple of ForceKink or None
        """
        return film_force_kinks(self._assembly, self._assembly.held) or None

    @property
    def undeclared_jump_films(self) -> tuple[str, ...]:
        """Films whose law's jump or kink the chain could not declare (film_force_jumps,
        film_force_kinks): () since a film between two moving masses declares its jump and its
        kinks on their relative position (ForceJump.on_surface, ForceKink.on_surface), so
        every crossing carries its saltation and puts a boundary of the Magnus steps."""
        return self._film_jumps[1]

    @property
    def films(self):
        """films(x): all films [m], shape (2·n_films, N): direct x_j, then reverse cl_j − x_j.

        A chain without oil films does not declare ``films`` (AttributeError), so that
        solvers.system.has_films treats it like any film-less system.
        """
        if not self.film_links:
            raise AttributeError("this chain has no oil-film links")
        return self._film_thicknesses

    def _film_thicknesses(self, x):
        x = np.asarray(x, dtype=float)
        single = x.ndim == 1
        xf = self.film_positions(x.reshape(self.n_dof, -1))
        cl = np.array([link.law.clearance_m for link in self.film_links])[:, None]
        g = np.concatenate([xf, cl - xf], axis=0)
        return g[:, 0] if single else g

    @cached_property
    def _domains(self) -> np.ndarray:
        return np.array([law_domain(link.law) for link in self.film_links]).reshape(-1, 2)

    def gaps(self, x):
        """Margins to the edges of each film law's positions [m], shape (2·n_films, N).

        For an analytic law these are the films x_j and cl_j − x_j (less 1e-6·cl); for a
        tabulated one (BearingCurves) the distances to the table ends, never extrapolated
        (the same rule as the one-mass model).
        """
        x = np.asarray(x, dtype=float)
        single = x.ndim == 1
        G, g0 = self._gap_map
        g = G @ x.reshape(self.n_dof, -1) + g0
        return g[:, 0] if single else g

    def film_positions(self, x):
        """Collar positions x_j [m] in each bearing law's coordinate, shape (n_films, N)."""
        x = np.asarray(x, dtype=float)
        return self._assembly.film_positions(x.reshape(self.n_dof, -1))

    def linear_matrices(self, x=None):
        """(M, K, C) at x (default: the static equilibrium)."""
        x0 = self.equilibrium_state if x is None else np.asarray(x, dtype=float)
        _, k, c = self.internal_force(x0, np.zeros_like(x0))
        return self.mass_matrix, k, c
