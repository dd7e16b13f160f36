"""Figures of the SSV map (thrustdyn.studies.ssv.map): the dominant mechanism per point
(categorical colours, a legend listing only what is drawn) and the predicted line's frequency
and amplitude. They read the map's Dataset only (plots never import studies)."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.patheffects import withStroke

MECHANISM_COLOURS = {
    "axial resonance": "#1f77b4",
    "bending mode via collar tilt": "#2ca02c",
    "dead-band rattling": "#ff7f0e",
    "pad instability": "#d62728",
    "limit cycle": "#9467bd",
    "sub-harmonic response": "#8c564b",
}
NONE_COLOUR = "#d9d9d9"
PANEL_WORDS = {"directed": "directed supply", "flooded-housing": "flooded housing"}
"""A panel's title for a word value (the oil-supply arrangements)."""


def _axes_labels(ds, ax):
    x_name, y_name = ds.attrs["fields"].split(",")
    for name, setter in ((x_name, ax.set_xlabel), (y_name, ax.set_ylabel)):
        c = ds[name]
        unit = c.attrs.get("units", "")
        setter(f"{c.attrs.get('long_name', name)}" + (f" [{unit}]" if unit else ""))
    return x_name, y_name


def _grid(ds, ax):
    """Cells on the grid's indices, ticks labelled with the grid values (no cell reaches
    values outside the grid, such as a negative load)."""
    x_name, y_name = _axes_labels(ds, ax)
    xv, yv = np.asarray(ds[x_name].values, float), np.asarray(ds[y_name].values, float)
    ax.set_xticks(np.arange(xv.size), [f"{v:g}" for v in xv])
    ax.set_yticks(np.arange(yv.size), [f"{v:g}" for v in yv])
    ax.set_xlim(-0.5, xv.size - 0.5)
    ax.set_ylim(-0.5, yv.size - 0.5)
    return np.arange(xv.size + 1) - 0.5, np.arange(yv.size + 1) - 0.5


def _panels(ds) -> list:
    """(panel title or None, the panel's Dataset) of a map, one per value of its panel field
    (``attrs["panels"]``), or the map alone."""
    name = ds.attrs.get("panels")
    if not name:
        return [(None, ds)]
    words = ds[name].attrs.get("long_name", name)
    unit = ds[name].attrs.get("units", "")
    return [(PANEL_WORDS.get(v, v) if isinstance(v, str)
             else f"{words} {v:g}" + (f" {unit}" if unit else ""),
             ds.isel({name: i})) for i, v in enumerate(ds[name].values.tolist())]


