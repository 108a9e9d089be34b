"""A session log read back for the replay viewer as a timeline: its events and the view after each.

:func:`read_timeline` checks the whole log up front (a damaged line is a :class:`UserError`
naming the file and line), rebuilds the events with :func:`recorded_events`, and folds them
with :func:`~core.operation.run_view.advance`, so that moving to any position is a look-up. Nothing
here loads a model or opens a world.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from core.events import ActionBlocked, ActionExecuted, Event, HelpRequested, MissionEnded
from core.ltl.dfa import Dfa, build_dfa
from core.ltl.parser import parse
from core.operation.run_view import RunView, advance
from core.replay.recording import recorded_events
from core.scenario.model import Mission
from core.session_header import SessionHeader, read_header
from core.session_log import SessionLog, read_session_log

MARKS = (ActionExecuted, ActionBlocked, HelpRequested, MissionEnded)
"""The events a jump stops at: a decision carried out or blocked, a help request, the end."""


@dataclass(frozen=True, slots=True)
class Timeline:
    """A recorded session, folded: ``views[i]`` is the run after its first ``i`` events."""

    log: SessionLog
    header: SessionHeader
    """What the run was: scenario, mission, planner, model, alpha ..."""
    dfa: Dfa
    """The recorded mission's DFA, built once for the views and the console."""
    events: tuple[Event, ...]
    views: tuple[RunView, ...]

    @property
    def mission(self) -> Mission:
        """The mission the header records."""
        return self.header.mission

    @property
    def size(self) -> int:
        """How many events the log holds."""
        return len(self.events)

    def next_mark(self, position: int) -> int:
        """The first position after ``position`` just past a decision, a help request or the
        end; the last position when there is none."""
        for later in range(position + 1, self.size + 1):
            if isinstance(self.events[later - 1], MARKS):
                return later
        return self.size

    def previous_mark(self, position: int) -> int:
        """The last such position before ``position``; 0 (the start) when there is none."""
        for earlier in range(min(position, self.size + 1) - 1, 0, -1):
            if isinstance(self.events[earlier - 1], MARKS):
                return earlier
        return 0


def read_timeline(path: Path) -> Timeline:
    """Read, check and fold the session log at ``path``."""
    log = read_session_log(path)
    header = read_header(log, rebuild=False)
    events = recorded_events(log)
    dfa = build_dfa(parse(header.mission.formula))
    view = RunView(dfa_state=dfa.initial)
    views = [view]
    for event in events:
        view = advance(view, event)
        views.append(view)
    return Timeline(log, header, dfa, events, tuple(views))
