"""Pad tilt condensed onto the axial DOF: reduced, frequency-dependent film coefficients.

Pad DOFs q = (h, pitch, roll): film at the pivot [m] and the two tilts [rad]. With the film
force/moments f = (W, M_pitch, M_roll) linearised as δf = −K·δq − C·δq̇ (K, C the restoring
stiffness and damping, 3x3) and pad rotary inertia J about the pivot, harmonic motion at ω gives
the impedance Z(ω) = K + iωC − ω²·diag(0, J, J). The tilts carry no external load, so

    Z_red(ω) = Z_hh − Z_ht · Z_tt⁻¹ · Z_th,     k(ω) = Re Z_red,  c(ω) = Im Z_red / ω.

Limits: ω → 0 (massless pads re-equilibrating: free tilt)
    k0 = K_hh − K_ht K_tt⁻¹ K_th,
    c0 = C_hh − C_ht K_tt⁻¹ K_th − K_ht K_tt⁻¹ C_th + K_ht K_tt⁻¹ C_tt K_tt⁻¹ K_th;

ω → ∞ (pads held by their inertia: frozen tilt) c → C_hh and k → K_hh − C_ht C_th / J
(the tilt amplitude falls as 1/ω but acts through a damping force growing as ω; the offset
vanishes when the squeeze couples axial motion and tilt weakly).
"""

from __future__ import annotations

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.pad.condensation import condensed_pad_impedance


def _check(K, C):
    K = np.asarray(K, dtype=float)
    C = np.asarray(C, dtype=float)
    if K.shape != (3, 3) or C.shape != (3, 3):
        raise InputError("K, C", (K.shape, C.shape), "pad coefficients must be 3x3")
    return K, C


def reduced_impedance(K, C, pad_inertia_kg_m2: float, frequency_rad_s, fill_lag=None) -> np.ndarray:
    """Axial impedance of one pad with its tilts condensed out, Z_red = Z_hh − Z_ht Z_tt⁻¹ Z_th.

    Z(ω) = K + iωC − ω²·diag(0, J, J) over q = (h, pitch, roll): the axial entry of the one
    condensation, :func:`thrustdyn.pad.condensed_pad_impedance` (rigid pivot), with checks.

    Parameters
    ----------
    K, C : array_like
        3×3 restoring stiffness and damping of the pad (:func:`thrustdyn.pad.pad_dynamic_coefficients`).
    pad_inertia_kg_m2 : float
        Pad inertia J about the pivot [kg·m²], >= 0.
    frequency_rad_s : float or array_like
        ω [rad/s], >= 0.
    fill_lag : FillLag or InletStripLag, optional
        A starved pad's lagged fill, either inlet layer (:func:`thrustdyn.pad.dynamics.pad_fill_lag`);
        None: quasi-static fill.

    Returns
    -------
    complex numpy.ndarray
        Z_red [N/m], of the shape of ``frequency_rad_s``.

    Raises
    ------
    InputError
        For matrices not 3×3, J < 0 or ω < 0.
    """
    K, C = _check(K, C)
    if pad_inertia_kg_m2 < 0:
        raise InputError("pad_inertia_kg_m2", pad_inertia_kg_m2, "must be >= 0")
    omega = np.asarray(frequency_rad_s, dtype=float)
    if np.any(omega < 0) or not np.all(np.isfinite(omega)):
        raise InputError("frequency_rad_s", frequency_rad_s, "must be finite and >= 0")
    return condensed_pad_impedance(K, C, omega, pad_inertia_kg_m2, fill_lag=fill_lag)[..., 0, 0]


def reduced_coefficients_from_pad(K, C, pad_inertia_kg_m2: float, frequency_rad_s, fill_lag=None):
    """Reduced stiffness and damping of one pad, k(ω) = Re Z_red, c(ω) = Im Z_red/ω.

    Parameters
    ----------
    K, C : array_like
        3×3 pad coefficients.
    pad_inertia_kg_m2 : float
        Pad inertia J [kg·m²].
    frequency_rad_s : float or array_like
        ω [rad/s]; at ω = 0, c is the limit c0 of :func:`free_tilt_limit`.
    fill_lag : FillLag or InletStripLag, optional
        A starved pad's lagged fill (either inlet layer); None: quasi-static fill. At ω → 0
        its term is iω·ΔC₀ + O(ω²) (ΔC₀ its ``low_frequency_damping()``: τ·m ⊗ a_K, F·T·a_K):
        k(0) is the quasi-static one, c(0) that of C + ΔC₀.

    Returns
    -------
    k, c : numpy.ndarray
        [N/m] and [N·s/m].
    """
    omega = np.asarray(frequency_rad_s, dtype=float)
    z = reduced_impedance(K, C, pad_inertia_kg_m2, omega, fill_lag)
    k = np.real(z)
    with np.errstate(divide="ignore", invalid="ignore"):
        c = np.where(omega > 0, np.imag(z) / np.where(omega > 0, omega, 1.0), 0.0)
    if np.any(omega == 0):
        C0 = C if fill_lag is None else np.asarray(C, dtype=float) + fill_lag.low_frequency_damping()
        c = np.where(omega == 0, free_tilt_limit(K, C0)[1], c)
    return k, c


def free_tilt_limit(K, C) -> tuple[float, float]:
    """The ω → 0 limit: massless pads following the axial motion (free tilt).

    k0 = K_hh − K_ht K_tt⁻¹ K_th,
    c0 = C_hh − C_ht K_tt⁻¹ K_th − K_ht K_tt⁻¹ C_th + K_ht K_tt⁻¹ C_tt K_tt⁻¹ K_th.

    Parameters
    ----------
    K, C : array_like
        3×3 pad coefficients.

    Returns
    -------
    k0, c0 : float
        [N/m] and [N·s/m].
    """
    K, C = _check(K, C)
    Ktt_inv = np.linalg.inv(K[1:, 1:])
    Kht, Kth = K[:1, 1:], K[1:, :1]
    Cht, Cth, Ctt = C[:1, 1:], C[1:, :1], C[1:, 1:]
    k0 = K[0, 0] - (Kht @ Ktt_inv @ Kth)[0, 0]
    c0 = (C[0, 0] - (Cht @ Ktt_inv @ Kth)[0, 0] - (Kht @ Ktt_inv @ Cth)[0, 0]
          + (Kht @ Ktt_inv @ Ctt @ Ktt_inv @ Kth)[0, 0])
    return float(k0), float(c0)


def frozen_tilt_limit(K, C, pad_inertia_kg_m2: float) -> tuple[float, float]:
    """The ω → ∞ limit: pads held by their inertia, c∞ = C_hh, k∞ = K_hh − C_ht·C_th/J.

    Parameters
    ----------
    K, C : array_like
        3×3 pad coefficients.
    pad_inertia_kg_m2 : float
        Pad inertia J [kg·m²], > 0.

    Returns
    -------
    k_inf, c_inf : float
        [N/m] and [N·s/m].

    Raises
    ------
    InputError
        If J <= 0.
    """
    K, C = _check(K, C)
    if pad_inertia_kg_m2 <= 0:
        raise InputError("pad_inertia_kg_m2", pad_inertia_kg_m2, "the frozen limit needs J > 0")
    offset = (C[:1, 1:] @ C[1:, :1])[0, 0] / pad_inertia_kg_m2
    return float(K[0, 0] - offset), float(C[0, 0])
