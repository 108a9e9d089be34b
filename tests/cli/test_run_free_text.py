"""``heracles run`` with sub-tasks in the operator's own words: a ``--pred`` free text
grounded end to end into a log that replays, and a scenario file without missions.

The scorer is the fake one (no language model): it is sure that a text means the apple to
location A, and scores every decision of the run alike, so that every step asks and the
expert answers with the ground truth.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from core.errors import UserError
from core.goal_grounding.candidates import candidates_of
from core.goal_grounding.confirm import WrittenMission, take, written_mission
from core.operation.driver import MissionSession
from core.scenario.loader import load
from core.scenario.model import Deliver, Goal, Scenario
from core.session_log import read_session_log
from heracles_tui.cli import app
from tests.llm.deterministic import DeterministicTestBackend
from tests.tui.console import sure_grounder, without_missions

FREE = "Bring the apple over to location A"
APPLE_TO_A = Goal(deliver=Deliver(object="apple", to="location_A"))


@pytest.fixture
def scorer(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> DeterministicTestBackend:
    """The back end every command here gets; an empty cache for the grounding's scores."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    chosen = DeterministicTestBackend({"Deliver the apple to location A": 60.0})
    monkeypatch.setattr("core.llm.choice.backend_for", lambda *_, **__: chosen)
    return chosen


@pytest.fixture
def bare(tmp_path: Path) -> Path:
    return without_missions(tmp_path)


def test_a_free_text_is_grounded_run_headless_and_its_log_replays(
    scorer: DeterministicTestBackend, bare: Path, tmp_path: Path
) -> None:
    log = tmp_path / "run.jsonl"
    done = CliRunner().invoke(
        app,
        ["run", str(bare), "--formula", "F a", "--pred", f"a={FREE}", "--headless", "--yes",
         "--world", "symbolic", "--help-policy", "expert", "--m", "3", "--log", str(log)],
    )  # fmt: skip
    assert done.exit_code == 0, (done.output, done.exception)
    assert f"a = {FREE!r}: grounding set at 95% is one goal:" in done.output
    assert "a: taking 'Deliver the apple to location A' (--yes, a set of one goal)." in done.output
    assert "Mission accomplished" in done.output

    header = read_session_log(log).header
    [note] = header["groundings"]
    assert (note["predicate"], note["text"], note["confirmed"]) == ("a", FREE, "yes")
    assert note["offered"] == ["Deliver the apple to location A"]
    assert Goal.model_validate(note["goal"]) == APPLE_TO_A
    predicate = header["mission"]["predicates"]["a"]
    assert predicate["text"] == FREE and Goal.model_validate(predicate["goal"]) == APPLE_TO_A

    for check in ("--recorded", "--verify"):
        replayed = CliRunner().invoke(app, ["replay", str(log), check])
        assert replayed.exit_code == 0, (check, replayed.output, replayed.exception)
        assert "Replay matches: " in replayed.output


def test_headless_a_scenario_without_missions_says_how_to_give_one(
    scorer: DeterministicTestBackend, bare: Path
) -> None:
    done = CliRunner().invoke(app, ["run", str(bare), "--headless"])
    error = done.exception
    assert isinstance(error, UserError), done.output
    message = error.message
    assert message.startswith("Scenario 'bare' has no missions of its own, and none was given.")
    example = "--formula 'F a' --pred a='Deliver Coke can 1 to the table'"
    assert example in message and "without --headless to write it in the console" in message
    # The example is a sub-task the scenario can do, not yet done at the start.
    sentences = [c.sentence for c in candidates_of(load(bare), "Deliver Coke can 1 to the table")]
    assert "Deliver Coke can 1 to the table" in sentences
    assert scorer.load_seconds is None  # refused before the model loaded


def test_the_console_runs_the_mission_written_over_a_scenario_without_missions(
    scorer: DeterministicTestBackend,
    bare: Path,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """``heracles run FILE`` opens on writing a mission (the screen has tests of its own),
    then runs it as it runs one of the file's: the grounding in its header, its own log."""
    scenario = load(bare)
    grounding = sure_grounder(scenario).ground(FREE)
    written = written_mission(scenario, "F a", {"a": FREE}, {"a": take("a", grounding, 1)})
    asked: list[str] = []

    def write(given: Scenario, _: object, alpha: float) -> WrittenMission:
        asked.append(f"{given.name} at {alpha}")
        return written

    caught: list[MissionSession] = []

    def operate(session: MissionSession, **_: object) -> None:
        caught.append(session)
        raise SystemExit(0)

    monkeypatch.setattr("heracles_tui.cli.run.write_first_mission", write)
    monkeypatch.setattr("heracles_tui.cli.run.require_terminal", lambda: None)
    monkeypatch.setattr("heracles_tui.cli.run.operate", operate)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    done = CliRunner().invoke(app, ["run", str(bare), "--grounding-alpha", "0.1"])
    assert caught, (done.output, done.exception)
    assert asked == ["bare at 0.1"]
    [session] = caught
    assert session.config.mission == written.mission
    assert session.config.groundings == written.groundings
    assert session.log.name.startswith("bare-console-")

    # A log already where --log points is refused before anything is written.
    (tmp_path / "old.jsonl").write_text("")
    asked.clear()
    refused = CliRunner().invoke(app, ["run", str(bare), "--log", str(tmp_path / "old.jsonl")])
    assert isinstance(refused.exception, UserError) and not asked
