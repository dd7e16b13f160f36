"""Benchmark of `thrustdyn study`: the same grid on one process, on two local processes and on a
Dask LocalCluster of two single-threaded worker processes.

The grid: the decamillo-rig case (both bearings, THD pad solver), clearance 400/500/600/700 µm
× inlet temperature 45/50/55/60 °C (16 points, 32 distinct bearing curves of 11 positions,
the size of the 16-point sweep of the issue), outputs
natural frequency, damping ratio, crest frequency and amplitude (harmonic balance over
60-270 Hz). Every run starts from an empty bearing cache and an empty store, so each computes
all curves and responses. Wall times include starting the executor (process pool / cluster);
the LocalCluster's start-up alone is reported too. CPU seconds are those of this process and
its reaped children (pool workers; the cluster's worker processes once they are closed), with
the machine's 1-minute load average before each run: on a busy 2-core machine the speed-ups
are bounded by the free cores. The modules a point needs are imported before the first run, so
no configuration is charged the imports the others inherit. Each configuration runs 3 times,
interleaved with the others (a shared virtual machine's speed drifts); its fastest run is kept.

Targets (issue 15): the Dask path within 10 % of local processes, both >= 1.8x serial.

The whole command (issue 25 item 6): `thrustdyn study` run as a command (a fresh interpreter:
start-up, imports, the study, the pool, the tasks, the records, study.nc and the figures) on
the same grid, serial, 2 local processes and a 2-worker LocalCluster, from an empty cache, the
configurations interleaved, thrustdyn's byte code cached as an installed package has it
(compiled once before the runs, as in ``bench_startup``). On a shared machine the wall
clock says how busy the machine was, not what two idle cores give, so the speed-up is
computed from CPU seconds: the command's CPU (its process and every reaped descendant) and
its `--json` `schedule`, which splits the client's CPU at the first submission, the last
result and the end of the figures
(``client_cpu_at_start_s``, ``client_cpu_at_last_result_s``, ``client_cpu_at_end_s``,
``client_cpu_at_done_s``). On N idle cores a run takes

    W_N = before + max(makespan_N, (tasks + beside) / N) + after,

with ``before`` the client's CPU up to the first task (start-up, imports, study, pool),
``after`` its CPU after the last result (the run's tail where it was not done by then: its
thread runs while no task is left; Dataset, study.nc, figures; the longest of the
forked figure processes, ``figures_cpu_s``, where they draw them; the exit): the serial parts,
on the critical path; ``makespan_N`` the tasks' CPU replayed on the N workers in the pool's order
(``task_cpu_s / ideal_speedup``); ``beside`` what runs alongside the tasks (the client's
records, the workers' and Dask's own threads: the command's CPU minus the client's and the
tasks'). The serial run takes W_1 = its CPU (one core does everything). The achievable
speed-up is W_1 / W_N, with the serial fraction (before + after) / W_1. The wall-clock speed-up
is printed beside it with the load. The built-in Monte Carlo's task CPU per point is measured
on its 48 samples, serial, in this process, the runs of its shared side tables included
(target: <= 0.5 s), and its outputs are compared with its first samples' own pad solves.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

STUDY = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz", "damping_ratio", "crest_frequency_Hz", "crest_amplitude_um"]
[grid]
"bearings.clearance_um" = [400.0, 500.0, 600.0, 700.0]
"operating.inlet_temperature_C" = [45.0, 50.0, 55.0, 60.0]
[settings]
n_positions = 11
'''


ROUNDS = int(os.environ.get("THRUSTDYN_BENCH_STUDY_ROUNDS", "3"))
"""Interleaved rounds of the in-process runs (the best wall of each configuration is kept)."""


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _one(study, **runner) -> dict:
    """One run from an empty cache and store: wall, CPU (self + reaped children), load
    average before and after, and the run's schedule (task CPU, idle, critical path)."""
    from thrustdyn.studies.results import run_study

    with tempfile.TemporaryDirectory() as tmp:
        load = os.getloadavg()[0]
        cpu0, t0 = _cpu(), time.perf_counter()
        result = run_study(study, Path(tmp) / "out", cache_dir=str(Path(tmp) / "cache"),
                           **runner)
        wall = time.perf_counter() - t0
        return {"wall": wall, "cpu": _cpu() - cpu0, "load_before": load,
                "load_after": os.getloadavg()[0], "result": result}


