"""The steady-state classifier on known cases: a period-3 orbit, a torus, two chaotic regimes."""

import numpy as np
import pytest
from support.ueda import UEDA_PERIOD, ueda_on_attractor, ueda_step

from thrustdyn.errors import InputError
from thrustdyn.solvers.steady_state import (
    classify_poincare_set, incommensurate, iterate_map, largest_lyapunov_exponent,
    largest_lyapunov_exponent_map, spectral_lines,
)


def logistic(r):
    return (lambda x: r * x * (1 - x)), (lambda x: r - 2 * r * x)


def test_logistic_map_period_three_window():
    f, df = logistic(3.83)  # inside the period-3 window opened at r = 1 + √8 ≈ 3.8284
    state = classify_poincare_set(iterate_map(f, 0.3, 200, n_transient=500), max_period=8,
                                  lyapunov_exponent=largest_lyapunov_exponent_map(f, df, 0.3, 2000, 500))
    assert (state.kind, state.period) == ("periodic", 3)
    assert state.lyapunov_exponent < 0


def test_logistic_map_at_four_is_chaotic_with_exponent_ln2():
    f, df = logistic(4.0)
    lam = largest_lyapunov_exponent_map(f, df, 0.3, 100_000, 100)
    assert lam == pytest.approx(np.log(2.0), abs=5e-3)
    state = classify_poincare_set(iterate_map(f, 0.3, 400, 100), 8, lam)
    assert state.kind == "chaotic" and state.spread > 0.9


def test_two_frequency_torus_is_quasi_periodic_with_an_other_line():
    # x = sin t + sin √2 t, strobed at the period 2π of the first ("forcing") frequency
    j = 2 * np.pi * np.arange(300)
    section = np.c_[np.sin(np.sqrt(2) * j), 1 + np.sqrt(2) * np.cos(np.sqrt(2) * j)]
    state = classify_poincare_set(section, max_period=8)
    assert state.kind == "quasi-periodic" and state.curve_length_ratio < 1.01
    t = np.linspace(0.0, 400 * np.pi, 40_000, endpoint=False)
    lines = spectral_lines(t, np.sin(t) + np.sin(np.sqrt(2) * t), 1.0)
    by_kind = {L.kind: L for L in lines[:2]}
    assert by_kind["harmonic"].frequency_Hz == pytest.approx(1 / (2 * np.pi), rel=1e-6)
    assert by_kind["other"].frequency_Hz == pytest.approx(np.sqrt(2) / (2 * np.pi), rel=1e-4)
    assert by_kind["other"].amplitude == pytest.approx(1.0, rel=0.01)
    assert incommensurate(by_kind["harmonic"].frequency_Hz, by_kind["other"].frequency_Hz)
    assert not incommensurate(1.0, 1.5)


def test_ueda_attractor_is_chaotic_with_positive_exponent():
    y, section = ueda_on_attractor(40, 120)
    lam = largest_lyapunov_exponent(ueda_step, y, UEDA_PERIOD, 120, scale=np.ones(2))
    assert 0.05 < lam < 0.2  # ≈ 0.1 per unit time in the literature
    state = classify_poincare_set(section, 8, lam)
    assert state.kind == "chaotic" and state.curve_length_ratio > 1.2


def test_spectral_line_kinds_of_a_period_two_signal():
    t = np.linspace(0.0, 2 * np.pi * 16, 4096, endpoint=False)
    x = np.sin(2 * t) + 0.3 * np.cos(t) + 0.1 * np.sin(3 * t)  # forcing Ω = 2: lines at Ω/2, 3Ω/2
    lines = spectral_lines(t, x, 2.0, max_period=4)
    kinds = {round(L.frequency_Hz * 2 * np.pi, 6): (L.kind, L.order) for L in lines}
    assert kinds[2.0] == ("harmonic", (1, 1))
    assert kinds[1.0] == ("sub-harmonic", (1, 2))
    assert kinds[3.0] == ("sub-harmonic", (3, 2))


def test_windows_too_short_are_input_errors():
    with pytest.raises(InputError) as err:
        classify_poincare_set(np.zeros((10, 2)), max_period=3)
    assert err.value.field == "n_points"
    with pytest.raises(InputError):
        classify_poincare_set(np.zeros((10, 2)), max_period=0)
    t = np.linspace(0.0, 2 * np.pi * 5, 512, endpoint=False)
    with pytest.raises(InputError) as err:
        spectral_lines(t, np.sin(t), 1.0, max_period=3)  # 5 periods < 2·3
    assert err.value.field == "t_s"


def test_a_converging_spread_set_is_not_settled_neither_torus_nor_chaos():
    """A spiral strobed onto a circle (a transient longer than the window) with λ₁ < 0, or a
    spread set with λ₁ ≈ 0, is neither a torus (a closed curve, λ₁ = 0) nor chaos (λ₁ > 0):
    "not settled"; a closed curve still converging (λ₁ < 0) is not settled either. The same
    spread set with λ₁ > 0 is chaotic, and a closed curve with λ₁ = 0 quasi-periodic."""
    j = np.arange(300)
    phase = np.sqrt(2) * 2 * np.pi * j
    r = 1.0 + 0.5 * np.exp(-0.002 * j)  # decaying towards the circle r = 1
    spiral = np.c_[r * np.sin(phase), 2 + r * np.cos(phase)]
    circle = np.c_[np.sin(phase), 2 + np.cos(phase)]

    def kind(section, lam):
        return classify_poincare_set(section, 8, lam, lyapunov_tol=1e-3).kind

    assert kind(spiral, -0.002) == "not settled"
    assert kind(spiral, 0.0) == "not settled"
    assert kind(circle, -0.002) == "not settled"
    assert kind(spiral, 0.01) == "chaotic"
    assert kind(circle, 0.0) == "quasi-periodic"
    assert kind(spiral, float("nan")) == "chaotic"  # λ₁ unknown: the documented fallback
