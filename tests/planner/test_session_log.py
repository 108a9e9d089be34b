"""Session logs survive crashes, check their version, name the line of any corruption, and
are signed by this installation."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from core.errors import Advice, Setting, UserError
from core.session_log import (
    CHAIN,
    SCHEMA_VERSION,
    SIGNATURE,
    SIGNER,
    TAIL_CHUNK,
    SessionLogWriter,
    chain_value,
    check_new_log,
    read_session_log,
)
from core.signing import Origin, SignatureError, fingerprint, installation_key


def _write(path: Path, events: list[dict[str, object]]) -> None:
    with SessionLogWriter.create(path, {"scenario": "kitchen", "alpha": 0.1}) as log:
        for event in events:
            log.append(event)


def test_round_trip_keeps_header_and_events_in_order(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    events = [{"type": "subtask", "next": "pi1"}, {"type": "mission_end", "success": True}]
    _write(path, events)
    log = read_session_log(path)
    assert log.header == {
        "type": "header",
        "schema_version": SCHEMA_VERSION,
        "scenario": "kitchen",
        "alpha": 0.1,
    }
    assert list(log.events) == events
    assert not log.truncated_tail
    first = json.loads(path.read_text().splitlines()[0])
    assert first["type"] == "header" and first["schema_version"] == 3
    assert first[SIGNER] == log.signer == installation_key().public
    assert log.chained and log.signature.origin is Origin.THIS_INSTALLATION


@given(
    st.lists(
        st.dictionaries(
            st.text(max_size=5).filter(lambda key: key not in (CHAIN, SIGNATURE)),
            st.integers() | st.text(max_size=8),
            max_size=3,
        ),
        max_size=5,
    )
)
def test_any_json_events_round_trip(
    tmp_path_factory: pytest.TempPathFactory, payloads: list[dict[str, object]]
) -> None:
    path = tmp_path_factory.mktemp("log") / "run.jsonl"
    events = [{**payload, "type": f"e{i}"} for i, payload in enumerate(payloads)]
    _write(path, events)
    assert list(read_session_log(path).events) == events


def test_a_cut_last_line_is_tolerated_and_reported(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a"}, {"type": "b", "text": "long enough to cut"}])
    path.write_bytes(path.read_bytes()[:-12])
    log = read_session_log(path)
    assert log.truncated_tail
    assert [e["type"] for e in log.events] == ["a"]


def test_resume_cuts_the_broken_tail_and_appends_after_it(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a"}, {"type": "b", "text": "cut me"}])
    path.write_bytes(path.read_bytes()[:-5])
    writer, before = SessionLogWriter.resume(path)
    with writer:
        writer.append({"type": "c"})
    assert [e["type"] for e in before.events] == ["a"]
    after = read_session_log(path)
    assert [e["type"] for e in after.events] == ["a", "c"]
    assert not after.truncated_tail


def test_resume_cuts_a_broken_tail_longer_than_the_chunk_it_reads_back(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    long = "x" * (3 * TAIL_CHUNK)
    _write(path, [{"type": "a", "text": long}, {"type": "b", "text": long}])
    path.write_bytes(path.read_bytes()[:-5])
    writer, _ = SessionLogWriter.resume(path)
    with writer:
        writer.append({"type": "c"})
    after = read_session_log(path)
    assert [e["type"] for e in after.events] == ["a", "c"]
    assert after.events[0]["text"] == long


def test_resume_after_a_record_without_its_newline(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a"}])
    path.write_bytes(path.read_bytes().rstrip(b"\n"))
    writer, _ = SessionLogWriter.resume(path)
    with writer:
        writer.append({"type": "b"})
    assert [e["type"] for e in read_session_log(path).events] == ["a", "b"]


def test_corruption_before_the_last_line_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a"}, {"type": "b"}])
    lines = path.read_text().splitlines()
    lines[1] = lines[1][:-3]
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(UserError, match=r"line 2: not a JSON object"):
        read_session_log(path)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("", "empty"),
        ('{"type": "subtask"}\n', "line 1: the first line must be the header"),
        ('{"type": "header", "schema_version": 99}\n', "schema version 99 is not supported"),
        ('{"type": "header", "schema_version": 1}\n[1, 2]\n', "line 2: a log record must be"),
        ('{"type": "header", "schema_version": 2}\n', "line 1: the log's hash chain breaks"),
        ('{"type": "header", "schema_version": 1}\n' + "[" * 100_000 + "\n", "line 2: not a JSON"),
        ('{"type": "header", "schema_version": 1}\n{"n": ' + "9" * 5000 + "}\n", "line 2: not a"),
        ('{"no": "type"}\n', "line 1: a log record must be"),
    ],
)
def test_bad_logs_are_clear_user_errors(tmp_path: Path, content: str, message: str) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_text(content)
    with pytest.raises(UserError, match=message):
        read_session_log(path)


def test_a_new_log_never_overwrites_an_old_one(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a"}])
    before = path.read_bytes()
    with pytest.raises(UserError, match="already exists"):
        SessionLogWriter.create(path, {})
    assert path.read_bytes() == before


def test_a_full_disk_while_logging_is_a_sentence_that_names_the_log(tmp_path: Path) -> None:
    """/dev/full fails every write with ENOSPC, as a disk that has filled up does."""
    path = tmp_path / "run.jsonl"
    with (
        pytest.raises(UserError) as raised,
        Path("/dev/full").open("w", encoding="utf-8") as full,
        SessionLogWriter(path, full) as writer,
    ):
        writer.append({"type": "header"})
    assert raised.value.message == (
        f"{path}: cannot write the session log (No space left on device). The lines written "
        "before are kept: free some space on that disk, then resuming the run from this log "
        "continues it."
    )
    assert raised.value.advice == (Advice(Setting.RESUME, str(path)),)


def test_a_log_path_that_cannot_be_a_new_log_is_named_for_what_it_is(tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"is a folder; the session log is a file to write"):
        check_new_log(tmp_path)
    (tmp_path / "link.jsonl").symlink_to(tmp_path / "gone.jsonl")
    with pytest.raises(UserError, match=r"a symbolic link to .*gone.jsonl, which does not exist"):
        check_new_log(tmp_path / "link.jsonl")
    with pytest.raises(UserError, match=r"/dev/null is not a regular file \(a device"):
        check_new_log(Path("/dev/null"))
    (tmp_path / "old.jsonl").write_text("")
    with pytest.raises(UserError, match="a session log already exists there"):
        check_new_log(tmp_path / "old.jsonl")
    (tmp_path / "file").write_text("")
    with pytest.raises(UserError, match="file is a file, not a folder"):
        check_new_log(tmp_path / "file" / "run.jsonl")
    check_new_log(tmp_path / "new.jsonl")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "link.jsonl", "old.jsonl"]


def test_missing_log_is_a_user_error(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="no such session log"):
        read_session_log(tmp_path / "nope.jsonl")


def test_default_logs_go_to_the_state_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from core.session_log import default_log_path

    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path))
    path = default_log_path("kitchen", "apple_to_A")
    assert path.parent == tmp_path / "heracles" / "sessions" and path.parent.is_dir()
    assert path.name.startswith("kitchen-apple_to_A-") and path.suffix == ".jsonl"


def _lines(path: Path) -> list[str]:
    return path.read_text(encoding="utf-8").splitlines()


def _rewrite(path: Path, lines: list[str]) -> None:
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _edited(line: str, **change: object) -> str:
    """A log line with fields changed, written back the way an editor of the file would."""
    return json.dumps({**json.loads(line), **change}, ensure_ascii=False)


@pytest.mark.parametrize(
    ("tamper", "first_line"),
    [
        (lambda lines: [lines[0], _edited(lines[1], n=7), *lines[2:]], 2),
        (lambda lines: [_edited(lines[0], alpha=0.5), *lines[1:]], 1),
        (lambda lines: [lines[0], lines[1], lines[3], lines[4]], 3),
        (lambda lines: [lines[0], lines[2], lines[1], lines[3], lines[4]], 2),
        (lambda lines: [*lines[:3], lines[2], *lines[3:]], 4),
        (lambda lines: [*lines[:4], lines[3].replace('"d"', '"e"')], 5),
    ],
    ids=["edit", "edit the header", "delete", "swap", "duplicate", "edit the last"],
)
def test_any_edit_deletion_or_reordering_is_reported_at_the_first_line_it_affects(
    tmp_path: Path, tamper: object, first_line: int
) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a", "n": 1}, {"type": "b"}, {"type": "c"}, {"type": "d"}])
    assert callable(tamper)
    _rewrite(path, tamper(_lines(path)))
    with pytest.raises(UserError, match=rf"run.jsonl, line {first_line}: the log's hash chain"):
        read_session_log(path)


def test_a_resumed_log_continues_the_chain(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a"}, {"type": "b", "text": "cut me"}])
    path.write_bytes(path.read_bytes()[:-5])
    writer, before = SessionLogWriter.resume(path)
    with writer:
        writer.append({"type": "c"})
    after = read_session_log(path)
    assert before.chained and after.chained and after.tip != before.tip
    assert [e["type"] for e in after.events] == ["a", "c"]


def test_an_older_unchained_log_is_read_and_said_to_be_unchecked(tmp_path: Path) -> None:
    path = tmp_path / "old.jsonl"
    path.write_text('{"type": "header", "schema_version": 1}\n{"type": "a"}\n')
    log = read_session_log(path)
    assert not log.chained and [e["type"] for e in log.events] == ["a"]
    writer, _ = SessionLogWriter.resume(path)
    with writer:
        writer.append({"type": "b"})
    assert _lines(path)[-1] == '{"type": "b"}'
    assert not read_session_log(path).chained


def test_a_record_may_not_use_the_chain_field(tmp_path: Path) -> None:
    with (
        SessionLogWriter.create(tmp_path / "run.jsonl", {}) as writer,
        pytest.raises(ValueError, match="chain"),
    ):
        writer.append({"type": "a", "chain": "0" * 64})


def _records(path: Path) -> list[dict[str, object]]:
    """The log's records as written, chain values and signatures included."""
    return [json.loads(line) for line in _lines(path)]


