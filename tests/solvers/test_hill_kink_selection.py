"""Hill's eigenvalue-only exponent selection on a law with a kink (the unilateral spring at
H = 16, orbits in contact): accepted at every point (a converged class's copies agree to the
truncation error, ``_CONVERGED_RTOL``), with the multipliers of the eigenvector selection (a
second method) within that error, and the copies check still refusing a spectrum whose
copies are missing."""

import numpy as np

from support.piecewise_linear import UnilateralSpring1DOF
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, solve_hb
from thrustdyn.solvers.stability import (
    _imag_selection_rejected, _select_symmetric, hill_matrices,
)

H = 16


def test_kink_orbits_keep_the_eigenvalue_selection_and_agree_with_the_eigenvectors():
    s = UnilateralSpring1DOF()
    hb = HarmonicBalance(s, FourierBasis(H, 16 * H))
    points = []
    for w in (0.9, 1.0, 1.1):
        sol = solve_hb(s, w, harmonics=H, n_samples=16 * H)
        assert sol.evaluate(np.linspace(0, 2 * np.pi / w, 256))[0].max() > s.g  # in contact
        points.append(np.append(sol.coefficients_m.ravel(), w))
    points = np.array(points)
    A = hill_matrices(hb, points)
    lam = np.linalg.eigvals(A)
    sel = np.take_along_axis(lam, np.argsort(np.abs(lam.imag), axis=1)[:, :2], axis=1)
    assert not _imag_selection_rejected(lam, sel, points[:, -1]).any()
    for i, w in enumerate(points[:, -1]):
        rho_imag = np.sort_complex(np.exp(sel[i] * 2 * np.pi / w))
        rho_sym = np.sort_complex(np.exp(_select_symmetric(A[i], H, 1, w) * 2 * np.pi / w))
        np.testing.assert_allclose(rho_imag, rho_sym, atol=1e-4)


def test_a_missing_copy_is_still_refused():
    w = 1.0
    lam = -0.05 + 1j * np.array([[0.3, -0.3, 1.3, -1.3, 0.7, -0.7]])  # one class ± iω
    sel = lam[:, :2]
    assert not _imag_selection_rejected(lam, sel, np.array([w]))[0]
    lam_missing = lam[:, :5]  # the copy −0.05 + 0.3j − iω = −0.05 − 0.7j missing
    assert _imag_selection_rejected(lam_missing, sel, np.array([w]))[0]
