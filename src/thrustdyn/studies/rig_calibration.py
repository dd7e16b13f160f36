"""Calibration of the rig's journal-bearing stiffness against the paper's Table 6 (assumption
A6 of ``thrustdyn.parameter_sets.rig_rotor``): the study behind the parameter set's
``calibrated_journal_stiffness_N_m``."""

from __future__ import annotations

from thrustdyn.case import build_rig_rotor
from thrustdyn.models.lateral import StiffnessCalibration, calibrate_support_stiffness
from thrustdyn.parameter_sets.rig_rotor import RIG_ROTOR


def calibrate_rig_journal_stiffness(max_element_m: float = 0.1) -> StiffnessCalibration:
    """Least squares on Table 6 (103.5, 118.6 Hz) at 14000 rpm, no tilting stiffness (A6).

    Parameters
    ----------
    max_element_m : float
        Longest shaft element of the rig rotor [m].

    Returns
    -------
    StiffnessCalibration
        The journal stiffness k [N/m] minimising Σ((f_i(k) − f_i*)/f_i*)² over the backward
        and forward whirl of the first bending mode, with the residuals.
    """
    return calibrate_support_stiffness(
        lambda k: build_rig_rotor(k, max_element_m=max_element_m),
        RIG_ROTOR["table6_targets_Hz"], RIG_ROTOR["calibration_modes"],
        RIG_ROTOR["calibration_speed_rpm"],
    )
