"""--flow-split-direct without an oil supply has no effect, so every command refuses it as a
one-line error naming the option, exit 2, before any work (issue 24, defect 8); on a case
whose bearings have a supply it splits that supply."""

import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app

runner = CliRunner()


@pytest.mark.parametrize("command", [
    ["curves", "--bearing", "decamillo-1", "--positions", "9", "--no-cache"],
    ["frf", "--case", "decamillo-rig"],
    ["modes", "--case", "decamillo-rig"],
    ["transient", "--case", "decamillo-rig"],
    ["waterfall", "--case", "decamillo-rig"],
    ["pad-stability", "--clearance-um", "600", "--load-kN", "2"],
    ["pad", "--bearing", "decamillo-1", "--load-kN", "5"],
    ["campbell", "--study", "4", "--from-bearings"],
])
def test_a_split_without_a_supply_is_a_one_line_error(command):
    res = runner.invoke(app, [*command, "--flow-split-direct", "0.4"])
    assert res.exit_code == 2, res.output
    lines = [line for line in res.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "--flow-split-direct" in lines[0], res.stderr
    assert "--flow-l-min" in lines[0]
