"""The operator screen, shared by a live run and a replay: panels over the folded run.

:class:`ConsoleApp` owns what the screen shows (the :class:`RunView`, the status, the
mission info, the event log and the map) and hands it to the panels ("attributes down").
It does not know where the events come from: :class:`~heracles_tui.app.OperatorApp` runs a
mission in a worker, :class:`~heracles_tui.replay_app.ReplayApp` steps through a session log.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from textual.app import App, ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.reactive import reactive
from textual.widgets import Footer

from core.ltl.dfa import build_dfa
from core.ltl.parser import parse
from heracles_tui.run_view import RunView
from heracles_tui.screens.keys import Keys, KeysScreen
from heracles_tui.screens.quit import QuitScreen
from heracles_tui.widgets.decisions import DecisionsPanel
from heracles_tui.widgets.dfa import DfaPanel
from heracles_tui.widgets.event_log import EventLog
from heracles_tui.widgets.mission import MissionInfo, MissionPanel
from heracles_tui.widgets.occupancy import OccupancyPanel
from heracles_tui.widgets.plan import PlanPanel
from heracles_tui.widgets.status import Phase, Status, StatusLine
from heracles_tui.widgets.subtask import SubtaskPanel

TITLES = {
    "mission": "Mission",
    "dfa": "DFA",
    "subtask": "Sub-task",
    "decisions": "Prediction set C",
    "plan": "Plan",
    "log": "Events",
    "map": "Map (the robot's, as it grows)",
}


class ConsoleApp(App[None]):
    """One screen over a mission: mission, sub-task, DFA and map left; C, plan, log right."""

    CSS_PATH = "operator.tcss"
    ENABLE_COMMAND_PALETTE = False
    KEYS: ClassVar[Keys] = ()
    """What the keys of this screen do, for the ``?`` list."""
    HELP_KEYS: ClassVar[Keys] = ()
    """The keys of a help request, when this screen asks one."""

    view: reactive[RunView] = reactive(RunView(dfa_state=""), init=False)
    """The run as folded from its events so far."""
    status: reactive[Status] = reactive(
        Status(Phase.LOADING, "Starting ..."), init=False, bindings=True
    )
    """What the run is doing now (which keys are of use depends on it)."""
    info: reactive[MissionInfo | None] = reactive(None, init=False)
    """The mission and its conformal settings."""

    def __init__(self, formula: str, predicates: Mapping[str, str], info: MissionInfo) -> None:
        super().__init__()
        self.dfa = build_dfa(parse(formula))
        self.predicates = dict(predicates)
        self.set_reactive(ConsoleApp.view, RunView(dfa_state=self.dfa.initial))
        self.set_reactive(ConsoleApp.info, info)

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
                yield EventLog(id="log", classes="panel")
        yield StatusLine(id="status")
        yield Footer()

    def on_mount(self) -> None:
        for widget_id, title in TITLES.items():
            self.query_one(f"#{widget_id}").border_title = title
        self.query_one(MissionPanel).info = self.info
        self._show_view(self.view)
        self.query_one(StatusLine).status = self.status
        self.begin()

    def begin(self) -> None:
        """Start feeding the screen events, once it is mounted."""
        raise NotImplementedError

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
            decisions.border_title = TITLES["decisions"]
        else:
            size = len(view.decisions.members or ())
            decisions.border_title = f"Prediction set C, step {view.decisions.k + 1}: |C| = {size}"

    @property
    def event_log(self) -> EventLog:
        """The event log pane."""
        return self.query_one(EventLog)

    @property
    def mission_running(self) -> bool:
        """Whether quitting needs a confirmation (a mission is under way)."""
        return False

    def action_keys(self) -> None:
        """Show what each key does."""
        self.push_screen(KeysScreen(self.KEYS, self.HELP_KEYS))

    def action_quit_console(self) -> None:
        """Quit, asking first while a mission runs."""
        if not self.mission_running:
            self.exit()
            return

        def answered(quit_now: bool | None) -> None:
            if quit_now:
                self.exit()

        self.push_screen(QuitScreen(), answered)
