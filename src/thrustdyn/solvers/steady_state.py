"""What a steady state is: periodic of period k, quasi-periodic, chaotic or not settled, and its
spectral lines.

Poincaré set. For a forced system the section is stroboscopic, P_j = y(t_0 + j·T), T = 2π/Ω; for
a map, its iterates. With the set's size s = max over coordinates of max|P| (absolute, so that a
fixed point is recognised):

- periodic of period k: the smallest k ≤ k_max with max_j |P_{j+k} − P_j| ≤ tol·s;
- chaotic: not periodic and the largest Lyapunov exponent λ₁ > lyapunov_tol (per second for a
  flow, per iterate for a map), the set spread;
- quasi-periodic: not periodic, |λ₁| ≤ lyapunov_tol (a torus has λ₁ = 0) and the set is a
  closed curve: the polygon through the points ordered by angle about their centroid has the
  same length through every other point (a curve's length converges as it is sampled more
  densely; a spread set's polygon lengthens as √m), within ``curve_tol``;
- not settled: not periodic, λ₁ known and ≤ lyapunov_tol, and not a closed curve with
  |λ₁| ≤ lyapunov_tol: neither a torus nor chaos; where λ₁ < −lyapunov_tol nearby motions
  still converge, onto an attractor the window has not reached (a transient longer than the
  window, or a period above k_max); and any set that is not periodic where λ₁ is not
  converged (below). Without λ₁ (nan) a spread set is called chaotic unless it is a closed
  curve.

A window of fewer than ``min_repeats``·k_max section points cannot resolve period k_max: an
InputError.

Largest Lyapunov exponent (Benettin et al., Meccanica 15, 1980): two nearby trajectories, the
separation renormalised to d_0 after each interval Δ; λ₁ = Σ ln(d_j/d_0)/(N·Δ). For a map with a
known derivative, the tangent vector is iterated and renormalised instead.

Convergence of λ₁. A finite-time estimate is a mean over its window; on an attractor the mean
of the first half of the N intervals, λ_a (over the first ⌊N/2⌋ intervals), and that of the
second half, λ_b, estimate the same λ₁, while on a transient (the separation growing near a
saddle, then shrinking onto an attractor) they do not. The estimate is converged when

    |λ_a − λ_b| ≤ max(LYAPUNOV_HALVES_REL·|λ₁|, LYAPUNOV_HALVES_EFOLDS/(N_h·Δ)),

N_h = ⌊N/2⌋ the intervals of a half. The relative term with LYAPUNOV_HALVES_REL = 1/2 admits
halves within half the exponent and of its sign (opposite signs give |λ_a − λ_b| = |λ_a| + |λ_b|
≥ |λ₁|, λ₁ being a weighted mean of the halves); the absolute term admits halves whose total log-stretches differ by at most
LYAPUNOV_HALVES_EFOLDS = 1 e-fold (the separation of a torus or a neutral direction fluctuates
by a bounded factor, so its halves differ by O(1)/(N_h·Δ): λ₁ ≈ 0 is converged to the window's
resolution). With N < 2 there are no halves: not converged. A non-periodic set with an
unconverged λ₁ is "not settled" (``SteadyState.lyapunov_converged`` False), never chaotic or
quasi-periodic.

A window extended until it converges. A fixed window cannot tell a slow transient (a long
passage near a saddle or a chaotic saddle, stretching the separation, before the motion settles)
from the attractor, and halves of a few intervals agree by chance. With a cap N_max, the
estimate runs in rounds k = 0, 1, … with windows N_k = N_0·2^k ≤ N_max: the pair is integrated
on to 2·N_k intervals in all, the first N_k of them a lead-in (the pair's own transient: the
separation turns into the most-stretching direction and the motion moves on towards its
attractor, so the lead-in grows with the window) and λ₁ and its halves are taken over the last
N_k, the third and fourth quarters of the run. Each round continues the previous one (the
pair is never restarted: a round costs N_k more intervals of two trajectories). The first round
whose halves agree is kept; at the cap the last round is kept, not converged. The window and
the lead-in used are reported (``LyapunovEstimate.n_intervals``, ``lead_in_intervals``).

A converged λ₁ is known to its window's resolution, LYAPUNOV_HALVES_EFOLDS/(N_h·Δ) (halves
admitted by the absolute term may differ by that much): :func:`classify_section` compares λ₁·T
with max(LYAPUNOV_TOL, that resolution·T), so that chaos needs a λ₁ above what its window
resolves, and a λ₁ within it of 0 is treated as 0 (a torus if the set is a closed curve, else
not settled).

A kind established beyond round-off. Halves of a short window can agree by chance, and for a
motion the window does not resolve, whether they do follows the last bits of the trajectory
(another host's round-off, a start 1e-12 away). :func:`classify_section` therefore reports
chaos or a torus, the kinds read from λ₁, only when it is established twice over:

- each estimate's λ₁ clears its threshold by LYAPUNOV_CONFIDENCE_Z = 2 standard errors
  (``LyapunovEstimate.standard_error``: the sample deviation of the window's N log-stretches
  over √N·Δ): chaos needs λ₁ − 2·SE above the resolution, a torus |λ₁| + 2·SE within it;
- a second, independent estimate confirms it: the same extended estimate on the motion's
  continuation, a new pair started where the first pair's reference trajectory ended (its
  windows disjoint in time from the first's), whose own classification must give the same
  kind, with λ₁ and λ₁' agreeing both by the halves test (the two windows as the halves,
  max(LYAPUNOV_HALVES_REL·|λ̄|, LYAPUNOV_HALVES_EFOLDS/(min(N, N')·Δ)), λ̄ their mean) and
  within 2·√(SE² + SE'²).

Otherwise the state is "not settled", and ``SteadyState.reason`` says why (every "not settled"
carries its reason). A first window whose log-stretches happen to scatter little, or whose
halves happen to agree, is then caught by the second: a kind is reported only where two
independent windows agree on it. Assumed: the intervals' log-stretches are samples of one
stationary distribution, correlated over less than an interval (where they are correlated
longer the standard error is too small, which the second window's agreement guards against;
where they are anti-correlated, as on a torus whose separation only fluctuates, it is too large
and a torus may be reported as not settled, never as another kind). The second estimate costs
one more extended pair, run only where the first gives chaos or a torus.

A motion still settling. A transient can outlast the first window: near a fold of the periodic
branch, or on an orbit through a jump of the force law, the slowest multiplier is close to 1
and the approach to a periodic orbit takes many periods, at a rate the window's λ₁ (a mean over
the approach) neither fixes nor bounds. Whether the section then passes the periodicity test
hinges on the last digits of that approach. The integrators (studies.collar_motion,
solvers.event_steady_state) therefore give a state that is "not settled" after the first
window one more transient and section window, from where the first ended: the transient as
long as the first, or as the λ₁ pair's run if that is longer (its first periods are those the
pair's reference trajectory already ran past that end, :func:`settle_start`, and at least one
period is integrated before the new window); if that window is periodic the state is periodic (its amplitude and lines from that
window), else the first classification stands, its reason saying so (SETTLE_REASON). Assumed:
a motion that repeats after twice the transient (or more) has settled; one that does not is reported as
not settled, not extended further (the cost: one more transient and window of one trajectory).

Spectral lines. The Hann-windowed DFT of a signal sampled over a whole number of forcing periods;
a local maximum above ``floor``·(largest) is a line, its frequency and amplitude refined by
the quadratic interpolation of the log magnitude (Grandke, IEEE Trans. IM 32, 1983) and the
Hann amplitude factor 2. Kind: harmonic when f ≈ j·Ω/2π, sub-harmonic when f ≈ (j/k)·Ω/2π with
k ≤ k_max (j not a multiple of k), other otherwise (a quasi-periodic or chaotic line); ≈ within
``resolution_bins`` DFT bins.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.units import rad_s_to_hz

STEADY_STATE_KINDS = ("periodic", "quasi-periodic", "chaotic", "not settled")
LYAPUNOV_TOL = 0.01
"""|λ₁| per forcing period (or per iterate) below which λ₁ counts as 0 [-]
(:func:`classify_poincare_set`'s default; :func:`classify_section` raises it to the window's
resolution)."""
LYAPUNOV_HALVES_REL = 0.5
"""The halves' λ₁ estimates may differ by this fraction of |λ₁| [-] (module docstring): below 1,
so that halves of opposite sign never pass on it."""
LYAPUNOV_HALVES_EFOLDS = 1.0
"""The halves' total log-stretches may differ by this many e-folds [-] (module docstring): the
resolution of a finite-time λ₁ near 0."""
LYAPUNOV_CONFIDENCE_Z = 2.0
"""Standard errors by which λ₁ must clear its threshold for chaos (λ₁ above the resolution)
or a torus (|λ₁| within it) [-] (module docstring: one-sided 97.7 % for a normal mean)."""
SETTLE_REASON = "the section is still not periodic after {n} more periods"
"""The reason's tail of a state not settled after the second window (module docstring)."""
LINE_KINDS = ("harmonic", "sub-harmonic", "other")


