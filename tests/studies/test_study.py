"""Studies at scale (thrustdyn study): study files, dotted case fields, the record store and
its resume, batches, a real Dask LocalCluster, Monte Carlo samples and sensitivity indices,
bad input as one-line errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from thrustdyn.case import case_axial_system, case_rig_rotor, load_case, parse_case
from thrustdyn.cli.main import app
from thrustdyn.errors import StoreWarning
from thrustdyn.studies.execution import make_batches, run_points
from thrustdyn.studies.study_file import bearing_group
from thrustdyn.studies.figures_of_merit import least_damped_mode
from thrustdyn.studies.results import run_study, spearman
from thrustdyn.studies.study_file import load_study

ISSUE_EXAMPLE = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz", "damping_ratio"]
[grid]
"operating.inlet_temperature_C" = [50.0, 60.0]
"bearings.clearance_um" = [500.0, 600.0]     # a field of every [[bearings]] entry
'''

QUICK = '''
[fixed]
"pad_solver.thermal" = false
[settings]
n_positions = 7
'''


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return str(tmp_path_factory.mktemp("bearing-cache"))


def write(tmp_path, text, name="study.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def invoke(args):
    return CliRunner().invoke(app, args)


def test_issue_example_reads_as_written(tmp_path):
    study = load_study(write(tmp_path, ISSUE_EXAMPLE))
    assert study.kind == "grid" and study.n_points == 4
    assert study.dims == ("operating.inlet_temperature_C", "bearings.clearance_um")
    last = study.cases[-1]
    assert last.operating.inlet_temperature_C == 60.0
    assert [b.clearance_um for b in last.bearings] == [600.0, 600.0]


def test_grid_points_reach_the_physics(tmp_path, cache):
    """Each grid value reaches the bearing layer: the stored natural frequency and damping of a
    point equal those of its case built directly; the mode falls with the clearance."""
    text = ISSUE_EXAMPLE + QUICK
    study = load_study(write(tmp_path, text))
    result = run_study(study, tmp_path / "out", workers=1, cache_dir=cache)
    ds = result["dataset"]
    assert result["computed"] == 4 and result["reused"] == 0
    data = load_case("decamillo-rig").model_dump()
    data["pad_solver"] = {"thermal": False}
    for b in data["bearings"]:
        b["clearance_um"] = 600.0
    data["operating"]["inlet_temperature_C"] = 50.0
    direct = least_damped_mode(case_axial_system(parse_case(data), n_positions=7,
                                                 cache_dir=cache).system)
    point = ds.sel({"operating.inlet_temperature_C": 50.0, "bearings.clearance_um": 600.0})
    assert float(point["natural_frequency_Hz"]) == pytest.approx(direct[0], rel=1e-12)
    assert float(point["damping_ratio"]) == pytest.approx(direct[1], rel=1e-12)
    f = ds["natural_frequency_Hz"].values
    assert np.all(f[:, 1] < f[:, 0]) and np.all(f[1, :] < f[0, :])  # wider, warmer: softer
    assert ds["natural_frequency_Hz"].attrs["units"] == "Hz"
    assert (tmp_path / "out" / "study.nc").is_file()


def test_cli_json_resume_and_figures(tmp_path, cache, monkeypatch):
    monkeypatch.setenv("THRUSTDYN_CACHE_DIR", cache)
    path = write(tmp_path, ISSUE_EXAMPLE + QUICK)
    out = tmp_path / "out"
    first = invoke(["study", str(path), "--out", str(out), "--workers", "1", "--json"])
    assert first.exit_code == 0, first.output
    got = json.loads(first.stdout)
    assert (got["points"], got["computed"], got["reused"]) == (4, 4, 0)
    assert any(f.endswith("map_natural_frequency_Hz.png") for f in got["figures"])
    second = json.loads(invoke(["study", str(path), "--out", str(out), "--json"]).stdout)
    assert (second["points"], second["computed"], second["reused"]) == (4, 0, 4)
    assert second["ranges"] == got["ranges"]


def test_interrupted_run_resumes_and_bad_records_are_recomputed(tmp_path, cache):
    """A run that finished only some points (an interruption) is completed by the next one,
    which computes only the rest; a record that no longer checks is set aside (one
    StoreWarning) and recomputed."""
    study = load_study(write(tmp_path, ISSUE_EXAMPLE + QUICK))
    store = tmp_path / "out"
    partial = run_study(study, store, workers=1, cache_dir=cache, only=[0, 3])
    assert partial["computed"] == 2 and partial["netcdf"] is None
    full = run_study(study, store, workers=1, cache_dir=cache)
    assert (full["computed"], full["reused"]) == (2, 2)
    records = sorted((store / "points").glob("*.json"))
    assert len(records) == 4
    record = json.loads(records[0].read_text())
    record["outputs"]["natural_frequency_Hz"] = 1.0  # tampered: the checksum no longer holds
    records[0].write_text(json.dumps(record))
    with pytest.warns(StoreWarning, match="checksum.*set aside"):
        again = run_study(study, store, workers=1, cache_dir=cache)
    assert (again["computed"], again["reused"]) == (1, 3)
    assert records[0].with_name(records[0].name + ".bad").exists()  # kept for inspection
    assert again["ranges"] == full["ranges"]


def test_batches_keep_points_that_share_bearing_curves_together(tmp_path):
    text = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz"]
[grid]
"bearings.clearance_um" = [400.0, 500.0, 600.0]
"excitation.amplitude_N" = [100.0, 200.0, 300.0, 400.0]
'''
    study = load_study(write(tmp_path, text))
    groups = [bearing_group(c) for c in study.cases]
    batches = make_batches(range(study.n_points), groups, n_workers=2)
    for batch in batches:  # each batch: one clearance (one pair of bearing curves)
        assert len({study.inputs[i]["bearings.clearance_um"] for i in batch}) == 1
    assert sorted(i for b in batches for i in b) == list(range(12))
    # groups of 4 points packed up to 8 points per task, never split
    assert [len(b) for b in make_batches(range(12), groups, n_workers=2,
                                         batch_points=8)] == [8, 4]


def test_dask_local_cluster_matches_serial_and_takes_no_dask_lock(tmp_path, cache):
    """A real distributed.LocalCluster (2 worker processes): the same records as the serial
    run, and the workers' NetCDF writes take a local lock, not a distributed one."""
    pytest.importorskip("distributed")
    study = load_study(write(tmp_path, ISSUE_EXAMPLE + QUICK))
    serial = run_study(study, tmp_path / "serial", workers=1, cache_dir=cache)
    dask = run_study(study, tmp_path / "dask", dask="local:2", cache_dir=cache)
    assert dask["runner"].startswith("Dask LocalCluster") and dask["computed"] == 4
    assert dask["write_locks"] and all("distributed" not in lock for lock in dask["write_locks"])
    a, b = serial["dataset"], dask["dataset"]
    np.testing.assert_array_equal(a["natural_frequency_Hz"].values, b["natural_frequency_Hz"].values)


