"""Post-processing of a continuation branch: the bi-stable intervals and the pieces of the
branch that are monotonic in ω and of one stability, put on a frequency grid.

A step between consecutive branch points is stable when both ends are stable or one is a fold
next to a stable point. Each branch is cut into pieces monotonic in ω and of one stability (a
fold ends one piece and starts the next); each piece is interpolated linearly onto a grid
inside its own frequency span only, never extrapolated (the waterfalls, paper Figs. 13-20).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


def bistable_intervals(omega, stable, is_fold) -> tuple[tuple[float, float], ...]:
    """ω intervals covered by at least two stable pieces of the branch.

    A piece is a pair of consecutive points, both stable or a fold next to a stable point.

    Parameters
    ----------
    omega : array_like, shape (n_points,)
        Frequencies ω along the branch (arclength order) [rad/s].
    stable : array_like of bool, shape (n_points,)
        Floquet stability of each point.
    is_fold : array_like of bool, shape (n_points,)
        True at the folds.

    Returns
    -------
    tuple of (float, float)
        The (low, high) ω intervals [rad/s] with two stable solutions, merged.
    """
    ok = np.asarray(stable) | np.asarray(is_fold)
    pieces = [(min(omega[i], omega[i + 1]), max(omega[i], omega[i + 1]))
              for i in range(len(omega) - 1)
              if ok[i] and ok[i + 1] and not (is_fold[i] and is_fold[i + 1])
              and (stable[i] or stable[i + 1]) and omega[i] != omega[i + 1]]
    if not pieces:
        return ()
    events = sorted([(lo, 1) for lo, _ in pieces] + [(hi, -1) for _, hi in pieces],
                    key=lambda e: (e[0], e[1]))
    out, count, start = [], 0, None
    for w, d in events:
        count += d
        if count >= 2 and start is None:
            start = w
        elif count < 2 and start is not None:
            if w > start:
                out.append((float(start), float(w)))
            start = None
    merged: list[list[float]] = []
    for lo, hi in out:
        if merged and lo <= merged[-1][1] * (1 + 1e-12):
            merged[-1][1] = max(merged[-1][1], hi)
        else:
            merged.append([lo, hi])
    return tuple((lo, hi) for lo, hi in merged)



@dataclass(frozen=True)
class BranchPiece:
    """A run of the continuation branch, monotonic in ω and of one stability.

    Attributes
    ----------
    omega_rad_s : ndarray
        Increasing frequencies [rad/s] (the run is reversed if traced downward).
    amplitude_m : ndarray
        Zero-to-peak amplitude of the response DOF at those frequencies [m].
    stable : bool
        Stability of the run.
    start, stop : int
        Indices of its first and last (inclusive) branch points, in arclength order.
    upward : bool
        True when traced with ω increasing.
    """

    omega_rad_s: np.ndarray
    """Increasing frequencies [rad/s] (the run is reversed if traced downward)."""
    amplitude_m: np.ndarray
    """Zero-to-peak amplitude of the response DOF at those frequencies [m]."""
    stable: bool
    start: int
    """Index of the first branch point of the run (in arclength order)."""
    stop: int
    """Index of its last branch point (inclusive)."""
    upward: bool
    """True when traced with ω increasing (its arclength end is then its highest ω)."""

    @property
    def end_omega_rad_s(self) -> float:
        """ω of its last point in arclength order (shared with the next piece)."""
        return float(self.omega_rad_s[-1] if self.upward else self.omega_rad_s[0])


def branch_pieces(omega, amplitude, stable, is_fold) -> list[BranchPiece]:
    """Cut a branch into pieces monotonic in ω and of one stability.

    A step between consecutive points is stable when both ends are stable or one is a fold
    next to a stable point (the convention of bistable_intervals); consecutive steps with the
    same stability and the same direction in ω form a piece. Neighbouring pieces share their
    end point (a fold, or a change of stability).

    Parameters
    ----------
    omega : array_like, shape (n_points,)
        ω along the branch, arclength order [rad/s].
    amplitude : array_like, shape (n_points,)
        Amplitude of the response DOF [m].
    stable, is_fold : array_like of bool, shape (n_points,)
        Floquet stability, and the folds.

    Returns
    -------
    list of BranchPiece
        In arclength order (empty for fewer than two points).
    """
    omega = np.asarray(omega, dtype=float)
    amplitude = np.asarray(amplitude, dtype=float)
    stable = np.asarray(stable, dtype=bool)
    is_fold = np.asarray(is_fold, dtype=bool)
    if omega.size < 2:
        return []
    ok = stable | is_fold
    step_stable = (ok[:-1] & ok[1:] & ~(is_fold[:-1] & is_fold[1:]) & (stable[:-1] | stable[1:]))
    direction = np.sign(np.diff(omega))
    for i in range(direction.size):  # a step of zero length continues the previous direction
        if direction[i] == 0:
            direction[i] = direction[i - 1] if i > 0 else 1.0
    pieces = []
    start = 0
    for i in range(1, direction.size + 1):
        if i == direction.size or step_stable[i] != step_stable[start] or \
                direction[i] != direction[start]:
            idx = np.arange(start, i + 1)
            if direction[start] < 0:
                idx = idx[::-1]
            pieces.append(BranchPiece(omega[idx], amplitude[idx], bool(step_stable[start]),
                                      start, i, bool(direction[start] > 0)))
            start = i
    return pieces


def pieces_on_grid(pieces: Sequence[BranchPiece], omega_grid) -> tuple[np.ndarray, ...]:
    """The pieces interpolated (linearly, inside each piece's span) onto a frequency grid.

    Parameters
    ----------
    pieces : sequence of BranchPiece
    omega_grid : array_like, shape (n_grid,)
        Grid frequencies [rad/s].

    Returns
    -------
    max_stable, min_stable, max_unstable : ndarray, shape (n_grid,)
        Amplitudes [m]; NaN where no piece of that kind covers the frequency.
    """
    omega_grid = np.asarray(omega_grid, dtype=float)
    n = omega_grid.size
    stable_vals = [np.full(n, np.nan)]
    unstable_vals = [np.full(n, np.nan)]
    for p in pieces:
        inside = (omega_grid >= p.omega_rad_s[0]) & (omega_grid <= p.omega_rad_s[-1])
        if not inside.any():
            continue
        row = np.full(n, np.nan)
        row[inside] = np.interp(omega_grid[inside], p.omega_rad_s, p.amplitude_m)
        (stable_vals if p.stable else unstable_vals).append(row)
    return (_reduce(np.fmax, stable_vals), _reduce(np.fmin, stable_vals),
            _reduce(np.fmax, unstable_vals))


def _reduce(op, rows):
    out = rows[0]
    for row in rows[1:]:
        out = op(out, row)  # fmax/fmin ignore NaN (no all-NaN warning)
    return out


def solutions_at(pieces: Sequence[BranchPiece], omega: float) -> list[tuple[float, bool]]:
    """Every solution of the branch at one frequency, by amplitude.

    Linear interpolation inside each piece covering ω; a point shared by two pieces (ω exactly
    at a fold or a stability change) is counted once, as the later piece.

    Parameters
    ----------
    pieces : sequence of BranchPiece
    omega : float
        Excitation frequency [rad/s].

    Returns
    -------
    list of (float, bool)
        (amplitude [m], stable), sorted by amplitude.
    """
    found = []
    for k, p in enumerate(pieces):
        if not p.omega_rad_s[0] <= omega <= p.omega_rad_s[-1]:
            continue
        if k + 1 < len(pieces) and omega == p.end_omega_rad_s:
            continue  # the same point starts piece k + 1
        found.append((float(np.interp(omega, p.omega_rad_s, p.amplitude_m)), p.stable))
    return sorted(found)
