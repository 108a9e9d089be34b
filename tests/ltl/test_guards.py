"""Guards: equivalent to the letters they label, made of prime and irredundant products."""

from __future__ import annotations

import time

from hypothesis import given, settings
from hypothesis import strategies as st

from core.ltl.ast import TRUE, Binary, BinaryOp, Formula
from core.ltl.decision_trees import DecisionTree, branch
from core.ltl.guards import guards
from core.ltl.printer import to_string
from tests.ltl.automata import guard_holds, letters

ATOMS = ("a", "b", "c", "d")
ALL = letters(ATOMS)


def _tree(on: set[frozenset[str]], atoms: tuple[str, ...]) -> DecisionTree[bool]:
    """The reduced decision tree of the letters ``on`` (leaf ``True``) over ``atoms``."""

    def grow(i: int, letter: frozenset[str]) -> DecisionTree[bool]:
        if i == len(atoms):
            return letter in on
        return branch(atoms[i], grow(i + 1, letter), grow(i + 1, letter | {atoms[i]}))

    return grow(0, frozenset())


def test_a_tree_without_tests_has_the_one_guard_true() -> None:
    assert guards("sink", ATOMS) == {"sink": TRUE}


def test_guards_come_in_the_order_their_leaves_are_reached() -> None:
    tree = branch("a", branch("b", "x", "y"), "x")
    assert {leaf: to_string(g) for leaf, g in guards(tree, ATOMS).items()} == {
        "x": "a | !b",
        "y": "!a & b",
    }
    assert list(guards(tree, ATOMS)) == ["x", "y"]


def test_shared_literals_are_factored_out() -> None:
    order = ("d", "a", "b")
    on = {x for x in letters(order) if "d" not in x and ("a" in x or "b" in x)}
    assert to_string(guards(_tree(on, order), order)[True]) == "!d & (a | b)"


def test_a_wide_disjunction_is_found_without_enumerating_letters() -> None:
    names = [f"p{i}" for i in range(16)]
    chain: DecisionTree[bool] = False
    for name in reversed(names):
        chain = branch(name, chain, True)
    start = time.perf_counter()
    text = to_string(guards(chain, names)[True])
    assert text == " | ".join(names)
    assert time.perf_counter() - start < 5


@settings(max_examples=300, deadline=None)
@given(st.sets(st.sampled_from(ALL), min_size=1))
def test_guards_are_equivalent_prime_and_irredundant(on: set[frozenset[str]]) -> None:
    result = guards(_tree(on, ATOMS), ATOMS)[True]
    assert {letter for letter in ALL if guard_holds(result, letter)} == on
    products = _products(result)
    for i, product in enumerate(products):
        for j in range(len(product)):
            wider = product[:j] + product[j + 1 :]
            assert not _letters(wider) <= on, f"{to_string(result)}: product {i} is not prime"
        others = set().union(*(_letters(p) for k, p in enumerate(products) if k != i))
        assert not _letters(product) <= others, f"{to_string(result)}: product {i} is redundant"


def _products(formula: Formula) -> list[list[Formula]]:
    """The products of ``formula`` once shared literals are multiplied back in."""
    if isinstance(formula, Binary) and formula.op is BinaryOp.OR:
        return _products(formula.left) + _products(formula.right)
    if isinstance(formula, Binary) and formula.op is BinaryOp.AND:
        return [x + y for x in _products(formula.left) for y in _products(formula.right)]
    if formula == TRUE:
        return [[]]
    return [[formula]]


def _letters(product: list[Formula]) -> set[frozenset[str]]:
    return {x for x in ALL if all(guard_holds(literal, x) for literal in product)}


def test_a_single_path_guard_lists_its_literals_in_the_given_order() -> None:
    """The product built along a path is only used when the tree tests atoms in ``order``."""
    tree = branch("b", "x", branch("a", "x", "y"))
    assert {leaf: to_string(g) for leaf, g in guards(tree, ("a", "b")).items()} == {
        "x": "!a | !b",
        "y": "a & b",
    }
