"""The runner's executor over the symbolic world, with the true map deciding blocks.

This is the world of a run without a simulator (``--world symbolic``), of calibration and of
the benchmarks: a "go to" a location the true map leaves unreachable is blocked at once,
which the physical world would find out by sensing; every other decision takes the
symbolic effect of :func:`core.world.symbolic.apply`.
"""

from __future__ import annotations

from core.scenario.model import Scenario
from core.truth.reachability import blocked_reason, unreachable_locations
from core.world.decisions import Decision
from core.world.executor import Executor
from core.world.outcome import Blocked, Outcome
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import attempt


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

    def execute(self, decision: Decision) -> Outcome:
        """Apply ``decision`` symbolically."""
        reason = blocked_reason(self._scenario, decision, self._unreachable)
        if reason is not None:
            return Blocked(reason)
        outcome = attempt(self._scenario, self._state, decision)
        self._state = outcome.state
        return outcome
