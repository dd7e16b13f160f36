"""A sensitivity map's period doublings (issue 21, item 5) on the 2-DOF unilateral contact
chain (tests/support/piecewise_linear.TwoMassUnilateral: period-1 unstable between period
doublings near 1.68 and 2.11 rad/s at forcing 0.2): the steps the map brackets from the stored
multipliers hold the doublings located by bisection (solvers.bifurcations.
response_bifurcations, a second method), and the top view draws and names them."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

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
