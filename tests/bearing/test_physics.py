"""Physics of the double-sided bearing against what it did not produce: symmetry, a direct
perturbation of the pad solutions, the exact squeeze film of a long plate, the exact collar-tilt
identity of free-tilt pads, the limits of the condensed pad impedance, trends with oil
temperature and speed, and the bad inputs."""

import dataclasses
import math

import numpy as np
import pytest

from thrustdyn.case import build_bearing
from thrustdyn.bearing import (
    collar_tilting_stiffness,
    compute_curves,
    equilibrium_position,
    free_tilt_limit,
    reduced_coefficients,
    reduced_impedance,
    zero_load_equilibrium,
)
from thrustdyn.bearing.positions import MIN_EDGE_FRACTION
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.lubricant import Lubricant
from thrustdyn.pad import (
    PadGeometry,
    PadSolverOptions,
    condensed_pad_impedance,
    finite_difference_pad_coefficients,
    pad_dynamic_coefficients,
    pad_grid,
    solve_pad_film,
)

ISO = PadSolverOptions(thermal=False)


def _bearing(clearance_um=260.0, speed_rpm=14000.0, inlet_temperature_C=55.0, options=ISO, **kw):
    return build_bearing("decamillo-2", clearance_um=clearance_um,
                         speed_rpm=speed_rpm, inlet_temperature_C=inlet_temperature_C,
                         pad_options=options, **kw)


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("bearing-cache")


@pytest.fixture(autouse=True, scope="module")
def _private_default_cache(cache_dir):
    """Calls without cache_dir use $THRUSTDYN_CACHE_DIR: keep it out of the user's home."""
    import os

    old = os.environ.get("THRUSTDYN_CACHE_DIR")
    os.environ["THRUSTDYN_CACHE_DIR"] = str(cache_dir / "default")
    yield
    if old is None:
        os.environ.pop("THRUSTDYN_CACHE_DIR", None)
    else:
        os.environ["THRUSTDYN_CACHE_DIR"] = old


@pytest.fixture(scope="module")
def thd(cache_dir):
    """THD curves of bearing #2 at the paper's nominal point (cl 260 µm), 21 positions."""
    bearing = _bearing(options=PadSolverOptions())
    return bearing, compute_curves(bearing, n_positions=21, workers=2, cache_dir=cache_dir)


def _pad_load(bearing, geometry, film):
    return solve_pad_film(geometry, bearing.lubricant, film_m=film,
                          speed_rad_s=bearing.speed_rad_s,
                          inlet_temperature_K=bearing.inlet_temperature_K,
                          options=bearing.pad_options).load_N


# -- symmetry, monotonicity, positivity -------------------------------------------------------
def test_identical_sides_force_odd_damping_even(thd):
    bearing, curves = thd
    cl = curves.clearance_m
    w_mid = curves.side_load(cl / 2)[0]
    assert abs(float(curves.force(cl / 2)[0])) <= 1e-9 * w_mid
    d = np.linspace(0.0, 0.999 * (cl / 2 - curves.x_min_m), 37)
    f_plus, f_minus = curves.force(cl / 2 + d)[0], curves.force(cl / 2 - d)[0]
    np.testing.assert_allclose(f_plus, -f_minus, rtol=1e-9, atol=1e-9 * w_mid)
    c_plus, c_minus = curves.damping(cl / 2 + d)[0], curves.damping(cl / 2 - d)[0]
    np.testing.assert_allclose(c_plus, c_minus, rtol=1e-9)
    assert zero_load_equilibrium(curves).x_m == pytest.approx(cl / 2, rel=1e-9)


