"""The fast paths of the solvers against their reference formulations.

- the n-DOF AFT Jacobian by one reshaped matrix product = the einsum definition;
- the batched Padé exponential = scipy.linalg.expm;
- the Magnus monodromy from the HB orbit = the DOP853 monodromy (rtol 1e-11) and Hill's
  multipliers, with its sixth order of convergence;
- the stability method chosen by size gives the same stable / unstable flags as Hill;
- the force law of a large batch, evaluated in blocks, = one call on the whole batch.
"""

import numpy as np
import pytest
from scipy.linalg import expm

from support.hb_systems import Duffing, TwoMassDuffing
from thrustdyn.errors import InputError
from thrustdyn.solvers.continuation import frequency_response
from thrustdyn.solvers import harmonic_balance
from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance
from thrustdyn.solvers.stability import (
    expm_stack, floquet_multipliers_batch, floquet_multipliers_hill, floquet_multipliers_magnus,
    STABILITY_ACCURACY, matched_distance, monodromy_matrix, stability_method_for,
    step_doubling_error,
)


def _match(a, b):
    """Max distance between two multiplier sets, paired greedily."""
    b = list(b)
    worst = 0.0
    for x in a:
        j = int(np.argmin([abs(x - y) for y in b]))
        worst = max(worst, abs(x - b.pop(j)))
    return worst


class _RandomCoupled:
    """A 3-DOF system with full, sample-varying Jacobians (no structure to hide a layout bug)."""

    n_dof = 3

    def __init__(self, seed=1):
        rng = np.random.default_rng(seed)
        self.mass_matrix = np.diag([1.0, 0.3, 2.0])
        self.static_force = np.zeros(3)
        self.excitation = np.array([0.2, 0.0, 0.1])
        self.K = rng.normal(size=(3, 3))
        self.G = rng.normal(size=(3, 3))
        self.C = rng.normal(size=(3, 3))

    def internal_force(self, x, v):
        f = self.K @ x + self.G @ x**3 + self.C @ (v * (1 + x**2))
        kx = self.K[:, :, None] + 3 * self.G[:, :, None] * x[None] ** 2 \
            + self.C[:, :, None] * (2 * x * v)[None]
        cv = self.C[:, :, None] * (1 + x**2)[None]
        return f, kx, cv

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


def _reference_jacobian(hb, q, w):
    """Jq by the einsum definition: Σ_j P_lj (kx_baj E_jk + ω cv_baj ED_jk) + ω² D²⊗M."""
    b, n = hb.basis, hb.n_dof
    X, V = hb.samples(q, w)
    _, kx, cv = hb.system.internal_force(X, V)
    J = np.einsum("lj,baj,jk->lbka", b.P, kx, b.E) + w * np.einsum("lj,baj,jk->lbka", b.P, cv, b.ED)
    return J.reshape(b.size * n, b.size * n) + w**2 * np.kron(b.D @ b.D, hb._M)


def test_fast_jacobian_equals_the_einsum_definition_and_finite_differences():
    sys3 = _RandomCoupled()
    hb = HarmonicBalance(sys3, FourierBasis(4, 36))
    rng = np.random.default_rng(3)
    q, w = 0.3 * rng.normal(size=hb.size), 1.3
    R, Jq, Jw, _ = hb.residual(q, w)
    ref = _reference_jacobian(hb, q, w)
    assert np.max(np.abs(Jq - ref)) <= 1e-13 * np.max(np.abs(ref))
    # and the Jacobian is the derivative of the residual (central differences, O(h²) ≈ 1e-10)
    h = 1e-6
    res = lambda qq: hb.residual(qq, w, False)[0]  # noqa: E731
    fd = np.column_stack([(res(q + h * e) - res(q - h * e)) / (2 * h) for e in np.eye(hb.size)])
    assert np.max(np.abs(Jq - fd)) <= 1e-7 * np.max(np.abs(ref))
    fdw = (hb.residual(q, w + h, False)[0] - hb.residual(q, w - h, False)[0]) / (2 * h)
    assert np.max(np.abs(Jw - fdw)) <= 1e-7 * np.max(np.abs(Jw))


