"""The pool path's edges: a --dask address where something other than a Dask scheduler
listens is a bounded one-line error; a real scheduler passes the probe."""

from __future__ import annotations

import socket
import threading

import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.errors import InputError
from thrustdyn.processes import open_pool, probe_scheduler

pytest.importorskip("distributed")


class PlainServer:
    """A TCP server on 127.0.0.1 that is not a scheduler: it says nothing, or sends an HTTP
    reply (whose first 8 bytes read as a frame length of 3.07 EiB), or hangs up."""

    def __init__(self, behaviour: str):
        self.behaviour = behaviour
        self.socket = socket.socket()
        self.socket.bind(("127.0.0.1", 0))
        self.socket.listen(8)
        self.address = f"tcp://127.0.0.1:{self.socket.getsockname()[1]}"
        self.held = []
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        while True:
            try:
                conn, _ = self.socket.accept()
            except OSError:
                return
            if self.behaviour == "http":
                conn.sendall(b"HTTP/1.1 400 Bad Request\r\n\r\n" * 4)
            if self.behaviour == "hang-up":
                conn.close()
            else:
                self.held.append(conn)

    def close(self):
        for conn in self.held:
            conn.close()
        self.socket.close()


@pytest.fixture
def server(request):
    s = PlainServer(request.param)
    yield s
    s.close()


@pytest.mark.parametrize("server", ["silent", "http", "hang-up"], indirect=True)
def test_a_server_that_is_not_a_scheduler_is_an_input_error(server):
    with pytest.raises(InputError, match="not a Dask scheduler") as caught:
        with open_pool(dask=server.address, connect_timeout_s=1.0):
            pass
    assert caught.value.field == "--dask"


@pytest.mark.parametrize("server", ["http"], indirect=True)
def test_the_study_command_says_it_in_one_line(tmp_path, server):
    path = tmp_path / "study.toml"
    path.write_text('case = "decamillo-rig"\noutputs = ["static_min_film_um"]\n[grid]\n'
                    '"operating.speed_rpm" = [9000.0]\n')
    result = CliRunner().invoke(app, ["study", str(path), "--out", str(tmp_path / "out"),
                                      "--dask", server.address])
    assert result.exit_code == 2
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "not a Dask scheduler" in lines[0] and server.address in lines[0]


def test_a_scheduler_passes_the_probe():
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster:
        probe_scheduler(cluster.scheduler_address, 5.0)
        with open_pool(dask=cluster.scheduler_address) as pool:
            got = []
            pool.run(abs, [-2, 3], lambda i, value, report: got.append((i, value)))
        assert sorted(got) == [(0, 2), (1, 3)]


def _spin(n: int) -> int:
    return sum(i * i for i in range(n))


def test_a_serial_pool_counts_only_the_runs_cpu_as_its_workers_process_cpu():
    # the serial pool's worker is this process: its CPU before the run (imports, earlier work)
    # must not show as the worker's warm-up
    import time

    _spin(2_000_000)
    before = time.process_time()
    reports = []
    with open_pool(workers=1) as pool:
        pool.run(_spin, [200_000, 200_000], lambda i, value, report: reports.append(report))
    spent = time.process_time() - before
    assert before > 0.0
    assert reports[-1]["process_cpu_s"] <= spent
    assert reports[-1]["process_cpu_s"] >= sum(r["cpu_s"] for r in reports) - 1e-9


def test_a_stopped_pool_leaves_no_live_manager_in_the_exit_hook():
    """stop_pool: the interpreter's exit hook of concurrent.futures writes to the wake-up pipe
    of every manager thread it lists, which a manager closes as it ends (a traceback at exit
    in Python < 3.12 when they race): after a stop, a manager still alive is not listed."""
    import concurrent.futures.process as cfp
    import time

    from thrustdyn.processes import _forget_exit_wakeup, process_pool, stop_pool

    pool = process_pool(2)
    futures = [pool.submit(time.sleep, 5.0) for _ in range(2)]
    manager = pool._executor_manager_thread
    assert manager in cfp._threads_wakeups
    stop_pool(pool, futures)
    assert not manager.is_alive() or manager not in cfp._threads_wakeups
    _forget_exit_wakeup(manager)  # and forgetting one twice (or one already gone) is harmless
    assert manager not in cfp._threads_wakeups


