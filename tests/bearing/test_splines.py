"""The tables' splines: scipy builds them (CubicSpline not-a-knot, PchipInterpolator), the
bearing cache stores their breakpoints and coefficients, and bearing/splines.py evaluates them
with NumPy. Checked against scipy's own PPoly evaluation on random data, the stored
coefficients against scipy's bit for bit, and the interpolants' choice of spline against what
each must do (reproduce a cubic, keep monotone data monotone)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline, PchipInterpolator

from thrustdyn.bearing.cache import ResultCache
from thrustdyn.bearing.compute import side_table_with_splines
from thrustdyn.bearing.curves import SideTable
from thrustdyn.bearing.interpolation import LogLogCurve, SignedLogCurve, _piece
from thrustdyn.bearing.splines import PiecewiseCubic, from_scipy
from thrustdyn.errors import InputError


def _roundoff_scale(c: np.ndarray, t: np.ndarray, nu: int) -> np.ndarray:
    """Σ_k |term k| of the polynomial (nu = 0) or of its derivative (nu = 1) at t: the scale
    of the round-off of any evaluation order."""
    powers = np.arange(3, -1, -1)[:, None]
    if nu == 0:
        return np.sum(np.abs(c) * np.abs(t) ** powers, axis=0)
    return np.sum(np.abs(c[:3] * powers[:3]) * np.abs(t) ** (powers[:3] - 1), axis=0)


tables = st.integers(2, 24).flatmap(lambda n: st.tuples(
    st.lists(st.floats(1e-3, 1.0), min_size=n, max_size=n),
    st.lists(st.floats(-1e3, 1e3), min_size=n, max_size=n),
    st.lists(st.floats(-0.1, 1.1), min_size=1, max_size=40)))


@settings(max_examples=200, deadline=None)
@given(tables)
def test_the_evaluator_agrees_with_scipys_ppoly_to_round_off(table):
    gaps, y, where = (np.array(v) for v in table)
    x = np.cumsum(gaps) - 0.5
    y = np.array(y)
    at = x[0] + where * (x[-1] - x[0])  # inside, and a little beyond each end
    for spline in [PchipInterpolator(x, y)] + ([CubicSpline(x, y)] if x.size >= 4 else []):
        ours = from_scipy(spline)
        i = np.clip(np.searchsorted(x, at, side="right") - 1, 0, x.size - 2)
        c, t = spline.c[:, i], at - x[i]
        for nu in (0, 1):
            scale = _roundoff_scale(c, t, nu)
            assert np.all(np.abs(ours(at, nu) - spline(at, nu)) <= 1e-13 * scale + 1e-300)


def test_the_pieces_are_scipys_coefficients_bit_for_bit():
    s = np.geomspace(2e-6, 3e-4, 11)
    y = 1e3 * (s / 1e-4) ** -2.1 * (1.0 + 0.2 * np.sin(np.log(s)))
    curve = LogLogCurve(s, y)
    expected = CubicSpline(np.log(s), np.log(y))
    (piece,) = curve.pieces
    assert piece.kind == "not-a-knot"
    assert np.array_equal(piece.x, expected.x) and np.array_equal(piece.c, expected.c)
    # two pieces joined at a kink: each its own scipy spline
    kinked = LogLogCurve(s, y, kinks=(s[5],))
    for piece, part in zip(kinked.pieces, (slice(0, 6), slice(5, None))):
        expected = CubicSpline(np.log(s[part]), np.log(y[part]))
        assert np.array_equal(piece.c, expected.c)
    # signed: u = asinh(y/y_ref) against log s
    signed = SignedLogCurve(s, y - y[4])
    scipy_class = {"not-a-knot": CubicSpline, "pchip": PchipInterpolator}[signed.pieces[0].kind]
    expected = scipy_class(np.log(s), np.arcsinh((y - y[4]) / signed.y_ref))
    assert np.array_equal(signed.pieces[0].c, expected.c)


def test_given_pieces_give_the_same_bits_and_foreign_ones_are_refused():
    s = np.geomspace(2e-6, 3e-4, 9)
    y = 1e3 + np.arange(9.0) ** 2
    built = LogLogCurve(s, y, kinks=(s[4],))
    again = LogLogCurve(s, y, kinks=(s[4],), pieces=built.pieces)
    probe = np.geomspace(2e-6, 3e-4, 50)
    for a, b in zip(built(probe), again(probe)):
        assert np.array_equal(a, b)
    with pytest.raises(InputError, match="pieces"):
        LogLogCurve(s, 2.0 * y, kinks=(s[4],), pieces=built.pieces)  # other values
    with pytest.raises(InputError, match="pieces"):
        LogLogCurve(s, y, pieces=built.pieces)  # two pieces for one


def test_a_cubic_is_reproduced_and_monotone_data_stay_monotone():
    x = np.array([0.0, 0.4, 1.1, 1.5, 2.6, 3.0])
    cubic = lambda s: 1.0 - 2.0 * s + 0.5 * s ** 2 - 0.25 * s ** 3  # noqa: E731
    spline = _piece(x, cubic(x))
    assert spline.kind == "not-a-knot"
    dense = np.linspace(0.0, 3.0, 97)
    assert np.allclose(spline(dense), cubic(dense), atol=1e-13)
    assert np.allclose(spline(dense, 1), -2.0 + dense - 0.75 * dense ** 2, atol=1e-12)
    step = np.array([0.0, 0.0, 0.1, 5.0, 5.1, 5.1]) + 1e-3 * x  # a C² spline overshoots
    shaped = _piece(x, step)
    assert shaped.kind == "pchip"
    assert np.all(np.diff(shaped(dense)) >= -1e-15)
    line = _piece(x[:2], np.array([1.0, 3.0]))
    assert np.allclose(line(dense[:20]), 1.0 + 5.0 * dense[:20])


def _table(n=9) -> SideTable:
    s = np.geomspace(5e-6, 2e-4, n)
    load = 4e4 * (s / 1e-5) ** -1.8
    damping = 3e5 * (s / 1e-5) ** -2.7 - 10.0  # positive
    ones = np.ones(n)
    return SideTable(position_m=s, film_m=1.01 * s, load_N=load, damping_N_s_m=damping,
                     damping_frozen_N_s_m=damping, damping_free_N_s_m=0.9 * damping,
                     h_min_m=0.5 * s, p_max_Pa=1e6 * ones, T_max_K=330.0 * ones, n_pads=6,
                     onset_position_m=float(s[3]))


def test_the_cache_stores_scipys_splines_and_reads_them_back(tmp_path):
    cache = ResultCache(tmp_path)
    table = _table()
    first = side_table_with_splines(table, cache)
    assert len(list(tmp_path.glob("*.npz"))) == 1
    second = side_table_with_splines(table, cache)  # read back, verified
    assert second.splines is not None
    probe = np.geomspace(5e-6, 2e-4, 40)
    for name in SideTable.INTERPOLANTS:
        fresh = getattr(table, name)  # built by scipy from the columns
        for p, q, r in zip(fresh.pieces, first.splines[name], second.splines[name]):
            assert isinstance(r, PiecewiseCubic)
            assert np.array_equal(p.c, r.c) and np.array_equal(p.x, r.x) and p.kind == r.kind
            assert np.array_equal(q.c, r.c)
        for a, b in zip(fresh(probe), getattr(second, name)(probe)):
            assert np.array_equal(a, b)
    # the other tilt mode's damping is another column: its spline is not the stored one
    frozen = second.with_damping("free")
    assert "damping_curve" not in frozen.splines
    assert np.array_equal(frozen.damping_curve.pieces[0].c,
                          CubicSpline(np.log(table.position_m[:4]),
                                      np.log(table.damping_free_N_s_m[:4])).c)


def test_an_entry_of_another_layout_or_foreign_splines_is_rebuilt_by_scipy(tmp_path):
    from thrustdyn.bearing.cache import CacheEntry
    from thrustdyn.bearing.compute import _splines_entry, _splines_key
    from thrustdyn.errors import StoreWarning

    cache = ResultCache(tmp_path)
    table = _table()
    key = _splines_key(table)
    # an entry of another layout under the key (no coefficients): set aside, rebuilt
    cache.put(key, CacheEntry({"position_m": (("node",), table.position_m)}))
    with pytest.warns(StoreWarning, match="lacks the variables"):
        rebuilt = side_table_with_splines(table, cache)
    assert list(tmp_path.glob("*.npz.bad"))
    expected = CubicSpline(np.log(table.position_m[:4]), np.log(table.load_N[:4])).c
    assert np.array_equal(rebuilt.splines["load_curve"][0].c, expected)
    # a checksummed entry whose splines do not interpolate the table: not used, rebuilt
    foreign = {name: tuple(PiecewiseCubic(p.x, 1.5 * p.c, p.kind) for p in pieces)
               for name, pieces in rebuilt.splines.items()}
    cache.put(key, _splines_entry(table, foreign))
    again = side_table_with_splines(table, cache)
    assert np.array_equal(again.splines["load_curve"][0].c, expected)
    assert np.array_equal(cache.get(key)["load_curve_coef"][:, :3], expected)  # stored again
