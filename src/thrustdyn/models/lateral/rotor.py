"""Finite-element rotor: shaft elements, rigid disks, linear bearing supports, tilting springs.

A :class:`Rotor` assembles the global matrices of M q̈ + (C + Ω G) q̇ + K q = f over the node
DOFs (u, v, θx, θy) of :mod:`thrustdyn.models.lateral.beam`, as elements of the one assembly
(models/assembly.py, ``Rotor.assembly_elements``); the coupled rotor (models/coupled) is the
same element list with the axial DOFs added. Sizes are small (a few hundred DOFs),
so the matrices are dense numpy arrays, built once per rotor and cached.
"""

from __future__ import annotations

from functools import cached_property
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from thrustdyn.errors import InputError, input_error_from_validation
from thrustdyn.models.assembly import (
    Assembly, axial_bar, journal_support, rigid_disk, tilt_spring, timoshenko_beam,
)
from thrustdyn.models.lateral.beam import (
    DOF_NAMES, DOFS_PER_NODE, element_matrices, section_properties,
)

AXIAL_DOF_NAMES = DOF_NAMES + ("w",)
"""The five DOFs of a node of the coupled rotor: the lateral four and the axial w."""


def node_dof_name(node: int, dof: str) -> str:
    """Name of a rotor node's DOF in the assembly, e.g. ``"theta_x[3]"``.

    Parameters
    ----------
    node : int
        Node index.
    dof : str
        'u', 'v', 'theta_x', 'theta_y' or 'w'.

    Returns
    -------
    str
    """
    return f"{dof}[{int(node)}]"


