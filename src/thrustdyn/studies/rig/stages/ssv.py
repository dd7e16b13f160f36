"""Stage ssv: where and why each Table 4 case would show an axial line, a coarse (static load ×
oil flow) SSV map per case (issue 23; beyond the paper). compute() returns SsvStageData;
figures: thrustdyn.plots.rig_stages.ssv_figures; report: thrustdyn.studies.rig.sections.
ssv_sections.

For each distinct Table 4 nominal point (``sim.sweep_case``), at the loads and oil flows of
[studies.ssv] and in both oil-supply arrangements of the flow stage (``ARRANGEMENTS``:
directed and flooded housing, one panel each: the map's ``bearings.lubrication`` field; the
flows default to the flow stage's and the curves use its ``FLOW_POSITIONS`` collar
positions, so they come from the bearing cache that stage filled), every mechanism of
:func:`thrustdyn.studies.ssv.point.case_point_mechanisms` (present or absent with the
reason), the dominant one and the predicted line (:mod:`thrustdyn.studies.ssv.map`).

The limit cycles and the sub-harmonic / quasi-periodic windows are merged from the stages
that map them, where their grids cover the point, not recomputed:

- the window under the case's excitation from the ``nonsmooth`` stage (the same one-mass
  system on the same curves, at its (case, arrangement, flow, load) grid: its regime, the
  period doubling's half-forcing line, the Neimark-Sacker point's second frequency); the
  1X runout's lines (``[studies.nonsmooth] runout_um``) are evaluated per point;
- the limit cycle from the ``limit_cycles`` stage (directed supplies at its flows, loads
  inside its load range, every bearing of the case): the cycle on its branches at the point's
  load, or why there is none;
- elsewhere both are evaluated per point (:func:`thrustdyn.studies.ssv.point.
  case_point_mechanisms`, ``[studies.ssv] subharmonic`` and ``limit_cycle``, default on): the
  windows by harmonic balance over the band, the limit cycle where the linear collar + pads
  model is unstable, its film tables shared over the loads of a flow.

Assumed: the coarse curves (9 positions) resolve the films' stiffness and damping at the
static state to the accuracy the flow stage states; a case with one installed bearing (the
clearance, temperature and speed studies) carries the map's load on that bearing's direct face
with the thrust on the shaft (``static_load_mode = "shaft"``: a loader needs the other bearing).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_STUDIES, TABLE4_TITLES

FIELDS = ("operating.static_load_kN", "bearings.flow_l_min")
"""The map's two case fields."""

PANEL = "bearings.lubrication"
"""The map's panel field: the oil-supply arrangement (the flow stage's ``ARRANGEMENTS``)."""

CASES_OWN = "case's own"
"""The arrangement label of a point without the panel field (the case's own supply)."""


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
        One :class:`thrustdyn.studies.ssv.map.SsvMap` per case, a panel per arrangement
        (:data:`PANEL`).
    failures : tuple of str
        Points without curves (one line each).
    cpu_seconds : float
        Process CPU time of the stage's computation [s] (curve workers not counted; the
        nonsmooth and limit_cycles stages it reads are not counted).
    options : SsvOptions
        The per-point evaluation's choices (the probe radius and the lateral force quoted
        in the report among them).
    merged : dict
        Per case label the count of points whose limit cycle / excitation window was taken
        from the limit_cycles / nonsmooth stage (``{"limit_cycles": n, "nonsmooth": n}``).
    """

    cases: tuple
    case_keys: tuple
    loads_kN: tuple
    flows_l_min: tuple
    maps: tuple
    failures: tuple
    cpu_seconds: float
    options: object = field(default_factory=lambda: _default_options())
    merged: dict = field(default_factory=dict)

    def datasets(self) -> list[DataFile]:
        """ssv_<case key>.nc, one per case."""
        return [DataFile(f"ssv_{key}.nc", m.to_dataset().assign_attrs(case_label=label), {})
                for key, label, m in zip(self.case_keys, self.cases, self.maps)]

    def summary(self) -> dict:
        """Per case and arrangement the dominant mechanism's count of points, the predicted
        lines (findings), failures and CPU time [s]."""
        from thrustdyn.studies.ssv.map import dominant

        out = {}
        for label, m in zip(self.cases, self.maps):
            counts: dict[str, dict[str, int]] = {}
            for rec in m.records:
                d = dominant(rec["mechanisms"])
                name = "none" if d is None else d["name"]
                arr = counts.setdefault(_arrangement(rec), {})
                arr[name] = arr.get(name, 0) + 1
            out[label] = counts
        return {"loads_kN": list(self.loads_kN), "flows_l_min": list(self.flows_l_min),
                "dominant_points": out, "findings": self.findings(),
                "probe_radius_m": float(self.options.probe_radius_m),
                "lateral_force_N": float(self.options.lateral_force_N),
                "merged_points": dict(self.merged),
                "failures": list(self.failures), "cpu_seconds": self.cpu_seconds}

    def findings(self) -> list[dict]:
        """One finding per case, arrangement and mechanism present at some point of its map,
        and one per case and arrangement for a limit cycle or sub-harmonic response present
        nowhere on it (``line_Hz`` None: how many points were evaluated and how many could
        not be, and how many are unstable with no cycle located).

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
            panels: dict[str, list] = {}
            for rec in m.records:
                panels.setdefault(_arrangement(rec), []).append(rec)
            for arrangement, recs in panels.items():
                found += _panel_findings(key, label, _supply_words(arrangement), recs,
                                         self.loads_kN, self.flows_l_min)
        return found


