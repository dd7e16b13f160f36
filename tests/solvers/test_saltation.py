"""The Floquet stability of orbits that cross a jump of the force law (solvers/saltation.py).

A 1-DOF oscillator m·x'' + c·x' + k·x + J·[x > x_j] = A·sin ωt has the same Jacobians k, c on
both sides of x_j: the monodromy without the saltation term is exp(A_lin·T) whatever the orbit
(always stable). Its exact piecewise orbit (closed form on each piece, crossings by Brent) gives
the exact monodromy exp(A(T − t₂))·S₂·exp(A(t₂ − t₁))·S₁·exp(A·t₁), S = [[1, 0], [−J/(m|v|), 1]].
The orbit's Fourier series, fed to the HB stability, must give those multipliers; time
integration through the jump (solvers.event_integration, located events) decides which orbits
are stable.
"""

from dataclasses import dataclass, field, replace

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from thrustdyn.errors import InputError
from thrustdyn.solvers.event_integration import integrate_with_events
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.harmonic_balance import HarmonicBalance
from thrustdyn.solvers.saltation import JumpCrossing, crossing_points, jump_crossings, \
    saltation_matrix
from thrustdyn.solvers.stability import floquet_multipliers_batch, monodromy_magnus_saltation, \
    monodromy_matrix, stability_method_for
from thrustdyn.solvers.system import ForceJump, force_jumps

M, C, K, J, XJ, A = 1.0, 0.05, 1.0, 0.5, 0.2, 0.5


@dataclass(frozen=True)
class JumpOscillator:
    """f = c·v + k·x + J·[x > x_j] (+ Δc·v·[x > x_j]), declaring its jump."""

    c: float = C
    k: float = K
    J: float = J
    xj: float = XJ
    A: float = A
    dc: float = 0.0
    declare: bool = True
    n_dof: int = field(default=1, init=False)

    @property
    def mass_matrix(self):
        return np.array([[M]])

    @property
    def static_force(self):
        return np.zeros(1)

    @property
    def excitation(self):
        return np.array([self.A])

    def internal_force(self, x, v):
        x, v = np.asarray(x, float), np.asarray(v, float)
        up = x > self.xj
        f = (self.c + self.dc * up) * v + self.k * x + self.J * up
        n = x.shape[-1]
        return f, np.full((1, 1, n), self.k), (self.c + self.dc * up).reshape(1, 1, n)

    def gaps(self, x):
        return np.zeros((0, np.shape(x)[-1]))

    @property
    def force_jumps(self):
        if not self.declare:
            return None
        return (ForceJump(0, self.xj, np.array([self.J]), np.array([[self.dc]])),)


