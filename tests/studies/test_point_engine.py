"""The one point engine (studies/point_engine.py) and the one pool path (processes.py): a
corrupted record is set aside and recomputed, a resumed run equals an uninterrupted one, a
killed worker costs only its point, and the same pool runs the sweeps, the studies and the
bearing curves' parallel_map."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
import xarray as xr

from support.faults import kill_point
from thrustdyn.bearing.parallel import parallel_map, parallel_scope
from thrustdyn.errors import InputError, StoreWarning
from thrustdyn.processes import open_pool
from thrustdyn.studies.point_engine import (
    JSON_RECORDS, NETCDF_RECORDS, POINT_HOOK_ENV, PointStore, evaluate_points,
)
from thrustdyn.studies.sweep import run_sweep

INTERRUPT_AT = []  # the point whose evaluation raises KeyboardInterrupt (serial runs)


def _record(a: float, shared: dict) -> dict:
    """A JSON record of a point a: y = a² (and the process that computed it)."""
    if INTERRUPT_AT and a == INTERRUPT_AT[0]:
        raise KeyboardInterrupt
    return {"inputs": {"a": a}, "outputs": {"y": a * a}, "errors": {}, "pid": os.getpid()}


def _dataset(a: float, shared: dict) -> xr.Dataset:
    return xr.Dataset({"y": ((), a * a, {"units": "m2"})}, attrs={"pid": os.getpid()})


def _y(value) -> float:
    return float(value["outputs"]["y"]) if isinstance(value, dict) else float(value["y"])


POINTS = [0.5, 1.0, 1.5, 2.0, 2.5]
KEYS = [f"point-{k}" for k in range(len(POINTS))]


@pytest.mark.parametrize("fmt, fn", [(JSON_RECORDS, _record), (NETCDF_RECORDS, _dataset)])
def test_a_corrupted_record_is_set_aside_and_recomputed(tmp_path, fmt, fn):
    store = PointStore(tmp_path, fmt, "test point")
    first = evaluate_points(fn, POINTS, KEYS, store)
    assert (first.computed, first.reused, first.set_aside) == (5, 0, 0)
    bad = store.path(KEYS[1])
    bad.write_bytes(bad.read_bytes()[: len(bad.read_bytes()) // 2])  # truncated
    lines = []
    with pytest.warns(StoreWarning, match="set aside, recomputing"):
        again = evaluate_points(fn, POINTS, KEYS, store, log=lines.append)
    assert (again.computed, again.reused, again.set_aside) == (1, 4, 1)
    assert [_y(v) for v in again.values] == [a * a for a in POINTS]
    assert bad.with_name(bad.name + ".bad").exists() and bad.exists()
    assert lines == [f"points: reused 4 of 5 stored points from {tmp_path} (1 set aside)"]
    # another point's record under this point's name is not trusted either
    store.path(KEYS[0]).replace(bad)
    with pytest.warns(StoreWarning, match="other inputs"):
        third = evaluate_points(fn, POINTS, KEYS, store)
    assert third.computed == 2 and _y(third.values[1]) == 1.0  # point 0 lost its file too


def test_a_tampered_json_record_fails_its_checksum(tmp_path):
    store = PointStore(tmp_path, JSON_RECORDS)
    evaluate_points(_record, POINTS, KEYS, store)
    path = store.path(KEYS[2])
    record = json.loads(path.read_text())
    record["outputs"]["y"] = 0.0  # a plausible number, not what was computed
    path.write_text(json.dumps(record))
    with pytest.warns(StoreWarning, match="checksum"):
        again = evaluate_points(_record, POINTS, KEYS, store)
    assert again.computed == 1 and _y(again.values[2]) == 2.25


def test_a_resumed_run_equals_an_uninterrupted_one(tmp_path):
    whole = evaluate_points(_record, POINTS, KEYS, PointStore(tmp_path / "whole"))
    store = PointStore(tmp_path / "resumed")
    INTERRUPT_AT.append(POINTS[3])
    try:
        with pytest.raises(KeyboardInterrupt) as caught:
            evaluate_points(_record, POINTS, KEYS, store)
    finally:
        INTERRUPT_AT.clear()
    assert f"kept 3 finished points of 5 in {store.folder}" in caught.value.__notes__
    resumed = evaluate_points(_record, POINTS, KEYS, store)
    assert (resumed.computed, resumed.reused) == (2, 3)
    strip = lambda v: {k: x for k, x in v.items() if k not in ("checksum", "key")}  # noqa: E731
    assert [strip(v) for v in resumed.values] == [strip(v) for v in whole.values]
    for key in KEYS:  # the stored records are the same files
        assert (store.path(key).read_text()
                == (tmp_path / "whole" / f"{key}.json").read_text())


def test_a_killed_worker_costs_only_its_point(tmp_path, monkeypatch):
    """Local processes: the worker computing point 2 dies (the hook of tests/support); the
    broken pool is replaced once and every point is computed exactly once."""
    marker = tmp_path / "killed"
    kill_point(monkeypatch, f"2:{marker}")
    run = evaluate_points(_record, POINTS, KEYS, PointStore(tmp_path / "p"), workers=2)
    killed = int(marker.read_text().split()[0])
    assert run.runner == "2 local processes" and run.schedule["restarts"] == 1
    assert run.computed == 5 and [_y(v) for v in run.values] == [a * a for a in POINTS]
    assert sum(w["points"] for w in run.schedule["workers"].values()) == 5
    assert run.values[2]["pid"] != killed


def test_the_point_hook_must_name_a_callable(tmp_path, monkeypatch):
    monkeypatch.setenv(POINT_HOOK_ENV, "support.faults:no_such_function")
    with pytest.raises(InputError, match=POINT_HOOK_ENV):
        evaluate_points(_record, POINTS[:1], KEYS[:1], PointStore(tmp_path))


def _pid(_task):
    return os.getpid()


STUDY = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz"]
[grid]
"bearings.clearance_um" = [500.0, 600.0]
[fixed]
"pad_solver.thermal" = false
[settings]
n_positions = 7
'''


def test_one_pool_runs_the_sweeps_the_studies_and_the_curves(tmp_path):
    """The same open pool (two local processes) under both front ends of the point engine
    and under parallel_map: every point and task runs on that pool's workers."""
    from thrustdyn.studies.execution import run_points
    from thrustdyn.studies.study_file import load_study

    path = tmp_path / "study.toml"
    path.write_text(STUDY)
    study = load_study(path)
    with open_pool(2) as pool:
        sweep = run_sweep(square_point, [{"a": a} for a in POINTS], tmp_path / "sweep",
                          pool=pool, progress=False)
        studied = run_points(study, tmp_path / "study", pool=pool,
                             cache_dir=str(tmp_path / "cache"))
        with parallel_scope(pool):
            mapped = parallel_map(_pid, range(6), workers=2)
        workers = set(pool.executor._processes)
    assert sweep.runner == studied.runner == "2 local processes"
    assert [float(d["y"]) for d in sweep.datasets] == [a * a for a in POINTS]
    assert {int(d.attrs["pid"]) for d in sweep.datasets} <= workers
    assert {int(r["worker"].rsplit(":", 1)[1]) for r in studied.records} <= workers
    assert set(mapped) <= workers and os.getpid() not in mapped
    assert studied.computed == 2 and np.all(np.isfinite(
        [r["outputs"]["natural_frequency_Hz"] for r in studied.records]))


