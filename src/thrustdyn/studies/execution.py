"""The study front end of the point engine (``thrustdyn study``): a study's points, their
keys and batches, and what a worker computes for one point.

- **Records.** ``DIR/points/<key>.json``, one per finished point (the point engine's JSON
  records, :mod:`thrustdyn.studies.point_engine`): its inputs, the outputs, the errors of
  outputs that failed, the point's design checks, a SHA-256 checksum of those and the seconds
  it took. The key is a hash of the point's whole case (validated), the settings that change a
  result and the code fingerprint (``thrustdyn.fingerprint.code_fingerprint``), so a changed
  input or code never reuses a stale record. The client writes the records as each task
  returns; a record that does not check (truncated, edited) is set aside and recomputed.
  Workers return small dictionaries of numbers; they write only the bearing cache
  (``$THRUSTDYN_CACHE_DIR`` of their machine).
- **Batches.** Points whose bearings have the same inputs (the fields that reach the bearing
  curves: oil, speed, inlet temperature, [[bearings]], [pad_solver], [chain] pivots) are one
  group and go to the same task, which computes the curves they share once (a memo shared by
  the task's points, over the disk cache). Groups are packed into tasks of at most
  ``batch_points`` points (default ceil(points / (16 · workers))), the tasks with the most
  groups first: a point costs 0.1-1 s, the executor's overhead per task about a millisecond
  (processes) to a few (Dask), so small tasks lose nothing and keep the tail short where one
  worker idles while the other finishes.
- **Pools.** Serial, local processes or Dask (``--workers``, ``--dask``): the one pool path,
  :func:`thrustdyn.processes.open_pool`. The parent imports what a point needs
  (:func:`warm_imports`) and the workers are forked from it (local processes and, on Linux,
  the LocalCluster's workers), so no worker pays its imports (about 1.5 s of CPU each when
  spawned). A lost worker costs only its task in flight (Dask resubmits it; a broken local
  pool is replaced, :data:`thrustdyn.processes.MAX_POOL_RESTARTS` times, then
  :class:`thrustdyn.processes.WorkerLostError` with what was kept). Every task's timings give
  the schedule (:func:`thrustdyn.studies.point_engine.schedule_summary`, ``--json``
  ``schedule``).
"""

from __future__ import annotations

import contextlib
import functools
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from thrustdyn.errors import InputError
from thrustdyn.processes import collection_paused


def shared_tables(study, pool, cache_dir=None, progress: bool = False) -> list[dict]:
    """Solve the node tables of a study's shared side tables (``[settings]
    table_temperatures``) on an open pool, into the bearing cache its points read them from.

    One bearing per pad set names what to solve (the node grids cover every point's films
    and inlet temperature, ``Study.node_grids``); the pad sets' warm-started runs share the
    pool (:func:`thrustdyn.bearing.node_tables.solve_node_tables`).

    Parameters
    ----------
    study : Study
        The study (``node_grids`` set).
    pool : thrustdyn.processes.WorkerPool
        The open pool of the points.
    cache_dir : str, optional
        Bearing cache folder (None: the default one).
    progress : bool
        A progress bar.

    Returns
    -------
    list of dict
        The pool's reports of the runs (worker, start, end, CPU), for the run's schedule.
    """
    from thrustdyn.bearing.node_tables import pad_set_key, solve_node_tables
    from thrustdyn.bearing.parallel import parallel_scope
    from thrustdyn.studies.figures_of_merit import point_bearings

    named, wanted = [], set(study.node_grids)
    for i in range(study.n_points):
        if not wanted:
            break
        for bearing in point_bearings(study.cases[i]).values():
            sides = [(bearing.direct, bearing)] if bearing.identical_sides else [
                (bearing.direct, bearing.side_bearing("direct")),
                (bearing.reverse_geometry, bearing.side_bearing("reverse"))]
            keys = {pad_set_key(side, geometry) for geometry, side in sides} & wanted
            if keys:
                named.append(bearing)
                wanted -= keys
    with parallel_scope(pool) as scope:
        solve_node_tables(named, study.node_grids, workers=pool.n_workers, cache_dir=cache_dir,
                          progress=progress)
    return list(scope.reports)


