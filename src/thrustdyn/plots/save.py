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
moves; if one would, the layout is run again as matplotlib does. The PNG is written from
the Agg pixels by :func:`png_bytes` (one row filter, zlib level PNG_COMPRESS_LEVEL): the
pixels, resolution and Software text of savefig's file, for about a third of the CPU of
Pillow's writer, which savefig uses.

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
- A text's layout (its box and lines about its anchor) is made once per process for each text
  and style (:data:`TEXT_LAYOUTS`, :func:`_texts_laid_out_once`): matplotlib makes it again at
  every extent asked by a layout pass and at the draw, looking up the font and its metrics
  each time, though it depends only on the string, the font, the dpi, the alignment and the
  rotation.
- The glyphs of a plain text are placed (shaped) once per process (:data:`GLYPH_LAYOUTS`):
  Agg's ``draw_text`` shapes the string again at every draw.
- A box's edges (``Bbox.xmin``, ``ymin``, ``xmax``, ``ymax``: the lesser or greater of its two
  corners' coordinates) are compared as the two numbers they are
  (:func:`_bbox_edges_without_numpy`): matplotlib reduces a 2-element numpy array for each,
  tens of thousands of times per figure laid out and drawn (every union of extents, spine,
  tick label and axis label), at a few microseconds of numpy's call overhead each.

Each reuse relies on names matplotlib does not publish (checked on 3.8-3.11); each is looked up
when a figure is saved (never at import), and where one is missing or its signature differs that
piece is left to matplotlib's own code (the same pixels, only slower):

- math-text parser: ``MathTextParser._parse_cached.__wrapped__``, ``MathTextParser._output_type``
  (else each renderer's own parser and matplotlib's cache);
- text sizes: ``backend_agg.get_hinting_flag`` (else the renderer measures every text);
- text layouts: ``Text._get_layout(self, renderer)`` and the text's ``_text``,
  ``_fontproperties``, ``_wrap``, ``_usetex``, ``_parse_math``, ``_linespacing``,
  ``_get_multialignment``, ``_horizontalalignment``, ``_verticalalignment`` (else laid out
  by matplotlib at every call);
