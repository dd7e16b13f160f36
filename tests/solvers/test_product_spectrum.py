"""Eigenvalues of a product of step matrices from its factors (solvers/product_spectrum.py).

Closed forms: a constant A over m steps has exp(A·T) as its product, with multipliers
exp(λ_i·T) chosen here to spread over 1e200 (and beyond the float range); a 1-DOF oscillator
with a force jump and heavy damping, on a given orbit, has the exact piecewise monodromy
exp(A(T − t₂))·S₂·exp(A(t₂ − t₁))·S₁·exp(A·t₁) whose determinant is exp(−c·T/m) (Liouville;
det S = 1) and whose largest multiplier the formed product gives to round-off: the smallest is
their quotient. The eigenvalues of the formed product lose every multiplier below ε·|ρ_max|:
each test checks that it does, so that the test can fail.
"""

from dataclasses import dataclass, field

import numpy as np
import pytest
from scipy.linalg import expm

from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.harmonic_balance import HarmonicBalance
from thrustdyn.solvers.product_spectrum import collapse_steps, product_eigenvector, \
    product_spectrum
from thrustdyn.solvers.stability import floquet_spectra_batch, floquet_spectra_magnus, \
    monodromy_magnus_saltation
from thrustdyn.solvers.system import ForceJump

LN10 = np.log(10.0)


def _steps(B, V, m):
    """m equal steps of A = V·B·V⁻¹ over a unit period (product exp(A))."""
    A = V @ B @ np.linalg.inv(V)
    return np.broadcast_to(expm(A / m), (m,) + A.shape).copy()


def _formed(F):
    P = np.eye(np.shape(F)[-1])
    with np.errstate(over="ignore", invalid="ignore"):
        for f in F:
            P = f @ P
    return P


def test_a_product_with_multipliers_spread_over_1e200():
    V = np.array([[1.0, 0.999], [0.2, 0.3]])  # far from orthogonal
    F = _steps(np.diag([np.log(1e100), np.log(1e-100)]), V, 2000)
    spec = product_spectrum(F[None])
    assert spec.converged[0] and spec.sweeps == 2  # the split holds after the second sweep
    assert spec.log_modulus[0] / LN10 == pytest.approx([100.0, -100.0], abs=1e-9)
    assert np.all(spec.phase[0] == pytest.approx(1.0))
    assert spec.log_abs_determinant[0] == pytest.approx(0.0, abs=1e-9)
    # the formed product keeps the large one and loses the small one to round-off
    lost = np.sort(np.abs(np.linalg.eigvals(_formed(F))))
    assert lost[1] == pytest.approx(1e100, rel=1e-8)
    assert lost[0] > 1e70


def test_a_complex_pair_below_a_large_real_multiplier():
    rng = np.random.default_rng(3)
    B = np.zeros((4, 4))
    B[0, 0], B[1, 1] = np.log(1e150), np.log(1e-30)
    B[2:, 2:] = [[np.log(1e-60), 3.0], [-3.0, np.log(1e-60)]]
    F = _steps(B, rng.normal(size=(4, 4)), 1000)
    spec = product_spectrum(F[None])
    assert spec.converged[0]
    assert spec.log_modulus[0] / LN10 == pytest.approx([150.0, -30.0, -60.0, -60.0], abs=1e-8)
    assert np.sort(np.angle(spec.phase[0])) == pytest.approx([-3.0, 0.0, 0.0, 3.0], abs=1e-8)


def test_beyond_the_float_range_the_logarithms_stay_finite():
    F = _steps(np.diag([np.log(10.0) * 400, np.log(10.0) * -20]), np.array([[1.0, 0.5],
                                                                             [0.0, 1.0]]), 500)
    spec = product_spectrum(F[None])
    assert spec.log_modulus[0] / LN10 == pytest.approx([400.0, -20.0], abs=1e-9)
    assert np.isinf(spec.multipliers[0, 0]) and abs(spec.multipliers[0, 1]) == pytest.approx(
        1e-20, rel=1e-8)
    assert not np.all(np.isfinite(_formed(F)))  # the formed product overflows


