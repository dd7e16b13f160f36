"""The forced response of a one-mass model floating at zero load inside its dead bands.

With a directed supply the collar of each bearing may float at zero load in a dead band where
neither face carries a film (``BearingCurves.dead_band_m``: F = C = 0 there). The one-mass
model then has no film stiffness or damping at its stated floating state (every collar at its
band's centre, :func:`thrustdyn.models.axial.one_mass.floating_position`), and harmonic balance
cannot fix the orbit's mean (its zeroth harmonic is free: a singular balance). While the orbit
stays inside every band the motion is exact in closed form: the shaft is a free mass,

    m·u'' = A0·sin(ωt)   ->   u(t) = −A0/(m·ω²)·sin(ωt),

about the stated mean (the centre), no other harmonic, and it reaches no face as long as the
amplitude X = A0/(m·ω²) is below every bearing's half band, X < (high − low)/2: above the
frequency ω_free = √(A0/(m·b_min)), b_min the smallest half band. Below it the collar strikes a
face every cycle (an impacting motion through the clearance that this closed form does not
give: ``thrustdyn transient`` integrates it from the stated start). The orbit is neutrally
stable, not asymptotically: its Floquet multipliers are 1 twice (a neighbouring mean is an
orbit too, and a drift velocity carries the collar to a face).
"""

from __future__ import annotations

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.solvers.continuation import FrequencyResponse, PeakPoint
from thrustdyn.units import m_to_um, rad_s_to_hz

FLOATING_POINTS = 201
"""Frequencies of a floating response over its range (evenly spaced in ω)."""


def half_bands_m(system) -> np.ndarray:
    """Each bearing's margin from its floating collar datum to the nearer face [m].

    Parameters
    ----------
    system : OneMassAxialModel
        A model that floats (``system.floats``).

    Returns
    -------
    numpy.ndarray
        (n_bearings,) min(x_ref − low, high − x_ref) [m]: the half band at the band's centre.
    """
    x = system.collar_positions(np.array(system.equilibrium_position_m))
    out = []
    for b, xi in zip(system.bearings, np.ravel(x)):
        lo, hi = b.law.dead_band_m
        out.append(min(float(xi) - lo, hi - float(xi)))
    return np.array(out)


def free_band_frequency_rad_s(system) -> float:
    """ω_free = √(A0/(m·b_min)): above it the floating orbit stays inside every band [rad/s].

    Parameters
    ----------
    system : OneMassAxialModel
        A model that floats, with its excitation amplitude A0 [N].

    Returns
    -------
    float
        ω_free [rad/s] (0 without excitation).
    """
    return float(np.sqrt(abs(system.excitation_N) / (system.mass_kg * half_bands_m(system).min())))


def floating_response(system, omega_range, harmonics: int = 1,
                      n_points: int = FLOATING_POINTS) -> FrequencyResponse:
    """The exact periodic response of a floating one-mass model (module docstring).

    Parameters
    ----------
    system : OneMassAxialModel
        A model that floats (``system.floats``: zero load inside every bearing's dead band).
    omega_range : (float, float)
        Excitation frequency range [rad/s].
    harmonics : int
        Harmonic order H of the returned coefficients (all harmonics above the first are 0).
    n_points : int
        Frequencies over the part of the range where the orbit stays inside the bands.

    Returns
    -------
    FrequencyResponse
        Over [max(ω_lo, ω_free), ω_hi]: coefficients (mean = the stated floating position,
        the sine coefficient −A0/(m·ω²)), films and margins over the orbit, multipliers
        1 and 1 (``stable`` False: neutral), no folds; ``success`` False with a message when
        the range starts below ω_free.

    Raises
    ------
    InputError
        When the orbit reaches a face at every frequency of the range (ω_hi ≤ ω_free).
    """
    if not getattr(system, "floats", False):
        raise InputError("system", type(system).__name__, "does not float in a dead band")
    lo, hi = (float(w) for w in omega_range)
    w_free = free_band_frequency_rad_s(system)
    band = half_bands_m(system)
    if not hi > w_free:
        raise InputError("static_load_kN", 0.0, (
            f"at zero load the collar floats in the dead band (half band {m_to_um(band.min()):.4g}"
            f" µm) and its forced orbit A0/(m·ω²) exceeds it up to {rad_s_to_hz(w_free):.4g} Hz,"
            " over the whole range: it strikes a face every cycle (an impacting motion, not a "
            "harmonic-balance branch: `thrustdyn transient` integrates it)"))
    start = max(lo, w_free * (1.0 + 1e-9))
    omega = np.linspace(start, hi, int(n_points))
    m, A0 = float(system.mass_kg), float(system.excitation_N)
    u0 = float(system.equilibrium_position_m)
    X = A0 / (m * omega**2)  # zero-to-peak of u = u0 − X·sin(ωt)
    C = np.zeros((omega.size, 2 * harmonics + 1, 1))
    C[:, 0, 0] = u0
    C[:, 2, 0] = -X
    tau = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    U = u0 - X[:, None] * np.sin(tau)[None, :]  # (n_points, samples)
    flat = U.reshape(1, -1)
    gaps = np.asarray(system.gaps(flat)).reshape(-1, omega.size, tau.size).min(axis=(0, 2))
    films = np.asarray(system.films(flat)).reshape(-1, omega.size, tau.size).min(axis=(0, 2))
    # the free mass's monodromy [[1, T], [0, 1]]: multipliers 1, 1
    mult = np.ones((omega.size, 2), dtype=complex)
    message = ""
    if start > lo:
        message = (f"below {rad_s_to_hz(start):.4g} Hz the floating collar's orbit "
                   f"A0/(m·ω²) exceeds the half band {m_to_um(band.min()):.4g} µm: it strikes a "
                   "face every cycle (impacting; not given here, `thrustdyn transient` "
                   "integrates it)")
    return FrequencyResponse(
        omega_rad_s=omega, coefficients_m=C, amplitude_m=X[:, None].copy(),
        peak_to_peak_m=2.0 * X[:, None], mean_m=C[:, 0, :].copy(), min_gap_m=gaps,
        min_film_m=films, multipliers=mult, stable=np.zeros(omega.size, dtype=bool),
        is_fold=np.zeros(omega.size, dtype=bool), folds=(),
        peak=PeakPoint(omega_rad_s=float(omega[0]), amplitude_m=float(X[0]), dof=0),
        bistable_intervals=(), harmonics=int(harmonics), n_samples=tau.size,
        iterations=np.zeros(omega.size, dtype=int), success=not message, message=message,
        stability_method="none")


def axial_frequency_response(system, omega_range, harmonics: int, **options) -> FrequencyResponse:
    """The frequency response of an axial model: harmonic balance with continuation, or, for a
    one-mass model floating at zero load in its dead bands, :func:`floating_response`.

    Parameters
    ----------
    system : MechanicalSystem
        The axial model.
    omega_range : (float, float)
        Excitation frequency range [rad/s].
    harmonics : int
        Harmonic order H.
    **options
        Passed to :func:`thrustdyn.solvers.continuation.frequency_response` (not used by a
        floating model).

    Returns
    -------
    FrequencyResponse
    """
    if getattr(system, "floats", False):
        return floating_response(system, omega_range, harmonics)
    from thrustdyn.solvers.continuation import frequency_response

    return frequency_response(system, omega_range, harmonics=harmonics, **options)
