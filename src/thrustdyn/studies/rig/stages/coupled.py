"""Stage coupled: the coupled axial–lateral rotor (issue 10; beyond the paper's decoupled axial
and lateral models). Per Table 4 case the classified modes between the band's limits with the
axial probe participation; for the first case the coupled Campbell diagram, probe receptances
and mode shapes; at that case's operating point with a static load (a loaded collar) the
nonlinear responses (harmonic balance, continuation, stability) and the probe spectrum of a time
integration. compute() returns CoupledData; figures: thrustdyn.plots.rig_stages.coupled_figures;
report: thrustdyn.studies.rig.sections.coupled_sections."""

from __future__ import annotations

from dataclasses import dataclass, replace

from thrustdyn.parameter_sets.table4 import TABLE4
from thrustdyn.studies.rig.findings import finding, operating_where
from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_STUDIES
from thrustdyn.units import deg_to_rad, mm_to_m, mrad_to_rad


@dataclass(frozen=True)
class CoupledCase:
    """One Table 4 case of the coupled stage.

    Attributes
    ----------
    study, title : str
        Table 4 key and title.
    bearings : list of str
        Installed bearings (collar order).
    speed_rpm : float
        Shaft speed [rpm].
    analysis : thrustdyn.studies.coupled.CoupledAnalysis
        Its linear analyses (modes, Campbell for the first case only: the others' Campbell
        diagrams have two speeds).
    where : str
        Its operating point in (load, flow), in words (studies.rig.findings.operating_where).
    """

    study: str
    title: str
    bearings: list
    speed_rpm: float
    analysis: object
    where: str = ""

    def findings(self) -> list[dict]:
        """Every oscillating mode in the band: a bending mode (seen on the axial probe through
        the collar tilt) or an axial one, at its damped frequency with its probe
        participation."""
        out = []
        for m in self.analysis.band_modes():
            bending = str(m["kind"]).startswith("bending")
            mechanism = "bending mode via collar tilt" if bending else "axial resonance"
            out.append(finding(
                self.study, m["damped_frequency_Hz"], mechanism, None,
                f"{self.where}, {self.speed_rpm:g} rpm" if self.where else
                f"{self.speed_rpm:g} rpm",
                f"Coupled-model {m['kind']} mode at {m['damped_frequency_Hz']:.1f} Hz "
                f"(ζ = {m['damping_ratio']:.3g}), axial probe participation "
                f"{m['axial_probe_participation']:.3g}."))
        return out


@dataclass(frozen=True)
class CoupledData:
    """The coupled stage's result.

    Attributes
    ----------
    cases : tuple of CoupledCase
        One per Table 4 study (TABLE4_STUDIES order).
    nonlinear : thrustdyn.studies.coupled.CoupledAnalysis
        At the first case's operating point with settings.nonlinear_static_load_kN.
    settings : thrustdyn.studies.rig.settings.CoupledSettings
    bending_check_Hz : dict of str to list of float
        First two bending frequencies of the first case [Hz]: 'coupled' (collar laws),
        'coupled without tilt damping' and 'decoupled' (the lateral model with the collar
        laws' tilting stiffness as springs, studies.table4_tilting.tilting_effect).
    """

    cases: tuple
    nonlinear: object
    settings: object
    bending_check_Hz: dict

    def findings(self) -> list[dict]:
        """CoupledCase.findings() of every Table 4 case."""
        return [f for c in self.cases for f in c.findings()]

    @property
    def first(self):
        """The first Table 4 case's CoupledAnalysis."""
        return self.cases[0].analysis

    def datasets(self) -> list[DataFile]:
        """modes_<study>.nc per case; campbell, receptances of the first case; the nonlinear
        responses and probe spectrum (nonlinear_*.nc, probe_spectrum.nc)."""
        files = [DataFile(f"modes_{c.study}.nc", c.analysis.modes.to_dataset(),
                          {"table4_case": c.title}) for c in self.cases]
        for stem, ds in self.first.datasets().items():
            if stem != "coupled_modes":
                files.append(DataFile(f"{stem}.nc", ds, {"table4_case": self.cases[0].title}))
        for stem, ds in self.nonlinear.datasets().items():
            if stem.startswith("nonlinear_") or stem == "probe_spectrum":
                files.append(DataFile(f"{stem}.nc", ds, {
                    "static_load_kN": self.settings.nonlinear_static_load_kN}))
        return files

    def summary(self) -> dict:
        """Per case: the modes in the band (frequency [Hz], ζ, kind, probe participation); the
        nonlinear responses' peaks and the probe spectrum lines."""
        cases = [{"study": c.study, "case": c.title, "speed_rpm": c.speed_rpm,
                  "bearings": c.bearings, "modes": c.analysis.band_modes()}
                 for c in self.cases]
        s = self.nonlinear.summary()
        return {"cases": cases, "band_Hz": list(self.settings.band_Hz),
                "nonlinear_static_load_kN": self.settings.nonlinear_static_load_kN,
                "nonlinear": s.get("nonlinear", {}), "probe_spectrum": s.get("probe_spectrum"),
                "reduced_dof": s["reduced_dof"], "dof": s["dof"],
                "bending_check_Hz": self.bending_check_Hz}


