"""Banded factorisations of the pad operators against a general sparse solve of the same
matrices (scipy's SuperLU): the Reynolds operator (symmetric, Cholesky) of a real pad, with a
cavitated set, and general 5-point operators (LU), on grids longer in either direction."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.pad import PadSolverOptions, pad_grid
from thrustdyn.pad.banded import BandedCholesky, BandedLU
from thrustdyn.pad.reynolds import assemble, conductances, factorise, flow_factors


def _operator(shape, diag, radial_up, radial_down, theta_up, theta_down):
    n_r, n_t = shape
    idx = np.arange(n_r * n_t).reshape(shape)
    rows = [idx.ravel(), idx[:-1].ravel(), idx[1:].ravel(), idx[:, :-1].ravel(), idx[:, 1:].ravel()]
    cols = [idx.ravel(), idx[1:].ravel(), idx[:-1].ravel(), idx[:, 1:].ravel(), idx[:, :-1].ravel()]
    data = [a.ravel() for a in (diag, radial_up, radial_down, theta_up, theta_down)]
    return sp.csc_matrix((np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(idx.size, idx.size))


@pytest.mark.parametrize("shape", [(21, 31), (31, 21), (6, 6)])
def test_banded_lu_and_cholesky_solve_the_sparse_systems(shape):
    rng = np.random.default_rng(3)
    n_r, n_t = shape
    r_up, r_dn = -rng.random((n_r - 1, n_t)), -rng.random((n_r - 1, n_t))
    t_up, t_dn = -rng.random((n_r, n_t - 1)), -rng.random((n_r, n_t - 1))
    diag = 4.5 + rng.random(shape)
    b = rng.standard_normal((n_r * n_t, 3))
    a = _operator(shape, diag, r_up, r_dn, t_up, t_dn)
    lu = BandedLU(diag, r_up, r_dn, t_up, t_dn)
    np.testing.assert_allclose(lu.solve(b), spla.spsolve(a, b), rtol=1e-10, atol=1e-12)
    s = _operator(shape, diag, r_up, r_up, t_up, t_up)
    chol = BandedCholesky(diag, r_up, t_up)
    np.testing.assert_allclose(chol.solve(b), spla.spsolve(s, b), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(chol.solve(b[:, 0]), spla.spsolve(s, b[:, 0]), rtol=1e-10,
                               atol=1e-12)


def test_reynolds_factor_is_the_assembled_operator():
    """factorise() (band form) solves the matrix assemble() builds, cavitated nodes included."""
    geo = build_pad_geometry("decamillo-1")
    grid = pad_grid(geo, PadSolverOptions())
    mu = build_lubricant("ISO VG32").dynamic_viscosity_Pa_s(328.15)
    h = 40e-6 + 30e-6 * (1 - grid.theta2d / grid.theta2d.max())
    g_r, g_t = flow_factors(grid, h, np.broadcast_to(mu, h.shape))
    c = conductances(grid, g_r, g_t)
    free = grid.interior.copy()
    free[grid.shape[0] // 2, -4:-1] = False  # a few cavitated nodes
    b = np.random.default_rng(0).standard_normal(grid.shape).ravel()
    x = factorise(grid, c, free).solve(b)
    ref = spla.spsolve(assemble(grid, c, free), b)
    np.testing.assert_allclose(x, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("factor", ["DownstreamColumnsLU", "ColumnBandLU"])
@pytest.mark.parametrize("shape", [(21, 31), (31, 21), (6, 6), (41, 61)])
def test_column_sweep_solves_the_sparse_system_without_reverse_circumferential_couplings(shape,
                                                                                        factor):
    import thrustdyn.pad.banded as banded

    DownstreamColumnsLU = getattr(banded, factor)

    rng = np.random.default_rng(5)
    n_r, n_t = shape
    r_up, r_dn = -rng.random((n_r - 1, n_t)), -rng.random((n_r - 1, n_t))
    t_dn = -rng.random((n_r, n_t - 1))
    diag = 0.5 + 3.0 * rng.random(shape)  # not diagonally dominant everywhere: pivoting used
    A = _operator(shape, diag, r_up, r_dn, np.zeros((n_r, n_t - 1)), t_dn)
    b = rng.standard_normal((n_r * n_t, 2))
    expected = spla.splu(A).solve(b)
    sweep = DownstreamColumnsLU(diag, r_up, r_dn, t_dn)
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(sweep.solve(b) - expected)) <= 1e-11 * scale
    assert np.max(np.abs(sweep.solve(b[:, 0]) - expected[:, 0])) <= 1e-11 * scale


def _spy_on(monkeypatch, module, name: str) -> list:
    """Replace ``module.<name>`` by a wrapper that records each call (the list returned)."""
    used = []
    real = getattr(module, name)

    def spy(*args):
        used.append(True)
        return real(*args)

    monkeypatch.setattr(module, name, spy)
    return used


def test_a_fine_grid_energy_solve_sweeps_columns_and_matches_the_band_lu(monkeypatch):
    # the THD pad on a grid wide enough for the column sweep gives the band LU's answer (the
    # sweep's threshold lowered to a 29 x 43 grid: the same code path, a cheaper test)
    import thrustdyn.pad.energy as energy
    from thrustdyn.pad import solve_pad_film
    from thrustdyn.units import celsius_to_kelvin, rpm_to_rad_s

    geometry, oil = build_pad_geometry("decamillo-1"), build_lubricant("ISO VG32")
    n = 29
    monkeypatch.setattr(energy, "COLUMN_SWEEP_MIN_BAND", n)
    options = PadSolverOptions(n_r=n, n_theta=n + 14)
    run = dict(speed_rad_s=rpm_to_rad_s(14000.0), inlet_temperature_K=celsius_to_kelvin(55.0))
    used = _spy_on(monkeypatch, energy, "DownstreamColumnsLU")
    swept = solve_pad_film(geometry, oil, film_m=60e-6, options=options, **run)
    assert used

    def band_lu(diag, r_up, r_dn, t_dn):  # the same operator, by the general band LU
        return energy.BandedLU(diag, r_up, r_dn, np.zeros_like(t_dn), t_dn)

    monkeypatch.setattr(energy, "DownstreamColumnsLU", band_lu)
    banded = solve_pad_film(geometry, oil, film_m=60e-6, options=options, **run)
    assert swept.load_N == pytest.approx(banded.load_N, rel=1e-11)
    np.testing.assert_allclose(swept.temperature_K, banded.temperature_K, rtol=1e-12)

    # the real threshold: that grid's operator factored as the column band (afresh per energy
    # solve, no reuse by defect correction), the same pad to the THD tolerance
    monkeypatch.undo()
    assert n < energy.COLUMN_SWEEP_MIN_BAND
    used_band = _spy_on(monkeypatch, energy, "ColumnBandLU")
    column_band = solve_pad_film(geometry, oil, film_m=60e-6, options=options, **run)
    assert used_band
    assert column_band.load_N == pytest.approx(banded.load_N, rel=1e-9)
    np.testing.assert_allclose(column_band.temperature_K, banded.temperature_K, rtol=0.0,
                               atol=options.temperature_tolerance_K)


@pytest.mark.parametrize("shape", [(21, 31), (6, 6), (28, 9)])
def test_column_band_without_row_swaps_solves_by_two_triangular_sweeps(shape):
    # diagonally dominant rows and columns as on an upwind energy operator of a film that
    # conserves mass (the diagonal holds the inflow, equal to the outflow): no row swapped, the
    # solve is the two band triangular sweeps; against SuperLU
    from thrustdyn.pad.banded import ColumnBandLU

    rng = np.random.default_rng(7)
    n_r, n_t = shape
    r_up, r_dn = -rng.random((n_r - 1, n_t)), -rng.random((n_r - 1, n_t))
    t_dn = -rng.random((n_r, n_t - 1))
    inflow, outflow = np.zeros(shape), np.zeros(shape)
    inflow[:-1, :] -= r_up
    inflow[1:, :] -= r_dn
    inflow[:, 1:] -= t_dn
    outflow[1:, :] -= r_up
    outflow[:-1, :] -= r_dn
    outflow[:, :-1] -= t_dn
    diag = np.maximum(inflow, outflow) * (1.0 + 0.01 * rng.random(shape)) + 1e-3
    A = _operator(shape, diag, r_up, r_dn, np.zeros((n_r, n_t - 1)), t_dn)
    b = rng.standard_normal(n_r * n_t)
    lu = ColumnBandLU(diag, r_up, r_dn, t_dn)
    assert lu._triangles is not None
    expected = spla.splu(A).solve(b)
    assert np.max(np.abs(lu.solve(b) - expected)) <= 1e-10 * np.max(np.abs(expected))