@dataclass(frozen=True)
class SpectralLine:
    """One line of a spectrum.

    Attributes
    ----------
    frequency_Hz : float
        Line frequency [Hz].
    amplitude : float
        Zero-to-peak amplitude, in the signal's unit.
    kind : str
        "harmonic", "sub-harmonic" or "other".
    order : tuple of int
        (j, k) with f ≈ (j/k)·Ω/2π for a harmonic (k = 1) or sub-harmonic line, (0, 0) for other.
    """

    frequency_Hz: float
    amplitude: float
    kind: str
    order: tuple = (0, 0)


@dataclass(frozen=True)
class SteadyState:
    """The classification of a steady state.

    Attributes
    ----------
    kind : str
        "periodic", "quasi-periodic", "chaotic" or "not settled" (STEADY_STATE_KINDS).
    period : int
        k for a periodic state (in forcing periods or map iterates), 0 otherwise.
    lyapunov_exponent : float
        Largest Lyapunov exponent as given (1/s for a flow, 1/iterate for a map; nan if not
        estimated).
    spread : float
        Largest extent of the Poincaré set over its size [-].
    curve_length_ratio : float
        Polygon length through all points over the length through every other point [-]
        (nan for a one-dimensional set).
    lines : tuple of SpectralLine
        The spectrum's lines, if a signal was given.
    lyapunov_halves : tuple of float
        (λ_a, λ_b): λ₁ over the first and the second half of its window, in the unit of
        lyapunov_exponent ((nan, nan) if not estimated).
    lyapunov_converged : bool
        Whether λ₁ passed the halves test (module docstring); True where it was not needed or
        not estimated. A non-periodic state with False is "not settled".
    lyapunov_intervals : int
        The renormalisation intervals of λ₁'s window (LyapunovEstimate.n_intervals; 0 where
        not estimated).
    lyapunov_lead_in_intervals : int
        The intervals the pair ran before that window (LyapunovEstimate.lead_in_intervals; 0
        for a fixed window or where not estimated).
    lyapunov_check : float
        λ₁ of the confirming estimate over the motion's continuation (module docstring), in the unit
        of lyapunov_exponent (nan where not run: periodic, or the first estimate did not give
        chaos or a torus).
    reason : str
        Why a "not settled" state is not settled ("" for the other kinds).
    lyapunov_standard_error : float
        The standard error of lyapunov_exponent over its window (LyapunovEstimate.
        standard_error; nan where not estimated).
    """

    kind: str
    period: int
    lyapunov_exponent: float = float("nan")
    spread: float = 0.0
    curve_length_ratio: float = float("nan")
    lines: tuple = field(default=())
    lyapunov_halves: tuple = (float("nan"), float("nan"))
    lyapunov_converged: bool = True
    lyapunov_intervals: int = 0
    lyapunov_lead_in_intervals: int = 0
    lyapunov_check: float = float("nan")
    reason: str = ""
    lyapunov_standard_error: float = float("nan")


