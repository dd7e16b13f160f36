"""Independent evaluations (points of a curve) in worker processes, with a progress bar.

Results come back in the order of the tasks. workers=1 runs serially in this process (no pickling,
exceptions raised as they are); workers=None uses every core, never more processes than tasks.
An exception in a worker is re-raised here, with its own type (InputError, ConvergenceError, ...).
The tasks go through the one pool path, :mod:`thrustdyn.processes` (a pool broken by a dead
worker is replaced and the lost tasks resubmitted, as for the studies).

:func:`parallel_scope` lets a caller hand every parallel_map inside it a pool of its own
(a :class:`thrustdyn.processes.WorkerPool`, e.g. a Dask LocalCluster from ``open_pool``, or any
executor) instead of a new pool per call, and records each task's CPU and wall seconds (the
schedule's ideal speed-up, the benchmarks).
"""

from __future__ import annotations

import contextlib
import contextvars
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator, Sequence

from thrustdyn.processes import WorkerPool, open_pool, pool_of, resolve_workers


@dataclass
class ParallelScope:
    """What :func:`parallel_scope` hands to the parallel_map calls inside it.

    Attributes
    ----------
    pool : WorkerPool or None
        The pool used instead of a new process pool per call, or None (a pool per call as
        outside a scope).
    task_cpu_s, task_wall_s : list of float
        Per task (all calls in turn, each call's tasks in the order they returned): its CPU
        seconds (``time.process_time`` of the worker) and wall seconds [s].
    reports : list of dict
        Per task, in the same order, the pool's whole report
        (:meth:`thrustdyn.processes.WorkerPool.run`: worker, start and end, CPU).
    """

    pool: Any = None
    task_cpu_s: list = field(default_factory=list)
    task_wall_s: list = field(default_factory=list)
    reports: list = field(default_factory=list)


_SCOPE: contextvars.ContextVar = contextvars.ContextVar("thrustdyn_parallel_scope", default=None)


@contextlib.contextmanager
def parallel_scope(pool=None) -> Iterator[ParallelScope]:
    """Run the parallel_map calls inside on ``pool`` (if given) and record their tasks'
    CPU and wall seconds.

    Parameters
    ----------
    pool : WorkerPool or concurrent.futures.Executor, optional
        Used by every parallel_map with more than one worker inside the scope (not closed by
        it; an executor is wrapped by :func:`thrustdyn.processes.pool_of`); None: each call
        opens its own pool.

    Yields
    ------
    ParallelScope
    """
    if pool is not None and not isinstance(pool, WorkerPool):
        pool = pool_of(pool)
    scope = ParallelScope(pool)
    token = _SCOPE.set(scope)
    try:
        yield scope
    finally:
        _SCOPE.reset(token)


def parallel_map(
    fn: Callable,
    tasks: Sequence,
    *,
    workers: int | None = None,
    progress: bool = False,
    description: str = "",
) -> list:
    """[fn(t) for t in tasks], in worker processes when workers > 1, in the order of the tasks.

    Parameters
    ----------
    fn : callable
        A picklable function of one task.
    tasks : sequence
        Its arguments.
    workers : int, optional
        Processes (None: all cores, 1: serial in this process).
    progress : bool
        A bar on stderr (thrustdyn.progress.bar: the running stage's when there is one).
    description : str
        Label of the bar.

    Returns
    -------
    list
        The results; an exception in a worker is re-raised here with its own type.
    """
    tasks = list(tasks)
    n_workers = resolve_workers(workers, len(tasks))
    from thrustdyn.progress import bar as progress_bar

    scope = _SCOPE.get()
    results: list = [None] * len(tasks)

    def keep(i, value, report):
        results[i] = value
        if scope is not None:
            scope.task_cpu_s.append(report["cpu_s"])
            scope.task_wall_s.append(report["seconds"])
            scope.reports.append(report)
        bar.update()

    bar = progress_bar(len(tasks), description, progress)
    try:
        if n_workers > 1 and scope is not None and scope.pool is not None:
            scope.pool.run(fn, tasks, keep)
        else:
            with open_pool(n_workers) as pool:
                pool.run(fn, tasks, keep)
    finally:
        bar.close()
    return results
