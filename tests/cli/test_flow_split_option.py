"""--flow-split-direct on the commands that take --flow-l-min: a bad split is a one-line error
naming the field on each (so the option reaches the case), and an unequal split changes the
output while 0.5 equals no option."""

import json

import pytest
from typer.testing import CliRunner

from support.small_case import SMALL_RIG_CASE
from thrustdyn.cli.main import app

runner = CliRunner()


@pytest.mark.parametrize("command", [
    ["frf", "--case", "decamillo-rig"], ["modes", "--case", "decamillo-rig"],
    ["transient", "--case", "decamillo-rig"], ["waterfall", "--case", "decamillo-rig"]])
def test_bad_split_is_a_one_line_error_naming_it(command):
    res = runner.invoke(app, [*command, "--flow-l-min", "1500", "--flow-split-direct", "1.2"])
    assert res.exit_code == 2, res.output
    assert "error:" in res.output and "flow_split_direct" in res.output
    assert "Traceback" not in res.output


def _modes(case, *extra):
    res = runner.invoke(app, ["modes", "--case", str(case), "--flow-l-min", "1300",
                              "--lubrication", "directed", "--positions", "11", "--workers", "1",
                              *extra, "--json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_unequal_split_reaches_the_modes(tmp_path, monkeypatch):
    # directed supplies (a flooded housing would solve a bath per film) on the small case
    # (coarse isothermal pads): the split reaches the films whatever the grid
    monkeypatch.setenv("THRUSTDYN_CACHE_DIR", str(tmp_path / "cache"))
    case = tmp_path / "small.toml"
    case.write_text(SMALL_RIG_CASE, encoding="utf-8")
    base = _modes(case)
    assert _modes(case, "--flow-split-direct", "0.5") == base
    assert _modes(case, "--flow-split-direct", "0.3") != base
