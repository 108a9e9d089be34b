"""What a run's preparation reports before its first event, and how far a resumed run has
caught up: the stages the driver delivers to its subscribers beside the run's own events.

Each is a small frozen record of what happened, not of how to say it: the console turns
them into its status line, the headless printer into lines on standard error.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from core.calibration import CalibrationFile
from core.calibration_summary import CalibrationSummary
from core.choices import WorldKind
from core.events import Event
from core.simulation.snapshot import WorldPicture


@dataclass(frozen=True, slots=True)
class WorldOpening:
    """The world decisions are carried out in is being opened."""

    world: WorldKind


@dataclass(frozen=True, slots=True)
class WorldPictured:
    """A new picture of the world: it was opened, or the robot moved and its map grew."""

    picture: WorldPicture


@dataclass(frozen=True, slots=True)
class ModelLoading:
    """The scorer's model is being loaded."""

    model: str


@dataclass(frozen=True, slots=True)
class CalibrationStarted:
    """The run's calibration is being read from ``source``, or computed when it is None."""

    source: Path | None
    shipped: bool = False
    """Whether ``source`` is one of the calibrations that ship with the package."""


@dataclass(frozen=True, slots=True)
class Calibrating:
    """Calibration missions scored so far, of ``total``."""

    done: int
    total: int


@dataclass(frozen=True, slots=True)
class Calibrated:
    """The run's calibration, read from ``source`` or (when None) computed."""

    calibration: CalibrationFile
    source: Path | None


@dataclass(frozen=True, slots=True)
class Prepared:
    """The model is loaded and the calibration known; the mission starts."""

    model: str
    threshold: float | None
    """1 - q_bar, or None when the run forms no prediction sets."""
    q_bar: float | None
    replayed: int = 0
    """How many recorded events a resumed run replays before it goes on live; 0: a new run."""
    calibration: CalibrationSummary | None = None
    """The calibration and where it came from; None without prediction sets."""
    uncovered: str = ""
    """A new run's sentence on the sub-tasks whose kind the calibration's draws do not
    hold, where the guarantee does not reach (:mod:`core.truth.coverage`); "" if none."""


@dataclass(frozen=True, slots=True)
class Replayed:
    """A resumed run's recorded events gone by so far, of ``total``."""

    done: int
    total: int


Stage = (
    WorldOpening
    | WorldPictured
    | ModelLoading
    | CalibrationStarted
    | Calibrating
    | Calibrated
    | Prepared
    | Replayed
)
"""Anything the driver reports that is not one of the run's events."""

Happening = Stage | Event
"""What a subscriber hears, in order: the stages of preparation, then the run's events (with
a picture after each decision carried out or blocked, when the world draws one)."""
