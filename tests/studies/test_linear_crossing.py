"""linear_stability_crossing on a stand-in for the linear model (ζ(p) in closed form): the root
to its tolerance, the direction, a jump of ζ as a ConvergenceError with its residual (never a
crossing), and the bad inputs."""

from types import SimpleNamespace

import pytest

from thrustdyn.errors import ConvergenceError, InputError
from thrustdyn.studies import self_excited
from thrustdyn.studies.self_excited import BaseInputs, linear_stability_crossing

BASE = BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0)


def _fake(zeta):
    def build(inputs):
        p = inputs.flow_l_min
        mode = SimpleNamespace(damping_ratio=zeta(p), damped_frequency_Hz=200.0 + 0.01 * p)
        return None, SimpleNamespace(least_damped=mode)
    return build


def test_the_crossing_is_the_root_of_zeta(monkeypatch):
    # ζ = 0.02·tanh((p − 1637.04)/40): the root in closed form, stabilising
    import math

    monkeypatch.setattr(self_excited, "build",
                        _fake(lambda p: 0.02 * math.tanh((p - 1637.04) / 40.0)))
    c = linear_stability_crossing(BASE, "flow-l-min", 1600.0, 1700.0, tol=1e-3)
    assert abs(c.value - 1637.04) <= 1e-3
    assert c.stabilising and c.residual < 1e-6
    assert c.frequency_Hz == pytest.approx(200.0 + 0.01 * c.value)
    monkeypatch.setattr(self_excited, "build", _fake(lambda p: 1637.04 - p))
    assert not linear_stability_crossing(BASE, "flow-l-min", 1600.0, 1700.0, tol=1e-3).stabilising


def test_a_jump_is_a_convergence_error_with_its_residual(monkeypatch):
    monkeypatch.setattr(self_excited, "build", _fake(lambda p: -0.1 if p < 1650.0 else 0.05))
    with pytest.raises(ConvergenceError, match="jumps") as info:
        linear_stability_crossing(BASE, "flow-l-min", 1600.0, 1700.0, tol=1e-3)
    assert info.value.residual >= 0.05


def test_bad_inputs(monkeypatch):
    monkeypatch.setattr(self_excited, "build", _fake(lambda p: p - 1650.0))
    with pytest.raises(InputError, match="one sign"):
        linear_stability_crossing(BASE, "flow-l-min", 1660.0, 1700.0, tol=1e-3)
    with pytest.raises(InputError, match="tol"):
        linear_stability_crossing(BASE, "flow-l-min", 1600.0, 1700.0, tol=0.0)
    with pytest.raises(InputError, match="parameter"):
        linear_stability_crossing(BASE, "mass-kg", 1600.0, 1700.0, tol=1.0)
    with pytest.raises(InputError, match="flow-l-min"):
        linear_stability_crossing(BASE, "flow-l-min", 1700.0, 1600.0, tol=1.0)
