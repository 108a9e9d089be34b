"""A run logged on Foxglove channels as it goes: the live run's subscriber, and a recorded
session played back at the pace it was recorded.

:class:`RunObserver` is a subscriber of the run's driver
(:attr:`~core.operation.driver.MissionSession.observers`): it logs each event and each new
picture of the world at the wall clock's time, on whatever sinks the channels' context has
(a live server, an MCAP file). :func:`play` logs a recorded session's happenings
(:func:`~core.foxglove.recording.recorded_happenings`) at their recorded times, waiting
between them as the recording spaces them.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable

from core.foxglove.publisher import SessionChannels, SessionPublisher
from core.foxglove.recording import TICK
from core.operation.stages import Happening, WorldOpening


class RunObserver:
    """Logs what a run's driver tells it on ``channels``, at ``clock``'s time (nanoseconds
    since the epoch). Each mission the driver runs (it opens the world first) starts with a
    publisher of its own, so nothing of one mission's state leaks into the next."""

    def __init__(self, channels: SessionChannels, clock: Callable[[], int] = time.time_ns) -> None:
        self.channels = channels
        self._clock = clock
        self._publisher = SessionPublisher(channels)

    def __call__(self, happening: Happening) -> None:
        if isinstance(happening, WorldOpening):
            self._publisher = SessionPublisher(self.channels)
        self._publisher.happening(happening, self._clock())


def play(
    happenings: Iterable[tuple[int, Happening]],
    publisher: SessionPublisher,
    speed: float = 1.0,
    *,
    clock: Callable[[], float] = time.monotonic,
    sleep: Callable[[float], object] = time.sleep,
) -> None:
    """Log ``happenings`` (each with its recorded time, in nanoseconds) on ``publisher``,
    ``speed`` times as fast as they were recorded: at 1, a recording's one event a second.
    A happening that comes late (the world is rebuilt as it plays) is logged at once."""
    began: float | None = None
    first = 0
    for at, happening in happenings:
        if began is None:
            began, first = clock(), at
        else:
            delay = began + (at - first) / TICK / speed - clock()
            if delay > 0:
                sleep(delay)
        publisher.happening(happening, at)
