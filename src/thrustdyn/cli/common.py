"""Shared pieces of the command line: JSON output, output folders, error reporting, the
design-check warnings of every result (stderr, JSON ``warnings``, NetCDF attribute
``warnings``, ``--strict``), file-system faults and Ctrl-C as one line."""

from __future__ import annotations

import contextlib
import json
import os
import sys
import tempfile
import warnings as _warnings
from pathlib import Path
from typing import Any

import typer
from typer.core import TyperCommand

from thrustdyn.errors import InputError, RenamedFieldWarning, StoreWarning, ThrustdynError
from thrustdyn.progress import message as progress_message
from thrustdyn.netcdf import warnings_attrs  # noqa: F401  (the commands' NetCDF attributes)

JSON_OPTION = typer.Option(False, "--json", help="Print the result as JSON on stdout.")
def folder_path(value: str) -> Path | str:
    """The parser of a folder option (``--out``, ``--store``): the folder as a Path, an empty
    value kept as the empty string, which :func:`check_out` refuses (``Path("")`` is the
    working directory).

    Parameters
    ----------
    value : str
        The option's text.

    Returns
    -------
    Path or str
    """
    return Path(value) if value.strip() else value


def folder_option(default, flag: str, help: str):
    """A folder option (``typer.Option``) whose empty value is refused by :func:`check_out`.

    Parameters
    ----------
    default : None or Ellipsis
        The option's default (``...``: required).
    flag : str
        Its name (``--out``).
    help : str
        Its help text.
    """
    return typer.Option(default, flag, help=help, parser=folder_path, metavar="<path>")


OUT_OPTION = folder_option(None, "--out", "Folder for data (NetCDF) and figures (PNG).")
FLOW_OPTION = typer.Option(
    None, "--flow-l-min",
    help="Oil supply of each bearing [l/min], split between its two sides (equally unless "
         "--flow-split-direct or the case says otherwise) and equally over each side's pads, at "
         "the inlet temperature (default: the case's, else flooded pads).")
FLOW_SPLIT_OPTION = typer.Option(
    None, "--flow-split-direct",
    help="Share of each bearing's oil supply fed to its direct (thrust-loaded) side, in (0, 1); "
         "the reverse side gets the rest (default: the case's, else 0.5, the equal split).")
LUBRICATION_OPTION = typer.Option(
    "directed", "--lubrication",
    help="How the oil of --flow-l-min reaches the pads: 'directed' (each pad its share, "
    "starved below the demand) or 'flooded-housing' (every leading edge full; the supply sets "
    "the bath temperature by the housing's energy balance).")
INLET_LAYER_OPTION = typer.Option(
    "uniform-thickness", "--inlet-layer",
    help="Radial distribution of a directed supply's oil at a starved leading edge: "
    "'uniform-thickness' (a layer of uniform content across the pad's width, the flat gap the "
    "oil fills; the default) or 'film-fraction' (one fill fraction of the local gap at every "
    "radius); README 'Oil supply'.")
"""``--inlet-layer`` of the commands that build a bearing by name (its default the library's,
``thrustdyn.pad.DEFAULT_INLET_LAYER``)."""
CASE_INLET_LAYER_OPTION = typer.Option(
    None, "--inlet-layer",
    help="Radial distribution of each bearing's directed supply at a starved leading edge: "
    "'uniform-thickness' (a layer of uniform content across the pad's width) or "
    "'film-fraction' (one fill fraction of the local gap at every radius); README 'Oil "
    "supply' (default: the case's, else uniform-thickness).")
"""``--inlet-layer`` of the case commands (None: each bearing's ``[[bearings]] inlet_layer``)."""
CASE_LUBRICATION_OPTION = typer.Option(
    None, "--lubrication",
    help="How the oil of each bearing's supply reaches its pads: 'directed' (each pad its "
         "share, starved below the demand) or 'flooded-housing' (every leading edge full; the "
         "supply sets the bath temperature) (default: the case's, else directed).")
STRICT_OPTION = typer.Option(
    False, "--strict", help="Treat the design-check warnings of the result (temperatures "
    "outside the oil's viscosity law or above the pad limit, films below the minimum, flow "
    "regime) as errors: exit status 2.")
class CheckedCommand(TyperCommand):
    """A command whose numeric options are checked before it runs: a finite number beyond the
    magnitudes the models compute with (thrustdyn.limits.magnitude_excess: a speed of 1e308
    rpm, a load of 5e-324 kN) is one ``error:`` line naming the option as typed, exit 2.
    Every command of the application gets this class (thrustdyn.cli.main).

    Parameters
    ----------
    *args, **kwargs
        As ``typer.core.TyperCommand``.
    """

    def invoke(self, ctx):
        from thrustdyn.cli.startup import resume_collector
        from thrustdyn.limits import MAGNITUDE_REASON, magnitude_excess

        resume_collector()  # the start-up is over (cli.startup)

        for param in self.params:
            value = ctx.params.get(param.name)
            values = value if isinstance(value, (list, tuple)) else [value]
            for item in values:
                if isinstance(item, (int, float)) and magnitude_excess(item) is not None:
                    name = param.opts[0] if param.opts else param.name
                    fail(InputError(name, item, MAGNITUDE_REASON))
        return super().invoke(ctx)


