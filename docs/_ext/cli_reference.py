"""Sphinx directive ``cli-reference``: the ``thrustdyn`` command tree, read from the typer app.

``typer.main.get_command(app)`` builds the click command that ``thrustdyn`` runs; the directive
walks it and writes, for every subcommand, its help text, its usage line and one row per
option with the option's flags, its help text, its default and whether it is required, as
``--help`` would show them. Nothing is copied by hand, so the reference cannot drift from the
commands::

    .. cli-reference:: thrustdyn.cli.main:app
       :prog: thrustdyn

(typer vendors its own click, so the click-only extensions do not recognise its commands.)

Options
-------
prog : str
    The program name shown in the usage lines.
"""

from __future__ import annotations

from docutils.parsers.rst import directives

from cli_text import command_lines, load_command, walk
from generated_rest import GeneratedRest, register


class CliReference(GeneratedRest):
    """Write the whole command tree of a typer app as sections."""

    required_arguments = 1
    option_spec = {"prog": directives.unchanged_required}
    match_titles = True

    def rest_lines(self) -> list[str]:
        """One section per command.

        Returns
        -------
        list of str
        """
        command = load_command(self.arguments[0])
        prog = self.options.get("prog", command.name or "cli")
        lines: list[str] = []
        for path, cmd, ctx in walk(command, prog):
            lines += command_lines(path, cmd, ctx)
        return lines


def setup(app):
    """Register the directive.

    Parameters
    ----------
    app : sphinx.application.Sphinx

    Returns
    -------
    dict
        Extension metadata.
    """
    return register(app, "cli-reference", CliReference)
