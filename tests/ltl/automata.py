"""Test helpers: explicit letters, guard evaluation, language equivalence and minimality.

They work letter by letter over every subset of the atoms, independently of the decision
trees and partition refinement in :mod:`core.ltl.dfa`, so they can check it.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Hashable, Iterable, Sequence
from itertools import combinations
from typing import Any

from core.ltl.ast import Atom, Binary, BinaryOp, Const, Formula, Unary, UnaryOp
from core.ltl.dfa import Dfa

Step = Callable[[Any, frozenset[str]], Any]


def letters(aps: Iterable[str]) -> list[frozenset[str]]:
    """Every subset of ``aps``."""
    pool = sorted(set(aps))
    return [frozenset(c) for k in range(len(pool) + 1) for c in combinations(pool, k)]


def guard_holds(guard: Formula, letter: frozenset[str]) -> bool:
    """Whether the propositional ``guard`` is true of ``letter``."""
    match guard:
        case Const(value):
            return value
        case Atom(name):
            return name in letter
        case Unary(UnaryOp.NOT, operand):
            return not guard_holds(operand, letter)
        case Binary(BinaryOp.AND, left, right):
            return guard_holds(left, letter) and guard_holds(right, letter)
        case Binary(BinaryOp.OR, left, right):
            return guard_holds(left, letter) or guard_holds(right, letter)
    raise AssertionError(f"not a guard: {guard!r}")


def equivalent(
    first: tuple[Step, Callable[[Hashable], bool], Hashable],
    second: tuple[Step, Callable[[Hashable], bool], Hashable],
    alphabet: Sequence[frozenset[str]],
) -> bool:
    """Whether two automata (step, accepting, start) accept the same finite words."""
    step_a, accept_a, start_a = first
    step_b, accept_b, start_b = second
    seen = {(start_a, start_b)}
    queue = deque(seen)
    while queue:
        a, b = queue.popleft()
        if accept_a(a) != accept_b(b):
            return False
        for letter in alphabet:
            pair = (step_a(a, letter), step_b(b, letter))
            if pair not in seen:
                seen.add(pair)
                queue.append(pair)
    return True


def dfa_machine(dfa: Dfa, start: str | None = None) -> tuple[Step, Callable[[Hashable], bool], str]:
    """``dfa`` as a (step, accepting, start) triple for :func:`equivalent`."""
    return (
        dfa.step,
        dfa.is_accepting,
        dfa.initial if start is None else start,
    )


def classes(
    states: Sequence[Hashable],
    step: Step,
    accepting: Callable[[Hashable], bool],
    alphabet: Sequence[frozenset[str]],
) -> int:
    """The number of Myhill-Nerode classes among ``states`` (textbook Moore refinement)."""
    block = {s: int(accepting(s)) for s in states}
    while True:
        signature = {s: (block[s], *(block[step(s, x)] for x in alphabet)) for s in states}
        numbers = {sig: i for i, sig in enumerate(sorted(set(signature.values())))}
        refined = {s: numbers[signature[s]] for s in states}
        if len(numbers) == len(set(block.values())):
            return len(numbers)
        block = refined
