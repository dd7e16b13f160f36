"""Linear model of the collar with every pad of both sides: assembly, eigenvalues, modes.

Degrees of freedom (perturbations about the static state, SI):

- ξ: collar (and rotor) axial displacement [m], +x towards the reverse side, mass m_r;
- per pad k of each side: pitch α_k and roll β_k [rad] about the pivot (inertias J_p, J_r);
  with a compliant pivot also the pad's axial displacement w_k [m] towards the collar (pad
  mass m_p, tangent pivot stiffness k_p, optional pivot damping c_p).

The film at pad k's pivot changes by δh = s·ξ − w_k (s = +1 direct, −1 reverse), so the film
coordinates are q_k = T·u_k with u_k = (ξ, w_k, α_k, β_k) and
T = [[s, −1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]. The film's generalised forces
δQ = −K·q − C·q̇ do the virtual work δQ·δq, so they enter the equations as Tᵀ·K·T and
Tᵀ·C·T (restoring, M·ü + C·u̇ + K·u = 0). An optional rotational pivot damping c_t
[N·m·s/rad] (a linearised pivot friction) acts on α_k, β_k.

Eigenvalues λ of M·ü + C·u̇ + K·u = 0 come from the one modal engine, thrustdyn.solvers.linear,
on the state matrix [[0, I], [−M⁻¹K, −M⁻¹C]] where its conditioning test passes
(solvers.linear.standard_form_applies: M is diagonal, M⁻¹ one division per entry, and every
DOF's rate scale √(K_ii/m_i), C_ii/m_i within 1e3 of the others, as on the rig: the solver's
balancing then equilibrates the pads' inertias and the collar's mass; the unbalanced pencil
lost up to 3e-7 of the rig's least damped roots), else on the generalised pencil
[[0, I], [−K, −C]]·z = λ·[[I, 0], [0, M]]·z, z = (u, λu) (pads of vanishing inertia on a heavy
collar), with its
convention: each oscillating mode (Im λ > 0) reports its natural frequency |λ|/2π, its damped frequency Im λ/2π [Hz], its
damping ratio ζ = −Re λ/|λ| and growth rate σ = Re λ [1/s]; a real root (a pad's tilt relaxing
on its film, a collar creeping on free pads) is not a mode: it is a :class:`NonOscillatingRoot`
with its decay rate −λ [1/s], classified as the modes are. The system is stable when every
σ < 0 and every decay rate > 0.

Classification: the modal kinetic energy ½·m_i·|λ·u_i|² of each coordinate, summed over three
groups (the collar; the pads' axial coordinates; the pads' tilts, pitch + roll), names the
kind: the group holding at least 2/3 of the energy ("collar axial", "pad axial", or for the
tilts "pad pitch", "pad roll", or "pad pitch-roll" when neither tilt holds 2/3 of the tilt
energy: the film's cross-coupled tilt stiffness then makes the pad wobble), and "coupled"
when no group reaches 2/3 (collar and pads move together with comparable energies); the
side (pad-set label) holding at least 90 % of the pads' energy, else "both"; and
the circumferential pattern: the discrete Fourier transform of the pad amplitudes over the
pad index gives the wave number n (0: every pad in phase; n ≥ 1: a travelling — or, for a
degenerate pair, standing — pattern of n waves around the bearing). Only the n = 0 pattern
moves the collar (Σ_k e^{2πink/N} = 0 otherwise): pad patterns with n ≥ 1 are the modes of one
pad with the collar held.

Identical pads make clusters of equal eigenvalues (the patterns n ≥ 1 of a side, and with
both sides alike their in-phase patterns moving against each other: 2N − 1 equal roots), in
which the eigensolver picks any basis at round-off. The energies per coordinate and per wave
number are therefore averaged over each cluster's eigenspace (mass-weighted,
thrustdyn.solvers.linear.cluster_averaged): every member of a cluster reports the cluster's
shares (for 2N − 1 alike pads, half on each side and 1/(2N − 1) in phase), and its dominant
wave number, ties at 1e-9 going to the lowest |n|.

Collar tilts (optional, ``assemble(..., collar_tilt=CollarTilt(...))``): two more collar DOFs,
the tilts a = (a_x, a_y) [rad] about the bearing's x and y axes (bearing.collar_law's frame and
convention), with the collar's diametral moment of inertia I_c [kg·m²], the rotor's tilt restraint
k_t [N·m/rad] and an optional tilt damping c_t [N·m·s/rad] on each tilt. Pad k's film
coordinates then follow the collar plane, q_k = s·E_k·(ξ, a_x, a_y) + (−w_k, α_k, β_k) with
E_k = :func:`thrustdyn.bearing.collar_law.pad_plane_map` at its pivot (X_k, Y_k) =
r_p·(cos ψ_k, sin ψ_k), ψ_k = 2πk/N + ψ_0 (PadSet.pivot_radius_m, PadSet.pivot_angle_rad), and s
the side's sign (collar_law: direct pads +E_k, reverse pads −E_k). Modes whose collar tilts
hold the dominant share of the kinetic energy are "collar tilt".

References: Lund, J. W., "Spring and damping coefficients for the tilting-pad journal
bearing", ASLE Trans. 7 (1964) 342–352 (pad assembly); Meirovitch, *Principles and Techniques
of Vibrations* (1997), §4 (state-space eigenproblem of non-symmetric systems).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.pad.condensation import condensed_pad_impedance
from thrustdyn.solvers.linear import (
    REAL_ROOT_RTOL, cluster_averaged, eigenvalue_clusters, least_damped_index,
    modal_decomposition, select_mode)
from thrustdyn.models.assembly import GROUND, Assembly, LinearElement, spring
from thrustdyn.units import rad_s_to_hz

KINDS = ("collar axial", "pad axial", "pad pitch", "pad roll", "pad pitch-roll", "coupled",
         "collar tilt")
"""Mode kinds: the coordinate group holding at least DOMINANT_SHARE of the modal kinetic
energy, or "coupled" when none does (the index into KINDS is what maps store; "collar tilt"
only with the collar tilt DOFs, appended so the other indices keep their meaning)."""
PAD_KINDS = ("pad axial", "pad pitch", "pad roll", "pad pitch-roll")
"""The kinds of a mode of the pads (the collar nearly at rest)."""
DOMINANT_SHARE = 2.0 / 3.0
"""A group (collar, pad axial, pad tilt) names the kind when it holds this share of the energy."""
MIXED_TILT_SHARE = 2.0 / 3.0
"""A tilt mode is 'pad pitch' ('pad roll') when pitch (roll) holds this share of its tilt energy."""


@dataclasses.dataclass(frozen=True, eq=False)
class PadSet:
    """The pads of one side as linear bodies: N identical pads at angles 2πk/N.

    K, C: one pad's restoring film coefficients (3×3, q = (h_p, pitch, roll));
    pad_mass_kg is used only with a finite pivot stiffness (None with a rigid pivot).

    Attributes
    ----------
    side : str
        'direct' or 'reverse'.
    n_pads : int
        Number of pads N.
    sign : float
        dh/dx of the side's films: +1 direct, −1 reverse.
    K : numpy.ndarray
        Film stiffness of one pad (3×3): rows (W [N], M_pitch, M_roll [N·m]), columns
        (h_p [m], pitch, roll [rad]).
    C : numpy.ndarray
        Film damping of one pad (3×3), same rows and columns [per s].
    pitch_inertia_kg_m2, roll_inertia_kg_m2 : float
        Pad tilt inertias about the pivot [kg·m²].
    pivot_stiffness_N_m : float
        Pivot stiffness [N/m] (inf: rigid, no axial pad DOF).
    pad_mass_kg : float or None
        Pad mass [kg].
    pivot_damping_N_s_m : float
        Pivot translation damping [N·s/m].
    tilt_damping_N_m_s_rad : float
        Pad tilt damping [N·m·s/rad].
    pivot_radius_m : float or None
        Pivot radius r_p [m]; needed only with the collar tilt DOFs.
    pivot_angle_rad : float
        Angle ψ_0 of pad 0's pivot [rad] (pad k's pivot at ψ_k = 2πk/N + ψ_0; with
        bearing.collar_law.pivot_points, ψ_0 = φ_0 + θ_p).
    """

    side: str
    n_pads: int
    sign: float
    K: np.ndarray
    C: np.ndarray
    pitch_inertia_kg_m2: float
    roll_inertia_kg_m2: float
    pivot_stiffness_N_m: float = np.inf
    pad_mass_kg: float | None = None
    pivot_damping_N_s_m: float = 0.0
    tilt_damping_N_m_s_rad: float = 0.0
    pivot_radius_m: float | None = None
    pivot_angle_rad: float = 0.0

    def pivot_points_m(self) -> np.ndarray:
        """Pivot coordinates (X_k, Y_k) = r_p·(cos ψ_k, sin ψ_k) [m], shape (N, 2).

        Returns
        -------
        numpy.ndarray
            Shape (n_pads, 2) [m].

        Raises
        ------
        InputError
            Without a finite pivot radius > 0.
        """
        r = self.pivot_radius_m
        if r is None or not (np.isfinite(r) and r > 0):
            raise InputError("pivot_radius_m", r,
                             "the collar tilt DOFs need each pad set's pivot radius (> 0)")
        psi = 2.0 * np.pi * np.arange(self.n_pads) / self.n_pads + self.pivot_angle_rad
        return float(r) * np.column_stack([np.cos(psi), np.sin(psi)])

    @property
    def axial_dof(self) -> bool:
        """True when the pads translate on a compliant pivot (an axial DOF per pad)."""
        return bool(np.isfinite(self.pivot_stiffness_N_m))


@dataclasses.dataclass(frozen=True)
class CollarTilt:
    """The collar's two tilt DOFs as a rigid body on the rotor (inputs of :func:`assemble`).

    Attributes
    ----------
    inertia_kg_m2 : float
        Diametral moment of inertia I_c of the collar (and the rotor it tilts with) [kg·m²],
        finite and > 0.
    stiffness_N_m_rad : float
        Tilt restraint k_t from the rotor (shaft bending, other bearings) [N·m/rad], finite
        and >= 0.
    damping_N_m_s_rad : float, optional
        Tilt damping c_t from the rotor [N·m·s/rad], finite and >= 0.

    Raises
    ------
    InputError
        Naming the field (``collar_tilt_inertia_kg_m2``, ``collar_tilt_stiffness_N_m_rad``,
        ``collar_tilt_damping_N_m_s_rad``) when a value is out of range.
    """

    inertia_kg_m2: float
    stiffness_N_m_rad: float
    damping_N_m_s_rad: float = 0.0

    def __post_init__(self):
        v = self.inertia_kg_m2
        if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
            raise InputError("collar_tilt_inertia_kg_m2", v, "must be finite and > 0")
        for name in ("stiffness_N_m_rad", "damping_N_m_s_rad"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v >= 0):
                raise InputError(f"collar_tilt_{name}", v, "must be finite and >= 0")


@dataclasses.dataclass(frozen=True)
class Dof:
    """One coordinate of the assembled system.

    Attributes
    ----------
    body : str
        "collar" or "pad".
    side : str
        "collar", "direct" or "reverse".
    pad : int
        Pad index on its side (−1 for the collar).
    coordinate : str
        "axial" [m], "pitch" or "roll" [rad].
    mass : float
        Mass [kg] (axial) or inertia [kg·m²] (tilts) on the diagonal of M.
    """

    body: str          # "collar" or "pad"
    side: str          # "collar", "direct", "reverse"
    pad: int           # pad index on its side (−1 for the collar)
    coordinate: str    # "axial", "pitch", "roll", "tilt_x", "tilt_y"
    mass: float        # kg or kg·m²


COLLAR_DOFS = ("collar.axial", "collar.tilt_x", "collar.tilt_y")
"""The collar's DOF names in the assembly (held when not assembled)."""


