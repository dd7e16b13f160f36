"""Run every benchmark (benchmarks/bench_*.py) and print one table; also writes it as Markdown.

Usage: .venv/bin/python benchmarks/run.py [name-filter ...] [--markdown benchmarks/output/results.md]
Each bench module exposes run() -> list of dicts with keys name, value, unit, target, note
(and optionally cpu_s, the CPU seconds of that figure when the module measures it, and target_id,
the key of an issue target in ISSUE_TARGETS that the row judges).

Every row whose target is a bound ("<= 0.3", ">= 1.8", or a number: an upper bound) is judged
pass or FAIL; the file then lists one row per issue-25 target with its measured value, the
ratio value / bound and the verdict ("not measured" when no module of this run measured it).

A run merges into the existing Markdown file: the rows of the modules not run now are kept as
that file lists them (parsed from its tables, each with its own host, date and load, and the
issue-25 target it judges), so benchmarks run one by one (on a shared machine, by separate
sessions) build one table; a module run again replaces its rows. The file is the record (it is
committed; rows edited into it by hand are kept alike). This run's rows are also written as
JSON beside it (``results.json``, full precision, this run only).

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


_CELL_COUNT = 9
"""Cells of a row of the benchmark table (the header of :func:`table`)."""


_HOST = re.compile(r"^(.*?)\s*\(([^()]*\d+ cores[^()]*)\)$")
"""A note cell's end naming the host a row was measured on (as :func:`main` stamps it)."""


def _number(text: str):
    """A cell's number as written (int or float), or the text itself when it is none."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def table(rows: list[dict]) -> str:
    """The benchmark table (Markdown): one row per benchmark row, in the given order."""
    lines = ["| benchmark | value | unit | target | verdict | CPU s of the figure | module wall / "
             "CPU s | load before / after | note |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        value = r["value"]
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        cpu = r.get("cpu_s")
        cpu_text = f"{cpu:.3g}" if isinstance(cpu, (int, float)) else ""
        wall, spent = r.get("module_wall_s"), r.get("module_cpu_s")
        cost = (f"{wall:.1f} / {spent:.1f}" if isinstance(wall, (int, float))
                and isinstance(spent, (int, float)) else "- / -")
        note, host = r.get("note", ""), r.get("host")
        where = f"{note} ({host})" if note and host else note or (f"({host})" if host else "")
        lines.append(f"| {r['module']}: {r['name']} | {text} | {r.get('unit', '')} | "
                     f"{r.get('target', '')} | {verdict(value, r.get('target'))} | {cpu_text} | "
                     f"{cost} | {r['load']} | {where} |")
    return "\n".join(lines)


def table_rows(text: str) -> list[dict]:
    """The rows of a results file written by :func:`main` (or edited by hand in its format),
    as :func:`table` and :func:`issue_table` take them: the benchmark table's rows, each with
    the issue-25 target it judges (``target_id``) from the file's target table.

    Parameters
    ----------
    text : str
        The Markdown file's text.

    Returns
    -------
    list of dict
        ``module``, ``name``, ``value`` (a number where the cell is one), ``unit``,
        ``target`` (a number where the cell is one), ``cpu_s`` (absent when blank),
        ``module_wall_s`` and ``module_cpu_s`` (absent when not numbers), ``load``, ``note``,
        ``host`` (None when the note names none) and, where a target row names it,
        ``target_id``. Lines that are no benchmark row are left out.
    """
    judged: dict[tuple[str, str], str] = {}  # (module: name, load) -> target key
    rows = []
    for line in text.splitlines():
        if not line.startswith("| ") or line.startswith(("| benchmark |", "| issue 25 target |")):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        if len(cells) == 5 and ": " in cells[0]:  # a target row: key: text | ... | where
            key = cells[0].split(": ", 1)[0]
            where = re.match(r"^(.*) \(load ([^()]*)\)$", cells[4])
            if key in ISSUE_TARGETS and where:
                judged[(where.group(1), where.group(2))] = key
            continue
        if len(cells) < _CELL_COUNT or ": " not in cells[0]:
            continue
        # a note holding " | " is rejoined: the other cells never hold it
        cells = cells[:_CELL_COUNT - 1] + [" | ".join(cells[_CELL_COUNT - 1:])]
        label, value, unit, target, _, cpu, module_cost, load, note = cells
        module, name = label.split(": ", 1)
        if not module.startswith("bench_"):
            continue
        host = _HOST.match(note)  # rows edited by hand may name none
        cost = [_number(c) for c in module_cost.split(" / ")]
        row = {"module": module, "name": name, "value": _number(value), "unit": unit,
               "target": _number(target), "load": load,
               "note": host.group(1) if host else note, "host": host.group(2) if host else None}
        if len(cost) == 2 and all(isinstance(c, (int, float)) for c in cost):
            row["module_wall_s"], row["module_cpu_s"] = float(cost[0]), float(cost[1])
        if cpu:
            row["cpu_s"] = _number(cpu)
        rows.append(row)
    for row in rows:
        key = judged.get((f"{row['module']}: {row['name']}", row["load"]))
        if key is not None:
            row["target_id"] = key
    return rows


def kept_rows(markdown: Path, replaced: set[str]) -> list[dict]:
    """The rows of the existing results file (:func:`table_rows`) of the modules not run now
    (``replaced``: the modules of this run); none when there is no readable file."""
    try:
        text = markdown.read_text()
    except OSError:
        return []
    return [r for r in table_rows(text) if r["module"] not in replaced]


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
    ran = {r["module"] for r in rows}
    rows = sorted(kept_rows(args.markdown, ran) + rows,
                  key=lambda r: r["module"])  # stable: a module's rows keep their order
    text = table(rows)
    print(text)
    args.markdown.parent.mkdir(parents=True, exist_ok=True)
    args.markdown.with_suffix(".json").write_text(
        json.dumps([r for r in rows if r["module"] in ran], indent=1, default=str) + "\n")
    args.markdown.write_text(
        f"Last written on {stamp}; each row names its own host and date (rows of modules not "
        f"run then are kept from earlier runs); load is the 1-minute load average\n\n"
        f"{text}\n\n"
        f"Issue 25 targets (CPU seconds; each row's load average beside it):\n\n"
        f"{issue_table(rows)}\n"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
