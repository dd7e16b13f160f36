"""Linearised Reynolds equation about a solved film: pressure sensitivities and generalised forces.

The pad's generalised coordinates are q = (h_p, pitch, roll), the film at the pivot and the two
tilts, with the film h = h_p + pitch·r sin(θ_p − θ) + roll·(r cos(θ_p − θ) − r_p) + offset; the
generalised film forces conjugate to them are

    Q = ∫ p ∂h/∂q dA = (W, M_pitch, M_roll)   [N, N·m, N·m].

On a fixed cavitation set the discrete Reynolds equation A(h) p = b(h, ∂h/∂t) is linear in p, so
a film change δh or a squeeze field δ(∂h/∂t) moves the pressure by the exact

    δp = A_FF⁻¹ (δb − δA·p),

one back-substitution per perturbation with the factorisation of the solve. At frozen viscosity
δA comes from the flow factors, δG/G = (d ln G/d ln h)·δh/h (3 laminar; with the turbulent
option 3 − d ln k/d ln Re, since Re ∝ h), and δb is the Couette term of δh or the squeeze term
of δ(∂h/∂t). The Newton Jacobian of the pad solver, the pad's squeeze coefficient and its 3×3
dynamic coefficients (dynamics.py) are all built on this one linearisation.

A mass-conserving film (:mod:`thrustdyn.pad.cavitation`, also the starved inlet) is linearised
the same way at fixed active sets: its unknowns x = (p on the full film, void s on the cavity,
inlet void σ when starved) satisfy A(h) x = r(h), so δx = A⁻¹(δr − δA·x), the Swift–Stieber
part δb − δL·p plus the void flux, inlet and squeeze-storage terms of
:meth:`~thrustdyn.pad.cavitation.MassConservingSolution.pressure_sensitivities`, with the oil
reaching a starved leading edge held fixed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.pad.cavitation import (
    MassConservingSolution, layer_demand_m3_s, leading_edge_couette_m3_s, solve_mass_conserving,
)
from thrustdyn.pad.geometry import PadGeometry
from thrustdyn.pad.grid import PadGrid, pad_grid
from thrustdyn.pad.options import PadSolverOptions
from thrustdyn.pad.reynolds import (
    ReynoldsSolution, apply_operator, conductances, couette_rhs, flow_factors, solve_reynolds,
    squeeze_rhs,
)
from thrustdyn.pad.solution import PadSolution
from thrustdyn.pad.turbulence import (
    LAMINAR_FLOW_COEFFICIENT, flow_factor_film_exponents, turbulent_coefficients,
)


def film_shapes(grid: PadGrid) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Film shapes ∂h/∂q of the pad's generalised coordinates q = (h_p, pitch, roll).

    Parameters
    ----------
    grid : PadGrid
        The solver grid of the pad.

    Returns
    -------
    tuple of numpy.ndarray
        Three fields of shape ``grid.shape``: ∂h/∂h_p = 1 [-], ∂h/∂pitch = r·sin(θ_p − θ) [m] and
        ∂h/∂roll = r·cos(θ_p − θ) − r_p [m].
    """
    return np.ones(grid.shape), grid.pitch_arm_m, grid.roll_arm_m


def generalised_forces(grid: PadGrid, pressure_Pa, shapes: Sequence[np.ndarray] | None = None) -> np.ndarray:
    """Generalised film forces Q_j = ∫ p·∂h/∂q_j dA (trapezoidal weights of the grid).

    Parameters
    ----------
    grid : PadGrid
        The solver grid of the pad.
    pressure_Pa : numpy.ndarray
        One pressure (or pressure-sensitivity) field of shape ``grid.shape`` [Pa], or a stack of
        k of them, shape ``(k, *grid.shape)``.
    shapes : sequence of numpy.ndarray, optional
        Film shapes ∂h/∂q_j (each of ``grid.shape``); default :func:`film_shapes`, giving
        Q = (W [N], M_pitch [N·m], M_roll [N·m]). A collar tilt, for instance, has the shape
        y = r·sin(φ − ψ) and Q its moment about the tilt axis.

    Returns
    -------
    numpy.ndarray
        Shape ``(n_shapes,)`` for one field, ``(n_shapes, k)`` for a stack (column i: field i);
        in the units of the field times m² times those of the shape.
    """
    if shapes is None:
        weights = grid.force_weights  # the film_shapes' weights, cached on the grid
    else:
        weights = np.stack([(grid.area_m2 * shape).ravel() for shape in shapes])
    p = np.asarray(pressure_Pa, dtype=float)
    if p.shape == grid.shape:
        return weights @ p.ravel()
    return weights @ p.reshape(p.shape[0], -1).T


