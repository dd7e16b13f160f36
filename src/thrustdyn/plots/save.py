"""Saving a figure as PNG, laid out once and drawn once.

``Figure.savefig`` on a figure with a layout engine (constrained or tight layout, or the
placeholder ``tight_layout()`` leaves behind) draws it twice: once with rendering disabled,
after running the layout, then again for the pixels. The layout depends only on the figure's
content and its dpi, so :func:`save_figure` runs it at the saving dpi and removes the engine:
the PNG is drawn once, with the same layout (the same pixels). A bare ``Figure`` gets its Agg
canvas first, so that the layout and the drawing measure the text with one renderer. Axes
titles matplotlib places itself are fixed at their default place while the figure is laid out
and drawn (each automatic placement re-measures the y axes beside the title, at every layout
pass and draw), after checking with matplotlib's own placement, once, that none of them
moves; if one would, the layout is run again as matplotlib does. The PNG is compressed at
zlib level PNG_COMPRESS_LEVEL (the pixels do not depend on it, only the file's size and the
time spent deflating).
"""

from __future__ import annotations

import os
from pathlib import Path

from collections.abc import Callable

from matplotlib.backend_bases import FigureCanvasBase
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

PNG_COMPRESS_LEVEL = 3
"""zlib level of the PNG files written (0-9; Pillow's default is 6). At 3 deflating costs about
40 % less CPU than at 6 on the rig's figures, and the files come out within about 5 % of the
size (lossless either way: the same pixels)."""

SAVE_HOOKS: list[Callable[[Figure, Path], None]] = []
"""Called as ``hook(fig, path)`` on every figure :func:`save_figure` writes, once it is laid
out and drawn, just before it is closed (the tests read each figure's titles, labels and legend
entries through it)."""


def save_figure(fig: Figure, path: str | Path, dpi: float) -> Path:
    """Write a figure as PNG at the given resolution, laid out once, and close it; the file
    appears whole or not at all (a temporary file renamed).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (from pyplot or a bare ``Figure``); its size in inches is kept.
    path : str or Path
        The PNG file to write.
    dpi : float
        Resolution [dots per inch]; the layout is solved at this resolution, as
        ``savefig(dpi=dpi)`` would.

    Returns
    -------
    Path
        The file written.
    """
    import matplotlib.pyplot as plt

    path = Path(path)
    if type(fig.canvas) is FigureCanvasBase:  # a bare Figure: the PNG's canvas lays it out too,
        FigureCanvasAgg(fig)  # so the layout and the pixels share one renderer (text metrics)
    engine = fig.get_layout_engine()
    fig.set_dpi(dpi)
    fixed = _fix_titles(fig)
    start = [(ax, ax.get_position(original=True), ax.get_position()) for ax in fig.axes]
    if engine is not None:
        engine.execute(fig)  # constrained or tight layout: here, once; a placeholder: nothing
    if fixed and not _titles_in_place(fig, fixed):  # a title has to move: from the start again,
        for ax in fixed:  # with the titles placed by matplotlib
            ax._autotitlepos = True
        for ax, original, active in start:
            ax._set_position(original, which="original")
            ax._set_position(active, which="active")
        if engine is not None:
            engine.execute(fig)
    if engine is not None:
        fig.set_layout_engine(None)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")  # atomic: a full disk leaves no
    try:  # empty or half PNG under the name
        fig.savefig(tmp, dpi=dpi, format="png",
                    pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
        tmp.replace(path)
        for hook in SAVE_HOOKS:
            hook(fig, path)
    finally:
        tmp.unlink(missing_ok=True)
        plt.close(fig)  # a figure made by pyplot leaves its registry; a bare Figure: nothing
    return path


def _all_axes(fig: Figure) -> list:
    """The figure's axes and their child axes (secondary axes, insets)."""
    found = []
    for ax in fig.axes:
        found += [ax, *getattr(ax, "child_axes", ())]
    return found


def _titles(ax) -> list:
    """The centre, left and right titles of an axes."""
    return [ax.title, ax._left_title, ax._right_title]


def _fix_titles(fig: Figure) -> list:
    """Fix the titles matplotlib places itself (above the ticks of an x axis on top, above a y
    offset text) at their default place, y = 1 above the axes, in a figure of plain 2-D axes
    (3-D and polar axes place their titles above their own ticks). An automatically placed
    title re-measures every y axis beside it at each layout pass and draw; a fixed one does
    not. :func:`_titles_in_place` then checks, with matplotlib's own placement, that each stays
    where it would have been put. Returns the axes whose titles were fixed."""
    axes = _all_axes(fig)
    if any(ax.name != "rectilinear" or not all(hasattr(ax, name) for name in (
            "_autotitlepos", "_update_title_position", "_set_position", "_left_title",
            "_right_title")) for ax in axes):
        return []  # 3-D or polar axes, or another matplotlib: titles placed as it does
    fixed = []
    for ax in axes:
        if ax._autotitlepos is True and any(t.get_text() for t in _titles(ax)):
            ax._autotitlepos = False  # the flag set_title(y=...) clears
            fixed.append(ax)
    return fixed


def _titles_in_place(fig: Figure, fixed: list) -> bool:
    """Whether matplotlib's automatic placement, at the laid-out positions, leaves every fixed
    title where it stands (else they are placed automatically again)."""
    renderer = fig._get_renderer()
    for ax in fixed:
        before = [t.get_position() for t in _titles(ax)]
        ax._autotitlepos = True
        ax._update_title_position(renderer)
        ax._autotitlepos = False
        if [t.get_position() for t in _titles(ax)] != before:
            return False
    return True
