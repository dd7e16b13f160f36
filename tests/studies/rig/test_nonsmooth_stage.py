"""The nonsmooth stage's parts (issue 21, item 7) on a hand-made result: the dataset's
coordinates and units, the four figures the sections reference, the windows and findings read
from the regime codes, the regime of located bifurcations."""

from __future__ import annotations

from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from thrustdyn.errors import InputError  # noqa: E402
from thrustdyn.plots.rig_stages import STAGE_FIGURES  # noqa: E402
from thrustdyn.studies.rig.sections import STAGE_SECTIONS  # noqa: E402
from thrustdyn.solvers.steady_state import SpectralLine, SteadyState  # noqa: E402
from thrustdyn.studies.collar_motion import CollarSteadyState  # noqa: E402
from thrustdyn.studies.rig.stages.nonsmooth import (  # noqa: E402
    LIFT_OFF_LYAPUNOV_MAX_PERIODS, ORIGINS, REGIMES, LiftOffMotion, NonsmoothData,
    _no_response_motion, _regime_of, _unresolved_motion, regime_of_steady_state,
)

FLOWS, LOADS, HEIGHTS = (166.6, 1500.0), (0.5, 10.0), (1.0, 10.0)
ARR = ("directed", "flooded-housing")


def _data():
    grid = np.linspace(60.0, 270.0, 5)
    shape = (1, 2, 2, 2)
    regime = np.ones(shape, int)
    regime[0, 0, 0, 0] = REGIMES.index("lifts off the stop")
    regime[0, 0, 1, 1] = REGIMES.index("period-doubling")
    regime[0, 0, 1, 0] = REGIMES.index("no response")
    pd = np.full(shape, np.nan)
    pd[0, 0, 1, 1] = 180.0
    env = np.full(shape + (5,), np.nan)
    env[0, :, :, 1] = [0.1, 0.2, 0.5, 0.2, 0.1]
    bshape = (1, 2, 2, 2)
    bb_f = np.full(bshape + (2,), np.nan)
    bb_f[0, 0, 0, 0] = [400.0, 160.0]
    bb_a = np.full(bshape + (2,), np.nan)
    bb_a[0, 0, 0, 0] = [0.6, 5.5]
    p2 = np.full(shape + (5,), np.nan)
    p2[0, 0, 1, 1, 2:4] = [0.7, 0.4]  # a period-2 branch between two doublings
    ro = np.full(bshape + (2,), np.nan)
    ro[0, 1, :, :, 0] = 500.0
    ro[0, 1, :, :, 1] = 1e-4
    return NonsmoothData(
        cases=("axial load",), bearings=("axial load: bearing-2",), flows_l_min=FLOWS,
        arrangements=ARR, loads_kN=LOADS, heights_um=HEIGHTS, frequency_Hz=grid,
        excitation_N=700.0, runout_um=5.0, regime=regime, stable_um=env, unstable_um=env * np.nan,
        peak_um=np.full(shape, 0.5), peak_frequency_Hz=np.full(shape, 165.0),
        min_film_um=np.full(shape, 30.0), doubling_Hz=pd, neimark_sacker_Hz=np.full(shape, np.nan),
        second_frequency_Hz=np.full(shape, np.nan),
        band_edge_load_kN=np.full((1, 2, 2), 7.0), backbone_frequency_Hz=bb_f,
        backbone_amplitude_um=bb_a, runout_force_N=ro, runout_moment_Nm=ro,
        runout_response_um=ro * 1e-4, runout_frequency_Hz=np.array([[233.3, 1400.0]]),
        failures=(), cpu_seconds=1.0, period2_stable_um=p2, period2_unstable_um=p2 * np.nan,
        lift_off=(LiftOffMotion(0, 0, 166.6, 0.5, CollarSteadyState(
            165.0, SteadyState("chaotic", 0, 55.0, 1.0, 2.0,
                               (SpectralLine(200.1, 2.3e-4, "other"),), (50.0, 60.0), True,
                               lyapunov_intervals=40, lyapunov_lead_in_intervals=40,
                               lyapunov_check=52.0, lyapunov_standard_error=4.0),
            2.3e-4, 3e-4, 0.75, 4.8)),
                  LiftOffMotion(0, 0, 1500.0, 0.5, CollarSteadyState(
                      120.0, SteadyState("periodic", 1, np.nan, 120.0, 120.0,
                                         (SpectralLine(120.0, 1e-6, "harmonic"),)),
                      1e-6, 1.2e-4, 0.0, 0.0), ORIGINS[1])),
        runout_on_stop=np.zeros(bshape, bool),
        liouville_gap=np.where(regime == REGIMES.index("period-doubling"), 40.0, 1e-13))


