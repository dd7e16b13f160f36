"""Oil supply and mass-conserving cavitation: starved plane slider against its closed form,
discrete mass conservation, the flooded limit, grid convergence, monotone load in the supply,
bad input, design check and units."""

import math

import numpy as np
import pytest

from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.lubricant import Lubricant
from thrustdyn.pad import (
    DesignLimits, OilSupply, PadGeometry, PadSolverOptions, design_checks, pad_grid,
    solve_pad_film, solve_pad_load,
)
from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.units import l_min_to_m3_s, m3_s_to_l_min

MU = 0.02
ISO = Lubricant(name="isoviscous", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=MU)
GEO, OIL = build_pad_geometry("decamillo-1"), build_lubricant("ISO VG32")
RUN = dict(speed_rad_s=1466.1, inlet_temperature_K=328.15)
ISOTHERMAL = PadSolverOptions(thermal=False)


# ----------------------------------------------------------------------------- closed form
def _slider_closed_form(k, h2, length, xm):
    """Infinitely wide plane slider h = h2(1 + (k−1)(1 − x/L)), full film on [x_m, L] with
    p(x_m) = p(L) = 0: p' = 6μU(h − h*)/h³. With h linear (dh/dx = −a, a = (k−1)h2/L),
    ∫h⁻ⁿdx = [h^{1−n}]/(a(n−1)) from x_m, so h* = I2/I3 and, per 6μU,
    p(x)/(6μU) = (1/a)[(1/h − 1/h_m) − h*(1/h² − 1/h_m²)/2]. Load and first moment by exact
    antiderivatives in h (dx = −dh/a)."""
    a = (k - 1.0) * h2 / length
    hm = h2 * (1.0 + (k - 1.0) * (1.0 - xm / length))

    def i_n(n):  # ∫_{x_m}^{L} h^{-n} dx
        return (h2 ** (1 - n) - hm ** (1 - n)) / (a * (n - 1))

    h_star = i_n(2) / i_n(3)

    def p_over(h):
        return ((1.0 / h - 1.0 / hm) - 0.5 * h_star * (1.0 / h**2 - 1.0 / hm**2)) / a

    # W/(6μU) = ∫ p dx = (1/a)∫_{h2}^{hm} p(h) dh; x = L − (h − h2)/a
    def prim_p(h):  # antiderivative of p_over(h) in h
        return (math.log(h) - h / hm + 0.5 * h_star * (1.0 / h + h / hm**2)) / a

    def prim_xp(h):  # antiderivative of x(h)·p_over(h) in h, x = c0 − h/a
        c0 = length + h2 / a
        t1 = c0 * prim_p(h)
        # ∫ (h/a)·p_over dh = (1/a²)∫ (1 − h/h_m − h*/(2h) + h* h/(2h_m²)) dh
        t2 = (h - h**2 / (2 * hm) - 0.5 * h_star * math.log(h) + h_star * h**2 / (4 * hm**2)) / a**2
        return t1 - t2

    w = (prim_p(hm) - prim_p(h2)) / a
    m = (prim_xp(hm) - prim_xp(h2)) / a
    return dict(h_star=h_star, hm=hm, p_over=p_over, load_over=w, cp=m / w)


