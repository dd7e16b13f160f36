"""Figures of a sensitivity map in the form of the paper's Figs. 13, 14, 18 and 20.

Each function takes a thrustdyn.studies.waterfall.SensitivityMap and returns a Figure;
amplitudes zero-to-peak in µm, frequencies in Hz.
"""

from __future__ import annotations

import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from thrustdyn.units import m_to_um  # noqa: E402


def _label(smap) -> str:
    from thrustdyn.plots.labels import axis_label

    return axis_label(smap.parameter, smap.parameter_units)


def _words(smap) -> str:
    from thrustdyn.plots.labels import quantity_words

    return quantity_words(smap.parameter).lower()


def _low_branch(smap, i):
    """The low stable solution only where it differs from the high one (bi-stable)."""
    hi, lo = smap.amplitude_max_stable_m[i], smap.amplitude_min_stable_m[i]
    return np.where(np.isfinite(lo) & (lo < hi), lo, np.nan)


def _interior_crests(smap) -> np.ndarray:
    """(n_values,) True where the crest is a resonance peak inside the swept band (at an end
    of the band the largest amplitude is the band's edge, not a peak)."""
    return np.asarray(smap.peak_interior, dtype=bool) & np.isfinite(smap.peak_frequency_Hz)


def _edge_crest_note(smap, crest) -> str:
    """The note for the values whose crest is only the band's edge."""
    n_edge = int(np.count_nonzero(~crest))
    every = "every value" if n_edge == crest.size else f"{n_edge} of {crest.size} values"
    return (f"No resonance peak inside the band for {every}: the largest amplitude is at an "
            f"end of the band ({smap.frequency_Hz[0]:.1f}-{smap.frequency_Hz[-1]:.1f} Hz), "
            "so no crest is drawn there.")


