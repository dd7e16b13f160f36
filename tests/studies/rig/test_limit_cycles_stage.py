"""The limit_cycles stage's parts (issue 22) on a hand-made result: the dataset carries its
coordinates and units, the figures are the ones the sections reference, and findings() follows
the stage contract: one per Hopf point, a 'pad instability' where the map is unstable without
a Hopf point, and line_Hz None where the map has no instability."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from thrustdyn.plots.rig_stages import STAGE_FIGURES  # noqa: E402
from thrustdyn.studies.rig.sections import STAGE_SECTIONS  # noqa: E402
from thrustdyn.studies.rig.settings import QUICK_SETTINGS, RigSettings  # noqa: E402
from thrustdyn.studies.rig.stages.limit_cycles import HopfRecord, LimitCyclesData  # noqa: E402

KEYS = {"case", "line_Hz", "mechanism", "amplitude_um", "where", "text"}


def _data(with_hopf=True):
    cases = ("axial load: bearing-1", "axial clearance: bearing-2", "shaft speed: bearing-1")
    flows, loads = (1500.0, 1700.0), (0.0, 2.0, 5.0)
    zeta = np.full((3, 2, 3), 0.2)
    zeta[1, 0] = [-0.1, -0.05, np.nan]      # unstable at 1500 l/min, no film at 5 kN
    zeta[2, 0] = [0.1, -0.02, -0.03]         # a Hopf point between 0 and 2 kN
    freq = np.full((3, 2, 3), 180.0)
    hopf = (HopfRecord(case=cases[2], flow_l_min=1500.0, load_kN=1.2, frequency_Hz=160.0,
                       criticality="subcritical", max_stable_amplitude_um=0.9,
                       hysteresis_kN=(1.1, 1.2), branch_load_kN=(1.2, 1.15, 1.1, 1.3),
                       branch_amplitude_um=(0.01, 0.4, 0.9, 1.5),
                       branch_frequency_Hz=(160.0, 160.2, 160.4, 161.0),
                       branch_stable=(False, False, True, True)),) if with_hopf else ()
    return LimitCyclesData(cases=cases, flows_l_min=flows, loads_kN=loads, frequency_Hz=freq,
                           damping_ratio=zeta, hopf=hopf,
                           flow_crossings=((cases[1], 0.0, 1500.0, 1700.0),),
                           failures=("axial clearance: bearing-2, 1500 l/min, 5 kN: no film",),
                           cpu_seconds=1.0)


def test_limit_cycles_parts_reference_each_other():
    data = _data()
    ds = data.to_dataset()
    assert ds["flow"].attrs["units"] == "l/min" and ds["load"].attrs["units"] == "kN"
    assert ds["hopf_max_stable_amplitude"].attrs["units"] == "um"
    assert data.summary()["hopf"][0]["hysteresis_kN"] == [1.1, 1.2]
    assert data.summary()["unstable_points"] == 4
    names = []
    for name, fig in STAGE_FIGURES["limit_cycles"](data):
        names.append(name)
        plt.close(fig)
    assert names == ["limit_cycles_map.png", "limit_cycles_branches.png"]
    figures = {n: f"limit_cycles/{n}" for n in names}
    sections = STAGE_SECTIONS["limit_cycles"](data, figures)
    referenced = [f for s in sections for f in s["figures"]]
    assert sorted(referenced) == sorted(figures.values())
    assert "subcritical" in str(sections[0]) and "1500 and 1700 l/min" in str(sections[0])
    # without a Hopf point: no branch figure, and the sections do not reference one
    names = [n for n, fig in STAGE_FIGURES["limit_cycles"](_data(False)) if not plt.close(fig)]
    assert names == ["limit_cycles_map.png"]


def test_findings_follow_the_stage_contract():
    found = _data().findings()
    assert all(set(f) == KEYS for f in found)
    by_case = {f["case"]: f for f in found}
    assert by_case["shaft speed: bearing-1"]["mechanism"] == "limit cycle"
    assert by_case["shaft speed: bearing-1"]["line_Hz"] == 160.0
    assert by_case["shaft speed: bearing-1"]["amplitude_um"] == 0.9
    assert by_case["axial clearance: bearing-2"]["mechanism"] == "pad instability"
    assert by_case["axial clearance: bearing-2"]["line_Hz"] == 180.0
    assert "between 1500 and 1700 l/min" in by_case["axial clearance: bearing-2"]["text"]
    assert by_case["axial load: bearing-1"]["line_Hz"] is None


def test_quick_settings_are_small():
    quick = RigSettings.model_validate(QUICK_SETTINGS).limit_cycles
    full = RigSettings().limit_cycles
    assert len(quick.load_kN) * len(quick.flows_l_min) < len(full.load_kN) * len(full.flows_l_min)
