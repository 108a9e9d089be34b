"""Replaying session logs: the header rebuilds the run, and every re-run event is checked."""

from __future__ import annotations

import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest

from core.errors import UserError
from core.llm.backend import DEFAULT_MODE, ScoringSession
from core.prompt.builder import load_templates
from core.replay.recording import Recording, recording_of
from core.replay.resume import resumable, resume
from core.replay.scorer import DivergenceError, RecordedScorer
from core.replay.verify import TOLERANCE, verify
from core.scenario.loader import load
from core.scenario.model import Scenario
from core.session import automatic_helper
from core.session_log import read_session_log
from core.simulation.physical import PhysicalWorld
from core.simulation.physical_executor import PhysicalExecutor
from core.truth.executor import SymbolicExecutor
from tests.llm.deterministic import NAME, DeterministicTestBackend
from tests.planner.replayed import SCENARIOS, WIDE, cut_short, lines, record, relog, untimed
from tests.planner.scripted import ScriptedBackend


def _recording(log: Path) -> Recording:
    return recording_of(read_session_log(log))


def _rewrite(log: Path, out: Path, line: int, **changes: Any) -> Path:
    """A copy of ``log`` with fields of one record (1-based ``line``) changed."""
    records = lines(log)
    records[line - 1] = {**records[line - 1], **changes}
    return relog(out, records)


def _line_of(log: Path, kind: str, nth: int = 0) -> int:
    """The 1-based line of the ``nth`` record of type ``kind``."""
    found = [i + 1 for i, r in enumerate(lines(log)) if r["type"] == kind]
    return found[nth]


def test_the_header_rebuilds_the_run(example_1_log: Path, city: Scenario) -> None:
    recording = _recording(example_1_log)
    assert recording.config.scenario == city
    assert recording.config.mission == city.mission("example_1")
    assert recording.config.planner == "heracles" and recording.config.world == "symbolic"
    assert recording.calibration == WIDE
    assert recording.model == "deterministic-test-scorer"
    assert recording.mode == DEFAULT_MODE.name and recording.help_policy == "oracle"
    assert recording.finished and len(recording.events) == len(recording.records)


def test_recorded_scores_replay_every_event(example_1_log: Path, city: Scenario) -> None:
    recording = _recording(example_1_log)
    verdict = verify(recording, RecordedScorer(recording), SymbolicExecutor(city))
    assert verdict.matches and verdict.finished
    assert verdict.checked == len(recording.records)
    kinds = {r["type"] for r in recording.records}
    assert {"help_answer", "unc", "action", "dfa", "mission_end"} <= kinds


@pytest.mark.parametrize("planner", ["knowno", "saycan"])
def test_whole_mission_baselines_replay_too(city: Scenario, tmp_path: Path, planner: str) -> None:
    log = tmp_path / f"{planner}.jsonl"
    calibration = WIDE if planner == "knowno" else None
    scorer = DeterministicTestBackend()
    records = record(log, city, "cone_4_to_A", scorer, calibration=calibration, planner=planner)
    assert ("help_answer" in {r["type"] for r in records}) is (planner == "knowno")
    recording = _recording(log)
    assert recording.config.planner == planner
    for scorer in (RecordedScorer(recording), DeterministicTestBackend()):
        verdict = verify(recording, scorer, SymbolicExecutor(city))
        assert verdict.matches and verdict.checked == len(records)


def test_rescoring_with_the_same_model_verifies(example_1_log: Path, city: Scenario) -> None:
    recording = _recording(example_1_log)
    verdict = verify(recording, DeterministicTestBackend(), SymbolicExecutor(city))
    assert verdict.matches and verdict.checked == len(recording.records)


def test_another_model_diverges_at_the_first_score_naming_line_event_and_field(
    example_1_log: Path, city: Scenario
) -> None:
    recording = _recording(example_1_log)
    other = DeterministicTestBackend({"go to location A": 2.0})
    verdict = verify(recording, other, SymbolicExecutor(city))
    line = _line_of(example_1_log, "scores")
    assert verdict.checked == line - 2
    assert verdict.divergence is not None
    assert f"line {line}: the re-run's 'scores' event differs in 'logprobs[" in verdict.divergence


def test_timings_are_ignored_and_numbers_compared_within_the_tolerance(
    example_1_log: Path, city: Scenario, tmp_path: Path
) -> None:
    line = _line_of(example_1_log, "scores")
    record = lines(example_1_log)[line - 1]
    nudged = [record["probabilities"][0] + TOLERANCE / 2, *record["probabilities"][1:]]
    close = _rewrite(
        example_1_log, tmp_path / "close.jsonl", line, seconds=99.0, probabilities=nudged
    )
    assert verify(_recording(close), DeterministicTestBackend(), SymbolicExecutor(city)).matches
    moved = [record["probabilities"][0] + 10 * TOLERANCE, *record["probabilities"][1:]]
    far = _rewrite(example_1_log, tmp_path / "far.jsonl", line, probabilities=moved)
    verdict = verify(_recording(far), DeterministicTestBackend(), SymbolicExecutor(city))
    assert verdict.divergence is not None and "differs in 'probabilities[0]'" in verdict.divergence


