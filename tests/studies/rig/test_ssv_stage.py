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
    by = {(f["case"], f["mechanism"]): f for f in found}
    assert set(by) == {("load", "axial resonance"), ("clearance", "dead-band rattling"),
                       ("clearance", "bending mode via collar tilt")}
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
    assert data.summary()["dominant_points"]["axial load"] == {"axial resonance": 4}
