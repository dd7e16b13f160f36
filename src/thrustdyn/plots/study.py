"""Figures of a study Dataset (thrustdyn.studies.results.study_dataset): lines for a 1-D grid,
maps for a 2-D grid (the first two dimensions; further ones at their first value), histograms
and Spearman sensitivity bars for a Monte Carlo study.

Each function returns a Figure; :func:`study_figures` gives every figure of a dataset by file
name. Axes, titles and legends name inputs and outputs in words with their units, read from
the dataset's attributes (``long_name``, ``units``): the case fields' from the case schema
(:func:`thrustdyn.studies.study_file.field_label`), the outputs' from the registry
(:data:`thrustdyn.studies.figures_of_merit.OUTPUTS`), never the dotted names.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _words(ds, name: str) -> str:
    """The variable's ``long_name``, capitalised (its name if it has none)."""
    text = str(ds[name].attrs.get("long_name") or name) if name in ds.variables else str(name)
    return text[:1].upper() + text[1:]


def _label(ds, name: str) -> str:
    """``Words [units]`` of a variable (``[-]`` when its units say dimensionless, no bracket
    when it has no units attribute)."""
    from thrustdyn.units import unit_text

    units = ds[name].attrs.get("units", "") if name in ds.variables else ""
    unit = unit_text(units) or ("-" if units in ("1", "-") else "")
    words = _words(ds, name)
    return f"{words} [{unit}]" if unit else words


def _wrapped(text: str, width: int = 34) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width)) or text


def _title(ds, text: str) -> str:
    study = ds.attrs.get("study", "")
    return f"{study}: {text}" if study else text


def _scalars(ds) -> list[str]:
    dims = set(ds.attrs.get("kind") == "monte_carlo" and ("sample",) or ())
    out = []
    for name in ds.attrs.get("outputs", []):
        extra = set(ds[name].dims) - set(_point_dims(ds)) - dims
        if not extra:
            out.append(name)
    return out


def _point_dims(ds) -> tuple[str, ...]:
    return tuple(ds["error"].dims)


def plot_grid_line(ds, name: str):
    """One output vs the single grid field (NaN where it failed).

    Parameters
    ----------
    ds : xarray.Dataset
        A grid study's dataset (one point dimension).
    name : str
        The output variable (its units from its attributes).

    Returns
    -------
    matplotlib.figure.Figure
    """
    (dim,) = _point_dims(ds)
    fig, ax = plt.subplots(figsize=(6.0, 4.0), constrained_layout=True)
    ax.plot(ds[dim].values, ds[name].values, "o-")
    ax.set(xlabel=_label(ds, dim), ylabel=_wrapped(_label(ds, name), 40),
           title=_wrapped(_title(ds, _words(ds, name)), 60))
    ax.grid(True, alpha=0.3)
    return fig


def plot_grid_map(ds, name: str):
    """One output over the first two grid fields (further fields at their first value).

    Parameters
    ----------
    ds : xarray.Dataset
        A grid study's dataset (two or more point dimensions).
    name : str
        The output variable (its units from its attributes).

    Returns
    -------
    matplotlib.figure.Figure
    """
    dims = _point_dims(ds)
    da = ds[name].isel({d: 0 for d in dims[2:]})
    y, x = dims[0], dims[1]
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    xv, yv = ds[x].values.astype(float), ds[y].values.astype(float)
    mesh = ax.pcolormesh(xv, yv, da.transpose(y, x).values, shading="nearest")
    fig.colorbar(mesh, ax=ax, label=_wrapped(_label(ds, name), 40))
    if xv.size <= 12:  # the grid values, not the cells' edges
        ax.set_xticks(xv)
    if yv.size <= 12:
        ax.set_yticks(yv)
    ax.set(xlabel=_label(ds, x), ylabel=_label(ds, y),
           title=_wrapped(_title(ds, _words(ds, name)), 60))
    return fig