def test_fast_hill_pencil_equals_the_einsum_definition():
    sys3 = _RandomCoupled(seed=2)
    hb = HarmonicBalance(sys3, FourierBasis(3, 28))
    b, n = hb.basis, 3
    q, w = 0.2 * np.random.default_rng(5).normal(size=hb.size), 0.9
    M0, M1, _ = hb.linear_matrices(q, w)
    X, V = hb.samples(q, w)
    _, kx, cv = sys3.internal_force(X, V)
    m = b.size * n
    PC = np.einsum("lj,baj,jk->lbka", b.P, cv, b.E).reshape(m, m)
    PK = np.einsum("lj,baj,jk->lbka", b.P, kx, b.E).reshape(m, m)
    M0_ref = PK + w * PC @ np.kron(b.D, np.eye(n)) + w**2 * np.kron(b.D @ b.D, hb._M)
    M1_ref = 2 * w * np.kron(b.D, hb._M) + PC
    assert np.allclose(M0, M0_ref, rtol=0, atol=1e-13 * np.abs(M0_ref).max())
    assert np.allclose(M1, M1_ref, rtol=0, atol=1e-13 * np.abs(M1_ref).max())


def test_batched_pade_exponential_equals_scipy_expm():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(50, 6, 6)) * np.logspace(-3, 1.5, 50)[:, None, None]
    ref = np.array([expm(x) for x in X])
    got = expm_stack(X)
    err = np.max(np.abs(got - ref), axis=(1, 2)) / np.max(np.abs(ref), axis=(1, 2))
    assert err.max() < 1e-12


def _points(r, idx):
    return np.column_stack([r.coefficients_m.reshape(r.n_points, -1), r.omega_rad_s])[idx]


@pytest.fixture(scope="module")
def two_mass():
    sys2 = TwoMassDuffing()
    r = frequency_response(sys2, (0.8, 1.3), harmonics=7, stability_method="hill")
    return sys2, r


def test_magnus_monodromy_agrees_with_dop853_on_the_two_mass_chain(two_mass):
    sys2, r = two_mass
    hb = HarmonicBalance(sys2, FourierBasis(7, r.n_samples))
    middle = (r.folds[0].index + r.folds[1].index) // 2  # on the unstable branch
    idx = np.r_[np.linspace(0, r.n_points - 1, 6).astype(int), middle]
    Y = _points(r, idx)
    fast = floquet_multipliers_magnus(hb, Y)
    for rho, y in zip(fast, Y):
        ref = np.linalg.eigvals(monodromy_matrix(hb, y[:-1], y[-1]))
        assert _match(rho, ref) < 1e-7
        # and Hill (an independent formulation: a Fourier eigenproblem, no time stepping)
        assert _match(rho, floquet_multipliers_hill(hb, y[:-1], y[-1])) < 1e-7


def test_magnus_monodromy_converges_at_sixth_order():
    """Error vs DOP853 falls by ≈ 2⁶ = 64 when the steps double (Duffing, near the peak)."""
    r = frequency_response(Duffing(), (0.5, 1.6), harmonics=7, stability=False)
    hb = HarmonicBalance(Duffing(), FourierBasis(7, r.n_samples))
    i = int(np.argmax(r.amplitude_m[:, 0]))
    Y = _points(r, [i - 2])
    ref = np.linalg.eigvals(monodromy_matrix(hb, Y[0, :-1], Y[0, -1]))
    e1 = _match(floquet_multipliers_magnus(hb, Y, 20)[0], ref)
    e2 = _match(floquet_multipliers_magnus(hb, Y, 40)[0], ref)
    assert 30 < e1 / e2 < 130  # 64 within the pre-asymptotic spread
    assert e2 < 1e-5


def test_magnus_handles_stiff_fast_modes_of_a_rig_chain():
    """A 3-DOF rig chain (housing modes near 1.2 kHz) forced at 15–600 Hz: H·ω is far below the
    fast modes, yet the Magnus monodromy (exact for frozen coefficients) matches DOP853."""
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.case import ChainSpec, build_chain

    cl = 260e-6
    laws = {"bearing-1": InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, 6e4),
            "bearing-2": InverseSquareBearing.from_centred_stiffness(cl, 1.4e9, 6e4)}
    chain = build_chain(ChainSpec(preset="decamillo-rig"), laws, shaft_mass_kg=213.0,
                        static_load_N=2e3, excitation_N=700.0)
    assert chain.n_dof == 3
    from thrustdyn.solvers.harmonic_balance import solve_hb

    hb = HarmonicBalance(chain, FourierBasis(7, 60))
    for f_Hz in (15.0, 60.0, 190.0, 600.0):  # fast modes up to 80× the forcing frequency
        w = 2 * np.pi * f_Hz
        sol = solve_hb(chain, w, harmonics=7, n_samples=60)
        rho = floquet_multipliers_magnus(hb, np.append(sol.q, w)[None])[0]
        ref = np.linalg.eigvals(monodromy_matrix(hb, sol.q, w))
        assert _match(rho, ref) < 1e-6


