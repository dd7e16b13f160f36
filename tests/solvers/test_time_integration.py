"""Time integration vs harmonic balance: stable branches agree, the unstable one is left."""

import numpy as np
import pytest

from support.hb_systems import Duffing, LinearWithStop, branch_solutions_at
from support.analytic_bearing import InverseSquareBearing
from thrustdyn.errors import FilmClosureError, InputError
from thrustdyn.models.axial.one_mass import OneMassAxialModel
from thrustdyn.solvers.continuation import frequency_response
from thrustdyn.solvers.harmonic_balance import FourierBasis
from thrustdyn.solvers.time_integration import (
    LinearSweep, SineExcitation, TrapezoidLoad, cycle_envelope, integrate, steady_amplitude,
    stepped_sine,
)


@pytest.fixture(scope="module")
def duffing_frf():
    return frequency_response(Duffing(), (0.5, 1.6), harmonics=7)


def _state_at(C, w, basis):
    """x(0), v(0) of the HB solution with coefficients C at ω."""
    E = basis.matrix(np.array([0.0]))
    return (E @ C)[0], w * (E @ (basis.D @ C))[0]


def test_duffing_stable_branches_agree_with_integration(duffing_frf):
    r = duffing_frf
    basis = FourierBasis(7, r.n_samples)
    sys = Duffing()
    n_checked = 0
    for w in (0.8, 1.2, 1.45):
        for a_hb, stable, C in branch_solutions_at(r, w, sys):
            if not stable:
                continue
            x0, v0 = _state_at(C, w, basis)
            a_ti, *_ = steady_amplitude(sys, w, 1.02 * x0, v0, settle_cycles=20, rel_tol=1e-4)
            assert a_ti[0] == pytest.approx(a_hb, rel=0.01)
            n_checked += 1
    assert n_checked == 4  # both stable branches at 1.2 (the bi-stable interval)


def test_integration_started_near_the_unstable_branch_leaves_it(duffing_frf):
    r = duffing_frf
    basis = FourierBasis(7, r.n_samples)
    branches = branch_solutions_at(r, 1.2, Duffing())
    stable_amps = [a for a, st, *_ in branches if st]
    (a_u, _, C), = [b for b in branches if not b[1]]
    assert len(stable_amps) == 2
    for eps in (1.01, 0.99):
        x0, v0 = _state_at(C, 1.2, basis)
        a_ti, *_ = steady_amplitude(Duffing(), 1.2, eps * x0, eps * v0, settle_cycles=60,
                                    rel_tol=1e-5)
        assert abs(a_ti[0] - a_u) > 0.05 * a_u  # the stable ones are 11 % and 82 % away
        assert min(abs(a_ti[0] - a) / a for a in stable_amps) < 0.01


def test_bearing_law_hb_agrees_with_integration():
    """Bearing-type law: 1/h² stiffening, singular at both films; light damping (ζ ≈ 1 %) so the
    peak bends over into a bi-stable interval; every stable HB solution is integrated."""
    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 3e3)
    model = OneMassAxialModel(213.0, (law, law), static_load_N=2000.0, excitation_N=700.0)
    w0 = 2 * np.pi * model.linearised().natural_frequency_Hz
    r = frequency_response(model, (0.6 * w0, 1.6 * w0), harmonics=7)
    assert r.success and len(r.folds) == 2
    assert r.amplitude_m.max() > 0.3 * 130e-6  # a good part of the half float
    i1, i2 = (f.index for f in r.folds)
    assert not r.stable[i1 + 1:i2].any() and i2 - i1 > 3  # between the folds: unstable
    assert r.stable[:i1].all() and r.stable[i2 + 1:].all()  # the others stable
    basis = FourierBasis(7, r.n_samples)
    w_mid = np.mean([f.omega_rad_s for f in r.folds])
    n_checked = 0
    for w in (0.9 * w0, w_mid, 1.4 * w0):
        for a_hb, stable, C in branch_solutions_at(r, w, model):
            if stable:
                x0, v0 = _state_at(C, w, basis)
                a_ti, *_ = steady_amplitude(model, w, x0 + 0.02 * a_hb, v0, settle_cycles=20,
                                            rel_tol=2e-4, rtol=1e-7)
                assert a_ti[0] == pytest.approx(a_hb, rel=0.01)
                n_checked += 1
    assert n_checked == 4  # two stable solutions in the bi-stable interval


