"""`thrustdyn diagnose` and `thrustdyn ssv` on a case where exactly one mechanism is planted:
analytic inverse-square films (a bearing kind with no pads), so the only line is the axial
resonance of the shaft mass on the two films, f_d = √(k/m)·√(1 − ζ²)/2π; bad inputs name the
option (exit 2); the map is resumable and recomputes a corrupted record."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

import support.inverse_square_kind  # noqa: F401  (registers the kind)
from thrustdyn.cli.main import app

runner = CliRunner()
K1, K2, C1, C2, MASS = 1.2e9, 1.4e9, 4.0e4, 4.0e4, 213.0

PLANTED = f"""
name = "planted-axial"
lubricant = "ISO VG32"
[operating]
speed_rpm = 14000.0
inlet_temperature_C = 55.0
static_load_kN = 0.0
[[bearings]]
name = "bearing-1"
kind = "inverse-square"
clearance_um = 260.0
centred_stiffness_N_m = {K1}
centred_damping_N_s_m = {C1}
[[bearings]]
name = "bearing-2"
kind = "inverse-square"
clearance_um = 260.0
centred_stiffness_N_m = {K2}
centred_damping_N_s_m = {C2}
[rotor]
mass_kg = {MASS}
static_load_mode = "loader"
[excitation]
amplitude_N = 700.0
frequency_min_Hz = 60.0
frequency_max_Hz = 270.0
harmonics = 3
"""


def planted_frequency_Hz() -> float:
    k, c = K1 + K2, C1 + C2
    zeta = c / (2 * math.sqrt(k * MASS))
    return math.sqrt(k / MASS) * math.sqrt(1 - zeta**2) / (2 * math.pi)


@pytest.fixture
def planted_case(tmp_path):
    path = tmp_path / "planted.toml"
    path.write_text(PLANTED)
    return str(path)


def test_diagnose_names_the_planted_axial_resonance(planted_case):
    f = planted_frequency_Hz()
    result = runner.invoke(app, ["diagnose", "--case", planted_case, "--line-Hz", f"{f + 3:.6f}",
                                 "--load-kN", "0", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    names = [m["name"] for m in data["mechanisms"]]
    assert names == ["axial resonance"]
    best = data["mechanisms"][0]
    assert best["frequency_Hz"] == pytest.approx(f, rel=1e-6)
    assert best["distance_Hz"] == pytest.approx(3.0, abs=1e-4)
    for key in ("name", "frequency_Hz", "distance_Hz", "amplitude_um", "evidence",
                "discriminating_test"):
        assert key in best
    assert {m["name"] for m in data["absent"]} >= {"bending mode via collar tilt",
                                                    "dead-band rattling", "pad instability"}


def test_diagnose_out_writes_the_ranked_mechanisms_and_their_figure(planted_case, tmp_path):
    from thrustdyn.netcdf import load_dataset

    f = planted_frequency_Hz()
    out = tmp_path / "diag"
    result = runner.invoke(app, ["diagnose", "--case", planted_case, "--line-Hz", f"{f + 3:.6f}",
                                 "--load-kN", "0", "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert sorted(data["files"]) == sorted([str(out / "diagnosis.nc"),
                                            str(out / "diagnosis.png")])
    ds = load_dataset(out / "diagnosis.nc")
    assert list(ds["mechanism"].values) == ["axial resonance"]
    assert float(ds["frequency_Hz"][0]) == pytest.approx(f, rel=1e-6)
    assert ds["frequency_Hz"].attrs["units"] == "Hz" and ds.attrs["line_Hz"] == pytest.approx(f + 3)


def test_diagnose_text_is_readable(planted_case):
    result = runner.invoke(app, ["diagnose", "--case", planted_case, "--line-Hz", "500",
                                 "--load-kN", "0"])
    assert result.exit_code == 0, result.output
    assert "1. axial resonance" in result.output and "tell it apart" in result.output


@pytest.mark.parametrize("args, field", [
    (["--line-Hz", "0"], "--line-Hz"),
    (["--line-Hz", "-5"], "--line-Hz"),
    (["--line-Hz", "140", "--amplitude-um", "-1"], "--amplitude-um"),
    (["--line-Hz", "140", "--amplitude-um", "0"], "--amplitude-um"),
])
def test_diagnose_bad_input_names_the_option(planted_case, args, field):
    result = runner.invoke(app, ["diagnose", "--case", planted_case, "--load-kN", "0"] + args)
    assert result.exit_code == 2
    assert field in result.output and "Traceback" not in result.output


def test_ssv_map_names_the_planted_resonance_and_resumes(planted_case, tmp_path):
    out = tmp_path / "map"
    args = ["ssv", "--case", planted_case, "--vary", "operating.static_load_kN:0:0:1",
            "--vary", "operating.speed_rpm:10000:14000:2", "--out", str(out), "--json"]
    first = runner.invoke(app, args)
    assert first.exit_code == 0, first.output
    data = json.loads(first.stdout)
    assert data["run"]["computed"] == 2 and data["fields"] == ["operating.static_load_kN",
                                                               "operating.speed_rpm"]
    assert data["units"] == {"operating.static_load_kN": "kN", "operating.speed_rpm": "rpm"}
    for point in data["points"]:
        assert point["dominant"] == "axial resonance"
        assert point["line_Hz"] == pytest.approx(planted_frequency_Hz(), rel=1e-6)
        assert len(point["mechanisms"]) == 6
    import xarray as xr

    with xr.open_dataset(out / "ssv_map.nc") as ds:
        assert ds["line_frequency"].attrs["units"] == "Hz"
        assert ds["operating.static_load_kN"].attrs["units"] == "kN"
        assert str(ds["mechanism"].values[int(ds["dominant"].values[0, 0])]) == "axial resonance"
    records = sorted((out / "points").glob("*.json"))
    assert len(records) == 2
    again = json.loads(runner.invoke(app, args).stdout)
    assert again["run"]["computed"] == 0 and again["run"]["reused"] == 2
    text = records[0].read_text().replace('"present": true', '"present": false')
    records[0].write_text(text)
    mended = json.loads(runner.invoke(app, args).stdout)
    assert mended["run"]["set_aside"] == 1 and mended["run"]["computed"] == 1
    assert [p["dominant"] for p in mended["points"]] == ["axial resonance"] * 2


@pytest.mark.parametrize("vary, word", [
    (["operating.static_load_kN:0:1"], "FIELD:LOW:HIGH:N"),
    (["operating.static_load_kN:1:0:2", "operating.speed_rpm:1:2:2"], "LOW <= HIGH"),
    (["operating.static_load_kN:0:1:2", "operating.static_load_kN:0:1:2"], "differ"),
    (["operating.static_load_kN:0:1:2"], "two fields"),
    (["operating.no_such_field:0:1:2", "operating.speed_rpm:1:2:2"], "no_such_field"),
])
def test_ssv_bad_vary_names_the_option(planted_case, tmp_path, vary, word):
    args = ["ssv", "--case", planted_case, "--out", str(tmp_path / "m")]
    for v in vary:
        args += ["--vary", v]
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert word in result.output and "Traceback" not in result.output
    assert not (tmp_path / "m").exists()  # refused before any work


def test_ssv_map_with_a_third_field_draws_its_panels(planted_case, tmp_path):
    out = tmp_path / "panels"
    args = ["ssv", "--case", planted_case, "--vary", "operating.static_load_kN:0",
            "--vary", "operating.speed_rpm:10000,14000",
            "--vary", "operating.inlet_temperature_C:50,60", "--out", str(out), "--json"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["panel_field"] == "operating.inlet_temperature_C"
    assert data["panel_values"] == [50.0, 60.0] and len(data["points"]) == 4
    assert [p["inputs"]["operating.inlet_temperature_C"] for p in data["points"]] == [
        50.0, 50.0, 60.0, 60.0]
    for point in data["points"]:  # the films do not depend on the oil temperature
        assert point["line_Hz"] == pytest.approx(planted_frequency_Hz(), rel=1e-6)
    import xarray as xr

    with xr.open_dataset(out / "ssv_map.nc") as ds:
        assert ds["line_frequency"].dims == ("operating.inlet_temperature_C",
                                             "operating.static_load_kN", "operating.speed_rpm")
        assert ds.attrs["panels"] == "operating.inlet_temperature_C"


@pytest.mark.parametrize("vary, word", [
    (["bearings.lubrication:directed,flooded-housing", "operating.speed_rpm:1:2:2"], "numbers"),
    (["operating.static_load_kN:0", "operating.speed_rpm:1,1"], "distinct"),
    (["operating.static_load_kN:0", "operating.speed_rpm:1", "operating.inlet_temperature_C:5",
      "rotor.mass_kg:1"], "at most"),
])
def test_ssv_bad_listed_vary_names_the_option(planted_case, tmp_path, vary, word):
    args = ["ssv", "--case", planted_case, "--out", str(tmp_path / "m")]
    for v in vary:
        args += ["--vary", v]
    result = runner.invoke(app, args)
    assert result.exit_code == 2 and word in result.output and "--vary" in result.output


def test_ssv_map_on_a_dask_local_cluster_matches_the_serial_map(planted_case, tmp_path):
    """The map on the study engine's Dask runner (a real LocalCluster, forked workers that
    inherit the planted kind): the same records as the serial map."""
    pytest.importorskip("distributed")
    from thrustdyn.case import load_case
    from thrustdyn.studies.ssv.map import ssv_map
    from thrustdyn.studies.ssv.point import SsvOptions

    case = load_case(planted_case)
    vary = ["operating.static_load_kN:0", "operating.speed_rpm:10000,14000"]
    options = SsvOptions(subharmonic=False)
    serial = ssv_map(case, vary, tmp_path / "serial", options=options, workers=1)
    dask = ssv_map(case, vary, tmp_path / "dask", options=options, dask="local:1")
    assert dask.run["runner"].startswith("Dask LocalCluster") and dask.run["computed"] == 2
    assert [r["mechanisms"] for r in dask.records] == [r["mechanisms"] for r in serial.records]
    assert dask.records[0]["mechanisms"][0]["frequency_Hz"] == pytest.approx(
        planted_frequency_Hz(), rel=1e-6)
