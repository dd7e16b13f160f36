"""`thrustdyn pad`: one pad of a named bearing at an operating point (maps, scalars)."""

from __future__ import annotations

import math
from pathlib import Path

import typer

from thrustdyn.cli.common import (
    FLOW_OPTION,
    errors_as_typed,
    FLOW_SPLIT_OPTION,
    JSON_OPTION,
    OUT_OPTION,
    INLET_LAYER_OPTION,
    LUBRICATION_OPTION,
    STRICT_OPTION,
    check_flow_split,
    check_inlet_layer,
    check_out,
    conclude,
    emit_json,
    prepare_out,
    run_guarded,
    warnings_attrs,
)
from thrustdyn.units import rad_to_deg

HOUSING_LOSS_OPTION = typer.Option(
    0.0, "--housing-heat-loss-W",
    help="Heat a flooded housing loses to its surroundings, per bearing side [W] (0: insulated).")


def _solve(bearing, lubricant, load_kN, film_um, speed_rpm, inlet_temperature_C, isothermal, turbulent,
           n_r, n_theta, carry_over, min_film_um, wall_htc, flow_l_min=None, flow_split_direct=None,
           lubrication="directed", housing_heat_loss_W=0.0, inlet_layer="uniform-thickness"):
    from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError, SupplyTooSmallError
    from thrustdyn.pad import PadSolverOptions, solve_pad_film, solve_pad_load
    from thrustdyn.case import build_bearing, build_lubricant, build_pad_geometry
    from thrustdyn.units import celsius_to_kelvin, kn_to_n, m3_s_to_l_min, rpm_to_rad_s, um_to_m

    if (load_kN is None) == (film_um is None):
        raise InputError("--load-kN/--film-um", (load_kN, film_um), "give exactly one of them")
    geometry = build_pad_geometry(bearing)
    oil = build_lubricant(lubricant)
    options = PadSolverOptions(
        n_r=n_r, n_theta=n_theta, thermal=not isothermal, turbulent=turbulent,
        carry_over=carry_over, min_film_m=um_to_m(min_film_um), wall_heat_transfer_W_m2K=wall_htc,
    )
    from thrustdyn.pad import LUBRICATIONS, OilSupply

    supply = None
    if lubrication not in LUBRICATIONS:
        raise InputError("--lubrication", lubrication, f"unknown arrangement; one of {LUBRICATIONS}")
    check_inlet_layer(inlet_layer)
    check_flow_split(flow_l_min, flow_split_direct)
    if flow_l_min is not None:
        if not (math.isfinite(flow_l_min) and flow_l_min >= 0):
            raise InputError("--flow-l-min", flow_l_min, "the oil supply must be finite and >= 0 l/min")
        # the bearing's flow split between its sides (equally unless stated): the solved side is
        # the direct (thrust-loaded) one; its supply does not depend on the float (placeholder)
        split = dict(flow_split_direct=flow_split_direct) if flow_split_direct is not None else {}
        supply = build_bearing(bearing, clearance_um=1.0, speed_rpm=speed_rpm,
                               inlet_temperature_C=inlet_temperature_C, lubricant=oil,
                               flow_l_min=flow_l_min, lubrication=lubrication,
                               inlet_layer=inlet_layer, **split).side_supply("direct")
        if housing_heat_loss_W:
            supply = OilSupply(**{**supply.model_dump(), "housing_heat_loss_W": housing_heat_loss_W})
    run = dict(speed_rad_s=rpm_to_rad_s(speed_rpm), inlet_temperature_K=celsius_to_kelvin(inlet_temperature_C),
               options=options, supply=supply)
    if load_kN is not None and not load_kN > 0:
        raise InputError("--load-kN", load_kN, "must be > 0")
    if film_um is not None and not film_um > 0:
        raise InputError("--film-um", film_um, "must be > 0")
    try:
        if load_kN is not None:
            sol = solve_pad_load(geometry, oil, load_N=kn_to_n(load_kN) / geometry.n_pads, **run)
        else:
            sol = solve_pad_film(geometry, oil, film_m=um_to_m(film_um), **run)
    except (ConvergenceError, FilmClosureError, InputError) as error:
        if not isinstance(error, SupplyTooSmallError) or supply is None:
            if isinstance(error, InputError) and error.field == "inlet_temperature_C":
                raise InputError("--inlet-C", inlet_temperature_C, error.reason) from None
            cold = oil.too_viscous(run["inlet_temperature_K"], f"the pad solver failed ({error})")
            if cold is not None and not isinstance(error, InputError):
                raise InputError("--inlet-C", inlet_temperature_C, cold.reason) from None
            # the option as given (the side's load in kN, not the pad's in N; °C, rpm, µm),
            # the internal SI value after it (cli.common.errors_as_typed, as every command)
            typed = {"load_N": ("--load-kN", load_kN, "per pad"),
                     "film_m": ("--film-um", film_um, ""),
                     "inlet_temperature_K": ("--inlet-C", inlet_temperature_C, ""),
                     "speed_rad_s": ("--speed-rpm", speed_rpm, "")}
            if isinstance(error, InputError) and error.field in typed:
                if error.field == "inlet_temperature_K" and not error.value > 0:
                    error = InputError(error.field, error.value,
                                       "must be finite and above absolute zero (-273.15 °C)")
                with errors_as_typed(typed):
                    raise error
            if cold is not None:
                raise InputError("--inlet-C", inlet_temperature_C, cold.reason) from None
            if isinstance(error, FilmClosureError) and error.what == "load_N":
                raise FilmClosureError("--load-kN", load_kN, detail=(
                    f"the {geometry.n_pads} pads carry it only with a film below the smallest "
                    f"admissible one (--min-film-um = {min_film_um:g} µm)")) from None
            if isinstance(error, FilmClosureError) and error.what == "film_m":
                raise FilmClosureError("--film-um", film_um, detail=(
                    f"below the smallest admissible film (--min-film-um = {min_film_um:g} "
                    "µm)")) from None
            raise
        # the user's units: the side's flow, the load or film asked, then the pad layer's why
        side_l_min = m3_s_to_l_min(supply.flow_per_pad_m3_s(geometry.n_pads) * geometry.n_pads)
        at = f"{load_kN:g} kN" if load_kN is not None else f"a {film_um:g} µm pivot film"
        raise InputError("--flow-l-min", flow_l_min, (
            f"the supply is too small for a film on the direct side of {geometry.name} at {at}: "
            f"{side_l_min:.4g} l/min to that side ({_why_no_film(error.facts, geometry)})")) from None
    return geometry, oil, options, sol


