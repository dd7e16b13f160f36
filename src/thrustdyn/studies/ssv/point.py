"""Every mechanism at one operating point of a case: each evaluated on the model that computes
it (the axial chain, the coupled rotor, the bearing's dead band, the collar + pads model),
reported present or absent with the reason (never dropped).

Cost (built-in case, bearing curves cached): about 0.1 s for the axial resonance, bending
mode and rattling, 0.5 s per bearing for the linear collar + pads model. Two mechanisms are
not evaluated per point, for their cost, and say so in their ``reason``:

- the limit cycle (the nonlinear collar + pads tables cost ~7 s per operating point: run
  ``thrustdyn limit-cycle`` where the pad instability is present);
- sub-harmonic and quasi-periodic windows under the case's excitation and a 1X runout (a
  harmonic-balance continuation with stability per point: the ``nonsmooth`` stage's scan).

Assumptions (stated in each mechanism's ``evidence``): the rattling band of each bearing
with the collar's mass alone on that bearing's law (the other bearing's film ignored), the
bending mode's amplitude under a lateral force of ``SsvOptions.lateral_force_N``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thrustdyn.errors import ThrustdynError
from thrustdyn.studies.coupled import CoupledOptions
from thrustdyn.units import kn_to_n

from .mechanism import MECHANISMS, Mechanism, absent


@dataclass(frozen=True)
class SsvOptions:
    """Choices of the per-point evaluation (every field has a documented default).

    Parameters
    ----------
    probe_radius_m : float
        Radius of the axial probe on the last collar's face [m] (default: the coupled
        analysis's, :class:`thrustdyn.studies.coupled.CoupledOptions`).
    probe_angle_rad : float
        Its angle [rad] (default: the coupled analysis's).
    lateral_force_N : float
        Assumed amplitude of the lateral force exciting the bending modes [N] (default: the
        coupled analysis's, the paper's axial force level applied laterally: an assumption).
    max_frequency_Hz : float
        Highest bending mode considered [Hz].
    min_participation : float
        Smallest probe participation of a bending mode that counts as seen [-].
    pad_stability : bool
        Evaluate the linear collar + pads model (0.5 s per bearing).
    n_positions : int
        Collar positions of the bearing curves.
    """

    probe_radius_m: float = CoupledOptions.probe_radius_m
    probe_angle_rad: float = CoupledOptions.probe_angle_rad
    lateral_force_N: float = CoupledOptions.lateral_force_N
    max_frequency_Hz: float = 300.0
    min_participation: float = 0.01
    pad_stability: bool = True
    n_positions: int = 41


NOT_PADS = ("not computed: a bearing law of the case is not a tilting-pad bearing's curves "
            "(the coupled rotor and the collar + pads model need its pads)")


def _guard(name, compute):
    try:
        return compute()
    except ThrustdynError as error:
        return absent(name, f"not computed here: {error}")


def case_point_mechanisms(case, laws: dict, options: SsvOptions = SsvOptions()
                          ) -> tuple[Mechanism, ...]:
    """Every mechanism of :data:`~.mechanism.MECHANISMS` at the case's operating point.

    Parameters
    ----------
    case : Case
        The point's case (its static load, flow, speed, ...).
    laws : dict of str to BearingCurves
        Its bearings' curves (``thrustdyn.case.case_bearing_laws``).
    options : SsvOptions

    Returns
    -------
    tuple of Mechanism
        In :data:`~.mechanism.MECHANISMS` order.
    """
    from thrustdyn.models.assembly import law_domain
    from thrustdyn.models.axial.dead_band import dead_band_state
    from thrustdyn.studies.chain_stiffness import case_chain, case_chain_spec

    from .axial_resonance import NAME as AXIAL, axial_resonance
    from .bending import NAME as BENDING
    from .rattling import NAME as RATTLING, dead_band_rattling
    from .self_excited import CYCLE, PAD, pad_instability

    from thrustdyn.bearing.curves import BearingCurves

    pads = all(isinstance(law, BearingCurves) for law in laws.values())
    load_kN = case.operating.static_load_kN
    base = (f"case {case.name}", f"static load {load_kN:g} kN",
            f"speed {case.operating.speed_rpm:g} rpm",
            f"inlet {case.operating.inlet_temperature_C:g} °C") + tuple(
        f"{b.name}: {b.flow_l_min:g} l/min, {getattr(b, 'lubrication', None) or 'directed'}"
        if getattr(b, "flow_l_min", None) is not None
        else f"{b.name}: no oil flow given, pads flooded at the inlet temperature"
        for b in case.bearings)
    found: dict[str, Mechanism] = {}
    F_stat = kn_to_n(load_kN)
    loads = None
    try:
        chain = case_chain(case, laws, case_chain_spec(case), None)
        state = np.asarray(chain.equilibrium_state, dtype=float)
        band = dead_band_state(chain)
    except ThrustdynError as error:
        chain, band = None, None
        found[AXIAL] = absent(AXIAL, f"no static state of the axial chain: {error}", base)
        if case.rotor.static_load_mode == "loader":
            # the rig: bearing #1 transmits the load, the others carry it on their direct pads
            loads = {name: (F_stat, None) for name in laws}
            load_note = "each bearing carrying the static load (loader mode; no chain state)"
    if chain is not None:
        dof = list(chain.dof_names)
        probe_dof = dof.index("shaft") if "shaft" in dof else 0
        if band is not None:
            found[AXIAL] = absent(AXIAL, "the collar floats in a dead band at this load: no "
                                  "film stiffness at the static state (see rattling; "
                                  "`thrustdyn modes` gives the modes on each face)", base)
        else:
            found[AXIAL] = _guard(AXIAL, lambda: axial_resonance(
                chain, state, probe_dof, case.excitation.amplitude_N,
                base + (f"axial chain: {'[chain]' if case_chain_spec(case) else 'one-mass model'}",)))
        eq = chain.equilibrium
        loads = {}
        for link, x in zip(chain.film_links, eq.film_position_m):
            name = next(n for n, law in laws.items() if law is link.law)
            loads[name] = (float(link.law.force(np.array(x))[0]), float(x))
        load_note = "each bearing's film force at the chain's static state"
    if loads is None:
        for name in (RATTLING, PAD):
            found[name] = absent(name, found[AXIAL].reason, base)
    else:
        rattles = []
        for name, (W, _) in loads.items():
            curves = laws[name]
            rattles.append(_guard(RATTLING, lambda: dead_band_rattling(
                lambda y: np.asarray(curves.force(np.asarray(y, float))[0], float),
                case.rotor.mass_kg, max(W, 0.0), getattr(curves, "dead_band_m", None),
                law_domain(curves)[0],
                evidence=base + (f"{name}'s law alone (the other films ignored)", load_note))))
        present = [m for m in rattles if m.present]
        if present:
            found[RATTLING] = max(present, key=lambda m: m.band_Hz[1] - m.band_Hz[0])
        else:
            found[RATTLING] = absent(RATTLING, "; ".join(
                f"{n}: {m.reason}" for n, m in zip(loads, rattles)), base)
        if not pads:
            found[PAD] = absent(PAD, NOT_PADS, base)
        elif options.pad_stability:
            found[PAD] = _guard(PAD, lambda: pad_instability(_pad_results(case, laws, loads),
                                                             base + (load_note,)))
        else:
            found[PAD] = absent(PAD, "not evaluated (pad_stability off)", base)
    found[BENDING] = (_guard(BENDING, lambda: _bending(case, laws, options, base)) if pads
                      else absent(BENDING, NOT_PADS, base))
    if found[PAD].present:
        found[CYCLE] = absent(CYCLE, "not evaluated per map point (the nonlinear collar + pads "
                              "tables cost ~7 s per point): the pad instability at "
                              f"{found[PAD].frequency_Hz:.1f} Hz grows into one; "
                              "`thrustdyn limit-cycle` traces it with its hysteresis", base)
    elif (found[PAD].reason or "").startswith("stable"):
        found[CYCLE] = absent(CYCLE, "the linear collar + pads model is stable here, so no "
                              f"cycle grows from the static state ({found[PAD].reason})", base)
    else:
        found[CYCLE] = absent(CYCLE, "not evaluated, as the pad instability it grows from "
                              f"was not ({found[PAD].reason})", base)
    found["sub-harmonic response"] = absent(
        "sub-harmonic response", "not evaluated per point (a harmonic-balance continuation "
        "with Floquet stability under the case's excitation and a 1X runout per point: the "
        "nonsmooth stage's load x flow scan)", base)
    return tuple(found[name] for name in MECHANISMS)


def _pad_results(case, laws, loads) -> dict:
    from thrustdyn.case import case_bearings
    from thrustdyn.models.pad_stability.analysis import pad_stability

    bearings = case_bearings(case)
    return {name: pad_stability(bearings[name], rotor_mass_kg=case.rotor.mass_kg,
                                load_N=max(W, 0.0), initial=laws[name])
            for name, (W, _) in loads.items()}


def _bending(case, laws, options: SsvOptions, base):
    from thrustdyn.models.coupled import AxialProbe
    from thrustdyn.models.coupled.linear import check_probe
    from thrustdyn.studies.coupled import _mid_node, case_coupled_rotor

    from .bending import bending_mode

    system = case_coupled_rotor(case, laws)
    probe = check_probe(system, AxialProbe(len(system.collars) - 1, options.probe_radius_m,
                                           options.probe_angle_rad))
    return bending_mode(system, probe, input_node=_mid_node(system),
                        lateral_force_N=options.lateral_force_N,
                        max_frequency_Hz=options.max_frequency_Hz,
                        min_participation=options.min_participation,
                        evidence=base + ("rig rotor (Table 2) with the case's collars",))


def point_design_checks(case, laws: dict) -> list[str]:
    """Design checks of the point's bearings at its static state (none without one).

    Parameters
    ----------
    case : Case
        The point's case.
    laws : dict of str to BearingCurves
        Its bearings' curves.

    Returns
    -------
    list of str
        :func:`thrustdyn.case.system_design_checks` at the axial chain's static state.
    """
    from thrustdyn.case import system_design_checks
    from thrustdyn.studies.chain_stiffness import case_chain, case_chain_spec

    try:
        chain = case_chain(case, laws, case_chain_spec(case), None)
        return system_design_checks(chain, laws, chain.equilibrium_state)
    except ThrustdynError:
        return []
