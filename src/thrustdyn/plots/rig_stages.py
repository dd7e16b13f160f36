"""Figures of the main job's stages (studies/rig/stages), drawn from each stage's result.

One generator per stage, ``<stage>_figures(data)``, yields (file name, Figure) pairs in the
order the report shows them; the run saves and closes each before the next is drawn. The file
names are the ones the report sections (studies/rig/sections.py) reference. Figure forms
follow the paper's (named in each stage's report captions); units in the axis labels.
"""

from __future__ import annotations

from collections.abc import Iterator

from matplotlib.figure import Figure

from thrustdyn.solvers.continuation import FrequencyResponse

FigureItem = tuple[str, Figure]


def pad_maps_figures(data) -> Iterator[FigureItem]:
    """``pad_maps_<bearing>.png``: pressure, temperature, flow regime of one pad (Figs. 8-9).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.pad_maps.PadMapsData
        Side load [N], speed [rpm], inlet temperature [°C], one pad solution per bearing.

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.pad_maps import plot_pad_maps
    from thrustdyn.units import n_to_kn

    for p in data.pads:
        title = (f"{p.bearing} ({p.parameter_set}, {p.n_pads} pads): side load "
                 f"{n_to_kn(data.side_load_N):g} kN, {data.speed_rpm:g} rpm, inlet "
                 f"{data.inlet_temperature_C:g} °C")
        yield f"pad_maps_{p.bearing}.png", plot_pad_maps(p.solution, title=title)


def bearing_curves_figures(data) -> Iterator[FigureItem]:
    """``forces_<family>.png`` per family (Figs. 10, 15, 17, 19), and for the nominal family
    ``damping_nominal.png`` (Fig. 11) and ``stiffness_nominal.png``.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.bearing_curves.BearingCurvesData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.bearing_curves import plot_damping, plot_forces, plot_stiffness

    for fam in data.families:
        family, labels = list(fam.curves), list(fam.labels)
        point = (f"{fam.speed_rpm:g} rpm, {fam.inlet_temperature_C:g} °C"
                 if fam.name == "nominal" else fam.title)
        yield f"forces_{fam.name}.png", plot_forces(family, labels, f"Film forces: {point}")
        if fam.name == "nominal":
            yield "damping_nominal.png", plot_damping(family, labels,
                                                      f"Squeeze damping: {point}")
            yield "stiffness_nominal.png", plot_stiffness(family, labels,
                                                          f"Film stiffness: {point}")


def frequency_response_figures(data) -> Iterator[FigureItem]:
    """``frf_nominal.png``, ``frf_nominal_wide.png`` (if the band was widened),
    ``frf_load_family.png`` (Fig. 12) and ``backbones_load_family.png``.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.frequency_response.FrequencyResponseData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.response import plot_frequency_response
    from thrustdyn.plots.rig import plot_backbones

    band = data.band_Hz
    nominal = f"{data.nominal_load_kN:g} kN"
    head = f"{data.case_name}: A0 = {data.excitation_N:g} N, H = {data.harmonics}"
    yield "frf_nominal.png", plot_frequency_response(
        [FrequencyResponse.from_dataset(data.nominal.responses[0])], [nominal], title=head)
    if data.wide is not None:
        yield "frf_nominal_wide.png", plot_frequency_response(
            [data.wide], [nominal], title=f"{head}, {band[0]:g}-{data.wide_top_Hz:.0f} Hz")
    labels = [f"{v:g} kN" for v in data.family_kN]
    yield "frf_load_family.png", plot_frequency_response(
        [FrequencyResponse.from_dataset(p.response) for p in data.loads], labels,
        title=f"Frequency response vs static load, A0 = {data.excitation_N:g} N")
    yield "backbones_load_family.png", plot_backbones(
        [p.backbone for p in data.loads], labels, band,
        "Backbones vs static load (free conservative oscillation)")


def waterfalls_figures(data) -> Iterator[FigureItem]:
    """Per study: ``waterfall_<study>_3d.png`` (Figs. 13a, 18a, 20a), ``_top.png`` (13b),
    ``_at_frequency.png`` (14, 18b, 20b), ``_responses.png`` (12, 16).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.waterfalls.WaterfallsData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.response import plot_frequency_response
    from thrustdyn.plots.waterfall import (
        plot_amplitude_at_frequency,
        plot_top_view,
        plot_waterfall_3d,
    )

    for m in data.maps:
        smap, label, name = m.smap, f"{m.title} study", f"waterfall_{m.study}"
        yield f"{name}_3d.png", plot_waterfall_3d(smap, f"Waterfall, {label}")
        yield f"{name}_top.png", plot_top_view(smap, title=f"Top view, {label}")
        yield f"{name}_at_frequency.png", plot_amplitude_at_frequency(smap)
        yield f"{name}_responses.png", plot_frequency_response(
            [FrequencyResponse.from_dataset(ds) for ds in smap.responses],
            [f"{v:g} {smap.parameter_units}" for v in m.values],
            title=f"Frequency responses, {label}")


