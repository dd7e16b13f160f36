"""The one-mass axial model and the analytic double-sided bearing law."""

import numpy as np
import pytest

from support.analytic_bearing import InverseSquareBearing
from thrustdyn.bearing.force_law import AxialForceLaw
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.models.axial.one_mass import InstalledBearing, OneMassAxialModel
from thrustdyn.solvers.static import static_equilibrium
from thrustdyn.solvers.system import MechanicalSystem

CL = 260e-6


@pytest.fixture
def law():
    return InverseSquareBearing.from_centred_stiffness(CL, 5e7, 7.3e3)


def test_analytic_law_scalings(law):
    assert isinstance(law, AxialForceLaw)
    F, dF = law.force(np.array([CL / 2]))
    assert F[0] == pytest.approx(0.0, abs=1e-9) and -dF[0] == pytest.approx(5e7, rel=1e-12)
    assert law.damping(CL / 2)[0] == pytest.approx(7.3e3, rel=1e-12)
    # isoviscous free-tilt pad: W ∝ 1/h², so a side's stiffness is 2W/h
    h = 40e-6
    w_dir = law.reference_load_N * (law.reference_film_m / h) ** 2
    w_rev = law.reference_load_N * (law.reference_film_m / (CL - h)) ** 2
    assert -law.force(h)[1] == pytest.approx(2 * w_dir / h + 2 * w_rev / (CL - h), rel=1e-12)
    x = np.linspace(20e-6, 240e-6, 7)
    e = 1e-10
    np.testing.assert_allclose(law.force(x)[1], (law.force(x + e)[0] - law.force(x - e)[0]) / (2 * e),
                               rtol=1e-6)
    np.testing.assert_allclose(law.damping(x)[1],
                               (law.damping(x + e)[0] - law.damping(x - e)[0]) / (2 * e), rtol=1e-6)
    with pytest.raises(FilmClosureError):
        law.force(np.array([CL]))
    with pytest.raises(InputError):
        InverseSquareBearing(-1.0, 1e-4, 1.0)


def test_loader_mode_both_bearings_carry_the_load(law):
    F = 4000.0
    m = OneMassAxialModel(213.0, (law, law), static_load_N=F, load_mode="loader")
    assert isinstance(m, MechanicalSystem)
    x1, x2 = m.collar_positions(np.array(m.equilibrium_position_m))
    assert law.force(x1)[0] == pytest.approx(F, rel=1e-10)  # bearing #1 transmits the loader force
    assert law.force(x2)[0] == pytest.approx(F, rel=1e-10)  # bearing #2 reacts it
    assert m.static_force[0] == 0.0
    # shaft free between the bearings: net internal force zero at the equilibrium
    f, _, _ = m.internal_force(np.array([[m.equilibrium_position_m]]), np.zeros((1, 1)))
    assert abs(f[0, 0]) < 1e-9 * F
    # the generic HB static solver finds the same equilibrium
    assert static_equilibrium(m)[0] == pytest.approx(m.equilibrium_position_m, abs=1e-15)
    lin = m.linearised()
    k_exp = -(law.force(x1)[1] + law.force(x2)[1])
    assert lin.stiffness_N_m == pytest.approx(k_exp, rel=1e-12)
    assert lin.natural_frequency_Hz == pytest.approx(np.sqrt(k_exp / 213.0) / (2 * np.pi), rel=1e-12)
    c_exp = law.damping(x1)[0] + law.damping(x2)[0]
    assert lin.damping_ratio == pytest.approx(c_exp / (2 * np.sqrt(k_exp * 213.0)), rel=1e-12)


def test_shaft_mode_thrust_balanced_by_both_bearings(law):
    F = 4000.0
    m = OneMassAxialModel(213.0, (law, law), static_load_N=F, load_mode="shaft")
    x1, x2 = m.collar_positions(np.array(m.equilibrium_position_m))
    # both direct faces oppose +u: each carries half the thrust (identical bearings)
    assert law.force(x1)[0] == pytest.approx(F / 2, rel=1e-10)
    assert law.force(x2)[0] == pytest.approx(F / 2, rel=1e-10)
    assert m.static_force[0] == F


def test_loaded_rig_is_stiffer_in_loader_than_in_shaft_mode(law):
    """Same load: the loader loads both bearings fully, the thrust only half each."""
    lo = OneMassAxialModel(213.0, (law, law), static_load_N=4000.0, load_mode="loader")
    sh = OneMassAxialModel(213.0, (law, law), static_load_N=4000.0, load_mode="shaft")
    assert lo.linearised().natural_frequency_Hz > sh.linearised().natural_frequency_Hz