class ExactOrbit:
    """The exact piecewise solution of JumpOscillator (dc = 0) at ω."""

    def __init__(self, w):
        self.w = w
        self.lam, self.V = np.linalg.eig(np.array([[0.0, 1.0], [-K / M, -C / M]]))
        self.Vi = np.linalg.inv(self.V)
        self.z = A / (K - M * w**2 + 1j * C * w)

    def expm(self, t):
        E = np.exp(np.multiply.outer(np.asarray(t, float), self.lam))
        return np.real(np.einsum("ij,...j,jk->...ik", self.V, E, self.Vi))

    def flow(self, y0, t0, t, piece):
        def yp(s):
            e = self.z * np.exp(1j * self.w * np.asarray(s, float))
            return np.stack([e.imag, (1j * self.w * e).imag], -1)

        e = np.array([-J * piece / K, 0.0])
        return yp(t) + e + np.einsum("...ik,k->...i", self.expm(np.asarray(t) - t0),
                                     y0 - yp(t0) - e)

    def period(self, y0):
        """y(T) and the crossings (t, y, piece before) of one period from y0."""
        T = 2 * np.pi / self.w
        t, y, piece, out = 0.0, np.asarray(y0, float), int(y0[0] > XJ), []
        while True:
            grid = np.linspace(t, T, max(3, int(200 * (T - t) / T) + 2))
            ys = self.flow(y, t, grid, piece)
            leave = (ys[1:, 0] > XJ) != bool(piece)
            if not leave.any():
                return ys[-1], out
            i = int(np.argmax(leave))
            t0_, y0_, p0_ = t, y, piece
            tc = brentq(lambda s: self.flow(y0_, t0_, s, p0_)[0] - XJ, grid[i], grid[i + 1],
                        xtol=1e-15, rtol=1e-15)
            y = self.flow(y, t, tc, piece)
            out.append((tc, y.copy(), piece))
            t, piece = tc, 1 - piece

    def orbit(self, y0):
        return fsolve(lambda y: self.period(y)[0] - y, y0, xtol=1e-13)

    def monodromy(self, y0):
        T = 2 * np.pi / self.w
        Phi, t = np.eye(2), 0.0
        for tc, yc, _ in self.period(y0)[1]:
            S = np.eye(2)
            S[1, 0] = -J / (M * abs(yc[1]))
            Phi = S @ self.expm(tc - t) @ Phi
            t = tc
        return self.expm(T - t) @ Phi

    def coefficients(self, y0, H, n=4096):
        """The orbit's real Fourier coefficients (1, cos τ, sin τ, ...) up to H."""
        T = 2 * np.pi / self.w
        _, cross = self.period(y0)
        starts = [(0.0, np.asarray(y0, float), int(y0[0] > XJ))] + [
            (tc, yc, 1 - p) for tc, yc, p in cross]
        t = T * np.arange(n) / n
        x = np.empty(n)
        for i, ti in enumerate(t):
            t0, ys, p = max((s for s in starts if s[0] <= ti), key=lambda s: s[0])
            x[i] = self.flow(ys, t0, ti, p)[0]
        c = np.fft.rfft(x) / n
        q = np.zeros(2 * H + 1)
        q[0] = c[0].real
        q[1::2], q[2::2] = 2 * c[1:H + 1].real, -2 * c[1:H + 1].imag
        return q


def _exact(w):
    ex = ExactOrbit(w)
    y = np.zeros(2)
    for _ in range(100):  # onto the attractor (or near the period-1 orbit), then Newton
        y = ex.period(y)[0]
    return ex, ex.orbit(y)


@pytest.fixture(scope="module")
def orbits():
    return {w: _exact(w) for w in (1.0, 0.7)}


def _point(ex, y0, H):
    hb = HarmonicBalance(JumpOscillator(), FourierBasis(H, 4 * (2 * H + 1)))
    return hb, np.append(ex.coefficients(y0, H), ex.w)


def test_saltation_matrix_is_the_stiffness_impulse_either_way():
    jump = ForceJump(0, XJ, np.array([J]), np.array([[0.3]]))
    for v in (2.0, -2.0):
        S = saltation_matrix(np.array([[M]]), JumpCrossing(0.0, jump, np.array([XJ]),
                                                           np.array([v])))
        # upwards Δf = J + Δc·v over v; downwards −(J + Δc·v) over v < 0: both −(J + Δc v)/|v|
        assert S == pytest.approx(np.array([[1.0, 0.0], [-(J + 0.3 * v) / (M * 2.0), 1.0]]))


def test_crossings_of_a_fourier_orbit_are_its_roots():
    basis = FourierBasis(3, 24)
    Q = np.array([[0.1], [0.5], [0.0], [0.0], [0.0], [0.0], [0.0]])  # x = 0.1 + 0.5 cos τ
    cr = jump_crossings(basis, Q, 2.0, force_jumps(JumpOscillator()))
    tau = np.arccos((XJ - 0.1) / 0.5)
    assert [c.tau_rad for c in cr] == pytest.approx([tau, 2 * np.pi - tau], abs=1e-12)
    assert [c.velocity_m_s[0] for c in cr] == pytest.approx(
        [-2.0 * 0.5 * np.sin(tau), 2.0 * 0.5 * np.sin(tau)])
    hb = HarmonicBalance(JumpOscillator(), basis)
    low = np.append(np.r_[0.1, 0.05, np.zeros(5)], 2.0)
    assert crossing_points(hb, np.array([np.append(Q.ravel(), 2.0), low])).tolist() == [True,
                                                                                         False]


