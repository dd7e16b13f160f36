"""Saving figures laid out once (plots.save.save_figure): the same pixels as matplotlib's own
savefig, which lays the figure out twice and places the axes titles itself (also where a title
has to clear an offset text or a top axis), at the stated size and resolution; the figure
closed."""

import os
import time
from pathlib import Path
from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from thrustdyn.plots.lateral import plot_mode_shapes
from thrustdyn.plots.save import png_bytes, save_figure

pytestmark = pytest.mark.any_figure  # bare test figures: saving is what is tested


def _constrained_pyplot():
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(6.0, 3.0), constrained_layout=True)
    x = np.linspace(1.0, 100.0, 200)
    ax_a.semilogy(x, x**2, label="square")
    ax_a.legend(fontsize=8)
    mesh = ax_b.pcolormesh(np.arange(4), np.arange(3), np.arange(12.0).reshape(3, 4))
    fig.colorbar(mesh, ax=ax_b, label="value [-]")
    ax_b.set(xlabel="column [-]", ylabel="row [-]", title="a map")
    fig.suptitle("two panels")
    return fig


def _constrained_bare():
    fig = Figure(figsize=(5.0, 3.5), layout="constrained")
    ax = fig.add_subplot()
    ax.plot([0.0, 1.0, 2.0], [1.0, 3.0, 2.0], "o-", label="points")
    ax.set(xlabel="time [s]", ylabel="displacement [µm]")
    fig.legend(loc="outside lower center")
    return fig


def _tight():
    fig, ax = plt.subplots(figsize=(5.0, 3.0))
    ax.plot([0.0, 1.0], [0.0, 1.0])
    ax.set(xlabel="load [kN]", ylabel="amplitude [µm]", title="tight")
    fig.tight_layout()
    return fig


def _tight_engine():
    fig, (ax_a, ax_b) = plt.subplots(2, 1, figsize=(5.0, 4.0), sharex=True)
    ax_a.plot([0.0, 1.0], [0.0, 1.0])
    ax_a.twinx().set_ylabel("second y [mm]", color="C3")
    ax_b.plot([0.0, 1.0], [1.0, 0.0])
    ax_a.set_title("tight, laid out when saved")
    ax_b.set_xlabel("time [s]")
    fig.set_layout_engine("tight")
    return fig


def _title_over_offset_text():
    """A long title the y axis' offset text (1e-7) reaches: matplotlib lifts it."""
    fig, (ax_a, ax_b) = plt.subplots(2, 1, figsize=(4.0, 4.0), constrained_layout=True)
    ax_a.plot([0.0, 1.0], [1e-7, 3e-7])
    ax_a.set_title("a title wide enough to reach the offset text of the y axis")
    ax_b.plot([0.0, 1.0], [1.0, 2.0])
    ax_b.set_title("no offset text", loc="left")
    return fig


def _title_over_top_axis():
    """A title above a second x axis on top (twiny, and a secondary axis): lifted above it."""
    fig = Figure(figsize=(5.0, 3.5), layout="constrained")
    ax_a, ax_b = fig.subplots(1, 2)
    ax_a.plot([0.0, 1.0], [0.0, 1.0])
    ax_a.twiny().set_xlabel("second x [s]")
    ax_a.set_title("over a twin")
    ax_b.plot([1.0, 2.0], [0.0, 1.0])
    ax_b.secondary_xaxis("top", functions=(lambda x: 2 * x, lambda x: x / 2))
    ax_b.set_title("over a secondary axis", loc="right")
    return fig


