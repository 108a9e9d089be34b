"""The one driver: what its subscribers hear, in order, and how a run it drives ends."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from core.events import Event, HelpRequested, MissionEnded, PromptBuilt
from core.help import NoHelp
from core.operation.driver import drive
from core.operation.gate import DecisionGate, RunCancelledError
from core.operation.stages import (
    Calibrated,
    CalibrationStarted,
    Happening,
    ModelLoading,
    Prepared,
    WorldOpening,
)
from core.replay.resume import resumable
from core.session_log import read_session_log
from tests.tui.console import APPLE, APPLE_TASK, TORN, session


def test_subscribers_hear_the_preparation_then_every_logged_event(tmp_path: Path) -> None:
    run = session(tmp_path, {APPLE_TASK: APPLE})
    first: list[Happening] = []
    second: list[Happening] = []
    summary = drive(run, NoHelp(), [first.append, second.append], clock=iter([3.0, 10.5]).__next__)
    assert first == second, "every subscriber hears everything, in the same order"
    stages = [type(h) for h in first if not isinstance(h, Event)]
    assert stages == [WorldOpening, ModelLoading, CalibrationStarted, Calibrated, Prepared]
    started = next(h for h in first if isinstance(h, CalibrationStarted))
    assert started.source == run.config.calibration and not started.shipped
    events = [h for h in first if isinstance(h, Event)]
    assert [e.to_record() for e in events] == list(read_session_log(run.log).events)
    assert isinstance(events[-1], MissionEnded) and summary.end == events[-1]
    assert summary.steps == 4 and summary.seconds == 7.5 and summary.log == run.log


def test_the_sessions_observers_hear_everything_after_the_front_ends_subscribers(
    tmp_path: Path,
) -> None:
    heard: list[tuple[str, Happening]] = []
    run = replace(
        session(tmp_path, {APPLE_TASK: APPLE}),
        observers=(lambda h: heard.append(("observer", h)),),
    )
    drive(run, NoHelp(), [lambda h: heard.append(("front end", h))])
    assert [who for who, _ in heard] == ["front end", "observer"] * (len(heard) // 2)
    assert [h for _, h in heard[::2]] == [h for _, h in heard[1::2]]
    assert isinstance(heard[-1][1], MissionEnded)


def test_a_closed_gate_stops_before_the_next_decision_and_the_log_can_resume(
    tmp_path: Path,
) -> None:
    run = session(tmp_path, {APPLE_TASK: APPLE})
    gate = DecisionGate()
    gate.step()  # one decision, then the gate closes while the run waits at it

    def close_after_the_first_action(happening: Happening) -> None:
        if isinstance(happening, PromptBuilt) and happening.t == 1:
            gate.close()

    summary = drive(run, NoHelp(), [close_after_the_first_action], gate=gate)
    assert summary.end is None and summary.steps == 1
    assert not resumable(run.log).finished


def test_a_subscriber_that_cancels_stops_the_run_without_an_error(tmp_path: Path) -> None:
    run = session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]})
    heard: list[Happening] = []

    def quit_at_the_help_request(happening: Happening) -> None:
        heard.append(happening)
        if isinstance(happening, HelpRequested):
            raise RunCancelledError

    summary = drive(run, NoHelp(), [quit_at_the_help_request])
    assert summary.end is None and summary.steps == 0 and summary.seconds is not None
    assert isinstance(heard[-1], HelpRequested)
    assert read_session_log(run.log).events[-1]["type"] == "help_requested"


def test_a_run_cancelled_while_preparing_writes_no_log_and_is_not_timed(tmp_path: Path) -> None:
    run = session(tmp_path, {APPLE_TASK: APPLE})

    def quit_while_loading(happening: Happening) -> None:
        if isinstance(happening, ModelLoading):
            raise RunCancelledError

    summary = drive(run, NoHelp(), [quit_while_loading])
    assert summary.end is None and summary.seconds is None and not run.log.exists()


def test_a_new_run_hears_which_sub_tasks_its_calibration_does_not_cover(tmp_path: Path) -> None:
    def prepared(mission: str) -> Prepared:
        heard: list[Happening] = []

        def stop_once_prepared(happening: Happening) -> None:
            heard.append(happening)
            if isinstance(happening, Prepared):
                raise RunCancelledError

        folder = tmp_path / mission
        folder.mkdir()
        drive(session(folder, {}, mission), NoHelp(), [stop_once_prepared])
        return next(h for h in heard if isinstance(h, Prepared))

    opening = prepared("open_fridge_before_pen").uncovered
    assert "90% guarantee does not cover this sub-task: pi1 (an opening" in opening
    assert "'paper' missions hold only a single delivery" in opening
    assert prepared("apple_to_A").uncovered == ""
