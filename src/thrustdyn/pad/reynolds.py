"""Reynolds equation on the sector pad: flux-form finite volumes, p = 0 on the edges,
cavitation p >= 0 as a linear complementarity problem solved by a primal–dual active set.

∇·(G_r ∂p/∂r e_r + G_θ (1/r)∂p/∂θ e_θ) = (Ω/2)∂h/∂θ + ∂h/∂t,   G = h³/(k μ), k = 12 laminar.

Over the control volume of node (i, j) this reads L p = b with the symmetric M-matrix
(L p)_ij = Σ_faces K_f (p_ij − p_nb), K_r = r_{i±½} G Δθ/Δr, K_θ = G Δr/(r_i Δθ), and
b_ij = −Ω r_i Δr (h_{i,j+½} − h_{i,j−½})/2 − (∂h/∂t)_ij r_i Δr Δθ. Face values are node means.
Complementarity (Swift–Stieber): p >= 0, λ = L p − b >= 0, p·λ = 0 on the interior nodes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import ConvergenceError
from thrustdyn.pad.banded import BandedCholesky
from thrustdyn.pad.grid import PadGrid


ROUNDOFF = 1e-12  # relative level below which p and λ count as zero in the active-set switch


@dataclass(frozen=True, eq=False)
class Conductances:
    """Face conductances of the discrete Reynolds operator.

    Attributes
    ----------
    radial : numpy.ndarray
        K_r = r_{i+½} G Δθ/Δr on the radial faces, (n_r − 1, n_θ) [m³/(Pa·s)].
    theta : numpy.ndarray
        K_θ = G Δr/(r_i Δθ) on the circumferential faces, (n_r, n_θ − 1) [m³/(Pa·s)].
    """

    radial: np.ndarray
    theta: np.ndarray


def face_mean_r(field: np.ndarray) -> np.ndarray:
    """Mean of a nodal field on the radial faces, (f_i + f_{i+1})/2.

    Parameters
    ----------
    field : numpy.ndarray
        (n_r, n_θ).

    Returns
    -------
    numpy.ndarray
        (n_r − 1, n_θ).
    """
    return 0.5 * (field[1:, :] + field[:-1, :])


def face_mean_theta(field: np.ndarray) -> np.ndarray:
    """Mean of a nodal field on the circumferential faces, (f_j + f_{j+1})/2.

    Parameters
    ----------
    field : numpy.ndarray
        (n_r, n_θ).

    Returns
    -------
    numpy.ndarray
        (n_r, n_θ − 1).
    """
    return 0.5 * (field[:, 1:] + field[:, :-1])


def flow_factors(grid: PadGrid, film_m, viscosity_Pa_s, k_r=12.0, k_theta=12.0):
    """Nodal flow factors G_r = h³/(k_r μ), G_θ = h³/(k_θ μ).

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    film_m : numpy.ndarray
        Film thickness h [m].
    viscosity_Pa_s : numpy.ndarray
        μ [Pa·s].
    k_r, k_theta : float or numpy.ndarray
        Flow coefficients [-] (12 laminar; :func:`thrustdyn.pad.turbulence.turbulent_coefficients`).

    Returns
    -------
    g_r, g_theta : numpy.ndarray
        [m³/(Pa·s)].
    """
    h3_mu = film_m**3 / viscosity_Pa_s
    return h3_mu / k_r, h3_mu / k_theta


def conductances(grid: PadGrid, g_r: np.ndarray, g_theta: np.ndarray) -> Conductances:
    """Face conductances from nodal flow factors (face value = mean of its two nodes).

    K_r = r_{i+½} G_{r,face} Δθ/Δr, K_θ = G_{θ,face} Δr/(r_i Δθ).

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    g_r, g_theta : numpy.ndarray
        Nodal flow factors [m³/(Pa·s)].

    Returns
    -------
    Conductances
    """
    r_face = 0.5 * (grid.r_m[1:] + grid.r_m[:-1])
    kr = face_mean_r(g_r) * (r_face[:, None] * grid.dtheta_rad / grid.dr_m)
    kt = face_mean_theta(g_theta) * (grid.dr_m / (grid.r_m[:, None] * grid.dtheta_rad))
    return Conductances(kr, kt)


def apply_operator(c: Conductances, p: np.ndarray) -> np.ndarray:
    """(L p)_ij = Σ_f K_f (p_ij − p_nb), on every node (rows of edge nodes included).

    Parameters
    ----------
    c : Conductances
        Face conductances.
    p : numpy.ndarray
        Nodal field (n_r, n_θ) [Pa].

    Returns
    -------
    numpy.ndarray
        L p [m³/s].
    """
    out = np.zeros_like(p)
    fr = c.radial * (p[1:, :] - p[:-1, :])
    out[:-1, :] -= fr
    out[1:, :] += fr
    ft = c.theta * (p[:, 1:] - p[:, :-1])
    out[:, :-1] -= ft
    out[:, 1:] += ft
    return out


def couette_rhs(grid: PadGrid, film_m: np.ndarray, speed_rad_s: float) -> np.ndarray:
    """Couette right-hand side b_ij = −Ω r_i Δr (h_{j+½} − h_{j−½})/2 (node-mean face films).

    Zero on the edge nodes. Linear in h: also the right-hand side of a film perturbation δh.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    film_m : numpy.ndarray
        Film h (or film change δh) [m].
    speed_rad_s : float
        Ω [rad/s].

    Returns
    -------
    numpy.ndarray
        b [m³/s].
    """
    b = np.zeros_like(film_m)
    b[:, 1:-1] = -0.25 * speed_rad_s * grid.r2d[:, 1:-1] * grid.dr_m * (
        film_m[:, 2:] - film_m[:, :-2]
    )
    b[~grid.interior] = 0.0
    return b


def squeeze_rhs(grid: PadGrid, squeeze_m_s) -> np.ndarray:
    """Squeeze right-hand side b_ij = −(∂h/∂t)_ij r_i Δr Δθ on the interior nodes.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    squeeze_m_s : float or numpy.ndarray
        ∂h/∂t [m/s], scalar or (n_r, n_θ).

    Returns
    -------
    numpy.ndarray
        b [m³/s].
    """
    b = -np.broadcast_to(np.asarray(squeeze_m_s, dtype=float), grid.shape) * (
        grid.r2d * grid.dr_m * grid.dtheta_rad
    )
    return np.where(grid.interior, b, 0.0)


def assemble(grid: PadGrid, c: Conductances, free: np.ndarray):
    """CSC matrix of L restricted to the free nodes, identity rows and columns elsewhere.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    c : Conductances
        Face conductances.
    free : numpy.ndarray
        Boolean free set (interior, not cavitated).

    Returns
    -------
    scipy.sparse.csc_matrix
        (n, n), symmetric positive definite.
    """
    pat = grid.pattern
    f = free.ravel().astype(float)
    kr, kt = c.radial.ravel(), c.theta.ravel()
    diag = np.zeros(grid.shape)
    diag[:-1, :] += c.radial
    diag[1:, :] += c.radial
    diag[:, :-1] += c.theta
    diag[:, 1:] += c.theta
    diag = np.where(free, diag, 1.0).ravel()
    n_r = pat.n_radial
    fr = f[pat.rows[diag.size:diag.size + n_r]] * f[pat.cols[diag.size:diag.size + n_r]]
    n_t = pat.n_theta_faces
    o = diag.size + 2 * n_r
    ft = f[pat.rows[o:o + n_t]] * f[pat.cols[o:o + n_t]]
    data = np.concatenate([diag, -kr * fr, -kr * fr, -kt * ft, -kt * ft])
    return pat.assemble(data)


def factorise(grid: PadGrid, c: Conductances, free: np.ndarray) -> BandedCholesky:
    """Banded Cholesky factor of :func:`assemble`'s matrix (the same matrix, in band form).

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    c : Conductances
        Face conductances.
    free : numpy.ndarray
        Boolean free set (interior, not cavitated).

    Returns
    -------
    thrustdyn.pad.banded.BandedCholesky
        With ``solve(rhs)`` for right-hand sides in the grid's C order.
    """
    diag = np.zeros(grid.shape)
    diag[:-1, :] += c.radial
    diag[1:, :] += c.radial
    diag[:, :-1] += c.theta
    diag[:, 1:] += c.theta
    diag = np.where(free, diag, 1.0)
    radial = np.where(free[:-1, :] & free[1:, :], -c.radial, 0.0)
    theta = np.where(free[:, :-1] & free[:, 1:], -c.theta, 0.0)
    return BandedCholesky(diag, radial, theta)


@dataclass(frozen=True, eq=False)
class ReynoldsSolution:
    """Solution of the cavitating Reynolds problem, with the factorisation of L_FF.

    Attributes
    ----------
    pressure_Pa : numpy.ndarray
        p >= 0 [Pa].
    contact : numpy.ndarray
        Boolean cavitated set (p = 0, λ >= 0).
    multiplier : numpy.ndarray
        λ = L p − b >= 0 on the cavitated set [m³/s].
    free : numpy.ndarray
        Boolean free set (interior, not cavitated).
    lu : thrustdyn.pad.banded.BandedCholesky
        Factorisation of L on the free set (:func:`factorise`).
    iterations : int
        Active-set iterations.
    """

    pressure_Pa: np.ndarray
    contact: np.ndarray
    multiplier: np.ndarray
    free: np.ndarray
    lu: object
    iterations: int

    def solve_free(self, rhs: np.ndarray) -> np.ndarray:
        """Solve L_FF x = rhs_F with the factorisation of the solve, x = 0 off the free set.

        Parameters
        ----------
        rhs : numpy.ndarray
            One right-hand side of the grid's shape, or a stack of k of them, shape
            ``(k, n_r, n_theta)`` (solved together, one back-substitution each).

        Returns
        -------
        numpy.ndarray
            x, of the shape of ``rhs`` (the linearisation at fixed active set).
        """
        shape = self.free.shape
        if rhs.shape == shape:
            x = self.lu.solve(np.where(self.free, rhs, 0.0).ravel()).reshape(shape)
            return np.where(self.free, x, 0.0)
        stacked = np.where(self.free, rhs, 0.0).reshape(rhs.shape[0], -1).T
        x = self.lu.solve(stacked).T.reshape(rhs.shape)
        return np.where(self.free, x, 0.0)


def solve_reynolds(
    grid: PadGrid,
    c: Conductances,
    b: np.ndarray,
    contact: np.ndarray | None = None,
    max_iterations: int = 200,
) -> ReynoldsSolution:
    """Cavitating Reynolds problem p >= 0, λ = L p − b >= 0, p·λ = 0 (Swift–Stieber).

    Primal–dual active set on the linear complementarity problem, finite for an M-matrix
    (Hintermüller, Ito & Kunisch, SIAM J. Optim. 13 (2002) 865-888).

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    c : Conductances
        Face conductances.
    b : numpy.ndarray
        Right-hand side (Couette + squeeze) [m³/s].
    contact : numpy.ndarray, optional
        Warm start of the cavitated set.
    max_iterations : int
        Active-set iterations allowed.

    Returns
    -------
    ReynoldsSolution

    Raises
    ------
    ConvergenceError
        If the sets keep changing.
    """
    interior = grid.interior
    contact = np.zeros(grid.shape, dtype=bool) if contact is None else (contact & interior)
    scale = float(np.max(np.abs(b))) or 1.0
    for iteration in range(1, max_iterations + 1):
        free = interior & ~contact
        lu = factorise(grid, c, free)  # L is symmetric positive definite
        p = lu.solve(np.where(free, b, 0.0).ravel()).reshape(grid.shape)
        p = np.where(free, p, 0.0)
        if contact.any():
            lam = np.where(contact, apply_operator(c, p) - b, 0.0)
        else:  # no cavitated node: no multiplier to evaluate
            lam = np.zeros(grid.shape)
        # round-off guard: a node with p or λ at rounding level of zero does not switch
        # (otherwise degenerate nodes, p = λ = 0, can make the sets cycle)
        p_eps = ROUNDOFF * max(float(np.max(np.abs(p))), 1e-300)
        new_contact = interior & ((free & (p < -p_eps)) | (contact & (lam > -ROUNDOFF * scale)))
        if np.array_equal(new_contact, contact):
            return ReynoldsSolution(np.maximum(p, 0.0), contact, np.maximum(lam, 0.0), free, lu, iteration)
        contact = new_contact
    violation = max(float(-p.min(initial=0.0)) / (abs(p).max() or 1.0), float(-lam.min(initial=0.0)) / scale)
    raise ConvergenceError(
        "Reynolds active set", violation, 0.0, max_iterations,
        "cavitation set still changing",
    )


def face_fluxes(grid: PadGrid, c: Conductances, pressure_Pa, film_m, speed_rad_s):
    """Volume fluxes through the control-volume faces of every node.

    Q_r (n_r−1, n_θ) from (i, j) to (i+1, j); Q_θ (n_r, n_θ−1) from (i, j) to (i, j+1): Couette
    Ω r h Δr/2 plus Poiseuille −K Δp, with the half widths (c = ½) of edge-node faces. On free
    interior nodes these are exactly the fluxes whose balance is the discrete Reynolds equation.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    c : Conductances
        Face conductances.
    pressure_Pa, film_m : numpy.ndarray
        p [Pa], h [m].
    speed_rad_s : float
        Ω [rad/s].

    Returns
    -------
    q_r, q_t : numpy.ndarray
        Fluxes [m³/s].
    """
    q_r = -c.radial * (pressure_Pa[1:, :] - pressure_Pa[:-1, :]) * grid.c_theta[None, :]
    q_t = (
        0.5 * speed_rad_s * grid.r_m[:, None] * face_mean_theta(film_m) * grid.dr_m
        - c.theta * (pressure_Pa[:, 1:] - pressure_Pa[:, :-1])
    ) * grid.c_r[:, None]
    return q_r, q_t


def net_outflow(q_r: np.ndarray, q_t: np.ndarray) -> np.ndarray:
    """Net outflow of each node's control volume through its inner faces.

    Parameters
    ----------
    q_r, q_t : numpy.ndarray
        Face fluxes of :func:`face_fluxes` [m³/s].

    Returns
    -------
    numpy.ndarray
        (n_r, n_θ) [m³/s].
    """
    out = np.zeros((q_t.shape[0], q_r.shape[1]))
    out[:-1, :] += q_r
    out[1:, :] -= q_r
    out[:, :-1] += q_t
    out[:, 1:] -= q_t
    return out
