"""One driver for every front end: prepare a mission, run it (or resume a killed run), sum
it up, and tell the subscribers each thing that happens on the way.

:func:`drive` opens the world first (a front end that draws it shows the map while the model
loads and calibrates, which can take minutes for a scenario of one's own), loads the model,
reads or computes the calibration, then iterates the logged run, or the resumed one, whose
recorded events go by first. Each subscriber hears every :data:`~core.operation.stages.Happening`
in order, in the caller's thread. With a :class:`DecisionGate` the driver waits at it before
each live decision is scored, so stepping really pauses the robot. A subscriber or the help
provider that raises :class:`RunCancelledError` stops the run, as closing the gate does; the
session log is closed with it either way.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Generator, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from core.calibration import CalibrationFile
from core.calibration_cache import calibration_for, calibration_source
from core.calibration_summary import CalibrationSummary, Source, new_run_summary, source_of
from core.events import ActionBlocked, ActionExecuted, Event, PromptBuilt
from core.grounding import Grounding, ground
from core.help import HelpProvider
from core.llm.backend import ScoringBackend
from core.operation.gate import DecisionGate, RunCancelledError
from core.operation.run_view import RunView, advance
from core.operation.stages import (
    Calibrated,
    Calibrating,
    CalibrationStarted,
    Happening,
    ModelLoading,
    Prepared,
    Replayed,
    WorldOpening,
    WorldPictured,
)
from core.operation.summary import RunSummary, summary_of
from core.operation.worlds import OpenWorld, WorldOpener, symbolic_world
from core.replay.recording import Recording
from core.replay.resume import resume
from core.session import (
    RunConfig,
    build_setup,
    calibration_request,
    logged_run,
    prompt_builder,
)
from core.truth.coverage import coverage_warning, uncovered

Subscriber = Callable[[Happening], object]
"""Hears what happens in a run, one happening at a time, in the driver's thread."""


@dataclass(frozen=True, slots=True)
class MissionSession:
    """What a front end runs: the run's configuration, its scorer, log and world."""

    config: RunConfig
    scorer: ScoringBackend
    log: Path
    """The session log to write; it must not exist yet (unless the run is resumed)."""
    open_world: WorldOpener = symbolic_world
    helper: HelpProvider | None = None
    """Who answers help requests; None is the operator at the front end."""
    resume: Recording | None = None
    """A killed run's recording to continue (``log`` is its file); None: a new run."""
    observers: Sequence[Subscriber] = ()
    """Subscribers that follow the run whatever front end drives it (a Foxglove view), told
    every happening after the front end's own."""


@dataclass(frozen=True, slots=True)
class Audience:
    """Who follows a run: its subscribers, and the gate a front end paces decisions with."""

    subscribers: Sequence[Subscriber]
    gate: DecisionGate | None = None
    """Waited at before each live decision is scored; None: decisions go by unpaced."""

    def notify(self, happening: Happening) -> None:
        """Tell every subscriber, in order."""
        for subscriber in self.subscribers:
            subscriber(happening)

    def go_on(self, event: Event) -> bool:
        """Whether the run goes on after ``event``: False once the gate is closed; before a
        decision is scored, waits until the gate lets it through."""
        if self.gate is None:
            return True
        if self.gate.closed:
            return False
        return not isinstance(event, PromptBuilt) or self.gate.wait()


