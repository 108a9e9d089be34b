"""Where decisions are carried out: the interface the runner executes against.

An :class:`Executor` applies one decision and reports what happened: done (the symbolic
state after it and the perception text p(t)), or blocked by the world (with the reason).
:class:`SymbolicExecutor` runs on the symbolic world alone, with blocks decided on the true
map; the physical world (pybullet) implements the same interface and finds blocks by
sensing.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

from core.scenario.model import Scenario
from core.truth.reachability import blocked_reason, unreachable_locations
from core.world.decisions import Decision
from core.world.symbolic import Applied, SymbolicState, apply, initial_state


@dataclass(frozen=True, slots=True)
class Done:
    """The decision was executed; the new state and what the robot perceived."""

    state: SymbolicState
    perception: str


@dataclass(frozen=True, slots=True)
class Blocked:
    """The world prevented the decision; ``reason`` is a sentence."""

    reason: str


Execution = Done | Blocked


class Executor(ABC):
    """Carries decisions out in some world and keeps the symbolic state in step with it."""

    @property
    @abstractmethod
    def state(self) -> SymbolicState:
        """The symbolic state now."""

    @abstractmethod
    def execute(self, decision: Decision) -> Execution:
        """Carry ``decision`` out, or report why the world prevents it.

        A decision whose preconditions do not hold (picking up from a closed fridge) is
        executed as a no-op with the reason as perception: the robot tried and nothing
        changed, as on a real robot; only the world's geometry blocks.
        """


class SymbolicExecutor(Executor):
    """Executes on the symbolic world; "go to" an unreachable place is blocked."""

    def __init__(
        self,
        scenario: Scenario,
        state: SymbolicState | None = None,
        *,
        unreachable: frozenset[str] | None = None,
    ) -> None:
        """``unreachable`` saves rasterising the map again when the caller already knows it."""
        self._scenario = scenario
        self._state = state if state is not None else initial_state(scenario)
        self._unreachable = unreachable_locations(scenario) if unreachable is None else unreachable

    @property
    def state(self) -> SymbolicState:
        """The symbolic state now."""
        return self._state

    @property
    def unreachable(self) -> frozenset[str]:
        """The locations the true map blocks."""
        return self._unreachable

    def execute(self, decision: Decision) -> Execution:
        """Apply ``decision`` symbolically."""
        reason = blocked_reason(self._scenario, decision, self._unreachable)
        if reason is not None:
            return Blocked(reason)
        outcome = apply(self._scenario, self._state, decision)
        if isinstance(outcome, Applied):
            self._state = outcome.state
            return Done(outcome.state, outcome.perception)
        return Done(self._state, outcome.reason)
