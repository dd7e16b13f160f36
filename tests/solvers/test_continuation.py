"""Pseudo-arclength frequency response: folds, branches, stability layout, failures."""

import numpy as np
import pytest

from support.hb_systems import Duffing, LinearWithStop
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.netcdf import load_dataset, save_dataset
from thrustdyn.solvers.continuation import bistable_intervals, frequency_response
from thrustdyn.solvers.harmonic_balance import solve_hb


@pytest.fixture(scope="module")
def frf7():
    return frequency_response(Duffing(), (0.5, 1.6), harmonics=7)


def test_branch_covers_the_range_through_both_folds(frf7):
    r = frf7
    assert r.success, r.message
    assert r.omega_rad_s[0] == pytest.approx(0.5) and r.omega_rad_s[-1] == pytest.approx(1.6)
    assert len(r.folds) == 2
    # three solutions coexist between the folds: count the crossings of a vertical line
    w = 1.2
    crossings = np.sum(np.diff(np.sign(r.omega_rad_s - w)) != 0)
    assert crossings == 3


def test_points_between_folds_unstable_others_stable(frf7):
    r = frf7
    i1, i2 = (f.index for f in r.folds)
    inside = np.arange(i1 + 1, i2)
    outside = np.r_[np.arange(0, i1), np.arange(i2 + 1, r.n_points)]
    assert inside.size > 3 and outside.size > 10
    assert not r.stable[inside].any()
    assert r.stable[outside].all()
    # at a fold one multiplier crosses +1 (a real multiplier, not a Neimark–Sacker pair)
    for f in r.folds:
        rho = r.multipliers[f.index]
        k = np.argmax(np.abs(rho))
        assert abs(rho[k] - 1.0) < 1e-5


def test_bistable_interval_is_between_the_folds(frf7):
    (lo, hi), = frf7.bistable_intervals
    f_down, f_up = frf7.folds
    assert lo == pytest.approx(f_up.omega_rad_s, abs=1e-12)
    assert hi == pytest.approx(f_down.omega_rad_s, abs=1e-12)


def test_bistable_interval_logic_on_a_synthetic_branch():
    omega = np.array([1.0, 2.0, 3.0, 2.5, 1.5, 2.0, 4.0])
    stable = np.array([1, 1, 0, 0, 0, 1, 1], bool)
    fold = np.array([0, 0, 1, 0, 1, 0, 0], bool)
    assert bistable_intervals(omega, stable, fold) == ((1.5, 3.0),)


def test_dataset_round_trip(frf7, tmp_path):
    ds = frf7.to_dataset()
    assert ds["amplitude"].attrs["units"] == "m" and ds["frequency"].attrs["units"] == "Hz"
    back = load_dataset(save_dataset(ds, tmp_path / "frf.nc"))
    np.testing.assert_allclose(back["amplitude"].values, frf7.amplitude_m)
    assert back["stable"].dtype == bool


def test_zero_length_or_reversed_range_is_an_input_error():
    with pytest.raises(InputError, match="omega_range"):
        frequency_response(Duffing(), (1.0, 1.0))
    with pytest.raises(InputError, match="omega_range"):
        frequency_response(Duffing(), (1.5, 1.0))


def test_film_closing_branch_is_reported_never_silently_returned():
    """A linear resonance whose amplitude would exceed a stop: the branch ends with a failure,
    and every point returned keeps the gap open."""
    sys = LinearWithStop(stop=1.0, P=0.18)  # peak P/c = 3.6 > 1
    r = frequency_response(sys, (0.5, 1.6), harmonics=3, stability=False)
    assert not r.success and r.message
    assert np.all(r.min_gap_m > 0)
    # checked on a fine grid, independently of the solver's samples and extrema
    from thrustdyn.solvers.harmonic_balance import FourierBasis

    X = np.einsum("jk,pk->pj", FourierBasis(3, 2000).E, r.coefficients_m[:, :, 0])
    assert np.abs(X).max() < 1.0
    assert r.omega_rad_s[-1] < 1.0  # it stopped before the resonance
    with pytest.raises(FilmClosureError):
        solve_hb(sys, 1.0, harmonics=3, q0=np.array([0, 0, 1.5, 0, 0, 0, 0.0]))


def test_every_returned_point_is_a_converged_solution(frf7):
    """Never a silent point: every point (inserted folds included) solves the HB equations to
    the tolerance, and at each fold the Jacobian dR/dq is singular (the fold is located)."""
    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance

    r = frf7
    hb = HarmonicBalance(Duffing(), FourierBasis(r.harmonics, r.n_samples))
    for i in range(r.n_points):
        q, w = r.coefficients_m[i].ravel(), r.omega_rad_s[i]
        R, Jq, _, _ = hb.residual(q, w)
        assert np.linalg.norm(R) <= 1e-9 * hb.force_scale(q, w)
        sv = np.linalg.svd(Jq, compute_uv=False)
        if r.is_fold[i]:
            assert sv[-1] / sv[0] < 1e-9
        elif i in (0, r.n_points - 1):
            assert sv[-1] / sv[0] > 1e-3


