"""The figure reader's checks (tests/support/figure_text.py) catch what a reader trips on, and
pass a figure that has a title, labels in words with units and a legend of drawn artists: the
checks the tests' conftest runs on every figure saved through save_figure."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from support.figure_text import figure_text_problems


def _drawn(fig):
    fig.canvas.draw()  # the tick labels exist once drawn
    return figure_text_problems(fig)


def _good():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = Figure()
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.plot([60.0, 120.0, 270.0], [1.0, 3.0, 2.0], label="stable")
    ax.plot([], [], "k-", label="stable branches")  # a style key of the solid lines drawn
    ax.axvline(116.4, color="r", ls="--", label="excitation 116.4 Hz")
    ax.set(xlabel="Excitation frequency [Hz]", ylabel="Amplitude (0-pk) [µm]",
           title="Response")
    ax.legend()
    return fig, ax


def test_a_readable_figure_passes():
    fig, _ = _good()
    assert _drawn(fig) == []


def test_no_title_is_caught():
    fig, ax = _good()
    ax.set_title("")
    assert _drawn(fig) == ["no title"]


def test_labels_without_unit_or_word_are_caught():
    fig, ax = _good()
    ax.set_xlabel("x")
    ax.set_ylabel("amplitude")
    found = _drawn(fig)
    assert any("x axis" in p and "no word" in p for p in found)
    assert any("y axis" in p and "no unit" in p for p in found)


def test_a_legend_line_on_the_axes_edge_is_caught():
    fig, ax = _good()
    ax.set_xlim(116.4, 270.0)  # the excitation line now lies on the frame
    found = _drawn(fig)
    assert found == ["legend entry 'excitation 116.4 Hz' names nothing drawn inside the axes"]


def test_a_line_decades_below_a_log_axis_top_is_drawn():
    """On a log axis spanning 13 decades a line near its floor is drawn (inside the view in
    the axes' own coordinates, though below 1e-9 of the span in data units); below the floor
    it is caught."""
    fig, ax = _good()
    ax.set_yscale("log")
    ax.plot([60.0, 120.0, 270.0], [5e-14, 2e-13, 3e-12], "--", label="tiny line")
    ax.legend()
    assert _drawn(fig) == []
    ax.set_ylim(1e-11, 10.0)  # the tiny line now lies below the view
    assert _drawn(fig) == ["legend entry 'tiny line' names nothing drawn inside the axes"]


def test_a_line_between_two_points_on_the_frame_is_drawn():
    """A two-point line from the left limit to the right one (a Campbell diagram on two
    speeds) draws its segment across the view; a line along the frame draws nothing."""
    fig, ax = _good()
    ax.plot([60.0, 270.0], [1.5, 2.5], label="two speeds")
    ax.plot([60.0, 270.0], [3.0, 3.0], label="on the top edge")
    ax.set_xlim(60.0, 270.0)
    ax.set_ylim(1.0, 3.0)
    ax.legend()
    found = _drawn(fig)
    assert found == ["legend entry 'on the top edge' names nothing drawn inside the axes"]


def test_an_empty_proxy_without_its_style_drawn_is_caught():
    fig, ax = _good()
    ax.plot([], [], "ko", label="fold")  # no marker 'o' drawn anywhere
    ax.legend()
    assert _drawn(fig) == ["legend entry 'fold' names nothing drawn inside the axes"]


def test_a_colour_bar_needs_a_unit_and_names_are_no_numbers():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = Figure()
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    mesh = ax.pcolormesh(np.arange(3.0), np.arange(3.0), np.ones((2, 2)))
    fig.colorbar(mesh, ax=ax, label="damping ratio")
    ax.set_xticks([0.5, 1.5], ["shaft", "housing"])  # names: a label in words, no unit
    ax.set(xlabel="body of the chain", ylabel="Axial clearance [µm]", title="Map")
    assert _drawn(fig) == ["colour bar 1: label 'damping ratio' has no unit in brackets "
                           "([-] for a pure number)"]


def test_a_title_cut_by_the_figure_edge_is_caught():
    fig, ax = _good()
    fig.suptitle("a title far too long for the width of this figure " * 3)
    assert any("runs off the figure" in p for p in _drawn(fig))
