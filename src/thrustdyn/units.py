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


def rpm_to_hz(speed_rpm):
    """Rotation frequency f [Hz] = n [rpm]/60 (the 1X line of a Campbell diagram)."""
    return speed_rpm / 60.0


def celsius_to_kelvin(t_C):
    """T [K] = T [°C] + 273.15."""
    return t_C + ZERO_CELSIUS_K


def kelvin_to_celsius(t_K):
    """T [°C] = T [K] − 273.15."""
    return t_K - ZERO_CELSIUS_K


def cst_to_m2_s(nu_cSt):
    """Kinematic viscosity ν [m²/s] = 1e-6·ν [cSt] (1 cSt = 1 mm²/s)."""
    return nu_cSt * 1e-6


def m2_s_to_cst(nu_m2_s):
    """Kinematic viscosity ν [cSt] = 1e6·ν [m²/s]."""
    return nu_m2_s * 1e6


def mm_to_m(x_mm):
    """Length [m] = x [mm] / 1000 (correctly rounded: 150 mm gives the literal 0.15 m)."""
    return x_mm / 1e3


def gpa_to_pa(e_GPa):
    """Pressure or modulus [Pa] = 1e9·E [GPa]."""
    return e_GPa * 1e9


def hz_to_rad_s(f_Hz):
    """ω [rad/s] = 2π·f [Hz]."""
    return 2.0 * math.pi * f_Hz


def rad_s_to_hz(omega_rad_s):
    """f [Hz] = ω/(2π)."""
    return omega_rad_s / (2.0 * math.pi)


def m_to_um(x_m):
    """Length [µm] = 1e6·x [m]."""
    return x_m * 1e6


def um_to_m(x_um):
    """Length [m] = 1e-6·x [µm]."""
    return x_um * 1e-6


def m_to_mm(x_m):
    """Length [mm] = 1e3·x [m]."""
    return x_m * 1e3


def s_to_ms(t_s):
    """Time [ms] = 1e3·t [s]."""
    return t_s * 1e3


def pa_to_mpa(p_Pa):
    """Pressure [MPa] = 1e-6·p [Pa]."""
    return p_Pa * 1e-6


def n_to_kn(f_N):
    """Force [kN] = 1e-3·F [N]."""
    return f_N * 1e-3


def kn_to_n(f_kN):
    """Force [N] = 1e3·F [kN]."""
    return f_kN * 1e3


def rad_to_mrad(angle_rad):
    """Angle [mrad] = 1e3·θ [rad]."""
    return angle_rad * 1e3


def mrad_to_rad(angle_mrad):
    """Angle [rad] = 1e-3·θ [mrad]."""
    return angle_mrad * 1e-3


def deg_to_rad(angle_deg):
    """Angle [rad] = π/180·θ [°] (the same bits as ``math.radians`` and ``numpy.deg2rad``)."""
    return angle_deg * (math.pi / 180.0)


def rad_to_deg(angle_rad):
    """Angle [°] = 180/π·θ [rad] (the same bits as ``math.degrees`` and ``numpy.rad2deg``)."""
    return angle_rad * (180.0 / math.pi)


def mm_s_to_m_s(v_mm_s):
    """Velocity [m/s] = 1e-3·v [mm/s] (balance grades, ISO 21940-11, are in mm/s)."""
    return v_mm_s * 1e-3


def l_min_to_m3_s(flow_l_min):
    """Volume flow [m³/s] = Q [l/min]/6e4 (1e-3 m³ per l, 60 s per min)."""
    return flow_l_min / 6e4


def m3_s_to_l_min(flow_m3_s):
    """Volume flow [l/min] = 6e4·Q [m³/s] (1e3 l per m³, 60 s per min)."""
    return flow_m3_s * 6e4


def n_m_to_n_um(k_N_m):
    """Stiffness [N/µm] = 1e-6·k [N/m]."""
    return k_N_m * 1e-6


def n_m_to_mn_m(k_N_m):
    """Stiffness [MN/m] = 1e-6·k [N/m]."""
    return k_N_m * 1e-6


def mn_m_to_n_m(k_MN_m):
    """Stiffness [N/m] = 1e6·k [MN/m]."""
    return k_MN_m * 1e6


def n_s_m_to_kn_s_mm(c_N_s_m):
    """Damping coefficient [kN·s/mm] = 1e-6·c [N·s/m] (1e-3 kN per N, 1e-3 m per mm)."""
    return c_N_s_m * 1e-6


def w_to_kw(power_W):
    """Power [kW] = 1e-3·P [W]."""
    return power_W * 1e-3


# -- units in names ------------------------------------------------------------------------------
UNIT_SUFFIXES = (
    ("_Nm_rad", "N·m/rad"), ("_N_s_m", "N·s/m"), ("_l_min", "l/min"), ("_m3_s", "m³/s"),
    ("_kg_m2", "kg·m²"), ("_N_m", "N/m"), ("_MN_m", "MN/m"), ("_rad_s", "rad/s"),
    ("_kN", "kN"), ("_um", "µm"), ("_mm", "mm"), ("_mrad", "mrad"), ("_rpm", "rpm"),
    ("_Hz", "Hz"), ("_kg", "kg"), ("_kW", "kW"), ("_MPa", "MPa"), ("_Pa", "Pa"), ("_C", "°C"),
    ("_K", "K"), ("_N", "N"), ("_W", "W"), ("_m", "m"), ("_s", "s"), ("_rad", "rad"),
)
"""The convention of units in names: a name ends with ``_<unit>`` (``clearance_um``,
``inlet_temperature_C``, ``tilting_stiffness_Nm_rad``); suffix -> the unit as printed. Longer
suffixes first (``_N_s_m`` before ``_m``)."""


def split_unit_suffix(name: str) -> tuple[str, str]:
    """A name's stem and the unit its suffix names (:data:`UNIT_SUFFIXES`):
    ``split_unit_suffix("clearance_um") = ("clearance", "µm")``.

    Parameters
    ----------
    name : str
        A variable or case field name (its last dotted part is read), e.g. ``clearance_um``.

    Returns
    -------
    tuple of (str, str)
        The stem (``clearance``) and the printed unit (``µm``); (name, "") without a unit
        suffix.
    """
    last = str(name).split(".")[-1]
    for suffix, unit in UNIT_SUFFIXES:
        if last.endswith(suffix) and len(last) > len(suffix):
            return last[: -len(suffix)], unit
    return last, ""


def unit_text(units: str | None) -> str:
    """A ``units`` attribute as printed: ``unit_text("um") = "µm"``, ``N*m/rad`` -> ``N·m/rad``; ``1``,
    ``-`` or empty (dimensionless) -> "".

    Parameters
    ----------
    units : str or None
        The attribute.

    Returns
    -------
    str
    """
    if not units or units in ("1", "-"):
        return ""
    text = str(units).replace("*", "·")
    return "µm" if text == "um" else text
