"""Elements of an axial chain and their validation (the chain itself: chain.py).

Nodes are lumped masses moving along the axis (displacement u [m], positive +x) plus the fixed
ground (name ``"ground"``). Links (each a two-node element):

- FilmLink(pads, collar, law): a double-sided bearing whose pads sit on node ``pads`` and whose
  collar is on node ``collar``. Collar position in the law's coordinate (measured from the
  direct pads, bearing/force_law.py):  x = x_ref + s·(u_collar − u_pads), s = orientation = ±1
  (+1: the direct pads face +x, i.e. moving the collar towards +x opens the direct film). The
  film pushes the collar with s·F(x) − C(x)·(v_collar − v_pads) and the pads with the opposite.
- SpringLink(a, b, k, c): linear spring and dashpot, force k·(u_a − u_b) + c·(v_a − v_b)
  pulling a towards b (support, base, shaft segment), with an optional cubic term.
- LoaderLink(node, load_N, k): a force source pushing ``node`` (reaction on ``reference``) with
  load_N at the static equilibrium and stiffness k about it: k = 0 is a constant force,
  k = inf a rigid loader (the node is then held at its equilibrium position and is not a DOF).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Union

import numpy as np

from thrustdyn.bearing.force_law import AxialForceLaw
from thrustdyn.errors import InputError
from thrustdyn.models.assembly import GROUND



@dataclass(frozen=True)
class Mass:
    """A lumped axial mass (shaft, housing, carrier ring).

    Parameters
    ----------
    name : str
        Node name (not ``"ground"``).
    mass_kg : float
        Mass [kg], > 0.
    """

    name: str
    mass_kg: float


@dataclass(frozen=True)
class FilmLink:
    """Oil films of one double-sided bearing between its pads' node and its collar's node.

    Parameters
    ----------
    name : str
        Link name.
    pads, collar : str
        Nodes carrying the pads and the collar.
    law : AxialForceLaw
        F(x), C(x) in the law's coordinate x (from the direct pads) [N, N·s/m].
    x_ref_m : float
        Collar position x [m] with both nodes at u = 0, inside (0, clearance).
    orientation : int
        s = +1 when the direct pads face +x, else −1: x = x_ref + s·(u_collar − u_pads).
    """

    name: str
    pads: str
    collar: str
    law: AxialForceLaw
    x_ref_m: float
    orientation: int = 1


@dataclass(frozen=True)
class SpringLink:
    """Spring k·d + k3·d³ (d = u_a − u_b) [N] and dashpot c·d' [N] between nodes a and b.

    The cubic term (a Duffing spring, zero by default) is there for the classical nonlinear
    benchmarks; supports and bases are linear.

    Parameters
    ----------
    name : str
        Link name.
    a, b : str
        The two nodes (the force pulls a towards b).
    stiffness_N_m : float
        k [N/m], ≥ 0.
    damping_N_s_m : float
        c [N·s/m], ≥ 0.
    cubic_stiffness_N_m3 : float
        k3 [N/m³], ≥ 0.
    """

    name: str
    a: str
    b: str
    stiffness_N_m: float
    damping_N_s_m: float = 0.0
    cubic_stiffness_N_m3: float = 0.0


@dataclass(frozen=True)
class LoaderLink:
    """Force source on ``node`` reacting on ``reference``.

    Parameters
    ----------
    name : str
        Link name.
    node : str
        Node pushed (+x for load_N > 0).
    load_N : float
        Force [N] delivered at the static equilibrium.
    stiffness_N_m : float
        k [N/m] about the equilibrium: 0 a constant force, inf a rigid loader (the node is
        held at its equilibrium position; it must then react on ground).
    reference : str
        Node taking the reaction (default ground).
    """

    name: str
    node: str
    load_N: float
    stiffness_N_m: float = 0.0
    reference: str = GROUND


Link = Union[FilmLink, SpringLink, LoaderLink]


def check_number(field_name, value, *, allow_inf=False, positive=False):
    """Raise InputError unless value is a number ≥ 0 (> 0 if positive; inf only if allow_inf).

    Parameters
    ----------
    field_name : str
        Name reported in the error.
    value : float
        The value to check.
    allow_inf, positive : bool
        Accept +inf; require > 0.
    """
    if not isinstance(value, (int, float, np.floating, np.integer)) or math.isnan(value):
        raise InputError(field_name, value, "must be a number")
    if math.isinf(value) and not allow_inf:
        raise InputError(field_name, value, "must be finite")
    if positive and not value > 0:
        raise InputError(field_name, value, "must be > 0")
    if value < 0:
        raise InputError(field_name, value, "must be >= 0")


def _components(names, edges):
    """Connected components (union-find) of the graph (names, edges)."""
    parent = {n: n for n in names}

    def find(n):
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    for a, b in edges:
        parent[find(a)] = find(b)
    return find


def validate_chain(masses, links, thrust_N, excitation_N) -> None:
    """Check a chain's elements: numbers, unique names, known nodes, connectivity.

    Parameters
    ----------
    masses : sequence of Mass
        The moving nodes (at least one; names unique, not ``"ground"``).
    links : sequence of FilmLink, SpringLink or LoaderLink
        Each joins two different known nodes; every mass must reach ground through links, and
        through films or springs of positive stiffness (a loader prescribes a force and a
        damper carries no static load, so neither holds a node statically).
    thrust_N, excitation_N : dict
        Forces [N] by mass name.

    Raises
    ------
    InputError
        Naming the first offending field.
    """
    if not masses:
        raise InputError("chain.masses", [], "a chain needs at least one mass")
    names = [m.name for m in masses]
    for m in masses:
        if m.name == GROUND:
            raise InputError("chain.masses.name", m.name, "'ground' is the fixed node")
        check_number(f"chain.masses[{m.name}].mass_kg", m.mass_kg, positive=True)
    if len(set(names)) != len(names):
        raise InputError("chain.masses.name", names, "mass names must be unique")
    link_names = [link.name for link in links]
    if len(set(link_names)) != len(link_names):
        raise InputError("chain.links.name", link_names, "link names must be unique")
    known = set(names) | {GROUND}

    def node(link, attr):
        value = getattr(link, attr)
        if value not in known:
            raise InputError(f"chain.links[{link.name}].{attr}", value,
                             f"unknown node; known: {sorted(known)}")
        return value

    any_edges, static_edges = [], []
    for link in links:
        if isinstance(link, FilmLink):
            a, b = node(link, "pads"), node(link, "collar")
            if link.orientation not in (1, -1):
                raise InputError(f"chain.links[{link.name}].orientation", link.orientation,
                                 "must be +1 or -1")
            cl = float(link.law.clearance_m)
            if not 0.0 < link.x_ref_m < cl:
                raise InputError(f"chain.links[{link.name}].x_ref_m", link.x_ref_m,
                                 f"must lie inside the float (0, {cl})")
            static_edges.append((a, b))
        elif isinstance(link, SpringLink):
            a, b = node(link, "a"), node(link, "b")
            check_number(f"chain.links[{link.name}].stiffness_N_m", link.stiffness_N_m)
            check_number(f"chain.links[{link.name}].damping_N_s_m", link.damping_N_s_m)
            check_number(f"chain.links[{link.name}].cubic_stiffness_N_m3",
                          link.cubic_stiffness_N_m3)
            if link.stiffness_N_m > 0 or link.cubic_stiffness_N_m3 > 0:
                static_edges.append((a, b))
        elif isinstance(link, LoaderLink):
            a, b = node(link, "node"), node(link, "reference")
            check_number(f"chain.links[{link.name}].stiffness_N_m", link.stiffness_N_m,
                          allow_inf=True)
            if not math.isfinite(link.load_N):
                raise InputError(f"chain.links[{link.name}].load_N", link.load_N,
                                 "must be finite")
            if link.stiffness_N_m == math.inf and b != GROUND:
                raise InputError(f"chain.links[{link.name}].reference", b,
                                 "a rigid loader must react on ground")
        else:
            raise InputError("chain.links", type(link).__name__, "not a chain link")
        if a == b:
            raise InputError(f"chain.links[{link.name}]", a, "a link joins two different nodes")
        any_edges.append((a, b))
    for what, forces in (("thrust_N", thrust_N), ("excitation_N", excitation_N)):
        for key, value in forces.items():
            if key not in names:
                raise InputError(f"chain.{what}", key, f"not a mass; masses: {names}")
            if not math.isfinite(value):
                raise InputError(f"chain.{what}[{key}]", value, "must be finite")
    find = _components(known, any_edges)
    loose = [n for n in names if find(n) != find(GROUND)]
    if loose:
        raise InputError("chain.links", loose,
                         "the chain is not connected: these masses have no link path to ground")
    find = _components(known, static_edges)
    floating = [n for n in names if find(n) != find(GROUND)]
    if floating:
        raise InputError(
            "chain.links", floating,
            "no path to ground through films or springs of positive stiffness (a loader "
            "delivers a prescribed force, so it does not hold a node; neither does a damper)",
        )

