"""Flooded housing (the bath's steady energy balance) and the hot-oil carry-over: what the
pads breathe (issue 20, items 1 and 4)."""

import numpy as np
import pytest

from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.pad import OilSupply, PadSolverOptions, solve_pad_film, solve_pad_load
from thrustdyn.units import l_min_to_m3_s

GEO, OIL = build_pad_geometry("decamillo-1"), build_lubricant("ISO VG32")
COARSE = PadSolverOptions(n_r=11, n_theta=15)
RUN = dict(speed_rad_s=1466.1, inlet_temperature_K=328.15, options=COARSE)
LOAD = 10e3 / GEO.n_pads


def _housing(flow_l_min, loss_W=0.0):
    return OilSupply(flow_m3_s=l_min_to_m3_s(flow_l_min), per="side",
                     lubrication="flooded-housing", housing_heat_loss_W=loss_W)


@pytest.mark.parametrize("loss_W", [0.0, 5e3])
def test_bath_temperature_closes_the_housing_energy_balance(loss_W):
    supply = _housing(60.0, loss_W)
    sol = solve_pad_load(GEO, OIL, load_N=LOAD, supply=supply, **RUN)
    t_s = RUN["inlet_temperature_K"]
    rho_cp = OIL.density_kg_m3(t_s) * OIL.specific_heat(t_s)
    drained = rho_cp * supply.flow_m3_s * (sol.inlet_temperature_K - t_s)
    assert drained == pytest.approx(GEO.n_pads * sol.power_loss_W - loss_W, rel=1e-5)
    assert sol.supply_temperature_K == t_s and sol.inlet_fill_fraction == 1.0
    assert sol.inlet_temperature_K > t_s + 1.0


def test_heat_loss_cools_the_bath_and_a_large_supply_gives_todays_flooded_pad():
    insulated = solve_pad_load(GEO, OIL, load_N=LOAD, supply=_housing(60.0), **RUN)
    losing = solve_pad_load(GEO, OIL, load_N=LOAD, supply=_housing(60.0, 5e3), **RUN)
    assert losing.inlet_temperature_K < insulated.inlet_temperature_K
    assert losing.film_pivot_m > insulated.film_pivot_m  # a colder bath: more viscous oil
    flooded = solve_pad_load(GEO, OIL, load_N=LOAD, **RUN)
    huge = solve_pad_load(GEO, OIL, load_N=LOAD, supply=_housing(1e7), **RUN)
    assert huge.inlet_temperature_K - RUN["inlet_temperature_K"] < 1e-3
    assert huge.film_pivot_m == pytest.approx(flooded.film_pivot_m, rel=1e-5)


def test_film_driven_pad_in_a_housing_is_full_and_warmer():
    flooded = solve_pad_film(GEO, OIL, film_m=150e-6, **RUN)
    bath = solve_pad_film(GEO, OIL, film_m=150e-6, supply=_housing(60.0), **RUN)
    assert bath.inlet_fill_fraction == 1.0 and bath.supply_flow_m3_s is None
    assert bath.load_N < flooded.load_N  # hotter oil at the same film carries less


def test_housing_bad_inputs_are_input_errors():
    with pytest.raises(InputError, match="lubrication"):
        OilSupply(flow_m3_s=1e-3, lubrication="flooded")
    with pytest.raises(InputError, match="supply_flow_m3_s"):
        solve_pad_load(GEO, OIL, load_N=LOAD, supply=_housing(0.0), **RUN)
    with pytest.raises(FilmClosureError, match="supply_flow_m3_s"):  # bath beyond the oil's laws
        solve_pad_film(GEO, OIL, film_m=40e-6, supply=_housing(5.0), **RUN)
    with pytest.raises(InputError, match="housing_heat_loss_W"):
        solve_pad_load(GEO, OIL, load_N=LOAD, supply=_housing(60.0, 1e6), **RUN)


def test_large_carry_over_brings_the_film_back_and_heats_the_inlet():
    """A directed supply at 60 % of the flooded demand starves the pad; with κ = 0.6 the oil
    reaching each leading edge is Q/(1 − κ) = 1.5 × the demand: the film is full again, but the
    inlet mixes in hot trailing-edge oil, T_LE = T_s + κ(T_trailing − T_s), and the oil there
    is thinner."""
    flooded = solve_pad_load(GEO, OIL, load_N=LOAD, **RUN)
    supply = OilSupply(flow_m3_s=0.6 * flooded.flow_demand_m3_s, per="pad")
    starved = solve_pad_load(GEO, OIL, load_N=LOAD, supply=supply, **RUN)
    hot = COARSE.model_copy(update={"carry_over": 0.6})
    carried = solve_pad_load(GEO, OIL, load_N=LOAD, supply=supply, **{**RUN, "options": hot})
    assert starved.inlet_fill_fraction < 1.0
    assert carried.inlet_fill_fraction == 1.0 and carried.wetted_arc_rad == pytest.approx(
        GEO.pad_angle_rad)  # the film comes back
    t_s = RUN["inlet_temperature_K"]
    assert starved.leading_edge_temperature_K == pytest.approx(t_s)
    assert carried.leading_edge_temperature_K == pytest.approx(
        t_s + 0.6 * (carried.T_mean_outlet_K - t_s), rel=1e-6)
    assert carried.leading_edge_temperature_K > t_s + 5.0
    mu_le = np.mean(carried.viscosity_Pa_s[1:-1, 0])
    assert mu_le < 0.9 * float(OIL.dynamic_viscosity_Pa_s(t_s))  # hotter inlet, thinner oil
