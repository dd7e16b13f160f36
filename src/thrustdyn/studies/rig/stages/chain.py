"""Stage chain: linearised modes of the axial chain (case [chain] or the rig preset) and the
support/pivot stiffness study (issue 6; beyond the paper's one-mass model)."""

from __future__ import annotations

from pathlib import Path

from thrustdyn.studies.rig.report import _fig_section, _table_section


def compute(sim, folder: Path):
    from thrustdyn.bearing.pivot import RigidPivot, make_pivot
    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.models.axial.chain_spec import film_pivots
    from thrustdyn.plots.chain import plot_chain_modes, plot_chain_stiffness
    from thrustdyn.studies.case_system import case_bearing_laws
    from thrustdyn.studies.chain_stiffness import (
        case_chain,
        case_chain_spec,
        chain_stiffness_study,
    )

    case = sim.case
    names = [b.name for b in case.bearings]
    spec = case_chain_spec(case, rig_chain=True)
    rigid_laws = sim.laws(case)
    pivots = film_pivots(spec, names)
    if any(not isinstance(make_pivot(p), RigidPivot) for p in pivots.values()):
        laws = case_bearing_laws(case, n_positions=sim.n_positions, workers=sim.workers,
                                 cache_dir=sim.cache_dir, pivots=pivots)
    else:
        laws = rigid_laws
    chain = case_chain(case, laws, spec)
    modes = linear_modes_at(chain, chain.equilibrium_state)
    one_chain = case_chain(case, rigid_laws, None)
    one = linear_modes_at(one_chain, one_chain.equilibrium_state)
    c = sim.settings.chain
    study = chain_stiffness_study({n: rigid_laws[n] for n in names},
                                  shaft_mass_kg=case.rotor.mass_kg,
                                  static_load_N=case.operating.static_load_kN * 1e3,
                                  support_stiffness_N_m=c.support_stiffness_N_m,
                                  pivot_stiffness_N_m=c.pivot_stiffness_N_m)
    files = [sim.save(modes.to_dataset(), folder, "chain_modes.nc"),
             sim.save(one.to_dataset(), folder, "one_mass_modes.nc"),
             sim.save(study.to_dataset(), folder, "chain_stiffness.nc")]
    kind = "case [chain] table" if case.chain is not None else "rig chain preset (assumed values C1-C6)"
    fig = sim.figure(plot_chain_modes(modes, f"Axial modes of the chain ({kind})"), folder,
                      "chain_modes.png")
    files.append(fig)
    sections = [_fig_section(
        "Axial chain modes", f"Linearised axial modes of the chain (shaft, housings, loader, "
        f"support: {kind}) at the static equilibrium: frequency, damping ratio and shape "
        f"(no paper figure: the paper's model is the one-mass case).", fig)]
    fig = sim.figure(plot_chain_stiffness(study), folder, "chain_stiffness.png")
    files.append(fig)
    sections.append(_fig_section(
        "Which stiffness does the shaft see?", "Shaft-mode natural frequency (and the "
        "stiffness m·ω² it means) and damping ratio vs the support stiffness of bearing #2, "
        "one curve per pad pivot stiffness; the rigid one-mass model dashed (no paper "
        "figure).", fig))
    rows = [["model", "mode", "f_n [Hz]", "ζ", "overdamped", "shape"]]
    for label, m in (("chain", modes), ("one-mass", one)):
        for j, rec in enumerate(m.as_records()):
            shape = ", ".join(f"{k} {v:+.3f}" for k, v in rec["shape"].items())
            rows.append([label, j + 1, rec["natural_frequency_Hz"], rec["damping_ratio"],
                         "yes" if rec["overdamped"] else "no", shape])
    sections.append(_table_section("Axial modes", "Chain and one-mass model (computed).",
                                   rows))
    summary = {"chain": kind, "dof": list(modes.dof_names),
               "natural_frequency_Hz": modes.natural_frequency_Hz,
               "damping_ratio": modes.damping_ratio,
               "one_mass_natural_frequency_Hz": one.natural_frequency_Hz,
               "one_mass_damping_ratio": one.damping_ratio,
               "rigid_frequency_Hz": study.rigid_frequency_Hz}
    return summary, files, sections