def test_auto_method_hill_for_one_dof_the_cheaper_monodromy_for_more(two_mass):
    sys2, r_hill = two_mass
    assert stability_method_for(HarmonicBalance(Duffing(), FourierBasis(7, 60))) == "hill"
    # with the batch's points: one DOF takes the cheaper Magnus monodromy where it meets the
    # stated accuracy (the smooth Duffing curve), Hill's method across a kink (a contact) the
    # law does not declare; a declared kink (``force_kinks``) splits the Magnus steps there
    from support.piecewise_linear import UnilateralSpring1DOF

    class UndeclaredKink(UnilateralSpring1DOF):
        force_kinks = None

    for system, band, expected in ((Duffing(), (0.5, 1.6), "magnus"),
                                   (UndeclaredKink(), (0.9, 1.4), "hill"),
                                   (UnilateralSpring1DOF(), (0.9, 1.4), "magnus")):
        r = frequency_response(system, band, harmonics=7, stability=False)
        hb = HarmonicBalance(system, FourierBasis(7, r.n_samples))
        Y = _points(r, np.arange(r.n_points))
        assert stability_method_for(hb, "auto", Y) == expected
        assert frequency_response(system, band, harmonics=7).stability_method == expected
    assert stability_method_for(HarmonicBalance(sys2, FourierBasis(7, 60))) == "magnus"
    with pytest.raises(InputError):
        stability_method_for(HarmonicBalance(sys2, FourierBasis(7, 60)), "arnoldi")
    r = frequency_response(sys2, (0.8, 1.3), harmonics=7)  # auto: Magnus for 2 DOF
    assert r.stability_method == "magnus" and r_hill.stability_method == "hill"
    assert r.to_dataset().attrs["stability_method"] == "magnus"
    assert np.array_equal(r.omega_rad_s, r_hill.omega_rad_s)
    assert np.array_equal(r.stable, r_hill.stable)
    assert (~r.stable & ~r.is_fold).sum() >= 1  # the middle branch is found unstable
    assert max(_match(a, b) for a, b in zip(r.multipliers, r_hill.multipliers)) < 1e-7
    assert r.bistable_intervals == r_hill.bistable_intervals


def test_step_doubling_estimates_the_magnus_error_against_hill():
    """On the Duffing curve the estimate |ρ(s) − ρ(2s)| at the most nonlinear point is the
    Magnus multipliers' distance from Hill's there (sixth order: within 64/63 when resolved);
    on a unilateral contact spring whose kink is not declared (steps straddling it) it is far
    above the stated accuracy, as the true error is."""
    from support.piecewise_linear import UnilateralSpring1DOF

    class UndeclaredKink(UnilateralSpring1DOF):
        force_kinks = None

    for system, band in ((Duffing(), (0.5, 1.6)), (UndeclaredKink(), (0.9, 1.4))):
        r = frequency_response(system, band, harmonics=7, stability=False)
        hb = HarmonicBalance(system, FourierBasis(7, r.n_samples))
        Y = _points(r, np.arange(r.n_points))
        y = Y[int(np.argmax(np.linalg.norm(Y[:, :-1], axis=1)))]
        estimate = step_doubling_error(hb, "magnus", y)
        error = matched_distance(floquet_multipliers_batch(hb, y[None], "magnus")[0],
                                 floquet_multipliers_batch(hb, y[None], "hill")[0])
        if isinstance(system, Duffing):
            assert 1e-9 < estimate < STABILITY_ACCURACY
            assert estimate == pytest.approx(error, rel=0.2)
        else:
            assert estimate > 100 * STABILITY_ACCURACY and error > 100 * STABILITY_ACCURACY


