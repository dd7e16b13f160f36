"""Regularised kinks: the ramp max(u, 0) smoothed over a stated width.

A dead band or a unilateral contact has the force ∝ max(u, 0) of a penetration u. Harmonic
balance and Newton handle the kink exactly (the AFT Jacobian is exact on each piece), but an
implicit integrator or a continuation across a grazing may want a C¹ law; the ramp is then
replaced on |u| < w/2 by the parabola that matches value and slope at both ends:

    r_w(u) = 0                      u ≤ −w/2,
             (u + w/2)²/(2w)        |u| < w/2,
             u                      u ≥ w/2,

with r_w − max(u, 0) ≤ w/8 (at u = 0) and r_w' continuous (piecewise linear).
"""

from __future__ import annotations

import numpy as np

from thrustdyn.errors import InputError


def regularised_ramp(u: np.ndarray, width: float) -> tuple[np.ndarray, np.ndarray]:
    """r_w(u) and its derivative (module docstring).

    Parameters
    ----------
    u : numpy.ndarray
        Penetrations (any unit).
    width : float
        Regularisation width w > 0 (the unit of u).

    Returns
    -------
    value, slope : numpy.ndarray
        r_w(u) (unit of u) and dr_w/du [-].

    Raises
    ------
    InputError
        For w ≤ 0 or not finite.
    """
    if not (np.isfinite(width) and width > 0):
        raise InputError("width", width, "a regularisation width must be finite and > 0")
    u = np.asarray(u, dtype=float)
    h = 0.5 * width
    inside = np.abs(u) < h
    value = np.where(u >= h, u, np.where(inside, (u + h) ** 2 / (2 * width), 0.0))
    slope = np.where(u >= h, 1.0, np.where(inside, (u + h) / width, 0.0))
    return value, slope
