"""Film-averaged energy equation over the pad, adiabatic, upwind finite volumes.

ρ c_p ∇·(q T) = Φ,  q = Couette + Poiseuille film flux per unit width,
Φ = C_f μ (Ω r)²/h + G_r (∂p/∂r)² + G_θ ((1/r)∂p/∂θ)²  (laminar: C_f = 1, G = h³/(12μ)).

Discretised on the same control volumes and with the same face fluxes as the Reynolds equation,
each face carrying the temperature of its upstream node plus a TVD (minmod) second-order
correction, iterated as a deferred correction on the first-order upwind factorisation. Where the film is cavitated only the
oil carried in is carried on: a fill fraction φ <= 1 per cavitated node keeps the oil volume of
each of its cells balanced, and scales its flux and its dissipation. Each edge node lets out or
takes in through its pad edge whatever balances its cell; inflow through the leading edge comes
at T_LE = T_in + κ (T_trailing − T_in) (hot-oil carry-over κ, 0 by default), through the other
edges at T_in. An interior cell whose oil in- and outflows differ (where the film reforms
downstream of a cavity: Swift–Stieber does not conserve mass there) takes or gives the
difference at its own temperature, so that artefact carries no heat: its balance is
Σ_in F (T_P − T_up) = Φ A/(ρ c_p). Summed over the pad the inner faces cancel, so the
enthalpy carried out minus the enthalpy carried in equals ∫Φ dA exactly (adiabatic balance; with the optional
wall heat transfer α(T − T_wall), ∫Φ dA minus the heat given to the walls).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from thrustdyn.errors import ConvergenceError
from thrustdyn.pad.anderson import Anderson
from thrustdyn.pad.banded import COLUMN_SWEEP_MIN_BAND, BandedLU, ColumnBandLU, DownstreamColumnsLU
from thrustdyn.pad.grid import PadGrid
from thrustdyn.pad.reynolds import Conductances, face_fluxes


@dataclass(frozen=True, eq=False)
class EnergySolution:
    """Temperature field of the film and its heat balance (:func:`solve_energy`).

    Attributes
    ----------
    temperature_K : numpy.ndarray
        Film-averaged temperature T [K], (n_r, n_θ).
    fill_fraction : numpy.ndarray
        Oil fill fraction φ [-] (1 on the full film, <= 1 in cavities).
    dissipation_W_m2 : numpy.ndarray
        φ·Φ, viscous dissipation per unit area [W/m²].
    power_loss_W : float
        ∫ φΦ dA [W].
    heat_carried_W : float
        ρc_p (Σ_out F T − Σ_in F T) [W]: enthalpy carried out minus in.
    leading_edge_inflow_m3_s, side_outflow_m3_s, trailing_outflow_m3_s : float
        Oil flows through the pad edges [m³/s].
    leading_edge_temperature_K, trailing_temperature_K : float
        Inflow temperature at the leading edge and mixed trailing-edge outflow temperature [K].
    wall_heat_W : float
        Heat given to pad and collar, Σ α A (T − T_wall) [W] (0 when adiabatic).
    upwind_operator : tuple of numpy.ndarray, optional
        The solve's first-order upwind operator (diag, neg_r, pos_r, neg_t, pos_t) [m³/s]
        (:func:`implicit_heating_step`).
    """
    temperature_K: np.ndarray
    fill_fraction: np.ndarray
    dissipation_W_m2: np.ndarray
    power_loss_W: float  # ∫ Φ dA
    heat_carried_W: float  # ρ c_p (Σ out T − Σ in T)
    leading_edge_inflow_m3_s: float
    side_outflow_m3_s: float
    trailing_outflow_m3_s: float
    leading_edge_temperature_K: float
    trailing_temperature_K: float
    wall_heat_W: float = 0.0  # conducted to pad and collar (0 when adiabatic)
    upwind_operator: tuple | None = field(default=None, repr=False)


def pressure_gradient(grid: PadGrid, p: np.ndarray):
    """Pressure gradient (∂p/∂r, (1/r)∂p/∂θ) at the nodes.

    Second-order central differences, one-sided second order on the edges (the numbers of
    numpy.gradient with edge_order=2 on the uniform grid, without its generic set-up).

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    p : numpy.ndarray
        Pressure [Pa], (n_r, n_θ).

    Returns
    -------
    dpdr, dpdt : numpy.ndarray
        ∂p/∂r and (1/r)∂p/∂θ [Pa/m].
    """
    p = np.asarray(p, dtype=float)
    return _uniform_gradient(p, grid.dr_m), _uniform_gradient(p.T, grid.dtheta_rad).T / grid.r2d


def _uniform_gradient(f, step):
    """∂f/∂x along axis 0 of f for a uniform step: (f[k+1] − f[k−1])/(2 step) inside,
    (−1.5 f[0] + 2 f[1] − 0.5 f[2])/step and its mirror on the edges (numpy.gradient's
    expressions, evaluated in its order)."""
    out = np.empty_like(f)
    np.subtract(f[2:], f[:-2], out=out[1:-1])
    out[1:-1] /= 2.0 * step
    out[0] = (-1.5 / step) * f[0] + (2.0 / step) * f[1] + (-0.5 / step) * f[2]
    out[-1] = (0.5 / step) * f[-3] + (-2.0 / step) * f[-2] + (1.5 / step) * f[-1]
    return out


def dissipation(grid, p, film_m, viscosity_Pa_s, speed_rad_s, g_r, g_theta, shear_factor=1.0):
    """Viscous dissipation per unit area Φ = C_f μ U²/h + G_r (∂p/∂r)² + G_θ ((1/r)∂p/∂θ)², U = Ωr.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    p : numpy.ndarray
        Pressure [Pa].
    film_m : numpy.ndarray
        Film thickness h [m].
    viscosity_Pa_s : numpy.ndarray
        Dynamic viscosity μ [Pa·s].
    speed_rad_s : float
        Collar speed Ω [rad/s].
    g_r, g_theta : numpy.ndarray
        Flow factors G = h³/(kμ) [m³/(Pa·s)].
    shear_factor : float or numpy.ndarray
        Couette shear factor C_f [-] (1 laminar).

    Returns
    -------
    numpy.ndarray
        Φ [W/m²].
    """
    dpdr, dpdt = pressure_gradient(grid, p)
    u = speed_rad_s * grid.r2d
    return shear_factor * viscosity_Pa_s * u**2 / film_m + g_r * dpdr**2 + g_theta * dpdt**2


def collar_shear_power(grid, p, film_m, viscosity_Pa_s, speed_rad_s, fill, shear_factor=1.0):
    """Shear power on the collar, ∫ φ (C_f μU²/h + (hU/2)(1/r)∂p/∂θ) dA, U = Ωr.

    An integrand independent of Φ: equal to ∫Φ dA up to discretisation (a check of the energy
    balance).

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    p : numpy.ndarray
        Pressure [Pa].
    film_m : numpy.ndarray
        Film thickness h [m].
    viscosity_Pa_s : numpy.ndarray
        μ [Pa·s].
    speed_rad_s : float
        Ω [rad/s].
    fill : numpy.ndarray
        Fill fraction φ [-].
    shear_factor : float or numpy.ndarray
        C_f [-].

    Returns
    -------
    float
        Power [W].
    """
    _, dpdt = pressure_gradient(grid, p)
    u = speed_rad_s * grid.r2d
    tau_u = shear_factor * viscosity_Pa_s * u**2 / film_m + 0.5 * film_m * u * dpdt
    return grid.integrate(fill * tau_u)


def _minmod(x, y):
    """minmod(x, y): the smaller in magnitude when x and y share a sign, else 0 (written as
    max(min(x, y), 0) + min(max(x, y), 0), the same numbers without a sign or a product)."""
    return np.maximum(np.minimum(x, y), 0.0) + np.minimum(np.maximum(x, y), 0.0)


def _face_corrections(forward, d):
    """½·minmod upwind correction of the face values along one grid direction (axis 0).

    d[k] = T[k+1] − T[k] across face k; ``forward`` (flux > 0) flows from k to k+1."""
    # the upstream neighbour's difference: behind (k − 1) for a forward flux, else ahead (k + 1)
    upstream = np.zeros_like(d)
    upstream[1:] = np.where(forward[1:], d[:-1], 0.0)
    upstream[:-1] += np.where(forward[:-1], 0.0, d[1:])
    half = _minmod(d, upstream) * 0.5  # minmod(−a, −b) = −minmod(a, b): one pass for both
    return np.where(forward, half, -half)


class _TVDCorrection:
    """Net outflow of the correction enthalpy F·(T_face − T_upwind) of each node [K·m³/s],
    for the oil fluxes of one energy solve.

    The same numbers as F·(±½)·minmod(d, d_upstream) face by face (:func:`_face_corrections`
    along each direction), with what depends on the fluxes only found once per solve: each
    face's upstream difference as an index into the flat array of both directions'
    differences (the last entry a zero: no upstream face beyond an edge), and F·(±½)."""

    def __init__(self, f_r, f_t):
        n_r, n_t = f_t.shape[0], f_r.shape[1]
        self.shape = (n_r, n_t)
        behind, ahead = _upstream_faces(n_r, n_t)
        flux = np.concatenate([f_r.ravel(), f_t.ravel()])
        forward = flux > 0.0
        self.upstream = np.where(forward, behind, ahead)
        self.weight = np.where(forward, 0.5, -0.5) * flux
        self._d = np.zeros(flux.size + 1)
        self._split = f_r.size

    def __call__(self, temperature):
        d = self._d
        n_rf = self._split
        d[:n_rf] = (temperature[1:, :] - temperature[:-1, :]).ravel()
        d[n_rf:-1] = (temperature[:, 1:] - temperature[:, :-1]).ravel()
        c = self.weight * _minmod(d[:-1], d[self.upstream])
        n_r, n_t = self.shape
        c_r = c[:n_rf].reshape(n_r - 1, n_t)
        c_t = c[n_rf:].reshape(n_r, n_t - 1)
        out = np.zeros(self.shape)
        out[:-1, :] += c_r
        out[1:, :] -= c_r
        out[:, :-1] += c_t
        out[:, 1:] -= c_t
        return out


@functools.lru_cache(maxsize=32)
def _upstream_faces(n_r: int, n_t: int):
    """(behind, ahead): for every face of an (n_r, n_θ) grid, radial faces first then
    circumferential ones (C order each), the flat index of the face behind it (k − 1) and of
    the face ahead (k + 1) along its direction, or of the appended zero (index n_faces) where
    there is none (an edge). Read-only, one pair per grid shape."""
    n_rf, n_tf = (n_r - 1) * n_t, n_r * (n_t - 1)
    zero = n_rf + n_tf
    k_r = np.arange(n_rf).reshape(n_r - 1, n_t)
    behind_r = np.full(k_r.shape, zero)
    behind_r[1:] = k_r[:-1]
    ahead_r = np.full(k_r.shape, zero)
    ahead_r[:-1] = k_r[1:]
    k_t = n_rf + np.arange(n_tf).reshape(n_r, n_t - 1)
    behind_t = np.full(k_t.shape, zero)
    behind_t[:, 1:] = k_t[:, :-1]
    ahead_t = np.full(k_t.shape, zero)
    ahead_t[:, :-1] = k_t[:, 1:]
    behind = np.concatenate([behind_r.ravel(), behind_t.ravel()])
    ahead = np.concatenate([ahead_r.ravel(), ahead_t.ravel()])
    behind.flags.writeable = ahead.flags.writeable = False
    return behind, ahead


def _tvd_correction(f_r, f_t, temperature):
    """The correction of :class:`_TVDCorrection`, face by face (its reference form)."""
    c_r = f_r * _face_corrections(f_r > 0.0, np.diff(temperature, axis=0))
    c_t = f_t * _face_corrections((f_t > 0.0).T, np.diff(temperature, axis=1).T).T
    out = np.zeros_like(temperature)
    out[:-1, :] += c_r
    out[1:, :] -= c_r
    out[:, :-1] += c_t
    out[:, 1:] -= c_t
    return out


class UpwindFactorCache:
    """The factorisation of the last upwind energy operator of a THD coupling, reused by the
    next energy solves while their operators stay close to it.

    Between late THD sweeps the oil fluxes change by small fractions, so a fresh band LU per
    sweep is not needed: with the operator A₀ factored and the current one A, the deferred
    correction solves A₀ Tₖ₊₁ = b − c(Tₖ) − (A − A₀) Tₖ, whose fixed point is A T = b − c(T),
    the same equation (defect correction; it converges at the rate ‖A₀⁻¹(A − A₀)‖, so the
    factor is renewed when an entry of A − A₀ exceeds REUSE_RELATIVE_CHANGE of its row's
    diagonal). The solutions agree to the deferred correction's tolerance. An operator
    factored by :class:`~thrustdyn.pad.banded.ColumnBandLU` (no reverse circumferential
    flow, few radial nodes: the default grid) gets its own factor every time, which costs
    less than the reuse's operator comparison and extra product per sweep.
    """

    REUSE_RELATIVE_CHANGE = 0.02

    def __init__(self):
        self.operator = None  # (diag, neg_r, pos_r, neg_t, pos_t) factored
        self.lu = None

    def factor(self, operator):
        """(lu, defect): the factor to use for ``operator`` and the operator difference
        A − A₀ to carry in the iteration (None when the factor is the operator's own)."""
        if _column_band(operator):  # its own factor costs less than the reuse
            return _upwind_factor(*operator), None
        if self.operator is not None and self.operator[0].shape == operator[0].shape:
            old = self.operator
            delta = tuple(a - b for a, b in zip(operator, old))
            scale = np.abs(old[0])
            ok = (np.all(np.abs(delta[0]) <= self.REUSE_RELATIVE_CHANGE * scale)
                  and np.all(np.abs(delta[1]) <= self.REUSE_RELATIVE_CHANGE * scale[:-1, :])
                  and np.all(np.abs(delta[2]) <= self.REUSE_RELATIVE_CHANGE * scale[1:, :])
                  and np.all(np.abs(delta[3]) <= self.REUSE_RELATIVE_CHANGE * scale[:, :-1])
                  and np.all(np.abs(delta[4]) <= self.REUSE_RELATIVE_CHANGE * scale[:, 1:]))
            if ok:
                return self.lu, delta
        self.operator, self.lu = operator, _upwind_factor(*operator)
        return self.lu, None


def _column_band(operator) -> bool:
    """Whether the upwind operator (diag, neg_r, pos_r, neg_t, pos_t) is factored by
    :class:`~thrustdyn.pad.banded.ColumnBandLU`: no reverse circumferential flow and fewer
    than COLUMN_SWEEP_MIN_BAND radial nodes (its band)."""
    return operator[0].shape[0] < COLUMN_SWEEP_MIN_BAND and not operator[3].any()


def _upwind_factor(diag, neg_r, pos_r, neg_t, pos_t):
    """Direct factor of the upwind operator: diag on the diagonal, −F into each node from its
    upstream neighbours. With no reverse circumferential flow it is numbered column by column,
    a band of n_r sub-diagonals and one super-diagonal factored in O(n·n_r) below
    COLUMN_SWEEP_MIN_BAND radial nodes, else swept column by column in O(n); with reverse flow
    the band LU of the shorter numbering, O(n·u²) (CPU on this project's machine, OpenBLAS on
    one thread, factor and 4 solves at 21 × 31: 0.19 ms against 0.39 ms for the band LU)."""
    if not neg_t.any():
        if diag.shape[0] < COLUMN_SWEEP_MIN_BAND:
            return ColumnBandLU(diag, -neg_r, -pos_r, -pos_t)
        return DownstreamColumnsLU(diag, -neg_r, -pos_r, -pos_t)
    return BandedLU(diag, -neg_r, -pos_r, -neg_t, -pos_t)


def _apply_upwind(operator, x):
    """A x for the upwind operator (diag, neg_r, pos_r, neg_t, pos_t) of :func:`_upwind_factor`:
    (A x)_ij = d_ij x_ij − neg_r,ij x_i+1,j − pos_r,i−1,j x_i−1,j − neg_t,ij x_i,j+1 − pos_t,i,j−1 x_i,j−1."""
    diag, neg_r, pos_r, neg_t, pos_t = operator
    out = diag * x
    out[:-1, :] -= neg_r * x[1:, :]
    out[1:, :] -= pos_r * x[:-1, :]
    out[:, :-1] -= neg_t * x[:, 1:]
    out[:, 1:] -= pos_t * x[:, :-1]
    return out


def _upwind_split(q):
    """(max(q, 0), max(−q, 0)): the forward and the reverse part of face fluxes."""
    forward = np.maximum(q, 0.0)
    return forward, forward - q  # max(−q, 0) exactly


def fill_fractions(grid: PadGrid, q_r, q_t, cavitated: np.ndarray) -> np.ndarray:
    """Oil fill fraction φ of each node: 1 on the full film; on cavitated nodes φ_c·(outflow) =
    Σ φ_up·(inflow), the oil carried in is carried on.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    q_r, q_t : numpy.ndarray
        Face volume fluxes [m³/s] (:func:`thrustdyn.pad.reynolds.face_fluxes`).
    cavitated : numpy.ndarray
        Boolean cavitated set, (n_r, n_θ).

    Returns
    -------
    numpy.ndarray
        φ in [0, 1], (n_r, n_θ).
    """
    fill = np.ones(grid.shape)
    if not cavitated.any():
        return fill
    n = grid.pattern.n
    pos_r, neg_r = _upwind_split(q_r)
    pos_t, neg_t = _upwind_split(q_t)
    out = np.zeros(grid.shape)
    out[:-1, :] += pos_r
    out[1:, :] += neg_r
    out[:, :-1] += pos_t
    out[:, 1:] += neg_t
    inflow = _inflow_matrix(grid, pos_r, neg_r, pos_t, neg_t)  # In[b, a] = flux a -> b
    idx = np.flatnonzero(cavitated.ravel())
    rest = np.flatnonzero(~cavitated.ravel())
    in_cc = inflow[idx][:, idx]
    rhs = np.asarray(inflow[idx][:, rest].sum(axis=1)).ravel()
    diag = out.ravel()[idx]
    diag = np.where(diag > 0.0, diag, 1.0)
    a = (sp.diags(diag) - in_cc).tocsc()
    phi = spla.spsolve(a, rhs) if idx.size > 1 else rhs / (diag - in_cc.toarray().ravel())
    fill.ravel()[idx] = np.clip(np.atleast_1d(phi), 0.0, 1.0)
    del n
    return fill


def _inflow_matrix(grid: PadGrid, pos_r, neg_r, pos_t, neg_t) -> sp.csr_matrix:
    """Sparse In[b, a] = volume flux from node a into node b (>= 0)."""
    pat = grid.pattern
    n = pat.n
    # pattern entries: (ra, rb), (rb, ra), (ta, tb), (tb, ta) -> row, col
    data = np.concatenate([np.zeros(n), neg_r.ravel(), pos_r.ravel(), neg_t.ravel(), pos_t.ravel()])
    # row a, col b holds the flux b -> a (neg); row b, col a holds a -> b (pos)
    return sp.csr_matrix((data, (pat.rows, pat.cols)), shape=(n, n))


def solve_energy(
    grid: PadGrid,
    conductance: Conductances,
    pressure_Pa,
    film_m,
    viscosity_Pa_s,
    g_r,
    g_theta,
    speed_rad_s: float,
    cavitated,
    inlet_temperature_K: float,
    rho_cp_J_m3K: float,
    shear_factor=1.0,
    carry_over: float = 0.0,
    second_order: bool = True,
    tolerance_K: float = 1e-9,
    max_iterations: int = 500,
    initial_temperature_K=None,
    wall_heat_transfer_W_m2K: float = 0.0,
    wall_temperature_K: float | None = None,
    oil_fluxes: tuple[np.ndarray, np.ndarray] | None = None,
    fill_fraction: np.ndarray | None = None,
    factor_cache: UpwindFactorCache | None = None,
) -> EnergySolution:
    """Temperature field of the film and its heat balance (see the module docstring).

    ρc_p ∇·(qT) = Φ on the Reynolds control volumes, upwind face temperatures; with
    ``second_order`` the faces get the TVD (minmod) correction, iterated as a deferred correction
    on the first-order upwind factorisation (Anderson-accelerated) until max|ΔT| <= tolerance_K,
    the carry-over leading-edge temperature T_LE = T_in + κ(T_trailing − T_in) updated in the
    same loop.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    conductance : Conductances
        Face conductances of the Reynolds solve.
    pressure_Pa, film_m, viscosity_Pa_s : numpy.ndarray
        p [Pa], h [m], μ [Pa·s].
    g_r, g_theta : numpy.ndarray
        Flow factors [m³/(Pa·s)].
    speed_rad_s : float
        Ω [rad/s].
    cavitated : numpy.ndarray
        Boolean cavitated set.
    inlet_temperature_K : float
        Oil supply temperature T_in [K].
    rho_cp_J_m3K : float
        Volumetric heat capacity ρc_p [J/(m³·K)].
    shear_factor : float or numpy.ndarray
        Couette shear factor C_f [-].
    carry_over : float
        Hot-oil carry-over κ in [0, 1) [-].
    second_order : bool
        TVD second-order face temperatures (else first-order upwind).
    tolerance_K : float
        max|ΔT| between deferred-correction sweeps [K].
    max_iterations : int
        Sweeps allowed.
    initial_temperature_K : numpy.ndarray, optional
        Warm start of the correction (inside the THD coupling).
    wall_heat_transfer_W_m2K : float
        α of a heat flux α(T − T_wall) to pad and collar together [W/(m²·K)]; 0 adiabatic.
    wall_temperature_K : float, optional
        T_wall [K]; default the inlet temperature.
    oil_fluxes : tuple of numpy.ndarray, optional
        Oil fluxes (radial, θ) [m³/s] of a mass-conserving film (:mod:`thrustdyn.pad.cavitation`),
        used as given; None: the Swift–Stieber film's fluxes, with the fill fractions of its
        cavitated nodes built here.
    fill_fraction : numpy.ndarray, optional
        Film fraction θ [-] of that mass-conserving film (with ``oil_fluxes``).
    factor_cache : UpwindFactorCache, optional
        The factor of an earlier, close operator (successive sweeps of a THD coupling), reused
        by defect correction (with ``second_order`` and ``initial_temperature_K``); the
        solution meets the same tolerance.

    Returns
    -------
    EnergySolution

    Raises
    ------
    ConvergenceError
        If the deferred correction does not settle in max_iterations sweeps.
    """
    if oil_fluxes is not None:
        f_r, f_t = oil_fluxes
        fill = fill_fraction
    else:
        q_r, q_t = face_fluxes(grid, conductance, pressure_Pa, film_m, speed_rad_s)
        fill = fill_fractions(grid, q_r, q_t, cavitated)
        if cavitated.any():  # oil fluxes carry the fill fraction of their upstream node
            f_r = np.where(q_r > 0.0, fill[:-1, :], fill[1:, :]) * q_r
            f_t = np.where(q_t > 0.0, fill[:, :-1], fill[:, 1:]) * q_t
        else:
            f_r, f_t = q_r, q_t
    pos_r, neg_r = _upwind_split(f_r)
    pos_t, neg_t = _upwind_split(f_t)
    f_out = np.zeros(grid.shape)
    f_in = np.zeros(grid.shape)
    f_out[:-1, :] += pos_r
    f_in[1:, :] += pos_r
    f_out[1:, :] += neg_r
    f_in[:-1, :] += neg_r
    f_out[:, :-1] += pos_t
    f_in[:, 1:] += pos_t
    f_out[:, 1:] += neg_t
    f_in[:, :-1] += neg_t
    edge = ~grid.interior
    imbalance = f_in - f_out  # edge nodes: leaves through the edge; interior: make-up deficit
    excess, deficit = _upwind_split(imbalance)
    edge_out = np.where(edge, excess, 0.0)
    edge_in = np.where(edge, deficit, 0.0)
    makeup_in = np.where(edge, 0.0, deficit)

    phi_w_m2 = fill * dissipation(
        grid, pressure_Pa, film_m, viscosity_Pa_s, speed_rad_s, g_r, g_theta, shear_factor
    )
    source = phi_w_m2 * grid.area_m2 / rho_cp_J_m3K  # [K·m³/s]

    inlet_in = np.zeros(grid.shape)  # through the leading edge (column 0)
    inlet_in[:, 0] = edge_in[:, 0]
    bath_in = edge_in - inlet_in
    diag = np.where(edge, f_out + edge_out, f_in)  # interior: make-up/sink at T_P cancel out
    t_wall = inlet_temperature_K if wall_temperature_K is None else wall_temperature_K
    wall = wall_heat_transfer_W_m2K * grid.area_m2 / rho_cp_J_m3K  # [m³/s]
    if wall_heat_transfer_W_m2K != 0.0:
        diag = diag + wall
    tiny = 1e-12 * max(float(diag.max()), 1e-300)
    diag = diag + tiny
    # the upwind operator: diag, −F into each node from its upstream neighbours
    operator = (diag, neg_r, pos_r, neg_t, pos_t)
    defect = None
    if factor_cache is not None and second_order and initial_temperature_K is not None:
        lu, defect = factor_cache.factor(operator)
    else:
        lu = _upwind_factor(*operator)
    base = source + bath_in * inlet_temperature_K + tiny * inlet_temperature_K
    if wall_heat_transfer_W_m2K != 0.0:
        base = base + wall * t_wall

    te_out = edge_out[:, -1]  # the trailing edge's outflows
    te_flow = float(np.sum(te_out))

    def trailing_mix(t):
        return float(te_out @ t[:, -1]) / te_flow if te_flow > 0 else float(t.max())

    carried = carry_over > 0.0  # the leading-edge temperature is an unknown too
    t_le = inlet_temperature_K  # leading-edge temperature used by the current solve
    temperature = None if initial_temperature_K is None else np.asarray(initial_temperature_K, dtype=float)
    if temperature is not None and carried:
        t_le = inlet_temperature_K + carry_over * (trailing_mix(temperature) - inlet_temperature_K)
    rhs_le = base + inlet_in * t_le
    change = np.inf
    mixer = Anderson(depth=6)
    if carried:
        x, f = np.empty(grid.shape[0] * grid.shape[1] + 1), np.empty(grid.shape[0] * grid.shape[1] + 1)
    tvd_correction = _TVDCorrection(f_r, f_t) if second_order else None
    for _ in range(max_iterations):
        rhs = rhs_le
        if second_order and temperature is not None:
            rhs = rhs - tvd_correction(temperature)
            if defect is not None:
                rhs = rhs - _apply_upwind(defect, temperature)
        new = lu.solve(rhs.ravel()).reshape(grid.shape)
        if not (second_order or carried):
            temperature = new
            break
        if carried:
            t_le_next = inlet_temperature_K + carry_over * (trailing_mix(new) - inlet_temperature_K)
        if temperature is None:
            temperature = new
            if carried:
                t_le = t_le_next
                rhs_le = base + inlet_in * t_le
            continue
        residual = new - temperature
        change = float(np.abs(residual).max())
        if carried:
            change = max(change, abs(t_le_next - t_le))
        if change <= tolerance_K:
            temperature = new  # consistent with t_le (the balance below uses it)
            break
        # accelerate the fixed point on T (and T_LE with carry-over)
        if carried:
            x[:-1] = temperature.ravel()
            x[-1] = t_le
            f[:-1] = residual.ravel()
            f[-1] = t_le_next - t_le
            nxt = mixer.step(x, f)
            temperature, t_le = nxt[:-1].reshape(grid.shape), float(nxt[-1])
            rhs_le = base + inlet_in * t_le
        else:
            temperature = mixer.step(temperature, residual)
    else:
        raise ConvergenceError("energy equation deferred correction", change, tolerance_K, max_iterations)

    heat_out = float(np.sum(excess * temperature))  # out through the edges and interior sinks
    heat_in = float(np.sum(inlet_in * t_le + bath_in * inlet_temperature_K + makeup_in * temperature))
    return EnergySolution(
        temperature_K=temperature,
        fill_fraction=fill,
        dissipation_W_m2=phi_w_m2,
        power_loss_W=grid.integrate(phi_w_m2),
        wall_heat_W=(rho_cp_J_m3K * float(np.sum(wall * (temperature - t_wall)))
                     if wall_heat_transfer_W_m2K != 0.0 else 0.0),
        heat_carried_W=rho_cp_J_m3K * (heat_out - heat_in),
        leading_edge_inflow_m3_s=float(np.sum(inlet_in)),
        side_outflow_m3_s=float(np.sum(edge_out[:, 1:-1][[0, -1], :])),
        trailing_outflow_m3_s=te_flow,
        leading_edge_temperature_K=float(t_le),
        trailing_temperature_K=trailing_mix(temperature),
        upwind_operator=operator,
    )


def implicit_heating_step(solution: EnergySolution, change: np.ndarray,
                          source_slope: np.ndarray) -> np.ndarray:
    """(A − D)⁻¹ A·δ: a THD sweep's temperature change δ = E(T) − T with the heating's
    dependence on the film temperature taken implicitly.

    A is the first-order upwind operator of the energy solve ``solution`` (the oil's transport)
    and D = ∂s/∂T <= 0 the derivative of each node's heat source s = φΦA/(ρc_p) with its own
    temperature (``source_slope`` [m³/s]; the shear heating's, C_f μU²/h through μ(T), at
    frozen film and flow). A·δ is the energy equation's residual at T (up to the second-order
    correction), and (A − D)⁻¹ solves its linearisation with the source's local feedback:
    the Newton step of the fixed point T = E(T) with the Jacobian approximated by A⁻¹D. The
    fixed point is unchanged (the step vanishes with δ); only the iteration towards it.

    Parameters
    ----------
    solution : EnergySolution
        The energy solve at T (its ``upwind_operator``).
    change : numpy.ndarray
        δ = E(T) − T [K], (n_r, n_θ).
    source_slope : numpy.ndarray
        D = ∂s/∂T [m³/s], (n_r, n_θ), <= 0 (a larger diagonal: a stable step).

    Returns
    -------
    numpy.ndarray
        The step [K], (n_r, n_θ).
    """
    diag, neg_r, pos_r, neg_t, pos_t = solution.upwind_operator
    residual = _apply_upwind(solution.upwind_operator, change)
    lu = _upwind_factor(diag - source_slope, neg_r, pos_r, neg_t, pos_t)
    return lu.solve(residual.ravel()).reshape(change.shape)
