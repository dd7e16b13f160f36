"""`thrustdyn modes`: linearised axial modes of the case's chain at its static equilibrium.

Mirrors thrustdyn.solvers.linear.linear_modes_at(build_chain(...)). The chain is the case's [chain]
table; without one, the paper's one-mass model (bearings on rigid supports and loader), or the
rig chain preset with ``--rig-chain`` (assumed values: parameter_sets/rig_chain.py).
"""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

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
    prepare_out,
    run_guarded,
    warnings_attrs,
)
from thrustdyn.units import kn_to_n, m_to_um


def _laws(case, spec, progress: bool, **curve_options):
    """Bearing laws of the case (BearingCurves, cached by the bearing layer)."""
    from thrustdyn.case import case_bearing_laws, film_pivots

    pivots = film_pivots(spec, [b.name for b in case.bearings]) if spec is not None else None
    return case_bearing_laws(case, pivots=pivots, progress=progress, **curve_options)


def face_record(chain, face) -> dict:
    """JSON record of the modes with the collar resting on a face of a dead band.

    Parameters
    ----------
    chain : AxialChain
        The chain.
    face : BandFace
        The face (``models.axial.dead_band``).

    Returns
    -------
    dict
        ``face`` ("direct" or "reverse"), ``bearing``, ``position_um`` (its collar position at
        the band edge), ``film_stiffness_N_m`` and ``film_damping_N_s_m`` (the face's law
        there), ``modes`` (records as the top-level ones), ``undamped_frequency_Hz`` and
        ``non_oscillating_decay_rate_1_s``.
    """
    from thrustdyn.solvers.linear import linear_modes_at

    modes = linear_modes_at(chain, face.state_m)
    law = next(link.law for link in chain.film_links if link.name == face.bearing)
    return {"face": face.face, "bearing": face.bearing, "position_um": face.position_um,
            "film_stiffness_N_m": float(-law.force(face.position_m)[1]),
            "film_damping_N_s_m": float(law.damping(face.position_m)[0]),
            "modes": modes.as_records(),
            "undamped_frequency_Hz": modes.undamped_frequency_Hz.tolist(),
            "non_oscillating_decay_rate_1_s": modes.non_oscillating_decay_rate_1_s.tolist()}


def _echo_modes(records) -> None:
    for j, rec in enumerate(records):
        shape = ", ".join(f"{k} {v:+.3f}" for k, v in rec["shape"].items())
        tag = " (overdamped)" if rec["overdamped"] else ""
        zeta = rec["damping_ratio"]
        if zeta is None:  # a free motion left at a face of a dead-band set: λ = 0 twice
            zeta, tag = "-", " (free motion, λ = 0)"
        else:
            zeta = f"{zeta:.4f}"
        typer.echo(f"  {j:>4} {rec['natural_frequency_Hz']:>10.2f} "
                   f"{rec['damped_frequency_Hz']:>10.2f} "
                   f"{zeta:>8}  {shape}{tag}")


def run_stiffness_sweep(case, laws, load, out, result):
    """The rig chain study (studies/chain_stiffness.py) on the case's two bearings.

    Support stiffness from 1e7 to 1e11 N/m (17 values, geometric).

    Parameters
    ----------
    case : Case
        The case.
    laws : Mapping[str, AxialForceLaw]
        Bearing name -> force law.
    load : float or None
        Static load [N] (None: the case's).
    out : Path or None
        Folder for chain_stiffness.nc and chain_stiffness.png.
    result : dict
        Updated in place: ``stiffness_study`` (support and pivot stiffness [N/m], natural
        frequency [Hz], damping ratio, effective stiffness [N/m], rigid frequency [Hz] and
        damping ratio) and ``files``.

    Returns
    -------
    ChainStiffnessSweep
    """
    import numpy as np

    from thrustdyn.studies.chain_stiffness import chain_stiffness_sweep

    study = chain_stiffness_sweep(
        {b.name: laws[b.name] for b in case.bearings}, shaft_mass_kg=case.rotor.mass_kg,
        static_load_N=kn_to_n(case.operating.static_load_kN) if load is None else load,
        support_stiffness_N_m=np.geomspace(1e7, 1e11, 17))
    result["stiffness_study"] = {
        "support_stiffness_N_m": study.support_stiffness_N_m,
        "pivot_stiffness_N_m": [None if not np.isfinite(k) else k
                                for k in study.pivot_stiffness_N_m],
        "natural_frequency_Hz": study.natural_frequency_Hz,
        "damping_ratio": study.damping_ratio,
        "effective_stiffness_N_m": study.effective_stiffness_N_m,
        "rigid_frequency_Hz": study.rigid_frequency_Hz,
        "rigid_damping_ratio": study.rigid_damping_ratio,
    }
    if out is not None:
        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.chain import plot_chain_stiffness

        save_dataset(study.to_dataset(), out / "chain_stiffness.nc")
        from thrustdyn.plots.save import save_figure

        save_figure(plot_chain_stiffness(study), out / "chain_stiffness.png", dpi=120)
        result.setdefault("files", []).extend(
            [str(out / "chain_stiffness.nc"), str(out / "chain_stiffness.png")])
    return study


