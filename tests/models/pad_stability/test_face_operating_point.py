"""The collar on a face of a directed supply's dead band (issue 20, item 3): the loaded side
alone in the pad-stability model, the other side dry."""

import numpy as np
import pytest

from thrustdyn.bearing import compute_curves
from thrustdyn.case import build_bearing
from thrustdyn.errors import InputError
from thrustdyn.models.pad_stability import face_operating_point, pad_stability
from thrustdyn.pad import PadSolverOptions


@pytest.fixture(scope="module")
def banded():
    """Bearing #2, 600 µm, 166.6 l/min directed (a band over most of the float), coarse."""
    bearing = build_bearing("decamillo-2", clearance_um=600.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0, lubricant="ISO VG32", flow_l_min=166.6,
                            lubrication="directed",
                            pad_options=PadSolverOptions(n_r=7, n_theta=9, thermal=False))
    curves = compute_curves(bearing, n_positions=9, workers=1)
    assert curves.dead_band_m is not None
    return bearing, curves


def test_the_face_at_zero_load_is_the_band_edge_and_the_tables_last_node(banded):
    bearing, curves = banded
    op = face_operating_point(bearing, "direct", curves, load_N=0.0)
    assert op.reverse is None and op.dry_side == "reverse" and len(op.sides) == 1
    # the band edge of the curves (their own builder) and the side's load at its last node
    assert op.x_m == pytest.approx(curves.dead_band_m[0], rel=1e-6)
    assert op.direct.pad_load_N * op.direct.n_pads == pytest.approx(
        curves.direct.load_N[-1], rel=1e-6)


def test_a_thrust_beyond_the_edge_load_is_carried_by_that_face_alone(banded):
    bearing, curves = banded
    thrust = 1.5 * float(curves.direct.load_N[-1])
    op = face_operating_point(bearing, "direct", curves, load_N=thrust)
    assert op.direct.pad_load_N * op.direct.n_pads == pytest.approx(thrust, rel=1e-6)
    assert op.x_m < curves.dead_band_m[0]  # further into the film than the edge


def test_a_thrust_pushing_the_collar_off_the_face_is_refused(banded):
    bearing, curves = banded
    with pytest.raises(InputError, match="load_N"):
        face_operating_point(bearing, "reverse", curves, load_N=1000.0)


def test_identical_sides_give_mirrored_faces_with_the_same_modes(banded):
    bearing, curves = banded
    direct = pad_stability(bearing, rotor_mass_kg=213.0, face="direct", initial=curves)
    reverse = pad_stability(bearing, rotor_mass_kg=213.0, face="reverse", initial=curves)
    assert reverse.operating_point.x_m == pytest.approx(
        bearing.clearance_m - direct.operating_point.x_m, rel=1e-9)
    lam_d = np.sort_complex([m.eigenvalue for m in direct.modes])
    lam_r = np.sort_complex([m.eigenvalue for m in reverse.modes])
    np.testing.assert_allclose(lam_r, lam_d, rtol=1e-6)
    assert direct.least_damped.kind == "collar axial"
