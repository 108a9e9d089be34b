"""How many sequences of sub-tasks complete a mission in a scenario (the paper's uniqueness).

The paper's guarantee assumes every mission admits a unique feasible plan: one sequence of
sub-tasks leads to completion and one robot plan executes them. A sub-task sequence here is
a path of single-atom letters through the mission's DFA from the initial state to the
accepting sink, where each atom is completed in the world by a ground-truth plan within the
horizon that completes no other atom of the mission, starting from the state the previous
sub-tasks left. Counting stops at ``cap``, as callers only need "none", "one" or "several".
"""

from __future__ import annotations

from dataclasses import dataclass

from core.ltl.dfa import Dfa, build_dfa
from core.ltl.parser import parse
from core.ltl.planner import SymbolicPlanner
from core.scenario.model import Mission, Scenario
from core.truth.ground_truth import Feasibility, SubTaskTruth, subtask_truth
from core.world.outcome import Done
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import apply, events


@dataclass(frozen=True, slots=True)
class SequenceCount:
    """Sub-task sequences completing a mission, counted up to a cap."""

    count: int
    """Sequences found, at most the cap (so ``2`` with the default cap means "two or more")."""
    first: tuple[str, ...] | None
    """The first sequence found (atoms in formula order are tried first)."""
    plans_unique: bool
    """Whether every sub-task of ``first`` has exactly one shortest plan."""

    @property
    def unique(self) -> bool:
        """Exactly one sub-task sequence, and one shortest plan for each of its sub-tasks."""
        return self.count == 1 and self.plans_unique


def count_sequences(
    scenario: Scenario, mission: Mission, *, unreachable: frozenset[str], cap: int = 2
) -> SequenceCount:
    """Count the sub-task sequences that complete ``mission`` on the true map, up to ``cap``."""
    dfa = build_dfa(parse(mission.formula))
    live = _live(dfa)
    atoms = frozenset(dfa.aps)
    memo: dict[tuple[SymbolicState, str], SubTaskTruth] = {}
    found: list[tuple[tuple[str, ...], bool]] = []

    def truth(state: SymbolicState, atom: str) -> SubTaskTruth:
        key = (state, atom)
        if key not in memo:
            memo[key] = subtask_truth(
                scenario,
                mission.predicates,
                state,
                atom,
                atoms - {atom},
                unreachable=unreachable,
                past_horizon=False,
            )
        return memo[key]

    def explore(q: str, state: SymbolicState, path: tuple[str, ...], unique: bool) -> None:
        if dfa.is_accepting(q):
            found.append((path, unique))
            return
        for atom in dfa.aps:
            if len(found) >= cap:
                return
            alone = dfa.step(q, frozenset((atom,)))
            if alone == q or alone not in live:
                continue
            sub = truth(state, atom)
            if sub.status is not Feasibility.FEASIBLE:
                continue
            after, reached = _execute(scenario, mission, dfa, q, state, sub=sub)
            if reached != q and reached in live:
                explore(reached, after, (*path, atom), unique and sub.unique)

    explore(dfa.initial, initial_state(scenario), (), True)
    first, unique = found[0] if found else (None, False)
    return SequenceCount(len(found), first, unique)


def _execute(
    scenario: Scenario,
    mission: Mission,
    dfa: Dfa,
    q: str,
    state: SymbolicState,
    *,
    sub: SubTaskTruth,
) -> tuple[SymbolicState, str]:
    for decision in sub.canonical:
        outcome = apply(scenario, state, decision)
        assert isinstance(outcome, Done), "ground-truth plans only use applicable steps"
        q = dfa.step(q, events(mission.predicates, state, outcome.state))
        state = outcome.state
    return state, q


def _live(dfa: Dfa) -> frozenset[str]:
    planner = SymbolicPlanner(dfa)
    return frozenset(q for q in dfa.states if planner.plan(q).distance is not None)
