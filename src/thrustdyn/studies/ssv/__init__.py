"""Where and why a machine vibrates axially: the mechanisms that put a line on an axial
probe, evaluated at one operating point (:mod:`.point`), ranked against a measured line
(:mod:`.diagnosis`) and mapped over two case fields on the study engine (:mod:`.map`).

One file per mechanism, each built on the model that already computes it:

- :mod:`.axial_resonance`: the linearised axial chain (one-mass model or [chain]);
- :mod:`.bending`: the coupled rotor's bending modes seen through the collar tilt;
- :mod:`.rattling`: the dead-band backbone (:mod:`thrustdyn.studies.rattling`);
- :mod:`.self_excited`: the collar + pads model, linear (pad instability) and its Hopf
  points and limit cycles (:mod:`thrustdyn.solvers.hopf`, :mod:`thrustdyn.solvers.limit_cycle`);
- :mod:`.subharmonic`: period doublings and Neimark-Sacker points of the forced response
  under the case's excitation and a collar runout's lines (:mod:`thrustdyn.solvers.bifurcations`).
"""