def test_step_doubling_in_one_product_spectrum_call_equals_the_two_batches():
    """step_doubling_error takes the coarse and the doubled Magnus steps of its points
    through one product_spectrum call (the coarse factors padded with identities): on the
    Duffing curve's first, most nonlinear and last points, on 16 steps (estimates 1e-11 to
    5e-4 apart), the estimate is the two separate batches' to round-off; on a declared-kink
    law (steps split at the kink crossings, piecewise linear: Magnus exact on each piece)
    both are round-off."""
    from support.piecewise_linear import UnilateralSpring1DOF

    for system, band in ((Duffing(), (0.5, 1.6)), (UnilateralSpring1DOF(), (0.9, 1.4))):
        r = frequency_response(system, band, harmonics=7, stability=False)
        hb = HarmonicBalance(system, FourierBasis(7, r.n_samples))
        Y = _points(r, np.arange(r.n_points))
        Y = Y[[0, int(np.argmax(np.linalg.norm(Y[:, :-1], axis=1))), r.n_points - 1]]
        s = 16
        coarse, fine = (floquet_multipliers_magnus(hb, Y, k * s) for k in (1, 2))
        each = [matched_distance(a, b) for a, b in zip(coarse, fine)]
        one_call = [step_doubling_error(hb, "magnus", y, s) for y in Y]
        if isinstance(system, Duffing):
            assert min(each) > 1e-12  # differences to reproduce, not round-off
            assert one_call == pytest.approx(each, rel=1e-6)
            assert step_doubling_error(hb, "magnus", Y, s) == pytest.approx(max(each), rel=1e-6)
        else:
            assert max(each) < 1e-13 and max(one_call) < 1e-13


def test_batch_hill_and_magnus_agree_on_the_duffing_branches():
    r = frequency_response(Duffing(), (0.5, 1.6), harmonics=7, stability=False)
    hb = HarmonicBalance(Duffing(), FourierBasis(7, r.n_samples))
    Y = _points(r, np.arange(r.n_points))
    rho_h = floquet_multipliers_batch(hb, Y, "hill")
    rho_m = floquet_multipliers_batch(hb, Y, "magnus")
    assert max(_match(a, b) for a, b in zip(rho_h, rho_m)) < 1e-6
    far = np.abs(np.abs(rho_h).max(axis=1) - 1) > 1e-5  # away from the folds' |ρ| = 1
    assert np.array_equal((np.abs(rho_h).max(1) < 1)[far], (np.abs(rho_m).max(1) < 1)[far])


def _rig_chains():
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.models.axial.chain import AxialChain, Mass, SpringLink
    from thrustdyn.case import ChainSpec, build_chain, one_mass_chain

    cl = 260e-6
    laws = {"bearing-1": InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, 6e4),
            "bearing-2": InverseSquareBearing.from_centred_stiffness(cl, 1.4e9, 6e4)}
    kw = dict(shaft_mass_kg=213.0, static_load_N=2e3, excitation_N=700.0)
    nlvib = AxialChain(
        (Mass("m1", 1.0), Mass("m2", 0.05)),
        (SpringLink("k1", "m1", "ground", 1.0, 0.002, 1.0),
         SpringLink("k2", "m2", "m1", 0.0453, 0.013, 0.0042)),
        excitation_N={"m1": 0.11})
    return [one_mass_chain(laws, **kw),
            build_chain(ChainSpec(preset="decamillo-rig", support_stiffness_N_m=float("inf")),
                        laws, **kw),
            build_chain(ChainSpec(preset="decamillo-rig"), laws, **kw), nlvib]


def _link_by_link(chain, u_ext, v_ext, k_lin, c_lin):
    """Reference assembly, link by link on the extended node vector (masses, then ground)."""
    f = k_lin @ u_ext + c_lin @ v_ext
    n_samples = u_ext.shape[1]
    dfdu = np.repeat(k_lin[:, :, None], n_samples, axis=2)
    dfdv = np.repeat(c_lin[:, :, None], n_samples, axis=2)
    index = {name: i for i, name in enumerate(chain.node_names)}
    index["ground"] = len(chain.node_names)
    for link in chain.links:
        if hasattr(link, "cubic_stiffness_N_m3") and link.cubic_stiffness_N_m3 > 0:
            a, b, k3 = index[link.a], index[link.b], link.cubic_stiffness_N_m3
            d = u_ext[a] - u_ext[b]
            f[a] += k3 * d**3
            f[b] -= k3 * d**3
            for (i, j), sign in (((a, a), 1), ((b, b), 1), ((a, b), -1), ((b, a), -1)):
                dfdu[i, j] += sign * 3.0 * k3 * d**2
    for link in chain.film_links:
        c, p, s = index[link.collar], index[link.pads], link.orientation
        x = link.x_ref_m + s * (u_ext[c] - u_ext[p])
        w = v_ext[c] - v_ext[p]
        force, dforce = link.law.force(x)
        damp, ddamp = link.law.damping(x)
        g = -s * force + damp * w
        k_e = -dforce + s * ddamp * w
        f[c] += g
        f[p] -= g
        for (i, j), sign in (((c, c), 1), ((p, p), 1), ((c, p), -1), ((p, c), -1)):
            dfdu[i, j] += sign * k_e
            dfdv[i, j] += sign * damp
    return f, dfdu, dfdv


