"""Build a CoupledRotor from a lateral rotor, collar laws and (optionally) an axial chain.

The axial chain (models/axial/chain.py, e.g. from a case's [chain] table through
thrustdyn.case.build_chain) is reused as it is: its masses other than the shaft become housing DOFs,
its SpringLink and LoaderLink elements act on them unchanged, and each FilmLink (bearing name,
pads node, orientation) becomes a collar on its 3-DOF law at the rotor node given for that
bearing. The collar reference position is the collar law's zero-force position (equal to the
chain's x_ref for an aligned collar, its zero-load position).
"""

from __future__ import annotations

from dataclasses import dataclass

from thrustdyn.errors import InputError
from thrustdyn.models.axial.chain import GROUND, FilmLink, LoaderLink, SpringLink
from thrustdyn.models.coupled.rotor import CollarAttachment, CoupledRotor

SHAFT = "shaft"


@dataclass(frozen=True)
class CollarSpec:
    """Where a bearing's collar sits on the rotor: node, face radii [m] (inner, outer).

    Attributes
    ----------
    node : int
        Rotor node of the collar.
    face_radii_m : tuple of float
        Inner and outer radius of the collar face [m].
    """

    node: int
    face_radii_m: tuple[float, float]


def coupled_rotor(rotor, collars: dict, laws: dict, *, orientations: dict | None = None,
                  speed_rpm: float = 0.0, axial_shaft: str = "bar", thrust_N: dict | None = None,
                  masses=(), links=(), pads: dict | None = None) -> CoupledRotor:
    """A CoupledRotor with collars {bearing name: CollarSpec} on laws {name: CollarLaw}.

    orientations: {name: ±1} (default +1 for the first bearing, −1 for the others: the one-mass
    model's loader-mode default); pads: {name: housing node} (default ground).

    Parameters
    ----------
    rotor : Rotor
        Lateral FE rotor with journals and disks.
    collars : dict
        Bearing name -> CollarSpec.
    laws : dict
        Bearing name -> CollarLaw (the same names as collars).
    orientations : dict, optional
        Bearing name -> orientation s = ±1.
    speed_rpm : float, optional
        Spin speed Ω of the gyroscopic term [rpm].
    axial_shaft : {"bar", "rigid"}, optional
        Axial bar elements, or one rigid axial DOF.
    thrust_N : dict, optional
        Node -> constant axial thrust [N].
    masses, links : sequence, optional
        The axial chain's housings (Mass) and SpringLink / LoaderLink elements.
    pads : dict, optional
        Bearing name -> housing node of its pads.

    Returns
    -------
    CoupledRotor

    Raises
    ------
    InputError
        Unless laws has one entry per collar.
    """
    names = list(collars)
    if set(names) != set(laws):
        raise InputError("laws", sorted(laws), f"need one law per collar {sorted(names)}")
    orientations = orientations or {}
    pads = pads or {}
    attachments = []
    for i, name in enumerate(names):
        default = 1 if (i == 0 and len(names) > 1) else -1
        spec = collars[name]
        attachments.append(CollarAttachment(
            name=name, node=spec.node, law=laws[name],
            orientation=int(orientations.get(name, default)), pads=pads.get(name, GROUND),
            face_radii_m=tuple(spec.face_radii_m)))
    return CoupledRotor(rotor=rotor, collars=tuple(attachments), masses=tuple(masses),
                        links=tuple(links), speed_rpm=speed_rpm, axial_shaft=axial_shaft,
                        thrust_N=dict(thrust_N or {}))


def from_chain(rotor, chain, laws: dict, collars: dict, *, speed_rpm: float = 0.0,
               axial_shaft: str = "bar") -> CoupledRotor:
    """The coupled rotor of an AxialChain: its housings, springs and loaders, its film links as
    collars (laws: {film link name: CollarLaw}, collars: {film link name: CollarSpec}).

    The chain's thrust on the shaft (shaft load mode) goes to the first collar's node; any other
    link touching the shaft node is refused (the FE rotor replaces it).

    Parameters
    ----------
    rotor : Rotor
        Lateral FE rotor (replaces the chain's shaft mass).
    chain : AxialChain
        The axial chain (masses, links, thrust).
    laws : dict
        Film link name -> CollarLaw.
    collars : dict
        Film link name -> CollarSpec.
    speed_rpm : float, optional
        Spin speed Ω of the gyroscopic term [rpm].
    axial_shaft : {"bar", "rigid"}, optional
        Axial bar elements, or one rigid axial DOF.

    Returns
    -------
    CoupledRotor

    Raises
    ------
    InputError
        For a collar not on the shaft, a film link without law or position, a spring or
        loader on the shaft, or a cubic spring.
    """
    masses = tuple(m for m in chain.masses if m.name != SHAFT)
    links, attachments = [], []
    for link in chain.links:
        if isinstance(link, FilmLink):
            if link.collar != SHAFT:
                raise InputError(f"chain.links[{link.name}].collar", link.collar,
                                 "a collar must sit on the shaft")
            if link.name not in laws or link.name not in collars:
                raise InputError("laws", sorted(laws), f"no collar law/position for {link.name!r}")
            spec = collars[link.name]
            attachments.append(CollarAttachment(
                name=link.name, node=spec.node, law=laws[link.name], orientation=link.orientation,
                pads=link.pads, face_radii_m=tuple(spec.face_radii_m)))
        elif isinstance(link, (SpringLink, LoaderLink)):
            ends = (link.a, link.b) if isinstance(link, SpringLink) else (link.node, link.reference)
            if SHAFT in ends:
                raise InputError(f"chain.links[{link.name}]", SHAFT,
                                 "links on the shaft other than films are not supported")
            if isinstance(link, SpringLink) and link.cubic_stiffness_N_m3:
                raise InputError(f"chain.links[{link.name}].cubic_stiffness_N_m3",
                                 link.cubic_stiffness_N_m3, "not supported in the coupled rotor")
            links.append(link)
    thrust = {}
    for key, value in chain.thrust_N.items():
        thrust[attachments[0].node if key == SHAFT else key] = value
    return CoupledRotor(rotor=rotor, collars=tuple(attachments), masses=masses,
                        links=tuple(links), speed_rpm=speed_rpm, axial_shaft=axial_shaft,
                        thrust_N=thrust)
