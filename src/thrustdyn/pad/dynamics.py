"""Linearised film coefficients of a pad about a solved state, at frozen temperature.

Generalised film forces Q = (W, M_pitch, M_roll) = ∫ p ∂h/∂q dA, conjugate to
q = (h_p, pitch, roll). About the state, δQ = −K δq − C δq̇ with K = −∂Q/∂q (3×3, N/m, N, N·m/rad
...) and C = −∂Q/∂q̇. Reynolds is linear in p on the non-cavitated set, so both are exact
linearisations: K through dp = A_FF⁻¹(db − dA p), C through the squeeze right-hand side alone.
"""

from __future__ import annotations

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.lubricant.oil import Lubricant
from thrustdyn.pad.geometry import PadGeometry
from thrustdyn.pad.grid import pad_grid
from thrustdyn.pad.options import PadSolverOptions
from thrustdyn.pad.reynolds import (
    apply_operator, conductances, couette_rhs, solve_reynolds, squeeze_rhs,
)
from thrustdyn.pad.solution import PadSolution
from thrustdyn.pad.turbulence import flow_factor_film_exponents, turbulent_coefficients


def pad_dynamic_coefficients(
    geometry: PadGeometry,
    lubricant: Lubricant,
    solution: PadSolution,
    options: PadSolverOptions | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(K, C), 3×3 each: stiffness −∂Q/∂q and damping −∂Q/∂q̇ of Q = (W, M_pitch, M_roll)
    with respect to q = (film at pivot, pitch, roll), at the solution's film, viscosity and
    cavitation set (temperature frozen). Rows: W [N], M_pitch, M_roll [N·m]; columns: h_p [m],
    pitch, roll [rad]. ``options`` must be those of the solve (grid, turbulence)."""
    n_r, n_t = solution.pressure_Pa.shape
    if options is None:
        options = PadSolverOptions(n_r=n_r, n_theta=n_t, turbulent=solution.turbulent)
    if (options.n_r, options.n_theta) != (n_r, n_t):
        raise InputError("options", (options.n_r, options.n_theta), f"grid must match the solution {(n_r, n_t)}")
    g = pad_grid(geometry, options)
    h, mu = solution.film_m, solution.viscosity_Pa_s
    speed = solution.speed_rad_s
    if solution.turbulent:
        k_r, k_t, _ = turbulent_coefficients(
            solution.reynolds, options.turbulence_onset_reynolds, options.turbulence_full_reynolds)
    else:
        k_r = k_t = 12.0
    g_r, g_t = h**3 / (k_r * mu), h**3 / (k_t * mu)
    cond = conductances(g, g_r, g_t)
    b = couette_rhs(g, h, speed)
    if solution.supply_flow_m3_s is not None or options.cavitation == "mass_conserving":
        return _mass_conserving_coefficients(g, solution, options, cond, b, g_r, g_t)
    rey = solve_reynolds(g, cond, b, solution.cavitated, options.max_active_set_iterations)
    p = rey.pressure_Pa
    arms = [np.ones(g.shape), g.pitch_arm_m, g.roll_arm_m]
    e_r, e_t = flow_factor_film_exponents(
        solution.reynolds, solution.turbulent, options.turbulence_onset_reynolds,
        options.turbulence_full_reynolds)
    rhs = []
    for dh in arms:
        rel = dh / h
        d_cond = conductances(g, g_r * e_r * rel, g_t * e_t * rel)
        rhs.append(couette_rhs(g, dh, speed) - apply_operator(d_cond, p))
    rhs += [squeeze_rhs(g, dh) for dh in arms]
    stacked = np.stack([np.where(rey.free, r, 0.0).ravel() for r in rhs], axis=1)
    dp = rey.lu.solve(stacked) * rey.free.ravel()[:, None]
    weights = np.stack([(g.area_m2 * arm).ravel() for arm in arms])  # (3, n)
    dq = weights @ dp  # (3, 6): column k = ∂Q/∂(q or q̇)_k
    return -dq[:, :3], -dq[:, 3:]


def _mass_conserving_coefficients(g, solution: PadSolution, options, cond, b, g_r, g_t):
    """(K, C) of a mass-conserving (possibly starved) film: the same generalised forces, with
    the linearisation of pad/cavitation.py at fixed active sets and fixed available oil
    (supply/(1 − κ) when the inlet is starved)."""
    from thrustdyn.pad.cavitation import solve_mass_conserving

    h, speed = solution.film_m, solution.speed_rad_s
    starved = solution.supply_flow_m3_s is not None and solution.inlet_fill_fraction < 1.0
    available = solution.flow_m3_s if starved else None  # a starved pad takes all that arrives
    rey = solve_mass_conserving(g, cond, b, h, speed, 0.0, available, solution.cavitated,
                                options.max_active_set_iterations)
    arms = [np.ones(g.shape), g.pitch_arm_m, g.roll_arm_m]
    e_r, e_t = flow_factor_film_exponents(
        solution.reynolds, solution.turbulent, options.turbulence_onset_reynolds,
        options.turbulence_full_reynolds)
    base, d_conds = [], []
    for dh in arms:
        rel = dh / h
        d_cond = conductances(g, g_r * e_r * rel, g_t * e_t * rel)
        base.append(couette_rhs(g, dh, speed) - apply_operator(d_cond, rey.pressure_Pa))
        d_conds.append(d_cond)
    dps = rey.pressure_sensitivities(base, arms, d_conds)
    dps += [rey.squeeze_response(squeeze_rhs(g, dh), dh) for dh in arms]
    weights = np.stack([(g.area_m2 * arm).ravel() for arm in arms])  # (3, n)
    dq = weights @ np.stack([dp.ravel() for dp in dps], axis=1)
    return -dq[:, :3], -dq[:, 3:]


def pad_axial_impedance(stiffness: np.ndarray, damping: np.ndarray, pad_inertia_kg_m2, omega_rad_s):
    """Axial dynamic stiffness Z(ω) [N/m] of a pad whose pitch and roll follow with inertia J:

    Z = Z_hh − Z_hα (Z_αα − ω² J I)⁻¹ Z_αh,  Z = K + iωC, δW = −Z δh_p.
    Re Z is the dynamic stiffness, Im Z/ω the damping. The same J is used for pitch and roll
    (only J about the pivot is published). J = 0 or ω = 0: quasi-static tilt.
    Vectorised over omega_rad_s (returns an array of its shape).
    """
    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    j = 0.0 if pad_inertia_kg_m2 is None else float(pad_inertia_kg_m2)
    z = stiffness[None, :, :] + 1j * w[:, None, None] * damping[None, :, :]
    z_aa = z[:, 1:, 1:] - (w**2 * j)[:, None, None] * np.eye(2)[None]
    sol = np.linalg.solve(z_aa, z[:, 1:, :1])
    out = z[:, 0, 0] - (z[:, :1, 1:] @ sol)[:, 0, 0]
    return out.reshape(np.shape(omega_rad_s)) if np.ndim(omega_rad_s) else complex(out[0])