def square_point(a: float) -> xr.Dataset:
    """fn(**point) of a sweep (module level: picklable)."""
    return _dataset(a, {})


def test_a_full_disk_leaves_no_temporary_record(tmp_path, monkeypatch):
    """Issue 24 item 10: the write of a record fails with ENOSPC after its temporary file was
    created (0 bytes): the error reaches the caller and no ``.tmp`` is left."""
    import errno
    from pathlib import Path

    real = Path.write_text

    def full_disk(self, *args, **kwargs):
        if self.name.endswith(".tmp"):
            self.touch()  # the file exists, empty, when the disk fills
            raise OSError(errno.ENOSPC, "No space left on device", str(self))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Path, "write_text", full_disk)
    store = PointStore(tmp_path / "points")
    with pytest.raises(OSError, match="No space left"):
        evaluate_points(_record, POINTS, KEYS, store)
    assert [p.name for p in (tmp_path / "points").iterdir()] == []


def test_temporaries_of_dead_writers_are_removed(tmp_path):
    """A writer killed mid-write (SIGKILL: no clean-up) leaves ``.<record>.<pid>.tmp``; the next
    run over the store removes it, and keeps those of a live writer."""
    import subprocess
    import sys

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    folder = tmp_path / "points"
    folder.mkdir()
    stale = folder / f".{KEYS[0]}.json.{dead.stdout.strip()}.tmp"
    stale.touch()
    live = folder / f".{KEYS[1]}.json.{os.getppid()}.tmp"
    live.touch()
    run = evaluate_points(_record, POINTS, KEYS, PointStore(folder))
    assert run.computed == len(POINTS)
    assert not stale.exists() and live.exists()


