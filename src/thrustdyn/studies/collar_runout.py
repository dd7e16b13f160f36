"""Forces of a collar runout: a static misalignment of the collar face turning with the shaft.

A collar whose face is not square to the shaft axis wobbles as the shaft turns: its tilt
relative to the (stationary) pads is a vector of constant size γ turning at the shaft speed Ω,

    a(t) = γ·(cos Ωt, sin Ωt),   ȧ(t) = γΩ·(−sin Ωt, cos Ωt),   γ = e_r / r_p,

e_r the face's axial runout (zero-to-peak) at the pivot radius r_p. The pads see it through the
collar film law (bearing.collar_law: pad k at its pivot (X_k, Y_k) = r_p(cos ψ_k, sin ψ_k) sees
the film s_k = x + Y_k·a_x − X_k·a_y, i.e. x + e_r·sin(ψ_k − Ωt)), each pad on its side's
per-pad load and squeeze damping. The generalised forces Q = (F, M_x, M_y) over one
revolution are periodic in Ωt; their Fourier lines are the runout's excitation:

- identical pads, N per side, equally spaced: Σ_k sin^n(ψ_k − Ωt) holds only the harmonics
  m·Ω with m ≡ 0 (mod N), so the axial force has lines at 0 and N·Ω, 2N·Ω, ... only (the
  pad-passing frequency and its multiples; a line at N·Ω needs the N-th order of the pad
  law: of order w⁽ᴺ⁾(s)·e_r^N/(2^(N−1)(N−1)!), tiny unless the film is close to e_r), and
  none at 1X;
- the moments, first order in γ, are a vector turning with the shaft: lines at 1X (the
  collar tilting stiffness times γ, K_θ·γ) and at (N ± 1)·Ω.

Assumed: the pads follow the wobble quasi-statically (massless pads on free pivots, the
tables' convention), identical equally spaced pads, the collar's mean position held (the
axial response to the lines is computed separately, linearly), no thermal effect of the
wobble. A pad-to-pad difference (pivot heights, loads) would add an axial 1X line; it is not
modelled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.units import rad_s_to_hz


ROUND_OFF = 1e-13
"""Lines below ROUND_OFF × the largest sample of their force are reported as 0 (the sum over
the pads cancels them to round-off: not a physical line)."""


@dataclass(frozen=True)
class RunoutLines:
    """Fourier lines of the runout's forces on the collar at one position.

    Attributes
    ----------
    shaft_frequency_Hz : float
        Ω/2π [Hz].
    n_pads : int
        N, pads of the direct side (the pad-passing order).
    tilt_rad : float
        γ [rad].
    orders : numpy.ndarray
        (m,) harmonic orders 0 … 2N+1 of the shaft speed.
    axial_force_N : numpy.ndarray
        (m,) zero-to-peak axial force of each order [N] (order 0: the mean; 0 below the
        round-off of the pad sum, ``ROUND_OFF``).
    moment_Nm : numpy.ndarray
        (m,) zero-to-peak moment about the bearing x axis of each order [N·m] (the y axis
        carries the same amplitudes a quarter turn later).
    """

    shaft_frequency_Hz: float
    n_pads: int
    tilt_rad: float
    orders: np.ndarray
    axial_force_N: np.ndarray
    moment_Nm: np.ndarray

    def axial_force_at(self, order: int) -> float:
        """Zero-to-peak axial force [N] at ``order``·Ω."""
        return float(self.axial_force_N[order])

    def moment_at(self, order: int) -> float:
        """Zero-to-peak moment [N·m] at ``order``·Ω."""
        return float(self.moment_Nm[order])


def runout_lines(law, x_m: float, runout_m: float, pivot_radius_m: float,
                 shaft_speed_rad_s: float, n_samples_per_pad: int = 16) -> RunoutLines:
    """The Fourier lines of F, M_x of a collar law under a face runout turning at Ω.

    Parameters
    ----------
    law : CollarFilmLaw
        A collar law (``generalised_forces(q, qdot)`` and ``n_pads``; bearing.collar_law).
    x_m : float
        Mean collar position [m] (e.g. the static equilibrium under the load).
    runout_m : float
        e_r, axial runout of the face at the pivot radius, zero-to-peak [m], ≥ 0.
    pivot_radius_m : float
        r_p [m], > 0.
    shaft_speed_rad_s : float
        Ω [rad/s], > 0.
    n_samples_per_pad : int
        Samples per pad pitch 2π/N over the revolution (≥ 4: the lines up to order 2N+1 are
        resolved without aliasing).

    Returns
    -------
    RunoutLines

    Raises
    ------
    InputError
        For a negative runout, a non-positive radius or speed, or too few samples.
    FilmClosureError
        When a pad's film closes under the wobble.
    """
    if not (np.isfinite(runout_m) and runout_m >= 0):
        raise InputError("runout_um", runout_m, "must be finite and >= 0")
    if not pivot_radius_m > 0:
        raise InputError("pivot_radius_m", pivot_radius_m, "must be > 0")
    if not shaft_speed_rad_s > 0:
        raise InputError("speed_rpm", shaft_speed_rad_s, "must be > 0")
    if n_samples_per_pad < 4:
        raise InputError("n_samples_per_pad", n_samples_per_pad, "must be >= 4")
    n = int(law.n_pads[0])
    S = n * int(n_samples_per_pad)
    phase = 2 * np.pi * np.arange(S) / S
    gamma = runout_m / pivot_radius_m
    q = np.vstack([np.full(S, x_m), gamma * np.cos(phase), gamma * np.sin(phase)])
    qdot = np.vstack([np.zeros(S), -gamma * shaft_speed_rad_s * np.sin(phase),
                      gamma * shaft_speed_rad_s * np.cos(phase)])
    Q = law.generalised_forces(q, qdot)[0]
    spectrum = np.fft.rfft(Q[:2], axis=1) / S
    m = np.arange(2 * n + 2)
    amp = np.abs(spectrum[:, m]) * np.where(m == 0, 1.0, 2.0)
    floor = ROUND_OFF * np.max(np.abs(Q[:2]), axis=1, keepdims=True)
    amp = np.where(amp > floor, amp, 0.0)  # below the sum's round-off: no line
    return RunoutLines(float(rad_s_to_hz(shaft_speed_rad_s)), n, float(gamma), m,
                       amp[0], amp[1])
