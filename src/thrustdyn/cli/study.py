"""`thrustdyn study FILE --out DIR`: a grid or Monte Carlo study over case fields, resumable,
on local processes (default) or a Dask cluster.

Mirrors thrustdyn.studies.results.run_study on thrustdyn.studies.study_file.load_study; FILE
is a study TOML file or a built-in study (``rig-tolerances``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from thrustdyn.cli.common import (
    JSON_OPTION, STRICT_OPTION, check_out, conclude, folder_option, emit_json, progress_enabled, run_guarded,
)
from thrustdyn.cli.startup import skip_teardown

FAILED_POINTS_EXIT = 3
"""Exit status of a study in which a point failed (without ``--allow-failures``)."""


def run_study_command(file, out, dask, workers, figures, json_output):
    """Run a grid or Monte Carlo study file and print or return its summary.

    Parameters
    ----------
    file : str
        Study file (TOML) or built-in study name.
    out : Path
        Output folder (point records, study.nc, figures).
    dask : str or None
        'local:N' or a scheduler address 'tcp://HOST:PORT' (checked before the study is
        read); None: local processes.
    workers : int or None
        Local processes (None: the CPUs; 1: serial).
    figures : bool
        Write the study's PNG figures into out.
    json_output : bool
        Print the result as JSON (else a text summary).

    Returns
    -------
    dict
        The summary of ``thrustdyn.studies.results.run_study`` without its dataset (points,
        computed, reused, runner, seconds, probabilities, statistics, ranges, netcdf,
        warnings), with ``figures`` when written.
    """
    import functools
    import time

    from thrustdyn.processes import collection_paused

    freeze_at_exit()
    with collection_paused():  # the study's imports: no collection finds garbage in them
        from thrustdyn.processes import parse_dask
        from thrustdyn.studies.results import run_study
        from thrustdyn.studies.study_file import load_study

        check_out(out)
        mode = parse_dask(dask)  # a bad --dask value fails before the study is read
        if mode is not None and mode[0] == "address":
            import_dask_client()  # here, not with the collector running when the pool opens
        # (a LocalCluster's client is imported as the cluster starts, while the first task
        # runs: thrustdyn.processes.EarlyStartExecutor)
        study = load_study(file)
    # what the end of the command imports (the Dataset's, the figures', the sensitivity
    # indices' modules) is imported beside the tasks, from the moment the workers run, not
    # after the last one
    result = run_study(study, out, dask=dask, workers=workers,
                       progress=progress_enabled(json_output),
                       tail=functools.partial(import_end_modules, figures=figures,
                                              monte_carlo=study.kind == "monte_carlo"))
    if result["reused"]:  # on stderr, also with --json
        typer.echo(f"{study.name}: reused {result['reused']} of {result['points']} stored "
                   f"points from {Path(out) / 'points'}", err=True)
    ds = result.pop("dataset")
    if figures and ds is not None:
        from thrustdyn.bearing.parallel import parallel_scope

        with parallel_scope() as drawn:  # records the CPU of each forked figure process
            result["figures"] = write_figures(ds, out, figure_processes(dask, workers))
        if drawn.task_cpu_s and result["schedule"]:
            result["schedule"]["figures_cpu_s"] = list(drawn.task_cpu_s)
    if result["schedule"]:  # this process's CPU since it started, its work done
        result["schedule"]["client_cpu_at_done_s"] = time.process_time()
    if json_output:
        emit_json(result)
    else:
        typer.echo(f"{study.name} ({study.kind}): {result['points']} points, "
                   f"{result['computed']} computed, {result['reused']} reused, "
                   f"{result['failed_points']} failed "
                   f"({result['runner']}, {result['seconds']:.1f} s)")
        n = result["points"]
        for name, p in result.get("probabilities", {}).items():
            typer.echo(f"  P({name}) = {p['probability']:.3f} ± {p['standard_error']:.3f} "
                       f"(over {p['samples']} of {n} samples)")
        for name, s in result.get("statistics", {}).items():
            if s["n_computed"] == 0:
                typer.echo(f"  {name}: no sample computed")
                continue
            typer.echo(f"  {name}: mean {s['mean']:.4g}, std {s['std']:.3g}, "
                       f"5-95 % [{s['q05']:.4g}, {s['q95']:.4g}] "
                       f"(over {s['n_computed']} of {n} samples)")
        import numpy as np

        ranges = result.get("ranges", {})
        for name in ([] if ds is None or study.kind != "grid" else study.spec.outputs):
            computed = int(np.isfinite(ds[name].values.astype(float)).any(
                axis=tuple(range(len(study.dims), ds[name].ndim))).sum())
            if name not in ranges:
                typer.echo(f"  {name}: no point computed")
                continue
            lo, hi = ranges[name]
            typer.echo(f"  {name}: {lo:.4g} .. {hi:.4g} (over {computed} of {n} points)")
        if result["netcdf"]:
            typer.echo(f"wrote {result['netcdf']}")
    return result


def import_dask_client() -> None:
    """Import Dask's distributed client and LocalCluster (what ``--dask`` opens its pool with),
    when Dask is installed; without it the pool refuses ``--dask`` with its own message
    (:func:`thrustdyn.processes.open_pool`).

    Called, for a scheduler address, while the study command's imports run with the
    collector paused: imported when the pool opens, with the collector running, its full
    collections cost about 0.1 s of CPU before the first task (measured by the collector's
    callbacks on the 16-point grid). A ``local:N`` cluster imports it as it starts, at the
    first task (``thrustdyn.processes.EarlyStartExecutor``), the collector paused too.
    """
    try:
        import distributed  # noqa: F401
    except ImportError:
        pass


def freeze_at_exit() -> None:
    """At the interpreter's exit, freeze the garbage collector's objects (:func:`gc.freeze`)
    so that its final collections do not walk the whole scientific stack: about 0.6 s of CPU,
    serial, at the end of a study command, saved (the command's files are written and closed
    and its pool is closed by then; memory is returned to the system with the process).
    Registered once per process (:mod:`atexit`).
    """
    import atexit
    import gc

    if not _EXIT_FREEZE:
        atexit.register(gc.freeze)
        _EXIT_FREEZE.append(True)


_EXIT_FREEZE: list = []
"""Non-empty once :func:`freeze_at_exit` registered its hook in this process."""


FIGURE_DPI = 110
"""Resolution of the study's PNG figures [dots per inch]."""