def plot_waterfall_3d(smap, title: str | None = None):
    """Amplitude vs excitation frequency, one line per parameter value (Fig. 13a form):
    stable solutions solid (high and low), unstable branch dashed, resonance peaks (crests
    inside the band) dotted; a note names the values without a peak in the band.

    Parameters
    ----------
    smap : thrustdyn.studies.waterfall.SensitivityMap
        The map: frequency_Hz [Hz], values (in parameter_units), amplitudes [m] on the grid,
        crests, natural frequencies [Hz], bi-stable intervals [Hz].
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
        Amplitude zero-to-peak in µm.
    """
    fig = plt.figure(figsize=(8.5, 6.0), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    f = smap.frequency_Hz
    colors = plt.cm.viridis(np.linspace(0.0, 0.9, max(smap.n_values, 1)))
    unstable_drawn = False
    p1 = "period-1 branch, " if any(getattr(smap, "period2_branches", ())) else ""
    for i, v in enumerate(smap.values):
        y = np.full_like(f, v)
        ax.plot(f, y, m_to_um(smap.amplitude_max_stable_m[i]), color=colors[i], lw=1.4,
                label=f"{p1}stable" if i == 0 else None)
        ax.plot(f, y, m_to_um(_low_branch(smap, i)), color=colors[i], lw=1.4)
        if np.any(np.isfinite(smap.amplitude_unstable_m[i])):  # only what is drawn
            ax.plot(f, y, m_to_um(smap.amplitude_unstable_m[i]), color="crimson", lw=1.0,
                    ls="--", label=None if unstable_drawn else f"{p1}unstable")
            unstable_drawn = True
    _draw_period2(ax, smap, three_d=True)
    crest = _interior_crests(smap)
    if np.any(crest):  # a crest at an end of the band is no peak: not drawn
        ax.plot(smap.peak_frequency_Hz[crest], smap.values[crest],
                m_to_um(smap.peak_amplitude_m[crest]), "k.", ms=5, ls="",
                label="resonance peak (crest)")
    ax.set(xlabel="Excitation frequency [Hz]", ylabel=_label(smap),
           zlabel="Amplitude (0-pk) [µm]")
    ax.view_init(elev=28, azim=-60)
    ax.legend(loc="upper left", fontsize=8)
    if not np.all(crest):
        fig.text(0.99, 0.93, textwrap.fill(_edge_crest_note(smap, crest), 48), fontsize=7,
                 color="0.3", ha="right", va="top").set_in_layout(False)
    ax.set_title(title or f"Waterfall over {_words(smap)}")
    return fig


def _draw_period2(ax, smap, three_d: bool) -> None:
    """The period-2 branches of each value (SensitivityMap.period2_branches): in the
    waterfall, amplitude against frequency at the value (stable solid, unstable dotted); in
    the top view, the frequency span of its stable part at the value (the unstable part would
    lie under it). One legend entry per kind drawn."""
    labelled = set()
    kinds = ((True, "-"), (False, ":")) if three_d else ((True, "-"),)
    for vi, branches in zip(smap.values, getattr(smap, "period2_branches", ())):
        for _, f2, a2, st in branches:
            for stable, style in kinds:
                keep = st if stable else ~st
                if not np.any(keep):
                    continue
                what = (f"period-2 branch, {'stable' if stable else 'unstable'} "
                        "(lines at f/2 and its odd multiples)")
                label = None if what in labelled else what
                labelled.add(what)
                if three_d:
                    ax.plot(f2, np.full_like(f2, vi), np.where(keep, m_to_um(a2), np.nan),
                            color="darkorange", ls=style, lw=2.0, label=label)
                else:
                    ax.plot(np.where(keep, f2, np.nan), np.full_like(f2, vi), color="magenta",
                            ls=style, lw=4.0 if stable else 1.5, alpha=0.8, label=label)


def plot_top_view(smap, at_frequency_Hz: float | None = None, title: str | None = None,
                  reference_Hz=None, reference_label: str = "reference frequency"):
    """Top view of the waterfall (Fig. 13b form): largest stable amplitude as colour over
    (frequency, parameter), the crest, the linearised natural frequency, the bi-stable
    intervals, the period doublings of the period-1 branches (where the period-2 branches are
    born) and, if given, the line of a fixed excitation frequency (default: the map's) and
    a reference frequency per parameter value (reference_Hz, e.g. a measured SSV signature).

    Parameters
    ----------
    smap : thrustdyn.studies.waterfall.SensitivityMap
        The map: frequency_Hz [Hz], values (in parameter_units), amplitudes [m] on the grid,
        crests, natural frequencies [Hz], bi-stable intervals [Hz].
    at_frequency_Hz : float, optional
        Fixed excitation frequency drawn [Hz] (default: the map's).
    title : str, optional
        Axes title.
    reference_Hz : array_like, optional
        One frequency per parameter value [Hz].
    reference_label : str
        Its legend entry.

    Returns
    -------
    matplotlib.figure.Figure
        Colour: largest stable amplitude zero-to-peak in µm.

    Raises
    ------
    InputError
        If reference_Hz does not hold one frequency per value.
    """
    at_frequency_Hz = smap.at_frequency_Hz if at_frequency_Hz is None else at_frequency_Hz
    fig, ax = plt.subplots(figsize=(7.5, 5.0), constrained_layout=True)
    f, v = smap.frequency_Hz, smap.values
    z = np.ma.masked_invalid(m_to_um(smap.amplitude_max_stable_m))
    if v.size > 1 and f.size > 1:
        mesh = ax.pcolormesh(f, v, z, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label="largest stable amplitude (0-pk) [µm]")
    crest = _interior_crests(smap)
    if np.any(crest):  # a crest at an end of the band is no peak: not drawn
        ax.plot(np.where(crest, smap.peak_frequency_Hz, np.nan), v, "w-o", ms=4, lw=1.2,
                label="resonance peak (crest)", markeredgecolor="k")
    fn = np.asarray(smap.natural_frequency_Hz, dtype=float)
    inside = np.isfinite(fn) & (fn >= f[0]) & (fn <= f[-1])
    if np.any(inside):  # listed in the legend only where it is inside the band drawn
        ax.plot(fn, v, "k:", lw=1.2, label="linearised natural frequency")
    elif np.any(np.isfinite(fn)):
        side = "above" if np.nanmin(fn) > f[-1] else "below"
        lo, hi = f"{np.nanmin(fn):.0f}", f"{np.nanmax(fn):.0f}"
        ax.text(0.02, 0.02, f"linearised natural frequency {lo if lo == hi else lo + '–' + hi}"
                f" Hz: {side} this band", transform=ax.transAxes,
                fontsize=8, color="w" if v.size > 1 and f.size > 1 else "k")
    first = True
    for vi, intervals in zip(v, smap.bistable_intervals_Hz):
        for lo, hi in intervals:
            ax.plot([lo, hi], [vi, vi], color="orange", lw=3, alpha=0.9,
                    label="bi-stable interval" if first else None)
            first = False
    _draw_period2(ax, smap, three_d=False)
    doublings = [(fd, vi) for vi, found in zip(v, smap.period_doublings) for fd, _ in found]
    if doublings:  # the period-1 branch's period doublings: a period-2 branch born at each
        fd, vd = np.array(doublings).T
        ax.plot(fd, vd, "rx", ms=7, mew=1.8, ls="none",
                label="period doubling: period-2 branch born (a line at half the excitation)")
    notes = [] if np.all(crest) else [_edge_crest_note(smap, crest)]
    if at_frequency_Hz is not None:
        if f[0] < at_frequency_Hz < f[-1]:
            ax.axvline(at_frequency_Hz, color="red", ls="--", lw=1.5,
                       label=f"excitation {at_frequency_Hz:.1f} Hz")
        else:  # on the band's edge: a line there would hide under the frame
            notes.append(f"Fixed excitation frequency {at_frequency_Hz:.1f} Hz: the band's "
                         "edge.")
    if reference_Hz is not None:
        ref = np.asarray(reference_Hz, dtype=float).ravel()
        if ref.size != v.size:
            from thrustdyn.errors import InputError

            plt.close(fig)
            raise InputError("reference_Hz", ref.tolist(), f"needs one frequency per value "
                             f"({v.size})")
        ax.plot(ref, v, "r--s", ms=4, lw=1.2, label=reference_label)
    ax.set(xlabel="excitation frequency [Hz]", ylabel=_label(smap),
           xlim=(f[0], f[-1]), title=title or f"Top view of the map over {_words(smap)}")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="best")
    if notes:
        note = ax.text(0.01, 0.99, "\n".join(textwrap.fill(n, 70) for n in notes),
                       transform=ax.transAxes, va="top", fontsize=7,
                       bbox={"facecolor": "white", "alpha": 0.85, "linewidth": 0})
        note.set_in_layout(False)  # inside the axes: the layout keeps the axes' size
    return fig