@pytest.mark.parametrize("w, tol", [(1.0, 1e-5), (0.7, 1e-2)])
def test_monodromy_with_saltation_matches_the_exact_piecewise_one(orbits, w, tol):
    ex, y0 = orbits[w]
    exact = np.sort_complex(np.linalg.eigvals(ex.monodromy(y0)))
    assert len(ex.period(y0)[1]) == 2  # the orbit crosses the jump twice
    hb, y = _point(ex, y0, 40)
    magnus = np.sort_complex(np.linalg.eigvals(monodromy_magnus_saltation(hb, y)))
    dop = np.sort_complex(np.linalg.eigvals(monodromy_matrix(hb, y[:-1], w)))
    auto = np.sort_complex(floquet_multipliers_batch(hb, y[None], "auto")[0])
    for mu in (magnus, dop, auto):
        assert np.max(np.abs(mu - exact)) < tol
    # without the saltation term: the linear oscillator's exp(A·T), a stable complex pair
    hb0 = HarmonicBalance(JumpOscillator(declare=False), hb.basis)
    plain = floquet_multipliers_batch(hb0, y[None], "auto")[0]
    assert np.abs(plain) == pytest.approx(np.full(2, np.exp(-C / (2 * M) * 2 * np.pi / w)),
                                          rel=1e-6)
    assert np.max(np.abs(np.sort_complex(plain) - exact)) > 10 * tol


def test_the_error_falls_with_the_orbit_s_harmonics(orbits):
    ex, y0 = orbits[0.7]
    exact = np.sort_complex(np.linalg.eigvals(ex.monodromy(y0)))
    err = [np.max(np.abs(np.sort_complex(np.linalg.eigvals(
        monodromy_magnus_saltation(*_point(ex, y0, H)))) - exact)) for H in (20, 40, 80)]
    assert err[0] > err[1] > err[2]
    assert err[2] < 3e-3


def _period_map(system, w, y0, periods):
    T = 2 * np.pi / w
    r = integrate_with_events(system, (0.0, periods * T), np.array([y0[0]]), np.array([y0[1]]),
                              lambda x: x - XJ, w, t_eval_s=T * np.arange(periods + 1),
                              rtol=1e-11, atol=1e-13)
    return np.stack([r.x_m[0], r.v_m_s[0]], axis=1)


def test_time_integration_shows_which_orbits_are_stable(orbits):
    """ω = 1: multipliers 0.867 and 0.843: time integration from a perturbed start returns to
    the orbit, at the rate of the larger. ω = 0.7: a multiplier −1.4595 (a period doubling that
    the monodromy without saltation, a stable pair of modulus 0.80, cannot see): time
    integration leaves the orbit by that factor per period, alternating in sign, and does not
    return to a period-1 motion."""
    system = JumpOscillator()
    ex, y0 = orbits[1.0]
    mu = np.max(np.abs(np.linalg.eigvals(ex.monodromy(y0))))
    path = _period_map(system, 1.0, y0 + np.array([1e-4, 0.0]), 40)
    d = np.linalg.norm(path - y0, axis=1)
    assert d[-1] < 1e-2 * d[0]
    assert (d[40] / d[20]) ** (1 / 20) == pytest.approx(mu, abs=0.015)

    ex, y0 = orbits[0.7]
    mu = np.linalg.eigvals(ex.monodromy(y0))
    unstable = float(mu[np.argmax(np.abs(mu))].real)
    assert unstable == pytest.approx(-1.4595, abs=1e-3)
    path = _period_map(system, 0.7, y0 + np.array([1e-7, 0.0]), 100)
    dev = path[:, 0] - y0[0]
    assert dev[13] / dev[12] == pytest.approx(unstable, rel=2e-3)
    tail = path[-6:, 0]
    assert np.min(np.abs(np.diff(tail))) > 1e-2  # far from the period-1 orbit


