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


def _timed(fn) -> float:
    t0 = time.process_time()
    fn()
    return time.process_time() - t0


class _CubicEndChain:
    """n unit masses, unit springs between neighbours and to ground at both ends, dampers
    0.02·K, a cubic spring on the last mass (its only nonlinear DOF, declared)."""

    def __init__(self, n):
        self.n_dof = n
        self.mass_matrix = np.eye(n)
        self.static_force = np.zeros(n)
        self.excitation = np.zeros(n)
        self.excitation[0] = 0.05
        K = np.zeros((n, n))
        K[0, 0] += 1.0
        for i in range(n - 1):
            K[np.ix_([i, i + 1], [i, i + 1])] += np.array([[1.0, -1.0], [-1.0, 1.0]])
        K[n - 1, n - 1] += 1.0
        self.K, self.C = K, 0.02 * K
        self.nonlinear_dofs = np.array([n - 1])

    def internal_force(self, x, v):
        f = self.K @ x + self.C @ v
        f[-1] += 0.5 * x[-1] ** 3
        kx = np.repeat(self.K[:, :, None], x.shape[1], axis=2)
        kx[-1, -1] += 1.5 * x[-1] ** 2
        return f, kx, np.repeat(self.C[:, :, None], x.shape[1], axis=2)

    def gaps(self, x):
        return np.zeros((0, x.shape[1]))


