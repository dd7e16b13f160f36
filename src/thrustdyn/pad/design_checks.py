"""Design checks of a pad solution against the user's limits (warnings, not errors).

A converged film can still be one no engineer would run: a white-metal pad far above its
temperature limit, a film thinner than the surfaces allow, a laminar model applied where
the local Reynolds number says the film is turbulent, an oil temperature (at the cold
inlet or the hot outlet) outside the range where the lubricant's viscosity law holds, or an
oil supply below what the flooded pad draws (a starved inlet). design_checks names each such
finding with its value and its limit; the limits are the user's (DesignLimits), the defaults are
common design values, stated here so they are visible.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from thrustdyn.lubricant.oil import _Validated
from thrustdyn.pad.solution import PadSolution
from thrustdyn.units import kelvin_to_celsius, m3_s_to_l_min, m_to_um


class DesignLimits(_Validated):
    """Limits a pad solution is checked against (set your own for your pad and oil).

    Parameters
    ----------
    max_temperature_C : float
        Film temperature limit [°C] (default 130 °C, usual for tin-based white metal).
    min_film_um : float
        Smallest minimum film [µm] the surfaces allow (default 10 µm).
    check_flow_regime : bool
        Warn when a laminar solution has Re_max above the turbulence onset.
    """

    max_temperature_C: float = Field(
        130.0, gt=0.0, description="Film temperature limit [°C]: 130 °C is a usual limit for "
        "tin-based white metal (babbitt) pads; the adiabatic film temperature stands for the "
        "pad surface's")
    min_film_um: float = Field(
        10.0, gt=0.0, description="Smallest minimum film [µm] the surfaces (finish, flatness, "
        "filtration) allow")
    check_flow_regime: bool = Field(
        True, description="Warn when a laminar solution has Re_max above the turbulence onset")


def operating_checks(lubricant, coldest_K: float, hottest_K: float, h_min_m: float,
                     limits: DesignLimits | None = None, where: str = "") -> list[str]:
    """Findings of an operating state given by its extreme values (pad or bearing tables).

    Parameters
    ----------
    lubricant : Lubricant or None
        The oil (its viscosity law's validity range); None: not checked.
    coldest_K, hottest_K : float
        Coldest (the inlet) and hottest film temperature [K].
    h_min_m : float
        Smallest film [m].
    limits : DesignLimits, optional
        The limits; default ``DesignLimits()``.
    where : str
        What is checked (prefix of each sentence).

    Returns
    -------
    list of str
        One sentence per finding (value and limit); empty when none.
    """
    lim = limits if limits is not None else DesignLimits()
    prefix = f"{where}: " if where else ""
    found = []
    t_max_C = kelvin_to_celsius(hottest_K)
    h_min_um = m_to_um(h_min_m)
    if t_max_C > lim.max_temperature_C:
        found.append(f"{prefix}T_max = {t_max_C:.1f} °C exceeds the pad temperature limit "
                     f"{lim.max_temperature_C:g} °C")
    if h_min_um < lim.min_film_um:
        found.append(f"{prefix}h_min = {h_min_um:.2f} µm is below the minimum film "
                     f"{lim.min_film_um:g} µm")
    if lubricant is not None:
        found += lubricant.validity_findings(coldest_K, hottest_K, where)
    return found


def design_checks(solution: PadSolution, limits: DesignLimits | None = None,
                  turbulence_onset_reynolds: float = 1000.0, lubricant=None) -> list[str]:
    """Findings of a pad solution against design limits (warnings, never errors).

    Parameters
    ----------
    solution : PadSolution
        A converged pad solution.
    limits : DesignLimits, optional
        The limits; default ``DesignLimits()``.
    turbulence_onset_reynolds : float
        Local Reynolds number Re = ρΩrh/μ above which a laminar film is out of its regime [-].
    lubricant : Lubricant, optional
        The oil of the solution: its film temperatures (coldest and hottest) are checked
        against the validity range of its viscosity law (``Lubricant.validity_range_C``).

    Returns
    -------
    list of str
        One sentence per finding, with its value and its limit; empty when none.
    """
    lim = limits if limits is not None else DesignLimits()
    temperature = np.asarray(solution.temperature_K, dtype=float)
    coldest = min(float(np.min(temperature)), float(solution.inlet_temperature_K)) \
        if temperature.size else float(solution.inlet_temperature_K)
    found = operating_checks(lubricant, coldest, solution.T_max_K, solution.h_min_m, lim)
    if lim.check_flow_regime and not solution.turbulent and \
            solution.Re_max > turbulence_onset_reynolds:
        found.append(f"Re_max = {solution.Re_max:.0f} exceeds the turbulence onset "
                     f"{turbulence_onset_reynolds:g}: the laminar film model is outside its "
                     "regime there (try the turbulent option)")
    if solution.supply_flow_m3_s is not None and solution.inlet_fill_fraction < 1.0:
        supplied = f"oil supply {m3_s_to_l_min(solution.supply_flow_m3_s):.4g} l/min per pad"
        # a uniform layer starves the rows whose leading-edge gap is wider than it, even when
        # the supply exceeds the flooded film's inflow (pad.supply, "Inlet layer")
        why = (f"below the flooded demand {m3_s_to_l_min(solution.flow_demand_m3_s):.4g} l/min"
               if solution.inlet_layer_m is None else
               f"lays a {m_to_um(solution.inlet_layer_m):.4g} µm layer, thinner than the "
               "leading-edge gap on part of the pad's width")
        found.append(f"{supplied} {'is ' if solution.inlet_layer_m is None else ''}{why}: the inlet "
                     f"is starved (fill fraction {solution.inlet_fill_fraction:.3f}, film over "
                     f"{100.0 * solution.wetted_arc_rad / solution.theta_rad[-1]:.0f} % of the arc)")
    return found


FINDING_KINDS = (
    ("validity", ("outside its regime", "viscosity law")),
    ("limit", ("pad temperature limit", "below the minimum film", "the inlet is starved",
               "too small for a film")),
)
"""What a design-check sentence is about, by the words the checks write: "validity" (a number
beyond the model's validity range: the laminar film in turbulence, the oil's viscosity law
beyond its range; results there are extrapolations) or "limit" (a state a bearing should not
run at: pad temperature, minimum film, a starved or dry inlet)."""

FINDING_KIND_TITLES = {"validity": "beyond the model's validity range",
                       "limit": "beyond limits a bearing should not run at",
                       "other": "other findings"}
"""The kinds of :data:`FINDING_KINDS` in words (how reports head them)."""


def finding_kind(sentence: str) -> str:
    """What a design-check sentence is about (:data:`FINDING_KINDS`).

    Parameters
    ----------
    sentence : str
        One finding of :func:`design_checks`, :func:`operating_checks`, the bearing checks or
        the lubricant's validity findings.

    Returns
    -------
    str
        "validity", "limit", or "other" for a sentence naming neither.
    """
    for kind, phrases in FINDING_KINDS:
        if any(phrase in sentence for phrase in phrases):
            return kind
    return "other"
