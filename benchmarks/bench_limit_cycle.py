"""Benchmark of the self-excitation solvers (issue 22): a 100-point limit-cycle branch with
Floquet stability, from the Hopf point of a two-mass system (n = 2, H = 9, the Magnus
monodromy) and along van der Pol's μ (n = 1, H = 40, Hill's method), plus the Hopf scan; and
on the real model (``--real``): the nonlinear collar + pads of bearing #2 (600 µm, 1500 l/min,
2 kN, 33 DOFs: the collar and 16 pads' pitch and roll; film tables built once, their CPU
reported apart) along the pivot tilt damping from its Hopf point, 100 points, H = 3, Hill
stability.

Prints CPU seconds of this process (time.process_time) beside the wall-clock seconds and the
load average before and after (the machine is shared: CPU is the figure to compare). Run with
OPENBLAS_NUM_THREADS=1 for the single-core figure. Issue 22's budget: 30 s for a 100-point
branch with stability on 2 cores.
"""

from __future__ import annotations

import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))


def _timed(fn):
    """(result, CPU s, wall s) of one call."""
    c0, w0 = time.process_time(), time.perf_counter()
    out = fn()
    return out, time.process_time() - c0, time.perf_counter() - w0


def main() -> None:
    from support.self_excited import TwoMassSelfExcited, van_der_pol
    from thrustdyn.solvers.hopf import hopf_points
    from thrustdyn.solvers.limit_cycle import limit_cycle_branch

    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    rows = []
    def system_at(p):  # quintic damping ζ = 0.5: the subcritical branch folds and restabilises
        return TwoMassSelfExcited(p, zeta=0.5)

    scan, cpu, wall = _timed(lambda: hopf_points(system_at, (0.0, 1.0), n_steps=40))
    (h,) = scan.points
    rows.append(("Hopf scan, two masses, 41 static points + location + l1", cpu, wall,
                 f"p_c = {h.value:.9f}, {h.frequency_Hz:.6f} Hz, {h.criticality}"))

    def two_mass():
        return limit_cycle_branch(system_at, (0.0, 1.0), h, harmonics=9,
                                  amplitude_scale_m=0.1, start_amplitude_m=1e-2, ds=0.05,
                                  ds_max=0.05, max_points=100)

    br, cpu, wall = _timed(two_mass)
    rows.append((f"branch, two masses, H = 9, {br.n_points} points, {br.stability_method}",
                 cpu, wall, f"{br.stable.sum()} stable, folds at "
                 + ", ".join(f"{f.value:.5f}" for f in br.folds)
                 + f", max |trivial rho - 1| {br.trivial_multiplier_error.max():.1e}"))

    def vdp():
        C = np.zeros((81, 1))
        C[1, 0] = 2.0
        return limit_cycle_branch(van_der_pol, (0.1, 10.0), (0.1, 1.0, C), harmonics=40,
                                  ds=0.01, ds_max=0.011, max_points=100)

    br, cpu, wall = _timed(vdp)
    rows.append((f"branch, van der Pol, H = 40, {br.n_points} points, {br.stability_method}",
                 cpu, wall, f"mu up to {br.value[-1]:.3f}, T = {br.period_s[-1]:.4f}"))
    if "--real" in sys.argv:
        rows += real_model()
    print(f"host {platform.node()}, {os.cpu_count()} CPUs")
    print(f"{'case':<62} {'CPU s':>7} {'wall s':>7}  result")
    for name, cpu, wall, note in rows:
        print(f"{name:<62} {cpu:7.2f} {wall:7.2f}  {note}")
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


def real_model() -> list[tuple]:
    """Rows of the collar + pads model: tables and Hopf point, then the 100-point branch."""
    from thrustdyn.solvers.hopf import hopf_points
    from thrustdyn.solvers.limit_cycle import limit_cycle_branch
    from thrustdyn.studies.self_excited import (
        AMPLITUDE_SCALE_M, START_AMPLITUDE_M, BaseInputs, system_factory,
    )

    rows = []
    parameter = "pivot-damping-N-m-s-rad"
    system_at, cpu, wall = _timed(lambda: system_factory(BaseInputs(flow_l_min=1500.0),
                                                         parameter))
    rows.append(("collar + pads: static state and film tables (2 x 441 pad solves)", cpu,
                 wall, f"{system_at(0.0).n_dof} DOFs"))
    scan, cpu, wall = _timed(lambda: hopf_points(system_at, (0.0, 8.0), parameter=parameter,
                                                 n_steps=8, tol=1e-5))
    (h,) = scan.points
    rows.append(("collar + pads: Hopf scan, 9 static points + location + l1", cpu, wall,
                 f"c_t = {h.value:.5f} N m s/rad, {h.frequency_Hz:.3f} Hz, {h.criticality}"))
    br, cpu, wall = _timed(lambda: limit_cycle_branch(
        system_at, (0.0, 8.0), h, harmonics=3, max_points=100, phase_dof=0,
        start_amplitude_m=START_AMPLITUDE_M, amplitude_scale_m=AMPLITUDE_SCALE_M, ds=0.5,
        ds_max=4.0))
    rows.append((f"collar + pads: branch, H = 3, {br.n_points} points, {br.stability_method}",
                 cpu, wall, f"{br.stable.sum()} stable, folds at "
                 + ", ".join(f"{f.value:.5f}" for f in br.folds)
                 + f", max |trivial rho - 1| {br.trivial_multiplier_error.max():.1e}"))
    return rows


def run() -> list[dict]:
    """Rows for benchmarks/run.py: issue 22's item 7 judged on the real model (the tables, the
    Hopf scan and the 100-point branch with Floquet stability, CPU of this process: one core
    of the two), with the branch alone beside it."""
    rows = real_model()
    (_, c_tables, _, n), (_, c_scan, _, h), (name, c_branch, _, note) = rows
    total = c_tables + c_scan + c_branch
    return [
        {"name": "collar + pads (bearing #2, 600 um, 1500 l/min, 2 kN): 100-point limit-cycle "
                 "branch with Floquet stability, tables and Hopf scan included",
         "value": total, "unit": "s CPU", "target": "<= 30", "cpu_s": total,
         "note": f"issue 22 item 7; tables {c_tables:.1f} s ({n}), Hopf scan {c_scan:.1f} s "
                 f"({h}), {name} {c_branch:.1f} s: {note}"},
        {"name": "collar + pads: the 100-point branch with stability alone", "value": c_branch,
         "unit": "s CPU", "target": "", "cpu_s": c_branch, "note": name},
    ]


if __name__ == "__main__":
    main()