def test_chain_internal_force_and_gaps_equal_a_link_by_link_assembly():
    """The chain's one force assembly (DOF-level affine maps and incidence sums) = the
    link-by-link sums on the extended node vector (ground and loader-held nodes included), in
    the dynamics and in the load-controlled dynamics (held nodes moving)."""
    from thrustdyn.models.assembly import law_domain

    rng = np.random.default_rng(7)
    for chain in _rig_chains():
        n, N = chain.n_dof, 25
        scale = 2e-6 if chain.film_links else 0.5
        x = chain.reference_position[:, None] + scale * rng.normal(size=(n, N))
        v = 1e-3 * rng.normal(size=(n, N)) if chain.film_links else rng.normal(size=(n, N))
        f, kx, cv = chain.internal_force(x, v)
        r = chain._dof_rows
        u = np.zeros((len(chain.node_names) + 1, N))
        u[:-1] = chain.equilibrium.displacement_m[:, None]
        u[r] = x
        w = np.zeros_like(u)
        w[r] = v
        fr, kr, cr = _link_by_link(chain, u, w, *chain._assembly.physical_matrices[1:3])
        for got, ref in ((f, fr[r]), (kx, kr[np.ix_(r, r)]), (cv, cr[np.ix_(r, r)])):
            assert np.max(np.abs(got - ref)) <= 1e-12 * max(np.max(np.abs(ref)), 1.0)
        if chain.film_links:
            xf = np.array([link.x_ref_m + link.orientation * (
                u[list(chain.node_names).index(link.collar)] -
                (u[list(chain.node_names).index(link.pads)] if link.pads != "ground" else 0.0))
                for link in chain.film_links])
            dom = np.array([law_domain(link.law) for link in chain.film_links])
            g_ref = np.concatenate([xf - dom[:, :1], dom[:, 1:] - xf])
            assert np.max(np.abs(chain.gaps(x) - g_ref)) <= 1e-15
            assert np.max(np.abs(chain.film_positions(x) - xf)) <= 1e-15
        if chain.frozen_nodes:  # held nodes at u_f(L) moving at u_f'(L)·L'
            load, rate = 1.3 * chain.static_load_N, 4e5
            spline = chain._frozen_table(load)
            held = [chain.node_names.index(name) for name in chain.frozen_nodes]
            u[held] = np.asarray(spline(load))[:, None]
            w[held] = (np.asarray(spline.derivative()(load)) * rate)[:, None]
            fl, kl, cl = chain.internal_force_at_load(x, v, load, rate)
            fr, kr, cr = _link_by_link(chain, u, w, *chain._assembly.physical_matrices[1:3])
            for got, ref in ((fl, fr[r]), (kl, kr[np.ix_(r, r)]), (cl, cr[np.ix_(r, r)])):
                assert np.max(np.abs(got - ref)) <= 1e-12 * max(np.max(np.abs(ref)), 1.0)
        f1, k1, c1 = chain.internal_force(x[:, 0], v[:, 0])  # single-sample shapes kept
        assert f1.shape == (n,) and k1.shape == (n, n) and np.allclose(f1, f[:, 0], rtol=1e-15)


def test_one_mass_gaps_affine_map_equals_the_collar_positions():
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.models.axial.one_mass import OneMassAxialModel

    law1 = InverseSquareBearing.from_centred_stiffness(260e-6, 1.2e9, 6e4)
    law2 = InverseSquareBearing.from_centred_stiffness(250e-6, 1.4e9, 6e4)
    for mode in ("loader", "shaft"):
        m = OneMassAxialModel(213.0, (law1, law2), static_load_N=2e3, load_mode=mode)
        u = m.equilibrium_position_m + 3e-5 * np.linspace(-1, 1, 17)
        X = m.collar_positions(u)
        ref = np.concatenate([X - m._dom[:, :1], m._dom[:, 1:] - X])
        assert np.max(np.abs(m.gaps(u[None]) - ref)) <= 1e-18
        f, k, c = m.internal_force(u[None], np.zeros((1, 17)))
        f0, k0, c0 = m._forces(u[None, :, None], np.zeros((1, 17, 1)), m._h, np.zeros(2))
        assert np.array_equal(f, f0[..., 0]) and np.array_equal(k, k0[..., 0])


