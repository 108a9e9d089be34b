"""Read LTL-NL formulas written in Spot's syntax into :mod:`core.ltl.ast` formulas.

Operators, from the loosest to the tightest binding (as in Spot):

====================  ===========================================  ==============
level                 operators (canonical first, then aliases)    grouping
====================  ===========================================  ==============
implication           ``->`` ``-->`` ``=>`` ``→``; ``<->``         right
                      ``<-->`` ``<=>`` ``↔``
or                    ``|`` ``||`` ``∨``                           left
exclusive or          ``xor`` ``^`` ``⊕``                          left
and                   ``&`` ``&&`` ``∧``                           left
temporal binary       ``U`` ``𝒰``; ``R`` ``V``; ``W``; ``M``       right
prefix                ``!`` ``~`` ``¬``; ``X`` ``○``; ``F`` ``<>``
                      ``◇``; ``G`` ``[]`` ``□``
====================  ===========================================  ==============

Constants are ``true``/``1`` and ``false``/``0``. An atom is an identifier (letters, digits
and ``_``, not starting with a digit) or a double-quoted string in which a backslash takes the
next character literally (``"say \\"hi\\""``). Quoted and bare spellings name the same atom.

Operator letters and identifiers follow Spot, so that every formula Spot prints reads back as
the same tree:

* where an operand is expected, an identifier may not start with ``F``, ``G`` or ``X`` unless a
  digit follows: ``GFa`` is ``G F a`` and ``Foo`` is ``F oo``, but ``F1`` is an atom;
* an identifier may not be exactly ``true``, ``false``, ``xor``, ``U``, ``R``, ``W``, ``M`` or
  ``V``; quote such atoms (``"U"``). Longer words are identifiers: ``Until``, ``trueish``;
* where an operator is expected only operators are read, so ``a Ub`` is ``a U b``, while
  ``aUb`` is the single atom ``aUb`` (Spot reads both the same way).

Deliberate differences from Spot are all rejections of input Spot accepts: ``xor`` is not an
atom; identifiers have no dots (``a.b``; quote it); a quoted atom may not be empty or blank,
since an LTL-NL atom names a sub-task; and operators may nest at most ``MAX_NESTING`` deep.

Errors are :class:`LtlSyntaxError` with the formula, a caret under the problem and, in words,
what could have come there.
"""

from __future__ import annotations

import unicodedata
from functools import cache
from pathlib import Path
from typing import cast

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedToken

from core.errors import UserError
from core.ltl.ast import FALSE, TRUE, Atom, Binary, BinaryOp, Formula, Unary, UnaryOp

_GRAMMAR = Path(__file__).with_name("grammar.lark")

_UNARY = {
    "NOT": UnaryOp.NOT,
    "NEXT": UnaryOp.NEXT,
    "FINALLY": UnaryOp.FINALLY,
    "GLOBALLY": UnaryOp.GLOBALLY,
}

_BINARY = {
    "AND": BinaryOp.AND,
    "OR": BinaryOp.OR,
    "XOR": BinaryOp.XOR,
    "IMPLIES": BinaryOp.IMPLIES,
    "EQUIV": BinaryOp.EQUIV,
    "UNTIL": BinaryOp.UNTIL,
    "RELEASE": BinaryOp.RELEASE,
    "WEAK_UNTIL": BinaryOp.WEAK_UNTIL,
    "STRONG_RELEASE": BinaryOp.STRONG_RELEASE,
}

# What each terminal is called in error messages, in the order they are listed there.
_TERMINAL_WORDS = {
    "IDENTIFIER": "an atom",
    "QUOTED": "an atom",
    "LPAR": "`(`",
    "NOT": "`!`",
    "NEXT": "`X`",
    "FINALLY": "`F`",
    "GLOBALLY": "`G`",
    "TRUE": "`true`",
    "FALSE": "`false`",
    "AND": "`&`",
    "OR": "`|`",
    "XOR": "`xor`",
    "IMPLIES": "`->`",
    "EQUIV": "`<->`",
    "UNTIL": "`U`",
    "RELEASE": "`R`",
    "WEAK_UNTIL": "`W`",
    "STRONG_RELEASE": "`M`",
    "RPAR": "`)`",
    "$END": "the end of the formula",
}

