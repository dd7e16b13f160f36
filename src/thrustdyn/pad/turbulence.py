"""Flow regime and turbulent film coefficients.

Local Reynolds number Re = ρ Ω r h/μ (Couette, on the film thickness). Laminar: k_r = k_θ = 12,
shear factor 1. Turbulent option (off by default): Ng–Pan linearised coefficients as given by
Taylor & Dowson (1974), k_θ = 12 + 0.0136 Re^0.90 (sliding direction), k_r = 12 + 0.0043 Re^0.96,
and the Couette shear factor C_f = 1 + 0.0012 Re^0.94 (Constantinescu). Regime criterion: laminar
below Re = 1000, fully turbulent above 2000, a linear blend of the coefficients in between
(``PadSolverOptions.turbulence_onset_reynolds`` and ``..._full_reynolds``).

Since Re ∝ h at frozen viscosity, the coefficients move with the film: the exact linearisation
of G = h³/(kμ) is dG/G = (3 − d ln k/d ln Re)·dh/h (``turbulent_log_slopes``).
"""

from __future__ import annotations

import numpy as np

LAMINAR_FLOW_COEFFICIENT = 12.0


def local_reynolds(density_kg_m3, speed_rad_s, r_m, film_m, viscosity_Pa_s):
    """Local Couette Reynolds number Re = ρ Ω r h / μ.

    Parameters
    ----------
    density_kg_m3 : float
        ρ [kg/m³].
    speed_rad_s : float
        Ω [rad/s].
    r_m, film_m : numpy.ndarray
        Radius r and film h [m].
    viscosity_Pa_s : numpy.ndarray
        μ [Pa·s].

    Returns
    -------
    numpy.ndarray
        Re [-].
    """
    return density_kg_m3 * speed_rad_s * r_m * film_m / viscosity_Pa_s


def turbulence_weight(reynolds, onset: float, full: float):
    """Blend weight of the turbulent coefficients: 0 laminar (Re <= onset), 1 fully turbulent
    (Re >= full), linear in between.

    Parameters
    ----------
    reynolds : numpy.ndarray
        Re [-].
    onset, full : float
        Ends of the transition [-].

    Returns
    -------
    numpy.ndarray
        w in [0, 1].
    """
    return np.clip((reynolds - onset) / (full - onset), 0.0, 1.0)


_NG_PAN_R = (0.0043, 0.96)  # k_r − 12 = w·a·Re^n
_NG_PAN_THETA = (0.0136, 0.90)
_CONSTANTINESCU_SHEAR = (0.0012, 0.94)


def turbulent_coefficients(reynolds, onset: float = 1000.0, full: float = 2000.0):
    """Ng–Pan flow coefficients and the Couette shear factor, blended by the regime weight w.

    k_r = 12 + w·0.0043 Re^0.96, k_θ = 12 + w·0.0136 Re^0.90 (Taylor & Dowson, J. Lubr. Technol.
    96 (1974)), C_f = 1 + w·0.0012 Re^0.94 (Constantinescu).

    Parameters
    ----------
    reynolds : numpy.ndarray
        Re [-].
    onset, full : float
        Ends of the transition [-].

    Returns
    -------
    k_r, k_theta, shear : numpy.ndarray
        Coefficients of G = h³/(kμ) [-] and C_f [-].
    """
    re = np.asarray(reynolds, dtype=float)
    w = turbulence_weight(re, onset, full)
    (a_r, n_r), (a_t, n_t), (a_s, n_s) = _NG_PAN_R, _NG_PAN_THETA, _CONSTANTINESCU_SHEAR
    k_theta = LAMINAR_FLOW_COEFFICIENT + w * a_t * re**n_t
    k_r = LAMINAR_FLOW_COEFFICIENT + w * a_r * re**n_r
    shear = 1.0 + w * a_s * re**n_s
    return k_r, k_theta, shear


def turbulent_log_slopes(reynolds, onset: float = 1000.0, full: float = 2000.0):
    """Log slopes d ln k/d ln Re of the blended coefficients (0 laminar).

    k = 12 + w(Re)·a·Re^n: Re·dk/dRe = (Re·w'(Re) + n·w)·a·Re^n, w' = 1/(full − onset) inside
    the blend (one-sided at its ends, where the blend has a kink).

    Parameters
    ----------
    reynolds : numpy.ndarray
        Re [-].
    onset, full : float
        Ends of the transition [-].

    Returns
    -------
    slope_r, slope_theta : numpy.ndarray
        d ln k_r/d ln Re and d ln k_θ/d ln Re [-].
    """
    re = np.asarray(reynolds, dtype=float)
    w = turbulence_weight(re, onset, full)
    dw = np.where((re > onset) & (re < full), 1.0 / (full - onset), 0.0)
    slopes = []
    for a, n in (_NG_PAN_R, _NG_PAN_THETA):
        part = a * re**n
        slopes.append((re * dw + n * w) * part / (LAMINAR_FLOW_COEFFICIENT + w * part))
    return slopes[0], slopes[1]


def flow_factor_film_exponents(reynolds, turbulent: bool, onset: float = 1000.0, full: float = 2000.0):
    """Film exponents d ln G/d ln h of the flow factors at frozen viscosity.

    3 laminar; 3 − d ln k/d ln Re with the turbulent option (Re ∝ h).

    Parameters
    ----------
    reynolds : numpy.ndarray
        Re [-].
    turbulent : bool
        Turbulent option.
    onset, full : float
        Ends of the transition [-].

    Returns
    -------
    e_r, e_theta : float or numpy.ndarray
        [-].
    """
    if not turbulent:
        return 3.0, 3.0
    s_r, s_t = turbulent_log_slopes(reynolds, onset, full)
    return 3.0 - s_r, 3.0 - s_t
