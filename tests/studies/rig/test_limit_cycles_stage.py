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
from thrustdyn.studies.rig.stages.limit_cycles import (  # noqa: E402
    HopfRecord, LimitCyclesData, LocatedCrossing,
)

KEYS = {"case", "line_Hz", "mechanism", "amplitude_um", "where", "text"}


def _data(with_hopf=True, located=True):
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
                           cpu_seconds=1.0,
                           located_crossings=(LocatedCrossing(
                               case=cases[1], load_kN=0.0, flow_l_min=1637.04,
                               tolerance_l_min=0.5, frequency_Hz=201.8, stabilising=True),)
                           if located else ())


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
    assert "subcritical" in str(sections[0]) and "1637 ± 0.5 l/min" in str(sections[0])
    assert ds["crossing_flow"].attrs["units"] == "l/min"
    assert float(ds["crossing_flow"][0]) == 1637.04
    assert data.summary()["located_crossings"][0]["flow_l_min"] == 1637.04
    unlocated = STAGE_SECTIONS["limit_cycles"](_data(located=False), figures)
    assert "between 1500 and 1700 l/min (not located)" in str(unlocated[0])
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
    assert "stability returns at 1637 ± 0.5 l/min at 0 kN" in by_case[
        "axial clearance: bearing-2"]["text"]
    text = {f["case"]: f for f in _data(located=False).findings()}["axial clearance: bearing-2"]
    assert "between 1500 and 1700 l/min at 0 kN (not located)" in text["text"]
    assert by_case["axial load: bearing-1"]["line_Hz"] is None


def test_quick_settings_are_small():
    quick = RigSettings.model_validate(QUICK_SETTINGS).limit_cycles
    full = RigSettings().limit_cycles
    assert len(quick.load_kN) * len(quick.flow_l_min) < len(full.load_kN) * len(full.flow_l_min)


def test_a_crossing_with_its_cycles_in_the_dataset_summary_findings_and_sections():
    """The nonlinear model's Hopf point at a located crossing: added variables on ``crossing``
    (the former ones unchanged), the branch padded with NaN on ``crossing_point``, a
    'limit cycle' finding and the section's words."""
    from dataclasses import replace

    base = _data()
    row = replace(base.located_crossings[0], hopf_flow_l_min=1637.1, hopf_frequency_Hz=201.8,
                  criticality="subcritical", first_lyapunov_coefficient=1.3e4,
                  max_stable_amplitude_um=2.5, hysteresis_l_min=(1637.1, 1645.0),
                  branch_flow_l_min=(1637.1, 1645.0, 1640.0),
                  branch_amplitude_um=(0.02, 1.0, 2.5), branch_frequency_Hz=(201.8, 201.0, 200.0),
                  branch_stable=(False, False, True), time_amplitude_error=1e-4,
                  time_period_error=1e-6)
    plain = LocatedCrossing(case="x", load_kN=1.0, flow_l_min=1640.0, tolerance_l_min=0.5,
                            frequency_Hz=200.0, stabilising=True)
    data = replace(base, located_crossings=(row, plain))
    ds = data.to_dataset()
    assert ds["crossing_flow"].values.tolist() == [1637.04, 1640.0]
    assert ds["crossing_criticality"].values.tolist() == ["subcritical", ""]
    assert ds["crossing_hysteresis_high"].values[0] == 1645.0
    assert np.isnan(ds["crossing_hysteresis_low"].values[1])
    assert ds["crossing_branch_amplitude"].dims == ("crossing", "crossing_point")
    assert ds["crossing_branch_amplitude"].values[0].tolist() == [0.02, 1.0, 2.5]
    assert np.all(np.isnan(ds["crossing_branch_amplitude"].values[1]))
    assert ds["crossing_branch_stable"].values[0].tolist() == [0.0, 0.0, 1.0]
    summary = data.summary()["located_crossings"]
    assert summary[0]["criticality"] == "subcritical" and summary[1]["criticality"] is None
    found = [f for f in data.findings() if f["where"].startswith("supply")]
    assert len(found) == 1 and found[0]["line_Hz"] == 201.8 and found[0]["amplitude_um"] == 2.5
    assert "hysteresis over 1637.1-1645 l/min" in found[0]["text"]
    assert "not resolved" not in found[0]["text"]
    doubtful = replace(data, located_crossings=(
        replace(row, node_first_lyapunov_coefficient=-999.0),))
    (text,) = [f["text"] for f in doubtful.findings() if f["where"].startswith("supply")]
    assert text.startswith("subcritical (not resolved by the film tables: ℓ₁ = 1.3e+04")
    names = []
    for name, fig in STAGE_FIGURES["limit_cycles"](data):
        names.append(name)
        plt.close(fig)
    assert names == ["limit_cycles_map.png", "limit_cycles_supply_branches.png",
                     "limit_cycles_branches.png"]
    figures = {n: f"limit_cycles/{n}" for n in names}
    sections = STAGE_SECTIONS["limit_cycles"](data, figures)
    assert sorted(f for s in sections for f in s["figures"]) == sorted(figures.values())
    text = str(sections[0])
    assert "subcritical Hopf point at 1637.1 l/min" in text
    assert "time integration within 1.0e-04" in text


def test_the_dataset_without_crossings_is_read_back(tmp_path):
    """No located crossing: the branch variables keep one NaN column (netCDF-3 cannot read a
    variable with a zero-width dimension back)."""
    from dataclasses import replace

    from thrustdyn.netcdf import load_dataset, save_dataset

    for data in (replace(_data(), located_crossings=()), _data()):
        save_dataset(data.to_dataset(), tmp_path / "limit_cycles.nc")
        ds = load_dataset(tmp_path / "limit_cycles.nc")
        assert ds["crossing_branch_amplitude"].shape == (len(data.located_crossings), 1)
