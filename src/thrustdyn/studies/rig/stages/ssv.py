"""Stage ssv: where and why each Table 4 case would show an axial line, a coarse (static load ×
oil flow) SSV map per case (issue 23; beyond the paper). compute() returns SsvStageData;
figures: thrustdyn.plots.rig_stages.ssv_figures; report: thrustdyn.studies.rig.sections.
ssv_sections.

For each distinct Table 4 nominal point (``sim.sweep_case``), at the loads and oil flows of
[studies.ssv] (the flows default to the flow stage's, in the case's own supply arrangement,
and the curves use the flow stage's ``FLOW_POSITIONS`` collar positions, so they come from
the bearing cache that stage filled), every mechanism of
:func:`thrustdyn.studies.ssv.point.case_point_mechanisms` (present or absent with the
reason), the dominant one and the predicted line (:mod:`thrustdyn.studies.ssv.map`).
Assumed: the coarse curves (9 positions) resolve the films' stiffness and damping at the
static state to the accuracy the flow stage states; a case with one installed bearing (the
clearance, temperature and speed studies) carries the map's load on that bearing's direct face
with the thrust on the shaft (``static_load_mode = "shaft"``: a loader needs the other bearing).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_STUDIES, TABLE4_TITLES

FIELDS = ("operating.static_load_kN", "bearings.flow_l_min")
"""The map's two case fields."""


@dataclass(frozen=True)
class SsvStageData:
    """The ssv stage's result.

    Attributes
    ----------
    cases : tuple of str
        Labels of the distinct Table 4 cases ("<study titles>").
    case_keys : tuple of str
        Their Table 4 keys (the first study of each).
    loads_kN : tuple of float
        Static loads of the map [kN].
    flows_l_min : tuple of float
        Oil supply per bearing [l/min].
    maps : tuple
        One :class:`thrustdyn.studies.ssv.map.SsvMap` per case.
    failures : tuple of str
        Points without curves (one line each).
    cpu_seconds : float
        Process CPU time of the stage's computation [s] (curve workers not counted).
    """

    cases: tuple
    case_keys: tuple
    loads_kN: tuple
    flows_l_min: tuple
    maps: tuple
    failures: tuple
    cpu_seconds: float

    def datasets(self) -> list[DataFile]:
        """ssv_<case key>.nc, one per case."""
        return [DataFile(f"ssv_{key}.nc", m.to_dataset().assign_attrs(case_label=label), {})
                for key, label, m in zip(self.case_keys, self.cases, self.maps)]

    def summary(self) -> dict:
        """Per case the dominant mechanism's count of points, the predicted lines (findings),
        failures and CPU time [s]."""
        from thrustdyn.studies.ssv.map import dominant

        out = {}
        for label, m in zip(self.cases, self.maps):
            counts: dict[str, int] = {}
            for rec in m.records:
                d = dominant(rec["mechanisms"])
                name = "none" if d is None else d["name"]
                counts[name] = counts.get(name, 0) + 1
            out[label] = counts
        return {"loads_kN": list(self.loads_kN), "flows_l_min": list(self.flows_l_min),
                "dominant_points": out, "findings": self.findings(),
                "failures": list(self.failures), "cpu_seconds": self.cpu_seconds}

    def findings(self) -> list[dict]:
        """One finding per case and mechanism present at some point of its map.

        Returns
        -------
        list of dict
            ``case`` (Table 4 key), ``line_Hz`` (at the point of largest predicted amplitude,
            else the median over the points), ``mechanism``, ``amplitude_um`` (largest
            predicted, None when it predicts none), ``where`` (its loads and flows and the
            points), ``text`` (one sentence).
        """
        found = []
        for key, label, m in zip(self.case_keys, self.cases, self.maps):
            by_name: dict[str, list] = {}
            for rec in m.records:
                for mech in rec["mechanisms"]:
                    if mech["present"]:
                        by_name.setdefault(mech["name"], []).append((rec["inputs"], mech))
            n = len(m.records)
            for name, hits in by_name.items():
                f = np.array([h[1]["frequency_Hz"] for h in hits], float)
                amps = [(h[1]["amplitude_um"], i) for i, h in enumerate(hits)
                        if h[1]["amplitude_um"] is not None]
                loads = sorted({h[0][FIELDS[0]] for h in hits})
                flows = sorted({h[0][FIELDS[1]] for h in hits})
                where = (f"load {_span(loads)} kN × flow {_span(flows)} l/min per bearing "
                         f"({len(hits)} of {n} points)")
                if amps:
                    a, i = max(amps)
                    line = float(f[i])
                else:
                    a, line = None, float(np.median(f))
                bands = [h[1]["band_Hz"] for h in hits if h[1].get("band_Hz")]
                freq = (f"{min(b[0] for b in bands):.0f}-{max(b[1] for b in bands):.0f} Hz "
                        f"(band over the amplitudes the dead band allows)" if bands
                        else f"{f.min():.1f}-{f.max():.1f} Hz" if f.min() != f.max()
                        else f"{f[0]:.1f} Hz")
                amp_text = (f", up to {a:.3g} µm at the axial probe" if a is not None
                            else ", amplitude not predicted")
                found.append({"case": key, "line_Hz": line, "mechanism": name,
                              "amplitude_um": None if a is None else float(a), "where": where,
                              "text": f"{label}: {name} at {freq}{amp_text}, over {where}."})
        return found


