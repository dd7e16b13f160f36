"""The folds of a piecewise-linear response against its exact periodic solution.

The unilateral spring m x'' + c x' + k x + k_c (x − g)₊ = P sin Ωt (benchmarks/bench_nonsmooth.py,
H = 16, N = 16·H) bends its resonance to the contact's hardening side: one fold where the upper
branch turns back (a sweep up jumps down) and one on the lower turn (a sweep down jumps up), two
in all. Sampled by the AFT, the branch has a corner wherever a sample crosses the contact edge and
dω/ds jumps there; near the peak it changed sign at seven corners within 3.2e-4 rad/s and the
response reported five folds there (solvers.continuation.corner_fold_clusters merges them).

The check is independent of the HB: the exact periodic orbit of the piecewise-linear flow
(tests/support/piecewise_linear.py) at a fold has a Floquet multiplier +1, det(Φ(T) − I) = 0,
with Φ(T) the product of the pieces' matrix exponentials (the force is continuous across the
contact edge: every saltation matrix is the identity). (x0, v0, Ω) solves the orbit's closure
and that condition, from the HB fold as the start guess.
"""

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import fsolve

from thrustdyn.solvers.bifurcations import response_bifurcations
from thrustdyn.solvers.continuation import corner_fold_clusters, frequency_response

from support.piecewise_linear import UnilateralSpring1DOF

H = 16


def exact_fold(s, x0, v0, omega):
    """(x0, v0, Ω) of the exact orbit with a multiplier +1 near the guess."""

    def equations(p):
        x, v, w = p
        xT, vT, path = s.flow(x, v, 0.0, 2 * np.pi / w, w, return_path=True)
        Phi = np.eye(2)
        for ta, tb, contact, _ in path:
            Phi = expm(s._B(contact, w)[:2, :2] * (tb - ta)) @ Phi
        return [xT - x, vT - v, np.linalg.det(Phi - np.eye(2))]

    p, _, ier, msg = fsolve(equations, [x0, v0, omega], xtol=1e-12, full_output=True)
    assert ier == 1, msg
    return p


@pytest.fixture(scope="module")
def response():
    s = UnilateralSpring1DOF()
    r = frequency_response(s, (0.6, 1.6), harmonics=H, n_samples=16 * H, ds_max=0.05)
    k = np.arange(1, H + 1)
    exact = []
    for f in sorted(r.folds, key=lambda f: f.index):
        Q = f.coefficients_m[:, 0]
        x0, v0 = Q[0] + Q[1::2].sum(), f.omega_rad_s * (k * Q[2::2]).sum()
        exact.append((f, x0, v0, exact_fold(s, x0, v0, f.omega_rad_s)))
    return s, r, exact


def test_the_response_reports_the_two_folds_of_the_exact_solution(response):
    s, r, exact = response
    assert r.success
    assert [f.kind for f, *_ in exact] == ["jump-down", "jump-up"]
    for f, x0, v0, (x_e, v_e, w_e) in exact:
        # the exact fold is this orbit's (the state moves fast along the branch near a fold)
        assert abs(x_e - x0) < 3e-2 * f.amplitude_m[0] and abs(v_e - v0) < 3e-2 * abs(v0)
        # located to the zigzag of the sampled branch (3.2e-4 rad/s at the peak) and better
        assert f.omega_rad_s == pytest.approx(w_e, abs=5e-5)
    assert "located to within" in r.message


def test_the_multiplier_located_folds_are_the_same_two(response):
    """frf --json's bifurcations (a multiplier through +1, located by bisection) and its folds
    (dω/ds = 0) name the same two points."""
    s, r, exact = response
    bifs = response_bifurcations(s, r)
    assert [b.kind for b in bifs] == ["fold", "fold"]
    for b, (f, *_, (_, _, w_e)) in zip(bifs, exact):
        assert b.smooth and b.excitation_frequency_rad_s == pytest.approx(w_e, abs=5e-5)


def test_jump_sign_changes_merge_only_while_the_jumps_can_reverse_the_slope():
    def tangents(slopes):
        return [np.array([0.0, w]) for w in slopes]

    # a zigzag at the jumps' size: one cluster of three sign changes (a single fold)
    zig = tangents([5e-3, 1.3e-3, -2.7e-3, 1.3e-3, -2.7e-3, -6e-3])
    assert corner_fold_clusters(zig, [1, 2, 3]) == [(1, 3)]
    # two turns separated by a slope larger than either jump are two folds
    far = tangents([5e-3, 1e-3, -1e-3, -5e-2, -1e-3, 1e-3])
    assert corner_fold_clusters(far, [1, 4]) == [(1, 1), (4, 4)]
    # a located (smooth) fold between two jumps keeps them apart
    assert corner_fold_clusters(zig, [1, 3], located=[2]) == [(1, 1), (3, 3)]
