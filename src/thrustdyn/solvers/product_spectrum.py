"""Eigenvalues of a product of step matrices without forming the product.

A monodromy Φ = F_m ··· F_2·F_1 of a strongly unstable (or strongly damped) orbit has
multipliers spread over hundreds of orders of magnitude. Formed explicitly, Φ has entries of
the size of the largest multiplier ρ₁, and the eigenvalues of the formed matrix carry an
absolute error ≈ ε·‖Φ‖ ≈ ε·|ρ₁|: every multiplier smaller than that is round-off (and beyond
1e308 the product overflows). Each step F_k is well conditioned, though, and its determinant is
known exactly (det exp(Ω) = exp(tr Ω) for a Magnus step, 1 for a saltation matrix).

This module computes the spectrum from the factors, as the periodic Schur decomposition does
(Bojanczyk, Golub & Van Dooren, Proc. SPIE 1770, 1992; for Floquet multipliers Lust,
Int. J. Bifurc. Chaos 11, 2001): orthogonal (subspace) iteration on the product, one QR
factorisation per factor,

    F_k·Q_{k−1} = Q_k·R_k  (k = 1 … m),   so   Φ·Q_0 = Q_m·R_m···R_1,

repeated with Q_0 ← Q_m (a sweep) until Q_0ᵀ·Q_m is block diagonal (the leading columns span
the dominant invariant subspaces). Then Q_0ᵀ·Φ·Q_0 = (Q_0ᵀQ_m)·R is block upper triangular and
its diagonal blocks give the multipliers: a 1 × 1 block ρ_i = z_ii·∏_k (R_k)_ii, a larger one
(a complex pair, or moduli the sweeps have not separated yet) the eigenvalues of
Z_cc·∏_k (R_k)_cc, the product of the factors' diagonal blocks (formed with scaling: its
moduli are close). The diagonal of an upper triangular product is the product of the
diagonals: no sum, no cancellation, so ln|ρ_i| is a sum of logarithms with a relative error of
a few ε per factor, whatever the spread. A split between moduli converges at |ρ_{i+1}/ρ_i| per
sweep; the estimates are final once the splits between moduli more than CLUSTER_SPREAD apart
hold (typically after the second sweep), or once they stop moving.

Before the sweeps, consecutive factors are multiplied in groups of 2^L while the bound
∏cond₂(F_k) over every group stays below ``COLLAPSE_CONDITION`` (cond₂(AB) ≤ cond₂(A)cond₂(B)):
a group's explicit product then perturbs its smallest singular direction by at most
≈ ε·COLLAPSE_CONDITION relative, and the iteration runs over fewer factors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

COLLAPSE_CONDITION = 1e3
"""Bound on ∏cond₂(F_k) over a group of steps multiplied explicitly before the sweeps: the
group's product keeps a relative accuracy ≈ ε·1e3 in every singular direction."""

SPLIT_TOL = 1e-12
"""A split between leading columns i and i+1 holds (the leading i columns span an invariant
subspace) where max |(Q_0ᵀQ_m)[i:, :i]| is below this (round-off once converged; the moduli
of a split not yet below it stay one cluster, whose eigenvalues are still exact)."""

SWEEP_RTOL = 1e-12
"""The sweeps stop when no ln|ρ| and no ρ/|ρ| moves by more than this between two sweeps."""

CLUSTER_SPREAD = 1e3
"""The estimates are final once every cluster's moduli lie within this factor of each other
(its block product, formed, then keeps ≈ ε·1e3 relative on the smallest): each split holds to
SPLIT_TOL, which bounds the relative error of the 1 × 1 estimates."""

MAX_SWEEPS = 60
"""Sweeps at most (a spread spectrum needs 2-3; moduli too close to split stay one cluster,
whose estimates stop moving as soon as its boundaries hold)."""


