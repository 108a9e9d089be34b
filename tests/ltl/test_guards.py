"""Guards: equivalent to the letters they label, made of prime and irredundant products."""

from __future__ import annotations

import time

from hypothesis import given, settings
from hypothesis import strategies as st

from core.ltl.ast import TRUE, Binary, BinaryOp, Formula
from core.ltl.guards import guard
from core.ltl.printer import to_string
from tests.ltl.automata import guard_holds, letters

ATOMS = ("a", "b", "c", "d")
ALL = letters(ATOMS)


def _minterm(letter: frozenset[str]) -> tuple[tuple[str, bool], ...]:
    return tuple((atom, atom in letter) for atom in ATOMS)


def test_the_universal_guard_is_true_and_an_empty_one_false() -> None:
    assert to_string(guard([()], ATOMS)) == "true"
    assert to_string(guard([], ATOMS)) == "false"


def test_shared_literals_are_factored_out() -> None:
    cubes = [(("d", False), ("a", True)), (("d", False), ("a", False), ("b", True))]
    assert to_string(guard(cubes, ("d", "a", "b"))) == "!d & (a | b)"


def test_a_wide_disjunction_is_found_without_enumerating_letters() -> None:
    names = [f"p{i}" for i in range(16)]
    chain = [
        (*((earlier, False) for earlier in names[:i]), (name, True)) for i, name in enumerate(names)
    ]
    start = time.perf_counter()
    text = to_string(guard(chain, names))
    assert text == " | ".join(names)
    assert time.perf_counter() - start < 5


@settings(max_examples=300, deadline=None)
@given(st.sets(st.sampled_from(ALL), min_size=1))
def test_guards_are_equivalent_prime_and_irredundant(on: set[frozenset[str]]) -> None:
    result = guard([_minterm(letter) for letter in sorted(on, key=sorted)], ATOMS)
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
