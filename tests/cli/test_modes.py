"""`thrustdyn modes` through typer's CliRunner (analytic bearing laws stand in for the curves)."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from support.analytic_bearing import InverseSquareBearing
from thrustdyn.cli.main import app

CL = 260e-6
runner = CliRunner()


@pytest.fixture
def analytic_laws(monkeypatch):
    laws = {
        "bearing-1": InverseSquareBearing.from_centred_stiffness(CL, 1.2e9, 1.0e5),
        "bearing-2": InverseSquareBearing.from_centred_stiffness(CL, 1.4e9, 1.0e5),
    }
    import thrustdyn.cli.modes as modes_cli

    monkeypatch.setattr(modes_cli, "_laws", lambda case, spec, progress, **options: laws)
    return laws


def test_modes_json_one_mass(analytic_laws):
    result = runner.invoke(app, ["modes", "--json", "--resonate-at-Hz", "150",
                                 "--resonate-at-Hz", "200"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["dof"] == ["shaft"]
    assert data["stiffness_to_resonate_N_m"]["150"] == pytest.approx(
        213.0 * (2 * math.pi * 150.0) ** 2, rel=1e-12)
    k = 1.2e9 + 1.4e9  # both bearings centred at zero load
    assert data["undamped_frequency_Hz"][0] == pytest.approx(math.sqrt(k / 213.0) / (2 * math.pi),
                                                            rel=1e-9)


def test_modes_rig_chain_out_folder(analytic_laws, tmp_path):
    result = runner.invoke(app, ["modes", "--rig-chain", "--load-kN", "5", "--json",
                                 "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["dof"] == ["shaft", "housing-1", "housing-2"]
    assert len(data["modes"]) == 3
    assert data["equilibrium"]["film_force_N"]["bearing-1"] == pytest.approx(5e3, rel=1e-9)
    for name in ("modes.nc", "equilibrium.nc", "modes.png"):
        assert (tmp_path / name).stat().st_size > 0
    for rec in data["modes"]:  # the one convention: both frequencies and ζ
        assert rec["damped_frequency_Hz"] == pytest.approx(
            rec["natural_frequency_Hz"] * math.sqrt(max(0.0, 1 - rec["damping_ratio"] ** 2)),
            rel=1e-9) or rec["overdamped"]
    assert isinstance(data["non_oscillating_decay_rate_1_s"], list)
    text = runner.invoke(app, ["modes", "--rig-chain"])
    assert text.exit_code == 0 and "undamped natural frequencies" in text.stdout
    assert "f_n [Hz]" in text.stdout and "f_d [Hz]" in text.stdout
    assert "natural frequency" in text.stdout and "damped frequency" in text.stdout


def test_modes_stiffness_study(analytic_laws, tmp_path):
    result = runner.invoke(app, ["modes", "--stiffness-study", "--json", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    study = json.loads(result.stdout)["stiffness_study"]
    assert len(study["natural_frequency_Hz"]) == len(study["pivot_stiffness_N_m"])
    assert (tmp_path / "chain_stiffness.png").stat().st_size > 0
    text = runner.invoke(app, ["modes", "--stiffness-study"])
    assert text.exit_code == 0 and "one-mass (rigid)" in text.stdout


def test_modes_bad_case_is_a_clean_error(analytic_laws, tmp_path):
    bad = tmp_path / "bad.toml"
    from thrustdyn.case import load_case

    base = load_case("decamillo-rig")
    bad.write_text(
        f'name = "bad"\n[operating]\nspeed_rpm = 14000.0\ninlet_temperature_C = 55.0\n'
        f'[[bearings]]\nname = "bearing-1"\nparameter_set = "decamillo-1"\nclearance_um = 260.0\n'
        f'[rotor]\nmass_kg = {base.rotor.mass_kg}\n'
        f'[excitation]\namplitude_N = 700.0\nfrequency_min_Hz = 60.0\nfrequency_max_Hz = 270.0\n'
        f'[chain]\npreset = "decamillo-rig"\nsupport_stiffness_N_m = -1.0\n')
    result = runner.invoke(app, ["modes", "--case", str(bad)])
    assert result.exit_code == 2
    assert "support_stiffness_N_m" in result.output and "Traceback" not in result.output


@pytest.mark.slow
def test_modes_on_the_real_rig_curves():
    """The rig's own curves (pad solves; cached by the bearing layer)."""
    result = runner.invoke(app, ["modes", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    k = sum(data["equilibrium"]["film_stiffness_N_m"].values())
    assert data["undamped_frequency_Hz"][0] == pytest.approx(math.sqrt(k / 213.0) / (2 * math.pi),
                                                            rel=1e-9)


CHAIN_CASE = """
name = "explicit-chain"
lubricant = "ISO VG32"
[operating]
speed_rpm = 14000.0
inlet_temperature_C = 55.0
static_load_kN = 3.0
[[bearings]]
name = "bearing-1"
parameter_set = "decamillo-1"
clearance_um = 260.0
[[bearings]]
name = "bearing-2"
parameter_set = "decamillo-2"
clearance_um = 260.0
[rotor]
mass_kg = 213.0
static_load_mode = "loader"
[excitation]
amplitude_N = 700.0
frequency_min_Hz = 100.0
frequency_max_Hz = 400.0
harmonics = 3
[[chain.masses]]
name = "housing-1"
mass_kg = 25.0
[[chain.masses]]
name = "housing-2"
mass_kg = 40.0
[[chain.links]]
kind = "film"
bearing = "bearing-1"
pads = "housing-1"
[[chain.links]]
kind = "loader"
node = "housing-1"
stiffness_N_m = 2e7
[[chain.links]]
kind = "film"
bearing = "bearing-2"
pads = "housing-2"
[[chain.links]]
kind = "spring"
name = "support-2"
a = "housing-2"
stiffness_N_m = 3e8
damping_N_s_m = 2e5
"""


@pytest.fixture
def chain_case(tmp_path, monkeypatch, analytic_laws):
    """A case file with an explicit [chain] table; analytic laws stand in for the curves."""
    import thrustdyn.case.axial as case_axial

    monkeypatch.setattr(case_axial, "case_bearing_laws",
                        lambda case, **options: dict(analytic_laws))
    path = tmp_path / "chain.toml"
    path.write_text(CHAIN_CASE)
    return path


def _case_chain(path, laws):
    from thrustdyn.case import build_chain, load_case, parse_chain_spec

    case = load_case(str(path))
    return build_chain(parse_chain_spec(case.chain), laws, shaft_mass_kg=213.0,
                       static_load_N=3e3, excitation_N=700.0,
                       bearing_names=["bearing-1", "bearing-2"])


def test_frf_takes_the_chain_of_the_case_file(chain_case, analytic_laws, tmp_path):
    """`thrustdyn frf` on the case's 3-DOF chain: its modes, and the response of the chain
    built from the same table by the library (same HB settings as the CLI)."""
    import numpy as np

    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.solvers.continuation import frequency_response

    res = runner.invoke(app, ["frf", "--case", str(chain_case), "--json", "--out",
                              str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    eq, rs = data["equilibrium"], data["response"]
    assert eq["model"] == "chain"
    chain = _case_chain(chain_case, analytic_laws)
    assert chain.dof_names == ("shaft", "housing-1", "housing-2")
    modes = linear_modes_at(chain)
    np.testing.assert_allclose(eq["undamped_natural_frequency_Hz"], modes.undamped_frequency_Hz,
                               rtol=1e-9)
    assert eq["shaft_position_um"] == pytest.approx(chain.equilibrium_state[0] * 1e6, rel=1e-9)
    r = frequency_response(chain, (2 * math.pi * 100.0, 2 * math.pi * 400.0), harmonics=3,
                           ds_max=0.1)
    assert rs["success"] and rs["n_points"] == r.n_points
    assert rs["peak"]["frequency_Hz"] == pytest.approx(r.peak.omega_rad_s / (2 * math.pi),
                                                       rel=1e-9)
    assert rs["peak"]["amplitude_um"] == pytest.approx(r.peak.amplitude_m * 1e6, rel=1e-9)
    from thrustdyn.netcdf import load_dataset

    assert load_dataset(tmp_path / "out" / "frf.nc").attrs["model"] == "chain"


def test_transient_takes_the_chain_of_the_case_file(chain_case, analytic_laws):
    """`thrustdyn transient` integrates the case's chain; the load ramp ends where it started,
    so the final peak-to-peak is the steady response of the chain at the base load."""
    import numpy as np

    from thrustdyn.solvers.harmonic_balance import solve_hb

    res = runner.invoke(app, ["transient", "--case", str(chain_case), "--json", "--base-load-kN",
                              "3", "--load-kN", "6", "--ramp-up-s", "0.02", "--hold-s", "0.02",
                              "--ramp-down-s", "0.02", "--duration-s", "0.2",
                              "--frequency-Hz", "250"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["model"] == "chain" and data["load_law_kN"]["level"] == 6.0
    chain = _case_chain(chain_case, analytic_laws)
    sol = solve_hb(chain, 2 * math.pi * 250.0, harmonics=5)
    p2p = 2 * sol.amplitude_m[0] * 1e6
    assert data["final_peak_to_peak_um"] == pytest.approx(p2p, rel=5e-3)
    assert data["max_peak_to_peak_um"] > data["final_peak_to_peak_um"]
    assert np.isfinite(data["min_film_um"]) and data["min_film_um"] > 0