def _starved_wide_slider(xm_over_l, n_r=41, n_theta=161, k=2.0):
    """Wide pad (R = 100 m, B/L = 10, no curvature), frozen tilt with film ratio k, supply
    chosen so that the 1-D meniscus sits at x_m: the layer reaching the leading edge carries
    U h*/2 per width (h* of the full film on [x_m, L]), i.e. θ_in = h*/h_in, distributed over
    the radius by the film of the leading face (the layer model of the inlet)."""
    r_mid, length, h2, omega = 100.0, 0.05, 50e-6, 10.0
    width = 10.0 * length
    beta = length / r_mid
    geo = PadGeometry(n_pads=1, inner_radius_m=r_mid - width / 2, outer_radius_m=r_mid + width / 2,
                      pad_angle_deg=math.degrees(beta), pivot_offset=0.5)
    pitch = (k - 1.0) * h2 / (2.0 * r_mid * math.sin(beta / 2))
    hp = h2 + pitch * r_mid * math.sin(beta / 2)
    cf = _slider_closed_form(k, h2, length, xm_over_l * length)
    opts = PadSolverOptions(n_r=n_r, n_theta=n_theta, thermal=False)
    g = pad_grid(geo, opts)
    h = hp + pitch * g.pitch_arm_m
    h_in = 0.5 * (h[:, 0] + h[:, 1])
    c_r = np.where((np.arange(n_r) == 0) | (np.arange(n_r) == n_r - 1), 0.5, 1.0)
    theta_in = cf["h_star"] / h_in[n_r // 2]
    supply = theta_in * float(np.sum(c_r * 0.5 * omega * g.r_m * g.dr_m * h_in))
    sol = solve_pad_film(geo, ISO, film_m=hp, speed_rad_s=omega, inlet_temperature_K=300.0,
                         tilt=(pitch, 0.0), options=opts, supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=supply))
    return sol, cf, dict(U=omega * r_mid, L=length, r=r_mid, omega=omega, theta_in=theta_in)


def test_starved_wide_slider_matches_the_closed_form():
    sol, cf, c = _starved_wide_slider(0.3)
    assert sol.inlet_fill_fraction == pytest.approx(c["theta_in"], rel=1e-3)
    i = sol.r_m.size // 2
    x = sol.theta_rad * c["r"]
    p = sol.pressure_Pa[i]
    six_mu_u = 6 * MU * c["U"]
    wet = x >= 0.3 * c["L"] + 1e-12
    exact = np.array([cf["p_over"](h) * six_mu_u if w else 0.0 for h, w in zip(sol.film_m[i], wet)])
    assert np.max(np.abs(p - exact)) <= 3e-3 * exact.max()
    # nothing before the meniscus, and the film fraction there is the inlet layer θh = const
    assert np.all(p[x < 0.3 * c["L"] - 1e-9] == 0.0)
    dry = (x > 0) & (x < 0.3 * c["L"] - 1e-9)
    th_h = sol.film_fraction[i][dry] * sol.film_m[i][dry]
    assert np.ptp(th_h) <= 0.02 * th_h.mean()
    load = np.trapezoid(p, x)
    assert load == pytest.approx(cf["load_over"] * six_mu_u, rel=3e-3)
    assert np.trapezoid(p * x, x) / load == pytest.approx(cf["cp"], rel=5e-4)
    # the starved load is well below the flooded one (the check can tell them apart)
    flooded = _slider_closed_form(2.0, 50e-6, c["L"], 0.0)
    assert cf["load_over"] < 0.8 * flooded["load_over"]


def test_closed_form_reduces_to_the_flooded_plane_slider():
    # guide §5: W h2²/(μ U L²) = 0.15888, centre of pressure 0.5687 L at k = 2
    cf = _slider_closed_form(2.0, 1.0, 1.0, 0.0)
    assert 6 * cf["load_over"] == pytest.approx(0.15888, rel=1e-4)
    assert cf["cp"] == pytest.approx(0.5687, abs=1e-4)


