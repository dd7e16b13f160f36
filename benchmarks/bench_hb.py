"""Benchmark of the dynamics solvers (issue 4): harmonic-balance continuation with and without
Floquet stability on the Duffing curve (H = 7), the cost ratio of a time-integration
stepped-sine frequency response to the HB run, a bearing-type one-mass curve, a fold curve, and
the accuracy figures of the reference checks.

Wall-clock times, best of several runs (the machine is shared). With a multi-threaded OpenBLAS
the stacked eigenvalue solves may spin a second thread: run with OPENBLAS_NUM_THREADS=1 for the
single-core figure.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))


_SPREAD = {}


def _best(fn, repeat=5):
    """(result, best wall time); the median and max of the runs go to _SPREAD[fn]."""
    out, times = None, []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    _SPREAD["last"] = (float(np.median(times)), max(times))
    return out, min(times)


def _spread(n_points):
    med, worst = _SPREAD["last"]
    return f"; best of runs, median {med / n_points * 1e3:.4f}, max {worst / n_points * 1e3:.4f}"


def run() -> list[dict]:
    from scipy.special import ellipk

    from support.hb_systems import Duffing
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.models.axial.one_mass import OneMassAxialModel
    from thrustdyn.solvers.backbone import backbone
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.fold_continuation import fold_curve
    from thrustdyn.solvers.time_integration import stepped_sine

    rows = []
    band = (0.5, 1.6)
    frequency_response(Duffing(), band, harmonics=7)  # warm-up
    r, t_stab = _best(lambda: frequency_response(Duffing(), band, harmonics=7), 9)
    rows.append(dict(name="Duffing H=7 continuation, per point, with Hill stability",
                     value=t_stab / r.n_points * 1e3, unit="ms", target="<= 0.3",
                     note=f"{r.n_points} points incl. 2 folds + peak located; the stacked eigenvalue "
                          f"solve of the 30x30 Hill matrices alone is ≈ 0.1 ms/point (LAPACK)"
                          + _spread(r.n_points)))
    rm, t_mag = _best(lambda: frequency_response(Duffing(), band, harmonics=7,
                                                 stability_method="magnus"), 9)
    rows.append(dict(name="Duffing H=7 continuation, per point, with Magnus-monodromy stability",
                     value=t_mag / rm.n_points * 1e3, unit="ms", target="(option)",
                     note="stability_method='magnus' (the default for n >= 2 DOF; one DOF keeps "
                          "Hill's method, ~1e-9 vs ~1e-7 from an rtol-1e-11 DOP853 monodromy)"
                          + _spread(rm.n_points)))
    r0, t_nostab = _best(lambda: frequency_response(Duffing(), band, harmonics=7, stability=False))
    rows.append(dict(name="Duffing H=7 continuation, per point, without stability",
                     value=t_nostab / r0.n_points * 1e3, unit="ms", target="(1.7 ms: fastest package)",
                     note="AFT with explicit DFT matrices, exact Jacobian, arclength"))
    rf, t_fine = _best(lambda: frequency_response(Duffing(), band, harmonics=7, ds_max=0.1), 3)
    rows.append(dict(name="Duffing H=7, finer steps (ds_max 0.1), per point, with stability",
                     value=t_fine / rf.n_points * 1e3, unit="ms", target="",
                     note=f"{rf.n_points} points"))

    omegas = np.linspace(band[0], band[1], 23)
    t0 = time.perf_counter()
    ss = stepped_sine(Duffing(), omegas, settle_cycles=30, rel_tol=1e-4)
    t_ti = time.perf_counter() - t0
    rows.append(dict(name="time integration (stepped sine up+down, 23 freq.) / HB run cost ratio",
                     value=t_ti / t_stab, unit="x", target=">= 50 (paper 10)",
                     note=f"TI {t_ti:.2f} s ({ss.n_rhs} RHS, {int(ss.cycles.sum())} cycles, DOP853 "
                          f"rtol 1e-9) vs HB {t_stab * 1e3:.1f} ms with stability, all 3 branches"))

    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 3e3)
    model = OneMassAxialModel(213.0, (law, law), static_load_N=2000.0, excitation_N=700.0)
    w0 = 2 * np.pi * model.linearised().natural_frequency_Hz
    rb, t_b = _best(lambda: frequency_response(model, (0.6 * w0, 1.6 * w0), harmonics=7), 3)
    rows.append(dict(name="one-mass, analytic 1/h² bearings, H=7, per point with stability",
                     value=t_b / rb.n_points * 1e3, unit="ms", target="",
                     note=f"{rb.n_points} points, {len(rb.folds)} folds; Python force law"))
    f = rb.folds[1]
    t0 = time.perf_counter()
    fc = fold_curve(model.with_static_load, 2000.0, f.omega_rad_s, f.coefficients, (0.0, 2e4),
                    harmonics=7, n_samples=rb.n_samples, direction=1)
    t_fc = time.perf_counter() - t0
    rows.append(dict(name="fold curve in the static load (to the cusp and back), per point",
                     value=t_fc / fc.parameter.size * 1e3, unit="ms", target="",
                     note=f"{fc.parameter.size} points; cusp at {fc.cusp.parameter:.1f} N"
                          if fc.cusp else f"{fc.parameter.size} points, no cusp"))

    r1 = frequency_response(Duffing(), band, harmonics=1)
    rows.append(dict(name="H=1 peak amplitude error vs closed form 2.841625",
                     value=abs(r1.peak.amplitude - 2.841625), unit="", target="<= 1e-6",
                     note=f"peak at {r1.peak.omega_rad_s:.7f} (1.266634); jump-up fold "
                          f"{r1.folds[1].omega_rad_s:.7f} (1.115586)"))
    rh = {H: frequency_response(Duffing(), band, harmonics=H, stability=False) for H in (5, 7, 9)}
    pk = {H: r.peak.amplitude for H, r in rh.items()}
    rows.append(dict(name="H-convergence of the Duffing peak, |a(9) − a(7)|",
                     value=abs(pk[9] - pk[7]), unit="", target="<< |a(7) − a(5)|",
                     note=f"a(5) = {pk[5]:.8f}, a(7) = {pk[7]:.8f}, a(9) = {pk[9]:.8f}; largest "
                          f"share of the highest harmonic at H = 7: "
                          f"{rh[7].highest_harmonic_ratio.max():.2e}"))
    A = np.array([1.0, 3.0])
    bb = backbone(Duffing(c=0.0, P=0.0), A, harmonics=7)
    m = 0.1 * A**2 / (2 * (1 + 0.1 * A**2))
    exact = np.pi * np.sqrt(1 + 0.1 * A**2) / (2 * ellipk(m))
    rows.append(dict(name="Duffing backbone H=7, max error vs elliptic integral (A = 1, 3)",
                     value=float(np.max(np.abs(bb.omega_rad_s - exact))), unit="",
                     target="<= 1e-5", note=f"ω = {bb.omega_rad_s[0]:.7f}, {bb.omega_rad_s[1]:.7f}"))
    return rows


if __name__ == "__main__":
    for row in run():
        print(f"{row['name']}: {row['value']:.4g} {row['unit']} (target {row['target']}) {row['note']}")
