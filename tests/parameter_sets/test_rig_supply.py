"""The rig's stated oil-supply arrangement (parameter_sets/rig_supply.py): the built-in cases
state it per bearing, and without a supply it changes nothing (the pads flooded at the inlet
temperature, the paper's model)."""

import pytest

from thrustdyn.case import case_bearings, case_with_flow, load_case
from thrustdyn.parameter_sets import RIG_INLET_LAYER, RIG_LUBRICATION
from thrustdyn.parameter_sets.rig_supply import __doc__ as RIG_SUPPLY_DOC


@pytest.mark.parametrize("name", ["decamillo-rig", "decamillo-rig-chain"])
def test_builtin_cases_state_the_rig_arrangement_per_bearing(name):
    case = load_case(name)
    assert {b.name: b.lubrication for b in case.bearings} == dict(RIG_LUBRICATION)
    assert {b.name: b.inlet_layer for b in case.bearings} == dict(RIG_INLET_LAYER)


def test_the_arrangement_quotes_the_paper_and_states_its_assumptions():
    assert "conventional flooded designs" in RIG_SUPPLY_DOC
    for label in ("R1", "R2", "R3", "R4", "R5", "R6"):
        assert f"{label}:" in RIG_SUPPLY_DOC


def test_without_a_supply_the_arrangement_changes_no_bearing():
    case = load_case("decamillo-rig")
    directed = case.with_fields({"bearings.lubrication": "directed"})
    stated, other = case_bearings(case), case_bearings(directed)
    assert stated == other
    assert all(b.oil_supply is None and b.reverse_oil_supply is None for b in stated.values())


def test_with_a_supply_the_rig_pads_are_in_a_flooded_housing():
    fed = case_bearings(case_with_flow(load_case("decamillo-rig"), 166.6))
    for bearing in fed.values():
        for side in ("direct", "reverse"):
            supply = bearing.side_supply(side)
            assert supply.lubrication == "flooded-housing" and supply.housing_heat_loss_W == 0.0


def test_the_directed_alternative_takes_the_stated_inlet_layer_and_a_housing_none():
    case = load_case("decamillo-rig")
    directed = case_bearings(case_with_flow(case, 270.0, None, "directed"))
    flooded = case_bearings(case_with_flow(case, 270.0))
    for name, bearing in directed.items():
        assert bearing.side_supply("direct").inlet_layer == RIG_INLET_LAYER[name]
    # in the stated flooded housings the layer is stated but never used: the housing's pads
    # are full (pad.supply; their curves do not depend on it, tests/bearing)
    assert all(b.side_supply("direct").lubrication == "flooded-housing" for b in flooded.values())