def _shared_log_rows():
    """Three rows sharing a log x axis (minor-tick labels, math text 10^n), y axes whose
    offset texts (1e-7, 1e4) come from the formatter, an aligned label column and a colorbar:
    the ticks a layout pass and the draw ask for again and again."""
    fig, axes = plt.subplots(3, 1, figsize=(5.0, 6.0), sharex=True, constrained_layout=True)
    f = np.geomspace(3.0, 400.0, 120)
    axes[0].semilogx(f, 1e-7 * (2.0 + np.sin(f / 30.0)), label="small")
    axes[1].semilogx(f, 1e4 + 3.0 * np.cos(f / 50.0), "C1--", label="offset")
    mesh = axes[2].pcolormesh(f[:20], np.arange(6.0), np.outer(np.arange(5.0), f[:19]))
    fig.colorbar(mesh, ax=axes[2], label="level [-]")
    for ax, name in zip(axes, ("gap [m]", "load [N]", "row [-]")):
        ax.set_ylabel(name)
        ax.grid(which="both", alpha=0.3)
    axes[0].legend(loc="best")
    axes[-1].set_xlabel("frequency [Hz]")
    axes[0].set_title("shared log axis")
    fig.align_ylabels(axes)
    return fig


def _rotated_texts():
    """Rotated tick labels (default and anchored rotation), a vertical annotation, a
    multi-line title, math text with sub- and superscripts and an axis that needs more ticks
    than its axes had when made: the texts, glyphs and ticks kept in the process caches."""
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(6.0, 3.2), constrained_layout=True)
    x = np.linspace(0.0, 37.0, 50)
    ax_a.plot(x, np.sin(x / 5.0), label=r"$\dot{x}_{1}$ [m/s]")
    ax_a.tick_params(axis="x", labelrotation=30)
    ax_a.set_yticks(np.linspace(-1.0, 1.0, 11))
    ax_a.annotate("peak", (8.0, 1.0), xytext=(12.0, 0.2), rotation=90,
                  arrowprops={"arrowstyle": "->"})
    ax_a.legend(loc="lower left", title="velocity")
    ax_b.plot(x * 1e3, x**2)
    for label in ax_b.get_xticklabels():
        label.set(rotation=45, rotation_mode="anchor", ha="right")
    ax_b.set_title("two lines\nof title")
    ax_b.set_ylabel(r"$\sigma^{2}$ [Pa$^2$]")
    return fig


def _pixels(path):
    return np.asarray(Image.open(path).convert("RGBA"))


@pytest.mark.parametrize("make", [_constrained_pyplot, _constrained_bare, _tight, _tight_engine,
                                  _title_over_offset_text, _title_over_top_axis,
                                  _shared_log_rows, _rotated_texts])
def test_same_pixels_as_savefig_at_the_stated_size(tmp_path, make):
    dpi = 110
    reference = make()
    reference.savefig(tmp_path / "reference.png", dpi=dpi)
    plt.close(reference)
    fig = make()
    width_in, height_in = fig.get_size_inches()
    written = save_figure(fig, tmp_path / "once.png", dpi)
    assert written == tmp_path / "once.png"
    once, ref = _pixels(written), _pixels(tmp_path / "reference.png")
    assert once.shape == (round(height_in * dpi), round(width_in * dpi), 4)
    np.testing.assert_array_equal(once, ref)


def test_the_png_holds_what_savefig_writes(tmp_path):
    """Beside the pixels, the PNG carries savefig's resolution and Software text, in RGBA."""
    reference = _constrained_bare()
    reference.savefig(tmp_path / "reference.png", dpi=90)
    plt.close(reference)
    save_figure(_constrained_bare(), tmp_path / "once.png", 90)
    with Image.open(tmp_path / "once.png") as once, \
            Image.open(tmp_path / "reference.png") as ref:
        assert (once.mode, once.info) == (ref.mode, ref.info)
        assert once.info["Software"].startswith("Matplotlib version")


