"""Pad layer benchmark: equilibrium solve times at the default grid and its grid-converged
accuracy (load at fixed pivot film vs Richardson extrapolation from two finer grids).

The THD cost's growth with the node count (21 x 31 to 41 x 61, issue 25) is measured on the
same point, load- and film-driven. Times are the best of the repetitions in CPU seconds of this process (time.process_time: the
figure that does not depend on the machine's load); the ratios of the mass-conserving and the
starved solves to the flooded one use the best of the same number of repetitions for all.

Run: .venv/bin/python benchmarks/bench_pad.py
"""

from __future__ import annotations

import math
import time

from thrustdyn.pad import OilSupply, PadSolverOptions, solve_pad_film, solve_pad_load
from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.units import celsius_to_kelvin, m3_s_to_l_min, rpm_to_rad_s

GEO = build_pad_geometry("decamillo-1")
OIL = build_lubricant("ISO VG32")
RUN = dict(speed_rad_s=rpm_to_rad_s(14000.0), inlet_temperature_K=celsius_to_kelvin(55.0))
LOAD_N = 10e3 / GEO.n_pads  # the paper's Fig. 8 point: side load 10 kN


def _best_time(fn, repeats=7):
    """Best CPU seconds of one call over `repeats` calls (after one warm-up call)."""
    fn()  # warm caches (grid, patterns)
    times = []
    for _ in range(repeats):
        t = time.process_time()
        fn()
        times.append(time.process_time() - t)
    return min(times)


THIN_FILM_M = 15e-6
"""A thin film for the THD coupling's fixed point (its sweeps are counted in the row)."""


def _energy_sweeps(fn) -> int:
    """Energy sweeps (THD fixed-point iterations) of one call of ``fn``."""
    import thrustdyn.pad.solver as solver

    original, count = solver._energy, [0]

    def counted(*args, **kwargs):
        count[0] += 1
        return original(*args, **kwargs)

    solver._energy = counted
    try:
        fn()
    finally:
        solver._energy = original
    return count[0]


def _grid_error(thermal: bool, film_m: float):
    """Relative load error of the default grid vs Richardson extrapolation of 2x and 4x grids."""
    default = PadSolverOptions()
    loads = []
    for m in (1, 2, 4):
        opts = PadSolverOptions(n_r=(default.n_r - 1) * m + 1, n_theta=(default.n_theta - 1) * m + 1,
                                thermal=thermal)
        loads.append(solve_pad_film(GEO, OIL, film_m=film_m, options=opts, **RUN).load_N)
    order = math.log2(abs(loads[1] - loads[0]) / abs(loads[2] - loads[1]))
    p = max(min(order, 2.0), 1.0)
    extrapolated = loads[2] + (loads[2] - loads[1]) / (2**p - 1)
    return abs(loads[0] / extrapolated - 1.0), order


def _growth_rows(repeats: int = 5) -> list[dict]:
    """THD cost against the node count, 21 x 31 up to ~4x its nodes (41 x 61), load- and
    film-driven: best CPU of ``repeats`` interleaved rounds per grid, the growth exponent
    d ln(CPU) / d ln(nodes) between the default and the finest grid and between neighbours."""
    import os

    grids = ((21, 31), (29, 43), (41, 61))
    calls = {
        "load-driven": lambda o: solve_pad_load(GEO, OIL, load_N=LOAD_N, options=o, **RUN),
        "film-driven": lambda o: solve_pad_film(GEO, OIL, film_m=60e-6, options=o, **RUN),
    }
    options = {g: PadSolverOptions(n_r=g[0], n_theta=g[1]) for g in grids}
    load = os.getloadavg()[0]
    best = {(m, g): math.inf for m in calls for g in grids}
    for m, fn in calls.items():
        for g in grids:
            fn(options[g])  # warm-up (grid, patterns)
    for _ in range(repeats):
        for m, fn in calls.items():
            for g in grids:
                t = time.process_time()
                fn(options[g])
                best[m, g] = min(best[m, g], time.process_time() - t)
    rows = []
    nodes = {g: g[0] * g[1] for g in grids}
    for m in calls:
        first, last = grids[0], grids[-1]
        exponent = math.log(best[m, last] / best[m, first]) / math.log(nodes[last] / nodes[first])
        local = ", ".join(
            f"{a[0]}x{a[1]}->{b[0]}x{b[1]} "
            f"{math.log(best[m, b] / best[m, a]) / math.log(nodes[b] / nodes[a]):.2f}"
            for a, b in zip(grids, grids[1:]))
        steepest = max(math.log(best[m, b] / best[m, a]) / math.log(nodes[b] / nodes[a])
                       for a, b in zip(grids, grids[1:]))
        rows.append(dict(name=f"pad THD {m}: cost growth exponent in nodes, steepest between "
                              f"neighbouring grids up to 41x61 ({nodes[last] / nodes[first]:.2f}x "
                              "the nodes of 21x31)",
                         value=steepest, unit="1", target="<= 1.2", target_id="25.5-growth",
                         note="CPU " + ", ".join(f"{g[0]}x{g[1]} {best[m, g] * 1e3:.1f} ms"
                                                 for g in grids)
                         + f"; 21x31 -> 41x61 overall {exponent:.2f}; between neighbours {local}; "
                           f"best of {repeats} interleaved; "
                           f"load {load:.2f} before"))
    return rows


