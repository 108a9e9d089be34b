"""Minimisation: the one-pass merge of self-loop-only automata agrees with Moore refinement."""

from __future__ import annotations

from hypothesis import assume, given, settings

from core.ltl.ast import Formula
from core.ltl.cosafe import to_nnf
from core.ltl.dfa import (
    DEFAULT_MAX_STATES,
    _explore,
    _good,
    _merge,
    _reaching,
    _refine,
    _sinks_first,
    atom_order,
    build_dfa,
)
from core.ltl.diagrams import Diagrams
from core.ltl.parser import parse
from core.ltl.progression import canonical, from_formula
from core.ltl.residuals import Residuals
from tests.ltl.strategies import cosafe_formulas


def _partition(blocks: list[int]) -> set[frozenset[int]]:
    classes: dict[int, set[int]] = {}
    for state, block in enumerate(blocks):
        classes.setdefault(block, set()).add(state)
    return {frozenset(c) for c in classes.values()}


@settings(max_examples=300, deadline=None)
@given(cosafe_formulas(max_depth=4))
def test_the_merge_finds_the_same_classes_as_moore(f: Formula) -> None:
    residuals = Residuals(Diagrams(atom_order(f)))
    start = residuals.number(canonical(from_formula(to_nnf(f))))
    explored = _explore(residuals, start, DEFAULT_MAX_STATES)
    order = _sinks_first(explored.successors)
    assume(order is not None)
    assert order is not None
    good, blocks = _merge(explored, order)
    assert good == _good(explored)
    moore = _refine(explored, good, _reaching(explored.successors, good))
    assert _partition(blocks) == _partition(moore)


def test_a_state_merges_with_the_successor_it_equals() -> None:
    """``F b | X F b`` moves to ``F b`` on ``!b`` and has its language: one class."""
    dfa = build_dfa(parse("F b | X F b"))
    assert len(dfa.states) == 2
    assert dfa.step("0", frozenset()) == "0"


def test_a_cycle_longer_than_a_self_loop_is_minimised_too() -> None:
    dfa = build_dfa(parse("F (a & X b)"))
    assert dfa.is_accepting(dfa.run([frozenset({"a"}), frozenset({"b"})]))
    assert not dfa.is_accepting(dfa.run([frozenset({"a"}), frozenset(), frozenset({"b"})]))
    assert len(dfa.states) == 3


def test_twelve_eventualities_build_within_the_default_bounds() -> None:
    """4096 states and 3^12 transitions, the issue-15 bound, without enumerating letters."""
    dfa = build_dfa(parse(" & ".join(f"F p{i}" for i in range(12))))
    assert len(dfa.states) == 4096
    everything = frozenset(f"p{i}" for i in range(12))
    assert dfa.is_accepting(dfa.step(dfa.initial, everything))
