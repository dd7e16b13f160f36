"""Banded direct factorisations of the 5-point pad operators (LAPACK, no fill-in search), and
for an upwind operator without reverse circumferential flow its column-numbered band
(O(n·n_r)) and its column sweep (O(n)).

A 5-point operator on an (n_r, n_θ) grid numbered with the shorter direction fastest is a band
matrix of half-bandwidth u = min(n_r, n_θ): LAPACK's banded Cholesky (dpbtrf, symmetric
positive definite: the Reynolds operator) or banded LU with partial pivoting (dgbtrf: the
upwind energy operator) factor it in O(n·u²) operations with a fixed storage and no symbolic
analysis, where a general sparse LU repeats its ordering and symbolic factorisation at every
call. The solutions are those of the same linear systems (to round-off). The LAPACK routines
are called directly (scipy.linalg's cholesky_banded and cho_solve_banded call the same dpbtrf
and dpbtrs after checks and batch handling that cost more than the factorisation on a pad grid).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg.blas import dtbsv
from scipy.linalg.lapack import dgbtrf, dgbtrs, dgttrf, dgttrs, dpbtrf, dpbtrs

from thrustdyn.errors import ConvergenceError

def one_blas_thread() -> int:
    """Run the loaded BLAS libraries (scipy's and numpy's OpenBLAS) on one thread.

    The banded factorisations here are small (half-bandwidth of a few tens): a threaded
    dpbtrf synchronises its threads at every block, which costs far more than it gains, and on
    a loaded machine (or with one worker process per core) the waiting threads multiply the
    time of a pad solve several times over. thrustdyn parallelises over processes instead
    (``bearing.parallel``). An explicit ``OPENBLAS_NUM_THREADS`` (or ``OMP_NUM_THREADS``) in
    the environment is left as it is. Done through threadpoolctl, for every BLAS it knows.

    Returns
    -------
    int
        Number of BLAS libraries set to one thread (0 when the environment chose).
    """
    import os

    from threadpoolctl import threadpool_info, threadpool_limits

    if "OPENBLAS_NUM_THREADS" in os.environ or "OMP_NUM_THREADS" in os.environ:
        return 0
    threadpool_limits(limits=1, user_api="blas")
    return sum(1 for lib in threadpool_info() if lib.get("user_api") == "blas")


one_blas_thread()


def _numbering(shape):
    """(transpose, u): number the nodes with the shorter grid direction fastest."""
    n_r, n_t = shape
    return (n_r < n_t), min(n_r, n_t)


def _to_band_order(rhs, shape, transpose):
    """Right-hand sides in the grid's C order (n,) or (n, k) renumbered to the band order
    (a copy when the numbering is radial-fastest, the array itself otherwise)."""
    if not transpose:
        return rhs
    n_r, n_t = shape
    if rhs.ndim == 1:
        return rhs.reshape(n_r, n_t).T.ravel()
    return rhs.reshape(n_r, n_t, -1).transpose(1, 0, 2).reshape(rhs.shape)


def _from_band_order(x, shape, transpose):
    """Inverse of :func:`_to_band_order`: band-order solutions back to the grid's C order."""
    if not transpose:
        return x
    n_r, n_t = shape
    if x.ndim == 1:
        return x.reshape(n_t, n_r).T.ravel()
    return x.reshape(n_t, n_r, -1).transpose(1, 0, 2).reshape(x.shape)


def _to_band(a, transpose):
    return (a.T if transpose else a).ravel()


def _band_view(row, shape, transpose):
    """A band row (length n) seen as a grid (n_r, n_θ) in the band numbering: element (i, j)
    of the returned view is the band entry of node (i, j)."""
    n_r, n_t = shape
    return row.reshape(n_t, n_r).T if transpose else row.reshape(n_r, n_t)


