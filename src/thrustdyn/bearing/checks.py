"""Design checks of a bearing at the collar positions a result uses (warnings, never errors).

A bearing curve is tabulated over nearly the whole float, down to films no bearing runs at;
what a result (an equilibrium, a response orbit) says about the bearing is judged at the
positions it actually visits. There each side's tabulated pad extremes (largest film
temperature T_max, smallest film h_min) are interpolated and checked, together with the inlet
temperature (the coldest oil), by thrustdyn.pad.design_checks.operating_checks: pad temperature
limit, minimum film, and the validity range of the lubricant's viscosity law at both ends;
and, for a laminar film model, the tabulated largest local Reynolds number Re_max = ρΩrh/μ
against the pad solver's turbulence onset (the laminar model outside its regime).
"""

from __future__ import annotations

import numpy as np

from thrustdyn.pad.design_checks import DesignLimits, operating_checks


def _lubricant_of(curves):
    from thrustdyn.lubricant import Lubricant

    data = curves.inputs.get("lubricant")
    if isinstance(data, Lubricant):
        return data
    if isinstance(data, dict):
        try:
            return Lubricant(**data)
        except Exception:  # noqa: BLE001 - curves read back from an older file: no oil check
            return None
    return None


def _side_extremes(table, positions_m):
    s = np.clip(np.asarray(positions_m, float).ravel(), table.position_m[0], table.position_m[-1])
    t_max = np.interp(s, table.position_m, table.T_max_K)
    h_min = np.interp(s, table.position_m, table.h_min_m)
    return float(np.max(t_max)), float(np.min(h_min))


def _side_reynolds(table, positions_m) -> float | None:
    if getattr(table, "Re_max", None) is None:
        return None
    s = np.clip(np.asarray(positions_m, float).ravel(), table.position_m[0], table.position_m[-1])
    return float(np.max(np.interp(s, table.position_m, table.Re_max)))


def _flow_regime_findings(curves, x, limits: DesignLimits, where: str) -> list[str]:
    options = curves.inputs.get("pad_options")
    if not limits.check_flow_regime or not isinstance(options, dict) or options.get("turbulent"):
        return []
    onset = options.get("turbulence_onset_reynolds")
    if not isinstance(onset, (int, float)):
        return []
    sides = [(side, _side_reynolds(table, s)) for side, table, s in (
        ("direct", curves.direct, x), ("reverse", curves.reverse, curves.clearance_m - x))]
    prefix = f"{where}: " if where else ""
    return [f"{prefix}{side} side Re_max = {re:.0f} exceeds the turbulence onset {onset:g}: "
            "the laminar film model is outside its regime there (try the turbulent option)"
            for side, re in sides if re is not None and re > onset]


def curves_design_checks(curves, x_m, limits: DesignLimits | None = None,
                         where: str = "") -> list[str]:
    """Findings of a bearing at the collar positions x_m (the direct side's position).

    Parameters
    ----------
    curves : BearingCurves
        The bearing's curves (side tables with T_max_K, h_min_m and, when tabulated,
        Re_max; the flow regime is checked for a laminar pad model, ``inputs["pad_options"]``).
    x_m : float or array_like
        Collar positions the result visits [m]; the worst over them is checked.
    limits : DesignLimits, optional
        The limits (default ``DesignLimits()``).
    where : str
        Name of the bearing or the result (prefix of each sentence).

    Returns
    -------
    list of str
        One sentence per finding; empty when none.
    """
    x = np.asarray(x_m, dtype=float).ravel()
    x = x[np.isfinite(x)]
    if x.size == 0:
        return []
    t_dir, h_dir = _side_extremes(curves.direct, x)
    t_rev, h_rev = _side_extremes(curves.reverse, curves.clearance_m - x)
    inlet_temperature_K = curves.inputs.get("inlet_temperature_K")
    hottest = max(t_dir, t_rev)
    coldest = float(inlet_temperature_K) if isinstance(inlet_temperature_K, (int, float)) else hottest
    lim = limits if limits is not None else DesignLimits()
    return operating_checks(_lubricant_of(curves), coldest, hottest, min(h_dir, h_rev),
                            lim, where) + _flow_regime_findings(curves, x, lim, where)


def side_solutions_checks(bearing, solutions, limits: DesignLimits | None = None,
                          where: str = "") -> list[str]:
    """Design checks (thrustdyn.pad.design_checks) of a bearing's pad solutions, per side.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing (its oil and the pad solver's turbulence onset).
    solutions : mapping of str to PadSolution
        Side name ("direct", "reverse") -> the pad solution of that side.
    limits : DesignLimits, optional
        The limits (default ``DesignLimits()``).
    where : str
        What the solutions belong to (prefix of each sentence).

    Returns
    -------
    list of str
        One sentence per finding, naming the side; empty when none.
    """
    from thrustdyn.pad.design_checks import design_checks

    onset = bearing.pad_options.turbulence_onset_reynolds
    prefix = f"{where}, " if where else ""
    return [f"{prefix}{side} side: {line}" for side, sol in solutions.items()
            for line in design_checks(sol, limits, onset, bearing.lubricant)]


def bearing_films_checks(bearing, direct_film_m: float, reverse_film_m: float,
                         limits: DesignLimits | None = None, where: str = "") -> list[str]:
    """Design checks of a bearing with its pads at given pivot films (both sides solved).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        The bearing.
    direct_film_m, reverse_film_m : float
        Pivot films of the direct and reverse pads [m].
    limits : DesignLimits, optional
        The limits (default ``DesignLimits()``).
    where : str
        What the films belong to (prefix of each sentence).

    Returns
    -------
    list of str
        :func:`side_solutions_checks` of the two pad solutions.
    """
    from thrustdyn.pad import solve_pad_film

    reverse = bearing.reverse if bearing.reverse is not None else bearing.direct
    solutions = {side: solve_pad_film(geometry, bearing.lubricant, film_m=film,
                                      speed_rad_s=bearing.speed_rad_s,
                                      inlet_temperature_K=bearing.inlet_temperature_K,
                                      options=bearing.pad_options)
                 for side, geometry, film in (("direct", bearing.direct, direct_film_m),
                                              ("reverse", reverse, reverse_film_m))}
    return side_solutions_checks(bearing, solutions, limits, where)
