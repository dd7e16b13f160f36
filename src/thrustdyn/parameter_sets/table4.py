"""The paper's four studies of the DeCamillo rig (reference paper, Table 4: "Operating
conditions for the considered case studies from [6]", and sections 5.1-5.4), as data.

The one definition used by the collar tilting study (tilting stiffness per study, Tables 5-6),
the sensitivity maps (Figs. 12-20) and the rig report. A Table 4 entry is a *study* (an
operating point and a swept parameter), not a case file. Bearings are numbered as on the rig:
#1 = ``decamillo-1`` (6 pads, on the loader), #2 = ``decamillo-2`` (8 pads, fixed). The nominal
load is 0 kN and the inlet temperature 55 °C in all four. Table 4 gives 40-75 °C for the
temperature study (section 5.3 says 45-75 °C): Table 4's range is taken. The swept values are
our default sampling of each published range (a user can pass others).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import InputError


@dataclass(frozen=True)
class Table4Study:
    """One study of the paper's Table 4: installed bearings, nominal point, swept parameter.

    Parameters
    ----------
    name : str
        Short key: 'load', 'clearance', 'temperature' or 'speed'.
    title : str
        Table 4 name: 'axial load', 'axial clearance', 'oil temperature', 'shaft speed'.
    paper_section : str
        Section of the paper ('5.1' ... '5.4').
    bearings : tuple of int
        Installed bearings by rig number (1 = ``decamillo-1``, 2 = ``decamillo-2``).
    clearance_um : float
        Nominal total axial float [µm].
    speed_rpm : float
        Nominal shaft speed [rpm].
    inlet_temperature_C : float
        Nominal oil inlet temperature [°C].
    static_load_kN : float
        Nominal static axial load [kN].
    parameter : str
        Case field swept: static_load_kN, clearance_um, inlet_temperature_C or speed_rpm.
    paper_range : tuple of float
        The published range of the swept parameter (its unit).
    values : tuple of float
        Our default sampling of that range.
    figures : str
        The paper's figures of the study.
    """

    name: str
    """Short key: 'load', 'clearance', 'temperature' or 'speed'."""
    title: str
    """Table 4 name: 'axial load', 'axial clearance', 'oil temperature', 'shaft speed'."""
    paper_section: str
    bearings: tuple[int, ...]
    """Installed bearings by rig number (1, 2)."""
    clearance_um: float
    speed_rpm: float
    inlet_temperature_C: float
    static_load_kN: float
    parameter: str
    """Case field swept: static_load_kN, clearance_um, inlet_temperature_C or speed_rpm."""
    paper_range: tuple[float, float]
    values: tuple[float, ...]
    figures: str

    @property
    def source(self) -> str:
        """Where the study is defined in the paper."""
        return f"{TABLE4_SOURCE}; section {self.paper_section}, {self.figures}"

    @property
    def installed(self) -> tuple[bool, bool]:
        """(bearing #1 installed, bearing #2 installed)."""
        return (1 in self.bearings, 2 in self.bearings)


TABLE4_SOURCE = ("reference paper, Table 4 (operating conditions of the case studies from "
                 "DeCamillo)")

RIG_BEARINGS = ("decamillo-1", "decamillo-2")
"""Bearing parameter sets by rig number: #1 at collar 1 (loader side), #2 at collar 2."""


def _grid(start: float, stop: float, step: float) -> tuple[float, ...]:
    return tuple(float(v) for v in np.arange(start, stop + 0.5 * step, step))


TABLE4: dict[str, Table4Study] = {
    "load": Table4Study("load", "axial load", "5.1", (1, 2), 260.0, 14000.0, 55.0, 0.0,
                      "static_load_kN", (0.0, 10.0), _grid(0.0, 10.0, 1.0), "Figs. 12-14"),
    "clearance": Table4Study("clearance", "axial clearance", "5.2", (2,), 600.0, 14000.0, 55.0,
                           0.0, "clearance_um", (260.0, 600.0),
                           tuple(float(v) for v in np.linspace(260.0, 600.0, 9)), "Figs. 15-16"),
    "temperature": Table4Study("temperature", "oil temperature", "5.3", (2,), 600.0, 14000.0,
                             55.0, 0.0, "inlet_temperature_C", (40.0, 75.0),
                             _grid(40.0, 75.0, 5.0), "Figs. 17-18"),
    "speed": Table4Study("speed", "shaft speed", "5.4", (1,), 600.0, 9000.0, 55.0, 0.0,
                       "speed_rpm", (6000.0, 15000.0), _grid(6000.0, 15000.0, 1000.0),
                       "Figs. 19-20"),
}


@dataclass(frozen=True)
class FlowSweep(Table4Study):
    """The oil flow rate sweep: a Table 4-style study the paper does not have (the fields of a
    Table 4 study: installed bearings, nominal point, swept parameter and values).

    Flow rate is the experiment's other control parameter. Nominal point: that of the axial load
    study (section 5.1: bearings #1 and #2 installed, cl = 260 µm, 14000 rpm, 55 °C, 0 kN), the
    supply of each bearing swept (split equally between its sides, at the inlet temperature),
    in the arrangement the case states (the built-in rig: flooded housings,
    ``parameter_sets/rig_supply.py``, where the flow sets the bath temperature). The values run
    from 100 l/min per bearing (the rig's own 166.6 and 270 l/min among them) to 1500 l/min;
    in a flooded housing every film exists there. With a directed supply, below about
    800 l/min per bearing the starved films of the 8-pad bearing #2 saturate below half the
    float and at this zero-load point the collar floats in a dead band, which the one-mass
    response model refuses (one line naming the band; ``modes``, ``coupled`` and
    ``pad-stability`` answer there), and at 100 l/min bearing #2 has no film at all (README,
    blind prediction).

    Attributes
    ----------
    parameter : str
        ``"flow_l_min"``: the oil supply of each bearing [l/min].
    values, paper_range : tuple of float
        The supplies swept and their range [l/min per bearing]; the other fields are those of
        :class:`Table4Study` (no paper section or figures).
    """

    @property
    def source(self) -> str:
        """Not in the paper: the nominal point of its section 5.1, the supply swept."""
        return (f"not in the reference paper: the nominal point of {TABLE4_SOURCE}, section 5.1, "
                "with the oil supply per bearing swept")


FLOW_SWEEP = FlowSweep("flow", "oil flow rate", "-", (1, 2), 260.0, 14000.0, 55.0, 0.0,
                       "flow_l_min", (100.0, 1500.0), (100.0, 166.6, 270.0, 600.0, 1000.0, 1500.0),
                       "none")
"""The oil flow rate sweep [l/min per bearing] (see :class:`FlowSweep`)."""


def get_table4_study(key: str) -> Table4Study:
    """A Table 4 study by key, title, section or number.

    Parameters
    ----------
    key : str
        'load', 'axial load', 'axial-load', '5.1' or '1' (and likewise for the other three).

    Returns
    -------
    Table4Study
        The study (the same object as in :data:`TABLE4`).

    Raises
    ------
    InputError
        If no study matches (field ``study``).
    """
    text = str(key).strip().lower().replace("_", " ").replace("-", " ")
    for number, study in enumerate(TABLE4.values(), start=1):
        if text in (study.name, study.title, study.paper_section, str(number)):
            return study
    raise InputError("study", key, f"not one of {list(TABLE4)} (or their Table 4 titles, "
                                   "sections 5.1-5.4, numbers 1-4)")
