"""Polar grid of a sector pad, nodes on the four edges (where p = 0), and the fixed sparsity
pattern of the 5-point flux-form operators built on it."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import scipy.sparse as sp

from thrustdyn.pad.geometry import PadGeometry


@dataclass(frozen=True, eq=False)
class PadGrid:
    """Node coordinates, control-volume areas, moment arms and the operator pattern of a pad.

    Node (i, j) sits at (r_i, θ_j); its control volume is [r_i ± Δr/2] × [θ_j ± Δθ/2] clipped
    to the pad (half cells on the edges), of area ``area_m2`` = c_i c_j r_i Δr Δθ (c = ½ on an
    edge): these are also the trapezoidal weights of ∫·dA.

    Attributes
    ----------
    r_m, theta_rad : numpy.ndarray
        Node radii (n_r,) [m] and angles from the leading edge (n_θ,) [rad].
    dr_m, dtheta_rad : float
        Spacings Δr [m], Δθ [rad].
    r2d, theta2d : numpy.ndarray
        Node coordinates on the (n_r, n_θ) grid.
    area_m2 : numpy.ndarray
        Control-volume areas [m²].
    pitch_arm_m, roll_arm_m : numpy.ndarray
        ∂h/∂pitch = r·sin(θ_p − θ) and ∂h/∂roll = r·cos(θ_p − θ) − r_p [m].
    interior : numpy.ndarray
        Boolean, True off the edges (where p is unknown).
    c_r, c_theta : numpy.ndarray
        1 inside, ½ on the edges.
    pattern : OperatorPattern
        Sparsity pattern of the 5-point operators.
    """

    r_m: np.ndarray
    theta_rad: np.ndarray
    dr_m: float
    dtheta_rad: float
    r2d: np.ndarray
    theta2d: np.ndarray
    area_m2: np.ndarray
    pitch_arm_m: np.ndarray  # ∂h/∂pitch = r·sin(θ_p − θ)
    roll_arm_m: np.ndarray  # ∂h/∂roll = r·cos(θ_p − θ) − r_p
    interior: np.ndarray  # bool (n_r, n_theta)
    c_r: np.ndarray  # 1, ½ on the radial edges (n_r,)
    c_theta: np.ndarray  # 1, ½ on the leading/trailing edges (n_theta,)
    pattern: "OperatorPattern"

    @property
    def shape(self) -> tuple[int, int]:
        """(n_r, n_θ)."""
        return self.r2d.shape

    @cached_property
    def force_weights(self) -> np.ndarray:
        """Weights of the generalised forces (W, M_pitch, M_roll) = w @ p: the areas times
        the film shapes 1, ∂h/∂pitch, ∂h/∂roll, shape (3, n_r·n_θ) [m², m³, m³] (geometry
        only, built once per grid)."""
        shapes = (np.ones(self.shape), self.pitch_arm_m, self.roll_arm_m)
        weights = np.stack([(self.area_m2 * shape).ravel() for shape in shapes])
        weights.flags.writeable = False
        return weights

    def integrate(self, field) -> float:
        """∫ field dA over the pad (trapezoidal, second order).

        Parameters
        ----------
        field : float or numpy.ndarray
            Values at the nodes, (n_r, n_θ) or broadcastable.

        Returns
        -------
        float
            The integral [unit of the field × m²].
        """
        return float(np.sum(self.area_m2 * field))


@dataclass(frozen=True, eq=False)
class OperatorPattern:
    """COO entries of a 5-point operator over all nodes, and their order in CSC storage.

    Attributes
    ----------
    n : int
        Number of nodes.
    rows, cols : numpy.ndarray
        COO indices, in the order [diag | radial (a,b) | radial (b,a) | theta (a,b) | theta (b,a)].
    csc_indices, csc_indptr : numpy.ndarray
        CSC structure of the assembled matrix.
    coo_to_csc : numpy.ndarray
        csc.data = coo_data[coo_to_csc].
    n_radial, n_theta_faces : int
        Numbers of radial and circumferential faces.
    """

    n: int
    rows: np.ndarray
    cols: np.ndarray
    csc_indices: np.ndarray
    csc_indptr: np.ndarray
    coo_to_csc: np.ndarray  # csc.data = coo_data[coo_to_csc]
    # slices of the COO data: [diag | radial (a,b) | radial (b,a) | theta (a,b) | theta (b,a)]
    n_radial: int
    n_theta_faces: int

    def assemble(self, coo_data: np.ndarray) -> sp.csc_matrix:
        """The CSC matrix with these COO values.

        Parameters
        ----------
        coo_data : numpy.ndarray
            Values in the order of ``rows``/``cols``.

        Returns
        -------
        scipy.sparse.csc_matrix
            (n, n).
        """
        data = coo_data[self.coo_to_csc]
        return sp.csc_matrix((data, self.csc_indices, self.csc_indptr), shape=(self.n, self.n))


def _pattern(n_r: int, n_t: int) -> OperatorPattern:
    idx = np.arange(n_r * n_t).reshape(n_r, n_t)
    ra, rb = idx[:-1, :].ravel(), idx[1:, :].ravel()
    ta, tb = idx[:, :-1].ravel(), idx[:, 1:].ravel()
    diag = idx.ravel()
    rows = np.concatenate([diag, ra, rb, ta, tb])
    cols = np.concatenate([diag, rb, ra, tb, ta])
    order = sp.coo_matrix(
        (np.arange(1, rows.size + 1, dtype=float), (rows, cols)), shape=(idx.size, idx.size)
    ).tocsc()
    order.sort_indices()
    return OperatorPattern(
        n=idx.size,
        rows=rows,
        cols=cols,
        csc_indices=order.indices.copy(),
        csc_indptr=order.indptr.copy(),
        coo_to_csc=(order.data - 1).astype(np.int64),
        n_radial=ra.size,
        n_theta_faces=ta.size,
    )


@lru_cache(maxsize=64)
def _grid(r_in, r_out, beta, theta_p, r_p, n_r, n_t) -> PadGrid:
    r = np.linspace(r_in, r_out, n_r)
    th = np.linspace(0.0, beta, n_t)
    dr, dth = r[1] - r[0], th[1] - th[0]
    r2, t2 = np.meshgrid(r, th, indexing="ij")
    c_r = np.ones(n_r)
    c_r[[0, -1]] = 0.5
    c_t = np.ones(n_t)
    c_t[[0, -1]] = 0.5
    area = c_r[:, None] * c_t[None, :] * r2 * dr * dth
    interior = np.zeros((n_r, n_t), dtype=bool)
    interior[1:-1, 1:-1] = True
    arrays = dict(
        r_m=r, theta_rad=th, r2d=r2, theta2d=t2, area_m2=area,
        pitch_arm_m=r2 * np.sin(theta_p - t2), roll_arm_m=r2 * np.cos(theta_p - t2) - r_p,
        interior=interior, c_r=c_r, c_theta=c_t,
    )
    for a in arrays.values():
        a.setflags(write=False)
    return PadGrid(dr_m=float(dr), dtheta_rad=float(dth), pattern=_pattern(n_r, n_t), **arrays)


def pad_grid(geometry: PadGeometry, options=None) -> PadGrid:
    """The solver's grid of a pad (cached).

    Parameters
    ----------
    geometry : PadGeometry
        The pad.
    options : PadSolverOptions, optional
        Gives n_r and n_θ; default ``PadSolverOptions()``.

    Returns
    -------
    PadGrid
        Read-only arrays; build a collar tilt plane (``film_offset_m``) on its ``r2d``/``theta2d``.
    """
    from thrustdyn.pad.options import PadSolverOptions

    options = options or PadSolverOptions()
    return _grid(
        geometry.inner_radius_m, geometry.outer_radius_m, geometry.pad_angle_rad,
        geometry.pivot_theta_rad, geometry.pivot_radius_m, options.n_r, options.n_theta,
    )
