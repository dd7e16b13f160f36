"""Resumable sweeps: an interrupted study resumes without recomputing finished points."""

import numpy as np
import pytest
import xarray as xr

from thrustdyn.errors import InputError
from thrustdyn.studies.sweep import point_key, run_sweep

CALLS = []


def square(a: float) -> xr.Dataset:
    CALLS.append(a)
    if a == 3.0 and len(CALLS) < 10 and "fail" in CALLS:
        raise RuntimeError("interrupted")
    return xr.Dataset({"y": ((), a * a, {"units": "m2"})}, attrs={"a": a})


def test_point_key_depends_on_inputs():
    assert point_key({"a": 1}) == point_key({"a": 1})
    assert point_key({"a": 1}) != point_key({"a": 2})
    assert point_key({"a": 1}, {"cl": 1}) != point_key({"a": 1}, {"cl": 2})


def test_sweep_resumes_after_interruption(tmp_path):
    CALLS.clear()
    CALLS.append("fail")
    with pytest.raises(RuntimeError):
        run_sweep(square, [{"a": 1.0}, {"a": 2.0}, {"a": 3.0}], tmp_path, progress=False)
    CALLS.clear()
    result = run_sweep(square, [{"a": 1.0}, {"a": 2.0}, {"a": 3.0}], tmp_path, progress=False)
    assert CALLS == [3.0]  # only the unfinished point is computed again
    assert (result.computed, result.reused) == (1, 2)
    np.testing.assert_allclose([float(d["y"]) for d in result.datasets], [1.0, 4.0, 9.0])


def test_sweep_in_processes(tmp_path):
    result = run_sweep(square, [{"a": float(a)} for a in range(4)], tmp_path, workers=2,
                       progress=False)
    np.testing.assert_allclose([float(d["y"]) for d in result.datasets], [0, 1, 4, 9])


def test_empty_sweep_is_an_error(tmp_path):
    with pytest.raises(InputError, match="points"):
        run_sweep(square, [], tmp_path)


def test_sweep_on_a_given_executor(tmp_path):
    """Any concurrent.futures-style executor runs the points (a dask.distributed Client's
    get_executor() is one, for studies that outgrow one machine); results keep point order."""
    from concurrent.futures import ThreadPoolExecutor

    CALLS.clear()
    with ThreadPoolExecutor(max_workers=3) as pool:
        result = run_sweep(square, [{"a": float(a)} for a in range(6)], tmp_path,
                           executor=pool, progress=False)
    assert sorted(CALLS) == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]  # each point once, in this process
    np.testing.assert_allclose([float(d["y"]) for d in result.datasets], [0, 1, 4, 9, 16, 25])