def _rechained(records: list[dict[str, object]], *, signatures: bool) -> list[str]:
    """The lines of a log whose records were edited, with the chain recomputed as anyone can
    (``signatures``: the old signatures left in place, which no one can remake)."""
    tip, lines = "", []
    for record in records:
        body = json.dumps(
            {k: v for k, v in record.items() if k not in (CHAIN, SIGNATURE)}, ensure_ascii=False
        )
        tip = chain_value(tip, body.encode())
        tail = f', "{SIGNATURE}": "{record[SIGNATURE]}"' if signatures else ""
        lines.append(f'{body[:-1]}, "{CHAIN}": "{tip}"{tail}}}')
    return lines


def test_a_log_edited_and_rechained_is_refused_at_its_first_signature_that_fails(
    tmp_path: Path,
) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a", "n": 1}, {"type": "help_answered", "who": "oracle"}])
    records = _records(path)
    records[2]["who"] = "operator"
    _rewrite(path, _rechained(records, signatures=True))
    with pytest.raises(SignatureError, match=r"run.jsonl, line 3: the line's signature does not"):
        read_session_log(path)
    _rewrite(path, _rechained(records, signatures=False))
    with pytest.raises(SignatureError, match=r"run.jsonl, line 1: the line's signature does not"):
        read_session_log(path)


