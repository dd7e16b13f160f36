"""Size limits of a request, checked before the work starts, with an estimate of its cost.

A request whose size (collar positions, Campbell speeds, response frequencies, study points)
exceeds its limit, or whose estimated memory exceeds :data:`MAX_MEMORY_BYTES`, is an
:class:`thrustdyn.errors.InputError` naming the field, the limit and the estimate of the CPU
time and memory it would need, instead of a run with no end or an out-of-memory death.

The limits are far above what the physics needs (41 collar positions resolve a bearing
curve; the paper's maps use 201 frequencies), and the per-item costs are single-core
estimates measured on the development machine (a 2-core x86-64 of 2026), so the estimates
are orders of magnitude, not promises:

==========================  ==========  ==================================================
limit                       value       cost per item (estimate)
==========================  ==========  ==================================================
:data:`POSITIONS`           2 001       0.08 s CPU per collar position (THD pads, both
                                        sides), 1 kB
:data:`SPEEDS`              10 001      0.02 s CPU per Campbell speed, 4 kB
:data:`FREQUENCIES`         100 001     0.02 s CPU per response frequency, 1 kB
:data:`STUDY_POINTS`        1 000 000   0.1 s CPU per study point (its bearing curves
                                        shared, often much more), 4 kB held by the run
                                        (its inputs, key and record; the cases are
                                        validated and built one at a time)
==========================  ==========  ==================================================
"""

from __future__ import annotations

from dataclasses import dataclass

from thrustdyn.errors import InputError

MAX_MEMORY_BYTES = 4 * 2**30
"""Largest estimated memory of one request [B] (4 GiB)."""


def _duration(seconds: float) -> str:
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


def _memory(n_bytes: float) -> str:
    for unit, size in (("TiB", 2.0**40), ("GiB", 2.0**30), ("MiB", 2.0**20)):
        if n_bytes >= size:
            return f"{n_bytes / size:.3g} {unit}"
    return f"{n_bytes / 1024:.3g} kiB"


def _count_float(n) -> float:
    """n as a float; an integer beyond the float range is +-inf (never OverflowError)."""
    try:
        return float(n)
    except OverflowError:
        return float("inf") if n > 0 else float("-inf")


def _count_text(n) -> str:
    """n in four significant digits; an integer beyond the float range by its digits."""
    try:
        return f"{n:.4g}"
    except OverflowError:
        return f"a {len(str(abs(n)))}-digit number of"


@dataclass(frozen=True)
class SizeLimit:
    """The largest count of one kind of item in a request, and the cost of each.

    Attributes
    ----------
    items : str
        What is counted, plural ("collar positions").
    limit : int
        The largest count.
    cpu_s_each : float
        Estimated CPU time per item [s].
    bytes_each : float
        Estimated memory per item [B].
    """

    items: str
    limit: int
    cpu_s_each: float
    bytes_each: float

    def estimate(self, n: float) -> str:
        """The estimated cost of n items in words.

        Parameters
        ----------
        n : float
            The count.

        Returns
        -------
        str
            E.g. ``about 22 h of CPU and 954 MiB of memory``.
        """
        n = _count_float(n)
        if n == float("inf"):
            return "no end of CPU time and memory"
        return (f"about {_duration(n * self.cpu_s_each)} of CPU and "
                f"{_memory(n * self.bytes_each)} of memory")

    def excess(self, n, per_item_factor: float = 1.0) -> str | None:
        """Why n items are refused (the count and the estimate), or None if they are not.

        Parameters
        ----------
        n : int or float
            The count asked for.
        per_item_factor : float
            Multiplies the per-item costs (e.g. the bearings of each study point).

        Returns
        -------
        str or None
        """
        scaled = SizeLimit(self.items, self.limit, self.cpu_s_each * per_item_factor,
                           self.bytes_each * per_item_factor)
        if n > self.limit:
            return (f"{_count_text(n)} {self.items} exceed the limit of {self.limit} "
                    f"({scaled.estimate(n)})")
        if _count_float(n) * scaled.bytes_each > MAX_MEMORY_BYTES:
            return (f"{_count_text(n)} {self.items} would need "
                    f"{_memory(_count_float(n) * scaled.bytes_each)} of "
                    f"memory, above the limit of {_memory(MAX_MEMORY_BYTES)}")
        return None

    def check(self, field: str, n, per_item_factor: float = 1.0) -> None:
        """Refuse a count above the limit, or whose memory estimate exceeds
        :data:`MAX_MEMORY_BYTES`.

        Parameters
        ----------
        field : str
            The field or option that set it (named by the error).
        n : int or float
            The count asked for.
        per_item_factor : float
            Multiplies the per-item costs (e.g. the bearings of each study point).

        Raises
        ------
        InputError
            Naming the field, the limit and the estimate.
        """
        reason = self.excess(n, per_item_factor)
        if reason is not None:
            raise InputError(field, n, reason)


