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


def l_min_to_m3_s(flow_l_min):
    """Volume flow Q [m³/s] = Q [l/min]·10⁻³/60."""
    return flow_l_min * (1e-3 / 60.0)


def m3_s_to_l_min(flow_m3_s):
    """Volume flow Q [l/min] = Q [m³/s]·60·10³."""
    return flow_m3_s * 6e4
