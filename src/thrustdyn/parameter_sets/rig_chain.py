"""The DeCamillo rig's axial chain: shaft, bearing #1 housing on the loader, bearing #2 on a support.

Published (reference paper §2, Table 2): the shaft is one lumped mass of 213 kg; a hydraulic
loader pushes the housing (carrier) of bearing #1; the load passes through collar 1, the shaft
and collar 2 into bearing #2, whose housing is fixed to the rig base. The paper's model treats
both housings and the pivots as rigid. Every value below is an ASSUMPTION (neither the paper
nor DeCamillo's report gives one); the chain study (thrustdyn.studies.chain_stiffness) sweeps
the two that matter most, so read its figure before trusting any single value:

- C1 housing_1_mass_kg = 25 kg: the loader-side bearing carrier (a steel ring around 267 mm
  pads, ~300/400 mm diameters, ~60 mm thick: ≈ 25 kg) plus the loader piston.
- C2 loader_stiffness_N_m = 0: the hydraulic loader is a constant-force source (its oil column
  is fed at a set pressure through a regulator; its own stiffness is unknown). inf gives the
  paper's rigid loader (the housing held at its offset: the one-mass model).
- C3 housing_2_mass_kg = 40 kg: bearing #2 carrier and the part of its pedestal that moves
  with it axially.
- C4 support_stiffness_N_m = 5e8 N/m: axial stiffness of bearing #2's housing + pedestal +
  base (typical pedestal values are 1e8–1e9 N/m; the films, ~6e8 N/m per face at 260 µm,
  are of the same order, so the support matters).
- C5 support_damping_N_s_m = 0: no structural damping (conservative: the films damp).
- C6 pivot: rigid (the paper). A plausible compliant alternative, for the study: a spherical
  steel pivot of 25 mm radius on a hardened steel seat (HERTZ_PIVOT_EXAMPLE), or a linear
  pivot stiffness per pad.

Each preset holds the fields of ``thrustdyn.case.RigChainParameters`` in SI (+ ``source``);
``thrustdyn.case.rig_chain_parameters`` validates a preset with overrides.
"""

from __future__ import annotations

from typing import Any, Mapping

from thrustdyn.parameter_sets._frozen import frozen

_ASSUMED = "assumptions C1-C6 of this module (neither the paper nor DeCamillo's report gives them)"

RIG_CHAIN: Mapping[str, Any] = frozen(dict(
    housing_1_mass_kg=25.0,       # C1: bearing #1 carrier + loader piston
    loader_stiffness_N_m=0.0,     # C2: 0 constant force, inf rigid
    housing_2_mass_kg=40.0,       # C3: bearing #2 carrier
    support_stiffness_N_m=5e8,    # C4: bearing #2 support (inf rigid)
    support_damping_N_s_m=0.0,    # C5: support damping
    pivot=frozen({"kind": "rigid"}),  # C6: pad pivots
    source=_ASSUMED,
))
"""The default rig chain (assumptions C1–C6; SI units)."""

HERTZ_PIVOT_EXAMPLE: Mapping[str, Any] = frozen(
    {"kind": "hertz", "radius_mm": 25.0, "pivot_modulus_GPa": 210.0, "pivot_poisson": 0.3,
     "seat_modulus_GPa": 210.0, "seat_poisson": 0.3})
"""C6 alternative: 25 mm steel sphere on a steel seat (an assumption, not a published value)."""

CHAIN_PRESETS: Mapping[str, Mapping[str, Any]] = frozen({"decamillo-rig": RIG_CHAIN})
"""Chain preset name (the [chain] table's ``preset``) -> parameter set."""

