"""What a reader of a figure reads, checked through its artists (not its pixels): a title, axis
labels in words with a unit, and a legend whose every entry names something drawn.

:func:`figure_text_problems` lists what a figure lacks; the tests' conftest runs it on every
figure a test saves through :func:`thrustdyn.plots.save.save_figure` (its ``SAVE_HOOKS``).
"""

from __future__ import annotations

import re

import numpy as np
from matplotlib.collections import Collection
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

UNIT = re.compile(r"\[[^\]]+\]")
"""A unit in brackets: ``[µm]``, ``[Hz]``, ``[-]`` for a pure number."""

WORD = re.compile(r"[^\W\d_]{3,}")
"""A word of three letters or more (a label is not only a symbol)."""


def _has_data(ax) -> bool:
    """Whether an axes draws anything (lines, collections, images, patches beyond the frame)."""
    return bool(ax.lines or ax.collections or ax.images or ax.patches)


def _tick_labels_shown(axis) -> bool:
    """Whether an axis prints tick labels (a shared axis of an upper panel or a twin does not)."""
    if not axis.get_visible():
        return False
    return any(t.get_visible() and t.get_text() for t in axis.get_ticklabels())


def _categorical(axis) -> bool:
    """Whether an axis's tick labels are names (bodies, cases), not numbers: no unit then."""
    texts = [t.get_text() for t in axis.get_ticklabels() if t.get_text()]
    plain = [re.sub(r"\\mathdefault|\\times|[${}^\s\u2212+\-.,0-9e×]", "", t) for t in texts]
    return bool(texts) and any(plain)


def _label_problem(where: str, text: str, categorical: bool = False) -> str | None:
    if not text.strip():
        return f"{where}: no label"
    if not WORD.search(text):
        return f"{where}: label {text!r} has no word"
    if not categorical and not UNIT.search(text):
        return f"{where}: label {text!r} has no unit in brackets ([-] for a pure number)"
    return None


def _inside(ax, x, y) -> bool:
    """Whether some of the points (x, y) lie strictly inside the axes' view (not on its edge),
    judged in the axes' own coordinates (0 to 1 across the view, whatever the scale: a point
    two decades above a log axis's floor is inside, though far below 1e-9 of its span)."""
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    if x.size == 0 or y.size == 0:
        return False
    x, y = np.broadcast_arrays(x, y) if x.size == y.size or 1 in (x.size, y.size) else (x, y[:0])
    if x.size == 0:
        return False
    with np.errstate(invalid="ignore", divide="ignore"):
        u = ax.transAxes.inverted().transform(ax.transData.transform(np.column_stack([x, y])))
    tol = 1e-9
    ok = (u[:, 0] > tol) & (u[:, 0] < 1 - tol) & (u[:, 1] > tol) & (u[:, 1] < 1 - tol)
    return bool(np.any(ok))


def _line_inside(ax, line: Line2D) -> bool:
    x, y = line.get_xdata(orig=False), line.get_ydata(orig=False)
    trans = line.get_transform()
    if trans != ax.transData:  # an axvline / axhline: axes coordinates on one side
        xy = np.column_stack([np.asarray(x, float), np.asarray(y, float)])
        if xy.size == 0:
            return False
        disp = trans.transform(xy)
        data = ax.transData.inverted().transform(disp)
        x, y = data[:, 0], data[:, 1]
        if np.allclose(x, x[0]):  # vertical line: inside if its x is
            return _inside(ax, x[:1], [np.mean(ax.get_ylim())])
        if np.allclose(y, y[0]):
            return _inside(ax, [np.mean(ax.get_xlim())], y[:1])
    if _inside(ax, x, y):
        return True
    if line.get_linestyle() in ("None", "", " "):
        return False
    # a line whose points all lie on the frame (two points at the limits) still draws its
    # segments across the view: their midpoints are inside
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    if x.size < 2 or x.size != y.size:
        return False
    return _inside(ax, 0.5 * (x[1:] + x[:-1]), 0.5 * (y[1:] + y[:-1]))


def _drawn(ax, artist) -> bool:
    """Whether a labelled artist shows something inside its axes."""
    if not artist.get_visible():
        return False
    if ax.name == "3d":  # projected: drawn if it holds finite data
        data = getattr(artist, "_verts3d", None)
        if data is not None:
            return any(np.isfinite(np.asarray(c, float)).any() for c in data)
    if isinstance(artist, Line2D):
        return _line_inside(ax, artist)
    if isinstance(artist, Collection):
        offsets = artist.get_offsets()
        if len(offsets) and artist.get_offset_transform() == ax.transData:
            return _inside(ax, offsets[:, 0], offsets[:, 1])
        return any(len(p.vertices) for p in artist.get_paths())
    if isinstance(artist, Patch):
        return artist.get_path() is not None
    return True


