"""Edge guards: the smallest sum-of-products formula for a set of letters (Quine-McCluskey).

An edge's letters arrive as disjoint cubes from a decision tree. They are expanded into
minterms over the atoms the cubes test, merged into prime implicants, and covered with the
essential primes plus a greedy choice for the rest, which is minimal on every guard of the
small automata met in practice. The result is an AST (``true`` for the universal guard) that
the printer turns into formula syntax, atoms in the formula's order.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from functools import reduce

from core.ltl.ast import FALSE, TRUE, Atom, Binary, BinaryOp, Formula, Unary, UnaryOp
from core.ltl.decisions import Cube

Implicant = tuple[int, int]
"""``(values, free)``: bit ``i`` of ``free`` set means atom ``i`` is unconstrained; otherwise
bit ``i`` of ``values`` is its value."""


def guard(cubes: Iterable[Cube], order: Sequence[str]) -> Formula:
    """The simplified disjunction of ``cubes``, testing atoms in ``order``."""
    cubes = list(cubes)
    tested = sorted({atom for cube in cubes for atom, _ in cube}, key=order.index)
    minterms = {m for cube in cubes for m in _minterms(cube, tested)}
    if not minterms:
        return FALSE
    primes = _prime_implicants(minterms, len(tested))
    chosen = _cover(primes, minterms)
    return _formula(chosen, tested)


def _minterms(cube: Cube, tested: list[str]) -> Iterable[int]:
    fixed = dict(cube)
    values = sum(1 << i for i, atom in enumerate(tested) if fixed.get(atom))
    free = [i for i, atom in enumerate(tested) if atom not in fixed]
    for choice in range(1 << len(free)):
        yield values | sum(1 << bit for k, bit in enumerate(free) if choice >> k & 1)


def _prime_implicants(minterms: set[int], width: int) -> set[Implicant]:
    current: set[Implicant] = {(m, 0) for m in minterms}
    primes: set[Implicant] = set()
    while current:
        merged: set[Implicant] = set()
        used: set[Implicant] = set()
        for values, free in current:
            for bit in (1 << i for i in range(width) if not free >> i & 1):
                partner = (values ^ bit, free)
                if partner in current:
                    merged.add((values & ~bit, free | bit))
                    used.update(((values, free), partner))
        primes |= current - used
        current = merged
    return primes


def _covers(implicant: Implicant, minterm: int) -> bool:
    values, free = implicant
    return minterm & ~free == values


def _cover(primes: set[Implicant], minterms: set[int]) -> list[Implicant]:
    ranked = sorted(primes, key=lambda p: (-p[1].bit_count(), p))
    chosen = []
    for m in sorted(minterms):
        owners = [p for p in ranked if _covers(p, m)]
        if len(owners) == 1 and owners[0] not in chosen:
            chosen.append(owners[0])
    left = {m for m in minterms if not any(_covers(p, m) for p in chosen)}
    while left:
        best = max(ranked, key=lambda p: sum(_covers(p, m) for m in left))
        chosen.append(best)
        left = {m for m in left if not _covers(best, m)}
    return sorted(chosen, key=lambda p: (-p[1].bit_count(), p))


def _formula(chosen: list[Implicant], tested: list[str]) -> Formula:
    products = [_product(implicant, tested) for implicant in chosen]
    return reduce(lambda left, right: Binary(BinaryOp.OR, left, right), products)


def _product(implicant: Implicant, tested: list[str]) -> Formula:
    values, free = implicant
    literals: list[Formula] = [
        Atom(atom) if values >> i & 1 else Unary(UnaryOp.NOT, Atom(atom))
        for i, atom in enumerate(tested)
        if not free >> i & 1
    ]
    if not literals:
        return TRUE
    return reduce(lambda left, right: Binary(BinaryOp.AND, left, right), literals)
