"""The axial proximity probe facing a collar face, and the signal it records.

A probe at radius r and angle φ (from the x axis, towards y) reads the face's axial
displacement there,

    p = w + r·(θx·sin φ − θy·cos φ),

positive towards +z (a probe looking at the face from the +z side sees its gap shrink by p):
a face point at (X, Y) = r(cos φ, sin φ) moves by θx·Y − θy·X along z under the section
rotations (θx, θy) of the lateral model. Used by the linear analyses (linear.py) and the
reduced nonlinear system (reduced.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import InputError


@dataclass(frozen=True)
class AxialProbe:
    """An axial proximity probe on collar ``collar`` (index) at radius_m [m], angle_rad [rad].

    Attributes
    ----------
    collar : int
        Index of the collar in the system's collars.
    radius_m : float
        Radius of the probe on the collar face [m].
    angle_rad : float
        Angle of the probe about the axis [rad].
    """

    collar: int
    radius_m: float
    angle_rad: float = 0.0


def check_probe(system, probe: AxialProbe) -> AxialProbe:
    """InputError unless the probe faces a collar face (inner < r ≤ outer radius).

    Parameters
    ----------
    system : CoupledRotor
        The coupled rotor (its collars with face radii).
    probe : AxialProbe
        The probe.

    Returns
    -------
    AxialProbe
        The probe, unchanged.

    Raises
    ------
    InputError
        For a bad collar index, a collar without face radii, a radius outside the face or a
        non-finite angle.
    """
    if not (isinstance(probe.collar, (int, np.integer)) and 0 <= probe.collar < len(system.collars)):
        raise InputError("probe.collar", probe.collar,
                         f"must be a collar index in [0, {len(system.collars) - 1}]")
    c = system.collars[probe.collar]
    if c.face_radii_m is None:
        raise InputError("probe.radius_m", probe.radius_m,
                         f"collar {c.name!r} has no face radii to check the probe against")
    lo, hi = c.face_radii_m
    if not (np.isfinite(probe.radius_m) and lo < probe.radius_m <= hi):
        raise InputError("probe.radius_m", probe.radius_m,
                         f"outside the face of collar {c.name!r} ({lo!r} m, {hi!r} m]")
    if not np.isfinite(probe.angle_rad):
        raise InputError("probe.angle_rad", probe.angle_rad, "must be finite")
    return probe


def probe_row(system, probe: AxialProbe) -> np.ndarray:
    """Row vector P with p = P·z (the probe signal as a linear function of the DOFs).

    p = w + r·sin(φ)·θx − r·cos(φ)·θy at the collar node (r the probe radius, φ its angle).

    Parameters
    ----------
    system : CoupledRotor
        The coupled rotor.
    probe : AxialProbe
        The probe (checked with :func:`check_probe`).

    Returns
    -------
    numpy.ndarray
        P, shape (n_dof,) [m/m on w, m/rad on the tilts].
    """
    check_probe(system, probe)
    node = system.collars[probe.collar].node
    P = np.zeros(system.n_dof)
    P[system.node_dof(node, "w")] += 1.0
    P[system.node_dof(node, "theta_x")] += probe.radius_m * np.sin(probe.angle_rad)
    P[system.node_dof(node, "theta_y")] -= probe.radius_m * np.cos(probe.angle_rad)
    return P
