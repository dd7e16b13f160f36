"""Verified stores (issue 12, item 3): every stored file carries the checksum of its data and
the key of its inputs; a file that fails is reported in one line, set aside and recomputed,
never used and never fatal. Faults are injected by hand: flipped bytes, a file of another
key, a valid NetCDF of another layout, text that is no NetCDF, an unwritable cache folder."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import xarray as xr

from thrustdyn.bearing.cache import ResultCache
from thrustdyn.errors import StoreWarning
from thrustdyn.netcdf import (
    StoredResultError,
    data_checksum,
    load_dataset,
    load_verified,
    save_dataset,
)
from thrustdyn.studies.sweep import point_key, run_sweep


def _ds(value=1.0):
    return xr.Dataset({"y": ("i", np.array([value, 2.0, 3.0]), {"units": "m"}),
                       "n": ("i", np.array([1, 2, 3], dtype=np.int64)),
                       "ok": ("i", np.array([True, False, True]))},
                      coords={"i": [0, 1, 2]}, attrs={"note": "x"})


def _flip_last_value(path):
    """Change the stored value of the last variable written (the data block ends the file)."""
    data = bytearray(path.read_bytes())
    data[-3] ^= 0xFF
    path.write_bytes(bytes(data))


def test_round_trip_verifies_and_the_checksum_follows_the_values(tmp_path):
    path = save_dataset(_ds(), tmp_path / "a.nc", input_key="k1")
    ds = load_verified(path, "k1")
    assert ds.attrs["input_key"] == "k1"
    assert data_checksum(ds) == ds.attrs["data_sha256"]
    assert data_checksum(_ds(1.0)) != data_checksum(_ds(1.0 + 1e-15))
    with pytest.raises(StoredResultError, match="other inputs"):
        load_verified(path, "k2")


def test_changed_bytes_fail_the_checksum(tmp_path):
    path = save_dataset(_ds(), tmp_path / "a.nc", input_key="k")
    before = load_dataset(path)
    _flip_last_value(path)
    after = load_dataset(path)  # still a readable NetCDF, with other values
    assert not all(np.array_equal(before[v].values, after[v].values) for v in before.variables)
    with pytest.raises(StoredResultError, match="checksum"):
        load_verified(path, "k")


def test_text_and_foreign_netcdf_are_refused(tmp_path):
    (tmp_path / "t.nc").write_text("not a netcdf file")
    with pytest.raises(StoredResultError, match="not a readable NetCDF"):
        load_verified(tmp_path / "t.nc")
    _ds().to_netcdf(tmp_path / "f.nc", engine="scipy", encoding={"ok": {"dtype": "i1"}})
    with pytest.raises(StoredResultError, match="no data checksum"):
        load_verified(tmp_path / "f.nc")


def _caught(fn):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        value = fn()
    return value, [str(w.message) for w in caught if issubclass(w.category, StoreWarning)]


def test_cache_sets_aside_a_corrupt_entry_and_one_of_another_layout(tmp_path):
    cache = ResultCache(tmp_path)
    cache.put("k", _ds())
    assert cache.get("k") is not None
    _flip_last_value(cache.path("k"))
    hit, found = _caught(lambda: cache.get("k"))
    assert hit is None and len(found) == 1 and "set aside" in found[0] and "k.npz" in found[0]
    assert (tmp_path / "k.npz.bad").is_file() and not cache.path("k").exists()
    # a valid entry of another key copied under this key's name
    cache.put("other", xr.Dataset({"z": ((), 1.0)}))
    cache.path("other").replace(cache.path("k"))
    hit, found = _caught(lambda: cache.get("k"))
    assert hit is None and "other inputs" in found[0]
    # the right key but not the layout the caller reads
    cache.put("k", xr.Dataset({"z": ((), 1.0)}))
    hit, found = _caught(lambda: cache.get("k", variables=("y",)))
    assert hit is None and "lacks the variables" in found[0]


def test_unwritable_cache_is_one_warning_and_the_work_goes_on(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    cache = ResultCache(blocker / "cache")  # below a file: the system refuses the folder
    stored, found = _caught(lambda: (cache.put("a", _ds()), cache.put("b", _ds())))
    assert stored == (None, None) and len(found) == 1 and "going on without the cache" in found[0]
    assert cache.get("a") is None


def square(a: float) -> xr.Dataset:
    return xr.Dataset({"y": ((), a * a)})


def test_sweep_sets_aside_a_corrupt_point_and_recomputes_it(tmp_path):
    points = [{"a": 1.0}, {"a": 2.0}, {"a": 3.0}]
    run_sweep(square, points, tmp_path, progress=False)
    bad = tmp_path / f"{point_key(points[1])}.nc"
    bad.write_bytes(b"CDF\x01garbage")  # looks like NetCDF, is not
    logged = []
    result, found = _caught(lambda: run_sweep(square, points, tmp_path, progress=False,
                                              log=logged.append))
    assert (result.computed, result.reused, result.set_aside) == (1, 2, 1)
    assert [float(d["y"]) for d in result.datasets] == [1.0, 4.0, 9.0]
    assert len(found) == 1 and str(bad) in found[0]
    assert logged == [f"sweep: reused 2 of 3 stored points from {tmp_path} (1 set aside)"]
    # a point file answering another point, copied under this point's name, is not used
    (tmp_path / f"{point_key(points[0])}.nc").replace(bad)
    result, found = _caught(lambda: run_sweep(square, points, tmp_path, progress=False))
    assert float(result.datasets[1]["y"]) == 4.0 and "other inputs" in found[0]


def test_racing_writers_leave_one_whole_file(tmp_path):
    from concurrent.futures import ThreadPoolExecutor

    cache = ResultCache(tmp_path)
    with ThreadPoolExecutor(4) as pool:
        list(pool.map(lambda i: cache.put("k", _ds(1.0)), range(8)))
    assert float(cache.get("k")["y"][0]) == 1.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.npz"]
