"""Start-up of the command line stays light: ``import thrustdyn.cli.main``, ``thrustdyn --help``
and ``thrustdyn <command> --help`` load typer and the CLI modules, not the numerical stack
(issue 25: a cached command within 0.4 s of CPU, ``--help`` within 0.25 s). Each check runs in a
fresh interpreter, so a heavy module-level import anywhere on the start-up path fails it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src"
HEAVY = ("numpy", "scipy", "xarray", "pandas", "matplotlib", "dask", "tqdm")
"""Top-level packages that must not be imported when the command line starts (tqdm: its
version lookup imports importlib.metadata, a fifth of ``--help``; it loads with the first bar)."""

_PROBE = """
import json, sys
from thrustdyn.cli.main import app
argv = json.loads(sys.argv[1])
if argv:
    try:
        app(argv)
    except SystemExit:
        pass
heavy = json.loads(sys.argv[2])
print(json.dumps(sorted({m.split('.')[0] for m in sys.modules} & set(heavy))), file=sys.stderr)
"""


def heavy_modules_loaded(argv: list[str]) -> list[str]:
    """The heavy packages a fresh interpreter holds after importing the CLI and running argv."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(SRC), *filter(None, [os.environ.get("PYTHONPATH")])]))
    done = subprocess.run([sys.executable, "-c", _PROBE, json.dumps(argv), json.dumps(HEAVY)],
                          capture_output=True, text=True, env=env, check=True)
    return json.loads(done.stderr.strip().splitlines()[-1])


def test_the_probe_sees_a_heavy_import():
    # the probe can fail: `transient --help` lists the integrator registry, so it imports the
    # solvers (and numpy) on purpose
    assert "numpy" in heavy_modules_loaded(["transient", "--help"])


def test_importing_the_cli_loads_no_heavy_module():
    assert heavy_modules_loaded([]) == []


def test_help_loads_no_heavy_module():
    assert heavy_modules_loaded(["--help"]) == []


@pytest.mark.parametrize("command", [
    "run", "pad", "pad-stability", "curves", "frf", "modes", "campbell", "waterfall", "report",
    "study", "coupled", "limit-cycle",
])
def test_command_help_loads_no_heavy_module(command):
    assert heavy_modules_loaded([command, "--help"]) == []


def test_the_case_schema_loads_no_solver():
    # a cached command reads a case: the schema names the assembly's ground node, which must
    # not pull in the assembled system and the solvers behind it (about 0.4 s at start-up)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(SRC), *filter(None, [os.environ.get("PYTHONPATH")])]))
    probe = ("import sys, thrustdyn.case.schema; "
             "print(sorted(m for m in sys.modules if m.startswith(('thrustdyn.solvers', "
             "'thrustdyn.models.assembly.system', 'thrustdyn.models.axial'))))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env,
                          check=True)
    assert done.stdout.strip() == "[]"


CACHED_ALLOWED = ("numpy",)
"""What a cached command may load of HEAVY: the numbers themselves (the curves are read from a
verified .npz entry and interpolated with NumPy; no scipy, xarray or pandas)."""


@pytest.mark.parametrize("supply", [
    [],
    # a directed supply starving the sides: the starved branches' cache keys and the supply
    # check before any solve (issue 20; they loaded scipy through the pad solver and grid)
    ["--bearing", "decamillo-2", "--flow-l-min", "270", "--lubrication", "directed"],
], ids=["flooded", "directed"])
def test_a_cached_curves_command_loads_only_numpy(tmp_path, supply):
    # the first call solves the pads and fills the cache; the second reads it back
    argv = ["curves", "--positions", "7", "--isothermal", "--workers", "1", "--json", *supply]
    env = dict(os.environ, THRUSTDYN_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=os.pathsep.join(
        [str(SRC), *filter(None, [os.environ.get("PYTHONPATH")])]))
    first = subprocess.run([sys.executable, "-m", "thrustdyn.cli.main", *argv],
                           capture_output=True, text=True, env=env, check=True)
    assert list((tmp_path / "cache").glob("*.npz"))
    done = subprocess.run([sys.executable, "-c", _PROBE, json.dumps(argv), json.dumps(HEAVY)],
                          capture_output=True, text=True, env=env, check=True)
    assert done.stdout == first.stdout  # the same answer, from the cache
    assert sorted(set(json.loads(done.stderr.strip().splitlines()[-1])) - set(CACHED_ALLOWED)) \
        == []