@dataclass(frozen=True)
class LyapunovEstimate:
    """A finite-time largest Lyapunov exponent and its convergence (module docstring).

    Attributes
    ----------
    exponent : float
        λ₁ over the whole window, per unit of the interval's time [1/s for a flow in seconds].
    first_half : float
        λ_a, over the first ⌊N/2⌋ intervals (same unit; nan for N < 2).
    second_half : float
        λ_b, over the remaining intervals (same unit; nan for N < 2).
    spread : float
        |λ_a − λ_b| (same unit; nan for N < 2).
    converged : bool
        spread ≤ max(LYAPUNOV_HALVES_REL·|λ₁|, LYAPUNOV_HALVES_EFOLDS/(⌊N/2⌋·Δ)).
    n_intervals : int
        N, the intervals of the window λ₁ is taken over.
    interval : float
        Δ, in the time unit of step [s for a flow in seconds].
    lead_in_intervals : int
        Intervals the pair was integrated before its window (module docstring: 0 for a fixed
        window, N for a window extended until it converges).
    standard_error : float
        The standard error of λ₁ over the window, sd(ln(d_j/d_0))/(√N·Δ), the intervals' log
        stretches taken as independent samples (same unit as exponent; nan for N < 2 or not
        given: no confidence test, module docstring).
    end_state : numpy.ndarray or None
        The reference trajectory's state where the pair stopped (None if not given).
    end_time : float
        Its time [unit of step's time] (nan if not given).
    """

    exponent: float
    first_half: float
    second_half: float
    spread: float
    converged: bool
    n_intervals: int
    interval: float
    lead_in_intervals: int = 0
    standard_error: float = float("nan")
    end_state: np.ndarray | None = field(default=None, compare=False, repr=False)
    end_time: float = float("nan")


def lyapunov_halves_converged(first_half: float, second_half: float, exponent: float,
                              half_duration: float) -> bool:
    """The halves test of a finite-time λ₁ (module docstring).

    Parameters
    ----------
    first_half, second_half : float
        λ_a, λ_b [1/s, or 1/iterate].
    exponent : float
        λ₁ over the whole window (same unit).
    half_duration : float
        N_h·Δ, the time of a half [s, or iterates], > 0.

    Returns
    -------
    bool
        False if any value is not finite.
    """
    vals = (first_half, second_half, exponent, half_duration)
    if not all(np.isfinite(vals)) or not half_duration > 0:
        return False
    bound = max(LYAPUNOV_HALVES_REL * abs(exponent), LYAPUNOV_HALVES_EFOLDS / half_duration)
    return bool(abs(first_half - second_half) <= bound)


def _check_window(n_points: int, max_period: int, min_repeats: int):
    if int(max_period) != max_period or max_period < 1:
        raise InputError("max_period", max_period, "must be an integer >= 1")
    if n_points < min_repeats * max_period:
        raise InputError("n_points", n_points,
                         f"a classification window must hold at least {min_repeats}·k_max = "
                         f"{min_repeats * max_period} section points to resolve period "
                         f"{max_period}")


def periodic_order(points: np.ndarray, max_period: int, tol: float = 1e-6) -> int:
    """The smallest k ≤ max_period with P_{j+k} ≈ P_j over the whole set, or 0.

    Parameters
    ----------
    points : numpy.ndarray
        (m,) or (m, d) Poincaré points.
    max_period : int
        k_max.
    tol : float
        Relative tolerance on max_j |P_{j+k} − P_j| over the set's size.

    Returns
    -------
    int
        k, or 0 when no period up to max_period fits.
    """
    P = np.asarray(points, float)
    P = P[:, None] if P.ndim == 1 else P
    size = float(np.max(np.abs(P))) or 1.0
    for k in range(1, int(max_period) + 1):
        if P.shape[0] > k and np.max(np.abs(P[k:] - P[:-k])) <= tol * size:
            return k
    return 0


