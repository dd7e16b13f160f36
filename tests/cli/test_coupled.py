"""`thrustdyn coupled` through typer's CliRunner on the built-in rig case (bearing curves on 11
positions, computed once into the session's cache folder)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app

runner = CliRunner()
FAST = ["--positions", "11", "--linear-only"]


@pytest.fixture(scope="module", autouse=True)
def cache(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("THRUSTDYN_CACHE_DIR", str(tmp_path_factory.mktemp("coupled-cli-cache")))
    yield
    mp.undo()


def test_json_modes_have_the_documented_keys():
    result = runner.invoke(app, ["coupled", "--case", "decamillo-rig", "--load-kN", "2",
                                 "--json", *FAST])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["modes"], "the rig has bending modes in 50-300 Hz"
    for m in data["modes"]:
        assert {"natural_frequency_Hz", "damped_frequency_Hz", "damping_ratio", "kind",
                "axial_probe_participation"} <= set(m)
        assert m["kind"].split()[0] in ("axial", "bending", "mixed")
        assert 0.0 <= m["axial_probe_participation"] <= 1.0
        assert 50.0 <= m["damped_frequency_Hz"] <= 300.0
        assert m["natural_frequency_Hz"] >= m["damped_frequency_Hz"]
    # real roots are never modes of the band: they are listed apart by their decay rate
    assert data["non_oscillating"]
    assert {"decay_rate_1_s", "kind"} == set(data["non_oscillating"][0])
    assert data["static_load_N"] == pytest.approx(2000.0)
    assert data["probe"]["radius_m"] == pytest.approx(0.12)


def test_text_and_out_folder(tmp_path):
    result = runner.invoke(app, ["coupled", "--collar", "1", "--probe-angle-deg", "90",
                                 "--out", str(tmp_path), *FAST])
    assert result.exit_code == 0, result.output
    assert "probe on collar 1" in result.stdout and "damped frequency in 50-300 Hz" in result.stdout
    for name in ("coupled_modes.nc", "coupled_campbell.nc", "receptance_unbalance.nc",
                 "coupled_campbell.png", "probe_receptance.png"):
        assert (tmp_path / name).stat().st_size > 0


@pytest.mark.parametrize("args, field", [
    (["--probe-radius-mm", "200"], "probe.radius_m"),
    (["--probe-radius-mm", "40"], "probe.radius_m"),
    (["--collar", "3"], "--collar"),
    (["--misalignment-mrad", "50"], "misalignment_rad"),
    (["--speed-rpm", "-5"], "--speed-rpm"),
])
def test_bad_input_is_one_line_and_exit_2(args, field):
    result = runner.invoke(app, ["coupled", *FAST, *args])
    assert result.exit_code == 2, result.output
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and field in lines[0], result.stderr


def test_design_checks_are_those_of_modes_at_the_same_point():
    """At 900 kN the rig's films are hot and thin (the modes command warns of T_max above the
    pad limit and h_min below the minimum film): coupled warns the same findings, in the
    JSON, as ``warning:`` lines and, with --strict, as exit status 2 (issue 24, defect 1)."""
    point = ["--load-kN", "900", "--positions", "11"]
    modes = runner.invoke(app, ["modes", *point, "--json"])
    assert modes.exit_code == 0, modes.output
    expected = json.loads(modes.stdout)["warnings"]
    assert any("T_max" in w for w in expected) and any("h_min" in w for w in expected)
    coupled = runner.invoke(app, ["coupled", *point, "--linear-only", "--json"])
    assert coupled.exit_code == 0, coupled.output
    assert json.loads(coupled.stdout)["warnings"] == expected
    text = runner.invoke(app, ["coupled", *point, "--linear-only"])
    assert text.exit_code == 0, text.output
    assert f"warning: {expected[0]}" in text.stderr
    strict = runner.invoke(app, ["coupled", *point, "--linear-only", "--strict"])
    assert strict.exit_code == 2, strict.output
    assert "error: --strict" in strict.stderr
