"""The runner's executor over the physical (pybullet) world.

The physical world finds blocks by sensing: a "go to" fails once the robot's map shows no
path. A decision whose preconditions do not hold (picking up from a closed fridge) is not
the world's geometry blocking it but a wrong decision: as in :class:`SymbolicExecutor`, it
is a no-op whose feedback says why, so Sigma_unc only ever holds what the world rules out.
"""

from __future__ import annotations

from core.simulation.physical import PhysicalWorld
from core.world.decisions import Decision
from core.world.executor import Executor
from core.world.outcome import Blocked, Done, Outcome
from core.world.state import SymbolicState
from core.world.symbolic import apply


class PhysicalExecutor(Executor):
    """Executes decisions in a set-up :class:`PhysicalWorld`; its state is read back from it."""

    def __init__(self, world: PhysicalWorld) -> None:
        self.world = world

    @property
    def state(self) -> SymbolicState:
        """The symbolic view of the simulated world now."""
        return self.world.symbolic_view()

    def execute(self, decision: Decision) -> Outcome:
        """Carry ``decision`` out in the simulation."""
        before = self.state
        outcome = apply(self.world.scenario, before, decision)
        if isinstance(outcome, Blocked):
            return Done(before, outcome.reason)
        return self.world.execute(decision)