def test_force_strictly_decreasing_stiffness_damping_positive_and_growing(thd):
    _, curves = thd
    cl = curves.clearance_m
    x = np.linspace(curves.x_min_m, curves.x_max_m, 2001)
    f, df = curves.force(x)
    c, _ = curves.damping(x)
    assert np.all(np.diff(f) < 0) and np.all(df < 0) and np.all(c > 0)
    k = -df
    lower, upper = x < cl / 2, x > cl / 2
    # both grow as a side closes: monotone away from the middle, and by a large factor
    assert np.all(np.diff(k[lower]) < 0) and np.all(np.diff(k[upper]) > 0)
    assert np.all(np.diff(c[lower]) < 0) and np.all(np.diff(c[upper]) > 0)
    assert k[0] > 10 * k.min() and k[-1] > 10 * k.min() and c[0] > 10 * c.min()
    # the frozen-tilt damping the same table holds: positive and growing towards both ends too
    frozen = dataclasses.replace(curves, direct=curves.direct.with_damping("frozen"),
                                 reverse=curves.reverse.with_damping("frozen"), tilt_mode="frozen")
    c_frozen = frozen.damping(x)[0]
    assert np.all(c_frozen > 0) and not np.allclose(c_frozen, c, rtol=1e-3)
    assert np.all(np.diff(c_frozen[lower]) < 0) and np.all(np.diff(c_frozen[upper]) > 0)


def test_stiffness_from_interpolant_matches_direct_perturbation(thd):
    """k(x) of the table's interpolant vs −dF/dx from pad solves at x ± δ (THD), within 1 %,
    in the middle and half-way between the nodes nearest each end (where the forces grow
    fastest and a linear-in-x interpolant would be worst)."""
    bearing, curves = thd
    cl = curves.clearance_m
    g = bearing.direct
    nodes = curves.direct.position_m
    inner = [curves.x_min_m + frac * (curves.x_max_m - curves.x_min_m) for frac in (0.27, 0.43, 0.62)]
    ends = [0.5 * (nodes[0] + nodes[1]), cl - 0.5 * (nodes[0] + nodes[1])]
    assert ends[0] < 0.1 * cl  # really near the closing film
    for x in inner + ends:
        dx = 1e-4 * x
        f = [g.n_pads * (_pad_load(bearing, g, x + s) - _pad_load(bearing, g, cl - x - s))
             for s in (dx, -dx)]
        k_direct = -(f[0] - f[1]) / (2 * dx)
        assert float(curves.stiffness(x)) == pytest.approx(k_direct, rel=0.01)


def test_different_sides_add_their_own_pads(cache_dir):
    """Direct: bearing #1's 6 pads, reverse: bearing #2's 8 pads; F and C from pad solves."""
    from thrustdyn.case import build_pad_geometry

    bearing = build_bearing("decamillo-1", reverse="decamillo-2",
                            clearance_um=260, speed_rpm=14000,
                            inlet_temperature_C=55, pad_options=ISO)
    assert not bearing.identical_sides
    curves = compute_curves(bearing, n_positions=11, workers=2, cache_dir=cache_dir)
    cl, g1, g2 = bearing.clearance_m, bearing.direct, build_pad_geometry("decamillo-2")
    x = 0.37 * cl
    f = g1.n_pads * _pad_load(bearing, g1, x) - g2.n_pads * _pad_load(bearing, g2, cl - x)
    w_mid = g2.n_pads * _pad_load(bearing, g2, cl / 2)
    assert float(curves.force(x)[0]) == pytest.approx(f, abs=2e-3 * w_mid)
    eq = zero_load_equilibrium(curves)
    assert eq.direct_load_N == pytest.approx(eq.reverse_load_N, rel=1e-9)
    assert eq.x_m != pytest.approx(cl / 2, rel=1e-3)  # unequal sides: off-centre balance


