"""The pad's own motion condensed out of its film: the one pad-tilt condensation of thrustdyn.

Film coordinates of a pad y = (h_p [m], pitch, roll [rad]) = E·q + p: q the motion of the
collar (mapped by E, bearing.collar_law.pad_plane_map, or the axial entry alone) and
p = (d, t_pitch, t_roll) the pad's own motion (its pivot deflection d on a compliant pivot, its
two tilts). With the film's restoring force −Z·y, Z(ω) = K + iωC (K, C of
:func:`thrustdyn.pad.pad_dynamic_coefficients`) and the pad's own dynamic stiffness

    D(ω) = diag(k_p + iω·c_p − ω²·m_p,  iω·c_t − ω²·J_p,  iω·c_t − ω²·J_r)

(pivot spring k_p, pivot damping c_p, pad mass m_p; tilt damping c_t, pitch and roll inertias
J_p, J_r about the pivot), harmonic motion at ω gives the pad's equations
(Z + D)_PP·p_P = −Z_{P,:}·E·q for the pad DOFs P that move (the tilts; the pivot deflection too on
a compliant pivot), so the film force on the collar is −Eᵀ·Z_eff·E·q with the Schur complement

    Z_eff(ω) = Z − Z_{:,P}·(Z + D)_PP⁻¹·Z_{P,:}.

Its axial entry Z_eff[0, 0] is the reduced axial impedance of one pad on a rigid pivot
(bearing.condensation.reduced_impedance): ω → 0 the free-tilt stiffness −dW/dh_p, ω → ∞
the frozen tilt. Reference: Lund, J. W., "Spring and damping coefficients for the tilting-pad
journal bearing", ASLE Trans. 7 (1964) 342–352 (the pad assembly).
"""

from __future__ import annotations

import math

import numpy as np


def condensed_pad_impedance(K, C, omega_rad_s, pad_inertia_kg_m2,
                            pivot_stiffness_N_m: float = math.inf, *,
                            pad_mass_kg: float = 0.0, pivot_damping_N_s_m: float = 0.0,
                            tilt_damping_N_m_s_rad: float = 0.0, fill_lag=None) -> np.ndarray:
    """Z_eff(ω) (3×3 complex) seen through the film coordinates of a pad on its pivot.

    Z_eff = Z − Z_{:,P} (Z + D)_PP⁻¹ Z_{P,:} (module docstring), P = (pitch, roll) on a rigid
    pivot, (d, pitch, roll) on a compliant one.

    Parameters
    ----------
    K : array_like
        Pad film stiffness, shape (3, 3), in film coordinates (h_p [m], pitch [rad],
        roll [rad]) [N/m, N/rad, N·m/m, N·m/rad].
    C : array_like
        Pad film damping, shape (3, 3), same coordinates [N·s/m, N·s/rad, N·m·s/m,
        N·m·s/rad].
    omega_rad_s : float or array_like
        Vibration frequency ω [rad/s] (complex: continued to complex frequency, ω = −iλ).
    pad_inertia_kg_m2 : float, (float, float) or None
        Pad tilt inertia J about the pivot [kg·m²], or the pair (pitch J_p, roll J_r)
        (None: massless pad, J = 0).
    pivot_stiffness_N_m : float, optional
        Pivot spring stiffness k_p [N/m]; inf (default) for a rigid pivot (P = pitch, roll).
    pad_mass_kg : float, optional
        Pad mass m_p [kg] on a compliant pivot (0: massless axially).
    pivot_damping_N_s_m : float, optional
        Pivot translation damping c_p [N·s/m] on a compliant pivot.
    tilt_damping_N_m_s_rad : float, optional
        Tilt damping c_t [N·m·s/rad] on pitch and roll.
    fill_lag : FillLag or InletStripLag, optional
        The lagged fill of a starved pad, either inlet layer
        (:func:`thrustdyn.pad.dynamics.pad_fill_lag`): its ``impedance(ω)`` (L(ω)·m ⊗ (a_K +
        iω a_C), or the strip's matrix form) is added to Z; None (default): the quasi-static
        fill.

    Returns
    -------
    numpy.ndarray
        Z_eff(ω), complex, shape ``np.shape(omega_rad_s) + (3, 3)``, in the units of K.
    """
    w = np.atleast_1d(np.asarray(omega_rad_s))
    w = w.astype(complex if np.iscomplexobj(w) else float)
    Z = (np.asarray(K, dtype=float)[None] + 1j * w[:, None, None]
         * np.asarray(C, dtype=float)[None])
    if fill_lag is not None:
        Z = Z + fill_lag.impedance(w)
    if pad_inertia_kg_m2 is None:
        j_pitch = j_roll = 0.0
    elif np.ndim(pad_inertia_kg_m2) == 0:
        j_pitch = j_roll = float(pad_inertia_kg_m2)
    else:
        j_pitch, j_roll = (float(v) for v in pad_inertia_kg_m2)
    rigid = math.isinf(pivot_stiffness_N_m)
    P = [1, 2] if rigid else [0, 1, 2]
    D = np.zeros_like(Z)
    D[:, 1, 1] = 1j * w * tilt_damping_N_m_s_rad - w**2 * j_pitch
    D[:, 2, 2] = 1j * w * tilt_damping_N_m_s_rad - w**2 * j_roll
    if not rigid:
        D[:, 0, 0] = pivot_stiffness_N_m + 1j * w * pivot_damping_N_s_m - w**2 * pad_mass_kg
    A = (Z + D)[:, P][:, :, P]
    out = Z - Z[:, :, P] @ np.linalg.solve(A, Z[:, P, :])
    return out.reshape(np.shape(omega_rad_s) + (3, 3))
