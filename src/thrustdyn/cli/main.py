"""The `thrustdyn` command: one subcommand per task, each mirroring a Python API function.

Each subcommand lives in its own module of this package, which exposes ``register(app)``;
physics is imported inside the commands so that ``thrustdyn --help`` starts fast. ``app`` has
every subcommand. The program (``python -m thrustdyn.cli.main``, the ``thrustdyn`` script,
``cli/program.py``) builds, for a command line naming a subcommand, an application of that
subcommand alone (:func:`build_app`): its options, help and errors are the same, and the other
modules are neither imported nor turned into commands at start-up.
"""

from __future__ import annotations

if __name__ == "__main__":  # the program (python -m thrustdyn.cli.main): a light start-up
    from thrustdyn.cli.startup import pause_collector

    pause_collector()

import importlib

import typer

# module name -> registers its subcommand(s); a module that is not written yet is skipped.
_SUBCOMMAND_MODULES = [
    "run", "pad", "pad_stability", "curves", "frf", "transient", "modes", "campbell", "waterfall",
    "report", "study", "coupled", "limit_cycle", "diagnose", "ssv",
]
COMMAND_MODULES = {name.replace("_", "-"): name for name in _SUBCOMMAND_MODULES}
"""Subcommand name -> the module of this package that registers it."""


def build_app(modules=None) -> typer.Typer:
    """The typer application with the subcommands of ``modules`` (None: every one).

    Parameters
    ----------
    modules : sequence of str, optional
        Module names of this package (values of :data:`COMMAND_MODULES`).

    Returns
    -------
    typer.Typer
    """
    from typer.core import TyperCommand

    from thrustdyn.cli.common import CheckedCommand

    application = typer.Typer(
        name="thrustdyn",
        help="Axial dynamics of rotors on double-sided tilting-pad thrust bearings.",
        no_args_is_help=True,
        add_completion=False,
        rich_markup_mode=None,  # help texts carry units in brackets ([kN], [Hz]): not markup
    )
    for name in _SUBCOMMAND_MODULES if modules is None else modules:
        try:
            module = importlib.import_module(f"thrustdyn.cli.{name}")
        except ModuleNotFoundError as error:
            if error.name != f"thrustdyn.cli.{name}":
                raise
            continue
        module.register(application)
    if len(application.registered_commands) == 1:  # still a group: `thrustdyn NAME ...`
        application.callback()(lambda: None)
    for info in application.registered_commands:  # every command checks its numbers first
        if info.cls in (None, TyperCommand):
            info.cls = CheckedCommand
        elif not issubclass(info.cls, CheckedCommand):  # a command class of its own: checked
            info.cls = type(info.cls.__name__, (CheckedCommand, info.cls), {})
    return application


def program_app(argv) -> typer.Typer:
    """The application the program runs for a command line: the named subcommand alone, or
    every subcommand (no subcommand named: ``--help``, no arguments, a mistyped name).

    Parameters
    ----------
    argv : sequence of str
        The arguments after the program's name.

    Returns
    -------
    typer.Typer
    """
    module = COMMAND_MODULES.get(argv[0]) if argv else None
    return build_app(None if module is None else [module])


if __name__ == "__main__":  # pragma: no cover
    import sys

    from thrustdyn.cli.startup import run_program

    run_program(program_app(sys.argv[1:]))
else:
    app = build_app()
