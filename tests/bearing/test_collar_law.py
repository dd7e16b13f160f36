"""The 3-DOF collar film law (bearing/collar_law.py) against direct pad solves and the tilting
stiffness of bearing/tilting.py (issue 10, items 1 and 6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from support.coupled_rig import ISOTHERMAL, rig_bearing
from thrustdyn.bearing import collar_tilting_stiffness, compute_curves, reduced_coefficients
from thrustdyn.bearing.collar_law import CollarFilmLaw, CollarLaw, collar_coefficients, collar_law
from thrustdyn.errors import FilmClosureError


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("collar-cache")


@pytest.fixture(scope="module")
def iso(cache_dir):
    """Bearing #2 at 260 µm, isothermal (fast direct pad solves), 41 positions."""
    bearing = rig_bearing("decamillo-2", 260.0, pad_options=ISOTHERMAL)
    return bearing, compute_curves(bearing, n_positions=41, workers=2, cache_dir=cache_dir)


def _direct_solves(bearing, x, a):
    """(F, M_x, M_y) summed over every pad of both sides, the collar tilt as film_offset_m."""
    from thrustdyn.pad import pad_grid, solve_pad_film

    Q = np.zeros(3)
    cl = bearing.clearance_m
    for geometry, film, sign in ((bearing.direct, x, 1.0), (bearing.reverse_geometry, cl - x, -1.0)):
        grid = pad_grid(geometry, bearing.pad_options)
        for k in range(geometry.n_pads):
            phi = 2 * math.pi * k / geometry.n_pads + grid.theta2d
            X, Y = grid.r2d * np.cos(phi), grid.r2d * np.sin(phi)
            delta = a[0] * Y - a[1] * X
            sol = solve_pad_film(geometry, bearing.lubricant, film_m=film,
                                 speed_rad_s=bearing.speed_rad_s,
                                 inlet_temperature_K=bearing.inlet_temperature_K,
                                 options=bearing.pad_options, film_offset_m=sign * delta)
            p = sol.pressure_Pa
            Q += sign * np.array([grid.integrate(p), grid.integrate(Y * p), grid.integrate(-X * p)])
    return Q


def test_tilt_stiffness_equals_collar_tilting_stiffness(cache_dir):
    """THD, bearing #2 at 260 µm, centred: K_θθ of the law = collar_tilting_stiffness (full
    pad solves under ±γ, finite differences), about both axes."""
    bearing = rig_bearing("decamillo-2", 260.0)
    curves = compute_curves(bearing, n_positions=41, workers=2, cache_dir=cache_dir)
    law = collar_law(bearing, curves)
    x = 0.5 * bearing.clearance_m
    K, _ = law.linear_coefficients(x)
    ref = collar_tilting_stiffness(bearing, x, workers=2, cache_dir=cache_dir)
    assert K[1, 1] == pytest.approx(ref.total_Nm_rad, rel=2e-3)
    assert K[2, 2] == pytest.approx(ref.total_Nm_rad, rel=2e-3)
    # and off-centre (x = 0.35 cl: the direct film carries a load)
    x = 0.35 * bearing.clearance_m
    K, _ = law.linear_coefficients(x)
    ref = collar_tilting_stiffness(bearing, x, workers=2, cache_dir=cache_dir)
    assert K[1, 1] == pytest.approx(ref.total_Nm_rad, rel=5e-3)


def test_small_tilts_linear_moment_and_quadratic_force_by_direct_pad_solves(iso):
    bearing, curves = iso
    law = collar_law(bearing, curves)
    cl = bearing.clearance_m
    x = 0.35 * cl  # loaded: the two sides' curvatures differ
    gamma = 0.05 * x / bearing.direct.outer_radius_m
    q0 = np.array([x, 0.0, 0.0])
    Qp, Qm, Q0 = (_direct_solves(bearing, x, (s * gamma, 0.0)) for s in (1.0, -1.0, 0.0))
    moment_slope = (Qp[1] - Qm[1]) / (2 * gamma)
    K, _ = law.linear_coefficients(x)
    assert -moment_slope == pytest.approx(K[1, 1], rel=5e-3)
    quadratic = (Qp[0] + Qm[0] - 2 * Q0[0]) / gamma**2  # d²F/da_x² by direct solves
    f = lambda a: law.generalised_forces(q0 + np.array([0.0, a, 0.0]))[0][0]  # noqa: E731
    quadratic_law = (f(gamma) + f(-gamma) - 2 * f(0.0)) / gamma**2
    assert abs(quadratic) > 1e-3 * abs(Q0[0]) / gamma**2 * (gamma * 0.1) ** 2  # present
    assert quadratic_law == pytest.approx(quadratic, rel=0.03)
    assert np.sign(quadratic_law) == np.sign(quadratic) != 0


