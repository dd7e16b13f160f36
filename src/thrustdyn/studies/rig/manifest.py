"""Stage records of the main job: what a stage left in the out folder (StageResult), the
manifest it writes last (stage.nc). The code fingerprint its input hash holds is
thrustdyn.fingerprint.code_fingerprint() (every source file but the command line)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from thrustdyn.errors import InputError
from thrustdyn.fingerprint import code_fingerprint  # noqa: F401  (the stages' input hashes)
from thrustdyn.netcdf import load_dataset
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
    """

    name: str
    summary: dict
    files: tuple[str, ...]
    sections: tuple[dict, ...]
    computed: bool
    seconds: float
    compute_seconds: float

    def to_json(self) -> dict:
        """computed, seconds [s], compute_seconds [s], summary, files (JSON types)."""
        return {"computed": self.computed, "seconds": self.seconds,
                "compute_seconds": self.compute_seconds, "summary": self.summary,
                "files": list(self.files)}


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
    except (OSError, ValueError, TypeError):
        return None
    try:
        record = json.loads(ds.attrs["manifest"])
    except (KeyError, TypeError, ValueError):
        return None
    record["input_hash"] = ds.attrs.get("input_hash")
    return record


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
