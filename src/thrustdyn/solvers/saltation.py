"""Saltation matrices: the Floquet stability of an orbit that crosses a jump of the force law.

Where the internal force f of M·x'' + f(x, x') = f_ext(t) jumps as the state crosses a surface
c·x = x_j (solvers.system.ForceJump: a starved side's film ends and its load drops to zero;
c = e_d for one DOF's position, c·x = x_i − x_k for a film between two moving masses), the
variational equation along the orbit is not M·y'' + C(t)·y' + K(t)·y = 0 with the piecewise
Jacobians alone: a perturbed orbit crosses x_j earlier or later, and in between it feels the
other piece's force. Over one crossing at the state (x_c, v_c) the perturbation maps by the
saltation matrix (Aizerman & Gantmakher, 1958; Leine & Nijmeijer, *Dynamics and Bifurcations of
Non-Smooth Mechanical Systems*, 2004, §7.4)

    S = I + (F⁺ − F⁻)·nᵀ / (nᵀ·F⁻),

with F± the state's vector fields after / before the crossing and n = (c, 0) the normal of the
switching surface c·x = x_j in the state (x, v). Here F± differ in their velocity rows only,
F⁺ − F⁻ = (0, −M⁻¹·Δf), Δf = f_after − f_before, and nᵀF⁻ = c·v; crossing upwards Δf = J (the
declared jump, ForceJump.jump_N(v_c)), downwards Δf = −J with c·v < 0, so either way

    S = [[I, 0], [G, I]],   G = −M⁻¹·J·cᵀ / |c·v|

(G = −M⁻¹·J·e_dᵀ/|v_d| on one DOF's position): the impulse of the stiffness J·δ(c·x − x_j)·cᵀ
over the crossing time (dt = d(c·x)/|c·v|). Grazing (c·v → 0) makes G unbounded: the
multipliers of a grazing orbit are, correctly, unbounded.

The monodromy with saltation is Φ(T) = Φ(T, t_m)·S_m·…·S_1·Φ(t_1, 0) over the crossings
t_1 < … < t_m of one period (solvers.stability.monodromy_matrices_magnus puts its steps'
boundaries on the t_i, so that no step straddles a jump of the Jacobians either).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from thrustdyn.solvers.system import ForceJump

CROSSING_SAMPLES_PER_COEFFICIENT = 32
"""Samples per period of the orbit, per Fourier coefficient (at least 512), at which the sign
of c·x − x_j is read to bracket its crossings (each then refined by Brent to 1e-14 rad): two
crossings closer than a sample apart (an orbit grazing the position) are missed, and the
orbit's multipliers are then those of the piece it stays on."""


@dataclass(frozen=True)
class JumpCrossing:
    """One crossing of a declared force jump by an orbit.

    Attributes
    ----------
    tau_rad : float
        Phase τ = ωt of the crossing in [0, 2π) [rad].
    jump : ForceJump
        The jump crossed.
    position_m, velocity_m_s : numpy.ndarray
        (n,) the state there [m], [m/s].
    """

    tau_rad: float
    jump: ForceJump
    position_m: np.ndarray
    velocity_m_s: np.ndarray


