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
