"""Stage transient: time integration under the trapezoidal load law at the Table 8 frequencies
(Figs. 23-25, Table 8). compute() returns TransientData; figures:
thrustdyn.plots.rig_stages.transient_figures; report:
thrustdyn.studies.rig.sections.transient_sections."""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from thrustdyn.solvers.time_integration import TimeResponse
from thrustdyn.studies.rig.points import (
    DataFile,
    transient_point,
    trapezoid,
)
from thrustdyn.studies.rig.settings import TransientSettings
from thrustdyn.units import m_to_um, rpm_to_hz

STAGE = "transient"


def table8_frequencies(sim) -> list[tuple[int, str, float]]:
    """The Table 8 excitations (numbered 1-5), all computed.

    The lowest and highest linearised axial natural frequency over the load family (0-10 kN,
    from the frequency-response stage), the first two bending modes with tilting stiffness
    (lateral stage, first Table 4 study), and the synchronous frequency n/60.

    Parameters
    ----------
    sim : RigSimulation
        The run (runs or reads back the frequency_response and lateral stages).

    Returns
    -------
    list of (int, str, float)
        (Table 8 number, excitation phenomenon, frequency [Hz]).
    """
    fr = sim.frequency_response().summary
    lat = sim.lateral().summary
    nat = [float(f) for f in fr["natural_frequency_Hz"]]
    bend = [float(f) for f in lat["bending_case1_with_tilting_Hz"]]
    speed = sim.sweep_case("load").operating.speed_rpm
    return [(1, "lower limit of the axial natural frequency (0-10 kN)", min(nat)),
            (2, "first lateral bending mode (with tilting stiffness)", bend[0]),
            (3, "second lateral bending mode (with tilting stiffness)", bend[1]),
            (4, "upper limit of the axial natural frequency (0-10 kN)", max(nat)),
            (5, f"synchronous excitation ({speed:g} rpm / 60)", rpm_to_hz(speed))]


@dataclass(frozen=True)
class Table8Excitation:
    """One Table 8 time integration.

    Attributes
    ----------
    number : int
        Table 8 number.
    phenomenon : str
        The excitation phenomenon of that frequency.
    frequency_Hz : float
        Excitation frequency [Hz].
    dataset : xarray.Dataset
        The stored integration (transient_point form).
    response : thrustdyn.solvers.time_integration.TimeResponse
        The same as a TimeResponse.
    peak_to_peak_zero_m : float
        Median peak-to-peak over the cycles at 0 kN before the ramp [m] (NaN if none).
    peak_to_peak_top_m : float
        Median over the cycles of the hold at the top load [m] (NaN if none).
    peak_to_peak_max_m : float
        Largest peak-to-peak per cycle [m].
    min_film_m : float
        Smallest film (or gap) over the integration [m].
    """

    number: int
    phenomenon: str
    frequency_Hz: float
    dataset: object
    response: object
    peak_to_peak_zero_m: float
    peak_to_peak_top_m: float
    peak_to_peak_max_m: float
    min_film_m: float

    @property
    def file(self) -> str:
        """NetCDF file name in the stage folder."""
        return f"transient_case{self.number}.nc"


@dataclass(frozen=True)
class TransientData:
    """The transient stage's result.

    Attributes
    ----------
    settings : TransientSettings
        The load law and integrator settings.
    excitation_N : float
        Excitation amplitude A0 [N].
    excitations : tuple of Table8Excitation
        Table 8 excitations 1-5.
    computed, reused : int
        Integrations computed by this run / read back from the sweep store.
    """

    settings: TransientSettings
    excitation_N: float
    excitations: tuple[Table8Excitation, ...]
    computed: int
    reused: int

    def datasets(self) -> list[DataFile]:
        """``transient_case<k>.nc`` per Table 8 excitation k."""
        return [DataFile(c.file, c.dataset, {"table8_case": c.number}) for c in self.excitations]

    def summary(self) -> dict:
        """Per Table 8 excitation (key ``cases``): frequency [Hz], peak-to-peak [µm], rhs evaluations, file; the load law
        [kN, s] and the integrator."""
        s = self.settings
        cases = [{"case": c.number, "phenomenon": c.phenomenon, "frequency_Hz": c.frequency_Hz,
                  "max_peak_to_peak_um": m_to_um(c.peak_to_peak_max_m),
                  "peak_to_peak_at_zero_load_um": m_to_um(c.peak_to_peak_zero_m),
                  "peak_to_peak_at_top_load_um": m_to_um(c.peak_to_peak_top_m),
                  "rhs_evaluations": c.response.n_rhs, "file": f"{STAGE}/{c.file}"}
                 for c in self.excitations]
        return {"cases": cases, "integrations_computed": self.computed,
                "integrations_reused": self.reused, "load_law": {
                    "level_kN": s.level_kN, "lead_s": s.lead_s, "ramp_up_s": s.ramp_up_s,
                    "hold_s": s.hold_s, "ramp_down_s": s.ramp_down_s, "tail_s": s.tail_s,
                    "end_s": trapezoid(s).end_s + s.tail_s}, "method": s.method, "rtol": s.rtol}


def compute(sim) -> TransientData:
    """The five Table 8 integrations (resumable sweep store ``out_dir/sweeps/transient``)
    and their envelope medians at 0 kN and at the top of the load law.

    Parameters
    ----------
    sim : RigSimulation
        The run.

    Returns
    -------
    TransientData
    """
    from thrustdyn.studies.sweep import run_sweep

    s = sim.settings.transient
    table8 = table8_frequencies(sim)
    load_case = sim.sweep_case("load")
    sim.laws(load_case)  # in the disk cache before the workers read it
    # each integration is stored as soon as it is done: an interrupted stage resumes
    fn = functools.partial(transient_point, case=load_case, n_positions=sim.n_positions,
                           cache_dir=sim.cache_dir, settings=s)
    sweep = run_sweep(fn, [{"frequency_Hz": float(f)} for _, _, f in table8],
                      sim.out_dir / "sweeps" / "transient",
                      fixed={"stage": "transient", "inputs": sim.input_hash("transient")},
                      workers=sim.workers, progress=sim.progress,
                      description="[transient]", log=sim.log)
    t_hold = s.lead_s + s.ramp_up_s + 0.5 * s.hold_s
    cases = []
    for (k, what, f), ds in zip(table8, sweep.datasets):
        res = TimeResponse.from_dataset(ds)
        mids, p2p = ds["envelope_time"].values, ds["peak_to_peak"].values
        # medians over the cycles at 0 kN (before the ramp) and at the top (the hold)
        start = p2p[mids < s.lead_s]
        zero = float(np.median(start)) if start.size else float("nan")
        hold = p2p[np.abs(mids - t_hold) <= 0.5 * s.hold_s] if s.hold_s > 0 else p2p[:0]
        top = float(np.median(hold)) if hold.size else float("nan")
        min_film = res.min_film_m if res.min_film_m is not None else res.min_gap_m
        cases.append(Table8Excitation(k, what, f, ds, res, zero, top, float(p2p.max()),
                                   float(np.min(min_film))))
    return TransientData(s, load_case.excitation.amplitude_N, tuple(cases), sweep.computed,
                         sweep.reused)
