"""Benchmark of the main job (studies/rig/, `thrustdyn run`): wall time of --quick and of the
full run of the built-in case on a fresh bearing cache (a fresh machine), and of a second run
in the same folder (everything read back).

Targets: full run <= 60 s of CPU (issue 14; <= 600 s wall on 2 cores), quick <= 30 s, a
resumed run <= 5 s. CPU seconds include the pools' worker processes.
Set THRUSTDYN_BENCH_RIG_QUICK_ONLY=1 to skip the full run (minutes).
"""

from __future__ import annotations

import os
import resource
import tempfile
import time
from pathlib import Path


def _cpu() -> float:
    """CPU seconds of this process and its reaped children (the pools' workers)."""
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(
        resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _timed_run(out: Path, cache: Path, quick: bool, workers: int | None):
    from thrustdyn.case import load_case
    from thrustdyn.studies.rig import RigSimulation

    c0, t0 = _cpu(), time.perf_counter()
    sim = RigSimulation(load_case("decamillo-rig"), out, quick=quick, workers=workers,
                        cache_dir=cache)
    results = sim.run_all()
    return time.perf_counter() - t0, _cpu() - c0, sim, results


def run() -> list[dict]:
    rows = []
    workers = os.cpu_count()
    variants = [("quick", True)]
    if os.environ.get("THRUSTDYN_BENCH_RIG_QUICK_ONLY", "") != "1":
        variants.append(("full", False))
    for label, quick in variants:
        with tempfile.TemporaryDirectory(prefix=f"thrustdyn-bench-rig-{label}-") as tmp:
            out, cache = Path(tmp) / "out", Path(tmp) / "cache"
            load = os.getloadavg()[0]
            cold, cpu, sim, results = _timed_run(out, cache, quick, workers)
            per_stage = ", ".join(f"{n} {r.compute_seconds:.1f}" for n, r in results.items())
            rows.append(dict(name=f"thrustdyn run ({label}), fresh cache, {workers} workers, CPU",
                             value=cpu, unit="s CPU", target="" if quick else "<= 60",
                             cpu_s=cpu, note=f"wall {cold:.1f} s (target "
                             f"{'<= 30' if quick else '<= 600'}), load average {load:.2f} "
                             f"before; per stage wall [s]: {per_stage}"))
            warm, cpu, sim, _ = _timed_run(out, cache, quick, workers)
            rows.append(dict(name=f"thrustdyn run ({label}) again in the same folder",
                             value=warm, unit="s", target="<= 5", cpu_s=cpu,
                             note=f"stages recomputed: {len(sim.computed)} (must be 0)"))
    return rows


if __name__ == "__main__":
    for row in run():
        print(f"{row['name']}: {row['value']:.3g} {row['unit']} (target {row['target']}) "
              f"- {row['note']}")
