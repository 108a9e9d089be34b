"""Crash-safe, self-describing session logs in JSON Lines.

A log is a header line ``{"type": "header", "schema_version": 1, ...}`` followed by one
event object a line, each with a ``"type"`` field (asciicast's layout). Every line is
flushed and fsynced before :meth:`SessionLogWriter.append` returns, so a crash loses at
most the line being written. The reader checks the schema version first, tolerates (and
reports) a truncated last line, and names the line of any other corruption. Logs are never
pickled: they must stay readable without this program's classes.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import IO, Any, Self

from core.errors import UserError

SCHEMA_VERSION = 1

Record = dict[str, Any]


@dataclass(frozen=True, slots=True)
class SessionLog:
    """A log as read back: the header, the events in order, and whether the tail was cut."""

    path: Path
    header: Record
    events: tuple[Record, ...]
    truncated_tail: bool


class SessionLogWriter:
    """Appends records to a log file, durably, one line each.

    ``create`` starts a new log with its header; ``resume`` reopens an existing one (after a
    crash) for appending, first cutting a truncated last line so the file stays valid.
    """

    def __init__(self, path: Path, stream: IO[str]) -> None:
        self.path = path
        self._stream = stream

    @classmethod
    def create(cls, path: Path, header: Mapping[str, Any]) -> Self:
        """Start a new log at ``path`` (refusing to overwrite one) and write its header."""
        try:
            stream = path.open("x", encoding="utf-8")
        except FileExistsError:
            raise UserError(
                f"{path}: a session log already exists there; choose another --log file, "
                f"or pass --resume {path} to continue that session."
            ) from None
        except OSError as error:
            raise UserError(f"{path}: cannot create the session log ({error.strerror}).") from None
        writer = cls(path, stream)
        writer.append({"type": "header", "schema_version": SCHEMA_VERSION, **header})
        return writer

    @classmethod
    def resume(cls, path: Path) -> tuple[Self, SessionLog]:
        """Reopen ``path`` for appending and return what it already holds."""
        log = read_session_log(path)
        with path.open("rb+") as raw:
            content = raw.read()
            if log.truncated_tail:
                raw.truncate(content.rfind(b"\n") + 1)
            elif not content.endswith(b"\n"):
                raw.write(b"\n")
            raw.flush()
            os.fsync(raw.fileno())
        return cls(path, path.open("a", encoding="utf-8")), log

    def append(self, record: Mapping[str, Any]) -> None:
        """Write one record as a line and make it durable before returning."""
        if "type" not in record:
            raise ValueError("every log record needs a 'type'")
        self._stream.write(json.dumps(record, ensure_ascii=False, allow_nan=False) + "\n")
        self._stream.flush()
        os.fsync(self._stream.fileno())

    def close(self) -> None:
        """Close the file; records already appended are on disk."""
        self._stream.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()


def default_log_path(scenario: str, mission: str) -> Path:
    """A new log's path under ``$XDG_STATE_HOME/heracles/sessions`` (created if missing)."""
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    folder = Path(base) / "heracles" / "sessions"
    folder.mkdir(parents=True, exist_ok=True)
    return folder / f"{scenario}-{mission}-{time.strftime('%Y%m%d-%H%M%S')}.jsonl"


def read_session_log(path: Path) -> SessionLog:
    """Read and check a log; a cut last line is dropped and reported, not an error."""
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise UserError(f"{path}: no such session log.") from None
    except OSError as error:
        raise UserError(f"{path}: cannot read the session log ({error.strerror}).") from None
    lines = data.split(b"\n")
    complete_tail = lines[-1] == b""
    if complete_tail:
        lines.pop()
    records: list[Record] = []
    truncated = False
    for number, raw in enumerate(lines, start=1):
        last = number == len(lines)
        try:
            record = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError, RecursionError):
            if last and not complete_tail and number > 1:
                truncated = True
                break
            raise UserError(
                f"{path}, line {number}: not a JSON object; the log is corrupt there "
                f"(only a cut last line, from a crash mid-write, is tolerated)."
            ) from None
        if not isinstance(record, dict) or not isinstance(record.get("type"), str):
            raise UserError(f'{path}, line {number}: a log record must be an object with "type".')
        records.append(record)
    if not records:
        raise UserError(f"{path}: the session log is empty; it has no header line.")
    header = records[0]
    if header["type"] != "header":
        raise UserError(
            f'{path}, line 1: the first line must be the header, not "{header["type"]}".'
        )
    version = header.get("schema_version")
    if version != SCHEMA_VERSION:
        raise UserError(
            f"{path}, line 1: session log schema version {version!r} is not supported; this "
            f"program reads version {SCHEMA_VERSION}."
        )
    return SessionLog(path=path, header=header, events=tuple(records[1:]), truncated_tail=truncated)
