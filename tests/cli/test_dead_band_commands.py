"""The commands at the rig's oil flows (issue 20, item 3): at 166.6 and 270 l/min per bearing
the directed supply leaves both bearings of the built-in rig case with a dead band, and the
commands answer (coarse curves to stay fast)."""

import json

import numpy as np

import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app

runner = CliRunner()
COARSE = ["--positions", "9", "--workers", "1", "--lubrication", "directed"]  # the band of a directed supply (the built-in cases state flooded housings)


def _json(args):
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


@pytest.mark.parametrize("flow", ["166.6", "270"])
def test_curves_report_the_dead_band_per_point(flow):
    point = _json(["curves", "--flow-l-min", flow, "--json", "--no-tilting", *COARSE])["points"][0]
    low, high = point["dead_band_um"]
    assert 0.0 < low < high < point["clearance_um"]
    assert point["zero_load_equilibrium"] is None


@pytest.mark.parametrize("flow", ["166.6", "270"])
def test_modes_report_the_band_and_the_modes_on_each_face(flow):
    data = _json(["modes", "--flow-l-min", flow, "--json", *COARSE])
    assert set(data["dead_band_um"]) == {"bearing-1", "bearing-2"}
    assert len(data["faces"]) == 2
    for face in data["faces"]:
        assert face["face"] in ("direct", "reverse")
        low, high = data["dead_band_um"][face["bearing"]]
        assert face["position_um"] in (pytest.approx(low), pytest.approx(high))
        assert face["film_stiffness_N_m"] > 0.0
        assert face["modes"] and face["modes"][0]["natural_frequency_Hz"] > 0.0
    assert any("dead band" in w for w in data["warnings"])


@pytest.mark.parametrize("flow", ["166.6", "270"])
def test_frf_at_zero_load_in_a_band_gives_the_floating_orbit_and_the_faces(flow):
    data = _json(["frf", "--flow-l-min", flow, "--harmonics", "1", "--json", *COARSE])
    modes = _json(["modes", "--flow-l-min", flow, "--json", *COARSE])
    band = data["dead_band"]
    assert band["dead_band_um"] == modes["dead_band_um"]
    assert [(f["face"], f["bearing"], f["film_stiffness_N_m"]) for f in band["faces"]] == [
        (f["face"], f["bearing"], f["film_stiffness_N_m"]) for f in modes["faces"]]
    # each collar at its band's centre
    for name, (low, high) in band["dead_band_um"].items():
        assert band["floating_position_um"][name] == pytest.approx(0.5 * (low + high))
    # the free-mass orbit A0/(m ω²) at the range's lowest frequency (60 Hz: inside the bands)
    peak = data["response"]["peak"]
    assert peak["frequency_Hz"] == pytest.approx(60.0)
    assert peak["amplitude_um"] == pytest.approx(1e6 * 700.0 / (213.0 * (2 * np.pi * 60.0) ** 2))
    assert data["response"]["success"] and not data["response"]["all_stable"]
    # on a face: the linear receptance of m, k_face, c_face at the peak frequency
    for face in band["faces"]:
        k, c = face["film_stiffness_N_m"], face["film_damping_N_s_m"]
        w = 2 * np.pi * face["response_peak"]["frequency_Hz"]
        assert face["response_peak"]["amplitude_um"] == pytest.approx(
            1e6 * 700.0 / abs(k - 213.0 * w**2 + 1j * w * c), rel=1e-9)
    assert any("floats in the dead bands" in w for w in data["warnings"])


def test_frf_inside_a_band_edge_jump_is_one_line_naming_the_band(tmp_path):
    # the film-fraction inlet: its starved film ends at a fold carrying load, a jump in F
    case = _directed_case(tmp_path, 166.6, inlet_layer="film-fraction")
    args = ["frf", "--case", case, "--harmonics", "1", "--load-kN", "0.1", "--positions", "9",
            "--workers", "1"]
    runner.invoke(app, args)  # computes the film-fraction tables (progress lines)
    res = runner.invoke(app, args)  # from the cache: the refusal alone
    assert res.exit_code == 2
    assert "dead band" in res.output and "modes" in res.output
    assert res.output.strip().count("\n") == 0


