"""What each session log in a folder holds, for ``heracles sessions``: which mission, how
far it got, and whether ``heracles run --resume`` can continue it.

Each log is read with the session-log reader (size-bounded, hash chain checked, a cut last
line dropped as a crash leaves it) and its events rebuilt; a log that reads as a whole but
does not reach the mission's end is resumable when it rebuilds into a run, exactly as
:func:`core.replay.resume.resumable` decides. A log that cannot be read is summarised as
damaged, with the reason, so one bad file never hides the others.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from enum import StrEnum
from pathlib import Path

from core.errors import Setting, UserError
from core.events import HelpRequested, reaches_end
from core.replay.recording import recorded_events, recording_of
from core.session_header import STARTED_FORMAT, read_header
from core.session_log import check_resumable_here, read_session_log, sessions_folder

CUT_TAIL = "its last line was cut off (a crash mid-write); resuming drops it"


class SessionState(StrEnum):
    """How far a logged run got, and what can still be done with it."""

    FINISHED = "finished"
    """The log reaches the mission's end."""
    RESUMABLE = "resumable"
    """Stopped before the end; ``heracles run --resume`` can continue it."""
    UNFINISHED = "unfinished"
    """Stopped before the end, but this heracles cannot rebuild the run to continue it."""
    DAMAGED = "damaged"
    """The log cannot be read (not JSON Lines, an edit broke its chain, a bad record)."""


@dataclass(frozen=True, slots=True)
class SessionSummary:
    """One log's row: its mission, start, progress and state (the fields a damaged log
    cannot tell are None)."""

    path: Path
    state: SessionState
    scenario: str | None = None
    mission: str | None = None
    started: str | None = None
    """When the run started, as its header records it (None in logs older than that field)."""
    steps: int | None = None
    """Decisions executed (the mission's time step at the last logged event)."""
    help_requests: int | None = None
    note: str = ""
    """Why a log is damaged or cannot be resumed, or that its last line was cut off."""


def summarise(path: Path) -> SessionSummary:
    """The summary of the log at ``path``; a log that cannot be read is DAMAGED, not an error."""
    try:
        log = read_session_log(path)
        header = read_header(log, rebuild=False)
        events = recorded_events(log)
    except UserError as error:
        return SessionSummary(path, SessionState.DAMAGED, note=_reason(path, error))
    state = SessionState.FINISHED if reaches_end(events) else SessionState.RESUMABLE
    note = CUT_TAIL if log.truncated_tail else ""
    if state is SessionState.RESUMABLE:
        try:
            recording_of(log)
            check_resumable_here(log)
        except UserError as error:
            state, note = SessionState.UNFINISHED, _reason(path, error)
    return SessionSummary(
        path=path,
        state=state,
        scenario=header.scenario,
        mission=header.mission.id,
        started=header.started or None,
        steps=events[-1].t if events else 0,
        help_requests=sum(isinstance(event, HelpRequested) for event in events),
        note=note,
    )


def list_sessions(folder: Path | None = None) -> list[SessionSummary]:
    """The summaries of the ``*.jsonl`` logs in ``folder``, newest first.

    ``folder`` None is :func:`core.session_log.sessions_folder`, which is empty until a run
    creates it; a folder named by the user must exist. Newest is by the recorded start, or by
    the file's modification time where the log does not say when it started.
    """
    if folder is None:
        folder = sessions_folder()
        if not folder.is_dir():
            return []
    elif not folder.is_dir():
        raise UserError(
            f"{folder}: no such folder; give the folder that holds the session logs (runs "
            f"write them to {sessions_folder()} unless given another session log file).",
            [Setting.LOG],
        )
    summaries = [summarise(path) for path in folder.glob("*.jsonl")]
    return sorted(summaries, key=_start_time, reverse=True)


def _start_time(summary: SessionSummary) -> float:
    """When the run started, in seconds since the epoch, for ordering."""
    if summary.started is not None:
        try:
            return datetime.strptime(summary.started, STARTED_FORMAT).timestamp()
        except ValueError:
            pass
    try:
        return summary.path.stat().st_mtime
    except OSError:
        return 0.0


def _reason(path: Path, error: UserError) -> str:
    """The error's message without the log's path in front: the row shows the path."""
    message = error.message
    for prefix in (f"{path}, ", f"{path}: "):
        message = message.removeprefix(prefix)
    return message
