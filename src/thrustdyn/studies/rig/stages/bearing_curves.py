"""Stage bearing_curves: F(x), C(x) of every operating point of the run (Figs. 10, 11, 15,
17, 19); the maps reuse them from the bearing layer's disk cache. compute() returns
BearingCurvesData; figures: thrustdyn.plots.rig_stages.bearing_curves_figures; report:
thrustdyn.studies.rig.sections.bearing_curves_sections."""

from __future__ import annotations

import math
from dataclasses import dataclass

from thrustdyn.case import Case
from thrustdyn.studies.rig.points import DataFile, file_tag
from thrustdyn.studies.rig.settings import TABLE4_STUDIES
from thrustdyn.units import m_to_um, rad_s_to_hz

STAGE = "bearing_curves"


@dataclass(frozen=True)
class CurvePoint:
    """The curves of one bearing at one operating point, and their zero-load equilibrium.

    Attributes
    ----------
    bearing : str
        Bearing name.
    clearance_um : float
        Its axial clearance [µm].
    speed_rpm : float
        Shaft speed [rpm].
    inlet_temperature_C : float
        Oil inlet temperature [°C].
    curves : thrustdyn.bearing.BearingCurves
        F(x), C(x) tables (SI).
    x0_m : float
        Zero-load collar position [m].
    stiffness_N_m : float
        Film stiffness there [N/m].
    damping_N_s_m : float
        Squeeze damping there [N·s/m].
    one_mass_frequency_Hz : float
        √(k0/m)/2π with m the rotor mass [Hz] (this bearing alone).
    file : str
        Its NetCDF file name in the stage folder.
    """

    bearing: str
    clearance_um: float
    speed_rpm: float
    inlet_temperature_C: float
    curves: object
    x0_m: float
    stiffness_N_m: float
    damping_N_s_m: float
    one_mass_frequency_Hz: float
    file: str


@dataclass(frozen=True)
class CurveFamily:
    """A family of curves drawn together.

    Attributes
    ----------
    name : str
        'nominal' or the Table 4 study ('clearance', 'temperature', 'speed').
    paper_figure : str or None
        The paper figure whose form it takes.
    title : str
        What the family shows.
    speed_rpm, inlet_temperature_C : float
        Operating point of its first member [rpm], [°C].
    curves : tuple of BearingCurves
        Its members.
    labels : tuple of str
        One per member ('bearing-1', or 'bearing-1, cl = 260 µm').
    """

    name: str
    paper_figure: str | None
    title: str
    speed_rpm: float
    inlet_temperature_C: float
    curves: tuple
    labels: tuple[str, ...]


@dataclass(frozen=True)
class BearingCurvesData:
    """The bearing_curves stage's result.

    Attributes
    ----------
    rotor_mass_kg : float
        Rotor mass m of the one-mass frequencies [kg].
    points : tuple of CurvePoint
        Every distinct curve drawn, in the order first met.
    families : tuple of CurveFamily
        nominal, clearance, temperature, speed.
    """

    rotor_mass_kg: float
    points: tuple[CurvePoint, ...]
    families: tuple[CurveFamily, ...]

    def datasets(self) -> list[DataFile]:
        """One ``curves_<bearing>_cl<µm>um_<rpm>rpm_<°C>C.nc`` per point (BearingCurves)."""
        return [DataFile(p.file, p.curves.to_dataset(), {"bearing": p.bearing})
                for p in self.points]

    def summary(self) -> dict:
        """Per curve: operating point, x0 [µm], stiffness [N/m], damping [N·s/m], file."""
        return {"curves": [{
            "bearing": p.bearing, "clearance_um": p.clearance_um, "speed_rpm": p.speed_rpm,
            "inlet_temperature_C": p.inlet_temperature_C, "x0_um": m_to_um(p.x0_m),
            "stiffness_N_m": p.stiffness_N_m, "damping_N_s_m": p.damping_N_s_m,
            "file": f"{STAGE}/{p.file}"} for p in self.points]}


def _curve_families(sim) -> list[tuple[str, str | None, str, list[tuple[str, Case]]]]:
    """(name, paper figure, title, [(label, case)]) of every family of curves drawn."""
    w = sim.settings.waterfalls
    cl = sorted(w.clearance.values)
    fams = [("nominal", "Figs. 10-11", "both bearings at the case's operating point",
             [("nominal", sim.case)])]
    fams.append(("clearance", "Fig. 15",
                 "clearance study (Table 4), lowest and highest clearance",
                 [(f"cl = {v:g} µm", sim.sweep_variant("clearance", v))
                  for v in sorted({cl[0], cl[-1]})]))
    fams.append(("temperature", "Fig. 17", "oil temperature study (Table 4)",
                 [(f"T_in = {v:g} °C", sim.sweep_variant("temperature", v))
                  for v in sorted(w.temperature.values)]))
    fams.append(("speed", "Fig. 19", "shaft speed study (Table 4)",
                 [(f"n = {v:g} rpm", sim.sweep_variant("speed", v))
                  for v in sorted(w.speed.values)]))
    return fams


def curve_variants(sim) -> list[Case]:
    """The cases whose curves the stage computes: the run's case and every value of the four
    Table 4 studies ([studies.waterfalls]).

    Parameters
    ----------
    sim : RigSimulation

    Returns
    -------
    list of Case
    """
    variants = [sim.case]
    for study in TABLE4_STUDIES:
        values = getattr(sim.settings.waterfalls, study).values
        variants += [sim.sweep_variant(study, v) for v in values]
    return variants


def compute(sim) -> BearingCurvesData:
    """The curves of every distinct operating point of the maps (computed here once, parallel
    pad points, into the bearing layer's disk cache) and the families drawn.

    Parameters
    ----------
    sim : RigSimulation
        The run (its case, settings, workers and cache).

    Returns
    -------
    BearingCurvesData
    """
    from thrustdyn.bearing import zero_load_equilibrium

    variants = curve_variants(sim)
    sim.warm_laws(variants)  # every curve's pad solutions in one worker pool
    mass = sim.case.rotor.mass_kg
    points: dict[str, CurvePoint] = {}

    def record(variant: Case, name: str):
        curves = sim.laws(variant)[name]
        spec = next(b for b in variant.bearings if b.name == name)
        op = variant.operating
        tag = (f"curves_{name}_cl{file_tag(spec.clearance_um)}um_{file_tag(op.speed_rpm)}rpm_"
               f"{file_tag(op.inlet_temperature_C)}C.nc")
        if tag not in points:
            eq = zero_load_equilibrium(curves)
            f0 = rad_s_to_hz(math.sqrt(eq.stiffness_N_m / mass))
            points[tag] = CurvePoint(name, spec.clearance_um, op.speed_rpm,
                                     op.inlet_temperature_C, curves, eq.x_m, eq.stiffness_N_m,
                                     eq.damping_N_s_m, f0, tag)
        return curves

    families = []
    for name, paper, title, members in _curve_families(sim):
        family, labels = [], []
        for label, variant in members:
            for spec in variant.bearings:
                family.append(record(variant, spec.name))
                labels.append(spec.name if name == "nominal" else f"{spec.name}, {label}")
        op = members[0][1].operating
        families.append(CurveFamily(name, paper, title, op.speed_rpm, op.inlet_temperature_C,
                                    tuple(family), tuple(labels)))
    return BearingCurvesData(mass, tuple(points.values()), tuple(families))
