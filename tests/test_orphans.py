"""Workers die with their parent whatever kills it: SIGKILL of the main process of a
``curves`` or ``study`` run with its pool up (local processes, a Dask LocalCluster) leaves no
descendant within 5 s; SIGTERM stops a run as Ctrl-C does (one line, no descendant)."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

psutil = pytest.importorskip("psutil")

SRC = str(Path(__file__).resolve().parents[1] / "src")
STUDY = '''
case = "decamillo-rig"
outputs = ["static_min_film_um"]
[grid]
"operating.speed_rpm" = [9000.0, 9500.0, 10000.0, 10500.0]
[settings]
n_positions = 201
'''


def _start(tmp_path, *args):
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", ""),
           "THRUSTDYN_CACHE_DIR": str(tmp_path / "cache")}
    return subprocess.Popen([sys.executable, "-c", _AS_FROM_A_SHELL, sys.executable, "-m",
                             "thrustdyn.cli.main", *args], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


_AS_FROM_A_SHELL = ("import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
                    "signal.signal(signal.SIGTERM, signal.SIG_DFL); "
                    "signal.pthread_sigmask(signal.SIG_UNBLOCK, "
                    "{signal.SIGINT, signal.SIGTERM}); "
                    "os.execv(sys.argv[1], sys.argv[1:])")
"""The command starts (same pid, through exec) with the default Ctrl-C and SIGTERM
dispositions and neither signal blocked, as from a shell: an ignored disposition or a blocked
mask the test process may carry (exec keeps both: Python then installs no KeyboardInterrupt
handler, or the signal stays pending) is not what these tests are about."""


def _signal_state(pid="self") -> str:
    """A process's blocked, ignored and caught signal masks (Linux /proc), for the failure
    messages (SIGINT is bit 2, 0x2; SIGTERM bit 15, 0x4000)."""
    try:
        lines = Path(f"/proc/{pid}/status").read_text().splitlines()
    except OSError:
        return "signal masks: unknown"
    return ", ".join(line.replace("\t", " ") for line in lines
                     if line.startswith(("SigBlk", "SigIgn", "SigCgt")))


def _wait_for_workers(process, n, limit_s=120.0):
    """The process's descendants once it has at least n (its pool is up)."""
    parent = psutil.Process(process.pid)
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail(f"the run ended before its pool was up: {process.stderr.read()}")
        kids = parent.children(recursive=True)
        if len(kids) >= n:
            return kids
        time.sleep(0.1)
    pytest.fail("no pool within the time limit")


def _left_after(descendants, limit_s=5.0):
    """The descendants still alive limit_s after the kill."""
    gone, alive = psutil.wait_procs(descendants, timeout=limit_s)
    for p in alive:  # clean up what the test found
        p.kill()
    return alive


def _runs(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(STUDY)
    return {
        "curves": ["curves", "--positions", "201", "--workers", "2", "--no-tilting"],
        "study": ["study", str(study), "--out", str(tmp_path / "out"), "--workers", "2",
                  "--no-figures"],
        "study-dask": ["study", str(study), "--out", str(tmp_path / "out"), "--dask", "local:2",
                       "--no-figures"],
    }


@pytest.mark.parametrize("run", ["curves", "study", "study-dask"])
def test_sigkill_of_the_main_process_leaves_no_worker(tmp_path, run):
    if run == "study-dask":
        pytest.importorskip("distributed")
    process = _start(tmp_path, *_runs(tmp_path)[run])
    try:
        kids = _wait_for_workers(process, 2)
        process.kill()
        process.wait()
        assert _left_after(kids) == []
    finally:
        if process.poll() is None:
            process.kill()


@pytest.mark.parametrize("run", ["curves", "study"])
def test_sigterm_stops_the_run_as_ctrl_c_does(tmp_path, run):
    process = _start(tmp_path, *_runs(tmp_path)[run])
    try:
        kids = _wait_for_workers(process, 2)
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=30)
        assert process.returncode == 143, stderr
        lines = [line for line in stderr.splitlines() if line.strip() and "%" not in line]
        assert lines and lines[-1].startswith("interrupted:"), stderr
        assert "Traceback" not in stderr
        assert _left_after(kids) == []
    finally:
        if process.poll() is None:
            process.kill()


@pytest.mark.parametrize("run", ["study", "study-dask"])
def test_ctrl_c_of_a_study_is_one_line(tmp_path, run):
    """Ctrl-C (SIGINT to the terminal's process group: the workers get it too) prints one
    line, no worker traceback, and leaves no descendant."""
    if run == "study-dask":
        pytest.importorskip("distributed")
    process = _start(tmp_path, *_runs(tmp_path)[run])
    try:
        kids = _wait_for_workers(process, 2)
        time.sleep(1.0)  # the workers are computing
        masks = _signal_state(process.pid)
        os.killpg(process.pid, signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
        assert process.returncode == 130, (f"{stderr}\n(the command before Ctrl-C: {masks}; "
                                           f"the test process: {_signal_state()})")
        lines = [line for line in stderr.splitlines() if line.strip() and "%|" not in line
                 and not re.match(r"^[^:]+: (started, \d+ steps|\d+ of \d+ steps)", line)]
        # (a bar on a terminal, the plain progress lines elsewhere: lines of their own)
        assert len(lines) == 1 and lines[0].startswith("interrupted:"), stderr
        assert _left_after(kids) == []
    finally:
        if process.poll() is None:
            process.kill()
