"""Bearing kinds: the types of thrust bearing a case can install, each a [[bearings]] entry
model and a force-law builder, in one registry (:data:`BEARING_KINDS`).

A [[bearings]] entry names its kind (``kind = "tilting-pad"``, the default); the case schema
validates the entry with the kind's model, and :func:`thrustdyn.case.case_bearing_laws` builds
its force law with the kind's builder. The models and solvers take force laws
(``thrustdyn.bearing.AxialForceLaw``), never bearings, so a new bearing type (fixed-geometry,
hydrostatic) is its physics module (in ``thrustdyn.bearing``) plus one registration::

    class HydrostaticSpec(BearingEntry):
        kind: Literal["hydrostatic"] = "hydrostatic"
        clearance_um: float = Field(gt=0)
        ...

    def hydrostatic_laws(requests, options):
        return [hydrostatic_law(r.entry.clearance_um, ...) for r in requests]

    register_bearing_kind(BearingKind("hydrostatic", HydrostaticSpec, hydrostatic_laws))
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

from thrustdyn.errors import InputError

TILTING_PAD = "tilting-pad"
"""The bearing kind of a [[bearings]] entry without ``kind``: double-sided tilting pads (its
entry :class:`thrustdyn.case.BearingSpec`, its builder
:func:`thrustdyn.case.builders.tilting_pad_laws`; registered by the case schema)."""


@dataclass(frozen=True)
class BearingLawRequest:
    """One bearing whose force law is asked for.

    Attributes
    ----------
    case : Case
        The case (its operating point, lubricant and [pad_solver] table).
    entry : BearingEntry
        The bearing's [[bearings]] entry (of the builder's kind).
    pivot : dict or None
        Pad pivot table of the bearing's chain film link (``bearing.pivot.make_pivot``;
        None: rigid).
    """

    case: Any
    entry: Any
    pivot: dict | None = None


@dataclass(frozen=True)
class LawOptions:
    """Options of the force-law builders (those of :func:`thrustdyn.case.case_bearing_laws`).

    Attributes
    ----------
    n_positions : int
        Collar positions per tabulated curve.
    isothermal : bool or None
        Overrides the case's [pad_solver] thermal switch.
    workers : int or None
        Worker processes.
    cache_dir : str, Path or None
        Cache folder of the bearing layer (None: the default one).
    progress : bool
        Show a progress bar.
    """

    n_positions: int = 41
    isothermal: bool | None = None
    workers: int | None = None
    cache_dir: Any = None
    progress: bool = False


@dataclass(frozen=True)
class BearingKind:
    """A bearing type of the case schema.

    Attributes
    ----------
    name : str
        The ``kind`` of its [[bearings]] entries.
    entry : type of BearingEntry
        The pydantic model of its entries (a subclass of :class:`thrustdyn.case.BearingEntry`
        with ``kind: Literal[name]`` and its own fields).
    laws : callable
        ``laws(requests: Sequence[BearingLawRequest], options: LawOptions) ->
        list[AxialForceLaw]``: one force law per request, in order (called once with every
        bearing of the kind, so that a kind can share one worker pool).
    """

    name: str
    entry: type
    laws: Callable[[Sequence[BearingLawRequest], LawOptions], list]

    def __post_init__(self):
        fields = getattr(self.entry, "model_fields", {})
        if "kind" not in fields or "name" not in fields:
            raise InputError("BearingKind.entry", self.entry, "must be a BearingEntry model")
        default = fields["kind"].default
        if default != self.name:
            raise InputError("BearingKind.entry", self.entry.__name__,
                             f"its kind defaults to {default!r}, not {self.name!r}")


BEARING_KINDS: dict[str, BearingKind] = {}
"""Bearing kind name -> BearingKind (the registry; add to it with :func:`register_bearing_kind`)."""


def register_bearing_kind(kind: BearingKind) -> BearingKind:
    """Add a bearing kind to :data:`BEARING_KINDS` (registering the same kind again replaces it).

    Parameters
    ----------
    kind : BearingKind

    Returns
    -------
    BearingKind
        The kind, registered.
    """
    BEARING_KINDS[kind.name] = kind
    return kind


def bearing_kind(name: str) -> BearingKind:
    """The registered bearing kind of a name.

    Parameters
    ----------
    name : str

    Returns
    -------
    BearingKind

    Raises
    ------
    InputError
        Unknown kind (field ``kind``), naming the registered ones.
    """
    try:
        return BEARING_KINDS[name]
    except KeyError:
        raise InputError("kind", name, f"unknown bearing kind: must be one of "
                         f"{sorted(BEARING_KINDS)}") from None
