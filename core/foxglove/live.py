"""A run logged on Foxglove channels as it goes: the live run's subscriber, and a recorded
session played back at the pace it was recorded.

:class:`RunObserver` is a subscriber of the run's driver
(:attr:`~core.operation.driver.MissionSession.observers`): it logs each event and each new
picture of the world at the wall clock's time on the sinks of a view (a live server, an MCAP
file), and sends a late viewer the last message of each channel it subscribes to.
:func:`play` logs a recorded session's happenings
(:func:`~core.foxglove.recording.recorded_happenings`) at their recorded times, waiting
between them as the recording spaces them.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable

from core.foxglove.publisher import SessionPublisher
from core.foxglove.recording import TICK
from core.foxglove.view import OpenView
from core.operation.stages import Happening, WorldOpening


class RunObserver:
    """Logs what a run's driver tells it on the sinks of ``view``, at ``clock``'s time
    (nanoseconds since the epoch); a viewer that subscribes to a channel of the live server
    is sent its last message at once. Each mission the driver runs (it opens the world
    first) starts with publishers of its own, so nothing of one mission's state leaks into
    the next."""

    def __init__(self, view: OpenView, clock: Callable[[], int] = time.time_ns) -> None:
        self.view = view
        self._clock = clock
        self._live, self._recording = self._publishers()
        if view.server is not None:
            view.server.on_subscribe(self._repeat)

    def _publishers(self) -> tuple[SessionPublisher | None, SessionPublisher | None]:
        live, recording = self.view.live, self.view.recording
        return (
            None if live is None else SessionPublisher(live),
            None if recording is None else SessionPublisher(recording),
        )

    def __call__(self, happening: Happening) -> None:
        if isinstance(happening, WorldOpening):
            self._live, self._recording = self._publishers()
        at = self._clock()
        for publisher in (self._live, self._recording):
            if publisher is not None:
                publisher.happening(happening, at)

    def _repeat(self, topic: str) -> None:
        live = self._live
        if live is not None:
            live.repeat(topic)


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