# -- squeeze damping --------------------------------------------------------------------------
def test_squeeze_damping_of_long_parallel_pad_matches_exact_squeeze_film():
    """Parallel film (frozen zero tilt, no wedge: only the squeeze term acts) on a pad long in θ.

    1-D squeeze across the width L: d/dy(h³/(12μ) dp/dy) = dh/dt = −V, p(0) = p(L) = 0
    -> p = 6μV·y(L − y)/h³, F = ∫∫ p = μ·B·L³·V/h³ for a plate of length B. The finite plate
    (exact series, rectangle B x L): F·[1 − (192/π⁵)(L/B)·Σ_odd tanh(nπB/2L)/n⁵].
    """
    mu, h = 0.02, 50e-6
    r_in, r_out = 0.995, 1.005              # L = 10 mm radially, R/L = 100
    beta = 1.0                              # B = R·β = 1 m circumferentially: B/L = 100
    geometry = PadGeometry(n_pads=1, inner_radius_m=r_in, outer_radius_m=r_out,
                           pad_angle_deg=math.degrees(beta))
    oil = Lubricant(name="iso", nu1_cSt=30.0, nu2_cSt=5.0, constant_viscosity_Pa_s=mu)
    options = PadSolverOptions(thermal=False, n_r=21, n_theta=401)
    L, B = r_out - r_in, 0.5 * (r_in + r_out) * beta
    f_long = mu * B * L**3 / h**3
    series = sum(math.tanh(n * math.pi * B / (2 * L)) / n**5 for n in range(1, 40, 2))
    f_rect = f_long * (1 - 192 / math.pi**5 * (L / B) * series)
    kw = dict(film_m=h, speed_rad_s=100.0, inlet_temperature_K=320.0, options=options,
              tilt=(0.0, 0.0))
    sol = solve_pad_film(geometry, oil, **kw)
    assert sol.load_N == pytest.approx(0.0, abs=1e-9)   # no wedge, no hydrodynamic load
    v = 1e-4
    approach = solve_pad_film(geometry, oil, squeeze_velocity_m_s=-v, **kw).load_N / v
    for c in (sol.squeeze_coefficient_N_s_m, approach):
        assert c == pytest.approx(f_rect, rel=3e-3)
        assert c == pytest.approx(f_long, rel=0.01)


def test_frozen_squeeze_coefficient_is_the_small_velocity_limit():
    """Finite squeeze velocities converge to the exact linearisation (two steps, ratio 10)."""
    bearing = _bearing()
    g, h = bearing.direct, 100e-6
    kw = dict(speed_rad_s=bearing.speed_rad_s, inlet_temperature_K=bearing.inlet_temperature_K,
              options=ISO)
    sol = solve_pad_film(g, bearing.lubricant, film_m=h, **kw)
    frozen = dict(film_m=h, tilt=(sol.pitch_rad, sol.roll_rad), **kw)
    for v in (1e-3, 1e-4):
        w = [solve_pad_film(g, bearing.lubricant, squeeze_velocity_m_s=s, **frozen).load_N
             for s in (v, -v)]
        assert -(w[0] - w[1]) / (2 * v) == pytest.approx(sol.squeeze_coefficient_N_s_m, rel=1e-4)


def test_pad_coefficients_two_methods_and_free_tilt_damping_by_quasi_static_squeeze():
    bearing = _bearing()
    g, lub, h = bearing.direct, bearing.lubricant, 90e-6
    kw = dict(speed_rad_s=bearing.speed_rad_s, inlet_temperature_K=bearing.inlet_temperature_K,
              options=ISO)
    sol = solve_pad_film(g, lub, film_m=h, **kw)
    K, C = pad_dynamic_coefficients(g, lub, sol, ISO)
    K_fd, C_fd = finite_difference_pad_coefficients(g, lub, sol, **kw)
    scale_K = np.abs(K).max(axis=0)
    np.testing.assert_allclose(K / scale_K, K_fd / scale_K, atol=1e-4)
    np.testing.assert_allclose(C / np.abs(C).max(axis=0), C_fd / np.abs(C).max(axis=0), atol=1e-6)
    w = np.array([0.0, 50.0, 5e3, 5e5])
    # the bearing layer's reduced impedance is the pad layer's one condensation's axial entry
    np.testing.assert_allclose(reduced_impedance(K, C, g.pad_inertia_kg_m2, w),
                               condensed_pad_impedance(K, C, w, g.pad_inertia_kg_m2)[:, 0, 0],
                               rtol=1e-14)
    # c0 independently: massless pads follow the motion, tilt rates α' = dα/dh·ḣ squeeze too
    dh = 1e-4 * h
    up, down = (solve_pad_film(g, lub, film_m=h + s, **kw) for s in (dh, -dh))
    dpitch = (up.pitch_rad - down.pitch_rad) / (2 * dh)
    droll = (up.roll_rad - down.roll_rad) / (2 * dh)
    grid = pad_grid(g, ISO)
    v = 1e-5
    field = v * (1.0 + dpitch * grid.pitch_arm_m + droll * grid.roll_arm_m)
    w_sq = [solve_pad_film(g, lub, film_m=h, squeeze_velocity_m_s=s * field, **kw).load_N
            for s in (1.0, -1.0)]
    c_quasi_static = -(w_sq[0] - w_sq[1]) / (2 * v)
    k0, c0 = free_tilt_limit(K, C)
    assert c0 == pytest.approx(c_quasi_static, rel=1e-4)
    assert k0 == pytest.approx(2 * sol.load_N / h, rel=1e-6)  # isoviscous free pad: W ∝ 1/h²
    assert c0 > 1.05 * C[0, 0]  # free and frozen damping differ: the option matters


