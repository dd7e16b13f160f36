"""The energy equation's solve (pad/energy.py) against a second method: the same discrete
equations solved by the general band LU and the face-by-face TVD correction to round-off, and
the adiabatic heat balance."""

import numpy as np
import pytest

import thrustdyn.pad.energy as energy
from thrustdyn.case import build_lubricant, build_pad_geometry
from thrustdyn.pad import pad_grid, PadSolverOptions, solve_pad_film
from thrustdyn.pad.banded import BandedLU
from thrustdyn.pad.reynolds import conductances, flow_factors
from thrustdyn.units import celsius_to_kelvin, rpm_to_rad_s

GEO = build_pad_geometry("decamillo-1")
OIL = build_lubricant("ISO VG32")
RUN = dict(speed_rad_s=rpm_to_rad_s(14000.0), inlet_temperature_K=celsius_to_kelvin(55.0))


def _inputs(sol, warm_start_K):
    grid = pad_grid(GEO, PadSolverOptions())
    g_r, g_t = flow_factors(grid, sol.film_m, sol.viscosity_Pa_s)
    return grid, dict(conductance=conductances(grid, g_r, g_t), pressure_Pa=sol.pressure_Pa,
                      film_m=sol.film_m, viscosity_Pa_s=sol.viscosity_Pa_s, g_r=g_r, g_theta=g_t,
                      speed_rad_s=RUN["speed_rad_s"], cavitated=sol.cavitated,
                      inlet_temperature_K=RUN["inlet_temperature_K"], rho_cp_J_m3K=1.8e6,
                      initial_temperature_K=warm_start_K)


class _FaceByFace:
    """The TVD correction in its face-by-face reference form (energy._tvd_correction)."""

    def __init__(self, f_r, f_t):
        self.f_r, self.f_t = f_r, f_t

    def __call__(self, temperature):
        return energy._tvd_correction(self.f_r, self.f_t, temperature)


def _second_method(monkeypatch, grid, inputs):
    # every operator by the general band LU of the shorter numbering, the correction face by
    # face, iterated to round-off: the discrete solution by other code paths
    def band_lu(diag, neg_r, pos_r, neg_t, pos_t):
        return BandedLU(diag, -neg_r, -pos_r, -neg_t, -pos_t)

    with monkeypatch.context() as m:
        m.setattr(energy, "_upwind_factor", band_lu)
        m.setattr(energy, "_TVDCorrection", _FaceByFace)
        return energy.solve_energy(grid, **dict(inputs, tolerance_K=1e-12, max_iterations=5000))


@pytest.mark.parametrize("tolerance_K, offset_K", [(1e-8, 1e-6), (1e-4, 1e-2), (1e-2, 1.0)])
def test_energy_solve_meets_its_tolerance_against_a_second_method(monkeypatch, tolerance_K,
                                                                  offset_K):
    # warm-started near the answer as inside the THD coupling (offset as its last change)
    sol = solve_pad_film(GEO, OIL, film_m=60e-6, **RUN)
    rng = np.random.default_rng(2)
    warm = sol.temperature_K + offset_K * rng.standard_normal(sol.temperature_K.shape)
    grid, inputs = _inputs(sol, warm)
    exact = _second_method(monkeypatch, grid, inputs)
    fast = energy.solve_energy(grid, **dict(inputs, tolerance_K=tolerance_K),
                               factor_cache=energy.UpwindFactorCache())
    # the stopping test bounds the last sweep's change, the error is a few times that
    assert np.max(np.abs(fast.temperature_K - exact.temperature_K)) <= 10.0 * tolerance_K
    assert fast.power_loss_W == exact.power_loss_W  # the same dissipation, computed once
    # adiabatic: enthalpy carried out minus in equals the dissipated power
    assert fast.heat_carried_W == pytest.approx(fast.power_loss_W, rel=1e-9)
    assert exact.heat_carried_W == pytest.approx(exact.power_loss_W, rel=1e-9)


def test_pressure_gradient_is_numpy_gradient_of_second_order():
    sol = solve_pad_film(GEO, OIL, film_m=60e-6, **RUN)
    grid = pad_grid(GEO, PadSolverOptions())
    dpdr, dpdt = energy.pressure_gradient(grid, sol.pressure_Pa)
    ref_r, ref_t = np.gradient(sol.pressure_Pa, grid.dr_m, grid.dtheta_rad, edge_order=2)
    np.testing.assert_array_equal(dpdr, ref_r)
    np.testing.assert_array_equal(dpdt, ref_t / grid.r2d)
