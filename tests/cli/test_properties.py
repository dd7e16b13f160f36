"""Property-based checks of the input boundary (issue 12, item 7): random and edge values for
the command line and every case field give either a valid result or one InputError line
naming the field, never a traceback or a silent NaN. Examples are few and solves tiny (an
isothermal pad on a coarse grid) so that the suite stays in the default run's budget."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from thrustdyn.case import load_case, parse_case
from thrustdyn.cli.common import case_with_options, parse_float_list
from thrustdyn.cli.main import app
from thrustdyn.errors import InputError

runner = CliRunner()
FEW = settings(max_examples=12, deadline=None,
               suppress_health_check=[HealthCheck.function_scoped_fixture])
EDGE_FLOATS = st.one_of(
    st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e300, math.inf, -math.inf, math.nan]),
    st.floats(allow_nan=True, allow_infinity=True, width=64))
ANY_VALUE = st.one_of(EDGE_FLOATS, st.integers(-10**6, 10**6), st.text(max_size=5),
                      st.none(), st.booleans(), st.lists(st.integers(), max_size=2))


def _case_leaves(data, prefix=""):
    """Dotted paths of every scalar field of a case table (lists by index)."""
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _case_leaves(value, f"{prefix}{key}.")
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield from _case_leaves(value, f"{prefix}{i}.")
    else:
        yield prefix[:-1]


BASE = load_case("decamillo-rig").model_dump(exclude_none=True)
LEAVES = sorted(_case_leaves(BASE))


def _set(data, dotted, value):
    import copy

    data = copy.deepcopy(data)
    *parents, leaf = dotted.split(".")
    node = data
    for part in parents:
        node = node[int(part)] if isinstance(node, list) else node[part]
    if isinstance(node, list):
        node[int(leaf)] = value
    else:
        node[leaf] = value
    return data


@FEW
@given(field=st.sampled_from(LEAVES), value=ANY_VALUE)
def test_every_case_field_is_accepted_or_refused_by_name(field, value):
    try:
        case = parse_case(_set(BASE, field, value), "case")
    except InputError as error:
        assert "\n" not in str(error)
        assert str(error).startswith("case: ")
        top = field.split(".")[0]
        assert top in error.field or error.field.startswith("case: ")
        return
    # accepted: what was stored is finite wherever the case holds numbers
    dumped = json.dumps(case.model_dump(mode="json"), allow_nan=True)
    assert "NaN" not in dumped or "studies" in field or "pad_solver" in field


@FEW
@given(option=st.sampled_from([
    ("--amplitude-N", "excitation.amplitude_N"), ("--load-kN", "operating.static_load_kN"),
    ("--harmonics", "excitation.harmonics"), ("--f-min-Hz", "excitation.frequency_min_Hz"),
    ("--f-max-Hz", "excitation.frequency_max_Hz")]), value=EDGE_FLOATS)
def test_command_line_values_meet_the_case_file_validation(option, value):
    name, dotted = option
    case = load_case("decamillo-rig")
    try:
        changed = case_with_options(case, {name: (dotted, value)})
    except InputError as error:
        assert error.field.startswith(name) or "frequency_max_Hz" in error.field
        return
    section, leaf = dotted.split(".")
    stored = getattr(getattr(changed, section), leaf)
    assert math.isfinite(stored) and stored == value


@FEW
@given(text=st.text(alphabet="0123456789.,-e nai", max_size=12))
def test_comma_lists_parse_or_name_the_field(text):
    try:
        values = parse_float_list("clearance_um", text)
    except InputError as error:
        assert error.field == "clearance_um"
        return
    assert len(values) >= 1


@settings(max_examples=6, deadline=None)
@given(load_kN=st.one_of(st.sampled_from([0.0, -1.0, math.nan, math.inf, 1e9]),
                         st.floats(0.5, 40.0)),
       inlet_temperature_C=st.one_of(st.sampled_from([-273.15, -300.0, math.nan]), st.floats(-30, 150)),
       speed_rpm=st.one_of(st.sampled_from([0.0, -5.0]), st.floats(2000, 20000)))
def test_pad_gives_a_result_or_one_error_line(load_kN, inlet_temperature_C, speed_rpm):
    res = runner.invoke(app, ["pad", "--load-kN", repr(load_kN), "--inlet-C", repr(inlet_temperature_C),
                              "--speed-rpm", repr(speed_rpm), "--isothermal", "--n-r", "5",
                              "--n-theta", "7", "--json"])
    assert "Traceback" not in res.output
    if res.exit_code == 0:
        data = json.loads(res.stdout)
        for key in ("film_pivot_um", "h_min_um", "p_max_MPa", "power_loss_side_kW"):
            assert math.isfinite(data[key]) and data[key] > 0, (key, data[key])
        assert isinstance(data["warnings"], list)
    else:
        assert res.exit_code == 2, res.output
        errors = [line for line in res.stderr.splitlines() if line.startswith("error:")]
        assert len(errors) == 1, res.output
