"""The force law through a dead band (issue 20, item 3), on hand-built power-law side tables
(no pad solve): a side dry beyond its last film gives zero force and zero damping there, F(x)
covers the whole float with the films' ends as jumps, and the zero-load state in the band is
an error naming it."""

import numpy as np
import pytest
import xarray as xr

from thrustdyn.bearing import BearingCurves, SideTable, equilibrium_position, zero_load_equilibrium
from thrustdyn.errors import InputError

CL = 260e-6


def _table(end_m, dry=True):
    s = np.geomspace(8e-6, end_m, 12)
    w, c = 1e5 * (50e-6 / s) ** 2, 1e5 * (50e-6 / s) ** 3
    return SideTable(position_m=s, film_m=s, load_N=w, damping_N_s_m=c, damping_frozen_N_s_m=c,
                     damping_free_N_s_m=c, h_min_m=0.8 * s, p_max_Pa=1e6 + 0 * s,
                     T_max_K=330.0 + 0 * s, n_pads=6, dry_beyond=dry)


def _curves(direct_end, reverse_end, dry=(True, True)):
    return BearingCurves(clearance_m=CL, direct=_table(direct_end, dry[0]),
                         reverse=_table(reverse_end, dry[1]), position_m=np.linspace(8e-6, CL - 8e-6, 9))


def test_dead_band_between_the_films_ends_with_zero_force_and_damping():
    curves = _curves(70e-6, 100e-6)
    assert curves.dead_band_m == (pytest.approx(70e-6), pytest.approx(CL - 100e-6))
    assert curves.x_min_m == pytest.approx(8e-6) and curves.x_max_m == pytest.approx(CL - 8e-6)
    x = np.linspace(71e-6, CL - 101e-6, 5)
    f, df = curves.force(x)
    c, dc = curves.damping(x)
    assert not f.any() and not df.any() and not c.any() and not dc.any()
    # outside: one film alone, the other side dry
    x_low = 40e-6
    assert curves.force(x_low)[0] == pytest.approx(1e5 * (50 / 40) ** 2, rel=1e-9)
    assert curves.damping(x_low)[0] == pytest.approx(1e5 * (50 / 40) ** 3, rel=1e-9)
    assert curves.side_load(x_low)[1] == 0.0
    with pytest.raises(InputError, match="dead band"):
        zero_load_equilibrium(curves)
    with pytest.raises(InputError, match="jumps"):  # a load inside the direct film's jump
        equilibrium_position(curves, 1e4)
    eq = equilibrium_position(curves, 1e5)  # carried by the direct film alone
    assert eq.x_m == pytest.approx(50e-6, rel=1e-8) and eq.reverse_load_N == 0.0
    assert eq.reverse_film_m == pytest.approx(CL - 50e-6)


def test_overlapping_films_have_no_dead_band_and_the_wet_law_is_unchanged():
    wet = _curves(200e-6, 200e-6, dry=(False, False))
    dry = _curves(200e-6, 200e-6)
    assert dry.dead_band_m is None and wet.dead_band_m is None
    x = np.linspace(wet.x_min_m, wet.x_max_m, 11)
    np.testing.assert_array_equal(dry.force(x)[0], wet.force(x)[0])
    np.testing.assert_array_equal(dry.damping(x)[0], wet.damping(x)[0])
    assert dry.x_min_m < wet.x_min_m  # the dry law covers the float beyond the reverse film
    with pytest.raises(AttributeError):
        dry.film_curves  # the bank of interpolants alone would extrapolate a dry side
    assert len(wet.film_curves) == 4


def test_dead_band_round_trips_through_the_dataset(tmp_path):
    curves = _curves(70e-6, 100e-6)
    ds = curves.to_dataset()
    np.testing.assert_allclose(ds.attrs["dead_band_um"], [70.0, 160.0], rtol=1e-12)
    ds.to_netcdf(tmp_path / "c.nc")
    back = BearingCurves.from_dataset(xr.load_dataset(tmp_path / "c.nc"))
    assert back.dead_band_m == pytest.approx(curves.dead_band_m)
    assert _curves(200e-6, 200e-6).to_dataset().attrs.get("dead_band_um") is None


def _vanishing_table(end_m, kink_m=None, dry=True):
    """A side whose load vanishes at its last node, W = A (s_end − s)/s³ (a saturation film),
    with a squeeze damping that turns negative before the end (free massless pads), and an
    optional kink (the onset of starvation) where the slope of both jumps."""
    s = np.geomspace(8e-6, end_m, 17)
    if kink_m is not None:
        s = np.unique(np.concatenate([s, [kink_m]]))
    w = 1e-12 * (end_m - s) / s ** 3
    c = 1e5 * (50e-6 / s) ** 3 - 6e4
    if kink_m is not None:  # steeper beyond the kink, continuous at it
        w = np.where(s > kink_m, w * (1.0 + 3.0 * (s - kink_m) / kink_m) ** -1, w)
    return SideTable(position_m=s, film_m=s, load_N=w, damping_N_s_m=c, damping_frozen_N_s_m=c,
                     damping_free_N_s_m=c, h_min_m=0.8 * s, p_max_Pa=1e6 + 0 * s,
                     T_max_K=330.0 + 0 * s, n_pads=6, onset_position_m=kink_m, dry_beyond=dry)


