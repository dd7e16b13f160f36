"""Every public function and class of thrustdyn has a numpydoc docstring.

The modules are imported and walked with ``inspect``: a public name (no leading underscore)
defined in a module must have a docstring, and one that takes arguments must have a
``Parameters``, ``Returns``, ``Yields`` or ``Attributes`` section (numpydoc headers underlined
with dashes). ``PENDING`` lists, by dotted name, what was not yet written when the check was
added; it may only shrink (a listed name that is now documented makes the test fail, so the
list stays exact).
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import thrustdyn

SECTION = re.compile(r"^\s*(Parameters|Returns|Yields|Attributes)\s*\n\s*-{3,}\s*$", re.M)

# one-line unit conversions: the name carries both units, the docstring gives the equation
EQUATION_ONLY_MODULES = {"thrustdyn.units"}

PENDING = {
    "thrustdyn.bearing.cache.canonical",
    "thrustdyn.bearing.cache.cache_key",
    "thrustdyn.bearing.cache.ResultCache",
    "thrustdyn.bearing.definition.DoubleSidedBearing",
    "thrustdyn.bearing.pivot.PivotModel",
    "thrustdyn.case.schema.ChainMassSpec",
    "thrustdyn.case.schema.FilmLinkSpec",
    "thrustdyn.case.schema.SpringLinkSpec",
    "thrustdyn.case.schema.LoaderLinkSpec",
    "thrustdyn.case.schema.ChainSpec",
    "thrustdyn.case.schema.RigChainParameters",
    "thrustdyn.case.schema.OperatingSpec",
    "thrustdyn.case.schema.BearingSpec",
    "thrustdyn.case.schema.RotorSpec",
    "thrustdyn.case.schema.ExcitationSpec",
    "thrustdyn.case.schema.Case",
    "thrustdyn.cli.campbell.parse_pair",
    "thrustdyn.cli.campbell.run_all_studies",
    "thrustdyn.cli.campbell.run_campbell",
    "thrustdyn.cli.campbell.register",
    "thrustdyn.cli.common.emit_json",
    "thrustdyn.cli.common.prepare_out",
    "thrustdyn.cli.common.fail",
    "thrustdyn.cli.common.run_guarded",
    "thrustdyn.cli.common.progress_enabled",
    "thrustdyn.cli.common.parse_float_list",
    "thrustdyn.cli.curves.run_curves",
    "thrustdyn.cli.curves.register",
    "thrustdyn.cli.frf.equilibrium_summary",
    "thrustdyn.cli.frf.response_summary",
    "thrustdyn.cli.frf.bistable_boundary",
    "thrustdyn.cli.frf.run_frf",
    "thrustdyn.cli.frf.register",
    "thrustdyn.cli.modes.run_stiffness_study",
    "thrustdyn.cli.modes.run_modes",
    "thrustdyn.cli.modes.register",
    "thrustdyn.cli.pad.register",
    "thrustdyn.cli.report.run_report",
    "thrustdyn.cli.report.register",
    "thrustdyn.cli.run.parse_stages",
    "thrustdyn.cli.run.run_main",
    "thrustdyn.cli.run.register",
    "thrustdyn.cli.transient.run_transient",
    "thrustdyn.cli.transient.register",
    "thrustdyn.cli.waterfall.run_waterfall",
    "thrustdyn.cli.waterfall.register",
    "thrustdyn.errors.InputError",
    "thrustdyn.errors.ConvergenceError",
    "thrustdyn.errors.FilmClosureError",
    "thrustdyn.io.jsonable.to_jsonable",
    "thrustdyn.models.pad_stability.analysis.PadStabilityResult",
    "thrustdyn.models.pad_stability.analysis.pad_sets",
    "thrustdyn.models.pad_stability.linear.PadSet",
    "thrustdyn.models.pad_stability.linear.Dof",
    "thrustdyn.models.pad_stability.linear.LinearSystem",
    "thrustdyn.models.pad_stability.linear.assemble",
    "thrustdyn.models.pad_stability.linear.Mode",
    "thrustdyn.models.pad_stability.linear.eigenvalues",
    "thrustdyn.models.pad_stability.linear.modes",
    "thrustdyn.models.pad_stability.linear.least_damped",
    "thrustdyn.models.pad_stability.maps.StabilityMap",
    "thrustdyn.models.pad_stability.nonlinear.FreeResponse",
    "thrustdyn.models.pad_stability.nonlinear.mode_initial_state",
    "thrustdyn.models.pad_stability.nonlinear.fit_damped_oscillation",
    "thrustdyn.models.pad_stability.operating_point.SideState",
    "thrustdyn.models.pad_stability.operating_point.OperatingPoint",
    "thrustdyn.models.pad_stability.operating_point.check_pad_geometry",
    "thrustdyn.models.pad_stability.operating_point.effective_pivot",
    "thrustdyn.models.pad_stability.operating_point.thermal_stiffness",
    "thrustdyn.netcdf.save_dataset",
    "thrustdyn.netcdf.load_dataset",
    "thrustdyn.plots.pad_stability.plot_stability_map",
    "thrustdyn.solvers.system.LoadControlledSystem",
    "thrustdyn.studies.chain_stiffness.resonance_stiffness_N_m",
    "thrustdyn.studies.chain_stiffness.side_curves",
    "thrustdyn.studies.chain_stiffness.with_linear_pivots",
    "thrustdyn.studies.chain_stiffness.shaft_mode_index",
    "thrustdyn.studies.chain_stiffness.shaft_receptance_peak",
    "thrustdyn.studies.chain_stiffness.ChainStiffnessStudy",
    "thrustdyn.studies.chain_stiffness.chain_stiffness_study",
    "thrustdyn.studies.chain_stiffness.shaft_mode_index_undamped",
    "thrustdyn.studies.chain_stiffness.case_chain_spec",
    "thrustdyn.studies.chain_stiffness.case_chain",
    "thrustdyn.studies.rig.settings.PadMapSettings",
    "thrustdyn.studies.rig.settings.CurveSettings",
    "thrustdyn.studies.rig.settings.ResponseSettings",
    "thrustdyn.studies.rig.settings.StudyValues",
    "thrustdyn.studies.rig.settings.WaterfallSettings",
    "thrustdyn.studies.rig.settings.LateralSettings",
    "thrustdyn.studies.rig.settings.ChainSettings",
    "thrustdyn.studies.rig.settings.TransientSettings",
    "thrustdyn.studies.rig.settings.RigSettings",
    "thrustdyn.studies.rig.stages.summary.SummaryData",
    "thrustdyn.studies.rig.stages.waterfalls.WaterfallsData",
    "thrustdyn.studies.sweep.point_key",
    "thrustdyn.studies.sweep.SweepResult",
    "thrustdyn.studies.sweep.run_sweep",
    "thrustdyn.studies.waterfall.map_point",
    "thrustdyn.studies.waterfall.describe_inputs",
    "thrustdyn.studies.waterfall.sensitivity_map",
    "thrustdyn.studies.waterfall.stored_point_path",
    "thrustdyn.studies.waterfall_case.get_study",
    "thrustdyn.studies.waterfall_case.study_case",
    "thrustdyn.studies.waterfall_case.case_at",
    "thrustdyn.studies.waterfall_case.check_parameter",
    "thrustdyn.studies.waterfall_case.case_value_system",
    "thrustdyn.studies.waterfall_case.case_sensitivity_map",
    "thrustdyn.studies.waterfall_case.study_sensitivity_map",
    "thrustdyn.studies.waterfall_results.SensitivityMap",
    "thrustdyn.studies.waterfall_results.assemble_map",
}


def _public_objects():
    for info in pkgutil.walk_packages(thrustdyn.__path__, "thrustdyn."):
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if name.startswith("_") or not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            if getattr(obj, "__module__", None) != module.__name__:
                continue
            yield f"{module.__name__}.{name}", module.__name__, obj


def _takes_arguments(obj) -> bool:
    try:
        return len(inspect.signature(obj).parameters) > 0
    except (TypeError, ValueError):
        return False


def problem(qualified: str, module: str, obj) -> str | None:
    """What is missing from the docstring of obj, or None."""
    doc = inspect.getdoc(obj) or ""
    if not doc.strip():
        return "no docstring"
    if module in EQUATION_ONLY_MODULES:
        return None if "=" in doc else "no equation in the docstring"
    if _takes_arguments(obj) and not SECTION.search(doc):
        return "no Parameters/Returns/Attributes section"
    return None


def test_public_names_have_numpydoc_docstrings():
    found = {q: problem(q, m, obj) for q, m, obj in _public_objects()}
    missing = sorted(f"{q}: {p}" for q, p in found.items() if p and q not in PENDING)
    assert not missing, "\n".join(missing)
    done = sorted(q for q in PENDING if q in found and found[q] is None)
    assert not done, "documented now, remove from PENDING: " + ", ".join(done)


def test_the_check_detects_a_missing_section():
    def documented(x):
        """Twice x.

        Parameters
        ----------
        x : float
            A number [m].

        Returns
        -------
        float
        """
        return 2 * x

    def summary_only(x):
        """Twice x."""
        return 2 * x

    def undocumented(x):
        return 2 * x

    assert problem("t.documented", "t", documented) is None
    assert problem("t.summary_only", "t", summary_only) == "no Parameters/Returns/Attributes section"
    assert problem("t.undocumented", "t", undocumented) == "no docstring"
