"""Bearing curves with a finite oil supply: the flooded limit, the starved side branch against
the flat film the supply just fills, a monotone starved load, and the dead band where neither
side carries a film."""

import numpy as np
import pytest

from thrustdyn.bearing import compute_curves, zero_load_equilibrium
from thrustdyn.bearing.side_curve import starved_branch
from thrustdyn.case import build_bearing
from thrustdyn.errors import InputError
from thrustdyn.pad import PadSolverOptions, pad_grid
from thrustdyn.units import l_min_to_m3_s

COARSE = PadSolverOptions(n_r=9, n_theta=13, thermal=False)
POINT = dict(clearance_um=260.0, speed_rpm=14000.0, inlet_temperature_C=55.0, pad_options=COARSE)


def _saturation_film_m(bearing):
    """h_sat = Q_pad/Σ_i c_i (Ω r_i Δr/2): the uniform (flat) film a pad's supply just fills,
    from the grid's radial strips (closed form, no pad solve)."""
    g = pad_grid(bearing.direct, COARSE)
    q_pad = bearing.oil_supply.available_per_pad_m3_s(bearing.direct.n_pads, COARSE.carry_over)
    return q_pad / float(np.sum(g.c_r * 0.5 * bearing.speed_rad_s * g.dr_m * g.r_m))


def test_a_supply_above_the_demand_gives_the_flooded_curves(tmp_path):
    flooded = compute_curves(build_bearing("decamillo-1", **POINT), n_positions=7, workers=1,
                             cache_dir=tmp_path)
    fed = compute_curves(build_bearing("decamillo-1", flow_l_min=5000.0, **POINT), n_positions=7,
                         workers=1, cache_dir=tmp_path)
    np.testing.assert_array_equal(fed.direct.load_N, flooded.direct.load_N)
    np.testing.assert_array_equal(fed.direct.damping_N_s_m, flooded.direct.damping_N_s_m)
    assert fed.inputs["starved_films_m"] == []


def test_starved_branch_saturates_at_the_film_the_supply_fills():
    bearing = build_bearing("decamillo-1", flow_l_min=270.0, **POINT)
    h_sat = _saturation_film_m(bearing)
    films, rows, _ = starved_branch(bearing, bearing.direct, 0.6 * h_sat, with_free=True)
    assert films.size >= 4
    assert np.all(np.diff(films) > 0) and np.all(np.diff(rows[:, 0]) < 0)  # W falls as h rises
    # the starved film never exceeds the flat film the supply fills, and approaches it
    assert films[-1] < h_sat and films[-1] > 0.9 * h_sat
    assert np.all(rows[:, 1] > 0)  # frozen tilt; the free massless pads' may turn negative


def test_where_neither_side_carries_a_film_the_collar_floats_in_a_dead_band(tmp_path):
    # frozen tilt: the branch runs to its fold (the massless free pad's condensed damping
    # changes sign first, at 29-30 kN here, and ends the free-tilt table there)
    bearing = build_bearing("decamillo-1", flow_l_min=270.0, **POINT)
    curves = compute_curves(bearing, n_positions=7, workers=1, cache_dir=tmp_path,
                            tilt_mode="frozen")
    low, high = curves.dead_band_m
    cl = curves.clearance_m
    assert low == curves.direct.position_m[-1] and high == cl - curves.reverse.position_m[-1]
    assert curves.direct.dry_beyond and curves.reverse.dry_beyond
    # the law covers the whole table range, F = C = 0 inside the band
    assert curves.x_min_m == curves.direct.position_m[0]
    assert curves.x_max_m == cl - curves.reverse.position_m[0]
    inside = np.linspace(low, high, 7)[1:-1]
    f, df = curves.force(inside)
    c, dc = curves.damping(inside)
    assert np.all(f == 0.0) and np.all(df == 0.0) and np.all(c == 0.0) and np.all(dc == 0.0)
    assert curves.force(low)[0] > 0.0 > curves.force(high)[0]  # the films' ends: jumps
    assert curves.inputs["dead_band_m"] == [low, high]
    assert list(curves.to_dataset().attrs["dead_band_um"]) == pytest.approx(
        [1e6 * low, 1e6 * high], rel=1e-12)
    with pytest.raises(InputError, match="dead band"):
        zero_load_equilibrium(curves)


def test_bearing_supply_is_split_equally_between_the_sides():
    bearing = build_bearing("decamillo-2", flow_l_min=600.0, **POINT)
    assert bearing.oil_supply.per == "side"
    assert bearing.oil_supply.flow_m3_s == pytest.approx(l_min_to_m3_s(300.0), rel=1e-15)
    assert bearing.oil_supply.flow_per_pad_m3_s(8) == pytest.approx(l_min_to_m3_s(37.5), rel=1e-15)


