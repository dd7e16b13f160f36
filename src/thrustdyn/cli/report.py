"""`thrustdyn report`: rebuild report.md and report.html from the results already in a folder.

Mirrors thrustdyn.studies.rig.write_rig_report(out): reads the stage manifests written by
`thrustdyn run` (out/<stage>/stage.nc) and their figures; computes nothing. Stages absent from
the folder are listed as missing in the report.
"""

from __future__ import annotations

from pathlib import Path

import typer

from thrustdyn.cli.common import (
    JSON_OPTION, check_out, conclude, emit_json, folder_option, run_guarded,
)


def run_report(out: Path, json_output: bool) -> dict:
    """Rebuild report.md and report.html from the stage results in a folder.

    Parameters
    ----------
    out : Path
        Folder written by ``thrustdyn run``.
    json_output : bool
        Print the result as JSON (else one line).

    Returns
    -------
    dict
        ``out``, the report paths, the stages found and the stages missing,
        ``failing_files`` (stage -> files that fail verification), ``warnings`` (the
        stages' design-check warnings, every one) and ``warning_groups`` (one line per kind:
        count, each number's range, the stages).

    Raises
    ------
    InputError
        If out is not a folder.
    """
    from thrustdyn.errors import InputError
    from thrustdyn.studies.rig import STAGES, stage_records, write_rig_report
    from thrustdyn.studies.rig.report import failing_stage_files, warning_group_lines

    check_out(out)
    out = Path(out)
    if not out.is_dir():
        raise InputError("--out", str(out), "no such folder")
    found = stage_records(out)
    failing = failing_stage_files(out, found)
    html = write_rig_report(out, failing=failing)
    result = {"out": str(out), "report": {"markdown": str(out / "report.md"), "html": str(html)},
              "stages": sorted(found, key=STAGES.index),
              "missing": [s for s in STAGES if s not in found],
              "failing_files": failing,
              "warnings": [f"[{name}] {line}" for name in STAGES if name in found
                           for line in found[name].get("warnings") or []],
              "warning_groups": warning_group_lines(
                  (name, line) for name in STAGES if name in found
                  for line in found[name].get("warnings") or [])}

    if json_output:
        emit_json(result)
    else:
        typer.echo(f"report: {html} ({len(found)} stage(s)"
                   + (f"; missing: {', '.join(result['missing'])})" if result["missing"] else ")"))
    return result


def register(app: typer.Typer) -> None:
    """Add the ``report`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("report")
    def report_command(
        out: Path = folder_option(..., "--out", "Folder written by `thrustdyn run`."),
        json_output: bool = JSON_OPTION,
        strict: bool = typer.Option(
            False, "--strict", help="Exit status 2 when a data file of the folder fails its "
            "verification (missing, changed or corrupted) or a stage has design-check "
            "warnings."),
    ):
        """Rebuild the report (Markdown + self-contained HTML) from the data in --out; every
        data file and figure is verified against its stage's checksums and a failing one is
        named (warning lines, the report, --json failing_files)."""
        result = run_guarded(run_report, out, json_output)
        conclude([f"stage {name}: {line} (re-run `thrustdyn run` to recompute it)"
                  for name, lines in result["failing_files"].items() for line in lines]
                 + result["warning_groups"], strict)