def _cluster_start() -> float:
    from thrustdyn.processes import open_pool

    t0 = time.perf_counter()
    with open_pool(dask="local:2"):
        started = time.perf_counter() - t0
    return started


def _schedule_note(schedule: dict, serial: bool = False) -> str:
    workers = schedule.get("workers", {})
    idle = ", ".join(f"{w['idle_s']:.2f}" for w in workers.values())
    # serial: the client is the worker, its CPU outside the tasks is no worker's warm-up
    warm = "n/a (serial: the tasks run in the client)" if serial else \
        "[" + ", ".join(f"{w['warmup_cpu_s']:.2f}" for w in workers.values()) + "] s"
    return (f"task CPU {schedule['task_cpu_s']:.2f} s (longest {schedule['longest_task_cpu_s']:.2f}), "
            f"ideal speed-up {schedule['ideal_speedup']:.2f}x, critical path "
            f"{schedule['critical_path_s']:.2f} s of {schedule['wall_s']:.2f} s, idle per worker "
            f"[{idle}] s, warm-up CPU per worker {warm}, client CPU "
            f"{schedule['parent_cpu_s']:.2f} s")


MC_SAMPLES = 48
"""Samples of the built-in Monte Carlo measured (its own: the shared side tables are solved
once for all of them, so fewer samples would charge each more)."""

MC_CHECKED = 4
"""Samples of the built-in Monte Carlo also computed on their own pad solves (no shared side
tables, the tilting stiffness from the tilted pads): the accuracy of the shared tables."""

CORES = 2
"""Idle cores the achievable speed-up is computed for."""


SRC = Path(__file__).resolve().parent.parent / "src"
"""The sources the commands run."""


def _command_env(cache: Path) -> dict:
    """The environment of a whole command: byte code cached as an installed package has it
    (``PYTHONDONTWRITEBYTECODE`` dropped; thrustdyn's compiled once by
    :func:`_compile_sources`, into its ``__pycache__`` folders), as ``bench_startup`` does:
    otherwise every command compiles thrustdyn's sources again (about 0.3 s of CPU before the
    first task) and that serial part would be the compiler's."""
    from bench_startup import command_env

    return command_env(SRC, cache)


def _compile_sources(tmp: Path) -> None:
    """thrustdyn's byte code, once before the commands (:func:`_command_env`), untimed."""
    from bench_startup import compile_sources

    compile_sources(SRC, tmp / "cache-compile")


def _command(study_file: Path, tmp: Path, tag: str, args: list[str]) -> dict:
    """One `thrustdyn study` command in a fresh interpreter from an empty cache and folder
    (byte code cached, :func:`_command_env`): wall, CPU (the process and its reaped
    descendants), load before and after, its JSON."""
    out, cache = tmp / f"out-{tag}", tmp / f"cache-{tag}"
    env = _command_env(cache)
    load = os.getloadavg()[0]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "thrustdyn.cli.main", "study", str(study_file),
                           "--out", str(out), "--json", *args], env=env, check=True,
                          capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall": wall, "cpu": cpu, "load_before": load, "load_after": os.getloadavg()[0],
            "result": json.loads(done.stdout)}