_ATOM_TERMINALS = frozenset({"IDENTIFIER", "QUOTED"})
_OPERAND_TERMINALS = frozenset({"IDENTIFIER", "QUOTED", "LPAR", "TRUE", "FALSE", *_UNARY})

_EXAMPLE = '`F deliver_coke` or `F "deliver the coke to the kitchen"`'

MAX_NESTING = 200
"""How deeply operators may nest in a formula (``a & b & c`` nests 2 deep), so that the
recursive functions over formulas stay far from Python's recursion limit."""


class LtlSyntaxError(UserError):
    """A formula that does not parse.

    ``position`` is the 0-based character offset of the problem in ``text`` (the column, for
    a one-line formula) and ``expected`` names, in words, what could have come there.
    """

    def __init__(
        self, text: str, position: int, expected: tuple[str, ...], explanation: str
    ) -> None:
        column = position - text.rfind("\n", 0, position)
        line = f"line {text.count(chr(10), 0, position) + 1}, " if "\n" in text else ""
        super().__init__(
            f"Syntax error in the LTL formula at {line}column {column}: {explanation}\n"
            f"{_pointer(text, position)}"
        )
        self.text = text
        self.position = position
        self.expected = expected


def parse(text: str) -> Formula:
    """Parse ``text`` into a formula; raise :class:`LtlSyntaxError` if it is not one."""
    if not text.strip():
        raise LtlSyntaxError(
            text,
            0,
            _words(_OPERAND_TERMINALS),
            f"the formula is empty. Write a mission such as {_EXAMPLE}.",
        )
    try:
        # The embedded transformer makes parse() return its result, not a Tree.
        formula, _depth = cast(_Node, _parser().parse(text))
    except UnexpectedToken as error:
        raise _token_error(text, error) from None
    except UnexpectedCharacters as error:
        raise _character_error(text, error) from None
    except _RejectedError as error:
        raise LtlSyntaxError(text, error.position, error.expected, error.explanation) from None
    return formula


class _RejectedError(Exception):
    """A problem found inside the transformer, which does not see the whole text."""

    def __init__(self, position: int, expected: tuple[str, ...], explanation: str) -> None:
        super().__init__(explanation)
        self.position = position
        self.expected = expected
        self.explanation = explanation


# A parsed subformula and how deeply its operators nest (an atom is 0).
_Node = tuple[Formula, int]


@v_args(inline=True)
class _ToAst(Transformer[Token, _Node]):
    """Builds AST nodes while the LALR parser reduces (no parse tree is kept)."""

    def identifier(self, token: Token) -> _Node:
        return Atom(str(token)), 0

    def quoted(self, token: Token) -> _Node:
        name = _unescape(token[1:-1])
        if not name.strip():
            raise _RejectedError(
                _start(token),
                ("an atom",),
                "this quoted atom is empty. Write the sub-task between the quotes, as in"
                ' `F "deliver the coke"`.',
            )
        return Atom(name), 0

    def true(self, _token: Token) -> _Node:
        return TRUE, 0

    def false(self, _token: Token) -> _Node:
        return FALSE, 0

    def unary(self, op: Token, operand: _Node) -> _Node:
        return Unary(_UNARY[op.type], operand[0]), _deeper(op, operand[1])

    def binary(self, left: _Node, op: Token, right: _Node) -> _Node:
        formula = Binary(_BINARY[op.type], left[0], right[0])
        return formula, _deeper(op, max(left[1], right[1]))


def _deeper(op: Token, depth: int) -> int:
    """One more level of nesting under ``op``; beyond ``MAX_NESTING`` the formula is refused."""
    if depth >= MAX_NESTING:
        raise _RejectedError(
            _start(op),
            (),
            f"operators nest more than {MAX_NESTING} deep here. Missions this deep are not"
            " supported (the planner works recursively on formulas); split long chains with"
            " parentheses, as in `(a & b) & (c & d)`.",
        )
    return depth + 1


@cache
def _parser() -> Lark:
    """The LALR parser, built once on first use (about 50 ms) and shared afterwards."""
    return Lark(
        _GRAMMAR.read_text(encoding="utf-8"),
        parser="lalr",
        lexer="contextual",
        transformer=_ToAst(),
        propagate_positions=False,
    )


