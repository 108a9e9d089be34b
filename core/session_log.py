"""Crash-safe, self-describing, tamper-evident session logs in JSON Lines.

A log is a header line ``{"type": "header", "schema_version": 2, ...}`` followed by one
event object a line, each with a ``"type"`` field (asciicast's layout). Every line is
flushed and fsynced before :meth:`SessionLogWriter.append` returns, so a crash loses at
most the line being written. The reader checks the schema version first, tolerates (and
reports) a truncated last line, and names the line of any other corruption. Logs are never
pickled: they must stay readable without this program's classes.

Since version 2 every line ends in ``"chain": "<hex>"``, the SHA-256 of the previous line's
chain value followed by the line's own bytes without that field (the header's previous value
is empty). Editing, removing, adding or reordering lines breaks the chain at the first line
affected, and the reader names that line. The chain has no secret: it shows that a log was
changed by hand, not who may have rewritten it whole; and removing the last lines leaves a
log like that of a run killed there. Version 1 logs have no chain; they are still read, and
:attr:`SessionLog.chained` tells the front end to warn that they cannot be checked.

Since version 3 every line is also signed: after the chain value comes ``"signature":
"<hex>"``, this installation's Ed25519 signature of that chain value
(:mod:`core.signing`), and the header names the signing key's public half in ``"signer"``.
Since a line's chain value covers every line up to it, each signature vouches for the log
from its start to that line, so a log cut by a crash is signed up to its last whole line.
Rewriting a log and recomputing its chain no longer passes: the signatures would have to be
made anew, which takes the key. The reader verifies every line's signature under the key the
header names and refuses the log at the first that fails; :attr:`SessionLog.signature` says
whether that key is this installation's or another one. Version 2 logs (chained, unsigned)
are still read and reported as unsigned; a resumed one goes on unsigned, and a resumed
version 3 log goes on only with the key that signed it.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import re
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import IO, Any, Self

from core.atomic_file import check_folder
from core.bounded_read import read_bytes
from core.errors import Advice, Setting, UserError
from core.signing import (
    PUBLIC_HEX,
    UNSIGNED,
    InstallationKey,
    Purpose,
    Signature,
    SignatureError,
    fingerprint,
    installation_key,
    installation_public_key,
    signature_of,
    verifies,
)

SCHEMA_VERSION = 3
UNSIGNED_VERSION = 2
"""The older version with the hash chain but no signatures, still read."""
UNCHAINED_VERSION = 1
"""The oldest version, without the hash chain, still read."""
CHAIN = "chain"
"""The field each line's chain value is stored in; no record may use it for anything else."""
SIGNATURE = "signature"
"""The field, after the chain value, each line's signature is stored in (version 3)."""
SIGNER = "signer"
"""The header field that holds the signing key's public half (version 3)."""
UNCHAINED_WARNING = (
    "this log was written before session logs were hash-chained (schema version 1), so "
    "changes made to it after the run cannot be detected."
)

MAX_LOG_BYTES = 256 * 1024 * 1024
"""The largest session log read: 256 MiB, thousands of times what a run of a mission writes
(its header holds the scenario; each decision adds a line of about a kilobyte)."""

Record = dict[str, Any]
_CHAIN_TAIL = re.compile(rb', "chain": "([0-9a-f]{64})"\}\Z')
_SIGNED_TAIL = re.compile(rb', "chain": "([0-9a-f]{64})", "signature": "([0-9a-f]{128})"\}\Z')


TAIL_CHUNK = 1 << 16
"""Bytes read at a time, from the end, to find where a log's last whole line ends."""


def _after_last_newline(raw: IO[bytes]) -> int:
    """The offset just past the last newline of ``raw`` (0 if it has none), read backwards in
    chunks: resuming never reads the log whole a second time."""
    position = raw.seek(0, os.SEEK_END)
    while position > 0:
        start = max(0, position - TAIL_CHUNK)
        raw.seek(start)
        found = raw.read(position - start).rfind(b"\n")
        if found >= 0:
            return start + found + 1
        position = start
    return 0


@dataclass(frozen=True, slots=True)
class SessionLog:
    """A log as read back: the header, the events in order, and whether the tail was cut."""

    path: Path
    header: Record
    events: tuple[Record, ...]
    truncated_tail: bool
    tip: str | None = None
    """The chain value of the last complete line; None: an unchained (version 1) log."""
    signer: str | None = None
    """The public key (hex) every line's signature verified under; None: unsigned."""
    signature: Signature = UNSIGNED
    """Whose key that is: this installation's, another one, or none (an unsigned log)."""

    @property
    def chained(self) -> bool:
        """Whether the log carries the hash chain, so edits to it would have been found."""
        return self.tip is not None


