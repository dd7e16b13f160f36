"""The axial system of a case: the chain of its [chain] table, or the paper's one-mass model.

One-mass model of the paper (models/axial/one_mass.py) by default; the axial chain
(models/axial) when the case has a [chain] table. Static load from [operating]
static_load_kN and [rotor] static_load_mode; excitation amplitude from [excitation]
amplitude_N. Bearing laws from :func:`thrustdyn.case.case_bearing_laws`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from thrustdyn.bearing import AxialForceLaw
from thrustdyn.case.builders import case_bearing_laws
from thrustdyn.case.schema import (
    SHAFT, ChainMassSpec, ChainSpec, FilmLinkSpec, LoaderLinkSpec, SpringLinkSpec,
    parse_chain_spec, rig_chain_parameters,
)
from thrustdyn.errors import InputError
from thrustdyn.models.axial import (
    GROUND, AxialChain, FilmLink, InstalledBearing, LoaderLink, Mass, OneMassAxialModel,
    SpringLink,
)
from thrustdyn.models.axial.one_mass import one_mass_chain_preset, position_for_force
from thrustdyn.units import kn_to_n, m_to_um, n_to_kn, um_to_m


def expand_preset(spec: ChainSpec, bearing_names: list[str]) -> ChainSpec:
    """The explicit masses and links of a preset (parameter set parameter_sets/rig_chain.py).

    Parameters
    ----------
    spec : ChainSpec
        A [chain] table (returned as is when it has no preset).
    bearing_names : list of str
        The case's two bearings, bearing #1 (on the loader) first.

    Returns
    -------
    ChainSpec
        Shaft + housing-1 on the loader + bearing #2 on ground (rigid support) or on housing-2
        with a support spring.
    """
    if spec.preset is None:
        return spec
    p = rig_chain_parameters(spec.preset, housing_1_mass_kg=spec.housing_1_mass_kg,
                      loader_stiffness_N_m=spec.loader_stiffness_N_m,
                      housing_2_mass_kg=spec.housing_2_mass_kg,
                      support_stiffness_N_m=spec.support_stiffness_N_m,
                      support_damping_N_s_m=spec.support_damping_N_s_m,
                      **({"pivot": spec.pivot} if spec.pivot is not None else {}))
    if len(bearing_names) != 2:
        raise InputError("chain.preset", spec.preset,
                         f"the rig chain needs two bearings, the case has {bearing_names}")
    b1, b2 = bearing_names
    masses = [ChainMassSpec(name="housing-1", mass_kg=p.housing_1_mass_kg)]
    links: list = [
        FilmLinkSpec(bearing=b1, pads="housing-1", pivot=p.pivot),
        LoaderLinkSpec(node="housing-1", stiffness_N_m=p.loader_stiffness_N_m),
    ]
    if p.rigid_support:
        links.append(FilmLinkSpec(bearing=b2, pads=GROUND, pivot=p.pivot))
    else:
        masses.append(ChainMassSpec(name="housing-2", mass_kg=p.housing_2_mass_kg))
        links += [
            FilmLinkSpec(bearing=b2, pads="housing-2", pivot=p.pivot),
            SpringLinkSpec(name="support-2", a="housing-2", stiffness_N_m=p.support_stiffness_N_m,
                           damping_N_s_m=p.support_damping_N_s_m),
        ]
    return ChainSpec(masses=masses, links=links, excitation_node=spec.excitation_node)


def film_pivots(spec: ChainSpec, bearing_names: list[str]) -> dict[str, dict | None]:
    """Pivot model of each bearing named by a film link.

    Parameters
    ----------
    spec : ChainSpec
        A [chain] table (a preset is expanded first).
    bearing_names : list of str
        The case's bearing names, in order.

    Returns
    -------
    dict[str, dict or None]
        Bearing name -> pivot table for ``bearing.pivot.make_pivot`` (None: rigid).
    """
    spec = expand_preset(spec, bearing_names)
    return {link.bearing: link.pivot for link in spec.links if isinstance(link, FilmLinkSpec)}


def _zero_load_position(law: AxialForceLaw) -> float:
    return position_for_force(law, 0.0)


def build_chain(
    spec: ChainSpec,
    laws: Mapping[str, AxialForceLaw],
    *,
    shaft_mass_kg: float,
    static_load_N: float = 0.0,
    load_mode: str = "loader",
    excitation_N: float = 0.0,
    bearing_names: list[str] | None = None,
) -> AxialChain:
    """The AxialChain of a [chain] table with the case's bearing laws.

    Default film orientations follow the one-mass model (models/axial/one_mass.py): loader
    mode, the first case bearing +1 and the others −1; shaft mode, all −1; the collar
    reference position defaults to each law's zero-load position. "loader" mode gives the
    static load to the chain's single loader link (the load passes from bearing #1 into the
    other bearings); "shaft" applies it to the shaft as a thrust.

    Parameters
    ----------
    spec : ChainSpec
        The [chain] table (a preset is expanded).
    laws : Mapping[str, AxialForceLaw]
        Bearing name -> force law.
    shaft_mass_kg : float
        Shaft mass [kg].
    static_load_N : float
        Static axial load [N].
    load_mode : str
        'loader' or 'shaft' (the case's [rotor] static_load_mode).
    excitation_N : float
        Amplitude of the harmonic force on the excitation node [N].
    bearing_names : list of str, optional
        The case's bearing order (default: the order of ``laws``).

    Returns
    -------
    AxialChain
    """
    names = list(bearing_names if bearing_names is not None else laws)
    spec = expand_preset(spec, names)
    if load_mode not in ("loader", "shaft"):
        raise InputError("rotor.static_load_mode", load_mode, "must be 'loader' or 'shaft'")
    masses = [Mass(SHAFT, shaft_mass_kg)] + [Mass(m.name, m.mass_kg) for m in spec.masses]
    loaders = [link for link in spec.links if isinstance(link, LoaderLinkSpec)]
    if len(loaders) > 1:
        raise InputError("chain.links", [l.name for l in loaders], "at most one loader link")
    if load_mode == "loader" and static_load_N != 0 and not loaders:
        raise InputError("rotor.static_load_mode", load_mode,
                         "the chain has no loader link to apply the static load")
    links = []
    for i, link in enumerate(spec.links):
        if isinstance(link, FilmLinkSpec):
            if link.bearing not in laws:
                raise InputError(f"chain.links[{i}].bearing", link.bearing,
                                 f"not a bearing of the case: {sorted(laws)}")
            law = laws[link.bearing]
            orientation = link.orientation
            if orientation is None:
                first = names.index(link.bearing) == 0 if link.bearing in names else False
                orientation = 1 if (load_mode == "loader" and first and len(names) > 1) else -1
            x_ref = um_to_m(link.x_ref_um) if link.x_ref_um is not None else _zero_load_position(law)
            links.append(FilmLink(link.name or link.bearing, link.pads, link.collar, law,
                                  x_ref, orientation))
        elif isinstance(link, SpringLinkSpec):
            links.append(SpringLink(link.name, link.a, link.b, link.stiffness_N_m,
                                    link.damping_N_s_m))
        else:
            load = link.direction * static_load_N if load_mode == "loader" else 0.0
            links.append(LoaderLink(link.name, link.node, load, link.stiffness_N_m,
                                    link.reference))
    thrust = {SHAFT: static_load_N} if load_mode == "shaft" and static_load_N else {}
    return AxialChain(
        masses=tuple(masses),
        links=tuple(links),
        thrust_N=thrust,
        excitation_N={spec.excitation_node: excitation_N} if excitation_N else {},
    )


def one_mass_chain(laws: Mapping[str, AxialForceLaw], *, shaft_mass_kg: float,
                   static_load_N: float = 0.0, load_mode: str = "loader",
                   excitation_N: float = 0.0) -> AxialChain:
    """The paper's one-mass model as a chain: bearings on ground, bearing #1 on a rigid loader
    (models.axial.one_mass.one_mass_chain_preset).

    Parameters
    ----------
    laws : Mapping[str, AxialForceLaw]
        Bearing name -> force law (bearing #1 first).
    shaft_mass_kg : float
        Shaft mass [kg].
    static_load_N : float
        Static axial load [N].
    load_mode : str
        'loader' or 'shaft'.
    excitation_N : float
        Harmonic force amplitude on the shaft [N].

    Returns
    -------
    AxialChain
    """
    if load_mode not in ("loader", "shaft"):
        raise InputError("rotor.static_load_mode", load_mode, "must be 'loader' or 'shaft'")
    if load_mode == "loader" and static_load_N != 0 and len(laws) < 2:
        raise InputError("rotor.static_load_mode", load_mode,
                         "the chain has no loader link to apply the static load")
    bearings = [InstalledBearing(law, name) for name, law in laws.items()]
    return one_mass_chain_preset(shaft_mass_kg, bearings, static_load_N, load_mode, excitation_N)


@dataclass(frozen=True)
class CaseSystem:
    """A case's axial MechanicalSystem with what it was built from.

    Parameters
    ----------
    system : MechanicalSystem
        OneMassAxialModel or AxialChain.
    laws : dict
        Bearing name -> AxialForceLaw (BearingCurves).
    static_load_N : float
        Static axial load [N].
    excitation_N : float
        Excitation amplitude [N].
    load_mode : str
        'loader' or 'shaft'.
    kind : str
        'one-mass' or 'chain'.
    """

    system: Any
    laws: dict
    """bearing name -> AxialForceLaw (BearingCurves)."""
    static_load_N: float
    excitation_N: float
    load_mode: str
    kind: str
    """'one-mass' or 'chain'."""


def case_axial_system(case, *, static_load_kN: float | None = None,
                      excitation_N: float | None = None, laws: dict | None = None,
                      floating: bool = False, **curve_options) -> CaseSystem:
    """The axial system of a case (one-mass, or the chain if [chain] is given).

    Parameters
    ----------
    case : Case
        The case.
    static_load_kN : float, optional
        Overrides [operating] static_load_kN [kN].
    excitation_N : float, optional
        Overrides [excitation] amplitude_N [N].
    laws : dict, optional
        Precomputed bearing laws (else computed by case_bearing_laws with curve_options,
        with the pad pivots of the [chain] table).
    floating : bool, optional
        At zero load with a bearing in a dead band (a directed supply), build the one-mass
        model at its stated zero-load state (housings at rest, each such collar at its band's
        centre, the others at their zero-force positions) instead of refusing. With every
        bearing in a band the model floats (``OneMassAxialModel.floats``, no film stiffness)
        and its forced response is :func:`thrustdyn.models.axial.floating.
        axial_frequency_response`. Loads inside a band edge's jump are refused either way (no
        static position).
    **curve_options
        Passed to :func:`thrustdyn.case.case_bearing_laws`.

    Returns
    -------
    CaseSystem
    """
    load_N = kn_to_n(case.operating.static_load_kN if static_load_kN is None else static_load_kN)
    exc = case.excitation.amplitude_N if excitation_N is None else excitation_N
    if laws is None:
        pivots = None
        if case.chain is not None:
            pivots = film_pivots(parse_chain_spec(case.chain), [b.name for b in case.bearings])
        laws = case_bearing_laws(case, pivots=pivots, **curve_options)
    mode = case.rotor.static_load_mode
    if case.chain is not None:
        spec = parse_chain_spec(case.chain)
        system = build_chain(spec, laws, shaft_mass_kg=case.rotor.mass_kg, static_load_N=load_N,
                             load_mode=mode, excitation_N=exc,
                             bearing_names=[b.name for b in case.bearings])
        return CaseSystem(system, laws, load_N, exc, mode, "chain")
    for b in case.bearings:
        if not (floating and load_N == 0.0):
            _check_static_position(laws[b.name], load_N, b.name)
    bearings = tuple(InstalledBearing(laws[b.name], b.name) for b in case.bearings)
    system = OneMassAxialModel(case.rotor.mass_kg, bearings, static_load_N=load_N, load_mode=mode,
                               excitation_N=exc)
    return CaseSystem(system, laws, load_N, exc, mode, "one-mass")


def _check_static_position(law, load_N: float, name: str) -> None:
    """Refuse, in one line, a one-mass static load that a bearing with a dead band carries at
    no single position: the one-mass model carries the load through every bearing (bearing
    #1 on the loader, the others on ground, F = ±load) and places each collar where its law
    gives that force; inside the band (F = 0) or the jumps at its edges (a starved side's
    film ending at its fold, from W_edge to 0) there is no such single position."""
    band = getattr(law, "dead_band_m", None)
    if band is None:
        return
    w_low, w_high = float(law.force(band[0])[0]), float(-law.force(band[1])[0])
    if -w_high <= load_N <= w_low or -w_high <= -load_N <= w_low:
        raise InputError("static_load_kN", n_to_kn(load_N), (
            f"{name} has a dead band {m_to_um(band[0]):.4g} µm < x < {m_to_um(band[1]):.4g} µm "
            f"(no film; its faces carry from {n_to_kn(w_low):.4g} kN and "
            f"{n_to_kn(w_high):.4g} kN at the band's edges): the one-mass model has no single "
            "static position for this load (`thrustdyn modes` reports the band and the modes "
            "on each face; a load beyond both puts the collar on a face)"))


def system_design_checks(system, laws: Mapping[str, Any], states, limits=None,
                         load_N=None) -> list[str]:
    """Design checks of every bearing of an axial system over the states it visits.

    Parameters
    ----------
    system : OneMassAxialModel or AxialChain
        The system (its ``films(x)``: direct then reverse film of each bearing).
    laws : mapping of str to BearingCurves
        Its bearing laws by name, in the order of the system's bearings.
    states : array_like
        System states x, shape (n_dof,) or (n_dof, N) (an equilibrium, or the samples of a
        response); each bearing is checked at the collar positions they give.
    limits : thrustdyn.pad.DesignLimits, optional
        The limits (default ``DesignLimits()``).
    load_N : numpy.ndarray, optional
        (N,) static load of each state [N] (a transient under a load law): the films of a
        load-controlled system at those loads (``system.at_load``: the loader's housing
        where the load puts it); None: the system's own static load.

    Returns
    -------
    list of str
        The findings of thrustdyn.bearing.curves_design_checks, each naming its bearing; empty
        for a system without films or laws without side tables.
    """
    from thrustdyn.solvers.system import has_films

    if not has_films(system):
        return []
    X = np.asarray(states, dtype=float)
    X = X.reshape(-1, 1) if X.ndim == 1 else X
    view = system if load_N is None else system.at_load(np.asarray(load_N, dtype=float))
    films = np.asarray(view.films(X))
    names = list(laws)
    if films.shape[0] != 2 * len(names):
        return []
    return _bearing_checks(laws, {name: films[i] for i, name in enumerate(names)}, limits)


def collar_design_checks(system, laws: Mapping[str, Any], states, limits=None) -> list[str]:
    """Design checks of every collar's bearing of a coupled rotor over the states it visits.

    Parameters
    ----------
    system : thrustdyn.models.coupled.CoupledRotor
        The rotor (its ``collars`` by bearing name, ``collar_pose(j, x)``: the collar position
        x_j in its bearing's frame, the direct side's film).
    laws : mapping of str to BearingCurves
        The bearing laws by name (case_bearing_laws).
    states : array_like
        Rotor states, shape (n_dof,) or (n_dof, N) (the equilibrium, or a response's samples).
    limits : thrustdyn.pad.DesignLimits, optional
        The limits (default ``DesignLimits()``).

    Returns
    -------
    list of str
        The findings of thrustdyn.bearing.curves_design_checks at the collar positions, each
        naming its bearing (as system_design_checks does for an axial system).
    """
    positions = {c.name: np.atleast_1d(system.collar_pose(j, np.asarray(states, dtype=float))[0])
                 for j, c in enumerate(system.collars) if c.name in laws}
    return _bearing_checks(laws, positions, limits)


def _bearing_checks(laws: Mapping[str, Any], positions_m: Mapping[str, Any],
                    limits) -> list[str]:
    """curves_design_checks of each bearing at its collar positions [m] (direct-side films),
    in the order of ``positions_m``; laws without side tables are not checked."""
    from thrustdyn.bearing.checks import curves_design_checks

    found: list[str] = []
    for name, x in positions_m.items():
        law = laws[name]
        if hasattr(law, "direct") and hasattr(law, "inputs"):
            found += curves_design_checks(law, x, limits, where=f"bearing {name}")
    return found
