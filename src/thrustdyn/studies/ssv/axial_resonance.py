"""A forced resonance of the axial system: the mode the axial probe sees, linearised at the
static state, and the probe's receptance there per newton of axial force.

For M·ẍ + C·ẋ + K·x = b·F·sin ωt (M, K = ∂f/∂x, C = ∂f/∂ẋ at the static state x*) the probe
DOF p responds with |H_pb(ω)|·F, H(ω) = (K − ω²M + iωC)⁻¹ (:func:`thrustdyn.solvers.linear.
receptance`). The line is at the damped frequency f_d = Im λ/2π of the least damped
oscillating mode with the probe DOF in its shape (the free ring of a tap, the crest of a
lightly damped response), its frequency uncertainty the half-power half-width ζ·f_n. An
overdamped mode (no oscillating root) rings no line: absent.
"""

from __future__ import annotations

import numpy as np

from thrustdyn.solvers.linear import linear_modes_at, receptance, select_mode
from thrustdyn.units import hz_to_rad_s, m_to_um

from .mechanism import DISCRIMINATING_TESTS, Mechanism, absent

NAME = "axial resonance"
SHAPE_SHARE = 0.05
"""A mode counts as seen by the probe when the probe DOF holds at least this share of the
largest entry of its (normalised) shape."""


def axial_resonance(system, state_m, probe_dof: int, force_N: float,
                    evidence=()) -> Mechanism:
    """The axial resonance the probe sees, with its gain per newton of axial force.

    Parameters
    ----------
    system : MechanicalSystem
        The axial system (one-mass model, chain, or a test's oscillator).
    state_m : array_like
        Static state x* [m], (n_dof,).
    probe_dof : int
        DOF read by the probe (the shaft); the axial force acts on it too.
    force_N : float
        Amplitude of the axial harmonic force [N] (the case's [excitation] A0).
    evidence : sequence of str, optional
        Inputs and assumptions behind the system (added to the record).

    Returns
    -------
    Mechanism
        ``gains["probe_per_axial_force_um_N"]`` = |H_pp(ω_d)| [µm/N];
        ``amplitude_um`` = that × force_N; ``details``: natural frequency [Hz], ζ.
    """
    x = np.asarray(state_m, dtype=float).reshape(system.n_dof, 1)
    modes = linear_modes_at(system, x[:, 0])
    why = tuple(evidence) + ("linearised at the static state (small amplitude)",
                             f"axial force {force_N:g} N on DOF {probe_dof}")
    shapes = np.asarray(modes.shapes)
    keep = []
    for j in range(modes.n_modes):
        if bool(modes.overdamped[j]):
            continue
        s = np.abs(shapes[:, j])
        if s.max() > 0 and s[probe_dof] < SHAPE_SHARE * s.max():
            continue
        keep.append(j)
    if not keep:
        listed = ", ".join(f"f_n {f:.1f} Hz, ζ {z:.3g}" for f, z in
                           zip(np.asarray(modes.natural_frequency_Hz),
                               np.asarray(modes.damping_ratio)))
        return absent(NAME, "no oscillating axial mode at the probe: the linearised modes are "
                      f"overdamped ({listed or 'none'})", why)
    z = np.asarray(modes.damping_ratio)[keep]
    fn = np.asarray(modes.natural_frequency_Hz)[keep]
    j = keep[select_mode(z, fn)]
    f_d = float(modes.damped_frequency_Hz[j])
    f_n = float(modes.natural_frequency_Hz[j])
    zeta = float(modes.damping_ratio[j])
    n = system.n_dof
    _, kx, cv = system.internal_force(x, np.zeros((n, 1)))
    M = np.asarray(system.mass_matrix, dtype=float).reshape(n, n)
    H = receptance(M, np.asarray(kx)[:, :, 0], np.asarray(cv)[:, :, 0], hz_to_rad_s(f_d))
    gain_um_N = m_to_um(float(np.abs(H[0, probe_dof, probe_dof])))
    return Mechanism(NAME, True, frequency_Hz=f_d, amplitude_um=gain_um_N * abs(force_N),
                     uncertainty_Hz=max(zeta, 0.0) * f_n,
                     gains={"probe_per_axial_force_um_N": gain_um_N},
                     details={"natural_frequency_Hz": f_n, "damping_ratio": zeta},
                     evidence=why, discriminating_test=DISCRIMINATING_TESTS[NAME])
