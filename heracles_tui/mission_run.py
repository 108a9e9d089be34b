"""The run behind the console: prepare, then drive the runner, posting what happens.

:func:`drive` is the body of the app's worker thread. It loads the model and the
calibration (posting progress), opens the world, and iterates the logged run (or a killed
run resumed from its log), posting each event. Before each decision is scored it waits at
the :class:`DecisionGate`, so stepping really pauses the robot. A help request waits for its
answer (the help provider blocks), and auto-running goes on after it. A resumed run's
recorded events go by without waiting.
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from dataclasses import dataclass
from pathlib import Path

from textual.message import Message

from core.calibration_summary import CalibrationSummary, Source, new_run_summary, source_of
from core.events import ActionBlocked, ActionExecuted, PromptBuilt
from core.grounding import Grounding
from core.help import HelpProvider
from core.llm.backend import ScoringBackend
from core.replay.recording import Recording
from core.replay.resume import resume
from core.session import (
    RunConfig,
    build_setup,
    calibration_for,
    calibration_source,
    logged_run,
    prompt_builder,
)
from heracles_tui.gate import DecisionGate, RunCancelledError
from heracles_tui.messages import MapChanged, Prepared, RunEventPosted, StageChanged
from heracles_tui.worlds import WorldOpener, symbolic_world


@dataclass(frozen=True, slots=True)
class MissionSession:
    """What the console runs: the run's configuration, its scorer, log and world."""

    config: RunConfig
    scorer: ScoringBackend
    log: Path
    """The session log to write; it must not exist yet (unless the run is resumed)."""
    open_world: WorldOpener = symbolic_world
    helper: HelpProvider | None = None
    """Who answers help requests; None is the operator at this console."""
    resume: Recording | None = None
    """A killed run's recording to continue (``log`` is its file); None: a new run."""


def _calibration(
    session: MissionSession,
    gate: DecisionGate,
    post: Callable[[Message], object],
    grounding: Grounding,
) -> CalibrationSummary | None:
    """The run's calibration, read or computed (posting its progress), and where it came
    from; None without prediction sets or when resuming (the log has it)."""
    config, scorer = session.config, session.scorer
    if not config.use_conformal or session.resume is not None:
        return None
    builder = prompt_builder(config, scorer, grounding.scenario.decisions)
    found = calibration_source(config, scorer, builder.digest)
    given = config.calibration is not None
    if found is not None:
        shipped = source_of(found, given=given) is Source.SHIPPED
        post(StageChanged(f"Reading the {'shipped ' if shipped else ''}calibration {found.name}"))

    def progress(done: int, count: int) -> None:
        if gate.closed:
            raise RunCancelledError
        post(StageChanged("Calibrating", done, count))

    made = calibration_for(config, scorer, builder, progress)
    return new_run_summary(made, found, given=given, saved=config.calibration_out)


RESUMING = "Resuming: replaying the recorded events"
"""The stage a resumed run shows while its log's events go by, counted."""


def drive(
    session: MissionSession,
    helper: HelpProvider,
    gate: DecisionGate,
    post: Callable[[Message], object],
    grounding: Grounding,
) -> None:
    """Prepare and run the mission (grounded as ``grounding``), posting progress and events;
    returns when it is over or the gate is closed (raises :class:`RunCancelledError` when
    closed while calibrating)."""
    config, scorer = session.config, session.scorer
    post(StageChanged("Opening the world"))
    # The world first: its map is on screen, beside the DFA, while the model loads and
    # calibrates, which can take minutes for a scenario of one's own.
    with session.open_world(config.scenario) as opened:
        if opened.picture is not None:
            post(MapChanged(opened.picture()))
        post(StageChanged(f"Loading {scorer.model}"))
        scorer.load()
        summary = _calibration(session, gate, post, grounding)
        calibration = None if summary is None else summary.file
        if session.resume is None:
            setup = build_setup(
                config, scorer, helper, calibration, opened.executor, grounding=grounding
            )
            conformal = setup.calibration
            events = logged_run(config, setup, session.log, calibration)
            replayed = 0
        else:
            conformal = session.resume.calibration
            if conformal is not None:
                summary = CalibrationSummary(conformal, Source.LOG, session.log)
            events = resume(session.resume, scorer, helper, opened.executor)
            replayed = len(session.resume.records)
        post(
            Prepared(
                scorer.model,
                None if conformal is None else conformal.threshold,
                None if conformal is None else conformal.q_bar,
                None if conformal is None else summary,
            )
        )
        try:
            for index, event in enumerate(events):
                post(RunEventPosted(event))
                if opened.picture is not None and isinstance(event, ActionExecuted | ActionBlocked):
                    post(MapChanged(opened.picture()))
                if index < replayed:  # what the log recorded goes by without stopping
                    post(StageChanged(RESUMING, index + 1, replayed))
                    continue
                if gate.closed or (isinstance(event, PromptBuilt) and not gate.wait()):
                    return
        finally:
            # Stopping early must close the run now, so the session log is closed with it.
            if isinstance(events, Generator):
                events.close()
