"""The report shows every figure it is given, in Markdown and in self-contained HTML."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from thrustdyn.io.report import ReportSection, write_report


def test_report_embeds_figures_and_tables(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    fig.savefig(tmp_path / "line.png")
    plt.close(fig)
    html_path = write_report(tmp_path, "Rig", [
        ReportSection("Pad", "Text.", figures=["line.png"], table=[["a", "b"], [1, 2]]),
    ])
    page = html_path.read_text()
    assert "data:image/png;base64," in page and "<td>2</td>" in page
    md = (tmp_path / "report.md").read_text()
    assert "![line](line.png)" in md and "| 1 | 2 |" in md