def run_modes(case_name: str, rig_chain: bool, load_kN: float | None, json_output: bool,
              out: Path | None, stiffness_study: bool = False, positions: int = 41,
              workers: int | None = None, resonate_at_Hz: list[float] | None = None,
              flow_l_min: float | None = None,
              flow_split_direct: float | None = None,
              lubrication: str | None = None,
              inlet_layer: str | None = None) -> dict:
    """Linearised axial modes of the case's chain at its static equilibrium.

    Parameters
    ----------
    case_name : str
        Case file or built-in case.
    rig_chain : bool
        Without a [chain] table, use the rig chain preset instead of the one-mass model.
    load_kN : float or None
        Static load [kN] (None: the case's).
    json_output : bool
        Print the result as JSON (else a text table).
    out : Path or None
        Folder for modes.nc, equilibrium.nc, modes.png (and the stiffness study).
    stiffness_study : bool, optional
        Also run :func:`run_stiffness_sweep`.
    positions : int, optional
        Collar positions of the bearing curves.
    workers : int, optional
        Processes for the bearing curves.
    resonate_at_Hz : list of float, optional
        Frequencies f [Hz]: report the stiffness k = m·(2πf)² [N/m] the shaft must see.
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

    Returns
    -------
    dict
        Case, chain kind, static load [N], DOF names, the equilibrium (displacements [m],
        film positions [m], forces [N], stiffness [N/m], smallest film [m]), the mode
        records (natural and damped frequency [Hz], ζ, overdamped, shape), the decay rates of
        the real roots [1/s], the undamped frequencies [Hz]; ``files``, ``stiffness_study`` and
        ``stiffness_to_resonate_N_m`` when asked.
    """
    from thrustdyn.cli.common import progress_enabled
    from thrustdyn.case import case_with_flow, load_case
    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.studies.chain_stiffness import case_chain, case_chain_spec

    from thrustdyn.case import system_design_checks
    from thrustdyn.models.axial.dead_band import dead_band_state

    case = case_with_options(case_with_flow(load_case(case_name), flow_l_min, flow_split_direct, lubrication,
                                                     inlet_layer),
                             {"--load-kN": ("operating.static_load_kN", load_kN)})
    check_out(out)
    spec = case_chain_spec(case, rig_chain)
    laws = _laws(case, spec, progress_enabled(json_output), n_positions=positions, workers=workers)
    load = None if load_kN is None else kn_to_n(load_kN)
    chain = case_chain(case, laws, spec, static_load_N=load)
    modes = linear_modes_at(chain, chain.equilibrium_state)
    eq = chain.equilibrium
    band = dead_band_state(chain)
    result = {
        "case": case.name,
        "chain": "one-mass (rigid supports and loader)" if spec is None else
                 (spec.preset or "explicit"),
        "static_load_N": float(kn_to_n(case.operating.static_load_kN) if load is None else load),
        "dof": list(chain.dof_names),
        "equilibrium": {
            "displacement_m": dict(zip(eq.node_names, eq.displacement_m.tolist())),
            "film_position_m": dict(zip(eq.film_names, eq.film_position_m.tolist())),
            "film_force_N": dict(zip(eq.film_names, eq.film_force_N.tolist())),
            "film_stiffness_N_m": dict(zip(eq.film_names, eq.film_stiffness_N_m.tolist())),
            "min_film_m": eq.min_gap_m,
        },
        "modes": modes.as_records(),
        "non_oscillating_decay_rate_1_s": modes.non_oscillating_decay_rate_1_s.tolist(),
        "undamped_frequency_Hz": modes.undamped_frequency_Hz.tolist(),
        "warnings": system_design_checks(chain, laws, chain.equilibrium_state),
        "dead_band_um": None,
        "faces": None,
    }
    if band is not None:
        result["dead_band_um"] = band.bands_um
        result["faces"] = [face_record(chain, face) for face in band.faces]
        result["warnings"].append(
            "the zero-load static state is a set: the collar floats in the dead band"
            f"{'s' if len(band.bands_m) > 1 else ''} "
            + ", ".join(f"{k} {a:.4g} µm < x < {b:.4g} µm" for k, (a, b) in band.bands_um.items())
            + " where no film carries (the modes at the solved point have zero film stiffness; "
            + ("'faces' gives the modes with the collar resting on each face)" if band.faces
               else "no face of the set is reachable: none computed)"))
    out = prepare_out(out)
    if out is not None:
        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.chain import plot_chain_modes

        found = warnings_attrs(result["warnings"])
        save_dataset(modes.to_dataset().assign_attrs(**found), out / "modes.nc")
        save_dataset(eq.to_dataset().assign_attrs(**found), out / "equilibrium.nc")
        from thrustdyn.plots.save import save_figure

        save_figure(plot_chain_modes(modes, f"Axial modes, {case.name}"), out / "modes.png",
                    dpi=120)
        result["files"] = [str(out / n) for n in ("modes.nc", "equilibrium.nc", "modes.png")]
    study = run_stiffness_sweep(case, laws, load, out, result) if stiffness_study else None
    if resonate_at_Hz:
        from thrustdyn.studies.chain_stiffness import resonance_stiffness_N_m

        result["stiffness_to_resonate_N_m"] = {
            f"{f:g}": float(resonance_stiffness_N_m(f, case.rotor.mass_kg)) for f in resonate_at_Hz}
    if json_output:
        emit_json(result)
    else:
        typer.echo(f"{case.name}: {result['chain']}, static load {result['static_load_N']:.0f} N")
        for name, f in result["equilibrium"]["film_stiffness_N_m"].items():
            typer.echo(f"  {name}: film stiffness {f:.4g} N/m at x = "
                       f"{m_to_um(result['equilibrium']['film_position_m'][name]):.2f} µm")
        typer.echo("  modes (f_n = |λ|/2π natural frequency, f_d = Im λ/2π damped frequency; "
                   "an overdamped mode: f_n = √(λ1λ2)/2π of its two real roots, f_d = 0):")
        typer.echo(f"  {'mode':>4} {'f_n [Hz]':>10} {'f_d [Hz]':>10} {'zeta':>8}  shape")
        _echo_modes(result["modes"])
        for face in result["faces"] or []:
            typer.echo(f"  collar resting on the {face['face']} face of {face['bearing']} "
                       f"(x = {face['position_um']:.2f} µm, film stiffness "
                       f"{face['film_stiffness_N_m']:.4g} N/m):")
            _echo_modes(face["modes"])
        if result["non_oscillating_decay_rate_1_s"]:
            rates = ", ".join(f"{d:.4g}" for d in result["non_oscillating_decay_rate_1_s"])
            typer.echo(f"  non-oscillating roots, decay rate −λ [1/s]: {rates}")
        undamped = ", ".join(f"{f:.2f}" for f in result["undamped_frequency_Hz"])
        typer.echo(f"  undamped natural frequencies [Hz]: {undamped}")
        for f, k in result.get("stiffness_to_resonate_N_m", {}).items():
            typer.echo(f"  to resonate at {f} Hz the shaft ({case.rotor.mass_kg:g} kg) must see "
                       f"k = m·(2πf)² = {k:.4g} N/m")
        if study is not None:
            typer.echo("shaft mode of the rig chain vs support stiffness (rows: pivot per pad):")
            typer.echo("  k_support [N/m]  " + " ".join(f"{k:9.2e}" for k in
                                                        study.support_stiffness_N_m[::4]))
            for kp, fs, zs in zip(study.pivot_stiffness_N_m, study.natural_frequency_Hz,
                                  study.damping_ratio):
                label = "rigid" if kp == float("inf") else f"{kp:.1e}"
                typer.echo(f"  {label:>9} f [Hz] " + " ".join(f"{f:9.1f}" for f in fs[::4]))
                typer.echo(f"  {'':>9} zeta   " + " ".join(f"{z:9.3f}" for z in zs[::4]))
            typer.echo(f"  one-mass (rigid): {study.rigid_frequency_Hz:.1f} Hz, "
                       f"zeta {study.rigid_damping_ratio:.3f}")
    return result


