"""The operator console driven by key presses, on the kitchen with a scripted LLM.

Each test asserts on what the run did (the app's folded view) and on the session log.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import pytest
from rich.console import Console
from textual import events
from textual.widgets import OptionList, Static

from core.calibration import CalibrationFile
from core.events import HelpReason, HelpRequested
from core.grounding import ground
from core.operation.driver import MissionSession, drive
from core.operation.gate import DecisionGate
from core.replay.resume import resumable
from core.scenario.loader import load
from core.session import automatic_helper
from core.session_log import read_session_log
from heracles_tui.app import OperatorApp, operator_app
from heracles_tui.messages import RunEventPosted, StageChanged
from heracles_tui.mission_run import RESUMING, posting
from heracles_tui.screens.help import HelpScreen
from heracles_tui.screens.keys import KeysScreen
from heracles_tui.screens.quit import QuitScreen
from heracles_tui.widgets.mission import MissionPanel
from heracles_tui.widgets.status import Phase
from heracles_tui.widgets.subtask import SubtaskPanel
from tests.llm.deterministic import DeterministicTestBackend
from tests.planner.replayed import SCENARIOS, lines, record, untimed
from tests.tui.console import APPLE, APPLE_TASK, LOST, TORN, session, until

pytestmark = pytest.mark.anyio

COKE = [["go to the table"], ["pick up Coke can 2"], ["go to location A"], ["put down"]]
SIZE = (100, 30)


def _hints(app: OperatorApp) -> str:
    """The help box's hints, on one line."""
    assert isinstance(app.screen, HelpScreen)
    return app.screen.hint_text


def _events(log: Path, kind: str) -> list[dict[str, object]]:
    return [e for e in read_session_log(log).events if e["type"] == kind]


def _done(app: OperatorApp) -> Callable[[], bool]:
    return lambda: app.view.end is not None


