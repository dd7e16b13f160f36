"""The THD coupling's shortcuts (an earlier sweep's upwind factor reused by defect correction,
inexact inner Newton solves far from the fixed point, a chord first step, each sweep's first
film predicted for the new viscosity, a film-driven solve's first temperature step from the
heat balance, sweeps with the shear heating taken implicitly, a warm start's rise scaled to
the new film or load) against the plain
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
    monkeypatch.setattr(solver, "implicit_heating_step", lambda solution, change, slope: change)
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


def _upwind_matrix(operator):
    """The upwind operator (diag, neg_r, pos_r, neg_t, pos_t) as a scipy sparse matrix, from
    the formula of :func:`thrustdyn.pad.energy._apply_upwind`'s docstring."""
    import scipy.sparse as sp

    diag, neg_r, pos_r, neg_t, pos_t = operator
    n_r, n_t = diag.shape
    k = np.arange(n_r * n_t).reshape(n_r, n_t)
    rows = [k, k[:-1, :], k[1:, :], k[:, :-1], k[:, 1:]]
    cols = [k, k[1:, :], k[:-1, :], k[:, 1:], k[:, :-1]]
    vals = [diag, -neg_r, -pos_r, -neg_t, -pos_t]
    return sp.csc_matrix((np.concatenate([v.ravel() for v in vals]),
                          (np.concatenate([r.ravel() for r in rows]),
                           np.concatenate([c.ravel() for c in cols]))), shape=(k.size, k.size))


def test_implicit_heating_step_solves_the_linearised_energy_equation():
    """(A − D) x = A δ, against a sparse LU of the operator assembled by scipy (not by the
    band factor the step uses), on a real film's energy operator."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    sol = solve_pad_film(GEO, OIL, film_m=60e-6, **RUN)
    grid, inputs = _energy_inputs(sol)
    en = energy.solve_energy(grid, **inputs)
    rng = np.random.default_rng(11)
    change = rng.standard_normal(grid.shape)
    pb = solver._problem(GEO, OIL, None, RUN["speed_rad_s"], RUN["inlet_temperature_K"], 0.0,
                         None, None)
    state = solver._evaluate(pb, sol.film_pivot_m, sol.pitch_rad, sol.roll_rad, sol.temperature_K)
    slope = solver._heating_slope(pb, state, en, OIL.viscosity_temperature_slope(sol.temperature_K))
    assert np.all(slope <= 0.0) and np.any(slope < 0.0)  # hotter oil, less shear heating
    step = energy.implicit_heating_step(en, change, slope)
    a = _upwind_matrix(en.upwind_operator)
    expected = spla.splu(a - sp.diags(slope.ravel(), format="csc")).solve(a @ change.ravel())
    np.testing.assert_allclose(step.ravel(), expected, rtol=1e-10,
                               atol=1e-12 * np.abs(expected).max())


def test_implicit_heating_sweeps_keep_the_fixed_point_in_fewer_sweeps(monkeypatch):
    """A warm-started run of films (ratio 1.18, as a side table's) and a load-driven pad: the
    sweeps with the heating implicit reach the plain sweeps' state (the step E(T) − T, under
    the same balance and Anderson) to the THD tolerance, in fewer energy sweeps."""
    sweeps = []
    original_energy = solver._energy

    def counted(*args, **kwargs):
        sweeps[-1] += 1
        return original_energy(*args, **kwargs)

    def run():
        sweeps.append(0)
        out, guess = [], None
        for film in 40e-6 * 1.18 ** np.arange(3):
            guess = solve_pad_film(GEO, OIL, film_m=film, initial_guess=guess, **RUN)
            out.append(guess)
        out.append(solve_pad_load(GEO, OIL, load_N=10e3 / GEO.n_pads, **RUN))
        return out

    monkeypatch.setattr(solver, "_energy", counted)
    fast = run()
    monkeypatch.setattr(solver, "implicit_heating_step", lambda solution, change, slope: change)
    plain = run()
    assert sweeps[0] < sweeps[1]
    for a, b in zip(fast, plain):
        assert a.load_N == pytest.approx(b.load_N, rel=3e-8)
        assert a.pitch_rad == pytest.approx(b.pitch_rad, rel=3e-8)
        np.testing.assert_allclose(a.temperature_K, b.temperature_K, rtol=0, atol=3e-6)


@pytest.mark.parametrize("mode, start, neighbour", [
    ("tilt", 30e-6, 30e-6 * 1.18), ("tilt", 20e-6, 20e-6 / 1.18),
    ("load", 1000.0, 1500.0), ("load", 3000.0, 2000.0)])
def test_warm_start_rise_scaled_to_the_film_or_load_is_near_the_answer(mode, start, neighbour):
    """The first field of a solve warm-started from a neighbouring film (rise ∝ μ/h², the
    viscosity balanced) or load (rise ∝ W) against that solve's converged field (not produced
    by the start): several times closer than the neighbour's own field."""
    pb = solver._problem(GEO, OIL, None, RUN["speed_rad_s"], RUN["inlet_temperature_K"], 0.0,
                         None, None)
    if mode == "tilt":
        guess = solve_pad_film(GEO, OIL, film_m=start, **RUN)
        answer = solve_pad_film(GEO, OIL, film_m=neighbour, **RUN)
        first = solver._warm_start_temperature(pb, mode, neighbour, None, guess)
    else:
        guess = solve_pad_load(GEO, OIL, load_N=start, **RUN)
        answer = solve_pad_load(GEO, OIL, load_N=neighbour, **RUN)
        first = solver._warm_start_temperature(pb, mode, None, neighbour, guess)
    error = np.max(np.abs(first - answer.temperature_K))
    assert error < 0.2 * np.max(np.abs(guess.temperature_K - answer.temperature_K))
    assert first.min() >= RUN["inlet_temperature_K"]


