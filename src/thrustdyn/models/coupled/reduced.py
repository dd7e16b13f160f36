"""Reduced nonlinear coupled system (a MechanicalSystem) and its nonlinear responses.

Reduction (Craig–Bampton): the DOFs the films act on stay physical, the boundary b = every
collar's (w, θx, θy) and every housing; the rest of the rotor, i, is represented by its static
constraint modes Ψ = −K_ii⁻¹K_ib and its fixed-interface normal modes Φ (K_ii φ = ω² M_ii φ,
mass-normalised) below a cut-off frequency (or the n lowest):

    z = R·y,   R = [[I, 0], [Ψ, Φ]] (b first),   y = (z_b, η).

M, K, C, Ω·G are projected (RᵀAR); the collar laws act on z_b exactly, so statics under the
films and housing loads are exact and the dynamics converge as modes are added (tested). K is
the structure without films (shaft, journals, springs); with ``axial_shaft="rigid"`` the single
axial DOF is a boundary DOF.

Nonlinear responses: harmonic balance with continuation and stability (solvers.continuation.
frequency_response) and time integration (solvers.time_integration.integrate) take the reduced
system as any MechanicalSystem. Excitations f_exc·sin ωt + f_cos·cos ωt: the paper's axial
harmonic force and a lateral harmonic force at a node (excitation_vector), an unbalance (the
force m·e·Ω² rotating forward, cosine on u and sine on v: rotor.unbalance_vectors). The
system declares its nonlinear DOFs (the collar boundary DOFs and the housings their pads sit
on: the film forces act on them only), so the stability solver uses its condensed method.

Probe output: the probe signal p = P·R·y (linear.py's convention), its harmonics from the HB
coefficients (super-harmonics kΩ: the quadratic tilt term puts lateral motion at 2Ω into the
axial direction) and its spectrum from a time response (sub-harmonics included).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import xarray as xr

from thrustdyn.errors import InputError
from thrustdyn.models.assembly import collar_film_forces, collar_film_jacobians
from thrustdyn.models.coupled.probe import AxialProbe, probe_row
from thrustdyn.solvers.linear import undamped_modes
from thrustdyn.solvers.noise_floor import NoiseFloor, harmonic_balance_floor
from thrustdyn.units import hz_to_rad_s, rad_s_to_hz


@dataclass(frozen=True, eq=False)
class ReducedCoupledSystem:
    """Craig–Bampton reduction of a CoupledRotor (module docstring); a MechanicalSystem.

    full: the CoupledRotor; n_modes: fixed-interface modes kept (None: those below cutoff_Hz);
    cutoff_Hz: frequency cut-off of the kept modes [Hz]; excitation_N: f_exc on the FULL DOFs
    (default: the full system's).

    Attributes
    ----------
    full : CoupledRotor
        The full coupled rotor.
    n_modes : int or None
        Fixed-interface modes kept (>= 0).
    cutoff_Hz : float or None
        Cut-off frequency of the kept modes [Hz] (> 0; used when n_modes is None).
    excitation_N : numpy.ndarray or None
        f_exc on the full DOFs [N].
    excitation_cos_N : numpy.ndarray or None
        f_cos (the cosine excitation) on the full DOFs [N] (default zeros).

    Raises
    ------
    InputError
        If both n_modes and cutoff_Hz are None, or either is invalid.
    """

    full: object
    n_modes: int | None = None
    cutoff_Hz: float | None = 2000.0
    excitation_N: np.ndarray | None = None
    excitation_cos_N: np.ndarray | None = None

    def __post_init__(self):
        if self.n_modes is None and self.cutoff_Hz is None:
            raise InputError("n_modes", None, "give n_modes or cutoff_Hz")
        if self.n_modes is not None and not (isinstance(self.n_modes, (int, np.integer))
                                             and self.n_modes >= 0):
            raise InputError("n_modes", self.n_modes, "must be an integer >= 0")
        if self.cutoff_Hz is not None and not self.cutoff_Hz > 0:
            raise InputError("cutoff_Hz", self.cutoff_Hz, "must be > 0")

    # -- basis ------------------------------------------------------------------------------
    @cached_property
    def boundary_dofs(self) -> np.ndarray:
        s = self.full
        b = set()
        for c in s.collars:
            for d in ("w", "theta_x", "theta_y"):
                b.add(s.node_dof(c.node, d))
        b.update(s.housing_dof(h) for h in s.housing_names)
        return np.array(sorted(b), dtype=int)

    @cached_property
    def _basis(self):
        s = self.full
        M, K = s.mass_matrix, s.stiffness_matrix
        n = s.n_dof
        b = self.boundary_dofs
        i = np.setdiff1d(np.arange(n), b)
        Kii, Kib, Mii = K[np.ix_(i, i)], K[np.ix_(i, b)], M[np.ix_(i, i)]
        psi = -np.linalg.solve(Kii, Kib)
        w2, phi = undamped_modes(Kii, Mii)  # fixed-interface modes
        if self.n_modes is not None:
            keep = np.arange(min(int(self.n_modes), w2.size))
        else:
            keep = np.flatnonzero(rad_s_to_hz(np.sqrt(np.clip(w2, 0, None))) <= self.cutoff_Hz)
        phi = phi[:, keep]
        R = np.zeros((n, b.size + keep.size))
        R[b, np.arange(b.size)] = 1.0
        R[np.ix_(i, np.arange(b.size))] = psi
        R[np.ix_(i, b.size + np.arange(keep.size))] = phi
        return R, rad_s_to_hz(np.sqrt(np.clip(w2[keep], 0, None)))

    @property
    def basis(self) -> np.ndarray:
        """R (n_full, n_reduced): z = R·y."""
        return self._basis[0]

    @property
    def mode_frequencies_Hz(self) -> np.ndarray:
        """Fixed-interface natural frequencies of the kept modes [Hz]."""
        return self._basis[1]

    @property
    def n_dof(self) -> int:
        return self.basis.shape[1]

    @cached_property
    def _matrices(self):
        R = self.basis
        return tuple(R.T @ A @ R for A in (self.full.mass_matrix, self.full.stiffness_matrix,
                                           self.full.damping_matrix, self.full.gyroscopic_matrix))

    @property
    def mass_matrix(self) -> np.ndarray:
        return self._matrices[0]

    @cached_property
    def _maps(self):
        return [(B @ self.basis, off) for B, off in self.full.collar_maps]

    @cached_property
    def static_force(self) -> np.ndarray:
        return self.basis.T @ self.full.static_force

    @property
    def excitation(self) -> np.ndarray:
        e = self.full.excitation if self.excitation_N is None else np.asarray(self.excitation_N)
        return self.basis.T @ e

    @property
    def excitation_cos(self) -> np.ndarray:
        """f_cos on the reduced DOFs [N] (Rᵀ·f_cos of the full DOFs)."""
        if self.excitation_cos_N is None:
            return np.zeros(self.n_dof)
        return self.basis.T @ np.asarray(self.excitation_cos_N, dtype=float)

    @cached_property
    def nonlinear_dofs(self) -> np.ndarray:
        """Reduced DOFs the film forces act on and depend on (boundary columns of B_j R)."""
        cols = set()
        for B, _ in self._maps:
            cols.update(np.flatnonzero(np.any(np.abs(B) > 0, axis=0)).tolist())
        return np.array(sorted(cols), dtype=int)

    def with_excitation(self, excitation_N, excitation_cos_N=None) -> "ReducedCoupledSystem":
        """The same reduction with another f_exc (and f_cos) on the full DOFs [N]."""
        obj = ReducedCoupledSystem(self.full, self.n_modes, self.cutoff_Hz,
                                   np.asarray(excitation_N, dtype=float),
                                   None if excitation_cos_N is None
                                   else np.asarray(excitation_cos_N, dtype=float))
        obj.__dict__.update({k: self.__dict__[k] for k in ("boundary_dofs", "_basis",
                                                           "_matrices", "_maps")
                             if k in self.__dict__})
        return obj

    @cached_property
    def reference_position(self) -> np.ndarray:
        """y at the full static equilibrium (least squares on R; exact on the boundary)."""
        return np.linalg.lstsq(self.basis, self.full.equilibrium_state, rcond=None)[0]

    @property
    def force_scale_N(self) -> float:
        """The full system's force scale, or the largest excitation amplitude if larger [N]."""
        e = [np.max(np.abs(v)) for v in (self.excitation_N, self.excitation_cos_N)
             if v is not None and np.size(v)]
        return max([self.full.force_scale_N] + [float(v) for v in e])

    def _internal(self, x, v, jacobians: bool):
        """(single, f, ∂f/∂y, ∂f/∂y') of :meth:`internal_force` on (n, N) samples, the
        Jacobians None without ``jacobians``; single: x was one state (n,)."""
        x = np.asarray(x, dtype=float)
        v = np.asarray(v, dtype=float)
        y, yd = x.reshape(self.n_dof, -1), v.reshape(self.n_dof, -1)
        _, K, C, G = self._matrices
        Cs = C + self.full.speed_rad_s * G
        f, dfdy, dfdv = collar_film_forces(self._maps, self.full.laws, y, yd,
                                           jacobians=jacobians)
        f += K @ y + Cs @ yd
        if jacobians:
            dfdy += K[:, :, None]
            dfdv += Cs[:, :, None]
        return x.ndim == 1, f, dfdy, dfdv

    def internal_force(self, x, v):
        """f = K_r y + (C_r + Ω G_r) y' − Σ (B_j R)ᵀ Q_j and its Jacobians."""
        single, f, dfdy, dfdv = self._internal(x, v, jacobians=True)
        if single:
            return f[:, 0], dfdy[:, :, 0], dfdv[:, :, 0]
        return f, dfdy, dfdv

    def internal_force_values(self, x, v):
        """f = K_r y + (C_r + Ω G_r) y' − Σ (B_j R)ᵀ Q_j alone (the first output of
        internal_force, the same values), without its Jacobians: what a time integration's
        right-hand side reads (solvers.system.internal_force_values)."""
        single, f, _, _ = self._internal(x, v, jacobians=False)
        return f[:, 0] if single else f

    def nonlinear_jacobians(self, x, v):
        """∂f/∂y and ∂f/∂y' on the nonlinear DOFs c only, each (c, c, N): the films' block
        (collar_film_jacobians) plus the constant K_r[c, c], (C_r + Ω G_r)[c, c]; what the
        stability solver's condensed method reads (solvers.system.nonlinear_jacobians),
        without the dense (n, n, N) Jacobians of internal_force."""
        c = self.nonlinear_dofs
        y = np.asarray(x, dtype=float).reshape(self.n_dof, -1)
        yd = np.asarray(v, dtype=float).reshape(self.n_dof, -1)
        _, K, C, G = self._matrices
        dfdy, dfdv = collar_film_jacobians(self._maps, self.full.laws, y, yd, c)
        dfdy += K[np.ix_(c, c)][:, :, None]
        dfdv += (C + self.full.speed_rad_s * G)[np.ix_(c, c)][:, :, None]
        return dfdy, dfdv

    def gaps(self, x):
        x = np.asarray(x, dtype=float)
        single = x.ndim == 1
        y = x.reshape(self.n_dof, -1)
        g = np.concatenate([law.margins(off[:, None] + B @ y)
                            for (B, off), law in zip(self._maps, self.full.laws)], axis=0)
        return g[:, 0] if single else g

    def films(self, x):
        x = np.asarray(x, dtype=float)
        single = x.ndim == 1
        y = x.reshape(self.n_dof, -1)
        g = np.concatenate([law.films(off[:, None] + B @ y)
                            for (B, off), law in zip(self._maps, self.full.laws)], axis=0)
        return g[:, 0] if single else g

    def probe_row(self, probe: AxialProbe) -> np.ndarray:
        """P·R: the probe signal as a row on the reduced DOFs."""
        return probe_row(self.full, probe) @ self.basis

    def dof(self, node: int, name: str) -> np.ndarray:
        """Row on the reduced DOFs giving one full DOF (u, v, theta_x, theta_y, w) of a node."""
        return self.basis[self.full.node_dof(node, name)]

    def linear_matrices(self, x=None):
        x0 = self.reference_position if x is None else np.asarray(x, dtype=float)
        _, k, c = self.internal_force(x0, np.zeros_like(x0))
        return self.mass_matrix, k, c


def reduce(full, n_modes: int | None = None, cutoff_Hz: float | None = 2000.0,
           excitation_N=None, excitation_cos_N=None) -> ReducedCoupledSystem:
    """Craig–Bampton reduction of a CoupledRotor (see ReducedCoupledSystem).

    Parameters
    ----------
    full : CoupledRotor
        The full coupled rotor.
    n_modes : int, optional
        Fixed-interface modes kept (None: those below cutoff_Hz).
    cutoff_Hz : float, optional
        Cut-off frequency of the kept modes [Hz].
    excitation_N : array_like, optional
        f_exc (sine) on the full DOFs [N] (None: the full system's).
    excitation_cos_N : array_like, optional
        f_cos (cosine) on the full DOFs [N] (None: the full system's).

    Returns
    -------
    ReducedCoupledSystem
    """
    return ReducedCoupledSystem(
        full, n_modes, cutoff_Hz, None if excitation_N is None else np.asarray(excitation_N, float),
        None if excitation_cos_N is None else np.asarray(excitation_cos_N, float))


def _harmonic_amplitudes(coefficients: np.ndarray) -> np.ndarray:
    """|c_k| of each harmonic k = 0..H from (.., 2H+1) coefficients (cos, sin pairs after c_0)."""
    c = np.asarray(coefficients)
    H = (c.shape[-1] - 1) // 2
    out = np.empty(c.shape[:-1] + (H + 1,))
    out[..., 0] = c[..., 0]
    for k in range(1, H + 1):
        out[..., k] = np.hypot(c[..., 2 * k - 1], c[..., 2 * k])
    return out


@dataclass(frozen=True)
class CoupledFrequencyResponse:
    """A nonlinear coupled frequency response at the probe and the collars.

    response: the solvers' FrequencyResponse on the reduced DOFs; probe_harmonics_m
    (n_points, H+1): mean and |amplitude| of each harmonic kω of the probe signal [m];
    collar_axial_harmonics_m, collar_tilt_harmonics_rad (n_points, n_collars, H+1): the same for
    each collar's axial displacement and tilt magnitude √(θx_k² + θy_k²) in its bearing frame.

    Attributes
    ----------
    response : FrequencyResponse
        The response on the reduced DOFs.
    probe_harmonics_m : numpy.ndarray
        Probe signal harmonics, shape (n_points, H+1) [m].
    collar_axial_harmonics_m : numpy.ndarray
        Collar axial harmonics, shape (n_points, n_collars, H+1) [m].
    collar_tilt_harmonics_rad : numpy.ndarray
        Collar tilt harmonics, shape (n_points, n_collars, H+1) [rad].
    probe : AxialProbe
        The probe.
    noise_floor : NoiseFloor or None
        The floor of the harmonics (solvers.noise_floor.harmonic_balance_floor of the HB
        Newton tolerance, against each point's largest harmonic amplitude, a tilt times its
        collar's outer radius): harmonics at or below it are exactly 0 (zero by symmetry:
        the aligned collar's tilt under an axial force, the odd axial harmonics under a
        lateral force).
    """

    response: object
    probe_harmonics_m: np.ndarray
    collar_axial_harmonics_m: np.ndarray
    collar_tilt_harmonics_rad: np.ndarray
    probe: AxialProbe
    noise_floor: NoiseFloor | None = None

    @property
    def frequency_Hz(self) -> np.ndarray:
        return self.response.frequency_Hz

    def to_dataset(self) -> xr.Dataset:
        r = self.response
        H = self.probe_harmonics_m.shape[1] - 1
        floor = self.noise_floor.attrs() if self.noise_floor is not None else {}
        ds = xr.Dataset(
            {"frequency": ("point", r.frequency_Hz, {"units": "Hz"}),
             "stable": ("point", r.stable),
             "is_fold": ("point", r.is_fold),
             "min_film": ("point", r.min_film_m, {"units": "m"}),
             "probe_harmonic": (("point", "harmonic"), self.probe_harmonics_m,
                                {"units": "m", "long_name": "probe signal: mean (k=0) and "
                                 "amplitude of harmonic k of the excitation frequency",
                                 **floor}),
             "collar_axial_harmonic": (("point", "collar", "harmonic"),
                                       self.collar_axial_harmonics_m, {"units": "m", **floor}),
             "collar_tilt_harmonic": (("point", "collar", "harmonic"),
                                      self.collar_tilt_harmonics_rad, {"units": "rad", **floor})},
            coords={"harmonic": np.arange(H + 1)},
            attrs={"probe_collar": int(self.probe.collar), "probe_radius_m": self.probe.radius_m,
                   "probe_angle_rad": self.probe.angle_rad, "harmonics": int(r.harmonics),
                   "stability_method": r.stability_method, "success": int(r.success),
                   "message": r.message})
        return ds


def nonlinear_response(system: ReducedCoupledSystem, frequency_range_Hz, probe: AxialProbe,
                       harmonics: int = 5, stability: bool = True, **options):
    """HB frequency response (continuation, stability) of the reduced coupled system.

    frequency_range_Hz: (f_min, f_max) of the excitation; options go to
    solvers.continuation.frequency_response (ds, ds_max, stability_method, ...).

    Parameters
    ----------
    system : ReducedCoupledSystem
        The reduced system.
    frequency_range_Hz : tuple of float
        Excitation frequency range (f_min, f_max) [Hz].
    probe : AxialProbe
        The probe (its largest reduced-DOF entry is the response DOF of the continuation).
    harmonics : int, optional
        Harmonic order H.
    stability : bool, optional
        Compute the Floquet stability.
    **options
        Passed to ``frequency_response``.

    Returns
    -------
    CoupledFrequencyResponse
    """
    import inspect

    from thrustdyn.solvers.continuation import frequency_response

    lo, hi = (hz_to_rad_s(float(f)) for f in frequency_range_Hz)
    P = system.probe_row(probe)
    response_dof = int(np.argmax(np.abs(P)))
    fr = frequency_response(system, (lo, hi), harmonics=harmonics, stability=stability,
                            response_dof=response_dof, **options)
    coeffs = fr.coefficients_m  # (points, 2H+1, n)
    probe_c = coeffs @ P
    axial, tilt = [], []
    for B, off in system._maps:
        q = np.einsum("kn,pcn->pkc", B, coeffs)  # (points, 3, 2H+1)
        axial.append(_harmonic_amplitudes(q[:, 0]))
        tx, ty = _harmonic_amplitudes(q[:, 1]), _harmonic_amplitudes(q[:, 2])
        tilt.append(np.hypot(tx, ty))
    probe_h, axial, tilt = _harmonic_amplitudes(probe_c), np.stack(axial, 1), np.stack(tilt, 1)
    # noise floor per point: Newton's tolerance times the point's largest harmonic amplitude,
    # a tilt taken as a face displacement (times its collar's outer radius)
    tol = options.get("tol", inspect.signature(frequency_response).parameters["tol"].default)
    floor = harmonic_balance_floor(tol)
    radius = np.array([c.face_radii_m[1] if c.face_radii_m is not None else probe.radius_m
                       for c in system.full.collars])[None, :, None]
    scale = np.max(np.abs(np.concatenate([probe_h, axial.reshape(len(probe_h), -1),
                                          (tilt * radius).reshape(len(probe_h), -1)], axis=1)),
                   axis=1, initial=0.0)
    return CoupledFrequencyResponse(
        response=fr, probe_harmonics_m=floor.masked(probe_h, scale[:, None]),
        collar_axial_harmonics_m=floor.masked(axial, scale[:, None, None]),
        collar_tilt_harmonics_rad=np.where(floor.below(tilt * radius, scale[:, None, None]),
                                           0.0, tilt),
        probe=probe, noise_floor=floor)


@dataclass(frozen=True)
class ProbeSpectrum:
    """One-sided amplitude spectrum of the probe signal over a time window (mean removed).

    Attributes
    ----------
    frequency_Hz : numpy.ndarray
        Frequencies of the bins [Hz].
    amplitude_m : numpy.ndarray
        Amplitudes [m].
    excitation_frequency_Hz : float or None
        Excitation frequency [Hz], when known.
    noise_floor : NoiseFloor or None
        The floor of a line that the starting orbit does not hold (solvers.noise_floor.
        spectrum_floor), when known; the bins are stored as computed.
    noise_floor_m : float
        Its level, noise_floor.relative times the 1x line [m] (0: none given).
    """

    frequency_Hz: np.ndarray
    amplitude_m: np.ndarray
    excitation_frequency_Hz: float | None
    noise_floor: NoiseFloor | None = None
    noise_floor_m: float = 0.0

    def amplitude_at(self, f_Hz: float) -> float:
        """Largest spectral amplitude within one bin of f_Hz [m]."""
        df = self.frequency_Hz[1] - self.frequency_Hz[0]
        near = np.abs(self.frequency_Hz - f_Hz) <= df
        return float(self.amplitude_m[near].max()) if np.any(near) else 0.0

    def with_floor(self, floor: NoiseFloor) -> "ProbeSpectrum":
        """This spectrum with its line floor: floor.relative times the 1x line.

        Parameters
        ----------
        floor : NoiseFloor
            E.g. solvers.noise_floor.spectrum_floor of the integration.

        Returns
        -------
        ProbeSpectrum
        """
        from dataclasses import replace

        level = floor.relative * self.amplitude_at(self.excitation_frequency_Hz)
        return replace(self, noise_floor=floor, noise_floor_m=float(level))

    def to_dataset(self) -> xr.Dataset:
        floor = {} if self.noise_floor is None else {
            **self.noise_floor.attrs(), "noise_floor": self.noise_floor_m,
            "noise_floor_units": "m", "noise_floor_scale": "the 1x line"}
        return xr.Dataset({"amplitude": ("frequency", self.amplitude_m, {"units": "m", **floor})},
                          coords={"frequency": ("frequency", self.frequency_Hz, {"units": "Hz"})},
                          attrs={"excitation_frequency_Hz": self.excitation_frequency_Hz or 0.0})

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "ProbeSpectrum":
        """The spectrum a :meth:`to_dataset` Dataset holds (read back from NetCDF); a stored
        excitation frequency of 0 Hz is "none given" (None).

        Parameters
        ----------
        ds : xarray.Dataset
            ProbeSpectrum.to_dataset() form.

        Returns
        -------
        ProbeSpectrum
        """
        f_exc = float(ds.attrs["excitation_frequency_Hz"])
        a = ds["amplitude"].attrs
        floor = (NoiseFloor(str(a["noise_floor_kind"]), float(a["noise_floor_relative"]),
                            str(a["noise_floor_rule"])) if "noise_floor_kind" in a else None)
        return cls(frequency_Hz=np.asarray(ds["frequency"].values, dtype=float),
                   amplitude_m=np.asarray(ds["amplitude"].values, dtype=float),
                   excitation_frequency_Hz=f_exc if f_exc != 0.0 else None, noise_floor=floor,
                   noise_floor_m=float(a.get("noise_floor", 0.0)))


def probe_spectrum(time_response, system: ReducedCoupledSystem, probe: AxialProbe,
                   t_start_s: float | None = None, excitation_frequency_Hz: float | None = None,
                   n_samples: int = 4096) -> ProbeSpectrum:
    """Spectrum of the probe signal of a TimeResponse on [t_start, t_end], resampled uniformly
    (Hann window, amplitude-corrected): sub- and super-harmonics of the excitation show here.

    A = 2·|FFT(p·w)| / Σw, w the Hann window, on n_samples uniform samples of p − mean(p).

    Parameters
    ----------
    time_response : TimeResponse
        Time integration of the reduced system (t_s [s], x_m on the reduced DOFs).
    system : ReducedCoupledSystem
        The reduced system.
    probe : AxialProbe
        The probe.
    t_start_s : float, optional
        Start of the window [s] (default the first time).
    excitation_frequency_Hz : float, optional
        Recorded with the spectrum [Hz].
    n_samples : int, optional
        Uniform samples of the window.

    Returns
    -------
    ProbeSpectrum

    Raises
    ------
    InputError
        If t_start_s is outside [t_0, t_end).
    """
    t = np.asarray(time_response.t_s)
    x = np.asarray(time_response.x_m)
    p = system.probe_row(probe) @ x
    t0 = t[0] if t_start_s is None else float(t_start_s)
    if not t[0] <= t0 < t[-1]:
        raise InputError("t_start_s", t_start_s, f"must lie in [{t[0]}, {t[-1]})")
    tu = np.linspace(t0, t[-1], n_samples, endpoint=False)
    pu = np.interp(tu, t, p)
    pu = pu - pu.mean()
    win = np.hanning(n_samples)
    spec = np.abs(np.fft.rfft(pu * win)) * 2.0 / win.sum()
    freq = np.fft.rfftfreq(n_samples, tu[1] - tu[0])
    return ProbeSpectrum(freq, spec, excitation_frequency_Hz)
