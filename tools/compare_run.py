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

* quantities that are exactly zero in exact arithmetic and hold round-off: pad moment residuals
  and pivot moments (scale: pad load × outer radius), the mean offset of a response from its
  equilibrium (scale: the largest amplitude of the file), the highest-harmonic ratio and the
  backbone's unfolding measure (dimensionless, scale 1), damping ratios, logarithmic
  decrements and growth rates of an undamped rotor (scale 1, and the mode's circular frequency);
* Floquet multipliers: an unordered set per point (sorted before comparing);
* lateral mode shapes: defined up to a complex factor, and their normalisation picks the largest
  component, a tie for circular whirl: compared by the modal assurance criterion
  MAC = |φₐᴴφᵦ|² / (|φₐ|²|φᵦ|²) ≥ 1 − rtol;
* time integrations (``transient/``): an adaptive Runge–Kutta's step sequence follows the last
  bit of its right-hand side, so the result is defined to the integrator's tolerance: compared
  to ``--transient-rtol`` (default 1e-3 of each variable's scale, the envelope criterion of the
  project's transient tests); the count of right-hand-side calls is skipped;
* the file list of a stage manifest: a set (its order is not a result).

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


ROUNDOFF_UNIT_SCALE = {"highest_harmonic_ratio", "unfolding", "damping_ratio", "log_decrement"}
MODE_SHAPE_PARTS = ("shape_u", "shape_v", "shape_theta_x", "shape_theta_y")


def _roundoff_scale(var: str, b: xr.Dataset) -> float | None:
    """Physical scale of an output that holds round-off of an exact zero (None: not one)."""
    if var in ("moment_residual_Nm", "pitch_moment_Nm", "roll_moment_Nm") and "load_N" in b:
        return float(abs(b["load_N"].values)) * 0.2
    if var == "mean_position" and "amplitude" in b:
        return float(np.nanmax(np.abs(b["amplitude"].values)))
    if var in ROUNDOFF_UNIT_SCALE and "frequency" in b and "whirl_ratio" in b or \
            var in ("highest_harmonic_ratio", "unfolding"):
        return 1.0
    if var == "growth_rate" and "frequency" in b:
        return float(np.nanmax(np.abs(b["frequency"].values))) * 2 * math.pi
    return None


def _mode_shape_mac(a: xr.Dataset, b: xr.Dataset) -> float:
    """Smallest modal assurance criterion over the modes of two lateral mode-shape sets."""
    def shapes(ds):
        parts = [ds[f"{p}_real"].values + 1j * ds[f"{p}_imag"].values for p in MODE_SHAPE_PARTS]
        return np.concatenate(parts, axis=0)  # (4·n_z, mode)
    pa, pb = shapes(a), shapes(b)
    if pa.shape != pb.shape:
        return 0.0
    num = np.abs(np.sum(np.conj(pa) * pb, axis=0)) ** 2
    den = np.sum(np.abs(pa) ** 2, axis=0) * np.sum(np.abs(pb) ** 2, axis=0)
    return float(np.min(num / den))


def compare_files(path_a: Path, path_b: Path, rtol: float, out: list[str], worst: dict,
                  roundoff: bool = False, transient_rtol: float = 1e-3) -> None:
    """Compare one NetCDF file of this run (a) against the reference (b)."""
    name = str(path_b)
    is_transient = roundoff and "transient" in Path(path_b).parts
    with xr.open_dataset(path_a, decode_cf=False) as a, xr.open_dataset(path_b, decode_cf=False) as b:
        handled = set()
        if roundoff and all(f"{p}_real" in b.variables for p in MODE_SHAPE_PARTS):
            mac = _mode_shape_mac(a, b)
            worst[f"{name}:mode shapes (1 - MAC)"] = 1.0 - mac
            if 1.0 - mac > rtol:
                out.append(f"{name}:mode shapes: MAC {mac:.12f} < 1 - {rtol:.1e}")
            handled |= {f"{p}_{c}" for p in MODE_SHAPE_PARTS for c in ("real", "imag")}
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
                scale = _roundoff_scale(var, b) if roundoff else None
                tol = transient_rtol if is_transient else rtol
                if scale is not None:
                    d = float(np.nanmax(np.abs(va.values - vb.values), initial=0.0)) / scale
                    where = f"{name}:{var} (round-off, scale {scale:.3g})"
                else:
                    d, where = relative_difference(va.values, vb.values), f"{name}:{var}"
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
