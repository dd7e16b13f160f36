"""The one pool path: independent tasks run serially, on local worker processes or on a Dask
cluster, behind one interface (:class:`WorkerPool`, opened by :func:`open_pool`).

Every front end that runs tasks in parallel (the bearing curves through
``bearing.parallel.parallel_map``, the point engine of the sweeps, waterfalls and studies,
``studies.point_engine``) goes through it:

- **Pools.** ``open_pool(workers)``: 1 is serial in this process (no pickling, errors raised
  as they are), N > 1 a pool of N local processes, forked where possible so that they inherit
  the modules the parent imported (:func:`process_pool`); ``open_pool(dask="local:N")`` a
  ``distributed.LocalCluster`` of N single-threaded worker processes (each with a nanny, which
  restarts a dead worker), ``open_pool(dask="tcp://HOST:PORT")`` a running scheduler;
  :func:`pool_of` wraps an executor the caller owns (not shut down). With ``early_start``
  (the point engine's pools) a LocalCluster starts at the first task, which runs meanwhile
  on a local process forked then (:class:`EarlyStartExecutor`): Dask's start-up is not
  serial before the first task.
- **One pool for a whole command.** Inside :func:`shared_pool`, every ``open_pool`` of the
  same number of local processes hands out that one pool instead of forking a pool of its own
  (about 0.1 s of CPU per pool for a parent of 0.3-0.7 GB: the forks, their copied pages, the
  shut-down); its workers fork at its first task, after the pool's ``warm`` imports.
- **Tasks.** :meth:`WorkerPool.run` calls ``fn(task)`` for every task and hands each result
  to the caller in this process as it returns, with its report (worker, start and end, wall
  and CPU seconds: :func:`thrustdyn.studies.point_engine.schedule_summary` turns them into
  busy and idle time). A worker's exception is raised here with its own type (thrustdyn's
  errors take several constructor arguments, which the default exception pickling cannot
  replay: their pieces travel and the error is rebuilt).
- **Lost workers.** A local pool broken by a dead worker is replaced and the tasks that did not
  return are resubmitted, at most :data:`MAX_POOL_RESTARTS` times, then
  :class:`WorkerLostError`; Dask resubmits a lost task itself (a task that killed
  ``distributed.scheduler.allowed-failures`` workers is a :class:`WorkerLostError`).
- **Stops.** Ctrl-C or an error: the tasks not started are cancelled and the pool's own
  workers terminated at once, not waited for (:func:`stop_pool`; a LocalCluster's workers
  killed, :func:`stop_cluster_workers`).
- **No orphans.** Every worker (local processes, a LocalCluster's through a Dask preload)
  dies with its parent however the parent ends, SIGKILL included (:func:`die_with_parent`:
  the parent-death signal and a watchdog thread), and ignores Ctrl-C, which the parent
  handles.
- **Scheduler addresses.** ``tcp://HOST:PORT`` is checked, within the connection timeout, to
  answer with a Dask handshake before a client connects (:func:`probe_scheduler`).
- **No Dask lock.** Inside a Dask worker, xarray would take a distributed lock (a scheduler
  round trip) for each NetCDF write as soon as a client is reachable: thrustdyn's writes
  (:func:`thrustdyn.netcdf.save_dataset`) hand xarray's store a process-local lock instead,
  and every task runs under ``dask.config.set(scheduler="synchronous")`` where Dask is
  imported, for any other write; the report names the lock type of thrustdyn's writes
  (``write_lock``).

Also here: :func:`cpu_seconds` of a process and its children, and the garbage collector's
controls (:func:`collection_paused`, :func:`young_generation_threshold`).
"""

from __future__ import annotations

import contextlib
import contextvars
import os
import sys
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Iterator, Sequence

from thrustdyn.errors import InputError, ThrustdynError

if TYPE_CHECKING:  # imported where a pool starts: a cached command starts without it
    import concurrent.futures as cf

MAX_POOL_RESTARTS = 3
"""Local processes: a pool broken by a dead worker is replaced this many times (the unfinished
tasks resubmitted) before :class:`WorkerLostError`."""


class WorkerLostError(ThrustdynError, RuntimeError):
    """Workers kept dying on the tasks: what failed, and (from a point store) what was kept.

    Parameters
    ----------
    reason : str
        What failed (the pool's or the scheduler's message).
    kept : int, optional
        Points whose records are in the store.
    points : int, optional
        Points of the run.
    store : str, optional
        The store folder (a re-run resumes from it).
    label : str
        What ran (the message's first word: a study's or a sweep's name).

    Attributes
    ----------
    reason, kept, points, store
        The arguments.
    """

    def __init__(self, reason: str, kept: int | None = None, points: int | None = None,
                 store: str | None = None, label: str = "tasks"):
        self.reason, self.kept, self.points, self.store = reason, kept, points, store
        message = f"{label}: workers died on its tasks ({reason})"
        if store is not None:
            message += (f"; {kept} of {points} points kept in {store}: run again to compute "
                        f"the rest")
        super().__init__(message)


