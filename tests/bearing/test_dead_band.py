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
