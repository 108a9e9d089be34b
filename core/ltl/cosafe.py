"""Negation normal form and the co-safe check for missions.

A mission must be co-safe: every run that satisfies it has a finite prefix after which any
continuation satisfies it, so the robot can complete it in finite time and the planner can
use a finite automaton. We use the
syntactic fragment: once negations are pushed down to the atoms (``->``, ``<->`` and ``xor``
expanded), only atoms, negated atoms, ``true``, ``false``, ``&``, ``|``, ``X``, ``F``, ``U``
and ``M`` may remain.

The check decides on the negation normal form without building it: it walks the formula as
written, tracking whether each subformula stands under an odd number of negations (the left
side of ``->`` counts as negated, the sides of ``<->`` and ``xor`` as both), so that it can
name the offending subformula the way the user wrote it.
"""

from __future__ import annotations

from core.errors import UserError
from core.ltl.ast import Atom, Binary, BinaryOp, Const, Formula, Unary, UnaryOp
from core.ltl.printer import to_string

_DUAL_UNARY = {
    UnaryOp.NEXT: UnaryOp.NEXT,
    UnaryOp.FINALLY: UnaryOp.GLOBALLY,
    UnaryOp.GLOBALLY: UnaryOp.FINALLY,
}
_DUAL_BINARY = {
    BinaryOp.AND: BinaryOp.OR,
    BinaryOp.OR: BinaryOp.AND,
    BinaryOp.UNTIL: BinaryOp.RELEASE,
    BinaryOp.RELEASE: BinaryOp.UNTIL,
    BinaryOp.WEAK_UNTIL: BinaryOp.STRONG_RELEASE,
    BinaryOp.STRONG_RELEASE: BinaryOp.WEAK_UNTIL,
}
_COSAFE_UNARY = frozenset({UnaryOp.NEXT, UnaryOp.FINALLY})
_COSAFE_BINARY = frozenset({BinaryOp.AND, BinaryOp.OR, BinaryOp.UNTIL, BinaryOp.STRONG_RELEASE})
_SIDES_IN_BOTH_POLARITIES = frozenset({BinaryOp.EQUIV, BinaryOp.XOR})

# An offending subformula as written, whether it stands negated, and what negated it.
_Violation = tuple[Formula, bool, str]

# Beyond this many nodes, error messages describe the NNF instead of printing it.
_SHOWN_NODES = 60


class NotCoSafeError(UserError):
    """A formula that is not (syntactically) co-safe.

    ``subformula`` is the first offending subformula as written; ``negated`` says whether it
    stands negated there (``cause`` says why, in words), and ``nnf`` is what it means once
    negations are pushed in (``G !a`` for a negated ``F a``).
    """

    def __init__(self, subformula: Formula, negated: bool, cause: str) -> None:
        nnf = _nnf(subformula, negated, {})
        # Explain with the user's own words unless only the negated form shows the problem.
        explained = nnf if negated else subformula
        shown = _tree_size(explained, {}) <= _SHOWN_NODES
        written = f"the subformula `{to_string(subformula)}`"
        meaning = f"`{to_string(nnf)}`" if shown else "a formula too long to show here"
        why = _why(explained, shown)
        what = (
            f"{written} stands {cause}; negated, it means {meaning}, which {why}"
            if negated
            else f"{written} {why}"
        )
        super().__init__(
            f"The mission is not co-safe: {what} A mission must be satisfiable by a finite"
            " prefix of the robot's run, so that it can be completed in finite time; after"
            " pushing negations inward, only atoms, negated atoms, `true`, `false`, `&`, `|`,"
            f" `X`, `F`, `U` and `M` may remain. {_fix(explained, shown)}"
        )
        self.subformula = subformula
        self.negated = negated
        self.cause = cause
        self.nnf = nnf


def to_nnf(formula: Formula) -> Formula:
    """``formula`` in negation normal form: ``!`` only on atoms; ``->``, ``<->``, ``xor`` gone.

    Equivalences used: ``!(a U b) = !a R !b``, ``!(a W b) = !a M !b`` (and their duals),
    ``!X a = X !a``, ``!F a = G !a``, ``!G a = F !a``, De Morgan for ``&``/``|``,
    ``a -> b = !a | b``, ``a <-> b = (a & b) | (!a & !b)``, ``a xor b = (a & !b) | (!a & b)``.
    Expanding ``<->`` and ``xor`` repeats both sides, so the result shares those subformulas
    (it is built in linear time) but, written out, can be exponentially longer than the input.
    """
    return _nnf(formula, False, {})


def check_cosafe(formula: Formula) -> None:
    """Raise :class:`NotCoSafeError` naming the first subformula that is not co-safe."""
    violation = _violation(formula, False, "", set())
    if violation is not None:
        raise NotCoSafeError(*violation)


def is_cosafe(formula: Formula) -> bool:
    """Whether ``formula`` is in the syntactic co-safe fragment (decided on its NNF)."""
    return _violation(formula, False, "", set()) is None


# Memo keys: a subformula of the formula being processed (alive throughout) and a polarity.
_Key = tuple[int, bool]


