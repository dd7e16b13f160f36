"""The case package's builders from parameter sets and user units, and the parameter sets as
read-only data."""

import math

import pytest

from thrustdyn.case import (
    build_bearing, build_lubricant, build_pad_geometry, load_case, pad_solver_options,
    parse_case, rig_chain_parameters,
)
from thrustdyn.errors import InputError
from thrustdyn.parameter_sets import BEARINGS, LUBRICANTS, RIG_CHAIN, RIG_ROTOR, TABLE4


def test_parameter_sets_are_read_only_data_with_a_source():
    for sets in (BEARINGS, LUBRICANTS):
        for values in sets.values():
            assert values["source"]
            with pytest.raises(TypeError):
                values["source"] = "edited"  # type: ignore[index]
    for values in (RIG_CHAIN, RIG_ROTOR):
        assert values["source"]
        with pytest.raises(TypeError):
            values["source"] = "edited"  # type: ignore[index]
    assert all(study.source.startswith("reference paper, Table 4") for study in TABLE4.values())


def test_build_bearing_converts_user_units_to_si():
    b = build_bearing("decamillo-1", reverse="decamillo-2", clearance_um=600, speed_rpm=14000,
                      inlet_temperature_C=55, lubricant="vg46")
    assert b.clearance_m == pytest.approx(600e-6, rel=1e-15)
    assert b.speed_rad_s == pytest.approx(14000 * 2 * math.pi / 60, rel=1e-15)
    assert b.inlet_temperature_K == pytest.approx(55 + 273.15, rel=1e-15)
    assert (b.direct.n_pads, b.reverse.n_pads) == (6, 8)  # paper Table 3
    assert b.direct.outer_radius_m == pytest.approx(0.1335) and b.lubricant.name == "ISO VG46"
    assert b.direct == build_pad_geometry("decamillo-1")
    assert b.lubricant == build_lubricant("ISO VG46")


@pytest.mark.parametrize("field, kw", [
    ("clearance_um", dict(clearance_um=0.0)), ("clearance_um", dict(clearance_um=math.nan)),
    ("speed_rpm", dict(speed_rpm=-1.0)), ("bearing", dict(bearing="decamillo-9")),
    ("lubricant", dict(lubricant="VG1000")),
])
def test_build_bearing_rejects_bad_input(field, kw):
    args = dict(bearing="decamillo-2", clearance_um=600.0, speed_rpm=14000.0,
                inlet_temperature_C=55.0)
    args.update(kw)
    with pytest.raises(InputError) as info:
        build_bearing(args.pop("bearing"), **args)
    assert info.value.field == field


def test_rig_chain_parameters_validate_overrides():
    p = rig_chain_parameters(support_stiffness_N_m=3e8, housing_1_mass_kg=None)
    assert p.support_stiffness_N_m == 3e8 and p.housing_1_mass_kg == RIG_CHAIN["housing_1_mass_kg"]
    assert p.pivot == {"kind": "rigid"} and not p.rigid_support
    with pytest.raises(InputError) as info:
        rig_chain_parameters("no-such-rig")
    assert info.value.field == "chain.preset"
    with pytest.raises(InputError) as info:
        rig_chain_parameters(housing_1_mass_kg=-1.0)
    assert info.value.field == "chain.housing_1_mass_kg"


def test_case_errors_name_the_field():
    data = load_case("decamillo-rig").model_dump()
    with pytest.raises(InputError) as info:
        parse_case({**data, "lubricant": "VG1000"}, "my.toml")
    assert info.value.field == "my.toml: lubricant"
    with pytest.raises(InputError) as info:
        parse_case({**data, "pad_solver": {"n_r": 2}}, "my.toml")
    assert info.value.field == "my.toml: pad_solver.n_r"
    bad = {**data, "operating": {**data["operating"], "speed_rpm": -5.0}}
    with pytest.raises(InputError) as info:
        parse_case(bad, "my.toml")
    assert info.value.field == "my.toml: operating.speed_rpm"
    case = load_case("decamillo-rig")
    assert pad_solver_options(case, isothermal=True).thermal is False


def test_duplicate_bearing_names_are_an_input_error():
    """Two [[bearings]] entries of one name were accepted and one was dropped from the bearing
    laws (bearings by name): the load case's axial mode went from 555.3 to 404.1 Hz."""
    data = load_case("decamillo-rig").model_dump()
    data["bearings"][1]["name"] = data["bearings"][0]["name"]
    with pytest.raises(InputError) as info:
        parse_case(data, "my.toml")
    assert info.value.field == "my.toml: bearings.1.name" and info.value.value == "bearing-1"
    assert "duplicate" in info.value.reason
    with pytest.raises(InputError, match="bearings.1.name"):
        load_case("decamillo-rig").with_fields({"bearings.1.name": "bearing-1"})
