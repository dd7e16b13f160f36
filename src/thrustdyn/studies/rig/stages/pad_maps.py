"""Stage pad_maps: pressure, temperature and flow regime over one pad of each bearing
(Figs. 8-9)."""

from __future__ import annotations

from pathlib import Path

from thrustdyn.case import pad_solver_options as _pad_options
from thrustdyn.studies.rig.report import _fig_section, _table_section


def compute(sim, folder: Path):
    from thrustdyn.pad import design_checks, solve_pad_load
    from thrustdyn.case import build_lubricant as get_lubricant
    from thrustdyn.case import build_pad_geometry as get_bearing_geometry
    from thrustdyn.plots.pad_maps import plot_pad_maps
    from thrustdyn.units import celsius_to_kelvin, rpm_to_rad_s

    case, op = sim.case, sim.case.operating
    side_load = sim.settings.pad_maps.side_load_kN * 1e3
    oil = get_lubricant(case.lubricant)
    options = _pad_options(case)
    files, sections, rows, summary = [], [], [], {}
    rows.append(["bearing", "pads", "side load [kN]", "h_pivot [µm]", "h_min [µm]",
                 "p_max [MPa]", "T_max [°C]", "Re_max", "power loss/side [kW]",
                 "design checks"])
    for i, spec in enumerate(case.bearings):
        geometry = get_bearing_geometry(spec.parameter_set)
        sol = solve_pad_load(geometry, oil, load_N=side_load / geometry.n_pads,
                             speed_rad_s=rpm_to_rad_s(op.speed_rpm),
                             inlet_temperature_K=celsius_to_kelvin(op.inlet_temperature_C),
                             options=options)
        checks = design_checks(sol, turbulence_onset_reynolds=options.turbulence_onset_reynolds)
        files.append(sim.save(sol.to_dataset(), folder, f"pad_{spec.name}.nc",
                               bearing=spec.name, parameter_set=spec.parameter_set,
                               side_load_N=side_load, n_pads=geometry.n_pads))
        title = (f"{spec.name} ({spec.parameter_set}, {geometry.n_pads} pads): side load "
                 f"{side_load / 1e3:g} kN, {op.speed_rpm:g} rpm, inlet "
                 f"{op.inlet_temperature_C:g} °C")
        fig = sim.figure(plot_pad_maps(sol, title=title), folder, f"pad_maps_{spec.name}.png")
        files.append(fig)
        paper = {0: "Fig. 8", 1: "Fig. 9"}.get(i)
        sections.append(_fig_section(
            f"Pad maps, {spec.name}",
            f"Pressure, film temperature and flow regime (local Reynolds number) over one pad "
            f"of {spec.name} carrying {side_load / geometry.n_pads:.0f} N "
            f"({side_load / 1e3:g} kN on the side), thermohydrodynamic pad model"
            + (f" (paper {paper} form)." if paper else "."), fig))
        rows.append([spec.name, geometry.n_pads, side_load / 1e3, sol.film_pivot_m * 1e6,
                     sol.h_min_m * 1e6, sol.p_max_Pa * 1e-6, sol.T_max_K - 273.15,
                     sol.Re_max, sol.power_loss_W * geometry.n_pads * 1e-3,
                     "; ".join(checks) or "none"])
        summary[spec.name] = {"film_pivot_um": sol.film_pivot_m * 1e6,
                              "h_min_um": sol.h_min_m * 1e6, "p_max_MPa": sol.p_max_Pa * 1e-6,
                              "T_max_C": sol.T_max_K - 273.15, "Re_max": sol.Re_max,
                              "design_checks": checks}
    sections.append(_table_section("Pad operating point", "One pad per bearing at the stated "
                                   "side load (computed); design checks against the default "
                                   "limits of pad.DesignLimits (130 °C white metal, 10 µm "
                                   "minimum film, laminar regime below Re 1000).", rows))
    return summary, files, sections