def drive(
    session: MissionSession,
    helper: HelpProvider,
    subscribers: Sequence[Subscriber],
    *,
    gate: DecisionGate | None = None,
    grounding: Grounding | None = None,
    clock: Callable[[], float] = time.perf_counter,
) -> RunSummary:
    """Prepare and run the mission (grounded as ``grounding``, by default here), telling
    ``subscribers`` (then the session's observers) what happens, ``helper`` answering help
    requests, paced by ``gate``; returns how it ended, also when it was stopped (the summary
    then has no end). ``clock`` times the mission from its first event on (a run stopped
    before it is not timed)."""
    audience = Audience([*subscribers, *session.observers], gate)
    config, scorer = session.config, session.scorer
    grounded = grounding or ground(config.scenario, config.mission)
    view = RunView(dfa_state=grounded.mission.dfa.initial)
    start: float | None = None
    try:
        audience.notify(WorldOpening(config.world))
        with session.open_world(config.scenario) as opened:
            if opened.picture is not None:
                audience.notify(WorldPictured(opened.picture()))
            audience.notify(ModelLoading(scorer.model))
            scorer.load()
            events, replayed = _events(session, helper, opened, audience, grounded)
            start = clock()
            try:
                for index, event in enumerate(events):
                    view = advance(view, event)
                    if not _delivered(event, index, replayed, opened, audience):
                        break
            finally:
                # Stopping early must close the run now, so the session log is closed with it.
                if isinstance(events, Generator):
                    events.close()
    except RunCancelledError:
        pass
    return summary_of(view, session.log, None if start is None else clock() - start)


def _events(
    session: MissionSession,
    helper: HelpProvider,
    opened: OpenWorld,
    audience: Audience,
    grounding: Grounding,
) -> tuple[Iterator[Event], int]:
    """The run's events, and how many of the first are a resumed log's recorded ones; the
    calibration is read or computed first, and :class:`Prepared` told."""
    config, scorer = session.config, session.scorer
    if session.resume is None:
        summary = prepared_calibration(session, grounding, audience)
        calibration = None if summary is None else summary.file
        setup = build_setup(
            config, scorer, helper, calibration, opened.executor, grounding=grounding
        )
        conformal = setup.calibration
        events = logged_run(config, setup, session.log, calibration)
        replayed = 0
    else:
        conformal = session.resume.calibration
        summary = (
            None if conformal is None else CalibrationSummary(conformal, Source.LOG, session.log)
        )
        events = resume(session.resume, scorer, helper, opened.executor)
        replayed = len(session.resume.records)
    audience.notify(
        Prepared(
            scorer.model,
            None if conformal is None else conformal.threshold,
            None if conformal is None else conformal.q_bar,
            replayed,
            None if conformal is None else summary,
            "" if summary is None or summary.file is None else _uncovered(config, summary.file),
        )
    )
    return events, replayed


def _uncovered(config: RunConfig, calibration: CalibrationFile) -> str:
    """What :attr:`Prepared.uncovered` says for a new run calibrated on ``calibration``."""
    found = uncovered(config.mission, calibration.distribution)
    return coverage_warning(found, calibration.distribution, config.alpha) if found else ""


def _delivered(
    event: Event, index: int, replayed: int, opened: OpenWorld, audience: Audience
) -> bool:
    """Tell event ``index`` (and the world's new picture after a decision); whether the run
    goes on. The first ``replayed``, what the log recorded, go by without waiting, counted."""
    audience.notify(event)
    if opened.picture is not None and isinstance(event, ActionExecuted | ActionBlocked):
        audience.notify(WorldPictured(opened.picture()))
    if index < replayed:
        audience.notify(Replayed(index + 1, replayed))
        return True
    return audience.go_on(event)


def prepared_calibration(
    session: MissionSession, grounding: Grounding, audience: Audience
) -> CalibrationSummary | None:
    """The run's calibration, read or computed (telling ``audience`` where from and how far
    it got), with where it came from; None without prediction sets or when resuming (the
    log has it). A closed gate stops the calibration with :class:`RunCancelledError`."""
    config, scorer = session.config, session.scorer
    if not config.use_conformal or session.resume is not None:
        return None
    builder = prompt_builder(config, scorer, grounding.scenario.decisions)
    request = calibration_request(config, scorer, builder.digest)
    found = calibration_source(request)
    given = config.calibration is not None
    audience.notify(CalibrationStarted(found, source_of(found, given=given) is Source.SHIPPED))

    def progress(done: int, count: int) -> None:
        if audience.gate is not None and audience.gate.closed:
            raise RunCancelledError
        audience.notify(Calibrating(done, count))

    calibration = calibration_for(request, scorer, builder, progress)
    audience.notify(Calibrated(calibration, found))
    return new_run_summary(calibration, found, given=given, saved=config.calibration_out)
