"""Report of the main job: the section records a stage stores (fig_section, table_section;
the stages' own sections are written by studies/rig/sections.py from their results) and
report.md / report.html of an out folder, written from the stages' records alone.

The report opens with the answer: "Findings" (every stage's predicted axial lines and
conclusions per Table 4 case, studies/rig/findings.py), then a table of contents, the run's
status and the design-check warnings grouped one line per kind (studies.warning_groups),
framed as the model's validity range or limits a bearing should not run at; the full list of
warnings is the data file DESIGN_CHECKS_FILE beside the report."""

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
                "flow": "Oil supply", "nonsmooth": "Rattling collar",
                "limit_cycles": "Self-excited vibration", "ssv": "Axial lines (SSV map)"}
"""A stage's name in words, as the report's headings say it (the tables of the run keep the
names ``--stages`` takes)."""


DESIGN_CHECKS_FILE = "design_checks.json"
"""Every design-check warning of the report's stages (``warnings``: stage, warning, kind) and
their groups (``groups``: text, count, stages, kind), beside report.md."""

FINDINGS_TITLE = "Findings"
"""The report's first section."""


def _table4_key(case: str) -> str | None:
    """The Table 4 key a finding's case names: the key itself, or its title in any letter
    case, alone or before ": <bearing>" or " / <other title>" (the stages' labels); None for
    another case."""
    from thrustdyn.studies.rig.settings import TABLE4_TITLES

    if case in TABLE4_TITLES:
        return case
    head = case.split(": ")[0].split(" / ")[0].strip().lower()
    return next((key for key, title in TABLE4_TITLES.items() if head == title.lower()), None)


def _case_label(case: str) -> str:
    """A finding's case in words: its Table 4 case's title (capitalised), else the name as
    given."""
    from thrustdyn.studies.rig.settings import TABLE4_TITLES

    key = _table4_key(case)
    if key is None:
        return case
    title = TABLE4_TITLES[key]
    return title[:1].upper() + title[1:]


def _case_order(case: str) -> tuple:
    from thrustdyn.studies.rig.settings import TABLE4_STUDIES

    key = _table4_key(case)
    return (TABLE4_STUDIES.index(key),) if key is not None else (len(TABLE4_STUDIES),)


def findings_section(records: dict):
    """The report's first section: per Table 4 case, the predicted axial lines (frequency,
    mechanism, amplitude, where in (load, flow), stage) as a table, and one short paragraph
    per case (its lines, and the mechanisms that put no line there).

    Parameters
    ----------
    records : dict of str to dict
        Stage records by name (``findings``: studies/rig/findings.py records; a record
        written without the key has none).

    Returns
    -------
    thrustdyn.io.report.ReportSection
    """
    from thrustdyn.io.report import ReportSection

    found = [(name, f) for name in STAGES if name in records
             for f in records[name].get("findings") or []]
    without = [name for name in STAGES if name in records and "findings" not in records[name]]
    cases: dict[str, list] = {}
    for name, f in found:
        cases.setdefault(_case_label(f["case"]), []).append((name, f))
    order = sorted(cases, key=lambda c: (_case_order(cases[c][0][1]["case"]),
                                         list(cases).index(c)))
    rows = [["case", "line [Hz]", "mechanism", "amplitude at the probe [µm]",
             "where in (load, flow)", "stage", "finding"]]
    paragraphs = [
        "What the run predicts on an axial probe, per Table 4 case: every line a stage "
        "predicts (its frequency, mechanism, the amplitude where the stage computes one, and "
        "where in static load and oil flow it appears), and the mechanisms that put no line "
        "there (line –). Each row is one stage's own result; the stage's section below has "
        "its figures and assumptions."]
    if any(r.get("quick") for r in records.values()):
        paragraphs.append("QUICK RUN (--quick): small grids; these findings are a first look, "
                          "not converged results.")
    for case in order:
        items = cases[case]
        lines = sorted((f for _, f in items if f["line_Hz"] is not None),
                       key=lambda f: f["line_Hz"])
        for name, f in sorted(items, key=lambda item: (item[1]["line_Hz"] is None,
                                                       item[1]["line_Hz"] or 0.0)):
            rows.append([case, "–" if f["line_Hz"] is None else f"{f['line_Hz']:.1f}",
                         f["mechanism"],
                         "–" if f["amplitude_um"] is None else format_cell(f["amplitude_um"]),
                         f["where"], STAGE_TITLES.get(name, name), f["text"]])
        said = ", ".join(f"{f['line_Hz']:.1f} Hz ({f['mechanism']})" for f in lines)
        silent = list(dict.fromkeys(f"{f['mechanism']} ({STAGE_TITLES.get(name, name)})"
                                    for name, f in items if f["line_Hz"] is None))
        text = f"{case}: " + (f"predicted axial lines at {said}." if lines
                              else "no axial line predicted.")
        if silent:
            text += " No line from: " + ", ".join(silent) + "."
        paragraphs.append(text)
    if not found:
        paragraphs.append("No stage of this folder recorded a finding.")
    if without:
        paragraphs.append("Stages computed by a thrustdyn that did not record findings (re-run "
                          "`thrustdyn run` to add theirs): " + ", ".join(without) + ".")
    return ReportSection(FINDINGS_TITLE, "\n\n".join(paragraphs),
                         table=rows if len(rows) > 1 else None)


