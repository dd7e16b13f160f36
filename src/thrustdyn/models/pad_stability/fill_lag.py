"""The collar's axial mode with the starved pads' fill as lagged states, for either inlet
layer of a directed supply (``OilSupply.inlet_layer``; :func:`thrustdyn.pad.dynamics.pad_fill_lag`):

- film-fraction inlet: the inlet void follows its quasi-static value through a first-order lag
  of time constant τ = 2(2π/N − φ_w)/Ω, the oil carried from the groove to the meniscus at U/2
  (:class:`thrustdyn.pad.dynamics.FillLag`), the term L(ω)·m ⊗ (a_K + iω a_C),
  L = iωτ/(1 + iωτ), in each pad's film impedance;
- uniform-thickness inlet: the layer arrives unchanged, and the voids of the starved inlet
  strip (the oil crossing it at U/2, the meniscus where it meets the film) lag through the
  Elrod–Adams storage (:class:`thrustdyn.pad.dynamics.InletStripLag`), the matrix term
  F·iωT(I + iωT)⁻¹·(a_K + iω a_C).

Both are analytic in λ = iω. The collar's eigenvalues are the roots of the characteristic
equation of the condensed pads
(:func:`thrustdyn.models.pad_stability.linear.collar_impedance`),

    m_r·λ² + Z(λ/i) = 0,      Z = Σ_pads s²·Z_eff[0, 0],

which with the quasi-static fill (τ = 0) holds exactly at the eigenvalues of the assembled
system: the root is found by Newton's method in complex λ from the assembled system's collar
axial mode, once without the lag (a check: it must return that eigenvalue) and once with it.
Each pad adds its fill states (one, or one per strip node), so with the lag the system has
more roots: only the continuation of the collar mode is followed here, in the scale of the lag
times from 0.

Scope: rigid pivots and no collar tilt DOFs (the rig's default); others are refused.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.pad.condensation import condensed_pad_impedance
from thrustdyn.pad.dynamics import pad_fill_lag
from thrustdyn.units import rad_s_to_hz

NEWTON_TOLERANCE = 1e-12
"""Relative tolerance |Δλ|/|λ| of the characteristic root."""
CONTINUATION_STEP = 0.02
"""Step of the continuation of the root in τ/τ_0 (the τ scale)."""


@dataclass(frozen=True)
class FillLagMode:
    """The collar axial mode with and without the lagged fill.

    Attributes
    ----------
    eigenvalue_quasi_static, eigenvalue_lagged : complex
        λ [1/s] of the collar mode, quasi-static fill (the assembled system's) and lagged.
    damping_ratio_quasi_static, damping_ratio_lagged : float
        ζ = −Re λ/|λ| [-].
    damped_frequency_quasi_static_Hz, damped_frequency_lagged_Hz : float
        Im λ/2π [Hz].
    time_constants_s : dict
        τ [s] per starved side ('direct', 'reverse'), scaled; a side that is not starved is
        absent. For a uniform-thickness inlet the strip's slowest lag
        (:attr:`thrustdyn.pad.dynamics.InletStripLag.time_constant_s`).
    fill_states : dict
        Lagged states per pad of each starved side: 1 (the film-fraction inlet's void) or the
        strip's nodes (uniform-thickness inlet).
    """

    eigenvalue_quasi_static: complex
    eigenvalue_lagged: complex
    time_constants_s: dict
    fill_states: dict = dataclasses.field(default_factory=dict)

    @property
    def damping_ratio_quasi_static(self) -> float:
        """ζ = −Re λ/|λ| of the quasi-static root [-]."""
        return -self.eigenvalue_quasi_static.real / abs(self.eigenvalue_quasi_static)

    @property
    def damping_ratio_lagged(self) -> float:
        """ζ of the lagged root [-]."""
        return -self.eigenvalue_lagged.real / abs(self.eigenvalue_lagged)

    @property
    def damped_frequency_quasi_static_Hz(self) -> float:
        """Im λ/2π of the quasi-static root [Hz]."""
        return rad_s_to_hz(self.eigenvalue_quasi_static.imag)

    @property
    def damped_frequency_lagged_Hz(self) -> float:
        """Im λ/2π of the lagged root [Hz]."""
        return rad_s_to_hz(self.eigenvalue_lagged.imag)

    @property
    def damping_changes_sign(self) -> bool:
        """True when the lag moves the mode across the imaginary axis."""
        return (self.eigenvalue_quasi_static.real < 0.0) != (self.eigenvalue_lagged.real < 0.0)

    def to_dict(self) -> dict:
        """JSON-able record: damping ratios [-] and damped frequencies [Hz] of both roots,
        the growth rate Re λ of the lagged one [1/s], whether the sign of the damping changes,
        the time constants τ [s] and the lagged states per pad of each starved side."""
        return {"damping_ratio_quasi_static": self.damping_ratio_quasi_static,
                "damping_ratio_lagged": self.damping_ratio_lagged,
                "damped_frequency_quasi_static_Hz": self.damped_frequency_quasi_static_Hz,
                "damped_frequency_lagged_Hz": self.damped_frequency_lagged_Hz,
                "growth_rate_lagged_1_s": float(self.eigenvalue_lagged.real),
                "damping_changes_sign": bool(self.damping_changes_sign),
                "time_constants_s": dict(self.time_constants_s),
                "fill_states": dict(self.fill_states)}


def _characteristic(system, m_r: float, lags):

    def g(lam: complex) -> complex:
        omega = np.array([-1j * lam])
        z = 0.0
        for ps, lag in zip(system.pad_sets, lags):
            z_eff = condensed_pad_impedance(
                ps.K, ps.C, omega, (ps.pitch_inertia_kg_m2, ps.roll_inertia_kg_m2),
                tilt_damping_N_m_s_rad=ps.tilt_damping_N_m_s_rad, fill_lag=lag)
            z = z + ps.n_pads * ps.sign**2 * z_eff[0, 0, 0]
        return m_r * lam**2 + z
    return g


def _root(g, lam0: complex) -> complex:
    lam = complex(lam0)
    for _ in range(60):
        h = 1e-7 * abs(lam)
        slope = (g(lam + h) - g(lam - h)) / (2.0 * h)
        step = g(lam) / slope
        lam -= step
        if abs(step) <= NEWTON_TOLERANCE * abs(lam):
            return lam
    raise ConvergenceError("collar characteristic root", abs(step), NEWTON_TOLERANCE * abs(lam),
                           60, "Newton in complex λ did not converge")


def collar_mode_with_fill_lag(result, bearing, time_constant_scale: float = 1.0) -> FillLagMode:
    """The collar axial mode of a pad-stability result with each starved pad's fill lagged.

    Parameters
    ----------
    result : PadStabilityResult
        Of :func:`thrustdyn.models.pad_stability.pad_stability` (rigid pivots, no collar tilt).
    bearing : DoubleSidedBearing
        The bearing of ``result`` (its lubricant and pad options linearise the pads).
    time_constant_scale : float
        Multiplies every lag time (1: the physical ones, τ = 2(2π/N − φ_w)/Ω or the strip's T;
        0: the quasi-static fill), >= 0.

    Returns
    -------
    FillLagMode

    Raises
    ------
    InputError
        A compliant pivot, collar tilt DOFs, no collar axial mode, or a bad scale.
    ConvergenceError
        If the characteristic root is not found.
    """
    system = result.system
    if system.collar_tilt is not None or any(not math.isinf(ps.pivot_stiffness_N_m)
                                             for ps in system.pad_sets):
        raise InputError("result", "compliant pivot or collar tilt",
                         "the fill lag is evaluated on rigid pivots without collar tilt DOFs")
    if not (math.isfinite(time_constant_scale) and time_constant_scale >= 0.0):
        raise InputError("time_constant_scale", time_constant_scale, "must be finite and >= 0")
    collar = [m for m in result.modes if m.kind == "collar axial"]
    if not collar:
        raise InputError("result", "no collar axial mode", "nothing to follow")
    lam0 = min(collar, key=lambda m: m.damping_ratio).eigenvalue
    op = result.operating_point
    states = {s.side: s for s in op.sides}
    lags, taus, states_per_pad = [], {}, {}
    for ps in system.pad_sets:
        state = states[ps.side]
        lag = pad_fill_lag(state.geometry, bearing.lubricant, state.solution, bearing.pad_options)
        if lag is not None:
            taus[ps.side] = time_constant_scale * lag.time_constant_s
            states_per_pad[ps.side] = lag.n_states
        lags.append(lag)
    quasi_static = _root(_characteristic(system, result.rotor_mass_kg, [None] * len(lags)), lam0)
    # the collar mode's root followed in τ from 0 (the lag adds one root per pad: a single
    # Newton from the quasi-static root could land on one of those)
    lagged = quasi_static
    # τ = 0 is the quasi-static fill itself (no Newton on the same root again, whose last
    # step would move it by round-off)
    n_steps = math.ceil(time_constant_scale / CONTINUATION_STEP)
    for step in range(1, n_steps + 1):
        scale = time_constant_scale * step / n_steps
        scaled = [None if lag is None else lag.scaled(scale) for lag in lags]
        lagged = _root(_characteristic(system, result.rotor_mass_kg, scaled), lagged)
    return FillLagMode(eigenvalue_quasi_static=quasi_static, eigenvalue_lagged=lagged,
                       time_constants_s=taus, fill_states=states_per_pad)
