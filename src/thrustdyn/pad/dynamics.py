"""Linearised film coefficients of a pad about a solved state, at frozen temperature.

Generalised film forces Q = (W, M_pitch, M_roll) = ∫ p ∂h/∂q dA, conjugate to
q = (h_p, pitch, roll). About the state, δQ = −K δq − C δq̇ with K = −∂Q/∂q (3×3, N/m, N, N·m/rad
...) and C = −∂Q/∂q̇. Reynolds is linear in p on the non-cavitated set, so both are exact
linearisations (perturbation.py): K through dp = A_FF⁻¹(db − dA p), C through the squeeze
right-hand side alone. finite_difference_pad_coefficients is the independent second method
(centred differences of frozen-tilt, frozen-temperature solves).
"""

from __future__ import annotations

import numpy as np

from thrustdyn.lubricant.oil import Lubricant
from thrustdyn.pad.geometry import PadGeometry
from thrustdyn.pad.options import PadSolverOptions
from thrustdyn.pad.perturbation import FilmLinearisation, film_shapes, generalised_forces
from thrustdyn.pad.solution import PadSolution


def pad_dynamic_coefficients(
    geometry: PadGeometry,
    lubricant: Lubricant,
    solution: PadSolution,
    options: PadSolverOptions | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness K = −∂Q/∂q and damping C = −∂Q/∂q̇ of one pad about a solution (exact).

    Q = (W, M_pitch, M_roll) = ∫ p ∂h/∂q dA, q = (h_p, pitch, roll); linearised at the
    solution's film, viscosity and cavitation set (temperature frozen): δQ = −K δq − C δq̇.

    Parameters
    ----------
    geometry : PadGeometry
        The pad that was solved.
    lubricant : Lubricant
        Its oil (unused at frozen viscosity; kept for the signature shared with
        :func:`finite_difference_pad_coefficients`).
    solution : PadSolution
        The solved state (``solve_pad_film`` or ``solve_pad_load``).
    options : PadSolverOptions, optional
        Those of the solve (grid, turbulence); default: the default options on the solution's
        grid with its turbulence switch.

    Returns
    -------
    K, C : numpy.ndarray
        3×3 each. Rows W [N], M_pitch, M_roll [N·m]; columns h_p [m], pitch, roll [rad]
        (K in N/m, N/rad, N·m/m, N·m/rad; C the same per unit velocity, e.g. N·s/m).

    Raises
    ------
    InputError
        If the options' grid is not the solution's.
    """
    lin = FilmLinearisation.at_solution(geometry, solution, options)
    shapes = film_shapes(lin.grid)
    dq = lin.force_sensitivities(shapes, shapes)  # (3, 6): column k = ∂Q/∂(q or q̇)_k
    return -dq[:, :3], -dq[:, 3:]


def finite_difference_pad_coefficients(geometry, lubricant, solution, *, speed_rad_s=None,
                                       inlet_temperature_K=None, options=None,
                                       relative_step=1e-5):
    """Restoring (K, C) 3×3 of one pad by centred differences of frozen solves.

    The independent check of :func:`pad_dynamic_coefficients`: K = −∂Q/∂q at frozen tilt and
    frozen temperature field, C = −∂Q/∂q̇ from squeeze fields ∂h/∂t = q̇_j·∂h/∂q_j (Q is linear
    in the squeeze on a fixed cavitation set). Steps: ``relative_step`` of the film (and of the
    film change across the pad for the tilts).

    Parameters
    ----------
    geometry : PadGeometry
        The pad.
    lubricant : Lubricant
        Its oil.
    solution : PadSolution
        The state to differentiate about (its temperature field is frozen).
    speed_rad_s : float, optional
        Collar speed Ω [rad/s]; default that of the solution.
    inlet_temperature_K : float, optional
        Oil inlet temperature [K]; default that of the solution.
    options : PadSolverOptions, optional
        Those of the solve.
    relative_step : float
        Step relative to the pivot film [-].

    Returns
    -------
    K, C : numpy.ndarray
        3×3 each, as :func:`pad_dynamic_coefficients`.
    """
    from thrustdyn.pad.grid import pad_grid
    from thrustdyn.pad.solver import solve_pad_film

    speed_rad_s = solution.speed_rad_s if speed_rad_s is None else speed_rad_s
    if inlet_temperature_K is None:
        inlet_temperature_K = solution.inlet_temperature_K
    grid = pad_grid(geometry, options)
    h0 = solution.film_pivot_m
    q0 = np.array([h0, solution.pitch_rad, solution.roll_rad])
    steps = relative_step * h0 * np.array([1.0, 1.0 / geometry.outer_radius_m,
                                           1.0 / geometry.outer_radius_m])
    shapes = film_shapes(grid)
    frozen = dict(speed_rad_s=speed_rad_s, inlet_temperature_K=inlet_temperature_K,
                  options=options, temperature_field_K=solution.temperature_K,
                  film_offset_m=solution.film_offset_m)

    def Q(q, squeeze=0.0):
        sol = solve_pad_film(geometry, lubricant, film_m=q[0], tilt=(q[1], q[2]),
                             squeeze_velocity_m_s=squeeze, **frozen)
        return generalised_forces(grid, sol.pressure_Pa)

    K = np.empty((3, 3))
    C = np.empty((3, 3))
    rate = relative_step * h0 * speed_rad_s  # a squeeze velocity small against Ω·h
    for j in range(3):
        dq = np.zeros(3)
        dq[j] = steps[j]
        K[:, j] = -(Q(q0 + dq) - Q(q0 - dq)) / (2 * steps[j])
        field = rate * shapes[j] / (steps[j] / steps[0])
        C[:, j] = -(Q(q0, field) - Q(q0, -field)) / (2 * rate / (steps[j] / steps[0]))
    return K, C
