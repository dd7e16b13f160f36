"""thrustdyn: nonlinear axial dynamics of rotors on double-sided tilting-pad thrust bearings.

Layers, bottom up (the import rules are checked by tests/test_layers.py; docs/architecture.md):

- the floor: :mod:`thrustdyn.errors` (InputError, ConvergenceError, FilmClosureError),
  :mod:`thrustdyn.units` (every unit conversion), :mod:`thrustdyn.netcdf` (save/load of the
  result datasets), :mod:`thrustdyn.fingerprint` (the code hash of the caches and stages);
- physics: ``lubricant`` (Walther viscosity) -> ``pad`` (sector-pad THD film) -> ``bearing``
  (double-sided bearing curves F(x), C(x), tilting stiffness, cache) -> ``models`` (axial one
  mass and chain, lateral FE rotor, pad stability);
- ``solvers`` beside the physics: static equilibrium, linear modes, harmonic balance,
  continuation, folds, backbones, Floquet stability, time integration; they take a
  MechanicalSystem or an AxialForceLaw, never a bearing, and import only the floor;
- ``parameter_sets``: the papers' named values as data (errors and units only);
- ``case``: case files (:class:`thrustdyn.case.Case`) and the builders of physics objects
  from them or from parameter sets;
- on top: ``studies`` (sweeps, waterfalls, the Table 4 tilting study, the main job
  ``studies.rig``), ``io`` (report, JSON), ``plots`` (matplotlib) and ``cli`` (the
  ``thrustdyn`` command), not layered among themselves.
"""

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError, ThrustdynError

__version__ = "0.1.0"
__all__ = ["ConvergenceError", "FilmClosureError", "InputError", "ThrustdynError", "__version__"]