def register(app: typer.Typer) -> None:
    """Add the ``modes`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("modes")
    def modes(
        case: str = typer.Option("decamillo-rig", "--case", help="Case file or built-in case."),
        rig_chain: bool = typer.Option(
            False, "--rig-chain",
            help="Without a [chain] table, use the rig chain preset (assumed housing masses, "
                 "loader and support stiffness) instead of the one-mass model."),
        load_kN: Optional[float] = typer.Option(None, "--load-kN",
                                                help="Static load [kN] (default: the case's)."),
        stiffness_study: bool = typer.Option(
            False, "--stiffness-study",
            help="Also sweep the rig chain's support and pivot stiffness (shaft-mode frequency, "
                 "damping and the stiffness the shaft sees)."),
        positions: int = typer.Option(41, "--positions", help="Collar positions of the bearing curves."),
        workers: Optional[int] = typer.Option(None, "--workers", help="Processes for the bearing curves."),
        resonate_at_Hz: Optional[List[float]] = typer.Option(
            None, "--resonate-at-Hz",
            help="Frequency [Hz] (repeatable): print the stiffness k = m·(2πf)² the shaft must see."),
        flow_l_min: Optional[float] = FLOW_OPTION,
        flow_split_direct: Optional[float] = FLOW_SPLIT_OPTION,
        lubrication: Optional[str] = CASE_LUBRICATION_OPTION,
        inlet_layer: Optional[str] = CASE_INLET_LAYER_OPTION,
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Linearised axial modes (frequency Hz, damping ratio, shape) at the static equilibrium."""
        result = run_guarded(run_modes, case, rig_chain, load_kN, json_output, out,
                             stiffness_study, positions, workers, resonate_at_Hz,
                             flow_l_min=flow_l_min,
                             flow_split_direct=flow_split_direct, lubrication=lubrication,
                             inlet_layer=inlet_layer)
        conclude(result["warnings"], strict)
