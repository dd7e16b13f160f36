"""Harmonic balance for non-smooth force laws: a sub-harmonic base frequency and harmonics chosen
adaptively per point.

Sub-harmonic base. A period-k response of M·x'' + f(x, x') = f_s + f_e·sin Ωt + f_c·cos Ωt is a
Fourier series in τ = ω_b·t with the base ω_b = Ω/k (k = 1, 2, 3, …); the excitation then sits on
harmonic k of the base:

    R(q, ω_b) = ω_b²·(D²⊗M)·q + P·f(E q, ω_b E D q) − f_s·e_0 − f_e·e_sk − f_c·e_ck.

Everything else (AFT, Jacobians, Hill matrices, monodromy) is the residual of
solvers/harmonic_balance.py at the base frequency, so the stability solvers apply unchanged with
ω = ω_b and the period T = 2πk/Ω.

Adaptive order. A piecewise law (a dead band, a unilateral contact) makes the orbit only finitely
smooth, its harmonics decay algebraically, and a fixed H is either wasteful or wrong. H starts at
``harmonics_min`` and rises (×``growth``, at most ``harmonics_max``) until the energy in the top
quarter of the harmonics (at least one) is below ``tail_tol`` times the energy of all harmonics
k ≥ 1, summed over the DOFs:

    ε_H = Σ_{j > H − ⌈H/4⌉} Σ_a (Q_cj,a² + Q_sj,a²) / Σ_{j ≥ 1} Σ_a (Q_cj,a² + Q_sj,a²) ≤ tail_tol.

The AFT uses N = ``samples_per_harmonic``·H samples per base period (a stated multiple of H). For
a piecewise law with exact piece derivatives, the AFT Jacobian is the exact derivative of the
discrete residual on each piece (the kinks fall between samples for almost every q), so Newton
converges quadratically (Krack & Gross, *Harmonic Balance for Nonlinear Vibration Problems*, 2019,
§3.2 on non-smooth AFT).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from thrustdyn.errors import ConvergenceError, InputError, ThrustdynError
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.harmonic_balance import (
    HarmonicBalance, HBSolution, feasible_step, linear_guess, make_solution,
)
from thrustdyn.solvers.static import static_equilibrium
from thrustdyn.solvers.system import MechanicalSystem, excitation_cos, excitation_sin


def check_subharmonic(k) -> int:
    """The sub-harmonic order k as an int, or an InputError (k must be an integer ≥ 1).

    Parameters
    ----------
    k : int
        Sub-harmonic order (period-k response).

    Returns
    -------
    int
        k.
    """
    if int(k) != k or k < 1:
        raise InputError("subharmonic", k, "must be an integer >= 1 (period-k response)")
    return int(k)


@dataclass(frozen=True)
class SubharmonicBalance(HarmonicBalance):
    """The HB residual with base frequency ω_b = Ω/k: the excitation on harmonic k of the base.

    Parameters
    ----------
    system : MechanicalSystem
    basis : FourierBasis
        Order H in the base (H ≥ k for a forced response).
    velocity_dependent, forced : bool
        As in HarmonicBalance.
    subharmonic : int
        k ≥ 1; k = 1 is HarmonicBalance itself.
    """

    subharmonic: int = 1
    """k: the excitation frequency is k times the base frequency."""

    def __post_init__(self):
        k = check_subharmonic(self.subharmonic)
        super().__post_init__()
        n = self.system.n_dof
        fe = np.zeros(n * self.basis.size)
        fe[:n] = np.asarray(self.system.static_force, dtype=float).reshape(n)
        if self.forced:
            if self.basis.harmonics < k:
                raise InputError("harmonics", self.basis.harmonics,
                                 f"must be >= the sub-harmonic order k = {k} of a forced response")
            fe[2 * k * n:(2 * k + 1) * n] = excitation_sin(self.system)
            fe[(2 * k - 1) * n:2 * k * n] = excitation_cos(self.system)
        object.__setattr__(self, "_fext", fe)


def resample_coefficients(q: np.ndarray, n_dof: int, harmonics_to: int,
                          stride: int = 1) -> np.ndarray:
    """Harmonic-major coefficients carried to another order, harmonic j moved to j·stride.

    stride = 1 truncates or pads with zeros (raising H); stride = k writes a period-1 series in
    the base Ω/k (harmonic j of Ω is harmonic j·k of Ω/k).

    Parameters
    ----------
    q : numpy.ndarray
        (n·(2H+1),) coefficients [m].
    n_dof : int
        n.
    harmonics_to : int
        Order of the result.
    stride : int
        Order multiplier.

    Returns
    -------
    numpy.ndarray
        (n·(2H_to+1),) coefficients [m].
    """
    Q = np.asarray(q, float).reshape(-1, n_dof)
    H_from = (Q.shape[0] - 1) // 2
    out = np.zeros((2 * harmonics_to + 1, n_dof))
    out[0] = Q[0]
    for j in range(1, H_from + 1):
        jj = j * stride
        if jj <= harmonics_to:
            out[2 * jj - 1] = Q[2 * j - 1]
            out[2 * jj] = Q[2 * j]
    return out.ravel()


def tail_energy_ratio(coefficients: np.ndarray) -> float:
    """ε_H: energy of the top ⌈H/4⌉ harmonics over the energy of all harmonics ≥ 1 (module doc).

    Parameters
    ----------
    coefficients : numpy.ndarray
        (2H+1, n) Fourier coefficients [m].

    Returns
    -------
    float
        ε_H [-] (0 for a static orbit, 1 for H = 0).
    """
    C = np.asarray(coefficients, float)
    H = (C.shape[0] - 1) // 2
    if H == 0:
        return 1.0
    e = C[1::2] ** 2 + C[2::2] ** 2  # (H, n)
    per_order = e.sum(axis=1)
    total = per_order.sum()
    if total == 0.0:
        return 0.0
    top = max(1, -(-H // 4))
    return float(per_order[H - top:].sum() / total)


@dataclass(frozen=True)
class AdaptiveHBSolution:
    """A periodic response of period k·2π/Ω at the harmonic order the tail test chose.

    Attributes
    ----------
    excitation_frequency_rad_s : float
        Ω [rad/s].
    subharmonic : int
        k: the base frequency of the series is Ω/k.
    solution : HBSolution
        The HB solution in the base (its omega_rad_s is Ω/k, its harmonics the chosen H).
    tail_energy_ratio : float
        ε_H at the chosen order [-].
    harmonics_tried : tuple of int
        The orders solved, last = chosen.
    """

    excitation_frequency_rad_s: float
    subharmonic: int
    solution: HBSolution
    tail_energy_ratio: float
    harmonics_tried: tuple = field(default=())

    @property
    def base_frequency_rad_s(self) -> float:
        """ω_b = Ω/k [rad/s]."""
        return self.solution.omega_rad_s

    @property
    def period_s(self) -> float:
        """T = 2πk/Ω [s]."""
        return 2.0 * np.pi / self.solution.omega_rad_s

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """x(t), shape (n, len t) [m]."""
        return self.solution.evaluate(t)


def newton_damped(hb: HarmonicBalance, q0: np.ndarray, omega: float, tol: float = 1e-10,
                  max_iter: int = 60) -> tuple[np.ndarray, int, float]:
    """Newton on the HB residual at fixed ω with backtracking on |R| (Armijo, halving).

    A piecewise law's residual is only piecewise smooth; a full Newton step that moves a kink
    across many samples can cycle, the backtracking on |R| cannot. Film-keeping steps as in
    newton_hb (feasible_step).

    Parameters
    ----------
    hb : HarmonicBalance
    q0 : numpy.ndarray
        Start coefficients [m].
    omega : float
        Base frequency [rad/s].
    tol : float
        Relative residual tolerance.
    max_iter : int
        Iterations.

    Returns
    -------
    q, iterations, residual
        As newton_hb.

    Raises
    ------
    ConvergenceError
        If the tolerance is not reached.
    """
    q = np.array(q0, dtype=float)
    R, J, _, _ = hb.residual(q, omega)
    scale = hb.force_scale(q, omega)
    rel = np.linalg.norm(R) / scale
    for it in range(1, max_iter + 1):
        if rel <= tol:
            return q, it - 1, rel
        try:
            dq = -np.linalg.solve(J, R)
        except np.linalg.LinAlgError:
            raise ConvergenceError("harmonic balance Newton", rel, tol, it, "singular Jacobian")
        alpha = feasible_step(hb, q, dq, omega)
        while alpha > 1e-6:
            R_new, J_new, _, _ = hb.residual(q + alpha * dq, omega)
            rel_new = np.linalg.norm(R_new) / scale
            if rel_new <= (1.0 - 1e-4 * alpha) * rel:
                break
            alpha *= 0.5
        else:
            raise ConvergenceError("harmonic balance Newton", rel, tol, it,
                                   f"no descent step at omega = {omega:g} rad/s")
        q, R, J, rel = q + alpha * dq, R_new, J_new, rel_new
    if rel <= tol:
        return q, max_iter, rel
    raise ConvergenceError("harmonic balance Newton", rel, tol, max_iter, f"omega = {omega:g} rad/s")


def aft_samples(harmonics: int, samples_per_harmonic: int) -> int:
    """AFT samples N = samples_per_harmonic·H (at least 2(2H+1), the exactness bound).

    Parameters
    ----------
    harmonics : int
        H.
    samples_per_harmonic : int
        N/H.

    Returns
    -------
    int
        N.
    """
    return max(int(samples_per_harmonic) * int(harmonics), 2 * (2 * int(harmonics) + 1))


def solve_hb_adaptive(system: MechanicalSystem, excitation_frequency_rad_s: float,
                      subharmonic: int = 1, q0: np.ndarray | None = None,
                      harmonics_min: int = 5, harmonics_max: int = 80, tail_tol: float = 1e-8,
                      samples_per_harmonic: int = 16, growth: float = 1.5, tol: float = 1e-10,
                      max_iter: int = 60) -> AdaptiveHBSolution:
    """Periodic response of period k·2π/Ω with H raised until the harmonic tail is below tail_tol.

    Parameters
    ----------
    system : MechanicalSystem
    excitation_frequency_rad_s : float
        Ω [rad/s], > 0.
    subharmonic : int
        k ≥ 1: the base frequency Ω/k.
    q0 : numpy.ndarray, optional
        Start coefficients in the base Ω/k (any order: resampled to harmonics_min) [m]; default
        the linearised period-1 response at the static equilibrium.
    harmonics_min, harmonics_max : int
        First and largest order H (≥ 1, harmonics_max ≥ harmonics_min).
    tail_tol : float
        Tolerance on ε_H (module docstring), > 0.
    samples_per_harmonic : int
        N/H of the AFT (≥ 5).
    growth : float
        Factor on H between tries (> 1; H rises by at least 1).
    tol, max_iter
        Newton tolerance (relative residual) and iterations per order.

    Returns
    -------
    AdaptiveHBSolution

    Raises
    ------
    InputError
        For k < 1, an H limit below 1 (or below k), a tail tolerance ≤ 0, samples_per_harmonic
        < 5, growth ≤ 1.
    ConvergenceError
        When Newton fails, or when ε_H is still above tail_tol at harmonics_max.
    """
    k = check_subharmonic(subharmonic)
    Omega = float(excitation_frequency_rad_s)
    if not np.isfinite(Omega) or Omega <= 0:
        raise InputError("excitation_frequency_rad_s", excitation_frequency_rad_s,
                         "must be a finite positive frequency")
    for name, value in (("harmonics_min", harmonics_min), ("harmonics_max", harmonics_max)):
        if int(value) != value or value < 1:
            raise InputError(name, value, "an H limit must be an integer >= 1")
        if value < k:
            raise InputError(name, value, f"must be >= the sub-harmonic order k = {k}")
    if harmonics_max < harmonics_min:
        raise InputError("harmonics_max", harmonics_max, f"must be >= harmonics_min = {harmonics_min}")
    if not tail_tol > 0:
        raise InputError("tail_tol", tail_tol, "must be > 0")
    if int(samples_per_harmonic) != samples_per_harmonic or samples_per_harmonic < 5:
        raise InputError("samples_per_harmonic", samples_per_harmonic, "must be an integer >= 5")
    if not growth > 1:
        raise InputError("growth", growth, "must be > 1")
    n = system.n_dof
    omega_b = Omega / k
    H = int(harmonics_min)
    if q0 is None:
        basis1 = FourierBasis(1, 16)
        q1 = linear_guess(system, basis1, Omega, static_equilibrium(system))
        q = resample_coefficients(q1, n, H, stride=k)
    else:
        q = resample_coefficients(q0, n, H)
    tried = []
    while True:
        basis = FourierBasis(H, aft_samples(H, samples_per_harmonic))
        hb = SubharmonicBalance(system, basis, subharmonic=k)
        q, it, rel = newton_damped(hb, q, omega_b, tol=tol, max_iter=max_iter)
        tried.append(H)
        eps = tail_energy_ratio(q.reshape(basis.size, n))
        if eps <= tail_tol:
            return AdaptiveHBSolution(Omega, k, make_solution(hb, q, omega_b, rel, it), eps,
                                      tuple(tried))
        if H >= harmonics_max:
            raise ConvergenceError("harmonic tail energy", eps, tail_tol, len(tried),
                                   f"at the H limit {harmonics_max}, Omega = {Omega:g} rad/s")
        H_new = min(int(harmonics_max), max(H + 1, int(np.ceil(growth * H))))
        q = resample_coefficients(q, n, H_new)
        H = H_new


def subharmonic_balance(system: MechanicalSystem, harmonics: int, subharmonic: int = 1,
                        samples_per_harmonic: int = 16) -> SubharmonicBalance:
    """The residual of order H in the base Ω/k with N = samples_per_harmonic·H AFT samples.

    Parameters
    ----------
    system : MechanicalSystem
    harmonics : int
        H ≥ max(1, k).
    subharmonic : int
        k ≥ 1.
    samples_per_harmonic : int
        N/H.

    Returns
    -------
    SubharmonicBalance
    """
    if int(harmonics) != harmonics or harmonics < 1:
        raise InputError("harmonics", harmonics, "an H limit must be an integer >= 1")
    basis = FourierBasis(int(harmonics), aft_samples(harmonics, samples_per_harmonic))
    return SubharmonicBalance(system, basis, subharmonic=check_subharmonic(subharmonic))


AFT_CHECK_MULTIPLE = 2
"""The accuracy check resamples the AFT at N' = AFT_CHECK_MULTIPLE·N + 1 samples (odd, so that
no check sample but τ = 0 is one of the solve's own)."""
AFT_CHECK_TOL = 1e-4
"""Largest relative HB residual at the check's samples of an orbit counted as resolved [-]."""
AFT_HARMONICS_MAX = 63
"""Largest H the AFT refinement raises an orbit to."""
AFT_SAMPLES_MAX = 4096
"""Largest number of AFT samples per base period the refinement raises an orbit to."""