def plot_histogram(ds, name: str):
    """Histogram of one scalar output over the samples where it was computed.

    Bins: max(5, min(40, ⌊√n⌋ + 1)) for n finite samples; the mean is marked. A 0/1 output
    (an event) is two bars, its counts, with its probability.

    Parameters
    ----------
    ds : xarray.Dataset
        A Monte Carlo study's dataset.
    name : str
        The output variable (its units from its attributes).

    Returns
    -------
    matplotlib.figure.Figure
    """
    y = ds[name].values.astype(float)
    y = y[np.isfinite(y)]
    fig, ax = plt.subplots(figsize=(6.0, 4.0), constrained_layout=True)
    if y.size and np.all((y == 0) | (y == 1)):  # a 0/1 event: its two counts
        ones = int(np.sum(y))
        ax.bar([0, 1], [y.size - ones, ones], width=0.5, color="C0", alpha=0.8)
        ax.set_xticks([0, 1], ["no (0)", "yes (1)"])
        ax.text(0.98, 0.95, f"P = {ones / y.size:.3g} ({ones} of {y.size})",
                transform=ax.transAxes, ha="right", va="top", fontsize=9)
    elif y.size:
        ax.hist(y, bins=max(5, min(40, int(np.sqrt(y.size)) + 1)), color="C0", alpha=0.8)
        ax.axvline(np.mean(y), color="k", lw=1, label=f"mean {np.mean(y):.4g}")
        ax.legend(fontsize=8)
    ax.set(xlabel=_wrapped(_label(ds, name), 80), ylabel="number of samples [-]",
           title=_title(ds, f"{y.size} samples"))
    return fig


def plot_sensitivity(ds):
    """Spearman rank correlation of each scalar output with each sampled input (bars).

    Parameters
    ----------
    ds : xarray.Dataset
        A Monte Carlo study's dataset with ``spearman`` over (output, input) [-].

    Returns
    -------
    matplotlib.figure.Figure
    """
    rho = ds["spearman"].values
    outputs, inputs = list(ds["output"].values), list(ds["input"].values)
    drawn = [j for j in range(len(inputs)) if np.any(rho[:, j] != 0)]  # a legend of bars drawn
    fig, ax = plt.subplots(figsize=(8.5, 0.9 + 0.5 * len(outputs) * max(1, len(drawn)) ** 0.5),
                           constrained_layout=True)
    height = 0.8 / max(1, len(drawn))
    pos = np.arange(len(outputs))
    for k, j in enumerate(drawn):
        ax.barh(pos + k * height, rho[:, j], height=height, color=f"C{j % 10}",
                label=_wrapped(_label(ds, str(inputs[j])), 40))
    ax.set_yticks(pos + 0.4 - height / 2, [_wrapped(_label(ds, str(o)), 36) for o in outputs],
                  fontsize=8)
    ax.invert_yaxis()
    ax.axvline(0, color="k", lw=0.8)
    ax.set(xlim=(-1, 1), xlabel="Spearman rank correlation ρ [-]",
           title=_title(ds, "sensitivity to the sampled inputs"))
    if drawn:
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5),
                  title="sampled input", title_fontsize=7)
    return fig


def study_figure_makers(ds) -> dict:
    """How to draw every figure of a study dataset, one at a time.

    Parameters
    ----------
    ds : xarray.Dataset
        A study dataset.

    Returns
    -------
    dict
        File name -> a callable of no argument returning that Figure (see
        :func:`study_figures` for the names).
    """
    import functools

    makers = {}
    if ds.attrs.get("kind") == "monte_carlo":
        for name in _scalars(ds):
            makers[f"hist_{name}.png"] = functools.partial(plot_histogram, ds, name)
        if ds.sizes.get("output", 0) and ds.sizes.get("input", 0):
            makers["sensitivity.png"] = functools.partial(plot_sensitivity, ds)
        return makers
    one = len(_point_dims(ds)) == 1
    for name in _scalars(ds):
        if one:
            makers[f"line_{name}.png"] = functools.partial(plot_grid_line, ds, name)
        else:
            makers[f"map_{name}.png"] = functools.partial(plot_grid_map, ds, name)
    return makers


def study_figures(ds) -> dict:
    """Every figure of a study dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        A study dataset.

    Returns
    -------
    dict
        File name -> Figure: ``line_<output>.png`` (1-D grid), ``map_<output>.png`` (2-D grid
        or more), ``hist_<output>.png`` and ``sensitivity.png`` (Monte Carlo).
    """
    return {name: make() for name, make in study_figure_makers(ds).items()}


def save_study_figures(ds, folder, names=None, dpi: float = 110) -> list:
    """Draw and save figures of a study dataset as PNG files in a folder.

    Parameters
    ----------
    ds : xarray.Dataset
        A study dataset.
    folder : str or Path
        Where the files go (it exists).
    names : sequence of str, optional
        Which figures (file names of :func:`study_figure_makers`); None: all.
    dpi : float
        Resolution [dots per inch].

    Returns
    -------
    list of str
        The files written, in the order of ``names``.
    """
    from pathlib import Path

    from thrustdyn.plots.save import save_figure

    makers = study_figure_makers(ds)
    return [str(save_figure(makers[name](), Path(folder) / name, dpi=dpi))
            for name in (list(makers) if names is None else names)]
