"""`thrustdyn curves`: force and damping of a double-sided thrust bearing vs collar position.

Mirrors thrustdyn.case.build_bearing + thrustdyn.bearing.compute_curves / zero_load_equilibrium / collar_tilting_stiffness.
Several values of clearance, inlet temperature or speed (repeated options or comma lists) make a
family: one curve per combination, drawn together (paper Figs. 15, 17, 19).
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import List, Optional

import typer

from thrustdyn.cli.common import (
    FLOW_OPTION,
    FLOW_SPLIT_OPTION,
    JSON_OPTION,
    INLET_LAYER_OPTION,
    LUBRICATION_OPTION,
    OUT_OPTION,
    STRICT_OPTION,
    check_flow_split,
    check_inlet_layer,
    check_lubrication,
    check_out,
    conclude,
    emit_json,
    errors_as_typed,
    prepare_out,
    progress_enabled,
    parse_float_list,
    run_guarded,
    warnings_attrs,
)
from thrustdyn.units import m_to_um


def _label(point: dict, varied: list[str]) -> str:
    units = {"clearance_um": "µm", "inlet_temperature_C": "°C", "speed_rpm": "rpm"}
    names = {"clearance_um": "cl", "inlet_temperature_C": "T_in", "speed_rpm": "n"}
    return ", ".join(f"{names[k]} = {point[k]:g} {units[k]}" for k in varied)


def _file_tag(point: dict) -> str:
    return f"cl{point['clearance_um']:g}um_{point['speed_rpm']:g}rpm_{point['inlet_temperature_C']:g}C"


def _pad_inlet_temperatures_C(bearing, eq) -> dict:
    """What each side's pads breathe at the zero-load equilibrium (one pad solve per side at
    its film): {side: {"inlet_C": bath (flooded housing) or supply, "leading_edge_C": the mix
    with the carry-over}}, None for a side whose solve fails there."""
    from thrustdyn.errors import ConvergenceError, FilmClosureError
    from thrustdyn.pad import solve_pad_film
    from thrustdyn.units import kelvin_to_celsius

    out = {}
    for side, geometry, film in (("direct", bearing.direct, eq.direct_film_m),
                                 ("reverse", bearing.reverse_geometry, eq.reverse_film_m)):
        sb = bearing.side_bearing(side)
        try:
            sol = solve_pad_film(geometry, sb.lubricant, film_m=film, speed_rad_s=sb.speed_rad_s,
                                 inlet_temperature_K=sb.inlet_temperature_K,
                                 options=sb.pad_options, supply=sb.oil_supply)
        except (FilmClosureError, ConvergenceError):
            out[side] = None
            continue
        out[side] = {"inlet_C": kelvin_to_celsius(sol.inlet_temperature_K),
                     "leading_edge_C": kelvin_to_celsius(sol.leading_edge_temperature_K)}
    return out


def _inlet_attrs(point: dict) -> dict:
    """The NetCDF attributes of what the pads breathe at the zero-load equilibrium (JSON
    ``pad_inlet_temperature_C``): ``pad_inlet_temperature_<side>_C`` (bath or supply) and
    ``leading_edge_temperature_<side>_C`` (with the carry-over), for each side solved."""
    attrs = {}
    for side, temps in (point.get("pad_inlet_temperature_C") or {}).items():
        if temps is not None:
            attrs[f"pad_inlet_temperature_{side}_C"] = temps["inlet_C"]
            attrs[f"leading_edge_temperature_{side}_C"] = temps["leading_edge_C"]
    return attrs


def run_curves(bearing_name, reverse_name, clearances, speeds, inlet_temperatures_C, lubricant, isothermal,
               positions, workers, tilt_mode, edge_fraction, tilting, use_cache, json_output, out,
               flow_l_min=None, flow_split_direct=None, lubrication="directed",
               inlet_layer="uniform-thickness"):
    """Bearing curves and zero-load equilibrium for every combination of the given values.

    Parameters
    ----------
    bearing_name : str
        Named pad set (both sides unless reverse_name).
    reverse_name : str or None
        Named pad set of the reverse side.
    clearances : list of float
        Total axial floats cl [µm].
    speeds : list of float
        Collar speeds [rpm].
    inlet_temperatures_C : list of float
        Oil inlet temperatures [°C].
    lubricant : str
        Named lubricant.
    isothermal : bool
        Pad films without the energy equation.
    positions : int
        Collar positions over the float.
    workers : int or None
        Processes for the pad solves.
    tilt_mode : str
        Damping with 'free' (massless) or 'frozen' pad tilt.
    edge_fraction : float
        Smallest film of the table, as a fraction of cl [-].
    tilting : bool
        Also the collar tilting stiffness at the zero-load equilibrium.
    use_cache : bool
        Use the on-disk bearing cache.
    json_output : bool
        Print the result as JSON (else one text line per point).
    out : Path or None
        Folder for one NetCDF per point and the forces, damping and stiffness figures.
    flow_l_min : float or None
        Oil supply of each bearing [l/min], split equally between its sides unless
        ``flow_split_direct`` (None: flooded).
    flow_split_direct : float or None
        Share of the supply fed to the direct side, in (0, 1) (None: 0.5).
    lubrication : {"directed", "flooded-housing"}
        How the supply reaches the pads (``thrustdyn.pad.supply``).
    inlet_layer : {"uniform-thickness", "film-fraction"}
        Radial distribution of a directed supply's oil at a starved leading edge (default
        the library's, ``thrustdyn.pad.DEFAULT_INLET_LAYER``).

    Returns
    -------
    dict
        ``points``: per combination its inputs, the table range [µm], the dead band
        ``dead_band_um`` ([low, high] collar positions where neither side carries a film, or
        None), ``negative_damping_um`` (per side with negative squeeze damping, the [low, high]
        collar positions spanning those table nodes, with a warning; or None), the zero-load
        equilibrium (x [µm], stiffness [N/m], damping [N·s/m], side loads
        [N]; None inside a dead band), with a supply the temperatures the pads breathe there
        (``pad_inlet_temperature_C`` per side: the bath of a flooded housing or the supply,
        and the leading-edge mix with the carry-over), the tilting stiffness [N·m/rad] when
        asked and the NetCDF path when written.
    """
    from thrustdyn.bearing import (
        collar_tilting_stiffness,
        compute_curves,
        curves_design_checks,
        zero_load_equilibrium,
    )
    from thrustdyn.case import build_bearing
    from thrustdyn.io.jsonable import to_jsonable
    from thrustdyn.pad.options import PadSolverOptions

    check_flow_split(flow_l_min, flow_split_direct)
    check_lubrication(lubrication)
    check_inlet_layer(inlet_layer)
    check_out(out)
    options = PadSolverOptions(thermal=not isothermal)
    progress = progress_enabled(json_output)
    points, family, labels = [], [], []
    grid = list(itertools.product(clearances, speeds, inlet_temperatures_C))
    varied = [name for name, values in (("clearance_um", clearances), ("speed_rpm", speeds),
                                        ("inlet_temperature_C", inlet_temperatures_C)) if len(values) > 1]
    for clearance_um, speed_rpm, inlet_temperature_C in grid:
        bearing = build_bearing(
            bearing_name, clearance_um=clearance_um, speed_rpm=speed_rpm,
            inlet_temperature_C=inlet_temperature_C, lubricant=lubricant, reverse=reverse_name,
            pad_options=options, flow_l_min=flow_l_min, lubrication=lubrication,
            inlet_layer=inlet_layer, **({} if flow_split_direct is None else {"flow_split_direct": flow_split_direct}))
        curves = compute_curves(bearing, n_positions=positions, workers=workers,
                                progress=progress, tilt_mode=tilt_mode,
                                edge_fraction=edge_fraction, use_cache=use_cache)
        band = curves.dead_band_m  # the zero-load state is then that band, not a position
        eq = None if band is not None else zero_load_equilibrium(curves)
        point = {"bearing": bearing_name, "reverse_bearing": reverse_name or bearing_name,
                "clearance_um": clearance_um, "speed_rpm": speed_rpm,
                "inlet_temperature_C": inlet_temperature_C,
                "lubricant": lubricant, "thermal": not isothermal, "tilt_mode": tilt_mode,
                "table_um": [m_to_um(curves.x_min_m), m_to_um(curves.x_max_m)],
                "flow_l_min": flow_l_min, "flow_split_direct": flow_split_direct,
                "lubrication": lubrication if flow_l_min is not None else None,
                "inlet_layer": (inlet_layer if flow_l_min is not None and lubrication == "directed"
                                else None),
                "carry_over": options.carry_over,
                "side_film_limit_um": [m_to_um(h) for h in curves.inputs.get("side_film_limit_m", [])],
                "dead_band_um": curves.dead_band_um,
                "negative_damping_um": curves.negative_damping_um,
                "zero_load_equilibrium": None if eq is None else {
                    "x_um": m_to_um(eq.x_m), "stiffness_N_m": eq.stiffness_N_m,
                    "damping_N_s_m": eq.damping_N_s_m, "direct_load_N": eq.direct_load_N,
                    "reverse_load_N": eq.reverse_load_N}}
        if flow_l_min is not None and eq is not None:
            point["pad_inlet_temperature_C"] = _pad_inlet_temperatures_C(bearing, eq)
        if tilting and eq is not None:
            tilt = collar_tilting_stiffness(bearing, eq.x_m, workers=workers, curves=curves)
            point["tilting_stiffness"] = {
                "direct_Nm_rad": tilt.direct_Nm_rad, "reverse_Nm_rad": tilt.reverse_Nm_rad,
                "total_Nm_rad": tilt.total_Nm_rad, "x_um": m_to_um(tilt.x_m)}
        label = _label(point, varied) if varied else ""
        # the design checks at the operating point the result describes (zero-load equilibrium)
        where = f"{bearing_name} {_label(point, ['clearance_um', 'speed_rpm', 'inlet_temperature_C'])}"
        point["warnings"] = [
            f"{where}: the collar floats in a dead band {point['dead_band_um'][0]:.4g} µm < x < "
            f"{point['dead_band_um'][1]:.4g} µm where neither side carries a film (no zero-load "
            "position)"] if eq is None else curves_design_checks(
            curves, eq.x_m, where=f"{where}, at the zero-load equilibrium")
        for lo, hi in point["negative_damping_um"] or []:
            point["warnings"].append(
                f"{where}: a side's squeeze damping ({tilt_mode} tilt) is negative for "
                f"{lo:.4g} µm <= x <= {hi:.4g} µm (a starved film with massless free pads "
                "feeds the axial motion there)")
        if out is not None:
            from thrustdyn.netcdf import save_dataset

            out = prepare_out(out)
            path = save_dataset(curves.to_dataset().assign_attrs(
                **warnings_attrs(point["warnings"]), **_inlet_attrs(point)),
                out / f"curves_{_file_tag(point)}.nc")
            point["netcdf"] = str(path)
        points.append(point)
        family.append(curves)
        labels.append(label)
    if out is not None:
        from thrustdyn.plots.bearing_curves import plot_damping, plot_forces, plot_stiffness

        title = f"{bearing_name}: " + (", ".join(
            f"{k} {v}" for k, v in (("cl", f"{clearances[0]:g} µm"), ("n", f"{speeds[0]:g} rpm"),
                                    ("T_in", f"{inlet_temperatures_C[0]:g} °C"))
            if {"cl": "clearance_um", "n": "speed_rpm", "T_in": "inlet_temperature_C"}[k] not in varied))
        figures = {"forces.png": plot_forces(family, labels, title),
                   "damping.png": plot_damping(family, labels, title),
                   "stiffness.png": plot_stiffness(family, labels, title)}
        from thrustdyn.plots.save import save_figure

        for name, fig in figures.items():
            save_figure(fig, out / name, dpi=120)
    result = {"points": points, "warnings": [w for point in points for w in point["warnings"]]}
    if json_output:
        emit_json(to_jsonable(result))
    else:
        for point in points:
            eq = point["zero_load_equilibrium"]
            if eq is None:
                band = point["dead_band_um"]
                typer.echo(f"{point['bearing']} cl {point['clearance_um']:g} µm: dead band "
                           f"{band[0]:.2f} µm < x < {band[1]:.2f} µm (no film on either side)")
                continue
            line = (f"{point['bearing']} cl {point['clearance_um']:g} µm, {point['speed_rpm']:g} rpm, "
                    f"{point['inlet_temperature_C']:g} °C: x0 = {eq['x_um']:.2f} µm, "
                    f"k = {eq['stiffness_N_m']:.4g} N/m, C = {eq['damping_N_s_m']:.4g} N·s/m")
            if "tilting_stiffness" in point:
                line += f", K_tilt = {point['tilting_stiffness']['total_Nm_rad']:.4g} N·m/rad"
            typer.echo(line)
        if out is not None:
            typer.echo(f"wrote {out}")
    return result


def register(app: typer.Typer) -> None:
    """Add the ``curves`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("curves")
    def curves_command(
        bearing: str = typer.Option("decamillo-2", "--bearing", help="Named pad set (both sides)"),
        reverse_bearing: Optional[str] = typer.Option(None, "--reverse-bearing",
                                                      help="Named pad set of the reverse side"),
        clearance_um: List[str] = typer.Option(["260"], "--clearance-um",
                                               help="Total axial float [µm]; repeat or comma list"),
        speed_rpm: List[str] = typer.Option(["14000"], "--speed-rpm", help="Speed [rpm]"),
        inlet_temperature_C: List[str] = typer.Option(["55"], "--inlet-C", help="Oil inlet temperature [°C]"),
        lubricant: str = typer.Option("ISO VG32", "--lubricant", help="Named lubricant."),
        isothermal: bool = typer.Option(False, "--isothermal", help="No energy equation"),
        positions: int = typer.Option(41, "--positions", help="Collar positions over the float"),
        workers: Optional[int] = typer.Option(None, "--workers", help="Processes (default: all cores)"),
        tilt_mode: str = typer.Option("free", "--tilt-mode",
                                      help="Damping with 'free' (massless) or 'frozen' pad tilt"),
        edge_fraction: float = typer.Option(0.03, "--edge-fraction",
                                            help="Smallest film of the table, as a fraction of cl"),
        tilting: bool = typer.Option(True, "--tilting/--no-tilting",
                                     help="Collar tilting stiffness at the zero-load equilibrium"),
        cache: bool = typer.Option(True, "--cache/--no-cache", help="Use the on-disk cache"),
        flow_l_min: Optional[float] = FLOW_OPTION,
        flow_split_direct: Optional[float] = FLOW_SPLIT_OPTION,
        lubrication: str = LUBRICATION_OPTION,
        inlet_layer: str = INLET_LAYER_OPTION,
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Per-side loads, net force F(x), squeeze damping C(x) vs collar position; zero-load
        equilibrium with its stiffness, damping and collar tilting stiffness."""
        def _run():
            typed_inlet = inlet_temperature_C
            if isinstance(typed_inlet, (list, tuple)):  # the option as typed: a comma list
                typed_inlet = ",".join(map(str, typed_inlet))
            with errors_as_typed({"inlet_temperature_K": ("--inlet-C", typed_inlet, "")}):
                return run_curves(
                    bearing, reverse_bearing, parse_float_list("clearance_um", clearance_um),
                    parse_float_list("speed_rpm", speed_rpm),
                    parse_float_list("inlet_temperature_C", inlet_temperature_C),
                    lubricant, isothermal, positions, workers, tilt_mode, edge_fraction, tilting,
                    cache, json_output, out, flow_l_min, flow_split_direct, lubrication,
                    inlet_layer)

        result = run_guarded(_run)
        conclude(result["warnings"], strict)
