"""A sensitivity map's period doublings (issue 21, item 5) on the 2-DOF unilateral contact
chain (tests/support/piecewise_linear.TwoMassUnilateral: period-1 unstable between period
doublings near 1.68 and 2.11 rad/s at forcing 0.2): the steps the map brackets from the stored
multipliers hold the doublings located by bisection (solvers.bifurcations.
response_bifurcations, a second method), and the top view draws and names them."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from support.piecewise_linear import TwoMassUnilateral  # noqa: E402
from thrustdyn.solvers.bifurcations import bracketed_crossings, response_bifurcations  # noqa: E402
from thrustdyn.solvers.continuation import frequency_response  # noqa: E402
from thrustdyn.studies.waterfall_results import assemble_map  # noqa: E402
from thrustdyn.units import rad_s_to_hz  # noqa: E402


def test_map_doublings_bracket_the_located_ones_and_are_drawn():
    from support.figure_text import figure_text_problems
    from thrustdyn.plots.waterfall import plot_top_view

    datasets, located = [], []
    for P in (0.2, 0.05):  # 0.05: no contact, no doubling
        s = TwoMassUnilateral(P=P, c=(0.1, 0.1), contact_width=0.02)
        r = frequency_response(s, (1.4, 2.6), harmonics=10, ds_max=0.1)
        ds = r.to_dataset()
        ds["natural_frequency"] = ("mode", np.array([0.2, 0.4]))
        datasets.append(ds)
        located.append(sorted(rad_s_to_hz(b.excitation_frequency_rad_s)
                              for b in response_bifurcations(s, r)
                              if b.kind == "period-doubling"))
    smap = assemble_map(datasets, "forcing", [0.2, 0.05], "N",
                        np.linspace(rad_s_to_hz(1.4), rad_s_to_hz(2.6), 41), None, 0, 10)
    found = smap.period_doublings
    assert len(located[0]) == 2 and located[1] == [] and found[1] == ()
    assert len(found[0]) == 2
    f = rad_s_to_hz(datasets[0]["omega"].values)
    for (fd, _), fl in zip(sorted(found[0]), located[0]):  # the bracketing step holds it
        step = max(abs(np.diff(f)).max(), 1e-12)
        assert abs(fd - fl) <= step
    fig = plot_top_view(smap, title="doublings")
    fig.canvas.draw()
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("period-2 branch born" in t for t in labels)
    assert figure_text_problems(fig) == []
    plt.close(fig)


def test_bracketed_crossings_kinds():
    inside, pd, fold = 0.5, -1.2, 1.3
    mu = np.array([[inside, 0.1], [pd, 0.1], [pd, 0.1], [inside, 0.1], [fold, 0.1],
                   [0.9 * np.exp(2j), 0.1], [1.1 * np.exp(2j), 0.1]])
    assert bracketed_crossings(mu) == [(0, "period-doubling"), (2, "period-doubling"),
                                      (3, "fold"), (4, "fold"), (5, "neimark-sacker")]


@pytest.mark.slow
def test_map_point_follows_the_period_two_branch_and_the_figures_name_it():
    """The period-2 branch a map point keeps (waterfall._with_period2_branches) against time
    integration through the contact (a second method): started on the unstable period-1
    orbit inside the window, the motion settles on period 2 with the amplitude of the map's
    stable period-2 point at that frequency; the waterfall and its top view draw the branch
    and name it."""
    from support.figure_text import figure_text_problems
    from thrustdyn.plots.waterfall import plot_top_view, plot_waterfall_3d
    from thrustdyn.solvers.event_integration import integrate_with_events
    from thrustdyn.solvers.fourier import FourierBasis
    from thrustdyn.solvers.steady_state import classify_poincare_set
    from thrustdyn.studies.waterfall import _with_period2_branches

    s = TwoMassUnilateral(P=0.2, c=(0.1, 0.1), contact_width=0.02)
    r = frequency_response(s, (1.4, 2.6), harmonics=10, ds_max=0.1)
    ds = _with_period2_branches(r.to_dataset(), s, r, 0)
    ds["natural_frequency"] = ("mode", np.array([0.2, 0.4]))
    smap = assemble_map([ds], "forcing", [0.2], "N",
                        np.linspace(rad_s_to_hz(1.4), rad_s_to_hz(2.6), 41), None, 0, 10)
    (branches,) = smap.period2_branches
    assert len(branches) == 1  # one loop between the two doublings, followed once
    label, f2, a2, st2 = branches[0]
    assert "period-2 branch from" in label and st2.any() and (~st2).any()
    W = 1.9
    Wst = 2 * np.pi * f2[st2]
    j = int(np.argmin(np.abs(Wst - W)))
    W = float(Wst[j])
    a_map = a2[st2][j]
    # time integration from the period-1 orbit at W (unstable there), slightly perturbed
    i = int(np.argmin(np.abs(r.omega_rad_s - W) + 1e9 * np.asarray(r.is_fold)))
    b = FourierBasis(10, 160)
    E0 = b.matrix(np.array([0.0]))
    C = r.coefficients_m[i]
    x1, v1 = (E0 @ C)[0] + [1e-3, 0.0], r.omega_rad_s[i] * (E0 @ (b.D @ C))[0]
    T = 2 * np.pi / r.omega_rad_s[i]
    per = 32
    t = np.arange(260 * per, 300 * per) * T / per
    ti = integrate_with_events(s, (0.0, 300 * T), x1, v1, s.band_edges, r.omega_rad_s[i],
                               t_eval_s=t, rtol=1e-9, atol=1e-12)
    section = np.c_[ti.x_m.T, ti.v_m_s.T][::per]
    state = classify_poincare_set(section, 4, tol=1e-5)
    assert (state.kind, state.period) == ("periodic", 2)
    x = ti.x_m[0, -2 * per:]
    assert (x.max() - x.min()) / 2 == pytest.approx(a_map, rel=2e-2)
    for plot in (plot_waterfall_3d, plot_top_view):
        fig = plot(smap, title="period-2 branches")
        fig.canvas.draw()
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        assert any(t.startswith("period-2 branch, stable") for t in labels), labels
        assert figure_text_problems(fig) == []
        plt.close(fig)
