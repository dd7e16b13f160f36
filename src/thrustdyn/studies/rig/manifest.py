"""Stage records of the main job: what a stage left in the out folder (StageResult), the
manifest it writes last (stage.nc). The code fingerprint its input hash holds is
thrustdyn.fingerprint.code_fingerprint() (every source file but the command line)."""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

from thrustdyn.errors import InputError
from thrustdyn.netcdf import file_sha256, load_dataset
from thrustdyn.studies.rig.settings import STAGES

MANIFEST = "stage.nc"


@dataclasses.dataclass(frozen=True)
class StageResult:
    """What a stage left in the out folder: key numbers, files and report sections.

    Attributes
    ----------
    name : str
        Stage name.
    summary : dict
        Key numbers (JSON types; units in the keys).
    files : tuple of str
        NetCDF files and figures, relative to the out folder.
    sections : tuple of dict
        Report sections (title, text, figures, table) for thrustdyn.io.report.ReportSection.
    computed : bool
        False when read back from disk.
    seconds : float
        Wall time of this call [s].
    compute_seconds : float
        Wall time of the computation that produced it [s].
    warnings : tuple of str
        Design-check warnings of the solutions behind the stage.
    findings : tuple of dict
        The stage's predicted axial lines and conclusions (its data's ``findings()``: case,
        line_Hz, mechanism, amplitude_um, where, text); empty for a record written without.
    """

    name: str
    summary: dict
    files: tuple[str, ...]
    sections: tuple[dict, ...]
    computed: bool
    seconds: float
    compute_seconds: float
    warnings: tuple[str, ...] = ()
    findings: tuple[dict, ...] = ()

    def to_json(self) -> dict:
        """computed, seconds [s], compute_seconds [s], summary, files, warnings, findings
        (JSON types)."""
        return {"computed": self.computed, "seconds": self.seconds,
                "compute_seconds": self.compute_seconds, "summary": self.summary,
                "files": list(self.files), "warnings": list(self.warnings),
                "findings": [dict(f) for f in self.findings]}


def read_manifest(path: Path) -> dict | None:
    """The record of a finished stage.

    Parameters
    ----------
    path : Path
        A stage.nc manifest.

    Returns
    -------
    dict or None
        Its JSON record (summary, files, sections, compute_seconds, quick, case) with
        ``input_hash``; None if absent or unreadable.
    """
    if not path.is_file():
        return None
    try:
        ds = load_dataset(path)
    except Exception:  # noqa: BLE001 - an unreadable manifest: the stage is recomputed
        return None
    try:
        text = ds.attrs["manifest"]
        if ds.attrs.get(MANIFEST_SHA_ATTR) != hashlib.sha256(text.encode()).hexdigest():
            return None  # changed or written by an older thrustdyn: recompute
        record = json.loads(text)
    except (KeyError, TypeError, ValueError, AttributeError):
        return None
    record["input_hash"] = ds.attrs.get("input_hash")
    return record


MANIFEST_SHA_ATTR = "manifest_sha256"
"""Manifest attribute: SHA-256 of its JSON record (the record's own checksum)."""


def stage_files_failing(out_dir: Path, record: dict) -> list[str]:
    """Files of a stage record that are missing or fail their recorded SHA-256.

    Parameters
    ----------
    out_dir : Path
        The run's out folder.
    record : dict
        A read_manifest record (``files``, ``file_sha256``).

    Returns
    -------
    list of str
        One "<file>: <reason>" per failing file; a record without checksums fails whole.
    """
    sums = record.get("file_sha256")
    if not isinstance(sums, dict):
        return ["manifest: no file checksums (written by an older thrustdyn)"]
    failing = []
    for rel in record.get("files", []):
        path = Path(out_dir) / rel
        if not path.is_file():
            failing.append(f"{rel}: missing")
        elif sums.get(rel) != file_sha256(path):
            failing.append(f"{rel}: fails its checksum (changed or corrupted)")
    return failing


def check_stages(stages) -> list[str]:
    """Stage names in run order.

    Parameters
    ----------
    stages : iterable of str or None
        Chosen stages (None: all).

    Returns
    -------
    list of str
        In STAGES order.

    Raises
    ------
    InputError
        Naming an unknown stage, or when none is given.
    """
    if stages is None:
        return list(STAGES)
    chosen = [s.strip() for s in stages if s and s.strip()]
    for s in chosen:
        if s not in STAGES:
            raise InputError("stages", s, f"must be among {list(STAGES)}")
    if not chosen:
        raise InputError("stages", list(stages), "give at least one stage")
    return [s for s in STAGES if s in chosen]


def stage_records(out_dir: str | Path) -> dict[str, dict]:
    """Manifests of the stages found in an out folder (no recomputation).

    Parameters
    ----------
    out_dir : str or Path

    Returns
    -------
    dict of str to dict
        read_manifest records by stage name, in STAGES order.
    """
    out_dir = Path(out_dir)
    found = {}
    for name in STAGES:
        record = read_manifest(out_dir / name / MANIFEST)
        if record is not None:
            found[name] = record
    return found
