"""The LTL parser: Spot's precedence and lexing, aliases, quoted atoms, and readable errors."""

from __future__ import annotations

import itertools
import re
import unicodedata

import pytest
import spot
from hypothesis import given
from hypothesis import strategies as st

from core.errors import UserError
from core.ltl.ast import FALSE, TRUE, Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.ltl.parser import MAX_NESTING, LtlSyntaxError, parse
from core.ltl.printer import to_string
from tests.ltl.spot_convert import from_spot, to_spot
from tests.ltl.strategies import formulas

a, b, c = Atom("a"), Atom("b"), Atom("c")

# Spot's precedence (loosest first) and grouping, written out independently of the parser.
_LEVELS = {"->": 1, "<->": 1, "|": 2, "xor": 3, "&": 4, "U": 5, "R": 5, "W": 5, "M": 5}
_GROUPS_RIGHT = {"->", "<->", "U", "R", "W", "M"}
_BY_SPELLING = {op.value: op for op in BinaryOp}


def _nots(formula: Formula, count: int) -> Formula:
    for _ in range(count):
        formula = Unary(UnaryOp.NOT, formula)
    return formula


@pytest.mark.parametrize(("first", "second"), list(itertools.product(_LEVELS, repeat=2)))
def test_every_pair_of_binary_operators_groups_as_in_spot(first: str, second: str) -> None:
    text = f"a {first} b {second} c"
    op1, op2 = _BY_SPELLING[first], _BY_SPELLING[second]
    left_first = _LEVELS[first] > _LEVELS[second] or (
        _LEVELS[first] == _LEVELS[second] and first not in _GROUPS_RIGHT
    )
    expected = (
        Binary(op2, Binary(op1, a, b), c) if left_first else Binary(op1, a, Binary(op2, b, c))
    )
    assert parse(text) == expected
    assert to_spot(parse(text)) == spot.formula(text)


@pytest.mark.parametrize("prefix", ["!", "X", "F", "G"])
@pytest.mark.parametrize("infix", list(_LEVELS))
def test_prefix_operators_bind_tighter_than_every_binary_operator(prefix: str, infix: str) -> None:
    op = Unary(UnaryOp(prefix), a)
    assert parse(f"{prefix} a {infix} b") == Binary(_BY_SPELLING[infix], op, b)
    assert parse(f"a {infix} {prefix} b") == Binary(_BY_SPELLING[infix], a, Unary(op.op, b))


def test_parentheses_override_precedence_and_may_nest() -> None:
    assert parse("(a | b) & c") == Binary(BinaryOp.AND, Binary(BinaryOp.OR, a, b), c)
    assert parse("((((a))))") == a
    assert parse("F (a U b)") == Unary(UnaryOp.FINALLY, Binary(BinaryOp.UNTIL, a, b))


def test_the_papers_mission_parses() -> None:
    pi = [Atom(f"pi{i}") for i in range(5)]
    either = Binary(BinaryOp.OR, Binary(BinaryOp.OR, pi[1], pi[2]), pi[3])
    assert parse("F pi4 & (!pi4 U (pi1 | pi2 | pi3))") == Binary(
        BinaryOp.AND,
        Unary(UnaryOp.FINALLY, pi[4]),
        Binary(BinaryOp.UNTIL, Unary(UnaryOp.NOT, pi[4]), either),
    )


