"""Calibration of one isotropic support stiffness against target natural frequencies.

The journal-bearing coefficients of the reference rig are not published; a single scalar k
(the same at both journals, isotropic, undamped) is chosen to minimise the relative residual
Σ_i ((f_i(k) − f_i*)/f_i*)² over the target modes (indices into the frequency-sorted modes at
the given speed). The search is over log k, bounded, by scipy.optimize.minimize_scalar.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
import scipy.optimize

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.models.lateral.modal import modal_analysis
from thrustdyn.models.lateral.rotor import Rotor


@dataclass(frozen=True)
class StiffnessCalibration:
    """Result of :func:`calibrate_support_stiffness`.

    Attributes
    ----------
    stiffness_N_m : float
        Calibrated support stiffness k [N/m].
    speed_rpm : float
        Speed of the modal analysis [rpm].
    mode_indices : tuple of int
        Indices of the target modes in the frequency-sorted modes.
    target_Hz, model_Hz : tuple of float
        Target and model natural frequencies [Hz].
    relative_residual : tuple of float
        (f − f*)/f* [-].
    rms_relative_residual : float
        Root mean square of the relative residuals [-].
    """

    stiffness_N_m: float
    speed_rpm: float
    mode_indices: tuple[int, ...]
    target_Hz: tuple[float, ...]
    model_Hz: tuple[float, ...]
    relative_residual: tuple[float, ...]  # (f − f*)/f*
    rms_relative_residual: float


def calibrate_support_stiffness(
    rotor_for_stiffness: Callable[[float], Rotor],
    target_Hz: Sequence[float],
    mode_indices: Sequence[int],
    speed_rpm: float,
    bounds_N_m: tuple[float, float] = (1e6, 1e11),
) -> StiffnessCalibration:
    """Least-squares isotropic support stiffness so that modes match target frequencies.

    Minimises Σ_i ((f_i(k) − f_i*)/f_i*)² over log k, bounded (scipy.optimize.minimize_scalar).

    Parameters
    ----------
    rotor_for_stiffness : callable
        k [N/m] -> Rotor with that support stiffness.
    target_Hz : sequence of float
        Target natural frequencies f* [Hz], > 0.
    mode_indices : sequence of int
        Their indices in the frequency-sorted modes.
    speed_rpm : float
        Speed of the modal analysis [rpm].
    bounds_N_m : (float, float)
        Search bounds on k [N/m].

    Returns
    -------
    StiffnessCalibration

    Raises
    ------
    InputError
        For mismatched targets or bad bounds.
    ConvergenceError
        If the minimisation fails.
    """
    target = np.asarray(target_Hz, dtype=float)
    idx = tuple(int(i) for i in mode_indices)
    if target.size != len(idx) or target.size == 0 or np.any(target <= 0):
        raise InputError("target_Hz", list(target_Hz), "one positive target per mode index")
    lo, hi = bounds_N_m
    if not 0 < lo < hi:
        raise InputError("bounds_N_m", bounds_N_m, "need 0 < low < high")
    n_modes = max(idx) + 1

    def model(k: float) -> np.ndarray:
        return modal_analysis(rotor_for_stiffness(k), speed_rpm, n_modes).frequency_Hz[list(idx)]

    def objective(log_k: float) -> float:
        return float(np.sum((model(10.0**log_k) / target - 1.0) ** 2))

    res = scipy.optimize.minimize_scalar(
        objective, bounds=(np.log10(lo), np.log10(hi)), method="bounded",
        options={"xatol": 1e-6},
    )
    if not res.success:
        raise ConvergenceError("support stiffness calibration", res.fun, 0.0, res.nfev)
    k = 10.0**res.x
    f = model(k)
    rel = f / target - 1.0
    return StiffnessCalibration(
        stiffness_N_m=float(k), speed_rpm=float(speed_rpm), mode_indices=idx,
        target_Hz=tuple(float(t) for t in target), model_Hz=tuple(float(v) for v in f),
        relative_residual=tuple(float(r) for r in rel),
        rms_relative_residual=float(np.sqrt(np.mean(rel**2))),
    )