def test_force_is_continuous_at_a_band_edge_where_the_side_load_vanishes():
    end = 70e-6
    curves = BearingCurves(clearance_m=CL, direct=_vanishing_table(end),
                           reverse=_table(100e-6), position_m=np.linspace(8e-6, CL - 8e-6, 9))
    assert curves.dead_band_m == (pytest.approx(end), pytest.approx(CL - 100e-6))
    assert float(curves.force(end)[0]) == pytest.approx(0.0, abs=1e-9)
    slopes = []
    for delta in (1e-8, 1e-9, 1e-10):  # F(end − δ) → 0 as O(δ), F(end + δ) = 0 exactly
        below, above = float(curves.force(end - delta)[0]), float(curves.force(end + delta)[0])
        assert above == 0.0 and below > 0.0
        slopes.append(below / delta)
    assert slopes == pytest.approx([slopes[-1]] * 3, rel=1e-2)
    # the one-sided slope at the edge is the table's (the exact 1e-12/end³ to the
    # interpolation's accuracy on this 17-node table)
    assert slopes[-1] == pytest.approx(1e-12 / end ** 3, rel=0.2)


def test_stiffness_is_the_slope_of_the_force_on_each_piece():
    end, kink = 70e-6, 40e-6
    curves = BearingCurves(clearance_m=CL, direct=_vanishing_table(end, kink),
                           reverse=_vanishing_table(90e-6), position_m=np.linspace(8e-6, CL - 8e-6, 9))
    assert curves.direct.load_curve.kinks == (kink,)
    step = 1e-10
    pieces = [(9e-6, kink), (kink, end), (end, CL - 90e-6), (CL - 90e-6, CL - 9e-6)]
    for lo, hi in pieces:
        x = np.linspace(lo, hi, 9)[1:-1]
        fd = (curves.force(x + step)[0] - curves.force(x - step)[0]) / (2 * step)
        k = curves.stiffness(x)
        np.testing.assert_allclose(-k, fd, rtol=1e-5, atol=1e-6 * np.max(np.abs(fd)) + 1e-9)
        c, dc = curves.damping(x)
        fd_c = (curves.damping(x + step)[0] - curves.damping(x - step)[0]) / (2 * step)
        np.testing.assert_allclose(dc, fd_c, rtol=1e-5, atol=1e-6 * np.max(np.abs(fd_c)) + 1e-9)
    # the slopes on the two sides of the kink differ (a kink, not smoothed)
    left = curves.force(kink - 1e-9)[1]
    right = curves.force(kink + 1e-9)[1]
    assert abs(right - left) > 0.1 * abs(left)


def test_negative_squeeze_damping_is_kept_and_reported():
    table = _vanishing_table(70e-6)
    assert np.any(table.damping_N_s_m < 0) and np.any(table.damping_N_s_m > 0)
    curves = BearingCurves(clearance_m=CL, direct=table, reverse=_table(100e-6),
                           position_m=np.linspace(8e-6, CL - 8e-6, 9))
    # the table's nodes are reproduced whatever their sign
    np.testing.assert_allclose(table.damping_curve(table.position_m)[0], table.damping_N_s_m,
                               rtol=1e-12, atol=1e-9)
    negative = table.position_m[table.damping_N_s_m < 0]
    assert curves.negative_damping_um == [[pytest.approx(1e6 * negative.min()),
                                           pytest.approx(1e6 * negative.max())]]
    assert np.all(curves.damping(negative)[0] < 0)
    with pytest.raises(AttributeError):
        curves.film_curves  # a log-log bank cannot hold a signed column


def test_the_declared_jumps_are_the_force_and_damping_steps_at_the_films_ends():
    """force_jumps(): at each dry end, F(x⁺) − F(x⁻) and C(x⁺) − C(x⁻) as read off the law
    a hair either side (the direct side's load and damping vanish upwards, the reverse side's
    set in); a flooded law declares none."""
    curves = _curves(70e-6, 100e-6)
    jumps = curves.force_jumps()
    assert [j.position_m for j in jumps] == pytest.approx([70e-6, CL - 100e-6])
    eps = 1e-15
    for j in jumps:
        x = np.array([j.position_m - eps, j.position_m + eps])
        f, c = curves.force(x)[0], curves.damping(x)[0]
        assert j.force_N == pytest.approx(f[1] - f[0], rel=1e-6)
        assert j.damping_N_s_m == pytest.approx(c[1] - c[0], rel=1e-6)
    assert jumps[0].force_N < 0 and jumps[0].damping_N_s_m < 0  # the direct film ends
    assert jumps[1].force_N < 0 and jumps[1].damping_N_s_m > 0  # the reverse film begins
    assert _curves(200e-6, 200e-6, dry=(False, False)).force_jumps() == ()
