"""Dotted case field names: the places one addresses in a case's data and setting them (the one
override of a case, :meth:`thrustdyn.case.Case.with_fields`; study files use the same names).

Dotted names walk the case tables: ``operating.speed_rpm``, ``rotor.collar_inset_mm``,
``excitation.amplitude_N``, ``pad_solver.n_r``; a field of [[bearings]] is
``bearings.<field>`` (every entry), ``bearings.<index>.<field>`` or ``bearings.<name>.<field>``
(one entry). A name may also address a whole table or list (``studies``, ``bearings``).
"""

from __future__ import annotations

import copy
from typing import Any

from pydantic import BaseModel

from thrustdyn.errors import InputError

FREE_TABLES = ("pad_solver", "studies")
"""Case tables that are free dictionaries: a dotted name may add a key to them (the case schema
then validates it, e.g. [pad_solver] through PadSolverOptions)."""


def field_locations(data: dict, path: str, where: str) -> list[tuple[Any, Any]]:
    """(container, key) of every place a dotted case field name addresses in a case's data.

    Parameters
    ----------
    data : dict
        A case's data (``Case.model_dump()``).
    path : str
        Dotted case field name.
    where : str
        Field of the errors (the value of the error is ``path``).

    Returns
    -------
    list of (dict, str)

    Raises
    ------
    InputError
        Not a dotted name, an unknown field (the error lists the table's fields), an index
        past the entries, a list named without a field of its entries, a table that is absent.
    """
    parts = path.split(".")
    if not all(parts):
        raise InputError(where, path, "not a dotted case field name")
    found: list[tuple[Any, Any]] = []

    def walk(node, i, trail):
        part = parts[i]
        last = i == len(parts) - 1
        if isinstance(node, list):
            names = [e.get("name") for e in node if isinstance(e, dict)]
            if part.isdigit():
                if int(part) >= len(node):
                    raise InputError(where, path, f"{'.'.join(trail)} has {len(node)} entries")
                targets, i_next = [node[int(part)]], i + 1
            elif part in names:
                targets, i_next = [node[names.index(part)]], i + 1
            else:  # a field of every entry
                targets, i_next = node, i
            if i_next == len(parts):
                raise InputError(where, path, f"name a field of the {'.'.join(trail)} entries")
            for entry in targets:
                walk(entry, i_next, trail + [part])
            return
        if not isinstance(node, dict):
            raise InputError(where, path, f"{'.'.join(trail)} is a value, not a table")
        free = len(trail) == 1 and trail[0] in FREE_TABLES
        if part not in node and not free:
            table = ".".join(trail) or "the case"
            raise InputError(where, path, f"unknown case field: {table} has {sorted(node)}")
        if last:
            found.append((node, part))
            return
        child = node.get(part)
        if child is None:
            raise InputError(where, path, f"the case has no [{'.'.join(trail + [part])}] table")
        walk(child, i + 1, trail + [part])

    walk(data, 0, [])
    return found


def _same_kind(old: Any, new: Any) -> bool:
    number = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)  # noqa: E731
    if old is None or new is None:  # an optional field set or cleared: the schema decides
        return True
    if isinstance(old, bool):
        return isinstance(new, bool)
    if number(old):
        return number(new)
    if isinstance(old, str):
        return isinstance(new, str)
    return True


def _plain(value: Any) -> Any:
    """A value with the case's tables (pydantic models) as their data."""
    if isinstance(value, BaseModel):
        return value.model_dump()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def set_fields(data: dict, changes: dict[str, Any], where: str) -> dict:
    """A copy of a case's data with dotted fields set, in the order given.

    Parameters
    ----------
    data : dict
        A case's data (``Case.model_dump()``); not modified.
    changes : dict
        Dotted case field -> value (an int for a float field is set as a float; a table may be
        given as a pydantic model).
    where : str
        Prefix of the field of errors (e.g. ``"study.toml: grid"``).

    Returns
    -------
    dict
        The changed data (to be validated by :func:`thrustdyn.case.parse_case`).

    Raises
    ------
    InputError
        Unknown field (see :func:`field_locations`), or a value of another type than the
        field's (a number for a number, a name for a name, true/false for a switch), naming
        ``<where>: <field>`` and the value.
    """
    out = copy.deepcopy(data)
    for path, value in changes.items():
        value = _plain(value)
        for node, key in field_locations(out, path, where):
            if key in node and not _same_kind(node[key], value):
                raise InputError(f"{where}: {path}", value,
                                 f"wrong type: the case field holds {type(node[key]).__name__} "
                                 f"values ({node[key]!r})")
            node[key] = float(value) if isinstance(node.get(key), float) and \
                isinstance(value, int) and not isinstance(value, bool) else copy.deepcopy(value)
    return out
