"""Report sections of the main job's stages: the prose (figure captions) and tables of each
stage, written from the stage's result.

One function per stage, ``<stage>_sections(data, figures)``: data is the stage's result
(studies/rig/stages), figures maps each figure's file name (as thrustdyn.plots.rig_stages
yields it) to its path relative to the out folder. Each returns the section records
(title, text, figures, table) the stage's manifest stores and write_rig_report shows.
"""

from __future__ import annotations

import numpy as np

from thrustdyn.plots.labels import quantity_words
from thrustdyn.studies.rig.report import fig_section, table_section
from thrustdyn.units import m_to_um, n_to_kn, pa_to_mpa, kelvin_to_celsius


def pad_maps_sections(data, figures: dict[str, str]) -> list[dict]:
    """Pad maps per bearing (Figs. 8-9) and the pad operating-point table.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.pad_maps.PadMapsData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
        Section records.
    """
    side_kN = n_to_kn(data.side_load_N)
    sections = []
    rows = [["bearing", "pads", "side load [kN]", "h_pivot [µm]", "h_min [µm]",
             "p_max [MPa]", "T_max [°C]", "Re_max", "power loss/side [kW]", "design checks"]]
    for i, p in enumerate(data.pads):
        sol = p.solution
        paper = {0: "Fig. 8", 1: "Fig. 9"}.get(i)
        sections.append(fig_section(
            f"Pad maps, {p.bearing}",
            f"Pressure, film temperature and flow regime (local Reynolds number) over one pad "
            f"of {p.bearing} carrying {p.pad_load_N:.0f} N "
            f"({side_kN:g} kN on the side), thermohydrodynamic pad model"
            + (f" (paper {paper} form)." if paper else "."), figures[f"pad_maps_{p.bearing}.png"]))
        rows.append([p.bearing, p.n_pads, side_kN, m_to_um(sol.film_pivot_m),
                     m_to_um(sol.h_min_m), pa_to_mpa(sol.p_max_Pa),
                     kelvin_to_celsius(sol.T_max_K), sol.Re_max,
                     n_to_kn(sol.power_loss_W * p.n_pads), "; ".join(p.design_checks) or "none"])
    sections.append(table_section("Pad operating point", "One pad per bearing at the stated "
                                  "side load (computed); design checks against the default "
                                  "limits of pad.DesignLimits (130 °C white metal, 10 µm "
                                  "minimum film, laminar regime below Re 1000).", rows))
    return sections


def bearing_curves_sections(data, figures: dict[str, str]) -> list[dict]:
    """Force figures per family (Figs. 10, 15, 17, 19), nominal damping (Fig. 11) and
    stiffness, and the table of zero-load equilibria.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.bearing_curves.BearingCurvesData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    sections = []
    for fam in data.families:
        fig_no = "Fig. 10" if fam.name == "nominal" else fam.paper_figure
        sections.append(fig_section(
            f"Bearing forces, {fam.name}",
            f"(a) Load of each side and (b) net stiffness force F(x) vs collar position, "
            f"{fam.title} (paper {fig_no} form).", figures[f"forces_{fam.name}.png"]))
        if fam.name == "nominal":
            sections.append(fig_section(
                "Bearing damping, nominal", "Squeeze-film damping coefficient C(x) of both "
                "bearings vs collar position, total and per side (paper Fig. 11 form).",
                figures["damping_nominal.png"]))
            sections.append(fig_section(
                "Bearing stiffness, nominal", "Linearised film stiffness k(x) = −dF/dx vs "
                "collar position (no paper figure; the slope of Fig. 10b).",
                figures["stiffness_nominal.png"]))
    rows = [["bearing", "clearance [µm]", "speed [rpm]", "inlet [°C]", "x0 [µm]",
             "k0 [N/m]", "C0 [N·s/m]", "f = √(k0/m)/2π [Hz]", "table [µm]"]]
    for p in data.points:
        rows.append([p.bearing, p.clearance_um, p.speed_rpm, p.inlet_temperature_C,
                     m_to_um(p.x0_m), p.stiffness_N_m, p.damping_N_s_m, p.one_mass_frequency_Hz,
                     f"{m_to_um(p.curves.x_min_m):.1f}-{m_to_um(p.curves.x_max_m):.1f}"])
    sections.append(table_section(
        "Zero-load equilibria of the computed curves",
        f"Per curve: the collar position where both sides balance, the stiffness and damping "
        f"there, and the one-mass frequency √(k0/m)/2π with m = {data.rotor_mass_kg:g} kg "
        f"(that bearing alone).", rows))
    return sections


def _intervals(intervals_Hz) -> str:
    return "; ".join(f"{a:.1f}-{b:.1f}" for a, b in intervals_Hz) or "none"


def frequency_response_sections(data, figures: dict[str, str]) -> list[dict]:
    """Nominal response (and its widened band), the load family (Fig. 12), the backbones and
    the table of modes and crests per static load.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.frequency_response.FrequencyResponseData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    band, fn = data.band_Hz, data.natural_frequency_Hz
    sections = [fig_section(
        "Frequency response, nominal point",
        f"Harmonic-balance response (zero-to-peak) of the shaft over {band[0]:g}-{band[1]:g} "
        f"Hz at the case's operating point, stable branches solid, unstable dashed, folds "
        f"marked (paper Fig. 12 form). Linearised axial mode there: {fn:.1f} Hz, "
        f"ζ = {data.damping_ratio:.3g}{' (overdamped)' if data.overdamped else ''}.",
        figures["frf_nominal.png"])]
    if data.wide is not None:
        top = data.wide_top_Hz
        sections.append(fig_section(
            "Frequency response, nominal point, band widened to the axial mode",
            f"The same response over {band[0]:g}-{top:.0f} Hz, since the linearised axial "
            f"mode ({fn:.1f} Hz) lies outside the {band[0]:g}-{band[1]:g} Hz band of the "
            f"paper (no paper figure).", figures["frf_nominal_wide.png"]))
    fmap = data.family
    rows = [["static load [kN]", "f_n linear [Hz]", "ζ", "crest [Hz]",
             "crest amplitude [µm]", "crest inside band", "folds", "bi-stable [Hz]"]]
    for i, p in enumerate(data.loads):
        rows.append([p.static_load_kN, p.natural_frequency_Hz, p.damping_ratio,
                     fmap.peak_frequency_Hz[i], m_to_um(fmap.peak_amplitude_m[i]),
                     "yes" if fmap.peak_interior[i] else "no (band edge)",
                     len(fmap.fold_frequency_Hz[i]), _intervals(fmap.bistable_intervals_Hz[i])])
    sections.append(fig_section(
        "Frequency responses over the static load",
        "Harmonic-balance frequency responses for the static loads of the family (loader on "
        "bearing #1, both bearings installed; paper Fig. 12 form).",
        figures["frf_load_family.png"]))
    sections.append(fig_section(
        "Backbone curves over the static load",
        "Frequency of the free undamped oscillation vs its amplitude (harmonic balance on the "
        "conservative part), one curve per static load; the shaded band is the swept "
        "excitation range (paper Fig. 12: the backbone bending and its shift with load).",
        figures["backbones_load_family.png"]))
    sections.append(table_section(
        "Axial response vs static load", "Linearised mode and harmonic-balance crest per "
        "static load (computed; the crest is at a band edge when the resonance lies outside "
        "the swept band).", rows))
    return sections