def lateral_figures(data) -> Iterator[FigureItem]:
    """``rotor_model.png`` (Fig. 7), ``campbell.png`` (Fig. 21), ``mode_shapes.png``
    (Fig. 22), all with the collar tilting stiffness of the first Table 4 study.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.lateral.LateralData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.lateral import plot_campbell, plot_mode_shapes, plot_rotor_model

    k_label = data.tilting_label
    yield "rotor_model.png", plot_rotor_model(data.rotor, "rig rotor FE model")
    yield "campbell.png", plot_campbell(data.campbell, f"Campbell diagram, {k_label}",
                                        highlight_speed_rpm=data.studies[0].speed_rpm)
    yield "mode_shapes.png", plot_mode_shapes(
        data.studies[0].effect.with_tilting, (0, 1), data.nodes.collars, data.nodes.journals,
        f"first bending modes, {k_label}")


def chain_figures(data) -> Iterator[FigureItem]:
    """``chain_modes.png`` and ``chain_stiffness.png`` (no paper figures).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.chain.ChainData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.chain import plot_chain_modes, plot_chain_stiffness

    yield "chain_modes.png", plot_chain_modes(data.modes,
                                              f"Axial modes of the chain ({data.kind})")
    yield "chain_stiffness.png", plot_chain_stiffness(data.sweep)


def coupled_figures(data) -> Iterator[FigureItem]:
    """``coupled_campbell.png``, ``probe_receptance.png``, ``coupled_mode_shapes.png`` (first
    Table 4 case), ``nonlinear_probe.png`` and ``probe_spectrum.png`` (loaded collar); no
    paper figures.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.coupled.CoupledData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.coupled import (
        plot_coupled_campbell, plot_coupled_mode_shapes, plot_nonlinear_probe,
        plot_probe_receptances, plot_probe_spectrum,
    )

    first = data.first
    title = data.cases[0].title
    yield "coupled_campbell.png", plot_coupled_campbell(
        first.campbell, f"Coupled Campbell diagram, {title} case (colour: probe participation)",
        band_Hz=(0.0, first.options.max_frequency_Hz))
    yield "probe_receptance.png", plot_probe_receptances(
        first.receptances, first.probe.collar, f"Probe receptance per input, {title} case")
    lo, hi = first.options.band_Hz
    idx = first.modes.select(lo, hi)[:4] or list(range(min(2, first.modes.frequency_Hz.size)))
    yield "coupled_mode_shapes.png", plot_coupled_mode_shapes(
        first.modes, first.system, idx, f"Coupled mode shapes, {title} case (collar tilt in red)")
    load = data.settings.nonlinear_static_load_kN
    yield "nonlinear_probe.png", plot_nonlinear_probe(
        data.nonlinear.nonlinear, f"Nonlinear probe response at {load:g} kN static load")
    yield "probe_spectrum.png", plot_probe_spectrum(
        data.nonlinear.spectrum, f"Probe spectrum, lateral force, {load:g} kN static load")


def transient_figures(data) -> Iterator[FigureItem]:
    """``load_law.png`` (Fig. 23), ``transient_case<k>.png`` per Table 8 excitation k (Fig. 24),
    ``envelopes.png`` (Fig. 25).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.transient.TransientData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.response import plot_time_response
    from thrustdyn.plots.rig import plot_envelopes, plot_load_law

    first = data.excitations[0].response
    yield "load_law.png", plot_load_law(first.t_s, first.load_N,
                                        f"Static load law 0-{data.settings.level_kN:g}-0 kN")
    for c in data.excitations:
        yield f"transient_case{c.number}.png", plot_time_response(
            c.response, 1.0 / c.frequency_Hz,
            title=f"Table 8 case {c.number}: {c.frequency_Hz:.1f} Hz ({c.phenomenon})")
    yield "envelopes.png", plot_envelopes(
        [c.response for c in data.excitations], [1.0 / c.frequency_Hz for c in data.excitations],
        [f"case {c.number}: {c.frequency_Hz:.1f} Hz" for c in data.excitations],
        "Peak-to-peak envelope per Table 8 case")