def dense_residual(hb: HarmonicBalance, q: np.ndarray, omega: float,
                   multiple: int = AFT_CHECK_MULTIPLE) -> float:
    """The relative HB residual of an orbit at N' = multiple·N + 1 AFT samples (its own H).

    The AFT makes the residual exact for the N samples it uses; whether the orbit balances
    between them is the residual at other samples,

        ρ = ‖ω²·(D²⊗M)·q + P'·f(E'q, ω·E'Dq) − f_ext‖ / force_scale,

    with E', P' the synthesis and projection at N' samples. On a smooth law ρ falls
    spectrally with N; where the orbit crosses a jump of the law (a film's dry end) the
    projection of the step is a rectangle rule, so ρ falls only like 1/N and an orbit solved to
    1e-10 at its own samples can miss by 1e-2 between them.

    Parameters
    ----------
    hb : HarmonicBalance
        The residual the orbit was solved with (its basis gives H and N).
    q : numpy.ndarray
        (n·(2H+1),) coefficients [m].
    omega : float
        Base frequency [rad/s].
    multiple : int
        N'/N (≥ 2).

    Returns
    -------
    float
        ρ [-] (inf where the law cannot be evaluated at the check's samples).
    """
    if int(multiple) != multiple or multiple < 2:
        raise InputError("multiple", multiple, "must be an integer >= 2")
    basis = FourierBasis(hb.basis.harmonics, int(multiple) * hb.basis.n_samples + 1)
    check = replace(hb, basis=basis)
    try:
        R = check.residual(np.asarray(q, float), float(omega), with_jacobian=False)[0]
    except (ThrustdynError, ValueError):
        return float("inf")
    rho = float(np.linalg.norm(R) / check.force_scale(q, omega))
    return rho if np.isfinite(rho) else float("inf")


