"""The limit cycle at an unstable point whose Hopf point lies along the flow (issue 23): the
search along the load finds none, so the change of stability is located along the flow about
the point, and (without the time integration) the cycle is reported "not located" with it,
never absent.

Checked against the limit_cycles stage's located crossing at the same point with the same
film-fraction inlet (bearing #2, 600 µm, 2 kN, directed: 1636.45 l/min in tools/reference-run
as written at 2b4400d, bracketed there between its grid supplies 1600 and 1700 l/min, here
from the neighbourhood [1125, 1875] l/min: a different bracket, the same root to the two
tolerances; the stage now takes the case's uniform layer, 1635.83 l/min)."""

from __future__ import annotations

import pytest

from thrustdyn.studies.self_excited import BaseInputs
from thrustdyn.studies.ssv.point import SsvOptions, unstable_point_cycle


def test_the_change_of_stability_along_the_flow_is_located_about_the_point():
    inputs = BaseInputs(bearing="decamillo-2", clearance_um=600.0, flow_l_min=1500.0,
                        inlet_layer="film-fraction", load_kN=2.0, lubrication="directed")
    m = unstable_point_cycle(inputs, "bearing-2", SsvOptions(cycle_time_integration=False),
                             ("given",), "no Hopf point along the load")
    assert not m.present and m.reason.startswith("not located")
    crossing = m.details["flow_crossing"]
    assert crossing["stabilising"] and crossing["value"] == pytest.approx(1636.45, abs=1.0)
    assert 195.0 < crossing["frequency_Hz"] < 210.0
    assert "[1125, 1875] l/min" in m.reason and m.evidence == ("given",)


def test_without_a_supply_to_vary_it_says_so():
    inputs = BaseInputs(bearing="decamillo-2", clearance_um=600.0, flow_l_min=None)
    m = unstable_point_cycle(inputs, "bearing-2", SsvOptions(cycle_time_integration=False),
                             (), "no Hopf point")
    assert m.reason.startswith("not located") and "no oil supply to vary" in m.reason
