"""Hopf points and limit cycles of the nonlinear collar + pads model (bearing #2, 600 µm,
1500 l/min, 2 kN) along the pivot tilt damping: the Hopf point against the linear pad-stability
model at the same damping, the small cycles' frequency tending to the linear eigenvalue's,
time integration against harmonic balance, and the bad inputs."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.errors import InputError
from thrustdyn.studies.self_excited import (
    HOPF_CHECK_FREQUENCY, HOPF_CHECK_ZETA, BaseInputs, build, check_against_linear, parse_vary,
    self_excited_analysis, system_factory, time_integration_check,
)

BASE = BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0)
PARAMETER = "pivot-damping-N-m-s-rad"


@pytest.fixture(scope="module")
def damping_scan():
    return self_excited_analysis(BASE, PARAMETER, 0.0, 8.0, n_steps=8, harmonics=3,
                                 max_points=10)


def test_hopf_point_is_where_the_linear_model_turns_stable(damping_scan):
    """One Hopf point; at its pivot damping the linear pad-stability model (its own THD
    operating point and coefficients, not the tables) has its least damped mode at ζ ≈ 0 and
    the Hopf frequency (within the tables' 0.3 %)."""
    (hopf,) = damping_scan.scan.points
    assert 0.0 < hopf.value < 8.0
    assert hopf.tolerance <= 8e-6
    assert hopf.criticality in ("supercritical", "subcritical")
    _, linear = build(BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0, pivot_damping_N_m_s_rad=hopf.value))
    ld = linear.least_damped
    assert abs(ld.damping_ratio) < 2e-3
    assert hopf.frequency_Hz == pytest.approx(ld.damped_frequency_Hz, rel=3e-3)
    # the analysis's own check of the point against the linear model agrees with this one
    (f_lin, z_lin), = damping_scan.linear_at_hopf
    assert z_lin == pytest.approx(ld.damping_ratio) and f_lin == pytest.approx(
        ld.damped_frequency_Hz)
    assert not any("not confirmed" in w for w in damping_scan.warnings)
    # the undamped pivot: the linear model's 185.5 Hz, ζ = −0.12 on the nonlinear model
    assert damping_scan.model_frequency_Hz == pytest.approx(185.49, rel=3e-3)
    assert damping_scan.model_damping_ratio == pytest.approx(-0.1217, rel=1e-2)


def test_small_cycles_tend_to_the_linear_frequency(damping_scan):
    """f(A) − f_Hopf shrinks with the amplitude, faster than A (the normal form: ∝ A²): the
    smallest cycle is within 0.05 % of the Hopf frequency, the eigenvalue's of the model's
    Jacobian (solvers.linear)."""
    (branch,) = damping_scan.branches
    f_h = damping_scan.scan.points[0].frequency_Hz
    df = np.abs(branch.frequency_Hz - f_h)
    amp = branch.amplitude_m[:, 0]
    assert df[0] <= 5e-4 * f_h
    assert df[0] < df[-1] and amp[0] < amp[-1]
    assert np.all(np.diff(df[:4]) > 0) and np.all(np.diff(amp[:4]) > 0)
    assert df[0] / df[3] < amp[0] / amp[3]


@pytest.mark.slow
def test_time_integration_against_harmonic_balance(damping_scan):
    """Started on a stable HB cycle, the integrated motion keeps its amplitude and period within
    1 % (it is within 1e-5 here)."""
    (branch,) = damping_scan.branches
    j = int(np.flatnonzero(branch.stable)[-1])
    system = system_factory(BASE, PARAMETER)(float(branch.value[j]))
    check = time_integration_check(system, branch, j, periods=16)
    assert check.amplitude_error < 1e-2
    assert check.period_error < 1e-2


def test_the_check_against_the_linear_model_flags_a_disagreement():
    """The 501.5 µm point of the clearance scan on tables shared from 600 µm: the linear model
    there has 343 Hz, ζ = +0.244 (not a Hopf point); inside the thresholds, no message."""
    assert check_against_linear(239.6, 0.0, (343.0, 0.244)) is not None
    assert check_against_linear(200.0, 0.0, (200.0 * (1 + HOPF_CHECK_FREQUENCY / 2),
                                              HOPF_CHECK_ZETA / 2)) is None
    assert "ζ = +0.05" in check_against_linear(200.0, 0.0, (200.0, 0.05))


