"""`thrustdyn run`: the main job, the whole chain of the paper on a case (studies/rig/).

Mirrors thrustdyn.studies.rig.RigSimulation(case, out, quick, workers).run_all(stages):
pad maps, bearing curves, frequency responses, the four Table 4 waterfalls, lateral modes
with collar tilting stiffness, the axial chain, the Table 8 transients and the Table 7
summary, as NetCDF + PNG in --out, with report.md and report.html. Resumable: re-running
reads back every stage whose inputs did not change. Progress goes to stderr.
"""

from __future__ import annotations

from pathlib import Path

import typer

from thrustdyn.cli.common import (
    JSON_OPTION,
    STRICT_OPTION,
    check_out,
    emit_json,
    folder_option,
    prepare_out,
    progress_enabled,
    run_guarded,
)


def parse_stages(raw: str | None) -> list[str] | None:
    """'a,b' -> ['a', 'b'] (None: every stage).

    Parameters
    ----------
    raw : str or None
        Comma list of stage names (empty items dropped).

    Returns
    -------
    list of str or None
        The names, or None when raw is None.
    """
    if raw is None:
        return None
    return [part.strip() for part in raw.split(",") if part.strip()]


def run_main(case_name: str, out: Path, quick: bool, stages_raw: str | None,
             workers: int | None, json_output: bool) -> dict:
    """The main job: the rig simulation's stages on a case, data + figures + report.

    Parameters
    ----------
    case_name : str
        Case file (TOML) or built-in case name.
    out : Path
        Output folder.
    quick : bool
        Small grids (a fast first look, not converged).
    stages_raw : str or None
        Comma list of stages (None: all).
    workers : int or None
        Processes (None: all cores).
    json_output : bool
        Print the summary as JSON (else two lines); progress messages go to stderr.

    Returns
    -------
    dict
        Case, out, quick, per-stage results (with their findings), the stages computed and
        read back, the report paths, the elapsed time [s], the design-check warnings (every
        one, ``[stage] warning``) and their groups (one line per kind).
    """
    import time

    from thrustdyn.case import load_case
    from thrustdyn.progress import message as progress_message
    from thrustdyn.studies.rig import RigSimulation, check_stages
    from thrustdyn.studies.rig.report import warning_group_lines

    t0 = time.perf_counter()
    case = load_case(case_name)
    stages = check_stages(parse_stages(stages_raw))
    check_out(out)
    # every input is validated (case, stages, workers, settings) before the folder is made
    sim = RigSimulation(case, out, quick=quick, workers=workers,
                        progress=progress_enabled(json_output),
                        log=progress_message)
    out = prepare_out(out)
    results = sim.run_all(stages)
    report = out / "report.html"
    summary = {
        "case": case.name, "out": str(out), "quick": quick,
        "stages": {name: res.to_json() for name, res in results.items()},
        "computed": sim.computed, "reused": sim.reused,
        "report": {"markdown": str(out / "report.md"), "html": str(report)},
        "seconds": time.perf_counter() - t0,
        "warnings": [f"[{name}] {line}" for name, res in results.items() for line in res.warnings],
        "warning_groups": warning_group_lines((name, line) for name, res in results.items()
                                              for line in res.warnings),
    }
    if json_output:
        emit_json(summary)
    else:
        typer.echo(f"{case.name}: {len(results)} stage(s) in {summary['seconds']:.1f} s "
                   f"(computed: {', '.join(sim.computed) or 'none'}; "
                   f"read back: {', '.join(sim.reused) or 'none'})")
        typer.echo(f"report: {report}")
    return summary


def register(app: typer.Typer) -> None:
    """Add the ``run`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("run")
    def run_command(
        case: str = typer.Option("decamillo-rig", "--case",
                                 help="Case file (TOML) or built-in case name."),
        out: Path = folder_option(..., "--out", "Folder for data (NetCDF), figures (PNG) and the "
                                 "report (report.md, report.html)."),
        quick: bool = typer.Option(False, "--quick", help="Small grids: a fast first look "
                                   "(not converged)."),
        stages: str | None = typer.Option(
            None, "--stages", help="Comma list among pad_maps, bearing_curves, "
            "frequency_response, waterfalls, lateral, chain, coupled, transient, summary, "
            "stability, flow, nonsmooth, limit_cycles, ssv "
            "(default: all; "
            "a stage's inputs are computed or read back as needed)."),
        workers: int | None = typer.Option(None, "--workers",
                                              help="Processes (default: all cores)."),
        json_output: bool = JSON_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """The main job: every stage of the paper's chain on a case, data + figures + report."""
        summary = run_guarded(run_main, case, out, quick, stages, workers, json_output)
        if strict and summary["warnings"]:  # the stage lines already printed them, grouped
            typer.echo(f"error: --strict: {len(summary['warnings'])} design-check "
                       "warning(s) in this run (see the report)", err=True)
            raise typer.Exit(code=2)