def test_hill_and_condensed_refuse_at_a_crossing_and_auto_takes_magnus(orbits):
    ex, y0 = orbits[1.0]
    hb, y = _point(ex, y0, 10)
    assert stability_method_for(hb, "auto", y[None]) == "magnus"
    for method in ("hill", "condensed"):
        with pytest.raises(InputError, match="saltation"):
            stability_method_for(hb, method, y[None])
    far = np.zeros_like(y)
    far[-1] = 1.0
    far[2] = 0.01  # a small orbit about 0, below the jump: Hill is fine there
    assert stability_method_for(hb, "hill", far[None]) == "hill"
    assert floquet_multipliers_batch(hb, far[None], "hill")[0] == pytest.approx(
        floquet_multipliers_batch(hb, far[None], "magnus")[0], abs=1e-7)


def test_a_damping_jump_changes_the_monodromy_but_not_its_multipliers():
    """Δc beyond x_j with J = 0: the saltation −Δc·v/|v| = ∓Δc/m per crossing. It is the jump
    of the change of variables w = v + (Δc/m)·(x − x_j)·[x > x_j], continuous at x_j, which
    removes the damping's jump from the variational equation's crossings: the monodromy changes
    (its eigenvectors), its multipliers do not. The Magnus and DOP853 monodromies agree."""
    system = JumpOscillator(J=0.0, dc=0.4)
    basis = FourierBasis(8, 64)
    y = np.zeros(2 * 8 + 2)
    y[1], y[-1] = 0.5, 1.0
    hb = HarmonicBalance(system, basis)
    mu = np.sort_complex(np.linalg.eigvals(monodromy_magnus_saltation(hb, y)))
    Phi = monodromy_matrix(hb, y[:-1], 1.0)
    assert mu == pytest.approx(np.sort_complex(np.linalg.eigvals(Phi)), abs=1e-6)
    Phi0 = monodromy_matrix(HarmonicBalance(replace(system, declare=False), basis), y[:-1], 1.0)
    assert np.sort_complex(np.linalg.eigvals(Phi0)) == pytest.approx(mu, abs=1e-8)
    assert np.max(np.abs(Phi - Phi0)) > 1e-2


def test_a_frequency_response_across_a_jump_locates_its_crossings_once(monkeypatch):
    """The continuation's stability finds which orbits cross the jump once and hands that to
    the saltation Magnus spectra (and its note), which otherwise find it again; the
    multipliers from the handed crossings are those found afresh."""
    import thrustdyn.solvers.continuation as continuation
    import thrustdyn.solvers.saltation as saltation
    from thrustdyn.solvers.stability import floquet_spectra_magnus

    calls = []

    def counted(hb, points):
        calls.append(len(points))
        return crossing_points(hb, points)

    monkeypatch.setattr(continuation, "crossing_points", counted)
    monkeypatch.setattr(saltation, "crossing_points", counted)
    system = JumpOscillator(J=0.05)  # away from resonance: amplitude 0.4-0.5 across x_j
    response = continuation.frequency_response(system, (1.3, 1.5), harmonics=5, ds_max=0.1)
    assert response.success
    assert len(calls) == 1 and calls[0] == len(response.omega_rad_s)
    assert "cross a jump of the force law" in response.message
    hb = HarmonicBalance(system, FourierBasis(5, response.n_samples))
    Y = np.column_stack([response.coefficients_m.reshape(len(response.omega_rad_s), -1),
                         response.omega_rad_s])
    handed = floquet_spectra_magnus(hb, Y, 128 * 11, crossings=crossing_points(hb, Y))
    afresh = floquet_spectra_magnus(hb, Y, 128 * 11)
    assert np.array_equal(handed.log_modulus, afresh.log_modulus)
    assert np.array_equal(handed.phase, afresh.phase)


