"""Report of the main job: the section records a stage stores (fig_section, table_section;
the stages' own sections are written by studies/rig/sections.py from their results) and
report.md / report.html of an out folder, written from the stages' records alone."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.studies.rig.manifest import stage_records
from thrustdyn.studies.rig.settings import STAGES


STAGE_TITLES = {"pad_maps": "Pad maps", "bearing_curves": "Bearing curves",
                "frequency_response": "Frequency response", "waterfalls": "Sensitivity maps",
                "lateral": "Lateral modes", "chain": "Axial chain",
                "coupled": "Coupled axial-lateral model", "transient": "Transients",
                "summary": "Summary", "stability": "Pad and collar stability",
                "flow": "Oil supply", "nonsmooth": "Rattling collar"}
"""A stage's name in words, as the report's headings say it (the tables of the run keep the
names ``--stages`` takes)."""


def fig_section(title: str, caption: str, figure: str) -> dict:
    """A report section showing one figure.

    Parameters
    ----------
    title : str
        Section title.
    caption : str
        Caption (numbered 'Figure n.' when the report is written).
    figure : str
        PNG path relative to the out folder.

    Returns
    -------
    dict
        Section record: title, text, figures, table (None).
    """
    return {"title": title, "text": caption, "figures": [figure], "table": None}


def table_section(title: str, text: str, rows: list[list]) -> dict:
    """A report section showing one table.

    Parameters
    ----------
    title : str
        Section title.
    text : str
        Text above the table.
    rows : list of list
        Header row, then data rows; numbers are formatted by format_cell.

    Returns
    -------
    dict
        Section record: title, text, figures (none), table (rows of str).
    """
    return {"title": title, "text": text, "figures": [],
            "table": [[format_cell(c) for c in row] for row in rows]}


def format_cell(value) -> str:
    """A table cell as text: integral floats without decimals, others with 4 significant
    digits, non-finite as '–', anything else through str().

    Parameters
    ----------
    value : object
        The cell (a number in the unit its column header states, or text).

    Returns
    -------
    str
    """
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if not math.isfinite(v):
            return "–"
        if v == round(v) and abs(v) < 1e7:
            return f"{v:.0f}"
        return f"{v:.4g}"
    return str(value)


def failing_stage_files(out_dir: str | Path, records: dict) -> dict[str, list[str]]:
    """The data files and figures of stage records read from disk that are missing or fail
    their recorded SHA-256 (the check a resumed run makes before reusing a stage).

    Parameters
    ----------
    out_dir : str or Path
        The run's out folder.
    records : dict of str to dict
        :func:`stage_records` (records with ``file_sha256``).

    Returns
    -------
    dict of str to list of str
        Stage name -> "<file>: <reason>" lines, only for stages with a failing file.
    """
    from thrustdyn.studies.rig.manifest import stage_files_failing

    found = {name: stage_files_failing(Path(out_dir), record) for name, record in records.items()}
    return {name: lines for name, lines in found.items() if lines}


def write_rig_report(out_dir: str | Path, results: dict | None = None,
                     failing: dict[str, list[str]] | None = None) -> Path:
    """Write out_dir/report.md and report.html from the stages' records.

    Parameters
    ----------
    out_dir : str or Path
        A folder written by ``thrustdyn run``.
    results : dict of str to StageResult, optional
        The stages of this run; the others are read from their manifests on disk.
    failing : dict of str to list of str, optional
        :func:`failing_stage_files` of the stages read from disk, when the caller has it
        (None: computed here). The report names them.

    Returns
    -------
    Path
        The HTML report.

    Raises
    ------
    InputError
        If the folder holds no stage, or a figure of this run's stages is missing (naming it).
        A stage absent from the folder is listed as missing in the report; the files of the
        stages read from disk that fail verification are listed (a missing figure is left
        out).
    """
    from thrustdyn.io.report import ReportSection, write_report

    out_dir = Path(out_dir)
    records = stage_records(out_dir)
    if failing is None:
        failing = failing_stage_files(out_dir, {name: record for name, record in records.items()
                                                if name not in (results or {})})
    for name, res in (results or {}).items():
        records[name] = {"summary": res.summary, "files": list(res.files),
                         "sections": list(res.sections), "compute_seconds": res.compute_seconds,
                         "warnings": list(res.warnings),
                         **{k: v for k, v in records.get(name, {}).items()
                            if k in ("case", "quick")}}
    if not records:
        raise InputError("out", str(out_dir), "no thrustdyn run results in this folder "
                         "(run `thrustdyn run --out` first)")
    first = next(iter(records.values()))
    case = first.get("case", {})
    missing = [s for s in STAGES if s not in records]
    intro = [f"Case: {case.get('name', '?')} — {case.get('description', '')}".rstrip(" —"),
             ("Every number and figure below is computed by thrustdyn from the case inputs "
              "(a blind prediction): the reference paper's results are withheld and never used "
              "or reproduced here. Figure captions name the paper figure whose form each one "
              "takes.")]
    if any(r.get("quick") for r in records.values()):
        intro.append("QUICK RUN: small grids (--quick); not converged results.")
    if missing:
        intro.append("INCOMPLETE: stages not in this folder: " + ", ".join(missing) + ".")
    inputs = {json.dumps(r.get("case"), sort_keys=True) for r in records.values()}
    if len(inputs) > 1 or len({bool(r.get("quick")) for r in records.values()}) > 1:
        intro.append("WARNING: the stages in this folder were computed from different case "
                     "inputs or grids; re-run `thrustdyn run` to make them consistent.")
    if failing:
        intro.append("DATA FILES THAT FAIL VERIFICATION (missing, changed or corrupted; re-run "
                     "`thrustdyn run` to recompute their stages): " + "; ".join(
                         f"{name}/{line}" if not line.startswith(f"{name}/") else line
                         for name, lines in failing.items() for line in lines) + ".")
    status = [["stage", "compute time [s]", "files"]]
    for name in STAGES:
        if name in records:
            status.append([name, f"{float(records[name].get('compute_seconds', 0.0)):.1f}",
                           str(len(records[name]["files"]))])
        else:
            status.append([name, "missing", "0"])
    sections = [ReportSection("Run", "\n\n".join(intro), table=status)]
    flagged = [[name, line] for name in STAGES if name in records
               for line in records[name].get("warnings") or []]
    if flagged:
        sections.append(ReportSection(
            "Design-check warnings",
            "Findings of the design checks on the solutions behind each stage (temperatures "
            "outside the oil's viscosity law or above the pad limit, films below the minimum): "
            "the numbers of these stages describe states no bearing should run at.",
            table=[["stage", "warning"], *flagged]))
    named_bad = {line.split(": ", 1)[0] for lines in failing.values() for line in lines}
    n_fig = 0
    for name in STAGES:
        if name not in records:
            continue
        for sec in records[name]["sections"]:
            figures = []
            for fig in sec.get("figures") or []:
                if not (out_dir / fig).is_file() and fig in named_bad:
                    continue  # named in the run section's list of failing files
                if not (out_dir / fig).is_file():
                    raise InputError("figure", fig, f"referenced by stage '{name}' but missing "
                                     f"from {out_dir} (re-run `thrustdyn run`)")
                figures.append(Path(fig))
            text = sec.get("text") or ""
            if figures:
                n_fig += 1
                text = f"Figure {n_fig}. {text}"
            sections.append(ReportSection(f"{STAGE_TITLES.get(name, name)}: {sec['title']}",
                                          text, figures,
                                          sec.get("table")))
    return write_report(out_dir, f"thrustdyn report: {case.get('name', 'run')}", sections)
