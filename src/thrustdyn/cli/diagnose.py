"""`thrustdyn diagnose`: which mechanism puts a measured axial line at F on the probe, at one
operating point (thrustdyn.studies.ssv: every mechanism at the point, ranked by
thrustdyn.studies.ssv.diagnosis.rank_mechanisms)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from thrustdyn.cli.common import (
    CASE_INLET_LAYER_OPTION, CASE_LUBRICATION_OPTION, FLOW_OPTION, JSON_OPTION, OUT_OPTION, STRICT_OPTION, check_out,
    conclude, emit_json, prepare_out, run_guarded, warnings_attrs,
)


def point_case(case_name: str, load_kN: float | None, flow_l_min: float | None,
               speed_rpm: float | None, lubrication: str | None,
               inlet_layer: str | None = None):
    """The case at the command's operating point (options named in errors).

    Parameters
    ----------
    case_name : str
        Case file or built-in case.
    load_kN, flow_l_min, speed_rpm : float or None
        Static load [kN], oil supply per bearing [l/min], speed [rpm] (None: the case's).
    lubrication : str or None
        Supply arrangement (None: the case's).
    inlet_layer : str or None
        Inlet layer of a directed supply (None: the case's).

    Returns
    -------
    Case
    """
    from thrustdyn.case import case_with_flow, load_case
    from thrustdyn.cli.common import case_with_options

    case = case_with_flow(load_case(case_name), flow_l_min, None, lubrication, inlet_layer)
    return case_with_options(case, {"--load-kN": ("operating.static_load_kN", load_kN),
                                    "--speed-rpm": ("operating.speed_rpm", speed_rpm)})


def run_diagnose(case_name: str, line_Hz: float, load_kN: float, flow_l_min: float | None,
                 amplitude_um: float | None, speed_rpm: float | None, lubrication: str | None,
                 workers: int | None, json_output: bool, positions: int = 41,
                 out: Path | None = None, inlet_layer: str | None = None) -> dict:
    """Rank the mechanisms that could put a line at F on the axial probe at one point.

    Ranking (thrustdyn.studies.ssv.diagnosis): the distance from F to each present
    mechanism's line (or band) relative to that mechanism's own frequency uncertainty
    (floored at 1 % of F), in whole uncertainties; within those, the amplitude mismatch
    |ln(A_pred/A)| when --amplitude-um is given.

    Parameters
    ----------
    case_name : str
        Case file or built-in case.
    line_Hz : float
        Frequency of the measured line F [Hz] (> 0).
    load_kN : float
        Static load [kN].
    flow_l_min, speed_rpm : float or None
        Oil supply per bearing [l/min], speed [rpm] (None: the case's).
    amplitude_um : float or None
        Measured zero-to-peak amplitude [µm] (> 0).
    lubrication : str or None
        Supply arrangement (None: the case's).
    inlet_layer : str or None
        Inlet layer of a directed supply (None: the case's).
    workers : int or None
        Processes of the bearing curves.
    json_output : bool
        Print JSON.
    positions : int
        Collar positions of the bearing curves.
    out : Path or None
        Folder for ``diagnosis.nc`` (the ranked mechanisms, dimension ``mechanism`` best
        first) and ``diagnosis.png`` (their lines against the measured one).

    Returns
    -------
    dict
        ``mechanisms`` (ranked present mechanisms, best first: name, frequency_Hz,
        distance_Hz, amplitude_um, evidence, discriminating_test, distance_percent,
        normalised_distance, uncertainty_Hz, band_Hz, amplitude_ratio, gains, hysteresis,
        hysteresis_parameter, details, reason), ``absent`` (name, reason), ``point``,
        ``line_Hz``, ``amplitude_um``, ``units``, ``warnings`` (and ``files`` with --out).
    """
    from thrustdyn.case import case_bearing_laws
    from thrustdyn.cli.common import progress_enabled
    from thrustdyn.errors import InputError
    from thrustdyn.studies.ssv.diagnosis import rank_mechanisms
    from thrustdyn.studies.ssv.point import SsvOptions, case_point_mechanisms, point_design_checks

    if not (math.isfinite(line_Hz) and line_Hz > 0):
        raise InputError("--line-Hz", line_Hz, "must be a finite frequency > 0")
    if amplitude_um is not None and not (math.isfinite(amplitude_um) and amplitude_um > 0):
        raise InputError("--amplitude-um", amplitude_um, "must be a finite amplitude > 0")
    check_out(out)  # before the analysis: a bad folder is refused before any work
    case = point_case(case_name, load_kN, flow_l_min, speed_rpm, lubrication, inlet_layer)
    options = SsvOptions(n_positions=positions)
    laws = case_bearing_laws(case, n_positions=options.n_positions, workers=workers,
                             progress=progress_enabled(json_output))
    mechanisms = case_point_mechanisms(case, laws, options)
    ranked, missing = rank_mechanisms(mechanisms, line_Hz, amplitude_um)
    result = {
        "mechanisms": [r.to_dict() for r in ranked],
        "absent": [{"name": m.name, "reason": m.reason} for m in missing],
        "line_Hz": line_Hz, "amplitude_um": amplitude_um,
        "point": {"case": case.name, "load_kN": case.operating.static_load_kN,
                  "speed_rpm": case.operating.speed_rpm,
                  "flow_l_min": [getattr(b, "flow_l_min", None) for b in case.bearings],
                  "lubrication": [getattr(b, "lubrication", None) for b in case.bearings],
                  "inlet_layer": [getattr(b, "inlet_layer", None) for b in case.bearings]},
        "units": {"frequency_Hz": "Hz", "distance_Hz": "Hz", "distance_percent": "%",
                  "amplitude_um": "µm (zero-to-peak at the axial probe)",
                  "uncertainty_Hz": "Hz", "band_Hz": "Hz",
                  "probe_per_axial_force_um_N": "µm/N", "probe_per_lateral_force_um_N": "µm/N",
                  "probe_per_unbalance_um_kg_m": "µm/(kg m)"},
        "warnings": point_design_checks(case, laws),
    }
    out = prepare_out(out)
    if out is not None:
        result["files"] = _write_diagnosis(out, result, case.name)
    if json_output:
        emit_json(result)
        return result
    point = result["point"]
    typer.echo(f"{case.name} at {point['load_kN']:g} kN, {point['speed_rpm']:g} rpm: "
               f"a line at {line_Hz:g} Hz"
               + (f", {amplitude_um:g} µm" if amplitude_um is not None else ""))
    if not ranked:
        typer.echo("no mechanism of the models puts a line on the axial probe at this point")
    for i, r in enumerate(ranked, 1):
        m = r.mechanism
        where = (f"band {m.band_Hz[0]:.1f}-{m.band_Hz[1]:.1f} Hz" if m.band_Hz is not None
                 else f"{m.frequency_Hz:.1f} Hz ± {m.uncertainty_Hz:.1f}")
        amp = (f"{m.amplitude_um:.3g} µm" if m.amplitude_um is not None
               else "amplitude not predicted")
        typer.echo(f"{i}. {m.name}: {where}, {r.distance_Hz:.1f} Hz away "
                   f"({r.distance_percent:.1f} %, {r.normalised_distance:.2f} uncertainties), "
                   f"{amp}")
        for k, v in m.gains.items():
            typer.echo(f"     {k} = {v:.4g}")
        typer.echo(f"     tell it apart: {m.discriminating_test}")
        typer.echo(f"     leans on: {'; '.join(m.evidence)}")
    for m in missing:
        typer.echo(f"absent: {m.name}: {m.reason}")
    return result


def _write_diagnosis(out: Path, result: dict, case_name: str) -> list[str]:
    """diagnosis.nc and diagnosis.png of a diagnosis in out (the ranked mechanisms)."""
    import numpy as np
    import xarray as xr

    from thrustdyn.netcdf import save_dataset
    from thrustdyn.plots.save import save_figure
    from thrustdyn.plots.ssv import plot_diagnosis

    ranked = result["mechanisms"]

    def column(key, pick=lambda v: v):
        return np.array([np.nan if r.get(key) is None else float(pick(r[key]))
                         for r in ranked], float)

    hz = {"units": "Hz"}
    ds = xr.Dataset(
        {"frequency_Hz": ("mechanism", column("frequency_Hz"), hz),
         "uncertainty_Hz": ("mechanism", column("uncertainty_Hz"), hz),
         "band_low_Hz": ("mechanism", column("band_Hz", lambda b: b[0]), hz),
         "band_high_Hz": ("mechanism", column("band_Hz", lambda b: b[1]), hz),
         "distance_Hz": ("mechanism", column("distance_Hz"), hz),
         "amplitude_um": ("mechanism", column("amplitude_um"),
                          {"units": "µm", "long_name": "zero-to-peak amplitude at the probe"})},
        coords={"mechanism": ("mechanism", [r["name"] for r in ranked],
                              {"long_name": "mechanism, best first"})},
        attrs={"line_Hz": float(result["line_Hz"]), "case": case_name,
               **warnings_attrs(result["warnings"])})
    files = [str(save_dataset(ds, out / "diagnosis.nc"))]
    point = result["point"]
    save_figure(plot_diagnosis(ds, f"Mechanisms for a {result['line_Hz']:g} Hz axial line\n"
                                   f"{case_name} at {point['load_kN']:g} kN"),
                out / "diagnosis.png", dpi=120)
    return files + [str(out / "diagnosis.png")]


def register(app: typer.Typer) -> None:
    """Add the ``diagnose`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The command-line application.
    """
    @app.command("diagnose")
    def diagnose_command(
        case: str = typer.Option("decamillo-rig", "--case", help="Case file or built-in case."),
        line_Hz: float = typer.Option(..., "--line-Hz",
                                      help="Frequency of the measured axial line [Hz] (> 0)."),
        load_kN: float = typer.Option(..., "--load-kN", help="Static axial load [kN]."),
        flow_l_min: Optional[float] = FLOW_OPTION,
        amplitude_um: Optional[float] = typer.Option(
            None, "--amplitude-um",
            help="Measured zero-to-peak amplitude of the line at the probe [µm] (> 0): ranks "
                 "mechanisms equally near in frequency by their predicted amplitude."),
        speed_rpm: Optional[float] = typer.Option(None, "--speed-rpm",
                                                  help="Shaft speed [rpm] (default: the case's)."),
        lubrication: Optional[str] = CASE_LUBRICATION_OPTION,
        inlet_layer: Optional[str] = CASE_INLET_LAYER_OPTION,
        workers: Optional[int] = typer.Option(None, "--workers",
                                              help="Processes for the bearing curves."),
        positions: int = typer.Option(41, "--positions",
                                      help="Collar positions of the bearing curves."),
        out: Optional[Path] = OUT_OPTION,
        json_output: bool = JSON_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Rank the mechanisms that could put an axial line at --line-Hz on the probe at one
        operating point: axial resonance, bending mode via collar tilt, dead-band rattling,
        pad instability (limit cycle and sub-harmonic windows are reported as not evaluated
        per point). Best first: distance to the line in units of each mechanism's own
        frequency uncertainty, then the amplitude against --amplitude-um.
        Example: thrustdyn diagnose --line-Hz 140 --load-kN 2 --json."""
        result = run_guarded(run_diagnose, case, line_Hz, load_kN, flow_l_min, amplitude_um,
                             speed_rpm, lubrication, workers, json_output, positions, out,
                             inlet_layer)
        conclude(result["warnings"], strict)