FORK_WAIT_S = 2.0
"""Wall seconds the figures wait for a closed Dask client's threads to go idle before they
are drawn in forked processes (:func:`thrustdyn.processes.fork_is_safe`), else here."""


def figure_processes(dask: str | None, workers: int | None) -> int | None:
    """The processes the figures may be drawn by: the study's local processes, or a
    LocalCluster's workers (its cores are free once the cluster is closed); None (the CPUs)
    after a run on a scheduler's workers elsewhere.

    Parameters
    ----------
    dask : str or None
        The ``--dask`` value (checked).
    workers : int or None
        The ``--workers`` value.

    Returns
    -------
    int or None
        As ``workers`` of :func:`write_figures`.
    """
    from thrustdyn.processes import parse_dask

    mode = parse_dask(dask)
    if mode is None:
        return workers
    return mode[1] if mode[0] == "local" else None


SENSITIVITY_BARS_PER_FIGURE = 32
"""Bars of the sensitivity figure (one per output and input) that cost about as much as one
histogram or map to draw (measured at 8 outputs x 6 inputs: 0.39-0.45 s against 0.11-0.29 s
for a histogram of 48 samples): its weight in :func:`figure_weight`."""


def figure_weight(ds, name: str) -> float:
    """The relative cost of drawing one of a study's figures: 1 for a histogram, map or line,
    1 + (outputs x inputs) / SENSITIVITY_BARS_PER_FIGURE for the sensitivity bars.

    Parameters
    ----------
    ds : xarray.Dataset
        The study's dataset.
    name : str
        The figure's file name (``thrustdyn.plots.study.study_figure_makers``).

    Returns
    -------
    float
        Its weight (a histogram's cost = 1).
    """
    if name == "sensitivity.png":
        bars = ds.sizes.get("output", 0) * ds.sizes.get("input", 0)
        return 1.0 + bars / SENSITIVITY_BARS_PER_FIGURE
    return 1.0


def figure_shares(names: list[str], weights: list[float], n: int) -> list[list[str]]:
    """The figures split between ``n`` processes, the heaviest first, each to the process with
    the least weight so far (longest processing time first: the last process to finish, the
    serial end of the command, finishes as early as the weights allow).

    Parameters
    ----------
    names : list of str
        The figures, in the order they are listed.
    weights : list of float
        Their costs (:func:`figure_weight`).
    n : int
        Processes (>= 1).

    Returns
    -------
    list of list of str
        One share per process (in the listed order within a share); ties go to the first
        process.
    """
    load = [0.0] * n
    shares: list[list[int]] = [[] for _ in range(n)]
    for k in sorted(range(len(names)), key=lambda k: -weights[k]):  # stable: listed order
        j = load.index(min(load))
        shares[j].append(k)
        load[j] += weights[k]
    return [[names[k] for k in sorted(share)] for share in shares]


