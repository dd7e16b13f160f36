"""Every solver result read back from its NetCDF file: to_dataset -> save_dataset ->
load_dataset -> from_dataset gives the result computed (what the plots and the resumed studies
rely on: they read results, never the studies' views of them)."""

from __future__ import annotations

import numpy as np
import pytest

from support.hb_systems import Duffing
from support.round_trip import assert_same_result, round_trip
from thrustdyn.solvers.backbone import backbone
from thrustdyn.solvers.continuation import FrequencyResponse, frequency_response
from thrustdyn.solvers.fold_continuation import fold_curve
from thrustdyn.solvers.harmonic_balance import solve_hb
from thrustdyn.solvers.time_integration import (
    SineExcitation, integrate, stepped_sine,
)

UNIT_ROUNDOFF = 4e-16  # a frequency through Hz and back (2π·(ω/2π)): one rounding each way


@pytest.fixture(scope="module")
def duffing_response():
    """A Duffing response with two folds, a bi-stable interval and a peak (H = 3)."""
    return frequency_response(Duffing(), (0.5, 1.6), harmonics=3)


def test_frequency_response(duffing_response, tmp_path):
    r = duffing_response
    assert len(r.folds) == 2 and r.bistable_intervals and r.peak is not None
    back = round_trip(r, tmp_path)
    # the bi-stable interval ends come back from Hz: to round-off; everything else exactly
    assert_same_result(r.bistable_intervals, back.bistable_intervals, rtol=UNIT_ROUNDOFF)
    assert_same_result(
        r, FrequencyResponse(**{**back.__dict__, "bistable_intervals": r.bistable_intervals}))


def test_frequency_response_of_a_sweep_point_ignores_extra_variables(duffing_response):
    ds = duffing_response.to_dataset()
    ds["natural_frequency"] = ("mode", np.array([0.16]), {"units": "Hz"})
    assert_same_result(FrequencyResponse.from_dataset(ds),
                       FrequencyResponse.from_dataset(duffing_response.to_dataset()))


def test_hb_solution(tmp_path):
    sol = solve_hb(Duffing(), 1.2, harmonics=5)
    assert_same_result(sol, round_trip(sol, tmp_path))


def test_backbone(tmp_path):
    b = backbone(Duffing(), np.array([0.2, 0.5, 1.0]), harmonics=5)
    assert_same_result(b, round_trip(b, tmp_path))


def test_fold_curve(duffing_response, tmp_path):
    r = frequency_response(Duffing(), (0.5, 1.6), harmonics=1)
    f = r.folds[1]
    fc = fold_curve(lambda P: Duffing(P=P), 0.18, f.omega_rad_s, f.coefficients_m, (0.005, 0.3),
                    omega_range=(0.5, 2.0), harmonics=1, n_samples=r.n_samples,
                    parameter_values=(0.12,), parameter_name="forcing", parameter_units="N")
    assert fc.cusp is not None and fc.hits
    assert_same_result(fc, round_trip(fc, tmp_path))


def test_time_response_with_and_without_films(tmp_path):
    from support.hb_systems import LinearWithStop

    r = integrate(Duffing(P=0.3), (0.0, 5.0), SineExcitation(1.2), x0=np.zeros(1),
                  t_eval=np.linspace(0.0, 5.0, 11))
    assert r.min_film_m is None
    assert_same_result(r, round_trip(r, tmp_path, "a.nc"))
    s = LinearWithStop(stop=2.0, P=0.3)
    s.films = s.gaps  # a system with films: min_film_m is stored and read back
    r = integrate(s, (0.0, 5.0), SineExcitation(1.2), x0=np.zeros(1))
    assert r.min_film_m is not None
    assert_same_result(r, round_trip(r, tmp_path, "b.nc"))


def test_stepped_sine(tmp_path):
    res = stepped_sine(Duffing(P=0.3), np.array([1.0, 1.3]), settle_cycles=5, measure_cycles=2,
                       rel_tol=1e-2)
    assert_same_result(res, round_trip(res, tmp_path))
