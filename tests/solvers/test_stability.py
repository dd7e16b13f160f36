"""Floquet stability: Hill's method vs the monodromy matrix, and vs an exact linear case."""

import numpy as np
import pytest

from support.hb_systems import Duffing
from support.analytic_bearing import InverseSquareBearing
from thrustdyn.models.axial.one_mass import OneMassAxialModel
from thrustdyn.solvers.continuation import frequency_response
from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, solve_hb
from thrustdyn.solvers.stability import (
    floquet_multipliers_hill, floquet_multipliers_monodromy, is_stable,
)


def _match(a, b):
    """Max distance between two multiplier sets, paired greedily."""
    b = list(b)
    worst = 0.0
    for x in a:
        j = int(np.argmin([abs(x - y) for y in b]))
        worst = max(worst, abs(x - b.pop(j)))
    return worst


def test_linear_oscillator_exponents_are_exact():
    """x'' + c x' + x = P sin Ωt: multipliers exp(λT), λ = −c/2 ± i√(1 − c²/4)."""
    sys = Duffing(gamma=0.0)
    w = 0.7
    sol = solve_hb(sys, w, harmonics=5)
    hb = HarmonicBalance(sys, FourierBasis(5, 44))
    lam = -0.025 + 1j * np.sqrt(1 - 0.025**2)
    exact = np.exp(np.array([lam, lam.conjugate()]) * 2 * np.pi / w)
    assert _match(floquet_multipliers_hill(hb, sol.q, w), exact) < 1e-10


@pytest.mark.parametrize("selection", ["symmetric", "imag"])
def test_hill_agrees_with_monodromy_on_the_duffing_branches(selection):
    r = frequency_response(Duffing(), (0.5, 1.6), harmonics=7, stability=False)
    hb = HarmonicBalance(Duffing(), FourierBasis(7, r.n_samples))
    idx = np.linspace(2, r.n_points - 3, 9).astype(int)
    f1, f2 = (f.index for f in r.folds)
    idx = np.r_[idx, (f1 + f2) // 2]  # one surely on the unstable branch
    n_unstable = 0
    for i in idx:
        q, w = r.coefficients_m[i].ravel(), r.omega_rad_s[i]
        rho_h = floquet_multipliers_hill(hb, q, w, selection=selection)
        rho_m = floquet_multipliers_monodromy(hb, q, w)
        assert _match(rho_h, rho_m) < 1e-6 * max(1.0, np.abs(rho_m).max())
        assert is_stable(rho_h) == is_stable(rho_m)
        n_unstable += not is_stable(rho_m)
    assert n_unstable >= 1


def test_hill_agrees_with_monodromy_on_a_bearing_law():
    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 7.3e3)
    m = OneMassAxialModel(213.0, (law, law), static_load_N=2000.0, excitation_N=700.0)
    w0 = 2 * np.pi * m.linearised().natural_frequency_Hz
    hb = HarmonicBalance(m, FourierBasis(7, 60))
    for w in (0.8 * w0, 1.05 * w0):
        sol = solve_hb(m, w, harmonics=7, n_samples=60)
        rho_h = floquet_multipliers_hill(hb, sol.q, w)
        rho_m = floquet_multipliers_monodromy(hb, sol.q, w)
        assert _match(rho_h, rho_m) < 1e-6


def test_two_dof_chain_hill_agrees_with_monodromy():
    from support.hb_systems import TwoMassDuffing

    sys2 = TwoMassDuffing()
    r = frequency_response(sys2, (0.8, 1.3), harmonics=7)
    assert r.success and len(r.folds) == 2
    hb = HarmonicBalance(sys2, FourierBasis(7, r.n_samples))
    for i in np.linspace(0, r.n_points - 1, 6).astype(int):
        q, w = r.coefficients_m[i].ravel(), r.omega_rad_s[i]
        rho_m = floquet_multipliers_monodromy(hb, q, w)
        # Hill sees the variational equation of the truncated HB orbit: agreement limited by
        # the H = 7 truncation of this strongly nonlinear chain (≈ 2e-6 at H = 5)
        assert _match(r.multipliers[i], rho_m) < 1e-6
        assert r.stable[i] == is_stable(rho_m) or r.is_fold[i]


