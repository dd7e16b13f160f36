"""Warm starts of the mass-conserving film's active sets (pad/cavitation.py) and the bordered
solve's uncoupled border: only the path changes, never the film.

The active-set method ends with one solve on the final sets, so a film reached from a warm
start equals the cold one bit for bit when both end on the same sets; the starved rows of a
uniform-thickness layer carried from the last film (solver._starved_rows) cut the active-set
steps of the next film (they were restarted from the gap test h_le > h_in each time).
"""

import numpy as np
import pytest

from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.pad import OilSupply, PadSolverOptions, pad_grid, solve_pad_load
from thrustdyn.pad.banded import BandedLU
from thrustdyn.pad.cavitation import _BorderedBand, solve_mass_conserving
from thrustdyn.pad.reynolds import conductances, couette_rhs, flow_factors
from thrustdyn.pad.turbulence import LAMINAR_FLOW_COEFFICIENT
from thrustdyn.units import celsius_to_kelvin, rpm_to_rad_s

GEO = build_pad_geometry("decamillo-1")
OIL = build_lubricant("ISO VG32")
RUN = dict(speed_rad_s=rpm_to_rad_s(14000.0), inlet_temperature_K=celsius_to_kelvin(55.0))
LOAD_N = 10e3 / GEO.n_pads


@pytest.fixture(scope="module")
def starved_film():
    """The benchmark's starved pad (uniform layer, 0.8 of the flooded demand) and its film
    system rebuilt from the solution (isothermal at its own viscosity field)."""
    flooded = solve_pad_load(GEO, OIL, load_N=LOAD_N, **RUN)
    supply = OilSupply(flow_m3_s=0.8 * flooded.flow_m3_s, inlet_layer="uniform-thickness")
    sol = solve_pad_load(GEO, OIL, load_N=LOAD_N, supply=supply, **RUN)
    grid = pad_grid(GEO, PadSolverOptions())
    k = LAMINAR_FLOW_COEFFICIENT
    g_r, g_t = flow_factors(grid, sol.film_m, sol.viscosity_Pa_s, k, k)
    cond, b = conductances(grid, g_r, g_t), couette_rhs(grid, sol.film_m, RUN["speed_rad_s"])
    q = supply.available_per_pad_m3_s(GEO.n_pads, PadSolverOptions().carry_over)
    return sol, grid, cond, b, q


def _solve(starved_film, **warm):
    sol, grid, cond, b, q = starved_film
    return solve_mass_conserving(grid, cond, b, sol.film_m, RUN["speed_rad_s"], 0.0, q,
                                 inlet_layer="uniform-thickness", **warm)


def test_starved_rows_warm_start_gives_the_same_film_in_one_step(starved_film):
    sol = starved_film[0]
    assert 0.0 < sol.inlet_fill_fraction < 1.0  # the case is starved
    cold = _solve(starved_film)
    assert cold.starved_rows.any() and cold.iterations > 1
    warm = _solve(starved_film, contact=cold.contact, starved_rows=cold.starved_rows[1:-1])
    assert warm.iterations == 1  # the sets are the solution's: one solve confirms them
    np.testing.assert_array_equal(warm.pressure_Pa, cold.pressure_Pa)
    np.testing.assert_array_equal(warm.void, cold.void)
    np.testing.assert_array_equal(warm.starved_rows, cold.starved_rows)
    assert warm.inlet_void == cold.inlet_void


def test_a_wrong_rows_warm_start_still_ends_on_the_solution(starved_film):
    cold = _solve(starved_film)
    wrong = ~cold.starved_rows[1:-1]  # every row's state flipped
    warm = _solve(starved_film, contact=cold.contact, starved_rows=wrong)
    np.testing.assert_array_equal(warm.starved_rows, cold.starved_rows)
    np.testing.assert_allclose(warm.pressure_Pa, cold.pressure_Pa, rtol=0,
                               atol=1e-12 * cold.pressure_Pa.max())


def test_uncoupled_border_equals_the_dense_bordered_system():
    """[[A, g], [0, d]] x = (r, r_n): σ = r_n/d, A x = r − g σ (A y = g solved only when r_n
    != 0), against numpy's dense solve of the whole (n + 1) system."""
    rng = np.random.default_rng(3)
    shape = (5, 7)
    n = shape[0] * shape[1]
    diag = 4.0 + rng.random(shape)
    r_up, r_dn = -rng.random((4, 7)), -rng.random((4, 7))
    t_up, t_dn = -rng.random((5, 6)), -rng.random((5, 6))
    g, d = rng.random(n), 1.7
    band = _BorderedBand(BandedLU(diag, r_up, r_dn, t_up, t_dn), g, np.zeros(n), d)
    dense = np.zeros((n + 1, n + 1))
    dense[:n, :n] = np.diag(diag.ravel())
    idx = np.arange(n).reshape(shape)
    dense[idx[:-1].ravel(), idx[1:].ravel()] = r_up.ravel()
    dense[idx[1:].ravel(), idx[:-1].ravel()] = r_dn.ravel()
    dense[idx[:, :-1].ravel(), idx[:, 1:].ravel()] = t_up.ravel()
    dense[idx[:, 1:].ravel(), idx[:, :-1].ravel()] = t_dn.ravel()
    dense[:n, n], dense[n, n] = g, d
    rhs = np.stack([np.append(rng.random(n), 0.0), np.append(rng.random(n), 0.9)], axis=1)
    for k in range(2):
        np.testing.assert_allclose(band.solve(rhs[:, k]), np.linalg.solve(dense, rhs[:, k]),
                                   rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(band.solve(rhs), np.linalg.solve(dense, rhs), rtol=1e-12,
                               atol=1e-12)
