"""Compare the NetCDF outputs of two `thrustdyn run` folders, stage by stage.

Used to prove that a refactor left the main job's results unchanged::

    python tools/compare_run.py tools/reference-run results/rig            # default rtol 1e-10
    python tools/compare_run.py tools/reference-run results/rig --rtol 1e-8 --json

Every ``*.nc`` file of every stage folder of the reference (the sweep store ``sweeps/`` is left
out: its file names are hashes of their inputs and code, and the stage files hold what the
sweeps produced) must exist in the other folder with the same variables, dimensions and shapes.

* Numeric data variables and coordinates: the relative difference of a variable is
  ``max|a − b| / max|b|`` over its elements (the variable's own scale; 0 when both are all
  zero), NaN only where the reference has NaN. It must not exceed ``rtol``.
* Other variables (strings, object arrays): equal.
* Attributes: numbers compared as variables are; JSON attributes (the stage manifests) are
  decoded and compared value by value; strings equal. Attributes that record where or with
  which code a file was made (``input_hash``, ``code``, ``thrustdyn_version``, paths, times)
  are not results and are skipped, as are the checksums and input keys that verify a stored
  file (``data_sha256``, ``manifest_sha256``, ``input_key``).
* What this run has and the reference has not (a new variable, attribute or manifest key: a
  new output, or a new case field at its default) is listed as "added", not as a difference;
  anything of the reference missing here is a difference.

With ``--roundoff`` a few classes of outputs whose values are not determined beyond round-off
are compared by what is determined (each rule below; everything else stays at ``rtol``):

* quantities that are zero in exact arithmetic and hold round-off (or a solver's residual of
  an exact zero): a numeric variable whose reference values all lie within
  ``ZERO_FRACTION`` (1e-9) of its *related scale* S is compared as max|a − b| / S ≤ rtol, so
  round-off of S passes and any physical value (a difference of more than rtol·S) fails; a
  variable above that threshold is compared relatively as every other. The related scales
  (``related_scale``, first match): pad moments and moment residuals: pad load × the pad's
  outer radius; the mean offset of a response from its equilibrium (``mean_position``): the
  file's largest amplitude; a rate in s⁻¹ (growth rates): 2π × the file's largest frequency
  [Hz]; dimensionless variables (damping ratios and logarithmic decrements of an undamped
  rotor, the highest-harmonic ratio, the backbone's unfolding measure, energy shares): 1;
  any other variable with units: the largest value of the file's other variables in the same
  units;
* Floquet multipliers: an unordered set per point (sorted before comparing);
* mode shapes (every variable whose name holds ``shape`` along a ``*mode*`` dimension, in
  every stage: lateral, chain, one-mass, coupled; ``*_real``/``*_imag`` pairs are complex,
  ``undamped_shape`` real, and the shapes sharing a mode dimension are parts of one vector
  per mode, such as the lateral u, v, θx, θy): a shape is defined up to a complex factor
  (its normalisation picks the largest component, a tie for circular whirl), so each mode is
  compared by the modal assurance criterion MAC = |φₐᴴφᵦ|² / (|φₐ|²|φᵦ|²) ≥ 1 − rtol (two zero
  shapes agree; NaN patterns must match);
* time integrations (``transient/``): an adaptive Runge–Kutta's step sequence follows the last
  bit of its right-hand side, so the result is defined to the integrator's tolerance: compared
  to ``--transient-rtol`` (default 1e-3 of each variable's scale, the envelope criterion of the
  project's transient tests); the count of right-hand-side calls is skipped;
* the file list of a stage manifest: a set (its order is not a result);
* floored outputs (``floored_entries``; a variable of this run whose attributes carry
  ``noise_floor_kind``, thrustdyn.solvers.noise_floor): an entry this run stores as exactly 0
  matches a reference entry at or below its floor, the absolute ``noise_floor`` when the
  variable has one, else ``noise_floor_relative`` × the largest |value| of the reference
  file's variables that carry a floor (the floor's related scale, up to units: a tilt in rad
  beside displacements in m); a phase (``<stem>_phase``) is not compared where its
  ``<stem>_magnitude`` is floored in either run (a response of magnitude 0 has no phase).
  The other entries are compared by the rules above.

Exit status 0 when everything agrees, 1 when something differs (each difference on one line),
2 on bad arguments.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr

SKIPPED_ATTRIBUTES = {"input_hash", "code", "code_fingerprint", "thrustdyn_version", "created",
                      "path", "store", "elapsed_s", "cpu_s", "wall_s", "cache_dir",
                      "data_sha256", "manifest_sha256", "input_key", "sha256"}
SKIPPED_KEYS = SKIPPED_ATTRIBUTES | {"hash", "key", "compute_seconds", "seconds", "elapsed",
                                     "file_sha256",
                                     "rhs_evaluations"}  # costs, not results


ADDED: list[str] = []
"""Variables, attributes and keys this run has and the reference has not (new outputs, new
input fields at their defaults): listed, not differences; nothing of the reference is lost."""


def relative_difference(a, b) -> float:
    """max|a − b| / max|b| over the finite elements; inf if shapes or NaN patterns differ."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return math.inf
    if a.size == 0:
        return 0.0
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    if np.any(nan_a != nan_b):
        return math.inf
    inf_a, inf_b = np.isinf(a), np.isinf(b)
    if np.any(inf_a != inf_b) or np.any(a[inf_a] != b[inf_b]):
        return math.inf
    finite = ~(nan_b | inf_b)
    if not np.any(finite):
        return 0.0
    scale = float(np.max(np.abs(b[finite])))
    diff = float(np.max(np.abs(a[finite] - b[finite])))
    if scale == 0.0:
        return 0.0 if diff == 0.0 else math.inf
    return diff / scale


