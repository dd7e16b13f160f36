"""Energy equation (THD), flow regime, outputs."""

import numpy as np
import pytest

from thrustdyn.netcdf import load_dataset, save_dataset
from thrustdyn.lubricant import Lubricant
from thrustdyn.pad import PadSolverOptions, pad_grid, solve_pad_film, solve_pad_load
from thrustdyn.case import build_lubricant, build_pad_geometry

GEO = build_pad_geometry("decamillo-1")
VG32 = build_lubricant("ISO VG32")
OMEGA, T_IN = 1466.1, 328.15
RUN = dict(speed_rad_s=OMEGA, inlet_temperature_K=T_IN)


@pytest.fixture(scope="module")
def nominal():
    """The paper's Fig. 8 point: bearing #1, side load 10 kN shared by 6 pads, 14000 rpm, 55 °C."""
    return solve_pad_load(GEO, VG32, load_N=10e3 / 6, **RUN)


def test_adiabatic_energy_balance(nominal):
    # enthalpy carried out by the oil vs shear power on the collar, computed from τ·U (a
    # different integrand than the dissipation Φ that heats the oil): equal to discretisation
    s = nominal
    assert s.heat_carried_W == pytest.approx(s.collar_shear_power_W, rel=0.01)
    assert s.heat_carried_W == pytest.approx(s.power_loss_W, rel=1e-9)  # by construction
    # the mixed outlet temperature is consistent with ρ c_p Q ΔT = P
    assert s.T_max_K > s.T_mean_outlet_K > T_IN


def test_adiabatic_energy_balance_with_cavitation():
    grid = pad_grid(GEO, PadSolverOptions())
    wave = 10e-6 * np.sin(3 * np.pi * grid.theta2d / GEO.pad_angle_rad)
    s = solve_pad_film(GEO, VG32, film_m=40e-6, tilt=(2e-4, 0.0), film_offset_m=wave, **RUN)
    assert s.cavitated.sum() > 10
    assert s.heat_carried_W == pytest.approx(s.collar_shear_power_W, rel=0.01)


def test_constant_viscosity_thd_reproduces_isothermal():
    oil = Lubricant(name="const", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=0.0155)
    thd = solve_pad_film(GEO, oil, film_m=50e-6, options=PadSolverOptions(thermal=True), **RUN)
    iso = solve_pad_film(GEO, oil, film_m=50e-6, options=PadSolverOptions(thermal=False), **RUN)
    assert thd.T_max_K > T_IN + 1.0  # the energy equation did run
    assert thd.load_N == pytest.approx(iso.load_N, rel=1e-10)
    assert thd.pitch_rad == pytest.approx(iso.pitch_rad, rel=1e-8)
    np.testing.assert_allclose(thd.pressure_Pa, iso.pressure_Pa, rtol=0, atol=1e-9 * iso.p_max_Pa)


def test_frozen_temperature_field_replaces_energy_equation(nominal):
    s = solve_pad_film(GEO, VG32, film_m=nominal.film_pivot_m, temperature_field_K=nominal.temperature_K, **RUN)
    assert s.load_N == pytest.approx(nominal.load_N, rel=1e-6)
    np.testing.assert_array_equal(s.temperature_K, nominal.temperature_K)


@pytest.mark.parametrize("thermal", [False, True])
def test_hotter_inlet_less_load_faster_more(thermal):
    opts = PadSolverOptions(thermal=thermal)
    loads = {
        (t, w): solve_pad_film(GEO, VG32, film_m=60e-6, speed_rad_s=w, inlet_temperature_K=t, options=opts).load_N
        for t, w in [(318.15, OMEGA), (348.15, OMEGA), (318.15, 0.5 * OMEGA)]
    }
    assert loads[(348.15, OMEGA)] < loads[(318.15, OMEGA)]
    assert loads[(318.15, OMEGA)] > loads[(318.15, 0.5 * OMEGA)]


