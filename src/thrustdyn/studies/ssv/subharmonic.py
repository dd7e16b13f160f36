"""Sub-harmonic and quasi-periodic windows: a line at a fraction of a forcing frequency, or at
a frequency not locked to it, from the loss of stability of the period-1 response.

- **Under the case's excitation** (:func:`excitation_windows`): the period-1 frequency
  response over the case's band by harmonic balance with continuation and Floquet stability
  (:func:`thrustdyn.solvers.continuation.frequency_response`), its period doublings and
  Neimark-Sacker points located (:func:`thrustdyn.solvers.bifurcations.response_bifurcations`).
  A period doubling at forcing Ω puts a line at Ω/2 on the probe; its amplitude is the Ω/2
  harmonic of the period-2 branch switched onto there
  (:func:`thrustdyn.solvers.bifurcations.period_doubled_branch`), the largest over its stable
  orbits. A Neimark-Sacker point puts a line at its second frequency f₂ = |arg μ|/(2πT) (the
  torus is not computed by harmonic balance: its amplitude is not given).
- **Under a 1X collar runout** (:func:`runout_windows`): each axial force line of the runout
  (1X and the pad-passing order N, :func:`thrustdyn.studies.collar_runout.runout_lines`),
  alone, on the same system: its period-1 response by harmonic balance at that frequency and
  the Floquet multipliers (:func:`thrustdyn.solvers.stability.floquet_multipliers_batch`); a
  real multiplier beyond −1 is a line at half that frequency, a complex pair outside the unit
  circle a quasi-periodic line at |arg μ|/(2πT).

Assumed (stated in ``evidence``): each forcing acts alone (the case's excitation and the
runout lines are not superposed: their frequencies are incommensurate in general); period-1
orbits only are continued (a sub-harmonic branch born at a fold-free saddle-node of period 2,
with no period doubling on the period-1 branch, is not sought).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from thrustdyn.units import m_to_um, rad_s_to_hz

from .mechanism import DISCRIMINATING_TESTS, Mechanism, absent

NAME = "sub-harmonic response"


def excitation_windows(system, band_rad_s, harmonics: int, probe_dof: int = 0, *,
                       period_two: bool = True, evidence=()) -> Mechanism:
    """The first sub-harmonic or quasi-periodic window of the response over the band.

    Parameters
    ----------
    system : MechanicalSystem
        The axial system under its excitation (``excitation`` times sin Ωt).
    band_rad_s : tuple of float
        (Ω_lo, Ω_hi) of the forcing [rad/s].
    harmonics : int
        H of the period-1 harmonic balance.
    probe_dof : int
        DOF read by the axial probe.
    period_two : bool
        Continue the period-2 branch from a period doubling for the Ω/2 line's amplitude.
    evidence : sequence of str, optional
        Inputs and assumptions behind the system.

    Returns
    -------
    Mechanism
        ``details``: ``kind`` ('period-doubling' or 'neimark-sacker'), ``forcing_Hz`` (the
        forcing frequency at the bifurcation), ``forcing`` ('excitation'), every located
        bifurcation (kind, forcing [Hz]); absent with the reason where the response stays
        period-1 over the band.

    Raises
    ------
    ConvergenceError, FilmClosureError
        From the continuation (the caller reports the mechanism not computed).
    """
    from thrustdyn.errors import ConvergenceError
    from thrustdyn.solvers.bifurcations import period_doubled_branch, response_bifurcations
    from thrustdyn.solvers.continuation import frequency_response

    lo, hi = (float(v) for v in band_rad_s)
    why = tuple(evidence) + (
        f"period-1 harmonic balance, H = {harmonics}, continued over "
        f"{rad_s_to_hz(lo):.0f}-{rad_s_to_hz(hi):.0f} Hz of forcing with Floquet stability",)
    r = frequency_response(system, (lo, hi), harmonics=harmonics, ds_max=0.1,
                           response_dof=probe_dof)
    bifs = response_bifurcations(system, r)
    located = [{"kind": b.kind, "forcing_Hz": float(rad_s_to_hz(b.excitation_frequency_rad_s))}
               for b in bifs if b.kind in ("period-doubling", "neimark-sacker")]
    pd = sorted((b for b in bifs if b.kind == "period-doubling"),
                key=lambda b: b.excitation_frequency_rad_s)
    ns = sorted((b for b in bifs if b.kind == "neimark-sacker"),
                key=lambda b: b.excitation_frequency_rad_s)
    if not pd and not ns:
        unstable = "" if np.all(r.stable) else (
            " (unstable pieces lie between folds only: a jump, not a sub-harmonic)")
        return absent(NAME, "period-1 over the whole band under the excitation: no period "
                      f"doubling or Neimark-Sacker point located{unstable}", why)
    if pd:
        b = pd[0]
        forcing = float(rad_s_to_hz(b.excitation_frequency_rad_s))
        amp, note = None, "the period-2 branch was not continued"
        if period_two:
            dyn = float(np.max(np.linalg.norm(
                np.asarray(r.coefficients_m)[:, 1:, :].reshape(r.n_points, -1), axis=1)))
            try:
                br2 = period_doubled_branch(system, b, r.harmonics, (lo, hi),
                                            amplitude_scale_m=dyn, max_points=300)
                half = np.hypot(br2.coefficients[:, 1, probe_dof],
                                br2.coefficients[:, 2, probe_dof])
                pick = np.flatnonzero(br2.stable)
                if pick.size:
                    amp, note = float(m_to_um(np.max(half[pick]))), None
                else:
                    note = ("no stable period-2 orbit on the branch switched onto (the "
                            "motion past the doubling is not period-2)")
            except ConvergenceError as error:
                note = f"the period-2 branch could not be followed ({error})"
        return Mechanism(NAME, True, frequency_Hz=forcing / 2, amplitude_um=amp,
                         uncertainty_Hz=0.0,
                         details={"kind": "period-doubling", "forcing": "excitation",
                                  "forcing_Hz": forcing, "bifurcations": located},
                         evidence=why + ("a line at half the forcing frequency from the "
                                         "period doubling on",),
                         discriminating_test=DISCRIMINATING_TESTS[NAME], reason=note)
    b = ns[0]
    forcing = float(rad_s_to_hz(b.excitation_frequency_rad_s))
    return Mechanism(NAME, True, frequency_Hz=float(b.second_frequency_Hz), amplitude_um=None,
                     details={"kind": "neimark-sacker", "forcing": "excitation",
                              "forcing_Hz": forcing, "bifurcations": located},
                     evidence=why + ("a line not locked to the forcing (quasi-periodic) from "
                                     "the Neimark-Sacker point on",),
                     discriminating_test=DISCRIMINATING_TESTS[NAME],
                     reason="a quasi-periodic response: its amplitude on the torus is not "
                            "computed by harmonic balance")


def periodic_response_kind(system, omega_rad_s: float, harmonics: int) -> tuple[str, float]:
    """The stability of the period-1 response at one forcing frequency.

    Parameters
    ----------
    system : MechanicalSystem
        Under its excitation at ``omega_rad_s``.
    omega_rad_s : float
        Ω [rad/s].
    harmonics : int
        H.

    Returns
    -------
    (str, float)
        'stable', 'period-doubling' (a real multiplier beyond −1), 'neimark-sacker' (a
        complex pair outside the unit circle) or 'fold' (a real one beyond +1), and the
        second line's frequency [Hz] (Ω/2 for a period doubling, |arg μ|/(2πT) for a
        Neimark-Sacker pair, nan otherwise).
    """
    from thrustdyn.solvers.bifurcations import crossing_kind
    from thrustdyn.solvers.harmonic_balance import HarmonicBalance, solve_hb
    from thrustdyn.solvers.fourier import FourierBasis
    from thrustdyn.solvers.stability import floquet_multipliers_batch, is_stable

    sol = solve_hb(system, omega_rad_s, harmonics=harmonics)
    hb = HarmonicBalance(system, FourierBasis(sol.harmonics, sol.n_samples))
    y = np.append(np.asarray(sol.coefficients_m, float).ravel(), omega_rad_s)
    mu = np.asarray(floquet_multipliers_batch(hb, y[None, :])[0])
    if is_stable(mu):
        return "stable", float("nan")
    worst = mu[int(np.argmax(np.abs(mu)))]
    kind = crossing_kind(complex(worst))
    f = float(rad_s_to_hz(omega_rad_s))
    if kind == "period-doubling":
        return kind, f / 2
    if kind == "neimark-sacker":
        period_s = 1.0 / f
        return kind, float(rad_s_to_hz(abs(float(np.angle(worst))) / period_s))  # θ per period
    return kind, float("nan")


def runout_windows(system_at_force, lines, harmonics: int, evidence=()) -> Mechanism:
    """Sub-harmonic or quasi-periodic lines under each axial line of a collar runout.

    Parameters
    ----------
    system_at_force : callable
        F [N] -> the axial system with F·sin Ωt where the case's excitation acts.
    lines : RunoutLines
        The runout's lines (:func:`thrustdyn.studies.collar_runout.runout_lines`).
    harmonics : int
        H.
    evidence : sequence of str, optional

    Returns
    -------
    Mechanism
        Present at the first line whose period-1 response is unstable by a period doubling
        or a Neimark-Sacker pair; ``details``: per order the force [N] and the verdict.
    """
    from thrustdyn.units import hz_to_rad_s

    why = tuple(evidence) + (f"runout lines alone, period-1 harmonic balance, H = {harmonics}, "
                             "Floquet multipliers",)
    verdicts = []
    for order in (1, int(lines.n_pads)):
        force = float(lines.axial_force_at(order))
        f = order * float(lines.shaft_frequency_Hz)
        kind, f2 = periodic_response_kind(system_at_force(force), float(hz_to_rad_s(f)),
                                          harmonics)
        verdicts.append({"order": order, "frequency_Hz": f, "axial_force_N": force,
                         "response": kind})
        if kind in ("period-doubling", "neimark-sacker"):
            return Mechanism(NAME, True, frequency_Hz=f2, amplitude_um=None,
                             details={"kind": kind, "forcing": f"runout {order}X",
                                      "forcing_Hz": f, "runout_lines": verdicts},
                             evidence=why, discriminating_test=DISCRIMINATING_TESTS[NAME],
                             reason="the period-2 or torus amplitude under the runout is not "
                                    "continued")
    text = "; ".join(f"{v['order']}X ({v['frequency_Hz']:.0f} Hz): {v['axial_force_N']:.3g} N, "
                     f"{v['response']}" for v in verdicts)
    return replace(absent(NAME, f"the runout's axial lines give a period-1 response ({text})",
                          why), details={"runout_lines": verdicts})
