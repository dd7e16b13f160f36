"""The result of one mechanism at one operating point: present (a predicted line) or absent
(with the reason), never dropped.

A present mechanism predicts a line on the axial probe at ``frequency_Hz`` with a frequency
uncertainty ``uncertainty_Hz`` (the half-power half-width ζ·f_n of a resonance, half the band
of a rattling collar, the hysteresis of a limit cycle expressed nowhere in Hz: 0), the line's
amplitude at the probe (or None with ``amplitude_reason``), the gains that scale it, what it
leans on (``evidence``) and the measurement that tells it apart from the others.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

MECHANISMS = ("axial resonance", "bending mode via collar tilt", "dead-band rattling",
              "pad instability", "limit cycle", "sub-harmonic response")
"""Every mechanism name, in the order the point evaluation reports them."""

DISCRIMINATING_TESTS = {
    "axial resonance":
        "moves with load and oil flow (the films' axial stiffness), not with speed at fixed "
        "film; probes on opposite sides of the collar read in phase (axial motion); the line "
        "grows in proportion to the axial forcing",
    "bending mode via collar tilt":
        "flat in load and flow, splits forward/backward with speed (gyroscopic); probes on "
        "opposite sides of the collar read in anti-phase (tilt, not axial motion); a lateral "
        "probe sees the same line, larger",
    "dead-band rattling":
        "its frequency changes with its amplitude (free decays or taps give frequency "
        "against amplitude) and rises with load; harmonics 2X, 3X of the line (impacts); "
        "appears only with a directed supply that leaves a dead band",
    "pad instability":
        "present without any forcing at that frequency (a self-excited line); grows from a "
        "disturbance; sensitive to flow and pivot damping; opposite probes in phase",
    "limit cycle":
        "self-excited: persists with the forcing removed; hysteresis (appears and vanishes at "
        "different flows or loads); its frequency does not follow speed",
    "sub-harmonic response":
        "at exactly 1/n of the forcing (or running) frequency, moving with speed; a 2X or "
        "half-forcing line beside it",
}
"""The measurement that tells each mechanism apart from the others."""


@dataclass(frozen=True)
class Mechanism:
    """One mechanism's prediction at one operating point.

    Attributes
    ----------
    name : str
        One of :data:`MECHANISMS`.
    present : bool
        Whether it puts a line on the probe at this point.
    frequency_Hz : float or None
        The line's frequency [Hz] (None when absent).
    amplitude_um : float or None
        Zero-to-peak amplitude at the axial probe [µm], or None (``amplitude_reason``).
    uncertainty_Hz : float
        Half-width of the frequency prediction [Hz] (module docstring); 0 when exact.
    band_Hz : tuple of float or None
        (low, high) frequency over the amplitudes a dead band allows [Hz] (rattling).
    hysteresis : tuple of float or None
        (low, high) interval of the parameter ``hysteresis_parameter`` where the cycle
        coexists with the static state (limit cycle).
    hysteresis_parameter : str or None
        Name of that parameter with its unit suffix.
    gains : dict
        Named gains with units in their names, e.g. ``probe_per_axial_force_um_N``,
        ``probe_per_lateral_force_um_N``, ``probe_per_unbalance_um_kg_m``.
    details : dict
        Further numbers (damping_ratio, probe_participation, ...), units in the names.
    evidence : tuple of str
        The assumptions and inputs the prediction leans on.
    discriminating_test : str
        The measurement that tells it apart (:data:`DISCRIMINATING_TESTS`).
    reason : str or None
        Why it is absent, or why its amplitude is None.
    """

    name: str
    present: bool
    frequency_Hz: float | None = None
    amplitude_um: float | None = None
    uncertainty_Hz: float = 0.0
    band_Hz: tuple | None = None
    hysteresis: tuple | None = None
    hysteresis_parameter: str | None = None
    gains: dict = field(default_factory=dict)
    details: dict = field(default_factory=dict)
    evidence: tuple = ()
    discriminating_test: str = ""
    reason: str | None = None

    def to_dict(self) -> dict:
        """JSON-able record (NaN and infinities as None).

        Returns
        -------
        dict
            Every attribute by name (tuples as lists).
        """
        def clean(v):
            if isinstance(v, float) and not math.isfinite(v):
                return None
            if isinstance(v, (tuple, list)):
                return [clean(x) for x in v]
            if isinstance(v, dict):
                return {k: clean(x) for k, x in v.items()}
            return v

        return {k: clean(getattr(self, k)) for k in self.__dataclass_fields__}


def absent(name: str, reason: str, evidence=()) -> Mechanism:
    """A mechanism that puts no line on the probe here, with the reason.

    Parameters
    ----------
    name : str
        One of :data:`MECHANISMS`.
    reason : str
        Why (a sentence).
    evidence : sequence of str, optional
        What the verdict leans on.

    Returns
    -------
    Mechanism
    """
    return Mechanism(name, False, evidence=tuple(evidence),
                     discriminating_test=DISCRIMINATING_TESTS[name], reason=reason)
