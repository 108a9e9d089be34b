"""Why a decision in a prediction set may be wrong, as the robot can tell before acting.

The operator picks from the set; two kinds of member are worth a mark: one whose
preconditions fail in the state the robot believes it is in (picking up while holding
something, putting down with empty hands, picking up from elsewhere), and one that would
complete a predicate of Sigma_unsafe, which makes the mission impossible.
"""

from __future__ import annotations

from collections.abc import Mapping

from core.scenario.model import Predicate, Scenario
from core.world.decisions import Decision
from core.world.outcome import Done
from core.world.state import SymbolicState
from core.world.symbolic import apply, events


def caution(
    scenario: Scenario,
    predicates: Mapping[str, Predicate],
    state: SymbolicState,
    decision: Decision,
    unsafe: frozenset[str],
) -> str | None:
    """A short reason to doubt ``decision`` in ``state``, or None when there is none."""
    outcome = apply(scenario, state, decision)
    if not isinstance(outcome, Done):
        return outcome.reason
    forbidden = sorted(events(predicates, state, outcome.state) & unsafe)
    if forbidden:
        return f"completes {', '.join(forbidden)}, which Sigma_unsafe forbids now"
    return None
