"""Chains declare the jumps of their films' laws (models.axial.chain_load.film_force_jumps), so that
the Floquet multipliers of an orbit that crosses one carry the saltation (solvers/saltation.py).

The chain: a collar on a film to ground whose law F(x) = k·(x₀ − x) − J·[x > x_J] (a side that
ends at x_J, its load J dropping to zero; its damping c + Δc·[x > x_J]) and a disc on a spring
to the collar, forced on the collar. Checked against two things the declaration does not
produce: the internal force's own jump across x_J, and the monodromy of the period map by
event-located time integration (finite differences, solvers.event_integration).
"""

from dataclasses import dataclass

import numpy as np
import pytest

from thrustdyn.bearing.force_law import LawJump
from thrustdyn.models.axial.chain import AxialChain, FilmLink, Mass, SpringLink
from thrustdyn.models.axial.chain_elements import GROUND
from thrustdyn.solvers.adaptive_harmonics import newton_damped, resample_coefficients
from thrustdyn.solvers.event_integration import integrate_with_events
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, linear_guess
from thrustdyn.solvers.stability import floquet_multipliers_batch
from thrustdyn.solvers.system import force_jumps

K, C, J, DC, X0, XJ, CL = 1.0, 0.05, 0.3, 0.02, 0.5, 0.7, 1.0
M1, M2, K2, A = 1.0, 0.5, 2.0, 0.3
OMEGA_RELATIVE, A_RELATIVE = 2.0, 1.8  # below the masses' relative mode (ω = 3)


@dataclass(frozen=True)
class EndingLaw:
    """F = k·(x₀ − x) − J·[x > x_J], C = c + Δc·[x > x_J] on (0, cl); declares its jump."""

    clearance_m: float = CL

    def force(self, x):
        x = np.asarray(x, float)
        return K * (X0 - x) - J * (x > XJ), np.full_like(x, -K)

    def damping(self, x):
        x = np.asarray(x, float)
        return C + DC * (x > XJ), np.zeros_like(x)

    def force_jumps(self):
        return (LawJump(XJ, -J, DC),)


def chain(orientation=1, disc_on_film=False, amplitude_N=A):
    masses = (Mass("collar", M1), Mass("disc", M2))
    pads = "disc" if disc_on_film else GROUND
    links = (FilmLink("film", pads, "collar", EndingLaw(), X0, orientation),
             SpringLink("shaft", "collar", "disc", K2),
             SpringLink("disc support", "disc", GROUND, 0.5))
    return AxialChain(masses, links, excitation_N={"collar": amplitude_N})


@pytest.mark.parametrize("orientation", [1, -1])
def test_declared_jump_is_the_internal_force_s_own(orientation):
    ch = chain(orientation)
    (jump,) = force_jumps(ch)
    assert jump.dof == 0
    eps = 1e-9
    v = np.array([0.2, -0.1])
    below, above = (np.array([jump.position_m + s * eps, 0.0]) for s in (-1.0, 1.0))
    f_lo, _, c_lo = ch.internal_force(below, v)
    f_hi, _, c_hi = ch.internal_force(above, v)
    assert f_hi - f_lo == pytest.approx(jump.jump_N(v), abs=1e-8)
    assert c_hi - c_lo == pytest.approx(jump.damping_N_s_m, abs=1e-12)
    assert ch.undeclared_jump_films == ()


@pytest.mark.parametrize("orientation", [1, -1])
def test_a_film_between_two_moving_masses_declares_its_relative_jump(orientation):
    ch = chain(orientation, disc_on_film=True)
    (jump,) = force_jumps(ch)
    assert jump.dof is None
    assert jump.normal == pytest.approx(orientation * np.array([1.0, -1.0]))  # s·(u_c − u_d)
    assert ch.undeclared_jump_films == ()
    eps = 1e-11
    v = np.array([0.2, -0.1])
    base = np.array([0.3, -0.05])  # a state off the axes: the surface is c·u = position
    c = jump.surface_normal(2)
    on = base + (jump.position_m - c @ base) / (c @ c) * c
    assert c @ on == pytest.approx(jump.position_m)
    f_lo, _, c_lo = ch.internal_force(on - eps * c, v)
    f_hi, _, c_hi = ch.internal_force(on + eps * c, v)
    assert f_hi - f_lo == pytest.approx(jump.jump_N(v), abs=1e-8)
    assert c_hi - c_lo == pytest.approx(jump.damping_N_s_m, abs=1e-12)


def _orbit(ch, w, H=30, N=2048):
    """The HB orbit at H = 10, then carried to H (Newton on a jumping residual wants a near
    start)."""
    b0 = FourierBasis(10, 256)
    q0, _, _ = newton_damped(HarmonicBalance(ch, b0), linear_guess(ch, b0, w, np.zeros(2)), w)
    hb = HarmonicBalance(ch, FourierBasis(H, N))
    q, _, _ = newton_damped(hb, resample_coefficients(q0, 2, H), w)
    return hb, q


