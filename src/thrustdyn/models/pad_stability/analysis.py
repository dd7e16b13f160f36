"""pad_stability: linear stability of the collar and every pad of a double-sided bearing.

Assumptions (each one a choice the result depends on):

A1. Each pad is a rigid body on its pivot with pitch and roll inertia J about the pivot
    (``PadGeometry.pad_inertia_kg_m2``, the paper's Table 3 value, used for both axes unless
    given) and, on a compliant pivot, mass m_p = ρ·A_pad·t (steel, ρ = 7850 kg/m³, the sector
    area A_pad and a stated thickness t; the babbitt layer and the pivot insert are ignored).
    The pad's centre of mass lies on the pivot normal (no inertial coupling of translation and
    tilt).

A2. Rigid pivot (default): the pad's pivot point moves with the housing, held fixed; pitch and
    roll are free. Linear or Hertz pivot: an axial pad DOF on the pivot's tangent stiffness at
    the static pad load (Hertz: (6·W·R·E*²)^(1/3)), with optional viscous pivot damping.
    Pivot friction is not a linear effect: a sticking pivot is the frozen-tilt limit (J → ∞),
    a sliding one is represented, if at all, by a stated rotational damping c_t.

A3. Film forces linearised about the static state, frequency-independent, at the settled THD
    temperature field frozen (the oil's thermal response is neither instantaneous nor
    absent; ``thermal_perturbation=True`` uses the quasi-static THD stiffness instead, the other
    bound). Fluid inertia is neglected (Reynolds), as in the pad layer.

A4. The housing of each side is rigid; the collar is a rigid disk on the rotor, whose axial
    mass m_r is lumped at the collar (the paper's one-mass model). The collar's tilts are
    not DOFs (no coupled axial–lateral model exists in thrustdyn): pad patterns with one wave
    (n = 1), which would couple to them, are reported with the collar's tilt held.

A5. All pads of a side are identical and equally spaced; they carry equal loads.

A6. Several bearings on one rotor (``shaft_pad_stability``): the rotor is rigid axially (one
    DOF for every collar) and each bearing carries the whole static thrust (the rig's loader
    passes the load through every bearing).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import xarray as xr

from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability.linear import (
    LinearSystem, Mode, PadSet, assemble, least_damped, modes_and_roots,
)
from thrustdyn.models.pad_stability.operating_point import (
    OperatingPoint, face_operating_point, solve_operating_point,
)

STEEL_DENSITY_KG_M3 = 7850.0
"""Density of the pad body (carbon steel) [kg/m³], assumption A1."""


def pad_mass_from_thickness(geometry, thickness_m: float,
                            density_kg_m3: float = STEEL_DENSITY_KG_M3) -> float:
    """Mass of a sector pad m = ρ·A·t [kg], A = β(R_o² − R_i²)/2 (``PadGeometry.pad_area_m2``).

    Parameters
    ----------
    geometry : PadGeometry
    thickness_m : float
        Pad thickness t [m] (> 0).
    density_kg_m3 : float
        Pad material density ρ [kg/m³].
    """
    for name, value in (("pad_thickness_m", thickness_m), ("pad_density_kg_m3", density_kg_m3)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise InputError(name, value, "must be finite and > 0")
    return float(density_kg_m3 * geometry.pad_area_m2 * thickness_m)


class _ModesOfAnOperatingPoint:
    """What every stability result derives from its ``modes``."""

    @property
    def least_damped(self) -> Mode:
        """The mode of smallest damping ratio."""
        return least_damped(self.modes)

    @property
    def stable(self) -> bool:
        """True when every growth rate is < 0 and every real root decays (decay rate > 0)."""
        return (all(m.growth_rate_1_s < 0.0 for m in self.modes)
                and all(r.decay_rate_1_s > 0.0 for r in self.non_oscillating))


def _operating_point_summary(op) -> dict:
    """JSON-able static state of one bearing: collar position [m], load [N], clearance [m],
    each side's pivot film [m] and pad load [N]."""
    return {"x_m": op.x_m, "load_N": op.load_N, "clearance_m": op.clearance_m,
            **{f"{s.side}_film_m": s.film_m for s in op.sides},
            **{f"{s.side}_pad_load_N": s.pad_load_N for s in op.sides}}


