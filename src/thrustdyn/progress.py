"""Progress on stderr, one report per stage: nested computations report to the running stage.

A long command is made of stages (the main job's pad maps, bearing curves, waterfalls, ...),
each made of computations that know their own size (the pad solves of a curve, the points of
a sweep, the simulated time of an integration). Each computation asks :func:`bar` for its
progress: inside a :func:`stage` it gets a share of the stage's one report, whose overall count
grows by the computation's size as it starts; outside any stage it gets one of its own. So a
stage shows one report, never one per curve.

Two forms, chosen by where stderr goes:

- a terminal: a tqdm bar, redrawn in place;
- anything else (a log file, a pipe): plain lines, never a carriage return. A computation of its
  own prints one line as it starts and one as it ends, with its time; in between at most one
  line every :data:`PLAIN_INTERVAL_S`. A stage prints only those update lines: its start and
  end lines are the caller's (the main job prints ``[stage] computing ...`` and
  ``[stage] done in ... s``).

Every other line written while a bar may be on the screen (a warning, an error, a log line)
goes through :func:`message`, which clears the bars first, so that no line is glued to a bar.
The bar of a stage belongs to the process that opened it: a worker forked while the stage runs
reports nothing (its copy of the bar would be printed a second time).
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Callable, Iterator


_STAGES: list["_Stage"] = []
"""The running stages, innermost last."""

TIME_TICKS = 100
"""Steps of the bar of one time integration: per cent of its simulated time."""

PLAIN_INTERVAL_S = 10.0
"""Least time between two update lines of the plain-text form [s]."""

_clock = time.monotonic
"""The clock of the plain-text form's intervals and times (a test can replace it)."""


def on_terminal() -> bool:
    """Whether stderr is a terminal (bars), else the plain-text form (lines).

    Returns
    -------
    bool
    """
    isatty = getattr(sys.stderr, "isatty", None)
    return bool(isatty and isatty())


def message(text: str) -> None:
    """Write one line to stderr, on a line of its own even while a bar is drawn (the bars are
    cleared, the line written, the bars drawn again below it).

    Parameters
    ----------
    text : str
        The line (without its newline).
    """
    bars = sys.modules.get("tqdm")  # imported with the first bar drawn (start-up stays light)
    if on_terminal() and bars is not None and getattr(bars.tqdm, "_instances", None):
        bars.tqdm.write(text, file=sys.stderr)
    else:
        print(text, file=sys.stderr, flush=True)


class _PlainBar:
    """The plain-text form of a bar: lines, at most one update every PLAIN_INTERVAL_S.

    ``announce``: a line at the start and one at the end with the time (a computation of its
    own); without it only the update lines (a stage's bar: the caller announces the stage).
    ``total`` may grow while it runs (a stage's overall count), as a tqdm's can."""

    def __init__(self, total: int, description: str, enabled: bool, initial: int = 0,
                 announce: bool = True):
        self.total, self.n = int(total), int(initial)
        self.description, self.disable, self.announce = description, not enabled, announce
        self.start = self.last_line = _clock()
        self.closed = False
        if self.announce and not self.disable:
            done = f", {self.n} already done" if self.n else ""
            message(f"{description}: started, {self.total} steps{done}")

    def _count(self) -> str:
        share = f" ({100.0 * self.n / self.total:.0f} %)" if self.total else ""
        return f"{self.n} of {self.total} steps{share}"

    def update(self, n: int = 1) -> None:
        """Advance by n steps; an update line if PLAIN_INTERVAL_S passed since the last line.

        Parameters
        ----------
        n : int
            Steps done.
        """
        self.n += int(n)
        now = _clock()
        if not self.disable and now - self.last_line >= PLAIN_INTERVAL_S:
            self.last_line = now
            message(f"{self.description}: {self._count()} after {now - self.start:.0f} s")

    def refresh(self) -> None:
        """Nothing to redraw (the lines are written as they come)."""

    def close(self) -> None:
        """The end line (announced bars), once: ``done`` when every step is done, else
        ``stopped`` (an error or an interruption ended it)."""
        if self.closed:
            return
        self.closed = True
        if self.announce and not self.disable:
            how = "done" if self.n >= self.total else "stopped"
            message(f"{self.description}: {self._count()} {how} in {_clock() - self.start:.1f} s")