def test_an_edited_event_is_the_first_divergence(
    example_1_log: Path, city: Scenario, tmp_path: Path
) -> None:
    line = _line_of(example_1_log, "action", 2)
    edited = _rewrite(example_1_log, tmp_path / "edited.jsonl", line, perception="It rained.")
    recording = _recording(edited)
    verdict = verify(recording, RecordedScorer(recording), SymbolicExecutor(city))
    assert verdict.checked == line - 2
    assert verdict.divergence is not None
    assert f"line {line}: the re-run's 'action' event differs in 'perception'" in verdict.divergence


def test_a_recorded_score_for_another_prompt_is_a_divergence(example_1_log: Path) -> None:
    recording = _recording(example_1_log)
    scorer = RecordedScorer(recording)
    session = scorer.open_session("Another prompt altogether.")
    line = _line_of(example_1_log, "scores")
    with pytest.raises(
        DivergenceError,
        match=rf'line {line}: .*another .*character 1 .*the re-run "Another prompt altogether."',
    ):
        session.score([" go to location A"])


def test_past_the_recorded_scores_there_is_nothing_to_score(example_1_log: Path) -> None:
    recording = _recording(example_1_log)
    prompts = [r["prompt"] for r in recording.records if r["type"] == "prompt"]
    options = next(r["options"] for r in recording.records if r["type"] == "scores")
    scorer = RecordedScorer(recording)
    for prompt in prompts:
        scorer.open_session(prompt).score([" " + o for o in options])
    with pytest.raises(DivergenceError, match="after the last one the log recorded"):
        scorer.open_session(prompts[0]).score([" " + o for o in options])


def test_a_truncated_log_verifies_its_complete_lines(
    example_1_log: Path, city: Scenario, tmp_path: Path
) -> None:
    cut = tmp_path / "cut.jsonl"
    data = example_1_log.read_bytes()
    cut.write_bytes(data[: data.index(b"\n", len(data) // 2) + 30])
    recording = _recording(cut)
    assert recording.truncated_tail and not recording.finished
    verdict = verify(recording, RecordedScorer(recording), SymbolicExecutor(city))
    assert verdict.matches and verdict.checked == len(recording.records)
    assert not verdict.finished and verdict.truncated_tail


def test_a_log_that_goes_on_after_the_re_run_ended_is_reported(
    example_1_log: Path, city: Scenario, tmp_path: Path
) -> None:
    records = lines(example_1_log)
    longer = tmp_path / "longer.jsonl"
    extra = {"type": "dfa", "t": 14, "source": "0", "target": "0", "letter": []}
    relog(longer, [*records, extra])
    recording = _recording(longer)
    verdict = verify(recording, RecordedScorer(recording), SymbolicExecutor(city))
    assert verdict.divergence is not None
    assert f"line {len(records) + 1}: the re-run ended" in verdict.divergence


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"scenario_model": None}, "the embedded scenario is not valid"),
        ({"scenario_digest": "0" * 64}, "does not match its recorded digest"),
        ({"templates": "f" * 64}, "templates the header embeds do not match their recorded"),
        ({"templates": "f" * 64, "template_texts": None}, "other prompt templates"),
        ({"world": "moon"}, "'world' is 'moon', not one of physical, symbolic"),
        ({"mission": {"id": "x"}}, "the recorded mission is not valid"),
    ],
)
def test_a_damaged_header_is_a_user_error(
    example_1_log: Path, tmp_path: Path, changes: dict[str, Any], message: str
) -> None:
    damaged = _rewrite(example_1_log, tmp_path / "damaged.jsonl", 1, **changes)
    with pytest.raises(UserError, match=rf"damaged.jsonl, line 1: .*{message}"):
        _recording(damaged)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"scenario": "kitchen"}, "names scenario 'kitchen', but the scenario it embeds is 'city'"),
        (
            {"alpha": 0.9, "nonconformity": [0.2, 1.0]},
            r"q_bar = 1.0, but its 2 scores at alpha = 0.9 give q_bar = 0.2",
        ),
        ({"alpha": 0}, r"alpha = 0.0 is not strictly between 0 and 1"),
        ({"alpha": "0.1"}, r"the header's 'alpha' is '0.1', not a number"),
        ({"q_bar": 0.5}, r"q_bar = 0.5, but its 1 scores at alpha = 0.1 give q_bar = 1.0"),
        ({"nonconformity": [1.5]}, r"the non-conformity score 1.5 is not in \[0, 1\]"),
        ({"seed": "zero"}, r"the header's 'seed' is 'zero', not an integer"),
        (
            {"q_bar": 10**400},
            r"the header's 'q_bar' is 10{39}, not a number",
        ),
    ],
)
def test_a_header_that_contradicts_itself_is_refused(
    example_1_log: Path, tmp_path: Path, changes: dict[str, Any], message: str
) -> None:
    edited = _rewrite(example_1_log, tmp_path / "edited.jsonl", 1, **changes)
    with pytest.raises(UserError, match=rf"edited.jsonl, line 1: .*{message}"):
        _recording(edited)