def test_tabulated_law_matches_direct_pad_solves_at_large_tilts(iso):
    """Accuracy of the tabulated (log-log per side) law: a tilt opening/closing the films by
    15 % at the pivots, off-centre, about an oblique axis."""
    bearing, curves = iso
    law = collar_law(bearing, curves)
    x = 0.45 * bearing.clearance_m
    gamma = 0.15 * 0.45 * bearing.clearance_m / bearing.direct.pivot_radius_m
    a = gamma * np.array([math.cos(0.3), math.sin(0.3)])
    direct = _direct_solves(bearing, x, a)
    Q = law.generalised_forces(np.array([x, *a]))[0]
    scale_force = curves.side_load(x)[0]
    assert abs(Q[0] - direct[0]) < 2e-3 * scale_force
    assert np.allclose(Q[1:], direct[1:], rtol=2e-3)


def test_cross_terms_from_the_physics(iso):
    bearing, curves = iso
    law = collar_law(bearing, curves)
    cl = bearing.clearance_m
    for x in (0.5 * cl, 0.3 * cl):  # centred, and under axial load: zero by N-fold symmetry
        K, C = law.linear_coefficients(x)
        for M in (K, C):
            scale = math.sqrt(M[0, 0] * M[1, 1])
            assert np.max(np.abs(M[0, 1:])) < 1e-9 * scale
            assert np.max(np.abs(M[1:, 0])) < 1e-9 * scale
    tilted = collar_law(bearing, curves, misalignment_rad=0.2 * 0.5 * cl / 0.1,
                        misalignment_axis_angle_rad=0.7)
    # symmetric and centred, the sides' changes cancel even when misaligned (even in the tilt)
    K, C = tilted.linear_coefficients(0.5 * cl)
    assert np.max(np.abs(K[0, 1:])) < 1e-6 * math.sqrt(K[0, 0] * K[1, 1])
    # misaligned and loaded: the pads' loads differ around the collar and z couples to tilt
    K, C = tilted.linear_coefficients(0.35 * cl)
    scale = math.sqrt(K[0, 0] * K[1, 1])
    assert np.max(np.abs(K[0, 1:])) > 1e-2 * scale
    assert np.max(np.abs(C[0, 1:])) > 1e-2 * math.sqrt(C[0, 0] * C[1, 1])
    assert K[0, 1:] == pytest.approx(K[1:, 0], rel=1e-9)  # a potential law: symmetric
    # the coupling follows the misalignment's direction: −∂F/∂a ∥ a_0
    direction = K[0, 1:] / np.hypot(*K[0, 1:])
    assert abs(abs(direction @ np.array([math.cos(0.7), math.sin(0.7)])) - 1) < 1e-6


def test_quadratic_tilt_force_in_the_nonlinear_law(cache_dir, iso):
    bearing, curves = iso
    law = collar_law(bearing, curves)
    cl = bearing.clearance_m
    gamma = 0.1 * cl / bearing.direct.outer_radius_m

    def quad(law, x):
        f = lambda a: law.generalised_forces(np.array([x, a, 0.0]))[0][0]  # noqa: E731
        return f(gamma) + f(-gamma) - 2 * f(0.0)

    sym = quad(law, 0.5 * cl)
    loaded = quad(law, 0.35 * cl)
    assert abs(sym) < 1e-9 * abs(loaded)  # symmetric centred: the sides cancel
    assert loaded != 0
    # unequal sides (bearing #1 pads on the direct side, #2 on the reverse), centred
    mixed = rig_bearing("decamillo-1", 260.0, pad_options=ISOTHERMAL, reverse="decamillo-2")
    mixed_law = collar_law(mixed, compute_curves(mixed, n_positions=21, workers=2,
                                                 cache_dir=cache_dir))
    x0 = mixed_law.zero_force_position()
    assert abs(quad(mixed_law, x0)) > 1e-3 * abs(loaded)


def test_misalignment_beyond_the_films_is_a_named_closure(iso):
    bearing, curves = iso
    with pytest.raises(FilmClosureError, match="misalignment_rad"):
        collar_law(bearing, curves, misalignment_rad=1.2 * bearing.clearance_m
                   / bearing.direct.pivot_radius_m)