# -- local process pools ----------------------------------------------------------------------
def stop_pool(pool: cf.Executor, futures=()) -> None:
    """Cancel the futures not started, shut the pool down without waiting, end its workers.

    Parameters
    ----------
    pool : concurrent.futures.Executor
        A ProcessPoolExecutor (its worker processes are terminated) or any executor (only
        cancelled and shut down).
    futures : iterable of Future
        Futures to cancel.
    """
    for future in futures:
        future.cancel()
    processes = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)  # shutdown() forgets it
    try:
        pool.shutdown(wait=False, cancel_futures=True)
    except TypeError:  # an executor without cancel_futures (e.g. some cluster executors)
        pool.shutdown(wait=False)
    for process in processes:
        try:
            process.terminate()
        except (OSError, AttributeError):
            pass
    for process in processes:
        try:
            process.join(timeout=1.0)
        except (OSError, AttributeError, AssertionError):
            pass
    # the pool's manager thread closes its wake-up pipe as it ends; ended here, it cannot race
    # the interpreter's exit writing to that pipe (a traceback at exit, Python < 3.12)
    if manager is not None:
        manager.join(timeout=5.0)
        if manager.is_alive():  # a loaded machine: the exit hook must not write to its pipe
            _forget_exit_wakeup(manager)


def _forget_exit_wakeup(manager) -> None:
    """Take a pool's manager thread out of the interpreter's exit hook of
    concurrent.futures (``_python_exit`` writes to each manager's wake-up pipe, which the
    manager closes as it ends: a race, "OSError: Bad file descriptor" printed at exit, in
    Python < 3.12). The thread still ends by itself, and the interpreter joins it."""
    import concurrent.futures.process as cfp

    wakeups = getattr(cfp, "_threads_wakeups", None)  # a WeakKeyDictionary in 3.9-3.13
    if wakeups is not None:
        wakeups.pop(manager, None)


PARENT_POLL_S = 0.5
"""A worker checks this often that its parent is alive [s] (:func:`die_with_parent`)."""

