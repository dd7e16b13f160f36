"""RigSimulation: the main job on a case, stage by stage, each result recorded in a manifest
and read back when up to date.

A stage is three parts: its computation (studies/rig/stages/<stage>.py, ``compute(sim)``
returning the stage's data object with ``datasets()``, ``summary()`` and, where it predicts
an axial line or a conclusion, ``findings()``: studies/rig/findings.py), its figures
(thrustdyn.plots.rig_stages, drawn from that data) and its report sections
(studies/rig/sections.py, written from that data). RigSimulation._stage runs them in that
order, writes the NetCDF files and figures, then the manifest (stage.nc) last.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import xarray as xr

import thrustdyn
from thrustdyn.errors import InputError, ThrustdynError
from thrustdyn.case import Case, pad_solver_options
from thrustdyn.io.jsonable import to_jsonable
from thrustdyn.fingerprint import code_fingerprint
from thrustdyn.netcdf import (defer_dask_probe, file_sha256, save_dataset, set_aside,
                              warnings_attrs)
from thrustdyn.progress import message as progress_message
from thrustdyn.studies.rig import stages
from thrustdyn.studies.rig.manifest import (
    MANIFEST,
    MANIFEST_SHA_ATTR,
    StageResult,
    check_stages,
    read_manifest,
    stage_files_failing,
)
from thrustdyn.studies.rig.findings import stage_findings
from thrustdyn.studies.rig.report import DESIGN_CHECKS_FILE, warning_group_lines, write_rig_report
from thrustdyn.studies.rig.settings import STAGE_SETTINGS, STAGES, effective_case, rig_settings

FIGURE_DPI = 110
QUICK_FIGURE_DPI = 60


TASK_MODULES = ("thrustdyn.pad.solver", "thrustdyn.pad.energy", "thrustdyn.pad.housing",
                "thrustdyn.pad.dynamics", "thrustdyn.pad.perturbation",
                "thrustdyn.bearing.side_curve", "thrustdyn.bearing.compute",
                "thrustdyn.bearing.cache", "thrustdyn.studies.point_engine",
                "thrustdyn.studies.waterfall", "thrustdyn.studies.waterfall_case",
                "thrustdyn.solvers.harmonic_balance", "thrustdyn.solvers.continuation",
                "thrustdyn.solvers.bifurcations",
                "thrustdyn.models.axial", "thrustdyn.models.pad_stability.maps",
                "scipy.interpolate")
"""Modules the run's parallel tasks use (bearing side runs, sweep points, stability-map rows):
imported before the run's pool forks, with a study point's
(``studies.execution.warm_imports(TASK_MODULES)``)."""


MAIN_JOB_GC_THRESHOLD = 10_000
"""Allocations of container objects between two young-generation passes of the cyclic
garbage collector during the main job (:meth:`RigSimulation.run_all`; Python's default is
700, so 10 such passes trigger an older-generation pass and 100 a full one). The job keeps
thousands of objects alive for a stage or longer (each figure's artists until it is saved,
the text and glyph caches of plots/save.py, the memoised laws), which the default thresholds
walk again and again: the whole job from an empty cache spends about 1.3 s of the parent's
CPU in the collector at 700 and 0.9 s at both 5000 and 20000 (``gc.callbacks``, on the
rig's 10 common stages, 2 workers; the workers, forked with it, collect less often too), for
a few MB more peak memory (297 vs 307-314 MB). Objects are freed by the same collector, only
in fewer passes: results do not depend on it."""


class RigSimulation:
    """The main job on a case: one method per stage (each returns a StageResult), run_all().

    Parameters
    ----------
    case : Case
        The case (its [studies] table read into RigSettings).
    out_dir : str or Path
        Results folder (one sub-folder per stage, sweep stores in ``sweeps/``).
    quick : bool
        Small grids (QUICK_SETTINGS) and a coarse pad grid.
    workers : int or None
        Processes for pad points, tilting solves, maps and transients (None: all cores).
    cache_dir : str or Path or None
        Bearing-curve disk cache (None: $THRUSTDYN_CACHE_DIR or ~/.cache/thrustdyn).
    progress : bool
        Stage lines and progress bars on stderr.
    log : callable or None
        Receives the stage lines instead of stderr.

    Raises
    ------
    InputError
        For a case that is not a Case, bad workers, or a bad [pad_solver] / [studies] table.
    """

    def __init__(self, case: Case, out_dir: str | Path, quick: bool = False,
                 workers: int | None = None, cache_dir: str | Path | None = None,
                 progress: bool = False, log: Callable[[str], None] | None = None):
        if not isinstance(case, Case):
            raise InputError("case", type(case).__name__, "must be a thrustdyn.case.Case")
        if workers is not None and (int(workers) != workers or workers < 1):
            raise InputError("workers", workers, "must be an integer >= 1 (or None: all cores)")
        self.source_case = case
        self.quick = bool(quick)
        self.case = effective_case(case, self.quick)
        self.settings = rig_settings(case, self.quick)
        self.out_dir = Path(out_dir)
        self.workers = workers
        self.cache_dir = None if cache_dir is None else str(cache_dir)
        self.progress = bool(progress)
        self._log_fn = log if log is not None else (
            progress_message if progress else (lambda m: None))
        self.results: dict[str, StageResult] = {}
        self.computed: list[str] = []
        self.reused: list[str] = []
        self._laws: dict[str, dict] = {}
        self._law_warnings: dict[str, list[str]] = {}
        self._stage_warnings: list[str] = []
        pad_solver_options(self.case)  # a bad [pad_solver] table fails now, naming its field
        # one BLAS thread, the policy of every pad solve (pad.banded.one_blas_thread), also for
        # a stage run alone with no pad solve in this process: its dense modal and HB algebra
        # then runs as in the whole job (a threaded BLAS spins on these small matrices)
        from thrustdyn.pad.banded import one_blas_thread

        one_blas_thread()
        defer_dask_probe()  # the job makes no Dask array: xarray's check need not import Dask

    # -- infrastructure -------------------------------------------------------------------------
    def log(self, message: str) -> None:
        """Send one progress line to the run's log (stderr with progress, else nowhere).

        Parameters
        ----------
        message : str
        """
        self._log_fn(message)

    def add_warnings(self, lines) -> None:
        """Add design-check warnings to the stage being computed (its manifest, NetCDF
        attributes and report carry them).

        Parameters
        ----------
        lines : iterable of str
            One sentence per finding; repeated sentences are kept once.
        """
        for line in lines:
            if line not in self._stage_warnings:
                self._stage_warnings.append(line)

    @property
    def n_positions(self) -> int:
        """Collar positions per bearing curve ([studies.bearing_curves])."""
        return self.settings.bearing_curves.n_positions

    def input_hash(self, stage: str) -> str:
        """Hash of what a stage's result depends on: the case, the settings, the code.

        Parameters
        ----------
        stage : str
            A stage name (STAGES).

        Returns
        -------
        str
            24 hex digits.
        """
        from thrustdyn.bearing.cache import canonical

        used = {k: getattr(self.settings, k) for k in STAGE_SETTINGS[stage]}
        payload = {"stage": stage, "case": canonical(self.case), "settings": canonical(used),
                   "code": code_fingerprint()}
        text = json.dumps(payload, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:24]

    def rel(self, path: Path) -> str:
        """A path inside the out folder, relative to it (POSIX form).

        Parameters
        ----------
        path : Path

        Returns
        -------
        str
        """
        return Path(path).resolve().relative_to(self.out_dir.resolve()).as_posix()

    def save(self, ds: xr.Dataset, folder: Path, name: str, **attrs) -> str:
        """Write a Dataset as NetCDF with the run's case name and the given attributes.

        Parameters
        ----------
        ds : xarray.Dataset
        folder : Path
            The stage folder.
        name : str
            File name.
        **attrs
            Attributes added after ``case``.

        Returns
        -------
        str
            The file's path relative to the out folder.
        """
        ds = ds.copy().assign_attrs(case=self.case.name, **attrs)
        ds.encoding = {}  # a dataset read back from a store keeps its file's layout otherwise
        for var in ds.variables.values():
            var.encoding = {}
        return self.rel(save_dataset(ds, folder / name))

    def figure(self, fig, folder: Path, name: str) -> str:
        """Save a figure as PNG (FIGURE_DPI, QUICK_FIGURE_DPI with quick) and close it
        (``plots.save.save_figure``: laid out and drawn once).

        Parameters
        ----------
        fig : matplotlib.figure.Figure
        folder : Path
            The stage folder.
        name : str
            File name.

        Returns
        -------
        str
            The file's path relative to the out folder.
        """
        from thrustdyn.plots.save import save_figure

        return self.rel(save_figure(fig, folder / name,
                                    QUICK_FIGURE_DPI if self.quick else FIGURE_DPI))

    def _write_stage(self, name: str,
                     folder: Path) -> tuple[dict, list[str], list[dict], list[dict]]:
        """Compute a stage, write its NetCDF files and figures into folder; returns its
        (summary, files, sections, findings) for the manifest."""
        from thrustdyn.plots.rig_stages import STAGE_FIGURES
        from thrustdyn.studies.rig.sections import STAGE_SECTIONS

        from thrustdyn.progress import stage as progress_stage

        with progress_stage(f"[{name}]", self.progress):  # one bar for the stage's work
            data = getattr(stages, name).compute(self)
        found = warnings_attrs(self._stage_warnings)
        files = [self.save(f.dataset, folder, f.name, **{**f.attrs, **found})
                 for f in data.datasets()]
        figures: dict[str, str] = {}
        for fig_name, fig in STAGE_FIGURES[name](data):
            figures[fig_name] = self.figure(fig, folder, fig_name)
        files += list(figures.values())
        return (data.summary(), files, STAGE_SECTIONS[name](data, figures),
                stage_findings(data))

    def _stage(self, name: str) -> StageResult:
        if name in self.results:
            return self.results[name]
        folder = self.out_dir / name
        manifest = folder / MANIFEST
        key = self.input_hash(name)
        t0 = time.perf_counter()
        record = read_manifest(manifest)
        failing = []
        if record is not None and record.get("input_hash") == key:
            failing = stage_files_failing(self.out_dir, record)
            for line in failing:
                rel = line.split(": ", 1)[0]
                if (self.out_dir / rel).is_file():
                    set_aside(self.out_dir / rel)
                self.log(f"[{name}] {line}: set aside, recomputing the stage")
        if record is not None and record.get("input_hash") == key and not failing:
            result = StageResult(name, record["summary"], tuple(record["files"]),
                                 tuple(record["sections"]), computed=False,
                                 seconds=time.perf_counter() - t0,
                                 compute_seconds=float(record.get("compute_seconds", 0.0)),
                                 warnings=tuple(record.get("warnings", ())),
                                 findings=tuple(record.get("findings", ())))
            self.reused.append(name)
            self.log(f"[{name}] up to date in {folder}: read back, nothing recomputed")
        else:
            why = ("no previous result" if record is None else
                   "stored files failed their checks" if failing else "inputs changed")
            self.log(f"[{name}] computing ({why}) ...")
            folder.mkdir(parents=True, exist_ok=True)
            manifest.unlink(missing_ok=True)
            outer, self._stage_warnings = self._stage_warnings, []
            try:
                summary, files, sections, findings = self._write_stage(name, folder)
            except ThrustdynError as error:
                self.log(f"[{name}] FAILED: {error}")
                error.add_note(f"in stage '{name}' of the rig run (out folder {self.out_dir})")
                raise
            finally:  # a stage computed inside another (its input) keeps the outer's list
                found, self._stage_warnings = self._stage_warnings, outer
            seconds = time.perf_counter() - t0
            summary = to_jsonable(summary)
            found = list(found)
            record = {"stage": name, "summary": summary, "files": list(files),
                      "sections": to_jsonable(sections), "compute_seconds": seconds,
                      "quick": self.quick, "case": self.case.model_dump(mode="json"),
                      "warnings": found, "findings": to_jsonable(findings),
                      "file_sha256": {f: file_sha256(self.out_dir / f) for f in files}}
            text = json.dumps(record, ensure_ascii=True)
            save_dataset(xr.Dataset(attrs={
                "stage": name, "input_hash": key, "thrustdyn_version": thrustdyn.__version__,
                "manifest": text, MANIFEST_SHA_ATTR: hashlib.sha256(text.encode()).hexdigest()}),
                manifest, input_key=key)
            result = StageResult(name, summary, tuple(files), tuple(record["sections"]),
                                 computed=True, seconds=seconds, compute_seconds=seconds,
                                 warnings=tuple(found), findings=tuple(record["findings"]))
            for line in warning_group_lines(((name, line) for line in found), sources=False):
                self.log(f"[{name}] warning: {line}")
            self.computed.append(name)
            self.log(f"[{name}] done in {seconds:.1f} s")
        self.results[name] = result
        return result

    def laws(self, case: Case) -> dict:
        """BearingCurves of every bearing of a case (bearing layer's disk cache; memoised).

        Parameters
        ----------
        case : Case

        Returns
        -------
        dict of str to BearingCurves
            By bearing name, the run's n_positions.
        """
        from thrustdyn.bearing.cache import canonical
        from thrustdyn.case import case_bearing_laws

        key = json.dumps(canonical(case), sort_keys=True)
        if key not in self._laws:
            self._laws[key] = case_bearing_laws(case, n_positions=self.n_positions,
                                                workers=self.workers, cache_dir=self.cache_dir,
                                                progress=self.progress)
        if key not in self._law_warnings:  # also for laws computed together by warm_laws
            self._law_warnings[key] = self._operating_checks(case, self._laws[key])
        self.add_warnings(self._law_warnings[key])  # the stage using these laws carries them
        return self._laws[key]

    @staticmethod
    def _operating_checks(case: Case, laws: dict) -> list[str]:
        """Design checks of a case's bearings at its static equilibrium (thrustdyn.case.
        system_design_checks), each naming the case's operating point."""
        from thrustdyn.case import case_axial_system, system_design_checks
        from thrustdyn.solvers.static import static_equilibrium

        try:
            cs = case_axial_system(case, laws=laws)
            x_eq = static_equilibrium(cs.system)
        except ThrustdynError:  # no equilibrium: the stage's own computation will say so
            return []
        op = case.operating
        where = (f"{case.name} at {op.static_load_kN:g} kN, {op.speed_rpm:g} rpm, "
                 f"{op.inlet_temperature_C:g} °C, clearance "
                 + "/".join(f"{b.clearance_um:g}" for b in case.bearings) + " µm")
        return [f"{where}: {line}" for line in system_design_checks(cs.system, laws, x_eq)]

    def warm_laws(self, cases) -> None:
        """The laws of several cases at once (memoised like :meth:`laws`): every pad solution
        of the curves not yet known in one worker pool (thrustdyn.case.cases_bearing_laws).

        Parameters
        ----------
        cases : sequence of Case
        """
        from thrustdyn.bearing.cache import canonical
        from thrustdyn.case import cases_bearing_laws

        todo = {}
        for case in cases:
            key = json.dumps(canonical(case), sort_keys=True)
            if key not in self._laws:
                todo.setdefault(key, case)
        if todo:
            laws = cases_bearing_laws(list(todo.values()), n_positions=self.n_positions,
                                      workers=self.workers, cache_dir=self.cache_dir,
                                      progress=self.progress)
            self._laws.update(zip(todo, laws))

    def sweep_case(self, study: str) -> Case:
        """The case at the Table 4 nominal point of a study (installed bearings, speed, ...).

        Parameters
        ----------
        study : str
            'load', 'clearance', 'temperature' or 'speed'.

        Returns
        -------
        Case
        """
        from thrustdyn.studies.waterfall_case import sweep_case

        return sweep_case(self.case, study)

    def sweep_variant(self, study: str, value: float) -> Case:
        """The study's case with its parameter set to one value.

        Parameters
        ----------
        study : str
            A Table 4 study.
        value : float
            In the study parameter's unit (kN, µm, °C, rpm).

        Returns
        -------
        Case
        """
        from thrustdyn.studies.waterfall_case import case_at, get_sweep

        return case_at(self.sweep_case(study), get_sweep(study).parameter, value)

    def sensitivity_map(self, case: Case, study: str, values, at_frequency_Hz=None,
                        continuation=None):
        """case_sensitivity_map with the run's grid and the store of the study in the out dir.

        Parameters
        ----------
        case : Case
            The case swept.
        study : str
            A Table 4 study (its parameter is swept; store ``out_dir/sweeps/<study>``).
        values : sequence of float
            Parameter values, in its unit.
        at_frequency_Hz : float or None
            Fixed excitation frequency of the extraction [Hz] (None: none).
        continuation : dict, optional
            Extra keywords of ``frequency_response`` (e.g. ``ds_max``).

        Returns
        -------
        thrustdyn.studies.waterfall.SensitivityMap
        """
        from thrustdyn.studies.waterfall_case import case_sensitivity_map, get_sweep

        s = self.settings.frequency_response
        exc = case.excitation
        grid = np.linspace(exc.frequency_min_Hz, exc.frequency_max_Hz, s.n_frequencies)
        return case_sensitivity_map(
            case, get_sweep(study).parameter, values, harmonics=s.harmonics,
            frequency_grid_Hz=grid, at_frequency_Hz=at_frequency_Hz,
            store=self.out_dir / "sweeps" / study, workers=self.workers,
            continuation=continuation,
            n_positions=self.n_positions, cache_dir=self.cache_dir, progress=self.progress,
            log=self.log)

    # -- stages ---------------------------------------------------------------------------------
    def pad_maps(self) -> StageResult:
        """Pressure, temperature and flow regime over one pad of each bearing (Figs. 8-9)."""
        return self._stage("pad_maps")

    def bearing_curves(self) -> StageResult:
        """F(x), C(x) of every operating point of the run (Figs. 10, 11, 15, 17, 19); the maps
        reuse them from the bearing layer's disk cache."""
        return self._stage("bearing_curves")

    def frequency_response(self) -> StageResult:
        """HB frequency response at the nominal point and over the Fig. 12 load family, with
        the backbones of the conservative part."""
        return self._stage("frequency_response")

    def waterfalls(self) -> StageResult:
        """The four Table 4 sensitivity maps (Figs. 13, 14, 16, 18, 20)."""
        return self._stage("waterfalls")

    def lateral(self) -> StageResult:
        """Collar tilting stiffness per Table 4 study (Table 5), bending modes with and without it
        (Table 6), Campbell diagram and mode shapes of the first study (Figs. 7, 21, 22)."""
        return self._stage("lateral")

    def chain(self) -> StageResult:
        """Linearised modes of the axial chain (case [chain] or the rig preset) and the
        support/pivot stiffness study (issue 6; beyond the paper's one-mass model)."""
        return self._stage("chain")

    def coupled(self) -> StageResult:
        """Coupled axial–lateral rotor (issue 10): modes per Table 4 case with their kind and
        axial probe participation, coupled Campbell diagram, probe receptances, nonlinear
        responses and probe spectrum (beyond the paper's decoupled models)."""
        return self._stage("coupled")

    table8_frequencies = stages.transient.table8_frequencies

    def transient(self) -> StageResult:
        """Time integration under the trapezoidal load law at the Table 8 frequencies
        (Figs. 23-25, Table 8)."""
        return self._stage("transient")

    def summary(self) -> StageResult:
        """Table 7 form: axial natural frequency per Table 4 study vs the bending frequencies."""
        return self._stage("summary")

    def stability(self) -> StageResult:
        """Linear stability of the collar with every pad per Table 4 case, and the maps over
        (load, clearance) and (inlet temperature, speed) (issue 13; beyond the paper)."""
        return self._stage("stability")

    def flow(self) -> StageResult:
        """Each Table 4 case's bearings at 100-1500 l/min per bearing in both oil-supply
        arrangements: dead band, loaded-face stiffness, modes on each face, tilting stiffness
        (issue 20; beyond the paper)."""
        return self._stage("flow")

    def nonsmooth(self) -> StageResult:
        """The collar through a dead band at the flow stage's supplies: backbones against
        load, forced responses over the band with their bifurcations, a 1X collar runout, the
        (load, flow) windows of sub-harmonic or quasi-periodic response (issue 21; beyond the
        paper)."""
        return self._stage("nonsmooth")

    def limit_cycles(self) -> StageResult:
        """Hopf points and limit cycles of the collar with its pads over a (load × flow) map
        per Table 4 case (issue 22; beyond the paper)."""
        return self._stage("limit_cycles")

    def ssv(self) -> StageResult:
        """Coarse (static load × oil flow) SSV map per Table 4 case: every mechanism that
        would put a line on the axial probe, the dominant one, the predicted line (issue 23;
        beyond the paper)."""
        return self._stage("ssv")

    # -- whole run ------------------------------------------------------------------------------
    def run_all(self, stages=None) -> dict[str, StageResult]:
        """Run (or read back) the given stages, then write the report.

        Parameters
        ----------
        stages : iterable of str or None
            Stage names (None: all, in STAGES order).

        Returns
        -------
        dict of str to StageResult
            In STAGES order.
        """
        from functools import partial

        from thrustdyn.processes import shared_pool, young_generation_threshold
        from thrustdyn.studies.execution import warm_imports

        chosen = check_stages(stages)
        for stale in ("report.md", "report.html"):  # never leave a report of another run
            (self.out_dir / stale).unlink(missing_ok=True)
        try:
            # one pool of local processes for every stage's parallel work: its workers fork
            # once, from this process with the tasks' modules imported (and the collector's
            # threshold of the job)
            with young_generation_threshold(MAIN_JOB_GC_THRESHOLD), \
                    shared_pool(self.workers, warm=partial(warm_imports, TASK_MODULES)):
                for name in chosen:
                    getattr(self, name)()
        except KeyboardInterrupt as interrupt:
            kept = [n for n in STAGES if n in self.results]
            interrupt.add_note(f"kept {len(kept)} finished stage(s)"
                               + (f" ({', '.join(kept)})" if kept else "")
                               + f" in {self.out_dir}; re-run the same command to resume")
            raise
        self.write_report()
        done = {name: self.results[name] for name in STAGES if name in self.results}
        found = [(name, line) for name, res in done.items() for line in res.warnings]
        if found:
            lines = warning_group_lines(found)
            self.log(f"[run] {len(found)} design-check warning(s), {len(lines)} kind(s) (the "
                     f"report's Design checks; every one in {DESIGN_CHECKS_FILE}):")
            for line in lines:
                self.log(f"[run] warning: {line}")
        return done

    def write_report(self) -> Path:
        """report.md and report.html of every stage available in the out folder.

        Returns
        -------
        Path
            The HTML report.
        """
        return write_rig_report(self.out_dir, self.results)
