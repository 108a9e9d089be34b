"""Negation normal form and the co-safe check: semantics, acceptance, messages, and Spot."""

from __future__ import annotations

import pytest
import spot
from hypothesis import given, settings

from core.errors import UserError
from core.ltl.ast import Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.ltl.cosafe import NotCoSafeError, check_cosafe, is_cosafe, to_nnf
from core.ltl.parser import MAX_NESTING, parse
from core.ltl.printer import to_string
from tests.ltl.semantics import Letter, holds, lassos
from tests.ltl.spot_convert import from_spot, to_spot
from tests.ltl.strategies import DEFAULT_ATOMS, cosafe_formulas, formulas


@pytest.mark.parametrize(
    ("text", "nnf"),
    [
        ("!(a U b)", "!a R !b"),
        ("!(a R b)", "!a U !b"),
        ("!(a W b)", "!a M !b"),
        ("!(a M b)", "!a W !b"),
        ("!X a", "X !a"),
        ("!F a", "G !a"),
        ("!G a", "F !a"),
        ("!(a & b)", "!a | !b"),
        ("!(a | b)", "!a & !b"),
        ("!!a", "a"),
        ("!true", "false"),
        ("!false", "true"),
        ("a -> b", "!a | b"),
        ("!(a -> b)", "a & !b"),
        ("a <-> b", "a & b | !a & !b"),
        ("!(a <-> b)", "a & !b | !a & b"),
        ("a xor b", "a & !b | !a & b"),
        ("!(a xor b)", "a & b | !a & !b"),
        ("!(F a -> G b)", "F a & F !b"),
        ("!(a & G b)", "!a | F !b"),
        ("F pi4 & (!pi4 U (pi1 | pi2 | pi3))", "F pi4 & !pi4 U (pi1 | pi2 | pi3)"),
    ],
)
def test_negations_are_pushed_to_the_atoms(text: str, nnf: str) -> None:
    assert to_nnf(parse(text)) == parse(nnf)


def _in_nnf(formula: Formula) -> bool:
    match formula:
        case Unary(UnaryOp.NOT, operand):
            return isinstance(operand, Atom)
        case Unary(_, operand):
            return _in_nnf(operand)
        case Binary(op, left, right):
            expanded = op in (BinaryOp.IMPLIES, BinaryOp.EQUIV, BinaryOp.XOR)
            return not expanded and _in_nnf(left) and _in_nnf(right)
        case _:
            return True


@given(formulas(max_depth=5))
def test_the_nnf_has_negations_only_on_atoms_and_no_implications(formula: Formula) -> None:
    assert _in_nnf(to_nnf(formula))


@given(formulas(max_depth=5))
def test_the_nnf_of_an_nnf_is_itself(formula: Formula) -> None:
    assert to_nnf(to_nnf(formula)) == to_nnf(formula)


@given(formulas(max_depth=5), lassos(DEFAULT_ATOMS))
def test_the_nnf_holds_on_exactly_the_same_lasso_words(
    formula: Formula, word: tuple[list[Letter], list[Letter]]
) -> None:
    assert holds(to_nnf(formula), *word) == holds(formula, *word)


@settings(max_examples=60, deadline=None)
@given(formulas(max_depth=4))
def test_spot_finds_the_nnf_equivalent(formula: Formula) -> None:
    assert spot.are_equivalent(to_spot(formula), to_spot(to_nnf(formula)))


def _only_cosafe_operators(nnf: Formula) -> bool:
    match nnf:
        case Unary(op, operand):
            return op in (UnaryOp.NOT, UnaryOp.NEXT, UnaryOp.FINALLY) and (
                _only_cosafe_operators(operand)
            )
        case Binary(op, left, right):
            allowed = (BinaryOp.AND, BinaryOp.OR, BinaryOp.UNTIL, BinaryOp.STRONG_RELEASE)
            return op in allowed and _only_cosafe_operators(left) and _only_cosafe_operators(right)
        case _:
            return True


@given(formulas(max_depth=5))
def test_the_check_decides_on_the_operators_left_in_the_nnf(formula: Formula) -> None:
    assert is_cosafe(formula) == _only_cosafe_operators(to_nnf(formula))


@given(cosafe_formulas(max_depth=5))
def test_formulas_built_from_the_cosafe_grammar_pass(formula: Formula) -> None:
    assert is_cosafe(formula)
    check_cosafe(formula)


@pytest.mark.parametrize(
    "text",
    [
        "F a",
        "a U b",
        "a M b",
        "X a",
        "true",
        "!true",
        "!a",
        "a <-> b",
        "a xor X b",
        "!G a",
        "!(a & G b)",
        "!(a W b)",
        "!(a R b)",
        "G a -> F b",
        "!(F a -> G b)",
        "F pi4 & (!pi4 U (pi1 | pi2 | pi3))",
        'F "deliver the coke" & !"enter the kitchen" U "pick up the coke"',
    ],
)
def test_cosafe_missions_are_accepted(text: str) -> None:
    assert is_cosafe(parse(text))
    check_cosafe(parse(text))


