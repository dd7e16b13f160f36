"""Datasets to and from NetCDF files (NetCDF3 through scipy: no HDF5 dependency).

NetCDF attributes hold only numbers and strings, so attributes that are booleans, None, dicts or
lists of strings are encoded on write (bool -> int, None -> "none", dict -> JSON string).

Every file written here is verifiable: its attributes hold ``data_sha256``, a SHA-256 of its
variables (names, shapes and values, :func:`data_checksum`), and, for a stored result, the
``input_key`` of the inputs it answers. :func:`load_verified` checks both and raises
:class:`StoredResultError` naming the file and what failed; :func:`set_aside` renames such a
file to ``*.bad`` so that the result is recomputed and the evidence kept.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import TYPE_CHECKING

from thrustdyn.errors import ThrustdynError

if TYPE_CHECKING:  # numpy and xarray are imported where used: `thrustdyn --help` stays light
    import numpy as np
    import xarray as xr

CHECKSUM_ATTR = "data_sha256"
"""Attribute holding the SHA-256 of a file's variables (written by save_dataset)."""
KEY_ATTR = "input_key"
"""Attribute holding the key of the inputs a stored result answers."""


class StoredResultError(ThrustdynError, ValueError):
    """A stored file that cannot be used: unreadable, failed checksum, or another input's key.

    Parameters
    ----------
    path : Path
        The file.
    reason : str
        What failed.
    """

    def __init__(self, path, reason: str):
        self.path = Path(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


WARNINGS_ATTR = "warnings"
"""Attribute holding the design-check warnings of a result (a JSON list of sentences)."""


def warnings_attrs(found) -> dict:
    """Attributes recording a result's design-check warnings.

    Parameters
    ----------
    found : iterable of str
        The warnings.

    Returns
    -------
    dict
        ``{"warnings": [...]}`` as a JSON string (:func:`load_dataset` decodes it back to a
        list; ``[]`` when none).
    """
    return {WARNINGS_ATTR: "json:" + json.dumps(list(found), ensure_ascii=True)}


def file_sha256(path: str | Path) -> str:
    """SHA-256 of a file's bytes (figures and data files listed in a stage manifest).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    str
        The hexadecimal digest.
    """
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _canonical_values(values: np.ndarray) -> bytes:
    import numpy as np

    values = np.asarray(values)
    if values.dtype.kind in "biuf":
        return np.ascontiguousarray(values.astype("<f8")).tobytes()
    if values.dtype.kind == "c":
        return np.ascontiguousarray(values.astype("<c16")).tobytes()
    return "\x1f".join(v.decode() if isinstance(v, bytes) else str(v)
                        for v in values.ravel()).encode()


def data_checksum(ds: xr.Dataset) -> str:
    """SHA-256 of a dataset's variables (coordinates included), independent of file encoding.

    Parameters
    ----------
    ds : xarray.Dataset

    Returns
    -------
    str
        :func:`variables_checksum` of its variables.
    """
    return variables_checksum((name, var.dims, var.values) for name, var in ds.variables.items())


def variables_checksum(variables) -> str:
    """SHA-256 of named arrays with their dimensions, independent of file encoding.

    Parameters
    ----------
    variables : iterable of (str, sequence of str, array_like)
        Each variable's name, dimension names and values.

    Returns
    -------
    str
        Hex digest over each variable in sorted name order: its name, dimensions, shape and
        values (numbers as little-endian float64, so int32 on disk and int64 in memory agree;
        text as UTF-8).
    """
    import numpy as np

    digest = hashlib.sha256()
    for name, dims, values in sorted(((str(n), d, v) for n, d, v in variables),
                                     key=lambda item: item[0]):
        values = np.asarray(values)
        digest.update(json.dumps([name, list(map(str, dims)), list(values.shape)]).encode())
        digest.update(_canonical_values(values))
    return digest.hexdigest()


def _encode_attr(value):
    import numpy as np

    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if value is None:
        return "none"
    if isinstance(value, dict):
        return "json:" + json.dumps(value)
    if isinstance(value, (list, tuple)) and value and isinstance(value[0], str):
        return "json:" + json.dumps(list(value))
    return value


def _decode_attr(value):
    if isinstance(value, str) and value.startswith("json:"):
        return json.loads(value[5:])
    return value


def _map_attrs(ds: xr.Dataset, fn) -> xr.Dataset:
    ds = ds.copy()
    ds.attrs = {k: fn(v) for k, v in ds.attrs.items()}
    for var in ds.variables.values():  # the copy's own Variable objects
        var.attrs = {k: fn(v) for k, v in var.attrs.items()}
    return ds


_WRITE_LOCK: list = []
"""The process's lock of :func:`save_dataset`'s writes (made once)."""


def write_lock():
    """The lock of this process's NetCDF writes (:func:`save_dataset`), made once.

    Each write goes to a file of its own (named by the process id) and is renamed into place,
    so no lock across processes is needed: a thread lock local to the process. Handing it to
    xarray's store spares xarray's search for a Dask scheduler before every write (which
    imports Dask and its distributed scheduler where they are installed, about 0.3 s of CPU in
    each process, and inside a Dask worker with a client takes a distributed lock, a
    scheduler round trip per write).

    Returns
    -------
    threading.Lock
    """
    if not _WRITE_LOCK:
        import threading

        _WRITE_LOCK.append(threading.Lock())
    return _WRITE_LOCK[0]


class _DeferredDaskArrays:
    """xarray's record of the Dask duck-array module (``DuckArrayModule("dask")``), made only
    once ``dask.array`` is imported: until then its ``type`` is () (no object can be a Dask
    array before that module exists), afterwards Dask's own record's, and every other
    attribute (``module``, ``version``, ``available``) is the real record's, made on first
    use."""

    def __init__(self, make):
        self._make = make
        self._record = None

    def _real(self):
        if self._record is None:
            self._record = self._make("dask")
        return self._record

    @property
    def type(self) -> tuple:
        import sys

        if self._record is None and "dask.array" not in sys.modules:
            return ()
        return self._real().type

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self._real(), name)