@dataclass(frozen=True)
class ProductSpectrum:
    """Eigenvalues of products of factors (:func:`product_spectrum`).

    Attributes
    ----------
    log_modulus : numpy.ndarray
        (..., N) ln|ρ| [-], finite beyond the float range of ρ itself; −inf for a zero.
    phase : numpy.ndarray
        (..., N) ρ/|ρ| [-] (complex of modulus 1).
    log_abs_determinant : numpy.ndarray
        (...) Σ_k ln|det F_k| [-], from the factors' LU (or given exactly by the caller).
    converged : numpy.ndarray
        (...) bool: every cluster settled (CLUSTER_SPREAD), or the estimates moved by at most
        SWEEP_RTOL over the last sweep.
    sweeps : int
        Sweeps made.
    """

    log_modulus: np.ndarray
    phase: np.ndarray
    log_abs_determinant: np.ndarray
    converged: np.ndarray
    sweeps: int

    @property
    def multipliers(self) -> np.ndarray:
        """(..., N) ρ [-]: inf in modulus where ln|ρ| > ln(float max)."""
        with np.errstate(over="ignore", invalid="ignore"):
            mod = np.exp(self.log_modulus)
            out = np.where(np.isinf(mod), np.inf + 0j, mod * self.phase)
        return out.astype(complex)


def _condition_numbers(F: np.ndarray) -> np.ndarray:
    """cond₂ of each matrix of a stack (σ_max/σ_min; inf for a singular one); for 2 × 2 in
    closed form, σ_max/σ_min = (f + √(f² − 4d²))/(2|d|), f = ‖A‖_F², d = det A."""
    with np.errstate(divide="ignore", invalid="ignore"):
        if F.shape[-1] == 2:  # the entries' sums written out (a reduction over two
            # axes of length 2 costs several times the products)
            a, b, c, e = F[..., 0, 0], F[..., 0, 1], F[..., 1, 0], F[..., 1, 1]
            f = a * a + b * b + c * c + e * e
            d = np.abs(a * e - b * c)
            return (f + np.sqrt(np.maximum(f * f - 4.0 * d * d, 0.0))) / (2.0 * d)
        s = np.linalg.svd(F, compute_uv=False)
        return s[..., 0] / s[..., -1]


def collapse_steps(F: np.ndarray, bound: float = COLLAPSE_CONDITION) -> np.ndarray:
    """Consecutive factors multiplied in groups of 2^L, L the largest for which every group's
    ∏cond₂(F_k) ≤ bound (module docstring).

    Parameters
    ----------
    F : numpy.ndarray
        (..., m, N, N) factors, F[..., 0, :, :] applied first.
    bound : float
        The bound on ∏cond₂ of a group.

    Returns
    -------
    numpy.ndarray
        (..., ⌈m/2^L⌉, N, N) the groups' products, in the same order (a last group padded
        with identities).
    """
    m, N = F.shape[-3], F.shape[-1]
    if m < 2:
        return F
    logc = np.log(_condition_numbers(F))  # (..., m)
    sums = logc.reshape(-1, m)  # Σ ln cond over the groups of g (the last one partial)
    limit = np.log(bound)
    g = 1
    while 2 * g <= m:
        if sums.shape[1] % 2:  # the partial last group, padded with a zero sum
            sums = np.concatenate([sums, np.zeros((sums.shape[0], 1))], axis=1)
        sums = sums[:, 0::2] + sums[:, 1::2]  # groups of 2g from pairs of groups of g
        if not sums.max() <= limit:
            break
        g *= 2
    if g == 1:
        return F
    pad = (-m) % g
    if pad:
        eye = np.broadcast_to(np.eye(N), F.shape[:-3] + (pad, N, N))
        F = np.concatenate([F, eye], axis=-3)
    G = F.reshape(F.shape[:-3] + (-1, g, N, N))
    if N == 2:  # on the four entries' own contiguous arrays: the sums of _product, bit for
        # bit, without its strided (…, 2, 2) views and assignments at every level
        e = [np.ascontiguousarray(G[..., i, j]) for i, j in ((0, 0), (0, 1), (1, 0), (1, 1))]
        while e[0].shape[-1] > 1:  # pairwise: later @ earlier
            a00, a01, a10, a11 = (x[..., 1::2] for x in e)
            b00, b01, b10, b11 = (x[..., 0::2] for x in e)
            e = [a00 * b00 + a01 * b10, a00 * b01 + a01 * b11,
                 a10 * b00 + a11 * b10, a10 * b01 + a11 * b11]
        out = np.empty(G.shape[:-3] + (2, 2))
        out[..., 0, 0], out[..., 0, 1], out[..., 1, 0], out[..., 1, 1] = (x[..., 0] for x in e)
        return out
    while G.shape[-3] > 1:  # pairwise: later @ earlier
        G = _product(G[..., 1::2, :, :], G[..., 0::2, :, :])
    return G[..., 0, :, :]


