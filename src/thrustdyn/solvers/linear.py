"""Linear modes of M·q'' + C·q' + K·q = 0: the one modal engine, and the exact receptance.

Every model's modes come from here (the axial chain and one-mass model, the coupled rotor, the
pad-stability model, the lateral rotor and its Campbell diagram): the model builds its matrices
(M, C, K, or a state matrix with a speed-dependent gyroscopic term) and labels the modes this
engine returns (kind, energy shares, probe participation). This module is the only place that
calls an eigensolver for modes (:func:`modes_of_state_matrix`; :func:`undamped_modes` for the
undamped ones).

State space z = (q, q'):  A = [[0, I], [−M⁻¹K, −M⁻¹C]],  eigenvalues λ (2n of them); or, for
masses spanning many decades (light pads on a heavy collar), the generalised pencil
[[0, I], [−K, −C]]·z = λ·[[I, 0], [0, M]]·z without M⁻¹ (:func:`state_pencil`).

Convention (every modal output of thrustdyn):

- An oscillating mode is a complex pair λ = −ζω_n ± iω_d, reported once (Im λ > 0) with
  ``natural_frequency_Hz`` f_n = |λ|/2π, ``damped_frequency_Hz`` f_d = Im λ/2π and
  ``damping_ratio`` ζ = −Re λ/|λ| (so f_d = f_n·√(1 − ζ²)). Modes are sorted by f_d (a band of
  frequencies selects on f_d, the frequency at which the mode rings), ties by f_n, then by Re λ,
  the members of a degenerate cluster (:func:`eigenvalue_clusters`) kept adjacent.
- Labels are of a degenerate cluster, not of the basis the solver picks inside it: a labelling
  callback evaluates its quadratic forms (energies, squared readings) with
  :func:`cluster_averaged`, the mean over a weight-orthonormal basis of the cluster's
  eigenspace (tr(Π·A)/r), and reports ratios of those means.
- A non-oscillating root is a real eigenvalue (|Im λ| ≤ 1e-6·max(|λ|, 1), REAL_ROOT_RTOL): it
  is never a mode of a band; it is reported separately by its decay rate −λ [1/s]
  (``non_oscillating``; a negative decay rate is a divergence).
- The axial chain's ``LinearModes`` (the one-mass model's figure of merit) additionally
  pairs its real roots into overdamped modes, as the physics of one DOF needs: a pair of real
  roots λ1, λ2 (paired by the similarity of their shapes, most similar first) is the
  overdamped continuation of a complex pair, with ω_n = √(λ1·λ2), ζ = −(λ1 + λ2)/(2ω_n) ≥ 1,
  ω_d = 0 and the shape of the slower root; for one DOF this is the textbook ω_n = √(k/m),
  ζ = c/(2√(km)) on both sides of ζ = 1, so the damping ratio is continuous through critical
  damping. These pairs are flagged ``overdamped`` and have f_d = 0; every real root is also
  in ``non_oscillating_decay_rate_1_s``.
- The undamped modes solve K_s·φ = ω²·M·φ with K_s = (K + Kᵀ)/2.

Selections (the least damped mode, the mode a test or a study picks by a share) go through
:func:`select_mode`: candidates within a tolerance of the best key are ties, decided by a
physical tie-breaker, never by the round-off of the eigensolver.

Reference: D. J. Inman, *Engineering Vibration*, 4th ed., 2014, §1.3 (one DOF) and §4.6
(state-space form of damped systems).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from thrustdyn.errors import InputError
from thrustdyn.solvers.system import MechanicalSystem
from thrustdyn.solvers.system import dof_names as declared_dof_names
from thrustdyn.solvers.system import first_order_dofs
from thrustdyn.units import rad_s_to_hz


REAL_ROOT_RTOL = 1e-6
"""A root λ is non-oscillating (real) when |Im λ| ≤ REAL_ROOT_RTOL·max(|λ|, 1 rad/s).