def test_dataset_windows_and_findings():
    d = _data()
    ds = d.to_dataset()
    assert ds["amplitude_max_stable"].attrs["units"] == "um" and list(ds["flow"].values) == list(FLOWS)
    assert ds["regime"].attrs["flag_meanings"].split()[5] == "lifts_off_the_stop"
    w = d.windows()["axial load"]["directed"]
    assert w == {"period-doubling": [[10.0, 1500.0]], "lifts off the stop": [[0.5, 166.6]],
                 "no response": [[0.5, 1500.0]]}
    found = d.findings()
    kinds = {f["mechanism"] for f in found}
    assert {"dead-band rattling", "sub-harmonic response", "collar runout"} <= kinds
    chaos = next(f for f in found if f["mechanism"] == "chaotic rattling")
    assert chaos["line_Hz"] == pytest.approx(200.1) and "time integration" in chaos["text"]
    lift = d.lift_off_dataset()
    assert lift["kind"].values.tolist() == ["chaotic", "periodic"]
    assert lift["amplitude"].values[0] == 230.0
    assert lift["origin"].values.tolist() == ["lift-off", "no HB response"]
    nohb = [f for f in found if "harmonic balance gives no response" in f["text"]]
    assert len(nohb) == 1 and "1500 l/min 0.5 kN" in nohb[0]["where"]
    assert d.windows()["axial load"]["directed"]["no response"] == [[0.5, 1500.0]]
    assert [r["origin"] for r in d.summary()["lift_off"]] == ["lift-off", "no HB response"]
    # the window λ₁ was taken over, per state (0: periodic, not estimated)
    assert lift["lyapunov_periods"].values.tolist() == [40, 0]
    assert lift["lyapunov_lead_in_periods"].values.tolist() == [40, 0]
    assert lift.attrs["lyapunov_max_periods"] == LIFT_OFF_LYAPUNOV_MAX_PERIODS
    assert [r["lyapunov_periods"] for r in d.summary()["lift_off"]] == [40, 0]
    assert "over 40 periods after a lead-in of 40" in chaos["text"]
    # the confirming estimate [1/s] and why a state is not settled ("" otherwise)
    assert lift["lyapunov_check_exponent"].attrs["units"] == "1/s"
    assert lift["lyapunov_check_exponent"].values[0] == 52.0
    assert np.isnan(lift["lyapunov_check_exponent"].values[1])
    assert lift["lyapunov_standard_error"].attrs["units"] == "1/s"
    assert lift["lyapunov_standard_error"].values[0] == 4.0
    assert lift["not_settled_reason"].values.tolist() == ["", ""]
    assert [r["not_settled_reason"] for r in d.summary()["lift_off"]] == ["", ""]
    assert "period2_amplitude_max_stable" in ds and "runout_on_stop" in ds
    assert float(ds["liouville_gap"].max()) == 40.0
    sub = next(f for f in found if f["mechanism"] == "sub-harmonic response")
    assert sub["line_Hz"] == pytest.approx(90.0)  # half the forcing at the doubling
    assert "1 of these 1 points rest on Floquet multipliers off Liouville" in sub["text"]
    assert set(found[0]) == {"case", "line_Hz", "mechanism", "amplitude_um", "where", "text"}


def test_no_response_points_of_a_two_bearing_case_are_not_integrated():
    failures = []
    out = _no_response_motion([(0, 0, 1, 0)], {}, [False], LOADS, FLOWS, 213.0, 700.0,
                              (165.0,), failures)
    assert out == () and len(failures) == 1 and "not one mass on one law" in failures[0]


def test_unresolved_hb_points_are_stored_and_answered_by_time_integration():
    from dataclasses import replace

    d = _data()
    shape = d.regime.shape
    rho = np.full(shape, 1e-12)
    rho[0, 0, 1, 1] = 3e-2
    un = np.zeros(shape, int)
    un[0, 0, 1, 1] = 7
    un[0, 0, 1, 0] = -1
    extra = LiftOffMotion(0, 0, 1500.0, 10.0, CollarSteadyState(
        153.3, SteadyState("periodic", 2, np.nan, 1.0, 1.0,
                           (SpectralLine(76.65, 2e-6, "sub-harmonic"),)), 2e-6, 1e-4, 0.1, 2.0),
        ORIGINS[2])
    d = replace(d, aft_residual=rho, aft_unresolved=un, lift_off=d.lift_off + (extra,))
    ds = d.to_dataset()
    assert int(ds["aft_unresolved_points"].max()) == 7
    assert float(ds["aft_residual"].max()) == pytest.approx(3e-2)
    assert ds["aft_unresolved_points"].attrs["tolerance"] > 0
    assert d.lift_off_dataset()["origin"].values.tolist()[-1] == "HB not resolved"
    text = next(f["text"] for f in d.findings() if f["mechanism"] == "sub-harmonic response"
                and "AFT" in f["text"])
    assert "does not balance between its AFT samples" in text
    assert REGIMES[regime_of_steady_state(extra.result.state)] == "period-k (time integration)"
    assert regime_of_steady_state(SteadyState("periodic", 1)) == REGIMES.index("period-1")
    assert REGIMES[regime_of_steady_state(SteadyState("chaotic", 0))] == \
        "chaotic (time integration)"


