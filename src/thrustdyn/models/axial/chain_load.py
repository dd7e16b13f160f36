"""The load-controlled extension of the axial chain (LoadControlledSystem, solvers/system.py).

The static load L scales every thrust and every loader load of the chain together (their
pattern per unit load: ``_load_pattern``), so that

    f_static(L) = f0 + L·f1,

f0 holding the loader stiffnesses' offsets k·Δu_eq at the chain's own equilibrium. A node held
by a rigid loader moves with L: its position u_f(L) is tabulated over loads (the static
equilibria of the chain at 65 loads, a monotone PCHIP in between) and its velocity is
u_f'(L)·L' in the films' squeeze terms.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from thrustdyn.models.axial.chain_elements import LoaderLink


class LoadControlledChain:
    """The time-varying static load of AxialChain (mixed into it; see the module docstring).

    Attributes
    ----------
    static_load_N : float
        Reference static load L_ref [N].
    """

    @cached_property
    def _load_pattern(self):
        """(L_ref, thrust per unit load, loader load per unit load).

        The static load L scales every thrust and loader load together; L_ref is the loader's
        |load_N| (or the shaft thrust's if there is no loader). With zero loads the pattern is
        +1 N per N on the loader (or on the thrusted nodes).
        """
        loaders = [link for link in self.links if isinstance(link, LoaderLink)]
        ref = abs(loaders[0].load_N) if loaders else (
            max([abs(v) for v in self.thrust_N.values()] + [0.0]))
        if ref > 0:
            thrust = {k: v / ref for k, v in self.thrust_N.items()}
            loads = {link.name: link.load_N / ref for link in loaders}
        else:
            thrust = {} if loaders else {k: 1.0 for k in self.thrust_N}
            loads = {link.name: 1.0 for link in loaders}
        return ref, thrust, loads

    @property
    def static_load_N(self) -> float:
        """Reference static load L_ref [N]: the magnitude of the loader's load_N (else the largest
        thrust)."""
        return self._load_pattern[0]

    def with_static_load(self, load_N: float):
        """The same chain with every thrust and loader load scaled to the static load load_N.

        Parameters
        ----------
        load_N : float
            Static load L [N].

        Returns
        -------
        AxialChain
            A chain of the same class (the mixin builds its host class, so it imports none).
        """
        _, thrust, loads = self._load_pattern
        links = tuple(
            LoaderLink(link.name, link.node, load_N * loads[link.name], link.stiffness_N_m,
                       link.reference) if isinstance(link, LoaderLink) else link
            for link in self.links
        )
        return type(self)(self.masses, links, {k: load_N * v for k, v in thrust.items()},
                          self.excitation_N, self.static_tolerance_N)

    @cached_property
    def _static_force_affine(self) -> tuple[np.ndarray, np.ndarray]:
        """f_static(L) = f0 + L·f1 on the DOFs (see static_force_at_load)."""
        _, thrust, loads = self._load_pattern
        f0 = np.zeros(len(self.node_names) + 1)
        f1 = self._node_vector(thrust)
        u = self._frozen_ext
        for link in self.links:
            if isinstance(link, LoaderLink) and math.isfinite(link.stiffness_N_m):
                a, b = self._index[link.node], self._index[link.reference]
                offset = link.stiffness_N_m * (u[a] - u[b])
                f0[a] += offset
                f0[b] -= offset
                f1[a] += loads[link.name]
                f1[b] -= loads[link.name]
        return f0[self._dof_rows], f1[self._dof_rows]

    def static_force_at_load(self, load_N: float) -> np.ndarray:
        """f_static at static load L: thrusts L·t and loader preloads L·l + k·Δu_eq.

        Parameters
        ----------
        load_N : float or numpy.ndarray
            Static load L [N], or (N,) loads.

        Returns
        -------
        ndarray, shape (n_dof,), or (n_dof, N) for an array of loads
            f_static(L) = f0 + L·f1 [N].
        """
        f0, f1 = self._static_force_affine
        if np.ndim(load_N):
            return f0[:, None] + f1[:, None] * np.asarray(load_N, dtype=float)[None]
        return f0 + load_N * f1

    def _frozen_table(self, load_N: float):
        """PCHIP of the rigid-loader nodes' positions vs static load, covering load_N."""
        from scipy.interpolate import PchipInterpolator

        table = getattr(self, "_frozen_table_cache", None)
        if table is not None and table[1] <= load_N <= table[2]:
            return table[0]
        ref = max(self.static_load_N, abs(load_N), 1.0)
        lo, hi = min(0.0, -2.0 * ref if load_N < 0 else 0.0), 2.0 * ref
        loads = np.linspace(lo, hi, 65)
        rows = [self._index[n] for n in self.frozen_nodes]
        positions = np.array([self.with_static_load(L).equilibrium.displacement_m[rows]
                              for L in loads])
        spline = PchipInterpolator(loads, positions, axis=0)
        object.__setattr__(self, "_frozen_table_cache", (spline, lo, hi))
        return spline

    def _held_at(self, load_N: float, load_rate_N_s: float = 0.0):
        """The assembly's held state at static load L: the rigid-loader nodes at u_f(L),
        moving at u_f'(L)·L' (the frozen table, widened to cover L)."""
        spline = self._frozen_table(float(load_N))
        u = self._frozen_ext.copy()
        w = np.zeros_like(u)
        rows = [self._index[n] for n in self.frozen_nodes]
        u[rows] = np.asarray(spline(load_N))
        w[rows] = np.asarray(spline.derivative()(load_N)) * load_rate_N_s
        return self._assembly.held_state(u, w)

    def at_load(self, load_N, load_rate_N_s=0.0) -> "ChainAtLoad":
        """The chain held at static load(s) load_N (LoadControlledSystem.at_load): the
        rigid-loader nodes where that load puts them, for the forces, gaps and films.

        Parameters
        ----------
        load_N : float or numpy.ndarray
            Static load L [N], or (N,) loads (one per sample of the states it is given).
        load_rate_N_s : float or numpy.ndarray
            dL/dt [N/s], of the shape of load_N.

        Returns
        -------
        ChainAtLoad
        """
        return ChainAtLoad(self, load_N, load_rate_N_s)

    def internal_force_at_load(self, x, v, load_N: float, load_rate_N_s: float = 0.0):
        """Internal force at static load L: a rigid loader's node moves with L (u_f(L), at
        u_f'(L)·L' [m/s]).

        Parameters
        ----------
        x, v : array_like, shape (n_dof, N) or (n_dof,)
            DOF positions [m] and velocities [m/s].
        load_N : float or numpy.ndarray
            Static load L [N], or one per sample (N,).
        load_rate_N_s : float or numpy.ndarray
            dL/dt [N/s] (one per sample with an array of loads).

        Returns
        -------
        f, dfdx, dfdv
            As ``internal_force``.
        """
        if not self.frozen_nodes:
            return self.internal_force(x, v)
        if np.ndim(load_N):  # one load per sample
            return self.at_load(load_N, load_rate_N_s).internal_force(x, v)
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        single = x.ndim == 1
        x2, v2 = x.reshape(self.n_dof, -1), v.reshape(self.n_dof, -1)
        f, dfdu, dfdv = self._assembly.internal_force(x2, v2, self._held_at(load_N, load_rate_N_s))
        if single:
            return f[:, 0], dfdu[:, :, 0], dfdv[:, :, 0]
        return f, dfdu, dfdv


