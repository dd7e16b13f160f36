"""`--inlet-layer` on every command that takes `--flow-l-min` (issue 20): the commands that
build a bearing by name default to the library's layer, the case commands to the case's; an
unknown layer exits 2 naming the option before any work."""

import pytest
import typer
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.pad import DEFAULT_INLET_LAYER

runner = CliRunner()


def _options():
    """command name -> {option flag: its default} of the application."""
    click_app = typer.main.get_command(app)
    return {name: {opt: p.default for p in cmd.params for opt in p.opts}
            for name, cmd in click_app.commands.items()}


def test_every_command_with_a_supply_takes_an_inlet_layer():
    options = _options()
    with_flow = sorted(n for n, o in options.items() if "--flow-l-min" in o)
    assert len(with_flow) >= 10
    missing = [n for n in with_flow if "--inlet-layer" not in options[n]]
    assert not missing
    for name in with_flow:
        default = options[name]["--inlet-layer"]
        # by name: the library's default; from a case (--case): None, the case's own
        assert default == (None if "--case" in options[name] else DEFAULT_INLET_LAYER), name


@pytest.mark.parametrize("command", [
    ["pad", "--load-kN", "2"], ["curves", "--positions", "5"], ["frf"], ["modes"],
    ["transient"], ["waterfall"], ["pad-stability"], ["campbell", "--from-bearings"],
    ["limit-cycle", "--vary", "load-kN:1:3"], ["diagnose", "--line-Hz", "140", "--load-kN", "2"]])
def test_unknown_inlet_layer_exits_2_naming_it(command):
    res = runner.invoke(app, [*command, "--flow-l-min", "270", "--lubrication", "directed",
                              "--inlet-layer", "groove", "--json"])
    assert res.exit_code == 2, res.output
    assert "--inlet-layer" in res.output and "'groove'" in res.output
