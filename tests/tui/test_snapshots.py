"""The main screens at fixed sizes, against SVG snapshots a person has looked at.

Update with ``pytest tests/tui/test_snapshots.py --snapshot-update``, then look at the SVGs
in ``__snapshots__`` before committing them.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from textual.pilot import Pilot

from heracles_tui.app import OperatorApp, operator_app
from heracles_tui.replay_app import replay_app
from heracles_tui.screens.help import HelpScreen
from heracles_tui.widgets.status import Phase
from tests.tui.console import APPLE, APPLE_TASK, TORN, session, until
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
    return operator_app(session(folder, script, **where), clock=_frozen)


@pytest.mark.parametrize("size", [(80, 24), (160, 48)])
def test_help_requested(snap_compare: Compare, tmp_path: Path, size: tuple[int, int]) -> None:
    app = _app(tmp_path, {APPLE_TASK: TORN + APPLE[1:]})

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


def test_done(snap_compare: Compare, tmp_path: Path) -> None:
    app = _app(tmp_path, {APPLE_TASK: APPLE})

    async def finish(pilot: Pilot[None]) -> None:
        await pilot.press("a")
        await _settled(pilot, lambda: app.status.phase is Phase.DONE)

    assert snap_compare(app, terminal_size=(100, 30), run_before=finish)


@pytest.mark.parametrize("size", [(80, 24), (120, 36)])
def test_replay(snap_compare: Compare, size: tuple[int, int]) -> None:
    app = replay_app(FIXTURE)

    async def to_the_operators_pick(pilot: Pilot[None]) -> None:
        await pilot.press("n", "n", "n", "n")
        await _settled(pilot, lambda: app.position == PICKED)

    assert snap_compare(app, terminal_size=size, run_before=to_the_operators_pick)
