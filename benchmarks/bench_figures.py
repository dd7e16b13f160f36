"""Benchmark of the main job's figures (plots/rig_stages.py): CPU seconds to draw and save
(PNG at the run's FIGURE_DPI) every figure of `thrustdyn run` on the built-in case, per
figure and in total, with the load average.

The figures are drawn from each stage's computed data. Those are computed once (the stages of
`thrustdyn run`, minutes from an empty cache) and kept as pickles in a data folder
(THRUSTDYN_BENCH_FIGURES_DATA, default benchmarks/output/figures-data) with the fingerprint of
the code that computed them (all but plots and cli); later runs only draw. A copy of an older
version's src on PYTHONPATH draws with that version (before plots.save: savefig, then close).
Usage: python benchmarks/bench_figures.py [--data DIR] [--out DIR] [--repeat N] [--profile N]
[--only SUBSTR] [--size quick|full] (per figure the least CPU of N repetitions; --profile
prints the N costliest functions of cProfile over every figure; --out keeps the PNGs).

Size (``--size``, or THRUSTDYN_BENCH_FIGURES_SIZE for ``benchmarks/run.py``; default quick):
``full`` computes the stages' data on the case's own settings, which is the whole main job
(14 stages: past 25 minutes of wall time from an empty data folder on a loaded 2-core host);
``quick`` computes them as ``thrustdyn run --quick`` does (small grids, a coarse pad grid:
the same figures, drawn from fewer points), in minutes. Either way every figure is drawn and
saved at the run's FIGURE_DPI; each size keeps its own data folder (DIR, DIR-quick).
No target of its own: the figures are part of the run's <= 60 s of CPU (issue 14).
"""

from __future__ import annotations

import argparse
import os
import pickle
import resource
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
DATA = Path(os.environ.get("THRUSTDYN_BENCH_FIGURES_DATA", HERE / "output" / "figures-data"))
SIZES = ("quick", "full")
"""Sizes of the stages' data the figures are drawn from (module docstring)."""
SIZE = os.environ.get("THRUSTDYN_BENCH_FIGURES_SIZE", "quick")
"""The size :func:`run` takes by default (THRUSTDYN_BENCH_FIGURES_SIZE)."""


def data_folder(data_dir: Path, size: str) -> Path:
    """The data folder of a size: ``data_dir`` for the full stages, ``data_dir``-quick else."""
    if size not in SIZES:
        raise ValueError(f"size {size!r}: one of {', '.join(SIZES)}")
    return data_dir if size == "full" else data_dir.with_name(data_dir.name + "-quick")


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    return own.ru_utime + own.ru_stime


def data_fingerprint() -> str:
    """Fingerprint of the code the stages' data come from: every part of thrustdyn but the
    figures (plots) and the command line."""
    import thrustdyn
    from thrustdyn.fingerprint import code_fingerprint

    root = Path(thrustdyn.__file__).parent
    parts = sorted({p.relative_to(root).parts[0].removesuffix(".py") for p in root.rglob("*.py")}
                   - {"plots", "cli"})
    return code_fingerprint(tuple(parts))


def stage_data(data_dir: Path, quick: bool = False) -> dict:
    """Every stage's data by stage name, computed once (and pickled into data_dir, with the
    fingerprint of the code that computed them: other code computes them again); ``quick``:
    on the settings of ``thrustdyn run --quick``."""
    from thrustdyn.studies.rig.settings import STAGES

    stamp = data_dir / "fingerprint.txt"
    if (stamp.is_file() and stamp.read_text() == data_fingerprint()
            and all((data_dir / f"{name}.pkl").is_file() for name in STAGES)):
        return {name: pickle.loads((data_dir / f"{name}.pkl").read_bytes()) for name in STAGES}
    from thrustdyn.case import load_case
    from thrustdyn.studies.rig import RigSimulation, stages

    data_dir.mkdir(parents=True, exist_ok=True)
    stamp.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory(prefix="thrustdyn-bench-figures-") as tmp:
        sim = RigSimulation(load_case("decamillo-rig"), Path(tmp), quick=quick)
        found = {}
        for name in STAGES:
            print(f"computing stage {name} ...", file=sys.stderr, flush=True)
            sim._stage_warnings = []
            found[name] = getattr(stages, name).compute(sim)
            (data_dir / f"{name}.pkl").write_bytes(pickle.dumps(found[name]))
    stamp.write_text(data_fingerprint())
    return found


