"""`thrustdyn pad-stability` through typer's CliRunner: the JSON contract, the files of --out,
the text summary, bad input as one line with exit code 2."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.netcdf import load_dataset

runner = CliRunner()
BASE = ["pad-stability", "--bearing", "decamillo-2", "--clearance-um", "600", "--speed-rpm",
        "14000", "--inlet-C", "55", "--n-r", "11", "--n-theta", "15"]


def test_json_contract_and_files(tmp_path):
    res = runner.invoke(app, [*BASE, "--load-kN", "2", "--json", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)  # nothing else on stdout
    assert set(data) >= {"modes", "least_damped", "stable", "operating_point", "inputs"}
    assert all({"natural_frequency_Hz", "damped_frequency_Hz", "damping_ratio", "kind"} <= set(m)
               for m in data["modes"])
    assert data["non_oscillating"] == []  # no real root at this state
    assert len(data["modes"]) == 1 + 2 * (8 + 8)  # collar + pitch, roll of 16 pads
    least = min(data["modes"], key=lambda m: m["damping_ratio"])
    assert data["least_damped"] == least
    assert data["stable"] is all(m["growth_rate_1_s"] < 0 for m in data["modes"])
    op = data["operating_point"]
    assert 8 * op["direct_pad_load_N"] - 8 * op["reverse_pad_load_N"] == pytest.approx(2e3, rel=1e-6)
    assert data["inputs"]["rotor_mass_kg"] == 213.0 and data["inputs"]["pivot"]["kind"] == "rigid"
    ds = load_dataset(tmp_path / "pad_stability.nc")
    # one spelling of the inlet temperature: inlet_temperature_C in the inputs and the dataset
    assert "inlet_C" not in data["inputs"] and "inlet_C" not in ds.attrs
    assert data["inputs"]["inlet_temperature_C"] == ds.attrs["inlet_temperature_C"] == 55.0
    assert ds["natural_frequency"].attrs["units"] == "Hz"
    assert ds["damped_frequency"].attrs["units"] == "Hz" and ds["direct_film"].attrs["units"] == "m"
    np.testing.assert_allclose(ds["damping_ratio"].values,
                               [m["damping_ratio"] for m in data["modes"]])
    assert (tmp_path / "modes.png").stat().st_size > 10_000
    assert sorted(data["files"]) == sorted(str(tmp_path / n) for n in ("pad_stability.nc", "modes.png"))


def test_text_summary_groups_the_repeated_pad_patterns():
    res = runner.invoke(app, BASE)
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert "STABLE" in lines[0] and "rigid pivot" in lines[0]
    assert lines[2].startswith("least damped: ")
    assert "natural" in lines[2] and "damped frequency" in lines[2]
    assert "f_n [Hz]" in lines[4] and "f_d [Hz]" in lines[4]
    counts = [int(line.split()[3]) for line in lines[5:] if line.split()[0][0].isdigit()]
    assert sum(counts) == 33 and max(counts) > 1  # every mode listed once, repeats counted


def test_compliant_pivot_adds_the_pad_axial_modes():
    res = runner.invoke(app, [*BASE, "--pivot", "linear", "--pivot-stiffness-N-m", "2e8",
                              "--pad-thickness-mm", "40", "--pivot-damping-N-s-m", "100",
                              "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert len(data["modes"]) == 1 + 3 * 16
    assert any(m["kind"] == "pad axial" for m in data["modes"])
    assert data["inputs"]["pivot"] == {"kind": "linear", "pad_stiffness_N_m": 2e8}
    assert data["inputs"]["pad_mass_kg"][0] > 0


@pytest.mark.parametrize("args, words", [
    (["--pivot", "elastic"], ["--pivot = 'elastic'"]),
    (["--pivot", "linear"], ["--pivot-stiffness-N-m"]),
    (["--pivot", "linear", "--pivot-stiffness-N-m", "1e9"], ["--pad-thickness-mm"]),
    (["--pivot", "hertz", "--pad-mass-kg", "1"], ["--pivot-radius-mm"]),
    (["--pivot-radius-mm", "20"], ["--pivot-radius-mm = 20.0", "only for --pivot hertz"]),
    (["--pivot", "linear", "--pivot-stiffness-N-m", "-1", "--pad-mass-kg", "1"],
     ["pivot.pad_stiffness_N_m"]),
    (["--pivot", "linear", "--pivot-stiffness-N-m", "1e9", "--pad-mass-kg", "0"], ["pad_mass_kg"]),
    (["--pivot", "linear", "--pivot-stiffness-N-m", "1e9", "--pad-thickness-mm", "-2"],
     ["pad_thickness_m"]),
    (["--pad-inertia-kg-m2", "0"], ["pad_inertia_kg_m2"]),
    (["--pad-inertia-kg-m2", "1e-3,2e-3,3e-3"], ["pad_inertia_kg_m2", "pitch,roll"]),
    (["--pad-inertia-kg-m2", "x"], ["pad_inertia_kg_m2 = 'x'"]),
    (["--rotor-mass-kg", "0"], ["rotor_mass_kg = 0.0"]),
    (["--tilt-damping-N-m-s-rad", "-1"], ["tilt_damping_N_m_s_rad"]),
    (["--load-kN", "nan"], ["--load-kN = nan"]),
    (["--load-kN", "1e4"], ["film would close"]),
    (["--bearing", "nope"], ["bearing = 'nope'"]),
    (["--clearance-um", "0"], ["clearance_um = 0.0"]),
])
def test_bad_input_is_one_line_exit_2(args, words):
    res = runner.invoke(app, [*BASE, *args])
    assert res.exit_code == 2, res.output
    err = res.stderr.strip()
    assert len(err.splitlines()) == 1 and err.startswith("error: "), err
    for w in words:
        assert w in err, err


def test_flow_above_the_demand_is_the_flooded_result_and_a_starved_one_moves_it():
    flooded = json.loads(runner.invoke(app, [*BASE, "--load-kN", "2", "--json"]).stdout)
    fed = runner.invoke(app, [*BASE, "--load-kN", "2", "--json", "--flow-l-min", "100000"])
    assert fed.exit_code == 0, fed.output
    fed = json.loads(fed.stdout)
    # supply >= demand: today's pads (linearised as a mass-conserving film: to round-off)
    for key in ("natural_frequency_Hz", "damped_frequency_Hz", "damping_ratio"):
        np.testing.assert_allclose([m[key] for m in fed["modes"]],
                                   [m[key] for m in flooded["modes"]], rtol=1e-6)
    assert fed["inputs"]["flow_l_min"] == 100000 and fed["inputs"]["flow_split_direct"] == 0.5
    starved = runner.invoke(app, [*BASE, "--load-kN", "2", "--json", "--flow-l-min", "1500"])
    assert starved.exit_code == 0, starved.output
    op, op0 = json.loads(starved.stdout)["operating_point"], flooded["operating_point"]
    # starved pads carry less at the same films: the collar sits nearer the float's centre
    assert op["direct_pad_load_N"] < op0["direct_pad_load_N"]
    assert abs(op["direct_film_m"] - 300e-6) < abs(op0["direct_film_m"] - 300e-6)


@pytest.mark.parametrize("args, field", [(["--flow-l-min", "-5"], "flow_l_min"),
                                         (["--flow-l-min", "1500", "--flow-split-direct", "1.2"],
                                          "flow_split_direct")])
def test_bad_supply_options_are_one_line_errors(args, field):
    res = runner.invoke(app, [*BASE, *args])
    assert res.exit_code == 2, res.output
    assert "error:" in res.output and field in res.output and "Traceback" not in res.output


def test_collar_tilts_join_the_model_and_need_both_inputs(tmp_path):
    """With the collar's inertia and tilt restraint the model gains two DOFs and their modes
    ("collar tilt", a one-wave pattern of the pads); the datasets carry the tilt energy; one
    input alone is a one-line error naming the missing option."""
    tilt = ["--collar-tilt-inertia-kg-m2", "2.5", "--collar-tilt-stiffness-N-m-rad", "1e6"]
    res = runner.invoke(app, [*BASE, "--isothermal", *tilt, "--json", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert len(data["modes"]) == 3 + 2 * (8 + 8)
    tilts = [m for m in data["modes"] if m["kind"] == "collar tilt"]
    assert len(tilts) >= 2
    assert data["inputs"]["collar_tilt_inertia_kg_m2"] == 2.5
    ds = load_dataset(tmp_path / "pad_stability.nc")
    assert "energy_collar_tilt" in ds
    res = runner.invoke(app, [*BASE, "--isothermal", *tilt[:2]])
    assert res.exit_code == 2
    assert "--collar-tilt-stiffness-N-m-rad" in res.output and "Traceback" not in res.output


@pytest.mark.parametrize("layer", ["film-fraction", "uniform-thickness"])
def test_fill_lag_option_gives_the_lagged_collar_mode_beside_the_assembled_one(layer):
    res = runner.invoke(app, [*BASE, "--load-kN", "2", "--flow-l-min", "1500", "--isothermal",
                              "--inlet-layer", layer, "--fill-lag", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    lag = data["fill_lag"]
    assert data["inputs"]["fill_lag"] is True
    assert data["inputs"]["inlet_layer"] == layer
    # one lagged void per pad (film-fraction), one per starved strip node (uniform layer)
    assert set(lag["fill_states"]) == set(lag["time_constants_s"]) and lag["fill_states"]
    assert all((n == 1) == (layer == "film-fraction") for n in lag["fill_states"].values())
    # the quasi-static root (Newton on m λ² + Z(λ/i) = 0) is the assembled system's collar mode
    collar = min((m for m in data["modes"] if m["kind"] == "collar axial"),
                 key=lambda m: m["damping_ratio"])
    assert lag["damping_ratio_quasi_static"] == pytest.approx(collar["damping_ratio"], abs=1e-9)
    assert lag["damped_frequency_quasi_static_Hz"] == pytest.approx(
        collar["damped_frequency_Hz"], rel=1e-9)
    # τ = 2(2π/N − φ_w)/Ω of a starved pad, below one pad passage 2π/(NΩ)·2
    omega = 14000 * 2 * np.pi / 60
    for tau in lag["time_constants_s"].values():
        assert 0.0 < tau < 2 * (2 * np.pi / 8) / omega
    assert lag["damping_changes_sign"] is ((lag["damping_ratio_quasi_static"] < 0)
                                           != (lag["damping_ratio_lagged"] < 0))


def test_fill_lag_without_the_option_is_null_and_refused_on_a_compliant_pivot():
    res = runner.invoke(app, [*BASE, "--load-kN", "2", "--isothermal", "--json"])
    assert json.loads(res.stdout)["fill_lag"] is None
    res = runner.invoke(app, [*BASE, "--load-kN", "2", "--isothermal", "--fill-lag", "--pivot",
                              "linear", "--pivot-stiffness-N-m", "1e9", "--pad-mass-kg", "1"])
    assert res.exit_code == 2 and "--fill-lag" in res.output
