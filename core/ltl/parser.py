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

Constants are ``true``/``1`` and ``false``/``0`` (the words in any letter case, as in Spot).
An atom is an identifier (letters, digits and ``_``, not starting with a digit) or a
double-quoted string in which a backslash takes the next character literally
(``"say \\"hi\\""``). Quoted and bare spellings name the same atom.

Operator letters and identifiers follow Spot, so that every formula Spot prints reads back as
the same tree:

* where an operand is expected, an identifier may not start with ``F``, ``G`` or ``X`` unless a
  digit follows: ``GFa`` is ``G F a`` and ``Foo`` is ``F oo``, but ``F1`` is an atom;
* an identifier may not be exactly ``true``, ``false`` (in any case), ``xor``, ``U``, ``R``,
  ``W``, ``M`` or ``V``; quote such atoms (``"U"``). Longer words are identifiers: ``Until``,
  ``trueish``;
* where an operator is expected only operators are read, so ``a Ub`` is ``a U b``, while
  ``aUb`` is the single atom ``aUb`` (Spot reads both the same way).

Identifiers are ASCII, as in Spot and as scenario files name predicates: ``café`` must be
quoted (``"café"``); quoted atoms may hold any printable text.

Deliberate differences from Spot are all rejections of input Spot accepts: ``xor`` is not an
atom; identifiers have no dots (``a.b``; quote it); a quoted atom may not be empty or blank,
since an LTL-NL atom names a sub-task; a formula may not hold control characters or
bidirectional overrides (:mod:`core.terminal_text`), and an atom not even a line break or a
tab, since atoms are shown on an operator's terminal; and the tree may be at most
``MAX_NESTING`` deep. A chain of one of ``&``, ``|``, ``xor`` (``a & b & c``) groups to the
left as written up to ``CHAIN_RUN`` operands; a longer one is grouped into runs of that many
(``(a1 & ... & a32) & ((a33 & ... & a64) & ...)``), the same formula as a shallow tree, so
that a flat conjunction of thousands of terms parses.

Errors are :class:`LtlSyntaxError` with the formula, a caret under the problem and, in words,
what could have come there.
"""

from __future__ import annotations

import contextlib
import unicodedata
from functools import cache
from pathlib import Path
from typing import NamedTuple, cast

import lark
from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedToken

from core.cache_dir import cache_root
from core.errors import UserError
from core.ltl.ast import FALSE, TRUE, Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.terminal_text import ELLIPSIS, describe, first_unsafe, name_reason, printable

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
"""How deep the parsed tree may be (``a & b & c`` is 2 deep, ``!!a`` too), so that the
recursive functions over formulas stay far from Python's recursion limit."""

CHAIN_RUN = 32
"""Operands of a chain (``a & b & c``) kept in one left-grouped run; longer chains are split."""

SHOWN_COLUMNS = 72
"""Characters of a formula's line shown in an error; a longer line is cut around the problem."""

_WHITESPACE = " \t\n\r"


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
    unsafe = first_unsafe(text, allowed=_WHITESPACE)
    if unsafe is not None:
        raise LtlSyntaxError(
            text,
            unsafe,
            (),
            f"the formula holds {describe(text[unsafe])}, a character that would not show as"
            " itself on a terminal (a control character or a bidirectional override);"
            " remove it.",
        )
    if not text.strip():
        raise LtlSyntaxError(
            text,
            0,
            _words(_OPERAND_TERMINALS),
            f"the formula is empty. Write a mission such as {_EXAMPLE}.",
        )
    try:
        # The embedded transformer makes parse() return its result, not a Tree.
        formula = cast(_Node, _parser().parse(text)).formula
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


class _Node(NamedTuple):
    """A parsed subformula, how deep its tree is (an atom is 0) and, for a chain the parser
    grouped, its operator and the operands along its left spine (``a``, ``b``, ``c`` of
    ``(a & b) & c``), which is what the printer writes back as one flat chain."""

    formula: Formula
    depth: int
    chain: tuple[BinaryOp, tuple[_Node, ...]] | None = None


@v_args(inline=True)
class _ToAst(Transformer[Token, _Node]):
    """Builds AST nodes while the LALR parser reduces (no parse tree is kept)."""

    def identifier(self, token: Token) -> _Node:
        return _Node(Atom(str(token)), 0)

    def quoted(self, token: Token) -> _Node:
        name = _unescape(token[1:-1])
        unsafe = first_unsafe(name)
        if unsafe is not None:
            raise _RejectedError(
                _start(token),
                ("an atom",),
                f"this quoted atom holds {describe(name[unsafe])}; an atom is one line of"
                " text, without tabs, line breaks or other control characters.",
            )
        confusable = name_reason(name)
        if confusable is not None:
            raise _RejectedError(
                _start(token),
                ("an atom",),
                f"this quoted atom {confusable}; an atom's text must not look like another's:"
                " write plain spaces, and each word in one script.",
            )
        if not name.strip():
            raise _RejectedError(
                _start(token),
                ("an atom",),
                "this quoted atom is empty. Write the sub-task between the quotes, as in"
                ' `F "deliver the coke"`.',
            )
        return _Node(Atom(name), 0)

    def true(self, _token: Token) -> _Node:
        return _Node(TRUE, 0)

    def false(self, _token: Token) -> _Node:
        return _Node(FALSE, 0)

    def unary(self, op: Token, operand: _Node) -> _Node:
        _check_depth(op, operand.depth)
        return _Node(Unary(_UNARY[op.type], operand.formula), operand.depth + 1)

    def binary(self, left: _Node, op: Token, right: _Node) -> _Node:
        return _joined(op, left, right)

    def chain(self, *children: _Node | Token) -> _Node:
        """Operands and operators, alternating; lark passes a lone operand here too."""
        operands = cast(tuple[_Node, ...], children[0::2])
        if len(operands) == 1:
            return operands[0]
        return _grouped(cast(Token, children[1]), operands)


