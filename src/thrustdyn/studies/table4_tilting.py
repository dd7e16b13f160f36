"""Effect of the thrust-bearing collar tilting stiffness on the rig's bending modes (paper §5.5).

For each study of the paper's Table 4 (installed bearings, clearance, zero load, 55 °C, speed:
``thrustdyn.parameter_sets.table4``), the tilting stiffness of each installed bearing at its
zero-load equilibrium (Table 5 form) is added as a rotational spring at its collar node of the
rig rotor (``thrustdyn.case.build_rig_rotor``), and the first bending modes are computed with
and without it at the study's speed (Table 6 form).

:func:`tilting_effect` takes the stiffness values as inputs (no bearing layer involved);
:func:`table4_tilting_effects` gets them from the bearing layer
(``thrustdyn.bearing.collar_tilting_stiffness`` at ``zero_load_equilibrium``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import xarray as xr

from thrustdyn.case import build_bearing, build_rig_rotor
from thrustdyn.errors import InputError
from thrustdyn.models.lateral import ModalResult, modal_analysis
from thrustdyn.pad.supply import DEFAULT_INLET_LAYER
from thrustdyn.parameter_sets.table4 import RIG_BEARINGS, TABLE4, Table4Study


@dataclass(frozen=True)
class TiltingEffect:
    """First modes with and without the collar tilting stiffness (Table 6 form).

    Parameters
    ----------
    speed_rpm : float
        Shaft speed of the modal analyses [rpm].
    tilting_stiffness_Nm_rad : tuple of float
        Collar tilting stiffness of bearings #1, #2 [N·m/rad] (0: not installed).
    without, with_tilting : ModalResult
        Modes of the rotor without and with the collar springs.
    """

    speed_rpm: float
    tilting_stiffness_Nm_rad: tuple[float, float]  # bearings #1, #2 (0: not installed)
    without: ModalResult
    with_tilting: ModalResult

    @property
    def frequency_without_Hz(self) -> np.ndarray:
        return self.without.frequency_Hz

    @property
    def frequency_with_Hz(self) -> np.ndarray:
        return self.with_tilting.frequency_Hz

    @property
    def increase_percent(self) -> np.ndarray:
        return 100.0 * (self.frequency_with_Hz / self.frequency_without_Hz - 1.0)

    def to_dataset(self) -> xr.Dataset:
        mode = np.arange(self.frequency_without_Hz.size)
        return xr.Dataset(
            {
                "frequency_without_tilting": ("mode", self.frequency_without_Hz, {
                    "units": "Hz", "long_name": "damped frequency Im lambda/2pi"}),
                "frequency_with_tilting": ("mode", self.frequency_with_Hz, {
                    "units": "Hz", "long_name": "damped frequency Im lambda/2pi"}),
                "whirl_ratio_with_tilting": ("mode", self.with_tilting.whirl_ratio, {"units": "1"}),
                "tilting_stiffness": ("bearing", np.array(self.tilting_stiffness_Nm_rad),
                                      {"units": "N*m/rad"}),
            },
            coords={"mode": mode, "bearing": np.array([1, 2])},
            attrs={"speed_rpm": self.speed_rpm},
        )


def _check_tilting(values: Sequence[float]) -> tuple[float, float]:
    vals = tuple(float(v) for v in values)
    if len(vals) != 2 or any(not (np.isfinite(v) and v >= 0) for v in vals):
        raise InputError("tilting_stiffness_Nm_rad", values,
                         "two finite values >= 0 (bearing #1, bearing #2; 0 = not installed)")
    return vals


def tilting_effect(
    tilting_stiffness_Nm_rad: Sequence[float],
    speed_rpm: float = 14000.0,
    n_modes: int = 4,
    journal_stiffness_N_m: float | None = None,
    max_element_m: float = 0.1,
) -> TiltingEffect:
    """Rig bending modes without and with collar springs.

    Parameters
    ----------
    tilting_stiffness_Nm_rad : sequence of float
        (K1, K2) of bearings #1 and #2 [N·m/rad], finite and >= 0.
    speed_rpm : float
        Shaft speed [rpm].
    n_modes : int
        Modes kept.
    journal_stiffness_N_m : float, optional
        Journal support stiffness [N/m] (None: the calibrated one).
    max_element_m : float
        Longest shaft element [m].

    Returns
    -------
    TiltingEffect
    """
    k = _check_tilting(tilting_stiffness_Nm_rad)
    bare = build_rig_rotor(journal_stiffness_N_m, max_element_m=max_element_m)
    tilted = build_rig_rotor(journal_stiffness_N_m, k, max_element_m=max_element_m)
    return TiltingEffect(
        speed_rpm=float(speed_rpm), tilting_stiffness_Nm_rad=k,
        without=modal_analysis(bare, speed_rpm, n_modes),
        with_tilting=modal_analysis(tilted, speed_rpm, n_modes),
    )


def _table4_study_bearing(study: Table4Study, name: str, pad_options=None, flow_l_min=None,
                   flow_split_direct=0.5, lubrication="directed", inlet_layer=DEFAULT_INLET_LAYER):
    return build_bearing(
        name, clearance_um=study.clearance_um, speed_rpm=study.speed_rpm,
        inlet_temperature_C=study.inlet_temperature_C, lubricant="ISO VG32",
        pad_options=pad_options, flow_l_min=flow_l_min, flow_split_direct=flow_split_direct,
        lubrication=lubrication, inlet_layer=inlet_layer,
    )


def tilting_design_checks(study: Table4Study, pair, pad_options=None, flow_l_min=None,
                          flow_split_direct=0.5, lubrication="directed",
                          inlet_layer=DEFAULT_INLET_LAYER) -> list[str]:
    """Design checks of the pad solutions behind a study's tilting stiffness: each installed
    bearing's pads at the films of its equilibrium (thrustdyn.bearing.bearing_films_checks).

    Parameters
    ----------
    study : Table4Study
        The study.
    pair : tuple
        (TiltingStiffness or None, TiltingStiffness or None) of bearings #1, #2, as
        :func:`table4_study_tilting_stiffness` returns them.
    pad_options : PadSolverOptions, optional
        The pad solver options they were computed with.
    flow_l_min, flow_split_direct : float or None, float
        The oil supply per bearing [l/min] (None: flooded) and its direct share they were
        computed with.
    lubrication : {"directed", "flooded-housing"}
        How the supply reaches the pads.
    inlet_layer : {"uniform-thickness", "film-fraction"}
        The inlet layer of a directed supply (``thrustdyn.pad.supply``).

    Returns
    -------
    list of str
        One sentence per finding, naming the study and the bearing; empty when none.
    """
    from thrustdyn.bearing import bearing_films_checks

    found = []
    for stiffness, name in zip(pair, RIG_BEARINGS):
        if stiffness is None or is_dead_band(stiffness):
            continue  # absent, or floating in a dead band (no film to check)
        found += bearing_films_checks(_table4_study_bearing(study, name, pad_options, flow_l_min,
                                                     flow_split_direct, lubrication,
                                                     inlet_layer),
                                      stiffness.direct_film_m, stiffness.reverse_film_m,
                                      where=f"{study.title}, {name}")
    return found


def is_dead_band(stiffness) -> bool:
    """True for the TiltingStiffness :func:`table4_study_tilting_stiffness` gives a collar
    floating in a dead band (no film on either side: zero stiffness, no tilt step).

    Parameters
    ----------
    stiffness : TiltingStiffness
        A bearing's tilting stiffness.

    Returns
    -------
    bool
    """
    return stiffness.tilt_step_rad == 0.0 and stiffness.total_Nm_rad == 0.0


def table4_study_tilting_stiffness(study: Table4Study, pad_options=None, workers: int | None = 1,
                            flow_l_min: float | None = None, flow_split_direct: float = 0.5,
                            lubrication: str = "directed",
                            inlet_layer: str = DEFAULT_INLET_LAYER):
    """TiltingStiffness of each installed bearing of a Table 4 study at its zero-load equilibrium.

    With identical pad sets on both sides and zero load the equilibrium is x = cl/2 by symmetry
    (no curve needed); otherwise it is found from the bearing curves (zero_load_equilibrium).

    Parameters
    ----------
    study : Table4Study
        The study (installed bearings, clearance, speed, inlet temperature, load).
    pad_options : PadSolverOptions, optional
        Pad solver options.
    workers : int, optional
        Worker processes of collar_tilting_stiffness.
    flow_l_min : float, optional
        Oil supply of each installed bearing [l/min] (None: flooded pads); the equilibrium
        then comes from the supplied (starved) curves unless the sides are identical at zero
        load.
    flow_split_direct : float
        Share of that supply fed to the direct side, in (0, 1).
    lubrication : {"directed", "flooded-housing"}
        How the supply reaches the pads.
    inlet_layer : {"uniform-thickness", "film-fraction"}
        The inlet layer of a directed supply (``thrustdyn.pad.supply``).

    Returns
    -------
    tuple
        (TiltingStiffness or None, TiltingStiffness or None) of bearings #1, #2 (None: absent).
        A directed supply whose curves leave a dead band at zero load: the collar floats
        there with no film on either side, and its tilting stiffness is zero
        (:func:`is_dead_band`; x_m the band's middle, a point of the set).
    """
    from thrustdyn.bearing import collar_tilting_stiffness, compute_curves, zero_load_equilibrium
    from thrustdyn.bearing.tilting import TiltingStiffness

    out = []
    for installed, name in zip(study.installed, RIG_BEARINGS):
        if not installed:
            out.append(None)
            continue
        bearing = _table4_study_bearing(study, name, pad_options, flow_l_min, flow_split_direct,
                                        lubrication, inlet_layer)
        if flow_l_min is not None and lubrication == "directed" and study.static_load_kN == 0.0:
            band = compute_curves(bearing).dead_band_m
            if band is not None:
                x = 0.5 * (band[0] + band[1])
                out.append(TiltingStiffness(0.0, 0.0, 0.0, x, x, bearing.clearance_m - x, 0.0,
                                            0.0, 0.0, 0.0))
                continue
        if bearing.identical_sides and bearing.pivot is None and study.static_load_kN == 0.0:
            x = 0.5 * bearing.clearance_m
        else:
            x = zero_load_equilibrium(compute_curves(bearing)).x_m
        out.append(collar_tilting_stiffness(bearing, x, workers=workers))
    return tuple(out)


@dataclass(frozen=True)
class Table4TiltingEffects:
    """Tables 5 and 6 over the Table 4 studies.

    Parameters
    ----------
    studies : tuple of Table4Study
        The Table 4 studies.
    stiffness : tuple
        Per study: (TiltingStiffness or None, TiltingStiffness or None) of bearings #1, #2.
    effects : tuple of TiltingEffect
        Per study: the bending modes without and with tilting stiffness.
    """

    studies: tuple[Table4Study, ...]
    stiffness: tuple[tuple, ...]
    effects: tuple[TiltingEffect, ...]

    def to_dataset(self) -> xr.Dataset:
        n_modes = self.effects[0].frequency_without_Hz.size
        k = np.zeros((len(self.studies), 2, 3))
        for i, pair in enumerate(self.stiffness):
            for j, s in enumerate(pair):
                if s is not None:
                    k[i, j] = (s.direct_Nm_rad, s.reverse_Nm_rad, s.total_Nm_rad)
        return xr.Dataset(
            {
                "tilting_stiffness_direct": (("study", "bearing"), k[:, :, 0], {"units": "N*m/rad"}),
                "tilting_stiffness_reverse": (("study", "bearing"), k[:, :, 1], {"units": "N*m/rad"}),
                "tilting_stiffness": (("study", "bearing"), k[:, :, 2], {"units": "N*m/rad",
                                      "description": "total, 0 = bearing not installed"}),
                "frequency_without_tilting": (("study", "mode"), np.array(
                    [e.frequency_without_Hz for e in self.effects]), {"units": "Hz"}),
                "frequency_with_tilting": (("study", "mode"), np.array(
                    [e.frequency_with_Hz for e in self.effects]), {"units": "Hz"}),
                "speed": ("study", np.array([s.speed_rpm for s in self.studies]), {"units": "rpm"}),
                "clearance": ("study", np.array([s.clearance_um for s in self.studies]),
                              {"units": "um"}),
            },
            coords={"study": [s.title for s in self.studies], "bearing": [1, 2],
                    "mode": np.arange(n_modes)},
        )


def table4_tilting_effects(studies: Sequence[Table4Study] = tuple(TABLE4.values()),
                         pad_options=None, n_modes: int = 4,
                         workers: int | None = 1) -> Table4TiltingEffects:
    """Tilting stiffness from the bearing layer and bending frequencies, for each study.

    Parameters
    ----------
    studies : sequence of Table4Study
        Default: the four studies of Table 4.
    pad_options : PadSolverOptions, optional
        Pad solver options.
    n_modes : int
        Modes kept per study.
    workers : int, optional
        Worker processes of collar_tilting_stiffness.

    Returns
    -------
    Table4TiltingEffects
    """
    stiffness, effects = [], []
    for study in studies:
        pair = table4_study_tilting_stiffness(study, pad_options=pad_options, workers=workers)
        k = tuple(0.0 if s is None else s.total_Nm_rad for s in pair)
        stiffness.append(pair)
        effects.append(tilting_effect(k, study.speed_rpm, n_modes))
    return Table4TiltingEffects(studies=tuple(studies), stiffness=tuple(stiffness),
                        effects=tuple(effects))


@dataclass(frozen=True)
class FaceTilting:
    """The collar tilting stiffness of one bearing with the collar resting on one face of its
    dead band.

    Parameters
    ----------
    bearing : str
        The bearing's parameter-set name.
    face : {"direct", "reverse"}
        The side that carries (the direct side at the band's low edge, the reverse at its high).
    position_m : float
        Collar position at that face (the band edge) [m].
    film_m : float
        That side's film there (its table's end node) [m].
    side_stiffness_N_m : float
        That side's one-sided axial film stiffness there, −dW_side/ds [N/m] (the face law the
        linear commands' faces use).
    tilting_stiffness_Nm_rad : float
        That face's pad set's tilting stiffness there [N·m/rad] (:func:`face_tilting_stiffness`).
    """

    bearing: str
    face: str
    position_m: float
    film_m: float
    side_stiffness_N_m: float
    tilting_stiffness_Nm_rad: float


def face_tilting_stiffness(bearing, curves, face: str, name: str = "") -> FaceTilting:
    """Collar tilting stiffness with the collar resting on a face of a dead band.

    At the band edge only that face's pads carry (the other side is dry: no film, no
    stiffness). The tilting stiffness is the face's pad set's first-order one,
    K_face = (k_side/N)·Σ_k y_k² (``bearing.pad_set_tilting_stiffness``), with k_side =
    −dW_side/ds the side's one-sided stiffness at its table's end node (the band edge, counted
    wet as by ``SideTable.values``): the face state of ``modes``. It is the limit of
    ``bearing.collar_tilting_stiffness`` (pad solves under ±γ), which cannot be used at the
    face itself: a film-driven starved pad solve finds no equilibrium at the end of the
    starved branch (the free pad flattens as it starves).

    Parameters
    ----------
    bearing : DoubleSidedBearing
        A bearing with rigid pivots.
    curves : BearingCurves
        Its curves, with a dead band (``curves.dead_band_m``).
    face : {"direct", "reverse"}
        The face the collar rests on.
    name : str
        The bearing's name, kept in the result.

    Returns
    -------
    FaceTilting

    Raises
    ------
    InputError
        Unknown face, curves without a dead band, or compliant pivots.
    """
    from thrustdyn.bearing.tilting import pad_set_tilting_stiffness

    if face not in ("direct", "reverse"):
        raise InputError("face", face, "must be 'direct' or 'reverse'")
    if curves.dead_band_m is None:
        raise InputError("curves", "no dead band", "a face needs a dead band")
    if bearing.pivot is not None:
        raise InputError("pivot", bearing.pivot, "the face tilting stiffness assumes rigid pivots")
    low, high = curves.dead_band_m
    cl = bearing.clearance_m
    position = float(low if face == "direct" else high)
    s = position if face == "direct" else cl - position
    table = curves.direct if face == "direct" else curves.reverse
    geometry = bearing.direct if face == "direct" else bearing.reverse_geometry
    k_side = -float(table.values("load_curve", s)[1])
    return FaceTilting(bearing=name, face=face, position_m=position,
                       film_m=float(table.film_curve(s)[0]), side_stiffness_N_m=k_side,
                       tilting_stiffness_Nm_rad=pad_set_tilting_stiffness(geometry, k_side))


def table4_study_face_tilting(study: Table4Study, pad_options=None, flow_l_min: float | None = None,
                              flow_split_direct: float = 0.5,
                              lubrication: str = "directed",
                              inlet_layer: str = DEFAULT_INLET_LAYER) -> tuple:
    """Per installed bearing of a Table 4 study whose collar floats in a dead band at zero load,
    its tilting stiffness with the collar resting on each face (:func:`face_tilting_stiffness`).

    Parameters
    ----------
    study : Table4Study
        The study.
    pad_options : PadSolverOptions, optional
        Pad solver options.
    flow_l_min : float, optional
        Oil supply of each installed bearing [l/min] (None: flooded, no band).
    flow_split_direct : float
        Share of that supply fed to the direct side.
    lubrication : {"directed", "flooded-housing"}
        How the supply reaches the pads.
    inlet_layer : {"uniform-thickness", "film-fraction"}
        The inlet layer of a directed supply (``thrustdyn.pad.supply``).

    Returns
    -------
    tuple
        (faces of bearing #1, faces of bearing #2): each a tuple (direct, reverse) of
        FaceTilting, or None where the bearing is absent or its zero-load state is a point.
    """
    from thrustdyn.bearing import compute_curves

    out = []
    for installed, name in zip(study.installed, RIG_BEARINGS):
        if (not installed or flow_l_min is None or lubrication != "directed"
                or study.static_load_kN != 0.0):
            out.append(None)
            continue
        bearing = _table4_study_bearing(study, name, pad_options, flow_l_min, flow_split_direct,
                                        lubrication, inlet_layer)
        curves = compute_curves(bearing)
        out.append(None if curves.dead_band_m is None else tuple(
            face_tilting_stiffness(bearing, curves, f, name) for f in ("direct", "reverse")))
    return tuple(out)
