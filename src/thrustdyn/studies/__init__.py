"""Workflows on top of the physics: the main job, sweeps, studies, the paper's tables.

Vocabulary (one name, one thing):

- **study**: a ``thrustdyn study`` file (:mod:`thrustdyn.studies.study_file`: a case, outputs,
  a grid or Monte Carlo samples over dotted case fields) and its run (``Study``,
  ``StudyFile``, ``StudySettings``, ``load_study``, ``run_study``); ``rig-tolerances`` is a
  built-in one.
- **Table 4 study**: one entry of the reference paper's Table 4 (installed bearings, nominal
  point, swept parameter: ``load``, ``clearance``, ``temperature``, ``speed``;
  ``thrustdyn.parameter_sets.table4.Table4Study``, ``TABLE4``, ``TABLE4_STUDIES``).
- **sweep**: one case parameter swept over values from a nominal point, what a waterfall or
  sensitivity map computes (``WATERFALL_SWEEPS``: the four Table 4 studies and the ``flow``
  sweep, ``get_sweep``, ``sweep_case``, ``sweep_sensitivity_map``; the chain's
  ``chain_stiffness_sweep``). The CLI keeps ``--study NAME`` on ``waterfall`` and ``campbell``
  and the JSON key ``stiffness_study`` (documented interface).
- **analysis**: one computation of a command on one system (``coupled_analysis``).
- The package name ``studies`` is the workflow layer; a case's ``[studies]`` table holds the
  main job's stage settings (``thrustdyn.studies.rig.RigSettings``).
"""
