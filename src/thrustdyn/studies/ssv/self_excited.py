"""Self-excited lines: a linear instability of the collar and its pads (pad instability) and
the limit cycle it grows into.

- **Pad instability** (:func:`pad_instability`): the least damped mode of the linear collar +
  pads model (:func:`thrustdyn.models.pad_stability.pad_stability`, one per bearing); a
  negative damping ratio is a line at its damped frequency that grows without forcing. Its
  amplitude is the limit cycle's, which the linear model cannot give (``reason``).
- **Settled orbit** (:func:`settled_orbit`): where the motion from a perturbed unstable static
  state goes by time integration (a cycle, a film leaving the model, or unsettled): the limit
  cycle at a point whose Hopf point lies along a parameter not scanned.
- **Limit cycle** (:func:`limit_cycle`): along a parameter p of a system family, the Hopf
  points (:func:`thrustdyn.solvers.hopf.hopf_points`) and the branches of cycles born there
  (:func:`thrustdyn.solvers.limit_cycle.limit_cycle_branch`); at the point's p the cycle's
  frequency and probe amplitude (a stable cycle preferred), and the hysteresis interval
  between the Hopf point and the branch's folds (where a cycle coexists with the static
  state: a subcritical Hopf point, or a supercritical one whose cycles turn back).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import InputError

from thrustdyn.units import m_to_um, rad_s_to_hz

from .mechanism import DISCRIMINATING_TESTS, Mechanism, absent

PAD = "pad instability"
CYCLE = "limit cycle"


def pad_instability(results: dict, evidence=()) -> Mechanism:
    """The least damped collar + pads mode over the bearings; present when it grows.

    Parameters
    ----------
    results : dict of str to PadStabilityResult
        Bearing name -> its linear analysis at the point (its ``least_damped`` Mode).
    evidence : sequence of str, optional
        Inputs and assumptions behind the analyses.

    Returns
    -------
    Mechanism
        ``details``: per bearing the least damped mode's damping ratio and damped frequency
        [Hz]; ``uncertainty_Hz`` the growth rate σ/2π.
    """
    why = tuple(evidence) + ("linear collar + pads model (rigid pivots, frozen pad "
                             "temperature) at each bearing's static state",)
    if not results:
        return absent(PAD, "no bearing analysed", why)
    details = {}
    worst = None
    for name, r in results.items():
        m = r.least_damped
        details[name] = {"damping_ratio": float(m.damping_ratio),
                         "damped_frequency_Hz": float(m.damped_frequency_Hz), "kind": m.kind}
        if worst is None or m.damping_ratio < worst[1].damping_ratio:
            worst = (name, m)
    name, m = worst
    if not m.damping_ratio < 0:
        return absent(PAD, f"stable: least damped mode ζ = {m.damping_ratio:.3g} at "
                      f"{m.damped_frequency_Hz:.1f} Hz ({name})", why)
    return Mechanism(PAD, True, frequency_Hz=float(m.damped_frequency_Hz), amplitude_um=None,
                     uncertainty_Hz=float(rad_s_to_hz(abs(float(m.growth_rate_1_s)))),
                     details={**details, "bearing": name},
                     evidence=why, discriminating_test=DISCRIMINATING_TESTS[PAD],
                     reason="a linear instability: its amplitude is that of the limit cycle it "
                            "grows into (`thrustdyn limit-cycle`), not given by the linear "
                            "model")


def branch_crossings(values, p):
    """Every segment of a branch that holds a parameter value.

    Parameters
    ----------
    values : sequence of float
        The branch's parameter values, in order along it.
    p : float
        The value sought.

    Returns
    -------
    list of (int, float)
        (i, t): the segment [i, i + 1] holds p at the interpolation weight t.
    """
    out = []
    for i in range(len(values) - 1):
        a, b = values[i], values[i + 1]
        if a != b and min(a, b) <= p <= max(a, b):
            out.append((i, (p - a) / (b - a)))
    return out


def limit_cycle(system_at, parameter: str, value: float, window, probe_dof: int, *,
                harmonics: int = 5, n_steps: int = 20, max_points: int = 200,
                evidence=()) -> Mechanism:
    """The limit cycle at p = value, from the Hopf points of the family in ``window``.

    Parameters
    ----------
    system_at : callable
        p -> MechanicalSystem.
    parameter : str
        Name of p with its unit suffix.
    value : float
        The point's p.
    window : tuple of float
        (lo, hi) of the scan, holding value.
    probe_dof : int
        DOF read by the probe.
    harmonics : int
        H of the autonomous harmonic balance.
    n_steps : int
        Grid intervals of the Hopf scan.
    max_points : int
        Continuation points per branch.
    evidence : sequence of str, optional
        Inputs and assumptions behind the family.

    Returns
    -------
    Mechanism
        ``hysteresis`` (lo, hi) in ``hysteresis_parameter`` or None; ``details``: the Hopf
        points (value, frequency [Hz], criticality) and whether the cycle at p is stable.
    """
    from thrustdyn.solvers.hopf import hopf_points
    from thrustdyn.solvers.limit_cycle import limit_cycle_branch

    lo, hi = (float(v) for v in window)
    why = tuple(evidence) + (f"Hopf scan and cycles along {parameter} in [{lo:g}, {hi:g}]",
                             f"autonomous harmonic balance, H = {harmonics}")
    scan = hopf_points(system_at, (lo, hi), parameter=parameter, n_steps=n_steps)
    if not scan.points:
        return absent(CYCLE, f"no Hopf point along {parameter} in [{lo:g}, {hi:g}]", why)
    return cycle_at(scan.points, [limit_cycle_branch(system_at, (lo, hi), h, parameter=parameter,
                                                     harmonics=harmonics, max_points=max_points)
                                  for h in scan.points], parameter, value, probe_dof, why)


def cycle_at(hopf_points, branches, parameter: str, value: float, probe_dof: int,
             evidence=()) -> Mechanism:
    """The limit cycle at p = value on the branches born at the Hopf points.

    Parameters
    ----------
    hopf_points : sequence of HopfPoint
        The located Hopf points (``value``, ``frequency_Hz``, ``criticality``).
    branches : sequence of LimitCycleBranch
        One per Hopf point (``value``, ``amplitude_m``, ``omega_rad_s``, ``stable``,
        ``folds``).
    parameter : str
        Name of p with its unit suffix.
    value : float
        The point's p.
    probe_dof : int
        DOF read by the probe.
    evidence : sequence of str, optional

    Returns
    -------
    Mechanism
        At p the cycle's frequency and probe amplitude (a stable cycle preferred, then the
        largest), the hysteresis interval between the Hopf point and the branch's folds
        (None without a fold); absent where no branch reaches p.
    """
    why = tuple(evidence)
    hopfs = [{"value": float(h.value), "frequency_Hz": float(h.frequency_Hz),
              "criticality": h.criticality} for h in hopf_points]
    if not hopfs:
        return absent(CYCLE, f"no Hopf point along {parameter}", why)
    found = []
    for h, branch in zip(hopf_points, branches):
        v = np.asarray(branch.value, float)
        ends = [h.value] + [f.value for f in branch.folds]
        hysteresis = (float(min(ends)), float(max(ends))) if branch.folds else None
        amp = np.asarray(branch.amplitude_m, float)[:, probe_dof]
        freq = rad_s_to_hz(np.asarray(branch.omega_rad_s, float))
        for i, t in branch_crossings(v, value):
            a = (1 - t) * amp[i] + t * amp[i + 1]
            f = (1 - t) * freq[i] + t * freq[i + 1]
            stable = bool(branch.stable[i] and branch.stable[i + 1])
            found.append((not stable, -float(a), float(a), float(f), stable, hysteresis))
    if not found:
        return absent(CYCLE, f"no limit cycle at {parameter} = {value:g} (Hopf point"
                      f"{'s' if len(hopfs) > 1 else ''} at "
                      + ", ".join(f"{h['value']:.4g}" for h in hopfs) + ")", why)
    found.sort(key=lambda t: t[:2])
    _, _, a, f, stable, hysteresis = found[0]
    return Mechanism(CYCLE, True, frequency_Hz=f, amplitude_um=m_to_um(a), uncertainty_Hz=0.0,
                     hysteresis=hysteresis, hysteresis_parameter=parameter,
                     details={"hopf_points": hopfs, "stable": stable},
                     evidence=why, discriminating_test=DISCRIMINATING_TESTS[CYCLE])


@dataclass(frozen=True)
class SettledOrbit:
    """Where the motion from a perturbed unstable static state goes, by time integration.

    Attributes
    ----------
    kind : {"cycle", "leaves the model", "unsettled"}
        A periodic orbit (the probe's amplitude over the last chunk within ``rtol`` of the
        one before, away from the perturbation), a film closing or leaving its law's range (the integration's stop), or
        neither after ``max_periods``.
    amplitude_m : float
        The probe DOF's zero-to-peak amplitude over the last completed chunk [m] (for
        "leaves the model": a lower bound of the motion's).
    frequency_Hz : float or None
        Its frequency from the up-crossings of the mean over the last chunk [Hz].
    time_s : float
        Simulated time to the verdict [s].
    periods : float
        That time in periods of the start frequency.
    stop : str or None
        The integration's stop (the FilmClosureError text) for "leaves the model".
    """

    kind: str
    amplitude_m: float
    frequency_Hz: float | None
    time_s: float
    periods: float
    stop: str | None = None


def settled_orbit(system, x_static, probe_dof: int, frequency_Hz: float, *,
                  perturbation_m: float = 1e-7, chunk_periods: int = 2,
                  max_periods: int = 200, rtol: float = 1e-3,
                  method: str = "LSODA") -> SettledOrbit:
    """Integrate from the static state with the probe DOF displaced by ``perturbation_m``, in
    chunks of ``chunk_periods`` periods of ``frequency_Hz``, until the probe's amplitude over a
    chunk is within ``rtol`` of the previous chunk's and at least twice or at most half the
    perturbation (a periodic attractor away from the linear start, where a slowly growing
    mode also changes little per chunk: the limit cycle a linear instability grows into), a
    film closes or leaves its law's range, or ``max_periods`` pass.

    Parameters
    ----------
    system : MechanicalSystem
        An autonomous system (no excitation is applied).
    x_static : numpy.ndarray
        Its static state [m, rad].
    probe_dof : int
        The DOF displaced and measured.
    frequency_Hz : float
        Frequency of the growing mode [Hz] (sets the chunks and the output sampling).
    perturbation_m : float
        Initial displacement of the probe DOF [m].
    chunk_periods, max_periods : int
        Chunk length and the largest simulated time, in periods.
    rtol : float
        Relative change of the chunk amplitude that counts as settled.
    method : str
        Integrator (solvers.time_integration).

    Returns
    -------
    SettledOrbit
    """
    from thrustdyn.errors import FilmClosureError
    from thrustdyn.solvers.time_integration import integrate

    if not (frequency_Hz > 0 and np.isfinite(frequency_Hz)):
        raise InputError("frequency_Hz", frequency_Hz, "must be finite and > 0")
    T = 1.0 / float(frequency_Hz)
    x = np.array(x_static, float)
    x[probe_dof] += perturbation_m
    v = np.zeros_like(x)
    t0, previous, amp, freq = 0.0, None, float(perturbation_m), None
    while t0 < max_periods * T * (1 - 1e-12):
        t1 = t0 + chunk_periods * T
        t_eval = np.linspace(t0, t1, 32 * chunk_periods + 1)
        try:
            r = integrate(system, (t0, t1), x0=x, v0=v, t_eval=t_eval, method=method,
                          rtol=1e-8)
        except FilmClosureError as error:
            return SettledOrbit("leaves the model", amp, freq, t0, t0 / T,
                                str(error).splitlines()[0])
        y = r.x_m[probe_dof]
        amp = float(0.5 * (y.max() - y.min()))
        mean = 0.5 * (y.max() + y.min())
        up = np.flatnonzero((y[:-1] < mean) & (y[1:] >= mean))
        tc = t_eval[up] + (mean - y[up]) / (y[up + 1] - y[up]) * (t_eval[up + 1] - t_eval[up])
        freq = float((tc.size - 1) / (tc[-1] - tc[0])) if tc.size >= 2 else None
        x, v, t0 = r.x_m[:, -1], r.v_m_s[:, -1], t1
        away = not 0.5 * perturbation_m < amp < 2.0 * perturbation_m
        if previous is not None and away and abs(amp - previous) <= rtol * amp:
            return SettledOrbit("cycle", amp, freq, t0, t0 / T)
        previous = amp
    return SettledOrbit("unsettled", amp, freq, t0, t0 / T)