def idle_wall(one: dict, n_cores: int = CORES) -> dict:
    """The command's wall time on ``n_cores`` idle cores from its CPU seconds (module
    docstring): W = before + max(makespan, (tasks + beside) / n) + after; a serial run: its CPU.

    Parameters
    ----------
    one : dict
        A :func:`_command` result.
    n_cores : int
        Idle cores.

    Returns
    -------
    dict
        ``wall_s`` (W [s]), ``before_s``, ``after_s`` (the serial parts [s]: after the last
        result, with the exit), ``tasks_s``, ``makespan_s``, ``beside_s`` [s].
    """
    s = one["result"]["schedule"]
    before = s["client_cpu_at_start_s"]
    tasks = s["task_cpu_s"]
    workers_extra = sum(w["warmup_cpu_s"] for w in s["workers"].values())
    serial = one["result"]["runner"] == "serial"
    if serial:
        workers_extra = 0.0  # the client is the worker: its CPU outside tasks is below
    # after the last result: the Dataset, study.nc, figures, then the JSON and the exit
    # (the command's CPU not accounted for by the client or the workers' tasks: counted as
    # serial, the conservative side; Dask's nannies are in it)
    figures = s.get("figures_cpu_s", [])  # the forked figure processes, side by side
    # the tail's CPU after the last result: serial (no task left; absent before the key was)
    last = s.get("client_cpu_at_last_result_s", s["client_cpu_at_end_s"])
    after = (s["client_cpu_at_done_s"] - last) + max(figures, default=0.0) \
        + max(one["cpu"] - s["client_cpu_at_done_s"] - tasks - workers_extra - sum(figures), 0.0)
    if serial:
        beside = s["client_cpu_at_end_s"] - s["client_cpu_at_start_s"] - tasks
        return {"wall_s": one["cpu"], "before_s": before, "after_s": after, "tasks_s": tasks,
                "makespan_s": tasks, "beside_s": beside}
    beside = (last - s["client_cpu_at_start_s"]) + workers_extra
    makespan = tasks / s["ideal_speedup"]
    wall = before + max(makespan, (tasks + beside) / n_cores) + after
    return {"wall_s": wall, "before_s": before, "after_s": after, "tasks_s": tasks,
            "makespan_s": makespan, "beside_s": beside}


ROUNDS_ENV = "THRUSTDYN_BENCH_STUDY_ROUNDS"
"""Environment variable: interleaved rounds of the whole-command runs (default 2)."""
MC_SAMPLES_ENV = "THRUSTDYN_BENCH_STUDY_MC_SAMPLES"
"""Environment variable: samples of the built-in Monte Carlo run as a whole command (default
48, the built-in study's own)."""


def _builtin_monte_carlo_text(samples: int) -> str:
    import tomllib
    from importlib import resources

    text = resources.files("thrustdyn.studies").joinpath("builtin",
                                                         "rig-tolerances.toml").read_text()
    assert "samples = 48\n" in text and tomllib.loads(text)["monte_carlo"]["samples"] == 48
    return text.replace("samples = 48\n", f"samples = {samples}\n")


def command_rows(studies: dict | None = None, rounds: int | None = None) -> list[dict]:
    """The whole-command rows: per study and configuration (the least CPU of ``rounds``
    interleaved runs), the command's CPU and its serial parts, and per study the speed-up
    computed for 2 idle cores, the wall-clock one beside it.

    The serial run's W1 is scaled by the ratio of the tasks' CPU of the compared run to its
    own (the same tasks: the machine's speed drifts between runs on a shared host)."""
    rounds = rounds or int(os.environ.get(ROUNDS_ENV, "2"))
    if studies is None:
        samples = int(os.environ.get(MC_SAMPLES_ENV, "48"))
        studies = {"16-point grid": STUDY,
                   f"built-in Monte Carlo ({samples} samples)": _builtin_monte_carlo_text(samples)}
    runs = {"serial (1 process)": ["--workers", "1"],
            "2 local processes": ["--workers", "2"],
            "Dask LocalCluster, 2 workers": ["--dask", "local:2"]}
    rows = []
    with tempfile.TemporaryDirectory(prefix="thrustdyn-bench-study-") as tmp:
        tmp = Path(tmp)
        _compile_sources(tmp)
        for k, (what, text) in enumerate(studies.items()):
            study_file = tmp / f"study-{k}.toml"
            study_file.write_text(text)
            got: dict = {}
            for r in range(rounds):
                for label, args in runs.items():
                    one = _command(study_file, tmp, f"{k}-{r}-{args[-1]}", args)
                    if label not in got or one["cpu"] < got[label]["cpu"]:
                        got[label] = one
            rows += _command_rows(what, got)
    return rows