def compute(sim) -> CoupledData:
    """Coupled modes per Table 4 case, the first case's Campbell diagram and receptances, and
    the nonlinear responses at its operating point under a static load.

    Parameters
    ----------
    sim : RigSimulation
        The run (its bearing curves are reused from the disk cache).

    Returns
    -------
    CoupledData
    """
    from thrustdyn.studies.coupled import CoupledOptions, case_coupled_rotor, coupled_analysis
    from thrustdyn.studies.waterfall_case import case_at

    s = sim.settings.coupled
    names = [b.name for b in sim.case.bearings]
    base = dict(probe_radius_m=mm_to_m(s.probe_radius_mm),
                probe_angle_rad=deg_to_rad(s.probe_angle_deg),
                misalignment_rad=mrad_to_rad(s.misalignment_mrad),
                campbell_speeds_rpm=(s.speed_min_rpm, s.speed_max_rpm),
                band_Hz=tuple(s.band_Hz), n_frequencies=s.n_frequencies,
                harmonics=s.harmonics, lateral_force_N=s.lateral_force_N,
                balance_grade_mm_s=s.balance_grade_mm_s, spectrum_periods=s.spectrum_periods,
                axial_force_N=sim.case.excitation.amplitude_N)
    cases = []
    for i, study in enumerate(TABLE4_STUDIES):
        sc = sim.sweep_case(study)
        system = case_coupled_rotor(sc, sim.laws(sc), misalignment_rad=mrad_to_rad(s.misalignment_mrad),
                                    collar_order=names)
        # only the first case's Campbell diagram and receptances are kept (datasets,
        # figures): the other cases compute the least of them (2 speeds, 2 frequencies)
        first_case = i == 0
        opts = CoupledOptions(**{**base, "n_frequencies": s.n_frequencies if first_case else 2},
                              n_speeds=s.n_speeds if first_case else 2, nonlinear=False)
        cases.append(CoupledCase(study, TABLE4[study].title, [b.name for b in sc.bearings],
                                 sc.operating.speed_rpm, coupled_analysis(system, opts),
                                 operating_where(sc)))
    first = sim.sweep_case(TABLE4_STUDIES[0])
    check = _bending_check(cases[0].analysis, len(names), names, cases[0].bearings)
    loaded = case_at(first, "static_load_kN", s.nonlinear_static_load_kN)
    system = case_coupled_rotor(loaded, sim.laws(loaded),
                                misalignment_rad=mrad_to_rad(s.misalignment_mrad), collar_order=names)
    # of this study only the nonlinear responses and the probe spectrum are kept
    nonlinear = coupled_analysis(system, CoupledOptions(**{**base, "n_frequencies": 2},
                                                     n_speeds=2, nonlinear=True))
    return CoupledData(tuple(cases), nonlinear, s, check)


def _bending_check(study, n_collars: int, names: list, installed: list) -> dict:
    """The first two bending frequencies with the collar laws, without their tilt damping,
    and of the decoupled lateral model with the laws' tilting stiffness at equilibrium [Hz]."""
    from thrustdyn.models.coupled import coupled_modes
    from thrustdyn.studies.table4_tilting import tilting_effect

    system = study.system

    def bending(modes):
        return [float(f) for f, k in zip(modes.frequency_Hz, modes.kind)
                if k.startswith("bending")][:2]

    no_damping = system.with_changes(collars=tuple(
        replace(c, law=c.law.with_options(tilt_damping=False)) for c in system.collars))
    pair = [0.0, 0.0]
    for j, c in enumerate(system.collars):
        q = system.collar_pose(j, system.equilibrium_state)
        K, _ = c.law.linear_coefficients(float(q[0]), (float(q[1]), float(q[2])))
        pair[names.index(installed[j])] = float(K[1, 1])
    effect = tilting_effect(pair, system.speed_rpm, n_modes=4)
    return {"coupled": bending(study.modes),
            "coupled without tilt damping": bending(coupled_modes(no_damping,
                                                                  max_frequency_Hz=400.0)),
            "decoupled": [float(f) for f in effect.frequency_with_Hz[:2]],
            "tilting_stiffness_Nm_rad": pair}