def test_frf_at_a_light_load_on_the_uniform_layer_face_answers():
    """The rig case's uniform-thickness layer (rig_supply R6): the starved film runs to zero
    load at the band edge (its table to 1e-3 of the onset load, 0.69 and 1.31 kN here), so a load far
    inside the film-fraction inlet's jump rests on the face."""
    data = _json(["frf", "--flow-l-min", "166.6", "--harmonics", "1", "--load-kN", "2.0",
                  "--json", *COARSE])
    assert data["response"]["success"]


def test_transient_at_zero_load_in_a_band_integrates_through_the_clearance():
    data = _json(["transient", "--flow-l-min", "270", "--duration-s", "0.05", "--json",
                  *COARSE])
    start = data["start"]
    assert start["floating"]
    for name, (low, high) in start["dead_band_um"].items():
        assert start["collar_position_um"][name] == pytest.approx(0.5 * (low + high))
    assert data["excitation_frequency_Hz"] == pytest.approx(60.0)  # the band's lowest
    # from rest the free mass drifts at A0/(mω) and crosses its band onto a face's film
    assert data["max_peak_to_peak_um"] > 2e6 * 700.0 / (213.0 * (2 * np.pi * 60.0) ** 2)
    # the thickest film at a band edge (direct: low; reverse: cl − high): some film got thinner
    edge = max(max(low, 260.0 - high) for low, high in start["dead_band_um"].values())
    assert data["min_film_um"] < edge


def test_transient_ramp_from_a_floating_base_is_one_line():
    res = runner.invoke(app, ["transient", "--flow-l-min", "270", "--load-kN", "5",
                              "--duration-s", "0.01", *COARSE])
    assert res.exit_code == 2
    assert "dead bands" in res.output and res.output.strip().count("\n") == 0


@pytest.mark.slow
def test_flow_waterfall_from_100_l_min_answers_in_the_bands(tmp_path):
    data = _json(["waterfall", "--study", "flow", "--values", "166.6,270,1500", "--harmonics",
                  "1", "--json", "--out", str(tmp_path / "wf"), *COARSE])
    values = {v["flow_l_min"]: v for v in data["values"]}
    assert set(values) == {166.6, 270.0, 1500.0}
    for flow in (166.6, 270.0):
        assert values[flow]["natural_frequency_Hz"] == 0.0
        assert values[flow]["peak_amplitude_um"] == pytest.approx(
            1e6 * 700.0 / (213.0 * (2 * np.pi * 60.0) ** 2))
    assert any("floats in the dead bands" in w for w in data["warnings"])


def test_study_points_in_a_band_answer(tmp_path):
    study = tmp_path / "flow.toml"
    study.write_text(
        'case = "decamillo-rig"\n'
        'outputs = ["natural_frequency_Hz", "damping_ratio", "crest_amplitude_um"]\n'
        '[fixed]\n"bearings.lubrication" = "directed"\n"pad_solver.thermal" = false\n'
        '[grid]\n"bearings.flow_l_min" = [270.0]\n[settings]\nn_positions = 9\n')
    data = _json(["study", str(study), "--out", str(tmp_path / "out"), "--workers", "1",
                  "--no-figures", "--json"])
    assert data["failures"] == [] and data["succeeded_points"] == 1
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "out" / "study.nc")
    assert float(ds["natural_frequency_Hz"].values.ravel()[0]) == 0.0
    assert np.isnan(ds["damping_ratio"].values.ravel()[0])
    assert float(ds["crest_amplitude_um"].values.ravel()[0]) == pytest.approx(
        1e6 * 700.0 / (213.0 * (2 * np.pi * 60.0) ** 2))
    ds.close()


@pytest.mark.slow
@pytest.mark.parametrize("flow", ["166.6", "270"])
def test_frf_answers_with_the_collar_on_its_loaded_face(flow):
    data = _json(["frf", "--flow-l-min", flow, "--harmonics", "1", "--load-kN", "20", "--json",
                  *COARSE])
    assert data["response"]["success"] and data["response"]["n_points"] > 0