def _is_numeric(values) -> bool:
    return np.asarray(values).dtype.kind in "biuf"


def compare_values(a, b, where: str, rtol: float, out: list[str], worst: dict) -> None:
    """Append a line to ``out`` for each difference between two decoded values."""
    if isinstance(b, dict):
        if not isinstance(a, dict):
            out.append(f"{where}: a mapping in the reference, {type(a).__name__} here")
            return
        for key in sorted(set(a) | set(b)):
            if key in SKIPPED_KEYS:
                continue
            if key == "warnings" and key not in b and not a.get(key):
                continue
            if key not in b:  # new output or a new input field at its default: recorded apart
                ADDED.append(f"{where}.{key}")
                continue
            if key not in a:
                out.append(f"{where}.{key}: only in the reference")
                continue
            compare_values(a[key], b[key], f"{where}.{key}", rtol, out, worst)
        return
    if isinstance(b, (list, tuple)) and not (b and all(isinstance(v, (int, float)) for v in b)):
        if not isinstance(a, (list, tuple)) or len(a) != len(b):
            out.append(f"{where}: length {len(b)} in the reference, "
                       f"{len(a) if isinstance(a, (list, tuple)) else type(a).__name__} here")
            return
        for i, (va, vb) in enumerate(zip(a, b)):
            compare_values(va, vb, f"{where}[{i}]", rtol, out, worst)
        return
    if isinstance(b, bool) or b is None or isinstance(b, str):
        if a != b:
            out.append(f"{where}: {a!r} here, {b!r} in the reference")
        return
    try:
        d = relative_difference(a, b)
    except (TypeError, ValueError):
        if a != b:
            out.append(f"{where}: {a!r} here, {b!r} in the reference")
        return
    worst[where] = d
    if d > rtol:
        out.append(f"{where}: relative difference {d:.3e} > {rtol:.1e}")


def _decoded(value):
    if isinstance(value, str):
        text = value.strip()
        if text.startswith("json:"):  # thrustdyn.netcdf's encoding of non-scalar attributes
            text = text[5:]
            try:
                return json.loads(text)
            except json.JSONDecodeError:
                return value
        if text[:1] in "{[":
            try:
                return json.loads(text)
            except json.JSONDecodeError:
                return value
        return value
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


ZERO_FRACTION = 1e-9
"""A variable whose reference values are all within ZERO_FRACTION of its related scale is a
quantity that is zero in exact arithmetic (round-off or a solver's residual of an exact zero)."""

PAD_MOMENTS = ("moment_residual_Nm", "pitch_moment_Nm", "roll_moment_Nm")
DIMENSIONLESS = ("1", "", "-")


def _largest(ds: xr.Dataset, names, exclude: str = "") -> float | None:
    """Largest finite |value| over the numeric variables ``names`` of ``ds`` (None: none)."""
    values = [np.abs(np.asarray(ds[n].values, dtype=float)) for n in names
              if n != exclude and n in ds.variables and _is_numeric(ds[n].values) and ds[n].size]
    finite = [v[np.isfinite(v)] for v in values]
    finite = [v for v in finite if v.size]
    return float(max(np.max(v) for v in finite)) if finite else None


