"""Stage lateral: collar tilting stiffness per Table 4 study (Table 5), bending modes with and
without it (Table 6), Campbell diagram and mode shapes of the first study (Figs. 7, 21, 22). compute()
returns LateralData; figures: thrustdyn.plots.rig_stages.lateral_figures; report:
thrustdyn.studies.rig.sections.lateral_sections."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from thrustdyn.errors import InputError
from thrustdyn.parameter_sets.table4 import TABLE4
from thrustdyn.case import case_bearings as case_bearing_objects
from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_STUDIES
from thrustdyn.units import m_to_um


@dataclass(frozen=True)
class CollarTiltStiffness:
    """Tilting stiffness of one installed bearing's collar at its zero-load equilibrium.

    Attributes
    ----------
    bearing : str
        Bearing name.
    clearance_um : float
        Its axial clearance [µm].
    x_m : float
        Zero-load collar position [m].
    direct_Nm_rad, reverse_Nm_rad, total_Nm_rad : float
        Tilting stiffness of the direct side, the reverse side and both [N·m/rad].
    """

    bearing: str
    clearance_um: float
    x_m: float
    direct_Nm_rad: float
    reverse_Nm_rad: float
    total_Nm_rad: float

    def to_json(self) -> dict:
        """x [µm] and the three stiffnesses [N·m/rad]."""
        return {"x_um": m_to_um(self.x_m), "direct_Nm_rad": self.direct_Nm_rad,
                "reverse_Nm_rad": self.reverse_Nm_rad, "total_Nm_rad": self.total_Nm_rad}


@dataclass(frozen=True)
class Table4StudyTilting:
    """One Table 4 study of the lateral stage.

    Attributes
    ----------
    study : str
        The Table 4 study key.
    title : str
        Its Table 4 title.
    speed_rpm : float
        Shaft speed of the study [rpm].
    tilts : tuple of CollarTiltStiffness
        The installed bearings, in the order of the run's case.
    stiffness_Nm_rad : list of float
        Total tilting stiffness per collar (bearing order of the run; 0 = not installed)
        [N·m/rad].
    effect : thrustdyn.models.lateral.TiltingEffect
        Bending modes without and with it.
    """

    study: str
    title: str
    speed_rpm: float
    tilts: tuple[CollarTiltStiffness, ...]
    stiffness_Nm_rad: list[float]
    effect: object


@dataclass(frozen=True)
class LateralData:
    """The lateral stage's result.

    Attributes
    ----------
    bearings : list of str
        The two bearings (#1 at collar 1, #2 at collar 2).
    studies : tuple of Table4StudyTilting
        One per Table 4 study (TABLE4_STUDIES order).
    rotor : thrustdyn.models.lateral.RotorModel
        The rig rotor with the tilting stiffness of the first study.
    nodes : object
        Its collar and journal nodes (parameter_sets.rig_rotor.rig_nodes_for).
    campbell : thrustdyn.models.lateral.CampbellDiagram
        Of that rotor.
    speed_range_rpm : tuple of float
        Speed range of the Campbell diagram [rpm].
    """

    bearings: list[str]
    studies: tuple[Table4StudyTilting, ...]
    rotor: object
    nodes: object
    campbell: object
    speed_range_rpm: tuple[float, float]

    @property
    def first_table4_study_stiffness_Nm_rad(self) -> list[float]:
        """Collar tilting stiffness of the first Table 4 study [N·m/rad] (Fig. 21)."""
        return self.studies[0].stiffness_Nm_rad

    @property
    def tilting_label(self) -> str:
        """'K_tilt = a, b N·m/rad' of the first study (figure titles and captions)."""
        k = self.first_table4_study_stiffness_Nm_rad
        return f"K_tilt = {k[0]:.3g}, {k[1]:.3g} N·m/rad"

    def datasets(self) -> list[DataFile]:
        """bending_<study>.nc per study, campbell.nc, modes_case1.nc, tilting_study.nc."""
        files = [DataFile(f"bending_{c.study}.nc", c.effect.to_dataset(),
                          {"table4_case": c.title}) for c in self.studies]
        files.append(DataFile("campbell.nc", self.campbell.to_dataset(),
                              {"tilting_stiffness_Nm_rad": list(self.first_table4_study_stiffness_Nm_rad)}))
        files.append(DataFile("modes_case1.nc", self.studies[0].effect.with_tilting.to_dataset(),
                              {}))
        effects = [c.effect for c in self.studies]
        tilt_ds = xr.Dataset(
            {"tilting_stiffness": (("case", "bearing"),
                                   np.array([c.stiffness_Nm_rad for c in self.studies]),
                                   {"units": "N*m/rad",
                                    "description": "total, 0 = not installed"}),
             "frequency_without_tilting": (("case", "mode"), np.array(
                 [e.frequency_without_Hz for e in effects]), {"units": "Hz"}),
             "frequency_with_tilting": (("case", "mode"), np.array(
                 [e.frequency_with_Hz for e in effects]), {"units": "Hz"}),
             "speed": ("case", np.array([c.speed_rpm for c in self.studies]), {"units": "rpm"})},
            coords={"case": [c.title for c in self.studies], "bearing": self.bearings,
                    "mode": np.arange(effects[0].frequency_without_Hz.size)})
        files.append(DataFile("tilting_study.nc", tilt_ds, {}))
        return files

    def summary(self) -> dict:
        """Per Table 4 study (key ``cases``): stiffness [N·m/rad], bending frequencies [Hz]
        without/with it, whirl; the Campbell speed range [rpm] and the first study's bending
        frequencies [Hz]."""
        cases = []
        for c in self.studies:
            detail = [None] * len(self.bearings)
            for t in c.tilts:
                detail[self.bearings.index(t.bearing)] = t.to_json()
            cases.append({
                "study": c.study, "case": c.title, "speed_rpm": c.speed_rpm,
                "tilting_stiffness_Nm_rad": c.stiffness_Nm_rad, "detail": detail,
                "bending_without_Hz": c.effect.frequency_without_Hz[:2],
                "bending_with_Hz": c.effect.frequency_with_Hz[:2],
                "whirl": list(c.effect.with_tilting.whirl[:2])})
        return {"cases": cases, "campbell_speed_rpm": list(self.speed_range_rpm),
                "bending_case1_with_tilting_Hz": self.studies[0].effect.frequency_with_Hz[:2]}


def compute(sim) -> LateralData:
    """Tilting stiffness of each installed collar per Table 4 study, the bending modes with and
    without it, and the Campbell diagram of the first study.

    The tilting stiffness is each side's first-order one from its bearing curve at the
    zero-load equilibrium (``bearing.first_order_collar_tilting_stiffness``: K_side =
    (k_side/N)·Σ_k y_k², the limit of the tilted-pad centred difference), so the stage makes
    no pad solve beyond the bearing curves.

    Parameters
    ----------
    sim : RigSimulation
        The run; its case must have two bearings.

    Returns
    -------
    LateralData

    Raises
    ------
    InputError
        If the case does not have exactly two bearings.
    """
    from thrustdyn.bearing import first_order_collar_tilting_stiffness, zero_load_equilibrium
    from thrustdyn.case import build_rig_rotor as rig_rotor
    from thrustdyn.case import rig_nodes_for
    from thrustdyn.models.lateral import campbell_diagram
    from thrustdyn.studies.table4_tilting import tilting_effect

    names = [b.name for b in sim.case.bearings]
    if len(names) != 2:
        raise InputError("bearings", names, "the lateral stage models the rig rotor: two "
                         "bearings (#1 at collar 1, #2 at collar 2)")
    s = sim.settings.lateral
    cases = []
    effects = {}  # (stiffness pair, speed) -> TiltingEffect: studies at one point share it
    for study in TABLE4_STUDIES:
        rc = TABLE4[study]
        sc = sim.sweep_case(study)  # the Table 4 nominal point of the study
        laws = sim.laws(sc)
        bearings = case_bearing_objects(sc)
        pair, tilts = [0.0, 0.0], []
        for spec in sc.bearings:
            k = names.index(spec.name)
            bearing, curves = bearings[spec.name], laws[spec.name]
            x = zero_load_equilibrium(curves).x_m
            half = 0.5 * bearing.clearance_m
            if bearing.identical_sides and abs(x - half) <= 1e-6 * bearing.clearance_m:
                x = half  # symmetric at zero load: both sides are one computation
            # the γ → 0 limit from the curves' side stiffness (free-tilt pads carry the
            # aligned pad's load at the shifted pivot film): no pad solve, and closer to the
            # exact derivative than a centred difference of tilted pad solves
            tilt = first_order_collar_tilting_stiffness(bearing, curves, x)
            pair[k] = tilt.total_Nm_rad
            tilts.append(CollarTiltStiffness(spec.name, spec.clearance_um, x, tilt.direct_Nm_rad,
                                             tilt.reverse_Nm_rad, tilt.total_Nm_rad))
        key = (tuple(pair), float(sc.operating.speed_rpm))
        if key not in effects:
            effects[key] = tilting_effect(pair, sc.operating.speed_rpm, n_modes=s.n_modes)
        effect = effects[key]
        cases.append(Table4StudyTilting(study, rc.title, sc.operating.speed_rpm, tuple(tilts), pair,
                              effect))
    # Campbell and mode shapes of the first study (Fig. 21: its tilting stiffness)
    rotor = rig_rotor(tilting_stiffness_Nm_rad=tuple(cases[0].stiffness_Nm_rad))
    campbell = campbell_diagram(rotor, s.speed_min_rpm, s.speed_max_rpm, s.n_speeds,
                                s.n_modes)
    nodes = rig_nodes_for(rotor.node_positions_m)
    return LateralData(names, tuple(cases), rotor, nodes, campbell,
                       (s.speed_min_rpm, s.speed_max_rpm))
