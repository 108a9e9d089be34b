"""``heracles run`` with sub-tasks in the operator's own words: a ``--pred`` free text
grounded end to end into a log that replays.

The scorer is the fake one (no language model): it is sure that a text means the apple to
location A, and scores every decision of the run alike, so that every step asks and the
expert answers with the ground truth.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from core.scenario.model import Deliver, Goal
from core.session_log import read_session_log
from heracles_tui.cli import app
from tests.llm.deterministic import DeterministicTestBackend
from tests.tui.console import without_missions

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
