"""The chain against the paper's one-mass model, and the [chain] table of case files."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.power_law_bearing import PowerLawBearing
from support.analytic_bearing import InverseSquareBearing
from thrustdyn.errors import InputError
from thrustdyn.solvers.linear import linear_modes_at
from thrustdyn.case import build_chain, one_mass_chain, parse_chain_spec
from thrustdyn.models.axial.one_mass import InstalledBearing, OneMassAxialModel
from thrustdyn.solvers.harmonic_balance import solve_hb

CL = 260e-6


def rig_laws():
    # bearing #1: analytic law of the dynamics layer; bearing #2: an asymmetric power law, so
    # the zero-load positions differ from cl/2
    return {
        "bearing-1": InverseSquareBearing.from_centred_stiffness(CL, 1.2e9, 2.0e5),
        "bearing-2": PowerLawBearing(CL, A=6.6e-4, B=0.5e-6, reverse_scale=1.4),
    }


@pytest.mark.parametrize("mode", ["loader", "shaft"])
def test_rigid_chain_reproduces_the_one_mass_model(mode):
    laws = rig_laws()
    load, a0 = 6e3, 700.0
    one = OneMassAxialModel(213.0, tuple(InstalledBearing(law, name) for name, law in laws.items()),
                            static_load_N=load, load_mode=mode, excitation_N=a0)
    chain = one_mass_chain(laws, shaft_mass_kg=213.0, static_load_N=load, load_mode=mode,
                           excitation_N=a0)
    assert chain.dof_names == ("shaft",)
    # equilibrium (theirs by bracketing, ours by Newton on all masses)
    assert chain.equilibrium_state[0] == pytest.approx(one.equilibrium_position_m, rel=1e-10,
                                                      abs=1e-15)
    np.testing.assert_allclose(chain.static_force, one.static_force, atol=1e-9)
    np.testing.assert_allclose(chain.excitation, one.excitation)
    # the same internal force and Jacobians at arbitrary states
    rng = np.random.default_rng(3)
    x = one.equilibrium_position_m + 30e-6 * rng.standard_normal((1, 9))
    v = 0.02 * rng.standard_normal((1, 9))
    for a, b in zip(chain.internal_force(x, v), one.internal_force(x, v)):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(b).max())
    # linear frequency and damping
    lin = one.linearised()
    modes = linear_modes_at(chain)
    assert modes.undamped_frequency_Hz[0] == pytest.approx(lin.natural_frequency_Hz, rel=1e-9)
    if not modes.overdamped[0]:
        assert modes.damping_ratio[0] == pytest.approx(lin.damping_ratio, rel=1e-9)
    # harmonic balance response at a few frequencies
    for f_hz in (120.0, 200.0):
        w = 2 * np.pi * f_hz
        s1, s2 = solve_hb(chain, w, harmonics=5), solve_hb(one, w, harmonics=5)
        np.testing.assert_allclose(s1.coefficients_m, s2.coefficients_m, rtol=1e-8,
                                   atol=1e-9 * np.abs(s2.coefficients_m[1:]).max())


def test_preset_rig_chain_is_three_dof_and_the_loader_carries_the_load():
    spec = parse_chain_spec({"preset": "decamillo-rig", "support_stiffness_N_m": 3e8})
    laws = rig_laws()
    chain = build_chain(spec, laws, shaft_mass_kg=213.0, static_load_N=4e3, excitation_N=700.0,
                        bearing_names=list(laws))
    assert chain.dof_names == ("shaft", "housing-1", "housing-2")
    np.testing.assert_allclose(chain.equilibrium.film_force_N, [4e3, 4e3], rtol=1e-9)
    # the support carries the load too: the loader pushes +x, so housing-2 moves by +F/k_s
    u_h2 = chain.equilibrium_state[2]
    assert u_h2 == pytest.approx(4e3 / 3e8, rel=1e-9)
    np.testing.assert_allclose(chain.excitation, [700.0, 0.0, 0.0])
    rigid = build_chain(parse_chain_spec({"preset": "decamillo-rig", "loader_stiffness_N_m": math.inf,
                                          "support_stiffness_N_m": math.inf}),
                        laws, shaft_mass_kg=213.0, static_load_N=4e3, bearing_names=list(laws))
    assert rigid.dof_names == ("shaft",)


def test_explicit_chain_table():
    spec = parse_chain_spec({
        "masses": [{"name": "housing-1", "mass_kg": 25.0}],
        "links": [
            {"kind": "film", "bearing": "bearing-1", "pads": "housing-1"},
            {"kind": "loader", "node": "housing-1", "stiffness_N_m": 1e7},
            {"kind": "film", "bearing": "bearing-2"},
        ],
    })
    chain = build_chain(spec, rig_laws(), shaft_mass_kg=213.0, static_load_N=2e3)
    assert chain.n_dof == 2
    np.testing.assert_allclose(chain.equilibrium.film_force_N, [2e3, 2e3], rtol=1e-9)


@pytest.mark.parametrize("table, field", [
    ({"preset": "decamillo-rig", "support_stiffness_N_m": -1.0}, "support_stiffness_N_m"),
    ({"support_stiffness_N_m": 1e8, "links": [{"kind": "film", "bearing": "b"}]},
     "chain"),
    ({"links": [{"kind": "spring", "name": "s", "a": "shaft", "stiffness_N_m": -5.0}]},
     "stiffness_N_m"),
    ({"links": [{"kind": "damper", "name": "s"}]}, "links"),
    ({"preset": "decamillo-rig", "colour": "red"}, "colour"),
    ({"preset": "decamillo-rig", "pivot": {"kind": "hertz", "radius_mm": -3.0}}, "radius_mm"),
    ({"masses": [{"name": "h", "mass_kg": 0.0}], "links": [{"kind": "film", "bearing": "b"}]},
     "mass_kg"),
])
def test_bad_chain_tables_name_the_field(table, field):
    with pytest.raises(InputError, match=field):
        parse_chain_spec(table)


def test_chain_built_from_bad_references_is_a_named_error():
    laws = rig_laws()
    with pytest.raises(InputError, match="bearing"):
        build_chain(parse_chain_spec({"links": [{"kind": "film", "bearing": "bearing-9"}]}),
                    laws, shaft_mass_kg=213.0)
    with pytest.raises(InputError, match="no loader"):
        build_chain(parse_chain_spec({"links": [{"kind": "film", "bearing": "bearing-1"},
                                                {"kind": "film", "bearing": "bearing-2"}]}),
                    laws, shaft_mass_kg=213.0, static_load_N=1e3, load_mode="loader")
    with pytest.raises(InputError, match="does not hold a node"):
        build_chain(parse_chain_spec({
            "masses": [{"name": "h", "mass_kg": 5.0}],
            "links": [{"kind": "film", "bearing": "bearing-1"},
                      {"kind": "loader", "node": "h", "stiffness_N_m": 0.0}]}),
            laws, shaft_mass_kg=213.0, static_load_N=1e3)


def test_case_file_takes_a_chain_table():
    from thrustdyn.case import load_case, parse_case

    base = load_case("decamillo-rig").model_dump()
    base["chain"] = {"preset": "decamillo-rig", "support_stiffness_N_m": 2e8}
    case = parse_case(base)
    chain = parse_chain_spec(case.chain)
    assert chain.preset == "decamillo-rig" and chain.support_stiffness_N_m == 2e8
    base["chain"] = {"preset": "decamillo-rig", "support_stiffness_N_m": -2.0}
    with pytest.raises(InputError, match="support_stiffness_N_m"):
        parse_chain_spec(parse_case(base).chain)


def tabulated_law(clearance_m=CL, edge=0.05):
    """A BearingCurves (the bearing layer's class) from synthetic W ∝ 1/h² side tables."""
    from thrustdyn.bearing.curves import BearingCurves
    from thrustdyn.bearing.positions import position_grid
    from thrustdyn.bearing.side_curve import side_table_from_points
    from thrustdyn.case import build_pad_geometry

    geometry = build_pad_geometry("decamillo-1")
    films = position_grid(clearance_m, 41, edge * clearance_m)
    side = PowerLawBearing(clearance_m).direct
    w, _ = side.force(films)
    c, _ = side.damping(films)
    n = geometry.n_pads
    points = np.column_stack([w / n, c / n, c / n, 0.8 * films, np.full_like(films, 1e6),
                              np.full_like(films, 330.0)])
    table = side_table_from_points(geometry, films, points, tilt_mode="frozen")
    return BearingCurves(clearance_m=clearance_m, direct=table, reverse=table, position_m=films,
                         tilt_mode="frozen")


def test_chain_on_tabulated_curves_stays_inside_the_tables():
    from thrustdyn.errors import FilmClosureError

    law = tabulated_law()
    laws = {"bearing-1": law, "bearing-2": law}
    spec = parse_chain_spec({"preset": "decamillo-rig"})
    chain = build_chain(spec, laws, shaft_mass_kg=213.0, static_load_N=20e3, excitation_N=700.0,
                        bearing_names=list(laws))
    gaps = chain.gaps(chain.equilibrium_state)
    assert np.all(gaps > 0) and gaps.shape == (4,)
    # margins are to the table ends, not to the films
    assert np.min(chain.films(chain.equilibrium_state)) > law.x_min_m
    sol = solve_hb(chain, 2 * np.pi * 150.0, harmonics=5)
    assert sol.min_gap_m > 0
    # the largest load the tables hold is F(x_min): more than that is a film closure
    capacity = float(law.force(law.x_min_m)[0])
    with pytest.raises(FilmClosureError):
        build_chain(spec, laws, shaft_mass_kg=213.0, static_load_N=1.05 * capacity,
                    bearing_names=list(laws)).equilibrium


def test_case_system_builds_the_chain_from_the_case_table():
    from thrustdyn.case import load_case, parse_case
    from thrustdyn.models.axial.chain import AxialChain
    from thrustdyn.case import case_axial_system

    data = load_case("decamillo-rig").model_dump()
    data["chain"] = {"preset": "decamillo-rig", "support_stiffness_N_m": 4e8}
    data["operating"]["static_load_kN"] = 3.0
    cs = case_axial_system(parse_case(data), laws=rig_laws())
    assert cs.kind == "chain" and isinstance(cs.system, AxialChain)
    assert cs.system.dof_names == ("shaft", "housing-1", "housing-2")
    np.testing.assert_allclose(cs.system.equilibrium.film_force_N, [3e3, 3e3], rtol=1e-9)


def test_one_film_on_rigid_ground_reproduces_the_one_mass_frequency_response_and_transient():
    """One film link on ground (shaft mode) against the one-mass model with that one bearing:
    the whole frequency response through its two folds (points, amplitudes, stability, folds)
    and a time integration coincide to round-off."""
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.time_integration import SineExcitation, integrate

    law = InverseSquareBearing.from_centred_stiffness(CL, 1.2e9, 1e4)  # ζ ≈ 0.01: bent peak
    kw = dict(static_load_N=20e3, load_mode="shaft", excitation_N=8e3)
    one = OneMassAxialModel(213.0, (InstalledBearing(law, "b"),), **kw)
    chain = one_mass_chain({"b": law}, shaft_mass_kg=213.0, **kw)
    assert chain.dof_names == ("shaft",) and len(chain.film_links) == 1
    assert not chain.frozen_nodes  # no loader, no housing: one film on rigid ground
    band = (2 * np.pi * 150.0, 2 * np.pi * 600.0)
    r1, r2 = (frequency_response(s, band, harmonics=5) for s in (one, chain))
    assert r1.success and r2.success and len(r1.folds) == 2  # a real nonlinear test
    assert r2.n_points == r1.n_points
    np.testing.assert_array_equal(r2.stable, r1.stable)
    np.testing.assert_allclose(r2.omega_rad_s, r1.omega_rad_s, rtol=1e-7)
    np.testing.assert_allclose(r2.amplitude_m, r1.amplitude_m, rtol=0, atol=1e-7 * r1.amplitude_m.max())
    np.testing.assert_allclose([f.omega_rad_s for f in r2.folds],
                               [f.omega_rad_s for f in r1.folds], rtol=1e-9)
    np.testing.assert_allclose(r2.bistable_intervals, r1.bistable_intervals, rtol=1e-9)
    w = 2 * np.pi * 300.0
    t = np.linspace(0.0, 0.05, 401)
    a, b = (integrate(s, (0.0, 0.05), SineExcitation(w), t_eval=t, rtol=1e-9,
                      max_step=2 * np.pi / w / 8) for s in (one, chain))
    np.testing.assert_allclose(b.x_m, a.x_m, rtol=0, atol=1e-6 * np.ptp(a.x_m))


def test_rigid_chain_reproduces_the_one_mass_load_ramp_transient():
    """Loader mode (bearing #1's housing on a rigid loader that follows the static load): a load
    ramp integrated on the chain equals the one-mass model's (housing offset h_1(F))."""
    from thrustdyn.solvers.time_integration import SineExcitation, TrapezoidLoad, integrate

    laws = {"bearing-1": InverseSquareBearing.from_centred_stiffness(CL, 1.2e9, 1e5),
            "bearing-2": InverseSquareBearing.from_centred_stiffness(CL, 1.4e9, 1e5)}
    kw = dict(static_load_N=1e3, load_mode="loader", excitation_N=700.0)
    one = OneMassAxialModel(213.0, tuple(InstalledBearing(l, n) for n, l in laws.items()), **kw)
    chain = one_mass_chain(laws, shaft_mass_kg=213.0, **kw)
    assert chain.frozen_nodes == ("housing-bearing-1",)
    ramp = TrapezoidLoad(level_N=9e3, base_N=1e3, ramp_up_s=0.02, hold_s=0.01, ramp_down_s=0.02)
    w = 2 * np.pi * 300.0
    t = np.linspace(0.0, 0.05, 401)
    a, b = (integrate(s, (0.0, 0.05), SineExcitation(w), load_law=ramp, t_eval=t, rtol=1e-9,
                      max_step=2 * np.pi / w / 8) for s in (one, chain))
    # the shaft moves by the load's static deflection (≈ 7 µm) plus the vibration
    assert np.ptp(a.x_m) > 5e-6
    np.testing.assert_allclose(b.x_m, a.x_m, rtol=0, atol=1e-6 * np.ptp(a.x_m))