class ExponentialBearing:
    """A bearing-type law stiffening exponentially, singular at both films: per side
    W(h) = W0·exp(β(h0/h − 1)), h0 = cl/2, F(x) = W(x) − W(cl − x); C(h) = C0·(h0/h)³ per side
    (an AxialForceLaw, for the solvers only)."""

    def __init__(self, clearance_m=260e-6, W0=1625.0, beta=2.0, C0=1.5e3):
        self.clearance_m, self.W0, self.beta, self.C0 = clearance_m, W0, beta, C0

    def _films(self, x):
        x = np.asarray(x, float)
        if not (x.min() > 0 and x.max() < self.clearance_m):
            raise FilmClosureError("film thickness [m]", float(x.min()), 0.0)
        return x, self.clearance_m - x

    def _side(self, h):
        h0 = self.clearance_m / 2
        with np.errstate(over="ignore"):  # the law is evaluated at the edge of its domain
            W = self.W0 * np.exp(self.beta * (h0 / h - 1))
        return W, -W * self.beta * h0 / h**2

    def force(self, x):
        h1, h2 = self._films(x)
        (W1, d1), (W2, d2) = self._side(h1), self._side(h2)
        return W1 - W2, d1 + d2

    def damping(self, x):
        h1, h2 = self._films(x)
        b = self.C0 * (self.clearance_m / 2) ** 3
        return b / h1**3 + b / h2**3, -3 * b / h1**4 + 3 * b / h2**4


def test_exponential_bearing_law_hb_agrees_with_integration():
    """Exponentially stiffening law singular at the films, loaded 2 kN (ζ ≈ 2 %): a bent peak;
    every stable HB solution at three frequencies is integrated, and a start next to the
    unstable solution ends on a stable one."""
    law = ExponentialBearing()
    model = OneMassAxialModel(213.0, (law, law), static_load_N=2000.0, excitation_N=700.0)
    w0 = 2 * np.pi * model.linearised().natural_frequency_Hz
    r = frequency_response(model, (0.6 * w0, 1.6 * w0), harmonics=7)
    assert r.success and len(r.folds) == 2
    assert r.amplitude_m.max() > 0.3 * 130e-6
    basis = FourierBasis(7, r.n_samples)
    w_mid = np.mean([f.omega_rad_s for f in r.folds])
    n_checked = 0
    for w in (0.9 * w0, w_mid, 1.55 * w0):
        branches = branch_solutions_at(r, w, model)
        stable = [a for a, st, _ in branches if st]
        for a_hb, st, C in branches:
            x0, v0 = _state_at(C, w, basis)
            if st:
                a_ti, *_ = steady_amplitude(model, w, x0 + 0.02 * a_hb, v0, settle_cycles=20,
                                            rel_tol=2e-4, rtol=1e-7)
                assert a_ti[0] == pytest.approx(a_hb, rel=0.01)
                n_checked += 1
            else:
                a_ti, *_ = steady_amplitude(model, w, x0 + 0.01 * a_hb, v0, settle_cycles=30,
                                            rel_tol=2e-4, rtol=1e-7)
                assert abs(a_ti[0] - a_hb) > 0.05 * a_hb
                assert min(abs(a_ti[0] - a) / a for a in stable) < 0.01
    assert n_checked == 4


def test_stepped_sine_shows_the_hysteresis(duffing_frf):
    r = duffing_frf
    res = stepped_sine(Duffing(), [1.1, 1.15, 1.2, 1.3], settle_cycles=30, rel_tol=3e-4, rtol=1e-7)
    up = dict(zip(res.omega_up_rad_s, res.amplitude_up_m[:, 0]))
    down = dict(zip(res.omega_down_rad_s, res.amplitude_down_m[:, 0]))
    for w in res.omega_up_rad_s:  # every step against the stable HB solutions at that ω
        stable = sorted(a for a, st, _ in branch_solutions_at(r, w, Duffing()) if st)
        assert len(stable) == (2 if 1.1157 < w < 1.2696 else 1)  # between the folds: two
        assert up[w] == pytest.approx(stable[-1], rel=0.01)   # sweep up: upper branch
        assert down[w] == pytest.approx(stable[0], rel=0.01)  # sweep down: lower branch
    assert up[1.2] > 1.5 * down[1.2]  # the hysteresis


