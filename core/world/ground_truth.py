"""Ground-truth plans: the shortest decision sequences that complete a sub-task.

A sub-task is a pair (pi_next, Sigma_unsafe) from the symbolic planner. Its ground truth,
in a given symbolic state, is every shortest sequence of decisions whose last step makes
pi_next's goal become true while no step makes a goal in Sigma_unsafe become true, found by
breadth-first search over symbolic states. "go to" decisions the true map blocks are never
used. Plans are padded with "remain idle" to the horizon T; the canonical plan is the first
in decision order. These label calibration data and grade the LLM's plans; more than one
shortest plan is the paper's "multiple feasible plans" case.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from functools import cache

from core.errors import UserError
from core.scenario.model import Predicate, Scenario
from core.world.decisions import Decision, decisions, idle
from core.world.reachability import blocked_reason
from core.world.symbolic import Applied, SymbolicState, apply, events

DEFAULT_SEARCH_LIMIT = 200_000
"""States a sub-task search may visit before it gives up deciding feasibility."""


class Status(StrEnum):
    """How a sub-task stands in a state."""

    FEASIBLE = "feasible"
    """Completed within the horizon T; ``plans`` holds every shortest plan, padded to T."""
    BEYOND_HORIZON = "beyond_horizon"
    """Possible, but the shortest plan needs more than T decisions."""
    INFEASIBLE = "infeasible"
    """No sequence of decisions completes it (e.g. its object cannot be reached)."""
    SEARCH_LIMIT = "search_limit"
    """Not completed within T, and the search stopped before deciding whether it can be."""


@dataclass(frozen=True, slots=True)
class SubTaskTruth:
    """The ground truth of one sub-task in one state."""

    target: str
    unsafe: frozenset[str]
    status: Status
    length: int | None
    """Decisions in a shortest plan, without padding; None when none was found."""
    plans: tuple[tuple[Decision, ...], ...]
    """Every shortest plan, canonical first; padded to T when feasible."""

    @property
    def canonical(self) -> tuple[Decision, ...]:
        """The first shortest plan in decision order (empty when there is none)."""
        return self.plans[0] if self.plans else ()

    @property
    def unique(self) -> bool:
        """Whether exactly one shortest plan exists."""
        return len(self.plans) == 1

    def describe(self) -> str:
        """A sentence on the status, for reports and logs."""
        match self.status:
            case Status.FEASIBLE:
                return f"{self.target} takes {self.length} decisions ({len(self.plans)} plans)."
            case Status.BEYOND_HORIZON:
                return f"{self.target} needs {self.length} decisions, more than the horizon."
            case Status.INFEASIBLE:
                return f"{self.target} cannot be completed from this state."
            case Status.SEARCH_LIMIT:
                return f"{self.target} is not completed within the horizon (search stopped)."


def subtask_truth(
    scenario: Scenario,
    predicates: Mapping[str, Predicate],
    state: SymbolicState,
    target: str,
    unsafe: frozenset[str] = frozenset(),
    *,
    unreachable: frozenset[str] = frozenset(),
    search_limit: int = DEFAULT_SEARCH_LIMIT,
) -> SubTaskTruth:
    """Every shortest plan completing ``target`` from ``state`` without touching ``unsafe``.

    ``unreachable`` are the locations the true map blocks (see
    :func:`core.world.reachability.unreachable_locations`).
    """
    goal = predicates[target].goal if target in predicates else None
    if goal is None:
        raise UserError(
            f"The predicate {target!r} has no machine-checkable goal, so it has no ground "
            "truth; give it a goal (deliver, open, at or holding) in the scenario file."
        )
    options = [d for d in decisions(scenario) if blocked_reason(scenario, d, unreachable) is None]
    depth: dict[SymbolicState, int] = {state: 0}
    parents: dict[SymbolicState, list[tuple[SymbolicState, Decision]]] = {state: []}
    frontier, finishing, level = [state], list[tuple[SymbolicState, Decision]](), 0
    while frontier and not finishing and len(depth) <= search_limit:
        level += 1
        following: list[SymbolicState] = []
        for before in frontier:
            for decision in options:
                outcome = apply(scenario, before, decision)
                if not isinstance(outcome, Applied):
                    continue
                letter = events(predicates, before, outcome.state)
                if letter & unsafe:
                    continue
                if target in letter:
                    finishing.append((before, decision))
                    continue
                seen = depth.get(outcome.state)
                if seen is None:
                    depth[outcome.state] = level
                    parents[outcome.state] = [(before, decision)]
                    following.append(outcome.state)
                elif seen == level:
                    parents[outcome.state].append((before, decision))
        frontier = following
    if not finishing:
        status = Status.INFEASIBLE if not frontier else Status.SEARCH_LIMIT
        return SubTaskTruth(target, unsafe, status, None, ())
    plans = _shortest_plans(state, parents, finishing, decisions(scenario))
    if level > scenario.horizon:
        return SubTaskTruth(target, unsafe, Status.BEYOND_HORIZON, level, plans)
    padding = (idle(scenario),) * (scenario.horizon - level)
    padded = tuple(plan + padding for plan in plans)
    return SubTaskTruth(target, unsafe, Status.FEASIBLE, level, padded)


def _shortest_plans(
    start: SymbolicState,
    parents: dict[SymbolicState, list[tuple[SymbolicState, Decision]]],
    finishing: list[tuple[SymbolicState, Decision]],
    order: tuple[Decision, ...],
) -> tuple[tuple[Decision, ...], ...]:
    @cache
    def to(state: SymbolicState) -> tuple[tuple[Decision, ...], ...]:
        if state == start:
            return ((),)
        return tuple((*p, d) for parent, d in parents[state] for p in to(parent))

    rank = {decision: index for index, decision in enumerate(order)}
    plans = {(*p, d) for state, d in finishing for p in to(state)}
    return tuple(sorted(plans, key=lambda plan: [rank[d] for d in plan]))