def _nnf(formula: Formula, negated: bool, memo: dict[_Key, Formula]) -> Formula:
    """The NNF of ``formula``, or of its negation when ``negated``; ``memo`` shares results."""
    key = (id(formula), negated)
    if key in memo:
        return memo[key]
    result: Formula
    match formula:
        case Const(value):
            result = Const(value != negated)
        case Atom():
            result = Unary(UnaryOp.NOT, formula) if negated else formula
        case Unary(UnaryOp.NOT, operand):
            result = _nnf(operand, not negated, memo)
        case Unary(op, operand):
            result = Unary(_DUAL_UNARY[op] if negated else op, _nnf(operand, negated, memo))
        case Binary(BinaryOp.IMPLIES, left, right):
            result = Binary(
                BinaryOp.AND if negated else BinaryOp.OR,
                _nnf(left, not negated, memo),
                _nnf(right, negated, memo),
            )
        case Binary(BinaryOp.EQUIV | BinaryOp.XOR as op, left, right):
            # (l & !r) | (!l & r) when the sides must differ, else (l & r) | (!l & !r).
            differ = (op is BinaryOp.XOR) != negated
            result = Binary(
                BinaryOp.OR,
                Binary(BinaryOp.AND, _nnf(left, False, memo), _nnf(right, differ, memo)),
                Binary(BinaryOp.AND, _nnf(left, True, memo), _nnf(right, not differ, memo)),
            )
        case Binary(op, left, right):
            result = Binary(
                _DUAL_BINARY[op] if negated else op,
                _nnf(left, negated, memo),
                _nnf(right, negated, memo),
            )
    memo[key] = result
    return result


def _violation(formula: Formula, negated: bool, cause: str, clean: set[_Key]) -> _Violation | None:
    """The first (pre-order) subformula whose NNF operator is not co-safe.

    ``cause`` says, in words, what last negated the current subformula. ``clean`` holds the
    (subformula, polarity) pairs already found fine, so that the sides of nested ``<->``,
    which are visited in both polarities, cost linear rather than exponential time; a
    violation ends the search, so only clean results need remembering.
    """
    key = (id(formula), negated)
    if key in clean:
        return None
    found: _Violation | None = None
    match formula:
        case Const() | Atom():
            pass
        case Unary(UnaryOp.NOT, operand):
            found = _violation(operand, not negated, "under `!`", clean)
        case Unary(op, operand):
            if (_DUAL_UNARY[op] if negated else op) not in _COSAFE_UNARY:
                return formula, negated, cause
            found = _violation(operand, negated, cause, clean)
        case Binary(BinaryOp.IMPLIES, left, right):
            found = _violation(left, not negated, "on the left of `->`, which negates it", clean)
            found = found or _violation(right, negated, cause, clean)
        case Binary(op, left, right) if op in _SIDES_IN_BOTH_POLARITIES:
            both = f"on a side of `{op.value}`, which needs it both as written and negated"
            found = (
                _violation(left, False, both, clean)
                or _violation(left, True, both, clean)
                or _violation(right, False, both, clean)
                or _violation(right, True, both, clean)
            )
        case Binary(op, left, right):
            if (_DUAL_BINARY[op] if negated else op) not in _COSAFE_BINARY:
                return formula, negated, cause
            found = _violation(left, negated, cause, clean)
            found = found or _violation(right, negated, cause, clean)
    if found is None:
        clean.add(key)
    return found


def _tree_size(formula: Formula, memo: dict[int, int]) -> int:
    """How many nodes ``formula`` has when written out (shared subformulas count each time)."""
    if id(formula) not in memo:
        match formula:
            case Unary(_, operand):
                memo[id(formula)] = 1 + _tree_size(operand, memo)
            case Binary(_, left, right):
                memo[id(formula)] = 1 + _tree_size(left, memo) + _tree_size(right, memo)
            case _:
                memo[id(formula)] = 1
    return memo[id(formula)]


def _why(formula: Formula, shown: bool) -> str:
    """Why ``formula`` (G, R or W at the top) is not co-safe, naming its operands if ``shown``."""
    match formula:
        case Unary(UnaryOp.GLOBALLY, operand):
            what = f"`{to_string(operand)}`" if shown else "its operand"
            return f"requires {what} at every step forever."
        case Binary(BinaryOp.RELEASE, left, right) if shown:
            return f"requires `{to_string(right)}` forever if `{to_string(left)}` never happens."
        case Binary(BinaryOp.WEAK_UNTIL, left, _) if shown:
            return f"is also satisfied by `{to_string(left)}` holding forever."
    return "cannot be settled by a finite prefix."


def _fix(formula: Formula, shown: bool) -> str:
    """What to write instead of ``formula``."""
    match formula:
        case Unary(UnaryOp.GLOBALLY, operand) if shown:
            until = Binary(BinaryOp.UNTIL, operand, Atom("goal"))
            return (
                f"Use F or U instead of G: `{to_string(until)}` keeps it only until `goal` holds,"
                f" and `{to_string(Unary(UnaryOp.FINALLY, operand))}` asks for it once."
            )
        case Binary(BinaryOp.RELEASE, left, right) if shown:
            strong = Binary(BinaryOp.STRONG_RELEASE, left, right)
            return f"Use M instead of R: `{to_string(strong)}` also requires the release."
        case Binary(BinaryOp.WEAK_UNTIL, left, right) if shown:
            strong = Binary(BinaryOp.UNTIL, left, right)
            return (
                f"Use U instead of W: `{to_string(strong)}` also requires"
                f" `{to_string(right)}` to happen."
            )
    return "Rewrite it with F or U instead of G, R or W."
