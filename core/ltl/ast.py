"""The immutable abstract syntax of LTL formulas.

Formulas are frozen, hashable dataclasses so they can key dictionaries (formula progression
uses them as automaton states) and compare structurally. Binary operators are kept binary:
``a & b & c`` is ``(a & b) & c``; the printer prints it back without parentheses.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class UnaryOp(Enum):
    """Unary operators, valued by their canonical (Spot) spelling."""

    NOT = "!"
    NEXT = "X"
    FINALLY = "F"
    GLOBALLY = "G"


class BinaryOp(Enum):
    """Binary operators, valued by their canonical (Spot) spelling."""

    AND = "&"
    OR = "|"
    XOR = "xor"
    IMPLIES = "->"
    EQUIV = "<->"
    UNTIL = "U"
    RELEASE = "R"
    WEAK_UNTIL = "W"
    STRONG_RELEASE = "M"


@dataclass(frozen=True, slots=True)
class Const:
    """``true`` or ``false``."""

    value: bool


@dataclass(frozen=True, slots=True)
class Atom:
    """An atomic proposition: an identifier (``pi_1``) or a natural-language sub-task.

    The name is stored without quotes; whether it was written quoted is syntax only, so
    ``"pi_1"`` and ``pi_1`` are the same atom.
    """

    name: str


@dataclass(frozen=True, slots=True)
class Unary:
    """``op operand``."""

    op: UnaryOp
    operand: Formula


@dataclass(frozen=True, slots=True)
class Binary:
    """``left op right``."""

    op: BinaryOp
    left: Formula
    right: Formula


Formula = Const | Atom | Unary | Binary

TRUE = Const(True)
FALSE = Const(False)


def atoms(formula: Formula) -> frozenset[str]:
    """The names of the atoms that occur in ``formula``."""
    match formula:
        case Atom(name):
            return frozenset((name,))
        case Const():
            return frozenset()
        case Unary(_, operand):
            return atoms(operand)
        case Binary(_, left, right):
            return atoms(left) | atoms(right)
