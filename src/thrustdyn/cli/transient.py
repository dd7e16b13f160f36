"""`thrustdyn transient`: time integration of a case's axial model under a trapezoidal static
load law (ramp up, hold, ramp down) and a harmonic excitation.

Mirrors thrustdyn.solvers.time_integration.integrate with TrapezoidLoad and SineExcitation:
the time series, the peak-to-peak envelope per excitation cycle, and the jumps and hysteresis
a load ramp reveals (the paper's Figs. 24–25).
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import typer

from thrustdyn.cli.common import JSON_OPTION, OUT_OPTION, emit_json, prepare_out, progress_enabled, run_guarded


def run_transient(case_name, load_kN, base_load_kN, ramp_up_s, hold_s, ramp_down_s, frequency_Hz,
                  amplitude_N, duration_s, method, points_per_cycle, positions, isothermal,
                  workers, json_output, out):
    from thrustdyn.errors import InputError
    from thrustdyn.case import load_case
    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.solvers.static import static_equilibrium
    from thrustdyn.solvers.time_integration import SineExcitation, TrapezoidLoad, integrate
    from thrustdyn.case import case_axial_system

    case = load_case(case_name)
    base = 0.0 if base_load_kN is None else base_load_kN
    level = (case.operating.static_load_kN if load_kN is None else load_kN) - base
    cs = case_axial_system(case, static_load_kN=base, excitation_N=amplitude_N,
                           n_positions=positions, isothermal=isothermal, workers=workers,
                           progress=progress_enabled(json_output))
    law = TrapezoidLoad(level_N=level * 1e3, ramp_up_s=ramp_up_s, hold_s=hold_s,
                        ramp_down_s=ramp_down_s, base_N=base * 1e3)
    x0 = static_equilibrium(cs.system)
    if frequency_Hz is None:  # default: the first undamped natural frequency at the base load
        frequency_Hz = float(linear_modes_at(cs.system, x0).undamped_frequency_Hz[0])
    if not frequency_Hz > 0:
        raise InputError("frequency_Hz", frequency_Hz, "must be > 0")
    T_end = law.end_s if duration_s is None else duration_s
    if not T_end > 0:
        raise InputError("duration_s", T_end, "must be > 0")
    period = 1.0 / frequency_Hz
    n_t = int(np.ceil(T_end / period * points_per_cycle)) + 1
    if n_t > 2_000_000:
        raise InputError("duration_s", T_end, f"{n_t} output samples: shorten or lower --points-per-cycle")
    t_eval = np.linspace(0.0, T_end, n_t)
    res = integrate(cs.system, (0.0, T_end), SineExcitation(2 * np.pi * frequency_Hz),
                    load_law=law, x0=x0, t_eval=t_eval, method=method, max_step=period / 8)
    mids, p2p = res.envelope(period)
    summary = {
        "case": case.name, "model": cs.kind, "load_mode": cs.load_mode,
        "excitation_frequency_Hz": frequency_Hz, "excitation_amplitude_N": cs.excitation_N,
        "load_law_kN": {"base": base, "level": base + level, "ramp_up_s": ramp_up_s,
                        "hold_s": hold_s, "ramp_down_s": ramp_down_s},
        "duration_s": T_end, "method": method, "n_samples": int(res.t_s.size),
        "rhs_evaluations": res.n_rhs,
        "max_peak_to_peak_um": float(p2p.max() * 1e6) if p2p.size else None,
        "final_peak_to_peak_um": float(p2p[-1] * 1e6) if p2p.size else None,
        "min_film_um": float((res.min_gap_m if res.min_film_m is None else res.min_film_m).min() * 1e6),
    }
    if out is not None:
        import matplotlib.pyplot as plt

        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.response import plot_envelope_vs_load, plot_time_response

        ds = res.to_dataset()
        ds["envelope_time"] = ("cycle", mids, {"units": "s"})
        ds["peak_to_peak"] = ("cycle", p2p, {"units": "m"})
        ds.attrs.update(case=case.name, excitation_frequency_Hz=frequency_Hz,
                        excitation_N=cs.excitation_N)
        summary["netcdf"] = str(save_dataset(ds, prepare_out(out) / "transient.nc"))
        title = f"{case.name}: {frequency_Hz:.2f} Hz, A0 = {cs.excitation_N:g} N"
        for name, fig in {"transient_time.png": plot_time_response(res, period, title=title),
                          "transient_envelope.png": plot_envelope_vs_load(res, period, title=title)}.items():
            fig.savefig(out / name, dpi=120)
            plt.close(fig)
    if json_output:
        emit_json(summary)
    else:
        typer.echo(f"{case.name}: {T_end:g} s at {frequency_Hz:.3f} Hz, load {base:g} → "
                   f"{base + level:g} kN; max peak-to-peak {summary['max_peak_to_peak_um']:.3f} µm, "
                   f"min film {summary['min_film_um']:.2f} µm ({res.n_rhs} RHS evaluations)")
    return summary


def register(app: typer.Typer) -> None:
    @app.command("transient")
    def transient(
        case: str = typer.Option("decamillo-rig", "--case", help="Built-in case name or TOML path."),
        load_kN: Optional[float] = typer.Option(None, "--load-kN", help="Static load held at the top of the trapezoid [kN] (case value by default)."),
        base_load_kN: Optional[float] = typer.Option(None, "--base-load-kN", help="Static load before and after the ramps [kN] (0)."),
        ramp_up_s: float = typer.Option(0.5, "--ramp-up-s", help="Ramp-up duration [s]."),
        hold_s: float = typer.Option(0.5, "--hold-s", help="Hold duration [s]."),
        ramp_down_s: float = typer.Option(0.5, "--ramp-down-s", help="Ramp-down duration [s]."),
        frequency_Hz: Optional[float] = typer.Option(None, "--frequency-Hz", help="Excitation frequency [Hz] (default: the first undamped linearised natural frequency at the base load)."),
        amplitude_N: Optional[float] = typer.Option(None, "--amplitude-N", help="Excitation amplitude A0 [N]."),
        duration_s: Optional[float] = typer.Option(None, "--duration-s", help="Simulated time [s] (default: end of the load law)."),
        method: str = typer.Option("LSODA", "--method", help="LSODA (default), Radau, BDF, DOP853 or RK45."),
        points_per_cycle: int = typer.Option(32, "--points-per-cycle", help="Output samples per excitation cycle."),
        positions: int = typer.Option(41, "--positions", help="Collar positions of the bearing curves."),
        isothermal: bool = typer.Option(False, "--isothermal", help="Isothermal pad films (fast)."),
        workers: Optional[int] = typer.Option(None, "--workers", help="Processes for the bearing curves."),
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
    ):
        """Time integration under a trapezoidal load law: time series and envelopes."""
        run_guarded(run_transient, case, load_kN, base_load_kN, ramp_up_s, hold_s, ramp_down_s,
                    frequency_Hz, amplitude_N, duration_s, method, points_per_cycle, positions,
                    isothermal or None, workers, json_output, out)
