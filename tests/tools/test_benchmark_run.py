"""benchmarks/run.py: a run of some modules merges into the existing results file, keeping the
rows of the modules not run (parsed from the Markdown itself, with the issue-25 targets they
judge), and the committed results file reads back as it is written."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "run.py"
RESULTS = SCRIPT.parent / "output" / "results.md"


@pytest.fixture()
def bench_run():
    spec = importlib.util.spec_from_file_location("bench_run", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _module(folder: Path, name: str, value: float, target_id: str) -> None:
    (folder / f"bench_{name}.py").write_text(
        "def run():\n"
        f"    return [{{'name': '{name} figure', 'value': {value!r}, 'unit': 's CPU',\n"
        f"             'target': '<= 0.5', 'target_id': '{target_id}', 'cpu_s': {value!r},\n"
        f"             'note': 'made up (by hand)'}},\n"
        f"            {{'name': '{name} count', 'value': 3, 'unit': '', 'target': '-',\n"
        "             'note': ''}]\n")


def _lines(text: str, prefix: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith(prefix)]


def test_a_partial_run_keeps_the_other_modules_rows(bench_run, tmp_path, monkeypatch):
    """Without results.json (git-ignored, absent on a fresh clone), running one module keeps
    the other's rows as the Markdown has them, and its target row; the run module's rows are
    replaced."""
    modules = tmp_path / "benchmarks"
    modules.mkdir()
    _module(modules, "alpha", 0.25, "25.6-mc")
    _module(modules, "beta", 0.75, "25.4-help")
    monkeypatch.setattr(bench_run, "HERE", modules)
    markdown = tmp_path / "results.md"
    assert bench_run.main(["--markdown", str(markdown)]) == 0
    first = markdown.read_text()
    beta_rows = _lines(first, "| bench_beta: ")
    beta_target = [line for line in _lines(first, "| 25.4-help: ") if "bench_beta" in line]
    assert len(beta_rows) == 2 and len(beta_target) == 1 and "FAIL" in beta_target[0]

    markdown.with_suffix(".json").unlink()
    _module(modules, "alpha", 0.125, "25.6-mc")
    assert bench_run.main(["alpha", "--markdown", str(markdown)]) == 0
    second = markdown.read_text()
    assert _lines(second, "| bench_beta: ") == beta_rows
    assert [line for line in _lines(second, "| 25.4-help: ") if "bench_beta" in line] \
        == beta_target
    alpha = _lines(second, "| bench_alpha: alpha figure |")
    assert len(alpha) == 1 and "| 0.125 |" in alpha[0] and "| pass |" in alpha[0]
    assert "0.25" not in "".join(_lines(second, "| bench_alpha: "))


def test_the_committed_results_read_back_as_written(bench_run):
    """Every benchmark row and target row of benchmarks/output/results.md (rows edited by hand
    included) is what the table writes from the rows parsed out of it."""
    text = RESULTS.read_text()
    rows = bench_run.table_rows(text)

    def same(line):
        return re.sub(r"\s+", " ", line.strip())

    written = [same(line) for line in bench_run.table(rows).splitlines()[2:]]
    assert written == [same(line) for line in _lines(text, "| bench_")]
    targets = text[text.index("| issue 25 target |"):]
    assert sorted(same(line) for line in bench_run.issue_table(rows).splitlines()) \
        == sorted(same(line) for line in targets.strip().splitlines())
