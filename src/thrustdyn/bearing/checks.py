"""Design checks of a bearing at the collar positions a result uses (warnings, never errors).

A bearing curve is tabulated over nearly the whole float, down to films no bearing runs at;
what a result (an equilibrium, a response orbit) says about the bearing is judged at the
positions it actually visits. There each side's tabulated pad extremes (largest film
temperature T_max, smallest film h_min) are interpolated and checked, together with the inlet
temperature (the coldest oil), by thrustdyn.pad.design_checks.operating_checks: pad temperature
limit, minimum film, and the validity range of the lubricant's viscosity law at both ends.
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


def curves_design_checks(curves, x_m, limits: DesignLimits | None = None,
                         where: str = "") -> list[str]:
    """Findings of a bearing at the collar positions x_m (the direct side's position).

    Parameters
    ----------
    curves : BearingCurves
        The bearing's curves (side tables with T_max_K and h_min_m).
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
    inlet_K = curves.inputs.get("inlet_temperature_K")
    hottest = max(t_dir, t_rev)
    coldest = float(inlet_K) if isinstance(inlet_K, (int, float)) else hottest
    return operating_checks(_lubricant_of(curves), coldest, hottest, min(h_dir, h_rev),
                            limits, where)
