"""Frequency-dependent (reduced) axial coefficients of a bearing with pad inertia J_pad.

At collar position x, each side's pads are solved (free-tilt equilibrium), their 3x3 restoring
coefficients condensed onto the axial DOF with the pad inertia (condensation.py), and the sides
added: k(x, ω) = N_dir·k_pad,dir(x, ω) + N_rev·k_pad,rev(cl − x, ω), likewise c. ω → 0 gives
the free-tilt (massless pad) limit, ω → ∞ the frozen-tilt one. A starved side's inlet fill
may be lagged (``fill_lag=True``), for either inlet layer of the side's supply: the
film-fraction inlet's void (:class:`thrustdyn.pad.dynamics.FillLag`) or the uniform-thickness
inlet's starved strip (:class:`thrustdyn.pad.dynamics.InletStripLag`).
"""

from __future__ import annotations

import numpy as np

from thrustdyn.bearing.condensation import reduced_coefficients_from_pad
from thrustdyn.errors import InputError


def side_pad_coefficients(bearing, geometry, film_m: float, fill_lag: bool = False):
    """Restoring 3×3 coefficients of one pad of a side at its pivot film (free-tilt equilibrium).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        Lubricant, operating point and pad options.
    geometry : PadGeometry
        The side's pads.
    film_m : float
        Pivot film [m].

    fill_lag : bool
        Also return the lagged inlet fill of a starved pad (None when not starved).

    Returns
    -------
    K, C : numpy.ndarray
        3×3 (:func:`thrustdyn.pad.pad_dynamic_coefficients`); with ``fill_lag``, K, C and
        the lag of the side's inlet layer (:func:`thrustdyn.pad.dynamics.pad_fill_lag`:
        FillLag, InletStripLag or None).
    """
    from thrustdyn.pad import pad_dynamic_coefficients, solve_pad_film

    sol = solve_pad_film(geometry, bearing.lubricant, film_m=film_m,
                         speed_rad_s=bearing.speed_rad_s,
                         inlet_temperature_K=bearing.inlet_temperature_K,
                         options=bearing.pad_options, supply=bearing.oil_supply)
    K, C = pad_dynamic_coefficients(geometry, bearing.lubricant, sol, bearing.pad_options)
    if not fill_lag:
        return K, C
    from thrustdyn.pad.dynamics import pad_fill_lag

    return K, C, pad_fill_lag(geometry, bearing.lubricant, sol, bearing.pad_options)


def _inertia(geometry, omega) -> float:
    if geometry.pad_inertia_kg_m2 is None:
        if np.any(np.asarray(omega) > 0):
            raise InputError("pad_inertia_kg_m2", None,
                             f"the pads of {geometry.name!r} have no inertia J_pad; needed for ω > 0")
        return 0.0
    return float(geometry.pad_inertia_kg_m2)


def reduced_coefficients(bearing, x_m: float, frequency_rad_s, fill_lag: bool = False):
    """Frequency-dependent axial stiffness and damping of the whole bearing with pad inertia.

    k(x, ω) = N_dir·k_pad,dir(x, ω) + N_rev·k_pad,rev(cl − x, ω), likewise c, each pad's tilts
    condensed out with its inertia J (:func:`reduced_coefficients_from_pad`).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing.
    x_m : float
        Collar position in (0, cl) [m].
    frequency_rad_s : float or array_like
        ω [rad/s] (ω > 0 needs the pads' inertia).
    fill_lag : bool
        A starved side's fill as lagged states, for the inlet layer of the bearing's supply
        (``bearing.oil_supply.inlet_layer``): the film-fraction inlet's void
        (:class:`thrustdyn.pad.dynamics.FillLag`, τ = 2(2π/N − φ_w)/Ω) or the
        uniform-thickness inlet's starved strip (:class:`thrustdyn.pad.dynamics.InletStripLag`);
        False (default): quasi-static fill, today's coefficients.

    Returns
    -------
    k, c : float or numpy.ndarray
        [N/m] and [N·s/m], of the shape of ``frequency_rad_s``.

    Raises
    ------
    InputError
        For x outside the float, or ω > 0 without pad inertia.
    """
    x = float(x_m)
    cl = bearing.clearance_m
    if not (np.isfinite(x) and 0 < x < cl):
        raise InputError("x_m", x_m, f"outside the float (0, cl = {cl!r} m)")
    omega = np.asarray(frequency_rad_s, dtype=float)
    k = np.zeros(omega.shape)
    c = np.zeros(omega.shape)
    for side, geometry, film in (("direct", bearing.direct, x),
                                 ("reverse", bearing.reverse_geometry, cl - x)):
        if fill_lag:
            K, C, lag = side_pad_coefficients(bearing.side_bearing(side), geometry, film, True)
        else:
            (K, C), lag = side_pad_coefficients(bearing.side_bearing(side), geometry, film), None
        k_pad, c_pad = reduced_coefficients_from_pad(K, C, _inertia(geometry, omega), omega, lag)
        k = k + geometry.n_pads * k_pad
        c = c + geometry.n_pads * c_pad
    if omega.ndim == 0:
        return float(k), float(c)
    return k, c
