"""Settings of the main job: the case's [studies] table read into RigSettings (every field
optional), the --quick overlay, and the stages and Table 4 studies they are keyed by."""

from __future__ import annotations

import math
import warnings
from typing import Annotated, Any, ClassVar

import numpy as np
from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError, \
    model_validator

from thrustdyn.case import Case
from thrustdyn.errors import InputError, RenamedFieldWarning, input_error_from_validation
from thrustdyn.limits import FREQUENCIES, SPEEDS, SizeLimit
from thrustdyn.parameter_sets.table4 import TABLE4

STAGES = ("pad_maps", "bearing_curves", "frequency_response", "waterfalls", "lateral", "chain",
          "coupled", "transient", "summary", "stability", "flow", "nonsmooth", "limit_cycles",
          "ssv")
TABLE4_STUDIES = ("load", "clearance", "temperature", "speed")
TABLE4_TITLES = {key: TABLE4[key].title for key in TABLE4_STUDIES}
WATERFALL_MAPS = TABLE4_STUDIES + ("flow",)
"""The waterfalls stage's maps: the four Table 4 studies and the oil flow rate study."""
STAGE_SETTINGS = {
    "pad_maps": ("pad_maps",),
    "bearing_curves": ("bearing_curves", "waterfalls"),
    "frequency_response": ("bearing_curves", "frequency_response"),
    "waterfalls": ("bearing_curves", "frequency_response", "waterfalls"),
    "lateral": ("bearing_curves", "lateral"),
    "chain": ("bearing_curves", "chain"),
    "coupled": ("bearing_curves", "coupled"),
    "transient": ("bearing_curves", "frequency_response", "lateral", "transient"),
    "summary": ("bearing_curves", "frequency_response", "waterfalls", "lateral"),
    "stability": ("bearing_curves", "waterfalls", "stability"),  # rows start from those curves
    "flow": (),
    "nonsmooth": ("nonsmooth",),
    "limit_cycles": ("limit_cycles",),
    "ssv": ("nonsmooth", "limit_cycles", "ssv"),
}
"""The [studies] sub-tables each stage's result depends on (its own and its inputs')."""


def _within(limit: SizeLimit):
    """A pydantic check of a count against a size limit (its estimate in the error)."""
    def check(n: int) -> int:
        reason = limit.excess(n)
        if reason is not None:
            raise ValueError(reason)
        return n
    return AfterValidator(check)


