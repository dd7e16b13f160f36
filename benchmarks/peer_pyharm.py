"""The pyHarm side of bench_hb's peer comparison (issue 25, item 1), run by the interpreter
that has pyHarm (the ``bench`` extra, pyharm-os; bench_hb starts it as a subprocess, so the
peer may live in a venv of its own: THRUSTDYN_PEER_PYTHON).

Two systems, each as thrustdyn solves it in bench_hb:

- ``duffing``: the Duffing oscillator of tests/support/hb_systems.py (m = 1, c = 0.05, k = 1,
  γ = 0.1, P = 0.18, forcing P·sin Ωt), H = 7, 64 time samples, Ω from 0.5 to 1.6 rad/s,
  pyHarm's own elements.
- ``one-mass``: the rig's one-mass axial model of bench_hb (a 213 kg shaft between two
  double-sided bearings on the analytic inverse-square law of tests/support/analytic_bearing.py,
  700 N·sin Ωt), H = 7, 64 time samples. pyHarm has no element for a film law, so the
  bearings' force f(u, u') = −Σ_i s_i·[F(x_i) − C(x_i)·s_i·u'], x_i = x_ref,i + s_i·(u − h_i),
  F(x) = W(x) − W(cl − x), C(x) = C(x) + C(cl − x), W(h) = W₀(h₀/h)², C(h) = C₀(h₀/h)³
  (one_mass.OneMassAxialModel.internal_force on that law) is written here as a pyHarm
  user-defined nonlinear element (:class:`InverseSquareBearingPair`, AFT with its exact
  Jacobian, kernels compiled by numba as pyHarm's own elements are), registered as a
  plugin. The DOF is the displacement from the static equilibrium u₀ (given by bench_hb, its
  force balance checked here), pyHarm's equations scaled by lc = 1 µm and wc = the linearised
  natural frequency (pyHarm's ``adim``: lengths and frequencies, forces stay in N), so that
  its arc length weighs amplitude and frequency alike. The law's parameters come from
  bench_hb as JSON (the same numbers thrustdyn uses).

pyHarm has no Floquet stability: its cost per point is that of the continuation alone
(tangent predictor, arc-length corrector, scipy root).

Usage: ``python peer_pyharm.py duffing DS_MAX`` or ``python peer_pyharm.py one-mass DS_MAX
PARAMETERS_JSON`` prints one JSON line: the CPU seconds (time.process_time) of one timed run
after an untimed warm-up (numba compilation), the number of points, and the points
(coefficients in the order 1, cos τ, sin τ, cos 2τ, …, then Ω, in thrustdyn's units: m from
the shaft's reference, rad/s) for bench_hb's residual check.
"""

from __future__ import annotations

import functools
import json
import logging
import sys
import time
import warnings


def duffing_input(ds_max: float) -> dict:
    """pyHarm's input dictionary of the benchmark's Duffing oscillator."""
    one = {"connect": {"sub": [0]}, "dirs": [0]}
    return {
        "system": {"type": "Base", "nh": 7, "nti": 64},
        "substructures": {"sub": {"type": "onlydofs", "nnodes": 1, "ndofs": 1,
                                  "matching": [0]}},
        "connectors": {
            "mass": {"type": "GOElement", "dto": 2, "xo": 1, "k": 1.0, **one},
            "spring": {"type": "LinearSpring", "k": 1.0, **one},
            "damper": {"type": "LinearDamper", "k": 0.05, **one},
            "cubic": {"type": "CubicSpring", "k": 0.1, **one},
            "force": {"type": "SinusForcing", "amp": 0.18, **one},
        },
        "analysis": {"frf": {"study": "frf", "puls_inf": 0.5, "puls_sup": 1.6,
                             "ds_max": ds_max, "ds_min": 1e-6, "ds0": min(0.05, ds_max),
                             "verbose": False}},
        "export": {"status": False},
        "plugin": [],
    }


ONE_MASS_KEYS = ("mass_kg", "clearance_m", "reference_film_m", "reference_load_N",
                 "reference_damping_N_s_m", "orientations", "reference_collars_m",
                 "housing_offsets_m", "equilibrium_m", "excitation_N", "band_rad_s",
                 "natural_frequency_rad_s")