def summary_figures(data) -> Iterator[FigureItem]:
    """``table7.png``: axial vs bending natural frequencies (Table 7 as a figure).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.summary.SummaryData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.rig import plot_frequency_summary

    yield "table7.png", plot_frequency_summary(data.records(),
                                               "Axial vs bending natural frequencies")


def stability_figures(data) -> Iterator[FigureItem]:
    """``modes_<study>.png`` per Table 4 case (every mode at its nominal point) and
    ``<map key>.png`` per distinct stability map (no paper figures).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.stability.StabilityData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.pad_stability import plot_modes, plot_stability_map

    for c in data.cases:
        yield f"modes_{c.study}.png", plot_modes(
            c.nominal, f"{c.title}: {', '.join(c.installed)}, cl {c.clearance_um:g} µm, "
                       f"{c.speed_rpm:g} rpm, {c.inlet_temperature_C:g} °C, "
                       f"{c.static_load_kN:g} kN")
    for key, m in data.maps.items():
        case = next(c for c in data.cases if key in (c.load_map, c.temperature_map))
        yield f"{key}.png", plot_stability_map(
            m, f"Least damped mode, {', '.join(case.installed)} ({case.title} case)")


def _distinct_flow_cases(data) -> list[tuple[str, int]]:
    """(label, index) of the flow stage's cases, cases with identical results drawn once
    (e.g. two Table 4 studies sharing a nominal point), their labels joined."""
    import numpy as np

    arrays = (data.dead_band_um, data.loaded_face_stiffness_N_m, data.face_frequency_Hz,
              data.tilting_stiffness_Nm_rad)
    groups: list[list[int]] = []
    for i in range(len(data.cases)):
        for group in groups:
            j = group[0]
            if all(np.array_equal(a[i], a[j], equal_nan=True) for a in arrays):
                group.append(i)
                break
        else:
            groups.append([i])
    out = []
    for group in groups:
        bearing = data.cases[group[0]].split(": ")[-1]
        studies = " / ".join(data.cases[i].split(": ")[0] for i in group)
        out.append((f"{studies}: {bearing} (float {data.clearance_um[group[0]]:g} µm)", group[0]))
    return out


