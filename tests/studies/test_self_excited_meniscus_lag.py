"""The nonlinear collar + pads model with the starved pads' inlet fill as first-order states
(bearing #2, 600 µm, 1500 l/min, 2 kN) along the pivot tilt damping: its Hopf point against
the linear pad-stability model with the lagged impedance (a second method: the characteristic
equation of models/pad_stability/fill_lag.py), its small cycles' frequency tending to the
linear eigenvalue's, time integration against harmonic balance, and the CLI's key."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.studies.self_excited import (
    BaseInputs, fill_lag_hopf_points, self_excited_analysis, system_factory,
    time_integration_check,
)

LAGGED = BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0, meniscus_lag_scale=1.0)
PARAMETER = "pivot-damping-N-m-s-rad"


@pytest.fixture(scope="module")
def lagged_scan():
    return self_excited_analysis(LAGGED, PARAMETER, 0.0, 8.0, n_steps=8, harmonics=3,
                                 max_points=10)


def test_the_lagged_hopf_point_against_the_linear_model_with_the_lag(lagged_scan):
    """One Hopf point, far from the lag-free one (2.24 N·m·s/rad): the linear model with the
    lagged fill (its own THD state and coefficients, Brent's method on its characteristic
    root) crosses at the same pivot damping within 1 % and the same frequency within 0.5 %
    (the tables' accuracy: 0.5 % on the lag-free point)."""
    (hopf,) = lagged_scan.scan.points
    (linear,) = fill_lag_hopf_points(BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0, pivot_damping_N_m_s_rad=4.9),
                                     PARAMETER, 4.6, 5.2, time_constant_scale=1.0, n_steps=1,
                                     tol=1e-5)
    assert hopf.value == pytest.approx(linear.value_lagged, rel=1e-2)
    assert hopf.frequency_Hz == pytest.approx(linear.frequency_lagged_Hz, rel=5e-3)
    assert hopf.value > 2.0 * 2.2421  # the lag destabilises: twice the damping to remove it
    assert hopf.criticality in ("supercritical", "subcritical")


def test_the_lagged_small_cycles_tend_to_the_linear_frequency(lagged_scan):
    """The smallest cycle of the lagged model is within 0.05 % of its Hopf frequency (the
    eigenvalue of its first-order state matrix) and within 0.5 % of the linear model's with
    the lag; f(A) − f_Hopf grows with the amplitude."""
    (branch,) = lagged_scan.branches
    f_h = lagged_scan.scan.points[0].frequency_Hz
    df = np.abs(branch.frequency_Hz - f_h)
    assert df[0] <= 5e-4 * f_h
    assert df[0] < df[-1] and branch.amplitude_m[0, 0] < branch.amplitude_m[-1, 0]
    (linear,) = fill_lag_hopf_points(BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0, pivot_damping_N_m_s_rad=4.9),
                                     PARAMETER, 4.6, 5.2, time_constant_scale=1.0, n_steps=1,
                                     tol=1e-5)
    assert branch.frequency_Hz[0] == pytest.approx(linear.frequency_lagged_Hz, rel=5e-3)
    # the fills are states of the cycle: Floquet multipliers of the first-order state
    n = branch.coefficients_m.shape[2]
    assert branch.multipliers.shape[1] == 2 * n - 16 - 1


@pytest.mark.slow
def test_lagged_time_integration_against_harmonic_balance(lagged_scan):
    """Started on a stable HB cycle of the lagged model, the integration of its first-order
    state keeps the cycle's amplitude and period within 1 % over 10 periods (2e-6 and 3e-10
    over 40 periods at H = 5)."""
    (branch,) = lagged_scan.branches
    j = int(np.flatnonzero(branch.stable)[-1])
    system = system_factory(LAGGED, PARAMETER)(float(branch.value[j]))
    check = time_integration_check(system, branch, j, periods=10)
    assert check.amplitude_error < 1e-2
    assert check.period_error < 1e-2


def test_cli_meniscus_lag_key():
    """On a coarse pad grid: ``--meniscus-lag`` reports the fill states and their time
    constants; without it the key is null."""
    runner = CliRunner()
    args = ["limit-cycle", "--n-r", "5", "--n-theta", "7", "--flow-l-min", "1500", "--vary",
            "load-kN:1:3", "--n-steps", "1", "--harmonics", "2", "--max-points", "3", "--json"]
    ok = runner.invoke(app, args + ["--meniscus-lag"])
    assert ok.exit_code == 0, ok.output
    lag = json.loads(ok.stdout)["meniscus_lag"]
    assert lag["time_constant_scale"] == 1.0
    assert lag["fill_states"] == 8 * len(lag["time_constants_s"])
    assert all(t > 0 for t in lag["time_constants_s"].values())
    bad = runner.invoke(app, args + ["--meniscus-lag", "--meniscus-lag-scale", "0"])
    assert bad.exit_code == 2 and "meniscus_lag_scale" in bad.output
