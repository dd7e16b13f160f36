"""Backbone: frequency of the free conservative oscillation vs amplitude.

By harmonic balance (unforced, undamped: f(x, 0) only), with

- a phase condition x'_d(0) = Σ_k k·Q_sk,d = 0 (extremum of DOF d at t = 0),
- an amplitude condition (x_d(0) − x_d(π/ω))/2 = Σ_{k odd} Q_ck,d = A (half peak-to-peak when
  the turning points are at 0 and π/ω, as for every cosine series),
- an unfolding damping μ·ω·(D⊗M)·q added to the residual, μ an unknown that must come out 0
  (the Galerkin residual of a conservative system is degenerate along the family; Muñoz-Almaraz
  et al., Physica D 181, 2003), so the Newton system is square and regular.

The amplitude is stepped with the previous solution as the guess; a step that fails (no
convergence, or every Newton step would close a film) is retried from the last converged point
through intermediate amplitudes, the increment halved down to 1/64 (the first point steps up
from the linearised guess the same way). Only the requested amplitudes are returned, each
converged; if the subdivided step also fails, the error of the requested step is raised.

Independent check for a 1-DOF law: the exact period of the conservative oscillation between the
turning points x_min < x_max with V(x_min) = V(x_max) = E,

    T = 2∫ dx / √(2(E − V(x))/m),

computed with x = c + r·sin θ (c, r the centre and half-width), which removes the inverse
square-root singularities at both turning points, and Gauss–Legendre quadrature in θ.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np
from scipy.optimize import brentq

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError
from thrustdyn.solvers.fourier import FourierBasis, default_n_samples, orbit_min_gap, series_extrema
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, feasible_step
from thrustdyn.solvers.linear import linear_modes_at
from thrustdyn.solvers.static import static_equilibrium
from thrustdyn.solvers.system import MechanicalSystem
from thrustdyn.units import hz_to_rad_s, rad_s_to_hz

if TYPE_CHECKING:  # imported in to_dataset: a task that makes no Dataset never loads xarray
    import xarray as xr


_MAX_SUBDIVISION = 64
"""A failed amplitude step is retried with the increment halved down to this fraction."""
_STEP_FAILURES = (ConvergenceError, FilmClosureError, np.linalg.LinAlgError)


@dataclass(frozen=True)
class Backbone:
    """Free-oscillation frequency vs amplitude (backbone curve of the conservative system).

    Attributes
    ----------
    amplitude_m : numpy.ndarray
        Half peak-to-peak (x_max − x_min)/2 of the chosen DOF at each point [m].
    omega_rad_s : numpy.ndarray
        Free-oscillation angular frequency at each point [rad/s].
    coefficients_m : numpy.ndarray
        Fourier coefficients (n_points, 2H+1, n) [m].
    x_max_m, x_min_m : numpy.ndarray
        Turning points of the chosen DOF [m].
    unfolding : numpy.ndarray
        Unfolding parameter μ at each point (≈ 0 for a genuine conservative orbit) [-].
    harmonics : int
        Harmonic order H.
    dof : int
        The DOF whose amplitude is prescribed.
    """

    amplitude_m: np.ndarray
    omega_rad_s: np.ndarray
    coefficients_m: np.ndarray
    """(n_points, 2H+1, n)"""
    x_max_m: np.ndarray
    x_min_m: np.ndarray
    unfolding: np.ndarray
    """μ at each point (≈ 0 for a genuine conservative orbit)."""
    harmonics: int
    dof: int

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        return xr.Dataset(
            {"omega": ("point", self.omega_rad_s, {"units": "rad/s"}),
             "frequency": ("point", rad_s_to_hz(self.omega_rad_s), {"units": "Hz"}),
             "amplitude": ("point", self.amplitude_m, {"units": "m"}),
             "x_max": ("point", self.x_max_m, {"units": "m"}),
             "x_min": ("point", self.x_min_m, {"units": "m"}),
             "coefficients": (("point", "coefficient", "dof"), self.coefficients_m, {"units": "m"}),
             "unfolding": ("point", self.unfolding, {"units": "1"})},
            attrs={"harmonics": self.harmonics, "dof": self.dof},
        )

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "Backbone":
        """The backbone a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        Parameters
        ----------
        ds : xarray.Dataset
            Backbone.to_dataset() form.

        Returns
        -------
        Backbone
        """
        def values(name):
            return np.asarray(ds[name].values, dtype=float)

        return cls(amplitude_m=values("amplitude"), omega_rad_s=values("omega"),
                   coefficients_m=values("coefficients"), x_max_m=values("x_max"),
                   x_min_m=values("x_min"), unfolding=values("unfolding"),
                   harmonics=int(ds.attrs["harmonics"]), dof=int(ds.attrs["dof"]))


def backbone(system: MechanicalSystem, amplitudes, harmonics: int = 7, n_samples: int | None = None,
             dof: int = 0, omega_guess: float | None = None, tol: float = 1e-11,
             max_iter: int = 40) -> Backbone:
    """Backbone of the conservative part of a system at the given amplitudes.

    The damping terms (df/dv) are dropped and the free periodic orbit M·x'' + f(x, 0) =
    f_static is solved by harmonic balance with a phase and an amplitude condition and an
    unfolding damping μ·ω·(D⊗M)·q, μ an unknown that comes out 0 (Muñoz-Almaraz et al.,
    Physica D 181, 2003); see the module docstring.

    Parameters
    ----------
    system : MechanicalSystem
        The system (its damping is ignored).
    amplitudes : array_like
        Increasing half peak-to-peak amplitudes of ``dof`` [m].
    harmonics : int
        Harmonic order H.
    n_samples : int, optional
        Time samples of the AFT (default from H).
    dof : int
        The DOF whose amplitude is prescribed.
    omega_guess : float, optional
        Start frequency [rad/s] (default: the linearised natural frequency).
    tol : float
        Newton tolerance (relative residual).
    max_iter : int
        Newton iterations per amplitude.

    Returns
    -------
    Backbone
        Only the requested amplitudes, each converged.

    Raises
    ------
    InputError
        For non-increasing or non-positive amplitudes.
    FilmClosureError
        When an amplitude would close a film.
    ConvergenceError
        When Newton does not converge at an amplitude.
    """
    A = np.asarray(amplitudes, dtype=float).ravel()
    if A.size == 0 or np.any(~np.isfinite(A)) or np.any(A <= 0):
        raise InputError("amplitudes", amplitudes, "must be finite positive values")
    if np.any(np.diff(A) <= 0):
        raise InputError("amplitudes", amplitudes, "must be strictly increasing")
    basis = FourierBasis(harmonics, n_samples or default_n_samples(harmonics))
    hb = HarmonicBalance(system, basis, velocity_dependent=False, forced=False)
    n, K = system.n_dof, basis.size
    m = n * K
    x_eq = static_equilibrium(system)
    if omega_guess is None:  # the lowest undamped linearised natural frequency
        omega_guess = float(hz_to_rad_s(linear_modes_at(system, x_eq).undamped_frequency_Hz[0]))
    orders = basis.orders
    phase = np.zeros(m)
    ampl = np.zeros(m)
    for i in range(1, K):
        idx = i * n + dof
        if i % 2 == 0:  # sine coefficient of order k
            phase[idx] = orders[i]
        elif orders[i] % 2 == 1:  # cosine coefficient of odd order
            ampl[idx] = 1.0
    DM = hb._DM
    fs = hb.force_scale(np.zeros(m), omega_guess)

    def solve(q, w, mu, a):
        """Newton from (q, ω, μ) at amplitude a; the converged (q, ω, μ), or raises."""
        for it in range(max_iter):
            R, Jq, Jw, _ = hb.residual(q, w)
            Dq = DM @ q
            F = np.concatenate([(R + mu * w * Dq) / fs, [phase @ q, ampl @ q - a]])
            if np.linalg.norm(F) <= tol:
                break
            J = np.zeros((m + 2, m + 2))
            J[:m, :m] = (Jq + mu * w * DM) / fs
            J[:m, m] = (Jw + mu * Dq) / fs
            J[:m, m + 1] = w * Dq / fs
            J[m, :m] = phase
            J[m + 1, :m] = ampl
            d = -np.linalg.solve(J, F)
            alpha = feasible_step(hb, q, d[:m], w, d[m])
            if alpha == 0.0:
                raise ConvergenceError("backbone Newton", np.linalg.norm(F), tol, it,
                                       f"amplitude {a:g}: every step closes a film")
            q, w, mu = q + alpha * d[:m], w + alpha * d[m], mu + alpha * d[m + 1]
        else:
            raise ConvergenceError("backbone Newton", float(np.linalg.norm(F)), tol, max_iter,
                                   f"amplitude {a:g}")
        g = orbit_min_gap(hb, q)
        if g <= 0:
            raise FilmClosureError("backbone min gap [m]", g, 0.0,
                                   f"the free oscillation of amplitude {a:g} closes a film")
        return q, w, mu

    def guess(state, a):
        """Start at amplitude a: the last converged point, or the linear cos ωt on DOF dof."""
        _, q, w, mu = state
        if q is None:
            q = np.zeros(m)
            q[:n] = x_eq
            q[n + dof] = a
        return q, w, mu

    def advance(state, a):
        """Converged point at amplitude a from state (a0, q, ω, μ), halving the increment from
        a0 on failure down to 1/_MAX_SUBDIVISION of a − a0; the first error if that fails."""
        try:
            return (a, *solve(*guess(state, a), a))
        except _STEP_FAILURES as err:
            first = err
        full = a - state[0]
        step = full / 2
        while full != 0.0:
            s = a if abs(step) >= abs(a - state[0]) * (1 - 1e-12) else state[0] + step
            try:
                trial = (s, *solve(*guess(state, s), s))
            except _STEP_FAILURES as err:
                step /= 2
                if abs(step) < abs(full) / _MAX_SUBDIVISION * (1 - 1e-9):
                    first.add_note(f"also with the increment from amplitude {state[0]:g} "
                                   f"subdivided down to 1/{_MAX_SUBDIVISION}: {err}")
                    raise first from err
                continue
            if s == a:
                return trial
            state, step = trial, 2 * step  # an intermediate point: a stepping stone only
        raise first

    state = (0.0, None, omega_guess, 0.0)  # before the first point: the linearised guess
    out_q, out_w, out_mu = [], [], []
    for a in A:
        state = advance(state, a)
        out_q.append(state[1].copy())
        out_w.append(state[2])
        out_mu.append(state[3])
    C = np.array(out_q).reshape(-1, K, n)
    xmax, xmin = series_extrema(basis, C)
    return Backbone(amplitude_m=A, omega_rad_s=np.array(out_w), coefficients_m=C,
                    x_max_m=xmax[:, dof], x_min_m=xmin[:, dof], unfolding=np.array(out_mu),
                    harmonics=harmonics, dof=dof)


@functools.lru_cache(maxsize=8)
def _gauss(n):
    """Gauss–Legendre nodes and weights of order n, computed once per n (leggauss solves an
    n×n eigenproblem: most of a backbone's cost when recomputed per period); read-only."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.flags.writeable = False
    weights.flags.writeable = False
    return nodes, weights


def _integral(force, a, b, nodes, weights, breakpoints=()):
    """∫_a^b force(s) ds, vectorised over arrays a ≤ b, by Gauss–Legendre on each piece
    between the breakpoints (where the force jumps or kinks)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    edges = [-np.inf, *sorted(float(p) for p in breakpoints), np.inf]
    total = 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        pa, pb = np.clip(a, lo, hi), np.clip(b, lo, hi)
        mid, half = (pa + pb) / 2, (pb - pa) / 2
        s = mid[..., None] + half[..., None] * nodes
        total = total + half * np.sum(weights * force(s), axis=-1)
    return total


def exact_period(restoring_force: Callable, mass: float, x_max: float, x_eq: float,
                 n_nodes: int = 400, breakpoints=()) -> tuple[float, float]:
    """Exact period of the one-DOF conservative oscillator m·ẍ + g(x) = 0 (energy integral).

    T = 2 ∫_{x_min}^{x_max} dx / √(2(V(x_max) − V(x))/m), V' = g, with x = c + r·sin θ
    (removing the turning-point singularities) and Gauss–Legendre quadrature in θ; the other
    turning point x_min solves ∫_{x_min}^{x_max} g dx = 0.

    Parameters
    ----------
    restoring_force : callable
        g(x) [N], vectorised, increasing through x_eq (g = f(x, 0) − f_static).
    mass : float
        m [kg].
    x_max : float
        Turning point above the equilibrium [m], x_max > x_eq.
    x_eq : float
        Equilibrium, g(x_eq) = 0 [m].
    n_nodes : int
        Quadrature nodes.
    breakpoints : sequence of float
        Positions where g jumps or kinks [m] (a film's end): the potential is integrated
        piece by piece between them (a Gauss rule across a jump converges only as 1/n).

    Returns
    -------
    T : float
        Period [s].
    x_min : float
        The other turning point [m].
    """
    nodes, weights = _gauss(64)
    if not x_max > x_eq:
        raise InputError("x_max", x_max, f"must exceed the equilibrium {x_eq!r}")

    def work(x_lo):  # V(x_max) − V(x_lo)
        return float(_integral(restoring_force, x_lo, x_max, nodes, weights, breakpoints))

    # bracket x_min below x_eq: work(x_eq) > 0, work grows negative as x_lo decreases
    step = x_max - x_eq
    lo = x_eq - step
    bracketed = False
    for _ in range(200):
        try:
            if work(lo) < 0:
                bracketed = True
                break
        except Exception:  # the law refuses positions beyond its domain
            step *= 0.5
            lo = x_eq - step
            continue
        lo = x_eq - (x_eq - lo) * 1.5
    if not bracketed:
        # the law's domain below x_eq ends before the potential reaches V(x_max): no turning
        # point on the law (the orbit would leave the tabulated float)
        raise ConvergenceError("exact_period turning point below the equilibrium", float("inf"),
                               0.0, 200, f"no position below {x_eq!r} m on the law where the "
                               f"potential reaches its value at x_max = {x_max!r} m")
    x_min = brentq(work, lo, x_eq, xtol=1e-15 * abs(x_max - x_eq), rtol=1e-15, maxiter=300)
    c, r = (x_max + x_min) / 2, (x_max - x_min) / 2
    th, wt = _gauss(n_nodes)
    theta = th * np.pi / 2
    x = c + r * np.sin(theta)
    e_minus_v = _integral(restoring_force, x, np.full_like(x, x_max), nodes, weights,
                          breakpoints)
    integrand = r * np.cos(theta) / np.sqrt(2.0 * e_minus_v / mass)
    T = 2.0 * np.sum(wt * np.pi / 2 * integrand)
    return float(T), float(x_min)
