"""Figure of limit-cycle branches: the axial probe's amplitude against the parameter, stable
and unstable cycles, the Hopf points and the folds of cycles."""

from __future__ import annotations

import numpy as np


def plot_limit_cycles(branches, hopf_points, parameter_label: str, title: str, dof: int = 0,
                      parameter_range=None, note: str | None = None):
    """Amplitude (max − min)/2 of DOF ``dof`` [µm] against the parameter.

    Parameters
    ----------
    branches : sequence of LimitCycleBranch
        The branches (solvers.limit_cycle).
    hopf_points : sequence of HopfPoint
        Drawn at zero amplitude, labelled with their criticality.
    parameter_label : str
        Axis label with the unit.
    title : str
        Figure title.
    dof : int
        The probe's DOF.
    parameter_range : (float, float), optional
        The scanned range (the x limits).
    note : str, optional
        A line written in the axes (e.g. why nothing is drawn).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from thrustdyn.units import m_to_um

    fig, ax = plt.subplots(figsize=(7.0, 4.5))
    drawn = set()
    for b in branches:
        amp = m_to_um(b.amplitude_m[:, dof])
        p = b.value
        stable = np.asarray(b.stable, bool)
        for flag, style, label in ((True, "-", "stable cycles"), (False, "--", "unstable cycles")):
            y = np.where(stable == flag, amp, np.nan)
            # join each run to its neighbour so the two styles meet
            edges = np.flatnonzero(np.diff(stable.astype(int)) != 0)
            for e in edges:
                y[e if np.isnan(y[e]) else e + 1] = amp[e if np.isnan(y[e]) else e + 1]
            if np.any(np.isfinite(y)):
                ax.plot(p, y, style, color="C0" if flag else "C3",
                        label=None if label in drawn else label)
                drawn.add(label)
        for f in b.folds:
            ax.plot(f.value, m_to_um(f.amplitude_m[dof]), "kv",
                    label=None if "fold of cycles" in drawn else "fold of cycles")
            drawn.add("fold of cycles")
    for h in hopf_points:
        label = f"Hopf point ({h.criticality})"
        ax.plot(h.value, 0.0, "o", color="C2", label=None if label in drawn else label)
        drawn.add(label)
    if parameter_range is not None:
        ax.set_xlim(*parameter_range)
    if note:
        import textwrap

        ax.text(0.5, 0.5, textwrap.fill(note, 48), transform=ax.transAxes, ha="center",
                va="center")
    ax.set_xlabel(parameter_label)
    ax.set_ylabel("collar axial amplitude, zero to peak [µm]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if drawn:
        ax.legend()
    fig.tight_layout()
    return fig
