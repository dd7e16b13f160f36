"""Test support: a result through NetCDF and back (to_dataset -> save_dataset -> load_dataset ->
from_dataset), and a field-by-field comparison of two results."""

from __future__ import annotations

import dataclasses

import numpy as np

from thrustdyn.netcdf import load_dataset, save_dataset


def round_trip(result, tmp_path, name: str = "result.nc"):
    """result read back from the NetCDF file its to_dataset() is saved to."""
    path = save_dataset(result.to_dataset(), tmp_path / name)
    return type(result).from_dataset(load_dataset(path))


def assert_same_result(a, b, rtol: float = 0.0, where: str = "result"):
    """a and b hold the same values field by field (dataclasses, tuples, arrays, numbers),
    numbers to rtol (0: exactly; NaN equals NaN)."""
    if dataclasses.is_dataclass(a):
        assert type(a) is type(b), f"{where}: {type(a).__name__} vs {type(b).__name__}"
        for f in dataclasses.fields(a):
            assert_same_result(getattr(a, f.name), getattr(b, f.name), rtol, f"{where}.{f.name}")
        return
    if isinstance(a, (tuple, list)):
        assert isinstance(b, (tuple, list)) and len(a) == len(b), f"{where}: {a!r} vs {b!r}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same_result(x, y, rtol, f"{where}[{i}]")
        return
    if a is None or isinstance(a, str):
        assert a == b, f"{where}: {a!r} vs {b!r}"
        return
    x, y = np.asarray(a), np.asarray(b)
    assert x.shape == y.shape, f"{where}: shape {x.shape} vs {y.shape}"
    if x.dtype.kind in "fc" or y.dtype.kind in "fc":
        np.testing.assert_allclose(y, x, rtol=rtol, atol=0, equal_nan=True, err_msg=where)
    else:
        assert np.array_equal(x, y), f"{where}: {x!r} vs {y!r}"
