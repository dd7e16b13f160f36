"""Linear analyses of the coupled rotor: modes (classified), Campbell, receptances, probe signal.

Linearised at the static equilibrium z_eq (collar laws: quasi-static THD, free massless pads):

    M z'' + C(Ω) z' + K z = f,   C(Ω) = C + Ω·G,

in state space A = [[0, I], [−M⁻¹K, −M⁻¹C(Ω)]]. The collar coefficients stay those of the
operating point when Ω changes in a Campbell diagram (only the gyroscopic term follows Ω, as in
today's lateral Campbell with fixed tilting springs).

Modes. Complex eigenvalues (Im λ > 0) are oscillatory modes: f = Im λ/2π, ζ = −Re λ/|λ|.
Real eigenvalues come from overdamped motions (the stiff, heavily damped axial films); they are
reported, not dropped: two real roots λ₁, λ₂ whose shapes agree (MAC ≥ 0.5, greedy pairing by
MAC) are one overdamped mode with ω_n = √(λ₁λ₂), ζ = −(λ₁ + λ₂)/(2ω_n) ≥ 1 (the exact values of
a one-DOF oscillator); a real root left unpaired is a relaxation with frequency |λ|/2π, ζ = 1.
Their kind ends with " overdamped".

Kind, from the kinetic-energy fractions of the shape φ (M is block-diagonal between the axial
DOFs, rotor w and housings, and the lateral ones): e_ax = φ_aᴴM_aaφ_a / φᴴMφ. "axial" when
e_ax ≥ 0.8, "bending forward"/"bending backward" when e_ax ≤ 0.2 (whirl sense of the lateral
part, models.lateral.modal.whirl_ratio), else "mixed" (with its dominant sense).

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
import scipy.linalg
import xarray as xr

from thrustdyn.errors import InputError
from thrustdyn.limits import SPEEDS
from thrustdyn.models.coupled.probe import AxialProbe, check_probe, probe_row  # noqa: F401
from thrustdyn.models.lateral.modal import whirl_ratio
from thrustdyn.units import rad_s_to_hz, rpm_to_rad_s

AXIAL_KIND_FRACTION = 0.8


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
    """Modes of the coupled rotor at one speed, sorted by frequency (overdamped ones included).

    frequency_Hz (damped for oscillatory modes, ω_n/2π for overdamped pairs), damping_ratio,
    kind ('axial', 'bending forward', 'bending backward', 'mixed forward', ..., with
    ' overdamped' appended for real roots), axial_energy_fraction, whirl_ratio,
    axial_probe_participation, probe_amplitude (|p| of the shape normalised to its largest
    response quantity), eigenvalues (for an overdamped pair: the pair's ω_n·(−ζ + i·0) form
    is not a root; ``roots`` holds the one or two real roots), shapes (n_dof, n_modes).

    Attributes
    ----------
    speed_rpm : float
        Rotor speed [rpm].
    frequency_Hz : numpy.ndarray
        Mode frequencies [Hz] (damped, or ω_n/2π for overdamped modes).
    damping_ratio : numpy.ndarray
        Damping ratios ζ [-].
    kind : tuple of str
        Mode classes.
    overdamped : numpy.ndarray
        True for real roots.
    axial_energy_fraction : numpy.ndarray
        Mass-weighted share z_aᴴM_aa z_a / zᴴMz of the shape in the axial DOFs [-].
    whirl_ratio : numpy.ndarray
        Lateral whirl measure (> 0 forward, else backward) [-].
    axial_probe_participation : numpy.ndarray
        |p| / largest response quantity of the shape [-] (zeros without a probe).
    roots : tuple
        Per mode its eigenvalue(s) [rad/s].
    shapes : numpy.ndarray
        Complex mode shapes, shape (n_dof, n_modes).
    probe : AxialProbe or None
        The probe of the participation.
    """

    speed_rpm: float
    frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    kind: tuple
    overdamped: np.ndarray
    axial_energy_fraction: np.ndarray
    whirl_ratio: np.ndarray
    axial_probe_participation: np.ndarray
    roots: tuple
    shapes: np.ndarray
    probe: AxialProbe | None

    def select(self, f_min_Hz: float, f_max_Hz: float) -> list[int]:
        """Indices of the modes with f_min ≤ f ≤ f_max."""
        return [i for i, f in enumerate(self.frequency_Hz) if f_min_Hz <= f <= f_max_Hz]

    def as_records(self) -> list[dict]:
        """JSON-able list of {frequency_Hz, damping_ratio, kind, axial_probe_participation, ...}."""
        return [{"frequency_Hz": float(f), "damping_ratio": float(z), "kind": k,
                 "axial_probe_participation": float(p), "axial_energy_fraction": float(e),
                 "overdamped": bool(o)}
                for f, z, k, p, e, o in zip(self.frequency_Hz, self.damping_ratio, self.kind,
                                            self.axial_probe_participation,
                                            self.axial_energy_fraction, self.overdamped)]

    def to_dataset(self) -> xr.Dataset:
        mode = np.arange(self.frequency_Hz.size)
        ds = xr.Dataset(
            {"frequency": ("mode", self.frequency_Hz, {"units": "Hz"}),
             "damping_ratio": ("mode", self.damping_ratio, {"units": "1"}),
             "kind": ("mode", np.array(self.kind, dtype=str)),
             "overdamped": ("mode", self.overdamped),
             "axial_energy_fraction": ("mode", self.axial_energy_fraction, {"units": "1"}),
             "whirl_ratio": ("mode", self.whirl_ratio, {"units": "1"}),
             "axial_probe_participation": ("mode", self.axial_probe_participation,
                                           {"units": "1", "description": "|p| / largest "
                                            "response quantity of the mode shape"}),
             "shape_real": (("dof", "mode"), self.shapes.real, {"units": "1"}),
             "shape_imag": (("dof", "mode"), self.shapes.imag, {"units": "1"})},
            coords={"mode": mode, "dof": np.arange(self.shapes.shape[0])},
            attrs={"speed_rpm": self.speed_rpm})
        if self.probe is not None:
            ds.attrs.update({"probe_collar": int(self.probe.collar),
                             "probe_radius_m": float(self.probe.radius_m),
                             "probe_angle_rad": float(self.probe.angle_rad)})
        return ds


def _state_matrix(M, K, C):
    n = M.shape[0]
    lu = scipy.linalg.lu_factor(M)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -scipy.linalg.lu_solve(lu, K)
    A[n:, n:] = -scipy.linalg.lu_solve(lu, C)
    return A


def _mac(a, b):
    return abs(np.vdot(a, b)) ** 2 / max((np.vdot(a, a).real * np.vdot(b, b).real), 1e-300)


def _lateral_whirl(system, shapes):
    lat = np.zeros((4 * system.rotor.n_nodes, shapes.shape[1]), dtype=complex)
    for i in range(system.rotor.n_nodes):
        for k, dof in enumerate(("u", "v", "theta_x", "theta_y")):
            lat[4 * i + k] = shapes[system.node_dof(i, dof)]
    return whirl_ratio(lat, system.rotor.length_m)


def modes_from_matrices(system, M, K, C, speed_rpm: float, probe: AxialProbe | None = None,
                        max_frequency_Hz: float | None = None, basis=None) -> CoupledModes:
    """Classified modes of the linear system (M, K, C) built on ``system``'s DOFs.

    basis: optional reduction R (n_full, n_red) (reduced.ReducedCoupledSystem.basis); the
    eigenproblem is then solved on RᵀMR, RᵀKR, RᵀCR and the shapes mapped back, z = R·y.

    Complex roots λ (Im λ > 0) give f = Im λ/2π, ζ = −Re λ/|λ|; real roots are paired by shape
    similarity (MAC ≥ 0.5): ω_n = √(λ1·λ2), ζ = −(λ1 + λ2)/(2ω_n) (ζ = 1 for roots of opposite
    sign), an unpaired real root gives f = |λ|/2π, ζ = 1. A mode is 'axial' when its axial
    energy fraction is ≥ AXIAL_KIND_FRACTION, 'bending' when ≤ 1 − that, else 'mixed'.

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
        Keep the modes up to this frequency [Hz].
    basis : numpy.ndarray, optional
        Reduction R, shape (n_full, n_red).

    Returns
    -------
    CoupledModes
    """
    if basis is not None:
        Mf = M
        lam, vec = scipy.linalg.eig(_state_matrix(basis.T @ M @ basis, basis.T @ K @ basis,
                                                  basis.T @ C @ basis))
        shapes_all = basis @ vec[:basis.shape[1]]
        M = Mf
    else:
        lam, vec = scipy.linalg.eig(_state_matrix(M, K, C))
        shapes_all = vec[:M.shape[0]]
    n = M.shape[0]
    mag = np.abs(lam)
    tiny = 1e-9 * np.maximum(mag, 1.0)
    osc = np.flatnonzero(lam.imag > tiny)
    real = np.flatnonzero(np.abs(lam.imag) <= tiny)
    entries = []  # (frequency_Hz, zeta, roots, shape, overdamped)
    for i in osc:
        entries.append((rad_s_to_hz(lam[i].imag), -lam[i].real / mag[i], (lam[i],),
                        shapes_all[:, i], False))
    # pair the real roots by shape similarity (MAC), greedily
    left = list(real)
    used = set()
    pairs = sorted(((_mac(shapes_all[:, i], shapes_all[:, j]), i, j)
                    for a, i in enumerate(left) for j in left[a + 1:]), reverse=True)
    for mac, i, j in pairs:
        if mac < 0.5 or i in used or j in used:
            continue
        used.update((i, j))
        l1, l2 = lam[i].real, lam[j].real
        if l1 * l2 <= 0:
            wn = np.sqrt(abs(l1 * l2))
            zeta = 1.0
        else:
            wn = np.sqrt(l1 * l2)
            zeta = -(l1 + l2) / (2 * wn)
        shape = shapes_all[:, i] if abs(l1) < abs(l2) else shapes_all[:, j]
        entries.append((rad_s_to_hz(wn), zeta, (lam[i], lam[j]), shape, True))
    for i in left:
        if i not in used:
            entries.append((rad_s_to_hz(mag[i]), 1.0, (lam[i],), shapes_all[:, i], True))
    entries.sort(key=lambda e: e[0])
    if max_frequency_Hz is not None:
        entries = [e for e in entries if e[0] <= max_frequency_Hz]
    shapes = np.array([e[3] for e in entries]).T.reshape(n, len(entries))
    ax = system.axial_dofs
    Maa = M[np.ix_(ax, ax)]
    total = np.einsum("im,ij,jm->m", shapes.conj(), M, shapes).real
    axial = np.einsum("im,ij,jm->m", shapes[ax].conj(), Maa, shapes[ax]).real
    e_ax = axial / np.maximum(total, 1e-300)
    whirl = _lateral_whirl(system, shapes)
    kinds = []
    for e, wr, entry in zip(e_ax, whirl, entries):
        sense = "forward" if wr > 0 else "backward"
        if e >= AXIAL_KIND_FRACTION:
            kind = "axial"
        elif e <= 1 - AXIAL_KIND_FRACTION:
            kind = f"bending {sense}"
        else:
            kind = f"mixed {sense}"
        kinds.append(kind + (" overdamped" if entry[4] else ""))
    if probe is not None:
        P = probe_row(system, probe)
        R = _response_rows(system)
        p = np.abs(P @ shapes)
        largest = np.maximum(np.max(np.abs(R @ shapes), axis=0), p)
        part = p / np.maximum(largest, 1e-300)
    else:
        part = np.zeros(len(entries))
    return CoupledModes(
        speed_rpm=float(speed_rpm), frequency_Hz=np.array([e[0] for e in entries]),
        damping_ratio=np.array([e[1] for e in entries]), kind=tuple(kinds),
        overdamped=np.array([e[4] for e in entries], dtype=bool), axial_energy_fraction=e_ax,
        whirl_ratio=whirl, axial_probe_participation=part,
        roots=tuple(e[2] for e in entries), shapes=shapes, probe=probe)


def coupled_modes(system, speed_rpm: float | None = None, probe: AxialProbe | None = None,
                  max_frequency_Hz: float | None = None) -> CoupledModes:
    """Modes of the coupled rotor linearised at its static equilibrium, at speed_rpm (default
    the system's speed: only Ω·G changes).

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

    Returns
    -------
    CoupledModes
        See :func:`modes_from_matrices`.
    """
    speed = system.speed_rpm if speed_rpm is None else float(speed_rpm)
    if not (np.isfinite(speed) and speed >= 0):
        raise InputError("speed_rpm", speed_rpm, "must be finite and >= 0")
    M, K, C = system.linear_matrices(speed_rpm=speed)
    return modes_from_matrices(system, M, K, C, speed, probe, max_frequency_Hz)


@dataclass(frozen=True)
class CoupledCampbell:
    """Modes vs speed up to max_frequency_Hz (a ragged set: per speed a CoupledModes).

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
        n = max(m.frequency_Hz.size for m in self.modes)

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
            {"frequency": (dims, pad("frequency_Hz"), {"units": "Hz"}),
             "damping_ratio": (dims, pad("damping_ratio"), {"units": "1"}),
             "axial_energy_fraction": (dims, pad("axial_energy_fraction"), {"units": "1"}),
             "axial_probe_participation": (dims, pad("axial_probe_participation"),
                                           {"units": "1"}),
             "kind": (dims, kinds.astype(str)),
             "one_x": ("speed", self.speed_rpm / 60.0, {"units": "Hz"})},
            coords={"speed": ("speed", self.speed_rpm, {"units": "rpm"}),
                    "mode": np.arange(n)},
            attrs={"note": "frequency is NaN beyond a speed's number of modes"})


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
            ds[f"{name}_magnitude"] = (d, np.abs(data), {"units": units})
            ds[f"{name}_phase"] = (d, np.angle(data), {"units": "rad"})
        return ds


def receptance(system, frequency_Hz, input: str, node: int, probe: AxialProbe) -> Receptance:
    """H(ω) = (K − ω²M + iω(C + ΩG))⁻¹·b for an input b at a node.

    'axial force': b on w; 'lateral force': b on u; both at the system's speed.
    'unbalance': b = Ω²·(1, −i) on (u, v) (force m·e·Ω²·(cos Ωt, sin Ωt) = Re(b e^{iΩt})),
    Ω = 2πf, the gyroscopic term at Ω too.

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
        w = 2 * np.pi * fi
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
    return Receptance(frequency_Hz=f, probe=out @ P, collar_axial=out[:, rows[0]],
                      collar_tilt_x=out[:, rows[1]], collar_tilt_y=out[:, rows[2]],
                      input=input, node=int(node))
