"""On-disk cache of costly bearing results, keyed by a hash of every input and of the code.

Key = SHA-256 of a canonical JSON of the inputs (geometry, lubricant, operating point, solver
options, the films asked for, what is computed) plus a fingerprint of the source files of the
layers the result depends on (:data:`BEARING_SOURCES`: units, lubricant, pad, bearing):
editing the physics invalidates the cache, a new study asking for the same operating point
pays nothing.

Default folder: $THRUSTDYN_CACHE_DIR, else ~/.cache/thrustdyn. Entries are NetCDF files written
atomically (a unique temporary file renamed into place), so concurrent writers never leave a
half file under the key's name. Each entry carries the checksum of its data and its key
(thrustdyn.netcdf.save_dataset); an entry that fails either is set aside (``*.nc.bad``) with a
StoreWarning and recomputed. A folder that cannot be read or written is a StoreWarning too: the
work goes on uncached. A verified entry is kept in memory while its file is unchanged (same
inode, size and times), so the stages and pool workers of one run that ask for the same curves
read and checksum each file once.
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from thrustdyn.errors import warn_store
from thrustdyn.fingerprint import code_fingerprint
from thrustdyn.netcdf import StoredResultError, load_verified, save_dataset, set_aside

CACHE_ENV = "THRUSTDYN_CACHE_DIR"
BEARING_SOURCES = ("units", "lubricant", "pad", "bearing")
"""The parts of thrustdyn a bearing result depends on (hashed into every cache key)."""
READ_MEMO_ENTRIES = 256
"""Verified entries a process keeps in memory (a repeated read of an unchanged file returns a
copy of the verified Dataset instead of reading and checksumming the file again; pool workers
forked later inherit them)."""
_READ_MEMO: dict[tuple, xr.Dataset] = {}


def default_cache_dir() -> Path:
    """$THRUSTDYN_CACHE_DIR if set, else ~/.cache/thrustdyn."""
    env = os.environ.get(CACHE_ENV)
    return Path(env) if env else Path.home() / ".cache" / "thrustdyn"


def bearing_code_fingerprint() -> str:
    """Fingerprint of the sources a bearing result depends on.

    Returns
    -------
    str
        ``thrustdyn.fingerprint.code_fingerprint(BEARING_SOURCES)``.
    """
    return code_fingerprint(BEARING_SOURCES)


LABEL_FIELDS = frozenset({"name", "source"})
"""Fields of a pydantic model that label it and change no result: left out of cache keys, so
renaming a parameter set or editing its reference does not force a recompute."""


def canonical(obj: Any) -> Any:
    """A JSON-able, deterministic image of obj (pydantic models, dataclasses, numpy, floats).

    Floats are written with repr (round-trip exact); objects without a field description are
    refused rather than hashed by their memory address; LABEL_FIELDS of pydantic models are
    left out.

    Parameters
    ----------
    obj : Any
        Value to describe: None, bool, str, int, float, Enum, numpy scalar or array, dict,
        list, tuple, pydantic model, dataclass instance or object with a non-empty ``__dict__``.

    Returns
    -------
    Any
        Nested dicts, lists and scalars: floats as ``repr`` strings, arrays as
        ``{"dtype", "shape", "sha"}`` (SHA-256 of the bytes), dict keys sorted, models,
        dataclasses and objects as ``{"__type__": qualname, **fields}``.

    Raises
    ------
    TypeError
        For an object with no field description (e.g. a function or an empty object).
    """
    if obj is None or isinstance(obj, (bool, str, int)):
        return obj
    if isinstance(obj, float):
        return repr(obj)
    if isinstance(obj, enum.Enum):
        return canonical(obj.value)
    if isinstance(obj, np.generic):
        return canonical(obj.item())
    if isinstance(obj, np.ndarray):
        return {"dtype": str(obj.dtype), "shape": list(obj.shape),
                "sha": hashlib.sha256(np.ascontiguousarray(obj).tobytes()).hexdigest()}
    if isinstance(obj, dict):
        return {str(k): canonical(v) for k, v in sorted(obj.items(), key=lambda kv: str(kv[0]))}
    if isinstance(obj, (list, tuple)):
        return [canonical(v) for v in obj]
    if hasattr(obj, "model_dump"):
        fields = {k: v for k, v in obj.model_dump().items() if k not in LABEL_FIELDS}
        return {"__type__": type(obj).__qualname__, **canonical(fields)}
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        fields = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}
        return {"__type__": type(obj).__qualname__, **canonical(fields)}
    if hasattr(obj, "__dict__") and vars(obj):
        return {"__type__": type(obj).__qualname__, **canonical(vars(obj))}
    raise TypeError(f"cannot build a cache key from a {type(obj).__qualname__}")


def cache_key(kind: str, inputs: dict) -> str:
    """Hex key of a result of the given kind computed from inputs by the current code.

    Parameters
    ----------
    kind : str
        What is computed (e.g. the name of the result type).
    inputs : dict
        Every input the result depends on (made deterministic by :func:`canonical`).

    Returns
    -------
    str
        SHA-256 hex digest of the sorted JSON of ``{"kind", "code", "inputs"}``, ``code``
        being :func:`bearing_code_fingerprint`.
    """
    payload = {"kind": kind, "code": bearing_code_fingerprint(), "inputs": canonical(inputs)}
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


class ResultCache:
    """NetCDF entries under a folder, one file per key: get(key) -> Dataset | None, put(key, ds).

    ``path(key)`` is ``directory / f"{key}.nc"``. Never fatal: ``get`` returns None for a
    missing entry, and sets aside (renames to ``*.bad``) and reports an entry failing its
    checksum or key (recomputed); a folder that cannot be written is reported once and the
    cache is off. ``put`` writes to a unique temporary file in the folder and renames it onto
    the key's path, returning that path (None when the cache is off).

    Parameters
    ----------
    directory : str or Path, optional
        Cache folder; None gives :func:`default_cache_dir`.

    Attributes
    ----------
    directory : Path
        The cache folder (created by the first ``put``).
    """

    def __init__(self, directory: str | Path | None = None):
        self.directory = Path(directory) if directory is not None else default_cache_dir()
        self.usable = True

    def path(self, key: str) -> Path:
        """The entry file of a key."""
        return self.directory / f"{key}.nc"

    def _disable(self, error: OSError) -> None:
        if self.usable:
            reason = error.strerror or type(error).__name__
            warn_store(f"cache {self.directory}: {reason}; going on without the cache")
        self.usable = False

    def get(self, key: str, variables=()) -> xr.Dataset | None:
        """The entry of a key, verified, or None.

        Parameters
        ----------
        key : str
        variables : iterable of str
            Variables the entry must hold (its layout); an entry without them is set aside.

        Returns
        -------
        xarray.Dataset or None
            Without dimension indexes (values are read, never selected by label); None
            when absent, unusable (set aside, StoreWarning) or the cache is off.
        """
        if not self.usable:
            return None
        path = self.path(key)
        try:
            if not path.is_file():
                return None
            stat = path.stat()
            # the file as it is now: a replaced or rewritten entry is read and verified again
            signature = (str(path.resolve()), key, stat.st_ino, stat.st_size, stat.st_mtime_ns,
                         stat.st_ctime_ns)
            ds = _READ_MEMO.get(signature)
            if ds is None:
                ds = load_verified(path, key, indexes=False)  # callers read values only
            missing = [v for v in variables if v not in ds.variables]
            if missing:
                raise StoredResultError(path, f"lacks the variables {missing}")
            if signature not in _READ_MEMO:
                if len(_READ_MEMO) >= READ_MEMO_ENTRIES:
                    _READ_MEMO.pop(next(iter(_READ_MEMO)))
                _READ_MEMO[signature] = ds
            return ds.copy(deep=True)
        except StoredResultError as error:
            set_aside(path)
            warn_store(f"cache entry {error}: set aside, recomputing")
            return None
        except OSError as error:
            self._disable(error)
            return None

    def put(self, key: str, ds: xr.Dataset) -> Path | None:
        """Store an entry under its key (atomic); None when the cache cannot be written."""
        if not self.usable:
            return None
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            handle, tmp_name = tempfile.mkstemp(dir=self.directory, prefix=f".{key}.",
                                                suffix=".nc")
        except OSError as error:
            self._disable(error)
            return None
        os.close(handle)
        tmp = Path(tmp_name)
        try:
            save_dataset(ds, tmp, input_key=key)
            tmp.replace(self.path(key))
        except OSError as error:
            self._disable(error)
            return None
        finally:
            tmp.unlink(missing_ok=True)
        return self.path(key)
