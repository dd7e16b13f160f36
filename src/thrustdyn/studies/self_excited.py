"""Self-excited axial vibration of the collar and its pads: Hopf points and limit cycles along
one static parameter, on the nonlinear collar + pads model (models/pad_stability/collar_pads.py).

The parameter p is one of :data:`PARAMETERS` (user units). For load, clearance and the pivot
tilt damping the film tables do not change (they depend on the pad's state, not on how it is
loaded): one table set, built at the start value's static state, serves every p (its frozen
temperature field is the start value's: stated assumption). Flow, inlet temperature and speed
change the films themselves: the bearing, its static state and the tables are rebuilt at each
p (cached per value; about 6 s of CPU each). Rebuilt tables are continuous in p only to their
accuracy (their dry nodes and node states move with p), so the cycles along these parameters
are continued on the tables built at nodes in p and interpolated linearly between them
(solvers.interpolated_family; nodes about each Hopf point, :func:`node_step_within_tables`),
the blend checked against tables built between two nodes (:func:`interpolation_check`).

Hopf points: solvers.hopf.hopf_points on ``system_at(p)`` (located to ``tol`` in p, ℓ₁ and the
criticality). Limit cycles: solvers.limit_cycle.limit_cycle_branch from each Hopf point
(autonomous HB, phase condition, Floquet stability, folds). The axial probe is the collar's
axial DOF: amplitude (max − min)/2 and the harmonic amplitudes |Q_k| at k·f.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.units import hz_to_rad_s, kn_to_n, um_to_m

PARAMETERS = {
    "load-kN": "net static thrust [kN]",
    "clearance-um": "total axial float [µm]",
    "pivot-damping-N-m-s-rad": "viscous pivot damping of the pad tilts [N·m·s/rad]",
    "flow-l-min": "oil supply of the bearing [l/min] (tables rebuilt per value)",
    "inlet-C": "oil inlet temperature [°C] (tables rebuilt per value)",
    "speed-rpm": "shaft speed [rpm] (tables rebuilt per value)",
}
"""The parameters a Hopf scan may vary (name as in ``--vary NAME:lo:hi``)."""

NONNEGATIVE = ("pivot-damping-N-m-s-rad", "flow-l-min", "clearance-um", "speed-rpm")
"""Parameters whose range may not go below zero."""

SHARED_TABLES = ("load-kN", "clearance-um", "pivot-damping-N-m-s-rad")
"""Parameters along which one film table set serves every value."""


def parse_vary(spec: str) -> tuple[str, float, float]:
    """(name, lo, hi) of ``NAME:lo:hi``.

    Parameters
    ----------
    spec : str
        ``NAME:lo:hi``, NAME one of :data:`PARAMETERS` (in that parameter's user unit).

    Returns
    -------
    tuple of (str, float, float)
        The parameter's name and the range's two ends.

    Raises
    ------
    InputError
        For an unknown name or values that are not two finite increasing numbers.
    """
    parts = str(spec).split(":")
    if len(parts) != 3 or parts[0] not in PARAMETERS:
        raise InputError("--vary", spec, f"must be NAME:lo:hi with NAME one of {list(PARAMETERS)}")
    try:
        lo, hi = float(parts[1]), float(parts[2])
    except ValueError:
        raise InputError("--vary", spec, "lo and hi must be numbers") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise InputError("--vary", spec, "needs finite lo < hi")
    return parts[0], lo, hi


@dataclasses.dataclass(frozen=True)
class BaseInputs:
    """The operating point every p varies one field of (user units, as the CLI's options).

    Attributes
    ----------
    bearing : str
        Named pad set (both sides).
    clearance_um, flow_l_min, load_kN, inlet_C, speed_rpm : float
        Float [µm], supply [l/min] (None: flooded), thrust [kN], inlet [°C], speed [rpm].
    lubrication : str or None
        'directed' or 'flooded-housing' (None: the parameter set's).
    inlet_layer : str or None
        'uniform-thickness' or 'film-fraction', the inlet layer of a directed supply (None:
        the library's, ``thrustdyn.pad.DEFAULT_INLET_LAYER``).
    pivot_damping_N_m_s_rad, pivot_friction_arm_m, friction_rate_rad_s : float
        Pivot dissipation (collar_pads.PivotDissipation).
    rotor_mass_kg : float
        Axial rotor mass [kg].
    n_r, n_theta : int
        Pad grid.
    lubricant : str
        Named oil.
    meniscus_lag_scale : float or None
        With a value, the nonlinear model carries each starved pad's inlet fill as a
        first-order state lagged by τ = scale·2(2π/N − φ_w)/Ω
        (collar_pads.collar_pads_system); None: the quasi-static fill.
    """

    bearing: str = "decamillo-2"
    clearance_um: float = 600.0
    flow_l_min: float | None = None
    load_kN: float = 2.0
    inlet_C: float = 55.0
    speed_rpm: float = 14000.0
    lubrication: str | None = None
    inlet_layer: str | None = None
    pivot_damping_N_m_s_rad: float = 0.0
    pivot_friction_arm_m: float = 0.0
    friction_rate_rad_s: float = 1.0e-3
    rotor_mass_kg: float = 213.0
    n_r: int = 21
    n_theta: int = 31
    lubricant: str = "ISO VG32"
    meniscus_lag_scale: float | None = None

    _FIELDS = {"load-kN": "load_kN", "clearance-um": "clearance_um",
               "pivot-damping-N-m-s-rad": "pivot_damping_N_m_s_rad", "flow-l-min": "flow_l_min",
               "inlet-C": "inlet_C", "speed-rpm": "speed_rpm"}

    def value(self, parameter: str) -> float:
        """The start value of a parameter (the base input it varies)."""
        v = getattr(self, self._FIELDS[parameter])
        if v is None:
            raise InputError("--vary", parameter, "the base case has no value for it (give "
                             "--flow-l-min to vary the flow)")
        return float(v)

    def with_value(self, parameter: str, value: float) -> "BaseInputs":
        return dataclasses.replace(self, **{self._FIELDS[parameter]: float(value)})


def build(inputs: BaseInputs):
    """(bearing, pad_stability result) of the base inputs (the linear model's static state).

    Parameters
    ----------
    inputs : BaseInputs
        The operating point and the pad grid.

    Returns
    -------
    tuple
        The bearing and its linear pad-stability result.
    """
    from thrustdyn.case import build_bearing
    from thrustdyn.models.pad_stability import pad_stability
    from thrustdyn.pad import PadSolverOptions

    options = PadSolverOptions(n_r=inputs.n_r, n_theta=inputs.n_theta)
    extra = {} if inputs.lubrication is None else {"lubrication": inputs.lubrication}
    extra |= {} if inputs.inlet_layer is None else {"inlet_layer": inputs.inlet_layer}
    bearing = build_bearing(inputs.bearing, clearance_um=inputs.clearance_um,
                            speed_rpm=inputs.speed_rpm, inlet_temperature_C=inputs.inlet_C,
                            lubricant=inputs.lubricant, pad_options=options,
                            flow_l_min=inputs.flow_l_min,
                            flow_split_direct=0.5, **extra)
    result = pad_stability(bearing, rotor_mass_kg=inputs.rotor_mass_kg,
                           load_N=kn_to_n(inputs.load_kN),
                           tilt_damping_N_m_s_rad=inputs.pivot_damping_N_m_s_rad)
    return bearing, result


def _dissipation(inputs: BaseInputs):
    from thrustdyn.models.pad_stability.collar_pads import PivotDissipation

    return PivotDissipation(tilt_damping_N_m_s_rad=inputs.pivot_damping_N_m_s_rad,
                            friction_arm_m=inputs.pivot_friction_arm_m,
                            friction_rate_rad_s=inputs.friction_rate_rad_s)


def _table_extent(inputs, parameter, op, n_film, parameter_range):
    """Film ranges, tilt spans and film node count of shared tables that hold the static
    states at both ends of a load or clearance range (those that exist), with the default
    margins about them (±12 % of the film, 0.1 of the tilt) and the default node spacing."""
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.models.pad_stability.film_table import free_tilt_slope

    if parameter_range is None or parameter not in ("load-kN", "clearance-um"):
        return None, None, n_film
    ends = [op]
    for value in parameter_range:
        try:
            ends.append(build(inputs.with_value(parameter, value))[1].operating_point)
        except ThrustdynError:
            continue  # no static state there: the scan reports where it ends
    films, spans, cells = {}, {}, []
    for k, st in enumerate(op.sides):
        h0 = st.film_m
        slope = free_tilt_slope(st.K)
        a0, b0 = st.solution.pitch_rad, st.solution.roll_rad
        hs = [e.sides[k].film_m for e in ends]
        off = [max(abs(e.sides[k].solution.pitch_rad - a0 - slope[0] * (e.sides[k].film_m - h0)),
                   abs(e.sides[k].solution.roll_rad - b0 - slope[1] * (e.sides[k].film_m - h0)))
               for e in ends]
        half = max(h0 - min(hs), max(hs) - h0) + 0.12 * h0
        films[st.side] = (h0 - half, h0 + half)
        span = max(0.1 * max(abs(a0), abs(b0)), 1.3 * max(off))
        spans[st.side] = (span, span)
        cells.append(half / (0.12 * h0) * (n_film - 1) / 2)
    n = int(2 * np.ceil(max(cells)) + 1)
    return films, spans, n


def system_factory(inputs: BaseInputs, parameter: str, *, n_film: int = 9,
                   n_tilt: int = 7, parameter_range=None) -> Callable[[float], object]:
    """``system_at(p)``: the nonlinear collar + pads system at the value p of ``parameter``.

    Parameters
    ----------
    inputs : BaseInputs
        The base operating point (p's start value among them).
    parameter : str
        A key of :data:`PARAMETERS`.
    n_film, n_tilt : int
        Film table nodes (n_film: per ±12 % of the film; more for a wider range).
    parameter_range : (float, float), optional
        For load and clearance: the shared tables are widened to hold the static states at
        both ends (those that exist), at the same film node spacing.

    Returns
    -------
    callable
        p [user units] -> CollarPadsSystem (cached per value).
    """
    from thrustdyn.models.pad_stability.collar_pads import collar_pads_system

    if parameter not in PARAMETERS:
        raise InputError("parameter", parameter, f"must be one of {list(PARAMETERS)}")
    _dissipation(inputs)
    cache: dict[float, object] = {}
    if parameter in SHARED_TABLES:
        bearing, result = build(inputs)
        op = result.operating_point
        films, spans, n_film = _table_extent(inputs, parameter, op, n_film, parameter_range)
        base = collar_pads_system(bearing, op, rotor_mass_kg=inputs.rotor_mass_kg,
                                  pad_sets=result.system.pad_sets,
                                  dissipation=_dissipation(inputs), n_film=n_film, n_tilt=n_tilt,
                                  film_range_m=films, tilt_span_rad=spans,
                                  meniscus_lag_scale=inputs.meniscus_lag_scale)
        tables = tuple(s.table for s in base.sides)

        def system_at(p: float):
            p = float(p)
            if p not in cache:
                if len(cache) > 64:
                    cache.clear()
                damping = parameter == "pivot-damping-N-m-s-rad"
                local = inputs.with_value(parameter, 0.0 if damping else p)
                cache[p] = collar_pads_system(
                    bearing, op, rotor_mass_kg=inputs.rotor_mass_kg,
                    pad_sets=result.system.pad_sets, load_N=kn_to_n(local.load_kN),
                    clearance_m=um_to_m(local.clearance_um), dissipation=_dissipation(local),
                    tables=tables, added_tilt_damping_N_m_s_rad=p if damping else 0.0,
                    meniscus_lag_scale=inputs.meniscus_lag_scale)
            return cache[p]
    else:
        def system_at(p: float):
            p = float(p)
            if p not in cache:
                if len(cache) > 32:
                    cache.clear()
                local = inputs.with_value(parameter, p)
                bearing, result = build(local)
                cache[p] = collar_pads_system(
                    bearing, result.operating_point, rotor_mass_kg=inputs.rotor_mass_kg,
                    pad_sets=result.system.pad_sets, dissipation=_dissipation(local),
                    n_film=n_film, n_tilt=n_tilt, meniscus_lag_scale=inputs.meniscus_lag_scale)
            return cache[p]
    return system_at


@dataclasses.dataclass(frozen=True, eq=False)
class SelfExcitedResult:
    """Hopf points and limit-cycle branches along one parameter.

    Attributes
    ----------
    parameter : str
        Name (``load-kN``, ...).
    scan : HopfScan
        The static state's critical growth rate along p and the Hopf points.
    branches : tuple of LimitCycleBranch
        One per Hopf point (the collar axial DOF 0 is the axial probe).
    linear_frequency_Hz : float
        The start value's least damped mode by the linear pad-stability model [Hz].
    linear_damping_ratio : float
        Its ζ.
    model_frequency_Hz, model_damping_ratio : float
        The same mode from the nonlinear model's Jacobian at its static state (the modal
        engine, solvers.linear).
    table_use : tuple of numpy.ndarray
        Per branch, per point: the largest pad tilt offset over the cycle in units of the
        film tables' half span (> 1: the cycle leaves the tables, outside their validity).
    warnings : tuple of str
        Validity warnings (cycles outside the tables, branch messages, Hopf points or a
        start value where the tables and the linear model disagree).
    linear_at_hopf : tuple of (float, float)
        Per Hopf point, (damped frequency [Hz], ζ) of the linear pad-stability model's least
        damped mode at p_c with its own static THD state: the check of the point against a
        model without film tables (:data:`HOPF_CHECK_ZETA`, :data:`HOPF_CHECK_FREQUENCY`).
    interpolation : tuple of dict
        Along flow, inlet temperature and speed (tables rebuilt per value), per branch: the
        family the cycles were continued on, interpolated in p between tables built at nodes
        (solvers.interpolated_family): {"node_step", "nodes" (those built), "check_value",
        "blend_frequency_Hz", "blend_damping_ratio", "built_frequency_Hz",
        "built_damping_ratio"} (the least damped mode of the blend and of tables built at
        the middle of the interval next to the Hopf point on the branch's side). Empty on
        shared tables.
    """

    parameter: str
    scan: object
    branches: tuple
    linear_frequency_Hz: float
    linear_damping_ratio: float
    model_frequency_Hz: float
    model_damping_ratio: float
    table_use: tuple = ()
    warnings: tuple = ()
    linear_at_hopf: tuple = ()
    interpolation: tuple = ()

    def to_dict(self) -> dict:
        """{"hopf": [{"value", "frequency_Hz", "criticality", ...}], "branch": [{"value",
        "frequency_Hz", "amplitude_um", "stable"}], ...} (the CLI's JSON)."""
        from thrustdyn.units import m_to_um

        branch = []
        for i, b in enumerate(self.branches):
            spectrum = b.harmonic_amplitudes_m(0)
            for j, rec in enumerate(b.as_records(0)):
                branch.append({"value": rec["value"], "frequency_Hz": rec["frequency_Hz"],
                               "amplitude_um": float(m_to_um(rec["amplitude_m"])),
                               "stable": rec["stable"], "hopf": i,
                               "harmonics_um": [float(m_to_um(a)) for a in spectrum[j]],
                               "table_use": float(self.table_use[i][j])
                               if i < len(self.table_use) else None})
        return {"parameter": self.parameter,
                "scanned_range": list(self.scan.scanned_range),
                "scan_ends": [{"last_value": e.last_value, "failed_value": e.failed_value,
                               "reason": e.reason} for e in self.scan.ends],
                "hopf": [{**h.as_record(), "tolerance": float(h.tolerance),
                          "lyapunov_error": float(h.lyapunov_error),
                          "residual_1_s": float(h.residual_1_s),
                          **({"linear_frequency_Hz": self.linear_at_hopf[i][0],
                              "linear_damping_ratio": self.linear_at_hopf[i][1]}
                             if i < len(self.linear_at_hopf) else {})}
                         for i, h in enumerate(self.scan.points)],
                "branch": branch,
                "folds": [{"value": f.value, "frequency_Hz": f.frequency_Hz,
                           "amplitude_um": float(m_to_um(f.amplitude_m[0]))}
                          for b in self.branches for f in b.folds],
                "hysteresis": [list(iv) for b in self.branches for iv in b.hysteresis_intervals],
                "linear": {"frequency_Hz": self.linear_frequency_Hz,
                           "damping_ratio": self.linear_damping_ratio},
                "model_linear": {"frequency_Hz": self.model_frequency_Hz,
                                 "damping_ratio": self.model_damping_ratio},
                "branch_messages": [b.message for b in self.branches],
                "model_warnings": list(self.warnings),
                "interpolation": [dict(i) for i in self.interpolation]}


HOPF_CHECK_ZETA = 0.01
"""Largest |ζ| of the linear model's least damped mode at a Hopf point of the nonlinear model
for the two to agree (tables about the point's own state reproduce the linear model to 10⁻⁴
in ζ and 0.03 % in frequency: README, model checks)."""

HOPF_CHECK_FREQUENCY = 0.02
"""Largest relative difference of that mode's frequency from the Hopf frequency."""


def check_against_linear(frequency_Hz: float, damping_ratio: float, linear) -> str | None:
    """Why the nonlinear model's mode (frequency, ζ) and the linear model's least damped mode
    disagree beyond :data:`HOPF_CHECK_ZETA` and :data:`HOPF_CHECK_FREQUENCY`, or None.

    Parameters
    ----------
    frequency_Hz, damping_ratio : float
        The nonlinear model's mode [Hz], [1].
    linear : tuple of (float, float)
        The linear model's least damped mode (frequency [Hz], ζ).

    Returns
    -------
    str or None
        The disagreement in words, None when they agree.
    """
    f, z = linear
    if (abs(z - damping_ratio) <= HOPF_CHECK_ZETA
            and abs(f - frequency_Hz) <= HOPF_CHECK_FREQUENCY * frequency_Hz):
        return None
    return (f"the linear pad-stability model (its own static THD state) has its least damped "
            f"mode at {f:.4g} Hz, ζ = {z:+.3g}, the film tables {frequency_Hz:.4g} Hz, "
            f"ζ = {damping_ratio:+.3g}")


def least_damped_of(system, x=None) -> tuple[float, float]:
    """(damped frequency [Hz], ζ) of the least damped underdamped mode of a system at its static
    state (solvers.static, solvers.linear).

    Parameters
    ----------
    system : MechanicalSystem
        The system.
    x : numpy.ndarray, optional
        A start of the static solve [SI units of the DOFs]; the system's own by default.

    Returns
    -------
    tuple of (float, float)
        The damped frequency [Hz] and the damping ratio [1].
    """
    from thrustdyn.solvers.linear import least_damped_index, linear_modes_at
    from thrustdyn.solvers.static import solve_static

    x = solve_static(system, x).x
    m = linear_modes_at(system, x)
    under = np.flatnonzero(~m.overdamped & (m.damped_frequency_Hz > 0))
    i = under[least_damped_index(m.damping_ratio[under], m.natural_frequency_Hz[under])]
    return float(m.damped_frequency_Hz[i]), float(m.damping_ratio[i])


def self_excited_analysis(inputs: BaseInputs, parameter: str, lo: float, hi: float, *,
                          n_steps: int = 10, harmonics: int = 5, max_points: int = 60,
                          tol: float | None = None, n_film: int = 9, n_tilt: int = 7,
                          stability: bool = True, ds: float = 0.5,
                          ds_max: float = 4.0, node_step: float | None = None
                          ) -> SelfExcitedResult:
    """Hopf points along p in [lo, hi] and the limit cycles from each (module docstring).

    Parameters
    ----------
    inputs : BaseInputs
        Base operating point; its value of ``parameter`` is the start and must lie in
        [lo, hi].
    parameter : str
        A key of :data:`PARAMETERS`.
    lo, hi : float
        Range [user units].
    n_steps : int
        Scan intervals.
    harmonics : int
        HB order H.
    max_points : int
        Points per branch.
    tol : float, optional
        Tolerance on p of each Hopf point (default 10⁻⁶·(hi − lo)).
    n_film, n_tilt : int
        Film table nodes.
    stability : bool
        Floquet stability of the cycles.
    ds, ds_max : float
        First and largest arclength step (solvers.limit_cycle.limit_cycle_branch; the
        coefficients scaled by AMPLITUDE_SCALE_M, ω by ω₀, p by hi − lo).
    node_step : float, optional
        Along flow, inlet temperature and speed: the largest spacing of the tables' nodes the
        cycles are continued on, interpolated between (:func:`interpolation_nodes`; default
        (hi − lo)/(2·n_steps)), halved until the static state moves by at most half the
        tables' span from one node to the next (:func:`node_step_within_tables`)
        [parameter units].

    Returns
    -------
    SelfExcitedResult

    Raises
    ------
    InputError
        For a range that does not bracket the start value (naming the parameter).
    ConvergenceError
        A Hopf point that cannot be located (with its residual |Re λ|), or no static state at
        the start value. Along flow, inlet temperature and speed (tables rebuilt per value)
        a point is located when |Re λ| ≤ HOPF_CHECK_ZETA·ω₀ at the start value's frequency
        (the model is continuous in p only to its tables' accuracy; the default 10⁻⁶·ω₀ on
        shared tables). Where the static state cannot be followed further the scan ends
        (``scan.ends``, one warning each) and the cycles are continued only inside it.
    """
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.solvers.hopf import check_parameter_range, hopf_points
    from thrustdyn.solvers.interpolated_family import InterpolatedFamily
    from thrustdyn.solvers.limit_cycle import limit_cycle_branch
    from thrustdyn.solvers.static import solve_static

    start = inputs.value(parameter)
    if node_step is not None and not (math.isfinite(node_step) and node_step > 0):
        raise InputError("node_step", node_step, "must be finite and > 0")
    check_parameter_range(parameter, (lo, hi), start)
    if parameter in NONNEGATIVE and lo < 0:
        raise InputError(f"{parameter} range", (lo, hi), "must not go below 0")
    tol = 1e-6 * (hi - lo) if tol is None else float(tol)
    system_at = system_factory(inputs, parameter, n_film=n_film, n_tilt=n_tilt,
                               parameter_range=(lo, hi))
    _, linear = build(inputs)
    ld = linear.least_damped
    f_model, z_model = least_damped_of(system_at(start))
    system0 = system_at(start)
    # tables rebuilt at every value: the model is continuous in p only to the tables'
    # accuracy (their dry nodes and node states move with p: bearing #2, 600 µm, 1500 l/min,
    # 2 kN along the speed, max Re λ jumps from −0.90 to +2.9 1/s within 0.002 rpm at
    # 12885.74 rpm, against a slope of 0.07 1/s per rpm); a change of stability closed on
    # such a jump is a Hopf point to the accuracy the point is checked to against the linear
    # model (HOPF_CHECK_ZETA)
    growth_tol = (None if parameter in SHARED_TABLES
                  else HOPF_CHECK_ZETA * float(hz_to_rad_s(f_model)))
    films = system0.films(solve_static(system0).x.reshape(-1, 1))
    # ℓ₁'s length scale (its finite-difference steps and the degeneracy test): the smallest
    # pivot film, not the system's gaps (which include the tables' margins)
    scan = hopf_points(system_at, (lo, hi), parameter=parameter, start=start, n_steps=n_steps,
                       tol=tol, length_scale_m=float(np.min(films)), growth_tol_1_s=growth_tol)
    # the cycles are continued where the static state was followed (past a scan end the
    # system may not exist: films closed, no supply for a film); with tables rebuilt per
    # value, on the family interpolated between tables built at nodes (module docstring)
    notes = [f"{parameter}: {end.text}" for end in scan.ends]
    if node_step is None:
        node_step = (hi - lo) / (2.0 * n_steps)
    branches, families, interpolation = [], [], []
    for h in scan.points:
        family, step = system_at, node_step
        if parameter not in SHARED_TABLES:
            step = node_step_within_tables(system_at(h.value), h.state_m,
                                           _state_slope(scan, h.value), node_step)
            family = InterpolatedFamily(system_at, interpolation_nodes(
                h.value, *scan.scanned_range, step))
        branches.append(limit_cycle_branch(
            family, scan.scanned_range, h, harmonics=harmonics, max_points=max_points,
            stability=stability, phase_dof=0, start_amplitude_m=START_AMPLITUDE_M,
            amplitude_scale_m=AMPLITUDE_SCALE_M, ds=ds, ds_max=ds_max))
        families.append(family)
        if parameter not in SHARED_TABLES:
            record = interpolation_check(family, system_at, h.value, branches[-1])
            interpolation.append({"node_step": float(step), **record})
            if check_against_linear(record["built_frequency_Hz"], record["built_damping_ratio"],
                                    (record["blend_frequency_Hz"],
                                     record["blend_damping_ratio"])) is not None:
                notes.append(
                    f"the cycles from the Hopf point at {parameter} = {h.value:.6g} lie on "
                    f"tables interpolated between nodes {step:.4g} apart; at {parameter} = "
                    f"{record['check_value']:.6g} the blend's least damped mode is at "
                    f"{record['blend_frequency_Hz']:.4g} Hz, ζ = "
                    f"{record['blend_damping_ratio']:+.3g}, tables built there "
                    f"{record['built_frequency_Hz']:.4g} Hz, ζ = "
                    f"{record['built_damping_ratio']:+.3g}: outside the interpolation's "
                    "accuracy")
    branches = tuple(branches)
    use = tuple(branch_table_use(f, b) for f, b in zip(families, branches))
    why = check_against_linear(f_model, z_model, (float(ld.damped_frequency_Hz),
                                                  float(ld.damping_ratio)))
    if why is not None:
        tables = ("the tables (widened over the range) are outside their accuracy"
                  if parameter in SHARED_TABLES else "the tables disagree with it")
        notes.append(f"at the start value {parameter} = {start:g}: {why}; {tables}")
    checks = []
    for h in scan.points:
        where = f"the Hopf point at {parameter} = {h.value:.6g} ({h.frequency_Hz:.4g} Hz)"
        try:
            lin = build(inputs.with_value(parameter, h.value))[1].least_damped
        except ThrustdynError as error:
            checks.append((math.nan, math.nan))
            notes.append(f"{where} is not checked against the linear model: {error}")
            continue
        checks.append((float(lin.damped_frequency_Hz), float(lin.damping_ratio)))
        why = check_against_linear(h.frequency_Hz, 0.0, checks[-1])
        if why is not None:
            tables = ("the tables built at the start value are outside their accuracy there"
                      if parameter in SHARED_TABLES else "the tables disagree with it there")
            notes.append(f"{where} is not confirmed: at that value {why}; {tables}")
    for b, u in zip(branches, use):
        if u.size and np.max(u) > 1.0:
            first = int(np.argmax(u > 1.0))
            notes.append(f"limit cycles beyond {b.parameter} = {b.value[first]:.6g} (amplitude "
                         f"{b.amplitude_m[first, 0]:.3g} m) tilt the pads outside the film "
                         f"tables (up to {np.max(u):.2f} × their span): outside the model's "
                         "validity there")
    return SelfExcitedResult(parameter=parameter, scan=scan, branches=branches,
                             linear_frequency_Hz=float(ld.damped_frequency_Hz),
                             linear_damping_ratio=float(ld.damping_ratio),
                             model_frequency_Hz=f_model, model_damping_ratio=z_model,
                             table_use=use, warnings=tuple(notes),
                             linear_at_hopf=tuple(checks), interpolation=tuple(interpolation))


def interpolation_nodes(center: float, lo: float, hi: float, step: float) -> np.ndarray:
    """Nodes center + k·step inside [lo, hi] (k integer), and lo and hi themselves.

    A node closer than step/4 to lo or hi is dropped (the end stands for it), except the
    centre, which is always a node (the Hopf point's own tables).

    Parameters
    ----------
    center : float
        The node every other one is spaced from (a Hopf point) [parameter units].
    lo, hi : float
        The range [parameter units], lo <= center <= hi.
    step : float
        Node spacing [parameter units], > 0.

    Returns
    -------
    numpy.ndarray
        Increasing node values.
    """
    k = np.arange(math.ceil((lo - center) / step), math.floor((hi - center) / step) + 1)
    inner = center + step * k
    inner = inner[((inner - lo > 0.25 * step) & (hi - inner > 0.25 * step)) | (k == 0)]
    return np.unique(np.concatenate([[lo], inner, [hi]]))


NODE_TABLE_USE = 0.5
"""Largest share of a node's film tables' span (film range and tilt span) the static state may
move by to its neighbouring node: each node's tables then hold the other's static state, and
the blend between them evaluates neither table outside its nodes."""


def _state_slope(scan, value: float) -> np.ndarray:
    """dx*/dp of the static state at ``value`` from the scan's grid interval about it."""
    v, X = np.asarray(scan.values, float), np.asarray(scan.states_m, float)
    i = int(np.clip(np.searchsorted(v, value) - 1, 0, v.size - 2))
    return (X[i + 1] - X[i]) / (v[i + 1] - v[i])


def node_step_within_tables(system, x: np.ndarray, slope: np.ndarray, step: float,
                            halvings: int = 8) -> float:
    """The largest step/2^k (k ≤ ``halvings``) over which the static state, moving by
    slope·step, stays within :data:`NODE_TABLE_USE` of the system's film tables (their tilt
    span, ``table_use``, and their film range, ``gaps``).

    Parameters
    ----------
    system : CollarPadsSystem
        The system at the node (a system without ``table_use`` keeps ``step``).
    x : numpy.ndarray
        Its static state (n,).
    slope : numpy.ndarray
        dx*/dp (n,) [state units per parameter unit].
    step : float
        The largest node step [parameter units].
    halvings : int
        Halvings tried.

    Returns
    -------
    float
        The node step [parameter units].
    """
    if not hasattr(system, "table_use"):
        return float(step)
    x = np.asarray(x, float)
    slope = np.asarray(slope, float)
    g0 = np.asarray(system.gaps(x.reshape(-1, 1)), float).ravel()
    s = float(step)
    for _ in range(halvings + 1):
        X = np.stack([x + slope * s, x - slope * s], axis=1)
        g = np.asarray(system.gaps(X), float)
        inside = np.all(g >= (1.0 - NODE_TABLE_USE) * g0[:, None])
        if inside and float(np.max(system.table_use(X))) <= NODE_TABLE_USE:
            return s
        s *= 0.5
    return s


def interpolation_check(family, system_at, center: float, branch) -> dict:
    """The least damped mode of an interpolated family and of a system built at the middle of
    the node interval next to ``center`` on the branch's side: the accuracy of the blend.

    Parameters
    ----------
    family : InterpolatedFamily
        The family the branch was continued on.
    system_at : callable
        p -> the system built at p (the family's own builder).
    center : float
        The Hopf point [parameter units] (a node).
    branch : LimitCycleBranch
        Its branch (its mean value of p gives the side).

    Returns
    -------
    dict
        {"nodes": the nodes built, "check_value", "blend_frequency_Hz",
        "blend_damping_ratio", "built_frequency_Hz", "built_damping_ratio"}.
    """
    nodes = family.nodes
    k = int(np.flatnonzero(nodes == center)[0])
    side = np.mean(branch.value) - center if branch.n_points else 1.0
    j = k if (side >= 0 and k + 1 < nodes.size) or k == 0 else k - 1
    mid = 0.5 * (nodes[j] + nodes[j + 1])
    f_blend, z_blend = least_damped_of(family(mid))
    f_built, z_built = least_damped_of(system_at(mid))
    return {"nodes": [float(v) for v in family.built_nodes], "check_value": float(mid),
            "blend_frequency_Hz": f_blend, "blend_damping_ratio": z_blend,
            "built_frequency_Hz": f_built, "built_damping_ratio": z_built}


START_AMPLITUDE_M = 2e-8
"""First-harmonic amplitude of the collar of the first cycle from a Hopf point [m] (small
against the films' table margins, ~30 µm, and the cycles of interest, ~1 µm)."""

AMPLITUDE_SCALE_M = 1e-6
"""Scale of the cycles' coefficients in the continuation [m]."""


def branch_table_use(system_at, branch) -> np.ndarray:
    """Per branch point, the largest pad tilt offset over the cycle in units of the tables'
    half spans (CollarPadsSystem.table_use on the cycle's AFT samples).

    Parameters
    ----------
    system_at : callable
        The parameter value → the collar + pads system at it.
    branch : LimitCycleBranch
        The limit-cycle branch.

    Returns
    -------
    numpy.ndarray
        Per branch point, the table use [1] (above 1: the cycle leaves the tables).
    """
    from thrustdyn.solvers.fourier import FourierBasis

    basis = FourierBasis(branch.harmonics, branch.n_samples)
    out = np.empty(branch.n_points)
    for j in range(branch.n_points):
        X = (basis.E @ branch.coefficients_m[j]).T
        out[j] = float(np.max(system_at(float(branch.value[j])).table_use(X)))
    return out


@dataclasses.dataclass(frozen=True)
class TimeIntegrationCheck:
    """A cycle of the HB branch against the time integration started on it.

    Attributes
    ----------
    value : float
        The branch point's parameter value.
    hb_amplitude_m, time_amplitude_m : float
        Zero-to-peak collar amplitude of HB and of the last periods integrated [m].
    hb_period_s, time_period_s : float
        Period of HB (2π/ω) and of the integration (mean crossings) [s].
    periods : int
        Periods integrated.
    """

    value: float
    hb_amplitude_m: float
    time_amplitude_m: float
    hb_period_s: float
    time_period_s: float
    periods: int

    @property
    def amplitude_error(self) -> float:
        """|A_time − A_HB|/A_HB [-]."""
        return abs(self.time_amplitude_m - self.hb_amplitude_m) / self.hb_amplitude_m

    @property
    def period_error(self) -> float:
        """|T_time − T_HB|/T_HB [-]."""
        return abs(self.time_period_s - self.hb_period_s) / self.hb_period_s


def time_integration_check(system, branch, index: int, periods: int = 40,
                           method: str = "LSODA", rtol: float = 1e-9) -> TimeIntegrationCheck:
    """Integrate the system from the HB cycle at ``branch`` point ``index`` and measure the
    amplitude and period of the collar over the last quarter of the run.

    Parameters
    ----------
    system : MechanicalSystem
        The system at that point's parameter value.
    branch : LimitCycleBranch
        The branch.
    index : int
        Its point.
    periods : int
        Periods to integrate.
    method : str
        Integrator (solvers.time_integration.INTEGRATORS).
    rtol : float
        Its relative tolerance.

    Returns
    -------
    TimeIntegrationCheck
    """
    from thrustdyn.solvers.time_integration import integrate

    C = branch.coefficients_m[index]
    w = float(branch.omega_rad_s[index])
    H = branch.harmonics
    x0 = C[0] + C[1:2 * H:2].sum(axis=0)
    v0 = w * np.sum(np.arange(1, H + 1)[:, None] * C[2::2], axis=0)
    T = 2 * np.pi / w
    t_eval = np.linspace(0.0, periods * T, periods * 64 + 1)
    r = integrate(system, (0.0, periods * T), x0=x0, v0=v0, t_eval=t_eval, method=method,
                  rtol=rtol)
    tail = t_eval >= 0.75 * periods * T
    y = r.x_m[0, tail]
    t = t_eval[tail]
    mean = 0.5 * (y.max() + y.min())
    up = np.flatnonzero((y[:-1] < mean) & (y[1:] >= mean))
    tc = t[up] + (mean - y[up]) / (y[up + 1] - y[up]) * (t[up + 1] - t[up])
    period = float((tc[-1] - tc[0]) / (tc.size - 1)) if tc.size > 1 else float("nan")
    return TimeIntegrationCheck(value=float(branch.value[index]),
                                hb_amplitude_m=float(branch.amplitude_m[index, 0]),
                                time_amplitude_m=float(0.5 * (y.max() - y.min())),
                                hb_period_s=float(T), time_period_s=period, periods=int(periods))


@dataclasses.dataclass(frozen=True)
class FillLagHopf:
    """A Hopf point of the collar axial mode of the linear model with and without the starved
    pads' lagged inlet fill (models/pad_stability/fill_lag.py).

    A Hopf point is where the linearisation has a pair on the imaginary axis, so its location
    and frequency follow from the linear model alone; the lag enters the linearisation
    exactly (the characteristic equation of fill_lag.py). Its criticality and cycles are the
    nonlinear model's with the fill as a state (``BaseInputs.meniscus_lag_scale``); this
    linear location is the second method that checks it.

    Attributes
    ----------
    parameter : str
        The parameter varied.
    time_constant_scale : float
        τ/τ₀ of the lag (1: the meniscus's transport time τ₀ = 2(2π/N − φ_w)/Ω).
    value_quasi_static, value_lagged : float
        The Hopf value of p without the lag and with it [parameter units].
    frequency_quasi_static_Hz, frequency_lagged_Hz : float
        Im λ/2π there [Hz].
    time_constants_s : dict
        τ per starved side [s] at the lagged Hopf point.
    tolerance : float
        Bracket width of each value [parameter units].
    """

    parameter: str
    time_constant_scale: float
    value_quasi_static: float
    value_lagged: float
    frequency_quasi_static_Hz: float
    frequency_lagged_Hz: float
    time_constants_s: dict
    tolerance: float

    def as_record(self) -> dict:
        """The JSON record (the fields)."""
        return dataclasses.asdict(self)


def fill_lag_hopf_points(inputs: BaseInputs, parameter: str, lo: float, hi: float, *,
                         time_constant_scale: float = 1.0, n_steps: int = 8,
                         tol: float | None = None) -> tuple[FillLagHopf, ...]:
    """Hopf points of the collar axial mode along p with the meniscus lag and without it, on
    the linear pad-stability model (:class:`FillLagHopf`).

    Along p the sign of Re λ of the collar mode is scanned on ``n_steps`` intervals, each
    with the lagged and the quasi-static fill; every sign change is located by Brent's method
    to ``tol``, and each lagged point is paired with the nearest quasi-static one.

    Parameters
    ----------
    inputs : BaseInputs
        Base operating point (its value of ``parameter`` must lie in [lo, hi]).
    parameter : str
        A key of :data:`PARAMETERS`.
    lo, hi : float
        Range [user units].
    time_constant_scale : float
        τ/τ₀ (>= 0; 0: the lag-free model, the two values equal).
    n_steps : int
        Scan intervals.
    tol : float, optional
        Tolerance on p (default 10⁻⁶·(hi − lo)).

    Returns
    -------
    tuple of FillLagHopf
        One per lagged crossing (empty: the lagged collar mode does not cross in [lo, hi]).

    Raises
    ------
    InputError
        For a range that does not bracket the start value, or a bad scale, or a range with a
        value where the linear model has no film (one line naming the value: the scan needs
        the films over the whole range; ``thrustdyn limit-cycle`` asks for the part the
        nonlinear model's scan covered).
    ConvergenceError
        Where the linear model's static state or its collar root is not found (never a
        crossing reported absent).
    """
    from scipy.optimize import brentq

    from thrustdyn.errors import FilmClosureError
    from thrustdyn.models.pad_stability.fill_lag import collar_mode_with_fill_lag
    from thrustdyn.solvers.hopf import check_parameter_range

    check_parameter_range(parameter, (lo, hi), inputs.value(parameter))
    if parameter in NONNEGATIVE and lo < 0:
        raise InputError(f"{parameter} range", (lo, hi), "must not go below 0")
    if not (math.isfinite(time_constant_scale) and time_constant_scale >= 0):
        raise InputError("time_constant_scale", time_constant_scale, "must be finite and >= 0")
    tol = 1e-6 * (hi - lo) if tol is None else float(tol)
    cache: dict[float, object] = {}

    def mode(p):
        p = float(p)
        if p not in cache:
            try:
                bearing, result = build(inputs.with_value(parameter, p))
                cache[p] = collar_mode_with_fill_lag(result, bearing, time_constant_scale)
            except FilmClosureError as error:
                raise InputError(f"{parameter} range", (lo, hi), f"the linear model has no film "
                                 f"at {parameter} = {p:.6g} ({error}): give a range where "
                                 "every film exists") from None
        return cache[p]

    grid = np.linspace(lo, hi, int(n_steps) + 1)
    lagged = [mode(p).eigenvalue_lagged.real for p in grid]
    quasi = [mode(p).eigenvalue_quasi_static.real for p in grid]

    def crossings(values, growth):
        out = []
        for i in range(grid.size - 1):
            if (values[i] >= 0) != (values[i + 1] >= 0):
                out.append(brentq(lambda p: growth(mode(p)), grid[i], grid[i + 1], xtol=tol))
        return out

    at_lag = crossings(lagged, lambda m: m.eigenvalue_lagged.real)
    at_qs = crossings(quasi, lambda m: m.eigenvalue_quasi_static.real)
    points = []
    for p in at_lag:
        q = min(at_qs, key=lambda v: abs(v - p)) if at_qs else math.nan
        points.append(FillLagHopf(
            parameter=parameter, time_constant_scale=float(time_constant_scale),
            value_quasi_static=float(q), value_lagged=float(p),
            frequency_quasi_static_Hz=float(mode(q).damped_frequency_quasi_static_Hz)
            if at_qs else math.nan,
            frequency_lagged_Hz=float(mode(p).damped_frequency_lagged_Hz),
            time_constants_s=dict(mode(p).time_constants_s), tolerance=float(tol)))
    return tuple(points)


@dataclasses.dataclass(frozen=True)
class LinearCrossing:
    """Where the least damped mode of the linear pad-stability model (its own static THD state
    at every value) changes stability along p: ζ(p_c) = 0.

    Along the flow, the inlet temperature and the speed this is where the nonlinear model's
    Hopf point lies to the accuracy of its film tables (its linearisation is the linear
    model's: 185.54 against 185.49 Hz, ζ = −0.1217 on both at bearing #2, 600 µm, 1500 l/min,
    2 kN), found without rebuilding the tables at each step; its criticality and cycles need
    the nonlinear model (``thrustdyn limit-cycle --vary``).

    Attributes
    ----------
    parameter : str
        The parameter varied (a key of :data:`PARAMETERS`).
    value : float
        p_c [parameter units].
    tolerance : float
        Width of the final bracket of p_c [parameter units].
    frequency_Hz : float
        Damped frequency of the mode at p_c [Hz].
    residual : float
        |ζ(p_c)| [1].
    stabilising : bool
        True where ζ grows through 0 with p (the static state turns stable as p increases).
    """

    parameter: str
    value: float
    tolerance: float
    frequency_Hz: float
    residual: float
    stabilising: bool

    def as_record(self) -> dict:
        """The JSON record (the fields)."""
        return dataclasses.asdict(self)


def linear_stability_crossing(inputs: BaseInputs, parameter: str, lo: float, hi: float, *,
                              tol: float) -> LinearCrossing:
    """The value of p in [lo, hi] where the linear model's least damped mode has ζ = 0
    (:class:`LinearCrossing`), by Brent's method on ζ(p) (each value its own static state).

    ζ of the least damped mode is the smallest ζ over the modes, continuous in p while the
    static state is; a root Brent's method brackets to ``tol`` with |ζ| above ten times the
    secant's change of ζ over ``tol`` is a jump (the static state or the least damped pair
    changing discontinuously), not a crossing.

    Parameters
    ----------
    inputs : BaseInputs
        The operating point (its value of ``parameter`` is not used).
    parameter : str
        A key of :data:`PARAMETERS`.
    lo, hi : float
        A bracket [parameter units] with ζ of opposite signs at its ends.
    tol : float
        Tolerance on p_c [parameter units], > 0.

    Returns
    -------
    LinearCrossing

    Raises
    ------
    InputError
        For a bad parameter, bracket or tolerance, or ζ of the same sign at both ends.
    ConvergenceError
        Where the bracket closes on a jump of ζ (with |ζ| there as the residual).
    """
    from scipy.optimize import brentq

    from thrustdyn.errors import ConvergenceError

    if parameter not in PARAMETERS:
        raise InputError("parameter", parameter, f"must be one of {list(PARAMETERS)}")
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise InputError(f"{parameter} range", (lo, hi), "needs finite lo < hi")
    if not (math.isfinite(tol) and tol > 0):
        raise InputError("tol", tol, "must be finite and > 0")
    cache: dict[float, tuple[float, float]] = {}

    def mode(p: float) -> tuple[float, float]:
        p = float(p)
        if p not in cache:
            ld = build(inputs.with_value(parameter, p))[1].least_damped
            cache[p] = (float(ld.damping_ratio), float(ld.damped_frequency_Hz))
        return cache[p]

    z_lo, z_hi = mode(lo)[0], mode(hi)[0]
    if (z_lo < 0) == (z_hi < 0):
        raise InputError(f"{parameter} range", (lo, hi), f"ζ has one sign at both ends "
                         f"({z_lo:+.4g}, {z_hi:+.4g}): no change of stability bracketed")
    p, info = brentq(lambda v: mode(v)[0], lo, hi, xtol=tol, full_output=True)
    z, f = mode(p)
    limit = 10.0 * tol * abs(z_hi - z_lo) / (hi - lo)
    if abs(z) > limit:
        raise ConvergenceError(
            f"stability crossing in {parameter}", abs(z), limit, info.iterations,
            f"ζ = {z:+.3e} at {parameter} = {p:.9g} where the bracket closed: the least "
            "damped mode's ζ jumps there, no crossing could be located")
    return LinearCrossing(parameter=parameter, value=float(p), tolerance=float(tol),
                          frequency_Hz=f, residual=abs(z), stabilising=bool(z_hi > z_lo))


@dataclasses.dataclass(frozen=True, eq=False)
class CrossingCycles:
    """The nonlinear model's Hopf point and limit cycles at a change of stability located on
    the linear model (:class:`LinearCrossing`), along a parameter whose tables are rebuilt per
    value (flow, inlet temperature, speed).

    The nonlinear model is continued on tables built at three nodes, p_c − Δ, p_c and
    p_c + Δ (Δ within the tables' span: :func:`node_step_within_tables`), interpolated
    linearly in p between them (solvers.interpolated_family): the Hopf
    point is located on that family (solvers.hopf.hopf_points, ℓ₁ and the criticality), the
    cycles continued from it (solvers.limit_cycle.limit_cycle_branch: amplitude, frequency,
    Floquet stability, folds and the hysteresis interval), the blend checked against tables
    built in the middle of the interval the branch lies in (:func:`interpolation_check`) and
    one stable cycle, where there is one, against time integration
    (:func:`time_integration_check`).

    Attributes
    ----------
    crossing : LinearCrossing
        The linear model's crossing.
    hopf : HopfPoint or None
        The nonlinear model's Hopf point nearest p_c in [p_c − Δ, p_c + Δ] (None: none).
    branch : LimitCycleBranch or None
        Its cycles (None without a Hopf point).
    interpolation : dict
        :func:`interpolation_check`'s record with ``node_step`` (Δ); empty without a branch.
    time_check : TimeIntegrationCheck or None
        The stable cycle of largest amplitude against time integration (None: no stable
        cycle, or not asked).
    table_use : numpy.ndarray
        Per branch point, the pads' tilt offsets over the tables' half span (> 1: outside).
    warnings : tuple of str
        Validity lines (as :class:`SelfExcitedResult`'s).
    node_lyapunov : tuple of (float, float)
        ℓ₁ and its error [1/(s·m²)] of the least damped pair on the tables built at p_c alone
        (its static state on their nodes: solvers.hopf.least_damped_pair_lyapunov), the check
        of the criticality on the interpolated tables (a warning where the two differ in
        sign: the criticality is then not robust to the tables).
    """

    crossing: LinearCrossing
    hopf: object
    branch: object
    interpolation: dict
    time_check: object
    table_use: np.ndarray
    warnings: tuple
    node_lyapunov: tuple = (math.nan, math.nan)

    def as_record(self) -> dict:
        """The JSON record: the crossing, the Hopf point, the branch (value, frequency_Hz,
        amplitude_um, stable), folds, hysteresis, interpolation and time check."""
        from thrustdyn.units import m_to_um

        h, b, t = self.hopf, self.branch, self.time_check
        return {
            "crossing": self.crossing.as_record(),
            "hopf": None if h is None else {**h.as_record(), "tolerance": float(h.tolerance),
                                             "lyapunov_error": float(h.lyapunov_error),
                                             "residual_1_s": float(h.residual_1_s)},
            "branch": [] if b is None else [
                {"value": r["value"], "frequency_Hz": r["frequency_Hz"],
                 "amplitude_um": float(m_to_um(r["amplitude_m"])), "stable": r["stable"]}
                for r in b.as_records(0)],
            "folds": [] if b is None else [
                {"value": f.value, "frequency_Hz": f.frequency_Hz,
                 "amplitude_um": float(m_to_um(f.amplitude_m[0]))} for f in b.folds],
            "hysteresis": [] if b is None else [list(iv) for iv in b.hysteresis_intervals],
            "interpolation": dict(self.interpolation),
            "node_first_lyapunov_coefficient": float(self.node_lyapunov[0]),
            "node_lyapunov_error": float(self.node_lyapunov[1]),
            "time_check": None if t is None else {
                "value": t.value, "amplitude_error": t.amplitude_error,
                "period_error": t.period_error, "periods": t.periods},
            "warnings": list(self.warnings)}


def cycles_at_crossing(inputs: BaseInputs, crossing: LinearCrossing, *, node_step: float,
                       harmonics: int = 3, max_points: int = 20, n_film: int = 9,
                       n_tilt: int = 7, check_time: bool = True, periods: int = 40,
                       start_amplitude_m: float = START_AMPLITUDE_M,
                       amplitude_scale_m: float = AMPLITUDE_SCALE_M) -> CrossingCycles:
    """Criticality and limit cycles of the nonlinear model at a linear crossing
    (:class:`CrossingCycles`).

    Parameters
    ----------
    inputs : BaseInputs
        The operating point (its value of the crossing's parameter is not used).
    crossing : LinearCrossing
        From :func:`linear_stability_crossing`.
    node_step : float
        The largest spacing Δ of the nodes about p_c [parameter units] (> 0; halved until the
        static state moves by at most half the tables' span from one node to the next,
        :func:`node_step_within_tables`, its slope from the tables at p_c and p_c + Δ; the
        branch lies in [p_c − Δ, p_c + Δ]).
    harmonics, max_points : int
        HB order and points of the branch.
    n_film, n_tilt : int
        Film table nodes.
    check_time : bool
        Integrate from the largest stable cycle (``periods`` periods).
    periods : int
        Periods of that integration.
    start_amplitude_m, amplitude_scale_m : float
        The first cycle's amplitude and the coefficients' scale in the continuation [m]
        (solvers.limit_cycle.limit_cycle_branch).

    Returns
    -------
    CrossingCycles

    Raises
    ------
    InputError
        For a bad node step, or a crossing along a parameter whose tables are shared (use
        :func:`self_excited_analysis` there).
    ConvergenceError, FilmClosureError
        Where the nonlinear model has no static state at p_c, or a Hopf point it brackets
        cannot be located (never reported absent).
    """
    from thrustdyn.solvers.hopf import hopf_points, least_damped_pair_lyapunov
    from thrustdyn.solvers.interpolated_family import InterpolatedFamily
    from thrustdyn.solvers.limit_cycle import limit_cycle_branch
    from thrustdyn.solvers.static import solve_static

    parameter, pc = crossing.parameter, float(crossing.value)
    if parameter in SHARED_TABLES:
        raise InputError("crossing parameter", parameter, "has shared tables: use "
                         "self_excited_analysis along it")
    if not (math.isfinite(node_step) and node_step > 0):
        raise InputError("node_step", node_step, "must be finite and > 0")
    local = inputs.with_value(parameter, pc)
    system_at = system_factory(local, parameter, n_film=n_film, n_tilt=n_tilt)
    # the node step: the static state may move by at most half the tables' span from one
    # node to the next (its slope from the tables at p_c and at p_c + node_step)
    x_c = solve_static(system_at(pc)).x
    x_b = solve_static(system_at(pc + node_step)).x
    step = node_step_within_tables(system_at(pc), x_c, (x_b - x_c) / node_step, node_step)
    lo, hi = pc - step, pc + step
    if parameter in NONNEGATIVE:
        lo = max(lo, 0.5 * pc)
    family = InterpolatedFamily(system_at, [lo, pc, hi])
    system0 = family(pc)
    films = system0.films(solve_static(system0).x.reshape(-1, 1))
    scan = hopf_points(family, (lo, hi), parameter=parameter, start=pc, n_steps=4,
                       tol=1e-6 * (hi - lo), length_scale_m=float(np.min(films)))
    notes = [f"{parameter}: {end.text}" for end in scan.ends]
    if not scan.points:
        notes.append(f"the nonlinear model has no Hopf point in {parameter} {lo:.6g}..{hi:.6g} "
                     f"about the linear model's crossing at {pc:.6g}")
        return CrossingCycles(crossing=crossing, hopf=None, branch=None, interpolation={},
                              time_check=None, table_use=np.zeros(0), warnings=tuple(notes))
    h = min(scan.points, key=lambda point: abs(point.value - pc))
    l1_node, l1_error, _ = least_damped_pair_lyapunov(system_at(pc), x_c,
                                                      length_scale_m=float(np.min(films)))
    if h.criticality != "degenerate" and (l1_node < 0) != (h.first_lyapunov_coefficient < 0):
        notes.append(f"the criticality at {parameter} = {h.value:.6g} is not robust to the "
                     f"film tables: ℓ₁ = {h.first_lyapunov_coefficient:.3g} 1/(s·m²) on the "
                     f"tables interpolated between nodes {step:.4g} apart, {l1_node:.3g} ± "
                     f"{l1_error:.2g} on the tables built at {pc:.6g} alone (|ℓ₁| small: "
                     "nearly degenerate)")
    branch = limit_cycle_branch(family, scan.scanned_range, h, harmonics=harmonics,
                                max_points=max_points, phase_dof=0,
                                start_amplitude_m=start_amplitude_m,
                                amplitude_scale_m=amplitude_scale_m, ds=0.5, ds_max=4.0)
    if branch.message:
        notes.append(f"{parameter} branch: {branch.message}")
    nodes = family.nodes
    k = int(np.argmin(np.abs(nodes - h.value)))
    record = interpolation_check(family, system_at, float(nodes[k]), branch)
    interpolation = {"node_step": float(step), **record}
    if check_against_linear(record["built_frequency_Hz"], record["built_damping_ratio"],
                            (record["blend_frequency_Hz"], record["blend_damping_ratio"])):
        notes.append(f"at {parameter} = {record['check_value']:.6g} the interpolated tables' "
                     f"least damped mode ({record['blend_frequency_Hz']:.4g} Hz, ζ = "
                     f"{record['blend_damping_ratio']:+.3g}) and tables built there "
                     f"({record['built_frequency_Hz']:.4g} Hz, ζ = "
                     f"{record['built_damping_ratio']:+.3g}) disagree: the cycles are outside "
                     "the interpolation's accuracy")
    use = branch_table_use(family, branch)
    if use.size and np.max(use) > 1.0:
        notes.append(f"limit cycles along {parameter} tilt the pads outside the film tables "
                     f"(up to {np.max(use):.2f} × their span): outside the model's validity")
    check = None
    stable = np.flatnonzero(branch.stable & (use <= 1.0))
    if check_time and stable.size:
        j = int(stable[np.argmax(branch.amplitude_m[stable, 0])])
        check = time_integration_check(family(float(branch.value[j])), branch, j,
                                       periods=periods)
    return CrossingCycles(crossing=crossing, hopf=h, branch=branch, interpolation=interpolation,
                          time_check=check, table_use=use, warnings=tuple(notes),
                          node_lyapunov=(l1_node, l1_error))
