"""Test support: the analytic inverse-square film law (:mod:`support.analytic_bearing`) as a
bearing kind of the case schema, ``kind = "inverse-square"`` (registered on import).

It shows the bearing-kind seam of ``thrustdyn.case.bearing_kinds``: an entry model and a
force-law builder, and nothing else, make a bearing type that case files, case_bearing_laws
and the models' commands take. Entry fields: ``clearance_um`` (total float [µm]),
``centred_stiffness_N_m`` and ``centred_damping_N_s_m`` (net k and c at the centred collar).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from support.analytic_bearing import InverseSquareBearing
from thrustdyn.case import BearingEntry, BearingKind, register_bearing_kind
from thrustdyn.units import um_to_m

KIND = "inverse-square"


class InverseSquareEntry(BearingEntry):
    """A [[bearings]] entry of kind "inverse-square".

    Attributes
    ----------
    clearance_um : float
        Total axial float [µm], > 0.
    centred_stiffness_N_m : float
        Net stiffness at the centred collar [N/m], > 0.
    centred_damping_N_s_m : float
        Net damping at the centred collar [N·s/m], >= 0.
    """

    kind: Literal["inverse-square"] = KIND
    clearance_um: float = Field(gt=0)
    centred_stiffness_N_m: float = Field(gt=0)
    centred_damping_N_s_m: float = Field(0.0, ge=0)


def inverse_square_laws(requests, options):
    """One InverseSquareBearing per request (no pad solutions: options are not used)."""
    return [InverseSquareBearing.from_centred_stiffness(
        um_to_m(r.entry.clearance_um), r.entry.centred_stiffness_N_m,
        r.entry.centred_damping_N_s_m) for r in requests]


INVERSE_SQUARE = register_bearing_kind(BearingKind(KIND, InverseSquareEntry, inverse_square_laws))
