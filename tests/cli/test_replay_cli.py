"""heracles replay in-process on recorded logs: the summary, the exit status, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from core.errors import UserError
from heracles_tui.cli import app
from tests.planner.replayed import lines, relog

runner = CliRunner()


def _replay(*args: str) -> tuple[int, str, BaseException | None]:
    result = runner.invoke(app, ["replay", *args])
    return result.exit_code, result.output, result.exception


def test_a_recorded_replay_prints_a_summary_and_exits_0(example_1_log: Path) -> None:
    code, output, _ = _replay(str(example_1_log), "--recorded")
    assert code == 0
    assert f"Replay matches: {len(lines(example_1_log)) - 1} events checked" in output
    assert f"{example_1_log}: signed by this installation (key " in output
    assert "warning" not in output


def _rechained(records: list[dict[str, object]], path: Path) -> Path:
    """A log as anyone can write it who edits one and recomputes its hash chain: without a
    signature that verifies (the lines keep the old ones)."""
    from core.session_log import CHAIN, SIGNATURE, SessionLogWriter

    signatures = [json.loads(line)[SIGNATURE] for line in path.read_text().splitlines()]
    out = path.with_name("rechained.jsonl")
    with SessionLogWriter(out, out.open("w", encoding="utf-8")) as writer:
        for record in records:
            writer.append(record)
    text = [
        line[:-1] + f', "{SIGNATURE}": "{signature}"}}' if f'"{CHAIN}"' in line else line
        for line, signature in zip(out.read_text().splitlines(), signatures, strict=True)
    ]
    out.write_text("\n".join(text) + "\n")
    return out


def test_a_log_rewritten_with_its_chain_recomputed_is_refused_naming_it(
    example_1_log: Path, tmp_path: Path
) -> None:
    """The issue's edit: who answered changed, the chain recomputed; the header's checks and
    the chain pass, the signatures do not."""
    records = lines(example_1_log)
    answer = next(i for i, r in enumerate(records) if r["type"] == "help_answer")
    records[answer]["seconds"] = 99.0
    copy = tmp_path / "copy.jsonl"
    copy.write_bytes(example_1_log.read_bytes())
    rechained = _rechained(records, copy)
    code, _, error = _replay(str(rechained), "--recorded")
    assert code != 0 and isinstance(error, UserError)
    assert f"{rechained}, line {answer + 1}: the line's signature does not verify" in str(error)


def test_a_log_signed_by_another_key_or_unsigned_replays_with_a_warning(
    example_1_log: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from core.signing import fingerprint, installation_key

    records = lines(example_1_log)
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "elsewhere"))
    records[0]["signer"] = installation_key().public
    theirs = relog(tmp_path / "theirs.jsonl", records)
    monkeypatch.undo()
    code, output, _ = _replay(str(theirs), "--recorded")
    assert code == 0 and "Replay matches" in output
    other = fingerprint(records[0]["signer"])
    assert f"heracles: warning: {theirs}: signed by another key, {other}, not this" in output
    records[0]["schema_version"] = 2
    del records[0]["signer"]
    unsigned = relog(tmp_path / "unsigned.jsonl", records)
    code, output, _ = _replay(str(unsigned), "--recorded")
    assert code == 0 and "Replay matches" in output
    assert f"heracles: warning: {unsigned}: unsigned (written before heracles signed" in output


def test_a_divergence_exits_1_naming_the_line(example_1_log: Path, tmp_path: Path) -> None:
    records = lines(example_1_log)
    at = next(i for i, r in enumerate(records) if r["type"] == "action")
    records[at]["perception"] = "Something else."
    edited = tmp_path / "edited.jsonl"
    relog(edited, records)
    code, output, _ = _replay(str(edited), "--recorded")
    assert code == 1
    assert f"Diverged after {at - 1} matching events" in output
    assert f"line {at + 1}: the re-run's 'action' event differs in 'perception'" in output


def test_a_cut_last_line_is_reported_and_the_rest_checked(
    example_1_log: Path, tmp_path: Path
) -> None:
    cut = tmp_path / "cut.jsonl"
    cut.write_bytes(example_1_log.read_bytes()[:-9])
    code, output, _ = _replay(str(cut), "--recorded")
    assert code == 0 and "the last line was cut" in output
    assert "stops before the mission's end" in output


def test_verify_and_recorded_exclude_each_other(example_1_log: Path) -> None:
    _, _, error = _replay(str(example_1_log), "--verify", "--recorded")
    assert isinstance(error, UserError) and "Pass one of --verify and --recorded" in str(error)


def test_a_corrupt_middle_line_is_an_error_naming_it(example_1_log: Path, tmp_path: Path) -> None:
    text = example_1_log.read_text().splitlines()
    text[4] = text[4][: len(text[4]) // 2]
    broken = tmp_path / "broken.jsonl"
    broken.write_text("\n".join(text) + "\n")
    _, _, error = _replay(str(broken), "--recorded")
    assert isinstance(error, UserError) and "broken.jsonl, line 5: not a JSON object" in str(error)


def test_verify_refuses_a_log_of_another_model_without_model(example_1_log: Path) -> None:
    _, _, error = _replay(str(example_1_log), "--verify")
    assert isinstance(error, UserError)
    assert "scored by deterministic-test-scorer" in str(error) and "--model" in str(error)


def test_a_header_edited_by_hand_is_refused_at_line_1(example_1_log: Path, tmp_path: Path) -> None:
    text = example_1_log.read_text().splitlines()
    text[0] = text[0].replace('"help": "oracle"', '"help": "operator"')
    edited = tmp_path / "edited.jsonl"
    edited.write_text("\n".join(text) + "\n")
    _, _, error = _replay(str(edited), "--recorded")
    assert isinstance(error, UserError)
    assert "edited.jsonl, line 1: the log's hash chain breaks here" in str(error)


def test_an_older_log_without_the_chain_replays_only_when_allowed_and_with_a_warning(
    example_1_log: Path, tmp_path: Path
) -> None:
    records = lines(example_1_log)
    records[0]["schema_version"] = 1
    del records[0]["signer"]
    old = tmp_path / "old.jsonl"
    old.write_text("".join(json.dumps(r) + "\n" for r in records))
    _, _, error = _replay(str(old), "--recorded")
    assert isinstance(error, UserError)
    assert "pass --allow-unsigned to replay it anyway" in error.message
    code, output, _ = _replay(str(old), "--recorded", "--allow-unsigned")
    assert code == 0 and "Replay matches" in output
    assert "warning: " in output and "changes made to it after the run cannot be detected" in output


def test_an_expert_session_replays_on_its_recorded_scores(expert_log: Path) -> None:
    code, output, _ = _replay(str(expert_log), "--recorded")
    assert code == 0, output
    assert f"Replay matches: {len(lines(expert_log)) - 1} events checked" in output


def test_the_shipped_fixture_log_replays_on_its_recorded_scores() -> None:
    """It is a version 2 log, chained but from before signatures: said to be unsigned."""
    from tests.tui.recorded import FIXTURE

    code, output, _ = _replay(str(FIXTURE), "--recorded")
    assert code == 0, output
    assert "Replay matches: 89 events checked on the recorded scores." in output
    (warning,) = [line for line in output.splitlines() if "warning" in line]
    assert warning.startswith(f"heracles: warning: {FIXTURE}: unsigned (written before")