def _arrangement(rec) -> str:
    """A record's oil-supply arrangement (its :data:`PANEL` input, else :data:`CASES_OWN`)."""
    return str(rec["inputs"].get(PANEL, CASES_OWN))


def _supply_words(arrangement: str) -> str:
    return {"directed": "directed supply", "flooded-housing": "flooded housing"}.get(
        arrangement, f"{arrangement} supply")


OPEN_REASONS = ("not computed", "not evaluated", "point failed", "not located")
"""How the reason of an absent mechanism starts where its evaluation did not conclude."""


def _panel_findings(key, case_label, supply, records, loads_kN, flows_l_min) -> list[dict]:
    """The findings of one case's map in one arrangement (:meth:`SsvStageData.findings`)."""
    label = f"{case_label}, {supply}"
    found = []
    by_name: dict[str, list] = {}
    for rec in records:
        for mech in rec["mechanisms"]:
            if mech["present"]:
                by_name.setdefault(mech["name"], []).append((rec["inputs"], mech))
    n = len(records)
    for name, hits in by_name.items():
        f = np.array([h[1]["frequency_Hz"] for h in hits], float)
        amps = [(h[1]["amplitude_um"], i) for i, h in enumerate(hits)
                if h[1]["amplitude_um"] is not None]
        loads = sorted({h[0][FIELDS[0]] for h in hits})
        flows = sorted({h[0][FIELDS[1]] for h in hits})
        where = (f"{supply}, load {_span(loads)} kN × flow {_span(flows)} l/min per "
                 f"bearing ({len(hits)} of {n} points)")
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
        hyst = [(h[1]["hysteresis"], h[1].get("hysteresis_parameter") or "load_kN")
                for h in hits if h[1].get("hysteresis")]
        for unit in sorted({u for _, u in hyst}):
            v = [h for h, u in hyst if u == unit]
            words = {"load_kN": "kN of bearing load", "flow_l_min": "l/min of oil supply"}.get(
                unit, unit)
            amp_text += (f", hysteresis over {min(x[0] for x in v):.4g}-"
                         f"{max(x[1] for x in v):.4g} {words}")
        kinds = sorted({str(h[1].get("details", {}).get("kind")) for h in hits
                        if h[1].get("details", {}).get("kind")})
        forcing = [h[1]["details"]["forcing_Hz"] for h in hits
                   if h[1].get("details", {}).get("forcing_Hz") is not None]
        if kinds and forcing:
            amp_text += (f" ({' and '.join(kinds)} under forcing at "
                         f"{min(forcing):.1f}-{max(forcing):.1f} Hz)")
        found.append({"case": key, "line_Hz": line, "mechanism": name,
                      "amplitude_um": None if a is None else float(a), "where": where,
                      "text": f"{case_label}: {name} at {freq}{amp_text}, over {where}."})
    for name in ("limit cycle", "sub-harmonic response"):
        if name in by_name:
            continue
        reasons = [mech["reason"] or "" for rec in records
                   for mech in rec["mechanisms"] if mech["name"] == name]
        open_ = sum(r.startswith(OPEN_REASONS) for r in reasons)
        unlocated = sum(r.startswith("not located") for r in reasons)
        where = (f"{supply}, load {_span(list(loads_kN))} kN × flow "
                 f"{_span(list(flows_l_min))} l/min per bearing")
        found.append({"case": key, "line_Hz": None, "mechanism": name,
                      "amplitude_um": None, "where": where,
                      "text": f"{label}: no {name} on this map: absent at "
                              f"{len(reasons) - open_} of {n} points by its evaluation, not "
                              f"computed at {open_ - unlocated}"
                              + (f", not located at {unlocated} unstable points" if unlocated
                                 else "") + " (their records give why)."})
    return found