def _at_frequency_source(m) -> str:
    """How the extraction frequency of a study map was chosen, in words."""
    if m.at_frequency_source == "given":
        return "given in [studies]"
    smap, i_nom = m.smap, m.nominal_index
    at_nominal = f"at the nominal value {m.values[i_nom]:g} {smap.parameter_units}"
    if m.at_frequency_source == "natural":
        return f"the linearised natural frequency {at_nominal}"
    f_n = float(smap.natural_frequency_Hz[i_nom])
    return (f"the crest frequency {at_nominal} (its natural frequency "
            f"{f_n:.0f} Hz lies outside the band)")


def _form(paper: str | None) -> str:
    return f" (paper {paper} form)." if paper else " (no paper figure of this form)."


def waterfalls_sections(data, figures: dict[str, str]) -> list[dict]:
    """Per Table 4 study: waterfall, top view, amplitude at the extraction frequency and the
    response family; then the table of modes and crests per value.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.waterfalls.WaterfallsData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    from thrustdyn.studies.rig.stages.waterfalls import PAPER_FIGURES

    sections = []
    rows = [["study", "value", "f_n linear [Hz]", "crest [Hz]", "crest amplitude [µm]",
             "crest inside band", "folds", "bi-stable [Hz]"]]
    for m in data.maps:
        smap, f_at, how = m.smap, m.at_frequency_Hz, _at_frequency_source(m)
        label, name = f"{m.title} study", f"waterfall_{m.study}"
        words = quantity_words(smap.parameter).lower()  # the quantity, not its variable name
        crests = ("resonance peaks dotted" if np.all(smap.peak_interior) else
                  "resonance peaks dotted where the band holds one" if np.any(smap.peak_interior)
                  else "no resonance peak inside the band")
        p3d, ptop, pat, pfam = PAPER_FIGURES[m.study]
        sections.append(fig_section(
            f"Waterfall, {label}",
            f"Zero-to-peak response vs excitation frequency, one line per "
            f"{words} value ({len(m.values)} values), stable solid (high and low "
            f"solutions), unstable dashed, {crests}" + _form(p3d), figures[f"{name}_3d.png"]))
        sections.append(fig_section(
            f"Top view, {label}",
            f"Largest stable amplitude over excitation frequency and {words}, with the crest, "
            f"the linearised natural frequency, the bi-stable intervals and the extraction "
            f"frequency {f_at:.1f} Hz ({how})" + _form(ptop), figures[f"{name}_top.png"]))
        sections.append(fig_section(
            f"Amplitude at {f_at:.1f} Hz, {label}",
            f"Every solution at the fixed excitation frequency {f_at:.1f} Hz vs "
            f"{words}: high and low stable, unstable ({how}; the paper uses the "
            f"experimental SSV frequency, withheld)" + _form(pat),
            figures[f"{name}_at_frequency.png"]))
        sections.append(fig_section(
            f"Frequency responses, {label}",
            f"The harmonic-balance responses behind the map, one per {words} value"
            + _form(pfam), figures[f"{name}_responses.png"]))
        for i, v in enumerate(m.values):
            rows.append([m.study, f"{v:g} {smap.parameter_units}", smap.natural_frequency_Hz[i],
                         smap.peak_frequency_Hz[i], m_to_um(smap.peak_amplitude_m[i]),
                         "yes" if smap.peak_interior[i] else "no", len(smap.fold_frequency_Hz[i]),
                         _intervals(smap.bistable_intervals_Hz[i])])
    sections.append(table_section(
        "Sensitivity maps (Table 4 case studies and the oil flow rate study)",
        "Per value: linearised natural frequency (lowest mode at the static equilibrium) and "
        "the crest of the harmonic-balance response in the swept band (computed).", rows))
    return sections


def lateral_sections(data, figures: dict[str, str]) -> list[dict]:
    """Rotor model (Fig. 7), Campbell diagram (Fig. 21), mode shapes (Fig. 22), collar tilting
    stiffness (Table 5) and bending frequencies (Table 6).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.lateral.LateralData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    k_label = data.tilting_label
    t5 = [["case", "speed [rpm]", "clearance [µm]", "bearing", "x0 [µm]",
           "K direct [N·m/rad]", "K reverse [N·m/rad]", "K total [N·m/rad]"]]
    t6 = [["case", "mode", "whirl", "without tilting [Hz]", "with tilting [Hz]",
           "increase [%]"]]
    for c in data.studies:
        for t in c.tilts:
            t5.append([c.title, c.speed_rpm, t.clearance_um, t.bearing, m_to_um(t.x_m),
                       t.direct_Nm_rad, t.reverse_Nm_rad, t.total_Nm_rad])
        e = c.effect
        for m in range(2):
            t6.append([c.title, m + 1, e.with_tilting.whirl[m], e.frequency_without_Hz[m],
                       e.frequency_with_Hz[m], e.increase_percent[m]])
    return [
        fig_section(
            "Rotor model", "Mass and stiffness radii of the lateral FE model of the rig rotor, "
            "collars and journal supports (paper Fig. 7 form; dimensions and assumptions in "
            "parameter_sets/rig_rotor.py).", figures["rotor_model.png"]),
        fig_section(
            "Campbell diagram", f"Bending natural frequencies vs speed with the collar tilting "
            f"stiffness of the first Table 4 case ({k_label}), forward solid, backward dashed, "
            f"1X line (paper Fig. 21 form).", figures["campbell.png"]),
        fig_section(
            "Bending mode shapes", f"Vertical shapes of the first two bending modes at "
            f"{data.studies[0].speed_rpm:g} rpm with the collars drawn to show their tilt "
            f"(paper Fig. 22 form).", figures["mode_shapes.png"]),
        table_section(
            "Collar tilting stiffness (Table 5 form)", "Per Table 4 case and installed bearing, "
            "at its zero-load equilibrium (computed by the bearing layer, both sides).", t5),
        table_section(
            "Bending frequencies (Table 6 form)", "First two bending modes without and with "
            "the collar tilting stiffness, at each case's speed (computed; the 'without' "
            "values follow from the journal stiffness calibrated on the paper's Table 6 "
            "inputs).", t6)]


