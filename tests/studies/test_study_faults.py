"""A worker lost mid-study costs only its points: a real worker process exits abruptly
(``os._exit`` in tests/support/faults.py, installed through the point engine's
THRUSTDYN_POINT_HOOK, as a killed or crashed process) while it
computes one point, on a Dask LocalCluster and on local processes; the study completes with
every point, the lost point is recomputed elsewhere, no point is computed twice, and the
results equal a serial run's."""

from __future__ import annotations

import json

import numpy as np
import pytest

from support.faults import KILL_ENV, kill_point
from thrustdyn.processes import WorkerLostError
from thrustdyn.studies.execution import run_points
from thrustdyn.studies.study_file import load_study

STUDY = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz", "damping_ratio"]
[grid]
"bearings.clearance_um" = [400.0, 500.0, 600.0]
"operating.inlet_temperature_C" = [50.0, 60.0]
[fixed]
"pad_solver.thermal" = false
[settings]
n_positions = 7
batch_points = 1
'''
KILLED = 3  # the point whose worker dies


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return str(tmp_path_factory.mktemp("bearing-cache"))


@pytest.fixture(scope="module")
def reference(tmp_path_factory, cache):
    folder = tmp_path_factory.mktemp("serial")
    path = folder / "study.toml"
    path.write_text(STUDY)
    study = load_study(path)
    return study, run_points(study, folder / "points", workers=1, cache_dir=cache)


def _outputs(run):
    return np.array([[r["outputs"][k] for k in ("natural_frequency_Hz", "damping_ratio")]
                     for r in run.records])


def _check_recovered(run, reference, marker, store):
    study, serial = reference
    killed_pid = marker.read_text().split()[0]  # the hook ran: a worker died on point KILLED
    assert run.computed == study.n_points and len(run.records) == study.n_points
    assert [r["index"] for r in run.records] == list(range(study.n_points))
    np.testing.assert_array_equal(_outputs(run), _outputs(serial))
    # every point returned exactly once (none recomputed after it was kept) ...
    assert sum(w["points"] for w in run.schedule["workers"].values()) == study.n_points
    # ... the lost point by another process than the one that died
    assert not run.records[KILLED]["worker"].endswith(f":{killed_pid}")
    assert len(list(store.glob("*.json"))) == study.n_points
    again = run_points(study, store, workers=1)  # everything is in the store
    assert (again.computed, again.reused) == (0, study.n_points)


def test_dask_worker_killed_mid_study(tmp_path, reference, cache, monkeypatch):
    """LocalCluster of 2 workers: the worker computing point 3 dies; its nanny restarts it,
    the scheduler resubmits that task only, and the client keeps every other result."""
    pytest.importorskip("distributed")
    marker = tmp_path / "killed"
    kill_point(monkeypatch, f"{KILLED}:{marker}")
    store = tmp_path / "points"
    run = run_points(reference[0], store, dask="local:2", cache_dir=cache)
    assert run.runner.startswith("Dask LocalCluster")
    _check_recovered(run, reference, marker, store)


def test_local_process_killed_mid_study(tmp_path, reference, cache, monkeypatch):
    """2 local processes: a child dies (BrokenProcessPool); the pool is replaced once and only
    the tasks not returned are resubmitted."""
    marker = tmp_path / "killed"
    kill_point(monkeypatch, f"{KILLED}:{marker}")
    store = tmp_path / "points"
    run = run_points(reference[0], store, workers=2, cache_dir=cache)
    assert run.runner == "2 local processes" and run.schedule["restarts"] == 1
    _check_recovered(run, reference, marker, store)


def test_a_point_that_always_kills_its_worker_is_a_clear_error(tmp_path, reference, cache,
                                                               monkeypatch):
    """A point whose worker dies every time: after the pool restarts, WorkerLostError says how
    many points were kept and where; a re-run without the fault computes only that point."""
    study = reference[0]
    kill_point(monkeypatch, str(KILLED))
    store = tmp_path / "points"
    with pytest.raises(WorkerLostError) as caught:
        run_points(study, store, workers=2, cache_dir=cache)
    error = caught.value
    kept = len(list(store.glob("*.json")))
    assert error.points == study.n_points and error.kept == kept and kept < study.n_points
    assert str(store) in str(error) and "\n" not in str(error)
    monkeypatch.delenv(KILL_ENV)
    again = run_points(study, store, workers=1, cache_dir=cache)
    assert (again.computed, again.reused) == (study.n_points - kept, kept)
    record = json.loads(next(store.glob("*.json")).read_text())
    assert "worker" in record
