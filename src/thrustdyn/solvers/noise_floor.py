"""Noise floors: outputs a computation cannot tell from zero are stored as zero, phases as NaN.

A quantity that is zero in exact arithmetic (zero by symmetry: the aligned collar's tilt under
an axial force, the axial motion of a bending mode) comes out of floating-point arithmetic as
round-off, and a quantity a solver resolves only to its tolerance holds that tolerance's
residue. Stored as numbers they read as results: a phase of a 1e-25 m response, an axial
energy fraction of 1e-22, a spectrum line at the integration's noise. Each kind of output has
one floor here, relative to its *related scale* (the largest quantity of the same computation
in the same units); a value at or below ``relative × scale`` is stored as exactly 0 (an
amplitude, a fraction) and its phase as NaN, and the stored variable carries the floor in its
attributes (:meth:`NoiseFloor.attrs`); a summary (JSON, report) gives :data:`BELOW_FLOOR`
instead of a number (:func:`reported`).

- :data:`LINEAR_RESPONSE`, a direct solve of the dynamic stiffness D = K − ω²M + iωC:
  1e-12 of the largest response quantity at that frequency. A backward-stable LU solve gives
  every component to about n·ε·κ(D) of the largest (ε = 2.2e-16, n ~ 100 DOF, κ(D) well below
  1e4 on the rig rotor in its band); zero-by-symmetry components come out at about 1e-16 of it.
- :data:`ENERGY_SHARE`, a mode's kinetic-energy share in a group of DOFs: 1e-12 (of 1). A
  quadratic form of the shape: a component that is zero by symmetry holds the eigensolver's
  round-off (about ε·‖A‖/gap, at most 1e-10 of the shape), whose square is at most 1e-20;
  1e-12 is an amplitude ratio of 1e-6, far below any coupling the models resolve.
- a harmonic-balance coefficient (:func:`harmonic_balance_floor`): the Newton tolerance tol
  (relative residual) times the point's largest harmonic amplitude. Newton stops there, so a
  harmonic below it is not resolved by the solve.
- a line in the spectrum of a time integration started on an HB orbit
  (:func:`spectrum_floor`): max(rtol, |c_H|/|c_1|) of the 1x line. The start misses the orbit
  by about the first neglected harmonic (not larger than the last kept one, c_H, for a
  converging Fourier series) and relaxes from it through the window, spreading over every
  bin; the integrator's rtol is the other source.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BELOW_FLOOR = "below the floor"
"""What a summary (JSON, report) gives instead of a value at or below its noise floor."""


@dataclass(frozen=True)
class NoiseFloor:
    """One kind of output's floor: values at or below ``relative × scale`` are noise.

    Attributes
    ----------
    kind : str
        What is floored, in words ("linear response").
    relative : float
        The floor relative to the related scale [-].
    reason : str
        Why that floor (one sentence, stored with the values).
    """

    kind: str
    relative: float
    reason: str

    def below(self, values, scale) -> np.ndarray:
        """True where |values| ≤ relative × scale (broadcast; a zero scale floors only 0).

        Parameters
        ----------
        values : array_like
            Real or complex values (their modulus is compared).
        scale : float or array_like
            Related scale, broadcast against values, in the values' units.

        Returns
        -------
        numpy.ndarray of bool
        """
        return np.abs(np.asarray(values)) <= self.relative * np.abs(np.asarray(scale, float))

    def masked(self, values, scale) -> np.ndarray:
        """values with every entry at or below the floor set to exactly 0.

        Parameters
        ----------
        values : array_like
            Real or complex values.
        scale : float or array_like
            Related scale (see :meth:`below`).

        Returns
        -------
        numpy.ndarray
            A copy, same dtype.
        """
        out = np.array(values, copy=True)
        out[self.below(out, scale)] = 0
        return out

    def attrs(self, scale: float | None = None, units: str | None = None) -> dict:
        """NetCDF attributes of a floored variable: ``noise_floor_kind``,
        ``noise_floor_relative``, ``noise_floor_rule`` and, with a scalar scale, the absolute
        ``noise_floor`` (in ``units`` when given).

        Parameters
        ----------
        scale : float, optional
            The related scale, when one number (else the scale is per entry: the rule says of
            what).
        units : str, optional
            Units of the absolute floor.

        Returns
        -------
        dict
        """
        out = {"noise_floor_kind": self.kind, "noise_floor_relative": float(self.relative),
               "noise_floor_rule": self.reason}
        if scale is not None:
            out["noise_floor"] = float(self.relative * scale)
            if units:
                out["noise_floor_units"] = units
        return out


def masked_phase(values, zero) -> np.ndarray:
    """Phase angle of complex values [rad], NaN where ``zero`` (a floored value has none).

    Parameters
    ----------
    values : array_like
        Complex values.
    zero : array_like of bool
        Where the values were floored (:meth:`NoiseFloor.below`).

    Returns
    -------
    numpy.ndarray
    """
    return np.where(zero, np.nan, np.angle(values))


def reported(value, zero: bool):
    """A summary entry: :data:`BELOW_FLOOR` where floored, else the value as a float.

    Parameters
    ----------
    value : float
        The value.
    zero : bool
        Whether it is at or below its floor.

    Returns
    -------
    float or str
    """
    return BELOW_FLOOR if bool(zero) else float(value)


def reported_text(value, format_value) -> str:
    """Text of a summary entry: :data:`BELOW_FLOOR` as it is, a number through format_value.

    Parameters
    ----------
    value : float or str
        A :func:`reported` entry.
    format_value : callable
        float -> str (e.g. ``lambda v: f"{m_to_um(v):.3g} µm"``).

    Returns
    -------
    str
    """
    return BELOW_FLOOR if isinstance(value, str) and value == BELOW_FLOOR else format_value(value)


def harmonic_balance_floor(tol: float) -> NoiseFloor:
    """The floor of harmonic-balance coefficients solved by Newton to relative residual tol.

    Parameters
    ----------
    tol : float
        The Newton tolerance (relative residual) [-].

    Returns
    -------
    NoiseFloor
        relative = tol, against the response's largest harmonic amplitude at the same point.
    """
    return NoiseFloor("harmonic balance coefficient", float(tol),
                      "Newton stops at this relative residual: a harmonic below it times the "
                      "point's largest harmonic amplitude (tilts times the collar's outer "
                      "radius) is not resolved")


def spectrum_floor(rtol: float, truncation_ratio: float) -> NoiseFloor:
    """The floor of a line in the spectrum of a time integration started on an HB orbit.

    Parameters
    ----------
    rtol : float
        The integrator's relative tolerance [-].
    truncation_ratio : float
        |c_H| / |c_1| of the starting orbit's probe signal (its last kept harmonic over the
        first) [-].

    Returns
    -------
    NoiseFloor
        relative = max(rtol, truncation_ratio), against the 1x line.
    """
    return NoiseFloor("time-integration spectrum line", max(float(rtol), float(truncation_ratio)),
                      "the start on the HB orbit truncated at H harmonics misses about the first "
                      "neglected one (at most the last kept, |c_H|/|c_1| of the 1x line) and "
                      "relaxes from it through the window, as does the integrator's rtol error: "
                      "a line at or below max(rtol, |c_H|/|c_1|) times the 1x line is that noise")


LINEAR_RESPONSE = NoiseFloor(
    "linear response", 1e-12,
    "a direct solve of the dynamic stiffness gives each component to about n·eps·cond of the "
    "largest response quantity at that frequency (probe, collar axial, collar tilt times its "
    "outer radius); zero-by-symmetry responses come out at about 1e-16 of it")
"""Floor of a linear forced response (receptance) per frequency (module docstring)."""

ENERGY_SHARE = NoiseFloor(
    "modal energy share", 1e-12,
    "a quadratic form of the mode shape: components zero by symmetry hold the eigensolver's "
    "round-off (at most about 1e-10 of the shape), whose square is at most 1e-20")
"""Floor of a mode's kinetic-energy share in a group of DOFs (module docstring)."""
