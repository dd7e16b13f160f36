"""Figures of bearing curves in the form of the paper's Figs. 10, 11, 15, 17 and 19.

Each function takes one BearingCurves or a family (a list, with labels) and returns a Figure:
positions in µm from the direct side, forces in kN, damping in kN·s/mm.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from thrustdyn.units import m_to_um, n_m_to_n_um, n_s_m_to_kn_s_mm, n_to_kn  # noqa: E402


def _family(curves, labels):
    family = list(curves) if isinstance(curves, (list, tuple)) else [curves]
    if labels is None:
        labels = [None] * len(family)
    return family, list(labels)


def _positions(c, n=300):
    return np.linspace(c.x_min_m, c.x_max_m, n)


def plot_forces(curves, labels=None, title: str | None = None):
    """(a) both sides' loads and (b) net force F(x) vs collar position (Figs. 10, 15, 17, 19).

    Positions in µm from the direct side, forces in kN (log scale for the side loads).

    Parameters
    ----------
    curves : BearingCurves or list of BearingCurves
        One bearing's curves or a family (SI: positions [m], forces [N], damping [N·s/m]).
    labels : list of str, optional
        One per member of the family.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    family, labels = _family(curves, labels)
    named = any(labels)
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for i, (c, label) in enumerate(zip(family, labels)):
        color = f"C{i}"
        x = _positions(c)
        w_d, w_r = c.side_load(x)
        f, _ = c.force(x)
        x_um = m_to_um(x)
        # a named family: (b)'s legend names the colours, (a)'s only the two line styles
        ax_a.plot(x_um, n_to_kn(w_d), color=color, label="_" if named else "direct")
        ax_a.plot(x_um, n_to_kn(w_r), color=color, ls="--",
                  label="_" if named else "reverse")
        ax_b.plot(x_um, n_to_kn(f), color=color, label=label)
    ax_a.set(xlabel="collar position x [µm]", ylabel="side load [kN]", yscale="log",
             title="(a) stiffness force of each side")
    ax_b.set(xlabel="collar position x [µm]", ylabel="net force F(x) [kN]",
             title="(b) net force (+ towards the reverse side)")
    ax_b.axhline(0.0, color="k", lw=0.5)
    if named:
        ax_a.plot([], [], color="0.3", label="direct side")
        ax_a.plot([], [], color="0.3", ls="--", label="reverse side")
    ax_a.legend(fontsize=8, loc="upper center")
    if named:
        ax_b.legend(fontsize=8)
    for ax in (ax_a, ax_b):
        ax.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    return fig


def plot_damping(curves, labels=None, title: str | None = None):
    """Squeeze damping C(x) vs collar position, total and per side (Fig. 11).

    Positions in µm, damping in kN·s/mm (log scale).

    Parameters
    ----------
    curves : BearingCurves or list of BearingCurves
        One bearing's curves or a family (SI: positions [m], forces [N], damping [N·s/m]).
    labels : list of str, optional
        One per member of the family.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    family, labels = _family(curves, labels)
    fig, ax = plt.subplots(figsize=(6.5, 4.2), constrained_layout=True)
    largest = []  # the largest |C| drawn: sets the linear range of a symmetric log scale
    signed = False
    for i, (c, label) in enumerate(zip(family, labels)):
        x = _positions(c)
        total, _ = c.damping(x)
        signed = signed or bool(np.any(total < 0))
        largest.append(float(np.max(np.abs(n_s_m_to_kn_s_mm(total)), initial=0.0)))
        c_d, c_r = c.side_damping(x)
        tag = f" ({label})" if label else ""
        x_um = m_to_um(x)
        ax.plot(x_um, n_s_m_to_kn_s_mm(total), color=f"C{i}", label=f"total{tag}")
        ax.plot(x_um, n_s_m_to_kn_s_mm(c_d), color=f"C{i}", ls=":", lw=0.8)
        ax.plot(x_um, n_s_m_to_kn_s_mm(c_r), color=f"C{i}", ls="--", lw=0.8)
    ax.set(xlabel="collar position x [µm]", ylabel="damping C(x) [kN·s/mm]",
           title=f"squeeze damping ({family[0].tilt_mode} tilt); dotted direct, dashed reverse")
    if signed:  # negative free-tilt damping on a starved branch: a symmetric log scale
        ax.set_yscale("symlog", linthresh=1e-2 * max(largest))  # linear within 1 % of max
        ax.axhline(0.0, color="k", lw=0.5)
    else:
        ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return fig


def plot_stiffness(curves, labels=None, title: str | None = None):
    """Linearised stiffness k(x) = −dF/dx vs collar position.

    Positions in µm, stiffness in N/µm (log scale).

    Parameters
    ----------
    curves : BearingCurves or list of BearingCurves
        One bearing's curves or a family (SI: positions [m], forces [N], damping [N·s/m]).
    labels : list of str, optional
        One per member of the family.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    family, labels = _family(curves, labels)
    fig, ax = plt.subplots(figsize=(6.5, 4.2), constrained_layout=True)
    for i, (c, label) in enumerate(zip(family, labels)):
        x = _positions(c)
        ax.plot(m_to_um(x), n_m_to_n_um(c.stiffness(x)), color=f"C{i}", label=label)
    ax.set(xlabel="collar position x [µm]", ylabel="stiffness k(x) [N/µm]", yscale="log")
    ax.grid(True, alpha=0.3)
    if any(labels):
        ax.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return fig