def test_equal_moduli_share_a_block():
    # ρ = 2 and −2 (a real pair of one modulus: no split converges between them), and a
    # rotation: ρ = e^{±iπ/3}
    R = np.array([[np.cos(np.pi / 3), -np.sin(np.pi / 3)], [np.sin(np.pi / 3), np.cos(np.pi / 3)]])
    Vd = np.array([[1.0, 0.3], [0.4, 1.0]])
    D = Vd @ np.diag([2.0, -2.0]) @ np.linalg.inv(Vd)
    cases = ((np.array([-2.0, 2.0]), np.stack([D, np.eye(2), np.eye(2)])),
             (np.exp(1j * np.pi / 3 * np.array([-1, 1])), np.stack([R] * 7)))  # 7π/3 ≡ π/3
    for target, F in cases:
        spec = product_spectrum(F[None])
        got = np.sort_complex(spec.multipliers[0])
        assert got == pytest.approx(np.sort_complex(target), abs=1e-12)


def test_collapsed_groups_give_the_same_spectrum():
    rng = np.random.default_rng(0)
    A = rng.normal(size=(3, 3)) * 20
    F = np.stack([expm(A * (1 + 0.1 * np.sin(k)) / 400) for k in range(400)])
    assert collapse_steps(F[None]).shape[1] < 400
    a, b = product_spectrum(F[None]), product_spectrum(F[None], collapse=False)
    assert a.log_modulus == pytest.approx(b.log_modulus, abs=1e-10)
    assert a.log_modulus.sum() == pytest.approx(np.linalg.slogdet(F)[1].sum(), abs=1e-10)


