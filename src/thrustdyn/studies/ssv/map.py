"""The SSV map: every mechanism at every point of a grid over two case fields, on the study
engine (:func:`thrustdyn.studies.point_engine.evaluate_points`: resumable records verified on
read, local processes or a Dask cluster), and the dominant line per point.

- **Points.** The grid of ``--vary FIELD:LOW:HIGH:N`` (two case fields, N values each,
  linearly spaced, or ``FIELD:V1,V2,...`` listed; default static load 0–10 kN × oil flow per
  bearing 200–1500 l/min). A third ``--vary`` gives the panels, one map per value drawn side
  by side: ``bearings.lubrication:directed,flooded-housing`` covers both oil-supply
  arrangements (the case's own arrangement alone without it). A point's case is the base
  case with its fields set (``Case.with_fields``).
- **Records.** ``DIR/points/<key>.json``, one per point (the engine's JSON records: key,
  inputs, outputs, errors, warnings under a checksum); the key hashes the point's whole case,
  the evaluation options, the record version and the code fingerprint. A re-run reads the
  verified records back; a corrupted one is set aside and recomputed.
- **Batches.** Points with the same bearing inputs (``study_file.bearing_group``: the flow, not
  the load) go to one task and share their bearing curves (``execution.make_batches``).
- **Dominant mechanism.** Among the present mechanisms of a point: a self-excited line first
  (limit cycle, then pad instability: it grows without forcing), then dead-band rattling (the
  collar bounces across the band at any disturbance), then the forced line of largest predicted
  amplitude (axial resonance, bending mode). The predicted line of the point is the dominant
  mechanism's frequency and amplitude (None where it predicts none).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field

import numpy as np

from thrustdyn.errors import InputError

from .mechanism import MECHANISMS
from .point import SsvOptions

RECORD_VERSION = 1
"""Version of the point records (a change recomputes every stored point)."""

DEFAULT_VARY = ("operating.static_load_kN:0:10:6", "bearings.flow_l_min:200:1500:4")
"""The default grid: static load × oil flow per bearing."""

DOMINANCE = ("limit cycle", "pad instability", "dead-band rattling")
"""Mechanisms that dominate whenever present, in this order; the forced ones follow by
amplitude."""


def parse_vary(spec: str) -> tuple[str, object]:
    """(field, values) of ``FIELD:LOW:HIGH:N`` (N linearly spaced values, N ≥ 1) or of
    ``FIELD:V1,V2,...`` (the values listed: numbers, or words such as an arrangement).

    Parameters
    ----------
    spec : str
        E.g. ``operating.static_load_kN:0:10:6`` or
        ``bearings.lubrication:directed,flooded-housing``.

    Returns
    -------
    (str, numpy.ndarray or tuple of str)
        Numbers as a float array; words as a tuple of str.

    Raises
    ------
    InputError
        Naming ``--vary`` for a malformed spec, non-finite bounds, LOW > HIGH, N < 1, an
        empty or repeated listed value.
    """
    text = str(spec)
    name, _, rest = text.partition(":")
    if name and rest and ":" not in rest:
        values = [v.strip() for v in rest.split(",")]
        if any(not v for v in values) or len(set(values)) != len(values):
            raise InputError("--vary", spec, "listed values must be distinct and non-empty")
        try:
            numbers = np.array([float(v) for v in values])
        except ValueError:
            return name, tuple(values)
        if not np.all(np.isfinite(numbers)):
            raise InputError("--vary", spec, "listed numbers must be finite")
        return name, numbers
    parts = text.rsplit(":", 3)
    if len(parts) != 4 or not parts[0]:
        raise InputError("--vary", spec, "expected FIELD:LOW:HIGH:N or FIELD:V1,V2,...")
    name, lo, hi, n = parts
    try:
        lo, hi, n = float(lo), float(hi), int(n)
    except ValueError:
        raise InputError("--vary", spec, "LOW and HIGH must be numbers, N an integer") from None
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo > hi:
        raise InputError("--vary", spec, "needs finite LOW <= HIGH")
    if not 1 <= n <= 200:
        raise InputError("--vary", spec, "N must be between 1 and 200")
    if n > 1 and lo == hi:
        raise InputError("--vary", spec, "N > 1 values need LOW < HIGH")
    return name, np.linspace(lo, hi, n)


def check_vary(base, vary) -> list[tuple[str, object]]:
    """The (field, values) of the map, checked before any work: two distinct numeric fields
    the case takes (the map's axes), and optionally a third, the panels drawn side by side
    (e.g. ``bearings.lubrication:directed,flooded-housing``); each combination of first
    values is applied once.

    Parameters
    ----------
    base : Case
        The base case.
    vary : sequence of str
        ``FIELD:LOW:HIGH:N`` or ``FIELD:V1,V2,...`` specs (:func:`parse_vary`).

    Returns
    -------
    list of (str, numpy.ndarray or tuple of str)

    Raises
    ------
    InputError
        Naming ``--vary`` (a bad spec, not two or three fields, a field twice, an axis that
        is not numeric) or the case field the case refuses.
    """
    specs = [parse_vary(v) for v in vary]
    if len(specs) not in (2, 3):
        raise InputError("--vary", list(vary), "give two fields (the map's axes) and at most "
                         "a third (its panels), or none: load x flow")
    if len({name for name, _ in specs}) != len(specs):
        raise InputError("--vary", list(vary), "the fields must differ")
    for name, vals in specs[:2]:
        if not isinstance(vals, np.ndarray):
            raise InputError("--vary", name, "an axis of the map needs numbers (words such as "
                             "an arrangement go in the third field: the panels)")
    panels = specs[2][1] if len(specs) == 3 else (None,)
    for v in panels:
        fields = {name: float(vals[0]) for name, vals in specs[:2]}
        if v is not None:
            fields[specs[2][0]] = v if isinstance(v, str) else float(v)
        base.with_fields(fields, f"{base.name} (--vary)")
    return specs


def dominant(mechanisms: list[dict]) -> dict | None:
    """The dominant present mechanism of a point (module docstring), or None.

    Parameters
    ----------
    mechanisms : list of dict
        ``Mechanism.to_dict()`` records.

    Returns
    -------
    dict or None
    """
    present = [m for m in mechanisms if m["present"]]
    for name in DOMINANCE:
        for m in present:
            if m["name"] == name:
                return m
    forced = [m for m in present if m["amplitude_um"] is not None]
    if forced:
        return max(forced, key=lambda m: m["amplitude_um"])
    return present[0] if present else None


@dataclass(frozen=True)
class SsvMap:
    """Every point's mechanisms over a two-field grid.

    Attributes
    ----------
    case : str
        The base case's name.
    fields : tuple of str
        The two dotted case fields of the map's axes (first, second).
    values : tuple of numpy.ndarray
        Their grid values.
    records : list of dict
        Per point (the panel slowest, then the first field): ``inputs`` (field -> value,
        the panel field's among them), ``mechanisms`` (``Mechanism.to_dict()`` records),
        ``error`` (None, or why the point failed), ``warnings``.
    run : dict
        computed, reused, set_aside, tasks, runner, seconds, schedule.
    panel_field : str or None
        A third case field, one map per value side by side (e.g. ``bearings.lubrication``);
        None: one map.
    panel_values : tuple
        Its values (str or float).
    """

    case: str
    fields: tuple
    values: tuple
    records: list
    run: dict = field(default_factory=dict)
    panel_field: str | None = None
    panel_values: tuple = ()

    @property
    def panels(self) -> tuple:
        """The panel values, ``(None,)`` for one map."""
        return tuple(self.panel_values) if self.panel_field else (None,)

    def to_dataset(self):
        """The map as an xarray.Dataset with units.

        Returns
        -------
        xarray.Dataset
            Coordinates the two fields (``units`` and ``long_name`` from the case schema),
            the panel field first where there is one (attribute ``panels`` its name), and
            ``mechanism``; ``dominant`` (index into ``mechanism``, −1 none), ``line_frequency``
            [Hz], ``line_amplitude`` [µm]; per mechanism ``present``, ``frequency`` [Hz],
            ``amplitude`` [µm], ``band_low``/``band_high`` [Hz].
        """
        import xarray as xr

        from thrustdyn.studies.study_file import field_label

        shape = ((len(self.panels),) if self.panel_field else ()) + tuple(
            len(v) for v in self.values)
        n_mech = len(MECHANISMS)
        dom = np.full(shape, -1, dtype=int)
        f_line, a_line = np.full(shape, np.nan), np.full(shape, np.nan)
        present = np.zeros(shape + (n_mech,), dtype=np.int8)
        freq, amp = np.full(shape + (n_mech,), np.nan), np.full(shape + (n_mech,), np.nan)
        band_lo, band_hi = np.full(shape + (n_mech,), np.nan), np.full(shape + (n_mech,), np.nan)
        for flat, rec in enumerate(self.records):
            ij = np.unravel_index(flat, shape)
            for m in rec["mechanisms"]:
                k = MECHANISMS.index(m["name"])
                present[ij + (k,)] = int(m["present"])
                if m["present"]:
                    freq[ij + (k,)] = _nan(m["frequency_Hz"])
                    amp[ij + (k,)] = _nan(m["amplitude_um"])
                    if m["band_Hz"] is not None:
                        band_lo[ij + (k,)], band_hi[ij + (k,)] = m["band_Hz"]
            d = dominant(rec["mechanisms"])
            if d is not None:
                dom[ij] = MECHANISMS.index(d["name"])
                f_line[ij], a_line[ij] = _nan(d["frequency_Hz"]), _nan(d["amplitude_um"])
        coords = {}
        if self.panel_field:
            words, unit = field_label(self.panel_field)
            words_only = all(isinstance(v, str) for v in self.panels)
            coords[self.panel_field] = (
                self.panel_field, np.array(self.panels, dtype=str if words_only else float),
                {"units": unit, "long_name": words})
        for name, vals in zip(self.fields, self.values):
            words, unit = field_label(name)
            coords[name] = (name, np.asarray(vals, float), {"units": unit, "long_name": words})
        coords["mechanism"] = ("mechanism", np.array(MECHANISMS, dtype=str))
        dims = ((self.panel_field,) if self.panel_field else ()) + tuple(self.fields)
        mdims = dims + ("mechanism",)
        ds = xr.Dataset(
            {"dominant": (dims, dom, {"long_name": "dominant mechanism (index into mechanism; "
                                      "-1: none)", "units": "1"}),
             "line_frequency": (dims, f_line, {"units": "Hz",
                                               "long_name": "predicted line's frequency"}),
             "line_amplitude": (dims, a_line, {"units": "um",
                                               "long_name": "predicted line's amplitude at "
                                                            "the axial probe (zero-to-peak)"}),
             "present": (mdims, present, {"units": "1"}),
             "frequency": (mdims, freq, {"units": "Hz"}),
             "amplitude": (mdims, amp, {"units": "um"}),
             "band_low": (mdims, band_lo, {"units": "Hz"}),
             "band_high": (mdims, band_hi, {"units": "Hz"})},
            coords=coords, attrs={"case": self.case, "fields": ",".join(self.fields),
                                  "dominance": "self-excited (limit cycle, pad instability), "
                                  "then dead-band rattling, then the forced line of largest "
                                  "amplitude"})
        if self.panel_field:
            ds.attrs["panels"] = self.panel_field
        return ds


def _nan(v):
    return np.nan if v is None else float(v)


class SsvPoint:
    """What a worker computes for one point of the map (the point engine's ``evaluate``).

    Parameters
    ----------
    base : Case
        The base case.
    options : SsvOptions
    cache_dir : str, optional
        Bearing cache folder.
    """

    def __init__(self, base, options: SsvOptions, cache_dir=None):
        self.base, self.options, self.cache_dir = base, options, cache_dir

    def __call__(self, point: dict, shared: dict) -> dict:
        """The record of one point.

        Parameters
        ----------
        point : dict
            ``key`` and ``inputs`` (dotted field -> value).
        shared : dict
            Common to the task's points: the bearing curves per bearing group.

        Returns
        -------
        dict
            ``key``, ``inputs``, ``outputs`` (``{"mechanisms": [...]}``), ``errors``
            (``{"point": reason}`` when the point failed), ``warnings``, ``cpu_s``.
        """
        import time

        from thrustdyn.case import case_bearing_laws
        from thrustdyn.errors import ThrustdynError
        from thrustdyn.studies.study_file import bearing_group

        from .point import case_point_mechanisms, point_design_checks

        c0 = time.process_time()
        outputs, errors, warnings = {}, {}, []
        try:
            case = self.base.with_fields(point["inputs"])
            group = bearing_group(case)
            if group not in shared:
                shared[group] = case_bearing_laws(case, n_positions=self.options.n_positions,
                                                  workers=1, cache_dir=self.cache_dir)
            laws = shared[group]
            mechanisms = case_point_mechanisms(case, laws, self.options)
            outputs["mechanisms"] = [m.to_dict() for m in mechanisms]
            warnings = point_design_checks(case, laws)
        except ThrustdynError as error:
            errors["point"] = str(error)
        return {"key": point["key"], "inputs": point["inputs"], "outputs": outputs,
                "errors": errors, "warnings": warnings, "cpu_s": time.process_time() - c0}


def point_key(case, options: SsvOptions) -> str:
    """Key of a map point: hash of its case, the options, the record version and the code.

    Parameters
    ----------
    case : Case
        The point's validated case.
    options : SsvOptions

    Returns
    -------
    str
        24 hex digits of SHA-256.
    """
    import dataclasses

    from thrustdyn.bearing.cache import canonical
    from thrustdyn.fingerprint import code_fingerprint

    payload = {"case": canonical(case), "options": canonical(dataclasses.asdict(options)),
               "code": code_fingerprint(), "version": RECORD_VERSION, "kind": "ssv"}
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def ssv_map(base, vary=DEFAULT_VARY, store=None, *, options: SsvOptions = SsvOptions(),
            workers: int | None = 1, dask: str | None = None, cache_dir=None,
            progress: bool = False, pool=None) -> SsvMap:
    """Every mechanism at every point of the grid (module docstring).

    Parameters
    ----------
    base : Case
        The base case.
    vary : sequence of str
        Two ``FIELD:LOW:HIGH:N`` (or ``FIELD:V1,V2,...``) specs, the map's axes, and
        optionally a third, its panels (:func:`check_vary`).
    store : str or Path
        Folder of the point records (resumable).
    options : SsvOptions
    workers : int or None
        Local processes (None: the CPUs; 1: serial).
    dask : str, optional
        'local:N' or a scheduler address.
    cache_dir : str, optional
        Bearing cache folder of the workers.
    progress : bool
        A progress bar on stderr.
    pool : thrustdyn.processes.WorkerPool, optional
        An open pool (workers and dask ignored).

    Returns
    -------
    SsvMap

    Raises
    ------
    InputError
        Not two distinct fields, a bad spec, a field or value the case refuses (named with the
        point).
    """
    import itertools

    from thrustdyn.studies.execution import make_batches, warm_imports
    from thrustdyn.studies.point_engine import JSON_RECORDS, PointStore, evaluate_points
    from thrustdyn.studies.study_file import bearing_group

    specs = check_vary(base, vary)
    if store is None:
        raise InputError("store", store, "a folder for the point records is needed")
    fields = tuple(name for name, _ in specs[:2])
    grids = tuple(vals for _, vals in specs[:2])
    panel_field, panel_values = (specs[2][0], tuple(specs[2][1])) if len(specs) == 3 else (
        None, ())
    inputs, keys, groups = [], [], []
    for i, combo in enumerate(itertools.product(panel_values or (None,), *grids)):
        point = {name: float(v) for name, v in zip(fields, combo[1:])}
        if panel_field:
            point[panel_field] = combo[0] if isinstance(combo[0], str) else float(combo[0])
        described = ", ".join(f"{k} = {v}" if isinstance(v, str) else f"{k} = {v:g}"
                              for k, v in point.items())
        case = base.with_fields(point, f"{base.name} (map point {i}: {described})")
        inputs.append(point)
        keys.append(point_key(case, options))
        groups.append(bearing_group(case))
    payloads = [{"key": k, "inputs": p} for k, p in zip(keys, inputs)]

    def batches(indices, n_workers):
        return make_batches(indices, groups, n_workers)

    def complete(record):
        return "mechanisms" in record.get("outputs", {}) or "point" in record.get("errors", {})

    run = evaluate_points(SsvPoint(base, options, cache_dir), payloads, keys,
                          PointStore(store, JSON_RECORDS, "ssv record"), workers=workers,
                          dask=dask, pool=pool, warm=warm_imports, batches=batches,
                          accept=complete, progress=progress, description="ssv map")
    records = []
    for point, rec in zip(inputs, run.values):
        mech = rec["outputs"].get("mechanisms")
        error = rec["errors"].get("point")
        if mech is None:
            mech = [{"name": n, "present": False, "reason": f"point failed: {error}",
                     "frequency_Hz": None, "amplitude_um": None, "band_Hz": None}
                    for n in MECHANISMS]
        records.append({"inputs": point, "mechanisms": mech, "error": error,
                        "warnings": rec.get("warnings", [])})
    info = {"computed": run.computed, "reused": run.reused, "set_aside": run.set_aside,
            "tasks": run.tasks, "runner": run.runner, "seconds": run.seconds,
            "schedule": run.schedule}
    return SsvMap(base.name, fields, grids, records, info, panel_field,
                  tuple(v if isinstance(v, str) else float(v) for v in panel_values))
