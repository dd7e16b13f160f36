"""The THD coupling's shortcuts (an earlier sweep's upwind factor reused by defect correction,
inexact inner Newton solves far from the fixed point, a chord first step, each sweep's first
film predicted for the new viscosity, a film-driven solve's first temperature step from the
heat balance) against the plain
method: fresh factors, exact Newton at every sweep. Same equations, so the same fields to the
solver's tolerances."""

import numpy as np
import pytest

import thrustdyn.pad.energy as energy
import thrustdyn.pad.solver as solver
from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.pad import pad_grid, PadSolverOptions, solve_pad_film, solve_pad_load
from thrustdyn.pad.reynolds import conductances, flow_factors
from thrustdyn.units import celsius_to_kelvin, rpm_to_rad_s

GEO = build_pad_geometry("decamillo-1")
OIL = build_lubricant("ISO VG32")
RUN = dict(speed_rad_s=rpm_to_rad_s(14000.0), inlet_temperature_K=celsius_to_kelvin(55.0))


def _energy_inputs(sol, film_scale=1.0):
    grid = pad_grid(GEO, PadSolverOptions())
    h = sol.film_m * film_scale
    g_r, g_t = flow_factors(grid, h, sol.viscosity_Pa_s)
    return grid, dict(conductance=conductances(grid, g_r, g_t), pressure_Pa=sol.pressure_Pa,
                      film_m=h, viscosity_Pa_s=sol.viscosity_Pa_s, g_r=g_r, g_theta=g_t,
                      speed_rad_s=RUN["speed_rad_s"], cavitated=sol.cavitated,
                      inlet_temperature_K=RUN["inlet_temperature_K"],
                      rho_cp_J_m3K=1.8e6, tolerance_K=1e-10,
                      initial_temperature_K=np.full(h.shape, RUN["inlet_temperature_K"]))


def test_upwind_operator_product_inverts_its_factor():
    rng = np.random.default_rng(3)
    shape = (7, 9)
    op = (2.0 + rng.random(shape), rng.random((6, 9)), rng.random((6, 9)),
          rng.random((7, 8)), rng.random((7, 8)))
    x = rng.standard_normal(shape)
    b = energy._apply_upwind(op, x)
    np.testing.assert_allclose(energy._upwind_factor(*op).solve(b.ravel()).reshape(shape), x,
                               rtol=1e-12, atol=1e-12)


def test_energy_with_a_reused_factor_equals_a_fresh_solve(monkeypatch):
    sol = solve_pad_film(GEO, OIL, film_m=60e-6, **RUN)
    grid, fresh_inputs = _energy_inputs(sol)
    fresh = energy.solve_energy(grid, **fresh_inputs)
    cache = energy.UpwindFactorCache()
    # the default grid's operator is factored afresh (ColumnBandLU); reuse as on a wider grid
    monkeypatch.setattr(energy, "_column_band", lambda operator: False)
    energy.solve_energy(grid, **_energy_inputs(sol, 1.005)[1], factor_cache=cache)
    primed = cache.operator
    reused = energy.solve_energy(grid, **fresh_inputs, factor_cache=cache)
    assert primed is not None and cache.operator is primed  # the earlier factor served
    np.testing.assert_allclose(reused.temperature_K, fresh.temperature_K, rtol=0, atol=1e-8)
    assert reused.heat_carried_W == pytest.approx(fresh.heat_carried_W, rel=1e-9)


@pytest.mark.parametrize("mode", ["film", "load"])
def test_thd_pad_equals_the_plain_coupling(mode, monkeypatch):
    def solve():
        if mode == "film":
            return solve_pad_film(GEO, OIL, film_m=60e-6, **RUN)
        return solve_pad_load(GEO, OIL, load_N=10e3 / GEO.n_pads, **RUN)

    fast = solve()
    monkeypatch.setattr(energy.UpwindFactorCache, "REUSE_RELATIVE_CHANGE", -1.0)
    monkeypatch.setattr(solver, "INNER_SLACK_PER_K", 0.0)
    monkeypatch.setattr(solver, "INNER_SLACK_FIRST", 0.0)
    monkeypatch.setattr(solver, "CHORD_REDUCTION", 0.0)
    monkeypatch.setattr(solver, "INNER_ENERGY_FRACTION", 1e-2)
    monkeypatch.setattr(solver, "_viscosity_predictor", lambda *args: None)
    monkeypatch.setattr(solver, "_balanced_temperature", lambda *args: None)
    plain = solve()
    # both stop within the THD tolerance (max|ΔT| <= 1e-6 K between sweeps), which moves a
    # film-driven load by ~β·1e-6 K ~ 3e-8 of itself (β ~ 0.03 /K, the viscosity's slope)
    assert fast.load_N == pytest.approx(plain.load_N, rel=3e-8)
    assert fast.film_pivot_m == pytest.approx(plain.film_pivot_m, rel=3e-8)
    assert fast.pitch_rad == pytest.approx(plain.pitch_rad, rel=3e-8)
    np.testing.assert_allclose(fast.temperature_K, plain.temperature_K, rtol=0, atol=2e-6)
    np.testing.assert_allclose(fast.pressure_Pa, plain.pressure_Pa, rtol=3e-8,
                               atol=3e-8 * plain.p_max_Pa)


