"""The printer: Spot's parentheses, quoting, and output that both parsers read back."""

from __future__ import annotations

import pytest
import spot
from hypothesis import given, settings
from hypothesis import strategies as st

from core.ltl.ast import Atom, Formula
from core.ltl.parser import parse
from core.ltl.printer import atom_to_string, to_string
from core.terminal_text import name_reason
from tests.ltl.spot_convert import to_spot
from tests.ltl.strategies import formulas

_QUOTED_ATOMS = ("a", "F1", "U", "V", "xor", "true", "deliver the coke", 'say "hi"', "a\\b")
# Atom names the parser accepts: printable (no controls, no bidi formatting characters), no
# invisible characters, and each word in one script.
_NAMES = st.text(
    st.characters(blacklist_categories=("Cc", "Cs", "Zl", "Zp")), min_size=1, max_size=12
).filter(lambda name: name.strip() and name_reason(name) is None)


@given(formulas(max_depth=5))
def test_printing_then_parsing_gives_the_same_formula(formula: Formula) -> None:
    assert parse(to_string(formula)) == formula


@given(formulas(atoms=_QUOTED_ATOMS))
def test_round_trip_holds_for_atoms_that_need_quotes(formula: Formula) -> None:
    assert parse(to_string(formula)) == formula


@given(_NAMES)
def test_any_atom_name_round_trips(name: str) -> None:
    assert parse(atom_to_string(name)) == Atom(name)


@given(_NAMES)
def test_spot_reads_any_printed_atom_name_back(name: str) -> None:
    assert spot.formula(atom_to_string(name)) == spot.formula.ap(name)


@settings(max_examples=300)
@given(formulas(max_depth=5))
def test_spot_reads_the_printed_formula_as_the_same_formula(formula: Formula) -> None:
    assert spot.formula(to_string(formula)) == to_spot(formula)


@given(formulas(atoms=_QUOTED_ATOMS, max_depth=3))
def test_spot_reads_quoted_atoms_as_the_same_atoms(formula: Formula) -> None:
    assert spot.formula(to_string(formula)) == to_spot(formula)


@pytest.mark.parametrize(
    ("text", "printed"),
    [
        ("a & b & c", "a & b & c"),
        ("a & (b & c)", "a & (b & c)"),
        ("(a | b) | c", "a | b | c"),
        ("a | (b | c)", "a | (b | c)"),
        ("a xor b xor c", "a xor b xor c"),
        ("a xor (b xor c)", "a xor (b xor c)"),
        ("a U (b U c)", "a U (b U c)"),
        ("(a U b) U c", "(a U b) U c"),
        ("a U (b R c)", "a U (b R c)"),
        ("(a W b) M c", "(a W b) M c"),
        ("a -> (b -> c)", "a -> (b -> c)"),
        ("(a -> b) -> c", "(a -> b) -> c"),
        ("a -> (b <-> c)", "a -> (b <-> c)"),
        ("(a <-> b) -> c", "(a <-> b) -> c"),
        ("a | (b & c)", "a | (b & c)"),
        ("(a | b) & c", "(a | b) & c"),
        ("(a & b) xor c", "(a & b) xor c"),
        ("(a | b) xor c", "(a | b) xor c"),
        ("(a U b) & c", "(a U b) & c"),
        ("(a & b) U c", "(a & b) U c"),
        ("(F a) U b", "F a U b"),
        ("F (a U b)", "F (a U b)"),
        ("!(a & b)", "!(a & b)"),
        ("! ! a", "!!a"),
        ("GFa", "G F a"),
        ("X !a", "X !a"),
        ("(a -> b) | c", "(a -> b) | c"),
        ("1 U 0", "true U false"),
        ("F pi4 & (!pi4 U (pi1 | pi2 | pi3))", "F pi4 & (!pi4 U (pi1 | pi2 | pi3))"),
    ],
)
def test_binary_operands_of_binary_operators_are_parenthesised(text: str, printed: str) -> None:
    assert to_string(parse(text)) == printed


@pytest.mark.parametrize(
    ("name", "printed"),
    [
        ("pi_1", "pi_1"),
        ("Until", "Until"),
        ("trueish", "trueish"),
        ("deliver the coke", '"deliver the coke"'),
        ("Fa", '"Fa"'),
        ("F1", '"F1"'),
        ("X", '"X"'),
        ("U", '"U"'),
        ("V", '"V"'),
        ("xor", '"xor"'),
        ("true", '"true"'),
        ("TRUE", '"TRUE"'),
        ("False", '"False"'),
        ("1", '"1"'),
        ("_", "_"),
        ("2pi", '"2pi"'),
        ('say "hi"', '"say \\"hi\\""'),
        ("a\\b", '"a\\\\b"'),
        ("café", '"café"'),
    ],
)
def test_atoms_are_quoted_exactly_when_needed(name: str, printed: str) -> None:
    assert atom_to_string(name) == printed
    assert parse(printed) == Atom(name)