def curve_length_ratio(points: np.ndarray) -> float:
    """Length of the angle-ordered polygon through all points over that through every other one.

    Near 1 for points on a closed curve star-shaped about the centroid; ≈ √2 for a spread set.

    Parameters
    ----------
    points : numpy.ndarray
        (m, 2) section points (the first two coordinates are used; each scaled by its extent).

    Returns
    -------
    float
        The ratio [-].
    """
    P = np.asarray(points, float)[:, :2]
    P = (P - P.mean(axis=0)) / np.where(np.ptp(P, axis=0) > 0, np.ptp(P, axis=0), 1.0)
    order = np.argsort(np.arctan2(P[:, 1], P[:, 0]), kind="stable")
    Q = P[order]

    def length(R):
        return float(np.sum(np.linalg.norm(np.diff(np.vstack([R, R[:1]]), axis=0), axis=1)))

    return length(Q) / length(Q[::2])


def classify_poincare_set(points: np.ndarray, max_period: int = 8,
                          lyapunov_exponent: float = float("nan"), tol: float = 1e-6,
                          lyapunov_tol: float = LYAPUNOV_TOL, curve_tol: float = 0.05,
                          min_repeats: int = 4, lines: tuple = (),
                          lyapunov_converged: bool = True) -> SteadyState:
    """Periodic of period k, quasi-periodic, chaotic or not settled, from a Poincaré set (module
    docstring).

    Parameters
    ----------
    points : numpy.ndarray
        (m,) or (m, d) section points, after the transient.
    max_period : int
        k_max ≥ 1.
    lyapunov_exponent : float
        λ₁ in the caller's unit (1/s, or 1/iterate for a map; nan: not known, a spread set is
        then chaotic unless it is a closed curve).
    tol : float
        Relative periodicity tolerance.
    lyapunov_tol : float
        λ₁ above this is chaos, below its negative the motion has not settled (the unit of
        lyapunov_exponent).
    curve_tol : float
        A closed curve has curve_length_ratio ≤ 1 + curve_tol.
    min_repeats : int
        The window must hold min_repeats·k_max points.
    lines : tuple of SpectralLine
        Passed through to the result.
    lyapunov_converged : bool
        Whether lyapunov_exponent passed the halves test (module docstring); False makes a set
        that is not periodic "not settled".

    Returns
    -------
    SteadyState

    Raises
    ------
    InputError
        For k_max < 1 or a window shorter than min_repeats·k_max points.
    """
    P = np.asarray(points, float)
    P = P[:, None] if P.ndim == 1 else P
    _check_window(P.shape[0], max_period, min_repeats)
    size = float(np.max(np.abs(P))) or 1.0
    spread = float(np.max(np.ptp(P, axis=0)) / size)
    k = periodic_order(P, max_period, tol)
    if k:
        return SteadyState("periodic", k, lyapunov_exponent, spread, lines=tuple(lines))
    ratio = curve_length_ratio(P) if P.shape[1] >= 2 else float("nan")
    if np.isfinite(lyapunov_exponent) and not lyapunov_converged:
        return SteadyState("not settled", 0, lyapunov_exponent, spread, ratio, tuple(lines),
                           lyapunov_converged=False,
                           reason="λ₁ not converged: its window's halves disagree")
    if np.isfinite(lyapunov_exponent) and lyapunov_exponent > lyapunov_tol:
        return SteadyState("chaotic", 0, lyapunov_exponent, spread, ratio, tuple(lines))
    known = bool(np.isfinite(lyapunov_exponent))
    closed = bool(np.isfinite(ratio) and ratio <= 1.0 + curve_tol)
    if closed and not (known and lyapunov_exponent < -lyapunov_tol):
        return SteadyState("quasi-periodic", 0, lyapunov_exponent, spread, ratio, tuple(lines))
    if not known:
        return SteadyState("chaotic", 0, lyapunov_exponent, spread, ratio, tuple(lines))
    # known: λ₁ ≤ lyapunov_tol here
    why = ("λ₁ < 0: nearby motions still converge, onto an attractor the window has not "
           "reached" if lyapunov_exponent < -lyapunov_tol else
           "λ₁ ≈ 0 within its resolution, but the section is not a closed curve")
    return SteadyState("not settled", 0, lyapunov_exponent, spread, ratio, tuple(lines),
                       reason=why)


def check_section_window(max_period: int, section_periods: int) -> None:
    """Refuse a period limit k_max < 1 or a window of fewer than 4·k_max forcing periods (the
    classifier's window, :func:`classify_poincare_set`) before any integration runs.

    Parameters
    ----------
    max_period : int
        k_max.
    section_periods : int
        Forcing periods of the section window.

    Raises
    ------
    InputError
        Naming ``max_period`` or ``section_periods``.
    """
    if int(max_period) != max_period or max_period < 1:
        raise InputError("max_period", max_period, "must be an integer >= 1")
    if section_periods < 4 * max_period:
        raise InputError("section_periods", section_periods,
                         f"shorter than the 4·{max_period} periods needed to resolve period "
                         f"{max_period}")


