"""Continue a killed run from its session log, to the same result as an uninterrupted run.

The run is rebuilt from the header; the recorded prefix is re-run on the recorded scores and
help answers (the world re-executes every decision, so it ends in the recorded state) and
checked event by event; then the run goes on live, with the real scorer and help provider,
appending to the same log.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from core.errors import Setting, UserError
from core.events import Event
from core.help import HelpProvider, ReplayHelp
from core.llm.backend import DEFAULT_MODE, ScoringBackend
from core.replay.recording import Recording, recording_of
from core.replay.scorer import DivergenceError, RecordedScorer
from core.replay.verify import replay_setup, rerun
from core.session_log import SessionLogWriter, check_resumable_here, read_session_log
from core.world.executor import Executor


def resumable(path: Path) -> Recording:
    """The recording of a log that can be resumed; a finished one is refused, and so is one
    signed by another installation's key (before any model loads)."""
    log = read_session_log(path)
    recording = recording_of(log)
    check_resumable_here(log)
    if recording.finished:
        raise UserError(
            f"{path}: this session already ended (its last line is the mission's end); there "
            "is nothing to resume. Start a new run, or check it by replaying it with the "
            "model.",
            [Setting.VERIFY],
        )
    return recording


def resume(
    recording: Recording, scorer: ScoringBackend, helper: HelpProvider, executor: Executor
) -> Iterator[Event]:
    """Replay the recorded prefix, then run on live, appending each new event to the log.

    Yields every event of the run, the replayed ones (the first ``len(recording.records)``)
    included, so a front end can show the whole mission. ``scorer`` must be the recorded
    model (it scores what comes after the log) and is loaded by the caller. A prefix that
    re-runs differently is a :class:`UserError`: the log cannot be continued faithfully.
    """
    if scorer.model != recording.model or DEFAULT_MODE.name != recording.mode:
        raise UserError(
            f"{recording.path}: the run was made with {recording.model} ({recording.mode}); "
            f"resuming it with {scorer.model} ({DEFAULT_MODE.name}) would mix two models in "
            "one run. Choose the recorded model.",
            [Setting.MODEL],
        )
    replayed = RecordedScorer(recording, live=scorer)
    setup = replay_setup(
        recording, replayed, ReplayHelp(recording.help_answers(), then=helper), executor
    )
    count = len(recording.records)
    writer, _ = SessionLogWriter.resume(recording.path)
    events = rerun(recording, setup)
    try:
        with writer:
            for index, event in events:
                if index >= count:
                    writer.append(event.to_record())
                yield event
    except DivergenceError as error:
        raise UserError(
            f"Cannot resume: re-running the recorded part went another way. {error}"
        ) from None
    finally:
        events.close()
