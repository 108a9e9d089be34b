"""A recorded session read back as a timeline: where jumps stop, and damaged records refused."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.errors import UserError
from core.operation.timeline import read_timeline
from tests.tui.recorded import BLOCKED, END, FIXTURE, HALT_ASKED, PICK_ASKED, PICKED, damaged


def test_jumps_stop_after_decisions_help_requests_and_the_end() -> None:
    recording = read_timeline(FIXTURE)
    assert recording.size == END
    assert recording.next_mark(0) == BLOCKED
    assert recording.next_mark(BLOCKED) == HALT_ASKED
    assert recording.next_mark(HALT_ASKED) == PICK_ASKED
    assert recording.next_mark(PICK_ASKED) == PICKED
    assert recording.next_mark(END) == END
    assert recording.previous_mark(PICKED) == PICK_ASKED
    assert recording.previous_mark(BLOCKED) == 0 and recording.previous_mark(0) == 0
    assert recording.previous_mark(END) < END


def test_a_damaged_record_is_an_error_naming_its_line(tmp_path: Path) -> None:
    with pytest.raises(UserError, match=r"damaged.jsonl, line 7: Unknown event type 'gossip'"):
        read_timeline(damaged(tmp_path, 7, {"type": "gossip"}))
    with pytest.raises(
        UserError, match=r"line 14: A 'unc' event's 'reason' is 'boredom', where one"
    ):
        read_timeline(damaged(tmp_path, 14, {"reason": "boredom"}))
    with pytest.raises(UserError, match=r"line 1: the recorded mission is not valid"):
        read_timeline(damaged(tmp_path, 1, {"mission": "none"}))