# -- batches ----------------------------------------------------------------------------------
def make_batches(indices, groups, n_workers: int, batch_points: int | None = None
                 ) -> list[list[int]]:
    """Point indices packed into tasks, whole bearing groups together, the costliest first.

    Parameters
    ----------
    indices : sequence of int
        The points to compute.
    groups : sequence of str
        Every point's bearing group (``study_file.bearing_group`` of its case, indexed by point).
    n_workers : int
        Workers of the executor.
    batch_points : int, optional
        Largest task (default ceil(len(indices) / (16 · n_workers)): at least 16 tasks per
        worker when there are as many bearing groups, so the tail where one worker finishes
        its last task while the other idles stays short); a bearing group larger than that is
        one task.

    Returns
    -------
    list of list of int
        Tasks, those with the most bearing groups (distinct curves to compute), then the most
        points, first (longest processing time first: the best greedy balance on a pool that
        hands each free worker the next task); in the order of their first point otherwise.
    """
    indices = list(indices)
    if not indices:
        return []
    cap = batch_points or max(1, math.ceil(len(indices) / (16 * max(1, n_workers))))
    members_of: dict[str, list[int]] = {}
    for i in indices:
        members_of.setdefault(groups[i], []).append(i)
    batches: list[list[int]] = []
    sizes: list[int] = []  # bearing groups per batch
    current: list[int] = []
    count = 0
    for members in members_of.values():
        if current and len(current) + len(members) > cap:
            batches.append(current)
            sizes.append(count)
            current, count = [], 0
        current = current + members
        count += 1
        if len(current) >= cap:
            batches.append(current)
            sizes.append(count)
            current, count = [], 0
    if current:
        batches.append(current)
        sizes.append(count)
    order = sorted(range(len(batches)), key=lambda k: (-sizes[k], -len(batches[k]), k))
    return [batches[k] for k in order]


POINT_MODULES = (
    "thrustdyn.case", "thrustdyn.studies.figures_of_merit", "thrustdyn.studies.study_file",
    "thrustdyn.bearing", "thrustdyn.bearing.cache", "thrustdyn.solvers.continuation",
    "thrustdyn.solvers.linear", "thrustdyn.solvers.harmonic_balance", "thrustdyn.models.lateral",
    "thrustdyn.models.axial", "thrustdyn.models.axial.floating", "thrustdyn.case.axial",
    "thrustdyn.bearing.checks", "thrustdyn.bearing.pivot", "thrustdyn.progress",
    "thrustdyn.netcdf", "scipy.interpolate",
    # the pad solver (thrustdyn.pad imports it lazily): a forked Dask worker that imports it in
    # its first task hangs (measured: a study's shared side tables on a LocalCluster)
    "thrustdyn.pad.solver", "thrustdyn.pad.energy", "thrustdyn.pad.dynamics",
    "thrustdyn.pad.perturbation", "thrustdyn.pad.housing")
"""Modules a study point's computation imports (its bearing curves and side tables, the axial
model, its harmonic balance, the design checks): none of them imports xarray."""

DATASET_MODULES = ("xarray", "scipy.io")
"""Modules of tasks that make or write Datasets (the main job's, a sweep's, a sensitivity
map's points): a study point makes none (its client builds the study's Dataset)."""


