"""The console over a scenario without missions of its own: it opens on the new-mission
screen, and closes with the mission the operator wrote, for the command line to run it as it
runs one of the file's (:func:`heracles_tui.cli.run.run`).

The model and the grounding calibration load while the operator types, as under ``n``;
Escape quits, since there is no run to go back to.
"""

from __future__ import annotations

from typing import ClassVar

from textual.app import App
from textual.binding import BindingType

from core.goal_grounding.confirm import WrittenMission
from core.llm.backend import ScoringBackend
from core.scenario.model import Scenario
from core.terminal_text import printable
from heracles_tui.key_table import KeyTable, bindings, key
from heracles_tui.screens.new_mission import START_KEY, NewMissionScreen


class FirstMissionScreen(NewMissionScreen):
    """The new-mission screen as the console's first: Escape quits."""

    KEYS: ClassVar[KeyTable] = (
        START_KEY,
        key("escape", "cancel", "quit: no mission is written, nothing runs", "quit", names="Esc"),
    )
    BINDINGS: ClassVar[list[BindingType]] = bindings(KEYS)


class FirstMissionApp(App[WrittenMission | None]):
    """Write the first mission over a scenario that has none; the app's return value is it,
    or None when the operator quit."""

    TITLE = "HERACLEs operator console"
    ENABLE_COMMAND_PALETTE = False

    def __init__(self, scenario: Scenario, scorer: ScoringBackend, grounding_alpha: float) -> None:
        super().__init__()
        self.scenario = scenario
        self.scorer = scorer
        self.grounding_alpha = grounding_alpha

    def on_mount(self) -> None:
        name = printable(self.scenario.name)
        note = (
            f"Scenario {name!r} has no missions of its own; the one written here runs in the "
            "console once it starts."
        )
        screen = FirstMissionScreen(self.scenario, self.scorer, self.grounding_alpha, note=note)
        self.push_screen(screen, self.exit)


def first_mission_app(
    scenario: Scenario, scorer: ScoringBackend, grounding_alpha: float
) -> FirstMissionApp:
    """The console that writes the first mission over ``scenario``, its texts grounded with
    ``scorer`` at 1 - ``grounding_alpha``; the one way the CLI and the tests build it."""
    return FirstMissionApp(scenario, scorer, grounding_alpha)
