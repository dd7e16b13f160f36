"""The rig's force laws declare their kinks (issue 21, item 8): a supplied side starving inside
its table has, at its onset of starvation, a force and damping that are continuous but whose
slopes jump (``BearingCurves.force_kinks``), and the one-mass model declares them at the shaft
positions where a collar reaches them (``OneMassAxialModel.force_kinks``). The Magnus monodromy
then puts its step boundaries on an orbit's crossings of them: its multipliers are those of an
adaptive DOP853 monodromy of the same HB orbit (rtol 1e-12, which resolves the kink by its own
error control), on the default steps, with and without a dead band (jumps with saltation);
without the declaration the steps straddle the kink and are 1e-4 to 1e-3 off, even at the 32
times more steps of a piecewise law. Hand-built power-law tables, no pad solve."""

import dataclasses

import numpy as np
import pytest

from thrustdyn.bearing import BearingCurves, SideTable
from thrustdyn.models.axial import OneMassAxialModel
from thrustdyn.solvers.fourier import FourierBasis
from thrustdyn.solvers.harmonic_balance import HarmonicBalance, solve_hb
from thrustdyn.solvers.stability import (
    _auto_choice, default_magnus_steps, floquet_multipliers_batch, matched_distance,
    monodromy_matrix, piecewise_law_steps,
)
from thrustdyn.solvers.system import force_jumps, force_kinks

CL = 260e-6
MASS = 213.0
ONSET = 40e-6
H = 16


def _table(end_m, dry):
    """W = 1e5 N·(50 µm/s)² flooded below the onset, a steeper starved branch beyond it
    (continuous there); the damping alike."""
    s = np.concatenate([np.geomspace(8e-6, ONSET, 7), np.geomspace(ONSET, end_m, 11)[1:]])
    starved = np.where(s > ONSET, 1.0 / (1.0 + 3.0 * (s - ONSET) / ONSET), 1.0)
    w, c = 1e5 * (50e-6 / s) ** 2 * starved, 1e5 * (50e-6 / s) ** 3 * starved
    return SideTable(position_m=s, film_m=s, load_N=w, damping_N_s_m=c, damping_frozen_N_s_m=c,
                     damping_free_N_s_m=c, h_min_m=0.8 * s, p_max_Pa=1e6 + 0 * s,
                     T_max_K=330.0 + 0 * s, n_pads=6, onset_position_m=ONSET, dry_beyond=dry)


def _law(dead_band):
    end = 120e-6 if dead_band else 250e-6
    return BearingCurves(clearance_m=CL, direct=_table(end, dead_band),
                         reverse=_table(end, dead_band), position_m=np.linspace(8e-6, CL - 8e-6, 9))


class Undeclared(OneMassAxialModel):
    """The same model without its kinks declared."""

    force_kinks = None


def _model(cls, law, load_N):
    return cls(MASS, (law,), static_load_N=load_N, load_mode="shaft", excitation_N=1e4)


@pytest.mark.parametrize("dead_band", [False, True])
def test_the_law_and_the_model_declare_the_onsets_of_starvation(dead_band):
    law = _law(dead_band)
    assert law.force_kinks() == pytest.approx((ONSET, CL - ONSET), rel=1e-12)
    for x in law.force_kinks():
        f_lo, k_lo = (float(v) for v in law.force(x - 1e-13))
        f_hi, k_hi = (float(v) for v in law.force(x + 1e-13))
        assert abs(f_hi - f_lo) <= 1.01e-13 * (abs(k_lo) + abs(k_hi))  # continuous
        assert abs(k_hi - k_lo) > 0.1 * abs(k_lo)  # the slope jumps
    model = _model(OneMassAxialModel, law, 1.5e5)
    kinks = force_kinks(model)
    assert len(kinks) == 2
    np.testing.assert_allclose(
        sorted(float(model.collar_positions(np.array([k.position_m]))[0, 0]) for k in kinks),
        law.force_kinks(), rtol=1e-12)
    assert bool(force_jumps(model)) == dead_band
    direct_flooded = dataclasses.replace(law.direct, onset_position_m=None)
    one_side = dataclasses.replace(law, direct=direct_flooded)
    assert one_side.force_kinks() == pytest.approx((CL - ONSET,), rel=1e-12)


