"""Every mechanism at one operating point of a case: each evaluated on the model that computes
it (the axial chain, the coupled rotor, the bearing's dead band, the collar + pads model, the
axial system's harmonic balance), reported present or absent with the reason (never dropped).

Cost (built-in case, bearing curves cached): about 0.1 s for the axial resonance, bending
mode and rattling, 0.5 s per bearing for the linear collar + pads model, 0.3-2 s for the
sub-harmonic / quasi-periodic windows (a period-1 continuation over the excitation band with
Floquet stability, the period-2 branch where a doubling is found, two single-frequency solves
for the runout lines: :mod:`.subharmonic`). Both switches have the default on
(``SsvOptions.subharmonic``, ``SsvOptions.limit_cycle``):

- the limit cycle is sought only where the linear collar + pads model is unstable at the point
  (a cycle grows from the static state): a Hopf scan along the bearing's load over
  ``cycle_loads_kN`` on the nonlinear collar + pads model and the cycles born there
  (:func:`thrustdyn.studies.self_excited.self_excited_analysis`; its film tables, ~7 s, depend
  on the flow, not the load, and one analysis per bearing, flow and load window is kept in
  the process (:func:`cycle_analysis`), so the map's points at other loads of that flow reuse
  it). At a linearly stable point it is reported absent with the reason: a cycle coexisting
  with a stable state (the hysteresis of a subcritical Hopf point) is then found only from an
  unstable point's scan (the ``limit_cycles`` stage maps it);
- sub-harmonic and quasi-periodic windows under the case's excitation and under the axial
  lines of a 1X collar runout of ``runout_um`` (assumed; the nonsmooth stage's default).

Assumptions (stated in each mechanism's ``evidence``): the rattling band of each bearing
with the collar's mass alone on that bearing's law (the other bearing's film ignored), the
bending mode's amplitude under a lateral force of ``SsvOptions.lateral_force_N``, each
forcing acting alone in the windows.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from thrustdyn.errors import ThrustdynError
from thrustdyn.studies.coupled import CoupledOptions
from thrustdyn.units import kn_to_n, m_to_um, s_to_ms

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
    subharmonic : bool
        Evaluate the sub-harmonic / quasi-periodic windows (0.3-2 s per point).
    period_two : bool
        Continue the period-2 branch at a period doubling for the Ω/2 line's amplitude.
    runout_um : float
        Axial runout of the collar face at the pivot radius, zero-to-peak [µm] (assumed).
    limit_cycle : bool
        Seek the limit cycle where the pad instability is present (module docstring).
    cycle_loads_kN : tuple of float
        (low, high) bearing load window of the Hopf scan [kN] (widened to hold the point).
    cycle_harmonics, cycle_max_points, cycle_n_steps, cycle_n_film, cycle_n_tilt : int
        Harmonics of the cycles, points per branch, Hopf scan intervals, film table nodes
        (the ``limit_cycles`` stage's coarse defaults).
    cycle_flow_span : float
        Where the scan along the load finds no Hopf point at an unstable point: the
        neighbourhood of the point's flow searched for the change of stability, ± this
        fraction of it [-] (:func:`unstable_point_cycle`).
    cycle_flow_tol_l_min : float
        Tolerance of that change of stability [l/min] (the limit_cycles stage's).
    cycle_time_integration : bool
        There also integrate the motion from the perturbed static state (~7 s of film
        tables and ~15 s of integration at bearing #2, 600 µm, 1500 l/min, 2 kN, where the
        motion leaves the model after 4 periods; about 1-2.5 s of CPU per period of the
        collar + pads model).
    cycle_perturbation_m : float
        The collar's initial displacement from its static state [m].
    cycle_max_periods : int
        Longest integration, in periods of the unstable mode (a motion not settled by then
        is "not located").
    """

    probe_radius_m: float = CoupledOptions.probe_radius_m
    probe_angle_rad: float = CoupledOptions.probe_angle_rad
    lateral_force_N: float = CoupledOptions.lateral_force_N
    max_frequency_Hz: float = 300.0
    min_participation: float = 0.01
    pad_stability: bool = True
    n_positions: int = 41
    subharmonic: bool = True
    period_two: bool = True
    runout_um: float = 5.0
    limit_cycle: bool = True
    cycle_loads_kN: tuple = (0.0, 10.0)
    cycle_harmonics: int = 3
    cycle_max_points: int = 20
    cycle_n_steps: int = 2
    cycle_n_film: int = 9
    cycle_n_tilt: int = 7
    cycle_flow_span: float = 0.25
    cycle_flow_tol_l_min: float = 0.5
    cycle_time_integration: bool = False
    cycle_perturbation_m: float = 1e-7
    cycle_max_periods: int = 30