def _public_axial_chain(n):
    """The public AxialChain of benchmarks/bench_coupled.py with n ≥ 2 DOFs: a shaft of n − 1
    equal masses (213 kg in all, 5e9 N/m springs), its first mass on an inverse-square film to a
    50 kg housing on a 1e9 N/m support (a housing mode ≈ 710 Hz, above H·ω at 120 Hz, H = 5)."""
    from thrustdyn.models.axial.chain import AxialChain
    from thrustdyn.models.axial.chain_elements import GROUND, FilmLink, Mass, SpringLink

    cl = 260e-6
    law = InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, 6e4)
    masses = [Mass(f"s{i}", 213.0 / (n - 1)) for i in range(n - 1)] + [Mass("housing", 50.0)]
    links = [SpringLink(f"k{i}", f"s{i}", f"s{i + 1}", 5e9, 1e3) for i in range(n - 2)]
    links += [SpringLink("support", "housing", GROUND, 1e9, 1e4),
              FilmLink("film", "housing", "s0", law, cl / 2)]
    return AxialChain(masses, links, thrust_N={"s0": 2e3}, excitation_N={"s0": 700.0})


@pytest.mark.parametrize("n", [2, 5])
def test_hill_on_a_public_chain_with_a_fast_housing_mode_equals_an_integrated_monodromy(n):
    """On the 2- and 5-DOF public AxialChain at 120 Hz (H = 5) the truncated Hill spectrum has
    no member of the fast classes within |Im λ| < ω/2, so the smallest-|Im| picks filled up with
    copies λ ± ikω of the slow class (its multiplier 2n times: 0.77 and 0.93 off). Hill's
    multipliers ('auto' selection, single point and batch) equal those of the variational
    equation integrated by DOP853 (rtol 1e-11) to 1e-8, and the set holds distinct moduli."""
    from thrustdyn.solvers.stability import floquet_multipliers_batch

    chain = _public_axial_chain(n)
    w = 2 * np.pi * 120.0
    sol = solve_hb(chain, w, harmonics=5)
    hb = HarmonicBalance(chain, FourierBasis(5, sol.n_samples))
    reference = floquet_multipliers_monodromy(hb, sol.q, w)
    assert np.ptp(np.abs(reference)) > 0.5  # slow and fast classes: not one repeated modulus
    hill = floquet_multipliers_hill(hb, sol.q, w)
    batch = floquet_multipliers_batch(hb, np.r_[sol.q, w][None], "hill")[0]
    assert _match(hill, reference) < 1e-8
    assert _match(batch, reference) < 1e-8


def test_the_imag_selection_asked_explicitly_is_refused_where_it_takes_a_class_twice():
    """On the 2-DOF public chain at 120 Hz (above) the smallest-|Im| picks are copies of the
    slow class: 'imag' asked by name gave the slow multiplier four times (0.77 off the
    integrated monodromy); it now refuses the point in one line, as 'auto' falls back there."""
    from thrustdyn.errors import InputError

    chain = _public_axial_chain(2)
    w = 2 * np.pi * 120.0
    sol = solve_hb(chain, w, harmonics=5)
    hb = HarmonicBalance(chain, FourierBasis(5, sol.n_samples))
    with pytest.raises(InputError, match="selection = 'imag'"):
        floquet_multipliers_hill(hb, sol.q, w, selection="imag")


def _mathieu_tongue(n):
    """n uncoupled QuadraticOscillators on the prescribed orbit x_i = cos τ at ω = 1 (H = 10):
    each DOF a damped Mathieu equation in the first tongue, two distinct real negative
    multipliers per DOF (their exponents σ ± iω/2 tie at spectral centroid ∓1/2)."""
    from support.hb_systems import QuadraticOscillators

    s = QuadraticOscillators([0.25, 0.27][:n], [0.1, 0.15][:n], [0.01, 0.02][:n])
    H = 10
    hb = HarmonicBalance(s, FourierBasis(H, 64))
    Q = np.zeros((2 * H + 1, n))
    Q[1] = 1.0
    return hb, Q.ravel(), 1.0