def defer_dask_probe() -> bool:
    """Let xarray's Dask-array check import Dask only once a Dask array can exist.

    Building a Variable asks xarray whether its data is a Dask array
    (``isinstance(data, array_type("dask"))``), and xarray's first answer imports ``dask`` and
    ``dask.array`` where Dask is installed: about 0.3 s of CPU in a process that never makes a
    Dask array (the main job). No object is a ``dask.array.Array`` before that module is
    imported, so the check gives the same answers with Dask's types looked up only once it is:
    this puts such a record (:class:`_DeferredDaskArrays`) in xarray's cache of duck-array
    modules (``xarray.namedarray.pycompat._cached_duck_array_modules``, xarray >= 2023.12).
    Where that cache or ``DuckArrayModule`` is missing (another xarray), or the cache already
    holds Dask's record, nothing is changed (xarray's own check, the same answers).

    The same check on a plain array (``is_duck_dask_array``, e.g. for every index coordinate)
    also asks ``dask.base.is_dask_collection``, importing ``dask`` (about 0.11 s of CPU): xarray's
    ``namedarray.utils.is_dask_collection`` is given Dask's own first test in front (an object
    without a ``__dask_graph__`` is no Dask collection, :func:`_dask_collection_test`), so Dask
    is imported only for an object that has one; the same answers.

    Returns
    -------
    bool
        Whether the deferred record is in place.
    """
    import sys

    try:
        from xarray.namedarray import pycompat
        from xarray.namedarray import utils
    except ImportError:
        return False
    cache = getattr(pycompat, "_cached_duck_array_modules", None)
    make = getattr(pycompat, "DuckArrayModule", None)
    if not isinstance(cache, dict) or make is None:
        return False
    if "dask" not in cache and "dask.array" not in sys.modules:
        cache["dask"] = _DeferredDaskArrays(make)
    test = getattr(utils, "is_dask_collection", None)
    if callable(test) and not hasattr(test, "dask_collection_test"):
        utils.is_dask_collection = _dask_collection_test(test)
    return isinstance(cache.get("dask"), _DeferredDaskArrays)


def dask_probe_deferred() -> bool:
    """Whether this process' xarray asks Dask about an array only once Dask can have made it
    (:func:`defer_dask_probe` in place): building, writing (:func:`save_dataset`) and reading
    Datasets of numpy data then import no Dask."""
    try:
        from xarray.namedarray import pycompat
        from xarray.namedarray import utils
    except ImportError:
        return False
    cache = getattr(pycompat, "_cached_duck_array_modules", None)
    return (isinstance(cache, dict) and isinstance(cache.get("dask"), _DeferredDaskArrays)
            and hasattr(getattr(utils, "is_dask_collection", None), "dask_collection_test"))


def _dask_collection_test(test):
    """xarray's ``is_dask_collection`` with ``dask.base.is_dask_collection``'s first test in
    front: an object without a ``__dask_graph__`` attribute is no Dask collection (Dask's answer
    too), answered without importing Dask; any other object goes to xarray's test."""

    def is_dask_collection(x) -> bool:
        if not hasattr(x, "__dask_graph__"):
            return False
        return test(x)

    is_dask_collection.dask_collection_test = test  # xarray's own (and the mark: wrapped once)
    return is_dask_collection


def _write_netcdf3(ds: xr.Dataset, path: Path) -> None:
    """ds to a NetCDF3 (64-bit offset) file through xarray's scipy store: the encoding of
    ``Dataset.to_netcdf(path, engine="scipy")``, the same bytes, without its per-call Dask
    scheduler detection (:func:`write_lock`)."""
    from xarray.backends import ScipyDataStore

    for name in ds.variables:
        if not isinstance(name, str) or not name:
            raise ValueError(f"Invalid name {name!r} for a NetCDF variable: a non-empty "
                             f"string is required")
    store = ScipyDataStore(os.fspath(path), mode="w", format="NETCDF3_64BIT",
                           lock=write_lock())
    try:
        ds.dump_to_store(store)
    finally:
        store.close()