@dataclasses.dataclass(frozen=True, eq=False)
class PadStabilityResult(_ModesOfAnOperatingPoint):
    """Modes of the collar with every pad of both sides at one operating point.

    modes: every oscillating mode, sorted by damped frequency; non_oscillating: the real roots
    (decay rates); least_damped: the mode of smallest damping ratio; stable: every growth rate
    < 0 and every decay rate > 0. operating_point: films, loads and 3×3 film coefficients of
    each side; system: the assembled M, C, K.

    Attributes
    ----------
    modes : tuple of Mode
        Every oscillating mode, sorted by damped frequency.
    operating_point : OperatingPoint
        The static state (collar position [m], load [N], each side's pads).
    system : LinearSystem
        The assembled M [kg, kg·m²], C, K.
    rotor_mass_kg : float
        Axial rotor mass lumped at the collar [kg].
    inputs : dict
        The inputs of the analysis (JSON-able).
    non_oscillating : tuple of NonOscillatingRoot
        The real roots (not modes), by decay rate [1/s].
    """

    modes: tuple[Mode, ...]
    operating_point: OperatingPoint
    system: LinearSystem
    rotor_mass_kg: float
    inputs: dict
    non_oscillating: tuple = ()

    def to_dict(self) -> dict:
        """{"modes": [...], "least_damped": {...}, "stable": bool, "operating_point": {...}}."""
        return {
            "modes": [m.to_dict() for m in self.modes],
            "non_oscillating": [r.to_dict() for r in self.non_oscillating],
            "least_damped": self.least_damped.to_dict(),
            "stable": bool(self.stable),
            "operating_point": _operating_point_summary(self.operating_point),
            "rotor_mass_kg": self.rotor_mass_kg,
        }

    def to_dataset(self) -> xr.Dataset:
        """Modes along dim ``mode`` and the operating point as scalars, with units."""
        m = self.modes
        op = self.operating_point
        ds = _modes_dataset(m, self.non_oscillating)
        ds["x"] = ((), op.x_m, {"units": "m", "long_name": "collar position from the direct side"})
        ds["load"] = ((), op.load_N, {"units": "N"})
        for s in op.sides:
            ds[f"{s.side}_film"] = ((), s.film_m, {"units": "m", "long_name": "film at the pivot"})
            ds[f"{s.side}_pad_load"] = ((), s.pad_load_N, {"units": "N"})
        ld = self.least_damped
        ds.attrs.update({"stable": int(self.stable), "least_damped_mode": int(m.index(ld)),
                         "rotor_mass_kg": self.rotor_mass_kg,
                         "thermal_perturbation": int(op.thermal_perturbation)})
        return ds


def _inertias(geometry, value, side):
    if value is None:
        value = geometry.pad_inertia_kg_m2
        if value is None:
            raise InputError("pad_inertia_kg_m2", None,
                             f"the pads of {geometry.name!r} ({side}) have no inertia J_pad: give one")
    pair = tuple(value) if isinstance(value, (tuple, list)) else (value, value)
    if len(pair) != 2:
        raise InputError("pad_inertia_kg_m2", value, "a number or (pitch, roll) [kg·m²]")
    for v in pair:
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InputError("pad_inertia_kg_m2", value, "pad inertias must be finite and > 0")
    return float(pair[0]), float(pair[1])


def _nonneg(name, value):
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise InputError(name, value, "must be finite and >= 0")
    return float(value)


