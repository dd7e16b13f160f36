"""thrustdyn.progress: one bar per stage with an overall count (nested computations add their
size to it), a bar of its own outside a stage, and the bar over an integration's simulated
time."""

from __future__ import annotations

import pytest

from thrustdyn import progress


def test_nested_bars_share_the_stage_bar_and_its_overall_count():
    with progress.stage("[s]") as running:
        assert running.bar is None  # no bar before a computation starts
        first = progress.bar(4, "curve 1", enabled=True)
        stage_bar = running.bar
        for _ in range(4):
            first.update()
        first.close()
        second = progress.bar(6, "curve 2", initial=2)
        assert stage_bar.total == 10 and stage_bar.n == 6
        second.update(4)
        assert stage_bar.n == 10
    own = progress.bar(3, "alone", enabled=False)  # outside a stage: a bar of its own
    assert own is not stage_bar and own.total == 3
    own.close()


def test_simulated_time_counts_per_cent_and_ignores_going_back():
    with progress.stage("[t]") as running:
        with progress.simulated_time((1.0, 3.0), "t", enabled=False) as report:
            report(2.0)
            stage_bar = running.bar
            assert stage_bar.n == progress.TIME_TICKS // 2
            report(1.5)  # an earlier trial time of the integrator
            assert stage_bar.n == progress.TIME_TICKS // 2
        assert stage_bar.n == stage_bar.total == progress.TIME_TICKS  # done: the full count
    with pytest.raises(RuntimeError):
        with progress.stage("[e]") as running:
            with progress.simulated_time((0.0, 1.0), "t", enabled=False) as report:
                report(0.25)
                stage_bar = running.bar
                raise RuntimeError("the integrator failed")
    assert stage_bar.n == progress.TIME_TICKS // 4  # a failed integration is not counted done
