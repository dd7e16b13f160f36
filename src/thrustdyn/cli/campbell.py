"""`thrustdyn campbell`: Campbell diagram and bending modes of the rig rotor (paper §5.5).

Mirrors thrustdyn.models.lateral.campbell_diagram / modal_analysis and
thrustdyn.studies.table4_tilting.tilting_effect on the rig rotor (thrustdyn.case.build_rig_rotor).
The collar tilting stiffness is either given (--tilting-stiffness-Nm-rad K1,K2; 0 = bearing
absent) or computed by the bearing layer for the Table 4 study chosen by --study
(--from-bearings); with neither, the rotor has no tilting stiffness. --all-studies gives Tables
5-6 over the four Table 4 studies.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from thrustdyn.cli.common import (
    FLOW_OPTION, FLOW_SPLIT_OPTION, INLET_LAYER_OPTION, JSON_OPTION, LUBRICATION_OPTION, OUT_OPTION, STRICT_OPTION,
    check_flow_split, check_inlet_layer, check_lubrication, conclude, emit_json, errors_as_typed, parse_float_list,
    check_out, prepare_out, run_guarded, warnings_attrs,
)
from thrustdyn.errors import InputError
from thrustdyn.units import m_to_um


def parse_pair(field: str, raw: str) -> tuple[float, float]:
    """'K1,K2' -> (K1, K2) floats.

    Parameters
    ----------
    field : str
        Option name reported by InputError.
    raw : str
        Comma list of exactly two numbers (in the option's unit).

    Returns
    -------
    tuple of float
        (K1, K2), bearings #1 and #2.

    Raises
    ------
    InputError
        Unless raw holds exactly two numbers.
    """
    values = parse_float_list(field, raw)
    if len(values) != 2:
        raise InputError(field, raw, "give two values 'K1,K2' (bearing #1, bearing #2)")
    return values[0], values[1]


def run_all_table4_studies(isothermal, workers, json_output, out):
    """Tables 5 and 6 over the four Table 4 studies, tilting stiffness from the bearing layer.

    Parameters
    ----------
    isothermal : bool
        Pad films without the energy equation.
    workers : int or None
        Processes for the pad solves.
    json_output : bool
        Print the result as JSON (else one text line per study).
    out : Path or None
        Folder for ``tilting_study.nc`` (None: nothing written).

    Returns
    -------
    dict
        ``thermal`` and ``studies``: per study its title, paper section, speed [rpm],
        clearance [µm], tilting stiffness of bearings #1, #2 [N·m/rad] (None when not
        installed), bending frequencies without and with tilting [Hz] and whirl directions;
        ``warnings`` (design checks of the pad solutions behind the tilting stiffness);
        ``files`` when written.
    """
    from thrustdyn.studies.table4_tilting import table4_tilting_effects, tilting_design_checks
    from thrustdyn.pad.options import PadSolverOptions

    check_out(out)  # before the analysis: a bad folder is refused before any work
    options = PadSolverOptions(thermal=not isothermal)
    study = table4_tilting_effects(pad_options=options, workers=workers)
    found = [line for entry, pair in zip(study.studies, study.stiffness)
             for line in tilting_design_checks(entry, pair, options)]
    rows = []
    for entry, pair, effect in zip(study.studies, study.stiffness, study.effects):
        rows.append({
            "study": entry.title, "paper_section": entry.paper_section,
            "speed_rpm": entry.speed_rpm, "clearance_um": entry.clearance_um,
            "tilting_stiffness_Nm_rad": [None if s is None else s.total_Nm_rad for s in pair],
            "frequency_without_tilting_Hz": effect.frequency_without_Hz,
            "frequency_with_tilting_Hz": effect.frequency_with_Hz,
            "whirl": list(effect.with_tilting.whirl)})
    result = {"thermal": not isothermal, "studies": rows, "warnings": found}
    if out is not None:
        from thrustdyn.netcdf import save_dataset

        out = prepare_out(out)
        ds = study.to_dataset().assign_attrs(**warnings_attrs(found))
        result["files"] = [str(save_dataset(ds, out / "tilting_study.nc"))]
    if json_output:
        emit_json(result)
    else:
        for r in rows:
            k = ", ".join("-" if v is None else f"{v:.4g}" for v in r["tilting_stiffness_Nm_rad"])
            f0, f1 = r["frequency_without_tilting_Hz"], r["frequency_with_tilting_Hz"]
            typer.echo(f"{r['study']:16s} K_tilt [N·m/rad] {k:24s} modes 1-2 (f_d): "
                       f"{f0[0]:.1f}/{f0[1]:.1f} -> {f1[0]:.1f}/{f1[1]:.1f} Hz")
    return result


def run_campbell(study_name, speed_min_rpm, speed_max_rpm, n_speeds, n_modes, tilting_raw,
                 from_bearings, isothermal, workers, json_output, out, flow_l_min=None,
                 flow_split_direct=None, lubrication="directed", inlet_layer="uniform-thickness"):
    """Campbell diagram and first bending modes of the rig rotor for one Table 4 study.

    Parameters
    ----------
    study_name : str
        Table 4 study ('axial load', 'axial clearance', 'oil temperature', 'shaft speed' or
        1-4).
    speed_min_rpm, speed_max_rpm : float
        Speed range of the Campbell diagram [rpm].
    n_speeds : int
        Number of speeds.
    n_modes : int
        Modes per speed.
    tilting_raw : str or None
        Collar tilting stiffness 'K1,K2' of bearings #1, #2 [N·m/rad].
    from_bearings : bool
        Tilting stiffness from the bearing layer at the study's zero-load equilibrium
        (exclusive with tilting_raw; neither: no tilting stiffness).
    isothermal : bool
        With from_bearings: pad films without the energy equation.
    workers : int or None
        Processes for the pad solves.
    json_output : bool
        Print the result as JSON (else a text summary).
    out : Path or None
        Folder for campbell.nc, modes.nc, bending_table.nc and the figures.
    flow_l_min : float or None
        With from_bearings: oil supply of each installed bearing [l/min] (the tilting
        stiffness at the equilibrium of the supplied, possibly starved, curves); None: flooded.
    flow_split_direct : float or None
        Share of that supply fed to each bearing's direct side, in (0, 1); None: 0.5.
    lubrication : {"directed", "flooded-housing"}
        How that supply reaches the pads. A directed supply leaving the collar in a dead band
        (no film on either side at zero load) gives that bearing zero tilting stiffness, with
        a warning and ``dead_band`` true in its ``tilting_stiffness_detail``.
    inlet_layer : {"uniform-thickness", "film-fraction"}
        The inlet layer of a directed supply (``thrustdyn.pad.supply``).

    Returns
    -------
    dict
        The study, journal stiffness [N/m], tilting stiffness [N·m/rad] and its source,
        rotor mass [kg], the Campbell diagram (speeds [rpm], natural and damped frequencies
        [Hz], whirl and damping ratios), the modes at the study speed and the bending table
        (damped frequencies without/with tilting [Hz], their natural frequencies, increase
        [%]), ``warnings`` (design checks of the pad solutions behind a tilting stiffness from
        the bearings); ``files`` when written.

    Raises
    ------
    InputError
        If both tilting_raw and from_bearings are given, or a supply without from_bearings.
    """
    from thrustdyn.case import build_rig_rotor, rig_nodes_for
    from thrustdyn.models.lateral import campbell_diagram
    from thrustdyn.parameter_sets import RIG_ROTOR, get_table4_study
    from thrustdyn.studies.table4_tilting import table4_study_tilting_stiffness, tilting_effect

    check_out(out)  # before the analysis: a bad folder is refused before any work
    study = get_table4_study(study_name)
    if tilting_raw is not None and from_bearings:
        raise InputError("--from-bearings", True, "give either it or --tilting-stiffness-Nm-rad")
    for option, value in (("--flow-l-min", flow_l_min), ("--flow-split-direct", flow_split_direct)):
        if value is not None and not from_bearings:
            raise InputError(option, value, "the oil supply acts through the bearing layer: "
                             "give --from-bearings")
    check_flow_split(flow_l_min, flow_split_direct)
    check_lubrication(lubrication)
    check_inlet_layer(inlet_layer)
    split = 0.5 if flow_split_direct is None else flow_split_direct
    stiffness_detail = None
    band_faces = (None, None)
    found: list[str] = []
    if tilting_raw is not None:
        tilting = parse_pair("tilting_stiffness_Nm_rad", tilting_raw)
        source = "given"
    elif from_bearings:
        from thrustdyn.pad.options import PadSolverOptions

        from thrustdyn.studies.table4_tilting import tilting_design_checks

        options = PadSolverOptions(thermal=not isothermal)
        from thrustdyn.studies.table4_tilting import is_dead_band

        pair = table4_study_tilting_stiffness(study, options, workers, flow_l_min, split,
                                              lubrication, inlet_layer)
        found = tilting_design_checks(study, pair, options, flow_l_min, split, lubrication,
                                      inlet_layer)
        tilting = tuple(0.0 if s is None else s.total_Nm_rad for s in pair)
        stiffness_detail = [None if s is None else {
            "direct_Nm_rad": s.direct_Nm_rad, "reverse_Nm_rad": s.reverse_Nm_rad,
            "total_Nm_rad": s.total_Nm_rad, "x_um": m_to_um(s.x_m),
            "dead_band": is_dead_band(s)} for s in pair]
        found += [f"{study.title}, bearing #{k + 1}: the collar floats in a dead band at zero "
                  "load (no film on either side): its tilting stiffness is zero"
                  for k, s in enumerate(pair) if s is not None and is_dead_band(s)]
        from thrustdyn.studies.table4_tilting import table4_study_face_tilting

        band_faces = table4_study_face_tilting(study, options, flow_l_min, split, lubrication,
                                               inlet_layer)
        source = "bearing layer" + (" (isothermal)" if isothermal else " (THD)") + (
            "" if flow_l_min is None else f", {flow_l_min:g} l/min per bearing")
    else:
        tilting = (0.0, 0.0)
        source = "none"

    rotor = build_rig_rotor(tilting_stiffness_Nm_rad=tilting)
    with errors_as_typed({"speed_min_rpm": ("--speed-min-rpm", speed_min_rpm, ""),
                          "speed_max_rpm": ("--speed-max-rpm", speed_max_rpm, ""),
                          "n_speeds": ("--n-speeds", n_speeds, ""),
                          "n_modes": ("--modes", n_modes, "")}):
        campbell = campbell_diagram(rotor, speed_min_rpm, speed_max_rpm, n_speeds, n_modes)
        faces = _face_campbell_lines(band_faces, tilting, speed_min_rpm, speed_max_rpm,
                                     n_speeds, n_modes)
    effect = tilting_effect(tilting, study.speed_rpm, n_modes=max(4, min(n_modes, 8)))
    modes = effect.with_tilting
    nodes = rig_nodes_for(rotor.node_positions_m)

    result = {
        "study": {"name": study.title, "paper_section": study.paper_section,
                 "bearings_installed": list(study.installed), "clearance_um": study.clearance_um,
                 "speed_rpm": study.speed_rpm, "inlet_temperature_C": study.inlet_temperature_C},
        "journal_stiffness_N_m": RIG_ROTOR["calibrated_journal_stiffness_N_m"],
        "tilting_stiffness_Nm_rad": list(tilting),
        "tilting_stiffness_source": source,
        "tilting_stiffness_detail": stiffness_detail,
        "flow_l_min": flow_l_min,
        "rotor_mass_kg": rotor.mass_kg,
        "campbell": {"speed_rpm": campbell.speed_rpm,
                     "natural_frequency_Hz": campbell.natural_frequency_Hz,
                     "damped_frequency_Hz": campbell.damped_frequency_Hz,
                     "whirl_ratio": campbell.whirl_ratio, "damping_ratio": campbell.damping_ratio},
        "modes_at_study_speed": {
            "speed_rpm": study.speed_rpm, "natural_frequency_Hz": modes.natural_frequency_Hz,
            "damped_frequency_Hz": modes.damped_frequency_Hz,
            "whirl": list(modes.whirl), "damping_ratio": modes.damping_ratio},
        "bending_table": {
            "frequency": "damped frequency Im λ/2π",
            "frequency_without_tilting_Hz": effect.frequency_without_Hz,
            "frequency_with_tilting_Hz": effect.frequency_with_Hz,
            "natural_frequency_without_tilting_Hz": effect.without.natural_frequency_Hz,
            "natural_frequency_with_tilting_Hz": effect.with_tilting.natural_frequency_Hz,
            "increase_percent": effect.increase_percent},
        "faces": None if not faces else [record for record, _ in faces],
        "warnings": found,
    }
    if faces:
        found.append(f"{study.title}: the zero-load state is a set (dead band); 'faces' gives "
                     "the tilting stiffness and the Campbell lines with the collar resting on "
                     "each face")
    if out is not None:
        _write_outputs(prepare_out(out), rotor, campbell, effect, nodes, study, tilting, result,
                       faces)
    if json_output:
        emit_json(result)
    else:
        typer.echo(f"study '{study.title}' (§{study.paper_section}), tilting stiffness "
                   f"{tilting[0]:.4g}, {tilting[1]:.4g} N·m/rad ({source})")
        typer.echo(f"bending modes at {study.speed_rpm:g} rpm, damped frequency f_d = Im λ/2π "
                   "(without -> with tilting):")
        for i in range(effect.frequency_without_Hz.size):
            typer.echo(f"  {i + 1}: {effect.frequency_without_Hz[i]:8.2f} -> "
                       f"{effect.frequency_with_Hz[i]:8.2f} Hz  ({modes.whirl[i]})")
        for record, _ in faces:
            k = ", ".join(f"{v:.4g}" for v in record["tilting_stiffness_pair_Nm_rad"])
            typer.echo(f"  collar resting on the {record['face']} face of {record['bearing']} "
                       f"(x = {record['position_um']:.2f} µm): tilting stiffness "
                       f"{record['tilting_stiffness_Nm_rad']:.4g} N·m/rad (K1, K2 = {k})")
        if out is not None:
            typer.echo(f"wrote {out}")
    return result


def _face_campbell_lines(band_faces, tilting, speed_min_rpm, speed_max_rpm, n_speeds, n_modes):
    """Per face of each bearing floating in a dead band: its JSON record and the Campbell
    diagram with that bearing's tilting stiffness the face's (the other bearing's unchanged:
    its own zero-load value, zero when its collar floats in its band too)."""
    from thrustdyn.case import build_rig_rotor
    from thrustdyn.models.lateral import campbell_diagram

    out = []
    for k, faces in enumerate(band_faces):
        for face in faces or ():
            pair = list(tilting)
            pair[k] = face.tilting_stiffness_Nm_rad
            diagram = campbell_diagram(build_rig_rotor(tilting_stiffness_Nm_rad=tuple(pair)),
                                       speed_min_rpm, speed_max_rpm, n_speeds, n_modes)
            out.append(({
                "face": face.face, "bearing": face.bearing, "bearing_number": k + 1,
                "position_um": m_to_um(face.position_m), "film_um": m_to_um(face.film_m),
                "film_stiffness_N_m": face.side_stiffness_N_m,
                "tilting_stiffness_Nm_rad": face.tilting_stiffness_Nm_rad,
                "tilting_stiffness_pair_Nm_rad": pair,
                "campbell": {"speed_rpm": diagram.speed_rpm,
                             "natural_frequency_Hz": diagram.natural_frequency_Hz,
                             "damped_frequency_Hz": diagram.damped_frequency_Hz,
                             "whirl_ratio": diagram.whirl_ratio,
                             "damping_ratio": diagram.damping_ratio}}, diagram))
    return out


def _write_outputs(out: Path, rotor, campbell, effect, nodes, study, tilting, result,
                   faces=()):
    from thrustdyn.plots.save import save_figure

    from thrustdyn.netcdf import save_dataset
    from thrustdyn.plots.lateral import plot_campbell, plot_mode_shapes, plot_rotor_model

    attrs = {"study": study.title, "tilting_stiffness_Nm_rad_1": tilting[0],
             "tilting_stiffness_Nm_rad_2": tilting[1], **warnings_attrs(result["warnings"])}
    for name, ds in (("campbell.nc", campbell.to_dataset()),
                     ("modes.nc", effect.with_tilting.to_dataset()),
                     ("bending_table.nc", effect.to_dataset())):
        ds.attrs.update(attrs)
        save_dataset(ds, out / name)
    label = f"K_tilt = {tilting[0]:.3g}, {tilting[1]:.3g} N·m/rad"
    figures = {
        "campbell.png": plot_campbell(campbell, f"Campbell diagram, {label}",
                                      highlight_speed_rpm=study.speed_rpm),
        "mode_shapes.png": plot_mode_shapes(effect.with_tilting, (0, 1), nodes.collars,
                                            nodes.journals, f"first bending modes, {label}"),
        "rotor_model.png": plot_rotor_model(rotor, "rig rotor FE model"),
    }
    names = ["campbell.nc", "modes.nc", "bending_table.nc"]
    if faces:
        import xarray as xr

        from thrustdyn.plots.lateral import plot_campbell_faces

        ds = xr.concat([d.to_dataset() for _, d in faces], dim="face").assign_coords(
            face=[f"bearing {r['bearing_number']} {r['face']}" for r, _ in faces])
        ds["tilting_stiffness"] = ("face", [r["tilting_stiffness_Nm_rad"] for r, _ in faces],
                                   {"units": "N*m/rad", "description": "that bearing's, with "
                                    "the collar resting on the face (the other's unchanged)"})
        ds["position"] = ("face", [r["position_um"] for r, _ in faces],
                          {"units": "um", "description": "collar position at the face"})
        ds.attrs.update(attrs)
        save_dataset(ds, out / "campbell_faces.nc")
        names.append("campbell_faces.nc")

        import math

        lines = []  # faces of one bearing with the same stiffness (identical sides) drawn once
        for r, d in faces:
            same = [line for line in lines if line[0] == r["bearing_number"] and math.isclose(
                line[1], r["tilting_stiffness_Nm_rad"], rel_tol=1e-9)]
            if same:
                same[0][2].append(r["face"])
            else:
                lines.append((r["bearing_number"], r["tilting_stiffness_Nm_rad"], [r["face"]], d))
        figures["campbell_faces.png"] = plot_campbell_faces(
            campbell, [(f"collar on the {' or the '.join(sides)} face of bearing #{number}, "
                        f"K_tilt = {k:.3g} N·m/rad", d) for number, k, sides, d in lines],
            f"Campbell diagram in the dead band ({study.title}, zero load)",
            highlight_speed_rpm=study.speed_rpm)
    for name, fig in figures.items():
        save_figure(fig, out / name, dpi=120)
    result["files"] = sorted(str(out / n) for n in (*names, *figures))


def _no_supply_for_all_table4_studies(flow_l_min, flow_split_direct):
    option, value = (("--flow-l-min", flow_l_min) if flow_l_min is not None
                     else ("--flow-split-direct", flow_split_direct))
    raise InputError(option, value, "not with --all-studies (Tables 5-6 are the flooded "
                     "paper's); give one --study with --from-bearings")


def register(app: typer.Typer) -> None:
    """Add the ``campbell`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("campbell")
    def campbell_command(
        study: str = typer.Option("axial load", "--study",
                                  help="Table 4 study: 'axial load', 'axial clearance', "
                                      "'oil temperature', 'shaft speed' (or 1-4)"),
        speed_min_rpm: float = typer.Option(6000.0, "--speed-min-rpm",
                                           help="Lowest shaft speed of the diagram [rpm]."),
        speed_max_rpm: float = typer.Option(15000.0, "--speed-max-rpm",
                                           help="Highest shaft speed of the diagram [rpm]."),
        n_speeds: int = typer.Option(31, "--n-speeds",
                                     help="Shaft speeds from the lowest to the highest, evenly "
                                          "spaced."),
        modes: int = typer.Option(12, "--modes", help="Modes per speed"),
        tilting_stiffness: Optional[str] = typer.Option(
            None, "--tilting-stiffness-Nm-rad",
            help="Collar tilting stiffness 'K1,K2' of bearings #1, #2 [N·m/rad]"),
        from_bearings: bool = typer.Option(
            False, "--from-bearings",
            help="Tilting stiffness from the bearing layer at the study's zero-load equilibrium"),
        isothermal: bool = typer.Option(False, "--isothermal",
                                        help="With --from-bearings: no energy equation"),
        workers: Optional[int] = typer.Option(1, "--workers", help="Processes for the pads"),
        all_studies: bool = typer.Option(
            False, "--all-studies",
            help="Tables 5-6: tilting stiffness (bearing layer) and bending frequencies with and "
                 "without it for the four Table 4 studies"),
        flow_l_min: Optional[float] = FLOW_OPTION,
        flow_split_direct: Optional[float] = FLOW_SPLIT_OPTION,
        lubrication: str = LUBRICATION_OPTION,
        inlet_layer: str = INLET_LAYER_OPTION,
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Campbell diagram (with the 1X line) and the first bending modes of the rig rotor,
        with and without the collar tilting stiffness (paper Figs. 21-22, Tables 5-6)."""
        if all_studies:
            if flow_l_min is not None or flow_split_direct is not None:
                run_guarded(_no_supply_for_all_table4_studies, flow_l_min, flow_split_direct)
            result = run_guarded(run_all_table4_studies, isothermal, workers, json_output, out)
        else:
            result = run_guarded(run_campbell, study, speed_min_rpm, speed_max_rpm, n_speeds,
                                 modes, tilting_stiffness, from_bearings, isothermal, workers,
                                 json_output, out, flow_l_min=flow_l_min,
                                 flow_split_direct=flow_split_direct, lubrication=lubrication,
                                 inlet_layer=inlet_layer)
        conclude(result["warnings"], strict)
