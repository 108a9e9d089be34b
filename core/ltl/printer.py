"""Print formulas in Spot's syntax with the fewest parentheses that read back the same tree.

The output is valid input both for :func:`core.ltl.parser.parse` (``parse(to_string(f)) == f``
for every formula) and for Spot. Binary operators are spaced (``a U b``); the letter operators
``X``, ``F`` and ``G`` are followed by a space (``G F a``) and ``!`` is not (``!a``). An atom is
printed bare when it is a plain identifier and in double quotes otherwise, with ``"`` and
``\\`` escaped by a backslash.
"""

from __future__ import annotations

import re

from core.ltl.ast import Atom, Binary, BinaryOp, Const, Formula, Unary, UnaryOp

# Binding strength of each binary operator (higher binds tighter) and whether it groups to
# the right; prefix operators bind tighter than all of them, operands tightest.
_LEVEL = {
    BinaryOp.IMPLIES: 1,
    BinaryOp.EQUIV: 1,
    BinaryOp.OR: 2,
    BinaryOp.XOR: 3,
    BinaryOp.AND: 4,
    BinaryOp.UNTIL: 5,
    BinaryOp.RELEASE: 5,
    BinaryOp.WEAK_UNTIL: 5,
    BinaryOp.STRONG_RELEASE: 5,
}
_RIGHT_GROUPING = frozenset(op for op, level in _LEVEL.items() if level in (1, 5))
_PREFIX_LEVEL = 6
_OPERAND_LEVEL = 7

# Bare atoms: identifiers that neither parser reads differently. Names starting with F, G or
# X are quoted even where a digit follows, as Spot prints them.
_PLAIN_ATOM = re.compile(r"[A-EH-WYZa-z_][A-Za-z0-9_]*")
_KEYWORDS = frozenset({"true", "false", "xor", "U", "R", "W", "M", "V"})


def to_string(formula: Formula) -> str:
    """``formula`` in Spot's syntax with minimal parentheses."""
    match formula:
        case Const(value):
            return "true" if value else "false"
        case Atom(name):
            return atom_to_string(name)
        case Unary(op, operand):
            text = _wrap(operand, _level(operand) < _PREFIX_LEVEL)
            return f"!{text}" if op is UnaryOp.NOT else f"{op.value} {text}"
        case Binary(op, left, right):
            level = _LEVEL[op]
            right_grouping = op in _RIGHT_GROUPING
            left_text = _wrap(left, _level(left) < level + right_grouping)
            right_text = _wrap(right, _level(right) < level + (not right_grouping))
            return f"{left_text} {op.value} {right_text}"


def atom_to_string(name: str) -> str:
    """The atom ``name`` as written in a formula: bare if it is a plain identifier, else quoted."""
    if _PLAIN_ATOM.fullmatch(name) and name not in _KEYWORDS:
        return name
    escaped = name.replace("\\", "\\\\").replace('"', '\\"')
    return f'"{escaped}"'


def _level(formula: Formula) -> int:
    match formula:
        case Binary(op):
            return _LEVEL[op]
        case Unary():
            return _PREFIX_LEVEL
        case _:
            return _OPERAND_LEVEL


def _wrap(formula: Formula, parenthesise: bool) -> str:
    text = to_string(formula)
    return f"({text})" if parenthesise else text
