"""Benchmark of the sensitivity maps: the cost of one map point (one parameter value).

A map point is a whole frequency response over the paper's band (60-270 Hz) by harmonic
balance with continuation through the folds and Hill stability (H = 7), put on the map grid.
- rig-like analytic law: two inverse-square bearings (centred stiffness 5e7 N/m, 260 µm) on
  the 213 kg shaft, loader at 2 kN, A0 = 700 N;
- real curves: bearing #2 (decamillo-2) at 600 µm, 14000 rpm, 55 °C, THD pad solver with the
  default grid, 41 positions: first the curves themselves (cold cache, in a temporary folder),
  then one map point with the curves cached (what a repeated or resumed study pays).
Target: a map point with cached curves within a few seconds, so an 11-value waterfall takes
well under a minute on one core.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))  # test support laws

BAND = (2 * np.pi * 60.0, 2 * np.pi * 270.0)


def _analytic_rig(load_kN):
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.models.axial.one_mass import OneMassAxialModel

    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 7.3e3)
    return OneMassAxialModel(213.0, (law, law), static_load_N=load_kN * 1e3, excitation_N=700.0)


def _timed(fn, repeat=1):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def run() -> list[dict]:
    from thrustdyn.case import load_case
    from thrustdyn.studies.waterfall import sensitivity_map
    from thrustdyn.studies.waterfall_case import sweep_sensitivity_map

    rows = []
    t, m = _timed(lambda: sensitivity_map(_analytic_rig, "static_load_kN", [2.0], "kN", BAND,
                                          harmonics=7), repeat=3)
    rows.append({"name": "map point, rig-like analytic law (H=7, 60-270 Hz)", "value": t,
                 "unit": "s", "target": "< 1",
                 "note": f"{m.responses[0].sizes['point']} branch points"})
    case = load_case("decamillo-rig")
    with tempfile.TemporaryDirectory() as cache:
        kw = dict(n_positions=41, cache_dir=cache, harmonics=7, workers=1)
        t_cold, m = _timed(lambda: sweep_sensitivity_map(case, "clearance", [600.0], **kw))
        t_warm, m = _timed(lambda: sweep_sensitivity_map(case, "clearance", [600.0], **kw),
                           repeat=2)
    rows.append({"name": "map point, real curves, cold cache (curves + response)",
                 "value": t_cold, "unit": "s", "target": "-",
                 "note": "decamillo-2, 600 µm, 14000 rpm, 55 °C, THD, 41 positions, 1 process"})
    rows.append({"name": "map point, real curves, cached curves", "value": t_warm, "unit": "s",
                 "target": "< 5",
                 "note": f"{m.responses[0].sizes['point']} branch points; f_n = "
                         f"{m.natural_frequency_Hz[0]:.1f} Hz"})
    return rows


if __name__ == "__main__":
    for row in run():
        print(f"{row['name']}: {row['value']:.3g} {row['unit']} (target {row['target']}) "
              f"{row['note']}")
