"""The main job `thrustdyn run` (studies/rig/) and `thrustdyn report`, through typer's CliRunner.

One --quick run of the built-in case into a temporary folder (with its own bearing cache) is
shared by the tests: every figure of the report is a real PNG, every NetCDF opens with units,
a second run recomputes nothing, an interrupted or changed stage is the only one recomputed,
the report rebuilds from the folder alone, bad input is a one-line error naming the field.
"""

from __future__ import annotations

import json
import re
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.netcdf import load_dataset
from thrustdyn.studies.rig import STAGES

runner = CliRunner()
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
CASE = Path(__file__).resolve().parents[3] / "src" / "thrustdyn" / "case" / "builtin" / "decamillo-rig.toml"


def _run(args, env):
    t0 = time.perf_counter()
    res = runner.invoke(app, args, env=env)
    return res, time.perf_counter() - t0


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    root = tmp_path_factory.mktemp("rig")
    env = {"THRUSTDYN_CACHE_DIR": str(root / "cache")}
    out = root / "out"
    args = ["run", "--case", "decamillo-rig", "--out", str(out), "--quick", "--workers", "2",
            "--json"]
    res, seconds = _run(args, env)
    assert res.exit_code == 0, res.output
    return {"root": root, "env": env, "out": out, "args": args, "seconds": seconds,
            "data": json.loads(res.stdout)}


def test_quick_run_computes_every_stage_and_reports_json(quick):
    data = quick["data"]  # stdout holds the JSON only (progress went to stderr)
    assert data["computed"] == list(STAGES) and data["reused"] == []
    assert set(data["stages"]) == set(STAGES)
    for name, stage in data["stages"].items():
        assert stage["computed"] and stage["files"], name
        for f in stage["files"]:
            assert (quick["out"] / f).is_file(), f
    # key numbers are there and physical
    nominal = data["stages"]["frequency_response"]["summary"]["nominal"]
    assert nominal["natural_frequency_Hz"] > 0 and 0 < nominal["damping_ratio"]
    table8 = data["stages"]["transient"]["summary"]["cases"]
    assert [c["case"] for c in table8] == [1, 2, 3, 4, 5]
    speed = 14000.0  # the built-in case: synchronous line n/60
    assert table8[4]["frequency_Hz"] == pytest.approx(speed / 60.0, rel=1e-12)
    lateral = data["stages"]["lateral"]["summary"]["cases"]
    assert lateral[0]["tilting_stiffness_Nm_rad"][0] > 0 and lateral[0]["tilting_stiffness_Nm_rad"][1] > 0
    assert lateral[1]["tilting_stiffness_Nm_rad"][0] == 0.0  # case 2: bearing #2 only (Table 4)
    assert lateral[3]["tilting_stiffness_Nm_rad"][1] == 0.0  # case 4: bearing #1 only
    # a stiffer support with its collar springs raises both bending modes (Table 6 form)
    for case in lateral:
        assert np.all(np.array(case["bending_with_Hz"]) >= np.array(case["bending_without_Hz"]))


def _nominal_film_coefficients(data):
    """(k, c) of both bearings in parallel at their zero-load positions, from the bearing
    stage's own equilibria (bearing layer: equilibrium_position on the curves)."""
    curves = data["stages"]["bearing_curves"]["summary"]["curves"]
    nominal = [c for c in curves if c["clearance_um"] == 260.0 and c["speed_rpm"] == 14000.0
               and c["inlet_temperature_C"] == 55.0]
    assert sorted(c["bearing"] for c in nominal) == ["bearing-1", "bearing-2"]
    return (sum(c["stiffness_N_m"] for c in nominal), sum(c["damping_N_s_m"] for c in nominal))


