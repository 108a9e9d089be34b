"""A stand-in for the physical world in the recording and snapshot tests: the symbolic world,
pictured with the robot at its location's centre, the objects at theirs, and a small map
that gains an occupied cell every second step, so that it changes, and stays put, at known
steps. It rebuilds a session in milliseconds where the physical world takes half a minute."""

from __future__ import annotations

from contextlib import AbstractContextManager, nullcontext

import numpy as np

from core.operation.worlds import OpenWorld, WorldOpener
from core.scenario.model import Scenario
from core.simulation.grid import OCCUPIED, UNKNOWN, OccupancyGrid
from core.simulation.snapshot import WorldPicture
from core.truth.executor import SymbolicExecutor
from core.world.decisions import Decision
from core.world.outcome import Outcome


class Counting(SymbolicExecutor):
    """The symbolic world, counting the steps it was asked to carry out."""

    def __init__(self, scenario: Scenario) -> None:
        super().__init__(scenario)
        self.steps = 0

    def execute(self, decision: Decision) -> Outcome:
        self.steps += 1
        return super().execute(decision)


def map_after(steps: int) -> OccupancyGrid:
    """The stand-in's map after ``steps`` steps: ``steps // 2`` cells occupied of 5 x 5."""
    cells = np.full((5, 5), UNKNOWN, dtype=np.int8)
    cells.flat[: steps // 2] = OCCUPIED
    return OccupancyGrid(cells, 0.5, (1.0, 2.0))


def _picture(scenario: Scenario, executor: Counting) -> WorldPicture:
    state = executor.state
    robot = (
        scenario.robot.position if state.robot is None else scenario.location(state.robot).centre
    )
    objects = {
        obj: scenario.location(place.location).centre
        for obj, place in state.places
        if place is not None
    }
    return WorldPicture(
        scenario=scenario,
        grid=map_after(executor.steps),
        robot=(robot[0], robot[1], 0.0),
        objects=objects,
        held=state.holding,
        open_containers=state.open,
        discovered=frozenset(),
        path=(),
        scans=executor.steps,
    )


def opener(executor: type[Counting] = Counting) -> WorldOpener:
    """The stand-in world, carrying decisions out with ``executor``."""

    def opened(scenario: Scenario) -> AbstractContextManager[OpenWorld]:
        carrying = executor(scenario)
        return nullcontext(OpenWorld(carrying, lambda: _picture(scenario, carrying)))

    return opened


stand_in_world = opener()
"""The stand-in world (a :data:`~core.operation.worlds.WorldOpener`)."""
