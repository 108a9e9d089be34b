"""The summary of each session log in a folder: finished, resumable, unfinished or damaged."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from core.errors import UserError
from core.replay.resume import resumable
from core.session_list import CUT_TAIL, SessionState, list_sessions, summarise
from tests.planner.replayed import cut_short, lines, relog


def _first(log: Path, kind: str) -> int:
    """The line number of the first record of ``kind``."""
    return next(i + 1 for i, r in enumerate(lines(log)) if r["type"] == kind)


def test_a_finished_log_says_what_ran_and_how_far(example_1_log: Path) -> None:
    end = lines(example_1_log)[-1]
    summary = summarise(example_1_log)
    assert summary.state is SessionState.FINISHED and summary.note == ""
    assert (summary.scenario, summary.mission) == ("city", "example_1")
    assert summary.started == lines(example_1_log)[0]["started"]
    assert (summary.steps, summary.help_requests) == (end["steps"], end["help_requests"])
    assert end["help_requests"] > 0


def test_a_log_cut_off_mid_line_is_resumable_as_resume_decides(
    example_1_log: Path, tmp_path: Path
) -> None:
    cut = _first(example_1_log, "action") + 2
    killed = cut_short(example_1_log, tmp_path / "killed.jsonl", cut, partial=20)
    summary = summarise(killed)
    assert summary.state is SessionState.RESUMABLE and summary.note == CUT_TAIL
    recording = resumable(killed)
    assert summary.steps == recording.events[-1].t
    assert 0 < recording.events[-1].t < lines(example_1_log)[-1]["steps"]
    assert summary.help_requests == sum(r.type == "help_requested" for r in recording.events)


def test_a_log_this_heracles_cannot_rebuild_is_unfinished_with_the_reason(
    example_1_log: Path, tmp_path: Path
) -> None:
    records = lines(example_1_log)[:10]
    records[0]["templates"] = "0" * 64
    del records[0]["template_texts"]  # a log from before the header embedded them
    summary = summarise(relog(tmp_path / "other.jsonl", records))
    assert summary.state is SessionState.UNFINISHED
    assert summary.note.startswith("line 1: the log was made with other prompt templates")
    with pytest.raises(UserError, match="other prompt templates"):
        resumable(tmp_path / "other.jsonl")


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        (b"", "the session log is empty"),
        (b'{"type": "header"}\nnot json\n{"type": "x"}\n', "line 2: not a JSON object"),
        (b"\x00\x01", "line 1: not a JSON object"),
    ],
)
def test_a_damaged_log_is_summarised_with_a_short_reason(
    tmp_path: Path, content: bytes, reason: str
) -> None:
    damaged = tmp_path / "damaged.jsonl"
    damaged.write_bytes(content)
    summary = summarise(damaged)
    assert summary.state is SessionState.DAMAGED
    assert summary.note.startswith(reason)
    assert str(damaged) not in summary.note, "the row shows the path already"
    assert summary.scenario is None and summary.steps is None


def test_an_edited_log_is_damaged_where_its_chain_breaks(
    example_1_log: Path, tmp_path: Path
) -> None:
    edited = tmp_path / "edited.jsonl"
    text = example_1_log.read_text().replace('"help": "oracle"', '"help": "operator"', 1)
    edited.write_text(text)
    summary = summarise(edited)
    assert summary.state is SessionState.DAMAGED
    assert summary.note.startswith("line 1: the log's hash chain breaks here")


def test_a_folder_lists_every_log_newest_first(example_1_log: Path, tmp_path: Path) -> None:
    """Newest by the recorded start, its UTC offset heeded (09:00 UTC before 10:30 UTC); a
    log that does not say when it started by its file's time."""
    records = lines(example_1_log)
    older = [{**records[0], "started": "2020-01-01T11:00:00+0200"}, *records[1:]]
    newer = [{**records[0], "started": "2020-01-01T10:30:00+0000"}, *records[1:8]]
    relog(tmp_path / "older.jsonl", older)
    relog(tmp_path / "newer.jsonl", newer)
    (tmp_path / "broken.jsonl").write_text("{")
    (tmp_path / "older.calibration.json").write_text("{}")
    listed = list_sessions(tmp_path)
    assert [s.path.name for s in listed] == ["broken.jsonl", "newer.jsonl", "older.jsonl"]
    assert [s.state for s in listed] == [
        SessionState.DAMAGED,
        SessionState.RESUMABLE,
        SessionState.FINISHED,
    ]


def test_an_empty_folder_lists_nothing_and_a_missing_one_is_named(tmp_path: Path) -> None:
    assert list_sessions(tmp_path) == []
    with pytest.raises(UserError, match=r"nope: no such folder; give the folder that holds"):
        list_sessions(tmp_path / "nope")


def test_by_default_the_state_folder_is_listed_and_never_created(
    example_1_log: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path))
    folder = tmp_path / "heracles" / "sessions"
    assert list_sessions() == [] and not folder.exists()
    folder.mkdir(parents=True)
    shutil.copy(example_1_log, folder / "run.jsonl")
    assert [s.path for s in list_sessions()] == [folder / "run.jsonl"]


def test_a_killed_log_signed_elsewhere_is_unfinished_here_and_not_resumed(
    example_1_log: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Resuming it would need its key: refused before any model loads, and listed so."""
    from core.signing import fingerprint, installation_key

    cut = _first(example_1_log, "action") + 2
    records = lines(cut_short(example_1_log, tmp_path / "cut.jsonl", cut))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "elsewhere"))
    records[0]["signer"] = installation_key().public
    killed = relog(tmp_path / "killed.jsonl", records)
    assert summarise(killed).state is SessionState.RESUMABLE  # where it was started
    theirs = fingerprint(records[0]["signer"])
    monkeypatch.undo()
    summary = summarise(killed)
    assert summary.state is SessionState.UNFINISHED
    assert summary.note.startswith(f"this log is signed by another installation's key ({theirs};")
    with pytest.raises(UserError, match=r"killed.jsonl: this log is signed by another install"):
        resumable(killed)
