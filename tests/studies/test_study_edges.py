"""Hard edges of a study: failed points reported and counted, the exit status, and the
refusals that come before any work."""

from __future__ import annotations

import dataclasses
import json
import tomllib

import pytest
import xarray as xr
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.studies import figures_of_merit
from thrustdyn.studies.study_file import parse_study

GRID = '''
case = "decamillo-rig"
outputs = ["static_min_film_um"]
[grid]
"operating.speed_rpm" = [9000.0, 9100.0, 9200.0]
'''

MONTE_CARLO = '''
case = "decamillo-rig"
outputs = ["static_min_film_um"]
[monte_carlo]
samples = 3
seed = 1
[monte_carlo.inputs]
"operating.speed_rpm" = { distribution = "uniform", low = 9000.0, high = 9300.0 }
'''


def _speed_or_failure(failing):
    """An output that is the point's speed [rpm], failing (ConvergenceError) at the points
    whose speed satisfies ``failing``: no physics, so the study costs nothing."""
    def fn(models):
        speed = models.case.operating.speed_rpm
        if failing(speed):
            raise ConvergenceError("stand-in solver", 1.0, 1e-9, 50)
        return speed
    return fn


@pytest.fixture
def failing_output(monkeypatch):
    def install(failing):
        out = figures_of_merit.OUTPUTS["static_min_film_um"]
        monkeypatch.setitem(figures_of_merit.OUTPUTS, "static_min_film_um",
                            dataclasses.replace(out, fn=_speed_or_failure(failing)))
    return install


def study(tmp_path, text, *options):
    path = tmp_path / "study.toml"
    path.write_text(text)
    return CliRunner().invoke(app, ["study", str(path), "--out", str(tmp_path / "out"),
                                    "--workers", "1", "--no-figures", *options])


def test_failed_points_are_counted_named_and_fail_the_exit_status(tmp_path, failing_output):
    """Two of three points fail: the text says so (not '3 computed' alone), names them with
    their error, gives the range over the one computed point; exit 3; the JSON lists them and
    study.nc marks them."""
    failing_output(lambda speed: speed > 9050.0)
    result = study(tmp_path, GRID)
    assert result.exit_code == 3, result.output
    assert "3 computed, 0 reused, 2 failed" in result.stdout
    assert "static_min_film_um: 9000 .. 9000 (over 1 of 3 points)" in result.stdout
    failed = [line for line in result.stderr.splitlines() if line.startswith("failed:")]
    assert failed == ["failed: points 1–2 (2 of 3): static_min_film_um: ConvergenceError: "
                      "stand-in solver did not converge: residual 1.000e+00 > tolerance 1.0e-09 "
                      "after 50 iterations"]
    assert "error: 2 of 3 points failed" in result.stderr
    ds = xr.load_dataset(tmp_path / "out" / "study.nc")
    assert ds["failed"].values.tolist() == [0, 1, 1]
    assert (ds.attrs["failed_points"], ds.attrs["succeeded_points"]) == (2, 1)
    again = study(tmp_path, GRID, "--json")  # reused: still failed, still exit 3
    assert again.exit_code == 3
    got = json.loads(again.stdout)
    assert (got["failed_points"], got["succeeded_points"], got["reused"]) == (2, 1, 3)
    assert [f["point"] for f in got["failures"]] == [1, 2]
    assert got["failures"][0]["inputs"] == {"operating.speed_rpm": 9100.0}
    assert "stand-in solver" in got["failures"][0]["errors"]["static_min_film_um"]


def test_allow_failures_and_strict(tmp_path, failing_output):
    failing_output(lambda speed: speed > 9050.0)
    allowed = study(tmp_path, GRID, "--allow-failures")
    assert allowed.exit_code == 0, allowed.output
    assert "failed: points 1–2" in allowed.stderr
    strict = study(tmp_path, GRID, "--allow-failures", "--strict")
    assert strict.exit_code == 2
    assert "error: --strict: 2 of 3 points failed" in strict.stderr


def test_a_study_whose_every_sample_failed_says_so(tmp_path, failing_output):
    failing_output(lambda speed: True)
    result = study(tmp_path, MONTE_CARLO)
    assert result.exit_code == 3
    assert "static_min_film_um: no sample computed" in result.stdout
    assert "nan" not in result.stdout
    assert "3 failed" in result.stdout