A repeated real root (two pads, or the collar's two tilts, relaxing alike) is split by the
eigensolver's round-off into a pair up to √ε·|λ| ≈ 1.5e-8·|λ| off the real axis; 1e-6 keeps it
real. A root inside the band would need more than 10⁵ decay times per period (ζ > 1 − 5e-13):
critically damped, not an oscillation."""
TIE_RTOL = 1e-9
"""Keys of a selection within TIE_RTOL·max(|best key|, 1) of the best one are ties."""
CLUSTER_RTOL = 1e-8
"""Eigenvalues within CLUSTER_RTOL·max(|λ_i|, |λ_j|) of each other form one cluster (linked
pairwise): a degenerate eigenvalue (identical pads, the x/y pair of an isotropic rotor) whose
eigenvectors the solver picks at round-off inside the cluster's eigenspace. The eigensolver
separates a semisimple cluster by ~1e-14 relative; distinct modes this close are treated as one
cluster (their labels averaged). A real root is compared by its real part."""
CLUSTER_RANK_RTOL = 1e-6
"""A cluster's eigenspace keeps the directions of singular value above CLUSTER_RANK_RTOL times
the largest one of its (weight-scaled) shapes: a defective cluster's nearly parallel
eigenvectors span one direction, not a round-off one."""


def select_mode(key, tie_break, *, largest: bool = False, rtol: float = TIE_RTOL) -> int:
    """Index of the mode with the best key, ties (at round-off) decided by a second key.

    The candidates are every mode whose key lies within rtol·max(|best|, 1) of the best one;
    among them the first index whose ``tie_break`` lies within rtol·max(|smallest|, 1) of the
    smallest one wins (the tie-breaker's ties are equivalent modes, e.g. the members of a
    degenerate cluster, which the engine orders deterministically and labels alike).

    Parameters
    ----------
    key : array_like, shape (n_modes,)
        The selection key (e.g. ζ, or an energy share).
    tie_break : array_like, shape (n_modes,)
        Smaller wins among ties; a physical quantity (e.g. |λ|, or the distance to an expected
        root).
    largest : bool, optional
        Select the largest key instead of the smallest.
    rtol : float, optional
        Tie tolerance (relative, floored at an absolute rtol).

    Returns
    -------
    int

    Raises
    ------
    InputError
        With no mode to choose from.
    """
    k = np.asarray(key, dtype=float).ravel()
    t = np.asarray(tie_break, dtype=float).ravel()
    if k.size == 0:
        raise InputError("modes", 0, "no mode to choose from")
    if t.shape != k.shape:
        raise InputError("tie_break", t.shape, f"needs one value per mode ({k.size})")
    signed = -k if largest else k
    best = float(np.min(signed))
    candidates = np.flatnonzero(signed <= best + rtol * max(abs(best), 1.0))
    smallest = float(np.min(t[candidates]))
    return int(candidates[np.flatnonzero(
        t[candidates] <= smallest + rtol * max(abs(smallest), 1.0))[0]])


def eigenvalue_clusters(eigenvalues, rtol: float = CLUSTER_RTOL) -> np.ndarray:
    """Cluster number of each eigenvalue: equal within rtol·max(|λ_i|, |λ_j|) (CLUSTER_RTOL),
    linked pairwise (single linkage).

    Parameters
    ----------
    eigenvalues : array_like, shape (n,), complex
        λ [rad/s]; for real roots the real parts.
    rtol : float, optional
        Relative tolerance.

    Returns
    -------
    ndarray of int, shape (n,)
        Cluster numbers 0, 1, ... in the order of each cluster's first member.
    """
    lam = np.asarray(eigenvalues).ravel()
    scale = np.maximum.outer(np.abs(lam), np.abs(lam))
    close = np.abs(lam[:, None] - lam[None, :]) <= rtol * scale
    cluster = np.full(lam.size, -1, dtype=int)
    count = 0
    for i in range(lam.size):
        if cluster[i] >= 0:
            continue
        members = np.zeros(lam.size, dtype=bool)
        members[i] = True
        while True:
            grown = members | close[members].any(axis=0)
            if np.array_equal(grown, members):
                break
            members = grown
        cluster[members] = count
        count += 1
    return cluster


def _weighted_basis(shapes: np.ndarray, weight) -> np.ndarray:
    """A weight-orthonormal basis (Q^H·W·Q = I) of the span of ``shapes`` (columns), by the SVD
    of W^½-scaled shapes (directions above CLUSTER_RANK_RTOL of the largest)."""
    w = np.asarray(weight)
    if w.ndim == 1:
        root = np.sqrt(w)
        scaled = root[:, None] * shapes
    else:
        factor = np.linalg.cholesky(w)                  # W = L·Lᵀ, ‖q‖_W = ‖Lᵀq‖
        scaled = factor.T @ shapes
    left, sv, _ = np.linalg.svd(scaled, full_matrices=False)
    left = left[:, sv > CLUSTER_RANK_RTOL * sv[0]]
    if w.ndim == 1:
        return left / root[:, None]
    return scipy.linalg.solve_triangular(factor.T, left, lower=False)


def cluster_averaged(eigenvalues, shapes, quadratic, weight, rtol: float = CLUSTER_RTOL) -> dict:
    """Quadratic quantities of the modes, averaged over each eigenvalue cluster's eigenspace:
    invariant under the solver's choice of basis inside a degenerate cluster.

    For a cluster (:func:`eigenvalue_clusters`) of eigenspace S with a W-orthonormal basis
    q_1..q_r (W the weight, e.g. the mass matrix), each member reports
    (1/r)·Σ_k q_kᴴ·A·q_k = tr(Π_S·A)/r for every quadratic form A of ``quadratic``: the same
    for any basis of S. A ratio of two such averages (an energy share) is the cluster's share;
    a mode alone in its cluster reports its own quadratic forms, on its shape as given.

    Parameters
    ----------
    eigenvalues : array_like, shape (n_modes,), complex
        λ of the modes [rad/s] (of real roots: their real parts decide).
    shapes : ndarray, shape (n_dof, n_modes), complex
        Their shapes.
    quadratic : callable
        ``quadratic(shapes) -> dict of ndarray, shape (..., n_columns)``: per column of any
        (n_dof, n_columns) array, quantities quadratic in the column (|x·q|², qᴴ·A·q, ...).
    weight : array_like, shape (n_dof,) or (n_dof, n_dof)
        W, diagonal or Hermitian positive definite: the inner product of the eigenspace basis.
    rtol : float, optional
        Cluster tolerance (CLUSTER_RTOL).

    Returns
    -------
    dict of ndarray, shape (..., n_modes)
        The keys of ``quadratic``, averaged per cluster.
    """
    lam = np.asarray(eigenvalues).ravel()
    u = np.asarray(shapes)
    if lam.size == 0:
        return {k: np.asarray(v) for k, v in quadratic(u).items()}
    real = np.abs(lam.imag) <= REAL_ROOT_RTOL * np.maximum(np.abs(lam), 1.0)
    clusters = eigenvalue_clusters(np.where(real, lam.real, lam), rtol)
    # the members of each cluster in turn (clusters numbered 0, 1, ... in the order of their
    # first members, each member list ascending)
    order = np.argsort(clusters, kind="stable")
    counts = np.bincount(clusters)
    if np.all(counts == 1):  # every mode alone: its own quadratic forms, on its shape
        # in C order, as the concatenation below gives them (the quadratic forms' sums
        # follow the memory layout: the same layout, the same bits)
        values = quadratic(np.ascontiguousarray(u[:, order]))
        return {key: _scattered(np.asarray(v), order) for key, v in values.items()}
    columns, spans = [], []
    single, single_at = [], []  # modes alone in their cluster, their columns
    start = 0
    for members in np.split(order, np.cumsum(counts)[:-1]):
        if members.size == 1:
            columns.append(u[:, members])
            single.append(members[0])
            single_at.append(start)
            start += 1
            continue
        basis = _weighted_basis(u[:, members], weight)
        columns.append(basis)
        spans.append((members, start, start + basis.shape[1]))
        start += basis.shape[1]
    values = quadratic(np.concatenate(columns, axis=1))
    single, single_at = np.array(single, dtype=int), np.array(single_at, dtype=int)
    out = {}
    for key, v in values.items():
        v = np.asarray(v)
        avg = np.empty(v.shape[:-1] + (lam.size,), dtype=v.dtype)
        avg[..., single] = v[..., single_at]  # a mean of one value is that value
        for members, lo, hi in spans:
            avg[..., members] = v[..., lo:hi].mean(axis=-1, keepdims=True)
        out[key] = avg
    return out


def _scattered(v: np.ndarray, order: np.ndarray) -> np.ndarray:
    """v (..., n) of the columns ``order`` put back at those modes: out[..., order] = v."""
    out = np.empty(v.shape[:-1] + (order.size,), dtype=v.dtype)
    out[..., order] = v
    return out


def least_damped_index(damping_ratio, natural_frequency_Hz) -> int:
    """The mode that loses stability first: the smallest ζ; among ties the lowest f_n.

    At equal ζ the lower mode decays slowest (growth rate −ζ·ω_n closest to 0), so it is the
    least damped one in time as well. The one choice of the least damped mode in thrustdyn.

    Parameters
    ----------
    damping_ratio : array_like, shape (n_modes,)
        ζ [-].
    natural_frequency_Hz : array_like, shape (n_modes,)
        f_n [Hz].

    Returns
    -------
    int
    """
    return select_mode(damping_ratio, natural_frequency_Hz)


@dataclass(frozen=True)
class ModalDecomposition:
    """Eigen-solution of a linear system: oscillating modes and non-oscillating roots.

    Conventions: module docstring. Shapes are the displacement parts of the eigenvectors, as
    the eigensolver scales them (the models normalise them as they need).

    Attributes
    ----------
    eigenvalues : ndarray, shape (n_modes,), complex
        λ of the oscillating modes [rad/s], Im λ > 0, sorted by Im λ, then |λ|, then Re λ, the
        members of a cluster of equal eigenvalues adjacent (:func:`eigenvalue_clusters`).
    shapes : ndarray, shape (n_dof, n_modes), complex
        Their mode shapes.
    decay_rate_1_s : ndarray, shape (n_real,)
        −λ of every real root [1/s] (< 0: a divergence), sorted ascending.
    decay_shapes : ndarray, shape (n_dof, n_real)
        Their shapes (real up to the solver's phase).
    all_eigenvalues : ndarray, shape (≤ 2·n_state,), complex
        Every finite eigenvalue as the solver returned it.
    all_shapes : ndarray, shape (n_dof, 2·n_state), complex
        Their shapes.
    labels, decay_labels : dict of str to ndarray
        What the model's labelling callback said of each mode and of each real root (kind,
        energy shares, probe participation, ...); empty without a callback.
    """

    eigenvalues: np.ndarray
    shapes: np.ndarray
    decay_rate_1_s: np.ndarray
    decay_shapes: np.ndarray
    all_eigenvalues: np.ndarray
    all_shapes: np.ndarray
    labels: dict = field(default_factory=dict)
    decay_labels: dict = field(default_factory=dict)

    @property
    def n_modes(self) -> int:
        """Number of oscillating modes."""
        return int(self.eigenvalues.size)

    @property
    def natural_frequency_Hz(self) -> np.ndarray:
        """f_n = |λ|/2π [Hz]."""
        return rad_s_to_hz(np.abs(self.eigenvalues))

    @property
    def damped_frequency_Hz(self) -> np.ndarray:
        """f_d = Im λ/2π [Hz]."""
        return rad_s_to_hz(self.eigenvalues.imag)

    @property
    def damping_ratio(self) -> np.ndarray:
        """ζ = −Re λ/|λ| [-]."""
        return -self.eigenvalues.real / np.abs(self.eigenvalues)

    @property
    def growth_rate_1_s(self) -> np.ndarray:
        """σ = Re λ [1/s]."""
        return self.eigenvalues.real

    @property
    def least_damped(self) -> int:
        """Index of the least damped oscillating mode (:func:`least_damped_index`)."""
        return least_damped_index(self.damping_ratio, self.natural_frequency_Hz)

    @property
    def stable(self) -> bool:
        """True when every root decays (Re λ < 0 and every decay rate > 0)."""
        return bool(np.all(self.eigenvalues.real < 0) and np.all(self.decay_rate_1_s > 0))


def state_matrix(mass, stiffness, damping) -> np.ndarray:
    """A = [[0, I], [−M⁻¹K, −M⁻¹C]] of M·q'' + C·q' + K·q = 0 (M by an LU factorisation).

    Parameters
    ----------
    mass, stiffness, damping : array_like, shape (n, n)
        M [kg], K [N/m], C [N·s/m] (or their generalised units), M invertible.

    Returns
    -------
    ndarray, shape (2n, 2n)
    """
    m, k, c = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (mass, stiffness, damping))
    n = m.shape[0]
    if m.shape != (n, n) or k.shape != (n, n) or c.shape != (n, n):
        raise InputError("mass/stiffness/damping", (m.shape, k.shape, c.shape),
                         f"must all be ({n}, {n})")
    lu = scipy.linalg.lu_factor(m)
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -scipy.linalg.lu_solve(lu, k)
    a[n:, n:] = -scipy.linalg.lu_solve(lu, c)
    return a


def first_order_state_matrix(mass, stiffness, damping, first_order) -> np.ndarray:
    """A of z' = A·z, z = (q, q'_I), for M·q'' + C·q' + K·q = 0 with first-order DOFs R.

    The DOFs R have no inertia (M zero on their rows and columns) and first-order equations
    C_RR·q'_R + K_R·q + C_RI·q'_I = 0, C_RR diagonal positive and C_IR = 0 (solvers.system
    ``first_order_dofs``); I are the others. With G = M + C_RR on R's diagonal, the rates of
    every DOF's row are r = −G⁻¹(K·q + C_{:,I}·q'_I): q'_R for R, q''_I for I
    (solvers.system.FirstOrderForm).

    Parameters
    ----------
    mass, stiffness, damping : array_like, shape (n, n)
        M, K, C.
    first_order : array_like of int
        R, the first-order DOFs.

    Returns
    -------
    ndarray, shape (2n − r, 2n − r)
        On z = (q (n), q'_I (n − r)).

    Raises
    ------
    InputError
        If M does not vanish on R, if C_RR is not diagonal positive or C_IR is not zero.
    """
    m, k, c = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (mass, stiffness, damping))
    n = m.shape[0]
    first = np.unique(np.asarray(first_order, int).ravel())
    inertial = np.setdiff1d(np.arange(n), first)
    t = np.diag(c)[first]
    if np.any(m[first]) or np.any(m[:, first]):
        raise InputError("mass", "first-order rows", "M must vanish on the first-order DOFs")
    c_rr = c[np.ix_(first, first)]
    if not (np.all(t > 0) and np.array_equal(c_rr, np.diag(t))) or np.any(c[np.ix_(inertial, first)]):
        raise InputError("damping", "first-order block", "C_RR must be diagonal positive and "
                         "C_IR zero (no inertial row depends on a first-order rate)")
    g = m.copy()
    g[first, first] = t
    lower = -np.linalg.solve(g, np.hstack([k, c[:, inertial]]))
    ni = inertial.size
    a = np.zeros((n + ni, n + ni))
    a[inertial, n + np.arange(ni)] = 1.0
    rows = np.empty(n, int)
    rows[first] = first
    rows[inertial] = n + np.arange(ni)
    a[rows] = lower
    return a


def undamped_modes(stiffness, mass) -> tuple[np.ndarray, np.ndarray]:
    """Undamped modes K·φ = ω²·M·φ of a symmetric K (scipy.linalg.eigh), ω² ascending.

    The chain's undamped modes (on K_s = (K + Kᵀ)/2) and the fixed-interface modes of a
    Craig–Bampton reduction (models.coupled.reduced).

    Parameters
    ----------
    stiffness : array_like, shape (n, n)
        K [N/m], symmetric (the solver reads its lower triangle).
    mass : array_like, shape (n, n)
        M [kg], symmetric positive definite.

    Returns
    -------
    omega2 : ndarray, shape (n,)
        ω² [rad²/s²], ascending (negative for an unstable K_s).
    shapes : ndarray, shape (n, n)
        M-orthonormal shapes (columns).
    """
    return scipy.linalg.eigh(np.atleast_2d(np.asarray(stiffness, dtype=float)),
                             np.atleast_2d(np.asarray(mass, dtype=float)))


def state_pencil(mass, stiffness, damping) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the generalised state-space problem A·z = λ·B·z, z = (q, q'):

        A = [[0, I], [−K, −C]],   B = [[I, 0], [0, M]].

    The same eigenvalues as :func:`state_matrix` without forming M⁻¹K: accurate for roots
    far apart in scale (light pads on stiff films next to a heavy collar).

    Parameters
    ----------
    mass, stiffness, damping : array_like, shape (n, n)
        M, K, C.

    Returns
    -------
    (ndarray, ndarray), each shape (2n, 2n)
    """
    m, k, c = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (mass, stiffness, damping))
    n = m.shape[0]
    if m.shape != (n, n) or k.shape != (n, n) or c.shape != (n, n):
        raise InputError("mass/stiffness/damping", (m.shape, k.shape, c.shape),
                         f"must all be ({n}, {n})")
    z, i = np.zeros((n, n)), np.eye(n)
    return np.block([[z, i], [-k, -c]]), np.block([[i, z], [z, m]])


