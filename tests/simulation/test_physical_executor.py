"""The physical executor: blocks come from sensing, wrong decisions are no-ops with feedback."""

from __future__ import annotations

from pathlib import Path

from core.scenario.loader import load
from core.simulation.physical import PhysicalWorld
from core.simulation.physical_executor import PhysicalExecutor
from core.world.decisions import by_text
from core.world.outcome import Blocked, Done
from core.world.state import initial_state

SCENARIOS = Path(__file__).parents[2] / "scenarios"


def test_city_blocks_the_boxed_in_place_and_delivers_elsewhere() -> None:
    city = load(SCENARIOS / "city.yaml")
    with PhysicalWorld(city) as world:
        executor = PhysicalExecutor(world)
        assert executor.state == initial_state(city)
        blocked = executor.execute(by_text(city, "go to location C"))
        assert isinstance(blocked, Blocked)
        for text in ("go to location B", "pick up traffic cone 3"):
            assert isinstance(executor.execute(by_text(city, text)), Done)
        assert executor.state.holding == "cone_3"


def test_a_wrong_decision_changes_nothing_and_says_why() -> None:
    kitchen = load(SCENARIOS / "kitchen.yaml")
    with PhysicalWorld(kitchen) as world:
        executor = PhysicalExecutor(world)
        tried = executor.execute(by_text(kitchen, "pick up the pen"))
        assert isinstance(tried, Done) and "go there first" in tried.perception
        assert executor.state == initial_state(kitchen)