def plot_amplitude_at_frequency(smap, title: str | None = None):
    """Amplitude at the fixed excitation frequency vs the parameter (Fig. 14 form): the low
    and high stable solutions (distinct where bi-stable) and the unstable one.

    Parameters
    ----------
    smap : thrustdyn.studies.waterfall.SensitivityMap
        The map: frequency_Hz [Hz], values (in parameter_units), amplitudes [m] on the grid,
        crests, natural frequencies [Hz], bi-stable intervals [Hz].
        It must hold a fixed excitation frequency (at_frequency_Hz).
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
        Amplitude zero-to-peak in µm.

    Raises
    ------
    InputError
        If the map has no fixed excitation frequency.
    """
    if smap.at_frequency_Hz is None:
        from thrustdyn.errors import InputError

        raise InputError("at_frequency_Hz", None, "the map was computed without a fixed "
                         "excitation frequency")
    fig, ax = plt.subplots(figsize=(6.5, 4.2), constrained_layout=True)
    v = smap.values
    high = np.asarray(m_to_um(smap.at_frequency_high_stable_m), dtype=float)
    low = np.asarray(m_to_um(smap.at_frequency_low_stable_m), dtype=float)
    unstable = np.asarray(m_to_um(smap.at_frequency_unstable_m), dtype=float)
    # where the response is single-valued the two stable solutions coincide: one line, one entry
    bistable = bool(np.any(np.isfinite(high) & np.isfinite(low)
                           & ~np.isclose(high, low, rtol=1e-9, atol=0.0)))
    if bistable:
        ax.plot(v, high, "o-", color="C3", label="stable, high")
        ax.plot(v, low, "s-", color="C0", label="stable, low")
    else:
        ax.plot(v, np.where(np.isfinite(low), low, high), "s-", color="C0", label="stable")
    if np.any(np.isfinite(unstable)):
        ax.plot(v, unstable, "x--", color="0.4", label="unstable")
    drawn = np.concatenate([a[np.isfinite(a)] for a in (high, low, unstable)])
    if drawn.size and np.ptp(drawn) <= 1e-3 * np.max(np.abs(drawn)):
        # a flat response: show it flat around its value, not its round-off magnified
        mid = float(np.mean(drawn))
        if mid > 0:
            ax.set_ylim(0.0, 2.0 * mid)
    ax.ticklabel_format(axis="y", useOffset=False)
    ax.set(xlabel=_label(smap), ylabel="Amplitude (0-pk) [µm]",
           title=title or f"Response at {smap.at_frequency_Hz:.1f} Hz vs {_words(smap)}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig
