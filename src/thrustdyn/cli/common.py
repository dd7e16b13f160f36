"""Shared pieces of the command line: JSON output, output folders, error reporting."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import typer

from thrustdyn.errors import InputError, ThrustdynError
from thrustdyn.io.jsonable import to_jsonable

JSON_OPTION = typer.Option(False, "--json", help="Print the result as JSON on stdout.")
OUT_OPTION = typer.Option(None, "--out", help="Folder for data (NetCDF) and figures (PNG).")


def emit_json(obj: Any) -> None:
    """Write obj as indented JSON to stdout.

    Parameters
    ----------
    obj : Any
        Converted with :func:`thrustdyn.io.jsonable.to_jsonable` first.
    """
    typer.echo(json.dumps(to_jsonable(obj), indent=2))


def prepare_out(out: Path | None) -> Path | None:
    """Create the output folder if one is given.

    Parameters
    ----------
    out : Path or None
        Output folder (parents created).

    Returns
    -------
    Path or None
        out as a Path, or None.
    """
    if out is None:
        return None
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    return out


def fail(error: Exception) -> None:
    """Report a ThrustdynError as one line on stderr and exit with status 2 (no traceback).

    Parameters
    ----------
    error : Exception
        Printed as ``error: <message>``.

    Raises
    ------
    typer.Exit
        Always, with code 2.
    """
    typer.echo(f"error: {error}", err=True)
    raise typer.Exit(code=2)


def run_guarded(fn, *args, **kwargs):
    """Call fn, turning thrustdyn's own errors into a clean CLI failure.

    Parameters
    ----------
    fn : callable
        The command's work.
    *args, **kwargs
        Passed to fn.

    Returns
    -------
    Any
        fn's result; a ThrustdynError goes to :func:`fail` (exit status 2).
    """
    try:
        return fn(*args, **kwargs)
    except ThrustdynError as error:
        fail(error)


def progress_enabled(json_output: bool) -> bool:
    """Progress bars go to stderr, and only when stderr is a terminal or not in --json mode.

    Parameters
    ----------
    json_output : bool
        The command's --json flag.

    Returns
    -------
    bool
        ``not json_output or sys.stderr.isatty()``.
    """
    return not json_output or sys.stderr.isatty()


def parse_float_list(field: str, raw: str | list[str]) -> list[float]:
    """Floats from a comma list ('260,600') and/or repeated options; InputError names the field.

    Parameters
    ----------
    field : str
        Option name reported by InputError.
    raw : str or list of str
        One comma list or the values of a repeated option (each may be a comma list), in the
        option's unit.

    Returns
    -------
    list of float
        The values in order (at least one).

    Raises
    ------
    InputError
        For an empty item, a non-number or no value at all.
    """
    items = [raw] if isinstance(raw, str) else list(raw)
    values = []
    for item in items:
        for part in str(item).split(","):
            part = part.strip()
            if not part:
                raise InputError(field, item, "empty item in the comma list")
            try:
                values.append(float(part))
            except ValueError:
                raise InputError(field, part, "not a number") from None
    if not values:
        raise InputError(field, raw, "give at least one value")
    return values