def test_thd_carries_less_than_isothermal_and_carry_over_heats():
    iso = solve_pad_film(GEO, VG32, film_m=50e-6, options=PadSolverOptions(thermal=False), **RUN)
    thd = solve_pad_film(GEO, VG32, film_m=50e-6, **RUN)
    hot = solve_pad_film(GEO, VG32, film_m=50e-6, options=PadSolverOptions(carry_over=0.5), **RUN)
    assert thd.load_N < iso.load_N
    assert hot.T_max_K > thd.T_max_K and hot.load_N < thd.load_N
    # with carry-over the leading-edge oil is T_in + k (T_out − T_in)
    t_le = float(np.mean(hot.temperature_K[:, 0]))
    assert T_IN < t_le < hot.T_mean_outlet_K


def test_temperature_is_upwinded_and_bounded(nominal):
    t = nominal.temperature_K
    assert t.min() >= T_IN - 1e-9
    # adiabatic film heats along the flow: the mean temperature rises from leading to trailing edge
    assert np.all(np.diff(t.mean(axis=0)) > 0)


def test_reynolds_number_map_and_turbulent_option(nominal):
    s = nominal
    rho = float(VG32.density_kg_m3(T_IN))
    expected = rho * OMEGA * s.r_m[:, None] * s.film_m / s.viscosity_Pa_s
    np.testing.assert_allclose(s.reynolds, expected, rtol=1e-12)
    assert s.Re_max == pytest.approx(expected.max())
    # below the onset the turbulent option changes nothing
    opts = PadSolverOptions(thermal=False)
    lam = solve_pad_film(GEO, VG32, film_m=20e-6, options=opts, **RUN)
    assert lam.Re_max < 1000
    turb = solve_pad_film(GEO, VG32, film_m=20e-6, options=opts.model_copy(update={"turbulent": True}), **RUN)
    assert turb.load_N == pytest.approx(lam.load_N, rel=1e-12)
    # above it, turbulence stiffens the film (Ng–Pan k > 12) and raises the shear loss
    lam2 = solve_pad_film(GEO, VG32, film_m=150e-6, options=opts, **RUN)
    turb2 = solve_pad_film(GEO, VG32, film_m=150e-6, options=opts.model_copy(update={"turbulent": True}), **RUN)
    assert lam2.Re_max > 2000
    assert turb2.load_N > lam2.load_N and turb2.power_loss_W > lam2.power_loss_W
    assert turb2.moment_residual_Nm < 1e-8 * turb2.load_N * GEO.pad_size_m


def test_leading_edge_temperature_is_the_inlet_temperature():
    # the LEG feeds oil at T_in: the leading-edge nodes (half cells, heated over Δθ/2) tend to
    # T_in at first order as the grid is refined, while the trailing edge stays hot
    excess, outlet = [], []
    for m in (1, 2, 4):
        opts = PadSolverOptions(n_r=5 * m + 1, n_theta=10 * m + 1)
        s = solve_pad_film(GEO, VG32, film_m=60e-6, options=opts, **RUN)
        excess.append(float(np.max(s.temperature_K[:, 0] - T_IN)))
        outlet.append(s.T_mean_outlet_K - T_IN)
    assert excess[0] > excess[1] > excess[2] > 0.0
    assert excess[1] / excess[2] == pytest.approx(2.0, rel=0.1)
    assert excess[2] < 0.02 * outlet[2]


def test_turbulent_film_is_off_by_default_and_criterion_stated():
    from thrustdyn.pad.turbulence import turbulent_coefficients

    opts = PadSolverOptions()
    assert opts.turbulent is False and opts.thermal is True
    assert (opts.turbulence_onset_reynolds, opts.turbulence_full_reynolds) == (1000.0, 2000.0)
    # the criterion: laminar coefficients up to the onset, the full Ng–Pan ones from 2000 on
    k_r, k_t, shear = turbulent_coefficients(np.array([500.0, 1000.0, 1500.0, 2000.0, 4000.0]))
    np.testing.assert_array_equal(k_t[:2], 12.0)
    np.testing.assert_array_equal(shear[:2], 1.0)
    assert k_t[2] == pytest.approx(12.0 + 0.5 * 0.0136 * 1500.0**0.90)
    assert k_t[4] == pytest.approx(12.0 + 0.0136 * 4000.0**0.90)
    assert k_r[4] == pytest.approx(12.0 + 0.0043 * 4000.0**0.96)
    assert shear[4] == pytest.approx(1.0 + 0.0012 * 4000.0**0.94)