@pytest.mark.slow
def test_campbell_from_bearings_in_a_band_has_zero_tilting_stiffness():
    data = _json(["campbell", "--from-bearings", "--flow-l-min", "166.6", "--isothermal",
                  "--n-speeds", "3", "--json"])
    assert all(d["dead_band"] and d["total_Nm_rad"] == 0.0
               for d in data["tilting_stiffness_detail"])


@pytest.mark.slow
def test_pad_stability_in_a_band_gives_the_modes_on_each_face():
    data = _json(["pad-stability", "--flow-l-min", "166.6", "--load-kN", "0", "--n-r", "7",
                  "--n-theta", "9", "--isothermal", "--json"])
    low, high = data["dead_band_um"]
    assert [f["face"] for f in data["faces"]] == ["direct", "reverse"]
    assert [f["position_um"] for f in data["faces"]] == [pytest.approx(low), pytest.approx(high)]
    for face in data["faces"]:  # the collar's axial mode among them (in frequency order:
        # on the default uniform inlet layer the pads' pitch-roll modes lie below it)
        assert [m["kind"] for m in face["modes"]].count("collar axial") == 1
    assert any("dead band" in w for w in data["warnings"])


def _directed_case(tmp_path, flow, inlet_layer=None):
    """The built-in rig case with a directed supply of ``flow`` l/min per bearing (and
    another inlet layer than the case's, if given)."""
    from importlib.resources import files

    text = files("thrustdyn.case").joinpath("builtin/decamillo-rig.toml").read_text()
    text = text.replace('lubrication = "flooded-housing"',
                        f'lubrication = "directed"\nflow_l_min = {flow}')
    if inlet_layer is not None:
        text = text.replace('inlet_layer = "uniform-thickness"', f'inlet_layer = "{inlet_layer}"')
    path = tmp_path / "directed.toml"
    path.write_text(text)
    return str(path)


def test_coupled_reports_the_band_and_the_modes_on_each_face(tmp_path):
    case = _directed_case(tmp_path, 166.6)
    data = _json(["coupled", "--case", case, "--linear-only", "--positions", "9", "--workers",
                  "1", "--json"])
    modes = _json(["modes", "--case", case, "--positions", "9", "--workers", "1", "--json"])
    # the same set as the axial chain's (second model: the one-mass chain of `modes`)
    assert set(data["dead_band_um"]) == set(modes["dead_band_um"])
    for name, band in data["dead_band_um"].items():
        assert band == pytest.approx(modes["dead_band_um"][name], rel=1e-12)
    assert [(f["face"], f["bearing"]) for f in data["faces"]] == [
        (f["face"], f["bearing"]) for f in modes["faces"]]
    for face, axial in zip(data["faces"], modes["faces"]):
        assert face["position_um"] == pytest.approx(axial["position_um"], rel=1e-9)
        assert face["modes"]
    assert any("dead band" in w for w in data["warnings"])


def test_rig_chain_faces_in_a_band_of_several_free_dofs():
    """The rig chain at zero load in a directed band: the shaft and the housing on the
    constant-force loader both float (two free DOFs); every face is reported, and with the
    collar on bearing #1's face the undamped frequencies are the closed forms of the chain
    left: housing 2 on its support √(k_s/m_2), shaft and housing 1 on that face's film
    √(k_1(1/m_s + 1/m_1)), and the pair's free motion (0)."""
    from thrustdyn.parameter_sets.rig_chain import RIG_CHAIN

    data = _json(["modes", "--flow-l-min", "166.6", "--rig-chain", "--json", *COARSE])
    faces = {(f["bearing"], f["face"]): f for f in data["faces"]}
    assert set(faces) == {(b, s) for b in ("bearing-1", "bearing-2")
                          for s in ("direct", "reverse")}
    for (name, side), face in faces.items():
        low, high = data["dead_band_um"][name]
        assert face["position_um"] == pytest.approx(low if side == "direct" else high)
    face = faces[("bearing-1", "direct")]
    k1, m_s = face["film_stiffness_N_m"], 213.0
    expected = sorted([0.0, np.sqrt(RIG_CHAIN["support_stiffness_N_m"] / RIG_CHAIN["housing_2_mass_kg"]),
                       np.sqrt(k1 * (1 / m_s + 1 / RIG_CHAIN["housing_1_mass_kg"]))])
    got = sorted(2 * np.pi * f for f in face["undamped_frequency_Hz"])
    assert got == pytest.approx(expected, rel=1e-6, abs=1e-2)


