"""A mission written in the console (``n``): formula, texts, grounding, start, and its log.

The run's LLM is scripted; the grounding's scorer is a fixed one, sure of one goal, put in
place of the model's grounder (no language model is loaded).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from pathlib import Path

import pytest
from textual.geometry import Region
from textual.pilot import Pilot
from textual.widgets import Button, Input, OptionList, Static
from textual.worker import Worker

from core.errors import UserError
from core.goal_grounding.confirm import Grounder, prepare_grounder
from core.llm.backend import ScoringSession
from core.ltl.parser import parse
from core.replay.recording import recording_of
from core.replay.scorer import RecordedScorer
from core.replay.verify import verify
from core.scenario.loader import load
from core.scenario.model import Deliver, Goal, Scenario
from core.session_log import read_session_log
from core.truth.executor import SymbolicExecutor
from heracles_tui.app import operator_app
from heracles_tui.cli.run import next_session
from heracles_tui.first_mission_app import (
    FirstMissionApp,
    FirstMissionScreen,
    first_mission_app,
)
from heracles_tui.screens import new_mission
from heracles_tui.screens.new_mission import AtomRow, NewMissionScreen
from heracles_tui.widgets.status import Phase
from tests.llm.deterministic import DeterministicTestBackend
from tests.tui.console import APPLE, APPLE_TASK, session, sure_grounder, until, without_missions

pytestmark = pytest.mark.anyio

SIZE = (100, 30)
FREE = "Bring the apple over to location A"
OWN = "Deliver Coke can 2 to location A"
"""A sub-task text of the kitchen's own: it takes the scenario's goal, ungrounded."""
COKE = [["go to the table"], ["pick up Coke can 2"], ["go to location A"], ["put down"]]
_APPLE_TO_A = Goal(deliver=Deliver(object="apple", to="location_A"))


def _shown(widget: Static) -> str:
    """What ``widget`` shows on the screen, line by line."""
    lines = widget.render_lines(Region(0, 0, *widget.size))
    return "\n".join(line.text.rstrip() for line in lines).strip("\n")


def _text(screen: NewMissionScreen, selector: str) -> str:
    return _shown(screen.query_one(selector, Static))


def _row(screen: NewMissionScreen, atom: str) -> AtomRow:
    return next(r for r in screen.query(AtomRow) if r.atom == atom)


async def test_a_mission_typed_in_the_console_is_grounded_started_and_logged(
    tmp_path: Path, fixed_grounder: None
) -> None:
    first = session(tmp_path, {OWN: COKE, FREE: APPLE})
    app = operator_app(first)
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        await pilot.press("n")
        await until(pilot, lambda: isinstance(app.screen, NewMissionScreen))
        screen = app.screen
        assert isinstance(screen, NewMissionScreen)
        await until(pilot, lambda: "Grounding with" in _text(screen, "#grounder-state"))
        await _write_the_mission(pilot, screen)
        await until(pilot, lambda: app.next_mission is not None)
    written = app.next_mission
    assert written is not None
    assert written.mission.predicates["a"].goal is not None
    [note] = written.groundings
    assert (note.predicate, note.text, note.confirmed) == ("a", FREE, "operator")

    following = next_session(first, written)
    assert following.log != first.log and following.config.groundings == (note,)
    app = operator_app(following)
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        await pilot.press("a")
        await until(pilot, lambda: app.view.end is not None)
        assert app.view.end is not None and app.view.end.success
    log = read_session_log(following.log)
    assert log.header["groundings"] == [note.model_dump(mode="json")]
    recording = recording_of(log)
    assert recording.config.mission == written.mission
    executor = SymbolicExecutor(recording.config.scenario)
    assert verify(recording, RecordedScorer(recording), executor).matches


async def _write_the_mission(pilot: Pilot[None], screen: NewMissionScreen) -> None:
    """A formula with an error, fixed; a text with a word the kitchen lacks, rewritten and
    grounded; a text of the kitchen's own; then start."""
    await pilot.press(*"F a &", "enter")
    with pytest.raises(UserError) as caught:
        parse("F a &")
    shown, message = _text(screen, "#formula-check"), caught.value.message
    assert shown.split() == message.split()  # the sentence, wrapped to the screen
    assert shown.splitlines()[-2:] == message.splitlines()[-2:]  # the caret under "&"
    assert "^" in caught.value.message and not screen.query(AtomRow)

    formula = screen.query_one("#formula", Input)
    formula.value = "F a & (!a U b)"
    await pilot.press("enter")
    await until(pilot, lambda: len(screen.query(AtomRow)) == 2)
    assert "DFA of" in _text(screen, "#formula-check")
    assert screen.query_one("#start", Button).disabled

    # a: a word the kitchen lacks gets its sentence, then the text is written anew.
    row_a = _row(screen, "a")
    assert row_a.query_one(Input).has_focus
    row_a.query_one(Input).value = "Bring the mug to location A"
    await pilot.press("enter")
    await until(pilot, lambda: "'mug', which matches nothing" in _about(row_a))
    row_a.query_one(Input).value = FREE
    await pilot.press("enter")
    goals = row_a.query_one(OptionList)
    await until(pilot, lambda: goals.display and goals.option_count == 1)
    assert "grounding set at 95% is one goal" in _about(row_a)
    assert goals.has_focus
    await pilot.press("enter")  # takes the proposed goal
    assert "✓ goal taken: Deliver the apple to location A" in _about(row_a)

    # b: the scenario's own text takes its goal without grounding.
    row_b = _row(screen, "b")
    assert row_b.query_one(Input).has_focus
    row_b.query_one(Input).value = OWN
    await pilot.press("enter")
    assert "the scenario's own sub-task" in _about(row_b)
    assert screen.query_one("#start", Button).has_focus
    await pilot.press("ctrl+r")