@pytest.mark.parametrize(
    ("changes", "kind", "message"),
    [
        (
            {"help": "operator"},
            "help_answer",
            "this help answer came from 'oracle', but the header says the help policy was "
            "'operator';",
        ),
        (
            {"help": "none"},
            "help_answer",
            "this help answer came from 'oracle', but the header says the help policy was 'none';",
        ),
        ({"model": "gpt-4"}, "scores", "these scores are from deterministic-test"),
        ({"mode": "letter_mcqa"}, "scores", "these scores are from deterministic-test"),
    ],
)
def test_a_header_that_contradicts_the_events_is_refused_at_the_first_event_it_contradicts(
    example_1_log: Path, tmp_path: Path, changes: dict[str, Any], kind: str, message: str
) -> None:
    edited = _rewrite(example_1_log, tmp_path / "edited.jsonl", 1, **changes)
    line = _line_of(example_1_log, kind)
    with pytest.raises(UserError, match=rf"edited.jsonl, line {line}: {message}"):
        _recording(edited)


def test_a_header_from_before_replay_says_so(example_1_log: Path, tmp_path: Path) -> None:
    records = lines(example_1_log)
    del records[0]["scenario_model"], records[0]["world"]
    old = tmp_path / "old.jsonl"
    relog(old, records)
    with pytest.raises(UserError, match=r"lacks scenario_model, world; .* older heracles"):
        _recording(old)


def test_a_run_finished_at_the_goal_says_so_and_replays(city: Scenario, tmp_path: Path) -> None:
    log = tmp_path / "finished.jsonl"
    records = record(log, city, "example_1", DeterministicTestBackend(), padded=False)
    assert lines(log)[0]["padded"] is False
    recording = _recording(log)
    assert not recording.config.padded
    assert "remain idle" not in {r.get("text") for r in records if r["type"] == "action"}
    verdict = verify(recording, RecordedScorer(recording), SymbolicExecutor(city))
    assert verdict.matches and verdict.checked == len(records)


def test_a_header_without_the_padding_field_is_a_padded_run(
    example_1_log: Path, city: Scenario, tmp_path: Path
) -> None:
    records = lines(example_1_log)
    assert records[0].pop("padded") is True
    old = relog(tmp_path / "old.jsonl", records)
    recording = _recording(old)
    assert recording.config.padded
    verdict = verify(recording, RecordedScorer(recording), SymbolicExecutor(city))
    assert verdict.matches and verdict.finished


def test_a_damaged_event_names_its_line(example_1_log: Path, tmp_path: Path) -> None:
    line = _line_of(example_1_log, "unc")
    damaged = _rewrite(example_1_log, tmp_path / "damaged.jsonl", line, reason="bored")
    with pytest.raises(UserError, match=rf"line {line}: A 'unc' event's 'reason' is 'bored'"):
        _recording(damaged)


def test_a_physical_world_log_replays_in_a_rebuilt_physical_world(tmp_path: Path) -> None:
    """pybullet is deterministic: the same decisions drive the robot to the same states."""
    kitchen = load(SCENARIOS / "kitchen.yaml")
    apple = [["go to the table", "go to the shelf"], ["pick up the apple"], ["go to location A"]]
    script = {"Deliver the apple to location A": [*apple, ["put down"]]}
    log = tmp_path / "physical.jsonl"
    with PhysicalWorld(kitchen) as world:
        records = record(
            log,
            kitchen,
            "apple_to_A",
            ScriptedBackend(script),
            executor=PhysicalExecutor(world),
            world="physical",
        )
    assert records[-1]["success"] and [r["type"] for r in records].count("help_answer") == 7
    recording = _recording(log)
    assert recording.config.world == "physical"
    with PhysicalWorld(kitchen) as world:
        verdict = verify(recording, RecordedScorer(recording), PhysicalExecutor(world))
    assert verdict.matches and verdict.checked == len(records)