def chain_sections(data, figures: dict[str, str]) -> list[dict]:
    """Chain modes, the support/pivot stiffness study and the table of both models' modes.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.chain.ChainData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    rows = [["model", "mode", "f_n = |λ|/2π [Hz]", "f_d = Im λ/2π [Hz]", "ζ", "overdamped",
             "shape"]]
    for label, m in (("chain", data.modes), ("one-mass", data.one_mass)):
        for j, rec in enumerate(m.as_records()):
            shape = ", ".join(f"{k} {v:+.3f}" for k, v in rec["shape"].items())
            rows.append([label, j + 1, rec["natural_frequency_Hz"], rec["damped_frequency_Hz"],
                         rec["damping_ratio"], "yes" if rec["overdamped"] else "no", shape])
    return [
        fig_section(
            "Axial chain modes", f"Linearised axial modes of the chain (shaft, housings, "
            f"loader, support: {data.kind}) at the static equilibrium: frequency, damping "
            f"ratio and shape (no paper figure: the paper's model is the one-mass case).",
            figures["chain_modes.png"]),
        fig_section(
            "Which stiffness does the shaft see?", "Shaft-mode natural frequency (and the "
            "stiffness m·ω² it means) and damping ratio vs the support stiffness of bearing "
            "#2, one curve per pad pivot stiffness; the rigid one-mass model dashed (no paper "
            "figure).", figures["chain_stiffness.png"]),
        table_section("Axial modes", "Chain and one-mass model (computed)." + (
            " A mode at f_d = 0 Hz is overdamped: its two eigenvalues are real (no "
            "oscillation); f_n = √(λ1λ2)/2π and ζ = −(λ1+λ2)/(2√(λ1λ2)) ≥ 1 describe "
            "that "
            "pair, as for a mass-spring-damper past critical damping."
            if any(r[5] == "yes" for r in rows[1:]) else ""), rows)]


def coupled_sections(data, figures: dict[str, str]) -> list[dict]:
    """Coupled Campbell diagram, receptances, mode shapes, nonlinear responses and spectrum,
    the table of modes per Table 4 case, and the physics paragraph.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.coupled.CoupledData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    lo, hi = data.settings.band_Hz
    s = data.settings
    rows = [["case", "speed [rpm]", "bearings", "f_n = |λ|/2π [Hz]", "f_d = Im λ/2π [Hz]", "ζ",
             "kind", "axial probe participation"]]
    for c in data.cases:
        modes = c.analysis.band_modes()
        if not modes:
            rows.append([c.title, c.speed_rpm, ", ".join(c.bearings), "-", "-", "-",
                         f"no mode in {lo:g}-{hi:g} Hz", "-"])
        for m in modes:
            rows.append([c.title, c.speed_rpm, ", ".join(c.bearings), m["natural_frequency_Hz"],
                         m["damped_frequency_Hz"], m["damping_ratio"], m["kind"],
                         m["axial_probe_participation"]])
    from thrustdyn.solvers.noise_floor import reported_text

    def um(v):
        return reported_text(v, lambda x: f"{m_to_um(x):.3g} µm")

    nl = data.nonlinear.summary()
    lines = []
    for name, r in nl.get("nonlinear", {}).items():
        h = r["probe_harmonics_at_peak_m"]
        lines.append(f"{name}: {r['points']} points, {r['unstable_points']} unstable, probe "
                     f"peak {r['probe_peak_frequency_Hz']:.1f} Hz with 1ω {um(h[1])} "
                     f"and 2ω {um(h[2])}")
    spec = nl.get("probe_spectrum") or {}
    spec_text = ", ".join(f"{k} {um(v)}" for k, v in spec.get("amplitude_at_m", {}).items())
    if spec.get("noise_floor_m"):
        spec_text += (f" (floor of the lines the HB orbit does not hold, such as 0.5x: "
                      f"{um(spec['noise_floor_m'])}, the start's HB truncation or the "
                      "integrator's tolerance; the orbit's own orders 1x-3x are below the floor "
                      "only where its harmonic is)")
    b = data.bending_check_Hz

    def fmt(values, spec=".2f"):
        return "/".join(format(v, spec) for v in values)

    probe = (f"an axial probe at r = {s.probe_radius_mm:g} mm, φ = {s.probe_angle_deg:g}° on "
             f"the last installed collar's face")
    physics = (
        "The rotor is the lateral FE model with an axial bar DOF per node (axial shaft "
        "flexibility), each installed bearing a 3-DOF collar law (axial position and the two "
        "tilts, quasi-static THD, free massless pads) at its collar. Free pads absorb the "
        "collar tilt into their own pitch and roll, so the film at each pivot is the aligned "
        "pad's at a shifted pivot film; by the pads' N-fold symmetry the first-order "
        "axial–tilt cross terms vanish for an aligned collar at any load, and with a static "
        f"misalignment (here {s.misalignment_mrad:g} mrad) they are non-zero only when the two "
        "sides' curvatures differ. The axial force is quadratic in the tilt as soon as the two "
        "sides' curvatures differ (a static load), so lateral motion reaches the collar's "
        "axial direction at twice its frequency; a circular forward whirl (unbalance) has a "
        "constant tilt magnitude and gives no 2ω. First two bending modes of the "
        f"{data.cases[0].title} case: {fmt(b['coupled'])} Hz coupled, {fmt(b['decoupled'])} Hz "
        "in the decoupled lateral model with the same tilting stiffness "
        f"({fmt(b['tilting_stiffness_Nm_rad'], '.3g')} N·m/rad): the collar films also damp "
        "the tilt (C_θθ·ω of the order of K_θθ near 160 Hz), which stiffens the collar; "
        f"without that tilt damping the coupled model gives {fmt(b['coupled without tilt damping'])}"
        " Hz. Probe participation: |p| of the "
        "mode shape over its largest response quantity (every node's u, v, w, each collar's "
        "tilt times its outer radius, every housing's w; docs/architecture.md). Harmonic "
        "balance is periodic with the excitation period, so it gives the super-harmonics kω "
        "of the probe signal; sub-harmonics would show only in the probe spectrum of the "
        "time integration. Assumptions: journal bearings linear and undamped (the lateral "
        "stage's rotor), no gravity, collar coefficients of the operating point at every "
        "speed of the Campbell diagram, an unbalance of balance grade "
        f"G {s.balance_grade_mm_s:g} mm/s at mid-span.")
    return [
        fig_section(
            "Coupled Campbell diagram", f"Coupled modes vs speed ({data.cases[0].title} "
            f"case), colour: axial probe participation of {probe}; 1X and 2X lines (no paper "
            "figure: the paper's axial and lateral models are separate).",
            figures["coupled_campbell.png"]),
        fig_section(
            "Probe receptances", "Probe signal per unit axial force (on the probe collar), "
            "lateral force (x, mid-span) and unbalance (mid-span), and the probe collar's axial "
            "displacement, linearised at the static equilibrium.",
            figures["probe_receptance.png"]),
        fig_section(
            "Coupled mode shapes", f"Shapes of the modes in {lo:g}-{hi:g} Hz with the collar "
            "faces drawn at their tilt.", figures["coupled_mode_shapes.png"]),
        fig_section(
            "Nonlinear probe response", f"Harmonic balance (H = {s.harmonics}) with "
            "continuation and Floquet stability on the Craig–Bampton reduced system "
            f"({nl['reduced_dof']} DOF of {nl['dof']}) at {s.nonlinear_static_load_kN:g} kN: "
            "probe harmonics 1ω and 2ω for the axial force, the lateral force and a "
            "forward-rotating force of the unbalance's amplitude at the case speed. "
            + "; ".join(lines) + ".", figures["nonlinear_probe.png"]),
        fig_section(
            "Probe spectrum", "Time integration (DOP853) of the reduced system started on the "
            "HB orbit of the lateral force at its probe peak; spectrum of the probe signal "
            f"over periods 3 to {s.spectrum_periods} (Hann window), amplitudes at orders of "
            f"the excitation: {spec_text}.",
            figures["probe_spectrum.png"]),
        table_section(
            "Coupled modes per Table 4 case", f"Modes between {lo:g} and {hi:g} Hz at each "
            f"case's nominal point: kind (axial, bending or mixed by the axial kinetic-energy "
            f"fraction) and how strongly {probe} sees each (computed).", rows),
        {"title": "Coupled model: physics and assumptions", "text": physics, "figures": [],
         "table": None}]


