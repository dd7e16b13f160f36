"""Time integration through a clearance: the band edges located as events, contact intervals.

A force law with a dead band (or a unilateral contact) is smooth inside each piece and has a kink
where the state crosses a band edge. An integrator whose steps straddle a kink loses its order
and its error estimate; stopping exactly on each edge and restarting keeps each step on one piece
(Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.6, discontinuous right-hand sides).

The equation is the MechanicalSystem's, M·x'' + f(x, x') = f_s + f_e·sin ωt + f_c·cos ωt. The edges
are given by switching functions e_i(x) (shape (m, N) for (n, N) positions): piece i is in
contact where e_i > 0. Each e_i is an event of scipy's solve_ivp, with the direction that leaves
the current side (so a restart on an edge never finds the edge it stands on again).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.solvers.system import (
    MechanicalSystem, excitation_cos, excitation_sin, first_order_dofs,
)


@dataclass(frozen=True)
class ContactInterval:
    """One stay on the contact side (e_i > 0) of a band edge.

    Attributes
    ----------
    edge : int
        Index i of the switching function.
    start_s, end_s : float
        Entry and exit times [s] (the integration's start or end when it began or ended in
        contact).
    """

    edge: int
    start_s: float
    end_s: float

    @property
    def duration_s(self) -> float:
        """end_s − start_s [s]."""
        return self.end_s - self.start_s


@dataclass(frozen=True)
class EventResponse:
    """A response integrated edge to edge.

    Attributes
    ----------
    t_s : numpy.ndarray
        (N,) output times [s].
    x_m, v_m_s : numpy.ndarray
        (n, N) positions [m] and velocities [m/s].
    event_times_s : numpy.ndarray
        Times of every edge crossing [s], increasing.
    event_edges : numpy.ndarray
        (len event_times_s,) the edge index of each crossing.
    event_directions : numpy.ndarray
        +1 entering contact, −1 leaving it.
    contact_intervals : tuple of ContactInterval
        Every stay in contact, in order of entry.
    """

    t_s: np.ndarray
    x_m: np.ndarray
    v_m_s: np.ndarray
    event_times_s: np.ndarray
    event_edges: np.ndarray
    event_directions: np.ndarray
    contact_intervals: tuple

    @property
    def final_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, v) at the last output time."""
        return self.x_m[:, -1].copy(), self.v_m_s[:, -1].copy()


