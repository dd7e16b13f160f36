"""Hopf points of a parametrised MechanicalSystem: where the static state loses stability to
an oscillation, located along a static parameter p, with their first Lyapunov coefficient.

The system at p is M(p)·x'' + f(x, x'; p) = f_static(p); in the state y = (x, v) it reads
y' = F(y) = (v, M⁻¹(f_static − f(x, v))), with the Jacobian A = [[0, I], [−M⁻¹K, −M⁻¹C]],
K = ∂f/∂x, C = ∂f/∂v (the system's exact Jacobians). A system with first-order DOFs
(solvers.system ``first_order_dofs``) has the state y = (x, v_I) of
solvers.system.FirstOrderForm instead (its Jacobian, q = (φ, iω₀φ_I), p from Aᵀ by inverse
iteration); the rest is the same.

1. The static state x*(p) is followed along a grid of p (solvers.static, each solve started
   from its neighbour's) and the linear modes of its linearisation computed (solvers.linear).
   A step whose Newton fails is halved (up to MAX_STEP_HALVINGS times). Where the state
   cannot be followed any further (its Newton fails, or the system at p cannot be built
   because its films close: ConvergenceError, FilmClosureError) the scan ends there in
   that direction and says so (``HopfScan.ends``): the values beyond are not scanned, and no
   Hopf point is claimed absent there. At the start value such a failure is raised.
   The monitor g(p) = max Re λ over the underdamped modes (complex pairs) changes sign where
   a pair crosses the imaginary axis; real eigenvalues (static folds) are not Hopf points.
2. Each sign change is located by Illinois regula falsi on g(p) until the bracket is below the
   stated tolerance on p and |g| ≤ ``growth_tol_1_s``; a bracket that shrinks while g stays
   away from zero (a pair turning real, a jump) is a ConvergenceError with |g|, never a
   missing point.
3. The first Lyapunov coefficient (Kuznetsov, *Elements of Applied Bifurcation Theory*,
   3rd ed., 2004, eq. 3.20):

       ℓ₁ = 1/(2ω₀)·Re[⟨p, C(q, q, q̄)⟩ − 2⟨p, B(q, A⁻¹B(q, q̄))⟩
                         + ⟨p, B(q̄, (2iω₀I − A)⁻¹B(q, q))⟩],

   A·q = iω₀q, Aᵀ·p = −iω₀p, ⟨p, q⟩ = p̄ᵀq = 1, B and C the second and third derivatives of
   F at the Hopf point. Here B(u, w) = (∂A/∂y·w)·u and C(u, v, w) = (∂²A/∂y²·[v, w])·u are
   central finite differences of the exact Jacobian A along the directions (step h in units of
   a length scale L, relative to it), Richardson-extrapolated from the steps h and 2h: exact
   for polynomial forces up to cubic, O(h⁴) otherwise; the extrapolation's correction is
   reported as the error estimate. q is normalised by its position part: q = (φ, iω₀φ) with
   ‖φ‖₂ = 1 [m/m], so the small cycle is x(t) ≈ x* + 2r·Re(φ e^{iω₀t}) with
   r² = −Re λ(p)/(ω₀ℓ₁) (ℓ₁ in 1/(s·m²) for positions in metres). ℓ₁ < 0: supercritical (a
   stable cycle grows as √|p − p_c| where the static state is unstable); ℓ₁ > 0: subcritical
   (an unstable cycle where the static state is stable: sudden onset and hysteresis).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import xarray as xr

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError
from thrustdyn.solvers.linear import linear_modes_at
from thrustdyn.solvers.static import solve_static
from thrustdyn.solvers.system import FirstOrderForm, MechanicalSystem, first_order_dofs
from thrustdyn.units import hz_to_rad_s, rad_s_to_hz

CRITICALITIES = ("supercritical", "subcritical", "degenerate")
"""Labels of a Hopf point: ℓ₁ < 0, ℓ₁ > 0, or ℓ₁ indistinguishable from 0."""

DEGENERACY = 1e-8
"""|ℓ₁|·L²/ω₀ below which a Hopf point is degenerate (a sign of round-off never labels it)."""


@dataclass(frozen=True)
class HopfPoint:
    """A Hopf point: a complex pair of the linearised static state on the imaginary axis.

    Attributes
    ----------
    parameter : str
        Name of the parameter p (with its unit suffix, e.g. ``load_N``).
    value : float
        p_c [parameter units], located within ``tolerance``.
    frequency_Hz : float
        Im λ/2π at p_c [Hz]: the frequency of the small limit cycles born there.
    first_lyapunov_coefficient : float
        ℓ₁ [1/(s·m²)] with the position part of the eigenvector of unit norm (module
        docstring).
    lyapunov_error : float
        Estimate of the finite-difference error of ℓ₁ (same units).
    criticality : str
        'supercritical' (ℓ₁ < 0), 'subcritical' (ℓ₁ > 0) or 'degenerate' (|ℓ₁| within its
        error, or |ℓ₁|·L² ≤ DEGENERACY·ω₀: no cubic saturation at the length scale L).
    crossing_rate : float
        d(Re λ)/dp at p_c [1/s per parameter unit] (central difference, step 10³ × the
        requested tolerance on p).
    state_m : numpy.ndarray
        Static state x*(p_c), shape (n,) [m].
    shape : numpy.ndarray
        φ, complex (n,): position part of the critical eigenvector, ‖φ‖₂ = 1, its largest
        entry real and positive.
    residual_1_s : float
        |Re λ| at p_c [1/s].
    tolerance : float
        Error bound of value [parameter units]: the final bracket width, or |Re λ|/|secant
        slope| of the last two evaluations if smaller (both ≤ the requested tolerance).
    """

    parameter: str
    value: float
    frequency_Hz: float
    first_lyapunov_coefficient: float
    lyapunov_error: float
    criticality: str
    crossing_rate: float
    state_m: np.ndarray
    shape: np.ndarray
    residual_1_s: float
    tolerance: float

    @property
    def omega_rad_s(self) -> float:
        """ω₀ = 2π·frequency_Hz [rad/s]."""
        return float(hz_to_rad_s(self.frequency_Hz))

    def amplitude_estimate_m(self, value: float) -> np.ndarray:
        """Zero-to-peak amplitude of each DOF of the small cycle at p from the normal form.

        A = 2|φ|·√(−(dRe λ/dp)·(p − p_c)/(ω₀ℓ₁)) (module docstring); NaN on the side of p_c
        where no small cycle exists, or at a degenerate point.

        Parameters
        ----------
        value : float
            Parameter p [parameter units], near p_c.

        Returns
        -------
        numpy.ndarray
            (n,) amplitudes [m].
        """
        l1 = self.first_lyapunov_coefficient
        r2 = -self.crossing_rate * (value - self.value) / (self.omega_rad_s * l1) if l1 else -1.0
        if self.criticality == "degenerate" or r2 < 0:
            return np.full(self.state_m.size, np.nan)
        return 2.0 * np.abs(self.shape) * np.sqrt(r2)

    def as_record(self) -> dict:
        """The JSON record {"value", "frequency_Hz", "criticality", ...} of issue 22."""
        return {"value": float(self.value), "frequency_Hz": float(self.frequency_Hz),
                "criticality": self.criticality,
                "first_lyapunov_coefficient": float(self.first_lyapunov_coefficient)}


@dataclass(frozen=True)
class HopfScan:
    """The static state and its critical eigenvalue along p, and the Hopf points found.

    Attributes
    ----------
    parameter : str
        Name of p (with its unit suffix).
    values : numpy.ndarray
        Grid of p [parameter units], increasing.
    states_m : numpy.ndarray
        (n_values, n) static state x*(p) [m].
    critical_growth_rate_1_s : numpy.ndarray
        max Re λ over the complex pairs at each p [1/s] (NaN where there is none).
    critical_frequency_Hz : numpy.ndarray
        Im λ/2π of that pair [Hz].
    points : tuple of HopfPoint
        In increasing p.
    ends : tuple of ScanEnd
        Where the static state could not be followed (at most one per direction); empty when
        the whole range was scanned.
    """

    parameter: str
    values: np.ndarray
    states_m: np.ndarray
    critical_growth_rate_1_s: np.ndarray
    critical_frequency_Hz: np.ndarray
    points: tuple[HopfPoint, ...]
    ends: tuple = ()

    @property
    def scanned_range(self) -> tuple[float, float]:
        """(first, last) value of p at which the static state was followed."""
        return float(self.values[0]), float(self.values[-1])

    def to_dataset(self) -> xr.Dataset:
        """The scan as an xarray.Dataset (dims ``value``, ``dof``, ``hopf``)."""
        ds = hopf_points_dataset(self.points, self.states_m.shape[1])
        return ds.assign(
            state=(("value", "dof"), self.states_m, {"units": "m"}),
            critical_growth_rate=("value", self.critical_growth_rate_1_s, {"units": "1/s"}),
            critical_frequency=("value", self.critical_frequency_Hz, {"units": "Hz"}),
        ).assign_coords(value=self.values).assign_attrs(
            parameter=self.parameter,
            scan_ends=[f"{e.last_value!r}|{e.failed_value!r}|{e.reason}" for e in self.ends])

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "HopfScan":
        """The scan written by :meth:`to_dataset`."""
        return cls(parameter=str(ds.attrs["parameter"]), values=np.asarray(ds["value"], float),
                   states_m=np.asarray(ds["state"], float),
                   critical_growth_rate_1_s=np.asarray(ds["critical_growth_rate"], float),
                   critical_frequency_Hz=np.asarray(ds["critical_frequency"], float),
                   points=hopf_points_from_dataset(ds),
                   ends=tuple(ScanEnd(float(a), float(b), reason) for a, b, reason in
                              (str(e).split("|", 2) for e in np.atleast_1d(
                                  ds.attrs.get("scan_ends", [])) if str(e))))


@dataclass(frozen=True)
class ScanEnd:
    """Where a Hopf scan stopped following the static state in one direction.

    Attributes
    ----------
    last_value : float
        The last value of p with a static state [parameter units].
    failed_value : float
        The next grid value, where it could not be followed.
    reason : str
        The error there (its message).
    """

    last_value: float
    failed_value: float
    reason: str

    @property
    def text(self) -> str:
        """One sentence for warnings and reports."""
        return (f"the static state was followed to {self.last_value:.6g} and not to "
                f"{self.failed_value:.6g} ({self.reason}): the scan ends there, Hopf points "
                "beyond are not sought")


def hopf_points_dataset(points, n_dof: int) -> xr.Dataset:
    """Hopf points as ``hopf_*`` variables on dims ``hopf`` and ``dof``.

    Parameters
    ----------
    points : sequence of HopfPoint
        The points (one parameter).
    n_dof : int
        Number of DOFs n.

    Returns
    -------
    xarray.Dataset
        With attribute ``hopf_parameter``.
    """
    pts = tuple(points)
    n = int(n_dof)

    def col(attr):
        return np.array([getattr(p, attr) for p in pts], float)

    def rows(fn):
        return np.array([fn(p) for p in pts], float).reshape(-1, n)

    return xr.Dataset(
        {
            "hopf_value": ("hopf", col("value")),
            "hopf_frequency": ("hopf", col("frequency_Hz"), {"units": "Hz"}),
            "hopf_lyapunov": ("hopf", col("first_lyapunov_coefficient"), {"units": "1/(s m2)"}),
            "hopf_lyapunov_error": ("hopf", col("lyapunov_error"), {"units": "1/(s m2)"}),
            "hopf_criticality": ("hopf", np.array([p.criticality for p in pts], dtype=str)),
            "hopf_crossing_rate": ("hopf", col("crossing_rate")),
            "hopf_state": (("hopf", "dof"), rows(lambda p: p.state_m), {"units": "m"}),
            "hopf_shape_real": (("hopf", "dof"), rows(lambda p: p.shape.real)),
            "hopf_shape_imag": (("hopf", "dof"), rows(lambda p: p.shape.imag)),
            "hopf_residual": ("hopf", col("residual_1_s"), {"units": "1/s"}),
            "hopf_tolerance": ("hopf", col("tolerance")),
        },
        coords={"dof": np.arange(n), "hopf": np.arange(len(pts))},
        attrs={"hopf_parameter": pts[0].parameter if pts else ""},
    )


def hopf_points_from_dataset(ds: xr.Dataset) -> tuple[HopfPoint, ...]:
    """The Hopf points written by :func:`hopf_points_dataset`.

    Parameters
    ----------
    ds : xarray.Dataset
        With the ``hopf_*`` variables.

    Returns
    -------
    tuple of HopfPoint
    """
    if "hopf" not in ds.dims:
        return ()
    name = str(ds.attrs.get("hopf_parameter", ""))
    return tuple(
        HopfPoint(
            parameter=name, value=float(ds["hopf_value"][i]),
            frequency_Hz=float(ds["hopf_frequency"][i]),
            first_lyapunov_coefficient=float(ds["hopf_lyapunov"][i]),
            lyapunov_error=float(ds["hopf_lyapunov_error"][i]),
            criticality=str(ds["hopf_criticality"].values[i]),
            crossing_rate=float(ds["hopf_crossing_rate"][i]),
            state_m=np.asarray(ds["hopf_state"][i], float),
            shape=np.asarray(ds["hopf_shape_real"][i], float)
            + 1j * np.asarray(ds["hopf_shape_imag"][i], float),
            residual_1_s=float(ds["hopf_residual"][i]),
            tolerance=float(ds["hopf_tolerance"][i]),
        )
        for i in range(ds.sizes["hopf"])
    )


def check_parameter_range(parameter: str, parameter_range, start: float | None = None):
    """(lo, hi, start) of a parameter range that brackets its start value.

    Parameters
    ----------
    parameter : str
        Name of the parameter (named in the error).
    parameter_range : tuple of float
        (lo, hi), finite, lo < hi.
    start : float, optional
        Start value (default lo), lo ≤ start ≤ hi.

    Returns
    -------
    tuple of float

    Raises
    ------
    InputError
        Naming the parameter, for a range that is not two finite increasing numbers or does
        not bracket the start value.
    """
    try:
        lo, hi = (float(v) for v in parameter_range)
    except (TypeError, ValueError):
        raise InputError(f"{parameter} range", parameter_range, "must be two numbers (lo, hi)") \
            from None
    if not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo:
        raise InputError(f"{parameter} range", parameter_range,
                         "must be two finite numbers with lo < hi")
    start = lo if start is None else float(start)
    if not lo <= start <= hi:
        raise InputError(f"{parameter} range", parameter_range,
                         f"does not bracket the start value {parameter} = {start:g}")
    return lo, hi, start


@dataclass(frozen=True)
class _Linearisation:
    x: np.ndarray
    growth: float  # max Re λ over the complex pairs [1/s] (nan: none)
    lam: complex  # that eigenvalue (Im > 0)
    shape: np.ndarray  # its position shape


def _linearise(system: MechanicalSystem, x0) -> _Linearisation:
    try:
        x = solve_static(system, x0).x
    except ConvergenceError:
        if x0 is None:
            raise
        # the neighbour's state may lie outside this system's model (tables rebuilt at each
        # value): start again from the system's own reference position
        x = solve_static(system, None).x
    modes = linear_modes_at(system, x)
    under = np.flatnonzero(~modes.overdamped & (modes.damped_frequency_Hz > 0))
    if under.size == 0:
        return _Linearisation(x, np.nan, complex(np.nan), np.zeros(system.n_dof, complex))
    wn = hz_to_rad_s(modes.natural_frequency_Hz[under])
    re = -modes.damping_ratio[under] * wn
    k = int(np.argmax(re))
    lam = complex(re[k], hz_to_rad_s(modes.damped_frequency_Hz[under[k]]))
    return _Linearisation(x, float(re[k]), lam, modes.shapes[:, under[k]])


def _matrices(system: MechanicalSystem, X: np.ndarray, V: np.ndarray):
    _, kx, cv = system.internal_force(X, V)
    return np.asarray(kx, float), np.asarray(cv, float)


def _null_vector(Z: np.ndarray, guess: np.ndarray) -> np.ndarray:
    """Null vector of a numerically singular Z by two steps of inverse iteration."""
    v = np.asarray(guess, complex)
    scale = np.linalg.norm(Z, 1) or 1.0
    Zs = Z + 1e-13 * scale * np.eye(Z.shape[0])  # never exactly singular
    for _ in range(2):
        v = np.linalg.solve(Zs, v)
        v /= np.linalg.norm(v)
    return v


def first_lyapunov_coefficient(system: MechanicalSystem, x_m: np.ndarray, eigenvalue: complex,
                               shape: np.ndarray, length_scale_m: float,
                               step: float = 1e-3) -> tuple[float, float, np.ndarray]:
    """ℓ₁ of a Hopf point by Kuznetsov's formula (module docstring) and its error estimate.

    Parameters
    ----------
    system : MechanicalSystem
        The system at p_c.
    x_m : numpy.ndarray
        Static state at p_c [m], shape (n,).
    eigenvalue : complex
        The critical λ ≈ iω₀ [1/s] (Im λ > 0); ω₀ = Im λ.
    shape : numpy.ndarray
        Position part of its eigenvector (refined here by inverse iteration).
    length_scale_m : float
        L [m]: the finite-difference directions have position parts of norm step·L.
    step : float
        Relative step h (the second difference uses h and 2h, Richardson-extrapolated).

    Returns
    -------
    l1 : float
        ℓ₁ [1/(s·m²)] for ‖φ‖₂ = 1.
    error : float
        max(|ℓ₁(h) − ℓ₁(2h)|/3, 10⁻¹⁰·Σ|terms|/(2ω₀)): the extrapolation's correction, or the
        round-off of the three terms of the formula if larger.
    phi : numpy.ndarray
        φ, ‖φ‖₂ = 1, its largest entry real positive.
    """
    n = system.n_dof
    M = np.asarray(system.mass_matrix, float).reshape(n, n)
    form = FirstOrderForm(system) if first_order_dofs(system) is not None else None
    Minv = np.linalg.inv(M) if form is None else form.rate_matrix_inverse
    kx, cv = _matrices(system, x_m.reshape(n, 1), np.zeros((n, 1)))
    K, C = kx[:, :, 0], cv[:, :, 0]
    w0 = float(eigenvalue.imag)
    lam = 1j * w0
    Z = lam**2 * M + lam * C + K
    phi = _null_vector(Z, shape)
    k = int(np.argmax(np.abs(phi)))
    phi = phi * (abs(phi[k]) / phi[k])
    if form is None:
        u = _null_vector(Z.T, np.conj(phi))
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
        q = np.concatenate([phi, lam * phi])
        psi = np.concatenate([(lam * M.T + C.T) @ u, M.T @ u])  # ψᵀA = iω₀ψᵀ, p = conj(ψ)
        y0 = np.concatenate([np.asarray(x_m, float), np.zeros(n)])
        rate_rows, velocity_columns = n + np.arange(n), np.arange(n)
    else:
        # the state (x, v_I) of the first-order form (solvers.system.FirstOrderForm)
        A = form.jacobian(kx, cv)[:, :, 0]
        q = np.concatenate([phi, lam * phi[form.inertial]])
        psi = _null_vector(A.T - lam * np.eye(A.shape[0]), np.conj(q))
        y0 = np.concatenate([np.asarray(x_m, float), np.zeros(form.inertial.size)])
        rate_rows, velocity_columns = form.rate_rows, form.inertial
    psi = psi / (psi @ q)  # ⟨p, q⟩ = ψᵀq = 1
    N = y0.size
    vel = max(w0, 1e-300) * length_scale_m

    def unit(w):  # c with w/c of unit size in (L, ω₀L)
        c = max(np.linalg.norm(w[:n]) / length_scale_m, np.linalg.norm(w[n:]) / vel)
        return c if c > 0 else 1.0

    def jacobians(directions, h):
        """Rate rows −M⁻¹[K C] (−G⁻¹[K C_I] with first-order DOFs) at y0 ± h·L·ŵ for each
        real direction (one batched call)."""
        states = [y0]
        cs = []
        for w in directions:
            c = unit(w)
            cs.append(c)
            states += [y0 + h * w / c, y0 - h * w / c]
        Y = np.array(states).T
        V = np.zeros((n, Y.shape[1]))
        V[velocity_columns] = Y[n:]
        kx, cv = _matrices(system, Y[:n], V)
        J = -np.einsum("ab,bcs->acs", Minv,
                       np.concatenate([kx, cv[:, velocity_columns]], axis=1))  # (n, N, S)
        return J, cs

    def l1_with(h):
        def first(dirs):
            J, cs = jacobians(dirs, h)
            d1 = [c * (J[:, :, 1 + 2 * i] - J[:, :, 2 + 2 * i]) / (2 * h) for i, c in enumerate(cs)]
            d2 = [c**2 * (J[:, :, 1 + 2 * i] - 2 * J[:, :, 0] + J[:, :, 2 + 2 * i]) / h**2
                  for i, c in enumerate(cs)]
            return d1, d2

        def lift(block):  # the n×N rate rows of dA/dy as an action on the N state
            out = np.zeros((N, N))
            out[rate_rows] = block
            return out

        a, b = q.real, q.imag
        (dA_a, dA_b), (d2_aa, d2_bb) = first([a, b])
        dA_a, dA_b = lift(dA_a), lift(dA_b)
        B_qqbar = (dA_a @ q - 1j * (dA_b @ q)).real  # B(q, q̄) is real
        B_qq = dA_a @ q + 1j * (dA_b @ q)
        C_qqq = lift(d2_aa + d2_bb) @ q
        s = np.linalg.solve(A, B_qqbar)
        r = np.linalg.solve(2j * w0 * np.eye(N) - A, B_qq)
        (dA_s, dA_rr, dA_ri), _ = first([s, r.real, r.imag])
        B_qs = lift(dA_s) @ q
        B_qbar_r = lift(dA_rr) @ np.conj(q) + 1j * (lift(dA_ri) @ np.conj(q))
        terms = np.array([psi @ C_qqq, -2.0 * (psi @ B_qs), psi @ B_qbar_r])
        return float(np.real(terms.sum()) / (2.0 * w0)), float(np.abs(terms).sum() / (2.0 * w0))

    (l_h, size), (l_2h, _) = l1_with(step), l1_with(2 * step)
    error = max(abs(l_h - l_2h) / 3, 1e-10 * size)  # the correction, or the terms' round-off
    return (4 * l_h - l_2h) / 3, error, phi


MAX_STEP_HALVINGS = 4
"""Halvings of a scan step whose static Newton fails (from the last state followed) before
the scan ends there."""


def least_damped_pair_lyapunov(system: MechanicalSystem, x0=None,
                               length_scale_m: float | None = None,
                               step: float = 1e-3) -> tuple[float, float, complex]:
    """ℓ₁ of the least damped complex pair of a system at its static state, by the formula of
    a Hopf point (module docstring, 3) though Re λ need not be 0: the criticality a Hopf point
    nearby would have, as a check of one located on another model of the same system.

    Parameters
    ----------
    system : MechanicalSystem
        The system.
    x0 : numpy.ndarray, optional
        Start of its static solve.
    length_scale_m : float, optional
        L of the finite differences (default the smallest gap at the state).
    step : float
        Relative step (first_lyapunov_coefficient).

    Returns
    -------
    tuple of (float, float, complex)
        ℓ₁ [1/(s·m²)], its error estimate, and the pair's eigenvalue λ [1/s].

    Raises
    ------
    ConvergenceError
        Without a static state.
    InputError
        Without a complex pair.
    """
    lin = _linearise(system, x0)
    if not np.isfinite(lin.growth):
        raise InputError("system", "no complex pair", "has no oscillating mode")
    L = _length_scale(system, lin.x) if length_scale_m is None else float(length_scale_m)
    l1, err, _ = first_lyapunov_coefficient(system, lin.x, lin.lam, lin.shape, L, step)
    return float(l1), float(err), lin.lam


class _NotFollowed(Exception):
    def __init__(self, last_value: float, error: Exception, last=None):
        super().__init__(str(error))
        self.last_value, self.error, self.last = last_value, error, last


def _follow(system_at, p_from: float, lin_from: _Linearisation, p_to: float,
            depth: int = 0) -> _Linearisation:
    """The linearisation at p_to, the static Newton started from the state at p_from; where it
    fails the step is halved (up to MAX_STEP_HALVINGS times, the intermediate states only as
    starts), else _NotFollowed with the last value reached and the error."""
    try:
        return _linearise(system_at(p_to), lin_from.x)
    except (ConvergenceError, FilmClosureError) as error:
        if depth >= MAX_STEP_HALVINGS:
            raise _NotFollowed(p_from, error, lin_from) from error
    mid = 0.5 * (p_from + p_to)
    lin_mid = _follow(system_at, p_from, lin_from, mid, depth + 1)
    return _follow(system_at, mid, lin_mid, p_to, depth + 1)


def _length_scale(system: MechanicalSystem, x: np.ndarray) -> float:
    g = np.asarray(system.gaps(x.reshape(-1, 1)), float).ravel()
    if g.size and np.all(np.isfinite(g)) and g.min() > 0:
        return float(g.min())
    return 1.0


def hopf_points(system_at: Callable[[float], MechanicalSystem], parameter_range,
                parameter: str = "p", start: float | None = None, n_steps: int = 40,
                tol: float | None = None, growth_tol_1_s: float | None = None,
                length_scale_m: float | None = None, lyapunov_step: float = 1e-3,
                max_iter: int = 60) -> HopfScan:
    """Hopf points of the static state along a parameter p (module docstring).

    Parameters
    ----------
    system_at : callable
        p -> MechanicalSystem: the system at that value of the parameter.
    parameter_range : tuple of float
        (lo, hi) [parameter units], lo < hi.
    parameter : str
        Name of p with its unit suffix (``load_N``, ``flow_l_min``, ...), for the results and
        the errors.
    start : float, optional
        Where the static state is first solved (from the system's reference position);
        default lo. It must lie in the range.
    n_steps : int
        Grid intervals of the scan (a pair crossing and re-crossing within one interval is not
        seen: refine the grid where that matters).
    tol : float, optional
        Tolerance on p_c [parameter units] (default 10⁻⁹·(hi − lo)).
    growth_tol_1_s : float, optional
        Largest |Re λ| accepted at p_c [1/s] (default 10⁻⁶·ω₀).
    length_scale_m : float, optional
        L of the derivatives of ℓ₁ (default the smallest gap of the system at p_c, or 1 m).
    lyapunov_step : float
        Relative finite-difference step h of ℓ₁.
    max_iter : int
        Regula-falsi iterations per point.

    Returns
    -------
    HopfScan

    Raises
    ------
    InputError
        For a range that does not bracket the start, or n_steps < 1.
    ConvergenceError
        When a bracketed crossing cannot be located (with |Re λ| as the residual), or the
        static state does not exist at the start (elsewhere the scan ends: ``ends``).
    """
    lo, hi, p0 = check_parameter_range(parameter, parameter_range, start)
    if int(n_steps) != n_steps or n_steps < 1:
        raise InputError("n_steps", n_steps, "must be an integer >= 1")
    tol = 1e-9 * (hi - lo) if tol is None else float(tol)
    grid = np.union1d(np.linspace(lo, hi, int(n_steps) + 1), [p0])
    i0 = int(np.searchsorted(grid, p0))
    lin: list[_Linearisation | None] = [None] * grid.size
    lin[i0] = _linearise(system_at(p0), None)
    ends, reached = [], []
    for order in (range(i0 + 1, grid.size), range(i0 - 1, -1, -1)):
        prev = lin[i0]
        last = p0
        for i in order:
            try:
                lin[i] = prev = _follow(system_at, float(last), prev, float(grid[i]))
            except _NotFollowed as stop:
                ends.append(ScanEnd(stop.last_value, float(grid[i]), str(stop.error)))
                if stop.last is not None and stop.last_value != last:
                    # the last state reached by halved steps is scanned too: the scan's
                    # range ends where its end says
                    reached.append((stop.last_value, stop.last))
                break
            last = grid[i]
    kept = [i for i, s in enumerate(lin) if s is not None]
    pairs = sorted([(float(grid[i]), lin[i]) for i in kept] + reached, key=lambda t: t[0])
    grid = np.array([v for v, _ in pairs])
    lin = [s for _, s in pairs]

    growth = np.array([s.growth for s in lin])
    points = []
    for i in range(grid.size - 1):
        g_a, g_b = growth[i], growth[i + 1]
        if not (np.isfinite(g_a) and np.isfinite(g_b)) or (g_a >= 0) == (g_b >= 0):
            continue
        points.append(_locate(system_at, parameter, grid[i], grid[i + 1], lin[i], lin[i + 1],
                              tol, growth_tol_1_s, length_scale_m, lyapunov_step, max_iter))
    freq = np.array([rad_s_to_hz(s.lam.imag) for s in lin])
    return HopfScan(parameter=parameter, values=grid, states_m=np.array([s.x for s in lin]),
                    critical_growth_rate_1_s=growth, critical_frequency_Hz=freq,
                    points=tuple(points), ends=tuple(sorted(ends, key=lambda e: e.last_value)))


def _locate(system_at, parameter, p_a, p_b, s_a, s_b, tol, growth_tol, length_scale,
            lyapunov_step, max_iter) -> HopfPoint:
    """Illinois regula falsi on g(p) = max Re λ in [p_a, p_b], then ℓ₁ at the zero."""
    lo, hi, g_lo, g_hi = p_a, p_b, s_a.growth, s_b.growth
    s_lo, s_hi = s_a, s_b
    best = s_a if abs(g_lo) < abs(g_hi) else s_b
    p_best = p_a if best is s_a else p_b
    p_prev, g_prev = p_b, g_hi
    limit = None
    it = 0
    for it in range(1, max_iter + 1):
        p = hi - g_hi * (hi - lo) / (g_hi - g_lo)
        if not min(lo, hi) < p < max(lo, hi):
            p = 0.5 * (lo + hi)
        p_near, near = (lo, s_lo) if abs(p - lo) < abs(p - hi) else (hi, s_hi)
        try:
            s = _follow(system_at, float(p_near), near, float(p))
        except _NotFollowed as stop:
            raise stop.error from None
        if not np.isfinite(s.growth):
            break
        if abs(s.growth) < abs(best.growth):
            best, p_best = s, p
        limit = 1e-6 * abs(s.lam.imag) if growth_tol is None else float(growth_tol)
        slope = (s.growth - g_prev) / (p - p_prev) if p != p_prev else np.inf
        error = min(abs(hi - lo), abs(s.growth / slope) if slope else np.inf)
        if abs(s.growth) <= limit and error <= tol:
            return _hopf_point(system_at, parameter, float(p), s, error, tol, length_scale,
                               lyapunov_step)
        p_prev, g_prev = p, s.growth
        if (s.growth >= 0) != (g_hi >= 0):
            lo, g_lo, s_lo = hi, g_hi, s_hi
        else:
            g_lo *= 0.5  # Illinois: the retained end is down-weighted
        hi, g_hi, s_hi = p, s.growth, s
        if abs(hi - lo) <= 1e-3 * tol:
            break
    raise ConvergenceError(
        f"Hopf point in {parameter}", abs(best.growth), limit if limit is not None else np.nan,
        it, f"max Re λ = {best.growth:.3e} 1/s at {parameter} = {p_best:.9g}, bracket "
        f"[{min(lo, hi):.9g}, {max(lo, hi):.9g}]: a complex pair changes the sign of its real "
        "part there but no crossing could be located")


def _hopf_point(system_at, parameter, p, s, width, tol, length_scale, lyapunov_step) -> HopfPoint:
    system = system_at(p)
    L = _length_scale(system, s.x) if length_scale is None else float(length_scale)
    l1, err, phi = first_lyapunov_coefficient(system, s.x, s.lam, s.shape, L, lyapunov_step)
    dp = 1e3 * tol
    g_plus = _linearise(system_at(p + dp), s.x).growth
    g_minus = _linearise(system_at(p - dp), s.x).growth
    if abs(l1) <= max(err, DEGENERACY * s.lam.imag / L**2):
        kind = "degenerate"
    else:
        kind = "supercritical" if l1 < 0 else "subcritical"
    return HopfPoint(parameter=parameter, value=p, frequency_Hz=float(rad_s_to_hz(s.lam.imag)),
                     first_lyapunov_coefficient=float(l1), lyapunov_error=float(err),
                     criticality=kind, crossing_rate=float((g_plus - g_minus) / (2 * dp)),
                     state_m=s.x.copy(), shape=phi, residual_1_s=float(abs(s.growth)),
                     tolerance=float(width))