def test_axial_results_agree_with_the_linearised_films(quick):
    """Two code paths meet: the one-mass model's linearised mode and its harmonic-balance
    response (AFT on the tabulated laws) against k, c of the bearing layer's equilibria.

    At 0 kN both bearings sit at their zero-load positions, so ω_n = √(Σk/m) and
    ζ = Σc/(2√(Σk·m)) exactly (1e-9: root-finding tolerances); the response to A0 = 700 N is
    far below the films (< 1 µm on 130 µm), so at every HB point its amplitude is the linear
    receptance A0/|k − mω² + icω| to within the film nonlinearity, of relative order
    (a/h)² ≈ 4e-6 for a ≈ 0.26 µm on h ≈ 130 µm (tolerance 1e-4).
    """
    data = quick["data"]
    k, c = _nominal_film_coefficients(data)
    m = 213.0  # [rotor] mass_kg of the built-in case
    nominal = data["stages"]["frequency_response"]["summary"]["nominal"]
    assert nominal["natural_frequency_Hz"] == pytest.approx(np.sqrt(k / m) / (2 * np.pi),
                                                            rel=1e-9)
    assert nominal["damping_ratio"] == pytest.approx(c / (2 * np.sqrt(k * m)), rel=1e-9)
    ds = load_dataset(quick["out"] / "frequency_response" / "frf_nominal.nc")
    w = ds["omega"].values
    amp = ds["amplitude"].values[:, 0]
    linear = 700.0 / np.abs(k - m * w**2 + 1j * c * w)
    assert amp.max() < 1e-6
    np.testing.assert_allclose(amp, linear, rtol=1e-4)


def test_every_report_figure_is_a_png_and_html_is_self_contained(quick):
    out = quick["out"]
    md = (out / "report.md").read_text()
    figures = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    expected = sum(1 for s in quick["data"]["stages"].values()
                   for f in s["files"] if f.endswith(".png"))
    assert len(figures) == expected >= 30
    import matplotlib.image as mpimg

    for rel in figures:
        path = out / rel
        assert path.read_bytes()[:8] == PNG_MAGIC, rel
        image = mpimg.imread(path)
        assert image.shape[0] > 100 and image.shape[1] > 100, rel
    captions = re.findall(r"^Figure \d+\. .+$", md, flags=re.MULTILINE)
    assert len(captions) == len(figures)
    assert sum("paper Fig." in c for c in captions) >= 20  # each names its paper figure form
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == len(figures)
    assert "<img alt" in html and "src='data:" in html and ".png'" not in html
    for table in ("Table 5 form", "Table 6 form", "Table 7 form", "Table 8 form"):
        assert table in md


def test_every_netcdf_opens_with_units(quick):
    files = sorted(quick["out"].rglob("*.nc"))
    assert len(files) > 40
    for path in files:
        ds = load_dataset(path)
        if path.name == "stage.nc":
            assert ds.attrs["input_hash"] and json.loads(ds.attrs["manifest"])["files"]
            continue
        for name, var in ds.variables.items():
            if var.dtype.kind in "fc" and var.size and name not in ds.dims:  # numbers: units
                assert "units" in var.attrs, f"{path.name}: {name}"


