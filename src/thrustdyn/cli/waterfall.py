"""`thrustdyn waterfall`: sensitivity map of a case over load, clearance, oil temperature or
speed (paper Figs. 13, 14, 18, 20), or oil flow rate.

Mirrors thrustdyn.studies.waterfall_case.sweep_sensitivity_map: the preset Table 4 studies of the
paper's Table 4 (WATERFALL_SWEEPS), resumable from a store folder (one NetCDF per value).
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from thrustdyn.cli.common import (
    FLOW_OPTION,
    CASE_LUBRICATION_OPTION,
    CASE_INLET_LAYER_OPTION,
    FLOW_SPLIT_OPTION,
    JSON_OPTION,
    OUT_OPTION,
    STRICT_OPTION,
    case_with_options,
    check_out,
    conclude,
    emit_json,
    errors_as_typed,
    folder_option,
    prepare_out,
    progress_enabled,
    parse_float_list,
    run_guarded,
    warnings_attrs,
)


def _parse_values(raw: str | None) -> list[float] | None:
    return None if raw is None else parse_float_list("values", raw)


def run_waterfall(case_name, study_name, values, at_frequency_Hz, f_min_Hz, f_max_Hz, harmonics,
                  positions, isothermal, workers, store, json_output, out, flow_l_min=None,
                  flow_split_direct=None, dask=None, lubrication=None,
                  inlet_layer=None):
    """Sensitivity map of a case over one Table 4 study parameter, resumable from a store.

    Parameters
    ----------
    case_name : str
        Case file or built-in name.
    study_name : str
        Table 4 study: load, clearance, temperature, speed, or the oil supply study flow.
    values : str or None
        Comma list in the parameter's unit (kN, µm, °C, rpm, l/min); None: the study's range.
    at_frequency_Hz : float or None
        Extract every solution at this excitation frequency [Hz].
    f_min_Hz, f_max_Hz : float or None
        Excitation frequency range [Hz] (None: the case's).
    harmonics : int or None
        Harmonic order H (None: the case's).
    positions : int
        Collar positions of the bearing curves.
    isothermal : bool
        Pad films without the energy equation.
    workers : int
        Processes (values in parallel).
    store : Path or None
        Folder of per-value results (default out/points when out is given).
    json_output : bool
        Print the result as JSON (else one line per value).
    out : Path or None
        Folder for the map's NetCDF and the figures.
    flow_l_min : float, optional
        Oil supply of each bearing [l/min], split between its sides by
        ``flow_split_direct`` (None: the case's).
    flow_split_direct : float, optional
        Share of each bearing's supply fed to its direct side, in (0, 1) (None: the case's).
    lubrication : {"directed", "flooded-housing"}, optional
        How each bearing's supply reaches its pads (None: the case's).
    inlet_layer : {"uniform-thickness", "film-fraction"}, optional
        Each bearing's inlet layer of a directed supply (``thrustdyn.pad.supply``; None: the
        case's).
    dask : str, optional
        'local:N' or a scheduler address 'tcp://HOST:PORT': the curves and the values on that
        cluster (checked before the case is read; ``workers`` ignored); None: local processes.

    Returns
    -------
    dict
        Case, study, source, parameter and its units, installed bearings, frequency range
        [Hz], harmonics, computed and reused counts, store, per-value summaries,
        ``runner`` (where the values ran), ``warnings`` (design checks per value,
        :func:`thrustdyn.studies.waterfall_case.map_design_checks`); ``netcdf`` and
        ``figures`` when written.

    Raises
    ------
    InputError
        Unless 0 < f_min_Hz < f_max_Hz.
    """
    from thrustdyn.errors import InputError
    from thrustdyn.case import case_with_flow, load_case
    from thrustdyn.processes import parse_dask
    from thrustdyn.studies.waterfall_case import (
        get_sweep,
        map_design_checks,
        sweep_case,
        sweep_sensitivity_map,
    )

    check_out(out)
    check_out(store, "--store")
    parse_dask(dask)  # a bad --dask value fails before the case is read
    if dask is None:
        from thrustdyn.processes import resolve_workers

        try:
            resolve_workers(workers)  # a refused --workers fails before the folder is made
        except InputError as error:
            raise InputError("--workers", workers, error.reason) from None
    case = case_with_flow(load_case(case_name), flow_l_min, flow_split_direct, lubrication,
                          inlet_layer)
    with errors_as_typed({"study": ("--study", study_name, "")}):
        study = get_sweep(study_name)
    if isothermal:
        case = case.with_fields({"pad_solver.thermal": False}, f"{case_name} (isothermal)")
    case_with_options(case, {"--harmonics": ("excitation.harmonics", harmonics)})  # its range
    exc = case.excitation
    f_lo = exc.frequency_min_Hz if f_min_Hz is None else f_min_Hz
    f_hi = exc.frequency_max_Hz if f_max_Hz is None else f_max_Hz
    if not f_lo > 0:
        raise InputError("--f-min-Hz" if f_min_Hz is not None else "excitation.frequency_min_Hz",
                         f_lo, "must be > 0")
    if not f_hi > f_lo:
        if f_max_Hz is None:  # only --f-min-Hz given: above the case's highest frequency
            raise InputError("--f-min-Hz", f_lo, "must be below the highest frequency, the "
                             f"case's excitation.frequency_max_Hz = {f_hi:g} Hz (give "
                             "--f-max-Hz too)")
        raise InputError("--f-max-Hz", f_hi, f"must exceed the lowest frequency {f_lo:g} Hz"
                         + (" (--f-min-Hz)" if f_min_Hz is not None else
                            " (the case's excitation.frequency_min_Hz)"))
    out = None if out is None else Path(out)  # made when there is something to write in it
    if store is None and out is not None:
        store = out / "points"
    smap = sweep_sensitivity_map(
        case, study, _parse_values(values), frequency_range_Hz=(f_lo, f_hi),
        harmonics=harmonics, at_frequency_Hz=at_frequency_Hz, store=store, workers=workers,
        dask=dask, n_positions=positions, progress=progress_enabled(json_output),
        log=lambda message: typer.echo(message, err=True))  # the reuse line, also with --json
    result = {"case": case.name, "study": study.name, "source": study.source,
              "parameter": smap.parameter, "units": smap.parameter_units,
              "installed_bearings": [b.name for b in sweep_case(case, study).bearings],
              "frequency_range_Hz": [f_lo, f_hi], "harmonics": smap.harmonics,
              "computed": smap.computed, "reused": smap.reused,
              "store": None if smap.store is None else str(smap.store),
              "runner": smap.runner,
              "values": smap.summary(),
              "warnings": map_design_checks(sweep_case(case, study), smap, positions)}
    if out is not None:
        from thrustdyn.plots.save import save_figure

        out = prepare_out(out)
        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.waterfall import (
            plot_amplitude_at_frequency,
            plot_top_view,
            plot_waterfall_3d,
        )

        result["netcdf"] = str(save_dataset(
            smap.to_dataset().assign_attrs(**warnings_attrs(result["warnings"])),
            out / f"map_{study.name}.nc"))
        title = f"{case.name}: {study.name} study"
        figures = {"waterfall_3d.png": plot_waterfall_3d(smap, title),
                   "top_view.png": plot_top_view(smap, title=title)}
        if smap.at_frequency_Hz is not None:
            figures["amplitude_at_frequency.png"] = plot_amplitude_at_frequency(smap, title)
        for name, fig in figures.items():
            save_figure(fig, out / name, dpi=120)
        result["figures"] = [str(out / name) for name in figures]
    if json_output:
        emit_json(result)
    else:
        u = smap.parameter_units
        typer.echo(f"{case.name}, {study.name} study ({smap.parameter}): "
                   f"{smap.computed} computed, {smap.reused} reused")
        for row in result["values"]:
            at = ", ".join(f"{f['frequency_Hz']:.2f}" for f in row["folds"])
            folds = f"folds at {at} Hz" if at else "no folds"
            typer.echo(f"  {row[smap.parameter]:g} {u}: f_n = {row['natural_frequency_Hz']:.2f} Hz,"
                       f" peak {row['peak_amplitude_um']:.2f} µm at "
                       f"{row['peak_frequency_Hz']:.2f} Hz, {folds}")
        if out is not None:
            typer.echo(f"wrote {out}")
    return result


def register(app: typer.Typer) -> None:
    """Add the ``waterfall`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("waterfall")
    def waterfall_command(
        case: str = typer.Option("decamillo-rig", "--case", help="Case file or built-in name"),
        study: str = typer.Option("load", "--study",
                                  help="Table 4 study: load, clearance, temperature, speed; or "
                                       "flow (oil supply per bearing at the load study's nominal "
                                       "point)"),
        values: Optional[str] = typer.Option(None, "--values",
                                             help="Comma list in the parameter's unit "
                                                  "(kN, µm, °C, rpm, l/min); default: the study's range"),
        at_frequency_Hz: Optional[float] = typer.Option(
            None, "--at-frequency-Hz", help="Extract every solution at this excitation frequency"),
        f_min_Hz: Optional[float] = typer.Option(None, "--f-min-Hz",
                                                 help="Lowest excitation frequency (case default)"),
        f_max_Hz: Optional[float] = typer.Option(None, "--f-max-Hz",
                                                 help="Highest excitation frequency (case default)"),
        harmonics: Optional[int] = typer.Option(None, "--harmonics",
                                                help="Harmonic order H (case default)"),
        positions: int = typer.Option(41, "--positions", help="Collar positions of the curves"),
        isothermal: bool = typer.Option(False, "--isothermal", help="No energy equation"),
        workers: int = typer.Option(1, "--workers", help="Processes (values in parallel)"),
        dask: Optional[str] = typer.Option(
            None, "--dask", help="local:N (a Dask LocalCluster of N workers) or a scheduler "
                                 "address tcp://HOST:PORT for the curves and the values; "
                                 "default: local processes (--workers)"),
        store: Optional[Path] = folder_option(None, "--store",
                                              "Folder of per-value results (resumable); "
                                              "default OUT/points with --out"),
        flow_l_min: Optional[float] = FLOW_OPTION,
        flow_split_direct: Optional[float] = FLOW_SPLIT_OPTION,
        lubrication: Optional[str] = CASE_LUBRICATION_OPTION,
        inlet_layer: Optional[str] = CASE_INLET_LAYER_OPTION,
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Frequency response over one operating parameter: waterfall, crest, folds, bi-stable
        intervals, natural frequency; resumes from --store."""
        result = run_guarded(run_waterfall, case, study, values, at_frequency_Hz, f_min_Hz,
                             f_max_Hz, harmonics, positions, isothermal, workers, store,
                             json_output, out, flow_l_min=flow_l_min,
                             flow_split_direct=flow_split_direct, lubrication=lubrication, dask=dask,
                             inlet_layer=inlet_layer)
        conclude(result["warnings"], strict)