class _Frozen(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @classmethod
    def build(cls, **data: Any):
        """Construct, turning pydantic validation errors into InputError(field, value, reason)."""
        try:
            return cls(**data)
        except ValidationError as error:
            raise input_error_from_validation(error, cls.__name__) from None


class Material(_Frozen):
    """Isotropic shaft material (SI). Default: steel.

    Parameters
    ----------
    young_Pa : float
        Young's modulus E [Pa].
    shear_Pa : float
        Shear modulus G [Pa].
    density_kg_m3 : float
        ρ [kg/m³].
    """

    young_Pa: float = Field(211e9, gt=0)
    shear_Pa: float = Field(81.2e9, gt=0)
    density_kg_m3: float = Field(7810.0, gt=0)

    @property
    def poisson_ratio(self) -> float:
        """ν = E/(2G) − 1 [-]."""
        return self.young_Pa / (2.0 * self.shear_Pa) - 1.0


class ShaftElement(_Frozen):
    """One beam element; mass and stiffness diameters may differ (paper Fig. 7).

    Parameters
    ----------
    length_m : float
        Element length [m].
    outer_diameter_m, inner_diameter_m : float
        Mass diameters [m].
    stiffness_outer_diameter_m, stiffness_inner_diameter_m : float, optional
        Stiffness diameters [m]; default the mass ones.
    """

    length_m: float = Field(gt=0)
    outer_diameter_m: float = Field(gt=0, description="mass outer diameter [m]")
    inner_diameter_m: float = Field(0.0, ge=0)
    stiffness_outer_diameter_m: float | None = Field(None, gt=0, description="default: mass one")
    stiffness_inner_diameter_m: float | None = Field(None, ge=0)

    @model_validator(mode="after")
    def _bore_inside(self):
        if self.inner_diameter_m >= self.outer_diameter_m:
            raise ValueError("inner_diameter_m must be smaller than outer_diameter_m")
        if self.stiff_inner >= self.stiff_outer:
            raise ValueError("stiffness inner diameter must be smaller than the outer one")
        return self

    @property
    def stiff_outer(self) -> float:
        """Stiffness outer diameter [m]."""
        return self.stiffness_outer_diameter_m or self.outer_diameter_m

    @property
    def stiff_inner(self) -> float:
        """Stiffness inner diameter [m]."""
        s = self.stiffness_inner_diameter_m
        return self.inner_diameter_m if s is None else s

    def mass_kg(self, material: Material) -> float:
        """Element mass ρπ(d_o² − d_i²)L/4 (mass diameters).

        Parameters
        ----------
        material : Material

        Returns
        -------
        float
            [kg].
        """
        return material.density_kg_m3 * np.pi / 4 * (
            self.outer_diameter_m**2 - self.inner_diameter_m**2
        ) * self.length_m


class Disk(_Frozen):
    """Rigid disk at a node.

    Parameters
    ----------
    node : int
        Node index.
    mass_kg : float
        Mass [kg].
    polar_inertia_kg_m2, diametral_inertia_kg_m2 : float
        I_p and I_d [kg·m²].
    name : str
        Label.
    """

    node: int = Field(ge=0)
    mass_kg: float = Field(gt=0)
    polar_inertia_kg_m2: float = Field(ge=0)
    diametral_inertia_kg_m2: float = Field(ge=0)
    name: str = ""

    @classmethod
    def from_geometry(
        cls,
        node: int,
        outer_diameter_m: float,
        inner_diameter_m: float,
        width_m: float,
        density_kg_m3: float,
        name: str = "",
    ) -> "Disk":
        """Annular disk: m = ρπ(Do² − Di²)w/4, I_p = m(Do² + Di²)/8, I_d = I_p/2 + m w²/12.

        Parameters
        ----------
        node : int
            Node index.
        outer_diameter_m, inner_diameter_m : float
            Do > Di >= 0 [m].
        width_m : float
            Axial width w [m].
        density_kg_m3 : float
            ρ [kg/m³].
        name : str
            Label.

        Returns
        -------
        Disk

        Raises
        ------
        InputError
            On a non-positive dimension or density.
        """
        for field, value in (("outer_diameter_m", outer_diameter_m), ("width_m", width_m),
                             ("density_kg_m3", density_kg_m3)):
            if not value > 0:
                raise InputError(f"Disk.{field}", value, "must be > 0")
        if not 0 <= inner_diameter_m < outer_diameter_m:
            raise InputError("Disk.inner_diameter_m", inner_diameter_m,
                             f"must be in [0, outer_diameter_m = {outer_diameter_m})")
        m = density_kg_m3 * np.pi * (outer_diameter_m**2 - inner_diameter_m**2) * width_m / 4
        ip = m * (outer_diameter_m**2 + inner_diameter_m**2) / 8
        return cls.build(node=node, mass_kg=m, polar_inertia_kg_m2=ip,
                         diametral_inertia_kg_m2=ip / 2 + m * width_m**2 / 12, name=name)


class BearingSupport(_Frozen):
    """Linear support to ground at a node: F = −K·(u, v) − C·(u̇, v̇), cross terms allowed.

    Parameters
    ----------
    node : int
        Node index.
    kxx_N_m, kyy_N_m, kxy_N_m, kyx_N_m : float
        Stiffness coefficients [N/m].
    cxx_Ns_m, cyy_Ns_m, cxy_Ns_m, cyx_Ns_m : float
        Damping coefficients [N·s/m].
    name : str
        Label.
    """

    node: int = Field(ge=0)
    kxx_N_m: float = Field(ge=0)
    kyy_N_m: float = Field(ge=0)
    kxy_N_m: float = 0.0
    kyx_N_m: float = 0.0
    cxx_Ns_m: float = Field(0.0, ge=0)
    cyy_Ns_m: float = Field(0.0, ge=0)
    cxy_Ns_m: float = 0.0
    cyx_Ns_m: float = 0.0
    name: str = ""

    @classmethod
    def isotropic(cls, node: int, stiffness_N_m: float, damping_Ns_m: float = 0.0, name=""):
        """Isotropic support, K = k·I and C = c·I.

        Parameters
        ----------
        node : int
            Node index.
        stiffness_N_m : float
            k [N/m], > 0.
        damping_Ns_m : float
            c [N·s/m].
        name : str
            Label.

        Returns
        -------
        BearingSupport
        """
        if not stiffness_N_m > 0:
            raise InputError("BearingSupport.stiffness_N_m", stiffness_N_m, "must be > 0")
        return cls.build(node=node, kxx_N_m=stiffness_N_m, kyy_N_m=stiffness_N_m,
                         cxx_Ns_m=damping_Ns_m, cyy_Ns_m=damping_Ns_m, name=name)


class TiltSpring(_Frozen):
    """Rotational spring to ground at a node, the same about x and y (collar tilting).

    Parameters
    ----------
    node : int
        Node index.
    stiffness_Nm_rad : float
        [N·m/rad], > 0.
    name : str
        Label.
    """

    node: int = Field(ge=0)
    stiffness_Nm_rad: float = Field(gt=0)
    name: str = ""


class Rotor(_Frozen):
    """Shaft elements in a row (node i to i+1), with disks, supports and tilting springs.

    Global M q̈ + (C + ΩG) q̇ + K q = f over the node DOFs (u, v, θx, θy).

    Parameters
    ----------
    elements : tuple of ShaftElement
        At least one.
    material : Material
        Shaft material.
    disks, bearings, tilt_springs : tuple
        Rigid disks, linear supports and tilting springs, at nodes of the rotor.
    shear_deformation, rotary_inertia : bool
        Timoshenko shear and rotary inertia of the elements.
    name : str
        Label.
    """

    elements: tuple[ShaftElement, ...] = Field(min_length=1)
    material: Material = Material()
    disks: tuple[Disk, ...] = ()
    bearings: tuple[BearingSupport, ...] = ()
    tilt_springs: tuple[TiltSpring, ...] = ()
    shear_deformation: bool = True
    rotary_inertia: bool = True
    name: str = ""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False,
                              ignored_types=(cached_property,))

    @model_validator(mode="after")
    def _nodes_inside(self):
        n_nodes = len(self.elements) + 1
        for group in ("disks", "bearings", "tilt_springs"):
            for i, item in enumerate(getattr(self, group)):
                if item.node >= n_nodes:
                    raise ValueError(
                        f"{group}[{i}].node = {item.node} outside the rotor "
                        f"(nodes 0..{n_nodes - 1})"
                    )
        return self

    @classmethod
    def build(cls, **data: Any) -> "Rotor":
        """Construct, turning validation errors into InputError naming the field (or the item whose
        node lies outside the rotor).

        Parameters
        ----------
        **data
            The fields of :class:`Rotor`.

        Returns
        -------
        Rotor

        Raises
        ------
        InputError
        """
        try:
            return cls(**data)
        except ValidationError as error:
            first = error.errors()[0]
            msg = first["msg"]
            if not first["loc"] and "outside the rotor" in msg:  # node index check: name the item
                loc = msg.split(" = ")[0].replace("Value error, ", "")
                raise InputError(f"Rotor.{loc}", int(msg.split(" = ")[1].split()[0]), msg) from None
            raise input_error_from_validation(error, "Rotor") from None

    def with_tilt_springs(self, springs) -> "Rotor":
        """Copy with these tilting springs replacing the existing ones.

        Parameters
        ----------
        springs : iterable of TiltSpring

        Returns
        -------
        Rotor
        """
        return Rotor.build(**{**self._fields(), "tilt_springs": tuple(springs)})

    def with_bearings(self, bearings) -> "Rotor":
        """Copy with these bearing supports replacing the existing ones.

        Parameters
        ----------
        bearings : iterable of BearingSupport

        Returns
        -------
        Rotor
        """
        return Rotor.build(**{**self._fields(), "bearings": tuple(bearings)})

    def _fields(self) -> dict:
        return {name: getattr(self, name) for name in type(self).model_fields}

    # --- geometry ---------------------------------------------------------------------------
    @property
    def n_nodes(self) -> int:
        """Number of nodes, n_elements + 1."""
        return len(self.elements) + 1

    @property
    def n_dof(self) -> int:
        """Number of DOFs, 4 per node."""
        return DOFS_PER_NODE * self.n_nodes

    @cached_property
    def node_positions_m(self) -> np.ndarray:
        """Axial position z of each node [m], first node at 0."""
        return np.concatenate([[0.0], np.cumsum([e.length_m for e in self.elements])])

    @property
    def length_m(self) -> float:
        """Rotor length [m]."""
        return float(self.node_positions_m[-1])

    @cached_property
    def mass_kg(self) -> float:
        """Total mass: shaft (mass diameters) plus disks [kg]."""
        return float(sum(e.mass_kg(self.material) for e in self.elements)
                     + sum(d.mass_kg for d in self.disks))

    # --- matrices ---------------------------------------------------------------------------
    def assembly_elements(self, *, axial: bool = False) -> tuple:
        """The rotor as elements of the one assembly (models/assembly.py), on the DOFs named
        by :func:`node_dof_name`: Timoshenko shaft elements, rigid disks, journal supports and
        tilting springs (in this order).

        Parameters
        ----------
        axial : bool
            Also the axial DOF w of every node: two-node bar elements (consistent mass from
            the mass diameters, EA from the stiffness diameters) and the disks' mass on w
            (the coupled rotor, models/coupled/rotor.py).

        Returns
        -------
        tuple of LinearElement
        """
        mat = self.material
        names = AXIAL_DOF_NAMES if axial else DOF_NAMES
        elements = []
        for i, e in enumerate(self.elements):
            me, ke, ge = element_matrices(
                e.length_m, e.outer_diameter_m, e.inner_diameter_m, e.stiff_outer, e.stiff_inner,
                mat.young_Pa, mat.shear_Pa, mat.density_kg_m3, mat.poisson_ratio,
                self.shear_deformation, self.rotary_inertia,
            )
            dofs = [node_dof_name(n, d) for n in (i, i + 1) for d in DOF_NAMES]
            elements.append(timoshenko_beam(dofs, me, ke, ge, name=f"shaft element {i}"))
        if axial:
            for i, e in enumerate(self.elements):
                a_m = section_properties(e.outer_diameter_m, e.inner_diameter_m)[0]
                a_k = section_properties(e.stiff_outer, e.stiff_inner)[0]
                elements.append(axial_bar(node_dof_name(i, "w"), node_dof_name(i + 1, "w"),
                                          e.length_m, a_m, a_k, mat.young_Pa, mat.density_kg_m3,
                                          name=f"axial bar {i}"))
        for d in self.disks:
            elements.append(rigid_disk([node_dof_name(d.node, n) for n in names], d.mass_kg,
                                       d.diametral_inertia_kg_m2, d.polar_inertia_kg_m2, d.name))
        for b in self.bearings:
            elements.append(journal_support(
                [node_dof_name(b.node, "u"), node_dof_name(b.node, "v")],
                [[b.kxx_N_m, b.kxy_N_m], [b.kyx_N_m, b.kyy_N_m]],
                [[b.cxx_Ns_m, b.cxy_Ns_m], [b.cyx_Ns_m, b.cyy_Ns_m]]))
        for t in self.tilt_springs:
            elements.append(tilt_spring([node_dof_name(t.node, "theta_x"),
                                         node_dof_name(t.node, "theta_y")], t.stiffness_Nm_rad))
        return tuple(elements)

    @cached_property
    def _matrices(self):
        """(M, K, C, G) of the assembly of :meth:`assembly_elements` (4 DOFs per node)."""
        dofs = [node_dof_name(i, d) for i in range(self.n_nodes) for d in DOF_NAMES]
        return Assembly(dofs, self.assembly_elements()).matrices

    @property
    def mass_matrix(self) -> np.ndarray:
        """Global mass matrix M (shaft and disks) [kg, kg·m²]."""
        return self._matrices[0]

    @property
    def gyroscopic_matrix(self) -> np.ndarray:
        """G per unit spin speed [kg·m²]: the term is Ω·G·q̇ (skew-symmetric)."""
        return self._matrices[3]

    @property
    def stiffness_matrix(self) -> np.ndarray:
        """Shaft + bearing supports + tilting springs [N/m, N·m/rad]."""
        return self._matrices[1]

    @property
    def damping_matrix(self) -> np.ndarray:
        """Bearing support damping [N·s/m]."""
        return self._matrices[2]

    def node_at(self, z_m: float) -> int:
        """Index of the node nearest to an axial position.

        Parameters
        ----------
        z_m : float
            Axial position z [m].

        Returns
        -------
        int
        """
        return int(np.argmin(np.abs(self.node_positions_m - z_m)))


