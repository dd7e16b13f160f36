"""Property-based checks of the input boundary (issue 24, item 5): every flag of every command,
every case field and every study field, fed extreme floats (±0, subnormals, ±1e308, ±inf,
nan), huge integers, booleans, numeric strings and empty strings, gives a result, a warning
or a one-line error: never a traceback, never a numpy RuntimeWarning on the console.

The flags are enumerated from the typer application and the fields from the pydantic
schemas, so a new command, flag or field is fuzzed without editing this file. A command
runs on a cheap base (coarse isothermal pads, 5 collar positions, one worker, ``--json``);
a value that passes validation and then needs more than a small CPU budget is stopped there
(the work started, so validation accepted it). More examples under ``-m slow``.
"""

from __future__ import annotations

import math
import re
import signal
import sys
import typing
import warnings
from pathlib import Path

import pytest
import typer
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel
from typer.testing import CliRunner

import thrustdyn
from thrustdyn.case import load_case, parse_case
from thrustdyn.case import BEARING_KINDS
from thrustdyn.case.schema import Case
from thrustdyn.pad import PadSolverOptions
from thrustdyn.cli.common import parse_float_list
from thrustdyn.cli.main import app
from thrustdyn.errors import InputError
from thrustdyn.studies.study_file import StudyFile, parse_study

from support.cheap_commands import cheap_arguments, write_inputs

runner = CliRunner()
COMMANDS = typer.main.get_command(app).commands
"""Every command of the application, by name (a command added later is fuzzed too)."""

CPU_BUDGET_S = 0.4
"""CPU time an accepted value may use before the fuzz stops it (it passed validation)."""

BUDGET_REPEAT_S = 0.05
"""CPU time between further stops once the budget is used: a stop raised where Python ignores
it (a weakref callback, a ``__del__``) is raised again, so a command never runs unbounded."""

NUMBER_EDGES = [
    "0", "-0", "-0.0", "5e-324", "-5e-324", "2.2250738585072014e-308", "1e-300", "1e308",
    "-1e308", "1.7976931348623157e308", "inf", "-inf", "nan", "-nan", "9223372036854775807",
    "9223372036854775808", "-9223372036854775809", "1" + "0" * 400, "true", "false", "True",
    "", " ", "1e3", " 12 ", "0x10", "1_000", "+5", "-1", "1,2", ",", "nan,1",
]
"""Edge values as typed on a command line."""

VALUE = st.one_of(
    st.sampled_from(NUMBER_EDGES),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(2**70), max_value=2**70).map(str),
    st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
            max_size=8),
)
FEW = settings(max_examples=2, deadline=None, database=None,
               suppress_health_check=list(HealthCheck))
MANY = settings(max_examples=40, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))


class _OverBudget(BaseException):
    """Raised in the command once it used CPU_BUDGET_S (not an Exception: nothing catches it)."""


_FIRED = []


def _importing(frame) -> bool:
    """Whether the interrupted code runs inside an import (importlib's frames on the stack)."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


PACKAGE_DIR = str(Path(thrustdyn.__file__).parent)
"""Where the project's own code lives: the fuzz's stop is raised only in its frames."""

FIRINGS_BEFORE_ANYWHERE = 40
"""Firings (of BUDGET_REPEAT_S each) after which the stop is raised in any frame but an
import's: a command spending that long inside a library's own Python code is stopped there."""


def _in_project_code(frame) -> bool:
    """Whether the interrupted frame is the project's own code (not a library's, not a
    garbage-collector or weakref callback run on its behalf, where a raise is ignored or can
    leave the library's state half-changed: an xdist worker crashed once that way)."""
    return frame is not None and frame.f_code.co_filename.startswith(PACKAGE_DIR)


def _stop(signum, frame):
    _FIRED.append(True)
    if frame is not None and frame.f_code is _invoke_within_budget.__code__:
        return  # the command has returned (or was stopped): the timer is being cancelled
    if _importing(frame):
        # a stop inside an import (dask's, imported lazily by a command) would leave a half
        # module in sys.modules for every later command: stopped at the next firing instead
        return
    if not _in_project_code(frame) and len(_FIRED) < FIRINGS_BEFORE_ANYWHERE:
        return  # raised at a later firing, once the command is back in its own code
    raise _OverBudget()


