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

The rest is work matplotlib repeats without need, skipped with the same pixels:

- Ticks are placed once per axis and layout state (:func:`_ticks_placed_once`): a layout pass
  and the draw ask an axis for its ticks and tick-label boxes many times (each spine, the axis
  label beside them, every axis aligned with it), while they depend only on the axis' view
  limits and its axes' place and size in pixels.
- Math text (the log axes' ``10^n`` labels) is parsed once per process
  (:data:`MATH_TEXT_PARSER`): matplotlib's parse cache belongs to the renderer, and each
  figure has its own, so every figure parsed the same labels again.
- Plain text is measured once per process (:data:`TEXT_METRICS`): matplotlib's cache of text
  sizes also belongs to the renderer, so every figure shaped its "0", "0.5" and axis labels
  again.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path

from matplotlib import rcParams
from matplotlib.backend_bases import FigureCanvasBase
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg, get_hinting_flag
from matplotlib.figure import Figure
from matplotlib.mathtext import MathTextParser

PNG_COMPRESS_LEVEL = 3
"""zlib level of the PNG files written (0-9; Pillow's default is 6). At 3 deflating costs about
40 % less CPU than at 6 on the rig's figures, and the files come out within about 5 % of the
size (lossless either way: the same pixels)."""

MATH_TEXT_PARSER = MathTextParser("path")
"""The math-text parser every figure's Agg renderer uses (the one each RendererAgg makes for
itself, of the same output type, shared; its cache is keyed by the text, font, dpi and
antialiasing, so sharing it changes no glyph)."""

TEXT_METRICS: dict = {}
"""Width, height and descent [pixels] of the plain and math texts measured by the figures'
Agg renderers, by (text, font properties, math or not, dpi, hinting flag, hinting factor): the
renderer's own measurement (``RendererAgg.get_text_width_height_descent``), made once per
process."""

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
    if isinstance(fig.canvas, FigureCanvasAgg):
        _share_text_caches(fig.canvas.get_renderer())
    try:
        with _ticks_placed_once(fig):
            _lay_out(fig, engine)
            tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")  # atomic: a full disk
            try:  # leaves no empty or half PNG under the name
                fig.savefig(tmp, dpi=dpi, format="png",
                            pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
                tmp.replace(path)
                for hook in SAVE_HOOKS:
                    hook(fig, path)
            finally:
                tmp.unlink(missing_ok=True)
    finally:
        plt.close(fig)  # a figure made by pyplot leaves its registry; a bare Figure: nothing
    return path


def _lay_out(fig: Figure, engine) -> None:
    """Run the figure's layout engine once at the figure's dpi (with its titles fixed, or
    twice if a fixed title would have moved) and remove it."""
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


def _share_text_caches(renderer) -> None:
    """Give an Agg renderer the process' math-text parser (MATH_TEXT_PARSER) in place of its
    own, when its own is of the same kind, and its text measurements through TEXT_METRICS
    (another matplotlib or renderer: left as it is)."""
    own = getattr(renderer, "mathtext_parser", None)
    if (type(renderer) is not RendererAgg or type(own) is not MathTextParser
            or getattr(own, "_output_type", None) != MATH_TEXT_PARSER._output_type):
        return
    renderer.mathtext_parser = MATH_TEXT_PARSER
    measure = renderer.get_text_width_height_descent

    def text_width_height_descent(s, prop, ismath):
        if ismath == "TeX":
            return measure(s, prop, ismath)
        key = (s, prop.copy(), ismath, renderer.dpi, get_hinting_flag(),
               rcParams["text.hinting_factor"])
        found = TEXT_METRICS.get(key)
        if found is None:
            found = TEXT_METRICS[key] = measure(s, prop, ismath)
        return found

    renderer.get_text_width_height_descent = text_width_height_descent


@contextmanager
def _ticks_placed_once(fig: Figure):
    """While the figure is laid out and drawn, each axis of its plain 2-D axes places its
    ticks (and measures their labels) once per state of what they depend on: the axis' view
    limits, its axes' box in pixels, the dpi, its locators, formatters, scale and tick lists.
    matplotlib asks again at each spine, axis label and aligned axis of a layout pass and of
    the draw; a repeated request in the same state gets the ticks of the last one (their
    positions and labels are still set), and the formatters' state of that placement back
    (shared axes share their formatters). 3-D and polar axes place their ticks as usual."""
    axes = _all_axes(fig)
    if any(ax.name != "rectilinear" or not hasattr(ax, "_axis_map") for ax in axes):
        yield
        return
    axes_list = [axis for ax in axes for axis in ax._axis_map.values()]
    if not all(hasattr(axis, name) for axis in axes_list
               for name in ("_update_ticks", "_get_ticklabel_bboxes")):
        yield  # another matplotlib
        return
    for axis in axes_list:
        _TickMemo(axis).install()
    try:
        yield
    finally:
        for axis in axes_list:
            del axis._update_ticks, axis._get_ticklabel_bboxes


class _TickMemo:
    """An axis' last tick placement and tick-label boxes, with the state they were made in
    (see :func:`_ticks_placed_once`)."""

    def __init__(self, axis):
        self.axis = axis
        self.place = type(axis)._update_ticks.__get__(axis)
        self.measure = type(axis)._get_ticklabel_bboxes.__get__(axis)
        self.state = None
        self.ticks: list = []
        self.formatters: list = []
        self.boxes = None

    def install(self) -> None:
        self.axis._update_ticks = self.update_ticks
        self.axis._get_ticklabel_bboxes = self.ticklabel_bboxes

    def _state(self) -> tuple:
        axis = self.axis
        return (tuple(axis.get_view_interval()), tuple(axis.axes.bbox.bounds),
                axis.get_figure(root=True).dpi, id(axis._scale),
                id(axis.major.locator), id(axis.major.formatter),
                id(axis.minor.locator), id(axis.minor.formatter),
                id(axis.majorTicks), id(axis.minorTicks))

    def update_ticks(self) -> list:
        state = self._state()
        if state == self.state:
            for formatter, attributes in self.formatters:  # as this placement left them
                vars(formatter).update(attributes)
            return list(self.ticks)
        self.state, self.boxes = None, None
        self.ticks = self.place()
        axis = self.axis
        self.formatters = [(f, dict(vars(f))) for f in
                           {id(f): f for f in (axis.major.formatter,
                                               axis.minor.formatter)}.values()]
        self.state = state
        return list(self.ticks)

    def ticklabel_bboxes(self, ticks, renderer):
        key = (self.state, id(renderer), [id(t) for t in ticks])
        if self.state is None or self.boxes is None or self.boxes[0] != key \
                or self._state() != self.state:
            boxes = self.measure(ticks, renderer)
            self.boxes = (key, [b.frozen() for b in boxes[0]], [b.frozen() for b in boxes[1]])
            return boxes
        return [b.frozen() for b in self.boxes[1]], [b.frozen() for b in self.boxes[2]]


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