def _unescape(body: str) -> str:
    """Undo the quoting: a backslash takes the next character literally (as in Spot)."""
    chars: list[str] = []
    escaped = False
    for char in body:
        if escaped or char != "\\":
            chars.append(char)
            escaped = False
        else:
            escaped = True
    return "".join(chars)


def _start(token: Token) -> int:
    return token.start_pos if token.start_pos is not None else 0


def _accepted(text: str, position: int) -> frozenset[str]:
    """The terminals that could come at ``position``, right after ``text[:position]``.

    Asked of a fresh parser fed only that prefix: at the point of failure lark has already
    reduced on the bad token and would offer fewer choices (only `)` after `(a & b`).
    """
    interactive = _parser().parse_interactive(text[:position])
    interactive.exhaust_lexer()
    accepts: set[str] = interactive.accepts()  # type: ignore[no-untyped-call]  # lark lacks a hint
    return frozenset(accepts)


def _words(terminals: frozenset[str]) -> tuple[str, ...]:
    """Human names of ``terminals``, deduplicated, in the fixed order of ``_TERMINAL_WORDS``."""
    words = (word for name, word in _TERMINAL_WORDS.items() if name in terminals)
    return tuple(dict.fromkeys(words))


def _either(words: tuple[str, ...]) -> str:
    if len(words) == 1:
        return words[0]
    return f"{', '.join(words[:-1])} or {words[-1]}"


def _token_error(text: str, error: UnexpectedToken) -> LtlSyntaxError:
    token: Token = error.token
    position = len(text.rstrip()) if token.type == "$END" else _start(token)
    accepted = _accepted(text, position)
    expected = _words(accepted)
    if token.type == "$END":
        hint = " Add the missing `)`." if "RPAR" in accepted else ""
        return LtlSyntaxError(
            text,
            position,
            expected,
            f"the formula ends where {_either(expected)} was expected.{hint}",
        )
    hint = ""
    if token.type in _OPERAND_TERMINALS and not accepted & _OPERAND_TERMINALS:
        hint = (
            " Join the parts with an operator such as `&` or `U`, and put an atom that"
            ' contains spaces in double quotes ("deliver the coke").'
        )
    elif token.value.isalpha() and accepted & _ATOM_TERMINALS:
        hint = f' `{token.value}` is a keyword; write "{token.value}" to use it as an atom.'
    elif token.type == "RPAR" and "$END" in accepted:
        hint = " This `)` has no matching `(`."
    return LtlSyntaxError(
        text,
        position,
        expected,
        f"found {_describe(token)} where {_either(expected)} was expected.{hint}",
    )


def _character_error(text: str, error: UnexpectedCharacters) -> LtlSyntaxError:
    position = error.pos_in_stream or 0
    if error.char == '"':
        return LtlSyntaxError(
            text,
            position,
            ('`"`',),
            'this quoted atom is never closed. Add the closing `"` (inside an atom,'
            ' write `\\"` for a quote and `\\\\` for a backslash).',
        )
    expected = _words(_accepted(text, position))
    return LtlSyntaxError(
        text,
        position,
        expected,
        f"`{error.char}` is not part of the formula syntax here; {_either(expected)} was"
        " expected. Atoms are identifiers (letters, digits and `_`) or double-quoted text,"
        f" as in {_EXAMPLE}.",
    )


def _describe(token: Token) -> str:
    if token.type in _ATOM_TERMINALS:
        return f"the atom {token.value}" if token.type == "QUOTED" else f"the atom `{token}`"
    return f"`{token.value}`"


def _pointer(text: str, position: int) -> str:
    """The line of ``text`` that holds ``position``, with a caret under that character.

    The padding repeats tabs and counts East Asian wide characters as two cells and combining
    marks as none, so the caret lines up in a terminal.
    """
    start = text.rfind("\n", 0, position) + 1
    end = text.find("\n", position)
    line = text[start : len(text) if end < 0 else end]
    pad = "".join("\t" if char == "\t" else " " * _cells(char) for char in text[start:position])
    return f"    {line}\n    {pad}^"


def _cells(char: str) -> int:
    if unicodedata.combining(char):
        return 0
    return 2 if unicodedata.east_asian_width(char) in ("W", "F") else 1
