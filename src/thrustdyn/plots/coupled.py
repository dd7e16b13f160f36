"""Figures of the coupled axial–lateral rotor (studies/coupled.py): Campbell diagram coloured by
the axial probe participation, probe receptances and spectrum, mode shapes with the collar tilt,
nonlinear probe responses."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from thrustdyn.units import m_to_um, rpm_to_hz


def plot_coupled_campbell(campbell, title: str | None = None,
                          band_Hz: tuple[float, float] | None = None) -> Figure:
    """Modes vs speed, each point coloured by its axial probe participation (0–1), with 1X.

    Parameters
    ----------
    campbell : thrustdyn.models.coupled.CoupledCampbell
    title : str, optional
    band_Hz : (float, float), optional
        Frequency range shown [Hz] (default 0 to the largest frequency).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(7.5, 5.0), constrained_layout=True)
    speeds, f, part, kinds = [], [], [], []
    for s, m in zip(campbell.speed_rpm, campbell.modes):
        speeds += [s] * m.damped_frequency_Hz.size
        f += list(m.damped_frequency_Hz)
        part += list(m.axial_probe_participation)
        kinds += list(m.kind)
    speeds, f, part = np.array(speeds), np.array(f), np.array(part)
    markers = {"axial": "s", "bending": "o", "mixed": "D"}
    sc = None
    for word, marker in markers.items():
        sel = np.array([k.startswith(word) for k in kinds], dtype=bool)
        if sel.any():
            sc = ax.scatter(speeds[sel], f[sel], c=part[sel], cmap="viridis", vmin=0, vmax=1,
                            marker=marker, s=16, label=f"{word} modes")
    ax.plot(campbell.speed_rpm, rpm_to_hz(campbell.speed_rpm), "k-", lw=1.0, label="1X")
    ax.plot(campbell.speed_rpm, campbell.speed_rpm / 30.0, "k--", lw=1.0, label="2X")
    if sc is not None:
        fig.colorbar(sc, ax=ax, label="axial probe participation [-]")
    top = band_Hz[1] if band_Hz else (f.max() if f.size else 1.0) * 1.05
    ax.set(xlabel="rotor speed [rpm]", ylabel="damped frequency Im λ/2π [Hz]",
           xlim=(campbell.speed_rpm[0], campbell.speed_rpm[-1]),
           ylim=(band_Hz[0] if band_Hz else 0.0, top))
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(title or "Coupled Campbell diagram (colour: axial probe participation)")
    return fig


def _panel_note(ax, text: str) -> None:
    """A note on what a panel does not draw, above the panel at its left (clear of the curves);
    inside the lower left on a panel that carries the figure's title."""
    if ax.get_subplotspec().is_first_row():
        ax.text(0.02, 0.06, text, transform=ax.transAxes, fontsize=8)
    else:
        ax.set_title(text, loc="left", fontsize=8)


def plot_probe_receptances(receptances: dict, collar: int, title: str | None = None) -> Figure:
    """|probe| per unit input vs frequency for each input (axial, lateral force, unbalance).

    Parameters
    ----------
    receptances : dict of str to thrustdyn.models.coupled.Receptance
    collar : int
        Index of the probe's collar (its axial displacement is drawn too).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(len(receptances), 1, figsize=(7.5, 2.4 * len(receptances) + 0.6),
                             sharex=True, constrained_layout=True, squeeze=False)
    units = {"axial force": "µm/kN", "lateral force": "µm/kN", "unbalance": "µm/(kg·m)"}
    scale = {"axial force": 1e9, "lateral force": 1e9, "unbalance": 1e6}
    for ax, (name, r) in zip(axes[:, 0], receptances.items()):
        p = scale[name] * np.abs(r.probe)
        w = scale[name] * np.abs(r.collar_axial[:, collar])
        ax.semilogy(r.frequency_Hz, p, "C0-", label="probe")
        if not np.any(w > 0):  # zero by symmetry: at or below its noise floor everywhere
            _panel_note(ax, "collar axial w: below the noise floor (zero by symmetry)")
        elif np.max(w) > 1e-6 * np.max(p):
            ax.semilogy(r.frequency_Hz, w, "C1--", label="probe collar, axial w")
        else:
            ax.text(0.02, 0.06, "collar axial w < 1e-6 × probe (decoupled)",
                    transform=ax.transAxes, fontsize=8)
        ax.set_ylabel(f"receptance [{units[name]}]\n{_INPUT_WORDS.get(name, name)}")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("frequency [Hz]")
    axes[0, 0].set_title(title or "Probe receptance per input")
    return fig


def plot_probe_spectrum(spectrum, title: str | None = None) -> Figure:
    """Amplitude spectrum of the probe signal [µm] vs frequency in orders of the excitation.

    Parameters
    ----------
    spectrum : thrustdyn.models.coupled.reduced.ProbeSpectrum
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(7.5, 4.0), constrained_layout=True)
    f0 = spectrum.excitation_frequency_Hz
    amp = m_to_um(np.maximum(spectrum.amplitude_m, 1e-300))
    ax.semilogy(spectrum.frequency_Hz / f0, amp, "C0-", lw=1.0, label="probe spectrum")
    if getattr(spectrum, "noise_floor_m", 0.0) > 0:
        ax.axhline(m_to_um(spectrum.noise_floor_m), color="0.4", ls=":", lw=1.0,
                   label="floor of lines the HB orbit does not hold")
        ax.legend(fontsize=8, loc="upper right")
    ax.set(xlabel=f"frequency / excitation frequency ({f0:.1f} Hz) [-]",
           ylabel="probe amplitude [µm]", xlim=(0, 4),
           ylim=(max(amp[spectrum.frequency_Hz / f0 <= 4].max() * 1e-8, 1e-12),
                 amp.max() * 3))
    ax.grid(alpha=0.3, which="both")
    ax.set_title(title or "Probe spectrum (time integration)")
    return fig


