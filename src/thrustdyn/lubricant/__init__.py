"""Lubricant properties vs temperature (Walther / ASTM D341 viscosity).

>>> from thrustdyn.units import m2_s_to_cst
>>> oil = get_lubricant("ISO VG32")
>>> round(float(m2_s_to_cst(oil.kinematic_viscosity_m2_s(328.15))), 1)
18.0
"""

from thrustdyn.lubricant.oil import Lubricant
from thrustdyn.lubricant.walther import walther_coefficients, walther_kinematic_viscosity_cSt


def get_lubricant(name: str) -> Lubricant:
    """A named lubricant of :mod:`thrustdyn.parameter_sets` (ISO VG32, VG46, VG68).

    Parameters
    ----------
    name : str
        Its name, e.g. ``"ISO VG32"``.

    Returns
    -------
    Lubricant

    Raises
    ------
    InputError
        If no lubricant has that name.
    """
    from thrustdyn.parameter_sets.lubricants import get_lubricant as _get

    return _get(name)


__all__ = ["Lubricant", "get_lubricant", "walther_coefficients", "walther_kinematic_viscosity_cSt"]
