"""Unit conversions at the boundary between user inputs (named with their unit) and SI inside."""

from __future__ import annotations

import math

ZERO_CELSIUS_K = 273.15


def rpm_to_rad_s(speed_rpm):
    """Angular speed Ω [rad/s] = 2π·n[rpm]/60."""
    return speed_rpm * (2.0 * math.pi / 60.0)


def rad_s_to_rpm(omega_rad_s):
    """n [rpm] = 60·Ω/(2π)."""
    return omega_rad_s * 60.0 / (2.0 * math.pi)


def celsius_to_kelvin(t_C):
    """T [K] = T [°C] + 273.15."""
    return t_C + ZERO_CELSIUS_K


def kelvin_to_celsius(t_K):
    """T [°C] = T [K] − 273.15."""
    return t_K - ZERO_CELSIUS_K


def hz_to_rad_s(f_Hz):
    """ω [rad/s] = 2π·f [Hz]."""
    return 2.0 * math.pi * f_Hz


def rad_s_to_hz(omega_rad_s):
    """f [Hz] = ω/(2π)."""
    return omega_rad_s / (2.0 * math.pi)


def m_to_um(length_m):
    """Length [µm] = 10⁶·length [m]."""
    return length_m * 1e6


def um_to_m(length_um):
    """Length [m] = 10⁻⁶·length [µm]."""
    return length_um * 1e-6


def N_to_kN(force_N):
    """Force [kN] = 10⁻³·force [N]."""
    return force_N * 1e-3


def kN_to_N(force_kN):
    """Force [N] = 10³·force [kN]."""
    return force_kN * 1e3
