"""`thrustdyn study`'s end: the garbage collector's objects are frozen at the interpreter's
exit (its final collections would walk the whole scientific stack), registered once."""

from __future__ import annotations

import gc
import subprocess
import sys

from thrustdyn.cli import study as study_cli


def test_the_exit_freeze_is_registered_once(monkeypatch):
    registered = []
    monkeypatch.setattr("atexit.register", registered.append)
    monkeypatch.setattr(study_cli, "_EXIT_FREEZE", [])
    study_cli.freeze_at_exit()
    study_cli.freeze_at_exit()
    assert registered == [gc.freeze]


def test_the_exit_freeze_runs_at_exit_and_the_output_is_whole():
    """In a fresh interpreter: nothing is frozen while the program runs, the objects are
    frozen at exit (an exit hook registered before it runs after it: last in, first out), and
    what was printed is all there."""
    code = ("import atexit, gc; from thrustdyn.cli.study import freeze_at_exit; "
            "atexit.register(lambda: print('at exit', gc.get_freeze_count() > 0)); "
            "freeze_at_exit(); print('running', gc.get_freeze_count()); print('x' * 100000)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    assert out == ["running 0", "x" * 100000, "at exit True"]
