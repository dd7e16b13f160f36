"""Dead-band rattling: a collar free to fly across a band where neither face carries a film,
bouncing on the loaded face under the static load
(:func:`thrustdyn.studies.rattling.rattling_backbone`, the exact piecewise period).

The amplitudes the band allows run from the smallest amplitude a probe resolves
(``min_amplitude_m``, 1 µm by default: on a film that ends in a jump the collar rests on the
jump and its bounce frequency grows without bound as the bounce shrinks) up to a flight that
just reaches the opposite face (release height x_max − x_eq up to the band's far edge). The
frequency over them is the mechanism's band [f_low, f_high]; its line is reported at the
band's geometric centre √(f_low·f_high) with half the band as its uncertainty (which frequency a machine shows depends
on the amplitude its forcing keeps up). The amplitude is not predicted: a rattling collar's
amplitude is set by what drives it (impacts, a forcing), not by the backbone (stated in
``reason``).
"""

from __future__ import annotations

import numpy as np

from thrustdyn.units import m_to_um

from .mechanism import DISCRIMINATING_TESTS, Mechanism, absent

NAME = "dead-band rattling"


def dead_band_rattling(force, mass_kg: float, static_load_N: float, dead_band_m,
                       film_start_m: float, *, n_amplitudes: int = 12,
                       min_amplitude_m: float = 1e-6, evidence=()) -> Mechanism:
    """Rattling band of a collar in a dead band under a static load.

    Parameters
    ----------
    force : callable
        x [m] -> F(x) [N] (vectorised, decreasing; x from the direct side, F > 0 towards
        +x), e.g. ``lambda x: curves.force(x)[0]``.
    mass_kg : float
        Collar (rotor) mass [kg].
    static_load_N : float
        W [N] on the direct face; 0 leaves the collar floating (no backbone: absent).
    dead_band_m : tuple of float or None
        (low, high) of the band [m] (``BearingCurves.dead_band_m``); None: absent.
    film_start_m : float
        A position on the loaded film with F > W [m] (the law's first position).
    n_amplitudes : int
        Release heights of the backbone (geometric).
    min_amplitude_m : float
        Smallest release height x_max − x_eq [m] (module docstring).
    evidence : sequence of str, optional
        Inputs and assumptions behind the law.

    Returns
    -------
    Mechanism
        ``band_Hz``; ``details``: the amplitudes [µm] and frequencies [Hz] of the backbone,
        the equilibrium and band [µm].
    """
    from thrustdyn.studies.rattling import rattling_backbone

    why = tuple(evidence) + ("quasi-static force law, frozen pad tilt, no squeeze damping "
                             "(a conservative backbone)",
                             f"rigid collar of {mass_kg:g} kg under {static_load_N:g} N",
                             f"amplitudes from {m_to_um(min_amplitude_m):g} µm to the band's "
                             "far face")
    if dead_band_m is None:
        return absent(NAME, "no dead band: a film carries at every collar position", why)
    lo, hi = (float(v) for v in dead_band_m)
    if not static_load_N > 0:
        return absent(NAME, f"zero load: the collar floats in the {m_to_um(lo):.4g}-"
                      f"{m_to_um(hi):.4g} µm band; its flight frequency is set by its speed, "
                      "not by an amplitude (no backbone)", why)
    bracket = (float(film_start_m), lo)
    probe = rattling_backbone(force, mass_kg, static_load_N, [1e-3 * (hi - lo)], bracket,
                              dead_band_m=(lo, hi))
    x_eq = probe.equilibrium_m
    h_max = 0.999 * (hi - x_eq)
    h_min = min(float(min_amplitude_m), 0.5 * h_max)
    heights = np.geomspace(h_min, h_max, n_amplitudes)
    bb = rattling_backbone(force, mass_kg, static_load_N, heights, bracket,
                           dead_band_m=(lo, hi))
    f = np.asarray(bb.frequency_Hz)
    f_lo, f_hi = float(f.min()), float(f.max())
    return Mechanism(NAME, True, frequency_Hz=float(np.sqrt(f_lo * f_hi)), amplitude_um=None,
                     uncertainty_Hz=0.5 * (f_hi - f_lo), band_Hz=(f_lo, f_hi),
                     details={"amplitude_um": [m_to_um(float(a)) for a in bb.amplitude_m],
                              "frequency_Hz": f.tolist(),
                              "equilibrium_um": m_to_um(x_eq),
                              "dead_band_um": [m_to_um(lo), m_to_um(hi)]},
                     evidence=why, discriminating_test=DISCRIMINATING_TESTS[NAME],
                     reason="a rattling amplitude is set by what drives it (impacts, a "
                            "forcing), not by the backbone: the band lists the frequency over "
                            "the amplitudes the dead band allows")