def test_reduced_coefficients_tend_to_free_and_frozen_curves(cache_dir):
    bearing = _bearing()
    free = compute_curves(bearing, n_positions=11, workers=1, cache_dir=cache_dir)
    frozen = compute_curves(bearing, n_positions=11, workers=1, cache_dir=cache_dir,
                            tilt_mode="frozen")
    x = float(free.position_m[3])  # a table node: the curves hold the pad values there
    cl = bearing.clearance_m
    k_lo, c_lo = reduced_coefficients(bearing, x, 1e-3)
    assert c_lo == pytest.approx(float(free.damping(x)[0]), rel=1e-6)
    g = bearing.direct
    dx = 1e-5 * x
    f = [g.n_pads * (_pad_load(bearing, g, x + s) - _pad_load(bearing, g, cl - x - s))
         for s in (dx, -dx)]
    assert k_lo == pytest.approx(-(f[0] - f[1]) / (2 * dx), rel=1e-5)
    k_hi, c_hi = reduced_coefficients(bearing, x, 1e9)
    assert c_hi == pytest.approx(float(frozen.damping(x)[0]), rel=1e-5)
    # k(ω → ∞) = Σ_sides N·(K_hh − C_ht·C_th/J): K_hh by direct solves at frozen pad tilt
    from thrustdyn.bearing.reduced import side_pad_coefficients

    k_inf = 0.0
    for film in (x, cl - x):
        sol = solve_pad_film(g, bearing.lubricant, film_m=film, speed_rad_s=bearing.speed_rad_s,
                             inlet_temperature_K=bearing.inlet_temperature_K, options=ISO)
        held = [solve_pad_film(g, bearing.lubricant, film_m=film + s,
                               tilt=(sol.pitch_rad, sol.roll_rad),
                               speed_rad_s=bearing.speed_rad_s,
                               inlet_temperature_K=bearing.inlet_temperature_K,
                               options=ISO).load_N for s in (1e-5 * film, -1e-5 * film)]
        K, C = side_pad_coefficients(bearing, g, film)
        k_hh = -(held[0] - held[1]) / (2e-5 * film)
        assert K[0, 0] == pytest.approx(k_hh, rel=1e-5)
        k_inf += g.n_pads * (k_hh - C[0, 1:] @ C[1:, 0] / g.pad_inertia_kg_m2)
    assert k_hi == pytest.approx(k_inf, rel=1e-5)
    k, c = reduced_coefficients(bearing, x, np.array([1e-3, 1e2, 1e4, 1e9]))
    assert k.shape == (4,) and np.all(c > 0)
    assert abs(c_hi - c_lo) > 0.05 * c_hi


