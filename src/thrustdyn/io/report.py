"""A report of a study: Markdown and a self-contained HTML page showing every figure.

Sections are (title, text, figures, table, links, group) records; figures are PNG paths inside
the report folder; tables are lists of rows (first row = header); links name files beside the
report. A table of contents (HTML: links to the sections; Markdown: a list) can follow the
first sections. Nothing here computes physics.
"""

from __future__ import annotations

import base64
import html
import os
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class ReportSection:
    """One section of a report.

    Attributes
    ----------
    title : str
        Section heading.
    text : str
        Paragraphs separated by blank lines.
    figures : list of Path
        PNG files, relative to the report folder (or absolute).
    table : list of list of str, optional
        Header row, then data rows.
    links : list of (str, str)
        (label, path relative to the report folder) of files the section points to.
    group : str
        Heading the table of contents lists the section under ("": at the top level).
    """

    title: str
    text: str = ""
    figures: list[Path] = field(default_factory=list)
    table: list[list[str]] | None = None
    links: list[tuple[str, str]] = field(default_factory=list)
    group: str = ""


def _markdown_table(rows: list[list[str]]) -> str:
    head, *body = rows
    lines = ["| " + " | ".join(map(str, head)) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(map(str, r)) + " |" for r in body]
    return "\n".join(lines)


def _html_table(rows: list[list[str]]) -> str:
    head, *body = rows
    out = ["<table><thead><tr>" + "".join(f"<th>{html.escape(str(c))}</th>" for c in head)
           + "</tr></thead><tbody>"]
    out += ["<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in body]
    out.append("</tbody></table>")
    return "".join(out)


def _figure_name(section: ReportSection, k: int) -> str:
    """A figure's name in words for its alt text and caption: its section's title (and its
    place when the section shows several), never its file name."""
    n = len(section.figures)
    return section.title if n == 1 else f"{section.title} ({k + 1} of {n})"


def _contents(sections: list[ReportSection], first: int) -> tuple[list[str], str]:
    """The table of contents of sections[first:] as Markdown lines and HTML (links to the
    sections' anchors ``section-<index>``), grouped under each section's ``group``."""
    md = ["## Contents", ""]
    items: list[str] = []
    group, sub = None, []

    def close():
        if group:
            items.append(f"<li>{html.escape(group)}<ul>{''.join(sub)}</ul></li>")

    for k, section in enumerate(sections[first:], start=first):
        if section.group != group:
            close()
            group, sub = section.group, []
            if group:
                md.append(f"- {group}")
        # under its group, a section is named without the group's name in front
        name = section.title.removeprefix(f"{group}: ") if group else section.title
        link = f"<li><a href='#section-{k}'>{html.escape(name)}</a></li>"
        if group:
            sub.append(link)
            md.append(f"  - {name}")
        else:
            items.append(link)
            md.append(f"- {section.title}")
    close()
    return md + [""], f"<nav><h2>Contents</h2><ul>{''.join(items)}</ul></nav>"


def write_report(folder: str | Path, title: str, sections: list[ReportSection],
                 contents_after: int | None = None) -> Path:
    """Write folder/report.md and folder/report.html (figures embedded as base64 PNG).

    Parameters
    ----------
    folder : str or Path
        The report folder (created if absent); figure paths are relative to it.
    title : str
        Report title.
    sections : list of ReportSection
    contents_after : int, optional
        Place a table of contents of every section after this many sections (0: before the
        first; None: no table of contents).

    Returns
    -------
    Path
        The HTML file.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    md = [f"# {title}", ""]
    page = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}"
        "img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px}</style>",
        f"</head><body><h1>{html.escape(title)}</h1>",
    ]
    for k, section in enumerate(sections):
        if k == contents_after:
            toc_md, toc_html = _contents(sections, 0)
            md += toc_md
            page.append(toc_html)
        md += [f"## {section.title}", "", section.text, ""]
        page.append(f"<h2 id='section-{k}'>{html.escape(section.title)}</h2>")
        if section.text:
            page.append("".join(f"<p>{html.escape(p)}</p>" for p in section.text.split("\n\n")))
        if section.table:
            md += [_markdown_table(section.table), ""]
            page.append(_html_table(section.table))
        if section.links:
            md += [" · ".join(f"[{label}]({path})" for label, path in section.links), ""]
            page.append("<p>" + " · ".join(
                f"<a href='{html.escape(path, quote=True)}'>{html.escape(label)}</a>"
                for label, path in section.links) + "</p>")
        for k, fig in enumerate(section.figures):
            path = folder / fig  # an absolute fig stays as it is
            rel = Path(os.path.relpath(path, folder)).as_posix()
            name = html.escape(_figure_name(section, k))
            md += [f"![{_figure_name(section, k)}]({rel})", ""]
            data = base64.b64encode(path.read_bytes()).decode()
            page.append(f"<figure><img alt='{name}' src='data:image/png;base64,{data}'>"
                        f"<figcaption>{name}</figcaption></figure>")
    if contents_after is not None and contents_after >= len(sections):
        toc_md, toc_html = _contents(sections, 0)
        md += toc_md
        page.append(toc_html)
    page.append("</body></html>")
    (folder / "report.md").write_text("\n".join(md))
    out = folder / "report.html"
    out.write_text("\n".join(page))
    return out