def modes_of_state_matrix(a, n_dof: int, basis=None, label=None, b=None) -> ModalDecomposition:
    """Modes of z' = A·z, z = (q, q'): the one eigen computation of modes in thrustdyn.

    Parameters
    ----------
    a : array_like, shape (2m, 2m)
        State matrix (:func:`state_matrix`), on the reduced coordinates y when ``basis``.
    n_dof : int
        m, the number of coordinates (the displacement part of z is its first m entries).
    basis : array_like, shape (n_full, m), optional
        Reduction q = R·y: the shapes are mapped back to the full coordinates.
    label : callable, optional
        The model's labelling callback ``label(eigenvalues, shapes) -> dict`` of per-mode
        arrays (kind, energy shares, participation), called on the oscillating modes and on
        the real roots (``labels``, ``decay_labels``). Its labels must not depend on the
        basis the solver picks inside a degenerate cluster (:func:`cluster_averaged`); the
        members of a cluster are adjacent in the sorted order.
    b : array_like, shape (2m, 2m), optional
        Right-hand matrix of the generalised problem A·z = λ·B·z (:func:`state_pencil`).

    Returns
    -------
    ModalDecomposition
    """
    if b is None:
        lam, vec = scipy.linalg.eig(np.asarray(a, dtype=float))
    else:
        lam, vec = scipy.linalg.eig(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
        finite = np.isfinite(lam)  # an infinite root of a (numerically) singular M
        lam, vec = lam[finite], vec[:, finite]
    shapes = vec[:n_dof]
    if basis is not None:
        shapes = np.asarray(basis) @ shapes
    mag = np.abs(lam)
    real = np.abs(lam.imag) <= REAL_ROOT_RTOL * np.maximum(mag, 1.0)
    osc = np.flatnonzero(~real & (lam.imag > 0))
    osc = osc[np.lexsort((lam[osc].real, mag[osc], lam[osc].imag))]
    osc = osc[np.argsort(eigenvalue_clusters(lam[osc]), kind="stable")]
    roots = np.flatnonzero(real)
    roots = roots[np.argsort(-lam[roots].real, kind="stable")]
    roots = roots[np.argsort(eigenvalue_clusters(lam[roots].real), kind="stable")]
    labels = {} if label is None else dict(label(lam[osc], shapes[:, osc]))
    decay_labels = {} if label is None else dict(label(lam[roots], shapes[:, roots]))
    return ModalDecomposition(
        eigenvalues=lam[osc], shapes=shapes[:, osc],
        decay_rate_1_s=-lam[roots].real, decay_shapes=shapes[:, roots],
        all_eigenvalues=lam, all_shapes=shapes, labels=labels, decay_labels=decay_labels)


GENERALISED_CHOICES = (False, True, "unless diagonal mass")
"""The values of ``modal_decomposition(..., generalised=...)``."""


STANDARD_FORM_SPREAD = 1e3
"""The largest spread max(s_i)/min(s_i) of the DOFs' own rate scales for which
``generalised="unless diagonal mass"`` takes the standard form (:func:`standard_form_applies`)."""


def standard_form_applies(mass, stiffness, damping) -> bool:
    """The conditioning test of the standard form
    (``modal_decomposition(..., generalised="unless diagonal mass")``).

    True when M is diagonal with finite positive entries m_i and the DOFs' own rate scales
    s_i = max(√|K_ii/m_i|, |C_ii/m_i|) [1/s] are all > 0 and span at most STANDARD_FORM_SPREAD
    (1e3). Then M⁻¹K and M⁻¹C are K's and C's rows divided by the masses (one correctly rounded
    division per entry), the rows of the state matrix are of comparable scale, and the
    standard solver, which balances the matrix by an exact diagonal similarity, is backward
    stable relative to roots of every DOF's own scale; the pencil's QZ (scipy) does not
    balance and loses digits of the roots that couple DOFs of unlike masses (on the rig's
    pad-stability maps, spreads 1.4-10: up to 3e-7 of the least damped root, 3e-6 of any, where
    the standard form agrees with an exact block reduction to 2e-14). When the scales span
    decades (pads of vanishing inertia on a heavy collar, spread 1e6 and more) the standard
    form's backward error, relative to the fastest rows, swamps the slow roots: the pencil is
    taken.

    Parameters
    ----------
    mass, stiffness, damping : array_like, shape (n, n)
        M, K, C.

    Returns
    -------
    bool
    """
    m = np.atleast_2d(np.asarray(mass, dtype=float))
    d = np.diag(m)
    if not (m.shape[0] == m.shape[1] and np.all(np.isfinite(d)) and np.all(d > 0)
            and np.count_nonzero(m) == np.count_nonzero(d)):
        return False
    k = np.abs(np.diag(np.atleast_2d(np.asarray(stiffness, dtype=float))))
    c = np.abs(np.diag(np.atleast_2d(np.asarray(damping, dtype=float))))
    if k.shape != d.shape or c.shape != d.shape:
        return False
    rate = np.maximum(np.sqrt(k / d), c / d)
    if not (np.all(np.isfinite(rate)) and np.all(rate > 0)):
        return False
    return bool(rate.max() <= STANDARD_FORM_SPREAD * rate.min())


def _diagonal_mass_state_matrix(mass, stiffness, damping) -> np.ndarray:
    """:func:`state_matrix` of a positive diagonal M by one division per entry (M⁻¹K, M⁻¹C as
    K's and C's rows over the masses, correctly rounded)."""
    m, k, c = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (mass, stiffness, damping))
    n = m.shape[0]
    if k.shape != (n, n) or c.shape != (n, n):
        raise InputError("mass/stiffness/damping", (m.shape, k.shape, c.shape),
                         f"must all be ({n}, {n})")
    d = np.diag(m)[:, None]
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    np.divide(-k, d, out=a[n:, :n])
    np.divide(-c, d, out=a[n:, n:])
    return a