def uniform_shaft_elements(length_m: float, diameter_m: float, n_elements: int,
                           inner_diameter_m: float = 0.0) -> tuple[ShaftElement, ...]:
    """n equal elements of a uniform shaft.

    Parameters
    ----------
    length_m : float
        Shaft length [m].
    diameter_m : float
        Outer diameter [m].
    n_elements : int
        Number of elements (>= 1).
    inner_diameter_m : float
        Bore [m].

    Returns
    -------
    tuple of ShaftElement
    """
    if not (isinstance(n_elements, (int, np.integer)) and n_elements >= 1):
        raise InputError("n_elements", n_elements, "must be an integer >= 1")
    if not length_m > 0:
        raise InputError("length_m", length_m, "must be > 0")
    e = ShaftElement.build(length_m=length_m / n_elements, outer_diameter_m=diameter_m,
                           inner_diameter_m=inner_diameter_m)
    return (e,) * int(n_elements)


def mesh_nodes(stations_m, max_element_m: float) -> np.ndarray:
    """Node positions including every station, no element longer than max_element_m.

    Parameters
    ----------
    stations_m : array_like
        Positions that must be nodes [m] (>= 2 distinct, >= 0).
    max_element_m : float
        Longest element [m].

    Returns
    -------
    numpy.ndarray
        Ascending node positions [m].
    """
    stations = np.unique(np.asarray(stations_m, dtype=float))
    if not max_element_m > 0:
        raise InputError("max_element_m", max_element_m, "must be > 0")
    if stations.size < 2 or stations[0] < 0:
        raise InputError("stations_m", list(stations_m), "need >= 2 distinct positions >= 0")
    nodes = [stations[:1]]
    for a, b in zip(stations[:-1], stations[1:]):
        n = int(np.ceil((b - a) / max_element_m - 1e-9))
        nodes.append(np.linspace(a, b, n + 1)[1:])
    return np.concatenate(nodes)