def plot_dominant_mechanism(ds, title: str) -> Figure:
    """Map of the dominant mechanism (one colour per mechanism drawn, grey for none); a map
    with panels (e.g. the two oil-supply arrangements) draws them side by side.

    Parameters
    ----------
    ds : xarray.Dataset
        ``SsvMap.to_dataset()``.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    names = [str(n) for n in ds["mechanism"].values]
    panels = _panels(ds)
    drawn = sorted(set(np.asarray(ds["dominant"].values, int).ravel().tolist()))
    colours = {k: NONE_COLOUR if k < 0 else MECHANISM_COLOURS.get(names[k], "black")
               for k in drawn}
    fig = Figure(figsize=(3.0 + 4.5 * len(panels), 5.0), constrained_layout=True)
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    for ax, (panel, sub) in zip(axes, panels):
        dom = np.asarray(sub["dominant"].values, int)
        x_edges, y_edges = _grid(sub, ax)
        for k in sorted(set(dom.ravel().tolist())):  # one mesh per mechanism drawn
            ax.pcolormesh(x_edges, y_edges, np.ma.masked_where(dom != k, np.ones(dom.shape)).T,
                          cmap=ListedColormap([colours[k]]), vmin=0.0, vmax=2.0,
                          edgecolors="white", linewidth=0.5,
                          label="no line predicted" if k < 0 else names[k])
        if panel is not None:
            ax.set_title(panel)
    handles = [Patch(facecolor=colours[k], label="no line predicted" if k < 0 else names[k])
               for k in drawn]
    fig.legend(handles=handles, loc="outside right upper", fontsize=8,
               title="dominant mechanism", title_fontsize=8)
    fig.suptitle(title)  # over the axes and the legend beside them (an axes title is clipped)
    return fig


def plot_predicted_line(ds, variable: str, title: str) -> Figure:
    """Map of the predicted line's frequency [Hz] or amplitude [µm] (blank: none predicted);
    a map with panels draws them side by side on one colour scale.

    Parameters
    ----------
    ds : xarray.Dataset
        ``SsvMap.to_dataset()``.
    variable : {"line_frequency", "line_amplitude"}
        Which.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.colors import Normalize

    panels = _panels(ds)
    every = np.asarray(ds[variable].values, float)
    fig = Figure(figsize=(2.5 + 4.5 * len(panels), 5.0), constrained_layout=True)
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    label = {"line_frequency": "Predicted line frequency [Hz]",
             "line_amplitude": "Predicted line amplitude at the axial probe [µm]"}[variable]
    finite = every[np.isfinite(every)]
    norm = Normalize(float(finite.min()), float(finite.max())) if finite.size else None
    mesh = None
    for ax, (panel, sub) in zip(axes, panels):
        data = np.asarray(sub[variable].values, float)
        x_edges, y_edges = _grid(sub, ax)
        if np.any(np.isfinite(data)):
            mesh = ax.pcolormesh(x_edges, y_edges, np.ma.masked_invalid(data).T,
                                 cmap="viridis", norm=norm, edgecolors="white", linewidth=0.5)
            for (i, j), v in np.ndenumerate(data):
                if np.isfinite(v):
                    ax.text(i, j, f"{v:.1f}" if variable == "line_frequency" else f"{v:.3g}",
                            ha="center", va="center", fontsize=8, color="black",
                            path_effects=[withStroke(linewidth=2.5, foreground="white")])
        if panel is not None:
            ax.set_title(panel)
    if mesh is not None:
        fig.colorbar(mesh, ax=list(axes), label=label)
    if not np.all(np.isfinite(every)):
        fig.supxlabel("blank cells: no line predicted" if variable == "line_frequency"
                      else "blank cells: no amplitude predicted (no line, or rattling or an "
                           "instability: their amplitude is not predicted)", fontsize=8)
    fig.suptitle(title)
    return fig


def plot_diagnosis(ds, title: str) -> Figure:
    """The mechanisms a diagnosis ranks, best at the top: each one's predicted line (a dot
    with its frequency uncertainty as a bracketed line, or its rattling band as a bar) against the measured line
    (a vertical line).

    Parameters
    ----------
    ds : xarray.Dataset
        ``thrustdyn diagnose --out``'s ``diagnosis.nc``: dimension ``mechanism`` (best first),
        variables ``frequency_Hz``, ``uncertainty_Hz``, ``band_low_Hz``, ``band_high_Hz``
        [Hz]; attribute ``line_Hz`` [Hz].
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    names = [str(n) for n in ds["mechanism"].values]
    n = len(names)
    fig = Figure(figsize=(7.5, 2.2 + 0.55 * max(n, 1)))
    ax = fig.subplots()
    line_Hz = float(ds.attrs["line_Hz"])
    ax.axvline(line_Hz, color="k", lw=1.2, label=f"measured line {line_Hz:g} Hz")
    drawn = set()
    for i, name in enumerate(names):
        y = n - 1 - i
        colour = MECHANISM_COLOURS.get(name, "0.4")
        lo, hi = float(ds["band_low_Hz"][i]), float(ds["band_high_Hz"][i])
        label = None if name in drawn else name
        if np.isfinite(lo) and np.isfinite(hi):
            ax.plot([lo, hi], [y, y], "-", lw=6, color=colour, solid_capstyle="butt",
                    label=label)
        else:
            f, u = float(ds["frequency_Hz"][i]), float(ds["uncertainty_Hz"][i])
            ax.plot([f - u, f + u], [y, y], "|-", color=colour, ms=10)
            ax.plot([f], [y], "o", color=colour, label=label)
        drawn.add(name)
    ax.set_yticks(np.arange(n), [f"{i + 1}. {name}" for i, name in enumerate(names)][::-1])
    ax.set_ylim(-0.7, max(n, 1) - 0.3)
    ax.set_xlabel("frequency of the line at the axial probe [Hz]")
    ax.set_ylabel("mechanism (rank)")
    ax.set_title(title if n else title + "\n(no mechanism of the models puts a line here)",
                 fontsize=10)
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return fig
