"""Linear analyses of the coupled rotor: modes (classified), Campbell, receptances, probe signal.

Linearised at the static equilibrium z_eq (collar laws: quasi-static THD, free massless pads):

    M z'' + C(Ω) z' + K z = f,   C(Ω) = C + Ω·G,

in state space A = [[0, I], [−M⁻¹K, −M⁻¹C(Ω)]]. The collar coefficients stay those of the
operating point when Ω changes in a Campbell diagram (only the gyroscopic term follows Ω, as in
today's lateral Campbell with fixed tilting springs).

Modes (the convention of thrustdyn.solvers.linear, whose engine computes them): each
oscillating mode reports its natural frequency |λ|/2π, its damped frequency Im λ/2π and
ζ = −Re λ/|λ|; a band of frequencies and the Campbell diagram use the damped frequency. Real
eigenvalues (the stiff, heavily damped axial films relaxing) are not modes: they are listed
apart, as ``non_oscillating_decay_rate_1_s`` (−λ [1/s]) with their kind.

Kind, from the kinetic-energy fractions of the shape φ (M is block-diagonal between the axial
DOFs, rotor w and housings, and the lateral ones): e_ax = φ_aᴴM_aaφ_a / φᴴMφ. "axial" when
e_ax ≥ 0.8, "bending forward"/"bending backward" when e_ax ≤ 0.2 (whirl sense of the lateral
part, models.lateral.modal.whirl_ratio), else "mixed" (with its dominant sense).

Degenerate modes (the x/y pair of an isotropic rotor at zero speed, identical collars): every
label is of the cluster of equal eigenvalues, not of the basis the eigensolver picked inside
it (thrustdyn.solvers.linear.cluster_averaged, M-weighted): the energies, the whirl energies
E_f, E_b and the squared probe and response readings are averaged over the cluster's
eigenspace; e_ax and the whirl ratio (E_f − E_b)/(E_f + E_b) are ratios of those averages, the
participation the ratio of their square roots. A planar pair (whirl ratio 0 at round-off,
|ratio| ≤ WHIRL_SENSE_TOL) is "backward", as a ratio of 0 always was. The whirl ratio is NaN
(undefined) when the mode's lateral kinetic energy is at most LATERAL_ROUNDOFF_SHARE of its
total (a purely axial mode: its lateral part is round-off); e_ax of a lateral mode is then a
round-off of 0 (~1e-25) and is stored as exactly 0: every energy share at or below that
floor is 0 (thrustdyn.solvers.noise_floor.ENERGY_SHARE).

Axial probe (AxialProbe): a proximity probe facing a collar face at radius r and angle φ
(from the x axis, towards y) reads the face's axial displacement there,

    p = w + r·(θx·sin φ − θy·cos φ),

positive towards +z (a probe looking at the face from the +z side sees its gap shrink by p):
a face point at (X, Y) = r(cos φ, sin φ) moves by θx·Y − θy·X along z under the section
rotations (θx, θy) of the lateral model.

Axial probe participation of a mode, in [0, 1]: |p| of the mode shape divided by its largest
response quantity, the largest of |p|, every node's |u|, |v|, |w|, and r_o·|θx|, r_o·|θy| at
each collar (r_o its face's outer radius: the tilt as a face displacement), every housing |w|.
1 means the probe sees the mode as strongly as its largest displacement anywhere; a bending
mode that tilts the collar shows on the probe even without axial motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from thrustdyn.errors import InputError
from thrustdyn.limits import SPEEDS
from thrustdyn.models.coupled.probe import AxialProbe, check_probe, probe_row  # noqa: F401
from thrustdyn.models.lateral.modal import whirl_energies
from thrustdyn.solvers.linear import cluster_averaged, least_damped_index, modal_decomposition
from thrustdyn.solvers.noise_floor import ENERGY_SHARE, LINEAR_RESPONSE, masked_phase
from thrustdyn.units import hz_to_rad_s, rad_s_to_hz, rpm_to_hz, rpm_to_rad_s

AXIAL_KIND_FRACTION = 0.8
LATERAL_ROUNDOFF_SHARE = ENERGY_SHARE.relative
"""A mode whose lateral kinetic energy is at most this share of its total has no whirl sense
(whirl ratio NaN): its lateral part is round-off (thrustdyn.solvers.noise_floor.ENERGY_SHARE,
the floor of every modal energy share)."""
WHIRL_SENSE_TOL = 1e-9
"""|whirl ratio| ≤ this is planar (a degenerate pair's round-off of 0): "backward"."""


def _response_rows(system) -> np.ndarray:
    """Rows of every 'response quantity' of the participation definition (module docstring)."""
    rows = []
    n = system.n_dof
    for i in range(system.rotor.n_nodes):
        for dof in ("u", "v", "w"):
            r = np.zeros(n)
            r[system.node_dof(i, dof)] = 1.0
            rows.append(r)
    for c in system.collars:
        ro = c.face_radii_m[1] if c.face_radii_m is not None else 0.0
        for dof in ("theta_x", "theta_y"):
            r = np.zeros(n)
            r[system.node_dof(c.node, dof)] = ro
            rows.append(r)
    for h in system.housing_names:
        r = np.zeros(n)
        r[system.housing_dof(h)] = 1.0
        rows.append(r)
    return np.unique(np.array(rows), axis=0)


@dataclass(frozen=True)
class CoupledModes:
    """Oscillating modes of the coupled rotor at one speed, sorted by damped frequency, and
    its non-oscillating roots apart (module docstring).

    Attributes
    ----------
    speed_rpm : float
        Rotor speed [rpm].
    natural_frequency_Hz : numpy.ndarray
        |λ|/2π [Hz].
    damped_frequency_Hz : numpy.ndarray
        Im λ/2π [Hz] (the frequency of a band and of the Campbell diagram).
    damping_ratio : numpy.ndarray
        ζ = −Re λ/|λ| [-].
    kind : tuple of str
        'axial', 'bending forward', 'bending backward', 'mixed forward', 'mixed backward'.
    axial_energy_fraction : numpy.ndarray
        Mass-weighted share z_aᴴM_aa z_a / zᴴMz of the shape in the axial DOFs [-]; exactly 0
        at or below the energy-share noise floor (solvers.noise_floor.ENERGY_SHARE, 1e-12).
    whirl_ratio : numpy.ndarray
        Lateral whirl measure (> WHIRL_SENSE_TOL forward, else backward) [-]; NaN where the
        mode's lateral energy is round-off (≤ LATERAL_ROUNDOFF_SHARE of its total).
    axial_probe_participation : numpy.ndarray
        |p| / largest response quantity of the shape [-] (zeros without a probe).
    eigenvalues : numpy.ndarray
        λ of each mode [rad/s] (Im λ > 0).
    shapes : numpy.ndarray
        Complex mode shapes, shape (n_dof, n_modes).
    probe : AxialProbe or None
        The probe of the participation.
    non_oscillating_decay_rate_1_s : numpy.ndarray
        −λ of each real root up to the frequency limit (|λ|/2π ≤ max_frequency_Hz) [1/s].
    non_oscillating_kind : tuple of str
        The kind of each real root (as for the modes).
    """

    speed_rpm: float
    natural_frequency_Hz: np.ndarray
    damped_frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    kind: tuple
    axial_energy_fraction: np.ndarray
    whirl_ratio: np.ndarray
    axial_probe_participation: np.ndarray
    eigenvalues: np.ndarray
    shapes: np.ndarray
    probe: AxialProbe | None
    non_oscillating_decay_rate_1_s: np.ndarray
    non_oscillating_kind: tuple

    @property
    def frequency_Hz(self) -> np.ndarray:
        """The damped frequency Im λ/2π [Hz] (``damped_frequency_Hz``), the frequency at which
        a mode rings: that of a band and of the Campbell diagram."""
        return self.damped_frequency_Hz

    @property
    def least_damped(self) -> int:
        """Index of the least damped mode (thrustdyn.solvers.linear.least_damped_index)."""
        return least_damped_index(self.damping_ratio, self.natural_frequency_Hz)

    def select(self, f_min_Hz: float, f_max_Hz: float) -> list[int]:
        """Indices of the (oscillating) modes with f_min ≤ damped frequency ≤ f_max."""
        return [i for i, f in enumerate(self.damped_frequency_Hz) if f_min_Hz <= f <= f_max_Hz]

    def as_records(self) -> list[dict]:
        """JSON-able list of {natural_frequency_Hz, damped_frequency_Hz, damping_ratio, kind,
        axial_probe_participation, axial_energy_fraction} per mode."""
        return [{"natural_frequency_Hz": float(fn), "damped_frequency_Hz": float(fd),
                 "damping_ratio": float(z), "kind": k, "axial_probe_participation": float(p),
                 "axial_energy_fraction": float(e)}
                for fn, fd, z, k, p, e in zip(self.natural_frequency_Hz,
                                              self.damped_frequency_Hz, self.damping_ratio,
                                              self.kind, self.axial_probe_participation,
                                              self.axial_energy_fraction)]

    def non_oscillating_records(self) -> list[dict]:
        """JSON-able list of {decay_rate_1_s, kind} per real root."""
        return [{"decay_rate_1_s": float(d), "kind": k}
                for d, k in zip(self.non_oscillating_decay_rate_1_s, self.non_oscillating_kind)]

    def to_dataset(self) -> xr.Dataset:
        mode = np.arange(self.damped_frequency_Hz.size)
        ds = xr.Dataset(
            {"natural_frequency": ("mode", self.natural_frequency_Hz, {"units": "Hz",
                                   "long_name": "|lambda|/2pi"}),
             "damped_frequency": ("mode", self.damped_frequency_Hz, {"units": "Hz",
                                  "long_name": "Im lambda/2pi"}),
             "damping_ratio": ("mode", self.damping_ratio, {"units": "1"}),
             "kind": ("mode", np.array(self.kind, dtype=str)),
             "axial_energy_fraction": ("mode", self.axial_energy_fraction,
                                       {"units": "1", **ENERGY_SHARE.attrs(1.0)}),
             "whirl_ratio": ("mode", self.whirl_ratio, {
                 "units": "1", "note": "NaN: no lateral motion (lateral kinetic energy at most "
                 f"{LATERAL_ROUNDOFF_SHARE:g} of the mode's total, round-off)"}),
             "axial_probe_participation": ("mode", self.axial_probe_participation,
                                           {"units": "1", "description": "|p| / largest "
                                            "response quantity of the mode shape"}),
             "shape_real": (("dof", "mode"), self.shapes.real, {"units": "1"}),
             "shape_imag": (("dof", "mode"), self.shapes.imag, {"units": "1"}),
             "non_oscillating_decay_rate": ("non_oscillating",
                                            self.non_oscillating_decay_rate_1_s,
                                            {"units": "1/s",
                                             "long_name": "decay rate -lambda of a real root"}),
             "non_oscillating_kind": ("non_oscillating",
                                      np.array(self.non_oscillating_kind, dtype=str))},
            coords={"mode": mode, "dof": np.arange(self.shapes.shape[0]),
                    "non_oscillating": np.arange(self.non_oscillating_decay_rate_1_s.size)},
            attrs={"speed_rpm": self.speed_rpm})
        if self.probe is not None:
            ds.attrs.update({"probe_collar": int(self.probe.collar),
                             "probe_radius_m": float(self.probe.radius_m),
                             "probe_angle_rad": float(self.probe.angle_rad)})
        return ds


def _lateral_rows(system) -> np.ndarray:
    """Rows of the lateral DOFs (u, v, θx, θy per node) in models.lateral's order, (4·n_nodes,)."""
    return np.array([system.node_dof(i, dof) for i in range(system.rotor.n_nodes)
                     for dof in ("u", "v", "theta_x", "theta_y")], dtype=int)


def _lateral(system, shapes, rows=None):
    """The lateral DOFs (u, v, θx, θy per node) of the shapes, in models.lateral's order
    (``rows``: :func:`_lateral_rows` of the system, if known)."""
    rows = _lateral_rows(system) if rows is None else rows
    return np.ascontiguousarray(shapes[rows], dtype=complex)  # C order, as before


def mode_labeller(system, M, probe: AxialProbe | None = None):
    """The labelling callback of the coupled rotor for thrustdyn.solvers.linear.

    Parameters
    ----------
    system : CoupledRotor
        DOF layout, collars, housings.
    M : numpy.ndarray
        Mass matrix on the full DOFs [kg].
    probe : AxialProbe, optional
        Probe of the participation.

    Returns
    -------
    callable
        ``label(eigenvalues, shapes) -> {"kind", "axial_energy_fraction", "whirl_ratio",
        "axial_probe_participation"}`` (module docstring: kind and participation).
    """
    ax = system.axial_dofs
    lateral = np.setdiff1d(np.arange(M.shape[0]), ax)
    Maa = M[np.ix_(ax, ax)]
    Mll = M[np.ix_(lateral, lateral)]
    P = probe_row(system, probe) if probe is not None else None
    R = _response_rows(system) if probe is not None else None
    length = system.rotor.length_m
    rows = _lateral_rows(system)

    def quadratic(q):
        fwd, bwd = whirl_energies(_lateral(system, q, rows), length)
        out = {"total": np.einsum("im,ij,jm->m", q.conj(), M, q).real,
               "axial": np.einsum("im,ij,jm->m", q[ax].conj(), Maa, q[ax]).real,
               "lateral": np.einsum("im,ij,jm->m", q[lateral].conj(), Mll, q[lateral]).real,
               "forward": fwd, "backward": bwd}
        if P is not None:
            out["probe"] = np.abs(P @ q) ** 2
            out["response"] = np.abs(R @ q) ** 2
        return out

    def label(eigenvalues, shapes):
        e = cluster_averaged(eigenvalues, shapes, quadratic, M)
        total = np.maximum(e["total"], 1e-300)
        e_ax = ENERGY_SHARE.masked(e["axial"] / total, 1.0)
        whirl = (e["forward"] - e["backward"]) / np.maximum(e["forward"] + e["backward"],
                                                            np.finfo(float).tiny)
        whirl = np.where(ENERGY_SHARE.below(e["lateral"], total), np.nan, whirl)
        kinds = []
        for ea, wr in zip(e_ax, whirl):
            sense = "forward" if wr > WHIRL_SENSE_TOL else "backward"
            if ea >= AXIAL_KIND_FRACTION:
                kinds.append("axial")
            elif ea <= 1 - AXIAL_KIND_FRACTION:
                kinds.append(f"bending {sense}")
            else:
                kinds.append(f"mixed {sense}")
        if P is not None:
            p = np.sqrt(e["probe"])
            largest = np.maximum(np.sqrt(np.max(e["response"], axis=0, initial=0.0)), p)
            part = p / np.maximum(largest, 1e-300)
        else:
            part = np.zeros(shapes.shape[1])
        return {"kind": tuple(kinds), "axial_energy_fraction": e_ax, "whirl_ratio": whirl,
                "axial_probe_participation": part}

    return label


def modes_from_matrices(system, M, K, C, speed_rpm: float, probe: AxialProbe | None = None,
                        max_frequency_Hz: float | None = None, basis=None) -> CoupledModes:
    """Labelled modes of the linear system (M, K, C) built on ``system``'s DOFs.

    The modes come from thrustdyn.solvers.linear.modal_decomposition (basis: optional
    reduction R (n_full, n_red), reduced.ReducedCoupledSystem.basis; the eigenproblem is then
    solved on RᵀMR, RᵀKR, RᵀCR and the shapes mapped back, z = R·y), labelled by
    :func:`mode_labeller`: 'axial' when the axial energy fraction is ≥ AXIAL_KIND_FRACTION,
    'bending' when ≤ 1 − that, else 'mixed'. Real roots go to the non-oscillating list.

    Parameters
    ----------
    system : CoupledRotor
        The coupled rotor (DOF layout, collars, housings).
    M, K, C : numpy.ndarray
        Mass [kg], stiffness [N/m] and damping [N·s/m] matrices on the system's DOFs
        (C including Ω·G).
    speed_rpm : float
        Rotor speed recorded with the modes [rpm].
    probe : AxialProbe, optional
        Probe of the participation.
    max_frequency_Hz : float, optional
        Keep the modes of damped frequency up to this frequency, and the real roots of
        |λ|/2π up to it [Hz].
    basis : numpy.ndarray, optional
        Reduction R, shape (n_full, n_red).

    Returns
    -------
    CoupledModes
    """
    dec = modal_decomposition(M, K, C, basis=basis, label=mode_labeller(system, M, probe))
    keep = np.ones(dec.n_modes, dtype=bool)
    keep_roots = np.ones(dec.decay_rate_1_s.size, dtype=bool)
    if max_frequency_Hz is not None:
        keep = dec.damped_frequency_Hz <= max_frequency_Hz
        keep_roots = rad_s_to_hz(np.abs(dec.decay_rate_1_s)) <= max_frequency_Hz
    lab, dlab = dec.labels, dec.decay_labels
    return CoupledModes(
        speed_rpm=float(speed_rpm), natural_frequency_Hz=dec.natural_frequency_Hz[keep],
        damped_frequency_Hz=dec.damped_frequency_Hz[keep],
        damping_ratio=dec.damping_ratio[keep],
        kind=tuple(k for k, o in zip(lab["kind"], keep) if o),
        axial_energy_fraction=lab["axial_energy_fraction"][keep],
        whirl_ratio=lab["whirl_ratio"][keep],
        axial_probe_participation=lab["axial_probe_participation"][keep],
        eigenvalues=dec.eigenvalues[keep], shapes=dec.shapes[:, keep], probe=probe,
        non_oscillating_decay_rate_1_s=dec.decay_rate_1_s[keep_roots],
        non_oscillating_kind=tuple(k for k, o in zip(dlab["kind"], keep_roots) if o))


def coupled_modes(system, speed_rpm: float | None = None, probe: AxialProbe | None = None,
                  max_frequency_Hz: float | None = None, state=None) -> CoupledModes:
    """Modes of the coupled rotor linearised at its static equilibrium (or at ``state``), at
    speed_rpm (default the system's speed: only Ω·G changes).

    Parameters
    ----------
    system : CoupledRotor
        The coupled rotor.
    speed_rpm : float, optional
        Speed Ω of the gyroscopic term [rpm], finite and >= 0.
    probe : AxialProbe, optional
        Probe of the participation.
    max_frequency_Hz : float, optional
        Keep the modes up to this frequency [Hz].
    state : numpy.ndarray, optional
        The state to linearise at [m, rad] (default the static equilibrium), e.g. an end of
        a dead-band set (the collar resting on a face).

    Returns
    -------
    CoupledModes
        See :func:`modes_from_matrices`.
    """
    speed = system.speed_rpm if speed_rpm is None else float(speed_rpm)
    if not (np.isfinite(speed) and speed >= 0):
        raise InputError("speed_rpm", speed_rpm, "must be finite and >= 0")
    M, K, C = system.linear_matrices(state, speed_rpm=speed)
    return modes_from_matrices(system, M, K, C, speed, probe, max_frequency_Hz)


@dataclass(frozen=True)
class CoupledCampbell:
    """Modes vs speed up to max_frequency_Hz (a ragged set: per speed a CoupledModes), on the
    damped frequency.

    Attributes
    ----------
    speed_rpm : numpy.ndarray
        Speeds [rpm].
    modes : tuple of CoupledModes
        The modes at each speed.
    """

    speed_rpm: np.ndarray
    modes: tuple

    def to_dataset(self) -> xr.Dataset:
        n = max(m.damped_frequency_Hz.size for m in self.modes)

        def pad(attr, fill=np.nan):
            out = np.full((len(self.modes), n), fill, dtype=float)
            for i, m in enumerate(self.modes):
                v = np.asarray(getattr(m, attr), dtype=float)
                out[i, :v.size] = v
            return out

        kinds = np.full((len(self.modes), n), "", dtype=object)
        for i, m in enumerate(self.modes):
            kinds[i, :len(m.kind)] = m.kind
        dims = ("speed", "mode")
        return xr.Dataset(
            {"natural_frequency": (dims, pad("natural_frequency_Hz"), {"units": "Hz",
                                   "long_name": "|lambda|/2pi"}),
             "damped_frequency": (dims, pad("damped_frequency_Hz"), {"units": "Hz",
                                  "long_name": "Im lambda/2pi"}),
             "damping_ratio": (dims, pad("damping_ratio"), {"units": "1"}),
             "axial_energy_fraction": (dims, pad("axial_energy_fraction"),
                                       {"units": "1", **ENERGY_SHARE.attrs(1.0)}),
             "axial_probe_participation": (dims, pad("axial_probe_participation"),
                                           {"units": "1"}),
             "kind": (dims, kinds.astype(str)),
             "one_x": ("speed", rpm_to_hz(self.speed_rpm), {"units": "Hz"})},
            coords={"speed": ("speed", self.speed_rpm, {"units": "rpm"}),
                    "mode": np.arange(n)},
            attrs={"note": "the frequencies are NaN beyond a speed's number of modes "
                           "(oscillating modes only; real roots are not modes)"})


def coupled_campbell(system, speed_min_rpm: float = 6000.0, speed_max_rpm: float = 15000.0,
                     n_speeds: int = 31, probe: AxialProbe | None = None,
                     max_frequency_Hz: float = 1000.0,
                     reduction_cutoff_Hz: float | None = None) -> CoupledCampbell:
    """Classified modes at n_speeds evenly spaced speeds (collar and journal coefficients of the
    operating point, gyroscopics at each speed).

    reduction_cutoff_Hz: solve each speed on the Craig–Bampton basis with fixed-interface
    modes below this frequency (reduced.py; collar DOFs exact), shapes mapped back; None: the
    full model. A cut-off of 5× max_frequency_Hz keeps the modes below max_frequency_Hz to
    better than 1e-4 on the rig (tested).

    Parameters
    ----------
    system : CoupledRotor
        The coupled rotor.
    speed_min_rpm, speed_max_rpm : float, optional
        Speed range [rpm], 0 <= min <= max.
    n_speeds : int, optional
        Number of speeds, >= 1.
    probe : AxialProbe, optional
        Probe of the participation.
    max_frequency_Hz : float, optional
        Keep the modes up to this frequency [Hz].
    reduction_cutoff_Hz : float, optional
        Cut-off of the fixed-interface modes of the reduction [Hz].

    Returns
    -------
    CoupledCampbell
    """
    if not (np.isfinite(speed_min_rpm) and np.isfinite(speed_max_rpm)
            and 0 <= speed_min_rpm <= speed_max_rpm):
        raise InputError("speed range", (speed_min_rpm, speed_max_rpm), "need 0 <= min <= max")
    if not (isinstance(n_speeds, (int, np.integer)) and n_speeds >= 1):
        raise InputError("n_speeds", n_speeds, "must be an integer >= 1")
    SPEEDS.check("n_speeds", n_speeds)
    speeds = np.linspace(speed_min_rpm, speed_max_rpm, int(n_speeds))
    M, K, C0 = system.linear_matrices(speed_rpm=0.0)
    G = system.gyroscopic_matrix
    basis = None
    if reduction_cutoff_Hz is not None:
        from thrustdyn.models.coupled.reduced import reduce

        basis = reduce(system, cutoff_Hz=reduction_cutoff_Hz).basis
    modes = tuple(modes_from_matrices(system, M, K, C0 + rpm_to_rad_s(s) * G, s, probe,
                                      max_frequency_Hz, basis) for s in speeds)
    return CoupledCampbell(speed_rpm=speeds, modes=modes)


@dataclass(frozen=True)
class Receptance:
    """Complex response per unit input vs frequency: probe, collar (w, θx, θy) of each collar.

    input: 'axial force' [m/N], 'lateral force' [m/N] or 'unbalance' [m/(kg·m)] (response per
    unit m·e, the force m·e·Ω² rotating forward at Ω = the frequency; the speed follows it).

    Attributes
    ----------
    frequency_Hz : numpy.ndarray
        Frequencies [Hz], shape (n_freq,).
    probe : numpy.ndarray
        Complex probe receptance, shape (n_freq,) [per unit input, as above].
    collar_axial : numpy.ndarray
        Collar axial receptance w, shape (n_freq, n_collars) [per unit input].
    collar_tilt_x, collar_tilt_y : numpy.ndarray
        Collar tilt receptances θx, θy, shape (n_freq, n_collars) [rad/N or rad/(kg·m)].
    input : str
        'axial force', 'lateral force' or 'unbalance'.
    node : int
        Rotor node of the input.
    """

    frequency_Hz: np.ndarray
    probe: np.ndarray
    collar_axial: np.ndarray  # (n_freq, n_collars)
    collar_tilt_x: np.ndarray
    collar_tilt_y: np.ndarray
    input: str
    node: int

    def to_dataset(self) -> xr.Dataset:
        per = {"axial force": "m/N", "lateral force": "m/N", "unbalance": "m/(kg m)"}[self.input]
        tilt = per.replace("m/", "rad/", 1)
        dims = ("frequency", "collar")
        ds = xr.Dataset(coords={"frequency": ("frequency", self.frequency_Hz, {"units": "Hz"}),
                                "collar": np.arange(self.collar_axial.shape[1])},
                        attrs={"input": self.input, "input_node": self.node})
        for name, data, units in (("probe", self.probe, per),
                                  ("collar_axial", self.collar_axial, per),
                                  ("collar_tilt_x", self.collar_tilt_x, tilt),
                                  ("collar_tilt_y", self.collar_tilt_y, tilt)):
            d = ("frequency",) if data.ndim == 1 else dims
            ds[f"{name}_magnitude"] = (d, np.abs(data), {"units": units,
                                                        **LINEAR_RESPONSE.attrs()})
            ds[f"{name}_phase"] = (d, masked_phase(data, data == 0), {
                "units": "rad", "note": "NaN: the response is at or below its noise floor "
                "(magnitude 0)"})
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "Receptance":
        """The receptance a :meth:`to_dataset` Dataset holds (read back from NetCDF): each
        complex value from its stored magnitude and phase (to round-off; a NaN phase, a
        response below its noise floor, is 0).

        Parameters
        ----------
        ds : xarray.Dataset
            Receptance.to_dataset() form.

        Returns
        -------
        Receptance
        """
        def complex_values(name):
            magnitude = np.asarray(ds[f"{name}_magnitude"].values, dtype=float)
            phase = np.asarray(ds[f"{name}_phase"].values, dtype=float)
            return np.where(np.isnan(phase), 0.0, magnitude * np.exp(1j * np.nan_to_num(phase)))

        return cls(frequency_Hz=np.asarray(ds["frequency"].values, dtype=float),
                   probe=complex_values("probe"), collar_axial=complex_values("collar_axial"),
                   collar_tilt_x=complex_values("collar_tilt_x"),
                   collar_tilt_y=complex_values("collar_tilt_y"), input=str(ds.attrs["input"]),
                   node=int(ds.attrs["input_node"]))


def receptance(system, frequency_Hz, input: str, node: int, probe: AxialProbe) -> Receptance:
    """H(ω) = (K − ω²M + iω(C + ΩG))⁻¹·b for an input b at a node.

    'axial force': b on w; 'lateral force': b on u; both at the system's speed.
    'unbalance': b = Ω²·(1, −i) on (u, v) (force m·e·Ω²·(cos Ωt, sin Ωt) = Re(b e^{iΩt})),
    Ω = 2πf, the gyroscopic term at Ω too.

    Outputs at or below the linear-response noise floor
    (thrustdyn.solvers.noise_floor.LINEAR_RESPONSE: 1e-12 of the largest response quantity at
    that frequency, a tilt taken times its collar's outer radius) are exactly 0: they are
    zero by symmetry (the aligned collar's tilt under an axial force) and hold round-off.

    Parameters
    ----------
    system : CoupledRotor
        The coupled rotor (linearised at its static equilibrium).
    frequency_Hz : float or array_like
        Frequencies f >= 0 [Hz].
    input : str
        'axial force', 'lateral force' or 'unbalance'.
    node : int
        Rotor node of the input.
    probe : AxialProbe
        The probe of the ``probe`` output.

    Returns
    -------
    Receptance

    Raises
    ------
    InputError
        For a negative or non-finite frequency, an unknown input or a node outside the rotor.
    """
    f = np.atleast_1d(np.asarray(frequency_Hz, dtype=float))
    if np.any(f < 0) or not np.all(np.isfinite(f)):
        raise InputError("frequency_Hz", frequency_Hz, "must be finite and >= 0")
    if input not in ("axial force", "lateral force", "unbalance"):
        raise InputError("input", input, "must be 'axial force', 'lateral force' or 'unbalance'")
    if not 0 <= node < system.rotor.n_nodes:
        raise InputError("node", node, f"outside the rotor (0..{system.rotor.n_nodes - 1})")
    P = probe_row(system, probe)
    M, K, C0 = system.linear_matrices(speed_rpm=0.0)
    G = system.gyroscopic_matrix
    omega_spin = system.speed_rad_s
    out = np.zeros((f.size, system.n_dof), dtype=complex)
    for i, fi in enumerate(f):
        w = hz_to_rad_s(fi)
        b = np.zeros(system.n_dof, dtype=complex)
        spin = omega_spin
        if input == "axial force":
            b[system.node_dof(node, "w")] = 1.0
        elif input == "lateral force":
            b[system.node_dof(node, "u")] = 1.0
        else:
            spin = w
            b[system.node_dof(node, "u")] = w**2
            b[system.node_dof(node, "v")] = -1j * w**2
        out[i] = np.linalg.solve(K - w**2 * M + 1j * w * (C0 + spin * G), b)
    rows = [[system.node_dof(c.node, d) for c in system.collars] for d in ("w", "theta_x",
                                                                          "theta_y")]
    # noise floor per frequency: the largest response quantity of the participation
    # definition; a tilt counts as a face displacement (times the collar's outer radius)
    scale = np.max(np.abs(out @ _response_rows(system).T), axis=1, initial=0.0)
    radius = np.array([c.face_radii_m[1] if c.face_radii_m is not None else probe.radius_m
                       for c in system.collars])
    probe_h = LINEAR_RESPONSE.masked(out @ P, scale)

    def tilt(j):
        t = out[:, rows[j]]
        return np.where(LINEAR_RESPONSE.below(t * radius, scale[:, None]), 0.0, t)

    return Receptance(frequency_Hz=f, probe=probe_h,
                      collar_axial=LINEAR_RESPONSE.masked(out[:, rows[0]], scale[:, None]),
                      collar_tilt_x=tilt(1), collar_tilt_y=tilt(2), input=input, node=int(node))
