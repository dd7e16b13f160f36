"""The one point engine: evaluate independent points into a resumable store of verified
records, on the one pool path (:mod:`thrustdyn.processes`).

Used by the sweeps (``studies/sweep.py``: the waterfalls, the rig's transient stage) and the
studies (``studies/execution.py``: ``thrustdyn study``).

- **Store.** One file per finished point, ``<key>.<suffix>`` in a folder
  (:class:`PointStore`), the key a hash of the point's inputs given by the front end. A record
  carries that key and a checksum of its content: a JSON record (:data:`JSON_RECORDS`, a
  dictionary) or a NetCDF file (:data:`NETCDF_RECORDS`, an xarray Dataset, checksum and key
  by :func:`thrustdyn.netcdf.save_dataset`). Records are written by this process (the client)
  atomically (temporary file, then rename) as each task returns, so an interrupted run loses
  only the points in flight.
- **Never trusted, never fatal.** A record that fails to read, its checksum or its key is set
  aside (``<name>.bad``) with one StoreWarning line and its point recomputed; a verified record
  the front end cannot use (``accept``: e.g. it lacks an output asked now) is recomputed and
  replaced.
- **Tasks.** The points to compute are packed into tasks (one point each, or the front end's
  batches: points sharing expensive inputs together) and run on a pool
  (:func:`thrustdyn.processes.open_pool`: serial, local processes, a Dask cluster; or the
  caller's). In the worker, the engine calls the point hook (:data:`POINT_HOOK_ENV`) and then
  ``evaluate(payload, shared)`` for every point of the task, ``shared`` a dictionary that lives
  for the task (a memo of what its points share). A lost worker costs its task in flight
  (the pool replaces a broken local pool, Dask resubmits); :class:`thrustdyn.processes.
  WorkerLostError` says what was kept.
- **Progress.** A bar over all points (the reused ones counted from the start), one line
  saying how many stored points were reused, a Ctrl-C note "kept N finished points of M in
  STORE", and the schedule of the tasks (:func:`schedule_summary`).
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

from thrustdyn.errors import InputError, warn_store
from thrustdyn.netcdf import StoredResultError, set_aside
from thrustdyn.processes import WorkerLostError, WorkerPool, open_pool, resolve_workers

POINT_HOOK_ENV = "THRUSTDYN_POINT_HOOK"
"""Environment variable naming a callable ``module:function`` (importable where the points
run) that the engine calls as ``function(index=i, key=k)`` just before it evaluates point i
(key k) of any run, in the process that evaluates it (a worker, or this process when serial).
A plug-in point for instrumentation and fault injection: the tests kill a real worker with it
(``tests/support/faults.py``). Unset or empty: nothing is called. A value that does not name
an importable callable is an InputError at the first point."""


# -- records ----------------------------------------------------------------------------------
def _json_checksum(record: dict) -> str:
    # "warnings" (a study point's design checks) is checked when the record has it (older
    # records do not)
    body = {k: record[k] for k in ("key", "inputs", "outputs", "errors", "warnings")
            if k in record or k != "warnings"}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


class JsonRecordFormat:
    """Records as JSON files: a dictionary with ``key``, ``inputs``, ``outputs``, ``errors``
    (and ``warnings``) under a SHA-256 ``checksum`` of those; other fields (timings, worker)
    are kept but not checked."""

    suffix = ".json"

    def write(self, path: Path, key: str, record: dict) -> None:
        """Write a record atomically (temporary file, then rename).

        Parameters
        ----------
        path : Path
            The file.
        key : str
            The point's key (stored as ``key``).
        record : dict
            The record (``inputs``, ``outputs``, ``errors``, ...).
        """
        record = {**record, "key": key}
        record["checksum"] = _json_checksum(record)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            tmp.write_text(json.dumps(record, sort_keys=True, allow_nan=True))
            tmp.replace(path)
        finally:
            tmp.unlink(missing_ok=True)

    def read(self, path: Path, key: str) -> dict:
        """The verified record of a file.

        Parameters
        ----------
        path : Path
            The file (it exists).
        key : str
            The key it must answer.

        Returns
        -------
        dict

        Raises
        ------
        StoredResultError
            Unreadable, not a record, another key, or a failed checksum.
        """
        try:
            record = json.loads(path.read_text())
        except (OSError, ValueError) as error:
            raise StoredResultError(path, f"not a readable JSON record ({type(error).__name__})") \
                from None
        if not isinstance(record, dict):
            raise StoredResultError(path, "not a record")
        if record.get("key") != key:
            raise StoredResultError(path, "answers other inputs (input key differs)")
        try:
            ok = record.get("checksum") == _json_checksum(record)
        except (KeyError, TypeError, ValueError):
            ok = False
        if not ok:
            raise StoredResultError(path, "its data fail their checksum (changed or corrupted)")
        return record


class NetcdfRecordFormat:
    """Records as NetCDF files (an xarray Dataset), written by
    :func:`thrustdyn.netcdf.save_dataset` with the key and the checksum of the data, read by
    :func:`thrustdyn.netcdf.load_verified`."""

    suffix = ".nc"

    def write(self, path: Path, key: str, ds) -> None:
        """Write a Dataset atomically with its key and data checksum.

        Parameters
        ----------
        path : Path
            The file.
        key : str
            The point's key.
        ds : xarray.Dataset
            The point's result.
        """
        from thrustdyn.netcdf import save_dataset

        save_dataset(ds, path, input_key=key)

    def read(self, path: Path, key: str):
        """The verified Dataset of a file.

        Parameters
        ----------
        path : Path
            The file (it exists).
        key : str
            The key it must answer.

        Returns
        -------
        xarray.Dataset

        Raises
        ------
        StoredResultError
            Unreadable, no or a failed checksum, or another key.
        """
        from thrustdyn.netcdf import CHECKSUM_ATTR, KEY_ATTR, load_verified

        ds = load_verified(path, key)
        # what the store added to verify it is not part of the result: a point read back has
        # the attributes of the point as computed (a resumed stage gains none)
        ds.attrs = {k: v for k, v in ds.attrs.items() if k not in (CHECKSUM_ATTR, KEY_ATTR)}
        return ds


JSON_RECORDS = JsonRecordFormat()
"""Records as checksummed JSON dictionaries (the studies)."""
NETCDF_RECORDS = NetcdfRecordFormat()
"""Records as checksummed NetCDF Datasets (the sweeps and waterfalls)."""


class PointStore:
    """One verified record per finished point under a folder.

    Parameters
    ----------
    folder : str or Path
        The store folder (created by the first :meth:`save`).
    record_format : JsonRecordFormat or NetcdfRecordFormat
        How a record is written and verified (``suffix``, ``write(path, key, value)``,
        ``read(path, key)`` raising StoredResultError).
    label : str
        What the store holds, in the set-aside warning ("sweep point", "study record").
    """

    def __init__(self, folder: str | Path, record_format=JSON_RECORDS, label: str = "point"):
        self.folder = Path(folder)  # made by the first save: a refused run leaves no folder
        self.format = record_format
        self.label = label

    def path(self, key: str) -> Path:
        """File of a key.

        Parameters
        ----------
        key : str

        Returns
        -------
        Path
            ``folder / (key + suffix)``.
        """
        return self.folder / f"{key}{self.format.suffix}"

    def load(self, key: str):
        """The verified record of a key, or None (no record, or a bad one: set aside with a
        StoreWarning).

        Parameters
        ----------
        key : str

        Returns
        -------
        Any or None
            The record (a dict or a Dataset, by the format).
        """
        path = self.path(key)
        if not path.exists():
            return None
        try:
            return self.format.read(path, key)
        except StoredResultError as error:
            set_aside(path)
            warn_store(f"{self.label} {error}: set aside, recomputing")
            raise _SetAside from None

    def remove_stale_temporaries(self) -> list[Path]:
        """Delete the temporary files (``.<record>.<pid>.tmp``) that writers which no longer
        run left in the folder (a process killed mid-write cannot remove its own).

        Returns
        -------
        list of Path
            The files removed.
        """
        removed = []
        if not self.folder.is_dir():
            return removed
        for tmp in self.folder.glob(".*.tmp"):
            pid = tmp.name.rsplit(".", 2)[-2]
            if pid.isdigit() and not _process_alive(int(pid)):
                tmp.unlink(missing_ok=True)
                removed.append(tmp)
        return removed

    def save(self, key: str, value) -> Path:
        """Write the record of a key atomically.

        Parameters
        ----------
        key : str
        value : Any
            The record (by the format).

        Returns
        -------
        Path
        """
        path = self.path(key)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.format.write(path, key, value)
        return path


def _process_alive(pid: int) -> bool:
    """Whether a process of this id runs (signal 0 probes it; another user's counts)."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class _SetAside(Exception):
    """A bad record was set aside (internal to :func:`evaluate_points`)."""


# -- the point hook ---------------------------------------------------------------------------
_HOOKS: dict[str, Callable] = {}


def point_hook() -> Callable | None:
    """The callable named by :data:`POINT_HOOK_ENV`, or None when unset.

    Returns
    -------
    callable or None

    Raises
    ------
    InputError
        (field THRUSTDYN_POINT_HOOK) for a value that is not ``module:function`` of an
        importable callable.
    """
    spec = os.environ.get(POINT_HOOK_ENV, "").strip()
    if not spec:
        return None
    if spec not in _HOOKS:
        module, _, name = spec.partition(":")
        try:
            hook = getattr(importlib.import_module(module), name) if module and name else None
        except (ImportError, AttributeError):
            hook = None
        if not callable(hook):
            raise InputError(POINT_HOOK_ENV, spec, "give module:function of an importable "
                                                   "callable")
        _HOOKS[spec] = hook
    return _HOOKS[spec]


class _Task:
    """The worker side of a task: the hook and ``evaluate(payload, shared)`` for each of its
    points ((index, key, payload) triples); returns the values in that order."""

    def __init__(self, evaluate: Callable[[Any, dict], Any]):
        self.evaluate = evaluate

    def __call__(self, points: list[tuple[int, str, Any]]) -> list:
        hook = point_hook()
        shared: dict = {}
        values = []
        for index, key, payload in points:
            if hook is not None:
                hook(index=index, key=key)
            values.append(self.evaluate(payload, shared))
        return values


# -- the run ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class PointRun:
    """What a run of :func:`evaluate_points` did.

    Attributes
    ----------
    values : list
        Every point's record in point order (None for a point neither stored nor computed:
        only with ``only``).
    computed : int
        Points computed by this run.
    reused : int
        Points read back from the store.
    set_aside : int
        Bad records set aside (and recomputed, unless excluded by ``only``).
    tasks : int
        Tasks submitted (resubmissions after a lost worker not counted).
    runner : str
        Description of the pool ("nothing to compute" when no task ran).
    write_locks : tuple of str
        Lock types xarray gave the tasks (never a distributed Lock).
    seconds : float
        Wall time of the run [s].
    schedule : dict
        :func:`schedule_summary` of the tasks (empty: nothing computed), with
        ``parent_cpu_s`` (CPU of this process during the run), ``restarts`` (local pools
        replaced after a lost worker), ``client_cpu_at_start_s``,
        ``client_cpu_at_last_result_s`` and ``client_cpu_at_end_s`` (this process's CPU since
        it started, at the first submission, at the last result and once the tail is done
        [s]: its start-up before the tasks, its share beside them, and what its tail took
        after the last result, serial).
    store : Path
        The store folder.
    """

    values: list
    computed: int
    reused: int
    set_aside: int
    tasks: int
    runner: str
    write_locks: tuple
    seconds: float
    schedule: dict = field(default_factory=dict)
    store: Path | None = None


class _TailRun:
    """A run's ``tail`` callable, started at most once in a daemon thread."""

    def __init__(self, tail: Callable[[], None] | None):
        self.tail, self.thread = tail, None

    def _call(self) -> None:
        try:
            self.tail()
        except Exception:  # noqa: BLE001 - redone (and raised) where its work is needed
            pass

    def start(self) -> None:
        """Start the tail in a thread (once; nothing without a tail)."""
        if self.tail is not None and self.thread is None:
            import threading

            self.thread = threading.Thread(target=self._call, name="thrustdyn-tail",
                                           daemon=True)
            self.thread.start()

    def join(self) -> None:
        """Wait for the tail when it was started."""
        if self.thread is not None:
            self.thread.join()


def _drop_hook(pool: WorkerPool, hook: Callable) -> None:
    """Take a hook off a pool's ``running_hooks`` if no run called it (a caller's pool)."""
    if hook in pool.running_hooks:
        pool.running_hooks.remove(hook)


def one_point_per_task(indices: Sequence[int], n_workers: int) -> list[list[int]]:
    """The default packing: every point its own task.

    Parameters
    ----------
    indices : sequence of int
        The points to compute.
    n_workers : int
        Workers of the pool (unused).

    Returns
    -------
    list of list of int
    """
    return [[i] for i in indices]


def evaluate_points(
    evaluate: Callable[[Any, dict], Any],
    payloads: Sequence[Any],
    keys: Sequence[str],
    store: PointStore,
    *,
    workers: int | None = 1,
    dask: str | None = None,
    pool: WorkerPool | None = None,
    warm: Callable[[], None] | None = None,
    batches: Callable[[Sequence[int], int], list[list[int]]] = one_point_per_task,
    accept: Callable[[Any], bool] | None = None,
    only: Sequence[int] | None = None,
    progress: bool = False,
    description: str = "points",
    log: Callable[[str], None] | None = None,
    tail: Callable[[], None] | None = None,
    prepare: Callable[[WorkerPool], list] | None = None,
) -> PointRun:
    """Every point's record: read back from the store when it verifies, else computed by
    ``evaluate(payloads[i], shared)`` on a pool and stored under ``keys[i]``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(payload, shared) -> record`` (a dict for JSON records, a Dataset for
        NetCDF ones); picklable unless the pool is serial. ``shared`` is a dictionary common
        to the points of one task.
    payloads : sequence
        What each point needs (sent to the worker).
    keys : sequence of str
        Each point's key (a hash of its inputs; distinct points, distinct keys).
    store : PointStore
        Where the records are.
    workers : int or None, optional
        Local processes (None: the CPUs; 1: serial; never more than the tasks to run).
    dask : str, optional
        'local:N' or a scheduler address (:func:`thrustdyn.processes.open_pool`; a
        LocalCluster starts at the first task, which runs meanwhile on a local process:
        ``early_start``).
    pool : WorkerPool, optional
        An open pool to use (workers and dask ignored; not closed).
    warm : callable, optional
        Called before the tasks: before forked workers start
        (:func:`thrustdyn.processes.open_pool`), and on a serial pool (this process) before
        its first task, so that on every pool the tasks' CPU is their own work (the imports
        ``warm`` makes are the run's start-up, not its first task's).
    batches : callable, optional
        ``batches(indices, n_workers)``: the points to compute packed into tasks (default one
        point per task).
    accept : callable, optional
        ``accept(record) -> bool``: whether a verified stored record can be used (else it is
        recomputed and replaced).
    only : sequence of int, optional
        Compute only these points (the others are returned only when stored).
    progress : bool, optional
        Progress bar on stderr.
    description : str, optional
        Label of the bar, the reuse line and the errors.
    log : callable, optional
        Receives the line saying how many stored points were reused (and set aside); None:
        stderr when ``progress``, else nothing.
    tail : callable, optional
        ``tail()``: work this process needs after the run (e.g. importing the modules of its
        figures), started once in a thread of this process as soon as the pool's workers run
        (its first submission, ``prepare``'s or the points': ``WorkerPool.running_hooks``,
        never while a worker forks), so that it shares the cores with the tasks rather than
        running after the last one, one core idle (started when fewer tasks remained than
        workers, it still ran 0.3-0.9 s past the last result: its imports of xarray,
        matplotlib and scipy.stats take 0.5-0.8 s of CPU); the run waits for it before
        returning. Not called on a serial pool (no idle core) or when nothing is computed; an
        exception in it is dropped (the work is redone, and fails, where it is needed).
    prepare : callable, optional
        ``prepare(pool) -> reports``: work the points share, run on the open pool before
        their tasks when something is computed (e.g. a study's shared side tables); the pool's
        reports of its tasks it returns join the schedule (``points`` 0).

    Returns
    -------
    PointRun

    Raises
    ------
    WorkerLostError
        Workers kept dying on the tasks (with the points kept and the store).
    KeyboardInterrupt
        With a note "kept N finished points of M in STORE".
    """
    from thrustdyn.progress import bar as progress_bar
    from thrustdyn.progress import message as progress_message

    start, cpu_start = time.perf_counter(), time.process_time()
    keys = list(keys)
    n = len(keys)
    values: dict[int, Any] = {}
    n_bad = 0
    store.remove_stale_temporaries()
    for i, key in enumerate(keys):
        try:
            found = store.load(key)
        except _SetAside:
            n_bad += 1
            continue
        if found is not None and (accept is None or accept(found)):
            values[i] = found
    reused = len(values)
    if log is None and progress:
        log = progress_message
    if log is not None and (reused or n_bad):
        log(f"{description}: reused {reused} of {n} stored points from {store.folder}"
            + (f" ({n_bad} set aside)" if n_bad else ""))
    wanted = None if only is None else set(only)
    todo = [i for i in range(n) if i not in values and (wanted is None or i in wanted)]
    runner, n_tasks, locks, schedule = "nothing to compute", 0, set(), {}
    if todo:
        timings: list[dict] = []
        tasks, n_local = None, None
        if pool is None and dask is None:  # never more local processes than tasks
            try:
                n_local = resolve_workers(workers, len(todo))
            except InputError:
                n_local = 1  # open_pool refuses it, naming --workers
            tasks = batches(todo, n_local)
        with contextlib.ExitStack() as stack:
            if pool is None:
                pool = stack.enter_context(open_pool(
                    workers, dask, n_tasks=len(todo) if tasks is None else len(tasks),
                    warm=warm, scratch_dir=store.folder, early_start=True))
            runner = pool.description
            restarts0 = pool.restarts
            if pool.kind == "serial" and warm is not None:
                # the tasks' own work only, as on forked workers (which inherit what ``warm``
                # imported): the serial run's first task does not pay the imports
                warm()
            if tasks is None or pool.n_workers != n_local:
                tasks = batches(todo, pool.n_workers)
            n_tasks = len(tasks)
            bar = stack.enter_context(contextlib.closing(
                progress_bar(n, description, progress, initial=reused)))
            tail_run = _TailRun(tail if pool.n_workers > 1 else None)
            if tail_run.tail is not None:  # once the workers run (prepare's or the points')
                pool.running_hooks.append(tail_run.start)
                stack.callback(_drop_hook, pool, tail_run.start)

            def keep(t, results, report):
                for i, value in zip(tasks[t], results):
                    store.save(keys[i], value)
                    values[i] = value
                    bar.update(1)
                locks.add(report["write_lock"])
                timings.append({**report, "points": len(tasks[t])})

            epoch0, client_cpu0 = time.time(), time.process_time()
            prepared = [] if prepare is None else [{**report, "points": 0}
                                                    for report in prepare(pool) or ()]
            try:
                pool.run(_Task(evaluate), [[(i, keys[i], payloads[i]) for i in b] for b in tasks],
                         keep)
            except KeyboardInterrupt as interrupt:
                interrupt.add_note(f"kept {len(values)} finished points of {n} in {store.folder}")
                raise
            except WorkerLostError as error:
                raise WorkerLostError(error.reason, len(values), n, str(store.folder),
                                      description) from None
            end, client_cpu_last = time.time(), time.process_time()
            tail_run.join()
            schedule = schedule_summary(prepared + timings, pool.n_workers, epoch0, end)
            schedule["restarts"] = pool.restarts - restarts0
            # this process's CPU since it started, at the first submission, at the last result
            # and after the tail: what it spent before the tasks (start-up, imports, pool),
            # beside them, and on the tail once no task was left (serial)
            schedule["client_cpu_at_start_s"] = client_cpu0
            schedule["client_cpu_at_last_result_s"] = client_cpu_last
            schedule["client_cpu_at_end_s"] = time.process_time()
    schedule["parent_cpu_s"] = time.process_time() - cpu_start
    return PointRun([values.get(i) for i in range(n)], len(values) - reused, reused, n_bad,
                    n_tasks, runner, tuple(sorted(locks)), time.perf_counter() - start,
                    schedule, store.folder)


def schedule_summary(tasks: list[dict], n_workers: int, start: float, end: float) -> dict:
    """Where a run's time went: per-worker busy and idle time, the critical path, and the
    speed-up its tasks allow.

    Parameters
    ----------
    tasks : list of dict
        Per task: ``worker``, ``started``, ``finished`` (epoch [s]), ``seconds`` (wall),
        ``cpu_s`` (process CPU) and ``thread_cpu_s`` (CPU of its thread) of the task,
        ``process_cpu_s`` (its worker's CPU at the task's end), ``points`` (the pool's task
        reports, :meth:`thrustdyn.processes.WorkerPool.run`).
    n_workers : int
        Workers of the pool.
    start, end : float
        Epoch seconds of the run's first submission and of its last result.

    Returns
    -------
    dict
        ``wall_s`` (end − start), ``task_cpu_s`` and ``task_wall_s`` (sums over tasks),
        ``longest_task_cpu_s``, ``ideal_speedup`` (``task_cpu_s`` over the makespan of the
        tasks' CPU seconds replayed greedily in the given order on ``n_workers`` workers,
        each free worker taking the next task: what the schedule allows on idle cores, no
        overhead), ``critical_path_s`` (largest over workers of its first task's start − start
        plus its busy time: the achieved schedule's longest chain; ``wall_s`` minus it is the
        client's funnel and the gaps between tasks), and ``workers``: per worker ``tasks``,
        ``points``, ``busy_s``, ``cpu_s``, ``thread_cpu_s`` (the tasks' own thread; ``cpu_s``
        minus it: the worker's other threads during the tasks), ``idle_s`` (wall_s − busy_s),
        ``startup_s`` (start to its first task) and ``warmup_cpu_s`` (its process CPU not
        inside a task: imports, Dask's own threads).
    """
    per: dict[str, dict] = {}
    for t in tasks:
        w = per.setdefault(t["worker"], {"tasks": 0, "points": 0, "busy_s": 0.0, "cpu_s": 0.0,
                                         "first": t["started"], "process_cpu_s": 0.0,
                                         "thread_cpu_s": 0.0})
        w["tasks"] += 1
        w["thread_cpu_s"] += t.get("thread_cpu_s", t["cpu_s"])
        w["points"] += t["points"]
        w["busy_s"] += t["seconds"]
        w["cpu_s"] += t["cpu_s"]
        w["first"] = min(w["first"], t["started"])
        w["process_cpu_s"] = max(w["process_cpu_s"], t["process_cpu_s"])
    wall = max(end - start, 0.0)
    workers = {name: {"tasks": w["tasks"], "points": w["points"], "busy_s": w["busy_s"],
                      "cpu_s": w["cpu_s"], "thread_cpu_s": w["thread_cpu_s"],
                      "idle_s": max(wall - w["busy_s"], 0.0),
                      "startup_s": max(w["first"] - start, 0.0),
                      "warmup_cpu_s": max(w["process_cpu_s"] - w["cpu_s"], 0.0)}
               for name, w in per.items()}
    cpu = [t["cpu_s"] for t in tasks]
    free_at = [0.0] * max(1, n_workers)
    for c in cpu:
        k = free_at.index(min(free_at))
        free_at[k] += c
    makespan = max(free_at)
    return {"wall_s": wall, "task_cpu_s": float(sum(cpu)),
            "task_wall_s": float(sum(t["seconds"] for t in tasks)),
            "longest_task_cpu_s": max(cpu, default=0.0),
            "ideal_speedup": float(sum(cpu) / makespan) if makespan > 0 else 1.0,
            "critical_path_s": max((w["startup_s"] + w["busy_s"] for w in workers.values()),
                                   default=0.0),
            "workers": workers}