def integrate_with_events(system: MechanicalSystem, t_span_s: tuple[float, float],
                          x0_m: np.ndarray, v0_m_s: np.ndarray,
                          band_edges: Callable[[np.ndarray], np.ndarray],
                          omega_rad_s: float = 0.0, t_eval_s: np.ndarray | None = None,
                          rtol: float = 1e-10, atol: float = 1e-13,
                          max_step_s: float = np.inf, max_events: int = 1_000_000,
                          method: str = "DOP853") -> EventResponse:
    """Integrate M·x'' + f(x, x') = f_s + f_e sin ωt + f_c cos ωt, stopping on every band edge.

    Parameters
    ----------
    system : MechanicalSystem
    t_span_s : tuple of float
        (t0, t1) [s], t1 > t0.
    x0_m, v0_m_s : numpy.ndarray
        (n,) initial positions [m] and velocities [m/s].
    band_edges : callable
        e(x) -> (m, N) switching values for (n, N) positions (contact where > 0), continuous
        in x.
    omega_rad_s : float
        Excitation frequency ω [rad/s] (0: the excitation is a constant f_c).
    t_eval_s : numpy.ndarray, optional
        Output times [s] inside t_span_s (default: the integrator's own steps).
    rtol, atol : float
        Tolerances of solve_ivp (atol in the units of the state).
    max_step_s : float
        Largest step [s].
    max_events : int
        Largest number of edge crossings (a guard against chattering).
    method : str
        solve_ivp method (an explicit Runge–Kutta method: DOP853 or RK45).

    Returns
    -------
    EventResponse

    Raises
    ------
    InputError
        For t1 ≤ t0 or initial states of the wrong shape.
    ConvergenceError
        If solve_ivp fails or more than max_events crossings occur.
    """
    t0, t1 = (float(v) for v in t_span_s)
    if not t1 > t0:
        raise InputError("t_span_s", t_span_s, "must be increasing")
    n = int(system.n_dof)
    x0 = np.asarray(x0_m, float).reshape(-1)
    v0 = np.asarray(v0_m_s, float).reshape(-1)
    if x0.size != n or v0.size != n:
        raise InputError("x0_m", x0_m, f"initial positions and velocities must have {n} entries")
    if first_order_dofs(system) is not None:
        raise InputError("system", type(system).__name__, "event integration takes second-order "
                         "systems only (this one declares first_order_dofs: use "
                         "solvers.time_integration.integrate)")
    Minv = np.linalg.inv(np.asarray(system.mass_matrix, float).reshape(n, n))
    fs = np.asarray(system.static_force, float).reshape(n)
    fe = excitation_sin(system)
    fc = excitation_cos(system)
    w = float(omega_rad_s)

    def rhs(t, y):
        f, _, _ = system.internal_force(y[:n, None], y[n:, None])
        acc = Minv @ (fs + fe * np.sin(w * t) + fc * np.cos(w * t) - f[:, 0])
        return np.concatenate([y[n:], acc])

    def edges(y):
        return np.asarray(band_edges(y[:n, None]), float)[:, 0]

    e0 = edges(np.concatenate([x0, v0]))
    m = e0.size
    side = np.where(e0 > 0, 1, -1)  # on an edge at the start: counted outside contact

    def event(i):
        def g(t, y):
            return edges(y)[i]
        g.terminal = True
        g.direction = -side[i]
        return g

    t_eval = None if t_eval_s is None else np.asarray(t_eval_s, float)
    ts, ys = [], []
    ev_t, ev_i, ev_d = [], [], []
    entered = {i: t0 for i in range(m) if side[i] > 0}
    intervals = []
    t, y = t0, np.concatenate([x0, v0])
    while True:
        te = None
        if t_eval is not None:
            te = t_eval[(t_eval >= t) & (t_eval <= t1)]
        sol = solve_ivp(rhs, (t, t1), y, method=method, t_eval=te, rtol=rtol, atol=atol,
                        max_step=max_step_s, events=[event(i) for i in range(m)] or None)
        if sol.status == -1:
            raise ConvergenceError("event integration", t, t1, len(ev_t), sol.message)
        st = np.asarray(sol.t, float).ravel()
        if st.size:
            sy = np.asarray(sol.y, float).reshape(2 * n, -1)
            keep = np.ones(st.size, bool)
            if ts and ts[-1].size and st[0] == ts[-1][-1]:
                keep[0] = False  # the restart point is already stored
            ts.append(st[keep])
            ys.append(sy[:, keep])
        if sol.status == 0:
            break
        hits = [(sol.t_events[i][0], i) for i in range(m) if sol.t_events[i].size]
        t_hit, i_hit = min(hits)
        y = sol.y_events[i_hit][0].copy()
        direction = -int(side[i_hit])
        ev_t.append(t_hit)
        ev_i.append(i_hit)
        ev_d.append(direction)
        if direction > 0:
            entered[i_hit] = t_hit
        else:
            intervals.append(ContactInterval(i_hit, entered.pop(i_hit, t0), t_hit))
        side[i_hit] = direction
        t = t_hit
        if len(ev_t) > max_events:
            raise ConvergenceError("event integration crossings", len(ev_t), max_events, len(ev_t),
                                   "too many band-edge crossings (chattering?)")
        if t >= t1:
            break
    for i, start in entered.items():
        intervals.append(ContactInterval(i, start, t1))
    intervals.sort(key=lambda c: (c.start_s, c.edge))
    T = np.concatenate(ts) if ts else np.empty(0)
    Y = np.concatenate(ys, axis=1) if ys else np.empty((2 * n, 0))
    return EventResponse(t_s=T, x_m=Y[:n], v_m_s=Y[n:], event_times_s=np.asarray(ev_t),
                         event_edges=np.asarray(ev_i, int), event_directions=np.asarray(ev_d, int),
                         contact_intervals=tuple(intervals))


def event_flow(system: MechanicalSystem, band_edges: Callable, omega_rad_s: float = 0.0,
               rtol: float = 1e-10, atol: float = 1e-13) -> Callable:
    """The flow map (t, x, v, duration) -> (x, v) of integrate_with_events (for Poincaré maps
    and Lyapunov estimates).

    Parameters
    ----------
    system, band_edges, omega_rad_s, rtol, atol
        As in integrate_with_events.

    Returns
    -------
    callable
        step(t_s, y, duration_s) -> y at t_s + duration_s, y = [x; v] of shape (2n,).
    """
    n = int(system.n_dof)

    def step(t_s, y, duration_s):
        r = integrate_with_events(system, (t_s, t_s + duration_s), y[:n], y[n:], band_edges,
                                  omega_rad_s, t_eval_s=np.array([t_s + duration_s]),
                                  rtol=rtol, atol=atol)
        return np.concatenate(r.final_state)

    return step