def test_png_bytes_decode_to_the_pixels(tmp_path):
    """Any 8-bit RGBA image (random bytes: every difference of the rows' "up" filter wraps
    modulo 256 somewhere; one row; one column) decodes to its pixels, with its dpi and text."""
    rng = np.random.default_rng(25)
    for shape in ((37, 53, 4), (1, 9, 4), (12, 1, 4)):
        pixels = rng.integers(0, 256, shape, dtype=np.uint8)
        path = tmp_path / "random.png"
        path.write_bytes(png_bytes(pixels, 110, {"Software": "test", "Title": "µ"}))
        with Image.open(path) as image:
            assert image.mode == "RGBA"
            np.testing.assert_array_equal(np.asarray(image), pixels)
            assert image.info["Software"] == "test" and image.info["Title"] == "µ"
            assert image.info["dpi"] == pytest.approx((110, 110), abs=0.01)
    with pytest.raises(ValueError):
        png_bytes(np.zeros((4, 4, 3), np.uint8), 110)


def test_a_second_figure_from_the_process_caches(tmp_path):
    """The math-text parser, the text sizes, text layouts, glyph placements and glyph bitmaps
    are shared by every figure saved: a figure saved after another with the same labels
    (everything measured and rendered found in the caches) has matplotlib's own pixels; the
    measurements kept are the renderer's own, no axis keeps its tick memo once saved, and
    texts are laid out by matplotlib again."""
    from matplotlib.backends.backend_agg import RendererAgg

    from thrustdyn.plots.save import TEXT_METRICS

    from matplotlib.text import Text

    for make in (_shared_log_rows, _rotated_texts):
        save_figure(make(), tmp_path / "first.png", 90)
        reference = make()
        reference.savefig(tmp_path / "reference.png", dpi=90)
        plt.close(reference)
        fig = make()
        save_figure(fig, tmp_path / "second.png", 90)
        np.testing.assert_array_equal(_pixels(tmp_path / "second.png"),
                                      _pixels(tmp_path / "reference.png"))
        assert all(name not in vars(axis) for ax in fig.axes
                   for axis in ax._axis_map.values()
                   for name in ("_update_ticks", "_get_ticklabel_bboxes", "_get_tick",
                                "_copy_tick_props"))
        assert "_get_layout" not in vars(Text) or Text._get_layout.__module__ == "matplotlib.text"
    fresh = RendererAgg(10, 10, 90)
    checked = [(key, size) for key, size in TEXT_METRICS.items() if key[3] == 90][:12]
    assert checked or fresh.mathtext_parser._output_type != "path"  # matplotlib < 3.11: none
    for (text, prop, ismath, _dpi, _hinting, _factor), size in checked:
        assert size == fresh.get_text_width_height_descent(text, prop, ismath)


def test_the_figure_leaves_pyplot(tmp_path):
    fig = _constrained_pyplot()
    assert plt.fignum_exists(fig.number)
    save_figure(fig, tmp_path / "closed.png", 60)
    assert not plt.fignum_exists(fig.number)


class _Beam:
    """A modal result of one beam mode, v = sin(π z / L) (largest entry +1), θx = -dv/dz."""

    def __init__(self, length_m=1.7, n=18):
        self.node_positions_m = np.linspace(0.0, length_m, n)
        self.frequency_Hz = np.array([150.0])
        self.whirl = ["forward"]
        self.speed_rpm = 14000.0
        self._k = np.pi / length_m

    def shape(self, mode, dof):
        z = self.node_positions_m
        if dof == "v":
            return np.sin(self._k * z).astype(complex)
        return (-self._k * np.cos(self._k * z)).astype(complex)  # theta_x = -dv/dz


def test_collar_bars_are_normal_to_the_saved_curve(tmp_path):
    """The collar bars are drawn in display space normal to the curve: in the saved figure's
    pixels (its final layout), bar and curve tangent (dv/dz of the beam) are perpendicular
    (a bar placed before the last panel was drawn was 5.6° off)."""
    modal = _Beam()
    fig = plot_mode_shapes(SimpleNamespace(**vars(modal), shape=modal.shape), modes=(0, 0),
                           collar_nodes=(4, 13), title="two panels, one mode")
    save_figure(fig, tmp_path / "modes.png", 110)
    z_mm = 1e3 * modal.node_positions_m
    v = modal.shape(0, "v").real
    dv_dz_mm = (modal._k * np.cos(modal._k * modal.node_positions_m)) / 1e3
    for ax in fig.axes:
        bars = [ln for ln in ax.lines if ln.get_linewidth() == 4]
        assert len(bars) == 2
        for bar, node in zip(bars, (4, 13)):
            ends = ax.transData.transform(np.column_stack(bar.get_data()))
            p0 = ax.transData.transform((z_mm[node], v[node]))
            p1 = ax.transData.transform((z_mm[node] + 1.0, v[node] + dv_dz_mm[node]))
            along_bar = (ends[1] - ends[0]) / np.linalg.norm(ends[1] - ends[0])
            tangent = (p1 - p0) / np.linalg.norm(p1 - p0)
            assert abs(along_bar @ tangent) < 1e-9


