"""Stage bearing_curves: F(x), C(x) of every operating point of the run (Figs. 10, 11, 15,
17, 19); the maps reuse them from the bearing layer's disk cache."""

from __future__ import annotations

import math
from pathlib import Path

from thrustdyn.case import Case
from thrustdyn.studies.rig.report import _fig_section, _table_section, _tag
from thrustdyn.studies.rig.settings import STUDIES


def _curve_families(sim) -> list[tuple[str, str | None, str, list[tuple[str, Case]]]]:
    """(name, paper figure, title, [(label, case)]) of every family of curves drawn."""
    w = sim.settings.waterfalls
    cl = sorted(w.clearance.values)
    fams = [("nominal", "Figs. 10-11", "both bearings at the case's operating point",
             [("nominal", sim.case)])]
    fams.append(("clearance", "Fig. 15",
                 "clearance study (Table 4), lowest and highest clearance", [(f"cl = {v:g} µm", sim.study_variant("clearance", v))
                               for v in sorted({cl[0], cl[-1]})]))
    fams.append(("temperature", "Fig. 17", "oil temperature study (Table 4)",
                 [(f"T_in = {v:g} °C", sim.study_variant("temperature", v))
                  for v in sorted(w.temperature.values)]))
    fams.append(("speed", "Fig. 19", "shaft speed study (Table 4)",
                 [(f"n = {v:g} rpm", sim.study_variant("speed", v))
                  for v in sorted(w.speed.values)]))
    return fams


def compute(sim, folder: Path):
    from thrustdyn.bearing import zero_load_equilibrium
    from thrustdyn.plots.bearing_curves import (
        plot_damping,
        plot_forces,
        plot_stiffness,
    )

    # every distinct operating point of the maps, computed here once (parallel pad points)
    variants = [sim.case]
    for study in STUDIES:
        values = getattr(sim.settings.waterfalls, study).values
        variants += [sim.study_variant(study, v) for v in values]
    for variant in variants:
        sim.laws(variant)
    files, sections, saved = [], [], {}
    rows = [["bearing", "clearance [µm]", "speed [rpm]", "inlet [°C]", "x0 [µm]",
             "k0 [N/m]", "C0 [N·s/m]", "f = √(k0/m)/2π [Hz]", "table [µm]"]]
    summary = {"curves": []}
    mass = sim.case.rotor.mass_kg

    def record(variant: Case, name: str):
        curves = sim.laws(variant)[name]
        spec = next(b for b in variant.bearings if b.name == name)
        op = variant.operating
        tag = (f"curves_{name}_cl{_tag(spec.clearance_um)}um_{_tag(op.speed_rpm)}rpm_"
               f"{_tag(op.inlet_temperature_C)}C.nc")
        if tag not in saved:
            saved[tag] = sim.save(curves.to_dataset(), folder, tag, bearing=name)
            files.append(saved[tag])
            eq = zero_load_equilibrium(curves)
            f0 = math.sqrt(eq.stiffness_N_m / mass) / (2 * math.pi)
            rows.append([name, spec.clearance_um, op.speed_rpm, op.inlet_temperature_C,
                         eq.x_m * 1e6, eq.stiffness_N_m, eq.damping_N_s_m, f0,
                         f"{curves.x_min_m * 1e6:.1f}-{curves.x_max_m * 1e6:.1f}"])
            summary["curves"].append({
                "bearing": name, "clearance_um": spec.clearance_um, "speed_rpm": op.speed_rpm,
                "inlet_temperature_C": op.inlet_temperature_C, "x0_um": eq.x_m * 1e6,
                "stiffness_N_m": eq.stiffness_N_m, "damping_N_s_m": eq.damping_N_s_m,
                "file": saved[tag]})
        return curves

    for name, paper, title, members in _curve_families(sim):
        family, labels = [], []
        for label, variant in members:
            for spec in variant.bearings:
                family.append(record(variant, spec.name))
                labels.append(spec.name if name == "nominal" else f"{spec.name}, {label}")
        op = members[0][1].operating
        point = (f"{op.speed_rpm:g} rpm, {op.inlet_temperature_C:g} °C" if name == "nominal"
                 else title)
        fig = sim.figure(plot_forces(family, labels, f"Film forces: {point}"), folder,
                          f"forces_{name}.png")
        files.append(fig)
        fig_no = "Fig. 10" if name == "nominal" else paper
        sections.append(_fig_section(
            f"Bearing forces, {name}",
            f"(a) Load of each side and (b) net stiffness force F(x) vs collar position, "
            f"{title} (paper {fig_no} form).", fig))
        if name == "nominal":
            fig = sim.figure(plot_damping(family, labels, f"Squeeze damping: {point}"),
                              folder, "damping_nominal.png")
            files.append(fig)
            sections.append(_fig_section(
                "Bearing damping, nominal", "Squeeze-film damping coefficient C(x) of both "
                "bearings vs collar position, total and per side (paper Fig. 11 form).", fig))
            fig = sim.figure(plot_stiffness(family, labels, f"Film stiffness: {point}"),
                              folder, "stiffness_nominal.png")
            files.append(fig)
            sections.append(_fig_section(
                "Bearing stiffness, nominal", "Linearised film stiffness k(x) = −dF/dx vs "
                "collar position (no paper figure; the slope of Fig. 10b).", fig))
    sections.append(_table_section(
        "Zero-load equilibria of the computed curves",
        f"Per curve: the collar position where both sides balance, the stiffness and damping "
        f"there, and the one-mass frequency √(k0/m)/2π with m = {mass:g} kg (that bearing "
        f"alone).", rows))
    return summary, files, sections
