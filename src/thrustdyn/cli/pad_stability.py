"""`thrustdyn pad-stability`: linear stability of the collar with every pad of both sides.

Mirrors thrustdyn.case.build_bearing + thrustdyn.models.pad_stability.pad_stability: the static
state of both sides' pads at a net thrust, the modes of the collar (rotor mass) and of every
pad (pitch, roll; and axial on a compliant pivot), each classified, with the least damped
mode and the verdict. --out writes pad_stability.nc (modes with units) and modes.png.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from thrustdyn.cli.common import (
    FLOW_OPTION, FLOW_SPLIT_OPTION, INLET_LAYER_OPTION, JSON_OPTION, LUBRICATION_OPTION, OUT_OPTION, STRICT_OPTION,
    check_flow_split, check_inlet_layer, check_lubrication, check_out, conclude, emit_json, errors_as_typed,
    operating_point_checks, parse_float_list, prepare_out, run_guarded, warnings_attrs,
)

PIVOTS = ("rigid", "linear", "hertz")


def pivot_spec(kind: str, stiffness_N_m: float | None, radius_mm: float | None) -> dict:
    """The pivot table of ``bearing.pivot.make_pivot`` from the CLI options.

    Parameters
    ----------
    kind : {"rigid", "linear", "hertz"}
    stiffness_N_m : float or None
        Per-pad stiffness of a linear pivot [N/m].
    radius_mm : float or None
        Sphere radius of a Hertz pivot [mm] (steel on steel, the model's default moduli).

    Returns
    -------
    dict

    Raises
    ------
    InputError
        Unknown kind, or the value the kind needs missing (or given to another kind).
    """
    from thrustdyn.errors import InputError

    if kind not in PIVOTS:
        raise InputError("--pivot", kind, f"must be one of {list(PIVOTS)}")
    if kind == "linear":
        if stiffness_N_m is None:
            raise InputError("--pivot-stiffness-N-m", None, "a linear pivot needs its stiffness")
        return {"kind": "linear", "pad_stiffness_N_m": stiffness_N_m}
    if stiffness_N_m is not None:
        raise InputError("--pivot-stiffness-N-m", stiffness_N_m, f"only for --pivot linear, not {kind}")
    if kind == "hertz":
        if radius_mm is None:
            raise InputError("--pivot-radius-mm", None, "a Hertz pivot needs its sphere radius")
        return {"kind": "hertz", "radius_mm": radius_mm}
    if radius_mm is not None:
        raise InputError("--pivot-radius-mm", radius_mm, f"only for --pivot hertz, not {kind}")
    return {"kind": "rigid"}


def _inertia(raw: str | None):
    from thrustdyn.errors import InputError

    if raw is None:
        return None
    values = parse_float_list("pad_inertia_kg_m2", raw)
    if len(values) > 2:
        raise InputError("pad_inertia_kg_m2", raw, "one value or 'pitch,roll' [kg·m²]")
    return values[0] if len(values) == 1 else tuple(values)


def _distinct(modes, rel: float = 1e-6):
    """Modes grouped by eigenvalue (the n ≥ 1 pad patterns repeat): (mode, multiplicity)."""
    groups: list[list] = []
    for m in modes:
        for g in groups:
            ref = g[0].eigenvalue
            if abs(m.eigenvalue - ref) <= rel * max(abs(ref), 1e-300) and m.kind == g[0].kind:
                g.append(m)
                break
        else:
            groups.append([m])
    return [(g[0], len(g)) for g in groups]


DEAD_BAND_POSITIONS = 9
"""Collar positions of the coarse curves that tell whether a directed supply leaves a dead
band (its edges are the ends of the sides' starved branches, table nodes), cached by the
bearing layer."""


def _faces_in_dead_band(bearing, flow_l_min, load_kN, error, solve):
    """The modes with the collar resting on each face of a directed supply's dead band.

    Where the (coarse, cached) bearing curves have a dead band, a side without a film has no
    pads in the model: a thrust towards a face is carried by that face alone (resting at the
    band edge while it is lighter than the face's load there), and at zero load the static
    state is the band, a set whose ends are the two faces; ``solve(face)`` gives the pad
    stability with the collar on that face. Without a band ``error`` is re-raised."""
    from thrustdyn.bearing import compute_curves

    curves = compute_curves(bearing, n_positions=DEAD_BAND_POSITIONS, workers=1)
    band = curves.dead_band_um
    if band is None:
        raise error
    faces = ("direct", "reverse") if load_kN == 0.0 else (
        ("direct",) if load_kN > 0.0 else ("reverse",))
    results = [solve(face, curves) for face in faces]
    where = ("the zero-load static state is a set: the collar floats in the dead band "
             f"{band[0]:.4g} µm < x < {band[1]:.4g} µm where neither side carries a film; "
             "'faces' gives the modes with the collar resting on each face (the dry side has "
             "no pads in the model), the top level those on the direct face"
             if load_kN == 0.0 else
             f"the {faces[0]} side carries the {abs(load_kN):g} kN alone: the other side is "
             f"dry (dead band {band[0]:.4g} µm < x < {band[1]:.4g} µm), so it has no pads in "
             "the model")
    return band, results, where


def run_pad_stability(bearing_name, reverse_name, clearance_um, speed_rpm, inlet_temperature_C,
                      load_kN, lubricant, isothermal, n_r, n_theta, rotor_mass_kg, pad_inertia_raw,
                      pad_thickness_mm, pad_mass_kg, pivot, pivot_stiffness_N_m,
                      pivot_radius_mm, pivot_damping_N_s_m, tilt_damping_N_m_s_rad,
                      thermal_perturbation, json_output, out, flow_l_min=None,
                      flow_split_direct=None, collar_tilt_inertia_kg_m2=None,
                      collar_tilt_stiffness_N_m_rad=None, collar_tilt_damping_N_m_s_rad=0.0,
                      lubrication="directed", fill_lag=False, inlet_layer="uniform-thickness"):
    """Build the bearing from the CLI's user units, solve its pad stability, write --out, and
    print the JSON or the text summary.

    Parameters
    ----------
    bearing_name, reverse_name : str, str or None
        Named pad sets of the direct and reverse sides (None: the direct one).
    clearance_um, speed_rpm, inlet_temperature_C, load_kN : float
        Axial float [µm], shaft speed [rpm], oil inlet temperature [°C], static load [kN].
    lubricant : str
        Named lubricant.
    isothermal : bool
        Freeze the viscosity at the inlet temperature (no energy equation).
    n_r, n_theta : int
        Pad grid.
    rotor_mass_kg : float
        Rotor mass on the collar [kg].
    pad_inertia_raw : str or None
        Pad inertia about the pivot [kg·m²]: one value, or "pitch,roll" (None: the parameter
        set's).
    pad_thickness_mm, pad_mass_kg : float or None
        Pad thickness [mm] (mass from the geometry, steel) or the pad mass [kg] directly.
    pivot : str
        'rigid', 'linear' or 'hertz'.
    pivot_stiffness_N_m, pivot_radius_mm : float or None
        Linear pivot stiffness per pad [N/m]; Hertz pivot sphere radius [mm].
    pivot_damping_N_s_m, tilt_damping_N_m_s_rad : float
        Axial pivot damping [N·s/m] and rotational pivot damping [N·m·s/rad].
    thermal_perturbation : bool
        Use the quasi-static THD stiffness instead of the frozen-temperature one.
    json_output : bool
        Print JSON on stdout instead of the text summary.
    out : pathlib.Path or None
        Folder for ``pad_stability.nc`` and ``modes.png``.
    flow_l_min : float or None
        Oil supply of the bearing [l/min] (both sides); None: flooded pads.
    flow_split_direct : float or None
        Share of the supply fed to the direct side, in (0, 1); None: 0.5.
    collar_tilt_inertia_kg_m2, collar_tilt_stiffness_N_m_rad : float or None
        The collar's diametral moment of inertia [kg·m²] and the rotor's tilt restraint at the
        collar [N·m/rad]: both given, the collar's two tilts are DOFs of the model; neither:
        the collar moves axially only.
    collar_tilt_damping_N_m_s_rad : float
        Viscous damping of the collar tilts [N·m·s/rad] (with the tilts).
    lubrication : {"directed", "flooded-housing"}
        How the supply reaches the pads (``thrustdyn.pad.supply``).
    fill_lag : bool
        Also the collar axial mode with each starved pad's fill lagged
        (``thrustdyn.models.pad_stability.collar_mode_with_fill_lag``: the film-fraction
        inlet's void, τ = 2(2π/N − φ_w)/Ω, or the uniform-thickness inlet's starved strip;
        rigid pivots, no collar tilt): the JSON key ``fill_lag`` (null without it).
    inlet_layer : {"uniform-thickness", "film-fraction"}
        The inlet layer of a directed supply (``thrustdyn.pad.supply``).

    Returns
    -------
    dict
        The JSON summary (modes, least_damped, stable, operating point, inputs, files,
        ``warnings``: the design checks of both sides' pad solutions).

    Raises
    ------
    InputError
        Naming the option and its value.
    """
    from thrustdyn.bearing.pivot import make_pivot
    from thrustdyn.case import build_bearing
    from thrustdyn.errors import FilmClosureError, InputError
    from thrustdyn.models.pad_stability import pad_stability
    from thrustdyn.pad import PadSolverOptions
    from thrustdyn.units import kn_to_n, m_to_um, mm_to_m, n_to_kn

    import math

    check_out(out)  # before the analysis: a bad folder is refused before any work
    if not math.isfinite(load_kN):
        raise InputError("--load-kN", load_kN, "must be finite")
    check_flow_split(flow_l_min, flow_split_direct)
    check_lubrication(lubrication)
    check_inlet_layer(inlet_layer)
    model = make_pivot(pivot_spec(pivot, pivot_stiffness_N_m, pivot_radius_mm))
    if pivot != "rigid" and pad_mass_kg is None and pad_thickness_mm is None:
        raise InputError("--pad-thickness-mm", None, f"a {pivot} pivot gives the pads an axial "
                         "DOF: give --pad-thickness-mm or --pad-mass-kg")
    tilt = None
    if (collar_tilt_inertia_kg_m2 is None) != (collar_tilt_stiffness_N_m_rad is None):
        given, missing = (("--collar-tilt-inertia-kg-m2", "--collar-tilt-stiffness-N-m-rad")
                          if collar_tilt_stiffness_N_m_rad is None else
                          ("--collar-tilt-stiffness-N-m-rad", "--collar-tilt-inertia-kg-m2"))
        raise InputError(missing, None, f"the collar tilts need both {given} and {missing}")
    if collar_tilt_inertia_kg_m2 is not None:
        from thrustdyn.models.pad_stability import CollarTilt

        tilt = CollarTilt(inertia_kg_m2=collar_tilt_inertia_kg_m2,
                          stiffness_N_m_rad=collar_tilt_stiffness_N_m_rad,
                          damping_N_m_s_rad=collar_tilt_damping_N_m_s_rad)
    if fill_lag and (tilt is not None or pivot != "rigid"):
        raise InputError("--fill-lag", True, "the fill lag is evaluated on rigid pivots "
                         "without the collar tilts (--pivot rigid, no --collar-tilt-*)")
    options = PadSolverOptions(n_r=n_r, n_theta=n_theta, thermal=not isothermal)
    bearing = build_bearing(bearing_name, clearance_um=clearance_um, speed_rpm=speed_rpm,
                            inlet_temperature_C=inlet_temperature_C, lubricant=lubricant,
                            reverse=reverse_name, pad_options=options, flow_l_min=flow_l_min,
                            flow_split_direct=0.5 if flow_split_direct is None else flow_split_direct,
                            lubrication=lubrication, inlet_layer=inlet_layer)
    def solve(face=None, curves=None):
        return pad_stability(
            bearing, rotor_mass_kg=rotor_mass_kg, load_N=kn_to_n(load_kN),
            pad_inertia_kg_m2=_inertia(pad_inertia_raw), pad_mass_kg=pad_mass_kg,
            pad_thickness_m=None if pad_thickness_mm is None else mm_to_m(pad_thickness_mm),
            pivot=model, pivot_damping_N_s_m=pivot_damping_N_s_m,
            tilt_damping_N_m_s_rad=tilt_damping_N_m_s_rad,
            thermal_perturbation=thermal_perturbation, collar_tilt=tilt, face=face,
            initial=curves)

    band, faces, band_warning = None, None, None
    try:
        result = solve()
    except FilmClosureError as error:
        if flow_l_min is None or lubrication != "directed":
            raise
        band, faces, band_warning = _faces_in_dead_band(bearing, flow_l_min, load_kN, error,
                                                        solve)
        result = faces[0]
    def checks(res):
        return operating_point_checks(bearing, res.operating_point,
                                      f"{bearing_name} at {load_kN:g} kN")

    def lagged(res):
        if not fill_lag:
            return None
        from thrustdyn.models.pad_stability import collar_mode_with_fill_lag

        return collar_mode_with_fill_lag(res, bearing).to_dict()

    summary = result.to_dict()
    summary["fill_lag"] = lagged(result)
    summary["warnings"] = checks(result)
    summary["dead_band_um"] = band
    summary["faces"] = None
    if faces is not None:
        summary["faces"] = []
        for res in faces:
            side = res.operating_point.sides[0]
            summary["faces"].append({
                "face": side.side, "position_um": m_to_um(res.operating_point.x_m),
                "film_um": m_to_um(side.film_m),
                "face_load_kN": n_to_kn(side.pad_load_N * side.n_pads), **res.to_dict(),
                "fill_lag": summary["fill_lag"] if res is result else lagged(res)})
        summary["stable"] = all(res.stable for res in faces)
        for res in faces[1:]:
            summary["warnings"] += [w for w in checks(res) if w not in summary["warnings"]]
        summary["warnings"].append(band_warning)
    summary["inputs"] = {
        "bearing": bearing_name, "reverse_bearing": reverse_name or bearing_name,
        "clearance_um": clearance_um, "speed_rpm": speed_rpm,
        "inlet_temperature_C": inlet_temperature_C,
        "load_kN": load_kN, "lubricant": lubricant, "thermal": not isothermal,
        "grid": [n_r, n_theta], "rotor_mass_kg": rotor_mass_kg,
        "pad_inertia_kg_m2": result.inputs["pad_inertia_kg_m2"],
        "pad_mass_kg": result.inputs["pad_mass_kg"], "pivot": model.model_dump(),
        "pivot_damping_N_s_m": pivot_damping_N_s_m,
        "tilt_damping_N_m_s_rad": tilt_damping_N_m_s_rad,
        "thermal_perturbation": thermal_perturbation, "flow_l_min": flow_l_min,
        "flow_split_direct": None if flow_l_min is None else (
            0.5 if flow_split_direct is None else flow_split_direct),
        "collar_tilt_inertia_kg_m2": collar_tilt_inertia_kg_m2,
        "collar_tilt_stiffness_N_m_rad": collar_tilt_stiffness_N_m_rad,
        "collar_tilt_damping_N_m_s_rad": None if tilt is None else collar_tilt_damping_N_m_s_rad,
        "fill_lag": bool(fill_lag),
        "inlet_layer": (bearing.oil_supply.inlet_layer if flow_l_min is not None
                        and lubrication == "directed" else None)}
    if out is not None:
        from thrustdyn.plots.save import save_figure

        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.pad_stability import plot_modes

        folder = prepare_out(out)
        ds = result.to_dataset()
        ds.attrs.update(bearing=bearing_name, clearance_um=clearance_um, speed_rpm=speed_rpm,
                        inlet_temperature_C=inlet_temperature_C, load_kN=load_kN, pivot=model.kind,
                        **({} if flow_l_min is None else {"flow_l_min": flow_l_min}),
                        **({} if band is None else {"dead_band_um": band}),
                        **warnings_attrs(summary["warnings"]))
        files = [save_dataset(ds, folder / "pad_stability.nc")]
        fig = plot_modes(result, f"{bearing_name}, cl {clearance_um:g} µm, {speed_rpm:g} rpm, "
                                 f"{inlet_temperature_C:g} °C, {load_kN:g} kN, "
                                 f"m = {rotor_mass_kg:g} kg")
        save_figure(fig, folder / "modes.png", dpi=120)
        files.append(folder / "modes.png")
        summary["files"] = [str(f) for f in files]
    if json_output:
        emit_json(summary)
        return summary
    typer.echo(f"{bearing_name}, cl {clearance_um:g} µm, {speed_rpm:g} rpm, "
               f"inlet {inlet_temperature_C:g} °C, "
               f"load {load_kN:g} kN, rotor {rotor_mass_kg:g} kg, {model.kind} pivot: "
               f"{'STABLE' if summary['stable'] else 'UNSTABLE'}")
    if band is not None:
        typer.echo(f"dead band {band[0]:.4g} µm < x < {band[1]:.4g} µm (no film on either side)")
    for k, res in enumerate(faces or [result]):
        _echo_result(res, faces is not None)
        lag = (summary["faces"][k] if faces else summary)["fill_lag"]
        if lag is not None:
            from thrustdyn.units import s_to_ms

            states = lag.get("fill_states", {})
            taus = ", ".join(f"{side} {s_to_ms(tau):.3g} ms"
                             + (f" (slowest of {states[side]} strip nodes)"
                                if states.get(side, 1) > 1 else "")
                             for side, tau in lag["time_constants_s"].items()) or "no starved side"
            typer.echo(f"collar axial mode with the fill lagged (τ: {taus}): zeta "
                       f"{lag['damping_ratio_quasi_static']:.4g} -> {lag['damping_ratio_lagged']:.4g}, "
                       f"damped frequency {lag['damped_frequency_quasi_static_Hz']:.2f} -> "
                       f"{lag['damped_frequency_lagged_Hz']:.2f} Hz")
    for f in summary.get("files", []):
        typer.echo(f"wrote {f}")
    return summary


def _echo_result(result, on_face: bool) -> None:
    """Text summary of one operating point's modes (films, least damped, the mode table)."""
    from thrustdyn.units import m_to_um, n_to_kn

    op = result.operating_point
    ld = result.least_damped
    films = ", ".join(f"{s.side} {m_to_um(s.film_m):.2f} µm "
                      f"({n_to_kn(s.pad_load_N * s.n_pads):.4g} kN)" for s in op.sides)
    if on_face:
        typer.echo(f"collar resting on the {op.sides[0].side} face (x = {m_to_um(op.x_m):.2f} "
                   f"µm, the {op.dry_side} side dry): "
                   f"{'STABLE' if result.stable else 'UNSTABLE'}")
    typer.echo(f"films: {films}" + (f", {op.dry_side} dry" if op.dry_side else ""))
    typer.echo(f"least damped: {ld.kind} ({ld.side}, {ld.pattern}) natural frequency "
               f"{ld.natural_frequency_Hz:.2f} Hz, damped frequency {ld.damped_frequency_Hz:.2f} "
               f"Hz, zeta = {ld.damping_ratio:.4g}, growth rate {ld.growth_rate_1_s:.4g} 1/s")
    typer.echo("modes (f_n = |λ|/2π natural, f_d = Im λ/2π damped frequency; count: modes "
               "sharing the eigenvalue, the pad patterns of a wave number):")
    typer.echo(f"{'f_n [Hz]':>10} {'f_d [Hz]':>10} {'zeta':>9} {'count':>5}  kind            "
               "side     pattern")
    for m, count in _distinct(result.modes):
        typer.echo(f"{m.natural_frequency_Hz:10.2f} {m.damped_frequency_Hz:10.2f} "
                   f"{m.damping_ratio:9.4f} {count:5d}  {m.kind:15s} {m.side:8s} {m.pattern}")
    if result.non_oscillating:
        rates = ", ".join(f"{r.decay_rate_1_s:.4g}" for r in result.non_oscillating[:6])
        more = len(result.non_oscillating) - 6
        typer.echo(f"non-oscillating roots (not modes): {len(result.non_oscillating)}, decay "
                   f"rates −λ [1/s] {rates}{f' ... (+{more})' if more > 0 else ''}")


def register(app: typer.Typer) -> None:
    """Add the ``pad-stability`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("pad-stability")
    def pad_stability_command(
        bearing: str = typer.Option("decamillo-2", "--bearing", help="Named pad set (both sides)."),
        reverse_bearing: Optional[str] = typer.Option(None, "--reverse-bearing",
                                                      help="Named pad set of the reverse side."),
        clearance_um: float = typer.Option(600.0, "--clearance-um", help="Total axial float [µm]."),
        speed_rpm: float = typer.Option(14000.0, "--speed-rpm", help="Shaft speed [rpm]."),
        inlet_temperature_C: float = typer.Option(55.0, "--inlet-C", help="Oil inlet temperature [°C]."),
        load_kN: float = typer.Option(0.0, "--load-kN",
                                      help="Net static thrust [kN] (> 0 carried by the direct side)."),
        lubricant: str = typer.Option("ISO VG32", "--lubricant", help="Named lubricant."),
        isothermal: bool = typer.Option(False, "--isothermal", help="No energy equation."),
        n_r: int = typer.Option(21, "--n-r", help="Pad grid nodes in r."),
        n_theta: int = typer.Option(31, "--n-theta", help="Pad grid nodes in θ."),
        rotor_mass_kg: float = typer.Option(213.0, "--rotor-mass-kg",
                                            help="Axial rotor mass at the collar [kg] (the rig: 213)."),
        pad_inertia: Optional[str] = typer.Option(
            None, "--pad-inertia-kg-m2",
            help="Pad pitch (and roll) inertia about the pivot [kg·m²], 'J' or 'Jp,Jr' "
                 "(default: the parameter set's J_pad)."),
        pad_thickness_mm: Optional[float] = typer.Option(
            None, "--pad-thickness-mm",
            help="Pad thickness [mm]: mass = steel density × pad area × thickness (compliant pivots)."),
        pad_mass_kg: Optional[float] = typer.Option(None, "--pad-mass-kg",
                                                    help="Pad mass [kg] (compliant pivots)."),
        pivot: str = typer.Option("rigid", "--pivot", help="Pivot model: rigid, linear or hertz."),
        pivot_stiffness_N_m: Optional[float] = typer.Option(
            None, "--pivot-stiffness-N-m", help="Per-pad stiffness of a linear pivot [N/m]."),
        pivot_radius_mm: Optional[float] = typer.Option(
            None, "--pivot-radius-mm", help="Sphere radius of a Hertz pivot [mm] (steel on steel)."),
        pivot_damping_N_s_m: float = typer.Option(
            0.0, "--pivot-damping-N-s-m", help="Viscous pivot damping in translation [N·s/m]."),
        tilt_damping_N_m_s_rad: float = typer.Option(
            0.0, "--tilt-damping-N-m-s-rad",
            help="Viscous pivot damping in rotation [N·m·s/rad] (a linearised pivot friction)."),
        thermal_perturbation: bool = typer.Option(
            False, "--thermal-perturbation",
            help="Quasi-static THD film stiffness instead of frozen temperature (the other bound)."),
        flow_l_min: Optional[float] = FLOW_OPTION,
        flow_split_direct: Optional[float] = FLOW_SPLIT_OPTION,
        lubrication: str = LUBRICATION_OPTION,
        inlet_layer: str = INLET_LAYER_OPTION,
        collar_tilt_inertia_kg_m2: Optional[float] = typer.Option(
            None, "--collar-tilt-inertia-kg-m2",
            help="Diametral moment of inertia of the collar [kg·m²]: with "
                 "--collar-tilt-stiffness-N-m-rad, the collar's two tilts join the model."),
        collar_tilt_stiffness_N_m_rad: Optional[float] = typer.Option(
            None, "--collar-tilt-stiffness-N-m-rad",
            help="The rotor's tilt restraint at the collar [N·m/rad] (with the inertia)."),
        collar_tilt_damping_N_m_s_rad: float = typer.Option(
            0.0, "--collar-tilt-damping-N-m-s-rad",
            help="Viscous damping of the collar tilts [N·m·s/rad]."),
        fill_lag: bool = typer.Option(
            False, "--fill-lag",
            help="Also the collar axial mode with each starved pad's fill lagged (the "
                 "film-fraction inlet's void, τ = 2(2π/N − φ_w)/Ω, or the uniform-thickness "
                 "inlet's starved strip; rigid pivots, no collar tilts): JSON key fill_lag."),
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Modes of the collar with every pad of both sides (eigenvalues, damping ratios, kinds),
        the least damped mode and whether the operating point is stable. Example:
        thrustdyn pad-stability --bearing decamillo-2 --clearance-um 600 --speed-rpm 14000
        --inlet-C 55 --load-kN 0 --json."""
        typed = {"inlet_temperature_K": ("--inlet-C", inlet_temperature_C, ""),
                 "speed_rad_s": ("--speed-rpm", speed_rpm, ""),
                 "h_min_m": ("--load-kN", load_kN, "at the static equilibrium")}

        def typed_run(*args, **kwargs):
            with errors_as_typed(typed):
                return run_pad_stability(*args, **kwargs)

        result = run_guarded(typed_run, bearing, reverse_bearing, clearance_um, speed_rpm,
                    inlet_temperature_C, load_kN, lubricant, isothermal, n_r, n_theta, rotor_mass_kg,
                    pad_inertia, pad_thickness_mm, pad_mass_kg, pivot, pivot_stiffness_N_m,
                    pivot_radius_mm, pivot_damping_N_s_m, tilt_damping_N_m_s_rad,
                    thermal_perturbation, json_output, out, flow_l_min=flow_l_min,
                    flow_split_direct=flow_split_direct,
                    collar_tilt_inertia_kg_m2=collar_tilt_inertia_kg_m2,
                    collar_tilt_stiffness_N_m_rad=collar_tilt_stiffness_N_m_rad,
                    collar_tilt_damping_N_m_s_rad=collar_tilt_damping_N_m_s_rad,
                    lubrication=lubrication, fill_lag=fill_lag, inlet_layer=inlet_layer)
        conclude(result["warnings"], strict)