_PROGRAM_PROBE = """
import gc, runpy, sys
sys.argv = ["thrustdyn"] + sys.argv[1:]
try:
    runpy.run_module("thrustdyn.cli.main", run_name="__main__")
except SystemExit:
    pass
commands = sorted(m for m in sys.modules if m.startswith("thrustdyn.cli.")
                  and m.rsplit(".", 1)[1] not in ("main", "common", "startup"))
print(gc.isenabled(), commands, file=sys.stderr)
"""


def _program(argv: list[str]) -> tuple[str, str]:
    """(what the program `python -m thrustdyn.cli.main argv` printed, and its probe line: the
    collector's state after it, the CLI command modules it imported)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(SRC), *filter(None, [os.environ.get("PYTHONPATH")])]), COLUMNS="100")
    done = subprocess.run([sys.executable, "-c", _PROGRAM_PROBE, *argv], capture_output=True,
                          text=True, env=env, check=True)
    return done.stdout, done.stderr.strip().splitlines()[-1]


def test_the_program_builds_only_the_command_it_runs():
    # `python -m thrustdyn.cli.main curves --help`: the curves module alone, the same help as
    # the application with every command
    out, probe = _program(["curves", "--help"])
    assert probe.endswith("['thrustdyn.cli.curves']")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(SRC), *filter(None, [os.environ.get("PYTHONPATH")])]), COLUMNS="100")
    full = subprocess.run(
        [sys.executable, "-c", "import sys; sys.argv[0] = 'thrustdyn'; "
                               "from thrustdyn.cli.main import app; app()", "curves", "--help"],
        capture_output=True, text=True, env=env, check=True)
    assert out.split("Usage:")[1] == full.stdout.split("Usage:")[1]
    _, probe = _program(["--help"])  # no command named: every command (the listing)
    assert "'thrustdyn.cli.run'" in probe and "'thrustdyn.cli.ssv'" in probe


def test_the_program_resumes_the_collector_when_a_command_runs():
    # paused for the start-up (cli/startup.py), on again once a command starts
    _, probe = _program(["curves", "--speed-rpm", "1e308"])  # refused once it runs
    assert probe.startswith("True")
    _, probe = _program(["--help"])  # no command ran: the process ends with it paused
    assert probe.startswith("False")


_END_PROBE = """
import atexit, sys
from thrustdyn.cli.startup import run_program, skip_teardown

class Teardown:
    def __del__(self):  # runs in the interpreter's teardown of this module's globals
        sys.stderr.write("teardown\\n")

kept = Teardown()

def app():
    atexit.register(lambda: sys.stderr.write("hook\\n"))
    if sys.argv[1] == "skip":
        skip_teardown()
    sys.stdout.write("out")  # unflushed: the end flushes it
    raise SystemExit(int(sys.argv[2]))

run_program(app)
"""


@pytest.mark.parametrize("skip", [True, False])
def test_the_program_ends_without_teardown_when_its_command_asks(skip):
    # skip_teardown (the study command): the command's exit hooks run, its output is
    # flushed, its status kept, and the interpreter's teardown is skipped; otherwise the
    # usual end, the teardown included
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(SRC), *filter(None, [os.environ.get("PYTHONPATH")])]))
    done = subprocess.run([sys.executable, "-c", _END_PROBE, "skip" if skip else "keep", "3"],
                          capture_output=True, text=True, env=env)
    assert done.returncode == 3 and done.stdout == "out"
    assert "hook" in done.stderr
    assert ("teardown" in done.stderr) is not skip
