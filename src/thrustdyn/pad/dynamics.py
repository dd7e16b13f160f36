"""Linearised film coefficients of a pad about a solved state, at frozen temperature.

Generalised film forces Q = (W, M_pitch, M_roll) = ∫ p ∂h/∂q dA, conjugate to
q = (h_p, pitch, roll). About the state, δQ = −K δq − C δq̇ with K = −∂Q/∂q (3×3, N/m, N, N·m/rad
...) and C = −∂Q/∂q̇. Reynolds is linear in p on the non-cavitated set, so both are exact
linearisations (perturbation.py): K through dp = A_FF⁻¹(db − dA p), C through the squeeze
right-hand side alone. finite_difference_pad_coefficients is the independent second method
(centred differences of frozen-tilt, frozen-temperature solves).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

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


def fill_lag_time_constant_s(geometry: PadGeometry, solution: PadSolution) -> float:
    """Transport lag of a starved pad's inlet fill: τ = 2(2π/N − φ_w)/Ω [s].

    The oil laid on the collar by the supply at the groove (the gap before the pad's leading
    edge) is carried to the pad's meniscus at the mean speed of a Couette layer, U/2 = Ωr/2;
    the arc from the groove (at the previous pad's trailing edge) to the meniscus is
    2π/N − φ_w (φ_w the wetted arc) at every radius, so τ = (2π/N − φ_w)·r/(Ωr/2).
    Assumption (stated): the fill responds to the pad's motion as a first-order lag with this
    time constant (its transport delay), not as a pure delay.

    Parameters
    ----------
    geometry : PadGeometry
        The pad (N = ``n_pads``).
    solution : PadSolution
        The starved state (its ``wetted_arc_rad`` and ``speed_rad_s``).

    Returns
    -------
    float
        τ [s].
    """
    return 2.0 * (2.0 * math.pi / geometry.n_pads - float(solution.wetted_arc_rad)) / solution.speed_rad_s


@dataclass(frozen=True)
class FillLag:
    """The inlet fill of a starved pad as a lagged state: its contribution to the pad's film
    impedance.

    The inlet void σ = 1 − θ_in (``pad/cavitation.py``) follows its quasi-static value
    σ_qs = a_K·q + a_C·q̇ (the fixed supply's) through τ σ̇ + σ = σ_qs. At fixed active sets the
    film's response is the quasi-static one minus (σ_qs − σ) times the response to a unit
    void, so the generalised forces δQ = −Z(ω)·δq have

        Z(ω) = K + iωC + L(ω)·m ⊗ (a_K + iω a_C),     L(ω) = iωτ/(1 + iωτ),

    m = Q_u/σ_u the forces per unit void at fixed oil balance in the film (Q_u, σ_u the
    generalised forces and void of a unit change of the oil reaching the leading edge). L = 0
    at ω = 0 or τ = 0 (today's quasi-static K, C exactly); ω → ∞ freezes the fill.

    Attributes
    ----------
    force_per_void : numpy.ndarray
        m, shape (3,) [N, N·m, N·m per unit void].
    void_stiffness : numpy.ndarray
        a_K = ∂σ_qs/∂q, shape (3,) [1/m, 1/rad, 1/rad].
    void_damping : numpy.ndarray
        a_C = ∂σ_qs/∂q̇, shape (3,) [s/m, s/rad, s/rad].
    time_constant_s : float
        τ [s] (:func:`fill_lag_time_constant_s` by default).
    """

    force_per_void: np.ndarray
    void_stiffness: np.ndarray
    void_damping: np.ndarray
    time_constant_s: float

    def impedance(self, omega_rad_s) -> np.ndarray:
        """L(ω)·m ⊗ (a_K + iω a_C), complex, shape ``np.shape(omega_rad_s) + (3, 3)``
        (ω may be complex, ω = −iλ)."""
        w = np.asarray(omega_rad_s)
        w = w.astype(complex)
        lag = 1j * w * self.time_constant_s / (1.0 + 1j * w * self.time_constant_s)
        a = self.void_stiffness[None, :] + 1j * w[..., None, None] * self.void_damping[None, :]
        return lag[..., None, None] * self.force_per_void[:, None] * a

    @property
    def n_states(self) -> int:
        """Lagged states of the pad: 1 (its inlet void)."""
        return 1

    def low_frequency_damping(self) -> np.ndarray:
        """The lag's damping as ω → 0, ∂(impedance)/∂(iω) at ω = 0: τ·m ⊗ a_K, 3×3 [N·s/m ...]."""
        return self.time_constant_s * np.outer(self.force_per_void, self.void_stiffness)

    def scaled(self, factor: float) -> "FillLag":
        """The same lag with τ multiplied by ``factor`` (0: the quasi-static fill)."""
        return dataclasses.replace(self, time_constant_s=float(factor) * self.time_constant_s)


@dataclass(frozen=True, eq=False)
class InletStripLag:
    """The fill of a starved pad fed a uniform-thickness inlet layer, as lagged states: the
    voids of its starved inlet strip (the cavitated nodes between the leading edge and each
    starved row's first full-film node) and their contribution to the pad's film impedance.

    What lags. A uniform layer arrives from a steady supply with a fixed content h_in at every
    starved row, so its leading-edge inflow does not move with the pad (unlike the
    film-fraction inlet's void σ, :class:`FillLag`). The oil then crosses the strip carried
    by the collar at U/2 (the Couette flux (Ωr/2)·θh of the JFO cavity) and the full film
    starts where it meets the film's pressure (the meniscus; at fixed active sets, the void of
    the strip's last node, which the full film's Poiseuille backflow fills). Oil balance of a
    strip node k (Elrod–Adams),

        ∂(θh)/∂t·A_k + (net Couette and Poiseuille outflow)_k = 0,    ∂(θh)/∂t = θ ∂h/∂t − h ∂s/∂t,

    whose quasi-static linearisation (``pad.cavitation``) keeps θ ∂h/∂t and drops −h_k A_k ṡ_k.
    Kept, at fixed active sets, it makes the strip voids y the states of

        T ẏ + y = y_qs = a_K·q + a_C·q̇,      T = −P·H,   H = diag(h_k A_k),

    P the voids' response to a unit oil source in each strip node's balance (so T is the
    matrix of transport times: a node carried by Couette alone has T_kk = A_k/(Ωr_k Δr/2) =
    2Δθ/Ω, the time the oil takes to cross it at U/2), and the film forces
    Q = Q_qs + F·(y − y_qs), F = M·P⁻¹ (M the forces of the unit sources). Harmonic motion:

        Z(ω) = K + iωC + F·iωT(I + iωT)⁻¹·(a_K + iω a_C),

    the matrix form of :class:`FillLag`'s L(ω)·m ⊗ a. It vanishes at ω = 0 or T = 0 (today's
    K, C exactly); ω → ∞ freezes the strip. Assumptions (stated): fixed active sets (the
    meniscus moves inside its node; a motion that moves it across nodes is the nonlinear
    model's), frozen temperature, and the layer's content steady (a steady supply). A cavity
    downstream of the full film keeps the quasi-static storage: its oil leaves at the
    trailing edge, and its voids reach the forces only where the film reforms on the pad.

    Attributes
    ----------
    force_per_void : numpy.ndarray
        F, shape (3, n) [N, N·m, N·m per unit void of each strip node].
    void_stiffness : numpy.ndarray
        a_K = ∂y_qs/∂q, shape (n, 3) [1/m, 1/rad, 1/rad].
    void_damping : numpy.ndarray
        a_C = ∂y_qs/∂q̇, shape (n, 3) [s/m, s/rad, s/rad].
    time_constants_s : numpy.ndarray
        T, shape (n, n) [s].
    strip : numpy.ndarray of bool
        The strip nodes on the pad grid (n of them, in C order).
    """

    force_per_void: np.ndarray
    void_stiffness: np.ndarray
    void_damping: np.ndarray
    time_constants_s: np.ndarray
    strip: np.ndarray

    @property
    def n_states(self) -> int:
        """Lagged states of the pad: its strip nodes."""
        return int(self.time_constants_s.shape[0])

    @property
    def time_constant_s(self) -> float:
        """The strip's slowest lag [s]: the largest real part of T's eigenvalues."""
        return float(np.max(np.linalg.eigvals(self.time_constants_s).real))

    def impedance(self, omega_rad_s) -> np.ndarray:
        """F·iωT(I + iωT)⁻¹·(a_K + iω a_C), complex, shape ``np.shape(omega_rad_s) + (3, 3)``
        (ω may be complex, ω = −iλ)."""
        w = np.asarray(omega_rad_s).astype(complex)
        flat = w.reshape(-1)
        n = self.time_constants_s.shape[0]
        iwT = 1j * flat[:, None, None] * self.time_constants_s[None]
        a = self.void_stiffness[None] + 1j * flat[:, None, None] * self.void_damping[None]
        lagged = np.linalg.solve(np.eye(n)[None] + iwT, a)
        out = self.force_per_void[None] @ (iwT @ lagged)
        return out.reshape(w.shape + (3, 3))

    def low_frequency_damping(self) -> np.ndarray:
        """The lag's damping as ω → 0: F·T·a_K, 3×3."""
        return self.force_per_void @ self.time_constants_s @ self.void_stiffness

    def scaled(self, factor: float) -> "InletStripLag":
        """The same strip with every transport time multiplied by ``factor`` (0: quasi-static)."""
        return dataclasses.replace(self, time_constants_s=float(factor) * self.time_constants_s)


def pad_fill_lag(geometry: PadGeometry, lubricant: Lubricant, solution: PadSolution,
                 options: PadSolverOptions | None = None,
                 time_constant_s: float | None = None) -> FillLag | InletStripLag | None:
    """The lagged fill of a starved pad, for either inlet layer (``OilSupply.inlet_layer``),
    or None when its inlet is not starved (a flooded or fed pad has no fill to lag).

    - film-fraction inlet: its inlet void σ as one lagged state (:class:`FillLag`, τ =
      :func:`fill_lag_time_constant_s`, the groove-to-meniscus transport at U/2);
    - uniform-thickness inlet: the voids of its starved inlet strip as lagged states
      (:class:`InletStripLag`, the storage −h ∂s/∂t of the Elrod–Adams balance kept on the
      strip; its transport times follow from the film). None when no row starves or no
      starved row has a strip node (the meniscus at the leading edge).

    Parameters
    ----------
    geometry, lubricant, solution, options
        As for :func:`pad_dynamic_coefficients` (same linearisation, frozen temperature).
    time_constant_s : float, optional
        τ [s], >= 0, of the film-fraction inlet; default :func:`fill_lag_time_constant_s`.
        Not for the uniform-thickness inlet (its times come from the film; scale them with
        :meth:`InletStripLag.scaled`).

    Returns
    -------
    FillLag, InletStripLag or None

    Raises
    ------
    InputError
        For a bad ``time_constant_s``, or one given for a uniform-thickness inlet.
    """
    from thrustdyn.errors import InputError

    lin = FilmLinearisation.at_solution(geometry, solution, options)
    rey = lin.reynolds_solution
    if getattr(rey, "inlet_layer_m", None) is not None:
        if time_constant_s is not None:
            raise InputError("time_constant_s", time_constant_s, "the uniform-thickness inlet's "
                             "transport times come from the film (InletStripLag.scaled)")
        return _inlet_strip_lag(lin)
    if not lin.inlet_starved:
        return None
    tau = fill_lag_time_constant_s(geometry, solution) if time_constant_s is None else float(time_constant_s)
    if not (math.isfinite(tau) and tau >= 0.0):
        raise InputError("time_constant_s", time_constant_s, "must be finite and >= 0")
    shapes = film_shapes(lin.grid)
    a = lin.inlet_void_sensitivities(shapes, shapes)
    p_u, sigma_u = lin.reynolds_solution.unit_void_response()
    m = generalised_forces(lin.grid, p_u) / sigma_u
    return FillLag(force_per_void=m, void_stiffness=np.asarray(a[:3]),
                   void_damping=np.asarray(a[3:]), time_constant_s=tau)


def _inlet_strip_lag(lin: FilmLinearisation) -> InletStripLag | None:
    """:class:`InletStripLag` of a uniform-thickness inlet's linearisation (its docstring)."""
    rey = lin.reynolds_solution
    strip = rey.inlet_strip()
    if not strip.any():
        return None
    shapes = film_shapes(lin.grid)
    a = lin.void_sensitivities(shapes, shapes)[:, strip].T  # (n, 6)
    dp, ds = rey.unit_source_responses(strip)
    P = ds[:, strip].T  # P[k, l]: void of node k per unit source in node l
    M = generalised_forces(lin.grid, dp)  # (3, n)
    H = (lin.film_m * rey.cell_area_m2)[strip]
    F = np.linalg.solve(P.T, M.T).T  # M·P⁻¹
    return InletStripLag(force_per_void=F, void_stiffness=a[:, :3], void_damping=a[:, 3:],
                         time_constants_s=-P * H[None, :], strip=strip)
