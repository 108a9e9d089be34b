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
from textual.binding import BindingType
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.events import Resize
from textual.reactive import reactive
from textual.screen import ModalScreen
from textual.widgets import Footer

from core.ltl.dfa import Dfa
from core.operation.run_view import RunView
from core.planners import planner
from heracles_tui.key_table import KeyTable, bindings, key, listed_keys
from heracles_tui.screens.keys import KeysScreen
from heracles_tui.screens.quit import QuitScreen
from heracles_tui.widgets.decisions import DecisionsPanel
from heracles_tui.widgets.dfa import DfaPanel
from heracles_tui.widgets.event_log import EventLog
from heracles_tui.widgets.mission import MissionInfo, MissionPanel
from heracles_tui.widgets.occupancy import OccupancyPanel
from heracles_tui.widgets.plan import PlanPanel
from heracles_tui.widgets.status import Phase, RunStatus, StatusLine
from heracles_tui.widgets.subtask import SubtaskPanel

TITLES = {
    "mission": "Mission",
    "dfa": "DFA",
    "subtask": "Sub-task",
    "decisions": "Prediction set C",
    "plan": "Plan, by mission step",
    "log": "Events, by mission step",
    "map": "Map (the robot's, as it grows)",
}
SIDE_PANES = ("mission", "dfa", "map", "log")
"""The panes a small terminal shows one at a time (``v`` cycles), under the sub-task with
Sigma_unsafe and Sigma_unc, so that each has room and the prediction set keeps its own; the
event log shows below the plan, with the mission beside it."""
WIDE = (120, 40)
"""The smallest terminal that shows every pane at once."""


def is_compact(width: int, height: int) -> bool:
    """Whether a terminal of this size shows the side panes one at a time."""
    return width < WIDE[0] or height < WIDE[1]