def _about(row: AtomRow) -> str:
    return " ".join(_shown(row.query_one(".atom-about", Static)).split())


async def test_escape_leaves_the_run_as_it_was(tmp_path: Path, fixed_grounder: None) -> None:
    app = operator_app(session(tmp_path, {FREE: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        await pilot.press("n")
        await until(pilot, lambda: isinstance(app.screen, NewMissionScreen))
        await pilot.press("escape")
        assert not isinstance(app.screen, NewMissionScreen) and app.next_mission is None
        await pilot.press("a")
        await until(pilot, lambda: app.view.end is not None)


Progress = Callable[[int, int], None] | None


class _Held(DeterministicTestBackend):
    """The fake scorer, holding the third text it scores until the test lets it go."""

    def __init__(self) -> None:
        super().__init__()
        self.scored = 0
        self.holding = threading.Event()
        self.go = threading.Event()

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        self.scored += 1
        if self.scored == 3:
            self.holding.set()
            assert self.go.wait(10), "the test never let the scorer go"
        return super().open_session(prompt, cached=cached)


async def test_closing_the_screen_while_grounding_calibrates_stops_the_calibration(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The first grounding in a scenario scores 100 pairs: Escape during them stops the
    scoring at the pair under way, writes no calibration file, and the run goes on."""
    cache = tmp_path / "cache"
    monkeypatch.setenv("XDG_CACHE_HOME", str(cache))
    held = _Held()

    def prepared(scenario: Scenario, _: object, alpha: float, progress: Progress) -> Grounder:
        return prepare_grounder(scenario, held, alpha, progress)

    monkeypatch.setattr(new_mission, "prepare_grounder", prepared)
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        await pilot.press("n")
        await until(pilot, held.holding.is_set)
        screen = app.screen
        assert isinstance(screen, NewMissionScreen)
        await until(pilot, lambda: "Calibrating goal grounding" in _text(screen, "#grounder-state"))
        await pilot.press(*"F a", "enter")
        await until(pilot, lambda: len(screen.query(AtomRow)) == 1)
        _row(screen, "a").query_one(Input).value = FREE
        await pilot.press("enter")  # its grounding waits for the calibration
        assert "once the grounding is ready" in _about(_row(screen, "a"))
        workers: list[Worker[None]] = [w for w in app.workers if w.node is screen]
        assert {w.group for w in workers} == {"prepare", "ground"}

        await pilot.press("escape")
        assert not isinstance(app.screen, NewMissionScreen)
        held.go.set()
        await until(pilot, lambda: all(w.is_finished for w in workers))
        scored = held.scored
        await pilot.pause(0.3)
        assert held.scored == scored <= 4, "the calibration went on scoring"
        assert not (cache / "heracles" / "grounding").exists(), "a calibration was written"

        await pilot.press("a")
        await until(pilot, lambda: app.view.end is not None)
        assert app.view.end is not None and app.view.end.success


def _first_mission(folder: Path) -> FirstMissionApp:
    """The console over the kitchen without its missions, opening on writing one."""
    return first_mission_app(load(without_missions(folder)), DeterministicTestBackend(), 0.05)


async def test_a_scenario_without_missions_opens_on_writing_one(
    tmp_path: Path, fixed_grounder: None
) -> None:
    app = _first_mission(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await until(pilot, lambda: isinstance(app.screen, FirstMissionScreen))
        screen = app.screen
        assert isinstance(screen, FirstMissionScreen)
        assert "Scenario 'bare' has no missions of its own" in " ".join(
            _text(screen, "#start-note").split()
        )
        shown = {k: a.binding.description for k, a in screen.active_bindings.items()}
        assert shown["escape"] == "quit" and shown["ctrl+r"] == "start"
        await until(pilot, lambda: "Grounding with" in _text(screen, "#grounder-state"))
        await pilot.press(*"F a", "enter")
        await until(pilot, lambda: len(screen.query(AtomRow)) == 1)
        _row(screen, "a").query_one(Input).value = FREE
        await pilot.press("enter")
        await until(pilot, lambda: screen.query_one(OptionList).has_focus)
        await pilot.press("enter", "ctrl+r")
        await until(pilot, lambda: not app.is_running)
    written = app.return_value
    assert written is not None and written.mission.formula == "F a"
    assert written.mission.predicates["a"].goal == _APPLE_TO_A
    [note] = written.groundings
    assert (note.text, note.confirmed) == (FREE, "operator")


async def test_escape_quits_the_first_mission(tmp_path: Path, fixed_grounder: None) -> None:
    app = _first_mission(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await until(pilot, lambda: isinstance(app.screen, FirstMissionScreen))
        await pilot.press("escape")
        await until(pilot, lambda: not app.is_running)
    assert app.return_value is None


async def test_a_text_entered_before_the_grounding_is_ready_lets_the_next_be_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """While the calibration runs, Enter on a text moves on to the next atom; the goals
    found for the first do not take the focus from where the operator types."""
    ready = threading.Event()

    def prepared(scenario: Scenario, *_: object, **__: object) -> Grounder:
        assert ready.wait(10), "the test never let the grounding be ready"
        return sure_grounder(scenario)

    monkeypatch.setattr(new_mission, "prepare_grounder", prepared)
    app = _first_mission(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await until(pilot, lambda: isinstance(app.screen, FirstMissionScreen))
        screen = app.screen
        await pilot.press(*"F a & F b", "enter")
        await until(pilot, lambda: len(screen.query(AtomRow)) == 2)
        row_a, row_b = _row(screen, "a"), _row(screen, "b")
        row_a.query_one(Input).value = FREE
        await pilot.press("enter")
        assert "once the grounding is ready" in _about(row_a)
        assert row_b.query_one(Input).has_focus
        await pilot.press(*"Open")
        ready.set()
        await until(pilot, lambda: row_a.query_one(OptionList).display)
        assert row_b.query_one(Input).has_focus and row_b.typed == "Open"
        await pilot.press("shift+tab")  # back to a's goals
        assert row_a.query_one(OptionList).has_focus
        await pilot.press("enter")
        assert "✓ goal taken" in _about(row_a)
        assert row_b.query_one(Input).has_focus
