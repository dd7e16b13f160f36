"""Benchmark of the oil-flow study's bearing curves: the systems of its 5 flows (both bearings,
cl 260 µm, 14000 rpm, 55 °C, 0 kN, 41 positions) after the flooded curves of the same operating
point are cached (as in ``thrustdyn run``, whose load study computes them first).

A supplied side's flooded films come from the cached flooded run (with each film's flooded
demand), so each flow solves only its onset of starvation and its starved branches. Reports CPU
seconds (this process and its children) and wall seconds; run on an idle machine for the wall
figure (the study's systems solve serially). Usage: ``python benchmarks/bench_flow_study.py``.
"""

from __future__ import annotations

import resource
import tempfile
import time


def _cpu_s() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def main() -> None:
    from thrustdyn.case import load_case
    from thrustdyn.parameter_sets.table4 import FLOW_SWEEP
    from thrustdyn.studies.waterfall import natural_frequencies_Hz
    from thrustdyn.studies.waterfall_case import case_value_system, sweep_case

    case = sweep_case(load_case("decamillo-rig"), FLOW_SWEEP)
    with tempfile.TemporaryDirectory() as cache_dir:
        # warm-up: a flow above every film's demand, whose rows are the flooded run's
        case_value_system(1e6, case=case, parameter="flow_l_min", n_positions=41,
                          cache_dir=cache_dir)
        cpu0, wall0 = _cpu_s(), time.perf_counter()
        for flow in FLOW_SWEEP.values:
            system = case_value_system(flow, case=case, parameter="flow_l_min", n_positions=41,
                                       cache_dir=cache_dir)
            print(f"{flow:7.0f} l/min  {natural_frequencies_Hz(system)[0]:.4f} Hz")
        print(f"5 flows: CPU {_cpu_s() - cpu0:.2f} s, wall {time.perf_counter() - wall0:.2f} s")


if __name__ == "__main__":
    main()