@pytest.mark.parametrize("dead_band, load_N, ratio", [(False, 1.45e5, 0.5), (True, 1.5e5, 0.5)])
def test_split_steps_give_the_adaptive_monodromy_and_unsplit_ones_do_not(dead_band, load_N, ratio):
    law = _law(dead_band)
    model = _model(OneMassAxialModel, law, load_N)
    x_eq = float(model.collar_positions(model.reference_position)[0, 0])
    w = ratio * np.sqrt(float(law.stiffness(x_eq)) / MASS)
    sol = solve_hb(model, w, harmonics=H, n_samples=16 * H)
    x = model.collar_positions(sol.evaluate(np.linspace(0.0, 2 * np.pi / w, 401))[0])
    assert x.min() < ONSET < x.max()  # the orbit crosses the onset
    y = np.append(sol.coefficients_m.ravel(), w)
    hb = HarmonicBalance(model, FourierBasis(H, 16 * H))
    reference = np.linalg.eigvals(monodromy_matrix(hb, sol.coefficients_m.ravel(), w,
                                                   rtol=1e-12, atol=1e-14))
    assert _auto_choice(hb, y[None]) == ("magnus", default_magnus_steps(H))
    assert matched_distance(floquet_multipliers_batch(hb, y[None])[0], reference) < 1e-9
    plain = HarmonicBalance(_model(Undeclared, law, load_N), FourierBasis(H, 16 * H))
    rho = floquet_multipliers_batch(plain, y[None])[0]
    if dead_band:  # the step-doubling check fails: the steps of a piecewise law
        assert _auto_choice(plain, y[None]) == ("magnus", piecewise_law_steps(plain))
    else:  # it fails for every Magnus level: Hill's method, slow to converge at a kink
        assert _auto_choice(plain, y[None])[0] == "hill"
    assert matched_distance(rho, reference) > 1e-5


def test_a_chain_declares_its_films_kinks_where_a_film_reaches_the_onset():
    """AxialChain.force_kinks (film_force_kinks): at each declared shaft position one of the
    chain's films is at the onset of starvation (direct film x_j, or reverse film cl − x_j)."""
    from thrustdyn.case.axial import one_mass_chain

    laws = {"bearing-1": _law(False), "bearing-2": _law(False)}
    chain = one_mass_chain(laws, shaft_mass_kg=MASS, static_load_N=1e5)
    kinks = force_kinks(chain)
    assert len(kinks) == 4 and all(k.dof == 0 for k in kinks)
    for k in kinks:
        x = np.array([[k.position_m]])
        films = np.asarray(chain.films(x))[:, 0]
        assert np.min(np.abs(films - ONSET)) < 1e-12 * CL


def test_the_scaled_step_doubling_error_is_the_relative_one_beyond_the_unit_circle():
    """scaled_step_doubling_error against |ρ(s) − ρ(2s)|/max(1, |ρ(s)|) from the multipliers
    themselves (matched to their nearest), on the dead-band model's orbit with its kinks
    undeclared (a visible error)."""
    from thrustdyn.solvers.stability import (
        floquet_multipliers_magnus, scaled_step_doubling_error,
    )

    law = _law(True)
    model = _model(Undeclared, law, 1.5e5)
    x_eq = float(model.collar_positions(model.reference_position)[0, 0])
    w = 0.5 * np.sqrt(float(law.stiffness(x_eq)) / MASS)
    sol = solve_hb(model, w, harmonics=H, n_samples=16 * H)
    y = np.append(sol.coefficients_m.ravel(), w)[None]
    hb = HarmonicBalance(model, FourierBasis(H, 16 * H))
    s = default_magnus_steps(H)
    a, b = (floquet_multipliers_magnus(hb, y, k * s)[0] for k in (1, 2))
    expected = max(min(abs(x - z) for z in b) / max(1.0, abs(x)) for x in a)
    assert expected > 1e-6  # the kinks inside the steps
    assert scaled_step_doubling_error(hb, y, s) == pytest.approx(expected, rel=1e-9)
