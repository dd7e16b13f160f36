"""Lubricant properties vs temperature (Walther / ASTM D341 viscosity).

Named lubricants (ISO VG32, VG46, VG68) are parameter sets (thrustdyn.parameter_sets.lubricants),
built by ``thrustdyn.case.build_lubricant``.
"""

from thrustdyn.lubricant.oil import Lubricant
from thrustdyn.lubricant.walther import walther_coefficients, walther_kinematic_viscosity_cSt

__all__ = ["Lubricant", "walther_coefficients", "walther_kinematic_viscosity_cSt"]