def save_dataset(ds: xr.Dataset, path: str | Path, *, input_key: str | None = None) -> Path:
    """Write ds to a NetCDF file at path (folders created), atomically, with its checksum.

    Attributes are encoded (see the module), boolean variables stored as int8 with
    ``thrustdyn_dtype = "bool"``; the file is written to a temporary file and renamed (atomic).

    Parameters
    ----------
    ds : xarray.Dataset
        The data.
    path : str or Path
        The file.
    input_key : str, optional
        Key of the inputs the data answer, stored as the ``input_key`` attribute (checked by
        :func:`load_verified`).

    Returns
    -------
    Path
        The path written.
    """
    import numpy as np
    import xarray as xr

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    attrs = dict(ds.attrs)
    attrs[CHECKSUM_ATTR] = data_checksum(ds)
    if input_key is not None:
        attrs[KEY_ATTR] = str(input_key)
    encoded = ds.copy()  # shallow: new Variable objects over the same arrays
    encoded.attrs = {k: _encode_attr(v) for k, v in attrs.items()}
    flags = {}
    for name, var in encoded.variables.items():
        var.attrs = {k: _encode_attr(v) for k, v in var.attrs.items()}
        if var.dtype == bool:
            if isinstance(var, xr.IndexVariable):
                flags[name] = var
            else:
                var.data = var.data.astype(np.int8)
                var.attrs["thrustdyn_dtype"] = "bool"
    for name, var in flags.items():  # a boolean dimension coordinate: replaced as a whole
        encoded[name] = encoded[name].astype(np.int8)
        encoded[name].attrs = {**var.attrs, "thrustdyn_dtype": "bool"}
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")  # one per process: racing writers
    try:
        _write_netcdf3(encoded, tmp)
        tmp.replace(path)  # atomic: an interrupted write never leaves a half file under the name
    finally:
        tmp.unlink(missing_ok=True)
    return path


def load_dataset(path: str | Path, *, indexes: bool = True) -> xr.Dataset:
    """Read a NetCDF file written by save_dataset, restoring encoded attributes and booleans.

    Parameters
    ----------
    path : str or Path
        The file.
    indexes : bool
        Build the dimension coordinates' pandas indexes (needed by ``sel``); False reads the
        same variables and values without them, which spares a small file's read most of its
        cost (the first index built imports pandas' index machinery and Dask's collection
        check).

    Returns
    -------
    xarray.Dataset
        The dataset, loaded in memory (the file is closed): boolean variables restored,
        JSON-encoded attributes (dicts, lists of strings) decoded; boolean attributes stay
        int and None attributes the string "none".
    """
    import xarray as xr

    with xr.open_dataset(Path(path), engine="scipy", create_default_indexes=indexes) as ds:
        ds = ds.load()
    for name in list(ds.variables):
        if ds[name].attrs.get("thrustdyn_dtype") == "bool":
            attrs = {k: v for k, v in ds[name].attrs.items() if k != "thrustdyn_dtype"}
            ds[name] = ds[name].astype(bool)
            ds[name].attrs = attrs
    return _map_attrs(ds, _decode_attr)


def load_verified(path: str | Path, input_key: str | None = None, *,
                  indexes: bool = True) -> xr.Dataset:
    """Read a file written by save_dataset and verify its checksum (and its input key).

    Parameters
    ----------
    path : str or Path
        The file.
    input_key : str, optional
        The key the file must answer (its ``input_key`` attribute); None: not checked.
    indexes : bool
        Build the dimension coordinates' indexes (:func:`load_dataset`).

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    StoredResultError
        When the file cannot be read as NetCDF, has no or a wrong checksum, or answers other
        inputs. (A missing file raises FileNotFoundError.)
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(path)
    try:
        ds = load_dataset(path, indexes=indexes)
    except Exception as error:  # noqa: BLE001 - any failure to parse is a corrupt file
        raise StoredResultError(path, f"not a readable NetCDF file ({type(error).__name__})") \
            from None
    stored = ds.attrs.get(CHECKSUM_ATTR)
    if stored is None:
        raise StoredResultError(path, "has no data checksum (written by another program or "
                                      "an older thrustdyn)")
    if data_checksum(ds) != stored:
        raise StoredResultError(path, "its data fail their checksum (changed or corrupted)")
    if input_key is not None and ds.attrs.get(KEY_ATTR) != str(input_key):
        raise StoredResultError(path, "answers other inputs (input key differs)")
    return ds


def set_aside(path: str | Path) -> Path | None:
    """Rename a file that failed verification to ``<name>.bad`` (kept for inspection).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    Path or None
        The new name; None when the file could not be renamed (then it is removed if possible).
    """
    path = Path(path)
    bad = path.with_name(path.name + ".bad")
    try:
        path.replace(bad)
        return bad
    except OSError:
        try:
            path.unlink()
        except OSError:
            pass
        return None