def transient_sections(data, figures: dict[str, str]) -> list[dict]:
    """Load law (Fig. 23), one time response per Table 8 case (Fig. 24), the envelopes
    (Fig. 25) and the Table 8 table.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.transient.TransientData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    s = data.settings
    sections = [fig_section(
        "Static-load law", f"Trapezoidal static axial load applied through the loader: "
        f"{s.lead_s:g} s at 0, ramp up {s.ramp_up_s:g} s, hold {s.hold_s:g} s at "
        f"{s.level_kN:g} kN, ramp down {s.ramp_down_s:g} s (paper Fig. 23 form).",
        figures["load_law.png"])]
    rows = [["case", "excitation phenomenon", "frequency [Hz]", "p2p at 0 kN [µm]",
             "p2p at top load [µm]", "max p2p [µm]", "min film [µm]"]]
    for c in data.excitations:
        sections.append(fig_section(
            f"Transient, Table 8 case {c.number}",
            f"Shaft axial displacement and its peak-to-peak envelope under the load law, "
            f"A0 = {data.excitation_N:g} N at {c.frequency_Hz:.2f} Hz, {c.phenomenon} (paper "
            f"Fig. 24 form).", figures[f"transient_case{c.number}.png"]))
        rows.append([c.number, c.phenomenon, c.frequency_Hz, m_to_um(c.peak_to_peak_zero_m),
                     m_to_um(c.peak_to_peak_top_m), m_to_um(c.peak_to_peak_max_m),
                     m_to_um(c.min_film_m)])
    sections.append(fig_section(
        "Envelopes of the Table 8 cases", "Peak-to-peak vibration per excitation cycle for "
        "every Table 8 case (left axis) with the static load law (right axis; paper Fig. 25 "
        "form). Each cycle's drift (the static shift under the ramp) is removed, so the value "
        "is the oscillation's peak-to-peak, as an AC-coupled probe reads it; the short "
        "spikes sit in the cycles holding a corner of the load law, where the drift is not "
        "a straight line and the sudden change of loader speed starts a small free "
        "transient.", figures["envelopes.png"]))
    sections.append(table_section(
        "Excitation sources (Table 8 form)", "Frequencies computed by the run (axial: "
        "linearised natural frequency over the load family; bending: lateral model with "
        "tilting stiffness; synchronous: n/60) and the response envelope.", rows))
    return sections


def summary_sections(data, figures: dict[str, str]) -> list[dict]:
    """The Table 7 comparison as a table and as a figure.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.summary.SummaryData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    rows = [["case study", "installed", "swept range", "axial f_n nominal [Hz]",
             "axial f_n range [Hz]", "bending 1 [Hz]", "bending 2 [Hz]"]]
    for r in data.rows:
        rows.append([r.title, " + ".join(r.installed),
                     f"{min(r.values):g}-{max(r.values):g} {r.units}", r.axial_nominal_Hz,
                     f"{r.axial_min_Hz:.1f}-{r.axial_max_Hz:.1f}", r.bending_Hz[0],
                     r.bending_Hz[1]])
    return [
        table_section("Axial vs bending natural frequencies (Table 7 form)",
                      "Per Table 4 case study: the linearised axial natural frequency at "
                      "the nominal point and its range over the swept parameter, and the "
                      "first two bending frequencies with the collar tilting stiffness "
                      "(all computed; the paper's values and the experimental SSV "
                      "frequencies are withheld and not used).", rows),
        fig_section("Axial vs bending frequencies", "The Table 7 comparison as a figure: "
                    "axial natural-frequency range per case study (bar), nominal (dot), "
                    "bending modes (triangles).", figures["table7.png"])]


def _map_axes(m) -> str:
    from thrustdyn.models.pad_stability.maps import DISPLAY_NAMES

    return (f"{DISPLAY_NAMES.get(m.first, m.first)} × "
            f"{DISPLAY_NAMES.get(m.second, m.second)}")