def test_local_cluster_forks_unless_the_user_set_a_start_method():
    """Forked LocalCluster workers (warm) by default where fork is available; a start method
    set in the environment is left to Dask; no fork where it is not available."""
    from thrustdyn.processes import START_METHOD_ENV, START_METHOD_KEY, local_cluster_config

    assert local_cluster_config({}, can_fork=True)[START_METHOD_KEY] == "fork"
    assert START_METHOD_KEY not in local_cluster_config({START_METHOD_ENV: "spawn"}, can_fork=True)
    assert START_METHOD_KEY not in local_cluster_config({}, can_fork=False)


def test_dask_local_cluster_with_spawned_workers(tmp_path, cache, monkeypatch):
    """The same study on spawned LocalCluster workers (the start method a user can choose in
    the environment): the same records as the serial run."""
    pytest.importorskip("distributed")
    import dask

    from thrustdyn.processes import START_METHOD_ENV, START_METHOD_KEY

    monkeypatch.setenv(START_METHOD_ENV, "spawn")
    study = load_study(write(tmp_path, ISSUE_EXAMPLE + QUICK))
    serial = run_study(study, tmp_path / "serial", workers=1, cache_dir=cache)
    with dask.config.set({START_METHOD_KEY: "spawn"}):
        spawned = run_study(study, tmp_path / "dask", dask="local:2", cache_dir=cache)
    assert spawned["computed"] == 4
    np.testing.assert_array_equal(serial["dataset"]["natural_frequency_Hz"].values,
                                  spawned["dataset"]["natural_frequency_Hz"].values)


