"""At 80x24 what matters stays visible: every score in C's panel, the status line's timings."""

from __future__ import annotations

import re
from dataclasses import replace

import pytest
from rich.console import Console

from heracles_tui.replay_app import replay_app
from heracles_tui.widgets.decisions import DecisionsPanel
from heracles_tui.widgets.status import (
    Phase,
    RunStatus,
    StatusLine,
    status_lines,
    timings_text,
)
from tests.tui.recorded import FIXTURE

pytestmark = pytest.mark.anyio


def _text(renderable: object, width: int) -> list[str]:
    console = Console(width=width, color_system=None)
    with console.capture() as captured:
        console.print(renderable)
    return captured.get().splitlines()


async def test_every_score_shows_at_80x24_and_long_texts_are_cut_instead() -> None:
    app = replay_app(FIXTURE)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("n", "n", "n")  # the help request for cone 3: C = {B, D}
        panel = app.query_one(DecisionsPanel)
        decisions = panel.decisions
        assert decisions is not None
        width, height = panel.content_size
        assert width < 40
        rows = _text(panel.render(), width)
        # The set's pane has the right column to itself: all 13 decisions and the threshold.
        assert len(rows) == len(decisions.options) + 1 <= height
        for row in rows:
            if "threshold" not in row:
                assert re.match(r"^[▶ ][● ] \d\.\d{3} ", row), f"a score is cut: {row!r}"
        assert "0.300 ────── threshold 1-q̄" in "\n".join(rows)
        long = "go to the far end of the longest street in the whole city"
        panel.decisions = replace(decisions, options=(long, *decisions.options[1:]))
        rows = _text(panel.render(), width)
        cut = next(row for row in rows if "go to the far" in row)
        assert re.match(r"^[▶ ][● ] \d\.\d{3} ", cut) and cut.rstrip().endswith("…")


async def test_the_status_line_wraps_a_long_message_and_keeps_the_timings() -> None:
    app = replay_app(FIXTURE)
    async with app.run_test(size=(80, 24)) as pilot:
        line = app.query_one(StatusLine)
        timings = timings_text(12, 3.25, 65)
        line.status = RunStatus(Phase.BLOCKED, "a very long sentence " * 5, timings=timings)
        await pilot.pause()
        shown = _text(line.render(), 80)
        # Nothing is cut: the message wraps, the timings end its last line.
        assert len(shown) == 2 and all(len(row) <= 80 for row in shown)
        assert shown[-1].endswith("mission step 12  elapsed 01:05")
        assert "…" not in "".join(shown)
        assert " ".join(" ".join(shown).split()).startswith(
            "BLOCKED " + " ".join(("a very long sentence " * 5).split())
        )


@pytest.mark.parametrize(
    ("width", "timings"),
    [
        (80, "mission step 4"),
        (100, "mission step 4  elapsed 01:05"),
        (120, "mission step 4  elapsed 01:05  scored in 3.2 s"),
    ],
)
def test_a_narrow_status_line_drops_the_least_needed_timings_first(
    width: int, timings: str
) -> None:
    status = RunStatus(
        Phase.HELP, "The robot asks for help: pick or halt.", timings=timings_text(4, 3.25, 65)
    )
    [line] = [row.plain for row in status_lines(status, width)]
    assert line.startswith(" WAITING FOR HELP  The robot asks for help: pick or halt. ")
    assert line.endswith(f" {timings}") and len(line) == width