@pytest.mark.parametrize(
    ("alias", "canonical"),
    [
        ("~a", "!a"),
        ("¬a", "!a"),
        ("a && b", "a & b"),
        ("a ∧ b", "a & b"),
        ("a || b", "a | b"),
        ("a ∨ b", "a | b"),
        ("a ^ b", "a xor b"),
        ("a ⊕ b", "a xor b"),
        ("a → b", "a -> b"),
        ("a => b", "a -> b"),
        ("a --> b", "a -> b"),
        ("a ↔ b", "a <-> b"),
        ("a <=> b", "a <-> b"),
        ("a <--> b", "a <-> b"),
        ("[]a", "G a"),
        ("□a", "G a"),
        ("<>a", "F a"),
        ("◇a", "F a"),
        ("○a", "X a"),
        ("a 𝒰 b", "a U b"),
        ("a V b", "a R b"),
        ("1", "true"),
        ("0", "false"),
        ("[]<>a", "G F a"),
        ("□◇a 𝒰 ¬b", "(G F a) U !b"),
    ],
)
def test_aliases_mean_the_canonical_operator(alias: str, canonical: str) -> None:
    assert parse(alias) == parse(canonical)


@pytest.mark.parametrize(
    ("text", "name"),
    [
        (
            '"deliver the water bottle to the kitchen table"',
            "deliver the water bottle to the kitchen table",
        ),
        ('"say \\"hi\\""', 'say "hi"'),
        ('"back\\\\slash"', "back\\slash"),
        ('"\\q"', "q"),
        ('"café ◇ 把水瓶送到厨房"', "café ◇ 把水瓶送到厨房"),
        ('"F"', "F"),
        ('"true"', "true"),
        ('"a & b"', "a & b"),
        ('"pi_1"', "pi_1"),
        ('"  padded "', "  padded "),
    ],
)
def test_quoted_atoms_keep_their_text(text: str, name: str) -> None:
    assert parse(text) == Atom(name)


def test_quoted_and_bare_spellings_name_the_same_atom() -> None:
    assert parse('F "pi_1" & pi_1') == Binary(
        BinaryOp.AND, Unary(UnaryOp.FINALLY, Atom("pi_1")), Atom("pi_1")
    )


def test_a_quoted_atom_is_an_operand_like_any_other() -> None:
    assert parse('F"go home"U"stop"') == Binary(
        BinaryOp.UNTIL, Unary(UnaryOp.FINALLY, Atom("go home")), Atom("stop")
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("GFa", Unary(UnaryOp.GLOBALLY, Unary(UnaryOp.FINALLY, a))),
        ("Foo", Unary(UnaryOp.FINALLY, Atom("oo"))),
        ("Xa", Unary(UnaryOp.NEXT, a)),
        ("G_a", Unary(UnaryOp.GLOBALLY, Atom("_a"))),
        ("F1", Atom("F1")),
        ("XF1", Unary(UnaryOp.NEXT, Atom("F1"))),
        ("F 1", Unary(UnaryOp.FINALLY, TRUE)),
        ("X(0)", Unary(UnaryOp.NEXT, FALSE)),
        ("aUb", Atom("aUb")),
        ("a Ub", Binary(BinaryOp.UNTIL, a, b)),
        ("a Mb", Binary(BinaryOp.STRONG_RELEASE, a, b)),
        ("Until", Atom("Until")),
        ("Ux", Atom("Ux")),
        ("Mx W Rx", Binary(BinaryOp.WEAK_UNTIL, Atom("Mx"), Atom("Rx"))),
        ("trueish", Atom("trueish")),
        ("TRUE", TRUE),
        ("False | tRuE", Binary(BinaryOp.OR, FALSE, TRUE)),
        ("TRUEa", Atom("TRUEa")),
        ("XOR", Unary(UnaryOp.NEXT, Atom("OR"))),
        ("false_alarm", Atom("false_alarm")),
        ("true&false", Binary(BinaryOp.AND, TRUE, FALSE)),
        ("xor_gate xor b", Binary(BinaryOp.XOR, Atom("xor_gate"), b)),
        ("pi_1", Atom("pi_1")),
        ("deliver_coke", Atom("deliver_coke")),
        ("!!a", _nots(a, 2)),
        ("a\t->\nb", Binary(BinaryOp.IMPLIES, a, b)),
    ],
)
def test_operator_letters_and_keywords_split_as_in_spot(text: str, expected: Formula) -> None:
    assert parse(text) == expected
    assert to_spot(expected) == spot.formula(text)


