"""Hypothesis strategies for random LTL formulas, shared by the LTL tests.

``formulas`` draws any formula over the given atoms; ``cosafe_formulas`` draws only co-safe
ones, including some that are co-safe only after pushing negations inward (``!G a``,
``G a -> F b``), so that checks which decide on the negation normal form get exercised.
"""

from __future__ import annotations

from collections.abc import Sequence

from hypothesis import strategies as st

from core.ltl.ast import FALSE, TRUE, Atom, Binary, BinaryOp, Formula, Unary, UnaryOp

DEFAULT_ATOMS = ("a", "b", "c")

Strategy = st.SearchStrategy[Formula]


def formulas(
    atoms: Sequence[str] = DEFAULT_ATOMS,
    max_depth: int = 4,
    *,
    unary: Sequence[UnaryOp] = tuple(UnaryOp),
    binary: Sequence[BinaryOp] = tuple(BinaryOp),
    constants: bool = True,
) -> Strategy:
    """Formulas over ``atoms`` whose operator nesting is at most ``max_depth`` deep."""
    leaves = _leaves(atoms, constants)
    grown = leaves
    for _ in range(max_depth):
        grown = (
            leaves
            | st.builds(Unary, st.sampled_from(unary), grown)
            | st.builds(Binary, st.sampled_from(binary), grown, grown)
        )
    return grown


def cosafe_formulas(
    atoms: Sequence[str] = DEFAULT_ATOMS, max_depth: int = 4, *, constants: bool = True
) -> Strategy:
    """Co-safe formulas over ``atoms`` (at most ``max_depth`` operators deep).

    Built with the duality of co-safe and safe formulas: a negated safe formula is co-safe,
    and so is ``safe -> cosafe``.
    """
    literals = _literals(atoms, constants)
    cosafe, safe = literals, literals
    for _ in range(max_depth):
        cosafe, safe = (
            (
                literals
                | st.builds(Unary, st.sampled_from((UnaryOp.NEXT, UnaryOp.FINALLY)), cosafe)
                | st.builds(Binary, st.sampled_from(_COSAFE_BINARY), cosafe, cosafe)
                | st.builds(_negate, safe)
                | st.builds(_implies, safe, cosafe)
            ),
            (
                literals
                | st.builds(Unary, st.sampled_from((UnaryOp.NEXT, UnaryOp.GLOBALLY)), safe)
                | st.builds(Binary, st.sampled_from(_SAFE_BINARY), safe, safe)
                | st.builds(_negate, cosafe)
                | st.builds(_implies, cosafe, safe)
            ),
        )
    return cosafe


_COSAFE_BINARY = (BinaryOp.AND, BinaryOp.OR, BinaryOp.UNTIL, BinaryOp.STRONG_RELEASE)
_SAFE_BINARY = (BinaryOp.AND, BinaryOp.OR, BinaryOp.RELEASE, BinaryOp.WEAK_UNTIL)


def _leaves(atoms: Sequence[str], constants: bool) -> Strategy:
    leaves = st.sampled_from([Atom(name) for name in atoms])
    return (leaves | st.sampled_from([TRUE, FALSE])) if constants else leaves


def _literals(atoms: Sequence[str], constants: bool) -> Strategy:
    return _leaves(atoms, constants) | st.builds(_negate, st.sampled_from(list(map(Atom, atoms))))


def _negate(formula: Formula) -> Formula:
    return Unary(UnaryOp.NOT, formula)


def _implies(left: Formula, right: Formula) -> Formula:
    return Binary(BinaryOp.IMPLIES, left, right)