@pytest.mark.parametrize("conds, group", [
    ([5.0] * 6 + [50.0], 2),  # pairs within the bound (the last alone), fours beyond
    ([3.0] * 5 + [30.0], 4),  # fours within it, the partial last group's 3 x 30 too
    ([2000.0, 1.0, 1.0, 1.0], 1),  # one factor beyond the bound: no grouping
])
def test_collapsed_groups_are_the_largest_within_the_condition_bound(conds, group):
    """diag(c_k, 1) has cond₂ = c_k: the groups are the largest power of two whose every
    product of conditions (the last group's partial one included) is at most the bound 1e3,
    each the ordered product of its factors (the last one padded with identities)."""
    rng = np.random.default_rng(1)
    F = np.stack([np.diag([c, 1.0]) for c in conds])
    # an orthogonal similarity per factor keeps its condition and mixes the entries
    Q = [np.linalg.qr(rng.normal(size=(2, 2)))[0] for _ in conds]
    F = np.stack([q @ f @ q.T for q, f in zip(Q, F)])
    G = collapse_steps(F[None], bound=1e3)[0]
    m = len(conds)
    assert G.shape == (-(-m // group), 2, 2)
    for i in range(G.shape[0]):
        assert G[i] == pytest.approx(_formed(F[i * group:(i + 1) * group]), rel=1e-12,
                                     abs=1e-12 * np.abs(G[i]).max())


M, K, XJ, J = 1.0, 1.0, 0.2, 0.5


@dataclass(frozen=True)
class DampedJump:
    """m·x'' + f = 0, f = c·v + k·x + J·[x > x_j] (+ Δc·v·[x > x_j]), declaring its jump."""

    c: float = 12.0
    dc: float = 0.0
    n_dof: int = field(default=1, init=False)

    @property
    def mass_matrix(self):
        return np.array([[M]])

    @property
    def static_force(self):
        return np.zeros(1)

    @property
    def excitation(self):
        return np.zeros(1)

    def internal_force(self, x, v):
        x, v = np.asarray(x, float), np.asarray(v, float)
        up = x > XJ
        n = x.shape[-1]
        return ((self.c + self.dc * up) * v + K * x + J * up, np.full((1, 1, n), K),
                (self.c + self.dc * up).reshape(1, 1, n))

    def gaps(self, x):
        return np.zeros((0, np.shape(x)[-1]))

    @property
    def force_jumps(self):
        return (ForceJump(0, XJ, np.array([J]), np.array([[self.dc]])),)


def _orbit_point(w, H=8):
    """The given orbit x = 0.1 + 0.5·cos τ at ω (a curve along which the variational equation
    is integrated; the Floquet machinery needs no HB solution for it)."""
    q = np.zeros(2 * H + 1)
    q[0], q[1] = 0.1, 0.5
    return np.append(q, w)


def _exact_monodromy(c, w):
    """The factors of exp(A(T − t₂))·S₂·exp(A(t₂ − t₁))·S₁·exp(A·t₁) on the orbit of
    _orbit_point, the first first."""
    T = 2 * np.pi / w
    tc = np.arccos((XJ - 0.1) / 0.5)  # x(τ) = x_j going down at τ_c, going up at 2π − τ_c
    t1, t2 = tc / w, (2 * np.pi - tc) / w
    v = w * 0.5 * np.sin(tc)  # |v| at both crossings
    A = np.array([[0.0, 1.0], [-K / M, -c / M]])
    S = np.array([[1.0, 0.0], [-J / (M * v), 1.0]])
    def run(t):  # exp(A·t) in 64 steps (one exp(A·t) is as ill-conditioned as Φ)
        return [expm(A * t / 64)] * 64

    return run(t1) + [S] + run(t2 - t1) + [S] + run(T - t2), T


@pytest.mark.parametrize("w", [0.5, 0.8])
def test_a_damped_oscillator_with_a_jump_against_its_exact_piecewise_monodromy(w):
    c = 12.0
    factors, T = _exact_monodromy(c, w)
    log_det = -c * T / M  # Liouville (det S = 1)
    assert np.linalg.slogdet(np.stack(factors))[1].sum() == pytest.approx(log_det, rel=1e-12)
    Phi = _formed(factors)  # its determinant is round-off already, its largest ρ is not
    big = np.max(np.abs(np.linalg.eigvals(Phi)))  # the formed product keeps the largest
    small = log_det - np.log(big)  # the other: ln|ρ₂| = ln det − ln|ρ₁|
    assert small / LN10 < np.log10(big) - 35  # far below ε·|ρ₁|, what a formed product holds
    hb = HarmonicBalance(DampedJump(c), FourierBasis(8, 68))
    y = _orbit_point(w)
    spec = floquet_spectra_magnus(hb, y[None], 1024)
    assert spec.converged[0]
    assert np.sort(spec.log_modulus[0]) == pytest.approx([small, np.log(big)], rel=1e-9)
    assert spec.log_abs_determinant[0] == pytest.approx(log_det, rel=1e-12)
    assert spec.log_modulus[0].sum() == pytest.approx(log_det, rel=1e-12)
    assert np.all(spec.phase[0].real > 0)  # two positive real multipliers (overdamped)
    # 'auto' (the stability the frequency responses take) gives the same
    auto = floquet_spectra_batch(hb, y[None], "auto")
    assert np.sort(auto.log_modulus[0]) == pytest.approx([small, np.log(big)], rel=1e-9)
    # and the formed Magnus monodromy loses the small one
    formed = np.min(np.abs(np.linalg.eigvals(monodromy_magnus_saltation(hb, y, 1024))))
    assert abs(np.log(formed) - small) / LN10 > 15


def test_the_steps_determinant_is_liouville_s_integral_with_a_damping_jump():
    """With Δc above the jump, det Φ = exp(−(c·T + Δc·T_above)/m): the steps' Σ tr Ω_k is
    exact for a piecewise constant trace, the grid's boundaries being on the crossings."""
    c, dc, w = 3.0, 2.0, 0.6
    hb = HarmonicBalance(DampedJump(c, dc), FourierBasis(8, 68))
    spec = floquet_spectra_magnus(hb, _orbit_point(w)[None], 256)
    tc = np.arccos((XJ - 0.1) / 0.5)
    T, T_above = 2 * np.pi / w, 2 * tc / w  # x > x_j for |τ| < τ_c
    assert spec.log_abs_determinant[0] == pytest.approx(-(c * T + dc * T_above) / M,
                                                        rel=1e-12)
    assert spec.log_modulus[0].sum() == pytest.approx(spec.log_abs_determinant[0], rel=1e-12)


def _aligned(x, y):
    """|cos| of the angle between two (complex) vectors."""
    return abs(np.vdot(x, y)) / (np.linalg.norm(x) * np.linalg.norm(y))


@pytest.mark.parametrize("collapse", [True, False])
def test_eigenvector_of_a_multiplier_far_below_the_largest(collapse):
    """Steps of A = V·diag(ln 1e150, ln 0.9, ln 1e-20)·V⁻¹ with one step also reflecting V's
    second column: the product is V·diag(1e150, −0.9, 1e-20)·V⁻¹, whose eigenvectors are V's
    columns. From the factors they come to round-off; the formed product's for −0.9 is lost
    (its error ε·1e150 over a gap of 1)."""
    V = np.array([[1.0, 0.9, 0.2], [0.2, 0.5, 0.1], [0.3, -0.4, 1.0]])
    B = np.diag([np.log(1e150), np.log(0.9), np.log(1e-20)])
    m = 400
    F = _steps(B, V, m)
    F[m // 2] = F[m // 2] @ (V @ np.diag([1.0, -1.0, 1.0]) @ np.linalg.inv(V))  # ρ₂ = −0.9
    rho = product_spectrum(F[None]).multipliers[0]
    assert rho[1] == pytest.approx(-0.9, rel=1e-9)
    x = product_eigenvector(F, rho[1], collapse=collapse)
    assert np.isrealobj(x) and np.linalg.norm(x) == pytest.approx(1.0)
    assert _aligned(x, V[:, 1]) == pytest.approx(1.0, abs=1e-12)
    lam, W = np.linalg.eig(_formed(F))
    formed = W[:, int(np.argmin(np.abs(lam + 0.9)))]
    assert 1.0 - _aligned(formed, V[:, 1]) > 1e-6  # lost (ε·1e150 against a gap of 1)
    x3 = product_eigenvector(F, rho[2])
    assert _aligned(x3, V[:, 2]) == pytest.approx(1.0, abs=1e-12)


def test_eigenvector_of_a_complex_multiplier():
    rng = np.random.default_rng(5)
    V = rng.normal(size=(3, 3))
    B = np.zeros((3, 3))
    B[0, 0] = np.log(1e40)
    B[1:, 1:] = [[-0.5, 2.0], [-2.0, -0.5]]  # ρ = e^{−0.5 ± 2i}
    F = _steps(B, V, 300)
    x = product_eigenvector(F, np.exp(-0.5 + 2.0j))
    lam, U = np.linalg.eig(V @ B @ np.linalg.inv(V))
    exact = U[:, int(np.argmin(np.abs(lam - (-0.5 + 2.0j))))]
    assert _aligned(x, exact) == pytest.approx(1.0, abs=1e-12)
    assert np.iscomplexobj(x)


def test_factor_beyond_the_float_range_gives_infinite_moduli_not_an_error():
    # one point's Magnus step overflowed (an extreme frequency): its multipliers are inf in
    # modulus (unstable), as monodromy_eigenvalues gives for an overflowing Φ(T); the other
    # point of the batch keeps its exact spectrum (an upper-triangular product)
    from thrustdyn.solvers.stability import matched_distance

    F = np.tile(np.eye(2), (2, 3, 1, 1))
    F[0, 1] = [[np.inf, 1.0], [1.0, 2.0]]
    F[1] = [[0.5, 0.1], [0.0, 0.25]]
    with np.errstate(all="raise"):
        spec = product_spectrum(F, np.zeros(2))
    assert np.all(np.isposinf(spec.log_modulus[0]))
    np.testing.assert_allclose(np.sort(spec.log_modulus[1]), np.log([0.25**3, 0.5**3]),
                               rtol=1e-12)
    assert np.all(np.isfinite(spec.phase))
    assert matched_distance(np.array([np.inf + 0j, 1.0]), np.array([np.inf + 0j, 1.0])) \
        == np.inf