def _spot_samples(count: int, seed: int) -> list[object]:
    return list(spot.randltl(["p0", "p1", "p2"], count, seed=seed, tree_size=(5, 30), simplify=0))


def test_spots_printed_formulas_read_back_as_spots_trees() -> None:
    for formula in _spot_samples(400, seed=7):
        assert parse(str(formula)) == from_spot(formula), str(formula)


@pytest.mark.parametrize(
    "style", [("spot", True), ("utf8", False), ("utf8", True), ("spin", False), ("spin", True)]
)
def test_every_spot_output_style_parses_as_spot_reads_it(style: tuple[str, bool]) -> None:
    for formula in _spot_samples(150, seed=11):
        text = formula.to_str(*style)  # type: ignore[attr-defined]
        assert to_spot(parse(text)) == spot.formula(text), text


_SPELLINGS = {
    UnaryOp.NOT: ["!", "~", "¬"],
    UnaryOp.NEXT: ["X", "○"],
    UnaryOp.FINALLY: ["F", "<>", "◇"],
    UnaryOp.GLOBALLY: ["G", "[]", "□"],
    BinaryOp.AND: ["&", "&&", "∧"],
    BinaryOp.OR: ["|", "||", "∨"],
    BinaryOp.XOR: ["xor", "^", "⊕"],
    BinaryOp.IMPLIES: ["->", "=>", "→", "-->"],
    BinaryOp.EQUIV: ["<->", "<=>", "↔", "<-->"],
    BinaryOp.UNTIL: ["U", "𝒰"],
    BinaryOp.RELEASE: ["R", "V"],
    BinaryOp.WEAK_UNTIL: ["W"],
    BinaryOp.STRONG_RELEASE: ["M"],
}


@st.composite
def _spelled(draw: st.DrawFn, formula: Formula) -> str:
    """``formula`` fully parenthesised, with random aliases, quoting and spacing."""
    space = draw(st.sampled_from(["", " ", "  ", "\t", "\n"]))
    match formula:
        case Atom(name):
            return draw(st.sampled_from([name, f'"{name}"']))
        case Unary(op, operand):
            inner = draw(_spelled(operand))
            return f"{draw(st.sampled_from(_SPELLINGS[op]))}{space}({inner})"
        case Binary(op, left, right):
            spelled = draw(st.sampled_from(_SPELLINGS[op]))
            return f"({draw(_spelled(left))}){space} {spelled} {space}({draw(_spelled(right))})"
        case _:
            return draw(st.sampled_from(["true", "1"] if formula == TRUE else ["false", "0"]))


@given(st.data(), formulas(atoms=("a", "pi_1", "b2"), max_depth=4))
def test_any_spelling_of_a_formula_parses_to_it(data: st.DataObject, formula: Formula) -> None:
    assert parse(data.draw(_spelled(formula))) == formula


def _caret_column(message: str) -> int:
    """The terminal column of the caret in an error message (its last line, indented 4)."""
    pad = message.splitlines()[-1][4:-1]
    assert set(pad) <= {" "}
    return len(pad)


def _cells(text: str) -> int:
    return sum(2 if unicodedata.east_asian_width(ch) in ("W", "F") else 1 for ch in text)


_OPERAND = ("an atom", "`(`", "`!`", "`X`", "`F`", "`G`", "`true`", "`false`")
_OPERATOR = ("`&`", "`|`", "`xor`", "`->`", "`<->`", "`U`", "`R`", "`W`", "`M`")