def _why_no_film(facts, geometry) -> str:
    """Why a supply forms no film, in the user's units (the pad layer's SupplyTooSmallError)."""
    from thrustdyn.units import m_to_um, n_to_kn

    if "saturated_film_m" in facts:
        return (f"it fills a flat gap of {m_to_um(facts['saturated_film_m']):.4g} µm only, below "
                f"the smallest admissible film {m_to_um(facts['min_film_m']):.4g} µm, at any load or "
                "pivot film")
    if "lightest_load_N" in facts:
        return (f"its starved branch, followed down in the load, ends at a fold near "
                f"{n_to_kn(facts['lightest_load_N'] * geometry.n_pads):.3g} kN on the side (a "
                f"{m_to_um(facts['film_pivot_m']):.4g} µm pivot film): no lighter starved film was "
                "found; more oil, or --lubrication flooded-housing, gives a film")
    return "no starved film equilibrium carries it"


def _limits(max_temperature_C, min_film_check_um):
    from thrustdyn.pad import DesignLimits

    return DesignLimits(max_temperature_C=max_temperature_C, min_film_um=min_film_check_um)


def _summary(geometry, oil, sol, inputs, limits, options) -> dict:
    from thrustdyn.pad import design_checks
    from thrustdyn.units import (
        kelvin_to_celsius, m3_s_to_l_min, m_to_um, n_to_kn, pa_to_mpa, rad_to_mrad, w_to_kw,
    )

    s = sol
    return {
        "inputs": inputs,
        "n_pads": geometry.n_pads,
        "side_load_kN": n_to_kn(s.load_N * geometry.n_pads),
        "pad_load_N": s.load_N,
        "film_pivot_um": m_to_um(s.film_pivot_m),
        "h_min_um": m_to_um(s.h_min_m),
        "h_max_um": m_to_um(s.h_max_m),
        "pitch_mrad": rad_to_mrad(s.pitch_rad),
        "roll_mrad": rad_to_mrad(s.roll_rad),
        "p_max_MPa": pa_to_mpa(s.p_max_Pa),
        "T_max_C": kelvin_to_celsius(s.T_max_K),
        "T_outlet_C": kelvin_to_celsius(s.T_mean_outlet_K),
        # what the pads breathe: the bath of a flooded housing (else the supply), and the
        # leading-edge mix with the carry-over
        "pad_inlet_temperature_C": kelvin_to_celsius(s.inlet_temperature_K),
        "leading_edge_temperature_C": kelvin_to_celsius(s.leading_edge_temperature_K),
        "supply_temperature_C": kelvin_to_celsius(s.inlet_temperature_K if s.supply_temperature_K is None
                                                  else s.supply_temperature_K),
        "carry_over": options.carry_over,
        "Re_max": s.Re_max,
        "power_loss_pad_W": s.power_loss_W,
        "power_loss_side_kW": w_to_kw(s.power_loss_W * geometry.n_pads),
        "leading_edge_flow_pad_l_min": m3_s_to_l_min(s.flow_m3_s),
        "flow_demand_l_min": m3_s_to_l_min(s.flow_demand_m3_s),
        "flow_demand_side_l_min": m3_s_to_l_min(s.flow_demand_m3_s * geometry.n_pads),
        "supply_flow_pad_l_min": None if s.supply_flow_m3_s is None else m3_s_to_l_min(s.supply_flow_m3_s),
        "inlet_fill_fraction": s.inlet_fill_fraction,
        "inlet_layer_um": None if s.inlet_layer_m is None else m_to_um(s.inlet_layer_m),
        "side_leakage_pad_l_min": m3_s_to_l_min(s.side_flow_m3_s),
        "trailing_flow_pad_l_min": m3_s_to_l_min(s.trailing_flow_m3_s),
        "wetted_arc_deg": rad_to_deg(s.wetted_arc_rad),
        "wetted_arc_fraction": s.wetted_arc_rad / geometry.pad_angle_rad,
        "squeeze_coefficient_pad_N_s_m": s.squeeze_coefficient_N_s_m,
        "moment_residual_Nm": s.moment_residual_Nm,
        "thermal": s.thermal,
        "turbulent": s.turbulent,
        "iterations": s.iterations,
        "grid": list(s.pressure_Pa.shape),
        "warnings": design_checks(s, limits, options.turbulence_onset_reynolds, lubricant=oil),
    }


