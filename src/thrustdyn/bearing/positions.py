"""Collar positions across the float, refined towards both ends where the films close.

x(u) = cl/2 + (cl/2 − x_edge)·sin(π·u/2), u uniform on [−1, 1]: the spacing shrinks like
(1 − |u|) towards both ends, where the film forces grow like 1/h². The grid is built on the
lower half and mirrored, x_{n−1−i} = cl − x_i exactly, so that with identical sides the direct
films {x_i} and the reverse films {cl − x_i} are the same set (one per-side curve serves both).

The films of a side's table are another set (:func:`film_lattice`): nodes of a geometric lattice
h_k = h_ref·q^k common to every clearance, spaced evenly in ln h, where the log-log tables need
them.
"""

from __future__ import annotations

import math

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.limits import POSITIONS


def position_grid(clearance_m: float, n_positions: int, edge_m: float) -> np.ndarray:
    """Collar positions across the float, refined towards both ends and symmetric about cl/2.

    x(u) = cl/2 + (cl/2 − x_edge)·sin(πu/2), u uniform on [−1, 1], mirrored so that
    x_{n−1−i} = cl − x_i exactly.

    Parameters
    ----------
    clearance_m : float
        Total float cl [m].
    n_positions : int
        Number of positions (>= 5).
    edge_m : float
        Smallest position x_edge in (0, cl/2) [m].

    Returns
    -------
    numpy.ndarray
        Ascending positions on [edge_m, cl − edge_m] [m].

    Raises
    ------
    InputError
        On a bad argument, or more positions than :data:`thrustdyn.limits.POSITIONS` allows.
    """
    if not np.isfinite(clearance_m) or clearance_m <= 0:
        raise InputError("clearance_m", clearance_m, "the axial clearance must be > 0")
    if int(n_positions) != n_positions or n_positions < 5:
        raise InputError("n_positions", n_positions, "need an integer >= 5")
    POSITIONS.check("n_positions", n_positions)
    if not 0 < edge_m < clearance_m / 2:
        raise InputError("edge_m", edge_m, f"must lie in (0, cl/2 = {clearance_m / 2!r})")
    n = int(n_positions)
    u = np.linspace(-1.0, 1.0, n)
    half = 0.5 * clearance_m
    x = half + (half - edge_m) * np.sin(0.5 * np.pi * u)
    lower = x[: n // 2]
    middle = [half] if n % 2 else []
    return np.concatenate([lower, middle, clearance_m - lower[::-1]])


FILM_LATTICE_REFERENCE_M = 1e-6
"""h_ref of the film lattice h_k = h_ref·q^k [m] (:func:`film_lattice`): a fixed anchor, so
that tables of the same side at different clearances share their nodes."""


MIN_LATTICE_INTERVALS = 6
"""Fewest lattice intervals over a float's films (the 11-position quick grid's ⌈11/2⌉): a
coarser curve (5-10 positions) keeps 7 films per side, so a thin film the pad cannot carry
still leaves the 4 solved films a table needs."""


MIN_EDGE_FRACTION = 1e-6
"""Smallest edge fraction e of a curve's positions [-] (:func:`check_edge_fraction`): the edge
film e·cl of a float of a millimetre or less is then a nanometre at most, no film a Reynolds
equation describes; below it the positions lose their digits (e·cl under the float's round-off
of cl makes the edge position the face itself, a film of zero)."""


def check_edge_fraction(edge_fraction) -> float:
    """The edge fraction e of a curve's positions (the films at the float's edges, e·cl and
    (1 − e)·cl), checked: MIN_EDGE_FRACTION <= e < 0.5.

    Parameters
    ----------
    edge_fraction : float
        e [-].

    Returns
    -------
    float
        e.

    Raises
    ------
    InputError
        Naming ``edge_fraction`` and its value otherwise.
    """
    if not MIN_EDGE_FRACTION <= edge_fraction < 0.5:
        raise InputError("edge_fraction", edge_fraction,
                         f"must lie in [{MIN_EDGE_FRACTION:g}, 0.5) (the edge film e·cl)")
    return float(edge_fraction)


def film_lattice_ratio(n_positions: int, edge_fraction: float) -> float:
    """Ratio q of consecutive films of a side's table, q = ((1 − e)/e)^(1/max(⌈n/2⌉, 6)).

    A side's load W(h) is close to a power law (W ∝ h⁻² for an isoviscous free-tilt pad), so
    its log-log interpolant needs nodes evenly spaced in ln h: ⌈n/2⌉ + 1 films spaced by q over
    [e·cl, (1 − e)·cl] interpolate W and dW/dh as closely as the n positions of
    :func:`position_grid` (which crowd the thick end, where a log-log curve needs no nodes).
    Measured on decamillo-2 at 14000 rpm, 55 °C (THD, free tilt), against a table eight times
    as fine: W within 8e-6 and dW/dh within 1.2e-4 over 260 and 600 µm floats at n = 41
    (q = 1.18), the sine grid's 41 films 8e-6 and 1.1e-4 (``benchmarks/bench_bearing.py``).

    Parameters
    ----------
    n_positions : int
        Collar positions of the curve (>= 5).
    edge_fraction : float
        e in [MIN_EDGE_FRACTION, 0.5) (:func:`check_edge_fraction`): the smallest film is about
        e·cl.

    Returns
    -------
    float
        q > 1 [-]. It does not depend on the clearance.

    Raises
    ------
    InputError
        On a bad argument, or more positions than :data:`thrustdyn.limits.POSITIONS` allows.
    """
    if int(n_positions) != n_positions or n_positions < 5:
        raise InputError("n_positions", n_positions, "need an integer >= 5")
    POSITIONS.check("n_positions", n_positions)  # a huge count would make q round to 1
    check_edge_fraction(edge_fraction)
    intervals = max(math.ceil(n_positions / 2), MIN_LATTICE_INTERVALS)
    return float(((1.0 - edge_fraction) / edge_fraction) ** (1.0 / intervals))


def film_lattice(clearance_m: float, n_positions: int,
                 edge_fraction: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The films of one side's table: nodes h_k = h_ref·q^k of a lattice common to every
    clearance, covering the float's films [e·cl, (1 − e)·cl].

    A side's W(h) does not depend on the float, so the tables of one side at several
    clearances share the nodes where their ranges overlap, and those films are solved once
    (``bearing.compute``: warm-started chains over fixed blocks of the lattice, the same bits
    for every clearance).

    Parameters
    ----------
    clearance_m : float
        Total float cl [m].
    n_positions : int
        Collar positions of the curve (:func:`film_lattice_ratio`).
    edge_fraction : float
        e in [MIN_EDGE_FRACTION, 0.5) (:func:`check_edge_fraction`).

    Returns
    -------
    films : numpy.ndarray
        Ascending films [m], from the last node at or below e·cl to the first at or above
        (1 − e)·cl.
    index : numpy.ndarray
        Their lattice indices k (int).
    ratio : float
        q [-].
    """
    if not np.isfinite(clearance_m) or clearance_m <= 0:
        raise InputError("clearance_m", clearance_m, "the axial clearance must be > 0")
    q = film_lattice_ratio(n_positions, edge_fraction)
    log_q = math.log(q)
    # a film within 1e-9 of a node counts as that node (no duplicate node from round-off)
    lo = math.floor(math.log(edge_fraction * clearance_m / FILM_LATTICE_REFERENCE_M) / log_q
                    + 1e-9)
    hi = math.ceil(math.log((1.0 - edge_fraction) * clearance_m / FILM_LATTICE_REFERENCE_M)
                   / log_q - 1e-9)
    index = np.arange(lo, hi + 1)
    return lattice_films(index, q), index, q


def lattice_films(index, ratio: float) -> np.ndarray:
    """Films h_k = h_ref·q^k [m] of lattice indices k (:func:`film_lattice`).

    Parameters
    ----------
    index : array_like of int
        Lattice indices k.
    ratio : float
        q [-].

    Returns
    -------
    numpy.ndarray
    """
    return FILM_LATTICE_REFERENCE_M * np.power(float(ratio), np.asarray(index, dtype=float))
