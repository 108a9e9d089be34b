"""The worlds a run can carry decisions out in, each opened for the length of a run."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager, nullcontext
from dataclasses import dataclass

from core.choices import WorldKind
from core.scenario.model import Scenario
from core.simulation.snapshot import WorldPicture
from core.truth.executor import SymbolicExecutor
from core.world.executor import Executor


@dataclass(frozen=True, slots=True)
class OpenWorld:
    """A world open for a run: where decisions go, and how to picture it, if it can."""

    executor: Executor
    picture: Callable[[], WorldPicture] | None = None
    """A top-down picture of the world now (the robot's map so far); None: no map."""


WorldOpener = Callable[[Scenario], AbstractContextManager[OpenWorld]]
"""Opens the world decisions are carried out in, for the length of a run."""


def symbolic_world(scenario: Scenario) -> AbstractContextManager[OpenWorld]:
    """The symbolic world: blocks decided on the true map, nothing to open, no map."""
    return nullcontext(OpenWorld(SymbolicExecutor(scenario)))


@contextmanager
def physical_world(scenario: Scenario) -> Iterator[OpenWorld]:
    """The pybullet world with mapping, open for the run and closed after it."""
    from core.simulation.physical import PhysicalWorld
    from core.simulation.physical_executor import PhysicalExecutor

    with PhysicalWorld(scenario) as world:
        yield OpenWorld(PhysicalExecutor(world), world.picture)


def world_opener(kind: WorldKind) -> WorldOpener:
    """The opener of the world a run (or its log's header) names."""
    return physical_world if kind == WorldKind.PHYSICAL else symbolic_world