# -- collar tilting stiffness -----------------------------------------------------------------
def _tilt_expected(geometry, k_pad, axis):
    """Free-tilt pads absorb the tilt plane's slope: only the pivot film changes, by γ·y_p, and
    the pad force acts at the pivot, so K = k_pad·Σ_k y_p,k² with y_p = r_p·sin(φ_k + θ_p − ψ)."""
    phi = 2 * np.pi * np.arange(geometry.n_pads) / geometry.n_pads + geometry.pivot_theta_rad
    return k_pad * np.sum((geometry.pivot_radius_m * np.sin(phi - axis)) ** 2)


def _k_pad(bearing, geometry, film):
    dh = 1e-5 * film
    return -(_pad_load(bearing, geometry, film + dh) - _pad_load(bearing, geometry, film - dh)) / (2 * dh)


def test_tilting_stiffness_positive_isotropic_and_exact_for_free_pads():
    bearing = _bearing()
    cl = bearing.clearance_m
    x = 0.4 * cl
    t0 = collar_tilting_stiffness(bearing, x)
    t1 = collar_tilting_stiffness(bearing, x, axis_angle_rad=0.7)
    g = bearing.direct
    assert t0.direct_Nm_rad > 0 and t0.reverse_Nm_rad > 0
    assert t0.direct_Nm_rad > t0.reverse_Nm_rad  # the thinner film is stiffer
    # 8 pads: isotropic exactly in the linear limit; ψ-dependence enters at O((γr/h)^6) only
    assert t1.total_Nm_rad == pytest.approx(t0.total_Nm_rad, rel=1e-6)
    for k_side, film in ((t0.direct_Nm_rad, x), (t0.reverse_Nm_rad, cl - x)):
        expected = _tilt_expected(g, _k_pad(bearing, g, film), 0.0)
        assert k_side == pytest.approx(expected, rel=1e-3)
        assert expected == pytest.approx(0.5 * g.n_pads * g.pivot_radius_m**2
                                         * _k_pad(bearing, g, film), rel=1e-12)
    # no net axial force from a small pure tilt at first order (Σ_k sin φ_k = 0)
    scale = g.n_pads * _k_pad(bearing, g, x) * g.outer_radius_m
    assert abs(t0.direct_force_per_tilt_N_rad) < 1e-6 * scale
    assert abs(t0.reverse_force_per_tilt_N_rad) < 1e-6 * scale


def test_two_pad_bearing_is_anisotropic_as_predicted():
    """With N = 2 the Σ cos 2φ_k terms survive: the isotropy test above can fail."""
    two = PadGeometry(n_pads=2, inner_radius_m=0.067, outer_radius_m=0.1335, pad_angle_deg=38.18,
                      pad_inertia_kg_m2=6.763e-4)
    bearing = _bearing().with_changes(direct=two)
    x = 0.5 * bearing.clearance_m
    k_pad = _k_pad(bearing, two, x)
    values = []
    for axis in (0.0, 0.9):
        t = collar_tilting_stiffness(bearing, x, axis_angle_rad=axis)
        assert t.direct_Nm_rad == pytest.approx(_tilt_expected(two, k_pad, axis), rel=1e-3)
        values.append(t.total_Nm_rad)
    assert abs(values[0] - values[1]) > 0.1 * max(values)


def test_tilting_stiffness_identity_holds_with_thd():
    bearing = _bearing(options=PadSolverOptions())
    x = 0.5 * bearing.clearance_m
    t = collar_tilting_stiffness(bearing, x, workers=2)
    g = bearing.direct
    assert t.direct_Nm_rad == pytest.approx(_tilt_expected(g, _k_pad(bearing, g, x), 0.0), rel=2e-3)