def _couplings(shape, radial, theta, transpose):
    """Upper couplings of each node with its +1 and +u neighbours in the band numbering.

    radial (n_r − 1, n_θ): entry between (i, j) and (i + 1, j); theta (n_r, n_θ − 1): between
    (i, j) and (i, j + 1). Returns (near, far), each of length n, at the column of the later
    node (LAPACK band layout)."""
    n = shape[0] * shape[1]
    near, far = np.zeros(n), np.zeros(n)
    _add_couplings(near, far, shape, radial, theta, transpose)
    return near, far


def _add_couplings(near_row, far_row, shape, radial, theta, transpose):
    """Add the couplings of :func:`_couplings` into two band rows in place (no temporaries)."""
    near = _band_view(near_row, shape, transpose)
    far = _band_view(far_row, shape, transpose)
    r_dst, t_dst = (near, far) if transpose else (far, near)
    r_dst[1:, :] += radial  # at the later node (i + 1, j)
    t_dst[:, 1:] += theta  # at the later node (i, j + 1)


class BandedCholesky:
    """Cholesky factor of a symmetric positive definite 5-point operator in band form.

    Parameters
    ----------
    diag : numpy.ndarray
        Diagonal, grid shape (n_r, n_θ).
    radial, theta : numpy.ndarray
        Off-diagonal entries between radial neighbours (n_r − 1, n_θ) and circumferential
        neighbours (n_r, n_θ − 1) (symmetric).

    Notes
    -----
    ``solve`` takes right-hand sides in the grid's C order (length n_r·n_θ, or (n, k)), like
    ``scipy.sparse.linalg.SuperLU.solve``.
    """

    def __init__(self, diag, radial, theta):
        self.shape = diag.shape
        self._t, u = _numbering(self.shape)
        n = diag.size
        ab = np.zeros((u + 1, n))
        _band_view(ab[u], self.shape, self._t)[...] = diag
        _add_couplings(ab[u - 1], ab[0], self.shape, radial, theta, self._t)
        self._c, info = dpbtrf(ab, lower=0, overwrite_ab=1)
        if info != 0:
            raise ConvergenceError("banded Cholesky", float("nan"), 0.0, 1,
                                   f"operator not positive definite (dpbtrf info {info})")

    def solve(self, rhs):
        """x with A x = rhs (rhs of length n or (n, k), grid C order)."""
        rhs = np.asarray(rhs, dtype=float)
        x, info = dpbtrs(self._c, _to_band_order(rhs, self.shape, self._t), lower=0)
        if info != 0:
            raise ConvergenceError("banded Cholesky solve", float("nan"), 0.0, 1, f"info {info}")
        return _from_band_order(x, self.shape, self._t)


class BandedLU:
    """LU factor (partial pivoting) of a general 5-point operator in band form.

    Parameters
    ----------
    diag : numpy.ndarray
        Diagonal, grid shape (n_r, n_θ).
    radial_up, radial_down : numpy.ndarray
        Entries A[(i,j),(i+1,j)] and A[(i+1,j),(i,j)], (n_r − 1, n_θ).
    theta_up, theta_down : numpy.ndarray
        Entries A[(i,j),(i,j+1)] and A[(i,j+1),(i,j)], (n_r, n_θ − 1).
    """

    def __init__(self, diag, radial_up, radial_down, theta_up, theta_down):
        self.shape = diag.shape
        self._t, u = _numbering(self.shape)
        n = diag.size
        kl = ku = u
        ab = np.zeros((2 * kl + ku + 1, n))
        # LAPACK: A[i, j] at ab[kl + ku + i - j, j]
        ab[kl + ku] = _to_band(diag, self._t)
        near_up, far_up = _couplings(self.shape, radial_up, theta_up, self._t)
        ab[kl + ku - 1] = near_up  # A[k, k+1] at column k+1
        ab[kl] += far_up  # A[k, k+u] at column k+u
        near_dn, far_dn = _couplings(self.shape, radial_down, theta_down, self._t)
        # A[k+1, k] sits at column k: shift the later-node layout one column back
        ab[kl + ku + 1, :-1] = near_dn[1:]
        ab[kl + ku + u, :-u] += far_dn[u:]
        lub, piv, info = dgbtrf(ab, kl, ku, overwrite_ab=True)
        if info != 0:
            raise ConvergenceError("banded LU", float("nan"), 0.0, 1,
                                   f"singular operator (dgbtrf info {info})")
        self._lub, self._piv, self._kl, self._ku = lub, piv, kl, ku

    def solve(self, rhs):
        """x with A x = rhs (rhs of length n or (n, k), grid C order)."""
        rhs = np.asarray(rhs, dtype=float)
        x, info = dgbtrs(self._lub, self._kl, self._ku, _to_band_order(rhs, self.shape, self._t),
                         self._piv)
        if info != 0:
            raise ConvergenceError("banded LU solve", float("nan"), 0.0, 1, f"info {info}")
        return _from_band_order(x, self.shape, self._t)


