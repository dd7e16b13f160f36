"""Case.with_fields: the one override of a case by dotted field names (thrustdyn.case.fields)."""

import pytest

from thrustdyn.case import load_case
from thrustdyn.errors import InputError


@pytest.fixture(scope="module")
def rig():
    return load_case("decamillo-rig")


def test_operating_every_bearing_one_bearing_by_name_or_index(rig):
    case = rig.with_fields({"operating.inlet_temperature_C": 60.0,
                            "bearings.bearing-2.clearance_um": 600.0})
    assert case.operating.inlet_temperature_C == 60.0
    assert [b.clearance_um for b in case.bearings] == [260.0, 600.0]
    every = rig.with_fields({"bearings.clearance_um": 500.0})
    assert [b.clearance_um for b in every.bearings] == [500.0, 500.0]
    indexed = rig.with_fields({"bearings.0.clearance_um": 300, "rotor.collar_inset_mm": 280.0})
    assert [b.clearance_um for b in indexed.bearings] == [300.0, 260.0]
    assert isinstance(indexed.bearings[0].clearance_um, float)
    assert indexed.rotor.collar_inset_mm == 280.0
    assert [b.clearance_um for b in rig.bearings] == [260.0, 260.0]  # the case is not modified


def test_in_order_tables_and_free_tables(rig):
    """Changes apply in order (a table, then a field of its entries); a free table takes new
    keys; None clears an optional field; no change returns the case itself."""
    one = rig.with_fields({"bearings": [rig.bearings[1]], "bearings.clearance_um": 410.0,
                           "pad_solver.n_r": 9})
    assert [(b.name, b.clearance_um) for b in one.bearings] == [("bearing-2", 410.0)]
    assert one.pad_solver["n_r"] == 9
    starved = rig.with_fields({"bearings.flow_l_min": 1.5})
    assert starved.with_fields({"bearings.flow_l_min": None}).bearings[0].flow_l_min is None
    assert rig.with_fields({}) is rig


@pytest.mark.parametrize("field", ["operating.inlet_temp_C", "bearings.clarance_um",
                                   "bearings.bearing-9.clearance_um", "bearings.5.clearance_um",
                                   "nonsense"])
def test_unknown_field_is_an_input_error_naming_it(rig, field):
    with pytest.raises(InputError) as error:
        rig.with_fields({field: 1.0}, "overrides")
    assert error.value.value == field and error.value.field == "overrides"


@pytest.mark.parametrize("field, value, named", [
    ("operating.speed_rpm", -5.0, "operating.speed_rpm"),
    ("bearings.bearing-2.clearance_um", 0.0, "bearings.1.clearance_um"),
    ("operating.inlet_temperature_C", 400.0, "operating.inlet_temperature_C"),
    ("bearings.clearance_um", "wide", "bearings.clearance_um"),
    ("rotor.journal_calibration", "guess", "rotor.journal_calibration"),
])
def test_bad_value_is_an_input_error_naming_field_and_value(rig, field, value, named):
    with pytest.raises(InputError) as error:
        rig.with_fields({field: value}, "overrides")
    assert error.value.field == f"overrides: {named}" and error.value.value == value
