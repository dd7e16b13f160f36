"""studies/execution.py: the modules a forked worker inherits (``warm_imports``)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src"

PROBE = r'''
import json, sys, tomllib
from thrustdyn.studies.execution import StudyPoint, warm_imports
from thrustdyn.studies.study_file import parse_study

study = parse_study(tomllib.loads(sys.argv[1]), "warm-probe")
warm_imports(datasets=False)
before = set(sys.modules)
point = StudyPoint(study.spec.settings.model_dump(), list(study.spec.outputs), sys.argv[2],
                   cases=study.cases, node_grids=study.node_grids)
record = point({"index": 0, "key": study.keys[0], "inputs": study.inputs[0]}, {})
print(json.dumps({"new": sorted(m for m in set(sys.modules) - before
                                if m.startswith("thrustdyn")),
                  "outputs": sorted(record["outputs"]),
                  "heavy": sorted(m for m in ("xarray", "pandas", "matplotlib", "dask")
                                  if m in sys.modules)}))
'''

STUDY = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz", "crest_amplitude_um"]
[grid]
"bearings.clearance_um" = [500.0]
[settings]
n_positions = 5
'''


def test_a_point_imports_no_module_the_warm_imports_left_out(tmp_path):
    """After ``warm_imports(datasets=False)`` (a study's) a study point (bearing curves from
    pad solves, the axial model, its harmonic balance, the design checks) imports no
    thrustdyn module: a forked worker inherits every one instead of importing it in its first
    task, each worker again; and neither they nor the point import xarray, pandas, matplotlib
    or Dask, so the study's client imports those while its first tasks run."""
    env = dict(os.environ, PYTHONPATH=str(SRC), MPLBACKEND="Agg",
               THRUSTDYN_CACHE_DIR=str(tmp_path / "cache"))
    done = subprocess.run([sys.executable, "-c", PROBE, STUDY, str(tmp_path / "cache")],
                          env=env, check=True, capture_output=True, text=True)
    found = json.loads(done.stdout.strip().splitlines()[-1])
    assert found["outputs"] == ["crest_amplitude_um", "natural_frequency_Hz"]
    assert found["new"] == []
    assert found["heavy"] == []


FREEZE_PROBE = r'''
import gc, json, sys
gc.disable()  # as the command's imports: nothing collected (or frozen) before
before = gc.get_freeze_count()
import thrustdyn.studies.results  # noqa: F401
from thrustdyn.studies.execution import warm_imports
gc.enable()
warm_imports()
tracked = len(gc.get_objects())
print(json.dumps({"before": before, "frozen": gc.get_freeze_count(), "tracked": tracked}))
'''


def test_the_warm_imports_are_frozen_out_of_later_collections():
    """After ``warm_imports`` every object alive (the imported modules' hundreds of thousands)
    is in the collector's permanent generation: a later full collection, here or in a forked
    worker, walks only what the run allocates since (a few tracked objects here)."""
    env = dict(os.environ, PYTHONPATH=str(SRC), MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, "-c", FREEZE_PROBE], env=env, check=True,
                          capture_output=True, text=True)
    found = json.loads(done.stdout.strip().splitlines()[-1])
    assert found["before"] == 0 and found["frozen"] > 100_000
    assert found["tracked"] < found["frozen"] / 100


STUDY_PROBE = r'''
import json, sys, tomllib
from thrustdyn.studies.results import run_study
from thrustdyn.studies.study_file import parse_study

study = parse_study(tomllib.loads(sys.argv[1]), "dask-probe")
result = run_study(study, sys.argv[2], workers=1, cache_dir=sys.argv[3])
print(json.dumps({"dask.array": "dask.array" in sys.modules,
                  "netcdf": result["netcdf"] is not None,
                  "outputs": sorted(result["ranges"])}))
'''


def test_a_study_s_dataset_imports_no_dask_array(tmp_path):
    """A study's Dataset holds no Dask array: building and writing it (study.nc) defers
    xarray's Dask-array check (``netcdf.defer_dask_probe``, as the main job does), so a study
    imports no ``dask.array`` where Dask is installed (0.3 s of CPU)."""
    pytest.importorskip("dask.array")
    env = dict(os.environ, PYTHONPATH=str(SRC), MPLBACKEND="Agg",
               THRUSTDYN_CACHE_DIR=str(tmp_path / "cache"))
    done = subprocess.run([sys.executable, "-c", STUDY_PROBE, STUDY, str(tmp_path / "out"),
                           str(tmp_path / "cache")],
                          env=env, check=True, capture_output=True, text=True)
    found = json.loads(done.stdout.strip().splitlines()[-1])
    assert found == {"dask.array": False, "netcdf": True,
                     "outputs": ["crest_amplitude_um", "natural_frequency_Hz"]}