def jump_crossings(basis, coefficients: np.ndarray, omega_rad_s: float,
                   jumps) -> tuple[JumpCrossing, ...]:
    """The crossings of the declared force jumps by one HB orbit, in order of phase.

    The jump's own surface belongs to the piece below it (c·x ≤ x_j).

    Parameters
    ----------
    basis : FourierBasis
        The orbit's basis.
    coefficients : numpy.ndarray
        (2H+1, n) Fourier coefficients [m].
    omega_rad_s : float
        The orbit's base frequency ω [rad/s] (period 2π/ω).
    jumps : sequence of ForceJump
        The system's jumps (solvers.system.force_jumps; ForceKinks, on the same kind of
        surface, solvers.system.PositionSurface, are located the same way).

    Returns
    -------
    tuple of JumpCrossing
        By increasing phase.
    """
    if not jumps:
        return ()
    Q = np.asarray(coefficients, float)
    n_tau = max(512, CROSSING_SAMPLES_PER_COEFFICIENT * basis.size)
    tau = 2.0 * np.pi * np.arange(n_tau + 1) / n_tau
    X = basis.matrix(tau) @ Q  # (n_tau + 1, n): the last sample is the first again
    out = []
    for jump in jumps:
        qs, xj = jump.surface_series(Q), float(jump.position_m)  # the series of c·x
        above = jump.surface_series(X) > xj
        for i in np.flatnonzero(above[:-1] != above[1:]):
            a, b = tau[i], tau[i + 1]

            def g(t, qs=qs, xj=xj):
                return float(basis.matrix(np.array([t]))[0] @ qs) - xj

            ga, gb = g(a), g(b)
            if ga == 0.0 or gb == 0.0 or ga * gb > 0:
                t = a if ga == 0.0 else b if gb == 0.0 else 0.5 * (a + b)
            else:
                t = brentq(g, a, b, xtol=1e-14, rtol=4 * np.finfo(float).eps)
            E = basis.matrix(np.array([t]))
            v = omega_rad_s * (E @ (basis.D @ Q))[0]
            if jump.surface_series(v) == 0.0:
                continue  # tangent: no crossing
            out.append(JumpCrossing(float(t % (2.0 * np.pi)), jump, (E @ Q)[0], v))
    return tuple(sorted(out, key=lambda c: c.tau_rad))


def saltation_matrix(mass_matrix: np.ndarray, crossing: JumpCrossing) -> np.ndarray:
    """S = [[I, 0], [G, I]], G = −M⁻¹·J·cᵀ/|c·v|, of one crossing (module docstring).

    Parameters
    ----------
    mass_matrix : numpy.ndarray
        M (n, n) [kg].
    crossing : JumpCrossing

    Returns
    -------
    numpy.ndarray
        (2n, 2n) on the state (x, v) [-, 1/s in the lower left block].
    """
    M = np.atleast_2d(np.asarray(mass_matrix, float))
    n = M.shape[0]
    jump = crossing.jump
    J = jump.jump_N(crossing.velocity_m_s)
    rate = abs(float(jump.surface_series(crossing.velocity_m_s)))  # |c·v|
    S = np.eye(2 * n)
    if jump.normal is None:
        S[n:, int(jump.dof)] -= np.linalg.solve(M, J) / rate
    else:
        S[n:, :n] -= np.outer(np.linalg.solve(M, J) / rate, jump.surface_normal(n))
    return S


def crossing_points(hb, points: np.ndarray) -> np.ndarray:
    """Which HB points' orbits cross a jump the system declares.

    Parameters
    ----------
    hb : HarmonicBalance
        The discretised system.
    points : numpy.ndarray
        (p, m+1) points y = (q, ω).

    Returns
    -------
    numpy.ndarray
        (p,) bool.
    """
    from thrustdyn.solvers.system import force_jumps

    Y = np.atleast_2d(np.asarray(points, float))
    jumps = force_jumps(hb.system)
    if not jumps:
        return np.zeros(len(Y), bool)
    K, n = hb.basis.size, hb.n_dof
    Q = Y[:, :-1].reshape(len(Y), K, n)
    n_tau = max(512, CROSSING_SAMPLES_PER_COEFFICIENT * K)
    E = hb.basis.matrix(2.0 * np.pi * np.arange(n_tau) / n_tau)
    X = np.einsum("jk,pka->pja", E, Q)  # (p, n_tau, n)
    hit = np.zeros(len(Y), bool)
    for jump in jumps:
        above = jump.surface_series(X) > float(jump.position_m)
        hit |= np.any(above, axis=1) & ~np.all(above, axis=1)
    return hit


CROSSING_NEWTON_ITERATIONS = 60
"""Most safeguarded Newton iterations of :func:`crossing_phases_batch` (each one a step in τ,
kept inside its bracket by bisection; they stop where every crossing has converged)."""