def test_local_processes_match_serial(tmp_path, cache):
    study = load_study(write(tmp_path, ISSUE_EXAMPLE + QUICK))
    run = run_points(study, tmp_path / "p", workers=2, cache_dir=cache)
    assert run.runner == "2 local processes" and run.computed == 4
    serial = run_points(study, tmp_path / "s", workers=1, cache_dir=cache)
    assert [r["outputs"] for r in run.records] == [r["outputs"] for r in serial.records]


MONTE_CARLO = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz", "damping_ratio", "bending_proximity", "axial_near_bending"]
[fixed]
"pad_solver.thermal" = false
"bearings.clearance_um" = 600.0
[monte_carlo]
samples = {n}
seed = 7
[monte_carlo.inputs]
"bearings.clearance_um" = {{ distribution = "tolerance", plus_minus = 60.0 }}
"rotor.journal_calibration" = {{ distribution = "choice", values = ["whirl-pair", "two-modes"] }}
[settings]
n_positions = 7
'''


def test_monte_carlo_samples_are_reproducible_and_extend(tmp_path):
    small = load_study(write(tmp_path, MONTE_CARLO.format(n=5), "a.toml"))
    large = load_study(write(tmp_path, MONTE_CARLO.format(n=9), "b.toml"))
    assert large.inputs[:5] == small.inputs
    again = load_study(write(tmp_path, MONTE_CARLO.format(n=5), "c.toml"))
    assert again.inputs == small.inputs
    cl = [p["bearings.clearance_um"] for p in large.inputs]
    assert all(540.0 <= c <= 660.0 for c in cl) and len(set(cl)) == 9
    assert {p["rotor.journal_calibration"] for p in large.inputs} <= {"whirl-pair", "two-modes"}


def test_monte_carlo_dataset_sensitivity_and_probabilities(tmp_path, cache):
    study = load_study(write(tmp_path, MONTE_CARLO.format(n=6)))
    result = run_study(study, tmp_path / "mc", workers=1, cache_dir=cache)
    ds = result["dataset"]
    assert ds.sizes["sample"] == 6
    cl = ds["bearings.clearance_um"].values
    f = ds["natural_frequency_Hz"].values
    # the axial mode depends on the clearance alone (the journal calibration is lateral):
    # a wider float is softer, so the rank correlation is exactly -1
    assert spearman(cl, f) == -1.0
    rho = ds["spearman"].sel(output="natural_frequency_Hz")
    assert float(rho.sel(input="bearings.clearance_um")) == -1.0
    p = result["probabilities"]["axial_near_bending"]
    near = ds["axial_near_bending"].values
    assert p["probability"] == pytest.approx(near.mean()) and p["samples"] == 6
    # the indicator agrees with the proximity it is derived from
    np.testing.assert_array_equal(near, (ds["bending_proximity"].values <= 0.10).astype(float))


def test_spearman_of_monotone_and_constant_samples():
    """Any increasing transform ranks the same (ρ = 1), a decreasing one reverses (ρ = −1),
    and a constant sample has no ranking (0 here, where scipy would give NaN)."""
    x = np.random.default_rng(3).normal(size=40)
    assert spearman(x, x**3) == pytest.approx(1.0, abs=1e-12)
    assert spearman(x, -np.exp(x)) == pytest.approx(-1.0, abs=1e-12)
    assert spearman(x, np.ones(40)) == 0.0


def test_case_rotor_assumptions_default_to_todays_rotor():
    from thrustdyn.case import build_rig_rotor
    from thrustdyn.models.lateral import modal_analysis

    case = load_case("decamillo-rig")
    default = modal_analysis(case_rig_rotor(case), 14000.0, 2).frequency_Hz
    today = modal_analysis(build_rig_rotor(), 14000.0, 2).frequency_Hz
    np.testing.assert_array_equal(default, today)
    data = case.model_dump()
    data["rotor"]["journal_calibration"] = "two-modes"
    soft = modal_analysis(case_rig_rotor(parse_case(data)), 14000.0, 2).frequency_Hz
    assert np.all(soft < default)  # 4e7 N/m journals: a softer rotor


@pytest.mark.slow
def test_two_modes_calibration_reproduces_the_parameter_set():
    from thrustdyn.models.lateral import calibrate_support_stiffness
    from thrustdyn.case import build_rig_rotor
    from thrustdyn.parameter_sets.rig_rotor import RIG_ROTOR

    cal = calibrate_support_stiffness(lambda k: build_rig_rotor(k), RIG_ROTOR["table6_targets_Hz"],
                                      RIG_ROTOR["calibration_modes_two_modes"],
                                      RIG_ROTOR["calibration_speed_rpm"])
    assert cal.stiffness_N_m == pytest.approx(
        RIG_ROTOR["calibrated_journal_stiffness_two_modes_N_m"], rel=2e-3)


@pytest.mark.slow
def test_issue_example_runs_as_written(tmp_path, cache):
    study = load_study(write(tmp_path, ISSUE_EXAMPLE))
    result = run_study(study, tmp_path / "out", workers=2, cache_dir=cache)
    assert result["computed"] == 4 and result["failed_points"] == 0


def one_line_error(args):
    result = invoke(args)
    assert result.exit_code == 2, result.output
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr
    return lines[0]


@pytest.mark.parametrize("grid, named", [
    ('"bearings.clarance_um" = [500.0]', "bearings.clarance_um"),
    ('"operating.speed" = [9000.0]', "operating.speed"),
    ('"bearings.clearance_um" = ["wide"]', "bearings.clearance_um"),
    ('"bearings.clearance_um" = [-5.0]', "bearings.0.clearance_um"),
    ('"operating.inlet_temperature_C" = [50.0, 400.0]', "operating.inlet_temperature_C"),
    ('"rotor.journal_calibration" = ["guess"]', "rotor.journal_calibration"),
])
def test_bad_fields_and_values_are_one_line_errors(tmp_path, grid, named):
    text = f'case = "decamillo-rig"\noutputs = ["natural_frequency_Hz"]\n[grid]\n{grid}\n'
    line = one_line_error(["study", str(write(tmp_path, text)), "--out", str(tmp_path / "o")])
    assert named in line
    assert not (tmp_path / "o" / "points").exists()  # before any work


def test_unknown_output_and_missing_seed_are_one_line_errors(tmp_path):
    text = 'case = "decamillo-rig"\noutputs = ["natural_frequency"]\n[grid]\n"operating.speed_rpm" = [9000.0]\n'
    assert "natural_frequency" in one_line_error(["study", str(write(tmp_path, text)), "--out",
                                                   str(tmp_path / "o")])
    text = ('case = "decamillo-rig"\noutputs = ["natural_frequency_Hz"]\n[monte_carlo]\n'
            'samples = 4\n[monte_carlo.inputs]\n'
            '"operating.speed_rpm" = { distribution = "uniform", low = 9000.0, high = 10000.0 }\n')
    assert "seed" in one_line_error(["study", str(write(tmp_path, text)), "--out",
                                     str(tmp_path / "o")])


def test_unreachable_scheduler_is_a_one_line_error(tmp_path):
    pytest.importorskip("distributed")
    path = write(tmp_path, ISSUE_EXAMPLE + QUICK)
    line = one_line_error(["study", str(path), "--out", str(tmp_path / "o"),
                           "--dask", "tcp://127.0.0.1:1"])
    assert "--dask" in line and "tcp://127.0.0.1:1" in line
    assert not list((tmp_path / "o" / "points").glob("*.json"))
    assert "local:N" in one_line_error(["study", str(path), "--out", str(tmp_path / "o"),
                                        "--dask", "local:zero"])


def test_builtin_study_reads():
    study = load_study("rig-tolerances")
    assert study.kind == "monte_carlo" and study.n_points == study.spec.monte_carlo.samples
    assert {"rotor.journal_calibration", "rotor.collar_inset_mm",
            "operating.inlet_temperature_C"} <= set(study.input_names)
    assert all(math.isfinite(p["rotor.collar_inset_mm"]) for p in study.inputs)


def test_point_warnings_are_grouped_by_kind_with_their_ranges():
    """One line per kind of warning: the points that have it and each number's range (the
    digit in a name such as bearing-1 is not a number)."""
    from thrustdyn.studies.results import group_point_warnings

    line = "bearing bearing-{b}: direct side Re_max = {re} exceeds the turbulence onset 1000"
    records = [{"index": i, "warnings": [line.format(b=1, re=re)]}
               for i, re in enumerate((3685, 4381, 5156))]
    records.append({"index": 5, "warnings": ["supply below demand", line.format(b=2, re=4045)]})
    got = group_point_warnings(records, 8)
    assert got[0] == "points 0–2 (3 of 8): " + line.format(b=1, re="3685–5156")
    assert "point 5: supply below demand" in got
    assert "point 5: " + line.format(b=2, re=4045) in got
    assert len(got) == 3
