"""Types are strict in a case file (issue 24, defect 7): a boolean or a quoted number is not a
number (TOML ``true`` is not 1, ``"30"`` is not 30), while an integer stays a valid float
(``mass_kg = 50`` is 50.0 kg)."""

from importlib import resources

import pytest
import tomllib

from thrustdyn.case import parse_case
from thrustdyn.errors import InputError

_RIG_TEXT = resources.files("thrustdyn.case").joinpath("builtin", "decamillo-rig.toml").read_text()
RIG = tomllib.loads(_RIG_TEXT)


def _with(table, key, value, index=None):
    data = tomllib.loads(_RIG_TEXT)
    node = data[table] if index is None else data[table][index]
    node[key] = value
    return data


@pytest.mark.parametrize("table, key, index", [
    ("rotor", "mass_kg", None),
    ("operating", "speed_rpm", None),
    ("operating", "static_load_kN", None),
    ("bearings", "clearance_um", 0),
    ("bearings", "flow_split_direct", 1),
    ("excitation", "amplitude_N", None),
    ("excitation", "harmonics", None),
])
@pytest.mark.parametrize("value", [True, False, "30", "7"])
def test_a_boolean_or_a_string_is_not_a_number(table, key, index, value):
    with pytest.raises(InputError) as info:
        parse_case(_with(table, key, value, index), "rig.toml")
    message = str(info.value)
    assert len(message.splitlines()) == 1
    dotted = f"{table}.{key}" if index is None else f"{table}.{index}.{key}"
    assert dotted in message and repr(value) in message, message


def test_an_integer_is_still_a_float():
    case = parse_case(_with("rotor", "mass_kg", 50), "rig.toml")
    assert case.rotor.mass_kg == 50.0 and isinstance(case.rotor.mass_kg, float)
    assert RIG["rotor"]["mass_kg"] != 50


@pytest.mark.parametrize("key, value", [("n_r", True), ("n_r", "9"), ("thermal", 1),
                                        ("carry_over", "0.8")])
def test_the_pad_solver_table_is_strict_too(key, value):
    data = tomllib.loads(_RIG_TEXT)
    data.setdefault("pad_solver", {})[key] = value
    with pytest.raises(InputError) as info:
        parse_case(data, "rig.toml")
    assert f"pad_solver.{key}" in str(info.value) and repr(value) in str(info.value)
    assert len(str(info.value).splitlines()) == 1
