"""The DeCamillo rig rotor as a lateral FE model, built from the parameter set
``thrustdyn.parameter_sets.rig_rotor`` (paper Table 2, assumptions A1-A6 documented there).

122 mm shaft over 1700 mm, two collar disks (292/122 mm annulus, width closing the 213 kg mass
balance), two isotropic journal supports of the calibrated stiffness, optional collar tilting
springs of the thrust bearings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.models.lateral import (
    BearingSupport, Disk, Material, Rotor, ShaftElement, TiltSpring, mesh_nodes,
)
from thrustdyn.parameter_sets.rig_rotor import RIG_ROTOR
from thrustdyn.units import gpa_to_pa, mm_to_m


@dataclass(frozen=True)
class RigNodes:
    """Node indices of the rig's journals and collars in a rotor built by :func:`build_rig_rotor`.

    Parameters
    ----------
    journals : tuple of int
        Journal bearing nodes (drive end first).
    collars : tuple of int
        Collar nodes of thrust bearings #1 and #2.
    """

    journals: tuple[int, int]
    collars: tuple[int, int]


def rig_material() -> Material:
    """The shaft material (A1): E, G = E/(2(1+ν)), ρ of the parameter set.

    Returns
    -------
    Material
        In SI (Pa, kg/m³).
    """
    young_Pa = gpa_to_pa(RIG_ROTOR["young_modulus_GPa"])
    return Material(young_Pa=young_Pa, shear_Pa=young_Pa / (2.0 * (1.0 + RIG_ROTOR["poisson_ratio"])),
                    density_kg_m3=RIG_ROTOR["density_kg_m3"])


def journal_positions_m() -> tuple[float, float]:
    """Axial positions of the journal centres [m] (A3: the inset from each shaft end)."""
    length, inset = mm_to_m(RIG_ROTOR["shaft_length_mm"]), mm_to_m(RIG_ROTOR["journal_inset_mm"])
    return (inset, length - inset)


def collar_positions_m(collar_inset_mm: float | None = None) -> tuple[float, float]:
    """Axial positions of the collar centres [m].

    Parameters
    ----------
    collar_inset_mm : float, optional
        Collar centres from each shaft end [mm] (None: A4, the parameter set's value).

    Returns
    -------
    tuple of float
        (inset, L − inset) [m].
    """
    inset_mm = RIG_ROTOR["collar_inset_mm"] if collar_inset_mm is None else collar_inset_mm
    length, inset = mm_to_m(RIG_ROTOR["shaft_length_mm"]), mm_to_m(inset_mm)
    if not 0 < inset < 0.5 * length:
        raise InputError("collar_inset_mm", inset_mm,
                         f"must be in (0, {0.5 * RIG_ROTOR['shaft_length_mm']:g}) mm")
    return (inset, length - inset)


def collar_width_m() -> float:
    """Collar width closing the mass balance (A5).

    Returns
    -------
    float
        w = (M − m_shaft) / (2 ρ π (D² − d²)/4) [m], with m_shaft = ρ π d²/4 · L.
    """
    rho = RIG_ROTOR["density_kg_m3"]
    d, D = mm_to_m(RIG_ROTOR["shaft_diameter_mm"]), mm_to_m(RIG_ROTOR["collar_diameter_mm"])
    shaft = rho * np.pi / 4 * d**2 * mm_to_m(RIG_ROTOR["shaft_length_mm"])
    annulus = rho * np.pi / 4 * (D**2 - d**2)
    return (RIG_ROTOR["rotor_mass_kg"] - shaft) / (2 * annulus)


def rig_nodes_for(node_positions_m, collar_inset_mm: float | None = None) -> RigNodes:
    """Indices of the journal and collar nodes among node positions.

    Parameters
    ----------
    node_positions_m : array_like
        Node positions along the shaft [m].
    collar_inset_mm : float, optional
        Collar centres from each shaft end [mm] (None: A4).

    Returns
    -------
    RigNodes
        The nearest node to each journal and collar centre.
    """
    z = np.asarray(node_positions_m)
    at = lambda p: int(np.argmin(np.abs(z - p)))  # noqa: E731
    return RigNodes(journals=tuple(at(p) for p in journal_positions_m()),
                    collars=tuple(at(p) for p in collar_positions_m(collar_inset_mm)))


def build_rig_rotor(
    journal_stiffness_N_m: float | None = None,
    tilting_stiffness_Nm_rad: tuple[float, float] = (0.0, 0.0),
    journal_damping_Ns_m: float = 0.0,
    max_element_m: float = 0.1,
    collar_inset_mm: float | None = None,
) -> Rotor:
    """The rig rotor: 122 mm shaft, two collar disks, two isotropic journal supports.

    Parameters
    ----------
    journal_stiffness_N_m : float, optional
        Stiffness of each journal support [N/m] (None: the calibrated value A6).
    tilting_stiffness_Nm_rad : tuple of float
        Collar tilting stiffness of thrust bearings #1 and #2 [N·m/rad] (0 = not installed /
        neglected), added as rotational springs at the collar nodes.
    journal_damping_Ns_m : float
        Damping of each journal support [N·s/m].
    max_element_m : float
        Longest shaft element [m].
    collar_inset_mm : float, optional
        Collar centres from each shaft end [mm] (None: A4, 300 mm).

    Returns
    -------
    Rotor

    Raises
    ------
    InputError
        Journal stiffness not > 0, or tilting stiffness not two finite values >= 0.
    """
    k = (RIG_ROTOR["calibrated_journal_stiffness_N_m"] if journal_stiffness_N_m is None
         else journal_stiffness_N_m)
    if not k > 0:
        raise InputError("journal_stiffness_N_m", k, "must be > 0")
    if len(tilting_stiffness_Nm_rad) != 2 or any(
        not (np.isfinite(t) and t >= 0) for t in tilting_stiffness_Nm_rad
    ):
        raise InputError("tilting_stiffness_Nm_rad", tilting_stiffness_Nm_rad,
                         "two finite values >= 0 (bearing #1, bearing #2)")
    length = mm_to_m(RIG_ROTOR["shaft_length_mm"])
    d, D = mm_to_m(RIG_ROTOR["shaft_diameter_mm"]), mm_to_m(RIG_ROTOR["collar_diameter_mm"])
    material = rig_material()
    collars = collar_positions_m(collar_inset_mm)
    z = mesh_nodes((0.0, *journal_positions_m(), *collars, length), max_element_m)
    elements = tuple(ShaftElement.build(length_m=float(L), outer_diameter_m=d) for L in np.diff(z))
    nodes = rig_nodes_for(z, collar_inset_mm)
    w = collar_width_m()
    disks = tuple(
        Disk.from_geometry(n, D, d, w, material.density_kg_m3, name=f"collar {i + 1}")
        for i, n in enumerate(nodes.collars)
    )
    bearings = tuple(
        BearingSupport.isotropic(n, k, journal_damping_Ns_m, name=f"journal {i + 1}")
        for i, n in enumerate(nodes.journals)
    )
    springs = tuple(
        TiltSpring.build(node=n, stiffness_Nm_rad=float(t), name=f"thrust bearing #{i + 1}")
        for i, (n, t) in enumerate(zip(nodes.collars, tilting_stiffness_Nm_rad)) if t > 0
    )
    return Rotor.build(elements=elements, material=material, disks=disks,
                       bearings=bearings, tilt_springs=springs, name="decamillo-rig rotor")


def case_journal_stiffness_N_m(rotor_spec) -> float:
    """Journal support stiffness of a case's [rotor] table (A6).

    Parameters
    ----------
    rotor_spec : RotorSpec
        The case's [rotor] table: ``journal_calibration`` picks the calibrated value of one
        reading of Table 6, ``journal_stiffness_factor`` multiplies it.

    Returns
    -------
    float
        k [N/m].
    """
    base = (RIG_ROTOR["calibrated_journal_stiffness_N_m"]
            if rotor_spec.journal_calibration == "whirl-pair"
            else RIG_ROTOR["calibrated_journal_stiffness_two_modes_N_m"])
    return float(base) * float(rotor_spec.journal_stiffness_factor)


def case_rig_rotor(case, tilting_stiffness_Nm_rad: tuple[float, float] = (0.0, 0.0),
                   max_element_m: float = 0.1) -> Rotor:
    """The rig rotor with the rotor assumptions of a case's [rotor] table.

    Parameters
    ----------
    case : Case
        The case (its [rotor] journal_calibration, journal_stiffness_factor,
        collar_inset_mm).
    tilting_stiffness_Nm_rad : tuple of float
        Collar tilting stiffness of thrust bearings #1 and #2 [N·m/rad].
    max_element_m : float
        Longest shaft element [m].

    Returns
    -------
    Rotor
        :func:`build_rig_rotor` with those inputs.
    """
    return build_rig_rotor(case_journal_stiffness_N_m(case.rotor), tilting_stiffness_Nm_rad,
                           max_element_m=max_element_m,
                           collar_inset_mm=case.rotor.collar_inset_mm)