def run() -> list[dict]:
    default = PadSolverOptions()
    grid = f"{default.n_r}x{default.n_theta} nodes (r x theta)"
    iso = PadSolverOptions(thermal=False)
    t_iso = _best_time(lambda: solve_pad_load(GEO, OIL, load_N=LOAD_N, options=iso, **RUN))
    t_thd = _best_time(lambda: solve_pad_load(GEO, OIL, load_N=LOAD_N, **RUN), repeats=5)
    t_iso_film = _best_time(lambda: solve_pad_film(GEO, OIL, film_m=60e-6, options=iso, **RUN))
    t_thd_film = _best_time(lambda: solve_pad_film(GEO, OIL, film_m=60e-6, **RUN), repeats=5)
    t_thd_thin = _best_time(lambda: solve_pad_film(GEO, OIL, film_m=THIN_FILM_M, **RUN), repeats=5)
    thin_sweeps = _energy_sweeps(lambda: solve_pad_film(GEO, OIL, film_m=THIN_FILM_M, **RUN))
    flooded = solve_pad_load(GEO, OIL, load_N=LOAD_N, **RUN)
    mass = PadSolverOptions(cavitation="mass_conserving")
    starved = OilSupply(flow_m3_s=0.8 * flooded.flow_m3_s)
    starved_sol = solve_pad_load(GEO, OIL, load_N=LOAD_N, supply=starved, **RUN)
    ratio_repeats = 9
    t_flooded = _best_time(lambda: solve_pad_load(GEO, OIL, load_N=LOAD_N, **RUN), ratio_repeats)
    t_mc = _best_time(lambda: solve_pad_load(GEO, OIL, load_N=LOAD_N, options=mass, **RUN),
                      ratio_repeats)
    t_starved = _best_time(lambda: solve_pad_load(GEO, OIL, load_N=LOAD_N, supply=starved, **RUN),
                           ratio_repeats)
    e_iso, o_iso = _grid_error(False, 60e-6)
    e_thd, o_thd = _grid_error(True, 60e-6)
    return [
        dict(name="pad isothermal load-driven equilibrium", value=t_iso * 1e3, unit="ms", target=20.0,
             note=f"decamillo-1, 1667 N/pad, 14000 rpm, 55 °C, {grid}"),
        dict(name="pad THD load-driven equilibrium", value=t_thd * 1e3, unit="ms", target=250.0,
             note=f"same point, adiabatic energy equation, {grid}"),
        dict(name="pad THD load-driven equilibrium (issue 25 target)", value=t_thd * 1e3,
             unit="ms CPU", target="<= 20", target_id="25.5-default", cpu_s=t_thd,
             note=f"the row above against issue 25's bound, {grid}"),
        dict(name="pad isothermal film-driven free tilt", value=t_iso_film * 1e3, unit="ms", target=20.0,
             note=f"h_p = 60 µm, {grid}"),
        dict(name="pad THD film-driven free tilt", value=t_thd_film * 1e3, unit="ms", target=250.0,
             note=f"h_p = 60 µm, {grid}"),
        dict(name="pad THD film-driven free tilt, thin film", value=t_thd_thin * 1e3, unit="ms",
             target=250.0, note=f"h_p = {THIN_FILM_M * 1e6:.0f} µm (a rise of ~280 K), cold start, "
             f"{thin_sweeps} energy sweeps, {grid}"),
        dict(name="pad THD mass-conserving flooded / Swift-Stieber", value=t_mc / t_flooded,
             unit="x", target=3.0, cpu_s=t_mc,
             note=f"load-driven, same point, CPU {t_mc * 1e3:.1f} ms vs {t_flooded * 1e3:.1f} ms "
             f"(best of {ratio_repeats}), {grid}"),
        dict(name="pad THD starved (80 % supply) / flooded", value=t_starved / t_flooded, unit="x",
             target=3.0, cpu_s=t_starved,
             note=f"load-driven, supply 0.8 x flooded demand "
             f"({m3_s_to_l_min(0.8 * flooded.flow_m3_s):.1f} l/min per pad; inlet fill "
             f"{starved_sol.inlet_fill_fraction:.3f}, h_p {starved_sol.film_pivot_m * 1e6:.1f} vs "
             f"{flooded.film_pivot_m * 1e6:.1f} µm), CPU {t_starved * 1e3:.1f} ms vs "
             f"{t_flooded * 1e3:.1f} ms (best of {ratio_repeats}), {grid}"),
        dict(name="pad isothermal load error at default grid", value=e_iso * 100, unit="%", target=1.0,
             note=f"vs Richardson (2x, 4x grids), observed order {o_iso:.2f}, h_p = 60 µm"),
        dict(name="pad THD load error at default grid", value=e_thd * 100, unit="%", target=1.0,
             note=f"vs Richardson (2x, 4x grids), observed order {o_thd:.2f}, h_p = 60 µm"),
        *_growth_rows(),
    ]


if __name__ == "__main__":
    for row in run():
        print(f"{row['name']:45s} {row['value']:9.3f} {row['unit']:3s} (target {row['target']}) {row['note']}")
