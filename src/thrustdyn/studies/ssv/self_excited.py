"""Self-excited lines: a linear instability of the collar and its pads (pad instability) and
the limit cycle it grows into.

- **Pad instability** (:func:`pad_instability`): the least damped mode of the linear collar +
  pads model (:func:`thrustdyn.models.pad_stability.pad_stability`, one per bearing); a
  negative damping ratio is a line at its damped frequency that grows without forcing. Its
  amplitude is the limit cycle's, which the linear model cannot give (``reason``).
- **Limit cycle** (:func:`limit_cycle`): along a parameter p of a system family, the Hopf
  points (:func:`thrustdyn.solvers.hopf.hopf_points`) and the branches of cycles born there
  (:func:`thrustdyn.solvers.limit_cycle.limit_cycle_branch`); at the point's p the cycle's
  frequency and probe amplitude (a stable cycle preferred), and the hysteresis interval
  between the Hopf point and the branch's folds (where a cycle coexists with the static
  state: a subcritical Hopf point, or a supercritical one whose cycles turn back).
"""

from __future__ import annotations

import numpy as np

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
