"""The rig case as one Simulation (PyBaMM style): a Case tied to every layer, stage by stage.

``RigSimulation(case, out_dir, quick=False, workers=None)`` runs the paper's whole chain on a
case (the built-in ``decamillo-rig``: reference paper §4–5, Tables 2–4, 8) and leaves in
out_dir the data (NetCDF with units), the figures (PNG) and a report (report.md, report.html):

=================== ===================================================== ==================
stage               what                                                  paper form
=================== ===================================================== ==================
pad_maps            pad fields at a side load (pad layer)                 Figs. 8, 9
bearing_curves      F(x), C(x) of every operating point the run needs     Figs. 10, 11, 15,
                    (bearing layer, disk cache, parallel pad points)      17, 19
frequency_response  HB frequency response (continuation, stability) at    Fig. 12
                    the nominal point and over a family of static loads,
                    backbones
waterfalls          the four Table 4 sensitivity maps (studies/waterfall) Figs. 13, 14, 16,
                                                                          18, 20
lateral             collar tilting stiffness per Table 4 study, bending   Figs. 7, 21, 22,
                    modes with/without it, Campbell                       Tables 5, 6
chain               axial chain modes and support/pivot stiffness study   (issue 6, beyond
                                                                          the paper)
transient           trapezoidal static load 0–10 kN, harmonic force at    Figs. 23–25,
                    the Table 8 frequencies (time integration)            Table 8
summary             axial natural frequency per study vs bending modes    Table 7
stability           linear stability of the collar with every pad         (issue 13, beyond
                    (pad inertia), maps over (load, clearance) and        the paper)
                    (inlet temperature, speed) per Table 4 case
=================== ===================================================== ==================

Resumable: each stage writes ``out_dir/<stage>/stage.nc`` last, holding a hash of the case,
the settings and the code; a stage whose manifest matches (and whose files all exist) is read
back, not recomputed. Below the stages, the bearing curves live in the bearing layer's disk
cache, and the frequency responses of the maps and the Table 8 time integrations in resumable
sweep stores (``out_dir/sweeps/<study>``, ``out_dir/sweeps/transient``), each point written as
soon as it is done, so an interrupted run loses at most the points being computed,
and the same operating point is never computed twice (the families of Figs. 12, 15, 17, 19
are the very curves and responses the maps use).

Settings come from the case's ``[studies]`` table (RigSettings below, every field optional);
``quick=True`` overlays small grids (QUICK_SETTINGS, a coarse pad grid) for tests and a first
look. The paper's numerical results are withheld: everything here is a blind prediction.

Layout: settings.py (RigSettings, the --quick overlay), manifest.py (stage records, code
fingerprint: thrustdyn.fingerprint) and points.py (the files a stage writes, the stored points and their views),
simulation.py (RigSimulation: runs a stage's three parts and records them), and per stage
three parts, each from the stage's data:

- stages/<stage>.py: the computation, ``compute(sim)`` -> the stage's data object
  (``datasets()``, ``summary()``);
- thrustdyn.plots.rig_stages: its figures, ``<stage>_figures(data)``;
- sections.py: its report prose and tables, ``<stage>_sections(data, figures)``; report.py
  writes report.md/html from the stored sections of the stages in a folder.
"""

from thrustdyn.fingerprint import code_fingerprint
from thrustdyn.studies.rig.manifest import (
    MANIFEST,
    StageResult,
    check_stages,
    read_manifest,
    stage_records,
)
from thrustdyn.studies.rig.points import (
    DataFile,
    file_tag,
    transient_point,
    trapezoid,
)
from thrustdyn.studies.rig.report import fig_section, format_cell, table_section, write_rig_report
from thrustdyn.studies.rig.settings import (
    QUICK_PAD_SOLVER,
    QUICK_SETTINGS,
    STAGE_SETTINGS,
    STAGES,
    TABLE4_STUDIES,
    TABLE4_TITLES,
    ChainSettings,
    CurveSettings,
    LateralSettings,
    PadMapSettings,
    ResponseSettings,
    RigSettings,
    StabilitySettings,
    SweepValues,
    TransientSettings,
    WaterfallSettings,
    effective_case,
    rig_settings,
)
from thrustdyn.studies.rig.simulation import FIGURE_DPI, QUICK_FIGURE_DPI, RigSimulation

__all__ = [
    "DataFile", "FIGURE_DPI", "MANIFEST", "QUICK_FIGURE_DPI", "QUICK_PAD_SOLVER",
    "QUICK_SETTINGS", "STAGES", "STAGE_SETTINGS", "TABLE4_STUDIES", "TABLE4_TITLES", "ChainSettings",
    "CurveSettings", "LateralSettings", "PadMapSettings", "ResponseSettings", "RigSettings",
    "RigSimulation", "StabilitySettings", "StageResult", "SweepValues", "TransientSettings", "WaterfallSettings",
    "check_stages", "code_fingerprint", "effective_case",
    "fig_section", "file_tag", "format_cell", "read_manifest",
    "rig_settings", "stage_records", "table_section",
    "transient_point", "trapezoid", "write_rig_report",
]