def test_a_starved_pads_warm_started_loads_reach_the_same_state_by_either_path(monkeypatch):
    """A supplied, starved pad (mass-conserving film) walked down in the load from warm
    starts: its sweeps keep the film-driven step and the neighbour's field
    (solver._takes_linearised_sweeps), and the states equal those of the implicit heating
    and the scaled warm start forced on it, to the THD tolerance (a choice of path only)."""
    from thrustdyn.pad import OilSupply

    flooded = solve_pad_load(GEO, OIL, load_N=10e3 / GEO.n_pads, **RUN)
    supply = OilSupply(flow_m3_s=0.8 * flooded.flow_m3_s, inlet_layer="uniform-thickness")
    loads = 10e3 / GEO.n_pads * np.array([1.0, 0.8, 0.64])

    def walk():
        out, guess = [], None
        for load in loads:
            guess = solve_pad_load(GEO, OIL, load_N=load, supply=supply, initial_guess=guess,
                                   **RUN)
            out.append(guess)
        return out

    def problem(supply):
        return solver._problem(GEO, OIL, None, RUN["speed_rad_s"], RUN["inlet_temperature_K"],
                               0.0, None, None, supply)

    assert solver._takes_linearised_sweeps(problem(None))  # a flooded pad keeps them
    assert not solver._takes_linearised_sweeps(problem(supply))
    scaled = []
    original = solver._warm_start_temperature
    monkeypatch.setattr(solver, "_warm_start_temperature",
                        lambda *args: scaled.append(1) or original(*args))
    default = walk()
    assert all(s.inlet_fill_fraction < 1.0 for s in default)  # starved along the walk
    assert not scaled
    monkeypatch.setattr(solver, "_takes_linearised_sweeps", lambda pb: True)
    forced = walk()
    assert scaled  # the other path was taken
    for a, b in zip(default, forced):
        assert a.film_pivot_m == pytest.approx(b.film_pivot_m, rel=3e-8)
        assert a.pitch_rad == pytest.approx(b.pitch_rad, rel=3e-8)
        np.testing.assert_allclose(a.temperature_K, b.temperature_K, rtol=0, atol=3e-6)