def stability_sections(data, figures: dict[str, str]) -> list[dict]:
    """Per Table 4 case: its modes at the nominal point (figure and a table: least damped mode,
    kind, stable?); per distinct map its figure with the verdict (stable over the whole map
    with its least ζ, or the interpolated ζ = 0 threshold); the stated assumptions.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.stability.StabilityData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    from thrustdyn.models.pad_stability.linear import KINDS
    from thrustdyn.studies.rig.stages.stability import ASSUMPTIONS

    sections = []
    for c in data.cases:
        r = c.nominal
        ld = r.least_damped
        rows = [["where", "point / grid", "least damped: kind", "side / pattern",
                 "f_d = Im λ/2π [Hz]", "ζ", "stable"],
                ["nominal point",
                 f"{' + '.join(c.installed)}, cl {c.clearance_um:g} µm, {c.speed_rpm:g} rpm, "
                 f"{c.inlet_temperature_C:g} °C, {c.static_load_kN:g} kN", ld.kind,
                 f"{ld.side} / {ld.pattern}", ld.frequency_Hz, ld.damping_ratio,
                 "yes" if r.stable else "NO"]]
        verdicts = []
        for key in (c.load_map, c.temperature_map):
            m = data.maps[key]
            i, j = m.least_damped_point()
            everywhere = bool(m.stable[m.solved].all())
            rows.append([f"map {_map_axes(m)}",
                         f"{len(m.first_values)} × {len(m.second_values)} points",
                         KINDS[m.kind[i, j]], "", m.frequency_Hz[i, j], m.damping_ratio[i, j],
                         "yes, over the whole map" if everywhere else "NO (threshold below)"])
            verdicts.append(f"Map {_map_axes(m)}: {m.verdict()}.")
        sections.append(table_section(
            f"Pad stability, {c.title} case",
            f"Linear stability of the rotor's axial motion ({data.rotor_mass_kg:g} kg) with "
            f"every pad of both sides of the installed bearings (computed; issue 13, beyond "
            f"the paper): the least damped mode at the case's nominal point and, for each "
            f"map, at its least damped point. {' '.join(verdicts)} Kinds: the coordinate "
            f"group (collar, pad axial, pad tilt) holding at least 2/3 of the modal kinetic "
            f"energy, 'coupled' when none does.", rows))
        sections.append(fig_section(
            f"Modes, {c.title} case", f"Damping ratio vs frequency of every mode of the "
            f"collar and the pads at the {c.title} case's nominal point, by kind; the least "
            f"damped circled (no paper figure).", figures[f"modes_{c.study}.png"]))
    for key, m in data.maps.items():
        users = [c.title for c in data.cases if key in (c.load_map, c.temperature_map)]
        sections.append(fig_section(
            f"Stability map {_map_axes(m)}, {' / '.join(users)} case",
            f"Frequency and damping ratio of the least damped mode over "
            f"{_map_axes(m)} ({len(m.first_values)} × {len(m.second_values)} points; "
            f"dots: the least damped mode is a pad mode; the black line, if any, is ζ = 0). "
            f"{m.verdict()[0].upper()}{m.verdict()[1:]}.", figures[f"{key}.png"]))
    sections.append(table_section(
        "Pad stability: assumptions", "The choices the stability results depend on "
        "(thrustdyn.models.pad_stability).", [["topic", "assumption"], *ASSUMPTIONS]))
    return sections


def flow_sections(data, figures: dict[str, str]) -> list[dict]:
    """The flow stage: a table of the dead bands per case, arrangement and flow, and the
    stage's figures with their captions (the arrangements side by side).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.flow.FlowData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    import math

    from thrustdyn.studies.rig.stages.flow import FLOW_POSITIONS

    rows = [["case", "lubrication", *[f"{f:g} l/min" for f in data.flows_l_min]]]
    for i, case in enumerate(data.cases):
        for j, arrangement in enumerate(data.arrangements):
            cells = []
            for k in range(len(data.flows_l_min)):
                low, high = data.dead_band_um[i, j, k]
                cells.append("none" if math.isnan(low) else f"{low:.1f}-{high:.1f} µm")
            rows.append([case, arrangement, *cells])
    failed = (f" Points without a result: {'; '.join(data.failures)}." if data.failures
              else "")
    sections = [table_section(
        "Oil supply: dead bands", f"Collar positions where neither face of the bearing carries "
        f"a film, at zero load, per Table 4 case (installed bearing at the case's nominal "
        f"point), oil supply per bearing (split equally between its sides) and arrangement "
        f"(computed, free tilt, {FLOW_POSITIONS}-position curves; issue 20, beyond the paper). "
        f"Directed: each pad its share of the supply, starved below the demand, its oil "
        f"reaching the leading edge as the case's [[bearings]] inlet_layer states (the rig "
        f"cases: a layer of uniform thickness across the pad's width, rig_supply R6); flooded "
        f"housing: every leading edge full, the supply setting the bath temperature. "
        f"CPU of the stage's main process in this run: {data.cpu_seconds:.0f} s (the pad "
        f"solves of its worker pool not counted; curves computed before come from the "
        f"cache). A case's bearings share its curves' computation: a supply too small for "
        f"one bearing leaves the case without a result.{failed}", rows)]
    captions = {
        "flow_dead_band.png": ("Oil supply: dead band", "The band of the float with no film "
                               "(shaded), against the supply, for each case; the arrangements "
                               "side by side."),
        "flow_face_modes.png": ("Oil supply: axial modes on each face", "Natural frequency of "
                                f"the rotor ({data.rotor_mass_kg:g} kg) with the collar resting "
                                "on each face of a dead band (that face's law at its band edge; "
                                "assumed: that bearing alone holds the shaft), or at the "
                                "zero-load equilibrium without a band. Where a starved film "
                                "ends, the face's stiffness is the table's one-sided slope at "
                                "the branch's end node: with a uniform-thickness inlet layer "
                                "the film ends at the flat gap the supply fills, its load "
                                "falling linearly to zero there (no jump; the slope the same "
                                "to 1 % for any load step); with the film-fraction inlet it "
                                "ends at a fold located in load to 1 % (the stiffness, a chord "
                                "over the last step, within about 4 % over steps of 10-20 %, "
                                "below the steeper slope next to the end, "
                                "bearing.side_curve.starved_branch); "
                                "the free massless pads' condensed damping has a pole "
                                "next to the end, whence the large or negative damping ratios "
                                "in flow.nc there."),
        "flow_tilting.png": ("Oil supply: tilting stiffness", "Collar tilting stiffness at the "
                             "zero-load equilibrium (zero where the collar floats in a dead "
                             "band: no film on either side)."),
        "flow_face_stiffness.png": ("Oil supply: loaded-face stiffness", "k = −dF/dx at the "
                                    "static equilibrium with the load on the direct face, per "
                                    "case, supply and arrangement (missing points: no position "
                                    "carries that load: beyond the table, or inside the jump "
                                    "at a starved film's end)."),
    }
    for name, (title, caption) in captions.items():
        sections.append(fig_section(title, caption, figures[name]))
    return sections


