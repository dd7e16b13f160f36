"""The DeCamillo thrust-bearing rig rotor, as a lateral FE model (reference paper Table 2, §3.6).

Published (paper Table 2, §2.1): shaft length 1700 mm, shaft diameter 122 mm, collar outer
diameter 292 mm, rotor mass 213 kg, two thrust collars, tilting-pad journal bearings at both
ends, 6000–15000 rpm. Everything else below is an ASSUMPTION (the paper gives no figure):

- A1 material: generic steel, E = 206 GPa, ν = 0.3 (G = E/2(1+ν) = 79.2 GPa), ρ = 7850 kg/m³.
- A2 the shaft is a plain 122 mm cylinder over its 1700 mm (no journal/coupling steps are
  published); mass and stiffness diameters are both 122 mm along it. The collars are rigid
  disks on it (annulus 292/122 mm); the stiffening of the shaft under a collar is neglected
  (a shrunk-on collar adds mass and inertia but little bending stiffness; for an integral one
  this is conservative).
- A3 journal bearing centres 150 mm from each shaft end ("supported at both ends"; the 1700 mm
  length includes the coupling-hub seat of the flexible coupling at the drive end and a stub
  of the same length at the free end), so the journal span is 1400 mm. A span of 1550 mm or
  more (journals at the very ends) cannot reach the Table 6 frequencies with this shaft even
  on rigid supports (first mode ≤ 92 Hz), which rules it out.
- A4 collar centres 150 mm inboard of each journal centre (z = 300 mm and 1400 mm): room for a
  journal half-width, the thrust-bearing base ring and pads (267 mm OD pads) on the journal
  side of each collar. Thrust bearing #1 (loader side) sits at the first collar, #2 (fixed) at
  the second; the layout is symmetric.
- A5 mass balance: the collar width is the one unknown closed by the published total mass,
  w = (213 kg − m_shaft) / (2 ρ π (D² − d²)/4) = 65.7 mm; no coupling hub or end masses are
  added (the turbine drives through a fully flexible coupling, whose rotor-side hub is
  unknown and taken as included in the 213 kg via the collar width).
- A6 journal bearings: linear, isotropic, undamped, one stiffness k for both, calibrated
  (``calibrated_journal_stiffness_N_m``) so the first bending mode pair without collar
  tilting stiffness is 103.5 Hz / 118.6 Hz at 14000 rpm (paper Table 6), the nominal speed of
  the Table 4 studies 1–3. Interpretation: the two Table 6 values are the backward and forward
  whirl of the first bending mode (the paper: "due to the gyroscopic effect, the first bending
  mode is associated with the eigenvalues 1,2"): the collars, close to the journals, tilt
  strongly in that mode and split it gyroscopically by about this much (10 % here). For the
  other reading (103.5 Hz the first pair, 118.6 Hz the second pair) the best k is 4.03·10⁷ N/m
  (``calibrated_journal_stiffness_two_modes_N_m``) with an rms residual of 18.6 %
  (78 / 130 Hz): with supports stiff enough to put the first
  mode near 100 Hz (k ≳ 10⁸ N/m) the second pair is ≥ 2× higher. Result: k = 3.856·10⁸ N/m
  (a usual value for a tilting-pad journal on a 122 mm shaft), model 105.9 / 116.5 Hz,
  relative residuals +2.3 % / −1.8 %, rms 2.1 %.

The values below are data only: ``thrustdyn.case.build_rig_rotor`` builds the FE rotor from
them and ``thrustdyn.studies.rig_calibration.calibrate_rig_journal_stiffness`` re-runs the
A6 calibration (the tests check that it returns ``calibrated_journal_stiffness_N_m``).
"""

from __future__ import annotations

from typing import Any, Mapping

from thrustdyn.parameter_sets._frozen import frozen

RIG_ROTOR: Mapping[str, Any] = frozen(dict(
    shaft_length_mm=1700.0,                  # Table 2
    shaft_diameter_mm=122.0,                 # Table 2
    collar_diameter_mm=292.0,                # Table 2
    rotor_mass_kg=213.0,                     # Table 2
    young_modulus_GPa=206.0,                 # A1
    poisson_ratio=0.3,                       # A1
    density_kg_m3=7850.0,                    # A1
    journal_inset_mm=150.0,                  # A3: journal centres from each shaft end
    collar_inset_mm=300.0,                   # A4: collar centres from each shaft end
    calibrated_journal_stiffness_N_m=3.856e8,  # A6: result of the calibration study
    calibrated_journal_stiffness_two_modes_N_m=4.028e7,  # A6, the other reading (modes 0, 2)
    table6_targets_Hz=(103.5, 118.6),        # paper Table 6, without tilting stiffness
    calibration_speed_rpm=14000.0,           # A6
    calibration_modes=(0, 1),                # A6: backward and forward whirl, first bending
    calibration_modes_two_modes=(0, 2),      # A6, other reading: first and second bending pairs
    source="reference paper Table 2 (shaft, collars, mass), Table 6 (calibration targets); "
           "assumptions A1-A6 of this module",
))
"""The DeCamillo rig rotor (lengths in mm, modulus in GPa, SI otherwise)."""