@dataclass(frozen=True, eq=False)
class FilmLinearisation:
    """A solved film at frozen viscosity and cavitation set, ready for exact perturbations.

    Attributes
    ----------
    grid : PadGrid
        The solver grid.
    reynolds_solution : ReynoldsSolution or MassConservingSolution
        Pressure, free set and LU factorisation of A_FF at the state (of the bordered
        (p, s, σ) system for a mass-conserving film).
    film_m : numpy.ndarray
        Film thickness h [m].
    g_r, g_theta : numpy.ndarray
        Nodal flow factors G = h³/(k μ) [m³/(Pa·s)], radial and circumferential.
    film_exponents : tuple
        (d ln G_r/d ln h, d ln G_θ/d ln h) [-] at frozen viscosity (scalars 3 when laminar;
        :func:`thrustdyn.pad.turbulence.flow_factor_film_exponents`).
    speed_rad_s : float
        Collar speed Ω [rad/s].
    """

    grid: PadGrid
    reynolds_solution: ReynoldsSolution | MassConservingSolution
    film_m: np.ndarray
    g_r: np.ndarray
    g_theta: np.ndarray
    film_exponents: tuple
    speed_rad_s: float

    @classmethod
    def at_solution(cls, geometry: PadGeometry, solution: PadSolution,
                    options: PadSolverOptions | None = None) -> "FilmLinearisation":
        """The linearisation about a returned pad solution (its film, viscosity and cavitation set).

        The Reynolds equation is solved again at the solution's film and viscosity without
        squeeze, its cavitation set warm-started from ``solution.cavitated``, to get the
        factorisation. A solution with an oil supply (``solution.supply_flow_m3_s`` set) or
        solved with ``options.cavitation = "mass_conserving"`` is linearised as a
        mass-conserving film, a starved one at the fixed oil reaching its leading edge
        (``solution.flow_m3_s``: a starved pad takes all that arrives).

        Parameters
        ----------
        geometry : PadGeometry
            The pad that was solved.
        solution : PadSolution
            A solution of :func:`thrustdyn.pad.solve_pad_film` or ``solve_pad_load``.
        options : PadSolverOptions, optional
            The options of the solve (grid, turbulence); default: the default options on the
            solution's grid, with its turbulence switch.

        Returns
        -------
        FilmLinearisation

        Raises
        ------
        InputError
            If the options' grid is not the solution's.
        """
        n_r, n_t = solution.pressure_Pa.shape
        if options is None:
            options = PadSolverOptions(n_r=n_r, n_theta=n_t, turbulent=solution.turbulent)
        if (options.n_r, options.n_theta) != (n_r, n_t):
            raise InputError("options", (options.n_r, options.n_theta),
                             f"grid must match the solution {(n_r, n_t)}")
        g = pad_grid(geometry, options)
        h = solution.film_m
        onset, full = options.turbulence_onset_reynolds, options.turbulence_full_reynolds
        if solution.turbulent:
            k_r, k_t, _ = turbulent_coefficients(solution.reynolds, onset, full)
        else:
            k_r = k_t = LAMINAR_FLOW_COEFFICIENT
        g_r, g_t = flow_factors(g, h, solution.viscosity_Pa_s, k_r, k_t)
        cond, b = conductances(g, g_r, g_t), couette_rhs(g, h, solution.speed_rad_s)
        if solution.inlet_layer_m is not None:  # the uniform-thickness inlet of that layer
            rey = solve_mass_conserving(
                g, cond, b, h, solution.speed_rad_s, 0.0,
                solution.inlet_layer_m * leading_edge_couette_m3_s(g, np.ones_like(h),
                                                                   solution.speed_rad_s),
                solution.cavitated, options.max_active_set_iterations,
                inlet_layer="uniform-thickness")
        elif solution.supply_flow_m3_s is not None or options.cavitation == "mass_conserving":
            starved = solution.supply_flow_m3_s is not None and solution.inlet_fill_fraction < 1.0
            rey = solve_mass_conserving(g, cond, b, h, solution.speed_rad_s, 0.0,
                                        solution.flow_m3_s if starved else None,
                                        solution.cavitated, options.max_active_set_iterations)
        else:
            rey = solve_reynolds(g, cond, b, solution.cavitated, options.max_active_set_iterations)
        exponents = flow_factor_film_exponents(solution.reynolds, solution.turbulent, onset, full)
        return cls(grid=g, reynolds_solution=rey, film_m=h, g_r=g_r, g_theta=g_t,
                   film_exponents=exponents, speed_rad_s=solution.speed_rad_s)

    def pressure_sensitivities(self, film_changes: Sequence[np.ndarray] = (),
                               squeeze_rates: Sequence = ()) -> np.ndarray:
        """Exact pressure changes δp = A_FF⁻¹(δb − δA·p) for each perturbation.

        Parameters
        ----------
        film_changes : sequence of numpy.ndarray
            Film changes δh [m] (fields of ``grid.shape``), e.g. :func:`film_shapes` for unit
            changes of q.
        squeeze_rates : sequence of float or numpy.ndarray
            Squeeze velocities δ(∂h/∂t) [m/s] (scalars or fields).

        Returns
        -------
        numpy.ndarray
            Shape ``(len(film_changes) + len(squeeze_rates), *grid.shape)``: δp [Pa per unit of
            the perturbation], film changes first; zero on the edges and the cavitated set.
        """
        g = self.grid
        rhs, d_conds = self._film_change_rhs(film_changes)
        rey = self.reynolds_solution
        if isinstance(rey, MassConservingSolution):  # its void, inlet and storage terms
            dps = rey.pressure_sensitivities(rhs, list(film_changes), d_conds) if rhs else []
            dps += [rey.squeeze_response(squeeze_rhs(g, rate), rate) for rate in squeeze_rates]
            return np.stack(dps)
        rhs += [squeeze_rhs(g, rate) for rate in squeeze_rates]
        return rey.solve_free(np.stack(rhs))

    def layer_demand_m3_s(self) -> float:
        """The supply whose uniform-thickness inlet layer floods every row of this film
        (:func:`thrustdyn.pad.cavitation.layer_demand_m3_s`; for a flooded film).

        Returns
        -------
        float
            [m³/s] per pad.
        """
        cond = conductances(self.grid, self.g_r, self.g_theta)
        return layer_demand_m3_s(self.grid, cond, self.reynolds_solution.pressure_Pa,
                                 self.film_m, self.speed_rad_s)

    @property
    def inlet_starved(self) -> bool:
        """True for a mass-conserving film whose inlet void σ is an unknown (a starved pad)."""
        rey = self.reynolds_solution
        return isinstance(rey, MassConservingSolution) and rey.inlet_starved

    def inlet_void_sensitivities(self, film_changes: Sequence[np.ndarray] = (),
                                 squeeze_rates: Sequence = ()) -> np.ndarray:
        """Quasi-static change δσ of a starved inlet's void σ = 1 − θ_in per unit of each
        perturbation (film changes first), at the fixed oil reaching the leading edge.

        Raises
        ------
        InputError
            If the inlet is not starved.
        """
        if not self.inlet_starved:
            raise InputError("solution", "inlet not starved", "has no inlet void to perturb")
        g = self.grid
        rhs, d_conds = self._film_change_rhs(film_changes)
        return self.reynolds_solution.inlet_void_sensitivities(
            rhs, list(film_changes), d_conds, [squeeze_rhs(g, rate) for rate in squeeze_rates],
            list(squeeze_rates))

    def void_sensitivities(self, film_changes: Sequence[np.ndarray] = (),
                           squeeze_rates: Sequence = ()) -> np.ndarray:
        """Quasi-static change δs of the void s = 1 − θ of every cavitated or starved node per
        unit of each perturbation (film changes first), at the fixed oil reaching the leading
        edge (a mass-conserving film only).

        Returns
        -------
        numpy.ndarray
            Shape ``(n_perturbations, *grid.shape)``, 0 off the cavitated set.

        Raises
        ------
        InputError
            If the film is not mass-conserving (no void unknowns).
        """
        rey = self.reynolds_solution
        if not isinstance(rey, MassConservingSolution):
            raise InputError("solution", "Swift-Stieber film", "has no void to perturb")
        rhs, d_conds = self._film_change_rhs(film_changes)
        return rey.void_sensitivities(rhs, list(film_changes), d_conds,
                                      [squeeze_rhs(self.grid, rate) for rate in squeeze_rates],
                                      list(squeeze_rates))

    def _film_change_rhs(self, film_changes):
        """Right-hand sides δb − δA·p and conductance changes of film changes δh."""
        g = self.grid
        p = self.reynolds_solution.pressure_Pa
        e_r, e_t = self.film_exponents
        rhs, d_conds = [], []
        for dh in film_changes:
            rel = dh / self.film_m
            d_cond = conductances(g, self.g_r * e_r * rel, self.g_theta * e_t * rel)
            rhs.append(couette_rhs(g, dh, self.speed_rad_s) - apply_operator(d_cond, p))
            d_conds.append(d_cond)
        return rhs, d_conds

    def force_sensitivities(self, film_changes: Sequence[np.ndarray] = (),
                            squeeze_rates: Sequence = (),
                            shapes: Sequence[np.ndarray] | None = None) -> np.ndarray:
        """δQ of each perturbation: :func:`generalised_forces` of :meth:`pressure_sensitivities`.

        Parameters
        ----------
        film_changes, squeeze_rates : sequence
            As for :meth:`pressure_sensitivities`.
        shapes : sequence of numpy.ndarray, optional
            Film shapes of the generalised forces (default (h_p, pitch, roll)).

        Returns
        -------
        numpy.ndarray
            Shape ``(n_shapes, n_perturbations)``: column k = ∂Q/∂(perturbation k), e.g.
            [N/m, N, N·m/m] for a unit film change of h_p.
        """
        dp = self.pressure_sensitivities(film_changes, squeeze_rates)
        return generalised_forces(self.grid, dp, shapes)
