"""The oil supply of a case: [[bearings]] flow_l_min, case_with_flow and the flow study's case."""

import math

import pytest

from thrustdyn.case import case_bearings, case_with_flow, load_case, parse_case
from thrustdyn.errors import InputError
from thrustdyn.studies.waterfall_case import case_at, get_sweep, sweep_case
from thrustdyn.units import l_min_to_m3_s


def test_flooded_by_default_and_flow_from_the_case_file():
    case = load_case("decamillo-rig")
    assert all(b.oil_supply is None for b in case_bearings(case).values())
    data = case.model_dump()
    data["bearings"][0]["flow_l_min"] = 270.0
    fed = case_bearings(parse_case(data, "fed"))
    supply = fed["bearing-1"].oil_supply
    assert supply.per == "side" and supply.flow_m3_s == pytest.approx(l_min_to_m3_s(135.0), rel=1e-15)
    assert fed["bearing-2"].oil_supply is None


@pytest.mark.parametrize("flow", [-1.0, math.inf, math.nan])
def test_bad_flow_is_an_input_error(flow):
    with pytest.raises(InputError) as info:
        case_with_flow(load_case("decamillo-rig"), flow)
    assert "flow_l_min" in info.value.field


def test_flow_study_sets_every_bearing_at_the_load_study_point():
    study = get_sweep("flow")
    case = sweep_case(load_case("decamillo-rig"), study)
    assert [b.clearance_um for b in case.bearings] == [260.0, 260.0]
    varied = case_at(case, study.parameter, 800.0)
    assert [b.flow_l_min for b in varied.bearings] == [800.0, 800.0]
    assert not study.source.startswith("reference paper")


def test_stated_split_from_the_case_file_and_the_cli_helper():
    case = load_case("decamillo-rig")
    data = case.model_dump()
    data["bearings"][0].update(flow_l_min=1000.0, flow_split_direct=0.7)
    b1 = case_bearings(parse_case(data, "split"))["bearing-1"]
    assert b1.side_supply("direct").flow_m3_s == pytest.approx(l_min_to_m3_s(700.0), rel=1e-15)
    assert b1.side_supply("reverse").flow_m3_s == pytest.approx(l_min_to_m3_s(300.0), rel=1e-15)
    equal = case_bearings(case_with_flow(case, 1000.0))["bearing-1"]
    assert equal.reverse_oil_supply is None  # default 0.5: today's equal split
    assert equal == case_bearings(case_with_flow(case, 1000.0, 0.5))["bearing-1"]
    split = case_bearings(case_with_flow(case, 1000.0, 0.25))["bearing-2"]
    assert split.side_supply("reverse").flow_m3_s == pytest.approx(l_min_to_m3_s(750.0), rel=1e-15)


@pytest.mark.parametrize("split", [0.0, 1.0, 1.2, math.nan])
def test_bad_split_is_an_input_error_naming_the_field(split):
    with pytest.raises(InputError) as info:
        case_with_flow(load_case("decamillo-rig"), 1000.0, split)
    assert "flow_split_direct" in info.value.field


def test_a_split_without_a_supply_is_refused_where_it_is_given():
    """flow_split_direct (other than the equal split) in a [[bearings]] entry without
    flow_l_min has no effect: an error naming the entry's field; a flooded case's data (the
    default split) still reads back; the CLI helper refuses any split without a supply,
    naming the option (issue 24, defect 8)."""
    rig = load_case("decamillo-rig")
    data = rig.model_dump()
    assert parse_case(data, "round trip") == rig
    data["bearings"][1]["flow_split_direct"] = 0.4
    with pytest.raises(InputError) as info:
        parse_case(data, "my.toml")
    assert info.value.field == "my.toml: bearings.1.flow_split_direct"
    assert info.value.value == 0.4 and "flow_l_min" in info.value.reason
    fed = case_with_flow(rig, 1000.0, 0.3)
    with pytest.raises(InputError, match="flow_split_direct"):
        fed.with_fields({"bearings.flow_l_min": None})
    for split in (0.3, 0.5):
        with pytest.raises(InputError) as option:
            case_with_flow(rig, None, split)
        assert option.value.field == "--flow-split-direct" and "--flow-l-min" in str(option.value)
    # on a case with a supply, the split alone splits that supply
    assert [b.flow_split_direct for b in case_with_flow(fed, None, 0.4).bearings] == [0.4, 0.4]
