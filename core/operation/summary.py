"""How a run ended, as every front end sums it up: its end, or how far it got."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from core.events import MissionEnded
from core.operation.run_view import RunView


@dataclass(frozen=True, slots=True)
class RunSummary:
    """The end of a run: the mission's end, or None when it stopped before it."""

    log: Path
    """The session log the run wrote (it may not exist: stopped before the mission began)."""
    end: MissionEnded | None
    steps: int
    """Decisions carried out or blocked before the run ended or stopped."""
    seconds: float | None = None
    """How long the mission ran, from its first event on; None: not timed."""


def summary_of(view: RunView, log: Path, seconds: float | None = None) -> RunSummary:
    """The summary of a run whose events folded to ``view``."""
    return RunSummary(log, view.end, view.steps, seconds)