- glyph placements: ``RendererAgg._prepare_font``, ``RendererAgg._draw_text_glyphs_and_boxes(
  self, gc, x, y, angle, glyphs, boxes)``, ``RendererAgg.draw_text(..., mtext)``,
  ``FT2Font._layout``, ``Text.get_fontfeatures`` and ``get_language`` (matplotlib 3.11; else
  Agg's ``draw_text``);
- glyph bitmaps: those and ``ft2font.RenderMode``, ``FT2Font._set_transform``,
  ``FT2Font._render_glyph``, ``RendererAgg._renderer.draw_text_image``,
  ``Path._create_closed`` (matplotlib 3.11; else Agg's ``_draw_text_glyphs_and_boxes``);
- ticks placed once: ``Axes._axis_map``, ``Axis._update_ticks``,
  ``Axis._get_ticklabel_bboxes``, ``Axis._scale`` (else placed by matplotlib at each request);
  new ticks copied: ``Axis._get_tick(major)``, ``Axis._copy_tick_props(src, dest)``, the
  tick artists' ``_callbacks``, ``_path_effects``, ``_fontproperties``, ``_bbox_patch``,
  ``_xorig``/``_yorig``, ``_marker`` and ``MarkerStyle._marker_function`` (else made anew by
  matplotlib);
- titles fixed: ``Axes._autotitlepos``, ``_update_title_position``, ``_set_position``,
  ``_left_title``, ``_right_title``, ``Figure._get_renderer`` (else placed by matplotlib).
"""

from __future__ import annotations

import functools
import inspect
import io
import math
import os
import weakref
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from matplotlib import cbook, ft2font, rcParams, ticker
from matplotlib.axis import XTick, YTick
from matplotlib.backend_bases import FigureCanvasBase
from matplotlib.backends import backend_agg
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.markers import MarkerStyle
from matplotlib.mathtext import MathTextParser
from matplotlib.path import Path as MplPath
from matplotlib.text import Text
from matplotlib.transforms import Affine2D, BboxBase

from thrustdyn.units import deg_to_rad

PNG_COMPRESS_LEVEL = 3
"""zlib level of the PNG files written (0-9; zlib's default is 6): on the rig's figures 3
deflates for about half the CPU of 6 (files about 12 % larger), and 1 saves only about 4 %
more for 3 % larger files (lossless at any level: the same pixels)."""

MATH_TEXT_PARSER = MathTextParser("path")
"""The math-text parser every figure's Agg renderer uses (the one each RendererAgg makes for
itself, of the same output type, shared; its cache is keyed by the text, font, dpi and
antialiasing, so sharing it changes no glyph). Its cache holds MATH_TEXT_CACHE_SIZE parses
(matplotlib's own, shared by every parser, 50: the figures' log-axis labels and math labels
outnumber it)."""

MATH_TEXT_CACHE_SIZE = 4096
"""Number of math-text parses MATH_TEXT_PARSER keeps."""

_PARSE_UNCACHED = getattr(getattr(MathTextParser, "_parse_cached", None), "__wrapped__", None)
if _PARSE_UNCACHED is not None:
    MATH_TEXT_PARSER._parse_cached = functools.lru_cache(MATH_TEXT_CACHE_SIZE)(
        functools.partial(_PARSE_UNCACHED, MATH_TEXT_PARSER))

TEXT_METRICS: dict = {}
"""Width, height and descent [pixels] of the plain and math texts measured by the figures'
Agg renderers, by (text, font properties, math or not, dpi, hinting flag, hinting factor): the
renderer's own measurement (``RendererAgg.get_text_width_height_descent``), made once per
process."""

TEXT_LAYOUTS: dict = {}
"""The layouts ``Text._get_layout`` made while figures were saved (the text's box, its lines'
sizes and offsets, and its frame's corner and size, about its anchor [pixels]), by
(string, font properties, figure dpi, renderer dpi, hinting flag, hinting factor, parse-math
flag, line spacing, multi-line alignment, rotation, horizontal and vertical alignment,
rotation mode). Only texts measured by a renderer whose sizes come from TEXT_METRICS, neither
wrapped nor TeX, are kept."""

GLYPH_LAYOUTS: dict = {}
"""The glyphs (font, index and offset [pixels]) Agg's ``FT2Font._layout`` placed for a plain
text, by (string, font properties, dpi, hinting flag, hinting and kerning factors, font
features, language)."""

GLYPH_BITMAPS: dict = {}
"""Glyph bitmaps rendered by FreeType for the figures' texts: (font, coverage bitmap, its left
and top edges [pixels] relative to the glyph's whole-pixel origin), by (font, size, dpi,
glyph index, transform matrix, sub-pixel offsets [1/64 pixel], hinting flag, antialiasing)."""



def _forget_fonts_in_child() -> None:
    """After a fork, in the child: drop the caches that hold the parent's FreeType fonts
    (GLYPH_LAYOUTS, GLYPH_BITMAPS and MATH_TEXT_PARSER's parses, whose glyphs name their
    font), as matplotlib drops its own font cache there. A font reads its glyphs from an open
    file whose offset a fork shares, so two children drawing through the parent's fonts at
    once read each other's bytes (FreeType: invalid outline); the child opens its own. The
    text sizes and layouts (TEXT_METRICS, TEXT_LAYOUTS) are numbers and stay."""
    GLYPH_LAYOUTS.clear()
    GLYPH_BITMAPS.clear()
    if _PARSE_UNCACHED is not None:
        MATH_TEXT_PARSER._parse_cached.cache_clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_fonts_in_child)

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
        with _ticks_placed_once(fig), _texts_laid_out_once(), _bbox_edges_without_numpy():
            _lay_out(fig, engine)
            tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")  # atomic: a full disk
            try:  # leaves no empty or half PNG under the name
                _write_png(fig, tmp, dpi)
                tmp.replace(path)
                for hook in SAVE_HOOKS:
                    hook(fig, path)
            finally:
                tmp.unlink(missing_ok=True)
    finally:
        plt.close(fig)  # a figure made by pyplot leaves its registry; a bare Figure: nothing
    return path


def _write_png(fig: Figure, path: Path, dpi: float) -> None:
    """Draw the figure through ``savefig`` (its Agg pixels, as matplotlib's PNG writer has
    them) and write them as PNG with :func:`png_bytes`: the file matplotlib writes (the same
    pixels, its Software text and the dpi), each row filtered the one way. A figure on
    another canvas, or saved with ``savefig.bbox`` set (drawn on a renderer of another size),
    is written by matplotlib."""
    import matplotlib

    if isinstance(fig.canvas, FigureCanvasAgg) and rcParams["savefig.bbox"] is None:
        raw = io.BytesIO()
        fig.savefig(raw, dpi=dpi, format="raw")  # drawn on the canvas' renderer
        pixels = np.asarray(fig.canvas.get_renderer().buffer_rgba())
        if pixels.nbytes == raw.getbuffer().nbytes:  # the buffer just drawn
            software = f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/"
            path.write_bytes(png_bytes(pixels, dpi, {"Software": software}))
            return
    fig.savefig(path, dpi=dpi, format="png", pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})


def png_bytes(rgba: np.ndarray, dpi: float, text: dict[str, str] | None = None) -> bytes:
    """An 8-bit RGBA image as a PNG file: every row with PNG's "up" filter (the difference
    from the row above; a figure's rows repeat, so they deflate well), deflated at zlib level
    PNG_COMPRESS_LEVEL, with its resolution (pHYs) and Latin-1 text chunks (tEXt). Lossless:
    decoded, the same pixels. About a third of the CPU of Pillow's writer, which tries each of
    PNG's five filters on every row and keeps the one of least sum (on the rig's figures, at
    a size within about 5 % of it).

    Parameters
    ----------
    rgba : numpy.ndarray
        Pixels, uint8, shape (height, width, 4), the top row first.
    dpi : float
        Resolution [dots per inch], stored as whole pixels per metre (as Pillow does).
    text : dict of str to str, optional
        Keyword and text of each tEXt chunk.

    Returns
    -------
    bytes
        The PNG file.
    """
    import struct
    import zlib

    height, width, channels = rgba.shape
    if rgba.dtype != np.uint8 or channels != 4 or not height or not width:
        raise ValueError(f"not an 8-bit RGBA image: {rgba.dtype} {rgba.shape}")
    rows = rgba.reshape(height, 4 * width)
    filtered = np.empty((height, 4 * width + 1), np.uint8)
    filtered[:, 0] = 2  # "up"; the first row's "above" is zeros: its own bytes
    filtered[0, 1:] = rows[0]
    np.subtract(rows[1:], rows[:-1], out=filtered[1:, 1:])  # modulo 256, as PNG has it

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(
            ">I", zlib.crc32(data, zlib.crc32(kind)))

    per_metre = int(dpi / 0.0254 + 0.5)
    return b"".join([
        b"\x89PNG\r\n\x1a\n",
        chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)),
        *(chunk(b"tEXt", key.encode("latin-1") + b"\0" + value.encode("latin-1"))
          for key, value in (text or {}).items()),
        chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)),
        chunk(b"IDAT", zlib.compress(filtered.data, PNG_COMPRESS_LEVEL)),
        chunk(b"IEND", b""),
    ])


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
    own, and its text measurements through TEXT_METRICS, when its own parser is of the same
    kind (another renderer or matplotlib: left as it is)."""
    own = getattr(renderer, "mathtext_parser", None)
    output_type = getattr(MATH_TEXT_PARSER, "_output_type", None)
    get_hinting_flag = getattr(backend_agg, "get_hinting_flag", None)
    if (type(renderer) is not RendererAgg or type(own) is not MathTextParser
            or output_type is None or getattr(own, "_output_type", None) != output_type
            or get_hinting_flag is None):
        return  # another renderer, or matplotlib < 3.11 (Agg's parser of another kind)
    if _PARSE_UNCACHED is not None:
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
    _SHARED_RENDERERS.add(renderer)
    if _glyph_placement_known(renderer):
        renderer.draw_text = _glyphs_placed_once(renderer)
        if _glyph_rendering_known(renderer):
            renderer._draw_text_glyphs_and_boxes = _glyphs_rendered_once(renderer)


@functools.lru_cache(maxsize=64)
def _parameters(function) -> list | None:
    """The parameter names of a Python function or method (None if it has no signature)."""
    try:
        return list(inspect.signature(function).parameters)
    except (TypeError, ValueError):
        return None


def _glyph_placement_known(renderer) -> bool:
    """Whether this matplotlib's Agg draws text as :func:`_glyphs_placed_once` replays it: a
    ``draw_text`` with the text artist, a ``_prepare_font``, ``FT2Font._layout`` and
    ``_draw_text_glyphs_and_boxes(gc, x, y, angle, glyphs, boxes)`` (matplotlib 3.11)."""
    return (hasattr(renderer, "_prepare_font") and hasattr(ft2font.FT2Font, "_layout")
            and hasattr(Text, "get_fontfeatures") and hasattr(Text, "get_language")
            and _parameters(getattr(type(renderer), "draw_text", None))
            == ["self", "gc", "x", "y", "s", "prop", "angle", "ismath", "mtext"]
            and _parameters(getattr(type(renderer), "_draw_text_glyphs_and_boxes", None))
            == ["self", "gc", "x", "y", "angle", "glyphs", "boxes"])


def _glyph_rendering_known(renderer) -> bool:
    """Whether FreeType's glyph rendering that :func:`_glyphs_rendered_once` reuses is
    reachable: ``ft2font.RenderMode``, ``FT2Font._set_transform`` and ``_render_glyph``, the
    Agg renderer's ``draw_text_image`` and ``Path._create_closed``."""
    return (hasattr(ft2font, "RenderMode") and hasattr(ft2font.FT2Font, "_set_transform")
            and hasattr(ft2font.FT2Font, "_render_glyph")
            and hasattr(getattr(renderer, "_renderer", None), "draw_text_image")
            and hasattr(MplPath, "_create_closed"))


_SHARED_RENDERERS: weakref.WeakSet = weakref.WeakSet()
"""The Agg renderers whose text sizes come from TEXT_METRICS (their layouts may be shared)."""


def _glyphs_placed_once(renderer) -> Callable:
    """Agg's ``draw_text`` for this renderer, with the glyphs of each plain text placed once
    per process (GLYPH_LAYOUTS); math text drawn as Agg does."""
    draw_text = renderer.draw_text

    def draw_glyphs(gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if ismath:
            return draw_text(gc, x, y, s, prop, angle, ismath, mtext)
        features = mtext.get_fontfeatures() if mtext is not None else None
        language = mtext.get_language() if mtext is not None else None
        flags = backend_agg.get_hinting_flag()
        key = (s, _font_key(prop), renderer.dpi, flags, rcParams["text.hinting_factor"],
               rcParams["text.kerning_factor"], _hashable(features), _hashable(language))
        items = GLYPH_LAYOUTS.get(key)
        if items is None:
            font = renderer._prepare_font(prop)
            items = GLYPH_LAYOUTS[key] = list(font._layout(s, flags=flags, features=features,
                                                           language=language))
        size = prop.get_size_in_points()
        renderer._draw_text_glyphs_and_boxes(
            gc, x, y, angle,
            ((item.ft_object, size, item.glyph_index, 0, 1, item.x, item.y) for item in items),
            [])

    return draw_glyphs


def _glyphs_rendered_once(renderer) -> Callable:
    """Agg's ``_draw_text_glyphs_and_boxes`` for this renderer, each glyph's bitmap rendered
    once per process for its font, size, dpi, transform and sub-pixel offset (GLYPH_BITMAPS):
    FreeType applies the glyph's transform after hinting, so a glyph moved by whole pixels has
    the same bitmap, moved by those pixels."""
    render_mode = ft2font.RenderMode

    def draw_glyphs_and_boxes(gc, x, y, angle, glyphs, boxes):
        cos = math.cos(deg_to_rad(angle))  # y is downwards
        sin = math.sin(deg_to_rad(angle))
        load_flags = backend_agg.get_hinting_flag()
        antialiased = bool(gc.get_antialiased())
        height = renderer.height
        matrices: dict = {}
        for font, size, glyph_index, slant, extend, dx, dy in glyphs:  # dy is upwards
            matrix = matrices.get((slant, extend))
            if matrix is None:
                matrix = matrices[slant, extend] = (
                    0x10000 * np.array([[cos, -sin], [sin, cos]])
                    @ [[extend, extend * slant], [0, 1]]).round().astype(int)
            left = round(0x40 * (x + dx * cos - dy * sin))
            up = round(0x40 * (height - y + dx * sin + dy * cos))  # FreeType's y is upwards
            key = (id(font), size, renderer.dpi, glyph_index, matrix.tobytes(), left & 63,
                   up & 63, load_flags, antialiased)
            found = GLYPH_BITMAPS.get(key)
            if found is None or found[0] is not font:
                font.set_size(size, renderer.dpi)
                font._set_transform(matrix, [left, up])
                bitmap = font._render_glyph(
                    glyph_index, load_flags,
                    render_mode.NORMAL if antialiased else render_mode.MONO)
                buffer = bitmap.buffer
                if not antialiased:
                    buffer *= 0xff
                found = GLYPH_BITMAPS[key] = (font, buffer, bitmap.left - (left >> 6),
                                              bitmap.top - (up >> 6))
            _, buffer, bitmap_left, bitmap_top = found
            # draw_text_image's y is downwards & the bitmap bottom side
            renderer._renderer.draw_text_image(
                buffer, bitmap_left + (left >> 6),
                int(height) - (bitmap_top + (up >> 6)) + buffer.shape[0], 0, gc)

        rgba = gc.get_rgb()
        if len(rgba) == 3 or gc.get_forced_alpha():
            rgba = rgba[:3] + (gc.get_alpha(),)
        gc1 = renderer.new_gc()
        gc1.set_linewidth(0)
        gc1.set_snap(gc.get_snap())
        for dx, dy, w, h in boxes:  # dy is upwards
            if gc1.get_snap() in [None, True]:  # thin bars grown symmetrically, as Agg does
                if w < 1:
                    dx -= (1 - w) / 2
                    w = 1
                if h < 1:
                    dy -= (1 - h) / 2
                    h = 1
            path = MplPath._create_closed(
                [(dx, dy), (dx + w, dy), (dx + w, dy + h), (dx, dy + h)])
            renderer._renderer.draw_path(
                gc1, path, Affine2D().rotate_deg(angle).translate(x, height - y), rgba)
        gc1.restore()

    return draw_glyphs_and_boxes


def _font_key(prop) -> tuple:
    """Font properties as a key (what ``FontProperties.__hash__`` hashes)."""
    return tuple(vars(prop).values())


def _hashable(value):
    """A font feature list or language as a key (lists as tuples)."""
    if isinstance(value, list):
        return tuple(_hashable(v) for v in value)
    return value


def _lesser(a, b):
    """numpy's ``minimum`` of two floats (a NaN propagates; of equal values, e.g. 0.0 and
    -0.0, the second)."""
    return a if (a < b or a != a) else b


def _greater(a, b):
    """numpy's ``maximum`` of two floats (a NaN propagates; of equal values, the second)."""
    return a if (a > b or a != a) else b


_BBOX_EDGES = {"xmin": (_lesser, 0), "ymin": (_lesser, 1), "xmax": (_greater, 0),
               "ymax": (_greater, 1)}
"""The box edges :func:`_bbox_edges_without_numpy` gives: the comparison and the column of
``get_points()`` (the two corners' x or y)."""


def _bbox_edge(pick, column: int) -> property:
    """A box edge as ``np.min``/``np.max`` of one column of its two corners gives it (the same
    numpy float), as the two elements compared."""

    def edge(self):
        points = self.get_points()
        return pick(points[0, column], points[1, column])

    return property(edge)


@contextmanager
def _bbox_edges_without_numpy():
    """While a figure is laid out and drawn, ``BboxBase.xmin``, ``ymin``, ``xmax`` and ``ymax``
    compare the two corners' coordinates directly instead of reducing them through numpy:
    the same values. Where matplotlib's are not the plain properties of ``get_points()``
    reductions checked here (another matplotlib), they are left as they are."""
    own = {name: vars(BboxBase).get(name) for name in _BBOX_EDGES}
    if not all(isinstance(prop, property) and getattr(prop.fget, "__module__", None)
               == "matplotlib.transforms" for prop in own.values()):
        yield  # another matplotlib, or already inside a save
        return
    for name, (pick, column) in _BBOX_EDGES.items():
        setattr(BboxBase, name, _bbox_edge(pick, column))
    try:
        yield
    finally:
        for name, prop in own.items():
            setattr(BboxBase, name, prop)


@contextmanager
def _texts_laid_out_once():
    """While a figure is laid out and drawn, ``Text._get_layout`` is looked up in TEXT_LAYOUTS
    (and made there once) for texts measured by a renderer of shared text sizes; other texts
    (wrapped, TeX, other renderers) are laid out as matplotlib does."""
    if (_TEXT_GET_LAYOUT is None or _parameters(_TEXT_GET_LAYOUT) != ["self", "renderer"]
            or not all(hasattr(Text, name) for name in _TEXT_PRIVATE_METHODS)
            or Text._get_layout is not _TEXT_GET_LAYOUT):
        yield  # another matplotlib, or already inside a save: as it is
        return
    Text._get_layout = _text_layout
    try:
        yield
    finally:
        Text._get_layout = _TEXT_GET_LAYOUT


_TEXT_GET_LAYOUT = vars(Text).get("_get_layout")

_TEXT_PRIVATE_METHODS = ("_get_multialignment", "get_rotation_mode")

_TEXT_PRIVATE_STATE = ("_text", "_fontproperties", "_wrap", "_usetex", "_parse_math",
                       "_linespacing", "_horizontalalignment", "_verticalalignment")
"""What :func:`_text_layout` reads of a text: a text without one of them (another
matplotlib) is laid out by matplotlib."""


def _text_layout(text, renderer):
    """``Text._get_layout`` through TEXT_LAYOUTS (see :func:`_texts_laid_out_once`)."""
    state = vars(text)
    if (renderer not in _SHARED_RENDERERS or type(text)._get_layout is not _text_layout
            or not all(name in state for name in _TEXT_PRIVATE_STATE)
            or text._wrap or text._usetex):
        return _TEXT_GET_LAYOUT(text, renderer)
    key = (text._text, _font_key(text._fontproperties), text.figure.dpi,
           renderer.dpi, backend_agg.get_hinting_flag(), rcParams["text.hinting_factor"],
           text._parse_math, text._linespacing, text._get_multialignment(),
           text.get_rotation(), text._horizontalalignment, text._verticalalignment,
           text.get_rotation_mode())
    found = TEXT_LAYOUTS.get(key)
    if found is None:
        found = TEXT_LAYOUTS[key] = _TEXT_GET_LAYOUT(text, renderer)
    box, lines, frame = found
    return box.frozen(), list(lines), frame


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
               for name in ("_update_ticks", "_get_ticklabel_bboxes", "_copy_tick_props",
                            "_get_tick", "_scale")) or not all(
            _parameters(getattr(type(axis), name)) == parameters for axis in axes_list
            for name, parameters in (("_get_tick", ["self", "major"]),
                                     ("_copy_tick_props", ["self", "src", "dest"]))):
        yield  # another matplotlib
        return
    for axis in axes_list:
        _TickMemo(axis).install()
    try:
        yield
    finally:
        for axis in axes_list:
            del axis._update_ticks, axis._get_ticklabel_bboxes, axis._copy_tick_props, \
                axis._get_tick


_SIZED_LOCATORS = frozenset((ticker.AutoLocator, ticker.MaxNLocator, ticker.LogLocator,
                             ticker.AutoMinorLocator, ticker.FixedLocator,
                             ticker.MultipleLocator, ticker.NullLocator,
                             ticker.LinearLocator, ticker.SymmetricalLogLocator,
                             ticker.IndexLocator))
"""matplotlib's tick locators whose ticks depend on the axes' size in pixels only through
``Axis.get_tick_space`` (the number of labels that fit), if at all; an axis ticked by
another locator is placed again whenever its axes' box moves."""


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
        self.space = None

    def install(self) -> None:
        self.axis._update_ticks = self.update_ticks
        self.axis._get_ticklabel_bboxes = self.ticklabel_bboxes
        self.axis._copy_tick_props = self.copy_tick_props
        self.axis._get_tick = self.get_tick

    def get_tick(self, major: bool):
        """A new tick: a copy of the axis' first tick of its kind (which ``get_major_ticks``
        and ``get_minor_ticks`` then copy properties from, as onto a new one); the first
        tick, or a tick with a framed label, made by matplotlib."""
        first = vars(self.axis).get("majorTicks" if major else "minorTicks")
        if not first or type(first[0]) not in (XTick, YTick) or not _copyable(first[0]) or any(
                label._bbox_patch is not None for label in (first[0].label1, first[0].label2)):
            return type(self.axis)._get_tick(self.axis, major)
        return _tick_copy(first[0])

    def copy_tick_props(self, src, dest) -> None:
        """``Axis._copy_tick_props`` with the tick lines' markers copied shallowly: Line2D's
        ``update_from`` deep-copies the marker (its paths and transforms), which nothing
        changes once made; the copy draws the same marks."""
        if src is None or dest is None:
            return
        lines = [(getattr(src, name), getattr(dest, name))
                 for name in ("tick1line", "tick2line", "gridline")]
        if not all("_marker" in vars(line) and type(line._marker) is MarkerStyle
                   and "_marker_function" in vars(line._marker)
                   for pair in lines for line in pair):
            type(self.axis)._copy_tick_props(self.axis, src, dest)  # another matplotlib
            return
        markers = [source._marker for source, _ in lines]
        try:
            for source, _ in lines:
                source._marker = _BLANK_MARKER
            type(self.axis)._copy_tick_props(self.axis, src, dest)
        finally:
            for (source, _), marker in zip(lines, markers):
                source._marker = marker
        for (_, target), marker in zip(lines, markers):
            target._marker = _marker_copy(marker)

    def _state(self) -> tuple:
        axis = self.axis
        box = tuple(axis.axes.bbox.bounds)
        if all(type(locator) in _SIZED_LOCATORS
               for locator in (axis.major.locator, axis.minor.locator)):
            dpi = axis.figure.dpi  # a sub-figure's dpi is its figure's
            if self.space is None or self.space[0] != (box, dpi):
                self.space = ((box, dpi), axis.get_tick_space())
            size = self.space[1]  # all the locators know of the axes' size in pixels
        else:
            size = box
        return (tuple(axis.get_view_interval()), size,
                axis.figure.dpi, id(axis._scale),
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
        key = (self.state, tuple(self.axis.axes.bbox.bounds), id(renderer),
               [id(t) for t in ticks])
        if self.state is None or self.boxes is None or self.boxes[0] != key \
                or self._state() != self.state:
            boxes = self.measure(ticks, renderer)
            self.boxes = (key, [b.frozen() for b in boxes[0]], [b.frozen() for b in boxes[1]])
            return boxes
        return [b.frozen() for b in self.boxes[1]], [b.frozen() for b in self.boxes[2]]


_TICK_ARTIST_STATE = {"tick1line": ("_callbacks", "_path_effects", "_xorig", "_yorig", "_marker"),
                      "label1": ("_callbacks", "_path_effects", "_fontproperties",
                                 "_bbox_patch")}
"""What :func:`_tick_copy` copies of a tick's lines and labels beyond their ``__dict__``."""


def _copyable(tick) -> bool:
    """Whether a tick's artists hold the state :func:`_tick_copy` copies (this matplotlib's)."""
    return all(name in vars(getattr(tick, artist))
               for artist, names in _TICK_ARTIST_STATE.items() for name in names) and (
        "_marker_function" in vars(tick.tick1line._marker))


def _tick_copy(tick):
    """A tick like ``tick``: its lines and labels copied with their own state (data, font,
    callbacks, path effects), sharing what no one changes in place (transforms, markers,
    clip boxes). A copy costs a fraction of a tick made anew."""
    copied = _artist_copy(tick)
    for name in ("tick1line", "tick2line", "gridline", "label1", "label2"):
        setattr(copied, name, _artist_copy(getattr(tick, name)))
    return copied


def _artist_copy(artist):
    """A shallow copy of a tick's artist with the state an artist changes in place of its
    own (see :func:`_tick_copy`)."""
    copied = object.__new__(type(artist))
    copied.__dict__ = dict(vars(artist))
    copied._callbacks = cbook.CallbackRegistry(signals=["pchanged"])
    copied._path_effects = list(artist._path_effects)
    if vars(artist).get("_sticky_edges") is not None:
        copied._sticky_edges = type(artist._sticky_edges)(
            *(list(edges) for edges in artist._sticky_edges))
    if isinstance(artist, Text):
        copied._fontproperties = artist._fontproperties.copy()
    if isinstance(artist, Line2D):
        copied._xorig, copied._yorig = list(artist._xorig), list(artist._yorig)
        copied._marker = _marker_copy(artist._marker)
        copied._invalidx = copied._invalidy = True  # its own path at the next draw
        copied._transformed_path = None
    return copied


def _blank_marker() -> MarkerStyle:
    """A marker that copies at no cost (no marker function, nothing to deep-copy), put in
    place of a tick line's marker while matplotlib copies the line's other properties."""
    blank = object.__new__(MarkerStyle)
    blank._marker_function = None
    return blank


_BLANK_MARKER = _blank_marker()


def _marker_copy(marker):
    """A copy of a marker sharing its paths and transforms (which no one changes once the
    marker is made), its marker function bound to the copy, as a deep copy has it."""
    if type(marker) is not MarkerStyle:
        return MarkerStyle(marker=marker)
    copied = object.__new__(MarkerStyle)
    copied.__dict__ = dict(vars(marker))
    function = marker._marker_function
    if getattr(function, "__self__", None) is marker:
        copied._marker_function = getattr(copied, function.__name__)
    return copied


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
