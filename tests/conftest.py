"""Test configuration: figures off-screen; one BLAS thread (the matrices are small, so threads
only contend on a 2-core CI machine); slow studies are behind the `slow` marker.

The tests mirror the package's folders (tests/pad/ for thrustdyn.pad, ...); shared helpers live
in the one support package tests/support/, importable because tests/ is put on sys.path here.
"""

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

os.environ.setdefault("MPLBACKEND", "Agg")
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
