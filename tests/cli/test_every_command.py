"""The same design checks on every command, and ``--strict`` everywhere (issue 24, deliverable
2): the commands are enumerated from the application, so a command added later (the physics
issues' ``limit-cycle``) is held to this too, and needs a cheap entry in
tests/support/cheap_commands.py to be run here.

At the small case's operating point (600 µm, 14000 rpm, coarse isothermal pads) every bearing
film is laminar above the turbulence onset: every command that solves a bearing reports that
design-check warning on stderr and in its JSON ``warnings``, and ``--strict`` makes it an
error (exit status 2).
"""

from __future__ import annotations

import json
import os

import pytest
import typer
from typer.testing import CliRunner

from support.cheap_commands import cheap_arguments, write_inputs
from thrustdyn.cli.main import app

runner = CliRunner()
COMMANDS = typer.main.get_command(app).commands

SOLVES_A_BEARING_WITH = {"campbell": ["--from-bearings", "--isothermal"]}
"""Extra arguments for a command to solve a bearing (campbell takes a given tilting stiffness
by default, with no bearing result to check)."""


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    root = tmp_path_factory.mktemp("every-command")
    found = write_inputs(root)
    previous = os.environ.get("THRUSTDYN_CACHE_DIR")
    os.environ["THRUSTDYN_CACHE_DIR"] = str(root / "cache")
    # `report` reads a run's folder: the cheap run (one stage) first
    res = runner.invoke(app, ["run", *cheap_arguments(found)["run"], "--json"])
    assert res.exit_code == 0, res.output
    yield found
    if previous is None:
        os.environ.pop("THRUSTDYN_CACHE_DIR", None)
    else:
        os.environ["THRUSTDYN_CACHE_DIR"] = previous


def _arguments(inputs, name):
    return [*cheap_arguments(inputs)[name], *SOLVES_A_BEARING_WITH.get(name, [])]


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_command_has_strict_and_json(name):
    options = {opt for p in COMMANDS[name].params for opt in p.opts}
    assert {"--strict", "--json"} <= options, options


def test_every_command_has_cheap_arguments(tmp_path):
    assert set(COMMANDS) <= set(cheap_arguments(write_inputs(tmp_path))), \
        set(COMMANDS) - set(cheap_arguments(write_inputs(tmp_path)))


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_command_reports_the_design_checks_and_strict_makes_them_errors(inputs, name):
    res = runner.invoke(app, [name, *_arguments(inputs, name), "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    warnings = data["warnings"]
    assert warnings and all("turbulence onset" in w for w in warnings), warnings
    if name in ("run", "report"):  # the stages' warnings, one line per kind
        assert data["warning_groups"] and all(g in res.stderr for g in data["warning_groups"])
    else:
        assert sum("warning:" in line for line in res.stderr.splitlines()) >= len(warnings), \
            res.stderr
    strict = runner.invoke(app, [name, *_arguments(inputs, name), "--json", "--strict"])
    assert strict.exit_code == 2, strict.output
    errors = [line for line in strict.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and errors[0].startswith("error: --strict:"), strict.stderr
