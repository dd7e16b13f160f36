"""`thrustdyn limit-cycle`: Hopf points and limit cycles of the collar with its pads along one
parameter (the nonlinear collar + pads model, thrustdyn.studies.self_excited)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from thrustdyn.cli.common import (
    FLOW_OPTION, INLET_LAYER_OPTION, JSON_OPTION, OUT_OPTION, STRICT_OPTION, check_inlet_layer,
    check_out, conclude, emit_json,
    operating_point_checks, prepare_out, run_guarded, warnings_attrs,
)
from thrustdyn.cli.pad import LUBRICATION_OPTION


def run_limit_cycle(bearing, clearance_um, flow_l_min, lubrication, load_kN, speed_rpm,
                    inlet_C, pivot_damping, friction_arm_m, friction_rate, rotor_mass_kg, vary,
                    n_steps, harmonics, max_points, n_r, n_theta, json_output, out,
                    meniscus_lag_scale=None, meniscus_lag=False, inlet_layer="uniform-thickness"):
    """Run the analysis of the CLI's options, write --out and print JSON or text.

    Returns
    -------
    dict
        The JSON summary (``hopf``, ``branch``, ``folds``, ``hysteresis``, ``linear``,
        ``model_linear``, ``scanned_range``, ``scan_ends``, ``hopf_meniscus_lag`` with
        ``--meniscus-lag-scale``, ``meniscus_lag`` (the nonlinear model's fill states with
        ``--meniscus-lag``, else null), ``warnings``, ``inputs``, ``files``).
    """
    from thrustdyn.studies.self_excited import (
        PARAMETERS, BaseInputs, build, parse_vary, self_excited_analysis,
    )

    check_out(out)  # before the analysis: a bad folder is refused before any work
    check_inlet_layer(inlet_layer)
    parameter, lo, hi = parse_vary(vary)
    inputs = BaseInputs(bearing=bearing, clearance_um=clearance_um, flow_l_min=flow_l_min,
                        load_kN=load_kN, inlet_C=inlet_C, speed_rpm=speed_rpm,
                        lubrication=lubrication, inlet_layer=inlet_layer,
                        pivot_damping_N_m_s_rad=pivot_damping,
                        pivot_friction_arm_m=friction_arm_m, friction_rate_rad_s=friction_rate,
                        rotor_mass_kg=rotor_mass_kg, n_r=n_r, n_theta=n_theta,
                        meniscus_lag_scale=(1.0 if meniscus_lag_scale is None
                                            else meniscus_lag_scale) if meniscus_lag else None)
    from thrustdyn.studies.self_excited import _dissipation

    _dissipation(inputs)  # negative damping or friction: InputError before any solve
    result = self_excited_analysis(inputs, parameter, lo, hi, n_steps=n_steps,
                                   harmonics=harmonics, max_points=max_points)
    if meniscus_lag_scale is not None:
        from thrustdyn.studies.self_excited import fill_lag_hopf_points

        # over the part the nonlinear scan covered (beyond it the films may not exist)
        lagged = fill_lag_hopf_points(inputs, parameter, *result.scan.scanned_range,
                                      time_constant_scale=meniscus_lag_scale, n_steps=n_steps)
    b, linear = build(inputs)
    summary = result.to_dict()
    flow_text = "flooded" if flow_l_min is None else f"{flow_l_min:g} l/min"
    summary["warnings"] = (operating_point_checks(b, linear.operating_point,
                                                  f"{bearing} at {load_kN:g} kN")
                           + list(result.warnings))
    if meniscus_lag_scale is not None:
        summary["hopf_meniscus_lag"] = [h.as_record() for h in lagged]
    summary["meniscus_lag"] = None
    if meniscus_lag:
        from thrustdyn.pad.dynamics import pad_fill_lag

        taus, states = {}, 0
        for st in linear.operating_point.sides:  # the start value's (the model's, per value)
            fill = pad_fill_lag(st.geometry, b.lubricant, st.solution, b.pad_options)
            if fill is not None:
                taus[st.side] = inputs.meniscus_lag_scale * fill.time_constant_s
                states += st.n_pads * fill.n_states
        summary["meniscus_lag"] = {"time_constant_scale": inputs.meniscus_lag_scale,
                                   "time_constants_s": taus, "fill_states": states}
        if not taus:
            summary["warnings"].append("--meniscus-lag: no side is starved at the start value, "
                                       "so no fill is lagged (the quasi-static model)")
    summary["inputs"] = {"bearing": bearing, "clearance_um": clearance_um,
                         "flow_l_min": flow_l_min, "lubrication": lubrication,
                         "inlet_layer": inlet_layer,
                         "load_kN": load_kN, "speed_rpm": speed_rpm, "inlet_C": inlet_C,
                         "pivot_damping_N_m_s_rad": pivot_damping,
                         "pivot_friction_arm_m": friction_arm_m,
                         "friction_rate_rad_s": friction_rate, "rotor_mass_kg": rotor_mass_kg,
                         "vary": vary, "harmonics": harmonics,
                         "meniscus_lag_scale": meniscus_lag_scale,
                         "meniscus_lag": bool(meniscus_lag)}
    if out is not None:
        import matplotlib.pyplot as plt
        import numpy as np

        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.limit_cycle import plot_limit_cycles

        folder = prepare_out(out)
        files = [save_dataset(result.scan.to_dataset().assign_attrs(
            **warnings_attrs(summary["warnings"]), parameter=parameter),
            folder / "hopf_scan.nc")]
        for i, branch in enumerate(result.branches):
            files.append(save_dataset(branch.to_dataset(), folder / f"limit_cycle_{i}.nc"))
        note = None
        if not result.scan.points:
            growth = result.scan.critical_growth_rate_1_s
            state = ("stable throughout" if np.all(growth < 0) else "unstable throughout"
                     if np.all(growth > 0) else "not followed over all of it")
            a, b = result.scan.scanned_range
            where = ("this range" if not result.scan.ends else
                     f"{a:g}..{b:g} (the static state was not followed beyond)")
            note = f"no Hopf point in {where}: the static state is {state}"
        fig = plot_limit_cycles(result.branches, result.scan.points, PARAMETERS[parameter],
                                f"Limit cycles of the collar and pads: {bearing}, "
                                f"{clearance_um:g} µm, {flow_text}, "
                                f"{'start ' if parameter == 'load-kN' else ''}{load_kN:g} kN"
                                + (f"\nwith the meniscus lag (τ × {inputs.meniscus_lag_scale:g})"
                                   if meniscus_lag else ""),
                                parameter_range=(lo, hi), note=note)
        fig.savefig(folder / "limit_cycles.png", dpi=120)
        plt.close(fig)
        files.append(folder / "limit_cycles.png")
        summary["files"] = [str(f) for f in files]
    if json_output:
        emit_json(summary)
        return summary
    lag = summary["meniscus_lag"]
    if lag is not None:
        from thrustdyn.units import s_to_ms

        taus = ", ".join(f"{k} {s_to_ms(v):.3g} ms" for k, v in lag["time_constants_s"].items())
        typer.echo(f"nonlinear model with the meniscus lag (tau x {lag['time_constant_scale']:g}"
                   f"{': ' + taus if taus else ': no starved side'}; "
                   f"{lag['fill_states']} fill states)")
    typer.echo(f"{bearing}, cl {clearance_um:g} µm, {flow_text}, {load_kN:g} kN: "
               f"linear least damped {summary['linear']['frequency_Hz']:.2f} Hz, zeta = "
               f"{summary['linear']['damping_ratio']:.4g} (nonlinear model's Jacobian "
               f"{summary['model_linear']['frequency_Hz']:.2f} Hz, "
               f"{summary['model_linear']['damping_ratio']:.4g})")
    scanned = result.scan.scanned_range
    if not summary["hopf"]:
        typer.echo(f"no Hopf point in {parameter} {scanned[0]:g}..{scanned[1]:g}"
                   + (f" (asked {lo:g}..{hi:g}: the static state ends)" if result.scan.ends
                      else ""))
    for h in summary["hopf"]:
        typer.echo(f"Hopf point: {parameter} = {h['value']:.6g}, {h['frequency_Hz']:.2f} Hz, "
                   f"{h['criticality']}")
    for h in summary.get("hopf_meniscus_lag", []):
        typer.echo(f"linear model with the meniscus lag (tau x {h['time_constant_scale']:g}): "
                   f"Hopf point {parameter} = {h['value_lagged']:.6g}, "
                   f"{h['frequency_lagged_Hz']:.2f} Hz (without the lag "
                   f"{h['value_quasi_static']:.6g}, {h['frequency_quasi_static_Hz']:.2f} Hz)")
    for f in summary["folds"]:
        typer.echo(f"fold of cycles: {parameter} = {f['value']:.6g}, {f['frequency_Hz']:.2f} Hz, "
                   f"amplitude {f['amplitude_um']:.3g} µm")
    for rec in summary["branch"]:
        typer.echo(f"  {rec['value']:10.5g} {rec['frequency_Hz']:9.3f} Hz "
                   f"{rec['amplitude_um']:9.4g} µm {'stable' if rec['stable'] else 'unstable'}")
    for f in summary.get("files", []):
        typer.echo(f"wrote {f}")
    return summary


def register(app: typer.Typer) -> None:
    """Add the ``limit-cycle`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The command-line application.
    """
    @app.command("limit-cycle")
    def limit_cycle_command(
        bearing: str = typer.Option("decamillo-2", "--bearing", help="Named pad set (both sides)."),
        clearance_um: float = typer.Option(600.0, "--clearance-um", help="Total axial float [µm]."),
        flow_l_min: Optional[float] = FLOW_OPTION,
        lubrication: str = LUBRICATION_OPTION,
        inlet_layer: str = INLET_LAYER_OPTION,
        load_kN: float = typer.Option(2.0, "--load-kN",
                                      help="Net static thrust [kN] (the start value of a load scan)."),
        speed_rpm: float = typer.Option(14000.0, "--speed-rpm", help="Shaft speed [rpm]."),
        inlet_C: float = typer.Option(55.0, "--inlet-C", help="Oil inlet temperature [°C]."),
        pivot_damping: float = typer.Option(
            0.0, "--pivot-damping-N-m-s-rad",
            help="Viscous pivot damping of each pad tilt [N·m·s/rad] (default 0: assumption)."),
        friction_arm_m: float = typer.Option(
            0.0, "--pivot-friction-arm-m",
            help="Pivot friction arm mu*r_c [m]: torque mu*r_c*W*tanh(rate/width) (default 0: "
                 "assumption)."),
        friction_rate: float = typer.Option(
            1.0e-3, "--pivot-friction-width-rad-s",
            help="Regularisation width of the pivot friction [rad/s]."),
        rotor_mass_kg: float = typer.Option(213.0, "--rotor-mass-kg",
                                            help="Axial rotor mass at the collar [kg]."),
        vary: str = typer.Option(
            "load-kN:0:10", "--vary",
            help="NAME:lo:hi, NAME one of load-kN, clearance-um, pivot-damping-N-m-s-rad, "
                 "flow-l-min, inlet-C, speed-rpm; the range must bracket the start value."),
        n_steps: int = typer.Option(10, "--n-steps", help="Scan intervals of the Hopf search."),
        harmonics: int = typer.Option(5, "--harmonics", help="Harmonics of the cycles."),
        max_points: int = typer.Option(60, "--max-points", help="Points per branch."),
        n_r: int = typer.Option(21, "--n-r", help="Pad grid nodes in r."),
        n_theta: int = typer.Option(31, "--n-theta", help="Pad grid nodes in θ."),
        meniscus_lag_scale: Optional[float] = typer.Option(
            None, "--meniscus-lag-scale",
            help="Also locate the Hopf points of the linear model with the starved pads' "
                 "lagged inlet fill, its time constant times this factor (1: the meniscus's "
                 "transport time); JSON key hopf_meniscus_lag. With --meniscus-lag, also the "
                 "scale of the nonlinear model's lag."),
        meniscus_lag: bool = typer.Option(
            False, "--meniscus-lag",
            help="The nonlinear model carries each starved pad's inlet fill as a first-order "
                 "state (time constant: the meniscus's transport time, times "
                 "--meniscus-lag-scale if given): Hopf points, criticality and cycles with "
                 "the lag; JSON key meniscus_lag."),
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Hopf points (super/subcritical) and limit cycles (amplitude at the axial probe,
        frequency, Floquet stability, folds) of the collar with every pad along one parameter.
        Example: thrustdyn limit-cycle --bearing decamillo-2 --clearance-um 600
        --flow-l-min 1500 --vary pivot-damping-N-m-s-rad:0:8 --json."""
        result = run_guarded(run_limit_cycle, bearing, clearance_um, flow_l_min, lubrication,
                             load_kN, speed_rpm, inlet_C, pivot_damping, friction_arm_m,
                             friction_rate, rotor_mass_kg, vary, n_steps, harmonics, max_points,
                             n_r, n_theta, json_output, out,
                             meniscus_lag_scale=meniscus_lag_scale,
                             meniscus_lag=meniscus_lag, inlet_layer=inlet_layer)
        conclude(result["warnings"], strict)
