"""Negation normal form and the co-safe check for missions.

A mission must be co-safe: every run that satisfies it does so after a finite prefix, so the
robot can complete it in finite time and the planner can use a finite automaton. We use the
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


class NotCoSafeError(UserError):
    """A formula that is not (syntactically) co-safe.

    ``subformula`` is the first offending subformula as written; ``negated`` says whether it
    stands negated there (``cause`` says why, in words), and ``nnf`` is what it means once
    negations are pushed in (``G !a`` for a negated ``F a``).
    """

    def __init__(self, subformula: Formula, negated: bool, cause: str) -> None:
        nnf = _nnf(subformula, negated)
        written = f"the subformula `{to_string(subformula)}`"
        what = (
            f"{written} stands {cause}; negated, it means `{to_string(nnf)}`, which {_why(nnf)}"
            if negated
            else f"{written} {_why(nnf)}"
        )
        super().__init__(
            f"The mission is not co-safe: {what} A mission must be satisfiable by a finite"
            " prefix of the robot's run, so that it can be completed in finite time; after"
            " pushing negations inward, only atoms, negated atoms, `true`, `false`, `&`, `|`,"
            f" `X`, `F`, `U` and `M` may remain. {_fix(nnf)}"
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
    """
    return _nnf(formula, negated=False)


def check_cosafe(formula: Formula) -> None:
    """Raise :class:`NotCoSafeError` naming the first subformula that is not co-safe."""
    violation = _violation(formula, negated=False)
    if violation is not None:
        raise NotCoSafeError(*violation)


def is_cosafe(formula: Formula) -> bool:
    """Whether ``formula`` is in the syntactic co-safe fragment (decided on its NNF)."""
    return _violation(formula, negated=False) is None


def _nnf(formula: Formula, negated: bool) -> Formula:
    """The NNF of ``formula``, or of its negation when ``negated``."""
    match formula:
        case Const(value):
            return Const(value != negated)
        case Atom():
            return Unary(UnaryOp.NOT, formula) if negated else formula
        case Unary(UnaryOp.NOT, operand):
            return _nnf(operand, not negated)
        case Unary(op, operand):
            return Unary(_DUAL_UNARY[op] if negated else op, _nnf(operand, negated))
        case Binary(BinaryOp.IMPLIES, left, right):
            return _nnf(Binary(BinaryOp.OR, Unary(UnaryOp.NOT, left), right), negated)
        case Binary(BinaryOp.EQUIV | BinaryOp.XOR as op, left, right):
            differ = (op is BinaryOp.XOR) != negated
            return _expand_equivalence(left, right, differ)
        case Binary(op, left, right):
            return Binary(
                _DUAL_BINARY[op] if negated else op, _nnf(left, negated), _nnf(right, negated)
            )


def _expand_equivalence(left: Formula, right: Formula, differ: bool) -> Formula:
    """``(l & !r) | (!l & r)`` when the sides must differ, else ``(l & r) | (!l & !r)``."""
    return Binary(
        BinaryOp.OR,
        Binary(BinaryOp.AND, _nnf(left, False), _nnf(right, differ)),
        Binary(BinaryOp.AND, _nnf(left, True), _nnf(right, not differ)),
    )


def _violation(formula: Formula, negated: bool, cause: str = "") -> _Violation | None:
    """The first (pre-order) subformula whose NNF operator is not co-safe.

    ``cause`` says, in words, what last negated the current subformula.
    """
    match formula:
        case Const() | Atom():
            return None
        case Unary(UnaryOp.NOT, operand):
            return _violation(operand, not negated, "under `!`")
        case Unary(op, operand):
            if (_DUAL_UNARY[op] if negated else op) not in _COSAFE_UNARY:
                return formula, negated, cause
            return _violation(operand, negated, cause)
        case Binary(BinaryOp.IMPLIES, left, right):
            return _violation(left, not negated, "on the left of `->`, which negates it") or (
                _violation(right, negated, cause)
            )
        case Binary(op, left, right) if op in _SIDES_IN_BOTH_POLARITIES:
            both = f"on a side of `{op.value}`, which needs it both as written and negated"
            return (
                _violation(left, False, both)
                or _violation(left, True, both)
                or _violation(right, False, both)
                or _violation(right, True, both)
            )
        case Binary(op, left, right):
            if (_DUAL_BINARY[op] if negated else op) not in _COSAFE_BINARY:
                return formula, negated, cause
            return _violation(left, negated, cause) or _violation(right, negated, cause)


def _why(nnf: Formula) -> str:
    match nnf:
        case Unary(UnaryOp.GLOBALLY, operand):
            return f"requires `{to_string(operand)}` at every step forever."
        case Binary(BinaryOp.RELEASE, left, right):
            return f"requires `{to_string(right)}` forever if `{to_string(left)}` never happens."
        case Binary(BinaryOp.WEAK_UNTIL, left, _):
            return f"is also satisfied by `{to_string(left)}` holding forever."
    return "cannot be settled by a finite prefix."


def _fix(nnf: Formula) -> str:
    match nnf:
        case Unary(UnaryOp.GLOBALLY, operand):
            until = Binary(BinaryOp.UNTIL, operand, Atom("goal"))
            return (
                f"Use F or U instead of G: `{to_string(until)}` keeps it only until `goal` holds,"
                f" and `{to_string(Unary(UnaryOp.FINALLY, operand))}` asks for it once."
            )
        case Binary(BinaryOp.RELEASE, left, right):
            strong = Binary(BinaryOp.STRONG_RELEASE, left, right)
            return f"Use M instead of R: `{to_string(strong)}` also requires the release."
        case Binary(BinaryOp.WEAK_UNTIL, left, right):
            strong = Binary(BinaryOp.UNTIL, left, right)
            return (
                f"Use U instead of W: `{to_string(strong)}` also requires"
                f" `{to_string(right)}` to happen."
            )
    return "Rewrite it with F or U instead of G, R or W."
