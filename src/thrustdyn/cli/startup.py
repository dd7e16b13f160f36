"""The command line's start-up: the cyclic garbage collector paused while it imports.

Starting a command imports thousands of classes and functions (numpy, typer, pydantic and the
command's modules), which all live until the process ends; the collector's passes over them
while they are being created find nothing to free and cost about a tenth of a cached
command's CPU. The program (``python -m thrustdyn.cli.main``, the ``thrustdyn`` script) pauses
the collector before its imports (:func:`pause_collector`, ``cli/program.py``) and resumes it when a command
starts running (:func:`resume_collector`, from ``cli.common.CheckedCommand.invoke``), first
moving every object created so far into the permanent generation (``gc.freeze``), so later
passes do not walk the start-up's objects again. Importing the CLI as a library (tests,
``typer.testing``) leaves the collector alone.

A command whose outputs are all written and closed when it returns (``thrustdyn study``) can
also ask the program to end without the interpreter's teardown (:func:`skip_teardown`): once
the command has returned and every exit hook has run, the program flushes its standard
streams and ends with the command's exit status (``os._exit``), instead of deallocating
every module's objects one by one (about 0.1 s of CPU, serial, at the end of a study with
the scientific stack loaded). The program runs its command through :func:`run_program`,
which installs that last hook; as a library (tests) nothing changes.
"""

from __future__ import annotations

import gc
import sys

_PAUSED = False
_END: dict = {"skip": False, "status": None}
"""The program's end (:func:`run_program`): whether the command asked to skip the teardown,
and its exit status once it has returned."""


def pause_collector() -> None:
    """Pause the cyclic garbage collector for the start-up (the program's entry only)."""
    global _PAUSED
    if gc.isenabled():
        gc.disable()
        _PAUSED = True


def resume_collector() -> None:
    """Resume the collector paused by :func:`pause_collector` (no effect otherwise), the
    start-up's objects frozen (``gc.freeze``: kept out of every later pass)."""
    global _PAUSED
    if _PAUSED:
        _PAUSED = False
        gc.freeze()
        gc.enable()


def skip_teardown() -> None:
    """Ask the program to end without the interpreter's teardown once this command has
    returned (its exit hooks still run, its standard streams are flushed): for a command
    whose files are all written and closed by then. No effect outside :func:`run_program`
    (the CLI as a library, tests)."""
    _END["skip"] = True


def run_program(app) -> None:
    """Run the program's application (``app()``, which ends with ``SystemExit``), its end
    without the teardown when the command asked for it (:func:`skip_teardown`).

    The end is an exit hook registered here, before the command registers any (exit hooks
    run last registered first, so it runs after all of them, the program's threads joined):
    it flushes stdout and stderr and ends the process with the command's status. A command
    that ends with an exception other than ``SystemExit`` (a traceback), or with a status
    that is not an integer, ends as usual.

    Parameters
    ----------
    app : callable
        The typer application.
    """
    import atexit

    atexit.register(_end_program)
    try:
        app()
    except SystemExit as done:
        _END["status"] = done.code
        raise
    else:
        _END["status"] = 0


def _end_program() -> None:
    """The program's last exit hook (:func:`run_program`)."""
    import os

    status = _END["status"]
    if not _END["skip"] or not (status is None or isinstance(status, int)):
        return
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError, AttributeError):
            pass
    os._exit(status or 0)
