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

4. The same target on the rig's own dead-band law: the frf path on the rig case's one-mass
   model (case_axial_system) at RIG_LOAD_KN, its bearings' curves at the rig's RIG_FLOW_L_MIN
   per bearing in the flow stage's directed arrangement (the flow stage's FLOW_POSITIONS; a
   dead band, each side's onset of starvation a declared kink and its dry end a declared
   jump), against the same model with the same flow in the flooded housing (a smooth law), at
   the case's H and the nonsmooth stage's continuation options. The curves come from the
   bearing cache ($THRUSTDYN_CACHE_DIR; computed once if absent, outside the timing). At this
   load the 700 N excitation moves the collar by 0.04 µm at most, so no orbit reaches a kink
   or a jump: the row measures what the dead-band law itself costs (its evaluation, its
   declarations, the steps its stability takes), not a rattling orbit (rows 1-3 are that).

Both per-point ratios are judged on the worst of ROUNDS interleaved rounds (piecewise, then
smooth, in each round); the median is given beside it.

5. Why the piecewise laws cost more per point, and what was done (2026-12-24, third session):
   - the fold location along a piecewise branch (solvers.arclength.Arclength.locate) ran its
     40 regula-falsi iterations wherever the fold lay at a corner of the branch (the tangent's
     ω-component jumps there, no zero to converge to): 360 of the 845 corrector calls of the
     unilateral spring's response. The jump is now recognised in about 10 (845 -> 593 calls,
     the same points and folds then); since, the jump sign changes of a fold at a corner are
     merged into one fold (solvers.continuation.corner_fold_clusters: six folds -> the exact
     solution's two) and a corner's turn is accepted once a shorter step keeps it
     (CORNER_TURN_RATIO: 82 -> 43 rejected turns, 403 -> 345 points);
   - the rig's laws did not declare their kinks (the onsets of starvation), and a law with
     jumps took 32 times the default Magnus steps whatever its orbits. They declare them now
     (BearingCurves.force_kinks, OneMassAxialModel.force_kinks); a law with jumps takes the
     fewest steps that pass the step-doubling check (relative beyond the unit circle: the
     rig's starved free-pad laws have |ρ| up to 1e268), 4(2H+1) on the rig.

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
ROUNDS = 5
RIG_FLOW_L_MIN = 270.0
RIG_LOAD_KN = 5.0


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


def _interleaved(runs, rounds=ROUNDS):
    """CPU per point of each run over interleaved rounds: {name: [(s/point, response), ...]}."""
    out = {name: [] for name in runs}
    for _ in range(rounds):
        for name, run in runs.items():
            r, cpu = _cpu(run)
            out[name].append((cpu / r.n_points, r))
    return out


def _ratio_rows(label, target_note, per_point, n_rounds):
    """Rows of a piecewise/smooth pair measured by :func:`_interleaved`."""
    (pw_name, pw), (sm_name, sm) = per_point.items()
    ratios = [a[0] / b[0] for a, b in zip(pw, sm)]
    rows = []
    for name, runs in ((pw_name, pw), (sm_name, sm)):
        r = runs[-1][1]
        rows.append({"name": f"HB + stability per point, {name}", "value": float(np.median(
            [c for c, _ in runs])), "unit": "s/point", "target": "",
            "cpu_s": sum(c * x.n_points for c, x in runs),
            "note": f"median of {n_rounds} rounds, {r.n_points} points, {r.stability_method}, "
                    f"success {r.success}"})
    rows.append({"name": f"per-point CPU ratio {label}, worst of {n_rounds} rounds",
                 "value": max(ratios), "unit": "-", "target": "<= 2", "cpu_s": 0.0,
                 "note": f"median {np.median(ratios):.3g}, best {min(ratios):.3g}{target_note}"})
    return rows


def hb_per_point():
    from support.hb_systems import Duffing
    from support.piecewise_linear import UnilateralSpring1DOF
    from thrustdyn.solvers.continuation import frequency_response

    runs = {f"piecewise law (unilateral spring, kink), H = {H}":
            lambda: frequency_response(UnilateralSpring1DOF(), (0.6, 1.6), harmonics=H,
                                       n_samples=16 * H, ds_max=0.05),
            f"smooth law (Duffing), H = {H}":
            lambda: frequency_response(Duffing(), (0.6, 1.6), harmonics=H, n_samples=16 * H,
                                       ds_max=0.05)}
    return _interleaved(runs)


def rig_laws():
    """The rig case, its one-mass model's laws at RIG_FLOW_L_MIN in the directed and the
    flooded-housing arrangements (the bearing cache), and the excitation band [rad/s]."""
    from thrustdyn.case import case_with_flow, cases_bearing_laws, load_case
    from thrustdyn.studies.rig.stages.flow import FLOW_POSITIONS
    from thrustdyn.units import hz_to_rad_s

    case = load_case("decamillo-rig")
    exc = case.excitation
    band = tuple(float(w) for w in hz_to_rad_s(np.array([exc.frequency_min_Hz,
                                                          exc.frequency_max_Hz])))
    out = {}
    for arrangement in ("directed", "flooded-housing"):
        c = case_with_flow(case, RIG_FLOW_L_MIN, None, arrangement)
        out[arrangement] = (c, cases_bearing_laws([c], n_positions=FLOW_POSITIONS)[0])
    return out, band, int(exc.harmonics)


def rig_hb_per_point():
    from thrustdyn.case import case_axial_system
    from thrustdyn.solvers.continuation import frequency_response

    laws, band, harmonics = rig_laws()
    (c_d, laws_d), (c_f, laws_f) = laws["directed"], laws["flooded-housing"]
    bands = {name: law.dead_band_um for name, law in laws_d.items()}
    assert all(b is not None for b in bands.values()), bands
    assert all(law.dead_band_m is None for law in laws_f.values())

    def run(case, bearing_laws):
        # a new system each time: nothing the solvers keep on it carries over
        system = case_axial_system(case, static_load_kN=RIG_LOAD_KN, laws=bearing_laws).system
        return frequency_response(system, band, harmonics=harmonics, ds_max=0.1)

    where = f"{RIG_FLOW_L_MIN:g} l/min, {RIG_LOAD_KN:g} kN, H = {harmonics}"
    runs = {f"rig dead-band law (directed {where})": lambda: run(c_d, laws_d),
            f"rig smooth law (flooded housing {where})": lambda: run(c_f, laws_f)}
    return _interleaved(runs), bands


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
    from support.hb_systems import Duffing
    from support.piecewise_linear import UnilateralSpring1DOF

    rows = []
    pp = hb_per_point()
    rows += _ratio_rows("piecewise / smooth", "", pp, ROUNDS)
    (_, pw), (_, sm) = pp.items()
    share_pw = eigenvector_selection_share(UnilateralSpring1DOF(), pw[-1][1])
    share_sm = eigenvector_selection_share(Duffing(), sm[-1][1])
    rows.append({"name": "points sent to the eigenvector selection, piecewise", "value": share_pw,
                 "unit": "share", "target": "", "cpu_s": 0.0,
                 "note": f"smooth law: {share_sm:.2f} (docstring, item 3)"})
    rig, bands = rig_hb_per_point()
    rows += _ratio_rows("rig dead-band / smooth law", "; dead bands " + ", ".join(
        f"{name} [{b[0]:.1f}, {b[1]:.1f}] µm" for name, b in bands.items()), rig, ROUNDS)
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
