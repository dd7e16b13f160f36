"""Errors of thrustdyn: each names what went wrong, with the field and the value."""

from __future__ import annotations

import unicodedata
import warnings
from typing import Any


class ThrustdynError(Exception):
    """Base class of every error thrustdyn raises on purpose."""


class InputError(ThrustdynError, ValueError):
    """Bad input: names the field, the value and why it is rejected.

    >>> raise InputError("clearance_um", -5.0, "must be > 0")
    Traceback (most recent call last):
    thrustdyn.errors.InputError: clearance_um = -5.0: must be > 0

    Parameters
    ----------
    field : str
        Name of the offending input (dotted for nested fields).
    value : Any
        The value given.
    reason : str
        Why it is rejected.

    Attributes
    ----------
    field, value, reason
        The arguments; the message is ``f"{field} = {value!r}: {reason}"``, on one line (a
        control character in the field or the reason, e.g. a user's text quoted in it, is
        written escaped).
    """

    def __init__(self, field: str, value: Any, reason: str):
        self.field = field
        self.value = value
        self.reason = reason
        super().__init__(f"{one_line(str(field))} = {value!r}: {one_line(str(reason))}")


def one_line(text: str) -> str:
    """text with every control character and line or paragraph separator (Unicode categories
    C, Zl, Zp: newlines, tabs, U+2028, ...) written as its escape, so that a message quoting
    user input stays on one line.

    Parameters
    ----------
    text : str

    Returns
    -------
    str

    >>> print(one_line("tag 'a\\nb'"))
    tag 'a\\nb'
    """
    return "".join(c.encode("unicode_escape").decode("ascii")
                   if unicodedata.category(c)[0] == "C" or unicodedata.category(c) in ("Zl", "Zp")
                   else c for c in text)


class ConvergenceError(ThrustdynError, RuntimeError):
    """A solver did not converge; carries its residual so the caller sees how far it was.

    Parameters
    ----------
    solver : str
        Name of the solver.
    residual : float
        Final residual (in the solver's own norm and units).
    tolerance : float
        Tolerance it had to reach (same units).
    iterations : int
        Iterations made.
    detail : str, optional
        Appended to the message in parentheses.

    Attributes
    ----------
    solver, residual, tolerance, iterations
        The arguments (residual and tolerance as float, iterations as int).
    """

    def __init__(
        self,
        solver: str,
        residual: float,
        tolerance: float,
        iterations: int,
        detail: str = "",
    ):
        self.solver = solver
        self.residual = float(residual)
        self.tolerance = float(tolerance)
        self.iterations = int(iterations)
        msg = (
            f"{solver} did not converge: residual {self.residual:.3e} > tolerance "
            f"{self.tolerance:.1e} after {self.iterations} iterations"
        )
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class FilmClosureError(ThrustdynError, ValueError):
    """A film would close (h <= 0), or a load exceeds what the film can carry before it closes.

    Parameters
    ----------
    what : str
        Name of the quantity (units in the name, e.g. ``load_N``).
    value : Any
        Its value.
    limit : Any, optional
        The largest admissible value, when known.
    detail : str, optional
        Appended to the message after a semicolon.

    Attributes
    ----------
    what, value, limit
        The arguments.
    """

    def __init__(self, what: str, value: Any, limit: Any = None, detail: str = ""):
        self.what = what
        self.value = value
        self.limit = limit
        msg = f"{what} = {value!r}: the film would close"
        if limit is not None:
            msg += f" (limit {limit!r})"
        if detail:
            msg += f"; {detail}"
        super().__init__(msg)


class SupplyTooSmallError(FilmClosureError):
    """A directed oil supply too small for a film: no film equilibrium exists at that supply
    (not a film closing under its load). A :class:`FilmClosureError`, so callers that catch
    film closures still do; its message says what happened instead of "the film would close".

    Parameters
    ----------
    what : str
        Name of the supply quantity (units in the name, e.g. ``supply_flow_m3_s``).
    value : Any
        Its value.
    detail : str
        Why no film exists (appended after a semicolon).
    **facts : float
        The numbers behind it in SI (e.g. ``saturated_film_m``, ``min_film_m``,
        ``lightest_load_N``, ``film_pivot_m``), kept as ``facts`` so a caller can restate them
        in the user's units.
    """

    def __init__(self, what: str, value: Any, detail: str, **facts: float):
        super().__init__(what, value, None, detail)
        self.detail = detail
        self.facts = facts
        self.args = (f"{what} = {value!r}: the supply is too small for a film; {detail}",)


class StoreWarning(UserWarning):
    """A stored result was set aside (to be recomputed) or a store could not be used: the work
    goes on without it. The command line prints it as one ``warning:`` line."""


class RenamedFieldWarning(UserWarning):
    """An input field was given under its former name: it is read under its new one. The
    command line prints it as one ``warning:`` line."""


def warn_store(message: str) -> None:
    """Issue a :class:`StoreWarning` (one line: the path and the reason).

    Parameters
    ----------
    message : str
    """
    warnings.warn(message, StoreWarning, stacklevel=2)


def input_error_from_validation(error, prefix: str = "") -> InputError:
    """The first error of a pydantic ``ValidationError`` as an :class:`InputError`.

    Parameters
    ----------
    error : pydantic.ValidationError
        The validation failure.
    prefix : str
        Name of what was validated (a model name or the dotted path of a case table); the
        field is ``prefix.loc`` (or ``prefix`` alone when the error has no location).

    Returns
    -------
    InputError
        Naming the field, the offending value and pydantic's reason.

    >>> from pydantic import BaseModel, ValidationError
    >>> class Spec(BaseModel):
    ...     n: int
    >>> try:
    ...     Spec(n="x")
    ... except ValidationError as e:
    ...     print(input_error_from_validation(e, "case: spec"))
    case: spec.n = 'x': Input should be a valid integer, unable to parse string as an integer
    """
    first = error.errors()[0]
    location = ".".join(str(part) for part in first["loc"])
    field = ".".join(part for part in (prefix, location) if part) or "<input>"
    return InputError(field, first.get("input"), first["msg"])