@pytest.mark.parametrize(
    ("text", "subformula", "negated", "nnf", "fix"),
    [
        ("G a", "G a", False, "G a", "`F a` asks for it once"),
        ("a R b", "a R b", False, "a R b", "`a M b`"),
        ("a W b", "a W b", False, "a W b", "`a U b`"),
        ("!F a", "F a", True, "G !a", "`!a U goal`"),
        ("!(a U b)", "a U b", True, "!a R !b", "`!a M !b`"),
        ("!(a M b)", "a M b", True, "!a W !b", "`!a U !b`"),
        ("F (a & G b)", "G b", False, "G b", "`b U goal`"),
        ("F a <-> b", "F a", True, "G !a", "Use F or U instead of G"),
        ("F b -> a", "F b", True, "G !b", "Use F or U instead of G"),
        ("X !X F a", "F a", True, "G !a", "Use F or U instead of G"),
        ("F a & G (b -> X c)", "G (b -> X c)", False, "G (!b | X c)", "Use F or U"),
    ],
)
def test_non_cosafe_missions_are_rejected_naming_the_subformula(
    text: str, subformula: str, negated: bool, nnf: str, fix: str
) -> None:
    formula = parse(text)
    assert not is_cosafe(formula)
    with pytest.raises(NotCoSafeError) as raised:
        check_cosafe(formula)
    error = raised.value
    assert isinstance(error, UserError)
    assert (error.subformula, error.negated, error.nnf) == (parse(subformula), negated, parse(nnf))
    assert f"the subformula `{subformula}`" in error.message
    assert "finite prefix" in error.message
    assert fix in error.message
    assert (f"it means `{nnf}`" in error.message) == negated


@pytest.mark.parametrize(
    ("text", "cause"),
    [
        ("!F a", "stands under `!`"),
        ("F b -> a", "stands on the left of `->`"),
        ("b xor F a", "stands on a side of `xor`"),
        ("(F a) <-> b", "stands on a side of `<->`"),
    ],
)
def test_the_message_says_what_negated_the_subformula(text: str, cause: str) -> None:
    with pytest.raises(NotCoSafeError, match=cause):
        check_cosafe(parse(text))


def _spot_samples(count: int, seed: int, **options: str) -> list[object]:
    return list(
        spot.randltl(["p0", "p1", "p2"], count, seed=seed, tree_size=(3, 25), simplify=0, **options)
    )


def test_we_agree_with_spot_on_spots_own_negation_normal_form() -> None:
    for formula in _spot_samples(1500, seed=3):
        nnf = spot.negative_normal_form(formula)
        assert is_cosafe(from_spot(nnf)) == nnf.is_syntactic_guarantee(), str(formula)


def test_we_agree_with_spot_on_formulas_without_constants() -> None:
    for formula in _spot_samples(1500, seed=5, ltl_priorities="false=0,true=0"):
        spot_says = spot.negative_normal_form(formula).is_syntactic_guarantee()
        assert is_cosafe(from_spot(formula)) == spot_says, str(formula)


@settings(max_examples=300)
@given(formulas(max_depth=5))
def test_disagreements_with_spot_come_only_from_spots_simplifications(formula: Formula) -> None:
    """Spot rewrites while it builds and normalises: ``G true`` and ``G !X false`` become
    ``true``, ``a W a`` becomes ``a``.

    It classifies the rewritten formula, so it may call co-safe what we reject as written;
    it never rejects what we accept, and on its rewritten NNF we agree.
    """
    spot_nnf = spot.negative_normal_form(to_spot(formula))
    spot_says = spot_nnf.is_syntactic_guarantee()
    if is_cosafe(formula):
        assert spot_says
    assert is_cosafe(from_spot(spot_nnf)) == spot_says


@pytest.mark.parametrize(
    ("text", "spot_reads"),
    [
        ("G true", "1"),
        ("G false", "0"),
        ("a R true", "1"),
        ("a W true", "1"),
        ("a W a", "a"),
        ("a R a", "a"),
        ("false W a", "a"),
        ("G a | true", "1"),
    ],
)
def test_spot_calls_some_formulas_cosafe_only_after_simplifying_them(
    text: str, spot_reads: str
) -> None:
    """We decide on the formula as the user wrote it; ``G true`` is a mistake worth a word."""
    assert not is_cosafe(parse(text))
    assert str(spot.formula(text)) == spot_reads
    assert spot.formula(text).is_syntactic_guarantee()


def test_weak_until_false_is_always_and_rejected_by_both() -> None:
    assert not is_cosafe(parse("a W false"))
    assert not spot.formula("a W false").is_syntactic_guarantee()


def test_chains_of_equivalences_are_checked_in_linear_time() -> None:
    """Each side of ``<->`` is needed in both polarities; without sharing this doubles per
    level, and a 60-atom chain would never finish."""
    chain = parse(" <-> ".join(f"a{i}" for i in range(60)))
    assert is_cosafe(chain)
    nnf = to_nnf(chain)
    assert isinstance(nnf, Binary) and nnf.op is BinaryOp.OR
    with pytest.raises(NotCoSafeError, match="a formula too long to show here"):
        check_cosafe(Unary(UnaryOp.NOT, Unary(UnaryOp.FINALLY, chain)))


def test_the_deepest_formula_the_parser_accepts_can_be_checked_and_printed() -> None:
    deepest = parse("!" * (MAX_NESTING - 1) + "F a")
    assert to_nnf(deepest) == parse("G !a")
    assert not is_cosafe(deepest)
    assert to_string(deepest).endswith("F a")
