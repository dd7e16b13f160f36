"""The result of a sensitivity map (waterfall): SensitivityMap, and its assembly from the
per-value frequency responses on a common frequency grid (studies/waterfall.py runs them).

Per value of the parameter: the largest and the smallest stable amplitude at each frequency
(equal where the response is unique, different inside a bi-stable interval), the unstable
branch where it exists, the crest, the folds, the bi-stable intervals, the lowest undamped
linearised natural frequency and, optionally, every solution at one excitation frequency
(paper Fig. 14). Branch pieces: solvers/branches.py.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from thrustdyn.solvers.branches import branch_pieces, pieces_on_grid, solutions_at
from thrustdyn.units import hz_to_rad_s, m_to_um, rad_s_to_hz

NAN_NOTE = ("NaN where no branch of that kind covers the frequency (outside the traced range, "
            "or no such solution there); never extrapolated")


@dataclass(frozen=True)
class SensitivityMap:
    """Frequency responses over one parameter, on a common frequency grid (paper Figs. 13-20).

    Amplitudes are zero-to-peak of the response DOF [m]; frequencies in Hz.

    Attributes
    ----------
    parameter, parameter_units : str
        The swept parameter and its unit.
    values : numpy.ndarray
        (n_values,) parameter values, in parameter_units.
    frequency_Hz : numpy.ndarray
        (n_freq,) the grid [Hz].
    amplitude_max_stable_m, amplitude_min_stable_m, amplitude_unstable_m : numpy.ndarray
        (n_values, n_freq) largest and smallest stable and unstable amplitudes [m] (NaN:
        none).
    peak_frequency_Hz, peak_amplitude_m : numpy.ndarray
        (n_values,) crest frequency [Hz] and amplitude [m].
    peak_interior : numpy.ndarray
        (n_values,) False when the crest lies at an end of the swept range.
    natural_frequency_Hz : numpy.ndarray
        (n_values,) lowest undamped linearised natural frequency [Hz].
    fold_frequency_Hz : tuple of numpy.ndarray
        Per value, the fold frequencies [Hz].
    fold_kind : tuple of tuple of str
        Per value, 'jump-down' / 'jump-up' of each fold.
    bistable_intervals_Hz : tuple
        Per value, (low, high) frequency intervals with two stable solutions [Hz].
    complete : numpy.ndarray
        (n_values,) True when the continuation covered the whole range.
    at_frequency_Hz : float or None
        Extraction frequency [Hz].
    at_frequency_solutions : tuple
        Per value, every (amplitude [m], stable) at at_frequency_Hz.
    responses : tuple of xarray.Dataset
        Each value's full frequency response.
    response_dof : int
        DOF of the amplitudes.
    harmonics : int
        Harmonic order H.
    computed, reused : int
        Values computed and read back from the store.
    store : Path or None
        The store folder (None: temporary).
    runner : str
        Where the values were computed (the pool's description; "" when not known).
    """

    parameter: str
    parameter_units: str
    values: np.ndarray
    """(n_values,) the parameter values, in parameter_units."""
    frequency_Hz: np.ndarray
    """(n_freq,) the grid."""
    amplitude_max_stable_m: np.ndarray
    """(n_values, n_freq) largest stable amplitude (the high solution where bi-stable)."""
    amplitude_min_stable_m: np.ndarray
    """(n_values, n_freq) smallest stable amplitude (the low solution where bi-stable)."""
    amplitude_unstable_m: np.ndarray
    """(n_values, n_freq) unstable-branch amplitude where it exists."""
    peak_frequency_Hz: np.ndarray
    """(n_values,) crest: frequency of the largest amplitude on the branch (refined)."""
    peak_amplitude_m: np.ndarray
    peak_interior: np.ndarray
    """(n_values,) False when the largest amplitude lies at an end of the swept range (no
    resonance crest inside it: heavily damped, or the natural frequency outside the range)."""
    natural_frequency_Hz: np.ndarray
    """(n_values,) lowest undamped linearised natural frequency."""
    fold_frequency_Hz: tuple[np.ndarray, ...]
    """Per value, the fold frequencies in branch order."""
    fold_kind: tuple[tuple[str, ...], ...]
    """Per value, 'jump-down' / 'jump-up' of each fold."""
    bistable_intervals_Hz: tuple[tuple[tuple[float, float], ...], ...]
    """Per value, the (low, high) frequency intervals with two stable solutions."""
    complete: np.ndarray
    """(n_values,) True when the continuation covered the whole frequency range."""
    at_frequency_Hz: float | None
    at_frequency_solutions: tuple[tuple[tuple[float, bool], ...], ...]
    """Per value, every (amplitude [m], stable) at at_frequency_Hz, sorted by amplitude."""
    responses: tuple[xr.Dataset, ...]
    """Each value's full frequency response (FrequencyResponse.to_dataset() form)."""
    response_dof: int
    harmonics: int
    computed: int
    reused: int
    store: Path | None
    runner: str = ""

    @property
    def n_values(self) -> int:
        return self.values.size

    @property
    def period_doublings(self) -> tuple[tuple[tuple[float, float], ...], ...]:
        """Per value, the period doublings on its period-1 branch: (frequency [Hz], amplitude
        [m]) at the middle of the step that brackets each (a multiplier through −1, from the
        stored multipliers, solvers.bifurcations.bracketed_crossings; not located). A
        period-2 branch is born at each: a line at half the excitation frequency. Empty per
        value when the responses are not kept (a map read back by from_dataset)."""
        from thrustdyn.solvers.bifurcations import bracketed_crossings

        if not self.responses:
            return tuple(() for _ in range(self.n_values))
        out = []
        for ds in self.responses:
            mu = ds["multiplier_real"].values + 1j * ds["multiplier_imag"].values
            f = rad_s_to_hz(ds["omega"].values)
            a = ds["amplitude"].values[:, self.response_dof]
            out.append(tuple((float((f[i] + f[i + 1]) / 2), float((a[i] + a[i + 1]) / 2))
                             for i, kind in bracketed_crossings(mu)
                             if kind == "period-doubling"))
        return tuple(out)

    @property
    def period2_branches(self) -> tuple[tuple[tuple[str, np.ndarray, np.ndarray, np.ndarray],
                                              ...], ...]:
        """Per value, the period-2 branches born at its period doublings (map_point):
        (label saying where the branch starts and ends, excitation frequency [Hz], 0-pk
        amplitude [m], stable) each. Empty per value without a period doubling or when the
        responses are not kept."""
        import json

        out = []
        for ds in self.responses or ():
            if "period2_branch" not in ds:
                out.append(())
                continue
            labels = json.loads(ds.attrs.get("period2_labels", "[]"))
            idx = ds["period2_branch"].values
            out.append(tuple(
                (label, ds["period2_frequency"].values[idx == i],
                 ds["period2_amplitude"].values[idx == i],
                 ds["period2_stable"].values[idx == i].astype(bool))
                for i, label in enumerate(labels)))
        return tuple(out) if self.responses else tuple(() for _ in range(self.n_values))

    def _at(self, pick) -> np.ndarray:
        out = np.full(self.n_values, np.nan)
        for i, sols in enumerate(self.at_frequency_solutions):
            chosen = pick(sols)
            if chosen is not None:
                out[i] = chosen
        return out

    @property
    def at_frequency_low_stable_m(self) -> np.ndarray:
        """Smallest stable amplitude at at_frequency_Hz per value (NaN: none)."""
        return self._at(lambda s: min((a for a, st in s if st), default=None))

    @property
    def at_frequency_high_stable_m(self) -> np.ndarray:
        """Largest stable amplitude at at_frequency_Hz (equals the low one when unique)."""
        return self._at(lambda s: max((a for a, st in s if st), default=None))

    @property
    def at_frequency_unstable_m(self) -> np.ndarray:
        """Unstable amplitude at at_frequency_Hz (the largest if several; NaN: none)."""
        return self._at(lambda s: max((a for a, st in s if not st), default=None))

    def summary(self) -> list[dict[str, Any]]:
        """Per value: natural and peak frequency, peak amplitude, folds, bi-stable intervals."""
        rows = []
        for i, v in enumerate(self.values):
            row = {self.parameter: float(v),
                   "natural_frequency_Hz": float(self.natural_frequency_Hz[i]),
                   "peak_frequency_Hz": float(self.peak_frequency_Hz[i]),
                   "peak_amplitude_um": float(m_to_um(self.peak_amplitude_m[i])),
                   "peak_interior": bool(self.peak_interior[i]),
                   "folds": [{"frequency_Hz": float(f), "kind": k} for f, k in
                             zip(self.fold_frequency_Hz[i], self.fold_kind[i])],
                   "bistable_intervals_Hz": [list(b) for b in self.bistable_intervals_Hz[i]],
                   "complete": bool(self.complete[i])}
            if self.at_frequency_Hz is not None:
                row["at_frequency"] = {
                    "frequency_Hz": self.at_frequency_Hz,
                    "amplitudes_um": [m_to_um(a) for a, _ in self.at_frequency_solutions[i]],
                    "stable": [bool(s) for _, s in self.at_frequency_solutions[i]]}
            rows.append(row)
        return rows

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "SensitivityMap":
        """The map back from its to_dataset() form (e.g. a saved map); the per-value responses
        are not in it (responses = (), they stay in the sweep store)."""
        def rows(name, keep):
            if name not in ds:
                return [[] for _ in range(ds.sizes["parameter"])]
            return [[x for x in row if keep(x)] for row in ds[name].values]

        at = ds.attrs.get("at_frequency_Hz")
        sols = ()
        if at is not None:
            sols = tuple(tuple((float(a), bool(st)) for a, st in zip(amp, stab) if np.isfinite(a))
                         for amp, stab in zip(ds["at_frequency_amplitude"].values,
                                              ds["at_frequency_stable"].values))
        return cls(
            parameter=str(ds.attrs["parameter"]), parameter_units=str(ds.attrs["parameter_units"]),
            values=ds["parameter"].values.astype(float),
            frequency_Hz=ds["frequency"].values.astype(float),
            amplitude_max_stable_m=ds["amplitude_max_stable"].values,
            amplitude_min_stable_m=ds["amplitude_min_stable"].values,
            amplitude_unstable_m=ds["amplitude_unstable"].values,
            peak_frequency_Hz=ds["peak_frequency"].values,
            peak_amplitude_m=ds["peak_amplitude"].values,
            peak_interior=ds["peak_interior"].values.astype(bool),
            natural_frequency_Hz=ds["natural_frequency"].values,
            fold_frequency_Hz=tuple(np.array(r, dtype=float) for r in
                                    rows("fold_frequency", np.isfinite)),
            fold_kind=tuple(tuple(str(k) for k in r) for r in rows("fold_kind", bool)),
            bistable_intervals_Hz=tuple(
                tuple((float(a), float(b)) for a, b in zip(lo, hi))
                for lo, hi in zip(rows("bistable_low", np.isfinite),
                                  rows("bistable_high", np.isfinite))),
            complete=ds["complete"].values.astype(bool),
            at_frequency_Hz=None if at is None else float(at), at_frequency_solutions=sols,
            responses=(), response_dof=int(ds.attrs["response_dof"]),
            harmonics=int(ds.attrs["harmonics"]), computed=0, reused=int(ds.sizes["parameter"]),
            store=None,
        )

    def to_dataset(self) -> xr.Dataset:
        nv = self.n_values
        # padded to at least one column: a NetCDF3 2-D variable of zero size does not read back
        n_fold = max([len(f) for f in self.fold_frequency_Hz] + [1])
        n_int = max([len(b) for b in self.bistable_intervals_Hz] + [1])
        folds = np.full((nv, n_fold), np.nan)
        kinds = np.full((nv, n_fold), "", dtype=object)
        lo, hi = np.full((nv, n_int), np.nan), np.full((nv, n_int), np.nan)
        for i in range(nv):
            folds[i, :len(self.fold_frequency_Hz[i])] = self.fold_frequency_Hz[i]
            kinds[i, :len(self.fold_kind[i])] = self.fold_kind[i]
            for j, (a, b) in enumerate(self.bistable_intervals_Hz[i]):
                lo[i, j], hi[i, j] = a, b
        amp = {"units": "m", "note": NAN_NOTE}
        pv = ("parameter", "frequency")
        data = {
            "amplitude_max_stable": (pv, self.amplitude_max_stable_m, {
                **amp, "long_name": "largest stable zero-to-peak amplitude (high solution)"}),
            "amplitude_min_stable": (pv, self.amplitude_min_stable_m, {
                **amp, "long_name": "smallest stable zero-to-peak amplitude (low solution)"}),
            "amplitude_unstable": (pv, self.amplitude_unstable_m, {
                **amp, "long_name": "unstable-branch zero-to-peak amplitude"}),
            "peak_frequency": ("parameter", self.peak_frequency_Hz,
                               {"units": "Hz", "long_name": "crest: frequency of the peak"}),
            "peak_amplitude": ("parameter", self.peak_amplitude_m,
                               {"units": "m", "long_name": "crest: peak zero-to-peak amplitude"}),
            "peak_interior": ("parameter", self.peak_interior),
            "natural_frequency": ("parameter", self.natural_frequency_Hz, {
                "units": "Hz", "long_name": "lowest undamped linearised natural frequency"}),
            "fold_frequency": (("parameter", "fold"), folds,
                               {"units": "Hz", "note": "NaN pads values with fewer folds"}),
            "fold_kind": (("parameter", "fold"), kinds.astype(str)),
            "bistable_low": (("parameter", "interval"), lo,
                             {"units": "Hz", "note": "NaN pads values with fewer intervals"}),
            "bistable_high": (("parameter", "interval"), hi,
                              {"units": "Hz", "note": "NaN pads values with fewer intervals"}),
            "complete": ("parameter", self.complete),
        }
        attrs = {"parameter": self.parameter, "parameter_units": self.parameter_units,
                 "response_dof": self.response_dof, "harmonics": self.harmonics,
                 "amplitude": "zero-to-peak"}
        if self.at_frequency_Hz is not None:
            n_sol = max([len(s) for s in self.at_frequency_solutions] + [1])
            sol_amp = np.full((nv, n_sol), np.nan)
            sol_st = np.zeros((nv, n_sol), dtype=bool)
            for i, sols in enumerate(self.at_frequency_solutions):
                for j, (a, s) in enumerate(sols):
                    sol_amp[i, j], sol_st[i, j] = a, s
            note = f"at the excitation frequency {self.at_frequency_Hz:g} Hz; NaN: no such solution"
            data.update({
                "at_frequency_amplitude": (("parameter", "solution"), sol_amp, {
                    "units": "m", "note": "every solution, by amplitude; NaN pads"}),
                "at_frequency_stable": (("parameter", "solution"), sol_st),
                "at_frequency_low_stable": ("parameter", self.at_frequency_low_stable_m,
                                            {"units": "m", "note": note}),
                "at_frequency_high_stable": ("parameter", self.at_frequency_high_stable_m,
                                             {"units": "m", "note": note}),
                "at_frequency_unstable": ("parameter", self.at_frequency_unstable_m,
                                          {"units": "m", "note": note}),
            })
            attrs["at_frequency_Hz"] = float(self.at_frequency_Hz)
        return xr.Dataset(
            data,
            coords={"parameter": ("parameter", self.values,
                                  {"units": self.parameter_units, "long_name": self.parameter}),
                    "frequency": ("frequency", self.frequency_Hz, {"units": "Hz"})},
            attrs=attrs,
        )


def assemble_map(datasets, parameter_name, values, parameter_units, grid_Hz, at_frequency_Hz,
                 response_dof, harmonics, computed=0, reused=0, store=None) -> SensitivityMap:
    """Put each value's response Dataset (map_point form) on the common grid.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset
        One per value (:func:`thrustdyn.studies.waterfall.map_point` form).
    parameter_name, parameter_units : str
        The swept parameter and its unit.
    values : sequence of float
        The values, in parameter_units.
    grid_Hz : array_like
        The common frequency grid [Hz].
    at_frequency_Hz : float or None
        Extraction frequency [Hz].
    response_dof : int
        DOF of the amplitudes.
    harmonics : int
        Harmonic order H.
    computed, reused : int, optional
        Values computed and read back.
    store : Path, optional
        The store folder.

    Returns
    -------
    SensitivityMap
        Crest from the dataset's refined peak when present, else the largest traced
        amplitude.
    """
    grid_w = hz_to_rad_s(np.asarray(grid_Hz, dtype=float))
    nv, nf = len(datasets), grid_w.size
    amax, amin, auns = (np.full((nv, nf), np.nan) for _ in range(3))
    peak_f, peak_a, nat = np.full(nv, np.nan), np.full(nv, np.nan), np.full(nv, np.nan)
    folds, kinds, intervals, sols = [], [], [], []
    complete = np.zeros(nv, dtype=bool)
    interior = np.zeros(nv, dtype=bool)
    for i, ds in enumerate(datasets):
        omega = ds["omega"].values
        amp = ds["amplitude"].values[:, response_dof]
        pieces = branch_pieces(omega, amp, ds["stable"].values, ds["is_fold"].values)
        amax[i], amin[i], auns[i] = pieces_on_grid(pieces, grid_w)
        if "peak_frequency_Hz" in ds.attrs:
            peak_f[i] = float(ds.attrs["peak_frequency_Hz"])
            peak_a[i] = float(ds.attrs["peak_amplitude_m"])
        else:  # too short a branch for a refined peak: the largest traced amplitude
            j = int(np.argmax(amp))
            peak_f[i], peak_a[i] = rad_s_to_hz(omega[j]), amp[j]
        w_lo, w_hi = omega.min(), omega.max()
        tol = 1e-9 * (w_hi - w_lo)
        interior[i] = w_lo + tol < hz_to_rad_s(peak_f[i]) < w_hi - tol
        nat[i] = float(ds["natural_frequency"].values[0])
        folds.append(np.asarray(ds["fold_frequency"].values, dtype=float))
        kinds.append(tuple(str(k) for k in ds["fold_kind"].values))
        intervals.append(tuple((float(a), float(b)) for a, b in
                               zip(ds["bistable_low"].values, ds["bistable_high"].values)))
        complete[i] = bool(ds.attrs.get("success", True))
        if at_frequency_Hz is not None:
            sols.append(tuple(solutions_at(pieces, hz_to_rad_s(at_frequency_Hz))))
        else:
            sols.append(())
    return SensitivityMap(
        parameter=parameter_name, parameter_units=parameter_units,
        values=np.asarray(values, dtype=float), frequency_Hz=np.asarray(grid_Hz, dtype=float),
        amplitude_max_stable_m=amax, amplitude_min_stable_m=amin, amplitude_unstable_m=auns,
        peak_frequency_Hz=peak_f, peak_amplitude_m=peak_a, peak_interior=interior,
        natural_frequency_Hz=nat,
        fold_frequency_Hz=tuple(folds), fold_kind=tuple(kinds),
        bistable_intervals_Hz=tuple(intervals), complete=complete,
        at_frequency_Hz=at_frequency_Hz, at_frequency_solutions=tuple(sols),
        responses=tuple(datasets), response_dof=int(response_dof), harmonics=int(harmonics),
        computed=int(computed), reused=int(reused), store=store,
    )