class ColumnBandLU:
    """Direct solve of a 5-point operator whose circumferential couplings all point downstream.

    When no node takes anything from the next column (A[(i,j),(i,j+1)] = 0, an upwind energy
    operator without reverse circumferential flow) the operator numbered column by column
    (k = j·n_r + i) is a band matrix with kl = n_r sub-diagonals and a single super-diagonal
    (the radial coupling). LAPACK's banded LU with partial pivoting (dgbtrf) then updates one
    column per elimination step while no row is swapped: O(n·n_r) operations, against
    O(n·u²) for the band LU of the same matrix numbered the shorter way (:class:`BandedLU`),
    whose solution it gives to round-off.

    Parameters
    ----------
    diag : numpy.ndarray
        Diagonal, grid shape (n_r, n_θ).
    radial_up, radial_down : numpy.ndarray
        Entries A[(i,j),(i+1,j)] and A[(i+1,j),(i,j)], (n_r − 1, n_θ).
    theta_down : numpy.ndarray
        Entries A[(i,j+1),(i,j)], (n_r, n_θ − 1) (the entries A[(i,j),(i,j+1)] are zero).

    Notes
    -----
    On an upwind energy operator (the diagonal holds the node's whole inflow, its column the
    outflows: equal where the film conserves mass) the pivots stay on the diagonal; a swap
    elsewhere widens the factor's upper band as LAPACK provides for, at a higher cost only.
    """

    def __init__(self, diag, radial_up, radial_down, theta_down):
        self.shape = n_r, n_t = diag.shape
        kl, ku = n_r, 1
        # column-by-column numbering; LAPACK: A[p, q] at ab[kl + ku + p − q, q] (Fortran order,
        # factored in place); in Fortran order a band row seen as (n_r, n_θ) is that numbering
        ab = np.zeros((2 * kl + ku + 1, n_r, n_t), order="F")
        ab[kl + ku] = diag
        # A[(i,j),(i+1,j)]: column (i+1, j); A[(i+1,j),(i,j)] and A[(i,j+1),(i,j)]: column (i, j)
        ab[kl + ku - 1, 1:, :] = radial_up
        ab[kl + ku + 1, :-1, :] = radial_down
        ab[kl + ku + n_r, :, :-1] = theta_down
        ab = ab.reshape(2 * kl + ku + 1, diag.size, order="F")
        lub, piv, info = dgbtrf(ab, kl, ku, overwrite_ab=True)
        if info != 0:
            raise ConvergenceError("downstream band LU", float("nan"), 0.0, 1,
                                   f"singular operator (dgbtrf info {info})")
        self._lub, self._piv, self._kl, self._ku = lub, piv, kl, ku
        self._triangles = None
        if np.array_equal(piv, np.arange(piv.size)):
            # no row swapped: U keeps the single super-diagonal, and a solve is two band
            # triangular sweeps (BLAS dtbsv) over kl and 1 diagonals instead of kl and kl + ku
            self._triangles = (np.asfortranarray(lub[kl + ku:]),
                               np.asfortranarray(lub[kl + ku - 1:kl + ku + 1]))

    def solve(self, rhs):
        """x with A x = rhs (rhs of length n or (n, k), grid C order)."""
        rhs = np.asarray(rhs, dtype=float)
        b = _to_band_order(rhs, self.shape, True)
        if self._triangles is not None and b.ndim == 1:
            lower, upper = self._triangles
            y = dtbsv(self._kl, lower, b, lower=1, diag=1, overwrite_x=b is not rhs)
            return _from_band_order(dtbsv(1, upper, y, overwrite_x=1), self.shape, True)
        x, info = dgbtrs(self._lub, self._kl, self._ku, b, self._piv)
        if info != 0:
            raise ConvergenceError("downstream band LU solve", float("nan"), 0.0, 1, f"info {info}")
        return _from_band_order(x, self.shape, True)