def _public_chain(n: int):
    """The public AxialChain with n DOFs: a shaft of n − 1 equal masses (213 kg in all, 5e9 N/m
    springs between them, 1e3 N·s/m), its first mass on an analytic inverse-square film
    (the rig's centred face stiffness 1.2e9 N/m) to a 50 kg housing on a 1e9 N/m support; one
    DOF: the shaft on the film to ground. 2 kN thrust and 700 N excitation on the shaft's
    first mass. The chain declares its nonlinear DOFs (the film's two nodes)."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from support.analytic_bearing import InverseSquareBearing

    from thrustdyn.models.axial.chain import AxialChain
    from thrustdyn.models.axial.chain_elements import GROUND, FilmLink, Mass, SpringLink

    cl = 260e-6
    law = InverseSquareBearing.from_centred_stiffness(cl, 1.2e9, 6e4)
    if n == 1:
        masses, links = [Mass("s0", 213.0)], [FilmLink("film", GROUND, "s0", law, cl / 2)]
    else:
        masses = [Mass(f"s{i}", 213.0 / (n - 1)) for i in range(n - 1)] + [Mass("housing", 50.0)]
        links = [SpringLink(f"k{i}", f"s{i}", f"s{i + 1}", 5e9, 1e3) for i in range(n - 2)]
        links += [SpringLink("support", "housing", GROUND, 1e9, 1e4),
                  FilmLink("film", "housing", "s0", law, cl / 2)]
    return AxialChain(masses, links, thrust_N={"s0": 2e3}, excitation_N={"s0": 700.0})


def _public_chain_rows() -> list[dict]:
    """Stability cost per point against DOFs on the public AxialChain (1-40 DOF, H = 5, at
    120 Hz): each method's CPU per point (best of 3 batches of 4 points) and its multipliers
    against Hill's and against each other at every size; the growth exponent of the method
    the automatic choice takes (what a user gets)."""
    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, solve_hb
    from thrustdyn.solvers.stability import (
        STABILITY_ACCURACY, floquet_multipliers_batch, matched_distance, stability_method_for)

    dofs, auto_cost, notes, at40 = [], [], [], {}
    cheapest_hits = []
    for n in (1, 2, 5, 10, 20, 40):
        system = _public_chain(n)
        w = 2 * math.pi * 120.0
        sol = solve_hb(system, w, harmonics=5)
        hb = HarmonicBalance(system, FourierBasis(5, sol.n_samples))
        pts = np.repeat(np.r_[sol.q, w][None], 4, axis=0)
        methods = ("hill", "magnus", "condensed") if n > 1 else ("hill", "magnus")
        cost, rho = {}, {}
        for method in methods:
            rho[method] = floquet_multipliers_batch(hb, pts[:1], method)[0]  # set-up, not timed
            repeats = 1 if method == "hill" and n >= 20 else 3
            cost[method] = min(_timed(lambda: floquet_multipliers_batch(hb, pts, method))
                               for _ in range(repeats)) / len(pts)
        chosen = stability_method_for(hb, "auto", pts)
        dofs.append(n)
        auto_cost.append(cost[chosen])
        diff = {f"{a}-{b}": matched_distance(rho[a], rho[b])
                for a, b in (("magnus", "hill"), ("condensed", "hill"), ("condensed", "magnus"))
                if a in rho and b in rho}
        accurate = [m for m in methods
                    if m == "hill" or diff.get(f"{m}-hill", np.inf) <= STABILITY_ACCURACY]
        cheapest = min(accurate, key=cost.get)
        # a hit: the method taken is the measured cheapest accurate one, or within 25 % of it
        # (the cost model's spread; CPU on a shared machine)
        cheapest_hits.append((n, chosen, cheapest, cost[chosen] <= 1.25 * cost[cheapest]))
        if n == 40:
            at40 = {"diff": diff, "chosen": chosen}
        notes.append(f"{n} DOF: auto {chosen}; " + ", ".join(
            f"{m} {1e3 * c:.2f} ms" for m, c in cost.items()) + "; max Δρ " + ", ".join(
            f"{k} {v:.1e}" for k, v in diff.items()))
    exponent = math.log(auto_cost[-1] / auto_cost[0]) / math.log(dofs[-1] / dofs[0])
    steepest = max(math.log(auto_cost[k + 1] / auto_cost[k]) / math.log(dofs[k + 1] / dofs[k])
                   for k in range(len(dofs) - 1))
    rows = [{"name": "stability per point vs DOFs, public AxialChain (the automatic method): "
                     "growth exponent 1-40 DOF",
             "value": float(exponent), "unit": "1", "target": "<= 1", "target_id": "25.2-chain",
             "note": f"steepest between neighbouring sizes {steepest:.2f}; " + " / ".join(notes)},
            {"name": "Magnus vs Hill multipliers at 40 DOF, public AxialChain",
             "value": float(at40["diff"]["magnus-hill"]), "unit": "1", "target": "(reported)",
             "note": f"automatic choice at 40 DOF: {at40['chosen']}; condensed vs Hill "
                     f"{at40['diff']['condensed-hill']:.1e}, condensed vs Magnus "
                     f"{at40['diff']['condensed-magnus']:.1e}"},
            {"name": "at 40 DOF on the public AxialChain Magnus is within 1e-6 of Hill, or the "
                     "automatic choice does not take it (1 = yes)",
             "value": float(at40["chosen"] != "magnus" or at40["diff"]["magnus-hill"] <= 1e-6),
             "unit": "1", "target": ">= 1", "target_id": "25.2-magnus",
             "note": f"automatic choice {at40['chosen']}; Magnus vs Hill "
                     f"{at40['diff']['magnus-hill']:.1e}"},
            {"name": "public AxialChain: sizes at which the automatic choice took the measured "
                     "cheapest method within the stated accuracy (or one within 25 % of its "
                     "CPU), fraction",
             "value": float(np.mean([hit for *_, hit in cheapest_hits])), "unit": "1",
             "target": ">= 1", "target_id": "25.2-choice",
             "note": f"accuracy {STABILITY_ACCURACY:g} on the multipliers (vs Hill); "
                     + ", ".join(f"{n} DOF: took {c}, cheapest {b}" for n, c, b, _ in
                                 cheapest_hits)}]
    return rows


def run() -> list[dict]:
    from thrustdyn.models.coupled import AxialProbe, coupled_campbell, excitation_vector
    from thrustdyn.models.coupled.reduced import nonlinear_response, reduce

    rows = []
    load = _rig(260.0, ("decamillo-1", "decamillo-2"))
    load.equilibrium
    probe = AxialProbe(1, 0.12, 0.0)
    t0 = time.process_time()
    coupled_campbell(load, 6000, 15000, 31, probe=probe, max_frequency_Hz=600.0)
    t_full = time.process_time() - t0
    t0 = time.process_time()
    coupled_campbell(load, 6000, 15000, 31, probe=probe, max_frequency_Hz=600.0,
                     reduction_cutoff_Hz=3000.0)
    t_red = time.process_time() - t0
    rows.append({"name": "coupled Campbell, 31 speeds, rig load case, modes to 600 Hz (reduced, 3 kHz)",
                 "value": t_red, "unit": "s CPU", "target": "<= 2",
                 "note": f"full {load.n_dof}-DOF model: {t_full:.2f} s"})

    clr = _rig(600.0, ("decamillo-2",))
    node = clr.collars[0].node
    e = excitation_vector(clr, "axial", node, 700.0) + excitation_vector(clr, "lateral_x", 8, 2000.0)
    red = reduce(clr, cutoff_Hz=1000.0, excitation_N=e)
    t0 = time.process_time()
    r = nonlinear_response(red, (60.0, 270.0), AxialProbe(0, 0.12, 0.0), harmonics=5)
    t_nl = time.process_time() - t0
    rows.append({"name": f"nonlinear coupled FRF with stability ({r.response.stability_method})",
                 "value": t_nl, "unit": "s CPU", "target": "<= 30 (>= 100 points)",
                 "note": f"{r.response.n_points} points, {red.n_dof} DOF, H = 5"})

    # cost of stability per point vs DOFs: the Floquet multipliers of the same HB points by
    # each method (condensed, Magnus, Hill), on reduced coupled systems with more and more
    # modes (3 to 40 DOF: the collar's w, θx, θy are the nonlinear DOFs) at a 5 kN static
    # load, and on a mass chain with one cubic spring (1 to 40 DOF)
    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, solve_hb
    from thrustdyn.solvers.stability import (
        _auto_choice, default_magnus_steps, floquet_multipliers_batch)

    taken: dict[str, list[str]] = {}
    loaded = clr.with_changes(thrust_N={node: -5000.0})
    systems = {"coupled": [reduce(loaded, n_modes=k, excitation_N=e) for k in (0, 4, 8, 18, 37)],
               "chain": [_CubicEndChain(n) for n in (1, 2, 5, 10, 20, 40)]}
    for family, subs in systems.items():
        for method in ("auto", "condensed", "magnus", "hill"):
            dofs, runs = [], []
            for sub in subs:
                if method == "condensed" and sub.n_dof == 1:
                    continue  # nothing to condense: Hill's method is the 1-DOF choice
                if method == "hill" and sub.n_dof > 25:
                    continue  # minutes per point
                w = 2 * math.pi * (95.0 if family == "coupled" else 0.1)
                sol = solve_hb(sub, w, harmonics=5)
                hb = HarmonicBalance(sub, FourierBasis(5, sol.n_samples))
                pts = np.repeat(np.r_[sol.q, w][None], 8, axis=0)
                floquet_multipliers_batch(hb, pts[:1], method)  # one-off set-up (A0, caches, choice)
                if method == "auto":
                    how, steps = _auto_choice(hb, pts)
                    if steps and steps != default_magnus_steps(5):
                        how += f" ({steps // default_magnus_steps(5)}x steps)"
                    taken.setdefault(family, []).append(f"{sub.n_dof}: {how}")
                dofs.append(sub.n_dof)
                runs.append((hb, pts))
            # the sizes interleaved within each of 5 rounds (a shared machine's speed drifts
            # between minutes), best CPU per size
            best = [np.inf] * len(runs)
            for _ in range(5 if method in ("auto", "condensed") else 3):
                for k, (hb, pts) in enumerate(runs):
                    best[k] = min(best[k], _timed(
                        lambda: floquet_multipliers_batch(hb, pts, method)))
            per = [b / len(pts) for b, (_, pts) in zip(best, runs)]
            i0 = 0 if method == "auto" else (
                next(i for i, n in enumerate(dofs) if n >= 10) if max(dofs) >= 10 else 0)
            exponent = math.log(per[-1] / per[i0]) / math.log(dofs[-1] / dofs[i0])
            steepest = max(math.log(per[k + 1] / per[k]) / math.log(dofs[k + 1] / dofs[k])
                           for k in range(i0, len(dofs) - 1))
            target = "<= 1" if method in ("auto", "condensed") else "(reported)"
            load = "5 kN static load, bearing #2 at 600 µm" if family == "coupled" else ""
            rows.append({"name": f"stability per point vs DOFs, {family} ({method}): growth "
                                 f"exponent {dofs[i0]}-{dofs[-1]} DOF",
                         "value": float(exponent), "unit": "1", "target": target,
                         **({"target_id": "25.2-coupled"}
                            if family == "coupled" and method == "auto" else {}),
                         "note": (load + "; " if load else "")
                         + (f"methods taken: {', '.join(taken[family])}; "
                            if method == "auto" else "")
                         + f"steepest between neighbouring sizes {steepest:.2f}; "
                         + ", ".join(f"{n}: {1e3 * p:.2f} ms" for n, p in zip(dofs, per))})
    rows += _coupled_choice_rows(systems["coupled"])
    rows += _public_chain_rows()
    return rows


def _coupled_choice_rows(subs) -> list[dict]:
    """The automatic choice on the reduced coupled rotor (3-40 DOF, H = 5, 95 Hz, 5 kN): at
    every size each candidate (method, steps per period) of the choice is timed (CPU per
    point, best of 2 batches of 8 points) and its multipliers compared with converged ones
    (the condensed monodromy at 8× the default steps; Magnus's at 4× beside it as a second
    method); a hit when the method taken is the measured cheapest within STABILITY_ACCURACY
    of the converged multipliers, or within 25 % of its CPU (the cost model's spread; CPU on a
    shared machine)."""
    from thrustdyn.solvers.harmonic_balance import FourierBasis, HarmonicBalance, solve_hb
    from thrustdyn.solvers.stability import (
        STABILITY_ACCURACY, _auto_choice, _candidates, _condensed_for, default_magnus_steps,
        floquet_multipliers_condensed, floquet_multipliers_magnus, matched_distance)

    hits, notes = [], []
    for sub in subs:
        w = 2 * math.pi * 95.0
        sol = solve_hb(sub, w, harmonics=5)
        hb = HarmonicBalance(sub, FourierBasis(5, sol.n_samples))
        pts = np.repeat(np.r_[sol.q, w][None], 8, axis=0)
        s0 = default_magnus_steps(5)
        reference = floquet_multipliers_condensed(hb, pts[:1], 8 * s0, _condensed_for(hb))[0]
        second = matched_distance(floquet_multipliers_magnus(hb, pts[:1], 4 * s0)[0], reference)
        cost, error = {}, {}
        for method, steps in _candidates(hb, len(pts)):
            def multipliers(y, method=method, steps=steps):
                if method == "condensed":
                    return floquet_multipliers_condensed(hb, y, steps, _condensed_for(hb))
                return floquet_multipliers_magnus(hb, y, steps)
            error[method, steps] = matched_distance(multipliers(pts[:1])[0], reference)
            cost[method, steps] = min(_timed(lambda: multipliers(pts)) for _ in range(2)) / len(pts)
        chosen = _auto_choice(hb, pts)
        accurate = [k for k in cost if error[k] <= STABILITY_ACCURACY]
        cheapest = min(accurate, key=cost.get) if accurate else min(error, key=error.get)
        hits.append(chosen in cost and cost[chosen] <= 1.25 * cost[cheapest])
        label = lambda k: f"{k[0]} {k[1] // s0}x"  # noqa: E731
        notes.append(f"{sub.n_dof} DOF: took {label(chosen)} ({1e3 * cost[chosen]:.2f} ms, "
                     f"{error[chosen]:.1e}), cheapest accurate {label(cheapest)} "
                     f"({1e3 * cost[cheapest]:.2f} ms); Magnus 4x vs the reference {second:.1e}")
    return [{"name": "coupled rotor: sizes at which the automatic choice took the measured "
                     "cheapest method within the stated accuracy (or one within 25 % of its "
                     "CPU), fraction",
             "value": float(np.mean(hits)), "unit": "1", "target": ">= 1",
             "target_id": "25.2-coupled-choice",
             "note": f"accuracy {STABILITY_ACCURACY:g} on the multipliers against the "
                     "condensed monodromy at 8x steps; " + " / ".join(notes)}]


if __name__ == "__main__":
    for row in run():
        print(row)