FrequencyCount = Annotated[int, _within(FREQUENCIES)]
"""A number of frequencies, at most :data:`thrustdyn.limits.FREQUENCIES`."""
SpeedCount = Annotated[int, _within(SPEEDS)]
"""A number of speeds, at most :data:`thrustdyn.limits.SPEEDS`."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class PadMapSettings(_Strict):
    """[studies.pad_maps]: side_load_kN, the load of one side (all pads) [kN].

    Attributes
    ----------
    side_load_kN : float
        Load of one side (all pads) of Figs. 8-9 [kN], > 0.
    """

    side_load_kN: float = Field(10.0, gt=0, description="Load of one side (all pads), Figs. 8-9")


class CurveSettings(_Strict):
    """[studies.bearing_curves]: n_positions, collar positions per curve.

    Attributes
    ----------
    n_positions : int
        Collar positions per curve, 5 to 401.
    """

    n_positions: int = Field(41, ge=5, le=401, description="Collar positions per curve")


class ResponseSettings(_Strict):
    """[studies.frequency_response]: the Fig. 12 load family [kN], the maps' frequency grid,
    harmonics (None: the case's [excitation]) and the backbones (points, largest amplitude as
    a fraction of the smallest film margin at rest).

    Attributes
    ----------
    load_family_kN : list of float
        Static loads of the Fig. 12 family [kN].
    n_frequencies : int
        Points of the maps' common frequency grid.
    harmonics : int or None
        Harmonic order H, 1 to 40 (None: the case's [excitation]).
    backbone_points : int
        Points per backbone.
    backbone_max_fraction : float
        Largest backbone amplitude / smallest film margin at rest [-], in (0, 1).
    """

    load_family_kN: list[float] = Field(
        [0.0, 2.0, 4.0, 6.0, 8.0, 10.0], min_length=1,
        description="Static loads of the Fig. 12 family (best a subset of the load map's values: "
                    "the responses are then shared)")
    n_frequencies: FrequencyCount = Field(201, ge=2, description="Common frequency grid of the maps")
    harmonics: int | None = Field(None, ge=1, le=40, description="None: the case's [excitation]")
    backbone_points: int = Field(12, ge=2)
    backbone_max_fraction: float = Field(
        0.45, gt=0, lt=1, description="Largest backbone amplitude / smallest margin at rest")


class SweepValues(_Strict):
    """The swept values of one sweep (in its parameter's unit: kN, µm, °C, rpm, l/min) and the
    fixed excitation frequency of its Fig. 14 extraction [Hz] (None: chosen by the stage).

    Attributes
    ----------
    values : list of float
        The study's values [kN, µm, °C or rpm].
    at_frequency_Hz : float or None
        Fixed excitation frequency of the Fig. 14 extraction [Hz] (None: the linearised
        natural frequency at the nominal value if in the band, else the crest frequency
        there).
    """

    values: list[float] = Field(min_length=1)
    at_frequency_Hz: float | None = Field(
        None, gt=0, description="Fixed excitation frequency of the Fig. 14 extraction (None: "
                                "the linearised natural frequency at the nominal value if in "
                                "the band, else the crest frequency there)")


def _values(start, stop, step):
    return [float(v) for v in np.arange(start, stop + 0.5 * step, step)]


class WaterfallSettings(_Strict):
    """[studies.waterfalls]: the values of the four Table 4 studies (load [kN], clearance
    [µm], inlet temperature [°C], speed [rpm]) and of the oil flow rate study [l/min per
    bearing] (``thrustdyn.parameter_sets.table4.FLOW_SWEEP``).

    Attributes
    ----------
    load : SweepValues
        Static loads [kN].
    clearance : SweepValues
        Total axial floats [µm].
    temperature : SweepValues
        Oil inlet temperatures [°C].
    speed : SweepValues
        Shaft speeds [rpm].
    flow : SweepValues
        Oil supplies of each bearing [l/min].
    """

    load: SweepValues = SweepValues(values=_values(0.0, 10.0, 1.0))
    clearance: SweepValues = SweepValues(values=[260.0, 345.0, 430.0, 515.0, 600.0])
    temperature: SweepValues = SweepValues(values=_values(40.0, 75.0, 5.0))
    speed: SweepValues = SweepValues(values=_values(6000.0, 15000.0, 1000.0))
    flow: SweepValues = SweepValues(values=[100.0, 166.6, 270.0, 600.0, 1000.0, 1500.0])


class LateralSettings(_Strict):
    """[studies.lateral]: speed range [rpm] and points of the Campbell diagram, modes kept.

    Attributes
    ----------
    speed_min_rpm, speed_max_rpm : float
        Speed range of the Campbell diagram [rpm].
    n_speeds : int
        Number of speeds (>= 2).
    n_modes : int
        Modes kept per speed, 2 to 40.
    """

    speed_min_rpm: float = Field(6000.0, ge=0)
    speed_max_rpm: float = Field(15000.0, gt=0)
    n_speeds: SpeedCount = Field(31, ge=2)
    n_modes: int = Field(8, ge=2, le=40)


class ChainSettings(_Strict):
    """[studies.chain]: support stiffnesses of bearing #2 [N/m] and per-pad pivot
    stiffnesses [N/m] (inf = rigid) of the chain stiffness study.

    Attributes
    ----------
    support_stiffness_N_m : list of float
        Support stiffness values of bearing #2 [N/m].
    pivot_stiffness_N_m : list of float
        Per-pad pivot stiffness values [N/m] (inf = rigid).
    """

    support_stiffness_N_m: list[float] = Field(
        [float(v) for v in np.geomspace(1e7, 1e11, 9)], min_length=1)
    pivot_stiffness_N_m: list[float] = Field(
        [math.inf, 1e9, 3e8], min_length=1,
        description="Per-pad pivot stiffness, inf = rigid (softer pivots deflect more than the "
                    "curves' film range allows at 1e8 N/m: the chain layer refuses them)")


class CoupledSettings(_Strict):
    """[studies.coupled]: the coupled axial–lateral rotor (thrustdyn.studies.coupled): axial
    probe (radius [mm], angle [deg]), pad misalignment [mrad], Campbell speeds [rpm], the band
    of the mode table and responses [Hz], and the nonlinear responses (static load [kN] of
    their operating point, harmonics, lateral force [N], balance grade [mm/s], periods of the
    time integration).

    Attributes
    ----------
    probe_radius_mm, probe_angle_deg : float
        Axial probe on the collar face: radius [mm], angle from x towards y [°].
    misalignment_mrad : float
        Static tilt of the pads [mrad].
    speed_min_rpm, speed_max_rpm : float
        Campbell speed range [rpm].
    n_speeds : int
        Campbell speeds.
    band_Hz : list of float
        Band of the mode table and the responses [Hz].
    n_frequencies : int
        Frequencies of the receptances.
    nonlinear_static_load_kN : float
        Static load of the nonlinear responses [kN].
    harmonics : int
        Harmonic order of the nonlinear responses.
    lateral_force_N : float
        Amplitude of the lateral harmonic force [N].
    balance_grade_mm_s : float
        ISO 1940 balance grade G [mm/s] of the unbalance response.
    spectrum_periods : int
        Excitation periods of the time integration behind the probe spectrum (even).
    """

    probe_radius_mm: float = Field(120.0, gt=0, description="Probe radius on the collar face")
    probe_angle_deg: float = Field(0.0, description="Probe angle from x towards y")
    misalignment_mrad: float = Field(0.0, ge=0, description="Static tilt of the pads")
    speed_min_rpm: float = Field(6000.0, ge=0)
    speed_max_rpm: float = Field(15000.0, gt=0)
    n_speeds: SpeedCount = Field(31, ge=2)
    band_Hz: list[float] = Field([50.0, 300.0], min_length=2, max_length=2)
    n_frequencies: FrequencyCount = Field(251, ge=2, description="Frequencies of the receptances")
    nonlinear_static_load_kN: float = Field(
        5.0, ge=0, description="Static load of the nonlinear responses (a loaded collar: the "
                               "two sides' curvatures differ, the quadratic tilt term acts)")
    harmonics: int = Field(3, ge=2, le=12)
    lateral_force_N: float = Field(700.0, gt=0)
    balance_grade_mm_s: float = Field(2.5, ge=0, description="ISO 1940 balance grade G")
    spectrum_periods: int = Field(8, ge=8, multiple_of=2,
                                  description="Periods of the time integration (even)")


class TransientSettings(_Strict):
    """[studies.transient]: the trapezoidal load law (level [kN], phases [s]) and the time
    integrator (method, rtol, stored samples per excitation cycle).

    Attributes
    ----------
    level_kN : float
        Top of the trapezoid, from 0 kN [kN].
    lead_s : float
        Time at 0 kN before the ramp up [s].
    ramp_up_s, hold_s, ramp_down_s : float
        Durations of the ramp up, the hold and the ramp down [s].
    tail_s : float
        Time at 0 kN after the ramp down [s].
    method : str
        Integrator (thrustdyn.solvers.time_integration.INTEGRATORS): "Trapezoidal" (default;
        trapezoidal rule over windows solved at once on the vectorised force laws, Richardson
        error control) or a solve_ivp method (LSODA, Radau, BDF, DOP853, RK45).
    rtol : float
        Relative tolerance of the integrator [-]; when not given, the method's default
        (RTOL_BY_METHOD: 1e-3 for Trapezoidal, whose rtol bounds the estimated global error
        of its order-2 solution while the extrapolated order-4 one is stored; 1e-6 for the
        solve_ivp methods, whose rtol bounds the local error per step).
    points_per_cycle : int
        Stored samples per excitation cycle (>= 8).
    """

    RTOL_BY_METHOD: ClassVar[dict[str, float]] = {"Trapezoidal": 1e-3}
    """rtol when not given, per method (1e-6 for the others)."""

    level_kN: float = Field(10.0, gt=0, description="Top of the trapezoid (from 0 kN)")
    lead_s: float = Field(0.02, ge=0, description="At 0 kN before the ramp up")
    ramp_up_s: float = Field(0.15, gt=0)
    hold_s: float = Field(0.05, ge=0)
    ramp_down_s: float = Field(0.15, gt=0)
    tail_s: float = Field(0.02, ge=0, description="At 0 kN after the ramp down")
    method: str = Field("Trapezoidal", description="Trapezoidal, LSODA, Radau, BDF, DOP853 or "
                        "RK45 (thrustdyn.solvers.time_integration.INTEGRATORS)")
    rtol: float = Field(1e-6, gt=0, lt=1e-2, description="Relative tolerance; default per "
                        "method (RTOL_BY_METHOD)")
    points_per_cycle: int = Field(32, ge=8, description="Stored samples per excitation cycle")

    @model_validator(mode="before")
    @classmethod
    def _rtol_of_the_method(cls, data: Any) -> Any:
        """rtol not given: the method's default (RTOL_BY_METHOD, else 1e-6)."""
        if isinstance(data, dict) and "rtol" not in data:
            method = data.get("method", cls.model_fields["method"].default)
            data = {**data, "rtol": cls.RTOL_BY_METHOD.get(method, 1e-6)}
        return data


class StabilitySettings(_Strict):
    """[studies.stability]: the grids of the two pad-stability maps of each Table 4 case
    (static load [kN] × clearance [µm] at the case's speed and inlet temperature; inlet
    temperature [°C] × speed [rpm] at its load and clearance) and the pivot's rotational
    damping [N·m·s/rad] (0: a frictionless pivot).

    Attributes
    ----------
    load_kN : list of float
        Static loads of the (load, clearance) map [kN], carried by each installed bearing.
    clearance_um : list of float
        Axial clearances of that map [µm].
    inlet_temperature_C : list of float
        Oil inlet temperatures of the (temperature, speed) map [°C].
    speed_rpm : list of float
        Shaft speeds of that map [rpm].
    tilt_damping_N_m_s_rad : float
        Rotational damping of each pivot [N·m·s/rad].
    """

    load_kN: list[float] = Field([float(v) for v in np.linspace(0.0, 10.0, 6)], min_length=1,
                                 description="Static load carried by each installed bearing")
    clearance_um: list[float] = Field([260.0, 345.0, 430.0, 515.0, 600.0], min_length=1)
    inlet_temperature_C: list[float] = Field(
        [float(v) for v in np.linspace(40.0, 75.0, 6)], min_length=1)
    speed_rpm: list[float] = Field([6000.0, 8250.0, 10500.0, 12750.0, 15000.0], min_length=1)
    tilt_damping_N_m_s_rad: float = Field(0.0, ge=0, description="Pivot rotational damping")


class NonsmoothSettings(_Strict):
    """[studies.nonsmooth]: the static loads of the (load, flow) grid [kN], the backbones'
    release heights [µm], the face runout [µm] and the frequency bins of the response
    envelopes.

    Attributes
    ----------
    load_kN : list of float
        Static loads on the direct face [kN], > 0 (formerly ``loads_kN``).
    backbone_heights_um : list of float
        Release heights above the static position [µm], increasing, > 0.
    runout_um : float
        Axial runout of the collar face at the pivot radius, zero-to-peak [µm] (an assumed
        input: no runout is measured in the paper).
    n_frequencies : int
        Bins of the forced-response envelopes over the case's band.
    lift_off_frequencies_Hz : list of float
        Excitation frequencies [Hz] > 0 at which the lift-off motion is integrated (per case,
        the lift-off point nearest the rig's supply at the lowest load; empty: none).
    """

    load_kN: list[float] = Field([0.2, 0.5, 1.0, 2.0, 5.0, 10.0], min_length=1,
                                 description="Static loads of the (load, flow) grid")
    backbone_heights_um: list[float] = Field(
        [0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0], min_length=2,
        description="Backbone release heights above the static position")
    runout_um: float = Field(5.0, ge=0, description="Collar face runout at the pivot radius, "
                                                     "0-pk (assumed)")
    n_frequencies: FrequencyCount = Field(43, ge=2, description="Bins of the envelopes")
    lift_off_frequencies_Hz: list[float] = Field(
        [165.0], description="Excitation frequencies of the lift-off time integration (one "
        "point per case; ~15 s of CPU each)")

    @model_validator(mode="after")
    def _positive_increasing(self):
        if any(not v > 0 for v in self.load_kN):
            raise ValueError("load_kN must be > 0")
        if any(not v > 0 for v in self.lift_off_frequencies_Hz):
            raise ValueError("lift_off_frequencies_Hz must be > 0")
        h = self.backbone_heights_um
        if any(not v > 0 for v in h) or any(b <= a for a, b in zip(h, h[1:])):
            raise ValueError("backbone_heights_um must be increasing and > 0")
        return self


class LimitCycleSettings(_Strict):
    """[studies.limit_cycles]: the (load × flow) map of each Table 4 case's Hopf points and
    limit cycles (stages/limit_cycles.py).

    Attributes
    ----------
    load_kN : list of float
        Static loads of the map [kN] (a Hopf point is sought between neighbours).
    flow_l_min : list of float
        Directed oil supplies per bearing [l/min] (formerly ``flows_l_min``).
    n_steps : int
        Scan intervals of each Hopf search between two loads.
    harmonics : int
        Harmonics of the cycles.
    max_points : int
        Points per limit-cycle branch.
    n_film, n_tilt : int
        Film table nodes of the nonlinear model.
    flow_tol_l_min : float
        Tolerance of a change of stability located between two supplies [l/min].
    crossing_cycles_load_kN : list of float
        Loads of the map at whose located crossings along the supply the nonlinear model's
        Hopf point (ℓ₁, criticality) and cycles are computed [kN] (each about five table
        builds and the branch: 58 s of CPU with 100 points at 2 kN; empty: none).
    crossing_node_step_l_min : float
        The nodes' spacing about such a crossing, the tables interpolated between [l/min].
    crossing_time_check : bool
        Check the largest stable cycle at such a crossing against time integration.
    crossing_max_points : int
        Points of the branch of cycles from such a crossing (the tables are built before
        it: a point costs its harmonic balance and Floquet multipliers, ~0.3 s).
    """

    load_kN: list[float] = Field([0.0, 1.0, 2.0, 3.0, 5.0], min_length=2)
    flow_l_min: list[float] = Field([1500.0, 1600.0, 1700.0], min_length=1)
    n_steps: int = Field(2, ge=1)
    harmonics: int = Field(3, ge=1)
    max_points: int = Field(20, ge=2)
    n_film: int = Field(9, ge=5)
    n_tilt: int = Field(7, ge=5)
    flow_tol_l_min: float = Field(0.5, gt=0)
    crossing_cycles_load_kN: list[float] = Field([2.0])
    crossing_node_step_l_min: float = Field(25.0, gt=0)
    crossing_time_check: bool = True
    crossing_max_points: int = Field(50, ge=2)


class SsvSettings(_Strict):
    """[studies.ssv]: the coarse SSV map of each Table 4 case (thrustdyn.studies.ssv): its
    static loads [kN], oil supplies per bearing [l/min] (default the flow stage's, whose
    curves the cache then holds) and whether the linear collar + pads model runs per point.

    Attributes
    ----------
    load_kN : list of float
        Static loads of the map [kN].
    flow_l_min : list of float
        Oil supply per bearing [l/min], in each arrangement (directed and flooded housing).
    pad_stability : bool
        Evaluate the pad instability per point (0.5 s per bearing).
    subharmonic : bool
        Sub-harmonic / quasi-periodic windows per point (from the nonsmooth stage where its
        grid covers the point, else by harmonic balance; with the 1X runout's lines).
    limit_cycle : bool
        Limit cycles per point (from the limit_cycles stage where its grid covers the point,
        else sought where the linear collar + pads model is unstable).
    time_integration : bool
        At an unstable point with no Hopf point along the load, also integrate the motion
        from the perturbed static state (default off: 36 s of CPU at 2 kN, more than 4 min
        at 0 kN (unfinished), at bearing #2, 600 µm, 1500 l/min directed; the change of
        stability along the flow is located either way).
    """

    load_kN: list[float] = Field([0.0, 5.0, 10.0], min_length=1,
                                 description="Static axial load of the map")
    flow_l_min: list[float] = Field([100.0, 166.6, 270.0, 600.0, 1500.0], min_length=1,
                                    description="Oil supply per bearing of the map")
    pad_stability: bool = True
    subharmonic: bool = True
    limit_cycle: bool = True
    time_integration: bool = False


class RigSettings(_Strict):
    """Every choice of the main job; the case's [studies] table overrides any of them.

    Attributes
    ----------
    pad_maps : PadMapSettings
    bearing_curves : CurveSettings
    frequency_response : ResponseSettings
    waterfalls : WaterfallSettings
    lateral : LateralSettings
    chain : ChainSettings
    transient : TransientSettings
    stability : StabilitySettings
    nonsmooth : NonsmoothSettings
    limit_cycles : LimitCycleSettings
    ssv : SsvSettings
        The settings of each stage (its [studies.<stage>] table).
    """

    pad_maps: PadMapSettings = PadMapSettings()
    bearing_curves: CurveSettings = CurveSettings()
    frequency_response: ResponseSettings = ResponseSettings()
    waterfalls: WaterfallSettings = WaterfallSettings()
    lateral: LateralSettings = LateralSettings()
    chain: ChainSettings = ChainSettings()
    coupled: CoupledSettings = CoupledSettings()
    transient: TransientSettings = TransientSettings()
    stability: StabilitySettings = StabilitySettings()
    nonsmooth: NonsmoothSettings = NonsmoothSettings()
    limit_cycles: LimitCycleSettings = LimitCycleSettings()
    ssv: SsvSettings = SsvSettings()


QUICK_SETTINGS: dict[str, Any] = {
    "bearing_curves": {"n_positions": 11},
    "frequency_response": {"load_family_kN": [0.0, 10.0], "n_frequencies": 41, "harmonics": 3,
                           "backbone_points": 4},
    "waterfalls": {"load": {"values": [0.0, 10.0]}, "clearance": {"values": [260.0, 600.0]},
                   "temperature": {"values": [55.0, 75.0]},
                   "speed": {"values": [9000.0, 14000.0]}, "flow": {"values": [900.0, 1500.0]}},
    "lateral": {"n_speeds": 4, "n_modes": 4},
    "chain": {"support_stiffness_N_m": [1e8, 1e10], "pivot_stiffness_N_m": [math.inf, 3e8]},
    "coupled": {"n_speeds": 4, "n_frequencies": 41, "harmonics": 2},
    "transient": {"lead_s": 0.001, "ramp_up_s": 0.005, "hold_s": 0.002, "ramp_down_s": 0.005,
                  "tail_s": 0.001, "points_per_cycle": 16},
    "stability": {"load_kN": [0.0, 10.0], "clearance_um": [260.0, 600.0],
                  "inlet_temperature_C": [40.0, 75.0], "speed_rpm": [6000.0, 15000.0]},
    "nonsmooth": {"load_kN": [0.5, 10.0], "backbone_heights_um": [1.0, 10.0],
                  "n_frequencies": 11, "lift_off_frequencies_Hz": []},
    "limit_cycles": {"load_kN": [0.0, 5.0], "flow_l_min": [1500.0], "max_points": 4,
                     "n_film": 7, "n_tilt": 5, "crossing_cycles_load_kN": []},
    "ssv": {"load_kN": [0.0, 10.0], "flow_l_min": [166.6, 1500.0], "pad_stability": False},
}
QUICK_PAD_SOLVER = {"n_r": 9, "n_theta": 11}
"""--quick: a coarse pad grid (the case's other pad options kept)."""


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


RENAMED_FIELDS: dict[tuple[str, str], str] = {
    ("nonsmooth", "loads_kN"): "load_kN",
    ("limit_cycles", "flows_l_min"): "flow_l_min",
}
"""Former names of [studies] fields, (table, old name) -> new name: one name per concept (a
grid of loads is ``load_kN``, of flows ``flow_l_min``, in every table)."""


def with_current_names(studies: dict) -> dict:
    """The [studies] table with every former field name (RENAMED_FIELDS) read as its new one,
    a :class:`~thrustdyn.errors.RenamedFieldWarning` for each.

    Parameters
    ----------
    studies : dict
        The case's [studies] table.

    Returns
    -------
    dict
        A copy with the new names (the input is not changed).

    Raises
    ------
    InputError
        If a table gives both the old and the new name.
    """
    out = dict(studies)
    for (table, old), new in RENAMED_FIELDS.items():
        sub = out.get(table)
        if not isinstance(sub, dict) or old not in sub:
            continue
        if new in sub:
            raise InputError(f"studies.{table}.{old}", sub[old],
                             f"is the former name of studies.{table}.{new}, also given")
        warnings.warn(f"studies.{table}.{old} is read as studies.{table}.{new} "
                      "(its new name)", RenamedFieldWarning, stacklevel=2)
        out[table] = {(new if key == old else key): value for key, value in sub.items()}
    return out


def rig_settings(case: Case, quick: bool = False) -> RigSettings:
    """RigSettings from the case's [studies] table, with QUICK_SETTINGS on top if quick.

    Parameters
    ----------
    case : Case
        The case (its ``studies`` table; every field optional).
    quick : bool
        Overlay QUICK_SETTINGS (the user's table is validated first either way).

    Returns
    -------
    RigSettings

    Raises
    ------
    InputError
        Naming the first bad field (``studies.<table>.<field>``).
    """
    def validated(data):
        try:
            return RigSettings.model_validate(data)
        except ValidationError as error:
            raise input_error_from_validation(error, "studies") from None

    studies = with_current_names(dict(case.studies))
    settings = validated(studies)  # the user's table is checked even with quick
    if quick:
        settings = validated(_merge(studies, QUICK_SETTINGS))
    from thrustdyn.solvers.time_integration import INTEGRATORS

    if settings.transient.method not in INTEGRATORS:
        raise InputError("studies.transient.method", settings.transient.method,
                         f"must be one of {tuple(INTEGRATORS)}")
    cs = settings.coupled
    if cs.speed_max_rpm < cs.speed_min_rpm:
        raise InputError("studies.coupled.speed_max_rpm", cs.speed_max_rpm,
                         f"must be >= speed_min_rpm = {cs.speed_min_rpm}")
    if not 0 < cs.band_Hz[0] < cs.band_Hz[1]:
        raise InputError("studies.coupled.band_Hz", cs.band_Hz, "need 0 < min < max")
    lat = settings.lateral
    if lat.speed_max_rpm < lat.speed_min_rpm:
        raise InputError("studies.lateral.speed_max_rpm", lat.speed_max_rpm,
                         f"must be >= speed_min_rpm = {lat.speed_min_rpm}")
    return settings


def effective_case(case: Case, quick: bool = False) -> Case:
    """The case the run computes.

    Without its [studies] table (read into RigSettings, so a changed study setting never
    changes the keys of curves or stored responses) and, with --quick, the coarse pad grid
    (QUICK_PAD_SOLVER) in [pad_solver].

    Parameters
    ----------
    case : Case
    quick : bool

    Returns
    -------
    Case
        Named ``<name> (quick)`` with quick.
    """
    changes = {"studies": {}}
    if quick:
        changes |= {f"pad_solver.{key}": value for key, value in QUICK_PAD_SOLVER.items()}
    return case.with_fields(changes, f"{case.name} (quick)" if quick else case.name)