@pytest.mark.slow
def test_three_dof_rig_chain_stability_flags_hill_vs_magnus():
    """The whole benchmark curve of the 3-DOF rig chain (480 points, a bent resonance with two
    folds): Magnus and Hill classify every point alike, and the Magnus multipliers match DOP853
    at points sampled along the branch (Hill's own selection fails at low ω: fast modes)."""
    chain = _rig_chains()[2]
    r = frequency_response(chain, (2 * np.pi * 60, 2 * np.pi * 700), harmonics=7)
    assert r.stability_method == "magnus" and len(r.folds) == 2
    hb = HarmonicBalance(chain, FourierBasis(7, r.n_samples))
    Y = _points(r, np.arange(r.n_points))
    rho_h = floquet_multipliers_batch(hb, Y, "hill")
    stable_h = (np.abs(rho_h).max(axis=1) < 1 - 1e-9) & ~r.is_fold
    assert np.array_equal(stable_h, r.stable)
    assert (~r.stable & ~r.is_fold).sum() > 10
    for i in np.linspace(0, r.n_points - 1, 5).astype(int):
        ref = np.linalg.eigvals(monodromy_matrix(hb, Y[i, :-1], Y[i, -1]))
        assert _match(r.multipliers[i], ref) < 1e-6


@pytest.mark.parametrize("d", [2, 3, 4])
def test_expm_stack_of_small_blocks_matches_scipy_expm(d):
    # the 2 x 2 and 3 x 3 stacks take the component-wise products (and Cramer's rule for
    # 2 x 2), larger ones numpy's matmul and LU: each against scipy.linalg.expm, matrix by matrix
    rng = np.random.default_rng(d)
    X = rng.standard_normal((5, 7, d, d)) * 1.5
    got = expm_stack(X)
    want = np.array([[expm(x) for x in row] for row in X])
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


@pytest.mark.parametrize("static_N", [0.0, 0.3])
def test_hill_spectra_by_blocks_equal_the_whole_matrices(static_N):
    # the odd Duffing without static load has T/2-periodic coefficients: its Hill matrices
    # split into the even- and odd-harmonic blocks; with a static load they do not. Either
    # way the spectra are numpy's eigenvalues of the whole matrices (matched one to one)
    from thrustdyn.solvers.stability import hill_matrices, hill_spectra

    system = Duffing()
    system.static_force = np.array([static_N])
    r = frequency_response(system, (0.5, 1.6), harmonics=7, stability=False)
    hb = HarmonicBalance(system, FourierBasis(7, r.n_samples))
    pts = np.column_stack([r.coefficients_m.reshape(r.n_points, -1), r.omega_rad_s])[::10]
    A = hill_matrices(hb, pts)
    got, whole = hill_spectra(A), np.linalg.eigvals(A)
    for g, w in zip(got, whole):
        remaining = list(w)
        for x in g:
            j = int(np.argmin(np.abs(np.array(remaining) - x)))
            assert abs(remaining.pop(j) - x) <= 1e-10 * (1.0 + abs(x))
    from scipy.sparse.csgraph import connected_components

    pattern = np.any(np.abs(A) > 1e-13 * np.abs(A).max(axis=(1, 2))[:, None, None], axis=0)
    n_blocks = connected_components(pattern | pattern.T, directed=False)[0]
    assert n_blocks == (2 if static_N == 0.0 else 1)


@pytest.mark.parametrize("system", [Duffing(), TwoMassDuffing()], ids=["1 DOF", "2 DOF"])
@pytest.mark.parametrize("velocity_dependent", [True, False])
def test_blocked_forces_equal_one_call_on_the_whole_batch(system, velocity_dependent,
                                                          monkeypatch):
    # a batch of 1000 samples (not a multiple of the block) in blocks of 64: every value
    # the law gives in one call, in place (the blocks' edges included)
    hb = HarmonicBalance(system, FourierBasis(3, 16), velocity_dependent=velocity_dependent)
    rng = np.random.default_rng(7)
    n = system.n_dof
    X, V = rng.standard_normal((n, 1000)), rng.standard_normal((n, 1000))
    whole = hb._forces(X, V)
    monkeypatch.setattr(harmonic_balance, "FORCE_BLOCK_SAMPLES", 64)
    blocked = hb._forces(X, V)
    assert [a.shape for a in blocked] == [(n, 1000), (n, n, 1000), (n, n, 1000)]
    for a, b in zip(whole, blocked):
        np.testing.assert_array_equal(a, b)