def draw_all(data: dict, out: Path, only: str = "") -> list[tuple[str, str, float, float]]:
    """Draw and save every figure; returns (stage, file name, CPU seconds to make the figure,
    CPU seconds to lay it out and save it) per figure."""
    import matplotlib.pyplot as plt

    from thrustdyn.plots.rig_stages import STAGE_FIGURES
    from thrustdyn.studies.rig.simulation import FIGURE_DPI

    try:
        from thrustdyn.plots.save import save_figure
    except ImportError:  # a version before plots.save (to compare): savefig, then close
        def save_figure(fig, path, dpi):
            fig.savefig(path, dpi=dpi)
            plt.close(fig)

    rows = []
    for stage, generate in STAGE_FIGURES.items():
        figures = generate(data[stage])
        while True:
            c0 = _cpu()
            try:
                name, fig = next(figures)
            except StopIteration:
                break
            if only and only not in name:
                plt.close(fig)
                continue
            c1 = _cpu()
            save_figure(fig, out / name, FIGURE_DPI)
            rows.append((stage, name, c1 - c0, _cpu() - c1))
    return rows


def run(data_dir: Path = DATA, out: Path | None = None, only: str = "",
        repeat: int = 3, size: str = SIZE) -> list[dict]:
    """Every figure drawn and saved `repeat` times after a warm-up (imports, font cache);
    per figure the least CPU over the repetitions (make + save), in total their sum and
    the CPU of the first repetition; the stages' data of ``size`` (module docstring)."""
    import matplotlib

    matplotlib.use("Agg")
    data = stage_data(data_folder(data_dir, size), quick=size == "quick")
    what = "quick stage data (thrustdyn run --quick settings)" if size == "quick" else \
        "the case's own stage data"
    with tempfile.TemporaryDirectory(prefix="thrustdyn-bench-figures-out-") as tmp:
        target = Path(out) if out is not None else Path(tmp)
        target.mkdir(parents=True, exist_ok=True)
        draw_all(data, target, only="pad_maps_bearing-1")  # warm-up: imports, font cache
        load = os.getloadavg()[0]
        passes, totals = [], []
        for _ in range(max(repeat, 1)):
            c0 = _cpu()
            passes.append(draw_all(data, target, only))
            totals.append(_cpu() - c0)
        load_after = os.getloadavg()[0]
    best = [min(same, key=lambda r: r[2] + r[3]) for same in zip(*passes)]
    least = sum(make + save for _, _, make, save in best)
    rows = [dict(name=f"every figure of thrustdyn run, {what}, make + lay out + save, CPU",
                 value=least,
                 unit="s CPU", target="", cpu_s=least,
                 note=f"{len(best)} figures, sum of each one's least CPU over {len(passes)} "
                      f"repetitions (make {sum(r[2] for r in best):.2f} s, lay out + save "
                      f"{sum(r[3] for r in best):.2f} s); whole passes "
                      f"{', '.join(f'{t:.2f}' for t in totals)} s; load average {load:.2f} "
                      f"before, {load_after:.2f} after")]
    rows += [dict(name=f"figure {stage}/{name}, CPU", value=make + save, unit="s CPU",
                  target="", cpu_s=make + save, note=f"make {make:.3f} s, save {save:.3f} s")
             for stage, name, make, save in best]
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--data", type=Path, default=DATA)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--only", default="")
    parser.add_argument("--profile", type=int, default=0)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--size", choices=SIZES, default=SIZE)
    args = parser.parse_args(argv)
    if args.profile:
        import cProfile
        import pstats

        stage_data(data_folder(args.data, args.size), quick=args.size == "quick")
        profile = cProfile.Profile()
        profile.enable()
        rows = run(args.data, args.out, args.only, args.repeat, args.size)
        profile.disable()
        pstats.Stats(profile).sort_stats("cumulative").print_stats(args.profile)
        pstats.Stats(profile).sort_stats("tottime").print_stats(args.profile)
    else:
        rows = run(args.data, args.out, args.only, args.repeat, args.size)
    for row in rows:
        print(f"{row['value']:7.3f} {row['unit']}  {row['name']}  {row['note']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
