"""A branch of period-k responses over the excitation frequency, with Floquet multipliers.

Pseudo-arclength continuation (solvers/arclength.py) of the sub-harmonic HB residual
(solvers/adaptive_harmonics.py) in the unknowns y = [q, ω_b], ω_b = Ω/k, at a fixed order H (the
adaptive order of the start point, or given). The multipliers of each point are the eigenvalues of
the monodromy matrix over the orbit's period T = 2π/ω_b (the Magnus integrator of
solvers/stability.monodromy_matrices_magnus with 32 times its smooth steps, monodromy_steps:
no selection of Hill exponents, whose truncated spectrum converges slowly for a piecewise law;
for a law continuous in the state no saltation correction is needed).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.solvers.adaptive_harmonics import (
    SubharmonicBalance, check_subharmonic, newton_damped, resample_coefficients, solve_hb_adaptive,
    subharmonic_balance,
)
from thrustdyn.solvers.arclength import Arclength, ArclengthOptions
from thrustdyn.solvers.fourier import series_extrema
from thrustdyn.solvers.product_spectrum import product_eigenvector, product_spectrum
from thrustdyn.solvers.stability import (
    floquet_spectra_magnus, magnus_physical_step_matrices, monodromy_matrices_magnus,
    monodromy_steps,
)
from thrustdyn.solvers.system import MechanicalSystem


@dataclass(frozen=True)
class PeriodicBranch:
    """Points of a branch of period-k responses, in order along the branch.

    Attributes
    ----------
    excitation_frequency_rad_s : numpy.ndarray
        (p,) Ω [rad/s].
    subharmonic : int
        k: each orbit has period 2πk/Ω.
    coefficients : numpy.ndarray
        (p, 2H+1, n) Fourier coefficients in the base Ω/k [m].
    amplitude_m : numpy.ndarray
        (p, n) zero-to-peak (max − min)/2 [m].
    multipliers : numpy.ndarray
        (p, 2n) Floquet multipliers over the orbit's period [-], by decreasing modulus.
    stable : numpy.ndarray
        (p,) every |μ| < 1.
    harmonics, n_samples : int
        H and the AFT samples N of the base.
    message : str
        Why the continuation stopped ("" at the frequency bound).
    """

    excitation_frequency_rad_s: np.ndarray
    subharmonic: int
    coefficients: np.ndarray
    amplitude_m: np.ndarray
    multipliers: np.ndarray
    stable: np.ndarray
    harmonics: int
    n_samples: int
    message: str = ""


def sorted_multipliers(multipliers: np.ndarray) -> np.ndarray:
    """Multipliers by decreasing modulus, ties by decreasing real part then imaginary part
    rounded (a stable order independent of round-off within a conjugate pair).

    Parameters
    ----------
    multipliers : numpy.ndarray
        (2n,) complex multipliers [-].

    Returns
    -------
    numpy.ndarray
        The same, sorted.
    """
    mu = np.asarray(multipliers)
    with np.errstate(over="ignore", invalid="ignore"):  # inf multipliers: unstable beyond range
        key = np.lexsort((-np.round(mu.imag, 12), -np.round(mu.real, 12),
                          -np.round(np.abs(mu), 12)))
    return mu[key]


def monodromy(hb: SubharmonicBalance, points: np.ndarray) -> np.ndarray:
    """Monodromy matrices of points y = [q, ω_b] by the Magnus method (monodromy_steps).

    Parameters
    ----------
    hb : SubharmonicBalance
    points : numpy.ndarray
        (p, m+1) or (m+1,) points: coefficients [m] then ω_b [rad/s].

    Returns
    -------
    numpy.ndarray
        (p, 2n, 2n) Φ(T) in the Magnus integrator's balanced state (same eigenvalues as the
        physical one, not the same eigenvectors).
    """
    with np.errstate(over="ignore", invalid="ignore"):  # beyond range: inf multipliers
        return monodromy_matrices_magnus(hb, np.atleast_2d(points),
                                         monodromy_steps(hb.basis.harmonics))


def _multipliers(hb: SubharmonicBalance, points: np.ndarray) -> np.ndarray:
    """(p, 2n) multipliers of the monodromy's steps (:func:`monodromy`'s), from the steps
    without forming their product (solvers.stability.floquet_spectra_magnus)."""
    return floquet_spectra_magnus(hb, np.atleast_2d(points),
                                  monodromy_steps(hb.basis.harmonics)).multipliers


def floquet_multipliers(hb: SubharmonicBalance, q: np.ndarray, omega_b: float) -> np.ndarray:
    """The 2n multipliers of the orbit (q, ω_b), of the monodromy's steps (from the steps,
    solvers/product_spectrum.py), sorted.

    Parameters
    ----------
    hb : SubharmonicBalance
    q : numpy.ndarray
        Coefficients in the base [m].
    omega_b : float
        Base frequency [rad/s].

    Returns
    -------
    numpy.ndarray
        (2n,) complex multipliers [-].
    """
    return sorted_multipliers(_multipliers(hb, np.append(q, omega_b)[None])[0])


def floquet_vector_at_start(hb, q: np.ndarray, omega_b: float, multiplier: complex) -> np.ndarray:
    """The Floquet vector at t = 0 for the multiplier nearest ``multiplier`` (the eigenvector
    of the monodromy), normalised, real part (for a real multiplier), sign fixed by its largest
    entry.

    Taken from the monodromy's steps without forming their product: the Magnus steps (with the
    saltation matrices of declared jump crossings) in the physical state (x, v)
    (solvers.stability.magnus_physical_step_matrices), their spectrum
    (solvers.product_spectrum.product_spectrum) for the multiplier nearest the target, and its
    eigenvector from the cyclic system of the steps (product_eigenvector). The eigenvector of
    the formed monodromy carries an error ≈ ε·|ρ_max| over the gap, so it is lost where the
    target (e.g. −1 at a period doubling) lies far below the largest multiplier.

    Parameters
    ----------
    hb : SubharmonicBalance
    q : numpy.ndarray
        Coefficients [m].
    omega_b : float
        Base frequency [rad/s].
    multiplier : complex
        The target μ.

    Returns
    -------
    numpy.ndarray
        (2n,) [x; v] of the Floquet solution at t = 0 (unit norm in the state scaled by
        [1, 1/ω_b]).
    """
    point = np.append(np.asarray(q, float).ravel(), omega_b)
    F = magnus_physical_step_matrices(hb, point, monodromy_steps(hb.basis.harmonics))
    with np.errstate(over="ignore", invalid="ignore"):
        rho = product_spectrum(F).multipliers
    rho = complex(rho[int(np.argmin(np.abs(rho - multiplier)))])
    if abs(rho.imag) <= 1e-12 * abs(rho):
        rho = complex(rho.real)
    v = product_eigenvector(F, rho)
    v = v * np.exp(-1j * np.angle(v[int(np.argmax(np.abs(v)))]))
    v = np.real(v)
    n = hb.n_dof
    v = v / np.linalg.norm(np.concatenate([v[:n], v[n:] / omega_b]))
    return v * np.sign(v[int(np.argmax(np.abs(v)))])


class PeriodicContinuation:
    """The continuation problem of one branch: residual, scales and the arclength engine.

    Parameters
    ----------
    hb : SubharmonicBalance
    amplitude_scale_m : float
        Scale of the coefficients [m].
    omega_scale_rad_s : float
        Scale of ω_b [rad/s].
    options : ArclengthOptions
    """

    def __init__(self, hb: SubharmonicBalance, amplitude_scale_m: float,
                 omega_scale_rad_s: float, options: ArclengthOptions):
        self.hb = hb
        m = hb.size
        self.scale = np.append(np.full(m, amplitude_scale_m), omega_scale_rad_s)
        self._J = np.empty((m, m + 1))
        self._fs = None
        self.engine = Arclength(self._fun, self.scale, options, prescaled=True)

    def _fun(self, y):
        R, Jq, Jw, _ = self.hb.residual(y[:-1], y[-1])
        if self._fs is None:
            self._fs = self.hb.force_scale(y[:-1], y[-1])
        self._J[:, :-1] = Jq
        self._J[:, -1] = Jw
        return R / self._fs, self._J * (self.scale / self._fs)

    def point_between(self, y_a: np.ndarray, y_b: np.ndarray, s: float) -> np.ndarray | None:
        """The branch point whose projection on the chord y_a → y_b is at fraction s of it (the
        corrector with the hyperplane through y_a + s·(y_b − y_a) normal to the chord)."""
        za, zb = y_a / self.scale, y_b / self.scale
        c = (zb - za) / np.linalg.norm(zb - za)
        z0 = za + s * (zb - za)
        ok, z, _, _ = self.engine.correct(z0, c, constraint=(c, z0))
        return z * self.scale if ok else None


def branch_from_points(hb: SubharmonicBalance, ys: list, message: str = "") -> PeriodicBranch:
    """The PeriodicBranch of converged points y = [q, ω_b] (multipliers computed here).

    Parameters
    ----------
    hb : SubharmonicBalance
    ys : list of numpy.ndarray
        Points [q, ω_b] ([m], [rad/s]).
    message : str
        Why the continuation stopped.

    Returns
    -------
    PeriodicBranch
    """
    n, K = hb.n_dof, hb.basis.size
    Y = np.array(ys)
    C = Y[:, :-1].reshape(-1, K, n)
    xmax, xmin = series_extrema(hb.basis, C)
    mult = np.array([sorted_multipliers(m) for m in _multipliers(hb, Y)])
    k = hb.subharmonic
    return PeriodicBranch(excitation_frequency_rad_s=Y[:, -1] * k, subharmonic=k,
                          coefficients=C, amplitude_m=(xmax - xmin) / 2, multipliers=mult,
                          stable=np.max(np.abs(mult), axis=1) < 1.0 - 1e-9,
                          harmonics=hb.basis.harmonics, n_samples=hb.basis.n_samples,
                          message=message)


def periodic_branch(system: MechanicalSystem, frequency_range_rad_s: tuple[float, float],
                    subharmonic: int = 1, harmonics: int | None = None,
                    q0: np.ndarray | None = None, samples_per_harmonic: int = 16,
                    tail_tol: float = 1e-8, harmonics_max: int = 80, ds: float = 0.05,
                    ds_max: float = 0.2, max_points: int = 3000, tol: float = 1e-10,
                    amplitude_scale_m: float | None = None,
                    on_point: Callable | None = None) -> tuple[PeriodicBranch, PeriodicContinuation]:
    """Continue the period-k responses from Ω_start to Ω_end (either order) with multipliers.

    Parameters
    ----------
    system : MechanicalSystem
    frequency_range_rad_s : tuple of float
        (Ω_start, Ω_end) [rad/s], positive and distinct: the branch starts at Ω_start.
    subharmonic : int
        k ≥ 1.
    harmonics : int, optional
        H of the base; default the adaptive order at Ω_start (tail_tol, harmonics_max).
    q0 : numpy.ndarray, optional
        Start coefficients in the base [m].
    samples_per_harmonic : int
        AFT samples per harmonic.
    tail_tol, harmonics_max
        Of the adaptive start (solve_hb_adaptive).
    ds, ds_max, max_points, tol
        Arclength step control and Newton tolerance (ArclengthOptions).
    amplitude_scale_m : float, optional
        Scale of the coefficients [m] (default: the norm of the start's dynamic part).
    on_point : callable, optional
        on_point(y, t) -> str or None, as Arclength.run (a string stops the branch).

    Returns
    -------
    branch : PeriodicBranch
    problem : PeriodicContinuation
        The residual and engine (for locating bifurcations on this branch).

    Raises
    ------
    InputError
        For a bad range, k < 1 or an H limit below 1.
    """
    k = check_subharmonic(subharmonic)
    lo_hi = tuple(float(v) for v in frequency_range_rad_s)
    if len(lo_hi) != 2 or not all(np.isfinite(lo_hi)) or min(lo_hi) <= 0 or lo_hi[0] == lo_hi[1]:
        raise InputError("frequency_range_rad_s", frequency_range_rad_s,
                         "must be two distinct positive frequencies")
    W0, W1 = lo_hi
    n = system.n_dof
    if harmonics is None:
        start = solve_hb_adaptive(system, W0, k, q0=q0, harmonics_min=max(5, k),
                                  harmonics_max=harmonics_max, tail_tol=tail_tol,
                                  samples_per_harmonic=samples_per_harmonic, tol=tol)
        hb = subharmonic_balance(system, start.solution.harmonics, k, samples_per_harmonic)
        q = start.solution.q
    else:
        hb = subharmonic_balance(system, harmonics, k, samples_per_harmonic)
        if q0 is None:
            q0 = solve_hb_adaptive(system, W0, k, harmonics_min=harmonics, harmonics_max=harmonics,
                                   tail_tol=1.0, samples_per_harmonic=samples_per_harmonic).solution.q
        q, _, _ = newton_damped(hb, resample_coefficients(q0, n, harmonics), W0 / k, tol=tol)
    if amplitude_scale_m is None:
        amplitude_scale_m = max(float(np.linalg.norm(q[n:])), 1e-300)
    problem = PeriodicContinuation(hb, amplitude_scale_m, abs(W1 - W0) / k,
                                   ArclengthOptions(ds=ds, ds_max=ds_max, max_points=max_points,
                                                    tol=tol))
    t0 = np.zeros(hb.size + 1)
    t0[-1] = 1.0 if W1 > W0 else -1.0
    lo, hi = sorted((W0 / k, W1 / k))
    br = problem.engine.run(np.append(q, W0 / k), t0, bounds={hb.size: (lo, hi)},
                            on_point=on_point)
    return branch_from_points(hb, br.y, br.message), problem