# -- trends --------------------------------------------------------------------------------------
def test_hotter_oil_lowers_force_and_damping_faster_collar_raises_force(cache_dir):
    """THD, cl 600 µm (paper Figs. 17, 19); damping with free tilt (the default) and frozen."""
    thd = PadSolverOptions()
    kw = dict(n_positions=11, workers=2, cache_dir=cache_dir)
    base = compute_curves(_bearing(600, 14000, 50, thd), **kw)
    hot = compute_curves(_bearing(600, 14000, 70, thd), **kw)
    fast = compute_curves(_bearing(600, 15000, 50, thd), **kw)
    lo = max(c.x_min_m for c in (base, hot, fast))
    x = np.linspace(lo, 0.45 * base.clearance_m, 9)  # direct side loaded: F > 0
    f0, f_hot, f_fast = (c.force(x)[0] for c in (base, hot, fast))
    assert np.all(f0 > 0) and np.all(f_hot < f0) and np.all(f_fast > f0)
    assert np.all(hot.side_load(x)[0] < base.side_load(x)[0])
    x_all = np.linspace(lo, base.clearance_m - lo, 15)
    assert np.all(hot.damping(x_all)[0] < base.damping(x_all)[0])
    for side in ("direct", "reverse"):  # the frozen-tilt column of the same tables
        c_hot, c_base = (getattr(c, side).damping_frozen_N_s_m for c in (hot, base))
        assert np.all(c_hot < c_base)
    assert np.all(fast.side_load(x)[0] > base.side_load(x)[0])


# -- equilibria, cache, pivot hook, bad input ---------------------------------------------------
def test_equilibrium_carries_the_load_and_refuses_beyond_capacity(thd):
    bearing, curves = thd
    eq = equilibrium_position(curves, 20e3)
    w_dir = bearing.direct.n_pads * _pad_load(bearing, bearing.direct, eq.x_m)
    w_rev = bearing.direct.n_pads * _pad_load(bearing, bearing.direct, curves.clearance_m - eq.x_m)
    assert w_dir - w_rev == pytest.approx(20e3, rel=2e-3)  # the pads, not the table, carry it
    capacity = float(curves.force(curves.x_min_m)[0])
    with pytest.raises(FilmClosureError):
        equilibrium_position(curves, 1.5 * capacity)


def test_cached_curve_needs_no_pad_solve(tmp_path, monkeypatch, capsys):
    """The same 41-position curve again comes from the disk cache with no pad solve, equal to
    the first (its cost, <= 0.1 s, is a benchmark: benchmarks/bench_bearing.py, not a timed
    unit test)."""
    import thrustdyn.bearing.compute as compute_module

    bearing = _bearing()
    first = compute_curves(bearing, n_positions=41, workers=2, cache_dir=tmp_path, progress=True)
    assert "bearing curve" in capsys.readouterr().err  # the progress bar of the cold run

    def no_solve(task):
        raise AssertionError("the pad solver ran although the curve is cached")

    monkeypatch.setattr(compute_module, "solve_side_run", no_solve)
    again = compute_curves(bearing, n_positions=41, workers=2, cache_dir=tmp_path)
    x = np.linspace(first.x_min_m, first.x_max_m, 7)
    np.testing.assert_array_equal(again.force(x)[0], first.force(x)[0])
    with pytest.raises(AssertionError):  # another inlet temperature is another key
        compute_curves(_bearing(inlet_temperature_C=56.0), n_positions=41, workers=1, cache_dir=tmp_path)


