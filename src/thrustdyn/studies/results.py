"""A study's records as one xarray Dataset, its Monte Carlo statistics and sensitivity indices,
and the whole run (:func:`run_study`).

Grid: one dimension per grid field (coordinates: its values, named by the dotted field).
Monte Carlo: dimension ``sample``, the sampled inputs as variables over it. Every output is a
variable over those dimensions (and its own: ``bearing``, ``bending_mode``), with its units; a
point whose output failed has NaN there and its error in ``error`` (empty string: none).

Sensitivity indices (Monte Carlo): Spearman rank correlation coefficients between each sampled
input and each scalar output, ρ = Pearson correlation of the ranks (ties get their mean rank;
a ``choice`` input enters by the index of its value), over the samples where the output was
computed; 0 where input or output is constant (no rank information). Probabilities of the 0/1
outputs (``bistable``, ``axial_near_bending``, ...) are their sample means, with the binomial
standard error sqrt(p(1 − p)/n).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from thrustdyn.studies.figures_of_merit import OUTPUTS, output_size

if TYPE_CHECKING:  # imported where the Dataset is made: not before a study's first task
    import xarray as xr

INDICATOR_OUTPUTS = ("overdamped", "crest_interior", "bistable", "axial_near_bending")
"""Outputs that are 0/1 events (their mean over samples is a probability)."""


def _input_column(study, field: str) -> tuple[np.ndarray, dict]:
    values = [p[field] for p in study.inputs]
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=float), {}
    if all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool), {}
    return np.array([str(v) for v in values], dtype=str), {}


def _field_attrs(field: str, kind: str) -> dict:
    """Attributes of a case field's variable: ``long_name`` in words, ``units`` (when it has
    one) from :func:`thrustdyn.studies.study_file.field_label`, and the dotted name."""
    from thrustdyn.studies.study_file import field_label

    words, units = field_label(field)
    attrs = {"long_name": words, "case_field": field, "note": kind}
    if units:
        attrs["units"] = units
    return attrs


def study_dataset(study, records: list[dict]) -> xr.Dataset:
    """The records of a study as one Dataset over its dimensions.

    Parameters
    ----------
    study : Study
        The study.
    records : list of dict
        One record per point, in point order (``RunSummary.records``).

    Returns
    -------
    xarray.Dataset
        Outputs (with units), ``error`` and ``failed`` (1 where an output failed) per point,
        the study's description in attributes (with ``failed_points`` and
        ``succeeded_points``);
        Monte Carlo: the sampled inputs as variables over ``sample``. Case fields (grid
        coordinates, sampled inputs) carry ``long_name`` in words and ``units``
        (:func:`thrustdyn.studies.study_file.field_label`) and ``case_field``.
    """
    import xarray as xr

    shape = tuple(len(study.coords[d]) for d in study.dims)
    n = study.n_points
    data: dict[str, Any] = {}
    for name in study.spec.outputs:
        out = OUTPUTS[name]
        size = output_size(name, study.case, study.spec.settings)
        arr = np.full((n,) if size is None else (n, size), np.nan)
        for i, record in enumerate(records):
            value = record["outputs"].get(name)
            if value is not None:
                arr[i] = value
        dims = study.dims if size is None else (*study.dims, out.dim)
        attrs = {"units": out.units, "long_name": out.long_name,
                 "note": "NaN: the output failed at this point (see error)"
                 + (f"; {out.note}" if out.note else "")}
        data[name] = (dims, arr.reshape(shape + arr.shape[1:]), attrs)
    errors = np.array(["; ".join(f"{k}: {v}" for k, v in sorted(r["errors"].items()))
                       for r in records], dtype=str)
    data["error"] = (study.dims, errors.reshape(shape), {"long_name": "errors of failed outputs"})
    failed = np.array([bool(r["errors"]) for r in records], dtype=np.int8)
    data["failed"] = (study.dims, failed.reshape(shape),
                      {"units": "1", "long_name": "1 where an output failed at the point (see "
                                                  "error), else 0"})
    data["seconds"] = (study.dims, np.array([r.get("seconds", 0.0) for r in records],
                                            dtype=float).reshape(shape),
                       {"units": "s", "long_name": "compute time of the point"})
    coords: dict[str, Any] = {}
    if study.kind == "grid":
        for d in study.dims:
            coords[d] = (d, np.asarray(study.coords[d]), _field_attrs(d, "case field"))
    else:
        coords["sample"] = ("sample", np.arange(n))
        for field in study.input_names:
            column, _ = _input_column(study, field)
            data[field] = ("sample", column, _field_attrs(field, "sampled case field"))
    if any(OUTPUTS[o].dim == "bearing" for o in study.spec.outputs):
        coords["bearing"] = ("bearing", np.array([b.name for b in study.case.bearings], dtype=str))
    if any(OUTPUTS[o].dim == "bending_mode" for o in study.spec.outputs):
        coords["bending_mode"] = ("bending_mode", np.arange(study.spec.settings.n_bending_modes))
    attrs = {"study": study.name, "source": study.source, "kind": study.kind,
             "case": study.case.name, "outputs": list(study.spec.outputs),
             "settings": study.spec.settings.model_dump(exclude_none=True),
             "fixed": {k: v for k, v in study.spec.fixed.items()},
             "failed_points": int(failed.sum()), "succeeded_points": int(n - failed.sum())}
    if study.kind == "monte_carlo":
        mc = study.spec.monte_carlo
        attrs.update(samples=mc.samples, seed=mc.seed,
                     distributions={k: v.model_dump() for k, v in mc.inputs.items()})
    ds = xr.Dataset(data, coords=coords, attrs=attrs)
    if study.kind == "monte_carlo":
        ds = ds.merge(sensitivity_indices(ds, study))
    return ds


def spearman(x, y) -> float:
    """Spearman rank correlation of two samples (0 if either is constant):
    :func:`scipy.stats.spearmanr`.

    Parameters
    ----------
    x, y : array_like
        Samples of equal length (numbers).

    Returns
    -------
    float
        Pearson correlation of the ranks (ties share their mean rank), in [−1, 1].
    """
    from scipy.stats import spearmanr

    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if np.ptp(x) == 0 or np.ptp(y) == 0:  # no ranking: no correlation (scipy gives NaN)
        return 0.0
    return float(np.clip(spearmanr(x, y).statistic, -1.0, 1.0))


def _numeric_input(study, field: str) -> np.ndarray:
    values = [p[field] for p in study.inputs]
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=float)
    spec = study.spec.monte_carlo.inputs[field]
    choices = getattr(spec, "values", sorted(set(map(str, values))))
    return np.array([list(map(str, choices)).index(str(v)) for v in values], dtype=float)


def sensitivity_indices(ds: xr.Dataset, study) -> xr.Dataset:
    """Spearman rank correlations of the scalar outputs with the sampled inputs, and the
    statistics of each scalar output (mean, std, 5/50/95 % quantiles over computed samples,
    how many were computed).

    Parameters
    ----------
    ds : xarray.Dataset
        The study dataset (over ``sample``).
    study : Study
        The Monte Carlo study.

    Returns
    -------
    xarray.Dataset
        ``spearman`` (output, input), ``mean``, ``std``, ``q05``, ``q50``, ``q95``,
        ``n_computed`` (output).
    """
    import xarray as xr

    scalars = [o for o in study.spec.outputs if OUTPUTS[o].dim is None]
    inputs = list(study.input_names)
    rho = np.zeros((len(scalars), len(inputs)))
    stats = {k: np.zeros(len(scalars)) for k in ("mean", "std", "q05", "q50", "q95")}
    count = np.zeros(len(scalars), dtype=int)
    columns = [_numeric_input(study, f) for f in inputs]
    for i, name in enumerate(scalars):
        y = ds[name].values.astype(float)
        ok = np.isfinite(y)
        count[i] = int(ok.sum())
        if not ok.any():
            for k in stats:
                stats[k][i] = np.nan
            continue
        yv = y[ok]
        stats["mean"][i], stats["std"][i] = yv.mean(), yv.std(ddof=1) if yv.size > 1 else 0.0
        stats["q05"][i], stats["q50"][i], stats["q95"][i] = np.quantile(yv, [0.05, 0.5, 0.95])
        for j, x in enumerate(columns):
            rho[i, j] = spearman(x[ok], yv) if yv.size > 2 else 0.0
    dims = ("output",)
    out = {"spearman": (("output", "input"), rho, {
        "units": "1", "long_name": "Spearman rank correlation of output with input",
        "note": "ranks with ties averaged; choice inputs by the index of their value; "
                "0 where input or output is constant"})}
    for k, v in stats.items():
        out[k] = (dims, v, {"long_name": f"{k} of the output over computed samples",
                            "note": "in the output's units; NaN: no sample computed"})
    out["n_computed"] = (dims, count, {"units": "1"})
    return xr.Dataset(out, coords={"output": np.array(scalars, dtype=str),
                                   "input": np.array(inputs, dtype=str)})


def probabilities(ds: xr.Dataset) -> dict[str, dict[str, float]]:
    """Probability of each 0/1 output over the samples where it was computed.

    Returns
    -------
    dict
        Output -> {"probability", "standard_error", "samples"}.
    """
    out = {}
    for name in INDICATOR_OUTPUTS:
        if name not in ds or "sample" not in ds[name].dims:
            continue
        y = ds[name].values.astype(float)
        y = y[np.isfinite(y)]
        if y.size == 0:
            continue
        p = float(y.mean())
        out[name] = {"probability": p, "standard_error": float(np.sqrt(p * (1 - p) / y.size)),
                     "samples": int(y.size)}
    return out


def study_summary(ds: xr.Dataset) -> dict[str, Any]:
    """Statistics of a Monte Carlo dataset (or the ranges of a grid) as plain numbers.

    Returns
    -------
    dict
        Monte Carlo: per scalar output its mean, std, quantiles, n_computed and its three
        strongest inputs by |ρ|; probabilities of the 0/1 outputs. Grid: per scalar output
        its min and max over the computed points.
    """
    out: dict[str, Any] = {}
    if ds.attrs.get("kind") == "monte_carlo":
        stats = {}
        for k, name in enumerate(ds["output"].values):
            rho = ds["spearman"].values[k]
            order = np.argsort(-np.abs(rho))[:3]
            stats[str(name)] = {
                **{s: float(ds[s].values[k]) for s in ("mean", "std", "q05", "q50", "q95")},
                "n_computed": int(ds["n_computed"].values[k]),
                "spearman": {str(ds["input"].values[j]): float(rho[j]) for j in order}}
        out["statistics"] = stats
        out["probabilities"] = probabilities(ds)
    else:
        ranges = {}
        for name in ds.attrs.get("outputs", []):
            y = ds[name].values.astype(float)
            y = y[np.isfinite(y)]
            if y.size:
                ranges[name] = [float(y.min()), float(y.max())]
        out["ranges"] = ranges
    return out


def point_failures(records: list[dict]) -> list[dict]:
    """The points where an output failed, in point order.

    Parameters
    ----------
    records : list of dict
        The points' records (``index``, ``inputs``, ``errors``).

    Returns
    -------
    list of dict
        Per failed point: ``point`` (its index), ``inputs`` (dotted field -> value) and
        ``errors`` (output -> its one-line error).
    """
    return [{"point": r["index"], "inputs": r["inputs"],
             "errors": dict(sorted(r["errors"].items()))}
            for r in sorted(records, key=lambda r: r["index"]) if r.get("errors")]


def failure_lines(failures: list[dict], n_points: int) -> list[str]:
    """The failed points in words, one line per distinct error (the points that have it).

    Parameters
    ----------
    failures : list of dict
        :func:`point_failures`.
    n_points : int
        The study's number of points.

    Returns
    -------
    list of str
        E.g. ``points 0–1 (2 of 3): natural_frequency_Hz: FilmClosureError: ...``.
    """
    groups: dict[str, list[int]] = {}
    for failure in failures:
        for name, text in failure["errors"].items():
            groups.setdefault(f"{name}: {text}", []).append(failure["point"])
    return [f"{_points_text(indices, n_points)}: {text}" for text, indices in groups.items()]


def _points_text(indices: list[int], n_points: int) -> str:
    """``point 3``, ``points 0–3 (4 of 16)`` or ``5 of 16 points (0, 2, 5, 7, …)``."""
    if len(indices) == 1:
        return f"point {indices[0]}"
    if indices == list(range(indices[0], indices[-1] + 1)):
        return f"points {indices[0]}–{indices[-1]} ({len(indices)} of {n_points})"
    shown = ", ".join(str(i) for i in indices[:5]) + (", …" if len(indices) > 5 else "")
    return f"{len(indices)} of {n_points} points ({shown})"


def group_point_warnings(records: list[dict], n_points: int) -> list[str]:
    """The points' design-check warnings, one line per kind of warning rather than per point.

    Warnings that differ only in their numbers are one line: the points that have it and,
    for each number, its value or its range over those points, e.g. ``points 0–3 (4 of 4):
    bearing bearing-1: direct side Re_max = 3685–6148 exceeds the turbulence onset 1000``.

    Parameters
    ----------
    records : list of dict
        The points' records (``index`` and ``warnings``).
    n_points : int
        The study's number of points.

    Returns
    -------
    list of str
        One line per kind of warning, in the order they first occur.
    """
    from thrustdyn.studies.warning_groups import group_warnings

    found = group_warnings((record["index"], line)
                           for record in sorted(records, key=lambda r: r["index"])
                           for line in record.get("warnings", ()))
    return [f"{_points_text(list(g.sources), n_points)}: {g.text}" for g in found]


def import_dataset_modules(tail=None) -> None:
    """Import the modules the study's Dataset needs, then run ``tail``.

    xarray, its Dask-array check deferred (:func:`thrustdyn.netcdf.defer_dask_probe`: a
    study's Dataset holds no Dask array, so building it need not import ``dask.array``, 0.3 s
    of CPU, as in the main job). A study's points need neither, so its client imports them
    while the tasks run (:func:`run_study` passes this as the run's ``tail``), not before the
    first task.

    Parameters
    ----------
    tail : callable, optional
        More of the caller's work after the run (e.g. importing its figures' modules).
    """
    from thrustdyn.netcdf import defer_dask_probe

    defer_dask_probe()  # imports xarray
    if tail is not None:
        tail()


def run_study(study, out: str | Path, *, dask: str | None = None, workers: int | None = None,
              cache_dir: str | None = None, progress: bool = False,
              only: list[int] | None = None, tail=None) -> dict[str, Any]:
    """Run a study into a folder: records in ``OUT/points``, the Dataset in ``OUT/study.nc``.

    Parameters
    ----------
    study : Study
        The study.
    out : str or Path
        Output folder.
    dask, workers : optional
        The pool (:func:`thrustdyn.processes.open_pool`: 'local:N' or a scheduler
        address; local processes, None: the CPUs, 1: serial).
    cache_dir : str, optional
        Bearing cache folder.
    progress : bool
        Progress bar on stderr.
    only : list of int, optional
        Compute only these points (no Dataset is written unless every point is done).
    tail : callable, optional
        Work the caller needs after the run (e.g. importing its figures' modules), started
        beside the tasks as soon as the pool's workers run (:func:`run_points`), after the
        Dataset's imports (:func:`import_dataset_modules`).

    Returns
    -------
    dict
        ``points``, ``computed``, ``reused``, ``tasks``, ``runner``, ``seconds``,
        ``write_locks``, ``schedule`` (``RunSummary.schedule``: task CPU, per-worker busy
        and idle time, critical path, ideal speed-up), ``netcdf`` (None if points are missing), ``dataset`` (the
        xarray.Dataset or None), ``warnings`` (the points' design checks, each naming its
        point; also the attribute ``warnings`` of study.nc), ``failed_points`` and
        ``succeeded_points`` (points where an output failed / where every output was
        computed), ``failures`` (:func:`point_failures`) and the summary of
        :func:`study_summary` (its statistics over the points where each output was
        computed, with their count).
    """
    import functools

    from thrustdyn.netcdf import save_dataset
    from thrustdyn.studies.execution import run_points

    out = Path(out)
    # a refused pool leaves no folder
    run = run_points(study, out / "points", dask=dask, workers=workers, cache_dir=cache_dir,
                     progress=progress, only=only,
                     tail=functools.partial(import_dataset_modules, tail))
    result = {"study": study.name, "kind": study.kind, "points": study.n_points,
              "computed": run.computed, "reused": run.reused, "tasks": run.tasks,
              "runner": run.runner, "seconds": run.seconds, "write_locks": list(run.write_locks),
              "schedule": run.schedule,
              "dims": list(study.dims), "netcdf": None, "dataset": None,
              "warnings": group_point_warnings(run.records, study.n_points)}
    failures = point_failures(run.records)
    result.update(failed_points=len(failures), succeeded_points=len(run.records) - len(failures),
                  failures=failures)
    if len(run.records) == study.n_points:
        from thrustdyn.netcdf import defer_dask_probe, warnings_attrs

        defer_dask_probe()  # no Dask array in a study's Dataset (done already by the tail)
        ds = study_dataset(study, run.records).assign_attrs(**warnings_attrs(result["warnings"]))
        out.mkdir(parents=True, exist_ok=True)
        result["netcdf"] = str(save_dataset(ds, out / "study.nc"))
        result["dataset"] = ds
        result.update(study_summary(ds))
    return result
