"""On-disk cache of costly bearing results, keyed by a hash of every input and of the code.

Key = SHA-256 of a canonical JSON of the inputs (geometry, lubricant, operating point, solver
options, the films asked for, what is computed) plus a fingerprint of the source files of the
layers the result depends on (:data:`BEARING_SOURCES`: units, lubricant, pad, bearing):
editing the physics invalidates the cache, a new study asking for the same operating point
pays nothing.

Default folder: $THRUSTDYN_CACHE_DIR, else ~/.cache/thrustdyn. An entry is a :class:`CacheEntry`
(named arrays with their dimensions, and attributes) in an uncompressed NumPy ``.npz`` file
(``ENTRY_SUFFIX``): it is read with NumPy alone, so a cached command starts without xarray,
pandas or scipy (issue 25). Entries are written atomically (a unique temporary file renamed
into place), so concurrent writers never leave a half file under the key's name. Each entry
carries the checksum of its data (:func:`thrustdyn.netcdf.variables_checksum`, the one of the
NetCDF stores) and its key in a JSON header (``HEADER``); an entry that fails either, or that
cannot be read, is set aside (``*.npz.bad``) with a StoreWarning and recomputed. A folder that
cannot be read or written is a StoreWarning too: the work goes on uncached. A verified entry is
kept in memory while its file is unchanged (same inode, size and times), so the stages and pool
workers of one run that ask for the same curves read and checksum each file once.
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import json
import os
import tempfile
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from thrustdyn.errors import warn_store
from thrustdyn.fingerprint import code_fingerprint
from thrustdyn.netcdf import (
    CHECKSUM_ATTR,
    KEY_ATTR,
    StoredResultError,
    set_aside,
    variables_checksum,
)

CACHE_ENV = "THRUSTDYN_CACHE_DIR"
BEARING_SOURCES = ("units", "lubricant", "pad", "bearing")
"""The parts of thrustdyn a bearing result depends on (hashed into every cache key)."""
READ_MEMO_ENTRIES = 256
"""Verified entries a process keeps in memory (a repeated read of an unchanged file returns a
copy of the verified Dataset instead of reading and checksumming the file again; pool workers
forked later inherit them)."""
ENTRY_SUFFIX = ".npz"
"""File suffix of a cache entry (NumPy's uncompressed zip of ``.npy`` arrays)."""
HEADER = "__thrustdyn_header__"
"""Member of an entry file holding its JSON header: each variable's dimensions and attributes,
the entry's attributes, its data checksum (``data_sha256``) and its input key."""


@dataclasses.dataclass(frozen=True)
class CacheEntry:
    """A stored table: named arrays with their dimensions, and the table's attributes.

    ``entry[name]`` is the array of a variable (a copy is handed out by
    :meth:`ResultCache.get`), ``name in entry`` tells whether it is stored.

    Parameters
    ----------
    variables : dict
        Name -> (dimension names, numpy.ndarray).
    attrs : dict
        Attributes of the table (JSON-able: numbers, strings, lists, dicts).
    variable_attrs : dict
        Name -> attributes of that variable (e.g. ``{"units": "m"}``).
    """

    variables: dict
    attrs: dict = dataclasses.field(default_factory=dict)
    variable_attrs: dict = dataclasses.field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.variables[name][1]

    def __contains__(self, name) -> bool:
        return name in self.variables

    def checksum(self) -> str:
        """SHA-256 of the variables (names, dimensions, shapes, values), as
        :func:`thrustdyn.netcdf.data_checksum` computes it for a Dataset of the same data."""
        return variables_checksum((name, dims, values)
                                  for name, (dims, values) in self.variables.items())

    def copy(self) -> "CacheEntry":
        """A deep copy (a caller changing its arrays changes no other reader's)."""
        return CacheEntry({n: (dims, np.array(v, copy=True)) for n, (dims, v) in
                           self.variables.items()}, json.loads(json.dumps(self.attrs)),
                          json.loads(json.dumps(self.variable_attrs)))

    @classmethod
    def from_dataset(cls, ds) -> "CacheEntry":
        """The entry of an xarray Dataset (its data and coordinate variables, attributes).

        Parameters
        ----------
        ds : xarray.Dataset

        Returns
        -------
        CacheEntry
        """
        return cls({str(n): (tuple(map(str, v.dims)), np.asarray(v.values))
                    for n, v in ds.variables.items()},
                   {str(k): _plain(a) for k, a in ds.attrs.items()},
                   {str(n): {str(k): _plain(a) for k, a in v.attrs.items()}
                    for n, v in ds.variables.items() if v.attrs})


def _plain(value):
    """A JSON-able attribute value (numpy scalars and arrays as Python numbers and lists)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def write_entry(entry: CacheEntry, path: str | Path, input_key: str) -> None:
    """Write an entry with its checksum and key to ``path`` (the caller renames it into place).

    Parameters
    ----------
    entry : CacheEntry
    path : str or Path
        The file (an ``.npz``).
    input_key : str
        The key of the inputs the entry answers.
    """
    header = {"dims": {n: list(dims) for n, (dims, _) in entry.variables.items()},
              "attrs": entry.attrs, "variable_attrs": entry.variable_attrs,
              CHECKSUM_ATTR: entry.checksum(), KEY_ATTR: str(input_key)}
    arrays = {n: np.asarray(v) for n, (_, v) in entry.variables.items()}
    if HEADER in arrays:
        raise ValueError(f"{HEADER} is the header's name, not a variable's")
    with open(path, "wb") as handle:
        np.savez(handle, **arrays, **{HEADER: np.array(json.dumps(header))})


def read_entry(path: str | Path, input_key: str) -> CacheEntry:
    """Read an entry written by :func:`write_entry` and verify its checksum and key.

    Parameters
    ----------
    path : str or Path
    input_key : str
        The key the entry must answer.

    Returns
    -------
    CacheEntry

    Raises
    ------
    StoredResultError
        When the file cannot be read as an entry, fails its checksum or answers other inputs.
    """
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as stored:
            header = json.loads(str(stored[HEADER][()]))
            entry = CacheEntry({n: (tuple(dims), stored[n]) for n, dims in
                                header["dims"].items()}, header["attrs"],
                               header["variable_attrs"])
    except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile, EOFError) as error:
        if isinstance(error, FileNotFoundError):
            raise
        raise StoredResultError(path, f"not a readable cache entry ({type(error).__name__})") \
            from None
    if entry.checksum() != header.get(CHECKSUM_ATTR):
        raise StoredResultError(path, "its data fail their checksum (changed or corrupted)")
    if header.get(KEY_ATTR) != str(input_key):
        raise StoredResultError(path, "answers other inputs (input key differs)")
    return entry


_READ_MEMO: dict[tuple, CacheEntry] = {}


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
    """Entries under a folder, one file per key: get(key) -> CacheEntry | None, put(key, data).

    ``path(key)`` is ``directory / f"{key}.npz"``. Never fatal: ``get`` returns None for a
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
        return self.directory / f"{key}{ENTRY_SUFFIX}"

    def _disable(self, error: OSError) -> None:
        if self.usable:
            reason = error.strerror or type(error).__name__
            warn_store(f"cache {self.directory}: {reason}; going on without the cache")
        self.usable = False

    def get(self, key: str, variables=()) -> CacheEntry | None:
        """The entry of a key, verified, or None.

        Parameters
        ----------
        key : str
        variables : iterable of str
            Variables the entry must hold (its layout); an entry without them is set aside.

        Returns
        -------
        CacheEntry or None
            A copy of the verified entry; None when absent, unusable (set aside,
            StoreWarning) or the cache is off.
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
                ds = read_entry(path, key)
            missing = [v for v in variables if v not in ds]
            if missing:
                raise StoredResultError(path, f"lacks the variables {missing}")
            if signature not in _READ_MEMO:
                if len(_READ_MEMO) >= READ_MEMO_ENTRIES:
                    _READ_MEMO.pop(next(iter(_READ_MEMO)))
                _READ_MEMO[signature] = ds
            return ds.copy()
        except StoredResultError as error:
            set_aside(path)
            warn_store(f"cache entry {error}: set aside, recomputing")
            return None
        except OSError as error:
            self._disable(error)
            return None

    def put(self, key: str, ds) -> Path | None:
        """Store an entry under its key (atomic); None when the cache cannot be written.

        Parameters
        ----------
        key : str
        ds : CacheEntry or xarray.Dataset
            The data (a Dataset is stored as :meth:`CacheEntry.from_dataset`).

        Returns
        -------
        Path or None
        """
        if not self.usable:
            return None
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            handle, tmp_name = tempfile.mkstemp(dir=self.directory, prefix=f".{key}.",
                                                suffix=ENTRY_SUFFIX)
        except OSError as error:
            self._disable(error)
            return None
        os.close(handle)
        tmp = Path(tmp_name)
        try:
            entry = ds if isinstance(ds, CacheEntry) else CacheEntry.from_dataset(ds)
            write_entry(entry, tmp, key)
            tmp.replace(self.path(key))
        except OSError as error:
            self._disable(error)
            return None
        finally:
            tmp.unlink(missing_ok=True)
        return self.path(key)