def pad_sets(operating_point: OperatingPoint, *, pad_inertia_kg_m2=None, pad_mass_kg=None,
             pad_thickness_m=None, pivot_damping_N_s_m: float = 0.0,
             tilt_damping_N_m_s_rad: float = 0.0) -> tuple[PadSet, PadSet]:
    """The linear pad sets of both sides at an operating point (see :func:`pad_stability`).

    Parameters
    ----------
    operating_point : OperatingPoint
        The static state of both sides.
    pad_inertia_kg_m2 : float or (float, float), optional
        Pitch (and roll) inertia of a pad about its pivot [kg·m²] (> 0); default: the
        geometry's J_pad.
    pad_mass_kg : float, optional
        Pad mass [kg] (> 0); needed, or pad_thickness_m, with a compliant pivot only.
    pad_thickness_m : float, optional
        Pad thickness t [m]: m = ρ·A·t (:func:`pad_mass_from_thickness`).
    pivot_damping_N_s_m : float, optional
        Viscous damping of the pivot in translation [N·s/m] (>= 0).
    tilt_damping_N_m_s_rad : float, optional
        Viscous damping of the pad tilts [N·m·s/rad] (>= 0).

    Returns
    -------
    tuple of PadSet
        (direct, reverse), or the one side carrying a film beside a dry side.

    Raises
    ------
    InputError
        For a missing or invalid inertia, a compliant pivot without pad mass, a bad mass or a
        negative damping.
    """
    out = []
    for state in operating_point.sides:
        j_pitch, j_roll = _inertias(state.geometry, pad_inertia_kg_m2, state.side)
        mass = None
        if math.isfinite(state.pivot_stiffness_N_m):
            if pad_mass_kg is not None:
                if not (isinstance(pad_mass_kg, (int, float)) and math.isfinite(pad_mass_kg)
                        and pad_mass_kg > 0):
                    raise InputError("pad_mass_kg", pad_mass_kg, "must be finite and > 0")
                mass = float(pad_mass_kg)
            elif pad_thickness_m is not None:
                mass = pad_mass_from_thickness(state.geometry, pad_thickness_m)
            else:
                raise InputError("pad_mass_kg", None, "a compliant pivot needs the pad mass: "
                                 "give pad_mass_kg or pad_thickness_m")
        out.append(PadSet(side=state.side, n_pads=state.n_pads, sign=state.sign, K=state.K,
                          C=state.C, pitch_inertia_kg_m2=j_pitch, roll_inertia_kg_m2=j_roll,
                          pivot_stiffness_N_m=state.pivot_stiffness_N_m, pad_mass_kg=mass,
                          pivot_damping_N_s_m=_nonneg("pivot_damping_N_s_m", pivot_damping_N_s_m),
                          tilt_damping_N_m_s_rad=_nonneg("tilt_damping_N_m_s_rad",
                                                         tilt_damping_N_m_s_rad),
                          pivot_radius_m=float(state.geometry.pivot_radius_m),
                          pivot_angle_rad=float(state.geometry.pivot_theta_rad)))
    return tuple(out)


def _prepare(bearing, *, rotor_mass_kg, load_N, pad_inertia_kg_m2, pad_mass_kg,
             pad_thickness_m, pivot, pivot_damping_N_s_m, tilt_damping_N_m_s_rad,
             thermal_perturbation, initial, face=None, static_state=None):
    """Checked inputs, the static state and the pad sets of one bearing (``static_state``:
    that state, already solved for this bearing and load, taken as it is)."""
    if not (isinstance(rotor_mass_kg, (int, float)) and math.isfinite(rotor_mass_kg)
            and rotor_mass_kg > 0):
        raise InputError("rotor_mass_kg", rotor_mass_kg, "must be finite and > 0")
    if pad_mass_kg is not None and not (isinstance(pad_mass_kg, (int, float))
                                        and math.isfinite(pad_mass_kg) and pad_mass_kg > 0):
        raise InputError("pad_mass_kg", pad_mass_kg, "must be finite and > 0")
    if pad_thickness_m is not None:
        pad_mass_from_thickness(bearing.direct, pad_thickness_m)
    for geometry, side in ((bearing.direct, "direct"), (bearing.reverse_geometry, "reverse")):
        _inertias(geometry, pad_inertia_kg_m2, side)
    if static_state is not None:
        if not isinstance(static_state, OperatingPoint):
            raise InputError("static_states", type(static_state).__name__,
                             "must map a bearing's name to its OperatingPoint")
        if (static_state.load_N != float(load_N)
                or static_state.clearance_m != bearing.clearance_m
                or static_state.thermal_perturbation != bool(thermal_perturbation)
                or face is not None):
            raise InputError("static_states", static_state.load_N, (
                f"a static state of another load, clearance or film model (load {load_N!r} N, "
                f"clearance {bearing.clearance_m!r} m asked)"))
        op = static_state
    elif face is None:
        op = solve_operating_point(bearing, load_N=load_N, pivot=pivot,
                                   thermal_perturbation=thermal_perturbation, initial=initial)
    else:
        op = face_operating_point(bearing, face, initial, load_N=load_N, pivot=pivot,
                                  thermal_perturbation=thermal_perturbation)
    sets = pad_sets(op, pad_inertia_kg_m2=pad_inertia_kg_m2, pad_mass_kg=pad_mass_kg,
                    pad_thickness_m=pad_thickness_m, pivot_damping_N_s_m=pivot_damping_N_s_m,
                    tilt_damping_N_m_s_rad=tilt_damping_N_m_s_rad)
    inputs = {"bearing": bearing.describe(), "load_N": float(load_N),
              "rotor_mass_kg": float(rotor_mass_kg),
              "pad_inertia_kg_m2": [s.pitch_inertia_kg_m2 for s in sets],
              "pad_mass_kg": [s.pad_mass_kg for s in sets],
              "pivot_damping_N_s_m": float(pivot_damping_N_s_m),
              "tilt_damping_N_m_s_rad": float(tilt_damping_N_m_s_rad),
              "thermal_perturbation": bool(thermal_perturbation)}
    return op, sets, inputs