def test_frequency_coefficients_limits(iso):
    """ω → 0 of the condensed per-pad coefficients is the point law (at frozen temperature,
    isothermal here, so equal); the axial entry is the bearing layer's reduced k(ω), c(ω)."""
    bearing, curves = iso
    law = collar_law(bearing, curves)
    x = 0.4 * bearing.clearance_m
    omega = np.array([0.0, 2 * math.pi * 150.0, 2 * math.pi * 600.0])
    cc = collar_coefficients(bearing, law, x, omega)
    K, C = law.linear_coefficients(x)
    assert np.allclose(cc.stiffness_N_m[:, :, 0], K, rtol=2e-3, atol=1e-6 * K[0, 0] * 1e-3)
    assert np.allclose(cc.damping_N_s_m[:, :, 0], C, rtol=1e-3, atol=1e-9 * C[0, 0])
    k, c = reduced_coefficients(bearing, x, omega)
    assert cc.stiffness_N_m[0, 0] == pytest.approx(k, rel=1e-9)
    assert cc.damping_N_s_m[0, 0] == pytest.approx(c, rel=1e-6)
    # pad inertia makes the tilt coefficients frequency-dependent
    assert abs(cc.stiffness_N_m[1, 1, 2] / cc.stiffness_N_m[1, 1, 0] - 1) > 1e-3
    ds = cc.to_dataset()
    assert ds["stiffness"].attrs["units"] and ds["frequency"].attrs["units"] == "rad/s"


def test_collar_film_law_is_a_collar_law(iso):
    """The implementation conforms to the protocol the models name (and an object with only
    part of the members does not): the contract the coupled rotor relies on."""
    bearing, curves = iso
    law = collar_law(bearing, curves)
    assert isinstance(law, CollarFilmLaw) and isinstance(law, CollarLaw)

    class _ForcesOnly:
        clearance_m = 1e-4

        def generalised_forces(self, q, qdot=None):
            return np.zeros(3), np.zeros((3, 3)), np.zeros((3, 3))

    assert not isinstance(_ForcesOnly(), CollarLaw)
    K, C = law.linear_coefficients(law.zero_force_position())
    assert K.shape == C.shape == (3, 3)


def test_collar_coefficients_read_back_from_netcdf(tmp_path):
    from support.round_trip import assert_same_result, round_trip
    from thrustdyn.bearing.collar_law import CollarCoefficients

    rng = np.random.default_rng(3)
    c = CollarCoefficients(frequency_rad_s=np.array([0.0, 100.0, 900.0]),
                           stiffness_N_m=rng.normal(size=(3, 3, 3)) * 1e9,
                           damping_N_s_m=rng.normal(size=(3, 3, 3)) * 1e5,
                           x_m=1.3e-4, tilt_rad=(1e-4, -2e-4))
    assert_same_result(c, round_trip(c, tmp_path))


def test_forces_and_side_banks_give_the_per_table_values(iso):
    """Q alone (``forces``) equals generalised_forces' Q bit for bit, and the sides' banks
    (one search for load and damping) give bit for bit what SideTable.values gives, at poses
    and rates spread over the law's range."""
    bearing, curves = iso
    law = collar_law(bearing, curves, misalignment_rad=2e-5)
    lo, hi = law.position_range()
    rng = np.random.default_rng(7)
    x = lo + (hi - lo) * rng.uniform(0.05, 0.95, 40)
    q = np.vstack([x, 1e-5 * rng.standard_normal((2, 40))])
    qd = np.vstack([1e-3 * rng.standard_normal(40), 1e-2 * rng.standard_normal((2, 40))])
    Q, J, D = law.generalised_forces(q, qd)
    assert law._side_banks is not None  # both sides log-log: the banks are used
    assert np.array_equal(law.forces(q, qd), Q)
    assert np.array_equal(law.forces(q[:, 3], qd[:, 3]), Q[:, 3])
    per_table = collar_law(bearing, curves, misalignment_rad=2e-5)
    per_table.__dict__["_side_banks"] = None  # force SideTable.values
    for mine, theirs in zip((Q, J, D), per_table.generalised_forces(q, qd)):
        assert np.array_equal(mine, theirs)
    # a law without tilt damping or coupling: forces() is generalised_forces' Q too
    for changed in (law.with_options(tilt_damping=False),
                    law.with_options(coupling=False, decoupled_position_m=float(x[0]))):
        assert np.array_equal(changed.forces(q, qd), changed.generalised_forces(q, qd)[0])
