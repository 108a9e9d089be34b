"""PhysicalWorld's life cycle, determinism, isolation, and its silence on the terminal."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from core.scenario.loader import load
from core.simulation.physical import PhysicalWorld, WorldConfig
from core.world.decisions import by_text
from core.world.outcome import Blocked, Done
from core.world.state import initial_state

pytestmark = pytest.mark.slow

KITCHEN = load("kitchen")


def test_the_constructor_builds_nothing_and_views_need_setup() -> None:
    world = PhysicalWorld(KITCHEN)
    assert not world.ready
    with pytest.raises(RuntimeError, match="setup"):
        world.symbolic_view()


def test_setup_and_close_are_idempotent_and_the_world_can_be_rebuilt() -> None:
    world = PhysicalWorld(KITCHEN)
    world.setup()
    world.setup()
    assert world.ready
    world.close()
    world.close()
    assert not world.ready
    with world:
        assert world.ready
    assert not world.ready


def test_a_fresh_world_reads_back_as_the_symbolic_initial_state() -> None:
    with PhysicalWorld(KITCHEN) as world:
        assert world.symbolic_view() == initial_state(KITCHEN)


def test_two_worlds_are_separate_physics_servers() -> None:
    with PhysicalWorld(KITCHEN) as first, PhysicalWorld(KITCHEN) as second:
        moved = first.execute(by_text(KITCHEN, "go to the fridge"))
        assert isinstance(moved, Done) and moved.perception == "The fridge is closed."
        assert first.symbolic_view().robot == "by_fridge"
        assert second.symbolic_view().robot is None


def test_the_same_decisions_give_the_same_world_twice() -> None:
    plan = ["go to the table", "pick up the apple", "go to location A", "put down"]

    def run() -> tuple[object, np.ndarray, tuple[float, float, float]]:
        with PhysicalWorld(KITCHEN) as world:
            for text in plan:
                world.execute(by_text(KITCHEN, text))
            picture = world.picture()
            return world.symbolic_view(), picture.grid.cells.copy(), picture.robot

    (state_a, cells_a, pose_a), (state_b, cells_b, pose_b) = run(), run()
    assert state_a == state_b
    np.testing.assert_array_equal(cells_a, cells_b)
    assert pose_a == pose_b


def test_preconditions_block_with_the_symbolic_reason_and_change_nothing() -> None:
    with PhysicalWorld(KITCHEN) as world:
        world.execute(by_text(KITCHEN, "go to the fridge"))
        before = world.symbolic_view()
        result = world.execute(by_text(KITCHEN, "pick up the water bottle"))
        assert isinstance(result, Blocked)
        assert "closed; open it first" in result.reason
        assert world.symbolic_view() == before
        opened = world.execute(by_text(KITCHEN, "open the fridge"))
        assert isinstance(opened, Done)
        assert opened.perception == "The fridge is open; inside it: the water bottle."
        picked = world.execute(by_text(KITCHEN, "pick up the water bottle"))
        assert picked == Done(world.symbolic_view(), "")
        assert world.symbolic_view().holding == "water_bottle"


def test_native_output_never_reaches_stdout_or_stderr() -> None:
    script = textwrap.dedent(
        """
        from core.scenario.loader import load
        from core.world.decisions import by_text
        from core.simulation.physical import PhysicalWorld
        scenario = load("kitchen")
        with PhysicalWorld(scenario) as world:
            world.execute(by_text(scenario, "go to the drawer"))
        assert any("pybullet" in text for text in world.native_log), world.native_log
        """
    )
    result = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=False, timeout=120
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == ""
    assert result.stderr == ""


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"resolution": 0.0}, "resolution must be positive"),
        ({"waypoint_spacing": -1.0}, "spacing must be positive"),
        ({"look_around": 0}, "at least one scan"),
        ({"max_replans": -1}, "max_replans >= 0"),
    ],
)
def test_bad_world_settings_are_rejected(settings: dict[str, float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        WorldConfig(**settings)  # type: ignore[arg-type]
