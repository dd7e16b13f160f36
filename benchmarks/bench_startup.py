"""Benchmark of the command line's start-up (issue 25 item 4): CPU seconds of `thrustdyn --help`
and of a cached `thrustdyn curves ... --json` (the second call of the same command, so the curves
come from the bearing cache), each the least of N runs in a fresh interpreter, with the host and
the load average.

Targets: `thrustdyn --help` at most 0.25 s of CPU, the cached command at most 0.4 s.
The cache is a temporary folder (THRUSTDYN_CACHE_DIR), filled by a first call that is not timed.
Byte code is cached as an installed package has it (PYTHONPYCACHEPREFIX, a temporary folder,
filled by that first call; PYTHONDONTWRITEBYTECODE is dropped): otherwise every call would
compile the sources again and the figure would be the compiler's.
Usage: python benchmarks/bench_startup.py [--repeat N] [--compare SRC] (--compare: another
version's src folder, measured interleaved with this one, e.g. a `git worktree` of an older
commit; its ratio to this one is printed; from benchmarks/run.py: THRUSTDYN_BENCH_STARTUP_COMPARE).
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
SRC = HERE.parent / "src"
HELP_TARGET_S = 0.25
"""CPU of `thrustdyn --help` [s] (issue 25)."""
CACHED_TARGET_S = 0.4
"""CPU of a cached command [s] (issue 25)."""
HELP = ["--help"]
CURVES = ["curves", "--bearing", "decamillo-2", "--clearance-um", "260", "--speed-rpm", "14000",
          "--inlet-C", "55", "--json"]


def command_env(src: Path, cache_dir: Path, **extra: str) -> dict:
    """The environment of a whole `thrustdyn` command of the code in ``src`` (the benchmarks'
    one): the bearing cache ``cache_dir``, Agg figures, and byte code cached as an installed
    package has it (``PYTHONDONTWRITEBYTECODE`` dropped: otherwise every command would compile
    thrustdyn's sources again and charge the compiler's time to the code); ``extra``: more
    variables."""
    env = dict(os.environ, PYTHONPATH=str(src), THRUSTDYN_CACHE_DIR=str(cache_dir),
               MPLBACKEND="Agg", **extra)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def compile_sources(src: Path, cache_dir: Path) -> None:
    """thrustdyn's byte code in ``src``, compiled (untimed) into its ``__pycache__`` folders
    under :func:`command_env`, so the whole commands timed after it read it as an installed
    package does (compileall skips the files already compiled)."""
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(Path(src) / "thrustdyn")],
                   env=command_env(src, cache_dir), check=True, stdout=subprocess.DEVNULL)


def child_cpu_seconds(argv: list[str], src: Path, cache_dir: Path) -> float:
    """User + system CPU seconds [s] of one `thrustdyn argv` in a fresh interpreter (byte code
    kept under ``cache_dir / "pycache"``)."""
    env = command_env(src, cache_dir, PYTHONPYCACHEPREFIX=str(cache_dir / "pycache"))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([sys.executable, "-m", "thrustdyn.cli.main", *argv], env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def measure(srcs: list[Path], repeat: int) -> dict:
    """Least CPU [s] of `--help` and of the cached curves command per src, the repetitions
    interleaved across srcs (a load change hits every version alike)."""
    best = {(src, name): float("inf") for src in srcs for name in ("help", "cached")}
    with tempfile.TemporaryDirectory(prefix="thrustdyn-bench-startup-") as tmp:
        caches = {src: Path(tmp) / f"cache{i}" for i, src in enumerate(srcs)}
        for src in srcs:  # fills the caches (the code fingerprint is each version's own)
            child_cpu_seconds(CURVES, src, caches[src])
            child_cpu_seconds(HELP, src, caches[src])
        for _ in range(repeat):
            for src in srcs:
                best[src, "help"] = min(best[src, "help"], child_cpu_seconds(HELP, src, caches[src]))
                best[src, "cached"] = min(best[src, "cached"],
                                          child_cpu_seconds(CURVES, src, caches[src]))
    return best


def run(repeat: int = 5, compare: Path | None = None) -> list[dict]:
    """Rows for benchmarks/run.py: the two start-up figures against their targets."""
    if compare is None and os.environ.get("THRUSTDYN_BENCH_STARTUP_COMPARE"):
        compare = Path(os.environ["THRUSTDYN_BENCH_STARTUP_COMPARE"])  # from benchmarks/run.py
    srcs = [SRC] + ([compare] if compare is not None else [])
    load_before = os.getloadavg()[0]
    best = measure(srcs, repeat)
    load = f"load {load_before:.2f} / {os.getloadavg()[0]:.2f}"
    rows = []
    for name, label, target in (("help", "`thrustdyn --help`", HELP_TARGET_S),
                                ("cached", "cached `thrustdyn curves --json`", CACHED_TARGET_S)):
        value = best[SRC, name]
        note = f"least of {repeat}; {load}; {'pass' if value <= target else 'FAIL'}"
        if compare is not None:
            note += (f"; {compare}: {best[compare, name]:.3f} s, "
                     f"{best[compare, name] / value:.2f}x this one")
        rows.append({"name": f"{label} CPU", "value": value, "unit": "s CPU",
                     "target_id": f"25.4-{name}",
                     "target": f"<= {target} s", "cpu_s": value, "note": note})
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--compare", type=Path, default=None,
                        help="another version's src folder, measured interleaved")
    args = parser.parse_args(argv)
    print(f"host: {platform.node()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    for row in run(args.repeat, args.compare):
        print(f"{row['name']}: {row['value']:.3f} {row['unit']} (target {row['target']}); "
              f"{row['note']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
