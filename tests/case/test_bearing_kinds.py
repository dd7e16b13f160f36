"""The bearing-kind seam: [[bearings]] kind, its entry model and its force-law builder
(thrustdyn.case.bearing_kinds), shown with the test kind "inverse-square" of tests/support."""

from __future__ import annotations

import json
import math

import pytest
from pydantic import Field
from typer.testing import CliRunner

from support.analytic_bearing import InverseSquareBearing
from support.inverse_square_kind import InverseSquareEntry
from thrustdyn.case import (
    BEARING_KINDS, TILTING_PAD, BearingEntry, BearingKind, BearingSpec, case_bearing_laws,
    case_bearings, load_case,
)
from thrustdyn.cli.main import app
from thrustdyn.errors import InputError

K1, K2, C = 1.2e9, 1.4e9, 1.0e5
MASS_KG = 213.0

ANALYTIC_CASE = f"""
name = "analytic-rig"
[operating]
speed_rpm = 14000.0
inlet_temperature_C = 55.0
static_load_kN = 0.0
[[bearings]]
name = "bearing-1"
kind = "inverse-square"
clearance_um = 260.0
centred_stiffness_N_m = {K1}
centred_damping_N_s_m = {C}
[[bearings]]
name = "bearing-2"
kind = "inverse-square"
clearance_um = 260.0
centred_stiffness_N_m = {K2}
[rotor]
mass_kg = {MASS_KG}
[excitation]
amplitude_N = 700.0
frequency_min_Hz = 60.0
frequency_max_Hz = 270.0
"""


@pytest.fixture
def analytic_case(tmp_path):
    path = tmp_path / "analytic.toml"
    path.write_text(ANALYTIC_CASE)
    return path


def test_the_default_kind_is_tilting_pads():
    case = load_case("decamillo-rig")
    assert all(type(b) is BearingSpec and b.kind == TILTING_PAD for b in case.bearings)
    assert BEARING_KINDS[TILTING_PAD].entry is BearingSpec
    assert case.model_dump()["bearings"][0]["kind"] == TILTING_PAD


def test_an_unknown_kind_is_an_input_error_naming_it(tmp_path):
    path = tmp_path / "foil.toml"
    path.write_text(ANALYTIC_CASE.replace('kind = "inverse-square"', 'kind = "foil"', 1))
    with pytest.raises(InputError) as error:
        load_case(path)
    assert error.value.field == f"{path}: bearings.0.kind" and error.value.value == "foil"
    assert "tilting-pad" in error.value.reason and "inverse-square" in error.value.reason


def test_a_kind_validates_its_own_entries(analytic_case):
    text = analytic_case.read_text().replace(f"centred_stiffness_N_m = {K2}",
                                             "centred_stiffness_N_m = -1.0")
    analytic_case.write_text(text)
    with pytest.raises(InputError) as error:
        load_case(analytic_case)
    assert error.value.field.endswith("bearings.1.centred_stiffness_N_m")
    with pytest.raises(InputError, match="parameter_set"):  # not a tilting-pad field
        load_case("decamillo-rig").with_fields({"bearings.0.kind": "inverse-square"})


def test_the_test_kind_runs_through_loading_laws_and_the_modes_command(analytic_case):
    case = load_case(analytic_case)
    assert [type(b) for b in case.bearings] == [InverseSquareEntry] * 2
    assert case.with_fields({"bearings.bearing-2.clearance_um": 300.0}).bearings[1].kind == \
        "inverse-square"  # an override keeps the kind
    laws = case_bearing_laws(case)
    assert list(laws) == ["bearing-1", "bearing-2"]
    assert laws["bearing-1"] == InverseSquareBearing.from_centred_stiffness(260e-6, K1, C)
    with pytest.raises(InputError, match="bearings.0.kind"):
        case_bearings(case)  # no tilting pads to build
    result = CliRunner().invoke(app, ["modes", "--case", str(analytic_case), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["dof"] == ["shaft"]
    # both laws centred at zero load: the shaft on k1 + k2, damped by c (one-DOF closed form)
    assert data["undamped_frequency_Hz"][0] == pytest.approx(
        math.sqrt((K1 + K2) / MASS_KG) / (2 * math.pi), rel=1e-9)
    assert data["modes"][0]["damping_ratio"] == pytest.approx(
        C / (2 * math.sqrt((K1 + K2) * MASS_KG)), rel=1e-6)


def test_a_kind_entry_must_carry_its_name():
    class Misnamed(BearingEntry):
        kind: str = "other"
        clearance_um: float = Field(gt=0)

    with pytest.raises(InputError, match="other"):
        BearingKind("fixed-geometry", Misnamed, lambda requests, options: [])