def flow_figures(data) -> Iterator[FigureItem]:
    """The flow stage's figures, the two oil-supply arrangements side by side:
    ``flow_dead_band.png``, ``flow_face_modes.png``, ``flow_tilting.png`` and
    ``flow_face_stiffness.png`` (the loaded-face stiffness against load per case and flow);
    cases with identical results drawn once.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.flow.FlowData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    flows = np.asarray(data.flows_l_min)
    cases = _distinct_flow_cases(data)
    n = len(cases)

    def grid(title, ylabel, xlabel, xscale="log", yscale="linear", sharey="row"):
        fig, axes = plt.subplots(n, 2, figsize=(11, 2.6 * n + 0.8), sharex=True, sharey=sharey,
                                 squeeze=False, constrained_layout=True)
        for r, (label, _) in enumerate(cases):
            for c, arrangement in enumerate(data.arrangements):
                ax = axes[r, c]
                ax.set(xscale=xscale, yscale=yscale, title=f"{label}, {arrangement}")
                ax.title.set_fontsize(9)
                ax.grid(True, which="both", alpha=0.3)
            axes[r, 0].set_ylabel(ylabel)
        for c in range(2):
            axes[-1, c].set_xlabel(xlabel)
        fig.suptitle(title)
        return fig, axes

    supply = "oil supply per bearing [l/min]"
    fig, axes = grid("Dead band at zero load: collar positions where neither face carries a "
                     "film (shaded; free tilt; dotted: no curves at that supply)",
                     "collar position x [µm]", supply)
    for r, (label, i) in enumerate(cases):
        for c in range(2):
            ax = axes[r, c]
            low, high = data.dead_band_um[i, c, :, 0], data.dead_band_um[i, c, :, 1]
            ax.set_xlim(flows[0] / 1.2, flows[-1] * 1.2)
            ax.set_ylim(0.0, data.clearance_um[i])
            if np.all(np.isnan(low)):
                ax.text(0.5, 0.5, "no dead band at these supplies", transform=ax.transAxes,
                        ha="center", va="center")
                continue
            ax.fill_between(flows, low, high, color="C0", alpha=0.3, label="dead band")
            ax.plot(flows, low, "o-", color="C0", ms=3)
            ax.plot(flows, high, "o-", color="C0", ms=3)
            failed = np.isnan(low) & np.all(np.isnan(data.face_frequency_Hz[i, c]), axis=-1)
            for f in flows[failed]:
                ax.axvline(f, color="0.5", ls=":", lw=1)
            ax.legend(fontsize=7, loc="upper right")
    yield "flow_dead_band.png", fig

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True, constrained_layout=True)
    for c, (ax, arrangement) in enumerate(zip(axes, data.arrangements)):
        for k, (label, i) in enumerate(cases):
            f = data.face_frequency_Hz[i, c]
            alike = np.allclose(f[:, 0], f[:, 1], rtol=1e-9, equal_nan=True)
            ax.plot(flows, f[:, 0], "o-", color=f"C{k}", ms=3,
                    label=f"{label}" + ("" if alike else ", direct face"))
            if not alike:
                ax.plot(flows, f[:, 1], "s--", color=f"C{k}", ms=3, label=f"{label}, reverse face")
        ax.set(xscale="log", yscale="log", xlabel=supply, title=f"{arrangement} lubrication")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("natural frequency [Hz]")
    fig.suptitle(f"Axial mode of the rotor ({data.rotor_mass_kg:g} kg) with the collar on a face "
                 "of the dead band (one line where both faces agree), or at the zero-load "
                 "equilibrium without a band", fontsize=10)
    yield "flow_face_modes.png", fig

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True, constrained_layout=True)
    for c, (ax, arrangement) in enumerate(zip(axes, data.arrangements)):
        for k, (label, i) in enumerate(cases):
            if not np.isfinite(data.tilting_stiffness_Nm_rad[i, c]).any():
                continue
            ax.plot(flows, data.tilting_stiffness_Nm_rad[i, c], "o-", color=f"C{k}", ms=3,
                    label=label)
        ax.set(xscale="log", xlabel=supply, title=f"{arrangement} lubrication")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("tilting stiffness [N·m/rad]")
    fig.suptitle("Collar tilting stiffness at zero load (0 in a dead band: no film; missing: "
                 "no curves at that supply)")
    yield "flow_tilting.png", fig

    fig, axes = grid("Loaded-face stiffness k = −dF/dx against load (missing points: no position "
                     "carries the load)", "stiffness [N/m]", "static load on the direct face [kN]",
                     yscale="log")
    for r, (label, i) in enumerate(cases):
        for c in range(2):
            for k, flow in enumerate(data.flows_l_min):
                stiffness = data.loaded_face_stiffness_N_m[i, c, k]
                if not np.isfinite(stiffness).any():  # the legend lists only what is drawn
                    continue
                axes[r, c].plot(data.loads_kN, stiffness, "o-", ms=3, color=f"C{k}",
                                label=f"{flow:g} l/min")
            if axes[r, c].get_legend_handles_labels()[0]:
                axes[r, c].legend(fontsize=7, ncol=2)
    yield "flow_face_stiffness.png", fig


def nonsmooth_figures(data) -> Iterator[FigureItem]:
    """The nonsmooth stage's figures: ``nonsmooth_backbones.png`` (frequency against
    amplitude per bearing, arrangement, load and supply), ``nonsmooth_regimes.png`` (the
    response regime over (supply, load)), ``nonsmooth_responses.png`` (the forced-response
    envelopes at the supply nearest the rig's 166.6 l/min) and ``nonsmooth_runout.png`` (the
    runout's 1X moment and pad-passing axial response against load).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.nonsmooth.NonsmoothData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    import matplotlib.pyplot as plt
    import numpy as np
    REGIMES = data.regimes

    flows = np.asarray(data.flows_l_min)
    k_rig = int(np.argmin(np.abs(flows - 166.6)))
    n_arr = len(data.arrangements)
    styles = ["-", "--", ":", "-.", (0, (5, 1, 1, 1))]

    nb = len(data.bearings)
    shown_flows = sorted({k_rig, len(flows) - 1})  # the rig's supply and the largest
    fig, axes = plt.subplots(nb, n_arr, figsize=(11, 2.7 * nb + 0.8), sharex=True,
                             squeeze=False, constrained_layout=True)
    for b, label in enumerate(data.bearings):
        for j, arrangement in enumerate(data.arrangements):
            ax = axes[b, j]
            drawn_styles = []
            for n_style, k in enumerate(shown_flows):
                for m, load in enumerate(data.loads_kN):
                    f = data.backbone_frequency_Hz[b, j, k, m]
                    if np.isfinite(f).sum() < 2:
                        continue
                    first = not any(line.get_label() == f"{load:g} kN" for line in ax.lines)
                    ax.plot(data.backbone_amplitude_um[b, j, k, m], f, marker="o", ms=2.5,
                            ls=styles[n_style], color=f"C{m}",
                            label=f"{load:g} kN" if first else "_nolegend_")
                    if n_style not in drawn_styles:
                        drawn_styles.append(n_style)
            for n_style in drawn_styles:  # a key of the line style, drawn in every colour
                ax.plot([], [], color="k", marker="o", ms=2.5, ls=styles[n_style],
                        label=f"{flows[shown_flows[n_style]]:g} l/min")
            ax.set(xscale="log", title=f"{label}, {arrangement}", ylabel="frequency [Hz]")
            ax.title.set_fontsize(9)
            ax.grid(True, which="both", alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6, ncol=2)
            else:
                ax.text(0.5, 0.5, "no backbone (no static position)", transform=ax.transAxes,
                        ha="center", va="center")
    for j in range(n_arr):
        axes[-1, j].set_xlabel("amplitude, half peak-to-peak [µm]")
    fig.suptitle("Backbones of the collar on each bearing's law (colour: static load; line "
                 "style: supply per bearing)", fontsize=10)
    yield "nonsmooth_backbones.png", fig

    nc = len(data.cases)
    colours = ["0.85", "C2", "C3", "C4", "C0", "C1", "0.4", "C5", "C6", "C8", "C9", "C7"]
    fig, axes = plt.subplots(nc, n_arr, figsize=(11, 2.4 * nc + 1.2), squeeze=False,
                             constrained_layout=True)
    handles, shown = [], set()
    for i, case in enumerate(data.cases):
        for j, arrangement in enumerate(data.arrangements):
            ax = axes[i, j]
            for code in np.unique(data.regime[i, j]):
                kk, mm = np.nonzero(data.regime[i, j] == code)
                first = int(code) not in shown
                h = ax.scatter(kk, mm, s=260, marker="s", color=colours[int(code)],
                               edgecolors="0.3",
                               label=REGIMES[int(code)] if first else "_nolegend_")
                if first:
                    shown.add(int(code))
                    handles.append(h)
            gap = getattr(data, "liouville_gap", None)
            if gap is not None:  # multipliers off Liouville's formula: stability not trusted
                kk, mm = np.nonzero(gap[i, j] > data.liouville_orders)
                if kk.size:
                    label = ("stability not trustworthy (multipliers off Liouville's "
                             "formula)")
                    h = ax.scatter(kk, mm, s=300, marker="s", facecolors="none",
                                   edgecolors="k", linewidths=1.6, hatch="///",
                                   label=label if label not in shown else "_nolegend_")
                    if label not in shown:
                        shown.add(label)
                        handles.append(h)
            for r in data.lift_off:  # the steady state integrated in time at that point
                if (r.case, r.arrangement) != (i, j):
                    continue
                st = r.result.state
                kind = (f"P{st.period}" if st.kind == "periodic" else
                        {"quasi-periodic": "QP", "not settled": "T?"}.get(st.kind, "chaos"))
                kk = int(np.argmin(np.abs(flows - r.flow_l_min)))
                mm = int(np.argmin(np.abs(np.asarray(data.loads_kN) - r.load_kN)))
                dark = REGIMES[int(data.regime[i, j, kk, mm])] in ("no response", "period-1")
                ax.text(kk, mm, kind, ha="center", va="center", fontsize=6,
                        color="w" if dark else "k")
            ax.set_xticks(range(len(flows)), [f"{f:g}" for f in flows])
            ax.set_yticks(range(len(data.loads_kN)), [f"{w:g}" for w in data.loads_kN])
            ax.set(title=f"{case}, {arrangement}", xlabel="oil supply per bearing [l/min]",
                   ylabel="static load [kN]", xlim=(-0.6, len(flows) - 0.4),
                   ylim=(-0.6, len(data.loads_kN) - 0.4))
            ax.title.set_fontsize(9)
    handles.sort(key=lambda h: REGIMES.index(h.get_label()) if h.get_label() in REGIMES
                 else len(REGIMES))
    fig.legend(handles=handles, loc="outside lower center", ncol=4, fontsize=8)
    fig.suptitle(f"Response regime to the axial excitation ({data.excitation_N:g} N, "
                 f"{data.frequency_Hz[0]:g}-{data.frequency_Hz[-1]:g} Hz) over (supply, load)"
                 + ("\ntext in a square: the steady state by time integration, forcing at "
                    + ", ".join(f"{f:.4g}" for f in sorted({r.result.frequency_Hz
                                                            for r in data.lift_off}))
                    + " Hz\n(Pk: periodic of period k, QP: quasi-periodic, chaos: chaotic, T?: "
                    "not settled within its window); "
                    "no response: harmonic balance did not converge"
                    if data.lift_off else ""), fontsize=10)
    yield "nonsmooth_regimes.png", fig

    fig, axes = plt.subplots(nc, n_arr, figsize=(11, 2.6 * nc + 0.8), sharex=True,
                             squeeze=False, constrained_layout=True)
    for i, case in enumerate(data.cases):
        for j, arrangement in enumerate(data.arrangements):
            ax = axes[i, j]
            # the supply of a located period doubling or Neimark-Sacker point, else the rig's
            found = np.flatnonzero(np.any((data.regime[i, j] == 2) | (data.regime[i, j] == 3),
                                          axis=-1))
            kp = int(found[0]) if found.size else k_rig
            for m, load in enumerate(data.loads_kN):
                env = data.stable_um[i, j, kp, m]
                unstable = data.unstable_um[i, j, kp, m]
                if np.isfinite(env).any():
                    ax.plot(data.frequency_Hz, env, "-", color=f"C{m}",
                            label=f"{load:g} kN, period-1, stable")
                if np.isfinite(unstable).any():
                    ax.plot(data.frequency_Hz, unstable, "--", color=f"C{m}",
                            label=f"{load:g} kN, period-1, unstable")
                for arr2, style, what in ((data.period2_stable_um, "-", "stable"),
                                          (data.period2_unstable_um, "--", "unstable")):
                    p2 = None if arr2 is None else arr2[i, j, kp, m]
                    if p2 is not None and np.isfinite(p2).any():
                        ax.plot(data.frequency_Hz, p2, style, color=f"C{m}", lw=2.2,
                                alpha=0.45, label=f"{load:g} kN, period-2 branch, {what} "
                                                  "(lines at f/2 and its odd multiples)")
                f2 = data.doubling_Hz[i, j, kp, m]
                if np.isfinite(f2):
                    ax.axvline(f2, color=f"C{m}", ls=":", lw=1,
                               label=f"{load:g} kN, period doubling: period-2 branch born "
                                     f"(line at {f2 / 2:.0f} Hz)")
                fq = data.neimark_sacker_Hz[i, j, kp, m]
                if np.isfinite(fq):
                    ax.axvline(fq, color=f"C{m}", ls="-.", lw=1,
                               label=f"{load:g} kN, Neimark-Sacker: quasi-periodic")
            ax.set(yscale="log", title=f"{case}, {arrangement}, {flows[kp]:g} l/min")
            ax.title.set_fontsize(9)
            ax.grid(True, which="both", alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6)
            else:
                ax.text(0.5, 0.5, "no response computed (no static position)",
                        transform=ax.transAxes, ha="center", va="center")
            ax.set_ylabel("collar amplitude 0-pk [µm]")
    for j in range(n_arr):
        axes[-1, j].set_xlabel("excitation frequency [Hz]")
    drawn2 = any(a is not None and np.isfinite(a).any()
                 for a in (data.period2_stable_um, data.period2_unstable_um))
    fig.suptitle(f"Forced responses to the axial excitation ({data.excitation_N:g} N): the "
                 "largest amplitude at each frequency\n" + (
                     "of the period-1 branch (thin) and of the period-2 branches born at its "
                     "period doublings (thick, pale)" if drawn2 else "of the period-1 branch "
                     "(no period-2 branch could be switched onto at its doublings)")
                 + "; supply: that of a located bifurcation, else the rig's", fontsize=10)
    yield "nonsmooth_responses.png", fig

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True)
    stop_drawn = False
    for b, label in enumerate(data.bearings):
        for j, arrangement in enumerate(data.arrangements):
            M = data.runout_moment_Nm[b, j, k_rig, :, 0]
            x = data.runout_response_um[b, j, k_rig, :, 1]
            x = np.where(x > 0, x, np.nan)  # 0: no line above the pad sum's round-off
            style = dict(color=f"C{b}", ls=styles[j], marker="o", ms=3,
                         label=f"{label}, {arrangement}")
            if np.isfinite(M).any():
                axes[0].plot(data.loads_kN, M, **style)
                stop = (np.zeros(M.shape, bool) if data.runout_on_stop is None
                        else data.runout_on_stop[b, j, k_rig] & np.isfinite(M))
                if stop.any():
                    axes[0].plot(np.asarray(data.loads_kN)[stop], M[stop], "o", ms=9,
                                 mfc="none", color="k", label="at rest on the film's end "
                                 "(upper bound)" if not stop_drawn else "_nolegend_")
                    stop_drawn = True
            if np.isfinite(x).any():
                axes[1].plot(data.loads_kN, x, **style)
    axes[0].set(ylabel="1X moment on the collar, 0-pk [N·m]",
                title="moment at 1X (tilts the collar)")
    axes[1].set(ylabel="axial collar response, 0-pk [µm]", yscale="log",
                title="axial response at the pad-passing frequency")
    for ax in axes:
        ax.set(xscale="log", xlabel="static load [kN]")
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle(f"Collar face runout {data.runout_um:g} µm (0-pk at the pivot radius) at "
                 f"{flows[k_rig]:g} l/min\n(circled: a load inside a band edge's jump, the "
                 "collar at rest on the film's end; its axial response is 0 while held, not "
                 "drawn where\nthe line exceeds the jump's margins; missing: where the collar "
                 "law's tables end, or no line above round-off)", fontsize=10)
    yield "nonsmooth_runout.png", fig


