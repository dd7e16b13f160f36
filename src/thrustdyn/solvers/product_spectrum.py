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
its diagonal blocks give the multipliers: a 1 × 1 block ρ_i = z_ii·∏_k (R_k)_ii, a 2 × 2 block
(a complex pair, or two real multipliers of equal modulus) the eigenvalues of
Z_bb·∏_k (R_k)_bb, the product of the factors' 2 × 2 diagonal blocks. The diagonal of an upper
triangular product is the product of the diagonals: no sum, no cancellation, so ln|ρ_i| is a
sum of logarithms with a relative error of a few ε per factor, whatever the spread. The
convergence rate per sweep is |ρ_{i+1}/ρ_i|: a widely spread spectrum converges in 2-3 sweeps.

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

SPLIT_TOL = 1e-8
"""A split between leading columns i and i+1 holds (the leading i columns span an invariant
subspace) where max |(Q_0ᵀQ_m)[i:, :i]| is below this."""

SWEEP_RTOL = 1e-12
"""The sweeps stop when no ln|ρ| and no ρ/|ρ| moves by more than this between two sweeps."""

MAX_SWEEPS = 60
"""Sweeps at most (a spread spectrum needs 2-3; two moduli within 1 % of each other that are
not a pair sharing a 2 × 2 block need ~ 3000: the estimate is then marked not converged)."""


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
        (...) bool: the sweeps met SWEEP_RTOL with every block of size 1 or 2.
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
    """cond₂ of each matrix of a stack (σ_max/σ_min; inf for a singular one)."""
    s = np.linalg.svd(F, compute_uv=False)
    with np.errstate(divide="ignore"):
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
    logc = logc.reshape(-1, m)
    limit = np.log(bound)
    g = 1
    while 2 * g <= m:
        trial = 2 * g
        pad = (-m) % trial
        lc = np.concatenate([logc, np.zeros((logc.shape[0], pad))], axis=1)
        worst = lc.reshape(lc.shape[0], -1, trial).sum(axis=2).max()
        if not worst <= limit:
            break
        g = trial
    if g == 1:
        return F
    pad = (-m) % g
    if pad:
        eye = np.broadcast_to(np.eye(N), F.shape[:-3] + (pad, N, N))
        F = np.concatenate([F, eye], axis=-3)
    G = F.reshape(F.shape[:-3] + (-1, g, N, N))
    while G.shape[-3] > 1:  # pairwise: later @ earlier
        G = G[..., 1::2, :, :] @ G[..., 0::2, :, :]
    return G[..., 0, :, :]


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


def _block_estimates(Z, logdiag, blocks, block_scale):
    """ln|ρ|, ρ/|ρ| and whether every block is of size ≤ 2, from one sweep's Z = Q_0ᵀQ_m, the
    log-diagonal of ∏R_k and the scaled adjacent 2 × 2 diagonal blocks of ∏R_k."""
    P, N = logdiag.shape
    logmod = np.empty((P, N))
    phase = np.empty((P, N), complex)
    ok = np.ones(P, bool)
    absZ = np.abs(Z)
    for p in range(P):
        i = 0
        while i < N:
            split1 = i + 1 >= N or absZ[p, i + 1:, : i + 1].max() <= SPLIT_TOL
            if split1:
                z = Z[p, i, i]
                with np.errstate(divide="ignore"):
                    logmod[p, i] = logdiag[p, i] + np.log(abs(z))
                phase[p, i] = np.sign(z) if z != 0 else 1.0
                i += 1
                continue
            split2 = i + 2 >= N or absZ[p, i + 2:, : i + 2].max() <= SPLIT_TOL
            if not split2:
                ok[p] = False
            lam = np.linalg.eigvals(Z[p, i:i + 2, i:i + 2] @ blocks[p, i])
            lam = lam[np.lexsort((-lam.real, -lam.imag))]  # a fixed order from sweep to sweep
            with np.errstate(divide="ignore"):
                logmod[p, i:i + 2] = block_scale[p, i] + np.log(np.abs(lam))
            phase[p, i:i + 2] = np.where(lam != 0, lam / np.where(lam != 0, np.abs(lam), 1), 1)
            i += 2
    return logmod, phase, ok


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
        Multipliers in the order of the Schur form (non-increasing modulus but for round-off
        and within 2 × 2 blocks).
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
    nb = max(N - 1, 1)
    logmod = np.zeros((P, N))
    phase = np.ones((P, N), complex)
    ok = np.ones(P, bool)
    for sweeps in range(1, MAX_SWEEPS + 1):
        Q0 = Q
        logdiag = np.zeros((P, N))
        blocks = np.broadcast_to(np.eye(2), (P, nb, 2, 2)).copy()
        scale = np.zeros((P, nb))
        if N == 2:
            Q, logdiag, blocks, scale = _sweep_2x2(Fp, Q)
        for k in range(r if N != 2 else 0):
            Q, R = np.linalg.qr(Fp[:, k] @ Q)
            d = np.diagonal(R, axis1=-2, axis2=-1)
            s = np.where(d < 0, -1.0, 1.0)
            Q = Q * s[:, None, :]
            R = R * s[:, :, None]
            with np.errstate(divide="ignore"):
                logdiag += np.log(np.abs(np.diagonal(R, axis1=-2, axis2=-1)))
            if N > 1:
                idx = np.arange(nb)
                Rb = np.stack([np.stack([R[:, idx, idx], R[:, idx, idx + 1]], -1),
                               np.stack([R[:, idx + 1, idx], R[:, idx + 1, idx + 1]], -1)], -2)
                blocks = Rb @ blocks
                big = np.abs(blocks).max(axis=(-2, -1))
                big = np.where(big > 0, big, 1.0)
                blocks /= big[..., None, None]
                scale += np.log(big)
        Z = np.swapaxes(Q0, -2, -1) @ Q
        if N == 1:
            logmod, phase = logdiag + np.log(np.abs(Z[:, :, 0])), np.sign(Z[:, :, 0]) + 0j
            ok = np.ones(P, bool)
        else:
            logmod, phase, ok = _block_estimates(Z, logdiag, blocks, scale)
        if prev is not None:
            with np.errstate(invalid="ignore"):
                dl = np.abs(logmod - prev[0])
                dl = np.where(logmod == prev[0], 0.0, dl)  # equal infinities
            dp = np.abs(phase - prev[1])
            converged = ok & np.all(dl <= SWEEP_RTOL * np.maximum(1.0, np.abs(logmod)), axis=1) \
                & np.all(dp <= SWEEP_RTOL, axis=1)
            if converged.all():
                break
        prev = (logmod, phase)
    return ProductSpectrum(log_modulus=logmod.reshape(lead + (N,)),
                           phase=phase.reshape(lead + (N,)),
                           log_abs_determinant=np.asarray(log_abs_determinant, float),
                           converged=converged.reshape(lead), sweeps=int(sweeps))
