"""Stored points of the stages and their views: the Table 8 time integration (module level,
so it runs in worker processes), its load law, and views of stored responses and transients."""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from thrustdyn.case import Case
from thrustdyn.studies.rig.settings import TransientSettings

def response_view(ds: xr.Dataset):
    """A FrequencyResponse-like view of a stored response Dataset (map_point form), for
    thrustdyn.plots.response.plot_frequency_response."""
    import types

    is_fold = np.asarray(ds["is_fold"].values, dtype=bool)
    omega = np.asarray(ds["omega"].values, dtype=float)
    folds = tuple(types.SimpleNamespace(omega_rad_s=float(omega[j]), index=int(j))
                  for j in np.flatnonzero(is_fold))
    intervals = tuple((2 * np.pi * float(lo), 2 * np.pi * float(hi)) for lo, hi in
                      zip(ds["bistable_low"].values, ds["bistable_high"].values))
    return types.SimpleNamespace(
        omega_rad_s=omega, frequency_Hz=omega / (2 * np.pi),
        amplitude=np.asarray(ds["amplitude"].values), peak_to_peak=np.asarray(
            ds["peak_to_peak"].values), stable=np.asarray(ds["stable"].values, dtype=bool),
        is_fold=is_fold, folds=folds, bistable_intervals=intervals)


def transient_point(frequency_Hz: float, *, case: Case, n_positions: int, cache_dir,
                    settings: TransientSettings) -> xr.Dataset:
    """One Table 8 time integration as a Dataset (a point of the resumable sweep store; module
    level so it runs in worker processes).

    The static load follows the trapezoid 0 -> level -> 0 kN (TrapezoidLoad through the
    loader) and the shaft carries A0·sin(2πft), A0 from the case's [excitation]; the
    peak-to-peak envelope per excitation cycle is stored with the series.
    """
    from thrustdyn.solvers.time_integration import SineExcitation, integrate
    from thrustdyn.case import case_axial_system

    s = settings
    system = case_axial_system(case, static_load_kN=0.0, n_positions=n_positions,
                               cache_dir=cache_dir, workers=1).system
    law = trapezoid(s)
    period = 1.0 / frequency_Hz
    t_end = law.end_s + s.tail_s
    n_t = math.ceil(t_end / period * s.points_per_cycle) + 1
    res = integrate(system, (0.0, t_end), SineExcitation(2 * np.pi * frequency_Hz),
                    load_law=law, t_eval=np.linspace(0.0, t_end, n_t), method=s.method,
                    rtol=s.rtol, max_step=period / 8)
    mids, p2p = res.envelope(period)
    ds = res.to_dataset()
    ds["envelope_time"] = ("cycle", mids, {"units": "s"})
    ds["peak_to_peak"] = ("cycle", p2p, {"units": "m",
                                         "long_name": "peak-to-peak per excitation cycle, "
                                         "the cycle's drift removed"})
    return ds.assign_attrs(excitation_frequency_Hz=float(frequency_Hz),
                           excitation_N=case.excitation.amplitude_N)


def time_response_from_dataset(ds: xr.Dataset):
    """The TimeResponse of a stored transient (TimeResponse.to_dataset() form)."""
    from thrustdyn.solvers.time_integration import TimeResponse

    film = ds["min_film"].values if "min_film" in ds else None
    return TimeResponse(t_s=ds["time"].values, x_m=ds["x"].values, v_m_s=ds["v"].values,
                        load_N=ds["static_load"].values,
                        excitation=ds["excitation_factor"].values,
                        min_gap_m=ds["min_gap"].values, n_rhs=int(ds.attrs["n_rhs"]),
                        method=str(ds.attrs["method"]), min_film_m=film)


def trapezoid(s: TransientSettings):
    from thrustdyn.solvers.time_integration import TrapezoidLoad

    return TrapezoidLoad(level_N=s.level_kN * 1e3, t_start_s=s.lead_s, ramp_up_s=s.ramp_up_s,
                         hold_s=s.hold_s, ramp_down_s=s.ramp_down_s)
