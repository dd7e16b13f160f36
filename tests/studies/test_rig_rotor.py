"""The rig rotor (parameter set + builder), its journal-stiffness calibration study, the collar
tilting effect and the Table 4 studies."""

import numpy as np
import pytest

from thrustdyn.case import build_rig_rotor, collar_width_m, rig_nodes_for
from thrustdyn.errors import InputError
from thrustdyn.models.lateral import campbell_diagram, modal_analysis
from thrustdyn.parameter_sets import RIG_ROTOR, TABLE4, get_table4_study
from thrustdyn.studies.rig_calibration import calibrate_rig_journal_stiffness
from thrustdyn.studies.table4_tilting import tilting_effect

TARGETS_HZ = np.array(RIG_ROTOR["table6_targets_Hz"])
SPEED_RPM = RIG_ROTOR["calibration_speed_rpm"]


def test_rig_mass_and_geometry():
    rotor = build_rig_rotor()
    assert rotor.mass_kg == pytest.approx(213.0, rel=1e-12)  # Table 2, closed by collar width
    assert rotor.length_m == pytest.approx(1.7, rel=1e-12)
    nodes = rig_nodes_for(rotor.node_positions_m)
    np.testing.assert_allclose(rotor.node_positions_m[list(nodes.collars)], (0.3, 1.4))  # A4
    np.testing.assert_allclose(rotor.node_positions_m[list(nodes.journals)], (0.15, 1.55))  # A3
    width = collar_width_m()
    assert 0.03 < width < 0.1  # a plausible collar (documented assumption A5)
    disk = rotor.disks[0]
    assert disk.mass_kg == pytest.approx((213.0 - 7850 * np.pi / 4 * 0.122**2 * 1.7) / 2)


def test_calibrated_journal_stiffness_is_the_calibration_result():
    """The stored constant is what the least-squares calibration gives (to 0.1 %), and the
    model lands within 3 % of each Table 6 value (A6)."""
    cal = calibrate_rig_journal_stiffness()
    assert cal.stiffness_N_m == pytest.approx(RIG_ROTOR["calibrated_journal_stiffness_N_m"],
                                              rel=1e-3)
    assert np.all(np.abs(cal.relative_residual) < 0.03)
    assert cal.rms_relative_residual < 0.025
    modes = modal_analysis(build_rig_rotor(), SPEED_RPM, 2)
    assert modes.whirl == ("backward", "forward")  # the pair the targets are matched to
    np.testing.assert_allclose(modes.frequency_Hz, cal.model_Hz, rtol=1e-3)
    np.testing.assert_allclose(cal.relative_residual,
                               np.array(cal.model_Hz) / TARGETS_HZ - 1, rtol=1e-12)

    # "as well as the model allows": a 2 % stiffer or softer support fits worse
    def rms(k):
        f = modal_analysis(build_rig_rotor(k), SPEED_RPM, 2).frequency_Hz
        return float(np.sqrt(np.mean((f / TARGETS_HZ - 1) ** 2)))

    assert rms(cal.stiffness_N_m) == pytest.approx(cal.rms_relative_residual, rel=1e-9)
    assert rms(1.02 * cal.stiffness_N_m) > cal.rms_relative_residual
    assert rms(cal.stiffness_N_m / 1.02) > cal.rms_relative_residual


def test_rig_modes_converge_with_mesh():
    """Default mesh (≤ 100 mm elements) within 0.05 % of a 4× finer one for the first 4 modes."""
    coarse = modal_analysis(build_rig_rotor(max_element_m=0.1), 14000.0, 4).frequency_Hz
    fine = modal_analysis(build_rig_rotor(max_element_m=0.025), 14000.0, 4).frequency_Hz
    np.testing.assert_allclose(coarse, fine, rtol=5e-4)


def test_rig_campbell_dataset():
    camp = campbell_diagram(build_rig_rotor())
    ds = camp.to_dataset()
    assert ds.sizes == {"speed": 31, "mode": 12}
    assert ds["speed"].values[0] == 6000.0 and ds["speed"].values[-1] == 15000.0
    np.testing.assert_allclose(ds["one_x"].values, ds["speed"].values / 60.0)
    f = camp.frequency_Hz
    assert np.all(np.diff(f[:, 1]) > 0) and np.all(np.diff(f[:, 0]) < 0)  # first pair FW/BW


def test_tilting_stiffness_raises_first_bending_modes():
    """Collar springs raise the first pair (collars tilt in it); zero springs change nothing."""
    none = tilting_effect((0.0, 0.0))
    np.testing.assert_allclose(none.frequency_with_Hz, none.frequency_without_Hz, rtol=1e-12)
    weak, strong = tilting_effect((1e5, 1e5)), tilting_effect((1e6, 1e6))
    assert np.all(weak.increase_percent[:2] > 0.5)
    assert np.all(strong.increase_percent[:2] > weak.increase_percent[:2])
    one = tilting_effect((1e6, 0.0))  # one bearing only: between none and both
    assert np.all(one.frequency_with_Hz[:2] > none.frequency_with_Hz[:2])
    assert np.all(one.frequency_with_Hz[:2] < strong.frequency_with_Hz[:2])
    ds = strong.to_dataset()
    assert ds["tilting_stiffness"].attrs["units"] == "N*m/rad"


def test_table4_studies():
    studies = list(TABLE4.values())
    assert [s.speed_rpm for s in studies] == [14000.0, 14000.0, 14000.0, 9000.0]
    assert [s.installed for s in studies] == [(True, True), (False, True), (False, True),
                                              (True, False)]
    assert get_table4_study("1") is studies[0] and get_table4_study("shaft-speed") is studies[3]
    with pytest.raises(InputError):
        get_table4_study("no such study")


@pytest.mark.parametrize("bad", [(-1.0, 0.0), (1.0,), (np.nan, 1.0)])
def test_bad_tilting_input(bad):
    with pytest.raises(InputError):
        tilting_effect(bad)
    with pytest.raises(InputError):
        build_rig_rotor(tilting_stiffness_Nm_rad=bad)


def test_bad_rig_input():
    with pytest.raises(InputError):
        build_rig_rotor(journal_stiffness_N_m=0.0)
    with pytest.raises(InputError):
        build_rig_rotor(max_element_m=-0.1)