def _default_options():
    from thrustdyn.studies.ssv.point import SsvOptions

    return SsvOptions()


def _index(values, v) -> int | None:
    """Index of v in a grid (to round-off), or None."""
    hit = np.flatnonzero(np.isclose(np.asarray(values, float), float(v), rtol=1e-9, atol=1e-12))
    return int(hit[0]) if hit.size else None


def nonsmooth_window(ds, case_title: str, arrangement: str, flow: float, load: float):
    """The window under the case's excitation at one point, from the nonsmooth stage.

    Parameters
    ----------
    ds : xarray.Dataset
        The nonsmooth stage's ``nonsmooth.nc``.
    case_title : str
        The Table 4 case's title (its ``case`` coordinate).
    arrangement : str
        'directed' or 'flooded-housing'.
    flow, load : float
        The point's supply per bearing [l/min] and static load [kN].

    Returns
    -------
    Mechanism or None
        The sub-harmonic response under the excitation, present at the half-forcing line of
        a period doubling or the second frequency of a Neimark-Sacker point, absent with the
        stage's regime otherwise; None where the grid does not hold the point (or has no
        curves there).
    """
    from thrustdyn.studies.rig.stages.nonsmooth import REGIMES
    from thrustdyn.studies.ssv.mechanism import DISCRIMINATING_TESTS, Mechanism, absent
    from thrustdyn.studies.ssv.subharmonic import NAME

    cases = [str(c) for c in ds["case"].values]
    arrs = [str(a) for a in ds["arrangement"].values]
    if case_title not in cases or arrangement not in arrs:
        return None
    k, m = _index(ds["flow"].values, flow), _index(ds["load"].values, load)
    if k is None or m is None:
        return None
    at = (cases.index(case_title), arrs.index(arrangement), k, m)
    regime = REGIMES[int(ds["regime"].values[at])]
    if regime == "no curves":
        return None
    why = (f"nonsmooth stage: the case's one-mass model on the same curves, forced over "
           f"{float(ds['frequency'].values[0]):g}-{float(ds['frequency'].values[-1]):g} Hz "
           f"by {float(ds.attrs['excitation_N']):g} N (harmonic balance, continuation, Floquet "
           "stability, bifurcations located)",)
    if regime == "period-doubling":
        f = float(ds["period_doubling_frequency"].values[at])
        return Mechanism(NAME, True, frequency_Hz=f / 2, amplitude_um=None,
                         details={"kind": "period-doubling", "forcing": "excitation",
                                  "forcing_Hz": f, "source": "nonsmooth stage"},
                         evidence=why, discriminating_test=DISCRIMINATING_TESTS[NAME],
                         reason="the period-2 branch's amplitude is not continued in the "
                                "nonsmooth stage's scan")
    if regime.endswith("(time integration)"):  # an unresolved HB response, integrated
        return Mechanism(NAME, True, frequency_Hz=None, amplitude_um=None,
                         details={"kind": regime, "forcing": "excitation",
                                  "source": "nonsmooth stage"},
                         evidence=why, discriminating_test=DISCRIMINATING_TESTS[NAME],
                         reason="the steady state by time integration at the response's worst "
                                "point not balanced by harmonic balance (its line in the "
                                "nonsmooth stage's lift-off table)")
    if regime == "neimark-sacker":
        return Mechanism(NAME, True, frequency_Hz=float(ds["second_frequency"].values[at]),
                         amplitude_um=None,
                         details={"kind": "neimark-sacker", "forcing": "excitation",
                                  "forcing_Hz": float(ds["neimark_sacker_frequency"].values[at]),
                                  "source": "nonsmooth stage"},
                         evidence=why, discriminating_test=DISCRIMINATING_TESTS[NAME],
                         reason="a quasi-periodic response: its amplitude on the torus is not "
                                "computed by harmonic balance")
    reasons = {
        "period-1": "period-1 over the whole band under the excitation",
        "unstable period-1": "period-1 with unstable pieces between folds only (jumps), no "
                             "period doubling or Neimark-Sacker point",
        "held on the stop": "inside the band edge's jump: the face acts as a stop and the "
                            "collar stays on it (excitation below the load)",
        "lifts off the stop": "inside the band edge's jump the collar lifts off the stop every "
                              "cycle (an impacting motion, not classified by harmonic balance)",
        "no response": "the nonsmooth stage's response did not converge here",
    }
    return absent(NAME, f"{reasons[regime]} (nonsmooth stage)", why)


