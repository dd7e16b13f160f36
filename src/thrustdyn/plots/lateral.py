"""Figures of the lateral rotor model in the form of the paper's Figs. 7, 21 and 22."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from thrustdyn.units import m_to_mm  # noqa: E402


def _whirl_style(whirl_ratio) -> str:
    """A Campbell line's style: solid where the mode whirls forward over at least half the
    speeds (whirl ratio > 0), else dashed."""
    return "-" if np.mean(np.asarray(whirl_ratio) > 0) >= 0.5 else "--"


def _campbell_axes(ax, speed, top_Hz: float) -> None:
    """A Campbell diagram's axes: labels, the speed range, frequencies from 0 to 5 % above
    the highest drawn [Hz], a light grid."""
    ax.set(xlabel="Rotor speed [rpm]", ylabel="Damped frequency Im λ/2π [Hz]",
           xlim=(speed[0], speed[-1]), ylim=(0, 1.05 * top_Hz))
    ax.grid(alpha=0.3)


def plot_campbell(campbell, title: str | None = None, highlight_speed_rpm: float | None = None):
    """Natural frequencies vs speed, forward solid / backward dashed, with the 1X line (Fig. 21).

    Parameters
    ----------
    campbell : thrustdyn.models.lateral.CampbellDiagram
        speed_rpm [rpm], frequency_Hz [Hz] (speed × mode), whirl_ratio (> 0 forward),
        one_x_Hz [Hz].
    title : str, optional
        Axes title.
    highlight_speed_rpm : float, optional
        A speed marked by a vertical line [rpm].

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(9.0, 5.0), constrained_layout=True)
    speed = campbell.speed_rpm
    f = campbell.frequency_Hz
    for m in range(f.shape[1]):
        style = _whirl_style(campbell.whirl_ratio[:, m])
        ax.plot(speed, f[:, m], style, color=f"C{(m // 2) % 10}", lw=1.4,
                label=f"eigenvalue {m + 1} ({'FW' if style == '-' else 'BW'})")
    ax.plot(speed, campbell.one_x_Hz, "k-", lw=1.0, label="1X")
    if highlight_speed_rpm is not None:
        ax.axvline(highlight_speed_rpm, color="0.5", ls=":", lw=1.0,
                   label=f"study speed {highlight_speed_rpm:g} rpm")
    _campbell_axes(ax, speed, max(f.max(), campbell.one_x_Hz.max()))
    # outside the axes, right: the legend never hides a curve
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    if title:
        ax.set_title(title)
    return fig