def test_equal_stated_split_is_the_equal_split_exactly(tmp_path):
    equal = build_bearing("decamillo-1", flow_l_min=700.0, **POINT)
    stated = build_bearing("decamillo-1", flow_l_min=700.0, flow_split_direct=0.5, **POINT)
    assert stated == equal and stated.reverse_oil_supply is None and stated.identical_sides
    assert equal.describe() == stated.describe()


def test_less_oil_on_a_side_starves_that_side_earlier(tmp_path):
    """A split giving the direct side 40 % of the flow: its supply is the equal split's × 0.8,
    so its starved branch saturates at a thinner film (h_sat ∝ Q) and the reverse side's at a
    thicker one; the equal split keeps the sides symmetric (F(cl/2) = 0)."""
    kw = dict(n_positions=9, workers=1, cache_dir=tmp_path)
    equal = compute_curves(build_bearing("decamillo-1", flow_l_min=700.0, **POINT), **kw)
    split = build_bearing("decamillo-1", flow_l_min=700.0, flow_split_direct=0.4, **POINT)
    assert not split.identical_sides
    assert split.side_supply("direct").flow_m3_s == pytest.approx(l_min_to_m3_s(280.0), rel=1e-15)
    assert split.side_supply("reverse").flow_m3_s == pytest.approx(l_min_to_m3_s(420.0), rel=1e-15)
    curves = compute_curves(split, **kw)
    lim_eq, lim = equal.inputs["side_film_limit_m"], curves.inputs["side_film_limit_m"]
    assert lim_eq[0] == pytest.approx(lim_eq[1], rel=1e-12)
    assert lim[0] < lim_eq[0] < lim[1]
    # the direct side, fed less, starves earlier and carries less at a starved film both tables
    # hold: F(x) shifts; below its onset of starvation both are flooded and carry the same
    onset = curves.inputs["onset_films_m"][0]
    assert onset < equal.inputs["onset_films_m"][0]
    h = 0.5 * (onset + lim[0])
    w_split = float(curves.direct.load_curve(h)[0])
    w_equal = float(equal.direct.load_curve(h)[0])
    assert w_split < w_equal
    h = 0.5 * (max(curves.direct.film_m[0], equal.direct.film_m[0]) + onset)
    assert float(curves.direct.load_curve(h)[0]) == pytest.approx(
        float(equal.direct.load_curve(h)[0]), rel=1e-6)
    assert curves.inputs["reverse_oil_supply"]["flow_m3_s"] == pytest.approx(l_min_to_m3_s(420.0))


@pytest.mark.parametrize("split", [0.0, 1.0, -0.2, 1.5, float("nan")])
def test_bad_split_is_an_input_error_naming_the_field(split):
    with pytest.raises(InputError) as info:
        build_bearing("decamillo-1", flow_l_min=700.0, flow_split_direct=split, **POINT)
    assert info.value.field == "flow_split_direct"


@pytest.mark.parametrize("flow_l_min, side", [(0.0, "direct"), (0.05, "direct")])
def test_a_supply_too_small_for_any_film_is_refused_before_the_pad_solves(tmp_path, flow_l_min, side):
    bearing = build_bearing("decamillo-2", flow_l_min=flow_l_min, **POINT)
    with pytest.raises(InputError) as info:
        compute_curves(bearing, n_positions=7, workers=1, cache_dir=tmp_path)
    assert info.value.field == "flow_l_min"
    text = str(info.value)
    assert f"too small for a film on the {side} side of decamillo-2" in text and "l/min" in text
    assert "µm" in text
    assert not any(tmp_path.iterdir())  # no pad solve was cached


def test_the_reverse_side_of_a_stated_split_is_named():
    from thrustdyn.bearing.compute import check_supply_fills_a_film

    bearing = build_bearing("decamillo-2", flow_l_min=100.0, flow_split_direct=0.99, **POINT)
    with pytest.raises(InputError, match="reverse side of decamillo-2: 1 l/min"):
        check_supply_fills_a_film(bearing)


def test_free_tilt_table_runs_to_the_fold_as_the_frozen_one(tmp_path):
    # the massless free pad's condensed damping changes sign on the starved branch (29-30 kN
    # here): a result reported, not the table's end; both tilt modes reach the same fold
    bearing = build_bearing("decamillo-1", flow_l_min=270.0, **POINT)
    free = compute_curves(bearing, n_positions=7, workers=1, cache_dir=tmp_path)
    frozen = compute_curves(bearing, n_positions=7, workers=1, cache_dir=tmp_path,
                            tilt_mode="frozen")
    assert free.dead_band_m is not None
    assert free.dead_band_m == frozen.dead_band_m
    np.testing.assert_array_equal(free.direct.load_N, frozen.direct.load_N)
    assert free.negative_damping_um is not None and frozen.negative_damping_um is None
    low, high = free.dead_band_m
    inside = np.linspace(low, high, 5)[1:-1]
    assert np.all(free.damping(inside)[0] == 0.0) and np.all(free.force(inside)[0] == 0.0)