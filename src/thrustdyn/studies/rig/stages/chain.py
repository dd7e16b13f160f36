"""Stage chain: linearised modes of the axial chain (case [chain] or the rig preset) and the
support/pivot stiffness sweep (issue 6; beyond the paper's one-mass model). compute() returns
ChainData; figures: thrustdyn.plots.rig_stages.chain_figures; report:
thrustdyn.studies.rig.sections.chain_sections."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.studies.rig.findings import mode_finding, operating_where
from thrustdyn.studies.rig.points import DataFile
from thrustdyn.units import kn_to_n


@dataclass(frozen=True)
class ChainData:
    """The chain stage's result.

    Attributes
    ----------
    from_case : bool
        True when the chain is the case's [chain] table, False for the rig chain preset.
    modes : thrustdyn.solvers.linear.LinearModes
        Linearised modes of the chain at the static equilibrium (frequencies [Hz], ζ, shapes).
    one_mass : LinearModes
        The same for the one-mass model (rigid housings and support).
    sweep : thrustdyn.studies.chain_stiffness.ChainStiffnessSweep
        Shaft mode vs support stiffness [N/m], per pad pivot stiffness [N/m].
    case_name : str
        The run's case.
    where : str
        Its operating point in (load, flow), in words (studies.rig.findings.operating_where).
    """

    from_case: bool
    modes: object
    one_mass: object
    sweep: object
    case_name: str = ""
    where: str = ""

    @property
    def kind(self) -> str:
        """Where the chain comes from, as the report names it."""
        return ("case [chain] table" if self.from_case
                else "rig chain preset (assumed values C1-C6)")

    def datasets(self) -> list[DataFile]:
        """chain_modes.nc, one_mass_modes.nc, chain_stiffness.nc."""
        return [DataFile("chain_modes.nc", self.modes.to_dataset(), {}),
                DataFile("one_mass_modes.nc", self.one_mass.to_dataset(), {}),
                DataFile("chain_stiffness.nc", self.sweep.to_dataset(), {})]

    def summary(self) -> dict:
        """DOFs, natural frequencies [Hz] and damping ratios of both models, rigid frequency
        of the sweep [Hz]."""
        return {"chain": self.kind, "dof": list(self.modes.dof_names),
                "natural_frequency_Hz": self.modes.natural_frequency_Hz,
                "damping_ratio": self.modes.damping_ratio,
                "one_mass_natural_frequency_Hz": self.one_mass.natural_frequency_Hz,
                "one_mass_damping_ratio": self.one_mass.damping_ratio,
                "rigid_frequency_Hz": self.sweep.rigid_frequency_Hz}

    def findings(self) -> list[dict]:
        """The one-mass mode and every chain mode at the case's operating point: a line at
        its damped frequency, or "no resonant line" where it is overdamped (each chain mode
        named by the DOF its shape moves most)."""
        out = []
        source = "case [chain] table" if self.from_case else "rig chain preset, assumed values"
        for model, modes in (("One-mass axial mode", self.one_mass),
                             (f"Chain axial mode ({source})", self.modes)):
            names = list(modes.dof_names)
            for k in range(len(modes.natural_frequency_Hz)):
                dof = names[int(np.argmax(np.abs(modes.shapes[:, k])))]
                out.append(mode_finding(
                    self.case_name, "axial resonance", modes.natural_frequency_Hz[k],
                    modes.damped_frequency_Hz[k], modes.damping_ratio[k],
                    bool(modes.overdamped[k]), self.where, f"{model} moving {dof} most"))
        return out


def compute(sim) -> ChainData:
    """Chain and one-mass modes at the case's operating point, and the support/pivot
    stiffness sweep on the rigid-pivot curves.

    Parameters
    ----------
    sim : RigSimulation
        The run.

    Returns
    -------
    ChainData
    """
    from thrustdyn.bearing.pivot import RigidPivot, make_pivot
    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.case import case_bearing_laws, film_pivots
    from thrustdyn.studies.chain_stiffness import (
        case_chain,
        case_chain_spec,
        chain_stiffness_sweep,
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
    sweep = chain_stiffness_sweep({n: rigid_laws[n] for n in names},
                                  shaft_mass_kg=case.rotor.mass_kg,
                                  static_load_N=kn_to_n(case.operating.static_load_kN),
                                  support_stiffness_N_m=c.support_stiffness_N_m,
                                  pivot_stiffness_N_m=c.pivot_stiffness_N_m)
    return ChainData(case.chain is not None, modes, one, sweep, case.name,
                     operating_where(case))