def related_scale(var: str, b: xr.Dataset) -> float | None:
    """The physical scale a variable of the reference file ``b`` is measured against when it is
    zero in exact arithmetic (None: no stated scale). The relations, first match:

    * pad moments (``moment_residual_Nm``, ``pitch_moment_Nm``, ``roll_moment_Nm``): the pad
      load times the pad's outer radius (``load_N`` × max ``r``);
    * ``mean_position`` (offset of a periodic response from its equilibrium): the file's
      largest ``amplitude``;
    * a rate (``growth_rate``, units s⁻¹): the circular frequency 2π × the file's largest
      frequency (any variable in Hz: ``frequency``, ``natural_frequency``, ...);
    * dimensionless (units ``1`` or none: damping ratios, logarithmic decrements, the
      highest-harmonic ratio, the backbone's unfolding measure, energy shares): 1;
    * any other variable with a ``units`` attribute: the largest |value| of the file's other
      variables in the same units (a harmonic beside the fundamental, a tilt beside a tilt).
    """
    units = str(b[var].attrs.get("units", ""))
    if var in PAD_MOMENTS and "load_N" in b.variables:
        radius = _largest(b, ["r"]) or 0.2
        return float(np.max(np.abs(b["load_N"].values))) * radius
    if var == "mean_position" and "amplitude" in b.variables:
        return _largest(b, ["amplitude"])
    in_hz = [n for n in b.variables if str(b[n].attrs.get("units", "")) == "Hz"]
    if units in ("s-1", "1/s") and in_hz:  # ``frequency``, ``natural_frequency``, ...
        largest = _largest(b, in_hz)
        return None if largest is None else 2 * math.pi * largest
    if units in DIMENSIONLESS:
        return 1.0
    same = [n for n in b.variables if str(b[n].attrs.get("units", "")) == units]
    return _largest(b, same, exclude=var)


def zero_quantity_scale(var: str, b: xr.Dataset) -> float | None:
    """The related scale of ``var`` if the reference holds it at round-off of that scale
    (``max|b| <= ZERO_FRACTION · scale``), else None (the variable is compared relatively)."""
    if np.asarray(b[var].values).dtype.kind != "f" or b[var].size == 0:
        return None  # integers and flags are exact
    scale = related_scale(var, b)
    if not scale or not math.isfinite(scale):
        return None
    values = np.asarray(b[var].values, dtype=float)
    finite = values[np.isfinite(values)]
    if finite.size == 0 or np.max(np.abs(finite)) > ZERO_FRACTION * scale:
        return None
    return scale


def mode_shape_sets(ds: xr.Dataset) -> dict[str, list[str]]:
    """Mode dimension -> the mode-shape variables along it: every variable whose name holds
    ``shape`` and that has a dimension named ``*mode*`` (``shape_real``/``shape_imag`` pairs
    are one complex shape; a variable without the pair is a real shape, ``undamped_shape``).
    The shapes of one dimension are parts of one vector per mode (the lateral u, v, θx, θy)."""
    sets: dict[str, list[str]] = {}
    for name in sorted(ds.variables):
        dims = [d for d in ds[name].dims if "mode" in d]
        if "shape" in name and len(dims) == 1 and _is_numeric(ds[name].values):
            sets.setdefault(dims[0], []).append(name)
    return sets


def mode_shapes(ds: xr.Dataset, names: list[str], mode_dim: str) -> np.ndarray:
    """The complex shapes (component, mode) of the variables ``names`` along ``mode_dim``."""
    parts = []
    for name in names:
        if name.endswith("_imag") and name[:-5] + "_real" in names:
            continue
        values = np.asarray(ds[name].transpose(..., mode_dim).values, dtype=float)
        if name.endswith("_real") and name[:-5] + "_imag" in names:
            values = values + 1j * np.asarray(ds[name[:-5] + "_imag"].transpose(..., mode_dim).values,
                                              dtype=float)
        parts.append(values.reshape(-1, values.shape[-1]))
    return np.concatenate(parts, axis=0).astype(complex)


