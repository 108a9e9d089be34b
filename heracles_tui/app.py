"""The operator console over a live mission run, and the keys to drive it.

The run lives in a thread worker that posts messages back; the screen itself is the shared
:class:`ConsoleApp`. Between decisions the worker waits at a :class:`DecisionGate` the keys
open: ``space``/``s`` one decision, ``a`` until the next help request, ``p`` pause. Help
requests become a :class:`HelpScreen` whose answer goes back to the worker; an answer while
auto-running lets the run go on. ``n`` writes a new mission (:class:`NewMissionScreen`):
starting it closes the console with :attr:`OperatorApp.next_mission` set, for the command
line to run it next.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from typing import ClassVar

from rich.text import Text
from textual import work
from textual.binding import BindingType
from textual.geometry import Region
from textual.worker import Worker, WorkerState

from core.calibration_summary import CalibrationSummary
from core.errors import UserError
from core.events import (
    ActionBlocked,
    ActionExecuted,
    HelpAnswered,
    HelpRequested,
    MissionEnded,
    PromptBuilt,
)
from core.goal_grounding.calibration import DEFAULT_GROUNDING_ALPHA
from core.goal_grounding.confirm import WrittenMission
from core.grounding import ground
from core.operation.driver import MissionSession, drive
from core.operation.gate import DecisionGate
from core.operation.offer import rows
from core.operation.run_view import advance
from core.terminal_text import printable
from heracles_tui.console_app import ConsoleApp
from heracles_tui.event_text import counted, in_event_log, log_line, outcome_text
from heracles_tui.key_table import KeyTable, bindings, key
from heracles_tui.messages import (
    HelpNeeded,
    MapChanged,
    Prepared,
    RunEventPosted,
    StageChanged,
)
from heracles_tui.mission_run import posting
from heracles_tui.operator import TuiOperator
from heracles_tui.screens.calibration import CalibrationScreen
from heracles_tui.screens.help import HelpScreen
from heracles_tui.screens.new_mission import NewMissionScreen
from heracles_tui.widgets.mission import MissionInfo
from heracles_tui.widgets.occupancy import OccupancyPanel
from heracles_tui.widgets.status import Phase, RunStatus, stage_timings, timings_text

PAUSED_HINT = "space: step, a: run"
SAVE_TITLE = "\x1b[22;0t"
"""Push the terminal's title on its title stack (xterm, VTE terminals, tmux 3.x)."""
RESTORE_TITLE = "\x1b[23;0t"
"""Pop the title :data:`SAVE_TITLE` pushed: the terminal's own title again."""
NOTE_SECONDS = 30
"""How long the note about a practice run stays: time to read it while the model
loads (the mission pane's title keeps saying it)."""