def test_a_point_read_back_has_the_attributes_of_a_computed_one(tmp_path):
    """Issue 24 item 10: a resumed run's points read from the store carried the store's
    ``data_sha256`` and ``input_key`` attributes, which a fresh run's points do not (and a
    resumed stage file then gained them)."""
    fresh = evaluate_points(_dataset, POINTS, KEYS, PointStore(tmp_path / "fresh", NETCDF_RECORDS))
    store = PointStore(tmp_path / "resumed", NETCDF_RECORDS)
    evaluate_points(_dataset, POINTS, KEYS, store, only=[0, 1])
    resumed = evaluate_points(_dataset, POINTS, KEYS, store)
    assert resumed.reused == 2
    for a, b in zip(fresh.values, resumed.values):
        assert set(a.attrs) == set(b.attrs), (a.attrs, b.attrs)


def test_the_tail_runs_once_beside_the_tasks_and_never_serially(tmp_path):
    """The tail (work the client needs after the run) starts once, in this process, and is
    done when the run returns; a serial run never calls it. The schedule splits this
    process's CPU at the first submission and the last result."""
    import threading
    import time

    calls = []

    def tail():
        calls.append((os.getpid(), threading.current_thread().name))

    run = evaluate_points(_record, POINTS, KEYS, PointStore(tmp_path / "two"), workers=2,
                          tail=tail)
    assert run.computed == 5 and calls == [(os.getpid(), "thrustdyn-tail")]
    s = run.schedule
    assert 0.0 < s["client_cpu_at_start_s"] <= s["client_cpu_at_last_result_s"] \
        <= s["client_cpu_at_end_s"] <= time.process_time()
    calls.clear()
    serial = evaluate_points(_record, POINTS, KEYS, PointStore(tmp_path / "one"), tail=tail)
    assert serial.computed == 5 and calls == []


class _AfterTheTail:
    """A point that waits (at most 60 s) for the tail's mark file, then says whether it
    appeared."""

    def __init__(self, mark):
        self.mark = mark

    def __call__(self, a, shared):
        import time

        deadline = time.monotonic() + 60.0
        while not self.mark.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
        return {"inputs": {"a": a}, "outputs": {"tail_first": float(self.mark.exists())},
                "errors": {}}


def test_the_tail_starts_as_soon_as_the_workers_run(tmp_path):
    """The tail starts once the pool's workers have forked (its first submission), not when
    few tasks remain: every point here waits for the tail's mark, so none would see it if
    the tail waited for the tasks (they would wait their 60 s and go on)."""
    mark = tmp_path / "tail-started"
    run = evaluate_points(_AfterTheTail(mark), POINTS, KEYS, PointStore(tmp_path / "s"),
                          workers=2, tail=mark.touch)
    assert [v["outputs"]["tail_first"] for v in run.values] == [1.0] * len(POINTS)


def test_a_failing_tail_does_not_fail_the_run(tmp_path):
    def tail():
        raise RuntimeError("not needed after all")

    run = evaluate_points(_record, POINTS, KEYS, PointStore(tmp_path), workers=2, tail=tail)
    assert run.computed == 5 and [_y(v) for v in run.values] == [a * a for a in POINTS]


def test_a_serial_run_warms_up_before_its_first_task_not_inside_it(tmp_path):
    """``warm`` runs on a serial pool too, once and before the first point is evaluated (as
    before forked workers start), and the CPU it takes is the client's start-up in the
    schedule (at or before ``client_cpu_at_start_s``), not a task's: every pool's tasks
    then carry only their own work. Nothing computed: no warm-up."""
    import time

    events, warmed_at = [], []

    def warm():
        events.append("warm")
        t0 = time.process_time()
        while time.process_time() - t0 < 0.05:  # CPU a task must not be charged
            pass
        warmed_at.append(time.process_time())

    def record(a, shared):
        events.append(a)
        return _record(a, shared)

    evaluate_points(_record, POINTS, KEYS, PointStore(tmp_path / "first"))  # one-time costs
    run = evaluate_points(record, POINTS, KEYS, PointStore(tmp_path / "s"), warm=warm)
    assert events == ["warm", *POINTS]
    assert run.schedule["task_cpu_s"] < 0.05
    assert run.schedule["client_cpu_at_start_s"] >= warmed_at[0]
    events.clear()
    again = evaluate_points(record, POINTS, KEYS, PointStore(tmp_path / "s"), warm=warm)
    assert again.reused == len(POINTS) and events == []
