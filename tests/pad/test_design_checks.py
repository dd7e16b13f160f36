"""Design checks: each finding appears exactly when its value crosses the user's limit."""

import json

import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.errors import InputError
from thrustdyn.pad import DesignLimits, PadSolverOptions, design_checks, solve_pad_film
from thrustdyn.case import build_lubricant, build_pad_geometry

RUN = dict(speed_rad_s=1466.1, inlet_temperature_K=328.15)


@pytest.fixture(scope="module")
def nominal():
    """THD pad of bearing #1 at a 100 µm pivot film (laminar model)."""
    return solve_pad_film(build_pad_geometry("decamillo-1"), build_lubricant("ISO VG32"),
                          film_m=100e-6, **RUN)


def test_each_limit_is_crossed_exactly_where_the_value_is(nominal):
    t_max_C, h_min_um = nominal.T_max_K - 273.15, nominal.h_min_m * 1e6
    quiet = DesignLimits(max_temperature_C=t_max_C + 0.01, min_film_um=h_min_um - 0.01,
                         check_flow_regime=False)
    assert design_checks(nominal, quiet) == []
    hot = design_checks(nominal, quiet.model_copy(update={"max_temperature_C": t_max_C - 0.01}))
    assert len(hot) == 1 and "T_max" in hot[0] and f"{t_max_C:.1f}" in hot[0]
    thin = design_checks(nominal, quiet.model_copy(update={"min_film_um": h_min_um + 0.01}))
    assert len(thin) == 1 and "h_min" in thin[0]


def test_flow_regime_warning_follows_the_onset_and_the_model(nominal):
    limits = DesignLimits(max_temperature_C=1e3, min_film_um=1e-3)
    assert nominal.Re_max > 1000.0  # the rig's pad at 14000 rpm
    assert any("Re_max" in w for w in design_checks(nominal, limits, 1000.0))
    assert design_checks(nominal, limits, nominal.Re_max * 1.01) == []
    turbulent = solve_pad_film(build_pad_geometry("decamillo-1"), build_lubricant("ISO VG32"),
                               film_m=100e-6, options=PadSolverOptions(turbulent=True), **RUN)
    assert design_checks(turbulent, limits, 1000.0) == []  # the turbulent model is in regime


def test_bad_limits_are_named():
    with pytest.raises(InputError, match="max_temperature_C"):
        DesignLimits(max_temperature_C=-3.0)


def test_pad_cli_reports_the_findings():
    runner = CliRunner()
    res = runner.invoke(app, ["pad", "--film-um", "100", "--isothermal", "--json",
                              "--max-temperature-C", "50"])
    assert res.exit_code == 0, res.output
    warnings = json.loads(res.stdout)["warnings"]
    assert any("T_max" in w for w in warnings)  # isothermal at 55 °C inlet > 50 °C limit
    res = runner.invoke(app, ["pad", "--film-um", "100", "--isothermal",
                              "--max-temperature-C", "50"])
    assert res.exit_code == 0 and "warning: T_max" in res.stderr
    assert runner.invoke(app, ["pad", "--film-um", "100", "--max-temperature-C", "-1"]).exit_code == 2