def film_force_jumps(assembly, held) -> tuple[tuple, tuple[str, ...]]:
    """The jumps of a chain's internal force where a film's law jumps (bearing.force_law.
    law_jumps: a starved side's dry end), as solvers.system.ForceJump, and the films whose
    jumps cannot be declared (none today: the tuple is kept for the callers' warning).

    Film j acts through its incidence row d_j (+1 collar, −1 pads, over the DOFs) with
    x_j = s_j·d_j·u + a_j (a_j: the held nodes' offset) and adds d_jᵀ·(−s_j·F(x_j) +
    C(x_j)·d_j·u') to f (models/assembly). When one DOF m alone moves the film (the other node
    held or ground), d_j = ±e_m and the law's jump at x_J is crossed at
    u_m = (x_J − a_j)/(s_j·d_jm); crossing it upwards x_j moves by σ = s_j·d_jm, so F jumps by
    σ·ΔF and C by σ·ΔC:

        Δf = −ΔF·e_m,    Δ(∂f/∂u') = σ·ΔC·e_m·e_mᵀ

    (either orientation; the one-mass model's rule). A film between two moving masses jumps
    on the surface c·u = x_J − a_j with c = s_j·d_j (a relative position, ForceJump.on_surface):
    crossing it upwards x_j crosses x_J upwards, so

        Δf = −s_j·ΔF·d_j,    Δ(∂f/∂u') = ΔC·d_j·d_jᵀ.

    Parameters
    ----------
    assembly : thrustdyn.models.assembly.Assembly
        The chain's assembly on its DOFs.
    held : HeldState
        The held nodes' state (their film offsets a_j).

    Returns
    -------
    jumps : tuple of ForceJump
        The one-DOF jumps by DOF and increasing position, then the relative ones by film.
    undeclared : tuple of str
        Films with a jump inside their law's domain that could not be declared: () (every
        film's jump is a surface of the DOFs, one DOF's position or a relative one).
    """
    from thrustdyn.bearing.force_law import law_jumps
    from thrustdyn.solvers.system import ForceJump

    from thrustdyn.models.assembly import law_domain

    n = assembly.n_dof
    out, undeclared = [], []
    offsets = np.asarray(held.film_offsets, float).reshape(-1)
    for j, film in enumerate(assembly.films):
        lo, hi = law_domain(film.law)
        jumps = [J for J in law_jumps(film.law) if lo < J.position_m < hi]
        if not jumps:
            continue
        moving = np.flatnonzero(assembly.d[j] != 0.0)
        if moving.size == 0:
            continue
        if moving.size > 1:  # between moving masses: a jump on their relative position
            c, dj = np.asarray(assembly.sd[j], float), np.asarray(assembly.d[j], float)
            s_j = float(film.orientation)  # s_j = ±1
            for J in jumps:
                out.append(ForceJump.on_surface(c, float(J.position_m - offsets[j]),
                                                -s_j * J.force_N * dj,
                                                J.damping_N_s_m * np.outer(dj, dj)))
            continue
        m = int(moving[0])
        slope = float(assembly.sd[j, m])  # σ = s_j·d_jm = ±1
        for J in jumps:
            force = np.zeros(n)
            force[m] = -J.force_N
            damping = np.zeros((n, n))
            damping[m, m] = slope * J.damping_N_s_m
            out.append(ForceJump(m, float((J.position_m - offsets[j]) / slope), force, damping))
    one_dof = sorted((J for J in out if J.normal is None), key=lambda J: (J.dof, J.position_m))
    return tuple(one_dof + [J for J in out if J.normal is not None]), tuple(undeclared)