"""The parameters bench_hb passes for ``one-mass`` (its model's numbers, SI units)."""


@functools.lru_cache(maxsize=None)
def _bearing_pair_kernels():
    """The numba kernels of the bearing pair's AFT residual and Jacobian (compiled once)."""
    import numpy as np
    from numba import njit

    @njit(cache=False)
    def force(u, v, p):
        """f(u, u') [N] and ∂f/∂u, ∂f/∂u' at time samples; p = (cl, h0, W0, C0, s1, s2,
        xr1, xr2, h1, h2)."""
        cl, h0, W0, C0 = p[0], p[1], p[2], p[3]
        f = np.zeros_like(u)
        k = np.zeros_like(u)
        c = np.zeros_like(u)
        for i in range(2):
            s, xr, hh = p[4 + i], p[6 + i], p[8 + i]
            x = xr + s * (u - hh)
            r = cl - x
            wd, wr = W0 * (h0 / x) ** 2, W0 * (h0 / r) ** 2
            cd, cr = C0 * (h0 / x) ** 3, C0 * (h0 / r) ** 3
            F = wd - wr
            dF = -2.0 * wd / x - 2.0 * wr / r  # dF/dx
            C = cd + cr
            dC = -3.0 * cd / x + 3.0 * cr / r  # dC/dx
            f += -s * F + C * v  # s² = 1
            k += -dF + s * dC * v
            c += C
        return f, k, c

    @njit(cache=False)
    def residual(x, om, sel, nabla, DFT, DTF, lc, wc, u0, p):
        d = sel @ x
        u = u0 + lc * (d @ DFT)
        v = lc * wc * om * ((nabla @ d) @ DFT)
        f, _, _ = force(u, v, p)
        return sel.T @ (f @ DTF)

    @njit(cache=False)
    def jacobian(x, om, sel, nabla, DFT, DTF, lc, wc, u0, p):
        d = sel @ x
        dv = (nabla @ d) @ DFT
        u = u0 + lc * (d @ DFT)
        v = lc * wc * om * dv
        _, k, c = force(u, v, p)
        G = lc * (DFT * k) @ DTF + lc * wc * om * ((nabla.T @ DFT) * c) @ DTF
        dJdx = sel.T @ G.T @ sel
        dJdom = sel.T @ ((lc * wc * c * dv) @ DTF)
        return dJdx, dJdom

    return residual, jacobian


def bearing_pair_element(parameters: dict):
    """The pyHarm element class of the bearing pair with these parameters (a plugin)."""
    import numpy as np
    from pyHarm.Elements.NodeToNodeElements.NodeToNodeElement import NodeToNodeElement

    residual, jacobian = _bearing_pair_kernels()
    law = np.array([parameters["clearance_m"], parameters["reference_film_m"],
                    parameters["reference_load_N"], parameters["reference_damping_N_s_m"],
                    *parameters["orientations"], *parameters["reference_collars_m"],
                    *parameters["housing_offsets_m"]], dtype=float)
    u0 = float(parameters["equilibrium_m"])

    class InverseSquareBearingPair(NodeToNodeElement):
        """The one-mass model's two double-sided 1/h² bearings (module docstring) between
        the shaft DOF and ground: residual f(u₀ + lc·x̃, lc·wc·ω̃·x̃') in N by AFT."""

        factory_keyword: str = "InverseSquareBearingPair"

        def __post_init__(self):
            self.lc, self.wc = 1.0, 1.0

        def __flag_update__(self):
            self.flag_nonlinear = True
            self.flag_AFT = True

        def adim(self, lc, wc):
            self.lc, self.wc = float(lc), float(wc)
            self.flag_adim = True

        def _selection(self):
            return np.ascontiguousarray(self.Pdir[0] @ (self.Pslave - self.Pmaster))

        def evalResidual(self, xg, om):
            x = np.ascontiguousarray(xg[self.indices], dtype=float)
            self.R = residual(x, float(om), self._selection(), np.ascontiguousarray(
                self.nabla, dtype=float), self.D["ft"], self.D["tf"], self.lc, self.wc, u0, law)
            return self.R

        def evalJacobian(self, xg, om):
            x = np.ascontiguousarray(xg[self.indices], dtype=float)
            self.J, self.dJdom = jacobian(
                x, float(om), self._selection(), np.ascontiguousarray(self.nabla, dtype=float),
                self.D["ft"], self.D["tf"], self.lc, self.wc, u0, law)
            return self.J, self.dJdom

    return InverseSquareBearingPair