def test_a_full_disk_leaves_no_file(tmp_path, monkeypatch):
    """The write fails after some bytes (a full disk): neither the PNG nor a temporary file
    is left."""
    import errno

    def full_disk(self, data):
        with open(self, "wb") as f:
            f.write(data[:4])
        raise OSError(errno.ENOSPC, "No space left on device")

    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    monkeypatch.setattr(Path, "write_bytes", full_disk)
    with pytest.raises(OSError):
        save_figure(fig, tmp_path / "line.png", dpi=50)
    assert list(tmp_path.iterdir()) == []



def _without(owner, name):
    """``owner.name`` as a different signature (as another matplotlib may have it), calling
    the original: matplotlib still draws with it, the reuse built on it must step aside."""
    original = getattr(owner, name)

    def changed(self, *args, _another_matplotlib=None, **kwargs):
        return original(self, *args, **kwargs)

    return changed


@pytest.mark.parametrize("owner, name", [
    ("matplotlib.ft2font", "RenderMode"),  # matplotlib < 3.11: no glyph bitmaps reused
    ("matplotlib.backends.backend_agg.RendererAgg", "_draw_text_glyphs_and_boxes"),
    ("matplotlib.backends.backend_agg.RendererAgg", "draw_text"),
    ("matplotlib.text.Text", "_get_layout"),
    ("matplotlib.mathtext.MathTextParser", "_parse_cached"),
    ("matplotlib.axis.Axis", "_get_tick"),
    ("matplotlib.axis.Axis", "_copy_tick_props"),
])
def test_a_missing_private_name_falls_back_to_matplotlib(tmp_path, monkeypatch, owner, name):
    """On a matplotlib without one of the private names a reuse relies on, or with another
    signature (simulated: the name removed, or replaced by a function of another signature
    calling matplotlib's), the module still imports and save_figure writes savefig's pixels
    through matplotlib's own path for that piece."""
    import importlib
    import importlib.util

    import thrustdyn.plots.save as installed

    try:
        where = importlib.import_module(owner)
    except ImportError:
        module, _, attribute = owner.rpartition(".")
        where = getattr(importlib.import_module(module), attribute)
    if not hasattr(where, name):
        pytest.skip(f"this matplotlib has no {name}: the other tests take the fallback")
    if isinstance(where, type):
        monkeypatch.setattr(where, name, _without(where, name))
    else:
        monkeypatch.delattr(where, name)
    spec = importlib.util.spec_from_file_location("save_without_name", installed.__file__)
    save = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(save)  # imports without the name
    reference = _rotated_texts()
    reference.savefig(tmp_path / "reference.png", dpi=100)
    plt.close(reference)
    save.save_figure(_rotated_texts(), tmp_path / "fallback.png", 100)
    np.testing.assert_array_equal(_pixels(tmp_path / "fallback.png"),
                                  _pixels(tmp_path / "reference.png"))
    skipped = {"RenderMode": save.GLYPH_BITMAPS,  # the piece built on the name stood aside
               "_draw_text_glyphs_and_boxes": save.GLYPH_LAYOUTS,
               "draw_text": save.GLYPH_LAYOUTS, "_get_layout": save.TEXT_LAYOUTS}
    if name in skipped:
        assert skipped[name] == {}
    if name == "_parse_cached":
        assert "_parse_cached" not in vars(save.MATH_TEXT_PARSER)


