"""The HB residual between the AFT samples (solvers.adaptive_harmonics.dense_residual) and the
refinement of H and the samples until an orbit balances there (resolve_aft).

Closed forms: a linear oscillator's HB orbit is exact, so it balances at any sampling. Second
method: across a jump of the force (m·x'' + c·x' + k·x + J·[x > x_J] = A·sin ωt) the orbit solved
to 1e-10 at its own samples misses between them by ~1e-3 (the rectangle rule on a step), and
the refined orbit is nearer the periodic orbit that event-located shooting gives.
"""

from dataclasses import dataclass, field

import numpy as np
import pytest
from scipy.optimize import fsolve

from thrustdyn.errors import InputError
from thrustdyn.solvers.adaptive_harmonics import (
    AFT_CHECK_TOL, dense_residual, newton_damped, resolve_aft, resolve_response,
)
from thrustdyn.solvers.event_integration import integrate_with_events
from thrustdyn.solvers.fourier import FourierBasis, default_n_samples
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, linear_guess

M, C, K, J, XJ, A = 1.0, 0.05, 1.0, 0.5, 0.2, 0.5


@dataclass(frozen=True)
class JumpOscillator:
    """f = c·v + k·x + J·[x > x_J]."""

    J: float = J
    n_dof: int = field(default=1, init=False)
    mass_matrix = np.array([[M]])
    static_force = np.zeros(1)
    excitation = np.array([A])

    def internal_force(self, x, v):
        x, v = np.asarray(x, float), np.asarray(v, float)
        n = x.shape[-1]
        return (C * v + K * x + self.J * (x > XJ), np.full((1, 1, n), K),
                np.full((1, 1, n), C))

    def gaps(self, x):
        return np.zeros((0, np.shape(x)[-1]))


def _orbit(system, w, H=7):
    b = FourierBasis(H, default_n_samples(H))
    hb = HarmonicBalance(system, b)
    q, _, rel = newton_damped(hb, linear_guess(system, b, w, np.zeros(1)), w)
    return hb, q, rel


def test_a_linear_orbit_balances_between_its_samples():
    hb, q, _ = _orbit(JumpOscillator(J=0.0), 1.3)
    assert dense_residual(hb, q, 1.3) < 1e-12
    r = resolve_aft(hb.system, q.reshape(-1, 1), 1.3, hb.basis.n_samples)
    assert r.resolved and r.tried == ((7, hb.basis.n_samples),)


def _shooting_orbit(system, w, y_guess):
    T = 2 * np.pi / w

    def period_map(y):
        r = integrate_with_events(system, (0.0, T), y[:1], y[1:],
                                  lambda x: np.atleast_2d(x[0] - XJ), w,
                                  t_eval_s=np.array([T]), rtol=1e-11, atol=1e-13)
        return np.concatenate(r.final_state) - y

    return fsolve(period_map, y_guess, xtol=1e-12)


def test_an_orbit_across_a_jump_is_refined_towards_the_shooting_orbit():
    system, w = JumpOscillator(), 1.0
    hb, q, rel = _orbit(system, w)
    assert rel < 1e-10
    rho = dense_residual(hb, q, w)
    assert rho > 1e-3  # balanced at its own samples only
    r = resolve_aft(system, q.reshape(-1, 1), w, hb.basis.n_samples)
    assert r.dense_residual == rho
    assert r.resolved and r.refined_residual <= AFT_CHECK_TOL < rho
    assert r.harmonics > 7 and r.n_samples > hb.basis.n_samples

    def start(C, H, N):
        b = FourierBasis(H, N)
        return np.array([b.E[0] @ C[:, 0], w * (b.E[0] @ (b.D @ C[:, 0]))])

    y7 = start(q.reshape(-1, 1), 7, hb.basis.n_samples)
    y_ref = start(r.coefficients, r.harmonics, r.n_samples)
    exact = _shooting_orbit(system, w, y7)
    assert np.linalg.norm(y_ref - exact) < 0.1 * np.linalg.norm(y7 - exact)


def test_a_cap_that_cannot_be_reached_marks_the_point_unresolved():
    system, w = JumpOscillator(), 1.0
    hb, q, _ = _orbit(system, w)
    res = resolve_response(system, np.array([w]), q.reshape(1, -1, 1), hb.basis.n_samples,
                           harmonics_max=11, samples_max=2 * hb.basis.n_samples)
    assert not res.resolved[0] and list(res.unresolved) == [0]
    assert res.harmonics[0] == 11 and res.refined_residual[0] > AFT_CHECK_TOL


@pytest.mark.parametrize("kw, name", [({"tol": 0.0}, "tol"), ({"harmonics_max": 3}, "harmonics_max"),
                                      ({"samples_max": 10}, "samples_max")])
def test_bad_inputs_are_input_errors(kw, name):
    hb, q, _ = _orbit(JumpOscillator(J=0.0), 1.3)
    with pytest.raises(InputError, match=name):
        resolve_aft(hb.system, q.reshape(-1, 1), 1.3, hb.basis.n_samples, **kw)
