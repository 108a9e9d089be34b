"""Print formulas in Spot's syntax, parenthesised the way Spot prints them.

The output is valid input both for :func:`core.ltl.parser.parse` (``parse(to_string(f)) == f``
for every formula) and for Spot. A binary operand of a binary operator is always in
parentheses, so a reader never needs the precedence table (``F a & (!a U b)``, not
``F a & !a U b``), except along a left chain of one associative operator (``a & b & c``).
Binary operators are spaced (``a U b``); the letter operators ``X``, ``F`` and ``G`` are
followed by a space (``G F a``) and ``!`` is not (``!a``). An atom is printed bare when it is a
plain identifier and in double quotes otherwise, with ``"`` and ``\\`` escaped by a backslash.
"""

from __future__ import annotations

import re

from core.ltl.ast import Atom, Binary, BinaryOp, Const, Formula, Unary, UnaryOp

# The operators that group to the left, whose left chains print without parentheses.
_CHAINING = frozenset({BinaryOp.AND, BinaryOp.OR, BinaryOp.XOR})

# Bare atoms: identifiers that neither parser reads differently. Names starting with F, G or
# X are quoted even where a digit follows, as Spot prints them; true and false are keywords
# in any letter case.
_PLAIN_ATOM = re.compile(r"[A-EH-WYZa-z_][A-Za-z0-9_]*")
_KEYWORDS = frozenset({"true", "false", "xor", "U", "R", "W", "M", "V"})


def to_string(formula: Formula) -> str:
    """``formula`` in Spot's syntax, binary operands of binary operators parenthesised."""
    match formula:
        case Const(value):
            return "true" if value else "false"
        case Atom(name):
            return atom_to_string(name)
        case Unary(op, operand):
            text = _wrap(operand, isinstance(operand, Binary))
            return f"!{text}" if op is UnaryOp.NOT else f"{op.value} {text}"
        case Binary(op, left, right):
            chained = isinstance(left, Binary) and left.op is op and op in _CHAINING
            left_text = _wrap(left, isinstance(left, Binary) and not chained)
            right_text = _wrap(right, isinstance(right, Binary))
            return f"{left_text} {op.value} {right_text}"


def atom_to_string(name: str) -> str:
    """The atom ``name`` as written in a formula: bare if it is a plain identifier, else quoted."""
    if _PLAIN_ATOM.fullmatch(name) and name not in _KEYWORDS and name.lower() not in _KEYWORDS:
        return name
    escaped = name.replace("\\", "\\\\").replace('"', '\\"')
    return f'"{escaped}"'


def _wrap(formula: Formula, parenthesise: bool) -> str:
    text = to_string(formula)
    return f"({text})" if parenthesise else text
