"""Read-only mappings for parameter sets (data only: no thrustdyn physics is imported here)."""

from __future__ import annotations

from types import MappingProxyType
from typing import Any, Mapping

from thrustdyn.errors import InputError


def frozen(values: Mapping[str, Any]) -> Mapping[str, Any]:
    """A read-only view of a copy of ``values`` (a parameter set cannot be edited in place).

    Parameters
    ----------
    values : Mapping[str, Any]
        Parameter names (with their unit, e.g. ``outer_diameter_mm``) and values, plus a
        ``source`` string.

    Returns
    -------
    Mapping[str, Any]
        An immutable mapping with the same items.
    """
    return MappingProxyType(dict(values))


def lookup(sets: Mapping[str, Mapping[str, Any]], key: str, field: str) -> Mapping[str, Any]:
    """The parameter set ``sets[key]``, or InputError naming the field and the known keys.

    Parameters
    ----------
    sets : Mapping[str, Mapping]
        Named parameter sets.
    key : str
        The (already normalised) name asked for.
    field : str
        Name of the user input reported in the error (e.g. ``"bearing"``).

    Returns
    -------
    Mapping[str, Any]
        The parameter set.
    """
    if key not in sets:
        raise InputError(field, key, f"unknown; available: {sorted(sets)}")
    return sets[key]
