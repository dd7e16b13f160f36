"""The report of `thrustdyn run` opens with the answer: "Findings" first, then a table of
contents listing every section, the run's status and the design-check warnings grouped one line
per kind; the console prints the same groups; a resumed run's report keeps the findings.
Synthetic stages and records only (no physics is computed)."""

from __future__ import annotations

import hashlib
import json
import re
from types import SimpleNamespace

import pytest
import xarray as xr

from thrustdyn.case import load_case
from thrustdyn.netcdf import load_dataset, save_dataset
from thrustdyn.studies.rig import RigSimulation
from thrustdyn.studies.rig.findings import finding
from thrustdyn.studies.rig.manifest import MANIFEST, MANIFEST_SHA_ATTR, StageResult
from thrustdyn.studies.rig.report import (
    DESIGN_CHECKS_FILE,
    STAGE_TITLES,
    table_section,
    write_rig_report,
)

RE = ("rig at {load} kN: bearing bearing-1: direct side Re_max = {re} exceeds the turbulence "
      "onset 1000: the laminar film model is outside its regime there (try the turbulent option)")
HOT = "rig at 2 kN: bearing bearing-2: T_max = {t} °C exceeds the pad temperature limit 130 °C"
BENDING = finding("load", 159.0, "bending mode via collar tilt", None, "0 kN, 270 l/min",
                  "Coupled-model bending backward mode at 159.0 Hz.")
NO_BAND = finding("clearance", None, "dead band", None, "bearing-2, flooded housing",
                  "No dead band on bearing-2.")


def _result(name, findings=(), warnings=(), sections=()):
    return StageResult(name, {}, (), tuple(sections), computed=True, seconds=0.0,
                       compute_seconds=0.0, warnings=tuple(warnings), findings=tuple(findings))


def _headings(md):
    return re.findall(r"^## (.+)$", md, flags=re.M)


@pytest.fixture
def report(tmp_path):
    warnings = [RE.format(load=load, re=re) for load, re in ((0, 2400), (2, 2333), (5, 2467))]
    results = {
        "coupled": _result("coupled", [BENDING], warnings,
                           [table_section("Modes", "the modes", [["a"], [1.0]])]),
        "flow": _result("flow", [NO_BAND], warnings + [HOT.format(t=141.2), HOT.format(t=150.8)],
                        [table_section("Dead band", "the band", [["b"], [2.0]])]),
    }
    html = write_rig_report(tmp_path, results)
    return SimpleNamespace(out=tmp_path, md=(tmp_path / "report.md").read_text(),
                           html=html.read_text())


def test_the_report_opens_with_findings_then_contents(report):
    assert _headings(report.md)[:3] == ["Findings", "Contents", "Run"]
    assert re.findall(r"<h2[^>]*>([^<]+)</h2>", report.html)[:2] == ["Findings", "Contents"]
    findings = report.md.split("## Contents")[0]
    assert "| Axial load | 159.0 | bending mode via collar tilt |" in findings
    assert "Axial load: predicted axial lines at 159.0 Hz (bending mode via collar tilt)." in findings
    assert "Axial clearance: no axial line predicted. No line from: dead band (Oil supply)." \
        in findings
    # Table 4 order: the load case before the clearance case
    assert findings.index("| Axial load |") < findings.index("| Axial clearance |")


def test_the_table_of_contents_lists_every_section(report):
    sections = [h for h in _headings(report.md) if h != "Contents"]
    contents = report.md.split("## Contents")[1].split("\n## ")[0]
    listed, group = [], None
    for line in contents.splitlines():
        if line.startswith("- "):
            group = line[2:] if line[2:] in STAGE_TITLES.values() else None
            if group is None:
                listed.append(line[2:])
        elif line.startswith("  - "):  # a stage's section under the stage's name
            listed.append(f"{group}: {line[4:]}")
    assert listed == sections
    assert f"- {STAGE_TITLES['coupled']}\n  - Modes" in contents
    anchors = re.findall(r"<h2 id='(section-\d+)'>", report.html)
    links = re.findall(r"<a href='#(section-\d+)'>", report.html)
    assert anchors and sorted(links) == sorted(anchors)


def test_design_checks_are_one_line_per_kind_with_ranges_counts_and_stages(report):
    checks = report.md.split("## Design checks")[1].split("\n## ")[0]
    rows = [line for line in checks.splitlines() if line.startswith("| ")][1:]
    assert len(rows) == 2  # 8 warnings of 2 kinds
    validity, limit = rows
    assert "beyond the model's validity range" in validity
    assert "Re_max = 2333–2467" in validity and "rig at 0–5 kN" in validity
    assert "| 6 | coupled, flow |" in validity
    assert "beyond limits a bearing should not run at" in limit and "141.2–150.8 °C" in limit
    assert "| 2 | flow |" in limit
    assert f"]({DESIGN_CHECKS_FILE})" in checks and f"href='{DESIGN_CHECKS_FILE}'" in report.html
    every = json.loads((report.out / DESIGN_CHECKS_FILE).read_text())
    assert len(every["warnings"]) == 8 and [g["count"] for g in every["groups"]] == [6, 2]
    assert "Design-check warnings" not in report.md  # the per-warning table is gone