def _span(values) -> str:
    return f"{values[0]:g}" if len(values) == 1 else f"{values[0]:g}-{values[-1]:g}"


def compute(sim) -> SsvStageData:
    """The ssv stage at the run's distinct Table 4 nominal points.

    Parameters
    ----------
    sim : RigSimulation
        The run (its case, settings, workers, cache).

    Returns
    -------
    SsvStageData
    """
    from thrustdyn.bearing.cache import canonical
    from thrustdyn.case import case_with_flow, cases_bearing_laws
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.studies.rig.stages.flow import FLOW_POSITIONS
    from thrustdyn.studies.ssv.map import SsvMap
    from thrustdyn.studies.ssv.mechanism import MECHANISMS
    from thrustdyn.studies.ssv.point import SsvOptions, case_point_mechanisms, point_design_checks

    import json

    t0 = time.process_time()
    settings = sim.settings.ssv
    loads, flows = tuple(settings.load_kN), tuple(settings.flow_l_min)
    options = SsvOptions(pad_stability=settings.pad_stability, n_positions=FLOW_POSITIONS)
    distinct: dict[str, list] = {}
    for study in TABLE4_STUDIES:
        sc = sim.sweep_case(study)
        if len(sc.bearings) == 1 and sc.rotor.static_load_mode == "loader":
            # one installed bearing: no loader link to hold; the thrust acts on the shaft
            # and that bearing's direct face carries it (as in the stability stage's maps)
            sc = sc.with_fields({"rotor.static_load_mode": "shaft"})
        distinct.setdefault(json.dumps(canonical(sc), sort_keys=True), [sc, []])[1].append(study)
    bases = list(distinct.values())
    flow_cases = [[case_with_flow(sc, q, None, None) for q in flows] for sc, _ in bases]
    flat = [c for row in flow_cases for c in row]
    failures = []
    try:  # every curve in one pool (the flow stage's, from the cache)
        laws = cases_bearing_laws(flat, n_positions=FLOW_POSITIONS, workers=sim.workers,
                                  cache_dir=sim.cache_dir, progress=sim.progress)
    except ThrustdynError:
        laws = []
        for c in flat:
            try:
                laws.append(cases_bearing_laws([c], n_positions=FLOW_POSITIONS,
                                               workers=sim.workers, cache_dir=sim.cache_dir,
                                               progress=sim.progress)[0])
            except ThrustdynError as error:
                laws.append(None)
                failures.append(f"{c.name}: {error}")
    maps, labels, keys = [], [], []
    for b, ((sc, studies), row) in enumerate(zip(bases, flow_cases)):
        records = []
        for load in loads:
            for q, (case_q, law) in enumerate(zip(row, laws[b * len(flows):(b + 1) * len(flows)])):
                inputs = {FIELDS[0]: float(load), FIELDS[1]: float(flows[q])}
                if law is None:
                    records.append({"inputs": inputs, "error": "no bearing curves",
                                    "warnings": [], "mechanisms": [
                                        {"name": n, "present": False, "frequency_Hz": None,
                                         "amplitude_um": None, "band_Hz": None,
                                         "reason": "no bearing curves at this flow"}
                                        for n in MECHANISMS]})
                    continue
                case = case_q.with_fields({FIELDS[0]: float(load)})
                mech = case_point_mechanisms(case, law, options)
                records.append({"inputs": inputs, "error": None,
                                "warnings": point_design_checks(case, law),
                                "mechanisms": [m.to_dict() for m in mech]})
        label = " / ".join(TABLE4_TITLES[s] for s in studies)
        maps.append(SsvMap(sc.name, FIELDS, (np.array(loads), np.array(flows)), records))
        labels.append(label)
        keys.append(studies[0])
    sim.add_warnings(failures)
    return SsvStageData(cases=tuple(labels), case_keys=tuple(keys), loads_kN=loads,
                        flows_l_min=flows, maps=tuple(maps), failures=tuple(failures),
                        cpu_seconds=float(time.process_time() - t0))