def _period_monodromy(ch, w, y0, h=1e-6):
    """Φ(T) by central differences of the event-located period map."""
    jump = force_jumps(ch)[0]
    T = 2 * np.pi / w

    def edges(x):
        return np.atleast_2d(jump.surface_series(np.asarray(x).T).T - jump.position_m)

    def flow(y):
        r = integrate_with_events(ch, (0.0, T), y[:2], y[2:], edges, w,
                                  t_eval_s=np.array([T]), rtol=1e-10, atol=1e-13)
        return np.concatenate(r.final_state)

    cols = [(flow(y0 + h * e) - flow(y0 - h * e)) / (2 * h) for e in np.eye(4)]
    return np.array(cols).T, flow(y0)


@pytest.mark.parametrize("orientation", [1, -1])
def test_multipliers_across_the_jump_match_time_integration(orientation):
    ch = chain(orientation)
    w = 0.7
    hb, q = _orbit(ch, w)
    Q = q.reshape(-1, 2)
    jump = force_jumps(ch)[0]
    X = hb.basis.E @ Q
    assert X[:, 0].min() < jump.position_m < X[:, 0].max()  # the orbit crosses the jump
    y0 = np.concatenate([hb.basis.E[0] @ Q, w * (hb.basis.E[0] @ (hb.basis.D @ Q))])
    phi, y_T = _period_monodromy(ch, w, y0)
    assert y_T == pytest.approx(y0, abs=2e-3)  # near the integrator's periodic orbit (HB at a jump)
    exact = np.sort_complex(np.linalg.eigvals(phi))
    mu = np.sort_complex(floquet_multipliers_batch(hb, np.append(q, w)[None], "auto")[0])
    assert mu == pytest.approx(exact, abs=2e-2)

    class Undeclared:  # the same chain without its declaration: no saltation
        def __init__(self, inner):
            self._inner = inner

        def __getattr__(self, name):
            if name == "force_jumps":
                raise AttributeError(name)
            return getattr(self._inner, name)

    hb_plain = HarmonicBalance(Undeclared(ch), hb.basis)
    plain = np.sort_complex(floquet_multipliers_batch(hb_plain, np.append(q, w)[None],
                                                      "magnus")[0])
    assert np.max(np.abs(plain - exact)) > 10 * np.max(np.abs(mu - exact))


class _Undeclared:
    """A system without its ``force_jumps`` declaration: the multipliers lack the saltation."""

    def __init__(self, inner):
        self._inner = inner

    def __getattr__(self, name):
        if name == "force_jumps":
            raise AttributeError(name)
        return getattr(self._inner, name)


@pytest.mark.parametrize("orientation", [1, -1])
def test_multipliers_across_a_relative_jump_match_time_integration(orientation):
    """The film between the two moving masses jumps on their relative position: with its
    declaration the multipliers follow the event-located monodromy; without it, they do not."""
    ch = chain(orientation, disc_on_film=True, amplitude_N=A_RELATIVE)
    w = OMEGA_RELATIVE
    hb, q = _orbit(ch, w)
    Q = q.reshape(-1, 2)
    jump = force_jumps(ch)[0]
    s = jump.surface_series(hb.basis.E @ Q)
    assert s.min() < jump.position_m < s.max()  # the orbit crosses the relative jump
    y0 = np.concatenate([hb.basis.E[0] @ Q, w * (hb.basis.E[0] @ (hb.basis.D @ Q))])
    phi, y_T = _period_monodromy(ch, w, y0)
    assert y_T == pytest.approx(y0, abs=2e-3)
    exact = np.sort_complex(np.linalg.eigvals(phi))
    mu = np.sort_complex(floquet_multipliers_batch(hb, np.append(q, w)[None], "auto")[0])
    plain = np.sort_complex(floquet_multipliers_batch(HarmonicBalance(_Undeclared(ch), hb.basis),
                                                      np.append(q, w)[None], "magnus")[0])
    err, err_plain = np.max(np.abs(mu - exact)), np.max(np.abs(plain - exact))
    assert err < 2e-2
    assert err_plain > 10 * err


def test_event_steady_state_through_the_relative_jump():
    """The two-mass chain with the film between its masses, integrated with the relative jump
    as its event (solvers.event_steady_state): periodic of period 1, on the HB orbit (the
    relative displacement's amplitude), and crossing the jump twice a period."""
    from thrustdyn.solvers.event_steady_state import event_steady_state

    ch = chain(1, disc_on_film=True, amplitude_N=A_RELATIVE)
    w = OMEGA_RELATIVE
    hb, q = _orbit(ch, w)
    Q = q.reshape(-1, 2)
    jump = force_jumps(ch)[0]
    c = jump.surface_normal(2)
    y0 = hb.basis.E[0] @ Q, w * (hb.basis.E[0] @ (hb.basis.D @ Q))
    st = event_steady_state(ch, w, *y0, output=c, transient_periods=60, section_periods=8,
                            max_period=2, rtol=1e-10, atol_m=1e-13)
    assert (st.state.kind, st.state.period) == ("periodic", 1)
    rel = hb.basis.E @ Q @ c
    assert st.amplitude_m == pytest.approx(np.ptp(rel) / 2, rel=1e-2)
    assert st.crossings_per_period == pytest.approx(2.0)