def pad_stability(bearing, *, rotor_mass_kg: float, load_N: float = 0.0,
                  pad_inertia_kg_m2=None, pad_mass_kg: float | None = None,
                  pad_thickness_m: float | None = None, pivot=None,
                  pivot_damping_N_s_m: float = 0.0, tilt_damping_N_m_s_rad: float = 0.0,
                  thermal_perturbation: bool = False, initial=None,
                  collar_tilt=None, face: str | None = None,
                  classify: str = "all") -> PadStabilityResult:
    """Eigenvalues of the collar with every pad of both sides of ``bearing`` at a static thrust.

    Parameters
    ----------
    bearing : DoubleSidedBearing
        Pads, clearance, oil, speed and inlet temperature (THD pad solutions of its options).
    rotor_mass_kg : float
        Axial mass m_r of the rotor lumped at the collar [kg] (> 0).
    load_N : float
        Net static thrust [N]; > 0 carried by the direct side (0: both sides on their preload).
    pad_inertia_kg_m2 : float or (float, float), optional
        Pitch (and roll) inertia of a pad about its pivot [kg·m²]; default: the geometry's
        J_pad for both axes. Must be > 0.
    pad_mass_kg, pad_thickness_m : float, optional
        Pad mass [kg], or its thickness [m] (m = ρ·A·t, :func:`pad_mass_from_thickness`);
        needed only with a compliant pivot.
    pivot : RigidPivot, LinearPivot, HertzPivot or dict, optional
        Overrides ``bearing.pivot`` (default rigid).
    pivot_damping_N_s_m, tilt_damping_N_m_s_rad : float
        Viscous damping of the pivot in translation [N·s/m] and rotation [N·m·s/rad] (≥ 0).
    thermal_perturbation : bool
        Quasi-static THD film stiffness instead of the frozen-temperature one (assumption A3).
    initial : OperatingPoint, BearingCurves or (BearingCurves, OperatingPoint), optional
        Warm start only (the result does not depend on it within the Newton tolerances): a
        neighbouring point's ``result.operating_point``, or the bearing's curves
        (``thrustdyn.bearing.compute_curves(bearing)``, same clearance and pivot), whose
        equilibrium at ``load_N`` starts the Newton of the static state one or two steps
        from convergence (:func:`~thrustdyn.models.pad_stability.solve_operating_point`).
    collar_tilt : CollarTilt, optional
        The collar's two tilts as DOFs, with its diametral inertia and the rotor's tilt
        restraint at the collar (:class:`~thrustdyn.models.pad_stability.linear.CollarTilt`);
        None: the collar moves axially only.
    face : {"direct", "reverse"}, optional
        The collar on that face of a dead band, the other side dry (a directed supply's side
        beyond its starved branch: no film, so no pads in the model):
        :func:`~thrustdyn.models.pad_stability.operating_point.face_operating_point`, with
        ``initial`` the bearing's BearingCurves (required). None: both sides carry.
    classify : {"all", "least damped"}
        "least damped": ``modes`` holds the least damped mode only and ``non_oscillating``
        the real roots that do not decay, labelled as among all (``linear.modes_and_roots``;
        a stability map's point: ``least_damped`` and ``stable`` as with "all").

    Returns
    -------
    PadStabilityResult
        ``modes`` (frequency_Hz, damping_ratio, growth_rate_1_s, kind, side, wave_number),
        ``least_damped``, ``stable``, ``to_dataset()``, ``to_dict()``.

    Raises
    ------
    InputError (naming the field), FilmClosureError, ConvergenceError.

    Notes
    -----
    M·ü + C·u̇ + K·u = 0 assembled in ``linear.assemble``; eigenvalues of the generalised
    state-space pencil (module ``linear``). Assumptions A1–A5 in this module's docstring.
    """
    op, sets, inputs = _prepare(bearing, rotor_mass_kg=rotor_mass_kg, load_N=load_N,
                                pad_inertia_kg_m2=pad_inertia_kg_m2, pad_mass_kg=pad_mass_kg,
                                pad_thickness_m=pad_thickness_m, pivot=pivot,
                                pivot_damping_N_s_m=pivot_damping_N_s_m,
                                tilt_damping_N_m_s_rad=tilt_damping_N_m_s_rad,
                                thermal_perturbation=thermal_perturbation, initial=initial,
                                face=face)
    system = assemble(sets, float(rotor_mass_kg), collar_tilt=collar_tilt)
    found, roots = modes_and_roots(system, classify)
    return PadStabilityResult(modes=found, operating_point=op, system=system,
                              rotor_mass_kg=float(rotor_mass_kg), inputs=inputs,
                              non_oscillating=roots)