def check_lubrication(lubrication: str | None) -> None:
    """Refuse an unknown oil-supply arrangement (``--lubrication``) in one line.

    Parameters
    ----------
    lubrication : str or None
        The arrangement (None: the case's).

    Raises
    ------
    InputError
        Naming ``--lubrication`` and the known arrangements.
    """
    from thrustdyn.errors import InputError
    from thrustdyn.pad.supply import LUBRICATIONS

    if lubrication is not None and lubrication not in LUBRICATIONS:
        raise InputError("--lubrication", lubrication, f"unknown arrangement; one of {LUBRICATIONS}")


def check_inlet_layer(inlet_layer: str | None) -> None:
    """Refuse an unknown inlet layer (``--inlet-layer``) in one line, before any work.

    Parameters
    ----------
    inlet_layer : str or None
        The inlet layer (None: the case's).

    Raises
    ------
    InputError
        Naming ``--inlet-layer`` and the known layers.
    """
    from thrustdyn.errors import InputError
    from thrustdyn.pad.supply import INLET_LAYERS

    if inlet_layer is not None and inlet_layer not in INLET_LAYERS:
        raise InputError("--inlet-layer", inlet_layer, f"unknown inlet layer; one of {INLET_LAYERS}")


def check_flow_split(flow_l_min: float | None, flow_split_direct: float | None) -> None:
    """Refuse ``--flow-split-direct`` without ``--flow-l-min`` on the commands that build a
    bearing without a case (``pad``, ``curves``, ``pad-stability``, ``campbell``): the split
    of no supply has no effect (the case commands refuse it in thrustdyn.case.case_with_flow,
    unless every bearing of the case has a supply).

    Parameters
    ----------
    flow_l_min : float or None
        The ``--flow-l-min`` option [l/min].
    flow_split_direct : float or None
        The ``--flow-split-direct`` option.

    Raises
    ------
    InputError
        Naming ``--flow-split-direct`` when it is given without ``--flow-l-min``.
    """
    if flow_split_direct is not None and flow_l_min is None:
        from thrustdyn.case.schema import SPLIT_WITHOUT_SUPPLY  # its models: only when refused

        raise InputError("--flow-split-direct", flow_split_direct,
                         SPLIT_WITHOUT_SUPPLY.replace("flow_l_min", "--flow-l-min"))


INTERRUPTED_EXIT = 130
"""Exit status after Ctrl-C (128 + SIGINT)."""
TERMINATED_EXIT = 143
"""Exit status after SIGTERM (128 + SIGTERM), handled as Ctrl-C."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread as Ctrl-C is (the pools stop, the kept points are
    named)."""


