"""Benchmark of the dynamics solvers (issues 4, 14): harmonic-balance continuation with and
without Floquet stability on the Duffing curve (H = 7), the CPU ratio of a time-integration
stepped-sine frequency response to HB producing the same amplitudes at the same frequencies,
the rig case's paper transient against its nominal HB response, a bearing-type one-mass curve,
a fold curve, and the accuracy figures of the reference checks.

CPU seconds of this process (time.process_time), best of several runs (the machine is
shared, so targets are judged on CPU); the rig transient rows (``python benchmarks/bench_hb.py
rig`` runs only those) with the load average. With a multi-threaded OpenBLAS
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
    """(result, best CPU seconds); the median and max of the runs go to _SPREAD[fn]."""
    out, times = None, []
    for _ in range(repeat):
        t0 = time.process_time()
        out = fn()
        times.append(time.process_time() - t0)
    _SPREAD["last"] = (float(np.median(times)), max(times))
    return out, min(times)


def _best_cpu(fn, repeat=3):
    """(result, best CPU seconds of this process) over repeat runs."""
    out, best = None, np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t0)
    return out, best


def hb_on_load_grid(system, omega, loads, harmonics=7):
    """Harmonic-balance load continuation at fixed ω on a given load grid: at each load the
    periodic solution by Newton from the previous load's (natural-parameter continuation),
    its peak-to-peak, Hill's Floquet stability and the sign of det ∂R/∂q (a sign change
    between neighbours is a fold in the load, where the response would jump).

    Returns (peak-to-peak [m], stable, number of folds between grid points)."""
    from thrustdyn.solvers.fourier import FourierBasis, default_n_samples
    from thrustdyn.solvers.harmonic_balance import (
        HarmonicBalance, linear_guess, make_solution, newton_hb)
    from thrustdyn.solvers.static import static_equilibrium
    from thrustdyn.solvers.stability import floquet_multipliers_hill, is_stable

    basis = FourierBasis(harmonics, default_n_samples(harmonics))
    q, p2p, stable, signs = None, [], [], []
    for L in loads:
        at = system.at_load(float(L))  # held at the load: forces, gaps and films there
        hb = HarmonicBalance(at, basis)
        if q is None:
            q = linear_guess(at, basis, omega, static_equilibrium(at))
        q, it, rel = newton_hb(hb, q, omega)
        _, Jq, _, _ = hb.residual(q, omega)
        signs.append(np.linalg.slogdet(Jq)[0])
        stable.append(is_stable(floquet_multipliers_hill(hb, q, omega)))
        p2p.append(2.0 * float(make_solution(hb, q, omega, rel, it).amplitude_m[0]))
    folds = int(np.sum(np.diff(np.sign(signs)) != 0))
    return np.array(p2p), np.array(stable), folds


def _rig_transient_rows(repeat: int = 3) -> list[dict]:
    """The paper's transient (0-10-0 kN trapezoid, 700 N at 150 Hz, the stage's settings)
    against harmonic balance, CPU seconds (time.process_time), best of ``repeat`` for every
    computation; the bearing curves are computed once beforehand (not timed).

    (1) The same output: the transient's output is the envelope, one peak-to-peak per
    excitation cycle of the load law; HB gives it by a load continuation at 150 Hz on the
    loads at those cycles' mid times (with Hill stability and fold detection at every point).
    (2) The issue's literal ratio: the nominal HB frequency response (60-270 Hz, H = 7,
    continuation with stability), a different output."""
    import math
    import os
    import tempfile

    from thrustdyn.case import case_axial_system, case_bearing_laws, load_case
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.time_integration import SineExcitation, integrate
    from thrustdyn.studies.rig.points import trapezoid
    from thrustdyn.studies.rig.settings import TransientSettings
    from thrustdyn.units import hz_to_rad_s

    case = load_case("decamillo-rig")
    with tempfile.TemporaryDirectory() as cache:
        laws = case_bearing_laws(case, n_positions=41, cache_dir=cache)
    nominal = case_axial_system(case, laws=laws).system
    band = (hz_to_rad_s(case.excitation.frequency_min_Hz),
            hz_to_rad_s(case.excitation.frequency_max_Hz))
    load_before = os.getloadavg()
    frf, frf_cpu = _best_cpu(lambda: frequency_response(nominal, band, harmonics=7), repeat)
    system = case_axial_system(case, static_load_kN=0.0, laws=laws).system
    f = 150.0
    period = 1.0 / f
    stage = TransientSettings()
    law = trapezoid(stage)
    t_end = law.end_s + stage.tail_s
    t = np.linspace(0.0, t_end, math.ceil(t_end * f * stage.points_per_cycle) + 1)

    def transient(method, rtol):
        return integrate(system, (0.0, t_end), SineExcitation(hz_to_rad_s(f)), load_law=law,
                         t_eval=t, method=method, rtol=rtol, max_step=period / 8)

    runs = {}
    for method in ("Trapezoidal", "LSODA", "DOP853"):
        rtol = TransientSettings(method=method).rtol
        res, cpu = _best_cpu(lambda: transient(method, rtol), repeat if method != "DOP853" else 1)
        mids, p2p = res.envelope(period)
        runs[method] = (res, cpu, rtol, mids, p2p)
    _, _, _, mids, p2p_ref = runs["LSODA"]
    loads = law(mids)
    (hb_p2p, hb_stable, folds), hb_cpu = _best_cpu(
        lambda: hb_on_load_grid(system, hz_to_rad_s(f), loads), repeat)
    load_after = os.getloadavg()
    n_env = mids.size
    load_note = (f"load average {load_before[0]:.2f} before, {load_after[0]:.2f} after "
                 f"(1-min; {os.cpu_count()} cores)")
    hb_note = (f"HB load continuation at 150 Hz on the envelope's {n_env} loads (one per "
               f"excitation cycle of the load law, 0-10-0 kN), H = 7, Hill stability at each, "
               f"{folds} folds, {int(hb_stable.sum())}/{n_env} stable: {hb_cpu * 1e3:.1f} ms "
               f"CPU total, {hb_cpu / n_env * 1e3:.2f} ms per load, best of {repeat}")
    frf_note = (f"nominal HB frequency response 60-270 Hz (H = 7, continuation + stability): "
                f"{frf_cpu * 1e3:.1f} ms CPU total, {frf.n_points} points, "
                f"{frf_cpu / frf.n_points * 1e3:.2f} ms per point, best of {repeat}")
    rows = []
    for method, (res, cpu, rtol, _, p2p) in runs.items():
        rep = repeat if method != "DOP853" else 1
        err = float(np.max(np.abs(p2p - p2p_ref)) / p2p_ref.max())
        hb_diff = np.abs(p2p - hb_p2p) / p2p_ref.max()
        ti_note = (f"transient {method} rtol {rtol:g}: {cpu * 1e3:.1f} ms CPU total, "
                   f"{cpu / n_env * 1e3:.2f} ms per envelope value, {res.n_rhs} RHS samples, "
                   f"{t_end:g} s simulated, best of {rep}; envelope within {err:.1e} of "
                   f"LSODA's (of its max); against HB's quasi-static one: median "
                   f"{np.median(hb_diff):.1e}, max {hb_diff.max():.1e} (the first cycle, "
                   f"from rest), {np.sort(hb_diff)[-2]:.1e} next (a cycle over a ramp's knot)")
        rows.append(dict(name=f"rig transient 0-10-0 kN, 700 N at 150 Hz, {method} / HB load "
                              "continuation on the same envelope grid, CPU ratio",
                         value=cpu / hb_cpu, unit="x", target="(same output)", cpu_s=cpu,
                         note=f"{ti_note} | {hb_note} | {load_note}"))
        rows.append(dict(name=f"rig transient 0-10-0 kN, 700 N at 150 Hz, {method} / nominal HB "
                              "frequency response, CPU ratio", value=cpu / frf_cpu, unit="x",
                         target="<= 5 (issue 14)" if method == "Trapezoidal" else
                         "(previous default)" if method == "LSODA" else "(earlier default)",
                         cpu_s=cpu, note=f"{ti_note} | {frf_note} (a different output) | "
                                         f"{load_note}"))
    return rows


PEER_DS_MAX = {"duffing": {"pyharm": 0.05, "thrustdyn": 0.2},
               "one-mass": {"pyharm": 2.0, "thrustdyn": None}}
"""Largest arc-length steps of the two continuations (each in its own scaled units; None:
thrustdyn's default), chosen so that both give about the same number of points on each
system (Duffing 190 and 195; one-mass about 90 and 85)."""


def _peer_python() -> str | None:
    """The interpreter that has pyHarm: THRUSTDYN_PEER_PYTHON (a venv of its own) or this
    one; None when neither imports it."""
    import os
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as scratch:  # importing pyHarm writes a .pyHarm folder
        for python in (os.environ.get("THRUSTDYN_PEER_PYTHON"), sys.executable):
            if python and subprocess.run([python, "-c", "import pyHarm"], capture_output=True,
                                         timeout=300, cwd=scratch).returncode == 0:
                return python
    return None


def one_mass_peer_system():
    """The rig's one-mass model of bench_hb (213 kg between two double-sided analytic 1/h²
    bearings of the rig's clearance and centred stiffness 5e7 N/m, 2 kN static load through
    the loader, 700 N·sin ωt), its band 0.6-1.6 ω₀, and the parameters peer_pyharm.py's
    pyHarm element takes (the same numbers: law, orientations, reference collars, housing
    offsets, the static equilibrium)."""
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.models.axial.one_mass import OneMassAxialModel
    from thrustdyn.solvers.static import static_equilibrium

    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 3e3)
    model = OneMassAxialModel(213.0, (law, law), static_load_N=2000.0, excitation_N=700.0)
    w0 = 2 * np.pi * model.linearised().natural_frequency_Hz
    band = (0.6 * w0, 1.6 * w0)
    parameters = dict(
        mass_kg=float(model.mass_matrix[0, 0]), clearance_m=law.clearance_m,
        reference_film_m=law.reference_film_m, reference_load_N=law.reference_load_N,
        reference_damping_N_s_m=law.reference_damping_N_s_m,
        orientations=[float(v) for v in model._s],
        reference_collars_m=[float(v) for v in model._xref],
        housing_offsets_m=[float(v) for v in model._h],
        equilibrium_m=float(static_equilibrium(model)[0]),
        excitation_N=float(model.excitation[0]), band_rad_s=list(band),
        natural_frequency_rad_s=float(w0))
    return model, band, parameters


def _peer_comparison(label, target_id, make_system, band, which, peer_args, force_N,
                     python, rounds):
    """One system's row: thrustdyn's HB with stability against pyHarm's continuation, the two
    alternating round by round (CPU seconds, each pyHarm run in its own process after a
    warm-up; in each round pyHarm's run sits between two of thrustdyn's and the better of
    those two is the round's: the same computation timed twice around the peer's, as the
    peer's own run takes ~10x longer and so averages over the load it sees); the value is
    the smallest of the rounds' paired ratios (each round's runs
    side by side in time: what a repeated measurement guarantees), the median and the ratio
    of the best CPUs beside it; pyHarm's points put into thrustdyn's HB residual at its own
    samples and at twice as many (the same equations and accuracy)."""
    import json
    import os
    import subprocess
    import tempfile

    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance

    script = str(Path(__file__).resolve().with_name("peer_pyharm.py"))
    ds = PEER_DS_MAX[which]
    kw = {} if ds["thrustdyn"] is None else {"ds_max": ds["thrustdyn"]}
    frequency_response(make_system(), band, harmonics=7, **kw)  # warm-up
    load_before = os.getloadavg()[0]
    ours, peer, r = [], [], None

    def our_run():
        nonlocal r
        t0 = time.process_time()
        r = frequency_response(make_system(), band, harmonics=7, **kw)
        return (time.process_time() - t0) / r.n_points

    with tempfile.TemporaryDirectory() as scratch:  # pyHarm writes a .pyHarm folder there
        for _ in range(rounds):
            # the peer's run between two of ours (ours is ~10x shorter, so a load spike
            # lands in one of its runs): the round's CPU is the better of the two
            before = our_run()
            out = subprocess.run([python, script, which, str(ds["pyharm"]), *peer_args],
                                 capture_output=True, text=True, timeout=900, check=True,
                                 cwd=scratch)
            peer.append(json.loads(out.stdout.strip().splitlines()[-1]))
            ours.append(min(before, our_run()))
    load_after = os.getloadavg()[0]
    per_peer = [d["cpu_s"] / d["n_points"] for d in peer]
    paired = [p / o for p, o in zip(per_peer, ours)]
    best = peer[int(np.argmin(per_peer))]
    system = make_system()
    residual = {}
    for factor in (1, 2):
        hb = HarmonicBalance(system, FourierBasis(7, factor * r.n_samples))
        residual[factor] = max(float(np.linalg.norm(hb.residual(np.array(p[:-1]), p[-1])[0]))
                               / force_N for p in best["points"])
    hb = HarmonicBalance(system, FourierBasis(7, r.n_samples))
    ours_residual = max(float(np.linalg.norm(hb.residual(c.ravel(), w)[0])) / force_N
                        for c, w in zip(r.coefficients_m, r.omega_rad_s))
    omega = np.array([p[-1] for p in best["points"]])
    note = (f"smallest of {rounds} interleaved rounds' ratios (each round: pyHarm's run between "
            f"two of thrustdyn's, the better of those two; median {np.median(paired):.2f}, "
            f"largest {max(paired):.2f}, best CPU over best CPU {min(per_peer) / min(ours):.2f});"
            f" thrustdyn {min(ours) * 1e3:.3f} ms per point with stability "
            f"({r.stability_method}), {r.n_points} points, ds_max {ds['thrustdyn'] or 'default'}"
            f"; pyHarm {best['version']} {min(per_peer) * 1e3:.3f} ms per point without "
            f"stability (it has none), {best['n_points']} points ({omega.min():.4g}-"
            f"{omega.max():.4g} rad/s), ds_max {ds['pyharm']}, 64 time samples, scipy root; "
            f"largest relative HB residual of pyHarm's points in thrustdyn's equations "
            f"{residual[1]:.1e} at thrustdyn's {r.n_samples} samples, {residual[2]:.1e} at "
            f"twice as many (thrustdyn's own {ours_residual:.1e}); load {load_before:.2f} "
            f"before, {load_after:.2f} after")
    return dict(name=f"HB with stability per point, pyHarm / thrustdyn, {label}",
                value=min(paired), unit="x", target=">= 10", target_id=target_id,
                cpu_s=sum(ours) * r.n_points + sum(d["cpu_s"] for d in peer), note=note)


def _peer_rows(rounds: int = 7) -> list[dict]:
    """The issue-25 comparison with pyHarm (pyharm-os, the ``bench`` extra): HB per point on
    the same Duffing oscillator (H = 7, Ω 0.5-1.6 rad/s) and on the rig's one-mass model
    (H = 7, 0.6-1.6 ω₀; in pyHarm its two bearings are a user-defined element evaluating the
    same analytic law, benchmarks/peer_pyharm.py), thrustdyn with its automatic stability
    method, pyHarm's continuation alone (it has no Floquet stability), the two alternating
    within each of ``rounds`` rounds (:func:`_peer_comparison`). Without pyHarm both rows
    say it was skipped and why (no figure is made up)."""
    import json

    from support.hb_systems import Duffing

    rows = [dict(name="HB with stability per point, pyHarm / thrustdyn, Duffing H = 7",
                 value=float("nan"), unit="x", target=">= 10", target_id="25.1-duffing"),
            dict(name="HB with stability per point, pyHarm / thrustdyn, rig one-mass model",
                 value=float("nan"), unit="x", target=">= 10", target_id="25.1-one-mass")]
    python = _peer_python()
    if python is None:
        why = ("skipped: pyHarm is not installed (the bench extra, pyharm-os, e.g. in a venv "
               "of its own named by THRUSTDYN_PEER_PYTHON; in the project's venv it would "
               "downgrade pandas and pull jax, numba and jupyterlab in)")
        return [{**row, "note": why} for row in rows]
    model, band, parameters = one_mass_peer_system()
    return [_peer_comparison("Duffing H = 7", "25.1-duffing", Duffing, (0.5, 1.6), "duffing",
                             (), 0.18, python, rounds),
            _peer_comparison("rig one-mass model", "25.1-one-mass", lambda: model, band,
                             "one-mass", (json.dumps(parameters),), parameters["excitation_N"],
                             python, rounds)]


def _stability_share_rows(make_system, band, label, target_id, rounds=9):
    """Stability's share of a point's CPU on one continuation: the automatic method, Hill's
    and Magnus's against none, the four variants interleaved round by round (a shared
    machine's speed drifts between minutes), best CPU of ``rounds`` each. Returns (rows, runs)
    with runs[variant] the last result and runs[variant + "_cpu"] its best CPU seconds."""
    import os

    from thrustdyn.solvers.continuation import frequency_response

    variants = {"auto": {}, "hill": {"stability_method": "hill"},
                "magnus": {"stability_method": "magnus"}, "none": {"stability": False}}
    frequency_response(make_system(), band, harmonics=7)  # warm-up
    load = os.getloadavg()[0]
    cpu = {k: [] for k in variants}
    out = {}
    for _ in range(rounds):
        for k, kw in variants.items():
            t0 = time.process_time()
            out[k] = frequency_response(make_system(), band, harmonics=7, **kw)
            cpu[k].append(time.process_time() - t0)
    for k in variants:
        out[k + "_cpu"] = min(cpu[k])
    per = {k: out[k + "_cpu"] / out[k].n_points for k in variants}
    rows = []
    for k, what in (("auto", f"the automatic method ({out['auto'].stability_method})"),
                    ("hill", "Hill"), ("magnus", "Magnus")):
        share = 1.0 - per["none"] / per[k]
        rows.append(dict(name=f"{label}, stability's share of a point's CPU ({what})",
                         value=share, unit="1", target="<= 0.3" if k == "auto" else "(reported)",
                         **({"target_id": target_id} if k == "auto" else {}),
                         note=f"1 - per-point CPU without / with stability ({out['none'].n_points}"
                              f" and {out[k].n_points} points; {per[k] * 1e3:.4f} vs "
                              f"{per['none'] * 1e3:.4f} ms per point; best of {rounds} rounds, "
                              f"the variants interleaved within each round; load {load:.2f} "
                              "before)"))
    return rows, out


def _spread(n_points):
    med, worst = _SPREAD["last"]
    return f"; best of runs, median {med / n_points * 1e3:.4f}, max {worst / n_points * 1e3:.4f}"


def run() -> list[dict]:
    from scipy.special import ellipk

    from support.hb_systems import Duffing
    from thrustdyn.solvers.backbone import backbone
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.fold_continuation import fold_curve
    from thrustdyn.solvers.time_integration import stepped_sine

    rows = []
    band = (0.5, 1.6)
    share_rows, out = _stability_share_rows(Duffing, band, "Duffing H=7", "25.1-share")
    r, rm = out["auto"], out["magnus"]
    rows.append(dict(name="Duffing H=7 continuation, per point, with Hill stability",
                     value=out["hill_cpu"] / out["hill"].n_points * 1e3, unit="ms CPU",
                     target="<= 0.3",
                     note=f"{out['hill'].n_points} points incl. 2 folds + peak located; the "
                          "stacked eigenvalue solves of the two 15x15 blocks of the Hill "
                          "matrices ≈ 0.09 ms/point (LAPACK)"))
    rows.append(dict(name="Duffing H=7 continuation, per point, with Magnus-monodromy stability",
                     value=out["magnus_cpu"] / rm.n_points * 1e3, unit="ms CPU", target="(option)",
                     note="stability_method='magnus' (~1e-7 from Hill's multipliers here)"))
    rows.append(dict(name="Duffing H=7 continuation, per point, with the automatic stability "
                          "method", value=out["auto_cpu"] / r.n_points * 1e3, unit="ms CPU",
                     target="", note=f"the automatic choice took {r.stability_method}"))
    r0 = out["none"]
    rows.append(dict(name="Duffing H=7 continuation, per point, without stability",
                     value=out["none_cpu"] / r0.n_points * 1e3, unit="ms CPU",
                     target="(1.7 ms: fastest package)",
                     note="AFT with explicit DFT matrices, exact Jacobian, arclength"))
    rows += share_rows
    rows += _peer_rows()
    rf, t_fine = _best(lambda: frequency_response(Duffing(), band, harmonics=7, ds_max=0.1), 3)
    rows.append(dict(name="Duffing H=7, finer steps (ds_max 0.1), per point, with stability",
                     value=t_fine / rf.n_points * 1e3, unit="ms CPU", target="",
                     note=f"{rf.n_points} points"))

    # TI vs HB on the same output: the steady amplitude at the same 23 frequencies (the
    # stepped sine's up and down sweeps; HB: its continuation, then every stable branch's
    # solution re-converged at exactly those frequencies), the same repetition policy (best
    # CPU of 3 for both), totals beside the ratio
    from support.hb_systems import branch_solutions_at

    omegas = np.linspace(band[0], band[1], 23)

    def hb_on_grid():
        frf = frequency_response(Duffing(), band, harmonics=7)
        return [[a for a, stable, _ in branch_solutions_at(frf, w, Duffing()) if stable]
                for w in omegas]

    def ti_on_grid():
        return stepped_sine(Duffing(), omegas, settle_cycles=30, rel_tol=1e-4)

    hb_grid, hb_cpu = _best_cpu(hb_on_grid, 3)
    ss, ti_cpu = _best_cpu(ti_on_grid, 3)
    worst = max(min((abs(a - b) / b for b in hb), default=np.inf) for up_down in (ss.amplitude_up_m[:, 0],
                ss.amplitude_down_m[::-1, 0]) for a, hb in zip(up_down, hb_grid))
    rows.append(dict(name="time integration / HB, the same 23-frequency amplitudes, CPU ratio",
                     value=ti_cpu / hb_cpu, unit="x", target="(paper 10)", cpu_s=ti_cpu + hb_cpu,
                     note=f"TI stepped sine up+down {ti_cpu:.2f} s CPU ({ss.n_rhs} RHS, "
                          f"{int(ss.cycles.sum())} cycles, DOP853 rtol 1e-9) vs HB continuation + "
                          f"stable solutions at the same frequencies {hb_cpu * 1e3:.0f} ms CPU; "
                          f"best of 3 each; TI amplitudes within {worst:.1e} of an HB one"))
    rows += _rig_transient_rows()

    model, one_band, _ = one_mass_peer_system()
    one_rows, one = _stability_share_rows(lambda: model, one_band,
                                          "rig one-mass model (analytic 1/h² bearings) H=7",
                                          "25.1-one-mass-share", rounds=5)
    rb = one["auto"]
    rows.append(dict(name="one-mass, analytic 1/h² bearings, H=7, per point with stability",
                     value=one["auto_cpu"] / rb.n_points * 1e3, unit="ms CPU", target="",
                     note=f"{rb.n_points} points, {len(rb.folds)} folds; Python force law; "
                          f"automatic stability method: {rb.stability_method}"))
    rows += one_rows
    f = rb.folds[1]
    t0 = time.process_time()
    fc = fold_curve(model.with_static_load, 2000.0, f.omega_rad_s, f.coefficients_m, (0.0, 2e4),
                    harmonics=7, n_samples=rb.n_samples, direction=1)
    t_fc = time.process_time() - t0
    rows.append(dict(name="fold curve in the static load (to the cusp and back), per point",
                     value=t_fc / fc.parameter.size * 1e3, unit="ms CPU", target="",
                     note=f"{fc.parameter.size} points; cusp at {fc.cusp.parameter:.1f} N"
                          if fc.cusp else f"{fc.parameter.size} points, no cusp"))

    r1 = frequency_response(Duffing(), band, harmonics=1)
    rows.append(dict(name="H=1 peak amplitude error vs closed form 2.841625",
                     value=abs(r1.peak.amplitude_m - 2.841625), unit="", target="<= 1e-6",
                     note=f"peak at {r1.peak.omega_rad_s:.7f} (1.266634); jump-up fold "
                          f"{r1.folds[1].omega_rad_s:.7f} (1.115586)"))
    rh = {H: frequency_response(Duffing(), band, harmonics=H, stability=False) for H in (5, 7, 9)}
    pk = {H: r.peak.amplitude_m for H, r in rh.items()}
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
    # ``python benchmarks/bench_hb.py rig``: only the rig transient rows
    for row in (_rig_transient_rows() if sys.argv[1:] == ["rig"] else run()):
        print(f"{row['name']}: {row['value']:.4g} {row['unit']} (target {row['target']}) {row['note']}")
