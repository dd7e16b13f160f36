"""studies.collar_motion against closed forms: the linear steady state (receptance), the rest on
a preloaded stop and the lift-off instant A₀ sin Ωt* = W, the law's jumps, and bad input."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from thrustdyn.bearing.force_law import LawJump
from thrustdyn.errors import InputError
from thrustdyn.studies.collar_motion import (
    CollarOnLaw, collar_steady_state, integrate_collar, law_jumps_m,
)

CL = 1e-3  # float [m]
M, K, C = 10.0, 4e6, 400.0  # kg, N/m, N s/m: f_n = 100.7 Hz, ζ = 0.032


class StopLaw:
    """A film on the direct side up to its dry end ``end`` (F = W_end + K·(end − x), C there),
    nothing beyond it (F = 0, C = 0): a preloaded stop; ``dry=False``: the film law goes on
    (F = W_end + K·(end − x) everywhere, no jump)."""

    def __init__(self, end=4e-4, W_end=2000.0, dry=True):
        self.end, self.W_end, self.dry = end, W_end, dry
        self.clearance_m = CL
        self.direct = SimpleNamespace(dry_beyond=dry, position_m=np.array([1e-5, end]))
        self.reverse = SimpleNamespace(dry_beyond=False, position_m=np.array([1e-5, CL]))
        self.x_min_m, self.x_max_m = 1e-5, CL - 1e-5

    def _wet(self, x):
        return np.ones_like(x, bool) if not self.dry else x <= self.end

    def force(self, x):
        x = np.asarray(x, float)
        wet = self._wet(x)
        return (np.where(wet, self.W_end + K * (self.end - x), 0.0),
                np.where(wet, -K, 0.0))

    def damping(self, x):
        x = np.asarray(x, float)
        return np.where(self._wet(x), C, 0.0), np.zeros_like(x)

    def force_jumps(self):
        """The film's end as a jump of F and C (bearing.force_law.LawJump), as BearingCurves."""
        return (LawJump(self.end, -self.W_end, -C),) if self.dry else ()


def test_linear_film_steady_state_is_the_receptance():
    law = StopLaw(dry=False)
    W, A0, f = 1500.0, 300.0, 80.0
    w = 2 * np.pi * f
    x_eq = law.end + (law.W_end - W) / K
    r = collar_steady_state(law, M, W, A0, w, x_eq, transient_periods=120, section_periods=16)
    exact = A0 / abs(K - M * w ** 2 + 1j * C * w)
    assert r.state.kind == "periodic" and r.state.period == 1
    assert r.amplitude_m == pytest.approx(exact, rel=2e-3)
    assert r.mean_m == pytest.approx(x_eq, rel=1e-6)
    assert r.state.lines[0].kind == "harmonic"
    assert r.state.lines[0].frequency_Hz == pytest.approx(f, rel=1e-3)
    assert r.crossings_per_period == 0.0


def test_a_start_on_the_steady_orbit_needs_no_transient():
    """x(0), v(0) of the closed-form steady state x_eq + A₀·Im(e^{iΩt}/Z): the integration
    started there is already on it (start_velocity_m_s), from rest it is not."""
    law = StopLaw(dry=False)
    W, A0, f = 1500.0, 300.0, 80.0
    w = 2 * np.pi * f
    x_eq = law.end + (law.W_end - W) / K
    Z = K - M * w ** 2 + 1j * C * w
    x0, v0 = x_eq + A0 * (1 / Z).imag, A0 * w * (1 / Z).real
    exact = A0 / abs(Z)
    on = collar_steady_state(law, M, W, A0, w, x0, transient_periods=1, section_periods=16,
                             start_velocity_m_s=v0)
    settled = collar_steady_state(law, M, W, A0, w, x_eq, transient_periods=120,
                                  section_periods=16)  # from rest, the free part decayed
    assert on.amplitude_m == pytest.approx(settled.amplitude_m, rel=1e-5)
    assert on.amplitude_m == pytest.approx(exact, rel=5e-3)  # 32 samples a period
    rest = collar_steady_state(law, M, W, A0, w, x0, transient_periods=1, section_periods=16,
                               settle=False)  # the first window alone
    assert abs(rest.amplitude_m - settled.amplitude_m) > 1e-2 * exact


