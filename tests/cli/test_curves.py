"""`thrustdyn curves`: JSON on stdout only, NetCDF + figures with --out, families, bad input."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from thrustdyn.case import build_bearing
from thrustdyn.cli.main import app
from thrustdyn.netcdf import load_dataset

runner = CliRunner()


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("THRUSTDYN_CACHE_DIR", str(tmp_path / "cache"))


def test_curves_json_reports_equilibrium_and_tilting_stiffness():
    """Isoviscous free-tilt pads: W ∝ 1/h² exactly, so at the centre k = 2·(2W_side/h); the
    tilting stiffness of free pads is K = ½·r_p²·k (sum over the pivots, both sides); the
    damping is that of the pads solved at h = cl/2."""
    from thrustdyn.bearing.side_curve import side_tasks, solve_side_point
    from thrustdyn.pad import PadSolverOptions

    result = runner.invoke(app, ["curves", "--bearing", "decamillo-2", "--clearance-um", "600",
                                 "--speed-rpm", "14000", "--inlet-C", "55", "--isothermal",
                                 "--positions", "11", "--workers", "1", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    (point,) = data["points"]
    eq = point["zero_load_equilibrium"]
    assert eq["x_um"] == pytest.approx(300.0, rel=1e-6)  # identical sides balance mid-float
    assert eq["direct_load_N"] == pytest.approx(eq["reverse_load_N"], rel=1e-9)
    h = 300e-6
    assert eq["stiffness_N_m"] == pytest.approx(4 * eq["direct_load_N"] / h, rel=1e-4)
    bearing = build_bearing("decamillo-2", clearance_um=600, speed_rpm=14000,
                            inlet_temperature_C=55,
                            pad_options=PadSolverOptions(thermal=False))
    (task,) = side_tasks(bearing, bearing.direct, [h], True)
    w_pad, _, c_free_pad = solve_side_point(task)[:3]
    n = bearing.direct.n_pads
    assert eq["direct_load_N"] == pytest.approx(n * w_pad, rel=1e-9)
    assert eq["damping_N_s_m"] == pytest.approx(2 * n * c_free_pad, rel=1e-6)
    tilt = point["tilting_stiffness"]
    assert tilt["x_um"] == pytest.approx(eq["x_um"])
    assert tilt["total_Nm_rad"] == pytest.approx(tilt["direct_Nm_rad"] + tilt["reverse_Nm_rad"])
    assert tilt["direct_Nm_rad"] > 0
    r_p = bearing.direct.pivot_radius_m
    assert tilt["total_Nm_rad"] == pytest.approx(0.5 * r_p**2 * eq["stiffness_N_m"], rel=2e-3)


@pytest.mark.parametrize("option, values, varied", [
    ("--clearance-um", "260,600", "clearance_um"),   # paper Fig. 15
    ("--inlet-C", "40,55,70", "inlet_temperature_C"),            # Fig. 17
    ("--speed-rpm", "6000,15000", "speed_rpm"),      # Fig. 19
])
def test_curves_family_writes_netcdf_and_figures(tmp_path, option, values, varied):
    from thrustdyn.bearing import BearingCurves

    out = tmp_path / "out"
    result = runner.invoke(app, ["curves", option, values, "--isothermal", "--positions", "9",
                                 "--workers", "1", "--no-tilting", "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    points = json.loads(result.stdout)["points"]
    expected = [float(v) for v in values.split(",")]
    assert [point[varied] for point in points] == expected
    files = sorted(p.name for p in out.iterdir())
    assert {"forces.png", "damping.png", "stiffness.png"} <= set(files)
    assert all((out / name).stat().st_size > 10_000 for name in ("forces.png", "damping.png"))
    nc = [f for f in files if f.endswith(".nc")]
    assert len(nc) == len(expected)
    for point in points:
        ds = load_dataset(point["netcdf"])
        assert all("units" in ds[name].attrs for name in ds.variables)
        assert ds["force_N"].attrs["units"] == "N" and "inputs" in ds.attrs
        curves = BearingCurves.from_dataset(ds)
        assert curves.inputs["clearance_m"] == pytest.approx(point["clearance_um"] * 1e-6)
        assert curves.inputs["speed_rad_s"] == pytest.approx(point["speed_rpm"] * np.pi / 30)
        assert curves.inputs["inlet_temperature_K"] == pytest.approx(point["inlet_temperature_C"] + 273.15)
        x0 = point["zero_load_equilibrium"]["x_um"] * 1e-6
        assert float(curves.stiffness(x0)) == pytest.approx(
            point["zero_load_equilibrium"]["stiffness_N_m"], rel=1e-9)


def _synthetic_family():
    from thrustdyn.bearing import BearingCurves, SideTable, position_grid

    family = []
    for scale in (1.0, 2.0, 3.0):
        x = position_grid(260e-6, 21, 8e-6)
        w, c = scale * 1e3 * (1e-4 / x) ** 2, scale * 1e5 * (1e-4 / x) ** 3
        side = SideTable(position_m=x, film_m=x, load_N=w, damping_N_s_m=c,
                         damping_frozen_N_s_m=c, damping_free_N_s_m=c, h_min_m=0.5 * x,
                         p_max_Pa=np.full_like(x, 1e6), T_max_K=np.full_like(x, 330.0), n_pads=8)
        family.append(BearingCurves(clearance_m=260e-6, direct=side, reverse=side, position_m=x))
    return family


def test_figures_have_the_papers_form():
    """Fig. 10/15/17/19: (a) both sides' loads, (b) the net force, one colour per family member;
    Fig. 11: damping vs position (total and per side)."""
    import matplotlib.pyplot as plt

    from thrustdyn.plots.bearing_curves import plot_damping, plot_forces, plot_stiffness

    family = _synthetic_family()
    labels = ["T_in = 40 °C", "T_in = 55 °C", "T_in = 70 °C"]
    fig = plot_forces(family, labels, "family")
    ax_a, ax_b = fig.axes[:2]
    drawn = [line for line in ax_a.get_lines() if len(line.get_xdata())]
    assert len(drawn) == 2 * len(family)  # direct and reverse per member
    # (a)'s legend names the two line styles once, (b)'s the members' colours
    assert [t.get_text() for t in ax_a.get_legend().get_texts()] == ["direct side",
                                                                      "reverse side"]
    net = [line for line in ax_b.get_lines() if line.get_label() in labels]
    assert len(net) == len(family)
    x_um, f_kN = net[0].get_data()
    np.testing.assert_allclose(f_kN, family[0].force(np.asarray(x_um) * 1e-6)[0] * 1e-3,
                               rtol=1e-9, atol=1e-9)
    assert f_kN[0] > 0 > f_kN[-1]  # + towards the reverse side near the direct pads
    assert {t.get_text() for t in ax_b.get_legend().get_texts()} == set(labels)
    fig_c = plot_damping(family, labels)
    assert len(fig_c.axes[0].get_lines()) == 3 * len(family)
    fig_k = plot_stiffness(family[0])
    assert len(fig_k.axes[0].get_lines()) == 1
    for f in (fig, fig_c, fig_k):
        plt.close(f)


@pytest.mark.parametrize("args", [["--clearance-um", "-5"], ["--clearance-um", "0"],
                                  ["--clearance-um", "nan"], ["--clearance-um", "abc"],
                                  ["--tilt-mode", "sometimes"], ["--bearing", "nonesuch"],
                                  ["--speed-rpm", "0"], ["--edge-fraction", "0.7"],
                                  ["--clearance-um", "260,,600"], ["--clearance-um", ","]])
def test_curves_bad_input_is_one_line_error(args):
    result = runner.invoke(app, ["curves", "--isothermal", "--positions", "9", "--workers", "1",
                                 "--no-tilting", *args])
    assert result.exit_code == 2
    assert "error:" in result.output and "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) == 1
