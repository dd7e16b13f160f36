"""Synthetic systems with exactly one mechanism planted, each with its closed-form line."""

from __future__ import annotations

import math

import numpy as np


class LinearOscillator:
    """m·x'' + c·x' + k·x = 0 in the MechanicalSystem form (one DOF): f_n = √(k/m)/2π."""

    def __init__(self, k, m, c):
        self.k, self.m, self.c = float(k), float(m), float(c)
        self.n_dof = 1
        self.mass_matrix = np.array([[self.m]])
        self.static_force = np.zeros(1)
        self.excitation = np.zeros(1)

    def internal_force(self, x, v):
        """f = k·x + c·v and its Jacobians."""
        s = x.shape[1]
        return (self.k * x + self.c * v, np.full((1, 1, s), self.k), np.full((1, 1, s), self.c))

    def gaps(self, x):
        """No gap."""
        return np.zeros((0, x.shape[1]))


class LinearCollarLaw:
    """A collar law Q = −K·(q − q₀) − C·q̇ (q = (x, a_x, a_y)), diagonal K and C: an axial
    spring k_a and a tilt spring K_t on each tilt, no cross terms."""

    def __init__(self, k_axial, k_tilt, c_axial=0.0, c_tilt=0.0, clearance_m=260e-6):
        self.K = np.diag([k_axial, k_tilt, k_tilt]).astype(float)
        self.C = np.diag([c_axial, c_tilt, c_tilt]).astype(float)
        self._cl = float(clearance_m)
        self.x0 = 0.5 * self._cl

    @property
    def clearance_m(self):
        """Total clearance [m]."""
        return self._cl

    def generalised_forces(self, q, qdot=None):
        """Q, dQ/dq, dQ/dq̇ (vectorised over samples)."""
        q = np.asarray(q, float)
        qd = np.zeros_like(q) if qdot is None else np.asarray(qdot, float)
        ref = np.array([self.x0, 0.0, 0.0]).reshape((3,) + (1,) * (q.ndim - 1))
        Q = -np.tensordot(self.K, q - ref, 1) - np.tensordot(self.C, qd, 1)
        if q.ndim == 1:
            return Q, -self.K.copy(), -self.C.copy()
        s = q.shape[1]
        return Q, np.repeat(-self.K[:, :, None], s, 2), np.repeat(-self.C[:, :, None], s, 2)

    def linear_coefficients(self, x_m, tilt_rad=(0.0, 0.0)):
        """(K, C)."""
        return self.K.copy(), self.C.copy()

    def margins(self, q):
        """Both films."""
        q = np.atleast_2d(np.asarray(q, float).T).T
        return np.vstack([q[0], self._cl - q[0]])

    def films(self, q):
        """Both films."""
        return self.margins(q)

    def zero_force_position(self):
        """x₀ [m]."""
        return self.x0


def clearance_wall_law(k_N_m, wall_end_m, far_wall_m):
    """F(x) of a collar between two linear walls: k·(e − x) below the near wall's end e, 0 in
    the gap e < x < far, −k·(x − far) beyond the far wall (x from the direct side)."""
    def force(x):
        x = np.asarray(x, float)
        return np.where(x < wall_end_m, k_N_m * (wall_end_m - x),
                        np.where(x > far_wall_m, -k_N_m * (x - far_wall_m), 0.0))
    return force


def clearance_frequency_Hz(k, m, W, wall_end_m, x_max_m):
    """Exact frequency of a mass m on a linear wall k under the load W, released at rest at
    x_max (below the far wall): half a harmonic swing on the wall plus a flight against W."""
    w = math.sqrt(k / m)
    x_eq = wall_end_m - W / k
    if x_max_m <= wall_end_m:
        return w / (2 * math.pi)
    d = wall_end_m - x_eq
    v = math.sqrt(2 * W / m * (x_max_m - wall_end_m))   # speed leaving the wall
    a = math.hypot(d, v / w)                           # amplitude of the harmonic swing
    t_wall = 2 * (math.pi - math.acos(d / a)) / w
    return 1.0 / (t_wall + 2 * v / (W / m))
