"""Benchmark of the bearing layer (issues 3, 14): a whole THD curve, both sides, 41 positions, on
one worker (CPU) and on 2 cores (target ≤ 10 s); the parallel efficiency of a curve-heavy study
(8 curves in one pool: 1 process, 2 local processes, a Dask LocalCluster of 2 workers; wall, CPU,
the tasks' CPU and ideal speed-up, load before/after; ``--parallel`` runs only these); the same curve again from the on-disk cache (target ≤ 0.1 s); the
collar tilting stiffness at the zero-load equilibrium; the accuracy of the interpolated
stiffness against a direct perturbation of the pad solutions.
"""

from __future__ import annotations

import math
import os
import resource
import tempfile
import time


def _cpu() -> float:
    """CPU seconds of this process and its reaped children (the pool's workers)."""
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(
        resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _timed(fn):
    """(result, wall s, CPU s incl. workers, load average before)."""
    load = os.getloadavg()[0]
    c0, t0 = _cpu(), time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0, _cpu() - c0, load


def _greedy_makespan(costs, n_workers: int) -> float:
    """Makespan of tasks of these costs handed in order to the first free of n workers."""
    free_at = [0.0] * n_workers
    for c in costs:
        k = free_at.index(min(free_at))
        free_at[k] += c
    return max(free_at)


def _parallel_rows() -> list[dict]:
    """A curve-heavy study: the curves of 8 inlet temperatures (decamillo-2, THD, 41
    positions), every pad solution in one pool (compute_curves_many), no cache, on 1 process,
    on 2 local processes and on a Dask LocalCluster of 2 single-threaded workers (the same
    side runs through ``parallel_scope``): wall and CPU (self + children; Dask: + the
    workers' own CPU), the tasks' CPU and the speed-up their schedule allows, the load
    average before and after each run."""
    from thrustdyn.bearing import compute_curves_many
    from thrustdyn.bearing.parallel import parallel_scope
    from thrustdyn.case import build_bearing
    from thrustdyn.processes import open_pool
    from thrustdyn.studies.execution import warm_imports

    warm_imports()  # a pool forks a warm parent; the first NetCDF write imports dask
    bearings = [build_bearing("decamillo-2", clearance_um=260, speed_rpm=14000,
                              inlet_temperature_C=t) for t in range(40, 80, 5)]

    def curves(workers):
        return compute_curves_many(bearings, n_positions=41, workers=workers, use_cache=False)

    rows, got = [], {}
    for label, workers, dask in (("1 process", 1, None), ("2 local processes", 2, None),
                                 ("Dask LocalCluster, 2 workers", 2, "local:2")):
        if dask is None:
            with parallel_scope() as scope:
                _, wall, cpu, load = _timed(lambda: curves(workers))
        else:
            with open_pool(dask=dask) as pool:
                client = pool.executor._client
                before = sum(client.run(time.process_time).values())
                with parallel_scope(pool) as scope:
                    _, wall, cpu, load = _timed(lambda: curves(workers))
                cpu += sum(client.run(time.process_time).values()) - before
        task_cpu = sum(scope.task_cpu_s)
        ideal = task_cpu / _greedy_makespan(scope.task_cpu_s, workers)
        got[label] = (wall, cpu, task_cpu)
        rows.append(dict(name=f"8 THD curves (40-75 °C), 41 positions, {label}",
                         value=wall, unit="s wall", target="", cpu_s=cpu,
                         note=f"CPU {cpu:.2f} s (self + children); {len(scope.task_cpu_s)} "
                              f"tasks, task CPU {task_cpu:.2f} s (longest "
                              f"{max(scope.task_cpu_s):.2f}), ideal speed-up on {workers} "
                              f"{ideal:.2f}x; load average {load:.2f} before, "
                              f"{os.getloadavg()[0]:.2f} after"))
    serial = got["1 process"]
    for label in ("2 local processes", "Dask LocalCluster, 2 workers"):
        wall, cpu, task_cpu = got[label]
        rows.append(dict(name=f"parallel speed-up of the curve study, {label} / 1 process",
                         unit="x", value=serial[0] / wall, target=">= 1.8",
                         note=f"wall; CPU overhead vs 1 process {cpu - serial[1]:+.2f} s; only "
                              "meaningful with two idle cores (see the load averages)"))
    rows.append(dict(name="Dask wall / local processes wall (curve study)", unit="",
                     value=got["Dask LocalCluster, 2 workers"][0] / got["2 local processes"][0],
                     target="<= 1.10", note="the same side runs on both executors"))
    rows.append(_schedule_row(bearings))
    return rows


def _schedule_row(bearings) -> dict:
    """The 2-worker speed-up the pool's schedule allows, from CPU seconds (load-independent):
    each run task of the 2-worker study timed serially (process CPU), then the pool's greedy
    assignment in submission order replayed on 2 workers; speed-up = the 1-worker study's CPU
    (the same runs when there are at least as many sides as workers) / the 2-worker
    makespan."""
    from thrustdyn.bearing.positions import position_grid
    from thrustdyn.bearing.side_curve import run_tasks, solve_side_run

    def per_side(n_workers):
        return 2 * max(1, math.ceil(n_workers / len(bearings)))  # as compute_curves_many

    def task_costs(n_workers):
        tasks = []
        for b in bearings:
            films = position_grid(b.clearance_m, 41, 0.03 * b.clearance_m)
            tasks += run_tasks(b, b.direct, films, True, per_side(n_workers))[0]
        tasks.sort(key=lambda t: min(t[2]))  # the pool's order: thinnest films first
        costs = []
        for t in tasks:
            c0 = time.process_time()
            solve_side_run(t)
            costs.append(time.process_time() - c0)
        return costs

    costs = task_costs(2)
    # the same runs on one worker when the study has as many sides as workers or more
    serial = sum(costs) if per_side(1) == per_side(2) else sum(task_costs(1))
    makespan = _greedy_makespan(costs, 2)
    return dict(name="2-worker speed-up of the curve study from its task CPU seconds",
                value=serial / makespan, unit="x", target=">= 1.8", cpu_s=serial,
                note=f"1-worker runs {serial:.1f} s CPU; 2-worker runs {sum(costs):.1f} s CPU, "
                     f"makespan {makespan:.1f} s (greedy, submission order); no pool start, "
                     "pickling or cache writes counted")


def run() -> list[dict]:
    from thrustdyn.bearing import collar_tilting_stiffness, compute_curves, zero_load_equilibrium
    from thrustdyn.case import build_bearing
    from thrustdyn.pad import solve_pad_film

    bearing = build_bearing("decamillo-2", clearance_um=260, speed_rpm=14000,
                            inlet_temperature_C=55)
    rows = []
    # one worker, no pool: the CPU of the curve itself (issue 14: half of the 8.7 s it cost
    # with cold pad solves and a sparse LU per solve, both bearings of the rig)
    _, wall1, cpu1, load1 = _timed(lambda: compute_curves(
        bearing, n_positions=41, workers=1, use_cache=False))
    rows.append(dict(name="THD curve, 41 positions, both sides, 1 worker, CPU", value=cpu1,
                     unit="s", target="<= 2.4 (half of 4.87 s before issue 14)", cpu_s=cpu1,
                     note=f"wall {wall1:.1f} s, load average {load1:.2f} before; decamillo-2"))
    with tempfile.TemporaryDirectory() as cache_dir:
        load = os.getloadavg()[0]
        c0, t0 = _cpu(), time.perf_counter()
        curves = compute_curves(bearing, n_positions=41, workers=2, cache_dir=cache_dir)
        cold, cold_cpu = time.perf_counter() - t0, _cpu() - c0
        t0 = time.perf_counter()
        compute_curves(bearing, n_positions=41, workers=2, cache_dir=cache_dir)
        warm = time.perf_counter() - t0
    rows.append(dict(name="THD curve, 41 positions, both sides, 2 workers", value=cold, unit="s",
                     target="<= 10", cpu_s=cold_cpu,
                     note=f"decamillo-2, cl 260 µm, 14000 rpm, 55 °C, free-tilt "
                     f"damping; table {curves.x_min_m * 1e6:.1f}-{curves.x_max_m * 1e6:.1f} µm; "
                     f"load average {load:.2f} before"))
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
    rows += _parallel_rows()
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
    import sys

    for row in (_parallel_rows() if "--parallel" in sys.argv[1:] else run()):
        print(f"{row['name']}: {row['value']:.4g} {row['unit']} (target {row['target']}) "
              f"- {row['note']}")
