"""The flow-regime check of a bearing's curves (issue 12, item 1): the side tables carry the
largest local Reynolds number per point, and curves_design_checks compares it, at the positions
a result visits, with the pad solver's turbulence onset when the film model is laminar."""

from __future__ import annotations

import numpy as np

from thrustdyn.bearing import BearingCurves, SideTable, curves_design_checks, position_grid


def _curves(re_scale: float, turbulent: bool = False, with_re: bool = True):
    cl = 260e-6
    x = position_grid(cl, 21, 8e-6)
    w, c = 1e3 * (1e-4 / x) ** 2, 1e5 * (1e-4 / x) ** 3
    # a Reynolds number proportional to the film, as Re = ρΩrh/μ at a fixed viscosity
    side = SideTable(position_m=x, film_m=x, load_N=w, damping_N_s_m=c, damping_frozen_N_s_m=c,
                     damping_free_N_s_m=c, h_min_m=np.full_like(x, 50e-6),
                     p_max_Pa=np.full_like(x, 1e6), T_max_K=np.full_like(x, 330.0), n_pads=8,
                     Re_max=re_scale * x / 1e-4 if with_re else None)
    inputs = {"pad_options": {"turbulent": turbulent, "turbulence_onset_reynolds": 1000.0}}
    return BearingCurves(clearance_m=cl, direct=side, reverse=side, position_m=x, inputs=inputs)


def test_laminar_curves_warn_where_the_visited_film_is_turbulent():
    # Re = 1500 at the middle (both sides at 130 µm): above the 1000 onset on both sides
    found = curves_design_checks(_curves(1500.0 / 1.3), 130e-6, where="b")
    assert len(found) == 2 and all("turbulence onset 1000" in f for f in found), found
    assert "Re_max = 1500" in found[0]
    # the same table visited only at 40 µm on the direct side: direct Re = 462, reverse 2538
    found = curves_design_checks(_curves(1500.0 / 1.3), 40e-6)
    assert len(found) == 1 and found[0].startswith("reverse side Re_max = 2538"), found
    # below the onset everywhere visited: nothing
    assert curves_design_checks(_curves(500.0 / 1.3), 130e-6) == []


def test_turbulent_model_or_untabulated_reynolds_is_not_checked():
    assert curves_design_checks(_curves(1500.0 / 1.3, turbulent=True), 130e-6) == []
    assert curves_design_checks(_curves(1500.0 / 1.3, with_re=False), 130e-6) == []


def test_reynolds_column_round_trips_through_the_dataset():
    curves = _curves(1000.0)
    ds = curves.direct.to_dataset("direct")
    assert "direct_Re_max" in ds
    back = SideTable.from_dataset(ds, "direct")
    np.testing.assert_array_equal(back.Re_max, curves.direct.Re_max)
    old = ds.drop_vars("direct_Re_max")  # a file written before the column
    assert SideTable.from_dataset(old, "direct").Re_max is None
