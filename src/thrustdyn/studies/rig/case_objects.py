"""The least damped linearised mode of a case's axial system."""

from __future__ import annotations

import numpy as np


def linear_mode(system) -> tuple[float, float, bool]:
    """(natural frequency [Hz], damping ratio, overdamped) of the least damped linearised mode
    of a MechanicalSystem at its static equilibrium."""
    from thrustdyn.models.axial.chain_modes import linear_modes
    from thrustdyn.solvers.harmonic_balance import static_equilibrium

    n = system.n_dof
    x_eq = np.asarray(static_equilibrium(system), dtype=float).reshape(n, 1)
    _, K, C = system.internal_force(x_eq, np.zeros((n, 1)))
    M = np.asarray(system.mass_matrix, dtype=float).reshape(n, n)
    modes = linear_modes(M, np.asarray(K)[:, :, 0], np.asarray(C)[:, :, 0])
    j = int(np.argmin(modes.damping_ratio))
    return (float(modes.natural_frequency_Hz[j]), float(modes.damping_ratio[j]),
            bool(modes.overdamped[j]))