def test_hill_on_a_law_with_a_jump_no_orbit_reaches_checks_the_crossings_once(monkeypatch):
    """Hill's method is refused only where an orbit crosses the jump; that check, the spectra
    and the note share one search for the crossings."""
    import thrustdyn.solvers.continuation as continuation
    import thrustdyn.solvers.saltation as saltation

    calls = []

    def counted(hb, points):
        calls.append(len(points))
        return crossing_points(hb, points)

    monkeypatch.setattr(continuation, "crossing_points", counted)
    monkeypatch.setattr(saltation, "crossing_points", counted)
    response = continuation.frequency_response(JumpOscillator(J=0.05, xj=5.0), (1.3, 1.5),
                                               harmonics=5, ds_max=0.1, stability_method="hill")
    assert response.success and response.stability_method == "hill"
    assert len(calls) == 1
    assert "cross a jump" not in response.message


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_saltation_on_a_relative_surface_is_the_vector_field_formula(sign):
    """A jump on c·x = x_j (c = (1, −1): a film between two moving masses) against
    S = I + (F⁺ − F⁻)·nᵀ/(nᵀ·F⁻) built from the state's vector fields F(x, v) = (v, M⁻¹·(−f))
    on either side, n = (c, 0) (Leine & Nijmeijer 2004, §7.4), crossing either way."""
    M2 = np.array([[2.0, 0.3], [0.3, 1.0]])
    c = np.array([1.0, -1.0])
    force, damping = np.array([0.4, -0.4]), np.array([[0.1, -0.1], [-0.1, 0.1]])
    jump = ForceJump.on_surface(c, 0.2, force, damping)
    x = np.array([0.5, 0.3])
    v = sign * np.array([0.7, -0.2])  # c·v = ±0.9

    def field(x, v, above):
        f = np.array([[1.0, -0.5], [-0.5, 2.0]]) @ x + (force + damping @ v) * above
        return np.concatenate([v, -np.linalg.solve(M2, f)])

    before, after = (field(x, v, b) for b in ((0.0, 1.0) if sign > 0 else (1.0, 0.0)))
    n = np.concatenate([c, np.zeros(2)])
    expected = np.eye(4) + np.outer(after - before, n) / (n @ before)
    S = saltation_matrix(M2, JumpCrossing(0.0, jump, x, v))
    assert S == pytest.approx(expected, abs=1e-14)


def test_a_surface_on_one_dof_is_the_one_dof_jump():
    """ForceJump.on_surface(e_d, ...) is the one-DOF jump: same crossings, same saltation."""
    basis = FourierBasis(3, 24)
    Q = np.array([[0.1, 0.0], [0.5, 0.2], [0.0, 0.1], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0],
                  [0.0, 0.0]])
    force, damping = np.array([0.0, J]), np.array([[0.0, 0.0], [0.0, 0.2]])
    one = ForceJump(1, 0.15, force, damping)
    surface = ForceJump.on_surface([0.0, 1.0], 0.15, force, damping)
    a, b = (jump_crossings(basis, Q, 2.0, (j,)) for j in (one, surface))
    assert len(a) == 2
    assert [c.tau_rad for c in a] == [c.tau_rad for c in b]
    M2 = np.diag([1.0, 2.0])
    for ca, cb in zip(a, b):
        assert np.array_equal(saltation_matrix(M2, ca), saltation_matrix(M2, cb))


@dataclass(frozen=True)
class _Declaring:
    force_jumps: tuple
    n_dof: int = 2


@pytest.mark.parametrize("jump", [
    ForceJump(0, 0.1, np.zeros(2), np.zeros((2, 2)), np.array([1.0, -1.0])),  # both given
    ForceJump.on_surface([0.0, 0.0], 0.1, np.zeros(2), np.zeros((2, 2))),  # a zero normal
    ForceJump.on_surface([1.0, -1.0, 0.0], 0.1, np.zeros(2), np.zeros((2, 2))),  # wrong size
    ForceJump(None, 0.1, np.zeros(2), np.zeros((2, 2))),  # neither
])
def test_a_badly_declared_surface_is_refused(jump):
    with pytest.raises(InputError, match="force_jumps"):
        force_jumps(_Declaring((jump,)))
