"""Spot's good-prefix automaton (test-only; Spot is GPL and never imported by ``core``).

:class:`SpotGoodPrefixes` is Spot's minimal weak DBA of a co-safe formula, completed, read as a
DFA whose accepting states are those from which the language is universal (the complement is
empty).
"""

from __future__ import annotations

from typing import Any

import spot

from tests.ltl.automata import guard_holds
from tests.ltl.spot_convert import from_spot


class SpotGoodPrefixes:
    """Spot's good-prefix automaton of a co-safe formula, as an explicit DFA."""

    def __init__(self, f: Any) -> None:
        aut = spot.translate(f, "deterministic", "generic", "complete", "sbacc")
        self.aut = spot.complete(spot.minimize_wdba(aut))
        bdd_dict = self.aut.get_dict()
        self.states = list(range(self.aut.num_states()))
        self.initial = self.aut.get_init_state_number()
        self.edges = {
            s: [(from_spot(spot.bdd_to_formula(e.cond, bdd_dict)), e.dst) for e in self.aut.out(s)]
            for s in self.states
        }
        self.good = {s for s in self.states if self._universal_from(s)}

    def _universal_from(self, state: int) -> bool:
        copy = spot.make_twa_graph(self.aut, spot.twa_prop_set.all())
        copy.set_init_state(state)
        return bool(spot.complement(copy).is_empty())

    def step(self, state: int, letter: frozenset[str]) -> int:
        """The unique successor of ``state`` on ``letter``."""
        (target,) = {dst for guard, dst in self.edges[state] if guard_holds(guard, letter)}
        return target

    def accepting(self, state: int) -> bool:
        """Whether every continuation from ``state`` is in the language."""
        return state in self.good