def crossing_phases_batch(basis, coefficients: np.ndarray, positions) -> list[np.ndarray]:
    """The phases where many HB orbits cross declared surfaces of positions, all orbits at
    once (the batch form of :func:`jump_crossings`' location, for the kinks of a law,
    solvers.system.ForceKink).

    Each orbit is sampled as :func:`jump_crossings` samples it (CROSSING_SAMPLES_PER_COEFFICIENT
    per coefficient, at least 512 per period) to bracket the sign changes of g(τ) = c·x(τ) − x_j
    (the surface's series c·q, ``surface_series``: a one-DOF surface's is its DOF's own q_d);
    each bracket is then refined by Newton's method on the trigonometric polynomial
    (g' = E(τ)·D·(c·q) exact), safeguarded by bisection, to a step below 1e-14 rad or
    |g| at the round-off of its sum (4ε·(Σ|c·q| + |x_j|)). Tangent samples (the
    orbit grazing the surface between two samples) are missed, as there.

    Parameters
    ----------
    basis : FourierBasis
        The orbits' basis.
    coefficients : numpy.ndarray
        (p, 2H+1, n) Fourier coefficients [m].
    positions : sequence of PositionSurface
        The surfaces (ForceKink or ForceJump: ``surface_series`` and ``position_m``).

    Returns
    -------
    list of numpy.ndarray
        p arrays of crossing phases in [0, 2π) [rad], sorted.
    """
    Q = np.asarray(coefficients, float)
    p = Q.shape[0]
    n_tau = max(512, CROSSING_SAMPLES_PER_COEFFICIENT * basis.size)
    tau = 2.0 * np.pi * np.arange(n_tau + 1) / n_tau
    E = basis.matrix(tau)
    rows, lo, hi, series, levels = [], [], [], [], []
    for item in positions:
        qs, xj = item.surface_series(Q), float(item.position_m)  # (p, 2H+1): c·q
        g = E @ qs.T - xj  # (n_tau + 1, p)
        above = g > 0
        i, j = np.nonzero(above[:-1] != above[1:])
        rows.append(j)
        lo.append(tau[i])
        hi.append(tau[i + 1])
        series.append(qs[j])
        levels.append(np.full(j.size, xj))
    j = np.concatenate(rows)
    a, b = np.concatenate(lo), np.concatenate(hi)
    xj = np.concatenate(levels)
    q = np.concatenate(series).reshape(j.size, Q.shape[1])  # (c, 2H+1): each crossing's series
    qd = q @ basis.D.T
    ga = np.einsum("ck,ck->c", basis.matrix(a), q) - xj
    gb = np.einsum("ck,ck->c", basis.matrix(b), q) - xj
    t = np.where(gb != ga, a - ga * (b - a) / np.where(gb != ga, gb - ga, 1.0), 0.5 * (a + b))
    roundoff = 4.0 * np.finfo(float).eps * (np.abs(q).sum(axis=1) + np.abs(xj))  # of g's sum
    for _ in range(CROSSING_NEWTON_ITERATIONS):
        if t.size == 0:
            break
        Et = basis.matrix(t)
        g = np.einsum("ck,ck->c", Et, q) - xj
        dg = np.einsum("ck,ck->c", Et, qd)
        left = np.sign(g) == np.sign(ga)  # the root lies in (t, b)
        a, ga = np.where(left, t, a), np.where(left, g, ga)
        b = np.where(left, b, t)
        step = np.where(dg != 0, g / np.where(dg != 0, dg, 1.0), np.inf)
        tn = t - step
        tn = np.where((tn >= a) & (tn <= b), tn, 0.5 * (a + b))
        tn = np.where(g == 0.0, t, tn)  # on the root
        done = (np.abs(tn - t) < 1e-14) | (np.abs(g) <= roundoff)
        t = tn
        if np.all(done):
            break
    t = np.mod(t, 2.0 * np.pi)
    return [np.sort(t[j == k]) for k in range(p)]