async def test_picking_from_the_set_carries_the_decision_out(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("space")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        assert app.status.phase is Phase.HELP
        await pilot.press("2")  # 1 is "go to the counter", 2 "go to the table"
        await until(pilot, lambda: len(app.view.plan) == 1)
        await pilot.press("a")
        await until(pilot, _done(app))
        assert app.view.end is not None and app.view.end.success
        assert app.view.plan[0].text == "go to the table" and app.view.plan[0].helped == "operator"
        answered = '  1 operator answered "go to the table" after'
        assert any(line.plain.startswith(answered) for line in app.event_log.texts)
    [answer] = _events(app.session.log, "help_answer")
    assert answer["decision"] == 1 and answer["who"] == "operator"
    assert isinstance(answer["seconds"], float) and answer["seconds"] >= 0


async def test_a_halt_that_ends_the_mission_is_confirmed_first(tmp_path: Path) -> None:
    # Coke can 2 must come first; with it halted no sub-task is left, and the end says why.
    script = {"Deliver Coke can 2 to location A": LOST + COKE}
    app = operator_app(session(tmp_path, script, "coke_before_apple"))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        keys = _hints(app)
        assert "h halt, which ends the mission: no other sub-task is left (asks first)" in keys
        await pilot.press("h")
        keys = _hints(app)
        assert "Halting ends the mission" in keys and "y: halt and end it" in keys
        await pilot.press("1")  # picks nothing while the halt waits for its answer
        await pilot.press("n")
        assert isinstance(app.screen, HelpScreen) and not app.screen.confirming
        await pilot.press("h", "y")
        await until(pilot, _done(app))
        assert [(atom, why.value) for atom, why in app.view.unc] == [("pi2", "halt")]
        assert app.view.end is not None and not app.view.end.success
        assert "Sigma_unc holds pi2 (halt)" in app.view.end.reason
        assert app.status.phase is Phase.FAILED
        assert "Σ_unc holds pi2" in app.status.message
    log = app.session.log
    assert [a["decision"] for a in _events(log, "help_answer")] == [None]
    [unc] = _events(log, "unc")
    assert (unc["atom"], unc["reason"], unc["added"]) == ("pi2", "halt", True)


async def test_halting_with_alternatives_left_goes_on_to_another_subtask(tmp_path: Path) -> None:
    can_1 = "Deliver Coke can 1 to location B"
    script = {
        can_1: LOST,
        "Deliver the tin can to location B": [
            ["go to the shelf"],
            ["pick up the tin can"],
            ["go to location B"],
            ["put down"],
        ],
        APPLE_TASK: APPLE,
    }
    app = operator_app(session(tmp_path, script, "a_can_then_the_apple"))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        keys = _hints(app)
        assert "pi1 goes to Σ_unc, the planner proposes another sub-task" in keys
        await pilot.press("h")
        await until(pilot, _done(app))
        assert app.view.end is not None and app.view.end.success
    assigned = [e["next"] for e in _events(app.session.log, "subtask")]
    assert assigned == ["pi1", "pi2", "pi4"]


async def test_stepping_lets_exactly_one_decision_through(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED and app.view.events > 0)
        await pilot.pause(0.3)
        assert app.view.decisions is None and app.view.plan == ()
        await pilot.press("space")
        await until(pilot, lambda: len(app.view.plan) == 1)
        await pilot.pause(0.3)
        assert len(app.view.plan) == 1 and app.status.phase is Phase.PAUSED
        await pilot.press("s")
        await until(pilot, lambda: len(app.view.plan) == 2)
        await pilot.pause(0.3)
        assert [s.text for s in app.view.plan] == ["go to the table", "pick up the apple"]
    assert len(_events(app.session.log, "action")) == 2


async def test_auto_run_goes_on_after_an_answer_until_the_next_help_request(
    tmp_path: Path,
) -> None:
    torn_twice = [*TORN, APPLE[1], ["go to location A", "go to location B"], APPLE[3]]
    app = operator_app(session(tmp_path, {APPLE_TASK: torn_twice}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        assert app.view.plan == ()
        await pilot.press("2")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen) and len(app.view.plan) == 2)
        assert app.gate.auto and app.status.phase is Phase.HELP
        await pilot.press("1")
        await until(pilot, _done(app))
        assert app.view.end is not None and app.view.end.success
        assert app.status.phase is Phase.DONE
        assert [s.helped for s in app.view.plan[:3]] == ["operator", None, "operator"]


async def test_quitting_a_running_mission_asks_first(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("space")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        await pilot.press("2")
        await until(pilot, lambda: app.status.phase is Phase.PAUSED and bool(app.view.plan))
        await pilot.press("q")
        assert isinstance(app.screen, QuitScreen)
        await pilot.press("n")
        assert not isinstance(app.screen, QuitScreen) and app.is_running
        await pilot.press("q", "y")
        await until(pilot, lambda: not app.is_running)
    kinds = [e["type"] for e in read_session_log(app.session.log).events]
    assert "mission_end" not in kinds and kinds.count("action") == 1


async def test_quitting_after_the_mission_needs_no_confirmation(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, _done(app))
        await pilot.press("q")
        await until(pilot, lambda: not app.is_running)


async def test_an_event_the_run_posts_after_the_screens_closed_is_dropped(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, _done(app))
    assert not app.screen_stack
    late = HelpRequested(t=9, k=0, reason=HelpReason.AMBIGUOUS, members=(0, 1))
    app.on_run_event_posted(RunEventPosted(late))
    assert app.status.phase is Phase.HELP


async def test_a_run_that_cannot_start_says_why_and_quits_without_asking(tmp_path: Path) -> None:
    made = session(tmp_path, {APPLE_TASK: APPLE})
    made.log.write_text("taken\n")
    app = operator_app(made)
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.FAILED)
        assert "a session log already exists there" in app.status.message
        await pilot.press("q")
        await until(pilot, lambda: not app.is_running)


async def test_arrows_and_enter_pick_the_highlighted_decision(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        await pilot.press("down", "enter")
        await until(pilot, lambda: len(app.view.plan) >= 1)
        assert app.view.plan[0].text == "go to the table"


async def test_an_empty_set_offers_every_decision(tmp_path: Path) -> None:
    # No decision favoured: all score alike, under the threshold, and C is empty.
    app = operator_app(session(tmp_path, {APPLE_TASK: [[], *APPLE[1:]]}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        screen = app.screen
        assert isinstance(screen, HelpScreen)
        assert screen.request.members == () and len(screen.choices) == 17
        await pilot.press("2")
        await until(pilot, lambda: len(app.view.plan) >= 1)
        assert app.view.plan[0].text == "go to the table"
    [requested] = _events(app.session.log, "help_requested")
    assert requested["reason"] == "empty"


async def test_quitting_while_the_robot_waits_for_help_stops_the_run(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        await pilot.press("q")
        assert isinstance(app.screen, QuitScreen)
        await pilot.press("y")
        await until(pilot, lambda: not app.is_running)
    kinds = [e["type"] for e in read_session_log(app.session.log).events]
    assert kinds[-1] == "help_requested" and "help_answer" not in kinds
    assert app.error is None


def _killed_after(folder: Path, actions: int) -> tuple[Path, Path, MissionSession]:
    """The kitchen's apple_to_A run to its end, the same log killed after ``actions``
    actions, and the session that resumes the killed one with the oracle answering."""
    kitchen = load(SCENARIOS / "kitchen.yaml")
    full = folder / "full.jsonl"
    record(full, kitchen, "apple_to_A", DeterministicTestBackend())
    last = [i for i, r in enumerate(lines(full)) if r["type"] == "action"][actions - 1]
    killed = folder / "killed.jsonl"
    killed.write_bytes(b"".join(full.read_bytes().splitlines(keepends=True)[: last + 1]))
    recording = resumable(killed)
    oracle = automatic_helper("oracle", kitchen, recording.config.mission, "heracles")
    session = MissionSession(
        recording.config, DeterministicTestBackend(), killed, helper=oracle, resume=recording
    )
    return full, killed, session


async def test_a_resumed_run_replays_its_log_then_waits_before_the_next_decision(
    tmp_path: Path,
) -> None:
    full, killed, resumed = _killed_after(tmp_path, 3)
    app = operator_app(resumed)
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED and len(app.view.plan) == 3)
        await pilot.pause(0.3)
        assert len(app.view.plan) == 3, "the recorded steps went by; the next one waits"
        for _ in range(100):  # every set is full: auto-running stops at each help request
            if app.view.end is not None:
                break
            await pilot.press("a")
            await pilot.pause(0.1)
    assert untimed(lines(killed)) == untimed(lines(full))


def test_a_resumed_run_says_so_and_counts_the_recorded_events_going_by(tmp_path: Path) -> None:
    """It showed "Paused before step 1" and "Nothing done yet" while the log caught up."""
    _, _, session = _killed_after(tmp_path, 2)
    recording, oracle = session.resume, session.helper
    assert recording is not None and oracle is not None
    gate, posted = DecisionGate(), list[object]()

    def post(message: object) -> None:
        posted.append(message)
        if (
            isinstance(message, StageChanged)
            and message.stage == RESUMING
            and message.done == message.total
        ):
            gate.close()  # caught up: stop before the first new decision

    grounding = ground(recording.config.scenario, recording.config.mission)
    drive(session, oracle, [posting(post)], gate=gate, grounding=grounding)
    counts = [
        (m.done, m.total) for m in posted if isinstance(m, StageChanged) and m.stage == RESUMING
    ]
    replayed = len(recording.records)
    assert counts == [(k, replayed) for k in range(1, replayed + 1)]
    first = next(i for i, m in enumerate(posted) if isinstance(m, RunEventPosted))
    assert isinstance(posted[first + 1], StageChanged), "each recorded event is counted as it goes"


async def test_a_help_request_after_the_subtask_is_done_says_to_idle(tmp_path: Path) -> None:
    torn_after = [*APPLE, ["remain idle", "go to location B"]]
    app = operator_app(session(tmp_path, {APPLE_TASK: torn_after}, padded=True))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        assert app.view.completed == {"pi1"} and len(app.view.plan) == 4
        why = str(app.screen.query_one("#help-why", Static).render())
        assert "pi1 is accomplished already; for this sub-task's last 3 steps, remain idle" in why


async def test_picks_beyond_nine_are_typed_and_enter_ends_a_number(tmp_path: Path) -> None:
    # Nothing favoured: C is empty and all 17 decisions are offered, numbered best first.
    app = operator_app(session(tmp_path, {APPLE_TASK: [[], []]}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        screen = app.screen
        assert isinstance(screen, HelpScreen) and len(screen.choices) == 17
        twelfth = screen.request.options[screen.choices[11]]
        await pilot.press("1")  # 1 could still become 10-17: the screen waits
        assert app.screen is screen and screen.typed == "1"
        assert "Typed 1: Enter picks 1" in _hints(app)
        await pilot.press("2")
        if any(r.index == screen.choices[11] and r.caution for r in screen.offer):
            assert screen.confirming and "anyway?" in _hints(app)
            await pilot.press("y")
        await until(pilot, lambda: len(app.view.plan) == 1)
        assert app.view.plan[0].text == twelfth
        await until(pilot, lambda: isinstance(app.screen, HelpScreen) and app.screen is not screen)
        again = app.screen
        assert isinstance(again, HelpScreen)
        first = again.request.options[again.choices[0]]
        await pilot.press("1", "enter")
        await until(pilot, lambda: len(app.view.plan) >= 2)
        assert app.view.plan[1].text == first


async def test_members_that_break_sigma_unsafe_or_cannot_be_done_are_marked(
    tmp_path: Path,
) -> None:
    # pi1 (a can to B) comes first and pi4 (the apple to A) must wait: the robot carries
    # the apple to A anyway, then doubts between putting it down and taking a can.
    wrong_way = [["go to the table"], ["pick up the apple"], ["go to location A"]]
    torn = [["put down", "pick up Coke can 1"]]
    script = {"Deliver Coke can 1 to location B": wrong_way + torn}
    app = operator_app(session(tmp_path, script, "a_can_then_the_apple"))
    async with app.run_test(size=(160, 50)) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        options = app.screen.query_one("#help-options", OptionList)
        labels = [_plain(options.get_option_at_index(i).prompt, 200) for i in range(2)]
        put, pick = sorted(labels, key=lambda label: "put down" not in label)
        assert "put down (the apple)" in put
        assert "⚠ completes pi4, which Σ_unsafe forbids now" in put
        assert "⚠ The apple is already in the gripper; put it down first." in pick


async def test_a_pick_marked_with_a_warning_is_confirmed_first(tmp_path: Path) -> None:
    # As above: both decisions in C are marked, putting the apple down at A breaks Σ_unsafe.
    wrong_way = [["go to the table"], ["pick up the apple"], ["go to location A"]]
    torn = [["put down", "pick up Coke can 1"]]
    script = {"Deliver Coke can 1 to location B": wrong_way + torn}
    app = operator_app(session(tmp_path, script, "a_can_then_the_apple"))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        screen = app.screen
        assert isinstance(screen, HelpScreen)
        first = screen.request.options[screen.choices[0]]
        await pilot.press("1")
        assert app.screen is screen and screen.confirming
        assert "⚠" in _hints(app) and f"Pick {first!r} anyway?   y: pick it" in _hints(app)
        await pilot.press("h")  # nothing else is answered meanwhile
        await pilot.press("escape")
        assert app.screen is screen and not screen.confirming
        assert "1-9 or ↑↓ Enter: pick" in _hints(app)
        await pilot.press("1", "y")
        await until(pilot, lambda: len(app.view.plan) >= 4)
        assert app.view.plan[3].text == first and app.view.plan[3].helped == "operator"


async def test_the_session_log_path_is_on_screen_from_the_start(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=(160, 50)) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        panel = app.query_one(MissionPanel)
        [line] = [r for r in _plain(panel.render(), panel.size.width).splitlines() if "log" in r]
        path = str(app.session.log)
        # A long path keeps its end (the file's name) in sight; l copies all of it.
        assert line.startswith("log   ") and len(line.rstrip()) <= panel.size.width
        shown = line[len("log   ") :].rstrip()
        assert shown == path or (shown.startswith("…") and path.endswith(shown[1:]))
        assert shown.endswith("/run.jsonl")
        await pilot.press("l")
        assert app.clipboard == str(app.session.log)


def _plain(renderable: object, width: int) -> str:
    console = Console(width=width, color_system=None)
    with console.capture() as captured:
        console.print(renderable)
    return captured.get()


async def test_the_console_finishes_at_the_goal_as_its_calibration_does(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, _done(app))
        assert app.view.end is not None and app.view.end.success
        assert [s.text for s in app.view.plan] == [step[0] for step in APPLE]
        assert app.view.subtask is None, "the finished sub-task's Sigma_unsafe is gone"
    header = read_session_log(app.session.log).header
    assert header["padded"] is False
    assert app.session.config.calibration is not None
    calibration = CalibrationFile.read(app.session.config.calibration)
    assert calibration.provenance.padded is False


async def test_a_whole_mission_planner_asks_for_the_mission_step_not_a_sub_task(
    tmp_path: Path,
) -> None:
    mission = "Eventually complete the task 'deliver the apple to location A'"
    made = session(tmp_path, {mission: TORN + APPLE[1:]}, planner="knowno")
    app = operator_app(made)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        dialog = app.screen.query_one("#help-dialog")
        assert str(dialog.border_title) == "Help needed: mission step 1"
        assert "this planner does not replan" in _hints(app)
        subtask = app.query_one(SubtaskPanel)
        shown = " ".join(_plain(subtask.render(), subtask.size.width).split())
        assert "π_next none: this planner plans the whole mission at once" in shown
        assert "none yet" not in shown


async def test_keys_and_side_panes_open_while_the_robot_waits_for_help(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]}))
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        asking = app.screen
        assert "? keys" in _hints(app) and "v next pane" in _hints(app)
        await pilot.press("question_mark")
        assert isinstance(app.screen, KeysScreen)
        listed = [row.meaning for row in app.screen.help_keys]
        assert "confirm a halt that ends the mission, or a pick marked ⚠" in listed
        await pilot.press("2")  # the list owns the keys: nothing is picked underneath
        await pilot.press("escape")
        assert app.screen is asking and app.view.plan == ()
        assert app.side == "mission"
        await pilot.press("v")
        assert app.side == "dfa" and app.query_one("#dfa").display
        await pilot.press("v")  # the symbolic world draws no map: the event log
        await pilot.pause(0.2)
        assert app.side == "log" and app.event_log.display
        box = app.screen.query_one("#help-dialog").region
        assert box == app.query_one("#decisions").region, "the box still covers the set"
        await pilot.press("2")
        await until(pilot, lambda: len(app.view.plan) >= 1)
        assert app.view.plan[0].text == "go to the table"


async def test_the_bell_rings_and_the_title_says_so_when_the_robot_waits(
    tmp_path: Path,
) -> None:
    for bell in (True, False):
        folder = tmp_path / str(bell)
        folder.mkdir()
        app = operator_app(session(folder, {APPLE_TASK: TORN + APPLE[1:]}), bell=bell)
        rung: list[None] = []
        app.bell = lambda rung=rung: rung.append(None)  # type: ignore[method-assign]
        async with app.run_test(size=SIZE) as pilot:
            await until(pilot, lambda app=app: app.status.phase is Phase.PAUSED)
            assert app.terminal_title == "HERACLEs: kitchen apple_to_A" and not rung
            await pilot.press("a")
            await until(pilot, lambda app=app: isinstance(app.screen, HelpScreen))
            assert app.terminal_title == "HERACLEs: the robot asks for help (pi1)"
            assert len(rung) == (1 if bell else 0)
            await pilot.press("2")
            await until(pilot, _done(app))
            assert app.terminal_title == "HERACLEs: kitchen apple_to_A"
        assert app.terminal_title is None, "the terminal did not get its own title back"


class _BrokenError(Exception):
    """An error inside the console itself."""


@pytest.mark.parametrize("ending", [("q", "y"), ("ctrl+q", "ctrl+q"), ("ctrl+c", "y"), ()])
async def test_the_terminal_gets_its_title_back_however_the_console_ends(
    tmp_path: Path, ending: tuple[str, ...]
) -> None:
    # Set while the robot waits for help; q, Ctrl-Q, Ctrl-C, or an error (no keys) end it.
    app = operator_app(session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]}))

    def broken() -> None:
        raise _BrokenError

    with pytest.raises(_BrokenError) if not ending else contextlib.nullcontext():
        async with app.run_test(size=SIZE) as pilot:
            await pilot.press("a")
            await until(pilot, lambda: isinstance(app.screen, HelpScreen))
            assert app.terminal_title == "HERACLEs: the robot asks for help (pi1)"
            if ending:
                await pilot.press(*ending)
            else:
                app.call_later(broken)
            await until(pilot, lambda: not app.is_running)
    assert app.terminal_title is None


