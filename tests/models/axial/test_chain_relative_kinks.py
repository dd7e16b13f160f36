"""A film between two moving masses declares its law's kinks on their relative position
(models.axial.chain_load.film_force_kinks, solvers.system.ForceKink.on_surface), so the
Magnus monodromy splits its steps at an orbit's crossings of c·u = x_K − a and keeps its sixth
order there (solvers.stability.kink_split_edges).

The chain: a collar and a disc joined by a spring and by a film whose law stiffens beyond x_K,
F(x) = k·(x₀ − x) − k_K·max(x − x_K, 0) (continuous, its slope jumping by −k_K: a side's onset
of starvation in miniature), the disc on a spring to ground, forced on the collar. Checked
against what the declaration does not produce: the internal force's own slopes on both sides
of the surface, and the multipliers of an adaptive DOP853 monodromy of the same HB orbit
(rtol 1e-12, resolving the kink by its own error control); without the declaration the
default steps straddle the kink and are visibly off.
"""

from dataclasses import dataclass

import numpy as np
import pytest

from thrustdyn.models.axial.chain import AxialChain, FilmLink, Mass, SpringLink
from thrustdyn.models.axial.chain_elements import GROUND
from thrustdyn.solvers.adaptive_harmonics import newton_damped, resample_coefficients
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, linear_guess
from thrustdyn.solvers.stability import (
    _auto_choice, default_magnus_steps, floquet_multipliers_batch, floquet_multipliers_magnus,
    kink_split_edges, matched_distance, monodromy_matrix,
)
from thrustdyn.solvers.system import ForceKink, force_kinks

K, KK, C, X0, XK, CL = 1.0, 3.0, 0.05, 0.5, 0.62, 1.0
M1, M2, K2, A = 1.0, 0.5, 2.0, 1.8
OMEGA = 2.0
H = 24


@dataclass(frozen=True)
class StiffeningLaw:
    """F = k·(x₀ − x) − k_K·max(x − x_K, 0), C = c on (0, cl); declares its kink at x_K."""

    clearance_m: float = CL

    def force(self, x):
        x = np.asarray(x, float)
        return K * (X0 - x) - KK * np.maximum(x - XK, 0.0), -K - KK * (x > XK)

    def damping(self, x):
        x = np.asarray(x, float)
        return np.full_like(x, C), np.zeros_like(x)

    def force_kinks(self):
        return (XK,)


def chain(orientation=1):
    masses = (Mass("collar", M1), Mass("disc", M2))
    links = (FilmLink("film", "disc", "collar", StiffeningLaw(), X0, orientation),
             SpringLink("shaft", "collar", "disc", K2),
             SpringLink("disc support", "disc", GROUND, 0.5))
    return AxialChain(masses, links, excitation_N={"collar": A})


class _Undeclared:
    """A system without its ``force_kinks`` declaration: the Magnus steps straddle the kink."""

    def __init__(self, inner):
        self._inner = inner

    def __getattr__(self, name):
        if name == "force_kinks":
            raise AttributeError(name)
        return getattr(self._inner, name)


def _orbit(ch, w):
    b0 = FourierBasis(10, 256)
    q0, _, _ = newton_damped(HarmonicBalance(ch, b0), linear_guess(ch, b0, w, np.zeros(2)), w)
    hb = HarmonicBalance(ch, FourierBasis(H, 16 * H))
    q, _, _ = newton_damped(hb, resample_coefficients(q0, 2, H), w)
    return hb, q


@pytest.mark.parametrize("orientation", [1, -1])
def test_the_film_between_the_masses_declares_its_kink_on_their_relative_position(orientation):
    ch = chain(orientation)
    (kink,) = force_kinks(ch)
    assert kink.dof is None
    assert kink.normal == pytest.approx(orientation * np.array([1.0, -1.0]))  # s·(u_c − u_d)
    assert ch.undeclared_jump_films == ()
    c = kink.surface_normal(2)
    base = np.array([0.3, -0.05])  # a state off the axes: the surface is c·u = position
    on = base + (kink.position_m - c @ base) / (c @ c) * c
    v, eps = np.array([0.2, -0.1]), 1e-7
    f_lo, k_lo, _ = ch.internal_force(on - eps * c, v)
    f_hi, k_hi, _ = ch.internal_force(on + eps * c, v)
    assert np.max(np.abs(f_hi - f_lo)) < 4 * eps * np.max(np.abs(k_hi))  # continuous
    # the film's stiffness jumps by k_K, along d·dᵀ (d = ±(1, −1) over collar, disc)
    assert k_hi - k_lo == pytest.approx(KK * np.array([[1.0, -1.0], [-1.0, 1.0]]), abs=1e-9)


def test_a_relative_kink_on_a_unit_normal_is_the_one_dof_kink_exactly():
    """ForceKink.on_surface(e_d, x) splits the steps where ForceKink(d, x) does, bit for bit."""
    ch = chain()
    hb, q = _orbit(ch, OMEGA)
    y = np.append(q, OMEGA)[None]
    Q = q.reshape(-1, 2)
    x0 = float(np.median(hb.basis.E @ Q[:, 0]))  # a level the collar crosses

    class OneDof(_Undeclared):
        force_kinks = (ForceKink(0, x0),)

    class Surface(_Undeclared):
        force_kinks = (ForceKink.on_surface([1.0, 0.0], x0),)

    ns = default_magnus_steps(H)
    a = kink_split_edges(HarmonicBalance(OneDof(ch), hb.basis), y, ns)
    b = kink_split_edges(HarmonicBalance(Surface(ch), hb.basis), y, ns)
    assert a.shape[1] > ns + 1  # the orbit crosses the level
    assert np.array_equal(a, b)


@pytest.mark.parametrize("orientation", [1, -1])
def test_split_steps_give_the_adaptive_monodromy_and_unsplit_ones_do_not(orientation):
    ch = chain(orientation)
    hb, q = _orbit(ch, OMEGA)
    (kink,) = force_kinks(ch)
    s = kink.surface_series(hb.basis.E @ q.reshape(-1, 2))
    assert s.min() < kink.position_m < s.max()  # the orbit crosses the relative kink
    y = np.append(q, OMEGA)[None]
    reference = np.linalg.eigvals(monodromy_matrix(hb, q, OMEGA, rtol=1e-12, atol=1e-14))
    ns = default_magnus_steps(H)
    assert _auto_choice(hb, y) == ("magnus", ns)
    split = floquet_multipliers_magnus(hb, y, ns)[0]
    assert matched_distance(split, reference) < 1e-9
    assert matched_distance(floquet_multipliers_batch(hb, y)[0], reference) < 1e-9
    plain = floquet_multipliers_magnus(HarmonicBalance(_Undeclared(ch), hb.basis), y, ns)[0]
    assert matched_distance(plain, reference) > 1e3 * matched_distance(split, reference)
    assert matched_distance(plain, reference) > 1e-7


def test_the_event_integration_stops_on_the_relative_kink():
    """solvers.event_steady_state.switching_surfaces: the kink's row is c·u − x_K at any state
    (the relative position, not one DOF's)."""
    from thrustdyn.solvers.event_steady_state import switching_surfaces

    ch = chain(-1)
    (kink,) = force_kinks(ch)
    x = np.array([[0.3, -0.2, 0.1], [-0.05, 0.4, 0.1]])  # (n, N) states
    rows = switching_surfaces(ch)(x)
    assert rows.shape == (1, 3)
    np.testing.assert_allclose(rows[0], -(x[0] - x[1]) - kink.position_m, rtol=1e-15)
