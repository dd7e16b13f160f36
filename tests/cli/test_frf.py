"""`thrustdyn frf` and `thrustdyn transient` on a small, fast case (coarse isothermal pads)."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from thrustdyn.cli.main import app
from thrustdyn.netcdf import load_dataset

from support.small_case import SMALL_RIG_CASE as CASE



@pytest.fixture
def case_file(tmp_path, monkeypatch):
    monkeypatch.setenv("THRUSTDYN_CACHE_DIR", str(tmp_path / "cache"))
    path = tmp_path / "case.toml"
    path.write_text(CASE)
    return path


def _run(args):
    result = CliRunner().invoke(app, args)
    return result


def test_frf_json_and_files(case_file, tmp_path):
    out = tmp_path / "out"
    res = _run(["frf", "--case", str(case_file), "--positions", "9", "--harmonics", "5",
                "--json", "--out", str(out)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    eq, rs = data["equilibrium"], data["response"]
    assert eq["static_load_kN"] == 5.0 and eq["load_mode"] == "loader"
    # linearised natural frequency = √(k/m) of the reported stiffness, also from eig(M⁻¹K)
    f_n = np.sqrt(eq["stiffness_N_m"] / 213.0) / (2 * np.pi)
    assert eq["linear_natural_frequency_Hz"] == pytest.approx(f_n, rel=1e-12)
    assert eq["undamped_natural_frequency_Hz"][0] == pytest.approx(f_n, rel=1e-10)
    assert eq["linear_damping_ratio"] == pytest.approx(
        eq["damping_N_s_m"] / (2 * np.sqrt(eq["stiffness_N_m"] * 213.0)), rel=1e-12)
    assert len(eq["modes"]) >= 1
    assert rs["success"] and rs["peak"]["amplitude_um"] > 0
    assert 60.0 <= rs["peak"]["frequency_Hz"] <= 270.0
    assert isinstance(rs["folds"], list) and isinstance(rs["bistable_intervals_Hz"], list)
    assert isinstance(rs["peak"]["at_range_end"], bool)
    assert 0 < rs["max_highest_harmonic_ratio"] < 1e-2  # H = 5 is converged on these films
    ds = load_dataset(out / "frf.nc")
    assert ds["frequency"].attrs["units"] == "Hz"
    assert float(ds["frequency"].min()) == pytest.approx(60.0)
    assert float(ds["frequency"].max()) == pytest.approx(270.0)
    assert (out / "frf_amplitude.png").stat().st_size > 1000


def test_frf_bad_frequency_range_is_a_clean_error(case_file):
    res = _run(["frf", "--case", str(case_file), "--positions", "9", "--f-min-Hz", "100",
                "--f-max-Hz", "100"])
    assert res.exit_code == 2
    assert "--f-max-Hz" in res.output and "Traceback" not in res.output


def test_frf_unknown_case_is_a_clean_error():
    res = _run(["frf", "--case", "no-such-case"])
    assert res.exit_code == 2 and "case" in res.output


def test_transient_json_netcdf_and_figures(case_file, tmp_path):
    out = tmp_path / "tr"
    res = _run(["transient", "--case", str(case_file), "--positions", "9", "--ramp-up-s", "0.03",
                "--hold-s", "0.03", "--ramp-down-s", "0.03", "--frequency-Hz", "150", "--json",
                "--out", str(out)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["excitation_frequency_Hz"] == 150.0 and data["duration_s"] == pytest.approx(0.09)
    assert data["max_peak_to_peak_um"] > 0 and data["min_film_um"] > 0
    ds = load_dataset(out / "transient.nc")
    assert ds["x"].attrs["units"] == "m" and ds["time"].attrs["units"] == "s"
    assert float(ds["static_load"].max()) == pytest.approx(5000.0, rel=1e-3)
    assert (out / "transient_time.png").exists() and (out / "transient_envelope.png").exists()


def test_frf_bistable_boundary_option_without_folds(case_file):
    """The rig bearings are heavily damped (ζ ≈ 0.5): no fold, reported as not computed."""
    res = _run(["frf", "--case", str(case_file), "--positions", "9", "--harmonics", "3",
                "--bistable-load-max-kN", "20", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["response"]["folds"] == []
    assert data["bistable_boundary"] == {"computed": False, "reason": "no fold at this load"}


def test_bistable_boundary_of_a_lightly_damped_model():
    from support.analytic_bearing import InverseSquareBearing
    from thrustdyn.cli.frf import bistable_boundary
    from thrustdyn.models.axial.one_mass import OneMassAxialModel
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.case import CaseSystem

    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 3e3)
    model = OneMassAxialModel(213.0, (law, law), static_load_N=2000.0, excitation_N=700.0)
    cs = CaseSystem(model, {"b1": law, "b2": law}, 2000.0, 700.0, "loader", "one-mass")
    band = (2 * np.pi * 60, 2 * np.pi * 400)
    r = frequency_response(model, band, harmonics=3)
    # the JSON summary of a bent peak: folds, bi-stable interval, peak inside the band (Hz, µm)
    from thrustdyn.cli.frf import response_summary

    rs = response_summary(r)
    f_down, f_up = r.folds
    assert [f["kind"] for f in rs["folds"]] == ["jump-down", "jump-up"]
    assert rs["folds"][0]["frequency_Hz"] == pytest.approx(f_down.omega_rad_s / (2 * np.pi), rel=1e-12)
    assert rs["folds"][1]["amplitude_um"] == pytest.approx(f_up.amplitude_m[0] * 1e6, rel=1e-12)
    (lo, hi), = rs["bistable_intervals_Hz"]
    assert lo == pytest.approx(f_up.omega_rad_s / (2 * np.pi), rel=1e-12)
    assert hi == pytest.approx(f_down.omega_rad_s / (2 * np.pi), rel=1e-12)
    assert not rs["peak"]["at_range_end"] and not rs["all_stable"]
    # the peak is refined between points: at least the largest point, close to it
    assert 0 <= rs["peak"]["amplitude_um"] - r.amplitude_m.max() * 1e6 < 1e-3 * rs["peak"]["amplitude_um"]
    assert json.loads(json.dumps(rs)) == rs  # JSON-able as it is
    curves, info = bistable_boundary(cs, r, 20.0, band)
    assert info["computed"] and info["success"]
    # the fold-curve cusp (HB, H = 3) agrees with the one found in test_continuation_folds
    assert 2.0 < info["cusp"]["static_load_kN"] < 20.0
    assert info["load_range_kN"][0] == pytest.approx(0.0, abs=1e-9)


def test_frf_text_output(case_file):
    res = _run(["frf", "--case", str(case_file), "--positions", "9", "--harmonics", "3"])
    assert res.exit_code == 0, res.output
    out = res.stdout
    assert "undamped natural frequencies" in out and "damping ratio" in out
    assert "peak" in out and "min film" in out


def test_frf_json_reports_bifurcations_and_lines(case_file):
    res = _run(["frf", "--case", str(case_file), "--positions", "9", "--harmonics", "5",
                "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    rs = data["response"]
    bifs = data["bifurcations"]
    assert isinstance(bifs, list)
    for b in bifs:
        assert set(b) >= {"kind", "frequency_Hz", "amplitude_um", "multiplier"}
        assert b["kind"] in ("fold", "period-doubling", "neimark-sacker")
    # every fold of the response is a located bifurcation with a multiplier at +1
    folds = [b for b in bifs if b["kind"] == "fold"]
    assert len(folds) == len(rs["folds"])
    for b, f in zip(folds, rs["folds"]):
        assert b["frequency_Hz"] == pytest.approx(f["frequency_Hz"], rel=1e-4)
        assert complex(*b["multiplier"]) == pytest.approx(1.0, abs=1e-2)
    (period1,) = data["lines"]  # a smooth law: no period doubling, one branch
    assert period1["branch"] == "period-1 branch" and period1["subharmonic"] == 1
    first = max(period1["collar"], key=lambda L: L["amplitude_um"])
    assert first["kind"] == "harmonic" and first["order"] == [1, 1]
    assert first["frequency_Hz"] == pytest.approx(period1["frequency_Hz"], rel=1e-12)
    assert all(L["kind"] == "harmonic" for L in period1["collar"])
    assert period1["probe"] == period1["collar"]
    # a smooth law: every orbit balances between its AFT samples, nothing to integrate
    aft = data["aft"]
    assert aft["unresolved_points"] == 0 and aft["time_integration"] is None
    assert aft["max_residual"] < aft["tolerance"]
    assert aft["check_samples"] == 2 * rs["n_samples"] + 1


def test_aft_summary_marks_orbits_across_a_jump_unresolved(monkeypatch):
    """An orbit across a force jump, solved at its own samples, misses between them: listed as
    unresolved; two laws are not one mass on one law, so the worst point is integrated through
    the system with its declared jump as the event, and the response's regime is that
    integration's."""
    from types import SimpleNamespace

    import numpy as np

    from thrustdyn.cli.frf import aft_summary
    from thrustdyn.solvers.adaptive_harmonics import newton_damped
    from thrustdyn.solvers.fourier import FourierBasis, default_n_samples
    from thrustdyn.solvers.harmonic_balance import HarmonicBalance, linear_guess
    from thrustdyn.solvers.system import ForceJump
    from thrustdyn.units import m_to_um, rad_s_to_hz

    class Jump:
        n_dof, mass_matrix = 1, np.array([[1.0]])
        static_force, excitation = np.zeros(1), np.array([0.5])

        def internal_force(self, x, v):
            x, v = np.asarray(x, float), np.asarray(v, float)
            n = x.shape[-1]
            return (0.05 * v + x + 0.5 * (x > 0.2), np.ones((1, 1, n)),
                    np.full((1, 1, n), 0.05))

        def gaps(self, x):
            return np.zeros((0, np.shape(x)[-1]))

        @property
        def force_jumps(self):
            return (ForceJump(0, 0.2, np.array([0.5]), np.zeros((1, 1))),)

        def collar_positions(self, u):
            return np.asarray(u, float).reshape(1, -1)[:, :1]

    system, w = Jump(), 1.0
    b = FourierBasis(7, default_n_samples(7))
    q, _, _ = newton_damped(HarmonicBalance(system, b), linear_guess(system, b, w, np.zeros(1)), w)
    r = SimpleNamespace(omega_rad_s=np.array([w]), coefficients_m=q.reshape(1, -1, 1),
                        n_samples=b.n_samples, harmonics=7)
    cs = SimpleNamespace(system=system, laws={"a": None, "b": None}, load_mode="loader",
                         kind="one-mass")
    out = aft_summary(None, cs, r)
    assert out["max_residual"] > 1e-3 and out["check_samples"] == 2 * b.n_samples + 1
    assert out["refined"][0]["harmonics"] > 7  # raised until it balances
    assert out["refined"][0]["resolved"] and out["unresolved_points"] == 0
    monkeypatch.setattr("thrustdyn.cli.frf.FRF_AFT_REFINED", 0)  # no refinement allowed
    out = aft_summary(None, cs, r)
    assert out["refined"] == [] and out["unresolved_points"] == 1
    assert out["unresolved_frequency_Hz"] == [rad_s_to_hz(w)]
    ti = out["time_integration"]
    assert "event_steady_state" in ti["method"]
    assert (ti["kind"], ti["period"]) == ("periodic", 1)
    assert ti["not_settled_reason"] == ""  # a periodic state needs no reason
    assert (out["regime"], out["regime_method"]) == ("period-1", "time integration")
    x = b.E @ q  # the H = 7 orbit it started on, which misses between its samples (3 %)
    assert ti["amplitude_um"] == pytest.approx(float(m_to_um(np.ptp(x) / 2)), rel=5e-2)


def test_a_response_with_no_stable_orbit_is_warned():
    """Every point unstable (a static position with negative damping: ζ < 0) gives a warning
    that the lines are an unstable orbit's; one stable point (a fold is not one) gives none."""
    from types import SimpleNamespace

    from thrustdyn.cli.frf import unstable_branch_warning

    def resp(stable, fold):
        return SimpleNamespace(n_points=len(stable), stable=np.array(stable),
                               is_fold=np.array(fold))

    text = unstable_branch_warning(resp([False, True, False], [False, True, False]),
                                   {"linear_damping_ratio": -2.08})
    assert "no orbit of the period-1 response is stable" in text and "-2.08" in text
    assert "\n" not in text
    assert unstable_branch_warning(resp([False, True, False], [False, False, False]), {}) is None
