"""Two-parameter fold continuation: the boundary of the bi-stable region and its cusp."""

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from support.hb_systems import Duffing
from support.analytic_bearing import InverseSquareBearing
from thrustdyn.errors import InputError
from thrustdyn.models.axial.one_mass import OneMassAxialModel
from thrustdyn.solvers.continuation import frequency_response
from thrustdyn.solvers.fold_continuation import fold_curve

C, GAMMA = 0.05, 0.1


def closed_form_cusp_forcing():
    """H = 1 Duffing: the forcing P_c at which the two folds of Ω₊(a) merge (d(Ω²)/da ≥ 0
    everywhere below P_c), from the closed-form amplitude equation, independently of HB.

    Along the upper root Ω₊(a) the folds are the zeros of d(Ω₊²)/da; they exist while its
    maximum over a is positive, and merge (the cusp) when that maximum is 0."""
    def max_slope(P):
        D = lambda a: P**2 / a**2 + C**4 / 4 - C**2 - 0.75 * C**2 * GAMMA * a**2
        a_pk = brentq(D, 0.05, 50.0)
        slope = lambda a: 1.5 * GAMMA * a + (-2 * P**2 / a**3 - 1.5 * C**2 * GAMMA * a) / (2 * np.sqrt(D(a)))
        res = minimize_scalar(lambda a: -slope(a), bounds=(0.05, a_pk * (1 - 1e-9)),
                              method="bounded", options={"xatol": 1e-12})
        return -res.fun
    return brentq(max_slope, 0.01, 0.18, xtol=1e-14)


@pytest.fixture(scope="module")
def duffing_folds():
    r = frequency_response(Duffing(), (0.5, 1.6), harmonics=1)
    f = r.folds[1]
    return fold_curve(lambda P: Duffing(P=P), 0.18, f.omega_rad_s, f.coefficients_m, (0.005, 0.3),
                      omega_range=(0.5, 2.0), harmonics=1, n_samples=r.n_samples,
                      parameter_values=(0.08, 0.12, 0.25))


def test_duffing_fold_curve_ends_in_the_closed_form_cusp(duffing_folds):
    fc = duffing_folds
    assert fc.success and fc.cusp is not None
    assert fc.cusp.parameter == pytest.approx(closed_form_cusp_forcing(), abs=1e-7)
    # below the cusp forcing no fold exists
    r = frequency_response(Duffing(P=0.9 * fc.cusp.parameter), (0.5, 1.6), harmonics=1)
    assert len(r.folds) == 0


@pytest.mark.parametrize("P", [0.08, 0.12, 0.25])
def test_duffing_fold_curve_passes_through_one_parameter_folds(duffing_folds, P):
    fc = duffing_folds
    r = frequency_response(Duffing(P=P), (0.5, 1.8), harmonics=1, stability=False)
    f_down, f_up = r.folds
    hits = fc.folds_at(P)
    if P < 0.18:  # the curve starts at the jump-up fold (P = 0.18), passes the cusp, returns
        w_first, w_second = hits
        assert w_first == pytest.approx(f_up.omega_rad_s, abs=1e-8)
    else:  # only the jump-down branch reaches above the starting forcing
        (w_second,) = hits
    assert w_second == pytest.approx(f_down.omega_rad_s, abs=1e-8)


def test_bearing_fold_curve_in_the_static_load():
    """Bi-stable region of a bearing-type law closes as the static load stiffens the films."""
    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 3e3)
    model = OneMassAxialModel(213.0, (law, law), static_load_N=2000.0, excitation_N=700.0)
    w0 = 2 * np.pi * model.linearised().natural_frequency_Hz
    H = 3
    r = frequency_response(model, (0.6 * w0, 1.6 * w0), harmonics=H)
    f = r.folds[1]
    L = 3500.0
    fc = fold_curve(model.with_static_load, 2000.0, f.omega_rad_s, f.coefficients_m,
                    (0.0, 20000.0), harmonics=H, n_samples=r.n_samples, direction=1, ds_max=0.2,
                    parameter_values=(L,), parameter_name="static load", parameter_units="N")
    assert fc.success and fc.cusp is not None
    assert L < fc.cusp.parameter < 20000.0
    r2 = frequency_response(model.with_static_load(L), (0.6 * w0, 2.0 * w0), harmonics=H,
                            stability=False)
    f_down, f_up = r2.folds
    w_first, w_second = fc.folds_at(L)
    assert w_first == pytest.approx(f_up.omega_rad_s, rel=1e-8)
    assert w_second == pytest.approx(f_down.omega_rad_s, rel=1e-8)
    # beyond the cusp: no fold, a single stable response
    r3 = frequency_response(model.with_static_load(1.1 * fc.cusp.parameter), (0.6 * w0, 2.5 * w0),
                            harmonics=H)
    assert len(r3.folds) == 0 and r3.stable.all()


def test_fold_curve_bad_inputs():
    r = frequency_response(Duffing(), (0.5, 1.6), harmonics=1, stability=False)
    f = r.folds[1]
    with pytest.raises(InputError):
        fold_curve(lambda P: Duffing(P=P), 0.18, f.omega_rad_s, f.coefficients_m, (0.3, 0.3),
                   harmonics=1)
    with pytest.raises(InputError):  # a regular point is not a fold
        fold_curve(lambda P: Duffing(P=P), 0.18, r.omega_rad_s[3], r.coefficients_m[3], (0.01, 0.3),
                   harmonics=1, n_samples=r.n_samples)