def one_mass_input(ds_max: float, parameters: dict, element) -> dict:
    """pyHarm's input dictionary of bench_hb's one-mass model (module docstring)."""
    one = {"connect": {"sub": [0]}, "dirs": [0]}
    lc, wc = 1e-6, float(parameters["natural_frequency_rad_s"])
    lo, hi = parameters["band_rad_s"]  # in rad/s: pyHarm's adim divides them by wc
    return {
        "system": {"type": "Base", "nh": 7, "nti": 64,
                   "adim": {"status": True, "lc": lc, "wc": wc}},
        "substructures": {"sub": {"type": "onlydofs", "nnodes": 1, "ndofs": 1,
                                  "matching": [0]}},
        "connectors": {
            "mass": {"type": "GOElement", "dto": 2, "xo": 1, "k": parameters["mass_kg"], **one},
            "bearings": {"type": element.factory_keyword, **one},
            "force": {"type": "SinusForcing", "amp": parameters["excitation_N"], **one},
        },
        "analysis": {"frf": {"study": "frf", "puls_inf": lo, "puls_sup": hi,
                             "ds_max": ds_max, "ds_min": 1e-6, "ds0": min(0.05, ds_max),
                             "verbose": False}},
        "export": {"status": False},
        "plugin": [element],
    }


def _check_equilibrium(parameters: dict) -> None:
    """The given u₀ balances the bearings at rest (|f(u₀)| ≤ 1e-6 of the reference load)."""
    import numpy as np

    element_law = np.array([parameters["clearance_m"], parameters["reference_film_m"],
                            parameters["reference_load_N"],
                            parameters["reference_damping_N_s_m"], *parameters["orientations"],
                            *parameters["reference_collars_m"],
                            *parameters["housing_offsets_m"]], dtype=float)
    residual, _ = _bearing_pair_kernels()
    nabla = np.zeros((1, 1))
    one = np.ones((1, 1))
    r = residual(np.zeros(1), 1.0, one, nabla, one, one, 1.0, 1.0,
                 float(parameters["equilibrium_m"]), element_law)
    if abs(r[0]) > 1e-6 * parameters["reference_load_N"]:
        raise SystemExit(f"u0 is not the static equilibrium: f(u0) = {r[0]:.3e} N")


def main() -> None:
    warnings.simplefilter("ignore")
    logging.disable(logging.CRITICAL)
    import pyHarm

    which, ds_max = sys.argv[1], float(sys.argv[2])
    if which == "duffing":
        def make():
            return duffing_input(ds_max)

        def to_si(x):
            return x
    elif which == "one-mass":
        parameters = json.loads(sys.argv[3])
        missing = set(ONE_MASS_KEYS) - set(parameters)
        if missing:
            raise SystemExit(f"one-mass parameters missing: {sorted(missing)}")
        _check_equilibrium(parameters)
        element = bearing_pair_element(parameters)
        lc, wc = 1e-6, float(parameters["natural_frequency_rad_s"])

        def make():
            return one_mass_input(ds_max, parameters, element)

        def to_si(x):
            q = [lc * v for v in x[:-1]]
            q[0] += float(parameters["equilibrium_m"])
            return q + [wc * x[-1]]
    else:
        raise SystemExit(f"unknown system {which!r}")
    pyHarm.Maestro(make()).operate()  # warm-up: numba compiles
    t0 = time.process_time()
    maestro = pyHarm.Maestro(make())
    maestro.operate()
    cpu = time.process_time() - t0
    points = [to_si([float(v) for v in s.x]) for s in maestro.nls["frf"].SolList
              if s.flag_accepted]
    print(json.dumps({"cpu_s": cpu, "n_points": len(points), "points": points,
                      "version": getattr(pyHarm, "__version__", "?")}))


if __name__ == "__main__":
    main()