def test_fork_is_safe_only_with_idle_threads(monkeypatch):
    import time

    from thrustdyn.processes import fork_is_safe

    me = threading.current_thread()
    running = [me]  # the threads fork_is_safe sees (others the test process runs left out)
    monkeypatch.setattr(threading, "enumerate", lambda: list(running))
    assert fork_is_safe()  # the calling thread alone
    stop = threading.Event()
    other = threading.Thread(target=stop.wait, daemon=True)
    other.start()
    running.append(other)
    try:
        assert not fork_is_safe()  # a thread of unknown state
    finally:
        stop.set()
        other.join()
        running.remove(other)
    utils = pytest.importorskip("distributed.utils")
    release = threading.Event()
    busy = utils._offload_executor.submit(release.wait)
    running.extend(utils._offload_executor._threads)
    try:
        assert not fork_is_safe()  # Dask's offload thread in a task
    finally:
        release.set()
        busy.result()
    deadline = time.monotonic() + 5.0
    while not fork_is_safe() and time.monotonic() < deadline:  # it marks itself idle after
        time.sleep(0.01)
    assert fork_is_safe()  # its thread idle on an empty queue



def test_fork_is_safe_once_dask_offload_thread_idles_after_more_submissions_than_threads(
        monkeypatch):
    """Dask's offload thread idle after work items submitted while it was busy: its idle
    semaphore then counts more than its one thread (the state a LocalCluster's close left,
    which the semaphore check read as busy for ever), and the check still sees it idle."""
    import time

    from thrustdyn.processes import fork_is_safe

    utils = pytest.importorskip("distributed.utils")
    offload = utils._offload_executor
    running = [threading.current_thread()]
    monkeypatch.setattr(threading, "enumerate", lambda: list(running))
    release = threading.Event()
    items = [offload.submit(release.wait)] + [offload.submit(time.sleep, 0) for _ in range(3)]
    running.extend(offload._threads)
    try:
        assert not fork_is_safe()  # busy
    finally:
        release.set()
        for item in items:
            item.result()
    assert len(offload._threads) == 1 and offload._idle_semaphore._value > 1
    assert fork_is_safe(wait_s=5.0)


def test_fork_is_safe_waits_for_dask_offload_thread_to_go_idle(monkeypatch):
    """With ``wait_s`` the check waits for Dask's offload thread to finish its last task and
    mark itself idle (the race after a client closes), and gives up on a thread that stays
    busy after the wait."""
    import time

    from thrustdyn.processes import fork_is_safe

    utils = pytest.importorskip("distributed.utils")
    running = [threading.current_thread()]
    monkeypatch.setattr(threading, "enumerate", lambda: list(running))
    release = threading.Event()
    busy = utils._offload_executor.submit(release.wait)
    running.extend(utils._offload_executor._threads)
    try:
        t0 = time.monotonic()
        assert not fork_is_safe(wait_s=0.05)  # still busy after the wait
        assert time.monotonic() - t0 >= 0.05
        threading.Timer(0.1, release.set).start()  # finishes while the check waits
        assert fork_is_safe(wait_s=5.0)
    finally:
        release.set()
        busy.result()


_WARMED: list = []


def _warm_flag() -> None:
    _WARMED.append(True)


def _pid_and_flag(_task):
    import os

    return os.getpid(), bool(_WARMED)


def _fail_on_odd(task):
    if task % 2:
        raise InputError("task", task, "odd")
    return task


