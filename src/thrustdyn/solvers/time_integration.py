"""Time integration of a MechanicalSystem with scipy's solve_ivp: LSODA (default; Adams, switching
to BDF where the problem is stiff), Radau IIA or BDF, all three with the analytic Jacobian, or
the explicit Runge–Kutta DOP853 / RK45; or the trapezoidal rule over windows of steps solved at
once on the vectorised force laws, with Richardson error control ("Trapezoidal",
solvers/trapezoidal.py: a window costs a few vectorised calls instead of one call per step).

    M·x'' + f(x, x') = f_s(t) + f_e·e(t) + f_c·e_c(t)

State y = (x, x'). The films make the system stiff (an overdamped squeeze mode, time scale
C/k far below the excitation period): the implicit methods step at the accuracy the excitation
and the load law need, with the Jacobian ∂y'/∂y = [[0, I], [−M⁻¹·∂f/∂x, −M⁻¹·∂f/∂x']] that the
system's force law returns anyway; an explicit Runge–Kutta is held to the fast film time scale
by stability. Time laws: the static load (a trapezoid: ramp up, hold, ramp down), applied
through the system's LoadControlled methods when it has them (solvers/system.py), else as a
factor on f_static; the excitation e(t) = a(t)·sin φ(t) (constant sine, or a linear sweep with
φ = ∫ω dt), and with the system's optional cosine vector f_c (solvers/system.py) e_c(t) =
a(t)·cos φ(t), the excitation's ``cosine(t)``. A terminal event stops the run with FilmClosureError when a gap would close.
The integrators are a registry, INTEGRATORS (name -> Integrator, each a function of one
IntegrationProblem that integrate() prepares); METHODS is its tuple of names.
A stepped-sine sweep (up, then down, the state carried from step to step) gives the steady
amplitude per frequency: an independent frequency response for the harmonic-balance results.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np
from scipy.integrate import solve_ivp

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError
from thrustdyn.solvers.linear import linear_modes_at
from thrustdyn.solvers.static import static_equilibrium
from thrustdyn.solvers.system import (
    MechanicalSystem, excitation_cos, excitation_sin, film_thicknesses, first_order_dofs, has_films,
    internal_force_values, is_load_controlled, static_load_N,
)
from thrustdyn.solvers.trapezoidal import trapezoidal_windows

if TYPE_CHECKING:  # imported in to_dataset: a task that makes no Dataset never loads xarray
    import xarray as xr

# METHODS, IMPLICIT_METHODS: defined after the registry INTEGRATORS (end of the module).

TIME_LAW_MEMBERS: dict[str, str] = {
    "rate": "load law: rate(t) -> dL/dt [N/s] (default 0)",
    "load_and_rate": "load law: load_and_rate(t) -> (L [N], dL/dt [N/s]) on an array of times "
                     "in one pass (default: the law and its rate called apart)",
    "knots_s": "load law: times [s] where the law has a kink; the Trapezoidal windows end "
               "there (default none)",
    "cosine": "excitation: cosine(t) -> e_c(t) [-], the factor on f_c (needed when the system "
              "declares excitation_cos)",
    "samples": "at-load view: samples(columns) -> the view on those of its samples (default: "
               "the system's at_load on them)",
}
"""The optional members of the time laws (a load law is any callable L(t) [N], an excitation
any callable e(t) [-]) and of a LoadControlledSystem's at-load views, read through
:func:`time_law_member` (one place, as solvers.system reads a system's)."""


def time_law_member(law, name: str):
    """The optional member ``name`` of a time law or at-load view, None when it has none.

    Parameters
    ----------
    law : object
        A load law, an excitation or an at-load view.
    name : str
        A key of :data:`TIME_LAW_MEMBERS`.

    Returns
    -------
    object or None

    Raises
    ------
    KeyError
        For a name that is not an optional member (a typo).
    """
    if name not in TIME_LAW_MEMBERS:
        raise KeyError(f"{name!r} is not an optional time-law member (TIME_LAW_MEMBERS)")
    return getattr(law, name, None)


@dataclass(frozen=True)
class TrapezoidLoad:
    """Static load law: base → base + level (ramp up) → hold → ramp down to base.

    Attributes
    ----------
    level_N : float
        Load added at the top of the trapezoid [N].
    t_start_s : float
        Start of the ramp up [s].
    ramp_up_s, hold_s, ramp_down_s : float
        Durations of the ramp up, the hold at the top and the ramp down [s] (≥ 0).
    base_N : float
        Load before and after [N].
    """

    level_N: float
    t_start_s: float = 0.0
    ramp_up_s: float = 1.0
    hold_s: float = 1.0
    ramp_down_s: float = 1.0
    base_N: float = 0.0

    def __post_init__(self):
        for name in ("ramp_up_s", "hold_s", "ramp_down_s"):
            if not getattr(self, name) >= 0:
                raise InputError(name, getattr(self, name), "must be >= 0")

    def _knots(self):
        t1 = self.t_start_s + self.ramp_up_s
        t2 = t1 + self.hold_s
        return np.array([self.t_start_s, t1, t2, t2 + self.ramp_down_s]), np.array([0.0, 1.0, 1.0, 0.0])

    def _shape(self, t):
        tk, sk = self._knots()
        t = np.asarray(t, float)
        s = np.interp(t, tk, sk, left=0.0, right=0.0)
        rate = np.zeros_like(s)
        if self.ramp_up_s > 0:
            rate = np.where((t > tk[0]) & (t < tk[1]), 1.0 / self.ramp_up_s, rate)
        if self.ramp_down_s > 0:
            rate = np.where((t > tk[2]) & (t < tk[3]), -1.0 / self.ramp_down_s, rate)
        return s, rate

    def _scalar_shape(self, t: float):
        """_shape at one time, in plain arithmetic (the integrator's per-call path)."""
        t0 = self.t_start_s
        t1 = t0 + self.ramp_up_s
        t2 = t1 + self.hold_s
        t3 = t2 + self.ramp_down_s
        if t <= t0 or t >= t3:
            return 0.0, 0.0
        if t < t1:
            return (t - t0) / self.ramp_up_s, 1.0 / self.ramp_up_s
        if t <= t2:
            return 1.0, 0.0
        return (t3 - t) / self.ramp_down_s, -1.0 / self.ramp_down_s

    def __call__(self, t) -> float:
        """Load [N] at time t [s]."""
        if isinstance(t, float):
            return self.base_N + self.level_N * self._scalar_shape(t)[0]
        s, _ = self._shape(t)
        return self.base_N + self.level_N * s

    def rate(self, t) -> float:
        """dLoad/dt [N/s]."""
        if isinstance(t, float):
            return self.level_N * self._scalar_shape(t)[1]
        return self.level_N * self._shape(t)[1]

    def load_and_rate(self, t):
        """The load and its rate at times t in one pass.

        Parameters
        ----------
        t : numpy.ndarray
            Times [s].

        Returns
        -------
        load, rate : numpy.ndarray
            Load [N] and dLoad/dt [N/s] at t, of the shape of t.
        """
        s, rate = self._shape(t)
        return self.base_N + self.level_N * s, self.level_N * rate

    @property
    def end_s(self) -> float:
        return self.t_start_s + self.ramp_up_s + self.hold_s + self.ramp_down_s

    @property
    def knots_s(self) -> tuple[float, ...]:
        """Times where the load's rate jumps [s] (start, top, end of the hold, end): the
        trapezoidal integrator ends its windows there."""
        return tuple(float(t) for t in self._knots()[0])


@dataclass(frozen=True)
class SineExcitation:
    """e(t) = amplitude_factor·sin(ω t): the factor on the system's f_exc at a fixed frequency.

    Attributes
    ----------
    omega_rad_s : float
        ω [rad/s].
    amplitude_factor : float
        Factor on f_exc [-].
    """

    omega_rad_s: float
    amplitude_factor: float = 1.0

    def __call__(self, t):
        return self.amplitude_factor * np.sin(self.omega_rad_s * t)

    def cosine(self, t):
        """e_c(t) = amplitude_factor·cos(ω t): the factor on the system's f_cos."""
        return self.amplitude_factor * np.cos(self.omega_rad_s * t)

    def omega(self, t):
        return self.omega_rad_s + 0.0 * np.asarray(t, float)


@dataclass(frozen=True)
class LinearSweep:
    """Linear frequency sweep e(t) = sin φ(t), ω(t) = ω0 + (ω1 − ω0)·t/T (clamped after T),
    φ = ∫ω dt.

    Attributes
    ----------
    omega_start_rad_s, omega_end_rad_s : float
        ω0 and ω1 [rad/s].
    duration_s : float
        T [s].
    """

    omega_start_rad_s: float
    omega_end_rad_s: float
    duration_s: float

    def omega(self, t):
        t = np.clip(np.asarray(t, float), 0, self.duration_s)
        return self.omega_start_rad_s + (self.omega_end_rad_s - self.omega_start_rad_s) * t / self.duration_s

    def phase(self, t):
        """φ(t) = ∫ω dt [rad]."""
        t = np.asarray(t, float)
        tc = np.clip(t, 0, self.duration_s)
        w0, w1, T = self.omega_start_rad_s, self.omega_end_rad_s, self.duration_s
        return w0 * tc + 0.5 * (w1 - w0) * tc**2 / T + w1 * (t - tc)

    def __call__(self, t):
        return np.sin(self.phase(t))

    def cosine(self, t):
        """cos φ(t): the factor on the system's f_cos."""
        return np.cos(self.phase(t))


@dataclass(frozen=True)
class TimeResponse:
    """Time series of an integration.

    Attributes
    ----------
    t_s : numpy.ndarray
        Times [s].
    x_m : numpy.ndarray
        (n, n_t) positions [m].
    v_m_s : numpy.ndarray
        (n, n_t) velocities [m/s].
    load_N : numpy.ndarray
        Static load at each time [N].
    excitation : numpy.ndarray
        e(t), the factor on f_exc [-].
    min_gap_m : numpy.ndarray
        Smallest gap (solver margin) at each time [m].
    n_rhs : int
        Right-hand-side evaluations (Trapezoidal: samples evaluated, a window's in one
        vectorised call).
    method : str
        The integrator's name (a key of INTEGRATORS).
    min_film_m : numpy.ndarray or None
        Smallest film at each time [m] (``system.films`` if any, else the gaps).
    """

    t_s: np.ndarray
    x_m: np.ndarray
    """(n, n_t)"""
    v_m_s: np.ndarray
    load_N: np.ndarray
    excitation: np.ndarray
    """e(t) (the factor on f_e)."""
    min_gap_m: np.ndarray
    """Smallest gap (solver margin) at each time [m]."""
    n_rhs: int
    method: str
    min_film_m: np.ndarray | None = None
    """Smallest film at each time [m] (``system.films`` if any, else the gaps)."""

    def envelope(self, period_s: float, dof: int = 0, detrend: bool = True):
        """Peak-to-peak per excitation cycle: (cycle mid times, max − min) of x_dof
        (cycle_envelope; detrend removes each cycle's drift)."""
        return cycle_envelope(self.t_s, self.x_m[dof], period_s, detrend=detrend)

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        n = self.x_m.shape[0]
        return xr.Dataset(
            {"x": (("dof", "time"), self.x_m, {"units": "m"}),
             "v": (("dof", "time"), self.v_m_s, {"units": "m/s"}),
             "static_load": ("time", self.load_N, {"units": "N"}),
             "excitation_factor": ("time", self.excitation, {"units": "1"}),
             "min_gap": ("time", self.min_gap_m, {"units": "m"}),
             "min_film": ("time", self.min_gap_m if self.min_film_m is None else self.min_film_m,
                          {"units": "m"})},
            coords={"time": ("time", self.t_s, {"units": "s"}), "dof": np.arange(n)},
            attrs={"method": self.method, "n_rhs": self.n_rhs,
                   "min_film_is_min_gap": self.min_film_m is None},
        )

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "TimeResponse":
        """The response a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        ``min_film_m`` is None when the Dataset says its ``min_film`` is the gaps
        (``min_film_is_min_gap``: a system without films).

        Parameters
        ----------
        ds : xarray.Dataset
            TimeResponse.to_dataset() form (extra variables, such as a stage's envelope, are
            ignored).

        Returns
        -------
        TimeResponse
        """
        def values(name):
            return np.asarray(ds[name].values, dtype=float)

        films_are_gaps = bool(ds.attrs.get("min_film_is_min_gap", False))
        return cls(t_s=values("time"), x_m=values("x"), v_m_s=values("v"),
                   load_N=values("static_load"), excitation=values("excitation_factor"),
                   min_gap_m=values("min_gap"), n_rhs=int(ds.attrs["n_rhs"]),
                   method=str(ds.attrs["method"]),
                   min_film_m=None if films_are_gaps else values("min_film"))


def cycle_envelope(t, x, period_s, detrend: bool = True):
    """Peak-to-peak of x over consecutive cycles of length period_s.

    detrend (default): remove, per cycle, the straight line through x at the cycle's two ends
    (interpolated there), i.e. the drift of a slowly moving mean (a load ramp), so the value
    is the oscillation's peak-to-peak, as an AC-coupled probe would read it; exact for a
    periodic signal plus a linear drift, to the interpolation error O((ω·Δt)²).

    Parameters
    ----------
    t : numpy.ndarray
        Times [s], increasing.
    x : numpy.ndarray
        Signal at those times (e.g. a position [m]).
    period_s : float
        Cycle length [s].
    detrend : bool
        Remove each cycle's linear drift.

    Returns
    -------
    t_mid : numpy.ndarray
        Mid time of each complete cycle [s].
    peak_to_peak : numpy.ndarray
        max − min of each cycle (unit of x).
    """
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    T = float(period_s)
    k = np.floor((t - t[0]) / T).astype(int)
    nfull = int(k.max())  # the last, incomplete cycle is dropped
    mids, p2p = [], []
    for c in range(nfull):
        sel = k == c
        if sel.sum() >= 3:
            xs = x[sel]
            if detrend:
                ta, tb = t[0] + c * T, t[0] + (c + 1) * T
                xa, xb = np.interp([ta, tb], t, x)
                xs = np.append(xs, xb) - (xa + (xb - xa) * (np.append(t[sel], tb) - ta) / T)
            mids.append(t[0] + (c + 0.5) * T)
            p2p.append(xs.max() - xs.min())
    return np.array(mids), np.array(p2p)


def integrate(system: MechanicalSystem, t_span: tuple[float, float], excitation: Callable | None = None,
              load_law: Callable | None = None, x0: np.ndarray | None = None,
              v0: np.ndarray | None = None, t_eval: np.ndarray | None = None,
              method: str = "LSODA", rtol: float = 1e-8, atol: float | None = None,
              max_step: float = np.inf, progress: Callable[[float], None] | None = None,
              ) -> TimeResponse:
    """Integrate the system over t_span with scipy's solve_ivp or the windowed trapezoidal
    rule (method "Trapezoidal"); default start at rest at the static equilibrium.

    The first step is 1/8 of the fastest linearised time scale 2π/|λ|max at x0 (so a start
    from rest never leaps across a film); the integrator adapts it from there. With a load law
    and a LoadControlledSystem the law drives ``internal_force_at_load``/
    ``static_force_at_load``; otherwise it scales f_static by load(t)/``system.static_load_N``.

    Parameters
    ----------
    system : MechanicalSystem
        The system.
    t_span : tuple of float
        (t0, t1) [s].
    excitation : callable, optional
        e(t) multiplying f_exc (SineExcitation, LinearSweep or any callable); None: none.
    load_law : callable, optional
        Static load [N] vs t [s] (e.g. TrapezoidLoad).
    x0, v0 : numpy.ndarray, optional
        Start positions [m] and velocities [m/s].
    t_eval : numpy.ndarray, optional
        Output times [s].
    method : str
        A registered integrator (:data:`INTEGRATORS`: 'LSODA', 'DOP853', 'Trapezoidal', ...).
    rtol : float
        Relative tolerance (solve_ivp: of the local error per step; Trapezoidal: of the
        estimated error of its order-2 solution over a window, against each component's
        largest magnitude there).
    atol : float, optional
        Absolute tolerance [m, m/s] (default from the system's length scale).
    max_step : float
        Largest step [s].
    progress : callable, optional
        Called with the simulated time t [s] of each right-hand-side evaluation (e.g.
        ``thrustdyn.progress.simulated_time``); None: nothing reported.

    Returns
    -------
    TimeResponse

    Raises
    ------
    InputError
        For a load law the system cannot take, or bad options.
    FilmClosureError
        If a gap closes.
    ConvergenceError
        If the integrator fails.
    """
    chosen = integrator(method)
    t0, t1 = (float(v) for v in t_span)
    if not t1 > t0:
        raise InputError("t_span", t_span, "end must exceed start")
    if first_order_dofs(system) is not None:
        if load_law is not None:
            raise InputError("load_law", load_law, "not with first-order DOFs (a system with "
                             "first_order_dofs integrates at its static load)")
        if method not in SOLVE_IVP_METHODS:
            raise InputError("method", method, f"a system with first-order DOFs takes one of "
                             f"{SOLVE_IVP_METHODS}")
        return integrate_first_order(system, (t0, t1), excitation, x0, v0, t_eval, method,
                                     rtol, atol, max_step, progress)
    n = system.n_dof
    M = np.asarray(system.mass_matrix, float).reshape(n, n)
    Minv = np.linalg.inv(M)
    fe = excitation_sin(system)
    fc = excitation_cos(system)
    fs0 = np.asarray(system.static_force, float).reshape(n)
    controlled = load_law is not None and is_load_controlled(system)
    ref = 1.0
    if load_law is not None and not controlled:
        ref = static_load_N(system)
        if ref == 0.0 or not np.any(fs0):
            raise InputError("load_law", load_law, "the system is not load-controlled (no "
                             "internal_force_at_load) and has no static force to scale")
    exc = excitation if excitation is not None else (lambda t: 0.0)
    exc_cos = None
    if np.any(fc) and excitation is not None:
        exc_cos = time_law_member(excitation, "cosine")
        if exc_cos is None:
            raise InputError("excitation", excitation, "the system has a cosine excitation "
                             "(excitation_cos): the excitation needs a cosine(t) method")
    if x0 is None:
        x0 = static_equilibrium(system)
    v0 = np.zeros(n) if v0 is None else np.asarray(v0, float)
    y0 = np.concatenate([np.asarray(x0, float).reshape(n), v0.reshape(n)])
    gap0 = _min_gap_at(system, load_law, controlled, t0, y0[:n, None])
    if gap0 <= 0:
        raise FilmClosureError("initial min film [m]", gap0, 0.0)
    lam = np.abs(linear_modes_at(system, x0).eigenvalues)
    first_step = min(2 * np.pi / (8 * lam.max()), t1 - t0) if lam.max() > 0 else None
    if first_step is not None and max_step < first_step:
        first_step = max_step
    if atol is None:
        length = gap0 if np.isfinite(gap0) else max(1.0, float(np.abs(x0).max()))
        atol = 1e-9 * length
    problem = IntegrationProblem(
        system=system, t_span=(t0, t1), y0=y0, excitation=exc, excitation_cos=exc_cos,
        load_law=load_law, load_controlled=controlled,
        static_force_N=fs0, static_load_scale_N=ref,
        mass_inverse=Minv, excitation_N=fe, excitation_cos_N=fc,
        t_eval=None if t_eval is None else np.asarray(t_eval, float), rtol=rtol, atol=atol,
        first_step=first_step, max_step=max_step, progress=progress)
    return chosen.function(problem)


@dataclass(frozen=True)
class IntegrationProblem:
    """What every integrator of :data:`INTEGRATORS` takes: the state equation
    M·x'' + f(x, x') = f_s(t) + f_e·e(t) + f_c·e_c(t) prepared by :func:`integrate`.

    Attributes
    ----------
    system : MechanicalSystem
        The system (a LoadControlledSystem when ``load_controlled``).
    t_span : tuple of float
        (t0, t1) [s].
    y0 : numpy.ndarray
        Start state (x [m], v [m/s]), shape (2n,).
    excitation : callable
        e(t) [-], the factor on f_e.
    excitation_cos : callable or None
        e_c(t) [-], the factor on f_c (None: no cosine excitation).
    load_law : callable or None
        Static load [N] vs t [s].
    load_controlled : bool
        The load law drives the system's ``*_at_load`` members.
    static_force_N : numpy.ndarray
        f_s [N] (n,).
    static_load_scale_N : float
        The static load f_s carries [N] when a load law scales it (f_s·load(t)/this, a
        system that is not load-controlled), else 1.
    mass_inverse : numpy.ndarray
        M⁻¹ [1/kg], (n, n).
    excitation_N, excitation_cos_N : numpy.ndarray
        f_e, f_c [N], (n,).
    t_eval : numpy.ndarray or None
        Output times [s] (None: the integrator's own steps).
    rtol : float
        Relative tolerance [-].
    atol : float
        Absolute tolerance [m, m/s].
    first_step : float or None
        First step [s] (None: the integrator's choice).
    max_step : float
        Largest step [s].
    progress : callable or None
        Called with the simulated time [s].
    """

    system: object
    t_span: tuple[float, float]
    y0: np.ndarray
    excitation: Callable
    excitation_cos: Callable | None
    load_law: Callable | None
    load_controlled: bool
    static_force_N: np.ndarray
    static_load_scale_N: float
    mass_inverse: np.ndarray
    excitation_N: np.ndarray
    excitation_cos_N: np.ndarray
    t_eval: np.ndarray | None
    rtol: float
    atol: float
    first_step: float | None
    max_step: float
    progress: Callable[[float], None] | None


@dataclass(frozen=True)
class Integrator:
    """An entry of the integrator registry :data:`INTEGRATORS`.

    Attributes
    ----------
    name : str
        The ``method`` of :func:`integrate` (and of the CLI's ``--method``).
    function : callable
        function(problem: IntegrationProblem) -> TimeResponse.
    uses_jacobian : bool
        Whether it takes the analytic Jacobian of the state equation (stiff-capable).
    summary : str
        One line for the help texts.
    """

    name: str
    function: Callable[[IntegrationProblem], "TimeResponse"]
    uses_jacobian: bool
    summary: str


SOLVE_IVP_METHODS = ("LSODA", "Radau", "BDF", "DOP853", "RK45")
"""The solve_ivp methods a system with first-order DOFs integrates with."""


def integrate_first_order(system, t_span, excitation=None, x0=None, v0=None, t_eval=None,
                          method: str = "LSODA", rtol: float = 1e-8, atol: float | None = None,
                          max_step: float = np.inf, progress=None) -> TimeResponse:
    """Integrate a system with first-order DOFs on its state y = (x, v_I)
    (solvers.system.FirstOrderForm) with scipy's solve_ivp (the analytic Jacobian for the
    implicit methods), a terminal event where a gap closes.

    Parameters
    ----------
    system : MechanicalSystem
        A system that declares ``first_order_dofs``.
    t_span : tuple of float
        (t0, t1) [s].
    excitation : callable, optional
        e(t) multiplying f_exc (and ``cosine(t)`` on f_cos if the system has one).
    x0, v0 : numpy.ndarray, optional
        Start positions and velocities of every DOF (the first-order DOFs' velocities are
        not states: ignored); default the static equilibrium at rest.
    t_eval : numpy.ndarray, optional
        Output times [s].
    method : str
        One of :data:`SOLVE_IVP_METHODS`.
    rtol : float
        Relative tolerance.
    atol : float, optional
        Absolute tolerance (default 10⁻⁹ of the smallest gap at x0).
    max_step : float
        Largest step [s].
    progress : callable, optional
        Called with the simulated time of each right-hand-side evaluation.

    Returns
    -------
    TimeResponse
        v_m_s holds every DOF's velocity, the first-order ones' from their equations.

    Raises
    ------
    FilmClosureError
        If a gap closes.
    ConvergenceError
        If the integrator fails.
    """
    from thrustdyn.solvers.system import FirstOrderForm

    form = FirstOrderForm(system)
    n = system.n_dof
    t0, t1 = (float(v) for v in t_span)
    fe, fc = excitation_sin(system), excitation_cos(system)
    fs = np.asarray(system.static_force, float).reshape(n)
    exc = excitation if excitation is not None else (lambda t: 0.0)
    exc_cos = time_law_member(excitation, "cosine") if (np.any(fc) and excitation is not None) \
        else None
    if np.any(fc) and excitation is not None and exc_cos is None:
        raise InputError("excitation", excitation, "the system has a cosine excitation "
                         "(excitation_cos): the excitation needs a cosine(t) method")

    def forcing(t):
        f = fs + fe * float(exc(t))
        return f + fc * float(exc_cos(t)) if exc_cos is not None else f

    if x0 is None:
        x0 = static_equilibrium(system)
    v0 = np.zeros(n) if v0 is None else np.asarray(v0, float).reshape(n)
    y0 = form.state(np.asarray(x0, float).reshape(n), v0)
    gap0 = _min_gap_at(system, None, False, t0, y0[:n, None])
    if gap0 <= 0:
        raise FilmClosureError("initial min film [m]", gap0, 0.0)
    if atol is None:
        length = gap0 if np.isfinite(gap0) else max(1.0, float(np.abs(y0[:n]).max()))
        atol = 1e-9 * length
    counter = [0]

    n_inertial = form.inertial.size

    def rhs(t, y):
        counter[0] += 1
        if progress is not None:
            progress(t)
        r = form.rates(y[:, None], forcing(t))[0][:, 0]
        out = np.empty(y.size)
        out[form.inertial] = y[n:n + n_inertial]
        out[form.rate_rows] = r
        return out

    def jac(t, y):
        return form.vector_field(y[:, None], forcing(t))[1][:, :, 0]

    def gap_event(t, y):
        g = _min_gap_at(system, None, False, t, y[:n, None])
        return g if np.isfinite(g) else 1.0

    gap_event.terminal = True
    gap_event.direction = -1
    implicit = method in ("LSODA", "Radau", "BDF")
    sol = _solve_ivp_to_a_film_closure(
        rhs, (t0, t1), y0, method, counter, gap_event, rtol=rtol, atol=atol,
        t_eval=None if t_eval is None else np.asarray(t_eval, float), max_step=max_step,
        **({"jac": jac} if implicit else {}))
    X = sol.y[:n]
    V = form.full_velocities(sol.y, np.column_stack([forcing(t) for t in sol.t])) \
        if sol.t.size else np.zeros((n, 0))
    g, films = _gaps_and_films(system, X)
    return TimeResponse(t_s=sol.t, x_m=X, v_m_s=V, load_N=np.full(sol.t.size, static_load_N(system)),
                        excitation=np.array([float(exc(t)) for t in sol.t]),
                        min_gap_m=g.min(axis=0) if g.size else np.full(sol.t.size, np.inf),
                        n_rhs=counter[0], method=method, min_film_m=films)


def _solve_ivp_to_a_film_closure(rhs, t_span, y0, method: str, counter, gap_event, **options):
    """scipy.integrate.solve_ivp stopped by the terminal ``gap_event`` (a film closing), its
    failures as thrustdyn's errors: a film that closes or leaves its law's range is a
    FilmClosureError (one the law raises passes through), a failed integration a
    ConvergenceError (``counter[0]``: the right-hand side's calls)."""
    try:
        sol = solve_ivp(rhs, t_span, y0, method=method, events=gap_event, **options)
    except FilmClosureError:
        raise
    except (ValueError, ArithmeticError) as error:  # a law refused a position
        raise FilmClosureError("time integration", str(error), None,
                               "a film left the law's range during the integration") from None
    if sol.status == 1:
        raise FilmClosureError("min film [m]", 0.0, 0.0,
                               f"a film closes at t = {sol.t_events[0][0]:.6g} s")
    if sol.status != 0:
        raise ConvergenceError(f"solve_ivp {method}", np.nan, options.get("rtol", np.nan),
                               counter[0], sol.message)
    return sol


def integrator(method: str) -> Integrator:
    """The registered integrator of that name.

    Parameters
    ----------
    method : str
        A key of :data:`INTEGRATORS`.

    Returns
    -------
    Integrator

    Raises
    ------
    InputError
        For a name that is not registered (field ``method``).
    """
    if method not in INTEGRATORS:
        raise InputError("method", method, f"must be one of {METHODS}")
    return INTEGRATORS[method]


def _min_gap_at(system, load_law, controlled, t, x, held_at=None) -> float:
    """The smallest gap of states x (n, N) at time t [s]: at the load then (a loader moves a
    housing), else the system's; inf without gaps. held_at caches the last load's view."""
    if controlled:
        L = float(load_law(t))
        if held_at is None:
            view = system.at_load(L)
        else:
            if held_at.get("load") != L:
                held_at.update(load=L, view=system.at_load(L))
            view = held_at["view"]
        g = np.asarray(view.gaps(x))
    else:
        g = np.asarray(system.gaps(x))
    return float(g.min()) if g.size else np.inf


def _solve_ivp_integrator(name: str) -> Callable[[IntegrationProblem], "TimeResponse"]:
    """The integrator running scipy's solve_ivp with that method (the analytic Jacobian for the
    implicit ones), a terminal event where a gap closes."""
    implicit = name in ("LSODA", "Radau", "BDF")

    def run(problem: IntegrationProblem) -> "TimeResponse":
        p = problem
        system, load_law, controlled = p.system, p.load_law, p.load_controlled
        n = system.n_dof
        Minv, fe, fc, fs0 = p.mass_inverse, p.excitation_N, p.excitation_cos_N, p.static_force_N
        ref = p.static_load_scale_N
        exc, exc_cos, progress = p.excitation, p.excitation_cos, p.progress
        law_rate = time_law_member(load_law, "rate") if load_law is not None else None
        counter = [0]

        def rhs(t, y):
            counter[0] += 1
            if progress is not None:
                progress(t)
            x, v = y[:n, None], y[n:, None]
            if controlled:
                L = float(load_law(t))
                rate = float(law_rate(t)) if law_rate is not None else 0.0
                f, _, _ = system.internal_force_at_load(x, v, L, rate)
                fs = system.static_force_at_load(L)
            else:
                f = internal_force_values(system, x, v)  # the right-hand side needs no Jacobian
                fs = fs0 * (float(load_law(t)) / ref if load_law is not None else 1.0)
            fx = fe * float(exc(t))
            if exc_cos is not None:
                fx = fx + fc * float(exc_cos(t))
            a = Minv @ (fs + fx - f[:, 0])
            return np.concatenate([y[n:], a])

        def jac(t, y):
            x, v = y[:n, None], y[n:, None]
            if controlled:
                L = float(load_law(t))
                rate = float(law_rate(t)) if law_rate is not None else 0.0
                _, dfdx, dfdv = system.internal_force_at_load(x, v, L, rate)
            else:
                _, dfdx, dfdv = system.internal_force(x, v)
            out = np.zeros((2 * n, 2 * n))
            out[:n, n:] = np.eye(n)
            out[n:, :n] = -Minv @ dfdx[:, :, 0]
            out[n:, n:] = -Minv @ dfdv[:, :, 0]
            return out

        held_at = {}  # the last load's view: a hold or a constant stretch reuses it

        def gap_event(t, y):
            g = _min_gap_at(system, load_law, controlled, t, y[:n, None], held_at)
            return g if np.isfinite(g) else 1.0

        gap_event.terminal = True
        gap_event.direction = -1
        sol = _solve_ivp_to_a_film_closure(
            rhs, p.t_span, p.y0, name, counter, gap_event, rtol=p.rtol, atol=p.atol,
            t_eval=p.t_eval, max_step=p.max_step, first_step=p.first_step,
            **({"jac": jac} if implicit else {}))
        X, V = sol.y[:n], sol.y[n:]
        loads = (np.array([float(load_law(t)) for t in sol.t]) if load_law is not None
                 else np.full(sol.t.size, static_load_N(system)))
        g, films = _gaps_and_films(system, X, loads if controlled else None)
        return TimeResponse(t_s=sol.t, x_m=X, v_m_s=V, load_N=loads,
                            excitation=np.array([float(exc(t)) for t in sol.t]),
                            min_gap_m=g.min(axis=0) if g.size else np.full(sol.t.size, np.inf),
                            n_rhs=counter[0], method=name, min_film_m=films)

    run.__name__ = run.__qualname__ = f"integrate_{name.lower()}"
    run.__doc__ = f"solve_ivp method {name!r} on an IntegrationProblem -> TimeResponse."
    return run


def _gaps_and_films(system, X, loads=None):
    """Gaps (m, N) and smallest film per sample (N,) or None of states X (n, N), at one load
    per sample (loads (N,) [N], a load-controlled system's at_load) or at the system's own."""
    view = system if loads is None else system.at_load(np.asarray(loads, float))
    g = np.asarray(view.gaps(X))
    films = np.min(film_thicknesses(view, X), axis=0) if has_films(view) else None
    return g, films


def _on_times(fn: Callable, t: np.ndarray) -> np.ndarray:
    """fn at the times t (K,) [s]: one call on the array when fn takes arrays (the time laws
    of this module), else one call per time."""
    try:
        out = np.asarray(fn(t), float)
    except TypeError:  # a scalar law (math.sin, float(t), ...)
        out = None
    if out is None or out.shape != t.shape:
        out = np.array([float(fn(float(ti))) for ti in t])
    return out


def _state_equation(view, forcing, Minv, eye):
    """rhs(Y) -> (y', ∂y'/∂y) of the state equation on samples whose applied force is
    forcing (n, K) [N], the internal force that of ``view`` (the system, or held at the
    samples' loads); the Jacobian array is reused from call to call."""
    n, K = forcing.shape
    internal_force = view.internal_force
    J = np.zeros((2 * n, 2 * n, K))
    J[:n, n:] = eye
    if n == 1:
        m_inv = float(Minv[0, 0])
        accel = m_inv * forcing

        def rhs(Y):
            f, dfdx, dfdv = internal_force(Y[:1], Y[1:])
            J[1, 0], J[1, 1] = -m_inv * dfdx[0, 0], -m_inv * dfdv[0, 0]
            return np.concatenate([Y[1:], accel - m_inv * f]), J
        return rhs

    def rhs(Y):
        x, v = Y[:n], Y[n:]
        f, dfdx, dfdv = internal_force(x, v)
        J[n:, :n] = -np.einsum("ij,jkl->ikl", Minv, dfdx)
        J[n:, n:] = -np.einsum("ij,jkl->ikl", Minv, dfdv)
        return np.concatenate([v, Minv @ (forcing - f)]), J
    return rhs


def _margin(view):
    """margin(Y) -> (K,): the smallest gap of each sample's positions (view's gaps)."""
    def margin(Y):
        g = np.asarray(view.gaps(Y[:Y.shape[0] // 2]))
        return g.min(axis=0) if g.size else np.ones(Y.shape[1])
    return margin


def _integrate_trapezoidal(problem: IntegrationProblem) -> TimeResponse:
    """The integrator "Trapezoidal": the state equation on windows of samples
    (solvers/trapezoidal.py), the time laws evaluated once per window grid."""
    p = problem
    system, t_span, y0 = p.system, p.t_span, p.y0
    exc, exc_cos, load_law, controlled = p.excitation, p.excitation_cos, p.load_law, p.load_controlled
    Minv, fe, fc, t_eval = p.mass_inverse, p.excitation_N, p.excitation_cos_N, p.t_eval
    rtol, atol, max_step, progress = p.rtol, p.atol, p.max_step, p.progress
    t0, t1 = t_span
    first_step = p.first_step if p.first_step is not None else (t1 - t0) / 64
    if t_eval is not None and np.size(t_eval) and not (
            np.min(t_eval) >= t0 and np.max(t_eval) <= t1):
        raise InputError("t_eval", (float(np.min(t_eval)), float(np.max(t_eval))),
                         f"must lie within t_span ({t0:g}, {t1:g})")
    # f_static per newton of load [N/N] when the load law scales it
    fs0 = (p.static_force_N / p.static_load_scale_N if load_law is not None and not controlled
           else p.static_force_N)
    n = system.n_dof
    eye = np.eye(n)[:, :, None]

    def evaluator(t):
        """The time laws and the system's load-dependent parts (a housing) on the window's
        times t, once; ``window(columns)`` then gives (rhs, margin) on t[columns]."""
        t = np.asarray(t, float)
        forcing = fe[:, None] * _on_times(exc, t)
        if exc_cos is not None:
            forcing = forcing + fc[:, None] * _on_times(exc_cos, t)
        held = None
        if controlled:
            load_and_rate = time_law_member(load_law, "load_and_rate")
            if load_and_rate is not None:
                load, rate = load_and_rate(t)
            else:
                load = _on_times(load_law, t)
                law_rate = time_law_member(load_law, "rate")
                rate = _on_times(law_rate, t) if law_rate is not None else np.zeros_like(t)
            forcing = forcing + np.asarray(system.static_force_at_load(load), float).reshape(
                n, t.size)
            held = system.at_load(load, rate)
        else:
            scale = _on_times(load_law, t) if load_law is not None else np.ones_like(t)
            forcing = forcing + fs0[:, None] * scale

        def window(columns):
            if held is None:
                view = system
            elif time_law_member(held, "samples") is not None:
                view = held.samples(columns)
            else:
                view = system.at_load(load[columns], rate[columns])
            sub = forcing[:, columns]
            return _state_equation(view, sub, Minv, eye), _margin(view)

        return window

    knots = time_law_member(load_law, "knots_s") if load_law is not None else None
    knots = () if knots is None else knots
    sol = trapezoidal_windows(evaluator, t_span, y0, rtol, atol, first_step, max_step,
                              breakpoints=knots, progress=progress)
    if t_eval is None:
        keep = np.concatenate([[True], np.diff(sol.t_s) > 0])
        t_out, Y = sol.t_s[keep], sol.y[:, keep]
    else:
        t_out = np.asarray(t_eval, float)
        Y = sol(t_out)
    X, V = Y[:n], Y[n:]
    loads = (_on_times(load_law, t_out) if load_law is not None
             else np.full(t_out.size, static_load_N(system)))
    g, films = _gaps_and_films(system, X, loads if controlled else None)
    if g.size and not np.all(g > 0):
        k = int(np.argmin(g.min(axis=0)))
        raise FilmClosureError("min film [m]", 0.0, 0.0, f"a film closes at t = {t_out[k]:.6g} s")
    return TimeResponse(t_s=t_out, x_m=X, v_m_s=V, load_N=loads, excitation=_on_times(exc, t_out),
                        min_gap_m=g.min(axis=0) if g.size else np.full(t_out.size, np.inf),
                        n_rhs=sol.n_rhs, method="Trapezoidal", min_film_m=films)


@dataclass(frozen=True)
class SteppedSine:
    """Steady amplitude per frequency from a stepped-sine sweep up then down.

    Attributes
    ----------
    omega_up_rad_s, omega_down_rad_s : numpy.ndarray
        Frequencies of the sweep up and of the sweep down [rad/s].
    amplitude_up_m, amplitude_down_m : numpy.ndarray
        (n_steps, n) zero-to-peak amplitudes [m].
    cycles : numpy.ndarray
        Cycles integrated at each step.
    n_rhs : int
        Right-hand-side evaluations.
    """

    omega_up_rad_s: np.ndarray
    amplitude_up_m: np.ndarray
    """(n_steps, n) zero-to-peak, sweep up."""
    omega_down_rad_s: np.ndarray
    amplitude_down_m: np.ndarray
    cycles: np.ndarray
    n_rhs: int

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        return xr.Dataset(
            {"amplitude_up": (("step_up", "dof"), self.amplitude_up_m, {"units": "m"}),
             "amplitude_down": (("step_down", "dof"), self.amplitude_down_m, {"units": "m"}),
             "cycles": ("step", np.asarray(self.cycles), {"units": "1",
                                                         "long_name": "cycles per step"})},
            coords={"omega_up": ("step_up", self.omega_up_rad_s, {"units": "rad/s"}),
                    "omega_down": ("step_down", self.omega_down_rad_s, {"units": "rad/s"})},
            attrs={"n_rhs": self.n_rhs},
        )

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "SteppedSine":
        """The sweep a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        Parameters
        ----------
        ds : xarray.Dataset
            SteppedSine.to_dataset() form.

        Returns
        -------
        SteppedSine
        """
        return cls(omega_up_rad_s=np.asarray(ds["omega_up"].values, dtype=float),
                   amplitude_up_m=np.asarray(ds["amplitude_up"].values, dtype=float),
                   omega_down_rad_s=np.asarray(ds["omega_down"].values, dtype=float),
                   amplitude_down_m=np.asarray(ds["amplitude_down"].values, dtype=float),
                   cycles=np.asarray(ds["cycles"].values), n_rhs=int(ds.attrs["n_rhs"]))


def steady_amplitude(system, omega, x0, v0, settle_cycles=30, measure_cycles=4, rel_tol=1e-4,
                     max_cycles=2000, method="DOP853", rtol=1e-9, points_per_cycle=64):
    """Integrate at fixed ω until the zero-to-peak amplitude of successive blocks agrees.

    Parameters
    ----------
    system : MechanicalSystem
        The system.
    omega : float
        Excitation frequency [rad/s].
    x0, v0 : numpy.ndarray
        Start state [m], [m/s].
    settle_cycles, measure_cycles : int
        Cycles integrated before measuring, and per measured block.
    rel_tol : float
        Relative agreement of two successive blocks.
    max_cycles : int
        Largest number of cycles.
    method : str
        solve_ivp method.
    rtol : float
        Relative tolerance.
    points_per_cycle : int
        Samples per cycle of the measured blocks.

    Returns
    -------
    tuple
        (amplitude (n,) [m], x_end [m], v_end [m/s], cycles used, rhs calls).

    Raises
    ------
    ConvergenceError
        If the response is not steady after max_cycles (e.g. quasi-periodic).
    """
    T = 2 * np.pi / omega
    t = 0.0
    x, v = np.asarray(x0, float), np.asarray(v0, float)
    used, n_rhs = 0, 0
    prev = None
    exc = SineExcitation(omega)
    block = settle_cycles
    while used < max_cycles:
        te = t + np.linspace(0, block * T, block * points_per_cycle + 1)
        r = integrate(system, (t, t + block * T), exc, x0=x, v0=v, method=method, rtol=rtol,
                      t_eval=te, max_step=T / 8)
        n_rhs += r.n_rhs
        used += block
        x, v, t = r.x_m[:, -1], r.v_m_s[:, -1], r.t_s[-1]
        tail = r.x_m[:, -measure_cycles * points_per_cycle:]
        amp = (tail.max(axis=1) - tail.min(axis=1)) / 2
        if prev is not None and np.all(np.abs(amp - prev) <= rel_tol * np.maximum(np.abs(amp), 1e-300)):
            return amp, x, v, used, n_rhs
        prev = amp
        block = max(measure_cycles * 2, settle_cycles // 2)
    raise ConvergenceError("stepped sine", float(np.max(np.abs(amp - prev) / np.abs(amp))), rel_tol,
                           used, f"not steady after {used} cycles at omega = {omega:g} rad/s")


def stepped_sine(system: MechanicalSystem, omegas, settle_cycles: int = 30, measure_cycles: int = 4,
                 rel_tol: float = 1e-4, method: str = "DOP853", rtol: float = 1e-9,
                 points_per_cycle: int = 64) -> SteppedSine:
    """Stepped-sine sweep up over omegas, then down, the state carried between steps.

    The amplitude is the sampled (max − min)/2 over the last measure_cycles cycles (sampling
    error ≤ 1 − cos(π/points_per_cycle) ≈ 0.12 % at 64 points per cycle).

    Parameters
    ----------
    system : MechanicalSystem
        The system.
    omegas : array_like
        Increasing frequencies [rad/s].
    settle_cycles, measure_cycles : int
        See steady_amplitude.
    rel_tol : float
        See steady_amplitude.
    method : str
        solve_ivp method.
    rtol : float
        Relative tolerance.
    points_per_cycle : int
        Samples per cycle.

    Returns
    -------
    SteppedSine
    """
    w = np.sort(np.asarray(omegas, float))
    if w.size == 0 or np.any(w <= 0):
        raise InputError("omegas", omegas, "must be positive frequencies")
    n = system.n_dof
    x, v = static_equilibrium(system), np.zeros(n)
    up, down, cycles, n_rhs = [], [], [], 0
    for wi in w:
        a, x, v, c, nr = steady_amplitude(system, wi, x, v, settle_cycles, measure_cycles, rel_tol,
                                          method=method, rtol=rtol, points_per_cycle=points_per_cycle)
        up.append(a), cycles.append(c)
        n_rhs += nr
    for wi in w[::-1]:
        a, x, v, c, nr = steady_amplitude(system, wi, x, v, settle_cycles, measure_cycles, rel_tol,
                                          method=method, rtol=rtol, points_per_cycle=points_per_cycle)
        down.append(a), cycles.append(c)
        n_rhs += nr
    return SteppedSine(w, np.array(up), w[::-1].copy(), np.array(down), np.array(cycles), n_rhs)


INTEGRATORS: dict[str, Integrator] = {
    entry.name: entry for entry in (
        Integrator("LSODA", _solve_ivp_integrator("LSODA"), True,
                   "solve_ivp LSODA: Adams switching to BDF where the film modes make it stiff"),
        Integrator("Radau", _solve_ivp_integrator("Radau"), True, "solve_ivp Radau IIA (order 5)"),
        Integrator("BDF", _solve_ivp_integrator("BDF"), True, "solve_ivp BDF (orders 1-5)"),
        Integrator("DOP853", _solve_ivp_integrator("DOP853"), False,
                   "solve_ivp explicit Runge-Kutta 8(5,3)"),
        Integrator("RK45", _solve_ivp_integrator("RK45"), False,
                   "solve_ivp explicit Runge-Kutta 5(4)"),
        Integrator("Trapezoidal", _integrate_trapezoidal, True,
                   "trapezoidal rule over windows of steps, one Newton per window on the "
                   "vectorised force laws, Richardson error control (solvers/trapezoidal.py)"),
    )
}
"""The integrator registry: name (the ``method`` of :func:`integrate`, the CLI's ``--method``)
-> :class:`Integrator`, each a function of one :class:`IntegrationProblem` giving a
:class:`TimeResponse`. The implicit ones take the analytic Jacobian of the state equation
(df/dx, df/dv); the explicit Runge-Kutta ones are held to the fast film time scale."""

METHODS = tuple(INTEGRATORS)
"""The registered integrator names (:data:`INTEGRATORS`), LSODA the default."""

IMPLICIT_METHODS = tuple(name for name, entry in INTEGRATORS.items() if entry.uses_jacobian)
"""Stiff-capable integrators, given the analytic Jacobian of the state equation."""