# ----------------------------------------------------------------------------- conservation
def _oil_fluxes(sol, geo, opts):
    """Oil fluxes of the mass-conserving discretisation rebuilt from the solution's fields:
    Poiseuille −K Δp (face conductance = mean of h³/12μ), Couette (Ω r Δr/2)(h̄ − (1−θ_up) h_up),
    the leading face carrying the inlet layer θ_in h̄."""
    g = pad_grid(geo, opts)
    G = sol.film_m**3 / (12 * sol.viscosity_Pa_s)
    p, h, th = sol.pressure_Pa, sol.film_m, sol.film_fraction
    r_f = 0.5 * (g.r_m[1:] + g.r_m[:-1])
    kr = 0.5 * (G[1:] + G[:-1]) * (r_f[:, None] * g.dtheta_rad / g.dr_m)
    kt = 0.5 * (G[:, 1:] + G[:, :-1]) * (g.dr_m / (g.r_m[:, None] * g.dtheta_rad))
    q_r = -kr * np.diff(p, axis=0) * g.c_theta[None, :]
    h_f = 0.5 * (h[:, 1:] + h[:, :-1])
    void = (1.0 - th[:, :-1]) * h[:, :-1]
    void[:, 0] = (1.0 - sol.inlet_fill_fraction) * h_f[:, 0]
    void[[0, -1], :] = (1.0 - sol.inlet_fill_fraction) * h_f[[0, -1], :]
    w = 0.5 * sol.speed_rad_s * g.r_m[:, None] * g.dr_m
    q_t = (w * (h_f - void) - kt * np.diff(p, axis=1)) * g.c_r[:, None]
    net = np.zeros(g.shape)
    net[:-1] += q_r
    net[1:] -= q_r
    net[:, :-1] += q_t
    net[:, 1:] -= q_t
    return g, q_r, q_t, net


@pytest.fixture(scope="module")
def starved():
    """Bearing #1 pad, frozen at the flooded free-tilt equilibrium of h_p = 60 µm, fed 60 % of
    its flooded demand."""
    flooded = solve_pad_film(GEO, OIL, film_m=60e-6, options=ISOTHERMAL, **RUN)
    supply = OilSupply(inlet_layer="film-fraction", flow_m3_s=0.6 * flooded.flow_m3_s)
    tilt = (flooded.pitch_rad, flooded.roll_rad)
    sol = solve_pad_film(GEO, OIL, film_m=60e-6, options=ISOTHERMAL, tilt=tilt, supply=supply, **RUN)
    return flooded, sol, supply, tilt


def test_discrete_mass_conservation(starved):
    flooded, sol, supply, _ = starved
    assert sol.inlet_fill_fraction < 0.9 and sol.cavitated.sum() > 50
    g, q_r, q_t, net = _oil_fluxes(sol, GEO, ISOTHERMAL)
    q_in = float(np.sum(q_t[:, 0]))
    assert q_in == pytest.approx(supply.flow_m3_s, rel=1e-8)
    assert sol.flow_m3_s == pytest.approx(supply.flow_m3_s, rel=1e-8)
    # every interior control volume balances (steady film: no storage)
    assert np.max(np.abs(net[g.interior])) <= 1e-8 * q_in
    assert sol.side_flow_m3_s + sol.trailing_flow_m3_s == pytest.approx(q_in, rel=1e-8)
    # complementarity: p·(1 − θ) = 0, p >= 0, 0 <= θ <= 1
    assert np.all(sol.pressure_Pa >= 0.0)
    assert np.all((sol.film_fraction >= 0.0) & (sol.film_fraction <= 1.0 + 1e-12))
    assert np.max(sol.pressure_Pa * (1.0 - sol.film_fraction)) == 0.0
    # the Swift–Stieber film of the same geometry has no fill fraction < 1 ahead of the pressure
    assert flooded.inlet_fill_fraction == 1.0 and flooded.wetted_arc_rad == pytest.approx(GEO.pad_angle_rad)


def test_design_check_names_a_starved_supply(starved):
    flooded, sol, supply, _ = starved
    quiet = DesignLimits(max_temperature_C=500.0, min_film_um=0.1, check_flow_regime=False)
    found = design_checks(sol, quiet)
    assert len(found) == 1 and "starved" in found[0]
    assert f"{m3_s_to_l_min(supply.flow_m3_s):.4g} l/min" in found[0]
    assert f"{m3_s_to_l_min(sol.flow_demand_m3_s):.4g} l/min" in found[0]
    assert design_checks(flooded, quiet) == []
    fed = solve_pad_film(GEO, OIL, film_m=60e-6, options=ISOTHERMAL,
                         supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=2 * flooded.flow_m3_s), **RUN)
    assert design_checks(fed, quiet) == []


