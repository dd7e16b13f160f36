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


def _fake_pads(p0_W=2e3, beta_per_K=0.03):
    """A housing of one pad whose dissipation falls with the bath as P0·exp(−β(T_b − T_s)) (the
    viscosity's exponential law): a closed-form g(T_b) for the root find."""
    import dataclasses

    @dataclasses.dataclass(frozen=True)
    class Pad:
        inlet_temperature_K: float
        power_loss_W: float
        supply_temperature_K: float | None = None

    calls = []
    t_s = RUN["inlet_temperature_K"]

    def solve(t_b, guess):
        calls.append(t_b)
        return Pad(t_b, p0_W * np.exp(-beta_per_K * (t_b - t_s)))
    return solve, calls, Pad


@pytest.mark.parametrize("flow_l_min", [0.5, 5.0, 60.0])
def test_bath_root_matches_an_independent_root_cold_and_warm_started(flow_l_min):
    """The secant root of the housing balance against Brent's method on the closed-form g
    (to 1e-12 K), from T_s and from a neighbouring film's bath (a warm start in the same
    housing, 30 % of the bath's rise off): within the stated tolerance, in few solves."""
    from scipy.optimize import brentq

    from thrustdyn.pad.housing import BATH_TEMPERATURE_TOLERANCE_K, solve_in_flooded_housing

    supply, t_s = _housing(flow_l_min), RUN["inlet_temperature_K"]
    rho_cp = OIL.density_kg_m3(t_s) * OIL.specific_heat(t_s)
    solve, calls, pad = _fake_pads()
    q = supply.flow_per_pad_m3_s(1)
    exact = brentq(lambda t: rho_cp * q * (t - t_s) - 2e3 * np.exp(-0.03 * (t - t_s)),
                   t_s, t_s + 1e4, xtol=1e-12, rtol=1e-15)
    cold = solve_in_flooded_housing(solve, supply, 1, OIL, t_s)
    assert abs(cold.inlet_temperature_K - exact) <= BATH_TEMPERATURE_TOLERANCE_K
    assert cold.supply_temperature_K == t_s and len(calls) <= 10
    for off in (-0.3 * (exact - t_s), 0.3 * (exact - t_s)):
        calls.clear()
        near = pad(exact + off, 0.0, t_s)
        warm = solve_in_flooded_housing(solve, supply, 1, OIL, t_s, initial_guess=near)
        assert abs(warm.inlet_temperature_K - exact) <= BATH_TEMPERATURE_TOLERANCE_K
        assert calls[0] == exact + off and len(calls) <= 7


def test_warm_started_bath_of_a_real_pad_equals_the_cold_one():
    """Two films' pads in the same housing: the thinner film warm-started from the thicker
    one's bath (as along a bearing curve) gives the cold start's bath and load."""
    supply = _housing(60.0)
    thick = solve_pad_film(GEO, OIL, film_m=160e-6, supply=supply, **RUN)
    cold = solve_pad_film(GEO, OIL, film_m=150e-6, supply=supply, **RUN)
    warm = solve_pad_film(GEO, OIL, film_m=150e-6, supply=supply, initial_guess=thick, **RUN)
    assert warm.inlet_temperature_K == pytest.approx(cold.inlet_temperature_K, abs=2e-6)
    assert warm.load_N == pytest.approx(cold.load_N, rel=1e-6)


def test_bath_history_along_films_matches_independent_roots_in_fewer_solves():
    """Films of one housing in a row (a curve's run) on the closed-form pads, the dissipation
    growing as the film thins (P ∝ h⁻¹): every root within the stated tolerance of Brent's,
    and the run's roots (the next film's start and first slope) cut the solves against the
    neighbour's bath alone."""
    from scipy.optimize import brentq

    from thrustdyn.pad.housing import (BATH_TEMPERATURE_TOLERANCE_K, BathHistory,
                                       solve_in_flooded_housing)

    supply, t_s, beta = _housing(5.0), RUN["inlet_temperature_K"], 0.03
    rho_cp = OIL.density_kg_m3(t_s) * OIL.specific_heat(t_s)
    q = supply.flow_per_pad_m3_s(1)
    films = np.geomspace(40e-6, 20e-6, 12)
    counts = {}
    for with_history in (False, True):
        history = BathHistory() if with_history else None
        calls, guess = [], None
        for h in films:
            p0 = 2e3 * 30e-6 / h
            _, _, pad = _fake_pads(p0)

            def solve(t_b, start, p0=p0, pad=pad):
                calls.append(t_b)
                return pad(t_b, p0 * np.exp(-beta * (t_b - t_s)))
            guess = solve_in_flooded_housing(solve, supply, 1, OIL, t_s, initial_guess=guess,
                                             history=history, film_m=h)
            exact = brentq(lambda t: rho_cp * q * (t - t_s) - p0 * np.exp(-beta * (t - t_s)),
                           t_s, t_s + 1e4, xtol=1e-12, rtol=1e-15)
            assert abs(guess.inlet_temperature_K - exact) <= BATH_TEMPERATURE_TOLERANCE_K
        counts[with_history] = len(calls)
    assert counts[True] <= counts[False] - len(films) // 2


