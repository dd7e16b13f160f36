"""Linear modes of M·q'' + C·q' + K·q = 0, and the exact linear receptance.

The one computation of linearised modes in thrustdyn (the axial chain, the one-mass model, the
CLI's ``frf`` and ``modes``, the rig stages and the studies all use it).

State space z = (q, q'):  A = [[0, I], [−M⁻¹K, −M⁻¹C]],  eigenvalues λ (2n of them).

- An underdamped mode is a complex pair λ = −ζω_n ± iω_n√(1 − ζ²):
  ω_n = |λ|, ζ = −Re λ/|λ|, damped frequency ω_d = Im λ.
- An overdamped mode is a pair of real roots λ1, λ2 (paired by the similarity of their
  shapes, most similar first): ω_n = √(λ1·λ2), ζ = −(λ1 + λ2)/(2ω_n) ≥ 1, ω_d = 0; its shape
  is that of the slower root. For one DOF this is the textbook ω_n = √(k/m),
  ζ = c/(2√(km)) on both sides of ζ = 1, so the damping ratio is continuous through critical
  damping (a real pair is the limit of a complex one).
- The undamped modes solve K_s·φ = ω²·M·φ with K_s = (K + Kᵀ)/2.

Reference: D. J. Inman, *Engineering Vibration*, 4th ed., 2014, §1.3 (one DOF) and §4.6
(state-space form of damped systems).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from thrustdyn.errors import InputError
from thrustdyn.solvers.system import MechanicalSystem
from thrustdyn.solvers.system import dof_names as declared_dof_names
from thrustdyn.units import rad_s_to_hz


@dataclass(frozen=True)
class LinearModes:
    """Linear modes sorted by natural frequency; shapes normalised to a unit largest entry.

    Attributes
    ----------
    dof_names : tuple of str
        Name of each DOF (``q0, q1, …`` when not given).
    natural_frequency_Hz : ndarray, shape (n_modes,)
        f_n = ω_n/(2π) [Hz] (module docstring for the overdamped definition).
    damping_ratio : ndarray, shape (n_modes,)
        ζ [-]; ≥ 1 exactly for the overdamped modes.
    damped_frequency_Hz : ndarray, shape (n_modes,)
        Im λ/(2π) [Hz]; 0 for the overdamped modes.
    overdamped : ndarray of bool, shape (n_modes,)
        True for a pair of real eigenvalues.
    shapes : ndarray, shape (n_dof, n_modes), complex
        Mode shapes (eigenvector part on q).
    undamped_frequency_Hz : ndarray, shape (n_dof,)
        √eig(K_s, M)/(2π) [Hz], sorted (negative eigenvalues clipped to 0).
    undamped_shapes : ndarray, shape (n_dof, n_dof)
        Undamped mode shapes (columns), real.
    eigenvalues : ndarray, shape (2·n_dof,), complex
        All state-space eigenvalues λ [1/s], unsorted.
    mass_kg, stiffness_N_m, damping_N_s_m : ndarray, shape (n_dof, n_dof)
        M [kg], K [N/m], C [N·s/m] the modes were computed from.
    """

    dof_names: tuple[str, ...]
    natural_frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    damped_frequency_Hz: np.ndarray
    overdamped: np.ndarray
    shapes: np.ndarray
    undamped_frequency_Hz: np.ndarray
    undamped_shapes: np.ndarray
    eigenvalues: np.ndarray
    mass_kg: np.ndarray
    stiffness_N_m: np.ndarray
    damping_N_s_m: np.ndarray

    @property
    def n_modes(self) -> int:
        """Number of modes (n_dof when every pair of real roots pairs up)."""
        return int(self.natural_frequency_Hz.size)

    @property
    def least_damped(self) -> int:
        """Index of the mode with the smallest damping ratio ζ (the first of equals)."""
        if self.n_modes == 0:
            raise InputError("modes", 0, "no mode to choose from")
        return int(np.argmin(self.damping_ratio))

    def to_dataset(self):
        """The modes as an xarray.Dataset (dims ``mode``, ``dof``, ``undamped_mode``)."""
        import xarray as xr

        modes = np.arange(len(self.natural_frequency_Hz))
        return xr.Dataset(
            {
                "natural_frequency": ("mode", self.natural_frequency_Hz, {"units": "Hz"}),
                "damping_ratio": ("mode", self.damping_ratio, {"units": "1"}),
                "damped_frequency": ("mode", self.damped_frequency_Hz, {"units": "Hz"}),
                "overdamped": ("mode", self.overdamped.astype(bool), {"units": "1"}),
                "shape_real": (("dof", "mode"), self.shapes.real, {"units": "1"}),
                "shape_imag": (("dof", "mode"), self.shapes.imag, {"units": "1"}),
                "undamped_frequency": ("undamped_mode", self.undamped_frequency_Hz,
                                       {"units": "Hz"}),
                "undamped_shape": (("dof", "undamped_mode"), self.undamped_shapes,
                                   {"units": "1"}),
            },
            coords={"mode": modes, "dof": list(self.dof_names),
                    "undamped_mode": np.arange(len(self.undamped_frequency_Hz))},
        )

    def as_records(self) -> list[dict]:
        """One dict per mode (natural and damped frequency [Hz], ζ, overdamped, real shape)."""
        return [
            {
                "natural_frequency_Hz": float(f),
                "damping_ratio": float(z),
                "damped_frequency_Hz": float(fd),
                "overdamped": bool(o),
                "shape": {n: float(s.real) for n, s in zip(self.dof_names, shape)},
            }
            for f, z, fd, o, shape in zip(self.natural_frequency_Hz, self.damping_ratio,
                                          self.damped_frequency_Hz, self.overdamped,
                                          self.shapes.T)
        ]


def _normalise(vec: np.ndarray) -> np.ndarray:
    k = int(np.argmax(np.abs(vec)))
    return vec / vec[k]


def _mac(a: np.ndarray, b: np.ndarray) -> float:
    """Modal assurance criterion |aᴴb|²/(|a|²|b|²) in [0, 1]."""
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


def linear_modes(mass, stiffness, damping, dof_names=None) -> LinearModes:
    """Modes of M·q'' + C·q' + K·q = 0 (conventions: module docstring).

    Parameters
    ----------
    mass : array_like, shape (n, n)
        M [kg], invertible.
    stiffness : array_like, shape (n, n)
        K [N/m].
    damping : array_like, shape (n, n)
        C [N·s/m].
    dof_names : sequence of str, optional
        Names of the n DOFs (default ``q0 … q(n−1)``).

    Returns
    -------
    LinearModes
        Sorted by natural frequency. Underdamped: ω_n = |λ|, ζ = −Re λ/|λ|; overdamped (a
        real pair λ1, λ2): ω_n = √(λ1λ2), ζ = −(λ1 + λ2)/(2ω_n). A real root left unpaired
        (an odd number of them, e.g. a massless limit) is not reported as a mode.

    Raises
    ------
    InputError
        If the shapes do not match.
    """
    m = np.atleast_2d(np.asarray(mass, dtype=float))
    k = np.atleast_2d(np.asarray(stiffness, dtype=float))
    c = np.atleast_2d(np.asarray(damping, dtype=float))
    n = m.shape[0]
    if m.shape != (n, n) or k.shape != (n, n) or c.shape != (n, n):
        raise InputError("mass/stiffness/damping", (m.shape, k.shape, c.shape),
                         f"must all be ({n}, {n})")
    names = tuple(dof_names) if dof_names is not None else tuple(f"q{i}" for i in range(n))
    if len(names) != n:
        raise InputError("dof_names", list(names), f"needs {n} names")
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    lam, vec = np.linalg.eig(a)
    shapes_all = vec[:n]

    omega, zeta, omega_d, over, shapes = [], [], [], [], []
    tol = 1e-9 * max(float(np.max(np.abs(lam))), 1.0)
    complex_idx = [i for i in range(2 * n) if lam[i].imag > tol]
    real_idx = [i for i in range(2 * n) if abs(lam[i].imag) <= tol]
    for i in complex_idx:
        w = abs(lam[i])
        omega.append(w)
        zeta.append(-lam[i].real / w if w > 0 else 0.0)
        omega_d.append(lam[i].imag)
        over.append(False)
        shapes.append(_normalise(shapes_all[:, i]))
    # pair the real roots: greedily, most similar shapes first
    remaining = sorted(real_idx, key=lambda i: lam[i].real)
    while len(remaining) >= 2:
        i = remaining.pop(0)
        j = max(remaining, key=lambda r: _mac(shapes_all[:, i], shapes_all[:, r]))
        remaining.remove(j)
        l1, l2 = lam[i].real, lam[j].real
        product = l1 * l2
        w = np.sqrt(product) if product > 0 else 0.0
        omega.append(w)
        zeta.append(-(l1 + l2) / (2 * w) if w > 0 else np.inf)
        omega_d.append(0.0)
        over.append(True)
        # the slow root's shape is the one that lingers
        slow = i if abs(l1) < abs(l2) else j
        shapes.append(_normalise(shapes_all[:, slow]))

    order = np.argsort(omega)
    ks = 0.5 * (k + k.T)
    w2, phi = scipy.linalg.eigh(ks, m)
    phi = np.array([_normalise(p).real for p in phi.T]).T
    return LinearModes(
        dof_names=names,
        natural_frequency_Hz=rad_s_to_hz(np.asarray(omega, dtype=float)[order]),
        damping_ratio=np.asarray(zeta, dtype=float)[order],
        damped_frequency_Hz=rad_s_to_hz(np.asarray(omega_d, dtype=float)[order]),
        overdamped=np.asarray(over, dtype=bool)[order],
        shapes=np.array(shapes).T[:, order] if shapes else np.zeros((n, 0), complex),
        undamped_frequency_Hz=rad_s_to_hz(np.sqrt(np.clip(w2, 0.0, None))),
        undamped_shapes=phi,
        eigenvalues=lam,
        mass_kg=m, stiffness_N_m=k, damping_N_s_m=c,
    )


def linear_modes_at(system: MechanicalSystem, x=None) -> LinearModes:
    """Modes of a MechanicalSystem linearised at the state (x, v = 0).

    Parameters
    ----------
    system : MechanicalSystem
        M·x'' + f(x, x') = f_static + f_exc·sin(ωt).
    x : array_like, shape (n_dof,), optional
        Position [m] to linearise about; default the static equilibrium
        (``solvers.static.static_equilibrium``).

    Returns
    -------
    LinearModes
        Of M, K = ∂f/∂x, C = ∂f/∂v at (x, 0) (conventions: module docstring), with the
        system's ``dof_names`` if it has them.
    """
    n = system.n_dof
    if x is None:
        from thrustdyn.solvers.static import static_equilibrium

        x = static_equilibrium(system)
    x = np.asarray(x, dtype=float).reshape(n, 1)
    _, kx, cv = system.internal_force(x, np.zeros((n, 1)))
    M = np.asarray(system.mass_matrix, dtype=float).reshape(n, n)
    return linear_modes(M, np.asarray(kx)[:, :, 0], np.asarray(cv)[:, :, 0],
                        declared_dof_names(system))


def receptance(mass, stiffness, damping, omega_rad_s) -> np.ndarray:
    """Exact linear receptance H(ω) = (K − ω²M + iωC)⁻¹.

    Parameters
    ----------
    mass, stiffness, damping : array_like, shape (n, n)
        M [kg], K [N/m], C [N·s/m].
    omega_rad_s : float or array_like, shape (N,)
        Excitation frequencies ω [rad/s].

    Returns
    -------
    ndarray, shape (N, n, n), complex
        H [m/N]: the response amplitude of DOF a to a unit force on DOF b is H[:, a, b].
    """
    m, k, c = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (mass, stiffness, damping))
    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    z = k[None] - (w**2)[:, None, None] * m[None] + 1j * w[:, None, None] * c[None]
    return np.linalg.inv(z)