def test_a_shared_pool_serves_every_open_pool_of_its_size_with_the_same_workers():
    """shared_pool: the open_pools of the same size inside get its pool (the same worker
    processes, forked once, after its warm-up, which they inherit), not one closed per call;
    serial stays serial; a task's error keeps its type and leaves the pool usable."""
    import os

    from thrustdyn.processes import shared_pool

    _WARMED.clear()
    pids = []
    with shared_pool(2, warm=_warm_flag) as shared:
        assert not _WARMED  # warmed at the first use, not before
        for _ in range(2):
            with open_pool(2) as pool:
                assert pool is shared
                out = []
                pool.run(_pid_and_flag, range(4), lambda i, value, report: out.append(value))
            pids.append({pid for pid, _ in out})
            assert all(flag for _, flag in out)  # the workers forked after the warm-up
        assert _WARMED == [True]  # once
        with open_pool(1) as serial:
            assert serial.kind == "serial"
        with pytest.raises(InputError, match="odd"):
            with open_pool(2) as pool:
                pool.run(_fail_on_odd, [0, 1, 2], lambda *a: None)
        with open_pool(2) as pool:
            got = []
            pool.run(_fail_on_odd, [0, 2, 4], lambda i, value, report: got.append(value))
            assert sorted(got) == [0, 2, 4]
        assert not shared.executor._shutdown_thread
        workers = set(shared.executor._processes)  # forked once: the same two processes
    assert len(workers) == 2 and pids[0] | pids[1] <= workers and os.getpid() not in workers
    assert shared.executor._shutdown_thread  # closed with the shared_pool
    with shared_pool(1) as none:
        assert none is None


def _where(task):
    """(task, 'dask' in a Dask worker else 'local', pid); with task 'die', a process that is
    not a Dask worker exits at once (a lost worker)."""
    import os

    try:
        from distributed import get_worker

        get_worker()
        kind = "dask"
    except (ImportError, ValueError):
        kind = "local"
    if task == "die" and kind == "local":
        os._exit(70)
    return task, kind, os.getpid()


def test_an_early_start_runs_the_first_task_locally_while_the_cluster_starts():
    """``early_start``: the first task on a local process, forked at the first submission
    (the cluster not started before it), every later one on the cluster's workers; a pool
    that runs no task starts no cluster."""
    import os

    from thrustdyn.processes import EarlyStartExecutor

    with open_pool(dask="local:2", early_start=True) as pool:
        assert isinstance(pool.executor, EarlyStartExecutor)
        assert not pool.executor.started and pool.executor.local is None
        got = {}
        pool.run(_where, list(range(6)), lambda i, value, report: got.update({i: value}))
        assert pool.executor.started
    assert sorted(got) == list(range(6)) and all(got[i][0] == i for i in got)
    assert got[0][1] == "local" and got[0][2] != os.getpid()
    assert all(got[i][1] == "dask" for i in range(1, 6))
    with open_pool(dask="local:2", early_start=True) as pool:
        pass
    assert not pool.executor.started


def test_an_early_start_s_lost_local_process_hands_its_task_to_the_cluster():
    """The local process dies in the first task: that task runs again on the cluster."""
    with open_pool(dask="local:2", early_start=True) as pool:
        got = {}
        pool.run(_where, ["die", "b"], lambda i, value, report: got.update({i: value}))
    assert got[0][:2] == ("die", "dask") and got[1][:2] == ("b", "dask")


def test_collection_paused_restores_the_collector_as_it_was():
    import gc

    from thrustdyn.processes import collection_paused

    assert gc.isenabled()
    with pytest.raises(RuntimeError):
        with collection_paused():
            assert not gc.isenabled()
            raise RuntimeError("an import failed")
    assert gc.isenabled()
    gc.disable()
    try:
        with collection_paused():
            assert not gc.isenabled()
        assert not gc.isenabled()  # it was off: it stays off
    finally:
        gc.enable()


def test_the_job_collector_threshold_is_raised_inside_and_restored():
    import gc

    from thrustdyn.processes import young_generation_threshold

    before = gc.get_threshold()
    with young_generation_threshold(before[0] + 5000):
        assert gc.get_threshold() == (before[0] + 5000, *before[1:])
    assert gc.get_threshold() == before
    with pytest.raises(RuntimeError), young_generation_threshold(before[0] + 1):
        raise RuntimeError("a stage fails")
    assert gc.get_threshold() == before