class ConsoleApp(App[None]):
    """One screen over a mission: mission, sub-task, DFA and map left; C, plan, log right.

    Below 120 x 40 cells the DFA, the map and the event log share one place, one at a time.
    """

    CSS_PATH = "operator.tcss"
    ENABLE_COMMAND_PALETTE = False
    HORIZONTAL_BREAKPOINTS = [(0, "-narrow"), (WIDE[0], "-wide")]  # noqa: RUF012 (App's type)
    VERTICAL_BREAKPOINTS = [(0, "-short"), (WIDE[1], "-tall")]  # noqa: RUF012
    KEYS: ClassVar[KeyTable] = (
        key(
            "v",
            "next_side",
            "on a small terminal: show the mission, DFA, map or events",
            "mission/DFA/map/events",
            key_display="v",
        ),
        key("l", "copy_log", "copy the session log's path", "copy log path", show=False),
        key(
            "ctrl+q,ctrl+c",
            "interrupt",
            "quit as q does; pressed twice, quits at once",
            names="Ctrl-Q, Ctrl-C",
            show=False,
            priority=True,
        ),
    )
    """The keys of every console screen; each screen's own come first in the ``?`` list."""
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)
    HELP_KEYS: ClassVar[KeyTable] = ()
    """The keys of a help request, when this screen asks one."""

    view: reactive[RunView] = reactive(RunView(dfa_state=""), init=False)
    """The run as folded from its events so far."""
    status: reactive[RunStatus] = reactive(
        RunStatus(Phase.LOADING, "Starting ..."), init=False, bindings=True
    )
    """What the run is doing now (which keys are of use depends on it)."""
    info: reactive[MissionInfo | None] = reactive(None, init=False)
    """The mission and its conformal settings."""
    side: reactive[str] = reactive("mission", init=False)
    """Which of :data:`SIDE_PANES` a small terminal shows."""

    def __init__(self, dfa: Dfa, predicates: Mapping[str, str], info: MissionInfo) -> None:
        super().__init__()
        self.dfa = dfa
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
        self.query_one(SubtaskPanel).whole_mission = self.whole_mission
        self._arrange(self.size.width, self.size.height)
        self.watch_side(self.side)
        self._show_view(self.view)
        self.query_one(StatusLine).status = self.status
        self.begin()

    def begin(self) -> None:
        """Start feeding the screen events, once it is mounted."""
        raise NotImplementedError

    def refresh_bindings(self) -> None:
        """Refresh the footer's keys, unless the screens are gone (closing while the run
        posts a status)."""
        if self.screen_stack:
            super().refresh_bindings()

    def watch_view(self, view: RunView) -> None:
        if self.query(DfaPanel):  # none while closing: the run may still post an event
            self._show_view(view)

    def watch_status(self, status: RunStatus) -> None:
        for line in self.query(StatusLine):  # none while closing: the panes go first
            line.status = status

    def watch_info(self, info: MissionInfo | None) -> None:
        self.query_one(MissionPanel).info = info

    def watch_side(self, side: str) -> None:
        for pane in SIDE_PANES:
            chosen = pane == side or (pane == "mission" and side == "log")
            self.query_one(f"#{pane}").set_class(chosen, "-chosen")
        self.call_after_refresh(self._replace_modal)

    def on_resize(self, event: Resize) -> None:
        self._arrange(event.size.width, event.size.height)

    def _arrange(self, width: int, height: int) -> None:
        """A small terminal shows the sub-task first, the chosen side pane under it; a large
        one the mission first."""
        left = self.query_one("#left")
        mission, subtask = self.query_one("#mission"), self.query_one("#subtask")
        if is_compact(width, height) and left.children.index(subtask) > 0:
            left.move_child(subtask, before=mission)
        elif not is_compact(width, height) and left.children.index(mission) > 0:
            left.move_child(mission, before=subtask)

    def _replace_modal(self) -> None:
        """Lay a box that covers a pane over it again (the panes moved)."""
        place = getattr(self.screen, "place", None)
        if callable(place):
            place()

    @property
    def whole_mission(self) -> bool:
        """Whether the planner plans the whole mission with one prompt (KnowNo, SayCan):
        no sub-tasks, so no Sigma_unsafe or Sigma_unc either."""
        info = self.info
        return info is not None and not planner(info.planner).subtask_prompts

    @property
    def compact(self) -> bool:
        """Whether the terminal is too small to show every pane at once."""
        main = self.screen_stack[0] if self.screen_stack else None
        return main is not None and (main.has_class("-narrow") or main.has_class("-short"))

    def action_next_side(self) -> None:
        """Show the next of the mission, the DFA, the map (when there is one) and the event
        log."""
        panes = [
            p for p in SIDE_PANES if p != "map" or not self.query_one("#map").has_class("-empty")
        ]
        at = panes.index(self.side) if self.side in panes else -1
        self.side = panes[(at + 1) % len(panes)]

    def action_copy_log(self) -> None:
        """Copy the session log's path to the clipboard (where the terminal allows it)."""
        if self.info is not None and self.info.log:
            self.copy_to_clipboard(self.info.log)
            self.notify(f"Copied the session log's path: {self.info.log}", timeout=4)

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """A modal screen owns the keys: nothing moves underneath it, except the app actions
        it names in ``APP_ACTIONS`` (and binds itself). ``v`` matters only on a small
        terminal; the rest is the screen's own (:meth:`allows`)."""
        modal = self.screen if isinstance(self.screen, ModalScreen) else None
        if action == "interrupt":
            return True
        if modal is not None and action not in getattr(modal, "APP_ACTIONS", ()):
            return False
        if action == "next_side":
            return True if self.compact else None
        return self.allows(action, parameters)

    def allows(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """Whether ``action`` may run now (None: shown dimmed); every action by default."""
        return True

    def _show_view(self, view: RunView) -> None:
        self.query_one(DfaPanel).view = view
        self.query_one(SubtaskPanel).view = view
        self.query_one(DecisionsPanel).decisions = view.decisions
        self.query_one(PlanPanel).plan = view.plan
        self._title_decisions(view)

    def _title_decisions(self, view: RunView) -> None:
        """The set's pane names the step two ways: the sub-task's and the mission's."""
        decisions = self.query_one(DecisionsPanel)
        if view.decisions is None:
            decisions.titles = (TITLES["decisions"],)
            return
        size = len(view.decisions.members or ())
        step, k = view.decisions.step, view.decisions.k + 1
        subtask = view.subtask.next if view.subtask is not None else None
        if subtask is None:
            decisions.titles = (f"Prediction set C, mission step {step}: |C| = {size}",)
            return
        decisions.titles = (
            f"Prediction set C, {subtask} step {k} (mission step {step}): |C| = {size}",
            f"C, {subtask} step {k} (mission step {step}): |C| = {size}",
            f"C, {subtask} step {k} (mission {step}): |C| = {size}",
        )

    @property
    def event_log(self) -> EventLog | None:
        """The event log pane of the main screen (under any box open over it); None once it
        is gone, when the app is closing while the run's thread still posts events."""
        main = self.screen_stack[0] if self.screen_stack else None
        found = [] if main is None else list(main.query(EventLog))
        return found[0] if found else None

    @property
    def mission_running(self) -> bool:
        """Whether quitting needs a confirmation (a mission is under way)."""
        return False

    def action_keys(self) -> None:
        """Show what each key does (over a help request too, which waits underneath)."""
        if not isinstance(self.screen, KeysScreen):
            self.push_screen(KeysScreen(listed_keys(type(self)), self.HELP_KEYS))

    def action_interrupt(self) -> None:
        """Ctrl-Q or Ctrl-C: as q, but pressed while the quit question is open, quits."""
        if isinstance(self.screen, QuitScreen):
            self.exit()
            return
        self.action_quit_console()

    def action_quit_console(self) -> None:
        """Quit, asking first while a mission runs."""
        if not self.mission_running:
            self.exit()
            return

        def answered(quit_now: bool | None) -> None:
            if quit_now:
                self.exit()

        self.push_screen(QuitScreen(), answered)
