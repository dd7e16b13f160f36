"""Stability maps: the least damped mode of :func:`pad_stability` over two parameters.

The map is of one bearing (:func:`pad_stability`) or of several on one rigid rotor (a mapping
name -> bearing, :func:`shaft_pad_stability`; a bearing parameter then changes every one).
A parameter is either a field of the bearing (``clearance_m``, ``speed_rad_s``,
``inlet_temperature_K``; replaced with ``DoubleSidedBearing.with_changes``) or a keyword of
:func:`pad_stability` (``load_N``, ``rotor_mass_kg``, ``pad_inertia_kg_m2``,
``tilt_damping_N_m_s_rad``, ``pivot_damping_N_s_m``). Each row of the map (one value of the
first parameter) is one task: its points run in order with the pad solutions of the previous
point as the warm start (the result does not depend on it), rows run in worker processes
(``bearing.parallel.parallel_map``). A row may instead start every point from its bearing's
curves (``row_curves``: when the second parameter is not a bearing field a row is one bearing,
e.g. a clearance with loads along it): their equilibrium at the point's load gives both
sides' films and THD load slopes, so the Newton iteration needs one pad solve per side where
it needs three from the neighbouring point. The converged state is the same within the Newton
tolerances (gap 1e-10·cl, thrust 1e-7 of the side load). A point the pads cannot carry (FilmClosureError) is
recorded as not solved (``solved`` = 0; its values are then not defined and are stored as
NaN in the dataset only there).

The threshold where the least damped mode loses stability (``StabilityMap.thresholds``) is the
ζ = 0 crossing interpolated linearly in ζ between neighbouring solved points of opposite sign,
along either parameter; ``StabilityMap.verdict()`` states it, or that the whole map is stable
with its least ζ.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Sequence

import numpy as np
import xarray as xr

from thrustdyn.bearing.parallel import parallel_map
from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError
from thrustdyn.models.pad_stability.analysis import pad_stability, shaft_pad_stability
from thrustdyn.models.pad_stability.linear import KINDS
from thrustdyn.models.pad_stability.operating_point import OperatingPoint

def display_value(name: str, value: float) -> str:
    """A map parameter's value in its user unit ('600 µm', '10 kN', '55 °C', '14000 rpm').

    Parameters
    ----------
    name : str
        A map parameter (SI, unit in the name).
    value : float
        Its value [SI].

    Returns
    -------
    str
    """
    from thrustdyn.units import kelvin_to_celsius, m_to_um, n_to_kn, rad_s_to_rpm

    shown = {"clearance_m": (m_to_um, "µm"), "load_N": (n_to_kn, "kN"),
             "inlet_temperature_K": (kelvin_to_celsius, "°C"), "speed_rad_s": (rad_s_to_rpm, "rpm")}
    if name in shown:
        fn, unit = shown[name]
        return f"{float(fn(value)):.5g} {unit}"
    units = {**BEARING_PARAMETERS, **MODEL_PARAMETERS}
    return f"{float(value):.5g} {units.get(name, '')}".rstrip()


DISPLAY_NAMES = {"clearance_m": "clearance", "load_N": "static load",
                 "inlet_temperature_K": "inlet temperature", "speed_rad_s": "speed"}
"""Words for the map parameters in verdicts."""

BEARING_PARAMETERS = {"clearance_m": "m", "speed_rad_s": "rad/s", "inlet_temperature_K": "K"}
MODEL_PARAMETERS = {"load_N": "N", "rotor_mass_kg": "kg", "pad_inertia_kg_m2": "kg m2",
                    "tilt_damping_N_m_s_rad": "N m s rad-1", "pivot_damping_N_s_m": "N s m-1"}


@dataclasses.dataclass(frozen=True, eq=False)
class StabilityMap:
    """Least damped mode over (first, second): arrays of shape (n_first, n_second); where a real
    root grows (a divergence, not a mode) it stands in, with f = 0 and ζ = −1.

    Attributes
    ----------
    first, second : str
        Names of the two swept parameters (units in BEARING_PARAMETERS / MODEL_PARAMETERS).
    first_values, second_values : numpy.ndarray
        Their values, in those units.
    frequency_Hz : numpy.ndarray
        Damped frequency Im λ/2π of the least damped mode [Hz].
    damping_ratio : numpy.ndarray
        Its damping ratio [-].
    growth_rate_1_s : numpy.ndarray
        Its growth rate Re λ [1/s].
    kind : numpy.ndarray
        Its kind, an index into KINDS (−1: not solved).
    solved : numpy.ndarray
        True where the point was solved.
    inputs : dict
        The inputs of the map (JSON-able).
    operating_points : tuple or None
        With ``stability_map(keep_operating_points=True)``, per row a tuple per point of the
        static states solved there (a mapping name -> OperatingPoint for several bearings, an
        OperatingPoint for one; None where not solved), for another map to reuse
        (``stability_map(static_states=...)``); None otherwise. Not written to the dataset.
    """

    first: str
    first_values: np.ndarray
    second: str
    second_values: np.ndarray
    frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    growth_rate_1_s: np.ndarray
    kind: np.ndarray
    solved: np.ndarray
    inputs: dict
    operating_points: tuple | None = dataclasses.field(default=None, repr=False, compare=False)

    @property
    def stable(self) -> np.ndarray:
        """True where solved and every mode decays."""
        return self.solved & (np.where(self.solved, self.growth_rate_1_s, 0.0) < 0.0)

    def least_damped_point(self) -> tuple[int, int]:
        """(i, j) of the solved point of smallest damping ratio (ties at round-off: the lowest
        frequency, thrustdyn.solvers.linear.least_damped_index; (0, 0) when none is solved)."""
        from thrustdyn.solvers.linear import least_damped_index

        ok = np.flatnonzero(self.solved.ravel())
        if ok.size == 0:
            return 0, 0
        k = ok[least_damped_index(self.damping_ratio.ravel()[ok], self.frequency_Hz.ravel()[ok])]
        i, j = np.unravel_index(int(k), self.damping_ratio.shape)
        return int(i), int(j)

    def thresholds(self) -> list[dict]:
        """ζ = 0 crossings of the least damped mode between neighbouring solved points.

        Returns
        -------
        list of dict
            ``{"parameter": swept name, "value": crossing (SI), "fixed": other name,
            "at": its value (SI), "frequency_Hz": interpolated frequency}``; empty when the
            damping ratio keeps one sign over the map.
        """
        out = []
        z, f, ok = self.damping_ratio, self.frequency_Hz, self.solved
        for axis, (swept, values, fixed, others) in enumerate((
                (self.second, self.second_values, self.first, self.first_values),
                (self.first, self.first_values, self.second, self.second_values))):
            zz, ff, kk = (z, f, ok) if axis == 0 else (z.T, f.T, ok.T)
            for i, at in enumerate(others):
                for j in range(len(values) - 1):
                    if not (kk[i, j] and kk[i, j + 1]):
                        continue
                    a, b = zz[i, j], zz[i, j + 1]
                    if (a < 0) != (b < 0):
                        t = a / (a - b)
                        out.append({"parameter": swept,
                                    "value": float(values[j] + t * (values[j + 1] - values[j])),
                                    "fixed": fixed, "at": float(at),
                                    "frequency_Hz": float(ff[i, j] + t * (ff[i, j + 1] - ff[i, j]))})
        return out

    def verdict(self) -> str:
        """One sentence: stable over the whole map with its least ζ, or where it is lost."""
        solved = int(self.solved.sum())
        total = self.solved.size
        if solved == 0:
            return f"no point of the {total}-point map could be solved"
        i, j = self.least_damped_point()
        name = DISPLAY_NAMES.get
        least = (f"least ζ = {self.damping_ratio[i, j]:.4g} ({KINDS[self.kind[i, j]]}, "
                 f"{self.frequency_Hz[i, j]:.1f} Hz) at {name(self.first, self.first)} "
                 f"{display_value(self.first, self.first_values[i])}, "
                 f"{name(self.second, self.second)} "
                 f"{display_value(self.second, self.second_values[j])}")
        unsolved = "" if solved == total else f"; {total - solved} point(s) not solved"
        n_unstable = int((self.solved & ~self.stable).sum())
        if n_unstable == 0:
            return f"stable over the whole map ({solved} points); {least}{unsolved}"
        crossings = self.thresholds()
        where = "; ".join(f"ζ = 0 at {name(c['parameter'], c['parameter'])} "
                          f"{display_value(c['parameter'], c['value'])} "
                          f"({name(c['fixed'], c['fixed'])} "
                          f"{display_value(c['fixed'], c['at'])}, {c['frequency_Hz']:.1f} Hz)"
                          for c in crossings) or "no crossing between solved neighbours"
        return f"unstable at {n_unstable} of {solved} points; {where}; {least}{unsolved}"

    def to_dataset(self) -> xr.Dataset:
        dims = (self.first, self.second)
        units = {**BEARING_PARAMETERS, **MODEL_PARAMETERS}
        nan = np.where(self.solved, 1.0, np.nan)
        ds = xr.Dataset(
            {"frequency": (dims, self.frequency_Hz * nan, {"units": "Hz",
                           "long_name": "damped frequency Im lambda/2pi of the least damped "
                                        "mode"}),
             "damping_ratio": (dims, self.damping_ratio * nan, {"units": "1",
                               "long_name": "damping ratio of the least damped mode"}),
             "growth_rate": (dims, self.growth_rate_1_s * nan, {"units": "s-1"}),
             "kind": (dims, self.kind, {"units": "1", "long_name": "kind of the least damped "
                      "mode: index into the attribute kinds (-1: not solved)"}),
             "stable": (dims, self.stable.astype(np.int8), {"units": "1"}),
             "solved": (dims, self.solved.astype(np.int8), {"units": "1"})},
            coords={self.first: (self.first, self.first_values, {"units": units[self.first]}),
                    self.second: (self.second, self.second_values, {"units": units[self.second]})})
        ds.attrs["kinds"] = ", ".join(KINDS)
        return ds


def _changed(bearing, changes):
    if not changes:
        return bearing
    if isinstance(bearing, Mapping):
        return {name: b.with_changes(**changes) for name, b in bearing.items()}
    return bearing.with_changes(**changes)


def _extrapolated_side(older, newer, s: float):
    """SideState ``newer + s·(newer − older)``: film, pad load and the pad solution's tilts
    and temperature field extrapolated linearly (the film coefficients, pivot values and
    load slope of ``newer``). Only a warm start: nothing of it enters a result."""
    def ahead(a, b):
        return b + s * (b - a)

    sol_a, sol_b = older.solution, newer.solution
    film = ahead(older.film_m, newer.film_m)
    if not (film > 0.0 and math.isfinite(film)):
        return newer
    solution = dataclasses.replace(
        sol_b, film_pivot_m=film, pitch_rad=ahead(sol_a.pitch_rad, sol_b.pitch_rad),
        roll_rad=ahead(sol_a.roll_rad, sol_b.roll_rad),
        temperature_K=(ahead(sol_a.temperature_K, sol_b.temperature_K)
                       if sol_a.thermal and sol_b.thermal else sol_b.temperature_K))
    return dataclasses.replace(newer, film_m=film,
                               pad_load_N=ahead(older.pad_load_N, newer.pad_load_N),
                               solution=solution)


def extrapolated_operating_point(older: OperatingPoint, newer: OperatingPoint,
                                 s: float) -> OperatingPoint:
    """Warm start for the next point of a sweep: ``newer + s·(newer − older)``.

    The linear (secant) predictor along the swept parameter v, s = (v_next − v_new) /
    (v_new − v_old): the films, pad loads, pad tilts and temperature fields of both sides
    are extrapolated linearly from the two previous solved points, so the Newton of
    :func:`solve_operating_point` and the pads' THD coupling start closer to the new state
    than from ``newer`` alone. The result of the next point does not depend on it (within
    the Newton tolerances of :func:`solve_operating_point`).

    Parameters
    ----------
    older, newer : OperatingPoint
        The two previous solved points of the sweep (same bearing layout and grid).
    s : float
        Step ratio [-] (1 for equal steps).

    Returns
    -------
    OperatingPoint
        ``newer`` with extrapolated sides (a side whose extrapolated film would not be
        positive keeps ``newer``'s state).
    """
    sides = [_extrapolated_side(a, b, s) for a, b in zip(older.sides, newer.sides)]
    return dataclasses.replace(newer, direct=sides[0], reverse=sides[1],
                               load_N=newer.load_N + s * (newer.load_N - older.load_N))


def _predictor(history, values, j, shaft):
    """Warm start of point j from the last two solved points (consecutive: j−2, j−1), else
    the last one, else None."""
    if not history or history[-1][0] != j - 1:
        return None
    if len(history) < 2 or history[-2][0] != j - 2 or values[j - 1] == values[j - 2]:
        return history[-1][1]
    s = float((values[j] - values[j - 1]) / (values[j - 1] - values[j - 2]))
    (_, older), (_, newer) = history[-2], history[-1]
    if shaft:
        return {name: extrapolated_operating_point(older[name], newer[name], s)
                for name in newer}
    return extrapolated_operating_point(older, newer, s)


def least_damped_values(result) -> tuple[float, float, float, int]:
    """(frequency [Hz], ζ, growth rate [1/s], kind index) a map stores for one point.

    The least damped mode (its damped frequency), unless a real root grows (a divergence, not
    a mode): that root is less damped than any mode and stands in with f = 0, ζ = −1 and its
    growth rate −decay rate (the fastest one).

    Parameters
    ----------
    result : PadStabilityResult or ShaftPadStabilityResult
        The point's modes and non-oscillating roots.

    Returns
    -------
    tuple of (float, float, float, int)
    """
    diverging = [r for r in result.non_oscillating if r.decay_rate_1_s < 0.0]
    if diverging:
        r = min(diverging, key=lambda x: (x.decay_rate_1_s, KINDS.index(x.kind)))
        return 0.0, -1.0, -r.decay_rate_1_s, KINDS.index(r.kind)
    ld = result.least_damped
    return ld.frequency_Hz, ld.damping_ratio, ld.growth_rate_1_s, KINDS.index(ld.kind)


def _row(task):
    bearing, first, a, second, values, kwargs, row_curves, row_states, keep = task
    out = np.zeros((len(values), 4))
    solved = np.zeros(len(values), dtype=bool)
    states = [None] * len(values)
    history = []  # (index, operating point(s)) of the last solved points
    shaft = isinstance(bearing, Mapping)
    for j, b in enumerate(values):
        if row_curves is None:
            guesses = _predictor(history, values, j, shaft)
        elif history and history[-1][0] == j - 1 and "face" not in kwargs:
            # the row's curves, the first pad solves warm-started from the previous point
            last = history[-1][1]
            guesses = ({name: (c, last[name]) for name, c in row_curves.items()} if shaft
                       else (row_curves, last))
        else:
            guesses = row_curves
        settings = dict(kwargs)
        if row_states is not None and row_states[j] is not None:
            settings["static_states"] = row_states[j]  # solved by another map: taken as is
        changes = {}
        for name, value in ((first, a), (second, b)):
            (changes if name in BEARING_PARAMETERS else settings)[name] = float(value)
        point_bearing = _changed(bearing, changes)
        try:
            # a map stores the least damped mode only: the other modes are not labelled
            if shaft:
                result = shaft_pad_stability(point_bearing, initial=guesses,
                                             classify="least damped", **settings)
            else:
                result = pad_stability(point_bearing, initial=guesses, classify="least damped",
                                       **settings)
        except (FilmClosureError, ConvergenceError):
            continue
        out[j] = least_damped_values(result)
        solved[j] = True
        state = result.operating_points if shaft else result.operating_point
        history = (history + [(j, state)])[-2:]
        if keep:
            states[j] = state
    return out, solved, (tuple(states) if keep else None)


def stability_map(bearing, first: tuple[str, Sequence[float]], second: tuple[str, Sequence[float]],
                  *, workers: int | None = None, progress: bool = False,
                  row_curves: Sequence | None = None,
                  static_states: Sequence | None = None,
                  keep_operating_points: bool = False,
                  **pad_stability_kwargs) -> StabilityMap:
    """The least damped mode of :func:`pad_stability` over a grid of two parameters.

    Parameters
    ----------
    bearing : DoubleSidedBearing or mapping of str to DoubleSidedBearing
        One bearing, or the bearings on one rigid rotor (:func:`shaft_pad_stability`).
    first, second : (name, values)
        A parameter name (module docstring; SI, unit in the name) and its values.
    workers : int, optional
        Processes (None: every core; 1: serial).
    progress : bool
        A progress bar on stderr.
    row_curves : sequence, optional
        Per value of the first parameter, the curves every point of that row starts from: the
        row's BearingCurves (a mapping name -> BearingCurves for several bearings; the first
        pad solves of a point warm-started from the row's previous point), or None
        for a row whose points start from their neighbours (module docstring). Only when the
        second parameter is not a bearing field (a row is then one bearing). None: every row
        from the neighbours.
    static_states : sequence, optional
        Several bearings only: per row, per point, a mapping name -> OperatingPoint of the
        static states already solved there (a map of the same bearing on its own with
        ``keep_operating_points``, its ``operating_points``; a bearing carries the whole thrust
        whatever else is installed), taken as they are (:func:`shaft_pad_stability`
        ``static_states``); None for a row or point (or a bearing left out) solves it.
    keep_operating_points : bool
        Keep every point's static states in ``StabilityMap.operating_points``.
    **pad_stability_kwargs
        Everything else :func:`pad_stability` takes (rotor_mass_kg is required there).

    Returns
    -------
    StabilityMap
    """
    names = {**BEARING_PARAMETERS, **MODEL_PARAMETERS}
    parsed = []
    for label, spec in (("first", first), ("second", second)):
        try:
            name, values = spec
        except (TypeError, ValueError):
            raise InputError(label, spec, "must be (parameter name, values)") from None
        if name not in names:
            raise InputError(label, name, f"must be one of {sorted(names)}")
        values = np.asarray(values, dtype=float).ravel()
        if values.size == 0 or not np.all(np.isfinite(values)):
            raise InputError(f"{label} values", values, "must be a non-empty list of finite numbers")
        if name in pad_stability_kwargs:
            raise InputError(name, pad_stability_kwargs[name], "is a map parameter: do not also pass it")
        parsed.append((name, values))
    (n1, v1), (n2, v2) = parsed
    if n1 == n2:
        raise InputError("second", n2, "must differ from the first parameter")
    if row_curves is None:
        row_curves = [None] * v1.size
    elif len(row_curves) != v1.size or (n2 in BEARING_PARAMETERS
                                        and any(c is not None for c in row_curves)):
        raise InputError("row_curves", len(row_curves), (
            f"one per value of {n1} ({v1.size}), and only when {n2} is not a bearing field"))
    if static_states is None:
        static_states = [None] * v1.size
    elif not isinstance(bearing, Mapping) or len(static_states) != v1.size or any(
            r is not None and len(r) != v2.size for r in static_states):
        raise InputError("static_states", len(static_states), (
            f"several bearings only, one per value of {n1} ({v1.size}), each None or one per "
            f"value of {n2} ({v2.size})"))
    tasks = [(bearing, n1, a, n2, v2, pad_stability_kwargs, c, st, bool(keep_operating_points))
             for a, c, st in zip(v1, row_curves, static_states)]
    rows = parallel_map(_row, tasks, workers=workers, progress=progress,
                        description="stability map")
    values = np.array([r[0] for r in rows])
    solved = np.array([r[1] for r in rows])
    return StabilityMap(first=n1, first_values=v1, second=n2, second_values=v2,
                        frequency_Hz=values[..., 0], damping_ratio=values[..., 1],
                        growth_rate_1_s=values[..., 2],
                        kind=np.where(solved, values[..., 3], -1).astype(int), solved=solved,
                        operating_points=(tuple(r[2] for r in rows) if keep_operating_points
                                          else None),
                        inputs={"bearing": ({n: b.describe() for n, b in bearing.items()}
                                            if isinstance(bearing, Mapping)
                                            else bearing.describe()), **{
                            k: v for k, v in pad_stability_kwargs.items()
                            if isinstance(v, (int, float, str, bool))}})
