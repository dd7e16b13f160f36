"""The nonlinear model's Hopf point and cycles at a change of stability located on the linear
model along the supply (studies.self_excited.cycles_at_crossing), on a planted family whose
closed forms are known: the Liénard oscillator x'' − (μ + σx² − κx⁴)x' + x = 0 with μ linear in
the supply, so the tables' interpolation is exact and the Hopf point is where μ = 0."""

import numpy as np
import pytest

from support.self_excited import Lienard
from thrustdyn.errors import InputError
from thrustdyn.studies import self_excited
from thrustdyn.studies.self_excited import BaseInputs, LinearCrossing, cycles_at_crossing
from thrustdyn.units import m_to_um

P_C = 1636.0  # [l/min]
SLOPE = 0.01  # μ per l/min, falling with the supply: the static state is stable above P_C
SCALES = {"start_amplitude_m": 1e-3, "amplitude_scale_m": 0.1}  # the cycles' scale, ~1


class _PlantedModel(Lienard):
    """A Liénard oscillator with the collar + pads model's extra members."""

    def films(self, x):
        return np.full((1, np.shape(x)[1]), 1.0)  # the length scale of ℓ₁: the cycles'

    def table_use(self, x):
        return np.zeros(np.shape(x)[1])


def _plant(monkeypatch, sigma, kappa):
    built = []

    def factory(inputs, parameter, **kw):
        def system_at(p):
            built.append(float(p))
            return _PlantedModel(SLOPE * (P_C - p), sigma, kappa)
        return system_at

    monkeypatch.setattr(self_excited, "system_factory", factory)
    return built


def _crossing():
    return LinearCrossing(parameter="flow-l-min", value=P_C + 0.2, tolerance=0.5,
                          frequency_Hz=1 / (2 * np.pi), residual=1e-3, stabilising=True)


def test_supercritical_crossing_cycles_against_the_closed_form_and_time_integration(monkeypatch):
    """σ = −1: ℓ₁ = σ/(2mω₀) = −0.5 (Liénard averaging), stable cycles below P_C of van der
    Pol's rescaled amplitude √μ·(2 + μ²/96); three tables built, one more for the check."""
    built = _plant(monkeypatch, -1.0, 0.0)
    r = cycles_at_crossing(BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0), _crossing(), node_step=25.0,
                           harmonics=9, max_points=40, **SCALES)
    assert r.hopf.criticality == "supercritical"
    assert r.hopf.value == pytest.approx(P_C, abs=1e-6)
    assert r.hopf.first_lyapunov_coefficient == pytest.approx(-0.5, rel=1e-4)
    assert r.node_lyapunov[0] == pytest.approx(-0.5, rel=1e-4) and not r.warnings
    b = r.branch
    mu = SLOPE * (P_C - b.value)
    on = mu > 1e-3
    assert on.sum() >= 3 and np.all(b.value <= P_C + 1e-9)
    np.testing.assert_allclose(b.amplitude_m[on, 0], np.sqrt(mu[on]) * (2 + mu[on]**2 / 96),
                               rtol=1e-4)
    assert np.all(b.stable[on])
    assert r.interpolation["blend_damping_ratio"] == pytest.approx(
        r.interpolation["built_damping_ratio"], abs=1e-10)
    assert r.time_check.amplitude_error < 1e-2 and r.time_check.period_error < 1e-2
    assert sorted(set(built)) == sorted({P_C + 0.2 - 25.0, P_C + 0.2, P_C + 0.2 + 25.0,
                                         r.interpolation["check_value"]})
    record = r.as_record()
    assert record["hopf"]["criticality"] == "supercritical" and record["hysteresis"] == []


def test_subcritical_crossing_gives_the_hysteresis_interval(monkeypatch):
    """σ = 0.2, κ = 0.1: unstable cycles above P_C (where the static state is stable) up to
    the fold of cycles at μ = −σ²/(8κ) = −0.05 (averaging, O(σ)): hysteresis over
    (P_C, P_C + 5) l/min, the large cycles beyond the fold stable."""
    _plant(monkeypatch, 0.2, 0.1)
    r = cycles_at_crossing(BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0), _crossing(), node_step=25.0,
                           harmonics=9, max_points=60, **SCALES)
    assert r.hopf.criticality == "subcritical"
    (lo, hi), = r.branch.hysteresis_intervals
    assert hi == pytest.approx(P_C + 0.05 / SLOPE, rel=2e-5)
    assert lo == pytest.approx(P_C, abs=1e-6)
    assert r.as_record()["hysteresis"] == [[lo, hi]]


def test_crossing_along_shared_tables_is_refused():
    with pytest.raises(InputError, match="shared tables"):
        cycles_at_crossing(BaseInputs(), LinearCrossing("load-kN", 2.0, 0.1, 200.0, 0.0, True),
                           node_step=1.0)


def test_the_stage_row_takes_the_cycles(monkeypatch):
    """LocatedCrossing.with_cycles carries the Hopf point, the branch and the hysteresis."""
    from thrustdyn.studies.rig.stages.limit_cycles import LocatedCrossing

    _plant(monkeypatch, 0.2, 0.1)
    r = cycles_at_crossing(BaseInputs(inlet_layer="film-fraction", flow_l_min=1500.0), _crossing(), node_step=25.0,
                           harmonics=5, max_points=60, **SCALES)
    row = LocatedCrossing(case="c", load_kN=2.0, flow_l_min=P_C + 0.2, tolerance_l_min=0.5,
                          frequency_Hz=0.16, stabilising=True).with_cycles(r)
    assert row.criticality == "subcritical" and row.hopf_flow_l_min == r.hopf.value
    assert row.hysteresis_l_min == r.branch.hysteresis_intervals[0]
    assert row.node_first_lyapunov_coefficient == pytest.approx(0.1, rel=1e-3)  # σ/(2mω₀)
    assert len(row.branch_amplitude_um) == r.branch.n_points
    assert row.max_stable_amplitude_um == pytest.approx(
        m_to_um(r.branch.amplitude_m[r.branch.stable, 0].max()))


def test_interpolation_nodes_and_the_node_step_within_the_tables():
    """Nodes every step from the centre inside the range, the ends kept, none within step/4
    of an end; the step halved until the static state moves by at most half the tables' span
    (a planted table use |x|/span)."""
    from thrustdyn.studies.self_excited import interpolation_nodes, node_step_within_tables

    nodes = interpolation_nodes(1.0, 0.0, 3.1, 1.0)
    np.testing.assert_allclose(nodes, [0.0, 1.0, 2.0, 3.1])
    np.testing.assert_allclose(interpolation_nodes(0.05, 0.0, 1.0, 0.5), [0.0, 0.05, 0.55, 1.0])

    class Tables:
        def table_use(self, x):
            return np.abs(x[0]) / 2e-3

        def gaps(self, x):
            return np.ones((1, np.shape(x)[1]))

    step = node_step_within_tables(Tables(), np.zeros(1), np.array([1e-5]), 500.0)
    assert step == 62.5  # 1e-5·62.5 = 0.625e-3 <= 0.5·2e-3 < 1e-5·125
    assert node_step_within_tables(Lienard(0.0), np.zeros(1), np.ones(1), 7.0) == 7.0