def test_bearing_side_run_in_a_housing_matches_direct_solves_per_film():
    """The side run of a flooded housing (bearing.side_curve.solve_side_run: each film's bath
    started from the run's roots, each pad solve from the fields of the film's earlier bath
    solves) against each film solved on its own from a cold start (solve_pad_film with the
    housing supply): bath within twice the bath tolerance, the load within 1e-6."""
    from thrustdyn.bearing.side_curve import solve_side_run
    from thrustdyn.pad.housing import BATH_TEMPERATURE_TOLERANCE_K

    supply = _housing(60.0)
    films = (150e-6, 140e-6, 130e-6, 120e-6)
    rows = solve_side_run((GEO, OIL, films, RUN["speed_rad_s"], RUN["inlet_temperature_K"],
                           COARSE, False, supply))
    for h, row in zip(films, rows):
        cold = solve_pad_film(GEO, OIL, film_m=h, supply=supply, **RUN)
        assert row[0] == pytest.approx(cold.load_N, rel=1e-6)
        assert row[5] == pytest.approx(cold.T_max_K, abs=2 * BATH_TEMPERATURE_TOLERANCE_K + 1e-5)


def test_bath_solved_with_the_film_closes_the_balance_and_matches_the_secant(monkeypatch):
    """Films of one housing along a run (a BathHistory): the bath an unknown of each pad's THD
    fixed point (one pad solve per film; the run's first starts at T_s with the slope from its
    viscosity).
    Each bath closes the housing balance to within ρ c_p Q_s · tolerance (so, as g' >=
    ρ c_p Q_s, within the tolerance of the root), and equals the secant's root of a film
    solved on its own (no history: the secant on converged pads) within twice the tolerance,
    the load within 1e-6."""
    import thrustdyn.pad.solver as solver
    from thrustdyn.pad.housing import BATH_TEMPERATURE_TOLERANCE_K, BathHistory

    calls = []
    film_solve = solver._solve_film

    def counted(*args, **kwargs):
        calls.append(kwargs.get("bath") is not None)
        return film_solve(*args, **kwargs)
    monkeypatch.setattr(solver, "_solve_film", counted)
    supply, t_s = _housing(60.0, 5e3), RUN["inlet_temperature_K"]
    rho_cp_q = OIL.density_kg_m3(t_s) * OIL.specific_heat(t_s) * supply.flow_m3_s
    history = BathHistory()
    guess = None
    for h in (150e-6, 140e-6, 130e-6, 120e-6):
        calls.clear()
        guess = solve_pad_film(GEO, OIL, film_m=h, supply=supply, initial_guess=guess,
                               bath_history=history, **RUN)
        assert calls == [True]
        excess = rho_cp_q * (guess.inlet_temperature_K - t_s) - GEO.n_pads * guess.power_loss_W + 5e3
        assert abs(excess) <= rho_cp_q * BATH_TEMPERATURE_TOLERANCE_K
        alone = solve_pad_film(GEO, OIL, film_m=h, supply=supply, **RUN)
        assert guess.inlet_temperature_K == pytest.approx(
            alone.inlet_temperature_K, abs=2 * BATH_TEMPERATURE_TOLERANCE_K)
        assert guess.load_N == pytest.approx(alone.load_N, rel=1e-6)
        assert guess.supply_temperature_K == t_s