def test_statistics_give_the_samples_they_are_over(tmp_path, failing_output):
    failing_output(lambda speed: speed > 9150.0)
    result = study(tmp_path, MONTE_CARLO, "--allow-failures", "--json")
    got = json.loads(result.stdout)
    n = 3 - got["failed_points"]
    assert 0 < n < 3  # the seed draws speeds on both sides of 9150 rpm
    assert got["statistics"]["static_min_film_um"]["n_computed"] == n
    text = study(tmp_path, MONTE_CARLO, "--allow-failures")
    assert f"(over {n} of 3 samples)" in text.stdout


@pytest.mark.parametrize("option", [["--workers", "0"], ["--dask", "tcp://127.0.0.1:1"]])
def test_a_refused_pool_creates_no_folder(tmp_path, option):
    if option[0] == "--dask":
        pytest.importorskip("distributed")
    path = tmp_path / "study.toml"
    path.write_text(GRID)
    result = CliRunner().invoke(app, ["study", str(path), "--out", str(tmp_path / "out"),
                                      *option])
    assert result.exit_code == 2, result.output
    assert option[0] in result.stderr
    assert not (tmp_path / "out").exists()


def test_workers_are_never_more_than_tasks(tmp_path, failing_output, monkeypatch):
    """Three points of equal bearings are one task: --workers 4 runs it serially (no pool)."""
    from thrustdyn import processes

    failing_output(lambda speed: False)
    opened = []
    real = processes.process_pool
    monkeypatch.setattr(processes, "process_pool", lambda n: opened.append(n) or real(n))
    text = GRID.replace('"operating.speed_rpm" = [9000.0, 9100.0, 9200.0]',
                        '"excitation.amplitude_N" = [100.0, 200.0, 300.0]')
    path = tmp_path / "s.toml"
    path.write_text(text)
    result = CliRunner().invoke(app, ["study", str(path), "--out", str(tmp_path / "out"),
                                      "--workers", "4", "--json", "--no-figures"])
    assert result.exit_code == 0, result.output
    got = json.loads(result.stdout)
    assert (got["tasks"], got["runner"]) == (1, "serial") and opened == []


def test_dask_scratch_goes_under_the_out_folder(tmp_path, failing_output, monkeypatch):
    pytest.importorskip("distributed")
    import tempfile

    from thrustdyn.studies.results import run_study
    from thrustdyn.studies.study_file import load_study

    failing_output(lambda speed: False)
    system_tmp = tmp_path / "system-tmp"
    system_tmp.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(system_tmp))
    path = tmp_path / "study.toml"
    path.write_text(GRID)
    result = run_study(load_study(path), tmp_path / "out", dask="local:2")
    assert result["computed"] == 3
    assert list(system_tmp.iterdir()) == []
    assert not (tmp_path / "out" / "points" / "dask-scratch-space").exists()  # removed, empty


@pytest.mark.parametrize("values, distinct", [("[50, 50.0]", False), ("[50, 60.0]", True),
                                              ("[1e2, 100]", False)])
def test_grid_values_equal_as_numbers_are_duplicates(values, distinct):
    data = tomllib.loads(f'case = "decamillo-rig"\noutputs = ["static_min_film_um"]\n[grid]\n'
                         f'"operating.inlet_temperature_C" = {values}\n')
    if distinct:
        assert parse_study(data).n_points == 2
    else:
        with pytest.raises(InputError, match="distinct"):
            parse_study(data)


@pytest.mark.parametrize("value", ["1" + "0" * 400, "1e300", "1e-300"])
def test_a_grid_value_beyond_the_magnitudes_is_refused_in_one_line(value):
    """The slow fuzz gave a grid value of 10**400: OverflowError in the duplicate check (the
    magnitude check did not reach the numbers inside a field's list of values)."""
    data = tomllib.loads(f'case = "decamillo-rig"\noutputs = ["static_min_film_um"]\n[grid]\n'
                         f'"operating.static_load_kN" = [{value}, 2.0]\n')
    with pytest.raises(InputError, match="magnitudes") as error:
        parse_study(data, "study")
    assert error.value.field == "study.grid", error.value.field
    assert "\n" not in str(error.value)
