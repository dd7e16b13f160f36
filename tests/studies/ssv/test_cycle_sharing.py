"""One limit-cycle analysis per bearing, flow and load window: the map's points at other loads
of a flow read the same analysis (its film tables do not depend on the load), started at the
window's low end whatever point asks first; where that end has no static state, at the
point's own load."""

from __future__ import annotations

import dataclasses

import pytest

from thrustdyn.errors import ConvergenceError
from thrustdyn.studies.self_excited import BaseInputs
from thrustdyn.studies.ssv import point


@pytest.fixture
def calls(monkeypatch):
    seen = []

    def fake(inputs, parameter, lo, hi, **knobs):
        seen.append((inputs.load_kN, parameter, lo, hi))
        if inputs.load_kN == 0.0 and inputs.flow_l_min == 900.0:
            raise ConvergenceError("static state", 1.0, 1e-9, 3, "no film at 0 kN")
        return ("analysis", inputs.load_kN, lo, hi)

    import thrustdyn.studies.self_excited as se

    monkeypatch.setattr(se, "self_excited_analysis", fake)
    monkeypatch.setattr(point, "_CYCLES", {})
    return seen


def test_points_of_one_flow_share_the_analysis_started_at_the_window_end(calls):
    options = point.SsvOptions()
    base = BaseInputs(flow_l_min=1500.0)
    a = point.cycle_analysis(dataclasses.replace(base, load_kN=2.0), (0.0, 10.0), options)
    b = point.cycle_analysis(dataclasses.replace(base, load_kN=7.0), (0.0, 10.0), options)
    assert a is b and a == ("analysis", 0.0, 0.0, 10.0)
    assert calls == [(0.0, "load-kN", 0.0, 10.0)]
    other = point.cycle_analysis(dataclasses.replace(base, load_kN=2.0, flow_l_min=1600.0),
                                 (0.0, 10.0), options)
    assert other is not a and len(calls) == 2


def test_without_a_static_state_at_the_window_end_the_point_starts_it(calls):
    options = point.SsvOptions()
    base = BaseInputs(flow_l_min=900.0)
    r = point.cycle_analysis(dataclasses.replace(base, load_kN=3.0), (0.0, 10.0), options)
    assert r == ("analysis", 3.0, 0.0, 10.0)
    assert [c[0] for c in calls] == [0.0, 3.0]
    point.cycle_analysis(dataclasses.replace(base, load_kN=4.0), (0.0, 10.0), options)
    assert [c[0] for c in calls] == [0.0, 3.0, 4.0]  # the failed end is not retried
