"""The worlds a run can carry decisions out in, each opened for the length of a run."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager, nullcontext

from core.scenario.model import Scenario
from core.world.executor import Executor, SymbolicExecutor

WorldOpener = Callable[[Scenario], AbstractContextManager[Executor]]
"""Opens the world decisions are carried out in, for the length of a run."""


def symbolic_world(scenario: Scenario) -> AbstractContextManager[Executor]:
    """The symbolic world: blocks decided on the true map, nothing to open or close."""
    return nullcontext(SymbolicExecutor(scenario))


@contextmanager
def physical_world(scenario: Scenario) -> Iterator[Executor]:
    """The pybullet world with mapping, open for the run and closed after it."""
    from core.world.physical import PhysicalWorld
    from core.world.physical_executor import PhysicalExecutor

    with PhysicalWorld(scenario) as world:
        yield PhysicalExecutor(world)
