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
  are not results and are skipped.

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
                      "path", "store", "elapsed_s", "cpu_s", "wall_s", "cache_dir"}
SKIPPED_KEYS = SKIPPED_ATTRIBUTES | {"hash", "key", "compute_seconds", "seconds", "elapsed"}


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
            if key not in a or key not in b:
                out.append(f"{where}.{key}: only in {'the reference' if key in b else 'this run'}")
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


def compare_files(path_a: Path, path_b: Path, rtol: float, out: list[str], worst: dict) -> None:
    """Compare one NetCDF file of this run (a) against the reference (b)."""
    name = str(path_b)
    with xr.open_dataset(path_a, decode_cf=False) as a, xr.open_dataset(path_b, decode_cf=False) as b:
        for var in sorted(set(a.variables) | set(b.variables)):
            if var not in a.variables or var not in b.variables:
                out.append(f"{name}:{var}: only in {'the reference' if var in b.variables else 'this run'}")
                continue
            va, vb = a.variables[var], b.variables[var]
            if va.dims != vb.dims or va.shape != vb.shape:
                out.append(f"{name}:{var}: dims {va.dims}{va.shape} here, {vb.dims}{vb.shape} in the reference")
                continue
            if _is_numeric(vb.values) and _is_numeric(va.values):
                d = relative_difference(va.values, vb.values)
                worst[f"{name}:{var}"] = d
                if d > rtol:
                    out.append(f"{name}:{var}: relative difference {d:.3e} > {rtol:.1e}")
            elif not np.array_equal(np.asarray(va.values, dtype=object), np.asarray(vb.values, dtype=object)):
                out.append(f"{name}:{var}: values differ")
            compare_values({k: _decoded(v) for k, v in va.attrs.items() if k not in SKIPPED_ATTRIBUTES},
                           {k: _decoded(v) for k, v in vb.attrs.items() if k not in SKIPPED_ATTRIBUTES},
                           f"{name}:{var}@", rtol, out, worst)
        compare_values({k: _decoded(v) for k, v in a.attrs.items() if k not in SKIPPED_ATTRIBUTES},
                       {k: _decoded(v) for k, v in b.attrs.items() if k not in SKIPPED_ATTRIBUTES},
                       f"{name}@", rtol, out, worst)


def stage_files(folder: Path) -> list[Path]:
    """The stage NetCDF files of a run folder, relative to it (the sweep store left out)."""
    return sorted(p.relative_to(folder) for p in folder.rglob("*.nc")
                  if p.relative_to(folder).parts[0] != "sweeps")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reference", type=Path, help="reference run folder")
    parser.add_argument("run", type=Path, help="run folder to check")
    parser.add_argument("--rtol", type=float, default=1e-10, help="relative tolerance (default 1e-10)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    args = parser.parse_args(argv)
    for label, folder in (("reference", args.reference), ("run", args.run)):
        if not folder.is_dir():
            print(f"{label} = {str(folder)!r}: not a folder", file=sys.stderr)
            return 2
    if not (args.rtol >= 0 and math.isfinite(args.rtol)):
        print(f"rtol = {args.rtol!r}: must be finite and >= 0", file=sys.stderr)
        return 2
    differences: list[str] = []
    worst: dict[str, float] = {}
    reference_files = stage_files(args.reference)
    for rel in reference_files:
        if not (args.run / rel).is_file():
            differences.append(f"{rel}: missing in {args.run}")
            continue
        compare_files(args.run / rel, args.reference / rel, args.rtol, differences, worst)
    extra = sorted(set(stage_files(args.run)) - set(reference_files))
    largest = max(worst.items(), key=lambda kv: kv[1], default=("", 0.0))
    if args.json:
        print(json.dumps({"files": len(reference_files), "compared_values": len(worst),
                          "differences": differences, "extra_files": [str(p) for p in extra],
                          "largest": {"where": largest[0], "relative_difference": largest[1]}},
                         indent=2))
    else:
        for line in differences:
            print(line)
        print(f"{len(reference_files)} files, {len(worst)} values compared; largest relative "
              f"difference {largest[1]:.3e} ({largest[0] or '-'}); {len(differences)} differences"
              + (f"; files only in this run: {', '.join(map(str, extra))}" if extra else ""))
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