def stage_limit_cycle(summary: dict, ds, labels, flow: float, load: float):
    """The limit cycle at one point from the limit_cycles stage, over the case's bearings.

    Parameters
    ----------
    summary : dict
        The stage's summary (``hopf`` records with their branches).
    ds : xarray.Dataset
        Its ``limit_cycles.nc`` (``damping_ratio`` on (case, flow, load)).
    labels : sequence of str
        "<study title>: <bearing>" of each bearing of the case.
    flow, load : float
        The point's directed supply per bearing [l/min] and load [kN].

    Returns
    -------
    Mechanism or None
        The cycle on a branch at the point's load (a stable one first, then the largest),
        or absent with the map's verdict; None unless the grid covers the point for every
        bearing (its flows, its load range).
    """
    from thrustdyn.studies.ssv.mechanism import DISCRIMINATING_TESTS, Mechanism, absent
    from thrustdyn.studies.ssv.self_excited import CYCLE, branch_crossings

    cases = [str(c) for c in ds["case"].values]
    loads = np.asarray(ds["load"].values, float)
    k = _index(ds["flow"].values, flow)
    if k is None or not all(lb in cases for lb in labels) or not (
            loads.min() <= load <= loads.max()):
        return None
    why = ("limit_cycles stage: nonlinear collar + pads model, Hopf points along the load "
           f"between {loads.min():g} and {loads.max():g} kN at {flow:g} l/min directed, cycles "
           "by autonomous harmonic balance with Floquet stability",)
    found, verdicts, unlocated = [], [], []
    for label in labels:
        hopfs = [h for h in summary.get("hopf", []) if h["case"] == label
                 and np.isclose(h["flow_l_min"], flow)]
        for h in hopfs:
            v = np.asarray(h["branch_load_kN"], float)
            a, f = np.asarray(h["branch_amplitude_um"]), np.asarray(h["branch_frequency_Hz"])
            st = np.asarray(h["branch_stable"], bool)
            for i, t in branch_crossings(v, load):
                stable = bool(st[i] and st[i + 1])
                amp = float((1 - t) * a[i] + t * a[i + 1])
                found.append((not stable, -amp, amp, float((1 - t) * f[i] + t * f[i + 1]),
                              stable, h, label))
        zeta = np.asarray(ds["damping_ratio"].values[cases.index(label), k], float)
        if hopfs:
            verdicts.append(f"{label}: Hopf point(s) at " + ", ".join(
                f"{h['load_kN']:.4g} kN" for h in hopfs) + f", no cycle at {load:g} kN")
        elif np.all(zeta[np.isfinite(zeta)] > 0):
            verdicts.append(f"{label}: stable at every load of the map at this flow")
        else:
            unstable_here = _unstable_at(zeta, loads, load)
            crossings = [c for c in summary.get("located_crossings", [])
                         if c["case"] == label and np.isclose(c["load_kN"], load)]
            text = (f"{label}: unstable at {int(np.sum(zeta < 0))} of its loads with no Hopf "
                    "point along the load")
            if crossings:
                text += "; along the flow it turns " + ", ".join(
                    f"{'stable' if c['stabilising'] else 'unstable'} at "
                    f"{c['flow_l_min']:.5g} ± {c['tolerance_l_min']:g} l/min "
                    f"({c['frequency_Hz']:.4g} Hz, linear model)" for c in crossings)
            if unstable_here:
                unlocated.append((label, crossings))
            verdicts.append(text)
    if not found and unlocated:
        # the point grows from an unstable static state: its cycle was not computed, which
        # is not the same as no cycle
        return replace(absent(CYCLE, "not located: " + "; ".join(verdicts) + ": the cycle "
                              "this instability grows into is not computed by the "
                              "limit_cycles stage (limit_cycles stage)", why),
                       details={"flow_crossings": [c for _, cs in unlocated for c in cs],
                                "unstable": [label for label, _ in unlocated]})
    if not found:
        return absent(CYCLE, "; ".join(verdicts) + " (limit_cycles stage)", why)
    found.sort(key=lambda t: t[:2])
    _, _, amp, f, stable, h, label = found[0]
    return Mechanism(CYCLE, True, frequency_Hz=f, amplitude_um=amp,
                     hysteresis=None if h["hysteresis_kN"] is None else tuple(h["hysteresis_kN"]),
                     hysteresis_parameter="load_kN",
                     details={"hopf_points": [{"value": h["load_kN"],
                                               "frequency_Hz": h["frequency_Hz"],
                                               "criticality": h["criticality"]}],
                              "stable": stable, "bearing": label,
                              "source": "limit_cycles stage"},
                     evidence=why, discriminating_test=DISCRIMINATING_TESTS[CYCLE])


