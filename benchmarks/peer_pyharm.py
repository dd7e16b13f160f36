"""The pyHarm side of bench_hb's peer comparison (issue 25, item 1), run by the interpreter
that has pyHarm (the ``bench`` extra, pyharm-os; bench_hb starts it as a subprocess, so the
peer may live in a venv of its own: THRUSTDYN_PEER_PYTHON).

The Duffing oscillator of tests/support/hb_systems.py (m = 1, c = 0.05, k = 1, γ = 0.1,
P = 0.18, forcing P·sin Ωt), H = 7, 64 time samples, Ω from 0.5 to 1.6 rad/s, pyHarm's own
continuation (tangent predictor, arc-length corrector, scipy root). pyHarm has no Floquet
stability: its cost per point is that of the continuation alone.

Usage: ``python peer_pyharm.py duffing DS_MAX`` prints one JSON line: the CPU seconds
(time.process_time) of one timed run after an untimed warm-up (numba compilation), the
number of points, and the points (coefficients in the order 1, cos τ, sin τ, cos 2τ, …, then
Ω) for bench_hb's residual check.
"""

from __future__ import annotations

import json
import logging
import sys
import time
import warnings


def duffing_input(ds_max: float) -> dict:
    """pyHarm's input dictionary of the benchmark's Duffing oscillator."""
    one = {"connect": {"sub": [0]}, "dirs": [0]}
    return {
        "system": {"type": "Base", "nh": 7, "nti": 64},
        "substructures": {"sub": {"type": "onlydofs", "nnodes": 1, "ndofs": 1,
                                  "matching": [0]}},
        "connectors": {
            "mass": {"type": "GOElement", "dto": 2, "xo": 1, "k": 1.0, **one},
            "spring": {"type": "LinearSpring", "k": 1.0, **one},
            "damper": {"type": "LinearDamper", "k": 0.05, **one},
            "cubic": {"type": "CubicSpring", "k": 0.1, **one},
            "force": {"type": "SinusForcing", "amp": 0.18, **one},
        },
        "analysis": {"frf": {"study": "frf", "puls_inf": 0.5, "puls_sup": 1.6,
                             "ds_max": ds_max, "ds_min": 1e-6, "ds0": min(0.05, ds_max),
                             "verbose": False}},
        "export": {"status": False},
        "plugin": [],
    }


def main() -> None:
    warnings.simplefilter("ignore")
    logging.disable(logging.CRITICAL)
    import pyHarm

    which, ds_max = sys.argv[1], float(sys.argv[2])
    if which != "duffing":
        raise SystemExit(f"unknown system {which!r}")
    pyHarm.Maestro(duffing_input(ds_max)).operate()  # warm-up: numba compiles
    t0 = time.process_time()
    maestro = pyHarm.Maestro(duffing_input(ds_max))
    maestro.operate()
    cpu = time.process_time() - t0
    points = [[float(v) for v in s.x] for s in maestro.nls["frf"].SolList if s.flag_accepted]
    print(json.dumps({"cpu_s": cpu, "n_points": len(points), "points": points,
                      "version": getattr(pyHarm, "__version__", "?")}))


if __name__ == "__main__":
    main()