def nonsmooth_sections(data, figures: dict[str, str]) -> list[dict]:
    """The nonsmooth stage: the (load, flow) windows of each regime, what would confirm or
    refute each prediction, and the stage's figures with their captions.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.nonsmooth.NonsmoothData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    rows = [["case", "lubrication", "regime", "(load kN, supply l/min) points"]]
    for case, by_arr in data.windows().items():
        for arrangement, by_regime in by_arr.items():
            for regime, points in by_regime.items():
                rows.append([case, arrangement, regime,
                             ", ".join(f"({w:g}, {f:g})" for w, f in points)])
    if len(rows) == 1:
        rows.append(["every case", "both", "period-1 or no curves", "all"])
    failed = (f" Points without a result: {'; '.join(data.failures)}." if data.failures
              else "")
    sections = [table_section(
        "Response regimes", "Regime of the collar's forced response to the "
        f"paper's axial excitation ({data.excitation_N:g} N over {data.frequency_Hz[0]:g}-"
        f"{data.frequency_Hz[-1]:g} Hz) at each static load and oil supply (computed; issue 21, "
        "beyond the paper), on each Table 4 case's one-mass model with the flow stage's "
        "curves: harmonic balance with continuation and Floquet stability where the load has "
        "a static position on a film (period-doubling: a sub-harmonic line at half the forcing; "
        "neimark-sacker: a quasi-periodic window; unstable period-1: unstable points without "
        "a located crossing, e.g. unstable from the band's start); where the load lies inside the jump at a "
        "starved film's end the film's end acts as a stop, and the contact criterion of a mass "
        "on a stop decides: held (excitation below the load) or lifting off every cycle "
        "(an impacting oscillator: its steady state is classified by time integration in the "
        "next table). no response: harmonic balance did not converge at the band's start; "
        "where a directed supply's unloaded side ends its film inside the orbit, the force "
        "law jumps there by that side's load (a fold of the starved film), and harmonic "
        "balance, whose residual is then discontinuous in the coefficients, cannot converge "
        "across the jump; at such a point of a one-bearing case the steady state is integrated "
        "in time (studies.collar_motion) and given in the next table. On a directed "
        "supply's law (which declares its jumps) the Floquet multipliers are the Magnus "
        "monodromy's, with the saltation matrix of each crossing where an orbit reaches a "
        "dry end (solvers/saltation.py). Each response's Floquet "
        "multipliers, computed from the monodromy's steps without forming their product "
        "(solvers/product_spectrum.py), are checked against Liouville's formula (their product "
        "is det Φ = exp(−∮ C/m dt) along the orbit, exact for the steps as Σ tr Ω_k; "
        "`liouville_gap` in nonsmooth.nc); a response that misses it by more "
        "than an order of magnitude is named in the warnings: its stability and the "
        "bifurcations located from it are not trustworthy. A response whose orbits do not "
        "balance between their AFT samples (they cross a jump of the law) takes its regime "
        "from the steady state integrated in time through the jumps at its worst point, "
        "started on that orbit (the next table, 'HB not resolved'): period-1, or period-k, "
        "quasi-periodic, chaotic or not settled '(time integration)' (not settled: not "
        "periodic and the largest Lyapunov exponent negative, so the motion still converges "
        "at the end of the window: neither a torus nor chaos; or that exponent not converged, "
        "its estimates over the window's two halves disagreeing; or chaos or a torus not "
        "established beyond round-off by two standard errors and a second window; each after "
        "one more transient "
        "and window, periodic if that window is); `regime_method` in nonsmooth.nc "
        "says "
        "which regimes come from harmonic balance and which from time integration. Rows list only "
        "regimes other than period-1. "
        f"CPU of the stage in this run: {data.cpu_seconds:.0f} s (curves from the cache)."
        + failed, rows)]
    if data.lift_off:
        lrows = [["case", "point", "integrated because", "forcing [Hz]", "steady state",
                  "amplitude 0-pk [µm]", "off the film [%]", "strongest lines [Hz]"]]
        from thrustdyn.studies.rig.stages.nonsmooth import (
            LIFT_OFF_LYAPUNOV_MAX_PERIODS, LIFT_OFF_PERIODS,
        )

        for r in data.lift_off:
            st = r.result.state
            kind = f"periodic, period {st.period}" if st.kind == "periodic" else st.kind
            if np.isfinite(st.lyapunov_exponent):
                window = (f" over {st.lyapunov_intervals} periods after "
                          f"{st.lyapunov_lead_in_intervals}" if st.lyapunov_intervals else "")
                kind += f" (λ₁ = {st.lyapunov_exponent:.3g} 1/s{window}" + (
                    ")" if st.lyapunov_converged else
                    f", not converged: {st.lyapunov_halves[0]:.3g} and "
                    f"{st.lyapunov_halves[1]:.3g} 1/s over the window's halves)")
            if st.kind == "not settled" and st.reason:
                kind += f"; {st.reason}"
            lrows.append([data.cases[r.case], f"{data.arrangements[r.arrangement]}, "
                          f"{r.flow_l_min:g} l/min, {r.load_kN:g} kN",
                          {"lift-off": "lifts off the film's end",
                           "no HB response": "harmonic balance: no response",
                           "HB not resolved": "harmonic balance: not resolved in the AFT"}.get(
                              r.origin, r.origin), f"{r.result.frequency_Hz:g}",
                          kind, f"{m_to_um(r.result.amplitude_m):.3g}",
                          f"{100 * r.result.off_film_fraction:.0f}",
                          ", ".join(f"{ln.frequency_Hz:.1f} ({ln.kind})"
                                    for ln in st.lines[:3])])
        sections.append(table_section(
            "Lift-off motion", "The collar lifting off the film's end, and the points where "
            "harmonic balance gives no response, integrated in time "
            "(studies.collar_motion: the rotor mass on the bearing's law alone, started at rest "
            "on the film's end, or at the static position at a no-response point; the law's jumps at the sides' dry ends located as events, the "
            "rest on a jump held where both sides push at it; classified from the stroboscopic "
            "Poincaré set after the transient, the largest Lyapunov exponent estimated where "
            "the set is not periodic within 4 forcing periods, over a window that doubles from "
            f"{LIFT_OFF_PERIODS[2]} forcing periods, each after a lead-in as long as itself, "
            "until its two halves agree or up to "
            f"{LIFT_OFF_LYAPUNOV_MAX_PERIODS} periods; not settled where its estimates over "
            "the window's two halves still disagree; chaos or a torus only where a second "
            "estimate on the motion's continuation gives the same kind "
            "and a λ₁ within the halves test of the first, each λ₁ clearing its threshold "
            "by two standard errors, else not settled; a state not "
            "settled after the first window gets one more transient and window, and is "
            "periodic if that window is, solvers.steady_state; the reason of each state "
            "not settled is given): per case the lift-off point "
            "nearest the rig's supply at the lowest load, and every no-response point of a "
            "one-bearing case (the one-mass model there is the rotor on that law; with two "
            "bearings and the loader it is not, and such a point is not integrated).", lrows))
    sections.append(table_section(
        "What would confirm or refute", "Each prediction and the measurement "
        "that decides it (no experimental target is given).", [
            ["prediction", "measurement", "confirms", "refutes"],
            ["backbone: frequency against amplitude and load",
             "axial probe spectrum of free decays or taps at several static loads and "
             "supplies", "the ringing frequency falls with amplitude as drawn, rises with load",
             "a frequency independent of amplitude, or away from the backbone by more than "
             "the curves' resolution"],
            ["period doubling in the forced response",
             "probe spectrum during a slow sweep of the axial shaker through the band",
             "a line at half the forcing appearing and vanishing at the located frequencies",
             "no line at f/2 at those loads and supplies"],
            ["Neimark-Sacker (quasi-periodic) window",
             "probe spectrum and a once-per-cycle Poincare plot of the probe",
             "a line locked neither to the forcing nor to its sub-harmonics, a closed curve",
             "only harmonics of the forcing"],
            ["lift-off from the film's end",
             "probe displacement against the band edge, pad-load or film-thickness sensors",
             "film loss once per cycle when the excitation exceeds the load",
             "a film held through the cycle"],
            ["lift-off motion (table above): its kind, amplitude and lines",
             "axial probe spectrum and a once-per-forcing-period sample of the probe at the "
             "listed supply, load and forcing",
             "the listed lines (a line not locked to the forcing, near the collar's rattling "
             "frequency across the band; a spread once-per-period set where chaotic), a "
             "peak-to-peak motion of the order of the band",
             "a probe motion confined to the loaded film (peak-to-peak far below the band) or "
             "only harmonics of the forcing"],
            ["steady state at a no-response point (lift-off table, 'harmonic balance: no "
             "response')",
             "axial probe spectrum and a once-per-forcing-period sample of the probe at that "
             "supply, load and forcing",
             "the listed kind (a closed once-per-period set of k points where periodic, a "
             "spread set where chaotic) and lines",
             "another kind, or lines other than those listed"],
            ["period-2 branch (thick lines of the forced responses)",
             "the probe's line at half the forcing during a slow up- and down-sweep",
             "its amplitude following the drawn period-2 branch between its doublings",
             "a line at f/2 outside that interval, or of a different amplitude"],
            ["runout: no axial 1X, a 1X moment, a pad-passing axial line",
             "collar face runout (dial indicator), probe spectrum at speed",
             "an axial 1X line only as large as pad-to-pad differences explain; moments seen "
             "as a 1X tilt of the collar",
             "an axial 1X line growing with the runout"]]))
    captions = {
        "nonsmooth_backbones.png": ("Backbones", "Frequency of the free "
                                    "conservative oscillation of the rotor on each bearing's "
                                    "law against its amplitude (studies.rattling: the exact "
                                    "piecewise period; assumed: that bearing alone holds the "
                                    "shaft, no squeeze damping), per static load and supply. "
                                    "In a dead band the collar leaves the film and flies "
                                    "against the load: the frequency falls with amplitude."),
        "nonsmooth_regimes.png": ("Regime map", "The regime of the table "
                                  "above over (supply, load), per case and arrangement."),
        "nonsmooth_responses.png": ("Forced responses", "Largest collar "
                                    "amplitude of the period-1 branch's stable (solid) and "
                                    "unstable (dashed) pieces at each frequency (harmonic "
                                    "balance with continuation and Floquet stability), per "
                                    "load, at the supply of a located period doubling or "
                                    "Neimark-Sacker point if the panel's case has one, else "
                                    "the one nearest the rig's 166.6 l/min; dotted: a period "
                                    "doubling located on that branch; thick pale lines: the "
                                    "period-2 branch born there, switched onto and continued "
                                    "with its own stability where the switch succeeds (a "
                                    "doubling at a grazing of the film's end, whose multiplier "
                                    "jumps across -1, has no smooth switch: the warnings list "
                                    "them) (solid stable, dashed unstable; "
                                    "its collar motion has lines at half the forcing and its "
                                    "odd multiples); dash-dotted: a Neimark-Sacker point. The "
                                    "responses at every supply are in nonsmooth.nc."),
        "nonsmooth_runout.png": ("1X collar runout", "A face runout of "
                                 f"{data.runout_um:g} µm (zero-to-peak at the pivot radius, "
                                 "assumed) turning with the shaft (studies.collar_runout: the "
                                 "collar film law over one revolution, pads quasi-static, "
                                 "identical and equally spaced): the moment at 1X, and the "
                                 "axial response (the rotor on the loaded face, linearised) to "
                                 "the axial force at the pad-passing frequency N·Ω, the only "
                                 "axial line identical pads give (none at 1X). Inside a "
                                 "directed band, at loads within the jump at the loaded "
                                 "film's end, the collar rests on that end: the lines are the "
                                 "film's at its end (an upper bound: the film there carries "
                                 "the jump's upper load, the collar only W), and the collar "
                                 "stays held (no axial response) while the line's force is "
                                 "below the jump's margins W and W_end − W."),
    }
    for name, (title, caption) in captions.items():
        sections.append(fig_section(title, caption, figures[name]))
    return sections


def limit_cycles_sections(data, figures: dict[str, str]) -> list[dict]:
    """The limit_cycles stage: a table of the Hopf points (frequency, criticality, largest
    stable amplitude, hysteresis), the flow crossings and the stage's figures.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.limit_cycles.LimitCyclesData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    rows = [["case", "supply", "load [kN]", "frequency [Hz]", "criticality",
             "largest stable cycle [µm]", "hysteresis [kN]"]]
    for r in data.hopf:
        rows.append([r.case, f"{r.flow_l_min:g} l/min", f"{r.load_kN:.4g}",
                     f"{r.frequency_Hz:.2f}", r.criticality,
                     "none" if r.max_stable_amplitude_um is None
                     else f"{r.max_stable_amplitude_um:.3g}",
                     "none" if r.hysteresis_kN is None
                     else f"{r.hysteresis_kN[0]:.4g}-{r.hysteresis_kN[1]:.4g}"])
    located = getattr(data, "located_crossings", ())

    def crossing(c, w, a, b):
        for r in located:
            if r.case == c and r.load_kN == w and a <= r.flow_l_min <= b:
                return (f"{c} at {w:g} kN: {r.flow_l_min:.5g} ± {r.tolerance_l_min:g} l/min "
                        f"({r.frequency_Hz:.1f} Hz; stable "
                        f"{'above' if r.stabilising else 'below'}"
                        + ("" if getattr(r, "criticality", None) is None else
                           f"; nonlinear model: {r.criticality} Hopf point at "
                           f"{r.hopf_flow_l_min:.5g} l/min, {r.hopf_frequency_Hz:.1f} Hz, "
                           + ("no stable cycle" if r.max_stable_amplitude_um is None else
                              f"stable cycles up to {r.max_stable_amplitude_um:.3g} µm")
                           + ("" if r.hysteresis_l_min is None else
                              f", hysteresis over {r.hysteresis_l_min[0]:.5g}-"
                              f"{r.hysteresis_l_min[1]:.5g} l/min")
                           + ("" if r.time_amplitude_error is None else
                              f", time integration within {r.time_amplitude_error:.1e} in "
                              f"amplitude"))
                        + ")")
        return f"{c} at {w:g} kN between {a:g} and {b:g} l/min (not located)"

    crossings = "; ".join(crossing(*c) for c in data.flow_crossings)
    unstable = int((data.damping_ratio < 0).sum())
    failed = (f" Points without a result: {'; '.join(data.failures)}." if data.failures
              else "")
    text = (f"Hopf points of the collar with every pad on the nonlinear collar + pads model, "
            f"located along the load between neighbouring loads of the map where the linear "
            f"pad-stability model's least damped mode changes stability, at each directed "
            f"supply (split equally between the sides), per Table 4 case (installed bearing at "
            f"the case's nominal clearance, speed and inlet temperature; frictionless pivots: "
            f"an assumption). Amplitudes are the collar's axial displacement, zero to peak "
            f"(the axial probe). {unstable} of {data.damping_ratio.size} map points are "
            f"linearly unstable. "
            + ("No Hopf point along the load on the map. " if not data.hopf else "")
            + (f"Stability changes along the supply, located on the linear model (each supply "
               f"its own static THD state); at the loads of crossing_cycles_load_kN the "
               f"nonlinear model's Hopf point there, its criticality and its cycles, on film "
               f"tables built at the crossing and one node step either side and interpolated "
               f"linearly in the supply between them: {crossings}. " if crossings else "")
            + f"CPU of the stage in this run: {data.cpu_seconds:.0f} s.{failed}")
    sections = [table_section("Hopf points", text, rows) if data.hopf else
                {"title": "Hopf points", "text": text, "figures": []}]
    captions = {
        "limit_cycles_map.png": ("stability map", "Damping ratio of "
                                 "the least damped mode of the linear model against the load, "
                                 "one line per supply (below zero: the static state is "
                                 "unstable); stars: the Hopf points located on the nonlinear "
                                 "model; diamonds: the supplies, located between two of the "
                                 "map's, where the static state changes stability at that "
                                 "load."),
        "limit_cycles_supply_branches.png": ("limit cycles along the supply", "Zero-to-peak "
                                             "axial amplitude of the collar on the cycles "
                                             "from each change of stability along the supply "
                                             "where they were computed (Floquet stability: "
                                             "solid stable, dashed unstable); star: the "
                                             "nonlinear model's Hopf point, diamond: the "
                                             "linear model's crossing."),
        "limit_cycles_branches.png": ("limit cycles", "Zero-to-peak "
                                      "axial amplitude of the collar on each branch of cycles "
                                      "against the load (Floquet stability: solid stable, "
                                      "dashed unstable)."),
    }
    for name, (title, caption) in captions.items():
        if name in figures:
            sections.append(fig_section(title, caption, figures[name]))
    return sections


