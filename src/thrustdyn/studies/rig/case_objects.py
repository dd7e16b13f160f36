"""Helpers on a case (reusing the layers' own builders, so cache keys match theirs): the pad
solver options and the bearings at the operating point."""

from __future__ import annotations

from pydantic import ValidationError

from thrustdyn.errors import InputError
from thrustdyn.io.case import Case

def _pad_options(case: Case):
    from thrustdyn.pad.options import PadSolverOptions

    try:
        return PadSolverOptions(**case.pad_solver)
    except ValidationError as error:
        first = error.errors()[0]
        field = ".".join(str(p) for p in first["loc"])
        raise InputError(f"pad_solver.{field}", first.get("input"), first["msg"]) from None
    except TypeError as error:
        raise InputError("pad_solver", case.pad_solver, str(error)) from None


def case_bearing_objects(case: Case) -> dict:
    """DoubleSidedBearing of each [[bearings]] entry at the case's operating point (rigid
    pivots), built as studies/case_system.case_bearing_laws builds them."""
    from thrustdyn.bearing import DoubleSidedBearing

    options = _pad_options(case)
    op = case.operating
    return {b.name: DoubleSidedBearing.from_names(
        b.parameter_set, clearance_um=b.clearance_um, speed_rpm=op.speed_rpm,
        inlet_temperature_C=op.inlet_temperature_C, lubricant=case.lubricant,
        reverse=b.reverse_parameter_set, pad_options=options) for b in case.bearings}
