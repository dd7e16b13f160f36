"""The library's default inlet layer (issue 20): one inlet for every path that builds a
directed supply without naming a layer, and the equilibrium a cold-started load-driven pad
fed a uniform layer returns (the starved branch followed down in the load from the onset
of starvation, ``pad.solver``).
"""

import math

import numpy as np
import pytest

from thrustdyn.case import build_bearing, build_lubricant, build_pad_geometry
from thrustdyn.case.schema import BearingSpec
from thrustdyn.pad import DEFAULT_INLET_LAYER, OilSupply, solve_pad_load
from thrustdyn.units import l_min_to_m3_s, rpm_to_rad_s

OIL = build_lubricant("ISO VG32")
GEO2 = build_pad_geometry("decamillo-2")
RUN = dict(speed_rad_s=rpm_to_rad_s(14000.0), inlet_temperature_K=328.15)


def test_every_builder_takes_the_one_default_layer():
    assert DEFAULT_INLET_LAYER == "uniform-thickness"
    assert OilSupply(flow_m3_s=1e-3).inlet_layer == DEFAULT_INLET_LAYER
    spec = BearingSpec(name="bearing-2", parameter_set="decamillo-2", clearance_um=600.0,
                       flow_l_min=270.0)
    assert spec.inlet_layer == DEFAULT_INLET_LAYER
    bearing = build_bearing("decamillo-2", clearance_um=600.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, flow_l_min=270.0)
    assert bearing.side_supply("direct").inlet_layer == DEFAULT_INLET_LAYER
    assert bearing.side_supply("reverse").inlet_layer == DEFAULT_INLET_LAYER


def test_the_rig_case_states_the_default_layer():
    from thrustdyn.case import load_case
    from thrustdyn.parameter_sets import RIG_INLET_LAYER

    case = load_case("decamillo-rig")
    assert {b.name: b.inlet_layer for b in case.bearings} == dict(RIG_INLET_LAYER)
    assert set(RIG_INLET_LAYER.values()) == {DEFAULT_INLET_LAYER}


def test_cold_start_at_5_kN_is_on_the_branch_continued_from_heavier_loads():
    """Bearing #2, 270 l/min (135 a side), THD, 21 × 31: a direct cold solve at 5 kN per side
    used to land on a rolled equilibrium (pivot film 54.0 µm, roll 0.13 mrad). The cold start
    now returns the equilibrium on the branch; second method: the branch followed down from
    40 kN (cold) by warm-started load steps, as the side tables follow it."""
    bearing = build_bearing("decamillo-2", clearance_um=600.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, flow_l_min=270.0)
    supply = bearing.side_supply("direct")
    sol = None
    for load_kN in (40.0, 20.0, 10.0, 5.0):
        sol = solve_pad_load(GEO2, OIL, load_N=1e3 * load_kN / GEO2.n_pads, initial_guess=sol,
                             supply=supply, **RUN)
    followed = sol
    cold = solve_pad_load(GEO2, OIL, load_N=5e3 / GEO2.n_pads, supply=supply, **RUN)
    assert cold.inlet_fill_fraction < 1.0
    assert cold.film_pivot_m == pytest.approx(followed.film_pivot_m, rel=1e-6)
    assert cold.roll_rad == pytest.approx(followed.roll_rad, rel=1e-3, abs=1e-9)
    assert abs(cold.roll_rad) < 2e-5  # not the rolled equilibrium (1.3e-4 rad)


@pytest.mark.parametrize("load_kN", [6.0, 1000.0])
def test_cold_start_agrees_with_the_warm_branch_on_both_sides_of_the_onset(load_kN):
    """Below and far above the onset of starvation (1000 kN: flooded, fill 1) the cold start
    gives the state a warm start from a neighbouring load gives (isothermal, coarse grid).
    (The supply-continued cold start of an earlier rule ended 3.5e-4 below the branch at
    0.5 kN: ``test_cold_start_is_the_branch_walked_down_from_a_flooded_load``.)"""
    from thrustdyn.pad import PadSolverOptions

    options = PadSolverOptions(thermal=False, n_r=11, n_theta=15)
    supply = OilSupply(flow_m3_s=l_min_to_m3_s(135.0), per="side")
    cold = solve_pad_load(GEO2, OIL, load_N=1e3 * load_kN / GEO2.n_pads, supply=supply,
                          options=options, **RUN)
    near = solve_pad_load(GEO2, OIL, load_N=1.2e3 * load_kN / GEO2.n_pads, supply=supply,
                          options=options, **RUN)
    warm = solve_pad_load(GEO2, OIL, load_N=1e3 * load_kN / GEO2.n_pads, supply=supply,
                          options=options, initial_guess=near, **RUN)
    assert cold.film_pivot_m == pytest.approx(warm.film_pivot_m, rel=1e-6)
    assert np.sign(cold.inlet_fill_fraction - 1.0) == np.sign(warm.inlet_fill_fraction - 1.0)


