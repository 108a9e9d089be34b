"""The reference lasso evaluator used by the semantic tests is itself right (by hand, and
against Spot's acceptance of the same lasso word)."""

from __future__ import annotations

import pytest
import spot
from hypothesis import given, settings

from core.ltl.ast import Formula
from core.ltl.parser import parse
from tests.ltl.semantics import Letter, holds, lassos
from tests.ltl.spot_convert import to_spot
from tests.ltl.strategies import DEFAULT_ATOMS, formulas

A, B, AB, NONE = frozenset("a"), frozenset("b"), frozenset("ab"), frozenset[str]()


@pytest.mark.parametrize(
    ("text", "prefix", "loop", "expected"),
    [
        ("G a", [], [A], True),
        ("G a", [A, B], [A], False),
        ("F b", [A], [NONE], False),
        ("F b", [A, A], [NONE, B], True),
        ("X b", [A, B], [NONE], True),
        ("a U b", [A, A, B], [NONE], True),
        ("a U b", [], [A], False),
        ("a U b", [A, NONE, B], [NONE], False),
        ("a W b", [], [A], True),
        ("a W b", [A, NONE], [B], False),
        ("a R b", [], [B], True),
        ("a R b", [B, AB], [NONE], True),
        ("a R b", [B, NONE], [AB], False),
        ("a M b", [B, AB], [NONE], True),
        ("a M b", [], [B], False),
        ("G F a", [], [NONE, A], True),
        ("F G a", [A], [NONE, A], False),
        ("a xor b", [AB], [NONE], False),
        ("a <-> b", [AB], [NONE], True),
        ("a -> b", [A], [NONE], False),
    ],
)
def test_hand_checked_lasso_words(
    text: str, prefix: list[Letter], loop: list[Letter], expected: bool
) -> None:
    assert holds(parse(text), prefix, loop) is expected


def _spot_word(prefix: list[Letter], loop: list[Letter]) -> str:
    def letter(present: Letter) -> str:
        return " & ".join(name if name in present else f"!{name}" for name in DEFAULT_ATOMS)

    steps = [letter(present) for present in prefix]
    return "; ".join([*steps, f"cycle{{{'; '.join(letter(present) for present in loop)}}}"])


@settings(max_examples=80, deadline=None)
@given(formulas(max_depth=4), lassos(DEFAULT_ATOMS))
def test_the_evaluator_agrees_with_spot(
    formula: Formula, word: tuple[list[Letter], list[Letter]]
) -> None:
    automaton = spot.parse_word(_spot_word(*word)).as_automaton()
    assert holds(formula, *word) == automaton.intersects(spot.translate(to_spot(formula)))
