"""Figures of a study Dataset (thrustdyn.studies.results.study_dataset): lines for a 1-D grid,
maps for a 2-D grid (the first two dimensions; further ones at their first value), histograms
and Spearman sensitivity bars for a Monte Carlo study.

Each function returns a Figure; :func:`study_figures` gives every figure of a dataset by file
name.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _label(ds, name: str) -> str:
    from thrustdyn.plots.labels import axis_label

    return axis_label(name, ds[name].attrs.get("units", ""))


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
    ax.set(xlabel=dim, ylabel=_label(ds, name), title=f"{ds.attrs.get('study', '')}: {name}")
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
    fig.colorbar(mesh, ax=ax, label=_label(ds, name))
    ax.set(xlabel=x, ylabel=y, title=f"{ds.attrs.get('study', '')}: {name}")
    return fig


def plot_histogram(ds, name: str):
    """Histogram of one scalar output over the samples where it was computed.

    Bins: max(5, min(40, ⌊√n⌋ + 1)) for n finite samples; the mean is marked.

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
    if y.size:
        ax.hist(y, bins=max(5, min(40, int(np.sqrt(y.size)) + 1)), color="C0", alpha=0.8)
        ax.axvline(np.mean(y), color="k", lw=1, label=f"mean {np.mean(y):.4g}")
        ax.legend(fontsize=8)
    ax.set(xlabel=_label(ds, name), ylabel="samples",
           title=f"{ds.attrs.get('study', '')}: {name} ({y.size} samples)")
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
    fig, ax = plt.subplots(figsize=(7.5, 0.6 + 0.45 * len(outputs) * max(1, len(inputs)) ** 0.5),
                           constrained_layout=True)
    height = 0.8 / max(1, len(inputs))
    pos = np.arange(len(outputs))
    for j, field in enumerate(inputs):
        ax.barh(pos + j * height, rho[:, j], height=height, label=field)
    ax.set_yticks(pos + 0.4 - height / 2, outputs)
    ax.axvline(0, color="k", lw=0.8)
    ax.set(xlim=(-1, 1), xlabel="Spearman rank correlation ρ",
           title=f"{ds.attrs.get('study', '')}: sensitivity to the sampled inputs")
    ax.legend(fontsize=7, loc="best")
    return fig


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
    figures = {}
    if ds.attrs.get("kind") == "monte_carlo":
        for name in _scalars(ds):
            figures[f"hist_{name}.png"] = plot_histogram(ds, name)
        if ds.sizes.get("output", 0) and ds.sizes.get("input", 0):
            figures["sensitivity.png"] = plot_sensitivity(ds)
        return figures
    one = len(_point_dims(ds)) == 1
    for name in _scalars(ds):
        if one:
            figures[f"line_{name}.png"] = plot_grid_line(ds, name)
        else:
            figures[f"map_{name}.png"] = plot_grid_map(ds, name)
    return figures
