"""``heracles replay``: the operator screen over a recorded session, stepped by keys.

The session is the committed fixture (``recorded.py`` makes it): cone 1 blocked, cone 2
halted, cone 3 picked by the operator, then the hydrant. Tests assert on the app's folded
view, its status and its event log at the positions the keys reach.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from textual.content import Content

from core.events import UncReason
from core.scenario.loader import load
from core.session_log import read_session_log
from heracles_tui.replay_app import replay_app
from heracles_tui.screens.keys import KeysScreen
from heracles_tui.widgets.occupancy import OccupancyPanel
from heracles_tui.widgets.status import Phase
from tests.tui.console import until
from tests.tui.recorded import (
    BLOCKED,
    END,
    FIXTURE,
    HALT_ASKED,
    PICK_ASKED,
    PICKED,
    damaged,
    record,
)

SIZE = (100, 30)


def _stable(record: dict[str, object]) -> dict[str, object]:
    """A log record without what depends on the clock or the machine."""
    volatile = {"seconds", "started", "calibration", "calibration_digest"}
    return {k: v for k, v in record.items() if k not in volatile or record["type"] == "help_answer"}


def test_the_committed_fixture_is_what_the_script_records(tmp_path: Path) -> None:
    """Whatever the log's version: the fixture is kept at version 2 (chained, unsigned), a
    log from before signatures, which must go on replaying; one recorded now is signed by
    the recording installation, which would be another key on every other machine."""
    fresh = tmp_path / "fresh.jsonl"
    record(fresh)
    recorded, committed = read_session_log(fresh), read_session_log(FIXTURE)
    assert recorded.header.pop("schema_version") == 3
    assert committed.header.pop("schema_version") == 2
    assert _stable(recorded.header) == _stable(committed.header)
    assert [_stable(e) for e in recorded.events] == [_stable(e) for e in committed.events], (
        "the fixture is stale: run python -m tests.tui.recorded"
    )


@pytest.mark.anyio
async def test_stepping_forward_and_back_shows_each_position() -> None:
    app = replay_app(FIXTURE)
    async with app.run_test(size=SIZE) as pilot:
        assert app.position == 0 and app.view.subtask is None and app.view.plan == ()
        assert app.status.phase is Phase.REPLAY
        assert app.status.message.startswith(f"Event 0 of {END}")
        await pilot.press("right", "right")
        assert app.position == 2 and app.view.subtask is not None
        assert app.view.subtask.next == "pi1" and app.status.message.startswith("Event 2 of")
        await pilot.press("n")
        assert app.position == BLOCKED
        [step] = app.view.plan
        assert step.text == "go to location C" and step.blocked is not None
        await pilot.press("right")
        assert app.view.unc == (("pi1", UncReason.BLOCKED),)
        await pilot.press("left", "left")
        assert app.position == BLOCKED - 1 and app.view.plan == () and app.view.unc == ()
        await pilot.press("n", "n")
        assert app.position == HALT_ASKED and app.view.help is not None
        assert app.view.subtask is not None and app.view.subtask.next == "pi2"
        await pilot.press("n", "n")
        assert app.position == PICKED
        assert app.view.plan[-1].text == "go to location B"
        assert app.view.plan[-1].helped == "operator"
        assert ("pi2", UncReason.HALT) in app.view.unc
        await pilot.press("p")
        assert app.position == PICK_ASKED and app.view.decisions is not None
        assert app.view.decisions.members == (1, 3) and app.view.help is not None


@pytest.mark.anyio
@pytest.mark.parametrize("close", ["q", "escape", "question_mark"])
async def test_the_keys_list_owns_the_keys_and_q_or_escape_closes_it(close: str) -> None:
    app = replay_app(FIXTURE)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("right")
        await pilot.press("question_mark")
        assert isinstance(app.screen, KeysScreen)
        await pilot.press("right", "left", "end", "home", "n", "p", "v", "space")
        assert app.position == 1 and app.side == "mission", "nothing moves under the list"
        await pilot.press(close)
        assert not isinstance(app.screen, KeysScreen) and app.is_running
        await pilot.press("right")
        assert app.position == 2


@pytest.mark.anyio
async def test_home_and_end_go_to_the_start_and_the_end() -> None:
    app = replay_app(FIXTURE)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("end")
        assert app.position == END
        end = app.view.end
        assert end is not None and end.success and app.view.dfa_state == "3"
        assert app.view.completed == {"pi3", "pi4"} and app.view.unc == (("pi1", "blocked"),)
        assert app.status.message.startswith(f"Event {END} of {END}: mission accomplished")
        await pilot.press("right")
        assert app.position == END
        assert app.check_action("next_mark", ()) is None, "shown dimmed: it would not move"
        assert app.check_action("previous_event", ()) is True
        await pilot.press("home")
        assert app.position == 0 and app.view.plan == () and app.view.end is None
        await pilot.press("left")
        assert app.position == 0 and app.check_action("previous_mark", ()) is None


@pytest.mark.anyio
async def test_the_event_log_follows_the_position_and_names_the_answers() -> None:
    app = replay_app(FIXTURE)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("end")
        texts = [line.plain for line in app.event_log.texts]
        assert '  1 operator answered "go to location B" after 2.5 s' in texts
        assert "  1 operator answered halt after 2.5 s" in texts
        assert not any("DFA stays" in text for text in texts), "self-loops are left out"
        await pilot.press("home", "n")
        texts = [line.plain for line in app.event_log.texts]
        assert texts[-1].startswith("  1 pi1 step 1: go to location C BLOCKED")
        assert len(texts) == BLOCKED
        await pilot.press("p")
        assert app.event_log.texts == []


@pytest.mark.anyio
async def test_the_event_log_rewraps_when_the_terminal_narrows() -> None:
    app = replay_app(FIXTURE)
    async with app.run_test(size=(160, 40)) as pilot:
        await pilot.press("end")
        await pilot.pause()
        log = app.event_log
        wide = len(log.lines)
        await pilot.resize_terminal(80, 40)
        await pilot.pause(0.3)
        assert not log.display, "a narrow screen shows the mission in the log's stead"
        await pilot.press("v", "v")  # the DFA; the symbolic world has no map: the event log
        await pilot.pause(0.3)
        assert log.display and not app.query_one("#dfa").display
        narrow = len(log.lines)
        assert narrow > wide, "long lines wrap onto more rows in a narrower pane"
        assert all(strip.cell_length <= log.scrollable_content_region.width for strip in log.lines)
        await pilot.resize_terminal(160, 40)
        await pilot.pause(0.3)
        assert len(log.lines) == wide


def _cut(tmp_path: Path) -> Path:
    """The fixture with its last line cut off mid-write."""
    cut = tmp_path / "cut.jsonl"
    text = FIXTURE.read_text()
    cut.write_text(text[: text.rstrip("\n").rfind("\n") + 30])
    return cut


@pytest.mark.anyio
async def test_a_cut_last_line_is_reported_in_the_status_line(tmp_path: Path) -> None:
    app = replay_app(_cut(tmp_path))
    async with app.run_test(size=SIZE) as pilot:
        assert app.timeline.size == END - 1
        assert app.status.message.startswith(f"Event 0 of {END - 1} (log cut short): the start")
        await pilot.press("right")
        assert app.status.message.startswith(f"Event 1 of {END - 1} (log cut short): ")
        await pilot.press("end")
        assert "final line was cut off" in app.status.message


@pytest.mark.anyio
async def test_a_log_whose_name_looks_like_markup_is_shown_by_its_name(tmp_path: Path) -> None:
    odd = tmp_path / "[b]odd\x1b[2J.jsonl"
    odd.write_text(FIXTURE.read_text())
    app = replay_app(odd)
    async with app.run_test(size=SIZE):
        title = app.query_one("#log").border_title
        assert Content.from_markup(str(title)).plain == "Events: [b]odd\\x1b[2J.jsonl"


def test_the_cli_reports_a_corrupt_log_with_exit_status_2(tmp_path: Path) -> None:
    corrupt = tmp_path / "corrupt.jsonl"
    lines = FIXTURE.read_text().splitlines()
    corrupt.write_text("\n".join([*lines[:3], "{not json", *lines[4:]]) + "\n")
    done = subprocess.run(
        [sys.executable, "-c", "from heracles_tui.cli import main; main()", "replay", str(corrupt)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert f"{corrupt}, line 4: not a JSON object" in done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.slow
@pytest.mark.anyio
async def test_a_session_in_the_physical_world_gets_its_map_back(tmp_path: Path) -> None:
    physical = damaged(tmp_path, 1, {"world": "physical"})
    app = replay_app(physical)
    async with app.run_test(size=(160, 48)) as pilot:
        panel = app.query_one(OccupancyPanel)
        if panel.picture is None:  # the rebuild's first picture can beat this look
            assert panel.note.startswith("Rebuilding the map")
        steps = len(app.timeline.views[-1].plan)
        await until(pilot, lambda: len(app.pictures) == steps + 1, seconds=120)
        assert panel.picture is app.pictures[0] and panel.note == ""
        assert app.pictures[0].robot[:2] == load("city").robot.position
        await pilot.press("n", "n", "n", "n")
        assert app.view.plan[-1].text == "go to location B"
        assert panel.picture is app.pictures[2]
        x, y, _ = panel.picture.robot
        assert load("city").location("location_B").contains((x, y))
        await pilot.press("end")
        assert panel.picture is app.pictures[-1] and panel.picture.held is None