@dataclass(frozen=True)
class AFTResolution:
    """Whether an HB orbit balances between its AFT samples, and at which order it does.

    Attributes
    ----------
    resolved : bool
        The check residual (``dense_residual``) is at most the tolerance at the last order
        tried.
    dense_residual : float
        ρ of the orbit at its own H and N [-].
    refined_residual : float
        ρ at the last order tried (= dense_residual when nothing was raised) [-].
    harmonics, n_samples : int
        The last order tried (H, N).
    coefficients : numpy.ndarray
        (2H+1, n) the orbit at that order [m].
    tried : tuple of (int, int)
        The (H, N) solved, the orbit's own first.
    """

    resolved: bool
    dense_residual: float
    refined_residual: float
    harmonics: int
    n_samples: int
    coefficients: np.ndarray
    tried: tuple = field(default=())


def resolve_aft(system: MechanicalSystem, coefficients: np.ndarray, omega_rad_s: float,
                n_samples: int, tol: float = AFT_CHECK_TOL,
                harmonics_max: int = AFT_HARMONICS_MAX, samples_max: int = AFT_SAMPLES_MAX,
                subharmonic: int = 1, newton_tol: float = 1e-10) -> AFTResolution:
    """Check an HB orbit between its samples and raise H and the samples until it balances.

    ρ (``dense_residual``) of the orbit at (H, N); while ρ > tol, H doubles (at most
    ``harmonics_max``) and N rises ×4 (at most ``samples_max``, and at least the exactness
    bound of the new H: ρ falls like 1/N across a jump, so N leads), the orbit is re-solved at the same frequency by damped Newton
    (``newton_damped``) from its coefficients carried to the new order, and ρ is checked
    again; it stops at the caps or where Newton fails. An orbit across a jump of the law needs
    N of order ΔF/(tol·force scale) samples: one the caps do not reach is reported unresolved,
    for a method that locates the jumps (event-located time integration) to answer.

    Parameters
    ----------
    system : MechanicalSystem
    coefficients : numpy.ndarray
        (2H+1, n) the orbit [m] (harmonic-major).
    omega_rad_s : float
        Its base frequency [rad/s] (the excitation's over ``subharmonic``).
    n_samples : int
        The AFT samples it was solved with.
    tol : float
        Largest ρ of a resolved orbit (> 0).
    harmonics_max, samples_max : int
        Caps of the refinement.
    subharmonic : int
        k of the base frequency (SubharmonicBalance).
    newton_tol : float
        Relative residual of the re-solves at their own samples.

    Returns
    -------
    AFTResolution

    Raises
    ------
    InputError
        For tol ≤ 0 or caps below the orbit's own order.
    """
    C = np.asarray(coefficients, float)
    n = int(system.n_dof)
    H = (C.shape[0] - 1) // 2
    N = int(n_samples)
    if not tol > 0:
        raise InputError("tol", tol, "must be > 0")
    if harmonics_max < H:
        raise InputError("harmonics_max", harmonics_max, f"must be >= the orbit's H = {H}")
    if samples_max < N:
        raise InputError("samples_max", samples_max, f"must be >= the orbit's N = {N}")
    k = check_subharmonic(subharmonic)
    w = float(omega_rad_s)
    q = C.ravel()
    hb = SubharmonicBalance(system, FourierBasis(H, N), subharmonic=k)
    rho0 = rho = dense_residual(hb, q, w)
    tried = [(H, N)]
    while rho > tol and (H < harmonics_max or N < samples_max):
        H_new = min(int(harmonics_max), 2 * H)
        N_new = min(int(samples_max), max(4 * N, aft_samples(H_new, 5)))
        if N_new < 2 * (2 * H_new + 1):
            break
        hb_new = SubharmonicBalance(system, FourierBasis(H_new, N_new), subharmonic=k)
        try:
            q_new, _, _ = newton_damped(hb_new, resample_coefficients(q, n, H_new), w,
                                        tol=newton_tol)
        except (ThrustdynError, ValueError, np.linalg.LinAlgError):
            break  # not converged, or an orbit beyond the law's positions: unresolved
        H, N, q, hb = H_new, N_new, q_new, hb_new
        tried.append((H, N))
        rho = dense_residual(hb, q, w)
    return AFTResolution(bool(rho <= tol), rho0, rho, H, N, q.reshape(-1, n), tuple(tried))