def limit_cycles_figures(data) -> Iterator[FigureItem]:
    """``limit_cycles_map.png``: per case (cases with identical maps drawn once), the linear
    model's least damped ζ against the load, one line per supply, the Hopf points located on
    the nonlinear model marked; ``limit_cycles_supply_branches.png`` (amplitude at the axial
    probe against the supply from the crossings where the cycles were computed) and
    ``limit_cycles_branches.png`` (against the load, stable cycles solid, unstable dashed)
    when there are any.

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.limit_cycles.LimitCyclesData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    groups: list[list[int]] = []
    for i in range(len(data.cases)):
        for group in groups:
            if np.array_equal(data.damping_ratio[i], data.damping_ratio[group[0]], equal_nan=True):
                group.append(i)
                break
        else:
            groups.append([i])
    fig, axes = plt.subplots(1, len(groups), figsize=(4.2 * len(groups), 3.8), squeeze=False,
                             sharey=True, sharex=True)
    span = max(data.loads_kN) - min(data.loads_kN)
    axes[0, 0].set_xlim(min(data.loads_kN) - 0.05 * span, max(data.loads_kN) + 0.05 * span)
    for ax, group in zip(axes[0], groups):
        i = group[0]
        for k, flow in enumerate(data.flows_l_min):
            z = data.damping_ratio[i, k]
            if np.any(np.isfinite(z)):  # shrinking markers: coinciding supplies stay visible
                ax.plot(data.loads_kN, z, "os^vD"[k % 5] + "-", ms=max(9 - 2 * k, 3),
                        label=f"{flow:g} l/min")
        names = {data.cases[j] for j in group}
        points = [r for r in data.hopf if r.case in names]
        if points:
            ax.plot([r.load_kN for r in points], np.zeros(len(points)), "k*", ms=11,
                    label="Hopf point (nonlinear model)")
        located = [r for r in getattr(data, "located_crossings", ()) if r.case in names]
        if located:
            ax.plot([r.load_kN for r in located], np.zeros(len(located)), "kd", ms=7, mfc="w",
                    label="supply where stability changes [l/min]")
            for r in located:
                ax.annotate(f"{r.flow_l_min:.0f}", (r.load_kN, 0.0), fontsize=7, ha="center",
                            xytext=(0, 6), textcoords="offset points")
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_title("\n".join(data.cases[j] for j in group), fontsize=9)
        ax.set_xlabel("static load [kN]")
        ax.legend(fontsize=8)
    axes[0, 0].set_ylabel("least damped mode's damping ratio ζ [-]")
    fig.suptitle("Self-excited vibration: stability of the collar and pads over load and supply")
    fig.tight_layout()
    yield "limit_cycles_map.png", fig
    along_supply = {}  # cases with the same crossing's branch drawn once
    for r in getattr(data, "located_crossings", ()):
        if r.branch_flow_l_min:
            key = (r.load_kN, r.branch_flow_l_min)
            along_supply.setdefault(key, []).append(r)
    if along_supply:
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for rows in along_supply.values():
            r = rows[0]
            flow = np.asarray(r.branch_flow_l_min)
            amp = np.asarray(r.branch_amplitude_um)
            stable = np.asarray(r.branch_stable, bool)
            names = " / ".join(x.case for x in rows)
            label = (f"{names}, {r.load_kN:g} kN ({r.hopf_frequency_Hz:.0f} Hz, "
                     f"{r.criticality})")
            # the label on a style that is drawn (a branch may have no stable cycle)
            line, = ax.plot(flow, np.where(stable, amp, np.nan), "-",
                            label=label if stable.any() else None)
            ax.plot(flow, np.where(~stable, amp, np.nan), "--", color=line.get_color(),
                    label=None if stable.any() else label)
            ax.plot([r.hopf_flow_l_min], [0.0], "*", color=line.get_color(), ms=10)
            ax.plot([r.flow_l_min], [0.0], "d", color=line.get_color(), mfc="w", ms=7)
        ax.plot([], [], "k*", label="Hopf point (nonlinear model)")
        ax.plot([], [], "kd", mfc="w", label="linear model's crossing")
        ax.set_xlabel("oil supply per bearing [l/min]")
        ax.set_ylabel("collar axial amplitude, zero to peak [µm]")
        ax.set_title("Limit cycles along the supply from its changes of stability\n"
                     "(solid stable, dashed unstable)")
        ax.ticklabel_format(axis="x", useOffset=False)
        ax.legend(fontsize=7)
        fig.tight_layout()
        yield "limit_cycles_supply_branches.png", fig
    if not data.hopf:
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for r in data.hopf:
        load = np.asarray(r.branch_load_kN)
        amp = np.asarray(r.branch_amplitude_um)
        stable = np.asarray(r.branch_stable, bool)
        line, = ax.plot(load, np.where(stable, amp, np.nan), "-",
                        label=f"{r.case}, {r.flow_l_min:g} l/min ({r.frequency_Hz:.0f} Hz, "
                              f"{r.criticality})")
        ax.plot(load, np.where(~stable, amp, np.nan), "--", color=line.get_color())
        ax.plot([r.load_kN], [0.0], "*", color=line.get_color(), ms=10)
    ax.set_xlabel("static load [kN]")
    ax.set_ylabel("collar axial amplitude, zero to peak [µm]")
    ax.set_title("Limit cycles from the Hopf points (solid stable, dashed unstable)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    yield "limit_cycles_branches.png", fig


def ssv_figures(data) -> Iterator[FigureItem]:
    """The ssv stage's figures, per distinct Table 4 case: ``ssv_dominant_<case>.png``,
    ``ssv_line_frequency_<case>.png`` and ``ssv_line_amplitude_<case>.png``
    (thrustdyn.plots.ssv).

    Parameters
    ----------
    data : thrustdyn.studies.rig.stages.ssv.SsvStageData

    Yields
    ------
    (str, matplotlib.figure.Figure)
    """
    from thrustdyn.plots.ssv import plot_dominant_mechanism, plot_predicted_line

    for key, label, m in zip(data.case_keys, data.cases, data.maps):
        ds = m.to_dataset()
        case = f"Table 4 {label} case"
        yield (f"ssv_dominant_{key}.png",
               plot_dominant_mechanism(ds, f"Dominant axial line mechanism, {case}"))
        yield (f"ssv_line_frequency_{key}.png",
               plot_predicted_line(ds, "line_frequency", f"Predicted axial line frequency, {case}"))
        yield (f"ssv_line_amplitude_{key}.png",
               plot_predicted_line(ds, "line_amplitude", f"Predicted axial line amplitude, {case}"))


STAGE_FIGURES = {"pad_maps": pad_maps_figures, "bearing_curves": bearing_curves_figures,
                 "frequency_response": frequency_response_figures,
                 "waterfalls": waterfalls_figures, "lateral": lateral_figures,
                 "chain": chain_figures, "coupled": coupled_figures,
                 "transient": transient_figures,
                 "summary": summary_figures, "stability": stability_figures,
                 "flow": flow_figures, "nonsmooth": nonsmooth_figures,
                 "limit_cycles": limit_cycles_figures, "ssv": ssv_figures}
"""The figure generator of each stage, by stage name."""
