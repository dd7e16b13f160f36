"""Collar positions across the float, refined towards both ends where the films close.

x(u) = cl/2 + (cl/2 − x_edge)·sin(π·u/2), u uniform on [−1, 1]: the spacing shrinks like
(1 − |u|) towards both ends, where the film forces grow like 1/h². The grid is built on the
lower half and mirrored, x_{n−1−i} = cl − x_i exactly, so that with identical sides the direct
films {x_i} and the reverse films {cl − x_i} are the same set (one per-side curve serves both).
"""

from __future__ import annotations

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