def unlocated_cycle(case, laws, merged, title: str, options):
    """The limit cycle at a point the limit_cycles stage finds unstable with no Hopf point
    along the load (:func:`stage_limit_cycle`'s "not located"): the per-point search of
    :func:`thrustdyn.studies.ssv.point.unstable_point_cycle` (the change of stability along
    the flow about the point, the motion from the perturbed static state by time
    integration) for each such bearing at its load at the chain's static state.

    Parameters
    ----------
    case : Case
        The point's case.
    laws : dict of str to BearingCurves
        Its bearings' curves.
    merged : Mechanism
        The stage's verdict (``details["unstable"]``: "<title>: <bearing>" labels).
    title : str
        The Table 4 case's title.
    options : SsvOptions

    Returns
    -------
    Mechanism
        The first bearing's cycle found, else the last verdict (the stage's evidence kept);
        the stage's own verdict where the per-point search cannot run (its reason added).
    """
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.studies.chain_stiffness import case_chain, case_chain_spec
    from thrustdyn.studies.ssv.point import cycle_inputs, unstable_point_cycle

    if not options.cycle_time_integration:
        return merged
    along = merged.reason.removeprefix("not located: ").removesuffix(
        ": the cycle this instability grows into is not computed by the limit_cycles stage "
        "(limit_cycles stage)")
    result = merged
    try:
        chain = case_chain(case, laws, case_chain_spec(case), None)
        loads = {next(n for n, law in laws.items() if law is link.law):
                 float(link.law.force(np.array(x))[0])
                 for link, x in zip(chain.film_links, chain.equilibrium.film_position_m)}
        for label in merged.details["unstable"]:
            name = label.removeprefix(f"{title}: ")
            result = unstable_point_cycle(
                cycle_inputs(case, name, loads[name]), name, options, merged.evidence,
                f"the limit_cycles stage finds no Hopf point along the load ({along})")
            if result.present:
                break
    except ThrustdynError as error:
        return replace(merged, reason=merged.reason + f"; the per-point search did not run "
                       f"({str(error).splitlines()[0]})")
    return replace(result, details={**result.details, "source": "limit_cycles stage and "
                                    "per-point search"})


