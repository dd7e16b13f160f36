"""Which stiffness does the shaft really see? The rig's axial mode vs support and pivot stiffness.

For each per-pad pivot stiffness k_p (linear pivots in series with every pad's film, folded into
each side's curve: bearing/pivot.py) and each support stiffness k_s of bearing #2 (the rig
chain of the parameter set parameter_sets/rig_chain.py: shaft + bearing #1 housing on the loader + bearing #2
housing on its support), the chain is put in static equilibrium and linearised; the shaft mode
is the mode with the largest share of its kinetic energy in the shaft, m_s|φ_s|²/(φᴴMφ).
Reported: its natural frequency and damping ratio, and the effective stiffness the shaft sees,
k_eff = m_s·ω_n² (for the chain this is what a one-mass model would need to have the same
frequency). The converse question has a closed answer: to resonate at f the shaft must see
k = m_s·(2πf)².
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
import xarray as xr

from thrustdyn.bearing.force_law import AxialForceLaw
from thrustdyn.bearing.pivot import LinearPivot, PivotedForceLaw, PivotedSide
from thrustdyn.errors import InputError
from thrustdyn.solvers.linear import TIE_RTOL, linear_modes_at, select_mode
from thrustdyn.case import ChainSpec, RigChainParameters, build_chain, one_mass_chain
from thrustdyn.case import parse_chain_spec, rig_chain_parameters
from thrustdyn.units import hz_to_rad_s, kn_to_n

PADS_PER_BEARING = {"bearing-1": 6, "bearing-2": 8}
"""Pads per side of the rig bearings (paper Table 3); used when a law does not carry n_pads."""


def resonance_stiffness_N_m(frequency_Hz, mass_kg: float):
    """Stiffness a mass must see to resonate at f: k = m·(2πf)² [N/m].

    Parameters
    ----------
    frequency_Hz : float or array_like
        Resonance frequency f > 0 [Hz].
    mass_kg : float
        Mass m > 0 [kg].

    Returns
    -------
    numpy.ndarray
        k [N/m], the shape of frequency_Hz.

    Raises
    ------
    InputError
        Unless f > 0 and m > 0.
    """
    f = np.asarray(frequency_Hz, dtype=float)
    if np.any(f <= 0) or not mass_kg > 0:
        raise InputError("frequency_Hz / mass_kg", (frequency_Hz, mass_kg), "must be > 0")
    return mass_kg * hz_to_rad_s(f) ** 2


def side_curves(law: AxialForceLaw, n_pads: int | None = None):
    """The two sides of a law as ((W(h), C(h)) direct, (W, C) reverse, n_pads).

    From the law's ``side_laws()`` (BearingCurves: its per-side tables; any law that declares
    its sides the same way, e.g. an analytic law).

    Parameters
    ----------
    law : AxialForceLaw
        A law with ``side_laws() -> ((W, C) direct, (W, C) reverse, n_pads or None)``.
    n_pads : int, optional
        Pads per side, for a law that does not carry them (its n_pads is None).

    Returns
    -------
    tuple
        ((W, C) direct, (W, C) reverse, n_pads): W(s) -> (side load [N], dW/ds [N/m]) and
        C(s) -> (side damping [N·s/m], dC/ds [N·s/m²]) of the side's film position s [m].

    Raises
    ------
    InputError
        For a law without side_laws, or without pads per side when n_pads is not given.
    """
    sides = getattr(law, "side_laws", None)
    if not callable(sides):
        raise InputError("law", type(law).__name__,
                         "pivots need the per-side curves (a law with side_laws(), e.g. "
                         "BearingCurves)")
    direct, reverse, carried = sides()
    n = carried if carried is not None else n_pads
    if n is None:
        raise InputError("n_pads", None, "the law does not carry its pads per side: give n_pads")
    return tuple(direct), tuple(reverse), int(n)


def _film_range(side_force) -> tuple[float, float] | None:
    """(h_min, h_max) [m] of a tabulated side law (its interpolant's range), None if analytic."""
    lo, hi = getattr(side_force, "s_min", None), getattr(side_force, "s_max", None)
    return None if lo is None or hi is None else (float(lo), float(hi))


def with_linear_pivots(law: AxialForceLaw, pad_stiffness_N_m: float,
                       n_pads: int | None = None) -> AxialForceLaw:
    """The law with a linear pivot of stiffness k_p [N/m] under every pad (inf: the law itself).

    With a table range (x_min_m), the pivoted law's range is narrowed to the positions whose
    films lie inside both sides' tables.

    Parameters
    ----------
    law : AxialForceLaw
        A law with per-side curves (see :func:`side_curves`).
    pad_stiffness_N_m : float
        Pivot stiffness per pad k_p [N/m] (inf: rigid).
    n_pads : int, optional
        Pads per side (for a law that does not carry them).

    Returns
    -------
    AxialForceLaw
        A PivotedForceLaw, or law itself for k_p = inf.

    Raises
    ------
    InputError
        If the pivots are so soft that no collar position stays inside the film tables.
    """
    if math.isinf(pad_stiffness_N_m):
        return law
    (wd, cd), (wr, cr), n = side_curves(law, n_pads)
    pivot = LinearPivot(pad_stiffness_N_m=pad_stiffness_N_m)
    sides = [PivotedSide(w, c, n, pivot, film_range_m=_film_range(w)) for w, c in ((wd, cd), (wr, cr))]
    pivoted = PivotedForceLaw(*sides, law.clearance_m)
    if hasattr(law, "x_min_m"):
        # positions whose films (h = s + δ on each side) lie inside both sides' tables
        cl = law.clearance_m
        (d_lo, d_hi), (r_lo, r_hi) = (side.gap_range_m() for side in sides)
        margin = 2e-6 * cl  # room for the relative 1e-6 difference steps of the damping slope
        lo = max(d_lo, cl - r_hi, law.x_min_m) + margin
        hi = min(d_hi, cl - r_lo, law.x_max_m) - margin
        if not lo < hi:
            raise InputError("pad_stiffness_N_m", pad_stiffness_N_m,
                             "pivots this soft leave no collar position inside the film tables")
        pivoted.x_min_m, pivoted.x_max_m = lo, hi
    return pivoted


def shaft_mode_index(modes, mass_matrix: np.ndarray, shaft_index: int = 0) -> int:
    """Mode with the largest kinetic-energy share m_s|φ_s|²/(φᴴMφ) in the shaft.

    A shaft-dominated (share ≥ 1/2) oscillating mode is preferred to overdamped ones: the
    pairing of the real roots of several overdamped modes is not unique, and an overdamped
    mode does not resonate.

    Parameters
    ----------
    modes : LinearModes
        Modes of the chain (shapes, overdamped).
    mass_matrix : numpy.ndarray
        M [kg].
    shaft_index : int, optional
        DOF of the shaft.

    Returns
    -------
    int
        Index of the shaft mode.
    """
    shares = []
    for j in range(modes.shapes.shape[1]):
        phi = modes.shapes[:, j]
        total = float(np.real(np.conj(phi) @ mass_matrix @ phi))
        share = mass_matrix[shaft_index, shaft_index] * abs(phi[shaft_index]) ** 2 / total
        dominated = share >= 0.5 - TIE_RTOL  # a share of 1/2 at round-off is 1/2
        shares.append(share + (1.0 if dominated and not modes.overdamped[j] else 0.0))
    # shares tied at round-off: the lowest natural frequency
    return select_mode(shares, modes.natural_frequency_Hz, largest=True)


def shaft_receptance_peak(mass, stiffness, damping, shaft_index: int = 0,
                          band_Hz=(1.0, 5000.0), n_grid: int = 800) -> tuple[float, float, bool]:
    """Frequency [Hz] and value [m/N] of the peak of the shaft's driving-point receptance
    |H_ss(ω)|, H = (K − ω²M + iωC)⁻¹, on a log grid refined by a parabola in log f, and
    whether it is a resonance (an interior maximum; else the static end of the band).

    Parameters
    ----------
    mass, stiffness, damping : numpy.ndarray
        M [kg], K [N/m], C [N·s/m].
    shaft_index : int, optional
        DOF of the shaft.
    band_Hz : tuple of float, optional
        Frequency band of the grid [Hz].
    n_grid : int, optional
        Points of the log grid.

    Returns
    -------
    frequency_Hz : float
        Peak frequency [Hz].
    receptance_m_N : float
        Peak |H_ss| [m/N].
    resonant : bool
        True for an interior maximum.
    """
    from thrustdyn.solvers.linear import receptance

    f = np.geomspace(band_Hz[0], band_Hz[1], n_grid)
    h = np.abs(receptance(mass, stiffness, damping, hz_to_rad_s(f))[:, shaft_index, shaft_index])
    j = int(np.argmax(h))
    if 0 < j < n_grid - 1:
        y0, y1, y2 = np.log(h[j - 1: j + 2])
        denom = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / denom if denom != 0 else 0.0
        step = np.log(f[1] / f[0])
        f_peak = float(f[j] * np.exp(shift * step))
        h_peak = float(np.abs(receptance(mass, stiffness, damping, hz_to_rad_s(f_peak))
                              [0, shaft_index, shaft_index]))
        return f_peak, max(h_peak, float(h[j])), True
    return float(f[j]), float(h[j]), False


@dataclass(frozen=True)
class ChainStiffnessSweep:
    """Shaft mode of the rig chain on a (pivot stiffness × support stiffness) grid.

    Attributes
    ----------
    support_stiffness_N_m : numpy.ndarray
        Support stiffness of bearing #2 [N/m], (n_support,).
    pivot_stiffness_N_m : numpy.ndarray
        Per-pad pivot stiffness [N/m], (n_pivot,); inf = rigid pivots.
    natural_frequency_Hz : numpy.ndarray
        Shaft mode frequency [Hz], (n_pivot, n_support).
    damping_ratio : numpy.ndarray
        Its damping ratio [-].
    undamped_frequency_Hz : numpy.ndarray
        Undamped shaft mode frequency [Hz].
    effective_stiffness_N_m : numpy.ndarray
        k_eff = m_s·ω_n² [N/m].
    overdamped : numpy.ndarray
        True where the shaft mode is overdamped.
    peak_frequency_Hz : numpy.ndarray
        Peak of the shaft's receptance |H_ss| [Hz].
    peak_receptance_m_N : numpy.ndarray
        Its value [m/N].
    resonant : numpy.ndarray
        False where |H_ss| has no interior peak.
    rigid_frequency_Hz : float
        One-mass model (rigid housings, loader, pivots) at the same load [Hz].
    rigid_damping_ratio : float
        Its damping ratio [-].
    rigid_stiffness_N_m : float
        Its stiffness on the shaft, K[0, 0] of the linearised one-mass chain [N/m].
    shaft_mass_kg : float
        Shaft mass m_s [kg].
    static_load_N : float
        Static load [N].
    parameters : dict
        The chain parameters used (RigChainParameters, SI).
    """

    support_stiffness_N_m: np.ndarray
    pivot_stiffness_N_m: np.ndarray
    """Per-pad pivot stiffness [N/m]; inf = rigid pivots."""
    natural_frequency_Hz: np.ndarray
    """(n_pivot, n_support)"""
    damping_ratio: np.ndarray
    undamped_frequency_Hz: np.ndarray
    effective_stiffness_N_m: np.ndarray
    overdamped: np.ndarray
    peak_frequency_Hz: np.ndarray
    """Peak of the shaft's receptance |H_ss| (the resonance a shaker on the shaft sees)."""
    peak_receptance_m_N: np.ndarray
    resonant: np.ndarray
    """False where |H_ss| has no interior peak (no resonance: the peak is the static value)."""
    rigid_frequency_Hz: float
    """One-mass model (rigid housings, loader, pivots) at the same load."""
    rigid_damping_ratio: float
    rigid_stiffness_N_m: float
    shaft_mass_kg: float
    static_load_N: float
    parameters: dict = field(default_factory=dict)

    def required_stiffness_N_m(self, frequency_Hz):
        """What the shaft must see to resonate at f [Hz]: m_s·(2πf)² [N/m]."""
        return resonance_stiffness_N_m(frequency_Hz, self.shaft_mass_kg)

    def to_dataset(self) -> xr.Dataset:
        dims = ("pivot_stiffness", "support_stiffness")
        return xr.Dataset(
            {
                "natural_frequency": (dims, self.natural_frequency_Hz, {"units": "Hz"}),
                "damping_ratio": (dims, self.damping_ratio, {"units": "1"}),
                "undamped_frequency": (dims, self.undamped_frequency_Hz, {"units": "Hz"}),
                "effective_stiffness": (dims, self.effective_stiffness_N_m, {"units": "N/m"}),
                "overdamped": (dims, self.overdamped.astype(bool), {"units": "1"}),
                "peak_frequency": (dims, self.peak_frequency_Hz, {"units": "Hz"}),
                "peak_receptance": (dims, self.peak_receptance_m_N, {"units": "m/N"}),
                "resonant": (dims, self.resonant.astype(bool), {"units": "1"}),
            },
            coords={
                "pivot_stiffness": ("pivot_stiffness", self.pivot_stiffness_N_m,
                                    {"units": "N/m", "long_name": "per-pad pivot stiffness"}),
                "support_stiffness": ("support_stiffness", self.support_stiffness_N_m,
                                      {"units": "N/m"}),
            },
            attrs={"rigid_frequency_Hz": self.rigid_frequency_Hz,
                   "rigid_damping_ratio": self.rigid_damping_ratio,
                   "rigid_stiffness_N_m": self.rigid_stiffness_N_m,
                   "shaft_mass_kg": self.shaft_mass_kg, "static_load_N": self.static_load_N,
                   "parameters": self.parameters},
        )


def chain_stiffness_sweep(
    laws: Mapping[str, AxialForceLaw],
    *,
    shaft_mass_kg: float,
    static_load_N: float = 0.0,
    support_stiffness_N_m=np.geomspace(1e7, 1e11, 17),
    pivot_stiffness_N_m=(math.inf, 1e9, 3e8, 1e8),
    parameters: RigChainParameters | None = None,
    n_pads: Mapping[str, int] | None = None,
) -> ChainStiffnessSweep:
    """Shaft mode of the rig chain over support and per-pad pivot stiffness (module docstring).

    laws: the two rig bearings by name (bearing #1 on the loader first). The other chain values
    (housing masses, loader stiffness, support damping) come from ``parameters`` (None: the
    rig preset, thrustdyn.case.rig_chain_parameters()).

    Parameters
    ----------
    laws : Mapping[str, AxialForceLaw]
        The two bearings' force laws by name.
    shaft_mass_kg : float
        Shaft mass m_s [kg].
    static_load_N : float, optional
        Static load [N].
    support_stiffness_N_m : array_like, optional
        Support stiffness values of bearing #2 [N/m] (> 0).
    pivot_stiffness_N_m : array_like, optional
        Per-pad pivot stiffness values [N/m] (> 0; inf rigid).
    parameters : RigChainParameters, optional
        The other chain values.
    n_pads : Mapping[str, int], optional
        Pads per side by bearing name (default PADS_PER_BEARING).

    Returns
    -------
    ChainStiffnessSweep

    Raises
    ------
    InputError
        Unless two laws are given and every stiffness is > 0.
    """
    parameters = rig_chain_parameters() if parameters is None else parameters
    names = list(laws)
    if len(names) != 2:
        raise InputError("laws", names, "the rig chain needs two bearings (#1 loader side first)")
    ks = np.atleast_1d(np.asarray(support_stiffness_N_m, dtype=float))
    kp = np.atleast_1d(np.asarray(pivot_stiffness_N_m, dtype=float))
    if np.any(ks <= 0) or np.any(kp <= 0):
        raise InputError("support/pivot stiffness", (ks.min(), kp.min()), "must be > 0")
    pads = {**PADS_PER_BEARING, **(dict(n_pads) if n_pads else {})}
    shape = (kp.size, ks.size)
    fn, zeta, fu, keff, fpk, hpk = (np.empty(shape) for _ in range(6))
    over = np.zeros(shape, dtype=bool)
    resonant = np.zeros(shape, dtype=bool)
    for i, k_pivot in enumerate(kp):
        pivoted = {name: with_linear_pivots(law, k_pivot, pads.get(name))
                   for name, law in laws.items()}
        for j, k_support in enumerate(ks):
            spec = ChainSpec(
                preset="decamillo-rig",
                housing_1_mass_kg=parameters.housing_1_mass_kg,
                loader_stiffness_N_m=parameters.loader_stiffness_N_m,
                housing_2_mass_kg=parameters.housing_2_mass_kg,
                support_stiffness_N_m=float(k_support),
                support_damping_N_s_m=parameters.support_damping_N_s_m,
            )
            chain = build_chain(spec, pivoted, shaft_mass_kg=shaft_mass_kg,
                                static_load_N=static_load_N, bearing_names=names)
            modes = linear_modes_at(chain, chain.equilibrium_state)
            m = shaft_mode_index(modes, chain.mass_matrix)
            fn[i, j] = modes.natural_frequency_Hz[m]
            zeta[i, j] = modes.damping_ratio[m]
            over[i, j] = modes.overdamped[m]
            fu[i, j] = modes.undamped_frequency_Hz[
                shaft_mode_index_undamped(modes, chain.mass_matrix)]
            keff[i, j] = shaft_mass_kg * hz_to_rad_s(fn[i, j]) ** 2
            fpk[i, j], hpk[i, j], resonant[i, j] = shaft_receptance_peak(*chain.linear_matrices())
    rigid = one_mass_chain(dict(laws), shaft_mass_kg=shaft_mass_kg, static_load_N=static_load_N)
    rigid_modes = linear_modes_at(rigid, rigid.equilibrium_state)
    return ChainStiffnessSweep(
        support_stiffness_N_m=ks, pivot_stiffness_N_m=kp, natural_frequency_Hz=fn,
        damping_ratio=zeta, undamped_frequency_Hz=fu, effective_stiffness_N_m=keff,
        overdamped=over, peak_frequency_Hz=fpk, peak_receptance_m_N=hpk,
        resonant=resonant,
        rigid_frequency_Hz=float(rigid_modes.natural_frequency_Hz[0]),
        rigid_damping_ratio=float(rigid_modes.damping_ratio[0]),
        rigid_stiffness_N_m=float(rigid.linear_matrices()[1][0, 0]),
        shaft_mass_kg=float(shaft_mass_kg), static_load_N=float(static_load_N),
        parameters=parameters.model_dump(),
    )


def shaft_mode_index_undamped(modes, mass_matrix: np.ndarray, shaft_index: int = 0) -> int:
    """Undamped mode with the largest kinetic-energy share in the shaft.

    Share m_s·φ_s² / (φᵀMφ) of each undamped shape φ.

    Parameters
    ----------
    modes : LinearModes
        Modes of the chain (undamped_shapes).
    mass_matrix : numpy.ndarray
        M [kg].
    shaft_index : int, optional
        DOF of the shaft.

    Returns
    -------
    int
        Index of the undamped shaft mode.
    """
    phi = modes.undamped_shapes
    total = np.einsum("im,ij,jm->m", phi, mass_matrix, phi)
    return int(np.argmax(mass_matrix[shaft_index, shaft_index] * phi[shaft_index] ** 2 / total))


# -- from a case file ---------------------------------------------------------------------------
def case_chain_spec(case, rig_chain: bool = False) -> ChainSpec | None:
    """The case's [chain] table; with rig_chain and no table, the rig preset (defaults C1–C6).

    Parameters
    ----------
    case : Case
        The case.
    rig_chain : bool, optional
        Without a [chain] table, use the rig preset.

    Returns
    -------
    ChainSpec or None
        None: no table and no preset (the one-mass model).
    """
    spec = parse_chain_spec(case.chain)
    if spec is None and rig_chain:
        spec = ChainSpec(preset="decamillo-rig")
    return spec


def case_chain(case, laws: Mapping[str, AxialForceLaw], spec: ChainSpec | None = None,
               static_load_N: float | None = None, excitation: bool = True):
    """The AxialChain of a case: its [chain] (or ``spec``), else the one-mass model as a chain.

    Parameters
    ----------
    case : Case
        The case (rotor mass, load mode, bearings' order, excitation).
    laws : Mapping[str, AxialForceLaw]
        Bearing name -> force law.
    spec : ChainSpec, optional
        The chain table (None: the one-mass model).
    static_load_N : float, optional
        Static load [N] (None: the case's).
    excitation : bool, optional
        Apply the case's excitation amplitude [N] (else 0).

    Returns
    -------
    AxialChain
    """
    load = kn_to_n(case.operating.static_load_kN) if static_load_N is None else static_load_N
    amplitude = case.excitation.amplitude_N if excitation else 0.0
    names = [b.name for b in case.bearings]
    ordered = {name: laws[name] for name in names}
    if spec is None:
        return one_mass_chain(ordered, shaft_mass_kg=case.rotor.mass_kg, static_load_N=load,
                              load_mode=case.rotor.static_load_mode, excitation_N=amplitude)
    return build_chain(spec, ordered, shaft_mass_kg=case.rotor.mass_kg, static_load_N=load,
                       load_mode=case.rotor.static_load_mode, excitation_N=amplitude,
                       bearing_names=names)