@pytest.mark.slow
def test_campbell_from_bearings_in_a_band_gives_the_faces(tmp_path):
    """Per face: the tilting stiffness from the bearing curves at that face's position (the
    side's one-sided stiffness at the band edge times Σ y_k²/N, computed here from the curves
    directly) and the Campbell lines equal to `campbell --tilting-stiffness-Nm-rad` given that
    stiffness; the band's own answer is the rotor with no tilting stiffness."""
    import math

    from thrustdyn.bearing import compute_curves
    from thrustdyn.parameter_sets import get_table4_study
    from thrustdyn.pad.options import PadSolverOptions
    from thrustdyn.studies.table4_tilting import _table4_study_bearing
    from thrustdyn.units import m_to_um

    common = ["campbell", "--isothermal", "--n-speeds", "3", "--modes", "6", "--json"]
    data = _json([*common, "--from-bearings", "--flow-l-min", "166.6", "--out", str(tmp_path)])
    bare = _json([*common, "--tilting-stiffness-Nm-rad", "0,0"])
    np.testing.assert_allclose(data["campbell"]["natural_frequency_Hz"],
                               bare["campbell"]["natural_frequency_Hz"], rtol=1e-12)
    assert data["faces"] is not None and len(data["faces"]) == 4  # two bearings, two faces each
    assert any("'faces'" in w for w in data["warnings"])
    assert str(tmp_path / "campbell_faces.png") in data["files"]
    from thrustdyn.netcdf import load_dataset

    stored = load_dataset(tmp_path / "campbell_faces.nc")
    np.testing.assert_allclose(stored["tilting_stiffness"].values,
                               [f["tilting_stiffness_Nm_rad"] for f in data["faces"]])
    study = get_table4_study("axial load")
    for face in data["faces"]:
        bearing = _table4_study_bearing(study, face["bearing"], PadSolverOptions(thermal=False),
                                        166.6, 0.5, "directed")
        curves = compute_curves(bearing)
        low, high = curves.dead_band_m
        direct = face["face"] == "direct"
        position = low if direct else high
        assert face["position_um"] == pytest.approx(m_to_um(position), rel=1e-12)
        table = curves.direct if direct else curves.reverse
        geometry = bearing.direct if direct else bearing.reverse_geometry
        s = position if direct else bearing.clearance_m - position
        k_side = -float(table.load_curve(s)[1])  # the side's film at the band edge (wet node)
        n = geometry.n_pads
        arms_sq = sum((geometry.pivot_radius_m * math.sin(2 * math.pi * k / n
                                                          + geometry.pivot_theta_rad)) ** 2
                      for k in range(n))
        assert face["tilting_stiffness_Nm_rad"] == pytest.approx(k_side * arms_sq / n, rel=1e-9)
        assert face["tilting_stiffness_Nm_rad"] > 0
        pair = face["tilting_stiffness_pair_Nm_rad"]
        assert pair[face["bearing_number"] - 1] == face["tilting_stiffness_Nm_rad"]
        assert pair[2 - face["bearing_number"]] == 0.0  # the other collar still in its band
        given = _json([*common, "--tilting-stiffness-Nm-rad", f"{pair[0]!r},{pair[1]!r}"])
        np.testing.assert_allclose(face["campbell"]["natural_frequency_Hz"],
                                   given["campbell"]["natural_frequency_Hz"], rtol=1e-12)
        # a collar resting on a face holds its tilt: the first bending line rises
        assert face["campbell"]["natural_frequency_Hz"][0][0] > \
            data["campbell"]["natural_frequency_Hz"][0][0]
