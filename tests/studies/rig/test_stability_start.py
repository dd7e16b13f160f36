"""The stability stage's start of a (load, clearance) row from side tables drawn at another
clearance (studies.rig.stages.stability._refloated): a side's W(s) does not depend on the
float, so the refloated law is the law computed on that float, within interpolation."""

import numpy as np
import pytest

from thrustdyn.bearing import compute_curves_many, equilibrium_position
from thrustdyn.case import build_bearing
from thrustdyn.pad import PadSolverOptions
from thrustdyn.studies.rig.stages.stability import _refloated


@pytest.fixture(scope="module")
def curves():
    options = PadSolverOptions(n_r=7, n_theta=9, thermal=False)
    bearings = [build_bearing("decamillo-1", clearance_um=cl, speed_rpm=14000.0,
                              inlet_temperature_C=55.0, pad_options=options)
                for cl in (430.0, 600.0)]
    return compute_curves_many(bearings, n_positions=21, workers=1, use_cache=False)


def test_refloated_tables_give_the_law_computed_on_that_float(curves):
    at_430, at_600 = curves
    loads = [0.0, 2e3, 5e3]
    law = _refloated(at_600, 430e-6, loads)
    assert law is not None and law.clearance_m == 430e-6
    x = np.linspace(max(law.x_min_m, at_430.x_min_m), min(law.x_max_m, at_430.x_max_m), 15)
    f_ref = at_430.force(x)[0]
    np.testing.assert_allclose(law.force(x)[0], f_ref, rtol=1e-3,
                               atol=1e-4 * np.max(np.abs(f_ref)))
    for load in loads:
        assert equilibrium_position(law, load).x_m == pytest.approx(
            equilibrium_position(at_430, load).x_m, abs=1e-4 * 430e-6)


def test_no_refloated_start_when_a_load_has_no_equilibrium_inside_the_tables(curves):
    _, at_600 = curves
    top = float(at_600.force(at_600.x_min_m)[0])  # the most the tables' thinnest film carries
    assert _refloated(at_600, 430e-6, [0.0, 10.0 * top]) is None


def test_a_map_of_two_bearings_takes_a_bearing_swept_at_another_case_clearance():
    """The rig's (load, clearance) map of both bearings (load case, 260 µm) takes bearing #2's
    static states from the clearance case's map of bearing #2 alone (its case at 600 µm): the
    clearance is swept, so the case's own value is no part of the points; bearing #1's map of
    the speed case (9000 rpm) is not taken (another speed at every point)."""
    from thrustdyn.case import build_bearing
    from thrustdyn.studies.rig.stages.stability import _shared_states

    def bearing(name, clearance_um, speed_rpm):
        return build_bearing(name, clearance_um=clearance_um, speed_rpm=speed_rpm,
                             inlet_temperature_C=55.0)

    first = ("clearance_m", [260e-6, 600e-6])
    second = ("load_N", [0.0, 5e3])
    nominal = {"bearing-1": bearing("decamillo-1", 260.0, 14000.0),
               "bearing-2": bearing("decamillo-2", 260.0, 14000.0)}
    specs = {
        "both": (nominal, first, second, {}, ("load_clearance", (tuple(nominal), 14000.0, 55.0))),
        "alone_2": ({"bearing-2": bearing("decamillo-2", 600.0, 14000.0)}, first, second, {},
                    ("load_clearance", (("bearing-2",), 14000.0, 55.0))),
        "alone_1": ({"bearing-1": bearing("decamillo-1", 600.0, 9000.0)}, first, second, {},
                    ("load_clearance", (("bearing-1",), 9000.0, 55.0))),
    }
    assert _shared_states(specs, "both") == ["alone_2"]
    assert _shared_states(specs, "alone_2") == []


def _cheap_bearing(clearance_um, speed_rpm=14000.0):
    return build_bearing("decamillo-2", clearance_um=clearance_um, speed_rpm=speed_rpm,
                         inlet_temperature_C=55.0,
                         pad_options=PadSolverOptions(n_r=7, n_theta=9, thermal=False))


def test_a_map_row_takes_the_nominal_state_it_would_solve_again_to_the_same_bits():
    """The first point of a (load, clearance) row at zero load is the symmetric state the
    nominal analysis of the same bearing solved cold: the map takes it (no pad solve) and
    gives the same bits as the map that solves it itself (a second path); a nominal at another
    clearance, or at a load, gives nothing."""
    from thrustdyn.models.pad_stability import shaft_pad_stability, stability_map
    from thrustdyn.studies.rig.stages.stability import _nominal_states

    first = ("clearance_m", [430e-6, 600e-6])
    second = ("load_N", [0.0, 2e3])
    mass = 200.0
    at_600 = {"b": _cheap_bearing(600.0)}
    nominal = shaft_pad_stability(at_600, rotor_mass_kg=mass, load_N=0.0)
    map_bearing = {"b": _cheap_bearing(430.0)}
    known = _nominal_states(map_bearing, first, second, {}, [(at_600, nominal)])
    assert list(known) == [(1, 0)] and known[(1, 0)]["b"] is nominal.operating_points["b"]
    loaded = shaft_pad_stability(at_600, rotor_mass_kg=mass, load_N=2e3)
    assert _nominal_states(map_bearing, first, second, {}, [(at_600, loaded)]) == {}
    other_speed = {"b": _cheap_bearing(600.0, speed_rpm=9000.0)}
    assert _nominal_states(map_bearing, first, second, {},
                           [(other_speed, shaft_pad_stability(other_speed, rotor_mass_kg=mass,
                                                              load_N=0.0))]) == {}
    states = [[known.get((i, j)) for j in range(2)] for i in range(2)]
    taken = stability_map(map_bearing, first, second, workers=1, static_states=states,
                          rotor_mass_kg=mass)
    solved = stability_map(map_bearing, first, second, workers=1, rotor_mass_kg=mass)
    assert taken.solved.all() and solved.solved.all()
    for name in ("frequency_Hz", "damping_ratio", "growth_rate_1_s", "kind"):
        np.testing.assert_array_equal(getattr(taken, name), getattr(solved, name))