@pytest.mark.parametrize(
    ("text", "position", "expected", "says"),
    [
        ("F (a &", 6, _OPERAND, "the formula ends where an atom, `(`, `!`"),
        ("a U", 3, _OPERAND, "the formula ends"),
        ("(a & b", 6, (*_OPERATOR, "`)`"), "Add the missing `)`"),
        ("a b", 2, (*_OPERATOR, "the end of the formula"), "found the atom `b`"),
        ('a "b c"', 2, (*_OPERATOR, "the end of the formula"), 'found the atom "b c"'),
        (")", 0, _OPERAND, "found `)` where an atom"),
        ("a)", 1, (*_OPERATOR, "the end of the formula"), "no matching `(`"),
        ("()", 1, _OPERAND, "found `)`"),
        ('F "deliver the coke', 2, ('`"`',), "never closed"),
        ("", 0, _OPERAND, "the formula is empty"),
        ("   ", 0, _OPERAND, "the formula is empty"),
        ('F ""', 2, ("an atom",), "quoted atom is empty"),
        ("a $ b", 2, (*_OPERATOR, "the end of the formula"), "`$` is not part"),
        ("F é", 2, _OPERAND, "`é` is not part"),
        ("a & U", 4, _OPERAND, 'write "U" to use it as an atom'),
        ("xor", 0, _OPERAND, 'write "xor"'),
        ("a xorb", 2, (*_OPERATOR, "the end of the formula"), "found the atom `xorb`"),
        ("G", 1, _OPERAND, "the formula ends"),
        ("a -> -> b", 5, _OPERAND, "found `->`"),
        ("◇◇ a b", 5, (*_OPERATOR, "the end of the formula"), "found the atom `b`"),
        ('"把水瓶送到厨房" & & b', 12, _OPERAND, "found `&`"),
        ("□ (a 𝒰 b))", 9, (*_OPERATOR, "the end of the formula"), "no matching `(`"),
    ],
)
def test_syntax_errors_point_at_the_problem_and_say_what_was_expected(
    text: str, position: int, expected: tuple[str, ...], says: str
) -> None:
    with pytest.raises(LtlSyntaxError) as raised:
        parse(text)
    error = raised.value
    assert isinstance(error, UserError)
    assert error.position == position
    assert error.expected == expected
    assert says in error.message
    assert f"at column {position + 1}:" in error.message
    assert error.message.splitlines()[-2] == f"    {text}"
    assert _caret_column(error.message) == _cells(text[:position])
    assert "__ANON" not in error.message and "IDENTIFIER" not in error.message


def test_an_error_in_a_multi_line_formula_shows_its_own_line() -> None:
    with pytest.raises(LtlSyntaxError) as raised:
        parse("F a &\n  (b |\n   c d)")
    lines = raised.value.message.splitlines()
    assert raised.value.position == 18
    assert "line 3, column 6" in lines[0]
    assert lines[-2:] == ["       c d)", "         ^"]


def test_nesting_up_to_the_limit_parses_and_beyond_it_is_refused() -> None:
    deepest = "!" * MAX_NESTING + "a"
    assert parse(deepest) == _nots(a, MAX_NESTING)
    with pytest.raises(LtlSyntaxError, match=f"nest more than {MAX_NESTING} deep") as raised:
        parse("!" + deepest)
    assert raised.value.position == 0
    with pytest.raises(LtlSyntaxError, match="nest more than"):
        parse("a U " * (MAX_NESTING + 1) + "a")


def _depth(formula: Formula) -> int:
    match formula:
        case Unary(_, operand):
            return 1 + _depth(operand)
        case Binary(_, left, right):
            return 1 + max(_depth(left), _depth(right))
    return 0


def _leaves(formula: Formula, op: BinaryOp) -> list[Formula]:
    if isinstance(formula, Binary) and formula.op is op:
        return _leaves(formula.left, op) + _leaves(formula.right, op)
    return [formula]


@pytest.mark.parametrize(
    ("spelling", "op"), [("&", BinaryOp.AND), ("|", BinaryOp.OR), ("xor", BinaryOp.XOR)]
)
def test_a_flat_chain_of_2000_terms_parses_into_a_shallow_tree(spelling: str, op: BinaryOp) -> None:
    names = [f"a{i}" for i in range(2000)]
    formula = parse(f" {spelling} ".join(names))
    assert _leaves(formula, op) == [Atom(name) for name in names]
    assert _depth(formula) < MAX_NESTING
    assert parse(to_string(formula)) == formula