def classify_section(points: np.ndarray, max_period: int, periodic_tol: float,
                     lyapunov: Callable[[], float], period_s: float,
                     lines: tuple = (),
                     lyapunov_check: Callable[[], float] | None = None) -> SteadyState:
    """The steady state of a forced flow's stroboscopic section: periodic of period k if the
    set repeats, else classified with its largest Lyapunov exponent (module docstring).

    Parameters
    ----------
    points : numpy.ndarray
        (m, d) section points after the transient (offset so that a fixed point is |P| ≈ 1).
    max_period : int
        k_max.
    periodic_tol : float
        Relative periodicity tolerance.
    lyapunov : callable
        () -> LyapunovEstimate [1/s] (:func:`lyapunov_estimate`), called only when the set
        does not repeat; a ThrustdynError from it leaves λ₁ unknown (nan). An unconverged
        estimate makes the state "not settled"; a converged one counts as 0 within its
        window's resolution (module docstring).
    period_s : float
        The forcing period T [s] (λ₁·T is compared with the classifier's tolerance).
    lines : tuple of SpectralLine
        Passed through to the result.
    lyapunov_check : callable, optional
        () -> LyapunovEstimate [1/s]: the confirming estimate over the motion's continuation
        (module docstring; :func:`section_lyapunov`), called only where the first gives chaos
        or a torus; they must agree on the kind and on λ₁, else the state is "not settled".
        None: no confirmation (the first estimate's kind is reported as it is).

    Returns
    -------
    SteadyState
        With λ₁ and its halves [1/s] (nan where the set repeats: not needed), whether λ₁
        converged, its window and lead-in in intervals, the confirming λ₁ [1/s] and, for a
        state not settled, why.
    """
    from thrustdyn.errors import ThrustdynError

    state = classify_poincare_set(points, max_period, tol=periodic_tol)
    if state.kind == "periodic":
        return SteadyState(state.kind, state.period, float("nan"), state.spread,
                           state.curve_length_ratio, tuple(lines))

    def classified(estimate):
        try:
            est = estimate()
        except ThrustdynError:
            return classify_poincare_set(points, max_period, tol=periodic_tol), None
        lam_tol = LYAPUNOV_TOL
        half = (est.n_intervals // 2) * est.interval
        if half > 0:  # the window's resolution (module docstring)
            lam_tol = max(LYAPUNOV_TOL, LYAPUNOV_HALVES_EFOLDS * period_s / half)
        st = classify_poincare_set(points, max_period,
                                   lyapunov_exponent=float(est.exponent) * period_s,
                                   tol=periodic_tol, lyapunov_tol=lam_tol,
                                   lyapunov_converged=bool(est.converged))
        margin = LYAPUNOV_CONFIDENCE_Z * float(est.standard_error) * period_s
        lam = float(est.exponent) * period_s
        if np.isfinite(margin) and (
                (st.kind == "chaotic" and lam - margin <= lam_tol)
                or (st.kind == "quasi-periodic" and abs(lam) + margin > lam_tol)):
            st = replace(st, kind="not settled", reason=(
                f"{st.kind} from λ₁ = {est.exponent:.3g} 1/s, but its interval ± "
                f"{LYAPUNOV_CONFIDENCE_Z:g} standard errors ({est.standard_error:.3g} 1/s) "
                f"does not clear the threshold {lam_tol / period_s:.3g} 1/s"))
        return st, est

    state, est = classified(lyapunov)
    if est is None:  # λ₁ unknown
        return SteadyState(state.kind, 0, float("nan"), state.spread, state.curve_length_ratio,
                           tuple(lines))
    kind, reason, check = state.kind, state.reason, float("nan")
    if lyapunov_check is not None and kind in ("chaotic", "quasi-periodic"):
        other, est2 = classified(lyapunov_check)
        if est2 is None:
            kind, reason = "not settled", (f"{kind} from λ₁, but the confirming estimate over "
                                           "the motion's continuation failed")
        else:
            check = float(est2.exponent)
            agree = lyapunov_halves_converged(
                float(est.exponent), check, 0.5 * (float(est.exponent) + check),
                min(est.n_intervals * est.interval, est2.n_intervals * est2.interval))
            se = float(np.hypot(est.standard_error, est2.standard_error))
            if np.isfinite(se):
                agree = agree and abs(float(est.exponent) - check) <= LYAPUNOV_CONFIDENCE_Z * se
            if other.kind != kind or not agree:
                kind, reason = "not settled", (
                    f"{kind} from λ₁ = {est.exponent:.3g} 1/s, but the next window of the "
                    f"motion gives {other.kind}, λ₁ = {check:.3g} 1/s: the kind is not "
                    "established beyond round-off")
    return SteadyState(kind, 0, float(est.exponent), state.spread, state.curve_length_ratio,
                       tuple(lines), (float(est.first_half), float(est.second_half)),
                       bool(est.converged), int(est.n_intervals), int(est.lead_in_intervals),
                       check, reason, float(est.standard_error))


def section_lyapunov(step: Callable, y0: np.ndarray, interval: float, n_intervals: int,
                     separation: float, t0: float, scale: np.ndarray,
                     max_intervals: int | None = None) -> tuple[Callable, Callable]:
    """The two estimates :func:`classify_section` takes: λ₁ from ``y0`` at ``t0``, and the
    confirming one, a new pair started where the first pair's reference trajectory ended
    (module docstring); parameters as :func:`lyapunov_estimate`'s.

    Returns
    -------
    tuple of callable
        (lyapunov, lyapunov_check), each () -> LyapunovEstimate (the check runs the first
        estimate if it has not run).
    """
    done = []

    def first():
        if not done:
            done.append(lyapunov_estimate(step, y0, interval, n_intervals, separation, t0,
                                          scale, max_intervals))
        return done[0]

    def check():
        est = first()
        return lyapunov_estimate(step, est.end_state, interval, n_intervals, separation,
                                 est.end_time, scale, max_intervals)

    return first, check


def settle_start(lyapunov: Callable, t_s: float, y: np.ndarray,
                 period_s: float) -> tuple[float, np.ndarray, int]:
    """Where the second window's transient starts (module docstring, "A motion still
    settling"): at the end of the λ₁ pair's reference trajectory, which continued the motion
    from the first window's end, if it ran; else at that end.

    Parameters
    ----------
    lyapunov : callable
        The first estimate's callable (:func:`section_lyapunov`'s first: it returns the
        estimate it already made; a ThrustdynError from it: no continuation).
    t_s : float
        The first window's end [s].
    y : numpy.ndarray
        The state there.
    period_s : float
        The forcing period T [s].

    Returns
    -------
    tuple
        (start time [s], state, whole periods already integrated past t_s).
    """
    from thrustdyn.errors import ThrustdynError

    try:
        est = lyapunov()
    except ThrustdynError:
        return t_s, y, 0
    if est.end_state is None or not np.all(np.isfinite(est.end_state)):
        return t_s, y, 0
    done = int(round((float(est.end_time) - t_s) / period_s))
    return float(est.end_time), np.asarray(est.end_state, float), max(done, 0)


def settle_again(state: SteadyState, lyapunov: Callable, window: tuple, end_state: np.ndarray,
                 period_s: float, n_transient: int, restart: Callable, reclassify: Callable,
                 max_period: int, periodic_tol: float) -> tuple[tuple, SteadyState]:
    """A state not settled after its first window, given one more transient and window (module
    docstring, "A motion still settling"): the integrators' common step
    (studies.collar_motion, solvers.event_steady_state).

    Parameters
    ----------
    state : SteadyState
        The first window's classification ("not settled").
    lyapunov : callable
        Its first estimate's callable (:func:`settle_start`).
    window : tuple
        The first window, ``(t_eval, ..., section points)``: its sample times first, its
        section's points last.
    end_state : numpy.ndarray
        The state at the window's end.
    period_s : float
        The forcing period T [s].
    n_transient : int
        The first transient's periods: the second's, less what the λ₁ pair already ran
        (at least one).
    restart : callable
        ``restart(t0_s, y0, n_transient) -> window``: the transient and window from there.
    reclassify : callable
        ``reclassify(window) -> SteadyState``: a window's classification.
    max_period : int
        Largest period k of the periodicity test.
    periodic_tol : float
        Its tolerance.

    Returns
    -------
    tuple
        (window, state): the second window and its classification if that window is
        periodic, else the first window and ``state`` with SETTLE_REASON added to its reason.
    """
    t_end = float(window[0][-1])
    t1, y1, done = settle_start(lyapunov, t_end, end_state, period_s)
    later = restart(t1, y1, max(n_transient - done, 1))
    if periodic_order(later[-1], max_period, periodic_tol):
        return later, reclassify(later)
    more = int(round((float(later[0][-1]) - t_end) / period_s))
    return window, replace(state, reason=f"{state.reason}; {SETTLE_REASON.format(n=more)}")


def _window_estimate(stretch: np.ndarray, interval: float, lead_in: int) -> LyapunovEstimate:
    """λ₁ and its halves over the stretches after the first ``lead_in`` (module docstring)."""
    window = stretch[lead_in:]
    n = window.size
    lam = float(np.sum(window) / (n * interval))
    h = n // 2
    if h < 1:
        return LyapunovEstimate(lam, float("nan"), float("nan"), float("nan"), False, n,
                                float(interval), int(lead_in))
    a = float(np.sum(window[:h]) / (h * interval))
    b = float(np.sum(window[h:]) / ((n - h) * interval))
    se = float(np.std(window, ddof=1) / (np.sqrt(n) * interval))
    return LyapunovEstimate(lam, a, b, abs(a - b),
                            lyapunov_halves_converged(a, b, lam, h * interval), n,
                            float(interval), int(lead_in), se)


def lyapunov_estimate(step: Callable, y0: np.ndarray, interval: float, n_intervals: int,
                      separation: float = 1e-8, t0: float = 0.0,
                      scale: np.ndarray | None = None,
                      max_intervals: int | None = None) -> LyapunovEstimate:
    """λ₁ by two nearby trajectories renormalised after each interval (Benettin et al. 1980),
    with its halves and whether it converged, over a fixed window or one extended until it
    converges (module docstring).

    Parameters
    ----------
    step : callable
        step(t, y, duration) -> y at t + duration (a flow), shape of y0.
    y0 : numpy.ndarray
        A point on (or near) the attractor.
    interval : float
        Renormalisation interval Δ (e.g. the forcing period [s]).
    n_intervals : int
        N ≥ 1 (N ≥ 2 for halves; N = 1 is never converged): the window, or the first round's
        window N_0 when extended.
    separation : float
        d_0, relative to the scale of each coordinate.
    t0 : float
        Start time (the phase of the forcing).
    scale : numpy.ndarray, optional
        Scale of each coordinate (default max(|y0|, 1e-300)): distances are measured in y/scale.
    max_intervals : int, optional
        N_max, the largest window of an extended estimate (each round after an equal lead-in:
        up to 2·N_max intervals integrated); None: the fixed window of ``n_intervals`` from
        y0, no lead-in.

    Returns
    -------
    LyapunovEstimate
        λ₁ per unit of interval's time [1/s for a flow in seconds], over the window used.

    Raises
    ------
    InputError
        For N < 1, or N_max < N.
    """
    n = int(n_intervals)
    if n < 1:
        raise InputError("n_intervals", n_intervals, "must be >= 1")
    if max_intervals is not None and int(max_intervals) < n:
        raise InputError("max_intervals", max_intervals,
                         f"must be at least the first window, n_intervals = {n}")
    y = np.asarray(y0, float).copy()
    s = np.maximum(np.abs(y), 1e-300) if scale is None else np.asarray(scale, float)
    d = np.zeros_like(y)
    d[0] = 1.0
    d *= separation
    z = y + d * s
    stretch = []
    t = float(t0)

    def advance(count):
        nonlocal y, z, t
        for _ in range(count):
            y = step(t, y, interval)
            z = step(t, z, interval)
            t += interval
            dz = (z - y) / s
            dist = float(np.linalg.norm(dz))
            stretch.append(np.log(dist / separation))
            z = y + dz * (separation / dist) * s

    if max_intervals is None:
        advance(n)
        return replace(_window_estimate(np.asarray(stretch), interval, 0), end_state=y.copy(),
                       end_time=t)
    window = n
    while True:
        advance(2 * window - len(stretch))
        est = _window_estimate(np.asarray(stretch), interval, window)
        if est.converged or 2 * window > int(max_intervals):
            return replace(est, end_state=y.copy(), end_time=t)
        window *= 2


def largest_lyapunov_exponent(step: Callable, y0: np.ndarray, interval: float, n_intervals: int,
                              separation: float = 1e-8, t0: float = 0.0,
                              scale: np.ndarray | None = None) -> float:
    """λ₁ alone: the exponent of :func:`lyapunov_estimate` (same parameters).

    Parameters
    ----------
    step : callable
        step(t, y, duration) -> y at t + duration (a flow), shape of y0.
    y0 : numpy.ndarray
        A point on (or near) the attractor.
    interval : float
        Renormalisation interval Δ (e.g. the forcing period [s]).
    n_intervals : int
        N ≥ 1.
    separation : float
        d_0, relative to the scale of each coordinate.
    t0 : float
        Start time (the phase of the forcing).
    scale : numpy.ndarray, optional
        Scale of each coordinate (default max(|y0|, 1e-300)).

    Returns
    -------
    float
        λ₁ per unit of interval's time [1/s for a flow in seconds].
    """
    return lyapunov_estimate(step, y0, interval, n_intervals, separation, t0, scale).exponent


def largest_lyapunov_exponent_map(f: Callable, jacobian: Callable, x0, n_iterations: int,
                                  n_transient: int = 0) -> float:
    """λ₁ of a map x ↦ f(x) from its derivative: the mean log growth of a renormalised tangent
    vector (for a 1-D map, the mean of ln|f'(x_j)|).

    Parameters
    ----------
    f : callable
        The map.
    jacobian : callable
        Its derivative (a scalar for a 1-D map, a (d, d) matrix otherwise).
    x0 : float or numpy.ndarray
        Start.
    n_iterations, n_transient : int
        Iterations averaged, after n_transient discarded.

    Returns
    -------
    float
        λ₁ per iterate.
    """
    x = np.atleast_1d(np.asarray(x0, float))
    for _ in range(int(n_transient)):
        x = np.atleast_1d(f(x))
    u = np.ones_like(x) / np.sqrt(x.size)
    total = 0.0
    for _ in range(int(n_iterations)):
        J = np.atleast_2d(jacobian(x))
        u = J @ u
        g = float(np.linalg.norm(u))
        total += np.log(g)
        u /= g
        x = np.atleast_1d(f(x))
    return total / int(n_iterations)


def iterate_map(f: Callable, x0, n_iterations: int, n_transient: int = 0) -> np.ndarray:
    """The iterates of a map after a transient: its Poincaré set.

    Parameters
    ----------
    f : callable
        The map.
    x0 : float or numpy.ndarray
        Start.
    n_iterations, n_transient : int
        Iterates kept, after n_transient discarded.

    Returns
    -------
    numpy.ndarray
        (n_iterations, d) iterates.
    """
    x = np.atleast_1d(np.asarray(x0, float))
    for _ in range(int(n_transient)):
        x = np.atleast_1d(f(x))
    out = np.empty((int(n_iterations), x.size))
    for j in range(int(n_iterations)):
        out[j] = x
        x = np.atleast_1d(f(x))
    return out


def _line_kind(f_Hz: float, f_exc_Hz: float, max_period: int, tol_Hz: float):
    if f_exc_Hz <= 0:
        return "other", (0, 0)
    for k in range(1, int(max_period) + 1):
        j = int(round(f_Hz * k / f_exc_Hz))
        if j >= 1 and abs(f_Hz - j * f_exc_Hz / k) <= tol_Hz:
            if k == 1:
                return "harmonic", (j, 1)
            g = np.gcd(j, k)
            if g == 1:
                return "sub-harmonic", (j, k)
    return "other", (0, 0)


def spectral_lines(t_s: np.ndarray, signal: np.ndarray, excitation_frequency_rad_s: float,
                   max_period: int = 8, floor: float = 1e-3, max_lines: int = 20,
                   resolution_bins: float = 1.0) -> tuple:
    """The lines of a steady signal, each with its kind (module docstring).

    Parameters
    ----------
    t_s : numpy.ndarray
        (N,) equispaced times [s].
    signal : numpy.ndarray
        (N,) values (any unit).
    excitation_frequency_rad_s : float
        Ω [rad/s] (0: every line is "other").
    max_period : int
        Largest k of a sub-harmonic Ω/k.
    floor : float
        Lines below floor × the largest are dropped.
    max_lines : int
        At most this many lines, largest first.
    resolution_bins : float
        Tolerance of the kind test in DFT bins.

    Returns
    -------
    tuple of SpectralLine
        By decreasing amplitude (ties by frequency).

    Raises
    ------
    InputError
        When the window is shorter than 2·k_max forcing periods (a line at Ω/k_max could not be
        told from its neighbours), or the samples are not equispaced.
    """
    t = np.asarray(t_s, float)
    x = np.asarray(signal, float) - np.mean(signal)
    if int(max_period) != max_period or max_period < 1:
        raise InputError("max_period", max_period, "must be an integer >= 1")
    dt = np.diff(t)
    if t.size < 8 or np.ptp(dt) > 1e-6 * dt.mean():
        raise InputError("t_s", t.size, "must be at least 8 equispaced samples")
    duration = t.size * dt.mean()
    f_exc = float(rad_s_to_hz(excitation_frequency_rad_s)) if excitation_frequency_rad_s else 0.0
    if f_exc > 0 and duration < 2 * max_period / f_exc * (1 - 1e-9):
        raise InputError("t_s", duration, f"the window [s] must span at least 2·k_max = "
                         f"{2 * max_period} forcing periods to resolve the sub-harmonic Ω/{max_period}")
    w = np.hanning(t.size)
    X = np.abs(np.fft.rfft(x * w)) * 2.0 / w.sum()
    freqs = np.fft.rfftfreq(t.size, dt.mean())
    df = freqs[1]
    peaks = [i for i in range(1, X.size - 1) if X[i] >= X[i - 1] and X[i] > X[i + 1]]
    if not peaks:
        return ()
    top = max(X[i] for i in peaks)
    lines = []
    for i in peaks:
        if X[i] < floor * top:
            continue
        a, b, c = np.log(X[i - 1] + 1e-300), np.log(X[i]), np.log(X[i + 1] + 1e-300)
        den = a - 2 * b + c
        p = 0.5 * (a - c) / den if den != 0 else 0.0
        f_line = (i + p) * df
        amp = float(np.exp(b - 0.25 * (a - c) * p))
        kind, order = _line_kind(f_line, f_exc, max_period, resolution_bins * df)
        lines.append(SpectralLine(float(f_line), amp, kind, order))
    lines.sort(key=lambda L: (-L.amplitude, L.frequency_Hz))
    return tuple(lines[:max_lines])


def orbit_lines(coefficients: np.ndarray, excitation_frequency_rad_s: float,
                subharmonic: int = 1, floor: float = 1e-3, max_lines: int = 20) -> tuple:
    """The lines of a harmonic-balance orbit of one DOF: harmonic j of the base Ω/k is a line at
    j·Ω/(2πk) with the amplitude √(a_j² + b_j²), its kind as in spectral_lines (exact: no
    window, no leakage).

    Parameters
    ----------
    coefficients : numpy.ndarray
        (2H+1,) Fourier coefficients [Q₀, a₁, b₁, …] in the base Ω/k (any unit).
    excitation_frequency_rad_s : float
        Ω [rad/s], > 0.
    subharmonic : int
        k ≥ 1 (a period-k orbit).
    floor : float
        Lines below floor × the largest are dropped.
    max_lines : int
        At most this many lines, largest first.

    Returns
    -------
    tuple of SpectralLine
        By decreasing amplitude (ties by frequency); the mean is no line.

    Raises
    ------
    InputError
        For k < 1 or Ω ≤ 0.
    """
    if int(subharmonic) != subharmonic or subharmonic < 1:
        raise InputError("subharmonic", subharmonic, "must be an integer >= 1 (period-k orbit)")
    if not excitation_frequency_rad_s > 0:
        raise InputError("excitation_frequency_rad_s", excitation_frequency_rad_s, "must be > 0")
    c = np.asarray(coefficients, float)
    amp = np.hypot(c[1::2], c[2::2])
    if amp.size == 0 or amp.max() == 0:
        return ()
    f_exc = float(rad_s_to_hz(excitation_frequency_rad_s))
    k = int(subharmonic)
    lines = []
    for j, a in enumerate(amp, start=1):
        if a < floor * amp.max():
            continue
        g = int(np.gcd(j, k))
        order = (j // g, k // g)
        kind = "harmonic" if order[1] == 1 else "sub-harmonic"
        lines.append(SpectralLine(j * f_exc / k, float(a), kind, order))
    lines.sort(key=lambda L: (-L.amplitude, L.frequency_Hz))
    return tuple(lines[:max_lines])


def incommensurate(f1_Hz: float, f2_Hz: float, max_denominator: int = 8,
                   tol: float = 1e-3) -> bool:
    """True when f2/f1 is no ratio p/q with q ≤ max_denominator within tol (relative).

    Parameters
    ----------
    f1_Hz, f2_Hz : float
        Two line frequencies [Hz].
    max_denominator : int
        Largest q tried.
    tol : float
        Relative tolerance on the ratio.

    Returns
    -------
    bool
    """
    r = f2_Hz / f1_Hz
    for q in range(1, int(max_denominator) + 1):
        p = round(r * q)
        if p >= 1 and abs(r - p / q) <= tol * r:
            return False
    return True
