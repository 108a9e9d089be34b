"""The main screens at fixed sizes, against SVG snapshots a person has looked at.

Update with ``pytest tests/tui/test_snapshots.py --snapshot-update``, then look at the SVGs
in ``__snapshots__`` before committing them.
"""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import pytest
from textual.pilot import Pilot
from textual.widgets import Input, OptionList

from core.calibration import CalibrationFile, shipped_folder
from core.calibration_summary import new_run_summary
from core.scenario.loader import load
from heracles_tui.app import OperatorApp, operator_app
from heracles_tui.first_mission_app import FirstMissionScreen, first_mission_app
from heracles_tui.replay_app import replay_app
from heracles_tui.screens.calibration import CalibrationScreen
from heracles_tui.screens.help import HelpScreen
from heracles_tui.widgets.status import Phase
from tests.llm.deterministic import DeterministicTestBackend
from tests.tui.console import APPLE, APPLE_TASK, session, until, without_missions
from tests.tui.recorded import FIXTURE
from tests.tui.test_replay import PICKED

Compare = Callable[..., bool]


def _frozen() -> float:
    return 100.0


async def _settled(pilot: Pilot[None], condition: Callable[[], bool]) -> None:
    """Wait for ``condition``, then for the screen to finish drawing it."""
    await until(pilot, condition)
    await pilot.wait_for_scheduled_animations()
    await pilot.pause(0.5)


def _app(folder: Path, script: dict[str, list[list[str]]], **where: str) -> OperatorApp:
    """The console, logging to a folder whose path (on screen) is the same on every run."""
    stable = Path(tempfile.gettempdir()) / "heracles-snapshots" / folder.name
    shutil.rmtree(stable, ignore_errors=True)
    stable.mkdir(parents=True)
    return operator_app(session(stable, script, **where), clock=_frozen)


SIZES = [(160, 50), (100, 30), (80, 24)]
"""A large terminal, and two small ones where the DFA, map and event log take turns."""


@pytest.mark.parametrize("size", SIZES)
def test_help_requested(snap_compare: Compare, tmp_path: Path, size: tuple[int, int]) -> None:
    # The default mission: Coke can 1 to B first, the apple to A forbidden until then.
    torn = [["go to the counter", "go to the table"]]
    app = _app(tmp_path, {"Deliver Coke can 1 to location B": torn}, mission="a_can_then_the_apple")

    async def ask(pilot: Pilot[None]) -> None:
        await pilot.press("a")
        await _settled(pilot, lambda: isinstance(app.screen, HelpScreen))

    assert snap_compare(app, terminal_size=size, run_before=ask)


@pytest.mark.parametrize("size", SIZES)
def test_help_with_long_texts(snap_compare: Compare, tmp_path: Path, size: tuple[int, int]) -> None:
    # The city's long predicates in the mission pane; in the box, two picks marked ⚠ whose
    # texts and warnings wrap under their own text, and the status line while it waits.
    cone = "Deliver traffic cone 1 to location A"
    torn = [["pick up traffic cone 1", "pick up traffic cone 2", "go to location C"]]
    app = _app(tmp_path, {cone: torn}, mission="example_1", scenario="city")

    async def ask(pilot: Pilot[None]) -> None:
        await pilot.press("a")
        await _settled(pilot, lambda: isinstance(app.screen, HelpScreen))

    assert snap_compare(app, terminal_size=size, run_before=ask)


def test_blocked(snap_compare: Compare, tmp_path: Path) -> None:
    cone = "Deliver traffic cone 1 to location A"
    app = _app(tmp_path, {cone: [["go to location C"]]}, mission="example_1", scenario="city")

    async def block(pilot: Pilot[None]) -> None:
        await pilot.press("space")
        await _settled(pilot, lambda: app.status.phase is Phase.BLOCKED)

    assert snap_compare(app, terminal_size=(100, 30), run_before=block)


def test_calibration_screen(snap_compare: Compare, tmp_path: Path) -> None:
    # The shipped kitchen calibration's facts and scores at 80x24 (its path relative, so that
    # it is the same in every checkout).
    app = _app(tmp_path, {APPLE_TASK: APPLE})
    shipped = shipped_folder() / "kitchen-heracles.json"
    summary = new_run_summary(CalibrationFile.read(shipped), shipped, given=False, saved=None)

    async def open_it(pilot: Pilot[None]) -> None:
        await _settled(pilot, lambda: app.status.phase is Phase.PAUSED)
        app.calibration = replace(summary, path=Path("scenarios/calibrations", shipped.name))
        await pilot.press("c")
        await _settled(pilot, lambda: isinstance(app.screen, CalibrationScreen))

    assert snap_compare(app, terminal_size=(80, 24), run_before=open_it)


def test_done(snap_compare: Compare, tmp_path: Path) -> None:
    app = _app(tmp_path, {APPLE_TASK: APPLE})

    async def finish(pilot: Pilot[None]) -> None:
        await pilot.press("a")
        await _settled(pilot, lambda: app.status.phase is Phase.DONE)

    assert snap_compare(app, terminal_size=(100, 30), run_before=finish)


@pytest.mark.parametrize("size", SIZES)
def test_replay(
    snap_compare: Compare, size: tuple[int, int], monkeypatch: pytest.MonkeyPatch
) -> None:
    # The log's path is on screen: relative, so that it is the same in every checkout.
    monkeypatch.chdir(FIXTURE.parents[3])
    app = replay_app(FIXTURE.relative_to(FIXTURE.parents[3]))

    async def to_the_operators_pick(pilot: Pilot[None]) -> None:
        await pilot.press("n", "n", "n", "n")
        await _settled(pilot, lambda: app.position == PICKED)

    assert snap_compare(app, terminal_size=size, run_before=to_the_operators_pick)


def test_first_mission(snap_compare: Compare, tmp_path: Path, fixed_grounder: None) -> None:
    # A scenario without missions opens on writing one: its formula checked, its text
    # grounded, the one goal of the set offered.
    app = first_mission_app(load(without_missions(tmp_path)), DeterministicTestBackend(), 0.05)

    async def write(pilot: Pilot[None]) -> None:
        await _settled(pilot, lambda: isinstance(app.screen, FirstMissionScreen))
        await pilot.press(*"F a", "enter")
        await _settled(pilot, lambda: bool(app.screen.query(".atom-text")))
        app.screen.query_one(".atom-text", Input).value = "Bring the apple over to location A"
        await pilot.press("enter")
        await _settled(pilot, lambda: app.screen.query_one(OptionList).has_focus)

    assert snap_compare(app, terminal_size=(80, 24), run_before=write)
