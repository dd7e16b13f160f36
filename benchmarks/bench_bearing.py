"""Benchmark of the bearing layer (issue 3): a whole THD curve, both sides, 41 positions, on
2 cores (target ≤ 10 s); the same curve again from the on-disk cache (target ≤ 0.1 s); the
collar tilting stiffness at the zero-load equilibrium; the accuracy of the interpolated
stiffness against a direct perturbation of the pad solutions.
"""

from __future__ import annotations

import tempfile
import time


def run() -> list[dict]:
    from thrustdyn.bearing import collar_tilting_stiffness, compute_curves, zero_load_equilibrium
    from thrustdyn.case import build_bearing
    from thrustdyn.pad import solve_pad_film

    bearing = build_bearing("decamillo-2", clearance_um=260, speed_rpm=14000,
                            inlet_temperature_C=55)
    rows = []
    with tempfile.TemporaryDirectory() as cache_dir:
        t0 = time.perf_counter()
        curves = compute_curves(bearing, n_positions=41, workers=2, cache_dir=cache_dir)
        cold = time.perf_counter() - t0
        t0 = time.perf_counter()
        compute_curves(bearing, n_positions=41, workers=2, cache_dir=cache_dir)
        warm = time.perf_counter() - t0
    rows.append(dict(name="THD curve, 41 positions, both sides, 2 workers", value=cold, unit="s",
                     target="<= 10", note=f"decamillo-2, cl 260 µm, 14000 rpm, 55 °C, free-tilt "
                     f"damping; table {curves.x_min_m * 1e6:.1f}-{curves.x_max_m * 1e6:.1f} µm"))
    rows.append(dict(name="same curve from cache", value=warm, unit="s", target="<= 0.1",
                     note="one NetCDF read + spline construction"))
    # unequal sides: no per-side reuse, both pad sets really solved (41 films each)
    mixed = build_bearing("decamillo-1", reverse="decamillo-2", clearance_um=260,
                          speed_rpm=14000, inlet_temperature_C=55)
    with tempfile.TemporaryDirectory() as cache_dir:
        t0 = time.perf_counter()
        compute_curves(mixed, n_positions=41, workers=2, cache_dir=cache_dir)
        mixed_cold = time.perf_counter() - t0
    rows.append(dict(name="THD curve, 41 positions, two different pad sets, 2 workers",
                     value=mixed_cold, unit="s", target="<= 10",
                     note="direct decamillo-1 (6 pads), reverse decamillo-2 (8 pads)"))
    # a starved bearing (issue 11): decamillo-1 at 600 l/min per bearing starves both sides
    # past ~110 µm; its curve = flooded films + the load-driven starved branch of each side
    starved = build_bearing("decamillo-1", clearance_um=260, speed_rpm=14000,
                            inlet_temperature_C=55, flow_l_min=600.0)
    with tempfile.TemporaryDirectory() as cache_dir:
        t0 = time.perf_counter()
        s_curves = compute_curves(starved, n_positions=41, workers=2, cache_dir=cache_dir)
        starved_cold = time.perf_counter() - t0
    rows.append(dict(name="starved THD curve, 41 positions, both sides, 2 workers",
                     value=starved_cold, unit="s", target="<= 10",
                     note=f"decamillo-1, 600 l/min per bearing; table "
                     f"{s_curves.x_min_m * 1e6:.1f}-{s_curves.x_max_m * 1e6:.1f} µm"))
    eq = zero_load_equilibrium(curves)
    t0 = time.perf_counter()
    tilt = collar_tilting_stiffness(bearing, eq.x_m, workers=2)
    rows.append(dict(name="collar tilting stiffness (THD, 8 pads x ±γ; reverse reused at x0)",
                     value=time.perf_counter() - t0, unit="s", target="-",
                     note=f"K = {tilt.total_Nm_rad:.4g} N·m/rad at x0 = {eq.x_m * 1e6:.1f} µm"))
    rows.append(dict(name="zero-load stiffness", value=eq.stiffness_N_m, unit="N/m", target="-",
                     note=f"damping {eq.damping_N_s_m:.4g} N·s/m"))
    # interpolated k vs −dF/dx from pad solves, between table nodes
    g, cl = bearing.direct, bearing.clearance_m
    worst = 0.0
    for frac in (0.2, 0.35, 0.5, 0.65, 0.8):
        x = curves.x_min_m + frac * (curves.x_max_m - curves.x_min_m) + 0.3e-6
        dx = 1e-4 * x
        f = []
        for s in (dx, -dx):
            w = [solve_pad_film(g, bearing.lubricant, film_m=h, speed_rad_s=bearing.speed_rad_s,
                                inlet_temperature_K=bearing.inlet_temperature_K,
                                options=bearing.pad_options).load_N for h in (x + s, cl - x - s)]
            f.append(g.n_pads * (w[0] - w[1]))
        k_direct = -(f[0] - f[1]) / (2 * dx)
        worst = max(worst, abs(float(curves.stiffness(x)) / k_direct - 1))
    rows.append(dict(name="interpolated stiffness error vs pad perturbation (max of 5)",
                     value=worst, unit="1", target="<= 0.01", note="41 positions, THD"))
    return rows


if __name__ == "__main__":
    for row in run():
        print(f"{row['name']}: {row['value']:.4g} {row['unit']} (target {row['target']}) "
              f"- {row['note']}")
