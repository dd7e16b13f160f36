"""`thrustdyn transient`: time integration of a case's axial model under a trapezoidal static
load law (ramp up, hold, ramp down) and a harmonic excitation.

Mirrors thrustdyn.solvers.time_integration.integrate with TrapezoidLoad and SineExcitation:
the time series, the peak-to-peak envelope per excitation cycle, and the jumps and hysteresis
a load ramp reveals (the paper's Figs. 24–25).
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer
from typer.core import TyperCommand

from thrustdyn.units import hz_to_rad_s, kn_to_n, m_to_um, um_to_m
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
    prepare_out,
    progress_enabled,
    response_film_findings,
    run_guarded,
    warnings_attrs,
)


def transient_method(method: str | None = None) -> tuple[str, float]:
    """The integrator and its rtol: the rig transient stage's defaults (TransientSettings).

    Parameters
    ----------
    method : str or None
        One of thrustdyn.solvers.time_integration.INTEGRATORS; None: TransientSettings' method.

    Returns
    -------
    (str, float)
        The method and the stage's rtol for it (TransientSettings.RTOL_BY_METHOD, else the
        settings' default).

    Raises
    ------
    InputError
        For a method not in INTEGRATORS (``--method``).
    """
    from thrustdyn.errors import InputError
    from thrustdyn.solvers.time_integration import INTEGRATORS
    from thrustdyn.studies.rig.settings import TransientSettings

    if method is not None and method not in INTEGRATORS:
        raise InputError("--method", method, f"must be one of {', '.join(INTEGRATORS)}")
    settings = TransientSettings() if method is None else TransientSettings(method=method)
    return settings.method, settings.rtol


class _TransientCommand(TyperCommand):
    """The ``transient`` command: its ``--method`` help lists the integrator registry
    (INTEGRATORS) and the default when
    the help is shown (the physics is not imported when the CLI starts)."""

    def format_help(self, ctx, formatter):
        from thrustdyn.solvers.time_integration import INTEGRATORS

        method, rtol = transient_method()
        for param in self.params:
            if param.name == "method":
                param.help = (f"Integrator (the registry): {', '.join(INTEGRATORS)} "
                              f"(default {method}, rtol "
                              f"{rtol:g}: the rig transient stage's, TransientSettings).")
        return super().format_help(ctx, formatter)


def run_transient(case_name, load_kN, base_load_kN, ramp_up_s, hold_s, ramp_down_s, frequency_Hz,
                  amplitude_N, duration_s, method, points_per_cycle, positions, isothermal,
                  workers, json_output, out, flow_l_min=None,
                  flow_split_direct=None, lead_s=0.0, tail_s=0.0, lubrication=None,
                  inlet_layer=None):
    """Time integration of a case's axial model under a trapezoidal load law.

    Parameters
    ----------
    case_name : str
        Built-in case name or TOML path.
    load_kN : float or None
        Static load held at the top of the trapezoid [kN] (None: the case's).
    base_load_kN : float or None
        Static load before and after the ramps [kN] (None: 0).
    ramp_up_s, hold_s, ramp_down_s : float
        Durations of the ramp up, the hold and the ramp down [s].
    frequency_Hz : float or None
        Excitation frequency [Hz] (None: the first undamped linearised natural frequency at
        the base load).
    amplitude_N : float or None
        Excitation amplitude A0 [N] (None: the case's).
    duration_s : float or None
        Simulated time [s] (None: the end of the load law).
    method : str or None
        Integrator, one of thrustdyn.solvers.time_integration.INTEGRATORS (None: the rig
        transient stage's default, TransientSettings.method); its rtol is the stage's
        default for that method (TransientSettings.RTOL_BY_METHOD).
    points_per_cycle : int
        Output samples per excitation cycle.
    positions : int
        Collar positions of the bearing curves.
    isothermal : bool or None
        Isothermal pad films (None: the case's pad solver setting).
    workers : int or None
        Processes for the bearing curves.
    json_output : bool
        Print the summary as JSON (else one line).
    out : Path or None
        Folder for transient.nc and the time and envelope figures.
    flow_l_min : float, optional
        Oil supply of each bearing [l/min], split between its sides by
        ``flow_split_direct`` (None: the case's).
    flow_split_direct : float, optional
        Share of each bearing's supply fed to its direct side, in (0, 1) (None: the case's).
    lead_s, tail_s : float
        Time at the base load before the ramp up and after the ramp down [s] (the rig
        transient stage's trapezoid: ``--lead-s 0.02 --tail-s 0.02`` with its ramps, 0.39 s).
    lubrication : {"directed", "flooded-housing"}, optional
        How each bearing's supply reaches its pads (None: the case's).
    inlet_layer : {"uniform-thickness", "film-fraction"}, optional
        Each bearing's inlet layer of a directed supply (``thrustdyn.pad.supply``; None: the
        case's).

    Returns
    -------
    dict
        Case, model, load mode, excitation frequency [Hz] and amplitude [N], the load law
        [kN, s] with its lead and tail, duration [s], method, sample and RHS evaluation counts, largest and final
        peak-to-peak [µm], smallest film [µm]; ``netcdf`` when written.

    Raises
    ------
    InputError
        For a frequency or duration not > 0, or more than 2 000 000 output samples.
    """
    import numpy as np

    from thrustdyn.errors import InputError
    from thrustdyn.case import case_with_flow, load_case
    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.solvers.static import static_equilibrium
    from thrustdyn.solvers.time_integration import SineExcitation, TrapezoidLoad, integrate
    from thrustdyn.case import case_axial_system

    from thrustdyn.case import system_design_checks

    method, rtol = transient_method(method)
    case = case_with_options(case_with_flow(load_case(case_name), flow_l_min, flow_split_direct, lubrication,
                                                     inlet_layer), {
        "--load-kN": ("operating.static_load_kN", load_kN),
        "--amplitude-N": ("excitation.amplitude_N", amplitude_N)})
    case_with_options(case, {"--base-load-kN": ("operating.static_load_kN", base_load_kN)})
    for option, value in (("--ramp-up-s", ramp_up_s), ("--hold-s", hold_s),
                          ("--ramp-down-s", ramp_down_s), ("--lead-s", lead_s),
                          ("--tail-s", tail_s)):
        if not (np.isfinite(value) and value >= 0):
            raise InputError(option, value, "must be finite and >= 0")
    if frequency_Hz is not None and not (np.isfinite(frequency_Hz) and frequency_Hz > 0):
        raise InputError("--frequency-Hz", frequency_Hz, "must be finite and > 0")
    if not points_per_cycle >= 4:
        raise InputError("--points-per-cycle", points_per_cycle, "must be >= 4")
    if duration_s is not None and not (np.isfinite(duration_s) and duration_s > 0):
        raise InputError("--duration-s", duration_s, "must be finite and > 0")
    check_out(out)
    progress = progress_enabled(json_output)
    base = 0.0 if base_load_kN is None else base_load_kN
    level = (case.operating.static_load_kN if load_kN is None else load_kN) - base
    cs = case_axial_system(case, static_load_kN=base, excitation_N=amplitude_N,
                           n_positions=positions, isothermal=isothermal, workers=workers,
                           progress=progress, floating=True)
    floats = bool(getattr(cs.system, "floats", False))
    if floats and level != 0:
        bands = ", ".join(f"{k} {a:.4g}-{b:.4g} µm" for k, (a, b) in
                          ((k, law.dead_band_um) for k, law in cs.laws.items()))
        raise InputError("--load-kN", base + level, (
            f"at the base load {base:g} kN the collars float in the dead bands ({bands}); the "
            "one-mass model's rigid loader cannot ramp the load from there (loads inside a band "
            "edge's jump have no housing position): ramp from a --base-load-kN that a face "
            "carries, or integrate at zero load (--load-kN 0)"))
    law = TrapezoidLoad(level_N=kn_to_n(level), t_start_s=lead_s, ramp_up_s=ramp_up_s,
                        hold_s=hold_s, ramp_down_s=ramp_down_s, base_N=kn_to_n(base))
    x0 = static_equilibrium(cs.system)
    if frequency_Hz is None and floats:  # no film stiffness: the band's lowest frequency
        frequency_Hz = float(case.excitation.frequency_min_Hz)
    if frequency_Hz is None:  # default: the first undamped natural frequency at the base load
        frequency_Hz = float(linear_modes_at(cs.system, x0).undamped_frequency_Hz[0])
    if not frequency_Hz > 0:
        raise InputError("frequency_Hz", frequency_Hz, "must be > 0")
    T_end = law.end_s + tail_s if duration_s is None else duration_s
    if not T_end > 0:
        raise InputError("duration_s", T_end, "must be > 0")
    period = 1.0 / frequency_Hz
    samples = T_end / period * float(points_per_cycle)
    if not samples <= 2_000_000:
        raise InputError("--duration-s" if duration_s is not None else
                         "--ramp-up-s + --hold-s + --ramp-down-s", T_end,
                         f"{samples:.4g} output samples ({T_end:g} s at {frequency_Hz:.4g} Hz, "
                         f"{points_per_cycle} per cycle) exceed 2000000: shorten or lower "
                         "--points-per-cycle")
    n_t = int(np.ceil(samples)) + 1
    t_eval = np.linspace(0.0, T_end, n_t)
    if progress:
        typer.echo(f"integrating {T_end:g} s of response ({n_t} samples, {method}) ...", err=True)
    from thrustdyn.progress import simulated_time

    with simulated_time((0.0, T_end), "time integration", progress) as report:
        res = integrate(cs.system, (0.0, T_end), SineExcitation(hz_to_rad_s(frequency_Hz)),
                        load_law=None if floats else law, x0=x0, t_eval=t_eval, method=method,
                        rtol=rtol, max_step=period / 8, progress=report)
    mids, p2p = res.envelope(period)
    summary = {
        "case": case.name, "model": cs.kind, "load_mode": cs.load_mode,
        "excitation_frequency_Hz": frequency_Hz, "excitation_amplitude_N": cs.excitation_N,
        "load_law_kN": {"base": base, "level": base + level, "lead_s": lead_s,
                        "ramp_up_s": ramp_up_s, "hold_s": hold_s, "ramp_down_s": ramp_down_s,
                        "tail_s": tail_s},
        "duration_s": T_end, "method": method, "rtol": rtol, "n_samples": int(res.t_s.size),
        "rhs_evaluations": res.n_rhs,
        "max_peak_to_peak_um": float(m_to_um(p2p.max())) if p2p.size else None,
        "final_peak_to_peak_um": float(m_to_um(p2p[-1])) if p2p.size else None,
        "min_film_um": float(m_to_um((res.min_gap_m if res.min_film_m is None else res.min_film_m).min())),
        "start": None,
    }
    if floats:
        x_c = np.ravel(cs.system.collar_positions(np.array(x0[0])))
        summary["start"] = {
            "floating": True,
            "collar_position_um": {k: float(m_to_um(v)) for k, v in zip(cs.laws, x_c)},
            "dead_band_um": {k: law.dead_band_um for k, law in cs.laws.items()},
            "text": ("zero load inside the dead bands: the start is stated, not solved (the "
                     "static state is a set): the shaft at rest with each collar at its band's "
                     "centre; the collar then moves through the clearance as a free mass and "
                     "strikes the faces' films where its orbit reaches them"),
        }
        mean_u = float(np.mean(res.x_m[0]))
        summary["start"]["mean_shaft_position_um"] = float(m_to_um(mean_u))
    summary["warnings"] = system_design_checks(
        cs.system, cs.laws, res.x_m, load_N=None if floats else res.load_N) + response_film_findings(
        um_to_m(summary["min_film_um"]), "transient response")
    if out is not None:
        from thrustdyn.plots.save import save_figure

        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.response import plot_envelope_vs_load, plot_time_response

        ds = res.to_dataset()
        ds["envelope_time"] = ("cycle", mids, {"units": "s"})
        ds["peak_to_peak"] = ("cycle", p2p, {"units": "m"})
        ds.attrs.update(case=case.name, excitation_frequency_Hz=frequency_Hz,
                        excitation_N=cs.excitation_N, **warnings_attrs(summary["warnings"]))
        summary["netcdf"] = str(save_dataset(ds, prepare_out(out) / "transient.nc"))
        title = f"{case.name}: {frequency_Hz:.2f} Hz, A0 = {cs.excitation_N:g} N"
        for name, fig in {"transient_time.png": plot_time_response(res, period, title=title),
                          "transient_envelope.png": plot_envelope_vs_load(res, period, title=title)}.items():
            save_figure(fig, out / name, dpi=120)
    if json_output:
        emit_json(summary)
    else:
        typer.echo(f"{case.name}: {T_end:g} s at {frequency_Hz:.3f} Hz, load {base:g} → "
                   f"{base + level:g} kN; max peak-to-peak {summary['max_peak_to_peak_um']:.3f} µm, "
                   f"min film {summary['min_film_um']:.2f} µm ({res.n_rhs} RHS evaluations)")
    return summary


def register(app: typer.Typer) -> None:
    """Add the ``transient`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("transient", cls=_TransientCommand)
    def transient(
        case: str = typer.Option("decamillo-rig", "--case", help="Built-in case name or TOML path."),
        load_kN: Optional[float] = typer.Option(None, "--load-kN", help="Static load held at the top of the trapezoid [kN] (case value by default)."),
        base_load_kN: Optional[float] = typer.Option(None, "--base-load-kN", help="Static load before and after the ramps [kN] (0)."),
        lead_s: float = typer.Option(0.0, "--lead-s", help="Time at the base load before the ramp up [s] (the rig transient stage: 0.02)."),
        ramp_up_s: float = typer.Option(0.5, "--ramp-up-s", help="Ramp-up duration [s]."),
        hold_s: float = typer.Option(0.5, "--hold-s", help="Hold duration [s]."),
        ramp_down_s: float = typer.Option(0.5, "--ramp-down-s", help="Ramp-down duration [s]."),
        frequency_Hz: Optional[float] = typer.Option(None, "--frequency-Hz", help="Excitation frequency [Hz] (default: the first undamped linearised natural frequency at the base load)."),
        amplitude_N: Optional[float] = typer.Option(None, "--amplitude-N", help="Excitation amplitude A0 [N]."),
        tail_s: float = typer.Option(0.0, "--tail-s", help="Time at the base load after the ramp down [s] (the rig transient stage: 0.02)."),
        duration_s: Optional[float] = typer.Option(None, "--duration-s", help="Simulated time [s] (default: end of the load law plus --tail-s)."),
        method: Optional[str] = typer.Option(None, "--method", help="Integrator (thrustdyn.solvers.time_integration.INTEGRATORS; default: the rig transient stage's)."),
        points_per_cycle: int = typer.Option(32, "--points-per-cycle", help="Output samples per excitation cycle."),
        positions: int = typer.Option(41, "--positions", help="Collar positions of the bearing curves."),
        isothermal: bool = typer.Option(False, "--isothermal", help="Isothermal pad films (fast)."),
        workers: Optional[int] = typer.Option(None, "--workers", help="Processes for the bearing curves."),
        flow_l_min: Optional[float] = FLOW_OPTION,
        flow_split_direct: Optional[float] = FLOW_SPLIT_OPTION,
        lubrication: Optional[str] = CASE_LUBRICATION_OPTION,
        inlet_layer: Optional[str] = CASE_INLET_LAYER_OPTION,
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Time integration under a trapezoidal load law: time series and envelopes."""
        result = run_guarded(run_transient, case, load_kN, base_load_kN, ramp_up_s, hold_s, ramp_down_s,
                    frequency_Hz, amplitude_N, duration_s, method, points_per_cycle, positions,
                    isothermal or None, workers, json_output, out, flow_l_min=flow_l_min,
                    flow_split_direct=flow_split_direct, lead_s=lead_s, tail_s=tail_s,
                    lubrication=lubrication, inlet_layer=inlet_layer)
        conclude(result["warnings"], strict)