def _product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b of stacks of square matrices; 2 × 2 ones entry by entry (numpy's matmul costs a
    call per 2 × 2 matrix; the same sums of two products)."""
    if a.shape[-1] != 2:
        return a @ b
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    for i in range(2):
        for j in range(2):
            out[..., i, j] = a[..., i, 0] * b[..., 0, j] + a[..., i, 1] * b[..., 1, j]
    return out


def _sweep_2x2(F, Q):
    """One sweep over (P, r, 2, 2) factors by Givens rotations (the N = 2 case of the QR
    loop of :func:`product_spectrum`, written out: same numbers to round-off)."""
    P, r = F.shape[:2]
    q11, q12, q21, q22 = Q[:, 0, 0].copy(), Q[:, 0, 1].copy(), Q[:, 1, 0].copy(), Q[:, 1, 1].copy()
    logdiag = np.zeros((P, 2))
    B = np.broadcast_to(np.eye(2), (P, 2, 2)).copy()
    b11, b12, b22 = B[:, 0, 0], B[:, 0, 1], B[:, 1, 1]
    scale = np.zeros(P)
    f11, f12, f21, f22 = (np.ascontiguousarray(F[:, :, i, j]) for i, j in
                          ((0, 0), (0, 1), (1, 0), (1, 1)))
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(r):
            a = f11[:, k] * q11 + f12[:, k] * q21
            b = f11[:, k] * q12 + f12[:, k] * q22
            c = f21[:, k] * q11 + f22[:, k] * q21
            d = f21[:, k] * q12 + f22[:, k] * q22
            r11 = np.hypot(a, c)
            zero = r11 == 0
            cs = np.where(zero, 1.0, a / np.where(zero, 1.0, r11))
            sn = np.where(zero, 0.0, c / np.where(zero, 1.0, r11))
            r12 = cs * b + sn * d
            r22 = cs * d - sn * b
            sg = np.where(r22 < 0, -1.0, 1.0)
            r22 = r22 * sg
            q11, q21, q12, q22 = cs, sn, -sn * sg, cs * sg
            logdiag[:, 0] += np.log(r11)
            logdiag[:, 1] += np.log(r22)
            b11, b12, b22 = r11 * b11, r11 * b12 + r12 * b22, r22 * b22
            big = np.maximum(np.maximum(np.abs(b11), np.abs(b12)), np.abs(b22))
            big = np.where(big > 0, big, 1.0)
            b11, b12, b22 = b11 / big, b12 / big, b22 / big
            scale += np.log(big)
    Q = np.stack([np.stack([q11, q12], -1), np.stack([q21, q22], -1)], -2)
    blocks = np.zeros((P, 1, 2, 2))
    blocks[:, 0, 0, 0], blocks[:, 0, 0, 1], blocks[:, 0, 1, 1] = b11, b12, b22
    return Q, logdiag, blocks, scale[:, None]


def _scaled_product(B: np.ndarray) -> tuple[np.ndarray, float]:
    """B[r−1]···B[0] of a stack (r, s, s) as (P/σ, ln σ), by pairwise products each divided by
    its largest entry (no overflow)."""
    logs = np.zeros(B.shape[0])
    while B.shape[0] > 1:
        if B.shape[0] % 2:
            B = np.concatenate([B, np.eye(B.shape[-1])[None]])
            logs = np.append(logs, 0.0)
        B = B[1::2] @ B[0::2]
        logs = logs[1::2] + logs[0::2]
        big = np.abs(B).max(axis=(-2, -1))
        big = np.where(big > 0, big, 1.0)
        B = B / big[:, None, None]
        logs = logs + np.log(big)
    return B[0], float(logs[0])


def _block_estimates(Z, logdiag, cluster_product):
    """ln|ρ|, ρ/|ρ| from one sweep's Z = Q_0ᵀQ_m, the log-diagonal of ∏R_k and
    cluster_product(points, i, j) = the scaled (∏R_k)[i:j, i:j] of those points (their
    matrices (k, j−i, j−i), ln of their scales (k,)).

    The leading columns split where Z's lower left block below them is ≤ SPLIT_TOL; between
    two splits (a cluster of moduli not separated) the eigenvalues are those of
    Z[c, c]·(∏R_k)[c, c]; a cluster of one is z_ii·∏(R_k)_ii. Settled: every cluster's
    moduli within CLUSTER_SPREAD of each other. The points of one split pattern are done
    together (one eigenvalue call per cluster).
    """
    P, N = logdiag.shape
    logmod = np.empty((P, N))
    phase = np.empty((P, N), complex)
    settled = np.ones(P, bool)
    absZ = np.abs(Z)
    # split after column i (1 ≤ i < N) where the block below and left of it is small
    split = np.stack([absZ[:, i:, :i].max(axis=(1, 2)) <= SPLIT_TOL for i in range(1, N)],
                     axis=1) if N > 1 else np.zeros((P, 0), bool)
    if P and (split == split[:1]).all():  # one pattern (most often): no sort of the rows
        patterns, which = split[:1], np.zeros(P, int)
    else:
        patterns, which = np.unique(split, axis=0, return_inverse=True)
    for k, pattern in enumerate(patterns):
        pts = np.flatnonzero(which.ravel() == k)
        splits = [0] + [i + 1 for i in np.flatnonzero(pattern)] + [N]
        for i, j in zip(splits[:-1], splits[1:]):
            if j == i + 1:
                z = Z[pts, i, i]
                with np.errstate(divide="ignore"):
                    logmod[pts, i] = logdiag[pts, i] + np.log(np.abs(z))
                phase[pts, i] = np.where(z != 0, np.sign(z), 1.0)
                continue
            B, log_scale = cluster_product(pts, i, j)
            C = Z[pts, i:j, i:j] @ B
            finite = np.isfinite(C).all(axis=(-2, -1)) & np.isfinite(log_scale)
            if finite.all():
                lam = np.linalg.eigvals(C)
            else:  # a product beyond the float range: every multiplier inf (unstable), as
                # solvers.stability.monodromy_eigenvalues gives for an overflowing Φ(T)
                lam = np.full(C.shape[:-1], np.inf + 0j)
                if finite.any():
                    lam[finite] = np.linalg.eigvals(C[finite])
            with np.errstate(divide="ignore"):  # a fixed order: modulus (to 1e-9), then Im, Re
                key = -np.round(np.log(np.abs(lam)), 9)
            lam = np.take_along_axis(lam, np.lexsort((-lam.real, -lam.imag, key), axis=-1),
                                     axis=-1)
            with np.errstate(divide="ignore"):
                logmod[pts, i:j] = log_scale[:, None] + np.log(np.abs(lam))
            with np.errstate(invalid="ignore"):
                unit = lam / np.where(lam != 0, np.abs(lam), 1)
            phase[pts, i:j] = np.where((lam != 0) & np.isfinite(unit), unit, 1)
            with np.errstate(invalid="ignore"):  # inf − inf: an overflowed cluster, unsettled
                spread = np.ptp(logmod[pts, i:j], axis=1)
            settled[pts] &= spread <= np.log(CLUSTER_SPREAD)
    return logmod, phase, settled


def product_spectrum(F: np.ndarray, log_abs_determinant: np.ndarray | None = None,
                     collapse: bool = True) -> ProductSpectrum:
    """Eigenvalues of F_m ··· F_1 by orthogonal iteration on the factors (module docstring).

    Parameters
    ----------
    F : numpy.ndarray
        (..., m, N, N) factors, F[..., 0, :, :] applied first.
    log_abs_determinant : numpy.ndarray, optional
        (...) Σ ln|det F_k| known exactly (e.g. Σ tr Ω_k of Magnus steps); default from the
        factors' LU (numpy.linalg.slogdet).
    collapse : bool
        Multiply well-conditioned runs of factors first (:func:`collapse_steps`).

    Returns
    -------
    ProductSpectrum
        Multipliers in the order of the Schur form (non-increasing modulus but for round-off;
        within a cluster by modulus, then imaginary part).
    """
    F = np.asarray(F, float)
    lead = F.shape[:-3]
    m, N = F.shape[-3], F.shape[-1]
    if log_abs_determinant is None:
        log_abs_determinant = np.linalg.slogdet(F)[1].sum(axis=-1)
    Fp = F.reshape((-1, m, N, N))
    P = Fp.shape[0]
    if collapse:
        Fp = collapse_steps(Fp)
    r = Fp.shape[1]
    Q = np.broadcast_to(np.eye(N), (P, N, N)).copy()
    prev = None
    converged = np.zeros(P, bool)
    sweeps = 0
    logmod = np.zeros((P, N))
    phase = np.ones((P, N), complex)
    for sweeps in range(1, MAX_SWEEPS + 1):
        Q0 = Q
        if N == 2:
            Q, logdiag, blocks, scale = _sweep_2x2(Fp, Q)

            def cluster_product(pts, i, j, blocks=blocks, scale=scale):
                return blocks[pts, 0], scale[pts, 0]
        else:
            logdiag = np.zeros((P, N))
            Rs = np.empty((P, r, N, N))
            for k in range(r):
                Q, R = np.linalg.qr(Fp[:, k] @ Q)
                s = np.where(np.diagonal(R, axis1=-2, axis2=-1) < 0, -1.0, 1.0)
                Q = Q * s[:, None, :]
                Rs[:, k] = R * s[:, :, None]
                with np.errstate(divide="ignore"):
                    logdiag += np.log(np.abs(np.diagonal(Rs[:, k], axis1=-2, axis2=-1)))

            def cluster_product(pts, i, j, Rs=Rs):
                parts = [_scaled_product(Rs[p, :, i:j, i:j]) for p in pts]
                return np.stack([b for b, _ in parts]), np.array([g for _, g in parts])
        Z = np.swapaxes(Q0, -2, -1) @ Q
        logmod, phase, settled = _block_estimates(Z, logdiag, cluster_product)
        if settled.all():
            converged = settled
            break
        if prev is not None:
            with np.errstate(invalid="ignore"):
                dl = np.abs(logmod - prev[0])
                dl = np.where(logmod == prev[0], 0.0, dl)  # equal infinities
            dp = np.abs(phase - prev[1])
            converged = settled | (np.all(dl <= SWEEP_RTOL * np.maximum(1.0, np.abs(logmod)),
                                          axis=1) & np.all(dp <= SWEEP_RTOL, axis=1))
            if converged.all():
                break
        prev = (logmod, phase)
    return ProductSpectrum(log_modulus=logmod.reshape(lead + (N,)),
                           phase=phase.reshape(lead + (N,)),
                           log_abs_determinant=np.asarray(log_abs_determinant, float),
                           converged=converged.reshape(lead), sweeps=int(sweeps))


EIGENVECTOR_SHIFT = 1e-10
"""Relative shift of the multiplier in :func:`product_eigenvector`'s inverse iteration: the
cyclic system is solved at ρ·(1 + shift) (+ shift where ρ = 0), near singular but never
exactly, so its factorisation has no zero pivot; the other directions shrink by ≈ shift over
their multipliers' distance per iteration."""

