"""Stage flow: each Table 4 case's bearings at the oil flows a rig supplies, in both oil-supply
arrangements (issue 20, item 6; beyond the paper). compute() returns FlowData; figures:
thrustdyn.plots.rig_stages.flow_figures; report: thrustdyn.studies.rig.sections.flow_sections.

For every installed bearing of each Table 4 nominal point (``sim.sweep_case``), at
``FLOWS_L_MIN`` per bearing (split equally between its sides) and in each arrangement of
``ARRANGEMENTS``, from the bearing's free-tilt curves (``FLOW_POSITIONS`` collar positions,
from the bearing layer's cache):

- the dead band ([low, high] collar positions where neither side carries a film; NaN: none);
- the loaded-face stiffness k = −dF/dx at the static equilibrium under each load of
  ``LOADS_KN`` on the direct face (NaN where no position carries it: beyond the table, or
  inside the jump at a starved film's end);
- the axial mode with the collar resting on each face: the rotor mass on that face's law at
  its band edge, M·q'' + C·q' + k·q = 0 (solvers.linear; assumed: that bearing's face alone
  holds the shaft, the rotor mass of the case), or, without a band, at the zero-load
  equilibrium;
- the collar tilting stiffness at the zero-load equilibrium (zero in a band: no film).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import xarray as xr

from thrustdyn.studies.rig.findings import finding, value_range_text
from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_STUDIES, TABLE4_TITLES
from thrustdyn.units import kn_to_n, m_to_um

FLOWS_L_MIN = (100.0, 166.6, 270.0, 600.0, 1500.0)
"""Oil supply per bearing [l/min] (the rig's 166.6 and 270 among them)."""
QUICK_FLOWS_L_MIN = (166.6, 1500.0)
"""The supplies of a quick run."""
ARRANGEMENTS = ("directed", "flooded-housing")
FLOW_POSITIONS = 9
"""Collar positions of the stage's bearing curves (coarse: the cost stays bounded)."""
LOADS_KN = (1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0)
"""Static loads on the direct face [kN] of the loaded-face stiffness."""
FACES = ("direct", "reverse")


@dataclass(frozen=True)
class FlowData:
    """The flow stage's result, per bearing case (a Table 4 study's installed bearing),
    arrangement and flow.

    Attributes
    ----------
    cases : tuple of str
        "<study>: <bearing>" labels.
    flows_l_min : tuple of float
        Oil supply per bearing [l/min] (``FLOWS_L_MIN``, a quick run's ``QUICK_FLOWS_L_MIN``).
    arrangements : tuple of str
        The oil-supply arrangements (``ARRANGEMENTS``).
    loads_kN : tuple of float
        Loads of the loaded-face stiffness [kN] (``LOADS_KN``).
    clearance_um : numpy.ndarray
        Axial float of each case [µm].
    rotor_mass_kg : float
        Mass of the face modes [kg].
    dead_band_um : numpy.ndarray
        (case, arrangement, flow, edge) [µm], NaN without a band.
    loaded_face_stiffness_N_m : numpy.ndarray
        (case, arrangement, flow, load) [N/m], NaN where no position carries the load.
    face_position_um, face_frequency_Hz, face_damping_ratio : numpy.ndarray
        (case, arrangement, flow, face): the face's band edge [µm], the natural frequency
        [Hz] and damping ratio of the collar resting there; without a band, those at the
        zero-load equilibrium (the same for both faces).
    tilting_stiffness_Nm_rad : numpy.ndarray
        (case, arrangement, flow) at the zero-load equilibrium [N·m/rad] (0 in a band).
    failures : tuple of str
        Points without curves (the error, one line each).
    cpu_seconds : float
        Process CPU time of the stage's computation [s] (workers not counted).
    """

    cases: tuple
    flows_l_min: tuple
    clearance_um: np.ndarray
    rotor_mass_kg: float
    dead_band_um: np.ndarray
    loaded_face_stiffness_N_m: np.ndarray
    face_position_um: np.ndarray
    face_frequency_Hz: np.ndarray
    face_damping_ratio: np.ndarray
    tilting_stiffness_Nm_rad: np.ndarray
    failures: tuple
    cpu_seconds: float
    arrangements: tuple = ARRANGEMENTS
    loads_kN: tuple = LOADS_KN

    def to_dataset(self) -> xr.Dataset:
        """The arrays with coordinates (case, arrangement, flow [l/min], load [kN], face,
        edge) and units."""
        dims = ("case", "arrangement", "flow")
        return xr.Dataset(
            {
                "dead_band": (dims + ("edge",), self.dead_band_um, {
                    "units": "um", "long_name": "collar positions where no side carries a film"}),
                "loaded_face_stiffness": (dims + ("load",), self.loaded_face_stiffness_N_m, {
                    "units": "N m-1", "long_name": "k = -dF/dx with the load on the direct face"}),
                "face_position": (dims + ("face",), self.face_position_um, {"units": "um"}),
                "face_natural_frequency": (dims + ("face",), self.face_frequency_Hz, {
                    "units": "Hz", "long_name": "axial mode, collar resting on the face"}),
                "face_damping_ratio": (dims + ("face",), self.face_damping_ratio, {"units": "1"}),
                "tilting_stiffness": (dims, self.tilting_stiffness_Nm_rad, {
                    "units": "N m rad-1", "long_name": "at the zero-load equilibrium"}),
                "clearance": ("case", self.clearance_um, {"units": "um"}),
            },
            coords={"case": list(self.cases), "arrangement": list(ARRANGEMENTS),
                    "flow": ("flow", list(self.flows_l_min), {"units": "l/min",
                                                         "long_name": "supply per bearing"}),
                    "load": ("load", list(LOADS_KN), {"units": "kN"}),
                    "face": list(FACES), "edge": ["low", "high"]},
            attrs={"rotor_mass_kg": self.rotor_mass_kg, "n_positions": FLOW_POSITIONS,
                   "cpu_seconds": self.cpu_seconds},
        )

    def datasets(self) -> list[DataFile]:
        """flow.nc."""
        return [DataFile("flow.nc", self.to_dataset(), {})]

    def summary(self) -> dict:
        """Per case and arrangement, the dead band [µm] at each flow (None: none), the
        failures and the CPU time [s]."""
        out = {}
        for i, case in enumerate(self.cases):
            out[case] = {arr: [None if np.isnan(b[0]) else [float(b[0]), float(b[1])]
                               for b in self.dead_band_um[i, j]]
                         for j, arr in enumerate(ARRANGEMENTS)}
        return {"flows_l_min": list(self.flows_l_min), "dead_band_um": out,
                "failures": list(self.failures), "cpu_seconds": self.cpu_seconds}

    def findings(self) -> list[dict]:
        """Per bearing case and arrangement: where in flow a dead band appears (its edges
        [µm] per flow, the face modes [Hz]), or the conclusion that none does."""
        return _flow_findings(self)


def _flow_findings(data: FlowData) -> list[dict]:
    """FlowData.findings (one per bearing case and arrangement)."""
    keys = {title: key for key, title in TABLE4_TITLES.items()}
    out = []
    for i, label in enumerate(data.cases):
        title, _, bearing = label.partition(": ")
        case = keys.get(title, title)
        for j, arrangement in enumerate(data.arrangements):
            name = arrangement.replace("-", " ")
            band = data.dead_band_um[i, j]
            with_band = [k for k in range(len(data.flows_l_min)) if np.isfinite(band[k, 0])]
            flows = value_range_text(data.flows_l_min, "g")
            if not with_band:
                out.append(finding(case, None, "dead band", None,
                                   f"{bearing}, {name}, {flows} l/min per bearing",
                                   f"No dead band on {bearing} ({name} supply) at any flow: "
                                   f"a film on both faces at {flows} l/min."))
                continue
            bands = "; ".join(f"{band[k, 0]:.0f}–{band[k, 1]:.0f} µm at "
                              f"{data.flows_l_min[k]:g} l/min" for k in with_band)
            faces = data.face_frequency_Hz[i, j][with_band]
            out.append(finding(
                case, None, "dead band", None,
                f"{bearing}, {name}, "
                f"{value_range_text([data.flows_l_min[k] for k in with_band], 'g')} l/min "
                "per bearing, no load",
                f"The unloaded collar floats in a dead band on {bearing} ({name} supply): "
                f"{bands} (float {data.clearance_um[i]:g} µm); resting on a face its axial "
                f"mode is {value_range_text(faces.ravel())} Hz (a rattle between the faces "
                "has an amplitude-dependent line)."))
    return out


def _face_mode(mass_kg: float, stiffness_N_m: float, damping_N_s_m: float) -> tuple[float, float]:
    """Natural frequency [Hz] and damping ratio of the rotor mass on one face (solvers.linear)."""
    from thrustdyn.solvers.linear import linear_modes

    modes = linear_modes([[mass_kg]], [[stiffness_N_m]], [[damping_N_s_m]])
    if modes.natural_frequency_Hz.size == 0:
        return np.nan, np.nan
    return float(modes.natural_frequency_Hz[0]), float(modes.damping_ratio[0])


def compute(sim) -> FlowData:
    """The flow stage at the run's Table 4 nominal points.

    Parameters
    ----------
    sim : RigSimulation
        The run (its case, workers, cache).

    Returns
    -------
    FlowData
    """
    from thrustdyn.bearing import (
        collar_tilting_stiffness,
        equilibrium_position,
        zero_load_equilibrium,
    )
    from thrustdyn.case import case_bearings, case_with_flow, cases_bearing_laws
    from thrustdyn.errors import ThrustdynError

    t0 = time.process_time()
    flows = QUICK_FLOWS_L_MIN if sim.quick else FLOWS_L_MIN
    mass = float(sim.case.rotor.mass_kg)
    points = []  # (case index of each bearing, arrangement index, flow index, case)
    labels, clearances, names = [], [], []
    for study in TABLE4_STUDIES:
        sc = sim.sweep_case(study)
        first = len(labels)
        for spec in sc.bearings:
            labels.append(f"{TABLE4_TITLES[study]}: {spec.name}")
            clearances.append(float(spec.clearance_um))
            names.append(spec.name)
        for j, arrangement in enumerate(ARRANGEMENTS):
            for k, flow in enumerate(flows):
                points.append((range(first, len(labels)), j, k,
                               case_with_flow(sc, flow, None, arrangement)))
    shape = (len(labels), len(ARRANGEMENTS), len(flows))
    band = np.full(shape + (2,), np.nan)
    loaded = np.full(shape + (len(LOADS_KN),), np.nan)
    face_x, face_f, face_z = (np.full(shape + (2,), np.nan) for _ in range(3))
    tilt = np.full(shape, np.nan)
    failures = []
    try:  # every curve in one pool
        laws = cases_bearing_laws([p[3] for p in points], n_positions=FLOW_POSITIONS,
                                  workers=sim.workers, cache_dir=sim.cache_dir,
                                  progress=sim.progress)
    except ThrustdynError:  # one point without curves: each alone, the others from the cache
        laws = []
        for point in points:
            try:
                laws.append(cases_bearing_laws([point[3]], n_positions=FLOW_POSITIONS,
                                               workers=sim.workers, cache_dir=sim.cache_dir,
                                               progress=sim.progress)[0])
            except ThrustdynError as error:
                laws.append(None)
                failures.append(f"{', '.join(labels[i] for i in point[0])}, "
                                f"{ARRANGEMENTS[point[1]]}, {flows[point[2]]:g} l/min: "
                                f"{error}")
    for (rows, j, k, case), law in ((p, law) for p, law in zip(points, laws) if law is not None):
        for i in rows:
            name = names[i]
            curves = law[name]
            for m, load in enumerate(LOADS_KN):
                try:
                    loaded[i, j, k, m] = equilibrium_position(curves, kn_to_n(load)).stiffness_N_m
                except ThrustdynError:
                    pass  # no position carries it (beyond the table or inside a jump)
            if curves.dead_band_m is not None:
                band[i, j, k] = [m_to_um(v) for v in curves.dead_band_m]
                for n, x in enumerate(curves.dead_band_m):
                    face_x[i, j, k, n] = m_to_um(x)
                    face_f[i, j, k, n], face_z[i, j, k, n] = _face_mode(
                        mass, float(-curves.force(x)[1]), float(curves.damping(x)[0]))
                tilt[i, j, k] = 0.0
                continue
            try:
                eq = zero_load_equilibrium(curves)
            except ThrustdynError as error:
                failures.append(f"{labels[i]}, {ARRANGEMENTS[j]}, {flows[k]:g} l/min: "
                                f"{error}")
                continue
            face_x[i, j, k] = m_to_um(eq.x_m)
            face_f[i, j, k], face_z[i, j, k] = _face_mode(mass, eq.stiffness_N_m, eq.damping_N_s_m)
            try:
                bearing = case_bearings(case)[name]
                tilt[i, j, k] = collar_tilting_stiffness(
                    bearing, eq.x_m, workers=sim.workers, curves=curves,
                    cache_dir=sim.cache_dir).total_Nm_rad
            except ThrustdynError as error:
                failures.append(f"{labels[i]}, {ARRANGEMENTS[j]}, {flows[k]:g} l/min, "
                                f"tilting stiffness: {error}")
    sim.add_warnings(failures)
    return FlowData(cases=tuple(labels), flows_l_min=tuple(flows), clearance_um=np.asarray(clearances), rotor_mass_kg=mass,
                    dead_band_um=band, loaded_face_stiffness_N_m=loaded, face_position_um=face_x,
                    face_frequency_Hz=face_f, face_damping_ratio=face_z,
                    tilting_stiffness_Nm_rad=tilt, failures=tuple(failures),
                    cpu_seconds=float(time.process_time() - t0))
