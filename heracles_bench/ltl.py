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

:func:`measure_builds` times the build alone, ours against Spot's, on those shapes and on
the wide conjunctions ``F a0 & ... & F a(n-1)`` (:func:`wide`: ``2^n`` states, ``3^n``
edges), alternating ours and Spot's within each repeat so that a change in the machine's
load hits both; it also times turning every edge's guard into a formula (what ``heracles ltl
dfa`` prints), which the build leaves for first use.

Times are CPU time of this process (``time.process_time``), so that other work on a shared
machine does not inflate them; Spot runs in the same process and is timed the same way.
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


@dataclass(frozen=True, slots=True)
class BuildFigures:
    """Medians, in seconds, of building one formula's automaton, ours and Spot's."""

    formula: str
    atoms: int
    states: int
    ours_s: float
    spot_s: float | None
    spot_states: int | None
    guards_s: float


def wide(width: int) -> str:
    """``F a0 & ... & F a(width-1)``."""
    return " & ".join(f"F a{i}" for i in range(width))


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
        spot_time = _median(lambda: _translate(spot, text), repeats)
        spot_states = int(_translate(spot, text).num_states())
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


def measure_builds(formulas: list[str], repeats: int = 3) -> list[BuildFigures]:
    """Build times of ``formulas``, ours and Spot's, repeat by repeat in turn."""
    spot = spot_module()
    return [_measure_build(text, repeats, spot) for text in formulas]


def _measure_build(text: str, repeats: int, spot: Any) -> BuildFigures:
    ours, theirs, guards = [], [], []
    spot_states = None
    for _ in range(repeats):
        if spot is not None:
            start = time.process_time()
            automaton = _translate(spot, text)
            theirs.append(time.process_time() - start)
            spot_states = int(automaton.num_states())
        start = time.process_time()
        dfa = build_dfa(parse(text))
        ours.append(time.process_time() - start)
        start = time.process_time()
        for state in dfa.states:
            dfa.edges(state)
        guards.append(time.process_time() - start)
    return BuildFigures(
        formula=text,
        atoms=len(dfa.aps),
        states=len(dfa.states),
        ours_s=statistics.median(ours),
        spot_s=statistics.median(theirs) if theirs else None,
        spot_states=spot_states,
        guards_s=statistics.median(guards),
    )


def _translate(spot: Any, text: str) -> Any:
    """Spot's minimal weak DBA of ``text``, the automaton the tests compare against."""
    automaton = spot.translate(spot.formula(text), "deterministic", "generic", "complete", "sbacc")
    return spot.minimize_wdba(automaton)


def _median(work: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.process_time()
        work()
        times.append(time.process_time() - start)
    return statistics.median(times)