def test_trapezoid_load_law():
    L = TrapezoidLoad(level_N=1000.0, t_start_s=1.0, ramp_up_s=2.0, hold_s=3.0, ramp_down_s=1.0,
                      base_N=100.0)
    t = np.array([0.0, 2.0, 3.0, 5.0, 6.5, 8.0])
    np.testing.assert_allclose(L(t), [100, 600, 1100, 1100, 600, 100])
    np.testing.assert_allclose(L.rate(t), [0, 500, 0, 0, -1000, 0])
    with pytest.raises(InputError):
        TrapezoidLoad(1.0, ramp_up_s=-1.0)


def test_sweep_phase_is_the_integral_of_omega():
    s = LinearSweep(1.0, 3.0, 10.0)
    t = 4.0
    assert s(t) == pytest.approx(np.sin(1.0 * t + 0.5 * 2.0 * t**2 / 10.0))
    assert s.omega(20.0) == 3.0


def test_envelope_of_a_pure_sine():
    t = np.linspace(0, 10, 10001)
    mids, p2p = cycle_envelope(t, 0.3 * np.sin(2 * np.pi * t), 1.0)
    assert mids.size == 10 and np.allclose(p2p, 0.6, rtol=1e-4)


def test_envelope_removes_the_drift_of_a_load_ramp():
    """sin + a linear drift of 0.5 per cycle (a ramp): detrended p2p is the sine's 2a to the
    sampling error of the extrema, ≤ 1 − cos(π/40) ≈ 3e-3 at 40 samples per cycle; the raw
    max − min is 6 % larger."""
    t = np.linspace(0, 10, 401)
    x = 0.3 * np.sin(2 * np.pi * t + 0.7) + 0.5 * t
    _, p2p = cycle_envelope(t, x, 1.0)
    np.testing.assert_allclose(p2p, 0.6, rtol=3.1e-3)
    _, raw = cycle_envelope(t, x, 1.0, detrend=False)
    assert np.all(raw > 0.62)


def test_load_ramp_in_loader_mode_follows_the_static_equilibria():
    """A slow load ramp without excitation: the shaft tracks u_eq(F) quasi-statically."""
    law = InverseSquareBearing.from_centred_stiffness(260e-6, 5e7, 7.3e3)
    model = OneMassAxialModel(213.0, (law, law), static_load_N=0.0, excitation_N=0.0)
    L = TrapezoidLoad(5000.0, ramp_up_s=0.1, hold_s=0.1, ramp_down_s=0.1)
    res = integrate(model, (0.0, 0.2), load_law=L, t_eval=np.array([0.2]))
    u_exp = model.with_static_load(5000.0).equilibrium_position_m
    # residual ring-down from the ramp's velocity jump (≈ 1 % of u, damped ~100× in the hold)
    assert res.x_m[0, -1] == pytest.approx(u_exp, rel=2e-3)
    assert abs(u_exp) > 1e-5


def test_film_closure_stops_with_an_error():
    sys = LinearWithStop(stop=1.0, P=0.18)
    with pytest.raises(FilmClosureError):
        integrate(sys, (0.0, 200.0), SineExcitation(1.0))
    with pytest.raises(InputError):
        integrate(sys, (1.0, 1.0))


@pytest.mark.parametrize("method", ["LSODA", "Radau", "BDF", "RK45"])
def test_every_method_agrees_with_dop853(method):
    # the implicit methods take the analytic Jacobian from the system's df/dx, df/dv
    sys = Duffing()
    t_eval = np.linspace(0.0, 60.0, 7)
    a = integrate(sys, (0.0, 60.0), SineExcitation(1.2), t_eval=t_eval, method="DOP853",
                  rtol=1e-10)
    b = integrate(sys, (0.0, 60.0), SineExcitation(1.2), t_eval=t_eval, method=method,
                  rtol=1e-10)
    np.testing.assert_allclose(b.x_m, a.x_m, atol=1e-6)
    assert a.method == "DOP853" and b.method == method
    assert integrate(sys, (0.0, 1.0)).method == "LSODA"  # the default
    with pytest.raises(InputError):
        integrate(sys, (0.0, 1.0), method="Euler")


