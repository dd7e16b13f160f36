"""Walther / ASTM D341 viscosity-temperature relation.

log10(log10(nu + 0.7)) = A - B·log10(T),  nu in cSt (mm²/s), T in K.
Valid for nu >= 2 cSt (ASTM D341's simple form, which covers turbine oils in bearing service).
"""

from __future__ import annotations

import math

import numpy as np

WALTHER_SHIFT_CST = 0.7
WALTHER_MIN_CST = 2.0  # lower end of the simple form's validity


def walther_coefficients(
    t1_K: float, nu1_cSt: float, t2_K: float, nu2_cSt: float
) -> tuple[float, float]:
    """Constants (A, B) of the Walther line through two catalogue points.

    log10 log10(ν + 0.7) = A − B·log10 T (ASTM D341), so
    B = (z1 − z2)/(log10 T2 − log10 T1), A = z1 + B·log10 T1 with z = log10 log10(ν + 0.7).

    Parameters
    ----------
    t1_K, t2_K : float
        Catalogue temperatures [K].
    nu1_cSt, nu2_cSt : float
        Kinematic viscosities at them [cSt].

    Returns
    -------
    a, b : float
        A and B [-] (ν in cSt, T in K).
    """
    z1 = np.log10(np.log10(nu1_cSt + WALTHER_SHIFT_CST))
    z2 = np.log10(np.log10(nu2_cSt + WALTHER_SHIFT_CST))
    b = (z1 - z2) / (np.log10(t2_K) - np.log10(t1_K))
    a = z1 + b * np.log10(t1_K)
    return float(a), float(b)


def walther_kinematic_viscosity_cSt(temperature_K, a: float, b: float):
    """Kinematic viscosity of the Walther law, ν = 10^(10^(A − B·log10 T)) − 0.7.

    Parameters
    ----------
    temperature_K : float or array_like
        Temperature T [K].
    a, b : float
        Walther constants (:func:`walther_coefficients`).

    Returns
    -------
    numpy.ndarray
        ν [cSt].
    """
    t = np.asarray(temperature_K, dtype=float)
    with np.errstate(over="ignore"):  # far below the law's range: ν = inf, refused by callers
        return 10.0 ** (10.0 ** (a - b * np.log10(t))) - WALTHER_SHIFT_CST


def walther_point(temperature_K: float, a: float, b: float) -> tuple[float, float]:
    """ν and d ln ν/dT of the Walther law at one temperature, as Python floats (the scalar form
    of :func:`walther_viscosity_and_slope`, for scalar root finding, where the array form's
    overhead dominates).

    Parameters
    ----------
    temperature_K : float
        Temperature T [K], finite and > 0.
    a, b : float
        Walther constants.

    Returns
    -------
    nu_cSt, dlog_nu_dT : float
        ν [cSt] (inf far below the law's range) and d ln ν/dT [1/K].
    """
    z = 10.0 ** (a - b * math.log10(temperature_K))  # log10(nu + 0.7)
    try:
        nu_shift = 10.0**z
    except OverflowError:  # far below the law's range, as the array form's inf
        return math.inf, -math.inf
    nu = nu_shift - WALTHER_SHIFT_CST
    return nu, nu_shift * math.log(10.0) * (-b * z / temperature_K) / nu


def walther_viscosity_and_slope(temperature_K, a: float, b: float):
    """ν and d ln ν/dT of the Walther law from one evaluation (ν the number of
    :func:`walther_kinematic_viscosity_cSt`).

    With z = log10(ν + 0.7) = 10^(A − B·log10 T): dz/dT = −B·z/T and
    d ln ν/dT = (ν + 0.7)·ln 10·(dz/dT)/ν.

    Parameters
    ----------
    temperature_K : float or array_like
        Temperature T [K].
    a, b : float
        Walther constants.

    Returns
    -------
    nu_cSt, dlog_nu_dT : numpy.ndarray
        ν [cSt] (inf far below the law's range) and d ln ν/dT [1/K].
    """
    t = np.asarray(temperature_K, dtype=float)
    z = 10.0 ** (a - b * np.log10(t))  # log10(nu + 0.7)
    with np.errstate(over="ignore"):  # far below the law's range: ν = inf, refused by callers
        nu_shift = 10.0**z
    nu = nu_shift - WALTHER_SHIFT_CST
    # d(nu+0.7)/dT = (nu+0.7)·ln10·dz/dT ; dz/dT = z·ln10·(-b/(T ln10)) = -b z / T
    with np.errstate(invalid="ignore"):
        return nu, nu_shift * np.log(10.0) * (-b * z / t) / nu
