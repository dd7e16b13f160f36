"""Benchmarks of the non-smooth solvers (issue 21).

1. Harmonic balance with stability, per point, on a piecewise (dead-band-like) law against a
   smooth law at equal H and AFT samples: the frequency response (solvers.continuation, the
   frf path: continuation, corner crossing, Hill stability) of the unilateral spring
   m x'' + c x' + k x + k_c (x − g)₊ = P sin Ωt (a kink: the contact starts at x = g) and of a
   Duffing oscillator, both 1 DOF, H = 16, N = 16·H, over the same relative range. Target
   (issue 21): at most 2× the smooth law's CPU per point.
2. Event-located time integration (solvers.event_integration) against harmonic balance
   (solve_hb_adaptive, tail tolerance 1e-8) on the same stable period-1 orbit of the unilateral
   spring: CPU of each and their agreement (largest difference over the last period, relative
   to the amplitude).

3. Why the piecewise law cost more per point (profiled on CPU, 2026-12-24): the automatic
   stability choice ended at Hill's method (eigenvalues of 66 × 66 Hill matrices, ~40 % of a
   point) because a kink inside a Magnus step lowers it to second order and its step-doubling
   error missed STABILITY_ACCURACY. The unilateral spring now declares its kink
   (``force_kinks``); the Magnus steps are split at each orbit's crossings of it
   (solvers.stability.kink_split_edges), keep their sixth order (the exact piecewise monodromy
   to ~1e-14, tests/solvers/test_kink_split_magnus.py) and the choice takes them. The row
   "points sent to the eigenvector selection" is Hill's selection share, kept for comparison
   (Hill's method is no longer the one taken on this law).

CPU seconds of this process (time.process_time), the host and the load average are printed; the
machine is shared, CPU is the figure to compare.
"""

from __future__ import annotations

import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

H = 16


def _cpu(fn):
    c0 = time.process_time()
    out = fn()
    return out, time.process_time() - c0


def eigenvector_selection_share(system, response) -> float:
    """Share of a response's points whose Hill exponents the eigenvalue-only selection does
    not accept (they go to the eigenvector selection, solvers.stability)."""
    from thrustdyn.solvers.fourier import FourierBasis
    from thrustdyn.solvers.harmonic_balance import HarmonicBalance
    from thrustdyn.solvers.stability import _imag_selection_rejected, hill_matrices

    hb = HarmonicBalance(system, FourierBasis(H, 16 * H))
    points = np.column_stack([response.coefficients_m.reshape(response.n_points, -1),
                              response.omega_rad_s])
    lam = np.linalg.eigvals(hill_matrices(hb, points))
    n = system.n_dof
    sel = np.take_along_axis(lam, np.argsort(np.abs(lam.imag), axis=1, kind="stable")[:, :2 * n],
                             axis=1)
    return float(np.mean(_imag_selection_rejected(lam, sel, points[:, -1])))


def hb_per_point():
    from support.hb_systems import Duffing
    from support.piecewise_linear import UnilateralSpring1DOF
    from thrustdyn.solvers.continuation import frequency_response

    rows = {}
    for name, system, band in (("piecewise (unilateral spring, kink)", UnilateralSpring1DOF(),
                                (0.6, 1.6)),
                               ("smooth (Duffing)", Duffing(), (0.6, 1.6))):
        r, cpu = _cpu(lambda: frequency_response(system, band, harmonics=H, n_samples=16 * H,
                                                 ds_max=0.05))
        rows[name] = (cpu / r.n_points, r.n_points, cpu, r.success,
                      eigenvector_selection_share(system, r))
    return rows


def time_integration_vs_hb():
    from support.piecewise_linear import UnilateralSpring1DOF
    from thrustdyn.solvers.adaptive_harmonics import solve_hb_adaptive
    from thrustdyn.solvers.event_integration import integrate_with_events

    s = UnilateralSpring1DOF()  # Ω = 1 rad/s: an orbit in contact (tests/solvers)
    W = 1.0
    hb, cpu_hb = _cpu(lambda: solve_hb_adaptive(s, W, tail_tol=1e-8, harmonics_max=80))
    T = 2 * np.pi / W
    periods = 150
    t = (periods - 1) * T + np.linspace(0.0, T, 65)
    ti, cpu_ti = _cpu(lambda: integrate_with_events(s, (0.0, periods * T), [0.0], [0.0],
                                                    s.band_edges, W, t_eval_s=t, rtol=1e-10,
                                                    atol=1e-12))
    x_hb = hb.evaluate(t)[0]
    amplitude = np.ptp(x_hb) / 2
    diff = float(np.max(np.abs(ti.x_m[0] - x_hb)) / amplitude)
    return cpu_hb, cpu_ti, diff, hb.solution.harmonics, periods


def run():
    """Rows for benchmarks/run.py."""
    rows = []
    pp = hb_per_point()
    (pw, n_pw, cpu_pw, ok_pw, share_pw), (sm, n_sm, cpu_sm, ok_sm, share_sm) = pp.values()
    rows.append({"name": f"HB + stability per point, piecewise law, H = {H}", "value": pw,
                 "unit": "s/point", "target": "", "cpu_s": cpu_pw,
                 "note": f"{n_pw} points, success {ok_pw}"})
    rows.append({"name": f"HB + stability per point, smooth law, H = {H}", "value": sm,
                 "unit": "s/point", "target": "", "cpu_s": cpu_sm,
                 "note": f"{n_sm} points, success {ok_sm}"})
    rows.append({"name": "per-point CPU ratio piecewise / smooth", "value": pw / sm,
                 "unit": "-", "target": "<= 2", "cpu_s": cpu_pw + cpu_sm, "note": ""})
    rows.append({"name": "points sent to the eigenvector selection, piecewise", "value": share_pw,
                 "unit": "share", "target": "", "cpu_s": 0.0,
                 "note": f"smooth law: {share_sm:.2f} (docstring, item 3)"})
    cpu_hb, cpu_ti, diff, H_hb, periods = time_integration_vs_hb()
    rows.append({"name": "event time integration / adaptive HB, same orbit", "value": cpu_ti / cpu_hb,
                 "unit": "CPU ratio", "target": "", "cpu_s": cpu_ti + cpu_hb,
                 "note": f"HB H = {H_hb} {cpu_hb:.3g} s, TI {periods} periods {cpu_ti:.3g} s, "
                         f"max difference {diff:.2e} of the amplitude"})
    return rows


def main() -> None:
    print(f"host {platform.node()} ({platform.machine()}, {os.cpu_count()} cores), "
          f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    for r in run():
        print(f"{r['name']:<58} {r['value']:10.4g} {r['unit']:<10} target {r['target'] or '-':<5} "
              f"CPU {r['cpu_s']:.3g} s  {r['note']}")
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
