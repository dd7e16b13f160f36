"""Pad pivots in series with the films: Hertz contact, linear pivot, folding into side curves."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.power_law_bearing import PowerLawBearing, PowerSide
from thrustdyn.bearing.pivot import (
    HertzPivot,
    LinearPivot,
    PivotedForceLaw,
    PivotedSide,
    RigidPivot,
    make_pivot,
    series_stiffness,
)
from thrustdyn.errors import InputError


def test_series_stiffness_of_two_springs():
    assert series_stiffness(3e8, 5e8) == pytest.approx(3e8 * 5e8 / 8e8, rel=1e-15)
    assert series_stiffness(3e8, math.inf) == pytest.approx(3e8)
    assert series_stiffness(0.0, 5e8) == 0.0


def test_hertz_deflection_inverts_the_hertz_load_law():
    # Johnson (4.23): W = (4/3)·E*·√R·δ^(3/2); E* for steel on steel (210 GPa, ν = 0.3)
    pivot = HertzPivot(radius_mm=25.0)
    e_star = 1.0 / (2 * (1 - 0.3**2) / 210e9)
    assert pivot.contact_modulus_Pa == pytest.approx(e_star, rel=1e-14)
    delta = np.array([1e-6, 5e-6, 2e-5])
    load = 4.0 / 3.0 * e_star * math.sqrt(25e-3) * delta**1.5
    np.testing.assert_allclose(pivot.deflection_m(load), delta, rtol=1e-12)
    # tangent stiffness k = dW/dδ = 2·E*·√(R·δ)
    np.testing.assert_allclose(pivot.stiffness_N_m(load), 2 * e_star * np.sqrt(25e-3 * delta),
                               rtol=1e-12)


def test_hertz_stiffness_grows_as_load_to_the_one_third():
    pivot = HertzPivot(radius_mm=10.0, seat_modulus_GPa=110.0, seat_poisson=0.34)
    w = np.geomspace(10.0, 1e5, 9)
    k = pivot.stiffness_N_m(w)
    np.testing.assert_allclose(k / w ** (1 / 3), k[0] / w[0] ** (1 / 3), rtol=1e-13)
    # and it is the derivative of the deflection: dδ/dW = 1/k (central difference)
    dw = 1e-4 * w
    fd = (pivot.deflection_m(w + dw) - pivot.deflection_m(w - dw)) / (2 * dw)
    np.testing.assert_allclose(fd, 1.0 / k, rtol=1e-7)


def test_pivoted_side_stiffness_is_the_series_stiffness():
    side = PowerSide(A=6.6e-4 / 6, B=1e-7)  # one side, 6 pads
    n_pads, kp = 6, 2e8
    pivoted = PivotedSide(side.force, side.damping, n_pads, LinearPivot(pad_stiffness_N_m=kp))
    s = np.array([60e-6, 130e-6, 200e-6])
    h, dh_ds = pivoted.film_m(s)
    w, dw_ds = pivoted.force(s)
    w_rigid, dw_dh = side.force(h)
    np.testing.assert_allclose(h - w_rigid / (n_pads * kp), s, rtol=1e-12)  # h = s + δ(W/N)
    np.testing.assert_allclose(w, w_rigid, rtol=1e-14)
    np.testing.assert_allclose(-dw_ds, series_stiffness(-dw_dh, n_pads * kp), rtol=1e-12)
    # central difference of W(s) agrees with the series stiffness
    ds = 1e-10
    fd = (pivoted.force(s + ds)[0] - pivoted.force(s - ds)[0]) / (2 * ds)
    np.testing.assert_allclose(fd, dw_ds, rtol=1e-5)


def test_very_stiff_pivot_recovers_the_rigid_pad_curves():
    law = PowerLawBearing(260e-6, a=0.0)
    x = np.linspace(40e-6, 220e-6, 7)
    # the relative force error is ~2δ/h (W ∝ 1/h²): δ ≈ 2e-11 m for this Hertz pivot (< 1e-6),
    # and W/(N·k_p) ≈ 7e-12 m for the linear one
    hertz = HertzPivot(radius_mm=1e9, pivot_modulus_GPa=1e9, seat_modulus_GPa=1e9)
    for pivot, rtol in ((hertz, 2e-6), (LinearPivot(pad_stiffness_N_m=1e16), 2e-6)):
        sides = [PivotedSide(s.force, s.damping, 6, pivot) for s in (law.direct, law.reverse)]
        pivoted = PivotedForceLaw(*sides, clearance_m=law.clearance_m)
        np.testing.assert_allclose(pivoted.force(x)[0], law.force(x)[0], rtol=rtol, atol=1e-6)
        # stiffness: relative error k_f/(N·k_p) ≈ 2e-6 at the stiffest point (x = 40 µm)
        np.testing.assert_allclose(pivoted.force(x)[1], law.force(x)[1], rtol=5 * rtol)
        np.testing.assert_allclose(pivoted.damping(x)[0], law.damping(x)[0], rtol=5 * rtol)
    rigid = PivotedForceLaw(
        *[PivotedSide(s.force, s.damping, 6, RigidPivot()) for s in (law.direct, law.reverse)],
        clearance_m=law.clearance_m,
    )
    np.testing.assert_array_equal(rigid.force(x)[0], law.force(x)[0])


def test_a_compliant_pivot_softens_the_bearing():
    law = PowerLawBearing(260e-6)
    sides = [PivotedSide(s.force, s.damping, 6, HertzPivot(radius_mm=20.0))
             for s in (law.direct, law.reverse)]
    pivoted = PivotedForceLaw(*sides, clearance_m=law.clearance_m)
    x = np.array([100e-6, 130e-6, 160e-6])
    assert np.all(-pivoted.force(x)[1] < -law.force(x)[1])
    assert np.all(pivoted.damping(x)[0] < law.damping(x)[0])


def test_bad_pivot_input_is_named():
    with pytest.raises(InputError, match="radius_mm"):
        make_pivot({"kind": "hertz", "radius_mm": -2.0})
    with pytest.raises(InputError, match="pivot.kind"):
        make_pivot({"kind": "rubber"})
    with pytest.raises(InputError, match="pad_load_N"):
        HertzPivot(radius_mm=5.0).deflection_m(-1.0)
    assert isinstance(make_pivot(None), RigidPivot)


def test_bearing_layer_pivot_hook_agrees_with_the_pivoted_side():
    """The bearing layer shifts each side's table by δ(W_pad) (side_curve.side_table_from_points):
    at its nodes s_i = h_i − δ(W_i/N) it must carry the load our PivotedSide gives at s_i."""
    from thrustdyn.bearing.side_curve import side_table_from_points
    from thrustdyn.case import build_pad_geometry

    geometry = build_pad_geometry("decamillo-1")
    n = geometry.n_pads
    side = PowerSide(A=6.6e-4, B=1e-7)
    films = np.geomspace(20e-6, 240e-6, 25)
    w, _ = side.force(films)
    c, _ = side.damping(films)
    points = np.column_stack([w / n, c / n, c / n, 0.8 * films, np.full_like(films, 1e6),
                              np.full_like(films, 330.0)])
    for pivot in (HertzPivot(radius_mm=25.0), LinearPivot(pad_stiffness_N_m=3e8)):
        table = side_table_from_points(geometry, films, points, pivot=pivot, tilt_mode="frozen")
        ours = PivotedSide(side.force, side.damping, n, pivot)
        np.testing.assert_allclose(ours.force(table.position_m)[0], table.load_N, rtol=1e-9)
        np.testing.assert_allclose(ours.film_m(table.position_m)[0], table.film_m, rtol=1e-9)
        # series damping C·(dh/ds)² (PivotedSide: exact dW/dh; the hook: log-log differences
        # on its table, exact for this power law up to rounding)
        np.testing.assert_allclose(ours.damping(table.position_m)[0], table.damping_N_s_m,
                                   rtol=1e-6)


def _onset_law():
    """A BearingCurves of hand-built tables (no pad solve): W = 1e5 N·(50 µm/s)² flooded
    below the onset s_on = 40 µm, a steeper starved branch beyond it (continuous there)."""
    from thrustdyn.bearing import BearingCurves, SideTable

    onset, cl = 40e-6, 260e-6
    s = np.concatenate([np.geomspace(8e-6, onset, 7), np.geomspace(onset, 250e-6, 11)[1:]])
    starved = np.where(s > onset, 1.0 / (1.0 + 3.0 * (s - onset) / onset), 1.0)
    w, c = 1e5 * (50e-6 / s) ** 2 * starved, 1e5 * (50e-6 / s) ** 3 * starved
    table = SideTable(position_m=s, film_m=s, load_N=w, damping_N_s_m=c,
                      damping_frozen_N_s_m=c, damping_free_N_s_m=c, h_min_m=0.8 * s,
                      p_max_Pa=1e6 + 0 * s, T_max_K=330.0 + 0 * s, n_pads=6,
                      onset_position_m=onset)
    return BearingCurves(clearance_m=cl, direct=table, reverse=table,
                         position_m=np.linspace(8e-6, cl - 8e-6, 9)), onset


@pytest.mark.parametrize("kp", [math.inf, 1e10])
def test_pivoted_law_declares_its_sides_kinks_and_the_damping_jumps_there(kp):
    """The onsets of starvation seen through linear pivots: at s_k = s_on − W(s_on)/(N·k_p)
    (the gap whose film is the onset, closed form) F is continuous and its slope jumps; the
    squeeze damping C·(dh/ds)² jumps by the declared ΔC (read from the law on both sides)
    unless the pivot is rigid."""
    from thrustdyn.bearing.force_law import law_jumps, law_kinks
    from thrustdyn.studies.chain_stiffness import with_linear_pivots

    law, onset = _onset_law()
    w_on = float(law.direct.load_curve(np.array([onset]))[0][0])
    if math.isinf(kp):
        sides = [PivotedSide(*curves, 6, RigidPivot()) for curves in law.side_laws()[:2]]
        pivoted = PivotedForceLaw(*sides, clearance_m=law.clearance_m)
        s_k = onset
    else:
        pivoted = with_linear_pivots(law, kp)
        s_k = onset - w_on / (6 * kp)
    expected = (s_k, law.clearance_m - s_k)
    assert law_kinks(pivoted) == pytest.approx(expected, rel=1e-12)
    jumps = law_jumps(pivoted)
    assert len(jumps) == (0 if math.isinf(kp) else 2)
    for k, x in enumerate(law_kinks(pivoted)):
        eps = 1e-9 * x
        (f_lo, k_lo), (f_hi, k_hi) = (
            (float(a[0]) for a in pivoted.force(np.array([x + s * eps]))) for s in (-1, 1))
        assert abs(f_hi - f_lo) < 3 * eps * max(abs(k_lo), abs(k_hi))  # continuous
        assert abs(k_hi - k_lo) > 0.1 * abs(k_lo)  # its slope jumps
        c_lo, c_hi = (float(pivoted.damping(np.array([x + s * eps]))[0][0]) for s in (-1, 1))
        if math.isinf(kp):
            assert abs(c_hi - c_lo) < 1e-6 * abs(c_lo)
        else:
            assert jumps[k].position_m == pytest.approx(x, rel=1e-15)
            assert jumps[k].force_N == 0.0
            assert abs(c_hi - c_lo) > 1e-3 * abs(c_lo)  # a visible jump
            assert jumps[k].damping_N_s_m == pytest.approx(c_hi - c_lo, rel=1e-5)