@pytest.mark.parametrize("n", [1, 2])
@pytest.mark.parametrize("selection", ["auto", "symmetric"])
def test_hill_keeps_each_negative_real_multiplier_once(n, selection):
    """Two distinct negative real multipliers per DOF (-1.796, -0.523 for DOF 1; -2.249, -0.392
    for DOF 2, by DOP853). The centroid selection kept both members σ ± iω/2 of one class (the
    same multiplier twice, another lost: 1.27 and 1.73 off); one per class, Hill's multipliers
    (single point and batch) equal the integrated monodromy's to 1e-9."""
    from thrustdyn.solvers.stability import floquet_multipliers_batch

    hb, q, w = _mathieu_tongue(n)
    reference = floquet_multipliers_monodromy(hb, q, w)
    assert np.all(np.abs(reference.imag) < 1e-9) and np.all(reference.real < 0)
    assert np.min(np.diff(np.sort(reference.real))) > 0.1  # distinct multipliers
    assert _match(floquet_multipliers_hill(hb, q, w, selection), reference) < 1e-9
    batch = floquet_multipliers_batch(hb, np.r_[q, w][None], "hill")[0]
    assert _match(batch, reference) < 1e-9


@pytest.mark.parametrize("eps", [1e-12, -1e-12, 2e-12])
def test_hill_tied_multipliers_do_not_flip_under_a_1e12_perturbation(eps):
    """Scaling the orbit by 1 + ε, |ε| ~ 1e-12, moves the multipliers by round-off only: the tie
    of the four candidates at centroid ±1/2 per DOF no longer decides which multiplier is kept
    (before, ε = 1e-12 and −1e-12 gave sets 1.86 and 0.45 apart from the truth)."""
    hb, q, w = _mathieu_tongue(2)
    base = floquet_multipliers_hill(hb, q, w)
    perturbed = floquet_multipliers_hill(hb, q * (1.0 + eps), w)
    assert _match(perturbed, base) < 1e-9
    assert _match(base, floquet_multipliers_monodromy(hb, q, w)) < 1e-9


def test_a_monodromy_beyond_the_float_range_is_unstable_not_an_error():
    """A product of steps that overflowed gives inf multipliers (unstable); the other matrices
    of the stack keep their eigenvalues (a rotation: e^{±iθ})."""
    from thrustdyn.solvers.stability import monodromy_eigenvalues

    theta = 0.3
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    stack = np.stack([rot, np.array([[np.inf, 0.0], [0.0, 1.0]]), np.full((2, 2), np.nan)])
    mu = monodromy_eigenvalues(stack)
    assert np.allclose(np.sort_complex(mu[0]), np.sort_complex(np.exp([-1j * theta, 1j * theta])))
    assert np.all(np.isinf(mu[1])) and np.all(np.isinf(mu[2]))


def test_one_dof_magnus_exponents_are_those_of_the_matrix_formula():
    """The one-DOF Magnus exponents written on the 2 × 2 entries equal the general formula
    on stacked matrices (α₁, α₂, α₃ assembled as blocks, commutators by matrix products), to
    round-off, for random stiffness and damping samples, uniform and split steps."""
    from thrustdyn.solvers.stability import _exponents_one_dof, _magnus_exponent

    rng = np.random.default_rng(11)
    p, ns = 4, 9
    mk = 1.0 + 0.5 * rng.normal(size=(p, ns, 3))
    mc = 0.1 * rng.normal(size=(p, ns, 3))
    w = rng.uniform(0.5, 2.0, size=p)
    for h in (2 * np.pi / ns, rng.uniform(0.1, 1.0, size=(p, ns))):
        kappa = np.sqrt(np.max(np.abs(mk), axis=(1, 2))) / w
        kt = -mk / (w**2 * kappa)[:, None, None]
        ct = -mc / w[:, None, None]
        hh = np.broadcast_to(h, (p, ns))
        A = np.zeros((3, p, ns, 2, 2))
        A[:, :, :, 0, 1] = kappa[:, None]
        A[:, :, :, 1, 0] = np.moveaxis(kt, 2, 0)
        A[:, :, :, 1, 1] = np.moveaxis(ct, 2, 0)
        s = hh[..., None, None]
        a1 = s * A[1]
        a2 = np.sqrt(15.0) * s / 3.0 * (A[2] - A[0])
        a3 = 10.0 * s / 3.0 * (A[2] - 2.0 * A[1] + A[0])
        expected = _magnus_exponent(a1, a2, a3)
        got = _exponents_one_dof(mk, mc, w, h)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-14 * np.abs(expected).max())
