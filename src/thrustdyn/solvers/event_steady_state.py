"""The steady state of any forced second-order system, by time integration that locates its
declared switching surfaces as events, classified from its Poincaré section.

For M·x'' + f(x, x') = f_s + f_e·sin Ωt + f_c·cos Ωt (solvers.system) whose f jumps on the
surfaces c·x = x_j (``force_jumps``: one DOF's position, or a relative one such as a film
between two moving masses) and kinks on c·x = x_k (``force_kinks``, surfaces of the same kind),
the integration (solvers.event_integration.integrate_with_events) stops on every crossing of
those surfaces, so no step straddles a discontinuity of f or of its Jacobian. After
``transient_periods`` forcing periods the state is sampled once a period (the stroboscopic
Poincaré section, all positions and velocities over Ω, centred and scaled by the output's
peak-to-peak) and classified by solvers.steady_state.classify_poincare_set: periodic of period
k, quasi-periodic (a closed curve), or chaotic (a spread set with a positive largest Lyapunov
exponent, estimated only where the section is not periodic: Benettin's two trajectories over
one period each, solvers.steady_state.lyapunov_estimate, established by two standard errors
and a second window). A state not settled after that window gets one more transient and window, and is periodic if
that window is (solvers.steady_state, "A motion still settling"). The spectrum is that of an
output c_o·x.

It is the one-mass collar integration (studies.collar_motion, which integrates the rotor on its
bearing law with its own scalar path and rest on a jump) for the system contract: any model,
its declared surfaces as the events.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.solvers.event_integration import integrate_with_events
from thrustdyn.solvers.steady_state import (
    SteadyState, check_section_window, classify_section, section_lyapunov, settle_again,
    spectral_lines,
)
from thrustdyn.solvers.system import force_jumps, force_kinks


@dataclass(frozen=True)
class EventSteadyState:
    """The steady state a forced system reaches (:func:`event_steady_state`).

    Attributes
    ----------
    omega_rad_s : float
        Ω [rad/s].
    state : SteadyState
        Kind, period k in forcing periods, Lyapunov exponent [1/s] (nan where the section is
        periodic), lines of the output [m].
    amplitude_m : float
        Half the output's peak-to-peak over the section window [m].
    mean_m : float
        Mean of the output over the window [m].
    crossings_per_period : float
        Crossings of the declared surfaces per forcing period over the window [-].
    """

    omega_rad_s: float
    state: SteadyState
    amplitude_m: float
    mean_m: float
    crossings_per_period: float


def steady_state_regime(state) -> str:
    """The regime label of a classified steady state (solvers.steady_state.SteadyState):
    "period-k" for a periodic one (k in forcing periods), else its kind ("quasi-periodic",
    "chaotic").

    Parameters
    ----------
    state : SteadyState

    Returns
    -------
    str
    """
    return f"period-{int(state.period)}" if state.kind == "periodic" else str(state.kind)


def switching_surfaces(system):
    """e(x) -> (m, N): the values c·x − x_j of a system's declared jump surfaces, then
    c·x − x_k of its kinks, for (n, N) positions (the events of the integration).

    Parameters
    ----------
    system : MechanicalSystem

    Returns
    -------
    callable
    """
    jumps, kinks = force_jumps(system), force_kinks(system)

    def edges(x):
        x = np.asarray(x, float)
        rows = [jump.surface_series(x.T) - float(jump.position_m) for jump in jumps]
        rows += [k.surface_series(x.T) - float(k.position_m) for k in kinks]
        return np.array(rows).reshape(len(rows), x.shape[1])

    return edges


def event_steady_state(system, omega_rad_s: float, x0_m, v0_m_s, output=None,
                       transient_periods: int = 40, section_periods: int = 16,
                       max_period: int = 4, samples_per_period: int = 32,
                       periodic_tol: float = 1e-4, lyapunov_periods: int = 10,
                       rtol: float = 1e-8, atol_m: float = 1e-12,
                       lyapunov_max_periods: int | None = None,
                       settle: bool = True) -> EventSteadyState:
    """Integrate a forced system through its declared surfaces and classify its steady state.

    Parameters
    ----------
    system : MechanicalSystem
        A second-order system (no ``first_order_dofs``).
    omega_rad_s : float
        Ω [rad/s] > 0.
    x0_m, v0_m_s : array_like
        (n,) start state at t = 0 [m], [m/s].
    output : array_like, optional
        (n,) coefficients c_o of the output c_o·x whose amplitude and lines are reported
        (default: the first DOF).
    transient_periods : int
        Forcing periods left out before the section (≥ 0).
    section_periods : int
        Periods of the section window; at least 4·``max_period``, else an InputError.
    max_period : int
        Largest period k told apart (≥ 1).
    samples_per_period : int
        Output samples per period (the spectrum's), ≥ 4.
    periodic_tol : float
        Relative tolerance of the periodicity test on the section.
    lyapunov_periods : int
        Renormalisation intervals of the Lyapunov estimate (one period each), used only when
        the section is not periodic. With ``lyapunov_max_periods`` it is the first
        round's window of an estimate extended until its halves agree.
    lyapunov_max_periods : int, optional
        The extended estimate's largest window [forcing periods], each round after a lead-in
        as long as its window (solvers.steady_state.lyapunov_estimate); None: the fixed
        window of ``lyapunov_periods`` from the section's end.
    rtol, atol_m : float
        Integrator tolerances (atol on positions [m]; velocities get atol_m·Ω).
    settle : bool
        A state not settled after the first window gets one more transient and window, kept
        if that window is periodic (solvers.steady_state, "A motion still settling").

    Returns
    -------
    EventSteadyState

    Raises
    ------
    InputError
        For Ω ≤ 0, a window too short to resolve ``max_period``, an output of the wrong size or
        a system with first-order DOFs (integrate_with_events).
    ConvergenceError
        If the integrator fails.
    """
    W = float(omega_rad_s)
    if not W > 0:
        raise InputError("omega_rad_s", omega_rad_s, "must be > 0")
    check_section_window(max_period, section_periods)
    if int(samples_per_period) < 4:
        raise InputError("samples_per_period", samples_per_period, "must be >= 4")
    n = int(system.n_dof)
    c_out = np.eye(n)[0] if output is None else np.asarray(output, float).reshape(-1)
    if c_out.size != n:
        raise InputError("output", c_out.size, f"must have {n} coefficients")
    edges = switching_surfaces(system)
    T = 2.0 * np.pi / W
    n_t, n_s, sp = int(transient_periods), int(section_periods), int(samples_per_period)
    atol = np.concatenate([np.full(n, atol_m), np.full(n, atol_m * W)])

    def run_window(t0_s, x0, v0, n_transient=n_t):
        """The transient of ``n_transient`` periods from (x0, v0) at t0_s (a whole number of
        periods) and the section window after it: t_eval, the integration, the output, its
        scale, the section."""
        t_ev = t0_s + n_transient * T + np.arange(n_s * sp + 1) * (T / sp)
        rr = integrate_with_events(system, (t0_s, float(t_ev[-1])), x0, v0, edges, W,
                                   t_eval_s=t_ev, rtol=rtol, atol=atol, max_step_s=T / sp)
        yy = c_out @ rr.x_m
        sc = max(float(np.ptp(yy)), 1e-12)
        section = np.vstack([rr.x_m[:, ::sp], rr.v_m_s[:, ::sp] / W]).T
        return t_ev, rr, yy, sc, (section - section.mean(axis=0)) / sc + 1.0  # fixed: |P| ≈ 1

    def step(t_s, yy, duration_s):
        rr = integrate_with_events(system, (t_s, t_s + duration_s), yy[:n], yy[n:], edges,
                                   W, t_eval_s=np.array([t_s + duration_s]), rtol=rtol,
                                   atol=atol, max_step_s=T / sp)
        return np.concatenate(rr.final_state)

    def classify(t_ev, rr, yy, sc, pts):
        lyapunov, check = section_lyapunov(step, np.concatenate([rr.x_m[:, -1], rr.v_m_s[:, -1]]),
                                           T, int(lyapunov_periods), 1e-6, float(t_ev[-1]),
                                           np.concatenate([np.full(n, sc), np.full(n, sc * W)]),
                                           lyapunov_max_periods)
        return classify_section(pts, max_period, periodic_tol, lyapunov, T,
                                spectral_lines(t_ev[:-1], yy[:-1], W, max_period=max_period),
                                check), lyapunov

    window = run_window(0.0, x0_m, v0_m_s)
    state, lyapunov = classify(*window)
    if state.kind == "not settled" and settle:  # one more transient (solvers.steady_state)
        r = window[1]
        window, state = settle_again(
            state, lyapunov, window, np.concatenate([r.x_m[:, -1], r.v_m_s[:, -1]]), T, n_t,
            lambda t, yy, k: run_window(t, yy[:n], yy[n:], k), lambda w: classify(*w)[0],
            max_period, periodic_tol)
    t_eval, r, y, scale, pts = window
    hits = r.event_times_s[(r.event_times_s >= t_eval[0]) & (r.event_times_s <= t_eval[-1])]
    return EventSteadyState(W, state, float(np.ptp(y) / 2), float(np.mean(y[:-1])),
                            float(hits.size / n_s))