@contextlib.contextmanager
def _sigterm_as_interrupt():
    """SIGTERM raises :class:`Terminated` in this process while the command runs (main thread
    only; a forked child that inherited the handler gets the default action)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    owner = os.getpid()

    def handler(signum, frame):
        if os.getpid() != owner:  # a forked child: die as SIGTERM would have it die
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)
            return
        raise Terminated()

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def response_film_findings(min_film_m: float, where: str) -> list[str]:
    """The minimum-film check (thrustdyn.pad.DesignLimits().min_film_um) of the smallest film a
    response reaches.

    Parameters
    ----------
    min_film_m : float or None
        Smallest film of the response [m] (None or NaN: unknown).
    where : str
        What the film belongs to, for the message.

    Returns
    -------
    list of str
        One warning when the film is below the limit, else empty.
    """
    import math

    from thrustdyn.pad import DesignLimits
    from thrustdyn.units import m_to_um

    limit_um = DesignLimits().min_film_um
    if min_film_m is None or not math.isfinite(min_film_m) or m_to_um(min_film_m) >= limit_um:
        return []
    return [f"{where}: smallest film h = {m_to_um(min_film_m):.2f} µm is below the minimum film "
            f"{limit_um:g} µm"]


def operating_point_checks(bearing, operating_point, where: str) -> list[str]:
    """The design checks of both sides' pad solutions at a pad-stability static state (the
    warnings ``pad-stability`` and ``limit-cycle`` print and ``--strict`` turns into errors).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing (its design limits).
    operating_point : OperatingPoint
        The static state (``result.operating_point`` of pad_stability; a dry side, which
        carries no film, has no checks).
    where : str
        What the state is, for the messages (bearing and load).

    Returns
    -------
    list of str
        One line per warning (thrustdyn.bearing.side_solutions_checks).
    """
    from thrustdyn.bearing import side_solutions_checks

    return side_solutions_checks(
        bearing, {side.side: side.solution for side in operating_point.sides}, where=where)


def conclude(found: list[str], strict: bool) -> None:
    """Print each design-check warning as one ``warning:`` line on stderr; with strict and at
    least one warning, one ``error:`` line more and exit status 2.

    Parameters
    ----------
    found : list of str
        The design-check warnings of the command's result.
    strict : bool
        The ``--strict`` option: warnings are errors.

    Raises
    ------
    typer.Exit
        With code 2 when strict and there is a warning.
    """
    for line in found:
        typer.echo(f"warning: {line}", err=True)
    if strict and found:
        typer.echo(f"error: --strict: {len(found)} design-check warning(s) on this result",
                   err=True)
        raise typer.Exit(code=2)


@contextlib.contextmanager
def errors_as_typed(fields: dict[str, tuple[str, Any, str]]):
    """Errors of the physics that name an internal SI input (``load_N``, ``inlet_temperature_K``)
    re-raised naming the option and the value as the user typed it, the SI value kept after it.

    Parameters
    ----------
    fields : dict
        Internal field -> (option, value as given, what the internal value is: ``"per pad"``,
        ``""``).

    Raises
    ------
    InputError, FilmClosureError
        The same kind of error, naming the option: ``--load-kN = 10000.0: ...; load_N =
        1.66667e+06 per pad``.
    """
    from thrustdyn.errors import FilmClosureError

    try:
        yield
    except FilmClosureError as error:
        if error.what not in fields:
            raise
        flag, typed, note = fields[error.what]
        rest = str(error).split(": the film would close", 1)[-1].strip()
        inside = f"{error.what} = {_si(error.value)}{' ' + note if note else ''}"
        detail = f"{inside} {rest}" if rest.startswith("(") else "; ".join(
            filter(None, [inside, rest.lstrip("; ")]))
        raise FilmClosureError(flag, typed, detail=detail) from None
    except InputError as error:
        if error.field not in fields:
            raise
        flag, typed, note = fields[error.field]
        if error.value == typed and not note:  # the value as typed: the option is enough
            raise InputError(flag, typed, error.reason) from None
        raise InputError(flag, typed, f"{error.reason} ({error.field} = {_si(error.value)}"
                         f"{' ' + note if note else ''})") from None


def _si(value: Any) -> str:
    """An internal SI value, short."""
    return f"{value:.6g}" if isinstance(value, float) else repr(value)


def fixed(value: float, digits: int) -> str:
    """A number with a fixed count of decimals for a text line, never ``-0.000``: a value that
    rounds to zero prints as zero.

    Parameters
    ----------
    value : float
    digits : int
        Decimals.

    Returns
    -------
    str
    """
    return f"{round(float(value), digits) + 0.0:.{digits}f}"  # -0.0 + 0.0 is 0.0


def emit_json(obj: Any) -> None:
    """Write obj as indented JSON to stdout.

    Parameters
    ----------
    obj : Any
        Converted with :func:`thrustdyn.io.jsonable.to_jsonable` first.
    """
    from thrustdyn.io.jsonable import to_jsonable

    typer.echo(json.dumps(to_jsonable(obj), indent=2))


def check_out(out: Path | None, field: str = "--out") -> Path | None:
    """Check that an output folder can be created and written, without creating it.

    Parameters
    ----------
    out : Path or None
        Output folder (None: nothing to check).
    field : str
        The option named in the error.

    Returns
    -------
    Path or None
        out as a Path, or None.

    Raises
    ------
    InputError
        Naming the path and the reason: an existing file, a path below a file, a folder that
        cannot be written or created.
    """
    if out is None:
        return None
    if not str(out).strip():
        raise InputError(field, str(out), "give a folder (an empty path would write into the "
                         "working directory; say '.' for that)")
    out = Path(out)
    probe = out
    try:
        while not probe.exists():
            if probe.parent == probe:
                break
            probe = probe.parent
    except OSError as error:  # a path the system refuses (a name too long, ...)
        raise InputError(field, str(out), _os_reason(error)) from None
    if probe.exists() and not probe.is_dir():
        reason = "is an existing file" if probe == out else f"lies below the file {probe}"
        raise InputError(field, str(out), f"{reason}, not a folder")
    if probe.exists() and not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(field, str(out), f"{probe} cannot be written (permission denied)")
    return out


def prepare_out(out: Path | None, field: str = "--out") -> Path | None:
    """Create the output folder if one is given, checking that it can be written.

    Parameters
    ----------
    out : Path or None
        Output folder (parents created; None: nothing to do).
    field : str
        The option named in the error.

    Returns
    -------
    Path or None
        out as a Path, or None.

    Raises
    ------
    InputError
        One line naming the path and the reason (see :func:`check_out`, or the system's
        refusal: a read-only file system, a name too long ...).
    """
    out = check_out(out, field)
    if out is None:
        return None
    try:
        out.mkdir(parents=True, exist_ok=True)
        handle, probe = tempfile.mkstemp(dir=out, prefix=".write-test-")
        os.close(handle)
        os.unlink(probe)
    except OSError as error:
        raise InputError(field, str(out), _os_reason(error)) from None
    return out


def _os_reason(error: OSError) -> str:
    reason = error.strerror or type(error).__name__
    where = error.filename
    return f"{reason} ({where})" if where else reason


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    if issubclass(category, (StoreWarning, RenamedFieldWarning)):
        progress_message(f"warning: {message}")
    else:
        _DEFAULT_SHOWWARNING(message, category, filename, lineno, file, line)


_DEFAULT_SHOWWARNING = _warnings.showwarning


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
    progress_message(f"error: {error}")  # on a line of its own, even under a bar
    raise typer.Exit(code=2)


def run_guarded(fn, *args, **kwargs):
    """Call fn, turning thrustdyn's own errors, file-system faults and Ctrl-C into one line.

    ThrustdynError and OSError (naming the path and the system's reason): ``error: ...``,
    exit 2. KeyboardInterrupt: ``interrupted: <what was kept>``, exit 130; SIGTERM the same
    (``interrupted: terminated (SIGTERM); ...``), exit 143. StoreWarnings (a
    stored result set aside, an unusable cache) and RenamedFieldWarnings (an input field
    under its former name) print as one ``warning:`` line each.

    Parameters
    ----------
    fn : callable
        The command's work.
    *args, **kwargs
        Passed to fn.

    Returns
    -------
    Any
        fn's result.
    """
    try:
        with _sigterm_as_interrupt(), _warnings.catch_warnings():  # restored on exit
            _warnings.simplefilter("always", StoreWarning)
            _warnings.simplefilter("always", RenamedFieldWarning)
            _warnings.showwarning = _one_line_warning
            return fn(*args, **kwargs)
    except ThrustdynError as error:
        fail(error)
    except OSError as error:
        typer.echo(f"error: {_os_reason(error)}", err=True)
        raise typer.Exit(code=2) from None
    except UnicodeDecodeError as error:
        typer.echo(f"error: a file is not UTF-8 text ({error.reason})", err=True)
        raise typer.Exit(code=2) from None
    except KeyboardInterrupt as interrupt:
        notes = getattr(interrupt, "__notes__", None) or ["nothing finished was lost"]
        if isinstance(interrupt, Terminated):
            notes = ["terminated (SIGTERM)", *notes]
        typer.echo("interrupted: " + "; ".join(notes), err=True)
        raise typer.Exit(code=TERMINATED_EXIT if isinstance(interrupt, Terminated)
                         else INTERRUPTED_EXIT) from None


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


def case_with_options(case, options: dict[str, tuple[str, Any]]):
    """The case with the command's options applied, validated as the case file validates them.

    Parameters
    ----------
    case : thrustdyn.case.Case
    options : dict
        Option name (``"--amplitude-N"``) -> (dotted case field, value); None values are not
        applied.

    Returns
    -------
    thrustdyn.case.Case

    Raises
    ------
    InputError
        Naming the option and the case file's reason (e.g. ``--amplitude-N = 0.0: Input
        should be greater than 0``).
    """
    source = f"{case.name} (command line)"
    given = {option: fv for option, fv in options.items() if fv[1] is not None}
    for option, (dotted, value) in given.items():
        try:
            case.with_fields({dotted: value}, source)
        except InputError as error:
            if error.field.endswith(dotted):
                raise InputError(option, value, f"{error.reason} (case field {dotted})") \
                    from None
            # another field refused with it (an f_min above the case's f_max): judged below,
            # with every option applied
    if not given:
        return case
    try:
        return case.with_fields(dict(given.values()), source)
    except InputError as error:  # values refused together (f_max <= f_min): name the option
        for option, (dotted, value) in given.items():
            if error.field.endswith(dotted):
                raise InputError(option, value, f"{error.reason} (case field {dotted})") \
                    from None
        field = error.field.split(": ", 1)[-1]
        raise InputError(", ".join(given), _given_values(given),
                         f"with {'it' if len(given) == 1 else 'them'} the case's {field} = "
                         f"{error.value!r} is refused: {error.reason}") from None


def _given_values(given: dict):
    values = [value for _, value in given.values()]
    return values[0] if len(values) == 1 else values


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
            from thrustdyn.limits import magnitude_excess

            if magnitude_excess(values[-1]) is not None:
                raise InputError(field, part, magnitude_excess(values[-1]))
    if not values:
        raise InputError(field, raw, "give at least one value")
    return values