@pytest.mark.parametrize("geometry_name, flow_l_min, per, load_kN", [
    ("decamillo-2", 135.0, "side", 6.0),
    ("decamillo-2", 135.0, "side", 0.5),
    ("decamillo-1", 47.5, "pad", 3.0),
])
def test_cold_start_is_the_branch_walked_down_from_a_flooded_load(geometry_name, flow_l_min,
                                                                   per, load_kN):
    """Second method: the branch followed down in the load from a flooded pad at 2000 kN or
    more, by warm-started steps ×0.8 (as the side tables follow it), against the cold
    start (the flooded pad at its estimated onset and warm steps ×0.5). A supply continuation
    at the fixed load ended elsewhere at these points (isothermal, 11 × 15: bearing #2 56.87
    against 57.26 µm at 6 kN, 57.506 against 57.526 µm at 0.5 kN; bearing #1 154.5 µm, roll
    0.30 mrad, against 158.8 µm at 3 kN)."""
    from thrustdyn.pad import PadSolverOptions

    geometry = build_pad_geometry(geometry_name)
    options = PadSolverOptions(thermal=False, n_r=11, n_theta=15)
    supply = OilSupply(flow_m3_s=l_min_to_m3_s(flow_l_min), per=per)
    walked, steps = None, math.ceil(math.log(2000.0 / load_kN) / math.log(1.25))
    for k in range(steps, -1, -1):
        walked = solve_pad_load(geometry, OIL, load_N=1e3 * load_kN * 1.25**k / geometry.n_pads,
                                supply=supply, options=options, initial_guess=walked, **RUN)
        if k == steps:
            assert walked.inlet_fill_fraction == 1.0  # the walk starts on the flooded pad
    cold = solve_pad_load(geometry, OIL, load_N=1e3 * load_kN / geometry.n_pads, supply=supply,
                          options=options, **RUN)
    assert walked.inlet_fill_fraction < 1.0
    assert cold.film_pivot_m == pytest.approx(walked.film_pivot_m, rel=1e-6)
    assert cold.roll_rad == pytest.approx(walked.roll_rad, rel=1e-3, abs=1e-9)


@pytest.mark.parametrize("geometry_name, load_N, fraction", [
    ("decamillo-1", 1667.0, 0.8),
    ("decamillo-2", 800.0, 0.65),
])
def test_cold_start_near_the_onset_is_the_branch_walked_down(monkeypatch, geometry_name, load_N,
                                                             fraction):
    """Near the onset (flooded demand at most NEAR_ONSET_DEMAND_RATIO × the supply) the cold
    start continues the flooded pad in the supply at its load: two coupled solves (the
    flooded pad, one step to the supply), and the equilibrium of the second method, the
    branch walked down in the load from a flooded pad at 64× the load by warm steps ×0.8
    (isothermal, 11 × 15)."""
    from thrustdyn.pad import PadSolverOptions, solver

    geometry = build_pad_geometry(geometry_name)
    options = PadSolverOptions(thermal=False, n_r=11, n_theta=15)
    flooded = solve_pad_load(geometry, OIL, load_N=load_N, options=options, **RUN)
    supply = OilSupply(flow_m3_s=fraction * flooded.flow_m3_s)
    calls = []
    original = solver._solve_coupled
    monkeypatch.setattr(solver, "_solve_coupled", lambda *a, **k: calls.append(1) or original(*a, **k))
    cold = solve_pad_load(geometry, OIL, load_N=load_N, supply=supply, options=options, **RUN)
    assert len(calls) == 2
    monkeypatch.setattr(solver, "_solve_coupled", original)
    walked, steps = None, math.ceil(math.log(64.0) / math.log(1.25))
    for k in range(steps, -1, -1):
        walked = solve_pad_load(geometry, OIL, load_N=load_N * 1.25**k, supply=supply,
                                options=options, initial_guess=walked, **RUN)
        if k == steps:
            assert walked.inlet_fill_fraction == 1.0
    assert 0.0 < cold.inlet_fill_fraction < 1.0
    assert cold.film_pivot_m == pytest.approx(walked.film_pivot_m, rel=1e-6)
    assert cold.roll_rad == pytest.approx(walked.roll_rad, rel=1e-4, abs=1e-9)
    assert cold.inlet_fill_fraction == pytest.approx(walked.inlet_fill_fraction, rel=1e-6)
