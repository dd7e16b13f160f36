"""A study on shared side tables ([settings] table_temperatures) against the same study on
every point's own pad solves, and the first-order tilting stiffness against the tilted pad
solves on the rig's THD pads."""

from __future__ import annotations

import numpy as np
import pytest

from thrustdyn.bearing import collar_tilting_stiffness, compute_curves
from thrustdyn.bearing.node_tables import STATED_RTOL
from thrustdyn.case import case_bearings, load_case
from thrustdyn.studies.figures_of_merit import _first_order_tilting_stiffness
from thrustdyn.studies.results import run_study
from thrustdyn.studies.study_file import load_study

STUDY = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz", "damping_ratio", "static_min_film_um",
           "tilting_stiffness_Nm_rad"]
[fixed]
"pad_solver.thermal" = false
[monte_carlo]
samples = 4
seed = 7
[monte_carlo.inputs]
"bearings.bearing-1.clearance_um" = { distribution = "tolerance", plus_minus_percent = 10.0 }
"bearings.bearing-2.clearance_um" = { distribution = "tolerance", plus_minus_percent = 10.0 }
"operating.inlet_temperature_C" = { distribution = "tolerance", plus_minus = 5.0 }
[settings]
n_positions = 9
'''


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("shared-tables")
    cache = str(tmp / "cache")
    out = {}
    for tag, extra in (("solved", ""), ("shared", "table_temperatures = 4\n")):
        path = tmp / f"{tag}.toml"
        path.write_text(STUDY + extra)
        study = load_study(path)
        out[tag] = (study, run_study(study, tmp / tag, workers=1, cache_dir=cache))
    return out


def test_shared_tables_give_the_solved_outputs(runs):
    (solved_study, solved), (shared_study, shared) = runs["solved"], runs["shared"]
    assert solved_study.node_grids is None and len(shared_study.node_grids) == 2
    assert not set(solved_study.keys) & set(shared_study.keys)  # the grids are in the keys
    for name in ("natural_frequency_Hz", "damping_ratio", "static_min_film_um"):
        np.testing.assert_allclose(shared["dataset"][name].values,
                                   solved["dataset"][name].values, rtol=10 * STATED_RTOL)
    np.testing.assert_allclose(shared["dataset"]["tilting_stiffness_Nm_rad"].values,
                               solved["dataset"]["tilting_stiffness_Nm_rad"].values, rtol=2e-3)


def test_shared_tables_are_solved_before_the_points_and_counted(runs):
    (_, solved), (_, shared) = runs["solved"], runs["shared"]
    # the node tables' runs are tasks of the schedule too (no point in them)
    assert shared["schedule"]["workers"] and shared["tasks"] == solved["tasks"]
    n_run_tasks = sum(w["tasks"] for w in shared["schedule"]["workers"].values())
    assert n_run_tasks > shared["tasks"]
    assert sum(w["points"] for w in shared["schedule"]["workers"].values()) == 4


def test_table_temperatures_one_is_refused(tmp_path):
    path = tmp_path / "one.toml"
    path.write_text(STUDY + "table_temperatures = 1\n")
    from thrustdyn.errors import InputError

    with pytest.raises(InputError, match="table_temperatures"):
        load_study(path)


def test_first_order_tilting_stiffness_on_the_rig_thd_pads(tmp_path):
    """Within 1e-4 of the ±tilt pad solves (centred difference) on the rig's THD pads, at
    mid-float and off it."""
    for name, bearing in case_bearings(load_case("decamillo-rig")).items():
        curves = compute_curves(bearing, 21, workers=1, cache_dir=str(tmp_path))
        for fraction in (0.5, 0.4):
            x = fraction * bearing.clearance_m
            solved = collar_tilting_stiffness(bearing, x, curves=curves,
                                              cache_dir=str(tmp_path)).total_Nm_rad
            assert _first_order_tilting_stiffness(bearing, curves, x) == pytest.approx(
                solved, rel=1e-4), (name, fraction)
