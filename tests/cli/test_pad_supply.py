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
    """The film-fraction inlet: every row starved alike, so the film takes all the oil."""
    base = [*BASE[:3], "--load-kN", "10", *BASE[5:]]
    flooded = json.loads(runner.invoke(app, base).stdout)
    # the bearing's flow: half to this side, shared by its 6 pads -> 0.8 of the flooded demand
    flow = 0.8 * flooded["flow_demand_l_min"] * 6 * 2
    res = runner.invoke(app, [*base, "--flow-l-min", f"{flow:.10g}",
                              "--inlet-layer", "film-fraction"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["supply_flow_pad_l_min"] == pytest.approx(0.8 * flooded["flow_demand_l_min"], rel=1e-9)
    assert data["leading_edge_flow_pad_l_min"] == pytest.approx(data["supply_flow_pad_l_min"], rel=1e-6)
    assert data["inlet_fill_fraction"] < 1.0 and data["wetted_arc_fraction"] < 1.0
    assert data["pad_load_N"] == pytest.approx(flooded["pad_load_N"], rel=1e-8)
    assert data["film_pivot_um"] < flooded["film_pivot_um"]  # the starved pad runs thinner
    assert any("starved" in w for w in data["warnings"])


def test_uniform_layer_pad_takes_at_most_the_supply_and_names_its_layer():
    """The default, uniform-thickness layer: rows whose gap is narrower than the layer are
    full and reject the rest, so the film takes at most the supply; the warning names the
    layer h_sat = 2Q/(Ω r_m B), not a demand the supply may exceed."""
    base = [*BASE[:3], "--load-kN", "10", *BASE[5:]]
    flooded = json.loads(runner.invoke(app, base).stdout)
    flow = 0.5 * flooded["flow_demand_l_min"] * 6 * 2
    res = runner.invoke(app, [*base, "--flow-l-min", f"{flow:.10g}"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["inputs"]["inlet_layer"] == "uniform-thickness"
    assert data["leading_edge_flow_pad_l_min"] <= data["supply_flow_pad_l_min"] * (1 + 1e-9)
    assert data["inlet_fill_fraction"] < 1.0 and data["film_pivot_um"] < data["inlet_layer_um"]
    starved = [w for w in data["warnings"] if "starved" in w]
    assert starved and f"{data['inlet_layer_um']:.4g} µm layer" in starved[0]


@pytest.mark.parametrize("flow", ["-5", "nan", "inf"])
def test_bad_flow_exits_2(flow):
    res = runner.invoke(app, [*BASE, "--flow-l-min", flow])
    assert res.exit_code == 2 and "--flow-l-min" in res.output


def test_no_oil_is_a_supply_too_small_for_a_film_in_the_users_units():
    res = runner.invoke(app, [*BASE, "--flow-l-min", "0"])
    assert res.exit_code == 2 and "--flow-l-min" in res.output
    assert "too small for a film on the direct side of decamillo-1 at a 60 µm pivot film" in res.output
    assert "0 l/min to that side" in res.output


def test_a_tiny_supply_is_refused_as_too_small_with_its_flat_gap():
    res = runner.invoke(app, [*BASE, "--flow-l-min", "1"])
    assert res.exit_code == 2
    text = res.output
    assert "the supply is too small for a film on the direct side of decamillo-1" in text
    assert "0.5 l/min to that side" in text and "flat gap of" in text and "µm" in text
    assert "would close" not in text


@pytest.mark.parametrize("load_kN", [pytest.param("1", marks=pytest.mark.slow), "2",
                                     pytest.param("5", marks=pytest.mark.slow)])
def test_bearing_2_at_the_rig_flow_below_the_starved_fold_is_refused_naming_it(load_kN):
    """Bearing #2, 270 l/min (135 per side), THD, the film-fraction inlet (the default
    uniform layer answers: test_the_issues_example_answers_with_the_default_layer): its
    directed starved branch folds at about
    6.5-8.5 kN per side (README "Oil supply"), so 1, 2 and 5 kN have no starved film; the
    refusal names the bearing, the side, the flows in l/min and the fold in kN (a 7 x 9 pad
    grid: the fold, near 8 kN, stays far above the loads; 11 x 15 cost twice the CPU)."""
    res = runner.invoke(app, ["pad", "--bearing", "decamillo-2", "--load-kN", load_kN,
                              "--flow-l-min", "270", "--n-r", "7", "--n-theta", "9",
                              "--lubrication", "directed", "--inlet-layer", "film-fraction"])
    assert res.exit_code == 2
    text = res.output
    assert (f"--flow-l-min = 270.0: the supply is too small for a film on the direct side of "
            f"decamillo-2 at {load_kN} kN: 135 l/min to that side") in text
    assert "ends at a fold near" in text and "kN on the side" in text
    assert "--lubrication flooded-housing" in text and "\n" not in text.strip()


def test_the_issues_example_answers_with_the_default_layer():
    """`thrustdyn pad --bearing decamillo-2 --load-kN 2 --flow-l-min 270` (issue 20): the
    default uniform-thickness layer's branch runs to zero load, so 2 kN has a starved film
    just below the flat gap the supply fills."""
    res = runner.invoke(app, ["pad", "--bearing", "decamillo-2", "--load-kN", "2",
                              "--flow-l-min", "270", "--n-r", "7", "--n-theta", "9", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["side_load_kN"] == pytest.approx(2.0, rel=1e-9)
    assert 0.99 * data["inlet_layer_um"] < data["film_pivot_um"] < data["inlet_layer_um"]
    assert data["inlet_fill_fraction"] < 1.0
