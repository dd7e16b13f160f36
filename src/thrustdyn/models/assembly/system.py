"""An assembly with its loads as a MechanicalSystem (solvers/system.py)."""

from __future__ import annotations

import numpy as np

from thrustdyn.models.assembly.assembled import Assembly


class AssembledSystem:
    """An assembly with its loads: a MechanicalSystem (solvers/system.py).

    Parameters
    ----------
    assembly : Assembly
        The elements on their coordinates.
    static_force, excitation : numpy.ndarray
        f_static, f_exc on the free coordinates [N].
    excitation_cos : numpy.ndarray, optional
        f_cos [N].
    reference_position : numpy.ndarray, optional
        Start of the static Newton [m].
    force_scale_N : float, optional
        Force level of the relative tolerances [N].
    """

    def __init__(self, assembly: Assembly, static_force, excitation=None, excitation_cos=None,
                 reference_position=None, force_scale_N: float | None = None):
        self.assembly = assembly
        n = assembly.n_dof
        self.n_dof = n
        self.mass_matrix = assembly.matrices[0]
        self.static_force = np.asarray(static_force, dtype=float).reshape(n)
        self.excitation = np.zeros(n) if excitation is None else np.asarray(excitation, float)
        if excitation_cos is not None:
            self.excitation_cos = np.asarray(excitation_cos, dtype=float)
        self.reference_position = (np.zeros(n) if reference_position is None
                                   else np.asarray(reference_position, dtype=float))
        self.force_scale_N = (max(float(np.max(np.abs(self.static_force), initial=0.0)), 1.0)
                              if force_scale_N is None else float(force_scale_N))
        self.nonlinear_dofs = assembly.nonlinear_dofs

    def internal_force(self, x, v):
        """f, ∂f/∂x, ∂f/∂v (protocol shapes; (n,) inputs give single-sample outputs)."""
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        single = x.ndim == 1
        out = self.assembly.internal_force(x.reshape(self.n_dof, -1), v.reshape(self.n_dof, -1))
        if single:
            return out[0][:, 0], out[1][:, :, 0], out[2][:, :, 0]
        return out

    def gaps(self, x):
        """Margins of every film law [m] (Assembly.gaps)."""
        x = np.asarray(x, dtype=float)
        g = self.assembly.gaps(x.reshape(self.n_dof, -1))
        return g[:, 0] if x.ndim == 1 else g

    def films(self, x):
        """Films [m] (Assembly.film_thicknesses)."""
        x = np.asarray(x, dtype=float)
        g = self.assembly.film_thicknesses(x.reshape(self.n_dof, -1))
        return g[:, 0] if x.ndim == 1 else g
