"""``heracles replay``: the operator screen over a recorded session, stepped by keys.

The screen is the live console's (:class:`ConsoleApp`); the events come from a
:class:`Timeline` instead of a run, and no model is loaded. ``position`` says how many of
the log's events have happened; every pane shows the folded view at that position. When the
session ran in the physical world, its map is rebuilt in a thread worker by carrying the
logged decisions out again (:mod:`core.operation.map_rebuild`).
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from rich.text import Text
from textual import work
from textual.binding import Binding, BindingType
from textual.reactive import reactive
from textual.worker import get_current_worker

from core.choices import WorldKind
from core.errors import UserError
from core.operation.map_rebuild import rebuilt_pictures, recorded_scenario
from core.operation.timeline import Timeline, read_timeline
from core.simulation.snapshot import WorldPicture
from core.terminal_text import printable
from heracles_tui.console_app import ConsoleApp
from heracles_tui.event_text import in_event_log, log_line
from heracles_tui.key_table import Key, KeyTable, bindings, key
from heracles_tui.messages import MapChanged, MapUnavailable
from heracles_tui.widgets.mission import MissionInfo
from heracles_tui.widgets.occupancy import OccupancyPanel
from heracles_tui.widgets.status import Phase, RunStatus, timings_text

ONE_EVENT = Binding.Group("event", compact=True)
ONE_DECISION = Binding.Group("decision", compact=True)


class ReplayApp(ConsoleApp):
    """Step forwards and backwards through a recorded session."""

    TITLE = "HERACLEs replay"
    # The arrows, Home and End take priority over the panes, which would scroll with them.
    KEYS: ClassVar[KeyTable] = (
        Key(
            (
                Binding(
                    "left",
                    "previous_event",
                    "back",
                    key_display="←",
                    priority=True,
                    group=ONE_EVENT,
                ),
                Binding(
                    "right", "next_event", "on", key_display="→", priority=True, group=ONE_EVENT
                ),
            ),
            "one event back, one forward",
            "← →",
        ),
        key(
            "p",
            "previous_mark",
            "back to just after the previous decision or help request",
            "back",
            group=ONE_DECISION,
        ),
        key(
            "n,space",
            "next_mark",
            "to just after the next decision, help request or the end",
            "on",
            key_display="n",
            group=ONE_DECISION,
        ),
        Key(
            (
                Binding("home", "start", "start", show=False, priority=True),
                Binding("end", "finish", "end", show=False, priority=True),
            ),
            "to the start, to the end",
            "Home End",
        ),
        key("question_mark", "keys", "show this list", "keys", names="?", key_display="?"),
        key("q", "quit_console", "quit", "quit"),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)

    position: reactive[int] = reactive(0, init=False, bindings=True)
    """How many of the log's events have happened on screen."""

    def __init__(self, timeline: Timeline) -> None:
        header = timeline.header
        mission = timeline.mission
        predicates = {name: p.text for name, p in mission.predicates.items()}
        info = MissionInfo(
            formula=mission.formula,
            predicates=tuple(predicates.items()),
            planner=header.planner,
            alpha=header.alpha,
            model=header.model,
            threshold=None if header.q_bar is None else 1.0 - header.q_bar,
            calibrated=True,
            padded=header.padded,
            log=str(timeline.log.path),
        )
        super().__init__(timeline.dfa, predicates, info)
        self.timeline = timeline
        self.lines = tuple(
            log_line(event, before)
            for event, before in zip(timeline.events, timeline.views, strict=False)
        )
        """Each event's line in the event log pane."""
        self.listed = tuple(i for i, event in enumerate(timeline.events) if in_event_log(event))
        """The events the pane lists (not the DFA's self-loops), by index."""
        self.pictures: list[WorldPicture] = []
        """The rebuilt map before the first step and after each step, as far as rebuilt."""
        self.map_note = ""
        """Why the map is missing, or how far its rebuilding has come."""

    def begin(self) -> None:
        name = printable(self.timeline.log.path.name)
        self.query_one("#log").border_title = Text(f"Events: {name}")  # literal, not markup
        if self.timeline.header.world is WorldKind.PHYSICAL:
            self.map_note = "Rebuilding the map from the log ..."
            self.rebuild_map()
        self._show(self.position)

    @work(thread=True, exclusive=True, exit_on_error=False)
    def rebuild_map(self) -> None:
        """Carry the logged decisions out again, posting the map before the first step and
        after each."""
        timeline = self.timeline
        worker = get_current_worker()
        try:
            scenario = recorded_scenario(timeline.header, timeline.log.path)
            pictures = rebuilt_pictures(scenario, timeline.events)
            for picture in pictures:
                if worker.is_cancelled:
                    pictures.close()
                    return
                self.post_message(MapChanged(picture))
        except UserError as error:
            self.post_message(MapUnavailable(error.message))

    def on_map_changed(self, message: MapChanged) -> None:
        self.pictures.append(message.picture)
        steps = len(self.timeline.views[-1].plan)
        done = len(self.pictures) - 1
        self.map_note = "" if done == steps else f"Rebuilding the map: step {done} of {steps} ..."
        self._show_map()

    def on_map_unavailable(self, message: MapUnavailable) -> None:
        self.map_note = message.reason
        self._show_map()

    def watch_position(self, position: int) -> None:
        self._show(position)

    def _show(self, position: int) -> None:
        timeline = self.timeline
        self.view = timeline.views[position]
        pane = self.event_log
        if pane is not None:
            pane.show([self.lines[i] for i in self.listed if i < position])
        self.status = RunStatus(
            Phase.REPLAY,
            self._where(position),
            timings=timings_text(
                self.view.step_under_way,
                self.view.decisions.seconds if self.view.decisions is not None else None,
            ),
        )
        self._show_map()

    def _where(self, position: int) -> str:
        """The status line's message: the position, and what its event was."""
        size = self.timeline.size
        cut = self.timeline.log.truncated_tail
        where = f"Event {position} of {size}"
        if position == size and cut:
            return f"{where}, the last: the log's final line was cut off mid-write, left out."
        if cut:
            where += " (log cut short)"
        if position == 0:
            return f"{where}: the start. → steps, n jumps to the next decision."
        line = self.lines[position - 1]
        return f"{where}: {line.plain.split(maxsplit=1)[-1]}"

    def _show_map(self) -> None:
        panel = self.query_one(OccupancyPanel)
        step = len(self.view.plan)
        panel.picture = self.pictures[step] if step < len(self.pictures) else None
        panel.note = self.map_note if panel.picture is None else ""

    def allows(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """The keys that would not move show dimmed at the start and at the end."""
        if action in ("previous_event", "previous_mark", "start") and self.position == 0:
            return None
        if action in ("next_event", "next_mark", "finish") and self.position == self.timeline.size:
            return None
        return True

    def action_next_event(self) -> None:
        """One event forward."""
        self.position = min(self.timeline.size, self.position + 1)

    def action_previous_event(self) -> None:
        """One event back."""
        self.position = max(0, self.position - 1)

    def action_next_mark(self) -> None:
        """To just after the next decision, help request or the end."""
        self.position = self.timeline.next_mark(self.position)

    def action_previous_mark(self) -> None:
        """Back to just after the previous decision or help request, or to the start."""
        self.position = self.timeline.previous_mark(self.position)

    def action_start(self) -> None:
        """To the start, before any event."""
        self.position = 0

    def action_finish(self) -> None:
        """To the end, after the last event."""
        self.position = self.timeline.size


def replay_app(log: Path) -> ReplayApp:
    """The replay screen over the session log ``log``; the one way the CLI and the tests
    build it. Raises :class:`UserError` when the log cannot be read."""
    return ReplayApp(read_timeline(log))
