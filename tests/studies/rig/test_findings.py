"""Stage findings (studies/rig/findings.py): each stage's predicted axial lines and
conclusions, built from small synthetic data objects and checked against numbers the stages did
not produce (closed forms, the synthetic inputs)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from thrustdyn.solvers.linear import linear_modes
from thrustdyn.studies.rig.findings import FINDING_KEYS, stage_findings
from thrustdyn.studies.rig.stages.chain import ChainData
from thrustdyn.studies.rig.stages.coupled import CoupledCase, CoupledData
from thrustdyn.studies.rig.stages.flow import FlowData
from thrustdyn.studies.rig.stages.frequency_response import FrequencyResponseData, LoadPoint
from thrustdyn.studies.rig.stages.stability import StabilityCase, StabilityData
from thrustdyn.studies.rig.stages.summary import SummaryData, SummaryRow
from thrustdyn.studies.rig.stages.waterfalls import SweepMap, WaterfallsData


def _one_dof(mass_kg, stiffness_N_m, zeta):
    return linear_modes([[mass_kg]], [[stiffness_N_m]],
                        [[2.0 * zeta * math.sqrt(stiffness_N_m * mass_kg)]], dof_names=["shaft"])


def test_every_finding_has_the_contract_keys_and_a_stage_without_findings_has_none():
    assert stage_findings(object()) == []
    bad = SimpleNamespace(findings=lambda: [{"case": "load", "line_Hz": 1.0}])
    with pytest.raises(TypeError, match="lacks"):
        stage_findings(bad)


def test_summary_findings_are_the_axial_mode_per_case_and_its_distance_to_bending():
    args = ("load", "axial load", ["bearing-1"], [0.0, 5.0, 10.0], "kN", 250.0, 230.0, 370.0,
            [159.0, 166.5], "270 l/min per bearing, flooded housing")
    rows = (SummaryRow(*args, (250.0, 245.0, 0.2, False)),
            SummaryRow(*args, (250.0, 0.0, 1.4, True)))
    f, over = stage_findings(SummaryData(rows))
    assert set(f) == set(FINDING_KEYS)
    assert f["case"] == "load" and f["line_Hz"] == 245.0 and f["mechanism"] == "axial resonance"
    assert "230.0–370.0 Hz" in f["text"] and f"{250.0 - 166.5:.1f} Hz away" in f["text"]
    assert "0–10 kN" in f["where"] and "270 l/min" in f["where"]
    assert over["line_Hz"] is None and "no resonant line" in over["text"]


def test_chain_findings_give_a_line_at_the_damped_frequency_and_none_when_overdamped():
    m, k, zeta = 213.0, 3.3e8, 0.064
    one = _one_dof(m, k, 1.5)  # overdamped: no resonant line
    chain = _one_dof(m, k, zeta)
    data = ChainData(False, chain, one, None, "rig", "0 kN, 270 l/min per bearing")
    found = stage_findings(data)
    assert [f["line_Hz"] is None for f in found] == [True, False]
    expected_Hz = math.sqrt(k / m) * math.sqrt(1.0 - zeta ** 2) / (2.0 * math.pi)
    assert found[1]["line_Hz"] == pytest.approx(expected_Hz, rel=1e-9)
    assert "overdamped" in found[0]["text"] and "shaft" in found[1]["text"]
    assert all(f["case"] == "rig" and "270 l/min" in f["where"] for f in found)


def test_frequency_response_findings_follow_the_damping_and_the_interior_crests():
    nominal = SimpleNamespace(peak_interior=np.array([True]), peak_amplitude_m=np.array([2e-6]))
    family = SimpleNamespace(peak_interior=np.array([False, True]),
                             peak_frequency_Hz=np.array([60.0, 212.0]),
                             peak_amplitude_m=np.array([1e-7, 3e-6]))
    loads = (LoadPoint(0.0, None, 555.0, 1.5, None), LoadPoint(5.0, None, 210.0, 0.2, None))
    data = FrequencyResponseData("rig", 100.0, 3, (60.0, 300.0), 5.0, nominal, 210.0, 0.2,
                                 False, None, None, family, loads, "270 l/min per bearing")
    found = stage_findings(data)
    f_d = 210.0 * math.sqrt(1.0 - 0.2 ** 2)
    assert found[0]["case"] == "rig" and found[0]["line_Hz"] == pytest.approx(f_d)
    assert found[0]["amplitude_um"] == pytest.approx(2.0)
    family_modes = [f for f in found if f["case"] == "load" and f["mechanism"] == "axial resonance"]
    assert [f["line_Hz"] is None for f in family_modes] == [True, False]  # 0 kN overdamped
    (crest,) = [f for f in found if f["mechanism"] == "forced axial response"]
    assert crest["line_Hz"] == 212.0 and crest["amplitude_um"] == pytest.approx(3.0)
    assert crest["where"].startswith("5 kN")


def _sweep(interior, amplitude_m, peak_Hz, bistable=None):
    n = len(interior)
    smap = SimpleNamespace(parameter_units="kN", frequency_Hz=np.array([60.0, 300.0]),
                           peak_interior=np.array(interior), peak_amplitude_m=np.array(amplitude_m),
                           peak_frequency_Hz=np.array(peak_Hz),
                           bistable_intervals_Hz=bistable or tuple(() for _ in range(n)))
    return SweepMap("load", "axial load", [0.0, 5.0, 10.0][:n], 0, smap, 200.0, "natural",
                    "270 l/min per bearing, flooded housing")


def test_waterfall_findings_name_the_largest_interior_crest_or_none():
    peaks = _sweep([False, True, True], [5e-6, 1e-6, 4e-6], [60.0, 200.0, 230.0],
                   ((), (), ((225.0, 235.0),)))
    edge = _sweep([False, False], [5e-6, 4e-6], [60.0, 60.0])
    found = stage_findings(WaterfallsData((peaks, edge)))
    assert found[0]["line_Hz"] == 230.0 and found[0]["amplitude_um"] == pytest.approx(4.0)
    assert "5–10 kN" in found[0]["where"]  # only the values with an interior crest
    assert "200.0–230.0 Hz" in found[0]["text"] and "jumps" in found[0]["text"]
    assert found[1]["line_Hz"] is None and "band's edge" in found[1]["text"]


def test_coupled_findings_name_bending_modes_seen_through_the_collar_tilt():
    modes = [{"natural_frequency_Hz": 161.8, "damped_frequency_Hz": 159.0, "damping_ratio": 0.18,
              "kind": "bending backward", "axial_probe_participation": 0.19},
             {"natural_frequency_Hz": 270.0, "damped_frequency_Hz": 268.0, "damping_ratio": 0.1,
              "kind": "axial", "axial_probe_participation": 1.0}]
    case = CoupledCase("load", "axial load", ["bearing-1"], 14000.0,
                       SimpleNamespace(band_modes=lambda: modes), "0 kN, 270 l/min")
    found = stage_findings(CoupledData((case,), None, None, {}))
    assert [f["line_Hz"] for f in found] == [159.0, 268.0]
    assert [f["mechanism"] for f in found] == ["bending mode via collar tilt", "axial resonance"]
    assert "0.19" in found[0]["text"] and "14000 rpm" in found[0]["where"]


def _map(stable):
    z = np.array([[0.2, 0.1], [0.05, -0.1 if not stable else 0.02]])
    return SimpleNamespace(first="load_N", second="clearance_m", solved=np.ones((2, 2), bool),
                           stable=z > 0, damping_ratio=z,
                           frequency_Hz=np.array([[100.0, 110.0], [120.0, 185.5]]),
                           least_damped_point=lambda: (1, 1),
                           verdict=lambda: "a verdict")


def _stability_case(study, stable_nominal, load_map, temperature_map):
    mode = SimpleNamespace(damped_frequency_Hz=185.5, damping_ratio=-0.12 if not stable_nominal
                           else 0.3, kind="collar axial", side="both", pattern="in phase")
    return StabilityCase(study, study, ("bearing-2",), 600.0, 14000.0, 55.0, 2.0,
                         SimpleNamespace(stable=stable_nominal, least_damped=mode), load_map,
                         temperature_map, "1500 l/min per bearing, flooded housing")


def test_stability_findings_list_unstable_modes_or_conclude_none_found():
    maps = {"a": _map(True), "b": _map(False)}
    data = StabilityData((_stability_case("load", True, "a", "a"),
                          _stability_case("clearance", False, "a", "b")), maps, 213.0, None)
    found = stage_findings(data)
    load = [f for f in found if f["case"] == "load"]
    clearance = [f for f in found if f["case"] == "clearance"]
    assert len(load) == 1 and load[0]["line_Hz"] is None
    assert load[0]["text"].startswith("None found") and "0.02" in load[0]["text"]  # least ζ
    assert [f["line_Hz"] for f in clearance] == [185.5, 185.5]  # nominal point, map b
    assert "static load × clearance" in clearance[1]["where"]


def test_flow_findings_say_where_in_flow_a_dead_band_appears_per_arrangement():
    nan = np.nan
    band = np.full((1, 2, 2, 2), nan)
    band[0, 0, 0] = [47.0, 213.0]  # directed, 166.6 l/min only
    faces = np.full((1, 2, 2, 2), 90.0)
    data = FlowData(cases=("axial load: bearing-1",), flows_l_min=(166.6, 1500.0),
                    clearance_um=np.array([260.0]), rotor_mass_kg=213.0, dead_band_um=band,
                    loaded_face_stiffness_N_m=np.full((1, 2, 2, 7), nan),
                    face_position_um=faces, face_frequency_Hz=faces,
                    face_damping_ratio=faces, tilting_stiffness_Nm_rad=np.zeros((1, 2, 2)),
                    failures=(), cpu_seconds=0.0)
    directed, flooded = stage_findings(data)
    assert directed["case"] == "load" and directed["mechanism"] == "dead band"
    assert "166.6 l/min" in directed["where"] and "1500" not in directed["where"]
    assert "47–213 µm at 166.6 l/min" in directed["text"]
    assert flooded["line_Hz"] is None and flooded["text"].startswith("No dead band")
    assert "flooded housing" in flooded["where"]
