"""A tiny reference evaluator of LTL on lasso words ``prefix · loop^ω``, for semantic tests.

It is written from the textbook definitions and shares no code with ``core``: ``U`` is the
least and ``R`` the greatest fixpoint of its one-step unfolding, computed over the positions
of the lasso, where the position after the last one is the start of the loop.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from hypothesis import strategies as st

from core.ltl.ast import Atom, Binary, BinaryOp, Const, Formula, Unary, UnaryOp

Letter = frozenset[str]


def holds(formula: Formula, prefix: Sequence[Letter], loop: Sequence[Letter]) -> bool:
    """Whether ``prefix`` followed by ``loop`` repeated forever satisfies ``formula``."""
    if not loop:
        raise ValueError("the loop of a lasso word must not be empty")
    word = [*prefix, *loop]
    after = [*range(1, len(word)), len(prefix)]
    return _values(formula, word, after)[0]


def lassos(
    atoms: Sequence[str], max_length: int = 4
) -> st.SearchStrategy[tuple[list[Letter], list[Letter]]]:
    """Random lasso words over ``atoms``: (prefix, non-empty loop)."""
    letters = st.frozensets(st.sampled_from(list(atoms)))
    return st.tuples(
        st.lists(letters, max_size=max_length), st.lists(letters, min_size=1, max_size=max_length)
    )


def _values(formula: Formula, word: list[Letter], after: list[int]) -> list[bool]:
    n = len(word)
    match formula:
        case Const(value):
            return [value] * n
        case Atom(name):
            return [name in letter for letter in word]
        case Unary(op, operand):
            sub = _values(operand, word, after)
            if op is UnaryOp.NOT:
                return [not value for value in sub]
            if op is UnaryOp.NEXT:
                return [sub[after[i]] for i in range(n)]
            if op is UnaryOp.FINALLY:
                return _fixpoint(after, False, lambda i, rest: sub[i] or rest)
            return _fixpoint(after, True, lambda i, rest: sub[i] and rest)
        case Binary(op, left, right):
            x, y = _values(left, word, after), _values(right, word, after)
            steps: dict[BinaryOp, Callable[[int, bool], bool]] = {
                BinaryOp.UNTIL: lambda i, rest: y[i] or (x[i] and rest),
                BinaryOp.WEAK_UNTIL: lambda i, rest: y[i] or (x[i] and rest),
                BinaryOp.RELEASE: lambda i, rest: y[i] and (x[i] or rest),
                BinaryOp.STRONG_RELEASE: lambda i, rest: y[i] and (x[i] or rest),
            }
            if op in steps:
                least = op in (BinaryOp.UNTIL, BinaryOp.STRONG_RELEASE)
                return _fixpoint(after, not least, steps[op])
            pointwise = {
                BinaryOp.AND: lambda p, q: p and q,
                BinaryOp.OR: lambda p, q: p or q,
                BinaryOp.XOR: lambda p, q: p != q,
                BinaryOp.IMPLIES: lambda p, q: (not p) or q,
                BinaryOp.EQUIV: lambda p, q: p == q,
            }[op]
            return [pointwise(p, q) for p, q in zip(x, y, strict=True)]
    raise TypeError(formula)


def _fixpoint(after: list[int], start: bool, step: Callable[[int, bool], bool]) -> list[bool]:
    """Iterate ``value[i] = step(i, value[after[i]])`` from all-``start`` until stable."""
    values = [start] * len(after)
    changed = True
    while changed:
        changed = False
        for i in reversed(range(len(after))):
            new = step(i, values[after[i]])
            if new != values[i]:
                values[i], changed = new, True
    return values
