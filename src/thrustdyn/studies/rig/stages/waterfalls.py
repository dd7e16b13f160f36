"""Stage waterfalls: the four Table 4 sensitivity maps (Figs. 13, 14, 16, 18, 20) and the oil
flow rate map (no paper figure). compute()
returns WaterfallsData; figures: thrustdyn.plots.rig_stages.waterfalls_figures; report:
thrustdyn.studies.rig.sections.waterfalls_sections."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.studies.rig.findings import finding, supply_text, value_range_text
from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_TITLES, WATERFALL_MAPS
from thrustdyn.units import m_to_um

STAGE = "waterfalls"
PAPER_FIGURES = {"load": ("Fig. 13a", "Fig. 13b", "Fig. 14", "Fig. 12"),
                 "clearance": (None, None, None, "Fig. 16"),
                 "temperature": ("Fig. 18a", None, "Fig. 18b", None),
                 "speed": ("Fig. 20a", None, "Fig. 20b", None),
                 "flow": (None, None, None, None)}
"""Per study: the paper figure of the (3-D waterfall, top view, amplitude at one frequency,
response family) form, None where the paper has none."""


@dataclass(frozen=True)
class SweepMap:
    """The sensitivity map of one sweep (a Table 4 study's, or the flow sweep).

    Attributes
    ----------
    study : str
        'load', 'clearance', 'temperature', 'speed' or 'flow'.
    title : str
        Its Table 4 title.
    values : list of float
        Swept values (sorted), in smap.parameter_units.
    nominal_index : int
        Index of the value nearest the study's nominal point.
    smap : thrustdyn.studies.waterfall.SensitivityMap
        The map, with its extraction at at_frequency_Hz.
    at_frequency_Hz : float
        Fixed excitation frequency of the Fig. 14 extraction [Hz].
    at_frequency_source : str
        'given' ([studies]), 'natural' (linearised natural frequency at the nominal value) or
        'crest' (crest frequency there, the natural frequency lying outside the band).
    supply : str
        The swept case's oil supply in words (studies.rig.findings.supply_text).
    excitation_N : float or None
        The swept case's axial excitation amplitude [N] (None: not given).
    """

    study: str
    title: str
    values: list[float]
    nominal_index: int
    smap: object
    at_frequency_Hz: float
    at_frequency_source: str
    supply: str = ""
    excitation_N: float | None = None

    @property
    def file(self) -> str:
        """NetCDF file name of the map in the stage folder."""
        return f"waterfall_{self.study}.nc"

    def finding(self) -> dict:
        """Where the response peaks in the sweep: the largest crest inside the band (its
        frequency, amplitude and parameter value, the crest frequencies over the values with
        an interior crest), or, without one, the conclusion that the response peaks at the
        band's edge (no line)."""
        smap = self.smap
        unit = smap.parameter_units
        supply = f"; {self.supply}" if self.supply and self.study != "flow" else ""
        sweep = f"{self.title} {value_range_text(self.values, 'g')} {unit}{supply}"
        inside = [k for k in range(len(self.values)) if bool(smap.peak_interior[k])]
        case = (self.study if self.study in TABLE4_TITLES
                else self.title[:1].upper() + self.title[1:])
        if not inside:
            return finding(case, None, "forced axial response", None, sweep,
                           f"No crest inside the {smap.frequency_Hz[0]:.1f}–"
                           f"{smap.frequency_Hz[-1]:.1f} Hz band at any value: the response "
                           "peaks at the band's edge (no resonant line in the band).")
        amps = m_to_um(np.asarray(smap.peak_amplitude_m, dtype=float))
        k = max(inside, key=lambda i: amps[i])
        bistable = [self.values[i] for i in inside if len(smap.bistable_intervals_Hz[i]) > 0]
        under = "" if self.excitation_N is None else f" under A0 = {self.excitation_N:g} N"
        text = (f"Largest crest {smap.peak_frequency_Hz[k]:.1f} Hz, {amps[k]:.3g} µm{under} at "
                f"{self.values[k]:g} {unit}; crests at "
                f"{value_range_text([smap.peak_frequency_Hz[i] for i in inside])} Hz over "
                f"{value_range_text([self.values[i] for i in inside], 'g')} {unit}")
        if bistable:
            text += f"; two stable responses (jumps) at {value_range_text(bistable, 'g')} {unit}"
        where = (f"{self.title} {value_range_text([self.values[i] for i in inside], 'g')} "
                 f"{unit}{supply}")
        return finding(case, smap.peak_frequency_Hz[k], "forced axial response", amps[k],
                       where, text + ".")

    def summary(self) -> dict:
        """Values, natural frequencies [Hz], crests [Hz, µm], completeness, file."""
        smap, i_nom = self.smap, self.nominal_index
        nat = smap.natural_frequency_Hz
        return {
            "parameter": smap.parameter, "units": smap.parameter_units, "values": self.values,
            "nominal_value": self.values[i_nom],
            "natural_frequency_Hz": nat, "natural_frequency_nominal_Hz": nat[i_nom],
            "natural_frequency_range_Hz": [float(np.min(nat)), float(np.max(nat))],
            "peak_frequency_Hz": smap.peak_frequency_Hz,
            "peak_amplitude_um": m_to_um(smap.peak_amplitude_m),
            "any_bistable": any(len(b) > 0 for b in smap.bistable_intervals_Hz),
            "complete": bool(np.all(smap.complete)), "at_frequency_Hz": self.at_frequency_Hz,
            "responses_computed": smap.computed, "responses_reused": smap.reused,
            "file": f"{STAGE}/{self.file}"}


@dataclass(frozen=True)
class WaterfallsData:
    """The waterfalls stage's result: one SweepMap per map (WATERFALL_MAPS order: the Table 4
    studies, then the oil flow rate study).

    Attributes
    ----------
    maps : tuple of SweepMap
        Per map its sensitivity map and file name.
    """

    maps: tuple[SweepMap, ...]

    def datasets(self) -> list[DataFile]:
        """``waterfall_<study>.nc`` (SensitivityMap.to_dataset()) per study."""
        return [DataFile(m.file, m.smap.to_dataset(), {"study": m.study}) for m in self.maps]

    def summary(self) -> dict:
        """SweepMap.summary() by study."""
        return {m.study: m.summary() for m in self.maps}

    def findings(self) -> list[dict]:
        """SweepMap.finding() of every map: where the response peaks in each sweep."""
        return [m.finding() for m in self.maps]


def _nominal_value(sim, study: str) -> float:
    sc = sim.sweep_case(study)
    return {"load": sc.operating.static_load_kN, "clearance": sc.bearings[0].clearance_um,
            "temperature": sc.operating.inlet_temperature_C,
            "speed": sc.operating.speed_rpm,
            # the largest supply: the one nearest the flooded bearing
            "flow": max(getattr(sim.settings.waterfalls, "flow").values)}[study]


def compute(sim) -> WaterfallsData:
    """The four maps (responses shared with the other stages through the sweep stores), each
    extracted at its fixed frequency (given, else the linearised natural frequency at the
    nominal value if in the band, else the crest frequency there).

    Parameters
    ----------
    sim : RigSimulation
        The run.

    Returns
    -------
    WaterfallsData
    """
    from thrustdyn.studies.waterfall import assemble_map

    from thrustdyn.studies.waterfall_case import get_sweep

    maps = []
    for study in WATERFALL_MAPS:
        st = getattr(sim.settings.waterfalls, study)
        values = sorted(set(st.values))
        smap = sim.sensitivity_map(sim.sweep_case(study), study, values)
        nominal = _nominal_value(sim, study)
        i_nom = int(np.argmin(np.abs(np.asarray(values) - nominal)))
        f_at, source = st.at_frequency_Hz, "given"
        if f_at is None:  # the linearised resonance at the nominal value, else its crest
            f_lo, f_hi = smap.frequency_Hz[0], smap.frequency_Hz[-1]
            f_n = float(smap.natural_frequency_Hz[i_nom])
            if f_lo <= f_n <= f_hi:
                f_at, source = f_n, "natural"
            else:
                f_at, source = float(smap.peak_frequency_Hz[i_nom]), "crest"
        smap = assemble_map(list(smap.responses), smap.parameter, smap.values,
                            smap.parameter_units, smap.frequency_Hz, f_at, smap.response_dof,
                            smap.harmonics, smap.computed, smap.reused, smap.store)
        maps.append(SweepMap(study, get_sweep(study).title, values, i_nom, smap, f_at, source,
                             supply_text(sim.sweep_case(study)),
                             sim.sweep_case(study).excitation.amplitude_N))
    return WaterfallsData(tuple(maps))
