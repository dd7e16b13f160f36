"""Datasets to and from NetCDF files (NetCDF3 through scipy: no HDF5 dependency).

NetCDF attributes hold only numbers and strings, so attributes that are booleans, None, dicts or
lists of strings are encoded on write (bool -> int, None -> "none", dict -> JSON string).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr


def _encode_attr(value):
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
    for name in list(ds.variables):
        ds[name].attrs = {k: fn(v) for k, v in ds[name].attrs.items()}
    return ds


def save_dataset(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ds to a NetCDF file at path (folders created); returns the path.

    Attributes are encoded (see the module), boolean variables stored as int8 with
    ``thrustdyn_dtype = "bool"``; the file is written to ``<path>.tmp`` and renamed (atomic).

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    path : str or Path
        Target file.

    Returns
    -------
    Path
        The written file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    encoded = _map_attrs(ds, _encode_attr)
    for name in list(encoded.variables):
        if encoded[name].dtype == bool:
            encoded[name] = encoded[name].astype(np.int8)
            encoded[name].attrs["thrustdyn_dtype"] = "bool"
    tmp = path.with_suffix(path.suffix + ".tmp")
    encoded.to_netcdf(tmp, engine="scipy")
    tmp.replace(path)  # atomic: an interrupted write never leaves a half file under the name
    return path


def load_dataset(path: str | Path) -> xr.Dataset:
    """Read a NetCDF file written by save_dataset, restoring encoded attributes and booleans.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    xarray.Dataset
        The dataset, loaded in memory (the file is closed): boolean variables restored,
        JSON-encoded attributes (dicts, lists of strings) decoded; boolean attributes stay
        int and None attributes the string "none".
    """
    with xr.open_dataset(Path(path), engine="scipy") as ds:
        ds = ds.load()
    for name in list(ds.variables):
        if ds[name].attrs.get("thrustdyn_dtype") == "bool":
            attrs = {k: v for k, v in ds[name].attrs.items() if k != "thrustdyn_dtype"}
            ds[name] = ds[name].astype(bool)
            ds[name].attrs = attrs
    return _map_attrs(ds, _decode_attr)
