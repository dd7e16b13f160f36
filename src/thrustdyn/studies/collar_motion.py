"""Forced motion of a collar on one bearing's force law by time integration through the law's
jumps: the steady state (periodic of period k, quasi-periodic, chaotic), its amplitude, its
lines and how long the collar spends off the loaded film.

    m·ẍ = F(x) − C(x)·ẋ − W + A₀·sin Ωt      (x the collar position from the direct side)

with F, C the bearing's film force and squeeze damping (bearing.curves.BearingCurves: F > 0
towards +x, W pushes the collar onto the direct side). A directed supply's side carries a film
only up to its dry end, where F jumps by that side's load (the film ends at a fold) and C drops
to zero; beyond both dry ends the collar floats in a dead band. Harmonic balance with an AFT
Jacobian cannot follow an orbit across such a jump (the residual is discontinuous in the
coefficients: Newton cycles), and a load inside the jump at the loaded film's end has no static
position at all (the film's end acts as a stop the collar lifts off when A₀ > W). Both are
integrated here, edge to edge: every dry end x_j is a terminal event of scipy's solve_ivp (the
integrator stops on it and restarts on the other piece, as solvers.event_integration does), and
where the forces on both sides of a jump point at it (below: F(x_j⁻) − W + A₀ sin Ωt > 0,
above: F(x_j⁺) − W + A₀ sin Ωt < 0) the collar slides on the jump (Filippov's convex
combination: x = x_j, ẋ = 0: it rests on the film's end) until one side's force turns, at
the root of A₀ sin Ωt = W − F(x_j±) (found in closed form). Sliding starts when the collar
meets such a jump slower than ``stick_velocity`` (the bounces off a preloaded film form a
Zeno sequence with contact times ∝ the impact speed; below that speed they are summed into
the rest). The steady state is read from the stroboscopic Poincaré set
(solvers.steady_state.classify_poincare_set) after a transient, with the largest Lyapunov
exponent estimated (Benettin et al. 1980) only where the set is not periodic, chaos or a torus
established by two standard errors and a second window, and a state not settled after the
first window given one more transient and window (solvers.steady_state).

Assumed: one rigid collar of mass m (the rotor) held by that bearing alone, the quasi-static
film law of the tables (the pads' tilt and the meniscus follow the film instantly), the
excitation A₀ sin Ωt on the collar.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scipy.integrate import solve_ivp

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.solvers.steady_state import SteadyState, check_section_window, \
    classify_section, section_lyapunov, settle_again, spectral_lines
from thrustdyn.units import rad_s_to_hz


def law_jumps_m(curves) -> tuple[float, ...]:
    """Collar positions where the force law jumps: each side's dry end inside the float.

    Parameters
    ----------
    curves : BearingCurves

    Returns
    -------
    tuple of float
        Increasing positions [m] (empty when neither side is dry beyond its table).
    """
    from thrustdyn.bearing.force_law import law_jumps

    return tuple(j.position_m for j in law_jumps(curves))


class ResampledLaw:
    """F(x), C(x) of a BearingCurves resampled on ``n_nodes`` equispaced positions per piece
    between its jumps (law_jumps_m), interpolated linearly (value and slope tables each): the
    integrator evaluates the law ~10⁴ times per forcing period, and the tables' log-log
    interpolants cost ~100 µs a call. The linear interpolation's relative error is
    (Δx)²·|F''|/(8|F|) ≈ 1.5·(Δx/h)² at a film h (F ∝ h⁻²…h⁻³): ≤ 1e-5 for Δx ≤ h_min/400.

    Parameters
    ----------
    curves : BearingCurves
    n_nodes : int
        Nodes per piece (≥ 2).
    """

    def __init__(self, curves, n_nodes: int = 8000):
        if int(n_nodes) != n_nodes or n_nodes < 2:
            raise InputError("n_nodes", n_nodes, "must be an integer >= 2")
        self.curves = curves
        self.x_min_m, self.x_max_m = float(curves.x_min_m), float(curves.x_max_m)
        self.jumps_m = np.array([j for j in law_jumps_m(curves)
                                 if self.x_min_m < j < self.x_max_m])
        edges = np.concatenate([[self.x_min_m], self.jumps_m, [self.x_max_m]])
        self.pieces = []
        for a, b in zip(edges[:-1], edges[1:]):
            x = np.linspace(a, b, int(n_nodes))
            xi = x.copy()  # a jump's node is evaluated on this piece's side of it
            if a in self.jumps_m:
                xi[0] = a + 1e-9 * (b - a)
            if b in self.jumps_m:
                xi[-1] = b - 1e-9 * (b - a)
            F, dF = curves.force(xi)
            C, dC = curves.damping(xi)
            self.pieces.append((x, F, dF, C, dC))

        # pure-Python tables for the scalar path (the integrator's one sample per call)
        self._rows = [(float(x[0]), float(x[1] - x[0]), len(x) - 1,
                       np.column_stack([F, dF, C, dC]).tolist())
                      for x, F, dF, C, dC in self.pieces]
        self._jumps = [float(j) for j in self.jumps_m]

    def values(self, x: float) -> tuple[float, float, float, float]:
        """F [N], dF/dx [N/m], C [N·s/m], dC/dx [N·s/m²] at one position x [m] (held at the
        range's ends beyond it)."""
        x = min(max(float(x), self.x_min_m), self.x_max_m)
        k = 0
        for j in self._jumps:  # a jump's own position belongs to the piece below
            if x > j:
                k += 1
        a, h, n, rows = self._rows[k]
        u = (x - a) / h
        i = min(max(int(u), 0), n - 1)
        r = u - i
        lo, hi = rows[i], rows[i + 1]
        return (lo[0] + r * (hi[0] - lo[0]), lo[1] + r * (hi[1] - lo[1]),
                lo[2] + r * (hi[2] - lo[2]), lo[3] + r * (hi[3] - lo[3]))

    def force(self, x):
        """F [N] and dF/dx [N/m] at one position x [m]."""
        F, dF, _, _ = self.values(x)
        return F, dF

    def damping(self, x):
        """C [N·s/m] and dC/dx [N·s/m²] at one position x [m]."""
        _, _, C, dC = self.values(x)
        return C, dC


@dataclass(frozen=True)
class CollarOnLaw:
    """The collar on one bearing's law as a MechanicalSystem (module docstring):
    f(x, v) = −F(x) + C(x)·v, f_static = −W, f_exc = A₀, the law resampled (ResampledLaw).

    Attributes
    ----------
    curves : BearingCurves
    mass_kg : float
        m [kg].
    static_load_N : float
        W [N] (towards the direct side).
    excitation_N : float
        A₀ [N].
    n_dof : int
        1 (the collar's axial position).
    law : ResampledLaw
        Built from curves.
    """

    curves: object
    mass_kg: float
    static_load_N: float
    excitation_N: float
    n_dof: int = 1
    law: object = None

    def __post_init__(self):
        if self.law is None:
            object.__setattr__(self, "law", ResampledLaw(self.curves))

    @property
    def mass_matrix(self) -> np.ndarray:
        """[[m]] [kg]."""
        return np.array([[self.mass_kg]])

    @property
    def static_force(self) -> np.ndarray:
        """[−W] [N]."""
        return np.array([-self.static_load_N])

    @property
    def excitation(self) -> np.ndarray:
        """[A₀] [N]."""
        return np.array([self.excitation_N])

    def internal_force(self, x, v):
        """f = −F(x) + C(x)·v and its Jacobians at one sample (the MechanicalSystem protocol,
        N = 1).

        Parameters
        ----------
        x, v : numpy.ndarray
            (1, 1) position [m] and velocity [m/s].

        Returns
        -------
        f, df_dx, df_dv : numpy.ndarray
            (1, 1) [N], (1, 1, 1) [N/m], (1, 1, 1) [N·s/m].
        """
        # a trial stage of the integrator may step beyond the tables (a rejected step): the law
        # is held at its last value there; collar_steady_state refuses an accepted orbit
        # outside them
        F, dF, C, dC = self.law.values(float(np.ravel(x)[0]))
        vs = float(np.ravel(v)[0])
        return (np.array([[-F + C * vs]]), np.array([[[-dF + dC * vs]]]),
                np.array([[[C]]]))

    def gaps(self, x):
        """No gap is checked here: the law's own table bounds refuse a collar that leaves
        them (an InputError).

        Parameters
        ----------
        x : numpy.ndarray
            (1, N) positions [m].

        Returns
        -------
        numpy.ndarray
            Shape (0, N).
        """
        return np.zeros((0, np.shape(x)[1]))

    def band_edges(self, x):
        """Switching functions x − x_j, one per jump of the law (law_jumps_m).

        Parameters
        ----------
        x : numpy.ndarray
            (1, N) positions [m].

        Returns
        -------
        numpy.ndarray
            (m, N) [m].
        """
        jumps = np.asarray(law_jumps_m(self.curves), float)
        return np.asarray(x, float)[0][None, :] - jumps[:, None]


def _next_root(c: float, a: float, omega: float, t: float, sign: int) -> float:
    """The first time t' > t where c + a·sin Ωt' turns to the sign ``sign`` (inf: never)."""
    if a <= abs(c):
        return np.inf if np.sign(c) != sign and c != 0 else t
    base = np.arcsin(-c / a)  # c + a sin φ = 0 at φ = base and π − base
    phase = omega * t
    turn = 2 * np.pi  # one forcing cycle of phase [rad]
    best = np.inf
    for root in (base, np.pi - base):
        k = np.ceil((phase - root) / turn)
        for m in (k, k + 1):
            tr = (root + turn * m) / omega
            d = a * np.cos(omega * tr)  # the slope's sign at the root: +1 rising
            if tr > t and np.sign(d) == sign and tr < best:
                best = tr
    return float(best)


def integrate_collar(system: CollarOnLaw, t_span_s: tuple[float, float], x0_m: float,
                     v0_m_s: float, omega_rad_s: float, t_eval_s: np.ndarray,
                     rtol: float = 1e-8, atol: np.ndarray | None = None,
                     max_step_s: float = np.inf, stick_velocity_m_s: float = 0.0,
                     max_bounces: int = 200, max_events: int = 200_000,
                     method: str = "LSODA"):
    """Edge-to-edge integration with sliding on the jumps (module docstring).

    Parameters
    ----------
    system : CollarOnLaw
    t_span_s : tuple of float
        (t0, t1) [s].
    x0_m, v0_m_s : float
        Start [m], [m/s].
    omega_rad_s : float
        Ω [rad/s].
    t_eval_s : numpy.ndarray
        Increasing output times inside t_span_s [s].
    rtol, atol, max_step_s
        Of solve_ivp (atol per state: [m, m/s]).
    stick_velocity_m_s : float
        Impact speed on a jump below which the collar rests on it (if both sides push at it).
    max_bounces : int
        Consecutive bounces on a jump that holds the collar after which it rests on it (the
        Zeno sequence's tail summed: its bounce heights fall geometrically).
    max_events : int
        Largest number of edge crossings.
    method : str
        solve_ivp method ("LSODA" by default: the squeeze damping of a thin film makes the
        contact stiff, C/m of order 10⁵ 1/s; an implicit method gets the exact Jacobian).

    Returns
    -------
    x, v : numpy.ndarray
        At t_eval_s [m], [m/s].
    event_times_s : numpy.ndarray
        Times of the crossings and of the starts and ends of the rests [s].

    Raises
    ------
    ConvergenceError
        If solve_ivp fails or the crossings exceed max_events.
    """
    jumps = system.law.jumps_m
    m, W, A = system.mass_kg, system.static_load_N, system.excitation_N
    w = float(omega_rad_s)
    t0, t1 = (float(v) for v in t_span_s)
    te = np.asarray(t_eval_s, float)
    X, V = np.full(te.size, np.nan), np.full(te.size, np.nan)

    values = system.law.values
    sin = np.sin

    def rhs(t, y):  # internal_force's scalar path, without its arrays
        x, v = y
        F, _, C, _ = values(x)
        return [v, (F - C * v - W + A * sin(w * t)) / m]

    def jac(t, y):
        x, v = y
        _, dF, C, dC = values(x)
        return [[0.0, 1.0], [(dF - dC * v) / m, -C / m]]

    def side_force(j, below):
        x = jumps[j] * (1 - 1e-9) if below else jumps[j] * (1 + 1e-9)
        return float(system.law.force(x)[0])

    def event(j, direction):
        def g(t, y):
            return y[0] - jumps[j]
        g.terminal = True
        g.direction = direction
        return g

    t, y = t0, np.array([float(x0_m), float(v0_m_s)])
    side = np.where(y[0] > jumps, 1, -1)
    nudge = 0.1 * float(np.ravel(atol)[0]) if atol is not None else 1e-13
    events = []
    stuck, bounces = None, 0
    while t < t1:
        if stuck is not None:
            j = stuck
            # rest ends when the force below turns negative or the force above positive
            t_in = _next_root(side_force(j, True) - W, A, w, t, -1)
            t_out = _next_root(side_force(j, False) - W, A, w, t, +1)
            t_end = min(t_in, t_out, t1)
            hold = (te >= t) & (te <= t_end)
            X[hold], V[hold] = jumps[j], 0.0
            events.append(t_end)
            side[j] = -1 if t_in < t_out else 1
            t, y = t_end, np.array([jumps[j] + side[j] * nudge, 0.0])
            stuck = None
            # the first 1e-3 rad of phase after the release without events: the freed side's
            # force grows away from the jump from zero, and the collar starts on the jump
            free = min(t + 1e-3 / w, t1)
        else:
            free = t
        evs = [event(j, -int(side[j])) for j in range(jumps.size)]
        if free > t:
            sol = solve_ivp(rhs, (t, free), y, method=method, rtol=rtol, atol=atol,
                            max_step=max_step_s, dense_output=True,
                            **({} if method in ("DOP853", "RK45") else {"jac": jac}))
            inside = (te >= t) & (te <= free)
            if inside.any():
                X[inside], V[inside] = sol.sol(te[inside])
            t, y = free, np.asarray(sol.y, float)[:, -1]
            if t >= t1:
                break
        win = te[(te > t) & (te <= t1)]
        if win.size == 0:
            win = None
        try:
            sol = solve_ivp(rhs, (t, t1), y, method=method, t_eval=win, rtol=rtol, atol=atol,
                            max_step=max_step_s, events=evs or None,
                            **({} if method in ("DOP853", "RK45") else {"jac": jac}))
        except ValueError:  # LSODA's dense output failed to bracket an event: explicit RK
            sol = solve_ivp(rhs, (t, t1), y, method="DOP853", t_eval=win, rtol=rtol,
                            atol=atol, max_step=max_step_s, events=evs or None)
        if sol.status == -1:
            raise ConvergenceError("collar integration", t, t1, len(events), sol.message)
        st = np.asarray(sol.t, float).ravel()
        if st.size and win is not None:
            sy = np.asarray(sol.y, float).reshape(2, -1)
            idx = np.searchsorted(te, st)
            X[idx], V[idx] = sy[0], sy[1]
        if sol.status == 0:
            break
        t_hit, j = min((sol.t_events[i][0], i) for i in range(jumps.size)
                       if sol.t_events[i].size)
        y = sol.y_events[j][0].copy()
        y[0] = jumps[j]
        t = float(t_hit)
        events.append(t)
        if len(events) > max_events:
            raise ConvergenceError("collar integration crossings", len(events), max_events,
                                   len(events), "too many crossings of the law's jumps")
        below = side_force(j, True) - W + A * np.sin(w * t)
        above = side_force(j, False) - W + A * np.sin(w * t)
        holding = below > 0 > above
        bounces = bounces + 1 if holding else 0
        if holding and (abs(y[1]) <= stick_velocity_m_s or bounces > max_bounces):
            stuck, bounces = j, 0
        else:
            side[j] = -side[j]
            # restart a hair (nudge_m, below the position tolerance) on the new side: an
            # event function that starts at zero can be bracketed wrongly by dense output
            y[0] = jumps[j] + side[j] * nudge
    return X, V, np.asarray(events)


@dataclass(frozen=True)
class CollarSteadyState:
    """The steady state reached by the forced collar at one excitation frequency.

    Attributes
    ----------
    frequency_Hz : float
        Ω/2π [Hz].
    state : SteadyState
        Kind (periodic / quasi-periodic / chaotic), period k in forcing periods, Lyapunov
        exponent [1/s] (nan where the set is periodic: not needed), lines of the collar
        displacement [m].
    amplitude_m : float
        Half the peak-to-peak collar displacement over the section window [m].
    mean_m : float
        Mean collar position [m].
    off_film_fraction : float
        Share of the window the collar spends beyond the loaded (direct) film's dry end [-]
        (0 without a dry end).
    crossings_per_period : float
        Crossings of the law's jumps (and starts and ends of rests on them) per forcing period
        over the window.
    contact_intervals : tuple of (float, float)
        The intervals of the window's last forcing period in which the collar is on the
        loaded film (at or inside its dry end), each (start, end) as fractions of the period
        from its start [-], bounded by the located band-edge events; ((0, 1),) without a dry
        end or where it is never crossed inside the film.
    """

    frequency_Hz: float
    state: SteadyState
    amplitude_m: float
    mean_m: float
    off_film_fraction: float
    crossings_per_period: float
    contact_intervals: tuple = ((0.0, 1.0),)


def collar_steady_state(curves, mass_kg: float, static_load_N: float, excitation_N: float,
                        omega_rad_s: float, start_m: float, transient_periods: int = 60,
                        section_periods: int = 24, max_period: int = 4,
                        samples_per_period: int = 32, periodic_tol: float = 1e-4,
                        lyapunov_periods: int = 20, rtol: float = 1e-8,
                        atol_m: float = 1e-12, stick: float = 1e-4,
                        start_velocity_m_s: float = 0.0,
                        lyapunov_max_periods: int | None = None,
                        settle: bool = True) -> CollarSteadyState:
    """Integrate the forced collar from rest at ``start_m`` and classify its steady state.

    Parameters
    ----------
    curves : BearingCurves
        The bearing's law (its dry ends are the events).
    mass_kg, static_load_N, excitation_N : float
        m [kg] > 0, W [N] > 0, A₀ [N] ≥ 0.
    omega_rad_s : float
        Ω [rad/s] > 0.
    start_m : float
        Start position (at rest, at t = 0) [m].
    transient_periods : int
        Forcing periods left out before the section.
    section_periods : int
        Periods of the section window; at least 4·``max_period`` (the classifier's
        window), else an InputError.
    max_period : int
        Largest period k told apart (≥ 1).
    samples_per_period : int
        Output samples per period (the spectrum's).
    periodic_tol : float
        Relative tolerance of the periodicity test on the section.
    lyapunov_periods : int
        Renormalisation intervals of the Lyapunov estimate (one forcing period each), used
        only when the section is not periodic. With ``lyapunov_max_periods`` it is the first
        round's window of an estimate extended until its halves agree.
    lyapunov_max_periods : int, optional
        The extended estimate's largest window [forcing periods], each round after a lead-in
        as long as its window (solvers.steady_state.lyapunov_estimate); None: the fixed
        window of ``lyapunov_periods`` from the section's end.
    rtol, atol_m : float
        Integrator tolerances (atol on positions [m]; velocities get atol_m·Ω).
    stick : float
        The rest speed on a jump, over the excitation's velocity scale A₀/(mΩ) [-].
    start_velocity_m_s : float
        Start velocity at t = 0 [m/s] (0: at rest).
    settle : bool
        A state not settled after the first window gets one more transient and window, kept
        if that window is periodic (solvers.steady_state, "A motion still settling").

    Returns
    -------
    CollarSteadyState

    Raises
    ------
    InputError
        For a non-positive mass, load or frequency, or a window too short to resolve
        ``max_period`` (the classifier's check), or an orbit leaving the law's tables.
    ConvergenceError
        If the integrator fails.
    """
    for name, value in (("mass_kg", mass_kg), ("static_load_N", static_load_N),
                        ("omega_rad_s", omega_rad_s)):
        if not value > 0:
            raise InputError(name, value, "must be > 0")
    check_section_window(max_period, section_periods)
    system = CollarOnLaw(curves, float(mass_kg), float(static_load_N), float(excitation_N))
    W = float(omega_rad_s)
    T = 2 * np.pi / W
    n_t, n_s = int(transient_periods), int(section_periods)
    atol = np.array([atol_m, atol_m * W])
    stick_v = stick * float(excitation_N) / (float(mass_kg) * W)

    def run_window(t0_s, x0, v0, n_transient=n_t):
        """The transient of ``n_transient`` periods from (x0, v0) at t0_s (a whole number of
        periods) and the section window after it: t_eval, x, v, event times, section points."""
        t_ev = (t0_s + n_transient * T
                + np.arange(n_s * samples_per_period + 1) * (T / samples_per_period))
        xs, vs, ev = integrate_collar(system, (t0_s, t_ev[-1]), x0, v0, W, t_ev, rtol=rtol,
                                      atol=atol, max_step_s=T / samples_per_period,
                                      stick_velocity_m_s=stick_v)
        lo, hi = curves.x_min_m, curves.x_max_m
        if xs.min() < lo or xs.max() > hi:
            raise InputError("start_m", start_m, f"the orbit leaves the law's tables "
                             f"[{lo:.6g}, {hi:.6g}] m at {omega_rad_s:g} rad/s (reached "
                             f"[{xs.min():.6g}, {xs.max():.6g}] m)")
        section = np.column_stack([xs[::samples_per_period], vs[::samples_per_period] / W])
        sc = max(float(np.ptp(xs)), 1e-12)
        return t_ev, xs, vs, ev, sc, (section - section.mean(axis=0)) / sc + 1.0

    def step(t_s, y, duration_s):
        xs, vs, _ = integrate_collar(system, (t_s, t_s + duration_s), y[0], y[1], W,
                                     np.array([t_s + duration_s]), rtol=rtol, atol=atol,
                                     max_step_s=T / samples_per_period,
                                     stick_velocity_m_s=stick_v)
        return np.array([xs[-1], vs[-1]])

    def classify(t_ev, xs, vs, _events, sc, pts):
        lyapunov, check = section_lyapunov(step, np.array([xs[-1], vs[-1]]), T,
                                           int(lyapunov_periods), 1e-6, float(t_ev[-1]),
                                           np.array([sc, sc * W]), lyapunov_max_periods)
        return classify_section(pts, max_period, periodic_tol, lyapunov, T,
                                spectral_lines(t_ev[:-1], xs[:-1], W, max_period=max_period),
                                check), lyapunov

    window = run_window(0.0, float(start_m), float(start_velocity_m_s))
    state, lyapunov = classify(*window)
    if state.kind == "not settled" and settle:  # one more transient (solvers.steady_state)
        x, v = window[1], window[2]
        window, state = settle_again(
            state, lyapunov, window, np.array([x[-1], v[-1]]), T, n_t,
            lambda t, y, k: run_window(t, float(y[0]), float(y[1]), k),
            lambda w: classify(*w)[0], max_period, periodic_tol)
    t_eval, x, v, event_times, scale, pts = window
    jumps = law_jumps_m(curves)
    end = float(curves.direct.position_m[-1]) if curves.direct.dry_beyond else None
    off = 0.0 if end is None else float(np.mean(x[:-1] > end))
    window = (t_eval[0], t_eval[-1])
    hits = event_times[(event_times >= window[0]) & (event_times <= window[1])]
    contact = ((0.0, 1.0),) if end is None else _contact_intervals(
        t_eval, x, event_times, end, T)
    return CollarSteadyState(float(rad_s_to_hz(W)), state, float(np.ptp(x) / 2),
                             float(np.mean(x[:-1])), off,
                             float(hits.size / n_s) if jumps else 0.0, contact)


def _contact_intervals(t_s: np.ndarray, x_m: np.ndarray, event_times_s: np.ndarray,
                       end_m: float, period_s: float) -> tuple:
    """The intervals of the last forcing period on the loaded film (x ≤ its dry end), as
    fractions of the period: the located events split the period, and each piece is on or
    off the film as the sampled position at its middle says (no piece straddles a crossing)."""
    t1 = float(t_s[-1])
    t0 = t1 - float(period_s)
    cuts = np.concatenate([[t0], np.sort(event_times_s[(event_times_s > t0)
                                                       & (event_times_s < t1)]), [t1]])
    on = np.interp(0.5 * (cuts[:-1] + cuts[1:]), t_s, x_m) <= end_m
    out = []
    for a, b, o in zip(cuts[:-1], cuts[1:], on):
        if not o:
            continue
        fa, fb = (a - t0) / period_s, (b - t0) / period_s
        if out and abs(out[-1][1] - fa) <= 1e-12:  # an event inside the film (a rest): one
            out[-1] = (out[-1][0], fb)
        else:
            out.append((fa, fb))
    return tuple((float(a), float(b)) for a, b in out)