def test_bad_time_integration_inputs_are_errors():
    from thrustdyn.errors import ConvergenceError

    # a load law on a system whose static load cannot be varied
    with pytest.raises(InputError, match="load_law"):
        integrate(Duffing(), (0.0, 1.0), load_law=TrapezoidLoad(1.0))
    # a response that is not steady within the allowed cycles is reported, not returned
    with pytest.raises(ConvergenceError):
        steady_amplitude(Duffing(), 1.2, np.zeros(1), np.zeros(1), settle_cycles=4,
                         measure_cycles=2, max_cycles=12)
    with pytest.raises(InputError):
        stepped_sine(Duffing(), [])


def test_lsoda_transient_matches_dop853_within_the_envelope_tolerance():
    """The load-ramp transient of a loader-loaded one-mass model on film-like laws (an
    overdamped squeeze mode much faster than the excitation): LSODA with the analytic Jacobian
    against the explicit DOP853, both at rtol 1e-6, within 1e-3 of the peak-to-peak envelope,
    in fewer right-hand-side calls."""
    law = InverseSquareBearing.from_centred_stiffness(260e-6, 1.3e9, 1.1e6)
    model = OneMassAxialModel(213.0, (law, law), static_load_N=0.0, excitation_N=700.0)
    load = TrapezoidLoad(8e3, t_start_s=0.005, ramp_up_s=0.02, hold_s=0.01, ramp_down_s=0.02)
    f = 150.0
    t = np.linspace(0.0, load.end_s + 0.005, 600)
    runs = {m: integrate(model, (0.0, t[-1]), SineExcitation(2 * np.pi * f), load_law=load,
                         t_eval=t, method=m, rtol=1e-6, max_step=1 / (8 * f))
            for m in ("DOP853", "LSODA")}
    _, p2p = runs["DOP853"].envelope(1 / f)
    envelope = float(p2p.max())
    assert envelope > 1e-7  # a real vibration, not a static drift
    assert np.max(np.abs(runs["LSODA"].x_m - runs["DOP853"].x_m)) <= 1e-3 * envelope
    assert runs["LSODA"].n_rhs < runs["DOP853"].n_rhs


def test_integrator_registry():
    """integrate(method=name) runs the registered integrator: each name of INTEGRATORS gives a
    response carrying that name; a name outside the registry is an InputError; a registered
    function called on the problem integrate() prepares is the same integration."""
    from thrustdyn.solvers.time_integration import INTEGRATORS, METHODS, integrator

    assert METHODS == tuple(INTEGRATORS) and METHODS[0] == "LSODA"
    d = Duffing(P=0.3)
    exact = np.cos(np.sqrt(1.0) * 2.0)  # x'' + x = 0 from x = 1 at rest (P, c, γ off): cos t
    lin = Duffing(c=0.0, gamma=0.0, P=0.0)
    for name, entry in INTEGRATORS.items():
        assert entry.name == name and entry.summary
        r = integrate(lin, (0.0, 2.0), x0=np.ones(1), method=name, rtol=1e-9,
                      t_eval=np.array([2.0]))
        assert r.method == name
        assert r.x_m[0, -1] == pytest.approx(exact, abs=1e-6)
    with pytest.raises(InputError, match="method"):
        integrate(d, (0.0, 1.0), method="Euler")
    with pytest.raises(InputError, match="method"):
        integrator("Euler")


def test_time_law_members_are_declared():
    """The optional members of the time laws are read through one table: a plain callable has
    none, TrapezoidLoad has its rate and knots, a misspelt member is a KeyError."""
    from thrustdyn.solvers.time_integration import TrapezoidLoad, time_law_member

    law = TrapezoidLoad(level_N=1e3, ramp_up_s=0.1, hold_s=0.2, ramp_down_s=0.1)
    assert time_law_member(law, "knots_s") == law.knots_s
    assert time_law_member(law, "rate") is not None
    assert time_law_member(lambda t: 1.0, "rate") is None
    with pytest.raises(KeyError, match="not an optional time-law member"):
        time_law_member(law, "knots")
