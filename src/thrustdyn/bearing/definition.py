"""A double-sided thrust bearing: direct and reverse pad sets around one collar, in one float.

Collar position x [m] from the direct side: the direct pivot film is x, the reverse one cl − x
(paper eq. 3-4). Both sides share the speed, the oil and its inlet temperature.

Built in SI; ``thrustdyn.case.build_bearing`` builds one from named parameter sets and user
units (µm, rpm, °C).
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from thrustdyn.errors import InputError, input_error_from_validation
from thrustdyn.lubricant import Lubricant
from thrustdyn.pad import OilSupply, PadGeometry, PadSolverOptions


class DoubleSidedBearing(BaseModel):
    """Direct and reverse pad sets (reverse=None: the same pads as the direct side).

    pivot: optional per-pad pivot compliance with ``deflection_m(pad_load_N)`` (e.g. from
    thrustdyn.bearing.pivot); the pivot and the film carry the same load in series.
    A ValidationError of the fields is raised as InputError.

    Attributes
    ----------
    direct : PadGeometry
        The direct side's pads.
    reverse : PadGeometry or None
        The reverse side's pads (None: the direct pads).
    clearance_m : float
        Total axial float cl [m], > 0.
    lubricant : Lubricant
        The oil.
    speed_rad_s : float
        Collar speed Ω [rad/s], > 0.
    inlet_temperature_K : float
        Oil inlet temperature [K], > 0.
    pad_options : PadSolverOptions
        Options of the pad film solver.
    pivot : Any
        Pivot compliance model with ``deflection_m(pad_load_N)`` [m] of [N], or None (rigid).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, arbitrary_types_allowed=True)

    direct: PadGeometry
    reverse: PadGeometry | None = None
    clearance_m: float = Field(gt=0.0, description="Total axial float cl [m]")
    lubricant: Lubricant
    speed_rad_s: float = Field(gt=0.0, description="Collar speed Ω [rad/s]")
    inlet_temperature_K: float = Field(gt=0.0, description="Oil inlet temperature [K]")
    pad_options: PadSolverOptions = Field(default_factory=PadSolverOptions)
    pivot: Any = None
    oil_supply: OilSupply | None = Field(
        None, description="Oil fed to EACH side (OilSupply per pad or per side [m³/s]; a "
        "bearing's flow split equally: OilSupply(flow_m3_s=Q/2, per='side')); None: flooded")

    def __init__(self, **data):
        if data.get("pad_options", 0) is None:
            data.pop("pad_options")
        try:
            super().__init__(**data)
        except ValidationError as error:
            raise input_error_from_validation(error, "DoubleSidedBearing") from None

    @field_validator("clearance_m", "speed_rad_s", "inlet_temperature_K")
    @classmethod
    def _finite(cls, value: float) -> float:
        if not math.isfinite(value):
            raise ValueError("must be finite")
        return value

    @field_validator("pivot")
    @classmethod
    def _pivot_protocol(cls, value):
        if value is not None and not callable(getattr(value, "deflection_m", None)):
            raise ValueError("a pivot model needs a deflection_m(pad_load_N) method")
        return value

    @property
    def reverse_geometry(self) -> PadGeometry:
        """The reverse side's pads (the direct ones when reverse is None)."""
        return self.direct if self.reverse is None else self.reverse

    @property
    def identical_sides(self) -> bool:
        """True when both sides use the same pad set (one per-side curve serves both)."""
        return self.reverse is None or self.reverse == self.direct

    def with_changes(self, **changes) -> "DoubleSidedBearing":
        """A copy with some fields replaced (validated again)."""
        data = {name: getattr(self, name) for name in type(self).model_fields}
        data.update(changes)
        return type(self)(**data)

    def describe(self) -> dict:
        """JSON-able summary of every input (stored as attributes of results)."""
        return {
            "direct": self.direct.model_dump(),
            "reverse": None if self.reverse is None else self.reverse.model_dump(),
            "clearance_m": self.clearance_m,
            "lubricant": self.lubricant.model_dump(),
            "speed_rad_s": self.speed_rad_s,
            "inlet_temperature_K": self.inlet_temperature_K,
            "pad_options": self.pad_options.model_dump(),
            "pivot": None if self.pivot is None else _describe_pivot(self.pivot),
            "oil_supply": None if self.oil_supply is None else self.oil_supply.model_dump(),
        }


def _describe_pivot(pivot) -> Any:
    if hasattr(pivot, "model_dump"):
        return {"type": type(pivot).__name__, **pivot.model_dump()}
    return {"type": type(pivot).__name__, "repr": repr(pivot)}
