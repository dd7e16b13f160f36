"""`thrustdyn study`'s figures drawn by two forked processes (a study on local processes) are
the files, byte for byte, that one process draws; with a figure hook installed (the tests'
readability check) they are drawn in this process, where the hook sees them."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from thrustdyn.cli.study import write_figures
from thrustdyn.plots import save
from thrustdyn.studies.figures_of_merit import OUTPUTS


def _monte_carlo() -> xr.Dataset:
    from thrustdyn.studies.results import _field_attrs

    rng = np.random.default_rng(0)
    n = 30
    cl = rng.uniform(540, 660, n)
    f = 200 - 0.2 * cl + rng.normal(0, 1, n)
    return xr.Dataset(
        {"natural_frequency_Hz": ("sample", f, {
            "units": "Hz", "long_name": OUTPUTS["natural_frequency_Hz"].long_name}),
         "bistable": ("sample", (f > np.median(f)).astype(float),
                      {"units": "1", "long_name": OUTPUTS["bistable"].long_name}),
         "bearings.clearance_um": ("sample", cl, _field_attrs("bearings.clearance_um", "")),
         "error": ("sample", np.array([""] * n)),
         "spearman": (("output", "input"), np.array([[-0.9], [0.4]]))},
        coords={"output": ["natural_frequency_Hz", "bistable"],
                "input": ["bearings.clearance_um"]},
        attrs={"study": "t", "kind": "monte_carlo",
               "outputs": ["natural_frequency_Hz", "bistable"]})


@pytest.mark.any_figure
def test_two_processes_draw_the_same_files(tmp_path):
    ds = _monte_carlo()
    assert not save.SAVE_HOOKS  # no hook: the forked path
    one, two = tmp_path / "one", tmp_path / "two"
    one.mkdir()
    two.mkdir()
    serial = write_figures(ds, one, workers=1)
    forked = write_figures(ds, two, workers=2)
    names = ["hist_natural_frequency_Hz.png", "hist_bistable.png", "sensitivity.png"]
    assert [p.rsplit("/", 1)[1] for p in serial] == names
    assert [p.rsplit("/", 1)[1] for p in forked] == names
    for name in names:
        assert (one / name).read_bytes() == (two / name).read_bytes()


@pytest.mark.any_figure  # this test's own hook, not the readability check
def test_a_figure_hook_sees_every_figure(tmp_path):
    seen = []
    save.SAVE_HOOKS.append(lambda fig, path: seen.append(path.name))
    try:
        written = write_figures(_monte_carlo(), tmp_path, workers=2)
    finally:
        save.SAVE_HOOKS.pop()
    assert seen == [p.rsplit("/", 1)[1] for p in written] and len(seen) == 3


def test_figure_processes_follow_the_runner():
    from thrustdyn.cli.study import figure_processes

    assert figure_processes(None, 2) == 2
    assert figure_processes(None, 1) == 1
    assert figure_processes("local:3", None) == 3  # the closed cluster's cores
    assert figure_processes("tcp://127.0.0.1:8786", 1) is None  # its workers are elsewhere


@pytest.mark.any_figure
def test_a_process_with_threads_draws_here(tmp_path, monkeypatch):
    import threading

    import thrustdyn.bearing.parallel as parallel

    def refuse(*args, **kwargs):
        raise AssertionError("forked a process that runs other threads")

    monkeypatch.setattr(parallel, "parallel_map", refuse)
    stop = threading.Event()
    other = threading.Thread(target=stop.wait, daemon=True)
    other.start()
    try:
        written = write_figures(_monte_carlo(), tmp_path, workers=2)
    finally:
        stop.set()
        other.join()
    assert [p.rsplit("/", 1)[1] for p in written] == [
        "hist_natural_frequency_Hz.png", "hist_bistable.png", "sensitivity.png"]
    # the check can fail: with no other thread (as seen by fork_is_safe; the test process may
    # run others of its own) the figures are forked
    monkeypatch.setattr(threading, "enumerate", lambda: [threading.current_thread()])
    with pytest.raises(AssertionError, match="forked"):
        write_figures(_monte_carlo(), tmp_path, workers=2)


def test_the_figure_shares_balance_their_weights():
    """Longest processing time first: the sensitivity figure (2.5 histograms at 8 outputs x 6
    inputs) and three histograms in one share, five histograms in the other (every other
    figure would put the sensitivity figure with four histograms: 6.5 against 4)."""
    from thrustdyn.cli.study import figure_shares, figure_weight

    names = [f"hist_{k}.png" for k in range(8)] + ["sensitivity.png"]
    ds = xr.Dataset(coords={"output": np.arange(8), "input": np.arange(6)})
    weights = [figure_weight(ds, name) for name in names]
    assert weights == [1.0] * 8 + [2.5]
    shares = figure_shares(names, weights, 2)
    assert sorted(len(s) for s in shares) == [4, 5]
    assert sorted(sum(weights[names.index(x)] for x in s) for s in shares) == [5.0, 5.5]
    assert sorted(x for s in shares for x in s) == sorted(names)
    assert figure_shares(names[:3], [1.0] * 3, 2) == [[names[0], names[2]], [names[1]]]
    assert figure_shares(names, weights, 1) == [names]


def test_dask_is_imported_with_the_study_s_modules_when_asked():
    """``--dask``: Dask's client is imported with the study's modules (the collector paused),
    not when the pool opens; without ``--dask`` it is not imported for it."""
    import subprocess
    import sys

    probe = ("import sys; from thrustdyn.cli import study; study.import_dask_client(); "
             "print('distributed' in sys.modules, 'distributed.deploy.local' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", probe], check=True, capture_output=True,
                          text=True)
    assert done.stdout.split() == ["True", "True"]
