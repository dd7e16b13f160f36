"""The NumPy-built interpolants of the bearing tables (bearing/splines.py) against a second
implementation, scipy.interpolate's CubicSpline (not-a-knot) and PchipInterpolator, and
against what each reproduces exactly (a cubic, a straight line) or preserves (monotone data)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline, PchipInterpolator

from thrustdyn.bearing.splines import not_a_knot_spline, pchip_spline


def _tables():
    rng = np.random.default_rng(7)
    for n in (2, 3, 4, 5, 9, 41):
        x = np.cumsum(rng.uniform(0.05, 1.0, n)) - 3.0
        yield x, np.log(1.0 + np.exp(-x)) + 0.3 * np.sin(3 * x)  # wiggly
        yield x, -2.0 * x + 0.1 * x ** 3  # monotone
        yield x, np.where(x > x[n // 2], 1.0, 0.0) + 0.01 * x  # a step: PCHIP's limiter


@pytest.mark.parametrize("table", list(_tables()))
def test_values_and_slopes_agree_with_scipy_to_round_off(table):
    x, y = table
    dense = np.linspace(x[0], x[-1], 301)
    scale = np.max(np.abs(y))
    ours, theirs = pchip_spline(x, y), PchipInterpolator(x, y)
    assert np.allclose(ours(dense), theirs(dense), rtol=0, atol=1e-12 * scale)
    assert np.allclose(ours(dense, 1), theirs(dense, 1), rtol=1e-10, atol=1e-10 * scale)
    if x.size >= 4:
        ours, theirs = not_a_knot_spline(x, y), CubicSpline(x, y)
        assert np.allclose(ours(dense), theirs(dense), rtol=0, atol=1e-11 * scale)
        assert np.allclose(ours(dense, 1), theirs(dense, 1), rtol=1e-9, atol=1e-9 * scale)


def test_a_cubic_is_reproduced_and_monotone_data_stay_monotone():
    x = np.array([0.0, 0.4, 1.1, 1.5, 2.6, 3.0])
    cubic = lambda s: 1.0 - 2.0 * s + 0.5 * s ** 2 - 0.25 * s ** 3  # noqa: E731
    spline = not_a_knot_spline(x, cubic(x))
    dense = np.linspace(0.0, 3.0, 97)
    assert np.allclose(spline(dense), cubic(dense), atol=1e-13)
    assert np.allclose(spline(dense, 1), -2.0 + dense - 0.75 * dense ** 2, atol=1e-12)
    step = np.array([0.0, 0.0, 0.1, 5.0, 5.1, 5.1])  # overshoots under a C² spline
    assert np.all(np.diff(pchip_spline(x, step)(dense)) >= -1e-15)
    line = pchip_spline(x[:2], np.array([1.0, 3.0]))
    assert np.allclose(line(dense[:20]), 1.0 + 5.0 * dense[:20])
