"""A recorded session written as an MCAP file, on the channels of :mod:`core.foxglove.publisher`.

The session log stays the source of truth (replay and ``--verify`` read it); the MCAP file
is a view of it for Foxglove and the tools that read MCAP. The log keeps no clock per event,
so the recording lays its events one :data:`TICK` apart from the run's start: event ``n``
(counting from 1) is logged ``n`` ticks after the picture of the world before the first
step, and the picture after a step shares the time of the step's event.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path

from foxglove import Context, open_mcap
from foxglove.mcap import MCAPWriteOptions

from core import atomic_file
from core.events import ActionBlocked, ActionExecuted, Event
from core.foxglove.publisher import SessionChannels, SessionPublisher
from core.operation.stages import Happening, WorldPictured
from core.session_header import STARTED_FORMAT
from core.simulation.snapshot import WorldPicture

TICK = 1_000_000_000
"""The time between two events of a recording (nanoseconds): one second."""
PROFILE = "heracles"
"""The profile the MCAP header names."""


def start_time(started: str) -> int:
    """The run's start in nanoseconds since the epoch, from the header's ``started``; 0 for
    a log older than that field (it is empty there)."""
    if not started:
        return 0
    return int(datetime.strptime(started, STARTED_FORMAT).timestamp()) * 1_000_000_000


def recorded_happenings(
    events: Sequence[Event], pictures: Iterator[WorldPicture], start: int
) -> Iterator[tuple[int, Happening]]:
    """The session as its driver told it, each happening with the time the recording logs it
    at: the world before the first step at ``start``, then every event, and the world again
    after each step (``pictures`` yields one picture before the first step and one after
    each)."""
    yield start, WorldPictured(next(pictures))
    for number, event in enumerate(events, start=1):
        time = start + number * TICK
        yield time, event
        if isinstance(event, ActionExecuted | ActionBlocked):
            yield time, WorldPictured(next(pictures))


@contextmanager
def mcap_recording(out: Path, context: Context, metadata: dict[str, str]) -> Iterator[None]:
    """Record to the MCAP file ``out`` what the block logs on ``context``'s channels: the file
    replaces ``out`` whole when the block ends, and ``out`` is left as it was if the block
    raises; ``metadata`` names the session (a ``session`` metadata record)."""
    atomic_file.check_folder(out, "recording")
    with atomic_file.replacing(out) as temporary:
        options = MCAPWriteOptions(profile=PROFILE, compression_threads=0)
        with open_mcap(temporary, context=context, writer_options=options) as writer:
            writer.write_metadata("session", metadata)
            yield


def write_mcap(
    out: Path,
    events: Sequence[Event],
    pictures: Iterator[WorldPicture],
    *,
    started: str,
    metadata: dict[str, str],
) -> None:
    """Write the session of ``events`` (and the world's ``pictures``) to the MCAP file
    ``out``, replacing it whole or leaving it as it was; ``metadata`` names the session."""
    context = Context()
    publisher = SessionPublisher(SessionChannels.on(context))
    with mcap_recording(out, context, metadata):
        for time, happening in recorded_happenings(events, pictures, start_time(started)):
            publisher.happening(happening, time)