def _empty(artist) -> bool:
    if isinstance(artist, Line2D):
        return len(artist.get_xdata()) == 0
    if isinstance(artist, Collection):
        return not any(len(p.vertices) for p in artist.get_paths())
    return False


def _style_key_drawn(ax, proxy) -> bool:
    """Whether an empty proxy artist keys a style that is drawn in its axes (a black dashed
    'unstable' entry for the dashed lines of every colour; a grey band for the bands drawn)."""
    if not _empty(proxy):
        return False
    if isinstance(proxy, Line2D):
        return any(line is not proxy and not _empty(line) and _drawn(ax, line)
                   and line.get_linestyle() == proxy.get_linestyle()
                   and line.get_marker() == proxy.get_marker() for line in ax.lines)
    return any(_drawn(ax, patch) for patch in ax.patches) or any(
        c is not proxy and not _empty(c) for c in ax.collections)


def _legend_problems(fig) -> list[str]:
    found = []
    legends = [(ax, ax.get_legend()) for ax in fig.axes if ax.get_legend() is not None]
    legends += [(None, leg) for leg in fig.legends]
    for ax, legend in legends:
        axes = [ax] if ax is not None else list(fig.axes)
        if ax is not None:  # a twin's artists may share the legend of its host
            axes += [other for other in fig.axes if other is not ax
                     and other.bbox.bounds == ax.bbox.bounds]
        labelled = {}
        for a in axes:
            for artist in [*a.lines, *a.collections, *a.patches, *a.containers]:
                label = artist.get_label() if hasattr(artist, "get_label") else None
                if label and not label.startswith("_"):
                    labelled.setdefault(label, []).append((a, artist))
        for text in legend.get_texts():
            label = text.get_text()
            artists = labelled.get(label, [])
            shown = False
            for a, artist in artists:
                children = getattr(artist, "get_children", lambda: [artist])()
                if hasattr(artist, "patches"):  # a bar container
                    children = list(artist.patches)
                shown |= _drawn(a, artist) if not hasattr(artist, "patches") else any(
                    _drawn(a, c) for c in children)
            if not shown:
                shown = any(_style_key_drawn(a, artist) for a, artist in artists)
            if not shown:
                found.append(f"legend entry {label!r} names nothing drawn inside the axes")
    return found


def figure_text_problems(fig) -> list[str]:
    """What a reader of the figure would miss.

    Checks: a title (the figure's suptitle or an axes title); on every axes that draws
    something, a label in words with a unit in brackets on each axis that prints tick labels
    (and the z axis of a 3-D axes); a label with a unit on every colour bar; and every legend
    entry naming an artist drawn inside its axes (not an empty proxy, not a line on the
    axes' edge).

    Parameters
    ----------
    fig : matplotlib.figure.Figure

    Returns
    -------
    list of str
        One line per problem (empty: nothing missing).
    """
    found = []
    titles = [fig._suptitle.get_text() if fig._suptitle is not None else ""]
    for ax in fig.axes:
        titles += [ax.get_title(loc) for loc in ("center", "left", "right")]
    if not any(t.strip() for t in titles):
        found.append("no title")
    for i, ax in enumerate(fig.axes):
        colorbar = getattr(ax, "_colorbar", None)
        if colorbar is not None:
            axis = ax.yaxis if colorbar.orientation == "vertical" else ax.xaxis
            problem = _label_problem(f"colour bar {i}", axis.get_label_text())
            found += [problem] if problem else []
            continue
        if not _has_data(ax) or not ax.axison or ax.name == "polar":
            continue  # a polar sector: its angles and radii are named in its title
        name = ax.get_title() or f"axes {i}"
        axes = [("x", ax.xaxis), ("y", ax.yaxis)]
        if hasattr(ax, "zaxis"):
            axes.append(("z", ax.zaxis))
        for letter, axis in axes:
            if letter != "z" and not _tick_labels_shown(axis):
                continue
            problem = _label_problem(f"{name}: {letter} axis", axis.get_label_text(),
                                     _categorical(axis))
            found += [problem] if problem else []
    return found + _legend_problems(fig) + _clipped(fig)


def _clipped(fig) -> list[str]:
    """Titles, axis labels and notes that run off the figure's edge (cut in the PNG)."""
    renderer = fig.canvas.get_renderer() if hasattr(fig.canvas, "get_renderer") else None
    if renderer is None:
        return []
    width, height = fig.bbox.width, fig.bbox.height
    texts = [fig._suptitle] if fig._suptitle is not None else []
    texts += list(fig.texts)
    for ax in fig.axes:
        texts += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
    found = []
    for text in texts:
        if not text.get_visible() or not text.get_text().strip():
            continue
        box = text.get_window_extent(renderer)
        if box.x0 < -1 or box.y0 < -1 or box.x1 > width + 1 or box.y1 > height + 1:
            found.append(f"text {text.get_text()[:40]!r} runs off the figure")
    return found
