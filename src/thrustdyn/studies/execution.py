"""Running a study's points: batches, executors (serial, local processes, Dask) and the
resumable store of one record per point.

- **Records.** ``DIR/points/<key>.json``, one per finished point: its inputs, the outputs, the
  errors of outputs that failed, a SHA-256 checksum of those and the seconds it took. The key
  is a hash of the point's whole case (validated), the settings that change a result and the
  code fingerprint (``thrustdyn.fingerprint.code_fingerprint``), so a changed input or code
  never reuses a stale record. Records are written by the process that runs the study (the
  client), atomically (temporary file, then rename), as each task returns: an interrupted run
  loses only the points in flight; a record that does not check (truncated, edited) is
  recomputed. Workers return small dictionaries of numbers; they write only the bearing
  cache (``$THRUSTDYN_CACHE_DIR`` of their machine).
- **Batches.** Points whose bearings have the same inputs (the fields that reach the bearing
  curves: oil, speed, inlet temperature, [[bearings]], [pad_solver], [chain] pivots) are one
  group and go to the same task, which computes the curves they share once (an in-task memo
  over the disk cache). Groups are packed into tasks of at most ``batch_points`` points (default
  ceil(points / (4 · workers))), so tasks are coarse enough to beat the executor's overhead and
  small enough to balance the load and to lose little with a lost worker (Dask resubmits the
  task of a worker that died; only its points are recomputed).
- **No Dask lock.** Inside a Dask worker, xarray takes a distributed lock (a scheduler round
  trip) for each NetCDF write as soon as a client is reachable; a task therefore runs under
  ``dask.config.set(scheduler="synchronous")``, so the bearing cache's writes take a local
  lock, and reports the lock type it got (``write_lock`` of the task result, checked by the
  tests).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import hashlib
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

from thrustdyn.errors import InputError

RECORD_VERSION = 1


# -- keys and records -------------------------------------------------------------------------
def point_settings(settings) -> dict:
    """The settings that change a point's result (the batch size does not).

    Parameters
    ----------
    settings : StudySettings
        The study's settings.

    Returns
    -------
    dict
        ``settings.model_dump()`` without ``batch_points``.
    """
    return settings.model_dump(exclude={"batch_points"})


def record_key(case, settings) -> str:
    """Key of a point: hash of its case, the result-changing settings and the code.

    Parameters
    ----------
    case : Case
        The point's validated case.
    settings : StudySettings
        The study's [settings].

    Returns
    -------
    str
        24 hex digits of SHA-256.
    """
    from thrustdyn.bearing.cache import canonical
    from thrustdyn.fingerprint import code_fingerprint

    payload = {"case": canonical(case), "settings": canonical(point_settings(settings)),
               "code": code_fingerprint(), "version": RECORD_VERSION}
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _checksum(record: dict) -> str:
    # "warnings" (the point's design checks) is checked when the record has it (older
    # records do not)
    body = {k: record[k] for k in ("key", "inputs", "outputs", "errors", "warnings")
            if k in record or k != "warnings"}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


class RecordStore:
    """One JSON record per finished point under a folder.

    Parameters
    ----------
    folder : str or Path
        The store folder (created).
    """

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        """File of a key."""
        return self.folder / f"{key}.json"

    def get(self, key: str, outputs) -> dict | None:
        """The record of a key if it exists, checks, and has every requested output (computed
        or failed); else None."""
        path = self.path(key)
        try:
            record = json.loads(path.read_text())
        except (OSError, ValueError):
            return None
        if not isinstance(record, dict) or record.get("key") != key:
            return None
        try:
            if record.get("checksum") != _checksum(record):
                return None
        except KeyError:
            return None
        done = set(record["outputs"]) | set(record["errors"])
        return record if all(name in done for name in outputs) else None

    def put(self, record: dict) -> Path:
        """Write a record atomically; returns its path."""
        record = {**record, "checksum": _checksum(record)}
        path = self.path(record["key"])
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(record, sort_keys=True, allow_nan=True))
        tmp.replace(path)
        return path


# -- batches ----------------------------------------------------------------------------------
def bearing_group(case) -> str:
    """Hash of the case fields that reach its bearing curves (points with equal ones share
    their curves).

    Parameters
    ----------
    case : Case
        A point's case (lubricant, speed, inlet temperature, bearings, pad solver, chain are
        hashed).

    Returns
    -------
    str
        The first 16 hex digits of the SHA-256 of their canonical JSON.
    """
    from thrustdyn.bearing.cache import canonical

    data = case.model_dump()
    inputs = {"lubricant": data["lubricant"],
              "speed_rpm": data["operating"]["speed_rpm"],
              "inlet_temperature_C": data["operating"]["inlet_temperature_C"],
              "bearings": data["bearings"], "pad_solver": data["pad_solver"],
              "chain": data["chain"]}
    text = json.dumps(canonical(inputs), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def make_batches(indices, cases, n_workers: int, batch_points: int | None = None) -> list[list[int]]:
    """Point indices packed into tasks, whole bearing groups together.

    Parameters
    ----------
    indices : sequence of int
        The points to compute.
    cases : sequence of Case
        Every point's case (indexed by point).
    n_workers : int
        Workers of the executor.
    batch_points : int, optional
        Largest task (default ceil(len(indices) / (4 · n_workers))); a bearing group larger
        than that is one task.

    Returns
    -------
    list of list of int
        Tasks, in the order of their first point.
    """
    indices = list(indices)
    if not indices:
        return []
    cap = batch_points or max(1, math.ceil(len(indices) / (4 * max(1, n_workers))))
    groups: dict[str, list[int]] = {}
    for i in indices:
        groups.setdefault(bearing_group(cases[i]), []).append(i)
    batches: list[list[int]] = []
    current: list[int] = []
    for members in groups.values():
        if current and len(current) + len(members) > cap:
            batches.append(current)
            current = []
        current = current + members
        if len(current) >= cap:
            batches.append(current)
            current = []
    if current:
        batches.append(current)
    return batches


def evaluate_batch(tasks: list[dict], settings: dict, outputs: list[str],
                   cache_dir: str | None = None) -> dict:
    """Compute the outputs of the points of one task (runs in a worker).

    Parameters
    ----------
    tasks : list of dict
        Per point: ``index``, ``key``, ``inputs`` (dotted field -> value) and ``case`` (the
        case's data, ``Case.model_dump()``).
    settings : dict
        The study's [settings] (``StudySettings.model_dump()``).
    outputs : list of str
        Output names.
    cache_dir : str, optional
        Bearing cache folder (None: the default one).

    Returns
    -------
    dict
        ``records`` (one per point: key, index, inputs, outputs, errors, warnings (the
        point's design checks, ``PointModels.design_checks``), seconds), ``pid``,
        ``write_lock`` (type name of the lock an xarray NetCDF write takes in this task) and
        ``seconds``.
    """
    from thrustdyn.case import parse_case
    from thrustdyn.studies.figures_of_merit import PointModels, compute_outputs
    from thrustdyn.studies.study_file import StudySettings

    start = time.perf_counter()
    spec = StudySettings.model_validate(settings)
    with _local_write_locks():
        lock = _write_lock_name()
        memo: dict = {}
        records = []
        for task in tasks:
            t0 = time.perf_counter()
            case = parse_case(task["case"], f"point {task['index']}")
            models = PointModels(case, spec, memo, cache_dir)
            values, errors = compute_outputs(models, outputs)
            records.append({"key": task["key"], "index": task["index"],
                            "inputs": task["inputs"], "outputs": values, "errors": errors,
                            "warnings": models.design_checks(),
                            "seconds": time.perf_counter() - t0})
    return {"records": records, "pid": os.getpid(), "write_lock": lock,
            "seconds": time.perf_counter() - start}


@contextlib.contextmanager
def _local_write_locks():
    try:
        import dask
    except ImportError:  # no Dask: xarray's locks are local
        yield
        return
    with dask.config.set(scheduler="synchronous"):
        yield


def _write_lock_name() -> str:
    try:
        from xarray.backends.locks import get_write_lock
    except ImportError:  # pragma: no cover
        return "unknown"
    kind = type(get_write_lock("thrustdyn-study-probe"))
    return f"{kind.__module__}.{kind.__qualname__}"


# -- executors --------------------------------------------------------------------------------
def parse_dask(value: str | None) -> tuple[str, Any] | None:
    """('local', N) for 'local:N', ('address', ADDRESS) for a scheduler address, None for None.

    Parameters
    ----------
    value : str or None
        The --dask option.

    Returns
    -------
    tuple or None
        ('local', N) or ('address', ADDRESS).

    Raises
    ------
    InputError
        Field ``--dask``: neither form, or N not an integer >= 1.
    """
    if value is None:
        return None
    text = str(value).strip()
    if text.startswith("local:"):
        try:
            n = int(text[6:])
        except ValueError:
            n = 0
        if n < 1:
            raise InputError("--dask", value, "local:N needs an integer N >= 1 (workers)")
        return ("local", n)
    if "://" in text and text.split("://", 1)[1]:
        return ("address", text)
    raise InputError("--dask", value, "give local:N or a scheduler address (tcp://HOST:PORT)")


@dataclass
class Runner:
    """An open executor: kind ('serial', 'processes', 'dask'), its worker count and the
    concurrent.futures-style executor (None: serial in this process).

    Attributes
    ----------
    kind : str
        'serial', 'processes' or 'dask'.
    n_workers : int
        Number of workers.
    executor : Any
        The executor (None: serial).
    description : str
        Human-readable description of the runner.
    """

    kind: str
    n_workers: int
    executor: Any = None
    description: str = ""


@contextlib.contextmanager
def open_runner(dask: str | None = None, workers: int | None = None,
                connect_timeout_s: float = 5.0) -> Iterator[Runner]:
    """The executor of a study, closed on exit.

    Parameters
    ----------
    dask : str, optional
        'local:N' (a ``distributed.LocalCluster`` of N single-threaded worker processes) or a
        scheduler address (connected with a timeout); None: local processes.
    workers : int, optional
        Local processes (None: the number of CPUs; 1: serial in this process).
    connect_timeout_s : float
        Timeout of the connection to a scheduler address [s].

    Yields
    ------
    Runner

    Raises
    ------
    InputError
        Field ``--dask``: a bad value, Dask not installed, or no scheduler reachable at the
        address; field ``--workers``: not >= 1.
    """
    mode = parse_dask(dask)
    if mode is None:
        n = (os.cpu_count() or 1) if workers is None else int(workers)
        if n < 1:
            raise InputError("--workers", workers, "must be >= 1")
        if n == 1:
            yield Runner("serial", 1, None, "serial")
            return
        with cf.ProcessPoolExecutor(max_workers=n) as pool:
            yield Runner("processes", n, pool, f"{n} local processes")
        return
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError("--dask", dask, "Dask is not installed (pip install 'thrustdyn[dask]')") \
            from None
    if mode[0] == "local":
        import dask as _dask

        # the workers' statistical profiler samples every task's stack (CPU a study does not
        # need); the nanny hands this config to the worker processes
        with _dask.config.set({"distributed.worker.profile.enabled": False}), LocalCluster(n_workers=mode[1], threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            yield Runner("dask", mode[1], client.get_executor(pure=False),
                         f"Dask LocalCluster, {mode[1]} workers")
        return
    try:
        client = Client(mode[1], timeout=f"{connect_timeout_s}s")
    except (OSError, TimeoutError, ValueError) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise InputError("--dask", dask, f"no Dask scheduler reachable ({reason})") from None
    try:
        n = max(1, sum(w.get("nthreads", 1) for w in
                       client.scheduler_info().get("workers", {}).values()))
        yield Runner("dask", n, client.get_executor(pure=False), f"Dask scheduler {mode[1]}")
    finally:
        client.close()


# -- the run ----------------------------------------------------------------------------------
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
        Tasks submitted.
    runner : str
        Description of the executor.
    write_locks : tuple of str
        Lock types xarray gave the tasks (never a distributed Lock).
    seconds : float
        Wall time of the run [s].
    """

    records: list
    computed: int
    reused: int
    tasks: int
    runner: str
    write_locks: tuple
    seconds: float


def run_points(study, store: str | Path, *, dask: str | None = None,
               workers: int | None = None, cache_dir: str | None = None,
               progress: bool = False, only: list[int] | None = None) -> RunSummary:
    """Compute every point of a study the store lacks and return all records.

    Parameters
    ----------
    study : Study
        The study (:func:`thrustdyn.studies.study_file.load_study`).
    store : str or Path
        Folder of the records (resumable).
    dask : str, optional
        See :func:`open_runner`.
    workers : int, optional
        Local processes (see :func:`open_runner`).
    cache_dir : str, optional
        Bearing cache folder of the workers (None: their default).
    progress : bool
        A progress bar on stderr.
    only : list of int, optional
        Compute only these points (the others must be in the store to be returned).

    Returns
    -------
    RunSummary
    """
    from thrustdyn.progress import bar as progress_bar

    start = time.perf_counter()
    records_store = RecordStore(store)
    outputs = list(study.spec.outputs)
    keys = [record_key(c, study.spec.settings) for c in study.cases]
    records: dict[int, dict] = {}
    for i, key in enumerate(keys):
        found = records_store.get(key, outputs)
        if found is not None:
            records[i] = {**found, "index": i, "inputs": study.inputs[i]}
    reused = len(records)
    todo = [i for i in range(study.n_points) if i not in records and (only is None or i in only)]
    settings = study.spec.settings.model_dump()
    locks: set[str] = set()
    n_tasks = 0

    def task_of(i):
        return {"index": i, "key": keys[i], "inputs": study.inputs[i],
                "case": study.cases[i].model_dump()}

    description = "nothing to compute"
    if todo:
        with open_runner(dask, workers) as runner:
            description = runner.description
            batches = make_batches(todo, study.cases, runner.n_workers,
                                   study.spec.settings.batch_points)
            n_tasks = len(batches)
            bar = progress_bar(study.n_points, study.name, progress, initial=reused)
            try:
                if runner.executor is None:
                    results = (evaluate_batch([task_of(i) for i in b], settings, outputs,
                                              cache_dir) for b in batches)
                    for result in results:
                        _keep(result, records_store, records, locks, bar)
                else:
                    futures = [runner.executor.submit(evaluate_batch, [task_of(i) for i in b],
                                                      settings, outputs, cache_dir)
                               for b in batches]
                    try:
                        for future in cf.as_completed(futures):
                            _keep(future.result(), records_store, records, locks, bar)
                    finally:
                        for future in futures:
                            future.cancel()
            finally:
                bar.close()
    missing = [i for i in range(study.n_points) if i not in records]
    if missing and only is None:  # pragma: no cover - every task returned or raised
        raise InputError("study", study.name, f"points {missing[:5]} were not computed")
    ordered = [records[i] for i in sorted(records)]
    return RunSummary(ordered, len(records) - reused, reused, n_tasks, description,
                      tuple(sorted(locks)), time.perf_counter() - start)


def _keep(result: dict, store: RecordStore, records: dict, locks: set, bar) -> None:
    locks.add(result["write_lock"])
    for record in result["records"]:
        index = record.pop("index")
        store.put(record)
        records[index] = {**record, "index": index}
        bar.update(1)
