"""The LTL core's speed: DFA construction and planner queries, next to Spot's translation.

For each of the paper's formula shapes (easy, medium, hard; :data:`core.ltl.examples.SHAPES`)
it measures, as medians over ``repeats`` runs in one process:

- *build*: parse and build the minimal good-prefix DFA;
- *Spot*: parse and translate with Spot (``deterministic``, ``generic``, ``complete``,
  ``sbacc``, then ``minimize_wdba``), the automaton the tests compare against; skipped
  when Spot's Python bindings are not installed (they are a test-only dependency);
- *first query*: a new planner and its first answer, which precomputes the distances;
- *query*: one answer once the distances for that ``Sigma_unc`` are cached, the cost the
  paper reports as 2.75e-5 s per sub-task.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from core.ltl.dfa import build_dfa
from core.ltl.examples import SHAPES, Shape
from core.ltl.parser import parse
from core.ltl.planner import SymbolicPlanner

PAPER_QUERY_SECONDS = 2.75e-5
"""The paper's average time for the LTL planner to generate a sub-task (Section VI-A)."""


@dataclass(frozen=True, slots=True)
class LtlFigures:
    """Medians, in seconds, for one formula; the Spot fields are ``None`` without Spot."""

    difficulty: str
    name: str
    formula: str
    atoms: int
    states: int
    build: float
    first_query: float
    query: float
    spot: float | None
    spot_states: int | None


def spot_module() -> Any | None:
    """Spot's Python bindings, or ``None`` when they are not installed."""
    try:
        import spot
    except ImportError:
        return None
    return spot


def measure(repeats: int = 20, queries: int = 2000) -> list[LtlFigures]:
    """The figures for every shape in :data:`SHAPES`."""
    spot = spot_module()
    return [_measure(shape, repeats, queries, spot) for shape in SHAPES]


def _measure(shape: Shape, repeats: int, queries: int, spot: Any) -> LtlFigures:
    text = shape.formula
    dfa = build_dfa(parse(text))
    planner = SymbolicPlanner(dfa)
    uncs = [frozenset(), *(frozenset({atom}) for atom in dfa.aps)]
    asks = [(state, unc) for state in dfa.states for unc in uncs]
    for state, unc in asks:
        planner.plan(state, unc)

    def ask_many() -> None:
        for i in range(queries):
            planner.plan(*asks[i % len(asks)])

    spot_time, spot_states = None, None
    if spot is not None:

        def translate() -> Any:
            automaton = spot.translate(
                spot.formula(text), "deterministic", "generic", "complete", "sbacc"
            )
            return spot.minimize_wdba(automaton)

        spot_time = _median(translate, repeats)
        spot_states = int(translate().num_states())
    return LtlFigures(
        difficulty=shape.difficulty,
        name=shape.name,
        formula=text,
        atoms=len(dfa.aps),
        states=len(dfa.states),
        build=_median(lambda: build_dfa(parse(text)), repeats),
        first_query=_median(lambda: SymbolicPlanner(dfa).plan(dfa.initial), repeats),
        query=_median(ask_many, repeats) / queries,
        spot=spot_time,
        spot_states=spot_states,
    )


def _median(work: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return statistics.median(times)
