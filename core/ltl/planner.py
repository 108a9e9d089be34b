"""The reactive symbolic planner (Kantaros et al.): which sub-task to accomplish next.

Sub-tasks are the formula's atoms; completing one, alone, is the single-atom letter ``{a}``.
From a DFA state the planner proposes an atom whose letter moves the DFA strictly closer to
the accepting sink, where distance counts single-atom letters (reading ``{}`` is no
progress), and names the unsafe atoms, whose letter alone leads to a state from which
acceptance is unreachable by any word. Atoms in ``unc`` (sub-tasks the LLM or the world could
not do now) are never proposed. Atoms in ``impossible`` (a subset: sub-tasks the world rules
out for good) also do not count in distances; by default every ``unc`` atom is impossible.

The distinction matters for halts. Progress is measured avoiding every ``unc`` atom when the
mission can still be accomplished that way (in ``F a | (F b & F c)`` with ``a`` halted, ``b``
is progress); when it cannot, by paths that may use halted atoms later: in ``F a & F b``
with ``a`` halted (the LLM was unsure how to do it now), ``b`` still brings the mission
closer and ``a`` can be tried again afterwards. Only an ``a`` that the world blocks makes
that mission infeasible. This is the reactive planner's rule of removing the one
infeasible transition, not the atom everywhere.

Everything depends only on the DFA and the two sets, so the answers for every state are
computed once per pair (a backward breadth-first search over single-atom letters) and cached:
a query is two dictionary look-ups.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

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
        self._answers: dict[tuple[frozenset[str], frozenset[str]], dict[str, SubTask]] = {}

    def plan(
        self,
        state: str,
        unc: frozenset[str] = frozenset(),
        *,
        impossible: frozenset[str] | None = None,
    ) -> SubTask:
        """The next sub-task from ``state`` when the atoms in ``unc`` may not be proposed.

        ``impossible`` (default: all of ``unc``) are the atoms no future path may use.
        Raises ``KeyError`` for a state that is not in the DFA.
        """
        excluded = unc if impossible is None else impossible
        key = (unc | excluded, excluded)
        answers = self._answers.get(key)
        if answers is None:
            answers = self._answers[key] = self._answer_all(*key)
        return answers[state]

    def _dead_ends(self) -> dict[str, frozenset[str]]:
        """For every state, the atoms whose letter alone makes acceptance unreachable."""
        live = self.dfa.live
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

    def _answer_all(self, unc: frozenset[str], impossible: frozenset[str]) -> dict[str, SubTask]:
        avoiding = self._distances(unc)
        possible = self._distances(impossible)
        answers = {}
        for state, after in self._after.items():
            # Progress without the unc atoms if the mission can still be done so, else
            # progress that uses them later (halted sub-tasks may be retried).
            distance = avoiding if state in avoiding else possible
            here = distance.get(state)
            candidates: tuple[str, ...] = ()
            if here:
                closer = {
                    atom: distance[target]
                    for atom, target in after.items()
                    if atom not in unc and distance.get(target, here) < here
                }
                best = min(closer.values(), default=None)
                candidates = tuple(atom for atom, d in closer.items() if d == best)
            answers[state] = SubTask(
                next=candidates[0] if candidates else None,
                unsafe=self._unsafe[state],
                candidates=candidates,
                distance=here,
            )
        return answers
