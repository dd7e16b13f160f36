"""Types are strict in a study file (issue 24, defect 7): ``seed = true`` is no seed 1 and
``samples = "5"`` no 5 samples; an integer stays a valid float (``low = 50``)."""

import pytest
import tomllib

from thrustdyn.errors import InputError
from thrustdyn.studies.study_file import parse_study

STUDY = '''
case = "decamillo-rig"
outputs = ["natural_frequency_Hz"]
[monte_carlo]
samples = 3
seed = 7
[monte_carlo.inputs]
"operating.inlet_temperature_C" = { distribution = "uniform", low = 50, high = 60.0 }
[settings]
n_positions = 7
'''


def _with(path, value):
    data = tomllib.loads(STUDY)
    *tables, key = path
    node = data
    for t in tables:
        node = node[t]
    node[key] = value
    return data


@pytest.mark.parametrize("path", [
    ("monte_carlo", "seed"), ("monte_carlo", "samples"), ("settings", "n_positions"),
    ("settings", "near_bending_fraction"),
    ("monte_carlo", "inputs", "operating.inlet_temperature_C", "high"),
])
@pytest.mark.parametrize("value", [True, "5"])
def test_a_boolean_or_a_string_is_not_a_number(path, value):
    with pytest.raises(InputError) as info:
        parse_study(_with(path, value), "study.toml")
    message = str(info.value)
    assert len(message.splitlines()) == 1
    assert path[-1] in message and repr(value) in message, message


def test_an_integer_is_still_a_float():
    study = parse_study(tomllib.loads(STUDY), "study.toml")
    assert all(50.0 <= p["operating.inlet_temperature_C"] <= 60.0 for p in study.inputs)
