"""Stability of periodic solutions: Floquet exponents by Hill's method, checked by monodromy.

Hill's method (Lazarus & Thomas, C. R. Mécanique 338, 2010; Krack & Gross 2019, §4.3): a
perturbation y(t) = e^{λt}·p(t), p periodic with the HB basis, turns the variational equation
M y'' + C(t) y' + K(t) y = 0 into the quadratic eigenproblem

    (λ²·(I⊗M) + λ·(2ω D⊗M + P C E) + J_q)·p = 0,

whose n(2H+1)·2 eigenvalues are the 2n Floquet exponents repeated as λ + i·kω. The physical
copies are selected as those whose eigenvectors are the most symmetric in the complex Fourier
basis: a copy shifted by ikω has its spectral centroid shifted by −k, so we keep the 2n with the
centroid Σk|c_k|²/Σ|c_k|² closest to 0 (more robust than the smallest |Im λ| near ω/2), one
per class: a candidate that is a copy λ + ikω (k ≠ 0) of one already kept is skipped (a negative
real multiplier's two members σ ± iω/2 tie at centroid ∓1/2 with those of any other such class).
Floquet multipliers ρ = exp(λ·2π/ω); the solution is stable when every |ρ| < 1.

The monodromy matrix Φ(T) of the variational equation, integrated over one period along the HB
solution with scipy's DOP853, gives the multipliers independently (its eigenvalues).

A vectorised monodromy is the alternative: a sixth-order Magnus integrator over equal steps of
the period, all points and steps at once (monodromy_matrices_magnus). Its cost grows as
steps·(2n)³ instead of Hill's (2n(2H+1))³, it needs no selection of the physical exponents, and
it is exact for modes far above H·ω (a stiff housing mode), which Hill's truncated spectrum
cannot resolve. Its multipliers are the eigenvalues of the product of the steps computed from
the steps themselves, never from the formed product (solvers.product_spectrum): the formed
Φ(T) of an orbit whose multipliers spread over many orders of magnitude keeps only those within
≈ 1/ε of the largest. The automatic choice (stability_method_for) takes the cheapest method, by a
model of measured cost, that meets STABILITY_ACCURACY.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.integrate import solve_ivp

from thrustdyn.errors import InputError
from thrustdyn.solvers.harmonic_balance import HarmonicBalance
from thrustdyn.solvers.product_spectrum import ProductSpectrum, product_spectrum


def _complex_centroid(vectors: np.ndarray, H: int, n: int) -> np.ndarray:
    """Spectral centroid of each eigenvector's position part in the complex Fourier basis."""
    K = 2 * H + 1
    p = vectors[: K * n].reshape(K, n, -1)  # (coef, dof, mode)
    if H == 0:
        return np.zeros(vectors.shape[1])
    a, b = p[1::2], p[2::2]  # (H, n, mode)
    cp = 0.5 * (a - 1j * b)  # coefficient of e^{+ikτ}
    cm = 0.5 * (a + 1j * b)  # coefficient of e^{-ikτ}
    k = np.arange(1, H + 1)[:, None, None]
    wp = np.abs(cp) ** 2
    wm = np.abs(cm) ** 2
    w0 = np.abs(p[0]) ** 2
    num = np.sum(k * (wp - wm), axis=(0, 1))
    den = np.sum(wp + wm, axis=(0, 1)) + np.sum(w0, axis=0)
    return num / np.where(den > 0, den, 1.0)


def _hill_matrix(hb: HarmonicBalance, q: np.ndarray, omega: float) -> np.ndarray:
    """First-order Hill matrix [[0, I], [−M2⁻¹M0, −M2⁻¹M1]] (size 2·n(2H+1))."""
    M0, M1, _ = hb.linear_matrices(q, omega)
    m = M0.shape[0]
    Minv = hb.block_mass_inverse
    A = np.zeros((2 * m, 2 * m))
    A[:m, m:] = np.eye(m)
    A[m:, :m] = -(Minv @ M0)
    A[m:, m:] = -(Minv @ M1)
    return A


_SELECTION_RTOL = 1e-6
_CONVERGED_RTOL = 1e-4
"""Tolerance of a converged class's copies λ ± iω in the truncated Hill spectrum, relative to
|λ| + ω. A copy that is missing (a truncation artefact, a class counted twice) is off by a
fraction of ω; a converged class's copies agree to the truncation error of the Hill matrix,
which on a law with a kink (Fourier coefficients of its Jacobian decaying like 1/k) is
1e-6..1e-4 at H = 16 (benchmarks/bench_nonsmooth.py): a tighter tolerance sends those
points to the eigenvector selection, which gives the same classes (multipliers within the
truncation error) at 2.5× the cost."""


def _same_class(lam: complex, chosen: list, omega: float) -> bool:
    """Whether λ is a copy λc + ikω, k ≠ 0, of a chosen exponent λc (to 1e-6·(|λ| + ω)).

    Copies with k = 0 (a repeated multiplier of two classes) are not the same class.
    """
    tol = _SELECTION_RTOL * (abs(lam) + omega)
    for lc in chosen:
        d = lam - lc
        k = np.round(d.imag / omega)
        if k != 0 and abs(d - 1j * k * omega) < tol:
            return True
    return False


def _select_symmetric(A, H, n, omega):
    """The 2n exponents of distinct classes whose eigenvectors have the centroid closest to 0.

    Candidates in order of |centroid|; one that is a copy λc + ikω (k ≠ 0) of an exponent
    already chosen is skipped. A multiplier on the negative real axis has two members
    σ ± iω/2 of centroid ∓1/2 that tie with those of any other such class, so without the
    skip the round-off order could keep both members of one class and lose another class.
    If fewer than 2n distinct classes are found, the skipped candidates fill up in order.
    """
    lam, vec = np.linalg.eig(A)
    mu = _complex_centroid(vec, H, n)
    order = np.argsort(np.abs(mu), kind="stable")
    picked, skipped = [], []
    for i in order:
        if len(picked) == 2 * n:
            break
        if _same_class(lam[i], [lam[j] for j in picked], omega):
            skipped.append(i)
        else:
            picked.append(i)
    picked += skipped[: 2 * n - len(picked)]
    return lam[np.array(picked, dtype=int)]


def hill_exponents(hb: HarmonicBalance, q: np.ndarray, omega: float,
                   selection: str = "auto") -> np.ndarray:
    """The 2n Floquet exponents of an HB solution by Hill's method (the eigenvalues of the
    Hill matrix, one per class {λ + ikω}; Lazarus & Thomas, C. R. Mécanique 338, 2010).

    selection:

    - "symmetric": the eigenvectors with the spectral centroid closest to 0, one per class
      (a copy λ + ikω, k ≠ 0, of one already kept is skipped; needs the eigenvectors: the
      most robust, about twice the cost);
    - "imag": the 2n eigenvalues with the smallest |Im λ| (eigenvalues only). Each class
      {λ + ikω} has exactly one member with |Im| < ω/2, and multipliers do not depend on the
      member, so this is right whenever the selected ones are those members of 2n converged
      classes; checked as "auto" checks it, and refused (InputError) where it is not;
    - "auto" (default): "imag", accepted only if every selected λ lies strictly inside the
      band |Im λ| < ω/2 (so no class is taken twice: a truncated spectrum that lacks a fast
      class's member in the band, a housing mode above H·ω, would otherwise fill the 2n with
      copies λ ± ikω of a slow class, the same multiplier repeated) and has its shifted copies
      λ ± iω in the spectrum to ``_CONVERGED_RTOL`` (a converged class, not a truncation
      artefact); otherwise
      "symmetric". An exponent within round-off of the band's edge (a multiplier near the
      negative real axis: two members tie) also goes to "symmetric".

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    q : numpy.ndarray
        HB coefficients [m].
    omega : float
        Frequency [rad/s].
    selection : str
        'auto', 'imag' or 'symmetric'.

    Returns
    -------
    numpy.ndarray
        (2n,) complex Floquet exponents λ [1/s].

    Raises
    ------
    InputError
        ``selection = 'imag'`` at a point where the smallest-|Im| exponents are not one member
        of each of 2n converged classes (a class taken twice: "auto" takes "symmetric" there).
    """
    n, H = hb.n_dof, hb.basis.harmonics
    A = _hill_matrix(hb, q, omega)
    if selection == "symmetric":
        return _select_symmetric(A, H, n, float(omega))
    if selection not in ("imag", "auto"):
        raise ValueError(f"selection must be 'auto', 'imag' or 'symmetric', not {selection!r}")
    lam = np.linalg.eigvals(A)
    idx = np.argsort(np.abs(lam.imag), kind="stable")[: 2 * n]
    sel = lam[idx]
    if H == 0:
        return sel
    if _imag_selection_rejected(lam[None], sel[None], np.array([float(omega)]))[0]:
        if selection == "imag":
            raise InputError("selection", selection,
                             "the smallest-|Im| Hill exponents are not one per converged class "
                             "at this point (a class would be counted twice): use 'auto' or "
                             "'symmetric'")
        return _select_symmetric(A, H, n, float(omega))
    return sel