class SessionLogWriter:
    """Appends records to a log file, durably, one line each.

    ``create`` starts a new log with its header; ``resume`` reopens an existing one (after a
    crash) for appending, first cutting a truncated last line so the file stays valid. Each
    line is chained to the one before and, given ``key``, signed; a resumed version 1 log goes
    on without the chain, a version 2 one without signatures.
    """

    def __init__(
        self,
        path: Path,
        stream: IO[str],
        tip: str | None = "",
        key: InstallationKey | None = None,
    ) -> None:
        self.path = path
        self._stream = stream
        self._tip = tip
        self._key = key
        self._failed = False

    @classmethod
    def create(cls, path: Path, header: Mapping[str, Any]) -> Self:
        """Start a new log at ``path`` (refusing to overwrite one) and write its header."""
        key = installation_key()  # first: a key that cannot be had leaves no empty log
        try:
            stream = path.open("x", encoding="utf-8")
        except FileExistsError:
            raise _exists(path) from None
        except OSError as error:
            raise UserError(f"{path}: cannot create the session log ({error.strerror}).") from None
        writer = cls(path, stream, key=key)
        writer.append(
            {"type": "header", "schema_version": SCHEMA_VERSION, SIGNER: key.public, **header}
        )
        return writer

    @classmethod
    def resume(cls, path: Path) -> tuple[Self, SessionLog]:
        """Reopen ``path`` for appending and return what it already holds.

        A signed log goes on only with the key that signed it: lines signed by another key
        would need a second signer in the header, and lines left unsigned would make the
        whole log's signature mean nothing.
        """
        log = read_session_log(path)
        key = signing_key_for(log)
        with path.open("rb+") as raw:
            end = _after_last_newline(raw)
            size = raw.seek(0, os.SEEK_END)
            if log.truncated_tail:
                raw.truncate(end)
            elif end != size:
                raw.write(b"\n")
            raw.flush()
            os.fsync(raw.fileno())
        return cls(path, path.open("a", encoding="utf-8"), log.tip, key), log

    def append(self, record: Mapping[str, Any]) -> None:
        """Write one record as a line and make it durable before returning."""
        if "type" not in record or CHAIN in record or SIGNATURE in record:
            raise ValueError(
                f"every log record needs a 'type', and none may have a {CHAIN!r} or a {SIGNATURE!r}"
            )
        line = json.dumps(record, ensure_ascii=False, allow_nan=False)
        if self._tip is not None:
            self._tip = chain_value(self._tip, line.encode("utf-8"))
            line = f'{line[:-1]}, "{CHAIN}": "{self._tip}"'
            if self._key is not None:
                signed = self._key.sign(Purpose.LOG_LINE, self._tip.encode("ascii"))
                line += f', "{SIGNATURE}": "{signed}"'
            line += "}"
        try:
            self._stream.write(line + "\n")
            self._stream.flush()
            os.fsync(self._stream.fileno())
        except OSError as error:
            self._failed = True
            full = error.errno in (errno.ENOSPC, errno.EDQUOT)
            raise UserError(
                f"{self.path}: cannot write the session log ({error.strerror}). The lines "
                f"written before are kept: {'free some space on that disk' if full else 'fix that'}"
                ", then resuming the run from this log continues it.",
                [Advice(Setting.RESUME, str(self.path))],
            ) from None

    def close(self) -> None:
        """Close the file; records already appended are on disk. After a failed write the
        rest of that line may still sit in the stream's buffer: it is dropped if it cannot be
        written now either (a resume cuts a cut line)."""
        try:
            self._stream.close()
        except OSError:
            if not self._failed:
                raise

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()


def check_resumable_here(log: SessionLog) -> None:
    """Refuse (a UserError) to continue a log signed by another key than this installation's:
    it can be continued only where it was started. Makes no key."""
    if log.signer is None:
        return
    mine = installation_public_key()
    if mine != log.signer:
        raise UserError(
            f"{log.path}: this log is signed by another installation's key "
            f"({fingerprint(log.signer)}; this installation's is "
            f"{'none yet' if mine is None else fingerprint(mine)}), and a log is continued "
            "only with the key that signed it. Resume it where it was started; a replay on "
            "its recorded scores checks it here.",
            [Setting.RECORDED],
        )


def signing_key_for(log: SessionLog) -> InstallationKey | None:
    """The key that goes on signing ``log`` when it is resumed here: this installation's, if
    it signed the log; None for an unsigned log (see :func:`check_resumable_here`)."""
    check_resumable_here(log)
    return None if log.signer is None else installation_key()