def modal_assurance(pa: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """MAC = |φₐᴴφᵦ|² / (|φₐ|²|φᵦ|²) per mode (column): 1 for shapes equal up to a complex
    factor; 1 for two zero shapes, 0 for one; 0 when the shapes or NaN patterns differ."""
    if pa.shape != pb.shape:
        return np.zeros(pb.shape[-1] if pb.ndim == 2 else 0)
    nan_a, nan_b = np.isnan(pa), np.isnan(pb)
    if np.any(nan_a != nan_b):
        return np.zeros(pb.shape[1])
    pa, pb = np.where(nan_a, 0.0, pa), np.where(nan_b, 0.0, pb)
    num = np.abs(np.sum(np.conj(pa) * pb, axis=0)) ** 2
    na, nb = np.sum(np.abs(pa) ** 2, axis=0), np.sum(np.abs(pb) ** 2, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mac = np.where(na * nb > 0, num / np.where(na * nb > 0, na * nb, 1.0), 0.0)
    return np.where((na == 0) & (nb == 0), 1.0, mac)


def _zero_quantity_difference(a, b, scale: float) -> float:
    """max|a − b| / scale over the finite elements; inf if shapes or NaN patterns differ."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or np.any(np.isnan(a) != np.isnan(b)):
        return math.inf
    finite = np.isfinite(b)
    if np.any(np.isfinite(a) != finite) or np.any(a[~finite & ~np.isnan(b)] != b[~finite & ~np.isnan(b)]):
        return math.inf
    return float(np.max(np.abs(a[finite] - b[finite]), initial=0.0)) / scale


def floored_entries(var: str, a: xr.Dataset, b: xr.Dataset) -> np.ndarray | None:
    """Where this run's (a) floored entries of ``var`` match the reference (b): a bool mask of
    entries to take as equal (module docstring), or None when ``var`` carries no floor."""
    stem = var[:-len("_phase")] if var.endswith("_phase") else None
    if stem is not None and f"{stem}_magnitude" in a.variables \
            and "noise_floor_kind" in a[f"{stem}_magnitude"].attrs \
            and f"{stem}_magnitude" in b.variables:
        ma, mb = (np.asarray(ds[f"{stem}_magnitude"].values, dtype=float) for ds in (a, b))
        return (ma == 0) | (mb == 0) if ma.shape == mb.shape else None
    attrs = a[var].attrs
    if "noise_floor_kind" not in attrs or not _is_numeric(b[var].values):
        return None
    va, vb = np.asarray(a[var].values, dtype=float), np.asarray(b[var].values, dtype=float)
    if va.shape != vb.shape:
        return None
    if "noise_floor" in attrs:
        level = float(attrs["noise_floor"])
    else:
        floored = [n for n in a.variables if "noise_floor_kind" in a[n].attrs]
        level = float(attrs["noise_floor_relative"]) * (_largest(b, floored) or 0.0)
    return (va == 0) & (np.abs(vb) <= level)


def compare_files(path_a: Path, path_b: Path, rtol: float, out: list[str], worst: dict,
                  roundoff: bool = False, transient_rtol: float = 1e-3) -> None:
    """Compare one NetCDF file of this run (a) against the reference (b)."""
    name = str(path_b)
    is_transient = roundoff and "transient" in Path(path_b).parts
    with xr.open_dataset(path_a, decode_cf=False) as a, xr.open_dataset(path_b, decode_cf=False) as b:
        handled = set()
        if roundoff:
            for mode_dim, names in mode_shape_sets(b).items():
                where = f"{name}:mode shapes along {mode_dim} ({', '.join(names)})"
                if any(n not in a.variables or a[n].dims != b[n].dims for n in names):
                    continue  # compared variable by variable below (reports what is missing)
                mac = modal_assurance(mode_shapes(a, names, mode_dim), mode_shapes(b, names, mode_dim))
                least = float(np.min(mac)) if mac.size else 1.0
                worst[f"{where} (1 - MAC)"] = 1.0 - least
                if 1.0 - least > rtol:
                    out.append(f"{where}: MAC {least:.12f} < 1 - {rtol:.1e} "
                               f"(mode {int(np.argmin(mac))})")
                handled |= set(names)
                for n in names:  # attributes still compared
                    compare_values({k: _decoded(v) for k, v in a[n].attrs.items() if k not in SKIPPED_ATTRIBUTES},
                                   {k: _decoded(v) for k, v in b[n].attrs.items() if k not in SKIPPED_ATTRIBUTES},
                                   f"{name}:{n}@", rtol, out, worst)
        if roundoff and "multiplier_real" in b.variables and "multiplier_imag" in b.variables:
            ma = np.sort_complex(a["multiplier_real"].values + 1j * a["multiplier_imag"].values)
            mb = np.sort_complex(b["multiplier_real"].values + 1j * b["multiplier_imag"].values)
            d = max(relative_difference(ma.real, mb.real), relative_difference(ma.imag, mb.imag))
            worst[f"{name}:multipliers (as sets)"] = d
            if d > rtol:
                out.append(f"{name}:multipliers (as sets): relative difference {d:.3e} > {rtol:.1e}")
            handled |= {"multiplier_real", "multiplier_imag"}
        for var in sorted(set(a.variables) | set(b.variables)):
            if var in handled:
                continue
            if var not in b.variables:
                ADDED.append(f"{name}:{var}")
                continue
            if var not in a.variables:
                out.append(f"{name}:{var}: only in the reference")
                continue
            va, vb = a.variables[var], b.variables[var]
            if va.dims != vb.dims or va.shape != vb.shape:
                out.append(f"{name}:{var}: dims {va.dims}{va.shape} here, {vb.dims}{vb.shape} in the reference")
                continue
            if _is_numeric(vb.values) and _is_numeric(va.values):
                scale = zero_quantity_scale(var, b) if roundoff else None
                tol = transient_rtol if is_transient else rtol
                values_a = va.values
                same = floored_entries(var, a, b) if roundoff else None
                if same is not None and np.any(same):
                    values_a = np.where(same, vb.values, va.values)
                if scale is not None:
                    d = _zero_quantity_difference(values_a, vb.values, scale)
                    where = f"{name}:{var} (zero quantity, scale {scale:.3g})"
                else:
                    d, where = relative_difference(values_a, vb.values), f"{name}:{var}"
                worst[where] = d
                if d > tol:
                    out.append(f"{where}: relative difference {d:.3e} > {tol:.1e}")
            elif not np.array_equal(np.asarray(va.values, dtype=object), np.asarray(vb.values, dtype=object)):
                out.append(f"{name}:{var}: values differ")
            compare_values({k: _decoded(v) for k, v in va.attrs.items() if k not in SKIPPED_ATTRIBUTES},
                           {k: _decoded(v) for k, v in vb.attrs.items() if k not in SKIPPED_ATTRIBUTES},
                           f"{name}:{var}@", rtol, out, worst)
        skipped = SKIPPED_ATTRIBUTES | ({"n_rhs", "n_steps", "nfev"} if is_transient else set())
        attrs_a = {k: _decoded(v) for k, v in a.attrs.items() if k not in skipped}
        attrs_b = {k: _decoded(v) for k, v in b.attrs.items() if k not in skipped}
        if roundoff:
            for attrs in (attrs_a, attrs_b):
                manifest = attrs.get("manifest")
                if isinstance(manifest, dict) and isinstance(manifest.get("files"), list):
                    manifest["files"] = sorted(manifest["files"])
        compare_values(attrs_a, attrs_b, f"{name}@", transient_rtol if is_transient else rtol,
                       out, worst)


def stage_files(folder: Path) -> list[Path]:
    """The stage NetCDF files of a run folder, relative to it (the sweep store left out)."""
    return sorted(p.relative_to(folder) for p in folder.rglob("*.nc")
                  if p.relative_to(folder).parts[0] != "sweeps")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reference", type=Path, help="reference run folder")
    parser.add_argument("run", type=Path, help="run folder to check")
    parser.add_argument("--rtol", type=float, default=1e-10, help="relative tolerance (default 1e-10)")
    parser.add_argument("--roundoff", action="store_true",
                        help="compare round-off-level outputs, unordered sets, mode shapes and "
                             "adaptive time integrations by the rules in the module docstring")
    parser.add_argument("--transient-rtol", type=float, default=1e-3,
                        help="with --roundoff: tolerance of the time integrations (default 1e-3)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    args = parser.parse_args(argv)
    for label, folder in (("reference", args.reference), ("run", args.run)):
        if not folder.is_dir():
            print(f"{label} = {str(folder)!r}: not a folder", file=sys.stderr)
            return 2
    if not (args.rtol >= 0 and math.isfinite(args.rtol)):
        print(f"rtol = {args.rtol!r}: must be finite and >= 0", file=sys.stderr)
        return 2
    ADDED.clear()
    differences: list[str] = []
    worst: dict[str, float] = {}
    reference_files = stage_files(args.reference)
    for rel in reference_files:
        if not (args.run / rel).is_file():
            differences.append(f"{rel}: missing in {args.run}")
            continue
        compare_files(args.run / rel, args.reference / rel, args.rtol, differences, worst,
                      roundoff=args.roundoff, transient_rtol=args.transient_rtol)
    extra = sorted(set(stage_files(args.run)) - set(reference_files))
    largest = max(worst.items(), key=lambda kv: kv[1], default=("", 0.0))
    if args.json:
        print(json.dumps({"files": len(reference_files), "compared_values": len(worst),
                          "added": ADDED,
                          "differences": differences, "extra_files": [str(p) for p in extra],
                          "largest": {"where": largest[0], "relative_difference": largest[1]}},
                         indent=2))
    else:
        for line in ADDED:
            print(f"added (not in the reference): {line}")
        for line in differences:
            print(line)
        print(f"{len(reference_files)} files, {len(worst)} values compared; largest relative "
              f"difference {largest[1]:.3e} ({largest[0] or '-'}); {len(differences)} differences"
              + (f"; files only in this run: {', '.join(map(str, extra))}" if extra else ""))
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