class OperatorApp(ConsoleApp):
    """Operate one mission: watch the planner, answer its help requests."""

    TITLE = "HERACLEs operator console"
    KEYS: ClassVar[KeyTable] = (
        key(
            "space,s",
            "step",
            "step: let one decision through, then pause",
            "step",
            key_display="space",
        ),
        key("a", "auto", "auto-run until the robot next asks for help", "auto-run"),
        key("p", "pause", "pause before the next decision", "pause"),
        key("n", "new_mission", "write a new mission: its formula and sub-task texts", "new"),
        key("question_mark", "keys", "show this list", "keys", names="?", key_display="?"),
        key(
            "c",
            "calibration",
            "the calibration: M, alpha, q̄, its draw, its file and signature, its scores",
            "calibration",
            show=False,
        ),
        key("q", "quit_console", "quit (asks first while a mission runs)", "quit"),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)
    HELP_KEYS = HelpScreen.KEYS

    def __init__(
        self,
        session: MissionSession,
        clock: Callable[[], float] = time.perf_counter,
        *,
        bell: bool = True,
        practice: str = "",
        grounding_alpha: float = DEFAULT_GROUNDING_ALPHA,
    ) -> None:
        config = session.config
        predicates = {name: p.text for name, p in config.mission.predicates.items()}
        info = MissionInfo(
            formula=config.mission.formula,
            predicates=tuple(predicates.items()),
            planner=config.planner,
            alpha=config.alpha,
            model=session.scorer.model,
            padded=config.padded,
            log=str(session.log),
        )
        self.grounding = ground(config.scenario, config.mission)
        """The run's scenario and mission, grounded once: the console shows this DFA and the
        run plans on it."""
        super().__init__(self.grounding.mission.dfa, predicates, info)
        self.session = session
        self.clock = clock
        """Seconds on a monotonic clock, for the elapsed time shown."""
        self.gate = DecisionGate()
        self.operator = TuiOperator(self.post_message)
        self.helper = session.helper or self.operator
        self.ring = bell
        """Whether the terminal bell rings when the robot starts waiting for help."""
        self.practice = practice
        """What to say about a practice run at its start; empty: a real mission."""
        self.terminal_title: str | None = None
        """What the terminal's title was last set to (it says when the robot waits); None
        while it is the terminal's own, before the console sets it and once it is restored
        on exit."""
        self.calibration: CalibrationSummary | None = None
        """The run's calibration and where it came from, once prepared (the ``c`` screen);
        None before, or when the run forms no prediction sets."""
        self.error: BaseException | None = None
        """What stopped the run, when it did not end by itself."""
        self.grounding_alpha = grounding_alpha
        """The level of the grounding of a new mission's texts is 1 - this."""
        self.next_mission: WrittenMission | None = None
        """A mission written with ``n`` to run next, when the console closed for it."""
        self._started: float | None = None
        self._stage: tuple[StageChanged, float] | None = None
        """The countable stage under way (calibrating), as last reported, and when it
        began: its clock ticks every second, not only when a mission is done."""

    def begin(self) -> None:
        if self.practice:
            self.query_one("#mission").border_title = "Mission: a practice run"
            self.notify(self.practice, title="Practice run", timeout=NOTE_SECONDS)
        self.set_interval(1.0, self._tick)
        self._set_terminal_title(self._idle_title())
        self.run_mission()

    def _idle_title(self) -> str:
        mission = self.session.config.mission
        return f"HERACLEs: {printable(self.session.config.scenario.name)} {printable(mission.id)}"

    def _set_terminal_title(self, title: str) -> None:
        """Set the terminal window's (and tmux pane's) title, where there is a terminal; the
        first time, save the terminal's own title for :meth:`_restore_terminal_title`."""
        if self.terminal_title is None:
            self._write_terminal(SAVE_TITLE)
        self.terminal_title = title
        self._write_terminal(f"\x1b]2;{title}\x07")

    def _restore_terminal_title(self) -> None:
        """Give the terminal its own title back, if the console changed it."""
        if self.terminal_title is not None:
            self._write_terminal(RESTORE_TITLE)
            self.terminal_title = None

    def _write_terminal(self, sequence: str) -> None:
        """Write a control sequence to the terminal, where there is one."""
        if not self.is_headless and self._driver is not None:
            self._driver.write(sequence)

    @work(thread=True, exclusive=True, exit_on_error=False)
    def run_mission(self) -> None:
        """Prepare and run the mission in this worker thread."""
        drive(
            self.session,
            self.helper,
            [posting(self.post_message)],
            gate=self.gate,
            grounding=self.grounding,
        )

    def on_stage_changed(self, message: StageChanged) -> None:
        calibrating = message.stage.startswith(("Reading the", "Calibrating"))
        if calibrating and self.info is not None and not self.info.calibrated:
            what = message.stage[:1].lower() + message.stage[1:]
            self.info = replace(self.info, calibrating=what)
        if not message.total:
            self._stage = None
        elif self._stage is None or self._stage[0].stage != message.stage:
            self._stage = (message, self.clock())
        else:
            self._stage = (message, self._stage[1])
        self.status = self._stage_status(message)

    def _stage_status(self, message: StageChanged) -> RunStatus:
        """The status line of a preparation stage, with its clock when it is countable."""
        timings: tuple[str, ...] = ()
        if message.total and self._stage is not None:
            elapsed = self.clock() - self._stage[1]
            timings = (stage_timings(message.done or 0, message.total, elapsed),)
        return RunStatus(
            Phase.LOADING, f"{message.stage} ...", message.done, message.total, timings
        )

    def on_prepared(self, message: Prepared) -> None:
        self.calibration = message.calibration
        if message.uncovered:
            self.notify(message.uncovered, title="Outside the guarantee", severity="warning")
            if self.event_log is not None:
                self.event_log.add(Text(f"⚠ {message.uncovered}", style="bold yellow"))
        if self.info is not None:
            self.info = replace(
                self.info, model=message.model, threshold=message.threshold, calibrated=True
            )
        self._started = self.clock()
        self.status = RunStatus(Phase.PAUSED, f"Ready. {PAUSED_HINT}", timings=self._timings())

    def on_run_event_posted(self, message: RunEventPosted) -> None:
        event = message.event
        pane = self.event_log
        if in_event_log(event) and pane is not None:
            pane.add(log_line(event, self.view))
        self.view = advance(self.view, event)
        self.status = self._status_after(event)

    def _status_after(self, event: object) -> RunStatus:
        timings = self._timings()
        match event:
            case MissionEnded(success=True):
                asked = counted(event.help_requests, "help request")
                done = f"Mission accomplished in {counted(event.steps, 'step')}, {asked}."
                return RunStatus(Phase.DONE, f"{done} q quits.", timings=timings)
            case MissionEnded():
                return RunStatus(Phase.FAILED, outcome_text(event), timings=timings)
            case HelpRequested():
                return RunStatus(Phase.HELP, "The robot asks for help.", timings=timings)
            case ActionBlocked():
                blocked = f"{event.text!r} was blocked: {event.reason}"
                return RunStatus(Phase.BLOCKED, blocked, timings=timings)
            case PromptBuilt() if not self.gate.auto:
                subtask = self.view.subtask
                step = f"{subtask.next}'s step" if subtask is not None else "mission step"
                where = f"Paused before {step} {event.k + 1}."
                if self.status.phase is Phase.BLOCKED:
                    return replace(self.status, message=f"{where} {self.status.message}")
                return RunStatus(Phase.PAUSED, f"{where} {PAUSED_HINT}", timings=timings)
            case HelpAnswered() | ActionExecuted() if self.status.phase is Phase.HELP:
                return RunStatus(Phase.RUNNING, "Carrying out the answer ...", timings=timings)
            case _:
                # A help request holds until answered; a pause or a block until the next key.
                held = self.status.phase is Phase.HELP or (
                    not self.gate.auto and self.status.phase in (Phase.PAUSED, Phase.BLOCKED)
                )
                if held:
                    return replace(self.status, timings=timings)
                return RunStatus(Phase.RUNNING, self._running_text(), timings=timings)

    def _running_text(self) -> str:
        if self.gate.auto:
            return "Running until the next help request (p pauses)."
        return "Deciding one step ..."

    def _timings(self) -> tuple[str, ...]:
        view = self.view
        return timings_text(
            view.step_under_way,
            view.decisions.seconds if view.decisions is not None else None,
            None if self._started is None else self.clock() - self._started,
        )

    def _tick(self) -> None:
        if self._started is None:
            if self._stage is not None and self.status.phase is Phase.LOADING:
                self.status = self._stage_status(self._stage[0])
        elif self.view.end is None:
            self.status = replace(self.status, timings=self._timings())

    def action_calibration(self) -> None:
        """Show the calibration (over a help request too, which waits underneath)."""
        if isinstance(self.screen, CalibrationScreen):
            return
        info = self.info
        if info is not None and not info.calibrated:
            waiting = (
                f"The run is not calibrated yet: {info.calibrating or 'loading the model'} "
                "... This screen shows the calibration once it is known."
            )
        else:
            waiting = (
                "This run forms no prediction sets (SayCan, or --help-policy none), so it "
                "has no calibration."
            )
        self.push_screen(CalibrationScreen(self.calibration, waiting))

    def on_map_changed(self, message: MapChanged) -> None:
        self.query_one(OccupancyPanel).picture = message.picture

    def on_help_needed(self, message: HelpNeeded) -> None:
        self.status = RunStatus(
            Phase.HELP, "The robot asks for help: pick or halt.", timings=self._timings()
        )
        if self.ring:
            self.bell()
        subtask = f" ({printable(message.request.subtask)})" if message.request.subtask else ""
        self._set_terminal_title(f"HERACLEs: the robot asks for help{subtask}")
        config = self.session.config
        offer = rows(
            message.request,
            config.scenario,
            config.mission.predicates,
            self.grounding.scenario.decisions,
        )
        threshold = self.view.decisions.threshold if self.view.decisions is not None else None
        screen = HelpScreen(
            message.request,
            offer,
            self._help_region,
            threshold,
            mission_step=self.view.step_under_way,
            whole_mission=self.whole_mission,
        )
        self.push_screen(screen, self._answered)

    def _answered(self, decision: int | None) -> None:
        """The operator's answer goes to the waiting run; the title stops saying it waits."""
        self._set_terminal_title(self._idle_title())
        self.operator.give(decision)

    def _help_region(self) -> Region:
        """Where the help box goes: over the prediction-set pane, which it replaces."""
        return self.query_one("#decisions").region

    def on_worker_state_changed(self, event: Worker.StateChanged) -> None:
        if event.state is not WorkerState.ERROR:
            return
        error = event.worker.error
        self.error = error
        text = error.message if isinstance(error, UserError) else f"{type(error).__name__}: {error}"
        pane = self.event_log
        if pane is not None:
            pane.add(Text(f"The run stopped: {text}", style="bold red"))
        self.status = RunStatus(Phase.FAILED, f"The run stopped: {text}", timings=self._timings())

    @property
    def mission_running(self) -> bool:
        """Whether a mission is under way (so quitting needs a confirmation)."""
        return self.view.end is None and self.status.phase is not Phase.FAILED

    def allows(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """Stepping, auto-running and pausing show dimmed once the mission is over."""
        if action in ("step", "auto", "pause") and not self.mission_running:
            return None
        if action == "new_mission" and self.status.phase is Phase.LOADING:
            return None  # the run is loading the model, which the new mission's grounding uses
        return True

    def action_step(self) -> None:
        """Let one decision through."""
        if self.mission_running:
            self.gate.step()
            if self.status.phase in (Phase.PAUSED, Phase.BLOCKED):
                self.status = RunStatus(
                    Phase.RUNNING, "Deciding one step ...", timings=self._timings()
                )

    def action_auto(self) -> None:
        """Run decisions until the next help request."""
        if self.mission_running:
            self.gate.run()
            self.status = RunStatus(Phase.RUNNING, self._running_text(), timings=self._timings())

    def action_pause(self) -> None:
        """Stop before the next decision."""
        if self.mission_running:
            self.gate.pause()
            self.status = RunStatus(
                Phase.PAUSED,
                f"Pausing before the next decision. {PAUSED_HINT}",
                timings=self._timings(),
            )

    def action_new_mission(self) -> None:
        """Write a new mission; starting it ends this console's run (its log can resume)."""
        note = ""
        if self.mission_running:
            self.action_pause()
            log = self.session.log
            note = f"Starting it stops this mission; heracles run --resume {log} continues it."
        config = self.session.config
        screen = NewMissionScreen(
            config.scenario, self.session.scorer, self.grounding_alpha, note=note
        )
        self.push_screen(screen, self._written)

    def _written(self, written: WrittenMission | None) -> None:
        """A mission to start closes this console for the next (see :attr:`next_mission`)."""
        if written is not None:
            self.next_mission = written
            self.exit()

    def on_unmount(self) -> None:
        """However the console ends (q, Ctrl-Q, Ctrl-C, an error), the run stops and the
        terminal gets its title back (the driver still writes until after unmounting)."""
        self._restore_terminal_title()
        self.gate.close()
        self.operator.cancel()


def operator_app(
    session: MissionSession,
    clock: Callable[[], float] = time.perf_counter,
    *,
    bell: bool = True,
    practice: str = "",
    grounding_alpha: float = DEFAULT_GROUNDING_ALPHA,
) -> OperatorApp:
    """The console for ``session``; the one way the CLI and the tests build it.

    ``clock`` is for snapshot tests, whose elapsed time must not move; ``bell`` False keeps
    the terminal bell quiet when the robot asks for help (``--no-bell``); ``practice``: what
    to say about a practice run at its start (``--practice``); a new mission's texts are
    grounded at 1 - ``grounding_alpha`` (``--grounding-alpha``).
    """
    return OperatorApp(
        session, clock, bell=bell, practice=practice, grounding_alpha=grounding_alpha
    )