def plot_campbell_faces(band, faces, title: str | None = None,
                        highlight_speed_rpm: float | None = None):
    """Campbell lines of a collar in a dead band: inside the band (no tilting stiffness) and
    with the collar resting on each face, one colour per face, forward solid / backward dashed.

    Parameters
    ----------
    band : thrustdyn.models.lateral.CampbellDiagram
        The diagram inside the band (speed_rpm [rpm], frequency_Hz [Hz], whirl_ratio,
        one_x_Hz [Hz]).
    faces : sequence of (str, CampbellDiagram)
        Per face: its legend text and its diagram (same speeds).
    title : str, optional
        Axes title.
    highlight_speed_rpm : float, optional
        A speed marked by a vertical line [rpm].

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(9.0, 6.5), constrained_layout=True)
    speed = band.speed_rpm
    top = max(band.frequency_Hz.max(), band.one_x_Hz.max())
    drawn = [("in the band (no film: no tilting stiffness)", band, "0.55", 2.4)]
    # each face's lines a little thinner than the one before: lines that coincide stay visible
    drawn += [(label, d, f"C{i % 10}", max(2.0 - 0.6 * i, 0.8))
              for i, (label, d) in enumerate(faces)]
    for label, d, colour, width in drawn:
        for m in range(d.frequency_Hz.shape[1]):
            ax.plot(speed, d.frequency_Hz[:, m], _whirl_style(d.whirl_ratio[:, m]),
                    color=colour, lw=width)
        ax.plot([], [], "-", color=colour, lw=width, label=label)
        top = max(top, d.frequency_Hz.max())
    ax.plot(speed, band.one_x_Hz, "k-", lw=1.0, label="1X")
    if highlight_speed_rpm is not None:
        ax.axvline(highlight_speed_rpm, color="0.5", ls=":", lw=1.0,
                   label=f"study speed {highlight_speed_rpm:g} rpm")
    ax.plot([], [], "k-", lw=1.0, label="solid: forward whirl")
    ax.plot([], [], "k--", lw=1.0, label="dashed: backward whirl")
    _campbell_axes(ax, speed, top)
    # below the axes: the legend never hides a curve and leaves the axes their width
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
    if title:
        ax.set_title(title)
    return fig


def plot_mode_shapes(modal, modes=(0, 1), collar_nodes=(), bearing_nodes=(), title=None,
                     dof: str = "v"):
    """Vertical displacement shape of the chosen modes along the rotor, the collars drawn as
    short bars normal to the deflected axis to show their tilt (Fig. 22).

    Parameters
    ----------
    modal : thrustdyn.models.lateral.ModalResult
        node_positions_m [m], shape(mode, dof), frequency_Hz [Hz], whirl, speed_rpm [rpm].
    modes : sequence of int
        Mode indices (0-based), one panel each.
    collar_nodes, bearing_nodes : sequence of int
        Nodes of the collars (drawn as tilted bars) and of the journal supports (▲).
    title : str, optional
        Figure title.
    dof : str
        'v' (vertical) or 'u' (horizontal) displacement.

    Returns
    -------
    matplotlib.figure.Figure
        Positions in mm, shapes normalised to a largest entry of 1.
    """
    modes = list(modes)
    fig, axes = plt.subplots(len(modes), 1, figsize=(8.0, 2.6 * len(modes)), squeeze=False,
                             sharex=True, constrained_layout=True)
    z = modal.node_positions_m
    length = z[-1] - z[0]
    for ax, m in zip(axes[:, 0], modes):
        w = modal.shape(m, dof)
        phase = np.exp(-1j * np.angle(w[np.argmax(np.abs(w))]))
        w = (w * phase).real
        slope_dof = "theta_x" if dof == "v" else "theta_y"
        sign = -1.0 if dof == "v" else 1.0  # ∂v/∂z = −θx, ∂u/∂z = θy
        slope = sign * (modal.shape(m, slope_dof) * phase).real
        ax.axhline(0, color="0.6", lw=0.8)
        z_mm, margin_mm = m_to_mm(z), m_to_mm(0.02 * length)
        ax.plot(z_mm, w, "C0-o", ms=2.5, lw=1.5)
        ax.set(xlim=(z_mm[0] - margin_mm, z_mm[-1] + margin_mm), ylim=(-1.3, 1.3))
        for n in bearing_nodes:
            ax.plot(z_mm[n], -1.15, "k^", ms=8)
        _draw_collars(ax, z, w, slope, collar_nodes)
        ax.set(ylabel=f"lateral displacement {dof}\n[-] (largest entry 1)",
               title=f"mode {m + 1}: f_d {modal.frequency_Hz[m]:.1f} Hz, "
                     f"{modal.whirl[m]} whirl, "
                     f"{modal.speed_rpm:g} rpm")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("axial position z [mm]")
    if title:
        fig.suptitle(title)
    return fig


class _NormalBar(Line2D):
    """A bar of a given half-length [pt] through (x, y), normal to the slope dy/dx as drawn:
    its ends are placed in display space when it is drawn, at the axes' final place and size
    (so the plotted tilt is the true tilt of the plotted curve at any layout and resolution)."""

    def __init__(self, x, y, slope, half_pt, **kwargs):
        super().__init__([x, x], [y, y], **kwargs)
        self._anchor, self._slope, self._half_pt = (x, y), slope, half_pt

    def draw(self, renderer):
        """Place the ends normal to the curve in display space, then draw the line.

        Parameters
        ----------
        renderer : matplotlib.backend_bases.RendererBase
        """
        to_px = self.axes.transData
        (x, y), half_px = self._anchor, renderer.points_to_pixels(self._half_pt)
        p0 = to_px.transform((x, y))
        t = to_px.transform((x + 1.0, y + self._slope)) - p0  # 1 unit along x
        normal = np.array([-t[1], t[0]]) / np.hypot(*t) * half_px
        ends = to_px.inverted().transform(np.array([p0 - normal, p0 + normal]))
        self.set_data(ends[:, 0], ends[:, 1])
        super().draw(renderer)


def _draw_collars(ax, z_m, w, slope_per_m, nodes, half_pt=12.96):
    """Bars normal to the deflected axis at the collar nodes (z in mm; half-length 12.96 pt,
    18 px at 100 dpi), placed in display space when drawn."""
    for n in nodes:
        ax.add_line(_NormalBar(m_to_mm(z_m[n]), w[n], slope_per_m[n] / m_to_mm(1.0), half_pt,
                               color="C3", lw=4, solid_capstyle="butt"))


def plot_rotor_model(rotor, title: str | None = None):
    """Mass and stiffness radii along the rotor (Fig. 7), supports (▲), disks as bars of half
    height √(2·Ip/m) (the outer radius of a thin solid disk of that inertia).

    Parameters
    ----------
    rotor : thrustdyn.models.lateral.RotorModel
        node_positions_m [m], elements (outer/inner and stiffness diameters [m]), disks
        (mass_kg, polar_inertia_kg_m2, node), bearings (node).
    title : str, optional
        Title of the upper panel.

    Returns
    -------
    matplotlib.figure.Figure
        Positions and radii in mm.
    """
    fig, (ax_m, ax_k) = plt.subplots(2, 1, figsize=(8.0, 4.8), sharex=True,
                                     constrained_layout=True)
    z = m_to_mm(rotor.node_positions_m)
    for ax, diameters in ((ax_m, lambda e: (e.outer_diameter_m, e.inner_diameter_m)),
                          (ax_k, lambda e: (e.stiff_outer, e.stiff_inner))):
        sections = []  # per element its wall above and below the axis, one collection per panel
        for i, e in enumerate(rotor.elements):
            ro, ri = (m_to_mm(0.5 * d) for d in diameters(e))  # radii [mm]
            sections += [[(z[i], ri), (z[i + 1], ri), (z[i + 1], ro), (z[i], ro)],
                         [(z[i], -ro), (z[i + 1], -ro), (z[i + 1], -ri), (z[i], -ri)]]
        ax.add_collection(PolyCollection(sections, facecolors="0.75", edgecolors="0.3",
                                         linewidths=0.5))
    for d in rotor.disks:
        r = m_to_mm(np.sqrt(2 * d.polar_inertia_kg_m2 / d.mass_kg))
        ax_m.plot([z[d.node]] * 2, [-r, r], "C3-", lw=4, label=d.name or "disk")
    for b in rotor.bearings:
        for ax in (ax_m, ax_k):
            ax.plot(z[b.node], 0, "k^", ms=8)
    ax_m.set(ylabel="mass radius [mm]", title=title or "FE rotor model")
    ax_k.set(ylabel="stiffness radius [mm]", xlabel="axial position z [mm]")
    for ax in (ax_m, ax_k):
        ax.set_aspect("auto")
        ax.grid(alpha=0.3)
    return fig
