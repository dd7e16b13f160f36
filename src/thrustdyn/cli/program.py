"""The ``thrustdyn`` program (the console script): the collector paused for the start-up
(``cli/startup.py``), then the application of the subcommand named (``cli.main.program_app``)."""

from __future__ import annotations


def main() -> None:
    """Run the ``thrustdyn`` program on ``sys.argv``."""
    import sys

    from thrustdyn.cli.startup import pause_collector, run_program

    pause_collector()
    from thrustdyn.cli.main import program_app

    run_program(program_app(sys.argv[1:]))