def test_tvd_correction_by_upstream_index_equals_the_face_by_face_form():
    rng = np.random.default_rng(5)
    f_r, f_t = rng.standard_normal((6, 9)), rng.standard_normal((7, 8))
    f_t[2] = np.abs(f_t[2])  # a row flowing downstream only
    temperature = 330.0 + rng.random((7, 9))
    np.testing.assert_array_equal(energy._TVDCorrection(f_r, f_t)(temperature),
                                  energy._tvd_correction(f_r, f_t, temperature))


def test_viscosity_predictor_lands_near_the_equilibrium_at_the_new_viscosity():
    """Second method: the load-driven equilibrium solved again at the new temperature field
    (a uniform 2 K rise). The predicted unknowns (first order in the viscosity change, from
    the old state's factorisation) remove most of the distance from the old equilibrium."""
    pb = solver._problem(GEO, OIL, None, RUN["speed_rad_s"], RUN["inlet_temperature_K"], 0.0,
                         None, None)
    unk = solver._Unknowns(pb, "load", 1e-4, 10e3 / GEO.n_pads)
    t_old = np.full(pb.grid.shape, RUN["inlet_temperature_K"] + 10.0)
    t_new = t_old + 2.0
    z0 = np.array([np.log(1e-4), *solver._initial_tilt(pb)])
    old, z_old, *_ = solver._newton(pb, unk, z0, t_old, None)
    new, z_new, *_ = solver._newton(pb, unk, z_old, t_new, old.reynolds_solution.contact)
    predicted = solver._viscosity_predictor(pb, unk, z_old, old, unk.jacobian(old),
                                            solver._viscosity(pb, t_new))
    assert np.linalg.norm(z_new - z_old) > 1e-3  # the viscosity change moves the equilibrium
    assert np.linalg.norm(predicted - z_new) < 0.05 * np.linalg.norm(z_new - z_old)


def test_balanced_first_step_is_closer_to_the_fixed_point_than_the_plain_step(monkeypatch):
    """Film-driven cold start (100 µm): the second temperature field from the film's heat
    balance against the plain step E(T_in), both measured from the converged field (not
    produced by either)."""
    steps = []
    original = solver._balanced_temperature

    def spy(pb, temperature, energy_K, inlet_K=None):
        balanced = original(pb, temperature, energy_K, inlet_K)
        steps.append((np.array(balanced), np.array(energy_K)))
        return balanced

    monkeypatch.setattr(solver, "_balanced_temperature", spy)
    sol = solve_pad_film(GEO, OIL, film_m=100e-6, **RUN)
    balanced, plain = steps[0]
    error_balanced = np.max(np.abs(balanced - sol.temperature_K))
    error_plain = np.max(np.abs(plain - sol.temperature_K))
    assert error_balanced < 0.3 * error_plain


def test_balanced_map_keeps_the_fixed_point():
    """Where E(T) = T the balance's rise scale is 1 (s = μ(T_in + R̄)/μ(T̄) with R̄ = T̄ − T_in):
    the balanced map returns the converged field itself."""
    sol = solve_pad_film(GEO, OIL, film_m=20e-6, **RUN)
    pb = solver._problem(GEO, OIL, None, RUN["speed_rad_s"], RUN["inlet_temperature_K"], 0.0,
                         None, None)
    t = sol.temperature_K
    np.testing.assert_allclose(solver._balanced_temperature(pb, t, t), t, rtol=0, atol=1e-9)


def test_balanced_map_removes_the_film_level_response(monkeypatch):
    """Thin film (15 µm, rise ~280 K): the balanced sweeps reach the same state as the plain
    Anderson coupling (within the THD tolerance) in fewer energy sweeps. Second method: the
    plain coupling (balance off), not the balanced path's own output."""
    sweeps = []
    original_energy = solver._energy

    def counted(*args, **kwargs):
        sweeps[-1] += 1
        return original_energy(*args, **kwargs)

    monkeypatch.setattr(solver, "_energy", counted)
    sweeps.append(0)
    fast = solve_pad_film(GEO, OIL, film_m=15e-6, **RUN)
    monkeypatch.setattr(solver, "_balanced_temperature", lambda *args: None)
    sweeps.append(0)
    plain = solve_pad_film(GEO, OIL, film_m=15e-6, **RUN)
    assert sweeps[0] < sweeps[1]
    assert fast.load_N == pytest.approx(plain.load_N, rel=3e-8)
    np.testing.assert_allclose(fast.temperature_K, plain.temperature_K, rtol=0, atol=3e-6)


def test_the_default_grid_factors_each_energy_operator_afresh():
    # no reverse circumferential flow at 21 x 31: the column band's factor is cheaper than
    # the reuse, so the cache keeps nothing and each solve uses its own operator
    sol = solve_pad_film(GEO, OIL, film_m=60e-6, **RUN)
    grid, inputs = _energy_inputs(sol)
    cache = energy.UpwindFactorCache()
    cached = energy.solve_energy(grid, **inputs, factor_cache=cache)
    assert cache.operator is None
    fresh = energy.solve_energy(grid, **inputs)
    np.testing.assert_array_equal(cached.temperature_K, fresh.temperature_K)