async def test_ctrl_q_and_ctrl_c_ask_first_as_q_does_and_twice_quit(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        for key in ("ctrl+q", "ctrl+c"):
            await pilot.press(key)
            assert isinstance(app.screen, QuitScreen), f"{key} quits without asking"
            await pilot.press("n")
            assert isinstance(app.screen, HelpScreen) and app.is_running
        await pilot.press("ctrl+c", "ctrl+c")
        await until(pilot, lambda: not app.is_running)
    kinds = [e["type"] for e in read_session_log(app.session.log).events]
    assert kinds[-1] == "help_requested"


async def test_the_wheel_scrolls_the_pane_under_it_while_the_robot_waits(
    tmp_path: Path,
) -> None:
    torn_late = [*APPLE[:3], ["put down", "go to location B"]]
    app = operator_app(session(tmp_path, {APPLE_TASK: torn_late}))
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        await pilot.press("v", "v")  # the DFA, then (no map) the event log
        await pilot.pause(0.3)
        log = app.event_log
        assert log.display and log.max_scroll_y > 0
        at = log.scroll_y
        x, y = log.region.x + 2, log.region.y + 1
        for _ in range(3):
            app.screen.post_message(
                events.MouseScrollUp(None, x, y, 0, -1, 0, False, False, False, x, y)
            )
        await pilot.pause(0.3)
        assert log.scroll_y < at and isinstance(app.screen, HelpScreen)


def _shown(panel: MissionPanel) -> str:
    """The panel's text on one line, wrapped lines joined."""
    return " ".join(_plain(panel.render(), panel.size.width).split())


async def test_the_threshold_says_what_it_waits_for_before_the_run_is_calibrated(
    tmp_path: Path,
) -> None:
    """It read "calibrating ..." even while a shipped calibration was being read."""
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.info is not None and app.info.calibrated)
        assert app.info is not None
        app.info = replace(app.info, calibrated=False, calibrating="")
        panel = app.query_one(MissionPanel)
        assert "not calibrated yet ..." in _shown(panel)
        app.post_message(StageChanged("Reading the shipped calibration kitchen-heracles.json"))
        await pilot.pause(0.1)
        assert "reading the shipped calibration kitchen-heracles.json ..." in _shown(panel)
        app.post_message(StageChanged("Calibrating", 3, 20))
        await pilot.pause(0.1)
        assert "threshold 1-q̄ calibrating ..." in _shown(panel)
