"""Test support: fault injection through the point engine's hook (a killed worker).

``THRUSTDYN_POINT_HOOK=support.faults:kill_worker`` makes the point engine
(thrustdyn.studies.point_engine) call :func:`kill_worker` before every point; it reads
:data:`KILL_ENV`:

- ``INDEX:FILE``: the worker process about to compute point INDEX exits at once (``os._exit``,
  no clean-up, as a killed or crashed worker) if FILE does not exist yet, after creating it
  with its pid, so the recomputed point succeeds;
- ``INDEX``: it exits every time.

Only in worker processes (never in the test's own process, a serial run). Unset: no effect.
"""

from __future__ import annotations

import multiprocessing
import os

from thrustdyn.studies.point_engine import POINT_HOOK_ENV

KILL_ENV = "THRUSTDYN_TEST_KILL"
"""Which point's worker dies (``INDEX`` or ``INDEX:FILE``)."""

HOOK = "support.faults:kill_worker"
"""The value of THRUSTDYN_POINT_HOOK that installs :func:`kill_worker`."""


def kill_worker(index: int, key: str) -> None:
    """Exit this worker process abruptly before it computes point ``index`` (see the module)."""
    spec = os.environ.get(KILL_ENV)
    if not spec or multiprocessing.parent_process() is None:  # serial: the test's process
        return
    target, _, marker = spec.partition(":")
    if target.strip() != str(index):
        return
    if marker:
        try:
            fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            return
        os.write(fd, f"{os.getpid()}\n".encode())
        os.close(fd)
    os._exit(70)


def kill_point(monkeypatch, spec: str) -> None:
    """Install the hook for a test: the worker of point ``spec`` (``INDEX[:FILE]``) dies."""
    monkeypatch.setenv(POINT_HOOK_ENV, HOOK)
    monkeypatch.setenv(KILL_ENV, spec)
