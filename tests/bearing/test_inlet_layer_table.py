"""A directed side's table with the uniform-thickness inlet layer (issue 20, item 2): bearing
#2 (mid-radius pivot), 270 l/min split equally, 14000 rpm, 55 °C, THD. Its starved branch
runs from the onset of starvation to zero load at the flat gap the supply fills, which is the
table's end node; with the film-fraction inlet the same side's branch ends at a fold that
still carries load."""

import numpy as np
import pytest

from thrustdyn.bearing.compute import compute_curves
from thrustdyn.bearing.side_curve import STARVED_LOAD_RATIO, STARVED_MIN_LOAD_FRACTION, supply_demand_m3_s
from thrustdyn.case import build_bearing
from thrustdyn.pad import PadSolverOptions, solve_pad_film

OPTIONS = PadSolverOptions(n_r=15, n_theta=21)


def _bearing(layer):
    return build_bearing("decamillo-2", clearance_um=600.0, speed_rpm=14000.0,
                         inlet_temperature_C=55.0, pad_options=OPTIONS, flow_l_min=270.0,
                         lubrication="directed", inlet_layer=layer)


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    cache = tmp_path_factory.mktemp("cache")
    return {layer: compute_curves(_bearing(layer), n_positions=21, workers=1, cache_dir=cache)
            for layer in ("uniform-thickness", "film-fraction")}


def test_the_uniform_layer_branch_runs_to_zero_load_at_the_saturation_film(tables):
    curves = tables["uniform-thickness"]
    side = curves.direct
    bearing = _bearing("uniform-thickness")
    geometry = bearing.direct
    supply = bearing.side_supply("direct")
    q = supply.available_per_pad_m3_s(geometry.n_pads, OPTIONS.carry_over)
    h_sat = 2.0 * q / (bearing.speed_rad_s * geometry.mean_radius_m * geometry.radial_width_m)
    films, loads = np.asarray(side.film_m), np.asarray(side.load_N)
    assert np.all(np.diff(loads) < 0.0)  # W(h) monotone along the whole table
    onset = curves.inputs["onset_films_m"][0]
    assert onset is not None
    # the end node: the side's load nearly gone (the branch followed to the safeguard
    # fraction of the onset's load, not stopped by a fold), next to the saturation film
    w_onset = float(np.interp(onset, films, loads))
    assert loads[-1] < STARVED_MIN_LOAD_FRACTION / STARVED_LOAD_RATIO * w_onset
    assert films[-1] < h_sat and films[-1] == pytest.approx(h_sat, rel=1e-3)
    # W falls linearly to zero at the closed-form flat gap: the last two nodes extrapolate to it
    h0 = films[-1] + loads[-1] * (films[-1] - films[-2]) / (loads[-2] - loads[-1])
    assert h0 == pytest.approx(h_sat, rel=1e-5)
    assert side.dry_beyond
    # the law's one-sided stiffness at the band edge is the branch's slope there (the chord of
    # its last step), not a fraction of it
    x_edge = curves.dead_band_m[0]
    chord = (loads[-2] - loads[-1]) / (films[-1] - films[-2])
    k_edge = float(curves.stiffness(x_edge - 1e-12 * curves.clearance_m))
    assert k_edge == pytest.approx(chord, rel=0.05)


def test_the_onset_is_where_the_layer_just_floods_every_row(tables):
    bearing = _bearing("uniform-thickness")
    geometry = bearing.direct
    onset = tables["uniform-thickness"].inputs["onset_films_m"][0]
    flooded = solve_pad_film(geometry, bearing.lubricant, film_m=onset,
                             speed_rad_s=bearing.speed_rad_s,
                             inlet_temperature_K=bearing.inlet_temperature_K, options=OPTIONS)
    supply = bearing.side_supply("direct")
    q = supply.available_per_pad_m3_s(geometry.n_pads, OPTIONS.carry_over)
    assert supply_demand_m3_s(geometry, flooded, OPTIONS, supply) == pytest.approx(q, rel=1e-6)
    # the whole pad draws less there: the film-fraction inlet starves at a thicker film
    assert flooded.flow_demand_m3_s < q
    assert tables["film-fraction"].inputs["onset_films_m"][0] > onset


def test_the_film_fraction_branch_ends_with_load_on_it(tables):
    side = tables["film-fraction"].direct
    uniform = tables["uniform-thickness"].direct
    assert side.dry_beyond
    # its end (a fold) carries about ten times the uniform layer's end (1e-3 of its onset
    # load, STARVED_MIN_LOAD_FRACTION): the jump at the band edge
    assert float(side.load_N[-1]) > 5.0 * float(uniform.load_N[-1])
    assert float(side.film_m[-1]) < float(uniform.film_m[-1])


def test_the_face_stiffness_at_the_uniform_layer_end_does_not_depend_on_the_load_step(monkeypatch):
    """The end node is at h_sat, where W falls linearly to 0: the end slope (the face
    stiffness of a band edge) is the same for load steps of 15 % and 30 % (the film-fraction
    inlet's fold end varies by about 4 % over steps of 10-30 %)."""
    import thrustdyn.bearing.side_curve as side_curve

    coarse = PadSolverOptions(thermal=False, n_r=9, n_theta=13)
    bearing = build_bearing("decamillo-2", clearance_um=260.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, pad_options=coarse, flow_l_min=270.0,
                            lubrication="directed", inlet_layer="uniform-thickness")
    slopes, ends = [], []
    for ratio in (0.7, 0.85):
        monkeypatch.setattr(side_curve, "STARVED_LOAD_RATIO", ratio)
        films, rows, at_fold = side_curve.starved_branch(bearing, bearing.direct, 50e-6, False)
        assert at_fold and np.all(np.diff(rows[:, 0]) < 0.0)
        slopes.append(-(rows[-1, 0] - rows[-2, 0]) / (films[-1] - films[-2]))
        ends.append(films[-1])
    assert slopes[0] == pytest.approx(slopes[1], rel=1e-2)
    assert ends[0] == pytest.approx(ends[1], rel=1e-4)  # both within 0.1 % of the load of h_sat


def test_a_side_starved_from_its_thinnest_film_on_has_its_branch_and_band(tmp_path):
    """600 µm float, 166.6 l/min, THD: the uniform layer starves the hungriest row already at
    the table's thinnest film (18 µm; isothermal it is still fed there), so the side has no fed film on its grid; its table is the
    starved branch from there, and the band edges are next to the flat gap the supply fills."""
    bearing = build_bearing("decamillo-2", clearance_um=600.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, pad_options=OPTIONS, flow_l_min=166.6,
                            lubrication="directed", inlet_layer="uniform-thickness")
    curves = compute_curves(bearing, n_positions=9, workers=1, cache_dir=tmp_path)
    geometry = bearing.direct
    q = bearing.side_supply("direct").available_per_pad_m3_s(geometry.n_pads, 0.0)
    h_sat = 2.0 * q / (bearing.speed_rad_s * geometry.mean_radius_m * geometry.radial_width_m)
    low, high = curves.dead_band_m
    assert low == pytest.approx(h_sat, rel=2e-3) and low < h_sat
    assert high == pytest.approx(bearing.clearance_m - h_sat, rel=2e-3)
    assert curves.inputs["onset_films_m"][0] is None  # the onset lies below the float's films
    assert np.all(np.diff(np.asarray(curves.direct.load_N)) < 0.0)