COLUMN_SWEEP_MIN_BAND = 71
"""Radial node count n_r from which :class:`DownstreamColumnsLU` is cheaper than
:class:`ColumnBandLU` for an upwind energy operator without reverse circumferential flow.
Measured as one energy solve uses them (a factor and 7 solves, the deferred correction's
count), CPU on this project's machine, load ~3, OpenBLAS on one thread: ColumnBandLU 0.19,
0.50, 1.2, 2.0, 2.6-2.9, 4.1-4.8 ms at 21 × 31, 29 × 43, 41 × 61, 51 × 76, 61 × 91, 71 × 106
against 0.84, 1.28, 1.9, 2.7, 3.3, 4.0 ms for the column sweep (its per-column calls cost
~5 µs each whatever n_r; the band's two triangular sweeps, dtbsv, are O(n·n_r) in one call).
Both are direct solves of the same matrix (solutions equal to round-off)."""


class DownstreamColumnsLU:
    """Direct solve of a 5-point operator whose circumferential couplings all point downstream.

    When no node takes anything from the next column (A[(i,j),(i,j+1)] = 0, an upwind energy
    operator without reverse circumferential flow) the operator is block lower bidiagonal over
    the columns j, each diagonal block tridiagonal in r::

        A_jj x_j = b_j − A_j,j−1 x_{j−1},   A_j,j−1 = diag(A[(i,j),(i,j−1)]),

    so each column's block is factored once (LAPACK dgttrf, partial pivoting) and a solve is a
    forward sweep over the columns (dgttrs): O(n) operations, against O(n·u²) for the band LU
    of the same matrix (:class:`BandedLU`), whose solution it gives to round-off.

    Parameters
    ----------
    diag : numpy.ndarray
        Diagonal, grid shape (n_r, n_θ).
    radial_up, radial_down : numpy.ndarray
        Entries A[(i,j),(i+1,j)] and A[(i+1,j),(i,j)], (n_r − 1, n_θ).
    theta_down : numpy.ndarray
        Entries A[(i,j+1),(i,j)], (n_r, n_θ − 1) (the entries A[(i,j),(i,j+1)] are zero).
    """

    def __init__(self, diag, radial_up, radial_down, theta_down):
        self.shape = diag.shape
        self._theta_down = np.ascontiguousarray(np.asarray(theta_down, dtype=float).T)
        self._blocks = []
        for j in range(self.shape[1]):
            *factor, info = dgttrf(radial_down[:, j], diag[:, j], radial_up[:, j])
            if info != 0:
                raise ConvergenceError("column LU", float("nan"), 0.0, 1,
                                       f"singular column block {j} (dgttrf info {info})")
            self._blocks.append(factor)

    def solve(self, rhs):
        """x with A x = rhs (rhs of length n or (n, k), grid C order)."""
        rhs = np.asarray(rhs, dtype=float)
        n_r, n_t = self.shape
        b = rhs.reshape(n_r, n_t, -1).transpose(1, 0, 2)  # (n_θ, n_r, k): column j = b[j]
        x = np.empty_like(b)
        for j, (dl, d, du, du2, ipiv) in enumerate(self._blocks):
            col = b[j] if j == 0 else b[j] - self._theta_down[j - 1][:, None] * x[j - 1]
            x[j], info = dgttrs(dl, d, du, du2, ipiv, col)
            if info != 0:
                raise ConvergenceError("column LU solve", float("nan"), 0.0, 1, f"info {info}")
        return x.transpose(1, 0, 2).reshape(rhs.shape)
