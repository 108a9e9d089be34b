"""Formula progression and its normal form, checked against LTL semantics on lasso words."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.ltl.ast import Atom, Formula, Unary, UnaryOp
from core.ltl.cosafe import to_nnf
from core.ltl.progression import (
    Conj,
    Disj,
    Eventually,
    Lit,
    Next,
    StrongRelease,
    Term,
    Until,
    canonical,
    conj,
    disj,
    eventually,
    from_formula,
    next_,
    progress,
    strong_release,
    to_formula,
    until,
)
from tests.ltl.semantics import Letter, holds, lassos
from tests.ltl.strategies import DEFAULT_ATOMS, cosafe_formulas

COSAFE = cosafe_formulas(max_depth=3)
WORDS = lassos(DEFAULT_ATOMS)

a, b, c = Lit("a", True), Lit("b", True), Lit("c", True)
not_a = Lit("a", False)


def test_conjunctions_flatten_and_forget_order_and_repetition() -> None:
    assert conj([a, conj([b, a])]) == conj([conj([a, b]), b]) == Conj(frozenset({a, b}))


def test_constants_are_absorbed() -> None:
    assert conj([a, True]) == a
    assert conj([a, False]) is False
    assert disj([a, False]) == a
    assert disj([a, True]) is True
    assert conj([]) is True
    assert disj([]) is False


def test_complementary_literals_collapse() -> None:
    assert conj([a, b, not_a]) is False
    assert disj([a, b, not_a]) is True


def test_absorption() -> None:
    assert conj([a, disj([a, b])]) == a
    assert disj([a, conj([a, b])]) == a
    assert conj([c, disj([a, b])]) == Conj(frozenset({c, Disj(frozenset({a, b}))}))


def test_trivial_temporal_operators_vanish() -> None:
    assert eventually(True) is True
    assert eventually(False) is False
    assert eventually(Eventually(a)) == Eventually(a)
    assert next_(True) is True
    assert next_(False) is False
    assert until(a, True) is True
    assert until(False, b) == b
    assert until(True, b) == Eventually(b)
    assert strong_release(a, False) is False
    assert strong_release(True, b) == b
    assert strong_release(a, True) == Eventually(a)


@pytest.mark.parametrize(
    ("term", "letter", "residual"),
    [
        (a, {"a"}, True),
        (a, set(), False),
        (not_a, set(), True),
        (Next(a), set(), a),
        (Eventually(a), set(), Eventually(a)),
        (Eventually(a), {"a"}, True),
        (Until(a, b), {"a"}, Until(a, b)),
        (Until(a, b), {"b"}, True),
        (Until(a, b), set(), False),
        (StrongRelease(a, b), {"b"}, StrongRelease(a, b)),
        (StrongRelease(a, b), {"a", "b"}, True),
        (StrongRelease(a, b), {"a"}, False),
        (conj([Eventually(a), Eventually(b)]), {"a"}, Eventually(b)),
        (disj([Next(b), Until(a, c)]), {"a"}, disj([b, Until(a, c)])),
    ],
)
def test_progression_rules(term: Term, letter: set[str], residual: Term) -> None:
    assert progress(term, frozenset(letter)) == residual


def test_from_formula_rejects_what_is_not_cosafe_nnf() -> None:
    with pytest.raises(ValueError, match="co-safe"):
        from_formula(Unary(UnaryOp.GLOBALLY, Atom("a")))


@settings(max_examples=300, deadline=None)
@given(COSAFE, WORDS)
def test_the_normal_form_keeps_the_meaning(
    formula: Formula, word: tuple[list[Letter], list[Letter]]
) -> None:
    term = canonical(from_formula(to_nnf(formula)))
    assert holds(to_formula(term), *word) == holds(formula, *word)


@settings(max_examples=300, deadline=None)
@given(COSAFE, st.frozensets(st.sampled_from(DEFAULT_ATOMS)), WORDS)
def test_progression_is_the_meaning_of_the_rest(
    formula: Formula, letter: Letter, rest: tuple[list[Letter], list[Letter]]
) -> None:
    """``s w`` satisfies ``f`` iff ``w`` satisfies ``prog(f, s)``."""
    stem, loop = rest
    residual = progress(from_formula(to_nnf(formula)), letter)
    assert holds(to_formula(residual), stem, loop) == holds(formula, [letter, *stem], loop)


def test_residuals_stay_finite_where_flattening_alone_would_not() -> None:
    """Without the canonical form, ``F a U F b`` progresses into ever deeper nestings."""
    start = until(Eventually(a), Eventually(b))
    seen, frontier = {start}, [start]
    while frontier:
        term = frontier.pop()
        for letter in (frozenset(), frozenset({"a"}), frozenset({"b"}), frozenset({"a", "b"})):
            successor = progress(term, letter)
            if successor not in seen:
                seen.add(successor)
                frontier.append(successor)
        assert len(seen) < 10


def test_canonical_form_drops_contradictory_and_subsumed_clauses() -> None:
    nested = conj([disj([a, b]), disj([not_a, conj([a, c])]), disj([b, c])])
    assert canonical(nested) == disj([conj([a, c]), conj([not_a, b])])