def test_linear_pivot_in_series_softens_the_side():
    from thrustdyn.bearing.pivot import LinearPivot

    k_p = 2e9  # per pad [N/m]
    rigid = compute_curves(_bearing(), n_positions=21, workers=1, use_cache=False)
    soft = compute_curves(_bearing(pivot=LinearPivot(pad_stiffness_N_m=k_p)), n_positions=21,
                          workers=1, use_cache=False)
    n = rigid.direct.n_pads
    film, w_side = rigid.direct.film_m[8], rigid.direct.load_N[8]  # a node of both tables
    j = int(np.flatnonzero(soft.direct.film_m == film)[0])
    assert soft.direct.load_N[j] == w_side
    assert soft.direct.position_m[j] == pytest.approx(film - (w_side / n) / k_p, rel=1e-12)
    k_film = -float(rigid.direct.load_curve(film)[1])
    k_soft = -float(soft.direct.load_curve(soft.direct.position_m[j])[1])
    assert k_soft == pytest.approx(1 / (1 / k_film + 1 / (n * k_p)), rel=0.01)
    # the bearing at zero load: each side at s = cl/2, i.e. at the film h* = cl/2 + δ(W(h*))
    from scipy.optimize import brentq

    cl = rigid.clearance_m
    load = lambda h: float(rigid.direct.load_curve(h)[0])  # noqa: E731
    h_star = brentq(lambda h: h - load(h) / n / k_p - cl / 2, cl / 2, 0.95 * cl)
    k_side = -float(rigid.direct.load_curve(h_star)[1])
    eq_soft = zero_load_equilibrium(soft)
    assert eq_soft.x_m == pytest.approx(cl / 2, rel=1e-9)
    assert eq_soft.direct_film_m == pytest.approx(h_star, rel=1e-4)
    assert eq_soft.stiffness_N_m == pytest.approx(2 / (1 / k_side + 1 / (n * k_p)), rel=0.01)


def test_tilting_stiffness_with_compliant_pivots_is_in_series():
    from thrustdyn.bearing.pivot import LinearPivot

    bearing = _bearing(pivot=LinearPivot(pad_stiffness_N_m=2e9))
    curves = compute_curves(bearing, n_positions=21, workers=1, use_cache=False)
    x = zero_load_equilibrium(curves).x_m
    with pytest.raises(InputError):
        collar_tilting_stiffness(bearing, x)  # needs the curves to find the films
    t = collar_tilting_stiffness(bearing, x, curves=curves)
    g = bearing.direct
    k_series = -float(curves.direct.load_curve(x)[1])  # side stiffness film + pivots
    assert t.direct_film_m > x  # the pivots deflect: the film is thicker than the position
    assert t.direct_Nm_rad == pytest.approx(0.5 * g.pivot_radius_m**2 * k_series, rel=2e-3)
    rigid = collar_tilting_stiffness(bearing.with_changes(pivot=None), x)
    assert t.total_Nm_rad < rigid.total_Nm_rad


def test_bad_input_named_errors(thd):
    bearing, curves = thd
    for clearance_um in (0.0, -260.0):
        with pytest.raises(InputError):
            _bearing(clearance_um=clearance_um)
    with pytest.raises(InputError):
        bearing.with_changes(clearance_m=0.0)
    cl = curves.clearance_m
    for x in (0.0, -1e-6, cl, 1.2 * cl):
        with pytest.raises(InputError):
            curves.force(x)
        with pytest.raises(InputError):
            collar_tilting_stiffness(bearing, x)
        with pytest.raises(InputError):
            reduced_coefficients(bearing, x, 100.0)
    with pytest.raises(InputError):
        compute_curves(bearing, tilt_mode="sometimes")
    with pytest.raises(InputError):
        compute_curves(bearing, n_positions=2)
    with pytest.raises(InputError):
        compute_curves(bearing, workers=0, use_cache=False, n_positions=5)
    with pytest.raises(FilmClosureError):
        equilibrium_position(curves, -10 * float(curves.force(curves.x_min_m)[0]))
    # just beyond what the table carries before a film closes: named error on both sides
    f_lo, f_hi = float(curves.force(curves.x_min_m)[0]), float(curves.force(curves.x_max_m)[0])
    for load in (1.001 * f_lo, 1.001 * f_hi):
        with pytest.raises(FilmClosureError) as info:
            equilibrium_position(curves, load)
        assert info.value.value == load and np.isfinite(info.value.limit)
    for bad in (np.nan, np.inf):  # not a NaN result: a named error
        with pytest.raises(InputError):
            equilibrium_position(curves, bad)
        with pytest.raises(InputError):
            curves.damping(bad)
        with pytest.raises(InputError):
            _bearing(clearance_um=bad)
    with pytest.raises(InputError):
        compute_curves(bearing, edge_fraction=0.5)
    for tiny in (1.175494351e-38, 0.5 * MIN_EDGE_FRACTION):  # an edge film of no physical
        # size, whose position would round to the face (found by the CLI property test)
        with pytest.raises(InputError) as info:
            compute_curves(bearing, edge_fraction=tiny)
        assert info.value.field == "edge_fraction"


