"""Collar tilting stiffness from the bearing layer in the lateral model (Tables 4-6 chain)."""

import numpy as np
import pytest

from thrustdyn.case import build_bearing
from thrustdyn.parameter_sets import TABLE4
from thrustdyn.studies.table4_tilting import table4_study_tilting_stiffness, table4_tilting_effects

bearing = pytest.importorskip("thrustdyn.bearing")
from thrustdyn.pad.options import PadSolverOptions  # noqa: E402

# isothermal small grid: the chain is tested, not the converged value of the stiffness
FAST = PadSolverOptions(n_r=9, n_theta=11, thermal=False)


def test_study_stiffness_follows_installed_bearings():
    both, only2, _, only1 = (table4_study_tilting_stiffness(s, FAST) for s in TABLE4.values())
    assert all(s is not None for s in both)
    assert only2[0] is None and only2[1] is not None
    assert only1[0] is not None and only1[1] is None
    for s in (*both, only2[1], only1[0]):
        assert s.total_Nm_rad > 0
        assert s.total_Nm_rad == pytest.approx(s.direct_Nm_rad + s.reverse_Nm_rad)
        # zero load, identical sides: the collar sits mid-float, both sides alike
        assert s.x_m == pytest.approx(0.5 * (s.direct_film_m + s.reverse_film_m))
        assert s.direct_Nm_rad == pytest.approx(s.reverse_Nm_rad, rel=1e-9)
    # a smaller float (260 vs 600 µm) means thinner films and a stiffer collar
    assert both[1].total_Nm_rad > only2[1].total_Nm_rad


def test_table4_study_raises_bending_frequencies():
    study = table4_tilting_effects(pad_options=FAST)
    ds = study.to_dataset()
    assert ds.sizes["study"] == 4 and ds["tilting_stiffness"].attrs["units"] == "N*m/rad"
    with_k, without = ds["frequency_with_tilting"].values, ds["frequency_without_tilting"].values
    assert np.all(with_k[:, :2] > without[:, :2])
    # study 4 runs at 9000 rpm: less gyroscopic split of the first pair than at 14000 rpm
    split = without[:, 1] - without[:, 0]
    assert split[3] < split[0]


def test_mid_float_shortcut_matches_zero_load_equilibrium():
    """x = cl/2 used for identical sides at zero load equals the curve-based equilibrium."""
    b = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
                      inlet_temperature_C=55, pad_options=FAST)
    eq = bearing.zero_load_equilibrium(bearing.compute_curves(b, n_positions=21, workers=1, use_cache=False))
    assert eq.x_m == pytest.approx(0.5 * b.clearance_m, rel=1e-4)