@dataclass(frozen=True)
class ResponseResolution:
    """``resolve_aft`` at every point of a branch (a frequency response).

    Attributes
    ----------
    dense_residual : numpy.ndarray
        (p,) ρ of each point at its own H and N [-].
    refined_residual : numpy.ndarray
        (p,) ρ at the last order tried [-].
    resolved : numpy.ndarray
        (p,) bool.
    harmonics, n_samples : numpy.ndarray
        (p,) int, the last order tried.
    tol : float
        The tolerance on ρ [-].
    """

    dense_residual: np.ndarray
    refined_residual: np.ndarray
    resolved: np.ndarray
    harmonics: np.ndarray
    n_samples: np.ndarray
    tol: float

    @property
    def unresolved(self) -> np.ndarray:
        """Indices of the points not resolved."""
        return np.flatnonzero(~self.resolved)


def resolve_response(system: MechanicalSystem, omega_rad_s: np.ndarray,
                     coefficients_m: np.ndarray, n_samples: int, tol: float = AFT_CHECK_TOL,
                     harmonics_max: int = AFT_HARMONICS_MAX,
                     samples_max: int = AFT_SAMPLES_MAX,
                     max_refined: int | None = None) -> ResponseResolution:
    """``resolve_aft`` at each point of a period-1 branch.

    Every point is checked at its own order; at most ``max_refined`` of those that miss (the
    largest ρ first) are refined, the others stay unresolved (their refined_residual is their
    own ρ).

    Parameters
    ----------
    system : MechanicalSystem
    omega_rad_s : numpy.ndarray
        (p,) the points' frequencies [rad/s].
    coefficients_m : numpy.ndarray
        (p, 2H+1, n) their coefficients [m].
    n_samples : int
        The branch's AFT samples.
    tol, harmonics_max, samples_max
        As in resolve_aft.
    max_refined : int, optional
        Largest number of points refined (None: all that miss).

    Returns
    -------
    ResponseResolution
    """
    W = np.asarray(omega_rad_s, float)
    Cs = np.asarray(coefficients_m, float)
    out = [resolve_aft(system, C, w, n_samples, tol, (C.shape[0] - 1) // 2, n_samples)
           for w, C in zip(W, Cs)]  # the check alone: caps at the point's own order
    missing = [i for i in np.argsort([-r.dense_residual for r in out]) if not out[i].resolved]
    for i in missing[:len(missing) if max_refined is None else int(max_refined)]:
        out[i] = resolve_aft(system, Cs[i], W[i], n_samples, tol, harmonics_max, samples_max)
    return ResponseResolution(np.array([r.dense_residual for r in out]),
                              np.array([r.refined_residual for r in out]),
                              np.array([r.resolved for r in out], bool),
                              np.array([r.harmonics for r in out], int),
                              np.array([r.n_samples for r in out], int), float(tol))