def _modes_dataset(mode_list, roots=()) -> xr.Dataset:
    """Modes along dim ``mode`` with units: natural and damped frequency, damping ratio,
    growth rate, kind, side, wave number, pattern and the shares of the modal kinetic energy;
    the real roots along ``non_oscillating`` (decay rate, kind)."""
    m = mode_list
    data = {
        "natural_frequency": ("mode", [x.natural_frequency_Hz for x in m],
                              {"units": "Hz", "long_name": "|lambda|/2pi"}),
        "damped_frequency": ("mode", [x.damped_frequency_Hz for x in m],
                             {"units": "Hz", "long_name": "Im lambda/2pi"}),
        "damping_ratio": ("mode", [x.damping_ratio for x in m], {"units": "1"}),
        "growth_rate": ("mode", [x.growth_rate_1_s for x in m], {"units": "s-1",
                        "long_name": "real part of the eigenvalue"}),
        "kind": ("mode", [x.kind for x in m], {"units": "1"}),
        "side": ("mode", [x.side for x in m], {"units": "1"}),
        "wave_number": ("mode", [x.wave_number for x in m], {"units": "1",
                        "long_name": "circumferential waves of the pad pattern (0: in phase)"}),
    }
    groups = ["collar axial", "pad axial", "pad pitch", "pad roll", "direct side",
              "reverse side", "in-phase pads"]
    if m and "collar tilt" in m[0].energy_fractions:
        groups.append("collar tilt")
    for group in groups:
        data[f"energy_{group.replace(' ', '_').replace('-', '_')}"] = (
            "mode", [x.energy_fractions[group] for x in m],
            {"units": "1", "long_name": f"share of the modal kinetic energy: {group}"})
    data["pattern"] = ("mode", [x.pattern for x in m], {"units": "1"})
    data["non_oscillating_decay_rate"] = (
        "non_oscillating", np.array([r.decay_rate_1_s for r in roots], dtype=float),
        {"units": "s-1", "long_name": "decay rate -lambda of a real root (not a mode)"})
    data["non_oscillating_kind"] = ("non_oscillating", np.array([r.kind for r in roots],
                                                                dtype=str), {"units": "1"})
    return xr.Dataset(data, coords={"mode": ("mode", np.arange(len(m)), {"units": "1"}),
                                    "non_oscillating": np.arange(len(roots))})


@dataclasses.dataclass(frozen=True, eq=False)
class ShaftPadStabilityResult(_ModesOfAnOperatingPoint):
    """Modes of a rigid rotor's axial motion with every pad of every installed bearing.

    Attributes
    ----------
    modes : tuple of Mode
        Every oscillating mode, sorted by damped frequency; the pad sets are labelled
        ``"<bearing> direct"`` and
        ``"<bearing> reverse"`` (``Mode.side``).
    operating_points : dict of str to OperatingPoint
        The static state of each bearing (each carries the whole static thrust).
    system : LinearSystem
        The assembled M, C, K.
    rotor_mass_kg : float
        Axial rotor mass [kg].
    inputs : dict
        JSON-able inputs.
    non_oscillating : tuple of NonOscillatingRoot
        The real roots (not modes), by decay rate [1/s].
    """

    modes: tuple[Mode, ...]
    operating_points: dict
    system: LinearSystem
    rotor_mass_kg: float
    inputs: dict
    non_oscillating: tuple = ()

    def to_dict(self) -> dict:
        """{"modes": [...], "least_damped": {...}, "stable": bool, "operating_points": {...}}."""
        return {
            "modes": [m.to_dict() for m in self.modes],
            "non_oscillating": [r.to_dict() for r in self.non_oscillating],
            "least_damped": self.least_damped.to_dict(),
            "stable": bool(self.stable),
            "operating_points": {name: _operating_point_summary(op)
                                 for name, op in self.operating_points.items()},
            "rotor_mass_kg": self.rotor_mass_kg,
        }

    def to_dataset(self) -> xr.Dataset:
        """Modes along dim ``mode`` (units) and each bearing's films as scalars."""
        ds = _modes_dataset(self.modes, self.non_oscillating)
        for name, op in self.operating_points.items():
            for s in op.sides:
                ds[f"{name}_{s.side}_film"] = ((), s.film_m, {"units": "m",
                                                               "long_name": "film at the pivot"})
        ds.attrs.update({"stable": int(self.stable),
                         "least_damped_mode": int(self.modes.index(self.least_damped)),
                         "rotor_mass_kg": self.rotor_mass_kg,
                         "bearings": ", ".join(self.operating_points)})
        return ds