def test_bath_history_predicts_roots_and_fields_from_neighbouring_films():
    """The history's first bath of a film: the quadratic in log h through three films' roots
    (exact for a root quadratic in log h), linear from two, the nearest root beyond
    MAX_EXTRAPOLATION spacings; its field start extrapolates the rise and the tilt over the
    film linearly in log h (exact for fields linear in log h)."""
    import dataclasses
    import math

    from thrustdyn.pad.housing import BathHistory

    def root(h):
        x = math.log(h / 1e-5)
        return 330.0 + 2.0 * x + 0.5 * x * x

    base = solve_pad_film(GEO, OIL, film_m=150e-6, **RUN)
    history = BathHistory()
    assert history.predicted_root_K(1e-5, 321.0) == 321.0 and not history.has_roots

    def pad(h):
        x = math.log(h / 1e-5)
        return dataclasses.replace(base, inlet_temperature_K=root(h), film_pivot_m=h,
                                   temperature_K=root(h) + (10.0 + x) * np.ones_like(base.temperature_K),
                                   pitch_rad=h * (1e2 + 3.0 * x), roll_rad=h * 2.0 * x)
    history.add(4e-5, root(4e-5), 1e3, pad(4e-5))
    history.add(3e-5, root(3e-5), 1e3, pad(3e-5))
    linear = history.predicted_root_K(2.5e-5, 0.0)
    x0, x1, x = (math.log(h / 1e-5) for h in (4e-5, 3e-5, 2.5e-5))
    assert linear == pytest.approx(root(4e-5) + (x - x0) / (x1 - x0) * (root(3e-5) - root(4e-5)))
    start = history.warm_start(2.5e-5, 331.0, None)
    assert start.film_pivot_m == 2.5e-5
    np.testing.assert_allclose(start.temperature_K, 331.0 + 10.0 + x)
    assert start.pitch_rad == pytest.approx(2.5e-5 * (1e2 + 3.0 * x))
    assert start.roll_rad == pytest.approx(2.5e-5 * 2.0 * x)
    history.add(2e-5, root(2e-5), 1e3, pad(2e-5))
    assert history.predicted_root_K(1.5e-5, 0.0) == pytest.approx(root(1.5e-5), rel=1e-12)
    assert history.predicted_root_K(1e-7, 0.0) == root(2e-5)  # far beyond: the nearest root


def test_housing_balance_of_the_fixed_point():
    """HousingBalance: g(T_b) as bath_energy_excess_W, its Newton step with the slope
    estimate (never below ρ c_p Q_s), and convergence by the bound |g| <= ρ c_p Q_s · tol."""
    from thrustdyn.pad.housing import (BATH_TEMPERATURE_TOLERANCE_K, HousingBalance,
                                       bath_energy_excess_W)

    balance = HousingBalance(330.0, 1.7e6, 1e-3, 6, 500.0, 1.0)
    assert balance.slope_W_K == balance.least_slope_W_K == pytest.approx(1.7e3)
    g = bath_energy_excess_W(340.0, 330.0, 1.7e6, 1e-3, 6 * 2e3, 500.0)
    assert balance.excess_W(340.0, 2e3) == pytest.approx(g)
    assert balance.bath_step_K(340.0, 2e3) == pytest.approx(-g / 1.7e3)
    root = 330.0 + (6 * 2e3 - 500.0) / 1.7e3
    assert balance.converged(root, 2e3)
    assert not balance.converged(root + 2 * BATH_TEMPERATURE_TOLERANCE_K, 2e3)
    assert balance.floor_K == 330.0


@pytest.mark.parametrize("limit_above_root_K", [5.0, -5.0])
def test_secant_steps_back_from_a_bath_beyond_the_oil_laws(limit_above_root_K):
    """The closed-form pads refusing a bath above a limit (the oil's laws, an InputError as a
    real pad's): the slope step from T_s goes past the root and past the limit; the secant
    bisects back and finds the root (Brent's) when it lies below the limit, and reports a
    FilmClosureError naming the supply when the root lies beyond it."""
    from scipy.optimize import brentq

    from thrustdyn.pad.housing import BATH_TEMPERATURE_TOLERANCE_K, solve_in_flooded_housing

    supply, t_s = _housing(0.5), RUN["inlet_temperature_K"]
    rho_cp = OIL.density_kg_m3(t_s) * OIL.specific_heat(t_s)
    q = supply.flow_per_pad_m3_s(1)
    fake, calls, _ = _fake_pads()
    exact = brentq(lambda t: rho_cp * q * (t - t_s) - 2e3 * np.exp(-0.03 * (t - t_s)),
                   t_s, t_s + 1e4, xtol=1e-12, rtol=1e-15)
    limit = exact + limit_above_root_K
    assert t_s + 2e3 / (rho_cp * q) > limit  # the slope step from T_s overshoots the limit

    def solve(t_b, guess):
        if t_b > limit:
            raise InputError("inlet_temperature_K", t_b, "beyond the oil's laws")
        return fake(t_b, guess)
    if limit_above_root_K > 0.0:
        sol = solve_in_flooded_housing(solve, supply, 1, OIL, t_s)
        assert abs(sol.inlet_temperature_K - exact) <= BATH_TEMPERATURE_TOLERANCE_K
    else:
        with pytest.raises(FilmClosureError, match="supply_flow_m3_s"):
            solve_in_flooded_housing(solve, supply, 1, OIL, t_s)
