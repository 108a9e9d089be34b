"""The recorded session the replay tests step through, and the script that records it.

``python -m tests.tui.recorded`` writes ``fixtures/city_session.jsonl``: Example 1 of the
paper in the city's symbolic world, with a scripted LLM and a scripted operator, so that the
log holds every kind of event: a blocked step (cone 1 at location C), a halt (cone 2), an
operator's pick (cone 3 via location B), DFA moves, idling after a goal (the sub-tasks are
padded to T, as in the paper) and the mission's end.
``test_replay.py`` checks that the committed file is what this script records.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

from core.calibration import CalibrationFile
from core.choices import WorldKind
from core.help import HelpAnswer, HelpProvider, HelpRequest
from core.session import build_setup, logged_run
from tests.planner.replayed import lines, relog
from tests.tui.console import session

FIXTURE = Path(__file__).parent / "fixtures" / "city_session.jsonl"
BLOCKED, HALT_ASKED, PICK_ASKED, PICKED, END = 5, 11, 18, 20, 89
"""Positions just past the fixture's blocked step, its two help requests, the operator's
pick being carried out, and its last event."""

SCRIPT = {
    "Deliver traffic cone 1 to location A": [["go to location C"]],
    "Deliver traffic cone 2 to location A": [["go to location C", "go to location B"]],
    "Deliver traffic cone 3 to location A": [
        ["go to location B", "go to location D"],
        ["pick up traffic cone 3"],
        ["go to location A"],
        ["put down"],
    ],
    "Deliver fire hydrant 1 to location B": [
        ["go to location D"],
        ["pick up fire hydrant 1"],
        ["go to location B"],
        ["put down"],
    ],
}
ANSWERS = (None, "go to location B")
"""The operator's answers in order: halt cone 2, then send the robot to location B."""
SECONDS = 2.5
"""How long the scripted operator takes, so the log does not depend on the clock."""


class ScriptedOperator(HelpProvider):
    """Answers help requests with :data:`ANSWERS`, in order: a decision's text or a halt."""

    name = "operator"

    def __init__(self) -> None:
        self.answers = list(ANSWERS)

    def answer(self, request: HelpRequest) -> HelpAnswer:
        text = self.answers.pop(0)
        decision = None if text is None else request.options.index(text)
        return HelpAnswer(decision, self.name, SECONDS)


def record(log: Path) -> None:
    """Run the scripted session, writing its session log to ``log`` (which must not exist)."""
    with tempfile.TemporaryDirectory() as folder:
        made = session(Path(folder), SCRIPT, mission="example_1", scenario="city", padded=True)
        config = replace(made.config, world=WorldKind.SYMBOLIC)
        assert config.calibration is not None
        calibration = CalibrationFile.read(config.calibration)
        setup = build_setup(config, made.scorer, ScriptedOperator(), calibration)
        for _ in logged_run(config, setup, made.log, calibration):
            pass
        shutil.copyfile(made.log, log)


def damaged(folder: Path, line: int, change: dict[str, object]) -> Path:
    """The fixture, copied into ``folder``, with the record on ``line`` (1-based) changed."""
    records = lines(FIXTURE)
    records[line - 1].update(change)
    return relog(folder / "damaged.jsonl", records)


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else FIXTURE
    target.unlink(missing_ok=True)
    record(target)
    print(f"Wrote {target}.")
