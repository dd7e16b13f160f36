"""Mass-conserving cavitation (JFO) and a starved inlet on the pad's finite volumes.

Unknowns: the pressure p >= 0 in the full film and the void fraction s = 1 − θ >= 0 (θ the
film fraction, the share of the gap filled with oil) in the cavitated or starved film, with
the Jakobsson–Floberg–Olsson complementarity p·s = 0 (Elrod–Adams in the p–θ form of
Giacopini et al. 2010). The oil carried by the collar through a θ-face is the Couette flux of
the film content, (Ω r Δr/2)(h̄_{j+½} − s_j h_j) with the void of the upstream node j
(upwind; Ω > 0), plus the Poiseuille flux −K_θ Δp, and −K_r Δp through the radial faces.
Over each interior control volume the oil balance is

    (L p)_ij − (D s)_ij + g_i σ δ_{j,1} = b_ij,
    (D s)_ij = (Ω r_i Δr/2)(h_ij s_ij − h_{i,j−1} s_{i,j−1}) + (∂h/∂t)_ij r_i Δr Δθ s_ij,

with L, b the Swift–Stieber operator and right-hand side of ``pad/reynolds.py`` (so that where
s = 0 the balance is exactly today's flooded Reynolds equation), g_i = (Ω r_i Δr/2) h̄_{i,½},
and σ the void of the oil layer reaching the leading edge (inlet fill fraction θ_in = 1 − σ).
The squeeze term stores θ ∂h/∂t (quasi-static film fraction).

Starved inlet: the oil reaching the leading edge is Q_avail (``pad/supply.py``). The leading
edge void σ >= 0 is complementary to Q_avail − Q_LE >= 0, Q_LE the leading-edge inflow
Σ_i c_i [(Ω r_i Δr/2)(1 − σ) h̄_{i,½} − K_{θ,i,½} p_{i,1}]: either the pad draws less than
arrives (σ = 0, the flooded solution; the groove keeps the rest) or it takes all of it
(σ > 0, Q_LE = Q_avail, and the film starts at a meniscus where s falls to 0).

The radial distribution of that oil (``OilSupply.inlet_layer``, ``pad/supply.py``) is one of:

- "film-fraction": one void σ for every row, i.e. the layer is the film fraction θ_in of the
  local leading-edge gap at every radius (the scalar border above);
- "uniform-thickness": the collar brings a layer of uniform content h_in across the pad's
  radial width, the flat gap the oil fills, h_in = h_sat = Q_avail/Σ_i c_i (Ω r_i Δr/2)
  (``saturated_film_m``). Each row has its own void σ_i >= 0, complementary to
  (Ω r_i Δr/2) h_in − Q_LE,i >= 0 (Q_LE,i = (Ω r_i Δr/2)(1 − σ_i) h̄_{i,½} − K_{θ,i,½} p_{i,1}):
  a row whose gap is wider than the layer draws all of it and starts at a meniscus, a row
  whose gap the layer overfills draws its flooded demand and rejects the rest (to the groove
  and the sides). A starved row's leading-edge flux is then fixed (a Neumann edge), so σ_i is
  eliminated in its first node's balance and the node matrix keeps its 5-point pattern; the
  side-edge strips carry min(h_in, h). This is the inlet layer of the starvation literature
  (Chevalier, Lubrecht, Cann, Colin & Dalmaz 1998, J. Tribol. 120, 126–133: a layer of given
  thickness h_oil ahead of the contact; Damiens, Venner, Cann & Lubrecht 2004, J. Tribol. 126,
  105–111, for non-uniform layers).

The complementarity system (p, s, σ) is solved by a primal–dual active set (semismooth Newton on
min(p, s) = 0), each step one banded LU of the 5-point node matrix (``pad/banded.py``)
with the one-row, one-column border eliminated by blocks.

References
----------
Jakobsson, B., Floberg, L. (1957), The finite journal bearing considering vaporization,
Trans. Chalmers Univ. Tech. 190. Olsson, K.-O. (1965), Cavitation in dynamically loaded
bearings, Trans. Chalmers Univ. Tech. 308. Elrod, H.G. (1981), A cavitation algorithm,
J. Lubr. Technol. 103, 350–354. Giacopini, M., Fowell, M.T., Dini, D., Strozzi, A. (2010),
A mass-conserving complementarity formulation to study lubricant films in the presence of
cavitation, J. Tribol. 132, 041702.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import ConvergenceError
from thrustdyn.pad.banded import BandedLU
from thrustdyn.pad.grid import PadGrid
from thrustdyn.pad.reynolds import ROUNDOFF, Conductances, face_mean_theta


class _BorderedLU:
    """LU of the bordered (n + 1) system; solve() takes and returns the n node entries
    (border entry 0), ``raw`` is the factorisation of the whole system (its ``solve`` takes
    and returns n + 1 entries)."""

    def __init__(self, lu, n: int):
        self.raw, self._n = lu, n

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        rhs = np.asarray(rhs, dtype=float)
        pad = np.zeros((1,) + rhs.shape[1:])
        return self.raw.solve(np.concatenate([rhs, pad]))[: self._n]


class _BorderedBand:
    """The bordered system [[A, g], [cᵀ, d]] by block elimination on a banded LU of the
    5-point node matrix A (``pad/banded.py``): A y = g once, then per right-hand side
    (r, r_n): A x₀ = r, σ = (r_n − cᵀx₀)/(d − cᵀy), x = x₀ − σ y.

    The node matrix is, with the void columns negated, a Z-matrix of positive diagonal and
    weak column diagonal dominance (strict next to the Dirichlet edges): nonsingular, and LU
    with partial pivoting is stable on it. The border is one row and one column, so this is
    the same linear system as the sparse LU of the whole, to round-off.
    """

    def __init__(self, lu: BandedLU, g: np.ndarray, c: np.ndarray, d: float):
        self._lu, self._c, self._g = lu, c, g
        # with no border row coupling (c = 0: a fed inlet, or the uniform layer's rows)
        # d − cᵀy = d, and A y = g is solved only for a right-hand side with r_n != 0
        self._coupled = bool(np.any(c))
        self._y = lu.solve(g) if self._coupled else None
        self._den = d - float(c @ self._y) if self._coupled else float(d)
        if self._den == 0.0 or not np.isfinite(self._den):
            raise ConvergenceError("bordered banded LU", float("nan"), 0.0, 1,
                                   "singular inlet-void border")

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """x (n + 1 entries, or (n + 1, k)) of the bordered system."""
        rhs = np.asarray(rhs, dtype=float)
        x0 = self._lu.solve(rhs[:-1])
        sigma = (rhs[-1] - self._c @ x0) / self._den
        if self._y is None and np.any(sigma):
            self._y = self._lu.solve(self._g)
        if self._y is not None:
            x0 = x0 - (np.multiply.outer(self._y, sigma) if x0.ndim == 2 else self._y * sigma)
        return np.concatenate([x0, np.atleast_1d(sigma)[None, ...] if x0.ndim == 2 else [sigma]])


@dataclass(frozen=True, eq=False)
class MassConservingSolution:
    """Pressure, void and film fraction of the mass-conserving film, its oil fluxes and LU.

    Attributes
    ----------
    pressure_Pa : ndarray (n_r, n_θ)
        p >= 0 (0 on the edges and in the cavity).
    contact : ndarray of bool
        Interior nodes of the cavitated or starved film (p = 0, unknown s).
    void : ndarray
        s = 1 − θ on the interior nodes (0 on the full film).
    film_fraction : ndarray
        θ on every node: 1 − s inside, the inlet fill fraction on the leading edge and on the
        side edges, the upstream node's θ on the trailing edge.
    inlet_void : float
        σ = 1 − θ_in, void of the oil layer reaching the leading edge.
    oil_flux_r_m3_s, oil_flux_theta_m3_s : ndarray
        Oil fluxes through the radial faces (n_r−1, n_θ) and θ-faces (n_r, n_θ−1) [m³/s]
        (edge strips with their half widths), conservative: their net outflow balances each
        interior control volume with its squeeze storage θ ∂h/∂t.
    leading_edge_inflow_m3_s : float
        Σ of the θ-fluxes through the leading edge [m³/s].
    multiplier : ndarray
        The complementarity multiplier of p >= 0 on the interior nodes: the void s (the same
        array as ``void``).
    free : ndarray of bool
        Interior nodes of the full film (p unknown).
    lu : object
        The factorisation of the full-film operator on the free nodes (reused by
        :meth:`solve_free`).
    iterations : int
        Active-set iterations.
    film_m : ndarray (n_r, n_θ)
        Film thickness of the solve [m].
    inlet_starved : bool
        Whether the inlet void σ is an unknown (leading-edge inflow equal to the oil available)
        rather than 0.
    couette_weight : ndarray (n_r, 1)
        Ω·r_i·Δr/2 of each row [m²/s].
    cell_area_m2 : ndarray
        r·Δr·Δθ of each node (the storage of the squeeze term) [m²].
    row_widths : ndarray
        c_i of each row: 1, ½ on the side edges [-].
    inlet_layer_m : float or None
        h_in of a uniform-thickness inlet layer [m]; None: the film-fraction inlet.
    inlet_voids : ndarray (n_r,)
        σ_i of each row's inlet (all σ for the film-fraction inlet) [-].
    starved_rows : ndarray of bool (n_r,)
        Interior rows whose inlet void is an unknown of the uniform-thickness inlet (their
        leading-edge flux is the layer's); all False otherwise.
    """

    pressure_Pa: np.ndarray
    contact: np.ndarray
    multiplier: np.ndarray
    void: np.ndarray
    film_fraction: np.ndarray
    inlet_void: float
    oil_flux_r_m3_s: np.ndarray
    oil_flux_theta_m3_s: np.ndarray
    leading_edge_inflow_m3_s: float
    free: np.ndarray
    lu: object
    iterations: int
    film_m: np.ndarray
    inlet_starved: bool  # σ is an unknown (Q_LE = Q_avail) rather than 0
    couette_weight: np.ndarray  # Ω r_i Δr/2 (n_r, 1)
    cell_area_m2: np.ndarray  # r Δr Δθ (storage of the squeeze term)
    row_widths: np.ndarray  # c_i: 1, ½ on the side edges
    inlet_layer_m: float | None = None
    inlet_voids: np.ndarray | None = None
    starved_rows: np.ndarray | None = None

    @property
    def inlet_fill_fraction(self) -> float:
        """θ_in = 1 − σ (1 when the inlet is flooded; for the uniform-thickness inlet the
        share of the leading edge's full-film Couette flow the rows' layers fill)."""
        return 1.0 - self.inlet_void

    def _raw_solve(self, node_rhs: list[np.ndarray], border: list[float]) -> np.ndarray:
        """x (n + 1, k) of the bordered system for k right-hand sides (node fields, border)."""
        interior = self.contact | self.free
        stacked = np.stack([np.append(np.where(interior, r, 0.0).ravel(), e)
                            for r, e in zip(node_rhs, border)], axis=1)
        return self.lu.raw.solve(stacked)

    def _solve_nodes(self, node_rhs: list[np.ndarray], border: list[float]) -> list[np.ndarray]:
        shape = self.film_m.shape
        x = self._raw_solve(node_rhs, border)[:-1]
        return [np.where(self.free, x[:, k].reshape(shape), 0.0) for k in range(len(node_rhs))]

    def solve_free(self, rhs: np.ndarray) -> np.ndarray:
        """dp of a right-hand side perturbation rhs on every interior row (cavity rows
        included), at fixed active sets and fixed film."""
        return self._solve_nodes([rhs], [0.0])[0]

    def squeeze_response(self, squeeze_rhs_unit: np.ndarray, squeeze_field=1.0) -> np.ndarray:
        """dp/dq̇ for a squeeze ∂h/∂t = squeeze_field·q̇: right-hand side squeeze_rhs_unit
        (−squeeze_field·r Δr Δθ) plus the change of the cavity's stored content,
        d(D s) = squeeze_field·A s."""
        extra = self.cell_area_m2 * self.void * squeeze_field
        return self._solve_nodes([squeeze_rhs_unit + extra], [0.0])[0]

    def _solve_with_void(self, node_rhs: list[np.ndarray], border: list[float]):
        """Like :meth:`_solve_nodes`, also returning the inlet void change δσ of each."""
        shape = self.film_m.shape
        x = self._raw_solve(node_rhs, border)
        fields = [np.where(self.free, x[:-1, k].reshape(shape), 0.0) for k in range(len(node_rhs))]
        return fields, x[-1]

    def inlet_void_sensitivities(self, base_rhs: list[np.ndarray], dh_fields: list[np.ndarray],
                                 d_conductances: list[Conductances],
                                 squeeze_rhs_units: list[np.ndarray] = (),
                                 squeeze_fields: list = ()) -> np.ndarray:
        """Quasi-static δσ of a starved inlet for film perturbations (as
        :meth:`pressure_sensitivities`) and squeeze rates (as :meth:`squeeze_response`), at
        fixed active sets and fixed oil reaching the leading edge.

        Returns
        -------
        numpy.ndarray
            δσ per unit of each perturbation, film changes first.
        """
        if not self.inlet_starved:
            raise ValueError("the inlet is not starved: its void is held at 0")
        nodes, border = self._film_rhs(base_rhs, dh_fields, d_conductances, squeeze_rhs_units,
                                       squeeze_fields)
        return np.asarray(self._solve_with_void(nodes, border)[1], dtype=float)

    def void_sensitivities(self, base_rhs: list[np.ndarray], dh_fields: list[np.ndarray],
                           d_conductances: list[Conductances],
                           squeeze_rhs_units: list[np.ndarray] = (),
                           squeeze_fields: list = ()) -> np.ndarray:
        """Quasi-static δs of the cavitated and starved nodes for film perturbations (as
        :meth:`pressure_sensitivities`) and squeeze rates (as :meth:`squeeze_response`), at
        fixed active sets and fixed oil reaching the leading edge.

        Returns
        -------
        numpy.ndarray
            Shape ``(n_perturbations, n_r, n_θ)``: δs per unit of each perturbation, film
            changes first; 0 off the cavitated set.
        """
        nodes, border = self._film_rhs(base_rhs, dh_fields, d_conductances, squeeze_rhs_units,
                                       squeeze_fields)
        return np.stack(self._solve_all(nodes, border)[1])

    def unit_source_responses(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(δp, δs) of a unit oil source [m³/s] in the balance of each given node, at fixed
        active sets, film and oil reaching the leading edge.

        Parameters
        ----------
        nodes : numpy.ndarray of bool
            Mask of ``film_m.shape``: the nodes whose balance gets the source (k of them,
            in C order).

        Returns
        -------
        dp, ds : numpy.ndarray
            Shape ``(k, n_r, n_θ)`` each: pressure [Pa] on the full film and void [-] on the
            cavitated set, per m³/s of source in node k's balance (left-hand side form: the
            source enters as a right-hand side of +1).
        """
        index = np.flatnonzero(np.asarray(nodes, bool).ravel())
        rhs = []
        for k in index:
            unit = np.zeros(self.film_m.size)
            unit[k] = 1.0
            rhs.append(unit.reshape(self.film_m.shape))
        p, s = self._solve_all(rhs, [0.0] * len(rhs))
        return np.stack(p), np.stack(s)

    def _solve_all(self, node_rhs: list[np.ndarray], border: list[float]):
        """Pressure fields on the full film and void fields on the cavitated set."""
        shape = self.film_m.shape
        x = self._raw_solve(node_rhs, border)[:-1]
        return ([np.where(self.free, x[:, k].reshape(shape), 0.0) for k in range(len(node_rhs))],
                [np.where(self.contact, x[:, k].reshape(shape), 0.0) for k in range(len(node_rhs))])

    def inlet_strip(self) -> np.ndarray:
        """The starved inlet strip: in each row fed by a uniform-thickness layer that starves
        (``starved_rows``), the cavitated nodes upstream of the row's first full-film node
        (the whole row when it has none). Mask of ``film_m.shape``; all False for the
        film-fraction inlet."""
        strip = np.zeros(self.film_m.shape, dtype=bool)
        if self.starved_rows is None:
            return strip
        for i in np.flatnonzero(self.starved_rows):
            full = np.flatnonzero(self.free[i, 1:-1])
            end = 1 + (full[0] if full.size else self.film_m.shape[1] - 2)
            strip[i, 1:end] = self.contact[i, 1:end]
        return strip

    def unit_void_response(self) -> tuple[np.ndarray, float]:
        """(δp, δσ) of a unit change of the oil reaching the leading edge [per m³/s], at fixed
        active sets and film: with it a response at fixed σ, or with σ lagging its quasi-static
        value, is the quasi-static one minus a multiple of this (``pad.dynamics.FillLag``)."""
        if not self.inlet_starved:
            raise ValueError("the inlet is not starved: its void is held at 0")
        fields, sigma = self._solve_with_void([np.zeros(self.film_m.shape)], [1.0])
        return fields[0], float(sigma[0])

    def _film_rhs(self, base_rhs, dh_fields, d_conductances, squeeze_rhs_units=(),
                  squeeze_fields=()):
        """Right-hand sides (node fields, border rows) of film perturbations and, after them,
        of squeeze rates (their unit rhs plus the void's storage A·s·∂h/∂t, border 0)."""
        w, s, sigma = self.couette_weight, self.void, self.inlet_void
        p = self.pressure_Pa
        nodes, border = [], []
        for base, dh, dc in zip(base_rhs, dh_fields, d_conductances):
            ws = w * dh * s
            extra = ws.copy()
            extra[:, 1:] -= ws[:, :-1]
            dh_le = 0.5 * (dh[:, 0] + dh[:, 1])
            if self.inlet_layer_m is not None:
                # a starved row's leading-edge flux is the layer's, whatever the film: the
                # base's Couette and Poiseuille changes through that face cancel
                rows = self.starved_rows
                extra[rows, 1] -= w[rows, 0] * dh_le[rows] - dc.theta[rows, 0] * p[rows, 1]
                nodes.append(base + extra)
                border.append(0.0)
                continue
            extra[:, 1] -= sigma * w[:, 0] * dh_le
            nodes.append(base + extra)
            if self.inlet_starved:
                dq_c = float(np.sum(self.row_widths * w[:, 0] * dh_le))
                border.append(-(1.0 - sigma) * dq_c + float(np.sum(dc.theta[1:-1, 0] * p[1:-1, 1])))
            else:
                border.append(0.0)
        nodes += [u + self.cell_area_m2 * self.void * f
                  for u, f in zip(squeeze_rhs_units, squeeze_fields)]
        border += [0.0] * len(squeeze_rhs_units)
        return nodes, border

    def pressure_sensitivities(self, base_rhs: list[np.ndarray], dh_fields: list[np.ndarray],
                               d_conductances: list[Conductances]) -> list[np.ndarray]:
        """Exact dp for film perturbations dh at fixed active sets and viscosity.

        A(h) x = r(h), x = (p_F, s_C, σ): A dx = dr − dA x. base_rhs is the Swift–Stieber part
        db − dL p; added here: the void flux d(D s) = w (dh s − dh_{j−1} s_{j−1}), the inlet
        term −w dh̄_½ σ in the rows next to the leading edge and, when the inlet is starved,
        the border row −(1 − σ) dQ_c + Σ dK_{θ,½} p_{i,1}.
        """
        return self._solve_nodes(*self._film_rhs(base_rhs, dh_fields, d_conductances))


def _couette_weight(grid: PadGrid, speed_rad_s: float) -> np.ndarray:
    """Ω r_i Δr/2 per row, shape (n_r, 1) [m²/s]."""
    return (0.5 * speed_rad_s * grid.dr_m * grid.r_m)[:, None]


def leading_edge_couette_m3_s(grid: PadGrid, film_m: np.ndarray, speed_rad_s: float) -> float:
    """Couette flow of a full film through the leading edge, Q_c = Σ_i c_i (Ω r_i Δr/2) h̄_{i,½}.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    film_m : numpy.ndarray
        Film thickness h [m], (n_r, n_θ).
    speed_rad_s : float
        Collar speed Ω [rad/s].

    Returns
    -------
    float
        Q_c [m³/s], what a fully filled inlet layer carries in.
    """
    w = _couette_weight(grid, speed_rad_s)[:, 0]
    return float(np.sum(grid.c_r * w * 0.5 * (film_m[:, 0] + film_m[:, 1])))


def saturated_film_m(grid: PadGrid, flow_m3_s: float, speed_rad_s: float) -> float:
    """The flat film a leading-edge flow just fills: Q = Σ_i c_i (Ω r_i Δr/2) h_sat.

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    flow_m3_s : float
        Oil reaching the leading edge Q_avail [m³/s].
    speed_rad_s : float
        Collar speed Ω [rad/s].

    Returns
    -------
    float
        h_sat [m] (≈ 2Q/(Ω r_m B)): a pad fed Q carries no film thicker than this where it
        starts to carry load (the Couette flux of a full film of h_sat is Q).
    """
    w = _couette_weight(grid, speed_rad_s)[:, 0]
    return float(flow_m3_s / np.sum(grid.c_r * w))


def layer_demand_m3_s(grid: PadGrid, c: Conductances, pressure_Pa: np.ndarray,
                      film_m: np.ndarray, speed_rad_s: float) -> float:
    """The smallest supply whose uniform-thickness layer floods every row of a flooded film.

    Each interior row of a flooded inlet draws Q_i = (Ω r_i Δr/2) h̄_{i,½} − K_{θ,i,½} p_{i,1};
    a layer of content h_in brings (Ω r_i Δr/2) h_in to it, so every row is fed when
    h_in >= max_i Q_i/(Ω r_i Δr/2), i.e. a supply of that layer, max_i(...)·Σ_i c_i (Ω r_i Δr/2).

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    c : Conductances
        Face conductances of the film.
    pressure_Pa : numpy.ndarray
        The flooded film's pressure [Pa].
    film_m : numpy.ndarray
        Film thickness h [m].
    speed_rad_s : float
        Collar speed Ω [rad/s].

    Returns
    -------
    float
        The supply [m³/s] at which the uniform-thickness inlet starts to starve (>= the
        flooded demand, equal when every row draws the same layer).
    """
    w = _couette_weight(grid, speed_rad_s)[:, 0]
    h_le = 0.5 * (film_m[:, 0] + film_m[:, 1])
    drawn = w[1:-1] * h_le[1:-1] - c.theta[1:-1, 0] * pressure_Pa[1:-1, 1]
    return float(np.max(drawn / w[1:-1]) * np.sum(grid.c_r * w))


def solve_mass_conserving(
    grid: PadGrid,
    c: Conductances,
    b: np.ndarray,
    film_m: np.ndarray,
    speed_rad_s: float,
    squeeze_m_s,
    available_flow_m3_s: float | None = None,
    contact: np.ndarray | None = None,
    max_iterations: int = 200,
    inlet_starved: bool = False,
    inlet_layer: str = "film-fraction",
    starved_rows: np.ndarray | None = None,
) -> MassConservingSolution:
    """p >= 0, s >= 0, p·s = 0 and the inlet condition, by a primal–dual active set.

    Parameters
    ----------
    grid, c, b
        Grid, face conductances and Swift–Stieber right-hand side (``pad/reynolds.py``).
    film_m : ndarray (n_r, n_θ)
        Film thickness h [m].
    speed_rad_s : float
        Ω > 0 [rad/s].
    squeeze_m_s : float or ndarray
        ∂h/∂t [m/s].
    available_flow_m3_s : float or None
        Oil reaching the leading edge Q_avail [m³/s]; None: flooded inlet (σ = 0).
    contact : ndarray of bool, optional
        Warm start of the cavitated set.
    max_iterations : int
        Active-set iterations.
    inlet_starved : bool
        Hold the inlet starved: σ an unknown of Q_LE = Q_avail whatever its sign, instead of
        complementary to Q_avail − Q_LE. A starved pad close to its flat limit has σ → 0⁺
        (the layer nearly fills the gap), where the complementarity's switch between the
        starved and the fed inlet is a kink of the pad's moments; a Newton on the tilts holding
        the inlet starved is smooth there, and its converged state is the complementarity's
        solution when σ >= 0 (the caller checks it). Needs ``available_flow_m3_s``. Only with
        the film-fraction inlet.
    inlet_layer : {"film-fraction", "uniform-thickness"}
        Radial distribution of the oil reaching the leading edge (module docstring): one film
        fraction of the local gap, or a layer of uniform content h_in = h_sat (each row its
        own complementarity).
    starved_rows : ndarray of bool, optional
        Warm start of the uniform layer's starved interior rows, shape (n_r − 2,) (a nearby
        solution's ``starved_rows[1:-1]``); default: the rows whose leading-edge gap is wider
        than the layer. Only the active set's start: the solution does not depend on it.

    Returns
    -------
    MassConservingSolution

    Raises
    ------
    ConvergenceError
        If the active sets keep changing.
    """
    shape = grid.shape
    pat = grid.pattern
    n = pat.n
    interior = grid.interior
    squeeze = np.broadcast_to(np.asarray(squeeze_m_s, dtype=float), shape)
    w = _couette_weight(grid, speed_rad_s) * np.ones(shape)  # Ω r Δr/2 on every node
    wh = (w * film_m).ravel()
    store = (squeeze * grid.r2d * grid.dr_m * grid.dtheta_rad).ravel()  # (∂h/∂t) r Δr Δθ
    h_le = 0.5 * (film_m[:, 0] + film_m[:, 1])
    q_couette = leading_edge_couette_m3_s(grid, film_m, speed_rad_s)
    starved_possible = available_flow_m3_s is not None
    contact = np.zeros(shape, dtype=bool) if contact is None else (contact & interior)
    if inlet_layer not in ("film-fraction", "uniform-thickness"):
        raise ValueError(f"unknown inlet_layer {inlet_layer!r}")
    layer = starved_possible and inlet_layer == "uniform-thickness"
    if layer:  # per-row inlets fed by a uniform layer h_in (module docstring)
        h_in = saturated_film_m(grid, available_flow_m3_s, speed_rad_s)
        starved_possible = inlet_starved = False
        rows = (h_le[1:-1] > h_in) if starved_rows is None else np.array(starved_rows, dtype=bool)
        q_row = w[1:-1, 0] * h_in  # what the layer brings to each interior row
    else:
        h_in, rows = None, np.zeros(shape[0] - 2, dtype=bool)
    sigma_active = starved_possible and (inlet_starved or available_flow_m3_s < q_couette)
    diag_l = np.zeros(shape)
    diag_l[:-1, :] += c.radial
    diag_l[1:, :] += c.radial
    diag_l[:, :-1] += c.theta
    diag_l[:, 1:] += c.theta
    diag_l = diag_l.ravel()
    n_r, n_t = pat.n_radial, pat.n_theta_faces
    ra, rb = pat.rows[n:n + n_r], pat.cols[n:n + n_r]
    ta, tb = pat.rows[n + 2 * n_r:n + 2 * n_r + n_t], pat.cols[n + 2 * n_r:n + 2 * n_r + n_t]
    kr, kt = c.radial.ravel(), c.theta.ravel()
    inner = interior.ravel()
    first = np.arange(n).reshape(shape)[1:-1, 1]  # interior nodes next to the leading edge
    k_le = c.theta[1:-1, 0]
    n_radial_shape, n_theta_shape = (shape[0] - 1, shape[1]), (shape[0], shape[1] - 1)
    g_col = w[1:-1, 0] * h_le[1:-1]
    rhs = np.append(np.where(interior, b, 0.0).ravel(), 0.0)
    for iteration in range(1, max_iterations + 1):
        full = (interior & ~contact).ravel()
        cav = contact.ravel()
        # the node matrix A by its 5-point blocks: diagonal, radial (i,j)->(i+1,j) and back,
        # θ (i,j)->(i,j+1) and back
        diag = np.where(full, diag_l, np.where(cav, -(wh + store), 1.0)).reshape(shape)
        radial_up = np.where(inner[ra] & full[rb], -kr, 0.0).reshape(n_radial_shape)
        radial_down = np.where(inner[rb] & full[ra], -kr, 0.0).reshape(n_radial_shape)
        theta_up = np.where(inner[ta] & full[tb], -kt, 0.0).reshape(n_theta_shape)
        # row (i, j+1), column (i, j): Poiseuille if (i, j) is full film, the void carried
        # downstream if it is cavitated
        theta_down = (np.where(inner[tb] & full[ta], -kt, 0.0)
                      + np.where(inner[tb] & cav[ta], wh[ta], 0.0)).reshape(n_theta_shape)
        # border: inlet void σ in the rows next to the leading edge, and its own row
        g_vec = np.zeros(n)
        g_vec[first] = g_col
        c_vec = np.zeros(n)
        if sigma_active:
            c_vec[first] = np.where(full[first], -k_le, 0.0)
        rhs[n] = available_flow_m3_s - q_couette if sigma_active else 0.0
        step_rhs = rhs
        if layer:
            # a starved row: σ_i = (G_i − q_i − K_i p_i1)/G_i eliminated in its first node
            # (G_i = g_col, its full-film Couette inflow): the leading-edge face's Poiseuille
            # conductance leaves the diagonal and G_i − q_i the right-hand side
            f_rows = first[rows]
            diag.ravel()[f_rows] -= np.where(full[f_rows], k_le[rows], 0.0)
            step_rhs = rhs.copy()
            step_rhs[f_rows] -= g_col[rows] - q_row[rows]
        lu = _BorderedBand(BandedLU(diag, radial_up, radial_down, theta_up, theta_down),
                           np.zeros(n) if layer else g_vec, c_vec,
                           -q_couette if sigma_active else 1.0)
        x = lu.solve(step_rhs)
        sigma = float(x[n]) if sigma_active else 0.0
        field = x[:n].reshape(shape)
        p = np.where(interior & ~contact, field, 0.0)
        s = np.where(contact, field, 0.0)
        p_eps = ROUNDOFF * max(float(np.max(np.abs(p))), 1e-300)
        new_contact = interior & ((~contact & (p < -p_eps)) | (contact & (s > -ROUNDOFF)))
        new_sigma = sigma_active
        new_rows = rows
        if layer:
            drawn = g_col - k_le * p[1:-1, 1]  # each row's inflow with a full inlet
            sigma_rows = np.where(rows, (drawn - q_row) / g_col, 0.0)
            new_rows = np.where(rows, sigma_rows > -ROUNDOFF, drawn > q_row * (1.0 + ROUNDOFF))
        if starved_possible and not inlet_starved:
            if sigma_active:
                new_sigma = sigma > -ROUNDOFF
            else:
                q_le = q_couette - float(np.sum(k_le * p[1:-1, 1]))
                new_sigma = q_le > available_flow_m3_s * (1.0 + ROUNDOFF)
        if (np.array_equal(new_contact, contact) and new_sigma == sigma_active
                and np.array_equal(new_rows, rows)):
            if layer:
                return _solution(grid, c, film_m, speed_rad_s, np.maximum(p, 0.0), s,
                                 np.maximum(sigma_rows, 0.0), contact, _BorderedLU(lu, n),
                                 iteration, False, h_in, rows)
            return _solution(grid, c, film_m, speed_rad_s, np.maximum(p, 0.0), s,
                             sigma if inlet_starved else max(sigma, 0.0), contact,
                             _BorderedLU(lu, n), iteration, sigma_active)
        contact, sigma_active, rows = new_contact, new_sigma, new_rows
    raise ConvergenceError("mass-conserving cavitation active set", float(max(-p.min(initial=0.0), 0.0)),
                           0.0, max_iterations, "cavitated set or inlet condition still changing")


def _solution(grid, c, film_m, speed_rad_s, p, s, sigma, contact, lu, iterations, starved,
              h_in=None, rows=None):
    w = _couette_weight(grid, speed_rad_s)
    h_face = face_mean_theta(film_m)
    # void content carried through each θ-face by the upstream node
    void = s * film_m
    carried = np.empty_like(h_face)
    carried[:, 1:] = void[:, 1:-1]
    theta = 1.0 - s
    if h_in is None:
        sigmas = np.full(film_m.shape[0], float(sigma))
        carried[:, 0] = sigma * h_face[:, 0]
        carried[[0, -1], :] = sigma * h_face[[0, -1], :]  # side-edge strips keep the inlet layer
        theta[:, 0] = 1.0 - sigma
        theta[[0, -1], :] = 1.0 - sigma
        starved_rows = np.zeros(film_m.shape[0], dtype=bool)
    else:  # per-row voids; the side-edge strips carry min(h_in, h) of the layer
        h_le = h_face[:, 0]
        sigmas = np.concatenate([[max(0.0, 1.0 - h_in / h_le[0])], sigma,
                                 [max(0.0, 1.0 - h_in / h_le[-1])]])
        carried[:, 0] = sigmas * h_le
        carried[[0, -1], :] = np.maximum(h_face[[0, -1], :] - h_in, 0.0)
        theta[:, 0] = 1.0 - sigmas
        theta[[0, -1], :] = np.minimum(1.0, h_in / film_m[[0, -1], :])
        starved_rows = np.concatenate([[False], rows, [False]])
        weights = grid.c_r * w[:, 0] * h_le
        sigma = float(np.sum(weights * sigmas) / np.sum(weights))  # the flow-weighted mean void
    q_t = (w * (h_face - carried) - c.theta * (p[:, 1:] - p[:, :-1])) * grid.c_r[:, None]
    q_r = -c.radial * (p[1:, :] - p[:-1, :]) * grid.c_theta[None, :]
    theta[1:-1, -1] = theta[1:-1, -2]
    free = grid.interior & ~contact
    return MassConservingSolution(
        pressure_Pa=p, contact=contact.copy(), multiplier=s, void=s, film_fraction=theta,
        inlet_void=float(sigma), oil_flux_r_m3_s=q_r, oil_flux_theta_m3_s=q_t,
        leading_edge_inflow_m3_s=float(np.sum(q_t[:, 0])), free=free, lu=lu,
        iterations=iterations, film_m=film_m, inlet_starved=bool(starved), couette_weight=w,
        cell_area_m2=grid.r2d * grid.dr_m * grid.dtheta_rad, row_widths=grid.c_r,
        inlet_layer_m=None if h_in is None else float(h_in), inlet_voids=sigmas,
        starved_rows=starved_rows,
    )


def wetted_arc_rad(grid: PadGrid, film_fraction: np.ndarray, contact: np.ndarray) -> float:
    """Mean over the interior radii of the arc from the meniscus to the trailing edge.

    The meniscus of a row is its first full-film node: the leading edge when the inlet is
    filled (θ_in = 1), else the first interior node with p > 0 (a row without any is dry, 0).

    Parameters
    ----------
    grid : PadGrid
        The pad grid.
    film_fraction : numpy.ndarray
        Film fraction θ [-] (its leading-edge column is the inlet fill fraction).
    contact : numpy.ndarray
        Boolean cavitated or starved set.

    Returns
    -------
    float
        Wetted arc [rad] (the pad angle when the inlet is filled).
    """
    beta = float(grid.theta_rad[-1])
    arcs = []
    for i in range(1, grid.shape[0] - 1):
        if film_fraction[i, 0] >= 1.0:
            arcs.append(beta)
            continue
        full = np.flatnonzero(~contact[i, 1:-1])
        arcs.append(beta - float(grid.theta_rad[1 + full[0]]) if full.size else 0.0)
    return float(np.mean(arcs))


def flooded_demand_m3_s(grid: PadGrid, c: Conductances, b: np.ndarray, film_m: np.ndarray,
                        speed_rad_s: float, squeeze_m_s, contact=None) -> float:
    """Leading-edge inflow the same film draws with a flooded inlet (the flooded demand).

    Parameters
    ----------
    grid, c, b
        Grid, face conductances and Swift–Stieber right-hand side of the film.
    film_m : numpy.ndarray
        Film thickness h [m].
    speed_rad_s : float
        Collar speed Ω [rad/s].
    squeeze_m_s : float or numpy.ndarray
        ∂h/∂t [m/s].
    contact : numpy.ndarray, optional
        Warm start of the cavitated set.

    Returns
    -------
    float
        Flooded demand [m³/s], the flow a supply is compared with.
    """
    return solve_mass_conserving(grid, c, b, film_m, speed_rad_s, squeeze_m_s, None,
                                 contact).leading_edge_inflow_m3_s