NOT_PADS = ("not computed: a bearing law of the case is not a tilting-pad bearing's curves "
            "(the coupled rotor and the collar + pads model need its pads)")


def _guard(name, compute):
    try:
        return compute()
    except ThrustdynError as error:
        return absent(name, f"not computed here: {error}")


def case_point_mechanisms(case, laws: dict, options: SsvOptions = SsvOptions(),
                          given: dict | None = None) -> tuple[Mechanism, ...]:
    """Every mechanism of :data:`~.mechanism.MECHANISMS` at the case's operating point.

    Parameters
    ----------
    case : Case
        The point's case (its static load, flow, speed, ...).
    laws : dict of str to BearingCurves
        Its bearings' curves (``thrustdyn.case.case_bearing_laws``).
    options : SsvOptions
    given : dict of str to Mechanism, optional
        Results computed elsewhere for this point, used instead of recomputing them: the
        ``"limit cycle"``, and the ``"sub-harmonic response"`` under the case's excitation
        (the runout lines are still evaluated here when it is absent).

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
    from .subharmonic import NAME as SUB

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
    loads, band = None, None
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
    given = dict(given or {})
    if CYCLE in given:
        found[CYCLE] = given[CYCLE]
    elif found[PAD].present and options.limit_cycle:
        found[CYCLE] = _guard(CYCLE, lambda: point_limit_cycle(
            case, found[PAD].details["bearing"], loads[found[PAD].details["bearing"]][0],
            options, base + (load_note,)))
    elif found[PAD].present:
        found[CYCLE] = absent(CYCLE, "not evaluated (limit_cycle off): the pad instability at "
                              f"{found[PAD].frequency_Hz:.1f} Hz grows into one; "
                              "`thrustdyn limit-cycle` traces it with its hysteresis", base)
    elif (found[PAD].reason or "").startswith("stable"):
        found[CYCLE] = absent(CYCLE, "the linear collar + pads model is stable here, so no "
                              f"cycle grows from the static state ({found[PAD].reason}); a "
                              "cycle coexisting with it (a subcritical Hopf point's "
                              "hysteresis) is sought only from an unstable point", base)
    else:
        found[CYCLE] = absent(CYCLE, "not evaluated, as the pad instability it grows from "
                              f"was not ({found[PAD].reason})", base)
    if not options.subharmonic:
        found[SUB] = absent(SUB, "not evaluated (subharmonic off)", base)
    elif band is not None:
        found[SUB] = absent(SUB, "the collar floats in a dead band at this load: no period-1 "
                            "response about a static state to lose stability (see rattling)",
                            base)
    else:
        found[SUB] = _guard(SUB, lambda: point_windows(case, laws, loads, options, base,
                                                       forced=given.get(SUB)))
    return tuple(found[name] for name in MECHANISMS)


def point_windows(case, laws: dict, loads: dict | None, options: SsvOptions, evidence=(), *,
                  forced: Mechanism | None = None) -> Mechanism:
    """Sub-harmonic or quasi-periodic windows at the point (:mod:`.subharmonic`): under the
    case's excitation over its band, then under the axial lines of a 1X collar runout of
    ``options.runout_um`` on each loaded face.

    Parameters
    ----------
    case : Case
        The point's case.
    laws : dict of str to BearingCurves
        Its bearings' curves.
    loads : dict of str to (float, float or None) or None
        Per bearing its load [N] and static collar position [m] (None: not known).
    options : SsvOptions
    evidence : sequence of str, optional
    forced : Mechanism, optional
        The window under the case's excitation computed elsewhere (the nonsmooth stage's
        scan of the same system): not recomputed.

    Returns
    -------
    Mechanism
        The excitation's window when there is one, else the runout's; absent with both
        verdicts otherwise.
    """

    from thrustdyn.bearing.collar_law import collar_law
    from thrustdyn.bearing.curves import BearingCurves
    from thrustdyn.case import case_axial_system, case_bearings
    from thrustdyn.studies.collar_runout import runout_lines
    from thrustdyn.units import hz_to_rad_s, rpm_to_rad_s, um_to_m

    from .subharmonic import NAME, excitation_windows, runout_windows

    exc = case.excitation
    if forced is None:
        cs = case_axial_system(case, laws=laws)
        dofs = list(getattr(cs.system, "dof_names", ()) or ())
        probe = dofs.index("shaft") if "shaft" in dofs else 0
        forced = excitation_windows(cs.system, tuple(hz_to_rad_s(np.array(
            [exc.frequency_min_Hz, exc.frequency_max_Hz]))), exc.harmonics, probe,
            period_two=options.period_two, evidence=tuple(evidence) + (
                f"axial system of the case under {cs.excitation_N:g} N of excitation",))
    if forced.present:
        return forced
    verdicts = [f"under the excitation: {forced.reason}"]
    runout = None
    pads = [name for name, (_, x) in (loads or {}).items()
            if x is not None and isinstance(laws[name], BearingCurves)]
    bearings = case_bearings(case) if pads else {}
    omega = float(rpm_to_rad_s(case.operating.speed_rpm))
    for name in pads:
        x = loads[name][1]
        try:
            law = collar_law(bearings[name], laws[name])
            lines = runout_lines(law, float(x), um_to_m(options.runout_um),
                                 float(bearings[name].direct.pivot_radius_m), omega)
            runout = runout_windows(
                lambda F: case_axial_system(case, excitation_N=F, laws=laws).system, lines,
                exc.harmonics, evidence=tuple(evidence) + (
                    f"{name}'s face: a {options.runout_um:g} µm runout (assumed) at its static "
                    "position",))
        except ThrustdynError as error:
            verdicts.append(f"{name}'s runout: not computed ({str(error).splitlines()[0]})")
            continue
        if runout.present:
            return runout
        verdicts.append(f"{name}: {runout.reason}")
    if not pads:
        verdicts.append("no face of a tilting-pad bearing with a static position for the "
                        "runout")
    return replace(absent(NAME, "; ".join(verdicts), forced.evidence),
                   details={"excitation": forced.details,
                            "runout": None if runout is None else runout.details})


_CYCLES: dict = {}
"""The limit-cycle analyses of this process, by their inputs (:func:`cycle_analysis`)."""


def cycle_analysis(inputs, window_kN: tuple, options: SsvOptions):
    """The Hopf points and cycles along the load over ``window_kN`` at the inputs' flow,
    computed once per process for the same bearing, flow and window: its film tables do
    not depend on the load (:mod:`thrustdyn.studies.self_excited`), so the map's points at
    other loads read the same analysis.

    The scan starts at the window's low end (its tables built at that static state, widened
    to hold the high end's: the same analysis whatever point asks first); where the low end
    has no static state it starts at the inputs' own load instead.

    Parameters
    ----------
    inputs : BaseInputs
        The bearing and operating point (its ``load_kN`` the point's).
    window_kN : (float, float)
        Load window [kN], holding the inputs' load.
    options : SsvOptions

    Returns
    -------
    SelfExcitedResult
    """
    import dataclasses

    from thrustdyn.studies.self_excited import self_excited_analysis

    lo, hi = (float(v) for v in window_kN)
    knobs = dict(n_steps=options.cycle_n_steps, harmonics=options.cycle_harmonics,
                 max_points=options.cycle_max_points, n_film=options.cycle_n_film,
                 n_tilt=options.cycle_n_tilt)
    for start in (lo, float(inputs.load_kN)):
        key = (dataclasses.replace(inputs, load_kN=start), lo, hi, tuple(sorted(knobs.items())))
        if key not in _CYCLES:
            if len(_CYCLES) > 16:
                _CYCLES.clear()
            try:
                _CYCLES[key] = self_excited_analysis(key[0], "load-kN", lo, hi, **knobs)
            except ThrustdynError as error:
                if start == float(inputs.load_kN):
                    raise
                _CYCLES[key] = error
        if not isinstance(_CYCLES[key], ThrustdynError):
            return _CYCLES[key]
    raise _CYCLES[key]


def cycle_inputs(case, bearing: str, load_N: float):
    """The collar + pads model's inputs of one bearing of the case at its load.

    Parameters
    ----------
    case : Case
        The point's case.
    bearing : str
        The bearing's name.
    load_N : float
        Its load [N] (clipped at 0).

    Returns
    -------
    thrustdyn.studies.self_excited.BaseInputs
    """
    from thrustdyn.studies.self_excited import BaseInputs
    from thrustdyn.units import n_to_kn

    spec = next(b for b in case.bearings if b.name == bearing)
    op = case.operating
    return BaseInputs(
        bearing=spec.parameter_set, clearance_um=float(spec.clearance_um),
        flow_l_min=None if spec.flow_l_min is None else float(spec.flow_l_min),
        load_kN=float(n_to_kn(max(load_N, 0.0))), inlet_C=float(op.inlet_temperature_C),
        speed_rpm=float(op.speed_rpm), lubrication=spec.lubrication,
        inlet_layer=spec.inlet_layer,
        rotor_mass_kg=float(case.rotor.mass_kg), n_r=int(case.pad_solver.get("n_r", 21)),
        n_theta=int(case.pad_solver.get("n_theta", 31)), lubricant=case.lubricant)


def point_limit_cycle(case, bearing: str, load_N: float, options: SsvOptions, evidence=()
                      ) -> Mechanism:
    """The limit cycle of one bearing's collar and pads at the point's load.

    Parameters
    ----------
    case : Case
        The point's case.
    bearing : str
        The bearing whose collar + pads mode is unstable.
    load_N : float
        Its load at the point [N].
    options : SsvOptions
    evidence : sequence of str, optional

    Returns
    -------
    Mechanism
        :func:`.self_excited.cycle_at` on :func:`cycle_analysis` (the collar's axial DOF is
        the probe), ``hysteresis`` in the bearing's load [kN].
    """
    from .self_excited import cycle_at

    spec = next(b for b in case.bearings if b.name == bearing)
    inputs = cycle_inputs(case, bearing, load_N)
    W = inputs.load_kN
    lo, hi = min(options.cycle_loads_kN[0], W), max(options.cycle_loads_kN[1], W)
    result = cycle_analysis(inputs, (lo, hi), options)
    why = tuple(evidence) + (
        f"{bearing}: nonlinear collar + pads model (film tables n_film = "
        f"{options.cycle_n_film}, n_tilt = {options.cycle_n_tilt}), Hopf scan along its load "
        f"over [{lo:g}, {hi:g}] kN, autonomous harmonic balance H = {options.cycle_harmonics}",
    ) + (() if spec.flow_split_direct == 0.5 else (
        f"the nonlinear model splits {bearing}'s supply equally between its sides (the case: "
        f"{spec.flow_split_direct:g} to the direct side)",)) + tuple(result.warnings)
    mech = cycle_at(result.scan.points, result.branches, "load_kN", W, 0, why)
    if not mech.present and not result.scan.points:
        ends = "; ".join(e.text for e in result.scan.ends)
        along_load = (f"no Hopf point along {bearing}'s load in [{lo:g}, {hi:g}] kN"
                      + (f" ({ends})" if ends else ""))
        return unstable_point_cycle(inputs, bearing, options, why, along_load)
    return mech


def unstable_point_cycle(inputs, bearing: str, options: SsvOptions, evidence=(),
                         along_load: str = "") -> Mechanism:
    """The limit cycle at an unstable point whose Hopf point does not lie along the load
    (bearing #2, 600 µm, 1500 l/min directed: it lies along the flow):

    1. the change of stability of the linear collar + pads model along the bearing's supply
       within ±``options.cycle_flow_span`` of the point's flow
       (:func:`thrustdyn.studies.self_excited.linear_stability_crossing`, each supply its own
       static state, to ``cycle_flow_tol_l_min``): where the nonlinear model has its Hopf
       point, to its tables' accuracy (its cycles along the flow rebuild the film tables at
       every supply: one scan at bearing #2, 600 µm, 2 kN over 1500-1700 l/min was
       unfinished after 2.5 min of CPU; ``thrustdyn limit-cycle --vary flow-l-min:..`` and
       the limit_cycles stage trace them);
    2. with ``options.cycle_time_integration``, the motion from the point's static state on
       the nonlinear collar + pads model (its film tables built at the point), the collar
       displaced by ``cycle_perturbation_m`` (:func:`.self_excited.settled_orbit`): a
       periodic attractor is the cycle at the point (frequency, amplitude); a film leaving
       the model's range first bounds the motion's amplitude from below.

    Parameters
    ----------
    inputs : BaseInputs
        The bearing at the point (its ``flow_l_min`` the point's).
    bearing : str
        Its name in the case.
    options : SsvOptions
    evidence : sequence of str, optional
    along_load : str, optional
        What the scan along the load found (quoted in the reason).

    Returns
    -------
    Mechanism
        Present where the time integration settles on a cycle (``details["source"]`` says
        so; no hysteresis interval); otherwise not present, with a reason starting "not
        located" that names what was searched: the instability grows into a motion this
        evaluation did not bound, which is not the same as no cycle. ``details``:
        ``flow_crossing`` (a LinearCrossing record or None), ``orbit`` (the SettledOrbit's
        fields or None).
    """
    import dataclasses

    from thrustdyn.solvers.static import solve_static
    from thrustdyn.studies.self_excited import (
        build, linear_stability_crossing, system_factory,
    )

    from .mechanism import DISCRIMINATING_TESTS
    from .self_excited import CYCLE, settled_orbit

    head = f"not located: the static state is unstable here but {along_load}"
    why = tuple(evidence)
    least = build(inputs)[1].least_damped
    zeta_q, f_q = float(least.damping_ratio), float(least.damped_frequency_Hz)
    q = inputs.flow_l_min
    crossing, notes = None, []
    if q is None or not q > 0:
        notes.append(f"{bearing} has no oil supply to vary (flooded pads)")
    else:
        span = float(options.cycle_flow_span)
        window = (max(q * (1.0 - span), 0.0), q * (1.0 + span))
        sides = []
        for end in (window[1], window[0]):  # the supply's increase first
            if end == q:
                continue
            try:
                zeta = float(build(inputs.with_value("flow-l-min", end))[1].least_damped
                             .damping_ratio)
            except ThrustdynError as error:
                sides.append(f"no static state at {end:g} l/min "
                             f"({str(error).splitlines()[0]})")
                continue
            sides.append(f"ζ = {zeta:+.3g} at {end:g} l/min")
            if (zeta < 0) != (zeta_q < 0):
                crossing = linear_stability_crossing(inputs, "flow-l-min", min(q, end),
                                                     max(q, end),
                                                     tol=float(options.cycle_flow_tol_l_min))
                break
        searched = (f"the linear collar + pads model along its flow over [{window[0]:g}, "
                    f"{window[1]:g}] l/min (ζ = {zeta_q:+.3g} at {q:g} l/min; "
                    + "; ".join(sides) + ")")
        if crossing is None:
            notes.append(f"no change of stability of {searched}")
        else:
            notes.append(
                f"the static state turns {'stable' if crossing.stabilising else 'unstable'} "
                f"as the flow rises through {crossing.value:.5g} ± {crossing.tolerance:g} "
                f"l/min at {crossing.frequency_Hz:.4g} Hz (by {searched}): the nonlinear "
                "model's Hopf point there, its cycles along the flow not computed per point")
    details = {"flow_crossing": None if crossing is None else crossing.as_record(),
               "orbit": None}
    if not options.cycle_time_integration:
        return dataclasses.replace(absent(CYCLE, head + "; " + "; ".join(notes) + "; the "
                                          "motion at the point not integrated "
                                          "(cycle_time_integration off)", why),
                                   details=details)
    system = system_factory(inputs, "load-kN", n_film=options.cycle_n_film,
                            n_tilt=options.cycle_n_tilt)(float(inputs.load_kN))
    orbit = settled_orbit(system, solve_static(system).x, 0, f_q,
                          perturbation_m=float(options.cycle_perturbation_m),
                          max_periods=int(options.cycle_max_periods))
    details["orbit"] = dataclasses.asdict(orbit)
    how = (f"time integration of the nonlinear collar + pads model (film tables n_film = "
           f"{options.cycle_n_film}, n_tilt = {options.cycle_n_tilt}, built at the point) "
           f"from its static state with the collar displaced by "
           f"{m_to_um(options.cycle_perturbation_m):g} µm")
    if orbit.kind == "cycle":
        return Mechanism(CYCLE, True, frequency_Hz=orbit.frequency_Hz,
                         amplitude_um=m_to_um(orbit.amplitude_m), uncertainty_Hz=0.0,
                         details={**details, "source": "time integration", "stable": True},
                         evidence=why + (how + f": settled after {orbit.periods:.0f} periods "
                                         "(a stable cycle; its hysteresis interval is not "
                                         "computed)",) + tuple(notes),
                         discriminating_test=DISCRIMINATING_TESTS[CYCLE],
                         reason="found by time integration at the point; "
                                + "; ".join(notes))
    if orbit.kind == "leaves the model":
        notes.append(f"by {how} the collar's motion grows past "
                     f"{m_to_um(orbit.amplitude_m):.3g} µm (zero-to-peak) and leaves the "
                     f"model after {s_to_ms(orbit.time_s):.3g} ms ({orbit.periods:.0f} periods: "
                     f"{orbit.stop}): a motion larger than the film tables' range, whose "
                     "amplitude this model cannot give")
    else:
        notes.append(f"by {how} the motion has not settled after {orbit.periods:.0f} periods "
                     f"(collar {m_to_um(orbit.amplitude_m):.3g} µm zero-to-peak)")
    return dataclasses.replace(absent(CYCLE, head + "; " + "; ".join(notes), why),
                               details=details)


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