def _dof_name(dof: Dof) -> str:
    """The assembly's name of a DOF: ``collar.axial``, ``direct[3].pitch``, ..."""
    if dof.body == "collar":
        return f"collar.{dof.coordinate}"
    return f"{dof.side}[{dof.pad}].{dof.coordinate}"


@dataclasses.dataclass(frozen=True, eq=False)
class LinearSystem:
    """M·ü + C·u̇ + K·u = 0 of the collar and its pads, with the meaning of each DOF.

    Attributes
    ----------
    mass : numpy.ndarray
        M, diagonal (n, n) [kg, kg·m²].
    damping : numpy.ndarray
        C (n, n) [N·s/m, N·m·s/rad and couplings].
    stiffness : numpy.ndarray
        K (n, n) [N/m, N·m/rad and couplings].
    dofs : tuple of Dof
        Meaning of each coordinate.
    pad_sets : tuple of PadSet
        The pad sets assembled.
    collar_tilt : CollarTilt or None
        The collar tilt inputs when the tilt DOFs (1, 2) are assembled, else None.
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    dofs: tuple[Dof, ...]
    pad_sets: tuple[PadSet, ...]
    collar_tilt: CollarTilt | None = None

    @property
    def n_collar(self) -> int:
        """Number of collar DOFs at the head of ``dofs`` (0 held, 1 axial, 3 with tilts)."""
        return sum(1 for d in self.dofs if d.body == "collar")


def _check_set(ps: PadSet) -> None:
    for name in ("pitch_inertia_kg_m2", "roll_inertia_kg_m2"):
        value = getattr(ps, name)
        if not (np.isfinite(value) and value > 0):
            raise InputError(name, value, "a pad inertia must be finite and > 0")
    if ps.axial_dof:
        if ps.pad_mass_kg is None or not (np.isfinite(ps.pad_mass_kg) and ps.pad_mass_kg > 0):
            raise InputError("pad_mass_kg", ps.pad_mass_kg,
                             "a compliant pivot needs a finite pad mass > 0")
        if not ps.pivot_stiffness_N_m >= 0:
            raise InputError("pivot_stiffness_N_m", ps.pivot_stiffness_N_m, "must be >= 0")
    for name in ("pivot_damping_N_s_m", "tilt_damping_N_m_s_rad"):
        value = getattr(ps, name)
        if not (np.isfinite(value) and value >= 0):
            raise InputError(name, value, "must be finite and >= 0")
    for name in ("K", "C"):
        a = np.asarray(getattr(ps, name), float)
        if a.shape != (3, 3) or not np.all(np.isfinite(a)):
            raise InputError(name, a.shape, "pad film coefficients must be finite 3x3")


def assemble(pad_sets, rotor_mass_kg: float | None,
             collar_tilt: CollarTilt | None = None) -> LinearSystem:
    """Assemble M, C, K of the collar (mass rotor_mass_kg) and every pad of pad_sets.

    rotor_mass_kg None: the collar is held (ξ ≡ 0, no collar DOF): the pads alone.

    Per pad, the local coordinates (ξ collar, w pad axial, α pitch, β roll) map to the film
    coordinates by h_p = s·ξ − w, pitch = α, roll = β (s the side's sign); the pad adds
    Tᵀ·K·T and Tᵀ·C·T, the pivot spring k_p and damping on w, the tilt damping on α, β.
    With collar_tilt the collar also tilts (a_x, a_y, DOFs 1 and 2): the film coordinates are
    s·E_k·(ξ, a_x, a_y) + (−w, α, β) (module docstring), the collar tilts carry I_c, k_t, c_t.

    Parameters
    ----------
    pad_sets : sequence of PadSet
        The pads of each side (with collar_tilt: each with its pivot_radius_m).
    rotor_mass_kg : float or None
        Collar (rotor) axial mass [kg], finite and > 0.
    collar_tilt : CollarTilt or None, optional
        The collar tilt DOFs' inertia, rotor restraint and damping; None (default): the
        axial-only collar.

    Returns
    -------
    LinearSystem

    Raises
    ------
    InputError
        For bad masses, inertias or coefficients, collar tilts with the collar held, or a pad
        set without its pivot radius when the tilts are on.
    """
    dofs: list[Dof] = []
    if rotor_mass_kg is not None:
        if not (np.isfinite(rotor_mass_kg) and rotor_mass_kg > 0):
            raise InputError("rotor_mass_kg", rotor_mass_kg, "must be finite and > 0")
        dofs.append(Dof("collar", "collar", -1, "axial", float(rotor_mass_kg)))
    if collar_tilt is not None:
        if not isinstance(collar_tilt, CollarTilt):
            raise InputError("collar_tilt", type(collar_tilt).__name__, "must be a CollarTilt")
        if rotor_mass_kg is None:
            raise InputError("collar_tilt", "collar held",
                             "the collar tilt DOFs need the collar axial DOF (rotor_mass_kg)")
        for coordinate in ("tilt_x", "tilt_y"):
            dofs.append(Dof("collar", "collar", -1, coordinate, float(collar_tilt.inertia_kg_m2)))
    blocks = []  # (pad set, pad index, indices of (w or None, α, β))
    for ps in pad_sets:
        _check_set(ps)
        if collar_tilt is not None:
            ps.pivot_points_m()  # InputError without a pivot radius
        for k in range(ps.n_pads):
            idx = []
            if ps.axial_dof:
                idx.append(len(dofs))
                dofs.append(Dof("pad", ps.side, k, "axial", float(ps.pad_mass_kg)))
            else:
                idx.append(None)
            for coordinate, inertia in (("pitch", ps.pitch_inertia_kg_m2),
                                        ("roll", ps.roll_inertia_kg_m2)):
                idx.append(len(dofs))
                dofs.append(Dof("pad", ps.side, k, coordinate, float(inertia)))
            blocks.append((ps, k, idx))
    # The collar and its pads as elements of the one assembly (models/assembly): the masses
    # and inertias (one diagonal element); the films' terms on the collar alone, summed pad by
    # pad in order (one element); per pad set one element holding its pads' films on (collar,
    # pad) coordinates without that collar block, their pivot springs and dampers and tilt
    # dampers to ground; the collar's tilt restraint.
    names = [_dof_name(d) for d in dofs]
    physical = list(dict.fromkeys([COLLAR_DOFS[i] for i in range(3)] + names))
    elements = [LinearElement(tuple(names), mass=np.diag([d.mass for d in dofs]),
                              name="masses and inertias")]
    nc = sum(1 for d in dofs if d.body == "collar")
    collar_k, collar_c = np.zeros((nc, nc)), np.zeros((nc, nc))
    if collar_tilt is not None:
        from thrustdyn.bearing.collar_law import pad_plane_map
    start = 0
    for ps in pad_sets:
        n_pads = ps.n_pads
        own = blocks[start:start + n_pads]
        start += n_pads
        width = 3 if ps.axial_dof else 2  # the pad's own DOFs (w, α, β or α, β)
        pad_T = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])[:, 3 - width:]
        if collar_tilt is None:
            collar_T = np.array([[ps.sign], [0.0], [0.0]])[:, :nc]
            maps = [collar_T] * n_pads
        else:
            maps = [ps.sign * pad_plane_map(xy, ps.pivot_radius_m) for xy in ps.pivot_points_m()]
        k_film, c_film = np.asarray(ps.K, float), np.asarray(ps.C, float)
        size = nc + n_pads * width
        k_set, c_set = np.zeros((size, size)), np.zeros((size, size))
        for k, E in enumerate(maps):
            T = np.hstack([E, pad_T])
            kl, cl = T.T @ k_film @ T, T.T @ c_film @ T
            collar_k += kl[:nc, :nc]
            collar_c += cl[:nc, :nc]
            sl = slice(nc + k * width, nc + (k + 1) * width)
            for full, part in ((k_set, kl), (c_set, cl)):
                full[:nc, sl] = part[:nc, nc:]
                full[sl, :nc] = part[nc:, :nc]
                full[sl, sl] = part[nc:, nc:]
        diagonal = np.arange(nc, size)
        if ps.axial_dof:
            axial = diagonal[::width]
            k_set[axial, axial] += ps.pivot_stiffness_N_m
            c_set[axial, axial] += ps.pivot_damping_N_s_m
            tilts = np.setdiff1d(diagonal, axial)
        else:
            tilts = diagonal
        k_set[tilts, tilts] += 0.0
        c_set[tilts, tilts] += ps.tilt_damping_N_m_s_rad
        rows = [names[i] for i in range(nc)] + [names[i] for _, _, idx in own
                                                 for i in idx if i is not None]
        elements.append(LinearElement(tuple(rows), stiffness=k_set, damping=c_set,
                                      name=f"{ps.side} pads"))
    if nc:
        elements.insert(1, LinearElement(tuple(names[:nc]), stiffness=collar_k, damping=collar_c,
                                         name="pad films on the collar"))
    if collar_tilt is not None:
        for i in (1, 2):
            elements.append(spring(names[i], GROUND, collar_tilt.stiffness_N_m_rad,
                                   collar_tilt.damping_N_m_s_rad, "collar tilt restraint"))
    M, K, C, _ = Assembly(physical, elements, coordinates=[(name,) for name in names]).matrices
    return LinearSystem(mass=M, damping=C, stiffness=K, dofs=tuple(dofs), pad_sets=tuple(pad_sets),
                        collar_tilt=collar_tilt)


@dataclasses.dataclass(frozen=True)
class Mode:
    """One oscillating mode (eigenvalue λ, Im λ > 0) of the linear system and what moves in it.

    Attributes
    ----------
    eigenvalue : complex
        λ [rad/s] (real part the growth rate [1/s]).
    natural_frequency_Hz : float
        |λ|/2π [Hz].
    damped_frequency_Hz : float
        Im λ/2π [Hz] (``frequency_Hz``).
    damping_ratio : float
        ζ = −Re λ/|λ| [-].
    growth_rate_1_s : float
        σ = Re λ [1/s].
    kind : str
        One of KINDS: the coordinate group with most of the modal kinetic energy.
    side : str
        'direct', 'reverse', 'both' or 'collar' (the side holding the pads' energy).
    wave_number : int
        Dominant circumferential wave number of the pad pattern (0: in phase).
    energy_fractions : dict
        Shares of the modal kinetic energy per group [-].
    shape : numpy.ndarray
        Displacement eigenvector on the DOFs.
    """

    eigenvalue: complex
    natural_frequency_Hz: float
    damped_frequency_Hz: float
    damping_ratio: float
    growth_rate_1_s: float
    kind: str
    side: str
    wave_number: int
    energy_fractions: dict
    shape: np.ndarray = dataclasses.field(repr=False, compare=False)

    @property
    def frequency_Hz(self) -> float:
        """The damped frequency Im λ/2π [Hz] (``damped_frequency_Hz``): that of the maps."""
        return self.damped_frequency_Hz

    @property
    def pattern(self) -> str:
        """'in phase' (n = 0), the circumferential wave pattern of the pads ('travelling, n
        waves'), or 'mixed' when no single pattern holds the mode (wave number 0 without the
        in-phase pads dominating)."""
        if self.energy_fractions.get("in-phase pads", 1.0) >= 0.5:
            return "in phase"
        if self.wave_number == 0:
            return "mixed (no single wave pattern)"
        waves = "wave" if self.wave_number == 1 else "waves"
        return f"travelling, {self.wave_number} {waves}"

    def to_dict(self) -> dict:
        """Plain-Python summary (JSON-able)."""
        return {"natural_frequency_Hz": self.natural_frequency_Hz,
                "damped_frequency_Hz": self.damped_frequency_Hz,
                "damping_ratio": self.damping_ratio,
                "growth_rate_1_s": self.growth_rate_1_s, "kind": self.kind, "side": self.side,
                "wave_number": self.wave_number, "pattern": self.pattern,
                "eigenvalue_real_1_s": float(self.eigenvalue.real),
                "eigenvalue_imag_rad_s": float(self.eigenvalue.imag),
                "energy_fractions": dict(self.energy_fractions)}


@dataclasses.dataclass(frozen=True)
class NonOscillatingRoot:
    """A real eigenvalue λ of the linear system (not a mode) and what moves in it.

    Attributes
    ----------
    decay_rate_1_s : float
        −λ [1/s] (< 0: a divergence).
    kind, side : str
        As for :class:`Mode`.
    energy_fractions : dict
        Shares of the root's kinetic energy per group [-].
    """

    decay_rate_1_s: float
    kind: str
    side: str
    energy_fractions: dict

    def to_dict(self) -> dict:
        """Plain-Python summary (JSON-able)."""
        return {"decay_rate_1_s": self.decay_rate_1_s, "kind": self.kind, "side": self.side}


def eigenvalues(system: LinearSystem) -> tuple[np.ndarray, np.ndarray]:
    """(λ, u): every eigenvalue of the system and its displacement eigenvector (columns).

    Of thrustdyn.solvers.linear.modal_decomposition (z = (u, u̇)), on the state matrix of the
    diagonal M where solvers.linear.standard_form_applies, else on the generalised pencil
    (``generalised="unless diagonal mass"``).

    Parameters
    ----------
    system : LinearSystem
        The assembled system.

    Returns
    -------
    lam : numpy.ndarray
        Eigenvalues λ [rad/s].
    u : numpy.ndarray
        Displacement parts of the eigenvectors, shape (n, 2n).
    """
    dec = modal_decomposition(system.mass, system.stiffness, system.damping, generalised="unless diagonal mass")
    return dec.all_eigenvalues, dec.all_shapes


def _side_of(label: str) -> str:
    """'direct' or 'reverse' of a pad-set label ('direct', 'bearing-1 reverse', ...)."""
    return label.rsplit(" ", 1)[-1]


def _classify(system: LinearSystem, lam: np.ndarray, u: np.ndarray) -> list[Mode]:
    """The Mode of each eigenpair (λ_j, u[:, j]), classified by its modal kinetic energy
    (module docstring). The energies per coordinate and per wave number are averaged over each
    degenerate cluster's eigenspace (thrustdyn.solvers.linear.cluster_averaged, weighted by the
    masses): identical pads give clusters of equal eigenvalues, whose every member then reports
    the cluster's shares, whatever basis the eigensolver picked."""
    dofs = system.dofs
    mass = np.array([d.mass for d in dofs])
    keys = _pattern_keys(dofs)
    averaged = cluster_averaged(lam, u, lambda q: {
        "energy": mass[:, None] * np.abs(q) ** 2, "by_n": _pattern_power(dofs, q)[1]}, mass)
    energy = averaged["energy"]                                  # (n_dof, n_modes)
    total = np.ascontiguousarray(energy.T).sum(axis=1)           # per mode, as energy[:, j].sum()
    total = np.where(total == 0.0, 1.0, total)
    share = energy / total
    zero = np.zeros(lam.size)
    tilted = system.collar_tilt is not None
    names = ("collar axial",) + (("collar tilt",) if tilted else ()) + (
        "pad axial", "pad pitch", "pad roll")
    groups = {kind: zero for kind in names}
    sides: dict[str, np.ndarray] = {}
    for d, e in zip(dofs, share):
        if d.body == "collar":
            key = "collar axial" if d.coordinate == "axial" else "collar tilt"
        else:
            key = f"pad {d.coordinate}"
        groups[key] = groups[key] + e
        if d.body == "pad":
            sides[d.side] = sides.get(d.side, zero) + e
    waves, in_phase = _dominant_pattern(keys, averaged["by_n"])
    out = []
    for j, value in enumerate(lam):
        g = {k: float(v[j]) for k, v in groups.items()}
        s = {k: float(v[j]) for k, v in sides.items()}
        tilt = g["pad pitch"] + g["pad roll"]
        ranked = {"collar axial": g["collar axial"], "pad axial": g["pad axial"],
                  "pad tilt": tilt}
        if tilted:
            ranked["collar tilt"] = g["collar tilt"]
        kind = max(ranked, key=ranked.get)
        if ranked[kind] < DOMINANT_SHARE:
            kind = "coupled"
        elif kind == "pad tilt":
            pitch_share = g["pad pitch"] / tilt
            kind = "pad pitch" if pitch_share >= MIXED_TILT_SHARE else (
                "pad roll" if pitch_share <= 1.0 - MIXED_TILT_SHARE else "pad pitch-roll")
        mag = abs(value)
        zeta = float(-value.real / mag) if mag > 0 else 0.0
        by_side = {"direct": 0.0, "reverse": 0.0}
        for label, e in s.items():
            by_side[_side_of(label)] += e
        fractions = {**g, **{f"{k} side": float(v) for k, v in by_side.items()},
                     "in-phase pads": float(in_phase[j])}
        out.append(Mode(eigenvalue=complex(value),
                        natural_frequency_Hz=float(rad_s_to_hz(mag)),
                        damped_frequency_Hz=float(rad_s_to_hz(abs(value.imag))),
                        damping_ratio=zeta,
                        growth_rate_1_s=float(value.real), kind=kind, side=_side_label(s),
                        wave_number=int(waves[j]), energy_fractions=fractions,
                        shape=u[:, j].copy()))
    return out


@functools.lru_cache(maxsize=64)
def _pattern_groups(dofs) -> tuple[tuple[np.ndarray, int, float], ...]:
    """Per pad set (side label) and coordinate, in order: (the DOF indices of its pads,
    their count, the first one's mass or inertia) (:func:`_pattern_power`)."""
    groups = []
    labels = list(dict.fromkeys(d.side for d in dofs if d.body == "pad"))
    for side in labels:
        for coordinate in ("axial", "pitch", "roll"):
            idx = [i for i, d in enumerate(dofs)
                   if d.body == "pad" and d.side == side and d.coordinate == coordinate]
            if idx:
                groups.append((np.array(idx), len(idx), dofs[idx[0]].mass))
    return tuple(groups)


def _pattern_keys(dofs) -> list[int]:
    """The wave numbers |n| of :func:`_pattern_power`'s rows, ascending."""
    return sorted({min(j, n - j) for _, n, _ in _pattern_groups(tuple(dofs)) for j in range(n)})


def _pattern_power(dofs, u) -> tuple[list[int], np.ndarray]:
    """(wave numbers |n|, the pads' kinetic energy in each, shape (n_keys, n_columns)) of each
    column of u (quadratic in the column).

    Per pad set (side label) and coordinate, the DFT over the pad index of the amplitudes;
    Parseval splits the energy by |n| (n and N − n merged).
    """
    by_n: dict[int, np.ndarray] = {}
    n_modes = u.shape[1]
    for idx, n, mass in _pattern_groups(tuple(dofs)):
        power = np.abs(np.fft.fft(u[idx], axis=0)) ** 2 / n * mass
        for j, p in enumerate(power):
            key = min(j, n - j)
            by_n[key] = by_n.get(key, np.zeros(n_modes)) + p
    keys = sorted(by_n)
    return keys, np.array([by_n[k] for k in keys]).reshape(len(keys), n_modes)


def _dominant_pattern(keys, power) -> tuple[np.ndarray, np.ndarray]:
    """(wave number, share of the pads' kinetic energy in the in-phase pattern n = 0) of each
    mode from its energy per wave number (:func:`_pattern_power`, cluster-averaged).

    The wave number is the dominant one, ties at round-off to the lowest |n| (a degenerate
    cluster of patterns n ≥ 1, when only the collar couples the pads, spreads its energy
    evenly over them).
    """
    n_modes = power.shape[1]
    if not keys:
        return np.zeros(n_modes, dtype=int), np.ones(n_modes)
    pads = power.sum(axis=0)
    order = np.array(keys, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        shares = power / np.where(pads > 0.0, pads, 1.0)
    waves = np.array([keys[select_mode(shares[:, j], order, largest=True)]
                      for j in range(n_modes)], dtype=int)
    with np.errstate(divide="ignore", invalid="ignore"):
        share = power[keys.index(0)] / pads if 0 in keys else np.zeros(n_modes)
    none = pads <= 0.0
    return np.where(none, 0, waves), np.where(none, 1.0, share)


def _side_label(sides: dict) -> str:
    """The pad set holding at least 90 % of the pads' energy, else 'both' ('collar': none)."""
    total = sum(sides.values())
    if total == 0:
        return "collar"
    label = max(sides, key=sides.get)
    return label if sides[label] >= 0.9 * total else "both"


CLASSIFY = ("all", "least damped")
"""What :func:`modes_and_roots` classifies: every oscillating mode, or the least damped one."""


def _least_damped_cluster(system: LinearSystem, lam: np.ndarray, u: np.ndarray) -> list[Mode]:
    """[the least damped Mode] of the oscillating eigenpairs (λ_j, u[:, j]), classified alone.

    The choice is :func:`least_damped`'s on the same ζ and f_n (the formulas of
    :func:`_classify`, ``least_damped_index``); its kinetic energies are averaged over its
    degenerate cluster (``solvers.linear.eigenvalue_clusters``, a connected set of its own
    members), so it is labelled with the same values as when every mode is classified."""
    if lam.size == 0:
        return []
    mag = np.abs(lam)
    zeta = [float(-v.real / m) if m > 0 else 0.0 for v, m in zip(lam, mag)]
    natural = [float(rad_s_to_hz(m)) for m in mag]
    chosen = least_damped_index(zeta, natural)
    cluster = eigenvalue_clusters(lam)
    members = np.flatnonzero(cluster == cluster[chosen])
    labelled = _classify(system, lam[members], u[:, members])
    return [labelled[int(np.flatnonzero(members == chosen)[0])]]


def _non_decaying_roots(system: LinearSystem, lam: np.ndarray, u: np.ndarray) -> list:
    """The real roots that do not decay (−λ <= 0: what makes a point unstable), each labelled
    as among all roots (over its cluster of real parts, ``cluster_averaged``), with their
    indices into ``lam``: ([Mode-like labels], indices)."""
    grow = np.flatnonzero(-lam.real <= 0.0)
    if grow.size == 0:
        return [], grow
    cluster = eigenvalue_clusters(lam.real)
    members = np.flatnonzero(np.isin(cluster, cluster[grow]))
    labelled = _classify(system, lam[members], u[:, members])
    keep = np.isin(members, grow)
    return [m for m, k in zip(labelled, keep) if k], members[keep]


def modes_and_roots(system: LinearSystem, classify: str = "all") -> tuple[
        tuple[Mode, ...], tuple[NonOscillatingRoot, ...]]:
    """The oscillating modes (in the engine's order: by damped frequency, the members of a
    degenerate cluster adjacent) and the
    non-oscillating roots (by decay rate) of the system, labelled by their kinetic energy.

    Parameters
    ----------
    system : LinearSystem
        The assembled system.
    classify : {"all", "least damped"}
        "least damped": ``modes`` holds only the least damped mode (:func:`least_damped`'s
        choice) and ``roots`` only the real roots that do not decay (decay rate <= 0), each
        labelled as among all (what a stability map stores, and enough for ``stable``); the
        others are not labelled.

    Returns
    -------
    modes : tuple of Mode
    roots : tuple of NonOscillatingRoot
    """
    if classify not in CLASSIFY:
        raise InputError("classify", classify, f"must be one of {list(CLASSIFY)}")
    least = classify == "least damped"

    def label(lam, u):
        oscillating = lam.size and not np.all(
            np.abs(lam.imag) <= REAL_ROOT_RTOL * np.maximum(np.abs(lam), 1.0))
        if least and oscillating:
            return {"modes": _least_damped_cluster(system, lam, u)}
        if least:
            found, index = _non_decaying_roots(system, lam, u)
            return {"modes": found, "index": index}
        return {"modes": _classify(system, lam, u)}

    dec = modal_decomposition(system.mass, system.stiffness, system.damping, generalised="unless diagonal mass",
                              label=label)
    found = tuple(dec.labels["modes"])
    decay = dec.decay_rate_1_s[dec.decay_labels["index"]] if least else dec.decay_rate_1_s
    roots = tuple(NonOscillatingRoot(decay_rate_1_s=float(d), kind=m.kind, side=m.side,
                                     energy_fractions=m.energy_fractions)
                  for d, m in zip(decay, dec.decay_labels["modes"]))
    return found, roots


def modes(system: LinearSystem) -> tuple[Mode, ...]:
    """Every oscillating mode (one per conjugate pair, Im λ > 0), sorted by damped frequency.

    Real roots are not modes (:func:`modes_and_roots`).

    Parameters
    ----------
    system : LinearSystem
        The assembled system.

    Returns
    -------
    tuple of Mode
        Sorted by damped frequency [Hz] (thrustdyn.solvers.linear's order).
    """
    return modes_and_roots(system)[0]


def collar_impedance(system: LinearSystem, frequency_rad_s) -> np.ndarray:
    """Axial impedance the collar sees through every pad, the pads' DOFs condensed at ω.

    Lund's pad assembly (Lund 1964, the pad's equation of motion with its inertia solved for
    harmonic motion and eliminated), on the assembled system: with the dynamic stiffness
    D(ω) = K + iωC − ω²M partitioned into the collar DOF c and the pads' DOFs p (tilts and,
    on compliant pivots, the pads' axial DOFs),

        Z(ω) = D_cc − D_cp·D_pp⁻¹·D_pc + ω²·m_r,      k(ω) = Re Z,  c(ω) = Im Z / ω,

    the collar's own inertia m_r removed: Z is what the films, pads and pivots of both sides
    oppose to a harmonic collar motion ξ·e^{iωt} (force −Z·ξ). ω → 0 gives the free-tilt
    stiffness of massless pads, ω → ∞ the frozen tilt (pads held by their inertia). The
    eigenvalues λ of the system are the roots of m_r·λ² + Z(λ/i) = 0 (Z continued to complex
    frequency): only the in-phase pad pattern enters D_cp. Each pad couples only to the
    collar, so the Schur complement is the sum over the pads of the one pad condensation,
    Z = Σ_k s²·Z_eff,k[0, 0] (:func:`thrustdyn.pad.condensed_pad_impedance` with the pad's
    inertias, pivot and dampings), which is how it is computed; for one side with rigid pivots
    it is N times :func:`thrustdyn.bearing.condensation.reduced_impedance` of one pad.

    Parameters
    ----------
    system : LinearSystem
        An assembled system with the collar DOF (``assemble(pad_sets, rotor_mass_kg)``).
    frequency_rad_s : float or array_like
        ω [rad/s], finite and >= 0.

    With the collar tilt DOFs assembled, Z is the axial entry of
    :func:`collar_impedance_matrix` (the collar tilts held while it moves axially).

    Returns
    -------
    complex numpy.ndarray
        Z(ω) [N/m], of the shape of ``frequency_rad_s``.

    Raises
    ------
    InputError
        For a system without the collar DOF or a negative or non-finite frequency.
    """
    return collar_impedance_matrix(system, frequency_rad_s)[..., 0, 0]


def _collar_frequencies(system: LinearSystem, frequency_rad_s) -> np.ndarray:
    """The checked frequencies ω (1-D) [rad/s] of a system with the collar DOF."""
    if not system.dofs or system.dofs[0].body != "collar":
        raise InputError("system", "collar held", "the system has no collar DOF to condense onto")
    omega = np.atleast_1d(np.asarray(frequency_rad_s, dtype=float))
    if not np.all(np.isfinite(omega)) or np.any(omega < 0):
        raise InputError("frequency_rad_s", frequency_rad_s, "must be finite and >= 0")
    return omega


def collar_impedance_matrix(system: LinearSystem, frequency_rad_s) -> np.ndarray:
    """Impedance onto every collar DOF (ξ, and a_x, a_y with tilts), the pads condensed at ω.

    As :func:`collar_impedance`, with c the n_c collar DOFs (1, or 3 with the collar tilts):

        Z(ω) = D_cc − D_cp·D_pp⁻¹·D_pc − D_own(ω),   D = K + iωC − ω²M,

    D_own the collar's own terms (−ω²·m_r axially; k_t + iω·c_t − ω²·I_c on each tilt), so Z
    is what the films, pads and pivots oppose to a harmonic collar motion q·e^{iωt}
    (generalised forces −Z·q, rows and columns (x [m], a_x, a_y [rad]); units N/m, N/rad,
    N·m/m, N·m/rad). It is computed as Σ_k (s·E_k)ᵀ·Z_eff,k(ω)·(s·E_k), the one pad
    condensation :func:`thrustdyn.pad.condensed_pad_impedance` per pad (each pad couples only
    to the collar), as the bearing layer's collar coefficients are.

    Parameters
    ----------
    system : LinearSystem
        An assembled system with the collar DOF.
    frequency_rad_s : float or array_like
        ω [rad/s], finite and >= 0.

    Returns
    -------
    complex numpy.ndarray
        Z(ω), shape ``np.shape(frequency_rad_s) + (n_c, n_c)``.

    Raises
    ------
    InputError
        For a system without the collar DOF or a negative or non-finite frequency.
    """
    omega = _collar_frequencies(system, frequency_rad_s)
    nc = system.n_collar
    out = np.zeros(omega.shape + (nc, nc), dtype=complex)
    for ps in system.pad_sets:
        if system.collar_tilt is not None:
            from thrustdyn.bearing.collar_law import pad_plane_map

            maps = [ps.sign * pad_plane_map(xy, ps.pivot_radius_m) for xy in ps.pivot_points_m()]
        else:
            maps = [np.array([[ps.sign], [0.0], [0.0]])] * ps.n_pads
        z_eff = condensed_pad_impedance(
            ps.K, ps.C, omega, (ps.pitch_inertia_kg_m2, ps.roll_inertia_kg_m2),
            ps.pivot_stiffness_N_m,
            pad_mass_kg=ps.pad_mass_kg or 0.0, pivot_damping_N_s_m=ps.pivot_damping_N_s_m,
            tilt_damping_N_m_s_rad=ps.tilt_damping_N_m_s_rad)
        for E in maps:
            out += np.einsum("ia,fij,jb->fab", E, z_eff, E)
    return out.reshape(np.shape(frequency_rad_s) + (nc, nc))


def least_damped(mode_list) -> Mode:
    """The mode of smallest damping ratio (it loses stability first: ζ < 0 ⇔ σ > 0); ties at
    round-off go to the lowest natural frequency (thrustdyn.solvers.linear.least_damped_index).

    Parameters
    ----------
    mode_list : iterable of Mode
        The modes.

    Returns
    -------
    Mode
    """
    found = list(mode_list)
    return found[least_damped_index([m.damping_ratio for m in found],
                                    [m.natural_frequency_Hz for m in found])]
