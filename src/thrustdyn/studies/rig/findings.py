"""What a stage of the main job concludes: its predicted axial lines and conclusions.

A stage's data object may define ``findings()``: a list of records, one per predicted axial
line or conclusion, with the keys of :data:`FINDING_KEYS`

- ``case``: the Table 4 case key (``settings.TABLE4_STUDIES``) or another case's name;
- ``line_Hz``: the line's frequency [Hz], None for a conclusion without a line;
- ``mechanism``: a short name ("axial resonance", "bending mode via collar tilt", "pad
  instability", "dead band", ...);
- ``amplitude_um``: the expected amplitude at the probe [µm], None when not predicted;
- ``where``: where in (load, flow) it appears, in words;
- ``text``: one sentence.

RigSimulation stores them in the stage record (``findings``) and the report's first section
lists them per Table 4 case. Every number is the stage's own result.
"""

from __future__ import annotations

import math

FINDING_KEYS = ("case", "line_Hz", "mechanism", "amplitude_um", "where", "text")
"""The keys of a finding record, in the order the report shows them."""


def _number(value) -> float | None:
    if value is None:
        return None
    v = float(value)
    return v if math.isfinite(v) else None


def finding(case: str, line_Hz, mechanism: str, amplitude_um, where: str, text: str) -> dict:
    """One finding record (numbers as floats, non-finite or absent as None).

    Parameters
    ----------
    case : str
        Table 4 case key or another case's name.
    line_Hz : float or None
        The predicted line [Hz] (None: a conclusion without a line).
    mechanism : str
        Short name of the mechanism.
    amplitude_um : float or None
        Expected amplitude at the probe [µm] (None: not predicted).
    where : str
        Where in (load, flow) the line appears.
    text : str
        One sentence.

    Returns
    -------
    dict
        With the keys of :data:`FINDING_KEYS`.
    """
    return {"case": str(case), "line_Hz": _number(line_Hz), "mechanism": str(mechanism),
            "amplitude_um": _number(amplitude_um), "where": str(where), "text": str(text)}


def stage_findings(data) -> list[dict]:
    """The findings of a stage's data object (none when it defines no ``findings()``).

    Parameters
    ----------
    data : object
        A stage's ``compute`` result.

    Returns
    -------
    list of dict
        Each record through :func:`finding`.

    Raises
    ------
    TypeError
        If a record lacks one of :data:`FINDING_KEYS` (a stage's programming error).
    """
    found = getattr(data, "findings", None)
    if found is None:
        return []
    out = []
    for record in found():
        missing = [k for k in FINDING_KEYS if k not in record]
        if missing:
            raise TypeError(f"finding {record!r} lacks {missing}")
        out.append(finding(*(record[k] for k in FINDING_KEYS)))
    return out


def supply_text(case) -> str:
    """A case's oil supply in words: per bearing its flow and arrangement.

    Parameters
    ----------
    case : thrustdyn.case.Case

    Returns
    -------
    str
        E.g. ``270 l/min per bearing, flooded housing``, or ``pads flooded at the inlet
        temperature (no flow given)``.
    """
    parts = []
    for b in case.bearings:
        if b.flow_l_min is None:
            parts.append("pads flooded at the inlet temperature (no flow given)")
        else:
            parts.append(f"{b.flow_l_min:g} l/min per bearing, "
                         f"{b.lubrication.replace('-', ' ')}")
    distinct = list(dict.fromkeys(parts))
    if len(distinct) == 1:
        return distinct[0]
    return "; ".join(f"{b.name} {p}" for b, p in zip(case.bearings, parts))


def operating_where(case, static_load_kN: float | None = None) -> str:
    """Where a case's operating point sits in (load, flow), in words.

    Parameters
    ----------
    case : thrustdyn.case.Case
    static_load_kN : float, optional
        The static load [kN] (default the case's).

    Returns
    -------
    str
        E.g. ``2 kN, 270 l/min per bearing, flooded housing``.
    """
    load = case.operating.static_load_kN if static_load_kN is None else static_load_kN
    return f"{load:g} kN, {supply_text(case)}"


def value_range_text(values, fmt: str = ".1f") -> str:
    """A range of numbers in words: its one value, or ``lo–hi``.

    Parameters
    ----------
    values : iterable of float
        The numbers (non-finite ones ignored).
    fmt : str
        Format of each number.

    Returns
    -------
    str
        ``"–"`` when no value is finite.
    """
    finite = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if not finite:
        return "–"
    lo, hi = min(finite), max(finite)
    a, b = format(lo, fmt), format(hi, fmt)
    return a if a == b else f"{a}–{b}"


def mode_finding(case: str, mechanism: str, natural_frequency_Hz: float,
                 damped_frequency_Hz: float, damping_ratio: float, overdamped: bool,
                 where: str, what: str, amplitude_um=None) -> dict:
    """The finding of one linear mode: a line at its damped frequency, or, for an overdamped
    mode (no oscillation, no resonance peak), a conclusion without a line.

    Parameters
    ----------
    case, mechanism, where : str
        As in :func:`finding`.
    natural_frequency_Hz, damped_frequency_Hz : float
        The mode's natural and damped frequency [Hz].
    damping_ratio : float
        Its damping ratio ζ [-].
    overdamped : bool
        Whether it is overdamped (f_d = 0).
    what : str
        The mode in words (start of the sentence), e.g. "Axial chain mode (shaft)".
    amplitude_um : float, optional
        Its expected amplitude at the probe [µm].

    Returns
    -------
    dict
    """
    if overdamped or not damped_frequency_Hz > 0.0:
        return finding(case, None, mechanism, None, where,
                       f"{what}: overdamped (ζ = {damping_ratio:.3g}, f_n = "
                       f"{natural_frequency_Hz:.1f} Hz): no resonant line.")
    return finding(case, damped_frequency_Hz, mechanism, amplitude_um, where,
                   f"{what} at {damped_frequency_Hz:.1f} Hz (f_n = {natural_frequency_Hz:.1f} Hz, "
                   f"ζ = {damping_ratio:.3g}).")