def check_new_log(path: Path) -> None:
    """Refuse, before a run starts, a log path that :meth:`SessionLogWriter.create` would,
    and one whose folder does not take a new file."""
    if path.is_dir():
        raise UserError(
            f"{path} is a folder; the session log is a file to write, such as "
            f"{path / 'run.jsonl'}.",
            [Setting.LOG],
        )
    if path.is_symlink() and not path.exists():
        raise UserError(
            f"{path}: a symbolic link to {os.readlink(path)}, which does not exist, is there; "
            "a session log is a new file, so choose another session log file.",
            [Setting.LOG],
        )
    if path.exists() and not path.is_file():
        raise UserError(
            f"{path} is not a regular file (a device, a named pipe or a socket); a session "
            "log is a new file, so choose another session log file.",
            [Setting.LOG],
        )
    if path.exists():
        raise _exists(path)
    check_folder(path, "session log")


def _exists(path: Path) -> UserError:
    return UserError(
        f"{path}: a session log already exists there; choose another session log file, or "
        "resume the session it holds to continue it.",
        [Setting.LOG, Advice(Setting.RESUME, str(path))],
    )


def sessions_folder() -> Path:
    """Where runs write their logs by default: ``$XDG_STATE_HOME/heracles/sessions``, or
    ``~/.local/state/heracles/sessions`` (not created here, so listing it creates nothing)."""
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(base) / "heracles" / "sessions"


def default_log_path(scenario: str, mission: str) -> Path:
    """A new log's path in :func:`sessions_folder` (created if missing)."""
    folder = sessions_folder()
    folder.mkdir(parents=True, exist_ok=True)
    return folder / f"{scenario}-{mission}-{time.strftime('%Y%m%d-%H%M%S')}.jsonl"


def chain_value(previous: str, body: bytes) -> str:
    """The chain value of a line whose bytes without the chain field are ``body``."""
    return hashlib.sha256(previous.encode("ascii") + body).hexdigest()


def read_session_log(path: Path) -> SessionLog:
    """Read and check a log; a cut last line is dropped and reported, not an error."""
    data = read_bytes(
        path, "session log", MAX_LOG_BYTES, "Give the path of a log that heracles run wrote."
    )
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
        except (ValueError, RecursionError):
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
    if version not in (SCHEMA_VERSION, UNSIGNED_VERSION, UNCHAINED_VERSION):
        raise UserError(
            f"{path}, line 1: session log schema version {version!r} is not supported; this "
            f"program reads versions {UNCHAINED_VERSION} to {SCHEMA_VERSION}."
        )
    tip = signer = None
    if version == SCHEMA_VERSION:
        signer = header.pop(SIGNER, None)
        if not isinstance(signer, str) or PUBLIC_HEX.fullmatch(signer) is None:
            raise UserError(
                f"{path}, line 1: the header's {SIGNER!r} is {signer!r:.40}, not the public key "
                "of the key that signed the log; the log was edited or damaged."
            )
    if version in (SCHEMA_VERSION, UNSIGNED_VERSION):
        tip = _checked_chain(path, lines[: len(records)], signer)
        for record in records:
            del record[CHAIN]
            record.pop(SIGNATURE, None)
    return SessionLog(
        path=path,
        header=header,
        events=tuple(records[1:]),
        truncated_tail=truncated,
        tip=tip,
        signer=signer,
        signature=signature_of(signer),
    )


def _checked_chain(path: Path, lines: list[bytes], signer: str | None) -> str:
    """Follow the hash chain through ``lines``, checking each line's signature under
    ``signer`` (None: an unsigned log); the chain value of the last one.

    A line whose value is missing or wrong is a UserError naming it: the first line an edit,
    a removal, an insertion or a reordering affects; so is a line whose signature is missing
    or does not verify.
    """
    tip = ""
    tail = _CHAIN_TAIL if signer is None else _SIGNED_TAIL
    for number, raw in enumerate(lines, start=1):
        found = tail.search(raw)
        if found is None and signer is not None and _CHAIN_TAIL.search(raw) is not None:
            raise _unsigned_line(path, number, signer)
        if found is None or chain_value(tip, raw[: found.start()] + b"}") != found[1].decode():
            raise UserError(
                f"{path}, line {number}: the log's hash chain breaks here; this line was "
                "edited, or a line before it was removed, added or moved, so the log cannot "
                "be trusted from here on."
            )
        tip = found[1].decode()
        if signer is not None and not verifies(
            signer, found[2].decode(), Purpose.LOG_LINE, found[1]
        ):
            raise _unsigned_line(path, number, signer)
    return tip


def _unsigned_line(path: Path, number: int, signer: str) -> SignatureError:
    return SignatureError(
        f"{path}, line {number}: the line's signature does not verify under the key the log "
        f"names ({fingerprint(signer)}): the log was changed after it was signed, its chain "
        "recomputed, so it is refused."
    )