class _LinearCollar:
    """m·x'' + c·x' + k·x = A·sin Ωt with the collar at x (a stand-in for a two-bearing case's
    axial system: not one mass on one law, so integrated through the system contract)."""

    n_dof = 1
    mass_matrix = np.array([[2.0]])
    static_force = np.zeros(1)
    excitation = np.array([3.0])

    def internal_force(self, x, v):
        N = np.shape(x)[1]
        return 50.0 * x + 0.8 * v, np.full((1, 1, N), 50.0), np.full((1, 1, N), 0.8)

    def collar_positions(self, u):
        return np.asarray(u, float).reshape(1, -1)[:, :1] + 1e-4


def test_a_two_bearing_case_s_unresolved_point_is_integrated_through_its_system():
    """The worst unresolved point of a case that is not one mass on one law is integrated
    through the system contract (solvers.event_steady_state), started on its orbit: for a
    linear system, periodic of period 1 with the closed-form amplitude A/|k − mΩ² + icΩ|."""
    m, c, k, A, w = 2.0, 0.8, 50.0, 3.0, 4.0
    a, b = np.linalg.solve([[k - m * w**2, c * w], [-c * w, k - m * w**2]], [0.0, A])
    C = np.array([[0.0], [a], [b]])  # x = a·cos Ωt + b·sin Ωt
    failures = []
    (motion,) = _unresolved_motion([(0, 0, 1, 1, _LinearCollar(), w, C, 16, 0.1)], {},
                                   [False], LOADS, FLOWS, 213.0, 700.0, failures)
    assert failures == [] and motion.origin == ORIGINS[2]
    st = motion.result
    assert (st.state.kind, st.state.period) == ("periodic", 1)
    exact = A / abs(k - m * w**2 + 1j * c * w)
    assert st.state.lines[0].kind == "harmonic"
    assert st.state.lines[0].amplitude == pytest.approx(exact, rel=1e-4)
    assert st.amplitude_m == pytest.approx(exact, rel=5e-3)  # the peak between 32 samples
    assert st.mean_m == pytest.approx(1e-4, abs=1e-9)  # the collar map's offset


def test_figures_are_the_ones_the_sections_reference():
    d = _data()
    from support.figure_text import figure_text_problems

    figs = dict(STAGE_FIGURES["nonsmooth"](d))
    for name, fig in figs.items():
        fig.canvas.draw()
        assert figure_text_problems(fig) == [], name
        plt.close(fig)
    sections = STAGE_SECTIONS["nonsmooth"](d, {name: name for name in figs})
    shown = {f for s in sections for f in s["figures"]}
    assert shown == set(figs)


def test_regime_of_located_bifurcations():
    two_pi = 2 * np.pi
    b = [SimpleNamespace(kind="fold", excitation_frequency_rad_s=two_pi * 100.0),
         SimpleNamespace(kind="period-doubling", excitation_frequency_rad_s=two_pi * 200.0),
         SimpleNamespace(kind="period-doubling", excitation_frequency_rad_s=two_pi * 150.0)]
    code, f_pd, f_ns, f_2 = _regime_of(b)
    assert REGIMES[code] == "period-doubling" and f_pd == pytest.approx(150.0)
    assert np.isnan(f_ns) and np.isnan(f_2)
    ns = SimpleNamespace(kind="neimark-sacker", excitation_frequency_rad_s=two_pi * 210.0,
                         second_frequency_Hz=37.0)
    code, _, f_ns, f_2 = _regime_of(b + [ns])
    assert REGIMES[code] == "neimark-sacker" and (f_ns, f_2) == (pytest.approx(210.0), 37.0)
    assert REGIMES[_regime_of(b[:1])[0]] == "period-1"
    assert REGIMES[_regime_of(b[:1], all_stable=False)[0]] == "unstable period-1"
    assert REGIMES[_regime_of(b, all_stable=False)[0]] == "period-doubling"


def test_settings_refuse_a_non_positive_load():
    from thrustdyn.case import load_case
    from thrustdyn.studies.rig.settings import rig_settings

    case = load_case("decamillo-rig").with_fields({"studies": {"nonsmooth": {"load_kN": [0.0]}}})
    with pytest.raises(InputError) as err:
        rig_settings(case)
    assert "nonsmooth" in err.value.field


