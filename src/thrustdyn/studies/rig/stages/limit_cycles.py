"""Stage limit_cycles: Hopf points and limit cycles of the collar with its pads over a (load ×
flow) map per Table 4 case (issue 22; beyond the paper). compute() returns LimitCyclesData;
figures: thrustdyn.plots.rig_stages.limit_cycles_figures; report:
thrustdyn.studies.rig.sections.limit_cycles_sections.

For every installed bearing of each Table 4 nominal point (its clearance, speed, inlet
temperature; the case's rotor mass, oil and pad grid), at each supply of
``[studies.limit_cycles] flow_l_min`` (directed, split equally between the sides) and each
load of ``load_kN``:

1. the linear pad-stability model's least damped mode (frequency, ζ) on the (load, flow)
   grid (models.pad_stability, frictionless pivots: the default, an assumption);
2. where ζ changes sign between two neighbouring loads at one flow, the Hopf point between
   them on the nonlinear collar + pads model (studies.self_excited: located along the load,
   its first Lyapunov coefficient, criticality) and the limit cycles continued from it
   (autonomous harmonic balance, Floquet stability, folds: the hysteresis interval), the
   amplitude at the axial probe (the collar's axial displacement, zero to peak);
3. where ζ changes sign between two neighbouring flows at one load, the supply where it
   crosses zero, located on the linear model to ``flow_tol_l_min`` by Brent's method
   (studies.self_excited.linear_stability_crossing: each supply its own static THD state).
   A bracket closing on a jump of ζ is a failure line (ConvergenceError with |ζ|), never a
   crossing reported absent. At the loads of ``crossing_cycles_load_kN`` the nonlinear
   model's Hopf point there, its first Lyapunov coefficient and criticality and the limit
   cycles from it (amplitude, frequency, Floquet stability, folds: the hysteresis interval
   in the supply), on film tables built at the crossing and ``crossing_node_step_l_min``
   either side and interpolated linearly in the supply between them
   (studies.self_excited.cycles_at_crossing: the blend checked against tables built between
   the nodes, the largest stable cycle against time integration; about four table builds,
   ~30 s of CPU, per crossing).

A grid point without a static state (a supply too small for a film) is a failure line, not
a stable point. Where no ζ < 0 is found on the map, the finding says so.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_STUDIES, TABLE4_TITLES
from thrustdyn.units import m_to_um


@dataclass(frozen=True)
class HopfRecord:
    """One Hopf point of the map and its cycles.

    Attributes
    ----------
    case : str
        The case label ("<study>: <bearing>").
    flow_l_min : float
        Supply [l/min].
    load_kN : float
        The Hopf point's load [kN].
    frequency_Hz : float
        Its frequency [Hz].
    criticality : str
        'supercritical', 'subcritical' or 'degenerate'.
    max_stable_amplitude_um : float or None
        Largest zero-to-peak collar amplitude of a stable cycle on the branch [µm] (None: no
        stable cycle found).
    hysteresis_kN : tuple or None
        (low, high) load interval between the Hopf point and the fold of cycles (None: no
        fold found on the branch).
    branch_load_kN, branch_amplitude_um, branch_frequency_Hz, branch_stable : tuple
        The branch's points.
    """

    case: str
    flow_l_min: float
    load_kN: float
    frequency_Hz: float
    criticality: str
    max_stable_amplitude_um: float | None
    hysteresis_kN: tuple | None
    branch_load_kN: tuple
    branch_amplitude_um: tuple
    branch_frequency_Hz: tuple
    branch_stable: tuple


@dataclass(frozen=True)
class LocatedCrossing:
    """A change of stability along the supply at one load, located on the linear model.

    Attributes
    ----------
    case : str
        The case label ("<study>: <bearing>").
    load_kN : float
        The load [kN].
    flow_l_min : float
        The supply where ζ = 0 [l/min].
    tolerance_l_min : float
        Its tolerance [l/min].
    frequency_Hz : float
        The least damped mode's damped frequency there [Hz].
    stabilising : bool
        True where the static state turns stable as the supply grows.
    hopf_flow_l_min, hopf_frequency_Hz : float or None
        The nonlinear model's Hopf point there (tables interpolated between p_c and
        p_c ± ``crossing_node_step_l_min``: studies.self_excited.cycles_at_crossing) [l/min],
        [Hz] (None: not computed, or no Hopf point).
    criticality : str or None
        Its label ('supercritical', 'subcritical', 'degenerate').
    first_lyapunov_coefficient : float or None
        ℓ₁ [1/(s·m²)].
    node_first_lyapunov_coefficient : float or None
        ℓ₁ of the least damped pair on the tables built at the crossing alone [1/(s·m²)]
        (the check of the criticality: a sign that differs is a warning line).
    max_stable_amplitude_um : float or None
        Largest zero-to-peak collar amplitude of a stable cycle on its branch [µm].
    hysteresis_l_min : tuple or None
        (low, high) supply between the Hopf point and a fold of cycles of a subcritical
        branch [l/min].
    branch_flow_l_min, branch_amplitude_um, branch_frequency_Hz, branch_stable : tuple
        The branch's points.
    time_amplitude_error, time_period_error : float or None
        The largest stable cycle against time integration (relative errors).
    cycle_warnings : tuple of str
        Validity lines of the cycles.
    """

    case: str
    load_kN: float
    flow_l_min: float
    tolerance_l_min: float
    frequency_Hz: float
    stabilising: bool
    hopf_flow_l_min: float | None = None
    hopf_frequency_Hz: float | None = None
    criticality: str | None = None
    first_lyapunov_coefficient: float | None = None
    node_first_lyapunov_coefficient: float | None = None
    max_stable_amplitude_um: float | None = None
    hysteresis_l_min: tuple | None = None
    branch_flow_l_min: tuple = ()
    branch_amplitude_um: tuple = ()
    branch_frequency_Hz: tuple = ()
    branch_stable: tuple = ()
    time_amplitude_error: float | None = None
    time_period_error: float | None = None
    cycle_warnings: tuple = ()

    def with_cycles(self, cycles) -> "LocatedCrossing":
        """This crossing with the nonlinear model's Hopf point and cycles
        (studies.self_excited.CrossingCycles) filled in."""
        h, b, t = cycles.hopf, cycles.branch, cycles.time_check
        if h is None:
            return replace(self, cycle_warnings=tuple(cycles.warnings))
        node_l1 = float(cycles.node_lyapunov[0])
        amp = np.asarray([m_to_um(a) for a in b.amplitude_m[:, 0]])
        stable = np.asarray(b.stable, bool)
        hyst = None
        for lo, hi in b.hysteresis_intervals:
            hyst = (float(lo), float(hi))
        return replace(
            self, hopf_flow_l_min=float(h.value), hopf_frequency_Hz=float(h.frequency_Hz),
            criticality=h.criticality, first_lyapunov_coefficient=float(
                h.first_lyapunov_coefficient),
            node_first_lyapunov_coefficient=node_l1 if math.isfinite(node_l1) else None,
            max_stable_amplitude_um=float(amp[stable].max()) if stable.any() else None,
            hysteresis_l_min=hyst, branch_flow_l_min=tuple(float(v) for v in b.value),
            branch_amplitude_um=tuple(float(a) for a in amp),
            branch_frequency_Hz=tuple(float(f) for f in b.frequency_Hz),
            branch_stable=tuple(bool(v) for v in stable),
            time_amplitude_error=None if t is None else float(t.amplitude_error),
            time_period_error=None if t is None else float(t.period_error),
            cycle_warnings=tuple(cycles.warnings))


@dataclass(frozen=True)
class LimitCyclesData:
    """The limit_cycles stage's result.

    Attributes
    ----------
    cases : tuple of str
        "<study>: <bearing>" labels.
    flows_l_min, loads_kN : tuple of float
        The map's supplies [l/min] and loads [kN].
    frequency_Hz, damping_ratio : numpy.ndarray
        (case, flow, load): the linear model's least damped mode (NaN: no static state).
    hopf : tuple of HopfRecord
        The Hopf points located on the nonlinear model.
    flow_crossings : tuple of (str, float, float, float)
        (case, load [kN], flow a, flow b [l/min]): a sign change of ζ between two flows.
    located_crossings : tuple of LocatedCrossing
        Those located (a crossing that could not be located is a failure line instead).
    failures : tuple of str
        Points without a result (one line each).
    cpu_seconds : float
        Process CPU time of the stage [s].
    """

    cases: tuple
    flows_l_min: tuple
    loads_kN: tuple
    frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    hopf: tuple
    flow_crossings: tuple
    failures: tuple
    cpu_seconds: float
    located_crossings: tuple = ()

    def to_dataset(self) -> xr.Dataset:
        """The linear map (case, flow, load) and the Hopf points (dim ``hopf``)."""
        h, c = self.hopf, self.located_crossings
        return xr.Dataset(
            {
                "frequency": (("case", "flow", "load"), self.frequency_Hz, {
                    "units": "Hz", "long_name": "least damped mode, linear pad-stability model"}),
                "damping_ratio": (("case", "flow", "load"), self.damping_ratio, {"units": "1"}),
                "hopf_case": ("hopf", [r.case for r in h]),
                "hopf_flow": ("hopf", [r.flow_l_min for r in h], {"units": "l/min"}),
                "hopf_load": ("hopf", [r.load_kN for r in h], {"units": "kN"}),
                "hopf_frequency": ("hopf", [r.frequency_Hz for r in h], {"units": "Hz"}),
                "hopf_criticality": ("hopf", [r.criticality for r in h]),
                "hopf_max_stable_amplitude": ("hopf", [
                    np.nan if r.max_stable_amplitude_um is None else r.max_stable_amplitude_um
                    for r in h], {"units": "um", "long_name": "collar, zero to peak"}),
                "crossing_case": ("crossing", [r.case for r in c]),
                "crossing_load": ("crossing", [r.load_kN for r in c], {"units": "kN"}),
                "crossing_flow": ("crossing", [r.flow_l_min for r in c], {
                    "units": "l/min", "long_name": "supply where the least damped mode's "
                    "damping ratio crosses zero, linear model"}),
                "crossing_tolerance": ("crossing", [r.tolerance_l_min for r in c],
                                       {"units": "l/min"}),
                "crossing_frequency": ("crossing", [r.frequency_Hz for r in c], {"units": "Hz"}),
                "crossing_stabilising": ("crossing", [r.stabilising for r in c]),
                "crossing_hopf_flow": ("crossing", [_nan(r.hopf_flow_l_min) for r in c], {
                    "units": "l/min", "long_name": "Hopf point of the nonlinear model "
                    "(interpolated tables) at the crossing, NaN where not computed"}),
                "crossing_hopf_frequency": ("crossing", [_nan(r.hopf_frequency_Hz) for r in c],
                                            {"units": "Hz"}),
                "crossing_criticality": ("crossing", [r.criticality or "" for r in c]),
                "crossing_first_lyapunov_coefficient": (
                    "crossing", [_nan(r.first_lyapunov_coefficient) for r in c],
                    {"units": "1/(s m2)"}),
                "crossing_node_first_lyapunov_coefficient": (
                    "crossing", [_nan(r.node_first_lyapunov_coefficient) for r in c],
                    {"units": "1/(s m2)", "long_name": "least damped pair on the tables built "
                     "at the crossing alone: the check of the criticality"}),
                "crossing_max_stable_amplitude": (
                    "crossing", [_nan(r.max_stable_amplitude_um) for r in c],
                    {"units": "um", "long_name": "collar, zero to peak"}),
                "crossing_hysteresis_low": ("crossing", [
                    np.nan if r.hysteresis_l_min is None else r.hysteresis_l_min[0] for r in c],
                    {"units": "l/min"}),
                "crossing_hysteresis_high": ("crossing", [
                    np.nan if r.hysteresis_l_min is None else r.hysteresis_l_min[1] for r in c],
                    {"units": "l/min"}),
                "crossing_time_amplitude_error": (
                    "crossing", [_nan(r.time_amplitude_error) for r in c], {
                        "units": "1", "long_name": "largest stable cycle: time integration "
                        "against harmonic balance, relative amplitude difference"}),
                "crossing_branch_flow": (("crossing", "crossing_point"),
                                         _padded([r.branch_flow_l_min for r in c]),
                                         {"units": "l/min"}),
                "crossing_branch_amplitude": (("crossing", "crossing_point"),
                                              _padded([r.branch_amplitude_um for r in c]),
                                              {"units": "um",
                                               "long_name": "collar, zero to peak"}),
                "crossing_branch_frequency": (("crossing", "crossing_point"),
                                              _padded([r.branch_frequency_Hz for r in c]),
                                              {"units": "Hz"}),
                "crossing_branch_stable": (("crossing", "crossing_point"),
                                           _padded([r.branch_stable for r in c]),
                                           {"long_name": "1 stable, 0 unstable, NaN no point"}),
            },
            coords={"case": list(self.cases),
                    "flow": ("flow", list(self.flows_l_min), {"units": "l/min"}),
                    "load": ("load", list(self.loads_kN), {"units": "kN"})},
            attrs={"cpu_seconds": self.cpu_seconds,
                   "flow_crossings": [f"{c}|{w:g}|{a:g}|{b:g}" for c, w, a, b in
                                      self.flow_crossings]},
        )

    def datasets(self) -> list[DataFile]:
        """limit_cycles.nc."""
        return [DataFile("limit_cycles.nc", self.to_dataset(), {})]

    def summary(self) -> dict:
        """The Hopf points (with their branches: load [kN], collar amplitude [µm], frequency
        [Hz], stability), the flow crossings (located ones with their supply), the failures
        and the CPU time [s]."""
        return {"hopf": [{"case": r.case, "flow_l_min": r.flow_l_min, "load_kN": r.load_kN,
                          "frequency_Hz": r.frequency_Hz, "criticality": r.criticality,
                          "max_stable_amplitude_um": r.max_stable_amplitude_um,
                          "hysteresis_kN": None if r.hysteresis_kN is None
                          else list(r.hysteresis_kN),
                          "branch_load_kN": list(r.branch_load_kN),
                          "branch_amplitude_um": list(r.branch_amplitude_um),
                          "branch_frequency_Hz": list(r.branch_frequency_Hz),
                          "branch_stable": list(r.branch_stable)} for r in self.hopf],
                "flow_crossings": [list(c) for c in self.flow_crossings],
                "located_crossings": [{"case": r.case, "load_kN": r.load_kN,
                                       "flow_l_min": r.flow_l_min,
                                       "tolerance_l_min": r.tolerance_l_min,
                                       "frequency_Hz": r.frequency_Hz,
                                       "stabilising": r.stabilising,
                                       "hopf_flow_l_min": r.hopf_flow_l_min,
                                       "hopf_frequency_Hz": r.hopf_frequency_Hz,
                                       "criticality": r.criticality,
                                       "first_lyapunov_coefficient":
                                           r.first_lyapunov_coefficient,
                                       "node_first_lyapunov_coefficient":
                                           r.node_first_lyapunov_coefficient,
                                       "max_stable_amplitude_um": r.max_stable_amplitude_um,
                                       "hysteresis_l_min": None if r.hysteresis_l_min is None
                                       else list(r.hysteresis_l_min),
                                       "branch_flow_l_min": list(r.branch_flow_l_min),
                                       "branch_amplitude_um": list(r.branch_amplitude_um),
                                       "branch_frequency_Hz": list(r.branch_frequency_Hz),
                                       "branch_stable": list(r.branch_stable),
                                       "time_amplitude_error": r.time_amplitude_error,
                                       "time_period_error": r.time_period_error}
                                      for r in self.located_crossings],
                "unstable_points": int(np.sum(self.damping_ratio < 0)),
                "failures": list(self.failures), "cpu_seconds": self.cpu_seconds}

    def findings(self) -> list[dict]:
        """One finding per Hopf point and per case whose map has unstable points without a
        Hopf point along the load; one with line_Hz None where the map has no instability."""
        out = []
        for r in self.hopf:
            amp = r.max_stable_amplitude_um
            hyst = ("" if r.hysteresis_kN is None else
                    f", hysteresis over {r.hysteresis_kN[0]:.3g}-{r.hysteresis_kN[1]:.3g} kN")
            out.append({"case": r.case, "line_Hz": r.frequency_Hz, "mechanism": "limit cycle",
                        "amplitude_um": amp,
                        "where": f"load {r.load_kN:.3g} kN at {r.flow_l_min:g} l/min",
                        "text": f"{r.criticality} Hopf point of the collar and pads at "
                                f"{r.frequency_Hz:.1f} Hz"
                                + (f", stable cycles up to {amp:.3g} µm" if amp is not None
                                   else ", no stable small cycle") + hyst + "."})
        for r in self.located_crossings:
            if r.criticality is None:
                continue
            amp = r.max_stable_amplitude_um
            hyst = ("" if r.hysteresis_l_min is None else
                    f", hysteresis over {r.hysteresis_l_min[0]:.5g}-"
                    f"{r.hysteresis_l_min[1]:.5g} l/min")
            turns = "below" if r.stabilising else "above"
            node = r.node_first_lyapunov_coefficient
            kind = r.criticality
            if (node is not None and kind != "degenerate"
                    and (node < 0) != (r.first_lyapunov_coefficient < 0)):
                kind = (f"{kind} (not resolved by the film tables: ℓ₁ = "
                        f"{r.first_lyapunov_coefficient:.3g} on the interpolated tables, "
                        f"{node:.3g} 1/(s·m²) on the crossing's own)")
            out.append({"case": r.case, "line_Hz": r.hopf_frequency_Hz,
                        "mechanism": "limit cycle", "amplitude_um": amp,
                        "where": f"supply {r.hopf_flow_l_min:.5g} l/min at {r.load_kN:g} kN",
                        "text": f"{kind} Hopf point of the collar and pads along the "
                                f"supply at {r.hopf_frequency_Hz:.1f} Hz (unstable {turns})"
                                + (f", stable cycles up to {amp:.3g} µm" if amp is not None
                                   else ", no stable small cycle") + hyst + "."})
        for i, case in enumerate(self.cases):
            unstable = self.damping_ratio[i] < 0
            if any(r.case == case for r in self.hopf):
                continue
            if np.any(unstable):
                k, m = np.argwhere(unstable)[np.argmin(self.damping_ratio[i][unstable])]
                out.append({
                    "case": case, "line_Hz": float(self.frequency_Hz[i, k, m]),
                    "mechanism": "pad instability", "amplitude_um": None,
                    "where": f"{int(unstable.sum())} of {unstable.size} (load, flow) points, "
                             f"least damped at {self.loads_kN[m]:g} kN, "
                             f"{self.flows_l_min[k]:g} l/min",
                    "text": "the static state is linearly unstable there with no Hopf point "
                            "along the load on the map"
                            + "".join(self._crossing_text(case, w, a, b)
                                      for c, w, a, b in self.flow_crossings
                                      if c == case and w == self.loads_kN[m])
                            + ": the cycle's amplitude is not known from this map."})
            else:
                out.append({"case": case, "line_Hz": None, "mechanism": "limit cycle",
                            "amplitude_um": None,
                            "where": f"loads {self.loads_kN[0]:g}-{self.loads_kN[-1]:g} kN, "
                                     f"supplies {', '.join(f'{f:g}' for f in self.flows_l_min)}"
                                     " l/min",
                            "text": "no self-excited instability on this map: the static state "
                                    "is linearly stable at every point with a film."})
        return out


    def _crossing_text(self, case, load, a, b) -> str:
        for r in self.located_crossings:
            if r.case == case and r.load_kN == load and a <= r.flow_l_min <= b:
                turns = "returns" if r.stabilising else "is lost"
                return (f"; stability {turns} at {r.flow_l_min:.5g} ± {r.tolerance_l_min:g} "
                        f"l/min at {load:g} kN ({r.frequency_Hz:.1f} Hz, linear model"
                        + ("" if r.criticality is None else
                           f"; a {r.criticality} Hopf point on the nonlinear model")
                        + ")")
        return f"; stability changes between {a:g} and {b:g} l/min at {load:g} kN (not located)"


def _nan(value) -> float:
    return np.nan if value is None else float(value)


def _padded(rows) -> np.ndarray:
    """Rows of unequal length as a (n_rows, longest) float array padded with NaN."""
    width = max(max((len(r) for r in rows), default=0), 1)  # netCDF-3 reads no 0-width dim
    out = np.full((len(rows), width), np.nan)
    for i, r in enumerate(rows):
        out[i, :len(r)] = np.asarray(r, float)
    return out


def _record(case, flow, result) -> list[HopfRecord]:
    out = []
    for h, b in zip(result.scan.points, result.branches):
        amp = np.asarray([m_to_um(a) for a in b.amplitude_m[:, 0]])
        stable = np.asarray(b.stable, bool)
        hyst = None
        for lo, hi in b.hysteresis_intervals:
            hyst = (float(lo), float(hi))
        out.append(HopfRecord(
            case=case, flow_l_min=float(flow), load_kN=float(h.value),
            frequency_Hz=float(h.frequency_Hz), criticality=h.criticality,
            max_stable_amplitude_um=float(amp[stable].max()) if stable.any() else None,
            hysteresis_kN=hyst, branch_load_kN=tuple(float(v) for v in b.value),
            branch_amplitude_um=tuple(float(a) for a in amp),
            branch_frequency_Hz=tuple(float(f) for f in b.frequency_Hz),
            branch_stable=tuple(bool(s) for s in stable)))
    return out


def compute(sim) -> LimitCyclesData:
    """The limit_cycles stage at the run's Table 4 nominal points.

    Parameters
    ----------
    sim : RigSimulation
        The run (its case, [studies.limit_cycles] settings).

    Returns
    -------
    LimitCyclesData
    """
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.studies.self_excited import (
        BaseInputs, build, cycles_at_crossing, linear_stability_crossing,
        self_excited_analysis,
    )

    t0 = time.process_time()
    s = sim.settings.limit_cycles
    flows, loads = tuple(s.flow_l_min), tuple(sorted(s.load_kN))
    labels, bases = [], []
    for study in TABLE4_STUDIES:
        sc = sim.sweep_case(study)
        op = sc.operating
        for spec in sc.bearings:
            labels.append(f"{TABLE4_TITLES[study]}: {spec.name}")
            bases.append(BaseInputs(
                bearing=spec.parameter_set, clearance_um=float(spec.clearance_um),
                speed_rpm=float(op.speed_rpm), inlet_C=float(op.inlet_temperature_C),
                lubrication="directed", inlet_layer=spec.inlet_layer,
                rotor_mass_kg=float(sim.case.rotor.mass_kg),
                n_r=int(sc.pad_solver.get("n_r", 21)),
                n_theta=int(sc.pad_solver.get("n_theta", 31)), lubricant=sc.lubricant))
    shape = (len(labels), len(flows), len(loads))
    freq, zeta = np.full(shape, np.nan), np.full(shape, np.nan)
    failures, hopf, crossings, located = [], [], [], []
    done: dict = {}  # identical inputs of two cases computed once
    for i, (label, base) in enumerate(zip(labels, bases)):
        for k, flow in enumerate(flows):
            for m, load in enumerate(loads):
                inputs = replace(base, flow_l_min=float(flow), load_kN=float(load))
                if inputs not in done:
                    try:
                        ld = build(inputs)[1].least_damped
                        done[inputs] = (float(ld.damped_frequency_Hz), float(ld.damping_ratio))
                    except ThrustdynError as error:
                        done[inputs] = (math.nan, math.nan)
                        failures.append(f"{label}, {flow:g} l/min, {load:g} kN: {error}")
                freq[i, k, m], zeta[i, k, m] = done[inputs]
            for m in range(len(loads) - 1):
                za, zb = zeta[i, k, m], zeta[i, k, m + 1]
                if not (np.isfinite(za) and np.isfinite(zb)) or (za < 0) == (zb < 0):
                    continue
                key = ("hopf", base, flow, loads[m], loads[m + 1])
                if key not in done:
                    start = replace(base, flow_l_min=float(flow), load_kN=float(loads[m]))
                    sim.log(f"[limit_cycles] {label}, {flow:g} l/min: Hopf point between "
                            f"{loads[m]:g} and {loads[m + 1]:g} kN")
                    try:
                        done[key] = self_excited_analysis(
                            start, "load-kN", loads[m], loads[m + 1], n_steps=s.n_steps,
                            harmonics=s.harmonics, max_points=s.max_points,
                            n_film=s.n_film, n_tilt=s.n_tilt)
                    except ThrustdynError as error:
                        done[key] = None
                        failures.append(f"{label}, {flow:g} l/min, Hopf point between "
                                        f"{loads[m]:g} and {loads[m + 1]:g} kN: {error}")
                if done[key] is not None:
                    hopf += _record(label, flow, done[key])
                    failures += [f"{label}, {flow:g} l/min: {w}" for w in done[key].warnings]
        for m, load in enumerate(loads):
            for k in range(len(flows) - 1):
                za, zb = zeta[i, k, m], zeta[i, k + 1, m]
                if not (np.isfinite(za) and np.isfinite(zb)) or (za < 0) == (zb < 0):
                    continue
                a, b = float(flows[k]), float(flows[k + 1])
                crossings.append((label, float(load), a, b))
                key = ("flow", base, float(load), a, b)
                if key not in done:
                    sim.log(f"[limit_cycles] {label}, {load:g} kN: stability crossing between "
                            f"{a:g} and {b:g} l/min")
                    try:
                        done[key] = linear_stability_crossing(
                            replace(base, load_kN=float(load)), "flow-l-min", a, b,
                            tol=s.flow_tol_l_min)
                    except ThrustdynError as error:
                        done[key] = None
                        failures.append(f"{label}, {load:g} kN, stability crossing between "
                                        f"{a:g} and {b:g} l/min: {error}")
                if done[key] is not None:
                    x = done[key]
                    row = LocatedCrossing(
                        case=label, load_kN=float(load), flow_l_min=x.value,
                        tolerance_l_min=x.tolerance, frequency_Hz=x.frequency_Hz,
                        stabilising=x.stabilising)
                    if any(math.isclose(load, w) for w in s.crossing_cycles_load_kN):
                        ckey = ("cycles",) + key
                        if ckey not in done:
                            sim.log(f"[limit_cycles] {label}, {load:g} kN: Hopf point and "
                                    f"cycles at {x.value:.6g} l/min (nonlinear model)")
                            try:
                                done[ckey] = cycles_at_crossing(
                                    replace(base, load_kN=float(load)), x,
                                    node_step=s.crossing_node_step_l_min,
                                    harmonics=s.harmonics, max_points=s.crossing_max_points,
                                    n_film=s.n_film, n_tilt=s.n_tilt,
                                    check_time=s.crossing_time_check)
                                failures += [f"{label}, {load:g} kN, at {x.value:.6g} l/min: "
                                             f"{w}" for w in done[ckey].warnings]
                            except ThrustdynError as error:
                                done[ckey] = None
                                failures.append(f"{label}, {load:g} kN, Hopf point at the "
                                                f"crossing {x.value:.6g} l/min: {error}")
                        if done[ckey] is not None:
                            row = row.with_cycles(done[ckey])
                    located.append(row)
    sim.add_warnings(failures)
    return LimitCyclesData(cases=tuple(labels), flows_l_min=flows, loads_kN=loads,
                           frequency_Hz=freq, damping_ratio=zeta, hopf=tuple(hopf),
                           flow_crossings=tuple(crossings), failures=tuple(failures),
                           cpu_seconds=float(time.process_time() - t0),
                           located_crossings=tuple(located))
