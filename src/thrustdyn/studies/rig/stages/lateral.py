"""Stage lateral: collar tilting stiffness per Table 4 case (Table 5), bending modes with and
without it (Table 6), Campbell diagram and mode shapes of case 1 (Figs. 7, 21, 22)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from thrustdyn.errors import InputError
from thrustdyn.parameter_sets.table4 import TABLE4
from thrustdyn.case import case_bearings as case_bearing_objects
from thrustdyn.studies.rig.report import _fig_section, _table_section
from thrustdyn.studies.rig.settings import STUDIES


def compute(sim, folder: Path):
    from thrustdyn.bearing import collar_tilting_stiffness, zero_load_equilibrium
    from thrustdyn.models.lateral import campbell_diagram
    from thrustdyn.studies.table4_tilting import tilting_effect
    from thrustdyn.case import build_rig_rotor as rig_rotor
    from thrustdyn.case import rig_nodes_for
    from thrustdyn.plots.lateral import (
        plot_campbell,
        plot_mode_shapes,
        plot_rotor_model,
    )

    names = [b.name for b in sim.case.bearings]
    if len(names) != 2:
        raise InputError("bearings", names, "the lateral stage models the rig rotor: two "
                         "bearings (#1 at collar 1, #2 at collar 2)")
    s = sim.settings.lateral
    files, sections, summary = [], [], {"cases": []}
    effects, stiffness = [], []
    t5 = [["case", "speed [rpm]", "clearance [µm]", "bearing", "x0 [µm]",
           "K direct [N·m/rad]", "K reverse [N·m/rad]", "K total [N·m/rad]"]]
    t6 = [["case", "mode", "whirl", "without tilting [Hz]", "with tilting [Hz]",
           "increase [%]"]]
    for study in STUDIES:
        rc = TABLE4[study]
        sc = sim.study_case(study)  # the Table 4 nominal point of the case study
        laws = sim.laws(sc)
        bearings = case_bearing_objects(sc)
        pair, detail = [0.0, 0.0], [None, None]
        for spec in sc.bearings:
            k = names.index(spec.name)
            bearing, curves = bearings[spec.name], laws[spec.name]
            x = zero_load_equilibrium(curves).x_m
            half = 0.5 * bearing.clearance_m
            if bearing.identical_sides and abs(x - half) <= 1e-6 * bearing.clearance_m:
                x = half  # symmetric at zero load: both sides are one computation
            tilt = collar_tilting_stiffness(bearing, x, workers=sim.workers, curves=curves,
                                            cache_dir=sim.cache_dir)
            pair[k] = tilt.total_Nm_rad
            detail[k] = {"x_um": x * 1e6, "direct_Nm_rad": tilt.direct_Nm_rad,
                         "reverse_Nm_rad": tilt.reverse_Nm_rad,
                         "total_Nm_rad": tilt.total_Nm_rad}
            t5.append([rc.title, sc.operating.speed_rpm, spec.clearance_um, spec.name, x * 1e6,
                       tilt.direct_Nm_rad, tilt.reverse_Nm_rad, tilt.total_Nm_rad])
        effect = tilting_effect(pair, sc.operating.speed_rpm, n_modes=s.n_modes)
        effects.append(effect)
        stiffness.append(pair)
        files.append(sim.save(effect.to_dataset(), folder, f"bending_{study}.nc",
                               table4_case=rc.title))
        for m in range(2):
            t6.append([rc.title, m + 1, effect.with_tilting.whirl[m],
                       effect.frequency_without_Hz[m], effect.frequency_with_Hz[m],
                       effect.increase_percent[m]])
        summary["cases"].append({
            "study": study, "case": rc.title, "speed_rpm": sc.operating.speed_rpm,
            "tilting_stiffness_Nm_rad": pair, "detail": detail,
            "bending_without_Hz": effect.frequency_without_Hz[:2],
            "bending_with_Hz": effect.frequency_with_Hz[:2],
            "whirl": list(effect.with_tilting.whirl[:2])})
    # Campbell and mode shapes of case 1 (Fig. 21: tilting stiffness of the first case)
    rotor = rig_rotor(tilting_stiffness_Nm_rad=tuple(stiffness[0]))
    speed_1 = summary["cases"][0]["speed_rpm"]
    campbell = campbell_diagram(rotor, s.speed_min_rpm, s.speed_max_rpm, s.n_speeds,
                                s.n_modes)
    nodes = rig_nodes_for(rotor.node_positions_m)
    k_label = f"K_tilt = {stiffness[0][0]:.3g}, {stiffness[0][1]:.3g} N·m/rad"
    files.append(sim.save(campbell.to_dataset(), folder, "campbell.nc",
                           tilting_stiffness_Nm_rad=list(stiffness[0])))
    files.append(sim.save(effects[0].with_tilting.to_dataset(), folder, "modes_case1.nc"))
    tilt_ds = xr.Dataset(
        {"tilting_stiffness": (("case", "bearing"), np.array(stiffness),
                               {"units": "N*m/rad", "description": "total, 0 = not installed"}),
         "frequency_without_tilting": (("case", "mode"), np.array(
             [e.frequency_without_Hz for e in effects]), {"units": "Hz"}),
         "frequency_with_tilting": (("case", "mode"), np.array(
             [e.frequency_with_Hz for e in effects]), {"units": "Hz"}),
         "speed": ("case", np.array([c["speed_rpm"] for c in summary["cases"]]),
                   {"units": "rpm"})},
        coords={"case": [TABLE4[k].title for k in STUDIES], "bearing": names,
                "mode": np.arange(effects[0].frequency_without_Hz.size)})
    files.append(sim.save(tilt_ds, folder, "tilting_study.nc"))
    fig = sim.figure(plot_rotor_model(rotor, "rig rotor FE model"), folder, "rotor_model.png")
    files.append(fig)
    sections.append(_fig_section(
        "Rotor model", "Mass and stiffness radii of the lateral FE model of the rig rotor, "
        "collars and journal supports (paper Fig. 7 form; dimensions and assumptions in "
        "parameter_sets/rig_rotor.py).", fig))
    fig = sim.figure(plot_campbell(campbell, f"Campbell diagram, {k_label}",
                                    highlight_speed_rpm=speed_1),
                      folder, "campbell.png")
    files.append(fig)
    sections.append(_fig_section(
        "Campbell diagram", f"Bending natural frequencies vs speed with the collar tilting "
        f"stiffness of the first Table 4 case ({k_label}), forward solid, backward dashed, "
        f"1X line (paper Fig. 21 form).", fig))
    fig = sim.figure(plot_mode_shapes(effects[0].with_tilting, (0, 1), nodes.collars,
                                       nodes.journals, f"first bending modes, {k_label}"),
                      folder, "mode_shapes.png")
    files.append(fig)
    sections.append(_fig_section(
        "Bending mode shapes", f"Vertical shapes of the first two bending modes at "
        f"{speed_1:g} rpm with the collars drawn to show their tilt "
        f"(paper Fig. 22 form).", fig))
    sections.append(_table_section(
        "Collar tilting stiffness (Table 5 form)", "Per Table 4 case and installed bearing, "
        "at its zero-load equilibrium (computed by the bearing layer, both sides).", t5))
    sections.append(_table_section(
        "Bending frequencies (Table 6 form)", "First two bending modes without and with the "
        "collar tilting stiffness, at each case's speed (computed; the 'without' values "
        "follow from the journal stiffness calibrated on the paper's Table 6 inputs).", t6))
    summary["campbell_speed_rpm"] = [s.speed_min_rpm, s.speed_max_rpm]
    summary["bending_case1_with_tilting_Hz"] = effects[0].frequency_with_Hz[:2]
    return summary, files, sections