def _command_rows(what: str, got: dict) -> list[dict]:
    rows = []
    serial = got["serial (1 process)"]
    w1 = idle_wall(serial)
    for label, one in got.items():
        w = idle_wall(one)
        rows.append({"name": f"`thrustdyn study` command, {what}, {label}: CPU",
                     "value": one["cpu"], "unit": "s CPU", "cpu_s": one["cpu"], "target": "-",
                     "note": f"wall {one['wall']:.2f} s at load {one['load_before']:.2f} / "
                             f"{one['load_after']:.2f}; serial parts: start-up to the first "
                             f"task {w['before_s']:.2f} s, after the last result (Dataset, "
                             f"study.nc, figures, exit) {w['after_s']:.2f} s; tasks "
                             f"{w['tasks_s']:.2f} s (makespan on the workers "
                             f"{w['makespan_s']:.2f} s); beside the tasks {w['beside_s']:.2f} s; "
                             f"on {CORES} idle cores {w['wall_s']:.2f} s"})
    for label, key in (("2 local processes", "25.6-local"),
                       ("Dask LocalCluster, 2 workers", "25.6-dask")):
        one = got[label]
        w = idle_wall(one)
        drift = w["tasks_s"] / w1["tasks_s"]
        serial_parts = (w["before_s"] + w["after_s"]) / (w1["wall_s"] * drift)
        rows.append({"name": f"`thrustdyn study` command, {what}, speed-up on {CORES} idle "
                             f"cores, {label}, from CPU seconds",
                     "value": w1["wall_s"] * drift / w["wall_s"], "unit": "x",
                     "target": ">= 1.8", "target_id": key,
                     "note": f"W1 {w1['wall_s']:.2f} s (serial run) x {drift:.3f} (its tasks' "
                             f"CPU here over there: the host's drift) / W2 {w['wall_s']:.2f} s; "
                             f"serial fraction {serial_parts:.3f} (start-up "
                             f"{w['before_s']:.2f} s + after the run {w['after_s']:.2f} s); "
                             f"unscaled {w1['wall_s'] / w['wall_s']:.2f}x; wall-clock "
                             f"{serial['wall'] / one['wall']:.2f}x at load "
                             f"{serial['load_before']:.2f} / {one['load_before']:.2f} (a shared "
                             f"machine's wall is not an idle one's)"})
    return rows


def _own_solves_text(text: str) -> str:
    """The built-in Monte Carlo without its shared side tables: every sample's own pad solves
    and the tilting stiffness from the tilted pads (the code before issue 25 item 6)."""
    for line in ("table_temperatures = 5\n", 'tilting_stiffness = "first order"\n'):
        assert line in text
    return text.replace("table_temperatures = 5\n", "table_temperatures = 0\n").replace(
        'tilting_stiffness = "first order"\n', 'tilting_stiffness = "tilted pads"\n')


def monte_carlo_rows(samples: int = MC_SAMPLES, checked: int = MC_CHECKED) -> list[dict]:
    """Task CPU per point of the built-in Monte Carlo (``rig-tolerances``) with ``samples``
    samples, serial, from an empty cache (the shared side tables' runs included), and the
    largest relative difference of its outputs from the same samples' own pad solves over
    the first ``checked`` samples (their task CPU per point beside it)."""
    import tomllib

    import numpy as np

    from thrustdyn.studies.execution import run_points
    from thrustdyn.studies.study_file import parse_study

    text = _builtin_monte_carlo_text(samples)
    study = parse_study(tomllib.loads(text), "rig-tolerances")
    one = _one(study, workers=1)
    task_cpu = one["result"]["schedule"]["task_cpu_s"]
    own = parse_study(tomllib.loads(_own_solves_text(text)), "rig-tolerances")
    with tempfile.TemporaryDirectory() as tmp:
        load = os.getloadavg()[0]
        run = run_points(own, Path(tmp) / "points", workers=1, cache_dir=str(Path(tmp) / "c"),
                         only=list(range(checked)))
    worst, where = 0.0, ""
    ds = one["result"]["dataset"]
    for record in run.records:
        i = record["index"]
        for name, value in record["outputs"].items():
            a = np.asarray(ds[name].isel(sample=i).values, dtype=float)
            b = np.asarray(value, dtype=float)
            scale = np.maximum(np.abs(b), 1e-300)
            d = float(np.nanmax(np.abs(a - b) / scale)) if np.isfinite(b).any() else 0.0
            if d > worst:
                worst, where = d, f"{name} at sample {i}"
    own_cpu = run.schedule["task_cpu_s"] / checked
    return [
        {"name": f"built-in Monte Carlo (rig-tolerances, {samples} samples, serial), task CPU "
                 "per point", "value": task_cpu / samples, "unit": "s CPU", "cpu_s": task_cpu,
         "target": "<= 0.5", "target_id": "25.6-mc",
         "note": f"load {one['load_before']:.2f} / {one['load_after']:.2f}; per point: both "
                 "bearings' THD curves (21 positions each) interpolated on side tables shared "
                 "by the samples (each pad set solved once at 5 inlet temperatures x 33 films, "
                 "their runs counted in the tasks), the collar tilting stiffness to first order "
                 f"from the curves; the same samples on their own pad solves: {own_cpu:.2f} s "
                 f"per point (load {load:.2f})"},
        {"name": f"built-in Monte Carlo: largest relative difference of an output from the "
                 f"samples' own pad solves (first {checked} samples)", "value": worst,
         "unit": "1", "target": "<= 1e-3",
         "note": f"at {where}; the shared tables' stated accuracy on the pad points 2e-4 "
                 "(bearing/node_tables.py STATED_RTOL); the first-order tilting stiffness "
                 "within 1e-4 of the tilted pads' (tests)"},
    ]