def test_second_run_recomputes_nothing(quick):
    res, seconds = _run(quick["args"], quick["env"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["computed"] == [] and data["reused"] == list(STAGES)
    assert all(not s["computed"] for s in data["stages"].values())
    assert seconds < 0.5 * quick["seconds"]


def test_report_rebuilds_from_the_folder_without_recomputing(quick):
    out = quick["out"]
    stamps = {p: p.stat().st_mtime_ns for p in out.rglob("*.nc")}
    written_by_run = (out / "report.md").read_text()
    (out / "report.md").unlink()
    (out / "report.html").unlink()
    res = runner.invoke(app, ["report", "--out", str(out), "--json"], env=quick["env"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["missing"] == [] and data["stages"] == list(STAGES)
    assert "data:image/png;base64," in (out / "report.html").read_text()
    # the stored sections alone give the run's report, word for word
    assert (out / "report.md").read_text() == written_by_run
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*.nc")} == stamps


def test_interrupted_or_changed_stage_is_the_only_one_recomputed(quick):
    out, env = quick["out"], quick["env"]
    # as if killed during the transient stage, after four of its five integrations
    (out / "transient" / "stage.nc").unlink()
    (out / "sweeps" / "transient" / next(iter(sorted(
        p.name for p in (out / "sweeps" / "transient").glob("*.nc"))))).unlink()
    res, _ = _run(quick["args"], env)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["computed"] == ["transient"]
    transient = data["stages"]["transient"]["summary"]  # the finished integrations are kept
    assert (transient["integrations_computed"], transient["integrations_reused"]) == (1, 4)
    # a changed pad-map setting invalidates the pad maps only (each stage hashes the case, the
    # [studies] sub-tables it depends on and the code)
    text = CASE.read_text()
    assert "side_load_kN = 10.0" in text
    case = quick["root"] / "changed.toml"
    case.write_text(text.replace("side_load_kN = 10.0", "side_load_kN = 9.0"))
    args = ["run", "--case", str(case), "--out", str(out), "--quick", "--workers", "2", "--json"]
    res, _ = _run(args, env)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["computed"] == ["pad_maps"]
    assert data["reused"] == [s for s in STAGES if s != "pad_maps"]
    side = data["stages"]["pad_maps"]["summary"]
    assert all(v["film_pivot_um"] > 0 for v in side.values())
    assert "WARNING" not in (out / "report.md").read_text()  # every stage fits these inputs


def test_corrupt_stored_files_are_set_aside_and_recomputed(quick):
    out, env = quick["out"], quick["env"]
    # a stage output changed on disk (still a readable NetCDF) and a sweep point that is not
    # NetCDF at all: neither is used, neither is fatal
    target = out / "chain" / "chain_modes.nc"
    data = bytearray(target.read_bytes())
    data[-3] ^= 0xFF
    target.write_bytes(bytes(data))
    point = sorted((out / "sweeps" / "transient").glob("*.nc"))[0]
    point.write_bytes(b"CDF\x01 truncated")
    (out / "transient" / "stage.nc").unlink()
    res, _ = _run(quick["args"], env)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    # (pad_maps too when the test before left the folder with another case's pad maps)
    assert {"chain", "transient"} <= set(data["computed"]) <= {"chain", "transient", "pad_maps"}
    assert "chain/chain_modes.nc: fails its checksum (changed or corrupted): set aside" in res.stderr
    assert f"warning: sweep point {point}" in res.stderr and "Traceback" not in res.output
    assert "reused 4 of 5 stored points" in res.stderr  # the resume says what it reused
    assert (out / "chain" / "chain_modes.nc.bad").is_file() and point.with_name(
        point.name + ".bad").is_file()
    assert data["stages"]["transient"]["summary"]["integrations_reused"] == 4
    assert all(isinstance(s["warnings"], list) for s in data["stages"].values())
    # the chain's laminar films at the rig's 14000 rpm are beyond the turbulence onset: the
    # recomputed file carries the stage's findings, as the manifest does
    chain_warnings = load_dataset(out / "chain" / "chain_modes.nc").attrs["warnings"]
    assert chain_warnings == data["stages"]["chain"]["warnings"]
    assert all("turbulence onset" in w for w in chain_warnings)


def test_bad_input_is_a_one_line_error_naming_the_field(tmp_path):
    text = CASE.read_text().replace("clearance_um = 260.0", "clearance_um = -5.0", 1)
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    res = runner.invoke(app, ["run", "--case", str(bad), "--out", str(tmp_path / "o"), "--quick"])
    assert res.exit_code == 2
    assert "bearings.0.clearance_um" in res.output and "Traceback" not in res.output
    assert not (tmp_path / "o").exists()  # validation comes before the folder is made
    text = CASE.read_text()
    load_values = re.search(r"^\[studies\.waterfalls\.load\]\nvalues = .*$", text, flags=re.MULTILINE)
    assert load_values
    bad.write_text(text.replace(load_values.group(0), "[studies.waterfalls.load]\nvalues = []"))
    res = runner.invoke(app, ["run", "--case", str(bad), "--out", str(tmp_path / "o"), "--quick"])
    assert res.exit_code == 2 and "studies.waterfalls.load.values" in res.output
    # a stage that fails (a side load no film carries) fails the run, naming the stage, and
    # leaves no report
    bad.write_text(CASE.read_text().replace("side_load_kN = 10.0", "side_load_kN = 1e6"))
    res = runner.invoke(app, ["run", "--case", str(bad), "--out", str(tmp_path / "f"), "--quick",
                              "--stages", "pad_maps"])
    assert res.exit_code == 2 and "[pad_maps] FAILED" in res.output, res.output
    assert "Traceback" not in res.output and not (tmp_path / "f" / "report.md").exists()
    res = runner.invoke(app, ["run", "--out", str(tmp_path / "o"), "--stages", "pad_maps,nope"])
    assert res.exit_code == 2 and "nope" in res.output
    res = runner.invoke(app, ["report", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "error:" in res.output and "Traceback" not in res.output


@pytest.mark.slow
def test_full_run_of_the_built_in_case(tmp_path):
    """The README's main command, full grids (minutes): every stage computed, report written."""
    res = runner.invoke(app, ["run", "--case", "decamillo-rig", "--out", str(tmp_path / "rig"),
                              "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert set(data["stages"]) == set(STAGES)
    assert (tmp_path / "rig" / "report.html").stat().st_size > 100_000
    waterfalls = data["stages"]["waterfalls"]["summary"]
    assert all(waterfalls[s]["complete"] for s in ("load", "clearance", "temperature", "speed"))
    # time integration before the load ramp vs linear theory: p2p = 2·A0/|k − mω² + icω|
    # with k, c of the bearing layer's equilibria (amplitudes ≪ films: 1 %, the envelope
    # medians include a few cycles next to the ramp's start)
    k, c = _nominal_film_coefficients(data)
    for case in data["stages"]["transient"]["summary"]["cases"]:
        w = 2 * np.pi * case["frequency_Hz"]
        linear = 2 * 700.0 / abs(k - 213.0 * w**2 + 1j * c * w)
        assert case["peak_to_peak_at_zero_load_um"] * 1e-6 == pytest.approx(linear, rel=0.01)


def test_coupled_stage_table_and_checks(quick):
    """The coupled stage: a mode table per Table 4 case (kinds, participation in [0, 1]); its
    decoupled bending frequencies (collar tilt springs on the lateral model) equal the lateral
    stage's Table 6 'with tilting' values of the first case within 1 % (the two stages compute
    the tilting stiffness independently: collar law vs finite differences of pad solves), and
    without the tilt damping the coupled model gives those decoupled frequencies (1e-3)."""
    data = quick["data"]["stages"]
    coupled = data["coupled"]["summary"]
    assert [c["study"] for c in coupled["cases"]] == ["load", "clearance", "temperature", "speed"]
    for case in coupled["cases"]:
        for m in case["modes"]:
            assert m["kind"].split()[0] in ("axial", "bending", "mixed")
            assert 0.0 <= m["axial_probe_participation"] <= 1.0
    check = coupled["bending_check_Hz"]
    lateral = data["lateral"]["summary"]["cases"][0]["bending_with_Hz"]
    assert check["decoupled"] == pytest.approx(lateral, rel=1e-2)
    assert check["coupled without tilt damping"] == pytest.approx(check["decoupled"], rel=1e-3)
    assert min(check["coupled"]) > max(check["decoupled"][:1])  # the tilt damping stiffens
    nl = coupled["nonlinear"]
    assert set(nl) == {"axial force", "lateral force", "unbalance"}
    lat = nl["lateral force"]["probe_harmonics_at_peak_m"]
    # the automatic stability method: at this size (3 nonlinear DOFs of about a dozen) Magnus
    # and the condensed monodromy cost about the same by the measured-cost model
    # (solvers/stability.py), and either meets its accuracy; Hill is never the cheaper here
    assert lat[2] > 0 and nl["lateral force"]["stability_method"] in ("magnus", "condensed")
    assert coupled["probe_spectrum"]["amplitude_at_m"]["1x"] == pytest.approx(lat[1], rel=0.05)
    # zero by symmetry, a summary says so instead of a number: a circular forward whirl
    # (unbalance) has a constant tilt magnitude, so no 2ω at the probe
    assert nl["unbalance"]["probe_harmonics_at_peak_m"][2] == "below the floor"
    assert coupled["probe_spectrum"]["noise_floor_m"] > 0
