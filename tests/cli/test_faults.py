"""Fault injection on the command line (issue 12, items 1, 2, 6): bad places to write, a case
file that is not UTF-8 text, values the case file refuses, results outside the lubricant's
law; each gives one line naming the path or field (exit 2) or a warning that --strict turns
into an error. The solves are tiny (isothermal, coarse pad grids, a few positions)."""

from __future__ import annotations

import json
import os

import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.netcdf import load_dataset

runner = CliRunner()
PAD = ["pad", "--load-kN", "10", "--n-r", "7", "--n-theta", "9"]


def _one_line_error(res, *words):
    assert res.exit_code == 2, res.output
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), res.output
    for word in words:
        assert word in lines[0], res.output
    assert "Traceback" not in res.output


def test_out_that_is_a_file_or_below_one(tmp_path):
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    _one_line_error(runner.invoke(app, [*PAD, "--out", str(blocker)]), str(blocker),
                    "existing file")
    _one_line_error(runner.invoke(app, [*PAD, "--out", str(blocker / "sub")]),
                    "lies below the file")
    res = runner.invoke(app, ["run", "--out", str(blocker / "o"), "--quick"])
    _one_line_error(res, "--out", "below the file")


def test_out_the_system_refuses(tmp_path):
    too_long = tmp_path / ("x" * 300)  # longer than any file-system name
    _one_line_error(runner.invoke(app, [*PAD, "--out", str(too_long)]), "--out")


@pytest.mark.skipif(os.geteuid() == 0, reason="permissions do not bind the superuser")
def test_out_folder_without_write_permission(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    _one_line_error(runner.invoke(app, [*PAD, "--out", str(locked / "o")]), "cannot be written")


def test_case_file_that_is_not_utf8(tmp_path):
    bad = tmp_path / "latin1.toml"
    bad.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    _one_line_error(runner.invoke(app, ["frf", "--case", str(bad)]), str(bad), "not UTF-8")
    _one_line_error(runner.invoke(app, ["run", "--case", str(bad), "--out",
                                        str(tmp_path / "o")]), "not UTF-8")
    assert not (tmp_path / "o").exists()


def test_validation_failure_leaves_no_output_folder(tmp_path):
    res = runner.invoke(app, ["run", "--out", str(tmp_path / "o"), "--workers", "0"])
    _one_line_error(res, "workers")
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("command", ["frf", "transient"])
@pytest.mark.parametrize("value", ["0", "-5", "nan"])
def test_amplitude_refused_as_the_case_file_refuses_it(command, value):
    res = runner.invoke(app, [command, "--amplitude-N", value])
    _one_line_error(res, "--amplitude-N", "excitation.amplitude_N")


def test_cold_inlet_warns_and_strict_fails(tmp_path):
    args = [*PAD, "--inlet-C", "-20", "--isothermal", "--json", "--out", str(tmp_path / "o")]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert any("below the validity" in w for w in data["warnings"])
    attrs = load_dataset(tmp_path / "o" / "pad.nc").attrs
    assert attrs["warnings"] == data["warnings"]
    assert "warning: oil temperature -20.0 °C is below the validity" in res.stderr
    res = runner.invoke(app, [*args, "--strict"])
    assert res.exit_code == 2 and "error: --strict" in res.stderr
    # inside the law's range and the limits: no warning, --strict passes
    res = runner.invoke(app, [*PAD, "--isothermal", "--turbulent", "--json", "--strict"])
    assert res.exit_code == 0 and json.loads(res.stdout)["warnings"] == []


def test_curves_carry_the_checks_of_their_operating_point(tmp_path):
    args = ["curves", "--clearance-um", "30", "--positions", "7", "--isothermal", "--no-tilting",
            "--workers", "1", "--no-cache", "--json", "--out", str(tmp_path / "c")]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    # a 30 µm float: the zero-load films are 15 µm at the pivots, thinner at the trailing edge
    assert any("below the minimum film" in w for w in data["warnings"]), data["warnings"]
    nc = next((tmp_path / "c").glob("curves_*.nc"))
    assert load_dataset(nc).attrs["warnings"] == data["points"][0]["warnings"]
    assert runner.invoke(app, [*args, "--strict"]).exit_code == 2


@pytest.mark.parametrize("workers", ["1025", "9223372036854775807"])
def test_more_local_processes_than_a_pool_can_fork_is_a_one_line_error(tmp_path, workers):
    # a pool forks every process at its start: such a count is refused before any fork, as
    # the count below one is (an overflowing one reached the pool's semaphore before)
    res = runner.invoke(app, ["run", "--out", str(tmp_path / "out"), "--quick", "--stages",
                              "pad_maps", "--workers", workers])
    _one_line_error(res, "--workers", workers, "at most 1024")