def test_non_converged_newton_at_the_start_is_an_error():
    from thrustdyn.errors import ConvergenceError

    with pytest.raises(ConvergenceError):
        frequency_response(Duffing(), (0.5, 1.6), harmonics=7, tol=1e-30)


def test_an_unfinished_branch_is_reported():
    """A point budget too small for the range: success False with the reason, points valid."""
    r = frequency_response(Duffing(), (0.5, 1.6), harmonics=3, max_points=15, stability=False)
    assert not r.success and "max_points" in r.message
    assert r.n_points == 15 and r.omega_rad_s[-1] < 1.6


def test_a_step_that_would_close_a_gap_is_shortened():
    """feasible_step: the largest halving α keeping every sampled gap ≥ 10 % of its value."""
    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, feasible_step

    hb = HarmonicBalance(LinearWithStop(stop=1.0), FourierBasis(3, 28))
    q = np.zeros(7)
    q[1] = 0.5  # x = 0.5 cos τ: gaps 0.5 … 1.5
    dq = np.zeros(7)
    dq[1] = 1.0  # the full step would reach |x| = 1.5 > 1
    alpha = feasible_step(hb, q, dq, 1.0)
    assert alpha == 0.25  # 0.5 + α ≤ 1 − 0.1·0.5 → α ≤ 0.45, halving: 0.25
    g = hb.gaps(hb.positions(q + alpha * dq))
    assert g.min() >= 0.1 * hb.gaps(hb.positions(q)).min()
    assert feasible_step(hb, q, 0.1 * dq, 1.0) == 1.0
    # a Newton from a start that closes the film refuses to start
    with pytest.raises(FilmClosureError):
        solve_hb(LinearWithStop(stop=1.0), 0.5, harmonics=3, q0=2.0 * q + 0.6 * dq)


def test_result_fields_on_a_bearing_law():
    """Frequency, harmonics, amplitude 0-pk and p-p, mean position, min film, stability, folds:
    in the result and its Dataset, each against an independent evaluation of the series."""
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.models.axial.one_mass import OneMassAxialModel
    from thrustdyn.solvers.harmonic_balance import FourierBasis

    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 3e3)
    model = OneMassAxialModel(213.0, (law, law), static_load_N=2000.0, excitation_N=700.0)
    w0 = 2 * np.pi * model.linearised().natural_frequency_Hz
    r = frequency_response(model, (0.6 * w0, 1.6 * w0), harmonics=5)
    dense = FourierBasis(5, 4000)
    X = np.einsum("jk,pk->pj", dense.E, r.coefficients_m[:, :, 0])  # x(τ) on a fine grid
    np.testing.assert_allclose(r.peak_to_peak_m[:, 0], np.ptp(X, axis=1), rtol=1e-6)
    np.testing.assert_allclose(r.amplitude_m[:, 0], np.ptp(X, axis=1) / 2, rtol=1e-6)
    np.testing.assert_allclose(r.mean_m[:, 0], X.mean(axis=1), rtol=1e-12)
    films = np.array([model.films(x[None]).min() for x in X])
    # exact extrema: at most the fine grid's value, and within its O(Δτ²) error of it
    assert np.all(r.min_film_m <= films + 1e-18)
    np.testing.assert_allclose(r.min_film_m, films, atol=1e-10)
    ds = r.to_dataset()
    for name in ("frequency", "coefficients", "amplitude", "peak_to_peak", "mean_position",
                 "min_film", "stable", "max_multiplier", "fold_frequency", "fold_kind",
                 "bistable_low", "bistable_high", "highest_harmonic_ratio"):
        assert name in ds, name
    assert ds.attrs["harmonics"] == 5 and ds.sizes["coefficient"] == 11
    np.testing.assert_allclose(ds["fold_frequency"].values, [f.omega_rad_s / (2 * np.pi) for f in r.folds])
    np.testing.assert_array_equal(ds["stable"].values, r.stable)
    assert ds["fold_kind"].values.tolist() == ["jump-down", "jump-up"]


def test_a_film_closing_between_the_samples_is_caught():
    """x = a·sin(ωt − φ) with a = 1.01 > stop = 1, its phase between two of the 16 AFT samples
    (all samples keep the gap open): the solution is refused, not returned."""
    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance

    w = 0.875
    P = 1.01 * np.hypot(1 - w**2, 0.05 * w)  # steady amplitude 1.01
    sys = LinearWithStop(stop=1.0, P=P)
    z = P / (1 - w**2 + 0.05j * w)
    q = np.array([0.0, z.imag, z.real])  # the exact solution
    hb = HarmonicBalance(sys, FourierBasis(1, 16))
    assert hb.min_gap(hb.positions(q)) > 0.005  # open at every sample
    with pytest.raises(FilmClosureError, match="between its samples"):
        solve_hb(sys, w, harmonics=1, n_samples=16, q0=q)
