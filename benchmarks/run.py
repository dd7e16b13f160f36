"""Run every benchmark (benchmarks/bench_*.py) and print one table; also writes it as Markdown.

Usage: .venv/bin/python benchmarks/run.py [name-filter] [--markdown benchmarks/output/results.md]
Each bench module exposes run() -> list of dicts with keys name, value, unit, target, note
(and optionally cpu_s, the CPU seconds of that figure when the module measures it).

Honest figures: for every module the table records its wall time, the CPU seconds it used (this
process and its finished child processes, i.e. pool workers), and the machine's 1-minute load
average before and after it, so a figure measured on a busy machine says so. Run on an idle
machine for figures to quote.
"""

from __future__ import annotations

import os

# Targets are stated for one core; small dense solves only lose to a spinning second BLAS thread.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import importlib.util
import platform
import resource
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def cpu_seconds() -> float:
    """User + system CPU seconds of this process and of its reaped children [s]."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def load_average() -> float:
    """The machine's 1-minute load average (number of runnable processes)."""
    return os.getloadavg()[0]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("filter", nargs="?", default="", help="run only bench files containing this")
    parser.add_argument("--markdown", type=Path, default=HERE / "output" / "results.md")
    args = parser.parse_args(argv)
    rows = []
    for path in sorted(HERE.glob("bench_*.py")):
        if args.filter not in path.stem:
            continue
        print(f"# {path.stem}", file=sys.stderr, flush=True)
        load_before, cpu_before, start = load_average(), cpu_seconds(), time.perf_counter()
        try:
            results = _load(path).run()
        except Exception as error:  # a broken benchmark is reported, the others still run
            results = [{"name": path.stem, "value": float("nan"), "unit": "", "target": "",
                        "note": f"FAILED: {type(error).__name__}: {error}"}]
        wall, cpu = time.perf_counter() - start, cpu_seconds() - cpu_before
        load = f"{load_before:.2f} / {load_average():.2f}"
        for r in results:
            rows.append({"module": path.stem, "module_wall_s": wall, "module_cpu_s": cpu,
                         "load": load, **r})
        print(f"  ({wall:.1f} s wall, {cpu:.1f} s CPU, load {load})", file=sys.stderr)
    header = ("| benchmark | value | unit | target | CPU s of the figure | module wall / CPU s "
              "| load before / after | note |\n|---|---|---|---|---|---|---|---|")
    lines = [header]
    for r in rows:
        value = r["value"]
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        cpu = r.get("cpu_s")
        cpu_text = f"{cpu:.3g}" if isinstance(cpu, (int, float)) else ""
        lines.append(f"| {r['module']}: {r['name']} | {text} | {r.get('unit', '')} | "
                     f"{r.get('target', '')} | {cpu_text} | {r['module_wall_s']:.1f} / "
                     f"{r['module_cpu_s']:.1f} | {r['load']} | {r.get('note', '')} |")
    table = "\n".join(lines)
    print(table)
    args.markdown.parent.mkdir(parents=True, exist_ok=True)
    args.markdown.write_text(
        f"Machine: {platform.machine()}, {os.cpu_count()} cores, "
        f"{platform.python_implementation()} {platform.python_version()}, "
        f"{time.strftime('%Y-%m-%d %H:%M')}; load is the 1-minute load average\n\n{table}\n"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