def modal_decomposition(mass, stiffness, damping, basis=None, label=None,
                        generalised: bool | str = False, first_order=None) -> ModalDecomposition:
    """Modes of M·q'' + C·q' + K·q = 0 (on RᵀMR, RᵀCR, RᵀKR with a reduction basis R).

    By default from the state matrix (:func:`state_matrix`; the solver balances it, which keeps
    the shapes accurate when K and M differ by many decades); ``generalised=True`` solves the
    pencil of :func:`state_pencil` instead, without M⁻¹, for a mass matrix that cannot be
    inverted accurately (a non-diagonal M spanning many decades: its LU mixes 1e14 with 1 and
    the slow roots lose digits). ``generalised="unless diagonal mass"`` takes the state matrix
    when M, K, C (after the reduction) pass :func:`standard_form_applies` (a positive diagonal M
    and the DOFs' rate scales within 1e3 of each other: the balanced standard solve is then
    about half the cost of the pencil's QZ and more accurate), else the pencil.

    Parameters
    ----------
    mass, stiffness, damping : array_like, shape (n, n)
        M, K, C.
    basis : array_like, shape (n, m), optional
        Reduction q = R·y; the shapes are returned on the n full coordinates.
    label : callable, optional
        Labelling callback (:func:`modes_of_state_matrix`).
    generalised : {False, True, "unless diagonal mass"}, optional
        Solve the pencil A·z = λ·B·z (:func:`state_pencil`) instead of the state matrix
        (True), or unless :func:`standard_form_applies` ("unless diagonal mass").
    first_order : array_like of int, optional
        DOFs without inertia whose equations are first order
        (:func:`first_order_state_matrix`; not with ``basis`` or ``generalised``): 2n − r
        eigenvalues.

    Returns
    -------
    ModalDecomposition
    """
    if isinstance(generalised, str) and generalised != GENERALISED_CHOICES[2]:
        raise InputError("generalised", generalised, f"must be one of {list(GENERALISED_CHOICES)}")
    if first_order is not None and len(first_order):
        if basis is not None or generalised:
            raise InputError("first_order", list(first_order), "not with a reduction basis or "
                             "the generalised pencil")
        a = first_order_state_matrix(mass, stiffness, damping, first_order)
        return modes_of_state_matrix(a, np.atleast_2d(np.asarray(mass)).shape[0], None, label)
    if basis is not None:
        r = np.asarray(basis, dtype=float)
        mass, stiffness, damping = (r.T @ np.asarray(x, dtype=float) @ r
                                    for x in (mass, stiffness, damping))
    if isinstance(generalised, str) and standard_form_applies(mass, stiffness, damping):
        a, b = _diagonal_mass_state_matrix(mass, stiffness, damping), None
    elif generalised:
        a, b = state_pencil(mass, stiffness, damping)
    else:
        a, b = state_matrix(mass, stiffness, damping), None
    return modes_of_state_matrix(a, a.shape[0] // 2, basis, label, b)


@dataclass(frozen=True)
class LinearModes:
    """Linear modes sorted by natural frequency; shapes normalised to a unit largest entry.

    Attributes
    ----------
    dof_names : tuple of str
        Name of each DOF (``q0, q1, …`` when not given).
    natural_frequency_Hz : ndarray, shape (n_modes,)
        f_n = ω_n/(2π) [Hz] (module docstring for the overdamped definition).
    damping_ratio : ndarray, shape (n_modes,)
        ζ [-]; ≥ 1 exactly for the overdamped modes.
    damped_frequency_Hz : ndarray, shape (n_modes,)
        Im λ/(2π) [Hz]; 0 for the overdamped modes.
    overdamped : ndarray of bool, shape (n_modes,)
        True for a pair of real eigenvalues.
    shapes : ndarray, shape (n_dof, n_modes), complex
        Mode shapes (eigenvector part on q).
    undamped_frequency_Hz : ndarray, shape (n_dof,)
        √eig(K_s, M)/(2π) [Hz], sorted (negative eigenvalues clipped to 0).
    undamped_shapes : ndarray, shape (n_dof, n_dof)
        Undamped mode shapes (columns), real.
    eigenvalues : ndarray, shape (2·n_dof,), complex
        All state-space eigenvalues λ [1/s], unsorted (2·n_dof − r with r first-order DOFs).
    non_oscillating_decay_rate_1_s : ndarray, shape (n_real,)
        −λ of every real root [1/s], ascending (the roots the overdamped modes pair, and any
        left unpaired).
    mass_kg, stiffness_N_m, damping_N_s_m : ndarray, shape (n_dof, n_dof)
        M [kg], K [N/m], C [N·s/m] the modes were computed from.
    """

    dof_names: tuple[str, ...]
    natural_frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    damped_frequency_Hz: np.ndarray
    overdamped: np.ndarray
    shapes: np.ndarray
    undamped_frequency_Hz: np.ndarray
    undamped_shapes: np.ndarray
    eigenvalues: np.ndarray
    mass_kg: np.ndarray
    stiffness_N_m: np.ndarray
    damping_N_s_m: np.ndarray
    non_oscillating_decay_rate_1_s: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def n_modes(self) -> int:
        """Number of modes (n_dof when every pair of real roots pairs up)."""
        return int(self.natural_frequency_Hz.size)

    @property
    def least_damped(self) -> int:
        """Index of the mode with the smallest damping ratio ζ, overdamped modes included
        (:func:`least_damped_index`: ties at round-off go to the lowest natural frequency)."""
        return least_damped_index(self.damping_ratio, self.natural_frequency_Hz)

    def to_dataset(self):
        """The modes as an xarray.Dataset (dims ``mode``, ``dof``, ``undamped_mode``)."""
        import xarray as xr

        modes = np.arange(len(self.natural_frequency_Hz))
        return xr.Dataset(
            {
                "natural_frequency": ("mode", self.natural_frequency_Hz, {"units": "Hz"}),
                "damping_ratio": ("mode", self.damping_ratio, {"units": "1"}),
                "damped_frequency": ("mode", self.damped_frequency_Hz, {"units": "Hz"}),
                "overdamped": ("mode", self.overdamped.astype(bool), {"units": "1"}),
                "shape_real": (("dof", "mode"), self.shapes.real, {"units": "1"}),
                "shape_imag": (("dof", "mode"), self.shapes.imag, {"units": "1"}),
                "undamped_frequency": ("undamped_mode", self.undamped_frequency_Hz,
                                       {"units": "Hz"}),
                "undamped_shape": (("dof", "undamped_mode"), self.undamped_shapes,
                                   {"units": "1"}),
            },
            coords={"mode": modes, "dof": list(self.dof_names),
                    "undamped_mode": np.arange(len(self.undamped_frequency_Hz))},
        ).assign(non_oscillating_decay_rate=(
            "non_oscillating", self.non_oscillating_decay_rate_1_s,
            {"units": "1/s", "long_name": "decay rate -lambda of each real root"}))

    def as_records(self) -> list[dict]:
        """One dict per mode (natural and damped frequency [Hz], ζ, overdamped, real shape)."""
        return [
            {
                "natural_frequency_Hz": float(f),
                "damping_ratio": float(z),
                "damped_frequency_Hz": float(fd),
                "overdamped": bool(o),
                "shape": {n: float(s.real) for n, s in zip(self.dof_names, shape)},
            }
            for f, z, fd, o, shape in zip(self.natural_frequency_Hz, self.damping_ratio,
                                          self.damped_frequency_Hz, self.overdamped,
                                          self.shapes.T)
        ]


def _normalise(vec: np.ndarray) -> np.ndarray:
    k = int(np.argmax(np.abs(vec)))
    return vec / vec[k]


def _mac(a: np.ndarray, b: np.ndarray) -> float:
    """Modal assurance criterion |aᴴb|²/(|a|²|b|²) in [0, 1]."""
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


def linear_modes(mass, stiffness, damping, dof_names=None, first_order=None) -> LinearModes:
    """Modes of M·q'' + C·q' + K·q = 0 (conventions: module docstring).

    Parameters
    ----------
    mass : array_like, shape (n, n)
        M [kg], invertible.
    stiffness : array_like, shape (n, n)
        K [N/m].
    damping : array_like, shape (n, n)
        C [N·s/m].
    dof_names : sequence of str, optional
        Names of the n DOFs (default ``q0 … q(n−1)``).
    first_order : array_like of int, optional
        DOFs without inertia whose equations are first order (:func:`modal_decomposition`);
        the undamped modes are then those of the inertial DOFs with the first-order ones held
        at zero (zero frequency and a unit shape for each first-order DOF, sorted first).

    Returns
    -------
    LinearModes
        Sorted by natural frequency. Underdamped: ω_n = |λ|, ζ = −Re λ/|λ|; overdamped (a
        real pair λ1, λ2): ω_n = √(λ1λ2), ζ = −(λ1 + λ2)/(2ω_n). A real root left unpaired
        (an odd number of them, e.g. a massless limit) is not reported as a mode.

    Raises
    ------
    InputError
        If the shapes do not match.
    """
    m = np.atleast_2d(np.asarray(mass, dtype=float))
    k = np.atleast_2d(np.asarray(stiffness, dtype=float))
    c = np.atleast_2d(np.asarray(damping, dtype=float))
    n = m.shape[0]
    if m.shape != (n, n) or k.shape != (n, n) or c.shape != (n, n):
        raise InputError("mass/stiffness/damping", (m.shape, k.shape, c.shape),
                         f"must all be ({n}, {n})")
    names = tuple(dof_names) if dof_names is not None else tuple(f"q{i}" for i in range(n))
    if len(names) != n:
        raise InputError("dof_names", list(names), f"needs {n} names")
    dec = modal_decomposition(m, k, c, first_order=first_order)
    lam = dec.all_eigenvalues
    shapes_all = dec.all_shapes
    omega = list(np.abs(dec.eigenvalues))
    zeta = list(dec.damping_ratio)
    omega_d = list(dec.eigenvalues.imag)
    over = [False] * dec.n_modes
    shapes = [_normalise(v) for v in dec.shapes.T]
    real_idx = [i for i in range(lam.size)
                if abs(lam[i].imag) <= REAL_ROOT_RTOL * max(abs(lam[i]), 1.0)]
    # pair the real roots: greedily, most similar shapes first
    remaining = sorted(real_idx, key=lambda i: lam[i].real)
    while len(remaining) >= 2:
        i = remaining.pop(0)
        # the most similar shape; at a round-off tie the nearest root
        j = remaining[select_mode([_mac(shapes_all[:, i], shapes_all[:, r]) for r in remaining],
                                  [abs(lam[r].real - lam[i].real) for r in remaining],
                                  largest=True)]
        remaining.remove(j)
        l1, l2 = lam[i].real, lam[j].real
        product = l1 * l2
        w = np.sqrt(product) if product > 0 else 0.0
        omega.append(w)
        zeta.append(-(l1 + l2) / (2 * w) if w > 0 else np.inf)
        omega_d.append(0.0)
        over.append(True)
        # the slow root's shape is the one that lingers
        slow = i if abs(l1) < abs(l2) else j
        shapes.append(_normalise(shapes_all[:, slow]))

    order = np.argsort(omega, kind="stable")
    if first_order is not None and len(first_order):
        first = np.unique(np.asarray(first_order, int).ravel())
        inertial = np.setdiff1d(np.arange(n), first)
        ks = 0.5 * (k + k.T)
        w2_i, phi_i = undamped_modes(ks[np.ix_(inertial, inertial)], m[np.ix_(inertial, inertial)])
        w2 = np.concatenate([np.zeros(first.size), w2_i])
        phi = np.zeros((n, n))
        phi[first, np.arange(first.size)] = 1.0
        phi[np.ix_(inertial, first.size + np.arange(inertial.size))] = phi_i
    else:
        w2, phi = undamped_modes(0.5 * (k + k.T), m)
    phi = np.array([_normalise(p).real for p in phi.T]).T
    return LinearModes(
        dof_names=names,
        natural_frequency_Hz=rad_s_to_hz(np.asarray(omega, dtype=float)[order]),
        damping_ratio=np.asarray(zeta, dtype=float)[order],
        damped_frequency_Hz=rad_s_to_hz(np.asarray(omega_d, dtype=float)[order]),
        overdamped=np.asarray(over, dtype=bool)[order],
        shapes=np.array(shapes).T[:, order] if shapes else np.zeros((n, 0), complex),
        undamped_frequency_Hz=rad_s_to_hz(np.sqrt(np.clip(w2, 0.0, None))),
        undamped_shapes=phi,
        eigenvalues=lam,
        mass_kg=m, stiffness_N_m=k, damping_N_s_m=c,
        non_oscillating_decay_rate_1_s=dec.decay_rate_1_s,
    )


def linear_modes_at(system: MechanicalSystem, x=None) -> LinearModes:
    """Modes of a MechanicalSystem linearised at the state (x, v = 0).

    Parameters
    ----------
    system : MechanicalSystem
        M·x'' + f(x, x') = f_static + f_exc·sin(ωt).
    x : array_like, shape (n_dof,), optional
        Position [m] to linearise about; default the static equilibrium
        (``solvers.static.static_equilibrium``).

    Returns
    -------
    LinearModes
        Of M, K = ∂f/∂x, C = ∂f/∂v at (x, 0) (conventions: module docstring), with the
        system's ``dof_names`` if it has them.
    """
    n = system.n_dof
    if x is None:
        from thrustdyn.solvers.static import static_equilibrium

        x = static_equilibrium(system)
    x = np.asarray(x, dtype=float).reshape(n, 1)
    _, kx, cv = system.internal_force(x, np.zeros((n, 1)))
    M = np.asarray(system.mass_matrix, dtype=float).reshape(n, n)
    return linear_modes(M, np.asarray(kx)[:, :, 0], np.asarray(cv)[:, :, 0],
                        declared_dof_names(system), first_order=first_order_dofs(system))


def receptance(mass, stiffness, damping, omega_rad_s) -> np.ndarray:
    """Exact linear receptance H(ω) = (K − ω²M + iωC)⁻¹.

    Parameters
    ----------
    mass, stiffness, damping : array_like, shape (n, n)
        M [kg], K [N/m], C [N·s/m].
    omega_rad_s : float or array_like, shape (N,)
        Excitation frequencies ω [rad/s].

    Returns
    -------
    ndarray, shape (N, n, n), complex
        H [m/N]: the response amplitude of DOF a to a unit force on DOF b is H[:, a, b].
    """
    m, k, c = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (mass, stiffness, damping))
    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    z = k[None] - (w**2)[:, None, None] * m[None] + 1j * w[:, None, None] * c[None]
    return np.linalg.inv(z)
