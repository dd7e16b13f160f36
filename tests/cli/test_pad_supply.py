"""`thrustdyn pad --flow-l-min`: flow demand, fill fraction, side leakage, wetted arc, design
check; bad supplies exit 2."""

import json

import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app

runner = CliRunner()
BASE = ["pad", "--bearing", "decamillo-1", "--film-um", "60", "--n-r", "11", "--n-theta", "15",
        "--isothermal", "--json"]


def test_flooded_pad_reports_its_demand_and_a_filled_inlet():
    res = runner.invoke(app, BASE)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["inlet_fill_fraction"] == 1.0 and data["supply_flow_pad_l_min"] is None
    assert data["flow_demand_l_min"] == pytest.approx(data["leading_edge_flow_pad_l_min"], rel=1e-12)
    assert data["wetted_arc_fraction"] == pytest.approx(1.0)
    # oil balance of the pad: in at the leading edge = out at the sides and the trailing edge
    assert data["side_leakage_pad_l_min"] + data["trailing_flow_pad_l_min"] == pytest.approx(
        data["leading_edge_flow_pad_l_min"], rel=1e-6)


def test_starved_pad_takes_the_supply_and_warns():
    base = [*BASE[:3], "--load-kN", "10", *BASE[5:]]
    flooded = json.loads(runner.invoke(app, base).stdout)
    # the bearing's flow: half to this side, shared by its 6 pads -> 0.8 of the flooded demand
    flow = 0.8 * flooded["flow_demand_l_min"] * 6 * 2
    res = runner.invoke(app, [*base, "--flow-l-min", f"{flow:.10g}"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["supply_flow_pad_l_min"] == pytest.approx(0.8 * flooded["flow_demand_l_min"], rel=1e-9)
    assert data["leading_edge_flow_pad_l_min"] == pytest.approx(data["supply_flow_pad_l_min"], rel=1e-6)
    assert data["inlet_fill_fraction"] < 1.0 and data["wetted_arc_fraction"] < 1.0
    assert data["pad_load_N"] == pytest.approx(flooded["pad_load_N"], rel=1e-8)
    assert data["film_pivot_um"] < flooded["film_pivot_um"]  # the starved pad runs thinner
    assert any("starved" in w for w in data["warnings"])


@pytest.mark.parametrize("flow", ["-5", "nan", "inf"])
def test_bad_flow_exits_2(flow):
    res = runner.invoke(app, [*BASE, "--flow-l-min", flow])
    assert res.exit_code == 2 and "--flow-l-min" in res.output


def test_no_oil_is_a_supply_too_small_for_a_film_in_the_users_units():
    res = runner.invoke(app, [*BASE, "--flow-l-min", "0"])
    assert res.exit_code == 2 and "--flow-l-min" in res.output
    assert "too small for a film on the direct side of decamillo-1 at a 60 µm pivot film" in res.output
    assert "0 l/min to that side" in res.output
