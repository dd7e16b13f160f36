"""Benchmark of the main job (studies/rig/, `thrustdyn run`): CPU seconds (this process and the
pools' worker processes), wall time and load average of --quick and of the full run of the
built-in case on a fresh bearing cache (a fresh machine), per stage and in total, and of a
second run in the same folder (everything read back).

Targets: full run <= 60 s of CPU (issue 14; <= 600 s wall on 2 cores), quick <= 30 s, a
resumed run <= 5 s. CPU seconds include the pools' worker processes (RUSAGE_CHILDREN: a pool's
workers are counted once the pool has shut down, which every stage does before it returns).
Set THRUSTDYN_BENCH_RIG_QUICK_ONLY=1 to skip the full run (minutes). Run on an idle machine
for wall-clock figures; the CPU figures hold on a loaded one.

Issue 25 (the main job at most half the CPU of an older version, same host, same benchmark
run): set THRUSTDYN_BENCH_RIG_COMPARE to that version's src folder (e.g. ``git archive cdeff14
src | tar -x -C /tmp/old``, then ``/tmp/old/src``); each variant's whole command (``thrustdyn
run``, Python start-up and imports included) then runs for both versions, each from an empty
cache, alternately, with the stages the other version has (``--stages``), and a row gives this
version's CPU over the other's. With
THRUSTDYN_BENCH_RIG_STAGES (a comma list, e.g. ``flow,waterfalls``) only those stages run
(``thrustdyn run --stages``), for both versions, alternately, THRUSTDYN_BENCH_RIG_ROUNDS times
(default 1; the least CPU of each kept), and no other run: a stage's share of the 25.3 target
measured without running the whole job (an informative row, not the target's verdict);
THRUSTDYN_BENCH_RIG_STAGES=common runs every stage the other version has, alternately, and
its row is the 25.3 target's verdict (no run of this version's other stages);
THRUSTDYN_BENCH_RIG_KEEP=DIR keeps each run's output folder there (DIR/this-0, DIR/other-0),
to compare their results (tools/compare_run.py).
"""

from __future__ import annotations

import os
import resource
import tempfile
import time
from pathlib import Path


def _cpu() -> tuple[float, float]:
    """(self, children) CPU seconds: this process and its reaped children (pool workers)."""
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(
        resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime, kids.ru_utime + kids.ru_stime


def _timed_run(out: Path, cache: Path, quick: bool, workers: int | None):
    """Run every stage one by one, each timed: returns (wall, CPU, sim, per-stage rows)."""
    from thrustdyn.case import load_case
    from thrustdyn.studies.rig import RigSimulation
    from thrustdyn.studies.rig.settings import STAGES

    c0, t0 = _cpu(), time.perf_counter()
    sim = RigSimulation(load_case("decamillo-rig"), out, quick=quick, workers=workers,
                        cache_dir=cache)
    stages = []
    for name in STAGES:
        s0, w0 = _cpu(), time.perf_counter()
        getattr(sim, name)()
        s1 = _cpu()
        stages.append((name, s1[0] - s0[0], s1[1] - s0[1], time.perf_counter() - w0))
    sim.write_report()
    c1 = _cpu()
    return time.perf_counter() - t0, (c1[0] - c0[0]) + (c1[1] - c0[1]), sim, stages


def _command_cpu(src: Path, out: Path, cache: Path, quick: bool, stages: str | None = None) -> float:
    """CPU seconds [s] of one whole `thrustdyn run` of the code in src (a fresh interpreter
    and its pool workers), on an empty cache; ``stages``: only those (``--stages``)."""
    import subprocess
    import sys

    from bench_startup import command_env, compile_sources

    env = command_env(src, cache)  # byte code cached, the sources compiled first, untimed
    compile_sources(src, cache)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    argv = [sys.executable, "-m", "thrustdyn.cli.main", "run", "--case", "decamillo-rig",
            "--out", str(out)] + (["--quick"] if quick else []) + \
        (["--stages", stages] if stages else [])
    subprocess.run(argv, env=env, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def stages_of(src: Path) -> list[str]:
    """The main job's stages (``STAGES``) of the code in src, asked of a fresh interpreter.

    Raises ValueError when that interpreter's thrustdyn is not the one in src (a folder
    without ``thrustdyn/``, such as a checkout's root instead of its ``src``, would otherwise
    measure the installed version under the other version's name)."""
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-c", "import thrustdyn; from thrustdyn.studies.rig.settings import "
                               "STAGES; print(thrustdyn.__file__); print(','.join(STAGES))"],
        env=dict(os.environ, PYTHONPATH=str(src)), capture_output=True, text=True, check=True)
    where, stages = done.stdout.strip().splitlines()[-2:]
    if not Path(where).resolve().is_relative_to(Path(src).resolve()):
        raise ValueError(f"{src} holds no thrustdyn package (the interpreter imported {where}):"
                         f" give the version's src folder")
    return stages.split(",")


