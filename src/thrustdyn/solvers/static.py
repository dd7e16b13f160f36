"""Static equilibrium of a MechanicalSystem: f(x, 0) = f_static, the one static solver.

Newton's method on r(x) = f(x, 0) − λ·f_static with J = ∂f/∂x, keeping every gap open:

- a step is first shortened by the fraction-to-the-boundary rule (every gap keeps at least a
  tenth of its value, the rule of the harmonic-balance Newton, solvers/harmonic_balance.py),
- then halved until the residual norm decreases (a backtracking line search; a step at which
  the system refuses the position, a ThrustdynError, is halved too),
- converged when ‖r‖₂ ≤ tol·s, s = max(‖f_static‖₂, ``system.force_scale_N``, 1 N).

With ``load_homotopy`` the static load is applied in steps λ: 0 → 1 (the full load first,
the step quartered after a failure and doubled after a success), each solved from the
previous one; a homotopy that stalls with a gap below ``closing_gap_m`` means the films
cannot carry the load (FilmClosureError), otherwise it is a ConvergenceError.

Reference: J. Nocedal & S. J. Wright, *Numerical Optimization*, 2nd ed., 2006, §11.1 (Newton
with a line search on the residual norm), §19.2 (fraction to the boundary); E. L. Allgower &
K. Georg, *Introduction to Numerical Continuation Methods*, 2003, §1 (homotopy).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import ConvergenceError, FilmClosureError, ThrustdynError
from thrustdyn.solvers.system import MechanicalSystem, force_scale_N, reference_position

FRACTION_TO_BOUNDARY = 0.1
"""Share of each gap a Newton step must leave open."""


@dataclass(frozen=True)
class StaticEquilibrium:
    """A converged static equilibrium.

    Attributes
    ----------
    x : ndarray, shape (n_dof,)
        Position [m] with f(x, 0) = f_static.
    iterations : int
        Newton iterations, summed over the load steps.
    residual_N : float
        ‖f(x, 0) − f_static‖₂ at x [N].
    load_steps : int
        Load steps of the homotopy (1 without it).
    """

    x: np.ndarray
    iterations: int
    residual_N: float
    load_steps: int = 1


def _evaluate(system, x):
    n = system.n_dof
    f, kx, _ = system.internal_force(x.reshape(n, 1), np.zeros((n, 1)))
    return np.asarray(f, dtype=float)[:, 0], np.asarray(kx, dtype=float)[:, :, 0]


def _gaps(system, x) -> np.ndarray:
    return np.asarray(system.gaps(x.reshape(system.n_dof, 1)), dtype=float).reshape(-1)


def _fraction_to_boundary(system, x, dx, max_halvings: int = 40) -> float:
    """Largest α = 2⁻ᵏ ≤ 1 with every gap at x + α·dx above FRACTION_TO_BOUNDARY of its value
    at x (an infeasible start only needs to reopen); 0.0 if none."""
    g0 = _gaps(system, x)
    if g0.size == 0:
        return 1.0
    floor = np.where(g0 > 0, FRACTION_TO_BOUNDARY * g0, 0.0)
    alpha = 1.0
    for _ in range(max_halvings):
        if np.all(_gaps(system, x + alpha * dx) > floor):
            return alpha
        alpha *= 0.5
    return 0.0


class _NewtonFailure(Exception):
    def __init__(self, reason: str, residual: float, iterations: int, closing: bool = False):
        self.reason, self.residual, self.iterations, self.closing = reason, residual, iterations, closing


def _newton(system, x, load, scale, tol, max_iter):
    """Newton at f_static = load from x; (x, iterations, ‖r‖₂) or raises _NewtonFailure."""
    f, jac = _evaluate(system, x)
    r = f - load
    norm = float(np.linalg.norm(r))
    for iteration in range(max_iter + 1):
        if norm / scale <= tol:
            return x, iteration, norm
        if iteration == max_iter:
            break
        try:
            dx = -np.linalg.solve(jac, r)
        except np.linalg.LinAlgError:
            raise _NewtonFailure("singular stiffness matrix", norm / scale, iteration) from None
        alpha = _fraction_to_boundary(system, x, dx)
        if alpha == 0.0:
            raise _NewtonFailure("every shortened Newton step closes a gap", norm / scale,
                                 iteration, closing=True)
        while True:
            trial = x + alpha * dx
            try:
                f_t, jac_t = _evaluate(system, trial)
            except ThrustdynError:
                f_t = None
            if f_t is not None:
                r_t = f_t - load
                norm_t = float(np.linalg.norm(r_t))
                if norm_t < norm or norm_t / scale <= tol:
                    break
            alpha *= 0.5
            if alpha < 1e-10:
                raise _NewtonFailure("the line search found no decrease of the residual",
                                     norm / scale, iteration)
        x, r, jac, norm = trial, r_t, jac_t, norm_t
    raise _NewtonFailure(f"not converged in {max_iter} iterations", norm / scale, max_iter)


def solve_static(system: MechanicalSystem, x0=None, *, tol: float = 1e-12,
                 max_iter: int = 100, load_homotopy: bool = False,
                 closing_gap_m: float | None = None) -> StaticEquilibrium:
    """Static equilibrium f(x, 0) = f_static by Newton keeping the gaps open (module docstring).

    Parameters
    ----------
    system : MechanicalSystem
        Its ``internal_force`` at v = 0 gives f and K = ∂f/∂x; ``gaps`` must stay > 0.
    x0 : array_like, shape (n_dof,), optional
        Start [m]; default ``system.reference_position`` if the system has one, else zeros.
    tol : float
        Relative tolerance: ‖f(x, 0) − f_static‖₂ ≤ tol·s, s = max(‖f_static‖₂,
        ``system.force_scale_N``, 1 N).
    max_iter : int
        Newton iterations per load step.
    load_homotopy : bool
        Apply f_static in load steps λ: 0 → 1 (for starts far from the loaded equilibrium).
    closing_gap_m : float, optional
        With the homotopy: a stall with a gap below this [m] raises FilmClosureError (default
        10⁻³ of the largest gap at the start).

    Returns
    -------
    StaticEquilibrium

    Raises
    ------
    FilmClosureError
        The start closes a gap, no step keeps the gaps open, or (homotopy) the load cannot be
        carried before a gap closes.
    ConvergenceError
        Newton (or the homotopy) did not converge.
    """
    n = system.n_dof
    if x0 is None:
        x0 = reference_position(system)
    x = np.array(x0, dtype=float).reshape(n)
    load = np.asarray(system.static_force, dtype=float).reshape(n)
    scale = max(float(np.linalg.norm(load)), force_scale_N(system))
    scale = scale if scale > 0 else 1.0
    g0 = _gaps(system, x)
    if g0.size and not np.all(g0 > 0):
        raise FilmClosureError("initial guess min gap [m]", float(g0.min()), 0.0,
                               "the static equilibrium's start closes a gap")
    if not load_homotopy:
        try:
            x, iterations, norm = _newton(system, x, load, scale, tol, max_iter)
        except _NewtonFailure as fail:
            if fail.closing:
                raise FilmClosureError("static Newton step", fail.residual, None,
                                       fail.reason) from None
            raise ConvergenceError("static equilibrium Newton", fail.residual, tol,
                                   fail.iterations, fail.reason) from None
        return StaticEquilibrium(x, iterations, norm, 1)
    closing = (1e-3 * float(g0.max()) if g0.size else 0.0) if closing_gap_m is None \
        else float(closing_gap_m)
    lam, dlam, total, steps, norm = 0.0, 1.0, 0, 0, 0.0
    while lam < 1.0:
        target = min(1.0, lam + dlam)
        try:
            x_new, iterations, norm = _newton(system, x, target * load, scale, tol, max_iter)
        except _NewtonFailure as fail:
            total += fail.iterations
            dlam *= 0.25
            if dlam < 1e-7:
                gaps = _gaps(system, x)
                load_N = float(np.max(np.abs(load))) if load.size else 0.0
                if gaps.size and np.min(gaps) < closing:
                    raise FilmClosureError(
                        "static load", load_N, lam * load_N,
                        detail="the films cannot carry the loads before closing "
                        f"(reached {lam:.4g} of the load, min gap {np.min(gaps):.3e} m)",
                    ) from None
                raise ConvergenceError("static equilibrium", fail.residual, tol, total,
                                       detail=f"load homotopy stalled at {lam:.4g}") from None
            continue
        total += iterations
        steps += 1
        x, lam = x_new, target
        dlam = min(1.0, 2.0 * dlam)
    return StaticEquilibrium(x, total, norm, steps)


def static_equilibrium(system: MechanicalSystem, x0=None, tol: float = 1e-12,
                       max_iter: int = 100) -> np.ndarray:
    """Position x [m], shape (n_dof,), with f(x, 0) = f_static: ``solve_static(...).x``.

    Parameters
    ----------
    system : MechanicalSystem
    x0 : array_like, optional
        Start [m] (default ``system.reference_position``, else zeros).
    tol : float
        Relative residual tolerance (see solve_static).
    max_iter : int
        Newton iterations.

    Returns
    -------
    ndarray, shape (n_dof,)
    """
    return solve_static(system, x0, tol=tol, max_iter=max_iter).x