def warm_imports(extra: tuple[str, ...] = (), datasets: bool = True) -> None:
    """Import, in this process, every module a point's computation needs, and ``extra``.

    Called before a pool of forked workers starts (local processes, the LocalCluster's
    workers), so that they inherit the modules instead of each importing them on its first
    task (about 1.5 s of CPU per worker); the serial run would import them anyway.

    Every object alive by then (the modules' functions, classes and tables, which live as
    long as the process) is moved into the collector's permanent generation
    (:func:`gc.freeze`, as the command line does after its start-up, ``cli/startup.py``), so
    no later full collection walks them again, here or in a forked worker: a LocalCluster's
    scheduler and nannies in this process allocate enough for a few full collections during
    a run, 0.3 s of CPU on the 16-point grid otherwise (measured by the collector's
    callbacks), and a forked worker's collections would also copy the inherited pages.

    Parameters
    ----------
    extra : tuple of str, optional
        More modules the caller's tasks use (e.g. the main job's,
        ``studies.rig.simulation.TASK_MODULES``).
    datasets : bool, optional
        Also the modules of tasks that make Datasets (:data:`DATASET_MODULES`, and Dask's
        ``dask.base`` where Dask is installed, unless xarray's Dask probe is deferred here:
        ``netcdf.defer_dask_probe``, as in the main job). A study's points make none: without
        them (``False``) the study's client imports xarray while its first tasks run, not
        before them (0.3-0.5 s of CPU off the serial start-up).
    """
    import gc
    import importlib

    from thrustdyn.netcdf import dask_probe_deferred
    from thrustdyn.processes import write_lock_name

    with collection_paused():
        for name in POINT_MODULES + (DATASET_MODULES if datasets else ()) + tuple(extra):
            importlib.import_module(name)
        if datasets and not dask_probe_deferred():
            try:  # xarray asks dask whether an array is a Dask one (imports it if it can)
                importlib.import_module("dask.base")
            except ImportError:
                pass
        write_lock_name()
    gc.freeze()


class StudyPoint:
    """What a worker computes for one point of a study (the point engine's ``evaluate``).

    Parameters
    ----------
    settings : dict
        The study's [settings] (``StudySettings.model_dump()``).
    outputs : list of str
        Output names.
    cache_dir : str, optional
        Bearing cache folder (None: the default one).
    cases : thrustdyn.studies.study_file.StudyCases
        The study's cases: the base case a point's inputs are applied to (each worker builds
        its points' cases, so no list of every case is held or sent).
    node_grids : dict, optional
        The study's shared side tables (``Study.node_grids``), or None.
    """

    def __init__(self, settings: dict, outputs: list[str], cache_dir: str | None = None, *,
                 cases, node_grids: dict | None = None):
        self.settings, self.outputs, self.cache_dir = settings, list(outputs), cache_dir
        self.base, self.source = cases.base, cases.source
        self.node_grids = node_grids

    def __call__(self, point: dict, shared: dict) -> dict:
        """The record of one point.

        Parameters
        ----------
        point : dict
            ``index``, ``key`` and ``inputs`` (dotted field -> value).
        shared : dict
            Common to the points of one task: the bearing curves they share (memo).

        Returns
        -------
        dict
            ``key``, ``worker`` (HOST:PID), ``inputs``, ``outputs``, ``errors``, ``warnings``
            (the point's design checks, ``PointModels.design_checks``), ``seconds`` and
            ``cpu_s`` (wall and CPU of the point [s]).
        """
        from thrustdyn.processes import worker_name
        from thrustdyn.studies.figures_of_merit import PointModels, compute_outputs
        from thrustdyn.studies.study_file import StudySettings, point_case

        spec = shared.get("settings")
        if spec is None:
            spec = shared["settings"] = StudySettings.model_validate(self.settings)
        memo = shared.setdefault("memo", {})
        t0, c0 = time.perf_counter(), time.process_time()
        case = point_case(self.base, point["inputs"], point["index"], self.source)
        models = PointModels(case, spec, memo, self.cache_dir, self.node_grids)
        values, errors = compute_outputs(models, self.outputs)
        return {"key": point["key"], "worker": worker_name(), "inputs": point["inputs"],
                "outputs": values, "errors": errors, "warnings": models.design_checks(),
                "seconds": time.perf_counter() - t0, "cpu_s": time.process_time() - c0}