def _compare_rows(other: Path, variants) -> list[dict]:
    """This version's whole-command CPU over another version's, each variant run for both
    (this one first, then the other), the load average beside it; both run the stages the
    other version has (``--stages``: the target compares the same work)."""
    here = Path(__file__).resolve().parents[1] / "src"
    theirs = stages_of(other)
    common = ",".join(s for s in stages_of(here) if s in theirs)
    rows = []
    for label, quick in variants:
        with tempfile.TemporaryDirectory(prefix=f"thrustdyn-bench-rig-cmp-{label}-") as tmp:
            load = os.getloadavg()[0]
            cpu = {name: _command_cpu(src, Path(tmp) / f"out-{name}", Path(tmp) / f"cache-{name}",
                                      quick, common)
                   for name, src in (("this", here), ("other", other))}
            rows.append(dict(
                name=f"thrustdyn run ({label}, the stages {other} has), whole command, CPU "
                     f"over {other}'s",
                value=cpu["this"] / cpu["other"], unit="x",
                target="" if quick else "<= 0.5", cpu_s=cpu["this"],
                **({} if quick else {"target_id": "25.3"}),
                note=f"this {cpu['this']:.1f} s vs {cpu['other']:.1f} s CPU, empty caches; load "
                     f"{load:.2f} before, {os.getloadavg()[0]:.2f} after"))
    return rows


def _stage_rows(other: Path, stages: str, rounds: int) -> list[dict]:
    """This version's CPU over another's for `thrustdyn run --stages stages` (full settings),
    each from an empty cache, the two versions alternating, the least of ``rounds`` kept.
    ``stages`` "common": every stage the other version has (the 25.3 target's row)."""
    here = Path(__file__).resolve().parents[1] / "src"
    target = stages == "common"
    if target:
        theirs = stages_of(other)
        stages = ",".join(s for s in stages_of(here) if s in theirs)
    best = {"this": float("inf"), "other": float("inf")}
    load = os.getloadavg()[0]
    keep = os.environ.get("THRUSTDYN_BENCH_RIG_KEEP")  # a folder: keep each run's output there
    for k in range(rounds):
        for name, src in (("this", here), ("other", other)):
            with tempfile.TemporaryDirectory(prefix=f"thrustdyn-bench-rig-{name}-") as tmp:
                out = Path(keep) / f"{name}-{k}" if keep else Path(tmp) / "out"
                best[name] = min(best[name], _command_cpu(src, out, Path(tmp) / "cache", False,
                                                          stages))
    label = (f"thrustdyn run (full, the {len(stages.split(','))} stages {other} has: {stages})"
             if target else f"thrustdyn run --stages {stages}")
    return [dict(name=f"{label}, whole command, CPU over {other}'s",
                 value=best["this"] / best["other"], unit="x",
                 target="<= 0.5" if target else "", cpu_s=best["this"],
                 **({"target_id": "25.3"} if target else {}),
                 note=f"this {best['this']:.1f} s vs {best['other']:.1f} s CPU, empty caches, "
                      f"least of {rounds}; load {load:.2f} before, {os.getloadavg()[0]:.2f} "
                      "after")]


def run() -> list[dict]:
    other, stages = os.environ.get("THRUSTDYN_BENCH_RIG_COMPARE"), \
        os.environ.get("THRUSTDYN_BENCH_RIG_STAGES")
    if other and stages:
        return _stage_rows(Path(other), stages,
                           int(os.environ.get("THRUSTDYN_BENCH_RIG_ROUNDS", "1")))
    rows = []
    workers = os.cpu_count()
    variants = [("quick", True)]
    if os.environ.get("THRUSTDYN_BENCH_RIG_QUICK_ONLY", "") != "1":
        variants.append(("full", False))
    for label, quick in variants:
        with tempfile.TemporaryDirectory(prefix=f"thrustdyn-bench-rig-{label}-") as tmp:
            out, cache = Path(tmp) / "out", Path(tmp) / "cache"
            load = os.getloadavg()[0]
            cold, cpu, sim, stages = _timed_run(out, cache, quick, workers)
            load_after = os.getloadavg()[0]
            per_stage = ", ".join(f"{n} {own + kids:.1f} ({own:.1f} + {kids:.1f})"
                                  for n, own, kids, _ in stages)
            rows.append(dict(name=f"thrustdyn run ({label}), fresh cache, {workers} workers, CPU",
                             value=cpu, unit="s CPU", target="<= 30" if quick else "<= 60",
                             cpu_s=cpu, note=f"wall {cold:.1f} s (judged on CPU: wall "
                             f"{'<= 30' if quick else '<= 600'} s on 2 idle cores), load average {load:.2f} "
                             f"before, {load_after:.2f} after; per stage CPU [s] (main + "
                             f"workers): {per_stage}"))
            for name, own, kids, wall in stages:
                rows.append(dict(name=f"thrustdyn run ({label}): stage {name}, CPU",
                                 value=own + kids, unit="s CPU", target="", cpu_s=own + kids,
                                 note=f"main {own:.2f} s + workers {kids:.2f} s, wall "
                                      f"{wall:.2f} s"))
            warm, cpu, sim, _ = _timed_run(out, cache, quick, workers)
            rows.append(dict(name=f"thrustdyn run ({label}) again in the same folder",
                             value=cpu, unit="s CPU", target="<= 5", cpu_s=cpu,
                             note=f"wall {warm:.2f} s; stages recomputed: {len(sim.computed)} (must be 0)"))
    other = os.environ.get("THRUSTDYN_BENCH_RIG_COMPARE")
    if other:
        rows += _compare_rows(Path(other), variants)
    return rows


if __name__ == "__main__":
    for row in run():
        print(f"{row['name']}: {row['value']:.3g} {row['unit']} (target {row['target']}) "
              f"- {row['note']}")
