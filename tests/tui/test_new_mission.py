"""A mission written in the console (``n``): formula, texts, grounding, start, and its log.

The run's LLM is scripted; the grounding's scorer is a fixed one, sure of one goal, put in
place of the model's grounder (no language model is loaded).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from textual.geometry import Region
from textual.pilot import Pilot
from textual.widgets import Button, Input, OptionList, Static

from core.conformal import calibrate
from core.errors import UserError
from core.goal_grounding.confirm import Grounder
from core.goal_grounding.grounder import load_grounding_template
from core.ltl.parser import parse
from core.replay.recording import recording_of
from core.replay.scorer import RecordedScorer
from core.replay.verify import verify
from core.scenario.model import Scenario
from core.session_log import read_session_log
from core.truth.executor import SymbolicExecutor
from heracles_tui.app import operator_app
from heracles_tui.cli.run import next_session
from heracles_tui.screens import new_mission
from heracles_tui.screens.new_mission import AtomRow, NewMissionScreen
from heracles_tui.widgets.status import Phase
from tests.llm.deterministic import DeterministicTestBackend
from tests.tui.console import APPLE, session, until

pytestmark = pytest.mark.anyio

SIZE = (100, 30)
FREE = "Bring the apple over to location A"
OWN = "Deliver Coke can 2 to location A"
"""A sub-task text of the kitchen's own: it takes the scenario's goal, ungrounded."""
COKE = [["go to the table"], ["pick up Coke can 2"], ["go to location A"], ["put down"]]
SURE = calibrate([0.02] * 19, 0.05)
"""Only a goal of confidence 0.98 or more is in the grounding set."""


@pytest.fixture
def fixed_grounder(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """The screen grounds with a scorer sure that a text means the apple to location A."""
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    scorer = DeterministicTestBackend({"Deliver the apple to location A": 60.0})

    def prepared(scenario: Scenario, *_: object, **__: object) -> Grounder:
        return Grounder(scenario, scorer, load_grounding_template(), SURE)

    monkeypatch.setattr(new_mission, "prepare_grounder", prepared)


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
