"""The Fourier helpers of the HB (solvers/fourier.py) against brute force."""

import numpy as np

from thrustdyn.solvers.fourier import FourierBasis, series_extrema


def test_series_extrema_are_those_of_a_dense_evaluation():
    """Max and min (and their phases) of random order-5 series of two DOFs at three points
    equal those of the series evaluated on 2^18 phases refined by a parabola through the best
    sample and its neighbours, to 1e-12 of the amplitude; one point alone gives the batch's
    numbers."""
    rng = np.random.default_rng(2)
    basis = FourierBasis(5, 44)
    C = rng.normal(size=(3, basis.size, 2)) / (1.0 + np.arange(basis.size))[None, :, None]
    xmax, xmin, tmax, tmin = series_extrema(basis, C, return_tau=True)
    tau = 2 * np.pi * np.arange(2**18) / 2**18
    E = basis.matrix(tau)
    for p in range(3):
        X = E @ C[p]  # (phases, DOFs)
        for a in range(2):
            for sign, got, phase in ((1.0, xmax[p, a], tmax[p, a]), (-1.0, xmin[p, a], tmin[p, a])):
                y = sign * X[:, a]
                j = int(np.argmax(y))
                y0, y1, y2 = y[j - 1], y[j], y[(j + 1) % y.size]
                peak = y1 + (y0 - y2) ** 2 / (8.0 * (2.0 * y1 - y0 - y2))
                assert abs(sign * got - peak) <= 1e-12 * np.abs(X).max()
                assert abs(np.angle(np.exp(1j * (phase - tau[j])))) <= 2 * np.pi / 2**18
        one = series_extrema(basis, C[p], return_tau=True)
        for batch, single in zip((xmax, xmin, tmax, tmin), one):
            np.testing.assert_array_equal(single, batch[p])