def film_force_kinks(assembly, held) -> tuple:
    """The kinks of a chain's internal force where a film's law has one (bearing.force_law.
    law_kinks: a starved side's onset of starvation, F and C continuous, their slopes
    jumping), as solvers.system.ForceKink, for every film that moves.

    Film j's collar x_j = s_j·d_j·u + a_j reaches the law's kink x_K at
    u_m = (x_K − a_j)/(s_j·d_jm) when one DOF m alone moves it (as :func:`film_force_jumps`);
    a film between two moving masses has its kink on their relative position, the surface
    c·u = x_K − a_j with c = s_j·d_j (ForceKink.on_surface), so no film's kink is left
    undeclared.

    Parameters
    ----------
    assembly : thrustdyn.models.assembly.Assembly
        The chain's assembly on its DOFs.
    held : HeldState
        The held nodes' state (their film offsets a_j).

    Returns
    -------
    tuple of ForceKink
        The one-DOF kinks by DOF, then increasing position; then the relative ones by film,
        each film's by increasing position.
    """
    from thrustdyn.bearing.force_law import law_kinks
    from thrustdyn.models.assembly import law_domain
    from thrustdyn.solvers.system import ForceKink

    out, relative = [], []
    offsets = np.asarray(held.film_offsets, float).reshape(-1)
    for j, film in enumerate(assembly.films):
        lo, hi = law_domain(film.law)
        kinks = [x for x in law_kinks(film.law) if lo < x < hi]
        moving = np.flatnonzero(assembly.d[j] != 0.0)
        if not kinks or moving.size == 0:
            continue
        if moving.size > 1:  # between moving masses: a kink on their relative position
            c = np.asarray(assembly.sd[j], float)
            relative += [ForceKink.on_surface(c, float(x - offsets[j])) for x in kinks]
            continue
        m = int(moving[0])
        slope = float(assembly.sd[j, m])  # σ = s_j·d_jm = ±1
        out += [ForceKink(m, float((x - offsets[j]) / slope)) for x in kinks]
    return tuple(sorted(out, key=lambda k: (k.dof, k.position_m))) + tuple(relative)


