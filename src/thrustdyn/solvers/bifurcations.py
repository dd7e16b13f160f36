"""How a periodic branch loses (or gains) stability: folds, period doublings, Neimark–Sacker
points, located along the branch, and the switch onto the period-doubled branch.

Floquet multipliers μ of an orbit of period T (Kuznetsov, *Elements of Applied Bifurcation
Theory*, ch. 7; Seydel, *Practical Bifurcation and Stability Analysis*, ch. 7):

- a real μ through +1: fold (turning point of the branch, the response jumps);
- a real μ through −1: period doubling, a branch of period 2T is born (a line at half the base
  frequency);
- a complex pair e^{±iθ} through |μ| = 1: Neimark–Sacker, a torus with the second frequency
  f₂ = θ/(2π·T) (defined modulo the base frequency 1/T, and up to its sign).

Detection: the number of multipliers outside the unit circle changes between two consecutive
points. Location: bisection on the chord between them, each trial a branch point re-solved by
harmonic balance on the hyperplane normal to the chord (PeriodicContinuation.point_between),
until the bracket is shorter than ``tol`` in the scaled unknowns (coefficients over the branch's
amplitude scale, ω_b over its frequency scale). The kind is that of the multiplier nearest the
unit circle at the located point: complex (|arg μ| > ``angle_tol``, and away from π) is
Neimark–Sacker, else by the sign of Re μ.

Branch switching at a period doubling of a period-k branch: the orbit, written in the base
Ω/(2k) (harmonic j → 2j), solves the period-2k HB exactly; there its Jacobian splits into the
even harmonics (the period-k problem, regular) and the odd ones, singular at the doubling with
the null vector p, the Fourier coefficients of the critical Floquet solution (multiplier −1:
y(t + T) = −y(t)). The first period-2k point is corrected on the hyperplane p·(z − z*) = ε
(a step ε off the period-k branch along p), then continued with its stability.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.solvers.adaptive_harmonics import resample_coefficients, subharmonic_balance
from thrustdyn.solvers.arclength import ArclengthOptions
from thrustdyn.solvers.fourier import series_extrema
from thrustdyn.solvers.periodic_branch import (
    PeriodicBranch, PeriodicContinuation, branch_from_points, floquet_multipliers,
    floquet_vector_at_start,  # noqa: F401  (re-exported: the critical Floquet vector)
)
from thrustdyn.units import rad_s_to_hz

BIFURCATION_KINDS = ("fold", "period-doubling", "neimark-sacker")


@dataclass(frozen=True)
class Bifurcation:
    """A located change of stability along a branch of period-k responses.

    Attributes
    ----------
    kind : str
        "fold", "period-doubling" or "neimark-sacker".
    excitation_frequency_rad_s : float
        Ω at the point [rad/s].
    subharmonic : int
        k of the branch it lies on.
    amplitude_m : numpy.ndarray
        (n,) zero-to-peak amplitude [m].
    multiplier : complex
        The critical multiplier (the one nearest the unit circle; for a pair, Im ≥ 0).
    second_frequency_Hz : float
        Neimark–Sacker: f₂ = |arg μ|/(2π·T) [Hz]; nan otherwise.
    coefficients : numpy.ndarray
        (2H+1, n) coefficients in the base Ω/k [m].
    bracket : float
        Length of the final bracket in the scaled unknowns (≤ the stated tol when located).
    segment : int
        i: between points i and i+1 of the branch.
    smooth : bool
        True when the critical multiplier is on the unit circle within ``circle_tol`` at the
        located point; False when it jumps across it inside the final bracket (a grazing of
        the contact, where the multipliers of a piecewise law change as a square root).
    """

    kind: str
    excitation_frequency_rad_s: float
    subharmonic: int
    amplitude_m: np.ndarray = field(repr=False)
    multiplier: complex
    second_frequency_Hz: float
    coefficients: np.ndarray = field(repr=False)
    bracket: float
    segment: int
    smooth: bool = True

    @property
    def base_frequency_rad_s(self) -> float:
        """Ω/k [rad/s]."""
        return self.excitation_frequency_rad_s / self.subharmonic


def unstable_count(multipliers: np.ndarray) -> int:
    """Number of multipliers outside the unit circle (|μ| > 1).

    Parameters
    ----------
    multipliers : numpy.ndarray
        Floquet multipliers [-].

    Returns
    -------
    int
    """
    return int(np.sum(np.abs(np.asarray(multipliers)) > 1.0))


def crossing_kind(multiplier: complex, angle_tol: float = 1e-3) -> str:
    """The kind of bifurcation a multiplier on the unit circle signals (module docstring).

    Parameters
    ----------
    multiplier : complex
        μ with |μ| ≈ 1.
    angle_tol : float
        |arg μ| below it is +1 (fold), above π − angle_tol is −1 (period doubling) [rad].

    Returns
    -------
    str
        One of BIFURCATION_KINDS.
    """
    theta = abs(float(np.angle(multiplier)))
    if theta <= angle_tol:
        return "fold"
    if theta >= np.pi - angle_tol:
        return "period-doubling"
    return "neimark-sacker"


def bracketed_crossings(multipliers: np.ndarray, angle_tol: float = 1e-3) -> list[tuple[int, str]]:
    """The steps of a branch across which a multiplier leaves or enters the unit circle, with
    the kind of each crossing (not located: the step that brackets it).

    Parameters
    ----------
    multipliers : numpy.ndarray
        (p, m) Floquet multipliers of the branch's points, in branch order [-].
    angle_tol : float
        Passed to :func:`crossing_kind` [rad].

    Returns
    -------
    list of (int, str)
        (i, kind): the crossing lies between points i and i + 1; kind from
        :func:`crossing_kind` of the multiplier nearest the unit circle on the unstable side
        of the step (the one that crossed).
    """
    mu = np.asarray(multipliers)
    out = []
    for i in range(len(mu) - 1):
        na, nb = unstable_count(mu[i]), unstable_count(mu[i + 1])
        if na == nb:
            continue
        side = mu[i] if na > nb else mu[i + 1]
        outside = side[np.abs(side) > 1.0]
        crossed = outside[np.argmin(np.abs(outside)) if outside.size else 0]
        out.append((i, crossing_kind(complex(crossed), angle_tol)))
    return out


def _scaled_distance(problem: PeriodicContinuation, ya, yb) -> float:
    return float(np.linalg.norm((yb - ya) / problem.scale))


def _critical(mu_a: np.ndarray, mu_b: np.ndarray, mu_star: np.ndarray) -> complex:
    """The multiplier of mu_star nearest the unit circle (Im ≥ 0 of a pair)."""
    i = int(np.argmin(np.abs(np.abs(mu_star) - 1.0)))
    m = complex(mu_star[i])
    return m.conjugate() if m.imag < 0 else m


def locate_bifurcations(branch: PeriodicBranch, problem: PeriodicContinuation, tol: float = 1e-6,
                        angle_tol: float = 1e-3, max_bisections: int = 60,
                        circle_tol: float = 1e-3) -> tuple:
    """Every change of the unstable count along a branch, located and classified.

    Parameters
    ----------
    branch : PeriodicBranch
    problem : PeriodicContinuation
        The branch's continuation problem (periodic_branch returns both).
    tol : float
        Bracket length in the scaled unknowns (> 0).
    angle_tol : float
        Of crossing_kind [rad].
    max_bisections : int
        Largest number of bisections per change.
    circle_tol : float
        ||μ| − 1| of a smooth crossing at the located point.

    Returns
    -------
    tuple of Bifurcation
        In order along the branch. A change the bisection cannot locate (a re-solve fails)
        raises, rather than returning an unlocated point.

    Raises
    ------
    InputError
        For tol ≤ 0.
    ConvergenceError
        When a bisection point cannot be re-solved.
    """
    if not tol > 0:
        raise InputError("tol", tol, "must be > 0")
    hb = problem.hb
    k = branch.subharmonic
    Y = np.concatenate([branch.coefficients.reshape(len(branch.coefficients), -1),
                        (branch.excitation_frequency_rad_s / k)[:, None]], axis=1)
    counts = [unstable_count(m) for m in branch.multipliers]
    found = []
    for i in range(len(Y) - 1):
        if counts[i] == counts[i + 1]:
            continue
        ya, yb = Y[i], Y[i + 1]
        mu_a, mu_b = branch.multipliers[i], branch.multipliers[i + 1]
        lo, hi = 0.0, 1.0
        y_lo = ya
        length = _scaled_distance(problem, ya, yb)
        for _ in range(max_bisections):
            if (hi - lo) * length <= tol:
                break
            mid = 0.5 * (lo + hi)
            y = problem.point_between(ya, yb, mid)
            if y is None:
                raise ConvergenceError("bifurcation bisection", mid, tol, i,
                                       f"no branch point between Omega = {k * ya[-1]:g} and "
                                       f"{k * yb[-1]:g} rad/s")
            mu = floquet_multipliers(hb, y[:-1], y[-1])
            if unstable_count(mu) == counts[i]:
                lo, y_lo, mu_a = mid, y, mu
            else:
                hi, mu_b = mid, mu
        y_star = problem.point_between(ya, yb, 0.5 * (lo + hi))
        if y_star is None:
            y_star = y_lo
        mu_star = floquet_multipliers(hb, y_star[:-1], y_star[-1])
        mu_c = _critical(mu_a, mu_b, mu_star)
        kind = crossing_kind(mu_c, angle_tol)
        C = y_star[:-1].reshape(hb.basis.size, hb.n_dof)
        xmax, xmin = series_extrema(hb.basis, C)
        period_s = 2 * np.pi / y_star[-1]
        f2 = (float(rad_s_to_hz(abs(np.angle(mu_c)) / period_s))  # θ per period, rad/s
              if kind == "neimark-sacker" else float("nan"))
        found.append(Bifurcation(kind, float(k * y_star[-1]), k, (xmax - xmin) / 2, mu_c,
                                 float(f2), C.copy(), float((hi - lo) * length), i,
                                 bool(abs(abs(mu_c) - 1.0) <= circle_tol)))
    return tuple(found)


def _odd_indices(n_dof: int, harmonics: int) -> np.ndarray:
    """Indices of the odd-order coefficients in the harmonic-major layout."""
    rows = [r for r in range(1, 2 * harmonics + 1) if ((r + 1) // 2) % 2 == 1]
    return np.array([r * n_dof + a for r in rows for a in range(n_dof)], dtype=int)


def doubling_direction(bifurcation: Bifurcation, system, harmonics: int,
                       samples_per_harmonic: int = 16):
    """The period-2k HB at a period doubling: its residual, the embedded orbit and the null
    direction p of the odd harmonics (module docstring).

    Parameters
    ----------
    bifurcation : Bifurcation
        A period doubling of a period-k branch with H harmonics.
    system : MechanicalSystem
    harmonics : int
        H of the period-k branch (the period-2k problem has 2H).
    samples_per_harmonic : int
        AFT samples per harmonic (the same instants as the period-k AFT).

    Returns
    -------
    hb2 : SubharmonicBalance
        Order 2H, k' = 2k.
    y_star : numpy.ndarray
        [q*, ω_b/2]: the period-k orbit in the base Ω/(2k).
    p : numpy.ndarray
        Unit null vector of the odd block of dR/dq (odd coefficients only, zeros elsewhere).
    sigma_min : float
        Smallest singular value of the odd block over its largest (≈ 0 at the doubling).
    """
    if bifurcation.kind != "period-doubling":
        raise InputError("bifurcation.kind", bifurcation.kind, "must be period-doubling")
    n = system.n_dof
    k2 = 2 * bifurcation.subharmonic
    hb2 = subharmonic_balance(system, 2 * harmonics, k2, samples_per_harmonic)
    q2 = resample_coefficients(bifurcation.coefficients.ravel(), n, 2 * harmonics, stride=2)
    w2 = bifurcation.excitation_frequency_rad_s / k2
    _, J, _, _ = hb2.residual(q2, w2)
    odd = _odd_indices(n, 2 * harmonics)
    _, s, Vt = np.linalg.svd(J[np.ix_(odd, odd)])
    p = np.zeros(hb2.size)
    p[odd] = Vt[-1]
    i = int(np.argmax(np.abs(p)))
    p *= np.sign(p[i])  # a sign convention independent of the SVD's
    return hb2, np.append(q2, w2), p, float(s[-1] / s[0])


def period_doubled_branch(system, bifurcation: Bifurcation, harmonics: int,
                          frequency_range_rad_s: tuple[float, float],
                          amplitude_scale_m: float, offset: float = 0.05,
                          samples_per_harmonic: int = 16, ds: float = 0.02,
                          ds_max: float = 0.1, max_points: int = 2000, tol: float = 1e-10,
                          merge_tol: float = 1e-6) -> PeriodicBranch:
    """Switch onto the period-2k branch at a period doubling and continue it with its stability.

    Parameters
    ----------
    system : MechanicalSystem
    bifurcation : Bifurcation
        A located period doubling of a period-k branch of order H.
    harmonics : int
        H of that branch.
    frequency_range_rad_s : tuple of float
        (Ω_lo, Ω_hi) [rad/s]: the period-2k branch stops at either.
    amplitude_scale_m : float
        Scale of the coefficients [m] (that of the period-k branch).
    offset : float
        ε, the first step off the period-k branch along p, in scaled units (> 0).
    samples_per_harmonic, ds, ds_max, max_points, tol
        AFT and continuation controls.
    merge_tol : float
        The branch stops when its odd harmonics fall below merge_tol of its dynamic part (it
        has rejoined the period-k branch at another doubling).

    Returns
    -------
    PeriodicBranch
        Period-2k points (k' = 2k), from the first point off the period-k branch; its
        multipliers are over the period 2T.

    Raises
    ------
    InputError
        For offset ≤ 0 or a bifurcation that is no period doubling.
    ConvergenceError
        When the first period-2k point cannot be solved.
    """
    if not offset > 0:
        raise InputError("offset", offset, "must be > 0")
    hb2, y_star, p, ratio = doubling_direction(bifurcation, system, harmonics,
                                               samples_per_harmonic)
    k2 = 2 * bifurcation.subharmonic
    lo, hi = sorted(float(v) / k2 for v in frequency_range_rad_s)
    problem = PeriodicContinuation(hb2, amplitude_scale_m, hi - lo,
                                   ArclengthOptions(ds=ds, ds_max=ds_max, max_points=max_points,
                                                    tol=tol))
    n = system.n_dof
    odd = _odd_indices(n, 2 * harmonics)
    z_star = y_star / problem.scale
    c = np.append(p, 0.0)
    z0 = z_star + offset * c
    ok, z1, _, _ = problem.engine.correct(z0, c, constraint=(c, z0))
    if not ok:
        raise ConvergenceError("period-doubling branch switch", offset, tol, 0,
                               f"no period-{k2} point at offset {offset:g} from Omega = "
                               f"{bifurcation.excitation_frequency_rad_s:g} rad/s; the "
                               f"period-{k2} balance's odd block there has smallest/largest "
                               f"singular value {ratio:.2g} (0 up to the truncation where "
                               f"the balance itself has the multiplier -1)")
    y1 = z1 * problem.scale

    def merged(y, t):
        q = y[:-1]
        if np.linalg.norm(q[odd]) <= merge_tol * np.linalg.norm(q[n:]):
            return f"rejoined the period-{bifurcation.subharmonic} branch"
        return None

    br = problem.engine.run(y1, c, bounds={hb2.size: (lo, hi)}, on_point=merged)
    return branch_from_points(hb2, br.y, br.message)


def response_bifurcations(system, response, tol: float = 1e-6, angle_tol: float = 1e-3,
                          samples_per_harmonic: int | None = None) -> tuple:
    """The folds, period doublings and Neimark–Sacker points of a period-1 frequency response
    (solvers.continuation.FrequencyResponse), located and classified.

    The response's points (its inserted fold points left out) become a period-1 PeriodicBranch
    with the response's own multipliers; every change of the unstable count between two
    points is located by locate_bifurcations on the same HB residual (order H, the response's
    AFT samples). A change that the bisection cannot re-solve (a kink of a piecewise law inside
    the step) is kept unlocated: the end whose critical multiplier is nearer the unit circle,
    its bracket the whole step.

    Parameters
    ----------
    system : MechanicalSystem
        The system the response was computed on.
    response : FrequencyResponse
        With stability (multipliers not NaN).
    tol, angle_tol : float
        Of locate_bifurcations.
    samples_per_harmonic : int, optional
        Unused unless the response's AFT samples are to be replaced (N = this·H).

    Returns
    -------
    tuple of Bifurcation
        In order along the branch.

    Raises
    ------
    InputError
        For a response without multipliers.
    """
    mult = np.asarray(response.multipliers)
    if np.all(np.isnan(mult)):
        raise InputError("response.multipliers", "nan", "the response has no stability")
    from thrustdyn.solvers.adaptive_harmonics import SubharmonicBalance
    from thrustdyn.solvers.fourier import FourierBasis
    from thrustdyn.solvers.periodic_branch import sorted_multipliers

    H = int(response.harmonics)
    N = response.n_samples if samples_per_harmonic is None else max(
        int(samples_per_harmonic) * H, 2 * (2 * H + 1))
    hb = SubharmonicBalance(system, FourierBasis(H, N), subharmonic=1)
    keep = ~np.asarray(response.is_fold, bool)
    W = np.asarray(response.omega_rad_s)[keep]
    C = np.asarray(response.coefficients_m)[keep]
    if W.size < 2:
        return ()
    mu = np.array([sorted_multipliers(m) for m in mult[keep]])
    n = hb.n_dof
    dyn = np.linalg.norm(C[:, 1:, :].reshape(len(C), -1), axis=1)
    problem = PeriodicContinuation(hb, max(float(dyn.max()), 1e-300),
                                   max(float(np.ptp(W)), 1e-300), ArclengthOptions(tol=1e-10))
    counts = [unstable_count(m) for m in mu]
    found = []
    for i in range(len(W) - 1):
        if counts[i] == counts[i + 1]:
            continue
        seg = PeriodicBranch(W[i:i + 2], 1, C[i:i + 2], np.zeros((2, n)), mu[i:i + 2],
                             np.array([counts[i] == 0, counts[i + 1] == 0]), H, N)
        try:
            (b,) = locate_bifurcations(seg, problem, tol=tol, angle_tol=angle_tol)[:1]
        except (ConvergenceError, ValueError):
            j = i if np.min(np.abs(np.abs(mu[i]) - 1)) <= np.min(np.abs(np.abs(mu[i + 1]) - 1)) \
                else i + 1
            m_c = _critical(mu[j], mu[j], mu[j])
            kind = crossing_kind(m_c, angle_tol)
            Cj = C[j]
            xmax, xmin = series_extrema(hb.basis, Cj)
            period_s = 2 * np.pi / W[j]
            f2 = (float(rad_s_to_hz(abs(np.angle(m_c)) / period_s))  # θ per period, rad/s
                  if kind == "neimark-sacker" else float("nan"))
            b = Bifurcation(kind, float(W[j]), 1, (xmax - xmin) / 2, m_c, f2, Cj.copy(),
                            _scaled_distance(problem, np.append(C[i].ravel(), W[i]),
                                             np.append(C[i + 1].ravel(), W[i + 1])), i, False)
        found.append(Bifurcation(b.kind, b.excitation_frequency_rad_s, 1, b.amplitude_m,
                                 b.multiplier, b.second_frequency_Hz, b.coefficients, b.bracket,
                                 i, b.smooth))
    return tuple(found)


def period_doubled_branches(system, response, bifurcations, dof: int = 0,
                            max_points: int = 300) -> tuple[list, list]:
    """The period-2 branches born at the smooth period doublings of a period-1 frequency
    response, each followed with its stability (period_doubled_branch) and cut where it
    rejoins the period-1 branch at a doubling (this one or another: a loop of period-2 orbits
    between two doublings is followed once).

    Parameters
    ----------
    system : MechanicalSystem
    response : FrequencyResponse
        The period-1 response (solvers.continuation).
    bifurcations : sequence of Bifurcation
        Its bifurcations (response_bifurcations).
    dof : int
        DOF of the amplitudes compared at a rejoining doubling.
    max_points : int
        Largest number of points per branch.

    Returns
    -------
    branches : list of (str, PeriodicBranch)
        A label saying where each branch starts and ends, and the branch.
    notes : list of str
        Branches that could not be followed, or that end for another reason.
    """
    from dataclasses import replace

    r, bifs = response, bifurcations
    branches, notes = [], []
    dyn = float(np.max(np.linalg.norm(r.coefficients_m[:, 1:, :].reshape(r.n_points, -1), axis=1)))
    lo, hi = float(r.omega_rad_s.min()), float(r.omega_rad_s.max())
    doublings = [b for b in bifs if b.kind == "period-doubling" and b.smooth]

    def near(W, a, b):  # a branch point at the doubling b (0.2 % in Ω, 2 % in amplitude)
        return (abs(W - b.excitation_frequency_rad_s) <= 2e-3 * b.excitation_frequency_rad_s
                and abs(a - b.amplitude_m[dof]) <= 2e-2 * b.amplitude_m[dof])

    covered = set()
    for ib, b in enumerate(doublings):
        if ib in covered:
            continue
        label = f"period-2 branch from {rad_s_to_hz(b.excitation_frequency_rad_s):.2f} Hz"
        try:
            br2 = period_doubled_branch(system, b, r.harmonics, (lo, hi), amplitude_scale_m=dyn,
                                        max_points=300)
        except ConvergenceError as e:
            notes.append(f"{label}: not followed ({e})")
            continue
        # a loop of period-2 orbits ends on the period-1 branch at a doubling (this one or
        # another): cut it there instead of going round again
        W2, a2 = br2.excitation_frequency_rad_s, br2.amplitude_m[:, dof]
        end = len(W2)
        for j in range(5, len(W2)):
            hit = [jb for jb, d in enumerate(doublings) if near(W2[j], a2[j], d)]
            if hit:
                covered.update(hit)
                end = j + 1
                label += (" to " + ", ".join(
                    f"{rad_s_to_hz(doublings[h].excitation_frequency_rad_s):.2f} Hz"
                    for h in hit if h != ib) if any(h != ib for h in hit) else " (a loop)")
                break
        else:
            if br2.message:
                notes.append(f"{label}: {br2.message}")
        br2 = replace(br2, excitation_frequency_rad_s=W2[:end], coefficients=br2.coefficients[:end],
                      amplitude_m=br2.amplitude_m[:end], multipliers=br2.multipliers[:end],
                      stable=br2.stable[:end])
        branches.append((label, br2))
    return branches, notes
