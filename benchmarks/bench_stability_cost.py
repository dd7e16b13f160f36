"""The cost model of the automatic Floquet-method choice (issue 25, item 2), measured again.

solvers/stability.py orders the applicable methods (Hill, Magnus, condensed) by the CPU its
STABILITY_COST_MODEL predicts for a batch, T = F + p·P(n, H, c). This module measures that
CPU (one BLAS thread, best of 2-3 batches of p = 1 and p = 16 equal points) on the public
AxialChain (1-40 DOF, H = 5 and 7, the film's two nodes declared nonlinear) and on the Duffing
oscillator (H = 5, 7), refits the coefficients by non-negative least squares on the relative
error (the fit the model's constants come from: benchmarks/data/stability_cost_measurements.json
holds the measurements they were fitted to), and reports per method how far the model's
predictions are from this run's measurements.

Run: OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_stability_cost.py [--json out.json]
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))


def _timed(fn) -> float:
    t0 = time.process_time()
    fn()
    return time.process_time() - t0


def measure(cases=None) -> list[dict]:
    """CPU seconds of each applicable method for p = 1 and p = 16 points, per case."""
    from bench_coupled import _public_chain
    from support.hb_systems import Duffing

    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, solve_hb
    from thrustdyn.solvers.stability import floquet_multipliers_batch
    from thrustdyn.solvers.system import nonlinear_dofs

    cases = cases or ([("chain", n, H) for H in (5, 7) for n in (1, 2, 5, 10, 20, 40)]
                      + [("duffing", 1, 7), ("duffing", 1, 5)])
    rows = []
    for family, n, H in cases:
        system, w = (_public_chain(n), 2 * math.pi * 120.0) if family == "chain" else (Duffing(), 1.2)
        sol = solve_hb(system, w, harmonics=H)
        hb = HarmonicBalance(system, FourierBasis(H, sol.n_samples))
        c = nonlinear_dofs(system)
        n_c = 0 if c is None else int(c.size)
        methods = ["hill", "magnus"] + (["condensed"] if 0 < n_c < n else [])
        for method in methods:
            if method == "hill" and n >= 20 and H == 7:
                continue  # seconds per point: not a candidate there
            floquet_multipliers_batch(hb, np.r_[sol.q, w][None], method)  # set-up
            t = {}
            for p in (1, 16):
                if method == "hill" and n >= 20 and p == 16:
                    continue
                pts = np.repeat(np.r_[sol.q, w][None], p, axis=0)
                t[p] = min(_timed(lambda: floquet_multipliers_batch(hb, pts, method))
                           for _ in range(3 if p == 1 else 2))
            rows.append(dict(fam=family, n=n, H=H, c=n_c, method=method, t1=t[1], t16=t.get(16)))
    return rows


def fit(rows: list[dict]) -> dict:
    """{method: (F, coefficients)} by non-negative least squares on the relative error."""
    from scipy.optimize import nnls

    from thrustdyn.solvers.stability import _cost_terms

    out = {}
    for method in ("hill", "magnus", "condensed"):
        A = []
        for r in rows:
            if r["method"] != method:
                continue
            terms = _cost_terms(method, r["n"], r["H"], r["c"])
            A += [np.r_[1.0, p * terms] / t for p, t in ((1, r["t1"]), (16, r["t16"])) if t]
        x, _ = nnls(np.array(A), np.ones(len(A)))
        out[method] = (float(x[0]), tuple(float(v) for v in x[1:]))
    return out


def run() -> list[dict]:
    from thrustdyn.solvers.stability import STABILITY_COST_MODEL, stability_cost_s

    load = os.getloadavg()[0]
    rows = measure()
    refit = fit(rows)
    out = []
    for method in ("hill", "magnus", "condensed"):
        ratios = [stability_cost_s(method, r["n"], r["H"], r["c"], p) / t for r in rows
                  if r["method"] == method for p, t in ((1, r["t1"]), (16, r["t16"])) if t]
        worst = max(max(ratios), 1.0 / min(ratios))
        out.append(dict(name=f"stability cost model, {method}: largest factor between predicted "
                             "and measured CPU", value=float(worst), unit="x", target="(reported)",
                        note=f"{len(ratios)} batches; model {STABILITY_COST_MODEL[method]}, "
                             f"this run's refit {tuple(round(v, 12) for v in (refit[method][0], *refit[method][1]))}"
                             f"; load {load:.2f} before"))
    return out


if __name__ == "__main__":
    data = measure()
    if "--json" in sys.argv:
        Path(sys.argv[sys.argv.index("--json") + 1]).write_text(json.dumps(data, indent=1))
    print(fit(data))
