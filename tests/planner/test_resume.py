"""Resuming a killed run from its log ends where the uninterrupted run ends."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from core.errors import UserError
from core.events import Event
from core.replay.recording import Recording
from core.replay.resume import resumable, resume
from core.scenario.model import Scenario
from core.session import automatic_helper
from core.truth.executor import SymbolicExecutor
from tests.llm.deterministic import DeterministicTestBackend
from tests.planner.replayed import cut_short, lines, relog, torn_scorer, untimed
from tests.planner.scripted import ScriptedBackend


def _resume(recording: Recording, city: Scenario) -> list[Event]:
    """Resume with the live scorer and the oracle; every event of the run."""
    helper = automatic_helper("oracle", city, recording.config.mission, "heracles")
    assert helper is not None
    return list(resume(recording, DeterministicTestBackend(), helper, SymbolicExecutor(city)))


def _line(log: Path, kind: str) -> int:
    return next(i + 1 for i, r in enumerate(lines(log)) if r["type"] == kind)


@pytest.mark.parametrize(
    ("where", "partial"),
    [
        ("subtask", 0),
        ("subtask", 17),
        ("help_requested", 0),
        ("help_answer", 25),
        ("unc", 0),
        ("action", 40),
        ("mission_end", 0),
        ("mission_end", 30),
    ],
)
def test_a_killed_run_resumes_to_the_uninterrupted_result(
    example_1_log: Path, city: Scenario, tmp_path: Path, where: str, partial: int
) -> None:
    """Killed while writing the first record of each kind (some half-written), resumed, the
    log ends as the uninterrupted run's, with the events already logged replayed, not
    rewritten."""
    kept = _line(example_1_log, where) - 1
    killed = cut_short(example_1_log, tmp_path / "killed.jsonl", kept, partial)
    recording = resumable(killed)
    assert recording.truncated_tail is (partial > 0)
    events = _resume(recording, city)
    assert len(events) == len(lines(example_1_log)) - 1
    assert untimed(lines(killed)) == untimed(lines(example_1_log))


@pytest.mark.parametrize("answers_kept", [1, 4])
def test_a_killed_expert_session_resumes_to_the_uninterrupted_result(
    expert_log: Path, tmp_path: Path, answers_kept: int
) -> None:
    """The replayed prefix accepts the expert's answers from outside the sets, and the
    expert goes on answering live to the same log as the uninterrupted run."""
    answers = [i for i, r in enumerate(lines(expert_log)) if r["type"] == "help_answer"]
    killed = cut_short(expert_log, tmp_path / "killed.jsonl", answers[answers_kept - 1] + 1)
    recording = resumable(killed)
    assert recording.help_policy == "expert"
    config = recording.config
    helper = automatic_helper(recording.help_policy, config.scenario, config.mission, "heracles")
    assert helper is not None and helper.name == "expert"
    executor = SymbolicExecutor(config.scenario)
    events = list(resume(recording, torn_scorer(), helper, executor))
    assert len(events) == len(lines(expert_log)) - 1
    assert untimed(lines(killed)) == untimed(lines(expert_log))


def test_a_finished_log_is_not_resumed(example_1_log: Path) -> None:
    with pytest.raises(UserError, match=r"already ended .* nothing to resume"):
        resumable(example_1_log)


def test_another_model_cannot_continue_the_run(
    example_1_log: Path, city: Scenario, tmp_path: Path
) -> None:
    recording = resumable(cut_short(example_1_log, tmp_path / "killed.jsonl", 10))
    helper = automatic_helper("oracle", city, recording.config.mission, "heracles")
    assert helper is not None
    other = ScriptedBackend({})
    with pytest.raises(UserError, match="made with deterministic-test-scorer"):
        list(resume(recording, other, helper, SymbolicExecutor(city)))


def test_a_prefix_that_re_runs_differently_is_refused(
    example_1_log: Path, city: Scenario, tmp_path: Path
) -> None:
    killed = cut_short(example_1_log, tmp_path / "killed.jsonl", _line(example_1_log, "action") + 1)
    records = lines(killed)
    action = _line(example_1_log, "action")
    records[action - 1]["perception"] = "Edited. " + records[action - 1]["perception"]
    relog(killed, records)
    before = killed.read_bytes()
    with pytest.raises(UserError, match=rf"Cannot resume: .*line {action}: .*'perception'"):
        _resume(resumable(killed), city)
    assert killed.read_bytes() == before, "a refused resume appends nothing"


def test_a_refused_resume_shows_where_the_two_texts_first_differ(
    example_1_log: Path, city: Scenario, tmp_path: Path
) -> None:
    """A prompt edited near its end: the message shows both texts around the first
    differing character, not their first words, which are the same."""
    line = _line(example_1_log, "prompt")
    killed = cut_short(example_1_log, tmp_path / "killed.jsonl", line + 1)
    records = lines(killed)
    prompt = records[line - 1]["prompt"]
    at = len(prompt) - 20
    edited = prompt[:at] + "#" + prompt[at + 1 :]
    records[line - 1]["prompt"] = edited
    relog(killed, records)
    with pytest.raises(UserError) as refused:
        _resume(resumable(killed), city)
    message = str(refused.value)
    assert f"line {line}: the re-run's 'prompt' event differs in 'prompt': they first " in message
    assert f"differ at character {at + 1} (counting from 1)" in message
    assert json.dumps(edited[at - 10 : at + 10])[1:-1] in message
    assert json.dumps(prompt[at - 10 : at + 10])[1:-1] in message


def test_a_killed_log_edited_afterwards_is_not_resumed(example_1_log: Path, tmp_path: Path) -> None:
    """Editing the header by hand breaks the chain at line 1; an edit that re-computes the
    chain still contradicts the recorded help answers. Either way nothing is appended."""
    killed = cut_short(example_1_log, tmp_path / "killed.jsonl", _line(example_1_log, "unc"))
    text = killed.read_text().splitlines()
    text[0] = text[0].replace('"help": "oracle"', '"help": "operator"')
    killed.write_text("\n".join(text) + "\n")
    before = killed.read_bytes()
    with pytest.raises(UserError, match=r"killed.jsonl, line 1: the log's hash chain breaks"):
        resumable(killed)
    assert killed.read_bytes() == before
    rechained = relog(tmp_path / "rechained.jsonl", lines(killed))
    answer = _line(example_1_log, "help_answer")
    with pytest.raises(UserError, match=rf"line {answer}: this help answer came from 'oracle'"):
        resumable(rechained)
