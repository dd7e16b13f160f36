"""Resumable parameter sweeps: each point is computed once, stored as its own NetCDF file.

A study interrupted halfway resumes without losing work: points whose file exists are read back,
the others computed (in parallel processes, or on a Dask cluster through its executor), each
written atomically as soon as it is done. The stored points are keyed by a hash of the point's
parameters and of the study's fixed inputs, so a changed input never reuses a stale point; each
file carries that key and the checksum of its data (thrustdyn.netcdf), and a file failing either
is set aside (``*.nc.bad``) with a one-line StoreWarning and recomputed. Ctrl-C stops the
workers at once; the interrupt carries a note of the points kept.
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import json
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import xarray as xr

from thrustdyn.errors import InputError, warn_store
from thrustdyn.netcdf import StoredResultError, load_verified, save_dataset, set_aside
from thrustdyn.processes import stop_pool


def point_key(point: dict[str, Any], fixed: dict[str, Any] | None = None) -> str:
    """Stable 16-hex-digit key of a sweep point and the study's fixed inputs.

    Parameters
    ----------
    point : dict
        The point's keyword arguments.
    fixed : dict, optional
        What every point shares (identifies the study).

    Returns
    -------
    str
        The first 16 hex digits of the SHA-256 of the sorted JSON of both (non-JSON values
        by ``str``).
    """
    text = json.dumps({"point": point, "fixed": fixed or {}}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class SweepResult:
    """Datasets of every point, in the order of the points, and how many were reused.

    Attributes
    ----------
    datasets : list of xarray.Dataset
        One per point, in order.
    computed : int
        Points computed by this call.
    reused : int
        Points read back from the store.
    store : Path
        The store folder.
    """

    datasets: list[xr.Dataset]
    computed: int
    reused: int
    store: Path
    set_aside: int = 0


def _evaluate(fn, point):
    return fn(**point)


def run_sweep(
    fn: Callable[..., xr.Dataset],
    points: Sequence[dict[str, Any]],
    store: str | Path,
    *,
    fixed: dict[str, Any] | None = None,
    workers: int | None = 1,
    executor: cf.Executor | None = None,
    progress: bool = True,
    description: str = "sweep",
    log: Callable[[str], None] | None = None,
) -> SweepResult:
    """Evaluate fn(**point) for every point, storing each result under store/<key>.nc.

    fn must be picklable (a module-level function) when workers > 1 or an executor is given.
    workers=1 runs serially in this process; executor (e.g. dask.distributed.Client(...)
    .get_executor()) overrides workers. Returns the datasets in the order of points.

    Parameters
    ----------
    fn : callable
        fn(**point) -> xarray.Dataset.
    points : sequence of dict
        The points (at least one).
    store : str or Path
        Folder of the results, one ``<point_key>.nc`` per point (created; existing entries
        are read back, not recomputed).
    fixed : dict, optional
        The study's fixed inputs (part of every key).
    workers : int or None, optional
        Local processes (None: a default process pool; 1: serial).
    executor : concurrent.futures.Executor, optional
        Executor used instead of local processes.
    progress : bool, optional
        Progress bar on stderr.
    description : str, optional
        Label of the progress bar.
    log : callable, optional
        Receives the line saying how many stored points were reused (else stderr with
        progress).

    Returns
    -------
    SweepResult

    Raises
    ------
    InputError
        For no points.

    Notes
    -----
    A stored point is reused only when its key and data checksum verify; ``log`` (or stderr
    with progress) receives one line saying how many points were reused. On Ctrl-C the workers
    are stopped and the KeyboardInterrupt carries a note "kept N finished points in <store>".
    """
    if not points:
        raise InputError("points", list(points), "a sweep needs at least one point")
    store = Path(store)
    store.mkdir(parents=True, exist_ok=True)
    keys = [point_key(p, fixed) for p in points]
    results: dict[int, xr.Dataset] = {}
    todo = []
    n_bad = 0
    for i, key in enumerate(keys):
        path = store / f"{key}.nc"
        if path.exists():
            try:
                results[i] = load_verified(path, key)
                continue
            except StoredResultError as error:
                set_aside(path)
                n_bad += 1
                warn_store(f"sweep point {error}: set aside, recomputing")
        todo.append(i)
    reused = len(results)
    if log is None and progress:
        log = lambda message: print(message, file=sys.stderr, flush=True)  # noqa: E731
    if log is not None and (reused or n_bad):
        log(f"{description}: reused {reused} of {len(points)} stored points from {store}"
            + (f" ({n_bad} set aside)" if n_bad else ""))
    from thrustdyn.progress import bar as progress_bar

    bar = progress_bar(len(points), description, progress, initial=reused)

    def _store(i: int, ds: xr.Dataset) -> None:
        ds = ds.assign_attrs(sweep_point=json.dumps(points[i], default=str))
        save_dataset(ds, store / f"{keys[i]}.nc", input_key=keys[i])
        results[i] = ds
        bar.update(1)

    try:
        if executor is None and (workers is None or workers > 1) and len(todo) > 1:
            with cf.ProcessPoolExecutor(max_workers=workers) as pool:
                _drain(pool, fn, points, todo, _store)
        elif executor is not None:
            _drain(executor, fn, points, todo, _store, owned=False)
        else:
            for i in todo:
                _store(i, fn(**points[i]))
    except KeyboardInterrupt as interrupt:
        interrupt.add_note(f"kept {len(results)} finished points of {len(points)} in {store}")
        raise
    finally:
        bar.close()
    return SweepResult([results[i] for i in range(len(points))], len(todo), reused, store, n_bad)


def _drain(pool, fn, points, todo, store_one, owned: bool = True) -> None:
    futures = {pool.submit(_evaluate, fn, points[i]): i for i in todo}
    try:
        for future in cf.as_completed(futures):
            store_one(futures[future], future.result())
    except BaseException:
        if owned:  # our own pool: stop its workers now
            stop_pool(pool, futures)
        else:  # the caller's executor (a cluster): only withdraw our tasks
            for future in futures:
                future.cancel()
        raise