def test_dataset_units_and_netcdf_round_trip(nominal, tmp_path):
    ds = nominal.to_dataset()
    for name in ("pressure", "film", "temperature", "reynolds", "viscosity", "cavitated"):
        assert "units" in ds[name].attrs and ds[name].dims == ("r", "theta")
    # every scalar the issue asks for, with a unit
    for name in ("load_N", "film_pivot_m", "h_min_m", "h_max_m", "p_max_Pa", "T_max_K", "Re_max",
                 "pitch_rad", "roll_rad", "power_loss_W", "flow_m3_s"):
        assert ds[name].ndim == 0 and "units" in ds[name].attrs, name
        assert np.isfinite(float(ds[name])), name
    assert float(ds["T_max_K"]) == pytest.approx(float(ds["temperature"].max()))
    assert float(ds["Re_max"]) == pytest.approx(float(ds["reynolds"].max()))
    assert float(ds["p_max_Pa"]) == pytest.approx(float(ds["pressure"].max()))
    assert float(ds["h_min_m"]) == pytest.approx(float(ds["film"].min()))
    assert ds["pressure"].dims == ("r", "theta") and ds["r"].attrs["units"] == "m"
    back = load_dataset(save_dataset(ds, tmp_path / "pad.nc"))
    np.testing.assert_array_equal(back["pressure"].values, nominal.pressure_Pa)
    assert float(back["load_N"]) == nominal.load_N
    assert bool(back.attrs["thermal"]) is True
    assert np.all(np.isfinite(back["temperature"].values))


def test_thd_coupling_non_convergence_raises_with_residual():
    from thrustdyn.errors import ConvergenceError

    with pytest.raises(ConvergenceError, match="THD") as info:
        solve_pad_film(GEO, VG32, film_m=50e-6, options=PadSolverOptions(max_coupling_iterations=2), **RUN)
    assert info.value.residual > info.value.tolerance


def test_energy_scheme_is_second_order_and_monotone():
    # observed order of the THD load on 3 grids: above 1.5 (first-order upwind gives ≈ 1)
    loads = []
    for m in (1, 2, 4):
        opts = PadSolverOptions(n_r=10 * m + 1, n_theta=15 * m + 1)
        loads.append(solve_pad_film(GEO, VG32, film_m=100e-6, options=opts, **RUN).load_N)
    order = np.log2((loads[1] - loads[0]) / (loads[2] - loads[1]))
    assert order > 1.5


def test_options_from_a_case_dict_are_validated():
    from thrustdyn.errors import InputError

    assert PadSolverOptions(**{"n_r": 31, "thermal": False}).n_r == 31
    with pytest.raises(InputError, match="n_theta"):
        PadSolverOptions(**{"n_theta": "many"})
    with pytest.raises(InputError, match="carry_over"):
        PadSolverOptions(carry_over=1.5)