def register(app: typer.Typer) -> None:
    """Add the ``pad`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("pad")
    def pad(
        bearing: str = typer.Option("decamillo-1", "--bearing", help="Named bearing side (decamillo-1, decamillo-2)."),
        load_kN: float = typer.Option(None, "--load-kN", help="Load of the whole bearing side, in kN (shared equally by its pads; the paper's Figs. 8-9 use 10 kN)."),
        film_um: float = typer.Option(None, "--film-um", help="Film at the pivot [µm] instead of a load."),
        speed_rpm: float = typer.Option(14000.0, "--speed-rpm", help="Collar speed, in rpm."),
        inlet_temperature_C: float = typer.Option(55.0, "--inlet-C", help="Oil inlet temperature [°C]."),
        lubricant: str = typer.Option("ISO VG32", "--lubricant", help="Named lubricant."),
        isothermal: bool = typer.Option(False, "--isothermal", help="No energy equation (viscosity at inlet temperature)."),
        turbulent: bool = typer.Option(False, "--turbulent", help="Ng–Pan turbulent film (laminar below Re 1000, full above 2000)."),
        n_r: int = typer.Option(21, "--n-r", help="Grid nodes in r (edges included)."),
        n_theta: int = typer.Option(31, "--n-theta", help="Grid nodes in θ (edges included)."),
        carry_over: float = typer.Option(0.0, "--carry-over", help="Hot-oil carry-over coefficient (0..1)."),
        min_film_um: float = typer.Option(2.0, "--min-film-um", help="Smallest admissible film [µm]."),
        wall_htc: float = typer.Option(0.0, "--wall-htc-W-m2K", help="Film-to-walls heat transfer coefficient, in W/(m² K) (0: adiabatic)."),
        max_temperature_C: float = typer.Option(130.0, "--max-temperature-C", help="Pad temperature limit for the design checks [°C] (130: white metal)."),
        min_film_check_um: float = typer.Option(10.0, "--min-film-check-um", help="Minimum film for the design checks [µm]."),
        flow_l_min: float = FLOW_OPTION,
        flow_split_direct: float = FLOW_SPLIT_OPTION,
        lubrication: str = LUBRICATION_OPTION,
        inlet_layer: str = INLET_LAYER_OPTION,
        housing_heat_loss_W: float = HOUSING_LOSS_OPTION,
        json_output: bool = JSON_OPTION,
        out: Path = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Solve one pad (THD, free tilt): pressure, temperature and flow-regime maps, load,
        films, power loss. Example: thrustdyn pad --bearing decamillo-1 --load-kN 10
        --speed-rpm 14000 --inlet-C 55."""
        inputs = dict(bearing=bearing, load_kN=load_kN, film_um=film_um, speed_rpm=speed_rpm,
                      inlet_temperature_C=inlet_temperature_C, lubricant=lubricant, isothermal=isothermal,
                      turbulent=turbulent, n_r=n_r, n_theta=n_theta, carry_over=carry_over,
                      min_film_um=min_film_um, wall_htc_W_m2K=wall_htc,
                      max_temperature_C=max_temperature_C, min_film_check_um=min_film_check_um,
                      flow_l_min=flow_l_min, flow_split_direct=flow_split_direct,
                      lubrication=lubrication, housing_heat_loss_W=housing_heat_loss_W,
                      inlet_layer=inlet_layer)
        run_guarded(check_out, out)
        geometry, oil, options, sol = run_guarded(
            _solve, bearing, lubricant, load_kN, film_um, speed_rpm, inlet_temperature_C, isothermal,
            turbulent, n_r, n_theta, carry_over, min_film_um, wall_htc, flow_l_min,
            flow_split_direct, lubrication, housing_heat_loss_W, inlet_layer)
        limits = run_guarded(_limits, max_temperature_C, min_film_check_um)
        summary = _summary(geometry, oil, sol, inputs, limits, options)
        run_guarded(_write, summary, geometry, oil, options, sol, out)
        if json_output:
            emit_json(summary)
        else:
            for key, value in summary.items():
                if key in ("inputs", "files", "warnings"):
                    continue
                typer.echo(f"{key:32s} {value:.6g}" if isinstance(value, float)
                           else f"{key:32s} {value}")
            for f in summary.get("files", []):
                typer.echo(f"wrote {f}")
        conclude(summary["warnings"], strict)


def _write(summary, geometry, oil, options, sol, out):
    folder = prepare_out(out)
    if folder is not None:
        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.pad_maps import plot_pad_maps, plot_pad_profiles
        from thrustdyn.plots.save import save_figure

        ds = sol.to_dataset()
        ds.attrs.update(bearing=geometry.name, lubricant=oil.name, n_pads=geometry.n_pads,
                        **warnings_attrs(summary["warnings"]))
        files = [save_dataset(ds, folder / "pad.nc")]
        for name, fig in (("pad_maps.png", plot_pad_maps(sol, onset_reynolds=options.turbulence_onset_reynolds,
                                                          full_reynolds=options.turbulence_full_reynolds)),
                          ("pad_profiles.png", plot_pad_profiles(sol))):
            files.append(save_figure(fig, folder / name, dpi=130))
        summary["files"] = [str(f) for f in files]
