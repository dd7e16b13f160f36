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


class _FakeClock:
    """A clock the test moves by hand [s]."""

    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


@pytest.fixture
def plain(monkeypatch):
    """The plain-text form (stderr not a terminal) with a hand-moved clock."""
    clock = _FakeClock()
    monkeypatch.setattr(progress, "_clock", clock)
    monkeypatch.setattr(progress, "on_terminal", lambda: False)
    return clock


def test_plain_bar_prints_start_and_end_with_time_and_one_update_per_interval(plain, capsys):
    b = progress.bar(50, "pad solves")
    for _ in range(20):  # 20 steps within 5 s: no update line
        plain.now += 0.25
        b.update()
    plain.now += progress.PLAIN_INTERVAL_S  # 15 s after the start: one line
    b.update()
    b.update()  # no time passed: no second line
    b.update(28)  # the rest, within the interval: no line
    plain.now += 2.0
    b.close()
    b.close()  # closing twice prints one end line
    err = capsys.readouterr().err
    assert "\r" not in err
    lines = err.splitlines()
    assert lines == ["pad solves: started, 50 steps",
                     "pad solves: 21 of 50 steps (42 %) after 15 s",
                     "pad solves: 50 of 50 steps (100 %) done in 17.0 s"]


def test_plain_stage_prints_only_its_update_lines_at_most_every_interval(plain, capsys):
    with progress.stage("[curves]") as running:
        first = progress.bar(10, "curve 1")
        for _ in range(10):
            plain.now += 3.0  # 30 s in 10 steps: lines at 12 s and 24 s, not 10 lines
            first.update()
        second = progress.bar(10, "curve 2")  # a share: no start line of its own
        second.update(10)
        assert running.bar.total == 20 and running.bar.n == 20
    lines = capsys.readouterr().err.splitlines()
    assert lines == ["[curves]: 4 of 10 steps (40 %) after 12 s",
                     "[curves]: 8 of 10 steps (80 %) after 24 s"]


def test_a_disabled_plain_bar_prints_nothing(plain, capsys):
    b = progress.bar(5, "quiet", enabled=False)
    plain.now += 100.0
    b.update(5)
    b.close()
    assert capsys.readouterr().err == ""


def test_a_plain_bar_ended_early_says_it_stopped(plain, capsys):
    b = progress.bar(8, "integration")
    b.update(3)
    plain.now += 1.5
    b.close()
    assert capsys.readouterr().err.splitlines()[-1] == (
        "integration: 3 of 8 steps (38 %) stopped in 1.5 s")


def test_a_forked_worker_does_not_report_to_the_stage(monkeypatch, plain):
    with progress.stage("[s]") as running:
        parent = progress.bar(3, "parent")
        monkeypatch.setattr(progress.os, "getpid", lambda: -1)  # as in a forked child
        child = progress.bar(7, "child")
        child.update(7)
        assert running.bar.total == 3 and running.bar.n == 0
        monkeypatch.undo()
        parent.update(3)
        assert running.bar.n == 3


def test_on_a_terminal_a_message_gets_a_line_of_its_own(monkeypatch, capsys):
    monkeypatch.setattr(progress, "on_terminal", lambda: True)
    b = progress.bar(10, "solves")
    from tqdm import tqdm

    assert isinstance(b, tqdm)
    b.update(3)
    b.refresh()
    progress.message("error: --speed-rpm = -5: must be > 0")
    b.close()
    err = capsys.readouterr().err
    before, after = err.split("error: --speed-rpm = -5: must be > 0", 1)
    assert before.endswith("\r") or before.endswith("\n")  # the bar cleared first
    assert after.startswith("\n")
