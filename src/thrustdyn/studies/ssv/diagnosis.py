"""Which mechanism puts a measured line at F on the axial probe: the point's present
mechanisms ranked against it.

Ranking rule:

1. The normalised distance d = Δ / max(u, 0.01·F): Δ = |F − f| [Hz] for a line at f, or the
   distance from F to the band [f_low, f_high] (0 inside) for a rattling collar; u the
   mechanism's own frequency uncertainty (the half-power half-width ζ·f_n of a mode, half the
   rattling band, the growth rate σ/2π of an instability), floored at 1 % of F (a probe
   spectrum's practical resolution). Mechanisms are grouped by ⌊d⌋ (within one uncertainty,
   within two, ...), nearer groups first.
2. Within a group, when the measured amplitude A is given, the amplitude mismatch
   |ln(A_predicted / A)|, smaller first; a mechanism that predicts no amplitude cannot be
   refuted by it and counts as 0. Remaining ties: d, then the order of
   :data:`~.mechanism.MECHANISMS`.

Absent mechanisms are not ranked: they are returned apart, with their reasons.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .mechanism import MECHANISMS, Mechanism

RESOLUTION_SHARE = 0.01
"""Floor of a mechanism's frequency uncertainty, as a share of the measured line."""


@dataclass(frozen=True)
class RankedMechanism:
    """A present mechanism against the measured line.

    Attributes
    ----------
    mechanism : Mechanism
    distance_Hz : float
        Δ [Hz] (module docstring).
    distance_percent : float
        100·Δ/F [%].
    normalised_distance : float
        d = Δ / max(u, 0.01·F) [-].
    amplitude_ratio : float or None
        A_predicted / A_measured (None without either).
    """

    mechanism: Mechanism
    distance_Hz: float
    distance_percent: float
    normalised_distance: float
    amplitude_ratio: float | None

    def to_dict(self) -> dict:
        """The JSON record: ``name``, ``frequency_Hz``, ``distance_Hz``, ``amplitude_um``,
        ``evidence``, ``discriminating_test`` and ``distance_percent``,
        ``normalised_distance``, ``uncertainty_Hz``, ``band_Hz``, ``amplitude_ratio``,
        ``gains``, ``hysteresis``, ``hysteresis_parameter``, ``details``, ``reason``.

        Returns
        -------
        dict
        """
        m = self.mechanism.to_dict()
        return {"name": m["name"], "frequency_Hz": m["frequency_Hz"],
                "distance_Hz": self.distance_Hz, "amplitude_um": m["amplitude_um"],
                "evidence": m["evidence"], "discriminating_test": m["discriminating_test"],
                "distance_percent": self.distance_percent,
                "normalised_distance": self.normalised_distance,
                "uncertainty_Hz": m["uncertainty_Hz"], "band_Hz": m["band_Hz"],
                "amplitude_ratio": self.amplitude_ratio, "gains": m["gains"],
                "hysteresis": m["hysteresis"], "hysteresis_parameter": m["hysteresis_parameter"],
                "details": m["details"], "reason": m["reason"]}


def line_distance_Hz(mechanism: Mechanism, line_Hz: float) -> float:
    """Δ between a measured line and a mechanism's prediction [Hz] (module docstring).

    Parameters
    ----------
    mechanism : Mechanism
        A present mechanism.
    line_Hz : float
        F [Hz].

    Returns
    -------
    float
    """
    if mechanism.band_Hz is not None:
        lo, hi = mechanism.band_Hz
        return 0.0 if lo <= line_Hz <= hi else min(abs(line_Hz - lo), abs(line_Hz - hi))
    return abs(line_Hz - float(mechanism.frequency_Hz))


def rank_mechanisms(mechanisms, line_Hz: float, amplitude_um: float | None = None
                    ) -> tuple[list[RankedMechanism], list[Mechanism]]:
    """The present mechanisms ranked against a line at F (best first), and the absent ones.

    Parameters
    ----------
    mechanisms : sequence of Mechanism
        A point's mechanisms (:func:`~.point.case_point_mechanisms`).
    line_Hz : float
        F [Hz], > 0.
    amplitude_um : float, optional
        The measured zero-to-peak amplitude [µm], > 0.

    Returns
    -------
    (list of RankedMechanism, list of Mechanism)
    """
    ranked = []
    for m in mechanisms:
        if not m.present:
            continue
        delta = line_distance_Hz(m, line_Hz)
        d = delta / max(m.uncertainty_Hz, RESOLUTION_SHARE * line_Hz)
        ratio = None
        if amplitude_um is not None and m.amplitude_um is not None and m.amplitude_um > 0:
            ratio = m.amplitude_um / amplitude_um
        ranked.append(RankedMechanism(m, delta, 100.0 * delta / line_Hz, d, ratio))

    def key(r: RankedMechanism):
        mismatch = 0.0 if r.amplitude_ratio is None else abs(math.log(r.amplitude_ratio))
        order = MECHANISMS.index(r.mechanism.name) if r.mechanism.name in MECHANISMS else 99
        return (math.floor(r.normalised_distance), mismatch, r.normalised_distance, order)

    ranked.sort(key=key)
    return ranked, [m for m in mechanisms if not m.present]
