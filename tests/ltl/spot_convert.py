"""Convert between our formulas and Spot's, for cross-checks against Spot (test-only, GPL).

``to_spot`` builds through Spot's own constructors, so the result gets the same trivial
rewrites Spot applies while parsing (``!!a`` is ``a``, ``&`` is flattened and sorted, ...):
``to_spot(parse(s)) == spot.formula(s)`` says both parsers read ``s`` alike. ``from_spot``
maps Spot's n-ary ``&``/``|`` to left-nested binary nodes in Spot's operand order, which is
how our parser reads the string Spot prints for the formula.
"""

from __future__ import annotations

from typing import Any

import spot

from core.ltl.ast import FALSE, TRUE, Atom, Binary, BinaryOp, Formula, Unary, UnaryOp

_UNARY_TO_SPOT = {
    UnaryOp.NOT: spot.formula.Not,
    UnaryOp.NEXT: spot.formula.X,
    UnaryOp.FINALLY: spot.formula.F,
    UnaryOp.GLOBALLY: spot.formula.G,
}
_BINARY_TO_SPOT = {
    BinaryOp.XOR: spot.formula.Xor,
    BinaryOp.IMPLIES: spot.formula.Implies,
    BinaryOp.EQUIV: spot.formula.Equiv,
    BinaryOp.UNTIL: spot.formula.U,
    BinaryOp.RELEASE: spot.formula.R,
    BinaryOp.WEAK_UNTIL: spot.formula.W,
    BinaryOp.STRONG_RELEASE: spot.formula.M,
}
_UNARY_FROM_SPOT = {
    spot.op_Not: UnaryOp.NOT,
    spot.op_X: UnaryOp.NEXT,
    spot.op_F: UnaryOp.FINALLY,
    spot.op_G: UnaryOp.GLOBALLY,
}
_BINARY_FROM_SPOT = {
    spot.op_Xor: BinaryOp.XOR,
    spot.op_Implies: BinaryOp.IMPLIES,
    spot.op_Equiv: BinaryOp.EQUIV,
    spot.op_U: BinaryOp.UNTIL,
    spot.op_R: BinaryOp.RELEASE,
    spot.op_W: BinaryOp.WEAK_UNTIL,
    spot.op_M: BinaryOp.STRONG_RELEASE,
}
_NARY_FROM_SPOT = {spot.op_And: BinaryOp.AND, spot.op_Or: BinaryOp.OR}


def to_spot(formula: Formula) -> Any:
    """The Spot formula for ``formula``, built with Spot's constructors."""
    match formula:
        case Atom(name):
            return spot.formula.ap(name)
        case Unary(op, operand):
            return _UNARY_TO_SPOT[op](to_spot(operand))
        case Binary(BinaryOp.AND, left, right):
            return spot.formula.And([to_spot(left), to_spot(right)])
        case Binary(BinaryOp.OR, left, right):
            return spot.formula.Or([to_spot(left), to_spot(right)])
        case Binary(op, left, right):
            return _BINARY_TO_SPOT[op](to_spot(left), to_spot(right))
        case _:
            return spot.formula.tt() if formula == TRUE else spot.formula.ff()


def from_spot(formula: Any) -> Formula:
    """Our formula for a Spot LTL formula (n-ary ``&``/``|`` nest to the left)."""
    kind = formula.kind()
    children = [from_spot(child) for child in formula]
    if kind == spot.op_tt:
        return TRUE
    if kind == spot.op_ff:
        return FALSE
    if kind == spot.op_ap:
        return Atom(formula.ap_name())
    if kind in _UNARY_FROM_SPOT:
        return Unary(_UNARY_FROM_SPOT[kind], children[0])
    if kind in _BINARY_FROM_SPOT:
        return Binary(_BINARY_FROM_SPOT[kind], children[0], children[1])
    if kind in _NARY_FROM_SPOT:
        nested = children[0]
        for child in children[1:]:
            nested = Binary(_NARY_FROM_SPOT[kind], nested, child)
        return nested
    raise ValueError(f"not an LTL operator we model: {formula.kindstr()} in {formula}")
