"""LTL-NL formulas rendered as English instructions, for the KnowNo and SayCan baselines.

The paper gives those baselines the whole mission in natural language, translating each
operator and predicate: ``F pi1 & (!pi1 U pi2)`` becomes "Eventually complete ... Do not
complete ... until ... is completed." Top-level conjuncts become separate sentences; each
predicate is named by its own text, quoted, so that the instruction stays unambiguous
however the text is phrased.
"""

from __future__ import annotations

from collections.abc import Mapping

from core.ltl.ast import Atom, Binary, BinaryOp, Const, Formula, Unary, UnaryOp


def to_english(formula: Formula, texts: Mapping[str, str]) -> str:
    """The mission as sentences; ``texts`` maps atom names to their predicate texts."""
    sentences = [_clause(part, texts) for part in _flatten(formula, BinaryOp.AND)]
    return " ".join(s[0].upper() + s[1:] + "." for s in sentences)


def _flatten(formula: Formula, op: BinaryOp) -> list[Formula]:
    if isinstance(formula, Binary) and formula.op is op:
        return _flatten(formula.left, op) + _flatten(formula.right, op)
    return [formula]


def _task(name: str, texts: Mapping[str, str]) -> str:
    text = texts.get(name, name).strip().rstrip(".")
    return f"'{text[:1].lower()}{text[1:]}'"


def _listing(items: list[str], last: str) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + f" {last} " + items[-1]


def _atoms_of(parts: list[Formula]) -> list[str] | None:
    names = [p.name for p in parts if isinstance(p, Atom)]
    return names if len(names) == len(parts) else None


def _noun(formula: Formula, texts: Mapping[str, str]) -> str:
    """A noun phrase for what must be completed: "the task 'x'", "one of the tasks ..."."""
    if isinstance(formula, Atom):
        return f"the task {_task(formula.name, texts)}"
    for op, word in ((BinaryOp.OR, "one of the tasks"), (BinaryOp.AND, "the tasks")):
        names = _atoms_of(_flatten(formula, op))
        if isinstance(formula, Binary) and formula.op is op and names:
            joiner = "or" if op is BinaryOp.OR else "and"
            return f"{word} {_listing([_task(n, texts) for n in names], joiner)}"
    return f"the requirement that you {_clause(formula, texts)}"


def _clause(formula: Formula, texts: Mapping[str, str]) -> str:
    """An imperative verb phrase: "complete the task 'x'", "eventually ...", ..."""
    match formula:
        case Const(value):
            return "do nothing in particular" if value else "give up (the mission is impossible)"
        case Atom(name):
            return f"complete the task {_task(name, texts)}"
        case Unary(UnaryOp.NOT, Atom(name)):
            return f"do not complete the task {_task(name, texts)}"
        case Unary(UnaryOp.NOT, Binary(BinaryOp.OR, _, _) as inner) if _atoms_of(
            _flatten(inner, BinaryOp.OR)
        ):
            names = _flatten(inner, BinaryOp.OR)
            listed = _listing([_task(n.name, texts) for n in names if isinstance(n, Atom)], "or")
            return f"do not complete any of the tasks {listed}"
        case Unary(UnaryOp.NOT, inner):
            return f"make sure you do not {_clause(inner, texts)}"
        case Unary(UnaryOp.FINALLY, inner):
            return f"eventually {_clause(inner, texts)}"
        case Unary(UnaryOp.NEXT, inner):
            return f"at the very next step, {_clause(inner, texts)}"
        case Unary(_, inner):  # G, the only unary operator left
            return f"always {_clause(inner, texts)}"
        case Binary(BinaryOp.AND, _, _):
            return _listing([_clause(p, texts) for p in _flatten(formula, BinaryOp.AND)], "and")
        case Binary(BinaryOp.OR, _, _):
            parts = [_clause(p, texts) for p in _flatten(formula, BinaryOp.OR)]
            return "either " + _listing(parts, "or")
        case Binary(BinaryOp.UNTIL | BinaryOp.STRONG_RELEASE as op, left, right):
            if op is BinaryOp.STRONG_RELEASE:
                left, right = right, left
            until = f"{_clause(left, texts)} until {_noun(right, texts)} is completed"
            return until if op is BinaryOp.UNTIL else f"{until}, together with it"
        case Binary(BinaryOp.WEAK_UNTIL, left, right):
            return f"{_clause(left, texts)} unless and until {_noun(right, texts)} is completed"
        case Binary(BinaryOp.RELEASE, left, right):
            return f"{_clause(right, texts)} until {_noun(left, texts)} is completed, if ever"
        case Binary(BinaryOp.IMPLIES, left, right):
            return f"if you {_clause(left, texts)}, then {_clause(right, texts)}"
        case Binary(BinaryOp.EQUIV, left, right):
            return f"{_clause(left, texts)} exactly when you {_clause(right, texts)}"
        case Binary(_, left, right):  # xor, the only binary operator left
            return f"either {_clause(left, texts)} or {_clause(right, texts)}, but not both"
