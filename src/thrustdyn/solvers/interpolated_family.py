"""A family of mechanical systems along a parameter p, continuous in p by interpolation between
systems built at nodes p_0 < p_1 < ... (for families whose system can only be built at a given
value, and is built afresh at each: e.g. film tables rebuilt per shaft speed or supply).

Between two neighbouring nodes the family is the linear blend of their systems,

    M(p) = (1 − w)·M_k + w·M_{k+1},   f(x, v; p) = (1 − w)·f_k(x, v) + w·f_{k+1}(x, v),
    f_static(p) = (1 − w)·f_static,k + w·f_static,k+1,   w = (p − p_k)/(p_{k+1} − p_k),

exact at the nodes and continuous in p (its p-derivative jumps at the nodes). A family whose
forces are linear in p is reproduced exactly; otherwise the error between nodes is
O(Δp²·∂²f/∂p²) (stated, and checked where used against a system built between the nodes).
Unlike a system rebuilt at every p, the blend cannot jump inside a node interval: a
continuation along p (Hopf scans, limit-cycle branches) sees a continuous model, and each node
is built once however many values the continuation asks for.

The nodes are built on demand: only the intervals a continuation enters are paid for.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from thrustdyn.errors import InputError


class InterpolatedSystem:
    """(1 − w)·a + w·b of two systems with the same degrees of freedom (module docstring).

    Parameters
    ----------
    a, b : MechanicalSystem
        The systems at the interval's two nodes.
    w : float
        Weight of ``b``: in [0, 1] between the nodes, outside for the linear extrapolation
        beyond an end node (:class:`InterpolatedFamily`).

    Notes
    -----
    The optional members of the system contract are declared where both systems declare
    them: ``gaps`` are both systems' rows (every distance of both must stay > 0),
    ``films`` and ``dof_names`` are ``a``'s (the same kinematics), ``table_use`` the larger
    of the two, ``force_scale_N`` the larger, ``reference_position`` and ``static_load_N``
    blended. First-order DOFs must be the same in both (their rate coefficients blended).
    """

    def __init__(self, a, b, w: float):
        if a.n_dof != b.n_dof:
            raise InputError("interpolated systems", (a.n_dof, b.n_dof),
                             "need the same number of DOFs")
        w = float(w)
        if not math.isfinite(w):
            raise InputError("w", w, "must be finite")
        self.a, self.b, self.w = a, b, w
        self.n_dof = a.n_dof
        self.mass_matrix = self._blend(a.mass_matrix, b.mass_matrix)
        self.static_force = self._blend(a.static_force, b.static_force)
        self.excitation = self._blend(a.excitation, b.excitation)
        for name in ("reference_position", "static_load_N", "excitation_cos"):
            if hasattr(a, name) and hasattr(b, name):
                setattr(self, name, self._blend(getattr(a, name), getattr(b, name)))
        if hasattr(a, "force_scale_N") and hasattr(b, "force_scale_N"):
            self.force_scale_N = max(float(a.force_scale_N), float(b.force_scale_N))
        if hasattr(a, "dof_names"):
            self.dof_names = a.dof_names
        if hasattr(a, "first_order_dofs") or hasattr(b, "first_order_dofs"):
            da = np.asarray(getattr(a, "first_order_dofs", []), int)
            db = np.asarray(getattr(b, "first_order_dofs", []), int)
            if not np.array_equal(da, db):
                raise InputError("interpolated systems", (da.tolist(), db.tolist()),
                                 "need the same first-order DOFs")
            self.first_order_dofs = da
            self.first_order_rate_coefficients = self._blend(a.first_order_rate_coefficients,
                                                             b.first_order_rate_coefficients)
        if hasattr(a, "films"):
            self.films = a.films
        if hasattr(a, "table_use") and hasattr(b, "table_use"):
            self.table_use = lambda x: np.maximum(a.table_use(x), b.table_use(x))

    def _blend(self, u, v):
        if self.w == 0.0:
            return np.asarray(u, float) if np.ndim(u) else float(u)
        if self.w == 1.0:
            return np.asarray(v, float) if np.ndim(v) else float(v)
        out = (1.0 - self.w) * np.asarray(u, float) + self.w * np.asarray(v, float)
        return out if np.ndim(out) else float(out)

    def internal_force(self, x: np.ndarray, v: np.ndarray):
        """The blend of both systems' f(x, v), ∂f/∂x and ∂f/∂v (shapes as MechanicalSystem)."""
        if self.w == 0.0:
            return self.a.internal_force(x, v)
        if self.w == 1.0:
            return self.b.internal_force(x, v)
        fa, ka, ca = self.a.internal_force(x, v)
        fb, kb, cb = self.b.internal_force(x, v)
        u, w = 1.0 - self.w, self.w
        return (u * np.asarray(fa) + w * np.asarray(fb), u * np.asarray(ka) + w * np.asarray(kb),
                u * np.asarray(ca) + w * np.asarray(cb))

    def gaps(self, x: np.ndarray) -> np.ndarray:
        """Both systems' gaps stacked (rows of a, then of b) [m]."""
        return np.concatenate([np.atleast_2d(self.a.gaps(x)), np.atleast_2d(self.b.gaps(x))])


class InterpolatedFamily:
    """p -> the family's system at p, interpolated between systems built at nodes.

    Parameters
    ----------
    system_at : callable
        p -> MechanicalSystem, called once per node (and cached).
    nodes : array_like
        Increasing node values [parameter units], at least two.

    Notes
    -----
    Beyond the end nodes the family is extrapolated linearly from the end interval: a
    continuation's predictor and its finite differences in p may step past its bounds (its
    points are then placed on them), so nothing there is a result.
    """

    def __init__(self, system_at: Callable[[float], object], nodes):
        nodes = np.asarray(nodes, float).ravel()
        if nodes.size < 2 or not np.all(np.isfinite(nodes)) or np.any(np.diff(nodes) <= 0):
            raise InputError("nodes", nodes.tolist(), "need two or more finite increasing values")
        self.system_at = system_at
        self.nodes = nodes
        self._built: dict[int, object] = {}

    @property
    def built_nodes(self) -> np.ndarray:
        """The node values whose system has been built so far [parameter units]."""
        return self.nodes[sorted(self._built)]

    def node_system(self, k: int):
        """The system at node k (built on first use)."""
        if k not in self._built:
            self._built[k] = self.system_at(float(self.nodes[k]))
        return self._built[k]

    def __call__(self, p: float):
        p = float(p)
        nodes = self.nodes
        if not math.isfinite(p):
            raise InputError("parameter", p, "must be finite")
        k = int(np.searchsorted(nodes, p, side="right")) - 1
        k = min(max(k, 0), nodes.size - 2)
        if p == nodes[k]:
            return self.node_system(k)
        if p == nodes[k + 1]:
            return self.node_system(k + 1)
        w = (p - nodes[k]) / (nodes[k + 1] - nodes[k])
        return InterpolatedSystem(self.node_system(k), self.node_system(k + 1), w)