def ssv_sections(data, figures: dict[str, str]) -> list[dict]:
    """The ssv stage: a table of the predicted lines (the findings) and, per case, the maps of
    the dominant mechanism and of the predicted line.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.ssv.SsvStageData
    figures : dict of str to str
        Figure file name -> path relative to the out folder.

    Returns
    -------
    list of dict
    """
    options = data.options  # the probe and lateral force the stage used
    merged = ("Points whose result was merged from the other stages, per case: " + "; ".join(
        f"{label}: {n.get('nonsmooth', 0)} sub-harmonic verdicts (nonsmooth), "
        f"{n.get('limit_cycles', 0)} limit cycles (limit_cycles)"
        for label, n in data.merged.items()) + ". ") if data.merged else ""
    rows = [["case", "mechanism", "line [Hz]", "amplitude [µm]", "where"]]
    for f in data.findings():
        rows.append([f["case"], f["mechanism"],
                     "-" if f["line_Hz"] is None else f"{f['line_Hz']:.1f}",
                     "not predicted" if f["amplitude_um"] is None else f"{f['amplitude_um']:.3g}",
                     f["where"]])
    failed = (f" Points without a result: {'; '.join(data.failures)}." if data.failures
              else "")
    loads = ", ".join(f"{v:g}" for v in data.loads_kN)
    flows = ", ".join(f"{v:g}" for v in data.flows_l_min)
    sections = [table_section(
        "Axial lines: predicted lines", "Every mechanism that puts a line on the axial probe "
        f"somewhere on each Table 4 case's map over static load ({loads} kN) and oil supply per "
        f"bearing ({flows} l/min) in both oil-supply arrangements, directed supply and flooded "
        "housing (one panel each in the maps): axial resonance (the axial "
        "chain linearised at its static state, under the case's excitation amplitude), bending "
        f"mode via collar tilt (coupled rotor, probe on the last collar at r = "
        f"{options.probe_radius_m:g} m, under an assumed {options.lateral_force_N:g} N of lateral "
        "force), dead-band rattling (the band over the amplitudes the "
        "dead band allows), pad instability (linear collar + pads model), limit cycle (where "
        "the limit_cycles stage's grid covers the point, its cycle at that load; elsewhere "
        "sought where the collar + pads model is unstable, along the load and, where no Hopf "
        "point lies along it, along the flow about the point and by time integration from "
        "the perturbed static state"
        + ("" if options.limit_cycle else "; switched off") + "), sub-harmonic response "
        "(period doubling or Neimark-Sacker point under the case's excitation, from the "
        "nonsmooth stage's scan where its grid covers the point, else by harmonic balance, "
        f"and under the axial lines of a {options.runout_um:g} µm 1X collar runout, assumed"
        + ("" if options.subharmonic else "; switched off") + "). " + merged
        + "A case with one installed bearing carries the "
        "load on that bearing's direct face, the thrust on the shaft. Computed with the flow stage's 9-position "
        f"curves (from the cache); CPU of the stage's main process: {data.cpu_seconds:.0f} s "
        f"(issue 23, beyond the paper).{failed}", rows)]
    for key, label in zip(data.case_keys, data.cases):
        for stem, title, caption in (
                ("ssv_dominant", "dominant mechanism", "The mechanism whose line dominates at "
                 "each point: a self-excited line first (limit cycle, pad instability), then "
                 "dead-band rattling, then the forced line of largest predicted amplitude; grey "
                 "where no mechanism puts a line on the probe."),
                ("ssv_line_frequency", "predicted line frequency", "Frequency of the dominant "
                 "mechanism's line (a rattling band's geometric centre)."),
                ("ssv_line_amplitude", "predicted line amplitude", "Zero-to-peak amplitude at "
                 "the axial probe of the dominant mechanism's line (blank where it predicts "
                 f"none): linear gains times a force, for a bending mode an assumed "
                 f"{options.lateral_force_N:g} N of "
                 "lateral force, for an axial resonance the case's excitation amplitude, so it "
                 "scales with that force and is an order of magnitude, not a bound.")):
            name = f"{stem}_{key}.png"
            if name in figures:
                sections.append(fig_section(f"Axial lines, {label}: {title}", caption,
                                            figures[name]))
    return sections


STAGE_SECTIONS = {"pad_maps": pad_maps_sections, "bearing_curves": bearing_curves_sections,
                  "frequency_response": frequency_response_sections,
                  "waterfalls": waterfalls_sections, "lateral": lateral_sections,
                  "chain": chain_sections, "coupled": coupled_sections,
                  "transient": transient_sections,
                  "summary": summary_sections, "stability": stability_sections,
                  "flow": flow_sections, "nonsmooth": nonsmooth_sections,
                  "limit_cycles": limit_cycles_sections, "ssv": ssv_sections}
"""The section writer of each stage, by stage name."""