def test_liouville_gap_is_round_off_for_right_multipliers_and_counts_the_wrong_ones():
    """A damped oscillator (constant damping c, forced below its contact's gap: linear):
    Liouville's formula gives the product of its two multipliers exactly, exp(−c·T/m); the
    harmonic balance's multipliers meet it, and multipliers scaled by 10 each miss it by two
    orders of magnitude."""
    from dataclasses import replace

    from support.piecewise_linear import UnilateralSpring1DOF
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.studies.rig.stages.nonsmooth import liouville_gap

    s = UnilateralSpring1DOF(P=0.02)  # at most 0.2 < gap 0.5: no contact
    r = frequency_response(s, (0.6, 2.4), harmonics=10, ds_max=0.1)
    mu = np.asarray(r.multipliers)
    T = 2 * np.pi / np.asarray(r.omega_rad_s)
    assert np.prod(mu, axis=1).real == pytest.approx(np.exp(-s.c * T / s.m), rel=1e-4)
    assert liouville_gap(s, r) < 1e-4
    wrong = replace(r, multipliers=10 * mu, log_multiplier_moduli=r.log_multiplier_moduli
                    + np.log(10.0))
    assert liouville_gap(s, wrong) == pytest.approx(2.0, abs=1e-4)
    # the Magnus monodromy carries ln det Φ exact for its steps: −c·T/m, and the check is then
    # against it (round-off)
    rm = frequency_response(s, (0.6, 2.4), harmonics=10, ds_max=0.1, stability_method="magnus")
    Tm = 2 * np.pi / np.asarray(rm.omega_rad_s)
    assert rm.log_monodromy_determinant == pytest.approx(-s.c * Tm / s.m, rel=1e-12)
    assert liouville_gap(s, rm) < 1e-12
    assert liouville_gap(s, replace(rm, log_multiplier_moduli=rm.log_multiplier_moduli
                                    + np.log(10.0))) == pytest.approx(2.0, abs=1e-10)


@pytest.mark.slow
@pytest.mark.parametrize("relative", [0.0, 1e-12, -1e-12])
def test_the_unresolved_directed_clearance_cell_is_period_one_under_round_off(relative,
                                                                                 tmp_path):
    """The built-in case's axial clearance study, directed supply at 1500 l/min, 0.2 kN: its
    response does not balance between its AFT samples near 183-204 Hz, and its regime is the
    time integration's at its worst point (the largest check residual). There the orbit
    crosses the law's jump and settles onto period-1 only after about 60-100 periods (a
    slowly contracting approach, λ₁ of -34 to -59 1/s over the window depending on the last
    bits of the start); with the first window alone the cell was "not settled" or period-1 as
    round-off went. With the load moved by ±1e-12 (the whole path: continuation, AFT check,
    the point, the integration), and at each of the three largest-residual points, the
    steady state is period-1 (minutes: the flow stage's curves, cached after the first run)."""
    from thrustdyn.case import case_axial_system, case_with_flow, cases_bearing_laws, load_case
    from thrustdyn.solvers.adaptive_harmonics import resolve_response
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.studies.rig.simulation import RigSimulation
    from thrustdyn.studies.rig.stages.flow import FLOW_POSITIONS
    from thrustdyn.studies.rig.stages.nonsmooth import AFT_REFINED_PER_RESPONSE
    from thrustdyn.units import hz_to_rad_s

    sim = RigSimulation(load_case("decamillo-rig"), tmp_path)
    sc = sim.sweep_case("clearance")
    sc = sc.with_fields({"rotor.static_load_mode": "shaft"}, sc.name)
    case = case_with_flow(sc, 1500.0, None, "directed")
    laws = cases_bearing_laws([case], n_positions=FLOW_POSITIONS)[0]
    W = 0.2 * (1.0 + relative)
    cs = case_axial_system(case, static_load_kN=W, laws=laws)
    exc = sc.excitation
    band = hz_to_rad_s(np.array([exc.frequency_min_Hz, exc.frequency_max_Hz]))
    r = frequency_response(cs.system, tuple(band), harmonics=exc.harmonics, ds_max=0.1)
    res = resolve_response(cs.system, r.omega_rad_s, r.coefficients_m, r.n_samples,
                           max_refined=AFT_REFINED_PER_RESPONSE)
    assert res.unresolved.size > 10
    top = res.unresolved[np.argsort(-res.dense_residual[res.unresolved])][:3]
    points = [(0, 0, 0, 0, cs.system, float(r.omega_rad_s[i]), r.coefficients_m[i],
               r.n_samples, float(res.dense_residual[i])) for i in top]
    failures = []
    motions = _unresolved_motion(points, {(0, 0, 0): laws[next(iter(laws))]}, [True], (W,),
                                 (1500.0,), float(sim.case.rotor.mass_kg),
                                 float(exc.amplitude_N), failures)
    assert failures == [] and len(motions) == 3
    assert [regime_of_steady_state(m.result.state) for m in motions] == \
        [REGIMES.index("period-1")] * 3