EIGENVECTOR_ITERATIONS = 3
"""Inverse iterations of :func:`product_eigenvector` (one is enough at the shift above unless
two multipliers lie within ≈ 1e-5 of each other relative)."""


def product_eigenvector(F: np.ndarray, multiplier: complex, collapse: bool = True) -> np.ndarray:
    """The eigenvector of F_m ··· F_1 for an eigenvalue ρ, from the factors, without forming
    the product.

    The eigenvector x₀ of Φ = F_m···F_1 (Φ·x₀ = ρ·x₀) and its images x_k = F_k·x_{k−1} are the
    null vector of the cyclic (lifted) system

        F_k·x_{k−1} − x_k = 0   (k = 1 … m−1),    F_m·x_{m−1} − ρ·x₀ = 0,

    whose blocks are the well-conditioned factors themselves: its solution is accurate to a few
    ε per factor whatever the spread of the spectrum (the formed Φ's eigenvector of a
    multiplier far below |ρ_max| carries an error ≈ ε·|ρ_max| over the gap). This is the
    periodic eigenvector problem of the periodic Schur form (Bojanczyk, Golub & Van Dooren
    1992; Lust 2001, the lifted formulation): the null vector is found by inverse iteration
    on the sparse cyclic matrix at ρ shifted by ``EIGENVECTOR_SHIFT``.

    Parameters
    ----------
    F : numpy.ndarray
        (m, N, N) factors, F[0] applied first.
    multiplier : complex
        ρ, an eigenvalue of the product (e.g. from :func:`product_spectrum`) [-].
    collapse : bool
        Multiply well-conditioned runs of factors first (:func:`collapse_steps`).

    Returns
    -------
    numpy.ndarray
        (N,) x₀ of unit 2-norm (complex when ρ or the factors are; for a real ρ, real), its
        largest entry positive real.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.linalg import splu

    F = np.asarray(F)
    if F.ndim != 3 or F.shape[-1] != F.shape[-2]:
        raise ValueError(f"factors must be (m, N, N), got {F.shape}")
    if collapse:
        F = collapse_steps(F[None])[0]
    m, N = F.shape[0], F.shape[-1]
    rho = complex(multiplier)
    real = rho.imag == 0.0 and np.isrealobj(F)
    dtype = float if real else complex
    shifted = rho * (1.0 + EIGENVECTOR_SHIFT) if rho != 0 else EIGENVECTOR_SHIFT
    if real:
        shifted = shifted.real
    # block row k: F_k at block column k, −I (−ρ̂·I on the last row) at column k+1 (mod m)
    ii, jj = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    rows = [(k * N + ii).ravel() for k in range(m)]
    cols = [(k * N + jj).ravel() for k in range(m)]
    vals = [F[k].ravel().astype(dtype) for k in range(m)]
    diag = np.arange(N)
    for k in range(m):
        rows.append(k * N + diag)
        cols.append(((k + 1) % m) * N + diag)
        vals.append(np.full(N, -(shifted if k == m - 1 else 1.0), dtype=dtype))
    A = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                   shape=(m * N, m * N)).tocsc()
    lu = splu(A)
    z = np.linspace(1.0, 2.0, m * N).astype(dtype)  # a start with a part along any vector
    for _ in range(EIGENVECTOR_ITERATIONS):
        z = lu.solve(z)
        z = z / np.linalg.norm(z)
    x = z[:N]
    x = x / np.linalg.norm(x)
    i = int(np.argmax(np.abs(x)))
    x = x * (np.conj(x[i]) / abs(x[i]))
    return x.real if real else x