def _new_bar(total: int, description: str, enabled: bool, initial: int = 0,
             announce: bool = True):
    """A tqdm bar on a terminal, else the plain-text form."""
    if on_terminal():
        from tqdm import tqdm

        return tqdm(total=int(total), initial=int(initial), desc=description,
                    disable=not enabled, leave=False, file=sys.stderr)
    return _PlainBar(total, description, enabled, initial, announce)


class _Stage:
    """A stage's bar, opened when its first computation starts (a stage with nothing to
    compute, e.g. one read back, shows no bar), in the process that runs the stage."""

    def __init__(self, description: str, enabled: bool):
        self.description, self.enabled = description, enabled
        self.pid = os.getpid()
        self.bar = None

    def open(self):
        if self.bar is None:
            self.bar = _new_bar(0, self.description, self.enabled, announce=False)
        return self.bar

    def close(self) -> None:
        if self.bar is not None:
            self.bar.refresh()  # the final count, whatever the refresh interval skipped
            self.bar.close()


class _Share:
    """A computation's share of the running stage bar: its size is added to the stage's
    overall count, its steps advance the stage's bar."""

    def __init__(self, stage_bar, total: int, initial: int):
        self._bar = stage_bar
        self._bar.total = (self._bar.total or 0) + int(total)
        self._bar.update(int(initial))
        self._bar.refresh()

    def update(self, n: int = 1) -> None:
        """Advance the stage's bar by n steps of this computation.

        Parameters
        ----------
        n : int
            Steps done.
        """
        self._bar.update(n)

    def close(self) -> None:
        """Nothing to close: the stage's bar lives on."""


def bar(total: int, description: str, enabled: bool = True, initial: int = 0):
    """The progress bar of a computation of ``total`` steps.

    Parameters
    ----------
    total : int
        Steps of the computation.
    description : str
        Label of its own bar (unused inside a stage: the stage's label is shown).
    enabled : bool
        Show its own bar (outside a stage; inside one, the stage decides).
    initial : int
        Steps already done (e.g. points read back from a store).

    Returns
    -------
    tqdm, plain-text bar or _Share
        With ``update(n)`` and ``close()``: a tqdm bar on a terminal, else plain lines (see
        the module's docstring); inside a stage, a share of its bar; in a worker forked while
        a stage runs, a silent bar.
    """
    if _STAGES:
        if _STAGES[-1].pid != os.getpid():  # a forked worker: the parent reports the stage
            return _PlainBar(total, description, False, initial)
        return _Share(_STAGES[-1].open(), total, initial)
    return _new_bar(total, description, enabled, initial)


@contextlib.contextmanager
def stage(description: str, enabled: bool = True) -> Iterator["_Stage"]:
    """One bar for everything computed inside the block, with an overall count (plain-text
    form: only its update lines; the caller prints the stage's start and end lines).

    Parameters
    ----------
    description : str
        Label of the bar (the stage's name).
    enabled : bool
        Show the bar on stderr.

    Yields
    ------
    _Stage
        The stage; its ``bar`` (a tqdm or a plain-text bar, None until a computation starts)
        has a total that grows as the nested computations start.
    """
    running = _Stage(description, enabled)
    _STAGES.append(running)
    try:
        yield running
    finally:
        _STAGES.remove(running)
        running.close()


@contextlib.contextmanager
def simulated_time(t_span: tuple[float, float], description: str,
                   enabled: bool = True) -> Iterator[Callable[[float], None]]:
    """A bar over the simulated time of one integration (TIME_TICKS steps: per cent of it).

    Parameters
    ----------
    t_span : tuple of float
        (t0, t1) of the integration [s].
    description : str
        Label of the bar.
    enabled : bool
        Show the bar.

    Yields
    ------
    callable
        ``report(t)``: the integrator has reached the simulated time t [s] (calls with an
        earlier t than before are ignored).
    """
    t0, t1 = (float(v) for v in t_span)
    progress_bar = bar(TIME_TICKS, description, enabled)
    done = [0]

    def report(t: float) -> None:
        reached = int(TIME_TICKS * min(max((float(t) - t0) / (t1 - t0), 0.0), 1.0))
        if reached > done[0]:
            progress_bar.update(reached - done[0])
            done[0] = reached

    try:
        yield report
        report(t1)  # finished: the last steps of the integrator may stop short of t1
    finally:
        progress_bar.close()