def _grouped(op: Token, operands: tuple[_Node, ...]) -> _Node:
    """A chain ``a & b & c ...`` as a tree: left-grouped runs of ``CHAIN_RUN`` operands, each
    run joined to the (grouped) rest on its right, so the tree stays shallow however long the
    chain.

    The printer writes a run's left spine as one flat chain, so a parenthesised chain of the
    same operator at the head of a run, ``(a & b) & c``, prints as ``a & b & c``; its spine is
    therefore spliced into the run before counting, so that whatever the printer writes reads
    back as the same tree.
    """
    kind = _BINARY[op.type]
    pending = list(operands)
    runs: list[list[_Node]] = []
    while True:
        head = pending[0].chain
        if head is not None and head[0] is kind:
            pending[:1] = head[1]
        if len(pending) <= CHAIN_RUN:
            runs.append(pending)
            break
        runs.append(pending[:CHAIN_RUN])
        pending = pending[CHAIN_RUN:]
    node = _left_grouped(op, runs[-1])
    for run in reversed(runs[:-1]):
        joined = _joined(op, _left_grouped(op, run), node)
        node = joined._replace(chain=(kind, (*run, node)))
    return node


def _left_grouped(op: Token, operands: list[_Node]) -> _Node:
    """``((a op b) op c) ...``: a chain grouped to the left, as written."""
    node = operands[0]
    for operand in operands[1:]:
        node = _joined(op, node, operand)
    return node._replace(chain=(_BINARY[op.type], tuple(operands)))


def _joined(op: Token, left: _Node, right: _Node) -> _Node:
    """``left op right``, one level deeper than the deeper side."""
    depth = max(left.depth, right.depth)
    _check_depth(op, depth)
    return _Node(Binary(_BINARY[op.type], left.formula, right.formula), depth + 1)


def _check_depth(op: Token, depth: int) -> None:
    """Refuse to put ``op`` over a subformula already ``MAX_NESTING`` deep."""
    if depth >= MAX_NESTING:
        raise _RejectedError(
            _start(op),
            (),
            f"operators nest more than {MAX_NESTING} deep here. Missions this deep are not"
            " supported (the planner works recursively on formulas); write fewer nested"
            " operators. (A chain of one operator, `a & b & c & ...`, may have a few thousand"
            " operands.)",
        )


@cache
def _parser() -> Lark:
    """The LALR parser, built once on first use and shared afterwards.

    Lark keeps the grammar's analysis in the user's cache directory, checked against a digest
    of the grammar and the options, so a command line after the first loads the tables
    instead of building them (about 50 ms, most of ``heracles ltl``'s own work). A missing,
    stale or unwritable file only costs the build.
    """
    cache = cache_root() / f"ltl-parser-lark-{lark.__version__}.cache"
    with contextlib.suppress(OSError):
        cache.parent.mkdir(parents=True, exist_ok=True)
    return Lark(
        _GRAMMAR.read_text(encoding="utf-8"),
        parser="lalr",
        lexer="contextual",
        transformer=_ToAst(),
        propagate_positions=False,
        cache=str(cache),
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
    hint = (
        f" Identifiers are ASCII letters, digits and `_`; put an atom with `{error.char}` in"
        ' double quotes, as in `F "café"`.'
        if error.char.isalnum() and not error.char.isascii()
        else f" Atoms are identifiers (ASCII letters, digits and `_`) or double-quoted text,"
        f" as in {_EXAMPLE}."
    )
    return LtlSyntaxError(
        text,
        position,
        expected,
        f"`{error.char}` is not part of the formula syntax here; {_either(expected)} was"
        f" expected.{hint}",
    )


def _describe(token: Token) -> str:
    if token.type in _ATOM_TERMINALS:
        return f"the atom {token.value}" if token.type == "QUOTED" else f"the atom `{token}`"
    return f"`{token.value}`"


def _pointer(text: str, position: int) -> str:
    """The line of ``text`` that holds ``position``, with a caret under that character.

    Tabs are shown as spaces and unprintable characters as escapes; a line longer than
    ``SHOWN_COLUMNS`` is cut to a window around ``position``, marked with ``…``. The padding
    counts East Asian wide characters as two cells and combining marks as none, so the caret
    lines up in a terminal.
    """
    start = text.rfind("\n", 0, position) + 1
    end = text.find("\n", position)
    line = text[start : len(text) if end < 0 else end].replace("\t", " ")
    before, after = line[: position - start], line[position - start :]
    if len(line) > SHOWN_COLUMNS:
        keep = SHOWN_COLUMNS // 2
        before = before if len(before) <= keep else ELLIPSIS + before[-keep:]
        after = after if len(after) <= keep else after[:keep] + ELLIPSIS
    shown = printable(before)
    pad = "".join(" " * _cells(char) for char in shown)
    return f"    {shown}{printable(after)}\n    {pad}^"


def _cells(char: str) -> int:
    if unicodedata.combining(char):
        return 0
    return 2 if unicodedata.east_asian_width(char) in ("W", "F") else 1