@pytest.mark.slow
def test_interpolated_stiffness_converges_with_the_table():
    """THD (not a pure power law): the k(x) error vs pad perturbation falls at least as Δ² (the
    cubic's derivative gives ≈ Δ³) when the table is refined from 11 to 21 positions (at 41 the
    error, ~1e-5, meets the noise floor of the pad solver's tolerances)."""
    bearing = _bearing(options=PadSolverOptions())
    cl, g = bearing.clearance_m, bearing.direct
    xs = np.array([0.1, 0.23, 0.37, 0.513, 0.61, 0.77, 0.9]) * cl

    def force(x):
        return g.n_pads * (_pad_load(bearing, g, x) - _pad_load(bearing, g, cl - x))

    k_direct = np.array([-(force(x + 1e-5 * x) - force(x - 1e-5 * x)) / (2e-5 * x) for x in xs])
    errors = [np.max(np.abs(compute_curves(bearing, n, workers=2, use_cache=False).stiffness(xs)
                            / k_direct - 1)) for n in (11, 21)]
    assert errors[1] < 1e-3
    assert errors[0] / errors[1] > 4.0


def test_warm_started_runs_equal_cold_solves():
    """Films solved along a warm-started run (tilts, temperature, cavitation set of the previous
    film) give the cold, independent solves' outputs within 1e-4 (THD, both directions)."""
    from thrustdyn.bearing.positions import position_grid
    from thrustdyn.bearing.side_curve import run_tasks, side_tasks, solve_side_point, solve_side_run

    bearing = build_bearing("decamillo-2", clearance_um=260.0, speed_rpm=14000.0,
                            inlet_temperature_C=55.0)  # THD
    films = position_grid(bearing.clearance_m, 15, 0.03 * bearing.clearance_m)[:8]
    cold = np.array([solve_side_point(t) for t in side_tasks(bearing, bearing.direct, films, True)])
    tasks, order = run_tasks(bearing, bearing.direct, films, True, 2)
    assert [len(t[2]) for t in tasks] == [4, 4]
    assert tasks[0][2][0] > tasks[0][2][-1]  # each run starts at its film nearest mid-float
    warm = np.full_like(cold, np.nan)
    for task, idx in zip(tasks, order):
        warm[idx] = solve_side_run(task)[:, :7]
    assert np.isfinite(cold[:, 0]).sum() >= 7  # the thinnest film may be beyond the pads
    np.testing.assert_allclose(warm, cold, rtol=1e-4)  # NaN rows (unsolved) alike


def test_tilting_stiffness_from_half_the_pads_equals_every_pad_solved():
    """With an even number of pads only half are solved (the opposite pad under ±γ is the
    same pad under ∓γ): the sum over every pad, each solved here, gives the same stiffness."""
    from thrustdyn.bearing.tilting import (
        _pad_tilt_task, default_tilt_step, side_tilting_stiffness,
    )

    bearing = _bearing()
    g, film = bearing.direct, 0.4 * bearing.clearance_m
    gamma = default_tilt_step(g, film)
    moments = np.array([[_pad_tilt_task((g, bearing.lubricant, film, bearing.speed_rad_s,
                                         bearing.inlet_temperature_K, bearing.pad_options,
                                         2.0 * math.pi * k / g.n_pads, 0.3, s * gamma,
                                         bearing.oil_supply))[0] for s in (1.0, -1.0)]
                         for k in range(g.n_pads)])
    every_pad = -np.sum(moments[:, 0] - moments[:, 1]) / (2.0 * gamma)
    k_side, dw = side_tilting_stiffness(bearing, g, film, axis_angle_rad=0.3, use_cache=False)
    assert g.n_pads % 2 == 0
    assert k_side == pytest.approx(every_pad, rel=1e-12)
    assert dw == 0.0
