"""A bending mode seen through the collar tilt: the coupled rotor's bending modes whose shape
tilts the collar under the axial probe (the probe reads w + r·(θ_y·cos φ − θ_x·sin φ)).

Each bending (or mixed) mode below ``max_frequency_Hz`` with a probe participation
(|p| / largest response quantity of its shape, :class:`thrustdyn.models.coupled.CoupledModes`)
of at least ``min_participation`` is a candidate line at its damped frequency; the one the
probe sees most per newton of lateral force is the mechanism's line. Gains from the coupled
rotor's receptance (:func:`thrustdyn.models.coupled.receptance`) at that frequency: per newton
of lateral force at the input node, and per unit unbalance U = m·e [kg·m] (the force U·Ω²
rotating forward at Ω = 2πf: the response when the running speed puts 1X on the mode). The
amplitude is that under a lateral force of ``lateral_force_N`` (an assumption: the level of a
machine's broadband lateral forcing is not a case input).
"""

from __future__ import annotations

import numpy as np

from thrustdyn.units import m_to_um

from .mechanism import DISCRIMINATING_TESTS, Mechanism, absent

NAME = "bending mode via collar tilt"


def bending_mode(system, probe, *, input_node: int, lateral_force_N: float,
                 max_frequency_Hz: float = 300.0, min_participation: float = 0.01,
                 evidence=()) -> Mechanism:
    """The bending mode the axial probe sees most, with its gains.

    Parameters
    ----------
    system : CoupledRotor
        The coupled rotor at the point (linearised at its static equilibrium).
    probe : AxialProbe
        The axial probe.
    input_node : int
        Rotor node of the lateral force and of the unbalance.
    lateral_force_N : float
        Amplitude of the lateral harmonic force [N] (assumed).
    max_frequency_Hz : float
        Highest mode considered [Hz].
    min_participation : float
        Smallest probe participation that counts as seen [-].
    evidence : sequence of str, optional
        Inputs and assumptions behind the system.

    Returns
    -------
    Mechanism
        ``gains``: ``probe_per_lateral_force_um_N`` [µm/N] and ``probe_per_unbalance_um_kg_m``
        [µm/(kg·m)]; ``details``: damping ratio, probe participation, kind, and every
        candidate's frequency [Hz]. An undamped mode (ζ ≤ :data:`UNDAMPED_ZETA`) predicts no
        amplitude (``reason`` says why).
    """
    from thrustdyn.models.coupled import coupled_modes, receptance

    modes = coupled_modes(system, probe=probe, max_frequency_Hz=max_frequency_Hz)
    why = tuple(evidence) + (
        "coupled rotor linearised at its static equilibrium, at the case speed",
        f"probe on collar {probe.collar} at r = {probe.radius_m:g} m",
        f"lateral force {lateral_force_N:g} N at node {input_node} (assumed level)")
    cand = [i for i, (k, p, f) in enumerate(zip(modes.kind, modes.axial_probe_participation,
                                                modes.damped_frequency_Hz))
            if k != "axial" and p >= min_participation and 0 < f <= max_frequency_Hz]
    if not cand:
        return absent(NAME, f"no bending mode below {max_frequency_Hz:g} Hz with a probe "
                      f"participation of {min_participation:g} or more", why)
    f = np.asarray(modes.damped_frequency_Hz)[cand]
    lateral = receptance(system, f, "lateral force", input_node, probe)
    gain = np.abs(lateral.probe)
    j = int(np.argmax(gain))
    i = cand[j]
    unbalance = receptance(system, [f[j]], "unbalance", input_node, probe)
    g_lat = m_to_um(float(gain[j]))
    g_unb = m_to_um(float(np.abs(unbalance.probe[0])))
    zeta = float(modes.damping_ratio[i])
    f_n = float(modes.natural_frequency_Hz[i])
    undamped = not zeta > UNDAMPED_ZETA
    return Mechanism(NAME, True, frequency_Hz=float(f[j]),
                     amplitude_um=None if undamped else g_lat * lateral_force_N,
                     uncertainty_Hz=max(zeta, 0.0) * f_n,
                     gains={"probe_per_lateral_force_um_N": g_lat,
                            "probe_per_unbalance_um_kg_m": g_unb},
                     details={"damping_ratio": zeta, "natural_frequency_Hz": f_n,
                              "probe_participation": float(modes.axial_probe_participation[i]),
                              "kind": modes.kind[i],
                              "candidate_frequencies_Hz": [float(v) for v in f]},
                     evidence=why, discriminating_test=DISCRIMINATING_TESTS[NAME],
                     reason=(f"the mode is undamped in the model (ζ = {zeta:.3g}): its linear "
                             "response at resonance is unbounded, so no amplitude is predicted "
                             "(set by damping the model lacks, e.g. a floating collar's: no "
                             "film at the static state)") if undamped else None)


UNDAMPED_ZETA = 1e-6
"""Damping ratio at or below which a bending mode counts as undamped: its gains at resonance
are round-off (~1/ζ), not a prediction."""
