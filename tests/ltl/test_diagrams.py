"""Shared decision diagrams: canonical, equal to the functions they stand for."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from core.ltl.decision_trees import paths
from core.ltl.diagrams import Diagrams, leaf
from tests.ltl.automata import letters

ATOMS = ("a", "b", "c")
ALL = letters(ATOMS)
TABLES = st.lists(st.integers(0, 3), min_size=len(ALL), max_size=len(ALL))


def _build(store: Diagrams, table: list[int]) -> int:
    """The diagram of the function ``ALL[i] -> table[i]``, by Shannon expansion."""

    def grow(level: int, letter: frozenset[str]) -> int:
        if level == len(ATOMS):
            return leaf(table[ALL.index(letter)])
        return store.node(level, grow(level + 1, letter), grow(level + 1, letter | {ATOMS[level]}))

    return grow(0, frozenset())


@settings(max_examples=200, deadline=None)
@given(TABLES)
def test_a_diagram_evaluates_to_its_function_and_is_unique(table: list[int]) -> None:
    store = Diagrams(ATOMS)
    root = _build(store, table)
    assert [store.evaluate(root, letter) for letter in ALL] == table
    assert _build(store, table) == root
    assert all(store.low[n] != store.high[n] for n in range(len(store.low)))


@settings(max_examples=200, deadline=None)
@given(TABLES, TABLES)
def test_combine_is_pointwise(first: list[int], second: list[int]) -> None:
    store = Diagrams(ATOMS)
    combined = store.combine(_build(store, first), _build(store, second), max, {}, unit=0, zero=3)
    assert combined == _build(store, [max(x, y) for x, y in zip(first, second, strict=True)])


@settings(max_examples=200, deadline=None)
@given(TABLES)
def test_relabel_numbers_new_leaves_in_path_order(table: list[int]) -> None:
    store = Diagrams(ATOMS)
    root = _build(store, table)
    seen: dict[int, int] = {}
    renumbered = store.relabel(root, lambda v: seen.setdefault(v, len(seen)), {})
    tree = store.tree(root, lambda v: v, {})
    first_seen = list(dict.fromkeys(value for _, value in paths(tree)))
    assert list(seen) == first_seen
    assert [store.evaluate(renumbered, x) for x in ALL] == [seen[v] for v in table]
    assert store.leaves(root, {}) == frozenset(table)
