"""Named thrust-bearing sides (one side = one set of equal pads), as data in catalogue units.

DeCamillo rig, reference paper Table 3 (data from DeCamillo's study): OD 267 mm, ID 134 mm,
6 pads of 50.88° (bearing #1) or 8 pads of 38.18° (bearing #2), 60 % circumferential pivot
offset, leading-edge-groove (LEG) feeding, J_pad 1.291e-3 and 6.763e-4 kg·m² (the table prints
"Kg/m²"; a moment of inertia is kg·m²). Both sides of each bearing have the same pads.
Assumption (not in the paper): the pivot sits at mid-radius (pivot_radial_fraction = 0.5).

Each set holds the keyword arguments of ``PadGeometry.from_diameters_mm`` and its ``source``;
``thrustdyn.case.build_pad_geometry`` turns a name into a PadGeometry.
"""

from __future__ import annotations

from typing import Any, Mapping

from thrustdyn.parameter_sets._frozen import frozen, lookup

_TABLE3 = "Dassi, Chatterton & Pennacchi, Table 3 (from DeCamillo); radial pivot at mid-radius assumed"

BEARINGS: Mapping[str, Mapping[str, Any]] = frozen({
    "decamillo-1": frozen(dict(
        outer_diameter_mm=267.0, inner_diameter_mm=134.0, n_pads=6, pad_angle_deg=50.88,
        pivot_offset=0.6, pivot_radial_fraction=0.5, pad_inertia_kg_m2=1.291e-3,
        lubrication="LEG", source=_TABLE3,
    )),
    "decamillo-2": frozen(dict(
        outer_diameter_mm=267.0, inner_diameter_mm=134.0, n_pads=8, pad_angle_deg=38.18,
        pivot_offset=0.6, pivot_radial_fraction=0.5, pad_inertia_kg_m2=6.763e-4,
        lubrication="LEG", source=_TABLE3,
    )),
})
"""Bearing-side name -> pad parameters (diameters in mm, angle in degrees, J_pad in kg·m²)."""


def bearing_parameters(name: str) -> Mapping[str, Any]:
    """The pad parameters of a named bearing side.

    Parameters
    ----------
    name : str
        ``"decamillo-1"`` or ``"decamillo-2"`` (case and surrounding blanks ignored).

    Returns
    -------
    Mapping[str, Any]
        The keyword arguments of ``PadGeometry.from_diameters_mm`` (without ``name``) and
        ``source``.

    Raises
    ------
    InputError
        If the name is unknown (field ``bearing``).
    """
    return lookup(BEARINGS, str(name).strip().lower(), "bearing")
