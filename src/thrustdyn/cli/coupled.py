"""`thrustdyn coupled`: modes, Campbell diagram, probe receptances and nonlinear responses of the
coupled axial–lateral rotor of a case (thrustdyn.studies.coupled).

Mirrors ``coupled_analysis(case_coupled_rotor(case, case_bearing_laws(case), ...), options)``. The
axial supports are the case's [chain] table, the one-mass model's (bearings on ground, #1 on the
rigid loader), or the rig chain preset with ``--rig-chain``, as in ``thrustdyn modes``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from thrustdyn.cli.common import (JSON_OPTION, OUT_OPTION, STRICT_OPTION, conclude, emit_json,
                                  check_out, prepare_out, run_guarded)
from thrustdyn.errors import InputError
from thrustdyn.units import (deg_to_rad, kn_to_n, m_to_mm, m_to_um, mm_to_m, mrad_to_rad,
                             rad_to_deg, rad_to_mrad)


def run_coupled(case_name: str, load_kN: float | None, misalignment_mrad: float,
                probe_radius_mm: float, probe_angle_deg: float, collar: int | None,
                speed_rpm: float | None, rig_chain: bool, nonlinear: bool, json_output: bool,
                out: Path | None, positions: int = 41, workers: int | None = None) -> dict:
    """The coupled axial–lateral analysis of a case from the CLI's user units: modes, probe,
    receptances and (unless linear only) the nonlinear responses; writes --out, prints JSON
    or the text summary.

    Parameters
    ----------
    case_name : str
        Case file or built-in case.
    load_kN : float or None
        Static load [kN] (None: the case's).
    misalignment_mrad : float
        Static collar misalignment [mrad] (both collars).
    probe_radius_mm, probe_angle_deg : float
        Axial probe position on the collar face: radius [mm] and angle [°].
    collar : int or None
        Collar the probe faces (1 or 2; None: the default of the analysis).
    speed_rpm : float or None
        Shaft speed [rpm] (None: the case's).
    rig_chain : bool
        Put the films on the rig's axial chain (housings, loader, support).
    nonlinear : bool
        Also the nonlinear responses (harmonic balance, stability, probe spectrum).
    json_output : bool
        Print JSON on stdout instead of the text summary.
    out : Path or None
        Folder for the NetCDF files and figures.
    positions : int
        Collar positions of the bearing curves.
    workers : int or None
        Processes for the pad solves.

    Returns
    -------
    dict
        The JSON summary: ``modes`` of the band (natural_frequency_Hz, damped_frequency_Hz,
        damping_ratio, kind, axial_probe_participation, ...), ``non_oscillating`` (real roots:
        decay_rate_1_s, kind), the probe, the nonlinear peaks and spectrum lines, the
        design-check ``warnings`` of every bearing at the static equilibrium.
    """
    from thrustdyn.case import case_bearing_laws, collar_design_checks, load_case
    from thrustdyn.cli.common import progress_enabled
    from thrustdyn.studies.chain_stiffness import case_chain_spec
    from thrustdyn.studies.coupled import CoupledOptions, case_coupled_rotor, coupled_analysis

    check_out(out)  # before the analysis: a bad folder is refused before any work
    for name, value in (("--misalignment-mrad", misalignment_mrad),
                        ("--probe-radius-mm", probe_radius_mm),
                        ("--probe-angle-deg", probe_angle_deg)):
        if not math.isfinite(value):
            raise InputError(name, value, "must be finite")
    case = load_case(case_name)
    if speed_rpm is not None:
        if not (math.isfinite(speed_rpm) and speed_rpm > 0):
            raise InputError("--speed-rpm", speed_rpm, "must be finite and > 0")
        case = case.with_fields({"operating.speed_rpm": float(speed_rpm)},
                                f"{case.name} at {speed_rpm:g} rpm")
    n_collars = len(case.bearings)
    if collar is not None and not 1 <= collar <= n_collars:
        raise InputError("--collar", collar, f"must be a collar number in 1..{n_collars}")
    spec = case_chain_spec(case, rig_chain)
    curves = case_bearing_laws(case, n_positions=positions, workers=workers,
                               progress=progress_enabled(json_output))
    load = None if load_kN is None else kn_to_n(load_kN)
    system = case_coupled_rotor(case, curves, misalignment_rad=mrad_to_rad(misalignment_mrad),
                                chain_spec=spec, static_load_N=load)
    options = CoupledOptions(
        probe_radius_m=mm_to_m(probe_radius_mm), probe_angle_rad=deg_to_rad(probe_angle_deg),
        probe_collar=-1 if collar is None else collar - 1,
        misalignment_rad=mrad_to_rad(misalignment_mrad), axial_force_N=case.excitation.amplitude_N,
        nonlinear=nonlinear)
    analysis = coupled_analysis(system, options)
    result = {"case": case.name,
              "chain": "one-mass supports" if spec is None else (spec.preset or "explicit"),
              "static_load_N": float(kn_to_n(case.operating.static_load_kN) if load is None
                                     else load),
              "dead_band_um": None, "faces": None,
              **analysis.summary(),
              "warnings": collar_design_checks(system, curves, system.equilibrium_state)}
    band = analysis.dead_band
    if band is not None:
        result["warnings"].append(
            "the zero-load static state is a set: the collars float in the dead bands "
            + ", ".join(f"{k} {a:.4g} µm < x < {b:.4g} µm" for k, (a, b) in band.bands_um.items())
            + " where no film carries (the modes at the solved point have no axial film "
            + ("stiffness; 'faces' gives the modes with the collar resting on each face)"
               if band.faces else
               "stiffness; the free motion there is not one DOF: no faces computed)"))
    out = prepare_out(out)
    if out is not None:
        result["files"] = _write(analysis, out, result["warnings"])
    if json_output:
        emit_json(result)
    else:
        _echo(result, analysis)
    return result


def _write(analysis, out: Path, found: list[str]) -> list[str]:
    from thrustdyn.netcdf import save_dataset, warnings_attrs
    from thrustdyn.plots.coupled import (
        plot_coupled_campbell, plot_coupled_mode_shapes, plot_nonlinear_probe,
        plot_probe_receptances, plot_probe_spectrum,
    )
    from thrustdyn.plots.save import save_figure

    files = []
    for stem, ds in analysis.datasets().items():
        save_dataset(ds.assign_attrs(**warnings_attrs(found)), out / f"{stem}.nc")
        files.append(str(out / f"{stem}.nc"))
    figures = {"coupled_campbell.png": plot_coupled_campbell(analysis.campbell,
                                                             band_Hz=(0.0, 600.0)),
               "probe_receptance.png": plot_probe_receptances(analysis.receptances,
                                                              analysis.probe.collar)}
    idx = analysis.modes.select(*analysis.options.band_Hz)[:4]
    if idx:
        figures["coupled_mode_shapes.png"] = plot_coupled_mode_shapes(
            analysis.modes, analysis.system, idx, "Coupled modes in the band (collar tilt in red)")
    if analysis.nonlinear:
        figures["nonlinear_probe.png"] = plot_nonlinear_probe(analysis.nonlinear)
    if analysis.spectrum is not None:
        figures["probe_spectrum.png"] = plot_probe_spectrum(analysis.spectrum)
    for name, fig in figures.items():
        save_figure(fig, out / name, dpi=120)
        files.append(str(out / name))
    return files


def _echo(result: dict, analysis) -> None:
    lo, hi = analysis.options.band_Hz
    p = result["probe"]
    typer.echo(f"{result['case']}: coupled rotor, {result['dof']} DOF ({result['chain']}), "
               f"{result['speed_rpm']:g} rpm, static load {result['static_load_N']:.0f} N, "
               f"misalignment {rad_to_mrad(result['misalignment_rad']):g} mrad")
    typer.echo(f"  probe on collar {p['collar'] + 1} at r = {m_to_mm(p['radius_m']):g} mm, "
               f"φ = {rad_to_deg(p['angle_rad']):g}°")
    typer.echo(f"  modes with a damped frequency in {lo:g}-{hi:g} Hz "
               "(f_n = |λ|/2π natural, f_d = Im λ/2π damped):")
    typer.echo(f"  {'f_n [Hz]':>9} {'f_d [Hz]':>9} {'zeta':>7} {'probe part.':>11}  kind")
    for m in result["modes"]:
        typer.echo(f"  {m['natural_frequency_Hz']:>9.2f} {m['damped_frequency_Hz']:>9.2f} "
                   f"{m['damping_ratio']:>7.4f} {m['axial_probe_participation']:>11.3f}  "
                   f"{m['kind']}")
    for face in result.get("faces") or []:
        typer.echo(f"  collar resting on the {face['face']} face of {face['bearing']} "
                   f"(x = {face['position_um']:.2f} µm):")
        for m in face["modes"]:
            typer.echo(f"  {m['natural_frequency_Hz']:>9.2f} {m['damped_frequency_Hz']:>9.2f} "
                       f"{m['damping_ratio']:>7.4f} {m['axial_probe_participation']:>11.3f}  "
                       f"{m['kind']}")
    roots = result.get("non_oscillating", [])
    if roots:
        rates = ", ".join(f"{r['decay_rate_1_s']:.4g} ({r['kind']})" for r in roots)
        typer.echo(f"  non-oscillating roots (not modes), decay rate −λ [1/s]: {rates}")
    from thrustdyn.solvers.noise_floor import reported_text

    def um(v):
        return reported_text(v, lambda x: f"{m_to_um(x):.3g} µm")

    for name, r in result.get("nonlinear", {}).items():
        h = r["probe_harmonics_at_peak_m"]
        typer.echo(f"  nonlinear, {name}: {r['points']} points ({r['stability_method']}), "
                   f"{r['unstable_points']} unstable; probe peak at "
                   f"{r['probe_peak_frequency_Hz']:.1f} Hz: 1ω {um(h[1])}, 2ω {um(h[2])}")
    s = result.get("probe_spectrum")
    if s:
        lines = ", ".join(f"{k} {um(v)}" for k, v in s["amplitude_at_m"].items())
        typer.echo(f"  probe spectrum (time integration at {s['excitation_frequency_Hz']:.1f} "
                   f"Hz): {lines}")
    for f in result.get("files", []):
        typer.echo(f"  wrote {f}")


def register(app: typer.Typer) -> None:
    """Add the ``coupled`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("coupled")
    def coupled(
        case: str = typer.Option("decamillo-rig", "--case", help="Case file or built-in case."),
        load_kN: Optional[float] = typer.Option(None, "--load-kN",
                                                help="Static load [kN] (default: the case's)."),
        misalignment_mrad: float = typer.Option(
            0.0, "--misalignment-mrad",
            help="Static tilt of every bearing's pads against its collar [mrad]."),
        probe_radius_mm: float = typer.Option(
            120.0, "--probe-radius-mm", help="Radius of the axial probe on the collar face [mm]."),
        probe_angle_deg: float = typer.Option(
            0.0, "--probe-angle-deg", help="Angle of the probe from the x axis towards y [deg]."),
        collar: Optional[int] = typer.Option(
            None, "--collar", help="Collar the probe faces: 1 or 2 (default: the last)."),
        speed_rpm: Optional[float] = typer.Option(
            None, "--speed-rpm", help="Shaft speed [rpm] (default: the case's)."),
        rig_chain: bool = typer.Option(
            False, "--rig-chain", "--chain",
            help="Without a [chain] table, use the rig chain preset (assumed housing masses, "
                 "loader and support stiffness) instead of the one-mass supports."),
        linear_only: bool = typer.Option(
            False, "--linear-only", help="Skip the nonlinear responses and the time integration."),
        positions: int = typer.Option(41, "--positions",
                                      help="Collar positions of the bearing curves."),
        workers: Optional[int] = typer.Option(None, "--workers",
                                              help="Processes for the bearing curves."),
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Coupled axial–lateral modes (kind, axial probe participation), Campbell diagram,
        probe receptances, nonlinear responses and probe spectrum."""
        result = run_guarded(run_coupled, case, load_kN, misalignment_mrad, probe_radius_mm,
                             probe_angle_deg, collar, speed_rpm, rig_chain, not linear_only,
                             json_output, out, positions, workers)
        conclude(result["warnings"], strict)
