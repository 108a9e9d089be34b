"""Mapping in the city: the robot discovers the unknown cars around location C, so cone 1
becomes unreachable, while the paper's plan through cone 3 still executes."""

from __future__ import annotations

import pytest

from core.scenario.loader import load
from core.scenario.model import Region
from core.simulation.grid import OCCUPIED, shortest_path
from core.simulation.navigation import inflate
from core.simulation.physical import PhysicalWorld, WorldConfig
from core.world.decisions import by_text
from core.world.outcome import Blocked, Done

pytestmark = pytest.mark.slow

CITY = load("city")
CARS = ("car_south", "car_north", "car_west", "car_east")
EXAMPLE_1_PLAN = (
    "go to location B",
    "pick up traffic cone 3",
    "go to location A",
    "put down",
    "go to location D",
    "pick up fire hydrant 1",
    "go to location B",
    "put down",
)


def _occupied_at(world: PhysicalWorld, obstacle_id: str) -> int:
    """Occupied map cells on the obstacle's footprint or within one cell of it (a face
    seen from outside may fall in the cell just beyond the footprint's edge)."""
    grid = world.grid()
    obstacle = next(o for o in CITY.obstacles if o.id == obstacle_id)
    margin = 2 * grid.resolution
    around = Region(
        centre=obstacle.centre, size=(obstacle.size[0] + margin, obstacle.size[1] + margin)
    )
    return int((grid.cells[grid.cells_in(around)] == OCCUPIED).sum())


def test_the_cars_are_discovered_and_cone_1_is_blocked_but_the_paper_plan_runs() -> None:
    with PhysicalWorld(CITY) as world:
        assert world.picture().discovered == frozenset()
        before = {car: _occupied_at(world, car) for car in CARS}
        start = world.symbolic_view()

        result = world.execute(by_text(CITY, "go to location C"))

        assert isinstance(result, Blocked)
        assert "No path leads to location C" in result.reason
        assert world.picture().discovered == frozenset(CARS)
        assert all(_occupied_at(world, car) > before[car] for car in CARS)
        plan_map = inflate(world.grid(), CITY.robot.radius)
        location_c = CITY.location("location_C")
        assert shortest_path(plan_map, (4.0, 3.0), location_c, unknown_is_free=True) is None
        assert world.symbolic_view() == start

        scans = world.picture().scans
        again = world.execute(by_text(CITY, "go to location C"))
        assert isinstance(again, Blocked)
        # The map is kept: one look around, and no second drive around the cars.
        assert world.picture().scans - scans == world.config.look_around

        for text in EXAMPLE_1_PLAN:
            assert isinstance(world.execute(by_text(CITY, text)), Done), text
        view = world.symbolic_view()
        assert view.place_of("cone_3") is not None
        assert view.place_of("cone_3").location == "location_A"  # type: ignore[union-attr]
        assert view.place_of("hydrant_1").location == "location_B"  # type: ignore[union-attr]
        assert view.place_of("cone_1").location == "location_C"  # type: ignore[union-attr]


def test_go_to_gives_up_after_its_re_plans_and_drives_back() -> None:
    with PhysicalWorld(CITY, WorldConfig(max_replans=0)) as world:
        start = world.symbolic_view()
        result = world.execute(by_text(CITY, "go to location C"))
        assert isinstance(result, Blocked)
        assert result.reason.startswith("No way to location C was found after 0 re-plans")
        assert world.picture().robot[:2] == CITY.robot.position
        assert world.symbolic_view() == start