def plot_coupled_mode_shapes(modes, system, indices, title: str | None = None) -> Figure:
    """Lateral shapes (|u|, |v|) and axial shape |w| along the shaft of some modes, with the
    collar tilt drawn as a face line at each collar.

    Parameters
    ----------
    modes : thrustdyn.models.coupled.CoupledModes
    system : CoupledRotor
    indices : sequence of int
        Mode indices.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    z = np.asarray(system.rotor.node_positions_m)
    n = len(indices)
    fig, axes = plt.subplots(max(n, 1), 1, figsize=(7.5, 2.3 * max(n, 1) + 0.6),
                             sharex=True, constrained_layout=True, squeeze=False)
    for row, (ax, i) in enumerate(zip(axes[:, 0], indices)):
        phi = modes.shapes[:, i]
        u = np.array([phi[system.node_dof(k, "u")] for k in range(z.size)])
        w = np.array([phi[system.node_dof(k, "w")] for k in range(z.size)])
        ref = np.exp(-1j * np.angle(u[np.argmax(np.abs(u))])) if np.any(u) else 1.0
        scale = max(np.abs(u).max(), np.abs(w).max(), 1e-300)
        ax.plot(z, (u * ref).real / scale, "C0-", label="lateral u (real part)")
        ax.plot(z, (w * ref).real / scale, "C1--", label="axial w (real part)")
        for n_collar, c in enumerate(system.collars):
            k = c.node
            ty = (phi[system.node_dof(k, "theta_y")] * ref).real / scale
            # the collar face: a line through (z_k, u_k) of slope θy (a twentieth of the
            # shaft's length each side, to be seen)
            half = 0.05 * (z[-1] - z[0])
            du = ty * half
            ax.plot([z[k] - half, z[k] + half], [(u[k] * ref).real / scale - du,
                                                  (u[k] * ref).real / scale + du],
                    "C3-", lw=3, alpha=0.7,
                    label="collar (tilt θy)" if row == 0 and n_collar == 0 else None)
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_ylabel("normalised\ndisplacement [-]")
        ax.set_title(f"f_d {modes.damped_frequency_Hz[i]:.1f} Hz, {modes.kind[i]}, "
                     "probe participation "
                     f"{modes.axial_probe_participation[i]:.2f}", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, loc="upper left")
    axes[-1, 0].set_xlabel("axial position along the shaft [m]")
    if title:
        fig.suptitle(title)
    return fig


_INPUT_WORDS = {"axial force": "under the axial force",
                "lateral force": "under the lateral force", "unbalance": "under the unbalance"}
"""The excitation input of each nonlinear response, as the y label's second line says it."""


def plot_nonlinear_probe(responses: dict, title: str | None = None) -> Figure:
    """Probe harmonics 1ω and 2ω [µm] vs excitation frequency per nonlinear response (one
    panel per excitation input), unstable points marked.

    Parameters
    ----------
    responses : dict of str to CoupledFrequencyResponse
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(len(responses), 1, figsize=(7.5, 2.4 * len(responses) + 0.6),
                             sharex=True, constrained_layout=True, squeeze=False)
    for ax, (name, r) in zip(axes[:, 0], responses.items()):
        f = r.frequency_Hz
        first = m_to_um(r.probe_harmonics_m[:, 1])
        ax.semilogy(f, first, "C0-", label="probe, harmonic 1ω")
        if r.probe_harmonics_m.shape[1] > 2:
            second = m_to_um(r.probe_harmonics_m[:, 2])
            if not np.any(second > 0):  # zero by symmetry: at or below its noise floor
                _panel_note(ax, "probe 2ω: below the noise floor (zero by symmetry)")
            elif np.max(second) > 1e-8 * np.max(first):  # round-off is not drawn
                ax.semilogy(f, second, "C1--", label="probe, harmonic 2ω")
            else:
                ax.text(0.02, 0.06, "2ω below 1e-8 × 1ω (none)", transform=ax.transAxes,
                        fontsize=8)
        bad = ~r.response.stable
        if bad.any():
            ax.semilogy(f[bad], m_to_um(r.probe_harmonics_m[bad, 1]), "rx", label="unstable")
        ax.set_ylabel(f"probe amplitude [µm]\n{_INPUT_WORDS.get(name, name)}")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="best")
    axes[-1, 0].set_xlabel("excitation frequency [Hz]")
    axes[0, 0].set_title(title or "Nonlinear probe response (harmonic balance)")
    return fig