def run() -> list[dict]:
    from thrustdyn.studies.study_file import parse_study
    import tomllib

    from thrustdyn.studies.execution import warm_imports

    study = parse_study(tomllib.loads(STUDY), "bench-study")
    # every configuration starts with the modules a point needs already imported: otherwise
    # the first (serial) run alone pays ~1 s of imports the later ones inherit
    warm_imports()
    rows = []
    runs = {"serial (1 process)": dict(workers=1),
            "2 local processes": dict(workers=2),
            "Dask LocalCluster, 2 workers": dict(dask="local:2")}
    got = {}
    for _ in range(ROUNDS):  # interleaved rounds, the fastest run of each configuration kept
        for label, runner in runs.items():
            one = _one(study, **runner)
            if label not in got or one["wall"] < got[label]["wall"]:
                got[label] = one
    for label in runs:
        one = got[label]
        result = one["result"]
        assert result["computed"] == study.n_points and result["failed_points"] == 0
        rows.append({"name": f"study, 16-point grid (32 THD curves + HB), {label}",
                     "value": one["wall"], "unit": "s wall", "cpu_s": one["cpu"], "target": "-",
                     "note": f"{result['tasks']} tasks; load {one['load_before']:.2f} before, "
                             f"{one['load_after']:.2f} after; "
                             f"{_schedule_note(result['schedule'], result['runner'] == 'serial')}"
                             f"; locks {result['write_locks']}"})
    serial = got["serial (1 process)"]
    local, dask = got["2 local processes"], got["Dask LocalCluster, 2 workers"]
    serial_task_cpu = serial["result"]["schedule"]["task_cpu_s"]
    for label, one in (("2 local processes", local), ("Dask 2 workers", dask)):
        sched = one["result"]["schedule"]
        rows.append({"name": f"speed-up vs serial, {label}: wall / from the tasks' CPU",
                     "value": serial["wall"] / one["wall"], "unit": "x", "target": ">= 1.8",
                     # run_study in this process: issue 15's wall figure, not the whole command
                     "note": f"from the tasks' CPU: {sched['ideal_speedup']:.2f}x (serial task "
                             f"CPU {serial_task_cpu:.2f} s, these tasks {sched['task_cpu_s']:.2f} "
                             f"s; wall only meaningful with 2 idle cores)"})
    rows.append({"name": "Dask wall / local processes wall", "value": dask["wall"] / local["wall"],
                 "unit": "", "target": "<= 1.10",
                 "note": f"CPU (self + children) Dask {dask['cpu']:.2f} s vs local "
                         f"{local['cpu']:.2f} s; LocalCluster start-up {_cluster_start():.2f} s "
                         "(included in the Dask wall)"})
    rows += command_rows()
    rows += monte_carlo_rows()
    return rows


if __name__ == "__main__":
    parts = sys.argv[1:]  # e.g. `command` or `mc`: only those rows
    rows = run() if not parts else (command_rows() if "command" in parts else []) + \
        (monte_carlo_rows() if "mc" in parts else [])
    for row in rows:
        cpu = f", CPU {row['cpu_s']:.2f} s" if "cpu_s" in row else ""
        print(f"{row['name']}: {row['value']:.3g} {row['unit']}{cpu} (target {row['target']}) "
              f"{row['note']}")