def test_wide_pad_temperature_matches_one_dimensional_adiabatic_slider():
    # Infinite plane slider, constant μ: ρ c_p q dT/dx = Φ(x), q = U h*/2, h* = 2 h1 h2/(h1 + h2),
    # Φ = μU²/h + h³ p'²/(12μ), p' = 6μU (h − h*)/h³: T(x) by quadrature, independent of the solver.
    import math

    from thrustdyn.pad import PadGeometry

    mu, r_mid, length, h2, k, omega = 0.02, 100.0, 0.05, 50e-6, 2.0, 2.0
    oil = Lubricant(name="const", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=mu)
    beta, width = length / r_mid, 10 * length
    geo = PadGeometry(n_pads=1, inner_radius_m=r_mid - width / 2, outer_radius_m=r_mid + width / 2,
                      pad_angle_deg=math.degrees(beta), pivot_offset=0.5)
    pitch = (k - 1.0) * h2 / (2.0 * r_mid * math.sin(beta / 2))
    hp = h2 + pitch * r_mid * math.sin(beta / 2)
    sol = solve_pad_film(geo, oil, film_m=hp, speed_rad_s=omega, inlet_temperature_K=300.0, tilt=(pitch, 0.0),
                         options=PadSolverOptions(n_r=41, n_theta=61))
    u = omega * r_mid
    x = np.linspace(0.0, length, 20001)
    h = h2 * (1 + (k - 1) * (1 - x / length))
    h_star = 2 * k * h2 / (k + 1)
    phi = mu * u**2 / h + h**3 * (6 * mu * u * (h - h_star) / h**3) ** 2 / (12 * mu)
    rho_cp = float(oil.density_kg_m3(300.0)) * oil.specific_heat_J_kgK
    rise = np.concatenate([[0.0], np.cumsum(0.5 * (phi[1:] + phi[:-1]) * np.diff(x))]) / (rho_cp * u * h_star / 2)
    expected = np.interp(sol.theta_rad * r_mid, x, rise)
    i = sol.r_m.size // 2
    assert expected[-1] > 5.0  # a real heating, not a trivial one
    # past the first cells (the inlet half cell is first order) the profile is within 0.5 %,
    # and the outlet temperature within 0.1 %
    far = sol.theta_rad >= 0.1 * beta
    np.testing.assert_allclose(sol.temperature_K[i, far] - 300.0, expected[far], rtol=5e-3)
    assert sol.temperature_K[i, -1] - 300.0 == pytest.approx(expected[-1], rel=1e-3)


def test_wall_heat_transfer_cools_and_balances():
    adiabatic = solve_pad_film(GEO, VG32, film_m=50e-6, **RUN)
    cooled = solve_pad_film(GEO, VG32, film_m=50e-6, options=PadSolverOptions(wall_heat_transfer_W_m2K=2000.0), **RUN)
    assert adiabatic.wall_heat_W == 0.0 and cooled.wall_heat_W > 0.0
    assert cooled.T_max_K < adiabatic.T_max_K and cooled.load_N > adiabatic.load_N
    # oil enthalpy rise + heat to the walls = dissipation (by construction), ≈ collar shear power
    assert cooled.heat_carried_W + cooled.wall_heat_W == pytest.approx(cooled.power_loss_W, rel=1e-9)
    assert cooled.heat_carried_W + cooled.wall_heat_W == pytest.approx(cooled.collar_shear_power_W, rel=0.01)


def test_default_grid_is_grid_converged_to_one_percent():
    # THD load at the nominal film on the default grid vs Richardson from 2x and 4x grids
    loads = []
    for m in (1, 2, 4):
        opts = PadSolverOptions(n_r=20 * m + 1, n_theta=30 * m + 1)
        loads.append(solve_pad_film(GEO, VG32, film_m=60e-6, options=opts, **RUN).load_N)
    order = np.log2((loads[1] - loads[0]) / (loads[2] - loads[1]))
    extrapolated = loads[2] + (loads[2] - loads[1]) / (2 ** min(order, 2.0) - 1)
    assert abs(loads[0] / extrapolated - 1) < 0.01


def test_turbulent_log_slopes_match_finite_differences():
    from thrustdyn.pad.turbulence import turbulent_coefficients, turbulent_log_slopes

    re = np.array([500.0, 1200.0, 1700.0, 3000.0, 8000.0])
    s_r, s_t = turbulent_log_slopes(re)
    d = 1e-6
    k_hi, k_lo = turbulent_coefficients(re * (1 + d)), turbulent_coefficients(re * (1 - d))
    fd_r = (np.log(k_hi[0]) - np.log(k_lo[0])) / (np.log1p(d) - np.log1p(-d))
    fd_t = (np.log(k_hi[1]) - np.log(k_lo[1])) / (np.log1p(d) - np.log1p(-d))
    np.testing.assert_allclose(s_r, fd_r, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(s_t, fd_t, rtol=1e-6, atol=1e-12)
    assert s_t[0] == 0.0 and s_t[-1] > 0.5
