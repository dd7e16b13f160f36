"""Run every benchmark (benchmarks/bench_*.py) and print one table; also writes it as Markdown.

Usage: .venv/bin/python benchmarks/run.py [name-filter ...] [--markdown benchmarks/output/results.md]
Each bench module exposes run() -> list of dicts with keys name, value, unit, target, note
(and optionally cpu_s, the CPU seconds of that figure when the module measures it, and target_id,
the key of an issue target in ISSUE_TARGETS that the row judges).

Every row whose target is a bound ("<= 0.3", ">= 1.8", or a number: an upper bound) is judged
pass or FAIL; the file then lists one row per issue-25 target with its measured value, the
ratio value / bound and the verdict ("not measured" when no module of this run measured it).

The rows are also kept as JSON beside the Markdown (``results.json``). A run of some modules
only (a name filter) keeps the other modules' rows of the previous run from that file, each
with its own host, date and load, so benchmarks run one by one (on a shared machine, by
separate sessions) build one table; a module run again replaces its rows.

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
import json
import platform
import re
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


ISSUE_TARGETS = {
    "25.1-duffing": "HB with stability >= 10x faster per point than pyHarm, Duffing H = 7",
    "25.1-one-mass": "HB with stability >= 10x faster per point than pyHarm, rig one-mass model",
    "25.1-share": "stability <= 30 % of a point's cost (Duffing H = 7, the automatic method)",
    "25.1-one-mass-share": "stability <= 30 % of a point's cost (rig one-mass model H = 7, "
                           "the automatic method)",
    "25.2-chain": "stability cost per point vs DOFs 1-40, growth exponent <= 1, public AxialChain",
    "25.2-coupled": "stability cost per point vs DOFs up to 40, growth exponent <= 1, coupled rotor",
    "25.2-choice": "the automatic stability method is the measured cheapest that meets the stated "
                   "accuracy, public AxialChain 1-40 DOF",
    "25.2-coupled-choice": "the automatic stability method is the measured cheapest that meets "
                           "the stated accuracy, coupled rotor 3-40 DOF",
    "25.2-magnus": "Magnus multipliers within 1e-6 of Hill at 40 DOF, or Magnus not chosen there",
    "25.3": "thrustdyn run (the 10 stages cdeff14 had) <= 0.5 x cdeff14's CPU, same host, same run",
    "25.4-help": "`thrustdyn --help` <= 0.25 s CPU",
    "25.4-cached": "a cached command (`thrustdyn curves --json` again) <= 0.4 s CPU",
    "25.5-growth": "pad THD cost growth exponent in nodes <= 1.2 up to 4x the 21 x 31 grid",
    "25.5-default": "pad THD solve at 21 x 31 <= 20 ms CPU",
    "25.6-local": "study as a whole command >= 1.8x on 2 idle cores, local processes",
    "25.6-dask": "study as a whole command >= 1.8x on 2 idle cores, 2-worker LocalCluster",
    "25.6-mc": "built-in Monte Carlo <= 0.5 s CPU per point",
}
"""The targets of issue 25 (benchmarks tag their rows with these keys as ``target_id``)."""

_BOUND = re.compile(r"^\s*(<=|>=|<|>)\s*([-+0-9.eE]+)")


def bound(target) -> tuple[str, float] | None:
    """(comparator, number) of a target: a number is an upper bound ("<="), a text judges when
    it starts with <=, >=, < or > and a number; None otherwise (a reported figure)."""
    if isinstance(target, bool) or target is None:
        return None
    if isinstance(target, (int, float)):
        return "<=", float(target)
    match = _BOUND.match(str(target))
    if match is None:
        return None
    try:
        return match.group(1), float(match.group(2))
    except ValueError:
        return None


def verdict(value, target) -> str:
    """'pass' or 'FAIL' when the target is a bound and the value a finite number, else ''."""
    b = bound(target)
    if b is None or not isinstance(value, (int, float)) or value != value:
        return ""
    op, limit = b
    ok = {"<=": value <= limit, ">=": value >= limit, "<": value < limit, ">": value > limit}[op]
    return "pass" if ok else "FAIL"


def issue_table(rows: list[dict]) -> str:
    """One Markdown row per issue-25 target: the rows of this run that judge it."""
    lines = ["| issue 25 target | measured | ratio to the bound | verdict | where |",
             "|---|---|---|---|---|"]
    for key, text in ISSUE_TARGETS.items():
        judged = [r for r in rows if r.get("target_id") == key]
        if not judged:
            lines.append(f"| {key}: {text} | not measured in this run | | | |")
            continue
        for r in judged:
            value, b = r["value"], bound(r.get("target"))
            ratio = f"{value / b[1]:.3g}" if b and b[1] and isinstance(value, (int, float)) else ""
            shown = f"{value:.4g}" if isinstance(value, float) else str(value)
            lines.append(f"| {key}: {text} | {shown} {r.get('unit', '')} | {ratio} | "
                         f"{verdict(value, r.get('target')) or 'reported'} | "
                         f"{r['module']}: {r['name']} (load {r['load']}) |")
    return "\n".join(lines)


def kept_rows(store: Path, replaced: set[str]) -> list[dict]:
    """The rows of an earlier run (``results.json``) of the modules not run now (``replaced``:
    the modules of this run); none when there is no readable earlier file."""
    try:
        earlier = json.loads(store.read_text())
    except (OSError, ValueError):
        return []
    return [r for r in earlier if isinstance(r, dict) and r.get("module") not in replaced]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("filter", nargs="*", default=[],
                        help="run only the bench files whose name contains one of these")
    parser.add_argument("--markdown", type=Path, default=HERE / "output" / "results.md")
    args = parser.parse_args(argv)
    rows = []
    stamp = (f"{platform.node()}, {platform.machine()}, {os.cpu_count()} cores, "
             f"{platform.python_implementation()} {platform.python_version()}, "
             f"{time.strftime('%Y-%m-%d %H:%M')}")
    for path in sorted(HERE.glob("bench_*.py")):
        if args.filter and not any(f in path.stem for f in args.filter):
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
                         "load": load, "host": stamp, **r})
        print(f"  ({wall:.1f} s wall, {cpu:.1f} s CPU, load {load})", file=sys.stderr)
    store = args.markdown.with_suffix(".json")
    rows = sorted(kept_rows(store, {r["module"] for r in rows}) + rows,
                  key=lambda r: r["module"])  # stable: a module's rows keep their order
    header = ("| benchmark | value | unit | target | verdict | CPU s of the figure | module wall / "
              "CPU s | load before / after | note |\n|---|---|---|---|---|---|---|---|---|")
    lines = [header]
    for r in rows:
        value = r["value"]
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        cpu = r.get("cpu_s")
        cpu_text = f"{cpu:.3g}" if isinstance(cpu, (int, float)) else ""
        lines.append(f"| {r['module']}: {r['name']} | {text} | {r.get('unit', '')} | "
                     f"{r.get('target', '')} | {verdict(value, r.get('target'))} | {cpu_text} | {r['module_wall_s']:.1f} / "
                     f"{r['module_cpu_s']:.1f} | {r['load']} | {r.get('note', '')} "
                     f"({r.get('host', 'host not recorded')}) |")
    table = "\n".join(lines)
    print(table)
    args.markdown.parent.mkdir(parents=True, exist_ok=True)
    store.write_text(json.dumps(rows, indent=1, default=str) + "\n")
    args.markdown.write_text(
        f"Last written on {stamp}; each row names its own host and date (rows of modules not "
        f"run then are kept from earlier runs); load is the 1-minute load average\n\n"
        f"{table}\n\n"
        f"Issue 25 targets (CPU seconds; each row's load average beside it):\n\n"
        f"{issue_table(rows)}\n"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
