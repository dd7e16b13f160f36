"""Named lubricants, as data (catalogue viscosities and constant properties).

ISO VG32: the rig's oil (reference paper, section 2.2); 32 cSt at 40 °C and 5.4 cSt at 100 °C
(guide §1, Walther A ≈ 9.5308, B ≈ 3.7466). ISO VG46 (46 cSt / 6.8 cSt) and ISO VG68
(68 cSt / 8.7 cSt): catalogue-typical values of mineral turbine oils of viscosity index ≈ 100
(the ISO 3448 grade fixes the 40 °C value; the 100 °C value is the typical catalogue one).
Density 870 kg/m³ at 15 °C (-0.064 %/K), c_p 1950 J/(kg·K), k 0.13 W/(m·K) for all three
(guide §1; VG46/68 densities are within ±1 % of it in turbine-oil catalogues).

Each set holds the fields of ``thrustdyn.lubricant.Lubricant`` (name included) and its
``source``; ``thrustdyn.case.build_lubricant`` turns a name into a Lubricant.
"""

from __future__ import annotations

from typing import Any, Mapping

from thrustdyn.errors import InputError
from thrustdyn.parameter_sets._frozen import frozen

_TURBINE_OIL = dict(
    t1_C=40.0,
    t2_C=100.0,
    density_15C_kg_m3=870.0,
    density_coefficient_per_K=6.4e-4,
    specific_heat_J_kgK=1950.0,
    thermal_conductivity_W_mK=0.13,
)

LUBRICANTS: Mapping[str, Mapping[str, Any]] = frozen({
    "ISO VG32": frozen(dict(
        name="ISO VG32", nu1_cSt=32.0, nu2_cSt=5.4,
        source="guide §1 / paper §2.2 (rig oil): 32 cSt @40 °C, 5.4 cSt @100 °C", **_TURBINE_OIL,
    )),
    "ISO VG46": frozen(dict(
        name="ISO VG46", nu1_cSt=46.0, nu2_cSt=6.8,
        source="catalogue-typical ISO VG46 turbine oil: 46 cSt @40 °C, 6.8 cSt @100 °C",
        **_TURBINE_OIL,
    )),
    "ISO VG68": frozen(dict(
        name="ISO VG68", nu1_cSt=68.0, nu2_cSt=8.7,
        source="catalogue-typical ISO VG68 turbine oil: 68 cSt @40 °C, 8.7 cSt @100 °C",
        **_TURBINE_OIL,
    )),
})
"""Lubricant name -> Lubricant fields (temperatures in °C, viscosities in cSt, SI otherwise)."""


def lubricant_key(name: str) -> str:
    """The canonical name of a lubricant ('VG32', 'iso vg 32', 'ISO-VG32' -> 'ISO VG32').

    Parameters
    ----------
    name : str
        A lubricant name as a user writes it.

    Returns
    -------
    str
        The key of :data:`LUBRICANTS` it stands for (not checked to exist).
    """
    key = "".join(str(name).upper().split()).replace("ISOVG", "ISO VG").replace("-", "")
    if not key.startswith("ISO VG"):
        key = "ISO " + key if key.startswith("VG") else key
    return key


def lubricant_parameters(name: str) -> Mapping[str, Any]:
    """The fields of a named lubricant.

    Parameters
    ----------
    name : str
        'ISO VG32', 'VG32', 'iso vg 46' ... (see :func:`lubricant_key`).

    Returns
    -------
    Mapping[str, Any]
        The keyword arguments of ``Lubricant`` (with ``name`` and ``source``).

    Raises
    ------
    InputError
        If the name is unknown (field ``lubricant``, the value as given).
    """
    key = lubricant_key(name)
    if key not in LUBRICANTS:
        raise InputError("lubricant", name, f"unknown; available: {sorted(LUBRICANTS)}")
    return LUBRICANTS[key]