def _imag_selection_rejected(lam: np.ndarray, sel: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Points whose smallest-|Im| selection is not one member of each of 2n converged classes.

    lam (p, 2m) Hill spectra, sel (p, 2n) the selected exponents, w (p,) ω [rad/s]. Rejected:
    a selected λ outside |Im λ| < ω/2 (by a margin 1e-6·(|λ| + ω): its class's member in the
    band is missing from the truncated spectrum, or already selected, so a class would be
    counted twice), or one without its copies λ ± iω in the spectrum to
    ``_CONVERGED_RTOL``·(|λ| + ω) (not converged).
    """
    scale = np.abs(sel) + w[:, None]
    tol = _SELECTION_RTOL * scale
    bad = np.any(np.abs(sel.imag) > 0.5 * w[:, None] - tol, axis=1)
    for sign in (1.0, -1.0):
        shifted = sel + sign * 1j * w[:, None]
        d = np.min(np.abs(lam[:, None, :] - shifted[:, :, None]), axis=2)
        bad |= np.any(d > _CONVERGED_RTOL * scale, axis=1)
    return bad


def hill_matrices(hb: HarmonicBalance, points: np.ndarray) -> np.ndarray:
    """First-order Hill matrices of many HB points y = (q, ω) (one internal-force call for all).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    points : numpy.ndarray
        (p, m+1) points, m = n(2H+1): coefficients [m] then ω [rad/s].

    Returns
    -------
    numpy.ndarray
        (p, 2m, 2m) Hill matrices [1/s].
    """
    b, n = hb.basis, hb.n_dof
    K, N = b.size, b.n_samples
    m = K * n
    Y = np.asarray(points, float)
    p = Y.shape[0]
    Q = Y[:, :-1].reshape(p, K, n)
    w = Y[:, -1]
    X = np.einsum("jk,pka->apj", b.E, Q).reshape(n, p * N)
    V = (w[None, :, None] * np.einsum("jk,pka->apj", b.ED, Q)).reshape(n, p * N)
    _, kx, cv = hb._forces(X, V)
    if n == 1:
        PC = (b.P[None] * cv.reshape(p, 1, N)) @ b.E
        PK = (b.P[None] * kx.reshape(p, 1, N)) @ b.E
    else:
        kx = kx.reshape(n, n, p, N).transpose(2, 0, 1, 3)
        cv = cv.reshape(n, n, p, N).transpose(2, 0, 1, 3)
        PC = hb.projected(cv, b.E, b.P)
        PK = hb.projected(kx, b.E, b.P)
    Dn = hb._Dn
    M0 = PK + w[:, None, None] * (PC @ Dn) + (w**2)[:, None, None] * hb._D2M
    M1 = 2.0 * w[:, None, None] * hb._DM + PC
    Minv = hb.block_mass_inverse
    A = np.zeros((p, 2 * m, 2 * m))
    A[:, :m, m:] = np.eye(m)
    A[:, m:, :m] = -(Minv @ M0)
    A[:, m:, m:] = -(Minv @ M1)
    return A


STABILITY_METHODS = ("auto", "hill", "magnus", "condensed")

STABILITY_ACCURACY = 1e-6
"""The accuracy the automatic choice of a monodromy method states [-]: its multipliers are
within this of the converged ones (max |Δρ| over matched multipliers), estimated by step
doubling |ρ(m) − ρ(2m)| at the first, the last and the most nonlinear point of the batch."""

STABILITY_COST_MODEL = {
    "hill": (7.7e-4, (2.79e-9, 1.16e-7)),
    "magnus": (1.44e-3, (0.0, 2.70e-7, 0.0)),
    "condensed": (1.14e-3, (7.57e-10, 5.83e-10, 5.25e-9, 1.32e-5)),
}
"""CPU seconds of the multipliers of p points, T = F + p·P, per method: (F, coefficients of
P). P is linear in the work terms of :func:`stability_cost_s` (Hill: (2m)³, (2m)² with
m = n(2H+1); Magnus: s·(2n)³, s·(2n)², s with s steps; condensed: s²r²·2n, s·r·(2n)², (2n)³,
s with r = 5c, the rank of its step term, or 0, 2s·r·(2n)², (2n)³, s where it multiplies its
steps, 2·2n ≤ s·r), the coefficients fitted to CPU measured with one BLAS thread on the public
AxialChain (1-40 DOF, H = 5 and 7) and on the Duffing oscillator (benchmarks/
bench_stability_cost.py measures them again and says how far the model is; the data in
benchmarks/data/stability_cost_measurements.json, 2026-12-24 08:11 at load 13, after the
Magnus multipliers came from the product spectrum of the steps and the condensed steps of a
batch were multiplied together; the convolution's s²r²·2n coefficient from the measurements
before, where the chain still took it)."""


def _cost_terms(method: str, n_dof: int, harmonics: int, n_nonlinear: int,
                n_steps: int | None = None) -> np.ndarray:
    s = float(n_steps or default_magnus_steps(harmonics))
    if method == "hill":
        m2 = 2.0 * n_dof * (2 * harmonics + 1)
        return np.array([m2**3, m2**2])
    N = 2.0 * n_dof
    if method == "magnus":
        return np.array([s * N**3, s * N**2, float(s)])
    r = CONDENSED_NODES * n_nonlinear
    if 2 * N <= s * r:  # CondensedMonodromy._propagated: 2r·N² per step
        return np.array([0.0, 2.0 * s * r * N**2, N**3, float(s)])
    return np.array([s * s * r * r * N, s * r * N**2, N**3, float(s)])


def stability_cost_s(method: str, n_dof: int, harmonics: int, n_nonlinear: int = 0,
                     n_points: int = 1, n_steps: int | None = None) -> float:
    """Predicted CPU seconds of the Floquet multipliers of ``n_points`` points by ``method``.

    T = F + n_points·P(n, H, c), with the measured coefficients of STABILITY_COST_MODEL.

    Parameters
    ----------
    method : str
        'hill', 'magnus' or 'condensed'.
    n_dof : int
        Degrees of freedom n.
    harmonics : int
        Harmonic order H.
    n_nonlinear : int
        Declared nonlinear DOFs c (condensed method).
    n_points : int
        Points p of the batch.
    n_steps : int, optional
        Steps per period of a monodromy (default_magnus_steps(H) when None).

    Returns
    -------
    float
        CPU seconds [s] (one BLAS thread).
    """
    fixed, coefficients = STABILITY_COST_MODEL[method]
    per_point = float(np.dot(coefficients, _cost_terms(method, n_dof, harmonics, n_nonlinear,
                                                       n_steps)))
    return fixed + max(int(n_points), 1) * per_point


STEP_LEVELS = (1, 2, 3, 4)
"""Multiples of default_magnus_steps(H) the automatic choice may take for a monodromy: more
steps where the default ones do not meet STABILITY_ACCURACY (fast modes coupled through the
nonlinear DOFs: on the 40-DOF reduced coupled rotor at 95 Hz its lightly damped 9.2-9.6 kHz
modes, multipliers 0.91-0.94, need 3× for the condensed method (3.3e-7 from the converged
multipliers; 1.2e-5 at 2×), 2× for Magnus's)."""


def _candidates(hb: HarmonicBalance, n_points: int) -> list[tuple[str, int | None]]:
    """The (method, steps per period) the automatic choice weighs, cheapest first by
    :func:`stability_cost_s`: Magnus always; the condensed monodromy when the system declares
    ``nonlinear_dofs``, fewer than n; each at STEP_LEVELS times the default steps; Hill's
    method for one DOF (steps None). Ties: the order Magnus, condensed, Hill, fewer steps."""
    from thrustdyn.solvers.system import nonlinear_dofs

    c = nonlinear_dofs(hb.system)
    n_c = 0 if c is None else int(c.size)
    H = hb.basis.harmonics
    s = default_magnus_steps(H)
    methods = ["magnus"] + (["condensed"] if 0 < n_c < hb.n_dof else [])
    out = [(m, k * s) for m in methods for k in STEP_LEVELS]
    if hb.n_dof == 1:
        out.append(("hill", None))
    return sorted(out, key=lambda ms: stability_cost_s(ms[0], hb.n_dof, H, n_c, n_points,
                                                       ms[1]))


def step_doubling_error(hb: HarmonicBalance, method: str, point: np.ndarray,
                        n_steps: int | None = None) -> float:
    """Error estimate of a monodromy method's multipliers, by step doubling.

    max |ρ(s) − ρ(2s)| over matched multipliers (and over the points), with s steps
    (default_magnus_steps(H), the method's default, when None) and 2s steps: for a
    sixth-order method the error of ρ(s) is this within a factor 64/63 when the steps
    resolve the coefficients; a kink of a piecewise law between the steps shows as a large
    estimate.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.
    method : str
        'magnus' or 'condensed'.
    point : numpy.ndarray
        (m+1,) point y = (q, ω), or (p, m+1) points (one batch per step count).
    n_steps : int, optional
        Steps s per period.

    Returns
    -------
    float
        max |Δρ| [-].
    """
    s = int(n_steps or default_magnus_steps(hb.basis.harmonics))
    Y = np.atleast_2d(np.asarray(point, float))
    if method == "magnus":
        coarse, fine = _magnus_multipliers_doubled(hb, Y, s)
    else:
        cm = _condensed_for(hb)
        coarse, fine = (floquet_multipliers_condensed(hb, Y, k * s, cm) for k in (1, 2))
    return max(matched_distance(a, b) for a, b in zip(coarse, fine))


def _magnus_multipliers_doubled(hb: HarmonicBalance, Y: np.ndarray,
                                n_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """The Magnus multipliers of points Y on n_steps and on 2·n_steps steps per period, each
    pair of :func:`floquet_multipliers_magnus`'s.

    A batch of a few points (the automatic choice's probes) costs product_spectrum's fixed
    sweeps more than its factors, so both step counts go through one call: the coarse
    factors are padded with identities to the fine ones' count (I·A = A exactly in the
    collapsed groups; an identity in a sweep and the shared grouping change the multipliers
    by round-off only: 1e-14 on the Duffing and one-mass probes). A system with force jumps
    (the saltation matrices), or a batch above _CHUNK_ENTRIES, takes the two calls.

    Returns
    -------
    tuple of numpy.ndarray
        (p, N) multipliers on n_steps and on 2·n_steps steps [-].
    """
    from thrustdyn.solvers.system import force_jumps

    N = state_size(hb)
    if force_jumps(hb.system) or 2 * len(Y) * 2 * n_steps * N * N > _CHUNK_ENTRIES:
        return tuple(floquet_multipliers_magnus(hb, Y, k * n_steps) for k in (1, 2))
    F1, ld1 = magnus_step_matrices(hb, Y, n_steps)
    F2, ld2 = magnus_step_matrices(hb, Y, 2 * n_steps)
    p, m1, m2 = len(Y), F1.shape[1], F2.shape[1]
    if m1 < m2:
        F1 = np.concatenate([F1, np.broadcast_to(np.eye(N), (p, m2 - m1, N, N))], axis=1)
    elif m2 < m1:  # kink-split grids: the longer one sets the count
        F2 = np.concatenate([F2, np.broadcast_to(np.eye(N), (p, m1 - m2, N, N))], axis=1)
    with np.errstate(over="ignore", invalid="ignore"):
        rho = product_spectrum(np.concatenate([F1, F2]), np.concatenate([ld1, ld2])).multipliers
    return rho[:p], rho[p:]


def scaled_step_doubling_error(hb: HarmonicBalance, points: np.ndarray, n_steps: int,
                               crossings: np.ndarray | None = None) -> float:
    """Step-doubling error of the Magnus multipliers, relative beyond the unit circle.

    max |ρ(s) − ρ(2s)| / max(1, |ρ(s)|) over matched multipliers and points, from the
    spectra's ln|ρ| and phases (finite beyond the float range): the absolute error where
    |ρ| ≤ 1, where stability is decided, and the relative one beyond, where a strongly
    unstable orbit (|ρ| up to 1e300 on a starved free-pad law with negative squeeze damping)
    is as unstable whatever its last digits (:func:`step_doubling_error`'s absolute measure
    would refuse every step count there).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.
    points : numpy.ndarray
        (p, m+1) points y = (q, ω).
    n_steps : int
        Steps s per period.
    crossings : numpy.ndarray, optional
        (p,) bool: which points' orbits cross a declared force jump, when the caller has them
        (passed to :func:`floquet_spectra_magnus`); None: computed there.

    Returns
    -------
    float
        The largest scaled |Δρ| [-].
    """
    Y = np.atleast_2d(np.asarray(points, float))
    coarse, fine = (floquet_spectra_magnus(hb, Y, k * int(n_steps), crossings=crossings)
                    for k in (1, 2))
    worst = 0.0
    for la, pa, lb, pb in zip(coarse.log_modulus, coarse.phase, fine.log_modulus, fine.phase):
        rest = list(range(lb.size))
        for i in range(la.size):
            # |ρa − ρb| / max(1, |ρa|) = |pa − pb·e^(lb − la)|·e^min(la, 0)
            with np.errstate(over="ignore", invalid="ignore"):
                d = np.abs(pa[i] - pb[rest] * np.exp(lb[rest] - la[i])) * np.exp(min(la[i], 0.0))
            d = np.where(np.isfinite(d), d, np.inf)
            j = int(np.argmin(d))
            worst = max(worst, float(d[j]))
            rest.pop(j)
    return worst


def matched_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |a_i − b_j| over the multipliers of a, each matched to its nearest unused one
    of b (a sort would pair conjugates and near ties arbitrarily).

    Parameters
    ----------
    a, b : numpy.ndarray
        Two sets of the same number of complex multipliers.

    Returns
    -------
    float
        max |Δρ| [-] (inf when a multiplier is not finite).
    """
    rest = list(np.asarray(b, complex))
    worst = 0.0
    for x in np.asarray(a, complex):
        with np.errstate(invalid="ignore"):  # inf − inf: no distance (inf below)
            d = np.abs(np.array(rest) - x)
        d = np.where(np.isnan(d), np.inf, d)
        j = int(np.argmin(d))
        worst = max(worst, float(d[j]))
        rest.pop(j)
    return worst if np.isfinite(worst) else float("inf")


def stability_method_for(hb: HarmonicBalance, method: str = "auto",
                         points: np.ndarray | None = None,
                         crossings: np.ndarray | None = None) -> str:
    """The Floquet method used for the points of hb: "hill", "magnus" or "condensed".

    A system with first-order DOFs (solvers.system ``first_order_dofs``) takes the Magnus
    monodromy on its first-order state (x, v_I). A system that declares force jumps
    (``force_jumps``) takes "magnus" under "auto" (with the saltation matrices where an orbit
    crosses a jump, solvers/saltation.py, on the fewest steps that pass the step-doubling
    check below, else on those of a piecewise law: :func:`_auto_choice`); "hill" and
    "condensed" have no saltation term and are refused (InputError) when a point's orbit
    crosses a jump. Otherwise "auto": the cheapest method by a
    model of measured cost (:func:`stability_cost_s` for the batch's points) that meets
    STABILITY_ACCURACY: the Magnus monodromy, the condensed one (CondensedMonodromy) when
    the system declares ``nonlinear_dofs`` (fewer than n), and for one DOF Hill's method
    (the reference of the one-mass model: its eigenproblem of size 2(2H+1) is small,
    converged to ~1e-9 and checked point by point; taken as accurate). With ``points``, a
    monodromy is taken when its step-doubling error at the batch's first, last and most
    nonlinear (largest harmonic amplitude) points is within STABILITY_ACCURACY, else the next
    one by cost; when none is, the one with the smaller estimated error (on the 40-DOF
    reduced coupled rotor the condensed method's estimate is 1e-3, Magnus's 6e-5: Magnus).
    On the Duffing oscillator and the smooth one-mass model the Magnus monodromy meets it
    and costs about a third of Hill's method; a kink inside a step (a contact, a dry
    film end) fails the check, and Hill's method is taken, unless the law declares its kinks
    (``force_kinks``): the Magnus steps are then split at each orbit's crossings of them
    (:func:`kink_split_edges`) and keep their sixth order. The choice is
    made once per hb (kept on it) and depends on no timing: the same inputs take the same
    method. Without ``points``: Hill's method for one DOF, else the cheaper by the model
    for one point, unchecked. Hill's
    dense eigenproblem grows as (2n(2H+1))³ and, with a housing mode far above H·ω, its
    truncated spectrum has no converged copy of the fast exponents; the monodromies grow as
    steps·(2n)³ (Magnus) or about linearly in n (condensed) and are exact for those modes.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    method : str
        'auto', 'hill', 'magnus' or 'condensed'.
    points : numpy.ndarray, optional
        (p, m+1) points y = (q, ω) of the batch the method is for.
    crossings : numpy.ndarray, optional
        (p,) bool: which of those points' orbits cross a declared force jump
        (solvers.saltation.crossing_points), when the caller has them already; None:
        computed here where needed.

    Returns
    -------
    str
        'hill', 'magnus' or 'condensed'.

    Raises
    ------
    InputError
        For another method.
    """
    if method not in STABILITY_METHODS:
        raise InputError("stability_method", method, f"must be one of {STABILITY_METHODS}")
    from thrustdyn.solvers.system import first_order_dofs

    if first_order_dofs(hb.system) is not None:
        # first-order DOFs: the state (x, v_I) (solvers.system.FirstOrderForm); only the
        # Magnus monodromy is written on it
        if method not in ("auto", "magnus"):
            raise InputError("stability_method", method, "a system with first-order DOFs "
                             "takes 'magnus' (or 'auto')")
        return "magnus"
    if method in ("hill", "condensed") and points is not None and len(points):
        _refuse_at_jump_crossings(hb, method, points, crossings)
    if method != "auto":
        return method
    return _auto_choice(hb, points, crossings)[0]


def _auto_choice(hb: HarmonicBalance, points: np.ndarray,
                 crossings: np.ndarray | None = None) -> tuple[str, int | None]:
    """(method, steps per period) of the automatic choice for a batch (stability_method_for):
    the cheapest of :func:`_candidates` whose step-doubling error at the batch's first, last
    and most nonlinear points is within STABILITY_ACCURACY (Hill's method, the one-DOF
    reference, taken as it is), else the one of smallest estimated error; kept on hb. A
    system that declares force jumps takes the Magnus monodromy with saltation at the
    crossings, on the fewest of STEP_LEVELS times the default steps whose step-doubling error
    at those points, relative beyond the unit circle (:func:`scaled_step_doubling_error`), is
    within STABILITY_ACCURACY (the jumps' and the declared kinks' crossings
    are step boundaries: sixth order), else on the steps of a piecewise law
    (:func:`piecewise_law_steps`); kept on hb; without points on the latter. Without points
    otherwise: Hill's method for one DOF, else the cheaper candidate by the model for one
    point, unchecked. ``crossings``: the points' jump crossings when the caller has them
    (stability_method_for), so the probes' are not found again."""
    from thrustdyn.solvers.system import force_jumps

    if force_jumps(hb.system):
        # a law that jumps: the monodromy with saltation at the crossings (the method of the
        # bifurcations' bisection and of the period-2 branches, solvers.periodic_branch), on
        # the fewest steps that pass the step-doubling check at the batch's probes, else on
        # the steps of a piecewise law (the crossings of the jumps and of the declared kinks
        # are step boundaries, so an undeclared kink is what fails the check)
        chosen = hb.__dict__.get("_auto_stability_choice")
        if chosen is not None:
            return chosen
        if points is None or len(points) == 0:
            return "magnus", piecewise_law_steps(hb)
        at = _probe_indices(points)
        probes = np.asarray(points, float)[at]
        probe_crossings = None if crossings is None else np.asarray(crossings, bool)[at]
        s = default_magnus_steps(hb.basis.harmonics)
        chosen = ("magnus", piecewise_law_steps(hb))
        for k in STEP_LEVELS:
            if (scaled_step_doubling_error(hb, probes, k * s, probe_crossings)
                    <= STABILITY_ACCURACY):
                chosen = ("magnus", k * s)
                break
        hb.__dict__["_auto_stability_choice"] = chosen
        return chosen
    if points is None or len(points) == 0:
        return ("hill", None) if hb.n_dof == 1 else _candidates(hb, 1)[0]
    chosen = hb.__dict__.get("_auto_stability_choice")
    if chosen is not None:
        return chosen
    probes = _probe_points(points)
    candidates = _candidates(hb, len(points))
    errors = {}
    for chosen in candidates:
        if len(candidates) == 1 or chosen[0] == "hill":
            break
        errors[chosen] = step_doubling_error(hb, chosen[0], probes, chosen[1])
        if errors[chosen] <= STABILITY_ACCURACY:
            break
    else:  # none meets the accuracy: the one with the smallest estimated error
        chosen = min(errors, key=errors.get)
    hb.__dict__["_auto_stability_choice"] = chosen
    return chosen


def _probe_indices(points: np.ndarray) -> list[int]:
    """Indices of the points of a batch the automatic choice checks: its first, its last and
    its most nonlinear (largest harmonic amplitude), in order."""
    Y = np.asarray(points, float)
    return sorted({0, len(Y) - 1, int(np.argmax(np.linalg.norm(Y[:, :-1], axis=1)))})


def _probe_points(points: np.ndarray) -> np.ndarray:
    """The points of a batch the automatic choice checks (:func:`_probe_indices`)."""
    return np.asarray(points, float)[_probe_indices(points)]


def monodromy_steps(harmonics: int) -> int:
    """Magnus steps per period for a piecewise law: max(256, 128(2H+1)).

    A kink inside a step lowers the sixth-order Magnus method to second order there (local error
    ∝ jump·h²), so the steps are 32 times the smooth default (a law that declares its kinks,
    ``force_kinks``, has its steps split at their crossings instead, :func:`kink_split_edges`)
    (default_magnus_steps). The automatic choice takes these for a system with force jumps
    only when no fewer steps pass its step-doubling check (an undeclared kink), or without
    points to check (:func:`_auto_choice`). On the unilateral spring of tests/solvers
    (stiffness ratio 21, H = 16) the period doubling moves by 1e-3 rad/s from 32(2H+1) steps to
    this and by 5e-5 rad/s more with 512(2H+1); it is then 2e-4 rad/s from the exact one, the
    truncation in H (4e-5 rad/s at H = 32 with 512(2H+1) steps).

    Parameters
    ----------
    harmonics : int
        H of the base.

    Returns
    -------
    int
        Steps per period.
    """
    return max(256, 128 * (2 * int(harmonics) + 1))


def piecewise_law_steps(hb: HarmonicBalance) -> int | None:
    """Magnus steps per period for hb's system: those of a piecewise law
    (:func:`monodromy_steps`, 32 times the smooth default) when the system
    declares force jumps, else None (default_magnus_steps).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.

    Returns
    -------
    int or None
    """
    from thrustdyn.solvers.system import force_jumps

    if not force_jumps(hb.system):
        return None
    return monodromy_steps(hb.basis.harmonics)


def _refuse_at_jump_crossings(hb: HarmonicBalance, method: str, points: np.ndarray,
                              crossings: np.ndarray | None = None) -> None:
    """InputError when a point's orbit crosses a declared force jump: Hill's method and the
    condensed monodromy have no saltation term (solvers/saltation.py); 'auto' takes the
    Magnus monodromy with saltation matrices at those points."""
    from thrustdyn.solvers.saltation import crossing_points

    hit = crossing_points(hb, points) if crossings is None else np.asarray(crossings, bool)
    if np.any(hit):
        i = int(np.flatnonzero(hit)[0])
        raise InputError("stability_method", method,
                         f"the orbit at {float(np.asarray(points)[i, -1]):.6g} rad/s (and "
                         f"{int(hit.sum()) - 1} more) crosses a jump of the force law, and "
                         f"this method has no saltation term there: use 'auto' or 'magnus'")


def _condensed_for(hb: HarmonicBalance) -> "CondensedMonodromy":
    """The CondensedMonodromy of hb, built once per HB object (A₀ diagonalised once)."""
    cm = hb.__dict__.get("_condensed_monodromy")
    if cm is None:
        cm = CondensedMonodromy(hb)
        hb.__dict__["_condensed_monodromy"] = cm
    return cm


def floquet_multipliers_batch(hb: HarmonicBalance, points: np.ndarray,
                              method: str = "auto") -> np.ndarray:
    """Floquet multipliers of many HB points (:func:`floquet_spectra_batch`).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    points : numpy.ndarray
        (p, m+1) points y = (q, ω): coefficients [m] then ω [rad/s].
    method : str
        'hill', 'magnus', 'condensed' or 'auto' (:func:`floquet_spectra_batch`).

    Returns
    -------
    numpy.ndarray
        (p, 2n) complex multipliers ρ [-] (2n − r with r first-order DOFs; inf in modulus
        beyond the float range).
    """
    return floquet_spectra_batch(hb, points, method).multipliers


def floquet_spectra_batch(hb: HarmonicBalance, points: np.ndarray,
                          method: str = "auto",
                          crossings: np.ndarray | None = None) -> ProductSpectrum:
    """Floquet multipliers of many HB points, as logarithms of their moduli and their phases.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    points : numpy.ndarray
        (p, m+1) points y = (q, ω): coefficients [m] then ω [rad/s].
    method : str
        'hill' (the 'auto' selection of the exponents, Hill matrices and eigenvalues in stacked
        calls), 'magnus' (the eigenvalues of the product of the Magnus steps,
        :func:`floquet_spectra_magnus`), 'condensed' (those of CondensedMonodromy, built once
        per hb) or 'auto' (stability_method_for: the method, and for a monodromy its steps
        per period, STEP_LEVELS). For a system that declares force jumps (``force_jumps``)
        'magnus' takes the steps of a piecewise law (:func:`piecewise_law_steps`) and
        multiplies the saltation matrices in where an orbit crosses a jump
        (magnus_saltation_step_matrices); 'hill' and 'condensed' refuse such points
        (InputError: no saltation term); 'auto' takes 'magnus'.
    crossings : numpy.ndarray, optional
        (p,) bool: which points' orbits cross a declared force jump
        (solvers.saltation.crossing_points of the same points), when the caller has them
        already (passed to :func:`floquet_spectra_magnus`); None: computed where needed.

    Returns
    -------
    ProductSpectrum
        (p,) spectra of 2n multipliers (2n − r with r first-order DOFs): ln|ρ| (finite beyond
        the float range), ρ/|ρ|, and for 'magnus' ln det Φ(T) exact for its steps (Liouville's
        formula on them); NaN for 'hill' and 'condensed', which have no steps.
    """
    N = state_size(hb)
    if len(points) == 0:
        return ProductSpectrum(np.zeros((0, N)), np.ones((0, N), complex), np.zeros(0),
                               np.ones(0, bool), 0)
    chosen = stability_method_for(hb, method, points, crossings)
    from thrustdyn.solvers.system import first_order_dofs

    automatic = method == "auto" and first_order_dofs(hb.system) is None
    steps = _auto_choice(hb, points, crossings)[1] if automatic else None
    if chosen == "magnus":
        return floquet_spectra_magnus(hb, points,
                                      steps if automatic else piecewise_law_steps(hb),
                                      crossings=crossings)
    n, H = hb.n_dof, hb.basis.harmonics
    p = len(points)
    if chosen == "condensed":
        rho = floquet_multipliers_condensed(hb, points, steps, condensed=_condensed_for(hb))
        with np.errstate(divide="ignore"):
            logmod = np.log(np.abs(rho))
        phase = np.where(rho != 0, rho / np.where(rho != 0, np.abs(rho), 1.0), 1.0 + 0j)
        return ProductSpectrum(logmod, phase, np.full(p, np.nan), np.ones(p, bool), 0)
    A = hill_matrices(hb, points)
    w = np.asarray(points, float)[:, -1]
    lam = hill_spectra(A)  # (p, 2m)
    idx = np.argsort(np.abs(lam.imag), axis=1, kind="stable")[:, : 2 * n]
    sel = np.take_along_axis(lam, idx, axis=1)  # (p, 2n)
    if H > 0:
        bad = _imag_selection_rejected(lam, sel, w)
        for i in np.flatnonzero(bad):
            sel[i] = _select_symmetric(A[i], H, n, w[i])
    T = (2.0 * np.pi / w)[:, None]
    # ρ = exp(λT): ln|ρ| = Re(λ)T stays finite where ρ itself overflows (Re(λ)T > 709)
    return ProductSpectrum(sel.real * T, np.exp(1j * sel.imag * T), np.full(p, np.nan),
                           np.ones(p, bool), 0)


HILL_DECOUPLING_RTOL = 1e-13
"""Entries of a stack of Hill matrices below this fraction of each matrix's largest entry, at
every point, count as round-off zeros when looking for decoupled blocks (hill_spectra)."""


def hill_spectra(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of a stack of Hill matrices, block by block where they decouple.

    A system whose coefficients K(t), C(t) are T/2-periodic (an odd force law without static
    load: the orbit carries odd harmonics only, x(t + T/2) = −x(t)) couples the even and odd
    harmonics of a perturbation only through round-off, so its Hill matrix is two blocks
    (Krack & Gross 2019, §4.3: the spectra of both together are the Floquet exponents and
    their copies). The pattern of entries above HILL_DECOUPLING_RTOL of a matrix's largest, at
    any point of the stack, gives the blocks (connected components); each block's eigenvalues
    are then found separately: two blocks of half the size cost a quarter of the whole. One
    block: the eigenvalues of the whole matrices. The spectra equal those of the whole
    matrices to round-off (the entries left out are round-off).

    Parameters
    ----------
    A : numpy.ndarray
        (p, 2m, 2m) Hill matrices (hill_matrices).

    Returns
    -------
    numpy.ndarray
        (p, 2m) complex eigenvalues [1/s], the blocks' spectra one after the other.
    """
    from scipy.sparse.csgraph import connected_components

    magnitude = np.abs(A)
    big = magnitude > HILL_DECOUPLING_RTOL * np.max(magnitude, axis=(1, 2), initial=0.0)[:, None, None]
    pattern = np.any(big, axis=0)
    n_blocks, labels = connected_components(pattern | pattern.T, directed=False)
    if n_blocks == 1:
        return np.linalg.eigvals(A).astype(complex)
    parts = []
    for b in range(n_blocks):
        idx = np.flatnonzero(labels == b)
        parts.append(np.linalg.eigvals(A[:, idx[:, None], idx[None, :]]).astype(complex))
    return np.concatenate(parts, axis=1)


def floquet_multipliers_hill(hb: HarmonicBalance, q: np.ndarray, omega: float,
                             selection: str = "auto") -> np.ndarray:
    """Floquet multipliers ρ = exp(λ·T), T = 2π/ω, from Hill's exponents (hill_exponents).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    q : numpy.ndarray
        HB coefficients [m].
    omega : float
        Frequency [rad/s].
    selection : str
        See hill_exponents.

    Returns
    -------
    numpy.ndarray
        (2n,) complex multipliers [-].

    Raises
    ------
    InputError
        ``selection = 'imag'`` where its selection takes a class twice (hill_exponents).
    """
    lam = hill_exponents(hb, q, omega, selection)
    return np.exp(lam * 2.0 * np.pi / omega)


def monodromy_matrix(hb: HarmonicBalance, q: np.ndarray, omega: float,
                     rtol: float = 1e-11, atol: float = 1e-12) -> np.ndarray:
    """Monodromy matrix Φ(T) of the variational equation y' = A(t)·y along the HB orbit,
    A = [[0, I], [−M⁻¹K(t), −M⁻¹C(t)]], K = ∂f/∂x, C = ∂f/∂v, by scipy's DOP853 (the
    reference of the Magnus method). Where the orbit crosses a force jump the system declares
    (``force_jumps``), the integration stops there and the crossing's saltation matrix
    (solvers/saltation.py) is multiplied in.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    q : numpy.ndarray
        HB coefficients [m].
    omega : float
        Frequency [rad/s].
    rtol, atol : float
        Integrator tolerances.

    Returns
    -------
    numpy.ndarray
        (2n, 2n) Φ(T) [-].
    """
    n = hb.n_dof
    if state_size(hb) != 2 * n:
        raise InputError("hb", "first_order_dofs", "the DOP853 monodromy is written for "
                         "second-order systems: use monodromy_matrices_magnus")
    Minv = np.linalg.inv(hb._M)
    Q = q.reshape(hb.basis.size, n)
    basis = hb.basis

    def rhs(t, y):
        tau = np.array([omega * t])
        x = (basis.matrix(tau) @ Q).T
        v = omega * (basis.matrix(tau) @ (basis.D @ Q)).T
        _, kx, cv = hb._forces(x, v)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -Minv @ kx[:, :, 0]
        A[n:, n:] = -Minv @ cv[:, :, 0]
        return (A @ y.reshape(2 * n, 2 * n)).ravel()

    from thrustdyn.solvers.saltation import jump_crossings, saltation_matrix
    from thrustdyn.solvers.system import force_jumps

    T = 2.0 * np.pi / omega
    crossings = jump_crossings(basis, Q, omega, force_jumps(hb.system))
    Phi, t = np.eye(2 * n), 0.0
    for c in crossings + (None,):  # integrate to each crossing, then jump by its saltation
        t_end = T if c is None else c.tau_rad / omega
        if t_end > t:
            sol = solve_ivp(rhs, (t, t_end), Phi.ravel(), method="DOP853", rtol=rtol,
                            atol=atol)
            Phi = sol.y[:, -1].reshape(2 * n, 2 * n)
        if c is not None:
            Phi = saltation_matrix(hb._M, c) @ Phi
        t = t_end
    return Phi


def floquet_multipliers_monodromy(hb: HarmonicBalance, q: np.ndarray, omega: float) -> np.ndarray:
    """Floquet multipliers as the eigenvalues of the monodromy matrix (monodromy_matrix).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    q : numpy.ndarray
        HB coefficients [m].
    omega : float
        Frequency [rad/s].

    Returns
    -------
    numpy.ndarray
        (2n,) complex multipliers [-].
    """
    return np.linalg.eigvals(monodromy_matrix(hb, q, omega))


def is_stable(multipliers: np.ndarray, tol: float = 1e-9) -> bool:
    """Asymptotic stability: every Floquet multiplier inside the unit circle, |ρ| < 1 − tol.

    Parameters
    ----------
    multipliers : numpy.ndarray
        Floquet multipliers (one of them is 1 at a fold).
    tol : float
        Margin below 1 (a fold has a multiplier 1 up to round-off: not counted stable).

    Returns
    -------
    bool
    """
    return bool(np.max(np.abs(multipliers)) < 1.0 - tol)


# -- monodromy from the HB orbit by a vectorised Magnus integrator ---------------------------
_GAUSS3 = 0.5 + np.array([-np.sqrt(15.0) / 10.0, 0.0, np.sqrt(15.0) / 10.0])
_PADE7 = (17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0)
_PADE7_THETA = 0.95  # ‖X‖₁ bound for a backward error ≤ 2⁻⁵³ (Higham, SIAM J. Matrix Anal. 2005)


_CHUNK_ENTRIES = 2e5

_NODE_ARRAY_BYTES = 120 * 1024
"""floquet_spectra_magnus for one DOF (2 × 2 steps, assembled entry by entry): points per chunk
such that an array over the chunk's Gauss nodes (p·ns·3 doubles: the samples, ∂f/∂x and ∂f/∂v
there, each Magnus term) stays below glibc's 128 kB mmap threshold (a margin for the
allocator's header), as FORCE_BLOCK_SAMPLES does for the force law: above it each of the ~60
temporaries of a chunk is mapped and unmapped by the allocator. The Duffing branch of
bench_hb (195 points): 27.5 µs per point in one chunk (281 kB arrays) at 60 steps, 21.4 in
chunks of 91; at 240 steps 118.5 -> 76.2 µs (chunks of 21) (CPU, least of 12 interleaved, load
5.5). Applied only where
it leaves at least _NODE_CHUNK_MIN_POINTS points per chunk: with fewer (a piecewise law's 1920
steps: 2 points), a chunk's fixed cost (~0.5 ms of calls) weighs as much as the mapped arrays
(726 vs 779 µs per point at 1920 steps, load 6), and the chunks stay as _CHUNK_ENTRIES sets
them. A performance setting only: the multipliers are the same to round-off (the product
spectra of separate chunks)."""

_NODE_CHUNK_MIN_POINTS = 16
"""Fewest points per chunk for which _NODE_ARRAY_BYTES bounds floquet_spectra_magnus's chunks."""


_SMALL_DIM = 3
"""Up to this matrix size a stack of products is summed over k by broadcasting (d passes over
the whole stack) instead of numpy's matmul, whose per-matrix overhead dominates for 2 × 2
and 3 × 3 blocks (the one- and 1.5-DOF monodromies: many thousands of step matrices)."""


def _mm(a, b):
    """a @ b for stacks of small square matrices (same numbers to round-off)."""
    d = a.shape[-1]
    if d > _SMALL_DIM:
        return a @ b
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    for i in range(d):
        for j in range(d):
            acc = a[..., i, 0] * b[..., 0, j]
            for k in range(1, d):
                acc = acc + a[..., i, k] * b[..., k, j]
            out[..., i, j] = acc
    return out


def _solve_small(a, b):
    """a⁻¹ b for stacks of square matrices: Cramer's rule for 2 × 2 (the Padé denominators of
    expm_stack, well conditioned for ‖X‖₁ <= θ₇), numpy's batched LU otherwise."""
    if a.shape[-1] != 2:
        return np.linalg.solve(a, b)
    det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    inv = np.empty_like(a)
    inv[..., 0, 0] = a[..., 1, 1]
    inv[..., 1, 1] = a[..., 0, 0]
    inv[..., 0, 1] = -a[..., 0, 1]
    inv[..., 1, 0] = -a[..., 1, 0]
    return _mm(inv / det[..., None, None], b)


def _commutator(a, b):
    return _mm(a, b) - _mm(b, a)


def expm_stack(X: np.ndarray) -> np.ndarray:
    """exp(X) of a stack of small matrices: scaling and squaring with Padé (7, 7).

    One scaling 2⁻ˢ for the whole stack (s from its largest 1-norm), so that everything is a
    batched matmul or solve (Higham, SIAM J. Matrix Anal. Appl. 26, 2005; the m = 7 branch of
    scipy.linalg.expm).

    Parameters
    ----------
    X : numpy.ndarray
        (..., d, d) matrices.

    Returns
    -------
    numpy.ndarray
        (..., d, d) exp(X).
    """
    d = X.shape[-1]
    if d == 2:
        return _expm_2x2(X)
    norm = float(np.max(np.sum(np.abs(X), axis=-2))) if X.size else 0.0
    s = max(0, int(np.ceil(np.log2(norm / _PADE7_THETA)))) if norm > _PADE7_THETA else 0
    A = X * 2.0**-s
    b = _PADE7
    eye = np.eye(d)
    A2 = _mm(A, A)
    A4 = _mm(A2, A2)
    A6 = _mm(A4, A2)
    U = _mm(A, b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
    V = b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye
    R = _solve_small(V - U, V + U)
    for _ in range(s):
        R = _mm(R, R)
    return R


def _expm_2x2(X: np.ndarray) -> np.ndarray:
    """exp(X) of a stack of real 2 × 2 matrices in closed form (Cayley–Hamilton): with
    μ = tr X/2, η = (X₀₀ − X₁₁)/2 and δ² = η² + X₀₁X₁₀ (the eigenvalues μ ± δ),
    exp(X) = e^μ·(cosh δ·I + (sinh δ/δ)·(X − μI)); for real δ the diagonal as
    ((δ ± η)e^{μ+δ} + (δ ∓ η)e^{μ−δ})/(2δ) with δ ± η free of cancellation
    (δ + η = X₀₁X₁₀/(δ − η) for η < 0), cos and sin for δ² < 0, and the series of
    cosh δ and sinh δ/δ where |δ²| < 1e-4 (error below 2⁻⁵³)."""
    a, b, c, d = X[..., 0, 0], X[..., 0, 1], X[..., 1, 0], X[..., 1, 1]
    mu = 0.5 * (a + d)
    eta = 0.5 * (a - d)
    bc = b * c
    delta2 = eta * eta + bc
    small = np.abs(delta2) < 1e-4
    real = (delta2 > 0.0) & ~small
    r = np.sqrt(np.abs(delta2))
    e = np.exp(mu)
    if not (real.any() or small.any()):  # every step oscillatory (the usual monodromy):
        # the cos/sin branch alone
        ch = np.cos(r)
        sh = np.sin(r) / r
        d00, d11, off = e * (ch + sh * eta), e * (ch - sh * eta), e * sh
    else:
        r_safe = np.where(small, 1.0, r)
        # δ ± η for real δ (no cancellation); elsewhere unused
        big = r + np.abs(eta)
        tiny = np.where(real, bc, 0.0) / np.where(real, big, 1.0)
        plus = np.where(eta >= 0.0, big, tiny)   # δ + η
        minus = np.where(eta >= 0.0, tiny, big)  # δ − η
        with np.errstate(over="ignore"):
            ep = np.exp(np.where(real, mu + r, mu))
            em = np.exp(np.where(real, mu - r, mu))
        ch = np.where(small, 1.0 + delta2 / 2.0 + delta2 * delta2 / 24.0, np.cos(r))
        sh = np.where(small, 1.0 + delta2 / 6.0 + delta2 * delta2 / 120.0, np.sin(r) / r_safe)
        d00 = np.where(real, (plus * ep + minus * em) / (2.0 * r_safe), e * (ch + sh * eta))
        d11 = np.where(real, (minus * ep + plus * em) / (2.0 * r_safe), e * (ch - sh * eta))
        off = np.where(real, (ep - em) / (2.0 * r_safe), e * sh)  # e^μ·sinh δ/δ
    out = np.empty(X.shape)
    out[..., 0, 0] = d00
    out[..., 1, 1] = d11
    out[..., 0, 1] = off * b
    out[..., 1, 0] = off * c
    return out


def _ordered_product(F: np.ndarray) -> np.ndarray:
    """F[..., m−1, :, :] ··· F[..., 1, :, :]·F[..., 0, :, :] by pairwise (tree) reduction."""
    while F.shape[-3] > 1:
        if F.shape[-3] % 2:
            last = F[..., -1:, :, :]
            F = np.concatenate([_mm(F[..., 1:-1:2, :, :], F[..., 0:-1:2, :, :]), last], axis=-3)
        else:
            F = _mm(F[..., 1::2, :, :], F[..., 0::2, :, :])
    return F[..., 0, :, :]


def default_magnus_steps(harmonics: int) -> int:
    """Steps per period of the Magnus monodromy: 4(2H+1) (≥ 16), 3 Gauss nodes each.

    Sixth order: on the Duffing curve (H = 7) the multipliers agree with an rtol-1e-11 DOP853
    monodromy to ~1e-7, on the NLvib two-mass chain to ~1e-8 (tests/solvers).

    Parameters
    ----------
    harmonics : int
        Harmonic order H.

    Returns
    -------
    int
    """
    return max(16, 4 * (2 * harmonics + 1))


def state_size(hb: HarmonicBalance) -> int:
    """Size of the first-order state of hb's system: 2n, or 2n − r with r first-order DOFs
    (solvers.system.FirstOrderForm).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.

    Returns
    -------
    int
    """
    from thrustdyn.solvers.system import first_order_dofs

    first = first_order_dofs(hb.system)
    return 2 * hb.n_dof - (0 if first is None else first.size)


def _magnus_exponent(a1, a2, a3):
    """Ω of the sixth-order Magnus step from α₁, α₂, α₃ (monodromy_matrices_magnus)."""
    C1 = _commutator(a1, a2)
    C2 = _commutator(a1, 2.0 * a3 + C1) * (-1.0 / 60.0)
    return a1 + a3 * (1.0 / 12.0) + _commutator(C1 - 20.0 * a1 - a3, a2 + C2) * (1.0 / 240.0)


def _exponents_first_order(hb, form, X, V, w, p, ns, h) -> np.ndarray:
    """Magnus step exponents Ω_k (p, ns, N, N) of Φ(T) on the first-order state y = (x, v_I) of a system with first-order DOFs
    (solvers.system.FirstOrderForm): dy/dτ = A(τ)·y/ω, balanced by the similarity
    w = D·y, D = diag(κ on x, 1/ω on v_I), κ = √max|G⁻¹K|/ω."""
    _, kx, cv = hb._forces(X, V)
    J = form.jacobian(kx, cv)                                  # (N, N, p·S)
    N = form.n_state
    J = J.transpose(2, 0, 1).reshape(p, ns, 3, N, N)
    n = form.n_dof
    kmax = np.max(np.abs(J[..., :, :n][..., form.rate_rows[form.inertial], :]), axis=(1, 2, 3, 4)) \
        if form.inertial.size else np.zeros(p)
    kappa = np.where(kmax > 0, np.sqrt(kmax) / w, 1.0)
    d = np.ones((p, N))
    d[:, :n] = kappa[:, None]
    d[:, n:] = 1.0 / w[:, None]
    At = J * (d[:, None, None, :, None] / d[:, None, None, None, :]) / w[:, None, None, None, None]
    c2, c3 = np.sqrt(15.0) * h / 3.0, 10.0 * h / 3.0
    a1 = h * At[:, :, 1]
    a2 = c2 * (At[:, :, 2] - At[:, :, 0])
    a3 = c3 * (At[:, :, 2] - 2.0 * At[:, :, 1] + At[:, :, 0])
    return _magnus_exponent(a1, a2, a3)


def monodromy_matrices_magnus(hb: HarmonicBalance, points: np.ndarray,
                              n_steps: int | None = None) -> np.ndarray:
    """Monodromy matrices Φ(T) of many HB points by the sixth-order Magnus method: the
    ordered product of :func:`magnus_step_matrices`.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    points : numpy.ndarray
        (p, m+1) points y = (q, ω): coefficients [m] then ω [rad/s].
    n_steps : int, optional
        Steps per period (default_magnus_steps).

    Returns
    -------
    numpy.ndarray
        (p, 2n, 2n) Φ(T) [-] (see :func:`magnus_step_matrices` for the state).
    """
    Y = np.asarray(points, float)
    Omega = _magnus_exponents(hb, Y, n_steps)
    Phi = _ordered_product(expm_stack(Omega))
    from thrustdyn.solvers.system import force_jumps

    if force_jumps(hb.system):
        from thrustdyn.solvers.saltation import crossing_points

        ns = Omega.shape[1]
        for i in np.flatnonzero(crossing_points(hb, Y)):
            Phi[i] = monodromy_magnus_saltation(hb, Y[i], ns)
    return Phi


@functools.lru_cache(maxsize=32)
def _gauss_node_bases(basis, ns: int) -> tuple[np.ndarray, np.ndarray]:
    """E and E·D at the three Gauss nodes of each of ns equal steps in τ (3ns, 2H+1), kept
    per (frozen) basis and step count."""
    h = 2.0 * np.pi / ns
    tau = (h * (np.arange(ns)[:, None] + _GAUSS3[None, :])).ravel()  # (3ns,)
    Eg = basis.matrix(tau)
    return Eg, Eg @ basis.D


def _magnus_exponents(hb: HarmonicBalance, Y: np.ndarray, n_steps: int | None) -> np.ndarray:
    """The Magnus steps' exponents Ω_k (p, ns, N, N) on the uniform grid
    (:func:`magnus_step_matrices`)."""
    b, n = hb.basis, hb.n_dof
    K = b.size
    p = Y.shape[0]
    ns = int(n_steps or default_magnus_steps(b.harmonics))
    h = 2.0 * np.pi / ns
    Q = Y[:, :-1].reshape(p, K, n)
    w = Y[:, -1]
    from thrustdyn.solvers.system import FirstOrderForm, first_order_dofs, force_jumps

    edges = kink_split_edges(hb, Y, ns)
    if edges is None:
        Eg, EDg = _gauss_node_bases(b, ns)
        S = Eg.shape[0]
        # every point's DOF rows (p·n, K) times the nodes' basis in one product each (a
        # stacked matmul makes one small product per point: twice the time at 85 points)
        Qr = Q.transpose(0, 2, 1).reshape(p * n, K)
        X = Qr.dot(Eg.T).reshape(p, n, S).transpose(1, 0, 2).reshape(n, p * S)
        V = (w[:, None, None] * Qr.dot(EDg.T).reshape(p, n, S)).transpose(1, 0, 2).reshape(
            n, p * S)
    else:  # each point on its own grid, split at its orbit's kink crossings
        X, V, h = _kink_split_states(b, Q, w, edges, ns)
        ns = h.shape[1]
        h = h[:, :, None, None]
    if first_order_dofs(hb.system) is not None:
        if force_jumps(hb.system):
            raise InputError("force_jumps", len(force_jumps(hb.system)), "the saltation "
                             "matrices are written for second-order systems, not for "
                             "first-order DOFs")
        return _exponents_first_order(hb, FirstOrderForm(hb.system), X, V, w, p, ns, h)
    _, kx, cv = hb._forces(X, V)
    if n == 1:
        return _exponents_one_dof(kx[0, 0].reshape(p, ns, 3) / hb._M[0, 0],
                                  cv[0, 0].reshape(p, ns, 3) / hb._M[0, 0], w,
                                  h if np.ndim(h) == 0 else h[:, :, 0, 0])
    Minv = np.linalg.inv(hb._M)
    MK = (Minv @ kx.transpose(2, 0, 1)).reshape(p, ns, 3, n, n)
    MC = (Minv @ cv.transpose(2, 0, 1)).reshape(p, ns, 3, n, n)
    kmax = np.max(np.abs(MK), axis=(1, 2, 3, 4))
    kappa = np.where(kmax > 0, np.sqrt(kmax) / w, 1.0)
    # the lower blocks −M⁻¹K/(ω²κ), −M⁻¹C/ω of A at the three nodes, combined before assembly
    # (α₂ and α₃ have no upper blocks: the upper right κ·I is constant)
    Kt = MK * (-1.0 / (w**2 * kappa))[:, None, None, None, None]
    Ct = MC * (-1.0 / w)[:, None, None, None, None]
    G = np.concatenate([Kt, Ct], axis=-1)  # (p, ns, 3, n, 2n): lower block row of A
    c2, c3 = np.sqrt(15.0) * h / 3.0, 10.0 * h / 3.0
    a1 = np.zeros((p, ns, 2 * n, 2 * n))
    a1[:, :, :n, n:] = (h * kappa[:, None, None, None]) * np.eye(n)
    a1[:, :, n:, :] = h * G[:, :, 1]
    a2 = np.zeros_like(a1)
    a2[:, :, n:, :] = c2 * (G[:, :, 2] - G[:, :, 0])
    a3 = np.zeros_like(a1)
    a3[:, :, n:, :] = c3 * (G[:, :, 2] - 2.0 * G[:, :, 1] + G[:, :, 0])
    return _magnus_exponent(a1, a2, a3)


def _commutator_2x2(x, y):
    """[x, y] of 2 × 2 matrices given by their entries (x00, x01, x10, x11), each an array or
    a scalar (broadcast): traceless, [x, y]00 = x01·y10 − y01·x10."""
    x00, x01, x10, x11 = x
    y00, y01, y10, y11 = y
    d = x01 * y10 - y01 * x10
    return (d, x01 * (y11 - y00) - y01 * (x11 - x00), x10 * (y00 - y11) - y10 * (x00 - x11),
            -d)


def _exponents_one_dof(mk, mc, w, h) -> np.ndarray:
    """The Magnus step exponents Ω_k (p, ns, 2, 2) of a one-DOF system (the formulas of
    :func:`_magnus_exponents` and :func:`_magnus_exponent`) on the entries of the 2 × 2
    matrices: α₁, α₂, α₃ have a zero upper row but for α₁'s κ·h, so the commutators are a few
    products of (p, ns) arrays instead of stacked matrix products.

    mk, mc: M⁻¹·∂f/∂x, M⁻¹·∂f/∂v at the three Gauss nodes of every step, (p, ns, 3); w: (p,)
    ω [rad/s]; h: the step length [rad], a scalar or (p, ns)."""
    kmax = np.max(np.abs(mk), axis=(1, 2))
    kappa = np.where(kmax > 0, np.sqrt(kmax) / w, 1.0)
    kt = mk * (-1.0 / (w**2 * kappa))[:, None, None]
    ct = mc * (-1.0 / w)[:, None, None]
    c2, c3 = np.sqrt(15.0) * h / 3.0, 10.0 * h / 3.0
    a1 = (0.0, h * kappa[:, None], h * kt[:, :, 1], h * ct[:, :, 1])
    a2 = (0.0, 0.0, c2 * (kt[:, :, 2] - kt[:, :, 0]), c2 * (ct[:, :, 2] - ct[:, :, 0]))
    a3 = (0.0, 0.0, c3 * (kt[:, :, 2] - 2.0 * kt[:, :, 1] + kt[:, :, 0]),
          c3 * (ct[:, :, 2] - 2.0 * ct[:, :, 1] + ct[:, :, 0]))
    # the commutators with the zero entries of α₁, α₂, α₃ dropped (the same sums: exact)
    _, A, B, C = a1
    b2, c2, b3, c3 = a2[2], a2[3], a3[2], a3[3]
    d1 = A * b2
    C1 = (d1, A * c2, b2 * C - B * c2, -d1)  # [α₁, α₂]
    u00, u01, u10, u11 = C1[0], C1[1], 2.0 * b3 + C1[2], 2.0 * c3 + C1[3]  # 2α₃ + C1
    d2 = A * u10 - u01 * B
    C2 = tuple(v * (-1.0 / 60.0) for v in (d2, A * (u11 - u00) - u01 * C,
                                           B * (u00 - u11) + u10 * C, -d2))
    last = _commutator_2x2((C1[0], C1[1] - 20.0 * A, C1[2] - 20.0 * B - b3,
                            C1[3] - 20.0 * C - c3),
                           (C2[0], C2[1], b2 + C2[2], c2 + C2[3]))
    out = np.empty(kt.shape[:2] + (2, 2))
    out[:, :, 0, 0] = last[0] * (1.0 / 240.0)
    out[:, :, 0, 1] = A + last[1] * (1.0 / 240.0)
    out[:, :, 1, 0] = B + b3 * (1.0 / 12.0) + last[2] * (1.0 / 240.0)
    out[:, :, 1, 1] = C + c3 * (1.0 / 12.0) + last[3] * (1.0 / 240.0)
    return out


def _kink_split_states(b, Q, w, edges, ns_uniform):
    """Positions and velocities (n, p·3L) at the Gauss nodes of the split grids ``edges``
    (p, L+1) (:func:`kink_split_edges`), and the step lengths (p, L): the steps that are
    steps of the uniform grid take the uniform grid's nodes (one basis matrix for all the
    points), the others (the sub-steps at the crossings, the padding) their own."""
    p, n = Q.shape[0], Q.shape[2]
    h = np.diff(edges, axis=1)
    L = h.shape[1]
    uniform = np.linspace(0.0, 2.0 * np.pi, ns_uniform + 1)
    k = np.clip(np.searchsorted(uniform, edges[:, :-1]), 0, ns_uniform - 1)
    on_grid = (uniform[k] == edges[:, :-1]) & (uniform[k + 1] == edges[:, 1:])
    tau_u = (uniform[:-1, None] + np.diff(uniform)[:, None] * _GAUSS3).ravel()
    Eu = b.matrix(tau_u)
    Xu = (Eu @ Q).reshape(p, ns_uniform, 3, n)
    Vu = ((Eu @ b.D) @ Q).reshape(p, ns_uniform, 3, n)
    rows = np.arange(p)[:, None]
    X = Xu[rows, k]  # (p, L, 3, n)
    V = Vu[rows, k]
    pi, li = np.nonzero(~on_grid)
    if pi.size:
        t = edges[pi, li, None] + h[pi, li, None] * _GAUSS3  # (c, 3)
        Em = b.matrix(t.ravel()).reshape(pi.size, 3, -1)
        X[pi, li] = Em @ Q[pi]
        V[pi, li] = (Em @ b.D) @ Q[pi]
    V = V * w[:, None, None, None]
    return (X.transpose(3, 0, 1, 2).reshape(n, p * 3 * L),
            V.transpose(3, 0, 1, 2).reshape(n, p * 3 * L), h)


def kink_split_edges(hb: HarmonicBalance, points: np.ndarray, n_steps: int) -> np.ndarray | None:
    """Step boundaries of the Magnus monodromy split at each orbit's kink crossings.

    For a system that declares ``force_kinks`` (solvers.system.ForceKink: f continuous, its
    Jacobians jumping), the uniform grid of n_steps steps in τ = ωt on [0, 2π] gets the phases
    where each point's orbit crosses a kink's surface c·x = x_k (one DOF's position, or a
    relative one: a film between two moving masses; located as the saltation code locates
    jump crossings, in a batch: solvers.saltation.crossing_phases_batch) as extra boundaries,
    so every step sees one smooth piece of the law and the sixth order of the Magnus step holds (Blanes, Casas &
    Ros 2000; a step straddling a kink is of second order, :func:`monodromy_steps`). The grids
    of points with fewer crossings end with zero-length steps (exp(0) = I) so the batch keeps
    one shape; a crossing on a uniform boundary adds one there too.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.
    points : numpy.ndarray
        (p, m+1) points y = (q, ω).
    n_steps : int
        Uniform steps per period.

    Returns
    -------
    numpy.ndarray or None
        (p, n_steps + c + 1) sorted boundaries [rad], c the most crossings of a point; None
        when the system declares no kink or has first-order DOFs (its monodromy keeps the
        uniform grid).
    """
    from thrustdyn.solvers.saltation import crossing_phases_batch
    from thrustdyn.solvers.system import first_order_dofs, force_kinks

    kinks = force_kinks(hb.system)
    if not kinks or first_order_dofs(hb.system) is not None:
        return None
    b, n = hb.basis, hb.n_dof
    Y = np.atleast_2d(np.asarray(points, float))
    uniform = np.linspace(0.0, 2.0 * np.pi, int(n_steps) + 1)
    phases = crossing_phases_batch(b, Y[:, :-1].reshape(len(Y), b.size, n), kinks)
    extra = np.full((len(Y), max(c.size for c in phases)), 2.0 * np.pi)
    for i, c in enumerate(phases):
        extra[i, :c.size] = c
    # a crossing on a uniform boundary, and the padding at 2π, make zero-length steps
    return np.sort(np.concatenate([np.broadcast_to(uniform, (len(Y), uniform.size)), extra],
                                  axis=1), axis=1)


def magnus_step_matrices(hb: HarmonicBalance, points: np.ndarray,
                         n_steps: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The step matrices exp(Ω_k) of the sixth-order Magnus monodromy of many HB points, and
    the exact log-determinant of their product.

    The variational equation M·y'' + C(t)·y' + K(t)·y = 0 along each HB orbit (K = ∂f/∂x,
    C = ∂f/∂v evaluated from the Fourier series at three Gauss nodes of each of n_steps equal
    steps in τ = ωt) is integrated by the sixth-order Magnus method of Blanes, Casas & Ros
    (BIT 40, 2000; Blanes, Casas, Oteo & Ros, Phys. Rep. 470, 2009): per step::

        α₁ = h·A₂, α₂ = (√15·h/3)(A₃ − A₁), α₃ = (10h/3)(A₃ − 2A₂ + A₁),
        C₁ = [α₁, α₂], C₂ = −[α₁, 2α₃ + C₁]/60,
        Ω = α₁ + α₃/12 + [−20α₁ − α₃ + C₁, α₂ + C₂]/240,   Φ_step = exp(Ω),

    exact for a constant A whatever its stiffness. State (κ·y, dy/dτ) with the constant
    κ = √max|M⁻¹K|/ω balances the blocks (a similarity: multipliers unchanged).
    All points and steps are processed together: one internal-force call, batched matmuls.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    points : numpy.ndarray
        (p, m+1) points y = (q, ω): coefficients [m] then ω [rad/s].
    n_steps : int, optional
        Steps per period (default_magnus_steps).

    Returns
    -------
    steps : numpy.ndarray
        (p, ns, 2n, 2n) exp(Ω_k) [-], the first step first; with r first-order DOFs
        (solvers.system ``first_order_dofs``) (p, ns, 2n − r, 2n − r) on the state (x, v_I)
        of solvers.system.FirstOrderForm (the same steps on A(τ) = ∂F/∂y, balanced by
        diag(κ, 1/ω)). Their ordered product is Φ(T) (without the saltation of jump
        crossings: :func:`magnus_saltation_step_matrices`).
    log_determinant : numpy.ndarray
        (p,) ln det Φ(T) = Σ_k tr Ω_k [-], exact for these steps (det exp Ω = exp tr Ω): the
        three-point Gauss rule of Liouville's ∮ tr A dτ on each step, since
        tr Ω = h·(5 tr A₁ + 8 tr A₂ + 5 tr A₃)/18 (the commutators are traceless).
    """
    Y = np.asarray(points, float)
    Omega = _magnus_exponents(hb, Y, n_steps)
    return expm_stack(Omega), _traces(Omega).sum(axis=-1)


def _traces(X: np.ndarray) -> np.ndarray:
    """tr X of a stack (..., d, d): the diagonal summed in order, entry by entry for the
    small blocks (numpy.trace over the last two axes of a large stack of 2 × 2 matrices costs
    ten times the two slices)."""
    d = X.shape[-1]
    if d > _SMALL_DIM:
        return np.einsum("...ii->...", X)
    out = X[..., 0, 0].copy()
    for i in range(1, d):
        out += X[..., i, i]
    return out


def monodromy_magnus_saltation(hb: HarmonicBalance, point: np.ndarray,
                               n_steps: int | None = None) -> np.ndarray:
    """Monodromy Φ(T) of one HB point whose orbit crosses declared force jumps: the Magnus
    steps of :func:`monodromy_matrices_magnus` on a grid whose boundaries include the
    crossings, the saltation matrix of each crossing multiplied in there
    (solvers/saltation.py).

    Between the crossings the Jacobians are smooth, so no step straddles a jump and the
    sixth order of the steps holds; at a crossing, S = [[I, 0], [G, I]],
    G = −M⁻¹·J·cᵀ/|c·v| (c the jump surface's normal, e_d for one DOF), in the balanced state
    (κ·y, dy/dτ): [[I, 0], [G/(ωκ), I]].
    Without a crossing this is the Magnus monodromy on the uniform grid.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (a second-order system declaring ``force_jumps``).
    point : numpy.ndarray
        (m+1,) point y = (q, ω): coefficients [m] then ω [rad/s].
    n_steps : int, optional
        Uniform steps per period before the crossings are added (default_magnus_steps).

    Returns
    -------
    numpy.ndarray
        (2n, 2n) Φ(T) in the balanced state [-] (the multipliers of the physical one).
    """
    F, stops, salts, _, _ = _saltation_steps(hb, point, n_steps)
    n2 = F.shape[-1]
    Phi = np.eye(n2)
    start = 0
    for k, S in zip(stops, salts):
        if k > start:
            Phi = _ordered_product(F[start:k]) @ Phi
        start = k
        Phi = S @ Phi
    if F.shape[0] > start:
        Phi = _ordered_product(F[start:]) @ Phi
    return Phi


def magnus_saltation_step_matrices(hb: HarmonicBalance, point: np.ndarray,
                                   n_steps: int | None = None) -> tuple[np.ndarray, float]:
    """The factors of :func:`monodromy_magnus_saltation`: its Magnus steps with the saltation
    matrix of each crossing in its place, and the exact log-determinant of their product.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (a second-order system declaring ``force_jumps``).
    point : numpy.ndarray
        (m+1,) point y = (q, ω): coefficients [m] then ω [rad/s].
    n_steps : int, optional
        Uniform steps per period before the crossings are added (default_magnus_steps).

    Returns
    -------
    factors : numpy.ndarray
        (steps + crossings, 2n, 2n) in the order applied, the first first [-].
    log_determinant : float
        ln det Φ(T) = Σ_k tr Ω_k [-] (det S = 1: S − I has a zero diagonal).
    """
    F, stops, salts, logdet, _ = _saltation_steps(hb, point, n_steps)
    return _factors_with_saltations(F, stops, salts), logdet


def _factors_with_saltations(F, stops, salts):
    """The steps F with each saltation matrix inserted after the steps it follows."""
    parts, start = [], 0
    for k, S in zip(stops, salts):
        parts.append(F[start:k])
        parts.append(S[None])
        start = k
    parts.append(F[start:])
    return np.concatenate(parts, axis=0)


def magnus_physical_step_matrices(hb: HarmonicBalance, point: np.ndarray,
                                  n_steps: int | None = None) -> np.ndarray:
    """The factors of :func:`magnus_saltation_step_matrices` (the Magnus steps, with the
    saltation matrix of each jump crossing in its place) in the physical state (x, v).

    The Magnus steps act on the balanced state w = D·(x, v), D = diag(κ·I, I/ω); the factors
    here are D⁻¹·F_k·D, whose ordered product is the physical Φ(T): the same multipliers, and
    the eigenvectors of the state (x, v) (e.g. a critical Floquet vector for branch switching,
    solvers.product_spectrum.product_eigenvector).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (a second-order system).
    point : numpy.ndarray
        (m+1,) point y = (q, ω): coefficients [m] then ω [rad/s].
    n_steps : int, optional
        Uniform steps per period before the crossings are added (default_magnus_steps).

    Returns
    -------
    numpy.ndarray
        (steps + crossings, 2n, 2n) in the order applied, the first first [-, s, 1/s in the
        off-diagonal blocks].
    """
    F, stops, salts, _, kappa = _saltation_steps(hb, point, n_steps)
    F = _factors_with_saltations(F, stops, salts)
    n, w = hb.n_dof, float(np.asarray(point, float)[-1])
    d = np.concatenate([np.full(n, kappa), np.full(n, 1.0 / w)])
    return F * (d[None, None, :] / d[None, :, None])


def _saltation_steps(hb, point, n_steps):
    """The Magnus steps on the grid refined at the crossings, the step index after which each
    saltation matrix applies, those matrices, Σ tr Ω_k (monodromy_magnus_saltation) and the
    balance κ of the state (κ·y, dy/dτ)."""
    from thrustdyn.solvers.saltation import jump_crossings, saltation_matrix
    from thrustdyn.solvers.system import force_jumps

    b, n = hb.basis, hb.n_dof
    y = np.asarray(point, float)
    w = float(y[-1])
    Q = y[:-1].reshape(b.size, n)
    ns = int(n_steps or default_magnus_steps(b.harmonics))
    crossings = jump_crossings(b, Q, w, force_jumps(hb.system))
    edges = np.union1d(np.linspace(0.0, 2.0 * np.pi, ns + 1), [c.tau_rad for c in crossings])
    split = kink_split_edges(hb, y[None], ns)  # declared kinks: boundaries on their crossings
    if split is not None:
        edges = np.union1d(edges, split[0])
    h = np.diff(edges)
    m = h.size
    tau = (edges[:-1, None] + h[:, None] * _GAUSS3[None, :]).ravel()
    Eg = b.matrix(tau)
    X = (Eg @ Q).T
    V = w * (Eg @ (b.D @ Q)).T
    _, kx, cv = hb._forces(X, V)
    Minv = np.linalg.inv(hb._M)
    MK = (Minv @ kx.transpose(2, 0, 1)).reshape(m, 3, n, n)
    MC = (Minv @ cv.transpose(2, 0, 1)).reshape(m, 3, n, n)
    kmax = float(np.max(np.abs(MK)))
    kappa = np.sqrt(kmax) / w if kmax > 0 else 1.0
    G = np.concatenate([MK * (-1.0 / (w**2 * kappa)), MC * (-1.0 / w)], axis=-1)
    hh = h[:, None, None]
    a1 = np.zeros((m, 2 * n, 2 * n))
    a1[:, :n, n:] = hh * kappa * np.eye(n)
    a1[:, n:, :] = hh * G[:, 1]
    a2 = np.zeros_like(a1)
    a2[:, n:, :] = (np.sqrt(15.0) / 3.0) * hh * (G[:, 2] - G[:, 0])
    a3 = np.zeros_like(a1)
    a3[:, n:, :] = (10.0 / 3.0) * hh * (G[:, 2] - 2.0 * G[:, 1] + G[:, 0])
    Omega = _magnus_exponent(a1, a2, a3)
    F = expm_stack(Omega)
    stops, salts = [], []
    for c in crossings:
        stops.append(int(np.searchsorted(edges, c.tau_rad)))  # edges[k] == τ_c: after 0..k−1
        S = np.eye(2 * n)
        S[n:, :n] = saltation_matrix(hb._M, c)[n:, :n] / (w * kappa)
        salts.append(S)
    return F, stops, salts, float(np.trace(Omega, axis1=-2, axis2=-1).sum()), kappa




def floquet_multipliers_magnus(hb: HarmonicBalance, points: np.ndarray,
                               n_steps: int | None = None) -> np.ndarray:
    """Floquet multipliers of many HB points from their Magnus steps
    (:func:`floquet_spectra_magnus`).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    points : numpy.ndarray
        (p, m+1) points y = (q, ω).
    n_steps : int, optional
        Steps per period (default_magnus_steps).

    Returns
    -------
    numpy.ndarray
        (p, 2n) complex multipliers [-] (inf in modulus beyond the float range).
    """
    return floquet_spectra_magnus(hb, points, n_steps).multipliers


def floquet_spectra_magnus(hb: HarmonicBalance, points: np.ndarray,
                           n_steps: int | None = None,
                           crossings: np.ndarray | None = None) -> ProductSpectrum:
    """Floquet multipliers of many HB points as the eigenvalues of the product of their Magnus
    steps (and saltation matrices where an orbit crosses a declared force jump), computed
    from the factors without forming Φ(T) (solvers.product_spectrum: orthogonal iteration on
    the periodic product), with ln det Φ(T) = Σ tr Ω_k exact for the steps.

    The eigenvalues of the formed Φ(T) carry an absolute error ≈ ε·|ρ_max|: a multiplier
    below that is round-off there, and Φ(T) overflows beyond 1e308; from the factors each
    ln|ρ| keeps a relative error of a few ε per step.

    Points are processed in chunks of ≈ _CHUNK_ENTRIES step-matrix entries (bounded memory,
    arrays that stay in cache), for one DOF of at most _NODE_ARRAY_BYTES per node array.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (its basis, samples and system).
    points : numpy.ndarray
        (p, m+1) points y = (q, ω).
    n_steps : int, optional
        Steps per period (default_magnus_steps).
    crossings : numpy.ndarray, optional
        (p,) bool: which points' orbits cross a declared force jump
        (solvers.saltation.crossing_points of the same points), when the caller has them
        already; None: computed here.

    Returns
    -------
    ProductSpectrum
        (p,) spectra: ln|ρ|, ρ/|ρ|, ln det Φ(T) and convergence.
    """
    from thrustdyn.solvers.system import force_jumps

    N = state_size(hb)
    Y = np.asarray(points, float)
    if len(Y) == 0:
        return ProductSpectrum(np.zeros((0, N)), np.ones((0, N), complex), np.zeros(0),
                               np.ones(0, bool), 0)
    ns = int(n_steps or default_magnus_steps(hb.basis.harmonics))
    cross = np.zeros(len(Y), bool)
    if force_jumps(hb.system):
        from thrustdyn.solvers.saltation import crossing_points

        cross = (crossing_points(hb, Y) if crossings is None
                 else np.asarray(crossings, bool).reshape(len(Y)))
    logmod = np.empty((len(Y), N))
    phase = np.empty((len(Y), N), complex)
    logdet = np.empty(len(Y))
    conv = np.empty(len(Y), bool)
    sweeps = 0

    def put(idx, spec):
        nonlocal sweeps
        logmod[idx], phase[idx] = spec.log_modulus, spec.phase
        logdet[idx], conv[idx] = spec.log_abs_determinant, spec.converged
        sweeps = max(sweeps, spec.sweeps)

    smooth = np.flatnonzero(~cross)
    chunk = max(1, int(_CHUNK_ENTRIES // (ns * N ** 2)))
    node_chunk = _NODE_ARRAY_BYTES // (3 * ns * 8)
    if N == 2 and node_chunk >= _NODE_CHUNK_MIN_POINTS:  # one DOF: the (p, ns, 3) node
        chunk = min(chunk, node_chunk)  # arrays below the allocator's mmap threshold
    for i in range(0, smooth.size, chunk):
        idx = smooth[i:i + chunk]
        F, ld = magnus_step_matrices(hb, Y[idx], ns)
        with np.errstate(over="ignore", invalid="ignore"):
            put(idx, product_spectrum(F, ld))
    for i in np.flatnonzero(cross):
        F, ld = magnus_saltation_step_matrices(hb, Y[i], ns)
        with np.errstate(over="ignore", invalid="ignore"):
            spec = product_spectrum(F[None], np.array([ld]))
        put(np.array([i]), spec)
    return ProductSpectrum(logmod, phase, logdet, conv, sweeps)


def monodromy_eigenvalues(M: np.ndarray) -> np.ndarray:
    """Floquet multipliers of a stack of monodromy matrices.

    A matrix whose product of steps left the float range (an orbit that grows by more than
    ~1e308 per period) has every multiplier inf: unstable, as the overflow of Hill's
    exp(λT) gives.

    Parameters
    ----------
    M : numpy.ndarray
        (..., N, N) monodromy matrices Φ(T) [-].

    Returns
    -------
    numpy.ndarray
        (..., N) complex multipliers [-].
    """
    M = np.asarray(M)
    finite = np.isfinite(M).all(axis=(-2, -1))
    out = np.full(M.shape[:-1], np.inf + 0j)
    if finite.any():
        out[finite] = np.linalg.eigvals(M[finite]).astype(complex)
    return out


# -- condensed monodromy: the time-varying part only on the declared nonlinear DOFs ----------
CONDENSED_NODES = 5
"""Gauss nodes per step of the condensed monodromy's exponential collocation."""


def _phi_functions(w: np.ndarray, kmax: int = 3) -> np.ndarray:
    """φ_k(w) = ∫₀¹ e^{(1−θ)w} θ^{k−1}/(k−1)! dθ for k = 0..kmax (φ₀ = eʷ), shape (kmax+1, …).

    |w| < 1: φ_kmax by its Taylor series Σ_j w^j/(j+kmax)! (Horner, 22 terms: round-off),
    then φ_k = w·φ_{k+1} + 1/k! downwards; |w| ≥ 1: φ_{k+1} = (φ_k − 1/k!)/w upwards (no
    cancellation either way).
    """
    w = np.asarray(w, dtype=complex)
    fact = np.cumprod(np.r_[1.0, np.arange(1, kmax + 23)])  # j! for j = 0..kmax+22
    small = np.abs(w) < 1.0
    ws = np.where(small, w, 0.0)
    wl = np.where(small, 1.0, w)
    up = np.empty((kmax + 1,) + w.shape, dtype=complex)
    up[0] = np.exp(w)
    for k in range(1, kmax + 1):
        up[k] = (up[k - 1] - 1.0 / fact[k - 1]) / wl
    down = np.empty_like(up)
    acc = np.full(w.shape, 1.0 / fact[kmax + 21], dtype=complex)
    for j in range(20, -1, -1):
        acc = acc * ws + 1.0 / fact[kmax + j]
    down[kmax] = acc
    for k in range(kmax - 1, -1, -1):
        down[k] = ws * down[k + 1] + 1.0 / fact[k]
    return np.where(small, down, up)


class CondensedMonodromy:
    """Monodromy matrices of a system whose time variation sits in a few declared DOFs.

    For a system declaring ``nonlinear_dofs`` c (solvers/system.py: outside them its internal
    force is K x + C v with constant matrices), the variational equation along an HB orbit is

        y' = (A₀ + L·Δ(t)·Sᵀ)·y,   y = (x, x'),   Δ(t) = −[K_cc(t) − K_cc⁰, C_cc(t) − C_cc⁰],

    A₀ the state matrix of the system linearised at its reference position (computed and
    diagonalised once, A₀ = V·diag(d)·V⁻¹: it depends neither on the point nor on ω), L =
    [0; M⁻¹E_c], Sᵀ the selection of (x_c, x'_c). On each of m equal steps h of the period the
    exponential collocation method at s Gauss nodes c_i (Hochbruck & Ostermann, Acta Numerica
    19, 2010, §2.3: the exponential Runge–Kutta method whose stages are collocation conditions)
    integrates A₀ exactly and the low-rank part through the Lagrange polynomials ℓ_j of the
    nodes. In the eigenbasis (L̃ = V⁻¹L, S̃ = SᵀV) its step map is diagonal plus a rank-s·c
    term whose outer factors are the same for every step:

        P_k = E + B·Z_k·𝐒,   E = e^{hd},   B = h·[b_j(hd)·L̃]_j,   𝐒 = [S̃·e^{c_i h d}]_i,

    Z_k = 𝔻_k(I − h·W·𝔻_k)⁻¹, W_ij = S̃·a_ij(hd)·L̃, 𝔻_k = blockdiag(Δ(t_k + c_j h)),
    a_ij(z) = ∫₀^{c_i} e^{(c_i−τ)z}ℓ_j(τ)dτ, b_j(z) = ∫₀¹ e^{(1−τ)z}ℓ_j(τ)dτ (φ-functions).
    The product Φ = P_{m−1}···P₀ follows from the small Ψ_k = 𝐒·P_{k−1}···P₀ by the discrete
    convolution Ψ_k = 𝐒E^k + Σ_{j<k} (𝐒E^{k−1−j}B)·Z_jΨ_j and Φ = E^m + Σ_k E^{m−1−k}B·Z_kΨ_k:
    a point costs O(m²s²c²n) + O(m s c n²) plus the eigenvalues of Φ, (2n)³, and no (2n)³ work
    per step (the Magnus monodromy: m·(2n)³). Where 2·2n ≤ m·s·c the steps are multiplied
    one by one instead, Φ_{k+1} = E·Φ_k + B·Z_k·(𝐒·Φ_k), O(m s c n²), in real arithmetic
    (the real basis of the conjugate eigenvalue pairs); the multipliers are the eigenvalues
    of the real V·Φ·V⁻¹.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system; its system must declare ``nonlinear_dofs``.
    n_nodes : int
        Gauss nodes s of the exponential collocation per step.

    Raises
    ------
    InputError
        When the system declares no (or invalid) nonlinear DOFs.
    """

    def __init__(self, hb: HarmonicBalance, n_nodes: int = CONDENSED_NODES):
        from thrustdyn.solvers.system import nonlinear_dofs, reference_position

        system = hb.system
        c = nonlinear_dofs(system)
        if c is None or c.size == 0:
            raise InputError("nonlinear_dofs", None, "the condensed stability method needs a "
                             "system that declares its nonlinear DOFs")
        n = hb.n_dof
        self.hb, self.c, self.n = hb, c, n
        x0 = reference_position(system)
        _, k0, c0 = hb._forces(x0[:, None], np.zeros((n, 1)))
        self.K0, self.C0 = k0[:, :, 0], c0[:, :, 0]
        Minv = np.linalg.inv(hb._M)
        A0 = np.zeros((2 * n, 2 * n))
        A0[:n, n:] = np.eye(n)
        A0[n:, :n] = -Minv @ self.K0
        A0[n:, n:] = -Minv @ self.C0
        d, V = np.linalg.eig(A0)
        self.d, self.V = d, V
        self.Vinv = np.linalg.inv(V)
        # LAPACK gives a real matrix's complex eigenvalues as conjugate pairs, the one with
        # Im > 0 first, their vectors conjugate: the real pair basis of _propagated
        first = np.flatnonzero(d.imag > 0)
        second = first + 1
        self._pairs = None
        if (second.size == 0 or second[-1] < d.size) and np.array_equal(
                d[np.minimum(second, d.size - 1)], np.conj(d[first])) and np.count_nonzero(
                d.imag) == 2 * first.size and np.array_equal(
                V[:, np.minimum(second, d.size - 1)], np.conj(V[:, first])):
            self._pairs = (first, second)
        L = np.zeros((2 * n, c.size))
        L[n:] = Minv[:, c]
        self.Lt = np.linalg.solve(V, L)  # (2n, c)
        self.St = V[np.r_[c, n + c]]  # (2c, 2n)
        x, _ = np.polynomial.legendre.leggauss(int(n_nodes))
        self.nodes = 0.5 * (x + 1.0)
        Vd = np.vander(self.nodes, self.nodes.size, increasing=True)  # c_i^p
        self.lagrange = np.linalg.inv(Vd).T  # ℓ_j(τ) = Σ_p lagrange[j, p]·τ^p

    def _weights(self, h: float):
        """b_j(hd) (s, 2n), a_ij(hd) (s, s, 2n), e^{c_i h d} (s, 2n), e^{hd} (2n,)."""
        s = self.nodes.size
        z = h * self.d
        fact = np.cumprod(np.r_[1.0, np.arange(1, s)])  # p!

        # ∫₀^f e^{(f−τ)z} τ^p dτ = f^{p+1} p! φ_{p+1}(f·z) for f = 1 and every node
        fr = np.r_[1.0, self.nodes]
        phi = _phi_functions(fr[:, None] * z[None, :], s)  # (s+1, s+1, 2n): [k, f, :]
        powers = fr[None, :] ** (np.arange(s) + 1.0)[:, None] * fact[:, None]  # (p, f)
        mom = powers[:, :, None] * phi[1:]  # (p, f, 2n)
        lm = np.einsum("jp,pfn->fjn", self.lagrange, mom)  # (f, j, 2n)
        return lm[0], lm[1:], phi[0, 1:], phi[0, 0]

    def _deltas(self, Y: np.ndarray, m: int) -> np.ndarray:
        """Δ at every step's Gauss nodes of every point, (p, m, s, c, 2c)."""
        from thrustdyn.solvers.system import nonlinear_jacobians

        hb, n, c = self.hb, self.n, self.c
        b_, K = hb.basis, hb.basis.size
        p = Y.shape[0]
        s = self.nodes.size
        nc = c.size
        tau = ((np.arange(m)[:, None] + self.nodes[None, :]) * (2.0 * np.pi / m)).ravel()
        Eg = b_.matrix(tau)
        EDg = Eg @ b_.D
        Q = Y[:, :-1].reshape(p, K, n)
        w = Y[:, -1]
        X = (Eg @ Q).transpose(2, 0, 1).reshape(n, p * tau.size)
        Vv = (w[:, None, None] * (EDg @ Q)).transpose(2, 0, 1).reshape(n, p * tau.size)
        # only the (c, c) block is used: the system's own when it declares it
        kx, cv = nonlinear_jacobians(hb.system, X, Vv if hb.velocity_dependent
                                     else np.zeros_like(Vv))
        if not hb.velocity_dependent:
            cv = np.zeros_like(cv)
        dK = kx - self.K0[np.ix_(c, c)][:, :, None]
        dC = cv - self.C0[np.ix_(c, c)][:, :, None]
        Delta = -np.concatenate([dK, dC], axis=1)  # (c, 2c, p·s·m)
        return Delta.transpose(2, 0, 1).reshape(p, m, s, nc, 2 * nc)

    def monodromy(self, points: np.ndarray, n_steps: int | None = None) -> np.ndarray:
        """Φ(T) in the eigenbasis of A₀ (similar to the monodromy: the same multipliers),
        shape (p, 2n, 2n), for HB points y = (q, ω)."""
        Y = np.asarray(points, float)
        m = int(n_steps or default_magnus_steps(self.hb.basis.harmonics))
        Delta = self._deltas(Y, m)
        w = Y[:, -1]
        out = np.empty((Y.shape[0], 2 * self.n, 2 * self.n), dtype=complex)
        for i in range(Y.shape[0]):
            out[i] = self._one(Delta[i], 2.0 * np.pi / w[i] / m, m)
        return out

    def real_monodromy(self, points: np.ndarray, n_steps: int | None = None) -> np.ndarray:
        """Φ(T) on the state (x, x'), V·Φ_eig·V⁻¹ (real: its imaginary part is round-off,
        dropped), shape (p, 2n, 2n): the real eigenvalue solve costs a third of the complex
        one in the eigenbasis."""
        return (self.V @ self.monodromy(points, n_steps) @ self.Vinv).real

    def similar_real_monodromy(self, points: np.ndarray,
                               n_steps: int | None = None) -> np.ndarray:
        """A real matrix similar to Φ(T) (the same multipliers), shape (p, 2n, 2n).

        Where the steps are multiplied one by one in the real pair basis (2·2n ≤ m·s·c and
        A₀'s eigenvalues in conjugate pairs, :meth:`_propagated_real`), the product Ψ = P·Φ·P⁻¹
        itself, every point's steps multiplied together (one array operation per step for
        the batch) and no change of basis (V·P⁻¹ is a similarity); otherwise
        :meth:`real_monodromy`.
        """
        Y = np.asarray(points, float)
        m = int(n_steps or default_magnus_steps(self.hb.basis.harmonics))
        N, r = 2 * self.n, self.nodes.size * self.c.size
        if self._pairs is None or not 2 * N <= m * r or len(Y) == 0:
            return self.real_monodromy(Y, n_steps)
        Delta = self._deltas(Y, m)
        w = Y[:, -1]
        parts = [self._pair_basis_factors(*self._stage(Delta[i], 2.0 * np.pi / w[i] / m, m,
                                                       real=True))
                 for i in range(Y.shape[0])]
        a, b, Br, ZS = (np.stack(x) for x in zip(*parts))
        return self._pair_basis_product(a, b, Br, ZS)

    def _stage(self, Delta: np.ndarray, h: float, m: int, real: bool = False):
        """E (N,), B (N, s·c), Z (m, s·c, 2s·c), 𝐒 (2s·c, N) of the steps of one point
        (class docstring). real: Z from the real part of W (a real system's W is real: its
        conjugate eigenvalue pairs contribute conjugate terms; the imaginary part is
        round-off) by a real solve."""
        nc, N, s = self.c.size, 2 * self.n, self.nodes.size
        r, q = s * nc, 2 * s * nc  # rank of the step term, size of the stage system
        bw, aw, ec, E = self._weights(h)
        Lt, St = self.Lt, self.St
        B = h * (bw[:, :, None] * Lt[None]).transpose(1, 0, 2).reshape(N, r)  # (N, s·c)
        S = (ec[:, None, :] * St[None]).reshape(q, N)  # (2sc, N)
        W = ((St[None, None] * aw[:, :, None, :]) @ Lt)  # (s, s, 2c, c): [i, j]
        Wm = W.transpose(0, 2, 1, 3).reshape(q, r)
        if real:
            Wm = Wm.real
        D = np.zeros((m, r, q), dtype=float if real else complex)
        for j in range(s):
            D[:, j * nc:(j + 1) * nc, j * 2 * nc:(j + 1) * 2 * nc] = Delta[:, j]
        # Z_k = 𝔻_k(I − hW𝔻_k)⁻¹ = (I − h𝔻_kW)⁻¹𝔻_k (push-through: an s·c system)
        Z = np.linalg.solve(np.eye(r)[None] - h * (D @ Wm[None]), D)
        return E, B, Z, S

    def _one(self, Delta: np.ndarray, h: float, m: int,
             by_steps: bool | None = None) -> np.ndarray:
        nc, N, s = self.c.size, 2 * self.n, self.nodes.size
        r, q = s * nc, 2 * s * nc  # rank of the step term, size of the stage system
        E, B, Z, S = self._stage(Delta, h, m)
        if by_steps is None:
            by_steps = 2 * N <= m * r  # the steps themselves are cheaper (_propagated)
        if by_steps:
            if self._pairs is not None:
                return self._propagated_real(E, B, Z, S)
            return self._propagated(E, B, Z, S)
        El = E[None, :] ** np.arange(m + 1)[:, None]  # (m+1, N)
        SE = S[None] * El[:, None, :]  # 𝐒E^l, (m+1, 2sc, N)
        Kl = SE[:m] @ B  # 𝐒E^l B, (m, 2sc, sc)
        # [K_{m−1}, …, K_0] in Fortran order: its trailing column blocks stay BLAS-contiguous
        Kcat = np.asfortranarray(Kl[::-1].transpose(1, 0, 2).reshape(q, m * r))
        Xs = np.empty((m * r, N), dtype=complex)
        for k in range(m):
            Psi = SE[k] if k == 0 else SE[k] + Kcat[:, (m - k) * r:] @ Xs[:k * r]
            Xs[k * r:(k + 1) * r] = Z[k] @ Psi
        EB = (El[m - 1::-1][:, :, None] * B[None]).transpose(1, 0, 2).reshape(N, m * r)
        Phi = EB @ Xs
        Phi[np.diag_indices(N)] += El[m]
        return Phi

    def _pair_basis_factors(self, E, B, Z, S):
        """The step map P_k = E + B·Z_k·𝐒 in the real pair basis u = P·z (u = 2 Re z, −2 Im z
        on a conjugate pair, u = z on a real eigenvalue): the rotation blocks of E as
        u ↦ a·u + b·u[perm], P·B real (N, s·c) and the real Z_k·𝐒·P⁻¹ (m, s·c, N)."""
        jp, jq = self._pairs
        N = E.size
        a = E.real.copy()
        b = np.zeros(N)
        b[jp], b[jq] = E[jp].imag, -E[jp].imag
        Br = B.real.copy()
        Br[jp], Br[jq] = 2.0 * B[jp].real, -2.0 * B[jp].imag
        Sr = S.real.copy()
        Sr[:, jq] = S[:, jp].imag
        return a, b, Br, np.ascontiguousarray(Z.real) @ Sr

    def _pair_basis_product(self, a, b, Br, ZS):
        """Ψ = P_{m−1}···P₀ in the real pair basis for a stack of points: a, b (p, N),
        Br (p, N, s·c), ZS (p, m, s·c, N); r·N² a step and point, in place."""
        jp, jq = self._pairs
        N = a.shape[-1]
        perm = np.arange(N)
        perm[jp], perm[jq] = jq, jp
        Psi = Br @ ZS[:, 0]
        Psi[:, np.arange(N), np.arange(N)] += a
        Psi[:, np.arange(N), perm] += b
        a, b = a[:, :, None], b[:, :, None]
        rot = np.empty_like(Psi)
        for k in range(1, ZS.shape[1]):
            low = ZS[:, k] @ Psi
            np.multiply(b, Psi[:, perm], out=rot)
            Psi *= a
            Psi += rot
            Psi += Br @ low
        return Psi

    def _propagated_real(self, E, B, Z, S):
        """_propagated in the real pair basis u = P·z of the eigen-coordinates
        (:meth:`_pair_basis_factors`): E becomes 2 × 2 rotation blocks [[Re e, Im e],
        [−Im e, Re e]], P·B and 𝐒·P⁻¹ real, Z real (a real system's stage matrices: its
        imaginary part is round-off), so every product is real (a quarter of the complex
        flops); Φ = P⁻¹·Ψ·P at the end."""
        jp, jq = self._pairs
        a, b, Br, ZS = self._pair_basis_factors(E, B, Z, S)
        Psi = self._pair_basis_product(a[None], b[None], Br[None], ZS[None])[0]
        # back to the eigen-coordinates: z = P⁻¹u, P⁻¹ = ½[[1, −i], [1, i]] on a pair
        Phi = Psi.astype(complex)
        rows = Phi.copy()
        rows[jp] = 0.5 * (Phi[jp] - 1j * Phi[jq])
        rows[jq] = 0.5 * (Phi[jp] + 1j * Phi[jq])
        out = rows.copy()  # ·P on the columns: P = [[1, 1], [i, −i]] on a pair
        out[:, jp] = rows[:, jp] + 1j * rows[:, jq]
        out[:, jq] = rows[:, jp] - 1j * rows[:, jq]
        return out

    @staticmethod
    def _propagated(E, B, Z, S):
        """Φ = P_{m−1}···P₀ by the steps themselves, Φ_{k+1} = E·Φ_k + B·(Z_k𝐒)·Φ_k, the
        (r, N) factors Z_k𝐒 formed first (m·q·r·N): the same step maps as the convolution of
        _one at m·2r·N² against its m²·q·r·N/2 + m·r·N² (the convolution, then EB·Xs), so
        cheaper for N ≤ m·r/2."""
        ZS = Z @ S  # Z_k·𝐒 of every step, (m, sc, N)
        Phi = B @ ZS[0]
        Phi[np.diag_indices(E.size)] += E
        for k in range(1, Z.shape[0]):
            Phi = E[:, None] * Phi + B @ (ZS[k] @ Phi)
        return Phi


def floquet_multipliers_condensed(hb: HarmonicBalance, points: np.ndarray,
                                  n_steps: int | None = None,
                                  condensed: CondensedMonodromy | None = None) -> np.ndarray:
    """Floquet multipliers by the condensed monodromy (:class:`CondensedMonodromy`).

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system (declaring ``nonlinear_dofs``).
    points : numpy.ndarray
        (p, m+1) points y = (q, ω): coefficients [m] then ω [rad/s].
    n_steps : int, optional
        Steps of the period (None: the method's default).
    condensed : CondensedMonodromy, optional
        A precomputed operator for hb (built when None).

    Returns
    -------
    numpy.ndarray
        (p, 2n) complex multipliers ρ [-].
    """
    n = hb.n_dof
    Y = np.asarray(points, float)
    if len(Y) == 0:
        return np.zeros((0, 2 * n), complex)
    cm = condensed or CondensedMonodromy(hb)
    with np.errstate(over="ignore", invalid="ignore"):
        return monodromy_eigenvalues(cm.similar_real_monodromy(Y, n_steps))