_chain_operands = st.one_of(
    st.sampled_from(["a", "b", "(c | d)", "F e"]),
    st.integers(2, 70).map(lambda n: "(" + " & ".join(f"g{i}" for i in range(n)) + ")"),
)


@given(st.lists(_chain_operands, min_size=1, max_size=120).map(" & ".join))
def test_a_long_chain_with_groups_prints_back_to_the_same_tree(text: str) -> None:
    formula = parse(text)
    assert parse(to_string(formula)) == formula


def test_a_short_chain_still_groups_to_the_left_as_written() -> None:
    assert parse("a & b & c") == Binary(BinaryOp.AND, Binary(BinaryOp.AND, a, b), c)
    assert to_string(parse("a & b & c & (a | b | c)")) == "a & b & c & (a | b | c)"


def test_a_long_formula_is_cut_around_the_problem_in_the_message() -> None:
    many = " & ".join(f"a{i}" for i in range(500))
    text = f"{many} & & {many}"
    with pytest.raises(LtlSyntaxError) as raised:
        parse(text)
    shown, caret = raised.value.message.splitlines()[-2:]
    assert len(raised.value.message) < 400
    assert shown.startswith("    …") and shown.endswith("…")
    assert shown[caret.index("^")] == "&"


@pytest.mark.parametrize(
    ("text", "named"),
    [
        ("F a\x1b[2J", "U+001B (ESC)"),
        ('F "deliver \x1b]0;owned\x07 the coke"', "U+001B (ESC)"),
        ('F "\u202edeliver the coke"', "U+202E (RIGHT-TO-LEFT OVERRIDE)"),
        ("F a & \x9b31m b", "U+009B (CSI)"),
        ("F a\x00", "U+0000 (NUL)"),
    ],
)
def test_control_characters_and_bidi_overrides_are_refused(text: str, named: str) -> None:
    with pytest.raises(LtlSyntaxError, match=re.escape(named)) as raised:
        parse(text)
    assert raised.value.position == next(i for i, ch in enumerate(text) if not ch.isprintable())
    assert all(ch.isprintable() for ch in raised.value.message.replace("\n", ""))


@pytest.mark.parametrize("text", ['F "a\tb"', 'F "line\nbreak"', 'F "a\\\x1bb"'])
def test_a_quoted_atom_is_one_line_of_printable_text(text: str) -> None:
    with pytest.raises(LtlSyntaxError, match=r"atom is one line of text|holds U\+001B"):
        parse(text)


@pytest.mark.parametrize(
    ("text", "named"),
    [
        ('F "deliver\u200b the coke"', "invisible character U+200B (ZERO WIDTH SPACE)"),
        ('F "\ufeffdeliver the coke"', "U+FEFF"),
        ('F "deliver the c\u043eke"', "mixes Latin and Cyrillic letters in the word 'c\u043eke'"),
    ],
)
def test_a_quoted_atom_that_could_look_like_another_is_refused(text: str, named: str) -> None:
    with pytest.raises(LtlSyntaxError, match=re.escape(named)) as raised:
        parse(text)
    assert raised.value.position == 2
    assert "each word in one script" in raised.value.message


def test_tabs_and_line_breaks_between_tokens_are_whitespace() -> None:
    assert parse("F\ta &\r\n  b") == Binary(BinaryOp.AND, Unary(UnaryOp.FINALLY, a), b)


def test_identifiers_are_ascii_and_other_letters_are_quoted() -> None:
    with pytest.raises(LtlSyntaxError, match='`é` in double quotes, as in `F "café"`'):
        parse("F café")
    assert parse('F "café"') == Unary(UnaryOp.FINALLY, Atom("café"))
    assert to_string(Atom("café")) == '"café"'