def test_flow_demand_is_what_the_same_film_draws_flooded(starved):
    flooded, sol, _, tilt = starved
    # same film (frozen at the flooded tilt): the demand is the flooded leading-edge inflow
    assert sol.flow_demand_m3_s == pytest.approx(flooded.flow_m3_s, rel=1e-9)
    assert sol.flow_m3_s < sol.flow_demand_m3_s


# ----------------------------------------------------------------------------- flooded limit
@pytest.mark.parametrize("thermal", [False, True])
def test_flooded_limit_equals_the_swift_stieber_solver(thermal):
    opts = PadSolverOptions(thermal=thermal)
    today = solve_pad_load(GEO, OIL, load_N=1666.0, options=opts, **RUN)
    for kwargs in (dict(supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=today.flow_m3_s * (1 + 1e-6))),
                   dict(supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=10 * today.flow_m3_s * GEO.n_pads, per="side")),
                   dict(options=opts.model_copy(update={"cavitation": "mass_conserving"}))):
        sol = solve_pad_load(GEO, OIL, load_N=1666.0, **({"options": opts} | kwargs), **RUN)
        assert sol.inlet_fill_fraction == 1.0
        for name in ("film_pivot_m", "pitch_rad", "roll_rad", "T_max_K", "power_loss_W", "flow_m3_s",
                     "squeeze_coefficient_N_s_m"):
            assert getattr(sol, name) == pytest.approx(getattr(today, name), rel=1e-6), name
        assert np.max(np.abs(sol.pressure_Pa - today.pressure_Pa)) <= 1e-6 * today.p_max_Pa
        assert np.max(np.abs(sol.temperature_K - today.temperature_K)) <= 1e-6 * today.T_max_K
    assert today.flow_demand_m3_s == today.flow_m3_s and today.supply_flow_m3_s is None


# ----------------------------------------------------------------------------- convergence
def test_observed_grid_convergence_order_of_the_starved_load():
    # second order, like the flooded film: the meniscus falls between nodes, yet the void
    # fraction ahead of it carries the oil conservatively
    flooded = solve_pad_film(GEO, OIL, film_m=60e-6, options=ISOTHERMAL, **RUN)
    tilt = (flooded.pitch_rad, flooded.roll_rad)
    supply = OilSupply(inlet_layer="film-fraction", flow_m3_s=0.8 * flooded.flow_m3_s)
    loads = []
    for m in (1, 2, 4):
        opts = PadSolverOptions(n_r=10 * m + 1, n_theta=15 * m + 1, thermal=False)
        loads.append(solve_pad_film(GEO, OIL, film_m=60e-6, tilt=tilt, options=opts, supply=supply,
                                    **RUN).load_N)
    order = math.log2(abs(loads[1] - loads[0]) / abs(loads[2] - loads[1]))
    assert order == pytest.approx(2.0, abs=0.2)
    assert abs(loads[2] / loads[1] - 1.0) < 0.02


def test_starved_load_rises_monotonically_with_the_supply_at_fixed_film(starved):
    flooded, _, _, tilt = starved
    fractions = [0.55, 0.65, 0.75, 0.85, 0.95]
    loads = [solve_pad_film(GEO, OIL, film_m=60e-6, options=ISOTHERMAL, tilt=tilt,
                            supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=f * flooded.flow_m3_s), **RUN).load_N
             for f in fractions]
    assert np.all(np.diff(loads) > 0.0)
    assert loads[-1] < flooded.load_N
    full = solve_pad_film(GEO, OIL, film_m=60e-6, options=ISOTHERMAL, tilt=tilt,
                          supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=1.05 * flooded.flow_m3_s), **RUN)
    assert full.load_N == pytest.approx(flooded.load_N, rel=1e-9)