def test_internal_force_jacobians_match_finite_differences(law):
    m = OneMassAxialModel(213.0, (law, law), static_load_N=3000.0, excitation_N=700.0)
    x = m.equilibrium_position_m + np.array([[-30e-6, 0.0, 25e-6]])
    v = np.array([[0.01, -0.02, 0.03]])
    f, dx, dv = m.internal_force(x, v)
    e = 1e-11
    np.testing.assert_allclose(dx[0, 0], (m.internal_force(x + e, v)[0] - m.internal_force(x - e, v)[0])[0] / (2 * e), rtol=1e-6)
    np.testing.assert_allclose(dv[0, 0], (m.internal_force(x, v + e)[0] - m.internal_force(x, v - e)[0])[0] / (2 * e), rtol=1e-6)
    g = m.gaps(x)
    assert g.shape == (4, 3) and np.all(g > 0)


def test_load_beyond_capacity_is_a_film_closure_error():
    class Tabulated(InverseSquareBearing):
        """The analytic law restricted to a table [10 %, 90 %] of the float, like BearingCurves."""

        @property
        def x_min_m(self):
            return 0.1 * self.clearance_m

        @property
        def x_max_m(self):
            return 0.9 * self.clearance_m

    law = Tabulated(CL, CL / 2, 3250.0, 3650.0)
    cap = law.force(0.1 * CL)[0]
    OneMassAxialModel(213.0, (law, law), static_load_N=0.9 * cap)
    with pytest.raises(FilmClosureError):
        OneMassAxialModel(213.0, (law, law), static_load_N=1.1 * cap)


def test_time_varying_load_state_matches_the_static_solution(law):
    m = OneMassAxialModel(213.0, (law, law), static_load_N=0.0)
    for F in (1000.0, 6000.0, 2500.0):
        ref = m.with_static_load(F)
        x = np.array([[ref.equilibrium_position_m]])
        f, _, _ = m.internal_force_at_load(x, np.zeros((1, 1)), F)
        assert abs(f[0, 0]) < 1e-8 * F  # the shaft is in equilibrium at the loaded position
        np.testing.assert_allclose(m._loader_state(F)[0], ref.housing_offsets_m[0], rtol=1e-10)


def test_bad_inputs(law):
    with pytest.raises(InputError):
        OneMassAxialModel(-1.0, (law, law))
    with pytest.raises(InputError):
        OneMassAxialModel(213.0, (law,), static_load_N=1000.0, load_mode="loader")
    with pytest.raises(InputError):
        OneMassAxialModel(213.0, (law, law), load_mode="magic")
    with pytest.raises(InputError):
        OneMassAxialModel(213.0, (InstalledBearing(law, orientation=2), law))


@pytest.fixture
def three_bearings():
    """Three different bearings (own clearance, stiffness, damping); #3 with its datum off the
    zero-load position (a preload), loaded through bearing #1's housing."""
    b1 = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 7.3e3)
    b2 = InverseSquareBearing.from_centred_stiffness(300e-6, 8e7, 5e3)
    b3 = InverseSquareBearing.from_centred_stiffness(200e-6, 3e7, 2e3)
    return (InstalledBearing(b1, "b1"), InstalledBearing(b2, "b2"),
            InstalledBearing(b3, "b3", reference_position_m=0.45 * 200e-6))


@pytest.mark.parametrize("F", [0.0, 3000.0])
def test_loader_mode_with_three_different_bearings(three_bearings, F):
    """The housing offset h_1 makes bearing #1 transmit F_stat; the other two carry it together
    (each with its own clearance and datum), the shaft is free between them."""
    m = OneMassAxialModel(213.0, three_bearings, static_load_N=F, load_mode="loader")
    laws = [b.law for b in three_bearings]
    u = m.equilibrium_position_m
    x = m.collar_positions(np.array(u))
    np.testing.assert_allclose(x[1:], [0.5 * 300e-6 - (u - 0.0), 0.45 * 200e-6 - u], rtol=1e-12)
    # bearing #1 (orientation +1, housing offset h_1): x_1 = cl_1/2 + (u − h_1)
    assert x[0] == pytest.approx(130e-6 + u - m.housing_offsets_m[0], rel=1e-12)
    F1 = laws[0].force(x[0])[0]
    F23 = laws[1].force(x[1])[0] + laws[2].force(x[2])[0]
    assert F1 == pytest.approx(F, abs=1e-9 * max(F, 1.0))
    assert F23 == pytest.approx(F, abs=1e-9 * max(F, 1.0))
    assert abs(laws[2].force(x[2])[0]) > 100.0  # the preloaded datum is in effect
    f, _, _ = m.internal_force(np.array([[u]]), np.zeros((1, 1)))
    assert abs(f[0, 0]) < 1e-9 * (F + abs(laws[2].force(x[2])[0]))
    assert static_equilibrium(m)[0] == pytest.approx(u, abs=1e-15)
    k_exp = -sum(float(l.force(xi)[1]) for l, xi in zip(laws, x))
    c_exp = sum(float(l.damping(xi)[0]) for l, xi in zip(laws, x))
    lin = m.linearised()
    assert lin.stiffness_N_m == pytest.approx(k_exp, rel=1e-12)
    assert lin.damping_ratio == pytest.approx(c_exp / (2 * np.sqrt(k_exp * 213.0)), rel=1e-12)
    # gaps and films: every bearing's own clearance
    films = m.films(np.array([[u]]))[:, 0]
    np.testing.assert_allclose(films[:3] + films[3:], [260e-6, 300e-6, 200e-6], rtol=1e-12)


