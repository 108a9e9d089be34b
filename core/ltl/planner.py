"""The reactive symbolic planner (Kantaros et al.): which sub-task to accomplish next.

Sub-tasks are the formula's atoms; completing one, alone, is the single-atom letter ``{a}``.
From a DFA state the planner proposes an atom whose letter moves the DFA strictly closer to
the accepting sink, where distance counts single-atom letters (reading ``{}`` is no
progress), and names the unsafe atoms, whose letter alone leads to a state from which
acceptance is unreachable by any word. Atoms in ``unc`` (sub-tasks the LLM or the world could
not do) are never proposed and their letters do not count in distances.

Everything depends only on the DFA and ``unc``, so the answers for every state are computed
once per ``unc`` set (a backward breadth-first search over single-atom letters) and cached:
a query is two dictionary look-ups.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import networkx as nx

from core.ltl.dfa import Dfa


@dataclass(frozen=True, slots=True)
class SubTask:
    """The planner's answer for one DFA state.

    ``next`` is the proposed atom (the first of ``candidates``) or ``None`` when no allowed
    atom makes progress (the mission is done or has failed); ``candidates`` are all atoms
    that shorten the distance equally, in the formula's atom order; ``unsafe`` are the atoms
    to keep false meanwhile; ``distance`` is the number of sub-tasks still needed, ``0`` in
    the accepting sink and ``None`` when acceptance cannot be reached with the allowed atoms.
    """

    next: str | None
    unsafe: frozenset[str]
    candidates: tuple[str, ...]
    distance: int | None


class SymbolicPlanner:
    """Answers :meth:`plan` queries on one DFA, caching the answers per ``unc`` set."""

    def __init__(self, dfa: Dfa) -> None:
        self.dfa = dfa
        self._after = {
            state: {atom: dfa.step(state, frozenset((atom,))) for atom in dfa.aps}
            for state in dfa.states
        }
        self._unsafe = self._dead_ends()
        self._answers: dict[frozenset[str], dict[str, SubTask]] = {}

    def plan(self, state: str, unc: frozenset[str] = frozenset()) -> SubTask:
        """The next sub-task from ``state`` when the atoms in ``unc`` may not be proposed.

        Raises ``KeyError`` for a state that is not in the DFA.
        """
        answers = self._answers.get(unc)
        if answers is None:
            answers = self._answers[unc] = self._answer_all(unc)
        return answers[state]

    def _dead_ends(self) -> dict[str, frozenset[str]]:
        """For every state, the atoms whose letter alone makes acceptance unreachable."""
        live = set(self.dfa.accepting)
        for accepting in self.dfa.accepting:
            live.update(nx.ancestors(self.dfa.graph, accepting))
        return {
            state: frozenset(atom for atom, target in after.items() if target not in live)
            for state, after in self._after.items()
        }

    def _distances(self, unc: frozenset[str]) -> dict[str, int]:
        """Fewest allowed single-atom letters from each state to the accepting sink."""
        before: dict[str, set[str]] = {state: set() for state in self._after}
        for state, after in self._after.items():
            for atom, target in after.items():
                if atom not in unc and target != state:
                    before[target].add(state)
        distance = dict.fromkeys(self.dfa.accepting, 0)
        queue = deque(self.dfa.accepting)
        while queue:
            state = queue.popleft()
            for earlier in before[state]:
                if earlier not in distance:
                    distance[earlier] = distance[state] + 1
                    queue.append(earlier)
        return distance

    def _answer_all(self, unc: frozenset[str]) -> dict[str, SubTask]:
        distance = self._distances(unc)
        answers = {}
        for state, after in self._after.items():
            here = distance.get(state)
            candidates: tuple[str, ...] = ()
            if here:
                candidates = tuple(
                    atom
                    for atom, target in after.items()
                    if atom not in unc and distance.get(target) == here - 1
                )
            answers[state] = SubTask(
                next=candidates[0] if candidates else None,
                unsafe=self._unsafe[state],
                candidates=candidates,
                distance=here,
            )
        return answers
