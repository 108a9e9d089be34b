"""Messages the worker threads post to the app ("messages up"): a run's, or a replay's
map rebuilding.

``post_message`` is thread-safe, so the worker posts these directly; the app's handlers run
on the UI thread and turn them into state the widgets are given.
"""

from __future__ import annotations

from textual.message import Message

from core.events import Event
from core.help import HelpRequest
from core.world.snapshot import WorldPicture


class StageChanged(Message):
    """The run's preparation moved on: a stage name and, when countable, its progress."""

    def __init__(self, stage: str, done: int | None = None, total: int | None = None) -> None:
        super().__init__()
        self.stage = stage
        self.done = done
        self.total = total


class Prepared(Message):
    """The model is loaded and the calibration known; the mission can start."""

    def __init__(self, model: str, threshold: float | None, q_bar: float | None) -> None:
        super().__init__()
        self.model = model
        self.threshold = threshold
        """1 - q_bar, or None when the run forms no prediction sets."""
        self.q_bar = q_bar


class RunEventPosted(Message):
    """One event of the run, already written to the session log."""

    def __init__(self, event: Event) -> None:
        super().__init__()
        self.event = event


class MapChanged(Message):
    """A new picture of the world: the robot moved or its map grew."""

    def __init__(self, picture: WorldPicture) -> None:
        super().__init__()
        self.picture = picture


class MapUnavailable(Message):
    """The map cannot be drawn (further): why, in a sentence."""

    def __init__(self, reason: str) -> None:
        super().__init__()
        self.reason = reason


class HelpNeeded(Message):
    """The robot asks the operator; the worker waits until the app answers."""

    def __init__(self, request: HelpRequest) -> None:
        super().__init__()
        self.request = request