_OPTION_DEFAULTS = {"pad_inertia_kg_m2": None, "pad_mass_kg": None, "pad_thickness_m": None,
                    "pivot": None, "pivot_damping_N_s_m": 0.0, "tilt_damping_N_m_s_rad": 0.0,
                    "thermal_perturbation": False}


def shaft_pad_stability(bearings, *, rotor_mass_kg: float, load_N: float = 0.0,
                        initial=None, static_states=None, classify: str = "all",
                        **options) -> ShaftPadStabilityResult:
    """Eigenvalues of a rigid rotor's axial motion on every pad of several bearings.

    The rotor (mass m_r, one axial DOF) carries the collars of all the bearings; each bearing
    carries the whole static thrust ``load_N`` (the rig's loader: the load passes from the
    loaded housing through every bearing, ``static_load_mode = "loader"``). Only the
    in-phase pad patterns couple to the collar, through s²·Z = Z, so a bearing's orientation
    does not change the modes. With one bearing this is :func:`pad_stability`.

    Parameters
    ----------
    bearings : mapping of str to DoubleSidedBearing
        The installed bearings by name (labels of the pad sets).
    rotor_mass_kg : float
        Axial rotor mass [kg] (> 0).
    load_N : float
        Static thrust carried by each bearing [N].
    initial : mapping of str to (OperatingPoint, BearingCurves or a pair of them), optional
        Warm start per bearing (see :func:`pad_stability`).
    static_states : mapping of str to OperatingPoint, optional
        Per bearing, its static state at ``load_N`` already solved (``result.operating_points``
        of an earlier call with that bearing, the same load and film model, e.g. on its own):
        taken as it is, not solved again. Each bearing carries the whole thrust whatever else
        is installed (A6), so its static state does not depend on the other bearings.
    classify : {"all", "least damped"}
        As in :func:`pad_stability`.
    **options
        pad_inertia_kg_m2, pad_mass_kg, pad_thickness_m, pivot, pivot_damping_N_s_m,
        tilt_damping_N_m_s_rad, thermal_perturbation, as in :func:`pad_stability`.

    Returns
    -------
    ShaftPadStabilityResult

    Raises
    ------
    InputError, FilmClosureError, ConvergenceError.
    """
    if not bearings:
        raise InputError("bearings", bearings, "give at least one bearing")
    initial = initial or {}
    static_states = static_states or {}
    sets, ops, inputs = [], {}, {}
    for name, bearing in bearings.items():
        settings = {**_OPTION_DEFAULTS, **options}
        unknown = set(options) - set(_OPTION_DEFAULTS)
        if unknown:
            raise InputError(sorted(unknown)[0], options[sorted(unknown)[0]],
                             f"not an option of pad_stability ({sorted(_OPTION_DEFAULTS)})")
        op, pair, inputs[name] = _prepare(bearing, rotor_mass_kg=rotor_mass_kg, load_N=load_N,
                                          initial=initial.get(name),
                                          static_state=static_states.get(name), **settings)
        ops[name] = op
        label = "" if len(bearings) == 1 else f"{name} "
        sets += [dataclasses.replace(ps, side=f"{label}{ps.side}") for ps in pair]
    system = assemble(sets, float(rotor_mass_kg))
    found, roots = modes_and_roots(system, classify)
    return ShaftPadStabilityResult(modes=found, operating_points=ops, system=system,
                                   rotor_mass_kg=float(rotor_mass_kg), inputs=inputs,
                                   non_oscillating=roots)
