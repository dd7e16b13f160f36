"""Stage frequency_response: HB frequency response at the nominal point and over the Fig. 12
load family, with the backbones of the conservative part. compute() returns
FrequencyResponseData; figures: thrustdyn.plots.rig_stages.frequency_response_figures;
report: thrustdyn.studies.rig.sections.frequency_response_sections."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import ThrustdynError
from thrustdyn.studies.rig.findings import finding, mode_finding, supply_text, value_range_text
from thrustdyn.studies.rig.points import DataFile, file_tag
from thrustdyn.units import hz_to_rad_s, m_to_um, rad_s_to_hz

CURVE_DS_MAX = 0.05
"""Largest arclength step of the stage's continuations (frequency_response's ds_max, default
0.3): the responses are drawn point to point, and at the default step a weakly nonlinear
response has about a dozen points over the band, a polygon; 0.05 gives about six times more."""


@dataclass(frozen=True)
class LoadPoint:
    """One static load of the family.

    Attributes
    ----------
    static_load_kN : float
        Static load on the loader [kN].
    response : xarray.Dataset
        Its harmonic-balance response (map_point form: omega [rad/s], amplitude [m], ...).
    natural_frequency_Hz : float
        Linearised axial natural frequency [Hz].
    damping_ratio : float
        Its damping ratio ζ [-].
    backbone : thrustdyn.solvers.backbone.Backbone
        Free conservative oscillation: frequency [rad/s] vs amplitude [m].
    """

    static_load_kN: float
    response: object
    natural_frequency_Hz: float
    damping_ratio: float
    backbone: object


@dataclass(frozen=True)
class FrequencyResponseData:
    """The frequency_response stage's result.

    Attributes
    ----------
    case_name : str
        The run's case.
    excitation_N : float
        Excitation amplitude A0 [N].
    harmonics : int
        Harmonics of the balance.
    band_Hz : tuple of float
        Swept excitation band [Hz].
    nominal_load_kN : float
        The case's static load [kN].
    nominal : thrustdyn.studies.waterfall.SensitivityMap
        One-value map at the nominal point (its response, crest).
    natural_frequency_Hz, damping_ratio : float
        Linearised axial mode at the nominal point [Hz], [-].
    overdamped : bool
        Whether that mode is overdamped.
    wide : FrequencyResponse or None
        Response over a band widened to 1.5·f_n when f_n lies outside band_Hz, else None.
    wide_top_Hz : float or None
        Top of that widened band [Hz].
    family : thrustdyn.studies.waterfall.SensitivityMap
        Map over the static loads of the family.
    loads : tuple of LoadPoint
        Per static load of the family (sorted).
    supply : str
        The oil supply of the nominal point and of the family, in words
        (studies.rig.findings.supply_text).
    """

    case_name: str
    excitation_N: float
    harmonics: int
    band_Hz: tuple[float, float]
    nominal_load_kN: float
    nominal: object
    natural_frequency_Hz: float
    damping_ratio: float
    overdamped: bool
    wide: object
    wide_top_Hz: float | None
    family: object
    loads: tuple[LoadPoint, ...]
    supply: str = ""

    @property
    def family_kN(self) -> list[float]:
        """Static loads of the family [kN]."""
        return [p.static_load_kN for p in self.loads]

    def datasets(self) -> list[DataFile]:
        """frf_nominal.nc, frf_nominal_wide.nc (if widened), then per load
        frf_load_<kN>kN.nc and backbone_load_<kN>kN.nc."""
        files = [DataFile("frf_nominal.nc", self.nominal.responses[0],
                          {"static_load_kN": self.nominal_load_kN})]
        if self.wide is not None:
            files.append(DataFile("frf_nominal_wide.nc", self.wide.to_dataset(),
                                  {"static_load_kN": self.nominal_load_kN}))
        for p in self.loads:
            v = p.static_load_kN
            files.append(DataFile(f"frf_load_{file_tag(v)}kN.nc", p.response,
                                  {"static_load_kN": v}))
            files.append(DataFile(f"backbone_load_{file_tag(v)}kN.nc", p.backbone.to_dataset(),
                                  {"static_load_kN": v}))
        return files

    def findings(self) -> list[dict]:
        """The nominal point's one-mass mode (a line, or none where overdamped) with its
        forced crest where it lies inside the band; over the load family (the Table 4 load
        case) each load's mode and interior crest, or one conclusion when every load's mode is
        overdamped."""
        supply = f"; {self.supply}" if self.supply else ""
        nominal_where = f"{self.nominal_load_kN:g} kN (the case's operating point){supply}"
        crest = bool(self.nominal.peak_interior[0]) and not self.overdamped
        f_d = self.natural_frequency_Hz * np.sqrt(max(0.0, 1.0 - self.damping_ratio ** 2))
        out = [mode_finding(self.case_name, "axial resonance", self.natural_frequency_Hz, f_d,
                            self.damping_ratio, self.overdamped, nominal_where,
                            "One-mass axial mode",
                            m_to_um(self.nominal.peak_amplitude_m[0]) if crest else None)]
        family = self.family_kN
        zetas = [p.damping_ratio for p in self.loads]
        family_where = f"static load {value_range_text(family, 'g')} kN{supply}"
        if zetas and all(z >= 1.0 for z in zetas):
            out.append(finding(
                "load", None, "axial resonance", None, family_where,
                f"One-mass axial mode overdamped at every load of the family (ζ = "
                f"{value_range_text(zetas, '.3g')}, f_n = "
                f"{value_range_text([p.natural_frequency_Hz for p in self.loads])} Hz): "
                "no resonant line."))
        else:
            for p in self.loads:
                z = p.damping_ratio
                out.append(mode_finding(
                    "load", "axial resonance", p.natural_frequency_Hz,
                    p.natural_frequency_Hz * np.sqrt(max(0.0, 1.0 - z ** 2)), z, z >= 1.0,
                    f"{p.static_load_kN:g} kN{supply}", "One-mass axial mode"))
        for k, v in enumerate(family):
            if bool(self.family.peak_interior[k]):
                f, a = self.family.peak_frequency_Hz[k], m_to_um(self.family.peak_amplitude_m[k])
                out.append(finding(
                    "load", f, "forced axial response", a, f"{v:g} kN{supply}",
                    f"Forced response crest at {f:.1f} Hz, {a:.3g} µm under "
                    f"A0 = {self.excitation_N:g} N."))
        return out

    def summary(self) -> dict:
        """Nominal mode and crest, and per load: f_n [Hz], crest [Hz, µm], backbone range."""
        wide = None
        if self.wide is not None:
            crest = int(np.argmax(self.wide.amplitude_m[:, 0]))
            wide = {"band_Hz": [self.band_Hz[0], self.wide_top_Hz],
                    "folds": len(self.wide.folds),
                    "crest_Hz": float(rad_s_to_hz(self.wide.omega_rad_s[crest])),
                    "crest_amplitude_um": float(m_to_um(self.wide.amplitude_m[crest, 0]))}
        return {
            "nominal": {"static_load_kN": self.nominal_load_kN,
                        "natural_frequency_Hz": self.natural_frequency_Hz,
                        "damping_ratio": self.damping_ratio, "overdamped": self.overdamped,
                        "peak_frequency_Hz": self.nominal.peak_frequency_Hz[0],
                        "peak_amplitude_um": m_to_um(self.nominal.peak_amplitude_m[0]),
                        "peak_inside_band": bool(self.nominal.peak_interior[0]),
                        "wide_band": wide},
            "load_family_kN": self.family_kN,
            "natural_frequency_Hz": [p.natural_frequency_Hz for p in self.loads],
            "peak_frequency_Hz": self.family.peak_frequency_Hz,
            "peak_amplitude_um": m_to_um(self.family.peak_amplitude_m),
            "backbone_frequency_range_Hz": [[float(rad_s_to_hz(p.backbone.omega_rad_s.min())),
                                             float(rad_s_to_hz(p.backbone.omega_rad_s.max()))]
                                            for p in self.loads],
        }


def compute(sim) -> FrequencyResponseData:
    """Responses at the nominal point and over the load family, their linearised modes and
    the backbones (amplitudes up to backbone_max_fraction of the smallest film margin).

    Parameters
    ----------
    sim : RigSimulation
        The run (maps through its resumable stores).

    Returns
    -------
    FrequencyResponseData

    Raises
    ------
    ThrustdynError
        If the widened-band continuation fails.
    """
    from thrustdyn.solvers.backbone import backbone
    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.solvers.static import static_equilibrium
    from thrustdyn.case import case_axial_system

    s = sim.settings.frequency_response
    nominal_load = sim.case.operating.static_load_kN
    dense = {"ds_max": CURVE_DS_MAX}  # curves drawn as they are computed: enough points
    nominal = sim.sensitivity_map(sim.case, "load", [nominal_load], continuation=dense)
    load_case = sim.sweep_case("load")
    family = sorted(set(s.load_family_kN))
    fmap = sim.sensitivity_map(load_case, "load", family, continuation=dense)
    exc = sim.case.excitation
    band = (exc.frequency_min_Hz, exc.frequency_max_Hz)
    harmonics = s.harmonics or exc.harmonics
    sys_nom = case_axial_system(sim.case, n_positions=sim.n_positions,
                                cache_dir=sim.cache_dir, laws=sim.laws(sim.case)).system
    modes = linear_modes_at(sys_nom)
    j = modes.least_damped
    fn, zeta, over = (float(modes.natural_frequency_Hz[j]), float(modes.damping_ratio[j]),
                      bool(modes.overdamped[j]))
    wide, top = None, None
    if not band[0] <= fn <= band[1]:
        # the mode lies outside the paper's band: show it too, on a band reaching 1.5·f_n
        from thrustdyn.solvers.continuation import frequency_response

        top = max(band[1], 1.5 * fn)
        wide = frequency_response(sys_nom, (hz_to_rad_s(band[0]), hz_to_rad_s(top)),
                                  harmonics=harmonics, ds_max=CURVE_DS_MAX)
        if not wide.success:
            raise ThrustdynError(f"wide-band response at the nominal point: {wide.message}")
    loads = []
    for v, ds in zip(family, fmap.responses):
        system = case_axial_system(load_case, static_load_kN=v, n_positions=sim.n_positions,
                                   cache_dir=sim.cache_dir,
                                   laws=sim.laws(load_case)).system
        modes = linear_modes_at(system)
        f_v, z_v = (float(modes.natural_frequency_Hz[modes.least_damped]),
                    float(modes.damping_ratio[modes.least_damped]))
        n = system.n_dof
        x_eq = np.asarray(static_equilibrium(system), dtype=float).reshape(n, 1)
        margin = float(np.min(system.gaps(x_eq)))
        amps = np.linspace(1.0 / s.backbone_points, 1.0, s.backbone_points) * (
            s.backbone_max_fraction * margin)
        loads.append(LoadPoint(v, ds, f_v, z_v, backbone(system, amps, harmonics=harmonics)))
    return FrequencyResponseData(sim.case.name, exc.amplitude_N, harmonics, band, nominal_load,
                                 nominal, fn, zeta, over, wide, top, fmap, tuple(loads),
                                 supply_text(sim.case))
