"""Progress bars on stderr, one per stage: nested computations report to the running stage.

A long command is made of stages (the main job's pad maps, bearing curves, waterfalls, ...),
each made of computations that know their own size (the pad solves of a curve, the points of
a sweep, the simulated time of an integration). Each computation asks :func:`bar` for its bar:
inside a :func:`stage` it gets a share of the stage's one bar, whose overall count grows by the
computation's size as it starts; outside any stage it gets a bar of its own. So a stage shows
one bar, never one per curve.

Bars go to stderr and only when enabled (the commands enable them unless ``--json`` writes to
a stdout that is not a terminal).
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator

from tqdm import tqdm

_STAGES: list["_Stage"] = []
"""The running stages, innermost last."""

TIME_TICKS = 100
"""Steps of the bar of one time integration: per cent of its simulated time."""


class _Stage:
    """A stage's bar, opened when its first computation starts (a stage with nothing to
    compute, e.g. one read back, shows no bar)."""

    def __init__(self, description: str, enabled: bool):
        self.description, self.enabled = description, enabled
        self.bar: tqdm | None = None

    def open(self) -> tqdm:
        if self.bar is None:
            self.bar = tqdm(total=0, desc=self.description, disable=not self.enabled,
                            leave=False, file=sys.stderr)
        return self.bar

    def close(self) -> None:
        if self.bar is not None:
            self.bar.refresh()  # the final count, whatever the refresh interval skipped
            self.bar.close()


class _Share:
    """A computation's share of the running stage bar: its size is added to the stage's
    overall count, its steps advance the stage's bar."""

    def __init__(self, stage_bar: tqdm, total: int, initial: int):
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
    tqdm or _Share
        With ``update(n)`` and ``close()``.
    """
    if _STAGES:
        return _Share(_STAGES[-1].open(), total, initial)
    return tqdm(total=int(total), initial=int(initial), desc=description, disable=not enabled,
                leave=False, file=sys.stderr)


@contextlib.contextmanager
def stage(description: str, enabled: bool = True) -> Iterator["_Stage"]:
    """One bar for everything computed inside the block, with an overall count.

    Parameters
    ----------
    description : str
        Label of the bar (the stage's name).
    enabled : bool
        Show the bar on stderr.

    Yields
    ------
    _Stage
        The stage; its ``bar`` (a tqdm, None until a computation starts) has a total that
        grows as the nested computations start.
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
