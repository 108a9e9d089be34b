"""Where decisions are carried out: the interface the runner executes against.

An :class:`Executor` applies one decision and reports what happened: done (the symbolic
state after it and the perception text p(t)), or blocked by the world (with the reason).
Two worlds implement it: :class:`core.truth.executor.SymbolicExecutor`, on the symbolic
world with blocks decided on the true map, and
:class:`core.simulation.physical_executor.PhysicalExecutor`, which finds blocks by sensing.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

from core.world.decisions import Decision
from core.world.outcome import Outcome
from core.world.state import SymbolicState


class Executor(ABC):
    """Carries decisions out in some world and keeps the symbolic state in step with it."""

    @property
    @abstractmethod
    def state(self) -> SymbolicState:
        """The symbolic state now."""

    @abstractmethod
    def execute(self, decision: Decision) -> Outcome:
        """Carry ``decision`` out, or report why the world prevents it.

        A decision whose preconditions do not hold (picking up from a closed fridge) is
        executed as a no-op with the reason as perception: the robot tried and nothing
        changed, as on a real robot; only the world's geometry blocks.
        """
