"""Messages the worker threads post to the app ("messages up"): a run's, or a replay's
map rebuilding.

``post_message`` is thread-safe, so the worker posts these directly; the app's handlers run
on the UI thread and turn them into state the widgets are given. Each is a dataclass, as
Textual allows: its fields are its arguments, and :class:`Message` sets itself up in
``__post_init__``.
"""

from __future__ import annotations

from dataclasses import dataclass

from textual.message import Message

from core.calibration_summary import CalibrationSummary
from core.events import Event
from core.help import HelpRequest
from core.simulation.snapshot import WorldPicture


@dataclass
class StageChanged(Message):
    """The run's preparation moved on: a stage name and, when countable, its progress."""

    stage: str
    done: int | None = None
    total: int | None = None


@dataclass
class Prepared(Message):
    """The model is loaded and the calibration known; the mission can start."""

    model: str
    threshold: float | None
    """1 - q_bar, or None when the run forms no prediction sets."""
    q_bar: float | None
    calibration: CalibrationSummary | None = None
    """The calibration and where it came from; None without prediction sets."""
    uncovered: str = ""
    """The sub-tasks outside the calibration's kinds, as a sentence; "" if none."""


@dataclass
class RunEventPosted(Message):
    """One event of the run, already written to the session log."""

    event: Event


@dataclass
class MapChanged(Message):
    """A new picture of the world: the robot moved or its map grew."""

    picture: WorldPicture


@dataclass
class MapUnavailable(Message):
    """The map cannot be drawn (further): why, in a sentence."""

    reason: str


@dataclass
class HelpNeeded(Message):
    """The robot asks the operator; the worker waits until the app answers."""

    request: HelpRequest