def import_everything() -> None:
    """Import every thrustdyn module (and so matplotlib, xarray, scipy) before the fuzz: an
    import stopped half-way by the CPU budget would leave a broken module behind."""
    import importlib
    import pkgutil

    import matplotlib.pyplot  # noqa: F401

    import thrustdyn

    for info in pkgutil.walk_packages(thrustdyn.__path__, "thrustdyn."):
        importlib.import_module(info.name)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A small case, a one-point study on it, a private bearing cache and output folders."""
    import os

    import_everything()
    root = tmp_path_factory.mktemp("fuzz")
    inputs = write_inputs(root)
    previous = os.environ.get("THRUSTDYN_CACHE_DIR")
    os.environ["THRUSTDYN_CACHE_DIR"] = str(root / "cache")
    cwd = os.getcwd()
    (root / "cwd").mkdir()
    os.chdir(root / "cwd")  # a relative --out value (a fuzzed one) lands in the test folder
    try:
        yield inputs
    finally:
        os.chdir(cwd)
    if previous is None:
        os.environ.pop("THRUSTDYN_CACHE_DIR", None)
    else:
        os.environ["THRUSTDYN_CACHE_DIR"] = previous


def _bases(files) -> dict[str, list[str]]:
    """The cheap arguments of each command (a flag fuzzed replaces its base value)."""
    return cheap_arguments(files)


def _params():
    """(command, parameter) for every option and argument of every command."""
    for name, command in sorted(COMMANDS.items()):
        for param in command.params:
            if param.param_type_name == "option" and param.is_flag:
                continue  # flags are fuzzed as switches (test_every_switch_of_every_command)
            yield pytest.param(name, param.name, id=f"{name}:{param.opts[0] if param.opts else param.name}")


def _switches():
    for name, command in sorted(COMMANDS.items()):
        for param in command.params:
            if param.param_type_name == "option" and param.is_flag:
                for opt in [*param.opts, *param.secondary_opts]:
                    yield pytest.param(name, opt, id=f"{name}:{opt}")


def _with_value(base: list[str], command, param_name: str, value: str) -> list[str]:
    """base with the parameter set to value (its base value dropped)."""
    param = next(p for p in command.params if p.name == param_name)
    if param.param_type_name == "argument":
        args = [a for a in base if a not in _positional(base, command)]
        return [value, *args]
    args, skip = [], False
    for item in base:
        if skip:
            skip = False
            continue
        if item in param.opts:
            skip = True
            continue
        args.append(item)
    return [*args, param.opts[0], value]


def _positional(base, command) -> list[str]:
    """The base's positional arguments (those not following an option taking a value)."""
    takes_value = {opt for p in command.params if p.param_type_name == "option" and not p.is_flag
                   for opt in p.opts}
    found, after_option = [], False
    for item in base:
        if after_option:
            after_option = False
        elif item in takes_value:
            after_option = True
        elif not item.startswith("--"):
            found.append(item)
    return found


PYTHON_WARNING = re.compile(r"\.py:\d+: \w*Warning")


def _invoke_within_budget(argv: list[str]):
    """The CliRunner result of a command line, or None when it used CPU_BUDGET_S (it was
    stopped there, or a stop was raised where Python ignored it)."""
    _FIRED.clear()
    previous = signal.signal(signal.SIGPROF, _stop)
    signal.setitimer(signal.ITIMER_PROF, CPU_BUDGET_S, BUDGET_REPEAT_S)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always")  # every numpy warning printed, not once per place
            res = runner.invoke(app, argv)
    except _OverBudget:
        return None
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, previous)
        if "matplotlib.pyplot" in sys.modules:  # a command stopped at the budget mid-figure
            sys.modules["matplotlib.pyplot"].close("all")
    return None if _FIRED or isinstance(res.exception, _OverBudget) else res


def _invoke_and_judge(name: str, args: list[str]) -> str:
    """Run one command line and check its outcome; returns the kind of outcome."""
    argv = [name, *args] if "--json" in args or "--json" not in _option_names(name) \
        else [name, *args, "--json"]
    res = _invoke_within_budget(argv)
    if res is None:
        return "accepted (stopped at the CPU budget)"
    shown = f"{argv}\nexit {res.exit_code}\nstdout: {res.stdout[-2000:]}\nstderr: {res.stderr[-3000:]}"
    assert res.exception is None or isinstance(res.exception, SystemExit), \
        f"{shown}\nexception {res.exception!r}"
    assert "Traceback" not in res.output, shown
    assert not PYTHON_WARNING.search(res.stderr), shown
    assert res.exit_code in (0, 2, 3), shown
    errors = [line for line in res.stderr.splitlines() if line.startswith("error:")]
    if res.exit_code == 0:
        assert not errors, shown
        return "result"
    if "Usage:" in res.stderr:  # click's refusal of the option's type (or a missing value)
        assert "Error" in res.stderr, shown
        return "usage error"
    assert len(errors) == 1 if res.exit_code == 2 else len(errors) <= 1, shown
    return "error"


def _option_names(name: str) -> set[str]:
    return {opt for p in COMMANDS[name].params for opt in p.opts}