@dataclass(frozen=True)
class RunSummary:
    """What a run did.

    Parameters
    ----------
    records : list of dict
        Every point's record, in point order.
    computed, reused : int
        Points computed now / read back from the store.
    tasks : int
        Tasks submitted (resubmissions after a lost worker not counted).
    runner : str
        Description of the pool.
    write_locks : tuple of str
        Lock types xarray gave the tasks (never a distributed Lock).
    seconds : float
        Wall time of the run [s].
    schedule : dict
        :func:`thrustdyn.studies.point_engine.schedule_summary` of the tasks (empty: nothing
        computed), with ``parent_cpu_s`` (CPU of this process during the run, the client's
        share: records, scheduler and nanny threads of a LocalCluster) and ``restarts``
        (pools replaced after a lost worker).
    """

    records: list
    computed: int
    reused: int
    tasks: int
    runner: str
    write_locks: tuple
    seconds: float
    schedule: dict = field(default_factory=dict)


def run_points(study, store: str | Path, *, dask: str | None = None,
               workers: int | None = None, cache_dir: str | None = None,
               progress: bool = False, only: list[int] | None = None,
               pool=None, tail=None) -> RunSummary:
    """Compute every point of a study the store lacks and return all records.

    A worker lost mid-study costs only the points of its task in flight: the records of the
    returned tasks are in the store; Dask resubmits the lost task to another worker; a pool of
    local processes broken by a dead child is replaced and its unfinished tasks resubmitted
    (a broken pool also ends the other workers' tasks in flight; at most
    :data:`thrustdyn.processes.MAX_POOL_RESTARTS` times, then WorkerLostError).

    Parameters
    ----------
    study : Study
        The study (:func:`thrustdyn.studies.study_file.load_study`).
    store : str or Path
        Folder of the records (resumable).
    dask : str, optional
        'local:N' or a scheduler address (:func:`thrustdyn.processes.open_pool`).
    workers : int, optional
        Local processes (None: the CPUs; 1: serial; never more than the tasks to run).
    cache_dir : str, optional
        Bearing cache folder of the workers (None: their default).
    progress : bool
        A progress bar on stderr.
    only : list of int, optional
        Compute only these points (the others must be in the store to be returned).
    pool : thrustdyn.processes.WorkerPool, optional
        An open pool to run on (dask and workers ignored; not closed).
    tail : callable, optional
        Work this process needs after the run, started in a thread as soon as the pool's
        workers run, beside the tasks (:func:`thrustdyn.studies.point_engine.evaluate_points`).

    Returns
    -------
    RunSummary

    Raises
    ------
    thrustdyn.processes.WorkerLostError
        Workers died on the same tasks again and again (local processes: more than
        MAX_POOL_RESTARTS broken pools; Dask: a task that killed
        ``distributed.scheduler.allowed-failures`` workers).
    """
    from thrustdyn.studies.point_engine import JSON_RECORDS, PointStore, evaluate_points

    outputs = list(study.spec.outputs)
    keys, groups = study.keys, study.groups
    payloads = [{"index": i, "key": keys[i], "inputs": study.inputs[i]}
                for i in range(study.n_points)]

    def batches(indices, n_workers):
        return make_batches(indices, groups, n_workers, study.spec.settings.batch_points)

    def complete(record):
        done = set(record.get("outputs", ())) | set(record.get("errors", ()))
        return all(name in done for name in outputs)

    def solve_shared_tables(pool):  # solved once on the pool, before the points
        return shared_tables(study, pool, cache_dir, progress)

    run = evaluate_points(
        StudyPoint(study.spec.settings.model_dump(), outputs, cache_dir, cases=study.cases,
                   node_grids=study.node_grids),
        payloads, keys,
        PointStore(store, JSON_RECORDS, "study record"), workers=workers, dask=dask,
        pool=pool, warm=functools.partial(warm_imports, datasets=False), batches=batches,
        accept=complete, only=only,
        progress=progress, description=study.name, tail=tail,
        prepare=solve_shared_tables if study.node_grids else None)
    records = [{**r, "index": i, "inputs": study.inputs[i]}
               for i, r in enumerate(run.values) if r is not None]
    missing = [i for i, r in enumerate(run.values) if r is None]
    if missing and only is None:  # pragma: no cover - every task returned or raised
        raise InputError("study", study.name, f"points {missing[:5]} were not computed")
    return RunSummary(records, run.computed, run.reused, run.tasks, run.runner,
                      run.write_locks, run.seconds, run.schedule)