def design_checks_section(out_dir: Path, records: dict):
    """The design-check warnings of the stages grouped one line per kind (its count, each
    number's range, the stages it covers), framed by kind: beyond the model's validity range,
    or beyond limits a bearing should not run at; writes every warning to DESIGN_CHECKS_FILE.

    Parameters
    ----------
    out_dir : Path
        The run's out folder (DESIGN_CHECKS_FILE is written there).
    records : dict of str to dict
        Stage records by name (``warnings``).

    Returns
    -------
    thrustdyn.io.report.ReportSection or None
        None when no stage has a warning.
    """
    from thrustdyn.io.report import ReportSection
    from thrustdyn.pad.design_checks import FINDING_KIND_TITLES, finding_kind
    from thrustdyn.studies.warning_groups import group_warnings

    items = [(name, line) for name in STAGES if name in records
             for line in records[name].get("warnings") or []]
    groups = group_warnings(items, merge_names=True)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / DESIGN_CHECKS_FILE).write_text(json.dumps({
        "warnings": [{"stage": n, "warning": w, "kind": finding_kind(w)} for n, w in items],
        "groups": [{"text": g.text, "count": g.count, "stages": list(g.sources),
                    "kind": g.kind} for g in groups]}, indent=1, ensure_ascii=False) + "\n")
    if not groups:
        return None
    order = list(FINDING_KIND_TITLES)
    rows = [["kind", "warning (each number: its value or range)", "count", "stages"]]
    for g in sorted(groups, key=lambda g: order.index(g.kind)):
        rows.append([FINDING_KIND_TITLES[g.kind], g.text, str(g.count),
                     ", ".join(map(str, g.sources))])
    counts = {k: sum(g.count for g in groups if g.kind == k) for k in order}
    what = {"validity": ("a laminar film where the local Reynolds number says turbulent, an "
                         "oil temperature outside its viscosity law's range: the numbers there "
                         "are extrapolations of the model, not predictions"),
            "limit": ("pad temperature, minimum film, a starved or dry inlet: the numbers are "
                      "the model's, for a state no bearing should run at")}
    text = [f"{len(items)} design-check warnings of {len(groups)} kinds on the solutions behind "
            "the stages, one line per kind (warnings equal up to their numbers and the bearing "
            "or side they name)."]
    for kind, words in what.items():
        title = FINDING_KIND_TITLES[kind]
        text.append(f"{title[:1].upper()}{title[1:]}: {counts[kind]} warnings ({words})."
                    if counts[kind] else f"None {title} ({words.split(':')[0]}).")
    if counts["other"]:
        text.append(f"Other findings: {counts['other']}.")
    text = " ".join(text)
    return ReportSection("Design checks", text, table=rows,
                         links=[("every warning (JSON)", DESIGN_CHECKS_FILE)])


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
                         "warnings": list(res.warnings), "findings": list(res.findings),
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
    sections = [findings_section(records),
                ReportSection("Run", "\n\n".join(intro), table=status)]
    checks = design_checks_section(out_dir, records)
    if checks is not None:
        sections.append(checks)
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
                                          sec.get("table"),
                                          group=STAGE_TITLES.get(name, name)))
    return write_report(out_dir, f"thrustdyn report: {case.get('name', 'run')}", sections,
                        contents_after=1)


def warning_sources_text(group) -> str:
    """The stages a group of warnings comes from, in words (``stage flow``, ``stages a, b``).

    Parameters
    ----------
    group : thrustdyn.studies.warning_groups.WarningGroup
        Warnings grouped with stage names as their sources.

    Returns
    -------
    str
    """
    names = ", ".join(map(str, group.sources))
    return f"stage {names}" if len(group.sources) == 1 else f"stages {names}"


def warning_group_lines(items, sources: bool = True) -> list[str]:
    """Design-check warnings of stages in one line per kind: what the kind is (the model's
    validity range or a bearing limit), the count, the warning with each number's value or
    range, and the stages (studies.warning_groups.group_warnings).

    Parameters
    ----------
    items : iterable of (str, str)
        (stage name, warning) pairs.
    sources : bool
        Name the stages of each line (False: the lines of one stage).

    Returns
    -------
    list of str
        E.g. ``beyond the model's validity range: 7 × ... Re_max = 2333–2400 exceeds ...
        (stages bearing_curves, chain)``, in the order each kind first occurs.
    """
    from thrustdyn.pad.design_checks import FINDING_KIND_TITLES
    from thrustdyn.studies.warning_groups import group_warnings

    out = []
    for g in group_warnings(items, merge_names=True):
        line = g.line(warning_sources_text(g) if sources else "")
        out.append(f"{FINDING_KIND_TITLES[g.kind]}: {line}")
    return out
