"""Design-check warnings grouped one line per kind (studies.warning_groups), framed by what
they are (pad.design_checks.finding_kind) on the checks' own sentences."""

from types import SimpleNamespace

from thrustdyn.lubricant import Lubricant
from thrustdyn.pad.design_checks import DesignLimits, design_checks, finding_kind, operating_checks
from thrustdyn.studies.warning_groups import group_warnings
from thrustdyn.units import celsius_to_kelvin, um_to_m

RE = ("decamillo-rig at {load} kN, 14000 rpm, 55 °C, clearance 260/260 µm: bearing bearing-1: "
      "direct side Re_max = {re} exceeds the turbulence onset 1000: the laminar film model is "
      "outside its regime there (try the turbulent option)")


def test_repeated_lines_of_one_kind_are_one_line_with_each_numbers_range_and_count():
    loads, reynolds = (0, 2, 5, 2, 0), (2400, 2333, 2467, 2333, 2400)
    items = [(stage, RE.format(load=load, re=re)) for stage, load, re in zip(
        ("bearing_curves", "bearing_curves", "chain", "coupled", "coupled"), loads, reynolds)]
    items.append(("flow", "supply below demand"))
    groups = group_warnings(items)
    assert len(groups) == 2
    first = groups[0]
    assert first.count == 5 and first.sources == ("bearing_curves", "chain", "coupled")
    assert first.text == RE.format(load="0–5", re="2333–2467")  # min–max of each number
    assert "bearing-1" in first.text and "260/260" in first.text  # names and equal values kept
    assert first.kind == "validity"
    assert first.line() == f"5 × {first.text} (bearing_curves, chain, coupled)"
    assert groups[1].line("") == "supply below demand" and groups[1].kind == "other"


def test_each_design_check_sentence_is_framed_by_what_it_is():
    oil = Lubricant(name="VG32", nu1_cSt=32.0, nu2_cSt=5.4)
    lo_C, hi_C = oil.validity_range_C
    hot = operating_checks(oil, celsius_to_kelvin(lo_C - 10.0), celsius_to_kelvin(hi_C + 10.0),
                           um_to_m(1.0), DesignLimits(max_temperature_C=hi_C - 1.0))
    kinds = {}
    for line in hot:
        kinds.setdefault(finding_kind(line), []).append(line)
    assert sum("viscosity law" in line for line in kinds["validity"]) == 2  # cold and hot oil
    assert any("pad temperature limit" in line for line in kinds["limit"])
    assert any("minimum film" in line for line in kinds["limit"])
    solution = SimpleNamespace(
        temperature_K=[celsius_to_kelvin(50.0)], inlet_temperature_K=celsius_to_kelvin(50.0),
        T_max_K=celsius_to_kelvin(60.0), h_min_m=um_to_m(50.0), turbulent=False, Re_max=5000.0,
        supply_flow_m3_s=1e-5, inlet_fill_fraction=0.5, flow_demand_m3_s=2e-5,
        wetted_arc_rad=0.3, theta_rad=[0.0, 0.6], inlet_layer_m=None)
    found = design_checks(solution)
    assert [finding_kind(line) for line in found] == ["validity", "limit"]  # Re, starved


def test_warnings_differing_only_in_part_names_are_one_kind_when_asked():
    other = RE.replace("bearing bearing-1: direct", "bearing bearing-2: reverse")
    items = [("chain", RE.format(load=0, re=2400)), ("chain", other.format(load=0, re=2700)),
             ("chain", "oil temperature 20.0 °C is below the validity of the VG32 viscosity law"),
             ("chain", "oil temperature 150.0 °C is above the validity of the VG32 viscosity law")]
    assert len(group_warnings(items)) == 4  # as `thrustdyn study` groups: per bearing and side
    merged = group_warnings(items, merge_names=True)
    assert len(merged) == 3  # below and above the law's range stay apart (not names)
    assert merged[0].count == 2 and "bearing bearing-1/bearing-2: direct/reverse side Re_max = " \
        "2400–2700 exceeds" in merged[0].text
