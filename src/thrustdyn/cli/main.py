"""The `thrustdyn` command: one subcommand per task, each mirroring a Python API function.

Each subcommand lives in its own module of this package, which exposes ``register(app)``;
physics is imported inside the commands so that ``thrustdyn --help`` starts fast.
"""

from __future__ import annotations

if __name__ == "__main__":  # the program (python -m thrustdyn.cli.main): a light start-up
    from thrustdyn.cli.startup import pause_collector

    pause_collector()

import importlib

import typer

app = typer.Typer(
    name="thrustdyn",
    help="Axial dynamics of rotors on double-sided tilting-pad thrust bearings.",
    no_args_is_help=True,
    add_completion=False,
    rich_markup_mode=None,  # help texts carry units in brackets ([kN], [Hz]): not markup
)

# module name -> registers its subcommand(s); a module that is not written yet is skipped.
_SUBCOMMAND_MODULES = [
    "run", "pad", "pad_stability", "curves", "frf", "transient", "modes", "campbell", "waterfall",
    "report", "study", "coupled", "limit_cycle", "diagnose", "ssv",
]

for _name in _SUBCOMMAND_MODULES:
    try:
        _module = importlib.import_module(f"thrustdyn.cli.{_name}")
    except ModuleNotFoundError as _error:
        if _error.name != f"thrustdyn.cli.{_name}":
            raise
        continue
    _module.register(app)

from typer.core import TyperCommand  # noqa: E402

from thrustdyn.cli.common import CheckedCommand  # noqa: E402

for _info in app.registered_commands:  # every command checks its numbers' magnitudes first
    if _info.cls in (None, TyperCommand):
        _info.cls = CheckedCommand
    elif not issubclass(_info.cls, CheckedCommand):  # a command class of its own: checked too
        _info.cls = type(_info.cls.__name__, (CheckedCommand, _info.cls), {})


if __name__ == "__main__":  # pragma: no cover
    app()
