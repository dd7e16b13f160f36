"""`thrustdyn frf`: nonlinear frequency response of a case's axial model by harmonic balance.

Mirrors thrustdyn.case.case_axial_system + thrustdyn.solvers.continuation.
frequency_response: static equilibrium, linearised natural frequency, the response curve through
its folds with Floquet stability, the peak, the folds and the bi-stable intervals.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from thrustdyn.cli.common import (
    FLOW_OPTION,
    CASE_LUBRICATION_OPTION,
    CASE_INLET_LAYER_OPTION,
    FLOW_SPLIT_OPTION,
    JSON_OPTION,
    OUT_OPTION,
    STRICT_OPTION,
    case_with_options,
    check_out,
    conclude,
    emit_json,
    fixed,
    prepare_out,
    progress_enabled,
    response_film_findings,
    run_guarded,
    warnings_attrs,
)
from thrustdyn.units import n_to_kn, hz_to_rad_s, kn_to_n, m_to_um, rad_s_to_hz


def equilibrium_summary(cs) -> dict:
    """Equilibrium, films and linearised modes of a CaseSystem (JSON-able, user units).

    Parameters
    ----------
    cs : CaseSystem
        The case's axial system (``thrustdyn.case.case_axial_system``).

    Returns
    -------
    dict
        Model, static load [kN], load mode, excitation amplitude [N], shaft position [µm],
        undamped natural frequencies [Hz], modes (frequency [Hz], damping ratio, overdamped);
        when the system has them: films per bearing [µm], the linearised stiffness [N/m],
        damping [N·s/m], natural frequency [Hz] and damping ratio, housing offsets [µm].
    """
    from thrustdyn.solvers.linear import linear_modes_at
    from thrustdyn.solvers.static import static_equilibrium
    from thrustdyn.solvers.system import film_thicknesses, has_films

    from thrustdyn.case import system_design_checks

    system = cs.system
    x_eq = static_equilibrium(system)
    modes = linear_modes_at(system, x_eq)
    out = {
        "warnings": system_design_checks(system, cs.laws, x_eq),
        "model": cs.kind,
        "static_load_kN": n_to_kn(cs.static_load_N),
        "load_mode": cs.load_mode,
        "excitation_amplitude_N": cs.excitation_N,
        "shaft_position_um": float(m_to_um(x_eq[0])),
        "undamped_natural_frequency_Hz": [float(v) for v in modes.undamped_frequency_Hz],
        "modes": [{"natural_frequency_Hz": float(f), "damped_frequency_Hz": float(fd),
                   "damping_ratio": float(z), "overdamped": bool(o)}
                  for f, fd, z, o in zip(modes.natural_frequency_Hz, modes.damped_frequency_Hz,
                                         modes.damping_ratio, modes.overdamped)],
    }
    if has_films(system):
        films = film_thicknesses(system, x_eq.reshape(-1, 1))[:, 0]
        nb = films.size // 2
        out["films_um"] = {name: {"direct": float(m_to_um(films[i])),
                                  "reverse": float(m_to_um(films[nb + i]))}
                           for i, name in enumerate(cs.laws)} if nb == len(cs.laws) else None
    if hasattr(system, "linearised"):
        lin = system.linearised()
        out["stiffness_N_m"] = lin.stiffness_N_m
        out["damping_N_s_m"] = lin.damping_N_s_m
        out["linear_natural_frequency_Hz"] = lin.natural_frequency_Hz
        out["linear_damping_ratio"] = lin.damping_ratio
    if hasattr(system, "housing_offsets_m"):
        out["housing_offsets_um"] = [float(m_to_um(h)) for h in system.housing_offsets_m]
    return out


def floating_summary(case, cs) -> dict:
    """The dead band of a one-mass model floating at zero load, with the modes and the linear
    response peak with the collar resting on each face.

    Parameters
    ----------
    case : Case
        The case (rotor mass, load mode, bearings' order, excitation).
    cs : CaseSystem
        Its axial system, floating (``OneMassAxialModel.floats``).

    Returns
    -------
    dict
        ``dead_band_um`` (bearing -> [low, high] µm), ``floating_position_um`` (each collar's
        stated position: its band's centre), ``free_above_Hz`` (above it the orbit stays
        inside every band), ``faces`` (as ``thrustdyn modes`` gives them, each with
        ``response_peak``: frequency [Hz] and amplitude [µm] of the linear receptance on that
        face's law at its band edge, the other films dry), ``text`` (one sentence).
    """
    import numpy as np

    from thrustdyn.cli.modes import face_record
    from thrustdyn.models.axial.dead_band import dead_band_state
    from thrustdyn.models.axial.floating import free_band_frequency_rad_s
    from thrustdyn.solvers.linear import receptance
    from thrustdyn.studies.chain_stiffness import case_chain

    chain = case_chain(case, cs.laws, None, static_load_N=0.0)
    band = dead_band_state(chain)
    lo_w = hz_to_rad_s(case.excitation.frequency_min_Hz)
    hi_w = hz_to_rad_s(case.excitation.frequency_max_Hz)
    omega = np.linspace(lo_w, hi_w, 2001)
    faces = []
    for face in (band.faces if band is not None else ()):
        record = face_record(chain, face)
        n = face.state_m.size
        _, kx, cv = chain.internal_force(face.state_m[:, None], np.zeros((n, 1)))
        H = receptance(chain.mass_matrix, np.asarray(kx)[:, :, 0], np.asarray(cv)[:, :, 0], omega)
        X = np.abs(H[:, 0, :] @ np.asarray(chain.excitation, dtype=float))
        j = int(np.argmax(X))
        record["response_peak"] = {"frequency_Hz": rad_s_to_hz(float(omega[j])),
                                   "amplitude_um": float(m_to_um(X[j])),
                                   "at_range_end": j in (0, omega.size - 1)}
        faces.append(record)
    bands = {b: law.dead_band_um for b, law in cs.laws.items()}
    x = np.ravel(cs.system.collar_positions(np.array(cs.system.equilibrium_position_m)))
    f_free = rad_s_to_hz(free_band_frequency_rad_s(cs.system))
    text = ("the zero-load static state is a set: the collar floats in the dead bands "
            + ", ".join(f"{k} {a:.4g} µm < x < {b:.4g} µm" for k, (a, b) in bands.items())
            + "; the response is that of a free mass, A0/(m·ω²), about the stated mean position "
            "(each collar at its band's centre), neutrally stable; "
            + (f"below {f_free:.4g} Hz it strikes a face every cycle (not given here)"
               if f_free > case.excitation.frequency_min_Hz else "it reaches no face in the range")
            + "; 'dead_band.faces' gives the modes and the linear response with the collar "
            "resting on each face")
    return {"dead_band_um": bands,
            "floating_position_um": {k: float(m_to_um(v)) for k, v in zip(cs.laws, x)},
            "free_above_Hz": f_free, "faces": faces, "text": text}


def response_summary(r, dof: int = 0) -> dict:
    """Peak, folds and bi-stable intervals of a FrequencyResponse in Hz and µm.

    Parameters
    ----------
    r : FrequencyResponse
        Result of ``thrustdyn.solvers.continuation.frequency_response``.
    dof : int, optional
        Degree of freedom of the peak-to-peak and fold amplitudes.

    Returns
    -------
    dict
        Success and message, point, harmonic and sample counts, the peak (frequency [Hz],
        amplitude [µm], whether at a range end), the largest peak-to-peak [µm], the smallest
        film and margin to the table [µm], the folds (frequency [Hz], amplitude [µm], kind),
        the bi-stable intervals [Hz], whether all points are stable or folds, and the largest
        share of the highest harmonic [-].
    """
    import numpy as np

    return {
        "success": r.success,
        "message": r.message,
        "n_points": r.n_points,
        "harmonics": r.harmonics,
        "n_samples": r.n_samples,
        "peak": None if r.peak is None else {
            "frequency_Hz": rad_s_to_hz(r.peak.omega_rad_s),
            "amplitude_um": m_to_um(r.peak.amplitude_m),
            # the largest amplitude sits at an end of the range: no resonance peak inside it
            "at_range_end": bool(np.any(np.isclose(r.peak.omega_rad_s, r.omega_rad_s[[0, -1]],
                                                   rtol=1e-9, atol=0.0))),
        },
        "max_peak_to_peak_um": float(m_to_um(r.peak_to_peak_m[:, dof].max())),
        "min_film_um": float(m_to_um(r.min_film_m.min())),
        "min_margin_to_table_um": float(m_to_um(r.min_gap_m.min())),
        "folds": [{"frequency_Hz": rad_s_to_hz(f.omega_rad_s), "amplitude_um": float(m_to_um(f.amplitude_m[dof])),
                   "kind": f.kind} for f in r.folds],
        "bistable_intervals_Hz": [[rad_s_to_hz(lo), rad_s_to_hz(hi)] for lo, hi in r.bistable_intervals],
        "all_stable": bool(np.all(r.stable | r.is_fold)),
        # convergence with H: the largest share of the highest harmonic along the curve
        "max_highest_harmonic_ratio": float(np.max(r.highest_harmonic_ratio)),
    }


def bifurcation_records(bifurcations, dof: int = 0) -> list:
    """The JSON records of located bifurcations (solvers.bifurcations.Bifurcation).

    Parameters
    ----------
    bifurcations : tuple of Bifurcation
    dof : int
        DOF of the amplitude.

    Returns
    -------
    list of dict
        kind ("fold", "period-doubling", "neimark-sacker"), frequency_Hz (excitation),
        amplitude_um (zero-to-peak), multiplier [real, imag], second_frequency_Hz (a
        Neimark–Sacker point's torus frequency, else None), located (False: at a kink, the
        nearer point of the step).
    """
    import numpy as np

    return [{"kind": b.kind, "frequency_Hz": rad_s_to_hz(b.excitation_frequency_rad_s),
             "amplitude_um": float(m_to_um(b.amplitude_m[dof])),
             "multiplier": [float(np.real(b.multiplier)), float(np.imag(b.multiplier))],
             "second_frequency_Hz": (None if not np.isfinite(b.second_frequency_Hz)
                                     else float(b.second_frequency_Hz)),
             "located": bool(b.smooth)} for b in bifurcations]


def line_records(coefficients, omega_rad_s: float, subharmonic: int, dof: int = 0) -> list:
    """Spectral lines of one DOF of an HB orbit (solvers.steady_state.orbit_lines) as JSON.

    Parameters
    ----------
    coefficients : numpy.ndarray
        (2H+1, n) coefficients in the base Ω/k [m].
    omega_rad_s : float
        Ω [rad/s].
    subharmonic : int
        k.
    dof : int
        The DOF.

    Returns
    -------
    list of dict
        frequency_Hz, amplitude_um (zero-to-peak), kind, order [j, k] (f = (j/k)·Ω/2π).
    """
    from thrustdyn.solvers.steady_state import orbit_lines

    return [{"frequency_Hz": L.frequency_Hz, "amplitude_um": float(m_to_um(L.amplitude)),
             "kind": L.kind, "order": list(L.order)}
            for L in orbit_lines(coefficients[:, dof], omega_rad_s, subharmonic)]


def unstable_branch_warning(r, equilibrium: dict) -> str | None:
    """A warning when no point of the period-1 branch is stable (folds aside): the collar does
    not settle on any orbit of this response, so its amplitude and ``lines`` (those of its
    largest, unstable orbit) are not a steady state that a probe would read.

    Parameters
    ----------
    r : FrequencyResponse
        With ``stable`` and ``is_fold`` per point.
    equilibrium : dict
        :func:`equilibrium_summary` (its ``linear_damping_ratio`` is quoted when present).

    Returns
    -------
    str or None
        None when some point is stable.
    """
    import numpy as np

    if r.n_points == 0 or np.any(np.asarray(r.stable) & ~np.asarray(r.is_fold)):
        return None
    zeta = equilibrium.get("linear_damping_ratio")
    why = ("" if zeta is None else
           f" (damping ratio of the static position's linear mode {zeta:.3g})")
    return ("no orbit of the period-1 response is stable over the band" + why + ": the "
            "collar's steady state is not on this branch (a self-excited cycle, see `thrustdyn "
            "limit-cycle`, or motion found by time integration); its amplitude and lines are "
            "those of an unstable orbit")


def response_branches(system, r, dof: int = 0):
    """The period-doubled branches born at the period doublings of r, and the spectral lines of
    every branch at its largest stable response (else its largest response).

    In the axial models the collar is the shaft's DOF and the axial probe faces the collar: it
    reads the collar's axial motion (no tilt DOF), so both lists hold the same lines.

    Parameters
    ----------
    system : MechanicalSystem
    r : FrequencyResponse
    dof : int
        The collar's DOF.

    Returns
    -------
    bifurcations : tuple of Bifurcation
    branches : list of (str, PeriodicBranch)
        Label and branch of each period-2 branch.
    lines : list of dict
        Per branch: branch label, subharmonic, frequency_Hz of the orbit, stable, collar and
        probe lines.
    notes : list of str
        Branches that could not be followed.
    """
    import numpy as np

    from thrustdyn.solvers.bifurcations import period_doubled_branches, response_bifurcations

    bifs = response_bifurcations(system, r)
    branches, notes = period_doubled_branches(system, r, bifs, dof)

    def entry(label, k, W, C, stable, amp):
        pick = np.flatnonzero(stable)
        i = int(pick[np.argmax(amp[pick])]) if pick.size else int(np.argmax(amp))
        lines = line_records(C[i], float(W[i]), k, dof)
        return {"branch": label, "subharmonic": k, "frequency_Hz": rad_s_to_hz(float(W[i])),
                "stable": bool(stable[i]), "collar": lines, "probe": lines}

    lines = [entry("period-1 branch", 1, r.omega_rad_s, r.coefficients_m, r.stable,
                   r.amplitude_m[:, dof])]
    for label, br2 in branches:
        lines.append(entry(label, br2.subharmonic, br2.excitation_frequency_rad_s,
                           br2.coefficients, br2.stable, br2.amplitude_m[:, dof]))
    return bifs, branches, lines, notes


def bistable_boundary(cs, r, load_max_kN, omega_range):
    """Fold curves in the static load from the folds of r (solvers.fold_continuation.
    bistable_boundary): the bi-stable region's boundary in the (frequency, load) plane, up to
    load_max_kN (and down to 0), with its cusp, summarised in kN and Hz.

    Parameters
    ----------
    cs : CaseSystem
        The case's axial system (its system must have ``with_static_load``).
    r : FrequencyResponse
        The response at the case's static load.
    load_max_kN : float
        Largest static load of the fold curves [kN] (above the case's).
    omega_range : tuple of float
        Excitation frequency range [rad/s].

    Returns
    -------
    curves : list or None
        The fold curves (None when r has no fold).
    info : dict
        ``computed``; the cusp (static load [kN], frequency [Hz]), the load range covered
        [kN], success and message; or the reason it was not computed.

    Raises
    ------
    InputError
        If the model cannot change its static load or load_max_kN does not exceed it.
    """
    from thrustdyn.errors import InputError
    from thrustdyn.solvers.fold_continuation import bistable_boundary as fold_boundary

    if not hasattr(cs.system, "with_static_load"):
        raise InputError("bistable_load_max_kN", load_max_kN,
                         f"the {cs.kind} model cannot change its static load")
    if not r.folds:
        return None, {"computed": False, "reason": "no fold at this load"}
    if not kn_to_n(load_max_kN) > cs.static_load_N:
        raise InputError("bistable_load_max_kN", load_max_kN, "must exceed the static load")
    curves = fold_boundary(cs.system.with_static_load, cs.static_load_N, r,
                           (0.0, kn_to_n(load_max_kN)), omega_range=omega_range,
                           parameter_name="static load", parameter_units="N")
    cusps = [c.cusp for c in curves if c.cusp is not None]
    info = {"computed": True,
            "cusp": None if not cusps else {"static_load_kN": n_to_kn(cusps[0].parameter),
                                            "frequency_Hz": rad_s_to_hz(cusps[0].omega_rad_s)},
            "load_range_kN": [n_to_kn(float(min(c.parameter.min() for c in curves))),
                              n_to_kn(float(max(c.parameter.max() for c in curves)))],
            "success": all(c.success for c in curves),
            "message": "; ".join(c.message for c in curves if c.message)}
    return list(curves), info


FRF_AFT_REFINED = 5
"""Points of the frf's response whose AFT refinement is tried (largest check residual first)."""


def aft_summary(case, cs, r) -> dict:
    """Whether the response's orbits balance between their AFT samples, and the time
    integration that answers the worst point that does not.

    Each point's HB residual at 2N + 1 samples (solvers.adaptive_harmonics.resolve_response,
    at most ``FRF_AFT_REFINED`` points refined by raising H and N); where the model is one
    mass on one bearing law (a one-bearing case, the thrust on the shaft), the worst
    unresolved point's steady state by event-located time integration through the law's
    jumps (studies.collar_motion.collar_steady_state), otherwise of the case's axial system
    with its declared jump surfaces as events (solvers.event_steady_state), started on its
    HB orbit at t = 0; the response's regime is then that integration's.

    Parameters
    ----------
    case : Case
    cs : CaseSystem
    r : FrequencyResponse

    Returns
    -------
    dict
        ``tolerance``, ``check_samples``, ``max_residual``, ``unresolved_points``,
        ``unresolved_frequency_Hz``, ``refined`` (per refined point: ``frequency_Hz``,
        ``harmonics``, ``n_samples``, ``residual``, ``resolved``), ``time_integration`` (None
        or: ``frequency_Hz``, ``kind``, ``period``, ``lyapunov_exponent_1_s``,
        ``amplitude_um``, ``mean_um``, ``lines``, ``contact_intervals`` (one-mass models:
        the last forcing period's intervals on the loaded film, [start, end] as fractions of
        the period, bounded by the located band-edge events; None for several films),
        ``not_settled_reason`` (why a "not settled" state is not settled; "" for the other
        kinds, as in the nonsmooth stage) and ``method``), ``regime`` (None, or the time integration's label of the worst
        unresolved point: "period-k", "quasi-periodic", "chaotic", "not settled"),
        ``regime_method`` ("harmonic balance": the response's stability and
        bifurcations stand; "time integration": its regime is the integration's) and
        ``note``.
    """
    import numpy as np

    from thrustdyn.errors import ThrustdynError
    from thrustdyn.solvers.adaptive_harmonics import AFT_CHECK_MULTIPLE, resolve_response
    from thrustdyn.solvers.fourier import FourierBasis

    res = resolve_response(cs.system, r.omega_rad_s, r.coefficients_m, r.n_samples,
                           max_refined=FRF_AFT_REFINED)
    refined = [i for i in range(len(r.omega_rad_s))
               if res.harmonics[i] != r.harmonics or res.n_samples[i] != r.n_samples]
    out = {"tolerance": res.tol, "check_samples": AFT_CHECK_MULTIPLE * r.n_samples + 1,
           "max_residual": float(np.max(res.dense_residual)),
           "unresolved_points": int(res.unresolved.size),
           "unresolved_frequency_Hz": [rad_s_to_hz(float(r.omega_rad_s[i]))
                                       for i in res.unresolved],
           "refined": [{"frequency_Hz": rad_s_to_hz(float(r.omega_rad_s[i])),
                        "harmonics": int(res.harmonics[i]), "n_samples": int(res.n_samples[i]),
                        "residual": float(res.refined_residual[i]),
                        "resolved": bool(res.resolved[i])} for i in refined],
           "time_integration": None, "regime": None, "regime_method": "harmonic balance",
           "note": ""}
    if not res.unresolved.size:
        out["note"] = "every point balances between its AFT samples"
        return out
    i = int(res.unresolved[np.argmax(res.dense_residual[res.unresolved])])
    w, C = float(r.omega_rad_s[i]), r.coefficients_m[i]
    b = FourierBasis(r.harmonics, r.n_samples)
    u0, du0 = b.E[0] @ C, w * (b.E[0] @ (b.D @ C))
    pos = cs.system.collar_positions
    one_mass = len(cs.laws) == 1 and cs.load_mode == "shaft" and cs.kind == "one-mass"
    try:
        if one_mass:
            from thrustdyn.studies.collar_motion import collar_steady_state

            st = collar_steady_state(
                next(iter(cs.laws.values())), float(case.rotor.mass_kg),
                float(cs.static_load_N), float(cs.excitation_N), w, float(pos(u0)[0, 0]),
                transient_periods=40, section_periods=16, lyapunov_periods=10, rtol=1e-7,
                start_velocity_m_s=float(pos(du0)[0, 0] - pos(0.0 * du0)[0, 0]))
            method = "one mass on its bearing law (studies.collar_motion)"
            offset = 0.0
            contact = [list(c) for c in st.contact_intervals]
        else:
            from thrustdyn.solvers.event_steady_state import event_steady_state

            n = int(cs.system.n_dof)
            base = float(pos(np.zeros(n))[0, 0])
            collar = np.array([float(pos(e)[0, 0]) - base for e in np.eye(n)])  # affine map
            st = event_steady_state(cs.system, w, u0, du0, output=collar,
                                    transient_periods=40, section_periods=16,
                                    lyapunov_periods=10, rtol=1e-7)
            method = ("the case's axial system, its declared jump surfaces as events "
                      "(solvers.event_steady_state)")
            offset = base
            contact = None  # several films: no one loaded film to be on
    except ThrustdynError as error:
        out["note"] = f"time integration failed: {str(error).splitlines()[0]}"
        return out
    s = st.state
    out["time_integration"] = {
        "frequency_Hz": rad_s_to_hz(w), "kind": s.kind, "period": int(s.period),
        "lyapunov_exponent_1_s": (float(s.lyapunov_exponent) if np.isfinite(s.lyapunov_exponent)
                                  else None),
        "amplitude_um": float(m_to_um(st.amplitude_m)),
        "mean_um": float(m_to_um(st.mean_m + offset)),
        "lines": [{"frequency_Hz": float(L.frequency_Hz), "amplitude_um": float(m_to_um(
            L.amplitude)), "kind": L.kind} for L in s.lines],
        "contact_intervals": contact,
        "not_settled_reason": str(s.reason),
        "method": method}
    from thrustdyn.solvers.event_steady_state import steady_state_regime

    out["regime"] = steady_state_regime(s)
    out["regime_method"] = "time integration"
    out["note"] = ("the worst unresolved point integrated in time through the law's jumps "
                   "(events), started on its HB orbit; the response's regime there is the time "
                   "integration's")
    return out


def run_frf(case_name, load_kN, f_min_Hz, f_max_Hz, harmonics, amplitude_N, positions, isothermal,
            workers, json_output, out, bistable_load_max_kN=None, flow_l_min=None,
            flow_split_direct=None, lubrication=None, inlet_layer=None):
    """Nonlinear frequency response of a case's axial model (HB + continuation + stability).

    Parameters
    ----------
    case_name : str
        Built-in case name or TOML path.
    load_kN : float or None
        Static axial load [kN] (None: the case's).
    f_min_Hz, f_max_Hz : float or None
        Excitation frequency range [Hz] (None: the case's).
    harmonics : int or None
        Harmonic order H (None: the case's).
    amplitude_N : float or None
        Excitation amplitude A0 [N] (None: the case's).
    positions : int
        Collar positions of the bearing curves.
    isothermal : bool or None
        Isothermal pad films (None: the case's pad solver setting).
    workers : int or None
        Processes for the bearing curves.
    json_output : bool
        Print the summary as JSON (else text).
    out : Path or None
        Folder for frf.nc, the figures and the fold curves.
    bistable_load_max_kN : float, optional
        Also trace the folds in the static load up to this value [kN].
    flow_l_min : float, optional
        Oil supply of each bearing [l/min], split between its sides by
        ``flow_split_direct`` (None: the case's).
    flow_split_direct : float, optional
        Share of each bearing's supply fed to its direct side, in (0, 1) (None: the case's).
    lubrication : {"directed", "flooded-housing"}, optional
        How each bearing's supply reaches its pads (None: the case's).
    inlet_layer : {"uniform-thickness", "film-fraction"}, optional
        Each bearing's inlet layer of a directed supply (``thrustdyn.pad.supply``; None: the
        case's).

    Returns
    -------
    dict
        ``case``, ``equilibrium`` (:func:`equilibrium_summary`), ``response``
        (:func:`response_summary`), ``bistable_boundary`` when asked, ``netcdf`` when written.

    Raises
    ------
    InputError
        If f_max_Hz does not exceed f_min_Hz.
    """
    from thrustdyn.errors import InputError
    from thrustdyn.case import case_with_flow, load_case
    from thrustdyn.case import case_axial_system
    from thrustdyn.models.axial.floating import axial_frequency_response

    case = case_with_options(case_with_flow(load_case(case_name), flow_l_min, flow_split_direct, lubrication,
                                                     inlet_layer), {
        "--load-kN": ("operating.static_load_kN", load_kN),
        "--amplitude-N": ("excitation.amplitude_N", amplitude_N),
        "--f-min-Hz": ("excitation.frequency_min_Hz", f_min_Hz),
        "--f-max-Hz": ("excitation.frequency_max_Hz", f_max_Hz),
        "--harmonics": ("excitation.harmonics", harmonics)})
    f_lo = case.excitation.frequency_min_Hz if f_min_Hz is None else f_min_Hz
    f_hi = case.excitation.frequency_max_Hz if f_max_Hz is None else f_max_Hz
    if not f_hi > f_lo:
        raise InputError("f_max_Hz", f_hi, f"must exceed f_min_Hz = {f_lo}")
    H = case.excitation.harmonics if harmonics is None else harmonics
    check_out(out)
    cs = case_axial_system(case, static_load_kN=load_kN, excitation_N=amplitude_N,
                           n_positions=positions, isothermal=isothermal, workers=workers,
                           progress=progress_enabled(json_output), floating=True)
    summary = {"case": case.name, "equilibrium": equilibrium_summary(cs)}
    floats = bool(getattr(cs.system, "floats", False))
    r = axial_frequency_response(cs.system, (hz_to_rad_s(f_lo), hz_to_rad_s(f_hi)), H,
                                 ds_max=0.1)
    summary["response"] = response_summary(r)
    summary["dead_band"] = floating_summary(case, cs) if floats else None
    if floats:  # the exact free-mass orbit: one line, no bifurcation (module floating)
        bifs, sub_branches, branch_notes = (), [], []
        lines = [{"branch": "period-1 branch (floating in the dead band)", "subharmonic": 1,
                  "frequency_Hz": rad_s_to_hz(float(r.omega_rad_s[0])), "stable": False,
                  "collar": line_records(r.coefficients_m[0], float(r.omega_rad_s[0]), 1, 0)}]
        lines[0]["probe"] = lines[0]["collar"]
        summary["equilibrium"]["warnings"].append(summary["dead_band"]["text"])
    else:
        bifs, sub_branches, lines, branch_notes = response_branches(cs.system, r)
    summary["bifurcations"] = bifurcation_records(bifs)
    summary["lines"] = lines
    summary["aft"] = None if floats else aft_summary(case, cs, r)
    if branch_notes:
        summary["response"]["message"] = "; ".join(
            [m for m in (summary["response"]["message"],) if m] + branch_notes)
    summary["warnings"] = summary["equilibrium"].pop("warnings") + response_film_findings(
        float(r.min_film_m.min()), "frequency response")
    if not floats:
        unstable = unstable_branch_warning(r, summary["equilibrium"])
        if unstable:
            summary["warnings"].append(unstable)
    aft = summary["aft"]
    if aft and aft["unresolved_points"]:
        summary["warnings"].append(
            f"{aft['unresolved_points']} of {r.n_points} HB points do not balance between "
            f"their AFT samples (residual up to {aft['max_residual']:.2g} at "
            f"{aft['check_samples']} samples, tolerance {aft['tolerance']:g}): their orbits "
            f"cross a jump of the law; {aft['note']}")
    fold_curves = None
    if bistable_load_max_kN is not None:
        fold_curves, summary["bistable_boundary"] = bistable_boundary(
            cs, r, bistable_load_max_kN, (hz_to_rad_s(f_lo), hz_to_rad_s(f_hi)))
    if out is not None:
        from thrustdyn.netcdf import save_dataset
        from thrustdyn.plots.response import plot_frequency_response, plot_min_film
        from thrustdyn.plots.save import save_figure

        out = prepare_out(out)
        ds = r.to_dataset()
        ds.attrs.update(case=case.name, static_load_N=cs.static_load_N,
                        excitation_N=cs.excitation_N, load_mode=cs.load_mode, model=cs.kind,
                        **warnings_attrs(summary["warnings"]))
        summary["netcdf"] = str(save_dataset(ds, out / "frf.nc"))
        title = f"{case.name}: {n_to_kn(cs.static_load_N):g} kN, A0 = {cs.excitation_N:g} N, H = {H}"
        if floats:
            title += "\nfloating in the dead band: a free mass, neutrally stable (dashed)"
        extra = {"bifurcations": bifs, "subharmonic_branches": sub_branches}
        for name, fig in {"frf_amplitude.png": plot_frequency_response(r, title=title, **extra),
                          "frf_peak_to_peak.png": plot_frequency_response(
                              r, title=title, quantity="peak_to_peak", **extra),
                          "frf_min_film.png": plot_min_film(r, title=title)}.items():
            save_figure(fig, out / name, dpi=120)
        if fold_curves:
            from thrustdyn.plots.response import plot_fold_curve

            for k, c in enumerate(fold_curves):
                save_dataset(c.to_dataset(), out / f"fold_curve_{k}.nc")
                fig = plot_fold_curve(c, parameter_scale=1e-3, parameter_label="Static load [kN]",
                                      title=f"{case.name}: bi-stable boundary")
                save_figure(fig, out / f"bistable_boundary_{k}.png", dpi=120)
    if json_output:
        emit_json(summary)
    else:
        eq, rs = summary["equilibrium"], summary["response"]
        typer.echo(f"{case.name}: static load {eq['static_load_kN']:g} kN ({eq['load_mode']}), "
                   f"shaft at {fixed(eq['shaft_position_um'], 3)} µm")
        typer.echo("undamped natural frequencies: " + ", ".join(
            f"{f:.2f} Hz" for f in eq["undamped_natural_frequency_Hz"]))
        if "linear_damping_ratio" in eq:
            typer.echo(f"linearised damping ratio c/(2√(km)) = {eq['linear_damping_ratio']:.3f}")
        typer.echo("modes (natural frequency f_n = |λ|/2π, damped f_d = Im λ/2π): " + ", ".join(
            f"f_n {m['natural_frequency_Hz']:.2f} Hz, f_d {m['damped_frequency_Hz']:.2f} Hz "
            f"(ζ = {m['damping_ratio']:.3f}"
            + (", overdamped)" if m["overdamped"] else ")") for m in eq["modes"]))
        if rs["peak"]:
            edge = " (range end)" if rs["peak"]["at_range_end"] else ""
            typer.echo(f"peak {rs['peak']['amplitude_um']:.3f} µm (0-pk) at {rs['peak']['frequency_Hz']:.3f} Hz{edge}; "
                       f"min film {rs['min_film_um']:.2f} µm; {rs['n_points']} points")
        for f in rs["folds"]:
            typer.echo(f"fold ({f['kind']}) at {f['frequency_Hz']:.4f} Hz, {f['amplitude_um']:.3f} µm")
        for lo, hi in rs["bistable_intervals_Hz"]:
            typer.echo(f"bi-stable {lo:.4f} – {hi:.4f} Hz")
        for b in summary["bifurcations"]:
            if b["kind"] == "fold":
                continue  # listed above with its jump
            mu = complex(*b["multiplier"])
            extra = (f", second frequency {b['second_frequency_Hz']:.3f} Hz"
                     if b["second_frequency_Hz"] is not None else "")
            typer.echo(f"{b['kind']} at {b['frequency_Hz']:.4f} Hz, {b['amplitude_um']:.3f} µm "
                       f"(multiplier {mu.real:.3f}{mu.imag:+.3f}i{extra})")
        for entry in summary["lines"]:
            top = ", ".join(f"{L['frequency_Hz']:.2f} Hz {L['amplitude_um']:.3g} µm ({L['kind']})"
                            for L in entry["collar"][:4])
            typer.echo(f"lines of the {entry['branch']} at {entry['frequency_Hz']:.2f} Hz "
                       f"(collar = probe): {top}")
        for face in (summary["dead_band"] or {}).get("faces", []):
            peak = face["response_peak"]
            typer.echo(f"collar resting on the {face['face']} face of {face['bearing']} "
                       f"(x = {face['position_um']:.2f} µm, film stiffness "
                       f"{face['film_stiffness_N_m']:.4g} N/m): undamped "
                       + ", ".join(f"{f:.2f}" for f in face["undamped_frequency_Hz"])
                       + f" Hz; linear response peak {peak['amplitude_um']:.3g} µm at "
                       f"{peak['frequency_Hz']:.2f} Hz")
        if not rs["success"]:
            typer.echo(f"warning: branch incomplete: {rs['message']}", err=True)
        bb = summary.get("bistable_boundary")
        if bb is not None:
            if not bb["computed"]:
                typer.echo(f"bi-stable boundary: not computed ({bb['reason']})")
            elif bb["cusp"]:
                typer.echo(f"bi-stable region closes at {bb['cusp']['static_load_kN']:.4g} kN "
                           f"({bb['cusp']['frequency_Hz']:.3f} Hz)")
    return summary


def register(app: typer.Typer) -> None:
    """Add the ``frf`` command to the application.

    Parameters
    ----------
    app : typer.Typer
        The thrustdyn CLI application.
    """
    @app.command("frf")
    def frf(
        case: str = typer.Option("decamillo-rig", "--case", help="Built-in case name or TOML path."),
        load_kN: Optional[float] = typer.Option(None, "--load-kN", help="Static axial load [kN]."),
        f_min_Hz: Optional[float] = typer.Option(None, "--f-min-Hz", help="Lowest excitation frequency [Hz]."),
        f_max_Hz: Optional[float] = typer.Option(None, "--f-max-Hz", help="Highest excitation frequency [Hz]."),
        harmonics: Optional[int] = typer.Option(None, "--harmonics", help="Harmonic order H (case default 7)."),
        amplitude_N: Optional[float] = typer.Option(None, "--amplitude-N", help="Excitation amplitude A0 [N]."),
        positions: int = typer.Option(41, "--positions", help="Collar positions of the bearing curves."),
        isothermal: bool = typer.Option(False, "--isothermal", help="Isothermal pad films (fast)."),
        workers: Optional[int] = typer.Option(None, "--workers", help="Processes for the bearing curves."),
        bistable_load_max_kN: Optional[float] = typer.Option(
            None, "--bistable-load-max-kN",
            help="Also trace the folds in the static load up to this value [kN]: the boundary "
                 "of the bi-stable region in the (frequency, load) plane and its cusp."),
        flow_l_min: Optional[float] = FLOW_OPTION,
        flow_split_direct: Optional[float] = FLOW_SPLIT_OPTION,
        lubrication: Optional[str] = CASE_LUBRICATION_OPTION,
        inlet_layer: Optional[str] = CASE_INLET_LAYER_OPTION,
        json_output: bool = JSON_OPTION,
        out: Optional[Path] = OUT_OPTION,
        strict: bool = STRICT_OPTION,
    ):
        """Frequency response (HB + continuation + stability) of the case's axial model."""
        result = run_guarded(run_frf, case, load_kN, f_min_Hz, f_max_Hz, harmonics, amplitude_N, positions,
                    isothermal or None, workers, json_output, out, bistable_load_max_kN,
                             flow_l_min=flow_l_min,
                             flow_split_direct=flow_split_direct, lubrication=lubrication,
                             inlet_layer=inlet_layer)
        conclude(result["warnings"], strict)
