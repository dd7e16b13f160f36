"""Stored points of the stages and their views: the files a stage writes (DataFile, file_tag),
the Table 8 time integration (module level, so it runs in worker processes), its load law, and
views of stored responses and transients."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import xarray as xr

from thrustdyn.case import Case
from thrustdyn.studies.rig.settings import TransientSettings
from thrustdyn.units import hz_to_rad_s, kn_to_n


class DataFile(NamedTuple):
    """One NetCDF file of a stage: its name in the stage folder, the data, extra attributes.

    Attributes
    ----------
    name : str
        File name inside ``out_dir/<stage>/`` (e.g. ``"pad_bearing-1.nc"``).
    dataset : xarray.Dataset
        The data, every numeric variable with its ``units`` attribute (SI or named unit).
    attrs : dict
        Attributes added on writing (after the run's ``case`` attribute), e.g. the static
        load of the point.
    """

    name: str
    dataset: xr.Dataset
    attrs: dict


def file_tag(value: float) -> str:
    """A number as it appears in a file name: ``%g`` with '.' -> 'p' and '-' -> 'm'.

    Parameters
    ----------
    value : float
        Any number (in the unit the file name states next to it).

    Returns
    -------
    str
        E.g. ``file_tag(2.5) == "2p5"``, ``file_tag(-1) == "m1"``.
    """
    return f"{value:g}".replace(".", "p").replace("-", "m")


def transient_point(frequency_Hz: float, *, case: Case, n_positions: int, cache_dir,
                    settings: TransientSettings) -> xr.Dataset:
    """One Table 8 time integration as a Dataset (a point of the resumable sweep store; module
    level so it runs in worker processes).

    The static load follows the trapezoid 0 -> level -> 0 kN (TrapezoidLoad through the
    loader) and the shaft carries A0·sin(2πft), A0 from the case's [excitation]; the
    peak-to-peak envelope per excitation cycle is stored with the series.

    Parameters
    ----------
    frequency_Hz : float
        Excitation frequency f [Hz].
    case : Case
        The case integrated (its static load is replaced by the trapezoid).
    n_positions : int
        Collar positions per bearing curve.
    cache_dir : str or None
        Bearing-curve disk cache (None: the default one).
    settings : TransientSettings
        The load law (times [s], level [kN]) and the integrator's method, rtol and samples
        per excitation cycle.

    Returns
    -------
    xarray.Dataset
        TimeResponse.to_dataset() (time [s], x [m], v [m/s], static load [N], ...) with
        ``envelope_time`` [s] and ``peak_to_peak`` [m] per excitation cycle, attributes
        ``excitation_frequency_Hz`` and ``excitation_N``.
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
    res = integrate(system, (0.0, t_end), SineExcitation(hz_to_rad_s(frequency_Hz)),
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


def trapezoid(s: TransientSettings):
    """The trapezoidal static-load law of the transient stage (paper Fig. 23).

    Parameters
    ----------
    s : TransientSettings
        level_kN [kN], lead_s, ramp_up_s, hold_s, ramp_down_s [s].

    Returns
    -------
    thrustdyn.solvers.time_integration.TrapezoidLoad
        0 N for lead_s, up to level (in N) over ramp_up_s, held hold_s, down over ramp_down_s.
    """
    from thrustdyn.solvers.time_integration import TrapezoidLoad

    return TrapezoidLoad(level_N=kn_to_n(s.level_kN), t_start_s=s.lead_s, ramp_up_s=s.ramp_up_s,
                         hold_s=s.hold_s, ramp_down_s=s.ramp_down_s)
