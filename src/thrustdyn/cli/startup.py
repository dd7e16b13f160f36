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
"""

from __future__ import annotations

import gc

_PAUSED = False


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