def write_figures(ds, out, workers: int | None) -> list[str]:
    """The study's PNG figures in ``out``, drawn by two forked processes when the study ran
    on several workers (shares of equal weight, :func:`figure_shares`: the figures are the
    serial end of the command), else here.

    Drawn here whatever ``workers`` when a figure hook is installed
    (``thrustdyn.plots.save.SAVE_HOOKS``: the tests read the figures in this process), when
    there is one figure, or when this process runs threads that make a fork unsafe
    (:func:`thrustdyn.processes.fork_is_safe`: a closed Dask client leaves only idle ones).

    Parameters
    ----------
    ds : xarray.Dataset
        The study's dataset.
    out : Path
        The output folder (it exists).
    workers : int or None
        The study's workers (None: the CPUs; 1: serial).

    Returns
    -------
    list of str
        The files written, in the order of ``study_figure_makers``.
    """
    from thrustdyn.plots.save import SAVE_HOOKS
    from thrustdyn.plots.study import save_study_figures, study_figure_makers
    from thrustdyn.processes import fork_is_safe, resolve_workers

    names = list(study_figure_makers(ds))
    n = min(2, resolve_workers(workers, len(names)))
    if n == 1 or SAVE_HOOKS or not fork_is_safe(wait_s=FORK_WAIT_S):
        return save_study_figures(ds, out, names, dpi=FIGURE_DPI)
    from thrustdyn.bearing.parallel import parallel_map

    parts = figure_shares(names, [figure_weight(ds, name) for name in names], n)
    done = parallel_map(_save_figures_task, [(ds, str(out), part) for part in parts], workers=n)
    written = dict(zip((name for part in parts for name in part),
                       (path for paths in done for path in paths)))
    return [written[name] for name in names]


def _save_figures_task(task) -> list[str]:
    """A worker's share of the figures: (dataset, folder, names) -> files written."""
    from thrustdyn.plots.study import save_study_figures

    ds, out, names = task
    return save_study_figures(ds, out, names, dpi=FIGURE_DPI)


def import_end_modules(figures: bool = True, monte_carlo: bool = False) -> None:
    """Import the modules the end of a study command needs, while the tasks run (after the
    Dataset's, ``thrustdyn.studies.results.import_dataset_modules``).

    The figures need matplotlib (through thrustdyn.plots); a Monte Carlo's sensitivity
    indices need scipy.stats (Spearman).

    Parameters
    ----------
    figures : bool
        The figures will be drawn.
    monte_carlo : bool
        The study is a Monte Carlo (sensitivity indices).
    """
    if monte_carlo:
        import scipy.stats  # noqa: F401
    if figures:
        import thrustdyn.plots.save  # noqa: F401
        import thrustdyn.plots.study  # noqa: F401


def conclude_failures(result: dict, strict: bool, allow_failures: bool) -> None:
    """Print every failed point's error as one ``failed:`` line on stderr (one per distinct
    error, naming its points); with failures, exit status 3, or 2 with ``--strict``, unless
    ``--allow-failures`` (and not ``--strict``).

    Parameters
    ----------
    result : dict
        The study's summary (``failures``, ``failed_points``, ``points``).
    strict : bool
        The ``--strict`` option: a failed point is an error (exit 2).
    allow_failures : bool
        The ``--allow-failures`` option: failed points leave the exit status 0.

    Raises
    ------
    typer.Exit
        Code 2 (strict) or FAILED_POINTS_EXIT (3) when a point failed.
    """
    from thrustdyn.studies.results import failure_lines

    n_failed = result["failed_points"]
    if not n_failed:
        return
    for line in failure_lines(result["failures"], result["points"]):
        typer.echo(f"failed: {line}", err=True)
    what = f"{n_failed} of {result['points']} points failed"
    if strict:
        typer.echo(f"error: --strict: {what}", err=True)
        raise typer.Exit(code=2)
    if not allow_failures:
        typer.echo(f"error: {what} (--allow-failures accepts them)", err=True)
        raise typer.Exit(code=FAILED_POINTS_EXIT)


def register(app: typer.Typer) -> None:
    """Add the ``study`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("study")
    def study_command(
        file: str = typer.Argument(..., help="Study file (TOML) or built-in study name"),
        out: Path = folder_option(..., "--out", "Output folder (records, study.nc, figures)"),
        dask: Optional[str] = typer.Option(
            None, "--dask", help="local:N (a Dask LocalCluster of N workers) or a scheduler "
                                 "address tcp://HOST:PORT; default: local processes"),
        workers: Optional[int] = typer.Option(
            None, "--workers", help="Local processes (default: the CPUs; 1: serial)"),
        figures: bool = typer.Option(True, "--figures/--no-figures", help="Write PNG figures"),
        allow_failures: bool = typer.Option(
            False, "--allow-failures", help="Exit status 0 even when points failed (they are "
                                            "still reported); without it, exit status 3"),
        json_output: bool = JSON_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Grid or Monte Carlo study over case fields: one record per point in OUT/points
        (a re-run reuses them), the results in OUT/study.nc with maps or histograms and
        sensitivity indices. A point where an output failed is reported (text, --json
        failures, study.nc failed) and makes the exit status 3 (--strict: 2) unless
        --allow-failures."""
        result = run_guarded(run_study_command, file, out, dask, workers, figures, json_output)
        # its records, study.nc and figures are written and closed, its pool and cluster
        # closed: the program ends without the interpreter's teardown (cli.startup)
        skip_teardown()
        conclude(result["warnings"], strict)
        conclude_failures(result, strict, allow_failures)
