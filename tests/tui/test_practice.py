"""The practice run (``heracles run kitchen --practice``): its mission, what the console
says, and the help box met once: the robot asks, a halt is confirmed or not, a pick."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from typer.testing import CliRunner

from core.calibration import scenario_digest, shipped_folder
from core.errors import UserError
from core.grounding import ground
from core.scenario.loader import load
from core.scenario.practice import NOTE, practice_mission
from core.session_log import read_session_log
from heracles_tui.app import OperatorApp, operator_app
from heracles_tui.cli import app as cli
from heracles_tui.screens.help import HelpScreen
from heracles_tui.widgets.status import Phase
from tests.planner.scripted import Script
from tests.tui.console import session, until

pytestmark = pytest.mark.anyio

PEN = "Bring something to write with to location B"
COLD = "Fetch something cold from the fridge and leave it at location A"
SCRIPT: Script = {
    # Unsure of everything at the first step, as the default model is: C is empty and every
    # decision is offered.
    PEN: [
        [],
        ["open the drawer"],
        ["pick up the pen"],
        ["go to location B"],
        ["put down"],
    ],
    COLD: [
        ["go to the fridge"],
        ["open the fridge"],
        ["pick up the water bottle"],
        ["go to location A"],
        ["put down"],
    ],
}


def test_the_practice_mission_is_over_the_unchanged_kitchen_and_grounds() -> None:
    kitchen = load("kitchen")
    mission = practice_mission(kitchen)
    grounded = ground(kitchen, mission)
    assert set(mission.predicates) == {"pi1", "pi2"} and grounded.mission.dfa.initial
    # The kitchen is not edited for it, so its shipped calibrations still apply.
    shipped = json.loads((shipped_folder() / "kitchen-heracles.json").read_text())
    assert shipped["scenario_digest"] == scenario_digest(kitchen)
    assert "practice" not in {m.id for m in kitchen.missions}


def test_the_practice_mission_is_the_kitchens_only() -> None:
    with pytest.raises(
        UserError, match="The practice mission is a mission over the kitchen scenario"
    ):
        practice_mission(load("city"))


def _confirming(app: OperatorApp) -> bool:
    """Whether the help box asks to confirm an answer."""
    assert isinstance(app.screen, HelpScreen)
    return app.screen.confirming


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["kitchen", "--practice", "--mission", "apple_to_A"], "runs a mission of its own"),
        (["kitchen", "--practice", "--formula", "F pi1"], "runs a mission of its own"),
        (["city", "--practice"], "(on the command line: heracles run kitchen --practice)."),
    ],
)
def test_practice_refuses_another_mission_or_scenario(args: list[str], message: str) -> None:
    result = CliRunner().invoke(cli, ["run", *args, "--headless"])
    assert isinstance(result.exception, UserError) and message in str(result.exception)


async def test_a_practice_run_says_so_asks_and_confirms_a_halt_that_ends_it(
    tmp_path: Path,
) -> None:
    made = session(tmp_path, SCRIPT)
    practice = replace(made.config, mission=practice_mission(made.config.scenario))
    app = operator_app(replace(made, config=practice), practice=NOTE)
    notes: list[str] = []
    app.notify = lambda message, **_: notes.append(message)  # type: ignore[method-assign]
    async with app.run_test(size=(80, 24)) as pilot:
        await until(pilot, lambda: app.status.phase is Phase.PAUSED)
        assert str(app.query_one("#mission").border_title) == "Mission: a practice run"
        assert notes == [NOTE]
        await pilot.press("a")
        await until(pilot, lambda: isinstance(app.screen, HelpScreen))
        await pilot.press("h")  # pi2 waits for pi1: halting pi1 ends the mission
        assert _confirming(app)
        await pilot.press("n")
        assert not _confirming(app)
        assert isinstance(app.screen, HelpScreen)
        numbers = {app.screen.request.options[i]: n for n, i in enumerate(app.screen.choices, 1)}
        await pilot.press(*str(numbers["go to the drawer"]))
        await until(pilot, lambda: app.view.end is not None)
        assert app.view.end is not None and app.view.end.success
    events = read_session_log(made.log).events
    [answer] = [e for e in events if e["type"] == "help_answer"]
    assert answer["who"] == "operator"
    assert [
        p["text"] for p in read_session_log(made.log).header["mission"]["predicates"].values()
    ] == [PEN, COLD]