def test_load_driven_starved_pad_runs_thinner_and_takes_all_the_oil():
    flooded = solve_pad_load(GEO, OIL, load_N=1666.0, **RUN)
    supply = OilSupply(inlet_layer="film-fraction", flow_m3_s=0.8 * flooded.flow_m3_s)
    sol = solve_pad_load(GEO, OIL, load_N=1666.0, supply=supply, **RUN)
    assert sol.load_N == pytest.approx(1666.0, rel=1e-8)
    assert sol.moment_residual_Nm <= 1e-8 * sol.load_N * GEO.pad_size_m
    assert sol.inlet_fill_fraction < 1.0
    assert sol.flow_m3_s == pytest.approx(supply.flow_m3_s, rel=1e-8)
    assert sol.film_pivot_m < flooded.film_pivot_m and sol.T_max_K > flooded.T_max_K
    assert sol.wetted_arc_rad < GEO.pad_angle_rad
    # the THD energy balance still closes with the starved oil flow
    assert sol.heat_carried_W == pytest.approx(sol.power_loss_W, rel=1e-6)


def test_isoviscous_starved_pad_is_self_similar_in_the_load():
    """Isoviscous laminar Reynolds: at a fixed supply fraction of the flooded demand the
    load-driven starved pad is one solution scaled in the film, h ∝ W^(−1/2) (W ∝ μUL²B/h²,
    Q ∝ U h), with the same inlet fill fraction and film shape. A strongly starved cold start
    (30 % of the demand) must land on that branch at every load, not on a filled film."""
    geo = build_pad_geometry("decamillo-2")
    sols = []
    for load in (1666.0, 5000.0):
        flooded = solve_pad_load(geo, OIL, load_N=load, options=ISOTHERMAL, **RUN)
        sols.append(solve_pad_load(geo, OIL, load_N=load, options=ISOTHERMAL,
                                   supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=0.3 * flooded.flow_m3_s), **RUN))
    a, b = sols
    assert a.inlet_fill_fraction < 1.0 and b.inlet_fill_fraction < 1.0
    assert b.film_pivot_m / a.film_pivot_m == pytest.approx(math.sqrt(1666.0 / 5000.0), rel=1e-7)
    assert b.inlet_fill_fraction == pytest.approx(a.inlet_fill_fraction, rel=1e-7)
    assert b.pitch_rad / a.pitch_rad == pytest.approx(math.sqrt(1666.0 / 5000.0), rel=1e-6)


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("flow", [-1e-4, float("nan"), float("inf"), "lots"])
def test_bad_supply_flow_is_an_input_error(flow):
    with pytest.raises(InputError) as err:
        OilSupply(inlet_layer="film-fraction", flow_m3_s=flow)
    assert "flow_m3_s" in str(err.value)


def test_bad_supply_types_are_input_errors():
    with pytest.raises(InputError):
        OilSupply(inlet_layer="film-fraction", flow_m3_s=1e-4, per="bearing")
    with pytest.raises(InputError) as err:
        solve_pad_film(GEO, OIL, film_m=60e-6, supply=3.0, **RUN)
    assert err.value.field == "supply"


def test_no_oil_is_a_film_closure_naming_the_flow():
    with pytest.raises(FilmClosureError) as err:
        solve_pad_film(GEO, OIL, film_m=60e-6, options=ISOTHERMAL, supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=0.0), **RUN)
    assert err.value.what == "supply_flow_m3_s"


def test_supply_too_small_for_the_load_is_a_film_closure_naming_the_flow():
    flooded = solve_pad_load(GEO, OIL, load_N=1666.0, options=ISOTHERMAL, **RUN)
    with pytest.raises(FilmClosureError) as err:
        solve_pad_load(GEO, OIL, load_N=1666.0, options=ISOTHERMAL,
                       supply=OilSupply(inlet_layer="film-fraction", flow_m3_s=0.1 * flooded.flow_m3_s), **RUN)
    assert err.value.what == "supply_flow_m3_s"
    assert err.value.value == pytest.approx(0.1 * flooded.flow_m3_s)