def test_a_range_that_does_not_bracket_the_start_is_an_input_error():
    with pytest.raises(InputError, match="load-kN"):
        self_excited_analysis(BASE, "load-kN", 3.0, 10.0)
    with pytest.raises(InputError, match=PARAMETER):
        self_excited_analysis(BASE, PARAMETER, -1.0, 4.0)
    with pytest.raises(InputError, match="--vary"):
        parse_vary("mass-kg:0:1")


def test_cli_bad_inputs_are_one_line_input_errors():
    runner = CliRunner()
    bad = runner.invoke(app, ["limit-cycle", "--flow-l-min", "1500", "--vary", "load-kN:3:10"])
    assert bad.exit_code == 2 and "load-kN" in bad.output
    bad = runner.invoke(app, ["limit-cycle", "--flow-l-min", "1500",
                              "--pivot-damping-N-m-s-rad", "-1", "--vary", "load-kN:0:10"])
    assert bad.exit_code == 2 and "tilt_damping" in bad.output
    bad = runner.invoke(app, ["limit-cycle", "--flow-l-min", "1500", "--lubrication", "bath",
                              "--vary", "load-kN:0:10"])
    assert bad.exit_code == 2 and "lubrication" in bad.output and "'bath'" in bad.output
    bad = runner.invoke(app, ["limit-cycle", "--vary", "flow-l-min:1400:1700"])
    assert bad.exit_code == 2 and "flow" in bad.output


@pytest.mark.slow
def test_cli_json_keys():
    runner = CliRunner()
    ok = runner.invoke(app, ["limit-cycle", "--flow-l-min", "1500", "--vary",
                             f"{PARAMETER}:0:8", "--n-steps", "8", "--harmonics", "3",
                             "--max-points", "4", "--json"])
    assert ok.exit_code == 0, ok.output
    out = json.loads(ok.stdout)
    assert set(out["hopf"][0]) >= {"value", "frequency_Hz", "criticality"}
    assert set(out["branch"][0]) >= {"value", "frequency_Hz", "amplitude_um", "stable"}


@pytest.mark.slow
def test_the_meniscus_lag_moves_the_hopf_point_linearly_in_its_time_constant():
    """The linear model with the starved pads' lagged fill: with τ → 0 its Hopf point along the
    pivot damping tends to the lag-free one (scale 0: the same; the shift is O(τ), halving τ
    halves it) at the lag-free frequency, which is the nonlinear model's Hopf point within
    the tables' accuracy (2.2421 N·m·s/rad there, 159.76 Hz)."""
    from thrustdyn.studies.self_excited import fill_lag_hopf_points

    shifts = []
    near = BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0, pivot_damping_N_m_s_rad=2.3)
    for scale in (0.0, 0.005, 0.01):
        (h,) = fill_lag_hopf_points(near, PARAMETER, 2.0, 2.6, time_constant_scale=scale,
                                    n_steps=1, tol=1e-6)
        shifts.append(h.value_lagged - h.value_quasi_static)
        assert h.value_quasi_static == pytest.approx(2.2421, rel=1e-2)
        assert h.frequency_quasi_static_Hz == pytest.approx(159.76, rel=3e-3)
    assert abs(shifts[0]) <= 2e-6
    assert shifts[2] > 0 and shifts[2] / shifts[1] == pytest.approx(2.0, rel=0.05)
    assert h.frequency_lagged_Hz == pytest.approx(h.frequency_quasi_static_Hz, rel=2e-3)


@pytest.mark.slow
def test_cli_meniscus_lag_key():
    runner = CliRunner()
    ok = runner.invoke(app, ["limit-cycle", "--flow-l-min", "1500", "--vary",
                             f"{PARAMETER}:0:8", "--n-steps", "2", "--harmonics", "2",
                             "--max-points", "3", "--meniscus-lag-scale", "1", "--json"])
    assert ok.exit_code == 0, ok.output
    (lagged,) = json.loads(ok.stdout)["hopf_meniscus_lag"]
    assert lagged["value_lagged"] > lagged["value_quasi_static"] > 0


def test_fill_lag_hopf_points_refuses_in_one_line_a_range_where_the_linear_model_has_no_film():
    """At 10 l/min the directed supply forms no film: the range is refused as an InputError
    naming the value (one line), not a FilmClosureError from inside the scan."""
    from thrustdyn.studies.self_excited import BaseInputs, fill_lag_hopf_points

    with pytest.raises(InputError, match="no film at flow-l-min = 10 ") as info:
        fill_lag_hopf_points(BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0, lubrication="directed"),
                             "flow-l-min", 10.0, 1600.0, n_steps=2)
    assert "\n" not in str(info.value)
