"""The operator console: one screen over a mission run, and the keys to drive it.

The app owns the state (the folded :class:`RunView`, the status, the mission info) and hands
it to the panels; the run lives in a thread worker that posts messages back. Between
decisions the worker waits at a :class:`DecisionGate` the keys open: ``space``/``s`` one
decision, ``a`` until the next help request, ``p`` pause. Help requests become a
:class:`HelpScreen` whose answer goes back to the worker.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from typing import ClassVar

from textual import work
from textual.app import App, ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.reactive import reactive
from textual.widgets import Footer, RichLog
from textual.worker import Worker, WorkerState

from core.errors import UserError
from core.events import (
    ActionBlocked,
    ActionExecuted,
    HelpAnswered,
    HelpRequested,
    MissionEnded,
    PromptBuilt,
    Scored,
)
from core.ltl.dfa import build_dfa
from core.ltl.parser import parse
from heracles_tui.event_text import log_line
from heracles_tui.gate import DecisionGate, RunCancelledError
from heracles_tui.messages import (
    HelpNeeded,
    MapChanged,
    Prepared,
    RunEventPosted,
    StageChanged,
)
from heracles_tui.mission_run import MissionSession, drive
from heracles_tui.operator import TuiOperator
from heracles_tui.run_view import RunView, apply
from heracles_tui.screens.help import HelpScreen
from heracles_tui.screens.keys import KeysScreen
from heracles_tui.screens.quit import QuitScreen
from heracles_tui.widgets.decisions import DecisionsPanel
from heracles_tui.widgets.dfa import DfaPanel
from heracles_tui.widgets.mission import MissionInfo, MissionPanel
from heracles_tui.widgets.occupancy import OccupancyPanel
from heracles_tui.widgets.plan import PlanPanel
from heracles_tui.widgets.status import Phase, Status, StatusLine
from heracles_tui.widgets.subtask import SubtaskPanel

PAUSED_HINT = "space: step, a: run"


class OperatorApp(App[None]):
    """Operate one mission: watch the planner, answer its help requests."""

    CSS_PATH = "operator.tcss"
    TITLE = "HERACLEs operator console"
    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("space,s", "step", "step", key_display="space"),
        Binding("a", "auto", "auto-run"),
        Binding("p", "pause", "pause"),
        Binding("question_mark", "keys", "keys", key_display="?"),
        Binding("q", "quit_console", "quit"),
    ]

    view: reactive[RunView] = reactive(RunView(dfa_state=""), init=False)
    """The run as folded from its events so far."""
    status: reactive[Status] = reactive(Status(Phase.LOADING, "Starting ..."), init=False)
    """What the run is doing now."""
    info: reactive[MissionInfo | None] = reactive(None, init=False)
    """The mission and its conformal settings."""

    def __init__(
        self, session: MissionSession, clock: Callable[[], float] = time.perf_counter
    ) -> None:
        super().__init__()
        self.session = session
        self.clock = clock
        """Seconds on a monotonic clock, for the elapsed time shown."""
        self.gate = DecisionGate()
        self.operator = TuiOperator(self.post_message)
        self.helper = session.helper or self.operator
        config = session.config
        self.dfa = build_dfa(parse(config.mission.formula))
        self.predicates = {name: p.text for name, p in config.mission.predicates.items()}
        self.set_reactive(OperatorApp.view, RunView(dfa_state=self.dfa.initial))
        self.set_reactive(
            OperatorApp.info,
            MissionInfo(
                formula=config.mission.formula,
                predicates=tuple(self.predicates.items()),
                planner=config.planner,
                alpha=config.alpha,
                model=session.scorer.model,
            ),
        )
        self.error: BaseException | None = None
        """What stopped the run, when it did not end by itself."""
        self._started: float | None = None
        self._scored_seconds: float | None = None

    def compose(self) -> ComposeResult:
        with Horizontal(id="body"):
            # The sub-task before the DFA: on a small screen a large DFA is what gets cut.
            with VerticalScroll(id="left"):
                yield MissionPanel(id="mission", classes="panel")
                yield SubtaskPanel(self.predicates, id="subtask", classes="panel")
                yield DfaPanel(self.dfa, id="dfa", classes="panel")
                yield OccupancyPanel(id="map", classes="panel")
            with Vertical(id="right"):
                yield DecisionsPanel(id="decisions", classes="panel")
                yield PlanPanel(id="plan", classes="panel")
                yield RichLog(id="log", classes="panel", wrap=True, min_width=20, max_lines=2000)
        yield StatusLine(id="status")
        yield Footer()

    def on_mount(self) -> None:
        titles = {
            "mission": "Mission",
            "dfa": "DFA",
            "subtask": "Sub-task",
            "decisions": "Prediction set C",
            "plan": "Plan",
            "log": "Events",
            "map": "Map (the robot's, as it grows)",
        }
        for widget_id, title in titles.items():
            self.query_one(f"#{widget_id}").border_title = title
        self.query_one(MissionPanel).info = self.info
        self._show_view(self.view)
        self.query_one(StatusLine).status = self.status
        self.query_one(OccupancyPanel).display = False
        self.set_interval(1.0, self._tick)
        self.run_mission()

    @work(thread=True, exclusive=True, exit_on_error=False)
    def run_mission(self) -> None:
        """Prepare and run the mission in this worker thread."""
        try:
            drive(self.session, self.helper, self.gate, self.post_message)
        except RunCancelledError:
            return

    def watch_view(self, view: RunView) -> None:
        self._show_view(view)

    def watch_status(self, status: Status) -> None:
        self.query_one(StatusLine).status = status

    def watch_info(self, info: MissionInfo | None) -> None:
        self.query_one(MissionPanel).info = info

    def _show_view(self, view: RunView) -> None:
        self.query_one(DfaPanel).view = view
        self.query_one(SubtaskPanel).view = view
        self.query_one(DecisionsPanel).decisions = view.decisions
        self.query_one(PlanPanel).plan = view.plan
        decisions = self.query_one("#decisions")
        if view.decisions is None:
            decisions.border_title = "Prediction set C"
        else:
            size = len(view.decisions.members or ())
            decisions.border_title = f"Prediction set C, step {view.decisions.k + 1}: |C| = {size}"

    def on_stage_changed(self, message: StageChanged) -> None:
        self.status = Status(Phase.LOADING, f"{message.stage} ...", message.done, message.total)

    def on_prepared(self, message: Prepared) -> None:
        if self.info is not None:
            self.info = replace(
                self.info, model=message.model, threshold=message.threshold, calibrated=True
            )
        self._started = self.clock()
        self.status = Status(Phase.PAUSED, f"Ready. {PAUSED_HINT}", timings=self._timings())

    def on_run_event_posted(self, message: RunEventPosted) -> None:
        event = message.event
        self.view = apply(self.view, event)
        line = log_line(event)
        if line:
            self.query_one(RichLog).write(line)
        if isinstance(event, Scored):
            self._scored_seconds = event.seconds
        self.status = self._status_after(event)

    def _status_after(self, event: object) -> Status:
        timings = self._timings()
        match event:
            case MissionEnded(success=True):
                return Status(Phase.DONE, f"Mission accomplished. {event.reason}", timings=timings)
            case MissionEnded():
                return Status(Phase.FAILED, f"Mission failed. {event.reason}", timings=timings)
            case HelpRequested():
                return Status(Phase.HELP, "The robot asks for help.", timings=timings)
            case ActionBlocked():
                blocked = f"{event.text!r} was blocked: {event.reason}"
                return Status(Phase.BLOCKED, blocked, timings=timings)
            case PromptBuilt() if not self.gate.auto:
                task = self.view.subtask.next if self.view.subtask is not None else "the mission"
                where = f"Paused before step {event.k + 1} of {task}."
                if self.status.phase is Phase.BLOCKED:
                    return replace(self.status, message=f"{where} {self.status.message}")
                return Status(Phase.PAUSED, f"{where} {PAUSED_HINT}", timings=timings)
            case HelpAnswered() | ActionExecuted() if self.status.phase is Phase.HELP:
                return Status(Phase.RUNNING, "Carrying out the answer ...", timings=timings)
            case _:
                # A help request holds until answered; a pause or a block until the next key.
                held = self.status.phase is Phase.HELP or (
                    not self.gate.auto and self.status.phase in (Phase.PAUSED, Phase.BLOCKED)
                )
                if held:
                    return replace(self.status, timings=timings)
                return Status(Phase.RUNNING, self._running_text(), timings=timings)

    def _running_text(self) -> str:
        if self.gate.auto:
            return "Running until the next help request (p pauses)."
        return "Deciding one step ..."

    def _timings(self) -> str:
        parts = [f"t={self.view.plan[-1].t if self.view.plan else 0}"]
        if self._scored_seconds is not None:
            parts.append(f"scored in {self._scored_seconds:.1f} s")
        if self._started is not None:
            elapsed = int(self.clock() - self._started)
            parts.append(f"{elapsed // 60:02d}:{elapsed % 60:02d}")
        return "  ".join(parts)

    def _tick(self) -> None:
        if self.view.end is None and self._started is not None:
            self.status = replace(self.status, timings=self._timings())

    def on_map_changed(self, message: MapChanged) -> None:
        self.query_one(OccupancyPanel).picture = message.picture

    def on_help_needed(self, message: HelpNeeded) -> None:
        self.status = Status(
            Phase.HELP, "The robot asks for help: pick or halt.", timings=self._timings()
        )
        self.push_screen(HelpScreen(message.request), self.operator.give)

    def on_worker_state_changed(self, event: Worker.StateChanged) -> None:
        if event.state is not WorkerState.ERROR:
            return
        error = event.worker.error
        self.error = error
        text = error.message if isinstance(error, UserError) else f"{type(error).__name__}: {error}"
        self.query_one(RichLog).write(f"The run stopped: {text}")
        self.status = Status(Phase.FAILED, f"The run stopped: {text}", timings=self._timings())

    @property
    def mission_running(self) -> bool:
        """Whether a mission is under way (so quitting needs a confirmation)."""
        return self.view.end is None and self.status.phase is not Phase.FAILED

    def action_step(self) -> None:
        """Let one decision through."""
        if self.mission_running:
            self.gate.step()
            if self.status.phase in (Phase.PAUSED, Phase.BLOCKED):
                self.status = Status(
                    Phase.RUNNING, "Deciding one step ...", timings=self._timings()
                )

    def action_auto(self) -> None:
        """Run decisions until the next help request."""
        if self.mission_running:
            self.gate.run()
            self.status = Status(Phase.RUNNING, self._running_text(), timings=self._timings())

    def action_pause(self) -> None:
        """Stop before the next decision."""
        if self.mission_running:
            self.gate.pause()
            self.status = Status(
                Phase.PAUSED,
                f"Pausing before the next decision. {PAUSED_HINT}",
                timings=self._timings(),
            )

    def action_keys(self) -> None:
        """Show what each key does."""
        self.push_screen(KeysScreen())

    def action_quit_console(self) -> None:
        """Quit, asking first while a mission runs."""
        if not self.mission_running:
            self.exit()
            return

        def answered(quit_now: bool | None) -> None:
            if quit_now:
                self.exit()

        self.push_screen(QuitScreen(), answered)

    def on_unmount(self) -> None:
        self.gate.close()
        self.operator.cancel()


def operator_app(
    session: MissionSession, clock: Callable[[], float] = time.perf_counter
) -> OperatorApp:
    """The console for ``session``; the one way the CLI and the tests build it.

    ``clock`` is for snapshot tests, whose elapsed time must not move.
    """
    return OperatorApp(session, clock)
