"""`thrustdyn ssv`: the SSV map, every mechanism that would put a line on the axial probe at
every point of a grid over two case fields (thrustdyn.studies.ssv.map, on the study engine:
resumable, local processes or Dask)."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from thrustdyn.cli.common import (
    JSON_OPTION, STRICT_OPTION, conclude, emit_json, folder_option, run_guarded,
)


def run_ssv(case_name: str, vary: list[str] | None, out: Path, json_output: bool,
            workers: int | None, dask: str | None, pad_stability: bool,
            positions: int = 41, subharmonic: bool = True, limit_cycle: bool = True,
            runout_um: float = 5.0, time_integration: bool = False) -> dict:
    """Compute (or read back) the map, write its NetCDF and figures, print JSON or text.

    Parameters
    ----------
    case_name : str
        Case file or built-in case.
    vary : list of str or None
        Two ``FIELD:LOW:HIGH:N`` or ``FIELD:V1,V2,...`` (the map's axes; None or empty:
        static load 0-10 kN x 6 by oil flow 200-1500 l/min x 4), and optionally a third,
        the panels drawn side by side (``bearings.lubrication:directed,flooded-housing``:
        both oil-supply arrangements).
    out : Path
        Folder: ``points/`` (the records), ``ssv_map.nc``, ``ssv_dominant.png``,
        ``ssv_line_frequency.png``, ``ssv_line_amplitude.png``.
    json_output : bool
        Print JSON.
    workers : int or None
        Local processes (None: the CPUs; 1: serial).
    dask : str or None
        'local:N' or a scheduler address.
    pad_stability : bool
        Evaluate the linear collar + pads model at each point.
    positions : int
        Collar positions of the bearing curves.
    subharmonic : bool
        Evaluate the sub-harmonic / quasi-periodic windows at each point.
    limit_cycle : bool
        Seek the limit cycle where the linear collar + pads model is unstable.
    runout_um : float
        The collar face's 1X runout at the pivot radius, zero-to-peak [µm] (assumed).
    time_integration : bool
        At an unstable point with no Hopf point along the load, also integrate the motion
        from the perturbed static state (0.5 to more than 4 min of CPU per such point).

    Returns
    -------
    dict
        ``case``, ``fields`` (the axes), ``values`` (field -> grid), ``units`` (field ->
        unit), ``panel_field`` (the third field or None), ``panel_values``,
        ``points`` (per point: ``inputs``, ``dominant`` (mechanism name or None),
        ``line_Hz``, ``amplitude_um``, ``mechanisms`` (every mechanism's record: name,
        present, frequency_Hz, amplitude_um, uncertainty_Hz, band_Hz, hysteresis,
        hysteresis_parameter, gains, details, evidence, discriminating_test, reason),
        ``error``), ``run`` (computed, reused, set_aside, tasks, runner, seconds),
        ``warnings`` (grouped, one line per kind), ``files``.
    """
    from thrustdyn.case import load_case
    from thrustdyn.cli.common import check_out, prepare_out, progress_enabled
    from thrustdyn.netcdf import save_dataset
    from thrustdyn.plots.save import save_figure
    from thrustdyn.plots.ssv import plot_dominant_mechanism, plot_predicted_line
    from thrustdyn.errors import InputError
    from thrustdyn.processes import parse_dask
    from thrustdyn.studies.results import group_point_warnings
    from thrustdyn.studies.ssv.map import DEFAULT_VARY, check_vary, dominant, ssv_map
    from thrustdyn.studies.ssv.point import SsvOptions

    parse_dask(dask)
    if not (runout_um >= 0 and runout_um < float("inf")):
        raise InputError("--runout-um", runout_um, "must be finite and >= 0")
    check_out(out)
    case = load_case(case_name)
    specs = list(vary) if vary else list(DEFAULT_VARY)
    checked = check_vary(case, specs)  # a bad --vary fails before the folder is made
    folder = prepare_out(out)
    loads = [v for name, v in checked[:2] if name == "operating.static_load_kN"]
    window = ((float(loads[0].min()), float(loads[0].max())) if loads
              else SsvOptions.cycle_loads_kN)
    options = SsvOptions(pad_stability=pad_stability, n_positions=positions,
                         subharmonic=subharmonic, limit_cycle=limit_cycle,
                         runout_um=float(runout_um), cycle_loads_kN=window,
                         cycle_time_integration=time_integration)
    result_map = ssv_map(case, specs, folder / "points", options=options, workers=workers,
                         dask=dask, progress=progress_enabled(json_output))
    ds = result_map.to_dataset()
    files = [save_dataset(ds, folder / "ssv_map.nc")]
    where = f"{case.name}"
    for name, fig in (
            ("ssv_dominant.png", plot_dominant_mechanism(ds, f"Dominant axial line mechanism, {where}")),
            ("ssv_line_frequency.png", plot_predicted_line(
                ds, "line_frequency", f"Predicted axial line frequency, {where}")),
            ("ssv_line_amplitude.png", plot_predicted_line(
                ds, "line_amplitude", f"Predicted axial line amplitude, {where}"))):
        files.append(save_figure(fig, folder / name, dpi=120))
    points = []
    for rec in result_map.records:
        d = dominant(rec["mechanisms"])
        points.append({"inputs": rec["inputs"], "dominant": None if d is None else d["name"],
                       "line_Hz": None if d is None else d["frequency_Hz"],
                       "amplitude_um": None if d is None else d["amplitude_um"],
                       "mechanisms": rec["mechanisms"], "error": rec["error"]})
    warnings = group_point_warnings(
        [{"index": i, "warnings": r["warnings"]} for i, r in enumerate(result_map.records)],
        len(result_map.records))
    result = {"case": case.name, "fields": list(result_map.fields),
              "values": {f: [float(v) for v in vals]
                         for f, vals in zip(result_map.fields, result_map.values)},
              "units": {f: ds[f].attrs.get("units", "") for f in result_map.fields},
              "panel_field": result_map.panel_field,
              "panel_values": list(result_map.panel_values),
              "points": points,
              "run": {k: v for k, v in result_map.run.items() if k != "schedule"},
              "warnings": warnings, "files": [str(f) for f in files]}
    if json_output:
        emit_json(result)
        return result
    run = result["run"]
    typer.echo(f"{case.name}: {len(points)} points over {', '.join(result_map.fields)} "
               f"({run['computed']} computed, {run['reused']} read back"
               + (f", {run['set_aside']} set aside and recomputed" if run["set_aside"] else "")
               + f", {run['seconds']:.1f} s)")
    for p in points:
        at = ", ".join(f"{k} {v}" if isinstance(v, str) else f"{k} {v:g}"
                       for k, v in p["inputs"].items())
        if p["error"]:
            typer.echo(f"  {at}: failed: {p['error']}")
        elif p["dominant"] is None:
            typer.echo(f"  {at}: no line predicted")
        else:
            amp = "" if p["amplitude_um"] is None else f", {p['amplitude_um']:.3g} µm"
            typer.echo(f"  {at}: {p['dominant']} at {p['line_Hz']:.1f} Hz{amp}")
    for f in result["files"]:
        typer.echo(f"wrote {f}")
    return result


def register(app: typer.Typer) -> None:
    """Add the ``ssv`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The command-line application.
    """
    @app.command("ssv")
    def ssv_command(
        case: str = typer.Option("decamillo-rig", "--case", help="Case file or built-in case."),
        vary: Optional[List[str]] = typer.Option(
            None, "--vary",
            help="FIELD:LOW:HIGH:N (N values) or FIELD:V1,V2,... (listed), a dotted case field: "
                 "give two, the map's axes (default operating.static_load_kN:0:10:6 and "
                 "bearings.flow_l_min:200:1500:4), and optionally a third, maps side by side "
                 "(bearings.lubrication:directed,flooded-housing: both arrangements)."),
        out: Path = folder_option(..., "--out", "Folder for the point records (resumable), "
                                  "the map's NetCDF and its figures."),
        json_output: bool = JSON_OPTION,
        workers: Optional[int] = typer.Option(
            None, "--workers", help="Local processes (default: the CPUs; 1: serial)."),
        dask: Optional[str] = typer.Option(
            None, "--dask", help="local:N (a Dask LocalCluster of N workers) or a scheduler "
                                 "address."),
        pad_stability: bool = typer.Option(
            True, "--pad-stability/--no-pad-stability",
            help="Evaluate the linear collar + pads model at each point (0.5 s per bearing)."),
        positions: int = typer.Option(41, "--positions",
                                      help="Collar positions of the bearing curves."),
        subharmonic: bool = typer.Option(
            True, "--subharmonic/--no-subharmonic",
            help="Evaluate the sub-harmonic / quasi-periodic windows at each point: harmonic "
                 "balance over the excitation band with Floquet stability, and the 1X "
                 "runout's lines (0.3-2 s per point)."),
        limit_cycle: bool = typer.Option(
            True, "--limit-cycle/--no-limit-cycle",
            help="Where the collar + pads model is unstable, the limit cycle (frequency, "
                 "amplitude, hysteresis) from a Hopf scan along the load over the map's load "
                 "range (nonlinear collar + pads tables, ~7 s, shared by a flow's points)."),
        runout_um: float = typer.Option(
            5.0, "--runout-um", help="Collar face runout at the pivot radius, 0-pk [um] "
                                     "(assumed)."),
        time_integration: bool = typer.Option(
            False, "--time-integration/--no-time-integration",
            help="At an unstable point with no Hopf point along the load, also integrate the "
                 "motion from the perturbed static state (0.5 to more than 4 min of CPU per "
                 "such point; the change of stability along the flow is located either "
                 "way)."),
        strict: bool = STRICT_OPTION,
    ):
        """The SSV map: at every point of a grid over two case fields, every mechanism that
        would put a line on the axial probe (axial resonance, bending mode via collar tilt,
        dead-band rattling, pad instability, limit cycle, sub-harmonic or quasi-periodic
        response), the dominant one, and the predicted line's frequency and amplitude. Resumable (re-running reads back verified records).
        Example: thrustdyn ssv --out ssv-map --json."""
        result = run_guarded(run_ssv, case, vary, out, json_output, workers, dask,
                             pad_stability, positions, subharmonic, limit_cycle, runout_um,
                             time_integration)
        conclude(result["warnings"], strict)
