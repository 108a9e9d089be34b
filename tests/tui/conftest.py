"""The console tests are coroutines run by anyio's pytest plugin, on asyncio."""

from pathlib import Path

import pytest

from core.goal_grounding.confirm import Grounder
from core.scenario.model import Scenario
from heracles_tui.screens import new_mission
from tests.tui.console import sure_grounder


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def fixed_grounder(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """The new-mission screen grounds with :func:`sure_grounder`, ready at once."""
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))

    def prepared(scenario: Scenario, *_: object, **__: object) -> Grounder:
        return sure_grounder(scenario)

    monkeypatch.setattr(new_mission, "prepare_grounder", prepared)