def test_rest_on_the_stop_and_lift_off_instant():
    law = StopLaw()
    assert law_jumps_m(law) == (law.end,)
    W, w = 1000.0, 2 * np.pi * 50.0
    T = 2 * np.pi / w
    t = np.linspace(0.0, 3 * T, 301)
    # held: A0 < W, the stop's reaction W − A0 sin ωt never vanishes: the collar stays on it
    held = CollarOnLaw(law, M, W, 0.8 * W)
    x, v, events = integrate_collar(held, (0.0, 3 * T), law.end, 0.0, w, t,
                                    atol=np.array([1e-12, 1e-9]))
    assert np.max(np.abs(x - law.end)) < 1e-9 and np.max(np.abs(v)) < 1e-9
    # lifting off: A0 > W, it leaves the stop first where A0 sin ωt* = W
    A0 = 2.0 * W
    lift = CollarOnLaw(law, M, W, A0)
    x, v, events = integrate_collar(lift, (0.0, 3 * T), law.end, 0.0, w, t,
                                    atol=np.array([1e-12, 1e-9]))
    assert events[0] == 0.0  # it starts on the stop and rests there (both sides push at it)
    assert events[1] == pytest.approx(np.arcsin(W / A0) / w, rel=1e-9)
    assert np.max(x) > law.end + 1e-6


def test_window_too_short_for_the_period_is_refused():
    with pytest.raises(InputError) as err:
        collar_steady_state(StopLaw(), M, 1000.0, 500.0, 300.0, 4e-4, section_periods=15,
                            max_period=4)
    assert err.value.field == "section_periods"
    with pytest.raises(InputError):
        collar_steady_state(StopLaw(), M, 1000.0, 500.0, 300.0, 4e-4, max_period=0)
    with pytest.raises(InputError):
        collar_steady_state(StopLaw(), M, -1.0, 500.0, 300.0, 4e-4)


def test_contact_intervals_bound_the_time_on_the_film_of_a_dense_sampling():
    """The last period's intervals on the loaded film, bounded by the located band-edge events,
    against the share of a 64 times denser sampling of the same integration inside the film's
    dry end (an independent count, accurate to one dense sample); a film without a dry end is
    in contact all period."""
    law = StopLaw()
    W, A0, f = 1000.0, 2000.0, 600.0  # lifts off the film's end every period
    w, T, n = 2 * np.pi * f, 1.0 / f, 32
    r = collar_steady_state(law, M, W, A0, w, law.end, transient_periods=60, section_periods=16)
    assert r.off_film_fraction > 0.1
    assert all(0.0 <= a < b <= 1.0 for a, b in r.contact_intervals)
    assert all(b1 < a2 for (_, b1), (a2, _) in zip(r.contact_intervals, r.contact_intervals[1:]))
    t_eval = 60 * T + np.arange(16 * n + 1) * (T / n)
    dense = np.linspace(t_eval[-n - 1], t_eval[-1], 64 * n + 1)
    x, _, _ = integrate_collar(CollarOnLaw(law, M, W, A0), (0.0, t_eval[-1]), law.end, 0.0, w,
                               np.concatenate([t_eval[:-n - 1], dense]), rtol=1e-8,
                               atol=np.array([1e-12, 1e-12 * w]), max_step_s=T / n,
                               stick_velocity_m_s=1e-4 * A0 / (M * w))
    on_film = float(np.mean(x[-(64 * n + 1):-1] <= law.end))
    assert sum(b - a for a, b in r.contact_intervals) == pytest.approx(on_film, abs=2 / (64 * n))
    smooth = collar_steady_state(StopLaw(dry=False), M, 1500.0, 300.0, 2 * np.pi * 80.0,
                                 4e-4 + 500.0 / K, transient_periods=20, section_periods=16)
    assert smooth.contact_intervals == ((0.0, 1.0),)


def test_a_transient_longer_than_the_first_window_settles_on_the_receptance():
    """The linear film from rest at 80 Hz: its free part decays at ζ·ω_n = C/(2M) = 20 1/s,
    0.25 e-folds per forcing period, so after 20 periods it is still e^-5 of the response, far
    above the periodicity tolerance (1e-4) over the 16-period window: the first window is not
    settled (λ₁ < 0: still converging). One more transient and window (solvers.steady_state,
    "A motion still settling") reach the closed-form steady state; without it the state is
    reported as not settled."""
    law = StopLaw(dry=False)
    W, A0, f = 1500.0, 300.0, 80.0
    w = 2 * np.pi * f
    x_eq = law.end + (law.W_end - W) / K
    kw = dict(transient_periods=20, section_periods=16, lyapunov_periods=10,
              lyapunov_max_periods=20)
    first = collar_steady_state(law, M, W, A0, w, x_eq, settle=False, **kw)
    assert first.state.kind == "not settled" and "converge" in first.state.reason
    assert first.state.lyapunov_exponent == pytest.approx(-C / (2 * M), rel=0.2)
    exact = A0 / abs(K - M * w ** 2 + 1j * C * w)
    for start in (x_eq, x_eq * (1 + 1e-12)):  # a start moved by round-off: the same answer
        r = collar_steady_state(law, M, W, A0, w, start, **kw)
        assert r.state.kind == "periodic" and r.state.period == 1 and r.state.reason == ""
        assert r.amplitude_m == pytest.approx(exact, rel=2e-3)