def test_an_expert_session_replays_its_answers_from_outside_the_sets(expert_log: Path) -> None:
    """The expert answered from outside every (non-empty) set; the replay accepts those
    answers as recorded and re-runs the mission to its success."""
    recording = _recording(expert_log)
    assert recording.help_policy == "expert"
    records = recording.records
    asked = [r for r in records if r["type"] == "help_requested"]
    answered = [r for r in records if r["type"] == "help_answer"]
    assert len(asked) == len(answered) == recording.config.scenario.horizon
    for request, answer in zip(asked, answered, strict=True):
        assert len(request["members"]) == 2 and answer["decision"] not in request["members"]
    assert records[-1]["type"] == "mission_end" and records[-1]["success"]
    executor = SymbolicExecutor(recording.config.scenario)
    verdict = verify(recording, RecordedScorer(recording), executor)
    assert verdict.matches and verdict.finished and verdict.checked == len(records)


class _Spy(DeterministicTestBackend):
    """Records every prompt it opens and every text it scores at."""

    def __init__(self) -> None:
        super().__init__()
        self.calls: list[tuple[str, str]] = []

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        self.calls.append(("open", prompt))
        spy, inner = self, super().open_session(prompt)

        class Session(ScoringSession):
            def continuation_logprobs(
                self, continuations: Sequence[str], *, suffix: str = ""
            ) -> tuple[tuple[float, ...], ...]:
                spy.calls.append(("score", self.text))
                inner.extend(self.text[len(inner.text) :])
                return inner.continuation_logprobs(continuations, suffix=suffix)

        return Session(NAME, prompt)


def test_going_live_mid_session_first_scores_the_recorded_decisions_again(
    example_1_log: Path, tmp_path: Path
) -> None:
    """A resumed session's cache is built in the pieces the uninterrupted run built it in."""
    records = lines(example_1_log)
    first = next(i for i, r in enumerate(records) if r["type"] == "scores")
    prompt, options = records[first - 1]["prompt"], [" " + o for o in records[first]["options"]]
    spy = _Spy()
    scorer = RecordedScorer(_recording(relog(tmp_path / "cut.jsonl", records[: first + 1])), spy)
    session = scorer.open_session(prompt)
    session.score(options)
    assert spy.calls == []
    session.extend(" go to location A\n")
    live = session.score(options)
    assert spy.calls == [("open", prompt), ("score", prompt), ("score", session.text)]
    assert live.model == NAME


class _OwnTemplates(DeterministicTestBackend):
    """A model trained with prompt templates of its own, as an adapter directory has them."""

    def __init__(self, templates: Path) -> None:
        super().__init__()
        self._templates = templates

    @property
    def templates(self) -> Path | None:
        return self._templates


def _own_templates(folder: Path) -> Path:
    """The shipped templates with one more sentence in the system part, and the optional
    progress part the adapter's templates have."""
    shipped = Path(__file__).parents[2] / "core" / "prompt" / "templates"
    own = shutil.copytree(shipped, folder / "adapter" / "templates")
    (own / "system.txt").write_text((shipped / "system.txt").read_text() + "Think first.\n")
    (own / "progress.txt").write_text("$progress\n")
    return Path(own)


def test_a_run_with_templates_of_its_own_replays_and_resumes_without_their_files(
    city: Scenario, tmp_path: Path
) -> None:
    """Every replay and resume of a run with an adapter's own templates was refused ("the
    log was made with other prompt templates ... replay it with the heracles version that
    wrote it"): only the shipped templates were known. The header embeds them now."""
    own = _own_templates(tmp_path)
    texts = dict(load_templates(own).texts)
    assert "progress" in texts
    log = tmp_path / "own.jsonl"
    records = record(log, city, "example_1", _OwnTemplates(own))
    shutil.rmtree(tmp_path / "adapter")  # the adapter is gone, or was changed since
    recording = _recording(log)
    assert dict(recording.templates.texts) == texts
    for scorer in (RecordedScorer(recording), DeterministicTestBackend()):
        verdict = verify(recording, scorer, SymbolicExecutor(city))
        assert verdict.matches and verdict.checked == len(records), verdict.divergence
    kept = next(i for i, r in enumerate(lines(log)) if r["type"] == "help_requested")
    killed = cut_short(log, tmp_path / "killed.jsonl", kept + 1)
    helper = automatic_helper("oracle", city, recording.config.mission, "heracles")
    assert helper is not None
    resumed = resumable(killed)
    list(resume(resumed, _OwnTemplates(own), helper, SymbolicExecutor(city)))
    assert untimed(lines(killed)) == untimed(lines(log))


def test_embedded_templates_that_do_not_match_their_digest_are_refused(
    example_1_log: Path, tmp_path: Path
) -> None:
    header = lines(example_1_log)[0]
    texts = {**header["template_texts"], "system": "Anything goes.\n"}
    edited = _rewrite(example_1_log, tmp_path / "edited.jsonl", 1, template_texts=texts)
    with pytest.raises(UserError, match=r"edited.jsonl, line 1: the prompt templates the header"):
        _recording(edited)
