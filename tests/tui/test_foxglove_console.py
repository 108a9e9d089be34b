"""The console feeds a Foxglove view as --headless does: the view's observer rides on the
session, and the console's run is recorded whole (the stand-in world draws it)."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace
from pathlib import Path

import pytest
from mcap.reader import make_reader

from core.foxglove.live import RunObserver
from core.foxglove.request import ViewRequest
from core.foxglove.view import opened_view
from core.session_log import read_session_log
from heracles_tui.app import operator_app
from tests.foxglove.standin import stand_in_world
from tests.tui.console import APPLE, APPLE_TASK, session, until

pytestmark = pytest.mark.anyio


async def test_a_console_run_is_recorded_by_the_sessions_foxglove_observer(
    tmp_path: Path,
) -> None:
    out = tmp_path / "run.mcap"
    run = replace(session(tmp_path, {APPLE_TASK: APPLE}), open_world=stand_in_world)
    with opened_view(ViewRequest(mcap=out), {}) as view:
        app = operator_app(replace(run, observers=(RunObserver(view),)))
        async with app.run_test(size=(100, 30)) as pilot:
            await pilot.press("a")
            await until(pilot, lambda: app.view.end is not None)
    with out.open("rb") as stream:
        counts = Counter(c.topic for _, c, _ in make_reader(stream).iter_messages())
    assert counts["/mission/events"] == len(read_session_log(run.log).events)
    assert counts["/mission/end"] == 1 and counts["/scene"] == 5  # the start and 4 steps