POSITIONS = SizeLimit("collar positions", 2001, 0.08, 1024.0)
"""Collar positions of one bearing curve (``--positions``, ``n_positions``)."""
SPEEDS = SizeLimit("speeds", 10_001, 0.02, 4096.0)
"""Speeds of a Campbell diagram (``--n-speeds``, ``n_speeds``)."""
FREQUENCIES = SizeLimit("frequencies", 100_001, 0.02, 1024.0)
"""Frequencies of a response or receptance grid (``n_frequencies``)."""
STUDY_POINTS = SizeLimit("study points", 1_000_000, 0.1, 4096.0)
"""Points of a study (grid points or Monte Carlo samples)."""


LARGEST_MAGNITUDE = 1e100
"""Largest magnitude of a finite input number (in the unit it is given in)."""
SMALLEST_MAGNITUDE = 1e-100
"""Smallest magnitude of a non-zero finite input number (in the unit it is given in)."""
MAGNITUDE_REASON = ("outside the range of numbers thrustdyn computes with (magnitudes "
                    "1e-100 to 1e100, or 0): the models "
                    "raise inputs to powers that would overflow or underflow double precision")
"""Why a finite input beyond :data:`LARGEST_MAGNITUDE` or below :data:`SMALLEST_MAGNITUDE` is
refused (no model of a thrust bearing needs such numbers; their squares and cubes leave the
float range and the solvers would fail for that, not for the physics)."""


def magnitude_excess(value) -> str | None:
    """Why a finite number is refused for its magnitude, or None (inf and nan are left to the
    field's own check, which may accept inf, e.g. a rigid stiffness).

    Parameters
    ----------
    value : float or int
        The number as given.

    Returns
    -------
    str or None
        :data:`MAGNITUDE_REASON`, or None when 0 or SMALLEST_MAGNITUDE <= |value| <=
        LARGEST_MAGNITUDE.
    """
    if isinstance(value, bool):
        return None
    magnitude = abs(_count_float(value))
    if magnitude != magnitude or magnitude == float("inf") and not isinstance(value, int):
        return None
    if magnitude > LARGEST_MAGNITUDE or 0 < magnitude < SMALLEST_MAGNITUDE:
        return MAGNITUDE_REASON
    return None


def checked_magnitudes(value):
    """value unchanged when every number in it (a number, or the items of a list, tuple or
    dict, nested ones too: a study's grid of value lists) passes :func:`magnitude_excess`; for
    a pydantic validator.

    Parameters
    ----------
    value : Any

    Returns
    -------
    Any
        value.

    Raises
    ------
    ValueError
        :data:`MAGNITUDE_REASON`, for the first number refused.
    """
    pending = [value]
    while pending:
        item = pending.pop()
        if isinstance(item, dict):
            pending.extend(item.values())
        elif isinstance(item, (list, tuple)):
            pending.extend(item)
        elif isinstance(item, (int, float)) and magnitude_excess(item) is not None:
            raise ValueError(MAGNITUDE_REASON)
    return value
