"""The run behind the console: the core's one driver, its happenings posted as the app's
messages.

The app's worker thread calls :func:`~core.operation.driver.drive` with the subscriber
:func:`posting` makes; each stage of preparation becomes the status line's stage, each
event of the run and each new picture of the world a message the app folds or draws.
"""

from __future__ import annotations

from collections.abc import Callable

from textual.message import Message

from core.events import Event
from core.operation import stages
from core.operation.driver import Subscriber
from heracles_tui.messages import MapChanged, Prepared, RunEventPosted, StageChanged

RESUMING = "Resuming: replaying the recorded events"
"""The stage a resumed run shows while its log's events go by, counted."""


def posting(post: Callable[[Message], object]) -> Subscriber:
    """The console's subscriber: posts the message each happening becomes, if any."""

    def hear(happening: stages.Happening) -> None:
        message = console_message(happening)
        if message is not None:
            post(message)

    return hear


def console_message(happening: stages.Happening) -> Message | None:
    """What the console is told of ``happening``; None for what it does not show (where a
    computed calibration comes from, the calibration once made)."""
    match happening:
        case Event():
            return RunEventPosted(happening)
        case stages.WorldOpening():
            return StageChanged("Opening the world")
        case stages.WorldPictured(picture=picture):
            return MapChanged(picture)
        case stages.ModelLoading(model=model):
            return StageChanged(f"Loading {model}")
        case stages.CalibrationStarted(source=found, shipped=shipped) if found is not None:
            return StageChanged(
                f"Reading the {'shipped ' if shipped else ''}calibration {found.name}"
            )
        case stages.Calibrating(done=done, total=total):
            return StageChanged("Calibrating", done, total)
        case stages.Prepared(
            model=model, threshold=threshold, q_bar=q_bar, calibration=c, uncovered=warning
        ):
            return Prepared(model, threshold, q_bar, c, warning)
        case stages.Replayed(done=done, total=total):
            return StageChanged(RESUMING, done, total)
        case _:
            return None