class _FakeChain:
    """A stage data object: no data file, one finding, repeated warnings."""

    def datasets(self):
        return []

    def summary(self):
        return {"f_Hz": 198.0}

    def findings(self):
        return [finding("rig", 198.0, "axial resonance", 0.5, "0 kN, 270 l/min",
                        "Axial chain mode at 198.0 Hz.")]


def _fake_chain_stage(monkeypatch):
    from thrustdyn.plots.rig_stages import STAGE_FIGURES
    from thrustdyn.studies.rig import stages
    from thrustdyn.studies.rig.sections import STAGE_SECTIONS

    def compute(sim):
        sim.add_warnings(RE.format(load=load, re=re) for load, re in
                         ((0, 2400), (2, 2333), (5, 2467), (8, 2500)))
        return _FakeChain()

    monkeypatch.setattr(stages.chain, "compute", compute)
    monkeypatch.setitem(STAGE_FIGURES, "chain", lambda data: [])
    monkeypatch.setitem(STAGE_SECTIONS, "chain", lambda data, figures: [
        table_section("Modes", "the chain's modes", [["f [Hz]"], [198.0]])])


def test_console_groups_the_warnings_and_a_resumed_run_keeps_the_findings(tmp_path, monkeypatch):
    _fake_chain_stage(monkeypatch)
    case = load_case("decamillo-rig")
    lines = []
    first = RigSimulation(case, tmp_path, log=lines.append).run_all(["chain"])["chain"]
    assert first.computed and first.findings[0]["line_Hz"] == 198.0
    warned = [line for line in lines if "warning:" in line]
    stage_lines = [line for line in warned if line.startswith("[chain]")]
    assert stage_lines == ["[chain] warning: beyond the model's validity range: 4 × "
                           + RE.format(load="0–8", re="2333–2500")]
    assert [line for line in lines if line.startswith("[run]")][0].startswith(
        "[run] 4 design-check warning(s), 1 kind(s)")
    assert len([line for line in warned if line.startswith("[run]")]) == 1
    assert len(first.warnings) == 4  # every warning kept in the record and the JSON
    (tmp_path / "report.md").unlink()
    again = RigSimulation(case, tmp_path).run_all(["chain"])["chain"]
    assert not again.computed and again.findings == first.findings
    assert "| rig | 198.0 | axial resonance | 0.5 |" in (tmp_path / "report.md").read_text()


def test_a_record_written_without_findings_has_none(tmp_path, monkeypatch):
    _fake_chain_stage(monkeypatch)
    RigSimulation(load_case("decamillo-rig"), tmp_path).run_all(["chain"])
    path = tmp_path / "chain" / MANIFEST
    ds = load_dataset(path)
    record = json.loads(ds.attrs["manifest"])
    del record["findings"]  # as an older thrustdyn wrote it
    text = json.dumps(record)
    save_dataset(xr.Dataset(attrs={**ds.attrs, "manifest": text,
                                   MANIFEST_SHA_ATTR: hashlib.sha256(text.encode()).hexdigest()}),
                 path)
    write_rig_report(tmp_path)
    md = (tmp_path / "report.md").read_text()
    findings = md.split("## Contents")[0]
    assert "No stage of this folder recorded a finding." in findings
    assert "did not record findings (re-run `thrustdyn run` to add theirs): chain." in findings


def test_a_stage_computed_inside_another_keeps_its_own_warnings(tmp_path, monkeypatch):
    from thrustdyn.plots.rig_stages import STAGE_FIGURES
    from thrustdyn.studies.rig import stages
    from thrustdyn.studies.rig.sections import STAGE_SECTIONS

    _fake_chain_stage(monkeypatch)

    def summary(sim):
        sim.add_warnings(["before its input: " + HOT.format(t=140.0)])
        sim.chain()  # its input, computed inside it
        sim.add_warnings(["after its input: " + HOT.format(t=145.0)])
        return _FakeChain()

    monkeypatch.setattr(stages.summary, "compute", summary)
    monkeypatch.setitem(STAGE_FIGURES, "summary", lambda data: [])
    monkeypatch.setitem(STAGE_SECTIONS, "summary", lambda data, figures: [])
    done = RigSimulation(load_case("decamillo-rig"), tmp_path).run_all(["summary"])
    assert [w.split(":")[0] for w in done["summary"].warnings] == ["before its input",
                                                                    "after its input"]
    assert len(done["chain"].warnings) == 4 and all("Re_max" in w for w in done["chain"].warnings)


def test_a_stage_label_of_a_table4_case_groups_under_that_case():
    from thrustdyn.studies.rig.report import _case_label

    assert _case_label("load") == "Axial load"
    assert _case_label("axial load: bearing-1") == "Axial load"
    assert _case_label("Axial clearance / oil temperature") == "Axial clearance"
    assert _case_label("decamillo-rig") == "decamillo-rig"
