"""Stage frequency_response: HB frequency response at the nominal point and over the Fig. 12
load family, with the backbones of the conservative part."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from thrustdyn.errors import ThrustdynError
from thrustdyn.studies.rig.points import response_view
from thrustdyn.studies.rig.report import _fig_section, _tag, _table_section


def compute(sim, folder: Path):
    from thrustdyn.plots.response import plot_frequency_response
    from thrustdyn.plots.rig import plot_backbones
    from thrustdyn.solvers.backbone import backbone
    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.solvers.static import static_equilibrium
    from thrustdyn.studies.case_system import case_axial_system

    s = sim.settings.frequency_response
    nominal_load = sim.case.operating.static_load_kN
    nominal = sim.sensitivity_map(sim.case, "load", [nominal_load])
    load_case = sim.study_case("load")
    family = sorted(set(s.load_family_kN))
    fmap = sim.sensitivity_map(load_case, "load", family)
    exc = sim.case.excitation
    band = (exc.frequency_min_Hz, exc.frequency_max_Hz)
    harmonics = s.harmonics or exc.harmonics
    files, sections = [], []
    files.append(sim.save(nominal.responses[0], folder, "frf_nominal.nc",
                           static_load_kN=nominal_load))
    sys_nom = case_axial_system(sim.case, n_positions=sim.n_positions,
                                cache_dir=sim.cache_dir, laws=sim.laws(sim.case)).system
    modes = linear_modes_at(sys_nom)
    j = modes.least_damped
    fn, zeta, over = (float(modes.natural_frequency_Hz[j]), float(modes.damping_ratio[j]),
                      bool(modes.overdamped[j]))
    fig = sim.figure(plot_frequency_response(
        [response_view(nominal.responses[0])], [f"{nominal_load:g} kN"],
        title=f"{sim.case.name}: A0 = {exc.amplitude_N:g} N, H = {harmonics}"),
        folder, "frf_nominal.png")
    files.append(fig)
    sections.append(_fig_section(
        "Frequency response, nominal point",
        f"Harmonic-balance response (zero-to-peak) of the shaft over {band[0]:g}-{band[1]:g} "
        f"Hz at the case's operating point, stable branches solid, unstable dashed, folds "
        f"marked (paper Fig. 12 form). Linearised axial mode there: {fn:.1f} Hz, "
        f"ζ = {zeta:.3g}{' (overdamped)' if over else ''}.", fig))
    summary_wide = None
    if not band[0] <= fn <= band[1]:
        # the mode lies outside the paper's band: show it too, on a band reaching 1.5·f_n
        from thrustdyn.solvers.continuation import frequency_response

        top = max(band[1], 1.5 * fn)
        wide = frequency_response(sys_nom, (2 * np.pi * band[0], 2 * np.pi * top),
                                  harmonics=harmonics)
        if not wide.success:
            raise ThrustdynError(f"wide-band response at the nominal point: {wide.message}")
        files.append(sim.save(wide.to_dataset(), folder, "frf_nominal_wide.nc",
                               static_load_kN=nominal_load))
        fig = sim.figure(plot_frequency_response(
            [wide], [f"{nominal_load:g} kN"],
            title=f"{sim.case.name}: A0 = {exc.amplitude_N:g} N, H = {harmonics}, "
                  f"{band[0]:g}-{top:.0f} Hz"), folder, "frf_nominal_wide.png")
        files.append(fig)
        sections.append(_fig_section(
            "Frequency response, nominal point, band widened to the axial mode",
            f"The same response over {band[0]:g}-{top:.0f} Hz, since the linearised axial "
            f"mode ({fn:.1f} Hz) lies outside the {band[0]:g}-{band[1]:g} Hz band of the "
            f"paper (no paper figure).", fig))
        crest = int(np.argmax(wide.amplitude[:, 0]))
        summary_wide = {"band_Hz": [band[0], top], "folds": len(wide.folds),
                        "crest_Hz": float(wide.omega_rad_s[crest] / (2 * np.pi)),
                        "crest_amplitude_um": float(wide.amplitude[crest, 0] * 1e6)}
    views, labels, backbones, rows = [], [], [], []
    rows.append(["static load [kN]", "f_n linear [Hz]", "ζ", "crest [Hz]",
                 "crest amplitude [µm]", "crest inside band", "folds", "bi-stable [Hz]"])
    for i, (v, ds) in enumerate(zip(family, fmap.responses)):
        files.append(sim.save(ds, folder, f"frf_load_{_tag(v)}kN.nc", static_load_kN=v))
        views.append(response_view(ds))
        labels.append(f"{v:g} kN")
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
        bb = backbone(system, amps, harmonics=harmonics)
        backbones.append(bb)
        files.append(sim.save(bb.to_dataset(), folder, f"backbone_load_{_tag(v)}kN.nc",
                               static_load_kN=v))
        intervals = "; ".join(f"{a:.1f}-{b:.1f}" for a, b in fmap.bistable_intervals_Hz[i])
        rows.append([v, f_v, z_v, fmap.peak_frequency_Hz[i], fmap.peak_amplitude_m[i] * 1e6,
                     "yes" if fmap.peak_interior[i] else "no (band edge)",
                     len(fmap.fold_frequency_Hz[i]), intervals or "none"])
    fig = sim.figure(plot_frequency_response(
        views, labels, title=f"Frequency response vs static load, A0 = {exc.amplitude_N:g} N"),
        folder, "frf_load_family.png")
    files.append(fig)
    sections.append(_fig_section(
        "Frequency responses over the static load",
        "Harmonic-balance frequency responses for the static loads of the family (loader on "
        "bearing #1, both bearings installed; paper Fig. 12 form).", fig))
    fig = sim.figure(plot_backbones(backbones, labels, band,
                                     "Backbones vs static load (free conservative oscillation)"),
                      folder, "backbones_load_family.png")
    files.append(fig)
    sections.append(_fig_section(
        "Backbone curves over the static load",
        "Frequency of the free undamped oscillation vs its amplitude (harmonic balance on the "
        "conservative part), one curve per static load; the shaded band is the swept "
        "excitation range (paper Fig. 12: the backbone bending and its shift with load).",
        fig))
    sections.append(_table_section(
        "Axial response vs static load", "Linearised mode and harmonic-balance crest per "
        "static load (computed; the crest is at a band edge when the resonance lies outside "
        "the swept band).", rows))
    summary = {
        "nominal": {"static_load_kN": nominal_load, "natural_frequency_Hz": fn,
                    "damping_ratio": zeta, "overdamped": over,
                    "peak_frequency_Hz": nominal.peak_frequency_Hz[0],
                    "peak_amplitude_um": nominal.peak_amplitude_m[0] * 1e6,
                    "peak_inside_band": bool(nominal.peak_interior[0]),
                    "wide_band": summary_wide},
        "load_family_kN": family,
        "natural_frequency_Hz": [r[1] for r in rows[1:]],
        "peak_frequency_Hz": fmap.peak_frequency_Hz,
        "peak_amplitude_um": fmap.peak_amplitude_m * 1e6,
        "backbone_frequency_range_Hz": [[float(b.omega_rad_s.min() / (2 * np.pi)),
                                         float(b.omega_rad_s.max() / (2 * np.pi))]
                                        for b in backbones],
    }
    return summary, files, sections