def test_loader_state_and_housing_rate_of_three_bearings(three_bearings):
    """The time-varying load path (Newton on u over the reacting bearings) gives the static
    offsets, and dh_1/dF (the housing velocity in the squeeze terms) is its derivative."""
    m = OneMassAxialModel(213.0, three_bearings, static_load_N=0.0)
    for F in (500.0, 4000.0, 1500.0):
        h1, dh = m._loader_state(F)
        ref = m.with_static_load(F)
        assert h1 == pytest.approx(ref.housing_offsets_m[0], abs=1e-12 * 260e-6)
        e = 1e-3 * F
        fd = (m.with_static_load(F + e).housing_offsets_m[0]
              - m.with_static_load(F - e).housing_offsets_m[0]) / (2 * e)
        assert dh == pytest.approx(fd, rel=1e-6)
        x = np.array([[ref.equilibrium_position_m]])
        f, _, _ = m.internal_force_at_load(x, np.zeros((1, 1)), F)
        assert abs(f[0, 0]) < 1e-8 * F
        # a load rate moves the housing: squeeze force −C_1·(−h_1') on the shaft, s_1 = +1
        f_rate, _, _ = m.internal_force_at_load(x, np.zeros((1, 1)), F, load_rate_N_s=1e5)
        x1 = ref.collar_positions(np.array(ref.equilibrium_position_m))[0]
        C1 = three_bearings[0].law.damping(x1)[0]
        assert f_rate[0, 0] - f[0, 0] == pytest.approx(-C1 * dh * 1e5, rel=1e-8)


def test_two_bearing_housing_rate_matches_finite_differences(law):
    m = OneMassAxialModel(213.0, (law, law), static_load_N=0.0)
    for F in (1000.0, 6000.0):
        _, dh = m._loader_state(F)
        e = 1e-3 * F
        fd = (m.with_static_load(F + e).housing_offsets_m[0]
              - m.with_static_load(F - e).housing_offsets_m[0]) / (2 * e)
        assert dh == pytest.approx(fd, rel=1e-6)


def test_law_inverse_matches_brent_and_refuses_loads_beyond_the_table(law):
    """The loader's housing from the tabulated inverse x(F) (no Newton per call): the same
    positions as Brent's method on the law, to the table's checked tolerance."""
    from thrustdyn.models.axial.one_mass import LawInverse, law_domain, position_for_force

    inv = LawInverse(law, law_domain(law), "b1")
    assert inv.max_error_m <= 1e-10 * CL
    for F in (-2e4, -300.0, 0.0, 17.0, 4000.0, 2e4):
        x, dx = inv(F)
        assert abs(x - position_for_force(law, F)) <= 1e-10 * CL
        assert dx * float(law.force(x)[1]) == pytest.approx(1.0, rel=1e-6)  # dx/dF = 1/F'
        xa, _ = inv(np.array([F, F]))  # the array path agrees with the scalar one
        np.testing.assert_allclose(xa, x, rtol=0, atol=1e-18)
    with pytest.raises(FilmClosureError):
        inv(2.0 * inv.F_max_N)


def test_loader_state_from_the_inverse_equals_the_newton(law):
    m = OneMassAxialModel(213.0, (law, law), static_load_N=0.0)
    for F in (0.0, 800.0, 5000.0, 9000.0):
        h, dh = m._loader_state(F)
        h_n, dh_n = m._loader_state_newton(F)
        assert abs(h - h_n) <= 1e-10 * CL
        assert dh == pytest.approx(dh_n, rel=1e-6)
