"""Anderson acceleration (pad/anderson.py) on linear fixed points, against the direct solve."""

import numpy as np
import pytest

from thrustdyn.pad.anderson import Anderson


def _linear_problem(n, contraction, seed):
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    m = q @ np.diag(contraction * np.linspace(-1.0, 1.0, n)) @ q.T  # spectral radius
    b = rng.standard_normal(n)
    return m, b, np.linalg.solve(np.eye(n) - m, b)


def test_full_depth_is_exact_after_n_plus_one_steps():
    # on x = M x + b with as many kept differences as unknowns, type-II Anderson is GMRES:
    # the fixed point after n + 1 steps (to round-off)
    n = 6
    m, b, exact = _linear_problem(n, 0.95, seed=1)
    mixer, x = Anderson(depth=n), np.zeros(n)
    for _ in range(n + 1):
        x = mixer.step(x, m @ x + b - x)
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-9 * np.abs(exact).max())


@pytest.mark.parametrize("depth", [3, 6])
def test_a_short_ring_beats_the_plain_iteration(depth):
    # fewer differences than steps: the oldest are overwritten, the iterate still converges to
    # the direct solution, in fewer steps than x <- M x + b (rate 0.97)
    n = 40
    m, b, exact = _linear_problem(n, 0.97, seed=2)

    def steps_to_converge(step):
        x, steps = np.zeros(n), 0
        while np.max(np.abs(m @ x + b - x)) > 1e-12:
            x = step(x, m @ x + b - x)
            steps += 1
            assert steps < 2000
        return x, steps

    x, accelerated = steps_to_converge(Anderson(depth=depth).step)
    _, plain = steps_to_converge(lambda x, f: x + f)
    assert accelerated < 0.5 * plain
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-10)


def test_reset_forgets_and_the_first_step_is_plain():
    mixer = Anderson(depth=3)
    x, f = np.arange(4.0), np.ones(4)
    np.testing.assert_array_equal(mixer.step(x, f), x + f)
    mixer.step(x + f, 0.5 * f)
    mixer.reset()
    np.testing.assert_array_equal(mixer.step(x, f), x + f)
