"""Modal analysis of the FE rotor at a speed, and the Campbell diagram over a speed range.

State-space form of M q̈ + (C + ΩG) q̇ + K q = 0 with z = (q, q̇)::

    ż = A z,   A = [[0, I], [−M⁻¹K, −M⁻¹(C + ΩG)]],

built once per rotor (M⁻¹K, M⁻¹C, M⁻¹G) and per speed, its modes computed by the engine of
thrustdyn.solvers.linear (its convention: natural frequency |λ|/2π, damped frequency Im λ/2π,
ζ = −Re λ/|λ|; real roots are not modes). The modes are the oscillating ones sorted by damped
frequency (the lowest n_modes kept); log decrement δ = −2π Re λ / Im λ.

Whirl: with u + iv = a_f e^{iωt} + a_b e^{−iωt} at a node, the forward and backward orbit
amplitudes are |U + iV|/2 and |U − iV|/2 for the complex shape (U, V) (and |Θy ∓ iΘx|/2 for the
section tilts). The whirl ratio (E_f − E_b)/(E_f + E_b) of these orbit energies summed over the
nodes (tilts weighted by the rotor length²) is +1 for a pure forward circular whirl (same sense
as the spin), −1 for a pure backward one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg

from thrustdyn.errors import InputError
from thrustdyn.limits import SPEEDS
from thrustdyn.models.lateral.rotor import Rotor
from thrustdyn.solvers.linear import modes_of_state_matrix
from thrustdyn.units import rad_s_to_hz, rpm_to_hz, rpm_to_rad_s

if TYPE_CHECKING:  # imported in to_dataset: a task that makes no Dataset never loads xarray
    import xarray as xr


def _check_speed(speed_rpm: float) -> float:
    if not np.isfinite(speed_rpm) or speed_rpm < 0:
        raise InputError("speed_rpm", speed_rpm, "must be finite and >= 0")
    return float(speed_rpm)


def _check_n_modes(n_modes: int, rotor: Rotor) -> int:
    if not (isinstance(n_modes, (int, np.integer)) and 1 <= n_modes <= rotor.n_dof):
        raise InputError("n_modes", n_modes, f"must be an integer in [1, {rotor.n_dof}]")
    return int(n_modes)


class _StateOperator:
    """Precomputes M⁻¹K, M⁻¹C and M⁻¹G once; builds A(Ω) cheaply for each speed."""

    def __init__(self, rotor: Rotor):
        M = rotor.mass_matrix
        lu = scipy.linalg.lu_factor(M)
        n = rotor.n_dof
        self.n = n
        self.minv_k = scipy.linalg.lu_solve(lu, rotor.stiffness_matrix)
        self.minv_c = scipy.linalg.lu_solve(lu, rotor.damping_matrix)
        self.minv_g = scipy.linalg.lu_solve(lu, rotor.gyroscopic_matrix)

    def matrix(self, omega_rad_s: float) -> np.ndarray:
        n = self.n
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -self.minv_k
        A[n:, n:] = -(self.minv_c + omega_rad_s * self.minv_g)
        return A


def whirl_energies(shapes: np.ndarray, length_scale_m: float = 1.0) -> tuple[np.ndarray,
                                                                             np.ndarray]:
    """Forward and backward orbit energies (E_f, E_b) of complex mode shapes (quadratic in
    each shape).

    E_f = Σ |U + iV|² + ℓ²·|Θy − iΘx|², E_b = Σ |U − iV|² + ℓ²·|Θy + iΘx|² over the nodes
    (θy = ∂u/∂z and θx = −∂v/∂z), ℓ = length_scale_m.

    Parameters
    ----------
    shapes : numpy.ndarray
        Complex shapes (n_dof, n_modes), DOFs (u, v, θx, θy) per node.
    length_scale_m : float
        Length weighting the tilts [m].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        E_f, E_b, each (n_modes,) [m²].
    """
    U, V, TX, TY = (shapes[k::4] for k in range(4))
    ell2 = length_scale_m**2
    fwd = np.sum(np.abs(U + 1j * V) ** 2 + ell2 * np.abs(TY - 1j * TX) ** 2, axis=0)
    bwd = np.sum(np.abs(U - 1j * V) ** 2 + ell2 * np.abs(TY + 1j * TX) ** 2, axis=0)
    return fwd, bwd


def whirl_ratio(shapes: np.ndarray, length_scale_m: float = 1.0) -> np.ndarray:
    """Whirl ratio in [−1, 1] of complex mode shapes; > 0 forward, < 0 backward.

    (E_f − E_b)/(E_f + E_b) of the forward and backward orbit energies of the displacements
    (U ± iV) and of the section tilts (Θy ∓ iΘx), the tilts weighted by length_scale_m²
    (:func:`whirl_energies`).

    Parameters
    ----------
    shapes : numpy.ndarray
        Complex shapes (n_dof, n_modes), DOFs (u, v, θx, θy) per node.
    length_scale_m : float
        Length weighting the tilts [m].

    Returns
    -------
    numpy.ndarray
        (n_modes,) [-].
    """
    fwd, bwd = whirl_energies(shapes, length_scale_m)
    return (fwd - bwd) / np.maximum(fwd + bwd, np.finfo(float).tiny)


def _normalise(shapes: np.ndarray) -> np.ndarray:
    """Scale each complex shape so its largest displacement (u or v) is 1 (real, positive)."""
    disp = np.concatenate([shapes[0::4], shapes[1::4]], axis=0)
    idx = np.argmax(np.abs(disp), axis=0)
    ref = disp[idx, np.arange(disp.shape[1])]
    ref = np.where(np.abs(ref) > 0, ref, 1.0)
    return shapes / ref[None, :]


def _modes_from_operator(op: _StateOperator, omega: float, n_modes: int):
    dec = modes_of_state_matrix(op.matrix(omega), op.n)
    lam, shapes = dec.eigenvalues[:n_modes], dec.shapes[:, :n_modes]
    if lam.size < n_modes:
        raise InputError("n_modes", n_modes, f"only {lam.size} oscillatory modes exist")
    return lam, _normalise(shapes)


@dataclass(frozen=True)
class ModalResult:
    """Modes of the rotor at one speed, sorted by damped frequency.

    Attributes
    ----------
    speed_rpm : float
        Spin speed [rpm].
    eigenvalues : numpy.ndarray
        Complex λ = −ζω_n + iω_d [1/s].
    natural_frequency_Hz : numpy.ndarray
        Natural frequency |λ|/2π [Hz].
    damped_frequency_Hz : numpy.ndarray
        Damped frequency Im λ/2π [Hz] (``frequency_Hz``).
    damping_ratio : numpy.ndarray
        ζ = −Re λ/|λ| [-].
    log_decrement : numpy.ndarray
        δ = −2π Re λ/Im λ [-].
    whirl_ratio : numpy.ndarray
        +1 forward ... −1 backward (:func:`whirl_ratio`).
    node_positions_m : numpy.ndarray
        Node positions z [m].
    shapes : numpy.ndarray
        Complex (n_dof, n_modes), DOFs (u, v, θx, θy) per node, largest displacement 1.
    """

    speed_rpm: float
    eigenvalues: np.ndarray  # complex λ [1/s]
    natural_frequency_Hz: np.ndarray  # |λ| / 2π
    damped_frequency_Hz: np.ndarray  # Im λ / 2π
    damping_ratio: np.ndarray  # ζ = −Re λ / |λ|
    log_decrement: np.ndarray  # δ = −2π Re λ / Im λ
    whirl_ratio: np.ndarray  # +1 forward ... −1 backward
    node_positions_m: np.ndarray
    shapes: np.ndarray  # complex (n_dof, n_modes), DOFs (u, v, θx, θy) per node

    @property
    def frequency_Hz(self) -> np.ndarray:
        """The damped frequency Im λ/2π [Hz] (``damped_frequency_Hz``), the frequency of the
        Campbell diagram and of the bending tables."""
        return self.damped_frequency_Hz

    @property
    def whirl(self) -> tuple[str, ...]:
        """'forward' or 'backward' per mode, from the orbit sense of the shape."""
        return tuple("forward" if w > 0 else "backward" for w in self.whirl_ratio)

    def shape(self, mode: int, dof: str = "v") -> np.ndarray:
        """Complex shape of one DOF along the rotor for a mode.

        Parameters
        ----------
        mode : int
            Mode index.
        dof : {"u", "v", "theta_x", "theta_y"}
            The node DOF.

        Returns
        -------
        numpy.ndarray
            (n_nodes,) complex [m or rad, normalised].
        """
        k = {"u": 0, "v": 1, "theta_x": 2, "theta_y": 3}[dof]
        return self.shapes[k::4, mode]

    def to_dataset(self) -> xr.Dataset:
        """Frequencies, damping, whirl and shapes on (mode, z), with units.

        Returns
        -------
        xarray.Dataset
        """
        import xarray as xr

        mode = np.arange(self.damped_frequency_Hz.size)
        node_z = self.node_positions_m
        ds = xr.Dataset(
            {
                "natural_frequency": ("mode", self.natural_frequency_Hz,
                                      {"units": "Hz", "long_name": "|lambda|/2pi"}),
                "damped_frequency": ("mode", self.damped_frequency_Hz,
                                     {"units": "Hz", "long_name": "Im lambda/2pi"}),
                "damping_ratio": ("mode", self.damping_ratio, {"units": "1"}),
                "log_decrement": ("mode", self.log_decrement, {"units": "1"}),
                "whirl_ratio": ("mode", self.whirl_ratio,
                                {"units": "1", "description": "+1 forward, -1 backward"}),
                "growth_rate": ("mode", self.eigenvalues.real, {"units": "1/s"}),
            },
            coords={"mode": mode, "z": ("z", node_z, {"units": "m"})},
            attrs={"speed_rpm": self.speed_rpm},
        )
        for k, dof in enumerate(("u", "v", "theta_x", "theta_y")):
            units = "1" if k < 2 else "1/m"  # rotation per unit of normalised displacement
            part = self.shapes[k::4, :]
            ds[f"shape_{dof}_real"] = (("z", "mode"), part.real, {"units": units})
            ds[f"shape_{dof}_imag"] = (("z", "mode"), part.imag, {"units": units})
        return ds


def modal_analysis(rotor: Rotor, speed_rpm: float, n_modes: int = 12) -> ModalResult:
    """The lowest oscillatory modes of the rotor spinning at a speed.

    Modes of the state matrix A = [[0, I], [−M⁻¹K, −M⁻¹(C + ΩG)]]
    (thrustdyn.solvers.linear.modes_of_state_matrix), the oscillating ones sorted by ω_d.

    Parameters
    ----------
    rotor : Rotor
        The FE rotor.
    speed_rpm : float
        Spin speed [rpm], >= 0.
    n_modes : int
        Number of modes.

    Returns
    -------
    ModalResult

    Raises
    ------
    InputError
        For a negative speed or a bad mode count.
    """
    speed_rpm = _check_speed(speed_rpm)
    n_modes = _check_n_modes(n_modes, rotor)
    return _modal(_StateOperator(rotor), rotor, speed_rpm, n_modes)


def _modal(op: _StateOperator, rotor: Rotor, speed_rpm: float, n_modes: int) -> ModalResult:
    lam, shapes = _modes_from_operator(op, rpm_to_rad_s(speed_rpm), n_modes)
    return ModalResult(
        speed_rpm=speed_rpm,
        eigenvalues=lam,
        natural_frequency_Hz=rad_s_to_hz(np.abs(lam)),
        damped_frequency_Hz=rad_s_to_hz(lam.imag),
        damping_ratio=-lam.real / np.abs(lam),
        log_decrement=-2 * np.pi * lam.real / lam.imag,
        whirl_ratio=whirl_ratio(shapes, rotor.length_m),
        node_positions_m=rotor.node_positions_m,
        shapes=shapes,
    )


@dataclass(frozen=True)
class CampbellResult:
    """Natural frequencies against speed (modes sorted by frequency at each speed).

    Attributes
    ----------
    speed_rpm : numpy.ndarray
        Speeds (n_speeds,) [rpm].
    natural_frequency_Hz, damped_frequency_Hz, damping_ratio, log_decrement, whirl_ratio
        (n_speeds, n_modes) numpy.ndarray, as in :class:`ModalResult`.
    """

    speed_rpm: np.ndarray  # (n_speeds,)
    natural_frequency_Hz: np.ndarray  # (n_speeds, n_modes)
    damped_frequency_Hz: np.ndarray  # (n_speeds, n_modes)
    damping_ratio: np.ndarray
    log_decrement: np.ndarray
    whirl_ratio: np.ndarray

    @property
    def frequency_Hz(self) -> np.ndarray:
        """The damped frequency Im λ/2π [Hz] (``damped_frequency_Hz``) the diagram plots."""
        return self.damped_frequency_Hz

    @property
    def one_x_Hz(self) -> np.ndarray:
        """Synchronous (1X) excitation line f = n/60 [Hz]."""
        return rpm_to_hz(self.speed_rpm)

    def to_dataset(self) -> xr.Dataset:
        """The diagram on (speed, mode), with the 1X line, with units.

        Returns
        -------
        xarray.Dataset
        """
        import xarray as xr

        mode = np.arange(self.damped_frequency_Hz.shape[1])
        dims = ("speed", "mode")
        return xr.Dataset(
            {
                "natural_frequency": (dims, self.natural_frequency_Hz,
                                      {"units": "Hz", "long_name": "|lambda|/2pi"}),
                "damped_frequency": (dims, self.damped_frequency_Hz,
                                     {"units": "Hz", "long_name": "Im lambda/2pi"}),
                "damping_ratio": (dims, self.damping_ratio, {"units": "1"}),
                "log_decrement": (dims, self.log_decrement, {"units": "1"}),
                "whirl_ratio": (dims, self.whirl_ratio,
                                {"units": "1", "description": "+1 forward, -1 backward"}),
                "one_x": ("speed", self.one_x_Hz, {"units": "Hz",
                                                     "description": "1X line n/60"}),
            },
            coords={"speed": ("speed", self.speed_rpm, {"units": "rpm"}), "mode": mode},
        )


def campbell_diagram(
    rotor: Rotor,
    speed_min_rpm: float = 6000.0,
    speed_max_rpm: float = 15000.0,
    n_speeds: int = 31,
    n_modes: int = 12,
) -> CampbellResult:
    """Modes over an evenly spaced speed range (paper Fig. 21: 6000–15000 rpm).

    Parameters
    ----------
    rotor : Rotor
        The FE rotor.
    speed_min_rpm, speed_max_rpm : float
        Speed range [rpm].
    n_speeds : int
        Number of speeds.
    n_modes : int
        Modes per speed.

    Returns
    -------
    CampbellResult

    Raises
    ------
    InputError
        For a bad range or count.
    """
    lo, hi = _check_speed(speed_min_rpm), _check_speed(speed_max_rpm)
    if hi < lo:
        raise InputError("speed_max_rpm", speed_max_rpm, f"must be >= speed_min_rpm = {lo}")
    if not (isinstance(n_speeds, (int, np.integer)) and n_speeds >= 1):
        raise InputError("n_speeds", n_speeds, "must be an integer >= 1")
    SPEEDS.check("n_speeds", n_speeds)
    n_modes = _check_n_modes(n_modes, rotor)
    speeds = np.linspace(lo, hi, int(n_speeds))
    op = _StateOperator(rotor)
    results = [_modal(op, rotor, s, n_modes) for s in speeds]
    return CampbellResult(
        speed_rpm=speeds,
        natural_frequency_Hz=np.array([r.natural_frequency_Hz for r in results]),
        damped_frequency_Hz=np.array([r.damped_frequency_Hz for r in results]),
        damping_ratio=np.array([r.damping_ratio for r in results]),
        log_decrement=np.array([r.log_decrement for r in results]),
        whirl_ratio=np.array([r.whirl_ratio for r in results]),
    )
