"""The ssv stage's parts (issue 23) on a hand-made map with planted mechanisms: one finding
per case and mechanism present (the shared contract's keys), the predicted line of the
planted one, the datasets with units, and the sections referencing every figure."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from thrustdyn.plots.rig_stages import STAGE_FIGURES  # noqa: E402
from thrustdyn.studies.rig.sections import STAGE_SECTIONS  # noqa: E402
from thrustdyn.studies.rig.settings import QUICK_SETTINGS, STAGE_SETTINGS, STAGES, rig_settings  # noqa: E402
from thrustdyn.studies.rig.stages.ssv import FIELDS, SsvStageData  # noqa: E402
from thrustdyn.studies.ssv.map import SsvMap  # noqa: E402
from thrustdyn.studies.ssv.mechanism import MECHANISMS, Mechanism, absent  # noqa: E402

LOADS, FLOWS = (0.0, 10.0), (166.6, 1500.0)


def _records(planted):
    """Every point: the planted mechanism(s) of planted(load, flow), the others absent."""
    out = []
    for load in LOADS:
        for flow in FLOWS:
            present = {m.name: m for m in planted(load, flow)}
            out.append({"inputs": {FIELDS[0]: load, FIELDS[1]: flow}, "error": None,
                        "warnings": [],
                        "mechanisms": [present.get(n, absent(n, "not planted")).to_dict()
                                       for n in MECHANISMS]})
    return out


def _data():
    def resonance(load, flow):
        return [Mechanism("axial resonance", True, 200.0 + load, 2.0 + load,
                          uncertainty_Hz=10.0)]

    def rattling(load, flow):
        if load == 0.0 and flow == 166.6:
            return [Mechanism("dead-band rattling", True, 150.0, None, uncertainty_Hz=50.0,
                              band_Hz=(100.0, 200.0)),
                    Mechanism("bending mode via collar tilt", True, 160.0, 5.0)]
        return [Mechanism("bending mode via collar tilt", True, 160.0, 5.0)]

    maps = tuple(SsvMap("rig", FIELDS, (np.array(LOADS), np.array(FLOWS)), _records(f))
                 for f in (resonance, rattling))
    return SsvStageData(cases=("axial load", "axial clearance"), case_keys=("load", "clearance"),
                        loads_kN=LOADS, flows_l_min=FLOWS, maps=maps, failures=(),
                        cpu_seconds=1.0)


def test_the_stage_is_declared_with_its_settings():
    assert "ssv" in STAGES and STAGE_SETTINGS["ssv"] == ("nonsmooth", "limit_cycles", "ssv")
    assert QUICK_SETTINGS["ssv"]["load_kN"] == [0.0, 10.0]
    from thrustdyn.case import load_case

    assert rig_settings(load_case("decamillo-rig"), quick=True).ssv.flow_l_min == [166.6, 1500.0]


def test_findings_follow_the_shared_contract_and_name_the_planted_lines():
    found = _data().findings()
    assert all(set(f) == {"case", "line_Hz", "mechanism", "amplitude_um", "where", "text"}
               for f in found)
    by = {(f["case"], f["mechanism"]): f for f in found if f["line_Hz"] is not None}
    assert set(by) == {("load", "axial resonance"), ("clearance", "dead-band rattling"),
                       ("clearance", "bending mode via collar tilt")}
    none = {(f["case"], f["mechanism"]): f for f in found if f["line_Hz"] is None}
    assert set(none) == {(c, m) for c in ("load", "clearance")
                         for m in ("limit cycle", "sub-harmonic response")}
    assert "absent at 4 of 4 points" in none[("load", "limit cycle")]["text"]
    res = by[("load", "axial resonance")]
    assert res["line_Hz"] == pytest.approx(210.0) and res["amplitude_um"] == pytest.approx(12.0)
    assert "4 of 4 points" in res["where"]
    rattle = by[("clearance", "dead-band rattling")]
    assert rattle["amplitude_um"] is None and "100-200 Hz" in rattle["text"]
    assert "1 of 4 points" in rattle["where"]


def test_dominant_is_the_rattling_over_the_forced_bending_line():
    ds = _data().maps[1].to_dataset()
    names = list(ds["mechanism"].values)
    assert names[int(ds["dominant"].values[0, 0])] == "dead-band rattling"
    assert names[int(ds["dominant"].values[1, 1])] == "bending mode via collar tilt"
    assert ds["line_frequency"].attrs["units"] == "Hz"
    assert ds[FIELDS[1]].attrs["units"] == "l/min"


def test_the_sections_reference_every_figure():
    data = _data()
    names = []
    for name, fig in STAGE_FIGURES["ssv"](data):
        names.append(name)
        plt.close(fig)
    assert len(names) == 6
    figures = {n: f"ssv/{n}" for n in names}
    sections = STAGE_SECTIONS["ssv"](data, figures)
    referenced = [f for s in sections for f in s["figures"]]
    assert sorted(referenced) == sorted(figures.values())
    assert [d.name for d in data.datasets()] == ["ssv_load.nc", "ssv_clearance.nc"]
    assert data.summary()["dominant_points"]["axial load"] == {
        "case's own": {"axial resonance": 4}}


def test_each_arrangement_panel_has_its_own_findings_and_figure_panel():
    """A map over both arrangements: a pad instability planted in the directed panel only is
    found there, and the flooded panel says it has no limit cycle; the figures draw one
    axes per arrangement."""
    from thrustdyn.studies.rig.stages.ssv import PANEL

    records = []
    for arrangement in ("directed", "flooded-housing"):
        for rec in _records(lambda load, flow: (
                [Mechanism("pad instability", True, 185.0, None)]
                if arrangement == "directed" and flow == 1500.0 else [])):
            rec["inputs"] = {PANEL: arrangement, **rec["inputs"]}
            records.append(rec)
    m = SsvMap("rig", FIELDS, (np.array(LOADS), np.array(FLOWS)), records, panel_field=PANEL,
               panel_values=("directed", "flooded-housing"))
    data = SsvStageData(cases=("axial clearance",), case_keys=("clearance",), loads_kN=LOADS,
                        flows_l_min=FLOWS, maps=(m,), failures=(), cpu_seconds=1.0)
    texts = [f["text"] for f in data.findings()]
    assert any(t.startswith("axial clearance: pad instability at 185.0 Hz")
               and "over directed supply, load 0-10 kN × flow 1500 l/min" in t
               and "2 of 4 points" in t for t in texts)
    assert not any("pad instability" in t and "flooded housing" in t for t in texts)
    assert any(t.startswith("axial clearance, flooded housing: no limit cycle") for t in texts)
    ds = m.to_dataset()
    assert ds["dominant"].dims == (PANEL,) + FIELDS and ds.attrs["panels"] == PANEL
    assert data.summary()["dominant_points"]["axial clearance"]["flooded-housing"] == {"none": 4}
    for name, fig in STAGE_FIGURES["ssv"](data):
        assert len([ax for ax in fig.axes if ax.get_label() != "<colorbar>"]) == 2, name
        plt.close(fig)


def _nonsmooth_ds():
    """A nonsmooth.nc on 1 case × 2 arrangements × 2 flows × 3 loads with each regime."""
    import xarray as xr

    from thrustdyn.studies.rig.stages.nonsmooth import REGIMES

    shape = (1, 2, 2, 3)
    regime = np.full(shape, REGIMES.index("period-1"))
    pd, ns, f2 = (np.full(shape, np.nan) for _ in range(3))
    regime[0, 0, 0, 1] = REGIMES.index("period-doubling")
    pd[0, 0, 0, 1] = 210.0
    regime[0, 0, 1, 2] = REGIMES.index("neimark-sacker")
    ns[0, 0, 1, 2], f2[0, 0, 1, 2] = 250.0, 97.0
    regime[0, 1, 1, 0] = REGIMES.index("no curves")
    grid = ("case", "arrangement", "flow", "load")
    return xr.Dataset(
        {"regime": (grid, regime), "period_doubling_frequency": (grid, pd),
         "neimark_sacker_frequency": (grid, ns), "second_frequency": (grid, f2)},
        coords={"case": ["axial clearance"], "arrangement": ["directed", "flooded-housing"],
                "flow": [600.0, 1500.0], "load": [0.5, 5.0, 10.0],
                "frequency": np.linspace(60.0, 270.0, 5)},
        attrs={"excitation_N": 700.0})


def test_the_nonsmooth_window_is_merged_where_its_grid_holds_the_point():
    from thrustdyn.studies.rig.stages.ssv import nonsmooth_window

    ds = _nonsmooth_ds()
    pd = nonsmooth_window(ds, "axial clearance", "directed", 600.0, 5.0)
    assert pd.present and pd.frequency_Hz == pytest.approx(105.0)
    assert pd.details["kind"] == "period-doubling" and pd.details["forcing_Hz"] == 210.0
    ns = nonsmooth_window(ds, "axial clearance", "directed", 1500.0, 10.0)
    assert ns.present and ns.frequency_Hz == pytest.approx(97.0)
    assert ns.details["kind"] == "neimark-sacker"
    one = nonsmooth_window(ds, "axial clearance", "flooded-housing", 600.0, 0.5)
    assert not one.present and "period-1" in one.reason and "nonsmooth stage" in one.reason
    # not held by the grid (a load, a flow, a case) or without curves there: not merged
    assert nonsmooth_window(ds, "axial clearance", "directed", 600.0, 0.0) is None
    assert nonsmooth_window(ds, "axial clearance", "directed", 270.0, 5.0) is None
    assert nonsmooth_window(ds, "axial load", "directed", 600.0, 5.0) is None
    assert nonsmooth_window(ds, "axial clearance", "flooded-housing", 1500.0, 0.5) is None


def _limit_cycles():
    import xarray as xr

    cases = ["axial clearance: bearing-2", "axial clearance: bearing-3"]
    zeta = np.full((2, 2, 3), 0.05)
    zeta[0, 0, :2] = -0.01  # unstable below the Hopf point at 1.5 kN, at 1500 l/min
    zeta[1, 1, :] = -0.02  # unstable without a Hopf point along the load, at 1600 l/min
    ds = xr.Dataset({"damping_ratio": (("case", "flow", "load"), zeta)},
                    coords={"case": cases, "flow": [1500.0, 1600.0], "load": [0.0, 1.0, 2.0]})
    summary = {"hopf": [{
        "case": cases[0], "flow_l_min": 1500.0, "load_kN": 1.5, "frequency_Hz": 230.0,
        "criticality": "subcritical", "max_stable_amplitude_um": 3.0,
        "hysteresis_kN": [1.5, 1.8],
        "branch_load_kN": [1.5, 1.8, 1.0, 0.0], "branch_amplitude_um": [0.0, 1.0, 2.0, 3.0],
        "branch_frequency_Hz": [230.0, 228.0, 226.0, 220.0],
        "branch_stable": [False, True, True, True]}],
        "located_crossings": [{"case": cases[1], "load_kN": 1.0, "flow_l_min": 1650.0,
                               "tolerance_l_min": 0.5, "frequency_Hz": 200.0,
                               "stabilising": True}]}
    return summary, ds


def test_the_stage_limit_cycle_is_read_off_its_branch_at_the_point():
    from thrustdyn.studies.rig.stages.ssv import stage_limit_cycle

    summary, ds = _limit_cycles()
    labels = ["axial clearance: bearing-2"]
    at = stage_limit_cycle(summary, ds, labels, 1500.0, 0.5)
    assert at.present and at.details["stable"]
    assert at.amplitude_um == pytest.approx(2.5) and at.frequency_Hz == pytest.approx(223.0)
    assert at.hysteresis == (1.5, 1.8) and at.hysteresis_parameter == "load_kN"
    # inside the hysteresis interval the stable cycle is preferred to the unstable one
    hyst = stage_limit_cycle(summary, ds, labels, 1500.0, 1.6)
    assert hyst.present and hyst.details["stable"] and hyst.amplitude_um > 1.0
    assert not stage_limit_cycle(summary, ds, labels, 1500.0, 1.9).present
    stable = stage_limit_cycle(summary, ds, labels, 1600.0, 1.0)
    assert not stable.present and "stable at every load" in stable.reason
    # unstable with no Hopf point along the load: not located (never absent), with the
    # change of stability the stage located along the flow at that load
    lost = stage_limit_cycle(summary, ds, ["axial clearance: bearing-3"], 1600.0, 1.0)
    assert not lost.present and lost.reason.startswith("not located")
    assert "no Hopf point" in lost.reason and "stable at 1650 ± 0.5 l/min" in lost.reason
    assert lost.details["flow_crossings"][0]["flow_l_min"] == 1650.0
    between = stage_limit_cycle(summary, ds, ["axial clearance: bearing-3"], 1600.0, 0.5)
    assert between.reason.startswith("not located") and "1650" not in between.reason
    assert stage_limit_cycle(summary, ds, labels, 1700.0, 1.0) is None  # flow off the grid
    assert stage_limit_cycle(summary, ds, labels, 1500.0, 5.0) is None  # beyond its loads
    assert stage_limit_cycle(summary, ds, ["axial load: bearing-1"], 1500.0, 1.0) is None


def test_the_section_quotes_the_stage_options():
    from dataclasses import replace

    from thrustdyn.studies.ssv.point import SsvOptions

    data = replace(_data(), options=SsvOptions(probe_radius_m=0.123, lateral_force_N=321.0),
                   merged={"axial load": {"nonsmooth": 3, "limit_cycles": 1}})
    text = STAGE_SECTIONS["ssv"](data, {})[0]["text"]
    assert "r = 0.123 m" in text and "321 N of lateral" in text
    assert "axial load: 3 sub-harmonic verdicts (nonsmooth), 1 limit cycles" in text
    assert data.summary()["probe_radius_m"] == 0.123