def test_a_line_whose_signature_was_removed_or_changed_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "a"}, {"type": "b"}])
    lines = _lines(path)
    signature = json.loads(lines[1])[SIGNATURE]
    for edited in (
        lines[1].replace(f', "{SIGNATURE}": "{signature}"', ""),
        lines[1].replace(signature, signature[::-1]),
    ):
        _rewrite(path, [lines[0], edited, lines[2]])
        with pytest.raises(SignatureError, match=r"line 2: the line's signature does not verify"):
            read_session_log(path)


def test_a_log_downgraded_to_an_unsigned_version_reads_as_unsigned(tmp_path: Path) -> None:
    """Stripping the signatures and calling the log version 2 cannot be refused (version 2
    logs are still read), but the log then says it is unsigned."""
    path = tmp_path / "run.jsonl"
    _write(path, [{"type": "help_answered", "who": "oracle"}])
    records = _records(path)
    records[0]["schema_version"] = 2
    del records[0][SIGNER]
    records[1]["who"] = "operator"
    _rewrite(path, _rechained(records, signatures=False))
    log = read_session_log(path)
    assert log.chained and log.signer is None and log.signature.origin is Origin.UNSIGNED
    assert log.events[0]["who"] == "operator"
    assert "unsigned" in log.signature.describe()


def test_a_log_signed_elsewhere_names_that_key_and_is_not_resumed_here(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "run.jsonl"
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "elsewhere"))
    _write(path, [{"type": "a"}])
    theirs = installation_key().public
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "here"))
    log = read_session_log(path)
    assert log.signature.origin is Origin.OTHER_KEY and log.signer == theirs
    assert fingerprint(theirs) in log.signature.describe()
    before = path.read_bytes()
    refusal = rf"signed by another installation's key \({fingerprint(theirs)};"
    with pytest.raises(UserError, match=refusal):
        SessionLogWriter.resume(path)
    assert path.read_bytes() == before


def test_a_resumed_unsigned_log_goes_on_unsigned_and_a_signed_one_signed(tmp_path: Path) -> None:
    path = tmp_path / "old.jsonl"
    records = [{"type": "header", "schema_version": 2}, {"type": "a"}]
    _rewrite(path, _rechained(records, signatures=False))
    writer, _ = SessionLogWriter.resume(path)
    with writer:
        writer.append({"type": "b"})
    assert SIGNATURE not in _lines(path)[-1]
    assert read_session_log(path).signature.origin is Origin.UNSIGNED
    signed = tmp_path / "run.jsonl"
    _write(signed, [{"type": "a"}])
    writer, _ = SessionLogWriter.resume(signed)
    with writer:
        writer.append({"type": "b"})
    log = read_session_log(signed)
    assert log.signature.origin is Origin.THIS_INSTALLATION and len(log.events) == 2


def test_a_header_whose_signer_is_not_a_key_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    records = [{"type": "header", "schema_version": 3, SIGNER: "me"}]
    _rewrite(path, _rechained(records, signatures=False))
    with pytest.raises(UserError, match=r"line 1: the header's 'signer' is 'me', not the public"):
        read_session_log(path)