def _unstable_at(zeta, loads, load) -> bool:
    """Whether ζ on the load grid (ascending) is negative at the load: at a grid load its
    own, between two grid loads either neighbour's (the instability is not excluded)."""
    zeta, loads = np.asarray(zeta, float), np.asarray(loads, float)
    hit = np.flatnonzero(np.isclose(loads, load))
    if hit.size:
        near = hit
    else:
        i = int(np.searchsorted(loads, load))
        near = np.array([j for j in (i - 1, i) if 0 <= j < loads.size], int)
    z = zeta[near]
    return bool(np.any(z[np.isfinite(z)] < 0))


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
    from thrustdyn.studies.rig.stages.flow import ARRANGEMENTS, FLOW_POSITIONS
    from thrustdyn.studies.ssv.map import SsvMap
    from thrustdyn.studies.ssv.mechanism import MECHANISMS
    from thrustdyn.netcdf import load_dataset
    from thrustdyn.studies.ssv.point import SsvOptions, case_point_mechanisms, point_design_checks
    from thrustdyn.studies.ssv.self_excited import CYCLE
    from thrustdyn.studies.ssv.subharmonic import NAME as SUB

    import json

    # the stages whose maps are merged (run or read back; their CPU is theirs)
    ns_stage, lc_stage = sim.nonsmooth(), sim.limit_cycles()
    ns = load_dataset(sim.out_dir / next(f for f in ns_stage.files if f.endswith(".nc")))
    lc = load_dataset(sim.out_dir / next(f for f in lc_stage.files if f.endswith(".nc")))
    t0 = time.process_time()
    settings = sim.settings.ssv
    cyc = sim.settings.limit_cycles
    loads, flows = tuple(settings.load_kN), tuple(settings.flow_l_min)
    options = SsvOptions(
        pad_stability=settings.pad_stability, n_positions=FLOW_POSITIONS,
        subharmonic=settings.subharmonic, runout_um=float(sim.settings.nonsmooth.runout_um),
        limit_cycle=settings.limit_cycle, cycle_loads_kN=(min(loads), max(loads)),
        cycle_time_integration=settings.time_integration,
        cycle_harmonics=cyc.harmonics, cycle_max_points=cyc.max_points,
        cycle_n_steps=cyc.n_steps, cycle_n_film=cyc.n_film, cycle_n_tilt=cyc.n_tilt)
    distinct: dict[str, list] = {}
    for study in TABLE4_STUDIES:
        sc = sim.sweep_case(study)
        if len(sc.bearings) == 1 and sc.rotor.static_load_mode == "loader":
            # one installed bearing: no loader link to hold; the thrust acts on the shaft
            # and that bearing's direct face carries it (as in the stability stage's maps)
            sc = sc.with_fields({"rotor.static_load_mode": "shaft"})
        distinct.setdefault(json.dumps(canonical(sc), sort_keys=True), [sc, []])[1].append(study)
    bases = list(distinct.values())
    grid = [(arr, q) for arr in ARRANGEMENTS for q in flows]
    flow_cases = [[case_with_flow(sc, q, None, arr) for arr, q in grid] for sc, _ in bases]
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
    maps, labels, keys, merged = [], [], [], {}
    for b, ((sc, studies), row) in enumerate(zip(bases, flow_cases)):
        records = []
        count = {"limit_cycles": 0, "nonsmooth": 0}
        title = TABLE4_TITLES[studies[0]]
        row_laws = laws[b * len(grid):(b + 1) * len(grid)]
        for a_index, arrangement in enumerate(ARRANGEMENTS):
            for load in loads:
                for q in range(len(flows)):
                    at = a_index * len(flows) + q
                    case_q, law = row[at], row_laws[at]
                    inputs = {PANEL: arrangement, FIELDS[0]: float(load),
                              FIELDS[1]: float(flows[q])}
                    if law is None:
                        records.append({"inputs": inputs, "error": "no bearing curves",
                                        "warnings": [], "mechanisms": [
                                            {"name": n, "present": False, "frequency_Hz": None,
                                             "amplitude_um": None, "band_Hz": None,
                                             "reason": "no bearing curves at this flow"}
                                            for n in MECHANISMS]})
                        continue
                    case = case_q.with_fields({FIELDS[0]: float(load)})
                    given = {}
                    if options.subharmonic:
                        window = nonsmooth_window(ns, title, arrangement, flows[q], load)
                        if window is not None:
                            given[SUB] = window
                            count["nonsmooth"] += 1
                    if options.limit_cycle and arrangement == "directed":
                        cycle = stage_limit_cycle(lc_stage.summary, lc,
                                                  [f"{title}: {x.name}" for x in case.bearings],
                                                  flows[q], load)
                        if cycle is not None and "unstable" in cycle.details:
                            cycle = unlocated_cycle(case, law, cycle, title, options)
                        if cycle is not None:
                            given[CYCLE] = cycle
                            count["limit_cycles"] += 1
                    mech = case_point_mechanisms(case, law, options, given)
                    records.append({"inputs": inputs, "error": None,
                                    "warnings": point_design_checks(case, law),
                                    "mechanisms": [m.to_dict() for m in mech]})
        label = " / ".join(TABLE4_TITLES[s] for s in studies)
        maps.append(SsvMap(sc.name, FIELDS, (np.array(loads), np.array(flows)), records,
                           panel_field=PANEL, panel_values=tuple(ARRANGEMENTS)))
        labels.append(label)
        keys.append(studies[0])
        merged[label] = count
    sim.add_warnings(failures)
    return SsvStageData(cases=tuple(labels), case_keys=tuple(keys), loads_kN=loads,
                        flows_l_min=flows, maps=tuple(maps), failures=tuple(failures),
                        cpu_seconds=float(time.process_time() - t0), options=options,
                        merged=merged)