class ChainAtLoad:
    """An AxialChain held at static load(s): its rigid-loader nodes where the load puts them.

    The held nodes' positions and velocities depend on the load only: they are found once
    (per sample for an array of loads) and the internal force, the gaps and the films use
    them. With a float load it is a MechanicalSystem at that load (load rate included).

    Parameters
    ----------
    chain : AxialChain
        The chain.
    load_N : float or numpy.ndarray
        Static load(s) L [N].
    load_rate_N_s : float or numpy.ndarray
        dL/dt [N/s], of the shape of load_N.
    """

    def __init__(self, chain, load_N, load_rate_N_s=0.0):
        self.chain, self.load_N = chain, load_N
        self.n_dof = chain.n_dof
        self.mass_matrix, self.excitation = chain.mass_matrix, chain.excitation
        self.force_scale_N = max(chain.force_scale_N, float(np.max(np.abs(load_N))))
        self.reference_position = chain.reference_position
        loads = np.atleast_1d(np.asarray(load_N, dtype=float))
        rates = np.broadcast_to(np.asarray(load_rate_N_s, dtype=float), loads.shape)
        fs = np.asarray(chain.static_force_at_load(load_N), dtype=float)
        self.static_force = fs if not np.ndim(load_N) else fs.reshape(chain.n_dof, -1)
        if chain.frozen_nodes:
            extreme = float(np.max(np.abs(loads)))
            chain._frozen_table(-extreme if loads.min() < 0 else extreme)  # covers every load
            self._held = [chain._held_at(float(L), float(r)) for L, r in zip(loads, rates)]
        else:
            self._held = [chain._assembly.held]
        offsets = np.stack([held.film_offsets for held in self._held], axis=1)  # (n_films, N or 1)
        lo, hi = chain._domains[:, 0:1], chain._domains[:, 1:2]
        self._offsets = offsets
        self._gap_offset = np.concatenate([offsets - lo, hi - offsets], axis=0)

    def samples(self, columns) -> "ChainAtLoad":
        """The view at a subset of its samples (the held states kept, none re-solved).

        Parameters
        ----------
        columns : slice or numpy.ndarray
            The samples kept (an array of loads held; a float load keeps its one state).

        Returns
        -------
        ChainAtLoad
        """
        if len(self._held) == 1:
            return self
        view = object.__new__(ChainAtLoad)
        view.__dict__.update(self.__dict__)
        view.load_N = np.asarray(self.load_N)[columns]
        view._held = (self._held[columns] if isinstance(columns, slice)
                      else [self._held[i] for i in np.arange(len(self._held))[columns]])
        view._offsets = self._offsets[:, columns]
        view._gap_offset = self._gap_offset[:, columns]
        view.static_force = self.static_force[:, columns]
        return view

    def internal_force(self, x, v):
        """f, ∂f/∂x, ∂f/∂v on the DOFs at the held load(s) (AxialChain.internal_force).

        Parameters
        ----------
        x, v : array_like, shape (n_dof, N) or (n_dof,)
            DOF positions [m] and velocities [m/s] (N samples, one per load).

        Returns
        -------
        f, dfdx, dfdv
            (n, N) [N], (n, n, N) [N/m], (n, n, N) [N·s/m] (the sample axis dropped for a
            one-dimensional x).
        """
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        single = x.ndim == 1
        x2, v2 = x.reshape(self.n_dof, -1), v.reshape(self.n_dof, -1)
        assembly = self.chain._assembly
        if len(self._held) == 1:
            out = assembly.internal_force(x2, v2, self._held[0])
        else:
            parts = [assembly.internal_force(x2[:, k:k + 1], v2[:, k:k + 1], held)
                     for k, held in enumerate(self._held)]
            out = tuple(np.concatenate(a, axis=-1) for a in zip(*parts))
        if single:
            return tuple(a[..., 0] for a in out)
        return out

    def gaps(self, x):
        """Margins to the edges of each film law's positions [m], (2·n_films, N), at the
        held load(s) (AxialChain.gaps).

        Parameters
        ----------
        x : array_like, shape (n_dof, N) or (n_dof,)
            DOF positions [m].

        Returns
        -------
        numpy.ndarray
            (2·n_films, N) margins [m] (the sample axis dropped for a one-dimensional x).
        """
        x = np.asarray(x, dtype=float)
        G = self.chain._gap_map[0]
        g = G @ x.reshape(self.n_dof, -1) + self._gap_offset
        return g[:, 0] if x.ndim == 1 else g

    @property
    def force_jumps(self) -> tuple | None:
        """The jumps of f where a film's law jumps, the held nodes where the (float) load puts
        them (models.axial.chain_load.film_force_jumps); None when none, or for an array of loads
        (one crossing position per load: not a system's declaration).

        Returns
        -------
        tuple of ForceJump or None
        """
        if np.ndim(self.load_N) or len(self._held) != 1:
            return None
        return film_force_jumps(self.chain._assembly, self._held[0])[0] or None

    @property
    def force_kinks(self) -> tuple | None:
        """The kinks of f where a film's law has one, the held nodes where the (float) load
        puts them (film_force_kinks); None when none, or for an array of loads.

        Returns
        -------
        tuple of ForceKink or None
        """
        if np.ndim(self.load_N) or len(self._held) != 1:
            return None
        return film_force_kinks(self.chain._assembly, self._held[0]) or None

    @property
    def films(self):
        """films(x): the films [m] at the held load(s), (2·n_films, N): direct x_j, then
        reverse cl_j − x_j (AttributeError for a chain without oil films, as AxialChain)."""
        if not self.chain.film_links:
            raise AttributeError("this chain has no oil-film links")
        return self._film_thicknesses

    def _film_thicknesses(self, x):
        x = np.asarray(x, dtype=float)
        xf = self.chain._assembly.sd @ x.reshape(self.n_dof, -1) + self._offsets
        cl = np.array([link.law.clearance_m for link in self.chain.film_links])[:, None]
        g = np.concatenate([xf, cl - xf], axis=0)
        return g[:, 0] if x.ndim == 1 else g
