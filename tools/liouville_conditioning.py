"""Why the Floquet multipliers of a rig response missed Liouville's formula: the formed monodromy.

For each point given as ``study:arrangement:flow_l_min:load_kN`` (the nonsmooth stage's grid,
e.g. ``load:directed:166.6:5``) this computes the stage's frequency response and, at each of
its points, the multipliers two ways from the same Magnus steps (and saltation matrices):

* the eigenvalues of the formed product Φ(T) (the former way): absolute error ≈ ε·‖Φ‖;
* from the steps without forming Φ (solvers.product_spectrum, the current way).

It prints, per response, the largest gap of each to ln det Φ = Σ tr Ω_k (exact for the steps),
how many of the formed product's smallest multipliers sit within two orders of magnitude of
its round-off floor ε·‖Φ‖ (or overflow), and whether the two ways differ in the stability
verdict or in the count of real multipliers below −1 (what names a period doubling)::

    python tools/liouville_conditioning.py load:directed:166.6:5 load:flooded-housing:100:0.5
"""

from __future__ import annotations

import os
import sys

import numpy as np


def main(argv: list[str]) -> None:
    from thrustdyn.case import case_axial_system, case_with_flow, cases_bearing_laws, load_case
    from thrustdyn.solvers import stability as st
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.fourier import FourierBasis
    from thrustdyn.solvers.harmonic_balance import HarmonicBalance
    from thrustdyn.studies.rig.simulation import RigSimulation
    from thrustdyn.studies.rig.stages.flow import FLOW_POSITIONS
    from thrustdyn.units import hz_to_rad_s

    sim = RigSimulation(load_case("decamillo-rig"), "/tmp/liouville-conditioning", workers=1,
                        cache_dir=os.environ.get("THRUSTDYN_CACHE_DIR"))
    eps, ln10 = np.finfo(float).eps, np.log(10.0)
    for spec in argv:
        study, arrangement, flow, load = spec.split(":")
        sc = sim.sweep_case(study)
        if len(sc.bearings) == 1:  # as the stage: the thrust on the shaft
            sc = sc.with_fields({"rotor.static_load_mode": "shaft"}, sc.name)
        exc = sc.excitation
        case = case_with_flow(sc, float(flow), None, arrangement)
        laws = cases_bearing_laws([case], n_positions=FLOW_POSITIONS, workers=1,
                                  cache_dir=sim.cache_dir)[0]
        system = case_axial_system(case, static_load_kN=float(load), laws=laws).system
        band = tuple(hz_to_rad_s(np.asarray((exc.frequency_min_Hz, exc.frequency_max_Hz))))
        r = frequency_response(system, band, harmonics=exc.harmonics, ds_max=0.1)
        hb = HarmonicBalance(system, FourierBasis(r.harmonics, r.n_samples))
        Y = np.concatenate([r.coefficients_m.reshape(len(r.omega_rad_s), -1),
                            r.omega_rad_s[:, None]], axis=1)
        steps = st.piecewise_law_steps(hb)
        with np.errstate(all="ignore"):
            Phi = st.monodromy_matrices_magnus(hb, Y, steps)
            formed = st.monodromy_eigenvalues(Phi)
            log_formed = np.log(np.abs(formed))
            floor = np.log(eps * np.abs(Phi).max(axis=(1, 2)))
        factors = st.floquet_spectra_magnus(hb, Y, steps)
        det = factors.log_abs_determinant
        with np.errstate(invalid="ignore"):
            gap_formed = np.abs(log_formed.sum(axis=1) - det) / ln10
        gap_factors = np.abs(factors.log_modulus.sum(axis=1) - det) / ln10
        bad = ~(gap_formed <= 1.0)
        at_floor = bad & (~np.isfinite(log_formed.min(axis=1))
                          | (np.abs(log_formed.min(axis=1) - floor) < 2 * ln10))
        stable_f = np.max(np.abs(formed), axis=1) < 1 - 1e-9
        stable_p = np.max(factors.log_modulus, axis=1) < np.log(1 - 1e-9)

        def below_minus_one(m):
            return np.sum((np.abs(m.imag) <= 1e-12 * np.abs(m)) & (m.real < -1), axis=1)

        print(f"{spec}: {len(Y)} points ({r.stability_method}); log10|ρ| from the steps "
              f"{np.min(factors.log_modulus) / ln10:.4g} to {np.max(factors.log_modulus) / ln10:.4g}")
        print(f"  gap to ln det Φ [orders]: formed {np.nanmax(np.where(np.isnan(gap_formed), np.inf, gap_formed)):.3g}, "
              f"from the steps {np.max(gap_factors):.2g} (converged: {bool(factors.converged.all())})")
        print(f"  points off by > 1 order with the formed Φ: {int(bad.sum())}, of which at its "
              f"round-off floor ε‖Φ‖ or overflowed: {int(at_floor.sum())}")
        print(f"  stability verdicts that differ: {int(np.sum(stable_f != stable_p))}; points "
              f"whose count of real multipliers below −1 differs: "
              f"{int(np.sum(below_minus_one(formed) != below_minus_one(factors.multipliers)))}")


if __name__ == "__main__":
    main(sys.argv[1:])
