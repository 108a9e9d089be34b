"""The calibration screen (``c``): during a run and over a help request, what it says."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from rich.console import Console
from textual.pilot import Pilot
from textual.widgets import Static

from heracles_tui.app import OperatorApp, operator_app
from heracles_tui.screens.calibration import CalibrationScreen
from heracles_tui.screens.help import HelpScreen
from heracles_tui.widgets.status import Phase
from tests.tui.console import APPLE, APPLE_TASK, TORN, session, until

pytestmark = pytest.mark.anyio

SIZE = (80, 24)


async def _open(pilot: Pilot[None], app: OperatorApp) -> None:
    """Press c and wait for the screen to be laid out."""
    await pilot.press("c")
    await until(pilot, lambda: isinstance(app.screen, CalibrationScreen))
    await pilot.pause(0.1)


def _shown(app: OperatorApp) -> str:
    """The calibration screen's text as drawn at its width, each run of spaces as one."""
    assert isinstance(app.screen, CalibrationScreen)
    parts = []
    for widget in app.screen.query(Static):
        console = Console(width=widget.content_size.width, color_system=None)
        with console.capture() as captured:
            console.print(widget.content)
        parts.append(captured.get())
    return " ".join("\n".join(parts).split())


async def test_c_shows_the_calibration_of_the_run_and_closes_again(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        await _open(pilot, app)
        shown = _shown(app)
        given = app.session.config.calibration
        assert "M 9 calibration missions" in shown
        assert "alpha 0.1: a mission succeeds with probability at least 0.9" in shown
        assert "q̄ 0.7000, the 9th smallest of 9 non-conformity scores" in shown
        assert "threshold 1 - q̄ = 0.3000" in shown
        assert "9 missions of kitchen drawn from 'paper', seed 0" in shown
        unwrapped = "".join(shown.split())  # a long path breaks anywhere
        assert "".join(f"given for this run: {given}".split()) in unwrapped
        assert "signature signed by this installation (key " in shown
        # The nine missions all scored 0.3, the threshold itself: one bar, marked.
        assert "0.300-0.301 ██████████████████████████████ 9 ◀ 1-q̄ 0.3000" in shown
        assert "9 of 9 at or above the threshold, 0 below" in shown
        await pilot.press("c")
        assert not isinstance(app.screen, CalibrationScreen)
        await pilot.press("c")
        await pilot.press("escape")
        assert not isinstance(app.screen, CalibrationScreen)
        assert app.status.phase is Phase.PAUSED, "looking at the calibration moved the run"


async def test_c_over_a_help_request_shows_it_and_the_request_waits(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: TORN + APPLE[1:]}))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        await _open(pilot, app)
        assert "threshold 1 - q̄ = 0.3000" in _shown(app)
        await pilot.press("2")  # the box underneath takes no pick meanwhile
        await pilot.pause(0.2)
        assert not app.view.plan
        await pilot.press("escape")
        assert isinstance(app.screen, HelpScreen)
        await pilot.press("2")
        await until(pilot, lambda: len(app.view.plan) >= 1)
        assert app.view.plan[0].text == "go to the table"


async def test_c_before_the_run_is_calibrated_says_what_it_waits_for(tmp_path: Path) -> None:
    app = operator_app(session(tmp_path, {APPLE_TASK: APPLE}))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        # As it was before the worker had read the calibration.
        assert app.info is not None
        app.info = replace(app.info, calibrated=False, calibrating="calibrating")
        app.calibration = None
        await _open(pilot, app)
        shown = _shown(app)
        assert shown.startswith("The run is not calibrated yet: calibrating ...")


async def test_c_in_a_run_without_prediction_sets_says_it_has_no_calibration(
    tmp_path: Path,
) -> None:
    made = session(tmp_path, {APPLE_TASK: APPLE})
    app = operator_app(replace(made, config=replace(made.config, use_conformal=False)))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        await _open(pilot, app)
        assert app.calibration is None
        assert "This run forms no prediction sets" in _shown(app)
