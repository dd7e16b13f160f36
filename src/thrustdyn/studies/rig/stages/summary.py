"""Stage summary: Table 7 form, axial natural frequency per Table 4 study vs the bending
frequencies. compute() returns SummaryData; figure: thrustdyn.plots.rig_stages.summary_figures;
report: thrustdyn.studies.rig.sections.summary_sections."""

from __future__ import annotations

import math
from dataclasses import dataclass

import xarray as xr

from thrustdyn.studies.rig.findings import finding, mode_finding, supply_text, value_range_text
from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_STUDIES, TABLE4_TITLES


@dataclass(frozen=True)
class SummaryRow:
    """One Table 4 study in the Table 7 comparison.

    Attributes
    ----------
    study : str
        The study key.
    title : str
        Its Table 4 title.
    installed : list of str
        Bearings installed in the study.
    values : list of float
        Swept values of the study, in units.
    units : str
        Unit of the swept parameter.
    axial_nominal_Hz : float
        Linearised axial natural frequency at the nominal point [Hz].
    axial_min_Hz, axial_max_Hz : float
        Its range over the swept values [Hz].
    bending_Hz : list of float
        First two bending frequencies with the collar tilting stiffness [Hz].
    supply : str
        The study's oil supply in words (studies.rig.findings.supply_text).
    axial_mode : tuple of (float, float, float, bool) or None
        The one-mass axial mode at the study's nominal point: natural and damped frequency
        [Hz], damping ratio, overdamped (None: not computed).
    """

    study: str
    title: str
    installed: list[str]
    values: list[float]
    units: str
    axial_nominal_Hz: float
    axial_min_Hz: float
    axial_max_Hz: float
    bending_Hz: list[float]
    supply: str = ""
    axial_mode: tuple | None = None

    def record(self) -> dict:
        """The row as thrustdyn.plots.rig.plot_frequency_summary reads it (and the summary)."""
        return {"case": self.title, "axial_min_Hz": self.axial_min_Hz,
                "axial_max_Hz": self.axial_max_Hz, "axial_nominal_Hz": self.axial_nominal_Hz,
                "bending_Hz": self.bending_Hz}


@dataclass(frozen=True)
class SummaryData:
    """The summary stage's result: one SummaryRow per Table 4 study (TABLE4_STUDIES order).

    Attributes
    ----------
    rows : tuple of SummaryRow
        Per study: axial natural frequency (nominal, min, max) and bending frequencies [Hz].
    """

    rows: tuple[SummaryRow, ...]

    def records(self) -> list[dict]:
        """SummaryRow.record() of every row."""
        return [r.record() for r in self.rows]

    def datasets(self) -> list[DataFile]:
        """table7.nc: axial natural frequency (nominal, min, max) and bending frequencies
        [Hz] per Table 4 study."""
        records = self.records()
        ds = xr.Dataset(
            {"axial_natural_frequency_nominal": (
                "case", [r["axial_nominal_Hz"] for r in records], {"units": "Hz"}),
             "axial_natural_frequency_min": ("case", [r["axial_min_Hz"] for r in records],
                                             {"units": "Hz"}),
             "axial_natural_frequency_max": ("case", [r["axial_max_Hz"] for r in records],
                                             {"units": "Hz"}),
             "bending_frequency": (("case", "mode"), [r["bending_Hz"] for r in records],
                                   {"units": "Hz",
                                    "long_name": "with collar tilting stiffness"})},
            coords={"case": [r.study for r in self.rows], "mode": [1, 2]})
        return [DataFile("table7.nc", ds, {})]

    def summary(self) -> dict:
        """``{"table7": records}``."""
        return {"table7": self.records()}

    def findings(self) -> list[dict]:
        """Per Table 4 study: the one-mass axial natural frequency (its nominal value, its range
        over the sweep) and its distance to the nearest bending frequency."""
        out = []
        for r in self.rows:
            sweep = f"{r.title} {value_range_text(r.values, 'g')} {r.units}"
            where = f"{sweep}; {r.supply}" if r.supply else sweep
            text = (f"undamped natural frequency {r.axial_nominal_Hz:.1f} Hz at the nominal "
                    f"point, {value_range_text([r.axial_min_Hz, r.axial_max_Hz])} Hz over the "
                    "sweep")
            bending = [b for b in r.bending_Hz if b is not None and math.isfinite(b)]
            if bending:
                near = min(bending, key=lambda b: abs(b - r.axial_nominal_Hz))
                text += (f"; nearest bending mode {near:.1f} Hz "
                         f"({abs(near - r.axial_nominal_Hz):.1f} Hz away)")
            if r.axial_mode is None:
                out.append(finding(r.study, r.axial_nominal_Hz, "axial resonance", None, where,
                                   f"One-mass axial mode: {text}."))
                continue
            f_n, f_d, zeta, over = r.axial_mode
            one = mode_finding(r.study, "axial resonance", f_n, f_d, zeta, over, where,
                               "One-mass axial mode")
            one["text"] = one["text"][:-1] + f"; {text}."
            out.append(one)
        return out


def compute(sim) -> SummaryData:
    """Gather the Table 7 comparison from the waterfalls and lateral stages' summaries.

    Parameters
    ----------
    sim : RigSimulation
        The run (runs or reads back waterfalls and lateral).

    Returns
    -------
    SummaryData
    """
    from thrustdyn.case import case_axial_system
    from thrustdyn.solvers.linear import linear_modes_at

    wf = sim.waterfalls().summary
    lat = sim.lateral().summary
    rows = []
    for study, lcase in zip(TABLE4_STUDIES, lat["cases"]):
        w = wf[study]
        lo, hi = w["natural_frequency_range_Hz"]
        sc = sim.sweep_case(study)
        modes = linear_modes_at(case_axial_system(sc, n_positions=sim.n_positions,
                                                  cache_dir=sim.cache_dir,
                                                  laws=sim.laws(sc)).system)
        j = modes.least_damped
        mode = (float(modes.natural_frequency_Hz[j]), float(modes.damped_frequency_Hz[j]),
                float(modes.damping_ratio[j]), bool(modes.overdamped[j]))
        rows.append(SummaryRow(study, TABLE4_TITLES[study],
                               [b.name for b in sc.bearings], w["values"],
                               w["units"], w["natural_frequency_nominal_Hz"], lo, hi,
                               lcase["bending_with_Hz"], supply_text(sc), mode))
    return SummaryData(tuple(rows))
