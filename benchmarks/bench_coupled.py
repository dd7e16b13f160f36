"""Benchmarks of the coupled lateral-axial rotor (issue 10, item 7): Campbell diagram, a
nonlinear coupled frequency response with stability, and the cost of stability vs DOFs."""

from __future__ import annotations

import math
import time

import numpy as np


def _rig(clearance_um, bearings):
    from thrustdyn.bearing import compute_curves
    from thrustdyn.case import build_bearing, build_rig_rotor, rig_nodes_for
    from thrustdyn.bearing.collar_law import collar_law
    from thrustdyn.models.coupled import CollarSpec, coupled_rotor

    rotor = build_rig_rotor(None, (0.0, 0.0), 2000.0)
    nodes = rig_nodes_for(rotor.node_positions_m).collars
    specs, laws = {}, {}
    for name in bearings:
        b = build_bearing(name, clearance_um=clearance_um, speed_rpm=14000,
                          inlet_temperature_C=55)
        laws[name] = collar_law(b, compute_curves(b, n_positions=41, workers=2))
        specs[name] = CollarSpec(nodes[int(name[-1]) - 1], (0.061, 0.146))
    return coupled_rotor(rotor, specs, laws, speed_rpm=14000.0)


def run() -> list[dict]:
    from thrustdyn.models.coupled import AxialProbe, coupled_campbell, excitation_vector
    from thrustdyn.models.coupled.reduced import nonlinear_response, reduce

    rows = []
    load = _rig(260.0, ("decamillo-1", "decamillo-2"))
    load.equilibrium
    probe = AxialProbe(1, 0.12, 0.0)
    t0 = time.perf_counter()
    coupled_campbell(load, 6000, 15000, 31, probe=probe, max_frequency_Hz=600.0)
    t_full = time.perf_counter() - t0
    t0 = time.perf_counter()
    coupled_campbell(load, 6000, 15000, 31, probe=probe, max_frequency_Hz=600.0,
                     reduction_cutoff_Hz=3000.0)
    t_red = time.perf_counter() - t0
    rows.append({"name": "coupled Campbell, 31 speeds, rig load case, modes to 600 Hz (reduced, 3 kHz)",
                 "value": t_red, "unit": "s", "target": "<= 2",
                 "note": f"full {load.n_dof}-DOF model: {t_full:.2f} s"})

    clr = _rig(600.0, ("decamillo-2",))
    node = clr.collars[0].node
    e = excitation_vector(clr, "axial", node, 700.0) + excitation_vector(clr, "lateral_x", 8, 2000.0)
    red = reduce(clr, cutoff_Hz=1000.0, excitation_N=e)
    t0 = time.perf_counter()
    r = nonlinear_response(red, (60.0, 270.0), AxialProbe(0, 0.12, 0.0), harmonics=5)
    t_nl = time.perf_counter() - t0
    rows.append({"name": "nonlinear coupled FRF with stability (Magnus)", "value": t_nl,
                 "unit": "s", "target": "<= 30 (>= 100 points)",
                 "note": f"{r.response.n_points} points, {red.n_dof} DOF, H = 5"})

    # cost of stability per point vs DOFs (reduced systems with more modes), Hill and Magnus
    from thrustdyn.solvers.continuation import frequency_response

    costs = {}
    for n_modes in (0, 8, 18, 37):
        sub = reduce(clr, n_modes=n_modes, excitation_N=e)
        for method in ("none", "magnus", "hill"):
            kw = dict(stability=method != "none")
            if method != "none":
                kw["stability_method"] = method
            t0 = time.perf_counter()
            fr = frequency_response(sub, (2 * math.pi * 90, 2 * math.pi * 130), harmonics=5,
                                    ds_max=0.3, max_points=12, **kw)
            costs[(sub.n_dof, method)] = (time.perf_counter() - t0) / fr.n_points
    dofs = sorted({k[0] for k in costs})
    for method in ("magnus", "hill"):
        per = [costs[(n, method)] - costs[(n, "none")] for n in dofs]
        # growth exponent of the stability cost between the second and the largest size
        exponent = math.log(per[-1] / per[1]) / math.log(dofs[-1] / dofs[1])
        rows.append({"name": f"stability cost per point vs DOFs ({method}): growth exponent",
                     "value": float(exponent), "unit": "1",
                     "target": "<= 1 up to 40 DOF (solvers/stability.py)",
                     "note": ", ".join(f"{n}: {1e3 * p:.2f} ms" for n, p in zip(dofs, per))})
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