_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _parent_death_signal(signum: int) -> bool:
    """Ask Linux to send signum to this process when the thread that forked it ends
    (prctl PR_SET_PDEATHSIG); False where that is not available."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signum), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(parent_pid: int) -> None:
    while True:
        time.sleep(PARENT_POLL_S)
        if os.getppid() != parent_pid:  # reparented: the parent is gone
            os._exit(1)


def die_with_parent(parent_pid: int, death_signal: bool = True) -> None:
    """In a worker process: end it when its parent ends, however the parent ends (SIGKILL
    included), and leave the stopping to the parent.

    - The parent-death signal (Linux, ``prctl(PR_SET_PDEATHSIG, SIGKILL)``, if
      ``death_signal``): the kernel kills this process the moment the thread that forked it
      ends. Only for workers forked by a thread that lives as long as their parent wants them
      (the main thread, a cluster's event loop).
    - A watchdog thread: every :data:`PARENT_POLL_S` seconds it checks that this process's
      parent is still ``parent_pid`` (a dead parent's children are re-parented) and exits at
      once otherwise; it covers every platform and a parent that died before this call.
    - Signals: Ctrl-C (SIGINT, sent to the whole terminal process group) is ignored here, the
      parent stops its workers itself (no worker traceback); SIGTERM ends the process (the
      default, in case the parent's handler was inherited through fork).

    Parameters
    ----------
    parent_pid : int
        The parent's pid.
    death_signal : bool
        Also ask for the parent-death signal.
    """
    import signal
    import threading

    if death_signal:
        _parent_death_signal(signal.SIGKILL)
    if os.getppid() != parent_pid:
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True,
                     name="thrustdyn-parent-watch").start()
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


def dask_setup(worker=None) -> None:
    """Dask preload hook (``distributed.worker.preload = ["thrustdyn.processes"]``, set for
    ``--dask local:N`` clusters): the worker process dies with the process that runs the
    cluster and its nannies (:func:`die_with_parent`).

    Parameters
    ----------
    worker : distributed.Worker, optional
        The worker (unused).
    """
    import multiprocessing

    parent = multiprocessing.parent_process()
    die_with_parent(parent.pid if parent is not None else os.getppid())


def stop_cluster_workers(cluster) -> None:
    """End a LocalCluster's worker processes at once (SIGKILL): after Ctrl-C or an error the
    tasks in flight are not wanted, and a worker busy in one would hold the cluster's close for
    4 s of warnings (with Dask's logs silenced meanwhile, :func:`_dask_logs_silenced`).

    Parameters
    ----------
    cluster : distributed.LocalCluster
        The cluster (its nannies run in this process).
    """
    import signal

    for nanny in list(getattr(cluster, "workers", {}).values()):
        pid = getattr(nanny, "pid", None)
        if pid:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass


@contextlib.contextmanager
def _removed_when_empty(folder: str):
    """Nothing on entry; on exit the folder is removed if it holds nothing but Dask's lock
    files (``global.lock``, ``purge.lock``: the workers' folders are gone)."""
    try:
        yield
    finally:
        try:
            names = os.listdir(folder)
            if all(name.endswith(".lock") for name in names):
                for name in names:
                    os.unlink(os.path.join(folder, name))
                os.rmdir(folder)
        except OSError:
            pass


@contextlib.contextmanager
def _dask_logs_silenced():
    """Dask's (and its event loop's) loggers off, restored on exit."""
    import logging

    loggers = [logging.getLogger(name) for name in ("distributed", "tornado", "asyncio")]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for logger, level in zip(loggers, levels):
            logger.setLevel(level)


def fork_context():
    """The ``fork`` multiprocessing context where it is safe and the default (Linux), else None.

    Forked workers inherit the modules the parent imported (numpy, scipy, xarray, thrustdyn:
    about 1.5 s of CPU per spawned worker), so a pool of short tasks pays no import per
    worker. Python 3.14 makes ``forkserver`` the default on Linux; asking for ``fork``
    keeps the workers warm there too. None elsewhere (macOS, Windows: spawn).

    Returns
    -------
    multiprocessing.context.BaseContext or None
    """
    import multiprocessing

    if sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("fork")
    return None


def fork_is_safe(wait_s: float = 0.0) -> bool:
    """Whether this process can be forked now without a thread of it holding a lock the child
    could need: the calling thread is its only one, or the others are the idle threads of Dask's
    offload pool (a closed Dask client leaves them, blocked on an empty work queue).

    Parameters
    ----------
    wait_s : float, optional
        Wall seconds to wait for it (polled every 10 ms): a closed client's threads may still be
        finishing their last work or exiting.

    Returns
    -------
    bool
    """
    deadline = time.monotonic() + wait_s
    while not _fork_is_safe_now():
        if time.monotonic() >= deadline:
            return False
        time.sleep(0.01)
    return True


def _fork_is_safe_now() -> bool:
    """:func:`fork_is_safe` at this instant."""
    import threading

    me = threading.current_thread()
    others = [t for t in threading.enumerate() if t is not me]
    if not others:
        return True
    offload = getattr(sys.modules.get("distributed.utils"), "_offload_executor", None)
    threads = set(getattr(offload, "_threads", ()))
    if not threads or any(t not in threads for t in others):
        return False
    queue = getattr(offload, "_work_queue", None)
    return queue is not None and queue.empty() and all(map(_waits_for_work, others))


def _waits_for_work(thread) -> bool:
    """Whether a thread of a ``concurrent.futures.ThreadPoolExecutor`` waits for work: its
    innermost Python frame is the pool's worker loop (blocked in its queue's ``get``), not a
    work item's code.

    The executor's idle semaphore does not tell: it counts the work items done minus the
    submissions that found a thread idle, so after two submissions to a busy thread its
    value exceeds the number of threads for good (seen after a LocalCluster's close: 2 for
    one idle thread, the figures then drawn serially after a 2 s wait)."""
    import concurrent.futures.thread as cft

    worker = getattr(cft, "_worker", None)  # a private name: another Python may lack it
    frame = sys._current_frames().get(thread.ident)
    return (frame is not None and worker is not None
            and frame.f_code is getattr(worker, "__code__", None))


def process_pool(max_workers: int) -> cf.ProcessPoolExecutor:
    """A ProcessPoolExecutor of ``max_workers`` forked workers where fork is available
    (:func:`fork_context`), the platform's default start method elsewhere; each worker dies
    with this process (:func:`die_with_parent`; the parent-death signal when the pool is made
    in the main thread, which forks its workers).

    Parameters
    ----------
    max_workers : int
        Worker processes.

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
    """
    import threading

    main = threading.current_thread() is threading.main_thread()
    import concurrent.futures as cf

    return cf.ProcessPoolExecutor(max_workers=max_workers, mp_context=fork_context(),
                                  initializer=die_with_parent, initargs=(os.getpid(), main))


MAX_LOCAL_PROCESSES = 1024
"""Most local processes a command may ask for: a pool forked from the command starts all its
processes at once (the fork start method), so the machine's process table, not the study,
bounds a larger count (and past 2**31 the pool's semaphore cannot hold it)."""


def resolve_workers(workers: int | None, n_tasks: int | None = None) -> int:
    """Number of local processes to use.

    Parameters
    ----------
    workers : int or None
        Requested processes (>= 1); None: all cores.
    n_tasks : int, optional
        Number of tasks (the count is capped by it).

    Returns
    -------
    int

    Raises
    ------
    InputError
        For a non-integer count, or one < 1 or > :data:`MAX_LOCAL_PROCESSES`.
    """
    if workers is None:
        workers = os.cpu_count() or 1
    if isinstance(workers, bool) or int(workers) != workers or workers < 1:
        raise InputError("workers", workers, "must be an integer >= 1 (or None for all cores)")
    if workers > MAX_LOCAL_PROCESSES:
        raise InputError("workers", workers, f"must be at most {MAX_LOCAL_PROCESSES} local "
                         "processes")
    n = int(workers)
    return n if n_tasks is None else max(1, min(n, int(n_tasks)))


@contextlib.contextmanager
def collection_paused():
    """The garbage collector paused inside (restored on exit, as it was).

    Importing the scientific stack allocates hundreds of thousands of objects that live as
    long as the process; the collections they trigger meanwhile find no garbage and cost
    12-15 % of the imports' CPU (measured on numpy, scipy, xarray, matplotlib, dask and
    pydantic), on the critical path of a command's start-up.

    Yields
    ------
    None
    """
    import gc

    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


@contextlib.contextmanager
def young_generation_threshold(threshold: int):
    """Raise the collector's young-generation threshold to at least ``threshold`` inside the
    block (the older generations' thresholds kept), restoring it on exit.

    Parameters
    ----------
    threshold : int
        Allocations between two young-generation passes (``gc.set_threshold``'s first).
    """
    import gc

    before = gc.get_threshold()
    if before[0] > 0:  # 0: the collector's automatic passes are off; left so
        gc.set_threshold(max(int(threshold), before[0]), *before[1:])
    try:
        yield
    finally:
        gc.set_threshold(*before)


class EarlyStartExecutor:
    """The executor of a ``--dask local:N`` LocalCluster that starts the cluster at its first
    submission, after handing that first task to one local process forked then: the task
    runs on another core while this process imports Dask's client, starts the scheduler and
    the nannies and connects (0.4-0.5 s of CPU, serial before the first task otherwise);
    every later task goes to the cluster.

    The local process is forked before this process runs any thread (a study's pool opens
    with none), inherits what the caller imported for the tasks (``open_pool``'s ``warm``)
    and dies with this process (:func:`process_pool`); it takes no task after the first.
    If it dies in its task (a lost worker), the task is resubmitted to the cluster (which
    resubmits a lost task itself), so a lost worker costs its task in flight, as on the
    cluster's own workers.

    Parameters
    ----------
    start : callable
        ``start() -> executor``: starts the cluster and returns its executor (a Dask
        ``Client.get_executor()``); called once, at the first submission, in this thread.
    """

    def __init__(self, start: Callable[[], Any]):
        self._start = start
        self._cluster = None  # the cluster's executor once started
        self._started = False
        self.local = None  # the local process' pool (ProcessPoolExecutor) once forked

    @property
    def started(self) -> bool:
        """Whether the cluster's start was asked (at the first submission)."""
        return self._started

    def submit(self, fn: Callable, *args) -> cf.Future:
        """Submit ``fn(*args)``: the first task to the local process (the cluster started
        meanwhile), every later one to the cluster.

        Parameters
        ----------
        fn : callable
            A picklable function.
        *args
            Its arguments.

        Returns
        -------
        concurrent.futures.Future
        """
        import concurrent.futures as cf

        if self.local is not None:  # not the first submission: the cluster's
            return self._cluster_executor().submit(fn, *args)
        self.local = process_pool(1)
        inner = self.local.submit(fn, *args)  # forks now, before the cluster's threads
        try:
            self._cluster_executor()
        except BaseException:
            inner.cancel()
            raise
        # the callbacks once the cluster runs: the task may have ended already (a callback
        # then runs here, at once), and a lost task goes to the cluster
        outer: cf.Future = cf.Future()
        outer.add_done_callback(lambda f: f.cancelled() and inner.cancel())
        inner.add_done_callback(lambda f: self._local_done(outer, fn, args, f))
        return outer

    def _cluster_executor(self):
        """The cluster's executor, the cluster started at the first call."""
        if not self._started:
            self._started = True
            self._cluster = self._start()
        if self._cluster is None:
            raise RuntimeError("the Dask LocalCluster did not start")
        return self._cluster

    def _local_done(self, outer, fn, args, inner) -> None:
        """The local process' task ended (the cluster runs): its result, or, when the
        process died, the task again on the cluster."""
        from concurrent.futures.process import BrokenProcessPool

        if outer.cancelled() or inner.cancelled():
            outer.cancel()
            return
        error = inner.exception()
        if isinstance(error, BrokenProcessPool):
            if self._cluster is not None:
                try:
                    again = self._cluster.submit(fn, *args)
                except BaseException as failed:  # noqa: BLE001 - a closed cluster
                    error = failed
                else:
                    outer.add_done_callback(lambda f: f.cancelled() and again.cancel())
                    again.add_done_callback(lambda f: _copy_outcome(f, outer))
                    return
        _copy_outcome(inner, outer)

    def close_local(self, stop: bool = False) -> None:
        """End the local process: joined (``stop`` False: its task has returned) or stopped
        at once (:func:`stop_pool`)."""
        if self.local is not None:
            if stop:
                stop_pool(self.local)
            else:
                self.local.shutdown(wait=True)


def _copy_outcome(source, target) -> None:
    """Give ``target`` (a concurrent Future not yet done) the outcome of ``source`` (done)."""
    if target.done():
        return
    if source.cancelled():
        target.cancel()
        return
    error = source.exception()
    try:
        if error is not None:
            target.set_exception(error)
        else:
            target.set_result(source.result())
    except Exception:  # noqa: BLE001 - cancelled meanwhile (InvalidStateError)
        pass


# -- Dask -------------------------------------------------------------------------------------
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


START_METHOD_KEY = "distributed.worker.multiprocessing-method"
START_METHOD_ENV = "DASK_DISTRIBUTED__WORKER__MULTIPROCESSING_METHOD"

LOCAL_CLUSTER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
}
"""Dask settings of ``--dask local:N``: no statistical profiler (it samples every task's stack)
and the event loops' periodic work (tick, system and memory monitors: 20 ms, 0.5 s, 0.1 s by
default) slowed, which cut an idle 2-worker cluster's CPU from 6.6 % to 1.5 % of a core;
workers have one thread each (``threads_per_worker=1``, processes, a nanny each, so a killed
worker is restarted and its task resubmitted)."""


def local_cluster_config(environ, can_fork: bool) -> dict:
    """The Dask configuration of a ``--dask local:N`` cluster: LOCAL_CLUSTER_CONFIG and the
    workers' start method.

    Forked workers (where ``can_fork``: Linux) inherit the parent's imported modules as local
    processes do; spawned ones import them again (about 1.5 s of CPU each). Forking a process
    that runs threads (the cluster's event loop) can, rarely, deadlock a child, so a start
    method the user set in the environment (``DASK_DISTRIBUTED__WORKER__MULTIPROCESSING_METHOD``,
    e.g. ``spawn``) is kept.

    Parameters
    ----------
    environ : Mapping[str, str]
        The process environment.
    can_fork : bool
        Whether fork is available and safe to ask for here (:func:`fork_context`).

    Returns
    -------
    dict
        Dask configuration keys and values for ``dask.config.set``.
    """
    config = dict(LOCAL_CLUSTER_CONFIG)
    config["distributed.worker.preload"] = [__name__]  # dask_setup: die with the parent
    if can_fork and START_METHOD_ENV not in environ:
        config[START_METHOD_KEY] = "fork"
    return config


HANDSHAKE_MAX_BYTES = 65536
"""Largest first message a scheduler may send when :func:`probe_scheduler` connects (its
handshake is about 60 bytes)."""


def _read_exactly(sock, n: int, deadline: float) -> bytes:
    data = b""
    while len(data) < n:
        left = deadline - time.monotonic()
        if left <= 0:
            raise TimeoutError("no answer")
        sock.settimeout(left)
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise ConnectionError("the server closed the connection")
        data += chunk
    return data


def probe_scheduler(address: str, timeout_s: float = 5.0) -> None:
    """Check, within ``timeout_s`` in all, that a ``tcp://HOST:PORT`` address answers as a Dask
    scheduler does, before a client connects to it (a client pointed at another server can
    wait for ever, or read its bytes as a frame length and ask for exabytes of memory).

    A Dask server speaks first on a new connection: its handshake, an 8-byte little-endian
    length n, then n bytes holding an 8-byte frame count k (1 <= k <= 16), k 8-byte frame
    lengths and the frames. Anything else (silence, a closed connection, other bytes) is not a
    scheduler. Other protocols (``tls://``, ``ucx://``, ...) are left to the client.

    Parameters
    ----------
    address : str
        The scheduler address.
    timeout_s : float
        Bound on the connection and the handshake together [s].

    Raises
    ------
    InputError
        Field ``--dask``: nothing listens there, or what listens is not a Dask scheduler.
    """
    import socket
    import struct

    scheme, _, rest = address.partition("://")
    if scheme != "tcp":
        return
    host, _, port = rest.rpartition(":")
    host = host.strip("[]")
    try:
        port_number = int(port.split("/")[0])
    except ValueError:
        raise InputError("--dask", address, "give the scheduler as tcp://HOST:PORT") from None
    deadline = time.monotonic() + timeout_s
    try:
        sock = socket.create_connection((host, port_number), timeout=timeout_s)
    except (OSError, OverflowError, ValueError) as error:
        raise InputError("--dask", address, f"no Dask scheduler reachable ({_reason(error)})") \
            from None
    try:
        with sock:
            n = struct.unpack("<Q", _read_exactly(sock, 8, deadline))[0]
            if not 16 <= n <= HANDSHAKE_MAX_BYTES:
                raise ValueError("its first bytes are not a Dask handshake")
            body = _read_exactly(sock, n, deadline)
            k = struct.unpack("<Q", body[:8])[0]
            if not 1 <= k <= 16 or 8 + 8 * k > n or \
                    8 + 8 * k + sum(struct.unpack(f"<{k}Q", body[8:8 + 8 * k])) != n:
                raise ValueError("its first message is not a Dask handshake")
    except TimeoutError:
        raise InputError("--dask", address, f"not a Dask scheduler (no handshake within "
                                            f"{timeout_s:g} s)") from None
    except (OSError, ValueError) as error:
        raise InputError("--dask", address, f"not a Dask scheduler ({_reason(error)})") \
            from None


def _reason(error: BaseException) -> str:
    text = str(error).splitlines()[0] if str(error) else ""
    return text or type(error).__name__


# -- tasks ------------------------------------------------------------------------------------
def worker_name() -> str:
    """``HOST:PID`` of this process (the worker a task ran on).

    Returns
    -------
    str
    """
    import socket

    return f"{socket.gethostname()}:{os.getpid()}"


@contextlib.contextmanager
def _local_write_locks():
    """Dask's synchronous scheduler for the task, so xarray's NetCDF writes take a local lock
    (only where Dask is imported: a worker of local processes has no client to reach)."""
    if "dask" not in sys.modules:
        yield
        return
    import dask

    with dask.config.set(scheduler="synchronous"):
        yield


def write_lock_name() -> str:
    """Type of the lock a NetCDF write of thrustdyn takes here (``module.Class``): the
    process-local lock that :func:`thrustdyn.netcdf.save_dataset` hands to xarray's store
    (:func:`thrustdyn.netcdf.write_lock`), never a Dask lock, in a Dask worker too.

    Returns
    -------
    str
    """
    from thrustdyn.netcdf import write_lock

    kind = type(write_lock())
    return f"{kind.__module__}.{kind.__qualname__}"


def _timed(fn: Callable, task) -> tuple[Any, dict]:
    """fn(task) under local write locks, and its report (see :meth:`WorkerPool.run`)."""
    started, t0 = time.time(), time.perf_counter()
    c0, th0 = time.process_time(), time.thread_time()
    with _local_write_locks():
        value = fn(task)
        lock = write_lock_name()
    cpu = time.process_time()
    report = {"worker": worker_name(), "pid": os.getpid(), "write_lock": lock,
              "started": started, "finished": time.time(),
              "seconds": time.perf_counter() - t0, "cpu_s": cpu - c0,
              "thread_cpu_s": time.thread_time() - th0, "process_cpu_s": cpu}
    return value, report


class _Guarded:
    """fn wrapped for a worker: returns (("ok", result) or ("error", type, args, attributes),
    report); the error is rebuilt in the parent (:func:`_unwrap`)."""

    def __init__(self, fn: Callable):
        self.fn = fn

    def __call__(self, task):
        try:
            value, report = _timed(self.fn, task)
            return ("ok", value), report
        except Exception as error:  # noqa: BLE001 - re-raised in the parent, same type
            return ("error", type(error), error.args, dict(vars(error))), None


def _unwrap(outcome):
    if outcome[0] == "ok":
        return outcome[1]
    _, cls, args, attributes = outcome
    error = cls.__new__(cls)
    error.args = args
    error.__dict__.update(attributes)
    raise error


@dataclass
class WorkerPool:
    """An open pool: where tasks run, how many workers, and :meth:`run`.

    Attributes
    ----------
    kind : str
        'serial' (this process), 'processes' (local), 'dask' or 'executor' (the caller's).
    n_workers : int
        Number of workers.
    executor : Any
        The concurrent.futures-style executor (None: serial).
    description : str
        Human-readable description ("2 local processes", "Dask LocalCluster, 2 workers").
    owned : bool
        Whether the pool's processes are its own (replaced when broken, terminated on a stop).
    restarts : int
        Local pools replaced so far after a lost worker.
    running_hooks : list of callable
        Called once each (then dropped), in the calling thread, as soon as a :meth:`run` on
        an executor has submitted its tasks: the pool's workers are up by then (local
        processes and a LocalCluster's workers fork at the first submission), so a hook may
        start threads of this process that must not run while a worker forks (a point
        engine's tail). Not called by a serial pool.
    """

    kind: str
    n_workers: int
    executor: Any = None
    description: str = ""
    owned: bool = False
    restarts: int = 0
    running_hooks: list = field(default_factory=list, repr=False)

    def run(self, fn: Callable, tasks: Sequence, on_result: Callable[[int, Any, dict], None]
            ) -> None:
        """Call ``fn(task)`` for every task; ``on_result(i, result, report)`` in this process
        as each returns (in the order they return).

        Parameters
        ----------
        fn : callable
            A picklable function of one task (a module-level function, a functools.partial
            of one, or an instance of a module-level class) unless the pool is serial.
        tasks : sequence
            Its arguments.
        on_result : callable
            Receives the task's index, ``fn``'s result and the report: ``worker`` (HOST:PID),
            ``pid``, ``write_lock`` (type of the lock thrustdyn's NetCDF writes take in the task,
            :func:`write_lock_name`),
            ``started`` and ``finished`` (epoch seconds), ``seconds`` and ``cpu_s`` (wall and
            process CPU of the task [s]), ``thread_cpu_s`` (CPU of the thread that ran it:
            ``cpu_s`` minus it is what the worker's other threads used meanwhile, a Dask
            worker's event loop) and ``process_cpu_s`` (the worker's CPU since it started,
            at the task's end: its warm-up is that minus its tasks' CPU; on a serial pool,
            whose worker is this process, its CPU since this call started).

        Raises
        ------
        WorkerLostError
            A local pool broke more than :data:`MAX_POOL_RESTARTS` times in this call (or a
            caller's executor broke); Dask: a task killed ``allowed-failures`` workers.
        Exception
            A task's exception, with its own type (the tasks not started are cancelled).
        """
        tasks = list(tasks)
        if self.executor is None:
            cpu_start = time.process_time()  # this process's CPU before the run is not warm-up
            for i, task in enumerate(tasks):
                value, report = _timed(fn, task)
                report["process_cpu_s"] -= cpu_start
                on_result(i, value, report)
            return
        guarded = _Guarded(fn)
        remaining = list(range(len(tasks)))
        restarts = 0
        while remaining:
            remaining = self._submit(guarded, tasks, remaining, on_result)
            if remaining:  # a local pool broke: replace it, resubmit what did not return
                restarts += 1
                if restarts > MAX_POOL_RESTARTS or not (self.owned and self.kind == "processes"):
                    raise WorkerLostError(f"the process pool broke {restarts} times")
                stop_pool(self.executor)
                self.executor = process_pool(self.n_workers)
                self.restarts += 1

    def _submit(self, guarded, tasks, indices, on_result) -> list[int]:
        """Submit the tasks, hand each result over as it returns; the indices a broken local
        pool lost (to resubmit), none otherwise."""
        import concurrent.futures as cf
        from concurrent.futures.process import BrokenProcessPool

        futures = {self.executor.submit(guarded, tasks[i]): i for i in indices}
        lost = []
        try:
            while self.running_hooks:  # the workers run: forked at the first submission
                self.running_hooks.pop(0)()
            for future in cf.as_completed(futures):
                try:
                    outcome, report = future.result()
                except BrokenProcessPool:
                    lost.append(futures[future])
                    continue
                except Exception as error:
                    if type(error).__name__ == "KilledWorker":  # distributed: allowed-failures
                        raise WorkerLostError(str(error).splitlines()[0]) from None
                    raise
                on_result(futures[future], _unwrap(outcome), report)
        finally:
            for future in futures:
                future.cancel()
        return sorted(lost)


def pool_of(executor, n_workers: int | None = None, description: str = "") -> WorkerPool:
    """A caller's executor (a Dask ``Client.get_executor()``, an open process pool, ...) as a
    :class:`WorkerPool` (not shut down, its workers not terminated by a stop).

    Parameters
    ----------
    executor : concurrent.futures.Executor
        Anything with ``submit`` returning concurrent.futures.Future objects.
    n_workers : int, optional
        Its workers (default: this machine's CPUs).
    description : str
        Description (default "the caller's executor").

    Returns
    -------
    WorkerPool
    """
    return WorkerPool("executor", int(n_workers or os.cpu_count() or 1), executor,
                      description or "the caller's executor")


_SHARED: contextvars.ContextVar = contextvars.ContextVar("thrustdyn_shared_pool", default=None)
"""The pool of the enclosing :func:`shared_pool` and its pending warm-up, or None."""


@contextlib.contextmanager
def _owned(pool: WorkerPool) -> Iterator[WorkerPool]:
    """A pool of local processes closed when its block ends: its workers joined on a normal
    exit, stopped at once on an exception or Ctrl-C (:func:`stop_pool`)."""
    try:
        yield pool
    except BaseException:
        stop_pool(pool.executor)
        raise
    else:
        pool.executor.shutdown(wait=True)


@contextlib.contextmanager
def shared_pool(workers: int | None = None, warm: Callable[[], None] | None = None
                ) -> Iterator[WorkerPool | None]:
    """One pool of local processes for every :func:`open_pool` inside that asks for the same
    number of local processes (not a Dask pool, not serial): its workers fork once, at the
    pool's first task, not once per ``open_pool``; closed on exit (stopped at once on an
    exception or Ctrl-C).

    A task's exception still reaches the ``open_pool`` caller with its own type; the pool is
    not stopped then (its tasks not started are cancelled, those running finish unread), so
    the command goes on with the same workers.

    Parameters
    ----------
    workers : int, optional
        Local processes (None: the number of CPUs; 1: no shared pool, every ``open_pool``
        as outside).
    warm : callable, optional
        Called once, before the workers fork (at the first ``open_pool`` that uses the pool),
        e.g. to import what every task of the command needs so that the workers inherit it.

    Yields
    ------
    WorkerPool or None
        The pool (None with one worker).

    Raises
    ------
    InputError
        Field ``--workers``: not an integer >= 1.
    """
    try:
        n = resolve_workers(workers)
    except InputError as error:
        raise InputError("--workers", workers, error.reason) from None
    if n == 1:
        yield None
        return
    pool = WorkerPool("processes", n, process_pool(n), f"{n} local processes", owned=True)
    token = _SHARED.set((pool, [warm] if warm is not None else []))
    try:
        with _owned(pool):
            yield pool
    finally:
        _SHARED.reset(token)


def _shared_for(n: int, warm: Callable[[], None] | None) -> WorkerPool | None:
    """The enclosing shared pool if it has n workers (its warm-ups run first if its workers
    have not forked yet), else None."""
    shared = _SHARED.get()
    if shared is None or shared[0].n_workers != n:
        return None
    pool, pending = shared
    if not getattr(pool.executor, "_processes", None):  # not forked yet: warm it first
        for fn in pending + ([warm] if warm is not None else []):
            fn()
        pending.clear()
    return pool


@contextlib.contextmanager
def open_pool(workers: int | None = None, dask: str | None = None, *,
              n_tasks: int | None = None, warm: Callable[[], None] | None = None,
              connect_timeout_s: float = 5.0, scratch_dir: str | os.PathLike | None = None,
              early_start: bool = False) -> Iterator[WorkerPool]:
    """A pool of workers, closed on exit (stopped at once on an exception or Ctrl-C).

    Parameters
    ----------
    workers : int, optional
        Local processes (None: the number of CPUs; 1: serial in this process). Ignored with
        ``dask``. Inside :func:`shared_pool` of that many processes, its pool (not closed on
        exit).
    dask : str, optional
        'local:N' (a ``distributed.LocalCluster`` of N single-threaded worker processes) or a
        scheduler address (connected with a timeout); None: local processes.
    n_tasks : int, optional
        Tasks to run: never more local processes than that (one task: serial).
    warm : callable, optional
        Called before forked workers start (local processes, a LocalCluster's forked
        workers), e.g. to import what the tasks need so that the workers inherit it.
    connect_timeout_s : float
        Timeout of the connection to a scheduler address [s].
    scratch_dir : path, optional
        Folder of a LocalCluster's scratch space (its workers' folders, in
        ``dask-scratch-space``, removed when empty at the close); None: Dask's default (the
        system's temporary folder).
    early_start : bool
        ``dask='local:N'`` with forked workers: the cluster starts at the pool's first task,
        which runs meanwhile on a local process forked at once (:class:`EarlyStartExecutor`);
        otherwise (and by default) it starts here. For a pool that runs tasks at once (a
        study's): its start-up is then off the critical path.

    Yields
    ------
    WorkerPool

    Raises
    ------
    InputError
        Field ``--dask``: a bad value, Dask not installed, no scheduler reachable at the
        address or something else listening there (:func:`probe_scheduler`, bounded by
        ``connect_timeout_s``); field ``--workers``: not an integer >= 1.
    """
    mode = parse_dask(dask)
    if mode is None:
        try:
            n = resolve_workers(workers, n_tasks)
        except InputError as error:
            raise InputError("--workers", workers, error.reason) from None
        if n == 1:
            yield WorkerPool("serial", 1, None, "serial")
            return
        shared = _shared_for(resolve_workers(workers), warm) if n > 1 else None
        if shared is not None:  # the command's one pool (shared_pool): not closed here
            yield shared
            return
        if warm is not None:
            warm()  # the forked workers inherit it
        with _owned(WorkerPool("processes", n, process_pool(n), f"{n} local processes",
                               owned=True)) as pool:
            yield pool
        return
    import importlib.util

    if importlib.util.find_spec("distributed") is None:
        raise InputError("--dask", dask, "Dask is not installed (pip install 'thrustdyn[dask]')")
    if mode[0] == "local":
        yield from _local_cluster_pool(mode[1], warm, scratch_dir, early_start)
        return
    from distributed import Client
    probe_scheduler(mode[1], connect_timeout_s)
    try:
        client = Client(mode[1], timeout=f"{connect_timeout_s}s")
    except (OSError, TimeoutError, ValueError) as error:
        raise InputError("--dask", dask, f"no Dask scheduler reachable ({_reason(error)})") \
            from None
    except Exception as error:  # noqa: BLE001 - a server that is not Dask's (MemoryError...)
        raise InputError("--dask", dask, f"not a Dask scheduler ({type(error).__name__}: "
                                         f"{_reason(error)})") from None
    try:
        n = max(1, sum(w.get("nthreads", 1) for w in
                       client.scheduler_info().get("workers", {}).values()))
        yield WorkerPool("dask", n, client.get_executor(pure=False), f"Dask scheduler {mode[1]}")
    finally:
        client.close()


def _local_cluster_pool(n: int, warm: Callable[[], None] | None,
                        scratch_dir: str | os.PathLike | None, early_start: bool
                        ) -> Iterator[WorkerPool]:
    """The pool of ``open_pool(dask="local:N")`` (a generator of its one pool, closed after
    it as ``open_pool`` says): a LocalCluster of ``n`` single-threaded worker processes,
    started here, or at the first task with ``early_start`` (:class:`EarlyStartExecutor`,
    where the workers fork)."""
    config = local_cluster_config(os.environ, fork_context() is not None)
    scratch = None if scratch_dir is None else os.fspath(scratch_dir)
    if scratch is not None:  # the scheduler's and the nannies' scratch too
        config["temporary-directory"] = scratch
    scratch_space = contextlib.nullcontext() if scratch is None else \
        _removed_when_empty(os.path.join(scratch, "dask-scratch-space"))
    forked = config.get(START_METHOD_KEY) == "fork"
    if forked and warm is not None:
        warm()
    clusters: list = []
    with scratch_space, contextlib.ExitStack() as quiet, contextlib.ExitStack() as opened:

        def start():
            import gc

            # its modules live as long as the process: no collection in them, nor later
            # (frozen, as studies.execution.warm_imports does with the tasks' modules)
            with collection_paused():
                import dask as _dask
                from distributed import Client, LocalCluster

                gc.freeze()
            opened.enter_context(_dask.config.set(config))
            cluster = opened.enter_context(LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True,
                dashboard_address=None, local_directory=scratch,
                # no dashboard; the scheduler's HTTP server (health, metrics) on any free
                # port, not 8787: no "Port 8787 is already in use" warning on the console
                scheduler_kwargs={"dashboard_address": ":0"}))
            clusters.append(cluster)
            return opened.enter_context(Client(cluster)).get_executor(pure=False)

        early = EarlyStartExecutor(start) if early_start and forked else None
        executor = early if early is not None else start()
        try:
            yield WorkerPool("dask", n, executor, f"Dask LocalCluster, {n} workers")
        except BaseException:
            quiet.enter_context(_dask_logs_silenced())
            if early is not None:
                early.close_local(stop=True)
            for cluster in clusters:
                stop_cluster_workers(cluster)
            raise
        if early is not None:
            early.close_local()


def cpu_seconds(children: bool = True) -> float:
    """CPU seconds (user + system) of this process, and of its reaped children if asked.

    Parameters
    ----------
    children : bool
        Add the children that have been waited for (pool workers once the pool is closed).

    Returns
    -------
    float
        [s].
    """
    import resource

    own = resource.getrusage(resource.RUSAGE_SELF)
    total = own.ru_utime + own.ru_stime
    if children:
        kids = resource.getrusage(resource.RUSAGE_CHILDREN)
        total += kids.ru_utime + kids.ru_stime
    return total
