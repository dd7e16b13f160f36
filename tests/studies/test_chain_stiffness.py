"""The rig chain stiffness study: which stiffness the shaft sees, vs support and pivot stiffness."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from support.analytic_bearing import InverseSquareBearing
from thrustdyn.errors import InputError
from thrustdyn.case import rig_chain_parameters
from thrustdyn.parameter_sets.rig_chain import RIG_CHAIN
from thrustdyn.studies.chain_stiffness import (
    chain_stiffness_sweep,
    resonance_stiffness_N_m,
    with_linear_pivots,
)

CL = 260e-6


def laws():
    # centred face stiffness 6e8 N/m per face (the independent estimate) for both
    return {
        "bearing-1": InverseSquareBearing.from_centred_stiffness(CL, 1.2e9, 1.0e6),
        "bearing-2": InverseSquareBearing.from_centred_stiffness(CL, 1.2e9, 1.2e6),
    }


def test_resonance_stiffness_is_m_omega_squared():
    assert resonance_stiffness_N_m(100.0, 213.0) == pytest.approx(213.0 * (2 * math.pi * 100) ** 2)
    with pytest.raises(Exception):
        resonance_stiffness_N_m(-1.0, 213.0)


def test_stiff_support_and_rigid_loader_recover_the_one_mass_model():
    params = rig_chain_parameters(loader_stiffness_N_m=math.inf)
    study = chain_stiffness_sweep(laws(), shaft_mass_kg=213.0, static_load_N=3e3,
                                  support_stiffness_N_m=[1e8, 1e9, 1e14],
                                  pivot_stiffness_N_m=[math.inf], parameters=params)
    assert study.undamped_frequency_Hz[0, -1] == pytest.approx(
        math.sqrt(study.rigid_stiffness_N_m / 213.0) / (2 * math.pi), rel=1e-4)
    assert study.natural_frequency_Hz[0, -1] == pytest.approx(study.rigid_frequency_Hz, rel=1e-3)
    # and the damping ratio of the shaft mode (overdamped here: ζ ≈ 1.5, from the real roots)
    assert study.rigid_damping_ratio > 1 and study.overdamped[0, -1]
    assert study.damping_ratio[0, -1] == pytest.approx(study.rigid_damping_ratio, rel=1e-3)
    # the support in series with the films lowers the damping the shaft mode sees
    assert np.all(study.damping_ratio[0, :-1] < study.rigid_damping_ratio)
    # a softer support lowers the frequency the shaft sees
    assert np.all(np.diff(study.undamped_frequency_Hz[0]) > 0)
    ds = study.to_dataset()
    assert ds["natural_frequency"].attrs["units"] == "Hz"


def test_linear_pivots_add_in_series_with_every_side():
    """Rigid support and loader, zero load: m·ω² = Σ_sides series(k_film(h), N·k_p), with the
    film h solving h − W(h)/(N·k_p) = s at the zero-load gap s = cl/2 (independent brentq)."""
    k_p, n_pads = 2e8, {"bearing-1": 6, "bearing-2": 8}
    params = rig_chain_parameters(loader_stiffness_N_m=math.inf)
    study = chain_stiffness_sweep(laws(), shaft_mass_kg=213.0, static_load_N=0.0,
                                  support_stiffness_N_m=[1e15], pivot_stiffness_N_m=[k_p],
                                  parameters=params, n_pads=n_pads)
    expected = 0.0
    for name, law in laws().items():
        n = n_pads[name]
        w = lambda h: law.reference_load_N * (law.reference_film_m / h) ** 2  # noqa: E731
        h = brentq(lambda h: h - w(h) / (n * k_p) - CL / 2, CL / 2, CL, xtol=1e-18)
        k_film = 2 * w(h) / h
        expected += 2 * (1 / (1 / k_film + 1 / (n * k_p)))  # two sides per bearing
    assert study.undamped_frequency_Hz[0, 0] == pytest.approx(
        math.sqrt(expected / 213.0) / (2 * math.pi), rel=1e-6)


def test_softer_pivots_lower_the_frequency_on_the_default_rig_chain():
    study = chain_stiffness_sweep(laws(), shaft_mass_kg=213.0, static_load_N=2e3,
                                  support_stiffness_N_m=[RIG_CHAIN["support_stiffness_N_m"]],
                                  pivot_stiffness_N_m=[math.inf, 1e9, 1e8])
    assert np.all(np.diff(study.undamped_frequency_Hz[:, 0]) < 0)
    assert np.all(study.effective_stiffness_N_m > 0)


def test_pivoted_law_keeps_zero_load_at_the_centre():
    law = laws()["bearing-1"]
    pivoted = with_linear_pivots(law, 1e8, n_pads=6)
    f, df = pivoted.force(np.array([CL / 2]))
    assert abs(f[0]) < 1e-6 * law.reference_load_N
    assert -df[0] < -law.force(np.array([CL / 2]))[1][0]


def test_soft_pivots_on_tabulated_curves_stay_inside_the_tables():
    """Rig-like tabulated sides (W = 40 kN·(130 µm/h)², 6 pads): a 1e8 N/m pivot per pad shifts
    the film by δ = W/(6·k_p) ≈ 20 µm near the thick end, so h = s + δ leaves the table unless
    the pivoted law's domain is mapped exactly: at both domain ends one side's film sits on a
    table end, and F, C evaluate everywhere in between (no position outside a table)."""
    from thrustdyn.bearing.curves import BearingCurves, SideTable
    from thrustdyn.bearing.positions import position_grid

    cl = CL
    x = position_grid(cl, 41, 0.03 * cl)
    w = 4e4 * (130e-6 / x) ** 2
    c = 1e6 * (130e-6 / x) ** 3
    ones = np.ones_like(x)
    side = SideTable(position_m=x, film_m=x, load_N=w, damping_N_s_m=c, damping_frozen_N_s_m=c,
                     damping_free_N_s_m=c, h_min_m=0.5 * x, p_max_Pa=1e6 * ones,
                     T_max_K=330 * ones, n_pads=6)
    law = BearingCurves(clearance_m=cl, direct=side, reverse=side, position_m=x)
    soft = with_linear_pivots(law, 1e8)
    lo, hi = soft.x_min_m, soft.x_max_m
    h_lo, h_hi = x[0], x[-1]
    films = [soft.direct.film_m(lo)[0], soft.reverse.film_m(cl - lo)[0],
             soft.direct.film_m(hi)[0], soft.reverse.film_m(cl - hi)[0]]
    assert max(films) <= h_hi and min(films) >= h_lo
    # the domain reaches the tables' ends (to its 2e-6·cl margin for the damping slope)
    assert np.isclose(max(films), h_hi, rtol=1e-4) or np.isclose(min(films), h_lo, rtol=1e-4)
    with pytest.raises(InputError):  # beyond the mapped domain: a named error, not a number
        soft.force(hi + 0.01 * (cl - hi))
    xs = np.linspace(lo, hi, 201)
    f, df = soft.force(xs)
    assert np.all(np.isfinite(f)) and np.all(df < 0) and np.all(soft.damping(xs)[0] > 0)
    study = chain_stiffness_sweep({"bearing-1": law, "bearing-2": law}, shaft_mass_kg=213.0,
                                  support_stiffness_N_m=[1e9], pivot_stiffness_N_m=[1e8],
                                  n_pads={"bearing-1": 6, "bearing-2": 6})
    assert np.all(np.isfinite(study.natural_frequency_Hz))