# ----------------------------------------------------------------------------- outputs
def test_side_supply_is_shared_over_the_pads_and_dataset_has_units(starved, tmp_path):
    flooded, sol, supply, tilt = starved
    side = OilSupply(inlet_layer="film-fraction", flow_m3_s=supply.flow_m3_s * GEO.n_pads, per="side")
    same = solve_pad_film(GEO, OIL, film_m=60e-6, options=ISOTHERMAL, tilt=tilt, supply=side, **RUN)
    assert same.load_N == pytest.approx(sol.load_N, rel=1e-12)
    assert same.supply_flow_m3_s == pytest.approx(supply.flow_m3_s, rel=1e-12)
    ds = sol.to_dataset()
    for name, unit in (("flow_demand_m3_s", "m3/s"), ("inlet_fill_fraction", "1"),
                       ("supply_flow_m3_s", "m3/s"), ("wetted_arc_rad", "rad"),
                       ("side_flow_m3_s", "m3/s"), ("film_fraction", "1")):
        assert ds[name].attrs["units"] == unit
    assert "supply_flow_m3_s" not in flooded.to_dataset()
    from thrustdyn.netcdf import load_dataset, save_dataset
    save_dataset(ds, tmp_path / "pad.nc")
    back = load_dataset(tmp_path / "pad.nc")
    assert float(back["inlet_fill_fraction"]) == pytest.approx(sol.inlet_fill_fraction)


def test_flow_units_round_trip():
    assert l_min_to_m3_s(60.0) == pytest.approx(1e-3)
    assert m3_s_to_l_min(1e-3) == pytest.approx(60.0)
    assert m3_s_to_l_min(l_min_to_m3_s(270.0)) == pytest.approx(270.0)


def test_starved_linearised_coefficients_match_finite_differences(starved):
    from thrustdyn.pad import pad_dynamic_coefficients

    flooded, sol, supply, tilt = starved
    k, c = pad_dynamic_coefficients(GEO, OIL, sol, ISOTHERMAL)
    common = dict(options=ISOTHERMAL, supply=supply, **RUN)
    dh = 1e-6 * 60e-6  # small: a larger step moves the meniscus across a node (a kink)
    w = [solve_pad_film(GEO, OIL, film_m=60e-6 + s * dh, tilt=tilt, **common).load_N for s in (1, -1)]
    assert k[0, 0] == pytest.approx(-(w[0] - w[1]) / (2 * dh), rel=1e-3)
    da = 1e-6 * tilt[0]
    m = [solve_pad_film(GEO, OIL, film_m=60e-6, tilt=(tilt[0] + s * da, tilt[1]), **common).load_N
         for s in (1, -1)]
    assert k[0, 1] == pytest.approx(-(m[0] - m[1]) / (2 * da), rel=1e-3)
    v = 1e-8  # squeeze velocity [m/s]: the stored film content θ·∂h/∂t included
    ws = [solve_pad_film(GEO, OIL, film_m=60e-6, tilt=tilt, squeeze_velocity_m_s=s * v, **common).load_N
          for s in (1, -1)]
    assert c[0, 0] == pytest.approx(-(ws[0] - ws[1]) / (2 * v), rel=1e-3)
    assert sol.squeeze_coefficient_N_s_m == pytest.approx(c[0, 0], rel=1e-9)
    # starvation changes the coefficients (the check can fail on a flooded linearisation)
    k_fl, _ = pad_dynamic_coefficients(GEO, OIL, flooded, ISOTHERMAL)
    assert abs(k[0, 0] / k_fl[0, 0] - 1.0) > 0.05