@FEW
@given(data=st.data())
@pytest.mark.parametrize("name, param_name", list(_params()))
def test_every_option_of_every_command(files, name, param_name, data):
    value = data.draw(VALUE, label="value")
    base = _bases(files).get(name, [])
    _invoke_and_judge(name, _with_value(base, COMMANDS[name], param_name, value))


@pytest.mark.slow
@MANY
@given(data=st.data())
@pytest.mark.parametrize("name, param_name", list(_params()))
def test_every_option_of_every_command_many(files, name, param_name, data):
    value = data.draw(VALUE, label="value")
    base = _bases(files).get(name, [])
    _invoke_and_judge(name, _with_value(base, COMMANDS[name], param_name, value))


@pytest.mark.parametrize("name, switch", list(_switches()))
def test_every_switch_of_every_command(files, name, switch):
    _invoke_and_judge(name, [*_bases(files).get(name, []), switch])


def test_the_fuzz_has_a_cheap_base_for_every_command(files):
    """A command added without a base here would be fuzzed on its defaults (maybe slow)."""
    assert set(COMMANDS) <= set(_bases(files)), set(COMMANDS) - set(_bases(files))


# -- case and study fields ------------------------------------------------------------------
FIELD_VALUE = st.one_of(
    st.sampled_from([0.0, -0.0, 5e-324, -5e-324, 1e-300, 1e308, -1e308, math.inf, -math.inf,
                     math.nan, 2**63, -(2**63) - 1, 10**400, True, False, "", " ", "1e3", "12",
                     "nan", None, [], {}]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.text(max_size=6), st.booleans(),
)


def _model_of(annotation):
    """The pydantic model class inside an annotation (Optional, list, dict), or None."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _model_of(arg)
        if found is not None:
            return found
    return None


def _schema_paths(model, example: dict, prefix: tuple = ()):
    """Dotted paths (as key tuples, list items by index 0) of every field of a pydantic model,
    nested models included, taken from the schema (not from an example's values)."""
    if isinstance(example, dict) and example.get("kind") in BEARING_KINDS:
        model = BEARING_KINDS[example["kind"]].entry  # a [[bearings]] entry: its kind's fields
    for field, info in model.model_fields.items():
        path = (*prefix, field)
        yield path
        sub = _model_of(info.annotation)
        value = example.get(field) if isinstance(example, dict) else None
        if sub is None:
            continue
        if isinstance(value, list):
            if value and isinstance(value[0], dict):
                yield from _schema_paths(sub, value[0], (*path, 0))
        elif isinstance(value, dict):
            yield from _schema_paths(sub, value, path)
        elif value is None:
            listed = "list" in str(info.annotation).lower()
            yield from _schema_paths(sub, {}, (*path, 0) if listed else path)


def _example_leaves(example, prefix: tuple):
    """Paths of every leaf of a free-form table (``[studies]``) as the example has it."""
    if isinstance(example, dict):
        for key, value in example.items():
            yield (*prefix, key)
            yield from _example_leaves(value, (*prefix, key))


def _set(data, path, value):
    import copy

    data = copy.deepcopy(data)
    node = data
    for part, after in zip(path[:-1], path[1:]):
        if isinstance(node, list):
            while len(node) <= part:
                node.append({})
            node = node[part]
        else:
            node = node.setdefault(part, [] if isinstance(after, int) else {})
        if not isinstance(node, (dict, list)):
            return None  # a scalar above the field: nothing to set
    if isinstance(node, list):
        node[path[-1]] = value
    else:
        node[path[-1]] = value
    return data


CASE_BASE = load_case("decamillo-rig").model_dump(exclude_none=True, mode="json")
CASE_PATHS = sorted(set(_schema_paths(Case, CASE_BASE))
                    | {("pad_solver", field) for field in PadSolverOptions.model_fields}
                    | set(_example_leaves(CASE_BASE.get("studies", {}), ("studies",))), key=str)
STUDY_BASE = {
    "case": "decamillo-rig", "outputs": ["natural_frequency_Hz"],
    "monte_carlo": {"samples": 2, "seed": 1, "inputs": {
        "operating.inlet_temperature_C": {"distribution": "uniform", "low": 50.0, "high": 60.0},
        "rotor.mass_kg": {"distribution": "normal", "std": 1.0},
        "bearings.bearing-1.clearance_um": {"distribution": "tolerance", "plus_minus": 5.0},
        "rotor.journal_calibration": {"distribution": "choice", "values": ["whirl-pair"]}}},
    "settings": {"n_positions": 5},
}
STUDY_GRID_BASE = {"case": "decamillo-rig", "outputs": ["natural_frequency_Hz"],
                   "grid": {"operating.static_load_kN": [1.0, 2.0]}}
STUDY_PATHS = sorted(
    {p for p in _schema_paths(StudyFile, STUDY_BASE)}
    | {("monte_carlo", "inputs", field, key) for field, spec in
       STUDY_BASE["monte_carlo"]["inputs"].items() for key in
       ("distribution", "mean", "std", "low", "high", "nominal", "plus_minus",
        "plus_minus_percent", "shape", "values")}
    | {("grid", "operating.static_load_kN"), ("grid", "operating.static_load_kN", 0),
       ("fixed", "operating.speed_rpm"), ("fixed", "rotor.mass_kg")}, key=str)


def test_the_schemas_give_every_field():
    """The enumeration reaches the nested tables (a regression guard of _schema_paths)."""
    assert ("operating", "inlet_temperature_C") in CASE_PATHS
    assert ("bearings", 0, "clearance_um") in CASE_PATHS
    assert ("excitation", "harmonics") in CASE_PATHS
    assert ("pad_solver", "n_r") in CASE_PATHS
    assert ("studies", "frequency_response", "n_frequencies") in CASE_PATHS
    assert ("chain", "links", 0, "x_ref_um") in CASE_PATHS
    assert ("settings", "n_positions") in STUDY_PATHS
    assert ("monte_carlo", "seed") in STUDY_PATHS


def _judge_error(error: InputError, source: str):
    assert "\n" not in str(error), str(error)
    assert str(error).startswith(f"{source}: ") or error.field.startswith(source), str(error)


def _case_field(path, value):
    data = _set(CASE_BASE, path, value)
    if data is None:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a numpy warning while validating is a failure
        try:
            case = parse_case(data, "case")
        except InputError as error:
            _judge_error(error, "case")
            return
    assert isinstance(case, Case)


CASE_IDS = [".".join(map(str, p)) for p in CASE_PATHS]


@FEW
@given(value=FIELD_VALUE)
@pytest.mark.parametrize("path", CASE_PATHS, ids=CASE_IDS)
def test_every_case_field_is_accepted_or_refused_in_one_line(path, value):
    _case_field(path, value)


@pytest.mark.slow
@MANY
@given(value=FIELD_VALUE)
@pytest.mark.parametrize("path", CASE_PATHS, ids=CASE_IDS)
def test_every_case_field_many(path, value):
    _case_field(path, value)


def _study_field(path, value):
    base = STUDY_GRID_BASE if path[0] in ("grid", "fixed") else STUDY_BASE
    data = _set(base, path, value)
    if data is None:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            study = parse_study(data, "study")
        except InputError as error:
            _judge_error(error, "study")
            return
    assert study.n_points >= 1


STUDY_IDS = [".".join(map(str, p)) for p in STUDY_PATHS]


@FEW
@given(value=FIELD_VALUE)
@pytest.mark.parametrize("path", STUDY_PATHS, ids=STUDY_IDS)
def test_every_study_field_is_accepted_or_refused_in_one_line(path, value):
    _study_field(path, value)


@pytest.mark.slow
@MANY
@given(value=FIELD_VALUE)
@pytest.mark.parametrize("path", STUDY_PATHS, ids=STUDY_IDS)
def test_every_study_field_many(path, value):
    _study_field(path, value)


@FEW
@given(text=st.text(alphabet="0123456789.,-e nai", max_size=12))
def test_comma_lists_parse_or_name_the_field(text):
    try:
        values = parse_float_list("clearance_um", text)
    except InputError as error:
        assert error.field == "clearance_um"
        return
    assert len(values) >= 1


def _folder_options():
    for name, command in sorted(COMMANDS.items()):
        for param in command.params:
            if param.param_type_name == "option" and param.metavar == "<path>":
                yield pytest.param(name, param.opts[0], id=f"{name}:{param.opts[0]}")


@pytest.mark.parametrize("name, option", list(_folder_options()))
def test_an_empty_folder_is_refused_before_any_work(files, name, option, tmp_path, monkeypatch):
    """Issue 24 item 10: ``--out ''`` wrote into the working directory (Path('') is '.'); it is
    refused before any work, within the fuzz's CPU budget (campbell, coupled, limit-cycle and
    pad-stability ran their whole analysis first)."""
    monkeypatch.chdir(tmp_path)
    args = _with_value(_bases(files)[name], COMMANDS[name], COMMANDS[name].params[
        [p.opts[0] if p.opts else None for p in COMMANDS[name].params].index(option)].name, "")
    res = _invoke_within_budget([name, *args])
    assert res is not None, f"{name} {option} '': worked past the CPU budget before refusing"
    assert res.exit_code == 2, res.output
    assert f"error: {option} = '': give a folder" in res.stderr, res.stderr
    assert list(Path(tmp_path).iterdir()) == []


def test_every_folder_option_is_found():
    assert {"run", "study", "report", "pad", "waterfall"} <= {p.values[0] for p in _folder_options()}