def test_box_edges_while_saving_are_numpy_s():
    """While a figure is saved, a box's edges are compared without numpy: the same values as
    ``np.min``/``np.max`` of its corners (inverted boxes, equal and signed-zero corners, NaN,
    infinities), and matplotlib's own properties are back afterwards."""
    from matplotlib.transforms import Bbox, BboxBase

    from thrustdyn.plots.save import _bbox_edges_without_numpy

    nan, inf = float("nan"), float("inf")
    corners = [[[1.0, 2.0], [3.0, 4.0]], [[3.0, 4.0], [1.0, 2.0]], [[0.0, -0.0], [-0.0, 0.0]],
               [[nan, 1.0], [2.0, nan]], [[-inf, inf], [inf, -inf]], [[5.0, 5.0], [5.0, 5.0]]]
    expected = [[repr(f(np.asarray(c)[:, k])) for f in (np.min, np.max) for k in (0, 1)]
                for c in corners]
    before = {name: vars(BboxBase)[name] for name in ("xmin", "ymin", "xmax", "ymax")}
    with _bbox_edges_without_numpy():
        assert vars(BboxBase)["xmin"] is not before["xmin"]
        got = [[repr(getattr(Bbox(c), name)) for name in ("xmin", "ymin", "xmax", "ymax")]
               for c in corners]
    assert got == expected
    assert {name: vars(BboxBase)[name] for name in before} == before


def test_a_tight_savefig_bbox_is_saved_as_savefig_does(tmp_path):
    """With ``savefig.bbox = "tight"`` (the figure drawn on a cropped renderer) the PNG is
    savefig's: the cropped size and pixels."""
    import matplotlib as mpl

    with mpl.rc_context({"savefig.bbox": "tight"}):
        reference = _tight()
        reference.savefig(tmp_path / "reference.png", dpi=80)
        plt.close(reference)
        save_figure(_tight(), tmp_path / "once.png", 80)
    np.testing.assert_array_equal(_pixels(tmp_path / "once.png"),
                                  _pixels(tmp_path / "reference.png"))


@pytest.mark.skipif(not hasattr(os, "fork"), reason="fork only")
def test_forked_children_draw_through_fonts_of_their_own(tmp_path):
    """Figures saved in the parent fill the glyph caches with its FreeType fonts, whose open
    files a fork shares: each forked child starts without them (save._forget_fonts_in_child)
    and two children saving at once write the parent's pixels."""
    from thrustdyn.plots import save

    save_figure(_shared_log_rows(), tmp_path / "parent.png", 90)
    assert save.GLYPH_LAYOUTS or save.GLYPH_BITMAPS  # the parent's fonts are cached
    children = []
    for k in range(2):
        pid = os.fork()
        if pid == 0:  # the child: exit 0 only if it held no parent font and saved
            code = 1
            try:
                if not save.GLYPH_LAYOUTS and not save.GLYPH_BITMAPS:
                    for _ in range(3):
                        save_figure(_shared_log_rows(), tmp_path / f"child-{k}.png", 90)
                    code = 0
            finally:
                os._exit(code)
        children.append(pid)
    codes = {}
    deadline = time.monotonic() + 120.0  # a child stuck (a lock held at the fork) fails
    while len(codes) < len(children) and time.monotonic() < deadline:
        for pid in children:
            if pid not in codes:
                done, status = os.waitpid(pid, os.WNOHANG)
                if done:
                    codes[pid] = os.waitstatus_to_exitcode(status)
        time.sleep(0.01)
    for pid in children:
        if pid not in codes:
            os.kill(pid, 9)
            os.waitpid(pid, 0)
    assert [codes.get(pid) for pid in children] == [0, 0]
    for k in range(2):
        np.testing.assert_array_equal(_pixels(tmp_path / f"child-{k}.png"),
                                      _pixels(tmp_path / "parent.png"))
