"""The Table 8 transient of the rig case with the default LSODA (analytic Jacobian, loader
housing from the laws' tabulated inverse, every side curve in one vectorised pass) against the
previous default, the explicit DOP853 with the same rtol: within 1e-3 of the peak-to-peak
envelope (issue 14)."""

import numpy as np
import pytest

from thrustdyn.case import load_case
from thrustdyn.studies.rig.points import transient_point
from thrustdyn.studies.rig.settings import TransientSettings


def test_rig_transient_lsoda_matches_dop853(tmp_path):
    case = load_case("decamillo-rig")
    law = dict(lead_s=0.01, ramp_up_s=0.05, hold_s=0.02, ramp_down_s=0.05, tail_s=0.01)
    runs = {m: transient_point(155.7, case=case, n_positions=41, cache_dir=str(tmp_path),
                               settings=TransientSettings(method=m, **law))
            for m in ("DOP853", "LSODA")}
    old, new = runs["DOP853"], runs["LSODA"]
    envelope = float(old["peak_to_peak"].max())
    assert envelope > 1e-7
    assert np.max(np.abs(new["x"].values - old["x"].values)) <= 1e-3 * envelope
    assert np.max(np.abs(new["peak_to_peak"].values - old["peak_to_peak"].values)) <= (
        1e-3 * envelope)
    assert new.attrs["n_rhs"] < old.attrs["n_rhs"]
